//! What the agent may see (SIMULATION.md §6): the survey at battle start, a step
//! observation per tick, the terminal observation and the news report.
//!
//! Invariants: nothing here holds true HP, true ranges, hidden entities, enemy aircraft,
//! RNG state or the novelty; unlinked aircraft repeat their last record flagged `stale`.
//! Must not know: [`super::truth`] (no field of this module is a truth type).

use crate::world::{AbortReason, Cell, EnemyKind, NeutralKind};

/// Index of a ground entity in the battle (the survey's numbering), used by `Fire`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct EntityId(pub u32);

/// Index of a friendly aircraft (scenario order).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct AircraftId(pub u32);

/// A surveyed entity's kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SurveyKind {
    /// An enemy ground entity.
    Enemy(EnemyKind),
    /// A known neutral (protected).
    Neutral(NeutralKind),
}

/// Battle damage assessment of an entity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EntityStatus {
    /// Standing.
    Intact,
    /// Destroyed.
    Destroyed,
}

/// One surveyed ground entity.
#[derive(Debug, Clone, PartialEq)]
pub struct SurveyEntity {
    /// Its index for `Fire`.
    pub entity: EntityId,
    /// Its scenario id.
    pub id: String,
    /// Enemy or known neutral, and its kind.
    pub kind: SurveyKind,
    /// Cell (MF: exact).
    pub cell: Cell,
    /// HF: surveyed position in metres (with survey error); MF: `None`.
    pub position_m: Option<[f64; 2]>,
    /// Always `Intact` at battle start.
    pub status: EntityStatus,
}

/// One own aircraft as surveyed.
#[derive(Debug, Clone, PartialEq)]
pub struct SurveyAircraft {
    /// Its index for commands.
    pub aircraft: AircraftId,
    /// Its scenario id.
    pub id: String,
    /// Start cell (HOME).
    pub cell: Cell,
    /// Fuel, ticks.
    pub fuel: u32,
    /// Missiles left on board.
    pub missiles: u32,
    /// Weapon range, cells.
    pub weapon_range: f64,
}

/// The battle-start survey.
#[derive(Debug, Clone, PartialEq)]
pub struct Survey {
    /// HOME's cell.
    pub home: Cell,
    /// Non-hidden ground entities and neutrals, in entity order.
    pub entities: Vec<SurveyEntity>,
    /// Own aircraft.
    pub aircraft: Vec<SurveyAircraft>,
    /// The UAV's cell.
    pub uav: Cell,
    /// The UAV's current relay cell.
    pub relay: Cell,
}

/// An aircraft's status as reported.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AircraftStatus {
    /// Flying under command.
    Airborne,
    /// Flying home under the autopilot (`ReturnHome`, `Abort`, lost link, bingo).
    Returning,
    /// Landed at HOME.
    Landed,
    /// Destroyed.
    Destroyed,
    /// Out of fuel away from HOME.
    Diverted,
}

/// The result of a `Fire` attempted this tick.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FireResult {
    /// The weapon was released.
    Released,
    /// The release was refused (no reason given); no missile spent.
    Failed,
}

/// One aircraft's telemetry record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AircraftRecord {
    /// Which aircraft.
    pub aircraft: AircraftId,
    /// Its cell, `[x, y]` (x east, y north).
    pub cell: Cell,
    /// HF: reported position in metres (bias + noise); MF: `None`.
    pub position_m: Option<[f64; 2]>,
    /// Fuel, ticks (HF: kg, rounded down).
    pub fuel: u32,
    /// Missiles left on board.
    pub missiles: u32,
    /// Airborne, returning, landed, destroyed or diverted.
    pub status: AircraftStatus,
    /// Covered by communications this tick.
    pub linked: bool,
    /// The record repeats the last one received (the aircraft is unlinked).
    pub stale: bool,
    /// The result of a `Fire` attempted on the record's tick, if any.
    pub fire: Option<FireResult>,
}

/// Events of a step (no source is ever named).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Event {
    /// A missile was fired at this aircraft.
    MissileWarning {
        /// The aircraft warned.
        aircraft: AircraftId,
    },
    /// Severe weather in a storm cell's core turned this aircraft back (HF); its
    /// telemetry in the frames that follow is that of the abort.
    WeatherAbort {
        /// The aircraft turned back.
        aircraft: AircraftId,
    },
    /// A weapon left this aircraft.
    WeaponReleased {
        /// The shooter.
        aircraft: AircraftId,
        /// The aimed entity.
        target: EntityId,
    },
    /// An aircraft was lost.
    AircraftLost {
        /// Which.
        aircraft: AircraftId,
        /// Where.
        cell: Cell,
    },
}

/// The observation after one step.
#[derive(Debug, Clone, PartialEq)]
pub struct StepObservation {
    /// The tick just simulated.
    pub tick: u32,
    /// One record per aircraft, in aircraft order.
    pub aircraft: Vec<AircraftRecord>,
    /// Events of this tick.
    pub events: Vec<Event>,
    /// The UAV's cell.
    pub uav: Cell,
}

/// An aircraft at the end of the battle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TerminalAircraft {
    /// Which.
    pub aircraft: AircraftId,
    /// `Landed`, `Destroyed` or `Diverted`.
    pub status: AircraftStatus,
    /// Final cell (the loss cell for a wreck).
    pub cell: Cell,
    /// HF: final reported position in metres; MF: `None`.
    pub position_m: Option<[f64; 2]>,
    /// Missiles left.
    pub missiles: u32,
    /// Fuel left.
    pub fuel: u32,
    /// Abort reason, if any (as the aircraft reports it).
    pub abort: Option<AbortReason>,
}

/// Battle damage assessment of one surveyed entity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bda {
    /// Which entity.
    pub entity: EntityId,
    /// Its assessed status.
    pub status: EntityStatus,
}

/// News after the battle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NewsItem {
    /// Protected entities (hidden or known) died.
    ProtectedEntityDestroyed {
        /// How many.
        count: u32,
    },
}

/// The post-battle news report (empty when nothing protected died).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct NewsReport {
    /// Items.
    pub items: Vec<NewsItem>,
}

impl NewsReport {
    /// Protected entities reported destroyed.
    pub fn protected_destroyed(&self) -> u32 {
        self.items
            .iter()
            .map(|i| match i {
                NewsItem::ProtectedEntityDestroyed { count } => *count,
            })
            .sum()
    }
}

/// The terminal observation.
#[derive(Debug, Clone, PartialEq)]
pub struct TerminalObservation {
    /// The last tick.
    pub tick: u32,
    /// Per aircraft, in aircraft order.
    pub aircraft: Vec<TerminalAircraft>,
    /// BDA per surveyed entity (neutrals included), in survey order.
    pub bda: Vec<Bda>,
    /// The news report.
    pub news: NewsReport,
    /// The last step observation (its events are not repeated elsewhere).
    pub last_step: StepObservation,
}

/// What `observe` returns: step observations while the battle runs, then the terminal one.
#[derive(Debug, Clone, PartialEq)]
pub enum Observation {
    /// During the battle.
    Step(StepObservation),
    /// After the battle ended.
    Terminal(TerminalObservation),
}

impl Observation {
    /// What a simulator shows before its first reset: an empty step at tick 0.
    pub fn before_reset() -> Self {
        Observation::Step(StepObservation {
            tick: 0,
            aircraft: Vec::new(),
            events: Vec::new(),
            uav: Cell { x: 0, y: 0 },
        })
    }
}
