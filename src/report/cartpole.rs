//! The report of a CartPole experiment: per fidelity, one row per novelty and agent with
//! the SAIL-ON metrics (M1, M2, M2.1, NRP, OPTI) and the episode scores before and after
//! the onset, each with its 95 % interval, and one SVG per fidelity of the mean score per
//! episode relative to the onset t_N.
//!
//! Invariants: a pure function of the battle rows (one per episode) and the experiment
//! seed, so the report is byte-identical whenever the results are; a trial (run) is the
//! unit of every interval: Wilson for the trial counts M2 and M2.1, the seeded
//! trial-cluster bootstrap ([`Resamples`], label `cartpole/<fidelity>/<novelty>`) for the
//! means; a trial with a failed episode is left out of every statistic and counted.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use crate::config::experiment::AgentKind;
use crate::metrics::bootstrap::Resamples;
use crate::metrics::{sail_on, BattleRecord, Campaign, Rate, TrialMetrics};
use crate::results::record::{BattleRow, Status};

/// One trial: its rows in episode order.
struct Trial<'a> {
    rows: Vec<&'a BattleRow>,
    records: Vec<BattleRecord>,
}

impl Trial<'_> {
    fn first(&self) -> &BattleRow {
        self.rows[0]
    }

    fn ok(&self) -> bool {
        self.rows.iter().all(|r| r.status == Status::Ok)
    }

    fn campaign(&self) -> Campaign<'_> {
        Campaign {
            t_n: self.first().t_n,
            battles: &self.records,
            has_detector: self.first().agent == AgentKind::Hydra,
        }
    }

    /// The mean score of the episodes before (`post` false) or from the onset on.
    fn mean_score(&self, post: bool) -> Option<f64> {
        let v: Vec<f64> = self
            .rows
            .iter()
            .filter(|r| r.novelty_active == post)
            .filter_map(|r| r.episode.map(|e| e.score))
            .collect();
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    }

    /// Whether the model the trial ends with has the changed constant within one MMO step
    /// of the truth (`None`: the rows do not say, as in a control trial).
    fn repaired_within_one_step(&self) -> Option<bool> {
        let e = self.rows.last()?.episode?.constant_error_steps?;
        // One step, allowing for the rounding of `|model − true| / step`.
        Some(e <= 1.0 + 1e-9)
    }
}

/// Whether `rows` are a CartPole experiment's (their rows carry episodes).
pub fn is_cartpole(rows: &[BattleRow]) -> bool {
    rows.iter().any(|r| r.episode.is_some())
}

/// The trials of `rows`, grouped by run in row order.
fn trials(rows: &[BattleRow]) -> Vec<Trial<'_>> {
    let mut out: Vec<Trial> = Vec::new();
    for r in rows {
        match out.last_mut() {
            Some(t) if t.first().run_id == r.run_id => t.rows.push(r),
            _ => out.push(Trial {
                rows: vec![r],
                records: Vec::new(),
            }),
        }
    }
    for t in &mut out {
        t.records = t.rows.iter().map(|r| r.metrics_record()).collect();
    }
    out
}

fn ci(v: Option<f64>, i: Option<(f64, f64)>, digits: usize) -> String {
    match (v, i) {
        (Some(v), Some((lo, hi))) => format!("{v:.digits$} [{lo:.digits$}, {hi:.digits$}]"),
        (Some(v), None) => format!("{v:.digits$}"),
        _ => "n/a".into(),
    }
}

fn mean(v: &[Option<f64>]) -> Option<f64> {
    let p: Vec<f64> = v.iter().flatten().copied().collect();
    (!p.is_empty()).then(|| p.iter().sum::<f64>() / p.len() as f64)
}

