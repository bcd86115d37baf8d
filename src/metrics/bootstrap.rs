//! The campaign-cluster bootstrap of METRICS.md §2c: battles of one campaign are not
//! independent samples, so an interval for a rate pooled over battles resamples whole
//! campaigns.
//!
//! The procedure (docs/metrics.md says the same, for readers who recompute a cell):
//! 1. The resampling unit is a column: one fidelity × one novelty, its campaigns listed in
//!    trial order (baseline and HYDRA share the list, so a paired difference resamples
//!    both agents' campaigns of the same trials together).
//! 2. The generator is [`crate::rng::bootstrap_rng`]`(experiment seed, "<fidelity>/<novelty>")`.
//!    Each of the B = [`RESAMPLES`] resamples draws n campaign positions with replacement,
//!    each by `uniform_int(0, n − 1)`, i.e. ⌊U·n⌋ with U = (next_u64 ≫ 11)·2⁻⁵³.
//! 3. A statistic (pooled Σk / Σn, a mean over the campaigns where a value exists, a paired
//!    difference, a median) is computed on each resample; resamples where it is undefined
//!    (Σn = 0, no value) are dropped.
//! 4. The interval is the percentile interval of the B′ remaining values sorted ascending:
//!    the ⌈0.025·B′⌉-th and the ⌈0.975·B′⌉-th (1-based order statistics).
//!
//! Invariants: a pure function of (seed, label, n, the statistic's inputs), so reports are
//! byte-identical across runs and machines; the draws of one column never depend on which
//! other columns or statistics a report computes.

use super::Rate;
use crate::rng::bootstrap_rng;

/// B, the number of resamples (METRICS.md §2c).
pub const RESAMPLES: usize = 2000;

/// B resamples of the campaign positions 0..n of one column.
#[derive(Debug, Clone)]
pub struct Resamples {
    n: usize,
    /// B·n positions, resample by resample.
    draws: Vec<u32>,
}

impl Resamples {
    /// [`RESAMPLES`] resamples of `n` campaigns for the unit `label` under `seed`.
    pub fn new(seed: u64, label: &str, n: usize) -> Self {
        Self::with_count(seed, label, n, RESAMPLES)
    }

    /// `b` resamples (tests and benchmarks; reports use [`Resamples::new`]).
    fn with_count(seed: u64, label: &str, n: usize, b: usize) -> Self {
        let mut rng = bootstrap_rng(seed, label);
        let top = u32::try_from(n.saturating_sub(1)).unwrap_or(u32::MAX);
        let draws = if n == 0 {
            Vec::new()
        } else {
            (0..b * n).map(|_| rng.uniform_int(0, top)).collect()
        };
        Resamples { n, draws }
    }

    fn each(&self) -> impl Iterator<Item = &[u32]> {
        self.draws.chunks(self.n.max(1))
    }

    /// The percentile interval of `stat` over the resamples (`None` when it is undefined
    /// in every resample, or there is no campaign).
    pub fn interval(&self, stat: impl Fn(&[u32]) -> Option<f64>) -> Option<(f64, f64)> {
        percentile_interval(self.each().filter_map(stat).collect())
    }

    /// The interval, in percent, of the pooled rate Σk / Σn; `parts[i]` is campaign i's
    /// (k, n).
    pub fn pooled(&self, parts: &[Rate]) -> Option<(f64, f64)> {
        debug_assert_eq!(parts.len(), self.n);
        self.interval(|draw| pooled_percent(parts, draw))
    }

    /// The interval of the mean over the resampled campaigns that have a value.
    pub fn mean(&self, values: &[Option<f64>]) -> Option<(f64, f64)> {
        debug_assert_eq!(values.len(), self.n);
        self.interval(|draw| {
            let (mut sum, mut count) = (0.0, 0u32);
            for &i in draw {
                if let Some(v) = values[i as usize] {
                    sum += v;
                    count += 1;
                }
            }
            (count > 0).then(|| sum / f64::from(count))
        })
    }

    /// The interval, in percentage points, of the paired difference Σk_a/Σn_a − Σk_b/Σn_b,
    /// `a` and `b` resampled by the same campaign positions (the same trials).
    pub fn paired_difference(&self, a: &[Rate], b: &[Rate]) -> Option<(f64, f64)> {
        debug_assert!(a.len() == self.n && b.len() == self.n);
        self.interval(|draw| Some(pooled_percent(a, draw)? - pooled_percent(b, draw)?))
    }

    /// The interval of the lower median of the resampled campaigns' values (campaigns
    /// without a value are left out of each resample's median).
    pub fn lower_median(&self, values: &[Option<f64>]) -> Option<(f64, f64)> {
        debug_assert_eq!(values.len(), self.n);
        self.interval(|draw| {
            let mut v: Vec<f64> = draw.iter().filter_map(|&i| values[i as usize]).collect();
            v.sort_by(f64::total_cmp);
            (!v.is_empty()).then(|| v[(v.len() - 1) / 2])
        })
    }
}

