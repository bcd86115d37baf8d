//! Semantic checks on the typed model: names, arities, types, requirements, `#t` use.
//!
//! Owns the rules a parsed domain/problem must satisfy before grounding. It reports every
//! problem it finds as a [`Diagnostic`] at the span of the offending name, sorted by
//! position, and never stops at the first. Conventions (documented in docs/pddl.md): a
//! domain without a `:requirements` block may use every feature; with a block, using a
//! feature without its flag is a warning (published domains leave flags out: vending-machine
//! and cartpole use `not` undeclared) unless [`CheckOptions::strict_requirements`] is set.
//! A problem whose `(:domain X)` differs from the domain's name is a warning unless
//! [`CheckOptions::strict_domain_name`] is set. Each dialect construct
//! ([`super::dialect`]) met in a file is one warning at its first occurrence, an error
//! under [`CheckOptions::strict_dialect`].

use super::ast::*;
use super::dialect::{self, Dialect, DialectNotes};
use super::error::{Diagnostic, ErrorKind, Severity, Span};
use std::collections::{BTreeMap, BTreeSet, HashMap};

/// Options for the checks.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CheckOptions {
    /// Make a feature used without its `:requirements` flag an error.
    pub strict_requirements: bool,
    /// Make a problem naming another domain an error instead of a warning.
    pub strict_domain_name: bool,
    /// Make every dialect construct ([`Dialect`]) an error instead of a warning.
    pub strict_dialect: bool,
}

impl CheckOptions {
    /// Everything strict: standard PDDL+ only (`hydra-exp plan --strict`).
    pub fn strict() -> CheckOptions {
        CheckOptions {
            strict_requirements: true,
            strict_domain_name: true,
            strict_dialect: true,
        }
    }
}

/// True if any diagnostic is an error.
pub fn has_errors(diags: &[Diagnostic]) -> bool {
    diags.iter().any(|d| d.severity == Severity::Error)
}

/// Type hierarchy: type name → parent names (`object` is the implicit root).
#[derive(Debug, Clone, Default)]
pub struct TypeTable {
    parents: BTreeMap<String, Vec<String>>,
}

impl TypeTable {
    /// Build from a domain's `:types` (no validation; `check_domain` reports problems).
    pub fn new(domain: &Domain) -> TypeTable {
        let mut parents: BTreeMap<String, Vec<String>> = BTreeMap::new();
        for t in &domain.types {
            let ps = parents.entry(t.name.text.clone()).or_default();
            match &t.ty {
                TypeRef::Object => {}
                TypeRef::Named(n) => ps.push(n.text.clone()),
                TypeRef::Either(ns, _) => ps.extend(ns.iter().map(|n| n.text.clone())),
            }
        }
        TypeTable { parents }
    }

    /// Whether `name` is a declared type (or `object`).
    fn is_type(&self, name: &str) -> bool {
        name == "object" || self.parents.contains_key(name)
    }

    /// Whether `sub` equals `sup` or descends from it. Cycles terminate (visited set).
    fn is_subtype(&self, sub: &str, sup: &str) -> bool {
        if sup == "object" || sub == sup {
            return true;
        }
        let mut stack = vec![sub];
        let mut seen: Vec<&str> = Vec::new();
        while let Some(t) = stack.pop() {
            if t == sup {
                return true;
            }
            if seen.contains(&t) {
                continue;
            }
            seen.push(t);
            if let Some(ps) = self.parents.get(t) {
                stack.extend(ps.iter().map(String::as_str));
            }
        }
        false
    }

    /// Whether a value of type `have` may be used where `want` is expected: some
    /// alternative of `have` is a subtype of some alternative of `want`.
    pub fn compatible(&self, have: &TypeRef, want: &TypeRef) -> bool {
        let alts = |t: &TypeRef| -> Vec<String> {
            match t {
                TypeRef::Object => vec!["object".to_string()],
                TypeRef::Named(n) => vec![n.text.clone()],
                TypeRef::Either(ns, _) => ns.iter().map(|n| n.text.clone()).collect(),
            }
        };
        let w = alts(want);
        alts(have)
            .iter()
            .any(|h| w.iter().any(|x| self.is_subtype(h, x)))
    }
}

