//! The medium-fidelity battle loop (SIMULATION.md §3): a grid of cells, discrete ticks,
//! 8-neighbour moves, the ten-stage tick order (one function per stage), engagers built
//! for the 50 % construction (§3.1), swarms, communications coverage and the onboard
//! logic (lost link, bingo, landing, diversion).
//!
//! Invariants: every number comes from the [`MediumPreset`], the [`Scenario`] or the
//! [`NoveltyInstance`]; every random draw comes from the battle key's named streams in a
//! fixed order (aircraft, then entities, in id order); one `step` is exactly one tick.
//! Must not know: PDDL, the agent, YAML.

mod inspect;

use crate::rng::{BattleKey, Rng, Stream};
use crate::world::preset::MediumPreset;
use crate::world::{step as grid_step, Cell, Dir8, Engager, Grid, Scenario};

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
use crate::world::AbortReason;

/// An aircraft's action for one tick (SIMULATION.md §3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// One 8-neighbour move.
    Move(Dir8),
    /// Stay.
    Hold,
    /// Release a weapon at a ground entity.
    Fire {
        /// The aimed entity.
        target: EntityId,
    },
    /// Hand over to the autopilot, back along the breadcrumb trail.
    ReturnHome,
    /// As `ReturnHome`, recorded as an abort (`Commanded`).
    Abort,
}

/// One command of a tick; a missing aircraft command means `Hold` (or its pending action).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TickCommand {
    /// An aircraft's action (the last one given for an aircraft wins).
    Aircraft {
        /// Which aircraft.
        aircraft: AircraftId,
        /// What it does.
        action: Action,
    },
    /// Send the UAV to a new relay cell.
    Relay(Cell),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum PlaneState {
    Airborne,
    Landed,
    Destroyed { cell: Cell, tick: u32 },
    Diverted,
}

#[derive(Debug, Clone)]
struct Plane {
    id: String,
    cell: Cell,
    prev_cell: Cell,
    fuel: u32,
    missiles: u32,
    weapon_range: f64,
    state: PlaneState,
    rtb: bool,
    abort: Option<AbortReason>,
    /// Loop-erased breadcrumb trail from HOME to the current cell (SIMULATION.md §3).
    trail: Vec<Cell>,
    pending: Option<Action>,
    uncovered: u32,
    fire_failures: u32,
    linked: bool,
    last_record: AircraftRecord,
}

impl Plane {
    /// Aircraft `i` of the scenario (`a`), airborne at `home` with its full fuel and
    /// missiles, its trail starting there.
    fn at_home(i: usize, a: &crate::world::Aircraft, home: Cell) -> Plane {
        Plane {
            id: a.id.clone(),
            cell: home,
            prev_cell: home,
            fuel: a.fuel,
            missiles: a.missiles,
            weapon_range: a.weapon_range,
            state: PlaneState::Airborne,
            rtb: false,
            abort: None,
            trail: vec![home],
            pending: None,
            uncovered: 0,
            fire_failures: 0,
            linked: true,
            last_record: AircraftRecord {
                aircraft: AircraftId(i as u32),
                cell: home,
                position_m: None,
                fuel: a.fuel,
                missiles: a.missiles,
                status: AircraftStatus::Airborne,
                linked: true,
                stale: false,
                fire: None,
            },
        }
    }

    fn airborne(&self) -> bool {
        self.state == PlaneState::Airborne
    }

    fn move_to(&mut self, c: Cell) {
        self.prev_cell = self.cell;
        if c == self.cell {
            return;
        }
        self.cell = c;
        match self.trail.iter().position(|&t| t == c) {
            Some(k) => self.trail.truncate(k + 1),
            None => self.trail.push(c),
        }
    }

    fn autopilot(&self) -> Action {
        match self.trail.len() {
            0 | 1 => Action::Hold,
            n => Dir8::toward(self.cell, self.trail[n - 2]).map_or(Action::Hold, Action::Move),
        }
    }

