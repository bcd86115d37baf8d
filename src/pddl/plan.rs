//! Timed plans: the `time: (action args) [duration]` text format printed by Nyx and ENHSP.
//!
//! Owns reading and printing plans; it knows no domain (names are not resolved here).
//! Format, one happening per line: `0.5: (move a b)`, optionally followed by `[d]` (the
//! duration of a durative action, see `durative::expand_plan`; ignored on instantaneous
//! actions). `;` starts a comment. A line
//! `t: @planend` (also `@end`, case-insensitive) marks the plan's end time, after which
//! the goal is checked; without it the plan ends at its last happening. Lines such as
//! ENHSP's `t: -----waiting---- [d]` are accepted and ignored. Happenings must be sorted
//! by time; happenings at the same time run in file order.

use super::error::{Diagnostic, ErrorKind, Span};
use std::sync::Arc;

/// One happening of a plan.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanStep {
    /// Time point (≥ 0).
    pub time: f64,
    /// Action name (lower-case).
    pub name: String,
    /// Object arguments (lower-case).
    pub args: Vec<String>,
    /// `[d]` suffix, if present (a durative action's duration; ignored on instantaneous
    /// actions).
    pub duration: Option<f64>,
    /// Where the step was written.
    pub span: Span,
}

/// A timed plan.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Plan {
    /// Happenings in order.
    pub steps: Vec<PlanStep>,
    /// Explicit end time (`t: @planend`), if any.
    pub end_time: Option<f64>,
}

fn perr<T>(span: &Span, msg: impl Into<String>) -> Result<T, Diagnostic> {
    Err(Diagnostic::error(ErrorKind::Plan, span, msg))
}

fn parse_time(s: &str, span: &Span) -> Result<f64, Diagnostic> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => perr(span, format!("invalid time `{}`", s.trim())),
    }
}

/// Parse a plan. `file` names the source in spans.
pub fn parse_plan(text: &str, file: &str) -> Result<Plan, Diagnostic> {
    let file: Arc<str> = Arc::from(file);
    let mut plan = Plan::default();
    let mut offset = 0usize;
    for (lineno, raw) in text.split('\n').enumerate() {
        let line_start = offset;
        offset += raw.len() + 1;
        let content = raw.split(';').next().unwrap_or("");
        if content.trim().is_empty() {
            continue;
        }
        let lead = content.len() - content.trim_start().len();
        let span = Span {
            file: file.clone(),
            line: u32::try_from(lineno + 1).unwrap_or(u32::MAX),
            col: u32::try_from(content[..lead].chars().count() + 1).unwrap_or(u32::MAX),
            start: u32::try_from(line_start + lead).unwrap_or(u32::MAX),
            end: u32::try_from(line_start + content.trim_end().len()).unwrap_or(u32::MAX),
        };
        let Some((time_s, rest)) = content.split_once(':') else {
            return perr(&span, "expected `time: (action args)`");
        };
        let time = parse_time(time_s, &span)?;
        let rest = rest.trim();
        let lower = rest.to_lowercase();
        if lower == "@planend" || lower == "@end" || lower == "(@planend)" {
            plan.end_time = Some(time);
            continue;
        }
        if lower.starts_with("---") {
            continue;
        }
        let Some(open) = rest.strip_prefix('(') else {
            return perr(&span, "expected `(action args)` after the time");
        };
        let Some((inside, after)) = open.split_once(')') else {
            return perr(&span, "missing `)`");
        };
        let mut words = inside.split_whitespace().map(str::to_lowercase);
        let Some(name) = words.next() else {
            return perr(&span, "empty action `()`");
        };
        let args: Vec<String> = words.collect();
        let after = after.trim();
        let duration = if after.is_empty() {
            None
        } else if let Some(d) = after.strip_prefix('[').and_then(|x| x.strip_suffix(']')) {
            Some(parse_time(d, &span)?)
        } else {
            return perr(&span, format!("unexpected text `{after}` after the action"));
        };
        if let Some(prev) = plan.steps.last() {
            if time < prev.time {
                return perr(&span, "happenings must be sorted by time");
            }
        }
        plan.steps.push(PlanStep {
            time,
            name,
            args,
            duration,
            span,
        });
    }
    Ok(plan)
}

/// Print a plan in the same format (times with up to 6 decimals trimmed).
pub fn print_plan(plan: &Plan) -> String {
    let mut out = String::new();
    for s in &plan.steps {
        out.push_str(&format!("{}: ({}", s.time, s.name));
        for a in &s.args {
            out.push(' ');
            out.push_str(a);
        }
        out.push(')');
        if let Some(d) = s.duration {
            out.push_str(&format!(" [{d}]"));
        }
        out.push('\n');
    }
    if let Some(t) = plan.end_time {
        out.push_str(&format!("{t}: @planend\n"));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_nyx_style_lines() {
        let p = parse_plan(
            "; comment\n0.000: (Accelerate) [0.000]\n  1.5: (move a B)\n2: @PlanEnd\n",
            "p",
        )
        .unwrap();
        assert_eq!(p.steps.len(), 2);
        assert_eq!(p.steps[1].args, vec!["a", "b"]);
        assert_eq!(p.steps[0].duration, Some(0.0));
        assert_eq!(p.end_time, Some(2.0));
        assert!(parse_plan("1: (a)\n0: (b)\n", "p").is_err());
        assert!(parse_plan("x: (a)\n", "p").is_err());
    }
}
