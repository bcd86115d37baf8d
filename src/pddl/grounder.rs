//! Grounding: a checked domain and problem → the indexed [`Grounded`] model, in stages
//! (objects and fluent symbols, the initial state, operators and goal over candidate
//! atoms, relaxed reachability, compact ids, compiled operators).
//!
//! Invariants: what grounding folds away is listed in [`super::ground`](mod@super::ground); the result is a
//! pure function of the domain, the problem and the options (candidates in declaration
//! order, maps only for lookups), so the same input gives the same ids on any machine.

use super::ast::{self, *};
use super::check::TypeTable;
use super::error::{Diagnostic, ErrorKind, Span};
use super::ground::{
    cmp_values, AtomId, Comparison, CondNode, Condition, ConditionalEffect, ExprId, ExprNode,
    FluentId, GroundConstraint, GroundName, GroundOperator, Grounded, NodeId, NumericEffect,
    SimpleEffect, State,
};
use std::collections::{BTreeMap, BTreeSet, HashMap, HashSet};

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
            ArithOp::Pow => super::ground::pow(*x, *y),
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
                    ArithOp::Pow => match rest.pop() {
                        Some(e) if rest.is_empty() => g_bin(ArithOp::Pow, first, e),
                        _ => return gerr(s, "`^` takes exactly a base and an exponent"),
                    },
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
                    ArithOp::Pow => ExprNode::Pow(a, b),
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
    let mut g = Grounder::new(domain, problem, opts);
    let init = g.read_init(problem)?;
    let mut pre_ops: Vec<PreOp> = Vec::new();
    for op in &g.domain.operators {
        g.ground_operator(op, &mut pre_ops)?;
    }
    let goal = g.formula(&problem.goal, &mut Vec::new())?;
    let mut constraints: Vec<(String, Vec<u32>, GF)> = Vec::new();
    let domain = g.domain;
    for c in &domain.constraints {
        let name = &c.name.text;
        g.quantify(&c.params, 0, &mut Vec::new(), &mut |g, b| {
            let f = g.formula(&c.condition, b)?;
            constraints.push((name.clone(), b.iter().map(|(_, o)| *o).collect(), f));
            Ok(())
        })?;
    }
    let reach = Reach::of(&pre_ops, &init.atoms, g.cand_atoms.len());
    let (mut grounded, atom_ids, fluent_ids) = g.index(&reach, &init, opts.eq_tolerance);
    let objects = g.objects.clone();
    let mut c = Compiler {
        g: &mut grounded,
        atom_ids,
        fluent_ids,
    };
    let compiled = c.operators(&pre_ops, &reach, &objects);
    let goal = c.condition(&prune(&goal, &reach.atoms));
    let mut ground_constraints = Vec::new();
    for (name, args, f) in &constraints {
        let f = prune(f, &reach.atoms);
        if matches!(f, GF::True) {
            continue;
        }
        let condition = c.condition(&f);
        let args = args
            .iter()
            .filter_map(|&o| objects.get(o as usize).map(|(n, _)| n.clone()))
            .collect();
        ground_constraints.push(GroundConstraint {
            name: name.clone(),
            args,
            condition,
        });
    }
    grounded.goal = goal;
    grounded.constraints = ground_constraints;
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

/// The initial state over candidate atoms and fluents (static symbols go to the
/// grounder's `init_facts` / `init_values` only).
struct InitState {
    atoms: Vec<usize>,
    fluents: Vec<(usize, f64)>,
}

/// Relaxed reachability (from the initial facts, ignoring negative and numeric conditions
/// and delete effects): the candidate atoms that can become true and the operators that
/// can ever apply.
struct Reach {
    atoms: Vec<bool>,
    operators: Vec<bool>,
}

impl Reach {
    fn of(pre_ops: &[PreOp], init_atoms: &[usize], n_atoms: usize) -> Self {
        let mut reached = vec![false; n_atoms];
        for &a in init_atoms {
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
        Reach {
            atoms: reached,
            operators: live,
        }
    }
}

impl<'a> Grounder<'a> {
    /// Stage 1: the objects (constants, then the problem's, first declaration wins) and
    /// the fluent symbols (targets of some effect, plus `keep_fluents`).
    fn new(domain: &'a Domain, problem: &Problem, opts: &GroundOptions) -> Self {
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
        Grounder {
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
        }
    }

