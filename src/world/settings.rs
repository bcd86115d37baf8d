//! What an experiment asks of an agent, whatever its domain: which agent flies
//! (`AgentKind`), when a novelty starts (`Onset`), how inconsistency is scored and
//! thresholded, and the planner's and the repair's settings. The experiment schema
//! (`config::experiment`) is made of these; the agents read them as typed values.
//!
//! Invariants: plain data with serde derives and defaults (documented key by key in
//! docs/config.md); no I/O, no checks beyond the types (`config::validate` checks ranges).

use serde::{Deserialize, Serialize};

use super::preset::Fidelity;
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
/// own (each implements the planner's `Heuristic` trait).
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
    /// The domain's own heuristic (the military domain's `agent::heuristic`).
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

/// Strength distribution: x ~ TN(mean, sd, min, max); `round` for integer parameters
/// (half away from zero, clamped ≥ 1); `fixed` pins x (tests, ablations).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Strength {
    /// The parameter it sets (must match the variant).
    pub param: String,
    /// Unit, for reports.
    pub unit: String,
    /// Mean of the underlying normal.
    pub mean: f64,
    /// Standard deviation (> 0).
    pub sd: f64,
    /// Lower truncation bound.
    pub min: f64,
    /// Upper truncation bound.
    pub max: f64,
    /// Round to an integer parameter.
    #[serde(default)]
    pub round: bool,
    /// A fixed strength instead of a draw (must lie in [min, max]).
    #[serde(default)]
    pub fixed: Option<f64>,
}

impl Strength {
    /// Whether `x` may be a fixed strength: finite and within `[min, max]`.
    pub fn admits(&self, x: f64) -> bool {
        x.is_finite() && self.min <= x && x <= self.max
    }

    /// The applied parameter for raw strength `x`.
    pub fn applied(&self, x: f64) -> f64 {
        if self.round {
            round_half_away(x).max(1.0)
        } else {
            x
        }
    }
}

/// Round half away from zero (SIMULATION.md §5: integer novelty parameters); `rng`
/// re-exports it for the samplers.
pub fn round_half_away(x: f64) -> f64 {
    libm::round(x)
}
