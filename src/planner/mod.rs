//! A PDDL+ planner under discretised time, in the manner of Nyx: forward search over
//! (time, atoms, fluents) states where actions are instantaneous happenings and a
//! time-passing step integrates the active processes over Δt and then fires events.
//!
//! Owns: the search space ([`space`]: successor generation that mirrors
//! [`crate::pddl::validate`] step for step, so every plan found validates), the search
//! algorithms ([`search`]: BFS, DFS, GBFS, A*, weighted A* with duplicate detection and
//! node/time/memory limits), the heuristics ([`heuristic`]: goal count, an interval-based
//! numeric relaxation that treats time passing as a relaxed action, and a trait for a
//! domain-supplied heuristic), and the result types (timed plan + statistics).
//!
//! Invariants: same model and options ⇒ same plan (ties are broken by insertion order; no
//! hash-map iteration order reaches a decision; wall-clock time only ends a search, it never
//! orders one). Nothing here panics on input; limits end a search with
//! [`Outcome::LimitReached`], never with an out-of-memory abort.
//!
//! Must not know: YAML, simulators, experiments. It uses only `crate::pddl`. See
//! docs/planner.md for the full statement of the semantics.

mod driver;
pub mod engine;
pub mod heuristic;
pub mod parallel;
pub mod portfolio;
pub mod search;
pub mod space;

use crate::pddl::check::{check_domain, check_problem, has_errors, CheckOptions};
use crate::pddl::ground::{FluentId, Grounded};
use crate::pddl::grounder::{ground, GroundOptions};
use crate::pddl::plan::{print_plan, Plan, PlanStep};
use crate::pddl::{Diagnostic, Domain, Problem, Span};
use std::time::Duration;

pub use heuristic::{Heuristic, HeuristicKind};
pub use portfolio::{PortfolioResult, Stage};
pub use search::SearchKind;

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

/// One step of a found plan: an action at a time point, or letting Δt pass.
#[derive(Debug, Clone, PartialEq)]
pub enum Happening {
    /// Ground action (index into [`Grounded::actions`]) applied at `time`.
    Action {
        /// Index into [`Grounded::actions`].
        action: usize,
        /// Time point.
        time: f64,
    },
    /// Time passes from `time` to `time + Δt`.
    Wait {
        /// Time before the step.
        time: f64,
    },
}

/// A plan found by the search.
#[derive(Debug, Clone, PartialEq)]
pub struct FoundPlan {
    /// Every successor on the path, waits included.
    pub happenings: Vec<Happening>,
    /// The timed plan (actions with `[0]` durations, and `@planend` if the goal is reached
    /// by letting time pass after the last action).
    pub plan: Plan,
    /// Time at which the goal holds.
    pub makespan: f64,
}

impl FoundPlan {
    /// Number of actions.
    pub fn actions(&self) -> usize {
        self.plan.steps.len()
    }

    /// Number of search steps (actions + waits).
    pub fn length(&self) -> usize {
        self.happenings.len()
    }

    /// The plan in the Nyx/ENHSP text format read by [`crate::pddl::plan::parse_plan`].
    pub fn text(&self) -> String {
        print_plan(&self.plan)
    }
}

/// How a search ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// A plan reaching the goal.
    Solved(FoundPlan),
    /// The reachable state space (within the horizon, modulo ε-duplicates) was exhausted, or
    /// the heuristic proved every frontier state a dead end: no plan exists.
    Unsolvable,
    /// No plan within limits.
    LimitReached(Limit),
}

