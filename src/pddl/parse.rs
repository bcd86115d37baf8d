//! Parser: s-expressions → typed model ([`Domain`], [`Problem`]).
//!
//! Owns the PDDL+ grammar (sections, typed lists, formulas, effects, expressions). It does
//! no name resolution or type checking (that is `check`), so it accepts files that refer
//! to undeclared names. Invariants: the first grammar error is returned with the span of
//! the offending node; formulas, effects and expressions nested deeper than [`MAX_DEPTH`]
//! are rejected with a "nesting too deep" error, which bounds the recursion of every later
//! stage.

use super::ast::*;
use super::dialect::{Dialect, DialectNotes};
use super::error::{Diagnostic, ErrorKind, Span};
use super::sexpr::{self, SExpr, SExprKind};

/// Deepest nesting of formulas/effects/expressions accepted (the benchmarks need < 30).
pub const MAX_DEPTH: usize = 128;

/// A parsed file: a domain or a problem, told apart by content.
// One value per file read, so the size difference between variants does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum PddlFile {
    /// `(define (domain ...) ...)`.
    Domain(Domain),
    /// `(define (problem ...) ...)`.
    Problem(Problem),
}

type R<T> = Result<T, Diagnostic>;

fn err<T>(span: &Span, msg: impl Into<String>) -> R<T> {
    Err(Diagnostic::error(ErrorKind::Parse, span, msg))
}

/// Read and parse a domain from text.
pub fn parse_domain(text: &str, file: &str) -> R<Domain> {
    match parse_file(text.as_bytes(), file)? {
        PddlFile::Domain(d) => Ok(d),
        PddlFile::Problem(p) => err(&p.span, "expected a domain, found a problem"),
    }
}

/// Read and parse a problem from text.
pub fn parse_problem(text: &str, file: &str) -> R<Problem> {
    match parse_file(text.as_bytes(), file)? {
        PddlFile::Problem(p) => Ok(p),
        PddlFile::Domain(d) => err(&d.span, "expected a problem, found a domain"),
    }
}

/// Read bytes (UTF-8 checked, size-limited) and parse the one `define` they contain.
pub fn parse_file(bytes: &[u8], file: &str) -> R<PddlFile> {
    let mut notes = DialectNotes::default();
    let top = sexpr::read_bytes_noting(bytes, file, &mut notes)?;
    let Some(first) = top.first() else {
        let span = Span {
            file: std::sync::Arc::from(file),
            line: 1,
            col: 1,
            start: 0,
            end: 0,
        };
        return Err(Diagnostic::error(
            ErrorKind::Parse,
            &span,
            "empty file: expected `(define (domain ...))` or `(define (problem ...))`",
        ));
    };
    let mut parsed = parse_define(first)?;
    if let Some(extra) = top.get(1) {
        return err(&extra.span, "unexpected text after the `define` form");
    }
    // The reader's notes come first: they are in text order, and so are the parser's.
    let dialect = match &mut parsed {
        PddlFile::Domain(d) => &mut d.dialect,
        PddlFile::Problem(p) => &mut p.dialect,
    };
    notes.0.append(&mut dialect.0);
    *dialect = notes;
    Ok(parsed)
}

/// Parse one `(define ...)` s-expression.
fn parse_define(e: &SExpr) -> R<PddlFile> {
    let items = match e.list() {
        Some(items) if e.head() == Some("define") => items,
        _ => return err(&e.span, "expected `(define ...)`"),
    };
    let Some(header) = items.get(1) else {
        return err(
            &e.span,
            "`define` needs a `(domain NAME)` or `(problem NAME)` header",
        );
    };
    match (header.head(), header.list()) {
        (Some("domain"), Some([_, name])) => Ok(PddlFile::Domain(parse_domain_body(
            symbol_name(name)?,
            &items[2..],
            &e.span,
        )?)),
        (Some("problem"), Some([_, name])) => Ok(PddlFile::Problem(parse_problem_body(
            symbol_name(name)?,
            &items[2..],
            &e.span,
        )?)),
        _ => err(
            &header.span,
            "expected `(domain NAME)` or `(problem NAME)` after `define`",
        ),
    }
}

