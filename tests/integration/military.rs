//! The military PDDL+ domain: it reads, checks and grounds with the reference problem, the
//! paper's reference plan (P2) is valid in the default model, and a model with SAM range 3
//! predicts the loss that the agent novelty causes.

use std::path::PathBuf;

use hydra_exp::pddl::{self, check, parse_plan, validate_plan};

fn read(rel: &str) -> String {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn model(problem_text: &str) -> (pddl::Domain, pddl::Problem) {
    let d = pddl::parse_domain(&read("domains/military/domain.pddl"), "domain.pddl")
        .expect("domain parses");
    let p = pddl::parse_problem(problem_text, "reference.pddl").expect("problem parses");
    assert!(!check::has_errors(&check::check_domain(
        &d,
        Default::default()
    )));
    assert!(!check::has_errors(&check::check_problem(
        &d,
        &p,
        Default::default()
    )));
    (d, p)
}

#[test]
fn reference_plan_is_valid_in_the_default_model() {
    let (d, p) = model(&read("tests/data/military/reference.pddl"));
    let g = pddl::ground(&d, &p, &pddl::GroundOptions::default()).expect("grounds");
    // 2 aircraft × 8 directions + 2 × 12 fire targets + 2 landings.
    assert_eq!(g.actions.len(), 42);
    let plan = parse_plan(
        &read("tests/data/military/reference_p2.plan"),
        "reference_p2.plan",
    )
    .expect("plan parses");
    let r = validate_plan(&d, &p, &plan, 1.0);
    assert!(r.failure.is_none(), "{:?}", r.failure);
    assert!(r.goal_satisfied);
    assert_eq!(r.end_time, 29.0, "landed at tick 29 (SIMULATION.md §2)");
}

#[test]
fn sam_range_three_predicts_the_loss_on_p2() {
    let text = read("tests/data/military/reference.pddl").replace(
        "(= (red_weapon_range sam) 2.0)",
        "(= (red_weapon_range sam) 3.0)",
    );
    let (d, p) = model(&text);
    let plan = parse_plan(
        &read("tests/data/military/reference_p2.plan"),
        "reference_p2.plan",
    )
    .expect("plan parses");
    let r = validate_plan(&d, &p, &plan, 1.0);
    let failure = r.failure.expect("the plan must fail once A1 is lost");
    assert!(
        failure.reason.contains("(alive a1) is false"),
        "{}",
        failure.reason
    );
    assert!(!r.goal_satisfied);
}
