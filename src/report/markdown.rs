//! report.md from battles.parquet: the paper's Tables 1–3 laid out as in the paper with the
//! published values ([`super::published`]) beside ours, SVG plots around t_N (plots/), then
//! every cell (fidelity × novelty × agent) with the paper's rows, HYDRA's repairs and the
//! SAIL-ON metrics, separately labelled; measured times go to timings.md, never into
//! report.md.
//!
//! Invariants: report.md and the plots are a pure function of battles.parquet (groups in
//! sorted order, fixed number formats), so they are byte-identical whenever the results
//! are; every percentage in the cell tables shows its numerator, denominator and 95 %
//! Wilson interval, and every percentage in the paper's tables its interval.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use super::claims::Verdict;
use super::parquet::{self, ParquetError};
use super::plots::{self, Panel, Series};
use super::published::{self, Metric, COLUMNS};
use crate::campaign::record::BattleRow;
use crate::metrics::{paper_rows, sail_on, BattleRecord, Campaign, PaperRows, Rate};

/// (fidelity, novelty, class, agent) → trial → battles in order.
pub(super) type Cells = BTreeMap<(String, String, String, String), BTreeMap<u32, Vec<BattleRow>>>;

pub(super) fn cells(rows: &[BattleRow]) -> Cells {
    let mut c: Cells = BTreeMap::new();
    for r in rows {
        c.entry((
            r.fidelity.clone(),
            r.novelty.clone(),
            r.novelty_class.clone(),
            r.agent.clone(),
        ))
        .or_default()
        .entry(r.trial)
        .or_default()
        .push(r.clone());
    }
    c
}

fn pct(r: &Rate) -> String {
    match (r.percent(), r.wilson95()) {
        (Some(p), Some((lo, hi))) => format!("{p:.0} ({}/{}; {lo:.0}–{hi:.0})", r.k, r.n),
        _ => "n/a".into(),
    }
}

fn opt(x: Option<f64>, digits: usize) -> String {
    x.map_or_else(|| "n/a".into(), |v| format!("{v:.digits$}"))
}

/// The paper's rows of one cell; `detector` is false for the baseline.
pub(super) fn cell_rows(trials: &BTreeMap<u32, Vec<BattleRow>>, detector: bool) -> PaperRows {
    let recs: Vec<(Option<u32>, Vec<BattleRecord>)> = trials
        .values()
        .map(|b| {
            (
                b.first().and_then(|x| x.t_n),
                b.iter().map(BattleRow::metrics_record).collect(),
            )
        })
        .collect();
    let camps: Vec<Campaign> = recs
        .iter()
        .map(|(t, b)| Campaign {
            t_n: *t,
            battles: b,
            has_detector: detector,
        })
        .collect();
    paper_rows(&camps)
}

/// HYDRA's repairs in one cell (Table 1's columns).
pub(super) struct RepairSummary {
    /// Campaigns with a scored detection at or after t_N.
    pub(super) detected: usize,
    /// The most frequent generated repair (at the first detection) and its count.
    pub(super) top: Option<(String, u32)>,
    /// Per campaign with a scored detection, in trial order: the battles from the first
    /// detection at or after t_N to the first later battle the model explains (C ≤ T) —
    /// the paper's "# Repairs", battles until the model is consistent; `None` when no later
    /// battle is explained.
    pub(super) battles_to_repair: Vec<Option<u32>>,
    inconsistency: Option<f64>,
    reduction_current: Option<f64>,
    reduction_next: Option<f64>,
    /// The most frequent generated repair and its share, or "none".
    repair: String,
    repairs_per_campaign: Option<f64>,
}

