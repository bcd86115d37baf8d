//! Meta-model repair (PAPER.tex, "Meta Model Repair", Algorithm 1): a best-first search
//! over sequences of model manipulation operators (MMOs) for the model that best explains
//! what was observed.
//!
//! A candidate is a vector of steps per *aspect* (one MMO on one entity or zone slot:
//! "red_weapon_range SAM"). Candidates are ordered by (1) inconsistency, (2) the number of
//! aspects changed — one aspect changed a lot beats several changed a little — (3) the total
//! number of steps, then (4) the order of generation, so the search is deterministic. An
//! aspect's steps never change sign, as in HYDRA's public repair. The search stops when a
//! candidate is at or below the detection threshold, or when its budget of evaluated
//! candidates is spent (never seconds: results must not depend on the machine).
//!
//! Invariants: the search knows models and MMOs, not simulators: a candidate's
//! inconsistency comes from the caller's evaluator (re-simulating the executed plan on the
//! candidate model); the initial state is never inside an environment zone; a repair is
//! accepted only if it strictly lowers the inconsistency.

use std::collections::{BTreeMap, BTreeSet};

use super::model::{Model, Zone};
use crate::world::mmo::{EntityClass, Mmo, MmoKind, ZoneKind};

/// One aspect a repair may change.
#[derive(Debug, Clone, PartialEq)]
pub enum Aspect {
    /// A numeric entity variable: `variable entity` changes by `delta` per step.
    Numeric {
        /// MMO id.
        mmo: String,
        /// Model variable.
        variable: String,
        /// The scenario id of the entity it changes.
        entity: String,
        /// Step.
        delta: f64,
        /// Bounds of the variable.
        min: f64,
        /// Bounds of the variable.
        max: f64,
    },
    /// A boolean entity fact, cast to 0/1: one step sets it, the opposite step clears it.
    Boolean {
        /// MMO id.
        mmo: String,
        /// Model variable.
        variable: String,
        /// The scenario id of the entity it changes.
        entity: String,
    },
    /// A zone slot's position along x (`axis` 0) or y (`axis` 1), `step` cells per step.
    ZonePosition {
        /// MMO id.
        mmo: String,
        /// Zone slot index in the model.
        slot: usize,
        /// 0 = x (column), 1 = y (row).
        axis: usize,
        /// Cells per step.
        step: f64,
    },
    /// A free zone slot placed at a cell where the observation shows evidence of a zone
    /// (one step places it; it is then moved and sized by the slot's other aspects). The
    /// candidate cells come from the caller's reading of the observation, never from the
    /// simulator: the search scores a placement like every other candidate.
    ZonePlace {
        /// MMO id.
        mmo: String,
        /// The free zone slot it fills.
        slot: usize,
        /// Centre (cells).
        x: f64,
        /// Centre (cells).
        y: f64,
        /// Radius (cells).
        radius: f64,
    },
    /// A zone slot's radius, `step` cells per step, within bounds.
    ZoneRadius {
        /// MMO id.
        mmo: String,
        /// Zone slot index.
        slot: usize,
        /// Cells per step.
        step: f64,
        /// Smallest radius of an active zone.
        min: f64,
        /// Largest radius.
        max: f64,
    },
}

impl Aspect {
    /// "red_weapon_range SAM", "environment_zone env1 col".
    pub fn label(&self, model: &Model) -> String {
        match self {
            Aspect::Numeric {
                variable, entity, ..
            }
            | Aspect::Boolean {
                variable, entity, ..
            } => format!("{variable} {entity}"),
            Aspect::ZonePosition {
                mmo, slot, axis, ..
            } => {
                let name = model.zone_names().get(*slot).cloned().unwrap_or_default();
                format!("{mmo} {name} {}", if *axis == 0 { "col" } else { "row" })
            }
            Aspect::ZoneRadius { mmo, slot, .. } => {
                let name = model.zone_names().get(*slot).cloned().unwrap_or_default();
                format!("{mmo} {name} radius")
            }
            Aspect::ZonePlace {
                mmo, slot, x, y, ..
            } => {
                let name = model.zone_names().get(*slot).cloned().unwrap_or_default();
                format!("{mmo} {name} at ({x}, {y})")
            }
        }
    }

    fn unit(&self) -> f64 {
        match self {
            Aspect::Numeric { delta, .. } => *delta,
            Aspect::Boolean { .. } | Aspect::ZonePlace { .. } => 1.0,
            Aspect::ZonePosition { step, .. } | Aspect::ZoneRadius { step, .. } => *step,
        }
    }

