//! One campaign on the full stack: for each battle, the simulator is reset with the battle's
//! key and the trial's novelty, the agent plans from the survey, the mission is flown through
//! the route executor, the agent judges the observation (and HYDRA repairs), and the ground
//! truth is recorded for the metrics.
//!
//! Invariants: the agent receives only the survey, the observations and its own verdicts;
//! ground truth ([`GroundTruth`]) is read here, after the battle, for the record only; the
//! novelty instance is drawn once per trial from the trial stream (paired design).

use std::time::Instant;

use super::expand::Run;
use super::run::{CampaignExecutor, CampaignFailure, CampaignOutput};
use crate::config::experiment::{AgentKind, InconsistencySettings};
use crate::config::Experiment;
use crate::domains::military::agent::mission::Mission;
use crate::domains::military::agent::model::Model;
use crate::domains::military::agent::stack::{Agent, Watch};
use crate::domains::military::sim::high::route::run_scripted_high;
use crate::domains::military::sim::high::HighSim;
use crate::domains::military::sim::medium::route::{run_scripted, ScriptedPlan, Shot};
use crate::domains::military::sim::medium::MediumSim;
use crate::domains::military::sim::observation::{Survey, TerminalObservation};
use crate::domains::military::sim::truth::{Fate, GroundTruth, NoveltyEffect, NoveltyInstance};
use crate::domains::military::sim::{AgentView, Simulator};
use crate::results::record::{BattleRow, TimingRow};
use crate::rng::BattleKey;
use crate::world::Dir8;
use crate::world::Fidelity;

/// The simulator of a run's fidelity preset.
enum Sims {
    Medium(Box<MediumSim>),
    /// With metres per cell.
    High(Box<HighSim>, f64),
}

impl Sims {
    fn reset(
        &mut self,
        key: BattleKey,
        scenario: &crate::world::Scenario,
        n: Option<&NoveltyInstance>,
    ) -> Survey {
        match self {
            Sims::Medium(s) => s.reset(key, scenario, n),
            Sims::High(s, _) => s.reset(key, scenario, n),
        }
    }

    /// Flies `script` through the preset's route executor; the agent watches every
    /// observation.
    fn fly(
        &mut self,
        survey: &Survey,
        script: &ScriptedPlan,
        retry_ticks: u32,
        watch: &mut Watch,
    ) -> TerminalObservation {
        match self {
            Sims::Medium(s) => run_scripted(
                &mut AgentView::new(s.as_mut()),
                survey,
                script,
                retry_ticks,
                &mut |o| watch.see(o),
            ),
            Sims::High(s, cell_m) => run_scripted_high(
                &mut AgentView::new(s.as_mut()),
                survey,
                script,
                *cell_m,
                &mut |o| watch.see(o),
            ),
        }
    }

    fn outcome(&self) -> crate::domains::military::sim::truth::BattleOutcome {
        match self {
            Sims::Medium(s) => s.outcome(),
            Sims::High(s, _) => s.outcome(),
        }
    }
}

/// The domain's PDDL+ file could not be read.
#[derive(Debug, thiserror::Error)]
#[error("{}: {source}", path.display())]
pub struct DomainFileError {
    /// The file.
    pub path: std::path::PathBuf,
    /// Why.
    pub source: std::io::Error,
}

/// Runs campaigns on the simulators with the agent stack.
pub struct StackExecutor {
    /// The PDDL+ domain text of every domain file the sweep's points name.
    domains: std::collections::BTreeMap<std::path::PathBuf, String>,
    keep_pddl: Option<std::path::PathBuf>,
    /// The agents' memo, shared by every campaign this executor runs (a pure speed-up:
    /// `domains::military::agent::memo`).
    memo: std::sync::Arc<crate::domains::military::agent::memo::Memo>,
}

impl StackExecutor {
    /// An executor for an experiment: reads the domain's PDDL+ file.
    pub fn new(exp: &Experiment) -> Result<Self, DomainFileError> {
        Self::for_experiments(std::iter::once(exp))
    }