fn symbol_name(e: &SExpr) -> R<Name> {
    match e.symbol() {
        Some(s) if !s.starts_with('?') && !s.starts_with(':') => Ok(Name {
            text: s.to_string(),
            span: e.span.clone(),
        }),
        _ => err(&e.span, "expected a name"),
    }
}

fn var_name(e: &SExpr) -> R<Name> {
    match e.symbol() {
        Some(s) if s.starts_with('?') && s.len() > 1 => Ok(Name {
            text: s.to_string(),
            span: e.span.clone(),
        }),
        _ => err(&e.span, "expected a variable `?name`"),
    }
}

fn section(e: &SExpr) -> R<(&str, &[SExpr])> {
    match (e.head(), e.list()) {
        (Some(h), Some(items)) if h.starts_with(':') => Ok((h, &items[1..])),
        _ => err(&e.span, "expected a section such as `(:predicates ...)`"),
    }
}

/// The flags of a `:requirements` block; a flag no PDDL version defines is left out and
/// noted ([`Dialect::UnknownRequirement`]).
fn parse_requirements(items: &[SExpr], notes: &mut DialectNotes) -> R<Vec<RequirementFlag>> {
    let mut out = Vec::new();
    for it in items {
        let Some(s) = it.symbol().and_then(|s| s.strip_prefix(':')) else {
            return err(&it.span, "expected a requirement flag such as `:typing`");
        };
        let Some(r) = Requirement::from_name(s) else {
            notes.push(Dialect::UnknownRequirement, format!(":{s}"), &it.span);
            continue;
        };
        out.push(RequirementFlag {
            requirement: r,
            span: it.span.clone(),
        });
    }
    Ok(out)
}

fn parse_type_ref(e: &SExpr) -> R<TypeRef> {
    if let Some(items) = e.list() {
        if e.head() == Some("either") && items.len() >= 2 {
            let names = items[1..].iter().map(symbol_name).collect::<R<Vec<_>>>()?;
            return Ok(TypeRef::Either(names, e.span.clone()));
        }
        return err(&e.span, "expected a type name or `(either t1 t2 ...)`");
    }
    Ok(TypeRef::Named(symbol_name(e)?))
}

/// Parse `a b - t c - u d` (names or variables, per `want_var`).
fn parse_typed_list(items: &[SExpr], want_var: bool) -> R<Vec<Typed>> {
    let mut out: Vec<Typed> = Vec::new();
    let mut pending: Vec<Name> = Vec::new();
    let mut i = 0;
    while i < items.len() {
        let it = &items[i];
        if it.symbol() == Some("-") {
            let Some(t) = items.get(i + 1) else {
                return err(&it.span, "`-` must be followed by a type");
            };
            if pending.is_empty() {
                return err(&it.span, "`- type` with no names before it");
            }
            let ty = parse_type_ref(t)?;
            out.extend(pending.drain(..).map(|name| Typed {
                name,
                ty: ty.clone(),
            }));
            i += 2;
            continue;
        }
        pending.push(if want_var {
            var_name(it)?
        } else {
            symbol_name(it)?
        });
        i += 1;
    }
    out.extend(pending.into_iter().map(|name| Typed {
        name,
        ty: TypeRef::Object,
    }));
    Ok(out)
}

fn parse_parameters(e: &SExpr) -> R<Vec<Typed>> {
    match e.list() {
        Some(items) => parse_typed_list(items, true),
        None => err(&e.span, "expected a parameter list `(?x - type ...)`"),
    }
}

fn parse_predicate_decl(e: &SExpr) -> R<PredicateDecl> {
    match e.list() {
        Some([head, rest @ ..]) => Ok(PredicateDecl {
            name: symbol_name(head)?,
            params: parse_typed_list(rest, true)?,
            span: e.span.clone(),
        }),
        _ => err(
            &e.span,
            "expected a predicate declaration `(name ?x - type ...)`",
        ),
    }
}

