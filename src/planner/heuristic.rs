//! Heuristics: goal count, and an interval-based numeric relaxation in the spirit of
//! ENHSP's h_max / h_add for hybrid planning, plus the [`Heuristic`] trait through which a
//! domain can supply its own estimate.
//!
//! The relaxation (see docs/planner.md) replaces each fluent by an interval and each atom
//! by "reached true" / "reached false" flags that only grow. A *layer* applies, in
//! parallel and from the same snapshot, every action and every process whose precondition
//! is satisfiable in the relaxed state; the processes stand for one time-passing step, their
//! `#t` effects evaluated with `#t = Δt`. Numeric effects widen intervals: the increases
//! and decreases of one layer add up (`[lo + Σ min(0, δ), hi + Σ max(0, δ)]`), and
//! assignments join their value. After each layer (and before the first) events are
//! applied to a relaxed fixed point at no cost, as events cost no step in the real search.
//! Layer `n` therefore over-approximates every state reachable in `n` steps, so the index
//! of the first layer in which the goal is satisfiable (h_max) never over-estimates the
//! number of steps left; h_add sums, over the goal's conjuncts, the layer in which each
//! first becomes satisfiable (more informed, not admissible). If a layer changes nothing
//! and the goal is still unsatisfiable, the state is a dead end. After
//! `max_relaxed_layers` layers every bound that still moves is widened to ±∞, which makes
//! the fixpoint finite; the goal's layer then counts from there. Before the numeric layers,
//! an atoms-only pass (comparisons assumed satisfiable) proves cheap dead ends.
//!
//! Operators are evaluated through the compiled programs of [`super::engine`] (shared
//! sub-expressions once per operator), over intervals instead of points.

use super::engine::{compile_all, CCond, CEff, COp, Instr, Prog};
use super::request::{HeuristicKind, PlanOptions};
use crate::pddl::ast::{AssignOp, CmpOp};
use crate::pddl::ground::{pow, CondNode, Condition, ExprNode, Grounded, NodeId, State};

/// A state evaluator: an estimate of the remaining steps to the goal, `None` for a state
/// from which the goal is unreachable (a dead end; the search drops it).
pub trait Heuristic {
    /// Estimate for state `s` of model `g`.
    fn estimate(&mut self, g: &Grounded, s: &State) -> Option<f64>;

    /// Work done by all estimates so far, in units roughly proportional to time but counted,
    /// never timed (the relaxation counts the operators it visits), so that a budget over
    /// it is deterministic ([`super::portfolio`]). 0 for a heuristic that does not count.
    fn work(&self) -> u64 {
        0
    }
}

/// The built-in heuristic `kind` for `g`.
pub fn build(kind: HeuristicKind, g: &Grounded, opts: &PlanOptions) -> Box<dyn Heuristic> {
    match kind {
        HeuristicKind::Blind => Box::new(Blind),
        HeuristicKind::GoalCount => Box::new(GoalCount),
        HeuristicKind::Hadd => Box::new(Relaxation::new(g, opts, true)),
        HeuristicKind::Hmax => Box::new(Relaxation::new(g, opts, false)),
    }
}

/// h = 0.
#[derive(Debug, Clone, Copy, Default)]
pub struct Blind;

impl Heuristic for Blind {
    fn estimate(&mut self, _g: &Grounded, _s: &State) -> Option<f64> {
        Some(0.0)
    }
}

/// Number of goal conjuncts (atoms, negated atoms, comparisons, complex parts) false in `s`.
#[derive(Debug, Clone, Copy, Default)]
pub struct GoalCount;

impl Heuristic for GoalCount {
    fn estimate(&mut self, g: &Grounded, s: &State) -> Option<f64> {
        let c = &g.goal;
        let n = c.pos.iter().filter(|&&a| !s.atom(a)).count()
            + c.neg.iter().filter(|&&a| s.atom(a)).count()
            + c.numeric.iter().filter(|n| !g.compare(n, s)).count()
            + c.complex
                .iter()
                .filter(|&&n| {
                    !g.holds(
                        &Condition {
                            complex: vec![n],
                            ..Condition::default()
                        },
                        s,
                    )
                })
                .count();
        Some(n as f64)
    }
}

/// A closed interval; `NaN` bounds stand for an undefined value.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Iv {
    lo: f64,
    hi: f64,
}

impl Iv {
    fn point(v: f64) -> Iv {
        Iv { lo: v, hi: v }
    }
    fn undefined(self) -> bool {
        self.lo.is_nan() || self.hi.is_nan()
    }
}

