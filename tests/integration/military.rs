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
    let m = reference_model();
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

/// The default model of the reference scenario, as the agent holds it before any repair.
fn reference_model() -> hydra_exp::agent::model::Model {
    let s = hydra_exp::config::load_scenario(
        std::path::Path::new("domains/military/scenario.yaml"),
        None,
    )
    .expect("scenario");
    hydra_exp::agent::model::Model::from_scenario(&s, 1, 2).with_comms(14.0, 10.0)
}

/// An observed terminal state: aircraft outcomes, the objective's HP, the news count; every
/// other enemy as the model believes it.
fn observed(
    m: &hydra_exp::agent::model::Model,
    aircraft: Vec<(bool, hydra_exp::config::domain::Cell)>,
    target_hp: f64,
    news: f64,
) -> hydra_exp::agent::inconsistency::TerminalSummary {
    hydra_exp::agent::inconsistency::TerminalSummary {
        aircraft,
        enemy_hp: m
            .enemies
            .iter()
            .map(|e| if e.objective { target_hp } else { e.hp })
            .collect(),
        protected_destroyed: news,
        neutrals_destroyed: vec![],
    }
}

/// C of `m` on `observed` after the reference plan.
fn score(
    m: &hydra_exp::agent::model::Model,
    observed: &hydra_exp::agent::inconsistency::TerminalSummary,
) -> Option<f64> {
    use hydra_exp::agent::{expect, inconsistency};
    let d = pddl::parse_domain(&read("domains/military/domain.pddl"), "domain.pddl").ok()?;
    let p = pddl::parse_problem(&m.problem("candidate"), "candidate").ok()?;
    let g = pddl::ground(&d, &p, &pddl::GroundOptions::default()).ok()?;
    let plan = parse_plan(&read("tests/data/military/reference_p2.plan"), "plan").ok()?;
    let e = expect::simulate(&g, &plan, 1.0).ok()?;
    let exp = expect::terminal_summary(&g, &e.terminal, m);
    Some(inconsistency::terminal_score(observed, &exp, &Default::default(), 1.0).score)
}

/// Scores the default model on an observation after the reference plan and repairs it
/// with the domain's MMO set: (C before, the repair).
fn repair_for(
    aircraft: Vec<(bool, hydra_exp::config::domain::Cell)>,
    target_hp: f64,
    news: f64,
) -> (f64, hydra_exp::agent::repair::Repair) {
    use hydra_exp::agent::repair::{aspects, search, RepairLimits};
    let m = reference_model();
    let observed = observed(&m, aircraft, target_hp, news);
    let before = score(&m, &observed).expect("scores");
    let mmos =
        hydra_exp::config::load_mmo_file(std::path::Path::new("domains/military/mmo.yaml"), None)
            .expect("mmo.yaml");
    let limits = RepairLimits {
        threshold: 0.5,
        budget: 200,
        max_depth: 3,
    };
    let r = search(&m, &aspects(&mmos.mmos, &m), before, limits, &mut |c| {
        score(c, &observed)
    });
    (before, r)
}

const HOME: hydra_exp::config::domain::Cell = hydra_exp::config::domain::Cell { x: 1, y: 1 };

#[test]
fn agent_novelty_is_repaired_with_red_weapon_range_plus_one() {
    // What the simulator shows under SAM range 3 on P2 when the salvo hits (SIMULATION.md
    // §5, agent): A2 lost at (7, 7), A1 takes over the release and lands, target destroyed.
    let (before, r) = repair_for(
        vec![
            (false, HOME),
            (true, hydra_exp::config::domain::Cell { x: 7, y: 7 }),
        ],
        0.0,
        0.0,
    );
    assert_eq!(before, 20.0, "Table 1: agent inconsistency 20");
    assert!(r.accepted);
    assert_eq!(r.mmos, vec!["red_weapon_range SAM +1".to_string()]);
    // The repaired model explains the loss; only the reassigned release stays unexplained:
    // 20 → 1, a 95 % reduction (Table 1: 95 in the current battle).
    assert_eq!(r.after, 1.0);
}

#[test]
fn hardening_is_repaired_with_enemy_hp_plus_one() {
    // Target HP 2: one release leaves it standing (BDA intact).
    let hp = hydra_exp::agent::inconsistency::observed_hp(false, 1.0, 1.0);
    let (before, r) = repair_for(vec![(false, HOME), (false, HOME)], hp, 0.0);
    assert_eq!(before, 1.0, "Table 1: relation inconsistency 1");
    assert_eq!(r.mmos, vec!["enemy_hp TGT +1".to_string()]);
    assert_eq!(r.after, 0.0);
}