fn parse_functions(items: &[SExpr]) -> R<Vec<FunctionDecl>> {
    let mut out: Vec<FunctionDecl> = Vec::new();
    let mut untyped_from = 0;
    let mut i = 0;
    while i < items.len() {
        let it = &items[i];
        if it.symbol() == Some("-") {
            let Some(t) = items.get(i + 1) else {
                return err(&it.span, "`-` must be followed by a return type");
            };
            let ty = symbol_name(t)?;
            if untyped_from == out.len() {
                return err(&it.span, "`- type` with no function declarations before it");
            }
            for f in &mut out[untyped_from..] {
                f.returns = Some(ty.clone());
            }
            untyped_from = out.len();
            i += 2;
            continue;
        }
        match it.list() {
            Some([head, rest @ ..]) => out.push(FunctionDecl {
                name: symbol_name(head)?,
                params: parse_typed_list(rest, true)?,
                returns: None,
                span: it.span.clone(),
            }),
            _ => {
                return err(
                    &it.span,
                    "expected a function declaration `(name ?x - type ...)`",
                )
            }
        }
        i += 1;
    }
    Ok(out)
}

/// `:key value :key value ...` as pairs; a key without a value is an error at the key.
fn keyword_values(items: &[SExpr]) -> R<Vec<(&SExpr, &SExpr)>> {
    let mut out = Vec::with_capacity(items.len() / 2);
    for pair in items.chunks(2) {
        match pair {
            [key, value] => out.push((key, value)),
            [key] => return err(&key.span, "keyword without a value"),
            _ => {}
        }
    }
    Ok(out)
}

fn parse_operator(kind: OperatorKind, items: &[SExpr], span: &Span) -> R<Operator> {
    let Some(name) = items.first() else {
        return err(span, format!("`:{}` needs a name", kind.keyword()));
    };
    let name = symbol_name(name)?;
    let mut params = Vec::new();
    let mut precondition = None;
    let mut effect = None;
    for (key, value) in keyword_values(&items[1..])? {
        match key.symbol() {
            Some(":parameters") => params = parse_parameters(value)?,
            Some(":precondition") => precondition = Some(parse_formula(value, 0)?),
            Some(":effect") => effect = Some(parse_effect(value, 0)?),
            _ => {
                return err(
                    &key.span,
                    "expected `:parameters`, `:precondition` or `:effect`",
                )
            }
        }
    }
    Ok(Operator {
        kind,
        name,
        params,
        precondition: precondition.unwrap_or_else(Formula::truth),
        effect: effect.unwrap_or_else(|| Effect::And(Vec::new(), Span::synthetic())),
        span: span.clone(),
    })
}

/// The parts of a conjunction: `(and a b ...)` → `[a, b, ...]`, `()` → `[]`, else `[e]`.
fn conjuncts(e: &SExpr) -> &[SExpr] {
    match e.list() {
        Some([]) => &[],
        Some([_, rest @ ..]) if e.head() == Some("and") => rest,
        _ => std::slice::from_ref(e),
    }
}

/// `(at start X)`, `(at end X)` or `(over all X)`: the time keyword and `X`.
fn timed_form(e: &SExpr) -> Option<(TimeSpec, &SExpr)> {
    match e.list()? {
        [a, b, x] => match (a.symbol()?, b.symbol()?) {
            ("at", "start") => Some((TimeSpec::AtStart, x)),
            ("at", "end") => Some((TimeSpec::AtEnd, x)),
            ("over", "all") => Some((TimeSpec::OverAll, x)),
            _ => None,
        },
        _ => None,
    }
}

fn parse_durative_action(items: &[SExpr], span: &Span) -> R<DurativeAction> {
    let Some(name) = items.first() else {
        return err(span, "`:durative-action` needs a name");
    };
    let mut da = DurativeAction {
        name: symbol_name(name)?,
        params: Vec::new(),
        duration: Vec::new(),
        condition: Vec::new(),
        effect: Vec::new(),
        span: span.clone(),
    };
    for (key, value) in keyword_values(&items[1..])? {
        match key.symbol() {
            Some(":parameters") => da.params = parse_parameters(value)?,
            Some(":duration") => {
                for c in conjuncts(value) {
                    da.duration.push(parse_duration_constraint(c)?);
                }
            }
            Some(":condition") => {
                for c in conjuncts(value) {
                    let Some((when, f)) = timed_form(c) else {
                        return err(
                            &c.span,
                            "expected `(at start F)`, `(over all F)` or `(at end F)` in a durative action's condition",
                        );
                    };
                    da.condition.push(TimedCondition {
                        when,
                        formula: parse_formula(f, 1)?,
                        span: c.span.clone(),
                    });
                }
            }
            Some(":effect") => {
                for c in conjuncts(value) {
                    da.effect.push(parse_timed_effect(c)?);
                }
            }
            _ => {
                return err(
                    &key.span,
                    "expected `:parameters`, `:duration`, `:condition` or `:effect`",
                )
            }
        }
    }
    Ok(da)
}

