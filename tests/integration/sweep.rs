//! Issue #18: sweeps. The matrix over any configuration key (`sweep:` and `--sweep`), run
//! ids and resume, one typed Parquet column per axis, the report's tables and plots, and
//! the HF threshold trade-off on a reduced run.

use std::path::Path;

use hydra_exp::config;
use hydra_exp::metrics::Measure;
use hydra_exp::report::sweep::{table_rows, MEASURES};
use hydra_exp::results::parquet;

fn hydra(args: &[&str]) -> (i32, String, String) {
    let mut argv = vec!["hydra-exp".to_string()];
    argv.extend(args.iter().map(|s| s.to_string()));
    let (mut o, mut e) = (Vec::new(), Vec::new());
    let code = hydra_exp::cli::run(&argv, &mut o, &mut e);
    (
        code,
        String::from_utf8_lossy(&o).into_owned(),
        String::from_utf8_lossy(&e).into_owned(),
    )
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("hydra-exp-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn expand_count_is_the_product_of_the_axes() {
    let file = "experiments/ablation-threshold.yaml";
    let s = config::load_sweep(Path::new(file), &[], &[]).expect("loads");
    let b = &s.base.file;
    let per_point =
        b.fidelities.len() * s.base.novelties.len() * b.agents.len() * b.trials as usize;
    let points: usize = s.axes.iter().map(|a| a.values().count()).product();
    assert_eq!(points, 7, "the threshold axis");
    let (code, out, err) = hydra(&["expand", file, "--count"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.trim(), (points * per_point).to_string());
    // A command-line axis multiplies; one replacing the file's axis replaces its values.
    let (_, out, _) = hydra(&[
        "expand",
        file,
        "--count",
        "--sweep",
        "planner.search=gbfs,astar",
    ]);
    assert_eq!(out.trim(), (2 * points * per_point).to_string());
    let (_, out, _) = hydra(&[
        "expand",
        file,
        "--count",
        "--sweep",
        "inconsistency.threshold=1,2",
    ]);
    assert_eq!(out.trim(), (2 * per_point).to_string());
    // Every shipped sweep expands.
    for f in [
        "experiments/layouts.yaml",
        "experiments/ablation-budget.yaml",
    ] {
        let (code, out, err) = hydra(&["expand", f, "--count"]);
        assert_eq!(code, 0, "{f}: {err}");
        assert!(
            out.trim().parse::<usize>().is_ok_and(|n| n > 0),
            "{f}: {out}"
        );
    }
}

#[test]
fn run_ids_hash_the_swept_values_and_keep_unswept_ids() {
    let ids = |sweeps: &[&str]| -> Vec<String> {
        let sw: Vec<String> = sweeps.iter().map(|s| s.to_string()).collect();
        let s = config::load_sweep(Path::new("experiments/smoke.yaml"), &[], &sw).expect("loads");
        hydra_exp::campaign::expand::expand(&s)
            .expect("expands")
            .into_iter()
            .map(|r| r.id.0)
            .collect()
    };
    let plain = ids(&[]);
    let one = ids(&["inconsistency.threshold=0.5"]);
    let two = ids(&["inconsistency.threshold=0.5,2"]);
    assert_eq!(plain.len(), one.len());
    assert_ne!(plain, one, "a swept run's id names its axis");
    assert_eq!(
        one[..],
        two[..one.len()],
        "adding a value keeps the earlier points' ids"
    );
    let mut all = two.clone();
    all.sort();
    all.dedup();
    assert_eq!(all.len(), two.len(), "points never share a run");
}

#[test]
fn adding_a_value_and_resuming_runs_only_the_new_runs() {
    let out = tmp("resume");
    let o = out.display().to_string();
    let base = [
        "run",
        "experiments/smoke.yaml",
        "--quiet",
        "--set",
        "trials=1",
        "--out",
        &o,
    ];
    let with = |values: &str| -> Vec<String> {
        let mut v: Vec<String> = base.iter().map(|s| s.to_string()).collect();
        v.extend([
            "--sweep".into(),
            format!("inconsistency.threshold={values}"),
        ]);
        v
    };
    let run = |args: Vec<String>| {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, stdout, err) = hydra(&a);
        assert_eq!(code, 0, "{stdout}\n{err}");
        stdout
    };
    let first = run(with("0.5,2"));
    assert!(first.starts_with("8 runs run, 0 skipped"), "{first}");
    let mut again = with("0.5,2,4");
    again.push("--resume".into());
    let second = run(again);
    assert!(second.starts_with("4 runs run, 8 skipped"), "{second}");

    // One typed column per axis in battles and trials, the axes in run.json.
    let df = parquet::read(&out.join("battles.parquet")).expect("battles");
    let c = df
        .column("sweep.inconsistency.threshold")
        .expect("the axis column");
    assert_eq!(c.dtype().to_string(), "f64");
    let mut values: Vec<f64> = c.f64().expect("f64").into_no_null_iter().collect();
    values.dedup();
    assert_eq!(values, [0.5, 2.0, 4.0]);
    let trials = parquet::read(&out.join("trials.parquet")).expect("trials");
    assert_eq!(trials.height(), 12);
    assert!(trials.column("sweep.inconsistency.threshold").is_ok());
    let manifest: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("run.json")).expect("run.json"))
            .expect("json");
    assert_eq!(manifest["axes"][0]["key"], "inconsistency.threshold");
    assert_eq!(
        manifest["axes"][0]["column"],
        "sweep.inconsistency.threshold"
    );
    assert_eq!(
        manifest["axes"][0]["values"].as_array().map(Vec::len),
        Some(3)
    );

    // The report: a table per axis and fidelity, one row per value and agent, and a plot.
    let report = std::fs::read_to_string(out.join("report.md")).expect("report");
    assert!(
        report.contains("### `inconsistency.threshold`, medium fidelity"),
        "{report}"
    );
    for v in ["| 0.5 | hydra |", "| 2 | hydra |", "| 4 | baseline |"] {
        assert!(report.contains(v), "no row {v}:\n{report}");
    }
    let svg = std::fs::read_to_string(out.join("plots/sweep-0-inconsistency_threshold.svg"))
        .expect("the axis plot");
    assert!(svg.starts_with("<svg") && svg.contains("False pos %"));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn paper_settings_are_experiments_paper_yaml() {
    let s = config::load_sweep(Path::new("experiments/paper.yaml"), &[], &[]).expect("loads");
    let v = serde_json::to_value(&s.base.file).expect("json");
    for (key, label) in hydra_exp::report::published::PAPER_SETTINGS {
        let mut at = &v;
        for part in key.split('.') {
            at = &at[part];
        }
        let shown = match at {
            serde_json::Value::String(s) => s.clone(),
            serde_json::Value::Number(n) => n.as_f64().map(|x| x.to_string()).unwrap_or_default(),
            other => other.to_string(),
        };
        assert_eq!(shown, label, "{key} in experiments/paper.yaml");
    }
}

