//! The high-fidelity battle loop (SIMULATION.md §4): coordinated-turn kinematics with
//! L1-like leg guidance, fuel and bingo, OU wind on a per-battle mean, the Rankine vortex,
//! Swerling I radars with α-β tracks and EW cueing, the SAM launch computer, PN missiles
//! with warning and beam evasion, the JDAM-like weapon, 1 Hz lossy comms through the UAV,
//! Gamma command delays with a per-battle clock offset, and per-battle nuisance.
//!
//! Invariants: one `step` is `dt_s`; time is `step · dt`, never accumulated; every draw
//! comes from the battle key's named streams in a fixed order (nuisance at reset in the
//! order documented in docs/simulation.md); aircraft, entities, missiles in index order.
//! Must not know: PDDL, the agent.

use crate::domains::military::sim::observation::{
    AircraftId, AircraftRecord, AircraftStatus, Bda, EntityId, EntityStatus, Event, FireResult,
    NewsItem, NewsReport, Observation, StepObservation, Survey, SurveyAircraft, SurveyEntity,
    SurveyKind, TerminalAircraft, TerminalObservation,
};
use crate::domains::military::sim::truth::{
    AircraftOutcome, BattleOutcome, Fate, GroundTruth, NoveltyEffect, NoveltyInstance,
    PrimitiveCounts,
};
use crate::domains::military::sim::{SimTime, Simulator};
use crate::rng::{BattleKey, Rng, Stream};
use crate::world::preset::HighPreset;
use crate::world::AbortReason;
use crate::world::{Cell, EnemyKind, Scenario};

mod inspect;

use super::physics::{
    launch_ok, missile_pk, missile_step, rankine, snr_gain, snr_with_gain, within, wrap, AlphaBeta,
    MissileState, OuStep, Swerling, V2,
};

/// A command to one aircraft; it acts after a Gamma delay plus the battle's clock offset.
#[derive(Debug, Clone, PartialEq)]
pub enum FlightCommand {
    /// Upload a mission: outbound waypoints (m; the last is the fire waypoint), `shots`
    /// releases at `target` there (none for a wingman), then home along the flown legs.
    Mission {
        /// Which aircraft.
        aircraft: AircraftId,
        /// Waypoints in metres.
        waypoints: Vec<[f64; 2]>,
        /// Aimed entity, if this aircraft is a shooter.
        target: Option<EntityId>,
        /// Releases.
        shots: u32,
    },
    /// Take over a release task (accepted only before the aircraft turns for home).
    TakeShot {
        /// Which aircraft.
        aircraft: AircraftId,
        /// Aimed entity.
        target: EntityId,
        /// Releases.
        shots: u32,
    },
    /// Return home along the flown legs.
    ReturnHome {
        /// Which aircraft.
        aircraft: AircraftId,
    },
    /// Send the UAV to relay from this point (m) instead of the scenario's relay cell. It
    /// takes effect at once, without an actuation delay (the UAV's route is planned from
    /// take-off, so the command is meant for the first step).
    Relay {
        /// The relay point in metres.
        point: [f64; 2],
    },
}