    fn status(&self) -> AircraftStatus {
        match self.state {
            PlaneState::Airborne if self.rtb => AircraftStatus::Returning,
            PlaneState::Airborne => AircraftStatus::Airborne,
            PlaneState::Landed => AircraftStatus::Landed,
            PlaneState::Destroyed { .. } => AircraftStatus::Destroyed,
            PlaneState::Diverted => AircraftStatus::Diverted,
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct Mobility {
    max_cells: u32,
    cue_radius: f64,
    lead_ticks: u32,
    moves: u32,
}

#[derive(Debug, Clone)]
struct GroundEntity {
    id: String,
    cell: Cell,
    hp: i64,
    alive: bool,
    protected: bool,
    survey: Option<SurveyKind>,
    engager: Option<Engager>,
    magazine: u32,
    mobility: Option<Mobility>,
    moved: bool,
}

impl GroundEntity {
    /// A standing, unmoved entity with `hp`, its magazine full when it is an engager.
    fn standing(
        id: String,
        cell: Cell,
        hp: i64,
        protected: bool,
        survey: Option<SurveyKind>,
        engager: Option<Engager>,
    ) -> Self {
        GroundEntity {
            id,
            cell,
            hp,
            alive: true,
            protected,
            survey,
            magazine: engager.as_ref().map_or(0, |g| g.magazine),
            engager,
            mobility: None,
            moved: false,
        }
    }
}

#[derive(Debug, Clone)]
struct Fighter {
    id: String,
    cell: Cell,
    ring: Vec<Cell>,
    phase: usize,
    steps_per_tick: u32,
    detect_radius: Option<f64>,
    engager: Engager,
    magazine: u32,
}

#[derive(Debug, Clone)]
struct Battle {
    tick: u32,
    grid: Grid,
    home: Cell,
    planes: Vec<Plane>,
    ground: Vec<GroundEntity>,
    target: Option<usize>,
    fighters: Vec<Fighter>,
    uav: Cell,
    relay: Cell,
    uav_steps: u32,
    zone: Vec<bool>,
    swarm: Vec<bool>,
    swarm_p: f64,
    no_fire: Vec<(Cell, f64)>,
    home_radius: f64,
    relay_radius: f64,
    actuation: Rng,
    environment: Rng,
    threat: Rng,
    weapon: Rng,
    obs: StepObservation,
    terminal: Option<TerminalObservation>,
    counts: PrimitiveCounts,
    sam_salvos: u32,
    fighter_salvos: u32,
    novelty_active: bool,
}

impl Battle {
    fn idx(&self, c: Cell) -> Option<usize> {
        self.grid
            .contains(c)
            .then(|| (c.y * self.grid.width + c.x) as usize)
    }

    fn in_zone(&self, c: Cell) -> bool {
        self.idx(c).is_some_and(|i| self.zone[i])
    }

    fn in_swarm(&self, c: Cell) -> bool {
        self.idx(c).is_some_and(|i| self.swarm[i])
    }

    /// SIMULATION.md §3 step 6: `d(c,HOME) ≤ R_h ∨ (d(UAV,HOME) ≤ R_h ∧ d(c,UAV) ≤ R_r)`;
    /// zone cells are never covered.
    fn covered(&self, c: Cell) -> bool {
        !self.in_zone(c)
            && (c.dist(self.home) <= self.home_radius
                || (self.uav.dist(self.home) <= self.home_radius
                    && c.dist(self.uav) <= self.relay_radius))
    }

    fn nearest_airborne(&self, from: Cell, radius: f64) -> Option<usize> {
        let mut best: Option<(f64, usize)> = None;
        for (i, p) in self.planes.iter().enumerate() {
            if !p.airborne() {
                continue;
            }
            let d = p.cell.dist(from);
            if d <= radius && best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, i));
            }
        }
        best.map(|(_, i)| i)
    }
}

/// The medium-fidelity simulator. Reuse one value for many battles: `reset` rebuilds the
/// battle state from the key, scenario and novelty alone.
#[derive(Debug, Clone)]
pub struct MediumSim {
    preset: MediumPreset,
    battle: Option<Battle>,
}

impl MediumSim {
    /// A simulator with this preset; call [`Simulator::reset`] before stepping.
    pub fn new(preset: MediumPreset) -> Self {
        MediumSim {
            preset,
            battle: None,
        }
    }

    /// The preset in use.
    pub fn preset(&self) -> &MediumPreset {
        &self.preset
    }
}

