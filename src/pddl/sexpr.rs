//! Reader: PDDL text → s-expressions, each node carrying a [`Span`].
//!
//! Owns tokenising (parentheses, `;` comments, symbols, numbers) and bracket matching. It
//! knows nothing of PDDL keywords. Invariants: symbols are lower-cased (PDDL names are
//! case-insensitive; the original spelling stays reachable through the span); numbers are
//! finite `f64`s (malformed or overflowing literals are errors, never `inf`); the reader
//! and the destructor of [`SExpr`] use explicit stacks, so arbitrarily deep nesting cannot
//! overflow the call stack. Inputs larger than [`MAX_INPUT_BYTES`] are refused.
//!
//! Two published dialects are lexical and are mended here, each noted for a warning
//! ([`super::dialect`]): `? g` (whitespace after the `?` of a variable) reads as `?g`, and
//! a symbol glued to a typed list's dash, `-tank` (a letter right after `-`; no PDDL name
//! starts with `-`), reads as `-` followed by `tank`.

use super::dialect::{Dialect, DialectNotes};
use super::error::{Diagnostic, ErrorKind, Span};
use std::sync::Arc;

/// Largest input the reader accepts (16 MiB); larger files get a "file too large" error.
pub const MAX_INPUT_BYTES: usize = 16 * 1024 * 1024;

/// Deepest bracket nesting the reader accepts. Far beyond any real file (the parser
/// itself stops at `parse::MAX_DEPTH`); it only bounds the memory of the explicit stack
/// for adversarial input such as 16 MiB of `(`.
const MAX_READER_DEPTH: usize = 1_000_000;

/// One node of the tree.
#[derive(Debug)]
pub struct SExpr {
    /// What the node is.
    pub kind: SExprKind,
    /// Where it is; for lists, from `(` to `)` inclusive.
    pub span: Span,
}

/// Node contents.
#[derive(Debug)]
pub enum SExprKind {
    /// A name, keyword (`:action`), variable (`?x`) or `#t`, lower-cased.
    Symbol(String),
    /// A finite number literal.
    Number(f64),
    /// A parenthesised list.
    List(Vec<SExpr>),
}

impl Drop for SExpr {
    // The derived destructor would recurse once per nesting level; a 100k-deep input would
    // overflow the stack. Move children onto a heap stack and drop them flat.
    fn drop(&mut self) {
        if let SExprKind::List(children) = &mut self.kind {
            if children
                .iter()
                .all(|c| !matches!(c.kind, SExprKind::List(_)))
            {
                return;
            }
            let mut stack: Vec<SExpr> = std::mem::take(children);
            while let Some(mut node) = stack.pop() {
                if let SExprKind::List(grand) = &mut node.kind {
                    stack.append(grand);
                }
            }
        }
    }
}

impl SExpr {
    /// The symbol text, if this is a symbol.
    pub fn symbol(&self) -> Option<&str> {
        match &self.kind {
            SExprKind::Symbol(s) => Some(s),
            _ => None,
        }
    }

    /// The children, if this is a list.
    pub fn list(&self) -> Option<&[SExpr]> {
        match &self.kind {
            SExprKind::List(items) => Some(items),
            _ => None,
        }
    }

    /// The number, if this is a number literal.
    pub fn number(&self) -> Option<f64> {
        match self.kind {
            SExprKind::Number(v) => Some(v),
            _ => None,
        }
    }

    /// If this is a list whose first element is a symbol, that symbol.
    pub fn head(&self) -> Option<&str> {
        self.list().and_then(|l| l.first()).and_then(SExpr::symbol)
    }
}

/// Decode bytes as UTF-8 and read them; refuses oversized input and reports the position
/// of the first invalid byte.
pub fn read_bytes(bytes: &[u8], file: &str) -> Result<Vec<SExpr>, Diagnostic> {
    read_bytes_noting(bytes, file, &mut DialectNotes::default())
}

