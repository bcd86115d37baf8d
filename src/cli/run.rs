//! `hydra-exp run`: expand, run the campaigns in parallel, write the results directory.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::campaign::battle::StackExecutor;
use crate::campaign::expand::expand;
use crate::campaign::run::{run_experiment, RunEvent, RunOptions, Shard};
use crate::config::{self, diag};

/// Arguments of `run`.
pub(super) struct RunArgs<'a> {
    pub file: &'a Path,
    pub set: &'a [String],
    pub jobs: Option<usize>,
    pub out: Option<&'a Path>,
    pub shard: Option<&'a str>,
    pub resume: bool,
    pub fail_fast: bool,
    pub quiet: bool,
    pub keep_pddl: Option<&'a Path>,
}

pub(super) fn run(a: RunArgs, out: &mut dyn Write, err: &mut dyn Write) -> i32 {
    let exp = match config::load_experiment(a.file, a.set) {
        Ok(e) => e,
        Err(d) => {
            let _ = write!(err, "{}", diag::render_all(&d));
            return super::EXIT_BAD_INPUT;
        }
    };
    let runs = match expand(&exp) {
        Ok(r) => r,
        Err(e) => {
            let _ = writeln!(err, "error: {}: {e}", exp.display);
            return super::EXIT_BAD_INPUT;
        }
    };
    let shard = match a.shard.map(Shard::parse) {
        None => None,
        Some(Ok(s)) => Some(s),
        Some(Err(e)) => {
            let _ = writeln!(err, "error: --shard {e}");
            return super::EXIT_BAD_INPUT;
        }
    };
    let dir = a
        .out
        .map(Path::to_path_buf)
        .or_else(|| exp.file.output.dir.as_ref().map(PathBuf::from))
        .unwrap_or_else(|| PathBuf::from("results").join(&exp.file.name));
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if let Some(d) = a.keep_pddl {
        if let Err(e) = std::fs::create_dir_all(d) {
            let _ = writeln!(err, "error: --keep-pddl {}: {e}", d.display());
            return super::EXIT_BAD_INPUT;
        }
    }
    let executor = match StackExecutor::new(&exp) {
        Ok(x) => x.keep_pddl(a.keep_pddl.map(Path::to_path_buf)),
        Err(e) => {
            let _ = writeln!(err, "error: {e}");
            return super::EXIT_BAD_INPUT;
        }
    };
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
    let log = Mutex::new(Vec::<String>::new());
    let started = std::time::Instant::now();
    let battles_done = Mutex::new(0usize);
    let on_event = |e: RunEvent| match e {
        RunEvent::Started { todo, skipped } => {
            if let Some(b) = &bar {
                b.set_length(todo as u64);
            }
            if let Ok(mut l) = log.lock() {
                l.push(format!("{todo} runs to do, {skipped} already done"));
            }
        }
        RunEvent::Finished {
            run_id,
            battles,
            error,
        } => {
            let total = battles_done.lock().map(|mut n| {
                *n += battles;
                *n
            });
            let rate = total.unwrap_or(0) as f64 / started.elapsed().as_secs_f64().max(1e-9);
            if let Some(b) = &bar {
                b.inc(1);
                b.set_message(format!("{rate:.0} battles/s"));
                if let Some(e) = &error {
                    b.println(format!("run {run_id} failed: {e}"));
                }
            } else if let Ok(mut l) = log.lock() {
                match &error {
                    Some(e) => l.push(format!("run {run_id} failed: {e}")),
                    None => l.push(format!(
                        "run {run_id} done ({battles} battles, {rate:.0} battles/s)"
                    )),
                }
            }
        }
    };
    // Plain log lines go out as they come when there is no progress bar.
    let result = std::thread::scope(|_| run_experiment(&exp, &runs, &executor, &opts, &on_event));
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    if !a.quiet {
        if let Ok(l) = log.lock() {
            for line in l.iter() {
                let _ = writeln!(err, "{line}");
            }
        }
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
                if let Err(e) = crate::report::markdown::write_report(&dir, &exp.file.name) {
                    let _ = writeln!(err, "error: report: {e}");
                    return super::EXIT_FAILED;
                }
                let _ = writeln!(out, "report: {}", dir.join("report.md").display());
            }
            if s.failed > 0 || s.not_started > 0 {
                super::EXIT_FAILED
            } else {
                super::EXIT_OK
            }
        }
        Err(e) => {
            let _ = writeln!(err, "error: {e}");
            super::EXIT_BAD_INPUT
        }
    }
}
