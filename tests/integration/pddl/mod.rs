//! PDDL+ library tests, data-driven over the shared benchmarks, `domains/` and the
//! corpora under `tests/data/pddl/`.

mod bad;
mod bench;
mod corpus;
mod dialects;
mod durative;
mod independent;
mod plans;
mod search;
mod semantics;
mod stress;

use std::path::{Path, PathBuf};

pub use crate::common::repo_root;

/// The shared PDDL+ benchmark folder (`$HYDRA_BENCHMARKS/pddlplus`), or `None` with
/// SKIPPED printed for `test` when it is absent (`crate::common::corpus`).
pub fn benchmarks_dir(test: &str) -> Option<PathBuf> {
    crate::common::corpus("pddlplus", test)
}

/// DiNo's durative PDDL+ suite (`$HYDRA_BENCHMARKS/pddlplus-dino`; its PROVENANCE.md), or
/// `None` with SKIPPED printed for `test`.
pub fn dino_dir(test: &str) -> Option<PathBuf> {
    crate::common::corpus("pddlplus-dino", test)
}

/// All `.pddl` files under `dir` (recursively), sorted.
pub fn pddl_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "pddl") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// The names of the domain folders (those holding a domain.pddl) under `dir`, sorted.
pub fn benchmark_domains(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.flatten()
                .filter(|e| e.path().join("domain.pddl").is_file())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}
