//! Running campaigns: trials in parallel, each finished run recorded at once (atomically) so
//! that `--resume` after a crash skips it; shards; merging shard outputs; assembling the
//! final Parquet files from the per-run records.
//!
//! Invariants: the final files depend only on the per-run records and the matrix order,
//! never on `--jobs`, on completion order, on sharding or on interruptions; every file is
//! written to a temporary name and renamed, so a kill leaves earlier results valid; results
//! of another experiment, or of a changed configuration, are never mixed in (the config
//! hash in run.json guards the directory). This module does not print: it reports progress
//! through a callback, and the CLI decides what a person sees.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::expand::Run;
use crate::config::sweep::column_of;
use crate::config::Experiment;
use crate::config::Sweep;
use crate::results::manifest::{read_manifest, AxisRecord, Manifest, ManifestError};
use crate::results::parquet::{self, ParquetError};
use crate::results::record::{BattleRow, Status, TimingRow};

/// Version of the results directory layout and run.json.
const RESULTS_SCHEMA_VERSION: u32 = 1;

/// What one campaign produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CampaignOutput {
    /// One row per battle, in battle order.
    pub battles: Vec<BattleRow>,
    /// Wall-clock measurements, one per battle.
    pub timings: Vec<TimingRow>,
}

/// A campaign that failed part-way: the battles it finished and why it stopped.
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignFailure {
    /// Battles finished before the failure (their rows are kept).
    pub partial: CampaignOutput,
    /// What went wrong.
    pub error: String,
}

/// Runs one campaign (one run of the matrix). Implemented by the agent stack.
pub trait CampaignExecutor: Sync {
    /// Runs `run`'s campaign: battles in order, the agent's model carried between them.
    fn run_campaign(&self, exp: &Experiment, run: &Run) -> Result<CampaignOutput, CampaignFailure>;
}

/// A domain plug-in's campaigns, as `hydra-exp run` drives them: the experiment's
/// run.json and one run's campaign. The battlefield's is [`super::battle::MilitaryCampaigns`],
/// CartPole's [`super::cartpole::CartPoleCampaigns`]; [`run_runs`] does the rest.
pub trait Campaigns: Sync {
    /// run.json of the experiment for `runs` (its expansion).
    fn manifest(&self, runs: &[Run]) -> Manifest;
    /// Runs one run's campaign: its battles (episodes) in order.
    fn run_campaign(&self, run: &Run) -> Result<CampaignOutput, CampaignFailure>;
    /// What one row of a campaign is called in progress lines, plural ("battles").
    fn unit(&self) -> &'static str {
        "battles"
    }
}

/// `--shard K/N`: this process runs the runs whose matrix index ≡ K−1 (mod N).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based shard number.
    pub k: usize,
    /// Number of shards.
    pub n: usize,
}

/// Why a `--shard` value is refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ShardError {
    /// Not of the form `K/N`.
    #[error("`{0}` is not K/N")]
    NotKOverN(String),
    /// K is not a number.
    #[error("`{0}` is not a shard number")]
    BadNumber(String),
    /// N is not a number.
    #[error("`{0}` is not a shard count")]
    BadCount(String),
    /// Not 1 ≤ K ≤ N.
    #[error("shard {k}/{n}: need 1 ≤ K ≤ N")]
    OutOfRange {
        /// The shard number.
        k: usize,
        /// The shard count.
        n: usize,
    },
}

impl Shard {
    /// Parses `K/N` with 1 ≤ K ≤ N.
    pub fn parse(s: &str) -> Result<Shard, ShardError> {
        let (k, n) = s
            .split_once('/')
            .ok_or_else(|| ShardError::NotKOverN(s.to_string()))?;
        let k: usize = k
            .trim()
            .parse()
            .map_err(|_| ShardError::BadNumber(k.to_string()))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| ShardError::BadCount(n.to_string()))?;
        if n == 0 || k == 0 || k > n {
            return Err(ShardError::OutOfRange { k, n });
        }
        Ok(Shard { k, n })
    }

    /// Whether the run at matrix index `i` belongs to this shard.
    pub fn owns(&self, i: usize) -> bool {
        i % self.n == self.k - 1
    }
}

