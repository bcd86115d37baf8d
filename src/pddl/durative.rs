//! Durative actions and timed initial literals, compiled to plain PDDL+.
//!
//! Owns the standard compilation of PDDL 2.1 durative actions (levels 3–4) into
//! instantaneous actions, processes and events, so that grounding, the validator and the
//! planner only ever see PDDL+ (docs/pddl.md, "Durative actions"). For a durative action
//! `a` with parameters `P`:
//!
//! - `a@start P` (action): `at start` conditions ∧ ¬`(a@running P)`; `at start` effects,
//!   `(a@running P)`, clock `(a@clock P) := 0`, and each non-static duration bound stored in
//!   `(a@duration<i> P)` (bounds are evaluated in the state before the start);
//! - `a@run P` (process, while running): `(a@clock P)` grows by `#t`, plus the continuous
//!   effects;
//! - `a@end P` (action): running ∧ each duration constraint on the clock ∧ `at end`
//!   conditions; `at end` effects, ¬running, clock := 0;
//! - `a@invariant P` (event, if there are `over all` conditions): running ∧ ¬(over all) →
//!   `(a@invariant-broken)`;
//! - `a@overrun P` (event, if the duration has an upper bound): running ∧ clock past it →
//!   `(a@overran)`;
//! - the goal also needs ¬`(a@invariant-broken)`, ¬`(a@overran)` and no `a` running.
//!
//! Timed initial literals `(at t L)` become events `til@<k>` on a clock `(til@clock)` that a
//! process `til@tick` advances until the last literal's time. Negated literals in `:init`
//! are dropped (closed world). `?duration` becomes the fixed bound (outside `at end`, where
//! `check` guarantees an `(= ?duration E)`) or the clock (in `at end` parts).
//!
//! Invariants: models without durative actions or timed initial literals are
//! never compiled ([`needs_compilation`]), so their grounding is unchanged; every name the
//! compilation adds contains `@`, which the reader never produces inside a name that a
//! domain declares through `:predicates`, `:functions` or an operator (it is unusual
//! enough that a clash is reported by grounding as a duplicate rather than misread).

use super::ast::*;
use super::error::Span;
use super::plan::{Plan, PlanStep};
use std::collections::BTreeSet;

/// Name of the compiled start action of durative action `a`.
fn start_name(a: &str) -> String {
    format!("{a}@start")
}

/// Name of the compiled end action of durative action `a`.
fn end_name(a: &str) -> String {
    format!("{a}@end")
}

/// The 0-ary atom that records a broken `over all` condition of `a`.
pub fn invariant_broken_name(a: &str) -> String {
    format!("{a}@invariant-broken")
}

/// The 0-ary atom that records that `a` ran past its duration's upper bound.
pub fn overran_name(a: &str) -> String {
    format!("{a}@overran")
}

/// The 0-ary atom true from an instantaneous action or a start until time next passes: an
/// end may not follow them at the same time point (ends come first, see [`expand_plan`]).
const ACTED_NOW: &str = "happening@now";

/// The 0-ary atom true from an end until time next passes, when the model is compiled for
/// planning ([`compile`]): then at most one durative action ends per time point, so that
/// no plan depends on the order of simultaneous ends (Kairos and VAL treat simultaneous
/// happenings differently from a discretised sequence; docs/pddl.md).
const ENDED_NOW: &str = "ending@now";

/// The 0-ary atom true from a timed initial literal until time next passes, when the model
/// is compiled for planning: no action may happen at a literal's time point, as a plan that
/// needs one there depends on how simultaneous happenings are ordered (VAL requires them
/// non-interfering; Kairos applies the literal's consequences after the action).
const TIMED_NOW: &str = "til@now";

/// Whether the model uses anything this module compiles away.
pub fn needs_compilation(domain: &Domain, problem: &Problem) -> bool {
    !domain.durative_actions.is_empty()
        || problem
            .init
            .iter()
            .any(|i| matches!(i, InitItem::Timed(..)))
}

/// Whether `#t` occurs in `e`.
pub fn mentions_time_delta(e: &Expr) -> bool {
    match e {
        Expr::TimeDelta(_) => true,
        Expr::Op(_, args, _) => args.iter().any(mentions_time_delta),
        _ => false,
    }
}

