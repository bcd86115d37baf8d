//! Inputs at the nesting limit and very wide expressions go through every stage (parse,
//! check, print, ground, evaluate, validate) on an ordinary test thread without overflow.

use hydra_exp::pddl::check::{check_domain, check_problem, has_errors, CheckOptions};
use hydra_exp::pddl::grounder::{ground, GroundOptions};
use hydra_exp::pddl::parse::MAX_DEPTH;
use hydra_exp::pddl::print::print_domain;
use hydra_exp::pddl::{parse_domain, parse_plan, parse_problem, validate_plan};

fn domain_text(depth: usize, width: usize) -> String {
    // Precondition nested `depth - 2` levels (the comparison and its operands add two).
    let n = depth - 3;
    let nested_formula = format!("{}(> (x) -1){}", "(and ".repeat(n), ")".repeat(n));
    let nested_expr = format!("{}(x){}", "(- ".repeat(n), ")".repeat(n));
    let wide: Vec<String> = (0..width).map(|i| format!("{}", i % 7)).collect();
    format!(
        "(define (domain stress) (:requirements :fluents :time) (:predicates (done))
         (:functions (x) (y))
         (:action go :parameters () :precondition {nested_formula}
            :effect (and (done) (assign (y) (+ {} )) (assign (x) {nested_expr})))
         (:process tick :parameters () :precondition (not (done))
            :effect (increase (x) (* #t (+ 1 0))))
        )",
        wide.join(" ")
    )
}

#[test]
fn limit_depth_and_wide_sums_work_everywhere() {
    let text = domain_text(MAX_DEPTH, 20_000);
    let d = parse_domain(&text, "stress.pddl").unwrap_or_else(|e| panic!("{}", e.render(&text)));
    assert!(!has_errors(&check_domain(&d, CheckOptions::default())));
    let printed = print_domain(&d);
    let again = parse_domain(&printed, "printed").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(d, again);
    let ptext = "(define (problem s) (:domain stress) (:init (= (x) 2) (= (y) 0)) (:goal (done)))";
    let p = parse_problem(ptext, "p.pddl").unwrap_or_else(|e| panic!("{e}"));
    assert!(!has_errors(&check_problem(&d, &p, CheckOptions::default())));
    let g = ground(&d, &p, &GroundOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let plan = parse_plan("0: (go)\n", "plan").unwrap_or_default();
    let r = validate_plan(&d, &p, &plan, 1.0);
    assert!(r.is_valid(), "{:?} {:?}", r.error, r.failure);
    // sum of i % 7 for i < 20000
    let want: f64 = (0..20_000).map(|i| (i % 7) as f64).sum();
    let last = r
        .trajectory
        .last()
        .map(|t| t.state.clone())
        .unwrap_or(g.init.clone());
    assert_eq!(g.value_of(&last, "y", &[]), Some(want));
    // (- (- ... (x))) with an odd/even number of negations
    let n = MAX_DEPTH - 3;
    let x = if n % 2 == 0 { 2.0 } else { -2.0 };
    assert_eq!(g.value_of(&last, "x", &[]), Some(x));
}

#[test]
fn one_level_past_the_limit_is_rejected() {
    let text = domain_text(MAX_DEPTH + 2, 3);
    let e = parse_domain(&text, "stress.pddl").err();
    assert!(e.is_some_and(|e| e.message.contains("nesting too deep")));
}