fn mul(a: Iv, b: Iv) -> Iv {
    let p = [a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi];
    // 0 · ∞ is NaN in floating point; as a bound it contributes 0.
    let fix = |x: f64| if x.is_nan() { 0.0 } else { x };
    Iv {
        lo: p.iter().copied().map(fix).fold(f64::INFINITY, f64::min),
        hi: p.iter().copied().map(fix).fold(f64::NEG_INFINITY, f64::max),
    }
}

fn div(a: Iv, b: Iv) -> Iv {
    if b.lo > 0.0 || b.hi < 0.0 {
        mul(
            a,
            Iv {
                lo: 1.0 / b.hi,
                hi: 1.0 / b.lo,
            },
        )
    } else {
        Iv {
            lo: f64::NEG_INFINITY,
            hi: f64::INFINITY,
        }
    }
}

/// Interval of `a ^ b` (containing `pow(x, y)` for every `x` in `a`, `y` in `b` where it
/// is defined). Exact at points; monotone cases for a constant exponent (odd or positive
/// fractional powers increase; even powers fall then rise through 0; negative powers are
/// reciprocals); unbounded otherwise (a varying exponent, or a negative power of an
/// interval containing 0), which is sound for a relaxation.
fn pow_iv(a: Iv, b: Iv) -> Iv {
    let unbounded = Iv {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };
    if a.undefined() || b.undefined() || a.lo == a.hi && b.lo == b.hi {
        return Iv::point(pow(a.lo, b.lo));
    }
    if b.lo != b.hi {
        return unbounded;
    }
    let n = b.lo;
    if n == 0.0 {
        return Iv::point(1.0);
    }
    if n < 0.0 {
        if a.lo <= 0.0 && a.hi >= 0.0 {
            return unbounded;
        }
        return div(Iv::point(1.0), pow_iv(a, Iv::point(-n)));
    }
    let (lo, hi) = (pow(a.lo, n), pow(a.hi, n));
    if n.fract() != 0.0 {
        // Defined for bases ≥ 0 only (NaN below), increasing there.
        if a.hi < 0.0 {
            return Iv::point(f64::NAN);
        }
        return Iv {
            lo: pow(a.lo.max(0.0), n),
            hi,
        };
    }
    let even = (n / 2.0).fract() == 0.0;
    if !even || a.lo >= 0.0 {
        Iv { lo, hi }
    } else if a.hi <= 0.0 {
        Iv { lo: hi, hi: lo }
    } else {
        Iv {
            lo: 0.0,
            hi: lo.max(hi),
        }
    }
}

/// Relaxed-reachability heuristic (h_add or h_max; see the module docs).
pub struct Relaxation {
    additive: bool,
    /// While false, comparisons count as satisfiable (the cheap atoms-only pre-pass).
    numeric: bool,
    delta: f64,
    max_layers: usize,
    /// Per action, process, event: enabled in an earlier layer of this evaluation (then it
    /// stays enabled: the relaxed state only grows).
    enabled: Vec<bool>,
    pos: Vec<bool>,
    neg: Vec<bool>,
    iv: Vec<Iv>,
    /// Scratch: accumulated increase/decrease bounds and assignment joins of a layer.
    acc_lo: Vec<f64>,
    acc_hi: Vec<f64>,
    join: Vec<Option<Iv>>,
    snapshot: Vec<Iv>,
    goal_layer: Vec<Option<usize>>,
    /// Compiled actions, processes, events (in that order, as `enabled`).
    ops: Vec<COp>,
    regs: Vec<Iv>,
    /// Per operator (as `ops`): the fluents its effect values depend on (what its effect
    /// program loads, and the targets of its scaling effects), or `None` when a
    /// conditional effect has a sub-condition outside the program (then it is never
    /// extrapolated over). See [`Relaxation::skip`].
    effect_reads: Vec<Option<Vec<u32>>>,
    /// Scratch of [`Relaxation::skip`]: the last layer's bound changes, and the intervals
    /// it extrapolates from.
    step: Vec<Iv>,
    base: Vec<Iv>,
    /// [`Heuristic::work`]: operators visited (one per operator per layer, event round or
    /// extrapolation test).
    work: u64,
    /// Whether steady layers are jumped over ([`Relaxation::skip`]); off only to check
    /// that jumping changes no value ([`Relaxation::layer_by_layer`]).
    extrapolate: bool,
}

