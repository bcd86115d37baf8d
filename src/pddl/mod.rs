//! A general PDDL+ library: reader, typed model, checks, printer, grounding, validator.
//!
//! Pipeline: [`sexpr`] (text → spanned s-expressions) → [`parse`] (→ [`ast`] model) →
//! [`check`] (names, arities, types, requirements) → [`durative`] (durative actions and
//! timed literals compiled to PDDL+, inside grounding and validation) →
//! [`grounder`] (the indexed [`ground`](mod@ground) model a planner searches) → [`validate`] (timed plans under discretised time, plans read by [`plan`]).
//! [`print`](mod@print) turns the model back into PDDL text. Errors are [`error::Diagnostic`] values
//! with file:line:column and a caret excerpt.
//!
//! Invariant: this module knows nothing of YAML, simulators or experiments, and uses no
//! `crate::` item outside `crate::pddl`; it works on any PDDL+ domain.

pub mod ast;
pub mod bench;
pub mod check;
pub mod dialect;
pub mod durative;
pub mod error;
pub mod ground;
pub mod grounder;
pub mod parse;
pub mod plan;
pub mod print;
pub mod sexpr;
pub mod validate;

pub use ast::{Domain, Problem};
pub use error::{Diagnostic, ErrorKind, Severity, Span};
pub use ground::{Grounded, State};
pub use grounder::{ground, GroundOptions};
pub use parse::{parse_domain, parse_file, parse_problem, PddlFile};
pub use plan::{parse_plan, Plan};
pub use validate::{validate_plan, ValidationReport};
