//! `hydra-exp run`: expand, run the campaigns in parallel, write the results directory.

use super::exit;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::campaign::battle::{MilitaryCampaigns, StackExecutor};
use crate::campaign::cartpole;
use crate::campaign::expand::{expand, Run};
use crate::campaign::run::{run_runs, Campaigns, RunEvent, RunOptions, Shard};
use crate::config::{self, diag, AnyExperiment};

/// Arguments of `run`.
pub(super) struct RunArgs<'a> {
    pub file: &'a Path,
    pub set: &'a [String],
    pub sweep: &'a [String],
    pub jobs: Option<usize>,
    pub out: Option<&'a Path>,
    pub shard: Option<&'a str>,
    pub resume: bool,
    pub fail_fast: bool,
    pub quiet: bool,
    pub keep_pddl: Option<&'a Path>,
}

pub(super) fn run(a: RunArgs, out: &mut dyn Write, err: &mut dyn Write) -> i32 {
    let loaded = match config::load_any_experiment(a.file, a.set, a.sweep) {
        Ok(s) => s,
        Err(d) => {
            let _ = write!(err, "{}", diag::render_all(&d));
            return exit::BAD_INPUT;
        }
    };
    let runs = match &loaded {
        AnyExperiment::Military(sweep) => expand(sweep),
        AnyExperiment::Cartpole(c) => cartpole::expand(c),
    };
    let runs = match runs {
        Ok(r) => r,
        Err(e) => {
            let _ = writeln!(err, "error: {}: {e}", loaded.display());
            return exit::BAD_INPUT;
        }
    };
    let file = loaded.file();
    let shard = match a.shard.map(Shard::parse) {
        None => None,
        Some(Ok(s)) => Some(s),
        Some(Err(e)) => {
            let _ = writeln!(err, "error: --shard {e}");
            return exit::BAD_INPUT;
        }
    };
    let dir = a
        .out
        .map(Path::to_path_buf)
        .or_else(|| file.output.dir.as_ref().map(PathBuf::from))
        .unwrap_or_else(|| PathBuf::from("results").join(&file.name));
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if let Some(d) = a.keep_pddl {
        if let Err(e) = std::fs::create_dir_all(d) {
            let _ = writeln!(err, "error: --keep-pddl {}: {e}", d.display());
            return exit::BAD_INPUT;
        }
    }
    // The plug-in's campaigns: one run's campaign, and the run.json they write.
    let plugin: Box<dyn Campaigns> = match &loaded {
        AnyExperiment::Military(sweep) => match StackExecutor::for_sweep(sweep) {
            Ok(x) => Box::new(MilitaryCampaigns {
                sweep,
                executor: x.keep_pddl(a.keep_pddl.map(Path::to_path_buf)),
            }),
            Err(e) => {
                let _ = writeln!(err, "error: {e}");
                return exit::BAD_INPUT;
            }
        },
        AnyExperiment::Cartpole(c) => match cartpole::CartPoleCampaigns::new(c) {
            Ok(x) => Box::new(x),
            Err(e) => {
                let _ = writeln!(err, "error: {e}");
                return exit::BAD_INPUT;
            }
        },
    };
    let manifest = plugin.manifest(&runs);
    let campaign = |r: &Run| plugin.run_campaign(r);
    let opts = RunOptions {
        jobs,
        out: dir.clone(),
        shard,
        resume: a.resume,
        fail_fast: a.fail_fast,
    };
    let bar = (!a.quiet && std::io::stdout().is_terminal()).then(|| {
        let b = indicatif::ProgressBar::new(0);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} runs  {msg}  eta {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    // Log lines (plain mode) and failures go to `err` as they happen: the workers send
    // them over a channel that this thread drains while the campaign runs.
    let (tx, rx) = std::sync::mpsc::channel::<String>();
    let plain = bar.is_none() && !a.quiet;
    let unit = plugin.unit();
    let result = std::thread::scope(|scope| {
        let (manifest, runs, campaign, opts, bar) =
            (&manifest, &runs, &campaign, &opts, bar.as_ref());
        let worker = scope.spawn(move || {
            // The handler owns the only sender: the drain below ends when it is dropped.
            let on_event = event_handler(tx, bar, plain, unit);
            run_runs(manifest, runs, campaign, opts, &on_event)
        });
        for line in rx.iter() {
            let _ = writeln!(err, "{line}");
        }
        worker.join()
    });
    let result = match result {
        Ok(r) => r,
        Err(_) => {
            let _ = writeln!(err, "error: internal error: the campaign runner panicked");
            return exit::FAILED;
        }
    };
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    match result {
        Ok(s) => {
            let _ = writeln!(
                out,
                "{} runs run, {} skipped, {} failed{} -> {}",
                s.ran,
                s.skipped,
                s.failed,
                if s.not_started > 0 {
                    format!(", {} not started (--fail-fast)", s.not_started)
                } else {
                    String::new()
                },
                dir.display()
            );
            if s.not_started == 0 && opts.shard.is_none() {
                if let Err(e) = crate::report::markdown::write_report(&dir, &file.name, None) {
                    let _ = writeln!(err, "error: report: {e}");
                    return exit::FAILED;
                }
                let _ = writeln!(out, "report: {}", dir.join("report.md").display());
            }
            if s.failed > 0 || s.not_started > 0 {
                exit::FAILED
            } else {
                exit::OK
            }
        }
        Err(e) if e.is_bad_input() => {
            let _ = writeln!(err, "error: {e}");
            exit::BAD_INPUT
        }
        Err(e) => {
            let _ = writeln!(
                err,
                "error: {e}\nthe runs finished before this error are kept in {}; fix the cause and rerun with --resume",
                dir.display()
            );
            exit::FAILED
        }
    }
}

/// The progress handler: drives the bar, or sends plain log lines counting `unit` (the
/// plug-in's rows); failures always reach `tx` (through the bar's own printing when there
/// is one).
fn event_handler<'a>(
    tx: std::sync::mpsc::Sender<String>,
    bar: Option<&'a indicatif::ProgressBar>,
    plain: bool,
    unit: &'static str,
) -> impl Fn(RunEvent) + Sync + 'a {
    let started = std::time::Instant::now();
    // (battles or episodes done, runs done, runs to do)
    let progress = Mutex::new((0usize, 0usize, 0usize));
    let tx = Mutex::new(tx);
    let send = move |line: String| {
        if let Ok(t) = tx.lock() {
            let _ = t.send(line);
        }
    };
    move |e: RunEvent| match e {
        RunEvent::Started { todo, skipped } => {
            if let Some(b) = bar {
                b.set_length(todo as u64);
            }
            if let Ok(mut p) = progress.lock() {
                p.2 = todo;
            }
            if plain {
                send(format!("{todo} runs to do, {skipped} already done"));
            }
        }
        RunEvent::Finished {
            run_id,
            battles,
            error,
        } => {
            let (total, done, todo) = progress.lock().map_or((0, 0, 0), |mut p| {
                p.0 += battles;
                p.1 += 1;
                *p
            });
            let rate = total as f64 / started.elapsed().as_secs_f64().max(1e-9);
            match (bar, &error) {
                (Some(b), _) => {
                    b.inc(1);
                    b.set_message(format!("{rate:.0} {unit}/s"));
                    if let Some(e) = &error {
                        b.println(format!("run {run_id} failed: {e}"));
                    }
                }
                // A failure is printed even with --quiet.
                (None, Some(e)) => send(format!("run {run_id} failed: {e}")),
                (None, None) if plain => send(format!(
                    "run {run_id} done ({done}/{todo} runs, {battles} {unit}, {rate:.0} {unit}/s)"
                )),
                (None, None) => {}
            }
        }
    }
}
