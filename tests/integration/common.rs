//! Helpers shared by the integration tests.

use hydra_exp::results::parquet;
use hydra_exp::results::record::BattleRow;

/// Runs `hydra-exp run FILE ARGS… --quiet --out DIR` in-process, with DIR a fresh directory
/// under the system's temporary one named after `tag` (and this process), and returns the
/// rows of its battles.parquet; the directory is removed afterwards. Panics with the run's
/// output if it does not exit 0.
pub fn run_battles(tag: &str, file: &str, args: &[String]) -> Vec<BattleRow> {
    let out = std::env::temp_dir().join(format!("hydra-exp-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let mut argv: Vec<String> = vec![
        "hydra-exp".into(),
        "run".into(),
        file.into(),
        "--quiet".into(),
    ];
    argv.extend(args.iter().cloned());
    argv.extend(["--out".into(), out.display().to_string()]);
    let (mut o, mut e) = (Vec::new(), Vec::new());
    let code = hydra_exp::cli::run(&argv, &mut o, &mut e);
    assert_eq!(
        code,
        0,
        "{tag}: {}\n{}",
        String::from_utf8_lossy(&o),
        String::from_utf8_lossy(&e)
    );
    let df = parquet::read(&out.join("battles.parquet")).expect("battles.parquet");
    let rows = parquet::battles_from_frame(&df, "battles").expect("rows");
    let _ = std::fs::remove_dir_all(&out);
    rows
}

/// Whether `python3` runs here; says on stderr that `what` is skipped when it does not.
pub fn have_python(what: &str) -> bool {
    let ok = std::process::Command::new("python3")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        eprintln!("{what}: python3 not found, skipping");
    }
    ok
}

/// The environment variable that says where the public benchmark corpora are: a folder
/// holding `pddlplus/` and `pddlplus-dino/`. Unset, it is `../shared/benchmarks` beside the
/// clone. It is the one place any test reads from outside the clone (.ci/run checks it).
pub const BENCHMARKS_VAR: &str = "HYDRA_BENCHMARKS";

/// Set to `1` (as .ci/run does), an absent corpus fails the test that needs it instead of
/// skipping it.
pub const REQUIRE_BENCHMARKS_VAR: &str = "HYDRA_REQUIRE_BENCHMARKS";

/// The repository root: the first of `CARGO_MANIFEST_DIR` and `CARGO_MANIFEST_DIR/../../main`
/// that holds `tests/data` (the second case serves a scratch crate that includes these
/// tests by path).
pub fn repo_root() -> std::path::PathBuf {
    let here = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for cand in [here.to_path_buf(), here.join("../../main")] {
        if cand.join("tests/data").is_dir() {
            return cand;
        }
    }
    here.to_path_buf()
}

/// The folder of the benchmark corpora: `$HYDRA_BENCHMARKS`, else `../shared/benchmarks`
/// beside the repository.
pub fn benchmarks_root() -> std::path::PathBuf {
    match std::env::var_os(BENCHMARKS_VAR) {
        Some(v) if !v.is_empty() => std::path::PathBuf::from(v),
        _ => repo_root().join("../shared/benchmarks"),
    }
}

/// The benchmark corpus `name` (`pddlplus` or `pddlplus-dino`) for the test `test`, or
/// `None` after printing `SKIPPED: test: …` with the reason when it is absent. Panics
/// instead when `HYDRA_REQUIRE_BENCHMARKS=1`, so CI never passes without the corpora.
pub fn corpus(name: &str, test: &str) -> Option<std::path::PathBuf> {
    let dir = benchmarks_root().join(name);
    if dir.is_dir() {
        return Some(dir);
    }
    let why = format!(
        "the benchmark corpus {name} is not at {} (set {BENCHMARKS_VAR} to the folder holding \
         pddlplus/ and pddlplus-dino/)",
        dir.display()
    );
    if std::env::var(REQUIRE_BENCHMARKS_VAR).is_ok_and(|v| v == "1") {
        panic!("{test}: {why}; {REQUIRE_BENCHMARKS_VAR}=1 makes this a failure");
    }
    // Straight to the process's stderr, past the test harness's capture, so the skip is
    // seen in a plain `cargo test` run and not only with --nocapture.
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "SKIPPED: {test}: {why}");
    None
}
