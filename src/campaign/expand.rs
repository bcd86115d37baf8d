//! Matrix expansion: a pure function from a resolved sweep to its list of runs
//! (sweep point × fidelity × novelty × agent × trial), each with a stable id, its trial
//! seed, its sampled novelty strength and its onset battle t_N.
//!
//! Invariants: pure (no I/O, no clock); same resolved config ⇒ same runs and ids on any
//! machine, whatever the key order in the YAML (ids hash the typed, canonically serialised
//! run config, never the text); t_N and strength come from the trial-level stream of the
//! (seed, trial) key, which ignores agent and fidelity, so baseline and HYDRA face the same
//! novelty at the same battle (the paired design of METRICS.md); a swept run's id also
//! hashes its axis keys and value labels, so the points of a sweep never share a run, and
//! an experiment without a sweep keeps the ids it had before sweeps existed.

use serde::Serialize;
use sha2::{Digest, Sha256};

use crate::config::domain::{Mmo, ObservationMapping};
use crate::config::experiment::{
    AgentKind, InconsistencySettings, PlannerSettings, RepairSettings,
};
use crate::config::novelty::Novelty;
use crate::config::sweep::AxisValue;
use crate::config::Experiment;
use crate::config::Sweep;
use crate::rng::trial_seed;
use crate::world::preset::{HighPreset, MediumPreset};
use crate::world::Fidelity;
use crate::world::Scenario;

/// Version of the run-config canonical form; bump when its meaning changes. 2: the battle
/// key takes the novelty column (SIMULATION.md §1 decision 3), so every outcome moved.
const RUN_CONFIG_SCHEMA: u32 = 2;

/// A run's stable id: the first 16 hex digits of SHA-256 of its canonical config.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct RunId(pub String);

impl std::fmt::Display for RunId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// The novelty a run faces, as sampled for its trial.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SampledNovelty {
    /// Raw strength x (the truncated-normal draw, or the fixed value).
    pub strength: f64,
    /// The applied parameter (rounded for integer parameters).
    pub applied: f64,
    /// The onset battle t_N.
    pub t_n: u32,
}

/// One run of the matrix.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Run {
    /// Stable id.
    pub id: RunId,
    /// Position in the expansion order.
    pub index: usize,
    /// The sweep point (index into [`Sweep::points`]) whose experiment the run uses.
    #[serde(skip)]
    pub point: usize,
    /// The point's axis keys and values (empty without a sweep); JSON: an object, in
    /// axis order.
    #[serde(skip_serializing_if = "Vec::is_empty", serialize_with = "as_map")]
    pub sweep: Vec<(String, AxisValue)>,
    /// Fidelity preset.
    pub fidelity: Fidelity,
    /// Novelty label (`none` for a control campaign).
    pub novelty: String,
    /// Novelty class name, or `none`.
    pub class: String,
    /// The agent flying the campaign.
    pub agent: AgentKind,
    /// Trial (campaign index within the matrix cell).
    pub trial: u32,
    /// The trial seed (first word of every battle key of the trial).
    pub trial_seed: u64,
    /// Strength and onset, if there is a novelty.
    pub sampled: Option<SampledNovelty>,
}

fn as_map<S: serde::Serializer>(v: &[(String, AxisValue)], s: S) -> Result<S::Ok, S::Error> {
    s.collect_map(v.iter().map(|(k, x)| (k, x)))
}

/// Everything that affects a run's outcome, in canonical form; its hash is the run id.
/// Names, descriptions, output and report settings are absent: they change no outcome.
#[derive(Serialize)]
struct RunConfig<'a> {
    schema: u32,
    seed: u64,
    trial: u32,
    battles: u32,
    fidelity: Fidelity,
    agent: AgentKind,
    novelty: Option<&'a NoveltyCanon<'a>>,
    scenario: &'a Scenario,
    medium: Option<&'a MediumPreset>,
    high: Option<&'a HighPreset>,
    observation: &'a ObservationMapping,
    mmos: &'a [Mmo],
    inconsistency: &'a InconsistencySettings,
    planner: &'a PlannerSettings,
    repair: &'a RepairSettings,
    pddl_sha256: Option<&'a str>,
    /// The axis keys and value labels of the run's sweep point.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    sweep: Vec<(&'a str, String)>,
}

#[derive(Serialize)]
struct NoveltyCanon<'a> {
    class: &'a str,
    variant: &'a str,
    onset: (u32, u32),
    strength: &'a crate::config::novelty::Strength,
    params: &'a crate::config::novelty::NoveltyParams,
}

/// t_N and strength of `trial`: the novelty's own draw ([`crate::domains::military::novelty::draw`]), which
/// the simulators' novelty instance is made from too.
pub fn sample_novelty(seed: u64, trial: u32, n: &Novelty) -> SampledNovelty {
    let (d, _) = crate::domains::military::novelty::draw(n, seed, trial);
    SampledNovelty {
        strength: d.strength,
        applied: d.applied,
        t_n: d.t_n,
    }
}

/// Why an expansion is refused.
#[derive(Debug, thiserror::Error)]
pub enum ExpandError {
    /// Two matrix cells resolve to the same run config.
    #[error("novelties `{0}` and `{1}` are identical: their runs would share ids; remove one")]
    DuplicateNovelty(String, String),
}

