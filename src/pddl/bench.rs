//! Wall-clock timing of the pipeline stages (parse, check, ground) for one problem.
//!
//! Owns only measurement; for a `bench` command and the ignored benchmark test. The
//! numbers are for people, never for decisions (they depend on the machine).

use super::check::{check_domain, check_problem, has_errors, CheckOptions};
use super::error::{Diagnostic, ErrorKind, Span};
use super::grounder::{ground, GroundOptions};
use super::parse::{parse_domain, parse_problem};
use std::time::{Duration, Instant};

/// Median stage times over the repetitions, plus the grounded model's size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PipelineTimings {
    /// Reading and parsing domain and problem.
    pub parse: Duration,
    /// Checking domain and problem.
    pub check: Duration,
    /// Grounding.
    pub ground: Duration,
    /// Ground atoms.
    pub atoms: usize,
    /// Ground fluents.
    pub fluents: usize,
    /// Ground actions + processes + events.
    pub operators: usize,
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v.get(v.len() / 2).copied().unwrap_or_default()
}

/// Time parse, check and ground of `domain` + `problem` texts, `repeats` times (≥ 1).
pub fn measure(domain: &str, problem: &str, repeats: usize) -> Result<PipelineTimings, Diagnostic> {
    let (mut tp, mut tc, mut tg) = (Vec::new(), Vec::new(), Vec::new());
    let mut sizes = (0, 0, 0);
    for _ in 0..repeats.max(1) {
        let t0 = Instant::now();
        let d = parse_domain(domain, "domain.pddl")?;
        let p = parse_problem(problem, "problem.pddl")?;
        let t1 = Instant::now();
        let mut diags = check_domain(&d, CheckOptions::default());
        diags.extend(check_problem(&d, &p, CheckOptions::default()));
        let t2 = Instant::now();
        if has_errors(&diags) {
            let first = diags.into_iter().next();
            return Err(first.unwrap_or_else(|| {
                Diagnostic::error(ErrorKind::Parse, &Span::synthetic(), "check failed")
            }));
        }
        let g = ground(&d, &p, &GroundOptions::default())?;
        let t3 = Instant::now();
        sizes = (
            g.atoms.len(),
            g.fluents.len(),
            g.actions.len() + g.processes.len() + g.events.len(),
        );
        tp.push(t1 - t0);
        tc.push(t2 - t1);
        tg.push(t3 - t2);
    }
    Ok(PipelineTimings {
        parse: median(tp),
        check: median(tc),
        ground: median(tg),
        atoms: sizes.0,
        fluents: sizes.1,
        operators: sizes.2,
    })
}
