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
    for domain in benchmark_domains() {
        let dir = benchmarks_dir().join(&domain);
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
