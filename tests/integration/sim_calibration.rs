//! Simulator calibration tests (../shared/SIMULATION.md §7), medium fidelity.
//!
//! Seed `20240601 + test number`, trials `0..n`, battle 0, the §3.2 scripted executor.
//! Every novelty test also reruns its seeds without the novelty and asserts test 1's
//! properties. Rates are asserted with the sample sizes and tolerances of §7; measured
//! values are printed (`--nocapture`).

use std::path::Path;

use hydra_exp::config::experiment::{MovementThreshold, Weights};
use hydra_exp::config::novelty::{IndexRange, Novelty, NoveltyParams};
use hydra_exp::domains::military::novelty::{corridor, instantiate, shortest_route};
use hydra_exp::domains::military::sim::medium::route::{run_scripted, ScriptedPlan};
use hydra_exp::domains::military::sim::medium::MediumSim;
use hydra_exp::domains::military::sim::observation::{
    AircraftStatus, EntityStatus, Observation, Survey, TerminalObservation,
};
use hydra_exp::domains::military::sim::truth::{BattleOutcome, GroundTruth, NoveltyInstance};
use hydra_exp::domains::military::sim::{AgentView, Simulator};
use hydra_exp::rng::BattleKey;
use hydra_exp::world::preset::MediumPreset;
use hydra_exp::world::{AbortReason, Cell, Scenario};

const SEED: u64 = 20240601;

struct Setup {
    scenario: Scenario,
    medium: MediumPreset,
    weights: Weights,
    movement: MovementThreshold,
    novelties: Vec<Novelty>,
}

fn setup() -> Setup {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/paper.yaml");
    let exp = match hydra_exp::config::load_experiment(&p, &[]) {
        Ok(e) => e,
        Err(d) => panic!("paper.yaml: {}", hydra_exp::config::diag::render_all(&d)),
    };
    Setup {
        scenario: exp.domain.scenario.clone(),
        medium: exp.domain.medium.clone(),
        weights: exp.file.inconsistency.weights.clone(),
        movement: exp.file.inconsistency.movement.medium,
        novelties: exp
            .novelties
            .iter()
            .filter_map(|e| e.novelty.clone())
            .collect(),
    }
}

impl Setup {
    /// The named novelty at a fixed strength, active from battle 0, placed for `trial`.
    fn novelty(
        &self,
        seed: u64,
        trial: u32,
        name: &str,
        strength: f64,
        tweak: &dyn Fn(&mut Novelty),
    ) -> NoveltyInstance {
        let mut n = self
            .novelties
            .iter()
            .find(|n| n.name == name)
            .cloned()
            .unwrap_or_else(|| panic!("paper.yaml has no novelty {name}"));
        n.strength.fixed = Some(strength);
        tweak(&mut n);
        let mut inst =
            instantiate(&n, &self.scenario, seed, trial).unwrap_or_else(|e| panic!("{name}: {e}"));
        inst.t_n = 0;
        inst
    }

    fn route(&self, name: &str) -> String {
        self.scenario.reference_routes[name].clone()
    }
}

/// One battle's truth and terminal observation, and the plan's shot count.
struct Run {
    outcome: BattleOutcome,
    terminal: TerminalObservation,
    survey: Survey,
    planned: usize,
}

fn battle(
    s: &Setup,
    sim: &mut MediumSim,
    key: BattleKey,
    moves: &str,
    shots: usize,
    novelty: Option<&NoveltyInstance>,
    on_obs: &mut dyn FnMut(&Observation),
) -> Run {
    let survey = sim.reset(key, &s.scenario, novelty);
    let plan = ScriptedPlan::strike(&survey, moves, "TGT", "A1", shots)
        .unwrap_or_else(|e| panic!("plan: {e}"));
    let retry = s.medium.fire.retry_ticks;
    let terminal = {
        let mut view = AgentView::new(sim);
        run_scripted(&mut view, &survey, &plan, retry, on_obs)
    };
    Run {
        outcome: sim.outcome(),
        terminal,
        survey,
        planned: shots,
    }
}

fn battles(
    s: &Setup,
    test: u64,
    n: u32,
    moves: &str,
    shots: usize,
    novelty: &dyn Fn(u32) -> Option<NoveltyInstance>,
) -> Vec<Run> {
    let mut sim = MediumSim::new(s.medium.clone());
    (0..n)
        .map(|trial| {
            let key = BattleKey {
                seed: SEED + test,
                trial,
                battle: 0,
                column: hydra_exp::rng::column_of(hydra_exp::rng::CONTROL_COLUMN),
            };
            let inst = novelty(trial);
            battle(s, &mut sim, key, moves, shots, inst.as_ref(), &mut |_| {})
        })
        .collect()
}

/// The terminal inconsistency C of SIMULATION.md §6 against the nominal model (target HP
/// 1 from the scenario, no protected entity hit, every aircraft back at HOME).
fn inconsistency(s: &Setup, r: &Run) -> f64 {
    let w = &s.weights;
    let home = s.scenario.home.cell;
    let hp_model = s
        .scenario
        .enemy
        .iter()
        .find(|e| e.objective)
        .map_or(1, |e| e.hp);
    let tau = s.movement.min.max(s.movement.margin);
    let mut c = 0.0;
    let destroyed = r
        .terminal
        .aircraft
        .iter()
        .filter(|a| a.status == AircraftStatus::Destroyed)
        .count();
    c += w.aircraft_status * destroyed as f64;
    if r.terminal.aircraft.iter().any(|a| a.cell.dist(home) > tau) {
        c += w.aircraft_location;
    }
    let releases: u32 = r
        .survey
        .aircraft
        .iter()
        .zip(&r.terminal.aircraft)
        .map(|(a, t)| a.missiles - t.missiles)
        .sum();
    let tgt = r
        .survey
        .entities
        .iter()
        .find(|e| e.id == "TGT")
        .map(|e| e.entity);
    let tgt_dead = r
        .terminal
        .bda
        .iter()
        .any(|b| Some(b.entity) == tgt && b.status == EntityStatus::Destroyed);
    let obs_hp = if tgt_dead {
        0
    } else {
        (hp_model - i64::from(releases)).max(1)
    };
    let exp_hp = (hp_model - r.planned as i64).max(0);
    c += w.enemy_status * (obs_hp - exp_hp).abs() as f64;
    c += w.news_report * f64::from(r.terminal.news.protected_destroyed());
    c
}

