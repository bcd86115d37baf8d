//! The main job end to end on the smoke experiment: `hydra-exp run` writes every file, the
//! results are identical whatever `--jobs`, and HYDRA finds the paper's repairs in medium
//! fidelity while the baseline keeps failing.

use std::path::PathBuf;

use hydra_exp::campaign::record::BattleRow;
use hydra_exp::report::parquet;

fn hydra(args: &[&str]) -> (i32, String, String) {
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

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hydra-exp-pipeline-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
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
    let _ = std::fs::remove_dir_all(&kept);
    assert!(all
        .iter()
        .all(|r| r.status == hydra_exp::campaign::record::Status::Ok));
    // Pre-novelty battles in MF are consistent by construction: no false positive.
    assert!(all
        .iter()
        .filter(|r| !r.novelty_active)
        .all(|r| !r.detected && r.inconsistency == Some(0.0)));
    for (novelty, repair) in [
        ("sam_range", "red_weapon_range SAM +1"),
        ("target_hardening", "enemy_hp TGT +1"),
    ] {
        let hydra: Vec<&BattleRow> = all
            .iter()
            .filter(|r| r.novelty == novelty && r.agent == "hydra")
            .collect();
        let repairs: Vec<&str> = hydra
            .iter()
            .filter_map(|r| r.repair_mmos.as_deref())
            .collect();
        assert_eq!(
            repairs.len(),
            2,
            "{novelty}: one repair per campaign: {repairs:?}"
        );
        assert!(
            repairs.iter().all(|m| *m == repair),
            "{novelty}: {repairs:?}"
        );
        // After its repair, HYDRA's model explains every battle.
        for trial in 0..2 {
            let camp: Vec<&&BattleRow> = hydra.iter().filter(|r| r.trial == trial).collect();
            let at = camp.iter().position(|r| r.repaired).expect("repaired");
            assert!(
                camp[at + 1..].iter().all(|r| r.inconsistency == Some(0.0)),
                "{novelty} trial {trial}"
            );
        }
    }
    // Hardening: the baseline never destroys the hardened target; HYDRA does after repair.
    let post = |agent: &str| -> (usize, usize) {
        let v: Vec<&BattleRow> = all
            .iter()
            .filter(|r| r.novelty == "target_hardening" && r.agent == agent && r.novelty_active)
            .collect();
        (v.iter().filter(|r| r.target_destroyed).count(), v.len())
    };
    assert_eq!(post("baseline").0, 0);
    let (k, n) = post("hydra");
    assert_eq!(
        k,
        n - 2,
        "HYDRA fails only its detection battle in each of the 2 campaigns"
    );
    // trials.parquet and repairs.parquet agree with an independent recount from battles.
    let trials = parquet::read(&a.join("trials.parquet")).expect("trials.parquet");
    assert_eq!(trials.height(), 8);
    let cdt = trials
        .column("is_cdt")
        .expect("is_cdt")
        .bool()
        .expect("bool")
        .iter()
        .filter(|v| *v == Some(true))
        .count();
    let recount = all
        .chunk_by(|x, y| x.run_id == y.run_id)
        .filter(|c| c[0].agent == "hydra")
        .filter(|c| {
            let t_n = c[0].t_n.unwrap_or(u32::MAX);
            c.iter().all(|b| !(b.detected && b.battle < t_n))
                && c.iter().any(|b| b.detected && b.battle >= t_n)
        })
        .count();
    assert_eq!(cdt, recount);
    let repairs = parquet::read(&a.join("repairs.parquet")).expect("repairs.parquet");
    assert_eq!(repairs.height(), all.iter().filter(|r| r.repaired).count());
    let report = std::fs::read_to_string(a.join("report.md")).expect("report");
    assert!(
        report.contains(
            "| sam_range | agent | 2 | 20.0 | 95 | 100 | red_weapon_range SAM +1 (2/2) | 1.00 |"
        ),
        "{report}"
    );
    // The paper's tables carry our value beside the published one.
    for row in [
        "| Agent (sam_range) | 20.0 · 20 | timings.md · 74.02 | 95 · 95 | 100 · 100 | red_weapon_range SAM +1 (2/2); Red Weapon Range + 1 | 1.00 · 1 |",
        "| Relation (target_hardening) | 1.0 · 1 | timings.md · 6.51 | 100 · 100 | 100 · 100 | enemy_hp TGT +1 (2/2); Enemy target HP + 1 | 1.00 · 1 |",
        "| False pos % | — · 0 | 0 [0–16] · 0 | 0 [0–16] · 0 | — · 0 | — · 0 | — · 0 |",
    ] {
        assert!(report.contains(row), "{row}\n{report}");
    }
    assert!(
        !report.contains("### Table 2"),
        "no high-fidelity results, no Table 2"
    );
    // One panel per novelty, two lines (target, aircraft) per agent.
    let svg = std::fs::read_to_string(a.join("plots/medium.svg")).expect("plot");
    assert_eq!(svg.matches("<polyline").count(), 2 * 2 * 2);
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
                .filter(|r| r.agent == agent && r.trial == trial)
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
        .filter(|r| r.agent == "baseline" && r.novelty_active && !r.aircraft_survived)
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
        let b: Vec<&BattleRow> = all.iter().filter(|r| r.fidelity == fidelity).collect();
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
        r.status == hydra_exp::campaign::record::Status::Ok
            && r.aborted
            && r.abort_reason.as_deref() == Some("no_plan")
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
        r.status == hydra_exp::campaign::record::Status::Failed
            && r.error
                .as_deref()
                .is_some_and(|e| e.contains("wall-clock limit"))
    }));
    let _ = std::fs::remove_dir_all(&nodes);
    let _ = std::fs::remove_dir_all(&clock);
}
