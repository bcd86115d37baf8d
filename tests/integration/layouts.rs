//! Issues #15 and #18: the agent and the simulators do not depend on the reference map.
//! experiments/layouts.yaml sweeps the scenario over the reference and every battlefield of
//! domains/layouts (routes in every direction; four whose shortest route ends with the fire
//! cell exactly at weapon range), both fidelities, baseline and HYDRA, with the weather
//! novelty and SAM range +1. On each layout: the pre-novelty target is destroyed in ≥ 99 %
//! of MF and ≥ 95 % of HF battles; HYDRA detects SAM range +1 in ≥ 90 % of its campaigns in
//! both fidelities and its first repair there is `red_weapon_range SAM +1` in ≥ 90 % of
//! them; and HYDRA's MF post-novelty target rate under weather is within 10 points of the
//! reference's or better. 24 trials (the file's), as docs/agent.md's table.

use std::collections::BTreeMap;

use hydra_exp::results::record::BattleRow;

use crate::common::run_battles;

/// The layout of a row: the folder of its swept scenario file.
fn layout(r: &BattleRow) -> String {
    let (_, v) = r
        .sweep
        .iter()
        .find(|(k, _)| k == "scenario")
        .expect("rows of the scenario sweep");
    let label = v.label();
    let mut parts = label.rsplit('/');
    parts.next();
    parts.next().unwrap_or("?").to_string()
}

fn target_rate(
    rows: &[&BattleRow],
    fidelity: &str,
    agent: &str,
    novelty: Option<&str>,
    active: bool,
) -> f64 {
    let of: Vec<&&BattleRow> = rows
        .iter()
        .filter(|r| {
            r.fidelity.name() == fidelity
                && r.agent.name() == agent
                && r.novelty_active == active
                && novelty.is_none_or(|n| r.novelty == n)
        })
        .collect();
    assert!(!of.is_empty(), "no {fidelity} {agent} battles");
    of.iter().filter(|r| r.target_destroyed).count() as f64 / of.len() as f64
}

/// HYDRA's SAM +1 campaigns at `fidelity`: (campaigns, detected at or after t_N, first
/// repair at or after t_N is `red_weapon_range SAM +1`).
fn sam_repairs(rows: &[&BattleRow], fidelity: &str) -> (usize, usize, usize) {
    let mut camps: BTreeMap<&str, Vec<&BattleRow>> = BTreeMap::new();
    for r in rows.iter().filter(|r| {
        r.fidelity.name() == fidelity
            && r.agent.name() == "hydra"
            && r.novelty == "sam_range_plus_1"
    }) {
        camps.entry(r.run_id.as_str()).or_default().push(r);
    }
    let mut detected = 0;
    let mut right = 0;
    for battles in camps.values() {
        let post: Vec<&&BattleRow> = battles.iter().filter(|b| b.novelty_active).collect();
        detected += usize::from(post.iter().any(|b| b.detected));
        let first = post.iter().find(|b| b.repaired);
        right += usize::from(
            first.is_some_and(|b| b.repair_mmos.as_deref() == Some("red_weapon_range SAM +1")),
        );
    }
    (camps.len(), detected, right)
}

#[test]
fn unseen_layouts_work_in_both_fidelities() {
    // The file's 24 trials: at 12 the post-novelty rates scatter by more than the 10 points
    // compared (north-west measured 67 % against the reference's 83 %; 76 against 82 at 24).
    let rows = run_battles(
        "layouts",
        "experiments/layouts.yaml",
        &["--jobs".into(), "2".into()],
    );
    let mut by_layout: BTreeMap<String, Vec<&BattleRow>> = BTreeMap::new();
    for r in &rows {
        by_layout.entry(layout(r)).or_default().push(r);
    }
    assert!(
        by_layout.len() >= 4,
        "the reference and at least three layouts: {:?}",
        by_layout.keys()
    );
    let reference = &by_layout["military"];
    let bar = target_rate(reference, "medium", "hydra", Some("weather_zone"), true) - 0.10;
    let mut failures = Vec::new();
    for (name, rows) in &by_layout {
        let mf_pre = target_rate(rows, "medium", "baseline", None, false);
        let hf_pre = target_rate(rows, "high", "baseline", None, false);
        let post = target_rate(rows, "medium", "hydra", Some("weather_zone"), true);
        eprintln!(
            "{name}: pre-novelty target MF {mf_pre:.3} HF {hf_pre:.3}; MF HYDRA weather post {post:.3} (reference − 10 points: {bar:.3})"
        );
        if mf_pre < 0.99 {
            failures.push(format!("{name}: MF pre-novelty target {mf_pre:.3} < 0.99"));
        }
        if hf_pre < 0.95 {
            failures.push(format!("{name}: HF pre-novelty target {hf_pre:.3} < 0.95"));
        }
        if post < bar {
            failures.push(format!(
                "{name}: MF HYDRA weather post-novelty target {post:.3} < {bar:.3}"
            ));
        }
        for fid in ["medium", "high"] {
            let (n, detected, right) = sam_repairs(rows, fid);
            eprintln!("{name} {fid}: SAM +1 detected in {detected}/{n} campaigns, repaired as red_weapon_range SAM +1 in {right}");
            if (detected as f64) < 0.9 * n as f64 {
                failures.push(format!("{name} {fid}: SAM +1 detected in {detected}/{n}"));
            }
            if (right as f64) < 0.9 * detected as f64 {
                failures.push(format!(
                    "{name} {fid}: first repair red_weapon_range SAM +1 in {right} of {detected} detected"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
