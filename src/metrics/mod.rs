//! Metrics over campaigns: the paper's table rows (battle- and campaign-level rates) and,
//! separately labelled, the SAIL-ON metrics M1, M2, M2.1, NRP, OPTI and APTI, following
//! ../shared/METRICS.md (definitions and its edge-case decision table).
//!
//! Invariants: pure functions of per-battle records (no I/O); every rate keeps its
//! numerator and denominator ([`Rate`]) and reports a 95 % Wilson interval; a campaign with
//! a failed or missing battle is never scored (no silent imputation of "not detected");
//! "not applicable" is `None` (printed "n/a" or "-"), never 0.

use serde::Serialize;

pub mod bootstrap;

/// One battle as the metrics see it (a projection of a battles.parquet row).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BattleRecord {
    /// Battle index within the campaign (0-based).
    pub battle: u32,
    /// The novelty is active in this battle (battle ≥ t_N).
    pub novelty_active: bool,
    /// The agent flagged novelty after this battle (C > T); per battle, not sticky.
    pub detected: bool,
    /// The target was destroyed.
    pub target_destroyed: bool,
    /// Every friendly aircraft survived.
    pub aircraft_survived: bool,
    /// A no-fire (protected) entity was destroyed.
    pub no_fire_entity_destroyed: bool,
    /// A CartPole episode's score (steps balanced / max steps); `None` on the battlefield.
    pub score: Option<f64>,
    /// The battle ran to its end (false: failed, its outcome unknown).
    pub ok: bool,
}

impl BattleRecord {
    /// Task performance p_b in [0, 1]: a CartPole episode's score; on the battlefield the
    /// mean of target destroyed and aircraft survived.
    pub fn performance(&self) -> f64 {
        match self.score {
            Some(s) => s,
            None => {
                (f64::from(u8::from(self.target_destroyed))
                    + f64::from(u8::from(self.aircraft_survived)))
                    / 2.0
            }
        }
    }
}

/// A count k of n with its percentage and Wilson interval.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Rate {
    /// Numerator.
    pub k: u64,
    /// Denominator.
    pub n: u64,
}

impl Rate {
    /// k of n.
    pub fn new(k: u64, n: u64) -> Self {
        Rate { k, n }
    }

    /// The percentage, or `None` when n = 0.
    pub fn percent(&self) -> Option<f64> {
        (self.n > 0).then(|| 100.0 * self.k as f64 / self.n as f64)
    }

    /// The 95 % Wilson score interval in percent, or `None` when n = 0.
    pub fn wilson95(&self) -> Option<(f64, f64)> {
        if self.n == 0 {
            return None;
        }
        let z = 1.959_963_984_540_054_f64;
        let n = self.n as f64;
        let p = self.k as f64 / n;
        let z2 = z * z;
        let denom = 1.0 + z2 / n;
        let centre = (p + z2 / (2.0 * n)) / denom;
        let half = z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denom;
        Some((
            100.0 * (centre - half).max(0.0),
            100.0 * (centre + half).min(1.0),
        ))
    }

    /// Adds another count.
    pub fn add(&mut self, o: Rate) {
        self.k += o.k;
        self.n += o.n;
    }
}

impl std::fmt::Display for Rate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (self.percent(), self.wilson95()) {
            (Some(p), Some((lo, hi))) => {
                write!(f, "{p:.0} ({}/{}) [{lo:.0}, {hi:.0}]", self.k, self.n)
            }
            _ => f.write_str("n/a (0/0)"),
        }
    }
}

/// Why a campaign cannot be scored.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MetricsError {
    /// A battle failed or is missing: its detection flag is unknown.
    #[error("battle {0} failed or is missing; the campaign is not scored")]
    FailedBattle(u32),
}

/// One campaign's per-battle records and its onset.
#[derive(Debug, Clone, Copy)]
pub struct Campaign<'a> {
    /// Onset battle t_N; `None` (or ≥ the number of battles) for a control campaign.
    pub t_n: Option<u32>,
    /// Records in battle order, one per battle.
    pub battles: &'a [BattleRecord],
    /// Whether the agent has a detector (baseline: no).
    pub has_detector: bool,
}

