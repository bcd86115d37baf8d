//! Published PDDL+ dialects (issue #34): each construct of `pddl::dialect` read from a
//! small domain under `tests/data/pddl/dialects/`, accepted with its warning, refused under
//! strict checking and printed back in standard form; the power operator planned and
//! validated; ENHSP's global state constraints honoured by the search and the validator;
//! and the exact warnings of every file of the shared benchmarks.

use super::corpus::{domain_for, load};
use super::{benchmarks_dir, dino_dir, pddl_files, repo_root};
use hydra_exp::pddl::check::{check_domain, check_problem, CheckOptions};
use hydra_exp::pddl::dialect::Dialect;
use hydra_exp::pddl::plan::parse_plan;
use hydra_exp::pddl::print::print_domain;
use hydra_exp::pddl::validate::validate_plan;
use hydra_exp::pddl::{Diagnostic, Domain, ErrorKind, PddlFile, Problem, Severity};
use hydra_exp::planner::{Outcome, PlanOptions, Planner, SearchKind};
use std::path::PathBuf;

fn data(name: &str) -> PathBuf {
    repo_root().join("tests/data/pddl/dialects").join(name)
}

fn domain(name: &str) -> Domain {
    match load(&data(name)) {
        PddlFile::Domain(d) => d,
        PddlFile::Problem(_) => panic!("{name} is a problem"),
    }
}

fn problem(name: &str) -> Problem {
    match load(&data(name)) {
        PddlFile::Problem(p) => p,
        PddlFile::Domain(_) => panic!("{name} is a domain"),
    }
}

fn dialect_diags(diags: &[Diagnostic]) -> Vec<&Diagnostic> {
    diags
        .iter()
        .filter(|d| d.kind == ErrorKind::Dialect)
        .collect()
}

/// One construct: its file, the one warning it gets (line, column, message), and a piece of
/// the standard form the printer writes for it.
struct Case {
    file: &'static str,
    /// For a problem file, its domain file.
    domain: Option<&'static str>,
    construct: Dialect,
    at: (u32, u32),
    warning: &'static str,
    printed: &'static str,
}

const CASES: [Case; 7] = [
    Case {
        domain: None,
        file: "spaced-variable.pddl",
        construct: Dialect::SpacedVariable,
        at: (5, 25),
        warning: "whitespace between `?` and a variable's name: `? g` (standard form: `?name`, with no space); 2 more in this file",
        printed: "(running ?g - gen)",
    },
    Case {
        domain: None,
        file: "glued-dash.pddl",
        construct: Dialect::GluedDash,
        at: (4, 16),
        warning: "a typed list with no space after `-`: `-object` (standard form: `- type`, with a space); 4 more in this file",
        printed: "(full ?a - tank)",
    },
    Case {
        domain: None,
        file: "bare-function.pddl",
        construct: Dialect::BareFunction,
        at: (7, 22),
        warning: "a 0-ary function written without parentheses: `soc` (standard form: `(f)`); 1 more in this file",
        printed: "(decrease (soc) (* #t (- (demand) (supply))))",
    },
    Case {
        domain: None,
        file: "power.pddl",
        construct: Dialect::Power,
        at: (17, 48),
        warning: "the power operator `^` (an ENHSP extension): `(^ (height ?a) 0.5)` (standard form: none in PDDL+ (integer powers can be written as products); printed as `(^ x n)`); 2 more in this file",
        printed: "(^ (height ?a) 0.5)",
    },
    Case {
        domain: None,
        file: "constraint/corridor-domain.pddl",
        construct: Dialect::GlobalConstraint,
        at: (11, 3),
        warning: "an ENHSP global state constraint `(:constraint …)`: `(:constraint avoid-heat …)` (standard form: none in PDDL+ (PDDL 3 writes `(:constraints (always F))`); printed in ENHSP's form)",
        printed: "(:constraint avoid-heat\n    :parameters (?c - cell)\n    :condition (not (and (at ?c) (hot ?c))))",
    },
    Case {
        domain: None,
        file: "unknown-requirement.pddl",
        construct: Dialect::UnknownRequirement,
        at: (3, 26),
        warning: "an unknown requirement flag: `:hybrid` (standard form: leave the flag out; it is ignored)",
        printed: "(:requirements :typing :fluents)",
    },
    Case {
        domain: Some("unknown-requirement.pddl"),
        file: "negated-init.pddl",
        construct: Dialect::NegatedInit,
        at: (5, 10),
        warning: "a negated literal in `:init`: `(not (lit hall))` (standard form: leave it out (closed world: what is not listed is false); it is ignored)",
        printed: "(:init)",
    },
];

