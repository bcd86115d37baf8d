//! Typed model of PDDL+ domains and problems.
//!
//! Owns the data types only; building them is `parse`'s job, judging them `check`'s.
//! Invariants: every name is lower-case; every node that came from text keeps its
//! [`Span`]; spans never affect equality (see [`Span`]), so `PartialEq` is structural and
//! `parse(print(m)) == m` can be tested. Variables keep their leading `?`. Nesting depth of
//! formulas, effects and expressions is bounded by `parse::MAX_DEPTH`, which keeps every
//! recursive walk over this model shallow.

use super::dialect::DialectNotes;
use super::error::Span;

/// A lower-cased name with the place it was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Name {
    /// Lower-cased text (variables include the `?`).
    pub text: String,
    /// Where it was written.
    pub span: Span,
}

impl Name {
    /// A name without a source position.
    pub fn new(text: impl Into<String>) -> Name {
        Name {
            text: text.into(),
            span: Span::synthetic(),
        }
    }
}

/// A `:requirements` flag.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[allow(missing_docs)]
pub enum Requirement {
    Strips,
    Typing,
    NegativePreconditions,
    DisjunctivePreconditions,
    Equality,
    ExistentialPreconditions,
    UniversalPreconditions,
    QuantifiedPreconditions,
    ConditionalEffects,
    NumericFluents,
    Fluents,
    ObjectFluents,
    Time,
    Processes,
    Events,
    ContinuousEffects,
    Adl,
    ActionCosts,
    /// Durative actions (compiled by `durative`).
    DurativeActions,
    /// Duration constraints other than `=`.
    DurationInequalities,
    /// `(at t literal)` in `:init` (compiled by `durative`).
    TimedInitialLiterals,
    /// Parsed, unsupported.
    DerivedPredicates,
    /// Parsed, unsupported.
    Preferences,
    /// Parsed, unsupported.
    Constraints,
}

impl Requirement {
    /// All flags with their PDDL spelling (without the colon).
    pub const ALL: [(Requirement, &'static str); 24] = [
        (Requirement::Strips, "strips"),
        (Requirement::Typing, "typing"),
        (Requirement::NegativePreconditions, "negative-preconditions"),
        (
            Requirement::DisjunctivePreconditions,
            "disjunctive-preconditions",
        ),
        (Requirement::Equality, "equality"),
        (
            Requirement::ExistentialPreconditions,
            "existential-preconditions",
        ),
        (
            Requirement::UniversalPreconditions,
            "universal-preconditions",
        ),
        (
            Requirement::QuantifiedPreconditions,
            "quantified-preconditions",
        ),
        (Requirement::ConditionalEffects, "conditional-effects"),
        (Requirement::NumericFluents, "numeric-fluents"),
        (Requirement::Fluents, "fluents"),
        (Requirement::ObjectFluents, "object-fluents"),
        (Requirement::Time, "time"),
        (Requirement::Processes, "processes"),
        (Requirement::Events, "events"),
        (Requirement::ContinuousEffects, "continuous-effects"),
        (Requirement::Adl, "adl"),
        (Requirement::ActionCosts, "action-costs"),
        (Requirement::DurativeActions, "durative-actions"),
        (Requirement::DurationInequalities, "duration-inequalities"),
        (Requirement::TimedInitialLiterals, "timed-initial-literals"),
        (Requirement::DerivedPredicates, "derived-predicates"),
        (Requirement::Preferences, "preferences"),
        (Requirement::Constraints, "constraints"),
    ];

    /// Look a flag up by its spelling without the colon (lower case).
    pub fn from_name(s: &str) -> Option<Requirement> {
        Self::ALL.iter().find(|(_, n)| *n == s).map(|(r, _)| *r)
    }

    /// PDDL spelling without the colon.
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(r, _)| *r == self)
            .map_or("?", |(_, n)| n)
    }

    /// Whether grounding and validation handle what this flag enables.
    pub fn is_supported(self) -> bool {
        !matches!(
            self,
            Requirement::DerivedPredicates
                | Requirement::Preferences
                | Requirement::Constraints
                | Requirement::ObjectFluents
        )
    }
}

/// A declared `:requirements` flag at its position.
#[derive(Debug, Clone, PartialEq)]
pub struct RequirementFlag {
    /// The flag.
    pub requirement: Requirement,
    /// Where it was written.
    pub span: Span,
}

