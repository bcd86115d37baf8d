//! What a search returns: how it ended ([`Outcome`]), the plan it found ([`FoundPlan`],
//! its [`Happening`]s and the printed timed plan) and what it cost ([`Stats`]).
//!
//! Invariant: a found plan is built only by [`make_plan`] from the happenings on the path,
//! so the plan printed, validated and replayed is the one the search found.

use super::request::Limit;
use crate::pddl::ground::Grounded;
use crate::pddl::plan::{print_plan, Plan, PlanStep};
use crate::pddl::Span;
use std::time::Duration;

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

/// Build the timed plan from the path of happenings.
pub(super) fn make_plan(
    g: &Grounded,
    happenings: Vec<Happening>,
    delta: f64,
    end_k: u64,
) -> FoundPlan {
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
}