/// The diagnostics of a case's file (a domain, or a problem against its domain), and its
/// printed text parsed again and checked likewise.
fn check_case(c: &Case, opts: CheckOptions) -> Vec<Diagnostic> {
    match c.domain {
        None => check_domain(&domain(c.file), opts),
        Some(d) => check_problem(&domain(d), &problem(c.file), opts),
    }
}

fn reprint_case(c: &Case) -> (String, Vec<Diagnostic>) {
    use hydra_exp::pddl::print::print_problem;
    let reparse = |t: &str| hydra_exp::pddl::parse_file(t.as_bytes(), "printed");
    match c.domain {
        None => {
            let d = domain(c.file);
            let printed = print_domain(&d);
            let again = match reparse(&printed) {
                Ok(PddlFile::Domain(d2)) => d2,
                other => panic!("{}: {other:?}\n{printed}", c.file),
            };
            assert_eq!(d, again, "{}", c.file);
            let diags = check_domain(&again, CheckOptions::default());
            (printed, diags)
        }
        Some(dn) => {
            let p = problem(c.file);
            let printed = print_problem(&p);
            let again = match reparse(&printed) {
                Ok(PddlFile::Problem(p2)) => p2,
                other => panic!("{}: {other:?}\n{printed}", c.file),
            };
            assert_eq!(p, again, "{}", c.file);
            let diags = check_problem(&domain(dn), &again, CheckOptions::default());
            (printed, diags)
        }
    }
}

#[test]
fn every_construct_has_a_case() {
    for c in Dialect::ALL {
        assert!(CASES.iter().any(|k| k.construct == c), "{c:?} has no case");
    }
}

#[test]
fn each_construct_is_accepted_with_its_warning() {
    for c in &CASES {
        let diags = check_case(c, CheckOptions::default());
        assert!(
            diags.iter().all(|x| x.severity == Severity::Warning),
            "{}: {diags:?}",
            c.file
        );
        let found = dialect_diags(&diags);
        assert_eq!(found.len(), 1, "{}: {found:?}", c.file);
        assert_eq!(found[0].message, c.warning, "{}", c.file);
        assert_eq!((found[0].span.line, found[0].span.col), c.at, "{}", c.file);
        assert_eq!(found[0].severity, Severity::Warning);
    }
}

#[test]
fn each_construct_is_refused_when_strict() {
    let strict_dialect = CheckOptions {
        strict_dialect: true,
        ..CheckOptions::default()
    };
    for opts in [strict_dialect, CheckOptions::strict()] {
        for c in &CASES {
            let diags = check_case(c, opts);
            let found = dialect_diags(&diags);
            assert_eq!(found.len(), 1, "{}: {found:?}", c.file);
            assert_eq!(found[0].severity, Severity::Error, "{}", c.file);
            assert_eq!(found[0].message, c.warning, "{}", c.file);
        }
    }
}

