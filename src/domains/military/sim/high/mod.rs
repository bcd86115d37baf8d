//! The high-fidelity preset (SIMULATION.md §4): continuous 2-D, dt = 0.1 s. The physics
//! components ([`physics`]), the battle loop ([`battle`]) and the plan translation of
//! scripted MF routes into HF missions ([`route`]).
//!
//! Invariants: SI units; integer step counter, seconds = `step · dt` never accumulated;
//! `libm` only. Must not know: PDDL, the agent.

pub mod battle;
pub mod physics;
pub mod route;

pub use battle::{FlightCommand, HighSim};
