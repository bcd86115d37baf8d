//! The military domain's own heuristic for the planner (the planner's domain-heuristic hook).
//!
//! Estimates the search steps left: every tick costs one time-passing step, every move, fire
//! and landing one action step. Per aircraft: Chebyshev moves home; the releases each
//! standing objective still needs (its HP) go to the aircraft with the cheapest detour to a
//! cell within weapon range, as many per aircraft as it has missiles. A goal aircraft that
//! is no longer alive, or an objective that the missiles left cannot destroy, makes the
//! state a dead end. A tie-break far below one step prefers, among states of equal
//! estimate, the one nearer in a straight line to where each aircraft flies next, so routes
//! run as straight as the grid allows.
//!
//! Invariants: reads only the grounded problem (its initial values and goal), so a problem
//! file alone gives the same heuristic as the agent's model; never allocates per call;
//! knows nothing of simulators.

use crate::pddl::ground::{AtomId, FluentId, Grounded, State};
use crate::world::Cell;

use super::model::fire_cells_of;
use crate::planner::heuristic::Heuristic;
use crate::planner::{PlanError, PlanOptions, Planner, SearchResult};

/// Why a problem cannot take the domain heuristic.
pub const NOT_BOUND: &str = "the problem lacks the military domain's fluents (x, y, weapon_range of each aircraft; ex, ey of each goal target; home_x, home_y, grid_width, grid_height)";

/// Plans `planner`'s problem with the domain heuristic bound to it (as the agent and
/// `hydra-exp plan --heuristic domain` both do); `None` when it does not bind ([`NOT_BOUND`]).
pub fn plan_with_domain_heuristic(
    planner: &Planner,
    opts: &PlanOptions,
) -> Option<Result<SearchResult, PlanError>> {
    let mut h = MilitaryHeuristic::from_grounded(planner.grounded())?;
    Some(planner.plan_with(opts, &mut h))
}

#[derive(Debug, PartialEq)]
struct Plane {
    x: FluentId,
    y: FluentId,
    missiles: Option<FluentId>,
    alive: Option<AtomId>,
    landed: Option<AtomId>,
}

#[derive(Debug, PartialEq)]
struct Objective {
    destroyed: Option<AtomId>,
    hp: Option<FluentId>,
    /// Per aircraft: the cells from which it can release at this objective (Euclidean
    /// weapon range between cell centres, as the domain's `fire` precondition has it).
    fire_cells: Vec<Vec<(f64, f64)>>,
}

/// The domain heuristic for problems of domains/military/domain.pddl.
#[derive(Debug, PartialEq)]
pub struct MilitaryHeuristic {
    planes: Vec<Plane>,
    objectives: Vec<Objective>,
    home: (f64, f64),
    /// Zones of the problem with a positive radius: (x, y, radius), cells.
    zones: Vec<(f64, f64, f64)>,
}

fn cheb(ax: f64, ay: f64, bx: f64, by: f64) -> f64 {
    (ax - bx).abs().max((ay - by).abs())
}

fn euclid(ax: f64, ay: f64, bx: f64, by: f64) -> f64 {
    libm::sqrt((ax - bx) * (ax - bx) + (ay - by) * (ay - by))
}

/// Weight of the tie-break between states of equal step count: per aircraft, the
/// Euclidean distance still to fly (to the assigned fire cell, or home), minus its
/// clearance from the nearest zone (distance beyond the zone's radius, capped at
/// [`CLEARANCE_CAP`] cells), in cells, times this. Far below one step (a battle's distances
/// sum to well under 100 cells). On an 8-connected grid many routes have the shortest
/// length: without the tie-break the search may fly a dog-leg far off the straight line
/// into what the model does not know; with straightness alone it hugs the edge of a zone
/// whose true extent the model has only guessed.
const STRAIGHTNESS: f64 = 1e-3;

/// Clearance from a zone beyond which the tie-break prefers only the straighter route.
const CLEARANCE_CAP: f64 = 2.0;

