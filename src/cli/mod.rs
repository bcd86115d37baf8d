//! The command line: argument parsing (clap) and the subcommands' thin drivers.
//!
//! Invariant: this is the only module that prints or chooses exit codes. Exit codes:
//! 0 success, 1 a run failed, 2 bad input (configuration, arguments).

mod claims;
mod exit;
mod expand;
mod plan;
mod run;
mod sim;
mod validate;

use std::io::Write;
use std::path::PathBuf;

use clap::{Parser, Subcommand};

#[derive(Parser, Debug)]
#[command(
    name = "hydra-exp",
    version,
    about = "Declarative experiment pipeline for HYDRA: novelty-accommodating multi-agent PDDL+ planning",
    long_about = "Declarative experiment pipeline for HYDRA (novelty-accommodating multi-agent PDDL+ planning).\n\nYAML files declare the domain, the MMO sets, the novelty distributions and the campaign matrix; hydra-exp expands them into runs across the medium- and high-fidelity simulators, runs the detect-plan-execute-repair stack and writes Parquet results and Markdown reports.",
    after_help = "Examples:\n  hydra-exp validate experiments/paper.yaml\n  hydra-exp expand experiments/smoke.yaml\n  hydra-exp run experiments/smoke.yaml\n  hydra-exp sim domains/military --route domains/military/routes/nominal.yaml"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Expand, run and report an experiment (Parquet results + Markdown report).
    #[command(
        after_help = "Example:\n  hydra-exp run experiments/smoke.yaml --jobs 2 --set trials=5"
    )]
    Run {
        /// The experiment file.
        file: PathBuf,
        /// Override a key, Hydra-style: --set trials=5 --set 'fidelities=[medium]'.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Sweep a key over values, Hydra multirun-style: --sweep inconsistency.threshold=0.5,1,2
        /// (adds an axis, or replaces the file's `sweep:` axis of that key).
        #[arg(long = "sweep", value_name = "KEY=A,B,...")]
        sweep: Vec<String>,
        /// Parallel trials (default: the number of cores).
        #[arg(long)]
        jobs: Option<usize>,
        /// Output directory (default: the experiment's output.dir).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Run only shard K of N (K in 1..=N).
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
        /// Skip runs already finished in the output directory.
        #[arg(long)]
        resume: bool,
        /// Stop at the first failed trial.
        #[arg(long)]
        fail_fast: bool,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// Write every generated PDDL+ problem here (replay with `hydra-exp plan`).
        #[arg(long, value_name = "DIR")]
        keep_pddl: Option<PathBuf>,
    },
    /// Check experiment, domain, novelty and preset files; report every error with file:line.
    #[command(
        after_help = "Examples:\n  hydra-exp validate experiments/paper.yaml\n  hydra-exp validate novelties/*.yaml domains/military\n  hydra-exp validate experiments/smoke.yaml --set trials=0"
    )]
    Validate {
        /// Files (or domain folders) to check.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Overrides applied to experiment files, as for `run`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Sweeps applied to experiment files, as for `run` (every point is checked).
        #[arg(long = "sweep", value_name = "KEY=A,B,...")]
        sweep: Vec<String>,
    },
    /// List the runs an experiment's matrix expands to (sweep point × fidelity × novelty ×
    /// agent × trial).
    #[command(
        after_help = "Examples:\n  hydra-exp expand experiments/paper.yaml\n  hydra-exp expand experiments/paper.yaml --count\n  hydra-exp expand experiments/smoke.yaml --json --set trials=3"
    )]
    Expand {
        /// The experiment file.
        file: PathBuf,
        /// Overrides, as for `run`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Sweeps, as for `run`.
        #[arg(long = "sweep", value_name = "KEY=A,B,...")]
        sweep: Vec<String>,
        /// Print JSON (one array of runs) instead of a table.
        #[arg(long, conflicts_with = "count")]
        json: bool,
        /// Print only the number of runs.
        #[arg(long)]
        count: bool,
        /// Mark each run done, failed or new in this results directory (what --resume would do).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Write report.md (tables and plots) from a results directory.
    #[command(after_help = "Example:\n  hydra-exp report results/paper")]
    Report {
        /// The results directory written by `run`.
        dir: PathBuf,
        /// A results directory of the same experiment run with the novelty strengths'
        /// original bounds (experiments/paper-sensitivity.yaml), reported beside the main
        /// tables.
        #[arg(long, value_name = "DIR")]
        sensitivity: Option<PathBuf>,
    },
    /// Judge the paper's qualitative claims on a results directory; exit 1 unless each holds.
    #[command(
        after_help = "Claims are judged on 95 % intervals (docs/metrics.md): holds, contradicted or inconclusive; only holds passes. A claim listed in --known (a YAML map: claim id → why it does not hold) must still not hold; every claim must be evaluated. With --differences FILE, every cell of the paper's tables that is far from ours (or not compared) must have its id in FILE, in backticks.\n\nExample:\n  hydra-exp claims results/paper --known reports/paper/claims-known.yaml --differences reports/paper/DIFFERENCES.md"
    )]
    Claims {
        /// The results directory written by `run`.
        dir: PathBuf,
        /// Claims known not to hold, with the reason (YAML map).
        #[arg(long, value_name = "FILE")]
        known: Option<PathBuf>,
        /// A text (DIFFERENCES.md) that must name every far paper cell by its id.
        #[arg(long, value_name = "FILE")]
        differences: Option<PathBuf>,
    },
    /// Plan with the PDDL+ planner, or validate a plan (--validate).
    #[command(
        after_help = "Examples:\n  hydra-exp plan domain.pddl problem.pddl --search gbfs --heuristic hadd --delta 0.5\n  hydra-exp plan --validate plan.txt domain.pddl problem.pddl --delta 1"
    )]
    Plan {
        /// The PDDL+ domain file.
        domain: PathBuf,
        /// The PDDL+ problem file.
        problem: PathBuf,
        /// Validate this timed plan instead of planning.
        #[arg(long, value_name = "PLAN")]
        validate: Option<PathBuf>,
        /// Time step Δt.
        #[arg(long, default_value_t = 1.0)]
        delta: f64,
        /// Search algorithm: bfs, dfs, gbfs, astar, wastar (w = 2) or wastar:W. Without
        /// it (and without --heuristic) the default portfolio runs: GBFS/hadd, then
        /// wastar/hadd, then GBFS/hmax, each within an expansion budget (docs/planner.md).
        #[arg(long)]
        search: Option<String>,
        /// Heuristic: blind, goal_count, hadd, hmax, or domain (the military domain's own, as
        /// the agent plans); default hadd (with --heuristic alone the search is wastar).
        #[arg(long)]
        heuristic: Option<String>,
        /// Wall-clock limit in seconds.
        #[arg(long, default_value_t = 60.0)]
        timeout: f64,
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Most state expansions.
        #[arg(long)]
        node_limit: Option<u64>,
        /// Most memory (MiB) the search may use for stored states (default 2048).
        #[arg(long)]
        memory_mb: Option<u64>,
        /// Latest time a plan may reach (plan-time horizon).
        #[arg(long)]
        horizon: Option<f64>,
        /// Threads generating successors (BFS only; the plan and every count are the same
        /// for any number, only the time changes); 1 to 256.
        #[arg(long, default_value_t = 1)]
        threads: usize,
        /// Generate commuting successors too (BFS prunes them by default: same states in
        /// the same order, fewer duplicates; see docs/planner.md, "Commuting actions").
        #[arg(long)]
        keep_commuting: bool,
        /// Standard PDDL+ only: every dialect construct (docs/pddl.md, "Dialects"), missing
        /// requirement and domain-name mismatch is an error (exit 2) instead of a warning.
        #[arg(long)]
        strict: bool,
    },
    /// Fly one battle along a scripted route; write its trajectory (JSON lines) and an SVG map.
    #[command(
        after_help = "Files written to --out DIR: trajectory.jsonl (one header line, per step a state line per aircraft and its event lines, one outcome line; see docs/simulation.md) and map.svg.\n\nExamples:\n  hydra-exp sim domains/military --route domains/military/routes/nominal.yaml\n  hydra-exp sim domains/military/scenario.yaml --route domains/military/routes/p3.yaml --novelty novelties/sam_range.yaml --fidelity high --seed 7 --out sim-out"
    )]
    Sim {
        /// A domain folder (its scenario) or a scenario file inside a domain folder.
        scenario: PathBuf,
        /// The route file: moves, target, shooter, shots, relay.
        #[arg(long, value_name = "ROUTE.yaml")]
        route: PathBuf,
        /// A novelty file (novelties/*.yaml); it acts in this battle, placed for (seed, trial).
        #[arg(long, value_name = "FILE")]
        novelty: Option<PathBuf>,
        /// Fix the novelty's strength instead of drawing it.
        #[arg(long, value_name = "X")]
        strength: Option<f64>,
        /// Simulator preset.
        #[arg(long, default_value = "medium", value_parser = ["medium", "high"])]
        fidelity: String,
        /// Campaign seed of the battle key.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Trial of the battle key (also places the novelty).
        #[arg(long, default_value_t = 0)]
        trial: u32,
        /// Battle of the battle key.
        #[arg(long, default_value_t = 0)]
        battle: u32,
        /// Keep a state row every N steps besides event steps (default: MF 1 tick, HF 10 steps = 1 s).
        #[arg(long, value_name = "N")]
        every: Option<u64>,
        /// Output directory.
        #[arg(long, default_value = "sim-out")]
        out: PathBuf,
    },
    /// Join shard outputs into one result set equal to a single-machine run.
    #[command(
        after_help = "Example:\n  hydra-exp merge results/shard-1 results/shard-2 results/shard-3 --out results/paper"
    )]
    Merge {
        /// Shard output directories.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Merged output directory (required).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// Runs the command line with `args` (including the program name), writing to `out` and
/// `err`; returns the exit code.
pub fn run(args: &[String], out: &mut dyn Write, err: &mut dyn Write) -> i32 {
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() {
                exit::BAD_INPUT
            } else {
                exit::OK
            };
            let text = e.render().to_string();
            let _ = if e.use_stderr() {
                write!(err, "{text}")
            } else {
                write!(out, "{text}")
            };
            return code;
        }
    };
    match cli.command {
        Command::Validate { files, set, sweep } => {
            validate::validate(&files, &set, &sweep, out, err)
        }
        Command::Expand {
            file,
            set,
            sweep,
            json,
            count,
            out: results,
        } => expand::expand(
            expand::ExpandArgs {
                file: &file,
                set: &set,
                sweep: &sweep,
                json,
                count,
                results: results.as_deref(),
            },
            out,
            err,
        ),
        Command::Run {
            file,
            set,
            sweep,
            jobs,
            out: dir,
            shard,
            resume,
            fail_fast,
            quiet,
            keep_pddl,
        } => run::run(
            run::RunArgs {
                file: &file,
                set: &set,
                sweep: &sweep,
                jobs,
                out: dir.as_deref(),
                shard: shard.as_deref(),
                resume,
                fail_fast,
                quiet,
                keep_pddl: keep_pddl.as_deref(),
            },
            out,
            err,
        ),
        Command::Claims {
            dir,
            known,
            differences,
        } => claims::claims(&dir, known.as_deref(), differences.as_deref(), out, err),
        Command::Report { dir, sensitivity } => {
            // The title is the experiment's name from run.json, when there is one.
            let title = crate::results::manifest::read_manifest(&dir)
                .ok()
                .flatten()
                .map_or_else(|| "hydra-exp report".to_string(), |m| m.experiment);
            match crate::report::markdown::write_report(&dir, &title, sensitivity.as_deref()) {
                Ok(()) => {
                    let _ = writeln!(out, "wrote {}", dir.join("report.md").display());
                    exit::OK
                }
                Err(e) => {
                    let _ = writeln!(err, "error: {e}");
                    exit::BAD_INPUT
                }
            }
        }
        Command::Plan {
            domain,
            problem,
            validate,
            delta,
            search,
            heuristic,
            timeout,
            json,
            node_limit,
            memory_mb,
            horizon,
            threads,
            keep_commuting,
            strict,
        } => plan::plan(
            &plan::PlanArgs {
                domain: &domain,
                problem: &problem,
                validate: validate.as_ref(),
                delta,
                search: search.as_deref(),
                heuristic: heuristic.as_deref(),
                timeout,
                json,
                node_limit,
                memory_mb,
                horizon,
                threads,
                keep_commuting,
                strict,
            },
            out,
            err,
        ),
        Command::Sim {
            scenario,
            route,
            novelty,
            strength,
            fidelity,
            seed,
            trial,
            battle,
            every,
            out: dir,
        } => sim::sim(
            &sim::SimArgs {
                scenario: &scenario,
                route: &route,
                novelty: novelty.as_deref(),
                strength,
                high: fidelity == "high",
                seed,
                trial,
                battle,
                every,
                out: &dir,
            },
            out,
            err,
        ),
        Command::Merge { dirs, out: dir } => merge(&dirs, dir.as_deref(), out, err),
    }
}

fn merge(
    dirs: &[PathBuf],
    dir: Option<&std::path::Path>,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> i32 {
    let Some(dest) = dir else {
        let _ = writeln!(err, "error: merge needs --out DIR for the merged results");
        return exit::BAD_INPUT;
    };
    match crate::campaign::run::merge(dirs, dest) {
        Ok(n) => {
            let _ = writeln!(
                out,
                "merged {n} runs from {} directories into {}",
                dirs.len(),
                dest.display()
            );
            exit::OK
        }
        Err(e) => {
            let _ = writeln!(err, "error: {e}");
            exit::BAD_INPUT
        }
    }
}
