//! CartPole's planning step ([`PlanningModel`]): the state the controller plans from
//! (observed, or predicted past the pushes already committed) and the push in force become
//! one replanning step's PDDL+ problem ([`problem_text`]: the model's constants, the
//! horizon and the planning limits), and a plan becomes the push of each of its steps:
//! `push_left` / `push_right` switch the push, every wait of τ is one step under it.
//!
//! Invariant: reads the model, the snapshot and the plan only.

use super::dynamics::{Physics, State};
use super::env::Action;
use super::problem::{problem_text, Horizon, PlanLimits, Snapshot};
use crate::domains::planning::PlanningModel;
use crate::pddl::Grounded;
use crate::planner::{FoundPlan, Happening};

/// The planning step of one set of constants over one horizon.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepPlanning {
    /// The constants the problem is written with.
    pub model: Physics,
    /// Steps the pole must stay up, and τ.
    pub horizon: Horizon,
    /// Where the planning model's run ends with `(fallen)`.
    pub limits: PlanLimits,
}

impl StepPlanning {
    /// The snapshot of a fresh episode: the cart at rest in the middle, pushing right (the
    /// controller's first push), for checks that need a situation before any observation.
    pub fn at_rest() -> Snapshot {
        Snapshot {
            state: State {
                x: 0.0,
                x_dot: 0.0,
                theta: 0.0,
                theta_dot: 0.0,
            },
            push: Action::Right,
        }
    }
}

impl PlanningModel for StepPlanning {
    type Situation = Snapshot;
    type Commands = Vec<Action>;

    fn problem_file(&self) -> &str {
        "cartpole-step.pddl"
    }

    fn problem_text(&self, now: &Snapshot) -> String {
        problem_text(now, &self.model, &self.horizon, &self.limits)
    }

    fn command_actions(&self) -> &[(&'static str, usize)] {
        &[("push_left", 0), ("push_right", 0)]
    }

    fn commands(&self, now: &Snapshot, grounded: &Grounded, plan: &FoundPlan) -> Vec<Action> {
        let left = grounded.action_index("push_left", &[]);
        let right = grounded.action_index("push_right", &[]);
        let mut push = now.push;
        let mut steps = Vec::new();
        for h in &plan.happenings {
            match *h {
                Happening::Action { action, .. } if Some(action) == left => push = Action::Left,
                Happening::Action { action, .. } if Some(action) == right => push = Action::Right,
                Happening::Action { .. } => {}
                Happening::Wait { .. } => steps.push(push),
            }
        }
        steps
    }
}
