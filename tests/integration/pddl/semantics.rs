//! The execution semantics documented in docs/pddl.md: static folding, reachability
//! pruning, summed process effects, event cascades, effect conflicts.

use hydra_exp::pddl::ground::Grounded;
use hydra_exp::pddl::grounder::{ground, GroundOptions};
use hydra_exp::pddl::validate::validate_plan;
use hydra_exp::pddl::{parse_domain, parse_plan, parse_problem, Domain, Problem};

const DOMAIN: &str = "
(define (domain sem)
  (:requirements :typing :fluents :time :negative-preconditions :conditional-effects)
  (:types tank)
  (:predicates (linked ?a - tank ?b - tank) (open ?a - tank) (alarm) (never) (counted))
  (:functions (level ?t - tank) (rate) (cap) (n))
  (:action open :parameters (?a - tank ?b - tank)
    :precondition (and (linked ?a ?b) (not (open ?a)))
    :effect (open ?a))
  (:action ghost :parameters (?a - tank)
    :precondition (never)
    :effect (alarm))
  (:action clash :parameters ()
    :precondition ()
    :effect (and (assign (n) 1) (increase (n) 2)))
  (:action twice :parameters ()
    :precondition ()
    :effect (and (increase (n) 1) (increase (n) 2)
                 (when (alarm) (counted))))
  (:process fill :parameters (?a - tank)
    :precondition (open ?a)
    :effect (increase (level ?a) (* #t (rate))))
  (:process fill-more :parameters (?a - tank)
    :precondition (open ?a)
    :effect (increase (level ?a) (* #t 1)))
  (:event overflow :parameters (?a - tank)
    :precondition (and (>= (level ?a) (cap)) (not (alarm)))
    :effect (alarm))
  (:event loud :parameters ()
    :precondition (alarm)
    :effect (alarm))
)";

const PROBLEM: &str = "
(define (problem sem1) (:domain sem)
  (:objects t1 t2 t3 - tank)
  (:init (linked t1 t2) (= (level t1) 0) (= (level t2) 0) (= (level t3) 0)
         (= (rate) 2) (= (cap) 9) (= (n) 0))
  (:goal (alarm)))";

fn model() -> (Domain, Problem, Grounded) {
    let d = parse_domain(DOMAIN, "sem.pddl").unwrap_or_else(|e| panic!("{}", e.render(DOMAIN)));
    let p = parse_problem(PROBLEM, "sem1.pddl").unwrap_or_else(|e| panic!("{}", e.render(PROBLEM)));
    let g = ground(&d, &p, &GroundOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    (d, p, g)
}

#[test]
fn statics_are_folded_and_unreachable_operators_pruned() {
    let (_, _, g) = model();
    // `linked` is static: only (open t1 t2) survives; `ghost` needs the unreachable `never`.
    let names: Vec<String> = g.actions.iter().map(|a| a.display_name()).collect();
    assert_eq!(names, vec!["(open t1 t2)", "(clash)", "(twice)"]);
    assert!(g.atom_id("linked", &["t1", "t2"]).is_none());
    assert!(g.atom_true(&g.init, "linked", &["t1", "t2"]));
    assert!(g.atom_id("never", &[]).is_none());
    // `rate` and `cap` are static (folded), `level` and `n` are fluents.
    assert!(g.fluent_id("rate", &[]).is_none());
    assert!(g.fluent_id("level", &["t1"]).is_some());
    // fill/fill-more only for t1 (the only tank that can be opened).
    assert_eq!(g.processes.len(), 2);
}

#[test]
fn processes_sum_and_events_fire_once_per_change() {
    let (d, p, _) = model();
    // level t1 grows by (2 + 1) per time unit; at t=3 it is 9 >= cap: overflow -> alarm.
    let plan = parse_plan("0: (open t1 t2)\n3: @planend\n", "plan").unwrap_or_default();
    let r = validate_plan(&d, &p, &plan, 1.0);
    assert!(r.is_valid(), "{:?} {:?}", r.error, r.failure);
    let g = r.grounded.as_ref().unwrap_or_else(|| panic!("no model"));
    let at2 = r
        .trajectory
        .iter()
        .find(|t| t.time == 2.0)
        .map(|t| &t.state);
    let at2 = at2.unwrap_or_else(|| panic!("no state at t=2"));
    assert_eq!(g.value_of(at2, "level", &["t1"]), Some(6.0));
    assert!(!g.atom_true(at2, "alarm", &[]));
    let end = &r.trajectory[r.trajectory.len() - 1].state;
    assert_eq!(g.value_of(end, "level", &["t1"]), Some(9.0));
    assert!(g.atom_true(end, "alarm", &[]));
    // `loud` keeps holding but changes nothing: the cascade stops instead of hitting the limit.
}

#[test]
fn additive_effects_sum_and_assign_conflicts_are_errors() {
    let (d, p, g) = model();
    let twice = g.action_index("twice", &[]).unwrap_or(usize::MAX);
    let mut out = g.init.clone();
    assert!(g.apply(&g.actions[twice], &g.init, &mut out).is_ok());
    assert_eq!(g.value_of(&out, "n", &[]), Some(3.0));
    assert!(!g.atom_true(&out, "counted", &[]));
    let plan = parse_plan("0: (clash)\n", "plan").unwrap_or_default();
    let r = validate_plan(&d, &p, &plan, 1.0);
    let f = r.failure.unwrap_or_else(|| panic!("clash accepted"));
    assert_eq!(f.step, Some(0));
    assert!(f.reason.contains("conflicting"), "{}", f.reason);
}

#[test]
fn failures_name_the_step_time_and_reason() {
    let (d, p, _) = model();
    let plan = parse_plan("0: (open t1 t2)\n1: (open t1 t2)\n", "plan").unwrap_or_default();
    let r = validate_plan(&d, &p, &plan, 1.0);
    let f = r.failure.unwrap_or_else(|| panic!("accepted"));
    assert_eq!((f.step, f.time), (Some(1), 1.0));
    assert!(f.reason.contains("(open t1) is true"), "{}", f.reason);
    let plan = parse_plan("0.5: (open t1 t2)\n", "plan").unwrap_or_default();
    let r = validate_plan(&d, &p, &plan, 1.0);
    let reason = r.failure.map(|f| f.reason).unwrap_or_default();
    assert!(reason.contains("not a multiple"), "{reason}");
    let plan = parse_plan("0: (open t2 t1)\n", "plan").unwrap_or_default();
    let r = validate_plan(&d, &p, &plan, 1.0);
    let reason = r.failure.map(|f| f.reason).unwrap_or_default();
    assert!(reason.contains("not a ground action"), "{reason}");
}

#[test]
fn events_settle_even_when_some_fluent_is_undefined() {
    // `level t3` is never given a value in this variant: NaN must not look like a change.
    let problem = PROBLEM.replace("(= (level t3) 0)", "");
    let d = parse_domain(DOMAIN, "sem.pddl").unwrap_or_else(|e| panic!("{e}"));
    let p = parse_problem(&problem, "sem2.pddl").unwrap_or_else(|e| panic!("{e}"));
    let plan = parse_plan("0: (open t1 t2)\n4: @planend\n", "plan").unwrap_or_default();
    let r = validate_plan(&d, &p, &plan, 1.0);
    assert!(r.is_valid(), "{:?} {:?}", r.error, r.failure);
}
