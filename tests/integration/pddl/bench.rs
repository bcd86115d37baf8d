//! Parse + check + ground time per benchmark problem. Ignored by default; run with
//! `cargo test --release --test integration pddl::bench -- --ignored --nocapture`.

use super::{benchmark_domains, benchmarks_dir};
use hydra_exp::pddl::bench::measure;

#[test]
#[ignore]
fn pipeline_timings_table() {
    println!(
        "| problem | parse µs | check µs | ground µs | atoms | fluents | operators |\n|---|---:|---:|---:|---:|---:|---:|"
    );
    let Some(root) = benchmarks_dir("pddl::bench::pipeline_timings_table") else {
        return;
    };
    for domain in benchmark_domains(&root) {
        let dir = root.join(&domain);
        let dtext = std::fs::read_to_string(dir.join("domain.pddl")).unwrap_or_default();
        let mut problems: Vec<_> = std::fs::read_dir(&dir)
            .map(|rd| rd.flatten().map(|e| e.path()).collect())
            .unwrap_or_default();
        problems.retain(|p: &std::path::PathBuf| {
            p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with('p'))
        });
        problems.sort();
        for p in problems {
            let ptext = std::fs::read_to_string(&p).unwrap_or_default();
            let name = p.file_stem().map(|s| s.to_string_lossy().into_owned());
            match measure(&dtext, &ptext, 21) {
                Ok(t) => println!(
                    "| {domain}/{} | {} | {} | {} | {} | {} | {} |",
                    name.unwrap_or_default(),
                    t.parse.as_micros(),
                    t.check.as_micros(),
                    t.ground.as_micros(),
                    t.atoms,
                    t.fluents,
                    t.operators
                ),
                Err(e) => panic!("{domain}: {e}"),
            }
        }
    }
}

/// Successor-generation throughput on the grounded form (time steps with processes and
/// events, plus action applicability), to size the planner's budget.
#[test]
#[ignore]
fn successor_throughput() {
    use hydra_exp::pddl::grounder::{ground, GroundOptions};
    use hydra_exp::pddl::{parse_domain, parse_problem};
    let Some(root) = benchmarks_dir("pddl::bench::successor_throughput") else {
        return;
    };
    for (domain, problem, dt) in [
        ("cartpole", "p01", 0.02),
        ("convoys", "p04", 1.0),
        ("baxter", "p04", 1.0),
    ] {
        let dir = root.join(domain);
        let dtext = std::fs::read_to_string(dir.join("domain.pddl")).unwrap_or_default();
        let ptext =
            std::fs::read_to_string(dir.join(format!("{problem}.pddl"))).unwrap_or_default();
        let d = parse_domain(&dtext, "d").unwrap_or_else(|e| panic!("{e}"));
        let p = parse_problem(&ptext, "p").unwrap_or_else(|e| panic!("{e}"));
        let g = ground(&d, &p, &GroundOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        let mut scratch = g.scratch();
        let mut s = g.init.clone();
        let mut next = s.clone();
        let n = 200_000;
        let mut applicable = 0usize;
        let t0 = std::time::Instant::now();
        for _ in 0..n {
            for a in &g.actions {
                if g.holds(&a.precondition, &s) {
                    applicable += 1;
                    let _ = g.apply(a, &s, &mut next);
                }
            }
            g.step_processes(&mut s, dt, &mut scratch);
            let _ = g.fire_events(&mut s, 1000, &mut scratch);
        }
        let secs = t0.elapsed().as_secs_f64();
        println!(
            "{domain}/{problem}: {:.0} time steps/s (each also tests {} actions, {} applicable in total)",
            n as f64 / secs,
            g.actions.len(),
            applicable
        );
    }
}