/// [`read_bytes`], recording the dialect constructs it mends in `notes`.
pub fn read_bytes_noting(
    bytes: &[u8],
    file: &str,
    notes: &mut DialectNotes,
) -> Result<Vec<SExpr>, Diagnostic> {
    let file: Arc<str> = Arc::from(file);
    if bytes.len() > MAX_INPUT_BYTES {
        let span = point(&file, 1, 1, 0);
        return Err(Diagnostic::error(
            ErrorKind::Input,
            &span,
            format!(
                "file too large: {} bytes (limit {} bytes)",
                bytes.len(),
                MAX_INPUT_BYTES
            ),
        ));
    }
    match std::str::from_utf8(bytes) {
        Ok(text) => read_in(text, file, notes),
        Err(e) => {
            let good = &bytes[..e.valid_up_to()];
            // `good` is valid UTF-8 by construction of `valid_up_to`.
            let good = std::str::from_utf8(good).unwrap_or("");
            let (line, col) = line_col(good);
            let span = point(&file, line, col, good.len());
            Err(Diagnostic::error(
                ErrorKind::Input,
                &span,
                format!(
                    "invalid UTF-8 byte 0x{:02x}",
                    bytes.get(e.valid_up_to()).copied().unwrap_or(0)
                ),
            ))
        }
    }
}

/// Read all top-level s-expressions of `text`. `file` names the source in spans.
pub fn read(text: &str, file: &str) -> Result<Vec<SExpr>, Diagnostic> {
    if text.len() > MAX_INPUT_BYTES {
        return read_bytes(text.as_bytes(), file);
    }
    read_in(text, Arc::from(file), &mut DialectNotes::default())
}

fn line_col(text: &str) -> (u32, u32) {
    let line = 1 + text.bytes().filter(|&b| b == b'\n').count();
    let last = text.rfind('\n').map_or(0, |i| i + 1);
    let col = 1 + text[last..].chars().count();
    (clamp_u32(line), clamp_u32(col))
}

fn clamp_u32(v: usize) -> u32 {
    u32::try_from(v).unwrap_or(u32::MAX)
}

fn point(file: &Arc<str>, line: u32, col: u32, offset: usize) -> Span {
    Span {
        file: file.clone(),
        line,
        col,
        start: clamp_u32(offset),
        end: clamp_u32(offset),
    }
}

fn is_delimiter(c: char) -> bool {
    c.is_whitespace() || c == '(' || c == ')' || c == ';'
}

/// Does the token look like a number (so that a malformed one is an error rather than a
/// symbol)? It must start with a digit, sign or dot and contain only number characters;
/// names such as `03_chokepoint` (used by the convoys problems) stay symbols.
fn looks_numeric(tok: &str) -> bool {
    if !tok
        .chars()
        .all(|c| c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E'))
    {
        return false;
    }
    let mut chars = tok.chars();
    match chars.next() {
        Some(c) if c.is_ascii_digit() => true,
        Some('+') | Some('-') | Some('.') => {
            chars.next().is_some_and(|c| c.is_ascii_digit() || c == '.')
        }
        _ => false,
    }
}

fn parse_number(tok: &str) -> Result<f64, &'static str> {
    // `looks_numeric` admitted only digits, signs, dots and exponents, so "inf"/"nan"
    // (which `f64::from_str` would accept) cannot reach here.
    match tok.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err("number out of range (overflows f64)"),
        Err(_) => Err("invalid number"),
    }
}

struct Open {
    items: Vec<SExpr>,
    line: u32,
    col: u32,
    start: usize,
}

