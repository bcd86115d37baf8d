//! Parquet I/O through polars: battle rows to a DataFrame and back, and atomic writes.
//!
//! Invariants: column order and types are fixed by [`BATTLES_SCHEMA_VERSION`]; files are
//! written to a temporary name in the same directory, synced, then renamed, so a crash
//! never leaves a half-written file under the final name; the writer is single-threaded
//! with fixed options so the bytes depend only on the rows.

use std::fs::File;
use std::path::Path;

use polars::prelude::*;

use crate::config::experiment::AgentKind;
use crate::config::sweep::{column_of, AxisType, AxisValue};
use crate::results::record::{BattleRow, Episode, Status, TimingRow};
use crate::world::{AbortReason, Fidelity};

/// Version of the battles.parquet schema; bump when a column changes.
pub const BATTLES_SCHEMA_VERSION: u32 = 1;

/// Errors of Parquet I/O.
#[derive(Debug, thiserror::Error)]
pub enum ParquetError {
    /// Polars failed.
    #[error("{path}: {source}")]
    Polars {
        /// The file.
        path: String,
        /// The polars error.
        source: PolarsError,
    },
    /// The file system failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A column is missing or has the wrong type.
    #[error("{path}: column `{column}`: {problem}")]
    Schema {
        /// The file.
        path: String,
        /// The column.
        column: String,
        /// What is wrong.
        problem: String,
    },
}

fn col<T>(name: &str, v: Vec<T>) -> Column
where
    Series: NamedFrom<Vec<T>, [T]>,
{
    Series::new(name.into(), v).into_column()
}

/// battles.parquet columns, in order.
pub fn battles_frame(rows: &[BattleRow]) -> PolarsResult<DataFrame> {
    let s = |f: fn(&BattleRow) -> String| rows.iter().map(f).collect::<Vec<String>>();
    let os =
        |f: fn(&BattleRow) -> Option<String>| rows.iter().map(f).collect::<Vec<Option<String>>>();
    let b = |f: fn(&BattleRow) -> bool| rows.iter().map(f).collect::<Vec<bool>>();
    // A CartPole frame (rows with an episode) has no battlefield outcome: those columns are
    // null in it, and `steps` and `score` follow the fixed columns. A battlefield frame is
    // exactly as before CartPole existed.
    let episodes = rows.iter().any(|r| r.episode.is_some());
    let outcome = |name: &str, c: Column| {
        if episodes {
            Column::full_null(name.into(), rows.len(), c.dtype())
        } else {
            c
        }
    };
    let columns = vec![
        col("run_id", s(|r| r.run_id.clone())),
        col("experiment", s(|r| r.experiment.clone())),
        col("fidelity", s(|r| r.fidelity.name().into())),
        col("agent", s(|r| r.agent.name().into())),
        col("novelty", s(|r| r.novelty.clone())),
        col("novelty_class", s(|r| r.novelty_class.clone())),
        col(
            "novelty_strength",
            rows.iter()
                .map(|r| r.novelty_strength)
                .collect::<Vec<Option<f64>>>(),
        ),
        col(
            "novelty_applied",
            rows.iter()
                .map(|r| r.novelty_applied)
                .collect::<Vec<Option<f64>>>(),
        ),
        col(
            "t_n",
            rows.iter().map(|r| r.t_n).collect::<Vec<Option<u32>>>(),
        ),
        col("trial", rows.iter().map(|r| r.trial).collect::<Vec<u32>>()),
        col(
            "battle",
            rows.iter().map(|r| r.battle).collect::<Vec<u32>>(),
        ),
        col("seed", rows.iter().map(|r| r.seed).collect::<Vec<u64>>()),
        col("novelty_active", b(|r| r.novelty_active)),
        col("detected", b(|r| r.detected)),
        col(
            "inconsistency",
            rows.iter()
                .map(|r| r.inconsistency)
                .collect::<Vec<Option<f64>>>(),
        ),
        col("repaired", b(|r| r.repaired)),
        col("repair_mmos", os(|r| r.repair_mmos.clone())),
        col(
            "repair_candidates",
            rows.iter()
                .map(|r| r.repair_candidates)
                .collect::<Vec<u32>>(),
        ),
        col(
            "repairs_revisited",
            rows.iter()
                .map(|r| r.repairs_revisited)
                .collect::<Vec<u32>>(),
        ),
        col(
            "inconsistency_after_repair",
            rows.iter()
                .map(|r| r.inconsistency_after_repair)
                .collect::<Vec<Option<f64>>>(),
        ),
        outcome(
            "target_destroyed",
            col("target_destroyed", b(|r| r.target_destroyed)),
        ),
        outcome(
            "aircraft_survived",
            col("aircraft_survived", b(|r| r.aircraft_survived)),
        ),
        outcome(
            "no_fire_entity_destroyed",
            col(
                "no_fire_entity_destroyed",
                b(|r| r.no_fire_entity_destroyed),
            ),
        ),
        outcome(
            "protected_destroyed",
            col(
                "protected_destroyed",
                rows.iter()
                    .map(|r| r.protected_destroyed)
                    .collect::<Vec<u32>>(),
            ),
        ),
        outcome(
            "target_destroyed_roe",
            col("target_destroyed_roe", b(|r| r.target_destroyed_roe)),
        ),
        outcome("aborted", col("aborted", b(|r| r.aborted))),
        outcome(
            "abort_reason",
            col(
                "abort_reason",
                os(|r| r.abort_reason.map(|a| a.name().into())),
            ),
        ),
        col(
            "plan_length",
            rows.iter().map(|r| r.plan_length).collect::<Vec<u32>>(),
        ),
        col(
            "nodes_expanded",
            rows.iter().map(|r| r.nodes_expanded).collect::<Vec<u64>>(),
        ),
        col("status", s(|r| r.status.name().to_string())),
        col("error", os(|r| r.error.clone())),
    ];
    let mut columns = columns;
    if episodes {
        columns.push(col(
            "steps",
            rows.iter()
                .map(|r| r.episode.map(|e| e.steps))
                .collect::<Vec<Option<u32>>>(),
        ));
        columns.push(col(
            "score",
            rows.iter()
                .map(|r| r.episode.map(|e| e.score))
                .collect::<Vec<Option<f64>>>(),
        ));
        columns.push(col(
            "constant_error_steps",
            rows.iter()
                .map(|r| r.episode.and_then(|e| e.constant_error_steps))
                .collect::<Vec<Option<f64>>>(),
        ));
    }
    columns.extend(sweep_columns(&rows.iter().collect::<Vec<_>>()));
    DataFrame::new(rows.len(), columns)
}

