//! Errors in configuration files ([`ConfigError`]): what went wrong, where (file, line,
//! column, key path), what was expected, and a "did you mean" hint
//! ([`did_you_mean`](crate::diagnostic::did_you_mean)), rendered like a compiler error. The
//! source excerpt and its caret are drawn by [`crate::diagnostic::Snippet`], as for PDDL.
//!
//! Invariant: a [`ConfigError`] never depends on the wall clock, the machine or hash
//! order, so rendered diagnostics are stable enough for snapshot tests.

use std::fmt::{self, Write as _};

use crate::diagnostic::Snippet;

/// One segment of a key path inside a YAML document.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub enum Seg {
    /// A mapping key.
    Key(String),
    /// A sequence index.
    Index(usize),
}

/// A key path, displayed as `inconsistency.gamma` or `novelties[2].strength.sd`.
#[derive(Debug, Clone, Default, PartialEq, Eq, PartialOrd, Ord)]
pub struct KeyPath(pub Vec<Seg>);

impl KeyPath {
    /// The root of a document.
    pub fn root() -> Self {
        KeyPath(Vec::new())
    }

    /// This path extended by a key.
    pub fn key(&self, k: &str) -> Self {
        let mut v = self.0.clone();
        v.push(Seg::Key(k.to_string()));
        KeyPath(v)
    }

    /// This path extended by an index.
    pub fn index(&self, i: usize) -> Self {
        let mut v = self.0.clone();
        v.push(Seg::Index(i));
        KeyPath(v)
    }

    /// This path followed by `other`.
    pub fn join(&self, other: &KeyPath) -> Self {
        let mut v = self.0.clone();
        v.extend(other.0.iter().cloned());
        KeyPath(v)
    }

    /// Whether `prefix` is a prefix of this path.
    pub fn starts_with(&self, prefix: &KeyPath) -> bool {
        self.0.len() >= prefix.0.len() && self.0[..prefix.0.len()] == prefix.0[..]
    }

    /// True for the document root.
    pub fn is_root(&self) -> bool {
        self.0.is_empty()
    }

    /// Parses a dotted override key such as `planner.delta_t` or `novelties[1]`.
    pub fn parse_dotted(s: &str) -> Option<Self> {
        let mut segs = Vec::new();
        for part in s.split('.') {
            let (name, mut rest) = match part.find('[') {
                Some(i) => (&part[..i], &part[i..]),
                None => (part, ""),
            };
            if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                return None;
            }
            segs.push(Seg::Key(name.to_string()));
            while !rest.is_empty() {
                let close = rest.find(']')?;
                let idx: usize = rest.get(1..close)?.parse().ok()?;
                segs.push(Seg::Index(idx));
                rest = &rest[close + 1..];
                if !rest.is_empty() && !rest.starts_with('[') {
                    return None;
                }
            }
        }
        Some(KeyPath(segs))
    }
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return f.write_str("(top level)");
        }
        for (i, seg) in self.0.iter().enumerate() {
            match seg {
                Seg::Key(k) if i == 0 => f.write_str(k)?,
                Seg::Key(k) => write!(f, ".{k}")?,
                Seg::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

/// Where a diagnostic points.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file as the user named it (or `--set` for command-line overrides).
    pub file: String,
    /// 1-based line; 0 when the whole file is meant.
    pub line: usize,
    /// 1-based column; 0 when the whole line is meant.
    pub column: usize,
    /// The source line, for the excerpt.
    pub excerpt: Option<String>,
}

/// One configuration error (a YAML file, a route file or a `--set` override).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ConfigError {
    /// Where it is.
    pub location: Location,
    /// The key path inside the document, if any.
    pub key_path: Option<KeyPath>,
    /// What is wrong.
    pub message: String,
    /// What was expected instead, if known.
    pub expected: Option<String>,
    /// A hint, e.g. "did you mean `gamma`?".
    pub help: Option<String>,
}

impl ConfigError {
    /// An error about a whole file (line 0).
    pub fn file_level(file: &str, message: impl Into<String>) -> Self {
        let whole = Location {
            file: file.to_string(),
            line: 0,
            column: 0,
            excerpt: None,
        };
        ConfigError::at(whole, message)
    }

    /// An error at `location`, with no key path.
    pub fn at(location: Location, message: impl Into<String>) -> Self {
        ConfigError {
            location,
            key_path: None,
            message: message.into(),
            expected: None,
            help: None,
        }
    }

    /// Sets the expectation.
    pub fn expected(mut self, e: impl Into<String>) -> Self {
        self.expected = Some(e.into());
        self
    }

    /// Sets the hint.
    pub fn help(mut self, h: impl Into<String>) -> Self {
        self.help = Some(h.into());
        self
    }

    /// Renders the error like a compiler error: `error: path: message`, the `-->` location,
    /// the source line with a caret under the column, then the `=` notes.
    pub fn render(&self) -> String {
        let mut out = String::new();
        let _ = write!(out, "error: ");
        if let Some(p) = &self.key_path {
            if !p.is_root() {
                let _ = write!(out, "{p}: ");
            }
        }
        let _ = writeln!(out, "{}", self.message);
        let loc = &self.location;
        match (loc.line, loc.column) {
            (0, _) => {
                let _ = writeln!(out, "  --> {}", loc.file);
            }
            (l, 0) => {
                let _ = writeln!(out, "  --> {}:{l}", loc.file);
            }
            (l, c) => {
                let _ = writeln!(out, "  --> {}:{l}:{c}", loc.file);
            }
        }
        if let (Some(text), true) = (&loc.excerpt, loc.line > 0) {
            // One column in, under the `  -->` arrow.
            out.push_str(&Snippet::at_column(loc.line, text, loc.column).render(1));
        }
        if let Some(e) = &self.expected {
            let _ = writeln!(out, "  = expected: {e}");
        }
        if let Some(h) = &self.help {
            let _ = writeln!(out, "  = help: {h}");
        }
        out
    }
}

/// Renders a list of diagnostics followed by a one-line summary.
pub fn render_all(diags: &[ConfigError]) -> String {
    let mut out = String::new();
    for d in diags {
        out.push_str(&d.render());
        out.push('\n');
    }
    let n = diags.len();
    let _ = writeln!(
        out,
        "{n} error{} found; nothing was run",
        if n == 1 { "" } else { "s" }
    );
    out
}

/// Extracts the backticked names from a serde message such as
/// "unknown field `gama`, expected one of `gamma`, `threshold`".
pub fn backticked(msg: &str) -> Vec<&str> {
    msg.split('`').skip(1).step_by(2).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dotted_paths_parse_and_display() {
        let p = KeyPath::parse_dotted("novelties[2].strength.sd").expect("valid");
        assert_eq!(p.to_string(), "novelties[2].strength.sd");
        assert!(KeyPath::parse_dotted("a..b").is_none());
        assert!(KeyPath::parse_dotted("a[x]").is_none());
        assert!(KeyPath::parse_dotted("").is_none());
    }

    #[test]
    fn caret_points_at_column() {
        let d = ConfigError {
            location: Location {
                file: "x.yaml".into(),
                line: 3,
                column: 10,
                excerpt: Some("  gamma: 1.0".into()),
            },
            key_path: Some(KeyPath::root().key("inconsistency").key("gamma")),
            message: "out of range".into(),
            expected: Some("0 < gamma < 1".into()),
            help: None,
        };
        let r = d.render();
        assert!(r.contains("x.yaml:3:10"));
        assert!(r.contains(" 3 |   gamma: 1.0\n   |          ^\n"), "{r}");
    }
}