/// The type of a parameter, object or constant.
#[derive(Debug, Clone, PartialEq)]
pub enum TypeRef {
    /// No `- type` given: the root type `object`.
    Object,
    /// `- t` (including an explicit `- object`).
    Named(Name),
    /// `- (either t1 t2 ...)`.
    Either(Vec<Name>, Span),
}

/// A name with its declared type (`?x - t`, `obj - t`, or a type with its parent).
#[derive(Debug, Clone, PartialEq)]
pub struct Typed {
    /// The declared name.
    pub name: Name,
    /// Its type.
    pub ty: TypeRef,
}

/// A predicate declaration `(p ?x - t ...)`.
#[derive(Debug, Clone, PartialEq)]
pub struct PredicateDecl {
    /// Predicate name.
    pub name: Name,
    /// Parameters.
    pub params: Vec<Typed>,
    /// Whole declaration.
    pub span: Span,
}

/// A function declaration `(f ?x - t ...) [- number]`.
#[derive(Debug, Clone, PartialEq)]
pub struct FunctionDecl {
    /// Function name.
    pub name: Name,
    /// Parameters (typed or untyped).
    pub params: Vec<Typed>,
    /// Declared return type (`number`), if written.
    pub returns: Option<Name>,
    /// Whole declaration.
    pub span: Span,
}

/// A term: a variable or an object/constant name.
#[derive(Debug, Clone, PartialEq)]
pub enum Term {
    /// `?x`.
    Var(Name),
    /// An object or constant.
    Const(Name),
}

impl Term {
    /// The underlying name.
    pub fn name(&self) -> &Name {
        match self {
            Term::Var(n) | Term::Const(n) => n,
        }
    }
}

/// An application `(p t1 ... tn)` of a predicate or function.
#[derive(Debug, Clone, PartialEq)]
pub struct Application {
    /// Predicate or function name.
    pub name: Name,
    /// Arguments.
    pub args: Vec<Term>,
    /// Whole application.
    pub span: Span,
}

/// Numeric comparison operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum CmpOp {
    Lt,
    Le,
    Eq,
    Ge,
    Gt,
}

impl CmpOp {
    /// PDDL spelling.
    pub fn symbol(self) -> &'static str {
        match self {
            CmpOp::Lt => "<",
            CmpOp::Le => "<=",
            CmpOp::Eq => "=",
            CmpOp::Ge => ">=",
            CmpOp::Gt => ">",
        }
    }
}

/// Arithmetic operators. `Sub` with one operand is unary minus; `Add`/`Mul` are n-ary;
/// `(- a b c)` is `a - (b + c)` and `(/ a b c)` is `a / (b * c)`; `Pow` (ENHSP's `^`)
/// takes exactly a base and an exponent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum ArithOp {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
}

impl ArithOp {
    /// PDDL spelling.
    pub fn symbol(self) -> &'static str {
        match self {
            ArithOp::Add => "+",
            ArithOp::Sub => "-",
            ArithOp::Mul => "*",
            ArithOp::Div => "/",
            ArithOp::Pow => "^",
        }
    }
}

/// A numeric expression.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    /// A literal.
    Number(f64, Span),
    /// A function application `(f t...)`.
    Fluent(Application),
    /// An arithmetic operation.
    Op(ArithOp, Vec<Expr>, Span),
    /// `#t`: the elapsed time in a process effect.
    TimeDelta(Span),
    /// `total-time` (only meaningful in a metric).
    TotalTime(Span),
    /// `?duration`: the duration of the durative action it appears in.
    Duration(Span),
}

impl Expr {
    /// Where the expression was written.
    pub fn span(&self) -> &Span {
        match self {
            Expr::Number(_, s)
            | Expr::Op(_, _, s)
            | Expr::TimeDelta(s)
            | Expr::TotalTime(s)
            | Expr::Duration(s) => s,
            Expr::Fluent(a) => &a.span,
        }
    }
}

/// A logical formula (precondition, goal, `when` condition).
#[derive(Debug, Clone, PartialEq)]
pub enum Formula {
    /// Conjunction; empty is true.
    And(Vec<Formula>, Span),
    /// Disjunction; empty is false.
    Or(Vec<Formula>, Span),
    /// Negation.
    Not(Box<Formula>, Span),
    /// Implication.
    Imply(Box<Formula>, Box<Formula>, Span),
    /// Existential quantification.
    Exists(Vec<Typed>, Box<Formula>, Span),
    /// Universal quantification.
    Forall(Vec<Typed>, Box<Formula>, Span),
    /// A predicate atom.
    Atom(Application),
    /// Object equality `(= t1 t2)`.
    Equal(Term, Term, Span),
    /// Numeric comparison.
    Compare(CmpOp, Expr, Expr, Span),
}