/// The Chebyshev ring of radius `r` around `c`, counter-clockwise from east
/// (r = 0: the centre alone).
fn ring_cells(c: Cell, r: i64) -> Vec<Cell> {
    if r <= 0 {
        return vec![c];
    }
    let mut cells = Vec::with_capacity((8 * r) as usize);
    // Walk the square's edges: east side upward, north side westward, west side
    // downward, south side eastward, starting at (c.x + r, c.y).
    let mut p = Cell { x: c.x + r, y: c.y };
    let legs: [((i64, i64), i64); 5] = [
        ((0, 1), r),
        ((-1, 0), 2 * r),
        ((0, -1), 2 * r),
        ((1, 0), 2 * r),
        ((0, 1), r),
    ];
    for ((dx, dy), n) in legs {
        for _ in 0..n {
            cells.push(p);
            p = Cell {
                x: p.x + dx,
                y: p.y + dy,
            };
        }
    }
    cells
}

fn steps_per_tick(speed: f64) -> u32 {
    (crate::rng::round_half_away(speed).max(1.0)) as u32
}

impl Simulator for MediumSim {
    type Command = TickCommand;

    fn reset(
        &mut self,
        key: BattleKey,
        scenario: &Scenario,
        novelty: Option<&NoveltyInstance>,
    ) -> Survey {
        let p = &self.preset;
        let home = scenario.home.cell;
        let planes: Vec<Plane> = scenario
            .aircraft
            .iter()
            .enumerate()
            .map(|(i, a)| Plane::at_home(i, a, home))
            .collect();
        let mut ground: Vec<GroundEntity> = scenario
            .enemy
            .iter()
            .map(|e| {
                let survey = Some(SurveyKind::Enemy(e.kind));
                GroundEntity::standing(e.id.clone(), e.cell, e.hp, false, survey, e.engager.clone())
            })
            .collect();
        ground.extend(scenario.neutral.iter().map(|n| {
            let survey = Some(SurveyKind::Neutral(n.kind));
            GroundEntity::standing(n.id.clone(), n.cell, 1, true, survey, None)
        }));
        let target = scenario.enemy.iter().position(|e| e.objective);
        let mut fighters: Vec<Fighter> = scenario
            .enemy_aircraft
            .iter()
            .map(|f| Fighter {
                id: f.id.clone(),
                cell: f.center,
                ring: ring_cells(f.center, f.ring_radius),
                phase: 0,
                steps_per_tick: steps_per_tick(f.speed),
                detect_radius: None,
                engager: f.engager.clone(),
                magazine: f.engager.magazine,
            })
            .collect();
        let n_cells = (scenario.grid.width * scenario.grid.height).max(0) as usize;
        let mut b = Battle {
            tick: 0,
            grid: scenario.grid,
            home,
            planes,
            ground,
            target,
            fighters: Vec::new(),
            uav: home,
            relay: scenario.drone.relay,
            uav_steps: steps_per_tick(scenario.drone.speed),
            zone: vec![false; n_cells],
            swarm: vec![false; n_cells],
            swarm_p: 0.0,
            no_fire: Vec::new(),
            home_radius: p.comms.home_radius,
            relay_radius: p.comms.relay_radius,
            actuation: key.rng(Stream::Actuation),
            environment: key.rng(Stream::Environment),
            threat: key.rng(Stream::Threat),
            weapon: key.rng(Stream::Weapon),
            obs: StepObservation {
                tick: 0,
                aircraft: Vec::new(),
                events: Vec::new(),
                uav: home,
            },
            terminal: None,
            counts: PrimitiveCounts::default(),
            sam_salvos: 0,
            fighter_salvos: 0,
            novelty_active: false,
        };
        if let Some(n) = novelty.filter(|n| n.active_in(key.battle)) {
            b.novelty_active = true;
            apply_novelty(&mut b, &mut fighters, scenario, p, &n.effect);
        }
        // Patrol phases: one uniform draw per fighter, in fighter order (SIMULATION.md §5,
        // "phase uniform per battle").
        let mut motion = key.rng(Stream::EnemyMotion);
        for f in &mut fighters {
            f.phase = motion.uniform_int(0, (f.ring.len() as u32).saturating_sub(1)) as usize;
            if f.detect_radius.is_none() {
                f.cell = f.ring[f.phase];
            }
        }
        b.fighters = fighters;
        b.obs.aircraft = b.planes.iter().map(|p| p.last_record).collect();
        let survey = Survey {
            home,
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
                        position_m: None,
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
                    cell: home,
                    fuel: a.fuel,
                    missiles: a.missiles,
                    weapon_range: a.weapon_range,
                })
                .collect(),
            uav: home,
            relay: b.relay,
        };
        self.battle = Some(b);
        survey
    }

    fn step(&mut self, commands: &[TickCommand]) {
        let preset = &self.preset;
        let Some(b) = self.battle.as_mut() else {
            return;
        };
        if b.terminal.is_some() {
            return;
        }
        b.tick += 1;
        b.obs.tick = b.tick;
        b.obs.events.clear();
        // The tick's stages in SIMULATION.md §3's order; each draws only from its stream.
        let mut actions = apply_commands(b, commands);
        slips(b, preset, &mut actions);
        moves(b, preset, &actions);
        move_enemies(b);
        fly_uav(b);
        coverage(b);
        let fire = fires(b, preset, &actions);
        threats(b);
        onboard_logic(b, preset);
        record(b, preset, &fire);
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
        SimTime::Tick(self.battle.as_ref().map_or(0, |b| b.tick))
    }

    fn done(&self) -> bool {
        self.battle.as_ref().is_none_or(|b| b.terminal.is_some())
    }
}