/// Writes `## CartPole` into `o`; returns the plots (file name, SVG, caption).
pub fn section(o: &mut String, rows: &[BattleRow], seed: u64) -> Vec<(String, String, String)> {
    let all = trials(rows);
    let _ = writeln!(o, "## CartPole: SAIL-ON metrics\n");
    let _ = writeln!(o, "Each run is one SAIL-ON trial of episodes (a row of battles.parquet is an episode; `score` = steps balanced / the preset's max steps). Per fidelity, one row per novelty and agent. **M2** (detection): correctly detected trials (a detection at or after t_N, none before) among novel trials; **M2.1**: trials with a false positive (a detection before t_N), of all trials; both counted per trial, with Wilson intervals; only HYDRA acts on a detection (the baseline never repairs, the oracle is given the truth), so theirs are `-`. **M1**: mean episodes from t_N to the first detection, over correctly detected trials. **Score pre / post**: mean episode score before t_N and from t_N on. **NRP**: the agent's mean score over the last 10 % of the trial (at least one episode) over the baseline's pre-novelty mean; **OPTI**: Σ post-novelty score of the agent / (that + the baseline's), paired by trial. Means carry a trial-cluster bootstrap 95 % interval (B = 2000). **Repaired ≤ 1 step**: of HYDRA's correctly detected trials, those that end with the changed constant within one MMO step of its true value (`constant_error_steps` ≤ 1 in the trial's last episode), with Wilson intervals. Repairs: accepted repairs per trial.\n");
    let failed = all.iter().filter(|t| !t.ok()).count();
    if failed > 0 {
        let _ = writeln!(
            o,
            "{failed} trial(s) with a failed episode are left out of every statistic (their rows say why).\n"
        );
    }
    let mut fids: Vec<&str> = Vec::new();
    for t in &all {
        let f = t.first().fidelity.name();
        if !fids.contains(&f) {
            fids.push(f);
        }
    }
    let mut svgs = Vec::new();
    for fid in fids {
        let _ = writeln!(o, "### {fid} fidelity\n");
        let _ = writeln!(o, "| Novelty | Agent | Trials | M2 detection % | M2.1 false-positive trials % | M1 episodes | Repaired ≤ 1 step % | Score pre | Score post | NRP | OPTI | Repairs |");
        let _ = writeln!(o, "|---|---|---:|---|---|---|---|---|---|---|---|---:|");
        let mut novelties: Vec<&str> = Vec::new();
        for t in all.iter().filter(|t| t.first().fidelity.name() == fid) {
            let n = t.first().novelty.as_str();
            if !novelties.contains(&n) {
                novelties.push(n);
            }
        }
        let mut by_agent_all: BTreeMap<AgentKind, Vec<&Trial>> = BTreeMap::new();
        for nov in &novelties {
            let cell: Vec<&Trial> = all
                .iter()
                .filter(|t| t.first().fidelity.name() == fid && t.first().novelty == *nov && t.ok())
                .collect();
            let baseline: BTreeMap<u32, &Trial> = cell
                .iter()
                .filter(|t| t.first().agent == AgentKind::Baseline)
                .map(|t| (t.first().trial, *t))
                .collect();
            let mut agents: Vec<AgentKind> = Vec::new();
            for t in &cell {
                if !agents.contains(&t.first().agent) {
                    agents.push(t.first().agent);
                }
            }
            for agent in agents {
                let mine: Vec<&Trial> = cell
                    .iter()
                    .filter(|t| t.first().agent == agent)
                    .copied()
                    .collect();
                by_agent_all
                    .entry(agent)
                    .or_default()
                    .extend(mine.iter().copied());
                let boot = Resamples::new(seed, &format!("cartpole/{fid}/{nov}"), mine.len());
                let (mut m2, mut m21) = (Rate::new(0, 0), Rate::new(0, 0));
                let mut close = Rate::new(0, 0);
                let mut m1 = Vec::new();
                for t in &mine {
                    if let Ok(tm) = TrialMetrics::compute(&t.campaign()) {
                        m21.add(Rate::new(u64::from(tm.is_fp_trial), 1));
                        if tm.t_n < tm.battles {
                            m2.add(Rate::new(u64::from(tm.is_cdt), 1));
                            if let Some(ok) = t.repaired_within_one_step().filter(|_| tm.is_cdt) {
                                close.add(Rate::new(u64::from(ok), 1));
                            }
                            m1.push(tm.is_cdt.then_some(f64::from(tm.false_negatives)));
                        } else {
                            m1.push(None);
                        }
                    }
                }
                let pre: Vec<Option<f64>> = mine.iter().map(|t| t.mean_score(false)).collect();
                let post: Vec<Option<f64>> = mine.iter().map(|t| t.mean_score(true)).collect();
                let (mut nrp, mut opti) = (Vec::new(), Vec::new());
                for t in &mine {
                    match baseline.get(&t.first().trial) {
                        Some(b) => {
                            let s = sail_on(&[(t.campaign(), b.campaign())]);
                            nrp.push(s.nrp);
                            opti.push(s.opti);
                        }
                        None => {
                            nrp.push(None);
                            opti.push(None);
                        }
                    }
                }
                let repairs: usize = mine
                    .iter()
                    .map(|t| t.rows.iter().filter(|r| r.repaired).count())
                    .sum();
                let detector = agent == AgentKind::Hydra;
                let rate = |r: Rate| if detector { r.to_string() } else { "-".into() };
                let m1v = mean(&m1);
                let _ = writeln!(
                    o,
                    "| {nov} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.2} |",
                    agent.name(),
                    mine.len(),
                    rate(m2),
                    rate(m21),
                    if detector {
                        ci(m1v, boot.mean(&m1), 1)
                    } else {
                        "-".into()
                    },
                    rate(close),
                    ci(mean(&pre), boot.mean(&pre), 3),
                    ci(mean(&post), boot.mean(&post), 3),
                    ci(mean(&nrp), boot.mean(&nrp), 3),
                    ci(mean(&opti), boot.mean(&opti), 3),
                    repairs as f64 / mine.len().max(1) as f64,
                );
            }
        }
        let _ = writeln!(o);
        let name = format!("cartpole-{fid}.svg");
        let caption = format!("Mean episode score against the episode's offset from the novelty onset t_N, {fid} fidelity, pooled over the novel trials of every novelty; bands: mean ± 1.96 standard errors over the trials with an episode at that offset.");
        let svg = score_plot(
            &format!("CartPole, {fid} fidelity: score around the onset"),
            &by_agent_all,
        );
        let _ = writeln!(
            o,
            "![{caption}](plots/{name})\n\n*{fid} fidelity.* {caption}\n"
        );
        svgs.push((name, svg, caption));
    }
    svgs
}