    /// Applies `steps` steps to `m`; false if the result leaves the bounds or is invalid.
    fn apply(&self, m: &mut Model, steps: i32) -> bool {
        let k = f64::from(steps);
        match self {
            Aspect::Numeric {
                variable,
                entity,
                delta,
                min,
                max,
                ..
            } => {
                let Some(slot) = numeric_slot(m, variable, entity) else {
                    return false;
                };
                let v = *slot + k * delta;
                if v < *min - 1e-9 || v > *max + 1e-9 {
                    return false;
                }
                *slot = v;
                // One communication radius MMO moves both radii together.
                if variable == "comm_radius" {
                    m.relay_radius = (m.relay_radius + k * delta).max(0.0);
                }
                true
            }
            Aspect::Boolean {
                variable, entity, ..
            } => {
                let Some(e) = m.enemies.iter_mut().find(|e| &e.id == entity) else {
                    return false;
                };
                if variable != "no_fire_near" || steps.abs() != 1 {
                    return false;
                }
                let v = steps > 0;
                if e.no_fire_near == v {
                    return false;
                }
                e.no_fire_near = v;
                true
            }
            Aspect::ZonePosition {
                slot, axis, step, ..
            } => {
                let home = m.home;
                let Some(z) = m.zones.get_mut(*slot) else {
                    return false;
                };
                if !z.active() {
                    return false;
                }
                if *axis == 0 {
                    z.x += k * step;
                } else {
                    z.y += k * step;
                }
                !covers(z, home)
            }
            Aspect::ZonePlace {
                slot, x, y, radius, ..
            } => {
                let home = m.home;
                let Some(z) = m.zones.get_mut(*slot) else {
                    return false;
                };
                // One placement per free slot: a second one in the same candidate, or one
                // over a zone the model already holds, is not a candidate.
                if steps != 1 || z.active() {
                    return false;
                }
                z.x = *x;
                z.y = *y;
                z.radius = *radius;
                !covers(z, home)
            }
            Aspect::ZoneRadius {
                slot,
                step,
                min,
                max,
                ..
            } => {
                let home = m.home;
                let Some(z) = m.zones.get_mut(*slot) else {
                    return false;
                };
                if !z.active() {
                    return false;
                }
                let r = z.radius + k * step;
                if r < *min - 1e-9 || r > *max + 1e-9 {
                    return false;
                }
                z.radius = r;
                !covers(z, home)
            }
        }
    }
}

/// Whether zone `z` covers cell `c` (centre within its radius).
pub fn covers(z: &Zone, c: crate::world::Cell) -> bool {
    let dx = z.x - c.x as f64;
    let dy = z.y - c.y as f64;
    dx * dx + dy * dy <= z.radius * z.radius
}

fn numeric_slot<'m>(m: &'m mut Model, variable: &str, entity: &str) -> Option<&'m mut f64> {
    match variable {
        "comm_radius" => Some(&mut m.comm_radius),
        "red_weapon_range" => m
            .enemies
            .iter_mut()
            .find(|e| e.id == entity)
            .map(|e| &mut e.red_weapon_range),
        "enemy_hp" => m
            .enemies
            .iter_mut()
            .find(|e| e.id == entity)
            .map(|e| &mut e.hp),
        "weapon_range" => m
            .aircraft
            .iter_mut()
            .find(|a| a.id == entity)
            .map(|a| &mut a.weapon_range),
        _ => None,
    }
}

