//! Grounding: a checked domain + problem → a compact indexed model for planners.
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
//!   values. Name a function in [`GroundOptions::keep_fluents`] to keep it as a fluent so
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
//! let g = ground(&domain, &problem, &GroundOptions::default())?;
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

use super::ast::{self, *};
use super::check::TypeTable;
use super::error::{Diagnostic, ErrorKind, Span};
use std::collections::{BTreeMap, BTreeSet, HashMap, HashSet};

/// Id of a ground atom (index into [`Grounded::atoms`] and the state bitset).
pub type AtomId = u32;
/// Id of a numeric fluent (index into [`Grounded::fluents`] and `State::fluents`).
pub type FluentId = u32;
/// Index of an expression node in the grounded expression arena.
pub type ExprId = u32;
/// Index of a condition node in the grounded condition arena.
pub type NodeId = u32;

/// Options for grounding.
#[derive(Debug, Clone)]
pub struct GroundOptions {
    /// Function names that stay fluents even if no operator changes them, so that their
    /// initial values can be changed after grounding.
    pub keep_fluents: Vec<String>,
    /// Refuse to produce more ground operators (plus quantifier instances) than this: a
    /// clear error instead of exhausting memory.
    pub max_operators: usize,
    /// Tolerance for numeric `=`: `|a - b| <= eq_tolerance * max(1, |a|, |b|)`.
    pub eq_tolerance: f64,
}

impl Default for GroundOptions {
    fn default() -> Self {
        GroundOptions {
            keep_fluents: Vec::new(),
            max_operators: 1_000_000,
            eq_tolerance: 1e-9,
        }
    }
}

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

/// Reusable buffers for [`Grounded::fire_events`] and [`Grounded::step_processes`].
#[derive(Debug, Clone)]
pub struct Scratch {
    a: State,
    b: State,
}

/// The grounded model. Build with [`ground`].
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
    /// Expression arena.
    pub exprs: Vec<ExprNode>,
    /// Condition arena.
    pub nodes: Vec<CondNode>,
    /// Children lists of `And`/`Or` nodes.
    pub kids: Vec<NodeId>,
    /// Tolerance for numeric `=` (see [`GroundOptions::eq_tolerance`]).
    pub eq_tolerance: f64,
    atom_index: HashMap<GroundName, AtomId>,
    fluent_index: HashMap<GroundName, FluentId>,
    action_index: HashMap<GroundName, usize>,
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

// ---------------------------------------------------------------------------------------
// Grounding.

/// Intermediate ground formula over candidate atom/fluent indices (before reachability).
#[derive(Debug, Clone, PartialEq)]
enum GF {
    True,
    False,
    Atom(usize),
    Not(Box<GF>),
    And(Vec<GF>),
    Or(Vec<GF>),
    Cmp(CmpOp, GE, GE),
}

/// Intermediate ground expression.
#[derive(Debug, Clone, PartialEq)]
enum GE {
    Const(f64),
    Fluent(usize),
    Delta,
    Bin(ArithOp, Box<GE>, Box<GE>),
    Neg(Box<GE>),
}

#[derive(Debug, Clone, Default)]
struct GEff {
    add: Vec<usize>,
    del: Vec<usize>,
    numeric: Vec<(usize, AssignOp, GE)>,
    conditional: Vec<(GF, GEff)>,
}

struct PreOp {
    kind: OperatorKind,
    name: String,
    args: Vec<u32>,
    pre: GF,
    eff: GEff,
}

fn g_and(parts: Vec<GF>) -> GF {
    let mut out = Vec::new();
    for p in parts {
        match p {
            GF::True => {}
            GF::False => return GF::False,
            GF::And(inner) => out.extend(inner),
            other => out.push(other),
        }
    }
    match out.len() {
        0 => GF::True,
        1 => out.pop().unwrap_or(GF::True),
        _ => GF::And(out),
    }
}

fn g_or(parts: Vec<GF>) -> GF {
    let mut out = Vec::new();
    for p in parts {
        match p {
            GF::False => {}
            GF::True => return GF::True,
            GF::Or(inner) => out.extend(inner),
            other => out.push(other),
        }
    }
    match out.len() {
        0 => GF::False,
        1 => out.pop().unwrap_or(GF::False),
        _ => GF::Or(out),
    }
}

fn g_not(f: GF) -> GF {
    match f {
        GF::True => GF::False,
        GF::False => GF::True,
        GF::Not(inner) => *inner,
        other => GF::Not(Box::new(other)),
    }
}

