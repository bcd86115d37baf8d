//! A compiled form of the grounded model's successor functions, for speed.
//!
//! Owns: straight-line numeric programs per operator (every distinct sub-expression of an
//! operator's conditions and effects computed once, into a register; constant
//! sub-expressions folded), and the happening functions [`Engine::action_holds`],
//! [`Engine::apply_action`], [`Engine::step_processes`] and [`Engine::fire_events`].
//!
//! Invariant: each function returns bit-for-bit the state that the `Grounded` function of
//! the same name returns (`crate::pddl::ground`), which is what the validator executes.
//! That holds because every value is the same IEEE operation on the same operands (common
//! sub-expressions and folded constants are pure), and effects are applied in the library's
//! order: conditional deletes, then the unconditional deletes, adds and numeric updates in
//! list order, then conditional adds and numeric updates; processes add their
//! increases/decreases in process order from one pre-state, then their other effects;
//! events fire in id order, rounds until a round changes nothing. [`cross_check`] tests the
//! invariant on a model by running both side by side.
//!
//! [`Engine::fire_events_after`] is the cascade for a state one happening away from an
//! event fixed point: it checks only the events that happening can wake (see [`Wakes`] for
//! why the others provably change nothing) and returns the same state as a full cascade.
//!
//! [`Engine::applicable`] lists the applicable actions of a state, remembering every
//! action's numeric part by the bits of what it reads and computing it only for inputs it
//! has not seen (see [`Applicability`] for why that is exact); it lists what [`Engine::action_holds`]
//! accepts, which `cross_check` tests too. Each operator owns the register files of its
//! programs, so that the constants are written once, not on every run.

use crate::pddl::ast::{AssignOp, CmpOp};
use crate::pddl::ground::{
    apply_op, cmp_values, pow, CondNode, Condition, ExprId, ExprNode, GroundOperator, Grounded,
    NodeId, SimpleEffect, State,
};
use std::collections::HashMap;

/// One instruction; its result is the register with the instruction's index.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Instr {
    Const(f64),
    Fluent(u32),
    Delta,
    Add(u32, u32),
    Sub(u32, u32),
    Mul(u32, u32),
    Div(u32, u32),
    Neg(u32),
    Pow(u32, u32),
}

/// Hash-consing key of an instruction (constants by bit pattern).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Key {
    Const(u64),
    Fluent(u32),
    Delta,
    Bin(u8, u32, u32),
    Neg(u32),
}

/// A straight-line program. After [`Prog::layout`], its instructions are the constants,
/// then the fluent loads, then the arithmetic (any topological order is valid, since
/// constants and loads depend on nothing), so that [`Prog::run`] fills the first two parts
/// with a copy and a gather instead of dispatching on every instruction.
#[derive(Debug, Clone, Default)]
pub(super) struct Prog {
    pub(super) instrs: Vec<Instr>,
    /// Values of the leading `Const` instructions.
    consts: Vec<f64>,
    /// Fluents of the `Fluent` instructions that follow them.
    loads: Vec<u32>,
}

impl Prog {
    #[inline]
    fn run(&self, s: &State, dt: f64, regs: &mut Vec<f64>) {
        regs.clear();
        regs.extend_from_slice(&self.consts);
        regs.extend(self.loads.iter().map(|&f| s.fluent(f)));
        let rest = self
            .instrs
            .get(self.consts.len() + self.loads.len()..)
            .unwrap_or(&[]);
        for ins in rest {
            // Operand registers are always earlier instructions (construction invariant),
            // so indexing cannot fail.
            let v = match *ins {
                Instr::Const(c) => c,
                Instr::Fluent(f) => s.fluent(f),
                Instr::Delta => dt,
                Instr::Add(a, b) => regs[a as usize] + regs[b as usize],
                Instr::Sub(a, b) => regs[a as usize] - regs[b as usize],
                Instr::Mul(a, b) => regs[a as usize] * regs[b as usize],
                Instr::Div(a, b) => regs[a as usize] / regs[b as usize],
                Instr::Neg(a) => -regs[a as usize],
                Instr::Pow(a, b) => pow(regs[a as usize], regs[b as usize]),
            };
            regs.push(v);
        }
    }

    /// Like [`Prog::run`] into a register file that only this program uses (so its
    /// constants, written when the file is created, are still there): a run writes only the
    /// loads and the arithmetic.
    #[inline]
    fn run_own(&self, s: &State, dt: f64, regs: &mut Vec<f64>) {
        let n = self.instrs.len();
        let fixed = self.consts.len() + self.loads.len();
        if regs.len() != n {
            regs.clear();
            regs.extend_from_slice(&self.consts);
            regs.resize(n, 0.0);
        }
        if let Some(slots) = regs.get_mut(self.consts.len()..fixed) {
            for (r, &f) in slots.iter_mut().zip(&self.loads) {
                *r = s.fluent(f);
            }
        }
        for (i, ins) in self.instrs.iter().enumerate().skip(fixed) {
            // Operand registers are always earlier instructions (construction invariant)
            // and `regs` has one register per instruction, so indexing cannot fail.
            regs[i] = match *ins {
                Instr::Const(c) => c,
                Instr::Fluent(f) => s.fluent(f),
                Instr::Delta => dt,
                Instr::Add(a, b) => regs[a as usize] + regs[b as usize],
                Instr::Sub(a, b) => regs[a as usize] - regs[b as usize],
                Instr::Mul(a, b) => regs[a as usize] * regs[b as usize],
                Instr::Div(a, b) => regs[a as usize] / regs[b as usize],
                Instr::Neg(a) => -regs[a as usize],
                Instr::Pow(a, b) => pow(regs[a as usize], regs[b as usize]),
            };
        }
    }

    /// Reorder into constants, loads, arithmetic (keeping the arithmetic's order) and
    /// return the map from old to new register numbers.
    fn layout(&mut self) -> Vec<u32> {
        let n = self.instrs.len();
        let class = |i: &Instr| match i {
            Instr::Const(_) => 0,
            Instr::Fluent(_) => 1,
            _ => 2,
        };
        let mut order: Vec<usize> = (0..n).collect();
        // Stable, so each class keeps its order and the arithmetic stays topological.
        order.sort_by_key(|&i| self.instrs.get(i).map_or(2, class));
        let mut map = vec![0u32; n];
        for (new, &old) in order.iter().enumerate() {
            if let Some(m) = map.get_mut(old) {
                *m = new as u32;
            }
        }
        let m = |r: u32| map.get(r as usize).copied().unwrap_or(r);
        let instrs: Vec<Instr> = order
            .iter()
            .filter_map(|&i| self.instrs.get(i).copied())
            .map(|ins| match ins {
                Instr::Add(a, b) => Instr::Add(m(a), m(b)),
                Instr::Sub(a, b) => Instr::Sub(m(a), m(b)),
                Instr::Mul(a, b) => Instr::Mul(m(a), m(b)),
                Instr::Div(a, b) => Instr::Div(m(a), m(b)),
                Instr::Neg(a) => Instr::Neg(m(a)),
                Instr::Pow(a, b) => Instr::Pow(m(a), m(b)),
                other => other,
            })
            .collect();
        self.consts = instrs
            .iter()
            .map_while(|i| match i {
                Instr::Const(c) => Some(*c),
                _ => None,
            })
            .collect();
        self.loads = instrs
            .iter()
            .skip(self.consts.len())
            .map_while(|i| match i {
                Instr::Fluent(f) => Some(*f),
                _ => None,
            })
            .collect();
        self.instrs = instrs;
        map
    }
}

