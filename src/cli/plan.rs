//! `hydra-exp plan`: plan with the PDDL+ planner, or validate a timed plan (`--validate`).
//!
//! Exit codes: 0 plan found (or plan valid), 1 no plan found within limits (or plan
//! invalid), 2 bad input (unreadable or erroneous PDDL, bad options), reported with
//! file:line:column and a caret excerpt. Warnings (dialect constructs, missing
//! requirements) go to stderr the same way; `--strict` makes each an error.

use super::exit;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::pddl::check::{check_domain, check_problem, has_errors, CheckOptions};
use crate::pddl::durative;
use crate::pddl::error::render_all;
use crate::pddl::parse::load_file;
use crate::pddl::plan::parse_plan;
use crate::pddl::validate::validate_plan;
use crate::pddl::{Diagnostic, Domain, PddlFile, Problem};
use crate::planner::{
    HeuristicKind, Outcome, PlanOptions, Planner, SearchKind, SearchResult, Stats,
};

/// Arguments of `plan` (as parsed by clap).
pub(super) struct PlanArgs<'a> {
    pub domain: &'a Path,
    pub problem: &'a Path,
    pub validate: Option<&'a PathBuf>,
    pub delta: f64,
    /// `None` with `heuristic` also `None`: the default portfolio.
    pub search: Option<&'a str>,
    pub heuristic: Option<&'a str>,
    pub timeout: f64,
    pub json: bool,
    pub node_limit: Option<u64>,
    pub memory_mb: Option<u64>,
    pub horizon: Option<f64>,
    pub threads: usize,
    pub keep_commuting: bool,
    /// Standard PDDL+ only ([`CheckOptions::strict`]).
    pub strict: bool,
}

fn source(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_default()
}

fn report(err: &mut dyn Write, diags: &[Diagnostic], path: &Path) {
    let _ = write!(err, "{}", render_all(diags, &source(path)));
}

fn load_pair(a: &PlanArgs<'_>, err: &mut dyn Write) -> Result<(Domain, Problem), i32> {
    let domain = match load_file(a.domain) {
        Ok(PddlFile::Domain(d)) => d,
        Ok(PddlFile::Problem(_)) => {
            let _ = writeln!(
                err,
                "{}: expected a domain, found a problem",
                a.domain.display()
            );
            return Err(exit::BAD_INPUT);
        }
        Err(d) => {
            report(err, &[d], a.domain);
            return Err(exit::BAD_INPUT);
        }
    };
    let problem = match load_file(a.problem) {
        Ok(PddlFile::Problem(p)) => p,
        Ok(PddlFile::Domain(_)) => {
            let _ = writeln!(
                err,
                "{}: expected a problem, found a domain",
                a.problem.display()
            );
            return Err(exit::BAD_INPUT);
        }
        Err(d) => {
            report(err, &[d], a.problem);
            return Err(exit::BAD_INPUT);
        }
    };
    let opts = if a.strict {
        CheckOptions::strict()
    } else {
        CheckOptions::default()
    };
    let dd = check_domain(&domain, opts);
    // Warnings too: a dialect construct or a missing flag is worth knowing about.
    report(err, &dd, a.domain);
    if has_errors(&dd) {
        // The problem is not checked against a broken domain: its errors would only echo
        // the domain's.
        return Err(exit::BAD_INPUT);
    }
    let pd = check_problem(&domain, &problem, opts);
    report(err, &pd, a.problem);
    if has_errors(&pd) {
        return Err(exit::BAD_INPUT);
    }
    Ok((domain, problem))
}