/// One typed column `sweep.<key>` per sweep axis of `rows` (none without a sweep), in the
/// axes' order: Boolean, Int64, Float64 or String, the narrowest that holds every value.
fn sweep_columns(rows: &[&BattleRow]) -> Vec<Column> {
    let Some(first) = rows.first() else {
        return Vec::new();
    };
    first
        .sweep
        .iter()
        .map(|(key, _)| {
            let values: Vec<Option<&AxisValue>> = rows.iter().map(|r| r.axis(key)).collect();
            let present: Vec<&AxisValue> = values.iter().flatten().copied().collect();
            let name = column_of(key);
            match AxisType::of(&present) {
                AxisType::Bool => col(
                    &name,
                    each(&values, |v| match v {
                        AxisValue::Bool(b) => Some(*b),
                        _ => None,
                    }),
                ),
                AxisType::Int => col(
                    &name,
                    each(&values, |v| match v {
                        AxisValue::Int(i) => Some(*i),
                        _ => None,
                    }),
                ),
                AxisType::Float => col(&name, each(&values, AxisValue::as_f64)),
                AxisType::Text => col(&name, each(&values, |v| Some(v.label()))),
            }
        })
        .collect()
}

/// `f` of each present value (null where a row lacks the axis or `f` has no value).
fn each<T>(values: &[Option<&AxisValue>], f: impl Fn(&AxisValue) -> Option<T>) -> Vec<Option<T>> {
    values.iter().map(|v| v.and_then(&f)).collect()
}