impl MilitaryHeuristic {
    /// Binds the heuristic to a grounded problem of domains/military/domain.pddl, reading
    /// everything from the problem itself: the aircraft are the objects with `x` and `y`
    /// fluents (in grounding order), the objectives the `destroyed` atoms of the goal, their
    /// fire cells from `ex`, `ey`, `weapon_range` and the grid size, home from `home_x`,
    /// `home_y`. `None` if the problem lacks one of these (then the problem is not of that
    /// domain and the domain heuristic does not apply). So `hydra-exp plan --heuristic
    /// domain` on a `--keep-pddl` problem searches exactly as the agent did.
    pub fn from_grounded(g: &Grounded) -> Option<Self> {
        let init = &g.init;
        let value = |symbol: &str, args: &[&str]| g.value_of(init, symbol, args);
        let width = value("grid_width", &[])?.round() as i64;
        let height = value("grid_height", &[])?.round() as i64;
        let home = (value("home_x", &[])?, value("home_y", &[])?);
        let mut planes = Vec::new();
        let mut ranges = Vec::new();
        for f in g
            .fluents
            .iter()
            .filter(|f| f.symbol == "x" && f.args.len() == 1)
        {
            let n = f.args[0].as_str();
            planes.push(Plane {
                x: g.fluent_id("x", &[n])?,
                y: g.fluent_id("y", &[n])?,
                missiles: g.fluent_id("missiles", &[n]),
                alive: g.atom_id("alive", &[n]),
                landed: g.atom_id("landed", &[n]),
            });
            ranges.push(value("weapon_range", &[n])?);
        }
        if planes.is_empty() {
            return None;
        }
        let mut objectives = Vec::new();
        for &a in &g.goal.pos {
            let atom = &g.atoms[a as usize];
            if atom.symbol != "destroyed" || atom.args.len() != 1 {
                continue;
            }
            let e = atom.args[0].as_str();
            let cell = (
                value("ex", &[e])?.round() as i64,
                value("ey", &[e])?.round() as i64,
            );
            objectives.push(Objective {
                destroyed: Some(a),
                hp: g.fluent_id("enemy_hp", &[e]),
                fire_cells: ranges
                    .iter()
                    .map(|&r| fire_cells(cell, r, width, height))
                    .collect(),
            });
        }
        // Zone positions are folded constants unless repair kept them as fluents.
        let zones = g
            .fluents
            .iter()
            .chain(g.static_fluents.keys())
            .filter(|f| f.symbol == "zx" && f.args.len() == 1)
            .filter_map(|f| {
                let z = f.args[0].as_str();
                let r = value("zone_radius", &[z])?;
                (r > 0.0).then_some((value("zx", &[z])?, value("zy", &[z])?, r))
            })
            .collect();
        Some(MilitaryHeuristic {
            planes,
            objectives,
            home,
            zones,
        })
    }

    /// How far `(x, y)` is outside the nearest zone, capped at [`CLEARANCE_CAP`].
    fn clearance(&self, x: f64, y: f64) -> f64 {
        self.zones
            .iter()
            .map(|&(zx, zy, r)| euclid(x, y, zx, zy) - r)
            .fold(CLEARANCE_CAP, f64::min)
            .max(0.0)
    }
}

/// The fire cells of [`fire_cells_of`] as coordinates.
fn fire_cells(target: (i64, i64), range: f64, width: i64, height: i64) -> Vec<(f64, f64)> {
    let target = Cell {
        x: target.0,
        y: target.1,
    };
    fire_cells_of(target, range, width, height)
        .into_iter()
        .map(|c| (c.x as f64, c.y as f64))
        .collect()
}

