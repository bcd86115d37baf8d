//! The HYDRA agent (PAPER.tex, "Agent Architecture", Algorithm 1): from observations to a
//! PDDL+ model, plans, execution, inconsistency checking and model repair.
//!
//! Invariant: the agent sees only what `sim::observation` gives it; it never names ground
//! truth or the active novelty.

pub mod expect;
pub mod heuristic;
pub mod inconsistency;
pub mod memo;
pub mod mission;
pub mod model;
pub mod planning;
pub mod repair;
pub mod stack;