/// Search statistics.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Stats {
    /// States expanded.
    pub expanded: u64,
    /// Successors generated (before duplicate detection).
    pub generated: u64,
    /// Heuristic evaluations.
    pub evaluated: u64,
    /// Successors dropped as duplicates.
    pub duplicates: u64,
    /// Successors dropped because an event cascade did not settle or effects conflicted.
    pub failed_successors: u64,
    /// Successors not generated because they commute with the happening before them
    /// ([`PlanOptions::prune_commuting`]): each is a state reached another way.
    pub pruned: u64,
    /// Distinct states stored.
    pub stored: u64,
    /// Estimated bytes in use at the end.
    pub memory_bytes: usize,
    /// Wall-clock time of the search (without grounding).
    pub search_time: Duration,
    /// Heuristic value of the initial state (`None` if none was used or a dead end).
    pub initial_h: Option<f64>,
    /// The heuristic's counted work ([`Heuristic::work`]) during the search.
    pub heuristic_work: u64,
}

impl Stats {
    /// Expansions per second of search time.
    pub fn expansions_per_second(&self) -> f64 {
        let s = self.search_time.as_secs_f64();
        if s > 0.0 {
            self.expanded as f64 / s
        } else {
            0.0
        }
    }
}

/// Result of [`Planner::plan`].
#[derive(Debug, Clone, PartialEq)]
pub struct SearchResult {
    /// How the search ended.
    pub outcome: Outcome,
    /// What it cost.
    pub stats: Stats,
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

/// A grounded problem ready to be planned many times: ground once, then change initial
/// fluent values and re-plan without re-parsing.
#[derive(Debug, Clone)]
pub struct Planner {
    grounded: Grounded,
}

impl Planner {
    /// Plan on an already grounded model.
    pub fn new(grounded: Grounded) -> Planner {
        Planner { grounded }
    }

    /// Check and ground `domain` + `problem`.
    pub fn from_model(
        domain: &Domain,
        problem: &Problem,
        opts: &GroundOptions,
    ) -> Result<Planner, PlanError> {
        let mut diags = check_domain(domain, CheckOptions::default());
        diags.extend(check_problem(domain, problem, CheckOptions::default()));
        if has_errors(&diags) {
            return Err(PlanError::Model(diags));
        }
        let grounded = ground(domain, problem, opts).map_err(PlanError::Ground)?;
        Ok(Planner { grounded })
    }

    /// The grounded model.
    pub fn grounded(&self) -> &Grounded {
        &self.grounded
    }

    /// Change the initial value of fluent `id`; `false` if out of range.
    pub fn set_initial_fluent(&mut self, id: FluentId, value: f64) -> bool {
        self.grounded.set_initial_fluent(id, value)
    }

    /// Change the initial value of fluent `(symbol args...)`.
    pub fn set_initial_value(
        &mut self,
        symbol: &str,
        args: &[&str],
        value: f64,
    ) -> Result<(), PlanError> {
        match self.grounded.fluent_id(symbol, args) {
            Some(id) if self.grounded.set_initial_fluent(id, value) => Ok(()),
            _ => Err(PlanError::UnknownFluent(format!(
                "({symbol}{})",
                args.iter().map(|a| format!(" {a}")).collect::<String>()
            ))),
        }
    }

    /// Search for a plan with a built-in heuristic.
    pub fn plan(&self, opts: &PlanOptions) -> Result<SearchResult, PlanError> {
        validate_options(opts)?;
        let mut h = heuristic::build(opts.heuristic, &self.grounded, opts);
        driver::run(&self.grounded, opts, h.as_mut())
    }

    /// Search for a plan with a portfolio: `stages` one after the other
    /// ([`portfolio::DEFAULT`] is `hydra-exp plan`'s default). `opts.search` and
    /// `opts.heuristic` are ignored; `opts.node_limit` bounds all stages together and
    /// `opts.time_limit` is one deadline for all of them.
    pub fn plan_portfolio(
        &self,
        opts: &PlanOptions,
        stages: &[Stage],
    ) -> Result<PortfolioResult, PlanError> {
        validate_options(opts)?;
        for st in stages {
            validate_options(&PlanOptions {
                search: st.search,
                ..opts.clone()
            })?;
        }
        portfolio::run(&self.grounded, opts, stages)
    }

