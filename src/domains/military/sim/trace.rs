//! Trajectory recording: a [`Recorder`] wraps any simulator that can be inspected
//! ([`Inspect`]) and keeps, step by step, the true state of every aircraft, ground entity
//! and enemy fighter, plus the events that happened (take-offs, launches, releases, losses,
//! kills, returns, landings). The result, a [`Trace`], feeds `hydra-exp sim`'s trajectory
//! file ([`Trace::to_jsonl`]) and its battlefield map ([`super::map`]).
//!
//! Invariants: recording only *reads* the simulator (`&self` methods: `layout`, `snapshot`,
//! `observe`), so a recorded battle draws exactly the same random numbers and ends exactly
//! as an unrecorded one (an integration test compares outcomes). Like [`super::truth`], this
//! is ground truth: runners and tools only, never the agent (the boundary test in
//! [`crate::domains::military::sim`] also scans for this module's name).
//! Positions are given in *map units*: cells as reals, cell `(x, y)` spanning
//! `[x, x+1) × [y, y+1)`, so a cell's centre is `(x + 0.5, y + 0.5)` and HF metres divide
//! by the cell size. Both fidelities then share one drawing.
//! Must not know: YAML, PDDL, the agent.

use serde::Serialize;

use crate::rng::BattleKey;
use crate::world::{Cell, EnemyKind, Grid, NeutralKind, Scenario};

use super::observation::{Event, Observation, Survey};
use super::truth::{BattleOutcome, Fate, GroundTruth, NoveltyInstance};
use super::{SimTime, Simulator};
use crate::world::AbortReason;

/// A point in map units (cells as reals; see the module doc).
pub type MapPoint = [f64; 2];

/// The map point of a cell's centre.
pub fn centre(c: Cell) -> MapPoint {
    [c.x as f64 + 0.5, c.y as f64 + 0.5]
}

/// What a ground entity is, as the map and the trajectory name it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EntityRole {
    /// An enemy ground entity.
    Enemy(EnemyKind),
    /// A known neutral.
    Neutral(NeutralKind),
    /// A protected entity kept out of the survey (object novelty).
    Hidden,
}

impl EntityRole {
    /// The role of a ground entity from how the survey lists it (`None`: kept out of it).
    pub fn from_survey(
        kind: Option<crate::domains::military::sim::observation::SurveyKind>,
    ) -> Self {
        use crate::domains::military::sim::observation::SurveyKind;
        match kind {
            Some(SurveyKind::Enemy(k)) => EntityRole::Enemy(k),
            Some(SurveyKind::Neutral(k)) => EntityRole::Neutral(k),
            None => EntityRole::Hidden,
        }
    }

    /// The kind's name (`sam_site`, `village`, `hidden`).
    pub fn name(self) -> &'static str {
        match self {
            EntityRole::Enemy(k) => k.name(),
            EntityRole::Neutral(NeutralKind::Village) => "village",
            EntityRole::Neutral(NeutralKind::Hospital) => "hospital",
            EntityRole::Neutral(NeutralKind::School) => "school",
            EntityRole::Hidden => "hidden",
        }
    }
}

/// A ground entity as laid out at battle start (entity order, hidden ones last).
#[derive(Debug, Clone, PartialEq)]
pub struct EntityInfo {
    /// The entity's scenario id.
    pub id: String,
    /// Whose it is and what it is (own aircraft, enemy, neutral, hidden).
    pub role: EntityRole,
    /// The mission objective.
    pub objective: bool,
    /// Engagement range (map units) for SAM sites, the novelty applied.
    pub engagement_range: Option<f64>,
    /// Mobile (action novelty).
    pub mobile: bool,
}

/// An enemy fighter's patrol area and weapon.
#[derive(Debug, Clone, PartialEq)]
pub struct FighterInfo {
    /// Its id (scenario fighters, then the event novelty's).
    pub id: String,
    /// Ring centre.
    pub centre: MapPoint,
    /// Ring radius, map units.
    pub ring_radius: f64,
    /// MF rings are Chebyshev rings (squares); HF rings are circles.
    pub square_ring: bool,
    /// Engagement range, map units.
    pub engagement_range: f64,
    /// Pursuit trigger radius, map units (advanced fighter).
    pub detect_radius: Option<f64>,
}

/// What a zone does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ZoneEffect {
    /// Weather (MF zone cells; HF vortex core).
    Weather,
    /// No release inside.
    NoFire,
    /// Drone swarm.
    Swarm,
}