impl Relaxation {
    /// The relaxation for `g` with the options' Δt and layer limit.
    pub fn new(g: &Grounded, opts: &PlanOptions, additive: bool) -> Relaxation {
        let n_atoms = g.atoms.len();
        let n_fl = g.fluents.len();
        let n_ops = g.actions.len() + g.processes.len() + g.events.len();
        let n_goal =
            g.goal.pos.len() + g.goal.neg.len() + g.goal.numeric.len() + g.goal.complex.len();
        Relaxation {
            additive,
            numeric: true,
            delta: opts.delta,
            max_layers: opts.max_relaxed_layers.max(1),
            enabled: vec![false; n_ops],
            pos: vec![false; n_atoms],
            neg: vec![false; n_atoms],
            iv: vec![Iv::point(f64::NAN); n_fl],
            acc_lo: vec![0.0; n_fl],
            acc_hi: vec![0.0; n_fl],
            join: vec![None; n_fl],
            snapshot: vec![Iv::point(f64::NAN); n_fl],
            goal_layer: vec![None; n_goal],
            effect_reads: Vec::new(),
            step: vec![Iv::point(0.0); n_fl],
            base: vec![Iv::point(0.0); n_fl],
            work: 0,
            extrapolate: true,
            ops: compile_all(g),
            regs: Vec::new(),
        }
        .with_effect_reads()
    }

    /// The same relaxation building every layer one by one (no jump over steady layers):
    /// slower, and the same values, which is what it is for (tests compare the two).
    pub fn layer_by_layer(mut self) -> Relaxation {
        self.extrapolate = false;
        self
    }

    fn with_effect_reads(mut self) -> Relaxation {
        self.effect_reads = self
            .ops
            .iter()
            .map(|op| {
                if op.conditional.iter().any(|(c, _)| !c.complex.is_empty()) {
                    return None;
                }
                let mut reads: Vec<u32> = op
                    .eff_prog
                    .instrs
                    .iter()
                    .filter_map(|i| match *i {
                        Instr::Fluent(f) => Some(f),
                        _ => None,
                    })
                    .collect();
                for e in std::iter::once(&op.effect).chain(op.conditional.iter().map(|(_, e)| e)) {
                    for &(f, aop, _) in &e.numeric {
                        if matches!(aop, AssignOp::ScaleUp | AssignOp::ScaleDown) {
                            reads.push(f);
                        }
                    }
                }
                reads.sort_unstable();
                reads.dedup();
                Some(reads)
            })
            .collect();
        self
    }

    fn eval(&self, g: &Grounded, e: u32, dt: f64) -> Iv {
        match g.exprs.get(e as usize) {
            Some(ExprNode::Const(v)) => Iv::point(*v),
            Some(ExprNode::Fluent(f)) => self
                .iv
                .get(*f as usize)
                .copied()
                .unwrap_or(Iv::point(f64::NAN)),
            Some(ExprNode::Delta) => Iv::point(dt),
            Some(ExprNode::Add(a, b)) => {
                let (a, b) = (self.eval(g, *a, dt), self.eval(g, *b, dt));
                Iv {
                    lo: a.lo + b.lo,
                    hi: a.hi + b.hi,
                }
            }
            Some(ExprNode::Sub(a, b)) => {
                let (a, b) = (self.eval(g, *a, dt), self.eval(g, *b, dt));
                Iv {
                    lo: a.lo - b.hi,
                    hi: a.hi - b.lo,
                }
            }
            Some(ExprNode::Mul(a, b)) => mul(self.eval(g, *a, dt), self.eval(g, *b, dt)),
            Some(ExprNode::Div(a, b)) => div(self.eval(g, *a, dt), self.eval(g, *b, dt)),
            Some(ExprNode::Pow(a, b)) => pow_iv(self.eval(g, *a, dt), self.eval(g, *b, dt)),
            Some(ExprNode::Neg(a)) => {
                let a = self.eval(g, *a, dt);
                Iv {
                    lo: -a.hi,
                    hi: -a.lo,
                }
            }
            None => Iv::point(f64::NAN),
        }
    }

    fn cmp(&self, g: &Grounded, c: &crate::pddl::ground::Comparison) -> bool {
        if !self.numeric {
            return true;
        }
        let a = self.eval(g, c.lhs, 0.0);
        let b = self.eval(g, c.rhs, 0.0);
        cmp_iv(c.op, a, b)
    }

    /// Relaxed satisfiability of a compiled condition whose program ran into `regs`.
    fn holds_c(&self, g: &Grounded, c: &CCond, regs: &[Iv]) -> bool {
        c.pos
            .iter()
            .all(|&a| self.pos.get(a as usize).copied().unwrap_or(false))
            && c.neg
                .iter()
                .all(|&a| self.neg.get(a as usize).copied().unwrap_or(false))
            && c.cmps.iter().all(
                |&(op, l, r)| match (regs.get(l as usize), regs.get(r as usize)) {
                    (Some(&a), Some(&b)) => cmp_iv(op, a, b),
                    _ => false,
                },
            )
            && c.complex.iter().all(|&n| self.node(g, n))
    }

