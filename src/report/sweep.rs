//! The report of a sweep: for every axis, one table per fidelity (and per value of the
//! other axes) with one row per value and agent: the paper's rows (detection, false
//! positives, false negatives, target destroyed, also within the rules of engagement, and
//! aircraft survived post-novelty) and
//! the repairs per campaign, each with its 95 % interval; and one SVG per table group with
//! each measure plotted against the axis's values, bands for the intervals.
//!
//! Invariants: a pure function of the battle rows and the experiment seed. A table row
//! pools the novelties of its point: each (novelty, trial) is one campaign, and the
//! intervals come from [`super::cells`] exactly as for the paper's tables (Wilson for
//! detection, the campaign bootstrap for battle-level rates). Paper values appear only in a
//! table of one novelty that reproduces a paper column, on the row whose every swept
//! setting equals the paper's ([`super::published::PAPER_SETTINGS`]).

use std::collections::BTreeMap;
use std::fmt::Write as _;

use super::cells::{cells, Column, Columns, Estimate};
use super::plots::{esc, svg_open};
use super::published;
use crate::config::sweep::AxisValue;
use crate::metrics::Measure;
use crate::results::record::BattleRow;

/// The rate columns of a sweep table, in order. Target destroyed within the rules of
/// engagement is there because plain target destroyed rewards an agent that has not
/// learnt a no-fire entity (METRICS.md §2c): in experiments/ablation-budget.yaml a budget
/// too small to find that repair "wins" on target destroyed by firing anyway.
pub const MEASURES: [Measure; 6] = [
    Measure::Detection,
    Measure::FalsePositive,
    Measure::FalseNegative,
    Measure::TargetDestroyedPost,
    Measure::TargetDestroyedRoePost,
    Measure::AircraftSurvivedPost,
];

/// The axis keys of `rows` (those of the first row), in order.
pub fn axes(rows: &[BattleRow]) -> Vec<String> {
    rows.first()
        .map(|r| r.sweep.iter().map(|(k, _)| k.clone()).collect())
        .unwrap_or_default()
}

/// The value of axis `key` in `row`.
fn value<'r>(row: &'r BattleRow, key: &str) -> Option<&'r AxisValue> {
    row.sweep.iter().find(|(k, _)| k == key).map(|(_, v)| v)
}

/// The distinct values of axis `key`, in order of first appearance (the sweep's order).
fn values_of<'r>(rows: &'r [BattleRow], key: &str) -> Vec<&'r AxisValue> {
    let mut out: Vec<&AxisValue> = Vec::new();
    for r in rows {
        if let Some(v) = value(r, key) {
            if !out.iter().any(|o| o.label() == v.label()) {
                out.push(v);
            }
        }
    }
    out
}

/// The rows of one sweep point × fidelity, every (novelty, trial) made one campaign of a
/// single pooled column (`novelty` = the point's only novelty, or `all`).
fn pooled(rows: &[&BattleRow]) -> Vec<BattleRow> {
    let mut novelties: Vec<&str> = rows.iter().map(|r| r.novelty.as_str()).collect();
    novelties.sort_unstable();
    novelties.dedup();
    let single = novelties.len() == 1;
    let trials = rows.iter().map(|r| r.trial).max().map_or(1, |t| t + 1);
    rows.iter()
        .map(|r| {
            let k = novelties.iter().position(|n| *n == r.novelty).unwrap_or(0) as u32;
            let mut p = (*r).clone();
            if !single {
                p.novelty = "all".into();
                p.novelty_class = "all".into();
                p.trial = k * trials + r.trial;
            }
            p
        })
        .collect()
}

/// One row of a sweep table: one value of the axis, one agent.
pub struct Row {
    /// The value's label.
    pub label: String,
    /// The value as a number (numeric axes).
    pub x: Option<f64>,
    /// The agent.
    pub agent: String,
    /// Per measure of [`MEASURES`]: ours, with its interval.
    pub rates: Vec<Option<Estimate>>,
    /// Accepted repairs per campaign at or after t_N.
    pub repairs: Option<Estimate>,
    /// Per measure: the paper's value, where this row is the paper's setting.
    pub paper: Vec<Option<f64>>,
}

