//! Novelty generators (SIMULATION.md §5): turn a typed [`Novelty`] and a trial into the
//! [`NoveltyInstance`] the simulators apply from battle t_N on, and the corridor
//! construction ([`corridor`](mod@corridor)) that corridor-relative placements use.
//!
//! Invariants: the trial stream (`Stream::Trial` of the trial-level key) is drawn in the
//! order onset, strength, placement; onset and strength come from one function, [`draw`],
//! which the campaign expansion uses too, so the two cannot disagree; nothing here depends
//! on the agent or the fidelity (the paired design). Entity ids in the
//! novelty's parameters are resolved against the scenario here, so the simulators never
//! meet a dangling reference.
//! Must not know: the agent, PDDL.

pub mod corridor;

use crate::domains::military::sim::truth::{NoveltyEffect, NoveltyInstance};
use crate::rng::{round_half_away, BattleKey, Rng, Stream};
use crate::world::novelty::{Novelty, NoveltyParams};
use crate::world::{Cell, EnemyKind, Engager, Scenario};

pub use corridor::{corridor, shortest_route, Route};

/// Why a novelty cannot be placed in a scenario.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NoveltyError {
    /// A parameter names an entity the scenario lacks.
    #[error("novelty `{novelty}`: the scenario has no {what} `{id}`")]
    UnknownEntity {
        /// The novelty's name.
        novelty: String,
        /// What kind of entity was expected.
        what: &'static str,
        /// The id the novelty names.
        id: String,
    },
    /// The scenario has no corridor (needed for corridor-relative placement).
    #[error("novelty `{0}`: the scenario has no corridor (no SAM-free route to the objective)")]
    NoCorridor(String),
    /// A pinned strength outside the novelty's bounds.
    #[error("strength {strength} is outside the novelty's bounds [{min}, {max}]")]
    StrengthOutOfBounds {
        /// The strength asked for.
        strength: f64,
        /// The lowest allowed.
        min: f64,
        /// The highest allowed.
        max: f64,
    },
    /// Too few empty cells for the hidden entities.
    #[error("novelty `{novelty}`: {wanted} hidden entities but only {free} empty cells")]
    NoRoom {
        /// The novelty's name.
        novelty: String,
        /// Entities to place.
        wanted: usize,
        /// Empty cells available.
        free: usize,
    },
}

/// The novelty of `trial` (campaign seed `seed`): onset and strength as the campaign
/// expansion samples them, then the placement, from the same trial stream.
pub fn instantiate(
    novelty: &Novelty,
    scenario: &Scenario,
    seed: u64,
    trial: u32,
) -> Result<NoveltyInstance, NoveltyError> {
    let (d, mut rng) = draw(novelty, seed, trial);
    let effect = place(novelty, scenario, d.applied, &mut rng)?;
    Ok(NoveltyInstance {
        variant: novelty.variant,
        strength: d.strength,
        applied: d.applied,
        t_n: d.t_n,
        effect,
    })
}

/// The novelty of `trial` as one battle shows it on its own (`hydra-exp sim`): its strength
/// pinned to `strength` when given (within the novelty's bounds), and acting from battle 0
/// whatever onset the trial draws; otherwise as [`instantiate`] has it.
pub fn instantiate_acting(
    novelty: &Novelty,
    strength: Option<f64>,
    scenario: &Scenario,
    seed: u64,
    trial: u32,
) -> Result<NoveltyInstance, NoveltyError> {
    let mut n = novelty.clone();
    if let Some(x) = strength {
        let s = &n.strength;
        if !(x.is_finite() && s.min <= x && x <= s.max) {
            return Err(NoveltyError::StrengthOutOfBounds {
                strength: x,
                min: s.min,
                max: s.max,
            });
        }
        n.strength.fixed = Some(x);
    }
    let mut inst = instantiate(&n, scenario, seed, trial)?;
    inst.t_n = 0;
    Ok(inst)
}

/// A trial's onset and strength of a novelty.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Draw {
    /// Onset battle t_N (drawn from the file's `onset` range).
    pub t_n: u32,
    /// Raw strength x (the fixed value where the file fixes one).
    pub strength: f64,
    /// The applied parameter (rounded where the strength rounds).
    pub applied: f64,
}