pub(super) fn repair_summary(trials: &BTreeMap<u32, Vec<BattleRow>>) -> RepairSummary {
    let mut scores = Vec::new();
    let mut current = Vec::new();
    let mut next = Vec::new();
    let mut repairs: BTreeMap<String, u32> = BTreeMap::new();
    let mut counts = Vec::new();
    let mut battles_to_repair = Vec::new();
    for battles in trials.values() {
        let t_n = battles.first().and_then(|b| b.t_n).unwrap_or(u32::MAX);
        counts.push(
            battles
                .iter()
                .filter(|b| b.repaired && b.battle >= t_n)
                .count() as f64,
        );
        let Some(i) = battles.iter().position(|b| b.battle >= t_n && b.detected) else {
            continue;
        };
        let b = &battles[i];
        let Some(c) = b.inconsistency.filter(|c| *c > 0.0) else {
            continue;
        };
        scores.push(c);
        battles_to_repair.push(
            battles[i + 1..]
                .iter()
                .position(|n| n.inconsistency.is_some() && !n.detected)
                .map(|k| k as u32 + 1),
        );
        if let Some(after) = b.inconsistency_after_repair {
            current.push(100.0 * (c - after) / c);
        }
        if let Some(n) = battles.get(i + 1).and_then(|n| n.inconsistency) {
            next.push(100.0 * (c - n).max(0.0) / c);
        }
        if let Some(m) = &b.repair_mmos {
            *repairs.entry(m.clone()).or_default() += 1;
        }
    }
    let mean = |v: &[f64]| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    let top = repairs
        .iter()
        .max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(a.0)));
    RepairSummary {
        detected: scores.len(),
        top: top.map(|(m, n)| (m.clone(), *n)),
        battles_to_repair,
        inconsistency: mean(&scores),
        reduction_current: mean(&current),
        reduction_next: mean(&next),
        repair: top.map_or_else(
            || "none".to_string(),
            |(m, n)| format!("{m} ({n}/{})", scores.len()),
        ),
        repairs_per_campaign: mean(&counts),
    }
}

impl RepairSummary {
    /// Mean battles to repair over the detected campaigns whose model explains a later
    /// battle, with `+k never` for the others.
    fn battles_to_repair_text(&self) -> String {
        let done: Vec<f64> = self
            .battles_to_repair
            .iter()
            .flatten()
            .map(|b| f64::from(*b))
            .collect();
        let never = self.battles_to_repair.len() - done.len();
        let mean = (!done.is_empty()).then(|| done.iter().sum::<f64>() / done.len() as f64);
        let mut t = opt(mean, 2);
        if never > 0 {
            let _ = write!(t, " (+{never} never)");
        }
        t
    }
}

/// The cell of `fid` and `agent` that reproduces the paper's column `col` (see
/// [`published`]): the named novelty, else the only novelty of the class.
pub(super) fn column_cell<'c>(
    cells: &'c Cells,
    fid: &str,
    col: usize,
    agent: &str,
) -> Option<(&'c str, &'c BTreeMap<u32, Vec<BattleRow>>)> {
    let (class, novelty, _) = COLUMNS[col];
    let of_class: Vec<_> = cells
        .iter()
        .filter(|((f, _, c, a), _)| f == fid && c == class && a == agent)
        .collect();
    of_class
        .iter()
        .find(|((_, n, _, _), _)| n == novelty)
        .or_else(|| (of_class.len() == 1).then(|| &of_class[0]))
        .map(|((_, n, _, _), t)| (n.as_str(), *t))
}

/// A percentage with its interval, compact: `73 [64–81]`.
fn pct_short(r: &Rate) -> String {
    match (r.percent(), r.wilson95()) {
        (Some(p), Some((lo, hi))) => format!("{p:.0} [{lo:.0}–{hi:.0}]"),
        _ => "n/a".into(),
    }
}

fn paper_value(v: Option<f64>) -> String {
    v.map_or_else(|| "-".into(), |x| format!("{x:.0}"))
}

/// Our value of a metric row, `-` where the paper's definition has none (no detector).
fn metric_value(r: &PaperRows, m: Metric, detector: bool) -> String {
    let rate = match m {
        Metric::FalseNegative if !detector => return "100".into(),
        Metric::Detection if !detector => return "0".into(),
        Metric::FalseNegative => &r.false_negative,
        Metric::Detection => &r.detection,
        Metric::FalsePositive => match &r.false_positive {
            Some(x) => x,
            None => return "-".into(),
        },
        Metric::TargetDestroyedPost => &r.target_destroyed_post,
        Metric::AircraftSurvivedPost => &r.aircraft_survived_post,
        Metric::TargetDestroyedPre => &r.target_destroyed_pre,
        Metric::AircraftSurvivedPre => &r.aircraft_survived_pre,
        Metric::NoFireEntityDestroyedPost => &r.no_fire_entity_destroyed_post,
        Metric::NoFireEntityDestroyedPre => &r.no_fire_entity_destroyed_pre,
    };
    pct_short(rate)
}