/// Where a formula or expression occurs (decides whether `#t`/`total-time` are allowed).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Ctx {
    Condition,
    Effect {
        process: bool,
    },
    /// The rate of a durative action's continuous effect (`#t` expected).
    Continuous,
    Metric,
}

struct Checker<'a> {
    domain: &'a Domain,
    types: TypeTable,
    predicates: HashMap<&'a str, &'a PredicateDecl>,
    functions: HashMap<&'a str, &'a FunctionDecl>,
    /// Constants of the domain plus (for problems) objects.
    objects: HashMap<&'a str, &'a TypeRef>,
    opts: CheckOptions,
    out: Vec<Diagnostic>,
    /// Whether `?duration` may appear here (inside a durative action, where it is known).
    duration_allowed: bool,
    /// Dialect constructs met: first place, text as written, count.
    dialect: BTreeMap<Dialect, (Span, String, usize)>,
}

fn type_name(t: &TypeRef) -> String {
    match t {
        TypeRef::Object => "object".to_string(),
        TypeRef::Named(n) => n.text.clone(),
        TypeRef::Either(ns, _) => {
            let v: Vec<&str> = ns.iter().map(|n| n.text.as_str()).collect();
            format!("(either {})", v.join(" "))
        }
    }
}

impl<'a> Checker<'a> {
    fn new(domain: &'a Domain, opts: CheckOptions) -> Checker<'a> {
        let mut c = Checker {
            domain,
            types: TypeTable::new(domain),
            predicates: HashMap::new(),
            functions: HashMap::new(),
            objects: HashMap::new(),
            opts,
            out: Vec::new(),
            duration_allowed: false,
            dialect: BTreeMap::new(),
        };
        for p in &domain.predicates {
            c.predicates.entry(p.name.text.as_str()).or_insert(p);
        }
        for f in &domain.functions {
            c.functions.entry(f.name.text.as_str()).or_insert(f);
        }
        for k in &domain.constants {
            c.objects.entry(k.name.text.as_str()).or_insert(&k.ty);
        }
        c
    }

    fn error(&mut self, kind: ErrorKind, span: &Span, msg: impl Into<String>) {
        self.out.push(Diagnostic::error(kind, span, msg));
    }

    /// Count one occurrence of a dialect construct (reported by [`Checker::report_dialect`]).
    fn note(&mut self, construct: Dialect, written: &str, span: &Span) {
        self.dialect
            .entry(construct)
            .or_insert_with(|| (span.clone(), written.to_string(), 0))
            .2 += 1;
    }

    /// One diagnostic per construct met, at its first occurrence (the reader's notes in
    /// `notes` and those counted while checking): a warning, or an error under
    /// [`CheckOptions::strict_dialect`].
    fn report_dialect(&mut self, notes: &DialectNotes) {
        for n in &notes.0 {
            self.note(n.construct, &n.written, &n.span);
        }
        for (construct, (span, written, count)) in std::mem::take(&mut self.dialect) {
            let msg = dialect::message(construct, &written, count);
            self.out.push(if self.opts.strict_dialect {
                Diagnostic::error(ErrorKind::Dialect, &span, msg)
            } else {
                Diagnostic::warning(ErrorKind::Dialect, &span, msg)
            });
        }
    }

    /// Records `name` in `seen`; a name seen before is a `Duplicate` error at its span:
    /// "duplicate {what} `name`{note}".
    fn first_use<'n>(
        &mut self,
        seen: &mut BTreeSet<&'n str>,
        name: &'n Name,
        what: &str,
        note: &str,
    ) {
        if !seen.insert(&name.text) {
            self.error(
                ErrorKind::Duplicate,
                &name.span,
                format!("duplicate {what} `{}`{note}", name.text),
            );
        }
    }

