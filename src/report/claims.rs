//! The paper's qualitative claims (issue #8), each turned into a test on measured
//! intervals of a results set, with the verdicts of METRICS.md §2c.
//!
//! The claims, per column of the paper's tables ([`COLUMNS`]):
//! - medium fidelity, HYDRA: detection ≥ 90 % of campaigns (Wilson); 0 % false positives,
//!   read as the paper prints it, an integer: below 0.5 % (bootstrap); the generated repair
//!   is Table 1's: the repair at the first detection changes only Table 1's variable in a
//!   majority of detected campaigns (Wilson, > 50 %); the model is repaired in one battle
//!   (environment: at most 3), on the lower median over detected campaigns (bootstrap);
//! - high fidelity, the first four columns: HYDRA beats the baseline after the novelty,
//!   on the campaign-paired difference (HYDRA − baseline, same trials, bootstrap) of the
//!   class's measures (METRICS.md §2c: better on at least one, worse on none); HYDRA's
//!   false positives are present but under 25 % (bootstrap).
//!
//! Verdicts: `holds` iff the whole interval lies on the claimed side of the bound,
//! `contradicted` iff it lies wholly on the other side, `inconclusive` otherwise. Only
//! `holds` passes `hydra-exp claims`.
//!
//! Invariants: a pure function of the battle rows and the seed (claims in a fixed order,
//! fixed number formats); a claim whose cell is absent from the results is listed as not
//! evaluated, never as holding.

use super::cells::{wilson, Column, Columns, Estimate};
use super::published::{COLUMNS, TABLE1};
use crate::metrics::{Measure, Rate};

/// The verdict on one claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The whole interval lies on the claimed side.
    Holds,
    /// The whole interval lies on the other side.
    Contradicted,
    /// The interval straddles the bound.
    Inconclusive,
    /// The results hold no cell for the claim.
    NotEvaluated,
}

impl Verdict {
    /// The verdict as printed: `holds`, `contradicted`, `inconclusive`, `not evaluated`.
    pub fn text(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::Contradicted => "contradicted",
            Verdict::Inconclusive => "inconclusive",
            Verdict::NotEvaluated => "not evaluated",
        }
    }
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
/// The paper prints integers: its "0 %" is a value below 0.5 %.
const PRINTED_ZERO_BELOW: f64 = 0.5;
const HF_FALSE_POSITIVES_BELOW: f64 = 25.0;
const MAJORITY: f64 = 50.0;
/// Columns of the high-fidelity table (Table 2): the first four of [`COLUMNS`].
const HF_COLUMNS: usize = 4;

/// Where a claim puts the truth relative to a bound.
#[derive(Debug, Clone, Copy)]
enum Side {
    /// value ≥ bound.
    AtLeast(f64),
    /// value > bound.
    Above(f64),
    /// value < bound.
    Below(f64),
}

/// The verdict of `e` against one bound.
fn judge(e: &Estimate, side: Side) -> Verdict {
    let (holds, contradicted) = match side {
        Side::AtLeast(x) => (e.lo >= x, e.hi < x),
        Side::Above(x) => (e.lo > x, e.hi <= x),
        Side::Below(x) => (e.hi < x, e.lo >= x),
    };
    if holds {
        Verdict::Holds
    } else if contradicted {
        Verdict::Contradicted
    } else {
        Verdict::Inconclusive
    }
}

/// Both bounds must hold; contradicted when either is.
fn both(a: Verdict, b: Verdict) -> Verdict {
    match (a, b) {
        (Verdict::Contradicted, _) | (_, Verdict::Contradicted) => Verdict::Contradicted,
        (Verdict::Holds, Verdict::Holds) => Verdict::Holds,
        _ => Verdict::Inconclusive,
    }
}