/// The HF detection / false-alarm trade-off, on a reduced ablation-threshold run: false
/// positives fall and false negatives rise as the threshold grows (the measured values the
/// report's table shows).
#[test]
fn hf_false_positives_fall_and_false_negatives_rise_with_the_threshold() {
    let out = tmp("threshold");
    let o = out.display().to_string();
    let (code, stdout, err) = hydra(&[
        "run",
        "experiments/ablation-threshold.yaml",
        "--quiet",
        "--jobs",
        "2",
        "--set",
        "trials=8",
        "--sweep",
        "inconsistency.threshold=0.25,1,5,20",
        "--out",
        &o,
    ]);
    assert_eq!(code, 0, "{stdout}\n{err}");
    let rows = hydra_exp::report::markdown::read_battles(&out).expect("rows");
    let table = table_rows(&rows, "inconsistency.threshold", 20240601);
    let at = |m: Measure| {
        MEASURES
            .iter()
            .position(|x| *x == m)
            .expect("a sweep measure")
    };
    let series = |m: Measure| -> Vec<f64> {
        table
            .iter()
            .filter(|r| r.agent == "hydra")
            .map(|r| r.rates[at(m)].map_or(f64::NAN, |e| e.value))
            .collect()
    };
    let fp = series(Measure::FalsePositive);
    let fneg = series(Measure::FalseNegative);
    eprintln!("thresholds 0.25, 1, 5, 20: false pos {fp:?}, false neg {fneg:?}");
    assert_eq!(fp.len(), 4);
    assert!(
        fp.windows(2).all(|w| w[1] <= w[0]),
        "false positives do not fall: {fp:?}"
    );
    assert!(
        fneg.windows(2).all(|w| w[1] >= w[0]),
        "false negatives do not rise: {fneg:?}"
    );
    assert!(
        fp[0] > fp[3] && fneg[3] > fneg[0],
        "no trade-off: {fp:?} {fneg:?}"
    );
    let _ = std::fs::remove_dir_all(&out);
}