impl FlightCommand {
    fn aircraft(&self) -> Option<usize> {
        match self {
            FlightCommand::Mission { aircraft, .. }
            | FlightCommand::TakeShot { aircraft, .. }
            | FlightCommand::ReturnHome { aircraft } => Some(aircraft.0 as usize),
            FlightCommand::Relay { .. } => None,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum JetState {
    Ground,
    Airborne,
    Landed,
    Destroyed { pos: V2, step: u64 },
    Diverted,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    Outbound,
    Releasing,
    Returning,
}

#[derive(Debug, Clone)]
struct Jet {
    id: String,
    pos: V2,
    psi: f64,
    /// `(cos ψ, sin ψ)`, kept with ψ.
    dir: V2,
    phi: f64,
    v: f64,
    fuel: f64,
    missiles: u32,
    state: JetState,
    takeoff_s: Option<f64>,
    waypoints: Vec<V2>,
    leg: usize,
    leg_start: V2,
    /// The current leg's unit vector, keyed by the bits of its start and end (so a reused
    /// value is the one `fly` would compute).
    leg_unit: Option<([u64; 4], V2)>,
    flown: Vec<V2>,
    /// `(flown.len(), S)`: S = the summed computed lengths between consecutive flown
    /// waypoints, for the bingo bound ([`Jet::way_home_bound`]).
    flown_sum: (usize, f64),
    home_route: Vec<V2>,
    phase: Phase,
    target: Option<usize>,
    shots: u32,
    first_try_s: f64,
    next_try_s: f64,
    fire_result: Option<FireResult>,
    abort: Option<AbortReason>,
    last_frame_s: f64,
    linked: bool,
    evade_until_s: f64,
    evade_from: Option<V2>,
    last_record: AircraftRecord,
    landing: V2,
}

#[derive(Debug, Clone)]
struct Ground {
    id: String,
    pos: V2,
    surveyed: V2,
    cell: Cell,
    hp: i64,
    alive: bool,
    protected: bool,
    survey: Option<SurveyKind>,
    is_sam: bool,
    is_ew: bool,
}

impl Ground {
    /// A standing entity at `pos` in `cell`, surveyed where it stands (the survey error is
    /// drawn afterwards); neither a SAM site nor an EW radar.
    fn standing(
        id: String,
        cell: Cell,
        pos: V2,
        hp: i64,
        protected: bool,
        survey: Option<SurveyKind>,
    ) -> Self {
        Ground {
            id,
            pos,
            surveyed: pos,
            cell,
            hp,
            alive: true,
            protected,
            survey,
            is_sam: false,
            is_ew: false,
        }
    }
}

#[derive(Debug, Clone, Copy, Default)]
struct Track {
    hits: u32,
    filter: AlphaBeta,
    firm_since_s: Option<f64>,
    ew_cued: bool,
    last_scan_s: f64,
}

#[derive(Debug, Clone, Copy)]
struct HfMobility {
    speed: f64,
    cue: f64,
    setup: f64,
    budget_m: f64,
    moved_m: f64,
    last_move_s: f64,
}

#[derive(Debug, Clone)]
struct HfFighter {
    id: String,
    pos: V2,
    centre: V2,
    ring_r: f64,
    angle: f64,
    speed: f64,
    detect: Option<(f64, f64)>,
    chasing: Option<usize>,
    range: f64,
    pk: f64,
    magazine: u32,
    salvo: u32,
    in_flight: Vec<(f64, usize)>,
    salvos: u32,
    /// Cached ring rotation `(ω·dt, cos, sin)`.
    rot: (f64, f64, f64),
}

#[derive(Debug, Clone)]
struct Sam {
    mobile: Option<HfMobility>,
    entity: usize,
    range: f64,
    magazine: u32,
    tracks: Vec<Track>,
    salvo_in_flight: u32,
    ready_at_s: f64,
    second: Option<(f64, usize)>,
    salvos: u32,
    launched: u32,
}

#[derive(Debug, Clone)]
struct InFlight {
    m: MissileState,
    sam: usize,
    target: usize,
    warn_at_s: Option<f64>,
}

#[derive(Debug, Clone, Copy)]
struct Bomb {
    impact_s: f64,
    target: usize,
    point: V2,
    dud: bool,
}

#[derive(Debug, Clone)]
struct Battle {
    step: u64,
    grid: crate::world::Grid,
    cell_m: f64,
    home: V2,
    jets: Vec<Jet>,
    ground: Vec<Ground>,
    target: Option<usize>,
    sams: Vec<Sam>,
    missiles: Vec<InFlight>,
    bombs: Vec<Bomb>,
    pending: Vec<(f64, FlightCommand)>,
    relay: V2,
    uav: V2,
    wind_mean: V2,
    gust: V2,
    vortex: Option<(V2, f64)>,
    swarm: Option<(V2, f64, f64)>,
    fighters: Vec<HfFighter>,
    no_fire: Vec<(V2, f64)>,
    home_radius: f64,
    relay_radius: f64,
    degraded: bool,
    tele_bias: V2,
    clock_offset: f64,
    actuation: Rng,
    environment: Rng,
    threat: Rng,
    sensor: Rng,
    comms: Rng,
    weapon: Rng,
    obs: StepObservation,
    terminal: Option<TerminalObservation>,
    counts: PrimitiveCounts,
    novelty_active: bool,
    hp_hits: u32,
    every: Every,
}

/// Per-battle constants derived from the preset (which never changes under a `HighSim`)
/// and the nuisance draws, computed once at reset with the very operations the step used
/// to repeat, so every value is the one it would recompute.
#[derive(Debug, Clone, Copy)]
struct Every {
    /// Steps between gust updates, comms frames, SAM scans, EW scans.
    wind: u64,
    frame: u64,
    scan: u64,
    ew_scan: u64,
    gust: OuStep,
    /// `10^{b/10}` of the battle's SNR bias.
    snr_gain: f64,
    swerling: Swerling,
}

impl Every {
    fn new(h: &HighPreset, snr_bias: f64) -> Self {
        let dt = h.dt_s;
        let steps = |s: f64| libm::round(s / dt).max(1.0) as u64;
        Every {
            wind: steps(h.wind.update_s),
            frame: steps(h.comms.frame_s),
            scan: steps(h.radar.scan_s),
            ew_scan: steps(h.radar.ew_scan_s),
            gust: OuStep::new(h.wind.gust_sd_mps, h.wind.gust_tau_s, h.wind.update_s),
            snr_gain: snr_gain(snr_bias),
            swerling: Swerling::new(h.radar.false_alarm),
        }
    }
}

/// The high-fidelity simulator.
#[derive(Debug, Clone)]
pub struct HighSim {
    preset: HighPreset,
    battle: Option<Box<Battle>>,
}

impl HighSim {
    /// A simulator with this preset; call [`Simulator::reset`] before stepping.
    pub fn new(preset: HighPreset) -> Self {
        HighSim {
            preset,
            battle: None,
        }
    }

    /// The preset in use.
    pub fn preset(&self) -> &HighPreset {
        &self.preset
    }
}

fn centre(c: Cell, cell_m: f64) -> V2 {
    V2::new((c.x as f64 + 0.5) * cell_m, (c.y as f64 + 0.5) * cell_m)
}

fn cell_of(p: V2, cell_m: f64) -> Cell {
    Cell {
        x: libm::floor(p.x / cell_m) as i64,
        y: libm::floor(p.y / cell_m) as i64,
    }
}

/// `P_link(d) = 1/(1 + exp((d − R)/scale))`.
fn p_link(d: f64, r: f64, scale: f64) -> f64 {
    1.0 / (1.0 + libm::exp((d - r) / scale))
}

impl Jet {
    fn airborne(&self) -> bool {
        self.state == JetState::Airborne
    }

    fn status(&self) -> AircraftStatus {
        match self.state {
            JetState::Ground => AircraftStatus::Airborne,
            JetState::Airborne if self.phase == Phase::Returning => AircraftStatus::Returning,
            JetState::Airborne => AircraftStatus::Airborne,
            JetState::Landed => AircraftStatus::Landed,
            JetState::Destroyed { .. } => AircraftStatus::Destroyed,
            JetState::Diverted => AircraftStatus::Diverted,
        }
    }

    fn start_return(&mut self) {
        if self.phase == Phase::Returning {
            return;
        }
        self.phase = Phase::Returning;
        // Flown legs reversed: back through the reached waypoints to HOME.
        self.home_route = self.flown.iter().rev().copied().collect();
        self.leg = 0;
        self.leg_start = self.pos;
    }

    /// An upper bound of [`Jet::way_home`] before the return (`|dx| + |dy|` to the last
    /// flown waypoint plus the cached sum of the legs, widened by 10⁻⁹, which covers the
    /// sums' rounding many times over). The bingo threshold is monotone in L_home, so fuel
    /// above the threshold at the bound is above it at `way_home()`: no square roots on
    /// the many steps far from bingo.
    fn way_home_bound(&mut self) -> f64 {
        if self.flown_sum.0 != self.flown.len() {
            let mut s = 0.0;
            for w in self.flown.windows(2).rev() {
                s += w[0].minus(w[1]).norm();
            }
            self.flown_sum = (self.flown.len(), s);
        }
        let last = self.flown.last().copied().unwrap_or(self.pos);
        let d = last.minus(self.pos);
        (d.x.abs() + d.y.abs() + self.flown_sum.1) * (1.0 + 1e-9)
    }

    /// The remaining way home along the flown legs, m (bingo's L_home).
    fn way_home(&self) -> f64 {
        let mut d = 0.0;
        let mut p = self.pos;
        let mut walk = |q: V2| {
            d += q.minus(p).norm();
            p = q;
        };
        if self.phase == Phase::Returning {
            let from = self.leg.min(self.home_route.len());
            self.home_route[from..].iter().for_each(|&q| walk(q));
        } else {
            self.flown.iter().rev().for_each(|&q| walk(q));
        }
        d
    }
}

impl Simulator for HighSim {
    type Command = FlightCommand;

    fn reset(
        &mut self,
        key: BattleKey,
        scenario: &Scenario,
        novelty: Option<&NoveltyInstance>,
    ) -> Survey {
        let h = &self.preset;
        let cell_m = scenario.cell_km * 1000.0;
        let mut nuisance = key.rng(Stream::Nuisance);
        // Nuisance, in this fixed order: GPS-degraded flag, survey error per entity and
        // axis, telemetry bias, SNR bias, clock offset, mean wind, landing offsets; then
        // the hidden entities' placement when that novelty acts.
        let degraded = nuisance.chance(h.weapon.gps_degraded_probability);
        let mut ground = ground_entities(scenario, cell_m);
        for g in &mut ground {
            let ex = nuisance.normal(0.0, h.nuisance.survey_sd_m);
            let ey = nuisance.normal(0.0, h.nuisance.survey_sd_m);
            g.surveyed = g.pos.plus(V2::new(ex, ey));
        }
        let offsets = Offsets::draw(h, degraded, &mut nuisance);
        let jets = jets_at_home(h, scenario, cell_m, &mut nuisance);
        let mut b = Battle::new(h, key, scenario, cell_m, jets, ground, offsets);
        let mut effects = Effects::default();
        if let Some(n) = novelty.filter(|n| n.active_in(key.battle)) {
            b.novelty_active = true;
            effects = apply_novelty(&mut b, h, &n.effect, &mut nuisance);
        }
        place_fighters(&mut b, h, scenario, &mut effects, key);
        place_sams(&mut b, h, &effects);
        b.obs.aircraft = b.jets.iter().map(|j| j.last_record).collect();
        let survey = survey_of(&b, h, scenario);
        self.battle = Some(Box::new(b));
        survey
    }

    fn step(&mut self, commands: &[FlightCommand]) {
        let h = &self.preset;
        let Some(b) = self.battle.as_mut() else {
            return;
        };
        if b.terminal.is_some() {
            return;
        }
        let dt = h.dt_s;
        let t0 = b.step as f64 * dt;
        b.step += 1;
        let now = b.step as f64 * dt;
        b.obs.tick = b.step as u32;
        b.obs.events.clear();

        // Dispatch: each command acts after Gamma(k=2, θ) plus the clock offset.
        for c in commands {
            if let FlightCommand::Relay { point } = c {
                b.relay = V2::new(point[0], point[1]);
                continue;
            }
            let delay = b.actuation.gamma2(h.timing.delay_scale_s) + b.clock_offset;
            b.pending.push((t0 + delay.max(0.0), c.clone()));
        }
        let mut due = Vec::new();
        b.pending.retain(|(t, c)| {
            if *t <= now {
                due.push(c.clone());
                false
            } else {
                true
            }
        });
        for c in due {
            apply_command(b, h, c, now);
        }

        // Wind: exact OU gust step at update_s.
        if b.step % b.every.wind == 0 {
            b.gust.x = b.every.gust.step(b.gust.x, &mut b.environment);
            b.gust.y = b.every.gust.step(b.gust.y, &mut b.environment);
        }

        // Aircraft: guidance, kinematics, fuel, captures, releases.
        for i in 0..b.jets.len() {
            fly(b, h, i, now);
        }

        // Severe weather in a storm cell's core: a weather abort with the preset's hazard.
        weather_aborts(b, h);

        // Comms frames at 1 Hz.
        if b.step % b.every.frame == 0 {
            // UAV: straight to the relay at its speed, then a circular orbit (its
            // position matters only to frames, so it is computed at frame times).
            {
                let d = b.relay.minus(b.home);
                let len = d.norm();
                let s = h.translation.uav_speed_mps * now;
                b.uav = if s <= len {
                    b.home.plus(d.scale(s / len.max(1.0)))
                } else {
                    let a = (s - len) / h.translation.uav_orbit_m;
                    b.relay.plus(V2::polar(a).scale(h.translation.uav_orbit_m))
                };
                b.obs.uav = cell_of(b.uav, b.cell_m);
            }
            frames(b, h, now);
        }

        // Enemy motion and air-to-air fire; swarm hazard.
        enemies(b, h, now);

        // Radars and the SAM launch computer.
        if b.step % b.every.ew_scan == 0 {
            ew_scans(b, h);
        }
        if b.step % b.every.scan == 0 {
            sam_scans(b, h, now);
        }

        // Missiles in flight.
        missiles(b, h, now, dt);

        // Weapons reaching the ground.
        impacts(b, h, now);

        // Onboard logic: lost link, bingo, fuel out.
        for j in b.jets.iter_mut() {
            if !j.airborne() {
                continue;
            }
            if j.phase != Phase::Returning && now - j.last_frame_s >= h.comms.lost_link_s {
                j.abort.get_or_insert(AbortReason::LostLink);
                j.start_return();
            }
            let f = &h.fuel;
            let bingo = |l_home: f64| {
                f.bingo_factor * f.cruise_burn_kgps * l_home / h.kinematics.cruise_speed_mps
                    + f.bingo_reserve_kg
            };
            let monotone =
                f.bingo_factor * f.cruise_burn_kgps >= 0.0 && h.kinematics.cruise_speed_mps > 0.0;
            if j.phase != Phase::Returning
                && !(monotone && j.fuel > bingo(j.way_home_bound()))
                && j.fuel <= bingo(j.way_home())
            {
                j.abort.get_or_insert(AbortReason::Bingo);
                j.start_return();
            }
            if j.fuel <= 0.0 {
                j.fuel = 0.0;
                j.state = JetState::Diverted;
                j.abort.get_or_insert(AbortReason::FuelOut);
            }
        }

        let flying = b
            .jets
            .iter()
            .any(|j| j.airborne() || (j.state == JetState::Ground && j.takeoff_s.is_some()));
        let waiting = !b.pending.is_empty()
            || !b.missiles.is_empty()
            || !b.bombs.is_empty()
            || b.fighters.iter().any(|f| !f.in_flight.is_empty());
        if (!flying && !waiting && b.step > 1) || now >= h.max_time_s {
            for j in b.jets.iter_mut() {
                match j.state {
                    JetState::Airborne => j.state = JetState::Diverted,
                    JetState::Ground => j.state = JetState::Landed,
                    _ => {}
                }
            }
            b.terminal = Some(terminal(b, h));
        }
    }

    fn observe(&self) -> Observation {
        match &self.battle {
            Some(b) => match &b.terminal {
                Some(t) => Observation::Terminal(t.clone()),
                None => Observation::Step(b.obs.clone()),
            },
            None => Observation::before_reset(),
        }
    }

    fn now(&self) -> SimTime {
        SimTime::Step(self.battle.as_ref().map_or(0, |b| b.step))
    }

    fn done(&self) -> bool {
        self.battle.as_ref().is_none_or(|b| b.terminal.is_some())
    }
}

/// The ground entities at their true positions (the survey error is drawn afterwards):
/// the scenario's enemies, then its known neutrals.
fn ground_entities(scenario: &Scenario, cell_m: f64) -> Vec<Ground> {
    let enemies = scenario.enemy.iter().map(|e| Ground {
        is_sam: e.engager.is_some() && e.kind == EnemyKind::SamSite,
        is_ew: e.kind == EnemyKind::Radar,
        ..Ground::standing(
            e.id.clone(),
            e.cell,
            centre(e.cell, cell_m),
            e.hp,
            false,
            Some(SurveyKind::Enemy(e.kind)),
        )
    });
    let neutrals = scenario.neutral.iter().map(|n| {
        Ground::standing(
            n.id.clone(),
            n.cell,
            centre(n.cell, cell_m),
            1,
            true,
            Some(SurveyKind::Neutral(n.kind)),
        )
    });
    enemies.chain(neutrals).collect()
}

/// The per-battle nuisance offsets drawn after the survey errors (docs/simulation.md).
struct Offsets {
    degraded: bool,
    tele_bias: V2,
    snr_bias: f64,
    clock_offset: f64,
    wind_mean: V2,
}

impl Offsets {
    /// Draws the telemetry bias, SNR bias, clock offset and mean wind, in that order.
    fn draw(h: &HighPreset, degraded: bool, nuisance: &mut Rng) -> Self {
        let bias_sd = if degraded {
            h.nuisance.telemetry_bias_degraded_sd_m
        } else {
            h.nuisance.telemetry_bias_sd_m
        };
        let tele_bias = V2::new(nuisance.normal(0.0, bias_sd), nuisance.normal(0.0, bias_sd));
        let snr_bias = nuisance.normal(0.0, h.nuisance.snr_bias_sd_db);
        let clock_offset = nuisance.normal(0.0, h.timing.clock_offset_sd_s);
        let wind_mean = V2::new(
            nuisance.normal(0.0, h.wind.mean_sd_mps),
            nuisance.normal(0.0, h.wind.mean_sd_mps),
        );
        Offsets {
            degraded,
            tele_bias,
            snr_bias,
            clock_offset,
            wind_mean,
        }
    }
}

/// The aircraft on the ground at HOME, each with its landing offset (two nuisance
/// uniforms per aircraft, in scenario order).
fn jets_at_home(h: &HighPreset, scenario: &Scenario, cell_m: f64, nuisance: &mut Rng) -> Vec<Jet> {
    let home = centre(scenario.home.cell, cell_m);
    scenario
        .aircraft
        .iter()
        .enumerate()
        .map(|(i, a)| {
            let r = h.nuisance.landing_radius_m * libm::sqrt(nuisance.uniform());
            let th = 2.0 * std::f64::consts::PI * nuisance.uniform();
            let rec = AircraftRecord {
                aircraft: AircraftId(i as u32),
                cell: scenario.home.cell,
                position_m: Some([home.x, home.y]),
                fuel: h.fuel.mission_kg as u32,
                missiles: a.missiles,
                status: AircraftStatus::Airborne,
                linked: true,
                stale: false,
                fire: None,
            };
            Jet {
                id: a.id.clone(),
                pos: home,
                psi: 0.0,
                dir: V2::new(1.0, 0.0),
                phi: 0.0,
                v: h.kinematics.cruise_speed_mps,
                fuel: h.fuel.mission_kg,
                missiles: a.missiles,
                state: JetState::Ground,
                takeoff_s: None,
                waypoints: Vec::new(),
                leg: 0,
                leg_start: home,
                leg_unit: None,
                flown: vec![home],
                flown_sum: (1, 0.0),
                home_route: Vec::new(),
                phase: Phase::Outbound,
                target: None,
                shots: 0,
                first_try_s: 0.0,
                next_try_s: 0.0,
                fire_result: None,
                abort: None,
                last_frame_s: 0.0,
                linked: true,
                evade_until_s: f64::NEG_INFINITY,
                evade_from: None,
                last_record: rec,
                landing: home.plus(V2::polar(th).scale(r)),
            }
        })
        .collect()
}

impl Battle {
    /// A battle before any novelty acts: the other streams keyed, no engager placed.
    fn new(
        h: &HighPreset,
        key: BattleKey,
        scenario: &Scenario,
        cell_m: f64,
        jets: Vec<Jet>,
        ground: Vec<Ground>,
        o: Offsets,
    ) -> Self {
        let home = centre(scenario.home.cell, cell_m);
        Battle {
            step: 0,
            grid: scenario.grid,
            cell_m,
            home,
            jets,
            target: scenario.enemy.iter().position(|e| e.objective),
            sams: Vec::new(),
            missiles: Vec::new(),
            bombs: Vec::new(),
            pending: Vec::new(),
            relay: centre(scenario.drone.relay, cell_m),
            uav: home,
            wind_mean: o.wind_mean,
            gust: V2::default(),
            vortex: None,
            swarm: None,
            fighters: Vec::new(),
            no_fire: Vec::new(),
            home_radius: h.comms.home_radius_m,
            relay_radius: h.comms.relay_radius_m,
            degraded: o.degraded,
            tele_bias: o.tele_bias,
            clock_offset: o.clock_offset,
            actuation: key.rng(Stream::Actuation),
            environment: key.rng(Stream::Environment),
            threat: key.rng(Stream::Threat),
            sensor: key.rng(Stream::Sensor),
            comms: key.rng(Stream::Comms),
            weapon: key.rng(Stream::Weapon),
            obs: StepObservation {
                tick: 0,
                aircraft: Vec::new(),
                events: Vec::new(),
                uav: scenario.home.cell,
            },
            terminal: None,
            counts: PrimitiveCounts::default(),
            novelty_active: false,
            hp_hits: 0,
            every: Every::new(h, o.snr_bias),
            ground,
        }
    }
}

/// What an active novelty leaves for the engagers placed after it.
#[derive(Default)]
struct Effects {
    /// Added SAM range, m.
    sam_delta: f64,
    /// The SAM site's mobility.
    mobile: Option<HfMobility>,
    /// A patrol fighter's new ring centre.
    shifted: Option<(String, Cell)>,
    /// The advanced fighter.
    advanced: Option<HfFighter>,
}

/// Applies an active novelty to the battle and returns what concerns the engagers placed
/// after it. Hidden entities draw their placement from `nuisance`.
fn apply_novelty(
    b: &mut Battle,
    h: &HighPreset,
    effect: &NoveltyEffect,
    nuisance: &mut Rng,
) -> Effects {
    let cell_m = b.cell_m;
    let mut out = Effects::default();
    match effect {
        NoveltyEffect::SamRange { delta, .. } => out.sam_delta = delta * cell_m,
        NoveltyEffect::TargetHardening { target, delta_hp } => {
            if let Some(g) = b.ground.iter_mut().find(|g| &g.id == target) {
                g.hp += delta_hp;
            }
        }
        NoveltyEffect::NoFireZone { center, radius } => {
            b.no_fire.push((centre(*center, cell_m), radius * cell_m))
        }
        NoveltyEffect::CommShrink {
            home_delta,
            relay_delta,
        } => {
            b.home_radius -= home_delta * cell_m;
            b.relay_radius -= relay_delta * cell_m;
        }
        NoveltyEffect::WeatherZone { center, radius, .. } => {
            let rc = h.vortex.core_m_per_cell * radius.max(h.vortex.min_radius_cells);
            b.vortex = Some((centre(*center, cell_m), rc));
        }
        NoveltyEffect::HiddenProtected { cells } => {
            // HF places each at 50–400 m from the aimpoint, toward its MF cell.
            let (lo, hi) = (50.0, 400.0);
            let t = b.target.map_or(b.home, |t| b.ground[t].pos);
            for (k, c) in cells.iter().enumerate() {
                let dir = centre(*c, cell_m).minus(t);
                let d = lo + (hi - lo) * nuisance.uniform();
                let pos = t.plus(dir.scale(d / dir.norm().max(1.0)));
                b.ground.push(Ground::standing(
                    format!("HIDDEN{}", k + 1),
                    *c,
                    pos,
                    1,
                    true,
                    None,
                ));
            }
        }
        NoveltyEffect::DroneSwarm {
            center,
            p_intercept,
            ..
        } => {
            // Hazard −ln(1−p)/window per second, as a per-step probability.
            let rate = -libm::log(1.0 - p_intercept) / h.swarm.hazard_window_s;
            let p_step = 1.0 - libm::exp(-rate * h.dt_s);
            b.swarm = Some((centre(*center, cell_m), h.swarm.radius_m, p_step));
        }
        NoveltyEffect::SamMobile {
            max_cells,
            hf_speed_mps,
            hf_cue_m,
            hf_setup_s,
            ..
        } => {
            out.mobile = Some(HfMobility {
                speed: *hf_speed_mps,
                cue: *hf_cue_m,
                setup: *hf_setup_s,
                budget_m: f64::from(*max_cells) * cell_m,
                moved_m: 0.0,
                last_move_s: f64::NEG_INFINITY,
            });
        }
        NoveltyEffect::PatrolShift { fighter, center } => {
            out.shifted = Some((fighter.clone(), *center));
        }
        NoveltyEffect::AdvancedFighter {
            id,
            cell,
            ring_radius,
            detect_radius,
            engager,
            hf_speed_mps,
            hf_detect_probability,
            ..
        } => {
            out.advanced = Some(HfFighter {
                id: id.clone(),
                pos: centre(*cell, cell_m),
                centre: centre(*cell, cell_m),
                ring_r: *ring_radius as f64 * cell_m,
                angle: 0.0,
                speed: *hf_speed_mps,
                detect: Some((detect_radius * cell_m, *hf_detect_probability)),
                chasing: None,
                range: h.engagers.advanced_range_m,
                pk: h.engagers.advanced_pk,
                magazine: engager.magazine,
                salvo: engager.salvo,
                in_flight: Vec::new(),
                salvos: 0,
                rot: (0.0, 1.0, 0.0),
            });
        }
    }
    out
}

/// The patrol fighters (on their rings, a shifted one on its new centre), then the
/// advanced fighter; one enemy-motion uniform per fighter, in that order, sets its ring
/// phase.
fn place_fighters(
    b: &mut Battle,
    h: &HighPreset,
    scenario: &Scenario,
    effects: &mut Effects,
    key: BattleKey,
) {
    let cell_m = b.cell_m;
    for f in &scenario.enemy_aircraft {
        let c = match &effects.shifted {
            Some((id, c)) if id == &f.id => *c,
            _ => f.center,
        };
        b.fighters.push(HfFighter {
            id: f.id.clone(),
            pos: centre(c, cell_m),
            centre: centre(c, cell_m),
            ring_r: f.ring_radius as f64 * cell_m,
            angle: 0.0,
            speed: h.engagers.patrol_speed_mps,
            detect: None,
            chasing: None,
            range: h.engagers.patrol_range_m,
            pk: h.engagers.patrol_pk,
            magazine: f.engager.magazine,
            salvo: f.engager.salvo,
            in_flight: Vec::new(),
            salvos: 0,
            rot: (0.0, 1.0, 0.0),
        });
    }
    b.fighters.extend(effects.advanced.take());
    let mut motion = key.rng(Stream::EnemyMotion);
    for f in &mut b.fighters {
        f.angle = 2.0 * std::f64::consts::PI * motion.uniform();
        if f.detect.is_none() {
            f.pos = f.centre.plus(V2::polar(f.angle).scale(f.ring_r));
        }
    }
}

/// One SAM battery per ground SAM site, in entity order.
fn place_sams(b: &mut Battle, h: &HighPreset, effects: &Effects) {
    let n_jets = b.jets.len();
    for (i, g) in b.ground.iter().enumerate() {
        if g.is_sam {
            b.sams.push(Sam {
                mobile: effects.mobile,
                entity: i,
                range: h.sam.max_range_m + effects.sam_delta,
                magazine: h.sam.magazine,
                tracks: vec![Track::default(); n_jets],
                salvo_in_flight: 0,
                ready_at_s: 0.0,
                second: None,
                salvos: 0,
                launched: 0,
            });
        }
    }
}

/// The battle-start survey: every non-hidden ground entity at its surveyed position, the
/// aircraft as they stand at HOME.
fn survey_of(b: &Battle, h: &HighPreset, scenario: &Scenario) -> Survey {
    Survey {
        home: scenario.home.cell,
        entities: b
            .ground
            .iter()
            .enumerate()
            .filter_map(|(i, g)| {
                g.survey.map(|kind| SurveyEntity {
                    entity: EntityId(i as u32),
                    id: g.id.clone(),
                    kind,
                    cell: g.cell,
                    position_m: Some([g.surveyed.x, g.surveyed.y]),
                    status: EntityStatus::Intact,
                })
            })
            .collect(),
        aircraft: scenario
            .aircraft
            .iter()
            .enumerate()
            .map(|(i, a)| SurveyAircraft {
                aircraft: AircraftId(i as u32),
                id: a.id.clone(),
                cell: scenario.home.cell,
                fuel: h.fuel.mission_kg as u32,
                missiles: a.missiles,
                weapon_range: h.weapon.release_range_m / b.cell_m,
            })
            .collect(),
        uav: scenario.home.cell,
        relay: scenario.drone.relay,
    }
}

fn apply_command(b: &mut Battle, h: &HighPreset, c: FlightCommand, now: f64) {
    let Some(i) = c.aircraft() else {
        return;
    };
    let trail = h.timing.trail_s * i as f64;
    let Some(j) = b.jets.get_mut(i) else {
        return;
    };
    match c {
        FlightCommand::Mission {
            waypoints,
            target,
            shots,
            ..
        } => {
            if j.state != JetState::Ground {
                return;
            }
            j.waypoints = waypoints.iter().map(|w| V2::new(w[0], w[1])).collect();
            j.target = target.map(|t| t.0 as usize);
            j.shots = if target.is_some() { shots } else { 0 };
            j.takeoff_s = Some(now + trail);
        }
        FlightCommand::TakeShot { target, shots, .. } => {
            if j.phase != Phase::Returning && j.missiles > 0 && j.state != JetState::Landed {
                j.target = Some(target.0 as usize);
                j.shots = shots;
                if j.phase == Phase::Releasing {
                    j.first_try_s = now;
                    j.next_try_s = now;
                }
            }
        }
        FlightCommand::ReturnHome { .. } => {
            if j.airborne() {
                j.start_return();
            }
        }
        FlightCommand::Relay { .. } => {}
    }
}

/// Each airborne aircraft not yet returning that is inside the vortex core turns back with
/// probability `1 − e^{−h_w·dt}` this step (one environment draw per such aircraft, in
/// aircraft order; none outside a core, so battles without a storm cell draw nothing).
fn weather_aborts(b: &mut Battle, h: &HighPreset) {
    if b.vortex.is_none() {
        return;
    }
    let p = 1.0 - libm::exp(-h.weather.abort_hazard * h.dt_s);
    for i in 0..b.jets.len() {
        let j = &b.jets[i];
        if !j.airborne() || j.phase == Phase::Returning || !in_core(b, j.pos) {
            continue;
        }
        if b.environment.chance(p) {
            let j = &mut b.jets[i];
            j.abort.get_or_insert(AbortReason::Weather);
            j.start_return();
            b.obs.events.push(Event::WeatherAbort {
                aircraft: AircraftId(i as u32),
            });
        }
    }
}

fn in_core(b: &Battle, p: V2) -> bool {
    b.vortex.is_some_and(|(c, rc)| within(p.minus(c), rc))
}

fn fly(b: &mut Battle, h: &HighPreset, i: usize, now: f64) {
    let k = &h.kinematics;
    let dt = h.dt_s;
    if b.jets[i].state == JetState::Ground {
        let Some(t) = b.jets[i].takeoff_s else {
            return;
        };
        if now < t {
            return;
        }
        let j = &mut b.jets[i];
        j.state = JetState::Airborne;
        j.last_frame_s = now;
        if let Some(w) = j.waypoints.first() {
            let d = w.minus(j.pos);
            j.psi = libm::atan2(d.y, d.x);
            j.dir = V2::polar(j.psi);
        }
        j.leg_start = j.pos;
        if j.waypoints.is_empty() {
            j.start_return();
        }
    }
    if !b.jets[i].airborne() {
        return;
    }
    let vortex_wind = b.vortex.map_or(V2::default(), |(c, rc)| {
        rankine(&h.vortex, rc, b.jets[i].pos.minus(c))
    });
    let wind = b.wind_mean.plus(b.gust).plus(vortex_wind);
    let core = in_core(b, b.jets[i].pos);
    let aim = b.jets[i].target.map(|t| b.ground[t].surveyed);
    let j = &mut b.jets[i];
    // Desired course as a unit vector (no trigonometry on the common path): beam an
    // incoming missile, else the leg with the L1 correction `χ_leg − atan(e_ct/L₁)`, else
    // the aimpoint. cos/sin of `atan(u)` are `1/√(1+u²)`, `u/√(1+u²)`.
    let dir = j.dir;
    let ground_v = dir.scale(j.v).plus(wind);
    let leg_end = match j.phase {
        Phase::Outbound => j.waypoints.get(j.leg).copied(),
        Phase::Returning => j.home_route.get(j.leg).copied(),
        Phase::Releasing => None,
    };
    let unit = |v: V2| v.scale(1.0 / v.norm().max(1e-9));
    let want = if let (true, Some(m)) = (now <= j.evade_until_s, j.evade_from) {
        let u = unit(j.pos.minus(m));
        let (l, r) = (V2::new(-u.y, u.x), V2::new(u.y, -u.x));
        if l.dot(dir) >= r.dot(dir) {
            l
        } else {
            r
        }
    } else if let Some(e) = leg_end {
        let key = [
            j.leg_start.x.to_bits(),
            j.leg_start.y.to_bits(),
            e.x.to_bits(),
            e.y.to_bits(),
        ];
        let eu = match j.leg_unit {
            Some((k, u)) if k == key => u,
            _ => {
                let u = unit(e.minus(j.leg_start));
                j.leg_unit = Some((key, u));
                u
            }
        };
        let q = eu.cross(j.pos.minus(j.leg_start)) / k.l1_m;
        let c = 1.0 / libm::sqrt(1.0 + q * q);
        let sn = -q * c;
        V2::new(eu.x * c - eu.y * sn, eu.x * sn + eu.y * c)
    } else if let Some(a) = aim {
        unit(a.minus(j.pos))
    } else {
        dir
    };
    let phi_max = k.max_bank_deg.to_radians();
    // wrap(χ_des − χ_ground) as the signed angle from the ground track to `want`.
    let err = libm::atan2(ground_v.cross(want), ground_v.dot(want));
    let phi_c = (k.course_gain * err).clamp(-phi_max, phi_max);
    let p_max = k.max_roll_rate_dps.to_radians();
    let v_c = if core {
        k.cruise_speed_mps.min(h.vortex.core_max_airspeed_mps)
    } else {
        k.cruise_speed_mps
    };
    // Semi-implicit Euler: φ and V, then ψ, then position.
    j.phi = (j.phi + ((phi_c - j.phi) / k.bank_tau_s).clamp(-p_max, p_max) * dt)
        .clamp(-phi_max, phi_max);
    j.v = (j.v + ((v_c - j.v) / k.speed_tau_s).clamp(-k.max_accel_mps2, k.max_accel_mps2) * dt)
        .clamp(k.min_speed_mps, k.max_speed_mps);
    let (sin_phi, cos_phi) = libm::sincos(j.phi);
    j.psi = wrap(j.psi + k.gravity_mps2 * (sin_phi / cos_phi) / j.v * dt);
    j.dir = V2::polar(j.psi);
    let vel = j.dir.scale(j.v).plus(wind);
    j.pos = j.pos.plus(vel.scale(dt));
    let n = 1.0 / cos_phi;
    let f = &h.fuel;
    let q = j.v / k.cruise_speed_mps;
    j.fuel -= f.cruise_burn_kgps
        * (f.base_fraction + f.speed_fraction * q * q * q)
        * (1.0 + f.load_penalty * (n - 1.0))
        * dt;

    // Captures.
    match j.phase {
        Phase::Outbound => {
            if let Some(e) = leg_end {
                if reached(j.pos, j.leg_start, e, k.capture_m) {
                    j.flown.push(e);
                    j.leg += 1;
                    j.leg_start = e;
                    if j.leg >= j.waypoints.len() {
                        if j.shots > 0 && j.target.is_some() {
                            j.phase = Phase::Releasing;
                            j.first_try_s = now;
                            j.next_try_s = now;
                        } else {
                            j.start_return();
                        }
                    }
                }
            }
        }
        Phase::Returning => {
            if let Some(e) = leg_end {
                if reached(j.pos, j.leg_start, e, k.capture_m) {
                    j.leg += 1;
                    j.leg_start = e;
                    if j.leg >= j.home_route.len() {
                        j.state = JetState::Landed;
                        j.pos = j.landing;
                    }
                }
            } else {
                j.state = JetState::Landed;
                j.pos = j.landing;
            }
        }
        Phase::Releasing => {}
    }
    if j.phase == Phase::Releasing && now >= j.next_try_s {
        release_attempt(b, h, i, now);
    }
}

/// Whether a jet at `pos` on the leg `start → end` has reached `end`: within the capture
/// radius, or past the plane through `end` square to the leg. The second rule keeps a jet
/// that passes wide of a waypoint (a turn tighter than its radius, wind) from flying on
/// along the leg's extension until its fuel is gone.
fn reached(pos: V2, start: V2, end: V2, capture_m: f64) -> bool {
    let leg = end.minus(start);
    within(pos.minus(end), capture_m) || pos.minus(end).dot(leg) >= 0.0
}

fn release_attempt(b: &mut Battle, h: &HighPreset, i: usize, now: f64) {
    let w = &h.weapon;
    let core = in_core(b, b.jets[i].pos);
    let j = &b.jets[i];
    let Some(t) = j.target else {
        return;
    };
    let aim = b.ground[t].surveyed;
    let d = aim.minus(j.pos);
    let off = wrap(libm::atan2(d.y, d.x) - j.psi).abs();
    let geometry = d.norm() <= w.release_range_m
        && off <= w.off_boresight_deg.to_radians()
        && now - j.last_frame_s <= w.link_window_s
        && !core
        && !b.no_fire.iter().any(|(c, r)| within(j.pos.minus(*c), *r))
        && j.missiles > 0;
    // Releases are at the surveyed coordinates: the aircraft cannot see that an earlier
    // weapon destroyed the target (BDA comes after the battle), so a planned second release
    // goes ahead, as the agent's model predicts, rather than timing out over the target.
    let lock = geometry && b.weapon.chance(w.lock_probability);
    let j = &mut b.jets[i];
    if lock {
        j.missiles -= 1;
        j.shots -= 1;
        j.fire_result = Some(FireResult::Released);
        b.obs.events.push(Event::WeaponReleased {
            aircraft: AircraftId(i as u32),
            target: EntityId(t as u32),
        });
        let sigma_e = if b.degraded {
            w.gps_degraded_cep_m
        } else {
            w.cep_m
        } / libm::sqrt(2.0 * libm::log(2.0));
        let err = V2::new(b.weapon.normal(0.0, sigma_e), b.weapon.normal(0.0, sigma_e));
        let dud = b.weapon.chance(w.dud_probability);
        b.bombs.push(Bomb {
            impact_s: now + d.norm() / w.glide_speed_mps,
            target: t,
            point: aim.plus(err),
            dud,
        });
        j.first_try_s = now;
        j.next_try_s = now + w.lock_retry_s;
        if j.shots == 0 {
            j.start_return();
        }
    } else {
        j.fire_result = Some(FireResult::Failed);
        j.next_try_s = now + w.lock_retry_s;
        if now - j.first_try_s >= w.lock_timeout_s {
            j.abort.get_or_insert(AbortReason::FireFailed);
            j.start_return();
        }
    }
}

fn frames(b: &mut Battle, h: &HighPreset, now: f64) {
    let c = &h.comms;
    // The link probabilities are pure, so the relay ones are computed only when the
    // direct frame failed (the draws are taken all the same).
    let mut uav_home = None;
    for i in 0..b.jets.len() {
        let j = &b.jets[i];
        let core = in_core(b, j.pos);
        let k = if core { c.vortex_factor } else { 1.0 };
        let direct = p_link(j.pos.minus(b.home).norm(), b.home_radius, c.scale_m) * k;
        let (u1, u2, u3) = (b.comms.uniform(), b.comms.uniform(), b.comms.uniform());
        let ok = u1 < direct
            || (u2
                < *uav_home.get_or_insert_with(|| {
                    p_link(b.uav.minus(b.home).norm(), b.home_radius, c.scale_m)
                })
                && u3 < p_link(j.pos.minus(b.uav).norm(), b.relay_radius, c.scale_m) * k);
        let noise = if b.degraded {
            h.nuisance.telemetry_noise_degraded_sd_m
        } else {
            h.nuisance.telemetry_noise_sd_m
        };
        let nx = b.sensor.normal(0.0, noise);
        let ny = b.sensor.normal(0.0, noise);
        let j = &mut b.jets[i];
        let airborne_or_ground = matches!(j.state, JetState::Airborne | JetState::Ground);
        if !airborne_or_ground {
            continue;
        }
        j.linked = ok || j.state == JetState::Ground;
        if j.linked {
            j.last_frame_s = now;
            let p = j.pos.plus(b.tele_bias).plus(V2::new(nx, ny));
            j.last_record = AircraftRecord {
                aircraft: AircraftId(i as u32),
                cell: cell_of(p, b.cell_m),
                position_m: Some([p.x, p.y]),
                fuel: j.fuel.max(0.0) as u32,
                missiles: j.missiles,
                status: j.status(),
                linked: true,
                stale: false,
                fire: j.fire_result.take(),
            };
            b.obs.aircraft[i] = j.last_record;
        } else {
            b.obs.aircraft[i] = AircraftRecord {
                stale: true,
                linked: false,
                ..j.last_record
            };
        }
    }
}

fn ew_scans(b: &mut Battle, h: &HighPreset) {
    let r = &h.radar;
    let n = b.jets.len();
    let mut cued = vec![false; n];
    for g in b.ground.iter().filter(|g| g.is_ew && g.alive) {
        for (i, j) in b.jets.iter().enumerate() {
            if !j.airborne() {
                continue;
            }
            let range = j.pos.minus(g.pos).norm();
            let s = snr_with_gain(
                r.ew_snr0,
                r.rcs_m2,
                r.reference_rcs_m2,
                r.ew_reference_range_m,
                range,
                b.every.snr_gain,
            );
            if b.every.swerling.detected(b.sensor.uniform(), s) {
                cued[i] = true;
            }
        }
    }
    for sam in &mut b.sams {
        for (t, c) in sam.tracks.iter_mut().zip(&cued) {
            t.ew_cued = *c;
        }
    }
}

fn sam_scans(b: &mut Battle, h: &HighPreset, now: f64) {
    let r = &h.radar;
    for si in 0..b.sams.len() {
        let site = b.ground[b.sams[si].entity].pos;
        if !b.ground[b.sams[si].entity].alive {
            continue;
        }
        for i in 0..b.jets.len() {
            let j = &b.jets[i];
            let tr = &mut b.sams[si].tracks[i];
            if !j.airborne() {
                *tr = Track::default();
                continue;
            }
            let range = j.pos.minus(site).norm();
            let s = snr_with_gain(
                r.snr0,
                r.rcs_m2,
                r.reference_rcs_m2,
                r.reference_range_m,
                range,
                b.every.snr_gain,
            );
            let hit = b.every.swerling.detected(b.sensor.uniform(), s);
            let window = (1u32 << r.firm_window) - 1;
            tr.hits = ((tr.hits << 1) | u32::from(hit)) & window;
            if hit {
                let z = j.pos.plus(V2::new(
                    b.sensor.normal(0.0, r.noise_m),
                    b.sensor.normal(0.0, r.noise_m),
                ));
                let dt = if tr.filter.hits > 0 {
                    now - tr.last_scan_s
                } else {
                    r.scan_s
                };
                tr.filter.update(z, dt.max(r.scan_s), r.alpha, r.beta);
                tr.last_scan_s = now;
            }
            let need = if tr.ew_cued { r.cued_hits } else { r.firm_hits };
            if tr.hits.count_ones() >= need {
                tr.firm_since_s.get_or_insert(now);
            } else {
                tr.firm_since_s = None;
            }
        }
        // Launch computer (a mobile SAM needs its set-up time after a move).
        let sam = &b.sams[si];
        if sam.mobile.is_some_and(|m| now - m.last_move_s < m.setup) {
            continue;
        }
        if sam.magazine == 0 || sam.salvo_in_flight > 0 || now < sam.ready_at_s {
            if let Some((at, target)) = sam.second {
                if now >= at && sam.magazine > 0 {
                    launch(b, h, si, target, now);
                    b.sams[si].second = None;
                }
            }
            continue;
        }
        let mut choice = None;
        for (i, tr) in sam.tracks.iter().enumerate() {
            let Some(since) = tr.firm_since_s else {
                continue;
            };
            if !tr.filter.ready() {
                continue;
            }
            if !b.jets[i].airborne() {
                continue;
            }
            let react = if tr.ew_cued {
                h.sam.cued_reaction_s
            } else {
                h.sam.reaction_s
            };
            let mut s = h.sam.clone();
            s.max_range_m = sam.range;
            let rel = tr
                .filter
                .pos
                .plus(tr.filter.vel.scale(now - tr.last_scan_s))
                .minus(site);
            if launch_ok(&s, now - since, react, rel, tr.filter.vel).is_some() {
                choice = Some(i);
                break;
            }
        }
        if let Some(i) = choice {
            launch(b, h, si, i, now);
            let sam = &mut b.sams[si];
            sam.salvos += 1;
            if h.sam.salvo > 1 && sam.magazine > 0 {
                sam.second = Some((now + h.sam.salvo_spacing_s, i));
            }
        }
    }
}

fn launch(b: &mut Battle, h: &HighPreset, si: usize, target: usize, now: f64) {
    let site = b.ground[b.sams[si].entity].pos;
    let tr = b.sams[si].tracks[target];
    let mut s = h.sam.clone();
    s.max_range_m = b.sams[si].range;
    let rel = tr.filter.pos.minus(site);
    let t = super::physics::intercept_time(&s, rel, tr.filter.vel).unwrap_or(0.0);
    let aim = tr.filter.pos.plus(tr.filter.vel.scale(t));
    let sam = &mut b.sams[si];
    sam.magazine -= 1;
    sam.launched += 1;
    sam.salvo_in_flight += 1;
    b.counts.missiles += 1;
    let warned = b.sensor.chance(h.warning.probability);
    b.missiles.push(InFlight {
        m: MissileState::launch(site, aim, b.jets[target].pos),
        sam: si,
        target,
        warn_at_s: warned.then_some(now + h.warning.delay_s),
    });
}

fn missiles(b: &mut Battle, h: &HighPreset, now: f64, dt: f64) {
    let mut k = 0;
    while k < b.missiles.len() {
        let target = b.missiles[k].target;
        let j = &b.jets[target];
        if !j.airborne() {
            let si = b.missiles.remove(k).sam;
            finish_salvo(b, h, si, now);
            continue;
        }
        if let Some(w) = b.missiles[k].warn_at_s {
            if now >= w {
                b.missiles[k].warn_at_s = None;
                b.obs.events.push(Event::MissileWarning {
                    aircraft: AircraftId(target as u32),
                });
                let jm = &mut b.jets[target];
                jm.evade_from = Some(b.missiles[k].m.pos);
                jm.evade_until_s = f64::INFINITY;
            }
        }
        let j = &b.jets[target];
        let tv = V2::polar(j.psi).scale(j.v).plus(b.wind_mean).plus(b.gust);
        let tp = j.pos;
        let n_t = (1.0 / libm::cos(j.phi)).min(h.missile.max_load_factor);
        let g = h.kinematics.gravity_mps2;
        if b.jets[target].evade_until_s.is_infinite() {
            b.jets[target].evade_from = Some(b.missiles[k].m.pos);
        }
        // The site's own launch envelope (R_max grows with the sam_range novelty).
        let mut sam_p = h.sam.clone();
        sam_p.max_range_m = b
            .sams
            .get(b.missiles[k].sam)
            .map_or(sam_p.max_range_m, |x| x.range);
        if let Some(c) = missile_step(&mut b.missiles[k].m, &sam_p, &h.missile, g, tp, tv, dt) {
            let site = b.missiles[k].m.site;
            let pk = missile_pk(&h.missile, &sam_p, c.point, site, n_t);
            let u = b.threat.uniform();
            let jm = &mut b.jets[target];
            if jm.evade_until_s.is_infinite() {
                jm.evade_until_s = now + h.warning.beam_after_cpa_s;
            }
            if c.d_min <= h.missile.lethal_radius_m && u < pk {
                b.counts.missile_hits += 1;
                jm.state = JetState::Destroyed {
                    pos: jm.pos,
                    step: b.step,
                };
                let cell = cell_of(jm.pos, b.cell_m);
                b.obs.events.push(Event::AircraftLost {
                    aircraft: AircraftId(target as u32),
                    cell,
                });
            }
            let si = b.missiles.remove(k).sam;
            finish_salvo(b, h, si, now);
            continue;
        }
        k += 1;
    }
}

fn destroy_jet(b: &mut Battle, i: usize) {
    let j = &mut b.jets[i];
    if !j.airborne() {
        return;
    }
    j.state = JetState::Destroyed {
        pos: j.pos,
        step: b.step,
    };
    let cell = cell_of(j.pos, b.cell_m);
    b.obs.events.push(Event::AircraftLost {
        aircraft: AircraftId(i as u32),
        cell,
    });
}

fn nearest_jet(b: &Battle, from: V2, radius: f64) -> Option<usize> {
    let mut best: Option<(f64, usize)> = None;
    for (i, j) in b.jets.iter().enumerate() {
        if !j.airborne() {
            continue;
        }
        if !within(j.pos.minus(from), radius) {
            continue;
        }
        let d = j.pos.minus(from).norm();
        if best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, i));
        }
    }
    best.map(|(_, i)| i)
}

