//! Hand-checked plans for every benchmark domain are valid; corrupted copies fail at the
//! expected step.
//!
//! Layout: `tests/data/pddl/plans/<domain>/<problem>.plan` is a valid plan;
//! `<problem>.bad.plan` is a corrupted copy. Header comments carry the test parameters:
//! `; delta: <Δt>` (both files) and `; expect-fail-step: <index>` (bad copy; `end` means
//! the plan executes but the goal does not hold).

use super::{benchmark_domains, benchmarks_dir, repo_root};
use hydra_exp::pddl::grounder::{ground, GroundOptions};
use hydra_exp::pddl::plan::{parse_plan, print_plan};
use hydra_exp::pddl::validate::validate_plan;
use hydra_exp::pddl::{parse_domain, parse_problem, Domain, Problem};
use std::path::Path;

fn header(text: &str, key: &str) -> Option<String> {
    text.lines()
        .filter_map(|l| l.trim().strip_prefix(';'))
        .filter_map(|l| l.trim().strip_prefix(key))
        .filter_map(|l| l.trim().strip_prefix(':'))
        .map(|v| v.trim().to_string())
        .next()
}

fn load(root: &Path, domain: &str, problem: &str) -> (Domain, Problem) {
    let dir = root.join(domain);
    let dt = std::fs::read_to_string(dir.join("domain.pddl")).unwrap_or_default();
    let pt = std::fs::read_to_string(dir.join(format!("{problem}.pddl"))).unwrap_or_default();
    let d = parse_domain(&dt, "domain.pddl").unwrap_or_else(|e| panic!("{}", e.render(&dt)));
    let p = parse_problem(&pt, "problem.pddl").unwrap_or_else(|e| panic!("{}", e.render(&pt)));
    (d, p)
}

fn plan_files(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .map(|rd| rd.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    v.retain(|p: &std::path::PathBuf| {
        p.extension().is_some_and(|x| x == "plan") && !p.to_string_lossy().ends_with(".bad.plan")
    });
    v.sort();
    v
}

#[test]
fn every_benchmark_domain_has_a_valid_plan_and_a_failing_corruption() {
    let test = "pddl::plans::every_benchmark_domain_has_a_valid_plan_and_a_failing_corruption";
    let Some(root) = benchmarks_dir(test) else {
        return;
    };
    let domains = benchmark_domains(&root);
    assert_eq!(domains.len(), 10, "{domains:?}");
    check_plans(
        &root,
        &domains,
        "tests/data/pddl/plans",
        "corrupted-plan-failures",
    );
}

/// The same check on the project's own domains (tests/data/pddl/own/<domain>/, each with
/// its domain.pddl, problems and plans side by side), which run on any clone.
#[test]
fn every_own_domain_has_a_valid_plan_and_a_failing_corruption() {
    let root = repo_root().join("tests/data/pddl/own");
    let domains = benchmark_domains(&root);
    assert!(domains.len() >= 2, "{domains:?}");
    check_plans(
        &root,
        &domains,
        "tests/data/pddl/own",
        "own-corrupted-plan-failures",
    );
}

/// Every `<problem>.plan` under `plans/<domain>/` is valid on `root/<domain>`'s problem, and
/// its `.bad.plan` copy fails where its header says.
fn check_plans(root: &Path, domains: &[String], plans: &str, snapshot: &str) {
    let mut messages = String::new();
    for domain in domains {
        let dir = repo_root().join(plans).join(domain);
        let files = plan_files(&dir);
        assert!(!files.is_empty(), "no plan for {domain}");
        for good in files {
            let problem = good
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            let (d, p) = load(root, domain, &problem);
            let text = std::fs::read_to_string(&good).unwrap_or_default();
            let delta: f64 = header(&text, "delta")
                .and_then(|v| v.parse().ok())
                .unwrap_or_else(|| panic!("{}: no `; delta:` header", good.display()));
            let plan = parse_plan(&text, &good.display().to_string())
                .unwrap_or_else(|e| panic!("{}", e.render(&text)));
            let r = validate_plan(&d, &p, &plan, delta);
            assert!(
                r.is_valid(),
                "{domain}/{problem}: {:?} {:?} goal={}",
                r.error,
                r.failure,
                r.goal_satisfied
            );
            assert!(!r.trajectory.is_empty());

            let bad = good.with_extension("bad.plan");
            let btext = std::fs::read_to_string(&bad)
                .unwrap_or_else(|_| panic!("missing corrupted copy {}", bad.display()));
            let expect = header(&btext, "expect-fail-step")
                .unwrap_or_else(|| panic!("{}: no `; expect-fail-step:`", bad.display()));
            let bplan = parse_plan(&btext, &bad.display().to_string())
                .unwrap_or_else(|e| panic!("{}", e.render(&btext)));
            let br = validate_plan(&d, &p, &bplan, delta);
            assert!(
                !br.is_valid(),
                "{domain}/{problem}: corrupted plan judged valid"
            );
            if expect == "end" {
                assert!(br.failure.is_none(), "{:?}", br.failure);
                assert!(!br.goal_satisfied);
                messages.push_str(&format!(
                    "{domain}/{problem}: executes, goal false at t={}\n",
                    br.end_time
                ));
            } else {
                let want: usize = expect.parse().unwrap_or(usize::MAX);
                let f = br.failure.unwrap_or_else(|| {
                    panic!(
                        "{domain}/{problem}: corrupted plan executes (goal={})",
                        br.goal_satisfied
                    )
                });
                assert_eq!(f.step, Some(want), "{domain}/{problem}: {}", f.reason);
                messages.push_str(&format!(
                    "{domain}/{problem}: step {want} at t={}: {}\n",
                    f.time, f.reason
                ));
            }
        }
    }
    insta::assert_snapshot!(snapshot, messages);
}

#[test]
fn bad_delta_is_rejected() {
    let (d, p) = load(&own(), "rover", "p01");
    let plan = parse_plan("0: (depart)\n", "p").unwrap_or_default();
    for delta in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let r = validate_plan(&d, &p, &plan, delta);
        assert!(
            r.error.as_deref().is_some_and(|e| e.contains("Δt")),
            "{delta}"
        );
        assert!(!r.is_valid());
    }
}