    /// Interval evaluation of a compiled program (every shared sub-expression once).
    fn run_iv(&self, prog: &Prog, dt: f64, regs: &mut Vec<Iv>) {
        regs.clear();
        for ins in &prog.instrs {
            let r = |i: u32| regs.get(i as usize).copied().unwrap_or(Iv::point(f64::NAN));
            let v = match *ins {
                Instr::Const(c) => Iv::point(c),
                Instr::Fluent(f) => self
                    .iv
                    .get(f as usize)
                    .copied()
                    .unwrap_or(Iv::point(f64::NAN)),
                Instr::Delta => Iv::point(dt),
                Instr::Add(a, b) => {
                    let (a, b) = (r(a), r(b));
                    Iv {
                        lo: a.lo + b.lo,
                        hi: a.hi + b.hi,
                    }
                }
                Instr::Sub(a, b) => {
                    let (a, b) = (r(a), r(b));
                    Iv {
                        lo: a.lo - b.hi,
                        hi: a.hi - b.lo,
                    }
                }
                Instr::Mul(a, b) => mul(r(a), r(b)),
                Instr::Div(a, b) => div(r(a), r(b)),
                Instr::Pow(a, b) => pow_iv(r(a), r(b)),
                Instr::Neg(a) => {
                    let a = r(a);
                    Iv {
                        lo: -a.hi,
                        hi: -a.lo,
                    }
                }
            };
            regs.push(v);
        }
    }

    /// Whether compiled operator `op`'s precondition is relaxed-satisfiable.
    fn enabled_c(&mut self, g: &Grounded, op: &COp) -> bool {
        let c = &op.pre;
        let atoms = c
            .pos
            .iter()
            .all(|&a| self.pos.get(a as usize).copied().unwrap_or(false))
            && c.neg
                .iter()
                .all(|&a| self.neg.get(a as usize).copied().unwrap_or(false));
        if !atoms {
            return false;
        }
        if c.cmps.is_empty() && c.complex.is_empty() {
            return true;
        }
        let mut regs = std::mem::take(&mut self.regs);
        self.run_iv(&op.pre_prog, 0.0, &mut regs);
        let ok = self.holds_c(g, c, &regs);
        self.regs = regs;
        ok
    }

    /// Apply compiled operator `op`'s effects (values from the current intervals) into the
    /// layer's accumulators. Returns whether an atom flag changed.
    fn apply_c(&mut self, g: &Grounded, op: &COp, dt: f64) -> bool {
        let mut regs = std::mem::take(&mut self.regs);
        self.run_iv(&op.eff_prog, dt, &mut regs);
        let mut changed = self.effect_c(&op.effect, &regs);
        for (c, e) in &op.conditional {
            if self.holds_c(g, c, &regs) {
                changed |= self.effect_c(e, &regs);
            }
        }
        self.regs = regs;
        changed
    }

    fn effect_c(&mut self, e: &CEff, regs: &[Iv]) -> bool {
        let mut changed = false;
        for &a in &e.add {
            if let Some(p) = self.pos.get_mut(a as usize) {
                changed |= !*p;
                *p = true;
            }
        }
        for &a in &e.del {
            if let Some(p) = self.neg.get_mut(a as usize) {
                changed |= !*p;
                *p = true;
            }
        }
        for &(f, op, r) in &e.numeric {
            let v = regs.get(r as usize).copied().unwrap_or(Iv::point(f64::NAN));
            self.numeric_effect(f as usize, op, v);
        }
        changed
    }

    fn numeric_effect(&mut self, f: usize, op: AssignOp, v: Iv) {
        let Some(cur) = self.snapshot.get(f).copied() else {
            return;
        };
        let target = match op {
            AssignOp::Increase | AssignOp::Decrease => {
                if v.undefined() {
                    return;
                }
                let v = if op == AssignOp::Decrease {
                    Iv {
                        lo: -v.hi,
                        hi: -v.lo,
                    }
                } else {
                    v
                };
                if let (Some(l), Some(h)) = (self.acc_lo.get_mut(f), self.acc_hi.get_mut(f)) {
                    *l += v.lo.min(0.0);
                    *h += v.hi.max(0.0);
                }
                return;
            }
            AssignOp::Assign => v,
            AssignOp::ScaleUp => mul(cur, v),
            AssignOp::ScaleDown => div(cur, v),
        };
        if target.undefined() {
            return;
        }
        if let Some(j) = self.join.get_mut(f) {
            *j = Some(match *j {
                None => target,
                Some(o) => Iv {
                    lo: o.lo.min(target.lo),
                    hi: o.hi.max(target.hi),
                },
            });
        }
    }
}

