//! The agent's model of the battlefield (its belief), and the PDDL+ problem it generates.
//!
//! Owns [`Model`]: what HYDRA believes before planning a battle — the surveyed entities,
//! the default facts of its hand-written domain knowledge (nominal weapon ranges, HP,
//! communication radii), and the repairs it has accepted. [`Model::problem`] writes it as
//! a PDDL+ problem for domains/military/domain.pddl.
//!
//! Invariants: a model is built only from what the agent may know (the survey, its prior
//! and its own repairs), never from ground truth or the active novelty; the problem text
//! is a pure function of the model (entities in a fixed order, numbers printed exactly),
//! so the same model always yields the same plan.

use std::fmt::Write as _;

use crate::world::mmo::ZoneKind;
use crate::world::{Briefing, Cell, EnemyKind};

/// A zone slot of the model; inactive while its radius is 0 and it lies off the grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Zone {
    /// What the zone does to plans: environment (unreliable moves, no fire, no link) or no-fly.
    pub kind: ZoneKind,
    /// Centre x, cells.
    pub x: f64,
    /// Centre y, cells.
    pub y: f64,
    /// Radius, cells (0: inactive).
    pub radius: f64,
}

impl Zone {
    /// An inactive slot: far off any grid, radius 0.
    pub fn inactive(kind: ZoneKind) -> Self {
        Zone {
            kind,
            x: -100.0,
            y: -100.0,
            radius: 0.0,
        }
    }

    /// Whether the slot holds a zone.
    pub fn active(&self) -> bool {
        self.radius > 0.0
    }
}

/// A friendly strike aircraft as modelled.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelAircraft {
    /// Entity id (PDDL object name is its lower-case form).
    pub id: String,
    /// Current cell.
    pub cell: Cell,
    /// Fuel, ticks.
    pub fuel: f64,
    /// Missiles left on board.
    pub missiles: f64,
    /// Weapon range, cells.
    pub weapon_range: f64,
}

/// An enemy ground entity as modelled.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelEnemy {
    /// The scenario id, unique among entities (routes, MMOs and reports name it).
    pub id: String,
    /// What the entity is (`sam_site`, `target_radar_station`, …).
    pub kind: EnemyKind,
    /// Its cell, `[x, y]` (x east, y north).
    pub cell: Cell,
    /// Believed HP.
    pub hp: f64,
    /// Believed weapon range, cells (0: not an engager).
    pub red_weapon_range: f64,
    /// Salvos the engager can fire in a battle (magazine / salvo).
    pub salvos: f64,
    /// Mission objective.
    pub objective: bool,
    /// A protected entity is believed within collateral distance.
    pub no_fire_near: bool,
    /// Already destroyed (from BDA).
    pub destroyed: bool,
}

/// HYDRA's model of one battle.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// Grid width, cells.
    pub grid_width: i64,
    /// Grid height, cells.
    pub grid_height: i64,
    /// HOME.
    pub home: Cell,
    /// The relay cell of the UAV.
    pub relay: Cell,
    /// Home communication radius, cells.
    pub comm_radius: f64,
    /// Relay communication radius, cells.
    pub relay_radius: f64,
    /// Strike aircraft.
    pub aircraft: Vec<ModelAircraft>,
    /// Enemy ground entities.
    pub enemies: Vec<ModelEnemy>,
    /// Zone slots (a fixed number per kind, so repaired problems ground alike).
    pub zones: Vec<Zone>,
}

/// PDDL object name for an entity id.
pub fn object(id: &str) -> String {
    id.to_ascii_lowercase()
}

/// The eight directions of movement, as (name, dx, dy), in a fixed order.
pub const DIRECTIONS: [(&str, i64, i64); 8] = [
    ("n", 0, 1),
    ("ne", 1, 1),
    ("e", 1, 0),
    ("se", 1, -1),
    ("s", 0, -1),
    ("sw", -1, -1),
    ("w", -1, 0),
    ("nw", -1, 1),
];