    /// Require one of `any_of` when a `:requirements` block exists: a warning, or an error
    /// under [`CheckOptions::strict_requirements`] (published domains often leave flags
    /// out, and the field's planners do not insist).
    fn need(&mut self, span: &Span, what: &str, any_of: &[Requirement]) {
        let Some(flags) = &self.domain.requirements else {
            return;
        };
        if flags.iter().any(|f| {
            any_of.contains(&f.requirement)
                || f.requirement == Requirement::Adl && adl_covers(any_of)
        }) {
            return;
        }
        let names: Vec<String> = any_of.iter().map(|r| format!(":{}", r.name())).collect();
        let msg = format!(
            "{what} needs requirement {} (not declared in `:requirements`)",
            names.join(" or ")
        );
        if !self.opts.strict_requirements {
            self.out
                .push(Diagnostic::warning(ErrorKind::Requirement, span, msg));
        } else {
            self.error(ErrorKind::Requirement, span, msg);
        }
    }

    fn check_type_ref(&mut self, t: &TypeRef) {
        match t {
            TypeRef::Object => {}
            TypeRef::Named(n) => {
                self.need(&n.span, "a `- type`", &[Requirement::Typing]);
                if !self.types.is_type(&n.text) {
                    self.error(
                        ErrorKind::Undefined,
                        &n.span,
                        format!("undefined type `{}`", n.text),
                    );
                }
            }
            TypeRef::Either(ns, span) => {
                self.need(span, "`either`", &[Requirement::Typing]);
                for n in ns {
                    if !self.types.is_type(&n.text) {
                        self.error(
                            ErrorKind::Undefined,
                            &n.span,
                            format!("undefined type `{}`", n.text),
                        );
                    }
                }
            }
        }
    }

    fn check_params(&mut self, params: &[Typed]) {
        for (i, p) in params.iter().enumerate() {
            self.check_type_ref(&p.ty);
            if params[..i].iter().any(|q| q.name.text == p.name.text) {
                self.error(
                    ErrorKind::Duplicate,
                    &p.name.span,
                    format!("duplicate parameter `{}`", p.name.text),
                );
            }
        }
    }