/// Options of a run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Parallel trials.
    pub jobs: usize,
    /// Output directory.
    pub out: PathBuf,
    /// Only this shard.
    pub shard: Option<Shard>,
    /// Skip runs already recorded in `out`.
    pub resume: bool,
    /// Stop starting new runs after the first failure.
    pub fail_fast: bool,
}

/// Progress events, for the CLI's progress bar or log lines.
#[derive(Debug, Clone)]
pub enum RunEvent {
    /// Runs to do now (after resume and sharding), and runs skipped as already done.
    Started {
        /// Runs to run.
        todo: usize,
        /// Runs already done.
        skipped: usize,
    },
    /// A run finished.
    Finished {
        /// The run id.
        run_id: String,
        /// Battles it ran.
        battles: usize,
        /// Its error, if it failed.
        error: Option<String>,
    },
}

/// What a run did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunSummary {
    /// Runs executed now.
    pub ran: usize,
    /// Runs skipped (already recorded).
    pub skipped: usize,
    /// Runs that failed (now or before).
    pub failed: usize,
    /// Runs not started because of `--fail-fast`.
    pub not_started: usize,
}

/// Why a run or merge was refused or could not finish.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The output directory cannot be used.
    #[error("output directory {path}: {source}")]
    OutDir {
        /// The directory.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The directory holds another experiment's results.
    #[error(
        "{path} holds results of experiment `{found}`, not `{expected}`; choose another --out"
    )]
    OtherExperiment {
        /// The directory.
        path: String,
        /// The experiment found there.
        found: String,
        /// This experiment.
        expected: String,
    },
    /// The directory holds results of a different configuration of this experiment.
    #[error("{path} holds results of a different configuration of `{experiment}`; changed: {changed}. Use another --out, or restore the configuration to resume")]
    ConfigChanged {
        /// The directory.
        path: String,
        /// The experiment.
        experiment: String,
        /// The key paths whose values differ.
        changed: String,
    },
    /// Results exist and `--resume` was not given.
    #[error("{path} already holds results of this experiment; pass --resume to continue it, or choose another --out")]
    Exists {
        /// The directory.
        path: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A record file is corrupt.
    #[error("{path}: {problem}")]
    Corrupt {
        /// The file.
        path: String,
        /// What is wrong.
        problem: String,
    },
    /// Parquet I/O failed.
    #[error(transparent)]
    Parquet(#[from] ParquetError),
    /// run.json could not be read.
    #[error(transparent)]
    Manifest(#[from] ManifestError),
    /// Shards to merge do not add up to the whole matrix.
    #[error("cannot merge: {0}")]
    Merge(String),
}

impl RunError {
    /// Whether the error is the user's input (a bad `--out`, results of another experiment
    /// or configuration there) rather than a failure while running (I/O, disk full).
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self,
            RunError::OutDir { .. }
                | RunError::OtherExperiment { .. }
                | RunError::ConfigChanged { .. }
                | RunError::Exists { .. }
        )
    }
}

/// The per-run record file (`OUT/runs/<id>.json`), written when a run finishes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct RunRecord {
    /// Run id.
    pub run_id: String,
    /// Matrix index.
    pub index: usize,
    /// The error of a failed run.
    pub error: Option<String>,
    /// What it produced (the finished battles of a failed run, plus its failed row).
    pub output: CampaignOutput,
}