fn parse_duration_constraint(e: &SExpr) -> R<DurationConstraint> {
    let shape = "expected a duration constraint `(= ?duration EXPR)` (or `<=`, `<`, `>=`, `>`)";
    match e.list() {
        Some([op, var, value]) => {
            let Some(op) = op.symbol().and_then(cmp_op) else {
                return err(&op.span, shape);
            };
            if var.symbol() != Some("?duration") {
                return err(&var.span, "expected `?duration` as the constrained term");
            }
            Ok(DurationConstraint {
                op,
                value: parse_expr(value, 1)?,
                span: e.span.clone(),
            })
        }
        _ => err(&e.span, shape),
    }
}

fn parse_timed_effect(e: &SExpr) -> R<TimedEffect> {
    if let Some((when, x)) = timed_form(e) {
        let when = match when {
            TimeSpec::AtStart => EffectTime::AtStart,
            TimeSpec::AtEnd => EffectTime::AtEnd,
            TimeSpec::OverAll => {
                return err(
                    &e.span,
                    "`over all` is for conditions; a continuous effect is written `(increase (f) (* #t EXPR))` without a time keyword",
                )
            }
        };
        return Ok(TimedEffect {
            when,
            effect: parse_effect(x, 1)?,
            span: e.span.clone(),
        });
    }
    if matches!(e.head(), Some("increase" | "decrease")) {
        return Ok(TimedEffect {
            when: EffectTime::Continuous,
            effect: parse_effect(e, 1)?,
            span: e.span.clone(),
        });
    }
    err(
        &e.span,
        "expected `(at start E)`, `(at end E)` or a continuous `(increase|decrease (f) (* #t EXPR))` in a durative action's effect",
    )
}

/// ENHSP's `(:constraint NAME :parameters (...) :condition F)`.
fn parse_constraint(items: &[SExpr], span: &Span) -> R<GlobalConstraint> {
    let Some(name) = items.first() else {
        return err(span, "`:constraint` needs a name");
    };
    let name = symbol_name(name)?;
    let mut params = Vec::new();
    let mut condition = None;
    for (key, value) in keyword_values(&items[1..])? {
        match key.symbol() {
            Some(":parameters") => params = parse_parameters(value)?,
            Some(":condition") => condition = Some(parse_formula(value, 0)?),
            _ => return err(&key.span, "expected `:parameters` or `:condition`"),
        }
    }
    let Some(condition) = condition else {
        return err(span, "`:constraint` needs a `:condition`");
    };
    Ok(GlobalConstraint {
        name,
        params,
        condition,
        span: span.clone(),
    })
}

