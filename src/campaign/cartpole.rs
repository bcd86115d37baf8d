//! CartPole campaigns: the runs of a CartPole experiment (fidelity × novelty × agent ×
//! trial, like the battlefield's) and one run's trial of episodes on the built-in or an
//! external simulator, recorded as battle rows (one per episode) through the same
//! records, resume and Parquet assembly as the battlefield's ([`super::run::run_runs`]).
//!
//! Invariants: expansion is pure; a run's id hashes everything that changes its outcome
//! and nothing else — not the simulator command, so the built-in simulator and an external
//! one that reproduces it give the same ids and byte-identical results; the novelty draw
//! of a trial comes from the trial-level stream of (seed, trial, novelty column), which
//! ignores agent and fidelity, so baseline, HYDRA and the oracle face the same novelty at
//! the same episode; an external simulator's failure fails that run only, with the reason
//! and the episodes it finished.

use std::time::Duration;

use serde::Serialize;

use super::expand::{run_id, ExpandError, Run, SampledNovelty};
use super::run::{CampaignFailure, CampaignOutput};
use crate::config::cartpole::{CartPoleNovelty, ChangeKind, ControlSettings};
use crate::config::domain::Mmo;
use crate::config::experiment::AgentKind;
use crate::config::CartPoleExperiment;
use crate::domains::cartpole::agent::{
    run_trial, AgentOptions, DomainText, EpisodeOutcome, TrialPlan,
};
use crate::domains::cartpole::control::ControlOptions;
use crate::domains::cartpole::dynamics::Physics;
use crate::domains::cartpole::env::{CartPole, Change, Constant, Environment, Novelty};
use crate::domains::cartpole::preset::Preset;
use crate::domains::cartpole::remote::RemoteCartPole;
use crate::domains::cartpole::repair::CartMmo;
use crate::domains::external::ExternalSim;
use crate::results::manifest::Manifest;
use crate::results::record::{BattleRow, Episode};
use crate::rng::{trial_seed, BattleKey, Stream};
use crate::world::Fidelity;

/// Version of a CartPole run's canonical config.
const RUN_CONFIG_SCHEMA: u32 = 1;

/// Everything that changes a CartPole run's outcome, in canonical form.
#[derive(Serialize)]
struct RunConfig<'a> {
    schema: u32,
    plugin: &'static str,
    seed: u64,
    trial: u32,
    episodes: u32,
    fidelity: Fidelity,
    agent: AgentKind,
    novelty: Option<&'a CartPoleNovelty>,
    preset: &'a Preset,
    #[serde(with = "crate::domains::cartpole::preset::PhysicsDef")]
    prior: crate::domains::cartpole::dynamics::Physics,
    control: &'a ControlSettings,
    mmos: &'a [Mmo],
    gamma: f64,
    threshold: f64,
    repair_budget: u32,
    pddl_sha256: &'a str,
}

/// The preset of `fidelity`.
fn preset(exp: &CartPoleExperiment, fidelity: Fidelity) -> &Preset {
    match fidelity {
        Fidelity::Medium => &exp.domain.medium,
        Fidelity::High => &exp.domain.high,
    }
}

/// The first novel episode and the strength of `trial` (see the module's invariants): the
/// onset uniform on the novelty's range, then the strength: one of `levels` uniformly,
/// else `fixed`, else the truncated normal.
pub fn draw(n: &CartPoleNovelty, seed: u64, trial: u32) -> SampledNovelty {
    let column = crate::rng::column_of(&format!("cartpole.{}", n.name));
    let mut rng = BattleKey::trial_level(seed, trial, column).rng(Stream::Trial);
    let t_n = rng.uniform_int(n.onset.min, n.onset.max);
    let s = &n.strength;
    let strength = match (&n.levels, s.fixed) {
        (_, Some(x)) => x,
        (Some(levels), None) if !levels.is_empty() => {
            levels[rng.uniform_int(0, levels.len() as u32 - 1) as usize]
        }
        _ => rng.truncated_normal(s.mean, s.sd, s.min, s.max),
    };
    SampledNovelty {
        strength,
        applied: strength,
        t_n,
    }
}

