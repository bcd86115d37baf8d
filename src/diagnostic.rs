//! What every diagnostic shows of the source: the offending line with carets under the
//! offending characters ([`Snippet`]), and the "did you mean" suggestion for a misspelt name
//! ([`did_you_mean`]). `config` (YAML) and `pddl` both render through this module, so a caret
//! is drawn one way everywhere; each keeps its own error type and first line.
//!
//! Knows nothing of YAML, PDDL or experiments: it sees a line of text and a range of
//! characters. Invariants: columns and widths count characters, never bytes, so user text
//! such as `; é` or an id `SAé` can neither panic a slice nor shift a caret; nothing here
//! panics on any input; the output depends on its arguments only (snapshot-stable).

use std::fmt::Write as _;
use std::ops::Range;

/// Longest excerpt shown, in characters. A longer line (minified or generated input) is
/// cut after this many characters, or, when the caret would fall beyond them, to a window
/// that puts the caret in its middle.
const MAX_EXCERPT: usize = 160;

/// One source line, and the characters of it a diagnostic points at.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Snippet<'a> {
    /// 1-based line number, shown in the gutter.
    pub line: usize,
    /// The line's text, without its line ending.
    pub text: &'a str,
    /// The characters pointed at (0-based character indices into `text`), or `None` when
    /// the whole line is meant (no caret line is drawn).
    pub marked: Option<Range<usize>>,
}

