//! What the agent's designers know of a battlefield before any battle: the survey-shaped
//! view of a [`Scenario`] from which the agent builds its prior model.
//!
//! Invariant (SIMULATION.md §1, §6): a [`Briefing`] has no field for enemy aircraft, hidden
//! entities, reference routes or anything else the survey does not show, so by its type it
//! cannot carry them to the agent. The values it does carry (HP, engagement ranges,
//! magazines) are the scenario's nominal ones, which a novelty may make wrong.

use super::geometry::{Cell, Grid};
use super::scenario::{Aircraft, EnemyEntity, Neutral, Scenario};

/// The scenario as the agent may know it. It has no enemy aircraft to read:
///
/// ```compile_fail
/// fn peek(b: &hydra_exp::world::Briefing) -> usize {
///     b.enemy_aircraft.len() // no such field
/// }
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Briefing {
    /// Grid size.
    pub grid: Grid,
    /// HOME's cell.
    pub home: Cell,
    /// Own strike aircraft, starting at HOME.
    pub aircraft: Vec<Aircraft>,
    /// The drone's surveyed relay cell.
    pub relay: Cell,
    /// Enemy ground entities with their nominal values, in scenario order.
    pub enemy: Vec<EnemyEntity>,
    /// Known neutrals (protected).
    pub neutral: Vec<Neutral>,
}

impl Briefing {
    /// The briefing of a scenario: everything but its hidden parts.
    pub fn of(s: &Scenario) -> Self {
        Briefing {
            grid: s.grid,
            home: s.home.cell,
            aircraft: s.aircraft.clone(),
            relay: s.drone.relay,
            enemy: s.enemy.clone(),
            neutral: s.neutral.clone(),
        }
    }
}