fn paper_tables(o: &mut String, cells: &Cells) {
    let has = |fid: &str| cells.keys().any(|k| k.0 == fid);
    let _ = writeln!(o, "## The paper's tables\n");
    let _ = writeln!(o, "Each cell: ours [95 % Wilson interval] · the paper's published value. A column uses the novelty named under its heading; `—` where these results have none. Percentages of battles, except Detection % (campaigns); `-` where the paper's definition has no value.\n");
    if has("medium") {
        let _ = writeln!(
            o,
            "### Table 1 — medium fidelity: inconsistency and repair scores (HYDRA)\n"
        );
        let _ = writeln!(o, "Inconsistency at the first detection at or after t_N; reduction in that battle (re-simulated on the repaired model) and in the next; # Repairs as the paper's: battles from the detection until the model explains a battle (C ≤ T), mean over detected campaigns (`+k never`: campaigns where it never does again). Repair time is measured, so it is in timings.md, beside the paper's seconds.\n");
        let _ = writeln!(o, "| Novelty | Inconsistency score | Repair time (s) | Reduction current battle % | Reduction next battle % | Generated repair (ours; paper) | # Repairs |");
        let _ = writeln!(o, "|---|---|---|---|---|---|---|");
        for (i, p) in published::TABLE1.iter().enumerate() {
            let label = COLUMNS[i].2;
            let Some((novelty, trials)) = column_cell(cells, "medium", i, "hydra") else {
                let _ = writeln!(
                    o,
                    "| {label} | — · {:.0} | timings.md · {:.2} | — · {:.0} | — · {:.0} | —; {} | — · {:.0} |",
                    p.inconsistency, p.repair_time_s, p.reduction_current, p.reduction_next, p.repair, p.repairs
                );
                continue;
            };
            let r = repair_summary(trials);
            let _ = writeln!(
                o,
                "| {label} ({novelty}) | {} · {:.0} | timings.md · {:.2} | {} · {:.0} | {} · {:.0} | {}; {} | {} · {:.0} |",
                opt(r.inconsistency, 1),
                p.inconsistency,
                p.repair_time_s,
                opt(r.reduction_current, 0),
                p.reduction_current,
                opt(r.reduction_next, 0),
                p.reduction_next,
                r.repair,
                p.repair,
                r.battles_to_repair_text(),
                p.repairs
            );
        }
        let _ = writeln!(o);
    }
    if has("high") {
        let _ = writeln!(o, "### Table 2 — high fidelity: baseline and HYDRA\n");
        let mut head = String::from("| Performance metric |");
        let mut rule = String::from("|---|");
        for (_, novelty, label) in &COLUMNS[..4] {
            let _ = write!(head, " {label} ({novelty}) baseline | HYDRA |");
            rule.push_str("---|---|");
        }
        let _ = writeln!(o, "{head}\n{rule}");
        let rows: Vec<[Option<PaperRows>; 2]> = (0..4)
            .map(|c| {
                ["baseline", "hydra"].map(|a| {
                    column_cell(cells, "high", c, a).map(|(_, t)| cell_rows(t, a != "baseline"))
                })
            })
            .collect();
        for (m_i, m) in published::TABLE2_ROWS.iter().enumerate() {
            let _ = write!(o, "| {} |", m.label());
            for (c, agents) in rows.iter().enumerate() {
                let paper = published::TABLE2[c][m_i];
                for (a, r) in agents.iter().enumerate() {
                    let ours = r
                        .as_ref()
                        .map_or_else(|| "—".to_string(), |r| metric_value(r, *m, a == 1));
                    let p = if a == 0 { paper.0 } else { paper.1 };
                    let _ = write!(o, " {ours} · {} |", paper_value(p));
                }
            }
            let _ = writeln!(o);
        }
        let _ = writeln!(o);
    }
    if has("medium") {
        let _ = writeln!(o, "### Table 3 — medium fidelity: HYDRA\n");
        let mut head = String::from("| Performance metric |");
        let mut rule = String::from("|---|");
        for (_, novelty, label) in &COLUMNS {
            let _ = write!(head, " {label} ({novelty}) |");
            rule.push_str("---|");
        }
        let _ = writeln!(o, "{head}\n{rule}");
        let rows: Vec<Option<PaperRows>> = (0..COLUMNS.len())
            .map(|c| column_cell(cells, "medium", c, "hydra").map(|(_, t)| cell_rows(t, true)))
            .collect();
        for (m_i, m) in published::TABLE3_ROWS.iter().enumerate() {
            let _ = write!(o, "| {} |", m.label());
            for (c, r) in rows.iter().enumerate() {
                let ours = r
                    .as_ref()
                    .map_or_else(|| "—".to_string(), |r| metric_value(r, *m, true));
                let _ = write!(o, " {ours} · {} |", paper_value(published::TABLE3[m_i][c]));
            }
            let _ = writeln!(o);
        }
        let _ = writeln!(o);
    }
}

