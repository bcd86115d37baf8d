//! The inconsistency score C (PAPER.tex, eq. (C)): how far what the agent observed is from
//! what its model predicted. Terminal-state variant (the paper's, for the military domain)
//! over the components of SIMULATION.md §6, and the discounted-trajectory variant.
//!
//! Invariants: pure functions of an observed and an expected summary; weights come from the
//! experiment file; the weak-fault location threshold τ_xy is learned only from battles the
//! agent itself judged consistent (it never learns which battles were pre-novelty).

use crate::world::settings::{MovementThreshold, Weights};
use crate::world::Cell;

/// The terminal state of a battle as compared by the checker (observed or expected).
#[derive(Debug, Clone, PartialEq)]
pub struct TerminalSummary {
    /// Per aircraft, in a fixed order: destroyed, and final cell (the loss cell for a wreck).
    pub aircraft: Vec<(bool, Cell)>,
    /// Per surveyed enemy, in a fixed order: remaining HP (0 when destroyed).
    pub enemy_hp: Vec<f64>,
    /// Protected entities destroyed (the news report's count).
    pub protected_destroyed: f64,
    /// Per known neutral: destroyed.
    pub neutrals_destroyed: Vec<bool>,
    /// Observed summaries: per surveyed enemy (the order of `enemy_hp`), the weapon
    /// releases seen at it; empty for expected summaries.
    pub releases: Vec<f64>,
}

impl TerminalSummary {
    /// This observation read against another model's hit points (a repair candidate's):
    /// each enemy not destroyed has `max(1, HP_model − releases at it)` left under `m`, as
    /// the checker reads BDA (SIMULATION.md §6). So a candidate with one more HP does not
    /// explain a target that no weapon reached (a failed or never flown release): its
    /// expected remaining HP is one less than what it reads. Unchanged without releases.
    pub fn read_with(&self, m: &super::model::Model) -> TerminalSummary {
        let mut out = self.clone();
        if self.releases.len() == self.enemy_hp.len() {
            for ((hp, e), r) in out.enemy_hp.iter_mut().zip(&m.enemies).zip(&self.releases) {
                if *hp > 0.0 {
                    *hp = observed_hp(false, e.hp, *r);
                }
            }
        }
        out
    }
}

/// The components of one score, for records and reports.
#[derive(Debug, Clone, PartialEq)]
pub struct Breakdown {
    /// Aircraft whose destroyed status differs.
    pub aircraft_status: f64,
    /// The movement fault (0 or 1).
    pub aircraft_location: f64,
    /// Summed |HP difference| over enemies.
    pub enemy_status: f64,
    /// |news difference|.
    pub news_report: f64,
    /// Neutrals whose status differs.
    pub neutral_status: f64,
    /// The largest location difference, cells.
    pub max_dxy: f64,
    /// The weighted score C.
    pub score: f64,
}

/// The observed remaining HP of an enemy, as the checker reads BDA (SIMULATION.md §6):
/// 0 if destroyed, else max(1, HP_model − releases at it).
pub fn observed_hp(destroyed: bool, hp_model: f64, releases: f64) -> f64 {
    if destroyed {
        0.0
    } else {
        (hp_model - releases).max(1.0)
    }
}

/// The terminal-state inconsistency `C = Σ w·|obs − exp|` with the weak-fault location check
/// against `tau_xy` (cells).
///
/// Aircraft are matched to the model's aircraft by the assignment with the lowest score
/// (all permutations up to six aircraft, identity first on ties): the model cannot know
/// which of two aircraft in formation an engager picks (uniformly, SIMULATION.md §3.1), so
/// "A2 lost where the model lost A1" is the same prediction, not two errors.
pub fn terminal_score(
    obs: &TerminalSummary,
    exp: &TerminalSummary,
    w: &Weights,
    tau_xy: f64,
) -> Breakdown {
    let n = obs.aircraft.len().min(exp.aircraft.len());
    let mut best: Option<Breakdown> = None;
    let mut order: Vec<usize> = (0..n).collect();
    loop {
        let b = score_with(obs, exp, &order, w, tau_xy);
        if best.as_ref().is_none_or(|x| b.score < x.score) {
            best = Some(b);
        }
        if n > 6 || !next_permutation(&mut order) {
            break;
        }
    }
    best.unwrap_or_else(|| score_with(obs, exp, &[], w, tau_xy))
}