    /// Search for a plan with a domain-supplied heuristic (used by GBFS, A*, weighted A*;
    /// `opts.heuristic` is ignored).
    pub fn plan_with(
        &self,
        opts: &PlanOptions,
        h: &mut dyn Heuristic,
    ) -> Result<SearchResult, PlanError> {
        validate_options(opts)?;
        driver::run(&self.grounded, opts, h)
    }
}

fn validate_options(opts: &PlanOptions) -> Result<(), PlanError> {
    if !(opts.delta.is_finite() && opts.delta > 0.0) {
        return Err(PlanError::BadDelta(opts.delta));
    }
    if !(opts.epsilon.is_finite() && opts.epsilon >= 0.0) {
        return Err(PlanError::BadOption(format!(
            "epsilon must be finite and >= 0, got {}",
            opts.epsilon
        )));
    }
    if let Some(h) = opts.horizon {
        if h.is_nan() || h < 0.0 {
            return Err(PlanError::BadOption(format!(
                "horizon must be >= 0, got {h}"
            )));
        }
    }
    if let SearchKind::WeightedAstar(w) = opts.search {
        if !(w.is_finite() && w >= 1.0) {
            return Err(PlanError::BadOption(format!(
                "weighted A* weight must be finite and >= 1, got {w}"
            )));
        }
    }
    Ok(())
}

/// Build the timed plan from the path of happenings.
fn make_plan(g: &Grounded, happenings: Vec<Happening>, delta: f64, end_k: u64) -> FoundPlan {
    let mut plan = Plan::default();
    for h in &happenings {
        if let Happening::Action { action, time } = h {
            if let Some(op) = g.actions.get(*action) {
                plan.steps.push(PlanStep {
                    time: clean_time(*time, delta),
                    name: op.name.clone(),
                    args: op.args.clone(),
                    duration: Some(0.0),
                    span: Span::synthetic(),
                });
            }
        }
    }
    let makespan = clean_time(end_k as f64 * delta, delta);
    // The validator checks the goal at the last happening unless `@planend` says later.
    if matches!(happenings.last(), Some(Happening::Wait { .. })) {
        plan.end_time = Some(makespan);
    }
    FoundPlan {
        happenings,
        plan,
        makespan,
    }
}

/// `k·Δt` printed without floating-point noise (`30.900000000000002` → `30.9`) when the
/// shorter decimal still denotes the same grid point: the validator maps a time to the grid
/// index `round(t / Δt)`, so the plan means exactly the same happenings.
fn clean_time(t: f64, delta: f64) -> f64 {
    let short: f64 = format!("{t:.9}").parse().unwrap_or(t);
    if (short / delta).round() == (t / delta).round() && (short - t).abs() <= 1e-7 * delta {
        short
    } else {
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_are_printed_without_noise_but_on_the_same_grid_point() {
        let t = 309.0 * 0.1;
        assert_eq!(t, 30.900000000000002);
        assert_eq!(clean_time(t, 0.1), 30.9);
        assert_eq!(clean_time(3.0, 1.0), 3.0);
        // A step too fine for 9 decimals keeps the exact value.
        let tiny = 7.0 * 1e-12;
        assert_eq!(clean_time(tiny, 1e-12), tiny);
    }

    #[test]
    fn options_are_checked() {
        let mut o = PlanOptions::default();
        assert!(validate_options(&o).is_ok());
        o.horizon = Some(-1.0);
        assert!(matches!(validate_options(&o), Err(PlanError::BadOption(_))));
        o.horizon = None;
        o.delta = 0.0;
        assert_eq!(validate_options(&o), Err(PlanError::BadDelta(0.0)));
    }

    #[test]
    fn names_parse() {
        assert_eq!(SearchKind::parse("A*"), Some(SearchKind::Astar));
        assert_eq!(
            SearchKind::parse("wastar:3"),
            Some(SearchKind::WeightedAstar(3.0))
        );
        assert_eq!(SearchKind::parse("beam"), None);
        assert_eq!(
            HeuristicKind::parse("goal-count"),
            Some(HeuristicKind::GoalCount)
        );
        assert_eq!(HeuristicKind::parse("hff"), None);
    }
}