/// The cells of a `width` × `height` grid within Euclidean `range` of `target` (cell
/// centres), from which the domain's `fire` precondition allows a release, ordered by x,
/// then y.
pub fn fire_cells_of(target: Cell, range: f64, width: i64, height: i64) -> Vec<Cell> {
    let k = range.floor() as i64;
    let mut cells = Vec::new();
    for dx in -k..=k {
        for dy in -k..=k {
            let c = Cell {
                x: target.x + dx,
                y: target.y + dy,
            };
            let inside = (0..width).contains(&c.x) && (0..height).contains(&c.y);
            if inside && ((dx * dx + dy * dy) as f64) <= range * range + 1e-9 {
                cells.push(c);
            }
        }
    }
    cells
}

/// Formats a number for PDDL: integers without a fraction, others by shortest round-trip.
fn num(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 {
        format!("{}", x as i64)
    } else {
        format!("{x}")
    }
}

impl Model {
    /// The default model of a battlefield: what the agent's designers knew before any
    /// novelty — the surveyed ground entities with their nominal HP, ranges and salvos, the
    /// aircraft at HOME, the relay, and `zone_slots` inactive zones of each kind. A
    /// [`Briefing`] cannot hold hidden entities or enemy aircraft. An entity with a known
    /// neutral within `collateral` (Chebyshev) cells gets `no_fire_near`.
    pub fn from_briefing(s: &Briefing, collateral: i64, zone_slots: usize) -> Self {
        let enemies = s
            .enemy
            .iter()
            .map(|e| {
                let (range, salvos) = e.engager.as_ref().map_or((0.0, 0.0), |g| {
                    (g.range, (g.magazine / g.salvo.max(1)) as f64)
                });
                ModelEnemy {
                    id: e.id.clone(),
                    kind: e.kind,
                    cell: e.cell,
                    hp: e.hp as f64,
                    red_weapon_range: range,
                    salvos,
                    objective: e.objective,
                    no_fire_near: s
                        .neutral
                        .iter()
                        .any(|n| n.cell.chebyshev(e.cell) <= collateral),
                    destroyed: false,
                }
            })
            .collect();
        let mut zones = vec![Zone::inactive(ZoneKind::Environment); zone_slots];
        zones.extend(vec![Zone::inactive(ZoneKind::NoFly); zone_slots]);
        Model {
            grid_width: s.grid.width,
            grid_height: s.grid.height,
            home: s.home,
            relay: s.relay,
            comm_radius: 0.0,
            relay_radius: 0.0,
            aircraft: s
                .aircraft
                .iter()
                .map(|a| ModelAircraft {
                    id: a.id.clone(),
                    cell: s.home,
                    fuel: f64::from(a.fuel),
                    missiles: f64::from(a.missiles),
                    weapon_range: a.weapon_range,
                })
                .collect(),
            enemies,
            zones,
        }
    }

    /// Sets the communication radii (they live in the fidelity preset, not the scenario).
    pub fn with_comms(mut self, home_radius: f64, relay_radius: f64) -> Self {
        self.comm_radius = home_radius;
        self.relay_radius = relay_radius;
        self
    }