    fn check_domain(&mut self) {
        let d = self.domain;
        if let Some(flags) = &d.requirements {
            for f in flags {
                if !f.requirement.is_supported() {
                    self.out.push(Diagnostic::warning(
                        ErrorKind::Unsupported,
                        &f.span,
                        format!(
                            "requirement `:{}` is parsed but not supported by grounding or validation",
                            f.requirement.name()
                        ),
                    ));
                }
            }
        }
        // Types.
        let mut seen: HashMap<&str, &Span> = HashMap::new();
        for t in &d.types {
            if t.name.text == "object" || t.name.text == "number" {
                if t.name.text == "number" {
                    self.error(
                        ErrorKind::Duplicate,
                        &t.name.span,
                        "`number` is built in and cannot be declared as a type",
                    );
                }
            } else if seen.insert(&t.name.text, &t.name.span).is_some() {
                self.error(
                    ErrorKind::Duplicate,
                    &t.name.span,
                    format!("duplicate type `{}`", t.name.text),
                );
            }
            self.need(&t.name.span, "`:types`", &[Requirement::Typing]);
            self.check_type_ref(&t.ty);
        }
        for t in &d.types {
            let parents: Vec<&Name> = match &t.ty {
                TypeRef::Object => vec![],
                TypeRef::Named(n) => vec![n],
                TypeRef::Either(ns, _) => ns.iter().collect(),
            };
            if parents
                .iter()
                .any(|p| p.text != t.name.text && self.types.is_subtype(&p.text, &t.name.text))
                || parents.iter().any(|p| p.text == t.name.text)
            {
                self.error(
                    ErrorKind::Type,
                    &t.name.span,
                    format!("type `{}` is its own ancestor (cycle)", t.name.text),
                );
            }
        }
        // Constants.
        let mut seen = BTreeSet::new();
        for k in &d.constants {
            self.first_use(&mut seen, &k.name, "constant", "");
            self.check_type_ref(&k.ty);
        }
        // Predicates and functions.
        let mut seen = BTreeSet::new();
        for p in &d.predicates {
            self.first_use(&mut seen, &p.name, "predicate", "");
            self.check_params(&p.params);
        }
        let mut seen = BTreeSet::new();
        for f in &d.functions {
            self.first_use(&mut seen, &f.name, "function", "");
            self.need(
                &f.name.span,
                "a numeric function",
                &[Requirement::NumericFluents, Requirement::Fluents],
            );
            self.check_params(&f.params);
            if let Some(r) = &f.returns {
                if r.text != "number" {
                    self.error(
                        ErrorKind::Unsupported,
                        &r.span,
                        format!(
                            "function return type `{}` is not supported (only `number`)",
                            r.text
                        ),
                    );
                }
            }
        }
        // Operators (durative actions share their namespace).
        let mut seen = BTreeSet::new();
        for da in &d.durative_actions {
            self.first_use(&mut seen, &da.name, "durative action", "");
            self.check_durative(da);
        }
        for op in &d.operators {
            self.first_use(
                &mut seen,
                &op.name,
                "operator name",
                " (actions, processes and events share one namespace)",
            );
            match op.kind {
                OperatorKind::Action => {}
                OperatorKind::Process => self.need(
                    &op.name.span,
                    "a process",
                    &[Requirement::Processes, Requirement::Time],
                ),
                OperatorKind::Event => self.need(
                    &op.name.span,
                    "an event",
                    &[Requirement::Events, Requirement::Time],
                ),
            }
            self.check_params(&op.params);
            let scope: Vec<&Typed> = op.params.iter().collect();
            self.formula(&op.precondition, &scope, Ctx::Condition);
            self.effect(&op.effect, &scope, op.kind == OperatorKind::Process);
        }
        let mut seen = BTreeSet::new();
        for c in &d.constraints {
            self.first_use(&mut seen, &c.name, "constraint", "");
            self.note(
                Dialect::GlobalConstraint,
                &format!("(:constraint {} …)", c.name.text),
                &c.span,
            );
            self.check_params(&c.params);
            let scope: Vec<&Typed> = c.params.iter().collect();
            self.formula(&c.condition, &scope, Ctx::Condition);
        }
        self.report_dialect(&d.dialect);
    }

    /// A durative action: requirements, `?duration` placement, continuous effects.
    fn check_durative(&mut self, da: &DurativeAction) {
        use Requirement as Q;
        self.need(&da.name.span, "a durative action", &[Q::DurativeActions]);
        self.check_params(&da.params);
        let scope: Vec<&Typed> = da.params.iter().collect();
        let fixed = da.duration.iter().any(|c| c.op == CmpOp::Eq);
        for c in &da.duration {
            if c.op != CmpOp::Eq {
                self.need(&c.span, "a duration inequality", &[Q::DurationInequalities]);
            }
            self.expr(&c.value, &scope, Ctx::Condition);
        }
        for c in &da.condition {
            self.duration_allowed = fixed || c.when == TimeSpec::AtEnd;
            self.formula(&c.formula, &scope, Ctx::Condition);
        }
        for e in &da.effect {
            self.duration_allowed = fixed || e.when == EffectTime::AtEnd;
            match (e.when, &e.effect) {
                (EffectTime::Continuous, Effect::Numeric(op, target, value, s)) => {
                    self.need(
                        s,
                        "a continuous effect",
                        &[Q::ContinuousEffects, Q::Time, Q::DurativeActions],
                    );
                    if !matches!(op, AssignOp::Increase | AssignOp::Decrease) {
                        self.error(
                            ErrorKind::Misplaced,
                            s,
                            "a continuous effect must be `increase` or `decrease`",
                        );
                    }
                    if !super::durative::mentions_time_delta(value) {
                        self.error(
                            ErrorKind::Misplaced,
                            value.span(),
                            "a continuous effect's rate must be proportional to `#t`, as in `(* #t 2)`",
                        );
                    }
                    self.fluent(target, &scope);
                    self.expr(value, &scope, Ctx::Continuous);
                }
                (EffectTime::Continuous, other) => self.error(
                    ErrorKind::Misplaced,
                    other.span(),
                    "expected `(at start E)`, `(at end E)` or a continuous `increase`/`decrease`",
                ),
                (_, eff) => self.effect(eff, &scope, false),
            }
        }
        self.duration_allowed = false;
    }

