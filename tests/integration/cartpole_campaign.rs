//! CartPole campaigns through `hydra-exp run`: the Python reference environment
//! (tests/cartpole_env.py, an external simulator) gives the built-in simulator's results
//! byte for byte, and a simulator that exits, hangs or prints garbage mid-trial gives a
//! recorded failed run with the reason while every other run stays intact. Skipped (with a
//! note on stderr) where `python3` is not installed.

use std::path::{Path, PathBuf};

use hydra_exp::cli;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn hydra(args: &[&str]) -> (i32, String, String) {
    let mut argv = vec!["hydra-exp".to_string()];
    argv.extend(args.iter().map(|s| s.to_string()));
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = cli::run(&argv, &mut out, &mut err);
    (
        code,
        String::from_utf8_lossy(&out).into_owned(),
        String::from_utf8_lossy(&err).into_owned(),
    )
}

/// A CartPole domain folder in `dir` on the shipped files, with `simulator` (a YAML
/// mapping, or none) as its simulator.
fn domain(dir: &Path, simulator: Option<&str>) -> PathBuf {
    let d = dir.join("domain");
    std::fs::create_dir_all(&d).expect("domain dir");
    let shipped = root().join("domains/cartpole");
    let text = std::fs::read_to_string(shipped.join("domain.yaml")).expect("domain.yaml");
    let mut text = text
        .replace(
            "pddl: domain.pddl",
            &format!("pddl: {}", shipped.join("domain.pddl").display()),
        )
        .replace(
            "mmo: mmo.yaml",
            &format!("mmo: {}", shipped.join("mmo.yaml").display()),
        )
        .replace(
            "medium: fidelity/medium.yaml",
            &format!("medium: {}", shipped.join("fidelity/medium.yaml").display()),
        )
        .replace(
            "high: fidelity/high.yaml",
            &format!("high: {}", shipped.join("fidelity/high.yaml").display()),
        );
    if let Some(s) = simulator {
        text.push_str(&format!("simulator: {s}\n"));
    }
    std::fs::write(d.join("domain.yaml"), text).expect("write domain.yaml");
    d
}

/// A small CartPole experiment in `dir` on `domain`: both presets, two novelties.
fn experiment(dir: &Path, domain: &Path, agents: &str, trials: u32) -> PathBuf {
    let nov = |n: &str| {
        root()
            .join(format!("novelties/{n}.yaml"))
            .display()
            .to_string()
    };
    let text = format!(
        "name: cp\nseed: 5\ntrials: {trials}\nbattles: 5\ninjection: {{min: 2, max: 3}}\n\
         fidelities: [medium, high]\nagents: {agents}\n\
         novelties: [none, {}, {}]\ndomain: {}\n\
         inconsistency: {{gamma: 0.9, threshold: 0.01, thresholds: {{medium: 0.001, high: 0.09}}}}\n\
         repair: {{budget: 300}}\n",
        nov("cartpole_length_up"),
        nov("cartpole_force_mag_down"),
        domain.display()
    );
    let p = dir.join("cp.yaml");
    std::fs::write(&p, text).expect("write experiment");
    p
}