/// The sweep columns of a frame back as each row's axis values.
fn sweep_from_frame(
    df: &DataFrame,
    path: &str,
) -> Result<Vec<Vec<(String, AxisValue)>>, ParquetError> {
    let mut out = vec![Vec::new(); df.height()];
    for c in df.columns() {
        let Some(key) = c.name().strip_prefix("sweep.") else {
            continue;
        };
        let schema = |e: PolarsError| ParquetError::Schema {
            path: path.to_string(),
            column: c.name().to_string(),
            problem: e.to_string(),
        };
        let values: Vec<Option<AxisValue>> = match c.dtype() {
            DataType::Boolean => c
                .bool()
                .map_err(schema)?
                .iter()
                .map(|v| v.map(AxisValue::Bool))
                .collect(),
            DataType::Int64 => c
                .i64()
                .map_err(schema)?
                .iter()
                .map(|v| v.map(AxisValue::Int))
                .collect(),
            DataType::Float64 => c
                .f64()
                .map_err(schema)?
                .iter()
                .map(|v| v.map(AxisValue::Float))
                .collect(),
            DataType::String => c
                .str()
                .map_err(schema)?
                .iter()
                .map(|v| v.map(|s| AxisValue::Text(s.to_string())))
                .collect(),
            other => {
                return Err(ParquetError::Schema {
                    path: path.to_string(),
                    column: c.name().to_string(),
                    problem: format!("a sweep column of type {other}"),
                })
            }
        };
        for (row, v) in out.iter_mut().zip(values) {
            if let Some(v) = v {
                row.push((key.to_string(), v));
            }
        }
    }
    Ok(out)
}

/// timings.parquet columns, in order.
pub fn timings_frame(rows: &[TimingRow]) -> PolarsResult<DataFrame> {
    let f = |g: fn(&TimingRow) -> f64| rows.iter().map(g).collect::<Vec<f64>>();
    let columns = vec![
        col(
            "run_id",
            rows.iter()
                .map(|r| r.run_id.clone())
                .collect::<Vec<String>>(),
        ),
        col(
            "battle",
            rows.iter().map(|r| r.battle).collect::<Vec<u32>>(),
        ),
        col("planning_s", f(|r| r.planning_s)),
        col("repair_s", f(|r| r.repair_s)),
        col("simulation_s", f(|r| r.simulation_s)),
        col("judging_s", f(|r| r.judging_s)),
        col("battle_s", f(|r| r.battle_s)),
    ];
    DataFrame::new(rows.len(), columns)
}

/// trials.parquet: one row per run (campaign) with its SAIL-ON trial metrics; metrics are
/// null for a campaign with a failed battle (never imputed).
pub fn trials_frame(battles: &[BattleRow]) -> PolarsResult<DataFrame> {
    use crate::metrics::{BattleRecord, Campaign, TrialMetrics};
    let mut runs: Vec<(&BattleRow, Vec<&BattleRow>)> = Vec::new();
    for b in battles {
        match runs.last_mut() {
            Some((first, list)) if first.run_id == b.run_id => list.push(b),
            _ => runs.push((b, vec![b])),
        }
    }
    #[derive(Default)]
    struct Columns {
        run_id: Vec<String>,
        fidelity: Vec<String>,
        agent: Vec<String>,
        novelty: Vec<String>,
        class: Vec<String>,
        trial: Vec<u32>,
        t_n: Vec<Option<u32>>,
        battles: Vec<u32>,
        status: Vec<String>,
        first: Vec<Option<u32>>,
        fp: Vec<Option<u32>>,
        tn: Vec<Option<u32>>,
        tp: Vec<Option<u32>>,
        fneg: Vec<Option<u32>>,
        cdt: Vec<Option<bool>>,
        fp_trial: Vec<Option<bool>>,
        fn_trial: Vec<Option<bool>>,
    }
    let mut c = Columns::default();
    for (first, list) in &runs {
        let records: Vec<BattleRecord> = list.iter().map(|b| b.metrics_record()).collect();
        let tm = TrialMetrics::compute(&Campaign {
            t_n: first.t_n,
            battles: &records,
            has_detector: first.agent != AgentKind::Baseline,
        })
        .ok();
        c.run_id.push(first.run_id.clone());
        c.fidelity.push(first.fidelity.name().into());
        c.agent.push(first.agent.name().into());
        c.novelty.push(first.novelty.clone());
        c.class.push(first.novelty_class.clone());
        c.trial.push(first.trial);
        c.t_n.push(first.t_n);
        c.battles.push(list.len() as u32);
        c.status.push(if tm.is_some() {
            "ok".into()
        } else {
            "failed".into()
        });
        c.first
            .push(tm.as_ref().and_then(|t| t.first_detect_battle));
        c.fp.push(tm.as_ref().map(|t| t.false_positives));
        c.tn.push(tm.as_ref().map(|t| t.true_negatives));
        c.tp.push(tm.as_ref().map(|t| t.true_positives));
        c.fneg.push(tm.as_ref().map(|t| t.false_negatives));
        c.cdt.push(tm.as_ref().map(|t| t.is_cdt));
        c.fp_trial.push(tm.as_ref().map(|t| t.is_fp_trial));
        c.fn_trial.push(tm.as_ref().map(|t| t.is_fn_trial));
    }
    let n = c.run_id.len();
    let firsts: Vec<&BattleRow> = runs.iter().map(|(first, _)| *first).collect();
    let mut columns = vec![
        col("run_id", c.run_id),
        col("fidelity", c.fidelity),
        col("agent", c.agent),
        col("novelty", c.novelty),
        col("novelty_class", c.class),
        col("trial", c.trial),
        col("t_n", c.t_n),
        col("battles", c.battles),
        col("status", c.status),
        col("first_detect_battle", c.first),
        col("false_positives", c.fp),
        col("true_negatives", c.tn),
        col("true_positives", c.tp),
        col("false_negatives", c.fneg),
        col("is_cdt", c.cdt),
        col("is_fp_trial", c.fp_trial),
        col("is_fn_trial", c.fn_trial),
    ];
    columns.extend(sweep_columns(&firsts));
    DataFrame::new(n, columns)
}