    fn check_args(
        &mut self,
        what: &str,
        decl_params: &[Typed],
        app: &Application,
        scope: &[&Typed],
    ) {
        if decl_params.len() != app.args.len() {
            self.error(
                ErrorKind::Arity,
                &app.name.span,
                format!(
                    "{what} `{}` takes {} argument(s), given {}",
                    app.name.text,
                    decl_params.len(),
                    app.args.len()
                ),
            );
            return;
        }
        for (arg, param) in app.args.iter().zip(decl_params) {
            let have = self.term_type(arg, scope);
            if let Some(have) = have {
                if !self.types.compatible(&have, &param.ty) {
                    self.error(
                        ErrorKind::Type,
                        &arg.name().span,
                        format!(
                            "`{}` has type `{}` but {what} `{}` expects `{}` here",
                            arg.name().text,
                            type_name(&have),
                            app.name.text,
                            type_name(&param.ty)
                        ),
                    );
                }
            }
        }
    }

    /// The type of a term, or `None` (after reporting) if it is undefined.
    fn term_type(&mut self, t: &Term, scope: &[&Typed]) -> Option<TypeRef> {
        match t {
            Term::Var(n) => match scope.iter().rev().find(|p| p.name.text == n.text) {
                Some(p) => Some(p.ty.clone()),
                None => {
                    self.error(
                        ErrorKind::Undefined,
                        &n.span,
                        format!("undefined variable `{}`", n.text),
                    );
                    None
                }
            },
            Term::Const(n) => match self.objects.get(n.text.as_str()) {
                Some(ty) => Some((*ty).clone()),
                None => {
                    // `(= soc cap)` with two bare names reads as object equality: say how
                    // to compare the functions' values instead.
                    let hint = match self.functions.get(n.text.as_str()) {
                        Some(f) if f.params.is_empty() => format!(
                            " (`{0}` is a function: compare its value as `({0})`)",
                            n.text
                        ),
                        _ => String::new(),
                    };
                    self.error(
                        ErrorKind::Undefined,
                        &n.span,
                        format!("undefined object or constant `{}`{hint}", n.text),
                    );
                    None
                }
            },
        }
    }

    fn atom(&mut self, a: &Application, scope: &[&Typed]) {
        match self.predicates.get(a.name.text.as_str()).copied() {
            Some(decl) => self.check_args("predicate", &decl.params, a, scope),
            None => self.error(
                ErrorKind::Undefined,
                &a.name.span,
                format!("undefined predicate `{}`", a.name.text),
            ),
        }
    }

    fn fluent(&mut self, a: &Application, scope: &[&Typed]) {
        // Written `f` rather than `(f)`: the application starts where its name does.
        if a.args.is_empty() && a.span.line > 0 && a.span.start == a.name.span.start {
            self.note(Dialect::BareFunction, &a.name.text, &a.span);
        }
        match self.functions.get(a.name.text.as_str()).copied() {
            Some(decl) => self.check_args("function", &decl.params, a, scope),
            None => self.error(
                ErrorKind::Undefined,
                &a.name.span,
                format!("undefined function `{}`", a.name.text),
            ),
        }
    }

