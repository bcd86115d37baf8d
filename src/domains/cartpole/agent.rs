//! The CartPole agents and one SAIL-ON trial: a sequence of episodes on one environment,
//! with a novelty from an onset episode on, the agent's model carried from episode to
//! episode (paper: detect · plan · execute · repair).
//!
//! Per episode: reset with the episode's seed (the `episode + 1`-th word of
//! `SplitMix64::new(plan.seed, Stream::Trial)`) and the novelty once `episode ≥ onset`;
//! the [`Controller`] acts until the environment says done (or `max_steps` steps); the
//! score is steps balanced / `max_steps`; the inconsistency C is the [`Measure`] of the
//! observations against the model the episode started with, under the pushes commanded.
//! Detection, three tests, each against the model held when it runs:
//!
//! - **within the episode** (`check_every` > 0): every `check_every` steps from
//!   `check_from`, C of the steps so far above `check_threshold`;
//! - **after the episode**: C above T;
//! - **the shift test** (`shift_z` set; [`shifts`]): the largest |z| over the MMOs'
//!   constants of the one-step velocity residuals, on the episode alone or pooled over the
//!   regime (the episodes since the last detection, at most `shift_episodes`), above
//!   `shift_z`.
//!
//! Then, by [`AgentKind`]:
//!
//! - **Hydra** repairs at a within-episode detection (on the steps so far; the rest of the
//!   episode is played with the result; once per episode) and after a detected episode
//!   (from its current model, on that episode, or on the regime's episodes after an
//!   earlier detection; objective C, or max(C/T, max|z|/`shift_z`) with the shift test
//!   on) and plans with the repaired model if it is strictly more consistent on the data
//!   it was repaired on (repair memory).
//! - **Baseline** records C and detected but keeps its prior.
//! - **Oracle** plans with the true post-onset constants (given by the caller) from the
//!   onset on, its prior before; never repairs.
//!
//! Invariants: a pure function of (environment, prior, τ, MMOs, agent, options, plan,
//! oracle model); limits are node and candidate counts; the agent never reads the
//! simulator's truth (the oracle's model comes from the caller) nor which episodes are
//! novel: every test sees only observations and the agent's own commands.

use super::control::{ControlError, ControlOptions, Controller};
use super::dynamics::Physics;
use super::env::Constant;
use super::env::{Action, EnvError, Environment, Novelty, Observation};
use super::expect::{shifts, ExpectError, Measure, Region, Shift};
use super::numeric::{SplitMix64, Stream};
use super::repair::{repair, repair_by, repair_on, CartMmo, RepairError, RepairOptions};
use crate::world::settings::AgentKind;

/// How an agent plans, measures and repairs.
#[derive(Debug, Clone, PartialEq)]
pub struct AgentOptions {
    /// The controller; its `assumed_delay_steps` is also the delay the inconsistency and
    /// the repair assume (the agent's model of its own actuation).
    pub control: ControlOptions,
    /// The detection threshold T on C (an experiment setting, per fidelity).
    pub threshold: f64,
    /// The discount γ of the inconsistency.
    pub gamma: f64,
    /// Steps per re-anchored window of the inconsistency.
    pub window: u32,
    /// Per-component scale of (x, ẋ, θ, θ̇) errors (see [`Measure`]).
    pub scale: [f64; 4],
    /// Most candidate models one repair evaluates.
    pub repair_budget: u32,
    /// Applications per repair move ([`RepairOptions::multipliers`]).
    pub step_multipliers: Vec<u32>,
    /// Within-episode detection: every `check_every` steps (0: never, only after the
    /// episode) from step `check_from` on, C of the episode so far against the current
    /// model; above `check_threshold` it is a detection, and HYDRA repairs on the steps so
    /// far and plays the rest of the episode with the repaired model (once per episode).
    pub check_every: u32,
    /// The first step at which a within-episode check is made.
    pub check_from: u32,
    /// The threshold of the within-episode check (on fewer steps than an episode, C
    /// varies more, so a noisy preset needs a higher one than T).
    pub check_threshold: f64,
    /// The shift test ([`shifts`]): after an episode, a detection also when the
    /// standardised one-step residual statistic of some MMO's constant, on the episode or
    /// on the episodes pooled since the last detection (at most `shift_episodes`), exceeds
    /// this in absolute value (`None`: off; for sensors whose noise makes C's floor high).
    pub shift_z: Option<f64>,
    /// Most episodes the shift test and a repair after a repeated detection pool.
    pub shift_episodes: u32,
    /// The PDDL+ domain the controller plans with (`None`: the shipped
    /// domains/cartpole/domain.pddl); a domain folder's own file comes here.
    pub domain: Option<DomainText>,
}

