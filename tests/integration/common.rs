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