/// The canonical resolved configuration of an experiment, as stored in run.json.
fn resolved_config(exp: &Experiment) -> serde_json::Value {
    let mut file = exp.file.clone();
    // Names of the novelty files are spelling; their resolved content is below.
    file.novelties.clear();
    let mut v = serde_json::json!({
        "experiment": file,
        "novelties": exp.novelties,
        "domain": exp.domain,
        "mmos": exp.mmos,
    });
    // Paths are spelling (`experiments/x.yaml` or `/abs/experiments/x.yaml`, which clone):
    // the domain folder is named by its last component, the files of its manifest relative
    // to it, so the hash and run.json are the same however the experiment was named.
    let folder = Path::new(&exp.file.domain).to_path_buf();
    if let Some(m) = v.pointer_mut("/domain/manifest") {
        relativize(m, &folder);
    }
    if let Some(d) = v.pointer_mut("/experiment/domain") {
        if let Some(name) = folder.file_name() {
            *d = serde_json::Value::String(name.to_string_lossy().into_owned());
        }
    }
    v
}

/// Rewrites every string under `v` that is a path below `base` relative to it.
fn relativize(v: &mut serde_json::Value, base: &Path) {
    match v {
        serde_json::Value::String(s) => {
            if let Ok(rel) = Path::new(s.as_str()).strip_prefix(base) {
                *s = rel.display().to_string();
            }
        }
        serde_json::Value::Object(m) => m.values_mut().for_each(|x| relativize(x, base)),
        serde_json::Value::Array(a) => a.iter_mut().for_each(|x| relativize(x, base)),
        _ => {}
    }
}

fn hash_json(v: &serde_json::Value) -> String {
    crate::config::hex(&Sha256::digest(v.to_string().as_bytes()))
}

/// Key paths where two JSON values differ (at most `limit`).
fn json_diff(
    a: &serde_json::Value,
    b: &serde_json::Value,
    path: &str,
    out: &mut Vec<String>,
    limit: usize,
) {
    if out.len() >= limit || a == b {
        return;
    }
    match (a, b) {
        (serde_json::Value::Object(x), serde_json::Value::Object(y)) => {
            let keys: BTreeSet<&String> = x.keys().chain(y.keys()).collect();
            for k in keys {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                match (x.get(k), y.get(k)) {
                    (Some(u), Some(v)) => json_diff(u, v, &p, out, limit),
                    _ => out.push(p),
                }
            }
        }
        (serde_json::Value::Array(x), serde_json::Value::Array(y)) if x.len() == y.len() => {
            for (i, (u, v)) in x.iter().zip(y).enumerate() {
                json_diff(u, v, &format!("{path}[{i}]"), out, limit);
            }
        }
        _ => out.push(if path.is_empty() {
            "(everything)".into()
        } else {
            path.to_string()
        }),
    }
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> RunError + '_ {
    move |source| RunError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Writes bytes atomically ([`crate::atomic`]).
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), RunError> {
    crate::atomic::write_bytes(path, bytes).map_err(io_err(path))
}

fn runs_dir(out: &Path) -> PathBuf {
    out.join("runs")
}

fn record_path(out: &Path, id: &str) -> PathBuf {
    runs_dir(out).join(format!("{id}.json"))
}

/// Reads the record of run `id`, if present and intact.
fn read_record(out: &Path, id: &str) -> Result<Option<RunRecord>, RunError> {
    let p = record_path(out, id);
    let bytes = match std::fs::read(&p) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(io_err(&p)(e)),
    };
    let rec: RunRecord = serde_json::from_slice(&bytes).map_err(|e| RunError::Corrupt {
        path: p.display().to_string(),
        problem: e.to_string(),
    })?;
    if rec.run_id != id {
        return Err(RunError::Corrupt {
            path: p.display().to_string(),
            problem: format!("holds run {}", rec.run_id),
        });
    }
    Ok(Some(rec))
}

/// The manifest for `sweep` and its full run list. Its configuration is the sweep's base
/// with the axis keys, not their values: adding a value to an axis keeps the hash, so
/// `--resume` runs only the new points' runs.
pub fn manifest(sweep: &Sweep, runs: &[Run]) -> Manifest {
    let exp = &sweep.base;
    let mut config = resolved_config(exp);
    if !sweep.axes.is_empty() {
        if let Some(o) = config.as_object_mut() {
            let keys: Vec<&str> = sweep.axes.iter().map(|a| a.key.as_str()).collect();
            o.insert("sweep".into(), serde_json::json!(keys));
        }
    }
    let axes = sweep
        .axes
        .iter()
        .map(|a| AxisRecord {
            key: a.key.clone(),
            column: column_of(&a.key),
            kind: a.kind(),
            values: a.values().cloned().collect(),
        })
        .collect();
    manifest_of(&exp.file.name, exp.file.seed, config, runs, axes)
}

