//! Plan translation for HF (SIMULATION.md §4): a scripted MF route becomes straight legs
//! between the cell centres where its runs of equal moves end; the shots become a release
//! task at the fire waypoint; `ReturnHome` flies the legs reversed (onboard). The §3.2
//! rules apply in seconds: if the shooter is lost or turned back by weather before
//! releasing, the wingman is sent the release task (it accepts it only before turning for
//! home).
//!
//! Must not know: ground truth, the novelty, RNG state.

use crate::sim::grid::route_cells;
use crate::sim::medium::route::ScriptedPlan;
use crate::sim::observation::{AircraftId, Event, Observation, Survey, TerminalObservation};
use crate::sim::{AgentView, Simulator};

use super::FlightCommand;

/// The waypoints (m) of a scripted route: the centres of the cells where runs of equal
/// moves end.
pub fn waypoints(plan: &ScriptedPlan, survey: &Survey, cell_m: f64) -> Vec<[f64; 2]> {
    let cells = route_cells(survey.home, &plan.moves);
    let mut out = Vec::new();
    for (k, c) in cells.iter().enumerate().skip(1) {
        let run_ends = k == plan.moves.len() || plan.moves[k] != plan.moves[k - 1];
        if run_ends {
            out.push([(c.x as f64 + 0.5) * cell_m, (c.y as f64 + 0.5) * cell_m]);
        }
    }
    out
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
    let wps = waypoints(plan, survey, cell_m);
    let shooter = plan.shots.first().map(|s| s.shooter);
    let target = plan.shots.first().map(|s| s.target);
    let shots = plan.shots.len() as u32;
    let mut first: Vec<FlightCommand> = survey
        .aircraft
        .iter()
        .map(|a| FlightCommand::Mission {
            aircraft: a.aircraft,
            waypoints: wps.clone(),
            target: if Some(a.aircraft) == shooter {
                target
            } else {
                None
            },
            shots,
        })
        .collect();
    let mut released = 0u32;
    let mut handed = false;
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
                Event::WeaponReleased { .. } => released += 1,
                // A shooter lost or turned back by weather before its releases: the
                // wingman takes the shots (SIMULATION.md §3.2, §4).
                Event::AircraftLost { aircraft, .. } | Event::WeatherAbort { aircraft }
                    if Some(aircraft) == shooter && !handed && released < shots =>
                {
                    handed = true;
                    if let (Some(t), Some(w)) = (
                        target,
                        survey.aircraft.iter().find(|a| a.aircraft != aircraft),
                    ) {
                        cmds.push(FlightCommand::TakeShot {
                            aircraft: AircraftId(w.aircraft.0),
                            target: t,
                            shots: shots - released,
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
