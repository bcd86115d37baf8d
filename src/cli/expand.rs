//! `hydra-exp expand`: print the runs an experiment expands to.

use super::exit;
use std::io::Write;
use std::path::Path;

use crate::campaign::expand::{expand as expand_runs, Run};
use crate::config::{self, diag, AnyExperiment};

/// Arguments of `expand`.
pub(super) struct ExpandArgs<'a> {
    pub file: &'a Path,
    pub set: &'a [String],
    pub sweep: &'a [String],
    pub json: bool,
    pub count: bool,
    pub results: Option<&'a Path>,
}

pub(super) fn expand(a: ExpandArgs, out: &mut dyn Write, err: &mut dyn Write) -> i32 {
    let ExpandArgs {
        file,
        set,
        sweep: sweeps,
        json,
        count,
        results,
    } = a;
    let loaded = match config::load_any_experiment(file, set, sweeps) {
        Ok(s) => s,
        Err(d) => {
            let _ = write!(err, "{}", diag::render_all(&d));
            return exit::BAD_INPUT;
        }
    };
    let (runs, points, novelties, unit) = match &loaded {
        AnyExperiment::Military(sweep) => {
            let points: String = sweep
                .axes
                .iter()
                .map(|a| format!("{} {} × ", a.values().count(), a.key))
                .collect();
            (
                expand_runs(sweep),
                points,
                sweep.base.novelties.len(),
                "battles",
            )
        }
        AnyExperiment::Cartpole(c) => (
            crate::campaign::cartpole::expand(c),
            String::new(),
            c.novelties.len(),
            "episodes",
        ),
    };
    let runs = match runs {
        Ok(r) => r,
        Err(e) => {
            let _ = writeln!(err, "error: {}: {e}", loaded.display());
            return exit::BAD_INPUT;
        }
    };
    let states = match results.map(|d| crate::campaign::run::run_states(d, &runs)) {
        None => None,
        Some(Ok(s)) => Some(s),
        Some(Err(e)) => {
            let _ = writeln!(err, "error: {e}");
            return exit::BAD_INPUT;
        }
    };
    if count {
        let _ = writeln!(out, "{}", runs.len());
    } else if json {
        let value = match &states {
            None => serde_json::to_value(&runs),
            Some(s) => serde_json::to_value(&runs).map(|mut v| {
                if let Some(list) = v.as_array_mut() {
                    for (item, state) in list.iter_mut().zip(s) {
                        if let Some(o) = item.as_object_mut() {
                            o.insert("state".into(), serde_json::Value::from(*state));
                        }
                    }
                }
                v
            }),
        };
        match value.and_then(|v| serde_json::to_string_pretty(&v)) {
            Ok(s) => {
                let _ = writeln!(out, "{s}");
            }
            Err(e) => {
                let _ = writeln!(err, "error: cannot encode runs as JSON: {e}");
                return exit::FAILED;
            }
        }
    } else {
        let _ = write!(out, "{}", table(&runs, states.as_deref()));
        let f = loaded.file();
        let _ = writeln!(
            out,
            "{} runs = {points}{} fidelities × {novelties} novelties × {} agents × {} trials ({} {unit} each)",
            runs.len(),
            f.fidelities.len(),
            f.agents.len(),
            f.trials,
            f.battles
        );
        if let Some(s) = &states {
            let n = |w: &str| s.iter().filter(|x| **x == w).count();
            let _ = writeln!(out, "in {}: {} done, {} failed, {} new; --resume would run the {} new ones (a failed run keeps its record: delete its runs/<id>.json to rerun it)", results.map(|p| p.display().to_string()).unwrap_or_default(), n("done"), n("failed"), n("new"), n("new"));
        }
    }
    exit::OK
}

/// A fixed-width table of runs.
pub fn table(runs: &[Run], states: Option<&[&str]>) -> String {
    let axes: Vec<String> = runs
        .first()
        .map(|r| r.sweep.iter().map(|(k, _)| k.clone()).collect())
        .unwrap_or_default();
    let mut header = vec!["run_id"];
    header.extend(axes.iter().map(String::as_str));
    header.extend([
        "fidelity",
        "novelty",
        "class",
        "agent",
        "trial",
        "trial_seed",
        "strength",
        "applied",
        "t_n",
    ]);
    if states.is_some() {
        header.push("state");
    }
    let rows: Vec<Vec<String>> = runs
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let (s, a, t) = match &r.sampled {
                Some(x) => (
                    format!("{:.4}", x.strength),
                    format!("{}", x.applied),
                    x.t_n.to_string(),
                ),
                None => ("-".into(), "-".into(), "-".into()),
            };
            let mut row = vec![r.id.to_string()];
            row.extend(r.sweep.iter().map(|(_, v)| v.label()));
            row.extend([
                r.fidelity.name().into(),
                r.novelty.clone(),
                r.class.clone(),
                r.agent.name().into(),
                r.trial.to_string(),
                format!("{:016x}", r.trial_seed),
                s,
                a,
                t,
            ]);
            if let Some(s) = states {
                row.push(s.get(i).copied().unwrap_or("new").to_string());
            }
            row
        })
        .collect();
    let mut widths: Vec<usize> = header.iter().map(|h| h.len()).collect();
    for row in &rows {
        for (w, c) in widths.iter_mut().zip(row) {
            *w = (*w).max(c.len());
        }
    }
    let mut out = String::new();
    let line = |cells: &[String], out: &mut String| {
        let parts: Vec<String> = cells
            .iter()
            .zip(&widths)
            .map(|(c, w)| format!("{c:<w$}"))
            .collect();
        out.push_str(parts.join("  ").trim_end());
        out.push('\n');
    };
    line(
        &header.iter().map(|h| h.to_string()).collect::<Vec<_>>(),
        &mut out,
    );
    for row in &rows {
        line(row, &mut out);
    }
    out
}