/// Expands the matrix in the order sweep point × fidelity × novelty × agent × trial.
pub fn expand(sweep: &Sweep) -> Result<Vec<Run>, ExpandError> {
    let mut runs = Vec::new();
    for (point, p) in sweep.points.iter().enumerate() {
        expand_point(&p.experiment, point, &sweep.labelled(point), &mut runs);
    }
    let mut seen = std::collections::BTreeMap::new();
    for r in &runs {
        if let Some(other) = seen.insert(r.id.clone(), r.novelty.clone()) {
            return Err(ExpandError::DuplicateNovelty(other, r.novelty.clone()));
        }
    }
    Ok(runs)
}

/// Appends the runs of one sweep point (fidelity × novelty × agent × trial).
fn expand_point(
    exp: &Experiment,
    point: usize,
    labelled: &[(String, AxisValue)],
    runs: &mut Vec<Run>,
) {
    let f = &exp.file;
    let labels: Vec<(&str, String)> = labelled
        .iter()
        .map(|(k, v)| (k.as_str(), v.label()))
        .collect();
    let canon: Vec<Option<NoveltyCanon>> = exp
        .novelties
        .iter()
        .map(|e| {
            e.novelty.as_ref().map(|n| NoveltyCanon {
                class: n.class.name(),
                variant: n.variant.name(),
                onset: (n.onset.min, n.onset.max),
                strength: &n.strength,
                params: &n.params,
            })
        })
        .collect();
    for &fidelity in &f.fidelities {
        for (entry, canon) in exp.novelties.iter().zip(&canon) {
            for &agent in &f.agents {
                for trial in 0..f.trials {
                    let config = RunConfig {
                        schema: RUN_CONFIG_SCHEMA,
                        seed: f.seed,
                        trial,
                        battles: f.battles,
                        fidelity,
                        agent,
                        novelty: canon.as_ref(),
                        scenario: &exp.domain.scenario,
                        medium: (fidelity == Fidelity::Medium).then_some(&exp.domain.medium),
                        high: (fidelity == Fidelity::High).then_some(&exp.domain.high),
                        observation: &exp.domain.observation,
                        mmos: &exp.mmos,
                        inconsistency: &f.inconsistency,
                        planner: &f.planner,
                        repair: &f.repair,
                        pddl_sha256: exp.domain.pddl_sha256.as_deref(),
                        sweep: labels.to_vec(),
                    };
                    runs.push(Run {
                        id: run_id(&config),
                        index: runs.len(),
                        point,
                        sweep: labelled.to_vec(),
                        fidelity,
                        novelty: entry.name.clone(),
                        class: entry
                            .novelty
                            .as_ref()
                            .map_or("none", |n| n.class.name())
                            .to_string(),
                        agent,
                        trial,
                        trial_seed: trial_seed(f.seed, trial),
                        sampled: entry
                            .novelty
                            .as_ref()
                            .map(|n| sample_novelty(f.seed, trial, n)),
                    });
                }
            }
        }
    }
}

/// The id of a run config: the first 16 hex digits of SHA-256 of its JSON (any plug-in's
/// canonical config).
pub fn run_id<T: Serialize>(config: &T) -> RunId {
    // serde_json writes struct fields in declaration order and floats by shortest
    // round-trip, so the bytes depend only on the values.
    let bytes = serde_json::to_vec(config).unwrap_or_default();
    let digest = Sha256::digest(&bytes);
    RunId(crate::config::hex(&digest[..8]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::experiment::Onset;
    use crate::config::novelty::{NoveltyParams, SamRangeParams, Strength};
    use crate::world::{NoveltyClass, NoveltyVariant};

    fn novelty(fixed: Option<f64>) -> Novelty {
        Novelty {
            name: "sam_range".into(),
            class: NoveltyClass::Agent,
            variant: NoveltyVariant::SamRange,
            onset: Onset { min: 3, max: 12 },
            strength: Strength {
                param: "delta_range".into(),
                unit: "cells".into(),
                mean: 1.0,
                sd: 0.5,
                min: 0.5,
                max: 3.0,
                round: true,
                fixed,
            },
            params: NoveltyParams::SamRange(SamRangeParams { sam: "SAM".into() }),
        }
    }

    #[test]
    fn sampling_is_in_range_and_paired_by_trial() {
        let n = novelty(None);
        for trial in 0..200 {
            let a = sample_novelty(42, trial, &n);
            let b = sample_novelty(42, trial, &n);
            assert_eq!(a, b);
            assert!((3..=12).contains(&a.t_n));
            assert!((0.5..=3.0).contains(&a.strength));
            assert!(a.applied == 1.0 || a.applied == 2.0 || a.applied == 3.0);
        }
        assert_ne!(sample_novelty(42, 0, &n), sample_novelty(43, 0, &n));
    }

    #[test]
    fn rounded_strength_matches_table_frequencies() {
        // SIMULATION.md §5: sam_range applies +1 with p .81 and +2 with p .19.
        let n = novelty(None);
        let ones = (0..4000)
            .filter(|&t| sample_novelty(7, t, &n).applied == 1.0)
            .count();
        let p = ones as f64 / 4000.0;
        assert!((p - 0.81).abs() < 0.03, "{p}");
    }

    #[test]
    fn fixed_strength_is_used() {
        let n = novelty(Some(2.0));
        assert_eq!(sample_novelty(1, 0, &n).applied, 2.0);
    }
}
