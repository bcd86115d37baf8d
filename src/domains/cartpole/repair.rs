//! Model repair for CartPole (paper, "Meta Model Repair", Algorithm 1): a best-first
//! search over sequences of model manipulation operators (MMOs), each changing one
//! constant of the agent's model by ±`delta` per application within its bounds, for a
//! model under which the episode's observations are consistent (inconsistency below the
//! threshold).
//!
//! A search node is the vector of net applications per MMO, relative to the current
//! model; a constant's value is `current + Σ count·delta` over the MMOs that change it, so
//! a value never drifts by repeated floating-point additions. A node's successors apply
//! one MMO `±m` times for each step multiplier `m` (the paper's single steps are `[1]`;
//! the default 1, 2, 4, …, 32 lets one expansion cover the 30–130 applications the
//! SAIL-ON pole-length levels need), skipping values outside the MMO's bounds and nodes
//! already evaluated. Nodes are ordered by inconsistency, then by fewer MMOs, then fewer
//! applications (the paper's repair heuristic; see `Key`). Two phases share the budget:
//!
//! 1. **One aspect**: for each MMO in turn, best-first along that MMO alone from the
//!    current model until its best node is expanded without finding a better one. If any
//!    model so far is below the threshold, the search ends here. Else each line's
//!    *floor*: the least score within one step of its best grid point, off the grid (a
//!    golden-section search over a real-valued count, counted in the budget, never a
//!    repair itself). If some line's floor is below the threshold, the repair is the
//!    best grid point of the line with the lowest floor (the current model if that is
//!    the point: then there is nothing to repair) and the search ends here. A change
//!    drawn between grid points leaves every grid model above a tight threshold, and
//!    without this step the combinations of phase 2 would fit it on a finer grid through
//!    the constants' near-equivalences instead (measured in the recorded campaign: a push
//!    ×0.53 repaired as `masscart +9; masspole +9`; other trials re-repaired in most
//!    later episodes).
//! 2. **Combinations**: best-first from every node evaluated, moving every MMO, until the
//!    best node is below the threshold and expanding it finds nothing better (a
//!    consistent model no single move improves: stopping at the first node below a loose
//!    threshold would leave a model several steps off).
//!
//! Either phase also ends when `budget` candidate models have been evaluated (the current
//! model counts as one) or its open list is empty. Why one aspect first: the dynamics
//! depend on masscart, masspole, force_mag and friction only through their ratios, so
//! combinations fit an episode exactly as well as the single change that happened, and a
//! greedy descent over all MMOs at once drifts into them (measured: force_mag ×0.5
//! repaired as `masscart +8; masspole +8; force_mag -1`).
//!
//! The inconsistency searched on is [`Measure::inconsistency`] on one episode
//! ([`repair`]), its mean over several ([`repair_on`]), or any score the caller gives
//! ([`repair_by`]; the agent's high-fidelity objective combines C with the shift test).
//!
//! It returns the best model found, whether or not it is below the threshold; the caller
//! decides acceptance ([`Repair::improves`]: strictly lower inconsistency than the
//! current model's on the same episode).
//!
//! Invariants: a pure function of (current model, τ, score or measure and data, MMOs,
//! threshold, budget, multipliers); the model returned is on the MMOs' grid (integer
//! applications); no clock, no hash order; it sees only the agent's
//! observations and commands, never the simulator's constants.

use super::dynamics::Physics;
use super::env::{Action, Constant, Observation};
use super::expect::{ExpectError, Measure};
use std::cmp::Ordering;
use std::collections::{BTreeMap, BinaryHeap};

/// One CartPole MMO: `constant` changes by `delta` per application, within [`min`, `max`].
/// `config` converts domains/cartpole/mmo.yaml into these (the shipped ids are the
/// constants' names).
#[derive(Debug, Clone, PartialEq)]
pub struct CartMmo {
    /// The MMO's id (as in mmo.yaml; used in [`Repair::mmos`]).
    pub id: String,
    /// The constant it changes.
    pub constant: Constant,
    /// The change per application (> 0).
    pub delta: f64,
    /// The lowest value it may give the constant.
    pub min: f64,
    /// The highest value it may give the constant.
    pub max: f64,
}