fn g_bin(op: ArithOp, a: GE, b: GE) -> GE {
    if let (GE::Const(x), GE::Const(y)) = (&a, &b) {
        return GE::Const(match op {
            ArithOp::Add => x + y,
            ArithOp::Sub => x - y,
            ArithOp::Mul => x * y,
            ArithOp::Div => x / y,
        });
    }
    GE::Bin(op, Box::new(a), Box::new(b))
}

fn v_span(vars: &[Typed]) -> Span {
    vars.first()
        .map_or_else(Span::synthetic, |v| v.name.span.clone())
}

/// Combine `items` (non-empty) with `op` as a balanced tree.
fn balanced(op: ArithOp, mut items: Vec<GE>) -> GE {
    while items.len() > 1 {
        let mut next = Vec::with_capacity(items.len().div_ceil(2));
        let mut it = items.into_iter();
        while let Some(a) = it.next() {
            match it.next() {
                Some(b) => next.push(g_bin(op, a, b)),
                None => next.push(a),
            }
        }
        items = next;
    }
    items.pop().unwrap_or(GE::Const(0.0))
}

struct Grounder<'a> {
    domain: &'a Domain,
    types: TypeTable,
    objects: Vec<(String, TypeRef)>,
    object_index: HashMap<String, u32>,
    by_type: HashMap<String, Vec<u32>>,
    predicates: HashMap<&'a str, &'a PredicateDecl>,
    functions: HashMap<&'a str, &'a FunctionDecl>,
    fluent_predicates: HashSet<String>,
    fluent_functions: HashSet<String>,
    init_facts: HashSet<(String, Vec<u32>)>,
    init_values: HashMap<(String, Vec<u32>), f64>,
    cand_atoms: Vec<(String, Vec<u32>)>,
    cand_atom_index: HashMap<(String, Vec<u32>), usize>,
    cand_fluents: Vec<(String, Vec<u32>)>,
    cand_fluent_index: HashMap<(String, Vec<u32>), usize>,
    tol: f64,
    max_ops: usize,
    ops_count: usize,
}

type Binding = Vec<(String, u32)>;

fn gerr<T>(span: &Span, msg: impl Into<String>) -> Result<T, Diagnostic> {
    Err(Diagnostic::error(ErrorKind::Grounding, span, msg))
}

fn collect_effect_targets(e: &Effect, preds: &mut HashSet<String>, funcs: &mut HashSet<String>) {
    match e {
        Effect::And(es, _) => es
            .iter()
            .for_each(|x| collect_effect_targets(x, preds, funcs)),
        Effect::Add(a) | Effect::Delete(a, _) => {
            preds.insert(a.name.text.clone());
        }
        Effect::Forall(_, b, _) | Effect::When(_, b, _) => collect_effect_targets(b, preds, funcs),
        Effect::Numeric(_, t, _, _) => {
            funcs.insert(t.name.text.clone());
        }
    }
}

impl<'a> Grounder<'a> {
    fn objects_of(&mut self, ty: &TypeRef) -> Vec<u32> {
        let key = match ty {
            TypeRef::Object => "object".to_string(),
            TypeRef::Named(n) => n.text.clone(),
            TypeRef::Either(ns, _) => {
                let v: Vec<&str> = ns.iter().map(|n| n.text.as_str()).collect();
                format!("(either {})", v.join(" "))
            }
        };
        if let Some(v) = self.by_type.get(&key) {
            return v.clone();
        }
        let v: Vec<u32> = self
            .objects
            .iter()
            .enumerate()
            .filter(|(_, (_, t))| self.types.compatible(t, ty))
            .map(|(i, _)| i as u32)
            .collect();
        self.by_type.insert(key, v.clone());
        v
    }

    fn resolve(&self, t: &Term, b: &Binding) -> Result<u32, Diagnostic> {
        match t {
            Term::Var(n) => match b.iter().rev().find(|(v, _)| *v == n.text) {
                Some((_, o)) => Ok(*o),
                None => gerr(&n.span, format!("unbound variable `{}`", n.text)),
            },
            Term::Const(n) => match self.object_index.get(&n.text) {
                Some(o) => Ok(*o),
                None => gerr(&n.span, format!("undefined object `{}`", n.text)),
            },
        }
    }

