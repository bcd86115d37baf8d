//! What a planning call asks for: [`PlanOptions`] (Δt, the search and heuristic, limits),
//! the limits that end a search ([`Limit`]) and why a call cannot start ([`PlanError`]).
//!
//! Invariant: plain data and validation only; below every search and heuristic file, so
//! they and the driver import it and it imports none of them.

use crate::pddl::Diagnostic;
use std::time::Duration;

/// The most `threads` a user may ask for: helpers beyond the machine's cores only add
/// synchronisation, and each one is a spawned thread.
pub const MAX_THREADS: usize = 256;

/// A wall-clock limit of `seconds` (finite and > 0, as callers check), saturating at
/// [`Duration::MAX`] for a limit too far to represent (`1e20` s) instead of panicking.
pub fn time_limit(seconds: f64) -> Duration {
    Duration::try_from_secs_f64(seconds).unwrap_or(Duration::MAX)
}

/// Options of one planning call.
#[derive(Debug, Clone)]
pub struct PlanOptions {
    /// Time step Δt (finite, > 0).
    pub delta: f64,
    /// Search algorithm.
    pub search: SearchKind,
    /// Heuristic (ignored by BFS and DFS).
    pub heuristic: HeuristicKind,
    /// Latest time a state may have (plan-time horizon); `None` = unbounded.
    pub horizon: Option<f64>,
    /// Most expansions; `None` = unbounded.
    pub node_limit: Option<u64>,
    /// Wall-clock limit of the search; `None` = unbounded. Ends a search, never orders one.
    pub time_limit: Option<Duration>,
    /// Estimated bytes the search may store (states, nodes, open list, hash table).
    pub memory_limit: Option<usize>,
    /// Duplicate detection: fluent values are quantised to buckets of width `epsilon`
    /// (`trunc(v / ε)`, toward zero); two states are duplicates iff their atoms are equal and every
    /// fluent falls in the same bucket. `0` compares exact bit patterns.
    pub epsilon: f64,
    /// Event rounds per cascade before the successor is discarded (the validator's default
    /// is 1000; keep them equal so that every plan validates).
    pub max_cascade_rounds: usize,
    /// Most layers the relaxed-reachability heuristics build per evaluation.
    pub max_relaxed_layers: usize,
    /// Threads that generate successors (BFS only; other searches use one). The result
    /// is the same for every value: only the wall-clock time changes (see
    /// [`parallel`]). 0 is taken as 1; callers taking it from a user bound it by
    /// [`MAX_THREADS`].
    pub threads: usize,
    /// Breadth-first search skips an action that comes before the one that made the
    /// state it expands (at the same time point) and commutes with it: the same states are
    /// reached in the same order, with fewer duplicate successors (docs/planner.md,
    /// "Commuting actions"). Other searches ignore it.
    pub prune_commuting: bool,
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            delta: 1.0,
            search: SearchKind::Gbfs,
            heuristic: HeuristicKind::Hadd,
            horizon: None,
            node_limit: None,
            time_limit: Some(Duration::from_secs(60)),
            memory_limit: Some(2 << 30),
            epsilon: 1e-9,
            max_cascade_rounds: 1000,
            max_relaxed_layers: 2000,
            threads: 1,
            prune_commuting: true,
        }
    }
}

/// Which limit ended a search.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limit {
    /// [`PlanOptions::node_limit`] expansions done.
    Nodes,
    /// [`PlanOptions::time_limit`] passed.
    Time,
    /// [`PlanOptions::memory_limit`] would be exceeded.
    Memory,
}

impl std::fmt::Display for Limit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Limit::Nodes => "node limit",
            Limit::Time => "time limit",
            Limit::Memory => "memory limit",
        })
    }
}

/// Search algorithm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SearchKind {
    /// Breadth-first (fewest steps; Nyx's default).
    Bfs,
    /// Depth-first (first successor first: actions in index order, then the wait).
    Dfs,
    /// Greedy best-first on h.
    Gbfs,
    /// A* on g + h.
    Astar,
    /// Weighted A* on g + w·h (w ≥ 1).
    WeightedAstar(f64),
}

impl SearchKind {
    /// Parse `bfs`, `dfs`, `gbfs`, `astar`, `wastar` (weight 2) or `wastar:W`.
    pub fn parse(s: &str) -> Option<SearchKind> {
        let s = s.trim().to_lowercase();
        match s.as_str() {
            "bfs" => Some(SearchKind::Bfs),
            "dfs" => Some(SearchKind::Dfs),
            "gbfs" => Some(SearchKind::Gbfs),
            "astar" | "a*" => Some(SearchKind::Astar),
            "wastar" | "wa*" => Some(SearchKind::WeightedAstar(2.0)),
            _ => s
                .strip_prefix("wastar:")
                .and_then(|w| w.parse::<f64>().ok())
                .map(SearchKind::WeightedAstar),
        }
    }

    pub(super) fn uses_heuristic(self) -> bool {
        !matches!(self, SearchKind::Bfs | SearchKind::Dfs)
    }
}

/// Built-in heuristics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HeuristicKind {
    /// 0 everywhere.
    Blind,
    /// Number of unsatisfied goal conjuncts.
    GoalCount,
    /// Interval relaxation, sum of the conjuncts' first layers.
    Hadd,
    /// Interval relaxation, first layer in which the whole goal is satisfiable.
    Hmax,
}

impl HeuristicKind {
    /// Parse `blind`, `goal_count` (or `goalcount`, `gc`), `hadd`, `hmax`.
    pub fn parse(s: &str) -> Option<HeuristicKind> {
        match s.trim().to_lowercase().replace('-', "_").as_str() {
            "blind" | "none" => Some(HeuristicKind::Blind),
            "goal_count" | "goalcount" | "gc" => Some(HeuristicKind::GoalCount),
            "hadd" | "h_add" => Some(HeuristicKind::Hadd),
            "hmax" | "h_max" => Some(HeuristicKind::Hmax),
            _ => None,
        }
    }
}

/// Why planning could not start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// Δt must be finite and > 0.
    #[error("time step Δt must be finite and > 0, got {0}")]
    BadDelta(f64),
    /// Another option is out of range.
    #[error("bad planner option: {0}")]
    BadOption(String),
    /// The domain or problem has errors.
    #[error("model errors:\n{}", .0.iter().map(|d| d.to_string()).collect::<Vec<_>>().join("\n"))]
    Model(Vec<Diagnostic>),
    /// Grounding failed.
    #[error("grounding failed: {0}")]
    Ground(Diagnostic),
    /// No fluent of that name (static functions are folded unless kept at grounding).
    #[error("no fluent {0} (name it in GroundOptions::keep_fluents to keep it changeable)")]
    UnknownFluent(String),
}
