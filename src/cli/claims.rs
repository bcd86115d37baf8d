//! `hydra-exp claims DIR [--known FILE]`: judge the paper's qualitative claims on a results
//! directory ([`crate::report::claims`]) and exit non-zero unless each holds.
//!
//! `--known FILE` is a YAML map from claim id to the reason it is known not to hold (see
//! reports/paper/claims-known.yaml). A listed claim must still fail — a claim that starts
//! to hold has to leave the list — and every claim must be evaluated. `--differences FILE`
//! also requires every far (or not compared) cell of the paper's tables to be named in FILE
//! by its id ([`crate::report::agreement`]).

use super::exit;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

use std::sync::Arc;

use yaml_serde::Value;

use crate::config::diag::{ConfigError, KeyPath, Location};
use crate::config::load::{kind_name, parse_yaml, read_error_diag, read_source, Loaded, Origin};
use crate::report::agreement;
use crate::report::cells::{cells, Columns};
use crate::report::claims::{self, Verdict};

/// Reads the known-failures file: claim id → reason; the error is a rendered diagnostic.
fn read_known(file: &Path, ids: &[&str]) -> Result<BTreeMap<String, String>, String> {
    read_known_diag(file, ids).map_err(|d| d.render())
}

/// The known-failures file through the configuration reader (size bound, UTF-8 and YAML
/// errors with their place, keys located by the parser); an empty file lists nothing.
fn read_known_diag(
    file: &Path,
    ids: &[&str],
) -> Result<BTreeMap<String, String>, Box<ConfigError>> {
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
                ConfigError::file_level(&display, format!("the top level is {}", kind_name(other)))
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
    differences: Option<&Path>,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> i32 {
    let rows = match crate::report::markdown::read_battles(dir) {
        Ok(r) => r,
        Err(e) => {
            let _ = writeln!(err, "error: {e}");
            return exit::BAD_INPUT;
        }
    };
    let differences = match differences.map(|p| (p, std::fs::read_to_string(p))) {
        None => None,
        Some((_, Ok(text))) => Some(text),
        Some((p, Err(e))) => {
            let _ = writeln!(err, "error: cannot read {}: {e}", p.display());
            return exit::BAD_INPUT;
        }
    };
    let seed = crate::report::markdown::Context::of_dir(dir).seed;
    let grouped = cells(&rows);
    let columns = Columns::new(&grouped, seed);
    let claims = claims::evaluate(&columns);
    let ids: Vec<&str> = claims.iter().map(|c| c.id.as_str()).collect();
    let known = match known.map(|k| read_known(k, &ids)) {
        None => BTreeMap::new(),
        Some(Ok(k)) => k,
        Some(Err(d)) => {
            let _ = write!(err, "{d}");
            return exit::BAD_INPUT;
        }
    };
    let mut bad = 0;
    for c in &claims {
        let listed = known.get(&c.id);
        let (mark, ok) = match (c.verdict, listed) {
            (Verdict::Holds, None) => ("holds".to_string(), true),
            (Verdict::Contradicted | Verdict::Inconclusive, Some(_)) => {
                (format!("{} (known)", c.verdict.text()), true)
            }
            (Verdict::Contradicted | Verdict::Inconclusive, None) => {
                (c.verdict.text().to_uppercase(), false)
            }
            (Verdict::Holds, Some(_)) => (
                "HOLDS but is listed as known not to: remove it".to_string(),
                false,
            ),
            (Verdict::NotEvaluated, _) => ("NOT EVALUATED".to_string(), false),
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
    if let Some(text) = differences {
        let cells = agreement::paper_cells(&columns);
        let missing = agreement::unexplained(&cells, &text);
        for c in &missing {
            let _ = writeln!(
                out,
                "NO REASON    {} is {} (ours {}, paper {}) but the differences file does not name it",
                c.id,
                c.verdict.text(),
                c.ours.map_or_else(|| "—".to_string(), |e| e.short(1)),
                c.paper
            );
        }
        let far = cells.iter().filter(|c| c.verdict.needs_reason()).count();
        let _ = writeln!(
            out,
            "{far} far or not compared paper cells, {} without a reason",
            missing.len()
        );
        bad += missing.len();
    }
    if bad == 0 {
        exit::OK
    } else {
        exit::FAILED
    }
}