fn remap_cond(c: &mut CCond, map: &[u32]) {
    let m = |r: u32| map.get(r as usize).copied().unwrap_or(r);
    for (_, l, r) in &mut c.cmps {
        *l = m(*l);
        *r = m(*r);
    }
}

fn remap_effect(e: &mut CEff, map: &[u32]) {
    for (_, _, r) in &mut e.numeric {
        *r = map.get(*r as usize).copied().unwrap_or(*r);
    }
}

struct Builder<'g> {
    g: &'g Grounded,
    prog: Prog,
    memo: HashMap<Key, u32>,
    by_expr: HashMap<ExprId, u32>,
}

impl<'g> Builder<'g> {
    fn new(g: &'g Grounded) -> Builder<'g> {
        Builder {
            g,
            prog: Prog::default(),
            memo: HashMap::new(),
            by_expr: HashMap::new(),
        }
    }

    fn push(&mut self, key: Key, ins: Instr) -> u32 {
        if let Some(&r) = self.memo.get(&key) {
            return r;
        }
        let r = self.prog.instrs.len() as u32;
        self.prog.instrs.push(ins);
        self.memo.insert(key, r);
        r
    }

    fn konst(&self, r: u32) -> Option<f64> {
        match self.prog.instrs.get(r as usize) {
            Some(Instr::Const(c)) => Some(*c),
            _ => None,
        }
    }

    fn expr(&mut self, e: ExprId) -> u32 {
        if let Some(&r) = self.by_expr.get(&e) {
            return r;
        }
        let r = match self.g.exprs.get(e as usize).copied() {
            Some(ExprNode::Const(c)) => self.push(Key::Const(c.to_bits()), Instr::Const(c)),
            None => self.push(Key::Const(f64::NAN.to_bits()), Instr::Const(f64::NAN)),
            Some(ExprNode::Fluent(f)) => self.push(Key::Fluent(f), Instr::Fluent(f)),
            Some(ExprNode::Delta) => self.push(Key::Delta, Instr::Delta),
            Some(ExprNode::Neg(a)) => {
                let a = self.expr(a);
                match self.konst(a) {
                    Some(c) => {
                        let v = -c;
                        self.push(Key::Const(v.to_bits()), Instr::Const(v))
                    }
                    None => self.push(Key::Neg(a), Instr::Neg(a)),
                }
            }
            Some(
                node @ (ExprNode::Add(a, b)
                | ExprNode::Sub(a, b)
                | ExprNode::Mul(a, b)
                | ExprNode::Div(a, b)
                | ExprNode::Pow(a, b)),
            ) => {
                let a = self.expr(a);
                let b = self.expr(b);
                let (tag, ins, f): (u8, Instr, fn(f64, f64) -> f64) = match node {
                    ExprNode::Add(..) => (0, Instr::Add(a, b), |x, y| x + y),
                    ExprNode::Sub(..) => (1, Instr::Sub(a, b), |x, y| x - y),
                    ExprNode::Mul(..) => (2, Instr::Mul(a, b), |x, y| x * y),
                    ExprNode::Div(..) => (3, Instr::Div(a, b), |x, y| x / y),
                    _ => (4, Instr::Pow(a, b), pow),
                };
                match (self.konst(a), self.konst(b)) {
                    (Some(x), Some(y)) => {
                        let v = f(x, y);
                        self.push(Key::Const(v.to_bits()), Instr::Const(v))
                    }
                    _ => self.push(Key::Bin(tag, a, b), ins),
                }
            }
        };
        self.by_expr.insert(e, r);
        r
    }

    fn cond(&mut self, c: &Condition) -> CCond {
        let mut masks: Vec<(u32, u64, u64)> = Vec::new();
        for (&a, positive) in c
            .pos
            .iter()
            .map(|a| (a, true))
            .chain(c.neg.iter().map(|a| (a, false)))
        {
            let (w, bit) = (a / 64, 1u64 << (a % 64));
            let i = match masks.iter().position(|m| m.0 == w) {
                Some(i) => i,
                None => {
                    masks.push((w, 0, 0));
                    masks.len() - 1
                }
            };
            if let Some(m) = masks.get_mut(i) {
                if positive {
                    m.1 |= bit;
                } else {
                    m.2 |= bit;
                }
            }
        }
        masks.sort_unstable_by_key(|m| m.0);
        CCond {
            masks,
            pos: c.pos.clone(),
            neg: c.neg.clone(),
            cmps: {
                // Expanded quantifiers often repeat a comparison over equal registers (the
                // military move's four inactive zones): a conjunction needs each once.
                // (The linear search is skipped on huge conditions to stay linear.)
                let mut cmps: Vec<(CmpOp, u32, u32)> = Vec::new();
                for n in &c.numeric {
                    let cmp = (n.op, self.expr(n.lhs), self.expr(n.rhs));
                    if c.numeric.len() > 64 || !cmps.contains(&cmp) {
                        cmps.push(cmp);
                    }
                }
                cmps
            },
            complex: c.complex.clone(),
        }
    }

    fn effect(&mut self, e: &SimpleEffect) -> CEff {
        CEff {
            add: e.add.clone(),
            del: e.del.clone(),
            numeric: e
                .numeric
                .iter()
                .map(|n| (n.fluent, n.op, self.expr(n.value)))
                .collect(),
        }
    }
}

/// A compiled condition: atoms, comparisons on registers of a program, complex parts.
#[derive(Debug, Clone)]
pub(super) struct CCond {
    /// The atom literals per state word: (word, bits that must be set, bits that must be
    /// clear), so that a literal check is a mask test per word rather than per atom.
    masks: Vec<(u32, u64, u64)>,
    pub(super) pos: Vec<u32>,
    pub(super) neg: Vec<u32>,
    pub(super) cmps: Vec<(CmpOp, u32, u32)>,
    pub(super) complex: Vec<NodeId>,
}

/// A compiled effect: numeric updates take their value from a register.
#[derive(Debug, Clone)]
pub(super) struct CEff {
    pub(super) add: Vec<u32>,
    pub(super) del: Vec<u32>,
    pub(super) numeric: Vec<(u32, AssignOp, u32)>,
}

/// A compiled action, process or event.
#[derive(Debug, Clone)]
pub(super) struct COp {
    pub(super) pre: CCond,
    pub(super) pre_prog: Prog,
    conflict: bool,
    /// Values of the effects and the conditional effects' conditions.
    pub(super) eff_prog: Prog,
    pub(super) effect: CEff,
    pub(super) conditional: Vec<(CCond, CEff)>,
    /// Whether the (process) effect has parts other than increases/decreases.
    has_other: bool,
    /// Register files of `pre_prog` and `eff_prog` for [`Prog::run_own`] (the engine's
    /// alone; the relaxation heuristics use their own).
    pre_regs: Vec<f64>,
    eff_regs: Vec<f64>,
}

/// Actions, then processes, then events, compiled (for the relaxation heuristics).
pub(super) fn compile_all(g: &Grounded) -> Vec<COp> {
    g.actions
        .iter()
        .chain(&g.processes)
        .chain(&g.events)
        .map(|o| compile_op(g, o))
        .collect()
}

fn compile_op(g: &Grounded, op: &GroundOperator) -> COp {
    let mut b = Builder::new(g);
    let mut pre = b.cond(&op.precondition);
    let mut pre_prog = std::mem::take(&mut b.prog);
    remap_cond(&mut pre, &pre_prog.layout());
    let mut b = Builder::new(g);
    let mut effect = b.effect(&op.effect);
    let mut conditional: Vec<(CCond, CEff)> = op
        .conditional
        .iter()
        .map(|c| (b.cond(&c.condition), b.effect(&c.effect)))
        .collect();
    let map = b.prog.layout();
    remap_effect(&mut effect, &map);
    for (c, e) in &mut conditional {
        remap_cond(c, &map);
        remap_effect(e, &map);
    }
    let has_other = !op.effect.add.is_empty()
        || !op.effect.del.is_empty()
        || op
            .effect
            .numeric
            .iter()
            .any(|n| !matches!(n.op, AssignOp::Increase | AssignOp::Decrease));
    let own_regs = |p: &Prog| {
        let mut r = p.consts.clone();
        r.resize(p.instrs.len(), 0.0);
        r
    };
    COp {
        pre_regs: own_regs(&pre_prog),
        eff_regs: own_regs(&b.prog),
        pre,
        pre_prog,
        conflict: op.conflict.is_some(),
        eff_prog: b.prog,
        effect,
        conditional,
        has_other,
    }
}

/// `out = src` without reallocating (`State`'s derived `clone_from` allocates a fresh
/// copy every time, which was a tenth of the expansion time on small states).
#[inline]
pub(super) fn copy_state(out: &mut State, src: &State) {
    if out.atoms.len() == src.atoms.len() && out.fluents.len() == src.fluents.len() {
        out.atoms.copy_from_slice(&src.atoms);
        out.fluents.copy_from_slice(&src.fluents);
    } else {
        out.clone_from(src);
    }
}

/// Atoms and fluents an operator reads (conditions, effect values) or writes (effects).
#[derive(Debug, Default)]
struct Footprint {
    reads_atoms: Vec<u32>,
    reads_fluents: Vec<u32>,
    writes_atoms: Vec<u32>,
    writes_fluents: Vec<u32>,
}

fn prog_fluents(p: &Prog, out: &mut Vec<u32>) {
    out.extend(p.instrs.iter().filter_map(|i| match i {
        Instr::Fluent(f) => Some(*f),
        _ => None,
    }));
}

fn expr_fluents(g: &Grounded, e: ExprId, out: &mut Vec<u32>) {
    // Iterative, so that a deep expression cannot overflow the stack.
    let mut stack = vec![e];
    while let Some(e) = stack.pop() {
        match g.exprs.get(e as usize) {
            Some(ExprNode::Fluent(f)) => out.push(*f),
            Some(ExprNode::Add(a, b) | ExprNode::Sub(a, b))
            | Some(ExprNode::Mul(a, b) | ExprNode::Div(a, b) | ExprNode::Pow(a, b)) => {
                stack.push(*a);
                stack.push(*b);
            }
            Some(ExprNode::Neg(a)) => stack.push(*a),
            _ => {}
        }
    }
}

fn node_reads(g: &Grounded, n: NodeId, fp: &mut Footprint) {
    let mut stack = vec![n];
    while let Some(n) = stack.pop() {
        match g.nodes.get(n as usize) {
            Some(CondNode::Atom(a) | CondNode::NotAtom(a)) => fp.reads_atoms.push(*a),
            Some(CondNode::And(start, len) | CondNode::Or(start, len)) => {
                let (a, b) = (*start as usize, *start as usize + *len as usize);
                stack.extend(g.kids.get(a..b).unwrap_or(&[]));
            }
            Some(CondNode::Not(k)) => stack.push(*k),
            Some(CondNode::Cmp(c)) => {
                expr_fluents(g, c.lhs, &mut fp.reads_fluents);
                expr_fluents(g, c.rhs, &mut fp.reads_fluents);
            }
            _ => {}
        }
    }
}

fn cond_reads(g: &Grounded, c: &CCond, fp: &mut Footprint) {
    fp.reads_atoms.extend(&c.pos);
    fp.reads_atoms.extend(&c.neg);
    for &n in &c.complex {
        node_reads(g, n, fp);
    }
}

fn effect_writes(e: &CEff, fp: &mut Footprint) {
    fp.writes_atoms.extend(&e.add);
    fp.writes_atoms.extend(&e.del);
    fp.writes_fluents
        .extend(e.numeric.iter().map(|&(f, _, _)| f));
}

fn footprint(g: &Grounded, op: &COp) -> Footprint {
    let mut fp = Footprint::default();
    cond_reads(g, &op.pre, &mut fp);
    prog_fluents(&op.pre_prog, &mut fp.reads_fluents);
    prog_fluents(&op.eff_prog, &mut fp.reads_fluents);
    effect_writes(&op.effect, &mut fp);
    for (c, e) in &op.conditional {
        cond_reads(g, c, &mut fp);
        effect_writes(e, &mut fp);
    }
    for v in [
        &mut fp.reads_atoms,
        &mut fp.reads_fluents,
        &mut fp.writes_atoms,
        &mut fp.writes_fluents,
    ] {
        v.sort_unstable();
        v.dedup();
    }
    fp
}

/// Which events a happening can wake: those whose footprint (everything they read or
/// write) meets what the happening writes.
///
/// Why this is exact: every state the search expands is an event fixed point (the cascade
/// that produced it ended with a round that changed nothing), so in it every event either
/// does not hold or changes nothing when applied. An event whose footprint has the same
/// values as in that fixed point still holds or not alike, and writes the same values over
/// the same (unchanged) locations, so it still changes nothing: skipping it is
/// indistinguishable from checking it. Only events whose footprint a happening since the
/// fixed point has written can behave differently.
struct Wakes {
    /// Per action, the events it wakes (sorted).
    actions: Vec<Vec<u32>>,
    /// Per event, the events it wakes when it fires (sorted).
    events: Vec<Vec<u32>>,
    /// The events a time step (any process) wakes (sorted).
    wait: Vec<u32>,
}

impl Wakes {
    fn new(g: &Grounded, actions: &[COp], processes: &[COp], events: &[COp]) -> Wakes {
        let mut by_atom: Vec<Vec<u32>> = vec![Vec::new(); g.atoms.len()];
        let mut by_fluent: Vec<Vec<u32>> = vec![Vec::new(); g.init.fluents.len()];
        let event_fps: Vec<Footprint> = events.iter().map(|e| footprint(g, e)).collect();
        for (i, fp) in event_fps.iter().enumerate() {
            for &a in fp.reads_atoms.iter().chain(&fp.writes_atoms) {
                if let Some(v) = by_atom.get_mut(a as usize) {
                    v.push(i as u32);
                }
            }
            for &f in fp.reads_fluents.iter().chain(&fp.writes_fluents) {
                if let Some(v) = by_fluent.get_mut(f as usize) {
                    v.push(i as u32);
                }
            }
        }
        let woken = |fp: &Footprint| -> Vec<u32> {
            let mut out: Vec<u32> = fp
                .writes_atoms
                .iter()
                .filter_map(|&a| by_atom.get(a as usize))
                .chain(
                    fp.writes_fluents
                        .iter()
                        .filter_map(|&f| by_fluent.get(f as usize)),
                )
                .flatten()
                .copied()
                .collect();
            out.sort_unstable();
            out.dedup();
            out
        };
        let mut wait_fp = Footprint::default();
        for p in processes {
            let fp = footprint(g, p);
            wait_fp.writes_atoms.extend(fp.writes_atoms);
            wait_fp.writes_fluents.extend(fp.writes_fluents);
        }
        Wakes {
            actions: actions.iter().map(|a| woken(&footprint(g, a))).collect(),
            events: event_fps.iter().map(&woken).collect(),
            wait: woken(&wait_fp),
        }
    }
}

/// Whether bit `i` is set in the bit set `set` (bit `i % 64` of word `i / 64`).
#[inline]
pub fn has_bit(set: &[u64], i: usize) -> bool {
    set.get(i / 64).is_some_and(|w| w & (1 << (i % 64)) != 0)
}

/// Set bit `i` of the bit set `set` (no effect beyond its words).
#[inline]
pub fn set_bit(set: &mut [u64], i: usize) {
    if let Some(w) = set.get_mut(i / 64) {
        *w |= 1 << (i % 64);
    }
}

/// Which actions commute when their happenings are *quiet* (their cascades fire nothing):
/// `a` and `b` are *independent* when neither writes anything the other, or an event the
/// other can wake ([`Wakes`]), reads or writes.
///
/// Why a quiet `a` and a quiet `b` commute: let `X` be an event fixed point and `a` quiet
/// in `X` (so `X·a` differs from `X` only where `a` writes). `b` reads nothing `a` writes,
/// so it is applicable in `X·a` if and only if in `X`, with the same effect values; the
/// events `b` wakes see nothing `a` wrote, so if `b`'s cascade is quiet in `X·a` it is
/// quiet in `X` too. Symmetrically `a` is applicable in `X·b`, with the same effects and a
/// quiet cascade. The two write disjoint places, so `X·a·b` and `X·b·a` are, bit for bit,
/// the same state.
///
/// Built only for models with at most [`COMMUTE_MAX_ACTIONS`] actions, when the work of
/// building it stays below [`COMMUTE_MAX_WORK`] and when some pair is independent;
/// otherwise no pair counts as independent.
pub(super) struct Commute {
    /// Row `a` (`words` words): bit `b` set when `a` and `b` (≠ `a`) are independent.
    bits: Vec<u64>,
    words: usize,
}

/// Largest model (in actions) for which [`Commute`] is built: its table has `n²` bits.
const COMMUTE_MAX_ACTIONS: usize = 4096;
/// Most list entries [`Commute::new`] may visit.
const COMMUTE_MAX_WORK: usize = 1 << 26;

impl Commute {
    fn new(g: &Grounded, actions: &[COp], events: &[COp], wakes: &Wakes) -> Option<Commute> {
        let n = actions.len();
        if n > COMMUTE_MAX_ACTIONS {
            return None;
        }
        let atoms = g.atoms.len() as u32;
        let places = atoms as usize + g.init.fluents.len();
        let event_fps: Vec<Footprint> = events.iter().map(|e| footprint(g, e)).collect();
        let mut work = 0usize;
        // Per action, the places it and the events it wakes touch (read or write), and the
        // places it writes.
        let mut touches: Vec<Vec<u32>> = Vec::with_capacity(n);
        let mut writes: Vec<Vec<u32>> = Vec::with_capacity(n);
        for (i, a) in actions.iter().enumerate() {
            let own = footprint(g, a);
            let woken = wakes.actions.get(i).map_or(&[][..], Vec::as_slice);
            work += woken.len();
            let reach = woken.iter().filter_map(|&e| event_fps.get(e as usize));
            let mut w: Vec<u32> = own.writes_atoms.clone();
            w.extend(own.writes_fluents.iter().map(|&f| atoms + f));
            let mut t = Vec::new();
            for fp in std::iter::once(&own).chain(reach) {
                t.extend(fp.reads_atoms.iter().chain(&fp.writes_atoms).copied());
                t.extend(
                    fp.reads_fluents
                        .iter()
                        .chain(&fp.writes_fluents)
                        .map(|&f| atoms + f),
                );
            }
            for v in [&mut t, &mut w] {
                v.sort_unstable();
                v.dedup();
                work += v.len();
            }
            if work > COMMUTE_MAX_WORK {
                return None;
            }
            touches.push(t);
            writes.push(w);
        }
        let mut touched_by: Vec<Vec<u32>> = vec![Vec::new(); places];
        let mut written_by: Vec<Vec<u32>> = vec![Vec::new(); places];
        for (a, (t, w)) in touches.iter().zip(&writes).enumerate() {
            for &x in t {
                touched_by.get_mut(x as usize)?.push(a as u32);
            }
            for &x in w {
                written_by.get_mut(x as usize)?.push(a as u32);
            }
        }
        let words = n.div_ceil(64);
        let mut bits = vec![0u64; n * words];
        let mut dep = vec![0u64; words];
        for (a, (t, w)) in touches.iter().zip(&writes).enumerate() {
            dep.fill(0);
            let lists = w
                .iter()
                .filter_map(|&x| touched_by.get(x as usize))
                .chain(t.iter().filter_map(|&x| written_by.get(x as usize)));
            for list in lists {
                work += list.len();
                for &b in list {
                    set_bit(&mut dep, b as usize);
                }
            }
            if work > COMMUTE_MAX_WORK {
                return None;
            }
            let row = bits.get_mut(a * words..(a + 1) * words)?;
            for (r, d) in row.iter_mut().zip(&dep) {
                *r = !d;
            }
            // Only actions `0..n` (the last word's high bits stay clear), `a` not with itself.
            if let Some(last) = row.last_mut() {
                if n % 64 != 0 {
                    *last &= (1u64 << (n % 64)) - 1;
                }
            }
            if let Some(r) = row.get_mut(a / 64) {
                *r &= !(1u64 << (a % 64));
            }
        }
        // Without a single independent pair there is nothing to prune.
        bits.iter()
            .any(|&w| w != 0)
            .then_some(Commute { bits, words })
    }

