//! Every numeric cell of the paper's Tables 1–3 beside ours, with an id and a verdict
//! (METRICS.md §2c): `agrees` iff the paper's value ± 0.5 (its rounding) meets our 95 %
//! interval, `near` iff our value is within 10 points of the paper's (for Table 1's
//! inconsistency score and # Repairs, which are not percentages: within 10 % of the
//! paper's value), `far` otherwise. Table 1's repair times are wall-clock seconds on other
//! hardware and live in timings.md: they are `not compared`, and like every `far` cell
//! need a reason in DIFFERENCES.md.
//!
//! Cell ids: `T<table>.<fidelity>.<class>.<agent>.<measure>`, e.g.
//! `T2.high.environment.hydra.detection`; Table 1's measures are `inconsistency`,
//! `repair_time`, `reduction_current`, `reduction_next` and `repairs`, Tables 2 and 3 use
//! [`Measure::id`].
//!
//! Invariant: a pure function of the columns; cells in table order (table, row, column).

use super::cells::{Columns, Estimate};
use super::published::{self, Measure, COLUMNS};

/// A cell's verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Agreement {
    /// The paper's value (± 0.5) meets our interval.
    Agrees,
    /// Within 10 points (10 % for non-percentages).
    Near,
    /// Further.
    Far,
    /// Not comparable (measured times).
    NotCompared,
    /// These results have no value for the cell.
    Missing,
}

impl Agreement {
    /// As printed.
    pub fn text(self) -> &'static str {
        match self {
            Agreement::Agrees => "agrees",
            Agreement::Near => "near",
            Agreement::Far => "far",
            Agreement::NotCompared => "not compared",
            Agreement::Missing => "missing",
        }
    }

    /// Whether DIFFERENCES.md must give the cell a reason.
    pub fn needs_reason(self) -> bool {
        matches!(self, Agreement::Far | Agreement::NotCompared)
    }
}

/// One numeric cell of the paper's tables.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperCell {
    /// The cell id, e.g. `T2.high.agent.hydra.detection`.
    pub id: String,
    /// 1, 2 or 3.
    pub table: u8,
    /// `medium` or `high`.
    pub fidelity: &'static str,
    /// Ours, when these results have it.
    pub ours: Option<Estimate>,
    /// The paper's printed value.
    pub paper: f64,
    /// Percentage (else a score or a count).
    pub percent: bool,
    /// The verdict.
    pub verdict: Agreement,
}

/// The verdict of `ours` against the paper's printed `paper`.
pub fn judge(ours: Option<&Estimate>, paper: f64, percent: bool) -> Agreement {
    let Some(e) = ours else {
        return Agreement::Missing;
    };
    if paper + 0.5 >= e.lo && paper - 0.5 <= e.hi {
        Agreement::Agrees
    } else if (e.value - paper).abs() <= if percent { 10.0 } else { 0.1 * paper.abs() } {
        Agreement::Near
    } else {
        Agreement::Far
    }
}

/// Our estimate of a Table 2 or 3 cell.
fn table_estimate(
    columns: &Columns,
    fid: &str,
    col: usize,
    agent: &str,
    m: Measure,
) -> Option<Estimate> {
    let (class, novelty, _) = COLUMNS[col];
    let c = columns.paper_column(fid, class, novelty)?;
    c.rate(agent, m).map(|(_, e)| e)
}