/// repairs.parquet: one row per accepted repair.
pub fn repairs_frame(battles: &[BattleRow]) -> PolarsResult<DataFrame> {
    let r: Vec<&BattleRow> = battles.iter().filter(|b| b.repaired).collect();
    let mut columns = vec![
        col(
            "run_id",
            r.iter().map(|b| b.run_id.clone()).collect::<Vec<_>>(),
        ),
        col("battle", r.iter().map(|b| b.battle).collect::<Vec<_>>()),
        col(
            "novelty",
            r.iter().map(|b| b.novelty.clone()).collect::<Vec<_>>(),
        ),
        col(
            "repair_mmos",
            r.iter().map(|b| b.repair_mmos.clone()).collect::<Vec<_>>(),
        ),
        col(
            "inconsistency_before",
            r.iter().map(|b| b.inconsistency).collect::<Vec<_>>(),
        ),
        col(
            "inconsistency_after",
            r.iter()
                .map(|b| b.inconsistency_after_repair)
                .collect::<Vec<_>>(),
        ),
        col(
            "repair_candidates",
            r.iter().map(|b| b.repair_candidates).collect::<Vec<_>>(),
        ),
    ];
    columns.extend(sweep_columns(&r));
    DataFrame::new(r.len(), columns)
}

/// Writes `df` to `path` atomically ([`crate::atomic`]).
pub fn write_atomic(path: &Path, df: &mut DataFrame) -> Result<(), ParquetError> {
    let shown = path.display().to_string();
    crate::atomic::write_with(path, |file| {
        ParquetWriter::new(file)
            .with_compression(ParquetCompression::Zstd(None))
            .with_statistics(StatisticsOptions::full())
            .set_parallel(false)
            .finish(df)
            .map(|_| ())
    })
    .map_err(|e| match e {
        crate::atomic::Error::Io(source) => ParquetError::Io {
            path: shown,
            source,
        },
        crate::atomic::Error::Write(source) => ParquetError::Polars {
            path: shown,
            source,
        },
    })
}

/// Reads a Parquet file.
pub fn read(path: &Path) -> Result<DataFrame, ParquetError> {
    let shown = path.display().to_string();
    let file = File::open(path).map_err(|source| ParquetError::Io {
        path: shown.clone(),
        source,
    })?;
    ParquetReader::new(file)
        .finish()
        .map_err(|source| ParquetError::Polars {
            path: shown,
            source,
        })
}