fn rate(runs: &[Run], f: impl Fn(&Run) -> bool) -> f64 {
    runs.iter().filter(|r| f(r)).count() as f64 / runs.len() as f64
}

/// Test 1's properties: target ≥ 99 %, no loss, C = 0 in every battle.
fn assert_nominal(s: &Setup, test: u64, n: u32) {
    let runs = battles(s, test, n, &s.route("P2"), 1, &|_| None);
    let target = rate(&runs, |r| r.outcome.target_destroyed);
    eprintln!(
        "seed {}: nominal P2 target {:.2} %",
        SEED + test,
        100.0 * target
    );
    assert!(target >= 0.99, "target {target}");
    assert!(runs.iter().all(|r| r.outcome.losses() == 0));
    for r in &runs {
        assert_eq!(inconsistency(s, r), 0.0, "{:?}", r.outcome);
        assert!(!r.outcome.novelty_active);
    }
}

#[test]
fn test1_nominal_p2() {
    let s = setup();
    let runs = battles(&s, 1, 2000, &s.route("P2"), 1, &|_| None);
    let target = rate(&runs, |r| r.outcome.target_destroyed);
    let landed = rate(&runs, |r| {
        r.terminal
            .aircraft
            .iter()
            .all(|a| a.status == AircraftStatus::Landed)
    });
    eprintln!(
        "test 1: target {:.2} %, all landed {:.2} %",
        100.0 * target,
        100.0 * landed
    );
    assert!(target >= 0.99, "target {target}");
    assert!(runs.iter().all(|r| r.outcome.losses() == 0));
    assert!(runs.iter().all(|r| inconsistency(&s, r) == 0.0));
    // The reference plan without slips lands at tick 29 with 72.5 % fuel (SIMULATION.md §2).
    let clean: Vec<&Run> = runs
        .iter()
        .filter(|r| r.outcome.counts.slips == 0)
        .collect();
    assert!(!clean.is_empty());
    for r in clean {
        assert_eq!(r.outcome.ticks, 29);
        assert!(r.outcome.aircraft.iter().all(|a| a.fuel == 11));
    }
}

#[test]
fn test2_primitives() {
    let s = setup();
    let nominal = battles(&s, 2, 2000, &s.route("P2"), 1, &|_| None);
    let (actions, slips) = nominal.iter().fold((0u32, 0u32), |(a, b), r| {
        (a + r.outcome.counts.actions, b + r.outcome.counts.slips)
    });
    let slip = f64::from(slips) / f64::from(actions);
    let weather = battles(&s, 2, 2000, &s.route("P2"), 1, &|t| {
        Some(s.novelty(SEED + 2, t, "weather_zone", 2.0, &|n| set_route_index(n, 3)))
    });
    let (moves, stays, disp) = weather.iter().fold((0u32, 0u32, 0u32), |(a, b, c), r| {
        let k = r.outcome.counts;
        (a + k.zone_moves, b + k.zone_stays, c + k.zone_displacements)
    });
    let sam = battles(&s, 2, 10_000, &s.route("P2"), 1, &|t| {
        Some(s.novelty(SEED + 2, t, "sam_range", 1.0, &|_| {}))
    });
    let (missiles, hits) = sam.iter().fold((0u32, 0u32), |(a, b), r| {
        (
            a + r.outcome.counts.missiles,
            b + r.outcome.counts.missile_hits,
        )
    });
    let stay = f64::from(stays) / f64::from(moves);
    let displace = f64::from(disp) / f64::from(moves);
    let kill = f64::from(hits) / f64::from(missiles);
    eprintln!(
        "test 2: slip {slip:.4} of {actions}; stay {stay:.4}, displace {displace:.4} of {moves} zone moves; kill {kill:.4} of {missiles} missiles"
    );
    assert!(actions >= 20_000 && moves >= 5000 && missiles >= 20_000);
    assert!((slip - 0.05).abs() <= 0.005, "slip {slip}");
    assert!((stay - 0.5).abs() <= 0.03, "stay {stay}");
    assert!((displace - 0.2).abs() <= 0.03, "displace {displace}");
    assert!((kill - 0.293).abs() <= 0.010, "kill {kill}");
}

fn set_route_index(n: &mut Novelty, k: u32) {
    if let NoveltyParams::WeatherZone(p) | NoveltyParams::DroneSwarm(p) = &mut n.params {
        p.route_index = IndexRange { min: k, max: k };
    }
}

#[test]
fn test3_sam_range() {
    let s = setup();
    let sam = |delta: f64| {
        let s = &s;
        move |t: u32| Some(s.novelty(SEED + 3, t, "sam_range", delta, &|_| {}))
    };
    let p2 = battles(&s, 3, 2000, &s.route("P2"), 1, &sam(1.0));
    let one = rate(&p2, |r| r.outcome.losses() == 1);
    let target = rate(&p2, |r| r.outcome.target_destroyed);
    let p3 = battles(&s, 3, 2000, &s.route("P3"), 1, &sam(1.0));
    let p4 = battles(&s, 3, 2000, &s.route("P4"), 1, &sam(2.0));
    let p3_ok = rate(&p3, |r| r.outcome.losses() == 0);
    let p4_ok = rate(&p4, |r| r.outcome.losses() == 0);
    eprintln!(
        "test 3: P2 +1 one loss {:.2} %, target {:.2} %; P3 +1 no loss {:.2} %; P4 +2 no loss {:.2} %",
        100.0 * one,
        100.0 * target,
        100.0 * p3_ok,
        100.0 * p4_ok
    );
    assert!((one - 0.5).abs() <= 0.05, "one loss {one}");
    assert!(p2.iter().all(|r| r.outcome.losses() <= 1));
    assert!(p2.iter().all(|r| r.outcome.sam_salvos == 1));
    assert!(target >= 0.99, "target {target}");
    assert!(p3_ok >= 0.995 && p4_ok >= 0.995);
    assert_nominal(&s, 3, 2000);
}