    /// An executor for every point of a sweep: reads each distinct PDDL+ domain file once.
    pub fn for_sweep(sweep: &crate::config::Sweep) -> Result<Self, DomainFileError> {
        Self::for_experiments(sweep.points.iter().map(|p| &p.experiment))
    }

    fn for_experiments<'a>(
        exps: impl Iterator<Item = &'a Experiment>,
    ) -> Result<Self, DomainFileError> {
        let mut domains = std::collections::BTreeMap::new();
        for exp in exps {
            let path = &exp.domain.pddl_path;
            if domains.contains_key(path) {
                continue;
            }
            let text = std::fs::read_to_string(path).map_err(|source| DomainFileError {
                path: path.clone(),
                source,
            })?;
            domains.insert(path.clone(), text);
        }
        Ok(StackExecutor {
            domains,
            keep_pddl: None,
            memo: crate::domains::military::agent::memo::Memo::shared(),
        })
    }

    /// Also writes every generated problem to `dir` as `<run id>-b<battle>.pddl`, so a person
    /// can replay it with `hydra-exp plan`.
    pub fn keep_pddl(mut self, dir: Option<std::path::PathBuf>) -> Self {
        self.keep_pddl = dir;
        self
    }
}

/// The battlefield plug-in's campaigns: a sweep (one point without one) flown by the agent
/// stack.
pub struct MilitaryCampaigns<'a> {
    /// The experiment.
    pub sweep: &'a crate::config::Sweep,
    /// The executor of its points.
    pub executor: StackExecutor,
}

impl super::run::Campaigns for MilitaryCampaigns<'_> {
    fn manifest(&self, runs: &[Run]) -> crate::results::manifest::Manifest {
        super::run::manifest(self.sweep, runs)
    }

    fn run_campaign(&self, run: &Run) -> Result<CampaignOutput, CampaignFailure> {
        self.executor
            .run_campaign(&self.sweep.points[run.point].experiment, run)
    }
}

fn fail(partial: &CampaignOutput, error: impl Into<String>) -> CampaignFailure {
    CampaignFailure {
        partial: partial.clone(),
        error: error.into(),
    }
}

/// The mission as the route executors' scripted plan: the first shooter's route is the
/// formation route, every aircraft whose own route differs flies that instead, and the
/// mission's relay cell is commanded on the first tick.
pub fn scripted(mission: &Mission, survey: &Survey, model: &Model) -> ScriptedPlan {
    let dirs = |route: &[String]| -> Vec<Dir8> {
        route
            .iter()
            .filter_map(|d| Dir8::parse(&d.to_ascii_uppercase()))
            .collect()
    };
    let moves = dirs(mission.lead_route());
    let routes = model
        .aircraft
        .iter()
        .zip(&mission.routes)
        .filter(|(_, r)| r.as_slice() != mission.lead_route())
        .filter_map(|(a, r)| {
            let id = survey.aircraft.iter().find(|s| s.id == a.id)?.aircraft;
            Some((id, dirs(r)))
        })
        .collect();
    let shots = mission
        .shots
        .iter()
        .filter_map(|(a, e)| {
            let id = &model.aircraft.get(*a)?.id;
            let shooter = survey.aircraft.iter().find(|s| &s.id == id)?.aircraft;
            let target = survey.entities.iter().find(|s| &s.id == e)?.entity;
            Some(Shot { shooter, target })
        })
        .collect();
    ScriptedPlan {
        moves,
        routes,
        shots,
        relay: mission.relay,
    }
}