    /// The relay cell the agent commands. The domain has no drone action, so the plan cannot
    /// place the relay; the rule: keep the current (surveyed) relay while, under this model,
    /// it links a fire cell of every standing objective (a grid cell within some aircraft's
    /// weapon range of it that reaches HOME directly or through the relay, as the domain's
    /// `fire` precondition has it); otherwise the grid cell within the comm radius of HOME
    /// that links the most such fire cells (ties: the nearest to the current relay, then
    /// the lowest row, then column). Unchanged when no cell links any.
    pub fn relay_for_strike(&self) -> Cell {
        let sq = |a: Cell, b: Cell| {
            let (dx, dy) = ((a.x - b.x) as f64, (a.y - b.y) as f64);
            dx * dx + dy * dy
        };
        let reach = self
            .aircraft
            .iter()
            .map(|a| a.weapon_range)
            .fold(0.0, f64::max);
        let grid = || {
            (0..self.grid_height)
                .flat_map(move |y| (0..self.grid_width).map(move |x| Cell { x, y }))
        };
        let fire_cells: Vec<Vec<Cell>> = self
            .enemies
            .iter()
            .filter(|e| e.objective && !e.destroyed)
            .map(|e| fire_cells_of(e.cell, reach, self.grid_width, self.grid_height))
            .collect();
        let home_link = self.comm_radius * self.comm_radius;
        let linked = |c: Cell, r: Cell| {
            sq(c, self.home) <= home_link
                || (sq(r, self.home) <= home_link
                    && sq(c, r) <= self.relay_radius * self.relay_radius)
        };
        let covers = |r: Cell| -> usize {
            fire_cells
                .iter()
                .map(|cells| cells.iter().filter(|c| linked(**c, r)).count())
                .sum()
        };
        let now = self.relay;
        if fire_cells
            .iter()
            .all(|cells| cells.iter().any(|c| linked(*c, now)))
        {
            return now;
        }
        let best = grid()
            .filter(|r| sq(*r, self.home) <= home_link)
            .map(|r| (covers(r), r))
            .filter(|(n, _)| *n > 0)
            .min_by(|(n1, r1), (n2, r2)| {
                n2.cmp(n1)
                    .then(sq(*r1, now).total_cmp(&sq(*r2, now)))
                    .then((r1.y, r1.x).cmp(&(r2.y, r2.x)))
            });
        best.map_or(now, |(_, r)| r)
    }

    /// Plans with `reserve` ticks of fuel held back per aircraft: the aircraft's own bingo
    /// rule (return when fuel ≤ way home + margin) aborts a mission whose route leaves no
    /// reserve as soon as a few ticks slip, which a model planning to the last drop of fuel
    /// would not predict.
    pub fn with_fuel_reserve(mut self, reserve: f64) -> Self {
        for a in &mut self.aircraft {
            a.fuel = (a.fuel - reserve).max(0.0);
        }
        self
    }

    /// Zone slot names in order: `env1…`, then `nfz1…`.
    pub fn zone_names(&self) -> Vec<String> {
        let mut env = 0;
        let mut nfz = 0;
        self.zones
            .iter()
            .map(|z| match z.kind {
                ZoneKind::Environment => {
                    env += 1;
                    format!("env{env}")
                }
                ZoneKind::NoFly => {
                    nfz += 1;
                    format!("nfz{nfz}")
                }
            })
            .collect()
    }

