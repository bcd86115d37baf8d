//! The paper's qualitative claims (issue #8), each turned into a test on measured
//! intervals of a results set.
//!
//! The claims, per column of the paper's tables ([`COLUMNS`]):
//! - medium fidelity, HYDRA: detection ≥ 90 %, false positives 0 %, the generated repair is
//!   Table 1's (the most frequent repair at the first detection changes only Table 1's
//!   variable), and the model is repaired in one battle (environment: at most 3);
//! - high fidelity, the first four columns: HYDRA's post-novelty target destroyed or
//!   aircraft survived beats the baseline's, and HYDRA's false positives are present but
//!   under 25 %.
//!
//! How a claim is judged (docs/metrics.md, "The paper's claims"): "p ≥ x" holds when the
//! 95 % Wilson interval reaches x (the measurement does not contradict it); "p < x" when its
//! lower end is below x; "p = 0" when not one battle counts; "present" when at least one
//! does; "A beats B" when A's interval lies wholly above B's; battles to repair on the lower
//! median, over the campaigns detected at or after t_N, of the battles from the first
//! detection to the first later battle the model explains (the paper's "# Repairs").
//!
//! Invariants: a pure function of the battle rows (claims in a fixed order, fixed number
//! formats); a claim whose cell is absent from the results is listed as not evaluated,
//! never as holding.

use std::collections::BTreeMap;

use super::markdown::{cell_rows, cells, column_cell, repair_summary, Cells};
use super::published::{COLUMNS, TABLE1};
use crate::campaign::record::BattleRow;
use crate::metrics::Rate;

/// The verdict on one claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The measurement supports the claim.
    Holds,
    /// The measurement contradicts the claim.
    Fails,
    /// The results hold no cell for the claim.
    NotEvaluated,
}

/// One claim, its measurement and its verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// A stable identifier: `<fidelity>.<what>.<class>`, e.g. `medium.detection.goal`.
    pub id: String,
    /// The claim, in words.
    pub statement: String,
    /// What was measured (values with their 95 % intervals).
    pub measured: String,
    /// The verdict.
    pub verdict: Verdict,
}

const DETECTION_AT_LEAST: f64 = 90.0;
const HF_FALSE_POSITIVES_BELOW: f64 = 25.0;
/// Columns of the high-fidelity table (Table 2): the first four of [`COLUMNS`].
const HF_COLUMNS: usize = 4;

fn interval(r: &Rate) -> Option<(f64, f64, f64)> {
    let (lo, hi) = r.wilson95()?;
    Some((r.percent()?, lo, hi))
}

fn show(r: &Rate) -> String {
    interval(r).map_or_else(
        || "no battles".to_string(),
        |(p, lo, hi)| format!("{p:.1} % [{lo:.1}–{hi:.1}] ({}/{})", r.k, r.n),
    )
}

fn verdict(b: bool) -> Verdict {
    if b {
        Verdict::Holds
    } else {
        Verdict::Fails
    }
}

/// Whether `a`'s interval lies wholly above `b`'s.
fn beats(a: &Rate, b: &Rate) -> bool {
    match (a.wilson95(), b.wilson95()) {
        (Some((lo, _)), Some((_, hi))) => lo > hi,
        _ => false,
    }
}

/// The lower median of `v`, or `None` when empty.
fn lower_median(v: &[u32]) -> Option<u32> {
    let mut s = v.to_vec();
    s.sort_unstable();
    (!s.is_empty()).then(|| s[(s.len() - 1) / 2])
}

fn missing(id: String, statement: String, fid: &str, col: usize) -> Claim {
    Claim {
        id,
        statement,
        measured: format!("no {fid}-fidelity results for {}", COLUMNS[col].1),
        verdict: Verdict::NotEvaluated,
    }
}

/// The paper's # Repairs for column `col` (Table 1: 1, or 3 for the environment), the
/// most battles to repair the claim allows.
fn repair_limit(col: usize) -> u32 {
    TABLE1[col].repairs.round().max(1.0) as u32
}