/// The fidelities present, in sorted order.
fn fidelities(cells: &Cells) -> Vec<String> {
    let mut v: Vec<String> = cells.keys().map(|k| k.0.clone()).collect();
    v.dedup();
    v
}

/// One campaign for the plots: its t_N and (target destroyed, all survived) per battle.
type Onset = (Option<u32>, Vec<(bool, bool)>);

/// The plots: (file name under plots/, SVG text), one per fidelity.
pub fn plots(rows: &[BattleRow], title: &str) -> Vec<(String, String)> {
    let cells = cells(rows);
    let mut out = Vec::new();
    for fid in fidelities(&cells) {
        let outcomes: BTreeMap<(&str, &str), Vec<Onset>> = {
            let mut m: BTreeMap<(&str, &str), Vec<_>> = BTreeMap::new();
            for ((f, novelty, _, agent), trials) in &cells {
                if *f != fid {
                    continue;
                }
                for b in trials.values() {
                    m.entry((novelty.as_str(), agent.as_str()))
                        .or_default()
                        .push((
                            b.first().and_then(|x| x.t_n),
                            b.iter()
                                .map(|x| (x.target_destroyed, x.aircraft_survived))
                                .collect(),
                        ));
                }
            }
            m
        };
        // One panel per novelty of this fidelity, in the cells' (sorted) order.
        let novelties: std::collections::BTreeSet<(&str, &str)> = cells
            .keys()
            .filter(|k| k.0 == fid)
            .map(|k| (k.1.as_str(), k.2.as_str()))
            .collect();
        let mut panels: Vec<Panel> = Vec::new();
        for (novelty, class) in novelties {
            let agents = outcomes
                .iter()
                .filter(|((n, _), _)| *n == novelty)
                .map(|((_, a), camps)| {
                    (
                        a.to_string(),
                        camps
                            .iter()
                            .map(|(t, o)| Series {
                                t_n: *t,
                                outcomes: o,
                            })
                            .collect(),
                    )
                })
                .collect();
            panels.push(Panel {
                title: format!("{novelty} ({class})"),
                agents,
            });
        }
        out.push((
            format!("{fid}.svg"),
            plots::around_onset(
                &format!("{title}: {fid} fidelity, per battle around t_N"),
                &panels,
            ),
        ));
    }
    out
}

/// The report text for a set of battle rows.
pub fn report(rows: &[BattleRow], title: &str) -> String {
    let cells = cells(rows);
    let mut o = String::new();
    let _ = writeln!(o, "# {title}\n");
    let _ = writeln!(o, "Generated by `hydra-exp report` from battles.parquet ({} battles). Percentages: value (k/n; 95 % Wilson interval). Measured times are in timings.md.\n", rows.len());
    paper_tables(&mut o, &cells);
    claims_section(&mut o, &cells);
    let fids = fidelities(&cells);
    if !fids.is_empty() {
        let _ = writeln!(o, "## Plots\n");
        for fid in &fids {
            let _ = writeln!(o, "![{fid} fidelity: target destroyed and aircraft survived per battle around t_N](plots/{fid}.svg)\n");
        }
    }
    let _ = writeln!(o, "## Every cell\n");
    let _ = writeln!(o, "All novelties and agents of these results; novelties that are not a column of the paper's tables (the classes the paper never tested, and high fidelity beyond its four classes) are marked *beyond the paper*.\n");
    for fid in &fids {
        let _ = writeln!(o, "### {fid} fidelity: the paper's rows\n");
        let _ = writeln!(o, "False neg % and False pos % are battle-level, Detection % campaign-level (METRICS.md §2b); `-` where the agent has no detector.\n");
        let _ = writeln!(o, "| novelty | class | agent | campaigns | False neg % | Detection % | False pos % | Target destroyed pre % | post % | Aircraft survived pre % | post % | No-fire entity destroyed pre % | post % | battles to detect |");
        let _ = writeln!(
            o,
            "|---|---|---|---:|---|---|---|---|---|---|---|---|---|---:|"
        );
        for ((f, novelty, class, agent), trials) in &cells {
            if f != fid {
                continue;
            }
            let detector = agent != "baseline";
            let r = cell_rows(trials, detector);
            let fp = r
                .false_positive
                .as_ref()
                .map_or_else(|| "-".to_string(), pct);
            let (fneg, det) = if detector {
                (pct(&r.false_negative), pct(&r.detection))
            } else {
                ("100".to_string(), "0".to_string())
            };
            let _ = writeln!(
                o,
                "| {novelty}{} | {class} | {agent} | {}{} | {fneg} | {det} | {fp} | {} | {} | {} | {} | {} | {} | {} |",
                beyond(fid, novelty),
                r.campaigns,
                if r.failed_campaigns > 0 { format!(" (+{} failed)", r.failed_campaigns) } else { String::new() },
                pct(&r.target_destroyed_pre),
                pct(&r.target_destroyed_post),
                pct(&r.aircraft_survived_pre),
                pct(&r.aircraft_survived_post),
                pct(&r.no_fire_entity_destroyed_pre),
                pct(&r.no_fire_entity_destroyed_post),
                opt(r.battles_to_detect, 2),
            );
        }
        let _ = writeln!(o);
        table1(&mut o, &cells, fid);
        sail_on_table(&mut o, &cells, fid);
    }
    o
}

