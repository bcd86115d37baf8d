//! Fuzz target: arbitrary bytes through reader, parser and checks; if the input holds a
//! domain and a problem separated by a NUL byte, they are also checked together and
//! grounded (with a small operator limit); a third NUL-separated part is read as a timed
//! plan and validated with Δt = 1 (at most 1000 time steps). Any panic, overflow or hang
//! is a bug.
#![no_main]

#[path = "../../../src/diagnostic.rs"]
#[allow(dead_code, unused_imports)]
mod diagnostic;
#[path = "../../../src/pddl/mod.rs"]
#[allow(dead_code, unused_imports)]
mod pddl;

use libfuzzer_sys::fuzz_target;
use pddl::check::{check_domain, check_problem, CheckOptions};
use pddl::grounder::{ground, GroundOptions};
use pddl::{parse_file, PddlFile};

fuzz_target!(|data: &[u8]| {
    let (first, second) = match data.iter().position(|&b| b == 0) {
        Some(i) => (&data[..i], Some(&data[i + 1..])),
        None => (data, None),
    };
    let parsed = parse_file(first, "fuzz.pddl");
    let text = String::from_utf8_lossy(first);
    match &parsed {
        Ok(PddlFile::Domain(d)) => {
            let diags = check_domain(d, CheckOptions::default());
            for x in &diags {
                let _ = x.render(&text);
            }
            let _ = pddl::print::print_domain(d);
            if let Some(second) = second {
                let (second, third) = match second.iter().position(|&b| b == 0) {
                    Some(i) => (&second[..i], Some(&second[i + 1..])),
                    None => (second, None),
                };
                if let Ok(PddlFile::Problem(p)) = parse_file(second, "fuzz-problem.pddl") {
                    let diags2 = check_problem(d, &p, CheckOptions::default());
                    let ok = !pddl::check::has_errors(&diags) && !pddl::check::has_errors(&diags2);
                    if ok {
                        let opts = GroundOptions {
                            max_operators: 10_000,
                            ..GroundOptions::default()
                        };
                        if let Ok(g) = ground(d, &p, &opts) {
                            let _ = g.goal_holds(&g.init);
                            if let Some(plan_bytes) = third {
                                let text = String::from_utf8_lossy(plan_bytes);
                                if let Ok(plan) = pddl::plan::parse_plan(&text, "fuzz.plan") {
                                    let vopts = pddl::validate::ValidateOptions {
                                        max_time_steps: 1000,
                                        max_cascade_rounds: 100,
                                        ..Default::default()
                                    };
                                    let _ =
                                        pddl::validate::validate_grounded(&g, &plan, 1.0, &vopts);
                                }
                            }
                        }
                    }
                }
            }
        }
        Ok(PddlFile::Problem(p)) => {
            let _ = pddl::print::print_problem(p);
        }
        Err(e) => {
            let _ = e.render(&text);
        }
    }
});