    fn resolve_args(&self, a: &Application, b: &Binding) -> Result<Vec<u32>, Diagnostic> {
        a.args.iter().map(|t| self.resolve(t, b)).collect()
    }

    fn atom_index(&mut self, key: (String, Vec<u32>)) -> usize {
        if let Some(&i) = self.cand_atom_index.get(&key) {
            return i;
        }
        let i = self.cand_atoms.len();
        self.cand_atoms.push(key.clone());
        self.cand_atom_index.insert(key, i);
        i
    }

    fn fluent_index(&mut self, key: (String, Vec<u32>)) -> usize {
        if let Some(&i) = self.cand_fluent_index.get(&key) {
            return i;
        }
        let i = self.cand_fluents.len();
        self.cand_fluents.push(key.clone());
        self.cand_fluent_index.insert(key, i);
        i
    }

    fn ground_atom(&mut self, a: &Application, b: &Binding) -> Result<GF, Diagnostic> {
        if !self.predicates.contains_key(a.name.text.as_str()) {
            return gerr(
                &a.name.span,
                format!("undefined predicate `{}`", a.name.text),
            );
        }
        let key = (a.name.text.clone(), self.resolve_args(a, b)?);
        if !self.fluent_predicates.contains(&a.name.text) {
            return Ok(if self.init_facts.contains(&key) {
                GF::True
            } else {
                GF::False
            });
        }
        Ok(GF::Atom(self.atom_index(key)))
    }

    fn formula(&mut self, f: &Formula, b: &mut Binding) -> Result<GF, Diagnostic> {
        Ok(match f {
            Formula::And(fs, _) => {
                let mut parts = Vec::with_capacity(fs.len());
                for g in fs {
                    let x = self.formula(g, b)?;
                    if x == GF::False {
                        return Ok(GF::False);
                    }
                    parts.push(x);
                }
                g_and(parts)
            }
            Formula::Or(fs, _) => {
                let mut parts = Vec::with_capacity(fs.len());
                for g in fs {
                    parts.push(self.formula(g, b)?);
                }
                g_or(parts)
            }
            Formula::Not(g, _) => g_not(self.formula(g, b)?),
            Formula::Imply(x, y, _) => {
                let x = self.formula(x, b)?;
                let y = self.formula(y, b)?;
                g_or(vec![g_not(x), y])
            }
            Formula::Exists(vars, body, _) | Formula::Forall(vars, body, _) => {
                let exists = matches!(f, Formula::Exists(..));
                let mut parts = Vec::new();
                self.quantify(vars, 0, b, &mut |g: &mut Self, b: &mut Binding| {
                    parts.push(g.formula(body, b)?);
                    Ok(())
                })?;
                if exists {
                    g_or(parts)
                } else {
                    g_and(parts)
                }
            }
            Formula::Atom(a) => self.ground_atom(a, b)?,
            Formula::Equal(x, y, _) => {
                if self.resolve(x, b)? == self.resolve(y, b)? {
                    GF::True
                } else {
                    GF::False
                }
            }
            Formula::Compare(op, x, y, _) => {
                let x = self.expr(x, b)?;
                let y = self.expr(y, b)?;
                if let (GE::Const(p), GE::Const(q)) = (&x, &y) {
                    if cmp_values(*op, *p, *q, self.tol) {
                        GF::True
                    } else {
                        GF::False
                    }
                } else {
                    GF::Cmp(*op, x, y)
                }
            }
        })
    }

    /// Call `f` once per assignment of `vars[i..]` to objects of their types.
    fn quantify(
        &mut self,
        vars: &[Typed],
        i: usize,
        b: &mut Binding,
        f: &mut dyn FnMut(&mut Self, &mut Binding) -> Result<(), Diagnostic>,
    ) -> Result<(), Diagnostic> {
        let Some(v) = vars.get(i) else {
            // Quantifier instances count against the same budget as ground operators, so
            // a `forall` over many variables cannot expand without bound.
            self.ops_count += 1;
            if self.ops_count > self.max_ops {
                return gerr(
                    &v_span(vars),
                    format!(
                        "more than {} ground operators and quantifier instances; grounding stopped",
                        self.max_ops
                    ),
                );
            }
            return f(self, b);
        };
        for o in self.objects_of(&v.ty) {
            b.push((v.name.text.clone(), o));
            let r = self.quantify(vars, i + 1, b, f);
            b.pop();
            r?;
        }
        Ok(())
    }