/// Relaxed comparison of intervals `a op b`.
fn cmp_iv(op: CmpOp, a: Iv, b: Iv) -> bool {
    {
        if a.undefined() || b.undefined() {
            return false;
        }
        // d = a - b ranges over [lo, hi]; a small tolerance keeps the relaxation permissive
        // (an over-approximation) where the real comparison uses `eq_tolerance`.
        let (lo, hi) = (a.lo - b.hi, a.hi - b.lo);
        let tol = 1e-6 * 1f64.max(a.lo.abs().max(a.hi.abs()).max(b.lo.abs()).max(b.hi.abs()));
        let tol = if tol.is_finite() { tol } else { 0.0 };
        // Strict comparisons need a gap larger than the real tolerance, so `lo < 0` is
        // already permissive enough.
        match op {
            CmpOp::Lt => lo < 0.0,
            CmpOp::Le => lo <= tol,
            CmpOp::Gt => hi > 0.0,
            CmpOp::Ge => hi >= -tol,
            CmpOp::Eq => lo <= tol && hi >= -tol,
        }
    }
}

impl Relaxation {
    fn node(&self, g: &Grounded, n: NodeId) -> bool {
        match g.nodes.get(n as usize) {
            Some(CondNode::True) => true,
            Some(CondNode::False) | None => false,
            Some(CondNode::Atom(a)) => self.pos.get(*a as usize).copied().unwrap_or(false),
            Some(CondNode::NotAtom(a)) => self.neg.get(*a as usize).copied().unwrap_or(false),
            Some(CondNode::And(s, l)) => kids(g, *s, *l).iter().all(|&k| self.node(g, k)),
            Some(CondNode::Or(s, l)) => kids(g, *s, *l).iter().any(|&k| self.node(g, k)),
            // A negated sub-formula is not tracked: relaxed as satisfiable.
            Some(CondNode::Not(_)) => true,
            Some(CondNode::Cmp(c)) => self.cmp(g, c),
        }
    }

    fn holds(&self, g: &Grounded, c: &Condition) -> bool {
        c.pos
            .iter()
            .all(|&a| self.pos.get(a as usize).copied().unwrap_or(false))
            && c.neg
                .iter()
                .all(|&a| self.neg.get(a as usize).copied().unwrap_or(false))
            && c.numeric.iter().all(|n| self.cmp(g, n))
            && c.complex.iter().all(|&n| self.node(g, n))
    }

    /// Fold the layer's accumulators into the intervals. Returns whether a bound moved.
    fn commit(&mut self, widen: bool) -> bool {
        let mut moved = false;
        for f in 0..self.iv.len() {
            let old = self.snapshot[f];
            let mut lo = old.lo + self.acc_lo[f];
            let mut hi = old.hi + self.acc_hi[f];
            if let Some(j) = self.join[f] {
                if old.undefined() {
                    lo = j.lo;
                    hi = j.hi;
                } else {
                    lo = lo.min(j.lo);
                    hi = hi.max(j.hi);
                }
            }
            if lo.is_nan() || hi.is_nan() {
                lo = old.lo;
                hi = old.hi;
            }
            let cur = self.iv[f];
            if cur.undefined() && !(lo.is_nan() || hi.is_nan()) {
                moved = true;
            } else {
                if lo < cur.lo {
                    moved = true;
                    if widen {
                        lo = f64::NEG_INFINITY;
                    }
                }
                if hi > cur.hi {
                    moved = true;
                    if widen {
                        hi = f64::INFINITY;
                    }
                }
                lo = lo.min(cur.lo);
                hi = hi.max(cur.hi);
            }
            self.iv[f] = Iv { lo, hi };
            self.acc_lo[f] = 0.0;
            self.acc_hi[f] = 0.0;
            self.join[f] = None;
        }
        moved
    }

    /// Events towards a relaxed fixed point, at most [`EVENT_ROUNDS`] rounds per layer (the
    /// rest continues before the next layer). Returns whether anything changed.
    fn events(&mut self, g: &Grounded, widen: bool) -> bool {
        let base = g.actions.len() + g.processes.len();
        let mut any = false;
        for _ in 0..EVENT_ROUNDS {
            self.snapshot.clone_from(&self.iv);
            let mut changed = false;
            let ops = std::mem::take(&mut self.ops);
            self.work += (ops.len() - base.min(ops.len())) as u64;
            for (idx, e) in ops.iter().enumerate().skip(base) {
                if !self.enabled[idx] {
                    if !self.enabled_c(g, e) {
                        continue;
                    }
                    self.enabled[idx] = true;
                }
                changed |= self.apply_c(g, e, 0.0);
            }
            self.ops = ops;
            changed |= self.commit(widen);
            if !changed {
                break;
            }
            any = true;
        }
        any
    }