pub(super) fn plan(a: &PlanArgs<'_>, out: &mut dyn Write, err: &mut dyn Write) -> i32 {
    if !(a.delta.is_finite() && a.delta > 0.0) {
        let _ = writeln!(err, "--delta must be finite and > 0, got {}", a.delta);
        return exit::BAD_INPUT;
    }
    if !(1..=crate::planner::MAX_THREADS).contains(&a.threads) {
        let _ = writeln!(
            err,
            "--threads must be from 1 to {}, got {}",
            crate::planner::MAX_THREADS,
            a.threads
        );
        return exit::BAD_INPUT;
    }
    let (domain, problem) = match load_pair(a, err) {
        Ok(x) => x,
        Err(code) => return code,
    };
    if let Some(plan_path) = a.validate {
        return validate(a, plan_path, &domain, &problem, out, err);
    }
    // No --search and no --heuristic: the portfolio. --heuristic alone keeps the single
    // search that was the default before the portfolio (weighted A*).
    let portfolio = a.search.is_none() && a.heuristic.is_none();
    let search_name = a.search.unwrap_or("wastar");
    let Some(search) = SearchKind::parse(search_name) else {
        let _ = writeln!(
            err,
            "unknown --search `{search_name}` (expected bfs, dfs, gbfs, astar, wastar or wastar:W)"
        );
        return exit::BAD_INPUT;
    };
    let heuristic_name = a.heuristic.unwrap_or("hadd");
    // `domain`: the military domain's own heuristic, bound from the problem alone (as the
    // agent plans); the others are the planner's.
    let domain_heuristic = heuristic_name.trim().eq_ignore_ascii_case("domain");
    let Some(heuristic) = (if domain_heuristic {
        Some(HeuristicKind::Hadd)
    } else {
        HeuristicKind::parse(heuristic_name)
    }) else {
        let _ = writeln!(
            err,
            "unknown --heuristic `{heuristic_name}` (expected blind, goal_count, hadd, hmax, domain)"
        );
        return exit::BAD_INPUT;
    };
    if !(a.timeout.is_finite() && a.timeout > 0.0) {
        let _ = writeln!(err, "--timeout must be finite and > 0, got {}", a.timeout);
        return exit::BAD_INPUT;
    }
    let planner = match Planner::from_model(&domain, &problem, &Default::default()) {
        Ok(p) => p,
        Err(e) => {
            let _ = writeln!(err, "{e}");
            return exit::BAD_INPUT;
        }
    };
    let opts = PlanOptions {
        delta: a.delta,
        search,
        heuristic,
        horizon: a.horizon,
        node_limit: a.node_limit,
        time_limit: Some(crate::planner::time_limit(a.timeout)),
        memory_limit: a
            .memory_mb
            .map(|m| usize::try_from(m.saturating_mul(1 << 20)).unwrap_or(usize::MAX))
            .or(PlanOptions::default().memory_limit),
        threads: a.threads,
        prune_commuting: !a.keep_commuting,
        ..PlanOptions::default()
    };
    let mut configuration = format!("{}/{}", search_label(search), heuristic_name.trim());
    let planned = if portfolio {
        let stages = &crate::planner::portfolio::DEFAULT;
        planner.plan_portfolio(&opts, stages).map(|r| {
            configuration = stages.get(r.stage).map_or_else(String::new, |st| {
                format!(
                    "{}/{} (portfolio stage {} of {})",
                    search_label(st.search),
                    heuristic_label(st.heuristic),
                    r.stage + 1,
                    stages.len()
                )
            });
            r.result
        })
    } else if domain_heuristic {
        use crate::domains::military::agent::heuristic::{plan_with_domain_heuristic, NOT_BOUND};
        match plan_with_domain_heuristic(&planner, &opts) {
            Some(r) => r,
            None => {
                let _ = writeln!(err, "--heuristic domain: {NOT_BOUND}");
                return exit::BAD_INPUT;
            }
        }
    } else {
        planner.plan(&opts)
    };
    let mut result = match planned {
        Ok(r) => r,
        Err(e) => {
            let _ = writeln!(err, "{e}");
            return exit::BAD_INPUT;
        }
    };
    // The search ran on the compiled model: print `a@start`/`a@end` pairs as `t: (a) [d]`.
    if durative::needs_compilation(&domain, &problem) {
        if let Outcome::Solved(p) = &mut result.outcome {
            p.plan = durative::collapse_plan(&domain, &p.plan);
        }
    }
    if a.json {
        let _ = writeln!(out, "{}", json(&result, &opts, &configuration));
    } else {
        print_text(&result, &configuration, out, err);
    }
    match result.outcome {
        Outcome::Solved(_) => exit::OK,
        _ => exit::FAILED,
    }
}

fn search_label(s: SearchKind) -> String {
    match s {
        SearchKind::Bfs => "bfs".into(),
        SearchKind::Dfs => "dfs".into(),
        SearchKind::Gbfs => "gbfs".into(),
        SearchKind::Astar => "astar".into(),
        SearchKind::WeightedAstar(w) => format!("wastar:{w}"),
    }
}

fn heuristic_label(h: HeuristicKind) -> &'static str {
    match h {
        HeuristicKind::Blind => "blind",
        HeuristicKind::GoalCount => "goal_count",
        HeuristicKind::Hadd => "hadd",
        HeuristicKind::Hmax => "hmax",
    }
}

