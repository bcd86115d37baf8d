//! Configuration: every shipped file validates; every bad input gives a located diagnostic
//! (snapshot) and exit code 2, never a panic or a hang; expansion ids are stable.

use std::path::{Path, PathBuf};

use hydra_exp::campaign::expand::{expand, Run};
use hydra_exp::cli;
use hydra_exp::config;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs the CLI in-process from the crate root; returns (exit code, stdout, stderr).
fn hydra(args: &[&str]) -> (i32, String, String) {
    let mut argv = vec!["hydra-exp".to_string()];
    argv.extend(args.iter().map(|s| s.to_string()));
    let mut out = Vec::new();
    let mut err = Vec::new();
    let code = cli::run(&argv, &mut out, &mut err);
    (
        code,
        String::from_utf8_lossy(&out).into_owned(),
        String::from_utf8_lossy(&err).into_owned(),
    )
}

fn yaml_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            yaml_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "yaml" || e == "yml") {
            out.push(p);
        }
    }
}

#[test]
fn every_shipped_file_validates() {
    // The crate root is the working directory of integration tests.
    let mut files = Vec::new();
    for dir in ["experiments", "novelties", "domains"] {
        yaml_files(&root().join(dir), &mut files);
    }
    assert!(
        files.len() >= 18,
        "expected the seed data, found {} files",
        files.len()
    );
    for f in &files {
        let rel = f.strip_prefix(root()).unwrap_or(f);
        let (code, out, err) = hydra(&["validate", &rel.display().to_string()]);
        assert_eq!(code, 0, "{} does not validate:\n{err}", rel.display());
        assert!(out.starts_with("ok: "), "{out}");
    }
    for domain in ["domains/military", "domains/cartpole"] {
        let (code, out, err) = hydra(&["validate", domain]);
        assert_eq!(code, 0, "{err}");
        assert!(out.starts_with("ok: "), "{out}");
    }
    // An experiment's plug-in is its domain's after --set.
    let (code, out, err) = hydra(&[
        "validate",
        "experiments/smoke.yaml",
        "--set",
        "domain=domains/cartpole",
        "--set",
        "novelties=[none]",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("ok: "), "{out}");
    // The CartPole files are checked by CartPole's schemas, not the battlefield's.
    for (file, kind) in [
        ("domains/cartpole/mmo.yaml", "(CartPole MMO set)"),
        ("domains/cartpole/fidelity/high.yaml", "(CartPole preset)"),
        ("experiments/cartpole.yaml", "(experiment)"),
    ] {
        let (code, out, err) = hydra(&["validate", file]);
        assert_eq!(code, 0, "{err}");
        assert!(out.trim_end().ends_with(kind), "{file}: {out}");
    }
}

/// The bad-input corpus: (case name, arguments after `validate`).
fn cases() -> Vec<(String, Vec<String>)> {
    let dir = Path::new("tests/data/bad_configs");
    let mut list: Vec<(String, Vec<String>)> = Vec::new();
    let mut names: Vec<String> = std::fs::read_dir(root().join(dir))
        .expect("tests/data/bad_configs exists")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".yaml") && n != "cyclic_extends_b.yaml")
        .collect();
    names.sort();
    for n in names {
        let stem = n.trim_end_matches(".yaml").to_string();
        list.push((stem, vec![dir.join(&n).display().to_string()]));
    }
    for (name, set) in [
        ("set_wrong_type", "trials=abc"),
        ("set_unknown_key", "trails=3"),
        ("set_no_equals", "trials"),
        ("set_bad_enum", "fidelities=[medium, ultra]"),
        ("set_bad_path", "planner..delta_t=1"),
        ("set_index_out_of_range", "novelties[7]=none"),
    ] {
        list.push((
            name.to_string(),
            vec!["experiments/smoke.yaml".into(), "--set".into(), set.into()],
        ));
    }
    for (name, sweep) in [
        ("sweep_cli_unknown_key", "inconsistency.treshold=0.5,1"),
        ("sweep_cli_wrong_type", "repair.budget=50,many"),
        ("sweep_cli_not_sweepable", "output.dir=a,b"),
        ("sweep_cli_no_equals", "repair.budget"),
        (
            "sweep_cli_bad_mmo",
            "mmo.only=[red_weapon_range],[red_wepon_range]",
        ),
    ] {
        list.push((
            name.to_string(),
            vec![
                "experiments/smoke.yaml".into(),
                "--sweep".into(),
                sweep.into(),
            ],
        ));
    }
    // A key CartPole does not use, set on the command line, is located at the argument; an
    // onset outside a CartPole trial is worded in episodes.
    for (name, set) in [
        ("cartpole_set_not_cartpole", "planner.delta_t=1"),
        ("cartpole_set_onset_outside", "injection={min: 3, max: 40}"),
    ] {
        list.push((
            name.to_string(),
            vec![
                "experiments/cartpole.yaml".into(),
                "--set".into(),
                set.into(),
            ],
        ));
    }
    for dir in ["cartpole_domain", "cartpole_plugin_typo"] {
        list.push((
            dir.to_string(),
            vec![format!("tests/data/bad_configs/{dir}")],
        ));
    }
    list
}

