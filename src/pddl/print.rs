//! Printer: typed model → PDDL text.
//!
//! Owns the textual layout only. Invariant: for every model `m` produced by `parse`,
//! parsing the printed text yields a model equal to `m` (spans aside). Numbers are printed
//! with Rust's shortest round-tripping `f64` formatting; names are printed lower-case.
//! The output is standard PDDL+ whatever dialect was read (`(soc)`, `?g`, `- tank`),
//! except for ENHSP's extensions, which have no standard form and are printed in ENHSP's:
//! `(^ x n)` and `(:constraint NAME :parameters (...) :condition F)`.

use super::ast::*;
use std::fmt::Write;

/// Print a domain as PDDL text.
pub fn print_domain(d: &Domain) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "(define (domain {})", d.name.text);
    if let Some(reqs) = &d.requirements {
        o.push_str("  (:requirements");
        for r in reqs {
            let _ = write!(o, " :{}", r.requirement.name());
        }
        o.push_str(")\n");
    }
    if !d.types.is_empty() {
        let _ = writeln!(o, "  (:types {})", typed_list(&d.types));
    }
    if !d.constants.is_empty() {
        let _ = writeln!(o, "  (:constants {})", typed_list(&d.constants));
    }
    if !d.predicates.is_empty() {
        o.push_str("  (:predicates");
        for p in &d.predicates {
            let _ = write!(o, "\n    ({}", p.name.text);
            if !p.params.is_empty() {
                let _ = write!(o, " {}", typed_list(&p.params));
            }
            o.push(')');
        }
        o.push_str(")\n");
    }
    if !d.functions.is_empty() {
        o.push_str("  (:functions");
        for f in &d.functions {
            let _ = write!(o, "\n    ({}", f.name.text);
            if !f.params.is_empty() {
                let _ = write!(o, " {}", typed_list(&f.params));
            }
            o.push(')');
            if let Some(r) = &f.returns {
                let _ = write!(o, " - {}", r.text);
            }
        }
        o.push_str(")\n");
    }
    for op in &d.operators {
        let _ = writeln!(o, "  (:{} {}", op.kind.keyword(), op.name.text);
        let _ = writeln!(o, "    :parameters ({})", typed_list(&op.params));
        let _ = writeln!(o, "    :precondition {}", formula(&op.precondition));
        let _ = writeln!(o, "    :effect {})", effect(&op.effect));
    }
    for da in &d.durative_actions {
        o.push_str(&durative_action(da));
    }
    // ENHSP's extension, in ENHSP's form (PDDL+ has no global state constraints).
    for c in &d.constraints {
        let _ = writeln!(o, "  (:constraint {}", c.name.text);
        let _ = writeln!(o, "    :parameters ({})", typed_list(&c.params));
        let _ = writeln!(o, "    :condition {})", formula(&c.condition));
    }
    o.push_str(")\n");
    o
}

/// Print a durative action (every part as an `(and ...)`, so it re-parses to the same lists).
fn durative_action(da: &DurativeAction) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "  (:durative-action {}", da.name.text);
    let _ = writeln!(o, "    :parameters ({})", typed_list(&da.params));
    let duration = da
        .duration
        .iter()
        .map(|c| format!("({} ?duration {})", c.op.symbol(), expr(&c.value)));
    let _ = writeln!(o, "    :duration {}", nary("and", duration));
    let condition = da
        .condition
        .iter()
        .map(|c| format!("({} {})", c.when.keyword(), formula(&c.formula)));
    let _ = writeln!(o, "    :condition {}", nary("and", condition));
    let effects = da.effect.iter().map(|e| match e.when {
        EffectTime::AtStart => format!("(at start {})", effect(&e.effect)),
        EffectTime::AtEnd => format!("(at end {})", effect(&e.effect)),
        EffectTime::Continuous => effect(&e.effect),
    });
    let _ = writeln!(o, "    :effect {})", nary("and", effects));
    o
}