/// Table 1's numeric cells of column `col`: (measure id, ours, the paper's value, percent).
pub fn table1_values(
    columns: &Columns,
    col: usize,
) -> [(&'static str, Option<Estimate>, f64, bool); 4] {
    let (class, novelty, _) = COLUMNS[col];
    let p = &published::TABLE1[col];
    let s = columns
        .paper_column("medium", class, novelty)
        .and_then(|c| c.repair_stats("hydra"));
    let get = |f: fn(&super::cells::RepairStats) -> Option<Estimate>| s.as_ref().and_then(f);
    [
        (
            "inconsistency",
            get(|s| s.inconsistency),
            p.inconsistency,
            false,
        ),
        (
            "reduction_current",
            get(|s| s.reduction_current),
            p.reduction_current,
            true,
        ),
        (
            "reduction_next",
            get(|s| s.reduction_next),
            p.reduction_next,
            true,
        ),
        ("repairs", get(|s| s.battles_to_repair), p.repairs, false),
    ]
}

/// A compared cell: its id from its place, its verdict from the values.
fn compared(
    (table, fidelity): (u8, &'static str),
    class: &str,
    agent: &str,
    what: &str,
    ours: Option<Estimate>,
    paper: f64,
    percent: bool,
) -> PaperCell {
    PaperCell {
        id: format!("T{table}.{fidelity}.{class}.{agent}.{what}"),
        table,
        fidelity,
        verdict: judge(ours.as_ref(), paper, percent),
        ours,
        paper,
        percent,
    }
}

/// Every numeric cell of Tables 1–3, in table order.
pub fn paper_cells(columns: &Columns) -> Vec<PaperCell> {
    let mut out = Vec::new();
    for (col, (class, _, _)) in COLUMNS.iter().enumerate() {
        for (what, ours, paper, percent) in table1_values(columns, col) {
            out.push(compared(
                (1, "medium"),
                class,
                "hydra",
                what,
                ours,
                paper,
                percent,
            ));
        }
        out.push(PaperCell {
            id: format!("T1.medium.{class}.hydra.repair_time"),
            table: 1,
            fidelity: "medium",
            ours: None,
            paper: published::TABLE1[col].repair_time_s,
            percent: false,
            verdict: Agreement::NotCompared,
        });
    }
    for (m_i, m) in published::TABLE2_ROWS.iter().enumerate() {
        for (col, (class, _, _)) in COLUMNS[..4].iter().enumerate() {
            let (b, h) = published::TABLE2[col][m_i];
            for (agent, paper) in [("baseline", b), ("hydra", h)] {
                if let Some(paper) = paper {
                    let ours = table_estimate(columns, "high", col, agent, *m);
                    out.push(compared(
                        (2, "high"),
                        class,
                        agent,
                        m.id(),
                        ours,
                        paper,
                        true,
                    ));
                }
            }
        }
    }
    for (m_i, m) in published::TABLE3_ROWS.iter().enumerate() {
        for (col, (class, _, _)) in COLUMNS.iter().enumerate() {
            if let Some(paper) = published::TABLE3[m_i][col] {
                // The paper's one MF no-fire row is labelled pre-novelty but its value fits
                // post-novelty (METRICS.md §2b): it is compared as printed.
                let ours = table_estimate(columns, "medium", col, "hydra", *m);
                out.push(compared(
                    (3, "medium"),
                    class,
                    "hydra",
                    m.id(),
                    ours,
                    paper,
                    true,
                ));
            }
        }
    }
    out
}

/// Counts per (table, fidelity): agrees, near, far, not compared, missing.
pub fn counts(cells: &[PaperCell]) -> Vec<((u8, &'static str), [usize; 5])> {
    let mut out: Vec<((u8, &'static str), [usize; 5])> = Vec::new();
    for c in cells {
        let key = (c.table, c.fidelity);
        let i = match out.iter().position(|(k, _)| *k == key) {
            Some(i) => i,
            None => {
                out.push((key, [0; 5]));
                out.len() - 1
            }
        };
        out[i].1[c.verdict as usize] += 1;
    }
    out
}

/// The ids of cells that need a reason and whose id `differences` does not mention as
/// `` `ID` ``.
pub fn unexplained<'c>(cells: &'c [PaperCell], differences: &str) -> Vec<&'c PaperCell> {
    cells
        .iter()
        .filter(|c| c.verdict.needs_reason() && !differences.contains(&format!("`{}`", c.id)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::cells::Interval;

    fn e(value: f64, lo: f64, hi: f64) -> Estimate {
        Estimate {
            value,
            lo,
            hi,
            kind: Interval::Bootstrap,
        }
    }

    #[test]
    fn verdicts_follow_the_rounding_and_the_ten_points() {
        assert_eq!(
            judge(Some(&e(98.0, 96.0, 99.6)), 100.0, true),
            Agreement::Agrees
        );
        assert_eq!(
            judge(Some(&e(98.0, 96.0, 99.4)), 100.0, true),
            Agreement::Near,
            "100 − 0.5 lies above the interval"
        );
        assert_eq!(
            judge(Some(&e(92.0, 90.0, 94.0)), 100.0, true),
            Agreement::Near
        );
        assert_eq!(
            judge(Some(&e(68.0, 58.0, 76.0)), 94.0, true),
            Agreement::Far
        );
        assert_eq!(judge(Some(&e(6.6, 6.0, 7.2)), 10.0, false), Agreement::Far);
        assert_eq!(
            judge(Some(&e(1.43, 1.3, 1.6)), 1.0, false),
            Agreement::Agrees
        );
        assert_eq!(judge(None, 1.0, false), Agreement::Missing);
    }

    #[test]
    fn unexplained_cells_are_those_without_their_id_in_backticks() {
        let cell = |id: &str, verdict| PaperCell {
            id: id.into(),
            table: 2,
            fidelity: "high",
            ours: None,
            paper: 0.0,
            percent: true,
            verdict,
        };
        let cells = [
            cell("T2.high.object.baseline.detection", Agreement::Far),
            cell("T2.high.agent.hydra.detection", Agreement::Far),
            cell("T2.high.agent.baseline.detection", Agreement::Agrees),
        ];
        let text = "| `T2.high.object.baseline.detection` | reason |\nT2.high.agent.hydra.detection without ticks";
        let missing: Vec<&str> = unexplained(&cells, text)
            .iter()
            .map(|c| c.id.as_str())
            .collect();
        assert_eq!(missing, ["T2.high.agent.hydra.detection"]);
    }
}