fn generated(name: &str, bytes: &[u8]) -> String {
    let dir = root().join("tests/data/bad_configs/generated");
    std::fs::create_dir_all(&dir).expect("create generated dir");
    std::fs::write(dir.join(name), bytes).expect("write generated case");
    format!("tests/data/bad_configs/generated/{name}")
}

#[test]
fn bad_configs_give_located_diagnostics_and_exit_2() {
    let mut all = cases();
    // Large and deep inputs are generated, not committed.
    let mut big = b"name: big\nseed: 1\ndescription: |\n".to_vec();
    while big.len() < 20 * 1024 * 1024 {
        big.extend_from_slice(
            b"  0123456789012345678901234567890123456789012345678901234567890123456789\n",
        );
    }
    all.push(("big_20mb".into(), vec![generated("big_20mb.yaml", &big)]));
    let depth = 10_000;
    let deep = format!(
        "name: deep\nseed: 1\nx: {}{}\n",
        "[".repeat(depth),
        "]".repeat(depth)
    );
    all.push((
        "deep_nesting".into(),
        vec![generated("deep_nesting.yaml", deep.as_bytes())],
    ));
    let deep_map = format!(
        "name: deep\nseed: 1\nx: {}1{}\n",
        "{a: ".repeat(depth),
        "}".repeat(depth)
    );
    all.push((
        "deep_mapping".into(),
        vec![generated("deep_mapping.yaml", deep_map.as_bytes())],
    ));

    assert!(all.len() >= 25, "the corpus holds {} cases", all.len());
    for (name, args) in all {
        let mut argv = vec!["validate"];
        argv.extend(args.iter().map(String::as_str));
        let (code, out, err) = hydra(&argv);
        assert_eq!(
            code, 2,
            "case {name}: exit {code}\nstdout: {out}\nstderr: {err}"
        );
        assert!(
            err.contains("error: "),
            "case {name}: no diagnostic:\n{err}"
        );
        assert!(err.contains("-->"), "case {name}: no location:\n{err}");
        insta::assert_snapshot!(format!("bad_config__{name}"), err);
    }
}

#[test]
fn all_errors_of_a_file_are_reported() {
    let (code, _, err) = hydra(&["validate", "tests/data/bad_configs/many_errors.yaml"]);
    assert_eq!(code, 2);
    for needle in ["`hihg`", "`gama`", "`serch`", "3 errors found"] {
        assert!(err.contains(needle), "missing {needle}:\n{err}");
    }
    assert!(err.contains("did you mean `high`?"), "{err}");
    assert!(err.contains("did you mean `gamma`?"), "{err}");
    assert!(err.contains("did you mean `search`?"), "{err}");
}

#[test]
fn all_semantic_errors_of_a_file_are_reported() {
    let (code, _, err) = hydra(&[
        "validate",
        "tests/data/bad_configs/many_semantic_errors.yaml",
    ]);
    assert_eq!(code, 2);
    for needle in ["trials", "gamma", "threshold", "delta_t", "4 errors found"] {
        assert!(err.contains(needle), "missing {needle}:\n{err}");
    }
}

