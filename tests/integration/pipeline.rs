//! The main job end to end on the smoke experiment: `hydra-exp run` writes every file, the
//! results are identical whatever `--jobs`, and HYDRA finds the paper's repairs in medium
//! fidelity while the baseline keeps failing.

use std::path::PathBuf;

use hydra_exp::results::parquet;
use hydra_exp::results::record::BattleRow;

/// Runs the command line in-process: (exit code, stdout, stderr).
pub(crate) fn hydra(args: &[&str]) -> (i32, String, String) {
    let mut argv = vec!["hydra-exp".to_string()];
    argv.extend(args.iter().map(|s| s.to_string()));
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = hydra_exp::cli::run(&argv, &mut out, &mut err);
    (
        code,
        String::from_utf8_lossy(&out).into_owned(),
        String::from_utf8_lossy(&err).into_owned(),
    )
}

/// A fresh temporary path for `name` (whatever an earlier run left there is removed).
pub(crate) fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hydra-exp-pipeline-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn column_names(df: &polars::prelude::DataFrame) -> Vec<String> {
    df.get_column_names()
        .iter()
        .map(|s| s.to_string())
        .collect()
}

pub(crate) fn u32s(df: &polars::prelude::DataFrame, name: &str) -> Vec<Option<u32>> {
    let c = df.column(name).unwrap_or_else(|_| panic!("column {name}"));
    c.u32()
        .unwrap_or_else(|_| panic!("{name} is u32"))
        .iter()
        .collect()
}

pub(crate) fn bools(df: &polars::prelude::DataFrame, name: &str) -> Vec<Option<bool>> {
    let c = df.column(name).unwrap_or_else(|_| panic!("column {name}"));
    c.bool()
        .unwrap_or_else(|_| panic!("{name} is bool"))
        .iter()
        .collect()
}

pub(crate) fn f64s(df: &polars::prelude::DataFrame, name: &str) -> Vec<Option<f64>> {
    let c = df.column(name).unwrap_or_else(|_| panic!("column {name}"));
    c.f64()
        .unwrap_or_else(|_| panic!("{name} is f64"))
        .iter()
        .collect()
}

pub(crate) fn strs(df: &polars::prelude::DataFrame, name: &str) -> Vec<Option<String>> {
    let c = df.column(name).unwrap_or_else(|_| panic!("column {name}"));
    c.str()
        .unwrap_or_else(|_| panic!("{name} is str"))
        .iter()
        .map(|v| v.map(str::to_string))
        .collect()
}

/// Checks trials.parquet's schema and every metric column against a recount from the
/// battle rows written by the same run, done here from METRICS.md §2's definitions (not
/// with the crate's metrics code).
fn recount_trials(trials: &polars::prelude::DataFrame, all: &[BattleRow]) {
    assert_eq!(
        column_names(trials),
        [
            "run_id",
            "fidelity",
            "agent",
            "novelty",
            "novelty_class",
            "trial",
            "t_n",
            "battles",
            "status",
            "first_detect_battle",
            "false_positives",
            "true_negatives",
            "true_positives",
            "false_negatives",
            "is_cdt",
            "is_fp_trial",
            "is_fn_trial"
        ]
    );
    let ids = strs(trials, "run_id");
    let (first, fp, tn, tp, fneg) = (
        u32s(trials, "first_detect_battle"),
        u32s(trials, "false_positives"),
        u32s(trials, "true_negatives"),
        u32s(trials, "true_positives"),
        u32s(trials, "false_negatives"),
    );
    let (cdt, fpt, fnt) = (
        bools(trials, "is_cdt"),
        bools(trials, "is_fp_trial"),
        bools(trials, "is_fn_trial"),
    );
    let battles = u32s(trials, "battles");
    for (i, id) in ids.iter().enumerate() {
        let id = id.as_deref().expect("run id");
        let camp: Vec<&BattleRow> = all.iter().filter(|r| r.run_id == id).collect();
        let n = camp.len() as u32;
        let k = camp[0].t_n.unwrap_or(n).min(n);
        let detector = camp[0].agent.name() != "baseline";
        let flagged = |r: &&&BattleRow| detector && r.detected;
        let pre_fp = camp.iter().filter(|r| r.battle < k).filter(flagged).count() as u32;
        let post_tp = camp
            .iter()
            .filter(|r| r.battle >= k)
            .filter(flagged)
            .count() as u32;
        let first_det = camp
            .iter()
            .filter(|r| r.battle >= k)
            .find(flagged)
            .map(|r| r.battle);
        assert_eq!(battles[i], Some(n), "{id}");
        assert_eq!(fp[i], Some(pre_fp), "{id} false_positives");
        assert_eq!(tn[i], Some(k - pre_fp), "{id} true_negatives");
        assert_eq!(tp[i], Some(post_tp), "{id} true_positives");
        assert_eq!(first[i], first_det, "{id} first_detect_battle");
        assert_eq!(
            fneg[i],
            Some(first_det.map_or(n - k, |f| f - k)),
            "{id} false_negatives"
        );
        assert_eq!(cdt[i], Some(pre_fp == 0 && post_tp > 0), "{id} is_cdt");
        assert_eq!(fpt[i], Some(pre_fp > 0), "{id} is_fp_trial");
        assert_eq!(
            fnt[i],
            Some(k < n && pre_fp == 0 && post_tp == 0),
            "{id} is_fn_trial"
        );
    }
}

