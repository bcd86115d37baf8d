//! The MF execution back-end for scripted routes (SIMULATION.md §3.2): a route in move
//! notation flown by every aircraft in formation (or, per aircraft, a route of its own),
//! the planned shots in order, each once its shooter is at its route's end (the other
//! aircraft holding at theirs), then `ReturnHome`. It drives a battle through an
//! [`AgentView`] from observations alone, so the agent's executor can build on it.
//!
//! Rules: each tick every aircraft is commanded one greedy step toward its next planned
//! cell (a displaced aircraft recovers greedily; reaching a later route cell skips ahead);
//! a failed `Fire` is retried on the next `retry_ticks` ticks, then skipped; a slipped
//! `Fire` (no result) is re-sent without counting; a stale record counts as a failure
//! (release needs the link). If the designated shooter is destroyed before firing, its
//! remaining shots pass to a wingman that holds missiles and has not left the fire cell;
//! a shooter that leaves the mission otherwise (autopilot, diverted) abandons them.
//! Unlinked aircraft are dead-reckoned along their commanded moves.
//! Must not know: ground truth, the novelty, RNG state.

use crate::domains::military::sim::observation::{
    AircraftId, AircraftStatus, EntityId, Event, FireResult, Observation, StepObservation, Survey,
    TerminalObservation,
};
use crate::domains::military::sim::{AgentView, Simulator};
use crate::world::Cell;
use crate::world::{parse_moves, route_cells, step, Dir8, MoveNotationError};

use super::battle::{Action, TickCommand};

/// One planned release.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shot {
    /// Designated shooter.
    pub shooter: AircraftId,
    /// Aimed entity.
    pub target: EntityId,
}

/// A scripted route plan: formation moves (or an aircraft's own), shots at the routes'
/// ends, optional relay cell.
#[derive(Debug, Clone, PartialEq)]
pub struct ScriptedPlan {
    /// Moves from HOME to the fire cell, flown by every aircraft not in `routes`.
    pub moves: Vec<Dir8>,
    /// Aircraft that fly a route of their own instead of `moves`.
    pub routes: Vec<(AircraftId, Vec<Dir8>)>,
    /// Shots at the fire cell, in order.
    pub shots: Vec<Shot>,
    /// A relay cell commanded on the first tick, if any.
    pub relay: Option<Cell>,
}

/// Why a scripted plan cannot be built.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PlanError {
    /// The move string does not parse.
    #[error(transparent)]
    Moves(#[from] MoveNotationError),
    /// The survey has no entity with this id.
    #[error("the survey has no entity `{0}`")]
    UnknownTarget(String),
    /// The survey has no aircraft with this id.
    #[error("the survey has no aircraft `{0}`")]
    UnknownAircraft(String),
}

impl ScriptedPlan {
    /// The reference strike (SIMULATION.md §2): `moves` in formation, then `shots` releases
    /// at `target` by `shooter` (the others hold), then everybody `ReturnHome`.
    pub fn strike(
        survey: &Survey,
        moves: &str,
        target: &str,
        shooter: &str,
        shots: usize,
    ) -> Result<Self, PlanError> {
        let target = survey
            .entities
            .iter()
            .find(|e| e.id == target)
            .map(|e| e.entity)
            .ok_or_else(|| PlanError::UnknownTarget(target.to_string()))?;
        let shooter = survey
            .aircraft
            .iter()
            .find(|a| a.id == shooter)
            .map(|a| a.aircraft)
            .ok_or_else(|| PlanError::UnknownAircraft(shooter.to_string()))?;
        Ok(ScriptedPlan {
            moves: parse_moves(moves)?,
            shots: vec![Shot { shooter, target }; shots],
            relay: None,
            routes: Vec::new(),
        })
    }

    /// The moves aircraft `a` flies from HOME to its fire cell.
    pub fn moves_of(&self, a: AircraftId) -> &[Dir8] {
        self.routes
            .iter()
            .find(|(x, _)| *x == a)
            .map_or(&self.moves, |(_, m)| m)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    Outbound,
    AtFire,
    Returning,
}

#[derive(Debug, Clone)]
struct Flight {
    /// HOME, then the cells of this aircraft's route.
    cells: Vec<Cell>,
    belief: Cell,
    next: usize,
    phase: Phase,
    last_move: Option<Dir8>,
    status: AircraftStatus,
    missiles: u32,
}

/// Executes a [`ScriptedPlan`] tick by tick from observations.
#[derive(Debug, Clone)]
struct ScriptedExecutor {
    shots: Vec<Shot>,
    shot: usize,
    failures: u32,
    fire_sent: Option<usize>,
    retry_ticks: u32,
    relay: Option<Cell>,
    flights: Vec<Flight>,
}

impl ScriptedExecutor {
    /// An executor for `plan` from the battle's survey; `retry_ticks` from the MF preset.
    pub fn new(plan: &ScriptedPlan, survey: &Survey, retry_ticks: u32) -> Self {
        ScriptedExecutor {
            shots: plan.shots.clone(),
            shot: 0,
            failures: 0,
            fire_sent: None,
            retry_ticks,
            relay: plan.relay,
            flights: survey
                .aircraft
                .iter()
                .map(|a| Flight {
                    cells: route_cells(survey.home, plan.moves_of(a.aircraft)),
                    belief: a.cell,
                    next: 1,
                    phase: Phase::Outbound,
                    last_move: None,
                    status: AircraftStatus::Airborne,
                    missiles: a.missiles,
                })
                .collect(),
        }
    }

