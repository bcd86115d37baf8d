//! The experiment file schema (experiments/*.yaml): the campaign matrix and the agent's
//! settings. Documented key by key in docs/config.md; every struct denies unknown keys.
//!
//! Defaults here are the experiment-level defaults the issue and the paper name (20
//! battles, onset U{3..12}, weights 10/10/1/1/1). Simulator numbers never live here: they
//! are in the domain's scenario and preset files.

use serde::{Deserialize, Serialize};

pub use crate::world::settings::{
    AgentKind, FidelityThresholds, HeuristicSetting, InconsistencySettings, InconsistencyVariant,
    MovementThreshold, MovementThresholds, Onset, PlannerSettings, RepairSettings, Search, Weights,
};
use crate::world::Fidelity;

/// An experiment file as written (before references are resolved).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentFile {
    /// Short name; names the default output directory.
    pub name: String,
    /// Free text for the report.
    #[serde(default)]
    pub description: String,
    /// The campaign seed (root of every random draw).
    pub seed: u64,
    /// Trials (campaigns) per matrix cell.
    #[serde(default = "default_trials")]
    pub trials: u32,
    /// Battles per campaign.
    #[serde(default = "default_battles")]
    pub battles: u32,
    /// Injection-battle distribution; overrides each novelty's `onset` when given.
    #[serde(default)]
    pub injection: Option<Onset>,
    /// Fidelity presets to run.
    #[serde(default = "default_fidelities")]
    pub fidelities: Vec<Fidelity>,
    /// Agents to run.
    #[serde(default = "default_agents")]
    pub agents: Vec<AgentKind>,
    /// Novelties: a path to a novelty file, `none` (a control campaign), or an inline
    /// novelty mapping (which may `extends:` a novelty file).
    pub novelties: Vec<yaml_serde::Value>,
    /// The domain folder (holding domain.yaml).
    pub domain: String,
    /// A scenario file that replaces the domain's (another battlefield for the same
    /// domain; a sweep axis over battlefields).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scenario: Option<String>,
    /// Fixes every novelty's raw strength x at this value instead of drawing it (a
    /// dose-response axis); it must lie in each novelty's `[min, max]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strength: Option<f64>,
    /// Which MMOs the repair may use.
    #[serde(default)]
    pub mmo: MmoSelection,
    /// Inconsistency checking.
    #[serde(default)]
    pub inconsistency: InconsistencySettings,
    /// The PDDL+ planner.
    #[serde(default)]
    pub planner: PlannerSettings,
    /// Meta-model repair.
    #[serde(default)]
    pub repair: RepairSettings,
    /// Where results go.
    #[serde(default)]
    pub output: OutputSettings,
    /// What the report shows.
    #[serde(default)]
    pub report: ReportSettings,
}

fn default_trials() -> u32 {
    1
}
fn default_battles() -> u32 {
    20
}
fn default_fidelities() -> Vec<Fidelity> {
    vec![Fidelity::Medium, Fidelity::High]
}
fn default_agents() -> Vec<AgentKind> {
    vec![AgentKind::Baseline, AgentKind::Hydra]
}

/// The MMO set used by repair.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MmoSelection {
    /// An MMO file; default: the domain's `mmo` file.
    #[serde(default)]
    pub file: Option<String>,
    /// Only these MMO ids; default: all of the file.
    #[serde(default)]
    pub only: Option<Vec<String>>,
}

/// Output settings.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSettings {
    /// Output directory, relative to the working directory; default `results/<name>`.
    #[serde(default)]
    pub dir: Option<String>,
}

/// Report settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReportSettings {
    /// Show the paper's published values beside ours.
    #[serde(default = "yes")]
    pub paper_values: bool,
    /// Write SVG plots.
    #[serde(default = "yes")]
    pub plots: bool,
}

fn yes() -> bool {
    true
}

impl Default for ReportSettings {
    fn default() -> Self {
        ReportSettings {
            paper_values: true,
            plots: true,
        }
    }
}