/// Advances to the next lexicographic permutation; false after the last.
fn next_permutation(v: &mut [usize]) -> bool {
    let Some(i) = (1..v.len()).rev().find(|&i| v[i - 1] < v[i]) else {
        return false;
    };
    let Some(j) = (i..v.len()).rev().find(|&j| v[j] > v[i - 1]) else {
        return false;
    };
    v.swap(i - 1, j);
    v[i..].reverse();
    true
}

fn score_with(
    obs: &TerminalSummary,
    exp: &TerminalSummary,
    order: &[usize],
    w: &Weights,
    tau_xy: f64,
) -> Breakdown {
    let pairs = || {
        order
            .iter()
            .enumerate()
            .map(|(e, &o)| (&obs.aircraft[o], &exp.aircraft[e]))
    };
    let aircraft_status = pairs().filter(|(o, e)| o.0 != e.0).count() as f64;
    let max_dxy = pairs().map(|(o, e)| o.1.dist(e.1)).fold(0.0, f64::max);
    let aircraft_location = if max_dxy > tau_xy { 1.0 } else { 0.0 };
    let enemy_status = obs
        .enemy_hp
        .iter()
        .zip(&exp.enemy_hp)
        .map(|(o, e)| (o - e).abs())
        .sum::<f64>();
    let news_report = (obs.protected_destroyed - exp.protected_destroyed).abs();
    let neutral_status = obs
        .neutrals_destroyed
        .iter()
        .zip(&exp.neutrals_destroyed)
        .filter(|(o, e)| o != e)
        .count() as f64;
    let score = w.aircraft_status * aircraft_status
        + w.aircraft_location * aircraft_location
        + w.enemy_status * enemy_status
        + w.news_report * news_report
        + w.neutral_status * neutral_status;
    Breakdown {
        aircraft_status,
        aircraft_location,
        enemy_status,
        news_report,
        neutral_status,
        max_dxy,
        score,
    }
}

/// The discounted-trajectory variant: `C = Σ_i γ^i · e_i` over matched steps, where `e_i` is
/// the per-step distance (summed over aircraft) between observed and expected cells.
pub fn trajectory_score(observed: &[Vec<Cell>], expected: &[Vec<Cell>], gamma: f64) -> f64 {
    let mut score = 0.0;
    let mut discount = 1.0;
    let steps = observed.len().max(expected.len());
    for i in 0..steps {
        let o = observed.get(i).or(observed.last());
        let e = expected.get(i).or(expected.last());
        if let (Some(o), Some(e)) = (o, e) {
            let err: f64 = o.iter().zip(e).map(|(a, b)| a.dist(*b)).sum();
            score += discount * err;
        }
        discount *= gamma;
    }
    score
}

/// Learns τ_xy = max(min, largest Δxy seen in consistent battles + margin).
#[derive(Debug, Clone, PartialEq)]
pub struct LocationThreshold {
    setting: MovementThreshold,
    largest: f64,
}

impl LocationThreshold {
    /// A threshold with nothing learned yet (τ_xy = max(min, margin)).
    pub fn new(setting: MovementThreshold) -> Self {
        LocationThreshold {
            setting,
            largest: 0.0,
        }
    }

    /// The current τ_xy, cells.
    pub fn tau(&self) -> f64 {
        self.setting.min.max(self.largest + self.setting.margin)
    }