    fn formula(&mut self, f: &Formula, scope: &[&Typed], ctx: Ctx) {
        use Requirement as Q;
        match f {
            Formula::And(fs, _) => fs.iter().for_each(|g| self.formula(g, scope, ctx)),
            Formula::Or(fs, s) => {
                self.need(s, "`or`", &[Q::DisjunctivePreconditions]);
                fs.iter().for_each(|g| self.formula(g, scope, ctx));
            }
            Formula::Not(g, s) => {
                self.need(
                    s,
                    "`not` in a condition",
                    &[Q::NegativePreconditions, Q::DisjunctivePreconditions],
                );
                self.formula(g, scope, ctx);
            }
            Formula::Imply(a, b, s) => {
                self.need(s, "`imply`", &[Q::DisjunctivePreconditions]);
                self.formula(a, scope, ctx);
                self.formula(b, scope, ctx);
            }
            Formula::Exists(vars, body, s) | Formula::Forall(vars, body, s) => {
                if matches!(f, Formula::Exists(..)) {
                    self.need(
                        s,
                        "`exists`",
                        &[Q::ExistentialPreconditions, Q::QuantifiedPreconditions],
                    );
                } else {
                    self.need(
                        s,
                        "`forall` in a condition",
                        &[Q::UniversalPreconditions, Q::QuantifiedPreconditions],
                    );
                }
                self.check_params(vars);
                let mut inner: Vec<&Typed> = scope.to_vec();
                inner.extend(vars.iter());
                self.formula(body, &inner, ctx);
            }
            Formula::Atom(a) => self.atom(a, scope),
            Formula::Equal(a, b, s) => {
                self.need(s, "object equality `=`", &[Q::Equality]);
                self.term_type(a, scope);
                self.term_type(b, scope);
            }
            Formula::Compare(_, a, b, s) => {
                self.need(s, "a numeric comparison", &[Q::NumericFluents, Q::Fluents]);
                self.expr(a, scope, ctx);
                self.expr(b, scope, ctx);
            }
        }
    }

    fn effect(&mut self, e: &Effect, scope: &[&Typed], process: bool) {
        use Requirement as Q;
        match e {
            Effect::And(es, _) => es.iter().for_each(|x| self.effect(x, scope, process)),
            Effect::Add(a) | Effect::Delete(a, _) => self.atom(a, scope),
            Effect::Forall(vars, body, s) => {
                self.need(s, "`forall` in an effect", &[Q::ConditionalEffects]);
                self.check_params(vars);
                let mut inner: Vec<&Typed> = scope.to_vec();
                inner.extend(vars.iter());
                self.effect(body, &inner, process);
            }
            Effect::When(c, body, s) => {
                self.need(s, "`when`", &[Q::ConditionalEffects]);
                self.formula(c, scope, Ctx::Condition);
                self.effect(body, scope, process);
            }
            Effect::Numeric(_, target, value, s) => {
                self.need(s, "a numeric effect", &[Q::NumericFluents, Q::Fluents]);
                self.fluent(target, scope);
                self.expr(value, scope, Ctx::Effect { process });
            }
        }
    }

    fn expr(&mut self, e: &Expr, scope: &[&Typed], ctx: Ctx) {
        match e {
            Expr::Number(..) => {}
            Expr::Fluent(a) => self.fluent(a, scope),
            Expr::Op(op, args, s) => {
                if *op == ArithOp::Pow {
                    self.note(Dialect::Power, &super::print::expr(e), s);
                }
                args.iter().for_each(|x| self.expr(x, scope, ctx));
            }
            Expr::TimeDelta(s) => match ctx {
                Ctx::Continuous => {}
                Ctx::Effect { process: true } => self.need(
                    s,
                    "`#t`",
                    &[
                        Requirement::Time,
                        Requirement::ContinuousEffects,
                        Requirement::Processes,
                    ]),
                _ => self.error(
                    ErrorKind::Misplaced,
                    s,
                    "`#t` may only appear in the effect of a process or a continuous effect of a durative action",
                ),
            },
            Expr::Duration(s) => {
                if !self.duration_allowed {
                    self.error(
                        ErrorKind::Misplaced,
                        s,
                        "`?duration` may only appear in a durative action's conditions and effects (outside `at end`, only when the duration is fixed by `(= ?duration EXPR)`)",
                    );
                }
            }
            Expr::TotalTime(s) => {
                if ctx != Ctx::Metric {
                    self.error(
                        ErrorKind::Misplaced,
                        s,
                        "`total-time` may only appear in a metric",
                    );
                }
            }
        }
    }