impl<'a> Snippet<'a> {
    /// `text` as line `line`, pointing at the character in 1-based `column` (0: the whole
    /// line).
    pub fn at_column(line: usize, text: &'a str, column: usize) -> Snippet<'a> {
        Snippet {
            line,
            text,
            marked: column.checked_sub(1).map(|c| c..c + 1),
        }
    }

    /// The line of `source` that holds byte `start`, pointing at bytes `start..end` (cut at
    /// the line's end; at least one character). `None` when `start` lies outside `source`
    /// or inside a character, i.e. the offsets were not made from this text.
    pub fn in_source(source: &'a str, line: usize, start: usize, end: usize) -> Option<Self> {
        let before = source.get(..start)?;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let line_end = source[start..]
            .find('\n')
            .map_or(source.len(), |i| start + i);
        let col = source[line_start..start].chars().count();
        let end = end.clamp(start, line_end);
        let width = source.get(start..end).map_or(1, |s| s.chars().count());
        Some(Snippet {
            line,
            text: source[line_start..line_end].trim_end_matches('\r'),
            marked: Some(col..col + width.max(1)),
        })
    }

    /// The excerpt as three lines (an empty gutter, the numbered source line, the carets),
    /// each indented by `margin` spaces:
    ///
    /// ```text
    ///   |
    /// 7 |     :precondition (and (clear ?a) (holding ?a))
    ///   |                                    ^^^^^^^
    /// ```
    ///
    /// Tabs are shown as one space each, so the carets line up whatever the tab stops.
    pub fn render(&self, margin: usize) -> String {
        let len = self.text.chars().count();
        // A caret can point one past the end of the line (a missing token), not further.
        let marked = self
            .marked
            .as_ref()
            .map(|m| m.start.min(len)..m.end.min(len + 1));
        let skip = match &marked {
            Some(m) if len > MAX_EXCERPT && m.start >= MAX_EXCERPT => m.start - MAX_EXCERPT / 2,
            _ => 0,
        };
        let shown: String = self
            .text
            .chars()
            .skip(skip)
            .take(MAX_EXCERPT)
            .map(|c| if c == '\t' { ' ' } else { c })
            .collect();
        let indent = " ".repeat(margin);
        let gutter = self.line.to_string();
        let pad = " ".repeat(gutter.len());
        let mut out = String::new();
        let _ = writeln!(out, "{indent}{pad} |");
        let _ = writeln!(out, "{indent}{gutter} | {shown}");
        if let Some(m) = marked {
            let col = m.start - skip;
            let width = m.len().clamp(1, MAX_EXCERPT.saturating_sub(col).max(1));
            let _ = writeln!(
                out,
                "{indent}{pad} | {}{}",
                " ".repeat(col),
                "^".repeat(width)
            );
        }
        out
    }
}

/// The closest candidate to `word`, if it is close enough to be a plausible typo.
pub fn did_you_mean<'a>(
    word: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    let lower = word.to_ascii_lowercase();
    let mut best: Option<(&str, usize)> = None;
    for c in candidates {
        let d = strsim::damerau_levenshtein(&lower, &c.to_ascii_lowercase());
        let limit = (c.len().max(word.len()) / 3).max(1);
        // The first three characters (not bytes: identifiers are user text, `SAé`).
        let head: String = c.to_ascii_lowercase().chars().take(3).collect();
        let prefix_hit = c.chars().count() >= 3 && lower.starts_with(&head);
        if (d <= limit || (prefix_hit && d <= limit + 2)) && best.is_none_or(|(_, bd)| d < bd) {
            best = Some((c, d));
        }
    }
    best.map(|(c, _)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn caret_under_a_column() {
        let s = Snippet::at_column(3, "  gamma: 1.0", 10);
        assert_eq!(s.render(1), "   |\n 3 |   gamma: 1.0\n   |          ^\n");
        assert_eq!(
            Snippet::at_column(3, "x", 0).render(0),
            "  |\n3 | x\n",
            "column 0: the whole line, no caret"
        );
        // Past the end of the line: the caret stops one past its last character.
        assert_eq!(
            Snippet::at_column(12, "ab", 9).render(0),
            "   |\n12 | ab\n   |   ^\n"
        );
    }

    #[test]
    fn carets_under_a_byte_range_count_characters() {
        // `é` is two bytes: the caret column and width are in characters.
        let src = "(define\n  ; é (bad ?x)\n)";
        let start = src.find("(bad").expect("token");
        let s = Snippet::in_source(src, 2, start, start + 4).expect("inside");
        assert_eq!(s.marked, Some(6..10));
        assert_eq!(s.render(0), "  |\n2 |   ; é (bad ?x)\n  |       ^^^^\n");
        // Offsets inside a character or outside the text give no excerpt, not a panic.
        let inside = src.find('é').expect("é") + 1;
        assert_eq!(Snippet::in_source(src, 2, inside, inside + 1), None);
        assert_eq!(
            Snippet::in_source(src, 2, src.len() + 1, src.len() + 2),
            None
        );
        // An end inside a character falls back to one caret.
        let s = Snippet::in_source(src, 2, inside - 1, inside).expect("at é");
        assert_eq!(s.marked, Some(4..5));
    }

    #[test]
    fn crlf_and_tabs() {
        let src = "a\r\n\tb c\r\n";
        let start = src.find('c').expect("c");
        let s = Snippet::in_source(src, 2, start, start + 1).expect("inside");
        assert_eq!(s.text, "\tb c");
        assert_eq!(s.render(0), "  |\n2 |  b c\n  |    ^\n");
    }

    #[test]
    fn long_lines_show_a_window_around_the_caret() {
        let text = "é".repeat(1000);
        let r = Snippet {
            line: 1,
            text: &text,
            marked: Some(700..900),
        }
        .render(0);
        let lines: Vec<&str> = r.lines().collect();
        assert_eq!(lines[1].chars().count(), "1 | ".len() + MAX_EXCERPT);
        let caret = lines[2].trim_start_matches("  | ");
        assert_eq!(caret.trim_start().len(), MAX_EXCERPT / 2, "{r}");
        assert_eq!(caret.len() - caret.trim_start().len(), MAX_EXCERPT / 2);
        // A caret among the first characters: the line is shown from its start.
        let r = Snippet::at_column(1, &text, MAX_EXCERPT).render(0);
        let lines: Vec<&str> = r.lines().collect();
        assert_eq!(lines[1], format!("1 | {}", "é".repeat(MAX_EXCERPT)));
        assert_eq!(lines[2], format!("  | {}^", " ".repeat(MAX_EXCERPT - 1)));
        // A line that fits is shown whole, whatever the column.
        let short = "x".repeat(MAX_EXCERPT);
        let r = Snippet::at_column(1, &short, MAX_EXCERPT - 10).render(0);
        assert!(r.contains(&format!("1 | {short}\n")), "{r}");
    }

    #[test]
    fn suggestions_find_typos_only() {
        let c = ["gamma", "threshold", "weights"];
        assert_eq!(did_you_mean("gama", c), Some("gamma"));
        assert_eq!(did_you_mean("treshold", c), Some("threshold"));
        assert_eq!(did_you_mean("zebra", c), None);
        assert_eq!(did_you_mean("medum", ["medium", "high"]), Some("medium"));
    }

    /// Identifiers are user text: a candidate whose third byte is inside a multi-byte
    /// character (`SAé`) once panicked the prefix test.
    #[test]
    fn suggestions_take_non_ascii_identifiers() {
        assert_eq!(did_you_mean("SAx", ["SAé", "TGT"]), Some("SAé"));
        assert_eq!(did_you_mean("éé", ["ééé"]), Some("ééé"));
        assert_eq!(did_you_mean("zzzzzz", ["SAéé", "é"]), None);
    }
}