fn syn(text: impl Into<String>) -> Name {
    Name::new(text)
}

fn app(name: impl Into<String>, args: Vec<Term>) -> Application {
    Application {
        name: syn(name),
        args,
        span: Span::synthetic(),
    }
}

fn and(parts: Vec<Formula>) -> Formula {
    Formula::And(parts, Span::synthetic())
}

fn not(f: Formula) -> Formula {
    Formula::Not(Box::new(f), Span::synthetic())
}

fn cmp(op: CmpOp, a: Expr, b: Expr) -> Formula {
    Formula::Compare(op, a, b, Span::synthetic())
}

fn numeric(op: AssignOp, target: Application, value: Expr) -> Effect {
    Effect::Numeric(op, target, value, Span::synthetic())
}

/// `e` with every `?duration` replaced by `d`.
fn subst_expr(e: &Expr, d: &Expr) -> Expr {
    match e {
        Expr::Duration(_) => d.clone(),
        Expr::Op(op, args, s) => Expr::Op(
            *op,
            args.iter().map(|a| subst_expr(a, d)).collect(),
            s.clone(),
        ),
        other => other.clone(),
    }
}

fn subst_formula(f: &Formula, d: &Expr) -> Formula {
    let sub = |g: &Formula| Box::new(subst_formula(g, d));
    match f {
        Formula::And(fs, s) => {
            Formula::And(fs.iter().map(|g| subst_formula(g, d)).collect(), s.clone())
        }
        Formula::Or(fs, s) => {
            Formula::Or(fs.iter().map(|g| subst_formula(g, d)).collect(), s.clone())
        }
        Formula::Not(g, s) => Formula::Not(sub(g), s.clone()),
        Formula::Imply(a, b, s) => Formula::Imply(sub(a), sub(b), s.clone()),
        Formula::Exists(v, b, s) => Formula::Exists(v.clone(), sub(b), s.clone()),
        Formula::Forall(v, b, s) => Formula::Forall(v.clone(), sub(b), s.clone()),
        Formula::Compare(op, a, b, s) => {
            Formula::Compare(*op, subst_expr(a, d), subst_expr(b, d), s.clone())
        }
        Formula::Atom(_) | Formula::Equal(..) => f.clone(),
    }
}

fn subst_effect(e: &Effect, d: &Expr) -> Effect {
    match e {
        Effect::And(es, s) => {
            Effect::And(es.iter().map(|x| subst_effect(x, d)).collect(), s.clone())
        }
        Effect::Forall(v, b, s) => {
            Effect::Forall(v.clone(), Box::new(subst_effect(b, d)), s.clone())
        }
        Effect::When(c, b, s) => {
            Effect::When(subst_formula(c, d), Box::new(subst_effect(b, d)), s.clone())
        }
        Effect::Numeric(op, t, v, s) => {
            Effect::Numeric(*op, t.clone(), subst_expr(v, d), s.clone())
        }
        Effect::Add(_) | Effect::Delete(..) => e.clone(),
    }
}

fn effect_targets(e: &Effect, out: &mut BTreeSet<String>) {
    match e {
        Effect::And(es, _) => es.iter().for_each(|x| effect_targets(x, out)),
        Effect::Forall(_, b, _) | Effect::When(_, b, _) => effect_targets(b, out),
        Effect::Numeric(_, t, _, _) => {
            out.insert(t.name.text.clone());
        }
        Effect::Add(_) | Effect::Delete(..) => {}
    }
}

/// Whether `e` has the same value in every state (numbers and never-updated functions).
fn is_static(e: &Expr, changed: &BTreeSet<String>) -> bool {
    match e {
        Expr::Number(..) => true,
        Expr::Fluent(a) => !changed.contains(&a.name.text),
        Expr::Op(_, args, _) => args.iter().all(|a| is_static(a, changed)),
        Expr::TimeDelta(_) | Expr::TotalTime(_) | Expr::Duration(_) => false,
    }
}

fn conditions(da: &DurativeAction, when: TimeSpec, d: &Expr) -> Vec<Formula> {
    da.condition
        .iter()
        .filter(|c| c.when == when)
        .map(|c| subst_formula(&c.formula, d))
        .collect()
}