#[test]
fn initial_fluent_can_be_changed_after_grounding() {
    // rover: `max_acc` is static; keep it as a fluent so it can be changed.
    let (d, p) = load(&own(), "rover", "p01");
    let opts = GroundOptions {
        keep_fluents: vec!["max_acc".to_string()],
        ..GroundOptions::default()
    };
    let mut g = ground(&d, &p, &opts).unwrap_or_else(|e| panic!("{e}"));
    let id = g.fluent_id("max_acc", &[]).unwrap_or(u32::MAX);
    assert_eq!(g.init.fluent(id), 1.0);
    let thr = g.action_index("throttle", &[]).unwrap_or(usize::MAX);
    let mut s = g.init.clone();
    let acc = g.fluent_id("acc", &[]).unwrap_or(u32::MAX);
    s.fluents[acc as usize] = 1.0;
    let moving = g.atom_id("moving", &[]).unwrap_or(u32::MAX);
    s.set_atom(moving, true);
    assert!(!g.holds(&g.actions[thr].precondition, &s));
    assert!(g.set_initial_fluent(id, 5.0));
    s.fluents[id as usize] = g.init.fluent(id);
    assert!(g.holds(&g.actions[thr].precondition, &s));
    // Without the option, the static function is folded away.
    let g2 = ground(&d, &p, &GroundOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    assert!(g2.fluent_id("max_acc", &[]).is_none());
    assert_eq!(g2.value_of(&g2.init, "max_acc", &[]), Some(1.0));
}

/// The project's own PDDL+ domains with hand-checked plans (tests/data/pddl/own).
fn own() -> std::path::PathBuf {
    repo_root().join("tests/data/pddl/own")
}

/// Prints plans found by a small BFS (used to derive the committed plans).
#[test]
#[ignore]
fn find_benchmark_plans() {
    let cases: &[(&str, &str, f64, usize, u64)] = &[
        ("car", "p01", 1.0, 200_000, 30),
        ("descent", "p01", 1.0, 500_000, 40),
        ("convoys", "p01", 1.0, 200_000, 30),
        ("cartpole", "p01", 0.02, 300_000, 30),
        ("vending-machine", "p01", 0.1, 200_000, 80),
        ("car", "p02", 1.0, 400_000, 30),
        ("convoys", "p05", 1.0, 200_000, 30),
        ("sleeping-beauty", "p02", 1.0, 10_000, 20),
        ("solar-rover", "p02", 1.0, 200_000, 120),
        ("linear-generator-processes", "p02", 10.0, 200_000, 120),
    ];
    let Some(root) = benchmarks_dir("pddl::plans::find_benchmark_plans") else {
        return;
    };
    for &(domain, problem, delta, max_nodes, max_steps) in cases {
        let (d, p) = load(&root, domain, problem);
        let g = ground(&d, &p, &GroundOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        match super::search::bfs(&g, delta, max_nodes, max_steps) {
            Some(plan) => println!("== {domain}/{problem} delta {delta}\n{}", print_plan(&plan)),
            None => println!("== {domain}/{problem}: not found"),
        }
    }
}