/// 100 · Σk / Σn over the campaign positions `draw`, `None` when Σn = 0.
fn pooled_percent(parts: &[Rate], draw: &[u32]) -> Option<f64> {
    let (mut k, mut n) = (0u64, 0u64);
    for &i in draw {
        let r = parts[i as usize];
        k += r.k;
        n += r.n;
    }
    (n > 0).then(|| 100.0 * k as f64 / n as f64)
}

/// The 95 % percentile interval of `values`: the ⌈0.025·B′⌉-th and ⌈0.975·B′⌉-th smallest
/// (1-based); `None` for no values.
fn percentile_interval(mut values: Vec<f64>) -> Option<(f64, f64)> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let b = values.len();
    let at = |p: f64| {
        let rank = (p * b as f64).ceil() as usize;
        values[rank.clamp(1, b) - 1]
    };
    Some((at(0.025), at(0.975)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentile_ranks_are_the_documented_order_statistics() {
        let v: Vec<f64> = (1..=2000).map(f64::from).collect();
        // ⌈0.025·2000⌉ = 50, ⌈0.975·2000⌉ = 1950.
        assert_eq!(percentile_interval(v), Some((50.0, 1950.0)));
        assert_eq!(percentile_interval(vec![3.0]), Some((3.0, 3.0)));
        assert_eq!(percentile_interval(Vec::new()), None);
    }

    #[test]
    fn same_seed_and_label_give_the_same_draws_and_others_differ() {
        let a = Resamples::with_count(7, "high/sam_range", 30, 50);
        let b = Resamples::with_count(7, "high/sam_range", 30, 50);
        let c = Resamples::with_count(7, "medium/sam_range", 30, 50);
        let d = Resamples::with_count(8, "high/sam_range", 30, 50);
        assert_eq!(a.draws, b.draws);
        assert_ne!(a.draws, c.draws);
        assert_ne!(a.draws, d.draws);
        assert!(a.draws.iter().all(|&i| i < 30));
        assert_eq!(a.draws.len(), 30 * 50);
    }

    #[test]
    fn clustered_campaigns_widen_the_interval_beyond_pooled_battles() {
        // 40 campaigns of 20 battles: half all successes, half all failures. Battles are
        // perfectly correlated within a campaign, so the campaign bootstrap must be about
        // as wide as for 40 independent coin flips (±15 points), far wider than Wilson on
        // 800 battles (±3.5).
        let parts: Vec<Rate> = (0..40)
            .map(|i| Rate::new(if i % 2 == 0 { 20 } else { 0 }, 20))
            .collect();
        let r = Resamples::new(1, "x", 40);
        let (lo, hi) = r.pooled(&parts).expect("interval");
        assert!(lo < 38.0 && hi > 62.0, "{lo} {hi}");
        let (wlo, whi) = Rate::new(400, 800).wilson95().expect("n > 0");
        assert!(whi - wlo < 8.0 && hi - lo > 2.5 * (whi - wlo));
    }

    #[test]
    fn degenerate_rates_have_degenerate_intervals() {
        let zero: Vec<Rate> = (0..10).map(|_| Rate::new(0, 8)).collect();
        let r = Resamples::new(1, "x", 10);
        assert_eq!(r.pooled(&zero), Some((0.0, 0.0)));
        let empty: Vec<Rate> = (0..10).map(|_| Rate::new(0, 0)).collect();
        assert_eq!(r.pooled(&empty), None);
        assert_eq!(Resamples::new(1, "x", 0).pooled(&[]), None);
    }

    #[test]
    fn paired_difference_of_equal_outcomes_is_zero() {
        let a: Vec<Rate> = (0..12).map(|i| Rate::new(i % 5, 8)).collect();
        let r = Resamples::new(3, "x", 12);
        assert_eq!(r.paired_difference(&a, &a), Some((0.0, 0.0)));
        let better: Vec<Rate> = a.iter().map(|x| Rate::new(x.k + 2, 8)).collect();
        let (lo, hi) = r.paired_difference(&better, &a).expect("interval");
        assert!((lo - 25.0).abs() < 1e-9 && (hi - 25.0).abs() < 1e-9);
    }

    #[test]
    fn means_and_medians_skip_campaigns_without_a_value() {
        let v = vec![Some(1.0), None, Some(1.0), Some(1.0)];
        let r = Resamples::new(5, "x", 4);
        assert_eq!(r.mean(&v), Some((1.0, 1.0)));
        assert_eq!(r.lower_median(&v), Some((1.0, 1.0)));
        assert_eq!(r.mean(&[None, None, None, None]), None);
    }
}