fn effects(da: &DurativeAction, when: EffectTime, d: &Expr) -> Vec<Effect> {
    da.effect
        .iter()
        .filter(|e| e.when == when)
        .map(|e| subst_effect(&e.effect, d))
        .collect()
}

/// Operator with the durative action's parameters.
fn operator(
    kind: OperatorKind,
    name: String,
    da: &DurativeAction,
    pre: Formula,
    eff: Vec<Effect>,
) -> Operator {
    Operator {
        kind,
        name: syn(name),
        params: da.params.clone(),
        precondition: pre,
        effect: Effect::And(eff, Span::synthetic()),
        span: da.span.clone(),
    }
}

/// Declare the 0-ary predicate `name`.
fn declare_flag(d: &mut Domain, name: &str) {
    d.predicates.push(PredicateDecl {
        name: syn(name),
        params: Vec::new(),
        span: Span::synthetic(),
    });
}

/// Event `a@<suffix> P`: while `a` runs and `violated` holds, set the 0-ary `flag`.
/// Returns the goal conjunct ¬`flag`.
fn violation_event(
    d: &mut Domain,
    da: &DurativeAction,
    running: &Application,
    suffix: &str,
    flag: &str,
    violated: Formula,
) -> Formula {
    declare_flag(d, flag);
    let pre = and(vec![Formula::Atom(running.clone()), violated]);
    d.operators.push(operator(
        OperatorKind::Event,
        format!("{}@{suffix}", da.name.text),
        da,
        pre,
        vec![Effect::Add(app(flag, Vec::new()))],
    ));
    not(Formula::Atom(app(flag, Vec::new())))
}