    /// The actions independent of `a` (a bit set).
    #[inline]
    fn row(&self, a: usize) -> Option<&[u64]> {
        self.bits.get(a * self.words..(a + 1) * self.words)
    }
}

/// Remembered applicability: the value of every action's *numeric part* (its comparisons
/// and complex sub-conditions) is kept in a cache keyed by the bits of what it reads, so
/// that it is computed once per distinct input rather than once per state (the atom
/// literals are tested every time: one mask test per word).
///
/// Actions whose numeric parts read the same atoms and fluents (their *footprint*) form a
/// group (at most 64 actions, one bit each); a group's cache is a direct-mapped table of
/// [`CACHE_ENTRIES`] entries, each a key (the footprint's fluent bit patterns, then its
/// atoms packed 64 to a word), a mask of the members whose value is known for that key and
/// a mask of their values. A state looks its key up once per group (when the first member
/// passes its atom test); a different key in the entry is replaced, forgetting what was
/// known.
///
/// Why this is exact: a numeric part is a pure function of its footprint, so its value
/// for a key is its value in every state with that key (bit for bit, which is stricter
/// than value equality). A cache hit returns what computing would, and what is cached
/// (and evicted) changes only how often it is computed.
///
/// In the military domain an aircraft's 8 moves read its position and fuel, its 12 strikes
/// its position and missiles: BFS meets the same few hundred keys again and again.
struct Applicability {
    /// Per action: its group and its bit in the group's masks (`u32::MAX` if the action has
    /// no numeric part).
    member: Vec<(u32, u64)>,
    groups: Vec<Group>,
    /// Counts the states asked about; a group whose `at` equals it has found its entry.
    stamp: u64,
}

/// Entries of a group's cache (a power of two).
const CACHE_ENTRIES: usize = 1024;

/// The cache of one group of actions with the same footprint ([`Applicability`]).
struct Group {
    fluents: Vec<u32>,
    atoms: Vec<u32>,
    /// Key words per entry.
    width: usize,
    keys: Vec<u64>,
    known: Vec<u64>,
    value: Vec<u64>,
    /// The state (stamp) whose entry `entry` is, and the key being looked up.
    at: u64,
    entry: usize,
    key: Vec<u64>,
}

impl Group {
    fn new(fluents: Vec<u32>, atoms: Vec<u32>) -> Group {
        let width = fluents.len() + atoms.len().div_ceil(64);
        Group {
            fluents,
            atoms,
            width,
            keys: Vec::new(),
            known: Vec::new(),
            value: Vec::new(),
            at: 0,
            entry: 0,
            key: vec![0; width],
        }
    }

