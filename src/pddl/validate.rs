//! Plan validation under discretised time, in the spirit of VAL.
//!
//! Owns the execution semantics of a timed plan against a domain and problem (see
//! docs/pddl.md for the full statement):
//! 1. at time 0, events fire to a fixed point;
//! 2. between happenings, time advances in steps of Δt; each step applies the effects of
//!    all processes active at the start of the step (computed from the same pre-state,
//!    summed), then events fire to a fixed point ([`Grounded::fire_events`]);
//! 3. at a happening's time, its actions apply in file order; each must have its
//!    precondition satisfied; after each action, events fire to a fixed point;
//! 4. at the end (the last happening or the plan's `@planend` time) the goal is checked.
//!
//! Happening times must be multiples of Δt (within 1e-6 relative). Time is computed as
//! `k · Δt` with an integer `k`, so no drift accumulates in the clock itself. The
//! validator never panics on input: bad Δt, unknown actions, grounding failures and
//! cascades that do not settle are reported in the [`ValidationReport`].

use super::ast::{CmpOp, Domain, Problem};
use super::check::{check_domain, check_problem, has_errors, CheckOptions};
use super::durative;
use super::ground::{Condition, ExprId, ExprNode, Grounded, Scratch, State};
use super::grounder::{ground, GroundOptions};
use super::plan::Plan;

/// Options for validation.
#[derive(Debug, Clone)]
pub struct ValidateOptions {
    /// Event rounds allowed per cascade before it is an error.
    pub max_cascade_rounds: usize,
    /// Most time steps the plan may need.
    pub max_time_steps: u64,
    /// Whether to record every state in [`ValidationReport::trajectory`].
    pub record_trajectory: bool,
    /// Grounding options.
    pub ground: GroundOptions,
}

impl Default for ValidateOptions {
    fn default() -> Self {
        ValidateOptions {
            max_cascade_rounds: 1000,
            max_time_steps: 10_000_000,
            record_trajectory: true,
            ground: GroundOptions::default(),
        }
    }
}

/// The first thing that went wrong while executing the plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// Index of the plan step that failed, or `None` if the failure happened while time
    /// passed or events fired before a step.
    pub step: Option<usize>,
    /// Simulated time of the failure.
    pub time: f64,
    /// Human-readable reason.
    pub reason: String,
}

/// One recorded state.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryPoint {
    /// Simulated time.
    pub time: f64,
    /// `init`, `wait` (a time step) or the action applied, e.g. `(accelerate)`.
    pub label: String,
    /// State after the happening or step (and after events).
    pub state: State,
}

/// Result of [`validate_plan`].
#[derive(Debug, Clone)]
pub struct ValidationReport {
    /// Set if validation could not run at all (bad Δt, model errors, grounding failure).
    pub error: Option<String>,
    /// First failing step, if the plan is not executable.
    pub failure: Option<Failure>,
    /// Whether the goal holds in the final state (false if execution failed).
    pub goal_satisfied: bool,
    /// Time at which the goal was checked.
    pub end_time: f64,
    /// States visited (if recorded).
    pub trajectory: Vec<TrajectoryPoint>,
    /// The grounded model used (for naming atoms and fluents of the trajectory).
    pub grounded: Option<Grounded>,
}

impl ValidationReport {
    /// Executable and goal reached.
    pub fn is_valid(&self) -> bool {
        self.error.is_none() && self.failure.is_none() && self.goal_satisfied
    }

    fn setup_error(msg: String) -> ValidationReport {
        ValidationReport {
            error: Some(msg),
            failure: None,
            goal_satisfied: false,
            end_time: 0.0,
            trajectory: Vec::new(),
            grounded: None,
        }
    }
}

/// Check, ground and validate `plan` with time step `delta`.
pub fn validate_plan(
    domain: &Domain,
    problem: &Problem,
    plan: &Plan,
    delta: f64,
) -> ValidationReport {
    validate_plan_with(domain, problem, plan, delta, &ValidateOptions::default())
}