/// A PDDL+ domain's text and the file it was read from (named in parse errors).
#[derive(Debug, Clone, PartialEq)]
pub struct DomainText {
    /// The file.
    pub file: String,
    /// Its text.
    pub text: String,
}

impl Default for AgentOptions {
    /// [`AgentOptions::medium`].
    fn default() -> Self {
        AgentOptions::medium()
    }
}

impl AgentOptions {
    /// Recommended for the medium preset (exact sensors, no delay; docs/domains.md
    /// "Agents"): the controller's defaults, window 5 (the replanning period), γ 0.9,
    /// unscaled errors, T = 1e-3 (no-novelty C ≈ 1e-6 from the model's sin/cos
    /// polynomials; the weakest novelties measured, masspole ×0.7 and friction 0.2, give
    /// 0.025–0.035), repair budget 3 000 candidates, multipliers 1, 2, 4, 8, 16, 32;
    /// within-episode checks every 5 steps from step 10 at T; no shift test.
    pub fn medium() -> AgentOptions {
        AgentOptions {
            control: ControlOptions::default(),
            threshold: 1e-3,
            gamma: 0.9,
            window: 5,
            scale: [1.0; 4],
            repair_budget: 3_000,
            step_multipliers: vec![1, 2, 4, 8, 16, 32],
            check_every: 5,
            check_from: 10,
            check_threshold: 1e-3,
            shift_z: None,
            shift_episodes: 1,
            domain: None,
        }
    }

    /// Recommended for the high preset (docs/domains.md "Agents"): the medium options with
    /// the one-step actuation delay assumed (by the controller and by the measure);
    /// T = 0.12 (the no-novelty C under the prior is 0.079 ± 0.004, max 0.091 over 200
    /// episodes, from the sensor noise, the unmodelled friction and RK4: C only catches
    /// the strong novelties here); no within-episode checks; the shift test at z 8 over up
    /// to 4 pooled episodes (no-novelty max |z| 6.4 over 1 200 episodes; pole mass ×1.25
    /// gives 5.9–11 per episode, more pooled).
    pub fn high() -> AgentOptions {
        AgentOptions {
            control: ControlOptions {
                assumed_delay_steps: 1,
                ..ControlOptions::default()
            },
            threshold: 0.12,
            check_every: 0,
            check_threshold: 0.3,
            shift_z: Some(8.0),
            shift_episodes: 4,
            ..AgentOptions::medium()
        }
    }

    /// The inconsistency measure of these options.
    pub fn measure(&self) -> Measure {
        Measure {
            delay: self.control.assumed_delay_steps as usize,
            window: self.window as usize,
            gamma: self.gamma,
            scale: self.scale,
        }
    }

    fn repair_options(&self) -> RepairOptions {
        RepairOptions {
            threshold: self.threshold,
            budget: self.repair_budget,
            multipliers: self.step_multipliers.clone(),
        }
    }
}

/// One trial.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialPlan {
    /// Episodes in the trial.
    pub episodes: u32,
    /// The first episode with the novelty (`None`: a control trial without it).
    pub onset: Option<u32>,
    /// The novelty from the onset on.
    pub novelty: Novelty,
    /// The trial's seed; episode seeds derive from it.
    pub seed: u64,
    /// The episode length the score is relative to (the preset's `max_steps`); an episode
    /// is cut here if the environment has not ended it.
    pub max_steps: u32,
}