/// Append a symbol or number token to the open list (or the top level), mending the two
/// lexical dialects (see the module docs).
fn push_token(items: &mut Vec<SExpr>, node: SExpr, text: &str, notes: &mut DialectNotes) {
    if let SExprKind::Symbol(tok) = &node.kind {
        // `? g`: the previous item is a lone `?`.
        if let Some(prev) = items.last_mut() {
            if prev.symbol() == Some("?") && tok.starts_with(|c: char| c.is_alphabetic()) {
                let span = prev.span.to(&node.span);
                let written = text
                    .get(span.start as usize..span.end as usize)
                    .unwrap_or("?");
                notes.push(Dialect::SpacedVariable, written, &span);
                prev.kind = SExprKind::Symbol(format!("?{tok}"));
                prev.span = span;
                return;
            }
        }
        // `-tank`: a dash glued to a name.
        if let Some(rest) = tok.strip_prefix('-') {
            if rest.starts_with(|c: char| c.is_alphabetic()) {
                let written = text
                    .get(node.span.start as usize..node.span.end as usize)
                    .unwrap_or(tok);
                notes.push(Dialect::GluedDash, written, &node.span);
                let dash = Span {
                    end: node.span.start.saturating_add(1),
                    ..node.span.clone()
                };
                let name = Span {
                    start: node.span.start.saturating_add(1),
                    col: node.span.col.saturating_add(1),
                    ..node.span.clone()
                };
                let rest = rest.to_string();
                items.push(SExpr {
                    kind: SExprKind::Symbol("-".to_string()),
                    span: dash,
                });
                items.push(SExpr {
                    kind: SExprKind::Symbol(rest),
                    span: name,
                });
                return;
            }
        }
    }
    items.push(node);
}