    /// Records the Δxy of a battle the agent judged consistent.
    pub fn learn(&mut self, dxy: f64) {
        if dxy.is_finite() {
            self.largest = self.largest.max(dxy);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn home() -> Cell {
        Cell { x: 1, y: 1 }
    }

    fn nominal() -> TerminalSummary {
        TerminalSummary {
            aircraft: vec![(false, home()), (false, home())],
            enemy_hp: vec![0.0, 1.0],
            protected_destroyed: 0.0,
            neutrals_destroyed: vec![false, false],
            releases: Vec::new(),
        }
    }

    // Table 1's magnitudes (SIMULATION.md §6): a loss = 10 + 10, a displaced aircraft 10,
    // an extra HP or a protected entity 1.

    #[test]
    fn consistent_battle_scores_zero() {
        let b = terminal_score(&nominal(), &nominal(), &Weights::default(), 1.0);
        assert_eq!(b.score, 0.0);
    }

    #[test]
    fn a_loss_scores_twenty() {
        let mut obs = nominal();
        obs.aircraft[1] = (true, Cell { x: 8, y: 8 });
        assert_eq!(
            terminal_score(&obs, &nominal(), &Weights::default(), 1.0).score,
            20.0
        );
    }

    #[test]
    fn a_displaced_aircraft_scores_ten_and_small_drift_nothing() {
        let mut obs = nominal();
        obs.aircraft[0].1 = Cell { x: 6, y: 5 };
        assert_eq!(
            terminal_score(&obs, &nominal(), &Weights::default(), 1.0).score,
            10.0
        );
        obs.aircraft[0].1 = Cell { x: 2, y: 1 };
        assert_eq!(
            terminal_score(&obs, &nominal(), &Weights::default(), 1.0).score,
            0.0
        );
    }

    #[test]
    fn hardening_and_news_score_one_each() {
        let mut obs = nominal();
        obs.enemy_hp[0] = observed_hp(false, 1.0, 1.0);
        assert_eq!(obs.enemy_hp[0], 1.0);
        assert_eq!(
            terminal_score(&obs, &nominal(), &Weights::default(), 1.0).score,
            1.0
        );
        let mut obs = nominal();
        obs.protected_destroyed = 1.0;
        assert_eq!(
            terminal_score(&obs, &nominal(), &Weights::default(), 1.0).score,
            1.0
        );
    }

    #[test]
    fn interchangeable_aircraft_are_matched() {
        let mut obs = nominal();
        obs.aircraft[1] = (true, Cell { x: 7, y: 7 });
        let mut exp = nominal();
        exp.aircraft[0] = (true, Cell { x: 7, y: 7 });
        assert_eq!(
            terminal_score(&obs, &exp, &Weights::default(), 1.0).score,
            0.0
        );
        let mut v = vec![0, 1, 2];
        let mut n = 1;
        while next_permutation(&mut v) {
            n += 1;
        }
        assert_eq!(n, 6);
    }

    #[test]
    fn threshold_learns_only_upward_with_margin() {
        let mut t = LocationThreshold::new(MovementThreshold {
            min: 1.0,
            margin: 0.5,
        });
        assert_eq!(t.tau(), 1.0);
        t.learn(0.0);
        assert_eq!(t.tau(), 1.0);
        t.learn(0.8);
        assert!((t.tau() - 1.3).abs() < 1e-12);
        t.learn(0.2);
        assert!((t.tau() - 1.3).abs() < 1e-12);
    }

    #[test]
    fn trajectory_score_discounts_later_steps() {
        let a = vec![vec![Cell { x: 0, y: 0 }], vec![Cell { x: 1, y: 0 }]];
        let b = vec![vec![Cell { x: 0, y: 0 }], vec![Cell { x: 0, y: 0 }]];
        assert!((trajectory_score(&a, &b, 0.9) - 0.9).abs() < 1e-12);
        assert_eq!(trajectory_score(&a, &a, 0.9), 0.0);
    }
}