/// Stage 1: the tick's action per aircraft (a missing command: its pending action, else
/// `Hold`); `ReturnHome` and `Abort` turn the aircraft over to the autopilot, which then
/// flies every tick. A relay command moves the UAV's relay cell.
fn apply_commands(b: &mut Battle, commands: &[TickCommand]) -> Vec<Option<Action>> {
    let n = b.planes.len();
    let mut given: Vec<Option<Action>> = vec![None; n];
    for c in commands {
        match *c {
            TickCommand::Aircraft { aircraft, action } => {
                if let Some(slot) = given.get_mut(aircraft.0 as usize) {
                    *slot = Some(action);
                }
            }
            TickCommand::Relay(cell) => {
                if b.grid.contains(cell) {
                    b.relay = cell;
                }
            }
        }
    }
    let mut actions: Vec<Option<Action>> = vec![None; n];
    for (i, pl) in b.planes.iter_mut().enumerate() {
        if !pl.airborne() {
            continue;
        }
        if !pl.rtb {
            let a = given[i].or(pl.pending).unwrap_or(Action::Hold);
            match a {
                Action::ReturnHome => pl.rtb = true,
                Action::Abort => {
                    pl.rtb = true;
                    pl.abort.get_or_insert(AbortReason::Commanded);
                }
                _ => {}
            }
            actions[i] = Some(a);
        }
        if pl.rtb {
            actions[i] = Some(pl.autopilot());
        }
    }
    actions
}

/// Stage 2, slips [actuation]: a slipped action is not executed and stays pending; fuel
/// still burns.
fn slips(b: &mut Battle, preset: &MediumPreset, actions: &mut [Option<Action>]) {
    for (i, pl) in b.planes.iter_mut().enumerate() {
        if !pl.airborne() {
            continue;
        }
        b.counts.actions += 1;
        if b.actuation.chance(preset.slip.probability) {
            b.counts.slips += 1;
            pl.pending = if pl.rtb { None } else { actions[i] };
            actions[i] = None;
        } else {
            pl.pending = None;
        }
    }
}

/// Stages 3–4: weather [environment] on moves into, out of or inside a zone, then all
/// moves at once; fuel burns.
fn moves(b: &mut Battle, preset: &MediumPreset, actions: &[Option<Action>]) {
    let n = b.planes.len();
    let mut dest: Vec<Cell> = b.planes.iter().map(|p| p.cell).collect();
    for i in 0..n {
        let Some(Action::Move(d)) = actions[i] else {
            continue;
        };
        let origin = b.planes[i].cell;
        let to = grid_step(origin, d);
        if !b.grid.contains(to) {
            continue;
        }
        dest[i] = to;
        if b.in_zone(origin) || b.in_zone(to) {
            b.counts.zone_moves += 1;
            let u = b.environment.uniform();
            if u < preset.weather.stay {
                b.counts.zone_stays += 1;
                dest[i] = origin;
            } else if u < preset.weather.stay + preset.weather.displace {
                b.counts.zone_displacements += 1;
                let nb: Vec<Cell> = crate::world::neighbours(&b.grid, origin).collect();
                let k = b
                    .environment
                    .uniform_int(0, (nb.len() as u32).saturating_sub(1));
                dest[i] = nb.get(k as usize).copied().unwrap_or(origin);
            }
        }
    }
    for (i, pl) in b.planes.iter_mut().enumerate() {
        if pl.airborne() {
            pl.move_to(dest[i]);
            pl.fuel = pl.fuel.saturating_sub(preset.fuel.burn_per_tick);
        }
    }
}

