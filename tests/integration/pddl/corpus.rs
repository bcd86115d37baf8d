//! Every `.pddl` file of the shared benchmarks and of `domains/` parses, passes the checks
//! and round-trips through the printer.

use super::{benchmarks_dir, dino_dir, pddl_files, repo_root};
use hydra_exp::pddl::check::{check_domain, check_problem, has_errors, CheckOptions};
use hydra_exp::pddl::error::render_all;
use hydra_exp::pddl::print::{print_domain, print_problem};
use hydra_exp::pddl::{parse_file, Domain, PddlFile};
use std::path::{Path, PathBuf};

pub(super) fn load(path: &Path) -> PddlFile {
    let bytes = std::fs::read(path).unwrap_or_default();
    match parse_file(&bytes, &path.display().to_string()) {
        Ok(f) => f,
        Err(e) => panic!("{}", e.render(&String::from_utf8_lossy(&bytes))),
    }
}

/// Domain for a problem file: a domain file in the same folder (or its parent) whose name
/// matches the problem's `(:domain X)`; else `domain.pddl` there; else the only domain.
/// The benchmarks keep `domain.pddl` next to the problems (and some problems name another
/// domain on purpose, see PROVENANCE.md), so the fallback matters.
pub(super) fn domain_for(problem: &Path, wanted: &str) -> Option<Domain> {
    let mut dir = problem.parent();
    for _ in 0..2 {
        let d = dir?;
        let mut candidates: Vec<Domain> = Vec::new();
        for p in pddl_files_flat(d) {
            if let PddlFile::Domain(dom) = load(&p) {
                if dom.name.text == wanted {
                    return Some(dom);
                }
                if p.file_name().is_some_and(|n| n == "domain.pddl") {
                    candidates.insert(0, dom);
                } else {
                    candidates.push(dom);
                }
            }
        }
        if let Some(first) = candidates.into_iter().next() {
            return Some(first);
        }
        dir = d.parent();
    }
    None
}

fn pddl_files_flat(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| rd.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    v.retain(|p| p.extension().is_some_and(|x| x == "pddl"));
    v.sort();
    v
}