fn show(r: &Rate, e: &Estimate) -> String {
    format!(
        "{:.1} % [{:.1}–{:.1}] ({}/{})",
        e.value, e.lo, e.hi, r.k, r.n
    )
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

fn medium_claims(columns: &Columns, col: usize, out: &mut Vec<Claim>) {
    let (class, novelty, label) = COLUMNS[col];
    let id = |what: &str| format!("medium.{what}.{class}");
    let limit = repair_limit(col);
    let statements = [
        (
            id("detection"),
            format!(
                "MF {label}: HYDRA detects the novelty in ≥ {DETECTION_AT_LEAST:.0} % of campaigns"
            ),
        ),
        (
            id("false_positive"),
            format!("MF {label}: HYDRA has 0 % false positives (as printed: below {PRINTED_ZERO_BELOW} %)"),
        ),
        (
            id("repair"),
            format!(
                "MF {label}: HYDRA's repair is Table 1's ({}: only `{}` changed) in most detected campaigns",
                TABLE1[col].repair, TABLE1[col].mmo_variable
            ),
        ),
        (
            id("battles_to_repair"),
            match limit {
                1 => format!("MF {label}: the model is repaired in 1 battle (median)"),
                n => format!("MF {label}: the model is repaired within {n} battles (median)"),
            },
        ),
    ];
    let Some(c) = columns
        .paper_column("medium", class, novelty)
        .filter(|c| c.agent("hydra").is_some())
    else {
        out.extend(
            statements
                .into_iter()
                .map(|(i, s)| missing(i, s, "medium", col)),
        );
        return;
    };
    let [det, fp, rep, btr] = statements;
    out.push(match c.rate("hydra", Measure::Detection) {
        Some((r, e)) => Claim {
            id: det.0,
            statement: det.1,
            measured: format!("detection {} (Wilson)", show(&r, &e)),
            verdict: judge(&e, Side::AtLeast(DETECTION_AT_LEAST)),
        },
        None => missing(det.0, det.1, "medium", col),
    });
    out.push(match c.rate("hydra", Measure::FalsePositive) {
        Some((r, e)) => Claim {
            id: fp.0,
            statement: fp.1,
            measured: format!("false positives {} (campaign bootstrap)", show(&r, &e)),
            verdict: judge(&e, Side::Below(PRINTED_ZERO_BELOW)),
        },
        None => missing(fp.0, fp.1, "medium", col),
    });
    out.push(repair_claim(c, col, rep));
    out.push(battles_to_repair_claim(c, limit, btr));
}

fn repair_claim(c: &Column, col: usize, (id, statement): (String, String)) -> Claim {
    let want = TABLE1[col].mmo_variable;
    let matches = c.first_repair_is("hydra", want);
    let share = Rate::new(
        matches.iter().flatten().filter(|m| **m).count() as u64,
        matches.iter().flatten().count() as u64,
    );
    let top = c.repair_stats("hydra").and_then(|s| s.top).map_or_else(
        || "no repair".to_string(),
        |(m, n)| format!("most frequent `{m}` ({n})"),
    );
    match wilson(&share) {
        Some(e) => Claim {
            id,
            statement,
            measured: format!(
                "first repair changes only `{want}`: {} (Wilson); {top}",
                show(&share, &e)
            ),
            verdict: judge(&e, Side::Above(MAJORITY)),
        },
        None => Claim {
            id,
            statement,
            measured: "no detected campaign".into(),
            verdict: Verdict::Contradicted,
        },
    }
}

fn battles_to_repair_claim(c: &Column, limit: u32, (id, statement): (String, String)) -> Claim {
    let values = c.battles_to_repair_or_never("hydra");
    let mut histogram: std::collections::BTreeMap<u32, u32> = Default::default();
    for v in values.iter().flatten() {
        let key = if v.is_finite() { *v as u32 } else { u32::MAX };
        *histogram.entry(key).or_default() += 1;
    }
    let spread: Vec<String> = histogram
        .iter()
        .map(|(n, k)| match *n {
            u32::MAX => format!("never: {k}"),
            n => format!("{n}: {k}"),
        })
        .collect();
    let num = |x: f64| {
        if x.is_finite() {
            format!("{x:.0}")
        } else {
            "never".to_string()
        }
    };
    match c.lower_median(&values) {
        Some(e) => Claim {
            id,
            statement,
            measured: format!(
                "median {} [{}–{}] battles from the detection to a consistent model (campaign bootstrap; campaigns by battles: {})",
                num(e.value),
                num(e.lo),
                num(e.hi),
                spread.join(", ")
            ),
            verdict: both(
                judge(&e, Side::AtLeast(1.0)),
                judge(&e, Side::Below(f64::from(limit) + 0.5)),
            ),
        },
        None => Claim {
            id,
            statement,
            measured: "no detected campaign".into(),
            verdict: Verdict::Contradicted,
        },
    }
}

/// The measures "beats the baseline" is judged on for a class (METRICS.md §2c), each with
/// whether higher is better.
fn class_measures(class: &str) -> &'static [(Measure, bool)] {
    match class {
        "object" => &[
            (Measure::NoFireEntityDestroyedPost, false),
            (Measure::TargetDestroyedRoePost, true),
        ],
        "relation" | "environment" | "interaction" => &[
            (Measure::TargetDestroyedRoePost, true),
            (Measure::AircraftSurvivedPost, true),
        ],
        _ => &[
            (Measure::AircraftSurvivedPost, true),
            (Measure::TargetDestroyedPost, true),
        ],
    }
}