/// Compile one durative action into `d`; returns the goal conjuncts it needs.
fn compile_action(
    da: &DurativeAction,
    changed: &BTreeSet<String>,
    exclusive_ends: bool,
    d: &mut Domain,
) -> Vec<Formula> {
    let n = &da.name.text;
    let args: Vec<Term> = da
        .params
        .iter()
        .map(|p| Term::Var(p.name.clone()))
        .collect();
    let running = app(format!("{n}@running"), args.clone());
    let clock_app = app(format!("{n}@clock"), args.clone());
    let clock = Expr::Fluent(clock_app.clone());
    d.predicates.push(PredicateDecl {
        name: syn(format!("{n}@running")),
        params: da.params.clone(),
        span: Span::synthetic(),
    });
    d.functions.push(FunctionDecl {
        name: syn(format!("{n}@clock")),
        params: da.params.clone(),
        returns: None,
        span: Span::synthetic(),
    });
    // Each bound: inlined when static, else stored at the start (evaluated there).
    let mut start_eff: Vec<Effect> = Vec::new();
    let mut bounds: Vec<(CmpOp, Expr)> = Vec::new();
    for (i, c) in da.duration.iter().enumerate() {
        if is_static(&c.value, changed) {
            bounds.push((c.op, c.value.clone()));
        } else {
            let f = app(format!("{n}@duration{i}"), args.clone());
            d.functions.push(FunctionDecl {
                name: syn(format!("{n}@duration{i}")),
                params: da.params.clone(),
                returns: None,
                span: Span::synthetic(),
            });
            start_eff.push(numeric(AssignOp::Assign, f.clone(), c.value.clone()));
            bounds.push((c.op, Expr::Fluent(f)));
        }
    }
    // `?duration` at the start is the fixed bound's expression (pre-state), while running
    // its stored value, at the end the clock.
    let fixed_at_start = da
        .duration
        .iter()
        .find(|c| c.op == CmpOp::Eq)
        .map_or_else(|| clock.clone(), |c| c.value.clone());
    let fixed_running = bounds
        .iter()
        .find(|(op, _)| *op == CmpOp::Eq)
        .map_or_else(|| clock.clone(), |(_, e)| e.clone());

    let mut pre = conditions(da, TimeSpec::AtStart, &fixed_at_start);
    pre.push(not(Formula::Atom(running.clone())));
    let mut eff = effects(da, EffectTime::AtStart, &fixed_at_start);
    eff.push(Effect::Add(running.clone()));
    eff.push(Effect::Add(app(ACTED_NOW, Vec::new())));
    eff.push(numeric(
        AssignOp::Assign,
        clock_app.clone(),
        Expr::Number(0.0, Span::synthetic()),
    ));
    eff.extend(start_eff);
    d.operators.push(operator(
        OperatorKind::Action,
        start_name(n),
        da,
        and(pre),
        eff,
    ));

    let mut eff = vec![numeric(
        AssignOp::Increase,
        clock_app.clone(),
        Expr::TimeDelta(Span::synthetic()),
    )];
    eff.extend(effects(da, EffectTime::Continuous, &fixed_running));
    d.operators.push(operator(
        OperatorKind::Process,
        format!("{n}@run"),
        da,
        Formula::Atom(running.clone()),
        eff,
    ));

    // Ends come before the other happenings of their time point, unless the action started
    // at this very time point (zero duration), so that `t: (a) [d]` lines mean one order.
    let mut pre = vec![
        Formula::Atom(running.clone()),
        Formula::Or(
            vec![
                not(Formula::Atom(app(ACTED_NOW, Vec::new()))),
                cmp(
                    CmpOp::Eq,
                    clock.clone(),
                    Expr::Number(0.0, Span::synthetic()),
                ),
            ],
            Span::synthetic(),
        ),
    ];
    pre.extend(
        bounds
            .iter()
            .map(|(op, b)| cmp(*op, clock.clone(), b.clone())),
    );
    pre.extend(conditions(da, TimeSpec::AtEnd, &clock));
    let mut eff = effects(da, EffectTime::AtEnd, &clock);
    if exclusive_ends {
        pre.push(not(Formula::Atom(app(ENDED_NOW, Vec::new()))));
        eff.push(Effect::Add(app(ENDED_NOW, Vec::new())));
    }
    eff.push(Effect::Delete(running.clone(), Span::synthetic()));
    eff.push(numeric(
        AssignOp::Assign,
        clock_app,
        Expr::Number(0.0, Span::synthetic()),
    ));
    d.operators.push(operator(
        OperatorKind::Action,
        end_name(n),
        da,
        and(pre),
        eff,
    ));

    let mut goal = Vec::new();
    let invariants = conditions(da, TimeSpec::OverAll, &fixed_running);
    if !invariants.is_empty() {
        let broken = not(and(invariants));
        goal.push(violation_event(
            d,
            da,
            &running,
            "invariant",
            &invariant_broken_name(n),
            broken,
        ));
    }
    let late: Vec<Formula> = bounds
        .iter()
        .filter_map(|(op, b)| match op {
            CmpOp::Eq | CmpOp::Le => Some(cmp(CmpOp::Gt, clock.clone(), b.clone())),
            CmpOp::Lt => Some(cmp(CmpOp::Ge, clock.clone(), b.clone())),
            CmpOp::Ge | CmpOp::Gt => None,
        })
        .collect();
    if !late.is_empty() {
        let late = Formula::Or(late, Span::synthetic());
        goal.push(violation_event(
            d,
            da,
            &running,
            "overrun",
            &overran_name(n),
            late,
        ));
    }
    let idle = not(Formula::Atom(running));
    goal.push(if da.params.is_empty() {
        idle
    } else {
        Formula::Forall(da.params.clone(), Box::new(idle), Span::synthetic())
    });
    goal
}

/// Compile durative actions and timed initial literals away for planning (see the
/// module documentation): at most one durative action ends per time point.
pub fn compile(domain: &Domain, problem: &Problem) -> (Domain, Problem) {
    compile_with(domain, problem, true)
}