impl ZoneEffect {
    /// Its name (`weather`, `no_fire`, `swarm`).
    pub fn name(self) -> &'static str {
        match self {
            ZoneEffect::Weather => "weather",
            ZoneEffect::NoFire => "no_fire",
            ZoneEffect::Swarm => "swarm",
        }
    }
}

/// A zone's extent.
#[derive(Debug, Clone, PartialEq)]
pub enum ZoneShape {
    /// A set of cells.
    Cells(Vec<Cell>),
    /// A disc (map units).
    Disc {
        /// Centre.
        centre: MapPoint,
        /// Radius.
        radius: f64,
    },
}

/// A zone on the battlefield.
#[derive(Debug, Clone, PartialEq)]
pub struct TraceZone {
    /// What it does.
    pub kind: ZoneEffect,
    /// Where.
    pub shape: ZoneShape,
}

/// The battlefield as the simulator set it up at reset (novelty applied).
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// The grid.
    pub grid: Grid,
    /// HF: metres per cell; MF: `None`.
    pub cell_m: Option<f64>,
    /// HF: seconds per step; MF: `None` (steps are ticks).
    pub dt_s: Option<f64>,
    /// HOME's cell.
    pub home: Cell,
    /// The UAV's relay point.
    pub relay: MapPoint,
    /// Communications radius around HOME, map units.
    pub home_radius: f64,
    /// Communications radius around the UAV, map units.
    pub relay_radius: f64,
    /// Own aircraft ids.
    pub aircraft: Vec<String>,
    /// Their weapon (release) ranges, map units.
    pub weapon_range: Vec<f64>,
    /// Ground entities, in entity order.
    pub entities: Vec<EntityInfo>,
    /// Enemy fighters.
    pub fighters: Vec<FighterInfo>,
    /// Zones.
    pub zones: Vec<TraceZone>,
}

/// How an aircraft is doing (truth).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FlightStatus {
    /// HF: waiting for its mission or its take-off time.
    Ground,
    /// Flying its mission.
    Airborne,
    /// Flying home (autopilot or onboard return).
    Returning,
    /// Back at HOME.
    Landed,
    /// Shot down.
    Destroyed,
    /// Came down away from HOME (fuel) or still flying at the time limit.
    Diverted,
}

/// One aircraft at one step (truth).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AircraftState {
    /// Position, map units.
    pub point: MapPoint,
    /// The cell it is in.
    pub cell: Cell,
    /// HF position, m.
    pub position_m: Option<[f64; 2]>,
    /// Airborne, returning, landed, destroyed or diverted.
    pub status: FlightStatus,
    /// Fuel: MF ticks, HF kg.
    pub fuel: f64,
    /// Missiles left.
    pub missiles: u32,
    /// Abort reason, once one occurred.
    pub abort: Option<AbortReason>,
}

/// One ground entity at one step (truth).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EntityState {
    /// Position, map units (a mobile SAM moves).
    pub point: MapPoint,
    /// Standing.
    pub alive: bool,
    /// HP left.
    pub hp: i64,
    /// Missiles left, for engagers.
    pub magazine: Option<u32>,
}

/// One enemy fighter at one step (truth).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FighterState {
    /// Position, map units.
    pub point: MapPoint,
    /// Missiles left.
    pub magazine: u32,
}

/// The true state of a battle after a step (default: before any reset).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Snapshot {
    /// MF tick or HF step (0 before the first step).
    pub step: u64,
    /// Per aircraft, in aircraft order.
    pub aircraft: Vec<AircraftState>,
    /// Per ground entity, in [`Layout::entities`] order.
    pub entities: Vec<EntityState>,
    /// Per fighter, in [`Layout::fighters`] order.
    pub fighters: Vec<FighterState>,
    /// The UAV, map units.
    pub uav: MapPoint,
}

/// A simulator whose true state can be read step by step (ground truth: tools only).
pub trait Inspect {
    /// The battlefield as set up by the last reset.
    fn layout(&self) -> Layout;
    /// The current true state.
    fn snapshot(&self) -> Snapshot;
}

/// Something that happened in a step, as the trajectory names it.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum TraceEvent {
    /// HF: an aircraft left the ground.
    Takeoff {
        /// Which.
        aircraft: String,
    },
    /// An engager (SAM site or fighter) fired missiles.
    Launch {
        /// The engager's id.
        by: String,
        /// Missiles fired this step.
        missiles: u32,
    },
    /// An aircraft was warned of a missile (what its warning receiver saw).
    Warning {
        /// Which.
        aircraft: String,
    },
    /// A weapon left an aircraft.
    Release {
        /// The shooter.
        aircraft: String,
        /// The aimed entity.
        target: String,
    },
    /// An aircraft was lost.
    Lost {
        /// Which.
        aircraft: String,
    },
    /// A ground entity was destroyed.
    Destroyed {
        /// Which.
        entity: String,
    },
    /// An aircraft turned for home.
    Returning {
        /// Which.
        aircraft: String,
        /// Why, if it aborted.
        abort: Option<&'static str>,
    },
    /// An aircraft landed at HOME.
    Landed {
        /// Which.
        aircraft: String,
    },
    /// An aircraft came down away from HOME, or was still flying at the time limit.
    Diverted {
        /// Which.
        aircraft: String,
    },
}