/// Stage 5 (after the enemies): the UAV toward its relay cell.
fn fly_uav(b: &mut Battle) {
    for _ in 0..b.uav_steps {
        if let Some(d) = Dir8::toward(b.uav, b.relay) {
            b.uav = grid_step(b.uav, d);
        }
    }
    b.obs.uav = b.uav;
}

/// Stage 6: comms coverage and the count of consecutive uncovered ticks.
fn coverage(b: &mut Battle) {
    let n = b.planes.len();
    for i in 0..n {
        if !b.planes[i].airborne() {
            continue;
        }
        let covered = b.covered(b.planes[i].cell);
        let pl = &mut b.planes[i];
        pl.linked = covered;
        pl.uncovered = if covered { 0 } else { pl.uncovered + 1 };
    }
}

/// Stage 7: releases [weapon], A1 then A2; a refused release counts toward the retry
/// limit.
fn fires(
    b: &mut Battle,
    preset: &MediumPreset,
    actions: &[Option<Action>],
) -> Vec<Option<FireResult>> {
    let n = b.planes.len();
    let mut fire: Vec<Option<FireResult>> = vec![None; n];
    for i in 0..n {
        let Some(Action::Fire { target }) = actions[i] else {
            if actions[i].is_some() {
                b.planes[i].fire_failures = 0;
            }
            continue;
        };
        let pl = &b.planes[i];
        let t = target.0 as usize;
        let valid = pl.airborne()
            && pl.missiles > 0
            && pl.linked
            && !b.in_zone(pl.cell)
            && !b.no_fire.iter().any(|&(c, r)| pl.cell.dist(c) <= r)
            && b.ground
                .get(t)
                .is_some_and(|g| g.alive && pl.cell.dist(g.cell) <= pl.weapon_range);
        if !valid {
            fire[i] = Some(FireResult::Failed);
            let pl = &mut b.planes[i];
            pl.fire_failures += 1;
            if pl.fire_failures > preset.fire.retry_ticks {
                pl.abort.get_or_insert(AbortReason::FireFailed);
            }
            continue;
        }
        fire[i] = Some(FireResult::Released);
        b.planes[i].missiles -= 1;
        b.planes[i].fire_failures = 0;
        b.obs.events.push(Event::WeaponReleased {
            aircraft: AircraftId(i as u32),
            target,
        });
        if b.weapon.chance(preset.fire.hit_probability) {
            let g = &mut b.ground[t];
            g.hp -= 1;
            if g.hp <= 0 {
                g.alive = false;
                let at = g.cell;
                // Collateral: protected entities within Chebyshev distance die.
                for o in &mut b.ground {
                    if o.alive
                        && o.protected
                        && o.cell.chebyshev(at) <= preset.fire.collateral_chebyshev
                    {
                        o.alive = false;
                    }
                }
            }
        }
    }
    fire
}

/// Stage 9: onboard logic — lost link, bingo, landing and fuel-out.
fn onboard_logic(b: &mut Battle, preset: &MediumPreset) {
    for pl in b.planes.iter_mut() {
        if !pl.airborne() {
            continue;
        }
        if !pl.rtb && pl.uncovered > preset.comms.lost_link_ticks {
            pl.rtb = true;
            pl.abort.get_or_insert(AbortReason::LostLink);
        }
        let crumbs = (pl.trail.len() as u32).saturating_sub(1);
        if !pl.rtb && pl.cell != b.home && pl.fuel <= crumbs + preset.fuel.bingo_margin {
            pl.rtb = true;
            pl.abort.get_or_insert(AbortReason::Bingo);
        }
        if pl.cell == b.home && (pl.rtb || pl.fuel == 0) {
            pl.state = PlaneState::Landed;
        } else if pl.fuel == 0 {
            pl.state = PlaneState::Diverted;
            pl.abort.get_or_insert(AbortReason::FuelOut);
        }
    }
}