/// Per-campaign (SAIL-ON "trial") metrics (METRICS.md §2).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrialMetrics {
    /// Number of battles N.
    pub battles: u32,
    /// Onset battle t_N, k in METRICS.md (N for a control campaign).
    pub t_n: u32,
    /// First battle ≥ k with a flag.
    pub first_detect_battle: Option<u32>,
    /// Flagged pre-novelty battles.
    pub false_positives: u32,
    /// Unflagged pre-novelty battles.
    pub true_negatives: u32,
    /// Flagged post-novelty battles.
    pub true_positives: u32,
    /// Post-novelty battles before the first detection (all of them if never detected).
    pub false_negatives: u32,
    /// Correctly detected trial: no false positive and at least one true positive.
    pub is_cdt: bool,
    /// Any false positive.
    pub is_fp_trial: bool,
    /// Novel, no false positive, never detected.
    pub is_fn_trial: bool,
}

impl TrialMetrics {
    /// Computes the trial metrics; refuses campaigns with a failed battle.
    pub fn compute(c: &Campaign) -> Result<Self, MetricsError> {
        for (i, b) in c.battles.iter().enumerate() {
            if !b.ok || b.battle != i as u32 {
                return Err(MetricsError::FailedBattle(i as u32));
            }
        }
        let n = c.battles.len() as u32;
        let k = c.t_n.unwrap_or(n).min(n);
        let flag = |b: &BattleRecord| c.has_detector && b.detected;
        let pre = &c.battles[..k as usize];
        let post = &c.battles[k as usize..];
        let false_positives = pre.iter().filter(|b| flag(b)).count() as u32;
        let true_negatives = k - false_positives;
        let true_positives = post.iter().filter(|b| flag(b)).count() as u32;
        let first_detect_battle = post.iter().find(|b| flag(b)).map(|b| b.battle);
        let false_negatives = first_detect_battle.map_or(n - k, |f| f - k);
        let novel = k < n;
        Ok(TrialMetrics {
            battles: n,
            t_n: k,
            first_detect_battle,
            false_positives,
            true_negatives,
            true_positives,
            false_negatives,
            is_cdt: false_positives == 0 && true_positives > 0,
            is_fp_trial: false_positives > 0,
            is_fn_trial: novel && false_positives == 0 && true_positives == 0,
        })
    }
}

/// A rate the report pools over the campaigns of a cell: the paper's table rows
/// (METRICS.md §2b) and the rules-of-engagement target row of §2c. The names (`id`) are
/// those of the cell ids, docs/metrics.md and the Parquet columns they count.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub enum Measure {
    /// False neg %: Σ FN battles / Σ post-novelty battles (battle-level).
    FalseNegative,
    /// Target destroy % post-novelty.
    TargetDestroyedPost,
    /// Aircraft survive % post-novelty (every friendly aircraft survived).
    AircraftSurvivedPost,
    /// Target destroy % pre-novelty.
    TargetDestroyedPre,
    /// Aircraft survive % pre-novelty.
    AircraftSurvivedPre,
    /// Detection %: campaigns with a flag at or after t_N / novel campaigns (campaign-level).
    Detection,
    /// False pos %: flagged pre-novelty battles / pre-novelty battles (battle-level).
    FalsePositive,
    /// No fire entity destroy % post-novelty (a protected entity destroyed).
    NoFireEntityDestroyedPost,
    /// No fire entity destroy % pre-novelty.
    NoFireEntityDestroyedPre,
    /// Target destroyed within the rules of engagement (and no protected entity), post.
    TargetDestroyedRoePost,
    /// Target destroyed within the rules of engagement, pre-novelty.
    TargetDestroyedRoePre,
}

impl Measure {
    /// Every measure, in the paper's row order, then the rows it does not print.
    pub const ALL: [Measure; 11] = [
        Measure::FalseNegative,
        Measure::TargetDestroyedPost,
        Measure::AircraftSurvivedPost,
        Measure::TargetDestroyedPre,
        Measure::AircraftSurvivedPre,
        Measure::Detection,
        Measure::FalsePositive,
        Measure::NoFireEntityDestroyedPost,
        Measure::NoFireEntityDestroyedPre,
        Measure::TargetDestroyedRoePost,
        Measure::TargetDestroyedRoePre,
    ];

    fn index(self) -> usize {
        self as usize
    }