/// run.json of experiment `name` with its canonical configuration `config` (hashed), for
/// any domain plug-in.
pub fn manifest_of(
    name: &str,
    seed: u64,
    config: serde_json::Value,
    runs: &[Run],
    axes: Vec<AxisRecord>,
) -> Manifest {
    Manifest {
        schema_version: RESULTS_SCHEMA_VERSION,
        experiment: name.to_string(),
        config_hash: hash_json(&config),
        tool_version: env!("CARGO_PKG_VERSION").to_string(),
        git_revision: option_env!("HYDRA_EXP_GIT_REVISION").map(str::to_string),
        seed,
        runs: runs.iter().map(|r| r.id.0.clone()).collect(),
        config,
        axes,
    }
}

/// Checks that `out` may receive `m`'s results: creates it, refuses another experiment or a
/// changed configuration, and refuses existing results unless resuming.
fn prepare_out(out: &Path, m: &Manifest, resume: bool) -> Result<(), RunError> {
    let shown = out.display().to_string();
    std::fs::create_dir_all(runs_dir(out)).map_err(|source| RunError::OutDir {
        path: shown.clone(),
        source,
    })?;
    let probe = out.join(".write-test");
    std::fs::write(&probe, b"ok").map_err(|source| RunError::OutDir {
        path: shown.clone(),
        source,
    })?;
    let _ = std::fs::remove_file(&probe);
    if let Some(old) = read_manifest(out)? {
        if old.experiment != m.experiment {
            return Err(RunError::OtherExperiment {
                path: shown,
                found: old.experiment,
                expected: m.experiment.clone(),
            });
        }
        if old.config_hash != m.config_hash {
            let mut changed = Vec::new();
            json_diff(&old.config, &m.config, "", &mut changed, 10);
            return Err(RunError::ConfigChanged {
                path: shown,
                experiment: m.experiment.clone(),
                changed: changed.join(", "),
            });
        }
        if !resume {
            return Err(RunError::Exists { path: shown });
        }
    }
    let bytes = serde_json::to_vec_pretty(m).map_err(|e| RunError::Corrupt {
        path: shown.clone(),
        problem: e.to_string(),
    })?;
    write_atomic(&out.join("run.json"), &bytes)
}

fn failed_output(experiment: &str, run: &Run, f: CampaignFailure) -> (CampaignOutput, String) {
    let mut out = f.partial;
    let next = out.battles.last().map_or(0, |b| b.battle + 1);
    out.battles
        .push(failed_row(experiment, run, next, &f.error));
    (out, f.error)
}

/// A battles.parquet row for a battle that failed.
fn failed_row(experiment: &str, run: &Run, battle: u32, error: &str) -> BattleRow {
    BattleRow {
        status: Status::Failed,
        error: Some(error.to_string()),
        ..BattleRow::for_run(experiment, run, battle)
    }
}

/// Runs the (selected) runs of an experiment into `opts.out`, then assembles the final files
/// for the runs this process owns.
pub fn run_experiment(
    sweep: &Sweep,
    runs: &[Run],
    exec: &dyn CampaignExecutor,
    opts: &RunOptions,
    on_event: &(dyn Fn(RunEvent) + Sync),
) -> Result<RunSummary, RunError> {
    let campaign = |r: &Run| exec.run_campaign(&sweep.points[r.point].experiment, r);
    run_runs(&manifest(sweep, runs), runs, &campaign, opts, on_event)
}

/// One campaign of a run, whatever the domain plug-in: the rows of its battles (episodes),
/// or those it finished and why it stopped.
pub type Campaign<'a> = dyn Fn(&Run) -> Result<CampaignOutput, CampaignFailure> + Sync + 'a;