    /// Find (or claim) the entry for `s`'s key. The table is made on first use (most
    /// searches of the agent are short and touch few groups).
    fn find(&mut self, s: &State, stamp: u64) {
        if self.known.is_empty() {
            self.keys = vec![0; self.width * CACHE_ENTRIES];
            self.known = vec![0; CACHE_ENTRIES];
            self.value = vec![0; CACHE_ENTRIES];
        }
        self.key.fill(0);
        let nf = self.fluents.len();
        for (k, &f) in self.key.iter_mut().zip(&self.fluents) {
            *k = s.fluent(f).to_bits();
        }
        for (j, &a) in self.atoms.iter().enumerate() {
            if s.atom(a) {
                if let Some(k) = self.key.get_mut(nf..) {
                    set_bit(k, j);
                }
            }
        }
        let mut h = 0x243f_6a88_85a3_08d3u64;
        for &k in &self.key {
            h = (h ^ k).wrapping_mul(0x9e37_79b9_7f4a_7c15);
            h ^= h >> 29;
        }
        let e = (h as usize) & (CACHE_ENTRIES - 1);
        let range = e * self.width..(e + 1) * self.width;
        if let Some(stored) = self.keys.get_mut(range) {
            if stored != self.key.as_slice() {
                stored.copy_from_slice(&self.key);
                if let Some(k) = self.known.get_mut(e) {
                    *k = 0;
                }
            }
        }
        self.at = stamp;
        self.entry = e;
    }
}

impl Applicability {
    fn new(g: &Grounded, actions: &[COp]) -> Applicability {
        // Footprint → members, in a deterministic order.
        let mut by_footprint: std::collections::BTreeMap<(Vec<u32>, Vec<u32>), Vec<u32>> =
            std::collections::BTreeMap::new();
        for (i, op) in actions.iter().enumerate() {
            if op.pre.cmps.is_empty() && op.pre.complex.is_empty() {
                continue;
            }
            let mut fp = Footprint::default();
            prog_fluents(&op.pre_prog, &mut fp.reads_fluents);
            for &n in &op.pre.complex {
                node_reads(g, n, &mut fp);
            }
            for v in [&mut fp.reads_atoms, &mut fp.reads_fluents] {
                v.sort_unstable();
                v.dedup();
            }
            by_footprint
                .entry((fp.reads_fluents, fp.reads_atoms))
                .or_default()
                .push(i as u32);
        }
        let mut member = vec![(u32::MAX, 0u64); actions.len()];
        let mut groups = Vec::new();
        for ((fluents, atoms), list) in by_footprint {
            for chunk in list.chunks(64) {
                let gi = groups.len() as u32;
                for (bit, &i) in chunk.iter().enumerate() {
                    if let Some(m) = member.get_mut(i as usize) {
                        *m = (gi, 1u64 << bit);
                    }
                }
                groups.push(Group::new(fluents.clone(), atoms.clone()));
            }
        }
        Applicability {
            member,
            groups,
            stamp: 0,
        }
    }

