//! The military domain's own heuristic for the planner (the planner's domain-heuristic hook).
//!
//! Estimates the search steps left: every tick costs one time-passing step, every move, fire
//! and landing one action step. Per aircraft: Chebyshev moves home, plus — for the aircraft
//! best placed — the detour to a cell within weapon range of each objective still standing
//! and the release. A goal aircraft that is no longer alive makes the state a dead end.
//!
//! Invariants: reads only the grounded model and the agent's model (static positions and
//! ranges); never allocates per call; knows nothing of simulators.

use crate::pddl::ground::{AtomId, FluentId, Grounded, State};
use crate::planner::heuristic::Heuristic;

use super::model::{object, Model};

struct Plane {
    x: FluentId,
    y: FluentId,
    alive: Option<AtomId>,
    landed: Option<AtomId>,
    weapon_range: f64,
}

struct Objective {
    destroyed: Option<AtomId>,
    x: f64,
    y: f64,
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
                alive: g.atom_id("alive", &[&n]),
                landed: g.atom_id("landed", &[&n]),
                weapon_range: a.weapon_range,
            });
        }
        let objectives = m
            .enemies
            .iter()
            .filter(|e| e.objective && !e.destroyed && !e.no_fire_near)
            .map(|e| Objective {
                destroyed: g.atom_id("destroyed", &[&object(&e.id)]),
                x: e.cell.x as f64,
                y: e.cell.y as f64,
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
        let (hx, hy) = self.home;
        let mut ticks: f64 = 0.0;
        let mut actions = 0.0;
        let mut best_detour = f64::INFINITY;
        let mut best_index = usize::MAX;
        let mut open_objectives = 0.0;
        for o in &self.objectives {
            if !o.destroyed.is_some_and(|a| s.atom(a)) {
                open_objectives += 1.0;
            }
        }
        let mut per_plane = [0.0f64; 16];
        for (i, p) in self.planes.iter().enumerate() {
            if p.landed.is_some_and(|a| s.atom(a)) {
                continue;
            }
            if !p.alive.is_none_or(|a| s.atom(a)) {
                return None;
            }
            let (x, y) = (s.fluent(p.x), s.fluent(p.y));
            let home = cheb(x, y, hx, hy);
            if i < per_plane.len() {
                per_plane[i] = home;
            }
            actions += home + 1.0;
            if open_objectives > 0.0 {
                let reach = p.weapon_range.floor();
                let mut detour = 0.0;
                for o in &self.objectives {
                    if o.destroyed.is_some_and(|a| s.atom(a)) {
                        continue;
                    }
                    let to_fire = (cheb(x, y, o.x, o.y) - reach).max(0.0);
                    let back = (cheb(o.x, o.y, hx, hy) - reach).max(0.0);
                    detour += (to_fire + back - home).max(0.0) + 1.0;
                }
                if detour < best_detour {
                    best_detour = detour;
                    best_index = i;
                }
            }
        }
        if open_objectives > 0.0 {
            if !best_detour.is_finite() {
                return None;
            }
            actions += best_detour;
            if best_index < per_plane.len() {
                per_plane[best_index] += best_detour;
            }
        }
        for t in per_plane.iter().take(self.planes.len()) {
            ticks = ticks.max(*t);
        }
        Some(ticks + actions)
    }
}
