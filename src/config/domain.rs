//! Domain folder schemas (`domains/<name>/`) besides the battlefield itself (whose types
//! live in [`crate::world`]): the manifest (domain.yaml), the MMO set (mmo.yaml) and the
//! observation mapping (observation.yaml).
//!
//! Invariant: these are plain data, read by `config` and handed to the agent and the
//! campaign; no number of the battlefield lives here (../shared/SIMULATION.md §2).

use serde::{Deserialize, Serialize};

use crate::domains::Plugin;
pub use crate::world::mmo::{Bounds, EntityClass, Mmo, MmoKind, ZoneKind};

/// `domains/<name>/domain.yaml`: what the folder holds. Paths are relative to the folder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainManifest {
    /// The domain's name.
    pub name: String,
    /// The plug-in: `military` (the default, not written into results so run records of
    /// domain folders from before plug-ins are unchanged).
    #[serde(default, skip_serializing_if = "is_military")]
    pub plugin: Plugin,
    /// The hand-written PDDL+ domain file (may not exist yet; only declared).
    pub pddl: String,
    /// The scenario.
    pub scenario: String,
    /// The default MMO set.
    pub mmo: String,
    /// The observation mapping.
    pub observation: String,
    /// The fidelity preset files.
    pub fidelity: FidelityFiles,
}

fn is_military(p: &Plugin) -> bool {
    *p == Plugin::Military
}

/// Preset files per fidelity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FidelityFiles {
    /// Medium-fidelity preset.
    pub medium: String,
    /// High-fidelity preset.
    pub high: String,
}
/// mmo.yaml: the model manipulation operators available to repair.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MmoFile {
    /// The operators.
    pub mmos: Vec<Mmo>,
}

/// The observed variables of the terminal-state inconsistency check (SIMULATION.md §6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObservedVariable {
    /// Each aircraft's status (destroyed or not).
    AircraftStatus,
    /// Each aircraft's final location (the movement fault).
    AircraftLocation,
    /// Each enemy entity's status (remaining HP).
    EnemyStatus,
    /// The no-fire news report (protected entities destroyed).
    NewsReport,
    /// Each known neutral's status.
    NeutralStatus,
}

impl ObservedVariable {
    /// The name used in YAML, Parquet and reports.
    pub fn name(self) -> &'static str {
        match self {
            ObservedVariable::AircraftStatus => "aircraft_status",
            ObservedVariable::AircraftLocation => "aircraft_location",
            ObservedVariable::EnemyStatus => "enemy_status",
            ObservedVariable::NewsReport => "news_report",
            ObservedVariable::NeutralStatus => "neutral_status",
        }
    }
}

/// observation.yaml: how observed terminal variables map to model (PDDL) symbols.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObservationMapping {
    /// One entry per observed variable.
    pub terminal: Vec<ObservationEntry>,
}

/// One observed variable and the model symbols it is compared with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObservationEntry {
    /// The observed variable.
    pub variable: ObservedVariable,
    /// The entities it ranges over (none for a global variable).
    #[serde(default)]
    pub over: Option<EntityClass>,
    /// The PDDL functions or predicates that predict it.
    pub model: Vec<String>,
    /// Free text.
    #[serde(default)]
    pub description: String,
}