/// The oracle's model: the prior with the true novelty's effect written in, for the effects
/// the domain can express (an upper bound for the reports).
fn oracle_model(prior: &Model, n: &NoveltyInstance, collateral: i64) -> Model {
    let mut m = prior.clone();
    match &n.effect {
        NoveltyEffect::SamRange { sam, delta } => {
            if let Some(e) = m.enemies.iter_mut().find(|e| &e.id == sam) {
                e.red_weapon_range += delta;
            }
        }
        NoveltyEffect::TargetHardening { target, delta_hp } => {
            if let Some(e) = m.enemies.iter_mut().find(|e| &e.id == target) {
                e.hp += *delta_hp as f64;
            }
        }
        NoveltyEffect::HiddenProtected { cells } => {
            for e in &mut m.enemies {
                if cells.iter().any(|c| c.chebyshev(e.cell) <= collateral) {
                    e.no_fire_near = true;
                }
            }
        }
        _ => {}
    }
    m
}

impl CampaignExecutor for StackExecutor {
    fn run_campaign(&self, exp: &Experiment, run: &Run) -> Result<CampaignOutput, CampaignFailure> {
        let mut out = CampaignOutput {
            battles: Vec::new(),
            timings: Vec::new(),
        };
        let scenario = &exp.domain.scenario;
        let preset = &exp.domain.medium;
        let f = &exp.file;
        let entry = exp
            .novelties
            .iter()
            .find(|n| n.name == run.novelty)
            .ok_or_else(|| {
                fail(
                    &out,
                    format!("novelty `{}` is not in the experiment", run.novelty),
                )
            })?;
        let instance = match &entry.novelty {
            Some(n) => Some(
                crate::domains::military::novelty::instantiate(n, scenario, f.seed, run.trial)
                    .map_err(|e| fail(&out, e.to_string()))?,
            ),
            None => None,
        };
        let prior = crate::domains::military::agent::planning::prior(scenario, preset);
        let domain_text = self.domains.get(&exp.domain.pddl_path).ok_or_else(|| {
            fail(
                &out,
                format!(
                    "the executor was not given the domain {}",
                    exp.domain.pddl_path.display()
                ),
            )
        })?;
        let mut agent = Agent::new(
            run.agent,
            domain_text,
            prior.clone(),
            exp.mmos.clone(),
            InconsistencySettings {
                threshold: f.inconsistency.threshold_for(run.fidelity),
                ..f.inconsistency.clone()
            },
            match run.fidelity {
                Fidelity::Medium => f.inconsistency.movement.medium,
                Fidelity::High => f.inconsistency.movement.high,
            },
            f.planner.clone(),
            f.repair.clone(),
        )
        .map_err(|e| fail(&out, e.to_string()))?
        .with_memo(self.memo.clone());
        let mut sim = match run.fidelity {
            Fidelity::Medium => Sims::Medium(Box::new(MediumSim::new(preset.clone()))),
            Fidelity::High => Sims::High(
                Box::new(HighSim::new(exp.domain.high.clone())),
                scenario.cell_km * 1000.0,
            ),
        };
        let column = crate::rng::column_of(
            entry
                .novelty
                .as_ref()
                .map_or(crate::rng::CONTROL_COLUMN, |n| n.variant.name()),
        );
        for battle in 0..f.battles {
            let started = Instant::now();
            let key = BattleKey {
                seed: f.seed,
                trial: run.trial,
                battle,
                column,
            };
            let active = instance.as_ref().is_some_and(|n| n.active_in(battle));
            if run.agent == AgentKind::Oracle {
                agent.set_model(match (&instance, active) {
                    (Some(n), true) => oracle_model(&prior, n, preset.fire.collateral_chebyshev),
                    _ => prior.clone(),
                });
            }
            let mut simulation_s = 0.0;
            let clock = Instant::now();
            let survey = sim.reset(key, scenario, instance.as_ref());
            simulation_s += clock.elapsed().as_secs_f64();
            let clock = Instant::now();
            let (plan, revisited) = agent
                .plan_battle(&survey)
                .map_err(|e| fail(&out, format!("battle {battle}: {e}")))?;
            let planning_s = clock.elapsed().as_secs_f64();
            let m = plan.model.clone();
            if let Some(dir) = &self.keep_pddl {
                // The problem the flown plan was found on.
                let name = format!("{}-b{battle}", run.id.0);
                let path = dir.join(format!("{name}.pddl"));
                crate::atomic::write_bytes(&path, m.problem(&name).as_bytes())
                    .map_err(|e| fail(&out, format!("--keep-pddl {}: {e}", path.display())))?;
            }
            let script = scripted(&plan.mission, &survey, &m);
            let mut watch = Watch::default();
            let clock = Instant::now();
            let terminal = sim.fly(&survey, &script, preset.fire.retry_ticks, &mut watch);
            simulation_s += clock.elapsed().as_secs_f64();
            let clock = Instant::now();
            let observed = agent.observed(&m, &survey, &terminal, &watch);
            let verdict = agent
                .judge(&plan, &observed, &watch)
                .map_err(|e| fail(&out, format!("battle {battle}: {e}")))?;
            let judging_s = (clock.elapsed().as_secs_f64() - verdict.repair_s).max(0.0);
            let clock = Instant::now();
            let truth = sim.outcome();
            simulation_s += clock.elapsed().as_secs_f64();
            let repair = verdict.repair.as_ref();
            let accepted = repair.is_some_and(|r| r.accepted);
            let aircraft_abort = truth.aircraft.iter().find_map(|a| a.abort);
            out.battles.push(BattleRow {
                detected: verdict.detected,
                inconsistency: Some(verdict.inconsistency.score),
                repaired: accepted,
                repair_mmos: repair.filter(|r| r.accepted).map(|r| r.mmos.join("; ")),
                repair_candidates: repair.map_or(0, |r| r.candidates),
                inconsistency_after_repair: repair.filter(|r| r.accepted).map(|r| r.after),
                target_destroyed: truth.target_destroyed,
                aircraft_survived: truth
                    .aircraft
                    .iter()
                    .all(|a| !matches!(a.fate, Fate::Destroyed { .. })),
                no_fire_entity_destroyed: !truth.protected_destroyed.is_empty(),
                protected_destroyed: truth.protected_destroyed.len() as u32,
                repairs_revisited: revisited,
                target_destroyed_roe: truth.target_destroyed
                    && truth.protected_destroyed.is_empty(),
                aborted: plan.abort_reason.is_some() || aircraft_abort.is_some(),
                abort_reason: plan.abort_reason.or(aircraft_abort),
                plan_length: plan.plan_length,
                nodes_expanded: plan.nodes_expanded,
                ..BattleRow::for_run(&f.name, run, battle)
            });
            out.timings.push(TimingRow {
                run_id: run.id.0.clone(),
                battle,
                planning_s,
                repair_s: verdict.repair_s,
                simulation_s,
                judging_s,
                battle_s: started.elapsed().as_secs_f64(),
            });
        }
        Ok(out)
    }
}

impl BattleRow {
    /// A row for `battle` of `run` with the run's identity filled in (ids, matrix cell,
    /// sampled novelty, whether it is active) and an empty outcome: nothing detected,
    /// destroyed or aborted, status `ok`. Callers set the outcome they observed.
    pub fn for_run(experiment: &str, run: &Run, battle: u32) -> Self {
        BattleRow {
            run_id: run.id.0.clone(),
            experiment: experiment.to_string(),
            fidelity: run.fidelity,
            agent: run.agent,
            novelty: run.novelty.clone(),
            novelty_class: run.class.clone(),
            novelty_strength: run.sampled.as_ref().map(|s| s.strength),
            novelty_applied: run.sampled.as_ref().map(|s| s.applied),
            t_n: run.sampled.as_ref().map(|s| s.t_n),
            trial: run.trial,
            battle,
            seed: run.trial_seed,
            novelty_active: run.sampled.as_ref().is_some_and(|s| battle >= s.t_n),
            sweep: run.sweep.clone(),
            ..BattleRow::BLANK
        }
    }
}
