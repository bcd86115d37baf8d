//! report.md from battles.parquet (and run.json for what was run): what was run, how many
//! of the paper's cells ours agree with, the paper's Tables 1–3 with the published values
//! ([`super::published`]) beside ours, the paper's claims judged ([`super::claims`]), the
//! sensitivity to the novelty-strength truncation when its results are given, the false
//! alarms before the novelty ([`super::false_alarms`]), SVG plots of
//! every battle around t_N, every paper cell by id ([`super::agreement`]), then every cell
//! (fidelity × novelty × agent) with the paper's rows, HYDRA's repairs and the SAIL-ON
//! metrics; measured times go to timings.md, never into report.md.
//!
//! Invariants: report.md and the plots are a pure function of battles.parquet and the
//! experiment seed (groups in sorted order, fixed number formats, a seeded bootstrap), so
//! they are byte-identical whenever the results are; every number pooled over battles or
//! averaged over campaigns carries its campaign-bootstrap interval, every campaign-level
//! rate its Wilson interval, and every table states its n.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use super::agreement::{self, Agreement};
use super::cells::{cells, Column, Columns, Estimate};
use super::claims::{self, Verdict};
use super::plots::{self, Panel, Series};
use super::published::{self, Measure, COLUMNS};
use crate::metrics::{sail_on, BattleRecord, Campaign, Rate};
use crate::results::parquet::{self, ParquetError};
use crate::results::record::BattleRow;

/// What the report says about how the results were made (from run.json).
#[derive(Debug, Clone, Default)]
pub struct Context {
    /// The experiment seed: the root of every battle key and of the bootstrap streams.
    pub seed: u64,
    /// What was run, when run.json says it.
    pub setup: Option<Setup>,
    /// Why the seed or the design is not known (no run.json, unreadable, no design).
    pub missing: Option<String>,
}

/// The experiment's design, as run.json records it.
#[derive(Debug, Clone, Default)]
pub struct Setup {
    /// Trials per column.
    pub trials: u64,
    /// Battles per campaign.
    pub battles: u64,
    /// One line per novelty: name, class, onset and strength distributions.
    pub novelties: Vec<NoveltySetup>,
}

/// One novelty's distributions.
#[derive(Debug, Clone, Default)]
pub struct NoveltySetup {
    /// Label.
    pub name: String,
    /// Class.
    pub class: String,
    /// `U{min..max}`.
    pub onset: String,
    /// e.g. `radius (cells) ~ N(1, 0.4) truncated to [1, 2]`.
    pub strength: String,
}

impl Context {
    /// The context of a results directory: its run.json, or seed 0 and no setup.
    pub fn of_dir(dir: &Path) -> Self {
        let m = match crate::results::manifest::read_manifest(dir) {
            Ok(Some(m)) => m,
            Ok(None) => {
                return Context {
                    missing: Some("no run.json beside battles.parquet".into()),
                    ..Context::default()
                }
            }
            Err(e) => {
                return Context {
                    missing: Some(format!("run.json cannot be read ({e})")),
                    ..Context::default()
                }
            }
        };
        let setup = setup(&m.config);
        Context {
            seed: m.seed,
            missing: setup
                .is_none()
                .then(|| "run.json records no experiment design".to_string()),
            setup,
        }
    }
}

fn setup(config: &serde_json::Value) -> Option<Setup> {
    let e = config.get("experiment")?;
    let num = |v: &serde_json::Value| v.as_f64().map(|x| format!("{x}"));
    let novelties = config
        .get("novelties")?
        .as_array()?
        .iter()
        .filter_map(|entry| {
            let n = entry.get("novelty").filter(|n| !n.is_null())?;
            let s = n.get("strength")?;
            let text = |k: &str| s.get(k).and_then(num).unwrap_or_else(|| "?".into());
            let strength = match s.get("fixed").and_then(num) {
                Some(f) => format!(
                    "{} ({}) fixed at {f}",
                    s.get("param")?.as_str()?,
                    s.get("unit")?.as_str()?
                ),
                None => format!(
                    "{} ({}) ~ N({}, {}) truncated to [{}, {}]{}",
                    s.get("param")?.as_str()?,
                    s.get("unit")?.as_str()?,
                    text("mean"),
                    text("sd"),
                    text("min"),
                    text("max"),
                    if s.get("round").and_then(|r| r.as_bool()) == Some(true) {
                        ", rounded"
                    } else {
                        ""
                    }
                ),
            };
            let onset = n.get("onset")?;
            Some(NoveltySetup {
                name: n.get("name")?.as_str()?.to_string(),
                class: n.get("class")?.as_str()?.to_string(),
                onset: format!(
                    "U{{{}..{}}}",
                    onset.get("min").and_then(num)?,
                    onset.get("max").and_then(num)?
                ),
                strength,
            })
        })
        .collect();
    Some(Setup {
        trials: e.get("trials")?.as_u64()?,
        battles: e.get("battles")?.as_u64()?,
        novelties,
    })
}

fn opt(x: Option<f64>, digits: usize) -> String {
    x.map_or_else(|| "n/a".into(), |v| format!("{v:.digits$}"))
}