/// [`validate_plan`] with explicit options.
fn validate_plan_with(
    domain: &Domain,
    problem: &Problem,
    plan: &Plan,
    delta: f64,
    opts: &ValidateOptions,
) -> ValidationReport {
    if !(delta.is_finite() && delta > 0.0) {
        return ValidationReport::setup_error(format!(
            "time step Δt must be finite and > 0, got {delta}"
        ));
    }
    let mut diags = check_domain(domain, CheckOptions::default());
    diags.extend(check_problem(domain, problem, CheckOptions::default()));
    if has_errors(&diags) {
        let msgs: Vec<String> = diags.iter().map(|d| d.to_string()).collect();
        return ValidationReport::setup_error(format!("model errors:\n{}", msgs.join("\n")));
    }
    if durative::needs_compilation(domain, problem) {
        return validate_durative(domain, problem, plan, delta, opts);
    }
    let g = match ground(domain, problem, &opts.ground) {
        Ok(g) => g,
        Err(d) => return ValidationReport::setup_error(format!("grounding failed: {d}")),
    };
    let mut report = validate_grounded(&g, plan, delta, opts);
    report.grounded = Some(g);
    report
}

/// A plan with durative steps `t: (a args) [d]`, on the compiled model
/// ([`durative::compile`]): each step becomes its start and end happenings; failures name
/// the durative step, and a broken `over all` condition or an overrun duration (recorded
/// by the compiled events) is reported as a failure at the first time it is seen.
fn validate_durative(
    domain: &Domain,
    problem: &Problem,
    plan: &Plan,
    delta: f64,
    opts: &ValidateOptions,
) -> ValidationReport {
    let (expanded, origin) = match durative::expand_plan(domain, plan) {
        Ok(x) => x,
        Err(i) => {
            let s = &plan.steps[i];
            let mut r = ValidationReport::setup_error(String::new());
            r.error = None;
            r.failure = Some(Failure {
                step: Some(i),
                time: s.time,
                reason: format!(
                    "durative action `({}{})` needs a duration `[d]`",
                    s.name,
                    s.args.iter().map(|a| format!(" {a}")).collect::<String>()
                ),
            });
            return r;
        }
    };
    let (cd, cp) = durative::compile_with(domain, problem, false);
    let g = match ground(&cd, &cp, &opts.ground) {
        Ok(g) => g,
        Err(d) => return ValidationReport::setup_error(format!("grounding failed: {d}")),
    };
    let mut run_opts = opts.clone();
    run_opts.record_trajectory = true;
    let mut report = validate_grounded(&g, &expanded, delta, &run_opts);
    if let Some(f) = &mut report.failure {
        for da in &domain.durative_actions {
            f.reason = clock_as_duration(&f.reason, &da.name.text);
        }
        if let Some(&(i, part)) = f.step.and_then(|k| origin.get(k)) {
            let s = &plan.steps[i];
            let label = format!(
                "({}{})",
                s.name,
                s.args.iter().map(|a| format!(" {a}")).collect::<String>()
            );
            f.step = Some(i);
            f.reason = match part {
                durative::Part::Instant => f.reason.clone(),
                durative::Part::Start => format!("at the start of `{label}`: {}", f.reason),
                durative::Part::End => format!(
                    "at the end of `{label}` (started at {}, duration {}): {}",
                    s.time,
                    s.duration.unwrap_or(0.0),
                    f.reason
                ),
            };
        }
    }
    if report.failure.is_none() {
        // The first recorded state with a violation flag set.
        let flags: Vec<(String, super::ground::AtomId)> = domain
            .durative_actions
            .iter()
            .flat_map(|da| {
                let n = &da.name.text;
                [
                    (
                        format!("an `over all` condition of `{n}` does not hold"),
                        durative::invariant_broken_name(n),
                    ),
                    (
                        format!("`{n}` runs longer than its `:duration` allows"),
                        durative::overran_name(n),
                    ),
                ]
            })
            .filter_map(|(why, atom)| g.atom_id(&atom, &[]).map(|id| (why, id)))
            .collect();
        let broken = report.trajectory.iter().find_map(|p| {
            flags
                .iter()
                .find(|(_, id)| p.state.atom(*id))
                .map(|(why, _)| (p.time, why.clone()))
        });
        if let Some((time, reason)) = broken {
            report.failure = Some(Failure {
                step: None,
                time,
                reason,
            });
            report.goal_satisfied = false;
        }
    }
    if !opts.record_trajectory {
        report.trajectory.clear();
    }
    report.grounded = Some(g);
    report
}

/// `(a@clock args)` in a failure message is the running action's `?duration` so far.
fn clock_as_duration(reason: &str, action: &str) -> String {
    let needle = format!("({action}@clock");
    let mut out = String::new();
    let mut rest = reason;
    while let Some(pos) = rest.find(&needle) {
        out.push_str(&rest[..pos]);
        let tail = &rest[pos..];
        let close = tail.find(')').map_or(tail.len(), |c| c + 1);
        out.push_str("?duration");
        rest = &tail[close..];
    }
    out.push_str(rest);
    out
}