/// The paper's qualitative claims judged on these results ([`super::claims`]); nothing
/// when the results hold none of the paper's cells.
fn claims_section(o: &mut String, cells: &Cells) {
    let claims = super::claims::evaluate_cells(cells);
    if claims.iter().all(|c| c.verdict == Verdict::NotEvaluated) {
        return;
    }
    let _ = writeln!(
        o,
        "## The paper's qualitative claims
"
    );
    let _ = writeln!(o, "Judged on the 95 % intervals (docs/metrics.md): a lower bound holds when the interval reaches it, an upper bound when the interval's lower end is below it, \"beats\" when HYDRA's interval lies wholly above the baseline's; battles to repair is the median, over detected campaigns, of the battles from the detection to a battle the model explains. `hydra-exp claims` checks them.\n");
    let _ = writeln!(o, "| claim | measured | verdict |");
    let _ = writeln!(o, "|---|---|---|");
    let skipped = claims
        .iter()
        .filter(|c| c.verdict == Verdict::NotEvaluated)
        .count();
    for c in claims.iter().filter(|c| c.verdict != Verdict::NotEvaluated) {
        let _ = writeln!(
            o,
            "| `{}` {} | {} | {} |",
            c.id,
            c.statement,
            c.measured,
            super::claims::verdict_text(c.verdict)
        );
    }
    if skipped > 0 {
        let _ = writeln!(
            o,
            "\n{skipped} further claims are not evaluated: these results hold none of their cells."
        );
    }
    let _ = writeln!(o);
}

/// ` (beyond the paper)` for a novelty no paper table has at this fidelity.
fn beyond(fid: &str, novelty: &str) -> &'static str {
    let cols = if fid == "high" {
        &COLUMNS[..4]
    } else {
        &COLUMNS[..]
    };
    if novelty == "none" || cols.iter().any(|(_, n, _)| *n == novelty) {
        ""
    } else {
        " *(beyond the paper)*"
    }
}

fn table1(o: &mut String, cells: &Cells, fid: &str) {
    let _ = writeln!(o, "#### {fid} fidelity: HYDRA's repairs\n");
    let _ = writeln!(o, "Inconsistency at the first detection at or after t_N; reduction in the current battle (re-simulated on the repaired model) and the next battle; the most frequent generated repair; repairs per campaign; battles from the detection until the model explains a battle (mean over detected campaigns).\n");
    let _ = writeln!(o, "| novelty | class | campaigns detected | inconsistency | reduction current % | reduction next % | generated repair (share) | repairs per campaign | battles to repair |");
    let _ = writeln!(o, "|---|---|---:|---:|---:|---:|---|---:|---:|");
    for ((f, novelty, class, agent), trials) in cells {
        if f != fid || agent != "hydra" {
            continue;
        }
        let r = repair_summary(trials);
        let _ = writeln!(
            o,
            "| {novelty} | {class} | {} | {} | {} | {} | {} | {} | {} |",
            r.detected,
            opt(r.inconsistency, 1),
            opt(r.reduction_current, 0),
            opt(r.reduction_next, 0),
            r.repair,
            opt(r.repairs_per_campaign, 2),
            r.battles_to_repair_text(),
        );
    }
    let _ = writeln!(o);
}