fn parse_domain_body(name: Name, sections: &[SExpr], span: &Span) -> R<Domain> {
    let mut d = Domain {
        name,
        requirements: None,
        types: Vec::new(),
        constants: Vec::new(),
        predicates: Vec::new(),
        functions: Vec::new(),
        operators: Vec::new(),
        durative_actions: Vec::new(),
        constraints: Vec::new(),
        dialect: DialectNotes::default(),
        span: span.clone(),
    };
    for s in sections {
        let (head, items) = section(s)?;
        match head {
            ":requirements" => {
                let flags = parse_requirements(items, &mut d.dialect)?;
                d.requirements.get_or_insert_with(Vec::new).extend(flags);
            }
            ":types" => d.types.extend(parse_typed_list(items, false)?),
            ":constants" => d.constants.extend(parse_typed_list(items, false)?),
            ":predicates" => {
                for p in items {
                    d.predicates.push(parse_predicate_decl(p)?);
                }
            }
            ":functions" => d.functions.extend(parse_functions(items)?),
            ":action" => d
                .operators
                .push(parse_operator(OperatorKind::Action, items, &s.span)?),
            ":process" => d
                .operators
                .push(parse_operator(OperatorKind::Process, items, &s.span)?),
            ":event" => d
                .operators
                .push(parse_operator(OperatorKind::Event, items, &s.span)?),
            ":durative-action" => d
                .durative_actions
                .push(parse_durative_action(items, &s.span)?),
            ":constraint" => d.constraints.push(parse_constraint(items, &s.span)?),
            ":derived" | ":constraints" => {
                return Err(Diagnostic::error(
                    ErrorKind::Unsupported,
                    &s.span,
                    format!(
                    "`{head}` is not supported (PDDL+ here means actions, durative actions, processes and events)"
                ),
                ))
            }
            _ => return err(&s.span, format!("unknown domain section `{head}`")),
        }
    }
    Ok(d)
}

fn parse_problem_body(name: Name, sections: &[SExpr], span: &Span) -> R<Problem> {
    let mut domain_name = None;
    let mut requirements = None;
    let mut objects = Vec::new();
    let mut init = Vec::new();
    let mut goal = None;
    let mut metric = None;
    let mut dialect = DialectNotes::default();
    for s in sections {
        let (head, items) = section(s)?;
        match head {
            ":domain" => match items {
                [n] => domain_name = Some(symbol_name(n)?),
                _ => return err(&s.span, "expected `(:domain NAME)`"),
            },
            ":requirements" => requirements
                .get_or_insert_with(Vec::new)
                .extend(parse_requirements(items, &mut dialect)?),
            ":objects" => objects.extend(parse_typed_list(items, false)?),
            ":init" => {
                for it in items {
                    init.extend(parse_init_item(it, &mut dialect)?);
                }
            }
            ":goal" => match items {
                [g] => goal = Some(parse_formula(g, 0)?),
                _ => return err(&s.span, "expected `(:goal FORMULA)`"),
            },
            ":metric" => match items {
                [dir, e] => {
                    let direction = match dir.symbol() {
                        Some("minimize") => Optimization::Minimize,
                        Some("maximize") => Optimization::Maximize,
                        _ => return err(&dir.span, "expected `minimize` or `maximize`"),
                    };
                    metric = Some(Metric {
                        direction,
                        expr: parse_expr(e, 0)?,
                        span: s.span.clone(),
                    });
                }
                _ => return err(&s.span, "expected `(:metric minimize|maximize EXPR)`"),
            },
            _ => return err(&s.span, format!("unknown problem section `{head}`")),
        }
    }
    let Some(domain_name) = domain_name else {
        return err(span, "problem has no `(:domain NAME)` section");
    };
    let Some(goal) = goal else {
        return err(span, "problem has no `(:goal ...)` section");
    };
    Ok(Problem {
        name,
        domain_name,
        requirements,
        objects,
        init,
        goal,
        metric,
        dialect,
        span: span.clone(),
    })
}

fn parse_ground_application(e: &SExpr) -> R<Application> {
    match e.list() {
        Some([head, args @ ..]) => Ok(Application {
            name: symbol_name(head)?,
            args: args
                .iter()
                .map(|a| symbol_name(a).map(Term::Const))
                .collect::<R<Vec<_>>>()?,
            span: e.span.clone(),
        }),
        _ => err(&e.span, "expected `(name object ...)`"),
    }
}

/// A ground application, or a bare name `f` for the 0-ary `(f)` (DiNo writes
/// `(= d_final 100)`).
fn parse_ground_fluent(e: &SExpr) -> R<Application> {
    if e.symbol().is_some() {
        return Ok(Application {
            name: symbol_name(e)?,
            args: Vec::new(),
            span: e.span.clone(),
        });
    }
    parse_ground_application(e)
}