    /// The PDDL+ problem for domains/military/domain.pddl: reach the objectives and land.
    pub fn problem(&self, name: &str) -> String {
        let mut o = String::new();
        let _ = writeln!(
            o,
            "; Generated by hydra-exp from the agent's model; replay with `hydra-exp plan`."
        );
        let _ = writeln!(o, "(define (problem {name})");
        let _ = writeln!(o, "  (:domain military)");
        let _ = write!(o, "  (:objects");
        let list = |names: Vec<String>, ty: &str, o: &mut String| {
            if !names.is_empty() {
                let _ = write!(o, "\n    {} - {ty}", names.join(" "));
            }
        };
        list(
            self.aircraft.iter().map(|a| object(&a.id)).collect(),
            "aircraft",
            &mut o,
        );
        list(
            self.enemies.iter().map(|e| object(&e.id)).collect(),
            "enemy",
            &mut o,
        );
        list(self.zone_names(), "zone", &mut o);
        list(
            DIRECTIONS.iter().map(|d| d.0.to_string()).collect(),
            "direction",
            &mut o,
        );
        let _ = writeln!(o, ")");
        let _ = writeln!(o, "  (:init");
        for (d, dx, dy) in DIRECTIONS {
            let _ = writeln!(o, "    (= (dx {d}) {dx}) (= (dy {d}) {dy})");
        }
        for a in &self.aircraft {
            let n = object(&a.id);
            let _ = writeln!(
                o,
                "    (alive {n}) (airborne {n}) (ready {n}) (= (x {n}) {}) (= (y {n}) {}) (= (fuel {n}) {}) (= (missiles {n}) {}) (= (weapon_range {n}) {}) (= (clock {n}) 0)",
                a.cell.x,
                a.cell.y,
                num(a.fuel),
                num(a.missiles),
                num(a.weapon_range)
            );
        }
        for e in &self.enemies {
            let n = object(&e.id);
            let _ = write!(
                o,
                "    (= (ex {n}) {}) (= (ey {n}) {}) (= (enemy_hp {n}) {}) (= (red_weapon_range {n}) {}) (= (salvos {n}) {})",
                e.cell.x,
                e.cell.y,
                num(e.hp),
                num(e.red_weapon_range),
                num(e.salvos)
            );
            if e.red_weapon_range > 0.0 {
                let _ = write!(o, " (engager {n})");
            }
            if e.objective {
                let _ = write!(o, " (objective {n})");
            }
            if e.no_fire_near {
                let _ = write!(o, " (no_fire_near {n})");
            }
            if e.destroyed {
                let _ = write!(o, " (destroyed {n})");
            }
            let _ = writeln!(o);
        }
        for (z, name) in self.zones.iter().zip(self.zone_names()) {
            let pred = match z.kind {
                ZoneKind::Environment => "environment_zone",
                ZoneKind::NoFly => "no_fly_zone",
            };
            let _ = writeln!(o, "    ({pred} {name}) (= (zx {name}) {}) (= (zy {name}) {}) (= (zone_radius {name}) {})", num(z.x), num(z.y), num(z.radius));
        }
        let _ = writeln!(
            o,
            "    (= (grid_width) {}) (= (grid_height) {}) (= (home_x) {}) (= (home_y) {}) (= (relay_x) {}) (= (relay_y) {})",
            self.grid_width, self.grid_height, self.home.x, self.home.y, self.relay.x, self.relay.y
        );
        let _ = writeln!(
            o,
            "    (= (comm_radius) {}) (= (relay_radius) {}) (= (protected_destroyed) 0))",
            num(self.comm_radius),
            num(self.relay_radius)
        );
        let mut goal: Vec<String> = self
            .enemies
            .iter()
            .filter(|e| e.objective && !e.destroyed && !e.no_fire_near)
            .map(|e| format!("(destroyed {})", object(&e.id)))
            .collect();
        goal.extend(
            self.aircraft
                .iter()
                .map(|a| format!("(landed {})", object(&a.id))),
        );
        // A strike that would kill a protected entity is forbidden: such an objective left
        // the goal above (the mission is aborted for it), and no plan may cause collateral.
        goal.push("(<= (protected_destroyed) 0)".to_string());
        let _ = writeln!(o, "  (:goal (and {}))", goal.join(" "));
        let _ = writeln!(o, "  (:metric minimize (total-time)))");
        o
    }

    /// The problem without the objectives: every aircraft returns and lands. Used when the
    /// mission is impossible in the model (e.g. a no-fire entity next to the target): the
    /// agent aborts the strike and brings its aircraft home.
    pub fn abort_problem(&self, name: &str) -> String {
        let mut m = self.clone();
        for e in &mut m.enemies {
            e.objective = false;
        }
        m.problem(name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reference() -> Model {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/military/scenario.yaml");
        let s = crate::config::load_scenario(&path, None).expect("scenario");
        Model::from_briefing(&crate::world::Briefing::of(&s), 1, 1).with_comms(14.0, 10.0)
    }

    #[test]
    fn problem_is_deterministic_and_names_every_fact() {
        let m = reference();
        let p = m.problem("battle-0");
        assert_eq!(p, m.problem("battle-0"));
        for needle in [
            "(= (red_weapon_range sam) 2) (= (salvos sam) 1) (engager sam)",
            "(objective tgt)",
            "(= (zone_radius env1) 0)",
            "(:goal (and (destroyed tgt) (landed a1) (landed a2) (<= (protected_destroyed) 0)))",
            "(= (fuel a1) 40)",
        ] {
            assert!(p.contains(needle), "missing {needle}:\n{p}");
        }
        let abort = m.abort_problem("abort");
        assert!(
            abort.contains("(:goal (and (landed a1) (landed a2) (<= (protected_destroyed) 0)))"),
            "{abort}"
        );
    }

    #[test]
    fn numbers_print_exactly() {
        assert_eq!(num(2.0), "2");
        assert_eq!(num(2.5), "2.5");
        assert_eq!(num(0.2928932188134524), "0.2928932188134524");
        assert_eq!(num(-100.0), "-100");
    }
}