fn rows(dir: &std::path::Path) -> Vec<BattleRow> {
    let df = parquet::read(&dir.join("battles.parquet")).expect("battles.parquet");
    parquet::battles_from_frame(&df, "battles").expect("rows")
}

#[test]
fn smoke_runs_deterministically_and_reproduces_the_medium_fidelity_repairs() {
    let a = tmp("jobs1");
    let b = tmp("jobs2");
    let kept = tmp("kept-pddl");
    for (dir, jobs) in [(&a, "1"), (&b, "2")] {
        let (code, out, err) = hydra(&[
            "run",
            "experiments/smoke.yaml",
            "--quiet",
            "--jobs",
            jobs,
            "--out",
            &dir.display().to_string(),
            "--keep-pddl",
            &kept.display().to_string(),
        ]);
        assert_eq!(code, 0, "{out}\n{err}");
        for f in [
            "run.json",
            "battles.parquet",
            "timings.parquet",
            "report.md",
            "timings.md",
        ] {
            assert!(dir.join(f).exists(), "{f} missing");
        }
    }
    for f in [
        "battles.parquet",
        "trials.parquet",
        "repairs.parquet",
        "report.md",
        "run.json",
        "plots/medium.svg",
    ] {
        assert_eq!(
            std::fs::read(a.join(f)).expect("a"),
            std::fs::read(b.join(f)).expect("b"),
            "{f} differs between --jobs 1 and 2"
        );
    }
    let all = rows(&a);
    // 1 fidelity × 2 novelties × 2 agents × 2 trials × 20 battles.
    assert_eq!(all.len(), 160);
    // --keep-pddl wrote every battle's problem, and each reads back as PDDL+.
    let problems: Vec<_> = std::fs::read_dir(&kept)
        .expect("kept dir")
        .filter_map(|e| e.ok())
        .collect();
    assert_eq!(problems.len(), 160);
    let text = std::fs::read_to_string(problems[0].path()).expect("problem");
    assert!(hydra_exp::pddl::parse_problem(&text, "kept").is_ok());
    // `plan --heuristic domain` replays a kept problem as the agent planned it (smoke.yaml:
    // GBFS, the domain heuristic, Δt 1): the same expansions as the battle recorded.
    for r in all.iter().filter(|r| r.trial == 0 && r.battle % 7 == 0) {
        let problem = kept.join(format!("{}-b{}.pddl", r.run_id, r.battle));
        let (code, out, err) = hydra(&[
            "plan",
            "domains/military/domain.pddl",
            &problem.display().to_string(),
            "--search",
            "gbfs",
            "--heuristic",
            "domain",
            "--delta",
            "1",
            "--node-limit",
            "200000",
            "--json",
        ]);
        let v: serde_json::Value = serde_json::from_str(&out).expect("plan --json");
        assert!(code == 0 || r.plan_length == 0, "{out}\n{err}");
        assert_eq!(
            v["stats"]["expanded"].as_u64(),
            Some(r.nodes_expanded),
            "{}: {out}",
            problem.display()
        );
    }
    let _ = std::fs::remove_dir_all(&kept);
    assert!(all
        .iter()
        .all(|r| r.status == hydra_exp::results::record::Status::Ok));
    // Pre-novelty battles in MF are consistent by construction: no false positive.
    assert!(all
        .iter()
        .filter(|r| !r.novelty_active)
        .all(|r| !r.detected && r.inconsistency == Some(0.0)));
    for (novelty, mmo) in [
        ("sam_range", "red_weapon_range SAM +"),
        ("target_hardening", "enemy_hp TGT +"),
    ] {
        let hydra: Vec<&BattleRow> = all
            .iter()
            .filter(|r| r.novelty == novelty && r.agent.name() == "hydra")
            .collect();
        for trial in 0..2 {
            let camp: Vec<&&BattleRow> = hydra.iter().filter(|r| r.trial == trial).collect();
            let repairs: Vec<&str> = camp
                .iter()
                .filter_map(|r| r.repair_mmos.as_deref())
                .collect();
            // Table 1's repair, as many unit steps as the applied strength needs (a +2
            // novelty may take two repairs); at most one repair besides them (a zone
            // placed on slip evidence in a battle the hardening also explains).
            let right: Vec<&&str> = repairs.iter().filter(|m| m.starts_with(mmo)).collect();
            let applied = camp[0].novelty_applied.unwrap_or(1.0);
            assert!(
                !right.is_empty()
                    && right.len() as f64 <= applied
                    && repairs.len() <= right.len() + 1,
                "{novelty} trial {trial}: {repairs:?}"
            );
            // After its last repair, HYDRA's model explains every battle.
            let at = camp.iter().rposition(|r| r.repaired).expect("repaired");
            assert!(
                camp[at + 1..].iter().all(|r| r.inconsistency == Some(0.0)),
                "{novelty} trial {trial}"
            );
        }
    }
    // Hardening: the baseline never destroys the hardened target; HYDRA misses it only in
    // battles after which it detected the novelty and repaired its model.
    let post = |agent: &str| -> Vec<&BattleRow> {
        all.iter()
            .filter(|r| {
                r.novelty == "target_hardening" && r.agent.name() == agent && r.novelty_active
            })
            .collect()
    };
    assert!(post("baseline").iter().all(|r| !r.target_destroyed));
    let hydra = post("hydra");
    let missed: Vec<&&BattleRow> = hydra.iter().filter(|r| !r.target_destroyed).collect();
    assert!(
        missed.iter().all(|r| r.detected && r.repaired) && missed.len() <= 4,
        "{:?}",
        missed
            .iter()
            .map(|r| (r.trial, r.battle))
            .collect::<Vec<_>>()
    );
    // trials.parquet and repairs.parquet agree with an independent recount from battles.
    let trials = parquet::read(&a.join("trials.parquet")).expect("trials.parquet");
    assert_eq!(trials.height(), 8);
    recount_trials(&trials, &all);
    let repairs = parquet::read(&a.join("repairs.parquet")).expect("repairs.parquet");
    assert_eq!(
        column_names(&repairs),
        [
            "run_id",
            "battle",
            "novelty",
            "repair_mmos",
            "inconsistency_before",
            "inconsistency_after",
            "repair_candidates"
        ]
    );
    let repaired: Vec<&BattleRow> = all.iter().filter(|r| r.repaired).collect();
    assert_eq!(repairs.height(), repaired.len());
    let mmos = strs(&repairs, "repair_mmos");
    let before = f64s(&repairs, "inconsistency_before");
    for (i, r) in repaired.iter().enumerate() {
        assert_eq!(mmos[i].as_deref(), r.repair_mmos.as_deref());
        assert_eq!(before[i], r.inconsistency);
    }
    let report = std::fs::read_to_string(a.join("report.md")).expect("report");
    assert!(
        report.contains(
            "| sam_range | agent | 2 of 2 | 20.0 [20.0–20.0] | 95 [95–95] | 100 [100–100] | red_weapon_range SAM +1 (2/2) | 1.00 [1.00–1.00] |"
        ),
        "{report}"
    );
    // The paper's tables carry our value and interval beside the published one.
    for row in [
        "| Agent (sam_range) | 20.0 [20.0–20.0] · 20 | timings.md · 74.02 | 95 [95–95] · 95 | 100 [100–100] · 100 | red_weapon_range SAM +1 (2/2); Red Weapon Range + 1 | 1.00 [1.00–1.00] · 1 |",
        "| Relation (target_hardening) | 1.0 [1.0–1.0] · 1 | timings.md · 6.51 | 100 [100–100] · 100 | 0 [0–0] · 100 | enemy_hp TGT +1 (1/2); Enemy target HP + 1 | 2.00 [2.00–2.00] · 1 |",
        "| False pos % | — · 0 | 0 [0–0] · 0 | 0 [0–0] · 0 | — · 0 | — · 0 | — · 0 |",
    ] {
        assert!(report.contains(row), "{row}\n{report}");
    }
    assert!(
        !report.contains("### Table 2"),
        "no high-fidelity results, no Table 2"
    );
    // Table 3's battle-level cells for the two columns these results have, recounted: the
    // pooled value, inside its (campaign-bootstrap) interval.
    let line = |label: &str| {
        report
            .lines()
            .find(|l| l.starts_with(&format!("| {label} |")))
            .unwrap_or_default()
            .to_string()
    };
    type Pick = fn(&BattleRow) -> bool;
    let checks: [(&str, Pick, Pick); 4] = [
        (
            "Target destroy % post-nov",
            |r| r.novelty_active,
            |r| r.target_destroyed,
        ),
        (
            "Aircraft survive % post-nov",
            |r| r.novelty_active,
            |r| r.aircraft_survived,
        ),
        ("False pos %", |r| !r.novelty_active, |r| r.detected),
        (
            "Target destroy % pre-nov",
            |r| !r.novelty_active,
            |r| r.target_destroyed,
        ),
    ];
    for (label, within, count) in checks {
        let cells: Vec<String> = line(label)
            .split('|')
            .map(|c| c.trim().to_string())
            .collect();
        // Columns: label, object, agent, relation, environment, goal, event.
        for (col, novelty) in [(3, "sam_range"), (4, "target_hardening")] {
            let b: Vec<&BattleRow> = all
                .iter()
                .filter(|r| r.novelty == novelty && r.agent.name() == "hydra" && within(r))
                .collect();
            let k = b.iter().filter(|r| count(r)).count();
            let want = 100.0 * k as f64 / b.len() as f64;
            let nums: Vec<f64> = cells[col]
                .split(|c: char| !c.is_ascii_digit())
                .filter(|x| !x.is_empty())
                .filter_map(|x| x.parse().ok())
                .collect();
            assert!(
                cells[col].starts_with(&format!("{want:.0} ["))
                    && nums[1] <= want.round()
                    && want.round() <= nums[2],
                "{label}, {novelty}: {} vs {want}",
                cells[col]
            );
        }
    }
    // One panel per novelty, two lines (target, aircraft; no protected entity was hit) per
    // agent, each with its band.
    let svg = std::fs::read_to_string(a.join("plots/medium.svg")).expect("plot");
    assert_eq!(svg.matches("<polyline").count(), 2 * 2 * 2);
    assert_eq!(svg.matches("<polygon").count(), 2 * 2 * 2);
    assert!(svg.contains("sam_range (agent)") && svg.contains("target_hardening (relation)"));
    let timings = std::fs::read_to_string(a.join("timings.md")).expect("timings.md");
    assert!(timings.contains("| 74.02 |"), "{timings}");
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

/// Nothing may depend on the reference map: on a mirrored layout with the SAM and the
/// target moved, HYDRA still detects the SAM range novelty at the first loss, repairs
/// `red_weapon_range SAM +1`, and loses no aircraft afterwards; the baseline keeps losing.
#[test]
fn the_agent_novelty_is_repaired_on_another_layout() {
    let dir = tmp("layout");
    let (code, out, err) = hydra(&[
        "run",
        "tests/data/layout_moved/experiment.yaml",
        "--quiet",
        "--out",
        &dir.display().to_string(),
    ]);
    assert_eq!(code, 0, "{out}\n{err}");
    let all = rows(&dir);
    for trial in 0..4 {
        let camp = |agent: &str| -> Vec<&BattleRow> {
            all.iter()
                .filter(|r| r.agent.name() == agent && r.trial == trial)
                .collect()
        };
        let hydra = camp("hydra");
        let first_loss = hydra
            .iter()
            .position(|r| !r.aircraft_survived)
            .expect("the novelty bites once");
        let b = hydra[first_loss];
        assert!(
            b.novelty_active && b.detected,
            "trial {trial}: detected at the first loss"
        );
        assert_eq!(
            b.repair_mmos.as_deref(),
            Some("red_weapon_range SAM +1"),
            "trial {trial}"
        );
        assert!(
            hydra[first_loss + 1..]
                .iter()
                .all(|r| r.aircraft_survived && !r.detected),
            "trial {trial}: no loss or alarm after the repair"
        );
        assert!(
            hydra
                .iter()
                .filter(|r| !r.novelty_active)
                .all(|r| !r.detected),
            "trial {trial}: no false positive"
        );
    }
    let base_losses = all
        .iter()
        .filter(|r| r.agent.name() == "baseline" && r.novelty_active && !r.aircraft_survived)
        .count();
    assert!(
        base_losses >= 10,
        "the baseline keeps losing aircraft: {base_losses}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Without novelty: no false positive on 200 medium-fidelity battles, and fewer than 25 %
/// on 200 high-fidelity battles (the paper saw 0–22 %), HYDRA detecting from C > T alone.
#[test]
fn false_positives_without_novelty_on_200_battles_per_fidelity() {
    let d = tmp("no-novelty");
    let (code, out, err) = hydra(&[
        "run",
        "experiments/smoke.yaml",
        "--quiet",
        "--set",
        "novelties=[none]",
        "--set",
        "agents=[hydra]",
        "--set",
        "trials=10",
        "--set",
        "fidelities=[medium,high]",
        "--out",
        &d.display().to_string(),
    ]);
    assert_eq!(code, 0, "{out}\n{err}");
    let all = rows(&d);
    for (fidelity, limit) in [("medium", 0.0), ("high", 0.25)] {
        let b: Vec<&BattleRow> = all
            .iter()
            .filter(|r| r.fidelity.name() == fidelity)
            .collect();
        assert_eq!(b.len(), 200, "{fidelity}");
        assert!(b.iter().all(|r| !r.novelty_active));
        let fp = b.iter().filter(|r| r.detected).count() as f64 / b.len() as f64;
        eprintln!("{fidelity}: false positives {:.1} %", 100.0 * fp);
        if limit == 0.0 {
            assert_eq!(fp, 0.0, "{fidelity}");
        } else {
            assert!(fp < limit, "{fidelity}: {fp}");
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// Planner limits inside campaigns: the node limit is part of the experiment, so running
/// out of nodes is a recorded outcome (mission aborted, `no_plan`) identical on every
/// machine; the wall-clock limit is only a safety net, and its hit is a failed battle
/// (status `failed`, the error says which limit), never a crash or a silent `no_plan`.
#[test]
fn planner_limits_become_recorded_outcomes() {
    let nodes = tmp("node-limit");
    let (code, out, err) = hydra(&[
        "run",
        "experiments/smoke.yaml",
        "--quiet",
        "--set",
        "planner.max_nodes=1",
        "--set",
        "trials=1",
        "--out",
        &nodes.display().to_string(),
    ]);
    assert_eq!(code, 0, "{out}\n{err}");
    let all = rows(&nodes);
    assert_eq!(all.len(), 80);
    assert!(all.iter().all(|r| {
        r.status == hydra_exp::results::record::Status::Ok
            && r.aborted
            && r.abort_reason.map(|a| a.name()) == Some("no_plan")
            && !r.target_destroyed
    }));
    let clock = tmp("time-limit");
    let (code, out, err) = hydra(&[
        "run",
        "experiments/smoke.yaml",
        "--quiet",
        "--set",
        "planner.timeout_s=0.000000001",
        "--set",
        "trials=1",
        "--out",
        &clock.display().to_string(),
    ]);
    assert_eq!(code, 1, "{out}\n{err}");
    assert!(err.contains("wall-clock limit"), "{err}");
    let all = rows(&clock);
    assert_eq!(all.len(), 4, "one failed battle per run");
    assert!(all.iter().all(|r| {
        r.status == hydra_exp::results::record::Status::Failed
            && r.error
                .as_deref()
                .is_some_and(|e| e.contains("wall-clock limit"))
    }));
    let _ = std::fs::remove_dir_all(&nodes);
    let _ = std::fs::remove_dir_all(&clock);
}

/// `planner.timeout_s: 1e20` (a safety net set out of reach) runs; it once overflowed
/// `Duration::from_secs_f64` and panicked the campaign runner.
#[test]
fn a_huge_planner_timeout_runs() {
    let out = tmp("huge-timeout");
    let (code, o, e) = hydra(&[
        "run",
        "experiments/smoke.yaml",
        "--set",
        "planner.timeout_s=1e20",
        "--set",
        "trials=1",
        "--quiet",
        "--out",
        &out.display().to_string(),
    ]);
    assert_eq!(code, 0, "{o}\n{e}");
    assert_eq!(
        rows(&out).len(),
        4 * 20,
        "2 novelties × 2 agents × 1 trial × 20 battles"
    );
    let _ = std::fs::remove_dir_all(&out);
}