impl CartMmo {
    /// The MMO of `constant` with the shipped file's id, step and bounds
    /// (domains/cartpole/mmo.yaml), for tests and callers without a configuration.
    pub fn shipped(constant: Constant) -> CartMmo {
        let (delta, min, max) = match constant {
            Constant::Gravity => (0.98, 0.98, 39.2),
            Constant::Masscart => (0.1, 0.1, 4.0),
            Constant::Masspole => (0.01, 0.01, 0.4),
            Constant::Length => (0.05, 0.05, 7.0),
            Constant::ForceMag => (1.0, 1.0, 40.0),
            Constant::Friction => (0.05, 0.0, 2.0),
        };
        CartMmo {
            id: constant.name().to_string(),
            constant,
            delta,
            min,
            max,
        }
    }

    /// The six shipped MMOs in the file's order.
    pub fn shipped_set() -> Vec<CartMmo> {
        Constant::ALL.into_iter().map(CartMmo::shipped).collect()
    }
}

/// How the search runs.
#[derive(Debug, Clone, PartialEq)]
pub struct RepairOptions {
    /// Inconsistency below which a model is consistent (the detection threshold T).
    pub threshold: f64,
    /// Most candidate models evaluated, the current one included (≥ 1).
    pub budget: u32,
    /// Applications per move (each ≥ 1, e.g. `[1]` for the paper's single steps).
    pub multipliers: Vec<u32>,
}

impl Default for RepairOptions {
    /// Threshold 1e-3 (medium), 3 000 candidates, multipliers 1, 2, 4, 8, 16, 32.
    fn default() -> Self {
        RepairOptions {
            threshold: 1e-3,
            budget: 3_000,
            multipliers: vec![1, 2, 4, 8, 16, 32],
        }
    }
}

/// What a repair found.
#[derive(Debug, Clone, PartialEq)]
pub struct Repair {
    /// The best model found (the current model if nothing was better).
    pub model: Physics,
    /// Its inconsistency on the episode.
    pub inconsistency: f64,
    /// The current model's inconsistency on the episode.
    pub before: f64,
    /// Net applications per MMO, in the order of the MMOs given.
    pub applications: Vec<i64>,
    /// The applications as text: `"length +30; gravity -1"` means 30 applications of
    /// +delta of the MMO `length` and one of −delta of `gravity` (net counts, MMOs in the
    /// order given, MMOs not applied left out; `""` if none).
    pub mmos: String,
    /// Candidate models evaluated, the current one included.
    pub candidates: u32,
}

impl Repair {
    /// The acceptance rule: the found model replaces the current one only if it is
    /// strictly more consistent with the episode.
    pub fn improves(&self) -> bool {
        self.inconsistency < self.before
    }

    /// Whether the found model is below `threshold`.
    pub fn consistent(&self, threshold: f64) -> bool {
        self.inconsistency < threshold
    }
}

/// Why a repair could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RepairError {
    /// An MMO cannot be applied.
    #[error("MMO `{id}`: {why}")]
    Mmo {
        /// The MMO.
        id: String,
        /// What is wrong.
        why: String,
    },
    /// The options are out of range.
    #[error("repair options: {0}")]
    Options(String),
    /// The episode's data do not fit the measure.
    #[error(transparent)]
    Expect(#[from] ExpectError),
}

/// The order of nodes (the paper's repair heuristic: "1) repairs that are more
/// consistent with observations, 2) repairs that focus on significantly updating a single
/// model aspect over complex explanations"): inconsistency at 30 significant bits (the low
/// 22 mantissa bits cleared, ≈ 9 decimal digits), then fewer MMOs used, then fewer
/// applications, then evaluation order. The coarse comparison makes models the data cannot
/// tell apart tie: CartPole's dynamics are exactly invariant under scaling masscart,
/// masspole, force_mag and friction together, so `force_mag -5` and
/// `masscart +8; masspole +8; force_mag -1` fit any episode equally well.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct Key {
    score: u64,
    aspects: usize,
    applications: u64,
    seq: u32,
}

