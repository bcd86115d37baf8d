//! The committed reproduction (reports/paper/) can be recomputed by a reader (issue #16):
//! one cell of each of the paper's tables is recomputed here from the committed
//! battles.parquet, with a bootstrap written from METRICS.md §2c's description alone (its
//! own generator and resampling code, not the crate's), and must give report.md's value and
//! 95 % interval up to the Monte-Carlo error of two independent bootstraps and the report's
//! rounding.

use std::collections::BTreeMap;

use polars::prelude::SerReader;
use rand::{Rng, SeedableRng};

use crate::pipeline::{bools, f64s, strs, u32s};

/// One campaign's battles: (battle, t_n, detected, inconsistency, after repair, target
/// destroyed) in battle order.
type Battle = (u32, Option<u32>, bool, Option<f64>, Option<f64>, bool);

/// (fidelity, novelty, agent) → trial → battles, from the committed battles.parquet.
fn campaigns() -> BTreeMap<(String, String, String), BTreeMap<u32, Vec<Battle>>> {
    let file =
        std::fs::File::open("reports/paper/battles.parquet").expect("committed battles.parquet");
    let df = polars::prelude::ParquetReader::new(file)
        .finish()
        .expect("a Parquet file");
    let (fid, nov, agent) = (
        strs(&df, "fidelity"),
        strs(&df, "novelty"),
        strs(&df, "agent"),
    );
    let (trial, battle, t_n) = (u32s(&df, "trial"), u32s(&df, "battle"), u32s(&df, "t_n"));
    let (det, inc, after) = (
        bools(&df, "detected"),
        f64s(&df, "inconsistency"),
        f64s(&df, "inconsistency_after_repair"),
    );
    let target = bools(&df, "target_destroyed");
    let mut out: BTreeMap<_, BTreeMap<u32, Vec<Battle>>> = BTreeMap::new();
    for i in 0..df.height() {
        let key = (
            fid[i].clone().unwrap_or_default(),
            nov[i].clone().unwrap_or_default(),
            agent[i].clone().unwrap_or_default(),
        );
        out.entry(key)
            .or_default()
            .entry(trial[i].unwrap_or_default())
            .or_default()
            .push((
                battle[i].unwrap_or_default(),
                t_n[i],
                det[i].unwrap_or_default(),
                inc[i],
                after[i],
                target[i].unwrap_or_default(),
            ));
    }
    for trials in out.values_mut() {
        for b in trials.values_mut() {
            b.sort_by_key(|x| x.0);
        }
    }
    out
}

/// A percentile bootstrap over whole campaigns of a statistic of per-campaign values:
/// `stat` maps the resampled campaigns' values to the statistic (or `None`).
fn bootstrap<T>(values: &[T], stat: impl Fn(&[&T]) -> Option<f64>) -> (f64, f64, f64) {
    let all: Vec<&T> = values.iter().collect();
    let point = stat(&all).expect("a value on all campaigns");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0x5eed);
    let mut est: Vec<f64> = (0..8000)
        .filter_map(|_| {
            let draw: Vec<&T> = (0..values.len())
                .map(|_| &values[rng.random_range(0..values.len())])
                .collect();
            stat(&draw)
        })
        .collect();
    est.sort_by(f64::total_cmp);
    // The ⌈p·B′⌉-th smallest (1-based), as docs/metrics.md states.
    let q = |p: f64| est[((p * est.len() as f64).ceil() as usize).clamp(1, est.len()) - 1];
    (point, q(0.025), q(0.975))
}

/// report.md's value and bounds of the cell `id`, from its "Every paper cell" table.
fn reported(report: &str, id: &str) -> (f64, f64, f64) {
    let line = report
        .lines()
        .find(|l| l.starts_with(&format!("| `{id}` |")))
        .unwrap_or_else(|| panic!("report.md lists {id}"));
    let ours = line.split('|').nth(2).expect("ours").trim();
    let nums: Vec<f64> = ours
        .split(|c: char| !(c.is_ascii_digit() || c == '.'))
        .filter(|x| !x.is_empty())
        .map(|x| x.parse().expect("a number"))
        .collect();
    assert_eq!(nums.len(), 3, "{line}");
    (nums[0], nums[1], nums[2])
}

fn close(id: &str, ours: (f64, f64, f64), report: (f64, f64, f64), tol: f64) {
    let ok = (ours.0 - report.0).abs() <= 0.5 + 1e-9
        && (ours.1 - report.1).abs() <= tol
        && (ours.2 - report.2).abs() <= tol;
    assert!(ok, "{id}: recomputed {ours:?}, report.md {report:?}");
}

#[test]
fn three_cells_recompute_from_the_committed_battles() {
    let report = std::fs::read_to_string("reports/paper/report.md").expect("committed report.md");
    let all = campaigns();
    let cell = |f: &str, n: &str, a: &str| {
        all.get(&(f.into(), n.into(), a.into()))
            .unwrap_or_else(|| panic!("{f} {n} {a} in battles.parquet"))
            .values()
            .cloned()
            .collect::<Vec<Vec<Battle>>>()
    };
    // Pooled rates: Σk / Σn over the resampled campaigns.
    let pooled = |camps: &[&(u64, u64)]| {
        let (k, n) = camps.iter().fold((0, 0), |(k, n), (a, b)| (k + a, n + b));
        (n > 0).then(|| 100.0 * k as f64 / n as f64)
    };

    // Table 2: HF environment, HYDRA's False neg %: post-novelty battles before the first
    // flag at or after t_N, of post-novelty battles.
    let fneg: Vec<(u64, u64)> = cell("high", "weather_zone", "hydra")
        .iter()
        .map(|b| {
            let t = b[0].1.expect("an onset");
            let post: Vec<&Battle> = b.iter().filter(|x| x.0 >= t).collect();
            let first = post.iter().position(|x| x.2).unwrap_or(post.len());
            (first as u64, post.len() as u64)
        })
        .collect();
    let id = "T2.high.environment.hydra.false_negative";
    close(id, bootstrap(&fneg, pooled), reported(&report, id), 1.0);

    // Table 3: MF environment, HYDRA's target destroyed post-novelty.
    let target: Vec<(u64, u64)> = cell("medium", "weather_zone", "hydra")
        .iter()
        .map(|b| {
            let t = b[0].1.expect("an onset");
            let post: Vec<&Battle> = b.iter().filter(|x| x.0 >= t).collect();
            (
                post.iter().filter(|x| x.5).count() as u64,
                post.len() as u64,
            )
        })
        .collect();
    let id = "T3.medium.environment.hydra.target_destroyed_post";
    close(id, bootstrap(&target, pooled), reported(&report, id), 1.0);

    // Table 1: MF relation, the reduction of C in the battle after the first detection at
    // or after t_N, mean over the campaigns detected with C > 0 that have a next battle.
    let next: Vec<Option<f64>> = cell("medium", "target_hardening", "hydra")
        .iter()
        .map(|b| {
            let t = b[0].1.expect("an onset");
            let i = b.iter().position(|x| x.0 >= t && x.2)?;
            let c = b[i].3.filter(|c| *c > 0.0)?;
            let n = b.get(i + 1)?.3?;
            Some(100.0 * (c - n).max(0.0) / c)
        })
        .collect();
    let mean = |camps: &[&Option<f64>]| {
        let v: Vec<f64> = camps.iter().filter_map(|x| **x).collect();
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    };
    let id = "T1.medium.relation.hydra.reduction_next";
    close(id, bootstrap(&next, mean), reported(&report, id), 1.5);
}
