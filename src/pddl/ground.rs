//! The ground model a planner searches: what [`ground`](super::grounder::ground) makes of
//! a checked domain and problem, and its interpreter.
//!
//! Owns the ground representation ([`Grounded`]): integer ids for atoms, numeric fluents
//! and ground actions/processes/events; conditions and numeric expressions stored in flat
//! arenas indexed by `u32`; states as (bitset of atoms, `Vec<f64>` of fluents). Evaluation
//! ([`Grounded::holds`], [`Grounded::eval`]) and successor generation ([`Grounded::apply`],
//! [`Grounded::step_processes`], [`Grounded::fire_events`]) never allocate.
//!
//! What grounding folds away, and what therefore cannot be changed afterwards:
//! - *static predicates* (never added or deleted by any operator) are evaluated against the
//!   initial facts and disappear; they get no atom id;
//! - *static functions* (never the target of a numeric effect) are replaced by their initial
//!   values. Name a function in [`GroundOptions::keep_fluents`](super::grounder::GroundOptions::keep_fluents) to keep it as a fluent so
//!   its initial value can be changed later with [`Grounded::set_initial_fluent`];
//! - relaxed reachability (from the initial facts, ignoring negative and numeric
//!   conditions and delete effects) removes operators that can never apply and atoms that
//!   can never become true.
//!
//! Consequently `set_initial_fluent` is always sound (every fluent that has an id was kept
//! precisely because it is not folded), while changing initial *atoms* is not offered:
//! making an atom true initially could make pruned operators reachable.
//!
//! Undefined numeric values are `NaN`; every comparison involving `NaN` is false.
//!
//! Typical use by a planner (successor generation under discretised time):
//!
//! ```rust,ignore
//! let g = grounder::ground(&domain, &problem, &GroundOptions::default())?;
//! let mut scratch = g.scratch();
//! let mut s = g.init.clone();
//! g.fire_events(&mut s, 1000, &mut scratch)?;          // events at time 0
//! let mut next = s.clone();
//! for i in g.applicable(&s).collect::<Vec<_>>() {      // instantaneous actions
//!     g.apply(&g.actions[i], &s, &mut next)?;
//!     g.fire_events(&mut next, 1000, &mut scratch)?;
//! }
//! g.step_processes(&mut s, 0.1, &mut scratch);         // let Δt = 0.1 pass
//! g.fire_events(&mut s, 1000, &mut scratch)?;
//! let done = g.goal_holds(&s);
//! ```

use super::ast::*;
use std::collections::{BTreeMap, BTreeSet, HashMap};

/// Id of a ground atom (index into [`Grounded::atoms`] and the state bitset).
pub type AtomId = u32;
/// Id of a numeric fluent (index into [`Grounded::fluents`] and `State::fluents`).
pub type FluentId = u32;
/// Index of an expression node in the grounded expression arena.
pub type ExprId = u32;
/// Index of a condition node in the grounded condition arena.
pub type NodeId = u32;

/// A state: which atoms are true (bitset) and the value of every fluent.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Bit `i` of word `i / 64` is atom `i`.
    pub atoms: Vec<u64>,
    /// Fluent values (`NaN` = undefined).
    pub fluents: Vec<f64>,
}

impl State {
    /// Whether atom `a` is true.
    #[inline]
    pub fn atom(&self, a: AtomId) -> bool {
        let i = a as usize;
        self.atoms
            .get(i / 64)
            .is_some_and(|w| (w >> (i % 64)) & 1 == 1)
    }

    /// Set atom `a` to `value`.
    #[inline]
    pub fn set_atom(&mut self, a: AtomId, value: bool) {
        let i = a as usize;
        if let Some(w) = self.atoms.get_mut(i / 64) {
            if value {
                *w |= 1 << (i % 64);
            } else {
                *w &= !(1 << (i % 64));
            }
        }
    }

    /// Bitwise equality (unlike `==`, an undefined `NaN` fluent equals itself), as used to
    /// detect that an event changed nothing.
    pub fn same_as(&self, other: &State) -> bool {
        // Word by word rather than `==` on the vectors, which calls `memcmp` (a call and
        // its set-up cost more than comparing the one or two words of a typical bitset).
        self.atoms.len() == other.atoms.len()
            && self
                .atoms
                .iter()
                .zip(&other.atoms)
                .fold(true, |eq, (a, b)| eq & (a == b))
            && self.fluents.len() == other.fluents.len()
            && self
                .fluents
                .iter()
                .zip(&other.fluents)
                .all(|(a, b)| a.to_bits() == b.to_bits())
    }