    fn expr(&mut self, e: &Expr, b: &Binding) -> Result<GE, Diagnostic> {
        Ok(match e {
            Expr::Number(v, _) => GE::Const(*v),
            Expr::TimeDelta(_) => GE::Delta,
            Expr::TotalTime(s) => return gerr(s, "`total-time` cannot be grounded here"),
            Expr::Duration(s) => {
                return gerr(
                    s,
                    "`?duration` outside a durative action cannot be grounded",
                )
            }
            Expr::Fluent(a) => {
                if !self.functions.contains_key(a.name.text.as_str()) {
                    return gerr(
                        &a.name.span,
                        format!("undefined function `{}`", a.name.text),
                    );
                }
                let key = (a.name.text.clone(), self.resolve_args(a, b)?);
                if self.fluent_functions.contains(&a.name.text) {
                    GE::Fluent(self.fluent_index(key))
                } else {
                    GE::Const(self.init_values.get(&key).copied().unwrap_or(f64::NAN))
                }
            }
            Expr::Op(op, args, s) => {
                let mut it = args.iter();
                let Some(first) = it.next() else {
                    return gerr(s, "operator without operands");
                };
                let first = self.expr(first, b)?;
                if *op == ArithOp::Sub && args.len() == 1 {
                    return Ok(match first {
                        GE::Const(v) => GE::Const(-v),
                        other => GE::Neg(Box::new(other)),
                    });
                }
                let mut rest = Vec::with_capacity(args.len() - 1);
                for x in it {
                    rest.push(self.expr(x, b)?);
                }
                // n-ary operators become balanced binary trees, so a 10,000-operand sum
                // does not turn into a 10,000-deep chain (which would make evaluation
                // recurse that deep). `(- a b c)` is `a - (b + c)`, `(/ a b c)` is
                // `a / (b * c)`.
                match op {
                    ArithOp::Add | ArithOp::Mul => {
                        let mut all = Vec::with_capacity(args.len());
                        all.push(first);
                        all.extend(rest);
                        balanced(*op, all)
                    }
                    ArithOp::Sub | ArithOp::Div => {
                        let combine = if *op == ArithOp::Sub {
                            ArithOp::Add
                        } else {
                            ArithOp::Mul
                        };
                        g_bin(*op, first, balanced(combine, rest))
                    }
                }
            }
        })
    }

    fn effect(&mut self, e: &Effect, b: &mut Binding, out: &mut GEff) -> Result<(), Diagnostic> {
        match e {
            Effect::And(es, _) => {
                for x in es {
                    self.effect(x, b, out)?;
                }
            }
            Effect::Add(a) | Effect::Delete(a, _) => {
                if !self.predicates.contains_key(a.name.text.as_str()) {
                    return gerr(
                        &a.name.span,
                        format!("undefined predicate `{}`", a.name.text),
                    );
                }
                let key = (a.name.text.clone(), self.resolve_args(a, b)?);
                let i = self.atom_index(key);
                if matches!(e, Effect::Add(_)) {
                    out.add.push(i);
                } else {
                    out.del.push(i);
                }
            }
            Effect::Forall(vars, body, _) => {
                self.quantify(vars, 0, b, &mut |g: &mut Self, b: &mut Binding| {
                    g.effect(body, b, out)
                })?;
            }
            Effect::When(c, body, _) => {
                let cond = self.formula(c, b)?;
                if cond == GF::False {
                    return Ok(());
                }
                let mut inner = GEff::default();
                self.effect(body, b, &mut inner)?;
                if cond == GF::True {
                    out.add.extend(inner.add);
                    out.del.extend(inner.del);
                    out.numeric.extend(inner.numeric);
                    out.conditional.extend(inner.conditional);
                } else {
                    // Nested `when`s become one conditional effect with a conjoined condition.
                    let nested = std::mem::take(&mut inner.conditional);
                    out.conditional.push((cond.clone(), inner));
                    for (c2, e2) in nested {
                        out.conditional.push((g_and(vec![cond.clone(), c2]), e2));
                    }
                }
            }
            Effect::Numeric(op, target, value, _) => {
                if !self.functions.contains_key(target.name.text.as_str()) {
                    return gerr(
                        &target.name.span,
                        format!("undefined function `{}`", target.name.text),
                    );
                }
                let key = (target.name.text.clone(), self.resolve_args(target, b)?);
                let f = self.fluent_index(key);
                let v = self.expr(value, b)?;
                out.numeric.push((f, *op, v));
            }
        }
        Ok(())
    }