/// Stage 10: the tick's observation (an unlinked aircraft repeats its last record, stale);
/// the battle ends when nothing is airborne or at `max_ticks`.
fn record(b: &mut Battle, preset: &MediumPreset, fire: &[Option<FireResult>]) {
    for (i, pl) in b.planes.iter_mut().enumerate() {
        let fresh = AircraftRecord {
            aircraft: AircraftId(i as u32),
            cell: pl.cell,
            position_m: None,
            fuel: pl.fuel,
            missiles: pl.missiles,
            status: pl.status(),
            linked: pl.linked,
            stale: false,
            fire: fire[i],
        };
        let rec = if pl.airborne() && !pl.linked {
            AircraftRecord {
                stale: true,
                linked: false,
                ..pl.last_record
            }
        } else {
            pl.last_record = fresh;
            fresh
        };
        b.obs.aircraft[i] = rec;
    }
    if b.planes.iter().all(|p| !p.airborne()) || b.tick >= preset.max_ticks {
        for pl in b.planes.iter_mut().filter(|p| p.airborne()) {
            // Still flying at the tick limit: reported as diverted where it is.
            pl.state = PlaneState::Diverted;
        }
        b.terminal = Some(terminal(b));
    }
}

fn apply_novelty(
    b: &mut Battle,
    fighters: &mut Vec<Fighter>,
    scenario: &Scenario,
    preset: &MediumPreset,
    effect: &NoveltyEffect,
) {
    let find = |b: &Battle, id: &str| b.ground.iter().position(|g| g.id == id);
    match effect {
        NoveltyEffect::HiddenProtected { cells } => {
            for (k, &c) in cells.iter().enumerate() {
                let id = format!("HIDDEN{}", k + 1);
                b.ground
                    .push(GroundEntity::standing(id, c, 1, true, None, None));
            }
        }
        NoveltyEffect::SamRange { sam, delta } => {
            if let Some(e) = find(b, sam).and_then(|i| b.ground[i].engager.as_mut()) {
                e.range += delta;
            }
        }
        NoveltyEffect::SamMobile {
            sam,
            max_cells,
            cue_radius,
            lead_ticks,
            ..
        } => {
            if let Some(i) = find(b, sam) {
                b.ground[i].mobility = Some(Mobility {
                    max_cells: *max_cells,
                    cue_radius: *cue_radius,
                    lead_ticks: *lead_ticks,
                    moves: 0,
                });
            }
        }
        NoveltyEffect::TargetHardening { target, delta_hp } => {
            if let Some(i) = find(b, target) {
                b.ground[i].hp += delta_hp;
            }
        }
        NoveltyEffect::NoFireZone { center, radius } => b.no_fire.push((*center, *radius)),
        NoveltyEffect::CommShrink {
            home_delta,
            relay_delta,
        } => {
            b.home_radius -= home_delta;
            b.relay_radius -= relay_delta;
        }
        NoveltyEffect::WeatherZone { center, radius, .. } => {
            for y in 0..b.grid.height {
                for x in 0..b.grid.width {
                    let c = Cell { x, y };
                    if c.dist(*center) <= *radius {
                        if let Some(i) = b.idx(c) {
                            b.zone[i] = true;
                        }
                    }
                }
            }
        }
        NoveltyEffect::DroneSwarm {
            center,
            p_intercept,
            ..
        } => {
            b.swarm_p = *p_intercept;
            let r = preset.swarm.manhattan_radius;
            for dy in -r..=r {
                for dx in -r..=r {
                    if dx.abs() + dy.abs() <= r {
                        let c = Cell {
                            x: center.x + dx,
                            y: center.y + dy,
                        };
                        if let Some(i) = b.idx(c) {
                            b.swarm[i] = true;
                        }
                    }
                }
            }
        }
        NoveltyEffect::PatrolShift { fighter, center } => {
            if let Some(k) = scenario
                .enemy_aircraft
                .iter()
                .position(|f| &f.id == fighter)
            {
                let radius = scenario.enemy_aircraft[k].ring_radius;
                fighters[k].ring = ring_cells(*center, radius);
            }
        }
        NoveltyEffect::AdvancedFighter {
            id,
            cell,
            ring_radius,
            detect_radius,
            engager,
            ..
        } => fighters.push(Fighter {
            id: id.clone(),
            cell: *cell,
            ring: ring_cells(*cell, *ring_radius),
            phase: 0,
            steps_per_tick: 1,
            detect_radius: Some(*detect_radius),
            engager: engager.clone(),
            magazine: engager.magazine,
        }),
    }
}