impl Key {
    fn new(score: f64, counts: &[i64], seq: u32) -> Key {
        // Non-negative doubles order as their bits; NaN is mapped to +∞ by the caller.
        let bits = score.max(0.0).to_bits() & !((1u64 << 22) - 1);
        Key {
            score: bits,
            aspects: counts.iter().filter(|&&k| k != 0).count(),
            applications: counts.iter().map(|k| k.unsigned_abs()).sum(),
            seq,
        }
    }
}

/// An open node: its key and its applications.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Open {
    key: Key,
    counts: Vec<i64>,
}

impl Ord for Open {
    /// Reversed, so the max-heap pops the lowest key.
    fn cmp(&self, other: &Self) -> Ordering {
        other.key.cmp(&self.key)
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// A node evaluated: its key, inconsistency and model.
#[derive(Debug, Clone, Copy)]
struct Evaluated {
    key: Key,
    score: f64,
    model: Physics,
}

/// The state of one repair: every node evaluated, the count, the budget.
struct Search<'a> {
    current: &'a Physics,
    mmos: &'a [CartMmo],
    opts: &'a RepairOptions,
    score: &'a dyn Fn(&Physics) -> Result<f64, ExpectError>,
    seen: BTreeMap<Vec<i64>, Evaluated>,
    candidates: u32,
}

/// The budget ran out.
struct Exhausted;

impl Search<'_> {
    /// Evaluate `counts` if it is new and within bounds.
    fn evaluate(&mut self, counts: &[i64]) -> Result<Option<Key>, Result<Exhausted, ExpectError>> {
        if self.seen.contains_key(counts) {
            return Ok(None);
        }
        let Some(model) = model_of(self.current, self.mmos, counts) else {
            return Ok(None);
        };
        if self.candidates >= self.opts.budget {
            return Err(Ok(Exhausted));
        }
        let score = (self.score)(&model).map_err(Err)?;
        self.candidates += 1;
        let key = Key::new(score, counts, self.candidates);
        self.seen
            .insert(counts.to_vec(), Evaluated { key, score, model });
        Ok(Some(key))
    }

    /// Best-first from `open`, moving only the MMOs `moves`, until the best node of this
    /// run is popped again with nothing better found (a local minimum), and also below the
    /// threshold if `consistent` is asked; or the open list empties.
    fn best_first(
        &mut self,
        mut open: BinaryHeap<Open>,
        moves: &[usize],
        consistent: bool,
    ) -> Result<(), Result<Exhausted, ExpectError>> {
        let Some(first) = open.peek() else {
            return Ok(());
        };
        let mut best = first.key;
        while let Some(node) = open.pop() {
            for &i in moves {
                for sign in [1i64, -1] {
                    for &m in &self.opts.multipliers {
                        let mut counts = node.counts.clone();
                        counts[i] += sign * i64::from(m);
                        if let Some(key) = self.evaluate(&counts)? {
                            best = best.min(key);
                            open.push(Open { key, counts });
                        }
                    }
                }
            }
            let below = self.seen[&node.counts].score < self.opts.threshold;
            if best == node.key && (below || !consistent) {
                break;
            }
        }
        Ok(())
    }
}

/// The golden ratio's conjugate, (√5 − 1) / 2: the interior points of a golden-section
/// search sit at this fraction of the interval from either end.
const GOLDEN: f64 = 0.618_033_988_749_894_9;

/// The golden-section search of a line stops when its interval is narrower than this
/// many steps (each iteration narrows it by [`GOLDEN`]: 16 iterations over two steps, 18
/// evaluations with the first two).
const LINE_TOLERANCE: f64 = 1e-3;