fn read_in(text: &str, file: Arc<str>, notes: &mut DialectNotes) -> Result<Vec<SExpr>, Diagnostic> {
    let mut top: Vec<SExpr> = Vec::new();
    // Explicit stack of open lists: no recursion, whatever the nesting depth.
    let mut stack: Vec<Open> = Vec::new();
    let mut line: u32 = 1;
    let mut col: u32 = 1;
    let mut iter = text.char_indices().peekable();
    while let Some((i, c)) = iter.next() {
        match c {
            '\n' => {
                line = line.saturating_add(1);
                col = 1;
                continue;
            }
            ';' => {
                // Comment to end of line; the newline itself is handled above.
                while let Some(&(_, c2)) = iter.peek() {
                    if c2 == '\n' {
                        break;
                    }
                    iter.next();
                }
                continue;
            }
            '(' => {
                if stack.len() >= MAX_READER_DEPTH {
                    let span = Span {
                        file: file.clone(),
                        line,
                        col,
                        start: clamp_u32(i),
                        end: clamp_u32(i + 1),
                    };
                    return Err(Diagnostic::error(
                        ErrorKind::TooDeep,
                        &span,
                        format!("nesting too deep (more than {MAX_READER_DEPTH} open brackets)"),
                    ));
                }
                stack.push(Open {
                    items: Vec::new(),
                    line,
                    col,
                    start: i,
                });
            }
            ')' => {
                let Some(open) = stack.pop() else {
                    let span = Span {
                        file: file.clone(),
                        line,
                        col,
                        start: clamp_u32(i),
                        end: clamp_u32(i + 1),
                    };
                    return Err(Diagnostic::error(
                        ErrorKind::Syntax,
                        &span,
                        "unexpected `)` with no matching `(`",
                    ));
                };
                let node = SExpr {
                    kind: SExprKind::List(open.items),
                    span: Span {
                        file: file.clone(),
                        line: open.line,
                        col: open.col,
                        start: clamp_u32(open.start),
                        end: clamp_u32(i + 1),
                    },
                };
                match stack.last_mut() {
                    Some(parent) => parent.items.push(node),
                    None => top.push(node),
                }
            }
            c if c.is_whitespace() => {}
            _ => {
                let start = i;
                let start_col = col;
                let mut end = i + c.len_utf8();
                while let Some(&(j, c2)) = iter.peek() {
                    if is_delimiter(c2) {
                        break;
                    }
                    end = j + c2.len_utf8();
                    col = col.saturating_add(1);
                    iter.next();
                }
                let tok = &text[start..end];
                let span = Span {
                    file: file.clone(),
                    line,
                    col: start_col,
                    start: clamp_u32(start),
                    end: clamp_u32(end),
                };
                let kind = if looks_numeric(tok) {
                    match parse_number(tok) {
                        Ok(v) => SExprKind::Number(v),
                        Err(msg) => {
                            return Err(Diagnostic::error(
                                ErrorKind::Number,
                                &span,
                                format!("{msg}: `{tok}`"),
                            ))
                        }
                    }
                } else {
                    SExprKind::Symbol(tok.to_lowercase())
                };
                let node = SExpr { kind, span };
                match stack.last_mut() {
                    Some(parent) => push_token(&mut parent.items, node, text, notes),
                    None => push_token(&mut top, node, text, notes),
                }
            }
        }
        col = col.saturating_add(1);
    }
    if let Some(open) = stack.last() {
        let span = Span {
            file: file.clone(),
            line: open.line,
            col: open.col,
            start: clamp_u32(open.start),
            end: clamp_u32(open.start + 1),
        };
        return Err(Diagnostic::error(
            ErrorKind::Syntax,
            &span,
            format!(
                "unclosed `(`: end of file reached with {} list(s) still open",
                stack.len()
            ),
        ));
    }
    Ok(top)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spans_and_case() {
        let t = read("(Define\n  (Domain X) ; c\n 12.5)", "f").unwrap();
        assert_eq!(t.len(), 1);
        let l = t[0].list().unwrap();
        assert_eq!(l[0].symbol(), Some("define"));
        assert_eq!((l[1].span.line, l[1].span.col), (2, 3));
        assert_eq!(l[2].number(), Some(12.5));
        assert_eq!((l[2].span.line, l[2].span.col), (3, 2));
    }

    #[test]
    fn deep_nesting_does_not_overflow() {
        let n = 200_000;
        let text = format!("{}{}", "(".repeat(n), ")".repeat(n));
        let t = read(&text, "deep").unwrap();
        assert_eq!(t.len(), 1);
    }

    #[test]
    fn reader_depth_is_bounded() {
        let text = "(".repeat(MAX_READER_DEPTH + 1);
        let e = read(&text, "deep").err().map(|e| e.kind);
        assert_eq!(e, Some(ErrorKind::TooDeep));
    }

    #[test]
    fn lexical_dialects_are_mended_and_noted() {
        let mut notes = DialectNotes::default();
        let t = read_bytes_noting(b"(? g - gen ?a -tank)", "f", &mut notes).unwrap();
        let l = t[0].list().unwrap();
        let syms: Vec<_> = l.iter().filter_map(SExpr::symbol).collect();
        assert_eq!(syms, ["?g", "-", "gen", "?a", "-", "tank"]);
        assert_eq!((l[0].span.start, l[0].span.end), (1, 4));
        assert_eq!((l[5].span.start, l[5].span.col), (15, 16));
        let kinds: Vec<_> = notes.0.iter().map(|n| (n.construct, &*n.written)).collect();
        assert_eq!(
            kinds,
            [
                (Dialect::SpacedVariable, "? g"),
                (Dialect::GluedDash, "-tank")
            ]
        );
        // A negative number, a lone `-` and a `?` before a non-name are untouched.
        let mut notes = DialectNotes::default();
        let t = read_bytes_noting(b"(- -3 x ? -)", "f", &mut notes).unwrap();
        assert!(notes.0.is_empty());
        assert_eq!(t[0].list().map(<[SExpr]>::len), Some(5));
    }

    #[test]
    fn numbers() {
        assert!(read("(1e400)", "f").is_err());
        assert!(read("(1.2.3)", "f").is_err());
        assert_eq!(
            read("(-3)", "f").unwrap()[0].list().unwrap()[0].number(),
            Some(-3.0)
        );
        assert_eq!(
            read("(- 3)", "f").unwrap()[0].list().unwrap()[0].symbol(),
            Some("-")
        );
    }
}