    /// Value of fluent `f` (`NaN` if undefined or out of range).
    #[inline]
    pub fn fluent(&self, f: FluentId) -> f64 {
        self.fluents.get(f as usize).copied().unwrap_or(f64::NAN)
    }
}

/// A ground atom or fluent name: symbol and object arguments.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GroundName {
    /// Predicate or function name.
    pub symbol: String,
    /// Object names.
    pub args: Vec<String>,
}

impl std::fmt::Display for GroundName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "({}", self.symbol)?;
        for a in &self.args {
            write!(f, " {a}")?;
        }
        write!(f, ")")
    }
}

/// A node of the expression arena. Children are earlier ids.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ExprNode {
    /// A constant (including folded static fluents).
    Const(f64),
    /// A fluent's current value.
    Fluent(FluentId),
    /// `#t`, the length of the time step.
    Delta,
    /// `a + b`.
    Add(ExprId, ExprId),
    /// `a - b`.
    Sub(ExprId, ExprId),
    /// `a * b`.
    Mul(ExprId, ExprId),
    /// `a / b`.
    Div(ExprId, ExprId),
    /// `-a`.
    Neg(ExprId),
    /// `a ^ b` ([`pow`]).
    Pow(ExprId, ExprId),
}

/// A numeric comparison `lhs op rhs`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Comparison {
    /// Operator.
    pub op: CmpOp,
    /// Left expression.
    pub lhs: ExprId,
    /// Right expression.
    pub rhs: ExprId,
}

/// A node of the condition arena, for the parts of a condition that are not plain
/// conjunctions of literals and comparisons.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CondNode {
    /// Always true.
    True,
    /// Always false.
    False,
    /// Atom true.
    Atom(AtomId),
    /// Atom false.
    NotAtom(AtomId),
    /// All of `kids[start..start+len]`.
    And(u32, u32),
    /// Any of `kids[start..start+len]`.
    Or(u32, u32),
    /// Negation of a node.
    Not(NodeId),
    /// A comparison.
    Cmp(Comparison),
}

/// A ground condition: a conjunction of positive atoms, negative atoms, comparisons and
/// (rarely) complex sub-formulas. Empty means true.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Condition {
    /// Atoms that must be true.
    pub pos: Vec<AtomId>,
    /// Atoms that must be false.
    pub neg: Vec<AtomId>,
    /// Comparisons that must hold.
    pub numeric: Vec<Comparison>,
    /// Other sub-formulas (disjunctions, negated conjunctions, `false`) that must hold.
    pub complex: Vec<NodeId>,
}

/// A ground numeric update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NumericEffect {
    /// Target fluent.
    pub fluent: FluentId,
    /// Operator.
    pub op: AssignOp,
    /// Value expression, evaluated in the state before the happening.
    pub value: ExprId,
}

/// Unconditional part of a ground effect.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SimpleEffect {
    /// Atoms made true.
    pub add: Vec<AtomId>,
    /// Atoms made false (adds win over deletes).
    pub del: Vec<AtomId>,
    /// Numeric updates.
    pub numeric: Vec<NumericEffect>,
}

/// A conditional effect `(when condition effect)`.
#[derive(Debug, Clone, PartialEq)]
pub struct ConditionalEffect {
    /// Evaluated in the state before the happening.
    pub condition: Condition,
    /// Applied if the condition holds.
    pub effect: SimpleEffect,
}

/// A ground action, process or event.
#[derive(Debug, Clone, PartialEq)]
pub struct GroundOperator {
    /// Action, process or event.
    pub kind: OperatorKind,
    /// Operator name.
    pub name: String,
    /// Object arguments.
    pub args: Vec<String>,
    /// Precondition.
    pub precondition: Condition,
    /// Unconditional effects.
    pub effect: SimpleEffect,
    /// Conditional effects.
    pub conditional: Vec<ConditionalEffect>,
    /// Set if two unconditional numeric effects on one fluent cannot be combined (an
    /// `assign`/`scale` together with any other update); applying the operator then fails.
    pub conflict: Option<FluentId>,
}

impl GroundOperator {
    /// `(name arg ...)`.
    pub fn display_name(&self) -> String {
        GroundName {
            symbol: self.name.clone(),
            args: self.args.clone(),
        }
        .to_string()
    }
}