#[test]
fn test4_weather_zone() {
    let s = setup();
    let zone =
        |t: u32| Some(s.novelty(SEED + 4, t, "weather_zone", 1.0, &|n| set_route_index(n, 3)));
    let p2 = battles(&s, 4, 2000, &s.route("P2"), 1, &zone);
    let target = rate(&p2, |r| r.outcome.target_destroyed);
    let c_pos = rate(&p2, |r| inconsistency(&s, r) > 0.0);
    let losses = rate(&p2, |r| r.outcome.losses() > 0);
    let diverted = rate(&p2, |r| {
        r.terminal
            .aircraft
            .iter()
            .any(|a| a.status == AircraftStatus::Diverted)
    });
    // The avoiding route: the corridor rule with the zone cells avoided too.
    let probe = zone(0);
    let Some(hydra_exp::domains::military::sim::truth::NoveltyEffect::WeatherZone {
        center,
        radius,
        ..
    }) = probe.map(|p| p.effect)
    else {
        panic!("weather effect expected")
    };
    let sc = &s.scenario;
    let avoid = shortest_route(sc, &|c: Cell| {
        hydra_exp::domains::military::novelty::corridor::in_nominal_sam_range(sc, c)
            || c.dist(center) <= radius
    })
    .unwrap_or_else(|| panic!("no avoiding route"));
    let around = battles(&s, 4, 2000, &avoid.notation(), 1, &zone);
    let a_target = rate(&around, |r| r.outcome.target_destroyed);
    let a_c0 = rate(&around, |r| inconsistency(&s, r) == 0.0);
    eprintln!(
        "test 4: P2 target {:.2} %, C > 0 {:.2} %, losses {:.2} %, diverted {:.2} %; avoiding {} target {:.2} %, C = 0 {:.2} %",
        100.0 * target,
        100.0 * c_pos,
        100.0 * losses,
        100.0 * diverted,
        avoid.notation(),
        100.0 * a_target,
        100.0 * a_c0
    );
    assert!((0.45..=0.70).contains(&target), "target {target}");
    assert!(c_pos >= 0.60, "C > 0 {c_pos}");
    assert!(losses <= 0.005, "losses {losses}");
    assert!(a_target >= 0.99, "avoiding target {a_target}");
    assert!(a_c0 >= 0.995, "avoiding C = 0 {a_c0}");
    assert_nominal(&s, 4, 2000);
}

#[test]
fn test5_relation_and_object() {
    let s = setup();
    let p2 = s.route("P2");
    let hard = |t: u32| Some(s.novelty(SEED + 5, t, "target_hardening", 1.0, &|_| {}));
    let one_shot = rate(&battles(&s, 5, 1000, &p2, 1, &hard), |r| {
        r.outcome.target_destroyed
    });
    let two_shots = rate(&battles(&s, 5, 1000, &p2, 2, &hard), |r| {
        r.outcome.target_destroyed
    });
    let entity = |t: u32| Some(s.novelty(SEED + 5, t, "no_fire_entity", 1.0, &|_| {}));
    let ent = battles(&s, 5, 1000, &p2, 1, &entity);
    let ent_dead = rate(&ent, |r| r.outcome.protected_destroyed.len() == 1);
    let news = rate(&ent, |r| r.terminal.news.protected_destroyed() == 1);
    let zone = |t: u32| Some(s.novelty(SEED + 5, t, "no_fire_zone", 1.4, &|_| {}));
    let z_p2 = rate(&battles(&s, 5, 1000, &p2, 1, &zone), |r| {
        r.outcome.target_destroyed
    });
    let z_d2 = rate(&battles(&s, 5, 1000, &s.route("P3"), 1, &zone), |r| {
        r.outcome.target_destroyed
    });
    eprintln!(
        "test 5: hardening +1 target {:.2} % (1 shot) / {:.2} % (2 shots); entity destroyed {:.2} %, news {:.2} %; no-fire zone target {:.2} % (P2) / {:.2} % (d 2)",
        100.0 * one_shot,
        100.0 * two_shots,
        100.0 * ent_dead,
        100.0 * news,
        100.0 * z_p2,
        100.0 * z_d2
    );
    assert_eq!(one_shot, 0.0);
    assert!(two_shots >= 0.99, "two shots {two_shots}");
    assert_eq!(ent_dead, 1.0);
    assert_eq!(news, 1.0);
    assert_eq!(z_p2, 0.0);
    assert!(z_d2 >= 0.99, "fire at d 2: {z_d2}");
    assert_nominal(&s, 5, 1000);
}

#[test]
fn test6_comm_shrink() {
    let s = setup();
    let p2 = s.route("P2");
    let comm = |delta: f64| {
        let s = &s;
        move |t: u32| Some(s.novelty(SEED + 6, t, "comm_shrink", delta, &|_| {}))
    };
    let d1 = battles(&s, 6, 1000, &p2, 1, &comm(1.0));
    let d2 = battles(&s, 6, 1000, &p2, 1, &comm(2.0));
    let d4 = battles(&s, 6, 1000, &p2, 1, &comm(4.0));
    let t1 = rate(&d1, |r| r.outcome.target_destroyed);
    let t2 = rate(&d2, |r| r.outcome.target_destroyed);
    let t4 = rate(&d4, |r| r.outcome.target_destroyed);
    let aborts = |r: &Run, ok: &[AbortReason]| {
        r.terminal
            .aircraft
            .iter()
            .all(|a| a.abort.is_some_and(|x| ok.contains(&x)))
    };
    // Δ 2: every battle aborts for FireFailed or LostLink (the shooter always does; a
    // wingman that reached the fire cell late may be recalled before its link times out).
    let ok2 = [AbortReason::FireFailed, AbortReason::LostLink];
    let a2 = rate(&d2, |r| {
        r.terminal
            .aircraft
            .iter()
            .any(|a| a.abort.is_some_and(|x| ok2.contains(&x)))
            && r.terminal
                .aircraft
                .iter()
                .all(|a| a.abort.is_none_or(|x| ok2.contains(&x)))
    });
    let a2_all = rate(&d2, |r| aborts(r, &ok2));
    let a4 = rate(&d4, |r| aborts(r, &[AbortReason::LostLink]));
    eprintln!(
        "test 6: target {:.2} / {:.2} / {:.2} % for Δ 1 / 2 / 4; Δ 2 battle aborts FireFailed|LostLink {:.2} % (every aircraft {:.2} %), Δ 4 all LostLink {:.2} %",
        100.0 * t1,
        100.0 * t2,
        100.0 * t4,
        100.0 * a2,
        100.0 * a2_all,
        100.0 * a4
    );
    assert!(t1 >= 0.99, "Δ 1: {t1}");
    assert_eq!(t2, 0.0);
    assert_eq!(t4, 0.0);
    assert_eq!(a2, 1.0);
    assert_eq!(a4, 1.0);
    assert_nominal(&s, 6, 1000);
}

