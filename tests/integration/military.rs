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
fn reference_model() -> hydra_exp::domains::military::agent::model::Model {
    let s = hydra_exp::config::load_scenario(
        std::path::Path::new("domains/military/scenario.yaml"),
        None,
    )
    .expect("scenario");
    hydra_exp::domains::military::agent::model::Model::from_briefing(
        &hydra_exp::world::Briefing::of(&s),
        1,
        2,
    )
    .with_comms(14.0, 10.0)
}

/// An observed terminal state: aircraft outcomes, the objective's HP, the news count; every
/// other enemy as the model believes it.
fn observed(
    m: &hydra_exp::domains::military::agent::model::Model,
    aircraft: Vec<(bool, hydra_exp::world::Cell)>,
    target_hp: f64,
    news: f64,
) -> hydra_exp::domains::military::agent::inconsistency::TerminalSummary {
    hydra_exp::domains::military::agent::inconsistency::TerminalSummary {
        aircraft,
        enemy_hp: m
            .enemies
            .iter()
            .map(|e| if e.objective { target_hp } else { e.hp })
            .collect(),
        protected_destroyed: news,
        neutrals_destroyed: vec![],
        releases: vec![],
    }
}

/// C of `m` on `observed` after the reference plan.
fn score(
    m: &hydra_exp::domains::military::agent::model::Model,
    observed: &hydra_exp::domains::military::agent::inconsistency::TerminalSummary,
) -> Option<f64> {
    use hydra_exp::domains::military::agent::{expect, inconsistency};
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
    aircraft: Vec<(bool, hydra_exp::world::Cell)>,
    target_hp: f64,
    news: f64,
) -> (f64, hydra_exp::domains::military::agent::repair::Repair) {
    use hydra_exp::domains::military::agent::repair::{aspects, search, RepairLimits};
    let m = reference_model();
    let observed = observed(&m, aircraft, target_hp, news);
    let before = score(&m, &observed).expect("scores");
    let mmos = hydra_exp::config::load_mmo_file(
        std::path::Path::new("domains/military/mmo.yaml"),
        None,
        hydra_exp::domains::Plugin::Military,
    )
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

const HOME: hydra_exp::world::Cell = hydra_exp::world::Cell { x: 1, y: 1 };

#[test]
fn agent_novelty_is_repaired_with_red_weapon_range_plus_one() {
    // What the simulator shows under SAM range 3 on P2 when the salvo hits (SIMULATION.md
    // §5, agent): A2 lost at (7, 7), A1 takes over the release and lands, target destroyed.
    let (before, r) = repair_for(
        vec![(false, HOME), (true, hydra_exp::world::Cell { x: 7, y: 7 })],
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
    let hp = hydra_exp::domains::military::agent::inconsistency::observed_hp(false, 1.0, 1.0);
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
    m: &hydra_exp::domains::military::agent::model::Model,
) -> (
    pddl::Domain,
    pddl::Problem,
    hydra_exp::planner::SearchResult,
) {
    use hydra_exp::domains::military::agent::heuristic::MilitaryHeuristic;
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

/// Issue #15 item 6: a plan whose two aircraft take different routes is flown as two routes,
/// in MF and in HF. A1 flies the reference `NE*14` and releases at TGT; A2 flies
/// `N*4 NE*10 E*3` west of it and releases too. Telemetry shows A2 in the west corridor
/// (x ≤ 2, y ≥ 5), where A1 never is, and A1 on the diagonal, where A2 never is; the UAV
/// relays from the mission's relay cell.
#[test]
fn two_planned_routes_are_flown_as_two_routes() {
    use hydra_exp::domains::military::agent::mission::Mission;
    use hydra_exp::domains::military::sim::observation::Observation;
    use hydra_exp::domains::military::sim::truth::GroundTruth;
    use hydra_exp::domains::military::sim::{AgentView, Simulator};
    use hydra_exp::rng::{column_of, BattleKey, CONTROL_COLUMN};
    use hydra_exp::world::Cell;

    let m = reference_model();
    let a2: Vec<&str> = [["n"; 4].as_slice(), &["ne"; 10], &["e"; 3]].concat();
    let mut steps: Vec<(usize, String)> = (0..14).map(|t| (t, "(move a1 ne)".into())).collect();
    steps.push((14, "(fire a1 tgt)".into()));
    steps.extend(
        a2.iter()
            .enumerate()
            .map(|(t, d)| (t, format!("(move a2 {d})"))),
    );
    steps.push((17, "(fire a2 tgt)".into()));
    steps.sort_by_key(|s| s.0);
    let text: String = steps.iter().map(|(t, s)| format!("{t}: {s}\n")).collect();
    let plan = parse_plan(&text, "two_routes.plan").expect("plan parses");
    let mission = Mission::from_plan(&plan, &m);
    assert_eq!(mission.routes[0], vec!["ne".to_string(); 14]);
    assert_eq!(mission.routes[1], a2);
    assert_eq!(mission.shots.len(), 2);
    assert_eq!(mission.relay, Some(m.relay));
    // A relay cell other than the scenario's is flown to in both fidelities.
    let mut mission = mission;
    let relay = Cell { x: 10, y: 10 };
    mission.relay = Some(relay);

    let scenario = hydra_exp::config::load_scenario(
        std::path::Path::new("domains/military/scenario.yaml"),
        None,
    )
    .expect("scenario");
    let key = BattleKey {
        seed: 20241215,
        trial: 0,
        battle: 0,
        column: column_of(CONTROL_COLUMN),
    };
    // Per aircraft, the cells its fresh telemetry reported.
    let record = |seen: &mut Vec<Vec<Cell>>, uav: &mut Cell, o: &Observation| {
        if let Observation::Step(s) = o {
            *uav = s.uav;
            for r in s.aircraft.iter().filter(|r| !r.stale) {
                let i = r.aircraft.0 as usize;
                if seen.len() <= i {
                    seen.resize(i + 1, Vec::new());
                }
                seen[i].push(r.cell);
            }
        }
    };
    let check = |name: &str, seen: &[Vec<Cell>]| {
        let west = |c: &Cell| c.x <= 2 && c.y >= 5;
        let diagonal = |c: &Cell| (c.x - c.y).abs() <= 1 && (4..=12).contains(&c.x);
        assert!(
            seen[1].iter().any(west),
            "{name}: A2 never in the west corridor"
        );
        assert!(!seen[0].iter().any(west), "{name}: A1 flew A2's route");
        assert!(
            seen[0].iter().any(diagonal),
            "{name}: A1 never on the diagonal"
        );
        assert!(!seen[1].iter().any(diagonal), "{name}: A2 flew A1's route");
    };

    let medium = hydra_exp::config::load_medium(
        std::path::Path::new("domains/military/fidelity/medium.yaml"),
        None,
    )
    .expect("medium preset");
    let retry = medium.fire.retry_ticks;
    let mut sim = hydra_exp::domains::military::sim::medium::MediumSim::new(medium);
    let survey = sim.reset(key, &scenario, None);
    let script = hydra_exp::campaign::battle::scripted(&mission, &survey, &m);
    assert_eq!(script.routes.len(), 1, "A2 flies a route of its own");
    let (mut seen, mut uav) = (Vec::new(), survey.home);
    let t = hydra_exp::domains::military::sim::medium::route::run_scripted(
        &mut AgentView::new(&mut sim),
        &survey,
        &script,
        retry,
        &mut |o| record(&mut seen, &mut uav, o),
    );
    check("MF", &seen);
    assert_eq!(uav, relay, "MF: the UAV relays from the commanded cell");
    assert!(sim.outcome().target_destroyed, "MF: {t:?}");

    let high = hydra_exp::config::load_high(
        std::path::Path::new("domains/military/fidelity/high.yaml"),
        None,
    )
    .expect("high preset");
    let mut sim = hydra_exp::domains::military::sim::high::HighSim::new(high);
    let survey = sim.reset(key, &scenario, None);
    let script = hydra_exp::campaign::battle::scripted(&mission, &survey, &m);
    let (mut seen, mut uav) = (Vec::new(), survey.home);
    hydra_exp::domains::military::sim::high::route::run_scripted_high(
        &mut AgentView::new(&mut sim),
        &survey,
        &script,
        scenario.cell_km * 1000.0,
        &mut |o| record(&mut seen, &mut uav, o),
    );
    check("HF", &seen);
    assert!(
        uav.chebyshev(relay) <= 1,
        "HF: the UAV orbits the commanded relay, seen at {uav}"
    );
}

/// An aircraft the plan gives no release escorts the first shooter (the one rule the plan
/// does not decide: the domain has no escort action), so a wingman is at the fire cell to
/// take over the releases.
#[test]
fn an_aircraft_without_releases_escorts_the_first_shooter() {
    use hydra_exp::domains::military::agent::mission::Mission;
    let m = reference_model();
    let mut text = String::from("0: (move a1 n)\n0: (land a2)\n");
    for t in 1..14 {
        text.push_str(&format!("{t}: (move a1 ne)\n"));
    }
    text.push_str("14: (fire a1 tgt)\n15: (move a1 s)\n");
    let plan = parse_plan(&text, "escort.plan").expect("plan parses");
    let mission = Mission::from_plan(&plan, &m);
    assert_eq!(mission.routes[0].len(), 14);
    assert_eq!(mission.routes[0][0], "n");
    assert_eq!(mission.routes[1], mission.routes[0]);
    assert_eq!(mission.lead_route(), mission.routes[0].as_slice());
}

/// The relay rule (the domain has no drone action): the surveyed relay stays while the model
/// links a fire cell through it; a model whose HOME radius no longer reaches it moves the
/// relay to a cell that does and that links fire cells of the target.
#[test]
fn the_relay_moves_only_when_the_model_cannot_link_a_fire_cell() {
    let m = reference_model();
    assert_eq!(
        m.relay_for_strike(),
        m.relay,
        "the reference relay links (14,15)"
    );
    let shrunk = reference_model().with_comms(11.2, 8.5);
    let r = shrunk.relay_for_strike();
    assert_ne!(r, m.relay, "(9,9) is 11.3 cells from HOME");
    assert!(r.dist(m.home) <= 11.2, "{r}");
    let tgt = m.enemies.iter().find(|e| e.objective).expect("target").cell;
    let linked_fire_cell = (0..m.grid_width)
        .flat_map(|x| (0..m.grid_height).map(move |y| hydra_exp::world::Cell { x, y }))
        .any(|c| c.dist(tgt) <= 2.0 && c.dist(r) <= 8.5);
    assert!(linked_fire_cell, "{r} links no fire cell");
    // Out of reach (11 + 8 < 19.1 cells from HOME to the nearest fire cell): unchanged.
    let cut_off = reference_model().with_comms(11.0, 8.0);
    assert_eq!(cut_off.relay_for_strike(), m.relay);
}