/// Why applying an operator failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ApplyError {
    /// Two effects of one happening update the same fluent incompatibly.
    #[error("conflicting numeric effects on fluent {fluent} in `{operator}`")]
    Conflict {
        /// The operator, as `(name args)`.
        operator: String,
        /// Fluent name.
        fluent: String,
    },
    /// Events kept changing the state.
    #[error("event cascade did not reach a fixed point within {rounds} rounds")]
    CascadeLimit {
        /// The limit.
        rounds: usize,
    },
}

/// One grounding of a global state constraint (ENHSP's `:constraint`), which every state
/// of a plan must satisfy.
#[derive(Debug, Clone)]
pub struct GroundConstraint {
    /// The constraint's name.
    pub name: String,
    /// Objects bound to its parameters.
    pub args: Vec<String>,
    /// What must hold.
    pub condition: Condition,
}

impl GroundConstraint {
    /// `name` or `(name o1 o2)` for messages.
    pub fn display_name(&self) -> String {
        if self.args.is_empty() {
            self.name.clone()
        } else {
            format!("({} {})", self.name, self.args.join(" "))
        }
    }
}

/// Reusable buffers for [`Grounded::fire_events`] and [`Grounded::step_processes`].
#[derive(Debug, Clone)]
pub struct Scratch {
    a: State,
    b: State,
}

/// The grounded model. Build with [`ground`](super::grounder::ground).
#[derive(Debug, Clone)]
pub struct Grounded {
    /// Atom names by id.
    pub atoms: Vec<GroundName>,
    /// Fluent names by id.
    pub fluents: Vec<GroundName>,
    /// Ground actions.
    pub actions: Vec<GroundOperator>,
    /// Ground processes.
    pub processes: Vec<GroundOperator>,
    /// Ground events.
    pub events: Vec<GroundOperator>,
    /// Initial state.
    pub init: State,
    /// Goal.
    pub goal: Condition,
    /// Global state constraints, one per grounding that grounding could not decide true
    /// (a grounding that is false everywhere stays, so no state satisfies it).
    pub constraints: Vec<GroundConstraint>,
    /// Expression arena.
    pub exprs: Vec<ExprNode>,
    /// Condition arena.
    pub nodes: Vec<CondNode>,
    /// Children lists of `And`/`Or` nodes.
    pub kids: Vec<NodeId>,
    /// Tolerance for numeric `=` (see [`GroundOptions::eq_tolerance`](super::grounder::GroundOptions::eq_tolerance)).
    pub eq_tolerance: f64,
    // Name lookups, kept in step with `atoms`, `fluents` and `actions` by the grounder.
    pub(super) atom_index: HashMap<GroundName, AtomId>,
    pub(super) fluent_index: HashMap<GroundName, FluentId>,
    pub(super) action_index: HashMap<GroundName, usize>,
    /// Fluents that are constant because grounding folded them, with their values (for
    /// lookups by the validator and for reporting).
    pub static_fluents: BTreeMap<GroundName, f64>,
    /// Facts of static predicates (true forever).
    pub static_facts: BTreeSet<GroundName>,
}

// ---------------------------------------------------------------------------------------
// Evaluation.

impl Grounded {
    /// Evaluate an expression in `s`; `dt` is the value of `#t` (0 outside processes).
    pub fn eval(&self, e: ExprId, s: &State, dt: f64) -> f64 {
        match self.exprs.get(e as usize) {
            Some(ExprNode::Const(v)) => *v,
            Some(ExprNode::Fluent(f)) => s.fluent(*f),
            Some(ExprNode::Delta) => dt,
            Some(ExprNode::Add(a, b)) => self.eval(*a, s, dt) + self.eval(*b, s, dt),
            Some(ExprNode::Sub(a, b)) => self.eval(*a, s, dt) - self.eval(*b, s, dt),
            Some(ExprNode::Mul(a, b)) => self.eval(*a, s, dt) * self.eval(*b, s, dt),
            Some(ExprNode::Div(a, b)) => self.eval(*a, s, dt) / self.eval(*b, s, dt),
            Some(ExprNode::Neg(a)) => -self.eval(*a, s, dt),
            Some(ExprNode::Pow(a, b)) => pow(self.eval(*a, s, dt), self.eval(*b, s, dt)),
            None => f64::NAN,
        }
    }