/// Step 5: the mobile SAM's cued step and the fighters' orbit or pursuit.
fn move_enemies(b: &mut Battle) {
    for gi in 0..b.ground.len() {
        b.ground[gi].moved = false;
        let g = &b.ground[gi];
        let (Some(m), Some(e)) = (g.mobility, g.engager.as_ref()) else {
            continue;
        };
        if !g.alive || g.magazine == 0 || m.moves >= m.max_cells {
            continue;
        }
        if b.nearest_airborne(g.cell, e.range).is_some() {
            continue;
        }
        let Some(k) = b.nearest_airborne(g.cell, m.cue_radius) else {
            continue;
        };
        // Aim at where the aircraft will be `lead_ticks` ahead at its last velocity.
        let pl = &b.planes[k];
        let lead = i64::from(m.lead_ticks);
        let aim = Cell {
            x: pl.cell.x + lead * (pl.cell.x - pl.prev_cell.x),
            y: pl.cell.y + lead * (pl.cell.y - pl.prev_cell.y),
        };
        if let Some(d) = Dir8::toward(g.cell, aim) {
            let to = grid_step(g.cell, d);
            if b.grid.contains(to) {
                let g = &mut b.ground[gi];
                g.cell = to;
                g.moved = true;
                if let Some(m) = g.mobility.as_mut() {
                    m.moves += 1;
                }
            }
        }
    }
    for fi in 0..b.fighters.len() {
        for _ in 0..b.fighters[fi].steps_per_tick {
            let f = &b.fighters[fi];
            let chase = f
                .detect_radius
                .and_then(|r| b.nearest_airborne(f.cell, r))
                .map(|k| b.planes[k].cell);
            let f = &mut b.fighters[fi];
            match chase {
                Some(c) => {
                    if let Some(d) = Dir8::toward(f.cell, c) {
                        f.cell = grid_step(f.cell, d);
                    }
                }
                None => {
                    if f.cell == f.ring[f.phase] {
                        f.phase = (f.phase + 1) % f.ring.len();
                        f.cell = f.ring[f.phase];
                    } else if let Some(d) = Dir8::toward(f.cell, f.ring[f.phase]) {
                        f.cell = grid_step(f.cell, d);
                    }
                }
            }
        }
    }
}

/// One engager's salvo (SIMULATION.md §3.1): pick one airborne aircraft in range
/// uniformly, fire `min(salvo, magazine)` missiles, destroy it if any hits.
fn engage(b: &mut Battle, from: Cell, e: &Engager, magazine: &mut u32) -> bool {
    if *magazine == 0 {
        return false;
    }
    let in_range: Vec<usize> = (0..b.planes.len())
        .filter(|&i| b.planes[i].airborne() && b.planes[i].cell.dist(from) <= e.range)
        .collect();
    if in_range.is_empty() {
        return false;
    }
    let k = b.threat.uniform_int(0, in_range.len() as u32 - 1) as usize;
    let victim = in_range[k];
    let shots = e.salvo.min(*magazine);
    *magazine -= shots;
    b.obs.events.push(Event::MissileWarning {
        aircraft: AircraftId(victim as u32),
    });
    let mut killed = false;
    for _ in 0..shots {
        b.counts.missiles += 1;
        if b.threat.chance(e.pk) {
            b.counts.missile_hits += 1;
            killed = true;
        }
    }
    if killed {
        destroy(b, victim);
    }
    true
}

fn destroy(b: &mut Battle, i: usize) {
    let pl = &mut b.planes[i];
    pl.state = PlaneState::Destroyed {
        cell: pl.cell,
        tick: b.tick,
    };
    b.obs.events.push(Event::AircraftLost {
        aircraft: AircraftId(i as u32),
        cell: pl.cell,
    });
}

/// Step 8: SAM sites (entity order), fighters (scenario order, then the novelty's),
/// swarm cells.
fn threats(b: &mut Battle) {
    for gi in 0..b.ground.len() {
        let g = &b.ground[gi];
        let Some(e) = g.engager.clone() else {
            continue;
        };
        if !g.alive || g.moved {
            continue;
        }
        let (from, mut mag) = (g.cell, g.magazine);
        if engage(b, from, &e, &mut mag) {
            b.sam_salvos += 1;
        }
        b.ground[gi].magazine = mag;
    }
    for fi in 0..b.fighters.len() {
        let f = &b.fighters[fi];
        let (from, e, mut mag) = (f.cell, f.engager.clone(), f.magazine);
        if engage(b, from, &e, &mut mag) {
            b.fighter_salvos += 1;
        }
        b.fighters[fi].magazine = mag;
    }
    if b.swarm_p > 0.0 {
        for i in 0..b.planes.len() {
            if b.planes[i].airborne() && b.in_swarm(b.planes[i].cell) && b.threat.chance(b.swarm_p)
            {
                destroy(b, i);
            }
        }
    }
}