#[test]
fn diagnostics_point_at_the_offending_line() {
    let (_, _, err) = hydra(&["validate", "tests/data/bad_configs/gamma_one.yaml"]);
    assert!(
        err.contains("tests/data/bad_configs/gamma_one.yaml:6:10"),
        "{err}"
    );
    let (_, _, err) = hydra(&["validate", "tests/data/bad_configs/unknown_key.yaml"]);
    assert!(err.contains("unknown_key.yaml:3:1"), "{err}");
    assert!(err.contains("did you mean `trials`?"), "{err}");
}

fn load(path: &str, set: &[&str]) -> Vec<Run> {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    let sweep = config::load_sweep(Path::new(path), &set, &[])
        .unwrap_or_else(|d| panic!("{}", config::diag::render_all(&d)));
    expand(&sweep).expect("expands")
}

fn ids(runs: &[Run]) -> Vec<String> {
    runs.iter().map(|r| r.id.0.clone()).collect()
}

#[test]
fn paper_expands_to_the_full_matrix() {
    let runs = load("experiments/paper.yaml", &[]);
    // 2 fidelities × 10 novelty variants × 2 agents × 96 trials.
    assert_eq!(runs.len(), 3840);
    let unique: std::collections::BTreeSet<_> = ids(&runs).into_iter().collect();
    assert_eq!(unique.len(), 3840, "run ids collide");
    for class in [
        "object",
        "agent",
        "action",
        "relation",
        "interaction",
        "environment",
        "goal",
        "event",
    ] {
        assert!(
            runs.iter().any(|r| r.class == class),
            "class {class} missing"
        );
    }
    // Paired design: baseline and hydra (and both fidelities) share t_N and strength per trial.
    for r in &runs {
        let twin = runs
            .iter()
            .find(|o| o.novelty == r.novelty && o.trial == r.trial && o.agent != r.agent)
            .expect("twin run");
        assert_eq!(r.sampled, twin.sampled);
        assert_eq!(r.trial_seed, twin.trial_seed);
        let t_n = r.sampled.as_ref().expect("paper runs have novelties").t_n;
        assert!((3..=12).contains(&t_n));
    }
    let (code, out, _) = hydra(&["expand", "experiments/paper.yaml", "--count"]);
    assert_eq!((code, out.trim()), (0, "3840"));
    let (code, out, _) = hydra(&["expand", "experiments/paper.yaml", "--json"]);
    assert_eq!(code, 0);
    let parsed: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(parsed.as_array().map(Vec::len), Some(3840));
}

#[test]
fn run_ids_are_stable_and_sensitive() {
    let base = ids(&load("experiments/paper.yaml", &[]));
    assert_eq!(
        base,
        ids(&load("experiments/paper.yaml", &[])),
        "ids differ between two loads"
    );
    // Keys reordered, defaults written out, paths spelt differently: same ids.
    assert_eq!(
        base,
        ids(&load("tests/data/expand/paper_reordered.yaml", &[]))
    );
    // Values that change no outcome: same ids.
    assert_eq!(
        base,
        ids(&load(
            "experiments/paper.yaml",
            &["name=renamed", "description=x", "output.dir=elsewhere"]
        ))
    );
    // Adding trials keeps the existing trials' ids.
    let more = load("experiments/paper.yaml", &["trials=97"]);
    let kept: Vec<String> = more
        .iter()
        .filter(|r| r.trial < 96)
        .map(|r| r.id.0.clone())
        .collect();
    let mut sorted_base = base.clone();
    sorted_base.sort();
    let mut sorted_kept = kept;
    sorted_kept.sort();
    assert_eq!(sorted_base, sorted_kept);
    // Any value that affects a run changes every affected id.
    for set in [
        "inconsistency.gamma=0.8",
        "seed=1",
        "planner.delta_t=0.5",
        "battles=19",
        "repair.budget=10",
        "inconsistency.weights.aircraft_status=5",
    ] {
        let changed = ids(&load("experiments/paper.yaml", &[set]));
        assert!(
            base.iter().zip(&changed).all(|(a, b)| a != b),
            "--set {set} left some ids unchanged"
        );
    }
}

#[test]
fn overrides_apply_and_are_type_checked() {
    let (code, out, _) = hydra(&[
        "expand",
        "experiments/smoke.yaml",
        "--count",
        "--set",
        "trials=5",
        "--set",
        "fidelities=[medium, high]",
    ]);
    assert_eq!((code, out.trim()), (0, "40"));
    let (code, _, err) = hydra(&["expand", "experiments/smoke.yaml", "--set", "trials=-1"]);
    assert_eq!(code, 2);
    assert!(err.contains("--set trials=-1"), "{err}");
}