fn cell(e: Option<&Estimate>) -> String {
    e.map_or("–".into(), |e| e.short(1))
}

/// Appends the sweep section to `o`; returns the plots (file name under plots/, SVG,
/// caption).
pub fn section(o: &mut String, rows: &[BattleRow], seed: u64) -> Vec<(String, String, String)> {
    let keys = axes(rows);
    let mut svgs = Vec::new();
    let _ = writeln!(o, "## Sweep\n");
    let _ = writeln!(
        o,
        "{} axes: {}. One table per axis and fidelity (and per value of the other axes); one row per value and agent. Each row pools the point's novelties: every (novelty, trial) is one campaign. Percentages: value [95 % interval] (Wilson for detection, the campaign bootstrap for battle-level rates and repairs). Paper values only where every swept setting is the paper's and the table has one novelty that is a paper column.\n",
        keys.len(),
        keys.iter()
            .map(|k| {
                let vs: Vec<String> = values_of(rows, k).iter().map(|v| v.label()).collect();
                format!("`{k}` ∈ {{{}}}", vs.join(", "))
            })
            .collect::<Vec<_>>()
            .join("; ")
    );
    for (ai, key) in keys.iter().enumerate() {
        // Groups: the combinations of the other axes' values, in order of appearance.
        let mut groups: Vec<(String, Vec<&BattleRow>)> = Vec::new();
        for r in rows {
            let label: Vec<String> = keys
                .iter()
                .filter(|k| *k != key)
                .filter_map(|k| value(r, k).map(|v| format!("`{k}` = {}", v.label())))
                .collect();
            let label = label.join(", ");
            match groups.iter_mut().find(|(l, _)| *l == label) {
                Some((_, g)) => g.push(r),
                None => groups.push((label, vec![r])),
            }
        }
        for (gi, (glabel, group)) in groups.iter().enumerate() {
            let mut fids: Vec<&str> = group.iter().map(|r| r.fidelity.name()).collect();
            fids.sort_unstable();
            fids.dedup();
            let mut series: Vec<(String, Vec<Row>)> = Vec::new();
            for fid in &fids {
                let of_fid: Vec<BattleRow> = group
                    .iter()
                    .filter(|r| r.fidelity.name() == *fid)
                    .map(|r| (*r).clone())
                    .collect();
                let table = table_rows(&of_fid, key, seed);
                let _ = writeln!(
                    o,
                    "### `{key}`, {fid} fidelity{}\n",
                    if glabel.is_empty() {
                        String::new()
                    } else {
                        format!(" ({glabel})")
                    }
                );
                let _ = write!(o, "| `{key}` | agent |");
                for m in MEASURES {
                    let _ = write!(o, " {} |", m.label());
                }
                let _ = writeln!(o, " Repairs per campaign post-nov |");
                let _ = writeln!(o, "|---|---|{}---|", "---|".repeat(MEASURES.len()));
                for r in &table {
                    let _ = write!(o, "| {} | {} |", r.label, r.agent);
                    for (e, p) in r.rates.iter().zip(&r.paper) {
                        let paper = p.map_or(String::new(), |p| format!(" (paper {p:.0})"));
                        let _ = write!(o, " {}{paper} |", cell(e.as_ref()));
                    }
                    let _ = writeln!(o, " {} |", r.repairs.map_or("–".into(), |e| e.short(2)));
                }
                let _ = writeln!(o);
                let mut by_agent: BTreeMap<String, Vec<Row>> = BTreeMap::new();
                for r in table {
                    by_agent.entry(r.agent.clone()).or_default().push(r);
                }
                for (agent, rs) in by_agent {
                    series.push((format!("{fid} {agent}"), rs));
                }
            }
            let name = format!(
                "sweep-{ai}-{}{}.svg",
                file_safe(key),
                if groups.len() > 1 {
                    format!("-{gi}")
                } else {
                    String::new()
                }
            );
            let title = format!(
                "{key}{}",
                if glabel.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", glabel.replace('`', ""))
                }
            );
            let svg = plot(&title, key, &series);
            let caption = format!("Each measure against `{key}`{}: one line per fidelity and agent, 95 % bands as in the table.", if glabel.is_empty() { String::new() } else { format!(" ({glabel})") });
            let _ = writeln!(o, "![{title}](plots/{name})\n\n*{caption}*\n");
            svgs.push((name, svg, caption));
        }
    }
    svgs
}

