//! A tiny breadth-first plan search over the grounded model, used only to (re)derive the
//! hand-checked plans under `tests/data/pddl/plans/` (run the ignored test
//! `find_benchmark_plans` to print them). Successors of a state: apply one applicable
//! action at the current time (events then fire), or let Δt pass (processes, then events).

use hydra_exp::pddl::ground::{Grounded, State};
use hydra_exp::pddl::plan::{Plan, PlanStep};
use hydra_exp::pddl::Span;
use std::collections::{HashSet, VecDeque};

fn key(s: &State) -> (Vec<u64>, Vec<u64>) {
    (
        s.atoms.clone(),
        s.fluents.iter().map(|v| v.to_bits()).collect(),
    )
}

struct Node {
    state: State,
    k: u64,
    parent: usize,
    action: Option<usize>,
}

/// Find a plan with at most `max_nodes` expansions; time horizon `max_steps` Δt steps.
pub fn bfs(g: &Grounded, delta: f64, max_nodes: usize, max_steps: u64) -> Option<Plan> {
    let mut scratch = g.scratch();
    let mut init = g.init.clone();
    g.fire_events(&mut init, 1000, &mut scratch).ok()?;
    let mut nodes = vec![Node {
        state: init.clone(),
        k: 0,
        parent: usize::MAX,
        action: None,
    }];
    let mut seen = HashSet::new();
    seen.insert(key(&init));
    let mut queue = VecDeque::from([0usize]);
    while let Some(i) = queue.pop_front() {
        if g.goal_holds(&nodes[i].state) {
            return Some(extract(g, &nodes, i, delta));
        }
        if nodes.len() > max_nodes {
            return None;
        }
        let (state, k) = (nodes[i].state.clone(), nodes[i].k);
        let mut succ: Vec<(State, u64, Option<usize>)> = Vec::new();
        for (ai, a) in g.actions.iter().enumerate() {
            if g.holds(&a.precondition, &state) {
                let mut next = state.clone();
                if g.apply(a, &state, &mut next).is_ok()
                    && g.fire_events(&mut next, 1000, &mut scratch).is_ok()
                {
                    succ.push((next, k, Some(ai)));
                }
            }
        }
        if k < max_steps {
            let mut next = state.clone();
            g.step_processes(&mut next, delta, &mut scratch);
            if g.fire_events(&mut next, 1000, &mut scratch).is_ok() {
                succ.push((next, k + 1, None));
            }
        }
        for (s, k2, action) in succ {
            if seen.insert(key(&s)) {
                nodes.push(Node {
                    state: s,
                    k: k2,
                    parent: i,
                    action,
                });
                queue.push_back(nodes.len() - 1);
            }
        }
    }
    None
}

fn extract(g: &Grounded, nodes: &[Node], mut i: usize, delta: f64) -> Plan {
    let end = nodes[i].k;
    let mut steps = Vec::new();
    while i != usize::MAX {
        if let Some(a) = nodes[i].action {
            let op = &g.actions[a];
            steps.push(PlanStep {
                time: nodes[i].k as f64 * delta,
                name: op.name.clone(),
                args: op.args.clone(),
                duration: None,
                span: Span::synthetic(),
            });
        }
        i = nodes[i].parent;
    }
    steps.reverse();
    Plan {
        steps,
        end_time: Some(end as f64 * delta),
    }
}