    /// Enumerate bindings of an operator's parameters, pruning with static literals of the
    /// top-level precondition as soon as their arguments are bound.
    fn ground_operator(
        &mut self,
        op: &ast::Operator,
        out: &mut Vec<PreOp>,
    ) -> Result<(), Diagnostic> {
        let conjuncts: Vec<&Formula> = match &op.precondition {
            Formula::And(fs, _) => fs.iter().collect(),
            f => vec![f],
        };
        // (conjunct, parameter index after which all its variables are bound)
        let mut checks: Vec<Vec<&Formula>> = vec![Vec::new(); op.params.len().max(1)];
        for c in conjuncts {
            let (atom, _neg) = match c {
                Formula::Atom(a) => (a, false),
                Formula::Not(inner, _) => match &**inner {
                    Formula::Atom(a) => (a, true),
                    _ => continue,
                },
                _ => continue,
            };
            if self.fluent_predicates.contains(&atom.name.text) {
                continue;
            }
            let mut last = 0;
            let mut ok = true;
            for t in &atom.args {
                if let Term::Var(v) = t {
                    match op.params.iter().position(|p| p.name.text == v.text) {
                        Some(i) => last = last.max(i),
                        None => ok = false,
                    }
                }
            }
            if ok {
                checks[last].push(c);
            }
        }
        let domains: Vec<Vec<u32>> = op.params.iter().map(|p| self.objects_of(&p.ty)).collect();
        let mut binding: Binding = Vec::with_capacity(op.params.len());
        self.bind(op, &domains, &checks, &mut binding, out)
    }

    fn bind(
        &mut self,
        op: &ast::Operator,
        domains: &[Vec<u32>],
        checks: &[Vec<&Formula>],
        b: &mut Binding,
        out: &mut Vec<PreOp>,
    ) -> Result<(), Diagnostic> {
        let k = b.len();
        if k == op.params.len() {
            if k == 0 {
                for c in checks.first().into_iter().flatten() {
                    if self.formula(c, b)? == GF::False {
                        return Ok(());
                    }
                }
            }
            let pre = self.formula(&op.precondition, b)?;
            if pre == GF::False {
                return Ok(());
            }
            let mut eff = GEff::default();
            self.effect(&op.effect, b, &mut eff)?;
            self.ops_count += 1;
            if self.ops_count > self.max_ops {
                return gerr(
                    &op.span,
                    format!(
                        "more than {} ground operators; grounding stopped",
                        self.max_ops
                    ),
                );
            }
            out.push(PreOp {
                kind: op.kind,
                name: op.name.text.clone(),
                args: b.iter().map(|(_, o)| *o).collect(),
                pre,
                eff,
            });
            return Ok(());
        }
        let param = &op.params[k];
        for &o in &domains[k] {
            b.push((param.name.text.clone(), o));
            let mut pruned = false;
            for c in &checks[k] {
                if self.formula(c, b)? == GF::False {
                    pruned = true;
                    break;
                }
            }
            let r = if pruned {
                Ok(())
            } else {
                self.bind(op, domains, checks, b, out)
            };
            b.pop();
            r?;
        }
        Ok(())
    }
}

fn positive_atoms(f: &GF, out: &mut Vec<usize>) {
    match f {
        GF::Atom(a) => out.push(*a),
        GF::And(fs) => fs.iter().for_each(|g| positive_atoms(g, out)),
        _ => {}
    }
}

fn eff_adds(e: &GEff, out: &mut Vec<usize>) {
    out.extend(&e.add);
    for (_, c) in &e.conditional {
        eff_adds(c, out);
    }
}

/// Replace unreachable atoms by `false`.
fn prune(f: &GF, reached: &[bool]) -> GF {
    match f {
        GF::Atom(a) => {
            if reached.get(*a).copied().unwrap_or(false) {
                GF::Atom(*a)
            } else {
                GF::False
            }
        }
        GF::Not(g) => g_not(prune(g, reached)),
        GF::And(fs) => g_and(fs.iter().map(|g| prune(g, reached)).collect()),
        GF::Or(fs) => g_or(fs.iter().map(|g| prune(g, reached)).collect()),
        other => other.clone(),
    }
}

struct Compiler<'g> {
    g: &'g mut Grounded,
    atom_ids: Vec<Option<AtomId>>,
    fluent_ids: Vec<Option<FluentId>>,
}