/// Instantiates the MMO set on a model: one aspect per (MMO, entity) or (MMO, zone slot).
pub fn aspects(mmos: &[Mmo], m: &Model) -> Vec<Aspect> {
    let mut out = Vec::new();
    for mmo in mmos {
        match mmo.kind {
            MmoKind::Numeric | MmoKind::Boolean => {
                let (Some(variable), Some(class)) = (&mmo.variable, mmo.applies_to) else {
                    continue;
                };
                let entities: Vec<String> = match class {
                    EntityClass::Aircraft => m.aircraft.iter().map(|a| a.id.clone()).collect(),
                    EntityClass::Home => vec!["HOME".to_string()],
                    EntityClass::Enemy => m.enemies.iter().map(|e| e.id.clone()).collect(),
                    EntityClass::EnemyEngager => m
                        .enemies
                        .iter()
                        .filter(|e| e.red_weapon_range > 0.0)
                        .map(|e| e.id.clone())
                        .collect(),
                    EntityClass::Objective => m
                        .enemies
                        .iter()
                        .filter(|e| e.objective)
                        .map(|e| e.id.clone())
                        .collect(),
                    EntityClass::Neutral => Vec::new(),
                };
                for entity in entities {
                    out.push(if mmo.kind == MmoKind::Boolean {
                        Aspect::Boolean {
                            mmo: mmo.id.clone(),
                            variable: variable.clone(),
                            entity,
                        }
                    } else {
                        let b = mmo.bounds.unwrap_or(crate::world::mmo::Bounds {
                            min: f64::MIN,
                            max: f64::MAX,
                        });
                        Aspect::Numeric {
                            mmo: mmo.id.clone(),
                            variable: variable.clone(),
                            entity,
                            delta: mmo.delta.unwrap_or(1.0),
                            min: b.min,
                            max: b.max,
                        }
                    });
                }
            }
            MmoKind::Zone => {
                let Some(want) = mmo.zone else {
                    continue;
                };
                for (slot, z) in m.zones.iter().enumerate() {
                    if z.kind == want && z.active() {
                        out.extend(slot_aspects(mmo, slot));
                    }
                }
            }
        }
    }
    out
}

/// Placement aspects for zone MMOs of `kind`: the first free slot of that kind placed at
/// each of `cells` (centre and the radius the evidence asks for: at least 1 cell, 0.5 next
/// to HOME, within the MMO's bounds; a placement that would cover HOME is refused when
/// applied), in the order given, followed
/// by that slot's position and radius aspects so a placed zone can be moved and sized in
/// the same search. Empty without a free slot or a cell. The caller puts these before
/// [`aspects`]: the cells are evidence the observation gave, tried first.
pub fn placements(
    mmos: &[Mmo],
    m: &Model,
    kind: ZoneKind,
    cells: &[(crate::world::Cell, f64)],
) -> Vec<Aspect> {
    let mut out = Vec::new();
    let Some(slot) = m.zones.iter().position(|z| z.kind == kind && !z.active()) else {
        return out;
    };
    for mmo in mmos.iter().filter(|x| x.kind == MmoKind::Zone) {
        let of_kind = mmo.zone == Some(kind);
        if !of_kind || cells.is_empty() {
            continue;
        }
        let b = mmo
            .bounds
            .unwrap_or(crate::world::mmo::Bounds { min: 0.5, max: 3.0 });
        for &(c, wanted) in cells {
            // The radius the evidence asks for (at least 1 cell), or the one cell where a
            // radius of 1 would reach HOME.
            let (dx, dy) = ((c.x - m.home.x) as f64, (c.y - m.home.y) as f64);
            let radius: f64 = if dx * dx + dy * dy <= 1.0 {
                0.5
            } else {
                wanted.max(1.0)
            };
            out.push(Aspect::ZonePlace {
                mmo: mmo.id.clone(),
                slot,
                x: c.x as f64,
                y: c.y as f64,
                radius: radius.clamp(b.min, b.max),
            });
        }
        out.extend(slot_aspects(mmo, slot));
    }
    out
}

/// A zone MMO's aspects on one slot: its column, its row, its radius (in that order).
fn slot_aspects(mmo: &Mmo, slot: usize) -> [Aspect; 3] {
    let step = mmo.position_step.unwrap_or(1) as f64;
    let b = mmo
        .bounds
        .unwrap_or(crate::world::mmo::Bounds { min: 0.5, max: 3.0 });
    let position = |axis| Aspect::ZonePosition {
        mmo: mmo.id.clone(),
        slot,
        axis,
        step,
    };
    [
        position(0),
        position(1),
        Aspect::ZoneRadius {
            mmo: mmo.id.clone(),
            slot,
            step: mmo.radius_step.unwrap_or(0.5),
            min: b.min,
            max: b.max,
        },
    ]
}

/// The outcome of a repair search.
#[derive(Debug, Clone, PartialEq)]
pub struct Repair {
    /// The repaired model (equal to the input when nothing better was found).
    pub model: Model,
    /// Inconsistency of the input model.
    pub before: f64,
    /// Inconsistency of the repaired model.
    pub after: f64,
    /// The MMOs applied, e.g. "red_weapon_range SAM +1".
    pub mmos: Vec<String>,
    /// Candidate models evaluated.
    pub candidates: u32,
    /// Whether the repair was accepted (strictly lower inconsistency).
    pub accepted: bool,
}

/// Search limits and acceptance.
#[derive(Debug, Clone, Copy)]
pub struct RepairLimits {
    /// Stop as soon as a candidate's inconsistency is at or below this.
    pub threshold: f64,
    /// Candidates evaluated at most.
    pub budget: u32,
    /// Total steps at most.
    pub max_depth: u32,
}

