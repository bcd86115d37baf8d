//! The registry of published PDDL+ dialect constructs the reader accepts.
//!
//! Owns the list of non-standard spellings found in the UPMurphi/DiNo, ENHSP, Kairos and
//! Nyx example sets ([`Dialect`]), what each one is called in a warning and what standard
//! PDDL+ writes instead. The reader ([`super::sexpr`]) and the parser record where they
//! met one ([`DialectNote`], kept in the model's `dialect` field, which never affects
//! equality); `check` turns the notes into one warning per construct and file, or errors
//! under [`CheckOptions::strict_dialect`](super::check::CheckOptions::strict_dialect). The
//! printer always writes the standard form (for ENHSP's global constraints and the power
//! operator, which have none in PDDL+, ENHSP's own). docs/pddl.md has the same table.

use super::error::Span;

/// A non-standard construct that the reader accepts (with a warning).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Dialect {
    /// `(? g - gen)`: whitespace between `?` and the variable's name.
    SpacedVariable,
    /// `?a -tank`, `tank -object`: no space after the dash of a typed list.
    GluedDash,
    /// `soc` for the 0-ary function `(soc)`, in an expression, an effect's target or `:init`.
    BareFunction,
    /// `(^ x n)`: ENHSP's power operator.
    Power,
    /// `(:constraint NAME :parameters (...) :condition F)`: ENHSP's global state constraint.
    GlobalConstraint,
    /// A `:requirements` flag no PDDL version defines (ignored).
    UnknownRequirement,
    /// `(not (p o))` in `:init` (DiNo): redundant under the closed world, ignored.
    NegatedInit,
}

impl Dialect {
    /// Every construct, in the order of docs/pddl.md's table.
    pub const ALL: [Dialect; 7] = [
        Dialect::SpacedVariable,
        Dialect::GluedDash,
        Dialect::BareFunction,
        Dialect::Power,
        Dialect::GlobalConstraint,
        Dialect::UnknownRequirement,
        Dialect::NegatedInit,
    ];

    /// What the construct is, as a warning names it.
    pub fn what(self) -> &'static str {
        match self {
            Dialect::SpacedVariable => "whitespace between `?` and a variable's name",
            Dialect::GluedDash => "a typed list with no space after `-`",
            Dialect::BareFunction => "a 0-ary function written without parentheses",
            Dialect::Power => "the power operator `^` (an ENHSP extension)",
            Dialect::GlobalConstraint => "an ENHSP global state constraint `(:constraint …)`",
            Dialect::UnknownRequirement => "an unknown requirement flag",
            Dialect::NegatedInit => "a negated literal in `:init`",
        }
    }

    /// What standard PDDL+ writes instead.
    pub fn standard(self) -> &'static str {
        match self {
            Dialect::SpacedVariable => "`?name`, with no space",
            Dialect::GluedDash => "`- type`, with a space",
            Dialect::BareFunction => "`(f)`",
            Dialect::Power => {
                "none in PDDL+ (integer powers can be written as products); printed as `(^ x n)`"
            }
            Dialect::GlobalConstraint => {
                "none in PDDL+ (PDDL 3 writes `(:constraints (always F))`); printed in ENHSP's form"
            }
            Dialect::UnknownRequirement => "leave the flag out; it is ignored",
            Dialect::NegatedInit => {
                "leave it out (closed world: what is not listed is false); it is ignored"
            }
        }
    }
}

/// One place where the reader met a dialect construct.
#[derive(Debug, Clone)]
pub struct DialectNote {
    /// Which construct.
    pub construct: Dialect,
    /// The text as written (e.g. `? g`, `-tank`, `soc`, `:hybrid`).
    pub written: String,
    /// Where.
    pub span: Span,
}

/// The dialect notes of one file. Never affects equality of models (like [`Span`]), so
/// `parse(print(m)) == m` holds although the printed text has no notes.
#[derive(Debug, Clone, Default)]
pub struct DialectNotes(pub Vec<DialectNote>);

impl PartialEq for DialectNotes {
    fn eq(&self, _other: &DialectNotes) -> bool {
        true
    }
}

impl DialectNotes {
    /// Record one occurrence.
    pub fn push(&mut self, construct: Dialect, written: impl Into<String>, span: &Span) {
        self.0.push(DialectNote {
            construct,
            written: written.into(),
            span: span.clone(),
        });
    }
}

/// The warning (or, strict, error) text for `count` occurrences of a construct whose first
/// one is written `written`.
pub fn message(construct: Dialect, written: &str, count: usize) -> String {
    let more = match count {
        0 | 1 => String::new(),
        n => format!("; {} more in this file", n - 1),
    };
    format!(
        "{}: `{written}` (standard form: {}){more}",
        construct.what(),
        construct.standard()
    )
}