    /// What is known of action `i`'s numeric part in `s` (`stamp` names `s`): `Some(value)`
    /// or `None` (then [`Applicability::learn`] it).
    #[inline]
    fn lookup(&mut self, i: usize, s: &State) -> Option<bool> {
        let &(gi, bit) = self.member.get(i)?;
        let group = self.groups.get_mut(gi as usize)?;
        if group.at != self.stamp {
            group.find(s, self.stamp);
        }
        let e = group.entry;
        let known = group.known.get(e).copied().unwrap_or(0);
        if known & bit == 0 {
            return None;
        }
        Some(group.value.get(e).copied().unwrap_or(0) & bit != 0)
    }

    /// Record the value of action `i`'s numeric part for the key just looked up.
    #[inline]
    fn learn(&mut self, i: usize, ok: bool) {
        let Some(&(gi, bit)) = self.member.get(i) else {
            return;
        };
        if let Some(group) = self.groups.get_mut(gi as usize) {
            let e = group.entry;
            if let (Some(k), Some(v)) = (group.known.get_mut(e), group.value.get_mut(e)) {
                *k |= bit;
                *v = if ok { *v | bit } else { *v & !bit };
            }
        }
    }
}

/// An action's precondition, flattened for the applicability loop: its atom literals when
/// they lie in one state word (`word`, bits that must be set, bits that must be clear;
/// `word == u32::MAX` if they span several words, tested through the full condition), and
/// whether it has a numeric part.
#[derive(Debug, Clone, Copy)]
struct Guard {
    word: u32,
    pos: u64,
    neg: u64,
    numeric: bool,
}

impl Guard {
    fn new(op: &COp) -> Guard {
        let numeric = !(op.pre.cmps.is_empty() && op.pre.complex.is_empty());
        match op.pre.masks.as_slice() {
            [] => Guard {
                word: 0,
                pos: 0,
                neg: 0,
                numeric,
            },
            [(w, pos, neg)] if *w != u32::MAX => Guard {
                word: *w,
                pos: *pos,
                neg: *neg,
                numeric,
            },
            _ => Guard {
                word: u32::MAX,
                pos: 0,
                neg: 0,
                numeric,
            },
        }
    }

    /// Whether the atom literals hold in `s` (`op` is the guarded action).
    #[inline]
    fn atoms_hold(&self, op: &COp, s: &State) -> bool {
        if self.word == u32::MAX {
            return Engine::atoms_hold(&op.pre, s);
        }
        match s.atoms.get(self.word as usize) {
            Some(&x) => x & self.pos == self.pos && x & self.neg == 0,
            // An atom beyond the state's words is false, as in `State::atom`.
            None => self.pos == 0,
        }
    }
}

/// What produced a state handed to [`Engine::fire_events_after`] from an event fixed point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cause {
    /// Action `i` was applied.
    Action(usize),
    /// A time step passed ([`Engine::step_processes`]).
    Wait,
}

/// Why a happening failed (the details are in the library's error; the search only needs
/// to discard the successor).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Failed {
    /// Conflicting numeric effects.
    Conflict,
    /// The cascade did not settle.
    CascadeLimit,
}

/// Compiled actions, processes and events of one model, with their scratch registers.
pub struct Engine<'g> {
    g: &'g Grounded,
    actions: Vec<COp>,
    processes: Vec<COp>,
    events: Vec<COp>,
    regs: Vec<f64>,
    cond_ok: Vec<bool>,
    active: Vec<bool>,
    pre: State,
    tmp: State,
    wakes: Wakes,
    /// Bitset of the events the running cascade must check.
    dirty: Vec<u64>,
    /// Numeric parts of the action preconditions, remembered by their inputs.
    memo: Applicability,
    /// Per action, its precondition's atom test and whether it has a numeric part.
    guards: Vec<Guard>,
    /// Per action, the atom words and the fluents its effects (conditional ones included)
    /// can write, sorted.
    writes: Vec<(Vec<u32>, Vec<u32>)>,
    /// Whether the last cascade changed the state (some event fired and changed it).
    fired: bool,
    /// Which actions commute, once [`Engine::find_commuting`] has run (`None` then if the
    /// model is too large or has no independent pair).
    commute: std::cell::OnceCell<Option<Commute>>,
}