#[test]
fn each_construct_prints_in_standard_form() {
    for c in &CASES {
        let (printed, diags) = reprint_case(c);
        assert!(
            printed.contains(c.printed),
            "{}: `{}` not in\n{printed}",
            c.file,
            c.printed
        );
        // The printed text is standard, except for ENHSP's two extensions (no standard
        // form): they are warned about again.
        let left: Vec<Dialect> = dialect_diags(&diags)
            .iter()
            .map(|x| match x.message.split(':').next() {
                Some(m) if m.starts_with("the power") => Dialect::Power,
                Some(m) if m.starts_with("an ENHSP") => Dialect::GlobalConstraint,
                _ => c.construct,
            })
            .collect();
        let expect: Vec<Dialect> = match c.construct {
            Dialect::Power | Dialect::GlobalConstraint => vec![c.construct],
            _ => vec![],
        };
        assert_eq!(left, expect, "{}\n{printed}", c.file);
    }
}

#[test]
fn missing_requirements_warn_and_are_errors_when_strict() {
    let text = "(define (domain d) (:requirements :strips)
        (:functions (x))
        (:action a :parameters () :precondition (> (x) 0) :effect (increase (x) 1)))";
    let d = match hydra_exp::pddl::parse_file(text.as_bytes(), "d.pddl") {
        Ok(PddlFile::Domain(d)) => d,
        other => panic!("{other:?}"),
    };
    let lenient = check_domain(&d, CheckOptions::default());
    assert!(!lenient.is_empty());
    assert!(lenient.iter().all(|x| x.severity == Severity::Warning
        && x.kind == ErrorKind::Requirement
        && x.message.contains(":numeric-fluents or :fluents")));
    let strict = check_domain(&d, CheckOptions::strict());
    assert!(strict.iter().all(|x| x.severity == Severity::Error));
    assert_eq!(strict.len(), lenient.len());
}

fn plan_with(d: &Domain, p: &Problem, search: SearchKind, delta: f64) -> hydra_exp::pddl::Plan {
    let planner = Planner::from_model(d, p, &Default::default()).expect("grounds");
    let opts = PlanOptions {
        delta,
        search,
        ..PlanOptions::default()
    };
    match planner.plan(&opts).expect("plans").outcome {
        Outcome::Solved(found) => found.plan,
        other => panic!("not solved: {other:?}"),
    }
}

#[test]
fn power_plans_and_validates() {
    let d = domain("power.pddl");
    let p = problem("power-problem.pddl");
    let plan = plan_with(&d, &p, SearchKind::Bfs, 1.0);
    // Torricelli with Euler steps of 1: h = 9, 6, 3.55, 1.67; the reading needs h² ≤ 4.
    let steps: Vec<(f64, &str)> = plan
        .steps
        .iter()
        .map(|s| (s.time, s.name.as_str()))
        .collect();
    assert_eq!(steps, [(0.0, "open-valve"), (3.0, "take-reading")]);
    let r = validate_plan(&d, &p, &plan, 1.0);
    assert!(r.is_valid(), "{:?} {:?}", r.error, r.failure);
    // One step earlier, h² = 12.6 > 4.
    let early = parse_plan("0: (open-valve t1)\n2: (take-reading t1)\n", "early.plan")
        .expect("plan parses");
    let r = validate_plan(&d, &p, &early, 1.0);
    let reason = r.failure.map(|f| f.reason).unwrap_or_default();
    assert!(
        reason.contains("(<= (^ (height t1) 2) 4) is false"),
        "{reason}"
    );
}

#[test]
fn global_constraint_makes_the_search_take_the_longer_plan() {
    let d = domain("constraint/corridor-domain.pddl");
    let p = problem("constraint/corridor.pddl");
    let mut free = d.clone();
    free.constraints.clear();
    let names = |plan: &hydra_exp::pddl::Plan| -> Vec<String> {
        plan.steps
            .iter()
            .map(|s| format!("({} {})", s.name, s.args.join(" ")))
            .collect()
    };
    for search in [SearchKind::Bfs, SearchKind::Gbfs, SearchKind::Astar] {
        let short = plan_with(&free, &p, search, 1.0);
        assert_eq!(names(&short), ["(move a b)", "(move b d)"], "{search:?}");
        let long = plan_with(&d, &p, search, 1.0);
        assert_eq!(
            names(&long),
            ["(move a c)", "(move c e)", "(move e d)"],
            "{search:?}"
        );
        assert!(validate_plan(&d, &p, &long, 1.0).is_valid());
    }
}