fn terminal(b: &Battle) -> TerminalObservation {
    let protected_dead = b.ground.iter().filter(|g| g.protected && !g.alive).count() as u32;
    TerminalObservation {
        tick: b.tick,
        aircraft: b
            .planes
            .iter()
            .enumerate()
            .map(|(i, p)| TerminalAircraft {
                aircraft: AircraftId(i as u32),
                status: p.status(),
                cell: p.cell,
                position_m: None,
                missiles: p.missiles,
                fuel: p.fuel,
                abort: p.abort,
            })
            .collect(),
        bda: b
            .ground
            .iter()
            .enumerate()
            .filter(|(_, g)| g.survey.is_some())
            .map(|(i, g)| Bda {
                entity: EntityId(i as u32),
                status: if g.alive {
                    EntityStatus::Intact
                } else {
                    EntityStatus::Destroyed
                },
            })
            .collect(),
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

impl GroundTruth for MediumSim {
    fn outcome(&self) -> BattleOutcome {
        let Some(b) = &self.battle else {
            return BattleOutcome::default();
        };
        let target = b.target.map(|t| &b.ground[t]);
        BattleOutcome {
            target_destroyed: target.is_some_and(|t| !t.alive),
            target_hp_left: target.map_or(0, |t| t.hp.max(0)),
            aircraft: b
                .planes
                .iter()
                .map(|p| AircraftOutcome {
                    id: p.id.clone(),
                    fate: match p.state {
                        PlaneState::Destroyed { cell, tick } => Fate::Destroyed { cell, tick },
                        PlaneState::Landed => Fate::Landed,
                        PlaneState::Diverted | PlaneState::Airborne => {
                            Fate::Diverted { cell: p.cell }
                        }
                    },
                    final_cell: p.cell,
                    abort: p.abort,
                    missiles: p.missiles,
                    fuel: p.fuel,
                })
                .collect(),
            protected_destroyed: b
                .ground
                .iter()
                .filter(|g| g.protected && !g.alive)
                .map(|g| g.id.clone())
                .collect(),
            ticks: b.tick,
            sam_salvos: b.sam_salvos,
            fighter_salvos: b.fighter_salvos,
            novelty_active: b.novelty_active,
            counts: b.counts,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rings_are_counter_clockwise_from_east() {
        let c = Cell { x: 16, y: 3 };
        let r = ring_cells(c, 1);
        assert_eq!(r.len(), 8);
        assert_eq!(r[0], Cell { x: 17, y: 3 });
        assert_eq!(r[1], Cell { x: 17, y: 4 });
        assert_eq!(r[2], Cell { x: 16, y: 4 });
        assert!(r.iter().all(|x| x.chebyshev(c) == 1));
        let mut d = r.clone();
        d.sort();
        d.dedup();
        assert_eq!(d.len(), 8);
        assert_eq!(ring_cells(c, 2).len(), 16);
    }

    #[test]
    fn breadcrumbs_are_loop_erased_and_lead_home() {
        let home = Cell { x: 1, y: 1 };
        let a1 = crate::world::Aircraft {
            id: "A1".into(),
            kind: crate::world::AircraftKind::F35,
            missiles: 2,
            fuel: 40,
            weapon_range: 2.0,
        };
        let mut p = Plane::at_home(0, &a1, home);
        for c in [(2, 2), (3, 3), (3, 4), (2, 3), (3, 3), (4, 4)] {
            p.move_to(Cell { x: c.0, y: c.1 });
        }
        // (3,4) and (2,3) formed a loop back to (3,3): erased.
        let want: Vec<Cell> = [(1, 1), (2, 2), (3, 3), (4, 4)]
            .iter()
            .map(|&(x, y)| Cell { x, y })
            .collect();
        assert_eq!(p.trail, want);
        assert_eq!(p.autopilot(), Action::Move(Dir8::SW));
    }
}