    /// Whether a comparison holds in `s`.
    #[inline]
    pub fn compare(&self, c: &Comparison, s: &State) -> bool {
        let a = self.eval(c.lhs, s, 0.0);
        let b = self.eval(c.rhs, s, 0.0);
        cmp_values(c.op, a, b, self.eq_tolerance)
    }

    fn node(&self, n: NodeId, s: &State) -> bool {
        match self.nodes.get(n as usize) {
            Some(CondNode::True) => true,
            Some(CondNode::False) | None => false,
            Some(CondNode::Atom(a)) => s.atom(*a),
            Some(CondNode::NotAtom(a)) => !s.atom(*a),
            Some(CondNode::And(start, len)) => self
                .kid_slice(*start, *len)
                .iter()
                .all(|&k| self.node(k, s)),
            Some(CondNode::Or(start, len)) => self
                .kid_slice(*start, *len)
                .iter()
                .any(|&k| self.node(k, s)),
            Some(CondNode::Not(k)) => !self.node(*k, s),
            Some(CondNode::Cmp(c)) => self.compare(c, s),
        }
    }

    fn kid_slice(&self, start: u32, len: u32) -> &[NodeId] {
        let (a, b) = (start as usize, start as usize + len as usize);
        self.kids.get(a..b).unwrap_or(&[])
    }

    /// Whether condition `c` holds in state `s`.
    pub fn holds(&self, c: &Condition, s: &State) -> bool {
        c.pos.iter().all(|&a| s.atom(a))
            && c.neg.iter().all(|&a| !s.atom(a))
            && c.numeric.iter().all(|n| self.compare(n, s))
            && c.complex.iter().all(|&n| self.node(n, s))
    }

    /// Whether the goal holds in `s`.
    pub fn goal_holds(&self, s: &State) -> bool {
        self.holds(&self.goal, s)
    }

    /// The first global state constraint that `s` violates, if any.
    pub fn violated_constraint(&self, s: &State) -> Option<&GroundConstraint> {
        self.constraints
            .iter()
            .find(|c| !self.holds(&c.condition, s))
    }

    /// Whether `s` satisfies every global state constraint.
    #[inline]
    pub fn constraints_hold(&self, s: &State) -> bool {
        self.constraints.iter().all(|c| self.holds(&c.condition, s))
    }

    fn apply_simple(&self, e: &SimpleEffect, pre: &State, out: &mut State, dt: f64) {
        for &a in &e.del {
            out.set_atom(a, false);
        }
        for &a in &e.add {
            out.set_atom(a, true);
        }
        for n in &e.numeric {
            let v = self.eval(n.value, pre, dt);
            if let Some(slot) = out.fluents.get_mut(n.fluent as usize) {
                match n.op {
                    AssignOp::Assign => *slot = v,
                    AssignOp::Increase => *slot += v,
                    AssignOp::Decrease => *slot -= v,
                    AssignOp::ScaleUp => *slot *= v,
                    AssignOp::ScaleDown => *slot /= v,
                }
            }
        }
    }

    /// Apply an instantaneous happening (action or event) to `pre`, writing the successor
    /// into `out` (which is overwritten). The precondition is *not* checked. All conditions
    /// and values are evaluated in `pre`; deletes are applied before adds; several
    /// increases/decreases of one fluent add up.
    pub fn apply(
        &self,
        op: &GroundOperator,
        pre: &State,
        out: &mut State,
    ) -> Result<(), ApplyError> {
        if let Some(f) = op.conflict {
            return Err(self.conflict_error(op, f));
        }
        out.clone_from(pre);
        // Deletes of all parts first, then adds, so that an add always wins.
        for c in &op.conditional {
            if self.holds(&c.condition, pre) {
                for &a in &c.effect.del {
                    out.set_atom(a, false);
                }
            }
        }
        self.apply_simple(&op.effect, pre, out, 0.0);
        for c in &op.conditional {
            if self.holds(&c.condition, pre) {
                for &a in &c.effect.add {
                    out.set_atom(a, true);
                }
                for n in &c.effect.numeric {
                    let v = self.eval(n.value, pre, 0.0);
                    if let Some(slot) = out.fluents.get_mut(n.fluent as usize) {
                        apply_op(n.op, slot, v);
                    }
                }
            }
        }
        Ok(())
    }