    /// Stage 2: the problem's `:init`, every symbol checked.
    fn read_init(&mut self, problem: &Problem) -> Result<InitState, Diagnostic> {
        let empty: Binding = Vec::new();
        let mut init = InitState {
            atoms: Vec::new(),
            fluents: Vec::new(),
        };
        for it in &problem.init {
            match it {
                InitItem::Fact(a) => {
                    if !self.predicates.contains_key(a.name.text.as_str()) {
                        return gerr(
                            &a.name.span,
                            format!("undefined predicate `{}`", a.name.text),
                        );
                    }
                    let key = (a.name.text.clone(), self.resolve_args(a, &empty)?);
                    if self.fluent_predicates.contains(&a.name.text) {
                        let i = self.atom_index(key.clone());
                        init.atoms.push(i);
                    }
                    self.init_facts.insert(key);
                }
                // Compiled away before grounding (`durative::compile`).
                InitItem::Timed(_, a, _, _) => {
                    return gerr(&a.span, "timed initial literal not compiled")
                }
                InitItem::Value(a, v, _) => {
                    if !self.functions.contains_key(a.name.text.as_str()) {
                        return gerr(
                            &a.name.span,
                            format!("undefined function `{}`", a.name.text),
                        );
                    }
                    let key = (a.name.text.clone(), self.resolve_args(a, &empty)?);
                    if self.fluent_functions.contains(&a.name.text) {
                        let i = self.fluent_index(key.clone());
                        init.fluents.push((i, *v));
                    }
                    self.init_values.insert(key, *v);
                }
            }
        }
        Ok(init)
    }

    /// Stage 4: compact ids (reached atoms; every candidate fluent), the static facts and
    /// values, and the initial state; returns the model without operators or goal and the
    /// candidate → id maps.
    fn index(
        &self,
        reach: &Reach,
        init: &InitState,
        eq_tolerance: f64,
    ) -> (Grounded, Vec<Option<AtomId>>, Vec<Option<FluentId>>) {
        let names = |key: &(String, Vec<u32>)| GroundName {
            symbol: key.0.clone(),
            args: key
                .1
                .iter()
                .map(|&o| self.objects[o as usize].0.clone())
                .collect(),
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
            constraints: Vec::new(),
            exprs: Vec::new(),
            nodes: Vec::new(),
            kids: Vec::new(),
            eq_tolerance,
            atom_index: HashMap::new(),
            fluent_index: HashMap::new(),
            action_index: HashMap::new(),
            static_fluents: BTreeMap::new(),
            static_facts: BTreeSet::new(),
        };
        let mut atom_ids = vec![None; self.cand_atoms.len()];
        for (i, key) in self.cand_atoms.iter().enumerate() {
            if reach.atoms[i] {
                let id = grounded.atoms.len() as AtomId;
                atom_ids[i] = Some(id);
                let n = names(key);
                grounded.atom_index.insert(n.clone(), id);
                grounded.atoms.push(n);
            }
        }
        let mut fluent_ids = vec![None; self.cand_fluents.len()];
        for (i, key) in self.cand_fluents.iter().enumerate() {
            let id = grounded.fluents.len() as FluentId;
            fluent_ids[i] = Some(id);
            let n = names(key);
            grounded.fluent_index.insert(n.clone(), id);
            grounded.fluents.push(n);
        }
        for (key, v) in &self.init_values {
            if !self.fluent_functions.contains(&key.0) {
                grounded.static_fluents.insert(names(key), *v);
            }
        }
        for key in &self.init_facts {
            if !self.fluent_predicates.contains(&key.0) {
                grounded.static_facts.insert(names(key));
            }
        }
        grounded.init.atoms = vec![0; grounded.atoms.len().div_ceil(64)];
        grounded.init.fluents = vec![f64::NAN; grounded.fluents.len()];
        for &a in &init.atoms {
            if let Some(id) = atom_ids[a] {
                grounded.init.set_atom(id, true);
            }
        }
        for &(f, v) in &init.fluents {
            if let Some(id) = fluent_ids[f] {
                grounded.init.fluents[id as usize] = v;
            }
        }
        (grounded, atom_ids, fluent_ids)
    }
}

impl Compiler<'_> {
    /// Stage 5: the reachable operators compiled into the model's arenas, preconditions and
    /// effect conditions pruned by reachability (an operator whose precondition is then
    /// false is dropped).
    fn operators(
        &mut self,
        pre_ops: &[PreOp],
        reach: &Reach,
        objects: &[(String, TypeRef)],
    ) -> Vec<GroundOperator> {
        let mut compiled: Vec<GroundOperator> = Vec::new();
        for (i, o) in pre_ops.iter().enumerate() {
            if !reach.operators[i] {
                continue;
            }
            let pre = prune(&o.pre, &reach.atoms);
            if pre == GF::False {
                continue;
            }
            let precondition = self.condition(&pre);
            let effect = self.simple(&o.eff);
            let mut conditional = Vec::new();
            for (cond, e) in &o.eff.conditional {
                let cond = prune(cond, &reach.atoms);
                if cond == GF::False {
                    continue;
                }
                conditional.push(ConditionalEffect {
                    condition: self.condition(&cond),
                    effect: self.simple(e),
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
        compiled
    }
}