impl<'g> Engine<'g> {
    /// Compile `g`.
    pub fn new(g: &'g Grounded) -> Engine<'g> {
        let actions: Vec<COp> = g.actions.iter().map(|o| compile_op(g, o)).collect();
        let processes: Vec<COp> = g.processes.iter().map(|o| compile_op(g, o)).collect();
        let events: Vec<COp> = g.events.iter().map(|o| compile_op(g, o)).collect();
        let wakes = Wakes::new(g, &actions, &processes, &events);
        let memo = Applicability::new(g, &actions);
        let guards = actions.iter().map(Guard::new).collect();
        let writes = actions
            .iter()
            .map(|a| {
                let mut fp = Footprint::default();
                effect_writes(&a.effect, &mut fp);
                for (_, e) in &a.conditional {
                    effect_writes(e, &mut fp);
                }
                let mut words: Vec<u32> = fp.writes_atoms.iter().map(|a| a / 64).collect();
                for v in [&mut words, &mut fp.writes_fluents] {
                    v.sort_unstable();
                    v.dedup();
                }
                (words, fp.writes_fluents)
            })
            .collect();
        Engine {
            g,
            memo,
            guards,
            writes,
            fired: false,
            commute: std::cell::OnceCell::new(),
            dirty: vec![0; events.len().div_ceil(64)],
            wakes,
            actions,
            processes,
            events,
            regs: Vec::new(),
            cond_ok: Vec::new(),
            active: Vec::new(),
            pre: g.init.clone(),
            tmp: g.init.clone(),
        }
    }

    fn node(&self, n: NodeId, s: &State) -> bool {
        match self.g.nodes.get(n as usize) {
            Some(CondNode::True) => true,
            Some(CondNode::False) | None => false,
            Some(CondNode::Atom(a)) => s.atom(*a),
            Some(CondNode::NotAtom(a)) => !s.atom(*a),
            Some(CondNode::And(start, len)) => {
                self.kids(*start, *len).iter().all(|&k| self.node(k, s))
            }
            Some(CondNode::Or(start, len)) => {
                self.kids(*start, *len).iter().any(|&k| self.node(k, s))
            }
            Some(CondNode::Not(k)) => !self.node(*k, s),
            Some(CondNode::Cmp(c)) => self.g.compare(c, s),
        }
    }

    fn kids(&self, start: u32, len: u32) -> &[NodeId] {
        let (a, b) = (start as usize, start as usize + len as usize);
        self.g.kids.get(a..b).unwrap_or(&[])
    }

    /// Condition check; `regs` must hold the condition's program run on `s`.
    #[inline]
    fn cond_with(&self, c: &CCond, s: &State, regs: &[f64]) -> bool {
        let tol = self.g.eq_tolerance;
        c.cmps
            .iter()
            .all(|&(op, l, r)| cmp_values(op, regs[l as usize], regs[r as usize], tol))
            && c.complex.iter().all(|&n| self.node(n, s))
    }

    #[inline]
    fn atoms_hold(c: &CCond, s: &State) -> bool {
        // An atom beyond the state's words is false, as in `State::atom`.
        c.masks
            .iter()
            .all(|&(w, pos, neg)| match s.atoms.get(w as usize) {
                Some(&x) => x & pos == pos && x & neg == 0,
                None => pos == 0,
            })
    }

    #[inline]
    fn op_holds(&self, op: &mut COp, s: &State) -> bool {
        if !Self::atoms_hold(&op.pre, s) {
            return false;
        }
        if op.pre.cmps.is_empty() && op.pre.complex.is_empty() {
            return true;
        }
        op.pre_prog.run_own(s, 0.0, &mut op.pre_regs);
        self.cond_with(&op.pre, s, &op.pre_regs)
    }

    /// Whether action `i`'s precondition holds in `s`.
    #[inline]
    fn action_holds(&mut self, i: usize, s: &State) -> bool {
        let mut actions = std::mem::take(&mut self.actions);
        let ok = actions.get_mut(i).is_some_and(|op| self.op_holds(op, s));
        self.actions = actions;
        ok
    }

    /// Number of actions.
    pub fn action_count(&self) -> usize {
        self.actions.len()
    }

    /// The atom words and fluents action `i`'s effects can write (sorted): a successor by
    /// `i` whose cascade fired nothing ([`Engine::cascade_fired`]) differs from its parent
    /// in these places only.
    pub fn writes(&self, i: usize) -> (&[u32], &[u32]) {
        match self.writes.get(i) {
            Some((w, f)) => (w, f),
            None => (&[], &[]),
        }
    }

    /// Work out which actions commute ([`Commute`]), for [`Engine::commutes_before`].
    /// Returns false if the model is too large for it.
    pub fn find_commuting(&self) -> bool {
        self.commute
            .get_or_init(|| Commute::new(self.g, &self.actions, &self.events, &self.wakes))
            .is_some()
    }

    /// The actions independent of action `a` ([`Commute`]; a bit set), once
    /// [`Engine::find_commuting`] has built the table.
    pub fn independent_of(&self, a: usize) -> Option<&[u64]> {
        self.commute.get()?.as_ref()?.row(a)
    }

    /// Whether `b < a` and actions `a` and `b` commute (see [`Commute`]; false for every
    /// pair until [`Engine::find_commuting`] has run, and for models too large for it).
    #[inline]
    pub fn commutes_before(&self, a: usize, b: usize) -> bool {
        b < a && self.independent_of(a).is_some_and(|row| has_bit(row, b))
    }

    /// Whether the last event cascade changed the state.
    pub fn cascade_fired(&self) -> bool {
        self.fired
    }

    /// The actions whose precondition holds in `s`, in index order, into `out`: the same
    /// as [`Engine::action_holds`] on each, but a numeric part is not recomputed for
    /// inputs whose value is remembered (see [`Applicability`]).
    ///
    /// `inherit`: `(a, known)` when `s` is `X·a` for a quiet action `a` (its cascade fired
    /// nothing) and `known` is the set of actions applicable in `X` (bit `i % 64` of word
    /// `i / 64`). An action independent of `a` ([`Commute`]) reads nothing `a` wrote, so it is
    /// applicable in `s` exactly when in `X`: it is taken from `known`, not tested.
    pub fn applicable(&mut self, s: &State, out: &mut Vec<u32>, inherit: Option<(usize, &[u64])>) {
        out.clear();
        self.memo.stamp += 1;
        let mut actions = std::mem::take(&mut self.actions);
        // (The field, not `independent_of`: `self.memo` is borrowed mutably in the loop.)
        let inherit =
            inherit.and_then(|(a, known)| Some((self.commute.get()?.as_ref()?.row(a)?, known)));
        for (i, (op, guard)) in actions.iter_mut().zip(&self.guards).enumerate() {
            if let Some((row, known)) = inherit {
                if has_bit(row, i) {
                    if has_bit(known, i) {
                        out.push(i as u32);
                    }
                    continue;
                }
            }
            if !guard.atoms_hold(op, s) {
                continue;
            }
            if guard.numeric {
                let ok = match self.memo.lookup(i, s) {
                    Some(ok) => ok,
                    None => {
                        op.pre_prog.run_own(s, 0.0, &mut op.pre_regs);
                        let ok = self.cond_with(&op.pre, s, &op.pre_regs);
                        self.memo.learn(i, ok);
                        ok
                    }
                };
                if !ok {
                    continue;
                }
            }
            out.push(i as u32);
        }
        self.actions = actions;
    }

    /// Like [`Grounded::apply`] for action or event `op` (precondition not checked).
    fn apply_op(&mut self, op: &mut COp, pre: &State, out: &mut State) -> Result<(), Failed> {
        if op.conflict {
            return Err(Failed::Conflict);
        }
        copy_state(out, pre);
        let mut regs = std::mem::take(&mut op.eff_regs);
        op.eff_prog.run_own(pre, 0.0, &mut regs);
        self.cond_ok.clear();
        for (c, _) in &op.conditional {
            let ok = Self::atoms_hold(c, pre) && self.cond_with(c, pre, &regs);
            self.cond_ok.push(ok);
        }
        for ((_, e), &ok) in op.conditional.iter().zip(&self.cond_ok) {
            if ok {
                for &a in &e.del {
                    out.set_atom(a, false);
                }
            }
        }
        for &a in &op.effect.del {
            out.set_atom(a, false);
        }
        for &a in &op.effect.add {
            out.set_atom(a, true);
        }
        for &(f, o, r) in &op.effect.numeric {
            if let Some(slot) = out.fluents.get_mut(f as usize) {
                apply_op(o, slot, regs[r as usize]);
            }
        }
        for ((_, e), &ok) in op.conditional.iter().zip(&self.cond_ok) {
            if ok {
                for &a in &e.add {
                    out.set_atom(a, true);
                }
                for &(f, o, r) in &e.numeric {
                    if let Some(slot) = out.fluents.get_mut(f as usize) {
                        apply_op(o, slot, regs[r as usize]);
                    }
                }
            }
        }
        op.eff_regs = regs;
        Ok(())
    }

    /// Like [`Grounded::apply`] for action `i`.
    pub fn apply_action(&mut self, i: usize, pre: &State, out: &mut State) -> Result<(), Failed> {
        let mut actions = std::mem::take(&mut self.actions);
        let r = match actions.get_mut(i) {
            Some(op) => self.apply_op(op, pre, out),
            None => Err(Failed::Conflict),
        };
        self.actions = actions;
        r
    }

    /// Like [`Grounded::fire_events`].
    pub fn fire_events(&mut self, state: &mut State, max_rounds: usize) -> Result<(), Failed> {
        let n = self.events.len();
        for (w, word) in self.dirty.iter_mut().enumerate() {
            let left = n - w * 64;
            *word = if left >= 64 { !0 } else { (1u64 << left) - 1 };
        }
        self.cascade(state, max_rounds)
    }

    /// Like [`Grounded::fire_events`] on `state`, which `cause` produced from a state at an
    /// event fixed point (any state the search stores), with the same result: only the
    /// events `cause` (or a firing event) can wake are checked, the others provably change
    /// nothing (see [`Wakes`]).
    pub fn fire_events_after(
        &mut self,
        state: &mut State,
        max_rounds: usize,
        cause: Cause,
    ) -> Result<(), Failed> {
        self.dirty.fill(0);
        let woken = match cause {
            Cause::Action(i) => self.wakes.actions.get(i),
            Cause::Wait => Some(&self.wakes.wait),
        };
        for &j in woken.into_iter().flatten() {
            set_bit(&mut self.dirty, j as usize);
        }
        self.cascade(state, max_rounds)
    }

    /// Rounds of the events whose bit is set in `self.dirty`, in id order, until a round
    /// changes nothing; an event that fires sets the bits of the events it wakes (later
    /// ones are checked in the same round, earlier ones in the next, as in a full round).
    fn cascade(&mut self, state: &mut State, max_rounds: usize) -> Result<(), Failed> {
        self.fired = false;
        if self.events.is_empty() {
            return Ok(());
        }
        let mut events = std::mem::take(&mut self.events);
        let mut tmp = std::mem::replace(
            &mut self.tmp,
            State {
                atoms: Vec::new(),
                fluents: Vec::new(),
            },
        );
        let mut dirty = std::mem::take(&mut self.dirty);
        let mut result = Err(Failed::CascadeLimit);
        'rounds: for _ in 0..max_rounds {
            let mut changed = false;
            for w in 0..dirty.len() {
                let mut m = dirty[w];
                while m != 0 {
                    let b = m.trailing_zeros();
                    let i = w * 64 + b as usize;
                    if let Some(e) = events.get_mut(i) {
                        if self.op_holds(e, state) {
                            if let Err(f) = self.apply_op(e, state, &mut tmp) {
                                result = Err(f);
                                break 'rounds;
                            }
                            if !tmp.same_as(state) {
                                std::mem::swap(state, &mut tmp);
                                changed = true;
                                self.fired = true;
                                for &j in self.wakes.events.get(i).into_iter().flatten() {
                                    set_bit(&mut dirty, j as usize);
                                }
                            }
                        }
                    }
                    // Re-read the word: this event may have woken later ones in it.
                    m = if b == 63 {
                        0
                    } else {
                        dirty[w] & (!0u64 << (b + 1))
                    };
                }
            }
            if !changed {
                result = Ok(());
                break;
            }
        }
        self.events = events;
        self.tmp = tmp;
        self.dirty = dirty;
        result
    }