/// "HYDRA beats the baseline" on `c`'s class measures: better on at least one (the paired
/// interval wholly on the better side of 0), worse on none (wholly on the worse side).
/// Contradicted when worse on one, or when no measure can be better (every interval on
/// the not-better side, 0 included); inconclusive otherwise.
pub fn beats(c: &Column, agent: &str, base: &str) -> (Verdict, String) {
    let mut better = false;
    let mut worse = false;
    let mut can_be_better = false;
    let mut parts = Vec::new();
    for &(m, higher) in class_measures(c.class) {
        let (Some((ra, ea)), Some((rb, eb)), Some(d)) = (
            c.rate(agent, m),
            c.rate(base, m),
            c.paired_difference(agent, base, m),
        ) else {
            return (Verdict::NotEvaluated, format!("no {} measured", m.id()));
        };
        let (lo, hi) = if higher { (d.lo, d.hi) } else { (-d.hi, -d.lo) };
        better |= lo > 0.0;
        worse |= hi < 0.0;
        can_be_better |= hi > 0.0;
        parts.push(format!(
            "{} {} vs baseline {}: difference {:+.1} [{:+.1}–{:+.1}] points ({} is better)",
            m.id(),
            show(&ra, &ea),
            show(&rb, &eb),
            d.value,
            d.lo,
            d.hi,
            if higher { "higher" } else { "lower" }
        ));
    }
    let verdict = if worse || !can_be_better {
        Verdict::Contradicted
    } else if better {
        Verdict::Holds
    } else {
        Verdict::Inconclusive
    };
    (verdict, parts.join("; "))
}

fn high_claims(columns: &Columns, col: usize, out: &mut Vec<Claim>) {
    let (class, novelty, label) = COLUMNS[col];
    let id = |what: &str| format!("high.{what}.{class}");
    let names: Vec<&str> = class_measures(class).iter().map(|(m, _)| m.id()).collect();
    let beat = (
        id("beats_baseline"),
        format!(
            "HF {label}: HYDRA beats the baseline after the novelty ({}; campaign-paired difference)",
            names.join(", ")
        ),
    );
    let fp = (
        id("false_positive"),
        format!("HF {label}: HYDRA's false positives are present but under {HF_FALSE_POSITIVES_BELOW:.0} %"),
    );
    let Some(c) = columns
        .paper_column("high", class, novelty)
        .filter(|c| c.agent("hydra").is_some() && c.agent("baseline").is_some())
    else {
        out.push(missing(beat.0, beat.1, "high", col));
        out.push(missing(fp.0, fp.1, "high", col));
        return;
    };
    let (verdict, measured) = beats(c, "hydra", "baseline");
    out.push(Claim {
        id: beat.0,
        statement: beat.1,
        measured,
        verdict,
    });
    out.push(match c.rate("hydra", Measure::FalsePositive) {
        Some((r, e)) => Claim {
            id: fp.0,
            statement: fp.1,
            measured: format!("false positives {} (campaign bootstrap)", show(&r, &e)),
            verdict: both(
                judge(&e, Side::Above(0.0)),
                judge(&e, Side::Below(HF_FALSE_POSITIVES_BELOW)),
            ),
        },
        None => missing(fp.0, fp.1, "high", col),
    });
}