impl TraceEvent {
    /// The aircraft the event concerns, if any.
    pub fn aircraft(&self) -> Option<&str> {
        match self {
            TraceEvent::Takeoff { aircraft }
            | TraceEvent::Warning { aircraft }
            | TraceEvent::Release { aircraft, .. }
            | TraceEvent::Lost { aircraft }
            | TraceEvent::Returning { aircraft, .. }
            | TraceEvent::Landed { aircraft }
            | TraceEvent::Diverted { aircraft } => Some(aircraft),
            TraceEvent::Launch { .. } | TraceEvent::Destroyed { .. } => None,
        }
    }
}

/// A recorded battle: the layout, the kept snapshots (step 0 first) and the events.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// The battlefield.
    pub layout: Layout,
    /// Snapshots, in step order: step 0, every `every`-th step, every step with an event,
    /// and the last step.
    pub snapshots: Vec<Snapshot>,
    /// Events with their step, in order.
    pub events: Vec<(u64, TraceEvent)>,
}

impl Trace {
    /// The last snapshot (the battle's end once it is over).
    pub fn last(&self) -> Option<&Snapshot> {
        self.snapshots.last()
    }

    /// The simulated time of a step: MF ticks, HF seconds.
    pub fn time(&self, step: u64) -> f64 {
        match self.layout.dt_s {
            Some(dt) => step as f64 * dt,
            None => step as f64,
        }
    }
}

/// Wraps a simulator and records its [`Trace`] while it runs; it is itself a
/// [`Simulator`], so the route executors drive it unchanged.
#[derive(Debug, Clone)]
pub struct Recorder<S> {
    sim: S,
    every: u64,
    prev: Option<Snapshot>,
    trace: Option<Trace>,
}

impl<S: Simulator + Inspect> Recorder<S> {
    /// Records `sim`, keeping a snapshot every `every` steps (at least 1) besides the
    /// steps with events and the last one.
    pub fn new(sim: S, every: u64) -> Self {
        Recorder {
            sim,
            every: every.max(1),
            prev: None,
            trace: None,
        }
    }

    /// The trace of the battle since the last reset (`None` before any reset).
    pub fn trace(&self) -> Option<&Trace> {
        self.trace.as_ref()
    }

    /// The wrapped simulator.
    pub fn inner(&self) -> &S {
        &self.sim
    }
}

impl<S: GroundTruth> GroundTruth for Recorder<S> {
    fn outcome(&self) -> BattleOutcome {
        self.sim.outcome()
    }
}

impl<S: Simulator + Inspect> Simulator for Recorder<S> {
    type Command = S::Command;

    fn reset(
        &mut self,
        key: BattleKey,
        scenario: &Scenario,
        novelty: Option<&NoveltyInstance>,
    ) -> Survey {
        let survey = self.sim.reset(key, scenario, novelty);
        let first = self.sim.snapshot();
        self.trace = Some(Trace {
            layout: self.sim.layout(),
            snapshots: vec![first.clone()],
            events: Vec::new(),
        });
        self.prev = Some(first);
        survey
    }

    fn step(&mut self, commands: &[Self::Command]) {
        if self.sim.done() {
            return;
        }
        self.sim.step(commands);
        let (Some(trace), Some(prev)) = (self.trace.as_mut(), self.prev.as_ref()) else {
            return;
        };
        let snap = self.sim.snapshot();
        let obs_events = match self.sim.observe() {
            Observation::Step(s) => s.events,
            Observation::Terminal(t) => t.last_step.events,
        };
        let before = trace.events.len();
        diff(&trace.layout, prev, &snap, &obs_events, &mut trace.events);
        let keep = trace.events.len() > before || snap.step % self.every == 0 || self.sim.done();
        if keep {
            trace.snapshots.push(snap.clone());
        }
        self.prev = Some(snap);
    }

    fn observe(&self) -> Observation {
        self.sim.observe()
    }

    fn now(&self) -> SimTime {
        self.sim.now()
    }