/// Expands a CartPole experiment in the order fidelity × novelty × agent × trial.
pub fn expand(exp: &CartPoleExperiment) -> Result<Vec<Run>, ExpandError> {
    let f = &exp.file;
    let mut runs: Vec<Run> = Vec::new();
    for &fidelity in &f.fidelities {
        for (name, novelty) in &exp.novelties {
            for &agent in &f.agents {
                for trial in 0..f.trials {
                    let config = RunConfig {
                        schema: RUN_CONFIG_SCHEMA,
                        plugin: "cartpole",
                        seed: f.seed,
                        trial,
                        episodes: f.battles,
                        fidelity,
                        agent,
                        novelty: novelty.as_ref(),
                        preset: preset(exp, fidelity),
                        prior: exp.domain.manifest.prior,
                        control: &exp.domain.manifest.control,
                        mmos: &exp.mmos,
                        gamma: f.inconsistency.gamma,
                        threshold: f.inconsistency.threshold_for(fidelity),
                        repair_budget: f.repair.budget,
                        pddl_sha256: &exp.domain.pddl_sha256,
                    };
                    let id = run_id(&config);
                    if let Some(other) = runs.iter().find(|r| r.id == id) {
                        return Err(ExpandError::DuplicateNovelty(
                            other.novelty.clone(),
                            name.clone(),
                        ));
                    }
                    runs.push(Run {
                        id,
                        index: runs.len(),
                        point: 0,
                        sweep: Vec::new(),
                        fidelity,
                        novelty: name.clone(),
                        class: novelty
                            .as_ref()
                            .map_or("none", |n| n.class.name())
                            .to_string(),
                        agent,
                        trial,
                        trial_seed: trial_seed(f.seed, trial),
                        sampled: novelty.as_ref().map(|n| draw(n, f.seed, trial)),
                    });
                }
            }
        }
    }
    Ok(runs)
}

/// run.json of a CartPole experiment: its canonical resolved configuration and runs.
pub fn manifest(exp: &CartPoleExperiment, runs: &[Run]) -> Manifest {
    let mut file = exp.file.clone();
    file.novelties.clear();
    let folder = std::path::Path::new(&exp.file.domain);
    file.domain = folder
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let mut domain = serde_json::to_value(&exp.domain).unwrap_or_default();
    // Paths are spelling; the simulator command does not change an outcome.
    if let Some(m) = domain
        .pointer_mut("/manifest")
        .and_then(|m| m.as_object_mut())
    {
        for key in ["pddl", "mmo", "fidelity", "simulator"] {
            m.remove(key);
        }
    }
    let config = serde_json::json!({
        "experiment": file,
        "plugin": "cartpole",
        "novelties": exp.novelties,
        "domain": domain,
        "mmos": exp.mmos,
    });
    super::run::manifest_of(&exp.file.name, exp.file.seed, config, runs, Vec::new())
}

/// The domain's view of the selected MMOs (each checked numeric, over a constant, with a
/// step and bounds by `config`).
pub fn cart_mmos(mmos: &[Mmo]) -> Vec<CartMmo> {
    mmos.iter()
        .filter_map(|m| {
            let constant = Constant::parse(m.variable.as_deref()?)?;
            let b = m.bounds?;
            Some(CartMmo {
                id: m.id.clone(),
                constant,
                delta: m.delta?.abs(),
                min: b.min,
                max: b.max,
            })
        })
        .collect()
}

/// The simulator's novelty of a run from its sampled strength.
fn novelty_of(n: &CartPoleNovelty, s: &SampledNovelty) -> Novelty {
    let change = match n.change {
        ChangeKind::Scale => Change::Scale(s.applied),
        ChangeKind::Set => Change::Set(s.applied),
    };
    Novelty::none().with(n.constant, change)
}

/// The agent's options on `fidelity`: the domain's controller, the experiment's score and
/// repair settings; the inconsistency is re-anchored every replanning period.
fn agent_options(exp: &CartPoleExperiment, fidelity: Fidelity) -> AgentOptions {
    let c = &exp.domain.manifest.control;
    let f = &exp.file;
    AgentOptions {
        control: ControlOptions {
            horizon_steps: c.horizon_steps,
            replan_every: c.replan_every,
            node_limit: c.node_limit,
            assumed_delay_steps: match fidelity {
                Fidelity::Medium => c.assumed_delay_steps.medium,
                Fidelity::High => c.assumed_delay_steps.high,
            },
            ..ControlOptions::default()
        },
        threshold: f.inconsistency.threshold_for(fidelity),
        gamma: f.inconsistency.gamma,
        window: c.replan_every,
        repair_budget: f.repair.budget,
        ..match fidelity {
            Fidelity::Medium => AgentOptions::medium(),
            Fidelity::High => AgentOptions::high(),
        }
    }
}

/// What a novelty trial's rows measure the agent's model against: the constant the novelty
/// changes, its value in the simulator from the onset on, and the smallest step of the MMOs
/// that change it. The runner's knowledge, for the record; never the agent's.
#[derive(Debug, Clone, Copy)]
struct Truth {
    constant: Constant,
    value: f64,
    step: f64,
}

impl Truth {
    /// The truth of a trial under `novelty` with `mmos` (`None`: a control trial, or no
    /// MMO changes the constant).
    fn of(novelty: Option<&CartPoleNovelty>, truth: &Physics, mmos: &[CartMmo]) -> Option<Truth> {
        let constant = novelty?.constant;
        let step = mmos
            .iter()
            .filter(|m| m.constant == constant)
            .map(|m| m.delta)
            .min_by(f64::total_cmp)?;
        Some(Truth {
            constant,
            value: constant.get(truth),
            step,
        })
    }

    /// `|model − true| / step` of `model`'s constant.
    fn error_steps(&self, model: &Physics) -> f64 {
        (self.constant.get(model) - self.value).abs() / self.step
    }
}