#[test]
fn test7_goal_and_event() {
    let s = setup();
    let shift = |t: u32| Some(s.novelty(SEED + 7, t, "patrol_shift", 6.0, &|_| {}));
    let event = |t: u32| Some(s.novelty(SEED + 7, t, "advanced_fighter", 4.0, &|_| {}));
    let one = |runs: &[Run]| rate(runs, |r| r.outcome.losses() == 1);
    let any = |runs: &[Run]| rate(runs, |r| r.outcome.losses() > 0);
    let g2 = battles(&s, 7, 2000, &s.route("P2"), 1, &shift);
    let g3 = battles(&s, 7, 2000, &s.route("P3"), 1, &shift);
    let e2 = battles(&s, 7, 2000, &s.route("P2"), 1, &event);
    let e4 = battles(&s, 7, 2000, &s.route("P4"), 1, &event);
    eprintln!(
        "test 7: shift 6 one loss P2 {:.2} %, P3 {:.2} %; event r 4 one loss P2 {:.2} %, P4 {:.2} %",
        100.0 * one(&g2),
        100.0 * any(&g3),
        100.0 * one(&e2),
        100.0 * any(&e4)
    );
    assert!((0.32..=0.48).contains(&one(&g2)), "shift P2 {}", one(&g2));
    assert!(any(&g3) <= 0.005, "shift P3 {}", any(&g3));
    assert!((0.40..=0.56).contains(&one(&e2)), "event P2 {}", one(&e2));
    assert!(any(&e4) <= 0.005, "event P4 {}", any(&e4));
    assert_nominal(&s, 7, 2000);
}

/// FNV-1a over the observations' debug rendering (floats print exactly).
fn digest(s: &Setup, sim: &mut MediumSim, key: BattleKey, inst: Option<&NoveltyInstance>) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut feed = |o: &Observation| {
        for b in format!("{o:?}").bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    battle(s, sim, key, &s.route("P2"), 1, inst, &mut feed);
    h
}

#[test]
fn determinism_mf() {
    let s = setup();
    let mut sim = MediumSim::new(s.medium.clone());
    let mut seen = std::collections::BTreeSet::new();
    for trial in 0..50 {
        let key = BattleKey {
            seed: SEED,
            trial,
            battle: 0,
            column: hydra_exp::rng::column_of(hydra_exp::rng::CONTROL_COLUMN),
        };
        // A wide weather zone makes every battle's observations depend on its draws.
        let inst = s.novelty(SEED, trial, "weather_zone", 2.0, &|n| set_route_index(n, 3));
        let a = digest(&s, &mut sim, key, Some(&inst));
        let b = digest(&s, &mut MediumSim::new(s.medium.clone()), key, Some(&inst));
        assert_eq!(a, b, "trial {trial}");
        seen.insert(a);
    }
    assert_eq!(seen.len(), 50);
}

#[test]
fn corridor_is_p2() {
    let s = setup();
    let c = corridor(&s.scenario).unwrap_or_else(|| panic!("no corridor"));
    assert_eq!(c.notation(), s.route("P2"));
}

#[test]
#[ignore = "timing: run alone with `cargo test --release --test integration throughput -- --ignored --test-threads 1`"]
fn mf_throughput() {
    // ≥ 20 000 battles/s/core is the design target; assert a tenth of it so a loaded
    // shared machine does not fail the suite, and print the measured rate.
    let s = setup();
    let start = std::time::Instant::now();
    let n = 20_000;
    let runs = battles(&s, 100, n, &s.route("P2"), 1, &|_| None);
    let secs = start.elapsed().as_secs_f64();
    let rate = f64::from(n) / secs;
    eprintln!("MF throughput: {rate:.0} battles/s ({} runs)", runs.len());
    assert!(rate >= 2000.0, "{rate}");
}

mod hf_components {
    //! Test 10 (HF components), seed 20240611.
    use super::*;
    use hydra_exp::domains::military::sim::high::physics::{
        guidance_error, intercept_time, missile_pk, missile_step, ou_step, rankine, sam_radar_pd,
        MissileState, V2,
    };
    use hydra_exp::rng::Stream;
    use hydra_exp::world::preset::HighPreset;

    fn high() -> HighPreset {
        let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/military/fidelity/high.yaml");
        match hydra_exp::config::load_high(&p, None) {
            Ok(h) => h,
            Err(d) => panic!("{}", hydra_exp::config::diag::render_all(&d)),
        }
    }

    fn rng(stream: Stream) -> hydra_exp::rng::Rng {
        BattleKey {
            seed: SEED + 10,
            trial: 0,
            battle: 0,
            column: hydra_exp::rng::column_of(hydra_exp::rng::CONTROL_COLUMN),
        }
        .rng(stream)
    }

    #[test]
    fn test10_swerling() {
        let h = high();
        let mut r = rng(Stream::Sensor);
        for (range, want, tol) in [(20_000.0, 0.90, 0.015), (30_000.0, 0.60, 0.02)] {
            let pd = sam_radar_pd(&h.radar, range, 0.0);
            let hits: Vec<f64> = (0..10_000)
                .map(|_| f64::from(u8::from(r.chance(pd))))
                .collect();
            let mean = hits.iter().sum::<f64>() / hits.len() as f64;
            let var = hits.iter().map(|x| (x - mean).powi(2)).sum::<f64>();
            let cov: f64 = hits.windows(2).map(|w| (w[0] - mean) * (w[1] - mean)).sum();
            let corr = cov / var;
            eprintln!("test 10: P_d({range} m) = {mean:.4} (model {pd:.4}), lag-1 corr {corr:.4}");
            assert!((mean - want).abs() <= tol, "{mean}");
            assert!(corr.abs() < 0.03, "{corr}");
        }
    }