/// Runs the (selected) runs of manifest `m` into `opts.out` with `campaign`, then assembles
/// the final files for the runs this process owns: the plug-in-independent part of
/// [`run_experiment`] (records, resume, shards, jobs, failures kept as rows).
pub fn run_runs(
    m: &Manifest,
    runs: &[Run],
    campaign: &Campaign,
    opts: &RunOptions,
    on_event: &(dyn Fn(RunEvent) + Sync),
) -> Result<RunSummary, RunError> {
    prepare_out(&opts.out, m, opts.resume)?;
    let name = m.experiment.as_str();
    let mine: Vec<&Run> = runs
        .iter()
        .filter(|r| opts.shard.is_none_or(|s| s.owns(r.index)))
        .collect();
    let mut todo = Vec::new();
    let mut failed_before = 0;
    for r in &mine {
        match read_record(&opts.out, &r.id.0) {
            Ok(Some(rec)) => failed_before += usize::from(rec.error.is_some()),
            // A corrupt record (a torn write cannot happen, but a hand edit can) is redone.
            Ok(None) | Err(RunError::Corrupt { .. }) => todo.push(*r),
            Err(e) => return Err(e),
        }
    }
    let skipped = mine.len() - todo.len();
    on_event(RunEvent::Started {
        todo: todo.len(),
        skipped,
    });
    let stop = AtomicBool::new(false);
    let first_error: Mutex<Option<RunError>> = Mutex::new(None);
    let counts = Mutex::new((0usize, 0usize, 0usize)); // ran, failed, not started
    let work = |r: &Run| {
        if stop.load(Ordering::SeqCst) {
            if let Ok(mut c) = counts.lock() {
                c.2 += 1;
            }
            return;
        }
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| campaign(r)));
        let (output, error) = match result {
            Ok(Ok(o)) => (o, None),
            Ok(Err(f)) => {
                let (o, e) = failed_output(name, r, f);
                (o, Some(e))
            }
            Err(panic) => {
                let msg = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_else(|| "panic".into());
                let (o, e) = failed_output(
                    name,
                    r,
                    CampaignFailure {
                        partial: CampaignOutput {
                            battles: vec![],
                            timings: vec![],
                        },
                        error: format!("internal error: {msg}"),
                    },
                );
                (o, Some(e))
            }
        };
        let battles = output.battles.len();
        let rec = RunRecord {
            run_id: r.id.0.clone(),
            index: r.index,
            error: error.clone(),
            output,
        };
        let written = serde_json::to_vec(&rec)
            .map_err(|e| RunError::Corrupt {
                path: record_path(&opts.out, &r.id.0).display().to_string(),
                problem: e.to_string(),
            })
            .and_then(|b| write_atomic(&record_path(&opts.out, &r.id.0), &b));
        if let Err(e) = written {
            stop.store(true, Ordering::SeqCst);
            if let Ok(mut slot) = first_error.lock() {
                slot.get_or_insert(e);
            }
            return;
        }
        if let Ok(mut c) = counts.lock() {
            c.0 += 1;
            c.1 += usize::from(error.is_some());
        }
        if error.is_some() && opts.fail_fast {
            stop.store(true, Ordering::SeqCst);
        }
        on_event(RunEvent::Finished {
            run_id: r.id.0.clone(),
            battles,
            error,
        });
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs.max(1))
        .build()
        .map_err(|e| RunError::OutDir {
            path: opts.out.display().to_string(),
            source: std::io::Error::other(e.to_string()),
        })?;
    pool.install(|| {
        use rayon::prelude::*;
        todo.par_iter().with_max_len(1).for_each(|r| work(r));
    });
    if let Some(e) = first_error.into_inner().ok().flatten() {
        return Err(e);
    }
    let (ran, failed_now, not_started) = counts.into_inner().unwrap_or_default();
    if not_started == 0 {
        let ids: Vec<String> = mine.iter().map(|r| r.id.0.clone()).collect();
        assemble(&opts.out, &ids)?;
    }
    Ok(RunSummary {
        ran,
        skipped,
        failed: failed_before + failed_now,
        not_started,
    })
}

