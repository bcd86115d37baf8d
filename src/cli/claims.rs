//! `hydra-exp claims DIR [--known FILE]`: judge the paper's qualitative claims on a results
//! directory ([`crate::report::claims`]) and exit non-zero unless each holds.
//!
//! `--known FILE` is a YAML map from claim id to the reason it is known not to hold (see
//! reports/paper/claims-known.yaml). A listed claim must still fail — a claim that starts
//! to hold has to leave the list — and every claim must be evaluated.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

use crate::config::diag::{Diagnostic, Location};
use crate::report::claims::{self, Verdict};
use crate::report::parquet;

fn diagnostic(file: &Path, text: &str, line: usize, column: usize, msg: String) -> Diagnostic {
    let mut d = Diagnostic::file_level(&file.display().to_string(), msg);
    d.location = Location {
        file: file.display().to_string(),
        line,
        column,
        excerpt: text.lines().nth(line.wrapping_sub(1)).map(str::to_string),
    };
    d
}

/// Reads the known-failures file: claim id → reason; the error is a rendered diagnostic.
fn read_known(file: &Path, ids: &[&str]) -> Result<BTreeMap<String, String>, String> {
    read_known_diag(file, ids).map_err(|d| d.render())
}

fn read_known_diag(file: &Path, ids: &[&str]) -> Result<BTreeMap<String, String>, Box<Diagnostic>> {
    let text = std::fs::read_to_string(file).map_err(|e| {
        Box::new(Diagnostic::file_level(
            &file.display().to_string(),
            format!("cannot read: {e}"),
        ))
    })?;
    let known: BTreeMap<String, String> = match yaml_serde::from_str::<Option<_>>(&text) {
        Ok(k) => k.unwrap_or_default(),
        Err(e) => {
            let (line, column) = e.location().map_or((0, 0), |l| (l.line(), l.column()));
            return Err(Box::new(
                diagnostic(file, &text, line, column, e.to_string())
                    .expected("a map from claim id to the reason it does not hold"),
            ));
        }
    };
    for id in known.keys() {
        if !ids.contains(&id.as_str()) {
            let line = text
                .lines()
                .position(|l| l.trim_start().starts_with(&format!("{id}:")))
                .map_or(0, |i| i + 1);
            return Err(Box::new(
                diagnostic(file, &text, line, 1, format!("unknown claim `{id}`"))
                    .expected("a claim id that `hydra-exp claims` prints"),
            ));
        }
    }
    Ok(known)
}

pub(super) fn claims(
    dir: &Path,
    known: Option<&Path>,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> i32 {
    let bp = dir.join("battles.parquet");
    let rows = match parquet::read(&bp)
        .and_then(|df| parquet::battles_from_frame(&df, &bp.display().to_string()))
    {
        Ok(r) => r,
        Err(e) => {
            let _ = writeln!(err, "error: {e}");
            return super::EXIT_BAD_INPUT;
        }
    };
    let claims = claims::evaluate(&rows);
    let ids: Vec<&str> = claims.iter().map(|c| c.id.as_str()).collect();
    let known = match known.map(|k| read_known(k, &ids)) {
        None => BTreeMap::new(),
        Some(Ok(k)) => k,
        Some(Err(d)) => {
            let _ = write!(err, "{d}");
            return super::EXIT_BAD_INPUT;
        }
    };
    let mut bad = 0;
    for c in &claims {
        let listed = known.get(&c.id);
        let (mark, ok) = match (c.verdict, listed) {
            (Verdict::Holds, None) => ("holds", true),
            (Verdict::Fails, Some(_)) => ("does not hold (known)", true),
            (Verdict::Fails, None) => ("DOES NOT HOLD", false),
            (Verdict::Holds, Some(_)) => ("HOLDS but is listed as known not to: remove it", false),
            (Verdict::NotEvaluated, _) => ("NOT EVALUATED", false),
        };
        bad += usize::from(!ok);
        let _ = writeln!(out, "{mark:<13} {}: {}", c.id, c.statement);
        let _ = writeln!(out, "              {}", c.measured);
        if let Some(why) = listed {
            let _ = writeln!(out, "              known: {why}");
        }
    }
    let holding = claims
        .iter()
        .filter(|c| c.verdict == Verdict::Holds)
        .count();
    let _ = writeln!(
        out,
        "{holding} of {} claims hold, {} known not to; {bad} unexpected",
        claims.len(),
        known.len()
    );
    if bad == 0 {
        super::EXIT_OK
    } else {
        super::EXIT_FAILED
    }
}