/// One `:init` item; `None` for DiNo's redundant `(not (p o...))`, which is left out of the
/// model (the closed world makes it true anyway) and noted ([`Dialect::NegatedInit`]).
fn parse_init_item(e: &SExpr, notes: &mut DialectNotes) -> R<Option<InitItem>> {
    match e.head() {
        Some("=") => match e.list() {
            Some([_, f, v]) => {
                let Some(value) = v.number() else {
                    return err(&v.span, "expected a number as initial value");
                };
                Ok(Some(InitItem::Value(
                    parse_ground_fluent(f)?,
                    value,
                    e.span.clone(),
                )))
            }
            _ => err(&e.span, "expected `(= (function object ...) NUMBER)`"),
        },
        Some("not") => match e.list() {
            Some([_, a]) => {
                let atom = parse_ground_application(a)?;
                let written = format!("(not {})", super::print::application(&atom));
                notes.push(Dialect::NegatedInit, written, &e.span);
                Ok(None)
            }
            _ => err(&e.span, "expected `(not (predicate object ...))`"),
        },
        // `(at TIME LITERAL)`; a predicate named `at` (`(at truck depot)`) stays a fact.
        Some("at")
            if e.list()
                .is_some_and(|l| l.len() == 3 && l[1].number().is_some()) =>
        {
            let Some([_, t, lit]) = e.list() else {
                return err(&e.span, "expected `(at TIME (predicate object ...))`");
            };
            let Some(time) = t.number().filter(|v| *v >= 0.0) else {
                return err(&t.span, "expected a time ≥ 0 in a timed initial literal");
            };
            let (atom, positive) = match (lit.head(), lit.list()) {
                (Some("not"), Some([_, a])) => (parse_ground_application(a)?, false),
                _ => (parse_ground_application(lit)?, true),
            };
            Ok(Some(InitItem::Timed(time, atom, positive, e.span.clone())))
        }
        _ => Ok(Some(InitItem::Fact(parse_ground_application(e)?))),
    }
}

fn too_deep<T>(span: &Span) -> R<T> {
    Err(Diagnostic::error(
        ErrorKind::TooDeep,
        span,
        format!("nesting too deep (more than {MAX_DEPTH} levels)"),
    ))
}

fn parse_term(e: &SExpr) -> R<Term> {
    match e.symbol() {
        Some(s) if s.starts_with('?') => Ok(Term::Var(var_name(e)?)),
        Some(_) => Ok(Term::Const(symbol_name(e)?)),
        None => err(&e.span, "expected a variable or an object name"),
    }
}

fn parse_application(items: &[SExpr], span: &Span) -> R<Application> {
    let Some((head, args)) = items.split_first() else {
        return err(span, "expected `(name arg ...)`");
    };
    Ok(Application {
        name: symbol_name(head)?,
        args: args.iter().map(parse_term).collect::<R<Vec<_>>>()?,
        span: span.clone(),
    })
}

fn cmp_op(s: &str) -> Option<CmpOp> {
    Some(match s {
        "<" => CmpOp::Lt,
        "<=" => CmpOp::Le,
        "=" => CmpOp::Eq,
        ">=" => CmpOp::Ge,
        ">" => CmpOp::Gt,
        _ => return None,
    })
}

fn quantified<'a>(items: &'a [SExpr], span: &Span) -> R<(Vec<Typed>, &'a SExpr)> {
    match items {
        [_, vars, body] => Ok((parse_parameters(vars)?, body)),
        _ => err(span, "expected `(QUANTIFIER (?x - type ...) BODY)`"),
    }
}

