//! Diagnostics: source spans and human-readable errors with a caret excerpt.
//!
//! Owns [`Span`] (file, line, column, byte range) and [`Diagnostic`] (severity, kind,
//! message, span). Every later stage reports through these values; nothing here panics on
//! input. The excerpt under the first line is drawn by [`crate::diagnostic::Snippet`], the
//! renderer configuration errors use too. Invariant: a `Span`'s byte range always lies inside the text it was made from, and
//! rendering copes with a span that does not (it then shows no excerpt). Spans compare equal
//! to each other unconditionally, so deriving `PartialEq` on the model ignores positions
//! (that is what makes `parse(print(m)) == m` meaningful).

use std::fmt;
use std::sync::Arc;

use crate::diagnostic::Snippet;

/// A position in a source file: 1-based line and column (in characters), and the byte
/// range `start..end` of the text it covers.
#[derive(Debug, Clone, Eq)]
pub struct Span {
    /// File name as given to the reader (shared, cheap to clone).
    pub file: Arc<str>,
    /// 1-based line.
    pub line: u32,
    /// 1-based column, counted in characters.
    pub col: u32,
    /// Byte offset of the first byte.
    pub start: u32,
    /// Byte offset one past the last byte.
    pub end: u32,
}

impl PartialEq for Span {
    /// Spans never make two model values differ: equality of models is structural.
    fn eq(&self, _other: &Span) -> bool {
        true
    }
}

impl Span {
    /// A span that points nowhere (for values built in code rather than read from text).
    pub fn synthetic() -> Span {
        Span {
            file: Arc::from("<generated>"),
            line: 0,
            col: 0,
            start: 0,
            end: 0,
        }
    }

    /// The smallest span covering both `self` and `other` (same file assumed).
    pub fn to(&self, other: &Span) -> Span {
        Span {
            file: self.file.clone(),
            line: self.line,
            col: self.col,
            start: self.start.min(other.start),
            end: self.end.max(other.end),
        }
    }
}

impl fmt::Display for Span {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.col)
    }
}

/// How bad a diagnostic is. Only `Error` makes a check fail.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Severity {
    /// Accepted, but worth telling the user (e.g. problem names another domain).
    Warning,
    /// The input is rejected.
    Error,
}

/// What went wrong, by category (the message carries the details).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum ErrorKind {
    /// File could not be read, is too large, or is not UTF-8.
    #[error("input error")]
    Input,
    /// Lexical or bracket-structure error.
    #[error("syntax error")]
    Syntax,
    /// A number literal is malformed or out of range.
    #[error("bad number")]
    Number,
    /// Well-formed s-expressions that are not valid PDDL.
    #[error("parse error")]
    Parse,
    /// Nesting deeper than the parser accepts.
    #[error("nesting too deep")]
    TooDeep,
    /// Reference to something never declared.
    #[error("undefined")]
    Undefined,
    /// Declared twice.
    #[error("duplicate")]
    Duplicate,
    /// Wrong number of arguments.
    #[error("arity")]
    Arity,
    /// Argument of the wrong type.
    #[error("type mismatch")]
    Type,
    /// Feature used without the matching `:requirements` flag.
    #[error("requirement")]
    Requirement,
    /// Feature the library parses but cannot handle.
    #[error("unsupported")]
    Unsupported,
    /// `#t` used outside a process effect, and similar misuse.
    #[error("misplaced")]
    Misplaced,
    /// Problem/domain mismatch.
    #[error("mismatch")]
    Mismatch,
    /// Grounding failed (e.g. too many ground operators).
    #[error("grounding")]
    Grounding,
    /// Plan file or plan validation error.
    #[error("plan")]
    Plan,
    /// A published dialect's construct in place of standard PDDL+ (see `dialect`).
    #[error("dialect")]
    Dialect,
}

/// One message about the input, with the place it refers to.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{span}: {severity_word}: {message}", severity_word = severity_word(*.severity))]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
    /// Category.
    pub kind: ErrorKind,
    /// Human-readable explanation, lower case, no trailing period.
    pub message: String,
    /// Where (spans compare equal, so this does not affect equality).
    pub span: Span,
}

fn severity_word(s: Severity) -> &'static str {
    match s {
        Severity::Warning => "warning",
        Severity::Error => "error",
    }
}

impl Diagnostic {
    /// An error diagnostic.
    pub fn error(kind: ErrorKind, span: &Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Error,
            kind,
            message: message.into(),
            span: span.clone(),
        }
    }

    /// A warning diagnostic.
    pub fn warning(kind: ErrorKind, span: &Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Warning,
            kind,
            message: message.into(),
            span: span.clone(),
        }
    }

    /// Render as `file:line:col: error: message` followed by the source line and a caret
    /// line under the offending text ([`Snippet`]). `source` must be the text the span was
    /// made from; if the span lies outside it, only the first line is produced.
    pub fn render(&self, source: &str) -> String {
        let mut out = format!("{self}\n");
        if self.span.line == 0 {
            return out;
        }
        let (line, start, end) = (self.span.line, self.span.start, self.span.end);
        if let Some(snippet) =
            Snippet::in_source(source, line as usize, start as usize, end as usize)
        {
            out.push_str(&snippet.render(0));
        }
        out
    }
}

/// Render a list of diagnostics against one source text.
pub fn render_all(diagnostics: &[Diagnostic], source: &str) -> String {
    diagnostics.iter().map(|d| d.render(source)).collect()
}