/// [`compile`], with `exclusive_ends` choosing whether several durative actions may end
/// at one time point and whether actions are kept off the time points of timed initial
/// literals (the planner's conservative choices; the validator allows both, ordering
/// happenings as [`expand_plan`] does).
/// The result has no `:requirements` block (every feature allowed).
pub fn compile_with(domain: &Domain, problem: &Problem, exclusive_ends: bool) -> (Domain, Problem) {
    let mut d = domain.clone();
    d.requirements = None;
    d.durative_actions = Vec::new();
    let mut p = problem.clone();
    p.requirements = None;
    let mut changed = BTreeSet::new();
    for op in &domain.operators {
        effect_targets(&op.effect, &mut changed);
    }
    for da in &domain.durative_actions {
        for e in &da.effect {
            effect_targets(&e.effect, &mut changed);
        }
    }
    let mut goal = vec![problem.goal.clone()];
    if !domain.durative_actions.is_empty() {
        let flag = app(ACTED_NOW, Vec::new());
        declare_flag(&mut d, ACTED_NOW);
        for op in &mut d.operators {
            if op.kind == OperatorKind::Action {
                let eff =
                    std::mem::replace(&mut op.effect, Effect::And(Vec::new(), Span::synthetic()));
                op.effect = Effect::And(vec![eff, Effect::Add(flag.clone())], Span::synthetic());
            }
        }
        let mut flags = vec![ACTED_NOW];
        if exclusive_ends {
            flags.push(ENDED_NOW);
            declare_flag(&mut d, ENDED_NOW);
        }
        for f in flags {
            let atom = app(f, Vec::new());
            d.operators.push(Operator {
                kind: OperatorKind::Process,
                name: syn(f.replace("@now", "@clear")),
                params: Vec::new(),
                precondition: Formula::Atom(atom.clone()),
                effect: Effect::Delete(atom, Span::synthetic()),
                span: Span::synthetic(),
            });
        }
    }
    for da in &domain.durative_actions {
        goal.extend(compile_action(da, &changed, exclusive_ends, &mut d));
    }
    p.goal = and(goal);

    let mut init = Vec::new();
    let mut timed = Vec::new();
    for it in &problem.init {
        match it {
            InitItem::Timed(t, a, positive, _) => timed.push((*t, a.clone(), *positive)),
            other => init.push(other.clone()),
        }
    }
    if !timed.is_empty() {
        let clock_app = app("til@clock", Vec::new());
        let clock = Expr::Fluent(clock_app.clone());
        d.functions.push(FunctionDecl {
            name: syn("til@clock"),
            params: Vec::new(),
            returns: None,
            span: Span::synthetic(),
        });
        init.push(InitItem::Value(clock_app.clone(), 0.0, Span::synthetic()));
        let last = timed.iter().map(|(t, _, _)| *t).fold(0.0, f64::max);
        // The clock stops after the last literal, so that waiting states can repeat.
        d.operators.push(Operator {
            kind: OperatorKind::Process,
            name: syn("til@tick"),
            params: Vec::new(),
            precondition: cmp(
                CmpOp::Lt,
                clock.clone(),
                Expr::Number(last, Span::synthetic()),
            ),
            effect: numeric(
                AssignOp::Increase,
                clock_app,
                Expr::TimeDelta(Span::synthetic()),
            ),
            span: Span::synthetic(),
        });
        if exclusive_ends {
            declare_flag(&mut d, TIMED_NOW);
            let atom = app(TIMED_NOW, Vec::new());
            for op in &mut d.operators {
                if op.kind == OperatorKind::Action {
                    let pre = std::mem::replace(&mut op.precondition, Formula::truth());
                    op.precondition = and(vec![pre, not(Formula::Atom(atom.clone()))]);
                }
            }
            d.operators.push(Operator {
                kind: OperatorKind::Process,
                name: syn("til@clear"),
                params: Vec::new(),
                precondition: Formula::Atom(atom.clone()),
                effect: Effect::Delete(atom, Span::synthetic()),
                span: Span::synthetic(),
            });
        }
        for (k, (t, a, positive)) in timed.into_iter().enumerate() {
            let done = app(format!("til@{k}-done"), Vec::new());
            declare_flag(&mut d, &format!("til@{k}-done"));
            let lit = if positive {
                Effect::Add(a)
            } else {
                Effect::Delete(a, Span::synthetic())
            };
            d.operators.push(Operator {
                kind: OperatorKind::Event,
                name: syn(format!("til@{k}")),
                params: Vec::new(),
                precondition: and(vec![
                    cmp(CmpOp::Ge, clock.clone(), Expr::Number(t, Span::synthetic())),
                    not(Formula::Atom(done.clone())),
                ]),
                effect: Effect::And(
                    if exclusive_ends {
                        vec![
                            lit,
                            Effect::Add(done),
                            Effect::Add(app(TIMED_NOW, Vec::new())),
                        ]
                    } else {
                        vec![lit, Effect::Add(done)]
                    },
                    Span::synthetic(),
                ),
                span: Span::synthetic(),
            });
        }
    }
    p.init = init;
    (d, p)
}