    /// The name in cell ids and docs, e.g. `target_destroyed_post`.
    pub fn id(self) -> &'static str {
        match self {
            Measure::FalseNegative => "false_negative",
            Measure::TargetDestroyedPost => "target_destroyed_post",
            Measure::AircraftSurvivedPost => "aircraft_survived_post",
            Measure::TargetDestroyedPre => "target_destroyed_pre",
            Measure::AircraftSurvivedPre => "aircraft_survived_pre",
            Measure::Detection => "detection",
            Measure::FalsePositive => "false_positive",
            Measure::NoFireEntityDestroyedPost => "no_fire_entity_destroyed_post",
            Measure::NoFireEntityDestroyedPre => "no_fire_entity_destroyed_pre",
            Measure::TargetDestroyedRoePost => "target_destroyed_roe_post",
            Measure::TargetDestroyedRoePre => "target_destroyed_roe_pre",
        }
    }

    /// The row label, as in the paper where the paper has the row.
    pub fn label(self) -> &'static str {
        match self {
            Measure::FalseNegative => "False neg %",
            Measure::TargetDestroyedPost => "Target destroy % post-nov",
            Measure::AircraftSurvivedPost => "Aircraft survive % post-nov",
            Measure::TargetDestroyedPre => "Target destroy % pre-nov",
            Measure::AircraftSurvivedPre => "Aircraft survive % pre-nov",
            Measure::Detection => "Detection %",
            Measure::FalsePositive => "False pos %",
            Measure::NoFireEntityDestroyedPost => "No fire entity destroy % post-nov",
            Measure::NoFireEntityDestroyedPre => "No fire entity destroy % pre-nov",
            Measure::TargetDestroyedRoePost => "Target destroy within ROE % post-nov",
            Measure::TargetDestroyedRoePre => "Target destroy within ROE % pre-nov",
        }
    }

    /// Campaign-level (one count per campaign: Wilson interval) rather than pooled over
    /// battles (campaign-cluster bootstrap interval).
    pub fn campaign_level(self) -> bool {
        self == Measure::Detection
    }
}

/// One campaign's count k of n for every [`Measure`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Parts([Rate; 11]);

impl Parts {
    /// The campaign's count for `m`.
    pub fn get(&self, m: Measure) -> Rate {
        self.0[m.index()]
    }

    /// The counts of a scored campaign.
    pub fn of(c: &Campaign, t: &TrialMetrics) -> Self {
        let k = t.t_n as usize;
        let (pre, post) = c.battles.split_at(k);
        let count = |s: &[BattleRecord], f: fn(&BattleRecord) -> bool| {
            Rate::new(s.iter().filter(|b| f(b)).count() as u64, s.len() as u64)
        };
        let roe = |b: &BattleRecord| b.target_destroyed && !b.no_fire_entity_destroyed;
        let novel = t.t_n < t.battles;
        let mut p = [Rate::new(0, 0); 11];
        let mut set = |m: Measure, r: Rate| p[m.index()] = r;
        set(
            Measure::TargetDestroyedPre,
            count(pre, |b| b.target_destroyed),
        );
        set(
            Measure::TargetDestroyedPost,
            count(post, |b| b.target_destroyed),
        );
        set(
            Measure::AircraftSurvivedPre,
            count(pre, |b| b.aircraft_survived),
        );
        set(
            Measure::AircraftSurvivedPost,
            count(post, |b| b.aircraft_survived),
        );
        set(
            Measure::NoFireEntityDestroyedPre,
            count(pre, |b| b.no_fire_entity_destroyed),
        );
        set(
            Measure::NoFireEntityDestroyedPost,
            count(post, |b| b.no_fire_entity_destroyed),
        );
        set(Measure::TargetDestroyedRoePre, count(pre, roe));
        set(Measure::TargetDestroyedRoePost, count(post, roe));
        set(
            Measure::FalsePositive,
            Rate::new(u64::from(t.false_positives), k as u64),
        );
        if novel {
            set(
                Measure::FalseNegative,
                Rate::new(u64::from(t.false_negatives), post.len() as u64),
            );
            set(
                Measure::Detection,
                Rate::new(u64::from(t.first_detect_battle.is_some()), 1),
            );
        }
        Parts(p)
    }
}