fn stats_lines(s: &Stats, configuration: &str) -> String {
    format!(
        "; search {configuration}\n; expanded {}\n; generated {}\n; evaluated {}\n; search time {:.6} s\n; expansions/s {:.0}\n",
        s.expanded,
        s.generated,
        s.evaluated,
        s.search_time.as_secs_f64(),
        s.expansions_per_second()
    )
}

fn print_text(r: &SearchResult, configuration: &str, out: &mut dyn Write, err: &mut dyn Write) {
    match &r.outcome {
        Outcome::Solved(p) => {
            let _ = write!(out, "{}", p.text());
            let _ = write!(
                out,
                "; plan length {} ({} actions)\n; makespan {}\n{}",
                p.length(),
                p.actions(),
                p.makespan,
                stats_lines(&r.stats, configuration)
            );
        }
        Outcome::Unsolvable => {
            let _ = writeln!(
                err,
                "no plan: the goal is unreachable (search space exhausted)"
            );
            let _ = write!(err, "{}", stats_lines(&r.stats, configuration));
        }
        Outcome::LimitReached(l) => {
            let _ = writeln!(err, "no plan within limits ({l} reached)");
            let _ = write!(err, "{}", stats_lines(&r.stats, configuration));
        }
    }
}

fn json(r: &SearchResult, opts: &PlanOptions, configuration: &str) -> serde_json::Value {
    let s = &r.stats;
    let mut v = serde_json::json!({
        "delta": opts.delta,
        "search": configuration,
        "stats": {
            "expanded": s.expanded,
            "generated": s.generated,
            "evaluated": s.evaluated,
            "duplicates": s.duplicates,
            "pruned": s.pruned,
            "stored": s.stored,
            "heuristic_work": s.heuristic_work,
            "memory_bytes": s.memory_bytes,
            "search_time_s": s.search_time.as_secs_f64(),
            "expansions_per_s": s.expansions_per_second(),
        },
    });
    match &r.outcome {
        Outcome::Solved(p) => {
            v["outcome"] = "solved".into();
            v["plan"] = p.text().into();
            v["plan_length"] = p.length().into();
            v["actions"] = p.actions().into();
            v["makespan"] = p.makespan.into();
            v["happenings"] = p
                .plan
                .steps
                .iter()
                .map(|st| {
                    serde_json::json!({
                        "time": st.time,
                        "action": st.name,
                        "args": st.args,
                    })
                })
                .collect::<Vec<_>>()
                .into();
        }
        Outcome::Unsolvable => v["outcome"] = "unsolvable".into(),
        Outcome::LimitReached(l) => {
            v["outcome"] = "limit_reached".into();
            v["limit"] = l.to_string().into();
        }
    }
    v
}

fn validate(
    a: &PlanArgs<'_>,
    plan_path: &Path,
    domain: &Domain,
    problem: &Problem,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> i32 {
    let text = match std::fs::read_to_string(plan_path) {
        Ok(t) => t,
        Err(e) => {
            let _ = writeln!(err, "{}: cannot read file: {e}", plan_path.display());
            return exit::BAD_INPUT;
        }
    };
    let plan = match parse_plan(&text, &plan_path.display().to_string()) {
        Ok(p) => p,
        Err(d) => {
            let _ = write!(err, "{}", render_all(&[d], &text));
            return exit::BAD_INPUT;
        }
    };
    let r = validate_plan(domain, problem, &plan, a.delta);
    let valid = r.is_valid();
    if a.json {
        let failure = r
            .failure
            .as_ref()
            .map(|f| serde_json::json!({"step": f.step, "time": f.time, "reason": f.reason}));
        let v = serde_json::json!({
            "valid": valid,
            "error": r.error,
            "failure": failure,
            "goal_satisfied": r.goal_satisfied,
            "end_time": r.end_time,
        });
        let _ = writeln!(out, "{v}");
    } else if valid {
        let _ = writeln!(
            out,
            "plan valid: goal reached at time {} ({} happenings)",
            r.end_time,
            plan.steps.len()
        );
    } else {
        if let Some(e) = &r.error {
            let _ = writeln!(err, "{e}");
            return exit::BAD_INPUT;
        }
        if let Some(f) = &r.failure {
            let at = f
                .step
                .and_then(|i| plan.steps.get(i))
                .map(|s| format!("{}:{}:{}: ", s.span.file, s.span.line, s.span.col))
                .unwrap_or_default();
            let _ = writeln!(err, "{at}plan invalid at time {}: {}", f.time, f.reason);
        } else {
            let _ = writeln!(
                err,
                "plan invalid: executable, but the goal does not hold at time {}",
                r.end_time
            );
        }
    }
    if valid {
        exit::OK
    } else {
        exit::FAILED
    }
}
