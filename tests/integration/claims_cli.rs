//! `hydra-exp claims` on a real (smoke) results directory: verdicts, the known-failures
//! file and its errors (issue #8).

use std::path::{Path, PathBuf};

use crate::pipeline::{hydra as cli, tmp};

fn smoke_results(tag: &str) -> PathBuf {
    let out = tmp(&format!("claims-{tag}"));
    let (code, o, e) = cli(&[
        "run",
        "experiments/smoke.yaml",
        "--quiet",
        "--out",
        &out.display().to_string(),
    ]);
    assert_eq!(code, 0, "{o}\n{e}");
    out
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write");
    p.display().to_string()
}

#[test]
fn claims_are_judged_and_the_known_file_is_checked() {
    let dir = smoke_results("verdicts");
    let d = dir.display().to_string();

    // The smoke results hold only the agent and relation columns in medium fidelity: those
    // claims are judged, the others are not evaluated, which fails the check. With two
    // campaigns a column, a campaign-level claim cannot be shown: 2 of 2 detected is a
    // Wilson interval of [34–100], which straddles 90 %.
    let (code, out, _) = cli(&["claims", &d]);
    assert_eq!(code, 1, "{out}");
    assert!(
        out.contains("holds         medium.false_positive.agent"),
        "{out}"
    );
    assert!(
        out.contains("INCONCLUSIVE  medium.detection.agent"),
        "{out}"
    );
    assert!(
        out.contains("INCONCLUSIVE  medium.repair.relation"),
        "{out}"
    );
    assert!(out.contains("NOT EVALUATED medium.detection.goal"), "{out}");
    assert!(out.contains("`red_weapon_range SAM +1`"), "{out}");

    // An inconclusive claim listed as known passes as known; the rest still fail.
    let known = write(
        &dir,
        "inconclusive.yaml",
        "medium.detection.agent: \"two campaigns\"\n",
    );
    let (code, out, _) = cli(&["claims", &d, "--known", &known]);
    assert_eq!(code, 1);
    assert!(
        out.contains("inconclusive (known) medium.detection.agent"),
        "{out}"
    );

    // A claim listed as known not to hold that holds must leave the list.
    let known = write(
        &dir,
        "known.yaml",
        "medium.false_positive.agent: \"expected to fail\"\n",
    );
    let (code, out, _) = cli(&["claims", &d, "--known", &known]);
    assert_eq!(code, 1);
    assert!(out.contains("HOLDS but is listed"), "{out}");

    // An unknown claim id: exit 2 with file:line.
    let bad = write(
        &dir,
        "bad.yaml",
        "medium.repair.agent: x\nmedium.detection.gaol: y\n",
    );
    let (code, _, err) = cli(&["claims", &d, "--known", &bad]);
    assert_eq!(code, 2);
    assert!(
        err.contains("unknown claim `medium.detection.gaol`"),
        "{err}"
    );
    assert!(err.contains("bad.yaml:2:1"), "{err}");

    // Not a map: exit 2 with the YAML error's place.
    let bad = write(&dir, "bad2.yaml", "- a\n- b\n");
    let (code, _, err) = cli(&["claims", &d, "--known", &bad]);
    assert_eq!(code, 2);
    assert!(err.contains("bad2.yaml:1"), "{err}");

    // No results: exit 2.
    let (code, _, err) = cli(&["claims", &dir.join("nothing").display().to_string()]);
    assert_eq!(code, 2);
    assert!(err.contains("battles.parquet"), "{err}");

    // Every far (or not compared) paper cell must be named in the differences file.
    let none = write(&dir, "none.md", "nothing here\n");
    let (_, out, _) = cli(&["claims", &d, "--differences", &none]);
    assert!(
        out.contains("NO REASON    T1.medium.agent.hydra.repair_time is not compared"),
        "{out}"
    );
    let far: Vec<String> = out
        .lines()
        .filter_map(|l| l.strip_prefix("NO REASON    "))
        .map(|l| format!("`{}`", l.split(' ').next().unwrap_or_default()))
        .collect();
    assert!(far.len() >= 6, "{out}");
    let all = write(&dir, "all.md", &far.join("\n"));
    let (_, out, _) = cli(&["claims", &d, "--differences", &all]);
    assert!(!out.contains("NO REASON"), "{out}");
    assert!(out.contains(", 0 without a reason"), "{out}");

    // report.md shows the judged claims.
    let report = std::fs::read_to_string(dir.join("report.md")).expect("report.md");
    assert!(report.contains("## The paper's qualitative claims"));
    assert!(report.contains("| `medium.repair.agent` "));
    assert!(report.contains("**inconclusive**"));
    assert!(
        !report.contains("| `medium.detection.goal` "),
        "not evaluated: not listed"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
