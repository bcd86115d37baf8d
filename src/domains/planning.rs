//! The planning step every domain plug-in gives HYDRA (docs/domains.md, "What a plug-in
//! provides"): what the agent knows at a decision point becomes a PDDL+ problem (the
//! observation is its initial state), and a plan found for that problem becomes the
//! domain's commands. [`PlanningModel`] is that pair for one plug-in: the battlefield's
//! (`military::agent::planning::BattlePlanning`: the belief → the battle's problem, a plan
//! → the mission each aircraft flies) and CartPole's
//! (`cartpole::planning::StepPlanning`: the observed state → one replanning step's problem,
//! a plan → the push of each step). Each plug-in's agent plans through its model, and
//! [`check`] is the plug-in-independent check `validate` runs on a domain folder before any
//! run: the folder's PDDL+ domain has every action the commands are read from, and the
//! problem the plug-in writes from the folder's prior parses and grounds against it.
//!
//! Invariants: a planning model writes problems and reads plans; it runs no simulator and
//! reads no ground truth. Problems and the check are pure functions of the model, the
//! situation and the domain.

use crate::pddl::ast::OperatorKind;
use crate::pddl::{self, Domain, GroundOptions, Grounded};
use crate::planner::FoundPlan;

/// One plug-in's planning step: problems from situations, commands from plans.
pub trait PlanningModel {
    /// What the agent plans from: its model of the domain with what it observed.
    type Situation;
    /// What a plan becomes: what the agent sends the simulator.
    type Commands;

    /// The name the problem text is parsed and reported under.
    fn problem_file(&self) -> &str;

    /// The problem's text: its objects, the initial state from `s`, and the goal.
    fn problem_text(&self, s: &Self::Situation) -> String;

    /// The actions commands are read from, as (name, parameters): a domain without one of
    /// them could be planned on but never acted on.
    fn command_actions(&self) -> &[(&'static str, usize)];

    /// The commands of `plan`, a plan for `s`'s problem grounded as `grounded`.
    fn commands(
        &self,
        s: &Self::Situation,
        grounded: &Grounded,
        plan: &FoundPlan,
    ) -> Self::Commands;
}

/// Why a domain cannot serve a plug-in's planning step.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanningError {
    /// The domain lacks an action the commands are read from.
    #[error(
        "the domain has no action `{name}` with {arity} parameter(s); commands are read from it"
    )]
    MissingAction {
        /// The action's name.
        name: String,
        /// Its parameters.
        arity: usize,
    },
    /// The problem the plug-in writes does not parse or ground against the domain (the
    /// diagnostics, rendered).
    #[error("the problem the plug-in writes does not fit the domain: {0}")]
    Problem(String),
}

/// The problem of `s`, parsed.
pub fn problem<M: PlanningModel>(m: &M, s: &M::Situation) -> Result<pddl::Problem, PlanningError> {
    pddl::parse_problem(&m.problem_text(s), m.problem_file())
        .map_err(|d| PlanningError::Problem(d.to_string()))
}

/// Checks that `domain` serves `m`: it declares every command action (by name and number
/// of parameters), and the problem of `s` parses and grounds against it. Returns the
/// grounding.
pub fn check<M: PlanningModel>(
    m: &M,
    s: &M::Situation,
    domain: &Domain,
) -> Result<Grounded, PlanningError> {
    for &(name, arity) in m.command_actions() {
        let declared = domain.operators.iter().any(|o| {
            o.kind == OperatorKind::Action && o.name.text == name && o.params.len() == arity
        });
        if !declared {
            return Err(PlanningError::MissingAction {
                name: name.to_string(),
                arity,
            });
        }
    }
    let p = problem(m, s)?;
    pddl::ground(domain, &p, &GroundOptions::default())
        .map_err(|d| PlanningError::Problem(d.to_string()))
}
