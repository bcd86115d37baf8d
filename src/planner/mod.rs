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
mod request;
mod result;
pub mod search;
pub mod space;

use crate::pddl::check::{check_domain, check_problem, has_errors, CheckOptions};
use crate::pddl::ground::{FluentId, Grounded};
use crate::pddl::grounder::{ground, GroundOptions};
use crate::pddl::{Domain, Problem};

pub use heuristic::Heuristic;
pub use portfolio::{PortfolioResult, Stage};
pub use request::{
    time_limit, HeuristicKind, Limit, PlanError, PlanOptions, SearchKind, MAX_THREADS,
};
pub use result::{FoundPlan, Happening, Outcome, SearchResult, Stats};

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

#[cfg(test)]
mod tests {
    use super::*;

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