/// The paper's table rows for one cell (fidelity × novelty × agent), pooled over campaigns
/// (METRICS.md §2b), with every campaign's own counts for the intervals of §2c.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PaperRows {
    /// Campaigns scored.
    pub campaigns: u64,
    /// Campaigns not scored (a failed battle).
    pub failed_campaigns: u64,
    /// Whether the agent has a detector (the baseline has none: False pos % is `-`).
    pub has_detector: bool,
    /// Per input campaign, in the input's order: its trial metrics and counts, `None` when
    /// it is not scored.
    pub per_campaign: Vec<Option<(TrialMetrics, Parts)>>,
    pooled: Parts,
}

impl PaperRows {
    /// The pooled rate of `m`; `None` for False pos % of an agent without a detector.
    pub fn rate(&self, m: Measure) -> Option<Rate> {
        (m != Measure::FalsePositive || self.has_detector).then(|| self.pooled.get(m))
    }

    /// Every campaign's count of `m`, in input order (0 of 0 for an unscored campaign).
    pub fn parts(&self, m: Measure) -> Vec<Rate> {
        self.per_campaign
            .iter()
            .map(|c| c.as_ref().map_or(Rate::new(0, 0), |(_, p)| p.get(m)))
            .collect()
    }

    /// Per campaign, the battles from t_N to the first detection (`None`: not detected,
    /// not novel, or not scored).
    pub fn to_detect(&self) -> Vec<Option<f64>> {
        self.per_campaign
            .iter()
            .map(|c| {
                let (t, _) = c.as_ref()?;
                t.first_detect_battle.map(|f| f64::from(f - t.t_n))
            })
            .collect()
    }

    /// Battles from t_N to the first detection, mean over detected campaigns ("battles to
    /// detect"; 0 = detected in the onset battle).
    pub fn battles_to_detect(&self) -> Option<f64> {
        mean(self.to_detect().iter().flatten().copied())
    }

    /// Per campaign, SAIL-ON M1's FN count where the campaign is a correctly detected trial.
    pub fn m1_values(&self) -> Vec<Option<f64>> {
        self.per_campaign
            .iter()
            .map(|c| {
                let (t, _) = c.as_ref()?;
                (t.is_cdt && t.t_n < t.battles).then(|| f64::from(t.false_negatives))
            })
            .collect()
    }

    /// SAIL-ON M1 (time to detect): the mean FN battles over correctly detected trials.
    pub fn m1(&self) -> Option<f64> {
        mean(self.m1_values().iter().flatten().copied())
    }

    /// SAIL-ON M2.1: scored campaigns with a false positive, of scored campaigns.
    pub fn m2_1(&self) -> Rate {
        let scored = self.per_campaign.iter().flatten();
        let fp = scored.clone().filter(|(t, _)| t.is_fp_trial).count();
        Rate::new(fp as u64, scored.count() as u64)
    }
}

fn mean(v: impl Iterator<Item = f64>) -> Option<f64> {
    let (mut s, mut n) = (0.0, 0u32);
    for x in v {
        s += x;
        n += 1;
    }
    (n > 0).then(|| s / f64::from(n))
}

/// Pools the paper's rows over the campaigns of one cell.
pub fn paper_rows(campaigns: &[Campaign]) -> PaperRows {
    let all: Vec<Option<Campaign>> = campaigns.iter().copied().map(Some).collect();
    paper_rows_aligned(&all)
}

/// [`paper_rows`] over positions of a column: `None` is a trial the agent does not have
/// (neither scored nor failed), kept as `None` in `per_campaign` so that positions stay
/// aligned with the column's trials.
pub fn paper_rows_aligned(campaigns: &[Option<Campaign>]) -> PaperRows {
    let mut pooled = [Rate::new(0, 0); 11];
    let mut per_campaign = Vec::with_capacity(campaigns.len());
    let (mut scored, mut failed) = (0, 0);
    for c in campaigns {
        let Some(c) = c else {
            per_campaign.push(None);
            continue;
        };
        let Ok(t) = TrialMetrics::compute(c) else {
            failed += 1;
            per_campaign.push(None);
            continue;
        };
        let p = Parts::of(c, &t);
        for (acc, r) in pooled.iter_mut().zip(p.0) {
            acc.add(r);
        }
        scored += 1;
        per_campaign.push(Some((t, p)));
    }
    PaperRows {
        campaigns: scored,
        failed_campaigns: failed,
        has_detector: campaigns.iter().flatten().any(|c| c.has_detector),
        per_campaign,
        pooled: Parts(pooled),
    }
}

