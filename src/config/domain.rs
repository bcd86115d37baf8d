//! Domain folder schemas (`domains/<name>/`) besides the battlefield itself (whose types
//! live in [`crate::world`]): the manifest (domain.yaml), the MMO set (mmo.yaml) and the
//! observation mapping (observation.yaml).
//!
//! Invariant: these are plain data, read by `config` and handed to the agent and the
//! campaign; no number of the battlefield lives here (../shared/SIMULATION.md §2).

use serde::{Deserialize, Serialize};

use crate::domains::Plugin;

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

/// What an MMO changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MmoKind {
    /// A numeric model variable per entity: `variable entity ±delta`.
    Numeric,
    /// A boolean model fact per entity, cast to 0/1 and back.
    Boolean,
    /// A circular zone: position in cells and radius.
    Zone,
}

/// The kind of a zone: of a zone MMO, and of the agent's modelled zone slots.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ZoneKind {
    /// An environment (weather) zone: moves are unreliable, no fire, no link.
    Environment,
    /// A no-fly zone: entering it is forbidden (or deadly).
    NoFly,
}

/// Closed bounds of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bounds {
    /// Lowest value.
    pub min: f64,
    /// Highest value.
    pub max: f64,
}

/// Entity classes an MMO may apply to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EntityClass {
    /// Friendly aircraft.
    Aircraft,
    /// The friendly base.
    Home,
    /// Any enemy ground entity.
    Enemy,
    /// Enemy ground entities with an engager.
    EnemyEngager,
    /// The objective(s).
    Objective,
    /// Known neutrals.
    Neutral,
}

/// One model manipulation operator (paper, "Meta Model Repair").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mmo {
    /// Unique id, used in repair records ("red_weapon_range SAM +1").
    pub id: String,
    /// Kind of change.
    pub kind: MmoKind,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// The model variable (a PDDL function or predicate); numeric and boolean MMOs.
    #[serde(default)]
    pub variable: Option<String>,
    /// Entities it is instantiated for; numeric and boolean MMOs.
    #[serde(default)]
    pub applies_to: Option<EntityClass>,
    /// Step per application; numeric MMOs (sign gives direction).
    #[serde(default)]
    pub delta: Option<f64>,
    /// Whether the variable takes integers; numeric MMOs.
    #[serde(default)]
    pub integer: bool,
    /// Bounds of the variable (numeric) or of the zone radius (zone).
    #[serde(default)]
    pub bounds: Option<Bounds>,
    /// Zone kind; zone MMOs.
    #[serde(default)]
    pub zone: Option<ZoneKind>,
    /// Cells per position step (row/column ±step); zone MMOs.
    #[serde(default)]
    pub position_step: Option<i64>,
    /// Radius step in cells; zone MMOs.
    #[serde(default)]
    pub radius_step: Option<f64>,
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