/// Mobile SAM moves, fighters' orbit or pursuit and AAMs, the swarm hazard.
fn enemies(b: &mut Battle, h: &HighPreset, now: f64) {
    let dt = h.dt_s;
    for si in 0..b.sams.len() {
        let Some(m) = b.sams[si].mobile else {
            continue;
        };
        let sam = &b.sams[si];
        let site = b.ground[sam.entity].pos;
        let idle = sam.magazine > 0 && sam.salvo_in_flight == 0 && sam.second.is_none();
        if !idle || m.moved_m >= m.budget_m || nearest_jet(b, site, sam.range).is_some() {
            continue;
        }
        let Some(k) = nearest_jet(b, site, m.cue) else {
            continue;
        };
        let d = b.jets[k].pos.minus(site);
        let step = (m.speed * dt).min(d.norm());
        b.ground[sam.entity].pos = site.plus(d.scale(step / d.norm().max(1e-9)));
        if let Some(mm) = b.sams[si].mobile.as_mut() {
            mm.moved_m += step;
            mm.last_move_s = now;
        }
    }
    let frame = b.every.frame;
    for fi in 0..b.fighters.len() {
        // Detection of the nearest aircraft inside the detect radius, once a second.
        if let Some((r, p)) = b.fighters[fi].detect {
            if b.step % frame == 0 {
                let near = nearest_jet(b, b.fighters[fi].pos, r);
                let seen = near.is_some() && b.sensor.chance(p);
                let f = &mut b.fighters[fi];
                f.chasing = match near {
                    None => None,
                    Some(k) if seen => Some(k),
                    Some(_) => f.chasing,
                };
            }
        }
        let chase = b.fighters[fi]
            .chasing
            .filter(|&k| b.jets[k].airborne())
            .map(|k| b.jets[k].pos);
        let f = &mut b.fighters[fi];
        match chase {
            Some(t) => {
                let d = t.minus(f.pos);
                let step = (f.speed * dt).min(d.norm());
                f.pos = f.pos.plus(d.scale(step / d.norm().max(1e-9)));
            }
            None => {
                let off = f.pos.minus(f.centre);
                if (off.norm() - f.ring_r).abs() > h.kinematics.capture_m {
                    // Back to the ring first.
                    // Toward the nearest ring point (from the centre: the phase's point).
                    let aim = if off.norm() > h.kinematics.capture_m {
                        f.centre.plus(off.scale(f.ring_r / off.norm()))
                    } else {
                        f.centre.plus(V2::polar(f.angle).scale(f.ring_r))
                    };
                    let d = aim.minus(f.pos);
                    let step = (f.speed * dt).min(d.norm());
                    f.pos = f.pos.plus(d.scale(step / d.norm().max(1e-9)));
                    let off = f.pos.minus(f.centre);
                    if off.norm() > h.kinematics.capture_m {
                        f.angle = libm::atan2(off.y, off.x);
                    }
                } else if f.ring_r > 0.0 {
                    // On the ring: rotate the offset by the constant step ω·dt.
                    let w = f.speed / f.ring_r * dt;
                    if f.rot.0 != w {
                        let (sn, c) = libm::sincos(w);
                        f.rot = (w, c, sn);
                    }
                    let (_, c, sn) = f.rot;
                    f.angle += w;
                    let o = off.scale(f.ring_r / off.norm().max(1e-9));
                    f.pos = f
                        .centre
                        .plus(V2::new(o.x * c - o.y * sn, o.x * sn + o.y * c));
                }
            }
        }
        // Air-to-air missiles: one salvo in flight at a time.
        let f = &b.fighters[fi];
        if f.magazine > 0 && f.in_flight.is_empty() {
            if let Some(k) = nearest_jet(b, f.pos, f.range) {
                let d = b.jets[k].pos.minus(f.pos).norm();
                let n = f.salvo.min(f.magazine);
                let t = now + d / h.engagers.aam_speed_mps;
                let warned = b.sensor.chance(h.warning.probability);
                let f = &mut b.fighters[fi];
                f.magazine -= n;
                f.salvos += 1;
                for _ in 0..n {
                    f.in_flight.push((t, k));
                }
                b.counts.missiles += n;
                if warned {
                    b.obs.events.push(Event::MissileWarning {
                        aircraft: AircraftId(k as u32),
                    });
                }
            }
        }
        let mut hits = Vec::new();
        let pk = b.fighters[fi].pk;
        b.fighters[fi].in_flight.retain(|&(t, k)| {
            if t <= now {
                hits.push(k);
                false
            } else {
                true
            }
        });
        for k in hits {
            if b.jets[k].airborne() && b.threat.chance(pk) {
                b.counts.missile_hits += 1;
                destroy_jet(b, k);
            }
        }
    }
    if let Some((c, r, p)) = b.swarm {
        for i in 0..b.jets.len() {
            if b.jets[i].airborne() && within(b.jets[i].pos.minus(c), r) && b.threat.chance(p) {
                destroy_jet(b, i);
            }
        }
    }
}

