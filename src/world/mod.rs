//! The battlefield vocabulary every layer shares: grid geometry and the move notation
//! ([`Cell`], [`Grid`], [`Dir8`], [`parse_moves`]), the [`Scenario`] and its entity kinds,
//! the agent's [`Briefing`], the novelty kinds ([`NoveltyVariant`]), why missions abort
//! ([`AbortReason`]) and the fidelities with their simulator presets ([`preset`]).
//!
//! Invariants: plain data and pure geometry; no randomness, no I/O. Knows nothing of YAML
//! (`config` deserialises into these types), of the simulators, the agent, PDDL or the
//! results. Everything above imports it; it imports nothing of the crate.

mod abort;
mod briefing;
mod geometry;
pub mod mmo;
pub mod novelty;
pub mod preset;
mod scenario;
pub mod settings;

pub use abort::AbortReason;
pub use briefing::Briefing;
pub use geometry::{
    format_moves, neighbours, parse_moves, route_cells, step, Cell, Dir8, Grid, MoveNotationError,
};
pub use novelty::{NoveltyClass, NoveltyVariant};
pub use preset::Fidelity;
pub use scenario::{
    Aircraft, AircraftKind, Drone, DroneKind, EnemyAircraft, EnemyAircraftKind, EnemyEntity,
    EnemyKind, Engager, Home, Neutral, NeutralKind, Scenario,
};
