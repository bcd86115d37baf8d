//! Plan translation for HF (SIMULATION.md §4): a scripted MF route becomes straight legs
//! between the cell centres where its runs of equal moves end; the shots become a release
//! task at the fire waypoint; `ReturnHome` flies the legs reversed (onboard). The §3.2
//! rules apply in seconds: if the shooter is lost or turned back by weather before
//! releasing, the wingman is sent the release task (it accepts it only before turning for
//! home).
//!
//! Must not know: ground truth, the novelty, RNG state.

use crate::domains::military::sim::medium::route::ScriptedPlan;
use crate::domains::military::sim::observation::{
    AircraftId, Event, Observation, Survey, TerminalObservation,
};
use crate::domains::military::sim::{AgentView, Simulator};
use crate::world::Cell;
use crate::world::{route_cells, Dir8};

use super::FlightCommand;

/// The waypoints (m) of a scripted route (`moves` from HOME): the centres of the cells
/// where runs of equal moves end.
pub fn waypoints(moves: &[Dir8], survey: &Survey, cell_m: f64) -> Vec<[f64; 2]> {
    let cells = route_cells(survey.home, moves);
    let mut out = Vec::new();
    for (k, c) in cells.iter().enumerate().skip(1) {
        let run_ends = k == moves.len() || moves[k] != moves[k - 1];
        if run_ends {
            out.push(centre_m(*c, cell_m));
        }
    }
    out
}

/// The centre of cell `c` in metres.
fn centre_m(c: Cell, cell_m: f64) -> [f64; 2] {
    [(c.x as f64 + 0.5) * cell_m, (c.y as f64 + 0.5) * cell_m]
}

/// Runs a reset HF battle to its end under `plan`; every observation goes to
/// `on_observation`.
pub fn run_scripted_high<S: Simulator<Command = FlightCommand>>(
    view: &mut AgentView<'_, S>,
    survey: &Survey,
    plan: &ScriptedPlan,
    cell_m: f64,
    on_observation: &mut dyn FnMut(&Observation),
) -> TerminalObservation {
    let target = plan.shots.first().map(|s| s.target);
    // Each aircraft releases the plan's shots designated to it (a plan whose releases need
    // both aircraft flies as two release tasks, not one that outlasts the shooter's
    // missiles).
    let planned = |a: AircraftId| plan.shots.iter().filter(|s| s.shooter == a).count() as u32;
    let mut remaining: Vec<(AircraftId, u32)> = survey
        .aircraft
        .iter()
        .map(|a| (a.aircraft, planned(a.aircraft)))
        .collect();
    let mut first: Vec<FlightCommand> = survey
        .aircraft
        .iter()
        .map(|a| {
            let shots = planned(a.aircraft);
            FlightCommand::Mission {
                aircraft: a.aircraft,
                waypoints: waypoints(plan.moves_of(a.aircraft), survey, cell_m),
                target: if shots > 0 { target } else { None },
                shots,
            }
        })
        .collect();
    if let Some(c) = plan.relay {
        first.push(FlightCommand::Relay {
            point: centre_m(c, cell_m),
        });
    }
    let mut handed: Vec<AircraftId> = Vec::new();
    let mut obs = view.observe();
    loop {
        on_observation(&obs);
        let s = match obs {
            Observation::Terminal(t) => return t,
            Observation::Step(s) => s,
        };
        let mut cmds = std::mem::take(&mut first);
        for e in &s.events {
            match *e {
                Event::WeaponReleased { aircraft, .. } => {
                    if let Some(r) = remaining.iter_mut().find(|r| r.0 == aircraft) {
                        r.1 = r.1.saturating_sub(1);
                    }
                }
                // A shooter lost or turned back by weather before its releases: the
                // wingman takes its shots on top of its own (SIMULATION.md §3.2, §4).
                Event::AircraftLost { aircraft, .. } | Event::WeatherAbort { aircraft }
                    if !handed.contains(&aircraft) =>
                {
                    handed.push(aircraft);
                    let left = remaining
                        .iter_mut()
                        .find(|r| r.0 == aircraft)
                        .map_or(0, |r| std::mem::take(&mut r.1));
                    let wingman = remaining
                        .iter_mut()
                        .find(|r| r.0 != aircraft && !handed.contains(&r.0));
                    if let (true, Some(t), Some(w)) = (left > 0, target, wingman) {
                        w.1 += left;
                        cmds.push(FlightCommand::TakeShot {
                            aircraft: w.0,
                            target: t,
                            shots: w.1,
                        });
                    }
                }
                _ => {}
            }
        }
        view.step(&cmds);
        obs = view.observe();
    }
}
