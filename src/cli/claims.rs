//! `hydra-exp claims DIR [--known FILE]`: judge the paper's qualitative claims on a results
//! directory ([`crate::report::claims`]) and exit non-zero unless each holds.
//!
//! `--known FILE` is a YAML map from claim id to the reason it is known not to hold (see
//! reports/paper/claims-known.yaml). A listed claim must still fail — a claim that starts
//! to hold has to leave the list — and every claim must be evaluated.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

use std::sync::Arc;

use yaml_serde::Value;

use crate::config::diag::{Diagnostic, KeyPath, Location};
use crate::config::load::{kind_name, parse_yaml, read_error_diag, read_source, Loaded, Origin};
use crate::report::claims::{self, Verdict};
use crate::report::parquet;

/// Reads the known-failures file: claim id → reason; the error is a rendered diagnostic.
fn read_known(file: &Path, ids: &[&str]) -> Result<BTreeMap<String, String>, String> {
    read_known_diag(file, ids).map_err(|d| d.render())
}

/// The known-failures file through the configuration reader (size bound, UTF-8 and YAML
/// errors with their place, keys located by the parser); an empty file lists nothing.
fn read_known_diag(file: &Path, ids: &[&str]) -> Result<BTreeMap<String, String>, Box<Diagnostic>> {
    const EXPECTED: &str = "a map from claim id to the reason it does not hold";
    let source =
        Arc::new(read_source(file).map_err(|e| Box::new(read_error_diag(file, &e, None)))?);
    let value = parse_yaml(&source)?;
    let (display, first_line) = (source.display.clone(), source.line(1));
    let doc = Loaded {
        value,
        origins: vec![Origin::File {
            source,
            prefix: KeyPath::root(),
        }],
    };
    let map = match &doc.value {
        Value::Null => return Ok(BTreeMap::new()),
        Value::Mapping(m) => m,
        other => {
            let mut d =
                Diagnostic::file_level(&display, format!("the top level is {}", kind_name(other)))
                    .expected(EXPECTED);
            d.location = Location {
                file: display,
                line: 1,
                column: 1,
                excerpt: first_line,
            };
            return Err(Box::new(d));
        }
    };
    let mut known = BTreeMap::new();
    for (key, why) in map {
        let Some(id) = key.as_str() else {
            return Err(Box::new(
                doc.diag(&KeyPath::root(), format!("a {} key", kind_name(key)))
                    .expected(EXPECTED),
            ));
        };
        let at = KeyPath::root().key(id);
        if !ids.contains(&id) {
            let mut d = doc
                .diag(&at, format!("unknown claim `{id}`"))
                .expected("a claim id that `hydra-exp claims` prints");
            d.location = doc.locate(&at, true);
            return Err(Box::new(d));
        }
        let Some(why) = why.as_str() else {
            return Err(Box::new(
                doc.diag(&at, format!("the reason is {}", kind_name(why)))
                    .expected("the reason, as text"),
            ));
        };
        known.insert(id.to_string(), why.to_string());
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