    fn done(&self) -> bool {
        self.sim.done()
    }
}

/// The events between two consecutive snapshots, in a fixed order: per aircraft
/// (take-off, warning, release, loss, return, landing, diversion), then launches
/// (entities, then fighters), then destroyed entities.
fn diff(
    layout: &Layout,
    prev: &Snapshot,
    now: &Snapshot,
    obs: &[Event],
    out: &mut Vec<(u64, TraceEvent)>,
) {
    let step = now.step;
    let name = |i: usize| layout.aircraft.get(i).cloned().unwrap_or_default();
    for (i, (a, b)) in prev.aircraft.iter().zip(&now.aircraft).enumerate() {
        let mut push = |e: TraceEvent| out.push((step, e));
        if a.status == FlightStatus::Ground && b.status != FlightStatus::Ground {
            push(TraceEvent::Takeoff { aircraft: name(i) });
        }
        for e in obs {
            match *e {
                Event::MissileWarning { aircraft } if aircraft.0 as usize == i => {
                    push(TraceEvent::Warning { aircraft: name(i) })
                }
                Event::WeaponReleased { aircraft, target } if aircraft.0 as usize == i => {
                    push(TraceEvent::Release {
                        aircraft: name(i),
                        target: layout
                            .entities
                            .get(target.0 as usize)
                            .map(|e| e.id.clone())
                            .unwrap_or_default(),
                    })
                }
                _ => {}
            }
        }
        if a.status == b.status {
            continue;
        }
        match b.status {
            FlightStatus::Destroyed => push(TraceEvent::Lost { aircraft: name(i) }),
            FlightStatus::Returning => push(TraceEvent::Returning {
                aircraft: name(i),
                abort: b.abort.map(AbortReason::name),
            }),
            FlightStatus::Landed => push(TraceEvent::Landed { aircraft: name(i) }),
            FlightStatus::Diverted => push(TraceEvent::Diverted { aircraft: name(i) }),
            FlightStatus::Ground | FlightStatus::Airborne => {}
        }
    }
    for (k, (a, b)) in prev.entities.iter().zip(&now.entities).enumerate() {
        if let (Some(m0), Some(m1)) = (a.magazine, b.magazine) {
            if m1 < m0 {
                out.push((
                    step,
                    TraceEvent::Launch {
                        by: layout.entities[k].id.clone(),
                        missiles: m0 - m1,
                    },
                ));
            }
        }
    }
    for (k, (a, b)) in prev.fighters.iter().zip(&now.fighters).enumerate() {
        if b.magazine < a.magazine {
            out.push((
                step,
                TraceEvent::Launch {
                    by: layout.fighters[k].id.clone(),
                    missiles: a.magazine - b.magazine,
                },
            ));
        }
    }
    for (k, (a, b)) in prev.entities.iter().zip(&now.entities).enumerate() {
        if a.alive && !b.alive {
            out.push((
                step,
                TraceEvent::Destroyed {
                    entity: layout.entities[k].id.clone(),
                },
            ));
        }
    }
}

/// What the trajectory file's header line says about the battle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TraceHeader {
    /// The scenario's name.
    pub scenario: String,
    /// `medium` or `high`.
    pub fidelity: String,
    /// Campaign seed.
    pub seed: u64,
    /// Trial index within the run (0-based; it keys the novelty draw).
    pub trial: u32,
    /// Battle index within the campaign (0-based).
    pub battle: u32,
    /// The novelty's name, if any.
    pub novelty: Option<String>,
    /// Whether it acted in this battle.
    pub novelty_active: bool,
    /// Its applied strength.
    pub novelty_applied: Option<f64>,
    /// The route's moves in notation.
    pub route: String,
}

/// Version of the trajectory schema written in every header line.
pub const TRAJECTORY_SCHEMA: &str = "hydra-exp.trajectory/1";

fn round1(x: f64) -> f64 {
    (x * 10.0).round() / 10.0
}

fn round3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

fn status_name(s: FlightStatus) -> &'static str {
    match s {
        FlightStatus::Ground => "ground",
        FlightStatus::Airborne => "airborne",
        FlightStatus::Returning => "returning",
        FlightStatus::Landed => "landed",
        FlightStatus::Destroyed => "destroyed",
        FlightStatus::Diverted => "diverted",
    }
}

fn fate_name(f: &Fate) -> &'static str {
    match f {
        Fate::Landed => "landed",
        Fate::Destroyed { .. } => "destroyed",
        Fate::Diverted { .. } => "diverted",
    }
}