    /// Like [`Grounded::step_processes`].
    pub fn step_processes(&mut self, state: &mut State, dt: f64) {
        if self.processes.is_empty() {
            return;
        }
        let mut processes = std::mem::take(&mut self.processes);
        let mut pre = std::mem::replace(
            &mut self.pre,
            State {
                atoms: Vec::new(),
                fluents: Vec::new(),
            },
        );
        copy_state(&mut pre, state);
        let mut regs = std::mem::take(&mut self.regs);
        self.active.clear();
        let mut any = false;
        for p in &mut processes {
            let on = self.op_holds(p, &pre);
            self.active.push(on);
            if !on {
                continue;
            }
            any = true;
            p.eff_prog.run(&pre, dt, &mut regs);
            for &(f, o, r) in &p.effect.numeric {
                if matches!(o, AssignOp::Increase | AssignOp::Decrease) {
                    if let Some(slot) = state.fluents.get_mut(f as usize) {
                        apply_op(o, slot, regs[r as usize]);
                    }
                }
            }
        }
        if any {
            for (p, &on) in processes.iter().zip(&self.active) {
                if !on || !p.has_other {
                    continue;
                }
                for &a in &p.effect.del {
                    state.set_atom(a, false);
                }
                for &a in &p.effect.add {
                    state.set_atom(a, true);
                }
                if p.effect
                    .numeric
                    .iter()
                    .any(|&(_, o, _)| !matches!(o, AssignOp::Increase | AssignOp::Decrease))
                {
                    p.eff_prog.run(&pre, dt, &mut regs);
                    for &(f, o, r) in &p.effect.numeric {
                        if !matches!(o, AssignOp::Increase | AssignOp::Decrease) {
                            if let Some(slot) = state.fluents.get_mut(f as usize) {
                                apply_op(o, slot, regs[r as usize]);
                            }
                        }
                    }
                }
            }
        }
        self.regs = regs;
        self.pre = pre;
        self.processes = processes;
    }
}