/// Print a problem as PDDL text.
pub fn print_problem(p: &Problem) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "(define (problem {})", p.name.text);
    let _ = writeln!(o, "  (:domain {})", p.domain_name.text);
    if let Some(reqs) = &p.requirements {
        o.push_str("  (:requirements");
        for r in reqs {
            let _ = write!(o, " :{}", r.requirement.name());
        }
        o.push_str(")\n");
    }
    let _ = writeln!(o, "  (:objects {})", typed_list(&p.objects));
    o.push_str("  (:init");
    for it in &p.init {
        match it {
            InitItem::Fact(a) => {
                let _ = write!(o, "\n    {}", application(a));
            }
            InitItem::Value(a, v, _) => {
                let _ = write!(o, "\n    (= {} {})", application(a), number(*v));
            }
            InitItem::Timed(t, a, positive, _) => {
                let lit = if *positive {
                    application(a)
                } else {
                    format!("(not {})", application(a))
                };
                let _ = write!(o, "\n    (at {} {lit})", number(*t));
            }
        }
    }
    o.push_str(")\n");
    let _ = writeln!(o, "  (:goal {})", formula(&p.goal));
    if let Some(m) = &p.metric {
        let dir = match m.direction {
            Optimization::Minimize => "minimize",
            Optimization::Maximize => "maximize",
        };
        let _ = writeln!(o, "  (:metric {dir} {})", expr(&m.expr));
    }
    o.push_str(")\n");
    o
}

fn number(v: f64) -> String {
    format!("{v}")
}

fn type_ref(t: &TypeRef) -> String {
    match t {
        TypeRef::Object => String::new(),
        TypeRef::Named(n) => n.text.clone(),
        TypeRef::Either(ns, _) => {
            let names: Vec<&str> = ns.iter().map(|n| n.text.as_str()).collect();
            format!("(either {})", names.join(" "))
        }
    }
}

/// Print a typed list `a - t b - u c`. Parsed lists only have untyped (`object`) entries
/// at the end, so printing entries in order re-parses to the same list.
fn typed_list(items: &[Typed]) -> String {
    let parts: Vec<String> = items
        .iter()
        .map(|t| match &t.ty {
            TypeRef::Object => t.name.text.clone(),
            ty => format!("{} - {}", t.name.text, type_ref(ty)),
        })
        .collect();
    parts.join(" ")
}

fn term(t: &Term) -> &str {
    &t.name().text
}

/// Print an application `(name args...)`.
pub fn application(a: &Application) -> String {
    let mut s = format!("({}", a.name.text);
    for t in &a.args {
        s.push(' ');
        s.push_str(term(t));
    }
    s.push(')');
    s
}

/// Print a formula on one line.
pub fn formula(f: &Formula) -> String {
    match f {
        Formula::And(fs, _) => nary("and", fs.iter().map(formula)),
        Formula::Or(fs, _) => nary("or", fs.iter().map(formula)),
        Formula::Not(g, _) => format!("(not {})", formula(g)),
        Formula::Imply(a, b, _) => format!("(imply {} {})", formula(a), formula(b)),
        Formula::Exists(v, b, _) => format!("(exists ({}) {})", typed_list(v), formula(b)),
        Formula::Forall(v, b, _) => format!("(forall ({}) {})", typed_list(v), formula(b)),
        Formula::Atom(a) => application(a),
        Formula::Equal(a, b, _) => format!("(= {} {})", term(a), term(b)),
        Formula::Compare(op, a, b, _) => format!("({} {} {})", op.symbol(), expr(a), expr(b)),
    }
}

fn nary(head: &str, parts: impl Iterator<Item = String>) -> String {
    let mut s = format!("({head}");
    for p in parts {
        s.push(' ');
        s.push_str(&p);
    }
    s.push(')');
    s
}

/// Print an effect on one line.
pub fn effect(e: &Effect) -> String {
    match e {
        Effect::And(es, _) => nary("and", es.iter().map(effect)),
        Effect::Add(a) => application(a),
        Effect::Delete(a, _) => format!("(not {})", application(a)),
        Effect::Forall(v, b, _) => format!("(forall ({}) {})", typed_list(v), effect(b)),
        Effect::When(c, b, _) => format!("(when {} {})", formula(c), effect(b)),
        Effect::Numeric(op, t, v, _) => {
            format!("({} {} {})", op.symbol(), application(t), expr(v))
        }
    }
}

/// Print a numeric expression on one line.
pub fn expr(e: &Expr) -> String {
    match e {
        Expr::Number(v, _) => number(*v),
        Expr::Fluent(a) => application(a),
        Expr::Op(op, args, _) => nary(op.symbol(), args.iter().map(expr)),
        Expr::TimeDelta(_) => "#t".to_string(),
        Expr::TotalTime(_) => "(total-time)".to_string(),
        Expr::Duration(_) => "?duration".to_string(),
    }
}