/// Validate against an already grounded model (does not store it in the report).
pub fn validate_grounded(
    g: &Grounded,
    plan: &Plan,
    delta: f64,
    opts: &ValidateOptions,
) -> ValidationReport {
    if !(delta.is_finite() && delta > 0.0) {
        return ValidationReport::setup_error(format!(
            "time step Δt must be finite and > 0, got {delta}"
        ));
    }
    let mut run = Run {
        g,
        opts,
        delta,
        state: g.init.clone(),
        scratch: g.scratch(),
        k: 0,
        trajectory: Vec::new(),
    };
    let outcome = run.execute(plan);
    let end_time = run.time();
    let goal_satisfied = outcome.is_ok() && g.goal_holds(&run.state);
    ValidationReport {
        error: None,
        failure: outcome.err(),
        goal_satisfied,
        end_time,
        trajectory: run.trajectory,
        grounded: None,
    }
}

struct Run<'a> {
    g: &'a Grounded,
    opts: &'a ValidateOptions,
    delta: f64,
    state: State,
    scratch: Scratch,
    /// Current time is `k * delta`.
    k: u64,
    trajectory: Vec<TrajectoryPoint>,
}

impl Run<'_> {
    fn time(&self) -> f64 {
        self.k as f64 * self.delta
    }

    fn record(&mut self, label: &str) {
        if self.opts.record_trajectory {
            self.trajectory.push(TrajectoryPoint {
                time: self.time(),
                label: label.to_string(),
                state: self.state.clone(),
            });
        }
    }

    fn events(&mut self, step: Option<usize>) -> Result<(), Failure> {
        self.g
            .fire_events(
                &mut self.state,
                self.opts.max_cascade_rounds,
                &mut self.scratch,
            )
            .map(|_| ())
            .map_err(|e| Failure {
                step,
                time: self.k as f64 * self.delta,
                reason: e.to_string(),
            })
    }

    /// Every state of a plan must satisfy the global state constraints (ENHSP's
    /// `:constraint`): the first grounding the current state violates is a failure, of
    /// `step` (`None`: the initial state or time passing), saying which state (`when`).
    fn constraints(&self, step: Option<usize>, when: &str) -> Result<(), Failure> {
        match self.g.violated_constraint(&self.state) {
            None => Ok(()),
            Some(c) => Err(Failure {
                step,
                time: self.time(),
                reason: format!(
                    "global constraint `{}` is violated {when}: {}",
                    c.display_name(),
                    explain(self.g, &c.condition, &self.state).join("; ")
                ),
            }),
        }
    }

    /// Number of Δt steps from 0 to `t`, if `t` is on the grid.
    fn grid_index(&self, t: f64, step: Option<usize>) -> Result<u64, Failure> {
        let n = (t / self.delta).round();
        let fail = |reason: String| Failure {
            step,
            time: t,
            reason,
        };
        if (n * self.delta - t).abs() > 1e-6 * 1f64.max(t.abs()) {
            return Err(fail(format!(
                "time {t} is not a multiple of Δt = {}",
                self.delta
            )));
        }
        if n > self.opts.max_time_steps as f64 {
            return Err(fail(format!(
                "time {t} needs more than {} steps of Δt",
                self.opts.max_time_steps
            )));
        }
        Ok(n as u64)
    }

    fn advance_to(&mut self, target: u64, step: Option<usize>) -> Result<(), Failure> {
        while self.k < target {
            self.g
                .step_processes(&mut self.state, self.delta, &mut self.scratch);
            self.k += 1;
            // Events at the new time point see the state the processes produced; a failure
            // here belongs to the time passing before `step`, not to the step itself.
            self.events(None)?;
            self.record("wait");
            self.constraints(None, "after time passed")?;
        }
        let _ = step;
        Ok(())
    }

    fn execute(&mut self, plan: &Plan) -> Result<(), Failure> {
        self.events(None)?;
        self.record("init");
        self.constraints(None, "in the initial state")?;
        for (i, s) in plan.steps.iter().enumerate() {
            let target = self.grid_index(s.time, Some(i))?;
            if target < self.k {
                return Err(Failure {
                    step: Some(i),
                    time: s.time,
                    reason: "happening earlier than the previous one".to_string(),
                });
            }
            self.advance_to(target, Some(i))?;
            let args: Vec<&str> = s.args.iter().map(String::as_str).collect();
            let label = super::ground::GroundName {
                symbol: s.name.clone(),
                args: s.args.clone(),
            }
            .to_string();
            let Some(idx) = self.g.action_index(&s.name, &args) else {
                return Err(Failure {
                    step: Some(i),
                    time: s.time,
                    reason: format!(
                        "`{label}` is not a ground action of this problem (unknown action or object, wrong arity or types, or its precondition can never hold)"
                    ),
                });
            };
            let op = &self.g.actions[idx];
            if !self.g.holds(&op.precondition, &self.state) {
                let why = explain(self.g, &op.precondition, &self.state);
                return Err(Failure {
                    step: Some(i),
                    time: s.time,
                    reason: format!(
                        "precondition of `{label}` does not hold: {}",
                        why.join("; ")
                    ),
                });
            }
            let mut next = self.state.clone();
            if let Err(e) = self.g.apply(op, &self.state, &mut next) {
                return Err(Failure {
                    step: Some(i),
                    time: s.time,
                    reason: e.to_string(),
                });
            }
            self.state = next;
            self.events(Some(i))?;
            self.record(&label);
            self.constraints(Some(i), &format!("after `{label}`"))?;
        }
        if let Some(end) = plan.end_time {
            let target = self.grid_index(end, None)?;
            if target < self.k {
                return Err(Failure {
                    step: None,
                    time: end,
                    reason: "plan end time is earlier than its last happening".to_string(),
                });
            }
            self.advance_to(target, None)?;
        }
        Ok(())
    }
}