#[derive(Serialize)]
struct HeaderRow<'a> {
    #[serde(rename = "type")]
    kind: &'static str,
    schema: &'static str,
    #[serde(flatten)]
    header: &'a TraceHeader,
    time_unit: &'static str,
    aircraft: &'a [String],
}

#[derive(Serialize)]
struct StateRow<'a> {
    #[serde(rename = "type")]
    kind: &'static str,
    step: u64,
    time: f64,
    aircraft: &'a str,
    status: &'static str,
    cell: [i64; 2],
    x: f64,
    y: f64,
    x_m: Option<f64>,
    y_m: Option<f64>,
    fuel: serde_json::Value,
    missiles: u32,
    abort: Option<&'static str>,
}

#[derive(Serialize)]
struct EventRow<'a> {
    #[serde(rename = "type")]
    kind: &'static str,
    step: u64,
    time: f64,
    #[serde(flatten)]
    event: &'a TraceEvent,
}

#[derive(Serialize)]
struct FateRow<'a> {
    aircraft: &'a str,
    fate: &'static str,
    final_cell: [i64; 2],
    abort: Option<&'static str>,
    missiles: u32,
    fuel: u32,
}

#[derive(Serialize)]
struct OutcomeRow<'a> {
    #[serde(rename = "type")]
    kind: &'static str,
    target_destroyed: bool,
    target_hp_left: i64,
    losses: usize,
    steps: u32,
    sam_salvos: u32,
    fighter_salvos: u32,
    protected_destroyed: &'a [String],
    novelty_active: bool,
    aircraft: Vec<FateRow<'a>>,
}

impl Trace {
    /// The trajectory as JSON lines (schema [`TRAJECTORY_SCHEMA`], docs/simulation.md):
    /// one `header` line, then per kept step one `state` line per aircraft followed by that
    /// step's `event` lines, then one `outcome` line. Keys come in a fixed order; numbers are
    /// rounded (metres and HF fuel to 0.1, map units and seconds to 0.001), so the bytes
    /// are stable.
    pub fn to_jsonl(&self, header: &TraceHeader, outcome: &BattleOutcome) -> String {
        let mut out = String::new();
        let mut line = |r: Result<String, serde_json::Error>| {
            // Serialising these plain structs cannot fail; an error would leave a blank line.
            out.push_str(&r.unwrap_or_default());
            out.push('\n');
        };
        let hf = self.layout.dt_s.is_some();
        line(serde_json::to_string(&HeaderRow {
            kind: "header",
            schema: TRAJECTORY_SCHEMA,
            header,
            time_unit: if hf { "s" } else { "tick" },
            aircraft: &self.layout.aircraft,
        }));
        let mut ev = self.events.iter().peekable();
        for s in &self.snapshots {
            let time = round3(self.time(s.step));
            for (i, a) in s.aircraft.iter().enumerate() {
                line(serde_json::to_string(&StateRow {
                    kind: "state",
                    step: s.step,
                    time,
                    aircraft: self.layout.aircraft.get(i).map_or("", String::as_str),
                    status: status_name(a.status),
                    cell: [a.cell.x, a.cell.y],
                    x: round3(a.point[0]),
                    y: round3(a.point[1]),
                    x_m: a.position_m.map(|p| round1(p[0])),
                    y_m: a.position_m.map(|p| round1(p[1])),
                    fuel: if hf {
                        round1(a.fuel).into()
                    } else {
                        (a.fuel as u64).into()
                    },
                    missiles: a.missiles,
                    abort: a.abort.map(AbortReason::name),
                }));
            }
            while let Some((step, e)) = ev.next_if(|(step, _)| *step <= s.step) {
                line(serde_json::to_string(&EventRow {
                    kind: "event",
                    step: *step,
                    time: round3(self.time(*step)),
                    event: e,
                }));
            }
        }
        line(serde_json::to_string(&OutcomeRow {
            kind: "outcome",
            target_destroyed: outcome.target_destroyed,
            target_hp_left: outcome.target_hp_left,
            losses: outcome.losses(),
            steps: outcome.ticks,
            sam_salvos: outcome.sam_salvos,
            fighter_salvos: outcome.fighter_salvos,
            protected_destroyed: &outcome.protected_destroyed,
            novelty_active: outcome.novelty_active,
            aircraft: outcome
                .aircraft
                .iter()
                .map(|a| FateRow {
                    aircraft: &a.id,
                    fate: fate_name(&a.fate),
                    final_cell: [a.final_cell.x, a.final_cell.y],
                    abort: a.abort.map(AbortReason::name),
                    missiles: a.missiles,
                    fuel: a.fuel,
                })
                .collect(),
        }));
        out
    }
}
