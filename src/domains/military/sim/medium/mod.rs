//! The medium-fidelity preset (SIMULATION.md §3): a grid of cells, discrete ticks. The
//! battle loop ([`battle`]) and the §3.2 scripted-route executor ([`route`]).
//!
//! Invariants: every number comes from the preset, the scenario or the novelty instance;
//! one `step` is exactly one tick. Must not know: PDDL, the agent, YAML.

pub mod battle;
pub mod route;

pub use battle::{Action, MediumSim, TickCommand};