impl TrialPlan {
    /// The seeds of the episodes, in order: the 1st, 2nd, … word of
    /// `SplitMix64::new(seed, Stream::Trial)`.
    pub fn episode_seeds(&self) -> Vec<u64> {
        let mut g = SplitMix64::new(self.seed, Stream::Trial);
        (0..self.episodes).map(|_| g.next_u64()).collect()
    }

    /// Whether episode `e` runs under the novelty.
    pub fn novelty_active(&self, e: u32) -> bool {
        self.onset.is_some_and(|o| e >= o)
    }
}

/// What one episode of a trial gave.
#[derive(Debug, Clone, PartialEq)]
pub struct EpisodeOutcome {
    /// The episode's index in the trial (from 0).
    pub episode: u32,
    /// The novelty was applied.
    pub novelty_active: bool,
    /// Steps taken.
    pub steps: u32,
    /// Steps / `max_steps`.
    pub score: f64,
    /// C of the episode under the model it was planned with.
    pub inconsistency: f64,
    /// The largest |z| of the shift test after the episode, on it alone or pooled with the
    /// regime's recent episodes (0 with the test off).
    pub shift_z: f64,
    /// C > T, or the shift test or a within-episode check fired.
    pub detected: bool,
    /// A repair was accepted after this episode.
    pub repaired: bool,
    /// The accepted repair's MMOs ([`Repair::mmos`](super::repair::Repair::mmos)).
    pub repair_mmos: Option<String>,
    /// Candidates the repair evaluated (0 without a repair).
    pub repair_candidates: u32,
    /// The best repaired model's C on this episode, whenever a repair ran (accepted or not).
    pub inconsistency_after_repair: Option<f64>,
    /// The model planned with from the next episode on.
    pub model_after: Physics,
    /// Planning calls in the episode.
    pub plans: u32,
    /// Planner expansions in the episode.
    pub nodes_expanded: u64,
    /// Steps without a plan in the episode.
    pub unplanned_steps: u32,
}

