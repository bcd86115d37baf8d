//! Durative actions end to end on `tests/data/pddl/durative/` (a domain with every
//! construct: fixed and bounded durations, `?duration` in effects, at start / over all /
//! at end conditions and effects, continuous `#t` effects; a problem with a timed and a
//! negated initial literal): parse/print round trip, checks, a valid plan, one refused
//! plan per construct with the reason it is refused, the planner's plans on DiNo's suite
//! checked by the validator, and errors for misplaced constructs.

use super::{dino_dir, repo_root};
use hydra_exp::pddl::check::{check_domain, check_problem, has_errors, CheckOptions};
use hydra_exp::pddl::error::Severity;
use hydra_exp::pddl::plan::parse_plan;
use hydra_exp::pddl::print::{print_domain, print_problem};
use hydra_exp::pddl::validate::validate_plan;
use hydra_exp::pddl::{parse_domain, parse_problem, Domain, Problem};
use hydra_exp::planner::{Outcome, PlanOptions, Planner};
use std::path::{Path, PathBuf};

fn data() -> PathBuf {
    repo_root().join("tests/data/pddl/durative")
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn domain_at(path: &Path) -> Domain {
    let t = read(path);
    parse_domain(&t, &path.display().to_string()).unwrap_or_else(|e| panic!("{}", e.render(&t)))
}

fn problem_at(path: &Path) -> Problem {
    let t = read(path);
    parse_problem(&t, &path.display().to_string()).unwrap_or_else(|e| panic!("{}", e.render(&t)))
}

fn workshop(problem: &str) -> (Domain, Problem) {
    (
        domain_at(&data().join("domain.pddl")),
        problem_at(&data().join(problem)),
    )
}

#[test]
fn every_construct_round_trips_and_checks() {
    let (d, p) = workshop("problem.pddl");
    assert_eq!(d.durative_actions.len(), 2);
    let bake = &d.durative_actions[0];
    assert_eq!(
        (bake.duration.len(), bake.condition.len(), bake.effect.len()),
        (1, 5, 6)
    );
    let again = parse_domain(&print_domain(&d), "printed").expect("printed domain parses");
    assert_eq!(d, again);
    let again = parse_problem(&print_problem(&p), "printed").expect("printed problem parses");
    assert_eq!(p, again);
    assert!(!has_errors(&check_domain(&d, CheckOptions::default())));
    let pd = check_problem(&d, &p, CheckOptions::default());
    assert!(!has_errors(&pd), "{pd:?}");
    // The negated initial literal is accepted with a warning.
    assert!(pd
        .iter()
        .any(|x| x.severity == Severity::Warning && x.message.contains("negated literal")));
}

#[test]
fn the_valid_plan_is_valid() {
    let (d, p) = workshop("problem.pddl");
    let t = read(&data().join("valid.plan"));
    let plan = parse_plan(&t, "valid.plan").expect("plan parses");
    let r = validate_plan(&d, &p, &plan, 1.0);
    assert!(r.is_valid(), "{:?} {:?}", r.error, r.failure);
    assert_eq!(r.end_time, 8.0);
    // Heat rose by 2/s for 4 s, then fell by 1/s for 2 s: the continuous effects applied.
    let g = r.grounded.as_ref().expect("grounded model");
    let last = &r.trajectory.last().expect("trajectory").state;
    assert_eq!(g.value_of(last, "heat", &["m1"]), Some(6.0));
    assert_eq!(g.value_of(last, "work", &[]), Some(20.0));
    assert_eq!(g.value_of(last, "hours", &[]), Some(4.0));
}

/// Each file in `bad/` breaks one construct; the validator must refuse it for that reason.
#[test]
fn one_invalid_plan_per_construct_is_refused() {
    let cases: &[(&str, &str)] = &[
        ("at-start-condition", "at the start of `(bake m1)`"),
        ("timed-literal", "(open) is false"),
        (
            "over-all-condition",
            "an `over all` condition of `bake` does not hold",
        ),
        ("at-end-condition", "at the end of `(cool m1)`"),
        ("duration-equality", "(= ?duration 4) is false: 3 vs 4"),
        ("duration-upper-bound", "(<= ?duration 3) is false: 4 vs 3"),
        ("duration-lower-bound", "(>= ?duration 1) is false: 0 vs 1"),
        (
            "at-start-effect",
            "precondition of `(polish m1)` does not hold",
        ),
        (
            "at-end-effect",
            "precondition of `(polish m1)` does not hold",
        ),
        ("duration-in-effect", "(>= (work) 20) is false"),
        ("missing-duration", "needs a duration `[d]`"),
    ];
    let (d, p) = workshop("problem.pddl");
    for (name, why) in cases {
        let path = data().join(format!("bad/{name}.plan"));
        let plan = parse_plan(&read(&path), name).expect("plan parses");
        let r = validate_plan(&d, &p, &plan, 1.0);
        assert!(!r.is_valid(), "{name}: accepted");
        let reason = r
            .failure
            .as_ref()
            .map(|f| f.reason.clone())
            .unwrap_or_default();
        assert!(
            reason.contains(why),
            "{name}: refused for `{reason}`, expected `{why}`"
        );
    }
    // The continuous effect heats past a lower limit: the numeric `over all` breaks.
    let (d, p) = workshop("problem-hot.pddl");
    let plan = parse_plan(&read(&data().join("valid.plan")), "valid.plan").expect("parses");
    let r = validate_plan(&d, &p, &plan, 1.0);
    let f = r.failure.expect("refused");
    assert!(
        f.reason.contains("`over all` condition of `bake`"),
        "{}",
        f.reason
    );
    assert_eq!(f.time, 6.0);
}

#[test]
fn the_planner_solves_the_workshop_and_its_plan_validates() {
    let (d, p) = workshop("problem.pddl");
    let planner = Planner::from_model(&d, &p, &Default::default()).expect("grounds");
    let r = planner.plan(&PlanOptions::default()).expect("plans");
    let Outcome::Solved(found) = r.outcome else {
        panic!("not solved: {:?}", r.outcome);
    };
    let plan = hydra_exp::pddl::durative::collapse_plan(&d, &found.plan);
    assert!(plan
        .steps
        .iter()
        .any(|s| s.name == "bake" && s.duration == Some(4.0)));
    let v = validate_plan(&d, &p, &plan, 1.0);
    assert!(
        v.is_valid(),
        "{:?}\n{}",
        v.failure,
        hydra_exp::pddl::plan::print_plan(&plan)
    );
}

/// Misplaced durative constructs are located errors.
#[test]
fn misplaced_durative_constructs_are_errors() {
    let base = read(&data().join("domain.pddl"));
    let cases = [
        // `?duration` at the start of an action whose duration is not fixed.
        (
            "(at end (increase (work) (* 10 ?duration)))",
            "(at start (increase (work) (* 10 ?duration)))",
            "`?duration` may only appear",
        ),
        // `#t` in a discrete effect.
        (
            "(at end (done ?m))",
            "(at end (increase (hours) (* #t 1)))",
            "`#t` may only appear",
        ),
        // A continuous effect without a rate.
        (
            "(decrease (heat ?m) (* #t 1))",
            "(decrease (heat ?m) 1)",
            "proportional to `#t`",
        ),
    ];
    for (from, to, why) in cases {
        assert!(base.contains(from), "{from}");
        let text = base.replace(from, to);
        let d = parse_domain(&text, "d.pddl").unwrap_or_else(|e| panic!("{}", e.render(&text)));
        let diags = check_domain(&d, CheckOptions::default());
        let e = diags
            .iter()
            .find(|x| x.severity == Severity::Error)
            .unwrap_or_else(|| panic!("{to}: no error"));
        assert!(e.message.contains(why), "{}", e.message);
        assert!(e.span.line > 1);
    }
    let parse_cases = [
        (
            "(at start (idle ?m))",
            "(idle ?m)",
            "expected `(at start F)`",
        ),
        ("(= ?duration 4)", "(= ?d 4)", "expected `?duration`"),
        (
            "(at start (busy ?m))",
            "(over all (busy ?m))",
            "`over all` is for conditions",
        ),
    ];
    for (from, to, why) in parse_cases {
        let text = base.replacen(from, to, 1);
        let e = parse_domain(&text, "d.pddl").expect_err(to);
        assert!(e.message.contains(why), "{}", e.message);
        assert!(e.span.line > 1, "{e:?}");
    }
}

/// DiNo's examples: one problem per domain is solved within 60 s at Δt = 1 and the plan
/// (printed with durations) is accepted by the validator.
#[test]
fn dino_suite_plans_validate() {
    let cases = [
        ("car", "car.pddl", "prob01"),
        ("1D-powered-descent", "descent.pddl", "prob_earth01"),
        ("linear-generator", "generator.pddl", "prob01"),
        ("solar-rover", "solarrover.pddl", "prob01"),
        ("non-linear-solar-rover", "solarrover.pddl", "prob01"),
    ];
    let Some(dino) = dino_dir("pddl::durative::dino_suite_plans_validate") else {
        return;
    };
    for (folder, dom, prob) in cases {
        let dir = dino.join(folder);
        let d = domain_at(&dir.join(dom));
        let p = problem_at(&dir.join(format!("{prob}.pddl")));
        let planner = Planner::from_model(&d, &p, &Default::default()).expect("grounds");
        let r = planner.plan(&PlanOptions::default()).expect("plans");
        let Outcome::Solved(found) = r.outcome else {
            panic!("{folder}/{prob}: not solved: {:?}", r.outcome);
        };
        let plan = hydra_exp::pddl::durative::collapse_plan(&d, &found.plan);
        let text = hydra_exp::pddl::plan::print_plan(&plan);
        let again = parse_plan(&text, "printed").expect("printed plan parses");
        let v = validate_plan(&d, &p, &again, 1.0);
        assert!(v.is_valid(), "{folder}/{prob}: {:?}\n{text}", v.failure);
    }
}