/// Every claim, judged on `columns`, in a fixed order: medium fidelity by column, then high.
pub fn evaluate(columns: &Columns) -> Vec<Claim> {
    let mut out = Vec::new();
    for col in 0..COLUMNS.len() {
        medium_claims(columns, col, &mut out);
    }
    for col in 0..HF_COLUMNS {
        high_claims(columns, col, &mut out);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::experiment::AgentKind;
    use crate::report::cells::cells;
    use crate::results::record::BattleRow;
    use std::collections::BTreeMap;

    fn est(lo: f64, hi: f64) -> Estimate {
        Estimate {
            value: (lo + hi) / 2.0,
            lo,
            hi,
            kind: super::super::cells::Interval::Bootstrap,
        }
    }

    #[test]
    fn an_interval_straddling_the_bound_is_inconclusive() {
        assert_eq!(judge(&est(91.0, 99.0), Side::AtLeast(90.0)), Verdict::Holds);
        assert_eq!(
            judge(&est(85.0, 95.0), Side::AtLeast(90.0)),
            Verdict::Inconclusive
        );
        assert_eq!(
            judge(&est(70.0, 89.0), Side::AtLeast(90.0)),
            Verdict::Contradicted
        );
        assert_eq!(judge(&est(0.0, 0.0), Side::Below(0.5)), Verdict::Holds);
        assert_eq!(
            judge(&est(0.0, 0.6), Side::Below(0.5)),
            Verdict::Inconclusive
        );
        assert_eq!(
            judge(&est(0.0, 0.0), Side::Above(0.0)),
            Verdict::Contradicted
        );
        assert_eq!(
            both(Verdict::Holds, Verdict::Inconclusive),
            Verdict::Inconclusive
        );
        assert_eq!(
            both(Verdict::Inconclusive, Verdict::Contradicted),
            Verdict::Contradicted
        );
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
                    fidelity: crate::world::Fidelity::parse(fidelity).expect("a fidelity name"),
                    run_id: format!("{fidelity}{agent}{trial}"),
                    novelty: "patrol_shift".into(),
                    novelty_class: "goal".into(),
                    novelty_strength: Some(7.0),
                    novelty_applied: Some(7.0),
                    detected: inconsistent,
                    inconsistency: Some(if inconsistent { 20.0 } else { 0.0 }),
                    repaired: inconsistent,
                    repair_mmos: inconsistent.then(|| mmo.to_string()),
                    inconsistency_after_repair: inconsistent.then_some(0.0),
                    target_destroyed: true,
                    aircraft_survived: battle < 2 || battle >= safe_from,
                    plan_length: 1,
                    nodes_expanded: 1,
                    ..BattleRow::fixture(agent, trial, battle)
                }
            })
            .collect()
    }

    fn verdicts(rows: &[BattleRow], prefix: &str) -> BTreeMap<String, Verdict> {
        let cells = cells(rows);
        evaluate(&Columns::new(&cells, 11))
            .into_iter()
            .filter(|c| c.id.starts_with(prefix))
            .map(|c| (c.id, c.verdict))
            .collect()
    }

    #[test]
    fn medium_fidelity_claims_follow_the_rules() {
        // 40 campaigns, all detected with the paper's repair, no false positive, the model
        // consistent one battle after the detection: every goal claim holds.
        let mut rows: Vec<BattleRow> = (0..40)
            .flat_map(|t| campaign("medium", "hydra", t, true, "red_weapon_range SAM +1", 3, 0))
            .collect();
        let v = verdicts(&rows, "medium.");
        for what in ["detection", "false_positive", "repair", "battles_to_repair"] {
            assert_eq!(
                v[&format!("medium.{what}.goal")],
                Verdict::Holds,
                "{what}: {v:?}"
            );
        }
        assert_eq!(v["medium.detection.object"], Verdict::NotEvaluated);
        // One false positive in 80 pre-novelty battles: the interval's upper end passes
        // 0.5 %, so "0 %" is no longer shown to hold.
        rows[0].detected = true;
        let v = verdicts(&rows, "medium.");
        assert_ne!(v["medium.false_positive.goal"], Verdict::Holds);
        // Detection of 37 of 40 campaigns: Wilson [80–97] straddles 90 %: inconclusive,
        // which `hydra-exp claims` fails like a contradiction.
        let mut rows: Vec<BattleRow> = (0..40)
            .flat_map(|t| {
                campaign(
                    "medium",
                    "hydra",
                    t,
                    t >= 3,
                    "red_weapon_range SAM +1",
                    3,
                    0,
                )
            })
            .collect();
        assert_eq!(
            verdicts(&rows, "medium.")["medium.detection.goal"],
            Verdict::Inconclusive
        );
        // Half detected: contradicted. Wrong repairs in most: contradicted. Consistent only
        // three battles later: contradicted.
        rows = (0..40)
            .flat_map(|t| campaign("medium", "hydra", t, t % 2 == 0, "enemy_hp TGT +1", 5, 0))
            .collect();
        let v = verdicts(&rows, "medium.");
        assert_eq!(v["medium.detection.goal"], Verdict::Contradicted);
        assert_eq!(v["medium.repair.goal"], Verdict::Contradicted);
        assert_eq!(v["medium.battles_to_repair.goal"], Verdict::Contradicted);
    }

    #[test]
    fn high_fidelity_beating_is_judged_on_the_paired_difference() {
        // Goal is not a Table 2 column: relabel the rows as the agent column's novelty.
        let relabel = |mut r: BattleRow| {
            r.novelty = "sam_range".into();
            r.novelty_class = "agent".into();
            r
        };
        let mut rows: Vec<BattleRow> = (0..30)
            .flat_map(|t| campaign("high", "hydra", t, true, "red_weapon_range SAM +1", 3, 3))
            .chain((0..30).flat_map(|t| campaign("high", "baseline", t, false, "", 0, 9)))
            .map(relabel)
            .collect();
        rows.iter_mut()
            .filter(|r| r.agent == AgentKind::Hydra && r.battle == 0 && r.trial < 6)
            .for_each(|r| r.detected = true);
        let v = verdicts(&rows, "high.");
        assert_eq!(v["high.beats_baseline.agent"], Verdict::Holds);
        assert_eq!(v["high.false_positive.agent"], Verdict::Holds);
        // The same survival for both, and the same targets: nothing can be better.
        rows.iter_mut()
            .filter(|r| r.agent == AgentKind::Baseline)
            .for_each(|r| r.aircraft_survived = r.battle < 2 || r.battle >= 3);
        assert_eq!(
            verdicts(&rows, "high.")["high.beats_baseline.agent"],
            Verdict::Contradicted
        );
        // Better survival but fewer targets: worse on one measure, contradicted.
        rows.iter_mut()
            .filter(|r| r.agent == AgentKind::Baseline)
            .for_each(|r| r.aircraft_survived = r.battle < 2);
        rows.iter_mut()
            .filter(|r| r.agent == AgentKind::Hydra && r.battle >= 2)
            .for_each(|r| r.target_destroyed = false);
        assert_eq!(
            verdicts(&rows, "high.")["high.beats_baseline.agent"],
            Verdict::Contradicted
        );
    }

    #[test]
    fn claims_without_results_are_not_evaluated() {
        let cells = cells(&[]);
        let claims = evaluate(&Columns::new(&cells, 1));
        assert_eq!(claims.len(), 6 * 4 + 4 * 2);
        assert!(claims.iter().all(|c| c.verdict == Verdict::NotEvaluated));
        let ids: std::collections::BTreeSet<&str> = claims.iter().map(|c| c.id.as_str()).collect();
        assert_eq!(ids.len(), claims.len(), "identifiers are unique");
        assert!(ids.contains("medium.detection.goal"));
        assert!(ids.contains("high.beats_baseline.object"));
    }
}
