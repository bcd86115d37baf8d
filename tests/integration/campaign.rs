//! The campaign runner's bookkeeping: --jobs, sharding + merge and resuming give
//! byte-identical files; other experiments and changed configurations are refused.
//! The executor here is a deterministic stand-in for the agent (a pure function of the
//! run), so these tests exercise the runner alone; they say nothing of the agent.

use std::path::{Path, PathBuf};

use hydra_exp::campaign::expand::{expand, Run};
use hydra_exp::campaign::run::{
    merge, run_experiment, run_states, CampaignExecutor, CampaignFailure, CampaignOutput, RunError,
    RunOptions, Shard,
};
use hydra_exp::config::Sweep;
use hydra_exp::config::{self, Experiment};
use hydra_exp::results::record::{BattleRow, Status, TimingRow};

/// Flags novelty at t_N, fails the run whose trial is 3 when asked to.
struct Stand {
    fail_trial: Option<u32>,
}

impl CampaignExecutor for Stand {
    fn run_campaign(&self, exp: &Experiment, run: &Run) -> Result<CampaignOutput, CampaignFailure> {
        let t_n = run.sampled.as_ref().map(|s| s.t_n);
        let mut out = CampaignOutput {
            battles: vec![],
            timings: vec![],
        };
        for b in 0..exp.file.battles {
            if self.fail_trial == Some(run.trial) && b == 4 {
                return Err(CampaignFailure {
                    partial: out,
                    error: "stand-in failure".into(),
                });
            }
            let active = t_n.is_some_and(|t| b >= t);
            out.battles.push(BattleRow {
                detected: Some(b) == t_n,
                inconsistency: Some(if Some(b) == t_n { 20.0 } else { 0.0 }),
                repaired: Some(b) == t_n,
                repair_mmos: (Some(b) == t_n).then(|| "red_weapon_range SAM +1".into()),
                repair_candidates: 3,
                target_destroyed: true,
                aircraft_survived: !active || run.trial_seed % 2 == 0,
                plan_length: 31,
                nodes_expanded: run.trial_seed % 1000,
                ..BattleRow::for_run(&exp.file.name, run, b)
            });
            out.timings.push(TimingRow {
                run_id: run.id.0.clone(),
                battle: b,
                planning_s: 0.0,
                repair_s: 0.0,
                simulation_s: 0.0,
                judging_s: 0.0,
                battle_s: 0.0,
            });
        }
        Ok(out)
    }
}