/// README's `hydra-exp expand` examples print what the command prints.
#[test]
fn readme_expand_examples_are_true() {
    let readme = std::fs::read_to_string("README.md").expect("README.md");
    let mut checked = 0;
    for block in readme.split("```text\n").skip(1) {
        let block = block.split("```").next().unwrap_or_default();
        let Some(cmd) = block
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("$ hydra-exp expand "))
        else {
            continue;
        };
        // Words, with single quotes grouping as in the shell.
        let mut args = vec!["expand".to_string()];
        let mut word = String::new();
        let mut quoted = false;
        for c in cmd.chars() {
            match c {
                '\'' => quoted = !quoted,
                ' ' if !quoted => {
                    if !word.is_empty() {
                        args.push(std::mem::take(&mut word));
                    }
                }
                c => word.push(c),
            }
        }
        args.push(word);
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, out, err) = hydra(&a);
        assert_eq!(code, 0, "{cmd}: {err}");
        let shown: String = block.lines().skip(1).map(|l| format!("{l}\n")).collect();
        assert_eq!(
            out, shown,
            "README's output of `hydra-exp expand {cmd}` is stale"
        );
        checked += 1;
    }
    assert!(checked >= 2, "README's expand examples: {checked}");
}

/// Axes beyond scalars: MMO subsets and a fixed strength (dose-response); and a sweep split
/// into shards and merged equals the single run.
#[test]
fn mmo_subsets_and_strengths_are_axes_and_shards_merge() {
    let json = |sweeps: &[&str]| -> serde_json::Value {
        let mut a = vec![
            "expand",
            "experiments/smoke.yaml",
            "--json",
            "--set",
            "trials=1",
        ];
        for s in sweeps {
            a.extend(["--sweep", s]);
        }
        let (code, out, err) = hydra(&a);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str(&out).expect("json")
    };
    let runs = json(&["strength=0.75,1.5"]);
    let runs = runs.as_array().expect("a list");
    assert_eq!(runs.len(), 8);
    for r in runs {
        assert_eq!(r["sampled"]["strength"], r["sweep"]["strength"], "{r}");
    }
    let m = json(&["mmo.only=[red_weapon_range],[red_weapon_range,enemy_hp]"]);
    let m = m.as_array().expect("a list");
    assert_eq!(m.len(), 8);
    assert_eq!(m[0]["sweep"]["mmo.only"], "[red_weapon_range]");
    assert_eq!(m[4]["sweep"]["mmo.only"], "[red_weapon_range, enemy_hp]");
    assert_ne!(m[0]["id"], m[4]["id"]);
    assert!(m[0]["id"].is_string());

    let (one, s1, s2, merged) = (tmp("one"), tmp("s1"), tmp("s2"), tmp("merged"));
    let args = |out: &std::path::Path, shard: Option<&str>| -> Vec<String> {
        let mut v: Vec<String> = [
            "run",
            "experiments/smoke.yaml",
            "--quiet",
            "--set",
            "trials=1",
            "--sweep",
            "inconsistency.threshold=0.5,2",
            "--sweep",
            "strength=0.75,1.5",
            "--out",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        v.push(out.display().to_string());
        if let Some(s) = shard {
            v.extend(["--shard".into(), s.into()]);
        }
        v
    };
    for (out, shard) in [(&one, None), (&s1, Some("1/2")), (&s2, Some("2/2"))] {
        let a = args(out, shard);
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        let (code, o, e) = hydra(&a);
        assert_eq!(code, 0, "{o}\n{e}");
    }
    let (s1s, s2s, ms) = (
        s1.display().to_string(),
        s2.display().to_string(),
        merged.display().to_string(),
    );
    let (code, o, e) = hydra(&["merge", &s1s, &s2s, "--out", &ms]);
    assert_eq!(code, 0, "{o}\n{e}");
    for f in ["battles.parquet", "trials.parquet", "repairs.parquet"] {
        assert_eq!(
            std::fs::read(one.join(f)).expect("single"),
            std::fs::read(merged.join(f)).expect("merged"),
            "{f}"
        );
    }
    for d in [one, s1, s2, merged] {
        let _ = std::fs::remove_dir_all(d);
    }
}