    /// The commands for the next tick, given the latest step observation.
    pub fn commands(&mut self, obs: &StepObservation) -> Vec<TickCommand> {
        let mut out = Vec::with_capacity(self.flights.len() + 1);
        if let Some(r) = self.relay.take() {
            out.push(TickCommand::Relay(r));
        }
        for rec in &obs.aircraft {
            let Some(f) = self.flights.get_mut(rec.aircraft.0 as usize) else {
                continue;
            };
            if rec.stale {
                if let Some(d) = f.last_move {
                    f.belief = step(f.belief, d);
                }
            } else {
                f.belief = rec.cell;
                f.status = rec.status;
                f.missiles = rec.missiles;
            }
        }
        for e in &obs.events {
            if let Event::AircraftLost { aircraft, .. } = e {
                if let Some(f) = self.flights.get_mut(aircraft.0 as usize) {
                    f.status = AircraftStatus::Destroyed;
                }
            }
        }
        // The result of last tick's Fire.
        if let Some(s) = self.fire_sent.take() {
            let result = obs.aircraft.get(s).and_then(|r| {
                if r.stale {
                    Some(FireResult::Failed)
                } else {
                    r.fire
                }
            });
            match result {
                Some(FireResult::Released) => {
                    self.shot += 1;
                    self.failures = 0;
                }
                Some(FireResult::Failed) => {
                    self.failures += 1;
                    if self.failures > self.retry_ticks {
                        self.shot += 1;
                        self.failures = 0;
                    }
                }
                None => {}
            }
        }
        self.reassign_shots();
        for i in 0..self.flights.len() {
            let action = self.action_for(i);
            self.flights[i].last_move = match action {
                Some(Action::Move(d)) => Some(d),
                _ => None,
            };
            if let Some(action) = action {
                out.push(TickCommand::Aircraft {
                    aircraft: AircraftId(i as u32),
                    action,
                });
            }
        }
        out
    }

    fn reassign_shots(&mut self) {
        let Some(&Shot { shooter, .. }) = self.shots.get(self.shot) else {
            return;
        };
        let s = shooter.0 as usize;
        let status = self.flights.get(s).map(|f| f.status);
        match status {
            Some(AircraftStatus::Airborne) => {}
            Some(AircraftStatus::Destroyed) => {
                let wingman = self.flights.iter().enumerate().position(|(j, f)| {
                    j != s
                        && f.status == AircraftStatus::Airborne
                        && f.missiles > 0
                        && f.phase != Phase::Returning
                });
                match wingman {
                    Some(w) => {
                        for shot in &mut self.shots[self.shot..] {
                            if shot.shooter == shooter {
                                shot.shooter = AircraftId(w as u32);
                            }
                        }
                    }
                    None => self.shot = self.shots.len(),
                }
            }
            _ => self.shot = self.shots.len(),
        }
    }

    fn action_for(&mut self, i: usize) -> Option<Action> {
        let current = self.shots.get(self.shot).copied();
        let f = &mut self.flights[i];
        let last = f.cells.len() - 1;
        match f.status {
            AircraftStatus::Airborne => {}
            _ => return None,
        }
        if f.phase == Phase::Outbound {
            if let Some(j) = (f.next..=last).find(|&j| f.cells[j] == f.belief) {
                f.next = j + 1;
            }
            if f.next > last {
                f.phase = Phase::AtFire;
            } else {
                return Some(
                    Dir8::toward(f.belief, f.cells[f.next]).map_or(Action::Hold, Action::Move),
                );
            }
        }
        if f.phase == Phase::AtFire {
            return Some(match current {
                Some(shot) if shot.shooter.0 as usize == i => {
                    self.fire_sent = Some(i);
                    Action::Fire {
                        target: shot.target,
                    }
                }
                Some(_) => Action::Hold,
                None => {
                    f.phase = Phase::Returning;
                    Action::ReturnHome
                }
            });
        }
        Some(Action::ReturnHome)
    }
}

/// Runs a battle already reset by the caller to its end under `plan`; every observation
/// (the first one included) is passed to `on_observation`.
pub fn run_scripted<S: Simulator<Command = TickCommand>>(
    view: &mut AgentView<'_, S>,
    survey: &Survey,
    plan: &ScriptedPlan,
    retry_ticks: u32,
    on_observation: &mut dyn FnMut(&Observation),
) -> TerminalObservation {
    let mut exec = ScriptedExecutor::new(plan, survey, retry_ticks);
    let mut obs = view.observe();
    loop {
        on_observation(&obs);
        match obs {
            Observation::Terminal(t) => return t,
            Observation::Step(s) => {
                let cmds = exec.commands(&s);
                view.step(&cmds);
                obs = view.observe();
            }
        }
    }
}
