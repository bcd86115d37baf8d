//! The experiment file schema (experiments/*.yaml): the campaign matrix and the agent's
//! settings. Documented key by key in docs/config.md; every struct denies unknown keys.
//!
//! Defaults here are the experiment-level defaults the issue and the paper name (20
//! battles, onset U{3..12}, weights 10/10/1/1/1). Simulator numbers never live here: they
//! are in the domain's scenario and preset files.

use serde::{Deserialize, Serialize};

use crate::world::Fidelity;

/// Which agent flies the campaign.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AgentKind {
    /// The same stack, never detects or repairs.
    Baseline,
    /// Detects novelty when C > T and repairs its model.
    Hydra,
    /// Given the true novelty's effect on its model: an upper bound.
    Oracle,
}

impl AgentKind {
    /// Every agent.
    pub const ALL: [AgentKind; 3] = [AgentKind::Baseline, AgentKind::Hydra, AgentKind::Oracle];

    /// The agent of a name, if it is one.
    pub fn parse(name: &str) -> Option<Self> {
        AgentKind::ALL.into_iter().find(|a| a.name() == name)
    }

    /// The name used in YAML, Parquet and reports.
    pub fn name(self) -> &'static str {
        match self {
            AgentKind::Baseline => "baseline",
            AgentKind::Hydra => "hydra",
            AgentKind::Oracle => "oracle",
        }
    }
}

/// The onset (injection battle) distribution: t_N ~ U{min..=max}.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Onset {
    /// Earliest injection battle (0-based).
    pub min: u32,
    /// Latest injection battle (0-based, inclusive).
    pub max: u32,
}

impl Default for Onset {
    fn default() -> Self {
        Onset { min: 3, max: 12 }
    }
}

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

/// Which inconsistency score the checker computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InconsistencyVariant {
    /// The paper's terminal-state variant.
    Terminal,
    /// The full discounted trajectory (γ per step).
    Trajectory,
}

/// Inconsistency checking (paper, "Inconsistency Checking").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InconsistencySettings {
    /// Terminal-state or discounted-trajectory score.
    #[serde(default = "default_variant")]
    pub variant: InconsistencyVariant,
    /// Discount γ, 0 < γ < 1 (used by the trajectory variant).
    #[serde(default = "default_gamma")]
    pub gamma: f64,
    /// Novelty is declared when C > threshold.
    #[serde(default = "default_threshold")]
    pub threshold: f64,
    /// Per-fidelity thresholds replacing `threshold` (a score whose noise floor differs by
    /// orders of magnitude between the presets, as CartPole's does).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thresholds: Option<FidelityThresholds>,
    /// Weights per observed variable.
    #[serde(default)]
    pub weights: Weights,
    /// The weak-fault Δxy location check, per fidelity.
    #[serde(default)]
    pub movement: MovementThresholds,
}

/// A threshold per fidelity preset.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FidelityThresholds {
    /// Medium fidelity's T.
    pub medium: f64,
    /// High fidelity's T.
    pub high: f64,
}

impl InconsistencySettings {
    /// The threshold T of runs on `fidelity`: `thresholds`' entry, else `threshold`.
    pub fn threshold_for(&self, fidelity: Fidelity) -> f64 {
        match (self.thresholds, fidelity) {
            (Some(t), Fidelity::Medium) => t.medium,
            (Some(t), Fidelity::High) => t.high,
            (None, _) => self.threshold,
        }
    }
}

fn default_variant() -> InconsistencyVariant {
    InconsistencyVariant::Terminal
}
fn default_gamma() -> f64 {
    0.9
}
fn default_threshold() -> f64 {
    0.5
}

impl Default for InconsistencySettings {
    fn default() -> Self {
        InconsistencySettings {
            variant: default_variant(),
            gamma: default_gamma(),
            threshold: default_threshold(),
            thresholds: None,
            weights: Weights::default(),
            movement: MovementThresholds::default(),
        }
    }
}

/// Weights of the terminal-state components (SIMULATION.md §6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Weights {
    /// Per aircraft whose destroyed status differs from the model.
    #[serde(default = "ten")]
    pub aircraft_status: f64,
    /// The movement fault (some aircraft with Δxy > τ_xy).
    #[serde(default = "ten")]
    pub aircraft_location: f64,
    /// Per HP of difference in an enemy entity's remaining HP.
    #[serde(default = "one")]
    pub enemy_status: f64,
    /// Per protected entity in the news report the model did not expect.
    #[serde(default = "one")]
    pub news_report: f64,
    /// Per known neutral whose status differs from the model.
    #[serde(default = "one")]
    pub neutral_status: f64,
}

fn ten() -> f64 {
    10.0
}
fn one() -> f64 {
    1.0
}

impl Default for Weights {
    fn default() -> Self {
        Weights {
            aircraft_status: 10.0,
            aircraft_location: 10.0,
            enemy_status: 1.0,
            news_report: 1.0,
            neutral_status: 1.0,
        }
    }
}