/// Parse a formula; `depth` is the current nesting level.
fn parse_formula(e: &SExpr, depth: usize) -> R<Formula> {
    if depth > MAX_DEPTH {
        return too_deep(&e.span);
    }
    let Some(items) = e.list() else {
        return err(&e.span, "expected a formula in parentheses");
    };
    let span = &e.span;
    let Some(first) = items.first() else {
        return Ok(Formula::And(Vec::new(), span.clone()));
    };
    let Some(head) = first.symbol() else {
        return err(&first.span, "expected a predicate or connective name");
    };
    let sub = |x: &SExpr| parse_formula(x, depth + 1);
    match head {
        // Plain loops rather than iterator chains: fewer stack frames per nesting level.
        "and" | "or" => {
            let mut parts = Vec::with_capacity(items.len() - 1);
            for x in &items[1..] {
                parts.push(parse_formula(x, depth + 1)?);
            }
            Ok(if head == "and" {
                Formula::And(parts, span.clone())
            } else {
                Formula::Or(parts, span.clone())
            })
        }
        "not" => match items {
            [_, f] => Ok(Formula::Not(Box::new(sub(f)?), span.clone())),
            _ => err(span, "`not` takes exactly one formula"),
        },
        "imply" => match items {
            [_, a, b] => Ok(Formula::Imply(
                Box::new(sub(a)?),
                Box::new(sub(b)?),
                span.clone(),
            )),
            _ => err(span, "`imply` takes exactly two formulas"),
        },
        "exists" | "forall" => {
            let (vars, body) = quantified(items, span)?;
            let body = Box::new(sub(body)?);
            Ok(if head == "exists" {
                Formula::Exists(vars, body, span.clone())
            } else {
                Formula::Forall(vars, body, span.clone())
            })
        }
        _ => {
            if let Some(op) = cmp_op(head) {
                let [_, a, b] = items else {
                    return err(span, format!("`{head}` takes exactly two arguments"));
                };
                let is_term = |x: &SExpr| matches!(x.kind, SExprKind::Symbol(_));
                if op == CmpOp::Eq && is_term(a) && is_term(b) && a.symbol() != Some("#t") {
                    return Ok(Formula::Equal(parse_term(a)?, parse_term(b)?, span.clone()));
                }
                return Ok(Formula::Compare(
                    op,
                    parse_expr(a, depth + 1)?,
                    parse_expr(b, depth + 1)?,
                    span.clone(),
                ));
            }
            Ok(Formula::Atom(parse_application(items, span)?))
        }
    }
}

fn assign_op(s: &str) -> Option<AssignOp> {
    Some(match s {
        "assign" => AssignOp::Assign,
        "increase" => AssignOp::Increase,
        "decrease" => AssignOp::Decrease,
        "scale-up" => AssignOp::ScaleUp,
        "scale-down" => AssignOp::ScaleDown,
        _ => return None,
    })
}

/// Parse an effect; `depth` is the current nesting level.
fn parse_effect(e: &SExpr, depth: usize) -> R<Effect> {
    if depth > MAX_DEPTH {
        return too_deep(&e.span);
    }
    let Some(items) = e.list() else {
        return err(&e.span, "expected an effect in parentheses");
    };
    let span = &e.span;
    let Some(first) = items.first() else {
        return Ok(Effect::And(Vec::new(), span.clone()));
    };
    let Some(head) = first.symbol() else {
        return err(&first.span, "expected a predicate or effect keyword");
    };
    let sub = |x: &SExpr| parse_effect(x, depth + 1);
    match head {
        "and" => {
            let mut parts = Vec::with_capacity(items.len() - 1);
            for x in &items[1..] {
                parts.push(parse_effect(x, depth + 1)?);
            }
            Ok(Effect::And(parts, span.clone()))
        }
        "not" => match items {
            [_, a] => match a.list() {
                Some(inner) if a.head().is_some_and(|h| h != "not" && h != "and") => Ok(
                    Effect::Delete(parse_application(inner, &a.span)?, span.clone()),
                ),
                _ => err(&a.span, "`not` in an effect must wrap one atom `(p ...)`"),
            },
            _ => err(span, "`not` takes exactly one atom"),
        },
        "forall" => {
            let (vars, body) = quantified(items, span)?;
            Ok(Effect::Forall(vars, Box::new(sub(body)?), span.clone()))
        }
        "when" => match items {
            [_, c, body] => Ok(Effect::When(
                parse_formula(c, depth + 1)?,
                Box::new(sub(body)?),
                span.clone(),
            )),
            _ => err(span, "`when` takes a condition and an effect"),
        },
        _ => {
            if let Some(op) = assign_op(head) {
                let [_, target, value] = items else {
                    return err(span, format!("`{head}` takes a function and an expression"));
                };
                // A bare name is the 0-ary `(f)` (`(decrease soc ...)`); `check` warns.
                let target = match target.list() {
                    Some(t) => parse_application(t, &target.span)?,
                    None if target.symbol().is_some_and(|s| !s.starts_with('?')) => Application {
                        name: symbol_name(target)?,
                        args: Vec::new(),
                        span: target.span.clone(),
                    },
                    None => return err(&target.span, "expected a function application `(f ...)`"),
                };
                return Ok(Effect::Numeric(
                    op,
                    target,
                    parse_expr(value, depth + 1)?,
                    span.clone(),
                ));
            }
            Ok(Effect::Add(parse_application(items, span)?))
        }
    }
}