/// Why a trial stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrialFailure {
    /// The environment failed.
    #[error(transparent)]
    Env(#[from] EnvError),
    /// The controller could not plan.
    #[error(transparent)]
    Control(#[from] ControlError),
    /// The inconsistency could not be computed (bad options).
    #[error(transparent)]
    Expect(#[from] ExpectError),
    /// The repair could not run (bad MMOs or options).
    #[error(transparent)]
    Repair(#[from] RepairError),
    /// The oracle agent was given no model.
    #[error("the oracle agent needs the post-onset model")]
    NoOracleModel,
}

/// A trial that stopped early: the episodes completed before and the reason.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("episode {episode}: {reason}")]
pub struct TrialError {
    /// The episodes completed before the failure.
    pub completed: Vec<EpisodeOutcome>,
    /// The episode that failed.
    pub episode: u32,
    /// Why (boxed: the controller's PDDL diagnostics are large).
    pub reason: Box<TrialFailure>,
}

/// One episode's record for the model side: observations (one more than pushes) and the
/// commanded pushes.
#[derive(Debug, Clone)]
struct Played {
    observations: Vec<Observation>,
    pushes: Vec<Action>,
}

impl Played {
    fn data(&self) -> (&[Observation], &[Action]) {
        (&self.observations, &self.pushes)
    }
}

/// A repair made during an episode, on the steps played so far.
struct WithinRepair {
    repair: super::repair::Repair,
}

/// What the within-episode checks of one episode found.
#[derive(Default)]
struct Within {
    /// A check exceeded its threshold.
    detected: bool,
    /// HYDRA's repair at that check (accepted or not).
    repair: Option<WithinRepair>,
}

/// The models and settings an episode is played, measured and repaired with.
struct Ctx<'a> {
    tau: f64,
    mmos: &'a [CartMmo],
    agent: AgentKind,
    opts: &'a AgentOptions,
    measure: Measure,
    repair_opts: RepairOptions,
    directions: Vec<(Constant, f64)>,
    /// Where the shift test counts steps: the controller's planning limits.
    region: Region,
}

/// Play one episode; at each within-episode check point (see [`AgentOptions`]) measure
/// the steps so far against the controller's model and, for HYDRA, repair once.
fn play(
    env: &mut dyn Environment,
    controller: &mut Controller,
    ctx: &Ctx<'_>,
    seed: u64,
    novelty: &Novelty,
    max_steps: u32,
) -> Result<(Played, Within), TrialFailure> {
    let mut observations = vec![env.reset(seed, novelty)?];
    let mut pushes = Vec::new();
    let mut within = Within::default();
    let opts = ctx.opts;
    controller.start_episode();
    while pushes.len() < max_steps as usize {
        let t = pushes.len() as u32;
        let check = opts.check_every > 0
            && t >= opts.check_from.max(1)
            && t % opts.check_every == 0
            && within.repair.is_none();
        if check {
            let model = *controller.model();
            let c = ctx
                .measure
                .inconsistency(&model, ctx.tau, &observations, &pushes)?;
            if c > opts.check_threshold {
                within.detected = true;
                if ctx.agent == AgentKind::Hydra {
                    let r = repair(
                        &model,
                        ctx.tau,
                        &ctx.measure,
                        &observations,
                        &pushes,
                        ctx.mmos,
                        &ctx.repair_opts,
                    )?;
                    if r.improves() {
                        controller.set_model(r.model);
                    }
                    within.repair = Some(WithinRepair { repair: r });
                }
            }
        }
        let obs = observations[observations.len() - 1];
        let a = controller.act(&obs)?;
        let st = env.step(a)?;
        pushes.push(a);
        observations.push(st.observation);
        if st.done {
            break;
        }
    }
    Ok((
        Played {
            observations,
            pushes,
        },
        within,
    ))
}

/// Run one trial of `agent` (see the module's documentation); `prior` is the agent's
/// model before any novelty, `tau` the step, `oracle_model` the true post-onset constants
/// (needed by [`AgentKind::Oracle`] only).
#[allow(clippy::too_many_arguments)]
pub fn run_trial(
    env: &mut dyn Environment,
    prior: &Physics,
    tau: f64,
    mmos: &[CartMmo],
    agent: AgentKind,
    opts: &AgentOptions,
    plan: &TrialPlan,
    oracle_model: Option<&Physics>,
) -> Result<Vec<EpisodeOutcome>, TrialError> {
    let mut out = Vec::new();
    let fail = |out: Vec<EpisodeOutcome>, episode: u32, reason: TrialFailure| TrialError {
        completed: out,
        episode,
        reason: Box::new(reason),
    };
    let oracle = match (agent, oracle_model) {
        (AgentKind::Oracle, None) => return Err(fail(out, 0, TrialFailure::NoOracleModel)),
        (_, m) => m.copied(),
    };
    let text = opts
        .domain
        .as_ref()
        .map(|d| (d.file.as_str(), d.text.as_str()));
    let mut controller = Controller::with_text(text, *prior, tau, opts.control.clone())
        .map_err(|e| fail(Vec::new(), 0, e.into()))?;
    let ctx = Ctx {
        tau,
        mmos,
        agent,
        opts,
        measure: opts.measure(),
        repair_opts: opts.repair_options(),
        directions: mmos.iter().map(|m| (m.constant, m.delta)).collect(),
        region: Region {
            x: opts.control.limits.x,
            theta: opts.control.limits.theta,
        },
    };
    let mut regime = Regime::default();
    for (e, seed) in (0u32..).zip(plan.episode_seeds()) {
        let active = plan.novelty_active(e);
        if agent == AgentKind::Oracle && active {
            if let Some(m) = oracle {
                controller.set_model(m);
            }
        }
        match episode(env, &mut controller, &ctx, &mut regime, plan, e, seed) {
            Ok(o) => out.push(o),
            Err(reason) => return Err(fail(out, e, reason)),
        }
    }
    Ok(out)
}

/// The episodes since the last detection (at most `shift_episodes`, newest last), and
/// whether a detection started them (else they are the trial's first).
#[derive(Default)]
struct Regime {
    episodes: Vec<Played>,
    after_detection: bool,
}

/// The largest |z| of the shift test over the MMOs' constants, on `episodes` pooled.
fn shift_evidence(
    model: &Physics,
    ctx: &Ctx<'_>,
    episodes: &[(&[Observation], &[Action])],
) -> Result<f64, ExpectError> {
    let mut pooled = vec![Shift::default(); ctx.directions.len()];
    for (observations, pushes) in episodes {
        let one = shifts(
            model,
            ctx.tau,
            ctx.measure.delay,
            observations,
            pushes,
            &ctx.directions,
            &ctx.region,
        )?;
        for (a, b) in pooled.iter_mut().zip(one) {
            *a = a.pooled_with(b);
        }
    }
    Ok(max_abs_z(&pooled))
}

/// The largest |z| of `shifts`.
fn max_abs_z(shifts: &[Shift]) -> f64 {
    shifts.iter().map(|s| s.z().abs()).fold(0.0, f64::max)
}

fn episode(
    env: &mut dyn Environment,
    controller: &mut Controller,
    ctx: &Ctx<'_>,
    regime: &mut Regime,
    plan: &TrialPlan,
    e: u32,
    seed: u64,
) -> Result<EpisodeOutcome, TrialFailure> {
    let opts = ctx.opts;
    let active = plan.novelty_active(e);
    let none = Novelty::none();
    let novelty = if active { &plan.novelty } else { &none };
    let before = controller.stats();
    let planned_with = *controller.model();
    let (played, within) = play(env, controller, ctx, seed, novelty, plan.max_steps)?;
    let after = controller.stats();
    let model = *controller.model();
    // The episode's C is measured against the model it started with.
    let c =
        ctx.measure
            .inconsistency(&planned_with, ctx.tau, &played.observations, &played.pushes)?;
    // After the episode: C against the model now held, and the shift test on this
    // episode alone and pooled with the regime's recent episodes.
    let c_now = if model == planned_with {
        c
    } else {
        ctx.measure
            .inconsistency(&model, ctx.tau, &played.observations, &played.pushes)?
    };
    let keep = opts.shift_episodes.max(1) as usize;
    let episodes = &mut regime.episodes;
    episodes.push(played);
    if episodes.len() > keep {
        episodes.drain(..episodes.len() - keep);
    }
    let evidence = match opts.shift_z {
        None => 0.0,
        Some(_) => {
            let data: Vec<_> = episodes.iter().map(Played::data).collect();
            let single = shift_evidence(&model, ctx, &data[data.len() - 1..])?;
            let pooled = if episodes.len() > 1 {
                shift_evidence(&model, ctx, &data)?
            } else {
                0.0
            };
            single.max(pooled)
        }
    };
    let shifted = opts.shift_z.is_some_and(|z| evidence > z);
    let after_detected = c_now > opts.threshold || shifted;
    let detected = within.detected || c > opts.threshold || after_detected;
    let played = &episodes[episodes.len() - 1];
    let steps = played.pushes.len() as u32;
    let mut outcome = EpisodeOutcome {
        episode: e,
        novelty_active: active,
        steps,
        score: f64::from(steps) / f64::from(plan.max_steps.max(1)),
        inconsistency: c,
        shift_z: evidence,
        detected,
        repaired: false,
        repair_mmos: None,
        repair_candidates: 0,
        inconsistency_after_repair: None,
        model_after: model,
        plans: after.plans - before.plans,
        nodes_expanded: after.expanded - before.expanded,
        unplanned_steps: after.unplanned_steps - before.unplanned_steps,
    };
    if ctx.agent != AgentKind::Hydra {
        return Ok(outcome);
    }
    if let Some(w) = &within.repair {
        outcome.repair_candidates += w.repair.candidates;
        outcome.inconsistency_after_repair = Some(w.repair.inconsistency);
        if w.repair.improves() {
            outcome.repaired = true;
            outcome.repair_mmos = Some(w.repair.mmos.clone());
        }
    }
    if after_detected {
        // A first detection repairs on this episode alone (the regime's older episodes
        // may predate the change); a repeated one on the regime's episodes together.
        let data: Vec<(&[Observation], &[Action])> = if regime.after_detection {
            episodes.iter().map(Played::data).collect()
        } else {
            vec![played.data()]
        };
        let r = match opts.shift_z {
            // Noisy sensors: the model the shift test finds consistent with the data.
            Some(z) => {
                let score = |p: &Physics| -> Result<f64, ExpectError> {
                    let c = ctx.measure.mean_inconsistency(p, ctx.tau, &data)?;
                    // Consistent (< 1) when neither test would detect.
                    Ok((c / opts.threshold).max(shift_evidence(p, ctx, &data)? / z))
                };
                let ro = RepairOptions {
                    threshold: 1.0,
                    ..ctx.repair_opts.clone()
                };
                repair_by(&model, &score, ctx.mmos, &ro)?
            }
            None => repair_on(
                &model,
                ctx.tau,
                &ctx.measure,
                &data,
                ctx.mmos,
                &ctx.repair_opts,
            )?,
        };
        outcome.repair_candidates += r.candidates;
        outcome.inconsistency_after_repair = Some(r.inconsistency);
        if r.improves() {
            controller.set_model(r.model);
            outcome.repaired = true;
            outcome.repair_mmos = Some(match (&outcome.repair_mmos, within.repair) {
                (Some(first), Some(w)) if w.repair.improves() => {
                    format!("{first} then {}", r.mmos)
                }
                _ => r.mmos,
            });
            outcome.model_after = r.model;
        }
    }
    if detected {
        // A new regime starts with this episode.
        episodes.drain(..episodes.len() - 1);
        regime.after_detection = true;
    }
    Ok(outcome)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn episode_seeds_derive_from_the_trial_seed_and_the_onset_splits_the_trial() {
        let p = TrialPlan {
            episodes: 4,
            onset: Some(2),
            novelty: Novelty::none(),
            seed: 7,
            max_steps: 200,
        };
        let s = p.episode_seeds();
        let mut g = SplitMix64::new(7, Stream::Trial);
        assert_eq!(s, (0..4).map(|_| g.next_u64()).collect::<Vec<_>>());
        assert_ne!(
            s,
            TrialPlan {
                seed: 8,
                ..p.clone()
            }
            .episode_seeds()
        );
        let active: Vec<bool> = (0..4).map(|e| p.novelty_active(e)).collect();
        assert_eq!(active, [false, false, true, true]);
        assert!(!TrialPlan { onset: None, ..p }.novelty_active(3));
    }

    #[test]
    fn the_oracle_needs_its_model_and_options_are_checked() {
        use crate::domains::cartpole::env::CartPole;
        use crate::domains::cartpole::preset::Preset;
        use crate::world::preset::Fidelity;
        let mut env = CartPole::new(Preset::shipped(Fidelity::Medium).unwrap());
        let p = TrialPlan {
            episodes: 1,
            onset: None,
            novelty: Novelty::none(),
            seed: 1,
            max_steps: 200,
        };
        let gym = Physics::GYMNASIUM;
        let run = |env: &mut CartPole, agent, opts: &AgentOptions| {
            run_trial(env, &gym, 0.02, &[], agent, opts, &p, None)
        };
        let e = run(&mut env, AgentKind::Oracle, &AgentOptions::medium()).unwrap_err();
        assert_eq!((e.episode, *e.reason), (0, TrialFailure::NoOracleModel));
        let bad = AgentOptions {
            window: 0,
            ..AgentOptions::medium()
        };
        let e = run(&mut env, AgentKind::Baseline, &bad).unwrap_err();
        assert!(matches!(*e.reason, TrialFailure::Expect(_)), "{e}");
        assert!(e.completed.is_empty());
        assert_eq!(
            run(&mut env, AgentKind::Baseline, &AgentOptions::medium())
                .unwrap()
                .len(),
            1
        );
    }
}