impl Heuristic for MilitaryHeuristic {
    fn estimate(&mut self, _g: &Grounded, s: &State) -> Option<f64> {
        const MAX_PLANES: usize = 16;
        let (hx, hy) = self.home;
        let mut actions = 0.0;
        // Per aircraft: ticks still to fly, missiles left, position, whether it can act.
        let mut ticks = [0.0f64; MAX_PLANES];
        let mut missiles = [0.0f64; MAX_PLANES];
        let mut pos = [(0.0f64, 0.0f64); MAX_PLANES];
        let mut usable = [false; MAX_PLANES];
        for (i, p) in self.planes.iter().enumerate().take(MAX_PLANES) {
            if p.landed.is_some_and(|a| s.atom(a)) {
                continue;
            }
            if !p.alive.is_none_or(|a| s.atom(a)) {
                return None;
            }
            let (x, y) = (s.fluent(p.x), s.fluent(p.y));
            let home = cheb(x, y, hx, hy);
            ticks[i] = home;
            actions += home + 1.0;
            pos[i] = (x, y);
            missiles[i] = p.missiles.map_or(0.0, |f| s.fluent(f)).max(0.0);
            usable[i] = true;
        }
        let n = self.planes.len().min(MAX_PLANES);
        // Per aircraft: the Euclidean distance to where it flies next (a fire cell it is
        // assigned, else HOME), for the straightness tie-break.
        let mut ahead: [Option<f64>; MAX_PLANES] = [None; MAX_PLANES];
        for o in &self.objectives {
            if o.destroyed.is_some_and(|a| s.atom(a)) {
                continue;
            }
            // Releases still needed; the cheapest detours take them, each aircraft as many
            // as its missiles allow (a hardened target may need both aircraft).
            let mut need = o.hp.map_or(1.0, |f| s.fluent(f)).ceil().max(1.0);
            let mut order: [(f64, usize, f64); MAX_PLANES] =
                [(f64::INFINITY, usize::MAX, 0.0); MAX_PLANES];
            for (i, slot) in order.iter_mut().enumerate().take(n) {
                if usable[i] && missiles[i] > 0.0 {
                    let (x, y) = pos[i];
                    let home = cheb(x, y, hx, hy);
                    // The cheapest way home through a fire cell, over going straight home;
                    // among equally cheap fire cells the nearest in a straight line.
                    let (via, straight) = o
                        .fire_cells
                        .get(i)
                        .into_iter()
                        .flatten()
                        .map(|&(cx, cy)| {
                            (
                                cheb(x, y, cx, cy) + cheb(cx, cy, hx, hy),
                                euclid(x, y, cx, cy),
                            )
                        })
                        .fold((f64::INFINITY, f64::INFINITY), |a, b| {
                            if b.0 < a.0 || (b.0 == a.0 && b.1 < a.1) {
                                b
                            } else {
                                a
                            }
                        });
                    if via.is_finite() {
                        *slot = ((via - home).max(0.0), i, straight);
                    }
                }
            }
            order[..n].sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            for &(detour, i, straight) in &order[..n] {
                if need <= 0.0 || i == usize::MAX {
                    break;
                }
                let take = missiles[i].min(need);
                missiles[i] -= take;
                need -= take;
                actions += detour + take;
                ticks[i] += detour + take;
                ahead[i].get_or_insert(straight);
            }
            if need > 0.0 {
                return None;
            }
        }
        let longest = ticks[..n].iter().copied().fold(0.0, f64::max);
        let mut straight = 0.0;
        for i in (0..n).filter(|&i| usable[i]) {
            let (x, y) = pos[i];
            straight += ahead[i].unwrap_or_else(|| euclid(x, y, hx, hy)) - self.clearance(x, y);
        }
        Some(longest + actions + STRAIGHTNESS * straight)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domains::military::agent::model::{object, Model};
    use crate::pddl::GroundOptions;

    /// The constructor the agent used before the heuristic read the problem alone: from
    /// the agent's model. Kept as the reference the problem-only binding must equal.
    fn from_model(g: &Grounded, m: &Model) -> Option<MilitaryHeuristic> {
        let mut planes = Vec::new();
        for a in &m.aircraft {
            let n = object(&a.id);
            planes.push(Plane {
                x: g.fluent_id("x", &[&n])?,
                y: g.fluent_id("y", &[&n])?,
                missiles: g.fluent_id("missiles", &[&n]),
                alive: g.atom_id("alive", &[&n]),
                landed: g.atom_id("landed", &[&n]),
            });
        }
        let objectives = m
            .enemies
            .iter()
            .filter(|e| e.objective && !e.destroyed && !e.no_fire_near)
            .map(|e| Objective {
                destroyed: g.atom_id("destroyed", &[&object(&e.id)]),
                hp: g.fluent_id("enemy_hp", &[&object(&e.id)]),
                fire_cells: m
                    .aircraft
                    .iter()
                    .map(|a| {
                        fire_cells(
                            (e.cell.x, e.cell.y),
                            a.weapon_range,
                            m.grid_width,
                            m.grid_height,
                        )
                    })
                    .collect(),
            })
            .collect();
        Some(MilitaryHeuristic {
            planes,
            objectives,
            home: (m.home.x as f64, m.home.y as f64),
            zones: m
                .zones
                .iter()
                .filter(|z| z.radius > 0.0)
                .map(|z| (z.x, z.y, z.radius))
                .collect(),
        })
    }

    #[test]
    fn the_problem_alone_binds_the_heuristic_the_model_did() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let s = crate::config::load_scenario(&root.join("domains/military/scenario.yaml"), None)
            .expect("scenario");
        let text =
            std::fs::read_to_string(root.join("domains/military/domain.pddl")).expect("domain");
        let d = crate::pddl::parse_domain(&text, "domain.pddl").expect("domain");
        let reference =
            Model::from_briefing(&crate::world::Briefing::of(&s), 1, 2).with_comms(14.0, 10.0);
        let mut hardened = reference.clone();
        let mut no_fire = reference.clone();
        let mut far = reference.clone();
        for e in hardened.enemies.iter_mut().filter(|e| e.objective) {
            e.hp = 3.0;
        }
        for e in no_fire.enemies.iter_mut().filter(|e| e.objective) {
            e.no_fire_near = true;
        }
        for a in &mut far.aircraft {
            a.weapon_range = 3.5;
        }
        far.home.x += 2;
        for m in [reference, hardened, no_fire, far] {
            let p = crate::pddl::parse_problem(&m.problem("battle"), "battle").expect("problem");
            let g = crate::pddl::ground(&d, &p, &GroundOptions::default()).expect("grounds");
            let h = MilitaryHeuristic::from_grounded(&g).expect("binds");
            assert_eq!(Some(&h), from_model(&g, &m).as_ref());
            let standing = m
                .enemies
                .iter()
                .filter(|e| e.objective && !e.destroyed && !e.no_fire_near)
                .count();
            assert_eq!(h.objectives.len(), standing);
        }
    }
}