/// The rows of one table (`rows` of one fidelity and one value of every other axis): per
/// value of `key` (in order), per agent.
pub fn table_rows(rows: &[BattleRow], key: &str, seed: u64) -> Vec<Row> {
    let mut out = Vec::new();
    for v in values_of(rows, key) {
        let point: Vec<&BattleRow> = rows
            .iter()
            .filter(|r| value(r, key).is_some_and(|x| x.label() == v.label()))
            .collect();
        let paper_setting = point.first().is_some_and(|r| {
            r.sweep
                .iter()
                .all(|(k, v)| published::is_paper_setting(k, &v.label()))
        });
        let pooled = pooled(&point);
        let cs = cells(&pooled);
        let columns = Columns::new(&cs, seed);
        let Some(col) = columns.by_key.values().next() else {
            continue;
        };
        for agent in col.agents.keys() {
            out.push(row(col, agent, v, paper_setting));
        }
    }
    out
}

fn row(col: &Column, agent: &str, v: &AxisValue, paper_setting: bool) -> Row {
    let paper_col = published::COLUMNS
        .iter()
        .position(|(class, novelty, _)| *class == col.class && *novelty == col.novelty);
    Row {
        label: v.label(),
        x: v.as_f64(),
        agent: agent.to_string(),
        rates: MEASURES
            .iter()
            .map(|m| col.rate(agent, *m).map(|(_, e)| e))
            .collect(),
        repairs: col.repair_stats(agent).and_then(|s| s.repairs_per_campaign),
        paper: MEASURES
            .iter()
            .map(|m| {
                let c = paper_col.filter(|_| paper_setting)?;
                published::value(col.fidelity, c, agent, *m)
            })
            .collect(),
    }
}

fn file_safe(key: &str) -> String {
    key.chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect()
}

const W: f64 = 300.0;
const H: f64 = 210.0;
const ML: f64 = 46.0;
const MB: f64 = 40.0;
const MT: f64 = 26.0;
const COLOURS: [&str; 6] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#7f7f7f", "#ff7f0e",
];