impl Compiler<'_> {
    fn expr(&mut self, e: &GE) -> ExprId {
        let node = match e {
            GE::Const(v) => ExprNode::Const(*v),
            GE::Fluent(f) => match self.fluent_ids.get(*f).copied().flatten() {
                Some(id) => ExprNode::Fluent(id),
                None => ExprNode::Const(f64::NAN),
            },
            GE::Delta => ExprNode::Delta,
            GE::Neg(a) => {
                let a = self.expr(a);
                ExprNode::Neg(a)
            }
            GE::Bin(op, a, b) => {
                let a = self.expr(a);
                let b = self.expr(b);
                match op {
                    ArithOp::Add => ExprNode::Add(a, b),
                    ArithOp::Sub => ExprNode::Sub(a, b),
                    ArithOp::Mul => ExprNode::Mul(a, b),
                    ArithOp::Div => ExprNode::Div(a, b),
                }
            }
        };
        self.g.exprs.push(node);
        (self.g.exprs.len() - 1) as ExprId
    }

    fn atom(&self, a: usize) -> Option<AtomId> {
        self.atom_ids.get(a).copied().flatten()
    }

    fn node(&mut self, f: &GF) -> NodeId {
        let node = match f {
            GF::True => CondNode::True,
            GF::False => CondNode::False,
            GF::Atom(a) => match self.atom(*a) {
                Some(id) => CondNode::Atom(id),
                None => CondNode::False,
            },
            GF::Not(g) => match &**g {
                GF::Atom(a) => match self.atom(*a) {
                    Some(id) => CondNode::NotAtom(id),
                    None => CondNode::True,
                },
                other => {
                    let k = self.node(other);
                    CondNode::Not(k)
                }
            },
            GF::And(fs) | GF::Or(fs) => {
                let ks: Vec<NodeId> = fs.iter().map(|g| self.node(g)).collect();
                let start = self.g.kids.len() as u32;
                self.g.kids.extend(ks.iter());
                if matches!(f, GF::And(_)) {
                    CondNode::And(start, ks.len() as u32)
                } else {
                    CondNode::Or(start, ks.len() as u32)
                }
            }
            GF::Cmp(op, a, b) => {
                let lhs = self.expr(a);
                let rhs = self.expr(b);
                CondNode::Cmp(Comparison { op: *op, lhs, rhs })
            }
        };
        self.g.nodes.push(node);
        (self.g.nodes.len() - 1) as NodeId
    }

    fn condition(&mut self, f: &GF) -> Condition {
        let mut c = Condition::default();
        let parts: Vec<&GF> = match f {
            GF::True => vec![],
            GF::And(fs) => fs.iter().collect(),
            other => vec![other],
        };
        for p in parts {
            match p {
                GF::Atom(a) if self.atom(*a).is_some() => {
                    c.pos.extend(self.atom(*a));
                }
                GF::Not(g) if matches!(&**g, GF::Atom(a) if self.atom(*a).is_some()) => {
                    if let GF::Atom(a) = &**g {
                        c.neg.extend(self.atom(*a));
                    }
                }
                GF::Cmp(op, a, b) => {
                    let lhs = self.expr(a);
                    let rhs = self.expr(b);
                    c.numeric.push(Comparison { op: *op, lhs, rhs });
                }
                other => {
                    let n = self.node(other);
                    c.complex.push(n);
                }
            }
        }
        c
    }

    fn simple(&mut self, e: &GEff) -> SimpleEffect {
        let mut s = SimpleEffect::default();
        s.add.extend(e.add.iter().filter_map(|&a| self.atom(a)));
        s.del.extend(e.del.iter().filter_map(|&a| self.atom(a)));
        for (f, op, v) in &e.numeric {
            if let Some(id) = self.fluent_ids.get(*f).copied().flatten() {
                let value = self.expr(v);
                s.numeric.push(NumericEffect {
                    fluent: id,
                    op: *op,
                    value,
                });
            }
        }
        s
    }
}

fn find_conflict(e: &SimpleEffect) -> Option<FluentId> {
    for (i, a) in e.numeric.iter().enumerate() {
        for b in &e.numeric[i + 1..] {
            let additive = |o: AssignOp| matches!(o, AssignOp::Increase | AssignOp::Decrease);
            if a.fluent == b.fluent && !(additive(a.op) && additive(b.op)) {
                return Some(a.fluent);
            }
        }
    }
    None
}