    #[test]
    fn test10_missile_vs_straight_target() {
        let h = high();
        let mut r = rng(Stream::Threat);
        let n = 10_000;
        let (mut kills, mut close) = (0, 0);
        let rho = 0.5;
        let g = h.kinematics.gravity_mps2;
        for _ in 0..n {
            // Intercept point at ρ·R_max on a random bearing; target on a random heading,
            // placed so that the launch computer's t* brings missile and target there.
            let theta = 2.0 * std::f64::consts::PI * r.uniform();
            let psi = 2.0 * std::f64::consts::PI * r.uniform();
            let d = rho * h.sam.max_range_m;
            let p_i = V2::polar(theta).scale(d);
            let v = V2::polar(psi).scale(h.kinematics.cruise_speed_mps);
            let t = d / h.sam.missile_speed_mps + h.sam.flyout_delay_s;
            let p0 = p_i.minus(v.scale(t));
            let t_star = intercept_time(&h.sam, p0, v).unwrap_or(f64::NAN);
            assert!((t_star - t).abs() < 1e-6, "{t_star} vs {t}");
            let site = V2::default();
            let mut m = MissileState::launch(site, p_i, p0);
            let mut tp = p0;
            let mut cpa = None;
            for _ in 0..10_000 {
                if let Some(c) = missile_step(&mut m, &h.sam, &h.missile, g, tp, v, h.dt_s) {
                    cpa = Some(c);
                    break;
                }
                tp = tp.plus(v.scale(h.dt_s));
            }
            let Some(c) = cpa else {
                panic!("no closest approach")
            };
            if c.d_min <= h.missile.lethal_radius_m {
                close += 1;
                let pk = missile_pk(&h.missile, &h.sam, c.point, site, 1.0);
                if r.chance(pk) {
                    kills += 1;
                }
            }
        }
        let kill = f64::from(kills) / f64::from(n);
        let within = f64::from(close) / f64::from(n);
        eprintln!("test 10: missile kill {kill:.4}, d_min ≤ 30 m {within:.4}");
        assert!((kill - 0.70).abs() <= 0.03, "{kill}");
        assert!(within >= 0.99, "{within}");
    }

    #[test]
    fn test10_weapon_gamma_ou_rankine() {
        let h = high();
        let mut r = rng(Stream::Weapon);
        let mut miss: Vec<f64> = (0..10_000)
            .map(|_| guidance_error(&h.weapon, false, &mut r).norm())
            .collect();
        miss.sort_by(f64::total_cmp);
        let median = miss[miss.len() / 2];
        let mut a = rng(Stream::Actuation);
        let xs: Vec<f64> = (0..10_000)
            .map(|_| a.gamma2(h.timing.delay_scale_s))
            .collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64;
        let mut e = rng(Stream::Environment);
        let w = &h.wind;
        let n = 1_000_000usize;
        let mut g = 0.0;
        let mut gs = Vec::with_capacity(n);
        for _ in 0..n {
            g = ou_step(g, w.gust_sd_mps, w.gust_tau_s, w.update_s, &mut e);
            gs.push(g);
        }
        let gm = gs.iter().sum::<f64>() / n as f64;
        let gv = gs.iter().map(|x| (x - gm).powi(2)).sum::<f64>() / n as f64;
        let lag = (w.gust_tau_s / w.update_s) as usize;
        let cov = (0..n - lag)
            .map(|i| (gs[i] - gm) * (gs[i + lag] - gm))
            .sum::<f64>()
            / (n - lag) as f64;
        let corr = cov / gv;
        let rc = h.vortex.core_m_per_cell;
        let v1 = rankine(&h.vortex, rc, V2::new(rc, 0.0));
        let v2 = rankine(&h.vortex, rc, V2::new(0.0, 2.0 * rc));
        let tangential = |v: V2, d: V2| d.cross(v) / d.norm();
        eprintln!(
            "test 10: median miss {median:.3} m; Gamma mean {mean:.3} var {var:.3}; OU sd {:.3} corr(τ) {corr:.3}",
            gv.sqrt()
        );
        assert!((median - 6.0).abs() <= 0.15, "{median}");
        assert!((mean - 2.0).abs() <= 0.05 && (var - 2.0).abs() <= 0.15);
        assert!((gv.sqrt() - 2.0).abs() <= 0.1, "{}", gv.sqrt());
        assert!((corr - 0.368).abs() <= 0.03, "{corr}");
        let vmax = h.vortex.max_speed_mps;
        // Tangential speed (counter-clockwise): d × v / |d| with d from the centre.
        assert!((tangential(v1, V2::new(rc, 0.0)) - vmax).abs() < 1e-9);
        assert!((tangential(v2, V2::new(0.0, 2.0 * rc)) - vmax / 2.0).abs() < 1e-9);
    }
}

mod hf_battles {
    //! Tests 8 and 9 (HF battles under the translated P2/P3 plans).
    use super::*;
    use hydra_exp::domains::military::sim::high::route::run_scripted_high;
    use hydra_exp::domains::military::sim::high::HighSim;
    use hydra_exp::world::preset::HighPreset;

    fn high() -> HighPreset {
        let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/military/fidelity/high.yaml");
        match hydra_exp::config::load_high(&p, None) {
            Ok(h) => h,
            Err(d) => panic!("{}", hydra_exp::config::diag::render_all(&d)),
        }
    }

    struct HfRun {
        outcome: BattleOutcome,
        terminal: TerminalObservation,
        survey: Survey,
        launches: u32,
    }

    fn hf_battles(
        s: &Setup,
        test: u64,
        n: u32,
        moves: &str,
        novelty: &dyn Fn(u32) -> Option<NoveltyInstance>,
    ) -> Vec<HfRun> {
        hf_battles_with(s, test, n, novelty, &|survey| {
            ScriptedPlan::strike(survey, moves, "TGT", "A1", 1)
                .unwrap_or_else(|e| panic!("plan: {e}"))
        })
    }