/// Battle rows back from a battles.parquet frame (for resume, merge and recounts).
pub fn battles_from_frame(df: &DataFrame, path: &str) -> Result<Vec<BattleRow>, ParquetError> {
    let schema = |column: &str, problem: String| ParquetError::Schema {
        path: path.to_string(),
        column: column.to_string(),
        problem,
    };
    let get = |name: &str| df.column(name).map_err(|e| schema(name, e.to_string()));
    let strs = |name: &str| -> Result<Vec<Option<String>>, ParquetError> {
        let c = get(name)?;
        let ca = c.str().map_err(|e| schema(name, e.to_string()))?;
        Ok(ca.iter().map(|v| v.map(str::to_string)).collect())
    };
    let bools = |name: &str| -> Result<Vec<Option<bool>>, ParquetError> {
        Ok(get(name)?
            .bool()
            .map_err(|e| schema(name, e.to_string()))?
            .iter()
            .collect())
    };
    let u32s = |name: &str| -> Result<Vec<Option<u32>>, ParquetError> {
        Ok(get(name)?
            .u32()
            .map_err(|e| schema(name, e.to_string()))?
            .iter()
            .collect())
    };
    let u64s = |name: &str| -> Result<Vec<Option<u64>>, ParquetError> {
        Ok(get(name)?
            .u64()
            .map_err(|e| schema(name, e.to_string()))?
            .iter()
            .collect())
    };
    let f64s = |name: &str| -> Result<Vec<Option<f64>>, ParquetError> {
        Ok(get(name)?
            .f64()
            .map_err(|e| schema(name, e.to_string()))?
            .iter()
            .collect())
    };
    let (run_id, experiment, fidelity, agent, novelty, class) = (
        strs("run_id")?,
        strs("experiment")?,
        strs("fidelity")?,
        strs("agent")?,
        strs("novelty")?,
        strs("novelty_class")?,
    );
    let (strength, applied, t_n, trial, battle, seed) = (
        f64s("novelty_strength")?,
        f64s("novelty_applied")?,
        u32s("t_n")?,
        u32s("trial")?,
        u32s("battle")?,
        u64s("seed")?,
    );
    let (active, detected, inconsistency, repaired, mmos, candidates, after) = (
        bools("novelty_active")?,
        bools("detected")?,
        f64s("inconsistency")?,
        bools("repaired")?,
        strs("repair_mmos")?,
        u32s("repair_candidates")?,
        f64s("inconsistency_after_repair")?,
    );
    let (protected, roe) = (u32s("protected_destroyed")?, bools("target_destroyed_roe")?);
    let revisited = u32s("repairs_revisited")?;
    let (target, survived, nfe, aborted, reason, plan_length, nodes, status, error) = (
        bools("target_destroyed")?,
        bools("aircraft_survived")?,
        bools("no_fire_entity_destroyed")?,
        bools("aborted")?,
        strs("abort_reason")?,
        u32s("plan_length")?,
        u64s("nodes_expanded")?,
        strs("status")?,
        strs("error")?,
    );
    // CartPole frames only: an episode's steps, score and the model's error in MMO steps
    // (a column added after the first CartPole results: absent reads as null).
    let (steps, score) = if df.column("score").is_ok() {
        (u32s("steps")?, f64s("score")?)
    } else {
        (vec![None; df.height()], vec![None; df.height()])
    };
    let constant_error_steps = if df.column("constant_error_steps").is_ok() {
        f64s("constant_error_steps")?
    } else {
        vec![None; df.height()]
    };
    let mut sweeps = sweep_from_frame(df, path)?.into_iter();
    let mut out = Vec::with_capacity(df.height());
    for i in 0..df.height() {
        let req = |v: &Option<String>, c: &str| {
            v.clone()
                .ok_or_else(|| schema(c, format!("null in row {i}")))
        };
        out.push(BattleRow {
            run_id: req(&run_id[i], "run_id")?,
            experiment: req(&experiment[i], "experiment")?,
            fidelity: named(&fidelity[i], i, Fidelity::parse).map_err(|p| schema("fidelity", p))?,
            agent: named(&agent[i], i, AgentKind::parse).map_err(|p| schema("agent", p))?,
            novelty: req(&novelty[i], "novelty")?,
            novelty_class: req(&class[i], "novelty_class")?,
            novelty_strength: strength[i],
            novelty_applied: applied[i],
            t_n: t_n[i],
            trial: trial[i].unwrap_or_default(),
            battle: battle[i].unwrap_or_default(),
            seed: seed[i].unwrap_or_default(),
            novelty_active: active[i].unwrap_or_default(),
            detected: detected[i].unwrap_or_default(),
            inconsistency: inconsistency[i],
            repaired: repaired[i].unwrap_or_default(),
            repair_mmos: mmos[i].clone(),
            repair_candidates: candidates[i].unwrap_or_default(),
            repairs_revisited: revisited[i].unwrap_or_default(),
            inconsistency_after_repair: after[i],
            target_destroyed: target[i].unwrap_or_default(),
            aircraft_survived: survived[i].unwrap_or_default(),
            no_fire_entity_destroyed: nfe[i].unwrap_or_default(),
            protected_destroyed: protected[i].unwrap_or_default(),
            target_destroyed_roe: roe[i].unwrap_or_default(),
            aborted: aborted[i].unwrap_or_default(),
            abort_reason: match &reason[i] {
                None => None,
                some => Some(
                    named(some, i, AbortReason::parse).map_err(|p| schema("abort_reason", p))?,
                ),
            },
            plan_length: plan_length[i].unwrap_or_default(),
            nodes_expanded: nodes[i].unwrap_or_default(),
            status: match status[i].as_deref() {
                Some("ok") => Status::Ok,
                Some("failed") => Status::Failed,
                other => {
                    return Err(schema(
                        "status",
                        format!("row {i}: {other:?} is not ok or failed"),
                    ))
                }
            },
            error: error[i].clone(),
            sweep: sweeps.next().unwrap_or_default(),
            episode: match (steps[i], score[i]) {
                (Some(steps), Some(score)) => Some(Episode {
                    steps,
                    score,
                    constant_error_steps: constant_error_steps[i],
                }),
                _ => None,
            },
        });
    }
    Ok(out)
}