fn est(e: Option<&Estimate>, digits: usize) -> String {
    e.map_or_else(|| "n/a".into(), |e| e.short(digits))
}

/// A rate with its count and interval: `98 (754/773; 96–98)`.
fn counted(r: Option<&(Rate, Estimate)>) -> String {
    r.map_or_else(
        || "-".into(),
        |(r, e)| format!("{:.0} ({}/{}; {:.0}–{:.0})", e.value, r.k, r.n, e.lo, e.hi),
    )
}

fn paper_value(v: Option<f64>) -> String {
    v.map_or_else(|| "-".into(), |x| format!("{x:.0}"))
}

/// The extra rows of Tables 2 and 3 that the paper does not print: the rules-of-engagement
/// target (METRICS.md §2c) and SAIL-ON's M1 and M2.1.
#[derive(Clone, Copy)]
enum Extra {
    Rate(Measure),
    M1,
    M2_1,
}

const EXTRA_ROWS: [Extra; 4] = [
    Extra::Rate(Measure::TargetDestroyedRoePost),
    Extra::Rate(Measure::TargetDestroyedRoePre),
    Extra::M1,
    Extra::M2_1,
];

impl Extra {
    fn label(self) -> &'static str {
        match self {
            Extra::Rate(m) => m.label(),
            Extra::M1 => "Time to detect, SAIL-ON M1 (battles)",
            Extra::M2_1 => "False-positive campaigns, SAIL-ON M2.1 %",
        }
    }

    fn value(self, c: Option<&Column>, agent: &str) -> String {
        let Some(c) = c else { return "—".into() };
        match self {
            Extra::Rate(m) => est(c.rate(agent, m).map(|(_, e)| e).as_ref(), 0),
            _ if agent == "baseline" => "-".into(),
            Extra::M1 => c.agent(agent).map_or_else(
                || "—".into(),
                |a| est(c.mean(&a.rows.m1_values()).as_ref(), 2),
            ),
            Extra::M2_1 => c.agent(agent).map_or_else(
                || "—".into(),
                |a| est(super::cells::wilson(&a.rows.m2_1()).as_ref(), 0),
            ),
        }
    }
}