impl Formula {
    /// Where the formula was written.
    pub fn span(&self) -> &Span {
        match self {
            Formula::And(_, s)
            | Formula::Or(_, s)
            | Formula::Not(_, s)
            | Formula::Imply(_, _, s)
            | Formula::Exists(_, _, s)
            | Formula::Forall(_, _, s)
            | Formula::Equal(_, _, s)
            | Formula::Compare(_, _, _, s) => s,
            Formula::Atom(a) => &a.span,
        }
    }

    /// The always-true formula `(and)`.
    pub fn truth() -> Formula {
        Formula::And(Vec::new(), Span::synthetic())
    }
}

/// Numeric effect operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum AssignOp {
    Assign,
    Increase,
    Decrease,
    ScaleUp,
    ScaleDown,
}

impl AssignOp {
    /// PDDL spelling.
    pub fn symbol(self) -> &'static str {
        match self {
            AssignOp::Assign => "assign",
            AssignOp::Increase => "increase",
            AssignOp::Decrease => "decrease",
            AssignOp::ScaleUp => "scale-up",
            AssignOp::ScaleDown => "scale-down",
        }
    }
}

/// An effect.
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    /// Conjunction of effects; empty is no effect.
    And(Vec<Effect>, Span),
    /// Make an atom true.
    Add(Application),
    /// Make an atom false (`(not (p ...))`).
    Delete(Application, Span),
    /// Universal effect.
    Forall(Vec<Typed>, Box<Effect>, Span),
    /// Conditional effect.
    When(Formula, Box<Effect>, Span),
    /// Numeric update `(op (f ...) expr)`.
    Numeric(AssignOp, Application, Expr, Span),
}

impl Effect {
    /// Where the effect was written.
    pub fn span(&self) -> &Span {
        match self {
            Effect::And(_, s)
            | Effect::Delete(_, s)
            | Effect::Forall(_, _, s)
            | Effect::When(_, _, s)
            | Effect::Numeric(_, _, _, s) => s,
            Effect::Add(a) => &a.span,
        }
    }
}

/// Which kind of operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum OperatorKind {
    /// Chosen by the agent; instantaneous.
    Action,
    /// Runs while its precondition holds; effects may use `#t`.
    Process,
    /// Fires as soon as its precondition holds.
    Event,
}

impl OperatorKind {
    /// PDDL keyword without the colon.
    pub fn keyword(self) -> &'static str {
        match self {
            OperatorKind::Action => "action",
            OperatorKind::Process => "process",
            OperatorKind::Event => "event",
        }
    }
}

/// An action, process or event.
#[derive(Debug, Clone, PartialEq)]
pub struct Operator {
    /// Action, process or event.
    pub kind: OperatorKind,
    /// The declared name, with its span in the source.
    pub name: Name,
    /// Parameters.
    pub params: Vec<Typed>,
    /// Precondition (`(and)` if absent or `()`).
    pub precondition: Formula,
    /// Effect (`(and)` if absent).
    pub effect: Effect,
    /// Whole definition.
    pub span: Span,
}

/// When a condition of a durative action must hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum TimeSpec {
    /// `(at start F)`: in the state before the start happening.
    AtStart,
    /// `(over all F)`: while the action runs.
    OverAll,
    /// `(at end F)`: in the state before the end happening.
    AtEnd,
}

impl TimeSpec {
    /// PDDL spelling (`at start`, `over all`, `at end`).
    pub fn keyword(self) -> &'static str {
        match self {
            TimeSpec::AtStart => "at start",
            TimeSpec::OverAll => "over all",
            TimeSpec::AtEnd => "at end",
        }
    }
}

/// One timed condition of a durative action.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedCondition {
    /// When it must hold.
    pub when: TimeSpec,
    /// What must hold.
    pub formula: Formula,
    /// The whole `(at start ...)` form.
    pub span: Span,
}

/// When an effect of a durative action happens.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum EffectTime {
    /// `(at start E)`.
    AtStart,
    /// `(at end E)`.
    AtEnd,
    /// A continuous `increase`/`decrease` with `#t`, active while the action runs.
    Continuous,
}

/// One timed effect of a durative action.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedEffect {
    /// When it happens.
    pub when: EffectTime,
    /// The effect (for [`EffectTime::Continuous`], one `increase`/`decrease`).
    pub effect: Effect,
    /// The whole form as written.
    pub span: Span,
}