fn run(exp: &Path, out: &Path) -> (i32, String) {
    let (code, _, err) = hydra(&[
        "run",
        &exp.display().to_string(),
        "--out",
        &out.display().to_string(),
        "--quiet",
        "--jobs",
        "2",
    ]);
    (code, err)
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn script() -> String {
    root().join("tests/cartpole_env.py").display().to_string()
}

#[test]
fn the_python_reference_campaign_equals_the_built_in_one_byte_for_byte() {
    if !crate::common::have_python("cartpole_campaign") {
        return;
    }
    let tmp = tempfile::tempdir().expect("tempdir");
    let built_in = domain(&tmp.path().join("a"), None);
    let python = domain(
        &tmp.path().join("b"),
        Some(&format!(
            "{{command: [python3, {}, --preset, \"{{preset}}\"], timeout_ms: 20000}}",
            script()
        )),
    );
    let (ea, eb) = (
        experiment(
            &tmp.path().join("a"),
            &built_in,
            "[baseline, hydra, oracle]",
            1,
        ),
        experiment(
            &tmp.path().join("b"),
            &python,
            "[baseline, hydra, oracle]",
            1,
        ),
    );
    let (oa, ob) = (tmp.path().join("out-a"), tmp.path().join("out-b"));
    let (code, err) = run(&ea, &oa);
    assert_eq!(code, 0, "{err}");
    let (code, err) = run(&eb, &ob);
    assert_eq!(code, 0, "{err}");
    for f in [
        "battles.parquet",
        "trials.parquet",
        "repairs.parquet",
        "report.md",
    ] {
        assert!(read(&oa.join(f)) == read(&ob.join(f)), "{f} differs");
    }
    // The rows are CartPole's: an episode's steps and score, no battlefield outcome.
    let rows = hydra_exp::report::markdown::read_battles(&oa).expect("battles");
    assert_eq!(rows.len(), 2 * 3 * 3 * 5);
    assert!(rows
        .iter()
        .all(|r| r.episode.is_some_and(|e| e.score <= 1.0)));
    let report = String::from_utf8_lossy(&read(&oa.join("report.md"))).into_owned();
    assert!(report.contains("## CartPole: SAIL-ON metrics"), "{report}");
    assert!(report.contains("### high fidelity"), "{report}");
}

#[test]
fn a_simulator_that_fails_mid_trial_gives_a_failed_run_and_leaves_the_others() {
    if !crate::common::have_python("cartpole_campaign") {
        return;
    }
    let tmp = tempfile::tempdir().expect("tempdir");
    let reference = domain(&tmp.path().join("ref"), None);
    let er = experiment(&tmp.path().join("ref"), &reference, "[hydra]", 1);
    let or = tmp.path().join("out-ref");
    let (code, err) = run(&er, &or);
    assert_eq!(code, 0, "{err}");
    let want = hydra_exp::report::markdown::read_battles(&or).expect("reference rows");
    // The high preset's process misbehaves after 30 steps; the medium one is the reference.
    for (case, hook, timeout, reason) in [
        ("exits", "--fail-after 30", 20000, "exited during"),
        ("hangs", "--hang-after 30", 1500, "did not answer"),
        ("garbage", "--garbage-after 30", 20000, "expected"),
    ] {
        let shell = format!(
            "if [ {{fidelity}} = high ]; then exec python3 {s} --preset {{preset}} {hook}; \
             else exec python3 {s} --preset {{preset}}; fi",
            s = script()
        );
        let sim = format!("{{command: [sh, -c, '{shell}'], timeout_ms: {timeout}}}");
        let d = domain(&tmp.path().join(case), Some(&sim));
        let e = experiment(&tmp.path().join(case), &d, "[hydra]", 1);
        let out = tmp.path().join(format!("out-{case}"));
        let (code, err) = run(&e, &out);
        assert_eq!(code, 1, "{case}: a failed run exits 1\n{err}");
        let rows = hydra_exp::report::markdown::read_battles(&out).expect("rows");
        let (high, medium): (Vec<_>, Vec<_>) = rows
            .iter()
            .partition(|r| r.fidelity == hydra_exp::world::Fidelity::High);
        // Every medium run is intact: the reference's rows.
        let want_medium: Vec<_> = want
            .iter()
            .filter(|r| r.fidelity == hydra_exp::world::Fidelity::Medium)
            .collect();
        assert_eq!(medium, want_medium, "{case}");
        // The novelty runs' high trials fail with the reason (none's episodes may end
        // before step 30 only if the pole falls, which it does not here).
        let failed: Vec<_> = high
            .iter()
            .filter(|r| r.status == hydra_exp::results::record::Status::Failed)
            .collect();
        assert_eq!(failed.len(), 3, "{case}: one failed row per high run");
        for f in failed {
            let why = f.error.as_deref().unwrap_or_default();
            assert!(why.to_lowercase().contains(reason), "{case}: {why}");
        }
    }
}

#[test]
fn the_shipped_mmo_file_is_the_set_the_agent_tests_use() {
    let d = hydra_exp::config::load_cartpole_domain(&root().join("domains/cartpole"), None)
        .expect("the shipped CartPole folder loads");
    assert_eq!(
        hydra_exp::campaign::cartpole::cart_mmos(&d.mmo.mmos),
        hydra_exp::domains::cartpole::repair::CartMmo::shipped_set()
    );
}

/// battles.parquet's `constant_error_steps` (docs/results.md): null before the onset and in
/// control trials; from the onset on, the baseline's never-repaired model stays the
/// novelty's whole distance from the truth, while HYDRA's medium-fidelity model ends within
/// one MMO step of it (the report's "Repaired ≤ 1 step").
#[test]
fn the_model_error_in_mmo_steps_is_recorded_per_episode() {
    use hydra_exp::results::parquet;
    use hydra_exp::world::settings::AgentKind;
    let dir = std::env::temp_dir().join(format!("hydra-exp-cp-error-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    let exp = experiment(&dir, &domain(&dir, None), "[baseline, hydra]", 1);
    let out = dir.join("out");
    let (code, err) = run(&exp, &out);
    assert_eq!(code, 0, "{err}");
    let p = out.join("battles.parquet");
    let rows =
        parquet::battles_from_frame(&parquet::read(&p).expect("read"), "battles").expect("rows");
    let error = |r: &hydra_exp::results::record::BattleRow| {
        r.episode.expect("a CartPole row").constant_error_steps
    };
    let mut checked = 0;
    for r in &rows {
        match (r.novelty.as_str(), r.novelty_active) {
            ("none", _) | (_, false) => assert_eq!(error(r), None, "{r:?}"),
            (_, true) => assert!(error(r).is_some(), "{r:?}"),
        }
    }
    for novelty in ["cartpole_length_up", "cartpole_force_mag_down"] {
        let of = |agent: AgentKind| -> Vec<f64> {
            rows.iter()
                .filter(|r| r.novelty == novelty && r.agent == agent && r.novelty_active)
                .filter(|r| r.fidelity.name() == "medium")
                .filter_map(error)
                .collect()
        };
        let (base, hydra) = (of(AgentKind::Baseline), of(AgentKind::Hydra));
        assert!(!base.is_empty() && !hydra.is_empty(), "{novelty}");
        assert!(
            base.iter().all(|&e| e == base[0] && e > 1.0),
            "{novelty}: {base:?}"
        );
        let last = hydra[hydra.len() - 1];
        assert!(last <= 1.0 + 1e-9, "{novelty}: HYDRA ends {last} steps off");
        checked += 1;
    }
    assert_eq!(checked, 2);
    let report = std::fs::read_to_string(out.join("report.md")).expect("report");
    assert!(report.contains("Repaired ≤ 1 step"), "{report}");
    let _ = std::fs::remove_dir_all(&dir);
}