/// Ground a (checked) domain and problem.
pub fn ground(
    domain: &Domain,
    problem: &Problem,
    opts: &GroundOptions,
) -> Result<Grounded, Diagnostic> {
    // Durative actions and timed initial literals become actions, processes and events.
    if super::durative::needs_compilation(domain, problem) {
        let (d, p) = super::durative::compile(domain, problem);
        return ground(&d, &p, opts);
    }
    let mut objects: Vec<(String, TypeRef)> = Vec::new();
    let mut object_index = HashMap::new();
    for o in domain.constants.iter().chain(&problem.objects) {
        if !object_index.contains_key(&o.name.text) {
            object_index.insert(o.name.text.clone(), objects.len() as u32);
            objects.push((o.name.text.clone(), o.ty.clone()));
        }
    }
    let mut fluent_predicates = HashSet::new();
    let mut fluent_functions: HashSet<String> =
        opts.keep_fluents.iter().map(|s| s.to_lowercase()).collect();
    for op in &domain.operators {
        collect_effect_targets(&op.effect, &mut fluent_predicates, &mut fluent_functions);
    }
    let mut g = Grounder {
        domain,
        types: TypeTable::new(domain),
        objects,
        object_index,
        by_type: HashMap::new(),
        predicates: domain
            .predicates
            .iter()
            .map(|p| (p.name.text.as_str(), p))
            .collect(),
        functions: domain
            .functions
            .iter()
            .map(|f| (f.name.text.as_str(), f))
            .collect(),
        fluent_predicates,
        fluent_functions,
        init_facts: HashSet::new(),
        init_values: HashMap::new(),
        cand_atoms: Vec::new(),
        cand_atom_index: HashMap::new(),
        cand_fluents: Vec::new(),
        cand_fluent_index: HashMap::new(),
        tol: opts.eq_tolerance,
        max_ops: opts.max_operators,
        ops_count: 0,
    };
    let empty: Binding = Vec::new();
    let mut init_atoms: Vec<usize> = Vec::new();
    let mut init_fluents: Vec<(usize, f64)> = Vec::new();
    for it in &problem.init {
        match it {
            InitItem::Fact(a) => {
                if !g.predicates.contains_key(a.name.text.as_str()) {
                    return gerr(
                        &a.name.span,
                        format!("undefined predicate `{}`", a.name.text),
                    );
                }
                let key = (a.name.text.clone(), g.resolve_args(a, &empty)?);
                if g.fluent_predicates.contains(&a.name.text) {
                    let i = g.atom_index(key.clone());
                    init_atoms.push(i);
                }
                g.init_facts.insert(key);
            }
            // Compiled away before grounding (`durative::compile`).
            InitItem::NegatedFact(..) => {}
            InitItem::Timed(_, a, _, _) => {
                return gerr(&a.span, "timed initial literal not compiled")
            }
            InitItem::Value(a, v, _) => {
                if !g.functions.contains_key(a.name.text.as_str()) {
                    return gerr(
                        &a.name.span,
                        format!("undefined function `{}`", a.name.text),
                    );
                }
                let key = (a.name.text.clone(), g.resolve_args(a, &empty)?);
                if g.fluent_functions.contains(&a.name.text) {
                    let i = g.fluent_index(key.clone());
                    init_fluents.push((i, *v));
                }
                g.init_values.insert(key, *v);
            }
        }
    }
    let mut pre_ops: Vec<PreOp> = Vec::new();
    for op in &g.domain.operators {
        g.ground_operator(op, &mut pre_ops)?;
    }
    let mut empty_b: Binding = Vec::new();
    let goal = g.formula(&problem.goal, &mut empty_b)?;

    // Relaxed reachability over atoms.
    let mut reached = vec![false; g.cand_atoms.len()];
    for &a in &init_atoms {
        reached[a] = true;
    }
    let needs: Vec<Vec<usize>> = pre_ops
        .iter()
        .map(|o| {
            let mut v = Vec::new();
            positive_atoms(&o.pre, &mut v);
            v
        })
        .collect();
    let mut live = vec![false; pre_ops.len()];
    loop {
        let mut changed = false;
        for (i, o) in pre_ops.iter().enumerate() {
            if live[i] || !needs[i].iter().all(|&a| reached[a]) {
                continue;
            }
            live[i] = true;
            changed = true;
            let mut adds = Vec::new();
            eff_adds(&o.eff, &mut adds);
            for a in adds {
                reached[a] = true;
            }
        }
        if !changed {
            break;
        }
    }

    // Assign compact ids: reached atoms; every candidate fluent.
    let names = |key: &(String, Vec<u32>), objs: &[(String, TypeRef)]| GroundName {
        symbol: key.0.clone(),
        args: key.1.iter().map(|&o| objs[o as usize].0.clone()).collect(),
    };
    let mut grounded = Grounded {
        atoms: Vec::new(),
        fluents: Vec::new(),
        actions: Vec::new(),
        processes: Vec::new(),
        events: Vec::new(),
        init: State {
            atoms: Vec::new(),
            fluents: Vec::new(),
        },
        goal: Condition::default(),
        exprs: Vec::new(),
        nodes: Vec::new(),
        kids: Vec::new(),
        eq_tolerance: opts.eq_tolerance,
        atom_index: HashMap::new(),
        fluent_index: HashMap::new(),
        action_index: HashMap::new(),
        static_fluents: BTreeMap::new(),
        static_facts: BTreeSet::new(),
    };
    let mut atom_ids = vec![None; g.cand_atoms.len()];
    for (i, key) in g.cand_atoms.iter().enumerate() {
        if reached[i] {
            let id = grounded.atoms.len() as AtomId;
            atom_ids[i] = Some(id);
            let n = names(key, &g.objects);
            grounded.atom_index.insert(n.clone(), id);
            grounded.atoms.push(n);
        }
    }
    let mut fluent_ids = vec![None; g.cand_fluents.len()];
    for (i, key) in g.cand_fluents.iter().enumerate() {
        let id = grounded.fluents.len() as FluentId;
        fluent_ids[i] = Some(id);
        let n = names(key, &g.objects);
        grounded.fluent_index.insert(n.clone(), id);
        grounded.fluents.push(n);
    }
    for (key, v) in &g.init_values {
        if !g.fluent_functions.contains(&key.0) {
            grounded.static_fluents.insert(names(key, &g.objects), *v);
        }
    }
    for key in &g.init_facts {
        if !g.fluent_predicates.contains(&key.0) {
            grounded.static_facts.insert(names(key, &g.objects));
        }
    }
    grounded.init.atoms = vec![0; grounded.atoms.len().div_ceil(64)];
    grounded.init.fluents = vec![f64::NAN; grounded.fluents.len()];
    for &a in &init_atoms {
        if let Some(id) = atom_ids[a] {
            grounded.init.set_atom(id, true);
        }
    }
    for &(f, v) in &init_fluents {
        if let Some(id) = fluent_ids[f] {
            grounded.init.fluents[id as usize] = v;
        }
    }
    let objects = g.objects.clone();
    let mut c = Compiler {
        g: &mut grounded,
        atom_ids,
        fluent_ids,
    };
    let mut compiled: Vec<GroundOperator> = Vec::new();
    for (i, o) in pre_ops.iter().enumerate() {
        if !live[i] {
            continue;
        }
        let pre = prune(&o.pre, &reached);
        if pre == GF::False {
            continue;
        }
        let precondition = c.condition(&pre);
        let effect = c.simple(&o.eff);
        let mut conditional = Vec::new();
        for (cond, e) in &o.eff.conditional {
            let cond = prune(cond, &reached);
            if cond == GF::False {
                continue;
            }
            conditional.push(ConditionalEffect {
                condition: c.condition(&cond),
                effect: c.simple(e),
            });
        }
        let conflict = find_conflict(&effect);
        compiled.push(GroundOperator {
            kind: o.kind,
            name: o.name.clone(),
            args: o
                .args
                .iter()
                .map(|&x| objects[x as usize].0.clone())
                .collect(),
            precondition,
            effect,
            conditional,
            conflict,
        });
    }
    let goal = prune(&goal, &reached);
    let goal = c.condition(&goal);
    grounded.goal = goal;
    for op in compiled {
        match op.kind {
            OperatorKind::Action => {
                let key = GroundName {
                    symbol: op.name.clone(),
                    args: op.args.clone(),
                };
                grounded.action_index.insert(key, grounded.actions.len());
                grounded.actions.push(op);
            }
            OperatorKind::Process => grounded.processes.push(op),
            OperatorKind::Event => grounded.events.push(op),
        }
    }
    Ok(grounded)
}
