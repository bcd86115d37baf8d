//! The military domain's own heuristic for the planner (the planner's domain-heuristic hook).
//!
//! Estimates the search steps left: every tick costs one time-passing step, every move, fire
//! and landing one action step. Per aircraft: Chebyshev moves home; the releases each
//! standing objective still needs (its HP) go to the aircraft with the cheapest detour to a
//! cell within weapon range, as many per aircraft as it has missiles. A goal aircraft that
//! is no longer alive, or an objective that the missiles left cannot destroy, makes the
//! state a dead end.
//!
//! Invariants: reads only the grounded model and the agent's model (static positions and
//! ranges); never allocates per call; knows nothing of simulators.

use crate::pddl::ground::{AtomId, FluentId, Grounded, State};
use crate::planner::heuristic::Heuristic;

use super::model::{object, Model};

struct Plane {
    x: FluentId,
    y: FluentId,
    missiles: Option<FluentId>,
    alive: Option<AtomId>,
    landed: Option<AtomId>,
}

struct Objective {
    destroyed: Option<AtomId>,
    hp: Option<FluentId>,
    /// Per aircraft: the cells from which it can release at this objective (Euclidean
    /// weapon range between cell centres, as the domain's `fire` precondition has it).
    fire_cells: Vec<Vec<(f64, f64)>>,
}

/// The domain heuristic for problems generated from a [`Model`].
pub struct MilitaryHeuristic {
    planes: Vec<Plane>,
    objectives: Vec<Objective>,
    home: (f64, f64),
}

fn cheb(ax: f64, ay: f64, bx: f64, by: f64) -> f64 {
    (ax - bx).abs().max((ay - by).abs())
}

impl MilitaryHeuristic {
    /// Binds the heuristic to the grounded problem of `m`; `None` if the grounded model lacks
    /// an aircraft position (then the planner's own heuristic must do).
    pub fn new(g: &Grounded, m: &Model) -> Option<Self> {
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
                        let r = a.weapon_range;
                        let k = r.floor() as i64;
                        let mut cells = Vec::new();
                        for dx in -k..=k {
                            for dy in -k..=k {
                                let (x, y) = (e.cell.x + dx, e.cell.y + dy);
                                let inside = (0..m.grid_width).contains(&x)
                                    && (0..m.grid_height).contains(&y);
                                if inside && ((dx * dx + dy * dy) as f64) <= r * r + 1e-9 {
                                    cells.push((x as f64, y as f64));
                                }
                            }
                        }
                        cells
                    })
                    .collect(),
            })
            .collect();
        Some(MilitaryHeuristic {
            planes,
            objectives,
            home: (m.home.x as f64, m.home.y as f64),
        })
    }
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
        for o in &self.objectives {
            if o.destroyed.is_some_and(|a| s.atom(a)) {
                continue;
            }
            // Releases still needed; the cheapest detours take them, each aircraft as many
            // as its missiles allow (a hardened target may need both aircraft).
            let mut need = o.hp.map_or(1.0, |f| s.fluent(f)).ceil().max(1.0);
            let mut order: [(f64, usize); MAX_PLANES] = [(f64::INFINITY, usize::MAX); MAX_PLANES];
            for (i, slot) in order.iter_mut().enumerate().take(n) {
                if usable[i] && missiles[i] > 0.0 {
                    let (x, y) = pos[i];
                    let home = cheb(x, y, hx, hy);
                    // The cheapest way home through a fire cell, over going straight home.
                    let via = o
                        .fire_cells
                        .get(i)
                        .into_iter()
                        .flatten()
                        .map(|&(cx, cy)| cheb(x, y, cx, cy) + cheb(cx, cy, hx, hy))
                        .fold(f64::INFINITY, f64::min);
                    if via.is_finite() {
                        *slot = ((via - home).max(0.0), i);
                    }
                }
            }
            order[..n].sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            for &(detour, i) in &order[..n] {
                if need <= 0.0 || i == usize::MAX {
                    break;
                }
                let take = missiles[i].min(need);
                missiles[i] -= take;
                need -= take;
                actions += detour + take;
                ticks[i] += detour + take;
            }
            if need > 0.0 {
                return None;
            }
        }
        let longest = ticks[..n].iter().copied().fold(0.0, f64::max);
        Some(longest + actions)
    }
}
