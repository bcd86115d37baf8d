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

#[test]
fn generated_reference_problem_accepts_the_reference_plan() {
    use hydra_exp::agent::model::{Model, ModelAircraft, ModelEnemy, Zone, ZoneKind};
    use hydra_exp::config::domain::{Cell, EnemyKind};
    let enemy = |id: &str, kind, x, y, range: f64, objective| ModelEnemy {
        id: id.into(),
        kind,
        cell: Cell { x, y },
        hp: 1.0,
        red_weapon_range: range,
        salvos: if range > 0.0 { 1.0 } else { 0.0 },
        objective,
        no_fire_near: false,
        destroyed: false,
    };
    let m = Model {
        grid_width: 20,
        grid_height: 20,
        home: Cell { x: 1, y: 1 },
        relay: Cell { x: 9, y: 9 },
        comm_radius: 14.0,
        relay_radius: 10.0,
        aircraft: ["A1", "A2"]
            .iter()
            .map(|id| ModelAircraft {
                id: id.to_string(),
                cell: Cell { x: 1, y: 1 },
                fuel: 40.0,
                missiles: 2.0,
                weapon_range: 2.0,
            })
            .collect(),
        enemies: vec![
            enemy("TGT", EnemyKind::TargetRadarStation, 16, 15, 0.0, true),
            enemy("SAM", EnemyKind::SamSite, 10, 7, 2.0, false),
        ],
        zones: vec![
            Zone::inactive(ZoneKind::Environment),
            Zone::inactive(ZoneKind::NoFly),
        ],
    };
    let (d, p) = model(&m.problem("reference"));
    let plan = parse_plan(
        &read("tests/data/military/reference_p2.plan"),
        "reference_p2.plan",
    )
    .expect("plan parses");
    let r = validate_plan(&d, &p, &plan, 1.0);
    assert!(r.failure.is_none() && r.goal_satisfied, "{:?}", r.failure);
    // A no-fire entity next to the target: the model predicts the collateral damage of the
    // reference plan (the news report's count), and the goal no longer asks for the strike.
    let mut blocked = m.clone();
    blocked.enemies[0].no_fire_near = true;
    let text = blocked.problem("blocked");
    assert!(
        text.contains("(:goal (and (landed a1) (landed a2) (<= (protected_destroyed) 0)))"),
        "{text}"
    );
    let (d, p) = model(&text);
    let r = validate_plan(&d, &p, &plan, 1.0);
    assert!(r.failure.is_none(), "{:?}", r.failure);
    assert!(!r.goal_satisfied, "the release kills the protected entity");
}