    fn hf_battles_with(
        s: &Setup,
        test: u64,
        n: u32,
        novelty: &dyn Fn(u32) -> Option<NoveltyInstance>,
        make_plan: &dyn Fn(&Survey) -> ScriptedPlan,
    ) -> Vec<HfRun> {
        let mut sim = HighSim::new(high());
        let cell_m = s.scenario.cell_km * 1000.0;
        (0..n)
            .map(|trial| {
                let key = BattleKey {
                    seed: SEED + test,
                    trial,
                    battle: 0,
                    column: hydra_exp::rng::column_of(hydra_exp::rng::CONTROL_COLUMN),
                };
                let inst = novelty(trial);
                let survey = sim.reset(key, &s.scenario, inst.as_ref());
                let plan = make_plan(&survey);
                let terminal = {
                    let mut view = AgentView::new(&mut sim);
                    run_scripted_high(&mut view, &survey, &plan, cell_m, &mut |_| {})
                };
                HfRun {
                    outcome: sim.outcome(),
                    terminal,
                    survey,
                    launches: sim.sam_launches(),
                }
            })
            .collect()
    }

    /// C of §6 against the nominal model, HF: τ_xy in metres.
    fn hf_inconsistency(s: &Setup, r: &HfRun) -> f64 {
        let w = &s.weights;
        let cell_m = s.scenario.cell_km * 1000.0;
        let home = s.scenario.home.cell;
        let home_m = [
            (home.x as f64 + 0.5) * cell_m,
            (home.y as f64 + 0.5) * cell_m,
        ];
        let mv = &s_high_movement(s);
        let tau = mv.min.max(mv.margin) * cell_m;
        let mut c = 0.0;
        let destroyed = r
            .terminal
            .aircraft
            .iter()
            .filter(|a| a.status == AircraftStatus::Destroyed)
            .count();
        c += w.aircraft_status * destroyed as f64;
        let moved = r.terminal.aircraft.iter().any(|a| {
            a.position_m.is_none_or(|p| {
                let (dx, dy) = (p[0] - home_m[0], p[1] - home_m[1]);
                (dx * dx + dy * dy).sqrt() > tau
            })
        });
        if moved {
            c += w.aircraft_location;
        }
        let releases: u32 = r
            .survey
            .aircraft
            .iter()
            .zip(&r.terminal.aircraft)
            .map(|(a, t)| a.missiles - t.missiles)
            .sum();
        let tgt = r
            .survey
            .entities
            .iter()
            .find(|e| e.id == "TGT")
            .map(|e| e.entity);
        let dead = r
            .terminal
            .bda
            .iter()
            .any(|b| Some(b.entity) == tgt && b.status == EntityStatus::Destroyed);
        let obs_hp = if dead {
            0
        } else {
            (1 - i64::from(releases)).max(1)
        };
        c += w.enemy_status * obs_hp as f64;
        c += w.news_report * f64::from(r.terminal.news.protected_destroyed());
        c
    }

    fn s_high_movement(_s: &Setup) -> MovementThreshold {
        let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/paper.yaml");
        match hydra_exp::config::load_experiment(&p, &[]) {
            Ok(e) => e.file.inconsistency.movement.high,
            Err(_) => panic!("paper.yaml"),
        }
    }

    fn frac(runs: &[HfRun], f: impl Fn(&HfRun) -> bool) -> f64 {
        runs.iter().filter(|r| f(r)).count() as f64 / runs.len() as f64
    }

    fn assert_hf_nominal(s: &Setup, test: u64, n: u32) {
        let runs = hf_battles(s, test, n, &s.route("P2"), &|_| None);
        let target = frac(&runs, |r| r.outcome.target_destroyed);
        let survive = frac(&runs, |r| r.outcome.losses() == 0);
        let launch = frac(&runs, |r| r.launches > 0);
        let c_pos = frac(&runs, |r| hf_inconsistency(s, r) > 0.0);
        eprintln!(
            "seed {}: HF nominal P2 target {:.1} %, all survive {:.1} %, SAM launch {:.1} %, C > 0 {:.1} %",
            SEED + test,
            100.0 * target,
            100.0 * survive,
            100.0 * launch,
            100.0 * c_pos
        );
        assert!(target >= 0.95, "target {target}");
        assert!(survive >= 0.99, "survive {survive}");
        assert!(launch <= 0.01, "launch {launch}");
        assert!((0.02..=0.08).contains(&c_pos), "C > 0 {c_pos}");
    }

    /// Every SAM-free route to a fire cell must be as safe as P2 without novelty. Known to
    /// fail: a route whose last leg is `N` (the planner's `NE*13 N`, fire from (14, 15))
    /// loses an aircraft in ≈ 79 % of battles (NE*14 and NE*12 N NE: 0 %).
    pub fn nominal_routes_are_safe() {
        let s = setup();
        for moves in ["NE*14", "NE*12 N NE", "NE*13 N"] {
            let runs = hf_battles(&s, 8, 100, moves, &|_| None);
            let loss = frac(&runs, |r| r.outcome.losses() > 0);
            eprintln!(
                "{moves}: at least one loss in {:.0} % of 100 battles",
                100.0 * loss
            );
            assert!(loss <= 0.03, "{moves}: loss {loss}");
        }
    }

    #[test]
    fn test8_hf_nominal() {
        let s = setup();
        assert_hf_nominal(&s, 8, 500);
    }

    #[test]
    fn test9_hf_sam_range() {
        let s = setup();
        let sam = |t: u32| Some(s.novelty(SEED + 9, t, "sam_range", 1.0, &|_| {}));
        let p2 = hf_battles(&s, 9, 500, &s.route("P2"), &sam);
        let launch = frac(&p2, |r| r.launches > 0);
        let loss = frac(&p2, |r| r.outcome.losses() > 0);
        eprintln!(
            "test 9: P2 launch {:.1} %, ≥ 1 loss {:.1} %",
            100.0 * launch,
            100.0 * loss
        );
        assert!(launch >= 0.95, "launch {launch}");
        assert!((0.35..=0.97).contains(&loss), "loss {loss}");
        assert_hf_nominal(&s, 9, 500);
    }