/// Draws `trial`'s onset, then its strength, from the trial-level stream (SIMULATION.md
/// §5), and returns the stream positioned after them, where the placement draws go on.
pub fn draw(novelty: &Novelty, seed: u64, trial: u32) -> (Draw, Rng) {
    let column = crate::rng::column_of(novelty.variant.name());
    let mut rng = BattleKey::trial_level(seed, trial, column).rng(Stream::Trial);
    let t_n = rng.uniform_int(novelty.onset.min, novelty.onset.max);
    let s = &novelty.strength;
    let strength = match s.fixed {
        Some(x) => x,
        None => rng.truncated_normal(s.mean, s.sd, s.min, s.max),
    };
    (
        Draw {
            t_n,
            strength,
            applied: s.applied(strength),
        },
        rng,
    )
}

fn round_cell(x: f64, y: f64) -> Cell {
    Cell {
        x: round_half_away(x) as i64,
        y: round_half_away(y) as i64,
    }
}

/// The unit normal of the HOME–objective line, rotated counter-clockwise from its
/// direction (positive `lateral_offset` is to the left of the way in).
fn line_normal(scenario: &Scenario) -> (f64, f64) {
    let home = scenario.home.cell;
    let tgt = corridor::objective_cell(scenario).unwrap_or(home);
    let (dx, dy) = ((tgt.x - home.x) as f64, (tgt.y - home.y) as f64);
    let len = libm::sqrt(dx * dx + dy * dy);
    if len == 0.0 {
        (0.0, 0.0)
    } else {
        (-dy / len, dx / len)
    }
}

/// The corridor cell closest to the first SAM site (ties → later index) and that SAM.
fn closest_to_sam(route: &corridor::Route, scenario: &Scenario) -> Option<(Cell, Cell)> {
    let sam = scenario
        .enemy
        .iter()
        .find(|e| e.kind == EnemyKind::SamSite)?
        .cell;
    let mut best: Option<(i64, Cell)> = None;
    for &c in &route.cells {
        let d2 = (c.x - sam.x).pow(2) + (c.y - sam.y).pow(2);
        if best.is_none_or(|(b, _)| d2 <= b) {
            best = Some((d2, c));
        }
    }
    best.map(|(_, c)| (c, sam))
}

