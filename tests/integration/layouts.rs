//! Issue #15: the agent does not depend on the reference map. experiments/layouts.yaml (the
//! weather campaign, both fidelities, baseline and HYDRA) on the reference and on every
//! battlefield of domains/layouts (routes in every direction; four whose shortest route ends
//! with the fire cell exactly at weapon range). On each: the pre-novelty target is destroyed
//! in ≥ 99 % of MF and ≥ 95 % of HF battles, and HYDRA's MF post-novelty target rate is
//! within 10 points of the reference's or better. 24 trials (the layouts.yaml default), as
//! docs/agent.md's table.

use hydra_exp::results::record::BattleRow;

use crate::common::run_battles;

const LAYOUTS: [&str; 7] = [
    "north-west",
    "south-west",
    "south-east",
    "west-edge",
    "south-edge",
    "east-edge",
    "north-edge",
];

fn run(layout: Option<&str>, trials: u32) -> Vec<BattleRow> {
    let mut args = vec![
        "--jobs".into(),
        "2".into(),
        "--set".into(),
        format!("trials={trials}"),
    ];
    if let Some(l) = layout {
        args.extend(["--set".into(), format!("domain=domains/layouts/{l}")]);
    }
    let tag = format!("layout-{}", layout.unwrap_or("reference"));
    run_battles(&tag, "experiments/layouts.yaml", &args)
}

fn target_rate(rows: &[BattleRow], fidelity: &str, agent: &str, active: bool) -> f64 {
    let of: Vec<&BattleRow> = rows
        .iter()
        .filter(|r| {
            r.fidelity.name() == fidelity && r.agent.name() == agent && r.novelty_active == active
        })
        .collect();
    assert!(!of.is_empty(), "no {fidelity} {agent} battles");
    of.iter().filter(|r| r.target_destroyed).count() as f64 / of.len() as f64
}

#[test]
fn unseen_layouts_work_in_both_fidelities() {
    // The file's 24 trials: at 12 the post-novelty rates scatter by more than the 10 points
    // compared (north-west measured 67 % against the reference's 83 %; 76 against 82 at 24).
    let trials = 24;
    let reference = run(None, trials);
    let bar = target_rate(&reference, "medium", "hydra", true) - 0.10;
    let mut failures = Vec::new();
    for layout in LAYOUTS {
        let rows = run(Some(layout), trials);
        let mf_pre = target_rate(&rows, "medium", "baseline", false);
        let hf_pre = target_rate(&rows, "high", "baseline", false);
        let post = target_rate(&rows, "medium", "hydra", true);
        eprintln!(
            "{layout}: pre-novelty target MF {mf_pre:.3} HF {hf_pre:.3}; MF HYDRA post {post:.3} (reference − 10 points: {bar:.3})"
        );
        if mf_pre < 0.99 {
            failures.push(format!(
                "{layout}: MF pre-novelty target {mf_pre:.3} < 0.99"
            ));
        }
        if hf_pre < 0.95 {
            failures.push(format!(
                "{layout}: HF pre-novelty target {hf_pre:.3} < 0.95"
            ));
        }
        if post < bar {
            failures.push(format!(
                "{layout}: MF HYDRA post-novelty target {post:.3} < {bar:.3}"
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