    fn conflict_error(&self, op: &GroundOperator, f: FluentId) -> ApplyError {
        ApplyError::Conflict {
            operator: op.display_name(),
            fluent: self
                .fluents
                .get(f as usize)
                .map_or_else(|| f.to_string(), |n| n.to_string()),
        }
    }

    /// Fresh scratch buffers sized for this model.
    pub fn scratch(&self) -> Scratch {
        Scratch {
            a: self.init.clone(),
            b: self.init.clone(),
        }
    }

    /// Advance time by `dt`: every process whose precondition holds in `state` applies its
    /// effects, all evaluated in the same pre-state; increases/decreases of one fluent by
    /// several processes add up. Boolean process effects and `assign`/`scale` effects are
    /// applied afterwards in process order. Returns how many processes were active.
    pub fn step_processes(&self, state: &mut State, dt: f64, scratch: &mut Scratch) -> usize {
        let pre = &mut scratch.a;
        pre.clone_from(state);
        let mut active = 0;
        for p in &self.processes {
            if !self.holds(&p.precondition, pre) {
                continue;
            }
            active += 1;
            for n in &p.effect.numeric {
                if matches!(n.op, AssignOp::Increase | AssignOp::Decrease) {
                    let v = self.eval(n.value, pre, dt);
                    if let Some(slot) = state.fluents.get_mut(n.fluent as usize) {
                        apply_op(n.op, slot, v);
                    }
                }
            }
        }
        if active == 0 {
            return 0;
        }
        for p in &self.processes {
            let has_other = !p.effect.add.is_empty()
                || !p.effect.del.is_empty()
                || p.effect
                    .numeric
                    .iter()
                    .any(|n| !matches!(n.op, AssignOp::Increase | AssignOp::Decrease));
            if !has_other || !self.holds(&p.precondition, pre) {
                continue;
            }
            for &a in &p.effect.del {
                state.set_atom(a, false);
            }
            for &a in &p.effect.add {
                state.set_atom(a, true);
            }
            for n in &p.effect.numeric {
                if !matches!(n.op, AssignOp::Increase | AssignOp::Decrease) {
                    let v = self.eval(n.value, pre, dt);
                    if let Some(slot) = state.fluents.get_mut(n.fluent as usize) {
                        apply_op(n.op, slot, v);
                    }
                }
            }
        }
        active
    }

    /// Fire events to a fixed point. A *round* visits the events in id order and applies
    /// each one whose precondition holds in the current state (so later events in a round
    /// see earlier ones' effects); each event fires at most once per round. Rounds repeat
    /// until a round leaves the state unchanged (events whose effects are already true do
    /// not count as change). More than `max_rounds` changing rounds is an error. Returns
    /// the number of event firings that changed the state.
    pub fn fire_events(
        &self,
        state: &mut State,
        max_rounds: usize,
        scratch: &mut Scratch,
    ) -> Result<usize, ApplyError> {
        let mut fired = 0;
        for _round in 0..max_rounds {
            let mut changed = false;
            for e in &self.events {
                if !self.holds(&e.precondition, state) {
                    continue;
                }
                self.apply(e, state, &mut scratch.b)?;
                if !scratch.b.same_as(state) {
                    std::mem::swap(state, &mut scratch.b);
                    changed = true;
                    fired += 1;
                }
            }
            if !changed {
                return Ok(fired);
            }
        }
        Err(ApplyError::CascadeLimit { rounds: max_rounds })
    }

    /// Indices (into [`Grounded::actions`]) of the actions applicable in `s`.
    pub fn applicable<'s>(&'s self, s: &'s State) -> impl Iterator<Item = usize> + 's {
        self.actions
            .iter()
            .enumerate()
            .filter(move |(_, a)| self.holds(&a.precondition, s))
            .map(|(i, _)| i)
    }

    /// Change the initial value of a fluent after grounding. Always sound: fluents with an
    /// id are never folded. Returns `false` if `id` is out of range.
    pub fn set_initial_fluent(&mut self, id: FluentId, value: f64) -> bool {
        match self.init.fluents.get_mut(id as usize) {
            Some(slot) => {
                *slot = value;
                true
            }
            None => false,
        }
    }

    /// Id of the atom `(symbol args...)`, if it exists (static and unreachable atoms have
    /// no id).
    pub fn atom_id(&self, symbol: &str, args: &[&str]) -> Option<AtomId> {
        self.atom_index.get(&ground_name(symbol, args)).copied()
    }