impl Search<'_> {
    /// The score of a model off the MMOs' grid (`counts` real-valued), counted against the
    /// budget but not kept as a node; out of bounds is +∞.
    fn evaluate_off_grid(&mut self, counts: &[f64]) -> Result<f64, Result<Exhausted, ExpectError>> {
        let Some(model) = model_at(self.current, self.mmos, |i| counts[i]) else {
            return Ok(f64::INFINITY);
        };
        if self.candidates >= self.opts.budget {
            return Err(Ok(Exhausted));
        }
        self.candidates += 1;
        (self.score)(&model).map_err(Err)
    }

    /// The least score along MMO `i`'s line within one smallest step of its grid point
    /// `at` (which must be evaluated), off the grid: a golden-section search over the
    /// real-valued count of MMO `i` in `[at − s, at + s]`, `s` the smallest multiplier,
    /// to [`LINE_TOLERANCE`] steps. The score grows like |value − best value| along a
    /// constant the episode's change is in (a V, unimodal), so this is what that constant
    /// would reach between grid points; along a constant that only nearly mimics the
    /// change, it stays above the threshold.
    fn line_floor(&mut self, at: &[i64], i: usize) -> Result<f64, Result<Exhausted, ExpectError>> {
        let s = f64::from(self.opts.multipliers.iter().copied().min().unwrap_or(1));
        let mut best = self.seen[at].score;
        let base: Vec<f64> = at.iter().map(|&k| k as f64).collect();
        let (mut lo, mut hi) = (base[i] - s, base[i] + s);
        let eval = |search: &mut Self, x: f64| {
            let mut c = base.clone();
            c[i] = x;
            search.evaluate_off_grid(&c)
        };
        let (mut a, mut b) = (hi - GOLDEN * (hi - lo), lo + GOLDEN * (hi - lo));
        let (mut fa, mut fb) = (eval(self, a)?, eval(self, b)?);
        while hi - lo > LINE_TOLERANCE * s {
            if fa <= fb {
                (hi, b, fb) = (b, a, fa);
                a = hi - GOLDEN * (hi - lo);
                fa = eval(self, a)?;
            } else {
                (lo, a, fa) = (a, b, fb);
                b = lo + GOLDEN * (hi - lo);
                fb = eval(self, b)?;
            }
            best = best.min(fa).min(fb);
        }
        Ok(best.min(fa).min(fb))
    }

    /// The best grid node on MMO `i`'s line (the current model changed by MMO `i` alone,
    /// the current model included).
    fn best_on_line(&self, i: usize) -> Option<(&Vec<i64>, &Evaluated)> {
        self.seen
            .iter()
            .filter(|(c, _)| c.iter().enumerate().all(|(j, &k)| j == i || k == 0))
            .min_by_key(|(_, e)| e.key)
    }
}

fn check(mmos: &[CartMmo], opts: &RepairOptions) -> Result<(), RepairError> {
    for m in mmos {
        let why = if !(m.delta.is_finite() && m.delta > 0.0) {
            Some(format!("delta {} must be a finite number > 0", m.delta))
        } else if !(m.min.is_finite() && m.max.is_finite() && m.min <= m.max) {
            Some(format!(
                "bounds [{}, {}] must be finite with min ≤ max",
                m.min, m.max
            ))
        } else {
            None
        };
        if let Some(why) = why {
            return Err(RepairError::Mmo {
                id: m.id.clone(),
                why,
            });
        }
    }
    if opts.budget == 0 {
        return Err(RepairError::Options("budget must be ≥ 1 candidate".into()));
    }
    if opts.multipliers.is_empty() || opts.multipliers.contains(&0) {
        return Err(RepairError::Options(
            "multipliers must be a non-empty list of counts ≥ 1".into(),
        ));
    }
    Ok(())
}

/// The model of `counts` applications over `current`, or `None` if a value leaves an
/// MMO's bounds.
fn model_of(current: &Physics, mmos: &[CartMmo], counts: &[i64]) -> Option<Physics> {
    model_at(current, mmos, |i| counts[i] as f64)
}