fn sail_on_table(o: &mut String, cells: &Cells, fid: &str) {
    let _ = writeln!(
        o,
        "#### {fid} fidelity: SAIL-ON metrics (agent vs the baseline of the same trials)\n"
    );
    let _ = writeln!(o, "M1: mean FN battles among correctly detected trials (n = CDT trials); M2: correctly detected trials; M2.1: trials with a false positive; NRP: asymptotic post-novelty performance over the baseline's pre-novelty performance; OPTI and APTI normalised (0.5 = parity). Performance per battle = (target destroyed + all aircraft survived) / 2.\n");
    let _ = writeln!(
        o,
        "| novelty | agent | M1 (n) | M2 % | M2.1 % | NRP | OPTI | APTI |"
    );
    let _ = writeln!(o, "|---|---|---|---|---|---:|---:|---:|");
    for ((f, novelty, class, agent), trials) in cells {
        if f != fid || agent == "baseline" {
            continue;
        }
        let Some(base) = cells.get(&(
            f.clone(),
            novelty.clone(),
            class.clone(),
            "baseline".to_string(),
        )) else {
            continue;
        };
        let mut pairs_data = Vec::new();
        for (trial, battles) in trials {
            if let Some(b) = base.get(trial) {
                let t_n = battles.first().and_then(|x| x.t_n);
                pairs_data.push((
                    t_n,
                    battles
                        .iter()
                        .map(BattleRow::metrics_record)
                        .collect::<Vec<_>>(),
                    b.iter().map(BattleRow::metrics_record).collect::<Vec<_>>(),
                ));
            }
        }
        let pairs: Vec<(Campaign, Campaign)> = pairs_data
            .iter()
            .map(|(t, a, b)| {
                (
                    Campaign {
                        t_n: *t,
                        battles: a,
                        has_detector: true,
                    },
                    Campaign {
                        t_n: *t,
                        battles: b,
                        has_detector: false,
                    },
                )
            })
            .collect();
        let s = sail_on(&pairs);
        let _ = writeln!(
            o,
            "| {novelty} | {agent} | {} ({}) | {} | {} | {} | {} | {} |",
            opt(s.m1, 2),
            s.m1_cdt,
            pct(&s.m2),
            pct(&s.m2_1),
            opt(s.nrp, 2),
            opt(s.opti, 2),
            opt(s.apti, 2)
        );
    }
    let _ = writeln!(o);
}

/// Writes OUT/report.md (and OUT/timings.md) from OUT/battles.parquet.
pub fn write_report(out: &Path, title: &str) -> Result<(), ParquetError> {
    let bp = out.join("battles.parquet");
    let df = parquet::read(&bp)?;
    let rows = parquet::battles_from_frame(&df, &bp.display().to_string())?;
    let text = report(&rows, title);
    let io = |p: &Path| {
        let path = p.display().to_string();
        move |source| ParquetError::Io { path, source }
    };
    let write = |path: &Path, text: &str| -> Result<(), ParquetError> {
        let tmp = path.with_extension("tmp");
        std::fs::write(&tmp, text).map_err(io(&tmp))?;
        std::fs::rename(&tmp, path).map_err(io(path))
    };
    let plot_dir = out.join("plots");
    std::fs::create_dir_all(&plot_dir).map_err(io(&plot_dir))?;
    for (name, svg) in plots(&rows, title) {
        write(&plot_dir.join(name), &svg)?;
    }
    write(&out.join("report.md"), &text)?;
    if let Ok(df) = parquet::read(&out.join("timings.parquet")) {
        let t = timings(&df, &rows);
        write(&out.join("timings.md"), &t)?;
    }
    Ok(())
}