#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
struct Key {
    score: Ordered,
    aspects: usize,
    steps: u32,
    serial: u64,
}

/// f64 with a total order (NaN last), for the open list.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Ordered(f64);

impl Eq for Ordered {}
impl PartialOrd for Ordered {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Ordered {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0)
    }
}

fn describe(aspects: &[Aspect], steps: &[i32], model: &Model) -> Vec<String> {
    aspects
        .iter()
        .zip(steps)
        .filter(|(_, &k)| k != 0)
        .map(|(a, &k)| {
            if let Aspect::ZonePlace { .. } = a {
                return format!("{} placed", a.label(model));
            }
            let amount = f64::from(k) * a.unit();
            let sign = if amount >= 0.0 { "+" } else { "" };
            format!("{} {sign}{amount}", a.label(model))
        })
        .collect()
}

/// Algorithm 1: searches for the candidate model that best explains the observation, from
/// the battle's `model` (inconsistency `before`). `evaluate` returns a candidate's
/// inconsistency (`None`: the candidate cannot be scored).
pub fn search(
    model: &Model,
    aspects: &[Aspect],
    before: f64,
    limits: RepairLimits,
    evaluate: &mut dyn FnMut(&Model) -> Option<f64>,
) -> Repair {
    let root_score = before;
    let n = aspects.len();
    let mut open: BTreeMap<Key, Vec<i32>> = BTreeMap::new();
    let mut seen: BTreeSet<Vec<i32>> = BTreeSet::new();
    let root = vec![0i32; n];
    seen.insert(root.clone());
    let mut serial = 0u64;
    let mut best: (f64, usize, u32, Vec<i32>, Model) =
        (root_score, 0, 0, root.clone(), model.clone());
    let mut candidates = 0u32;
    open.insert(
        Key {
            score: Ordered(root_score),
            aspects: 0,
            steps: 0,
            serial,
        },
        root,
    );
    // Once a candidate reaches the threshold at `s` steps, the search finishes the
    // candidates of at most `s` steps, so that among equally short explanations the
    // preferred one (fewest aspects, then fewest steps) wins over the first one found.
    let mut bound = if root_score <= limits.threshold && root_score < before {
        0
    } else {
        limits.max_depth
    };
    'search: while let Some((_, steps)) = open.pop_first() {
        let depth: u32 = steps.iter().map(|k| k.unsigned_abs()).sum();
        if depth >= bound {
            continue;
        }
        for i in 0..n {
            for dir in [1i32, -1] {
                // An aspect's steps never change sign.
                if steps[i] * dir < 0 {
                    continue;
                }
                let mut child = steps.clone();
                child[i] += dir;
                if !seen.insert(child.clone()) {
                    continue;
                }
                let mut m = model.clone();
                let valid = aspects
                    .iter()
                    .zip(&child)
                    .all(|(a, &k)| k == 0 || a.apply(&mut m, k));
                if !valid {
                    continue;
                }
                if candidates >= limits.budget {
                    break 'search;
                }
                candidates += 1;
                let Some(score) = evaluate(&m) else { continue };
                let touched = child.iter().filter(|&&k| k != 0).count();
                let total: u32 = child.iter().map(|k| k.unsigned_abs()).sum();
                let better = (Ordered(score), touched, total) < (Ordered(best.0), best.1, best.2);
                if better {
                    best = (score, touched, total, child.clone(), m);
                }
                serial += 1;
                open.insert(
                    Key {
                        score: Ordered(score),
                        aspects: touched,
                        steps: total,
                        serial,
                    },
                    child,
                );
                if best.0 <= limits.threshold && best.0 < before {
                    bound = bound.min(best.2);
                }
            }
        }
    }
    let accepted = best.0 < before;
    Repair {
        mmos: if accepted {
            describe(aspects, &best.3, model)
        } else {
            Vec::new()
        },
        model: if accepted { best.4 } else { model.clone() },
        before,
        after: if accepted { best.0 } else { before },
        candidates,
        accepted,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::mmo::Bounds;

    fn model() -> Model {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/military/scenario.yaml");
        let s = crate::config::load_scenario(&path, None).expect("scenario");
        Model::from_briefing(&crate::world::Briefing::of(&s), 1, 1).with_comms(14.0, 10.0)
    }

    fn mmos() -> Vec<Mmo> {
        let numeric = |id: &str, variable: &str, class, delta, min, max| Mmo {
            id: id.into(),
            kind: MmoKind::Numeric,
            description: String::new(),
            variable: Some(variable.into()),
            applies_to: Some(class),
            delta: Some(delta),
            integer: false,
            bounds: Some(Bounds { min, max }),
            zone: None,
            position_step: None,
            radius_step: None,
        };
        vec![
            numeric(
                "red_weapon_range",
                "red_weapon_range",
                EntityClass::EnemyEngager,
                1.0,
                0.5,
                8.0,
            ),
            numeric(
                "enemy_hp",
                "enemy_hp",
                EntityClass::Objective,
                1.0,
                1.0,
                6.0,
            ),
        ]
    }

    fn limits() -> RepairLimits {
        RepairLimits {
            threshold: 0.5,
            budget: 200,
            max_depth: 3,
        }
    }

    #[test]
    fn finds_the_range_repair_a_synthetic_evaluator_asks_for() {
        let m = model();
        let a = aspects(&mmos(), &m);
        assert_eq!(a.len(), 2);
        let mut eval = |c: &Model| {
            Some(20.0 * (c.enemies[1].red_weapon_range - 3.0).abs() + (c.enemies[0].hp - 1.0).abs())
        };
        let r = search(&m, &a, 20.0, limits(), &mut eval);
        assert!(r.accepted);
        assert_eq!(r.mmos, vec!["red_weapon_range SAM +1".to_string()]);
        assert_eq!(r.after, 0.0);
        assert!(
            r.candidates <= 4,
            "stops at the threshold: {}",
            r.candidates
        );
    }

    #[test]
    fn prefers_one_aspect_changed_a_lot_and_respects_the_budget() {
        let m = model();
        let a = aspects(&mmos(), &m);
        // Both "hp +2" and "hp +1, range +1" explain it equally: one aspect wins.
        let mut eval = |c: &Model| {
            let hp = c.enemies[0].hp - 1.0;
            let r = c.enemies[1].red_weapon_range - 2.0;
            Some(if (hp == 2.0 && r == 0.0) || (hp == 1.0 && r == 1.0) {
                0.0
            } else {
                5.0
            })
        };
        let r = search(&m, &a, 5.0, limits(), &mut eval);
        assert_eq!(r.mmos, vec!["enemy_hp TGT +2".to_string()]);
        let mut never = |_: &Model| Some(5.0);
        let r = search(
            &m,
            &a,
            5.0,
            RepairLimits {
                budget: 7,
                ..limits()
            },
            &mut never,
        );
        assert!(!r.accepted);
        assert_eq!(r.candidates, 7);
        assert_eq!(r.model, m);
    }

    #[test]
    fn zones_never_cover_home() {
        let m = model();
        let zone_mmo = Mmo {
            id: "environment_zone".into(),
            kind: MmoKind::Zone,
            description: String::new(),
            variable: None,
            applies_to: None,
            delta: None,
            integer: false,
            bounds: Some(Bounds { min: 0.5, max: 3.0 }),
            zone: Some(ZoneKind::Environment),
            position_step: Some(1),
            radius_step: Some(0.5),
        };
        let home = m.home;
        let at = |dx: i64, dy: i64| crate::world::Cell {
            x: home.x + dx,
            y: home.y + dy,
        };
        // On HOME: refused. Next to HOME: the one cell (radius 0.5). Further: radius 1.
        let cells = [(at(0, 0), 1.0), (at(0, 1), 1.0), (at(2, 0), 1.0)];
        let a = placements(
            std::slice::from_ref(&zone_mmo),
            &m,
            ZoneKind::Environment,
            &cells,
        );
        // Three placements, then the slot's two position aspects and its radius.
        assert_eq!(a.len(), 6);
        let placed = |k: usize| {
            let mut c = m.clone();
            a[k].apply(&mut c, 1).then_some(c)
        };
        assert!(placed(0).is_none());
        let near = placed(1).expect("next to HOME");
        assert!(near.zones.iter().any(|z| z.active() && z.radius == 0.5));
        let mut far = placed(2).expect("two cells off");
        assert!(far.zones.iter().any(|z| z.active() && z.radius == 1.0));
        assert!(!a[2].apply(&mut far, 1), "one placement per free slot");
        let moved = aspects(&[zone_mmo], &far);
        assert_eq!(moved.len(), 3);
        let mut toward_home = far.clone();
        assert!(
            !moved[0].apply(&mut toward_home, -2),
            "moving the zone onto HOME is refused"
        );
    }
}