fn arith_op(s: &str) -> Option<ArithOp> {
    Some(match s {
        "+" => ArithOp::Add,
        "-" => ArithOp::Sub,
        "*" => ArithOp::Mul,
        "/" => ArithOp::Div,
        "^" => ArithOp::Pow,
        _ => return None,
    })
}

/// Parse a numeric expression; `depth` is the current nesting level.
fn parse_expr(e: &SExpr, depth: usize) -> R<Expr> {
    if depth > MAX_DEPTH {
        return too_deep(&e.span);
    }
    let span = &e.span;
    match &e.kind {
        SExprKind::Number(v) => Ok(Expr::Number(*v, span.clone())),
        SExprKind::Symbol(s) if s == "#t" => Ok(Expr::TimeDelta(span.clone())),
        SExprKind::Symbol(s) if s == "total-time" => Ok(Expr::TotalTime(span.clone())),
        SExprKind::Symbol(s) if s == "?duration" => Ok(Expr::Duration(span.clone())),
        // A bare name is the 0-ary fluent `(f)` (DiNo's descent writes `(/ ... q)`).
        SExprKind::Symbol(s) if !s.starts_with('?') && !s.starts_with(':') => {
            Ok(Expr::Fluent(Application {
                name: symbol_name(e)?,
                args: Vec::new(),
                span: span.clone(),
            }))
        }
        SExprKind::Symbol(s) => err(
            span,
            format!("expected a number, `#t`, `?duration` or `(function ...)`, found `{s}`"),
        ),
        SExprKind::List(items) => {
            let Some(first) = items.first() else {
                return err(span, "empty expression `()`");
            };
            let Some(head) = first.symbol() else {
                return err(&first.span, "expected an operator or function name");
            };
            if let Some(op) = arith_op(head) {
                let mut args = Vec::with_capacity(items.len() - 1);
                for x in &items[1..] {
                    args.push(parse_expr(x, depth + 1)?);
                }
                let min = match op {
                    ArithOp::Div | ArithOp::Pow => 2,
                    _ => 1,
                };
                if args.len() < min {
                    return err(span, format!("`{head}` needs at least {min} operand(s)"));
                }
                if op == ArithOp::Pow && args.len() > 2 {
                    return err(
                        span,
                        "`^` takes exactly a base and an exponent, as in `(^ (v) 2)`",
                    );
                }
                return Ok(Expr::Op(op, args, span.clone()));
            }
            if head == "total-time" && items.len() == 1 {
                return Ok(Expr::TotalTime(span.clone()));
            }
            Ok(Expr::Fluent(parse_application(items, span)?))
        }
    }
}

/// Read a file from disk and parse it. Files larger than [`sexpr::MAX_INPUT_BYTES`] are
/// refused before they are read.
pub fn load_file(path: &std::path::Path) -> R<PddlFile> {
    let name = path.display().to_string();
    let span = Span {
        file: std::sync::Arc::from(name.as_str()),
        line: 1,
        col: 1,
        start: 0,
        end: 0,
    };
    let meta = std::fs::metadata(path).map_err(|e| {
        Diagnostic::error(ErrorKind::Input, &span, format!("cannot read file: {e}"))
    })?;
    if meta.len() > sexpr::MAX_INPUT_BYTES as u64 {
        return Err(Diagnostic::error(
            ErrorKind::Input,
            &span,
            format!(
                "file too large: {} bytes (limit {} bytes)",
                meta.len(),
                sexpr::MAX_INPUT_BYTES
            ),
        ));
    }
    let bytes = std::fs::read(path).map_err(|e| {
        Diagnostic::error(ErrorKind::Input, &span, format!("cannot read file: {e}"))
    })?;
    parse_file(&bytes, &name)
}