#[test]
fn object_novelty_is_repaired_with_a_no_fire_entity() {
    // The target died with a hidden protected entity: the news report counts one.
    let (before, r) = repair_for(vec![(false, HOME), (false, HOME)], 0.0, 1.0);
    assert_eq!(before, 1.0, "Table 1: object inconsistency 1");
    assert_eq!(r.mmos, vec!["no_fire_near TGT +1".to_string()]);
    assert_eq!(r.after, 0.0);
    let next = r.model.problem("next");
    assert!(
        next.contains("(:goal (and (landed a1) (landed a2)"),
        "the strike is forbidden next battle"
    );
}

/// Plans `m` with GBFS and the domain heuristic; returns the parsed model, the problem and the result.
fn plan_with_domain_heuristic(
    m: &hydra_exp::agent::model::Model,
) -> (
    pddl::Domain,
    pddl::Problem,
    hydra_exp::planner::SearchResult,
) {
    use hydra_exp::agent::heuristic::MilitaryHeuristic;
    use hydra_exp::planner::{HeuristicKind, PlanOptions, Planner, SearchKind};
    let d =
        pddl::parse_domain(&read("domains/military/domain.pddl"), "domain.pddl").expect("domain");
    let p = pddl::parse_problem(&m.problem("battle"), "battle").expect("problem");
    let planner = Planner::from_model(&d, &p, &pddl::GroundOptions::default()).expect("grounds");
    let mut h = MilitaryHeuristic::from_grounded(planner.grounded()).expect("binds");
    let opts = PlanOptions {
        delta: 1.0,
        search: SearchKind::Gbfs,
        heuristic: HeuristicKind::Hadd,
        node_limit: Some(200_000),
        ..PlanOptions::default()
    };
    let r = planner.plan_with(&opts, &mut h).expect("plans");
    (d, p, r)
}

#[test]
fn the_domain_heuristic_plans_the_reference_mission_quickly() {
    use hydra_exp::planner::Outcome;
    let (d, p, r) = plan_with_domain_heuristic(&reference_model());
    let Outcome::Solved(found) = &r.outcome else {
        panic!(
            "no plan: {:?} after {} expansions",
            r.outcome, r.stats.expanded
        )
    };
    let report = validate_plan(&d, &p, &found.plan, 1.0);
    assert!(report.is_valid(), "{:?}", report.failure);
    assert!(r.stats.expanded < 20_000, "{} expansions", r.stats.expanded);
    assert!(found.makespan <= 31.0, "makespan {}", found.makespan);
}

#[test]
fn repaired_models_plan_the_extra_releases_of_a_hardened_target() {
    use hydra_exp::planner::Outcome;
    for hp in [2.0, 3.0, 4.0] {
        let mut m = reference_model();
        m.enemies[0].hp = hp;
        let (d, p, r) = plan_with_domain_heuristic(&m);
        let Outcome::Solved(found) = &r.outcome else {
            panic!(
                "hp {hp}: {:?} after {} expansions",
                r.outcome, r.stats.expanded
            )
        };
        let report = validate_plan(&d, &p, &found.plan, 1.0);
        assert!(
            report.is_valid() && report.goal_satisfied,
            "hp {hp}: {:?}",
            report.failure
        );
        let fires = found.plan.steps.iter().filter(|s| s.name == "fire").count();
        assert_eq!(fires as f64, hp, "hp {hp}");
        assert!(
            r.stats.expanded < 20_000,
            "hp {hp}: {} expansions",
            r.stats.expanded
        );
    }
}

#[test]
fn repaired_models_plan_around_the_larger_sam_range() {
    use hydra_exp::planner::Outcome;
    for range in [3.0, 4.0] {
        let mut m = reference_model();
        m.enemies[1].red_weapon_range = range;
        let (d, p, r) = plan_with_domain_heuristic(&m);
        let Outcome::Solved(found) = &r.outcome else {
            panic!(
                "range {range}: {:?} after {} expansions",
                r.outcome, r.stats.expanded
            )
        };
        let report = validate_plan(&d, &p, &found.plan, 1.0);
        assert!(
            report.is_valid() && report.goal_satisfied,
            "range {range}: {:?}",
            report.failure
        );
        // SIMULATION.md §2: P3 takes 31 ticks, P4 33; fuel (40) bounds the makespan.
        assert!(
            found.makespan <= 40.0,
            "range {range}: makespan {} after {} expansions",
            found.makespan,
            r.stats.expanded
        );
    }
}
