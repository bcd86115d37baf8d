//! run.json, the manifest of a results directory: what produced it (experiment, resolved
//! configuration and its hash, tool version, seed, the full matrix's run ids).
//!
//! Invariant: written by `campaign::run` only; read by `campaign` (resume, merge) and
//! `report` (the report's header), which therefore do not import each other.

use std::path::Path;

use serde::{Deserialize, Serialize};

/// run.json: what produced a results directory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Layout version.
    pub schema_version: u32,
    /// The experiment's `name:` in its YAML file.
    pub experiment: String,
    /// SHA-256 of the canonical resolved configuration.
    pub config_hash: String,
    /// hydra-exp version.
    pub tool_version: String,
    /// Git revision of the source, when known at build time.
    pub git_revision: Option<String>,
    /// The experiment seed.
    pub seed: u64,
    /// Every run id of the full matrix, in matrix order.
    pub runs: Vec<String>,
    /// The resolved configuration (of the sweep's base, before any axis value, with the
    /// axis keys under `sweep`).
    pub config: serde_json::Value,
    /// The sweep axes, in order (absent without a sweep).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub axes: Vec<AxisRecord>,
}

/// One sweep axis as run.json lists it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxisRecord {
    /// The dotted key.
    pub key: String,
    /// Its column in battles.parquet and trials.parquet.
    pub column: String,
    /// The column's type: `bool`, `int`, `float` or `text`.
    pub kind: crate::config::sweep::AxisType,
    /// The values, in order.
    pub values: Vec<crate::config::sweep::AxisValue>,
}

/// run.json could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ManifestError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not a manifest.
    #[error("{path}: {problem}")]
    Corrupt {
        /// The file.
        path: String,
        /// What is wrong.
        problem: String,
    },
}

/// Reads OUT/run.json, if any.
pub fn read_manifest(out: &Path) -> Result<Option<Manifest>, ManifestError> {
    let p = out.join("run.json");
    match std::fs::read(&p) {
        Ok(b) => serde_json::from_slice(&b)
            .map(Some)
            .map_err(|e| ManifestError::Corrupt {
                path: p.display().to_string(),
                problem: e.to_string(),
            }),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(source) => Err(ManifestError::Io {
            path: p.display().to_string(),
            source,
        }),
    }
}