impl Weights {
    /// (observed variable, weight) pairs in a fixed order.
    pub fn entries(&self) -> [(&'static str, f64); 5] {
        [
            ("aircraft_status", self.aircraft_status),
            ("aircraft_location", self.aircraft_location),
            ("enemy_status", self.enemy_status),
            ("news_report", self.news_report),
            ("neutral_status", self.neutral_status),
        ]
    }
}

/// τ_xy = max(min, max pre-novelty Δxy + margin), in cells (1 cell = 10 km in HF).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MovementThreshold {
    /// τ_min in cells.
    pub min: f64,
    /// Margin over the largest pre-novelty Δxy, in cells.
    pub margin: f64,
}

/// Movement thresholds per fidelity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MovementThresholds {
    /// Medium fidelity (default 1 cell, margin 0.5).
    #[serde(default = "mf_movement")]
    pub medium: MovementThreshold,
    /// High fidelity (default 0.2 cells = 2 km, margin 0.1 = 1 km).
    #[serde(default = "hf_movement")]
    pub high: MovementThreshold,
}

fn mf_movement() -> MovementThreshold {
    MovementThreshold {
        min: 1.0,
        margin: 0.5,
    }
}
fn hf_movement() -> MovementThreshold {
    MovementThreshold {
        min: 0.2,
        margin: 0.1,
    }
}

impl Default for MovementThresholds {
    fn default() -> Self {
        MovementThresholds {
            medium: mf_movement(),
            high: hf_movement(),
        }
    }
}

/// Planner search algorithm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Search {
    /// Breadth-first.
    Bfs,
    /// Greedy best-first.
    Gbfs,
    /// A*.
    Astar,
    /// Weighted A* (see `weight`).
    Wastar,
}

/// The `planner.heuristic` setting: one of the planner's general heuristics, or the domain's
/// own (each implements the planner's [`Heuristic`](crate::planner::heuristic::Heuristic) trait).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HeuristicSetting {
    /// 0 everywhere (breadth-first order under GBFS).
    Blind,
    /// Number of unsatisfied goal conditions.
    GoalCount,
    /// Numeric relaxed-plan h_add.
    Hadd,
    /// Numeric relaxed-plan h_max.
    Hmax,
    /// The domain's own heuristic (`agent::heuristic`, the military domain's).
    Domain,
}

/// PDDL+ planner settings. Inside campaigns only node counts limit search, so outcomes
/// do not depend on the machine; `timeout_s` is a safety net recorded as a failure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerSettings {
    /// Time step Δt of the discretisation (model time units: 1 = one MF tick).
    #[serde(default = "default_delta_t")]
    pub delta_t: f64,
    /// Search algorithm.
    #[serde(default = "default_search")]
    pub search: Search,
    /// The heuristic (`domain` by default).
    #[serde(default = "default_heuristic")]
    pub heuristic: HeuristicSetting,
    /// Weight for weighted A*.
    #[serde(default = "default_weight")]
    pub weight: f64,
    /// Node (expansion) limit.
    #[serde(default = "default_max_nodes")]
    pub max_nodes: u64,
    /// Wall-clock safety net in seconds.
    #[serde(default = "default_timeout")]
    pub timeout_s: f64,
    /// Memory limit in MiB for the search's open and closed lists.
    #[serde(default = "default_memory")]
    pub max_memory_mb: u64,
    /// Optional plan-time horizon (model time units).
    #[serde(default)]
    pub horizon: Option<f64>,
}

fn default_delta_t() -> f64 {
    1.0
}
fn default_search() -> Search {
    Search::Gbfs
}
fn default_heuristic() -> HeuristicSetting {
    HeuristicSetting::Domain
}
fn default_weight() -> f64 {
    2.0
}
fn default_max_nodes() -> u64 {
    200_000
}
fn default_timeout() -> f64 {
    60.0
}
fn default_memory() -> u64 {
    2048
}

impl Default for PlannerSettings {
    fn default() -> Self {
        PlannerSettings {
            delta_t: default_delta_t(),
            search: default_search(),
            heuristic: default_heuristic(),
            weight: default_weight(),
            max_nodes: default_max_nodes(),
            timeout_s: default_timeout(),
            max_memory_mb: default_memory(),
            horizon: None,
        }
    }
}

/// Meta-model repair settings (paper, Algorithm 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RepairSettings {
    /// Budget: candidate models evaluated per repair (never seconds).
    #[serde(default = "default_budget")]
    pub budget: u32,
    /// Longest MMO sequence considered.
    #[serde(default = "default_depth")]
    pub max_depth: u32,
}

fn default_budget() -> u32 {
    200
}
fn default_depth() -> u32 {
    3
}

impl Default for RepairSettings {
    fn default() -> Self {
        RepairSettings {
            budget: default_budget(),
            max_depth: default_depth(),
        }
    }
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