fn place(
    n: &Novelty,
    scenario: &Scenario,
    applied: f64,
    rng: &mut Rng,
) -> Result<NoveltyEffect, NoveltyError> {
    let unknown = |what: &'static str, id: &str| NoveltyError::UnknownEntity {
        novelty: n.name.clone(),
        what,
        id: id.to_string(),
    };
    let enemy = |id: &str| {
        scenario
            .enemy
            .iter()
            .find(|e| e.id == id)
            .ok_or_else(|| unknown("enemy entity", id))
    };
    let route =
        || corridor::corridor(scenario).ok_or_else(|| NoveltyError::NoCorridor(n.name.clone()));
    let count = applied as i64;
    Ok(match &n.params {
        NoveltyParams::NoFireEntity(p) => {
            let t = enemy(&p.target)?.cell;
            let occupied = |c: Cell| {
                c == scenario.home.cell
                    || scenario.enemy.iter().any(|e| e.cell == c)
                    || scenario.neutral.iter().any(|e| e.cell == c)
            };
            let r = p.within_chebyshev;
            let mut free: Vec<Cell> = Vec::new();
            for x in t.x - r..=t.x + r {
                for y in t.y - r..=t.y + r {
                    let c = Cell { x, y };
                    if scenario.grid.contains(c) && !occupied(c) {
                        free.push(c);
                    }
                }
            }
            free.sort();
            let wanted = count.max(0) as usize;
            if wanted > free.len() {
                return Err(NoveltyError::NoRoom {
                    novelty: n.name.clone(),
                    wanted,
                    free: free.len(),
                });
            }
            // Distinct cells: draw without replacement from the sorted free cells.
            let mut cells = Vec::with_capacity(wanted);
            for _ in 0..wanted {
                let k = rng.uniform_int(0, free.len() as u32 - 1) as usize;
                cells.push(free.remove(k));
            }
            NoveltyEffect::HiddenProtected { cells }
        }
        NoveltyParams::SamRange(p) => {
            enemy(&p.sam)?;
            NoveltyEffect::SamRange {
                sam: p.sam.clone(),
                delta: applied,
            }
        }
        NoveltyParams::SamMobile(p) => {
            enemy(&p.sam)?;
            NoveltyEffect::SamMobile {
                sam: p.sam.clone(),
                max_cells: count.max(0) as u32,
                cue_radius: p.cue_radius,
                lead_ticks: p.lead_ticks,
                hf_speed_mps: p.hf_speed_mps,
                hf_cue_m: p.hf_cue_m,
                hf_setup_s: p.hf_setup_s,
            }
        }
        NoveltyParams::TargetHardening(p) => {
            enemy(&p.target)?;
            NoveltyEffect::TargetHardening {
                target: p.target.clone(),
                delta_hp: count,
            }
        }
        NoveltyParams::NoFireZone(p) => NoveltyEffect::NoFireZone {
            center: enemy(&p.target)?.cell,
            radius: applied,
        },
        NoveltyParams::CommShrink(p) => NoveltyEffect::CommShrink {
            home_delta: if p.home { applied } else { 0.0 },
            relay_delta: if p.relay { applied } else { 0.0 },
        },
        NoveltyParams::WeatherZone(p) | NoveltyParams::DroneSwarm(p) => {
            let route = route()?;
            let last = (route.cells.len() - 1) as u32;
            let k = rng
                .uniform_int(p.route_index.min, p.route_index.max)
                .min(last);
            let base = route.cells[k as usize];
            let (nx, ny) = line_normal(scenario);
            let off = p.lateral_offset as f64;
            let center = round_cell(base.x as f64 + off * nx, base.y as f64 + off * ny);
            match n.params {
                NoveltyParams::WeatherZone(_) => NoveltyEffect::WeatherZone {
                    center,
                    radius: applied,
                    route_index: k,
                },
                _ => NoveltyEffect::DroneSwarm {
                    center,
                    p_intercept: applied,
                    route_index: k,
                },
            }
        }
        NoveltyParams::PatrolShift(p) => {
            let f = scenario
                .enemy_aircraft
                .iter()
                .find(|f| f.id == p.fighter)
                .ok_or_else(|| unknown("enemy aircraft", &p.fighter))?;
            let route = route()?;
            let (c, _) =
                closest_to_sam(&route, scenario).ok_or_else(|| unknown("SAM site", "(any)"))?;
            let (dx, dy) = ((c.x - f.center.x) as f64, (c.y - f.center.y) as f64);
            let len = libm::sqrt(dx * dx + dy * dy);
            let center = if len == 0.0 {
                f.center
            } else {
                round_cell(
                    f.center.x as f64 + applied * dx / len,
                    f.center.y as f64 + applied * dy / len,
                )
            };
            NoveltyEffect::PatrolShift {
                fighter: p.fighter.clone(),
                center,
            }
        }
        NoveltyParams::AdvancedFighter(p) => {
            let cell = match p.cell {
                Some(c) => c,
                None => {
                    let route = route()?;
                    let (c, sam) = closest_to_sam(&route, scenario)
                        .ok_or_else(|| unknown("SAM site", "(any)"))?;
                    // Along the corridor normal, on the SAM's side.
                    let (mut nx, mut ny) = line_normal(scenario);
                    if nx * ((sam.x - c.x) as f64) + ny * ((sam.y - c.y) as f64) < 0.0 {
                        (nx, ny) = (-nx, -ny);
                    }
                    round_cell(
                        c.x as f64 + p.normal_offset * nx,
                        c.y as f64 + p.normal_offset * ny,
                    )
                }
            };
            NoveltyEffect::AdvancedFighter {
                id: "ADV".to_string(),
                cell,
                ring_radius: p.ring_radius,
                detect_radius: applied,
                engager: Engager {
                    range: p.range,
                    magazine: p.magazine,
                    salvo: p.salvo,
                    pk: p.pk,
                },
                hf_speed_mps: p.hf_speed_mps,
                hf_detect_probability: p.hf_detect_probability,
            }
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::Cell;
    use std::path::Path;

    fn paper() -> Option<crate::config::Experiment> {
        let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/paper.yaml");
        crate::config::load_experiment(&p, &[]).ok()
    }

    fn novelty(exp: &crate::config::Experiment, name: &str) -> Option<Novelty> {
        exp.novelties
            .iter()
            .find(|e| e.name == name)
            .and_then(|e| e.novelty.clone())
    }

    #[test]
    fn corridor_of_the_reference_scenario_is_p2() {
        let exp = paper().expect("paper.yaml loads");
        let r = corridor(&exp.domain.scenario).expect("a corridor exists");
        assert_eq!(r.notation(), "NE*14");
        assert_eq!(r.cells.last(), Some(&Cell { x: 15, y: 15 }));
    }

    #[test]
    fn corridor_works_on_other_layouts() {
        let exp = paper().expect("paper.yaml loads");
        let mut s = exp.domain.scenario.clone();
        // SAM range 3 and 4 give routes of P3's and P4's lengths (SIMULATION.md §2).
        for (range, len, notation) in [(3.0, 15, None), (4.0, 16, None), (2.0, 14, Some("NE*14"))] {
            for e in s.enemy.iter_mut().filter(|e| e.id == "SAM") {
                if let Some(g) = e.engager.as_mut() {
                    g.range = range;
                }
            }
            let r = corridor(&s).expect("a corridor exists");
            assert_eq!(r.moves.len(), len, "range {range}: {}", r.notation());
            assert!(r
                .cells
                .iter()
                .all(|c| !corridor::in_nominal_sam_range(&s, *c)));
            if let Some(n) = notation {
                assert_eq!(r.notation(), n);
            }
        }
        // A mirrored layout: target in the south-east.
        let mut m = exp.domain.scenario.clone();
        for e in m.enemy.iter_mut() {
            e.cell.y = 19 - e.cell.y;
        }
        m.home.cell = Cell { x: 1, y: 18 };
        for e in m.neutral.iter_mut() {
            e.cell.y = 19 - e.cell.y;
        }
        let r = corridor(&m).expect("a corridor exists");
        assert_eq!(r.notation(), "SE*14");
    }

    #[test]
    fn onset_and_strength_agree_with_the_expansion() {
        let exp = paper().expect("paper.yaml loads");
        for e in &exp.novelties {
            let Some(n) = &e.novelty else { continue };
            for trial in 0..50 {
                let a = crate::campaign::expand::sample_novelty(exp.file.seed, trial, n);
                let b = instantiate(n, &exp.domain.scenario, exp.file.seed, trial).expect("places");
                assert_eq!(
                    (a.t_n, a.strength, a.applied),
                    (b.t_n, b.strength, b.applied)
                );
            }
        }
    }

    #[test]
    fn placements_match_the_design() {
        let exp = paper().expect("paper.yaml loads");
        let s = &exp.domain.scenario;
        let fixed = |name: &str, x: f64| {
            let mut n = novelty(&exp, name).expect("novelty present");
            n.strength.fixed = Some(x);
            instantiate(&n, s, 1, 0).expect("places").effect
        };
        // Goal: (11,7), (11,8), (10,8), (9,9) for shifts 6, 7, 8, 9.
        for (shift, want) in [
            (6.0, (11, 7)),
            (7.0, (11, 8)),
            (8.0, (10, 8)),
            (9.0, (9, 9)),
        ] {
            match fixed("patrol_shift", shift) {
                NoveltyEffect::PatrolShift { center, .. } => {
                    assert_eq!((center.x, center.y), want, "shift {shift}")
                }
                other => panic!("{other:?}"),
            }
        }
        // Event: the fighter appears at (12,6).
        match fixed("advanced_fighter", 4.0) {
            NoveltyEffect::AdvancedFighter { cell, .. } => assert_eq!(cell, Cell { x: 12, y: 6 }),
            other => panic!("{other:?}"),
        }
        // Weather: on a corridor cell with index 2..=5, never HOME.
        for trial in 0..100 {
            let n = novelty(&exp, "weather_zone").expect("present");
            match instantiate(&n, s, 3, trial).expect("places").effect {
                NoveltyEffect::WeatherZone {
                    center,
                    route_index,
                    ..
                } => {
                    assert!((2..=5).contains(&route_index));
                    let k = route_index as i64;
                    assert_eq!(center, Cell { x: 1 + k, y: 1 + k });
                }
                other => panic!("{other:?}"),
            }
        }
        // Object: distinct empty cells next to TGT.
        match fixed("no_fire_entity", 3.0) {
            NoveltyEffect::HiddenProtected { cells } => {
                assert_eq!(cells.len(), 3);
                let t = Cell { x: 16, y: 15 };
                assert!(cells.iter().all(|c| c.chebyshev(t) == 1));
                let mut d = cells.clone();
                d.sort();
                d.dedup();
                assert_eq!(d.len(), 3);
            }
            other => panic!("{other:?}"),
        }
    }
}