/// Describe each unsatisfied part of `c` in `s` (for failure messages).
pub fn explain(g: &Grounded, c: &Condition, s: &State) -> Vec<String> {
    let mut out = Vec::new();
    for &a in &c.pos {
        if !s.atom(a) {
            out.push(format!("{} is false", atom_name(g, a)));
        }
    }
    for &a in &c.neg {
        if s.atom(a) {
            out.push(format!("{} is true", atom_name(g, a)));
        }
    }
    for n in &c.numeric {
        if !g.compare(n, s) {
            out.push(format!(
                "({} {} {}) is false: {} vs {}",
                cmp_symbol(n.op),
                expr_text(g, n.lhs),
                expr_text(g, n.rhs),
                g.eval(n.lhs, s, 0.0),
                g.eval(n.rhs, s, 0.0)
            ));
        }
    }
    if !c.complex.is_empty() && out.is_empty() {
        out.push("a disjunctive or negated sub-formula is false".to_string());
    }
    out
}

fn atom_name(g: &Grounded, a: u32) -> String {
    g.atoms
        .get(a as usize)
        .map_or_else(|| format!("atom#{a}"), |n| n.to_string())
}

fn cmp_symbol(op: CmpOp) -> &'static str {
    op.symbol()
}

/// Print a ground expression with fluent names (depth-limited for readability).
fn expr_text(g: &Grounded, e: ExprId) -> String {
    fn go(g: &Grounded, e: ExprId, depth: usize) -> String {
        if depth > 8 {
            return "…".to_string();
        }
        match g.exprs.get(e as usize) {
            Some(ExprNode::Const(v)) => format!("{v}"),
            Some(ExprNode::Fluent(f)) => g
                .fluents
                .get(*f as usize)
                .map_or_else(|| format!("fluent#{f}"), |n| n.to_string()),
            Some(ExprNode::Delta) => "#t".to_string(),
            Some(ExprNode::Add(a, b)) => {
                format!("(+ {} {})", go(g, *a, depth + 1), go(g, *b, depth + 1))
            }
            Some(ExprNode::Sub(a, b)) => {
                format!("(- {} {})", go(g, *a, depth + 1), go(g, *b, depth + 1))
            }
            Some(ExprNode::Mul(a, b)) => {
                format!("(* {} {})", go(g, *a, depth + 1), go(g, *b, depth + 1))
            }
            Some(ExprNode::Div(a, b)) => {
                format!("(/ {} {})", go(g, *a, depth + 1), go(g, *b, depth + 1))
            }
            Some(ExprNode::Neg(a)) => format!("(- {})", go(g, *a, depth + 1)),
            Some(ExprNode::Pow(a, b)) => {
                format!("(^ {} {})", go(g, *a, depth + 1), go(g, *b, depth + 1))
            }
            None => "?".to_string(),
        }
    }
    go(g, e, 0)
}