    /// Record goal conjuncts that first become satisfiable in `layer`; whether all are.
    fn goal_check(&mut self, g: &Grounded, layer: usize) -> bool {
        let c = &g.goal;
        let mut i = 0;
        let mut all = true;
        for &a in &c.pos {
            if self.goal_layer[i].is_none() && self.pos.get(a as usize).copied().unwrap_or(false) {
                self.goal_layer[i] = Some(layer);
            }
            all &= self.goal_layer[i].is_some();
            i += 1;
        }
        for &a in &c.neg {
            if self.goal_layer[i].is_none() && self.neg.get(a as usize).copied().unwrap_or(false) {
                self.goal_layer[i] = Some(layer);
            }
            all &= self.goal_layer[i].is_some();
            i += 1;
        }
        for n in &c.numeric {
            if self.goal_layer[i].is_none() && self.cmp(g, n) {
                self.goal_layer[i] = Some(layer);
            }
            all &= self.goal_layer[i].is_some();
            i += 1;
        }
        for &n in &c.complex {
            if self.goal_layer[i].is_none() && self.node(g, n) {
                self.goal_layer[i] = Some(layer);
            }
            all &= self.goal_layer[i].is_some();
            i += 1;
        }
        all
    }

    fn value(&self, layer: usize) -> f64 {
        if self.additive {
            self.goal_layer
                .iter()
                .map(|l| l.unwrap_or(layer) as f64)
                .sum()
        } else {
            layer as f64
        }
    }
}

/// Relaxed event rounds per layer. Real cascades are short; capping the rounds bounds the
/// cost of events whose interval effects keep widening (e.g. cartpole's force event, whose
/// assigned accelerations feed each other). Dead ends are only declared when neither the
/// events nor the layer changed anything, so the cap never makes a dead end unsound.
const EVENT_ROUNDS: usize = 4;

fn kids(g: &Grounded, start: u32, len: u32) -> &[NodeId] {
    let (a, b) = (start as usize, start as usize + len as usize);
    g.kids.get(a..b).unwrap_or(&[])
}

impl Relaxation {
    fn reset(&mut self, s: &State) {
        self.enabled.iter_mut().for_each(|e| *e = false);
        for (i, (p, n)) in self.pos.iter_mut().zip(self.neg.iter_mut()).enumerate() {
            let t = s.atom(i as u32);
            *p = t;
            *n = !t;
        }
        for (iv, &v) in self.iv.iter_mut().zip(&s.fluents) {
            *iv = Iv::point(v);
        }
        self.goal_layer.iter_mut().for_each(|l| *l = None);
    }

    /// Whether the goal's atoms are reachable when every comparison counts as satisfiable
    /// (numbers ignored). Cheap: it converges within #atoms layers, and it catches dead
    /// ends (e.g. a `failure` atom nothing deletes) before the numeric layers would need
    /// to widen.
    fn atoms_reachable(&mut self, g: &Grounded, s: &State) -> bool {
        self.reset(s);
        self.numeric = false;
        let ops = g.actions.len() + g.processes.len() + g.events.len();
        let mut ok = false;
        for _ in 0..=self.pos.len() + 1 {
            if self.goal_check(g, 0) {
                ok = true;
                break;
            }
            let mut changed = false;
            for i in 0..ops {
                let op = if i < g.actions.len() {
                    g.actions.get(i)
                } else if i < g.actions.len() + g.processes.len() {
                    g.processes.get(i - g.actions.len())
                } else {
                    g.events.get(i - g.actions.len() - g.processes.len())
                };
                let Some(op) = op else { continue };
                if self.enabled[i] || !self.holds(g, &op.precondition) {
                    continue;
                }
                self.enabled[i] = true;
                changed = true;
                for &a in &op.effect.add {
                    self.pos[a as usize] = true;
                }
                for &a in &op.effect.del {
                    self.neg[a as usize] = true;
                }
                for c in &op.conditional {
                    for &a in &c.effect.add {
                        self.pos[a as usize] = true;
                    }
                    for &a in &c.effect.del {
                        self.neg[a as usize] = true;
                    }
                }
            }
            if !changed {
                break;
            }
        }
        self.numeric = true;
        ok
    }
}