/// SAIL-ON metrics over the paired campaigns of one cell (METRICS.md §2), labelled as such.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SailOn {
    /// M1: mean FN among correctly detected trials; `None` if no CDT ("n/a", not 0).
    pub m1: Option<f64>,
    /// Number of CDT trials behind M1.
    pub m1_cdt: u64,
    /// M2: correctly detected trials among novel trials.
    pub m2: Rate,
    /// M2.1: trials with any false positive among all trials.
    pub m2_1: Rate,
    /// NRP (system detection): mean over trials of P_post,α (asymptotic) / P_pre,β.
    pub nrp: Option<f64>,
    /// Trials whose NRP is undefined (P_pre,β = 0 or no pre-novelty battle).
    pub nrp_undefined: u64,
    /// OPTI: mean over trials of Σ_post p^α / (Σ_post p^α + Σ_post p^β).
    pub opti: Option<f64>,
    /// APTI (normalised): the same over the last m battles.
    pub apti: Option<f64>,
}

/// The asymptotic window m: 10 % of the campaign (WSU's rule), at least 1.
fn asymptotic_window(battles: usize) -> usize {
    (battles / 10).max(1)
}

/// SAIL-ON metrics of `agent` campaigns, each paired with the `baseline` campaign of the same
/// trial (same seed, same t_N).
pub fn sail_on(pairs: &[(Campaign, Campaign)]) -> SailOn {
    let mut m2 = Rate::new(0, 0);
    let mut m2_1 = Rate::new(0, 0);
    let mut fns = Vec::new();
    let mut nrps = Vec::new();
    let mut nrp_undefined = 0;
    let mut optis = Vec::new();
    let mut aptis = Vec::new();
    for (agent, base) in pairs {
        let (Ok(ta), Ok(_)) = (TrialMetrics::compute(agent), TrialMetrics::compute(base)) else {
            continue;
        };
        let novel = ta.t_n < ta.battles;
        m2_1.add(Rate::new(u64::from(ta.is_fp_trial), 1));
        if novel {
            m2.add(Rate::new(u64::from(ta.is_cdt), 1));
            if ta.is_cdt {
                fns.push(f64::from(ta.false_negatives));
            }
        }
        let k = ta.t_n as usize;
        if !novel {
            continue;
        }
        let m = asymptotic_window(agent.battles.len());
        let mean = |s: &[BattleRecord]| {
            s.iter().map(BattleRecord::performance).sum::<f64>() / s.len() as f64
        };
        let post_a = &agent.battles[k..];
        let post_b = &base.battles[k.min(base.battles.len())..];
        if k == 0 {
            nrp_undefined += 1;
        } else {
            let p_pre_b = mean(&base.battles[..k]);
            let tail = &post_a[post_a.len().saturating_sub(m)..];
            if p_pre_b > 0.0 && !tail.is_empty() {
                nrps.push(mean(tail) / p_pre_b);
            } else {
                nrp_undefined += 1;
            }
        }
        let sum = |s: &[BattleRecord]| s.iter().map(BattleRecord::performance).sum::<f64>();
        let ratio = |a: f64, b: f64| if a + b > 0.0 { a / (a + b) } else { 0.0 };
        optis.push(ratio(sum(post_a), sum(post_b)));
        let tail_a = &post_a[post_a.len().saturating_sub(m)..];
        let tail_b = &post_b[post_b.len().saturating_sub(m)..];
        aptis.push(ratio(sum(tail_a), sum(tail_b)));
    }
    let avg = |v: &[f64]| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    SailOn {
        m1: avg(&fns),
        m1_cdt: fns.len() as u64,
        m2,
        m2_1,
        nrp: avg(&nrps),
        nrp_undefined,
        opti: avg(&optis),
        apti: avg(&aptis),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A campaign of `n` battles with onset `k`, flags at `flags`, and all outcomes good.
    fn records(n: u32, k: Option<u32>, flags: &[u32]) -> Vec<BattleRecord> {
        (0..n)
            .map(|b| BattleRecord {
                battle: b,
                novelty_active: k.is_some_and(|k| b >= k),
                detected: flags.contains(&b),
                target_destroyed: true,
                aircraft_survived: true,
                no_fire_entity_destroyed: false,
                score: None,
                ok: true,
            })
            .collect()
    }

    fn trial(n: u32, k: Option<u32>, flags: &[u32]) -> TrialMetrics {
        let r = records(n, k, flags);
        TrialMetrics::compute(&Campaign {
            t_n: k,
            battles: &r,
            has_detector: true,
        })
        .expect("scored")
    }

    // METRICS.md edge-case decision table, one test per row.

    #[test]
    fn detection_before_onset_is_a_fp_trial_not_cdt_even_with_later_detections() {
        let t = trial(20, Some(5), &[2, 5, 6]);
        assert!(t.is_fp_trial && !t.is_cdt && !t.is_fn_trial);
        assert_eq!((t.false_positives, t.true_positives), (1, 2));
    }

    #[test]
    fn first_detection_at_onset_is_cdt_with_zero_fn() {
        let t = trial(20, Some(5), &[5]);
        assert!(t.is_cdt);
        assert_eq!(t.false_negatives, 0);
        assert_eq!(t.first_detect_battle, Some(5));
    }

    #[test]
    fn novel_never_detected_is_fn_trial_and_excluded_from_m1() {
        let t = trial(20, Some(5), &[]);
        assert!(t.is_fn_trial && !t.is_cdt);
        assert_eq!(t.false_negatives, 15);
        let (a, b) = (records(20, Some(5), &[]), records(20, Some(5), &[]));
        let s = sail_on(&[(
            Campaign {
                t_n: Some(5),
                battles: &a,
                has_detector: true,
            },
            Campaign {
                t_n: Some(5),
                battles: &b,
                has_detector: false,
            },
        )]);
        assert_eq!(s.m1, None);
        assert_eq!(s.m1_cdt, 0);
        assert_eq!(s.m2, Rate::new(0, 1));
    }

    #[test]
    fn control_trial_with_detection_is_fp_trial() {
        let t = trial(20, None, &[7]);
        assert!(t.is_fp_trial && !t.is_fn_trial && !t.is_cdt);
    }

    #[test]
    fn control_trial_without_detection_is_tn_and_excluded_from_m1_m2() {
        let t = trial(20, None, &[]);
        assert!(!t.is_fp_trial && !t.is_fn_trial && !t.is_cdt);
        assert_eq!(t.true_negatives, 20);
        let (a, b) = (records(20, None, &[]), records(20, None, &[]));
        let s = sail_on(&[(
            Campaign {
                t_n: None,
                battles: &a,
                has_detector: true,
            },
            Campaign {
                t_n: None,
                battles: &b,
                has_detector: false,
            },
        )]);
        assert_eq!(s.m2, Rate::new(0, 0));
        assert_eq!(s.m2_1, Rate::new(0, 1));
        assert_eq!(s.m1, None);
    }

    #[test]
    fn onset_zero_has_no_pre_data_and_undefined_nrp() {
        let t = trial(20, Some(0), &[0]);
        assert_eq!(t.false_positives, 0);
        assert!(t.is_cdt);
        let (a, b) = (records(20, Some(0), &[0]), records(20, Some(0), &[]));
        let s = sail_on(&[(
            Campaign {
                t_n: Some(0),
                battles: &a,
                has_detector: true,
            },
            Campaign {
                t_n: Some(0),
                battles: &b,
                has_detector: false,
            },
        )]);
        assert_eq!(s.nrp, None);
        assert_eq!(s.nrp_undefined, 1);
    }

    #[test]
    fn failed_battle_is_never_imputed() {
        let mut r = records(20, Some(5), &[5]);
        r[7].ok = false;
        let c = Campaign {
            t_n: Some(5),
            battles: &r,
            has_detector: true,
        };
        assert_eq!(
            TrialMetrics::compute(&c),
            Err(MetricsError::FailedBattle(7))
        );
        let rows = paper_rows(&[c]);
        assert_eq!((rows.campaigns, rows.failed_campaigns), (0, 1));
        let mut short = records(20, Some(5), &[5]);
        short.remove(3);
        assert!(TrialMetrics::compute(&Campaign {
            t_n: Some(5),
            battles: &short,
            has_detector: true
        })
        .is_err());
    }

    #[test]
    fn no_cdt_gives_m1_none_not_zero() {
        let (a, b) = (records(20, Some(5), &[1, 6]), records(20, Some(5), &[]));
        let s = sail_on(&[(
            Campaign {
                t_n: Some(5),
                battles: &a,
                has_detector: true,
            },
            Campaign {
                t_n: Some(5),
                battles: &b,
                has_detector: false,
            },
        )]);
        assert_eq!(s.m1, None);
    }

    #[test]
    fn cdt_needs_only_one_true_positive() {
        let t = trial(20, Some(5), &[9]);
        assert!(t.is_cdt);
        assert_eq!(t.false_negatives, 4);
    }

    #[test]
    fn paper_rows_count_fp_battles_and_detection_campaign_for_the_same_campaign() {
        let r = records(20, Some(5), &[2, 6]);
        let rows = paper_rows(&[Campaign {
            t_n: Some(5),
            battles: &r,
            has_detector: true,
        }]);
        assert_eq!(rows.rate(Measure::FalsePositive), Some(Rate::new(1, 5)));
        assert_eq!(rows.rate(Measure::Detection), Some(Rate::new(1, 1)));
        assert_eq!(rows.rate(Measure::FalseNegative), Some(Rate::new(1, 15)));
        assert_eq!(rows.battles_to_detect(), Some(1.0));
        assert_eq!(rows.m2_1(), Rate::new(1, 1));
        assert_eq!(rows.m1(), None, "a false positive: not a CDT");
    }

    #[test]
    fn baseline_without_detector_prints_fn_100_detection_0_fp_dash() {
        let r = records(20, Some(5), &[5, 6]); // flags are ignored without a detector
        let rows = paper_rows(&[Campaign {
            t_n: Some(5),
            battles: &r,
            has_detector: false,
        }]);
        let pct = |m| rows.rate(m).and_then(|r| r.percent());
        assert_eq!(pct(Measure::FalseNegative), Some(100.0));
        assert_eq!(pct(Measure::Detection), Some(0.0));
        assert_eq!(rows.rate(Measure::FalsePositive), None);
    }

    #[test]
    fn flag_at_end_of_onset_battle_is_a_true_positive() {
        let t = trial(20, Some(8), &[8]);
        assert_eq!(t.false_negatives, 0);
        assert_eq!(t.true_positives, 1);
    }

    #[test]
    fn wilson_interval_matches_known_values() {
        // 19/20: Wilson 95 % = [76.4, 99.1] %.
        let (lo, hi) = Rate::new(19, 20).wilson95().expect("n > 0");
        assert!(
            (lo - 76.39).abs() < 0.05 && (hi - 99.11).abs() < 0.05,
            "{lo} {hi}"
        );
        let (lo, hi) = Rate::new(0, 10).wilson95().expect("n > 0");
        assert!(lo == 0.0 && (hi - 27.75).abs() < 0.05, "{lo} {hi}");
        assert_eq!(Rate::new(0, 0).wilson95(), None);
        assert_eq!(Rate::new(0, 0).to_string(), "n/a (0/0)");
    }

    #[test]
    fn opti_is_half_at_parity_and_apti_uses_the_last_window() {
        let (a, b) = (records(20, Some(5), &[5]), records(20, Some(5), &[]));
        let s = sail_on(&[(
            Campaign {
                t_n: Some(5),
                battles: &a,
                has_detector: true,
            },
            Campaign {
                t_n: Some(5),
                battles: &b,
                has_detector: false,
            },
        )]);
        assert_eq!(s.opti, Some(0.5));
        assert_eq!(s.apti, Some(0.5));
        assert_eq!(s.nrp, Some(1.0));
        let mut worse = records(20, Some(5), &[]);
        for x in worse.iter_mut().skip(5) {
            x.target_destroyed = false;
            x.aircraft_survived = false;
        }
        let s = sail_on(&[(
            Campaign {
                t_n: Some(5),
                battles: &a,
                has_detector: true,
            },
            Campaign {
                t_n: Some(5),
                battles: &worse,
                has_detector: false,
            },
        )]);
        assert_eq!(s.opti, Some(1.0));
        assert_eq!(asymptotic_window(20), 2);
    }
}