/// [`model_of`] with real-valued applications (a model between the MMOs' grid points):
/// `count(i)` is MMO `i`'s.
fn model_at(current: &Physics, mmos: &[CartMmo], count: impl Fn(usize) -> f64) -> Option<Physics> {
    let mut p = *current;
    for c in Constant::ALL {
        let mut v = c.get(current);
        let mut touched = false;
        for (i, m) in mmos.iter().enumerate() {
            let k = count(i);
            if m.constant == c && k != 0.0 {
                v += k * m.delta;
                touched = true;
            }
        }
        if touched {
            for m in mmos.iter().filter(|m| m.constant == c) {
                if v < m.min || v > m.max {
                    return None;
                }
            }
            c.set(&mut p, v);
        }
    }
    Some(p)
}

/// The applications as text (see [`Repair::mmos`]).
pub fn describe(mmos: &[CartMmo], counts: &[i64]) -> String {
    mmos.iter()
        .zip(counts)
        .filter(|(_, &k)| k != 0)
        .map(|(m, &k)| format!("{} {:+}", m.id, k))
        .collect::<Vec<_>>()
        .join("; ")
}

/// Algorithm 1 over `mmos`, from `current`, on one episode (`observations[t]` before the
/// command `pushes[t]`, as [`Measure::inconsistency`] takes them).
pub fn repair(
    current: &Physics,
    tau: f64,
    measure: &Measure,
    observations: &[Observation],
    pushes: &[Action],
    mmos: &[CartMmo],
    opts: &RepairOptions,
) -> Result<Repair, RepairError> {
    repair_on(current, tau, measure, &[(observations, pushes)], mmos, opts)
}

/// Algorithm 1 on several episodes at once (each `(observations, pushes)` as [`repair`]
/// takes one): a model's inconsistency is the mean of its inconsistencies on the
/// episodes, so noise that is independent per episode averages down while a persistent
/// change does not.
pub fn repair_on(
    current: &Physics,
    tau: f64,
    measure: &Measure,
    episodes: &[(&[Observation], &[Action])],
    mmos: &[CartMmo],
    opts: &RepairOptions,
) -> Result<Repair, RepairError> {
    let score = |p: &Physics| measure.mean_inconsistency(p, tau, episodes);
    repair_by(current, &score, mmos, opts)
}