/// The row of one episode.
fn row(exp: &CartPoleExperiment, run: &Run, truth: Option<Truth>, e: &EpisodeOutcome) -> BattleRow {
    BattleRow {
        detected: e.detected,
        inconsistency: Some(e.inconsistency),
        repaired: e.repaired,
        repair_mmos: e.repair_mmos.clone(),
        repair_candidates: e.repair_candidates,
        inconsistency_after_repair: e.inconsistency_after_repair.filter(|_| e.repaired),
        plan_length: e.steps,
        nodes_expanded: e.nodes_expanded,
        episode: Some(Episode {
            steps: e.steps,
            score: e.score,
            constant_error_steps: truth
                .filter(|_| e.novelty_active)
                .map(|t| t.error_steps(&e.model_after)),
        }),
        ..BattleRow::for_run(&exp.file.name, run, e.episode)
    }
}

/// The CartPole plug-in's campaigns: an experiment and its domain's PDDL+ text.
pub struct CartPoleCampaigns<'a> {
    exp: &'a CartPoleExperiment,
    domain: DomainText,
}

impl<'a> CartPoleCampaigns<'a> {
    /// The campaigns of `exp`: reads and parses its domain's PDDL+ file once, so a broken
    /// domain is reported before any run (as a PDDL diagnostic).
    pub fn new(exp: &'a CartPoleExperiment) -> Result<Self, String> {
        let path = &exp.domain.pddl_path;
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| format!("{file}: {e}"))?;
        crate::pddl::parse_domain(&text, &file).map_err(|d| d.to_string())?;
        Ok(CartPoleCampaigns {
            exp,
            domain: DomainText { file, text },
        })
    }
}

impl super::run::Campaigns for CartPoleCampaigns<'_> {
    fn manifest(&self, runs: &[Run]) -> Manifest {
        manifest(self.exp, runs)
    }

    fn run_campaign(&self, run: &Run) -> Result<CampaignOutput, CampaignFailure> {
        run_campaign(self.exp, &self.domain, run)
    }

    fn unit(&self) -> &'static str {
        "episodes"
    }
}

/// Runs one CartPole run: its trial of episodes for its agent, on the built-in simulator
/// or the domain's external one, planning on `domain`.
fn run_campaign(
    exp: &CartPoleExperiment,
    domain: &DomainText,
    run: &Run,
) -> Result<CampaignOutput, CampaignFailure> {
    let fail = |battles: Vec<BattleRow>, error: String| CampaignFailure {
        partial: CampaignOutput {
            battles,
            timings: Vec::new(),
        },
        error,
    };
    let preset = preset(exp, run.fidelity);
    let novelty = exp
        .novelties
        .iter()
        .find(|(name, _)| *name == run.novelty)
        .and_then(|(_, n)| n.as_ref());
    let (sim_novelty, onset) = match (novelty, &run.sampled) {
        (Some(n), Some(s)) => (novelty_of(n, s), Some(s.t_n)),
        _ => (Novelty::none(), None),
    };
    let oracle_model = sim_novelty
        .apply(&preset.physics)
        .map_err(|e| fail(Vec::new(), e.to_string()))?;
    let mut env: Box<dyn Environment> = match &exp.domain.manifest.simulator {
        None => Box::new(CartPole::new(preset.clone())),
        Some(s) => {
            let path = match run.fidelity {
                Fidelity::Medium => &exp.domain.manifest.fidelity.medium,
                Fidelity::High => &exp.domain.manifest.fidelity.high,
            };
            let dir = exp.domain.dir.display().to_string();
            let command = s.for_run(&dir, run.fidelity.name(), path);
            let sim = ExternalSim::start(&command, Duration::from_millis(s.timeout_ms))
                .map_err(|e| fail(Vec::new(), format!("external simulator: {e}")))?;
            Box::new(RemoteCartPole::new(sim, preset.physics))
        }
    };
    let agent = run.agent;
    let plan = TrialPlan {
        episodes: exp.file.battles,
        onset,
        novelty: sim_novelty,
        seed: run.trial_seed,
        max_steps: preset.max_steps,
    };
    let prior = exp.domain.manifest.prior;
    let mmos = cart_mmos(&exp.mmos);
    let truth = Truth::of(novelty, &oracle_model, &mmos);
    match run_trial(
        env.as_mut(),
        &prior,
        preset.tau_s,
        &mmos,
        agent,
        &AgentOptions {
            domain: Some(domain.clone()),
            ..agent_options(exp, run.fidelity)
        },
        &plan,
        Some(&oracle_model),
    ) {
        Ok(episodes) => Ok(CampaignOutput {
            battles: episodes.iter().map(|e| row(exp, run, truth, e)).collect(),
            timings: Vec::new(),
        }),
        Err(e) => Err(fail(
            e.completed
                .iter()
                .map(|x| row(exp, run, truth, x))
                .collect(),
            e.to_string(),
        )),
    }
}