/// Writes battles.parquet and timings.parquet from the records of `ids`, in that order.
fn assemble(out: &Path, ids: &[String]) -> Result<(), RunError> {
    let mut battles = Vec::new();
    let mut timings = Vec::new();
    for id in ids {
        let rec = read_record(out, id)?.ok_or_else(|| {
            RunError::Merge(format!("run {id} has no record in {}", out.display()))
        })?;
        battles.extend(rec.output.battles);
        timings.extend(rec.output.timings);
    }
    let polars = |path: &Path, source| ParquetError::Polars {
        path: path.display().to_string(),
        source,
    };
    let bp = out.join("battles.parquet");
    let mut df = parquet::battles_frame(&battles).map_err(|e| polars(&bp, e))?;
    parquet::write_atomic(&bp, &mut df)?;
    for (name, frame) in [
        ("trials.parquet", parquet::trials_frame(&battles)),
        ("repairs.parquet", parquet::repairs_frame(&battles)),
    ] {
        let p = out.join(name);
        let mut df = frame.map_err(|e| polars(&p, e))?;
        parquet::write_atomic(&p, &mut df)?;
    }
    let tp = out.join("timings.parquet");
    let mut df = parquet::timings_frame(&timings).map_err(|e| polars(&tp, e))?;
    parquet::write_atomic(&tp, &mut df)?;
    Ok(())
}

/// Joins shard directories into `out`: their manifests must agree, and together they must
/// hold a record of every run of the matrix. The result equals a single-machine run.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<usize, RunError> {
    let mut manifests = Vec::new();
    for d in dirs {
        let m = read_manifest(d)?
            .ok_or_else(|| RunError::Merge(format!("{} has no run.json", d.display())))?;
        manifests.push(m);
    }
    let Some(first) = manifests.first().cloned() else {
        return Err(RunError::Merge("no directories given".into()));
    };
    for (d, m) in dirs.iter().zip(&manifests) {
        if m.config_hash != first.config_hash || m.experiment != first.experiment {
            return Err(RunError::Merge(format!(
                "{} holds a different experiment or configuration than {}",
                d.display(),
                dirs[0].display()
            )));
        }
    }
    prepare_out(out, &first, true)?;
    let mut found: BTreeMap<String, RunRecord> = BTreeMap::new();
    for d in dirs {
        for id in &first.runs {
            if found.contains_key(id) {
                continue;
            }
            if let Some(rec) = read_record(d, id)? {
                found.insert(id.clone(), rec);
            }
        }
    }
    let missing: Vec<&String> = first
        .runs
        .iter()
        .filter(|id| !found.contains_key(*id))
        .collect();
    if !missing.is_empty() {
        return Err(RunError::Merge(format!(
            "{} of {} runs have no record (first: {})",
            missing.len(),
            first.runs.len(),
            missing[0]
        )));
    }
    for (id, rec) in &found {
        let p = record_path(out, id);
        if !p.exists() {
            let bytes = serde_json::to_vec(rec).map_err(|e| RunError::Corrupt {
                path: p.display().to_string(),
                problem: e.to_string(),
            })?;
            write_atomic(&p, &bytes)?;
        }
    }
    assemble(out, &first.runs)?;
    Ok(first.runs.len())
}

/// The state of each run of `runs` in `out`: done, failed or new (for `expand --out`).
pub fn run_states(out: &Path, runs: &[Run]) -> Result<Vec<&'static str>, RunError> {
    runs.iter()
        .map(|r| {
            Ok(match read_record(out, &r.id.0) {
                Ok(Some(rec)) if rec.error.is_some() => "failed",
                Ok(Some(_)) => "done",
                Ok(None) | Err(RunError::Corrupt { .. }) => "new",
                Err(e) => return Err(e),
            })
        })
        .collect()
}