/// Algorithm 1 with any inconsistency `score` of a model on the data (lower is more
/// consistent; `opts.threshold` is its consistency threshold); a NaN score counts as +∞.
pub fn repair_by(
    current: &Physics,
    score: &dyn Fn(&Physics) -> Result<f64, ExpectError>,
    mmos: &[CartMmo],
    opts: &RepairOptions,
) -> Result<Repair, RepairError> {
    check(mmos, opts)?;
    let score = |p: &Physics| -> Result<f64, ExpectError> {
        let c = score(p)?;
        // A model whose simulation blows up is as inconsistent as can be.
        Ok(if c.is_nan() { f64::INFINITY } else { c })
    };
    let before = score(current)?;
    let root = vec![0i64; mmos.len()];
    let mut search = Search {
        current,
        mmos,
        opts,
        score: &score,
        seen: BTreeMap::new(),
        candidates: 1,
    };
    let root_key = Key::new(before, &root, 0);
    search.seen.insert(
        root.clone(),
        Evaluated {
            key: root_key,
            score: before,
            model: *current,
        },
    );
    let mut chosen: Option<Vec<i64>> = None;
    let outcome = (|| {
        // Phase 1, one aspect at a time: each MMO's line to its local minimum.
        for i in 0..mmos.len() {
            let open = BinaryHeap::from([Open {
                key: root_key,
                counts: root.clone(),
            }]);
            search.best_first(open, &[i], false)?;
        }
        if search.seen.values().any(|e| e.score < opts.threshold) {
            return Ok(());
        }
        // No grid model is consistent. Which single aspect explains the episode: the line
        // whose score, off the grid, gets lowest; its best grid point is the repair if
        // that floor is below the threshold. Comparing the lines off the grid keeps a
        // constant that only nearly mimics the change (a cart mass for a push force) from
        // winning by the luck of where its grid points fall; the current model (no
        // aspect) wins ties.
        let mut explained: Option<(Key, Vec<i64>)> = None;
        for i in 0..mmos.len() {
            let Some((at, _)) = search.best_on_line(i) else {
                continue;
            };
            let at = at.clone();
            let floor = search.line_floor(&at, i)?;
            let key = Key::new(floor, &at, i as u32);
            if floor < opts.threshold && explained.as_ref().is_none_or(|(k, _)| key < *k) {
                explained = Some((key, at));
            }
        }
        if let Some((_, at)) = explained {
            chosen = Some(at);
            return Ok(());
        }
        // Phase 2, combinations: from everything evaluated, every MMO.
        let open = search
            .seen
            .iter()
            .map(|(counts, e)| Open {
                key: e.key,
                counts: counts.clone(),
            })
            .collect();
        let all: Vec<usize> = (0..mmos.len()).collect();
        search.best_first(open, &all, true)
    })();
    if let Err(Err(e)) = outcome {
        return Err(e.into());
    }
    let (applications, best) = match chosen {
        Some(c) => {
            let e = search.seen[&c];
            (c, e)
        }
        None => search
            .seen
            .iter()
            .min_by_key(|(_, e)| e.key)
            .map(|(c, e)| (c.clone(), *e))
            .unwrap_or((root, search.seen[&vec![0i64; mmos.len()]])),
    };
    let (inconsistency, model, candidates) = (best.score, best.model, search.candidates);
    Ok(Repair {
        model,
        inconsistency,
        before,
        mmos: describe(mmos, &applications),
        applications,
        candidates,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domains::cartpole::control::{ControlOptions, Controller};
    use crate::domains::cartpole::env::{CartPole, Change, Environment, Novelty};
    use crate::domains::cartpole::preset::Preset;
    use crate::world::preset::Fidelity;

    /// One medium episode under `novelty`, planned with gymnasium's constants.
    fn episode(novelty: &Novelty, seed: u64) -> (Vec<Observation>, Vec<Action>) {
        let mut env = CartPole::new(Preset::shipped(Fidelity::Medium).unwrap());
        let mut c = Controller::new(Physics::GYMNASIUM, 0.02, ControlOptions::default()).unwrap();
        let mut obs = vec![env.reset(seed, novelty).unwrap()];
        let mut pushes = Vec::new();
        loop {
            let a = c.act(obs.last().unwrap()).unwrap();
            let st = env.step(a).unwrap();
            pushes.push(a);
            obs.push(st.observation);
            if st.done {
                return (obs, pushes);
            }
        }
    }

    const MEASURE: Measure = Measure {
        delay: 0,
        window: 5,
        gamma: 0.9,
        scale: [1.0; 4],
    };

    fn run(novelty: &Novelty, opts: &RepairOptions) -> Repair {
        let (obs, pushes) = episode(novelty, 3);
        let mmos = CartMmo::shipped_set();
        repair(
            &Physics::GYMNASIUM,
            0.02,
            &MEASURE,
            &obs,
            &pushes,
            &mmos,
            opts,
        )
        .unwrap()
    }

    #[test]
    fn the_sailon_pole_length_level_is_found_by_the_mmo_search() {
        // Length ×14 (0.5 → 7 m): 130 applications of `length`.
        let n = Novelty::none().with(Constant::Length, Change::Scale(14.0));
        let geometric = run(&n, &RepairOptions::default());
        assert_eq!(geometric.mmos, "length +130");
        assert!((geometric.model.length - 7.0).abs() < 1e-9, "{geometric:?}");
        assert!(geometric.consistent(1e-3) && geometric.improves());
        assert!(geometric.candidates < 400, "{}", geometric.candidates);
        // The paper's single steps get there too, at a higher count within the budget.
        let single = run(
            &n,
            &RepairOptions {
                multipliers: vec![1],
                ..RepairOptions::default()
            },
        );
        assert_eq!(single.mmos, "length +130");
        assert!(single.candidates > geometric.candidates);
        assert!(single.candidates <= 3_000, "{}", single.candidates);
    }

    #[test]
    fn equally_consistent_repairs_go_to_the_single_aspect() {
        // Halving the push is exactly doubling both masses; the repair names the push.
        let n = Novelty::none().with(Constant::ForceMag, Change::Scale(0.5));
        let r = run(&n, &RepairOptions::default());
        assert_eq!(r.mmos, "force_mag -5");
        assert_eq!(r.applications, vec![0, 0, 0, 0, -5, 0]);
        assert!(r.inconsistency < 1e-4 && r.before > 0.5, "{r:?}");
    }

    #[test]
    fn a_change_between_grid_points_is_repaired_in_its_own_constant() {
        // ×0.63 lies between grid points of every constant, so no grid model is below T;
        // the masses and the push nearly stand in for each other (the old search repaired
        // a drawn push ×0.53 as `masscart +9; masspole +9`, the ratio on a finer grid).
        for (c, mmos) in [
            (Constant::ForceMag, "force_mag -4"),
            (Constant::Masscart, "masscart -4"),
            (Constant::Masspole, "masspole -4"),
        ] {
            let n = Novelty::none().with(c, Change::Scale(0.63));
            let r = run(&n, &RepairOptions::default());
            assert_eq!(r.mmos, mmos, "{c:?}: {r:?}");
            assert!(!r.consistent(1e-3) && r.improves(), "{c:?}: {r:?}");
            assert!(r.inconsistency < r.before / 4.0, "{c:?}: {r:?}");
        }
    }

    #[test]
    fn a_model_as_close_as_the_grid_allows_is_not_repaired_again() {
        // Push ×0.63 = 6.3 N against a model at the nearest grid point, 6 N: the push's
        // line has its vertex between 6 and 7 N, below T, so there is nothing to repair.
        let n = Novelty::none().with(Constant::ForceMag, Change::Scale(0.63));
        let (obs, pushes) = episode(&n, 3);
        let model = Physics {
            force_mag: 6.0,
            ..Physics::GYMNASIUM
        };
        let opts = RepairOptions::default();
        let r = repair(
            &model,
            0.02,
            &MEASURE,
            &obs,
            &pushes,
            &CartMmo::shipped_set(),
            &opts,
        )
        .unwrap();
        assert_eq!((r.mmos.as_str(), r.model), ("", model), "{r:?}");
        assert!(r.before > opts.threshold && !r.improves(), "{r:?}");
    }

    #[test]
    fn the_budget_bounds_the_search_and_bad_mmos_are_errors() {
        let n = Novelty::none().with(Constant::Gravity, Change::Scale(2.0));
        let one = run(
            &n,
            &RepairOptions {
                budget: 1,
                ..RepairOptions::default()
            },
        );
        assert_eq!((one.candidates, one.mmos.as_str()), (1, ""));
        assert!(!one.improves());
        let few = run(
            &n,
            &RepairOptions {
                budget: 20,
                ..RepairOptions::default()
            },
        );
        assert_eq!(few.candidates, 20);
        let (obs, pushes) = episode(&Novelty::none(), 1);
        let mut bad = CartMmo::shipped(Constant::Length);
        bad.delta = 0.0;
        let e = repair(
            &Physics::GYMNASIUM,
            0.02,
            &MEASURE,
            &obs,
            &pushes,
            &[bad],
            &RepairOptions::default(),
        )
        .unwrap_err();
        assert!(e.to_string().contains("MMO `length`"), "{e}");
        assert_eq!(
            describe(&CartMmo::shipped_set(), &[0, 0, 0, 30, 0, -1]),
            "length +30; friction -1"
        );
    }
}