/// The claims of [`Commute`] in event fixed point `s` (whose applicable actions are
/// `applicable`): for each quiet successor `s·a`, the applicability taken over from `s` is the
/// library's, and every action `b` that commutes with `a` is quiet in `s·a` exactly when in
/// `s`, with `s·a·b` and `s·b·a` the same state.
fn check_commuting(
    engine: &mut Engine<'_>,
    g: &Grounded,
    s: &State,
    applicable: &[u32],
    rounds: usize,
) -> Result<(), String> {
    let name = |i: u32| {
        g.actions
            .get(i as usize)
            .map_or_else(String::new, |o| o.display_name())
    };
    let mut known = vec![0u64; g.actions.len().div_ceil(64)];
    for &i in applicable {
        set_bit(&mut known, i as usize);
    }
    let after = |engine: &mut Engine<'_>, from: &State, i: u32| {
        let mut out = from.clone();
        let ok = engine.apply_action(i as usize, from, &mut out).is_ok()
            && engine
                .fire_events_after(&mut out, rounds, Cause::Action(i as usize))
                .is_ok();
        (ok && !engine.cascade_fired()).then_some(out)
    };
    let mut list = Vec::new();
    for &a in applicable {
        let Some(sa) = after(engine, s, a) else {
            continue;
        };
        engine.applicable(&sa, &mut list, Some((a as usize, &known)));
        let lib: Vec<u32> = g.applicable(&sa).map(|i| i as u32).collect();
        if list != lib {
            return Err(format!(
                "applicability after {} taken over wrongly",
                name(a)
            ));
        }
        for &b in applicable {
            if !engine.commutes_before(a as usize, b as usize) {
                continue;
            }
            let sab = after(engine, &sa, b);
            let sba = after(engine, s, b).and_then(|sb| after(engine, &sb, a));
            let same = match (&sab, &sba) {
                (Some(x), Some(y)) => x.same_as(y),
                (None, None) => true,
                _ => false,
            };
            if !same {
                return Err(format!("{} and {} do not commute", name(a), name(b)));
            }
        }
    }
    Ok(())
}

/// Run the library's successor functions and the engine's side by side over the first
/// `max_states` states of a breadth-first exploration (time step `delta`) and compare every
/// successor bit for bit. Returns the number of successors compared, or a description of
/// the first difference. It also checks the claims of [`Commute`] in every state.
pub fn cross_check(g: &Grounded, delta: f64, max_states: usize) -> Result<usize, String> {
    let mut engine = Engine::new(g);
    engine.find_commuting();
    let mut scratch = g.scratch();
    let rounds = 1000;
    let mut init_lib = g.init.clone();
    let lib0 = g.fire_events(&mut init_lib, rounds, &mut scratch).is_ok();
    let mut init_eng = g.init.clone();
    let eng0 = engine.fire_events(&mut init_eng, rounds).is_ok();
    if lib0 != eng0 || (lib0 && !init_lib.same_as(&init_eng)) {
        return Err("initial events differ".to_string());
    }
    let mut queue = std::collections::VecDeque::from([init_lib]);
    let mut seen = std::collections::HashSet::new();
    let mut compared = 0;
    let mut visited = 0;
    let (mut a, mut b, mut c) = (g.init.clone(), g.init.clone(), g.init.clone());
    let mut applicable = Vec::new();
    while let Some(s) = queue.pop_front() {
        visited += 1;
        if visited > max_states {
            break;
        }
        // Only the initial state, when its own cascade failed, is not an event fixed point.
        let fixed = lib0 || visited > 1;
        engine.applicable(&s, &mut applicable, None);
        let lib_applicable: Vec<u32> = g.applicable(&s).map(|i| i as u32).collect();
        if applicable != lib_applicable {
            return Err("remembered applicability differs from the library's".to_string());
        }
        for (i, op) in g.actions.iter().enumerate() {
            let hl = g.holds(&op.precondition, &s);
            if hl != engine.action_holds(i, &s) {
                return Err(format!("precondition of {} differs", op.display_name()));
            }
            if !hl {
                continue;
            }
            let rl = g.apply(op, &s, &mut a).is_ok()
                && g.fire_events(&mut a, rounds, &mut scratch).is_ok();
            let re = engine.apply_action(i, &s, &mut b).is_ok()
                && engine.fire_events(&mut b, rounds).is_ok();
            if rl != re || (rl && !a.same_as(&b)) {
                return Err(format!("successor by {} differs", op.display_name()));
            }
            // Every queued state is an event fixed point, as in the search.
            let rw = engine.apply_action(i, &s, &mut c).is_ok()
                && engine
                    .fire_events_after(&mut c, rounds, Cause::Action(i))
                    .is_ok();
            if fixed && (rl != rw || (rl && !a.same_as(&c))) {
                return Err(format!(
                    "successor by {} differs with woken events only",
                    op.display_name()
                ));
            }
            compared += 1;
            if rl
                && seen.insert((
                    a.atoms.clone(),
                    a.fluents.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                ))
            {
                queue.push_back(a.clone());
            }
        }
        if fixed {
            check_commuting(&mut engine, g, &s, &applicable, rounds)?;
        }
        a.clone_from(&s);
        b.clone_from(&s);
        g.step_processes(&mut a, delta, &mut scratch);
        engine.step_processes(&mut b, delta);
        if !a.same_as(&b) {
            return Err("process step differs".to_string());
        }
        c.clone_from(&b);
        let rl = g.fire_events(&mut a, rounds, &mut scratch).is_ok();
        let re = engine.fire_events(&mut b, rounds).is_ok();
        if rl != re || (rl && !a.same_as(&b)) {
            return Err("events after the process step differ".to_string());
        }
        let rw = engine
            .fire_events_after(&mut c, rounds, Cause::Wait)
            .is_ok();
        if fixed && (rl != rw || (rl && !a.same_as(&c))) {
            return Err("events after the process step differ with woken events only".into());
        }
        compared += 1;
        if rl
            && seen.insert((
                a.atoms.clone(),
                a.fluents.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            ))
        {
            queue.push_back(a.clone());
        }
    }
    Ok(compared)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The grid-like domain exercises the event wake-up index hardest (18 events, most of
    /// them woken by no action): successors with woken events only must match the library.
    #[test]
    fn woken_cascades_match_the_library_on_the_military_domain() {
        let read = |p: &str| std::fs::read_to_string(p).expect("fixture");
        let d = crate::pddl::parse::parse_domain(&read("domains/military/domain.pddl"), "d")
            .expect("domain parses");
        let p = crate::pddl::parse::parse_problem(&read("tests/data/military/reference.pddl"), "p")
            .expect("problem parses");
        let mut g = crate::pddl::grounder::ground(&d, &p, &Default::default()).expect("grounds");
        let compared = cross_check(&g, 1.0, 3000).expect("engine matches the library");
        assert!(compared > 3000);
        // Near the SAM (engaged), in range of the target (fire, enemy-destroyed) and low on
        // fuel (fuel-out), so that every event fires within the explored states.
        for (f, a, v) in [
            ("x", "a1", 7.0),
            ("y", "a1", 7.0),
            ("fuel", "a1", 2.0),
            ("x", "a2", 16.0),
            ("y", "a2", 13.0),
            ("fuel", "a2", 3.0),
        ] {
            let id = g.fluent_id(f, &[a]).expect("fluent");
            assert!(g.set_initial_fluent(id, v));
        }
        cross_check(&g, 1.0, 3000).expect("engine matches the library near the events");
    }
}