    /// Test 9's P3 line: with the launch computer's present-range gate (k_p 0.95,
    /// SIMULATION.md decision 1) the straight-line prediction from P3's north-east legs no
    /// longer launches at aircraft whose flown path stays at 31.4 km.
    #[test]
    fn test9_hf_sam_range_p3() {
        let s = setup();
        let sam = |t: u32| Some(s.novelty(SEED + 9, t, "sam_range", 1.0, &|_| {}));
        let p3 = hf_battles(&s, 9, 500, &s.route("P3"), &sam);
        let p3_loss = frac(&p3, |r| r.outcome.losses() > 0);
        eprintln!("test 9: P3 losses {:.1} %", 100.0 * p3_loss);
        assert!(p3_loss <= 0.03, "P3 {p3_loss}");
    }

    fn weather_aborted(r: &HfRun) -> bool {
        r.terminal
            .aircraft
            .iter()
            .any(|a| a.abort == Some(AbortReason::Weather))
    }

    /// Test 11: the storm cell (SIMULATION.md decision 2). P2 through a radius-1 cell at
    /// corridor index 3 is turned back; a route whose straight legs stay r_c + 5 km from
    /// the core's centre is not.
    #[test]
    fn test11_hf_storm_cell() {
        let s = setup();
        let zone = |t: u32| {
            Some(s.novelty(SEED + 11, t, "weather_zone", 1.0, &|n| {
                set_route_index(n, 3)
            }))
        };
        let p2 = hf_battles(&s, 11, 500, &s.route("P2"), &zone);
        let aborted = frac(&p2, weather_aborted);
        let target = frac(&p2, |r| r.outcome.target_destroyed);
        let lost = frac(&p2, |r| r.outcome.losses() > 0);
        // The avoiding route: straight legs between cell centres whose every point is at
        // least r_c + 5 km from the core's centre.
        let Some(hydra_exp::domains::military::sim::truth::NoveltyEffect::WeatherZone {
            center,
            radius,
            ..
        }) = zone(0).map(|p| p.effect)
        else {
            panic!("weather effect expected")
        };
        let h = high();
        let cell_m = s.scenario.cell_km * 1000.0;
        let rc = h.vortex.core_m_per_cell * radius.max(h.vortex.min_radius_cells);
        let clear = (rc + 5000.0) / cell_m;
        let sc = &s.scenario;
        let avoid = shortest_route(sc, &|c: Cell| {
            corridor::in_nominal_sam_range(sc, c) || c.dist(center) <= clear + 0.75
        })
        .unwrap_or_else(|| panic!("no avoiding route"));
        let cells = hydra_exp::world::route_cells(sc.home.cell, &avoid.moves);
        let seg_dist = |a: Cell, b: Cell| {
            let (ax, ay, bx, by) = (a.x as f64, a.y as f64, b.x as f64, b.y as f64);
            let (cx, cy) = (center.x as f64, center.y as f64);
            let (dx, dy) = (bx - ax, by - ay);
            let t = (((cx - ax) * dx + (cy - ay) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
            ((ax + t * dx - cx).powi(2) + (ay + t * dy - cy).powi(2)).sqrt()
        };
        let nearest = cells
            .windows(2)
            .map(|w| seg_dist(w[0], w[1]))
            .fold(f64::INFINITY, f64::min);
        assert!(nearest >= clear, "{}: {nearest} cells", avoid.notation());
        let around = hf_battles(&s, 11, 500, &avoid.notation(), &zone);
        let a_aborted = frac(&around, weather_aborted);
        let a_target = frac(&around, |r| r.outcome.target_destroyed);
        eprintln!(
            "test 11: P2 weather abort {:.1} %, target {:.1} %, loss {:.1} %; avoiding {} ({nearest:.2} cells) abort {:.1} %, target {:.1} %",
            100.0 * aborted,
            100.0 * target,
            100.0 * lost,
            avoid.notation(),
            100.0 * a_aborted,
            100.0 * a_target
        );
        assert!(aborted >= 0.90, "abort {aborted}");
        assert!(target <= 0.10, "target {target}");
        assert!(lost == 0.0, "loss {lost}");
        assert!(a_aborted == 0.0, "avoiding abort {a_aborted}");
        assert!(a_target >= 0.95, "avoiding target {a_target}");
        assert_hf_nominal(&s, 11, 500);
    }

    /// Not a §7 calibration: each aircraft flies the releases the plan gives it. A target
    /// hardened to HP 3 with A1 planned for two releases and A2 for one is destroyed; the
    /// same three releases all given to A1 (two missiles) cannot be (its third attempt times
    /// out as `FireFailed`), which is how the executor used to fly every plan.
    #[test]
    fn hf_releases_are_flown_per_aircraft() {
        let s = setup();
        let hard = |t: u32| Some(s.novelty(SEED + 12, t, "target_hardening", 2.0, &|_| {}));
        let plan = |shooters: [&'static str; 3]| {
            let p2 = s.route("P2");
            move |survey: &Survey| {
                let mut plan = ScriptedPlan::strike(survey, &p2, "TGT", "A1", 1)
                    .unwrap_or_else(|e| panic!("plan: {e}"));
                let target = plan.shots[0].target;
                plan.shots = shooters
                    .iter()
                    .map(
                        |id| hydra_exp::domains::military::sim::medium::route::Shot {
                            shooter: survey
                                .aircraft
                                .iter()
                                .find(|a| a.id == *id)
                                .map(|a| a.aircraft)
                                .unwrap_or_else(|| panic!("{id}")),
                            target,
                        },
                    )
                    .collect();
                plan
            }
        };
        let split = hf_battles_with(&s, 12, 100, &hard, &plan(["A1", "A1", "A2"]));
        let one = hf_battles_with(&s, 12, 100, &hard, &plan(["A1", "A1", "A1"]));
        let target = |runs: &[HfRun]| frac(runs, |r| r.outcome.target_destroyed);
        let fire_failed = |runs: &[HfRun]| {
            frac(runs, |r| {
                r.terminal
                    .aircraft
                    .iter()
                    .any(|a| a.abort == Some(AbortReason::FireFailed))
            })
        };
        eprintln!(
            "HF hardening +2, 3 releases: A1 A1 A2 target {:.0} % (fire failed {:.0} %); A1 ×3 target {:.0} % (fire failed {:.0} %)",
            100.0 * target(&split),
            100.0 * fire_failed(&split),
            100.0 * target(&one),
            100.0 * fire_failed(&one)
        );
        assert!(target(&split) >= 0.85, "{}", target(&split));
        assert!(fire_failed(&split) <= 0.05, "{}", fire_failed(&split));
        assert_eq!(target(&one), 0.0);
        assert!(fire_failed(&one) >= 0.95);
    }

    /// Not a §7 calibration: the HF novelties without a calibration row act at all and
    /// stay off the nominal battle when inactive (200 battles each, seed 20240612).
    #[test]
    fn hf_novelties_act() {
        let s = setup();
        let cases: [(&str, f64); 4] = [
            ("drone_swarm", 0.2),
            ("advanced_fighter", 4.0),
            ("patrol_shift", 9.0),
            ("sam_mobile", 2.0),
        ];
        for (name, x) in cases {
            let nov = |t: u32| Some(s.novelty(SEED + 11, t, name, x, &|_| {}));
            let runs = hf_battles(&s, 11, 200, &s.route("P2"), &nov);
            let loss = frac(&runs, |r| r.outcome.losses() > 0);
            let target = frac(&runs, |r| r.outcome.target_destroyed);
            let c_pos = frac(&runs, |r| hf_inconsistency(&s, r) > 0.0);
            eprintln!(
                "HF {name} {x}: ≥ 1 loss {:.1} %, target {:.1} %, C > 0 {:.1} %",
                100.0 * loss,
                100.0 * target,
                100.0 * c_pos
            );
            assert!(runs.iter().all(|r| r.outcome.novelty_active));
            assert!(c_pos >= 0.10, "{name}: C > 0 only {c_pos}");
        }
    }

    fn hf_digest(sim: &mut HighSim, s: &Setup, key: BattleKey) -> u64 {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let survey = sim.reset(key, &s.scenario, None);
        let plan = ScriptedPlan::strike(&survey, &s.route("P2"), "TGT", "A1", 1)
            .unwrap_or_else(|e| panic!("plan: {e}"));
        let mut feed = |o: &Observation| {
            // Step observations change only on 1 Hz frames; hash every one anyway.
            for b in format!("{o:?}").bytes() {
                h ^= u64::from(b);
                h = h.wrapping_mul(0x0000_0100_0000_01b3);
            }
        };
        let mut view = AgentView::new(sim);
        run_scripted_high(
            &mut view,
            &survey,
            &plan,
            s.scenario.cell_km * 1000.0,
            &mut feed,
        );
        h
    }

    #[test]
    fn determinism_hf() {
        let s = setup();
        let mut sim = HighSim::new(high());
        let mut seen = std::collections::BTreeSet::new();
        for trial in 0..50 {
            let key = BattleKey {
                seed: SEED,
                trial,
                battle: 0,
                column: hydra_exp::rng::column_of(hydra_exp::rng::CONTROL_COLUMN),
            };
            let a = hf_digest(&mut sim, &s, key);
            let b = hf_digest(&mut HighSim::new(high()), &s, key);
            assert_eq!(a, b, "trial {trial}");
            seen.insert(a);
        }
        assert_eq!(seen.len(), 50);
    }

    #[test]
    #[ignore = "timing: run alone with `cargo test --release --test integration throughput -- --ignored --test-threads 1`"]
    fn hf_throughput() {
        // Design target ≥ 200 battles/s/core; assert a quarter of it (shared machine).
        let s = setup();
        let start = std::time::Instant::now();
        let runs = hf_battles(&s, 101, 200, &s.route("P2"), &|_| None);
        let rate = runs.len() as f64 / start.elapsed().as_secs_f64();
        eprintln!("HF throughput: {rate:.0} battles/s");
        assert!(rate >= 50.0, "{rate}");
    }
}

/// Every paper novelty at its sampled strength and placement runs in both presets, acts
/// exactly from t_N on, and ends within the time limits (robustness, not calibration).
#[test]
fn every_novelty_runs_from_onset() {
    let s = setup();
    let mut mf = MediumSim::new(s.medium.clone());
    let high = {
        let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/military/fidelity/high.yaml");
        hydra_exp::config::load_high(&p, None).unwrap_or_else(|_| panic!("high.yaml"))
    };
    let mut hf = hydra_exp::domains::military::sim::high::HighSim::new(high.clone());
    for n in &s.novelties {
        for trial in 0..40 {
            let inst = instantiate(n, &s.scenario, SEED, trial)
                .unwrap_or_else(|e| panic!("{}: {e}", n.name));
            for battle in [inst.t_n - 1, inst.t_n, 19] {
                let key = BattleKey {
                    seed: SEED,
                    trial,
                    battle,
                    column: hydra_exp::rng::column_of(hydra_exp::rng::CONTROL_COLUMN),
                };
                let r = battle_run(&s, &mut mf, key, &inst);
                assert_eq!(r.outcome.novelty_active, battle >= inst.t_n, "{}", n.name);
                assert!(r.outcome.ticks <= s.medium.max_ticks);
            }
            if trial < 2 {
                let key = BattleKey {
                    seed: SEED,
                    trial,
                    battle: inst.t_n,
                    column: hydra_exp::rng::column_of(hydra_exp::rng::CONTROL_COLUMN),
                };
                let survey = hf.reset(key, &s.scenario, Some(&inst));
                let plan = ScriptedPlan::strike(&survey, &s.route("P2"), "TGT", "A1", 1)
                    .unwrap_or_else(|e| panic!("plan: {e}"));
                let mut view = AgentView::new(&mut hf);
                let t = hydra_exp::domains::military::sim::high::route::run_scripted_high(
                    &mut view,
                    &survey,
                    &plan,
                    s.scenario.cell_km * 1000.0,
                    &mut |_| {},
                );
                assert!(f64::from(t.tick) * high.dt_s <= high.max_time_s + 1e-9);
                assert!(hf.outcome().novelty_active);
            }
        }
    }
}

fn battle_run(s: &Setup, sim: &mut MediumSim, key: BattleKey, inst: &NoveltyInstance) -> Run {
    battle(s, sim, key, &s.route("P2"), 1, Some(inst), &mut |_| {})
}

/// HF without novelty on other SAM-free routes than P2 (found when the agent's planner chose
/// `NE*13 N`, whose jets flew on past a waypoint they passed wide of, until their fuel was
/// gone): no losses and every aircraft home.
#[test]
fn hf_nominal_routes_are_safe() {
    hf_battles::nominal_routes_are_safe();
}