/// `n: Object 96 campaigns (773 pre-, 1147 post-novelty battles), …` for a table's columns;
/// the agents' counts apart where they differ.
fn n_line(cols: &[(usize, Option<&Column>)], agents: &[&str]) -> String {
    let parts: Vec<String> = cols
        .iter()
        .map(|(i, c)| {
            let label = COLUMNS[*i].2;
            let each: Vec<(&str, String)> = agents
                .iter()
                .filter_map(|agent| {
                    let c = (*c)?;
                    let (a, (pre, post)) = (c.agent(agent)?, c.battles(agent)?);
                    Some((
                        *agent,
                        format!(
                            "{} campaigns ({pre} pre-, {post} post-novelty battles)",
                            a.rows.campaigns
                        ),
                    ))
                })
                .collect();
            match each.as_slice() {
                [] => format!("{label} —"),
                [(_, one), rest @ ..] if rest.iter().all(|(_, x)| x == one) => {
                    format!("{label} {one}")
                }
                many => format!(
                    "{label} {}",
                    many.iter()
                        .map(|(a, x)| format!("{a} {x}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            }
        })
        .collect();
    format!("n per column: {}.", parts.join("; "))
}

fn paper_tables(o: &mut String, columns: &Columns) {
    let has = |fid: &str| columns.of_fidelity(fid).next().is_some();
    let _ = writeln!(o, "## The paper's tables\n");
    let _ = writeln!(o, "Each cell: ours [95 % interval] · the paper's published value. Intervals: campaign-cluster bootstrap (whole campaigns resampled, B = 2000) for every rate pooled over battles and every mean over campaigns; Wilson for Detection % and M2.1, which count campaigns (docs/metrics.md). A column uses the novelty named under its heading; `—` where these results have none; `-` where the paper's definition has no value. Rows below the paper's are ours only.\n");
    if has("medium") {
        let _ = writeln!(
            o,
            "### Table 1 — medium fidelity: inconsistency and repair scores (HYDRA)\n"
        );
        let _ = writeln!(o, "Inconsistency at the first detection at or after t_N; reduction in that battle (re-simulated on the repaired model) and in the next; # Repairs as the paper's: battles from the detection until the model explains a battle (C ≤ T), mean over the detected campaigns that settle (`+k never`: campaigns where it never does again). Means over detected campaigns with their bootstrap intervals. Repair time is measured, so it is in timings.md, beside the paper's seconds.\n");
        let _ = writeln!(o, "| Novelty | Inconsistency score | Repair time (s) | Reduction current battle % | Reduction next battle % | Generated repair (ours; paper) | # Repairs |");
        let _ = writeln!(o, "|---|---|---|---|---|---|---|");
        let mut ns = Vec::new();
        for (i, p) in published::TABLE1.iter().enumerate() {
            let (class, novelty, label) = COLUMNS[i];
            let column = columns.paper_column("medium", class, novelty);
            let stats = column.and_then(|c| c.repair_stats("hydra"));
            let [inc, cur, next, rep] = agreement::table1_values(columns, i);
            let cell = |v: &Option<Estimate>, digits| {
                v.as_ref()
                    .map_or_else(|| "—".to_string(), |e| e.short(digits))
            };
            let (name, repair, never) = match (&column, &stats) {
                (Some(c), Some(s)) => {
                    let scored = c.agent("hydra").map_or(0, |a| a.rows.campaigns);
                    ns.push(format!("{label} {} of {scored}", s.detected));
                    (
                        format!("{label} ({})", c.novelty),
                        s.top.as_ref().map_or_else(
                            || "none".to_string(),
                            |(m, n)| format!("{m} ({n}/{})", s.detected),
                        ),
                        if s.never > 0 {
                            format!(" (+{} never)", s.never)
                        } else {
                            String::new()
                        },
                    )
                }
                _ => (label.to_string(), "—".to_string(), String::new()),
            };
            let _ = writeln!(
                o,
                "| {name} | {} · {:.0} | timings.md · {:.2} | {} · {:.0} | {} · {:.0} | {repair}; {} | {}{never} · {:.0} |",
                cell(&inc.1, 1),
                p.inconsistency,
                p.repair_time_s,
                cell(&cur.1, 0),
                p.reduction_current,
                cell(&next.1, 0),
                p.reduction_next,
                p.repair,
                cell(&rep.1, 2),
                p.repairs
            );
        }
        let _ = writeln!(
            o,
            "\nn: campaigns detected at or after t_N, of campaigns: {}.\n",
            ns.join("; ")
        );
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
        let cols: Vec<(usize, Option<&Column>)> = (0..4)
            .map(|i| (i, columns.paper_column("high", COLUMNS[i].0, COLUMNS[i].1)))
            .collect();
        for (m_i, m) in published::TABLE2_ROWS.iter().enumerate() {
            let _ = write!(o, "| {} |", m.label());
            for (c, col) in &cols {
                let paper = published::TABLE2[*c][m_i];
                for (a, agent) in ["baseline", "hydra"].iter().enumerate() {
                    let ours = col.map_or_else(
                        || "—".to_string(),
                        |col| est(col.rate(agent, *m).map(|(_, e)| e).as_ref(), 0),
                    );
                    let ours = if ours == "n/a" { "-".to_string() } else { ours };
                    let p = if a == 0 { paper.0 } else { paper.1 };
                    let _ = write!(o, " {ours} · {} |", paper_value(p));
                }
            }
            let _ = writeln!(o);
        }
        for x in EXTRA_ROWS {
            let _ = write!(o, "| {} |", x.label());
            for (_, col) in &cols {
                for agent in ["baseline", "hydra"] {
                    let _ = write!(o, " {} |", x.value(*col, agent));
                }
            }
            let _ = writeln!(o);
        }
        let _ = writeln!(
            o,
            "\n{} Baseline and HYDRA share the trials of a column (paired).\n",
            n_line(&cols, &["baseline", "hydra"])
        );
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
        let cols: Vec<(usize, Option<&Column>)> = (0..COLUMNS.len())
            .map(|i| {
                (
                    i,
                    columns.paper_column("medium", COLUMNS[i].0, COLUMNS[i].1),
                )
            })
            .collect();
        for (m_i, m) in published::TABLE3_ROWS.iter().enumerate() {
            let _ = write!(o, "| {} |", m.label());
            for (c, col) in &cols {
                let ours = col.map_or_else(
                    || "—".to_string(),
                    |col| est(col.rate("hydra", *m).map(|(_, e)| e).as_ref(), 0),
                );
                let _ = write!(o, " {ours} · {} |", paper_value(published::TABLE3[m_i][*c]));
            }
            let _ = writeln!(o);
        }
        for x in EXTRA_ROWS {
            let _ = write!(o, "| {} |", x.label());
            for (_, col) in &cols {
                let _ = write!(o, " {} |", x.value(*col, "hydra"));
            }
            let _ = writeln!(o);
        }
        let _ = writeln!(o, "\n{}\n", n_line(&cols, &["hydra"]));
    }
}

/// The report's opening: what was run and from which seeds.
fn header(o: &mut String, rows: &[BattleRow], ctx: &Context) {
    let _ = writeln!(o, "## What was run\n");
    match &ctx.setup {
        Some(s) => {
            let _ = writeln!(o, "Experiment seed {}; {} trials (campaigns) per column; {} battles per campaign; {} battles in all. Every column of every table is one fidelity × one novelty; baseline and HYDRA are flown on the same trials.\n", ctx.seed, s.trials, s.battles, rows.len());
            if !s.novelties.is_empty() {
                let _ = writeln!(o, "| novelty | class | onset t_N | strength |");
                let _ = writeln!(o, "|---|---|---|---|");
                for n in &s.novelties {
                    let _ = writeln!(
                        o,
                        "| {} | {} | {} | {} |",
                        n.name, n.class, n.onset, n.strength
                    );
                }
                let _ = writeln!(o);
            }
        }
        None => {
            let why = ctx
                .missing
                .as_deref()
                .unwrap_or("the design is not recorded");
            let _ = writeln!(o, "{} battles; {why}, so the design is not known here; the bootstrap streams use seed {}.\n", rows.len(), ctx.seed);
        }
    }
    let _ = writeln!(o, "Shared seeds: every battle's randomness comes from (experiment seed, trial, battle, novelty column). Baseline and HYDRA of one trial share every battle key, onset, strength and placement (a paired design), and so do the medium and high presets; the novelty column in the key (SIMULATION.md §1) makes the columns of a table independent samples, pre-novelty battles included.\n");
    let _ = writeln!(o, "Simulators: both presets are this project's own (docs/simulation.md, from SIMULATION.md), not AFSIM or SOLVE, which the paper used and which are not public. The paper's values are the paper's; every other number and every plot here is ours.\n");
}

fn agreement_section(o: &mut String, cells: &[agreement::PaperCell]) {
    let _ = writeln!(o, "## Agreement with the paper's cells\n");
    let _ = writeln!(o, "Every numeric cell of the paper's Tables 1–3: `agrees` when the paper's value ± 0.5 (its rounding) meets our 95 % interval, `near` within 10 points (Table 1's inconsistency and # Repairs: within 10 % of the paper's value), `far` otherwise; repair times are machine-dependent and not compared. Each cell by id: \"Every paper cell\" below; DIFFERENCES.md gives the reason for every `far` cell.\n");
    let _ = writeln!(
        o,
        "| table | fidelity | cells | agrees | near | far | not compared | missing |"
    );
    let _ = writeln!(o, "|---|---|---:|---:|---:|---:|---:|---:|");
    let mut total = [0usize; 5];
    for ((t, fid), n) in agreement::counts(cells) {
        for (acc, x) in total.iter_mut().zip(n) {
            *acc += x;
        }
        let _ = writeln!(
            o,
            "| Table {t} | {fid} | {} | {} | {} | {} | {} | {} |",
            n.iter().sum::<usize>(),
            n[0],
            n[1],
            n[2],
            n[3],
            n[4]
        );
    }
    let _ = writeln!(
        o,
        "| all | | {} | {} | {} | {} | {} | {} |\n",
        total.iter().sum::<usize>(),
        total[0],
        total[1],
        total[2],
        total[3],
        total[4]
    );
}

fn every_paper_cell(o: &mut String, cells: &[agreement::PaperCell]) {
    let _ = writeln!(o, "## Every paper cell\n");
    let _ = writeln!(o, "| cell | ours [95 % interval] | paper | verdict |");
    let _ = writeln!(o, "|---|---|---:|---|");
    for c in cells {
        let digits = if c.percent { 0 } else { 2 };
        let ours = match (c.verdict, &c.ours) {
            (Agreement::NotCompared, _) => "timings.md".to_string(),
            (_, Some(e)) => e.short(digits),
            (_, None) => "—".to_string(),
        };
        let paper = if c.percent {
            format!("{:.0}", c.paper)
        } else {
            format!("{}", c.paper)
        };
        let verdict = match c.verdict {
            Agreement::Far => "**far**",
            v => v.text(),
        };
        let _ = writeln!(o, "| `{}` | {ours} | {paper} | {verdict} |", c.id);
    }
    let _ = writeln!(o);
}

/// One campaign for the plots: its t_N and [target, all survived, protected] per battle.
type Onset = (Option<u32>, Vec<[bool; 3]>);

/// The plots: (file name under plots/, SVG text, caption), one per fidelity.
pub fn plots(rows: &[BattleRow], title: &str) -> Vec<(String, String, String)> {
    let cells = cells(rows);
    let mut fids: Vec<&str> = cells.keys().map(|k| k.0.as_str()).collect();
    fids.dedup();
    let mut out = Vec::new();
    for fid in fids {
        let mut outcomes: BTreeMap<(&str, &str), BTreeMap<&str, Vec<Onset>>> = BTreeMap::new();
        for ((f, novelty, class, agent), trials) in &cells {
            if f != fid {
                continue;
            }
            let camps = outcomes
                .entry((novelty.as_str(), class.as_str()))
                .or_default()
                .entry(agent.as_str())
                .or_default();
            for b in trials.values() {
                camps.push((
                    b.first().and_then(|x| x.t_n),
                    b.iter()
                        .map(|x| {
                            [
                                x.target_destroyed,
                                x.aircraft_survived,
                                x.no_fire_entity_destroyed,
                            ]
                        })
                        .collect(),
                ));
            }
        }
        let panels: Vec<Panel> = outcomes
            .iter()
            .map(|((novelty, class), agents)| Panel {
                title: format!("{novelty} ({class})"),
                agents: agents
                    .iter()
                    .map(|(a, camps)| {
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
                    .collect(),
            })
            .collect();
        let (svg, caption) = plots::around_onset(
            &format!("hydra-exp on our simulators, experiment {title}: {fid} fidelity, every battle relative to t_N"),
            &panels,
        );
        out.push((format!("{fid}.svg"), svg, caption));
    }
    out
}

/// The report text for a set of battle rows; `sensitivity`: the rows of the same
/// experiment run with the novelty strengths' original bounds, and that run's seed. Returns
/// the text and the plots it shows ([`plots()`]: file name, SVG, caption).
pub fn report(
    rows: &[BattleRow],
    title: &str,
    ctx: &Context,
    sensitivity: Option<(&[BattleRow], u64)>,
) -> (String, Vec<(String, String, String)>) {
    if super::cartpole::is_cartpole(rows) {
        let mut o = String::new();
        let _ = writeln!(o, "# {title}\n");
        let _ = writeln!(o, "Generated by `hydra-exp report` from battles.parquet ({} episodes) and run.json; experiment seed {}. Measured times are not recorded for CartPole episodes.\n", rows.len(), ctx.seed);
        let svgs = super::cartpole::section(&mut o, rows, ctx.seed);
        return (o, svgs);
    }
    let cells = cells(rows);
    let columns = Columns::new(&cells, ctx.seed);
    let paper_cells = agreement::paper_cells(&columns);
    let mut o = String::new();
    let _ = writeln!(o, "# {title}\n");
    let _ = writeln!(o, "Generated by `hydra-exp report` from battles.parquet ({} battles) and run.json. Percentages: value [95 % interval] or value (k/n; interval). Measured times are in timings.md.\n", rows.len());
    header(&mut o, rows, ctx);
    if !super::sweep::axes(rows).is_empty() {
        // A sweep's points are compared with each other, axis by axis; the paper's tables
        // belong to one configuration, so they are not drawn over the pooled points.
        let svgs = super::sweep::section(&mut o, rows, ctx.seed);
        return (o, svgs);
    }
    if columns.of_fidelity("medium").next().is_some()
        || columns.of_fidelity("high").next().is_some()
    {
        agreement_section(&mut o, &paper_cells);
    }
    paper_tables(&mut o, &columns);
    claims_section(&mut o, &columns);
    if let Some((s, seed)) = sensitivity {
        sensitivity_section(&mut o, &columns, s, seed);
    }
    super::false_alarms::section(&mut o, rows);
    let fids = columns.fidelities();
    let svgs = plots(rows, title);
    if !fids.is_empty() {
        let _ = writeln!(o, "## Plots\n");
        for (name, _, caption) in &svgs {
            let fid = name.trim_end_matches(".svg");
            let _ = writeln!(o, "![{fid} fidelity: target destroyed, all aircraft survived and protected entities destroyed per battle relative to t_N, with 95 % Wilson bands](plots/{name})\n");
            let _ = writeln!(o, "*{fid} fidelity.* {caption}\n");
        }
    }
    if columns.of_fidelity("medium").next().is_some()
        || columns.of_fidelity("high").next().is_some()
    {
        every_paper_cell(&mut o, &paper_cells);
    }
    let _ = writeln!(o, "## Every cell\n");
    let _ = writeln!(o, "All novelties and agents of these results; novelties that are not a column of the paper's tables (the classes the paper never tested, and high fidelity beyond its four classes) are marked *beyond the paper*.\n");
    for fid in &fids {
        cell_table(&mut o, &columns, fid);
        repairs_table(&mut o, &columns, fid);
        sail_on_table(&mut o, &columns, fid);
    }
    (o, svgs)
}

fn cell_table(o: &mut String, columns: &Columns, fid: &str) {
    let _ = writeln!(o, "### {fid} fidelity: the paper's rows\n");
    let _ = writeln!(o, "False neg % and False pos % are battle-level with campaign-bootstrap intervals, Detection % campaign-level with Wilson (METRICS.md §2b, §2c); `-` where the agent has no detector. ROE: target destroyed and no protected entity destroyed in that battle.\n");
    let _ = writeln!(o, "| novelty | class | agent | campaigns | False neg % | Detection % | False pos % | Target destroyed pre % | post % | Target within ROE post % | Aircraft survived pre % | post % | No-fire entity destroyed pre % | post % | battles to detect |");
    let _ = writeln!(
        o,
        "|---|---|---|---:|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for c in columns.of_fidelity(fid) {
        for (agent, a) in &c.agents {
            let r = |m| c.rate(agent, m);
            let detector = *agent != "baseline";
            let (fneg, det) = if detector {
                (
                    counted(r(Measure::FalseNegative).as_ref()),
                    counted(r(Measure::Detection).as_ref()),
                )
            } else {
                ("100".to_string(), "0".to_string())
            };
            let to_detect = c.mean(&a.rows.to_detect());
            let _ = writeln!(
                o,
                "| {}{} | {} | {agent} | {}{} | {fneg} | {det} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                c.novelty,
                beyond(fid, c.novelty),
                c.class,
                a.rows.campaigns,
                if a.rows.failed_campaigns > 0 { format!(" (+{} failed)", a.rows.failed_campaigns) } else { String::new() },
                counted(r(Measure::FalsePositive).as_ref()),
                counted(r(Measure::TargetDestroyedPre).as_ref()),
                counted(r(Measure::TargetDestroyedPost).as_ref()),
                counted(r(Measure::TargetDestroyedRoePost).as_ref()),
                counted(r(Measure::AircraftSurvivedPre).as_ref()),
                counted(r(Measure::AircraftSurvivedPost).as_ref()),
                counted(r(Measure::NoFireEntityDestroyedPre).as_ref()),
                counted(r(Measure::NoFireEntityDestroyedPost).as_ref()),
                if detector { est(to_detect.as_ref(), 2) } else { "n/a".into() },
            );
        }
    }
    let _ = writeln!(o);
}

/// The paper's qualitative claims judged on these results ([`super::claims`]); nothing
/// when the results hold none of the paper's cells.
fn claims_section(o: &mut String, columns: &Columns) {
    let claims = claims::evaluate(columns);
    if claims.iter().all(|c| c.verdict == Verdict::NotEvaluated) {
        return;
    }
    let _ = writeln!(o, "## The paper's qualitative claims\n");
    let _ = writeln!(o, "Judged on the 95 % intervals (docs/metrics.md, METRICS.md §2c): `holds` when the whole interval lies on the claimed side of the bound, `contradicted` when it lies wholly on the other side, `inconclusive` when it straddles the bound. \"Beats the baseline\" is judged on the campaign-paired difference (HYDRA − baseline on the same trials) of the class's measures: better on at least one, worse on none. Only `holds` passes `hydra-exp claims`.\n");
    let _ = writeln!(o, "| claim | measured | verdict |");
    let _ = writeln!(o, "|---|---|---|");
    let skipped = claims
        .iter()
        .filter(|c| c.verdict == Verdict::NotEvaluated)
        .count();
    for c in claims.iter().filter(|c| c.verdict != Verdict::NotEvaluated) {
        let v = match c.verdict {
            Verdict::Holds => "holds".to_string(),
            v => format!("**{}**", v.text()),
        };
        let _ = writeln!(o, "| `{}` {} | {} | {v} |", c.id, c.statement, c.measured);
    }
    if skipped > 0 {
        let _ = writeln!(
            o,
            "\n{skipped} further claims are not evaluated: these results hold none of their cells."
        );
    }
    let _ = writeln!(o);
}

/// The novelties of the sensitivity run beside the same novelties of the main run.
fn sensitivity_section(o: &mut String, main: &Columns, rows: &[BattleRow], seed: u64) {
    // `seed`: the sensitivity run's own experiment seed (its run.json).
    let cells = cells(rows);
    let alt = Columns::new(&cells, seed);
    let _ = writeln!(o, "## Sensitivity to the strength truncation\n");
    let _ = writeln!(o, "Two novelty distributions were truncated after the first reproduction had been seen (docs/results.md): environment `radius` from 1 cell (SIMULATION.md §5: 0.5) and goal `shift` from 7 cells (§5: 6). The same novelties run with §5's original bounds (a separate, smaller run, its own trials) beside the main tables' values: ours [95 % interval], main · original bounds.\n");
    let _ = writeln!(o, "| fidelity | novelty | agent | campaigns (main · original) | Detection % | False neg % | Target destroyed post % | Target within ROE post % | Aircraft survived post % |");
    let _ = writeln!(o, "|---|---|---|---|---|---|---|---|---|");
    for ((fid, novelty), a) in &alt.by_key {
        let Some(m) = main.by_key.get(&(*fid, *novelty)) else {
            continue;
        };
        for agent in a.agents.keys() {
            let pair = |x: Measure| {
                let one = |c: &Column| est(c.rate(agent, x).map(|(_, e)| e).as_ref(), 0);
                format!("{} · {}", one(m), one(a))
            };
            let n = |c: &Column| c.agent(agent).map_or(0, |x| x.rows.campaigns);
            let detector = *agent != "baseline";
            let _ = writeln!(
                o,
                "| {fid} | {novelty} | {agent} | {} · {} | {} | {} | {} | {} | {} |",
                n(m),
                n(a),
                if detector {
                    pair(Measure::Detection)
                } else {
                    "0 · 0".into()
                },
                if detector {
                    pair(Measure::FalseNegative)
                } else {
                    "100 · 100".into()
                },
                pair(Measure::TargetDestroyedPost),
                pair(Measure::TargetDestroyedRoePost),
                pair(Measure::AircraftSurvivedPost),
            );
        }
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

fn repairs_table(o: &mut String, columns: &Columns, fid: &str) {
    let _ = writeln!(o, "#### {fid} fidelity: HYDRA's repairs\n");
    let _ = writeln!(o, "Inconsistency at the first detection at or after t_N; reduction in the current battle (re-simulated on the repaired model) and the next battle; the most frequent generated repair; repairs per campaign; battles from the detection until the model explains a battle (mean over the detected campaigns that settle). Means with campaign-bootstrap intervals.\n");
    let _ = writeln!(o, "| novelty | class | campaigns detected | inconsistency | reduction current % | reduction next % | generated repair (share) | repairs per campaign | battles to repair |");
    let _ = writeln!(o, "|---|---|---:|---|---|---|---|---|---|");
    for c in columns.of_fidelity(fid) {
        let Some(s) = c.repair_stats("hydra") else {
            continue;
        };
        let _ = writeln!(
            o,
            "| {} | {} | {} of {} | {} | {} | {} | {} | {} | {}{} |",
            c.novelty,
            c.class,
            s.detected,
            c.agent("hydra").map_or(0, |a| a.rows.campaigns),
            est(s.inconsistency.as_ref(), 1),
            est(s.reduction_current.as_ref(), 0),
            est(s.reduction_next.as_ref(), 0),
            s.top.as_ref().map_or_else(
                || "none".to_string(),
                |(m, n)| format!("{m} ({n}/{})", s.detected)
            ),
            est(s.repairs_per_campaign.as_ref(), 2),
            est(s.battles_to_repair.as_ref(), 2),
            if s.never > 0 {
                format!(" (+{} never)", s.never)
            } else {
                String::new()
            },
        );
    }
    let _ = writeln!(o);
}

fn sail_on_table(o: &mut String, columns: &Columns, fid: &str) {
    let _ = writeln!(
        o,
        "#### {fid} fidelity: SAIL-ON metrics (agent vs the baseline of the same trials)\n"
    );
    let _ = writeln!(o, "M1 (time to detect): mean FN battles among correctly detected trials (n = CDT trials), with its campaign-bootstrap interval; M2: correctly detected trials; M2.1: trials with a false positive (both Wilson); NRP: asymptotic post-novelty performance over the baseline's pre-novelty performance; OPTI and APTI normalised (0.5 = parity). Performance per battle = (target destroyed + all aircraft survived) / 2.\n");
    let _ = writeln!(
        o,
        "| novelty | agent | M1 (n) | M2 % | M2.1 % | NRP | OPTI | APTI |"
    );
    let _ = writeln!(o, "|---|---|---|---|---|---:|---:|---:|");
    for c in columns.of_fidelity(fid) {
        let Some(base) = c.agent("baseline") else {
            continue;
        };
        for (agent, a) in c.agents.iter().filter(|(n, _)| **n != "baseline") {
            let mut data = Vec::new();
            for trial in &c.trials {
                if let (Some(x), Some(y)) = (a.trials.get(trial), base.trials.get(trial)) {
                    data.push((
                        x.first().and_then(|r| r.t_n),
                        x.iter()
                            .map(BattleRow::metrics_record)
                            .collect::<Vec<BattleRecord>>(),
                        y.iter()
                            .map(BattleRow::metrics_record)
                            .collect::<Vec<BattleRecord>>(),
                    ));
                }
            }
            let pairs: Vec<(Campaign, Campaign)> = data
                .iter()
                .map(|(t, x, y)| {
                    (
                        Campaign {
                            t_n: *t,
                            battles: x,
                            has_detector: true,
                        },
                        Campaign {
                            t_n: *t,
                            battles: y,
                            has_detector: false,
                        },
                    )
                })
                .collect();
            let s = sail_on(&pairs);
            let m1_values = a.rows.m1_values();
            let m1 = c.mean(&m1_values);
            let cdt = m1_values.iter().flatten().count();
            let wil = |r: &Rate| counted(super::cells::wilson(r).map(|e| (*r, e)).as_ref());
            let _ = writeln!(
                o,
                "| {} | {agent} | {} ({}) | {} | {} | {} | {} | {} |",
                c.novelty,
                est(m1.as_ref(), 2),
                cdt,
                wil(&s.m2),
                wil(&s.m2_1),
                opt(s.nrp, 2),
                opt(s.opti, 2),
                opt(s.apti, 2)
            );
        }
    }
    let _ = writeln!(o);
}

/// Writes OUT/report.md, OUT/plots/ (and OUT/timings.md) from OUT/battles.parquet and
/// OUT/run.json; `sensitivity`: a results directory of the strength-truncation sensitivity
/// run, reported beside the main tables.
pub fn write_report(
    out: &Path,
    title: &str,
    sensitivity: Option<&Path>,
) -> Result<(), ParquetError> {
    let rows = read_battles(out)?;
    let alt = sensitivity
        .map(|d| Ok::<_, ParquetError>((read_battles(d)?, Context::of_dir(d).seed)))
        .transpose()?;
    let ctx = Context::of_dir(out);
    let (text, svgs) = report(
        &rows,
        title,
        &ctx,
        alt.as_ref().map(|(r, seed)| (r.as_slice(), *seed)),
    );
    let plot_dir = out.join("plots");
    std::fs::create_dir_all(&plot_dir).map_err(|source| ParquetError::Io {
        path: plot_dir.display().to_string(),
        source,
    })?;
    for (name, svg, _) in &svgs {
        write_text(&plot_dir.join(name), svg)?;
    }
    write_text(&out.join("report.md"), &text)?;
    if let Ok(df) = parquet::read(&out.join("timings.parquet")) {
        let t = timings(&df, &rows);
        write_text(&out.join("timings.md"), &t)?;
    }
    Ok(())
}

/// The battle rows of a results directory.
pub fn read_battles(dir: &Path) -> Result<Vec<BattleRow>, ParquetError> {
    let bp = dir.join("battles.parquet");
    let df = parquet::read(&bp)?;
    parquet::battles_from_frame(&df, &bp.display().to_string())
}

fn write_text(path: &Path, text: &str) -> Result<(), ParquetError> {
    crate::atomic::write_bytes(path, text.as_bytes()).map_err(|source| ParquetError::Io {
        path: path.display().to_string(),
        source,
    })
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
            .entry((r.fidelity.name().to_string(), r.novelty.clone()))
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
    let _ = writeln!(o, "Table 1's repair time: the mean over accepted repairs; the paper's seconds (an i7 2.6 GHz, Python) beside ours for the novelty of each of its columns (cells `T1.medium.<class>.hydra.repair_time`, not compared: other hardware, another language).\n");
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
    stage_table(&mut o, rows, &col);
    o
}

/// timings.md's time by stage: per fidelity and agent, the battles' seconds summed per
/// stage (timings.parquet's columns), and the rest of the battle (the mission's script,
/// the rows). Older results without a stage column show it as 0.
fn stage_table(o: &mut String, rows: &[BattleRow], col: &dyn Fn(&str) -> Vec<f64>) {
    let stages = ["planning_s", "simulation_s", "judging_s", "repair_s"];
    let columns: Vec<Vec<f64>> = stages.iter().map(|s| col(s)).collect();
    let battle = col("battle_s");
    if battle.len() != rows.len() {
        // No timings of these rows (a plug-in that records none): no table.
        return;
    }
    let mut by: BTreeMap<(String, String), ([f64; 4], f64, u32)> = BTreeMap::new();
    for (i, r) in rows.iter().enumerate() {
        let e = by
            .entry((r.fidelity.name().to_string(), r.agent.name().to_string()))
            .or_default();
        for (k, c) in columns.iter().enumerate() {
            e.0[k] += c.get(i).copied().unwrap_or(0.0);
        }
        e.1 += battle.get(i).copied().unwrap_or(0.0);
        e.2 += 1;
    }
    let _ = writeln!(o, "\n## Time by stage\n\nSeconds summed over the battles (one thread each; timings.parquet): planning (every plan of a battle, the memo's hits included), the simulator (reset, flight, ground truth), judging (the observed and expected outcome and the inconsistency), repair, and the rest of the battle. Time outside the battles (records, Parquet, the report) is not here.\n");
    let _ = writeln!(
        o,
        "| fidelity | agent | battles | planning s | simulation s | judging s | repair s | other s | battle s |"
    );
    let _ = writeln!(o, "|---|---|---:|---:|---:|---:|---:|---:|---:|");
    let mut total = ([0.0; 4], 0.0, 0u32);
    for ((f, a), (st, b, n)) in by {
        let other = (b - st.iter().sum::<f64>()).max(0.0);
        let _ = writeln!(
            o,
            "| {f} | {a} | {n} | {:.2} | {:.2} | {:.2} | {:.2} | {other:.2} | {b:.2} |",
            st[0], st[1], st[2], st[3]
        );
        for (t, v) in total.0.iter_mut().zip(st) {
            *t += v;
        }
        total.1 += b;
        total.2 += n;
    }
    let (st, b, n) = total;
    let other = (b - st.iter().sum::<f64>()).max(0.0);
    let _ = writeln!(
        o,
        "| all | all | {n} | {:.2} | {:.2} | {:.2} | {:.2} | {other:.2} | {b:.2} |",
        st[0], st[1], st[2], st[3]
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(agent: &str, trial: u32, battle: u32, detected: bool) -> BattleRow {
        BattleRow {
            detected,
            inconsistency: Some(if detected { 20.0 } else { 0.0 }),
            repaired: detected,
            repair_mmos: detected.then(|| "red_weapon_range SAM +1".into()),
            target_destroyed: true,
            aircraft_survived: battle < 2,
            ..BattleRow::fixture(agent, trial, battle)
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
        let (r, svg) = report(&rows, "t", &Context::default(), None);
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
            line("Detection %").starts_with(
                "| Detection % | — · 0 | — · 100 | 0 [0–66] · 0 | 100 [34–100] · 100 |"
            ),
            "{}",
            line("Detection %")
        );
        assert!(
            line("False pos %")
                .starts_with("| False pos % | — · - | — · 0 | - · - | 0 [0–0] · 22 |"),
            "{}",
            line("False pos %")
        );
        assert!(line("Aircraft survive % post-nov").contains(" 0 [0–0] · 0 | 0 [0–0] · 64 |"));
        assert!(
            r.contains(
                "n per column: Object —; Agent 2 campaigns (4 pre-, 4 post-novelty battles)"
            ),
            "{r}"
        );
        assert!(
            r.contains("| `T2.high.agent.hydra.detection` | 100 [34–100] | 100 | agrees |"),
            "{r}"
        );
        assert!(
            r.contains(
                "| `T2.high.agent.hydra.target_destroyed_pre` | 100 [100–100] | 78 | **far** |"
            ),
            "{r}"
        );
        assert_eq!(svg.len(), 1);
        assert_eq!(svg[0].0, "high.svg");
    }
}