/// The SVG: one panel per measure, x the axis's values (numeric: to scale, logarithmic
/// when positive and spanning a factor ≥ 20; otherwise evenly spaced labels), y 0–100 %.
fn plot(title: &str, key: &str, series: &[(String, Vec<Row>)]) -> String {
    let labels: Vec<(String, Option<f64>)> = {
        let mut v: Vec<(String, Option<f64>)> = Vec::new();
        for (_, rs) in series {
            for r in rs {
                if !v.iter().any(|(l, _)| *l == r.label) {
                    v.push((r.label.clone(), r.x));
                }
            }
        }
        v
    };
    let numeric = labels.iter().all(|(_, x)| x.is_some()) && labels.len() > 1;
    let xs: Vec<f64> = labels.iter().filter_map(|(_, x)| *x).collect();
    let (lo, hi) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(*x), b.max(*x))
        });
    let log = numeric && lo > 0.0 && hi / lo >= 20.0;
    let t = |x: f64| if log { x.ln() } else { x };
    let pos = |label: &str, x: Option<f64>| -> f64 {
        match (numeric, x) {
            (true, Some(x)) if hi > lo => (t(x) - t(lo)) / (t(hi) - t(lo)),
            _ => {
                let i = labels.iter().position(|(l, _)| l == label).unwrap_or(0);
                (i as f64 + 0.5) / labels.len().max(1) as f64
            }
        }
    };
    let cols = 3usize;
    let panels = MEASURES.len() + 1;
    let rows = panels.div_ceil(cols);
    let (width, height) = (W * cols as f64, 30.0 + H * rows as f64);
    let mut s = svg_open(width, height, title);
    for (mi, m) in MEASURES.iter().enumerate() {
        let (ox, oy) = ((mi % cols) as f64 * W, 30.0 + (mi / cols) as f64 * H);
        let (x0, y0, w, h) = (ox + ML, oy + MT, W - ML - 14.0, H - MT - MB);
        let _ = writeln!(
            s,
            r#"<g><text x="{x0:.1}" y="{:.1}" font-weight="bold">{}</text>"#,
            oy + 16.0,
            esc(m.label())
        );
        let _ = writeln!(
            s,
            r##"<rect x="{x0:.1}" y="{y0:.1}" width="{w:.1}" height="{h:.1}" fill="none" stroke="#999"/>"##
        );
        for p in [0.0, 50.0, 100.0] {
            let y = y0 + h * (1.0 - p / 100.0);
            let _ = writeln!(
                s,
                r##"<text x="{:.1}" y="{:.1}" text-anchor="end">{p:.0}</text><line x1="{x0:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#eee"/>"##,
                x0 - 4.0,
                y + 4.0,
                x0 + w
            );
        }
        for (l, x) in &labels {
            let px = x0 + w * pos(l, *x);
            let shown: String = l
                .chars()
                .rev()
                .take(14)
                .collect::<Vec<_>>()
                .into_iter()
                .rev()
                .collect();
            let _ = writeln!(
                s,
                r#"<text x="{px:.1}" y="{:.1}" text-anchor="middle" font-size="9">{}</text>"#,
                y0 + h + 12.0,
                esc(&shown)
            );
        }
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}{}</text>"#,
            x0 + w / 2.0,
            y0 + h + 28.0,
            esc(key),
            if log { " (log scale)" } else { "" }
        );
        for (si, (_, rs)) in series.iter().enumerate() {
            let c = COLOURS[si % COLOURS.len()];
            let pts: Vec<(f64, &Estimate)> = rs
                .iter()
                .filter_map(|r| {
                    r.rates[mi]
                        .as_ref()
                        .map(|e| (x0 + w * pos(&r.label, r.x), e))
                })
                .collect();
            let y = |v: f64| y0 + h * (1.0 - v.clamp(0.0, 100.0) / 100.0);
            if pts.len() > 1 {
                let band: Vec<String> = pts
                    .iter()
                    .map(|(x, e)| format!("{x:.1},{:.1}", y(e.hi)))
                    .chain(
                        pts.iter()
                            .rev()
                            .map(|(x, e)| format!("{x:.1},{:.1}", y(e.lo))),
                    )
                    .collect();
                let _ = writeln!(
                    s,
                    r#"<polygon points="{}" fill="{c}" fill-opacity="0.15" stroke="none"/>"#,
                    band.join(" ")
                );
                let line: Vec<String> = pts
                    .iter()
                    .map(|(x, e)| format!("{x:.1},{:.1}", y(e.value)))
                    .collect();
                let _ = writeln!(
                    s,
                    r#"<polyline points="{}" fill="none" stroke="{c}" stroke-width="1.8"/>"#,
                    line.join(" ")
                );
            }
            for (x, e) in &pts {
                let _ = writeln!(
                    s,
                    r#"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="{c}"/><circle cx="{x:.1}" cy="{:.1}" r="2.6" fill="{c}"/>"#,
                    y(e.lo),
                    y(e.hi),
                    y(e.value)
                );
            }
        }
        s.push_str("</g>\n");
    }
    // The legend fills the last panel's slot.
    let (ox, oy) = (
        (MEASURES.len() % cols) as f64 * W,
        30.0 + (MEASURES.len() / cols) as f64 * H,
    );
    for (si, (name, _)) in series.iter().enumerate() {
        let c = COLOURS[si % COLOURS.len()];
        let y = oy + MT + 16.0 * si as f64;
        let _ = writeln!(
            s,
            r#"<line x1="{:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{c}" stroke-width="2"/><text x="{:.1}" y="{:.1}">{}</text>"#,
            ox + ML,
            ox + ML + 22.0,
            ox + ML + 28.0,
            y + 4.0,
            esc(name)
        );
    }
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows() -> Vec<BattleRow> {
        let mut out = Vec::new();
        for (ti, t) in [0.5f64, 2.0, 8.0].iter().enumerate() {
            for trial in 0..4 {
                for b in 0..6 {
                    let mut r = BattleRow::fixture("hydra", trial, b);
                    r.run_id = format!("{ti}-{trial}");
                    r.sweep = vec![("inconsistency.threshold".into(), AxisValue::Float(*t))];
                    // Fewer flags as the threshold grows: pre-novelty flags only at 0.5.
                    r.detected = (b < 2 && ti == 0) || (b >= 2 && ti < 2);
                    r.target_destroyed = true;
                    out.push(r);
                }
            }
        }
        out
    }

    #[test]
    fn one_row_per_value_with_the_measured_trend() {
        let rows = rows();
        let t = table_rows(&rows, "inconsistency.threshold", 1);
        let labels: Vec<&str> = t.iter().map(|r| r.label.as_str()).collect();
        assert_eq!(labels, ["0.5", "2", "8"]);
        let fp: Vec<f64> = t
            .iter()
            .map(|r| r.rates[1].map_or(-1.0, |e| e.value))
            .collect();
        assert_eq!(fp, [100.0, 0.0, 0.0]);
        let fneg: Vec<f64> = t
            .iter()
            .map(|r| r.rates[2].map_or(-1.0, |e| e.value))
            .collect();
        assert_eq!(fneg, [0.0, 0.0, 100.0]);
        let mut o = String::new();
        let svgs = section(&mut o, &rows, 1);
        assert!(
            o.contains("### `inconsistency.threshold`, high fidelity"),
            "{o}"
        );
        assert_eq!(svgs.len(), 1);
        assert!(!svgs[0].1.contains("(log scale)") && svgs[0].1.starts_with("<svg"));
        // The fixture is HF sam_range, the paper's agent column: the paper's values appear
        // on the paper's threshold (0.5) only.
        assert_eq!(t[0].paper[0], Some(100.0), "Table 2's HYDRA detection");
        assert!(t[1..].iter().all(|r| r.paper.iter().all(Option::is_none)));
    }

    #[test]
    fn two_axes_give_one_table_per_value_of_the_other() {
        let mut rows = rows();
        for r in &mut rows {
            let b = if r.trial % 2 == 0 { 100 } else { 200 };
            r.sweep.push(("repair.budget".into(), AxisValue::Int(b)));
            r.run_id = format!("{}-{b}", r.run_id);
        }
        let mut o = String::new();
        let svgs = section(&mut o, &rows, 1);
        let heads = |needle: &str| o.matches(needle).count();
        assert_eq!(
            heads("### `inconsistency.threshold`, high fidelity (`repair.budget` = "),
            2
        );
        assert_eq!(
            heads("### `repair.budget`, high fidelity (`inconsistency.threshold` = "),
            3
        );
        assert_eq!(svgs.len(), 5);
        // Neither budget is alone the paper's setting with the paper's threshold off: only
        // rows at threshold 0.5 and budget 200 may show paper values.
        assert!(o.contains("(paper 100)"), "{o}");
    }
}