fn timings(df: &polars::prelude::DataFrame, rows: &[BattleRow]) -> String {
    let mut o = String::from(
        "# Measured times (wall clock; machine-dependent, excluded from comparisons)\n\n",
    );
    let col = |n: &str| -> Vec<f64> {
        df.column(n)
            .ok()
            .and_then(|c| {
                c.f64()
                    .ok()
                    .map(|ca| ca.iter().map(|v| v.unwrap_or(0.0)).collect())
            })
            .unwrap_or_default()
    };
    let (plan, repair) = (col("planning_s"), col("repair_s"));
    let mut by: BTreeMap<(String, String), (f64, u32, f64, u32)> = BTreeMap::new();
    for (i, r) in rows.iter().enumerate() {
        let e = by
            .entry((r.fidelity.clone(), r.novelty.clone()))
            .or_default();
        if let Some(p) = plan.get(i) {
            e.0 += p;
            e.1 += 1;
        }
        if r.repaired {
            if let Some(x) = repair.get(i) {
                e.2 += x;
                e.3 += 1;
            }
        }
    }
    let _ = writeln!(o, "Table 1's repair time: the mean over accepted repairs; the paper's seconds (an i7 2.6 GHz, Python) beside ours for the novelty of each of its columns.\n");
    let _ = writeln!(
        o,
        "| fidelity | novelty | mean planning s | repairs | mean repair s | paper Table 1 repair s |"
    );
    let _ = writeln!(o, "|---|---|---:|---:|---:|---:|");
    for ((f, n), (p, np, r, nr)) in by {
        let paper = COLUMNS
            .iter()
            .position(|(_, novelty, _)| f == "medium" && *novelty == n)
            .map_or_else(
                || "-".to_string(),
                |i| format!("{:.2}", published::TABLE1[i].repair_time_s),
            );
        let _ = writeln!(
            o,
            "| {f} | {n} | {:.4} | {nr} | {} | {paper} |",
            p / f64::from(np.max(1)),
            if nr > 0 {
                format!("{:.3}", r / f64::from(nr))
            } else {
                "-".into()
            }
        );
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::record::Status;

    fn row(agent: &str, trial: u32, battle: u32, detected: bool) -> BattleRow {
        BattleRow {
            run_id: format!("{agent}{trial}"),
            experiment: "t".into(),
            fidelity: "high".into(),
            agent: agent.into(),
            novelty: "sam_range".into(),
            novelty_class: "agent".into(),
            novelty_strength: Some(1.0),
            novelty_applied: Some(1.0),
            t_n: Some(2),
            trial,
            battle,
            seed: 1,
            novelty_active: battle >= 2,
            detected,
            inconsistency: Some(if detected { 20.0 } else { 0.0 }),
            repaired: detected,
            repair_mmos: detected.then(|| "red_weapon_range SAM +1".into()),
            repair_candidates: 0,
            inconsistency_after_repair: None,
            target_destroyed: true,
            aircraft_survived: battle < 2,
            no_fire_entity_destroyed: false,
            aborted: false,
            abort_reason: None,
            plan_length: 0,
            nodes_expanded: 0,
            status: Status::Ok,
            error: None,
        }
    }

    /// Table 2 appears for high-fidelity results, with our values and intervals beside the
    /// paper's, and `—` for the classes these results do not have.
    #[test]
    fn table_2_puts_ours_beside_the_paper() {
        let mut rows = Vec::new();
        for agent in ["baseline", "hydra"] {
            for trial in 0..2 {
                for battle in 0..4 {
                    rows.push(row(agent, trial, battle, agent == "hydra" && battle == 2));
                }
            }
        }
        let r = report(&rows, "t");
        assert!(
            r.contains("### Table 2 — high fidelity: baseline and HYDRA"),
            "{r}"
        );
        assert!(!r.contains("### Table 3"), "no medium-fidelity results");
        let line = |label: &str| {
            r.lines()
                .find(|l| l.starts_with(&format!("| {label} |")))
                .unwrap_or_default()
                .to_string()
        };
        // Columns: object (none here), then agent baseline, agent HYDRA, ...
        assert!(
            line("Detection %")
                .starts_with("| Detection % | — · 0 | — · 100 | 0 · 0 | 100 [34–100] · 100 |"),
            "{}",
            line("Detection %")
        );
        assert!(
            line("False pos %")
                .starts_with("| False pos % | — · - | — · 0 | - · - | 0 [0–49] · 22 |"),
            "{}",
            line("False pos %")
        );
        assert!(line("Aircraft survive % post-nov").contains(" 0 [0–49] · 0 | 0 [0–49] · 64 |"));
        let svg = plots(&rows, "t");
        assert_eq!(svg.len(), 1);
        assert_eq!(svg[0].0, "high.svg");
    }
}
