//! CartPole's PDDL+: the domain (domains/cartpole/domain.pddl, compiled in) and the
//! problem of one replanning step, from an observed state, the push in effect, the agent's
//! model constants, a horizon and the planning limits.
//!
//! Invariants: a pure function of its inputs; numbers are printed with Rust's shortest
//! round-trip form (no exponent), so parsing the text gives back the very doubles; the
//! goal's clock threshold is half a step before `steps·τ`, so the clock summed over
//! `steps` waits of τ meets it whatever the rounding of the sum, and no earlier step does.

use super::dynamics::{Physics, State};
use super::env::Action;
use std::fmt::Write;

/// The CartPole PDDL+ domain (domains/cartpole/domain.pddl, compiled in).
pub const DOMAIN_PDDL: &str = include_str!("../../../domains/cartpole/domain.pddl");

/// Where the planning model's run ends with `(fallen)`: tighter than the episode's limits,
/// so that a plan keeps a margin the model's errors can eat into.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanLimits {
    /// |θ| beyond this (rad).
    pub theta: f64,
    /// |x| beyond this (m).
    pub x: f64,
    /// The goal's bound on the cart's position extrapolated `lookahead` seconds ahead,
    /// |x + lookahead·ẋ| at the horizon (m): a plan must leave the cart heading back
    /// towards the centre, which a horizon of a fraction of a second cannot see otherwise.
    pub x_goal: f64,
    /// The extrapolation time of `x_goal` (s).
    pub lookahead: f64,
}

/// What a replanning step plans from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Snapshot {
    /// The (observed) state.
    pub state: State,
    /// The push applied on the last step (the plan may switch it at time 0).
    pub push: Action,
}

/// The horizon of a plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Horizon {
    /// Steps the pole must stay up.
    pub steps: u32,
    /// Seconds per step (the planner's Δt).
    pub tau: f64,
}

impl Horizon {
    /// The goal's clock threshold, `(steps − ½)·τ`.
    pub fn threshold(&self) -> f64 {
        (f64::from(self.steps) - 0.5) * self.tau
    }
}

/// The problem text.
pub fn problem_text(
    now: &Snapshot,
    model: &Physics,
    horizon: &Horizon,
    limits: &PlanLimits,
) -> String {
    let s = &now.state;
    let values: [(&str, f64); 15] = [
        ("x", s.x),
        ("x_dot", s.x_dot),
        ("theta", s.theta),
        ("theta_dot", s.theta_dot),
        ("force", now.push.force(model.force_mag)),
        ("clock", 0.0),
        ("horizon", horizon.threshold()),
        ("gravity", model.gravity),
        ("masscart", model.masscart),
        ("masspole", model.masspole),
        ("length", model.length),
        ("force_mag", model.force_mag),
        ("friction", model.friction),
        ("theta_limit", limits.theta),
        ("x_limit", limits.x),
    ];
    let mut t = String::from("(define (problem cartpole-step)\n  (:domain cartpole)\n  (:init\n");
    for (name, v) in values {
        let _ = writeln!(t, "    (= ({name}) {v})");
    }
    let _ = write!(
        t,
        "  )\n  (:goal (and (not (fallen)) (>= (clock) (horizon))\n    \
         (<= (+ (x) (* {la} (x_dot))) {xg}) (>= (+ (x) (* {la} (x_dot))) {nxg})))\n)\n",
        la = limits.lookahead,
        xg = limits.x_goal,
        nxg = -limits.x_goal,
    );
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pddl::{parse_domain, parse_problem, Problem};

    fn parsed(text: &str) -> Problem {
        parse_problem(text, "step.pddl").unwrap_or_else(|d| panic!("{d}"))
    }

    #[test]
    fn the_text_parses_against_the_domain_with_exact_values() {
        let domain = parse_domain(DOMAIN_PDDL, "domain.pddl").unwrap();
        let now = Snapshot {
            state: State {
                x: -0.012_345_678_901_234_567,
                x_dot: 1e-7,
                theta: 0.1,
                theta_dot: -3.0,
            },
            push: Action::Left,
        };
        let text = problem_text(
            &now,
            &Physics::GYMNASIUM,
            &Horizon {
                steps: 10,
                tau: 0.02,
            },
            &PlanLimits {
                theta: 0.1,
                x: 2.0,
                x_goal: 1.0,
                lookahead: 1.0,
            },
        );
        assert!(text.contains("(= (force) -10)"), "{text}");
        assert!(text.contains("(= (horizon) 0.19)"), "{text}");
        let p = parsed(&text);
        let diags = crate::pddl::check::check_problem(&domain, &p, Default::default());
        assert!(!crate::pddl::check::has_errors(&diags), "{diags:?}");
        let planner = crate::planner::Planner::from_model(&domain, &p, &Default::default())
            .unwrap_or_else(|e| panic!("{e}"));
        let g = planner.grounded();
        let x = g.value_of(&g.init, "x", &[]).unwrap();
        assert_eq!(x.to_bits(), now.state.x.to_bits());
        assert_eq!(g.value_of(&g.init, "x_dot", &[]), Some(1e-7));
    }

    #[test]
    fn the_threshold_is_met_by_the_float_sum_of_the_steps_only() {
        for steps in [1u32, 7, 10, 20, 50, 200] {
            let h = Horizon { steps, tau: 0.02 };
            let mut clock = 0.0;
            for k in 1..=steps {
                clock += 0.02 * 1.0;
                assert_eq!(clock >= h.threshold(), k == steps, "{steps} steps, at {k}");
            }
        }
    }
}
