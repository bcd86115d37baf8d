//! The battlefield's planning step ([`PlanningModel`]): the agent's belief for a battle
//! (its model with the survey's positions) becomes the battle's PDDL+ problem
//! ([`Model::problem`]), and a plan becomes the mission each aircraft flies
//! ([`Mission::from_plan`]: `move` and `fire` steps).
//!
//! Invariant: reads the belief and the plan only, like the rest of the agent.

use super::mission::Mission;
use super::model::Model;
use crate::domains::planning::PlanningModel;
use crate::pddl::Grounded;
use crate::planner::FoundPlan;
use crate::world::preset::MediumPreset;
use crate::world::Scenario;

/// Fuel ticks the agent's model holds back for actuation slips, beyond the bingo margin:
/// with 3, a mission flies at most 17 ticks out (2·17 + 1 release + 4 ≤ 40 fuel), which
/// tolerates 3 slips before the bingo rule aborts it.
pub const SLIP_RESERVE_TICKS: u32 = 3;

/// Zone slots of each kind in the prior model (environment and no-fly zones the repair
/// may place).
pub const ZONE_SLOTS: usize = 3;

/// The battlefield's planning step.
#[derive(Debug, Clone, Copy, Default)]
pub struct BattlePlanning;

impl PlanningModel for BattlePlanning {
    type Situation = Model;
    type Commands = Mission;

    fn problem_file(&self) -> &str {
        "battle"
    }

    fn problem_text(&self, m: &Model) -> String {
        m.problem("battle")
    }

    fn command_actions(&self) -> &[(&'static str, usize)] {
        &[("move", 2), ("fire", 2)]
    }

    fn commands(&self, m: &Model, _: &Grounded, plan: &FoundPlan) -> Mission {
        Mission::from_plan(&plan.plan, m)
    }
}

/// The agent's model before any battle: what its designers knew of `scenario` (a
/// [`crate::world::Briefing`], which cannot hold what the survey hides) with the medium
/// preset's collateral, comms and fuel rules. The designers know their aircraft's bingo
/// rule: the model plans with its margin plus [`SLIP_RESERVE_TICKS`] (docs/agent.md).
pub fn prior(scenario: &Scenario, preset: &MediumPreset) -> Model {
    Model::from_briefing(
        &crate::world::Briefing::of(scenario),
        preset.fire.collateral_chebyshev,
        ZONE_SLOTS,
    )
    .with_comms(preset.comms.home_radius, preset.comms.relay_radius)
    .with_fuel_reserve(f64::from(preset.fuel.bingo_margin + SLIP_RESERVE_TICKS))
}
