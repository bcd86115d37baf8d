//! The expected trajectory t_e (PAPER.tex, eq. (C)): the executed plan simulated on a model.
//!
//! Unlike the plan validator, which stops at the first inapplicable step, the simulation
//! goes on the way the world would: a step whose precondition fails in this model (an
//! aircraft the model believes lost cannot move on) is skipped and time keeps passing, so
//! every candidate model of a repair predicts a terminal state to compare with the
//! observation. Same discretised-time semantics as `pddl::validate` otherwise: events at
//! time 0, each happening followed by events, each Δt of time followed by events.
//!
//! Invariant: pure; reads only the grounded model and the plan.

use crate::pddl::ground::{Grounded, State};
use crate::pddl::Plan;

/// The plan simulated on a model.
#[derive(Debug, Clone)]
pub struct Expected {
    /// The state at the end of the plan.
    pub terminal: State,
    /// The state after each time point (index k = time k·Δt).
    pub trajectory: Vec<State>,
    /// Plan steps that could not be applied in this model.
    pub skipped: Vec<usize>,
}

/// Why a plan could not be simulated at all.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExpectError {
    /// Δt not positive and finite.
    #[error("time step must be positive, got {0}")]
    BadDelta(f64),
    /// An event cascade did not settle.
    #[error("event cascade: {0}")]
    Cascade(String),
    /// The plan is longer than the limit.
    #[error("plan needs more than {0} time steps")]
    TooLong(u64),
}

const MAX_CASCADE_ROUNDS: usize = 1000;
const MAX_STEPS: u64 = 1_000_000;

/// Simulates `plan` on `g` with time step `delta`.
pub fn simulate(g: &Grounded, plan: &Plan, delta: f64) -> Result<Expected, ExpectError> {
    if !(delta.is_finite() && delta > 0.0) {
        return Err(ExpectError::BadDelta(delta));
    }
    let mut scratch = g.scratch();
    let mut state = g.init.clone();
    let events = |s: &mut State, scratch: &mut _| {
        g.fire_events(s, MAX_CASCADE_ROUNDS, scratch)
            .map(|_| ())
            .map_err(|e| ExpectError::Cascade(e.to_string()))
    };
    events(&mut state, &mut scratch)?;
    let mut trajectory = Vec::new();
    let mut skipped = Vec::new();
    let mut k: u64 = 0;
    let end = plan
        .end_time
        .into_iter()
        .chain(plan.steps.iter().map(|s| s.time))
        .fold(0.0, f64::max);
    let last = (end / delta).round().max(0.0) as u64;
    if last > MAX_STEPS {
        return Err(ExpectError::TooLong(MAX_STEPS));
    }
    let mut steps = plan.steps.iter().enumerate().peekable();
    loop {
        while let Some((i, s)) = steps.peek() {
            let at = (s.time / delta).round().max(0.0) as u64;
            if at != k {
                break;
            }
            let args: Vec<&str> = s.args.iter().map(String::as_str).collect();
            let applied = g.action_index(&s.name, &args).is_some_and(|idx| {
                let op = &g.actions[idx];
                if !g.holds(&op.precondition, &state) {
                    return false;
                }
                let mut next = state.clone();
                if g.apply(op, &state, &mut next).is_err() {
                    return false;
                }
                state = next;
                true
            });
            if applied {
                events(&mut state, &mut scratch)?;
            } else {
                skipped.push(*i);
            }
            steps.next();
        }
        trajectory.push(state.clone());
        if k >= last {
            break;
        }
        g.step_processes(&mut state, delta, &mut scratch);
        k += 1;
        events(&mut state, &mut scratch)?;
    }
    Ok(Expected {
        terminal: state,
        trajectory,
        skipped,
    })
}

/// The expected terminal summary of a simulated plan, in the model's entity order.
pub fn terminal_summary(
    g: &Grounded,
    s: &State,
    m: &super::model::Model,
) -> super::inconsistency::TerminalSummary {
    use super::model::object;
    use crate::world::Cell;
    let aircraft = m
        .aircraft
        .iter()
        .map(|a| {
            let n = object(&a.id);
            let lost = !g.atom_true(s, "alive", &[&n]);
            let x = g.value_of(s, "x", &[&n]).unwrap_or(a.cell.x as f64);
            let y = g.value_of(s, "y", &[&n]).unwrap_or(a.cell.y as f64);
            (
                lost,
                Cell {
                    x: x.round() as i64,
                    y: y.round() as i64,
                },
            )
        })
        .collect();
    let enemy_hp = m
        .enemies
        .iter()
        .map(|e| {
            let n = object(&e.id);
            if g.atom_true(s, "destroyed", &[&n]) {
                0.0
            } else {
                g.value_of(s, "enemy_hp", &[&n]).unwrap_or(e.hp).max(0.0)
            }
        })
        .collect();
    super::inconsistency::TerminalSummary {
        aircraft,
        enemy_hp,
        protected_destroyed: g.value_of(s, "protected_destroyed", &[]).unwrap_or(0.0),
        neutrals_destroyed: Vec::new(),
        releases: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pddl::{ground, parse_domain, parse_plan, parse_problem, GroundOptions};

    fn read(rel: &str) -> String {
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(rel);
        std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
    }

    fn run(problem: &str) -> (Grounded, Expected) {
        let d = parse_domain(&read("domains/military/domain.pddl"), "domain").expect("domain");
        let p = parse_problem(problem, "problem").expect("problem");
        let g = ground(&d, &p, &GroundOptions::default()).expect("ground");
        let plan =
            parse_plan(&read("tests/data/military/reference_p2.plan"), "plan").expect("plan");
        let e = simulate(&g, &plan, 1.0).expect("simulates");
        (g, e)
    }

    #[test]
    fn default_model_expects_the_nominal_terminal_state() {
        let (g, e) = run(&read("tests/data/military/reference.pddl"));
        assert!(e.skipped.is_empty());
        assert_eq!(e.trajectory.len(), 30);
        assert!(
            g.atom_true(&e.terminal, "landed", &["a1"])
                && g.atom_true(&e.terminal, "landed", &["a2"])
        );
        assert_eq!(g.value_of(&e.terminal, "enemy_hp", &["tgt"]), Some(0.0));
    }

    #[test]
    fn range_three_expects_exactly_one_loss_and_the_wingman_striking_on() {
        let text = read("tests/data/military/reference.pddl").replace(
            "(= (red_weapon_range sam) 2.0)",
            "(= (red_weapon_range sam) 3.0)",
        );
        let (g, e) = run(&text);
        let a1 = g.atom_true(&e.terminal, "alive", &["a1"]);
        let a2 = g.atom_true(&e.terminal, "alive", &["a2"]);
        assert!(!a1 && a2, "one salvo, one loss: a1 {a1}, a2 {a2}");
        assert_eq!(
            g.value_of(&e.terminal, "x", &["a1"]),
            Some(7.0),
            "lost at (7, 7), the first cell within 3 of the SAM"
        );
        assert!(!e.skipped.is_empty(), "a1's later steps cannot apply");
        // a2 flies on but the plan gives the release to a1, so the target stands.
        assert_eq!(g.value_of(&e.terminal, "enemy_hp", &["tgt"]), Some(1.0));
        assert!(g.atom_true(&e.terminal, "landed", &["a2"]));
    }
}
