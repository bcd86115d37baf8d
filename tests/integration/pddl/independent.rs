//! The independent check (issue #20): plans our planner finds are also accepted by
//! `kairos validate`, a continuous-time PDDL+ validator from the PyPI package
//! `kairos-planner`. The package is installed into `$HYDRA_ANCHORS` (default
//! `~/.cache/hydra-anchors`, outside the clone) on first use; if it cannot be installed
//! (no network, no pip) the test says so on stderr and stdout and passes without checking,
//! so that a missing tool is visible in the log rather than silent. Problems where the two
//! validators are known to disagree (BENCHMARKS.md, "Independent validation", and
//! docs/pddl.md, "Kairos on the dialect examples") are not here.

use super::{benchmarks_dir, dino_dir, repo_root};
use hydra_exp::pddl::plan::print_plan;
use hydra_exp::pddl::{parse_domain, parse_problem};
use hydra_exp::planner::{Outcome, PlanOptions, Planner};
use std::path::{Path, PathBuf};
use std::process::Command;

fn cache() -> PathBuf {
    std::env::var_os("HYDRA_ANCHORS").map_or_else(
        || PathBuf::from(std::env::var_os("HOME").unwrap_or_default()).join(".cache/hydra-anchors"),
        PathBuf::from,
    )
}

/// The `kairos` command, installing the package if needed; `Err` says why it is missing.
fn kairos() -> Result<PathBuf, String> {
    let bin = cache().join("bin/kairos");
    if bin.is_file() {
        return Ok(bin);
    }
    let out = Command::new("python3")
        .args(["-m", "pip", "install", "--quiet", "--target"])
        .arg(cache())
        .arg("kairos-planner")
        .output()
        .map_err(|e| format!("cannot run python3 -m pip: {e}"))?;
    if !out.status.success() || !bin.is_file() {
        return Err(format!(
            "pip install kairos-planner failed: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    Ok(bin)
}

fn plan_text(domain: &Path, problem: &Path, delta: f64) -> String {
    let dt = std::fs::read_to_string(domain).unwrap_or_default();
    let pt = std::fs::read_to_string(problem).unwrap_or_default();
    let d = parse_domain(&dt, "d").unwrap_or_else(|e| panic!("{}", e.render(&dt)));
    let p = parse_problem(&pt, "p").unwrap_or_else(|e| panic!("{}", e.render(&pt)));
    let planner = Planner::from_model(&d, &p, &Default::default()).expect("grounds");
    let opts = PlanOptions {
        delta,
        ..PlanOptions::default()
    };
    let r = planner.plan(&opts).expect("plans");
    let Outcome::Solved(found) = r.outcome else {
        panic!("{}: not solved", problem.display());
    };
    let plan = if hydra_exp::pddl::durative::needs_compilation(&d, &p) {
        hydra_exp::pddl::durative::collapse_plan(&d, &found.plan)
    } else {
        found.plan
    };
    print_plan(&plan)
}

#[test]
fn kairos_validate_accepts_our_plans() {
    let bin = match kairos() {
        Ok(b) => b,
        Err(why) => {
            let msg = format!(
                "SKIPPED pddl::independent::kairos_validate_accepts_our_plans: kairos-planner unavailable ({why})"
            );
            eprintln!("\n*** {msg} ***\n");
            println!("*** {msg} ***");
            return;
        }
    };
    let test = "pddl::independent::kairos_validate_accepts_our_plans";
    let own = repo_root().join("tests/data/planner");
    let kettle = repo_root().join("tests/data/pddl/dialects/constraint");
    let mut cases = vec![
        (
            own.join("tank-domain.pddl"),
            own.join("tank-problem.pddl"),
            1.0,
        ),
        (
            own.join("cascade-domain.pddl"),
            own.join("cascade-problem.pddl"),
            1.0,
        ),
        // A global state constraint on a fluent a process drives (docs/pddl.md, "Global
        // state constraints"); linear, so Euler steps are exact.
        (
            kettle.join("kettle-domain.pddl"),
            kettle.join("kettle.pddl"),
            1.0,
        ),
    ];
    if let Some(dino) = dino_dir(test) {
        cases.push((dino.join("car/car.pddl"), dino.join("car/prob01.pddl"), 1.0));
        cases.push((
            dino.join("linear-generator/generator.pddl"),
            dino.join("linear-generator/prob02.pddl"),
            1.0,
        ));
    }
    if let Some(nyx) = benchmarks_dir(test) {
        cases.push((nyx.join("car/domain.pddl"), nyx.join("car/p01.pddl"), 1.0));
    }
    let dir = std::env::temp_dir().join(format!("hydra-independent-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    for (i, (domain, problem, delta)) in cases.iter().enumerate() {
        let text = plan_text(domain, problem, *delta);
        let path = dir.join(format!("{i}.plan"));
        std::fs::write(&path, &text).expect("write plan");
        let out = Command::new(&bin)
            .env("PYTHONPATH", cache())
            .arg("validate")
            .arg(domain)
            .arg(problem)
            .arg(&path)
            .output()
            .expect("kairos runs");
        assert!(
            out.status.success(),
            "kairos validate refuses our plan for {}:\n{text}\n{}{}",
            problem.display(),
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