#[test]
fn validator_refuses_a_plan_that_violates_a_global_constraint() {
    let d = domain("constraint/corridor-domain.pddl");
    let p = problem("constraint/corridor.pddl");
    let text = std::fs::read_to_string(data("constraint/corridor-short.plan")).unwrap_or_default();
    let plan = parse_plan(&text, "corridor-short.plan").expect("plan parses");
    let r = validate_plan(&d, &p, &plan, 1.0);
    let f = r.failure.expect("refused");
    assert_eq!(f.step, Some(0));
    assert_eq!(f.time, 0.0);
    assert_eq!(
        f.reason,
        "global constraint `(avoid-heat b)` is violated after `(move a b)`: (at b) is true"
    );
    // Without the constraint the same plan is valid.
    let mut free = d.clone();
    free.constraints.clear();
    assert!(validate_plan(&free, &p, &plan, 1.0).is_valid());
}

#[test]
fn global_constraint_is_checked_while_time_passes() {
    let d = domain("constraint/kettle-domain.pddl");
    let p = problem("constraint/kettle.pddl");
    let read = |name: &str| {
        let text = std::fs::read_to_string(data(name)).unwrap_or_default();
        parse_plan(&text, name).expect("plan parses")
    };
    let r = validate_plan(&d, &p, &read("constraint/kettle-on-time.plan"), 1.0);
    assert!(r.is_valid(), "{:?}", r.failure);
    let r = validate_plan(&d, &p, &read("constraint/kettle-late.plan"), 1.0);
    let f = r.failure.expect("refused");
    assert_eq!((f.step, f.time), (None, 9.0));
    assert_eq!(
        f.reason,
        "global constraint `below-boiling` is violated after time passed: (<= (temp) 100) is false: 110 vs 100"
    );
    // The planner's plan keeps below boiling and validates.
    let plan = plan_with(&d, &p, SearchKind::Bfs, 1.0);
    assert!(validate_plan(&d, &p, &plan, 1.0).is_valid());
}

#[test]
fn initial_state_violating_a_constraint_has_no_plan() {
    let d = domain("constraint/corridor-domain.pddl");
    let text = "(define (problem hot-start) (:domain corridor) (:objects a d - cell)
        (:init (at a) (hot a) (link a d)) (:goal (at d)))";
    let p = match hydra_exp::pddl::parse_file(text.as_bytes(), "p.pddl") {
        Ok(PddlFile::Problem(p)) => p,
        other => panic!("{other:?}"),
    };
    let planner = Planner::from_model(&d, &p, &Default::default()).expect("grounds");
    let r = planner.plan(&PlanOptions::default()).expect("plans");
    assert!(matches!(r.outcome, Outcome::Unsolvable), "{:?}", r.outcome);
    let plan = parse_plan("0: (move a d)\n", "p.plan").expect("plan parses");
    let f = validate_plan(&d, &p, &plan, 1.0).failure.expect("refused");
    assert_eq!((f.step, f.time), (None, 0.0));
    assert!(f.reason.contains("in the initial state"), "{}", f.reason);
}