/// Which part of a plan step an expanded happening is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// An instantaneous action, as written.
    Instant,
    /// The start of a durative action.
    Start,
    /// The end of a durative action.
    End,
}

/// A durative plan step `t: (a args) [d]` split into `a@start` at `t` and `a@end` at
/// `t + d`; other steps are kept. Happenings are ordered by time; at one time point, ends
/// of actions started earlier come first, then starts and instantaneous actions in file
/// order, then ends of zero-length actions; ends of earlier actions among themselves go
/// last-started first. Returns the expanded plan and, per happening,
/// the index of the step it came from and which part it is; or the index of a durative step
/// without a duration.
pub fn expand_plan(domain: &Domain, plan: &Plan) -> Result<(Plan, Vec<(usize, Part)>), usize> {
    // (time, rank, tie-break, step index, happening, part); ends of earlier actions are
    // ordered last-started first (nested actions end inside out).
    let mut items: Vec<(f64, u8, f64, usize, PlanStep, Part)> = Vec::new();
    for (i, s) in plan.steps.iter().enumerate() {
        if !domain
            .durative_actions
            .iter()
            .any(|da| da.name.text == s.name)
        {
            items.push((s.time, 1, i as f64, i, s.clone(), Part::Instant));
            continue;
        }
        let Some(d) = s.duration else {
            return Err(i);
        };
        let mut start = s.clone();
        start.name = start_name(&s.name);
        start.duration = None;
        let mut end = start.clone();
        end.name = end_name(&s.name);
        end.time = s.time + d;
        items.push((s.time, 1, i as f64, i, start, Part::Start));
        if d > 0.0 {
            items.push((end.time, 0, -(i as f64), i, end, Part::End));
        } else {
            items.push((end.time, 2, i as f64, i, end, Part::End));
        }
    }
    items.sort_by(|a, b| {
        a.0.total_cmp(&b.0)
            .then(a.1.cmp(&b.1))
            .then(a.2.total_cmp(&b.2))
    });
    let origin = items.iter().map(|x| (x.3, x.5)).collect();
    let steps = items.into_iter().map(|x| x.4).collect();
    Ok((
        Plan {
            steps,
            end_time: plan.end_time,
        },
        origin,
    ))
}

/// The inverse of [`expand_plan`] for a plan over the compiled model: each `a@start` and
/// the next `a@end` with the same arguments become `t: (a args) [d]`; other steps keep
/// their place. A start without an end is kept as it is.
pub fn collapse_plan(domain: &Domain, plan: &Plan) -> Plan {
    let mut steps: Vec<PlanStep> = Vec::new();
    let mut used = vec![false; plan.steps.len()];
    for (i, s) in plan.steps.iter().enumerate() {
        if used[i] {
            continue;
        }
        let da = domain
            .durative_actions
            .iter()
            .find(|da| start_name(&da.name.text) == s.name);
        let Some(da) = da else {
            steps.push(s.clone());
            continue;
        };
        let end = end_name(&da.name.text);
        let found = plan
            .steps
            .iter()
            .enumerate()
            .skip(i + 1)
            .find(|(j, e)| !used[*j] && e.name == end && e.args == s.args)
            .map(|(j, e)| (j, e.time));
        match found {
            Some((j, t)) => {
                used[j] = true;
                let mut step = s.clone();
                step.name = da.name.text.clone();
                step.duration = Some(clean(t - s.time));
                steps.push(step);
            }
            None => steps.push(s.clone()),
        }
    }
    Plan {
        steps,
        end_time: plan.end_time,
    }
}

/// A difference of grid times without floating-point noise (`12.000000000000002` → `12`).
fn clean(d: f64) -> f64 {
    let r = (d * 1e9).round() / 1e9;
    if r == 0.0 {
        0.0
    } else {
        r
    }
}