    /// Id of the fluent `(symbol args...)`, if it was kept as a fluent.
    pub fn fluent_id(&self, symbol: &str, args: &[&str]) -> Option<FluentId> {
        self.fluent_index.get(&ground_name(symbol, args)).copied()
    }

    /// Index into [`Grounded::actions`] of the ground action `(name args...)`, if it
    /// survived grounding.
    pub fn action_index(&self, name: &str, args: &[&str]) -> Option<usize> {
        self.action_index.get(&ground_name(name, args)).copied()
    }

    /// Value of `(symbol args...)` in `s`: a fluent's value, or a folded constant.
    pub fn value_of(&self, s: &State, symbol: &str, args: &[&str]) -> Option<f64> {
        let key = ground_name(symbol, args);
        if let Some(&id) = self.fluent_index.get(&key) {
            return Some(s.fluent(id));
        }
        self.static_fluents.get(&key).copied()
    }

    /// Whether `(symbol args...)` is true in `s` (static facts included).
    pub fn atom_true(&self, s: &State, symbol: &str, args: &[&str]) -> bool {
        let key = ground_name(symbol, args);
        match self.atom_index.get(&key) {
            Some(&id) => s.atom(id),
            None => self.static_facts.contains(&key),
        }
    }
}

fn ground_name(symbol: &str, args: &[&str]) -> GroundName {
    GroundName {
        symbol: symbol.to_lowercase(),
        args: args.iter().map(|a| a.to_lowercase()).collect(),
    }
}

/// `base ^ exponent`, the one definition every evaluator uses (grounding's folding, the
/// interpreter, the planner's compiled programs and its interval arithmetic at points), so
/// that they agree bit for bit. Integer exponents up to 64 in magnitude multiply
/// (`powi`); others use `powf`. As with `/` by zero, no error: IEEE results, so a negative
/// base with a fractional exponent is `NaN` (undefined, and every comparison with it is
/// false) and `0 ^ -1` is `inf`.
#[inline]
pub fn pow(base: f64, exponent: f64) -> f64 {
    if exponent.fract() == 0.0 && exponent.abs() <= 64.0 {
        base.powi(exponent as i32)
    } else {
        base.powf(exponent)
    }
}

/// Applies a numeric effect's assignment `op` with value `v` to `slot` (shared by the
/// library's semantics and the planner's compiled engine, so both agree exactly).
#[inline]
pub fn apply_op(op: AssignOp, slot: &mut f64, v: f64) {
    match op {
        AssignOp::Assign => *slot = v,
        AssignOp::Increase => *slot += v,
        AssignOp::Decrease => *slot -= v,
        AssignOp::ScaleUp => *slot *= v,
        AssignOp::ScaleDown => *slot /= v,
    }
}

/// Compare two values with a relative tolerance `eps = tol * max(1, |a|, |b|)`: values
/// closer than `eps` count as equal, so `<`/`>` need a gap of more than `eps` and `<=`/`>=`
/// accept an excess of up to `eps`. This keeps `(= (t) 0.5)` and `(> (t) 0.5)` consistent
/// when `t` was accumulated in floating point (25 steps of 0.02 give 0.5000000000000001).
/// Every comparison involving `NaN` is false.
#[inline]
pub fn cmp_values(op: CmpOp, a: f64, b: f64, tol: f64) -> bool {
    let eps = tol * 1f64.max(a.abs()).max(b.abs());
    match op {
        CmpOp::Lt => a < b - eps,
        CmpOp::Le => a <= b + eps,
        CmpOp::Eq => (a - b).abs() <= eps,
        CmpOp::Ge => a >= b - eps,
        CmpOp::Gt => a > b + eps,
    }
}

#[cfg(test)]
mod tests {
    use super::pow;

    #[test]
    fn power_follows_ieee_like_division() {
        assert_eq!(pow(3.0, 2.0), 9.0);
        assert_eq!(pow(-2.0, 3.0), -8.0);
        assert!((pow(9.0, 0.5) - 3.0).abs() < 1e-15);
        assert_eq!(pow(2.0, -1.0), 0.5);
        // Undefined as `/` by zero is: NaN (every comparison false) or an infinity.
        assert!(pow(-4.0, 0.5).is_nan());
        assert_eq!(pow(0.0, -1.0), f64::INFINITY);
        assert!(pow(f64::NAN, 2.0).is_nan());
    }
}