#[test]
fn every_subcommand_has_help_with_an_example() {
    for sub in ["run", "validate", "expand", "report", "plan", "merge"] {
        let (code, out, _) = hydra(&[sub, "--help"]);
        assert_eq!(code, 0, "{sub} --help");
        assert!(
            out.contains("Example"),
            "{sub} --help has no example:\n{out}"
        );
    }
}

#[test]
fn the_binary_exits_2_on_bad_input() {
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_hydra-exp"))
        .args(["validate", "tests/data/bad_configs/gamma_one.yaml"])
        .current_dir(root())
        .output()
        .expect("run the binary");
    assert_eq!(status.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&status.stderr).contains("gamma_one.yaml:6:10"));
}

#[test]
fn merge_needs_out_and_existing_shards() {
    let (code, _, err) = hydra(&["merge", "results/none-1", "results/none-2"]);
    assert_eq!(code, 2);
    assert!(err.contains("--out"), "{err}");
    let (code, _, err) = hydra(&[
        "merge",
        "tests/data/no-such-shard",
        "--out",
        "/proc/hydra-exp-no",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("no run.json"), "{err}");
}

/// A copy of `domains/<name>` in a fresh temporary directory, with `from` replaced by `to`
/// in its domain.pddl.
fn domain_copy_with(name: &str, from: &str, to: &str) -> (tempfile::TempDir, PathBuf) {
    let tmp = tempfile::tempdir().expect("temp dir");
    let src = root().join("domains").join(name);
    let dst = tmp.path().join(name);
    for sub in ["", "fidelity"] {
        std::fs::create_dir_all(dst.join(sub)).expect("dir");
        for e in std::fs::read_dir(src.join(sub))
            .expect("domain dir")
            .flatten()
        {
            if e.path().is_file() {
                std::fs::copy(e.path(), dst.join(sub).join(e.file_name())).expect("copy");
            }
        }
    }
    let pddl = dst.join("domain.pddl");
    let text = std::fs::read_to_string(&pddl).expect("domain.pddl");
    assert!(
        text.contains(from),
        "{name}: `{from}` is not in domain.pddl"
    );
    std::fs::write(&pddl, text.replace(from, to)).expect("write domain.pddl");
    (tmp, dst)
}

/// Each plug-in's planning step (`domains::planning`) checks its folder's PDDL+ domain at
/// load: a domain without an action the plug-in reads its commands from, or one the
/// plug-in's problem does not ground against, is an error at domain.yaml's `pddl` key
/// (exit 2, before any run), for the folder and for an experiment on it; the shipped
/// folders pass (`every_shipped_file_validates`).
#[test]
fn a_domain_out_of_step_with_its_plug_in_is_an_error_before_any_run() {
    for (name, from, to, expected, experiment) in [
        (
            "military",
            "(:action fire",
            "(:action shoot",
            "no action `fire` with 2 parameter(s)",
            "experiments/smoke.yaml",
        ),
        (
            "cartpole",
            "(gravity)",
            "(g)",
            "undefined function `gravity`",
            "experiments/cartpole.yaml",
        ),
        (
            "cartpole",
            "(:action push_left",
            "(:action push_l",
            "no action `push_left` with 0 parameter(s)",
            "experiments/cartpole.yaml",
        ),
    ] {
        let (_tmp, dir) = domain_copy_with(name, from, to);
        let d = dir.display().to_string();
        let (code, _, err) = hydra(&["validate", &d]);
        assert_eq!(code, 2, "{name} {from}: {err}");
        assert!(err.contains(expected), "{name} {from}: {err}");
        assert!(err.contains("domain.yaml:5:7"), "{name} {from}: {err}");
        let set = format!("domain={d}");
        let (code, _, err) = hydra(&["validate", experiment, "--set", &set]);
        assert_eq!(code, 2, "{name} {from} via {experiment}: {err}");
        assert!(
            err.contains(expected),
            "{name} {from} via {experiment}: {err}"
        );
    }
}