fn finish_salvo(b: &mut Battle, h: &HighPreset, si: usize, now: f64) {
    if let Some(sam) = b.sams.get_mut(si) {
        sam.salvo_in_flight = sam.salvo_in_flight.saturating_sub(1);
        if sam.salvo_in_flight == 0 && sam.second.is_none() {
            sam.ready_at_s = now + h.sam.reattack_delay_s;
        }
    }
}

fn impacts(b: &mut Battle, h: &HighPreset, now: f64) {
    let w = &h.weapon;
    let mut k = 0;
    while k < b.bombs.len() {
        if b.bombs[k].impact_s > now {
            k += 1;
            continue;
        }
        let bomb = b.bombs.remove(k);
        if bomb.dud {
            continue;
        }
        let t = &mut b.ground[bomb.target];
        if bomb.point.minus(t.pos).norm() <= w.lethal_radius_m && t.alive {
            t.hp -= 1;
            b.hp_hits += 1;
            if t.hp <= 0 {
                t.alive = false;
            }
        }
        for g in b.ground.iter_mut().filter(|g| g.protected && g.alive) {
            if bomb.point.minus(g.pos).norm() <= w.collateral_radius_m {
                g.alive = false;
            }
        }
    }
}

fn terminal(b: &mut Battle, h: &HighPreset) -> TerminalObservation {
    let protected_dead = b.ground.iter().filter(|g| g.protected && !g.alive).count() as u32;
    let noise = if b.degraded {
        h.nuisance.telemetry_noise_degraded_sd_m
    } else {
        h.nuisance.telemetry_noise_sd_m
    };
    let mut aircraft = Vec::with_capacity(b.jets.len());
    for (i, j) in b.jets.iter().enumerate() {
        let true_pos = match j.state {
            JetState::Destroyed { pos, .. } => pos,
            _ => j.pos,
        };
        let p = true_pos.plus(b.tele_bias).plus(V2::new(
            b.sensor.normal(0.0, noise),
            b.sensor.normal(0.0, noise),
        ));
        aircraft.push(TerminalAircraft {
            aircraft: AircraftId(i as u32),
            status: j.status(),
            cell: cell_of(p, b.cell_m),
            position_m: Some([p.x, p.y]),
            missiles: j.missiles,
            fuel: j.fuel.max(0.0) as u32,
            abort: j.abort,
        });
    }
    let mut bda = Vec::new();
    for (i, g) in b.ground.iter().enumerate() {
        if g.survey.is_none() {
            continue;
        }
        let mut dead = !g.alive;
        if b.sensor.chance(h.nuisance.bda_flip_probability) {
            dead = !dead;
        }
        bda.push(Bda {
            entity: EntityId(i as u32),
            status: if dead {
                EntityStatus::Destroyed
            } else {
                EntityStatus::Intact
            },
        });
    }
    TerminalObservation {
        tick: b.step as u32,
        aircraft,
        bda,
        news: NewsReport {
            items: if protected_dead > 0 {
                vec![NewsItem::ProtectedEntityDestroyed {
                    count: protected_dead,
                }]
            } else {
                Vec::new()
            },
        },
        last_step: b.obs.clone(),
    }
}