impl Relaxation {
    /// Layers that can be jumped over after a *steady* layer, already applied to the
    /// intervals (0 when the layer was not steady). Why: a process that must run for a
    /// long time (a clock reaching a duration of 1000 at Δt = 1) made every evaluation
    /// build one layer per time step, 12 ms per state on DiNo's linear-generator.
    ///
    /// A layer is steady when it enabled no operator, changed no atom flag, the events
    /// before it changed nothing, its bound changes `D` are finite, and every enabled
    /// operator's effect values depend on no fluent that moved. Then the next layers, as
    /// long as they enable nothing new, apply the same effects with the same values (the
    /// increases add the same `D`, the assignments join the same values, which the
    /// intervals already hold): layer `n + m` is `iv + m·D` exactly (up to rounding). Bounds
    /// only widen, and relaxed satisfiability only grows as they do, so "something new
    /// becomes satisfiable at `iv + m·D`" (an operator's precondition or an unreached goal
    /// conjunct; the enabled operators' conditional effects read only constant values) is
    /// monotone in `m`: the first such `m` is found by doubling and bisection, and the
    /// `m − 1` layers before it are skipped. The layer count, and so h_max and h_add, is
    /// the one layer-by-layer building gives.
    fn skip(&mut self, g: &Grounded, layer: usize) -> usize {
        let room = self.max_layers.saturating_sub(layer);
        if room < 2 {
            return 0;
        }
        let mut moving = false;
        for ((d, &now), &before) in self.step.iter_mut().zip(&self.iv).zip(&self.snapshot) {
            // (An undefined value that stays undefined does not move; one that becomes
            // defined is not a steady change.)
            let delta = |a: f64, b: f64| {
                if a == b || (a.is_nan() && b.is_nan()) {
                    Some(0.0)
                } else {
                    Some(a - b).filter(|x| x.is_finite())
                }
            };
            match (delta(now.lo, before.lo), delta(now.hi, before.hi)) {
                (Some(lo), Some(hi)) => {
                    moving |= lo != 0.0 || hi != 0.0;
                    *d = Iv { lo, hi };
                }
                _ => return 0,
            }
        }
        if !moving {
            return 0;
        }
        let step = &self.step;
        let moved = |f: u32| {
            step.get(f as usize)
                .is_none_or(|d| d.lo != 0.0 || d.hi != 0.0)
        };
        for (reads, &on) in self.effect_reads.iter().zip(&self.enabled) {
            if on && reads.as_ref().is_none_or(|r| r.iter().any(|&f| moved(f))) {
                return 0;
            }
        }
        self.base.clone_from(&self.iv);
        // (m = 0: the events and the goal test before the next layer see `base` itself.)
        if self.something_new(g, 0) {
            return 0;
        }
        let mut m = 1usize;
        let mut found = self.something_new(g, m);
        while !found && m < room {
            m = (m * 2).min(room);
            found = self.something_new(g, m);
        }
        let jump = if found {
            // The first m with something new lies in (m / 2, m].
            let (mut lo, mut hi) = (m / 2 + 1, m);
            while lo < hi {
                let mid = lo + (hi - lo) / 2;
                if self.something_new(g, mid) {
                    hi = mid;
                } else {
                    lo = mid + 1;
                }
            }
            hi - 1
        } else {
            room
        };
        self.extrapolate(jump);
        jump
    }

    /// Sets the intervals to `base + m·step`.
    fn extrapolate(&mut self, m: usize) {
        let m = m as f64;
        for ((iv, &b), &d) in self.iv.iter_mut().zip(&self.base).zip(&self.step) {
            *iv = Iv {
                lo: b.lo + m * d.lo,
                hi: b.hi + m * d.hi,
            };
        }
    }

    /// Whether, at `base + m·step`, an operator not yet enabled or a goal conjunct not yet
    /// reached becomes relaxed-satisfiable.
    fn something_new(&mut self, g: &Grounded, m: usize) -> bool {
        self.extrapolate(m);
        let ops = std::mem::take(&mut self.ops);
        self.work += ops.len() as u64;
        let mut new = false;
        for (i, op) in ops.iter().enumerate() {
            if !self.enabled.get(i).copied().unwrap_or(true) && self.enabled_c(g, op) {
                new = true;
                break;
            }
        }
        self.ops = ops;
        if !new {
            let c = &g.goal;
            let skip = c.pos.len() + c.neg.len();
            let mut at = skip;
            for n in &c.numeric {
                if self.goal_layer.get(at).is_some_and(|l| l.is_none()) && self.cmp(g, n) {
                    new = true;
                    break;
                }
                at += 1;
            }
            if !new {
                for &n in &c.complex {
                    if self.goal_layer.get(at).is_some_and(|l| l.is_none()) && self.node(g, n) {
                        new = true;
                        break;
                    }
                    at += 1;
                }
            }
        }
        self.iv.clone_from(&self.base);
        new
    }
}