/// The warnings of every file of the shared benchmarks, by path under `../shared/benchmarks`
/// (`*` stands for any part of a file name): `line:col message`, in position order. A file
/// no row matches gets no warning. Each is deserved: DiNo's bare 0-ary functions and
/// negated `:init` literals, problems that name another domain (PROVENANCE.md), and `not` /
/// `or` used without their requirement flags.
const BENCHMARK_WARNINGS: &[(&str, &[&str])] = &[
    (
        "pddlplus/cartpole/domain.pddl",
        &[
            "103:11 `or` needs requirement :disjunctive-preconditions (not declared in `:requirements`)",
            "117:11 `or` needs requirement :disjunctive-preconditions (not declared in `:requirements`)",
        ],
    ),
    (
        "pddlplus/descent/p*.pddl",
        &["3:11 problem names domain `descent` but the domain is `car`"],
    ),
    (
        "pddlplus/solar-rover/p*.pddl",
        &["2:10 problem names domain `generator` but the domain is `generator2`"],
    ),
    (
        "pddlplus/vending-machine/domain.pddl",
        &[
            "29:20 `not` in a condition needs requirement :negative-preconditions or :disjunctive-preconditions (not declared in `:requirements`)",
            "37:47 `not` in a condition needs requirement :negative-preconditions or :disjunctive-preconditions (not declared in `:requirements`)",
        ],
    ),
    (
        "pddlplus-dino/1D-powered-descent/descent.pddl",
        &["29:44 a 0-ary function written without parentheses: `q` (standard form: `(f)`)"],
    ),
    (
        "pddlplus-dino/1D-powered-descent/prob_earth*.pddl",
        &[
            "2:11 problem names domain `descent` but the domain is `car`",
            "4:6 a 0-ary function written without parentheses: `d_final` (standard form: `(f)`); 9 more in this file",
        ],
    ),
    (
        "pddlplus-dino/car/prob*.pddl",
        &[
            "3:12 a negated literal in `:init`: `(not (engineblown))` (standard form: leave it out (closed world: what is not listed is false); it is ignored)",
            "9:16 a 0-ary function written without parentheses: `d` (standard form: `(f)`); 2 more in this file",
        ],
    ),
    (
        "pddlplus-dino/linear-generator/prob*.pddl",
        &["2:14 problem names domain `generator` but the domain is `generator2`"],
    ),
    (
        "pddlplus-dino/non-linear-solar-rover/prob*.pddl",
        &["2:10 problem names domain `generator` but the domain is `generator2`"],
    ),
    (
        "pddlplus-dino/solar-rover/prob*.pddl",
        &["2:10 problem names domain `generator` but the domain is `generator2`"],
    ),
];

/// `pattern` with `*` matching any run of characters other than `/`.
fn matches(pattern: &str, path: &str) -> bool {
    let mut parts = pattern.split('*');
    let Some(first) = parts.next() else {
        return pattern == path;
    };
    let Some(mut rest) = path.strip_prefix(first) else {
        return false;
    };
    let parts: Vec<&str> = parts.collect();
    for (i, part) in parts.iter().enumerate() {
        let last = i + 1 == parts.len();
        let found = if last {
            rest.ends_with(part).then(|| rest.len() - part.len())
        } else {
            rest.find(part)
        };
        match found {
            Some(at) if !rest[..at].contains('/') => rest = &rest[at + part.len()..],
            _ => return false,
        }
    }
    rest.is_empty()
}