/// The value a name column holds in row `i`: present, and one of `parse`'s names; else
/// what is wrong with it.
fn named<T>(v: &Option<String>, i: usize, parse: fn(&str) -> Option<T>) -> Result<T, String> {
    let text = v.as_deref().ok_or_else(|| format!("null in row {i}"))?;
    parse(text).ok_or_else(|| format!("unknown value `{text}` in row {i}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(battle: u32) -> BattleRow {
        BattleRow {
            run_id: "0123456789abcdef".into(),
            experiment: "t".into(),
            fidelity: Fidelity::Medium,
            agent: AgentKind::Hydra,
            novelty: "sam_range".into(),
            novelty_class: "agent".into(),
            novelty_strength: Some(1.25),
            novelty_applied: Some(1.0),
            t_n: Some(5),
            trial: 0,
            battle,
            seed: u64::MAX - 3,
            novelty_active: battle >= 5,
            detected: battle == 5,
            inconsistency: Some(if battle == 5 { 20.0 } else { 0.0 }),
            repaired: battle == 5,
            repair_mmos: (battle == 5).then(|| "red_weapon_range SAM +1".to_string()),
            repair_candidates: if battle == 5 { 12 } else { 0 },
            repairs_revisited: u32::from(battle == 9),
            inconsistency_after_repair: (battle == 5).then_some(1.0),
            target_destroyed: true,
            aircraft_survived: battle != 5,
            no_fire_entity_destroyed: battle == 7,
            protected_destroyed: u32::from(battle == 7) * 2,
            target_destroyed_roe: battle != 7,
            aborted: false,
            abort_reason: None,
            plan_length: 31,
            nodes_expanded: 1234,
            status: Status::Ok,
            error: None,
            sweep: Vec::new(),
            episode: None,
        }
    }

    #[test]
    fn sweep_columns_are_typed_and_round_trip() {
        let rows: Vec<BattleRow> = (0..4)
            .map(|b| BattleRow {
                sweep: vec![
                    (
                        "inconsistency.threshold".into(),
                        AxisValue::Float(0.25 * f64::from(b)),
                    ),
                    ("repair.budget".into(), AxisValue::Int(100 * i64::from(b))),
                    ("scenario".into(), AxisValue::Text(format!("s{b}.yaml"))),
                    ("flag".into(), AxisValue::Bool(b % 2 == 0)),
                ],
                ..row(b)
            })
            .collect();
        let df = battles_frame(&rows).expect("frame");
        let types: Vec<String> = [
            "inconsistency.threshold",
            "repair.budget",
            "scenario",
            "flag",
        ]
        .iter()
        .map(|k| {
            df.column(&column_of(k))
                .expect("column")
                .dtype()
                .to_string()
        })
        .collect();
        assert_eq!(types, ["f64", "i64", "str", "bool"]);
        let back = battles_from_frame(&df, "mem").expect("rows");
        assert_eq!(back, rows);
        // Without a sweep the schema is unchanged: no `sweep.` column.
        let plain = battles_frame(&[row(0)]).expect("frame");
        assert!(plain
            .get_column_names()
            .iter()
            .all(|c| !c.starts_with("sweep.")));
    }

    #[test]
    fn battles_round_trip_and_write_byte_identical_files() {
        let rows: Vec<BattleRow> = (0..20).map(row).collect();
        let dir = std::env::temp_dir().join(format!("hydra-exp-parquet-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let (a, b) = (dir.join("a.parquet"), dir.join("b.parquet"));
        write_atomic(&a, &mut battles_frame(&rows).expect("frame")).expect("write a");
        write_atomic(&b, &mut battles_frame(&rows).expect("frame")).expect("write b");
        assert_eq!(std::fs::read(&a).expect("a"), std::fs::read(&b).expect("b"));
        assert!(!dir.join("a.parquet.tmp").exists());
        let back = battles_from_frame(&read(&a).expect("read"), "a").expect("rows");
        assert_eq!(back, rows);
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// CartPole rows keep their episode columns through a round trip, and a frame written
    /// before `constant_error_steps` existed reads with it null.
    #[test]
    fn cartpole_episodes_round_trip_and_an_older_frame_reads_without_the_error_column() {
        let rows: Vec<BattleRow> = (0..4)
            .map(|i| BattleRow {
                episode: Some(Episode {
                    steps: 50 * i,
                    score: f64::from(i) / 4.0,
                    constant_error_steps: (i >= 2).then_some(0.25 * f64::from(i)),
                }),
                // A CartPole frame has no battlefield outcome (null columns, read as unset).
                target_destroyed: false,
                aircraft_survived: false,
                target_destroyed_roe: false,
                ..row(i)
            })
            .collect();
        let mut df = battles_frame(&rows).expect("frame");
        assert_eq!(battles_from_frame(&df, "c").expect("rows"), rows);
        df.drop_in_place("constant_error_steps").expect("column");
        let back = battles_from_frame(&df, "c").expect("rows");
        for (b, r) in back.iter().zip(&rows) {
            let (be, re) = (b.episode.expect("episode"), r.episode.expect("episode"));
            assert_eq!((be.steps, be.score), (re.steps, re.score));
            assert_eq!(be.constant_error_steps, None);
        }
    }

    #[test]
    fn an_unknown_name_in_a_typed_column_is_a_schema_error() {
        let mut rows: Vec<BattleRow> = (0..3).map(row).collect();
        rows[1].abort_reason = Some(AbortReason::NoPlan);
        let mut df = battles_frame(&rows).expect("frame");
        let back = battles_from_frame(&df, "b").expect("rows");
        assert_eq!(back[1].abort_reason, Some(AbortReason::NoPlan));
        for (column, value) in [
            ("fidelity", "ultra"),
            ("agent", "robot"),
            ("abort_reason", "tired"),
        ] {
            df.with_column(Column::new(column.into(), vec![value; 3]))
                .expect("replace column");
            let err = battles_from_frame(&df, "b").expect_err("unknown name");
            let text = err.to_string();
            assert!(text.contains(column) && text.contains(value), "{text}");
            df = battles_frame(&rows).expect("frame");
        }
    }

    #[test]
    fn unwritable_destination_is_an_error_not_a_panic() {
        let rows: Vec<BattleRow> = (0..2).map(row).collect();
        let err = write_atomic(
            Path::new("/nonexistent-dir/x.parquet"),
            &mut battles_frame(&rows).expect("frame"),
        );
        assert!(matches!(err, Err(ParquetError::Io { .. })));
    }
}