impl HighSim {
    /// SAM launches so far (HF truth for the calibration tests).
    pub fn sam_launches(&self) -> u32 {
        self.battle
            .as_ref()
            .map_or(0, |b| b.sams.iter().map(|s| s.launched).sum())
    }
}

impl GroundTruth for HighSim {
    fn outcome(&self) -> BattleOutcome {
        let Some(b) = &self.battle else {
            return BattleOutcome::default();
        };
        let target = b.target.map(|t| &b.ground[t]);
        BattleOutcome {
            target_destroyed: target.is_some_and(|t| !t.alive),
            target_hp_left: target.map_or(0, |t| t.hp.max(0)),
            aircraft: b
                .jets
                .iter()
                .map(|j| {
                    let cell = cell_of(j.pos, b.cell_m);
                    AircraftOutcome {
                        id: j.id.clone(),
                        fate: match j.state {
                            JetState::Destroyed { pos, step } => Fate::Destroyed {
                                cell: cell_of(pos, b.cell_m),
                                tick: step as u32,
                            },
                            JetState::Landed | JetState::Ground => Fate::Landed,
                            JetState::Diverted | JetState::Airborne => Fate::Diverted { cell },
                        },
                        final_cell: cell,
                        abort: j.abort,
                        missiles: j.missiles,
                        fuel: j.fuel.max(0.0) as u32,
                    }
                })
                .collect(),
            protected_destroyed: b
                .ground
                .iter()
                .filter(|g| g.protected && !g.alive)
                .map(|g| g.id.clone())
                .collect(),
            ticks: b.step as u32,
            sam_salvos: b.sams.iter().map(|s| s.salvos).sum(),
            fighter_salvos: b.fighters.iter().map(|f| f.salvos).sum(),
            novelty_active: b.novelty_active,
            counts: b.counts,
        }
    }
}