impl Heuristic for Relaxation {
    fn work(&self) -> u64 {
        self.work
    }

    fn estimate(&mut self, g: &Grounded, s: &State) -> Option<f64> {
        if !self.atoms_reachable(g, s) {
            return None;
        }
        self.enabled.iter_mut().for_each(|e| *e = false);
        for (i, (p, n)) in self.pos.iter_mut().zip(self.neg.iter_mut()).enumerate() {
            let t = s.atom(i as u32);
            *p = t;
            *n = !t;
        }
        for (iv, &v) in self.iv.iter_mut().zip(&s.fluents) {
            *iv = Iv::point(v);
        }
        self.goal_layer.iter_mut().for_each(|l| *l = None);
        let n_act = g.actions.len();
        let mut widen = false;
        let mut layer = 0usize;
        let mut stalls = 0;
        loop {
            let events_moved = self.events(g, widen);
            if self.goal_check(g, layer) {
                return Some(self.value(layer));
            }
            // One layer: all enabled actions and processes, from the same snapshot.
            self.snapshot.clone_from(&self.iv);
            let mut changed = false;
            let ops = std::mem::take(&mut self.ops);
            let n_timed = g.actions.len() + g.processes.len();
            self.work += n_timed.min(ops.len()) as u64;
            for (i, op) in ops.iter().enumerate().take(n_timed) {
                if !self.enabled[i] {
                    if !self.enabled_c(g, op) {
                        continue;
                    }
                    self.enabled[i] = true;
                    changed = true;
                }
                let dt = if i < n_act { 0.0 } else { self.delta };
                changed |= self.apply_c(g, op, dt);
            }
            self.ops = ops;
            // `changed` so far: an operator enabled or an atom flag set.
            let flags_changed = changed;
            changed |= self.commit(widen);
            layer += 1;
            if self.extrapolate && changed && !flags_changed && !events_moved && !widen {
                layer += self.skip(g, layer);
            }
            if !changed && !events_moved {
                // Nothing moved: events may still move once more (they ran before this
                // layer), so require two quiet layers before declaring a dead end.
                stalls += 1;
                if stalls >= 2 {
                    return None;
                }
            } else {
                stalls = 0;
            }
            if layer >= self.max_layers {
                if widen && layer >= self.max_layers + 64 {
                    // Widening should have converged long ago; give up informatively.
                    return Some(self.value(layer));
                }
                widen = true;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `pow_iv` contains `pow(x, n)` for sampled `x` of the interval, for integer, fractional
    /// and negative exponents, over intervals left of, around and right of 0.
    #[test]
    fn power_intervals_contain_the_sampled_values() {
        let intervals = [
            (-3.0, -1.0),
            (-2.0, 3.0),
            (0.0, 4.0),
            (0.5, 9.0),
            (-1.0, 0.0),
        ];
        let exponents = [0.0, 1.0, 2.0, 3.0, 4.0, 0.5, 1.5, -1.0, -2.0, -0.5];
        for &(lo, hi) in &intervals {
            for &n in &exponents {
                let iv = pow_iv(Iv { lo, hi }, Iv::point(n));
                for i in 0..=100 {
                    let x = lo + (hi - lo) * f64::from(i) / 100.0;
                    let v = pow(x, n);
                    if v.is_nan() || v.is_infinite() {
                        continue;
                    }
                    assert!(
                        iv.lo <= v + 1e-12 && v <= iv.hi + 1e-12,
                        "{x}^{n} = {v} outside [{}, {}] for [{lo}, {hi}]",
                        iv.lo,
                        iv.hi
                    );
                }
            }
        }
        // Points are exact; a varying exponent is unbounded.
        let p = pow_iv(Iv::point(2.0), Iv::point(0.5));
        assert_eq!((p.lo, p.hi), (pow(2.0, 0.5), pow(2.0, 0.5)));
        let u = pow_iv(Iv { lo: 1.0, hi: 2.0 }, Iv { lo: 1.0, hi: 2.0 });
        assert_eq!((u.lo, u.hi), (f64::NEG_INFINITY, f64::INFINITY));
        // Negative bases only: a fractional power is undefined.
        assert!(pow_iv(Iv { lo: -3.0, hi: -1.0 }, Iv::point(0.5)).undefined());
    }
}