#[test]
fn benchmark_files_get_exactly_their_warnings() {
    let test = "pddl::dialects::benchmark_files_get_exactly_their_warnings";
    let (Some(nyx), Some(dino)) = (benchmarks_dir(test), dino_dir(test)) else {
        return;
    };
    let root = nyx
        .parent()
        .map(std::path::Path::to_path_buf)
        .unwrap_or_default();
    let mut files = pddl_files(&nyx);
    files.extend(pddl_files(&dino));
    assert!(files.len() >= 100, "{} files", files.len());
    let mut wrong = String::new();
    let mut used = vec![false; BENCHMARK_WARNINGS.len()];
    for path in &files {
        let diags = match load(path) {
            PddlFile::Domain(d) => check_domain(&d, CheckOptions::default()),
            PddlFile::Problem(p) => {
                let Some(d) = domain_for(path, &p.domain_name.text) else {
                    panic!("no domain for {}", path.display());
                };
                check_problem(&d, &p, CheckOptions::default())
            }
        };
        let got: Vec<String> = diags
            .iter()
            .map(|x| format!("{}:{} {}", x.span.line, x.span.col, x.message))
            .collect();
        let rel = path
            .strip_prefix(&root)
            .unwrap_or(path)
            .display()
            .to_string();
        let rows: Vec<usize> = (0..BENCHMARK_WARNINGS.len())
            .filter(|&i| matches(BENCHMARK_WARNINGS[i].0, &rel))
            .collect();
        assert!(rows.len() <= 1, "{rel} matches several rows");
        let want: Vec<String> = rows
            .first()
            .map(|&i| {
                used[i] = true;
                BENCHMARK_WARNINGS[i]
                    .1
                    .iter()
                    .map(|w| w.to_string())
                    .collect()
            })
            .unwrap_or_default();
        if got != want {
            wrong.push_str(&format!("    ({rel:?}, &{got:#?}),\n"));
        }
    }
    assert!(wrong.is_empty(), "files whose warnings differ:\n{wrong}");
    for (i, u) in used.iter().enumerate() {
        assert!(u, "row {:?} matches no file", BENCHMARK_WARNINGS[i].0);
    }
}

#[test]
fn cli_warns_by_default_and_refuses_when_strict() {
    let d = data("power.pddl").display().to_string();
    let p = data("power-problem.pddl").display().to_string();
    let (code, out, err) = crate::pipeline::hydra(&["plan", &d, &p, "--search", "bfs"]);
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(
        err.contains("power.pddl:17:48: warning: the power operator"),
        "{err}"
    );
    assert!(out.contains("3: (take-reading t1)"), "{out}");
    let (code, out, err) = crate::pipeline::hydra(&["plan", &d, &p, "--strict"]);
    assert_eq!(code, 2, "{out}\n{err}");
    assert!(
        err.contains("power.pddl:17:48: error: the power operator"),
        "{err}"
    );
    let dir = std::env::temp_dir().join(format!("hydra-dialects-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let plan = dir.join("power.plan");
    std::fs::write(&plan, "0: (open-valve t1)\n3: (take-reading t1)\n").expect("write plan");
    let plan = plan.display().to_string();
    let (code, out, err) = crate::pipeline::hydra(&["plan", "--validate", &plan, &d, &p]);
    assert_eq!(code, 0, "{out}\n{err}");
    let (code, _, err) = crate::pipeline::hydra(&["plan", "--validate", &plan, &d, &p, "--strict"]);
    assert_eq!(code, 2, "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn power_and_constraints_in_durative_actions() {
    let d = domain("durative/heater-domain.pddl");
    let p = problem("durative/heater.pddl");
    let text = std::fs::read_to_string(data("durative/heater-fast.plan")).unwrap_or_default();
    let fast = parse_plan(&text, "heater-fast.plan").expect("plan parses");
    let mut free = d.clone();
    free.constraints.clear();
    // Without the cap the fast heater is a plan: (temp) = 0, 1, 5, 41.
    let r = validate_plan(&free, &p, &fast, 1.0);
    assert!(r.is_valid(), "{:?}", r.failure);
    let f = validate_plan(&d, &p, &fast, 1.0).failure.expect("refused");
    assert_eq!((f.step, f.time), (None, 3.0));
    assert_eq!(
        f.reason,
        "global constraint `cap` is violated after time passed: (<= (temp) 20) is false: 41 vs 20"
    );
    // The planner keeps to the cap: the slow heater.
    let planner = Planner::from_model(&d, &p, &Default::default()).expect("grounds");
    let Outcome::Solved(found) = planner
        .plan(&PlanOptions::default())
        .expect("plans")
        .outcome
    else {
        panic!("not solved");
    };
    let plan = hydra_exp::pddl::durative::collapse_plan(&d, &found.plan);
    let names: Vec<&str> = plan.steps.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["heat-slow"]);
    assert!(validate_plan(&d, &p, &plan, 1.0).is_valid());
}