fn is_domain_text(t: &str) -> bool {
    let squashed: String = t
        .to_lowercase()
        .lines()
        .map(|l| l.split(';').next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join(" ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    squashed.contains("(define (domain")
}

/// Every PDDL file of the benchmark corpora (those present: absent ones are reported as
/// SKIPPED for `test`), of domains/ and of the PDDL corpora under tests/data, and whether
/// both benchmark corpora were there.
fn all_files(test: &str) -> (Vec<PathBuf>, bool) {
    let mut files = Vec::new();
    let corpora = [benchmarks_dir(test), dino_dir(test)];
    let both = corpora.iter().all(Option::is_some);
    for dir in corpora.into_iter().flatten() {
        files.extend(pddl_files(&dir));
    }
    files.extend(pddl_files(&repo_root().join("domains")));
    for own in ["tests/data/pddl/durative", "tests/data/planner"] {
        files.extend(pddl_files(&repo_root().join(own)));
    }
    (files, both)
}

#[test]
fn benchmark_folder_is_found() {
    let Some(dir) = benchmarks_dir("pddl::corpus::benchmark_folder_is_found") else {
        return;
    };
    assert!(
        pddl_files(&dir).len() >= 60,
        "benchmarks not found at {}",
        dir.display()
    );
}

#[test]
fn every_file_parses_checks_and_round_trips() {
    let (files, corpora) = all_files("pddl::corpus::every_file_parses_checks_and_round_trips");
    let mut domains = 0;
    let mut problems = 0;
    for path in &files {
        let text = std::fs::read_to_string(path).unwrap_or_default();
        match load(path) {
            PddlFile::Domain(d) => {
                assert!(is_domain_text(&text), "{} misidentified", path.display());
                domains += 1;
                let diags = check_domain(&d, CheckOptions::default());
                assert!(!has_errors(&diags), "{}", render_all(&diags, &text));
                let printed = print_domain(&d);
                let again = match parse_file(printed.as_bytes(), "printed") {
                    Ok(PddlFile::Domain(d2)) => d2,
                    other => panic!("{}: reprint failed: {other:?}\n{printed}", path.display()),
                };
                assert_eq!(d, again, "{} does not round-trip", path.display());
            }
            PddlFile::Problem(p) => {
                problems += 1;
                let Some(d) = domain_for(path, &p.domain_name.text) else {
                    panic!("no domain found for {}", path.display());
                };
                let diags = check_problem(&d, &p, CheckOptions::default());
                assert!(!has_errors(&diags), "{}", render_all(&diags, &text));
                let printed = print_problem(&p);
                let again = match parse_file(printed.as_bytes(), "printed") {
                    Ok(PddlFile::Problem(p2)) => p2,
                    other => panic!("{}: reprint failed: {other:?}\n{printed}", path.display()),
                };
                assert_eq!(p, again, "{} does not round-trip", path.display());
            }
        }
    }
    // The project's own files alone hold a dozen domains and as many problems.
    let (min_domains, min_problems) = if corpora { (20, 60) } else { (8, 8) };
    assert!(
        domains >= min_domains && problems >= min_problems,
        "{domains} domains, {problems} problems"
    );
}

#[test]
fn domain_name_mismatch_is_a_warning_and_optionally_an_error() {
    let dir = repo_root().join("tests/data/planner");
    let PddlFile::Domain(d) = load(&dir.join("tank-domain.pddl")) else {
        panic!("tank domain")
    };
    let other = "(define (problem t) (:domain reservoir) (:init (= (level) 0)) (:goal (closed)))";
    let Ok(PddlFile::Problem(p)) = parse_file(other.as_bytes(), "other.pddl") else {
        panic!("the problem naming another domain reads")
    };
    let lenient = check_problem(&d, &p, CheckOptions::default());
    assert!(!has_errors(&lenient));
    assert!(lenient
        .iter()
        .any(|x| x.message.contains("names domain `reservoir`")));
    let strict = check_problem(
        &d,
        &p,
        CheckOptions {
            strict_domain_name: true,
            ..CheckOptions::default()
        },
    );
    assert!(has_errors(&strict));
}

const ALL_SYNTAX: &str = "
(define (domain All-Syntax)
  (:requirements :adl :fluents :time :equality)
  (:types thing - object box ball - thing)
  (:constants home - (either box ball) Origin)
  (:predicates (in ?x - ball ?b - box) (Empty ?b) (flag))
  (:functions (weight ?x - thing) - number (total) (ratio ?a ?b))
  (:action pack :parameters (?x - ball ?b - box)
    :precondition (and (not (= ?x ?b)) (imply (flag) (empty ?b))
                       (exists (?y - ball) (not (in ?y ?b)))
                       (forall (?z - box) (or (empty ?z) (not (in ?x ?z))))
                       (<= (+ (weight ?x) (weight ?b) 1.5e-3) 100))
    :effect (and (in ?x ?b) (not (empty ?b))
                 (forall (?z - box) (when (in ?x ?z) (not (in ?x ?z))))
                 (scale-up (total) 2) (scale-down (ratio ?x ?b) (- 3))
                 (increase (total) (* (/ (weight ?x) 4 2) (- (total) 1 2)))))
  (:process grow :parameters ()
    :precondition (flag)
    :effect (increase (total) (* #T -0.5)))
  (:event stop :parameters () :precondition (> (total) 1e6) :effect (not (flag))))";

#[test]
fn printer_round_trips_every_construct() {
    let d = match parse_file(ALL_SYNTAX.as_bytes(), "all.pddl") {
        Ok(PddlFile::Domain(d)) => d,
        other => panic!("{other:?}"),
    };
    let printed = print_domain(&d);
    let again = match parse_file(printed.as_bytes(), "printed") {
        Ok(PddlFile::Domain(d2)) => d2,
        other => panic!("{other:?}\n{printed}"),
    };
    assert_eq!(d, again, "{printed}");
    // Printing is a fixed point after one round.
    assert_eq!(printed, print_domain(&again));
    assert_eq!(d.name.text, "all-syntax");
    let problem = "(define (problem P) (:domain all-syntax) (:objects b1 - box x1 - ball)
        (:init (empty b1) (= (weight x1) 2) (= (weight b1) 1) (= (weight home) 1) (= (total) 0))
        (:goal (and (in x1 b1) (>= (total) -1)))
        (:metric maximize (- (total) (* 2 (total-time)))))";
    let p = match parse_file(problem.as_bytes(), "p.pddl") {
        Ok(PddlFile::Problem(p)) => p,
        other => panic!("{other:?}"),
    };
    let again = match parse_file(print_problem(&p).as_bytes(), "printed") {
        Ok(PddlFile::Problem(p2)) => p2,
        other => panic!("{other:?}"),
    };
    assert_eq!(p, again);
    let mut diags = check_domain(&d, CheckOptions::default());
    diags.extend(check_problem(&d, &p, CheckOptions::default()));
    assert!(!has_errors(&diags), "{}", render_all(&diags, ALL_SYNTAX));
    let g = hydra_exp::pddl::ground(&d, &p, &hydra_exp::pddl::GroundOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    // `home` is a box-or-ball constant: pack ranges over {x1, home} × {b1, home}, minus
    // (home, home), which `(not (= ?x ?b))` excludes.
    assert_eq!(
        g.actions.len(),
        3,
        "{:?}",
        g.actions
            .iter()
            .map(|a| a.display_name())
            .collect::<Vec<_>>()
    );
}
