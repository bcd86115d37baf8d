//! PDDL+ library tests, data-driven over the shared benchmarks, `domains/` and the
//! corpora under `tests/data/pddl/`.

mod bad;
mod bench;
mod corpus;
mod dialects;
mod durative;
mod independent;
mod plans;
mod search;
mod semantics;
mod stress;

use std::path::{Path, PathBuf};

/// The repository root: the first of `CARGO_MANIFEST_DIR` and `CARGO_MANIFEST_DIR/../../main`
/// that holds `tests/data/pddl` (the second case serves a scratch crate that includes these
/// tests by path).
pub fn repo_root() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    for cand in [here.to_path_buf(), here.join("../../main")] {
        if cand.join("tests/data/pddl").is_dir() {
            return cand;
        }
    }
    here.to_path_buf()
}

/// The shared PDDL+ benchmark folder.
pub fn benchmarks_dir() -> PathBuf {
    repo_root().join("../shared/benchmarks/pddlplus")
}

/// DiNo's durative PDDL+ suite (../shared/benchmarks/pddlplus-dino/PROVENANCE.md).
pub fn dino_dir() -> PathBuf {
    repo_root().join("../shared/benchmarks/pddlplus-dino")
}

/// All `.pddl` files under `dir` (recursively), sorted.
pub fn pddl_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "pddl") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// Benchmark domain folder names, sorted.
pub fn benchmark_domains() -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(benchmarks_dir())
        .map(|rd| {
            rd.flatten()
                .filter(|e| e.path().join("domain.pddl").is_file())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}