fn medium_claims(cells: &Cells, col: usize, out: &mut Vec<Claim>) {
    let (class, _, label) = COLUMNS[col];
    let hydra = column_cell(cells, "medium", col, "hydra");
    let id = |what: &str| format!("medium.{what}.{class}");
    let statements = [
        (
            id("detection"),
            format!(
                "MF {label}: HYDRA detects the novelty in ≥ {DETECTION_AT_LEAST:.0} % of campaigns"
            ),
        ),
        (
            id("false_positive"),
            format!("MF {label}: HYDRA has 0 % false positives"),
        ),
        (
            id("repair"),
            format!(
                "MF {label}: HYDRA's repair is Table 1's ({}: `{}`)",
                TABLE1[col].repair, TABLE1[col].mmo_variable
            ),
        ),
        (
            id("battles_to_repair"),
            match repair_limit(col) {
                1 => format!("MF {label}: the model is repaired in 1 battle"),
                n => format!("MF {label}: the model is repaired within {n} battles"),
            },
        ),
    ];
    let Some((_, trials)) = hydra else {
        out.extend(
            statements
                .into_iter()
                .map(|(i, s)| missing(i, s, "medium", col)),
        );
        return;
    };
    let rows = cell_rows(trials, true);
    let repairs = repair_summary(trials);
    let [det, fp, rep, btr] = statements;
    let d = &rows.detection;
    out.push(Claim {
        id: det.0,
        statement: det.1,
        measured: format!("detection {}", show(d)),
        verdict: verdict(d.wilson95().is_some_and(|(_, hi)| hi >= DETECTION_AT_LEAST)),
    });
    out.push(false_positive_claim(
        fp,
        rows.false_positive.as_ref(),
        |r| r.k == 0,
    ));
    let want = TABLE1[col].mmo_variable;
    let (rep_text, rep_ok) = match &repairs.top {
        Some((m, n)) => (
            format!(
                "most frequent first repair `{m}` ({n}/{})",
                repairs.detected
            ),
            m.split("; ")
                .all(|mmo| mmo.split_whitespace().next() == Some(want)),
        ),
        None => ("no repair".to_string(), false),
    };
    out.push(Claim {
        id: rep.0,
        statement: rep.1,
        measured: rep_text,
        verdict: verdict(rep_ok),
    });
    let limit = repair_limit(col);
    // A campaign whose model never explains a later battle counts as above every limit.
    let counts: Vec<u32> = repairs
        .battles_to_repair
        .iter()
        .map(|b| b.unwrap_or(u32::MAX))
        .collect();
    let median = lower_median(&counts);
    let mut histogram: BTreeMap<u32, u32> = BTreeMap::new();
    for n in &counts {
        *histogram.entry(*n).or_default() += 1;
    }
    let spread: Vec<String> = histogram
        .iter()
        .map(|(n, c)| match *n {
            u32::MAX => format!("never: {c}"),
            n => format!("{n}: {c}"),
        })
        .collect();
    out.push(Claim {
        id: btr.0,
        statement: btr.1,
        measured: match median {
            None => "no detected campaign".to_string(),
            Some(m) => format!(
                "median {} battles from the detection to a consistent model (campaigns by battles: {})",
                if m == u32::MAX { "never".to_string() } else { m.to_string() },
                spread.join(", ")
            ),
        },
        verdict: verdict(median.is_some_and(|m| (1..=limit).contains(&m))),
    });
}

fn high_claims(cells: &Cells, col: usize, out: &mut Vec<Claim>) {
    let (class, _, label) = COLUMNS[col];
    let id = |what: &str| format!("high.{what}.{class}");
    let beat = (
        id("beats_baseline"),
        format!("HF {label}: HYDRA's post-novelty target destroyed or aircraft survived beats the baseline's"),
    );
    let fp = (
        id("false_positive"),
        format!("HF {label}: HYDRA's false positives are present but under {HF_FALSE_POSITIVES_BELOW:.0} %"),
    );
    let (Some((_, h)), Some((_, b))) = (
        column_cell(cells, "high", col, "hydra"),
        column_cell(cells, "high", col, "baseline"),
    ) else {
        out.push(missing(beat.0, beat.1, "high", col));
        out.push(missing(fp.0, fp.1, "high", col));
        return;
    };
    let (h, b) = (cell_rows(h, true), cell_rows(b, false));
    let target = beats(&h.target_destroyed_post, &b.target_destroyed_post);
    let survived = beats(&h.aircraft_survived_post, &b.aircraft_survived_post);
    out.push(Claim {
        id: beat.0,
        statement: beat.1,
        measured: format!(
            "target destroyed {} vs baseline {}; aircraft survived {} vs baseline {}",
            show(&h.target_destroyed_post),
            show(&b.target_destroyed_post),
            show(&h.aircraft_survived_post),
            show(&b.aircraft_survived_post)
        ),
        verdict: verdict(target || survived),
    });
    out.push(false_positive_claim(fp, h.false_positive.as_ref(), |r| {
        r.k > 0
            && r.wilson95()
                .is_some_and(|(lo, _)| lo < HF_FALSE_POSITIVES_BELOW)
    }));
}

