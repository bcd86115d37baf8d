//! Battle simulators (SIMULATION.md §1, §3): the [`Simulator`] contract, the agent's
//! restricted [`AgentView`], ground truth ([`truth`]), observations ([`observation`]),
//! the medium- and high-fidelity presets ([`medium`], [`high`])
//! with their scripted route executors, trajectory recording ([`trace`]) and the
//! battlefield map of a recorded battle ([`map`]).
//!
//! Invariants (SIMULATION.md §1): simulated time is an explicit integer ([`SimTime`]),
//! never the wall clock; the same `(key, scenario, novelty, preset)` gives bit-identical
//! observations and outcome on any machine: entities in id order, `Vec`/`BTreeMap` only,
//! no threads inside a battle, transcendental functions from `libm`, every random draw
//! from the battle's [`crate::rng::BattleKey`] streams.
//! Must not know: PDDL, planning, the agent's internals, YAML.

pub mod high;
pub mod map;
pub mod medium;
pub mod observation;
pub mod trace;
pub mod truth;

use crate::rng::BattleKey;
use crate::world::Scenario;
use observation::{Observation, Survey};
use truth::NoveltyInstance;

/// Simulated time: MF ticks, HF integration steps (seconds = `step / 10`, never
/// accumulated).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum SimTime {
    /// Medium fidelity: the tick just simulated (0 before the first step).
    Tick(u32),
    /// High fidelity: the step just simulated.
    Step(u64),
}

/// A battle simulator (SIMULATION.md §1).
pub trait Simulator {
    /// The per-asset command of one step (MF [`medium::TickCommand`]).
    type Command;
    /// Starts a battle; `novelty` acts only if it is active in `key.battle`.
    fn reset(
        &mut self,
        key: BattleKey,
        scenario: &Scenario,
        novelty: Option<&NoveltyInstance>,
    ) -> Survey;
    /// Advances exactly one tick (MF) or one step (HF). A no-op once [`done`](Self::done).
    fn step(&mut self, commands: &[Self::Command]);
    /// The step observation, or the terminal one once the battle is over.
    fn observe(&self) -> Observation;
    /// The current simulated time.
    fn now(&self) -> SimTime;
    /// Whether the battle is over.
    fn done(&self) -> bool;
}

/// The only handle on a battle the agent ever gets: `step`, `observe`, `now`, `done`.
/// It cannot reset the battle, read ground truth or reach the simulator:
///
/// ```compile_fail
/// use hydra_exp::domains::military::sim::{AgentView, medium::MediumSim, truth::GroundTruth};
/// fn peek(view: &AgentView<'_, MediumSim>) {
///     let _ = view.outcome(); // no such method: the view hides ground truth
/// }
/// ```
///
/// ```compile_fail
/// use hydra_exp::domains::military::sim::{AgentView, medium::MediumSim};
/// fn peek(view: &AgentView<'_, MediumSim>) -> &MediumSim {
///     &view.sim // private field
/// }
/// ```
pub struct AgentView<'a, S: Simulator> {
    sim: &'a mut S,
}

impl<'a, S: Simulator> AgentView<'a, S> {
    /// Wraps a simulator the runner has already reset.
    pub fn new(sim: &'a mut S) -> Self {
        AgentView { sim }
    }

    /// Advances one tick or step.
    pub fn step(&mut self, commands: &[S::Command]) {
        self.sim.step(commands);
    }

    /// The current observation.
    pub fn observe(&self) -> Observation {
        self.sim.observe()
    }

    /// The current simulated time.
    pub fn now(&self) -> SimTime {
        self.sim.now()
    }

    /// Whether the battle is over.
    pub fn done(&self) -> bool {
        self.sim.done()
    }
}

#[cfg(test)]
mod tests {
    /// The information boundary (SIMULATION.md §1): no agent source file may name ground
    /// truth.
    #[test]
    fn agent_sources_never_name_ground_truth() {
        let dir =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/domains/military/agent");
        let mut stack = vec![dir];
        let forbidden = [
            "sim::truth",
            "truth::",
            "GroundTruth",
            "BattleOutcome",
            "NoveltyInstance",
            "NoveltyEffect",
            "sim::trace",
            "trace::",
            "Recorder",
        ];
        while let Some(d) = stack.pop() {
            let Ok(entries) = std::fs::read_dir(&d) else {
                continue;
            };
            for e in entries.flatten() {
                let p = e.path();
                if p.is_dir() {
                    stack.push(p);
                } else if p.extension().is_some_and(|x| x == "rs") {
                    let text = std::fs::read_to_string(&p).unwrap_or_default();
                    for f in forbidden {
                        assert!(!text.contains(f), "{} names `{f}`", p.display());
                    }
                }
            }
        }
    }
}