/// One plotted point: (offset from t_N, mean score, half-width of the band, trials).
type Point = (i64, f64, f64, usize);

/// Mean score per offset from t_N (novel trials only).
fn series(trials: &[&Trial]) -> Vec<Point> {
    let mut at: BTreeMap<i64, Vec<f64>> = BTreeMap::new();
    for t in trials {
        let Some(tn) = t.first().t_n else { continue };
        for r in &t.rows {
            if let Some(e) = r.episode {
                at.entry(i64::from(r.battle) - i64::from(tn))
                    .or_default()
                    .push(e.score);
            }
        }
    }
    at.into_iter()
        .map(|(off, v)| {
            let n = v.len() as f64;
            let m = v.iter().sum::<f64>() / n;
            let var = if v.len() > 1 {
                v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0)
            } else {
                0.0
            };
            (off, m, 1.96 * (var / n).sqrt(), v.len())
        })
        .collect()
}

/// The score plot: one line per agent with its band.
fn score_plot(title: &str, by_agent: &BTreeMap<AgentKind, Vec<&Trial>>) -> String {
    const W: f64 = 640.0;
    const H: f64 = 320.0;
    const L: f64 = 56.0;
    const R: f64 = 130.0;
    const T: f64 = 34.0;
    const B: f64 = 40.0;
    const COLOURS: [&str; 3] = ["#7f7f7f", "#1f77b4", "#2ca02c"];
    let lines: Vec<(AgentKind, Vec<Point>)> = by_agent
        .iter()
        .map(|(a, t)| (*a, series(t)))
        .filter(|(_, s)| !s.is_empty())
        .collect();
    let lo = lines
        .iter()
        .flat_map(|(_, s)| s.first())
        .map(|p| p.0)
        .min()
        .unwrap_or(0);
    let hi = lines
        .iter()
        .flat_map(|(_, s)| s.last())
        .map(|p| p.0)
        .max()
        .unwrap_or(1)
        .max(lo + 1);
    let x = |off: i64| L + (off - lo) as f64 / (hi - lo) as f64 * (W - L - R);
    let y = |v: f64| T + (1.0 - v.clamp(0.0, 1.0)) * (H - T - B);
    let mut s = super::plots::svg_open(W, H, title);
    for k in 0..=4 {
        let v = f64::from(k) / 4.0;
        let _ = writeln!(
            s,
            r##"<line x1="{L:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{v:.2}</text>"##,
            y(v),
            W - R,
            y(v),
            L - 6.0,
            y(v) + 4.0
        );
    }
    let _ = writeln!(
        s,
        r##"<line x1="{:.1}" y1="{T:.1}" x2="{:.1}" y2="{:.1}" stroke="#000" stroke-dasharray="4 3"/><text x="{:.1}" y="{:.1}" text-anchor="middle">episode − t_N</text>"##,
        x(0),
        x(0),
        H - B,
        (L + W - R) / 2.0,
        H - 8.0
    );
    for off in lo..=hi {
        if (off - lo) % ((hi - lo) / 10).max(1) == 0 {
            let _ = writeln!(
                s,
                r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{off}</text>"#,
                x(off),
                H - B + 14.0
            );
        }
    }
    for (i, (agent, pts)) in lines.iter().enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        let upper: Vec<String> = pts
            .iter()
            .map(|p| format!("{:.1},{:.1}", x(p.0), y(p.1 + p.2)))
            .collect();
        let lower: Vec<String> = pts
            .iter()
            .rev()
            .map(|p| format!("{:.1},{:.1}", x(p.0), y(p.1 - p.2)))
            .collect();
        let _ = writeln!(
            s,
            r#"<polygon points="{} {}" fill="{c}" fill-opacity="0.15" stroke="none"/>"#,
            upper.join(" "),
            lower.join(" ")
        );
        let line: Vec<String> = pts
            .iter()
            .map(|p| format!("{:.1},{:.1}", x(p.0), y(p.1)))
            .collect();
        let _ = writeln!(
            s,
            r#"<polyline points="{}" fill="none" stroke="{c}" stroke-width="2"/>"#,
            line.join(" ")
        );
        let ly = T + 14.0 + 18.0 * i as f64;
        let _ = writeln!(
            s,
            r#"<line x1="{:.1}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{c}" stroke-width="2"/><text x="{:.1}" y="{:.1}">{}</text>"#,
            W - R + 10.0,
            W - R + 30.0,
            W - R + 36.0,
            ly + 4.0,
            super::plots::esc(agent.name())
        );
    }
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::results::record::Episode;

    fn episode(agent: &str, trial: u32, e: u32, score: f64, detected: bool) -> BattleRow {
        BattleRow {
            episode: Some(Episode {
                steps: (score * 200.0) as u32,
                score,
                constant_error_steps: None,
            }),
            detected,
            t_n: Some(2),
            novelty_active: e >= 2,
            ..BattleRow::fixture(agent, trial, e)
        }
    }

    #[test]
    fn the_table_counts_trials_and_pairs_with_the_baseline() {
        let mut rows = Vec::new();
        for trial in 0..4 {
            for e in 0..6 {
                rows.push(episode(
                    "baseline",
                    trial,
                    e,
                    if e >= 2 { 0.5 } else { 1.0 },
                    false,
                ));
            }
            for e in 0..6 {
                // Detects at the onset in trials 0..3, falsely before it in trial 3.
                let det = (e == 2 && trial < 3) || (e == 1 && trial == 3);
                rows.push(episode("hydra", trial, e, 1.0, det));
            }
        }
        // HYDRA's model ends half a step from the truth, except in trial 2 (three steps).
        for r in rows
            .iter_mut()
            .filter(|r| r.agent == AgentKind::Hydra && r.novelty_active)
        {
            let error = if r.trial == 2 { 3.0 } else { 0.5 };
            r.episode = r.episode.map(|e| Episode {
                constant_error_steps: Some(error),
                ..e
            });
        }
        assert!(is_cartpole(&rows));
        let mut o = String::new();
        let svgs = section(&mut o, &rows, 1);
        assert_eq!(svgs.len(), 1);
        assert!(svgs[0].1.starts_with("<svg"));
        let hydra = o
            .lines()
            .find(|l| l.starts_with("| sam_range | hydra |"))
            .expect(&o);
        // M2: 3 of 4 novel trials correctly detected; M2.1: 1 of 4 with a false positive.
        assert!(hydra.contains("| 75 (3/4)"), "{hydra}");
        assert!(hydra.contains("| 25 (1/4)"), "{hydra}");
        // Repaired within one step: trials 0 and 1 of the three correctly detected (trial 3
        // had a false positive, so it is not counted).
        assert!(hydra.contains("| 67 (2/3)"), "{hydra}");
        // M1 is 0 episodes (detected at t_N); OPTI = 4 / (4 + 2) per trial.
        assert!(hydra.contains("| 0.0 [0.0, 0.0] |"), "{hydra}");
        assert!(hydra.contains("0.667 [0.667, 0.667]"), "{hydra}");
        let base = o
            .lines()
            .find(|l| l.starts_with("| sam_range | baseline |"))
            .expect(&o);
        assert!(base.contains("| - | - | - | - |"), "{base}");
    }
}