/// A claim on HYDRA's false-positive rate (`None`: no detector, which fails it).
fn false_positive_claim(
    (id, statement): (String, String),
    rate: Option<&Rate>,
    holds: impl Fn(&Rate) -> bool,
) -> Claim {
    Claim {
        id,
        statement,
        measured: rate.map_or_else(
            || "no detector".to_string(),
            |r| format!("false positives {}", show(r)),
        ),
        verdict: verdict(rate.is_some_and(holds)),
    }
}

/// Every claim, judged on `rows`, in a fixed order: medium fidelity by column, then high.
pub fn evaluate(rows: &[BattleRow]) -> Vec<Claim> {
    evaluate_cells(&cells(rows))
}

/// [`evaluate`] on rows already grouped into cells (report.md has them).
pub(super) fn evaluate_cells(cells: &Cells) -> Vec<Claim> {
    let mut out = Vec::new();
    for col in 0..COLUMNS.len() {
        medium_claims(cells, col, &mut out);
    }
    for col in 0..HF_COLUMNS {
        high_claims(cells, col, &mut out);
    }
    out
}

/// The verdict as printed: `holds`, `**does not hold**`, `not evaluated`.
pub fn verdict_text(v: Verdict) -> &'static str {
    match v {
        Verdict::Holds => "holds",
        Verdict::Fails => "**does not hold**",
        Verdict::NotEvaluated => "not evaluated",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn beating_needs_disjoint_intervals() {
        assert!(beats(&Rate::new(90, 100), &Rate::new(50, 100)));
        assert!(!beats(&Rate::new(60, 100), &Rate::new(50, 100)));
        assert!(!beats(&Rate::new(100, 100), &Rate::new(100, 100)));
        assert!(!beats(&Rate::new(5, 10), &Rate::new(0, 0)));
    }

    #[test]
    fn lower_median_of_even_and_odd_counts() {
        assert_eq!(lower_median(&[]), None);
        assert_eq!(lower_median(&[2, 1]), Some(1));
        assert_eq!(lower_median(&[3, 1, 2]), Some(2));
        assert_eq!(lower_median(&[1, 1, 2, 2]), Some(1));
    }

    /// A campaign of 6 battles, t_N = 2, of `agent` on `fidelity` with the goal novelty:
    /// detected (and repaired with `mmo`) in battle 2 when `detect`, the model consistent
    /// again from battle `consistent_from` on; every aircraft home from `safe_from` on.
    fn campaign(
        fidelity: &str,
        agent: &str,
        trial: u32,
        detect: bool,
        mmo: &str,
        consistent_from: u32,
        safe_from: u32,
    ) -> Vec<BattleRow> {
        (0..6)
            .map(|battle| {
                let inconsistent = detect && battle >= 2 && battle < consistent_from;
                BattleRow {
                    run_id: format!("{fidelity}{agent}{trial}"),
                    experiment: "t".into(),
                    fidelity: fidelity.into(),
                    agent: agent.into(),
                    novelty: "patrol_shift".into(),
                    novelty_class: "goal".into(),
                    novelty_strength: Some(7.0),
                    novelty_applied: Some(7.0),
                    t_n: Some(2),
                    trial,
                    battle,
                    seed: 1,
                    novelty_active: battle >= 2,
                    detected: inconsistent,
                    inconsistency: Some(if inconsistent { 20.0 } else { 0.0 }),
                    repaired: inconsistent,
                    repair_mmos: inconsistent.then(|| mmo.to_string()),
                    repair_candidates: 0,
                    inconsistency_after_repair: inconsistent.then_some(0.0),
                    target_destroyed: true,
                    aircraft_survived: battle < 2 || battle >= safe_from,
                    no_fire_entity_destroyed: false,
                    aborted: false,
                    abort_reason: None,
                    plan_length: 1,
                    nodes_expanded: 1,
                    status: crate::campaign::record::Status::Ok,
                    error: None,
                }
            })
            .collect()
    }

    fn verdicts(rows: &[BattleRow], prefix: &str) -> Vec<(String, Verdict)> {
        evaluate(rows)
            .into_iter()
            .filter(|c| c.id.starts_with(prefix))
            .map(|c| (c.id, c.verdict))
            .collect()
    }

    #[test]
    fn medium_fidelity_claims_follow_the_rules() {
        // 9 of 10 campaigns detected (interval reaches 90 %), no false positive, the
        // paper's repair, consistent one battle after the detection.
        let mut rows: Vec<BattleRow> = (0..10)
            .flat_map(|t| campaign("medium", "hydra", t, t > 0, "red_weapon_range SAM +1", 3, 0))
            .collect();
        let all_hold = verdicts(&rows, "medium.");
        assert!(
            all_hold
                .iter()
                .filter(|(id, _)| id.ends_with(".goal"))
                .all(|(_, v)| *v == Verdict::Holds),
            "{all_hold:?}"
        );
        // A wrong repair, a false positive and a model explained only three battles later.
        for r in rows.iter_mut().filter(|r| r.trial == 1) {
            r.repair_mmos = r.repair_mmos.as_ref().map(|_| "enemy_hp TGT +1".into());
        }
        for r in rows.iter_mut().filter(|r| r.trial == 2) {
            r.repair_mmos = r.repair_mmos.as_ref().map(|_| "enemy_hp TGT +1".into());
        }
        rows[0].detected = true;
        let late: Vec<BattleRow> = (10..20)
            .flat_map(|t| campaign("medium", "hydra", t, true, "red_weapon_range SAM +1", 5, 0))
            .collect();
        rows.extend(late.clone());
        rows.extend(late);
        let v: BTreeMap<String, Verdict> = verdicts(&rows, "medium.").into_iter().collect();
        assert_eq!(v["medium.false_positive.goal"], Verdict::Fails);
        assert_eq!(v["medium.battles_to_repair.goal"], Verdict::Fails);
        assert_eq!(
            v["medium.repair.goal"],
            Verdict::Holds,
            "still the most frequent"
        );
        assert_eq!(v["medium.detection.goal"], Verdict::Holds);
        assert_eq!(v["medium.detection.object"], Verdict::NotEvaluated);
    }

    #[test]
    fn detection_far_below_the_bound_fails() {
        let rows: Vec<BattleRow> = (0..40)
            .flat_map(|t| {
                campaign(
                    "medium",
                    "hydra",
                    t,
                    t % 2 == 0,
                    "red_weapon_range SAM +1",
                    3,
                    0,
                )
            })
            .collect();
        let v: BTreeMap<String, Verdict> = verdicts(&rows, "medium.").into_iter().collect();
        assert_eq!(
            v["medium.detection.goal"],
            Verdict::Fails,
            "50 % of 40 campaigns"
        );
    }

    #[test]
    fn high_fidelity_beating_needs_a_separated_outcome() {
        // Goal is not a Table 2 column: relabel the rows as the agent column's novelty.
        let relabel = |mut r: BattleRow| {
            r.novelty = "sam_range".into();
            r.novelty_class = "agent".into();
            r
        };
        let mut rows: Vec<BattleRow> = (0..20)
            .flat_map(|t| campaign("high", "hydra", t, true, "red_weapon_range SAM +1", 3, 3))
            .chain((0..20).flat_map(|t| campaign("high", "baseline", t, false, "", 0, 9)))
            .map(relabel)
            .collect();
        rows.iter_mut()
            .filter(|r| r.agent == "hydra" && r.battle == 0 && r.trial < 3)
            .for_each(|r| r.detected = true);
        let v: BTreeMap<String, Verdict> = verdicts(&rows, "high.").into_iter().collect();
        assert_eq!(v["high.beats_baseline.agent"], Verdict::Holds);
        assert_eq!(
            v["high.false_positive.agent"],
            Verdict::Holds,
            "3 of 40 pre-novelty battles"
        );
        // The same survival for both: no longer beaten.
        rows.iter_mut()
            .filter(|r| r.agent == "baseline")
            .for_each(|r| r.aircraft_survived = r.battle < 2 || r.battle >= 3);
        let v: BTreeMap<String, Verdict> = verdicts(&rows, "high.").into_iter().collect();
        assert_eq!(v["high.beats_baseline.agent"], Verdict::Fails);
    }

    #[test]
    fn claims_without_results_are_not_evaluated() {
        let claims = evaluate(&[]);
        assert_eq!(claims.len(), 6 * 4 + 4 * 2);
        assert!(claims.iter().all(|c| c.verdict == Verdict::NotEvaluated));
        let ids: std::collections::BTreeSet<&str> = claims.iter().map(|c| c.id.as_str()).collect();
        assert_eq!(ids.len(), claims.len(), "identifiers are unique");
        assert!(ids.contains("medium.detection.goal"));
        assert!(ids.contains("high.beats_baseline.object"));
    }
}