fn smoke(set: &[&str]) -> (Sweep, Vec<Run>) {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    let exp = Sweep::single(
        config::load_experiment(Path::new("experiments/smoke.yaml"), &set).expect("smoke loads"),
    );
    let runs = expand(&exp).expect("expands");
    (exp, runs)
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hydra-exp-campaign-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn opts(out: &Path, jobs: usize, shard: Option<Shard>, resume: bool) -> RunOptions {
    RunOptions {
        jobs,
        out: out.to_path_buf(),
        shard,
        resume,
        fail_fast: false,
    }
}

fn files(out: &Path) -> (Vec<u8>, Vec<u8>) {
    let r = |f: &str| {
        std::fs::read(out.join(f)).unwrap_or_else(|e| panic!("{}: {e}", out.join(f).display()))
    };
    (r("battles.parquet"), r("timings.parquet"))
}

#[test]
fn jobs_shards_and_resume_give_identical_files() {
    let (exp, runs) = smoke(&["trials=4"]);
    let exec = Stand { fail_trial: None };
    let quiet = |_| {};
    let a = tmp("jobs1");
    run_experiment(&exp, &runs, &exec, &opts(&a, 1, None, false), &quiet).expect("jobs 1");
    let b = tmp("jobs2");
    run_experiment(&exp, &runs, &exec, &opts(&b, 2, None, false), &quiet).expect("jobs 2");
    assert_eq!(files(&a), files(&b), "--jobs changed the results");

    let shards: Vec<PathBuf> = (1..=3).map(|k| tmp(&format!("shard{k}"))).collect();
    for (k, d) in shards.iter().enumerate() {
        let s = Shard::parse(&format!("{}/3", k + 1)).expect("shard");
        run_experiment(&exp, &runs, &exec, &opts(d, 2, Some(s), false), &quiet).expect("shard run");
    }
    let merged = tmp("merged");
    assert_eq!(merge(&shards, &merged).expect("merge"), runs.len());
    assert_eq!(
        files(&a),
        files(&merged),
        "merged shards differ from a single run"
    );
    assert!(matches!(
        merge(&shards[..2], &tmp("partial-merge")),
        Err(RunError::Merge(_))
    ));

    // An interrupted run: final files never written, some records missing.
    let c = tmp("resume");
    run_experiment(&exp, &runs, &exec, &opts(&c, 2, None, false), &quiet).expect("first pass");
    std::fs::remove_file(c.join("battles.parquet")).expect("rm");
    for r in runs.iter().step_by(3) {
        std::fs::remove_file(c.join("runs").join(format!("{}.json", r.id))).expect("rm record");
    }
    let states = run_states(&c, &runs).expect("states");
    assert_eq!(
        states.iter().filter(|s| **s == "new").count(),
        runs.iter().step_by(3).count()
    );
    assert!(matches!(
        run_experiment(&exp, &runs, &exec, &opts(&c, 2, None, false), &quiet),
        Err(RunError::Exists { .. })
    ));
    let summary =
        run_experiment(&exp, &runs, &exec, &opts(&c, 2, None, true), &quiet).expect("resume");
    assert_eq!(summary.skipped + summary.ran, runs.len());
    assert_eq!(summary.ran, runs.iter().step_by(3).count());
    assert_eq!(files(&a), files(&c), "resumed results differ");
    for d in [a, b, c, merged].iter().chain(&shards) {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn changed_config_and_other_experiments_are_refused_and_results_kept() {
    let (exp, runs) = smoke(&[]);
    let exec = Stand { fail_trial: None };
    let quiet = |_| {};
    let d = tmp("guard");
    run_experiment(&exp, &runs, &exec, &opts(&d, 1, None, false), &quiet).expect("first");
    let before = files(&d);
    let (exp2, runs2) = smoke(&["inconsistency.threshold=0.7"]);
    match run_experiment(&exp2, &runs2, &exec, &opts(&d, 1, None, true), &quiet) {
        Err(RunError::ConfigChanged { changed, .. }) => {
            assert!(changed.contains("inconsistency.threshold"), "{changed}")
        }
        other => panic!("expected ConfigChanged, got {other:?}"),
    }
    let (exp3, runs3) = smoke(&["name=other"]);
    assert!(matches!(
        run_experiment(&exp3, &runs3, &exec, &opts(&d, 1, None, true), &quiet),
        Err(RunError::OtherExperiment { .. })
    ));
    assert_eq!(before, files(&d), "a refused run touched earlier results");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_failed_trial_is_recorded_and_the_campaign_goes_on() {
    let (exp, runs) = smoke(&["trials=4"]);
    let d = tmp("failed");
    let summary = run_experiment(
        &exp,
        &runs,
        &Stand {
            fail_trial: Some(3),
        },
        &opts(&d, 2, None, false),
        &|_| {},
    )
    .expect("run");
    let failing = runs.iter().filter(|r| r.trial == 3).count();
    assert_eq!(summary.failed, failing);
    assert_eq!(summary.ran, runs.len());
    let df = hydra_exp::results::parquet::read(&d.join("battles.parquet")).expect("read");
    let rows = hydra_exp::results::parquet::battles_from_frame(&df, "battles").expect("rows");
    let failed: Vec<&BattleRow> = rows.iter().filter(|r| r.status == Status::Failed).collect();
    assert_eq!(failed.len(), failing);
    assert!(failed
        .iter()
        .all(|r| r.battle == 4 && r.error.as_deref() == Some("stand-in failure")));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn an_unwritable_out_is_a_clear_error() {
    let (exp, runs) = smoke(&[]);
    let r = run_experiment(
        &exp,
        &runs,
        &Stand { fail_trial: None },
        &opts(Path::new("/proc/hydra-exp-cannot-write"), 1, None, false),
        &|_| {},
    );
    assert!(matches!(r, Err(RunError::OutDir { .. })), "{r:?}");
}

/// run.json and the config hash do not depend on how the experiment file was named
/// (relative, absolute, with `..`): a shard submitted by absolute path merges with, and
/// resumes, a run started by relative path.
#[test]
fn the_config_hash_ignores_path_spelling() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let spellings = [
        PathBuf::from("experiments/smoke.yaml"),
        root.join("experiments/smoke.yaml"),
        root.join("domains/../experiments/smoke.yaml"),
    ];
    let manifests: Vec<String> = spellings
        .iter()
        .map(|p| {
            let exp = Sweep::single(config::load_experiment(p, &[]).expect("smoke loads"));
            let runs = expand(&exp).expect("expands");
            serde_json::to_string(&hydra_exp::campaign::run::manifest(&exp, &runs)).expect("json")
        })
        .collect();
    assert_eq!(manifests[0], manifests[1]);
    assert_eq!(manifests[0], manifests[2]);
    assert!(
        manifests[0].contains(r#""domain":"military""#),
        "{}",
        &manifests[0][..400]
    );
}