    fn check_problem(&mut self, p: &'a Problem) {
        if p.domain_name.text != self.domain.name.text {
            let msg = format!(
                "problem names domain `{}` but the domain is `{}`",
                p.domain_name.text, self.domain.name.text
            );
            if self.opts.strict_domain_name {
                self.error(ErrorKind::Mismatch, &p.domain_name.span, msg);
            } else {
                self.out.push(Diagnostic::warning(
                    ErrorKind::Mismatch,
                    &p.domain_name.span,
                    msg,
                ));
            }
        }
        if let Some(flags) = &p.requirements {
            for f in flags {
                if !f.requirement.is_supported() {
                    self.out.push(Diagnostic::warning(
                        ErrorKind::Unsupported,
                        &f.span,
                        format!("requirement `:{}` is not supported", f.requirement.name()),
                    ));
                }
            }
        }
        for o in &p.objects {
            self.check_type_ref(&o.ty);
            if self.objects.contains_key(o.name.text.as_str()) {
                self.error(
                    ErrorKind::Duplicate,
                    &o.name.span,
                    format!(
                        "duplicate object `{}` (or clash with a domain constant)",
                        o.name.text
                    ),
                );
            } else {
                self.objects.insert(&o.name.text, &o.ty);
            }
        }
        let mut values: BTreeMap<String, ()> = BTreeMap::new();
        for it in &p.init {
            match it {
                InitItem::Fact(a) => self.atom(a, &[]),
                InitItem::Timed(_, a, _, s) => {
                    self.atom(a, &[]);
                    self.need(
                        s,
                        "a timed initial literal",
                        &[Requirement::TimedInitialLiterals],
                    );
                }
                InitItem::Value(a, _, _) => {
                    self.fluent(a, &[]);
                    let key = super::print::application(a);
                    if values.insert(key.clone(), ()).is_some() {
                        self.error(
                            ErrorKind::Duplicate,
                            &a.span,
                            format!("initial value of `{key}` given twice"),
                        );
                    }
                }
            }
        }
        self.formula(&p.goal, &[], Ctx::Condition);
        if let Some(m) = &p.metric {
            self.expr(&m.expr, &[], Ctx::Metric);
        }
        self.report_dialect(&p.dialect);
    }
}

/// `:adl` implies strips, typing, negative/disjunctive preconditions, equality, quantified
/// preconditions and conditional effects.
fn adl_covers(any_of: &[Requirement]) -> bool {
    use Requirement as Q;
    any_of.iter().any(|r| {
        matches!(
            r,
            Q::Strips
                | Q::Typing
                | Q::NegativePreconditions
                | Q::DisjunctivePreconditions
                | Q::Equality
                | Q::ExistentialPreconditions
                | Q::UniversalPreconditions
                | Q::QuantifiedPreconditions
                | Q::ConditionalEffects
        )
    })
}

fn sorted(mut v: Vec<Diagnostic>) -> Vec<Diagnostic> {
    v.sort_by(|a, b| {
        (&*a.span.file, a.span.start, a.span.end).cmp(&(&*b.span.file, b.span.start, b.span.end))
    });
    v
}

/// Check a domain on its own. Returns all diagnostics (errors and warnings), by position.
pub fn check_domain(domain: &Domain, opts: CheckOptions) -> Vec<Diagnostic> {
    let mut c = Checker::new(domain, opts);
    c.check_domain();
    sorted(c.out)
}

/// Check a problem against its domain (the domain itself is not re-checked).
pub fn check_problem(domain: &Domain, problem: &Problem, opts: CheckOptions) -> Vec<Diagnostic> {
    let mut c = Checker::new(domain, opts);
    c.check_problem(problem);
    sorted(c.out)
}