/// A duration constraint `(op ?duration expr)`; `expr` is evaluated at the start.
#[derive(Debug, Clone, PartialEq)]
pub struct DurationConstraint {
    /// `=`, `<=`, `<`, `>=` or `>`.
    pub op: CmpOp,
    /// The bound.
    pub value: Expr,
    /// The whole constraint.
    pub span: Span,
}

/// A `:durative-action` (PDDL 2.1 level 3-4).
#[derive(Debug, Clone, PartialEq)]
pub struct DurativeAction {
    /// The declared name, with its span in the source.
    pub name: Name,
    /// Parameters.
    pub params: Vec<Typed>,
    /// Conjunction of duration constraints (empty: any duration ≥ 0).
    pub duration: Vec<DurationConstraint>,
    /// Conjunction of timed conditions.
    pub condition: Vec<TimedCondition>,
    /// Conjunction of timed and continuous effects.
    pub effect: Vec<TimedEffect>,
    /// Whole definition.
    pub span: Span,
}

/// ENHSP's global state constraint `(:constraint NAME :parameters (...) :condition F)`:
/// every grounding of `condition` must hold in every state of a plan (the initial state,
/// after each happening and its events, after each time step).
#[derive(Debug, Clone, PartialEq)]
pub struct GlobalConstraint {
    /// The constraint's name.
    pub name: Name,
    /// Parameters it is grounded over.
    pub params: Vec<Typed>,
    /// What must hold.
    pub condition: Formula,
    /// Whole definition.
    pub span: Span,
}

/// A PDDL+ domain.
#[derive(Debug, Clone, PartialEq)]
pub struct Domain {
    /// Domain name.
    pub name: Name,
    /// `None` when the file has no `:requirements` block (then every feature is allowed).
    pub requirements: Option<Vec<RequirementFlag>>,
    /// Declared types with their parents (`Object` parent if none given).
    pub types: Vec<Typed>,
    /// Domain constants.
    pub constants: Vec<Typed>,
    /// Predicates.
    pub predicates: Vec<PredicateDecl>,
    /// Functions.
    pub functions: Vec<FunctionDecl>,
    /// Actions, processes and events in file order.
    pub operators: Vec<Operator>,
    /// Durative actions in file order (they share the operators' namespace).
    pub durative_actions: Vec<DurativeAction>,
    /// ENHSP global state constraints, in file order.
    pub constraints: Vec<GlobalConstraint>,
    /// Dialect constructs met while reading (never affect equality).
    pub dialect: DialectNotes,
    /// Whole file.
    pub span: Span,
}

impl Domain {
    /// Operators of one kind, in file order.
    pub fn operators_of(&self, kind: OperatorKind) -> impl Iterator<Item = &Operator> {
        self.operators.iter().filter(move |o| o.kind == kind)
    }

    /// Whether `:requirements` allows `r` (an absent block allows everything).
    pub fn allows(&self, r: Requirement) -> bool {
        match &self.requirements {
            None => true,
            Some(flags) => flags.iter().any(|f| f.requirement == r),
        }
    }
}

/// An initial fact or value.
#[derive(Debug, Clone, PartialEq)]
pub enum InitItem {
    /// A true ground atom.
    Fact(Application),
    /// `(= (f o...) v)`.
    Value(Application, f64, Span),
    /// A timed initial literal `(at t (p o...))` or `(at t (not (p o...)))`: `true` adds.
    Timed(f64, Application, bool, Span),
}

/// Optimisation direction of a metric.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Optimization {
    Minimize,
    Maximize,
}

/// `(:metric minimize|maximize expr)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Metric {
    /// Direction.
    pub direction: Optimization,
    /// Expression (may contain `total-time`).
    pub expr: Expr,
    /// Whole metric.
    pub span: Span,
}

/// A PDDL+ problem.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Problem name.
    pub name: Name,
    /// The `(:domain X)` name as written.
    pub domain_name: Name,
    /// Problem-level requirements, if any.
    pub requirements: Option<Vec<RequirementFlag>>,
    /// Objects (empty if the block is absent or empty).
    pub objects: Vec<Typed>,
    /// Initial facts and values.
    pub init: Vec<InitItem>,
    /// Goal.
    pub goal: Formula,
    /// Metric, if any.
    pub metric: Option<Metric>,
    /// Dialect constructs met while reading (never affect equality).
    pub dialect: DialectNotes,
    /// Whole file.
    pub span: Span,
}
