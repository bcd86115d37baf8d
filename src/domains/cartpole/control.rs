//! The planner-driven CartPole controller: every `replan_every` steps (or when the plan
//! runs out) it plans from the latest observation over `horizon_steps` steps of τ with the
//! PDDL+ planner on domains/cartpole/domain.pddl and the agent's model constants, and
//! executes the plan's pushes in between (receding horizon).
//!
//! Grounding is done once per model: a replanning step only changes the initial values of
//! the state fluents (`Planner::set_initial_value`), which is what
//! [`problem_text`](super::problem::problem_text) would print; a new model (after a
//! repair) is grounded again from its problem text.
//!
//! Invariants: every executed push comes from a plan the planner found, except when no
//! plan was found and the previous plan is used up: then the last push is repeated and
//! the step is counted in [`ControlStats::unplanned_steps`] (never hidden). Limits are
//! node counts, never wall-clock time, so a run is deterministic.

use super::dynamics::{Physics, State};
use super::env::{Action, Observation};
use super::planning::StepPlanning;
use super::problem::{Horizon, PlanLimits, Snapshot, DOMAIN_PDDL};
use crate::domains::planning::PlanningModel;
use crate::pddl::{parse_domain, parse_problem, Diagnostic, Domain};
use crate::planner::{HeuristicKind, Outcome, PlanError, PlanOptions, Planner, SearchKind};
use std::collections::VecDeque;

/// How the controller plans.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlOptions {
    /// Steps of τ a plan must keep the pole up.
    pub horizon_steps: u32,
    /// Replan after executing this many steps of a plan (1 ≤ k ≤ horizon).
    pub replan_every: u32,
    /// The planning model's limits.
    pub limits: PlanLimits,
    /// Search algorithm.
    pub search: SearchKind,
    /// Heuristic (for the searches that use one).
    pub heuristic: HeuristicKind,
    /// Most expansions per planning call.
    pub node_limit: u64,
    /// Steps between a command and its push that the controller assumes (0: none, as the
    /// PDDL+ model). With d > 0 it plans from the state its model predicts after the d
    /// pushes already commanded, so the first planned push is the one it commands now.
    pub assumed_delay_steps: u32,
}

impl Default for ControlOptions {
    /// Measured in BENCHMARKS.md ("CartPole"): GBFS with h_add, a 20-step horizon,
    /// replanning every 5 steps, planning limits 6° and 2.0 m, the cart heading to within
    /// 1.5 m half a second after the horizon. DFS (which tries a switch before letting time
    /// pass, so its first plans alternate the pushes) lost the pole in every medium episode
    /// tried, mostly by running out of nodes where the cart had drifted to the edge.
    fn default() -> Self {
        ControlOptions {
            horizon_steps: 20,
            replan_every: 5,
            limits: PlanLimits {
                theta: 6.0 * 2.0 * std::f64::consts::PI / 360.0,
                x: 2.0,
                x_goal: 1.5,
                lookahead: 0.5,
            },
            search: SearchKind::Gbfs,
            heuristic: HeuristicKind::Hadd,
            node_limit: 5_000,
            assumed_delay_steps: 0,
        }
    }
}

/// What the controller did over its life.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ControlStats {
    /// Planning calls.
    pub plans: u32,
    /// Calls that found a plan.
    pub solved: u32,
    /// Calls that ended without a plan (unsolvable or node limit).
    pub unsolved: u32,
    /// Expansions over all calls.
    pub expanded: u64,
    /// Steps executed without a plan (the last push repeated).
    pub unplanned_steps: u32,
}

/// Why the controller could not plan at all (as opposed to finding no plan).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// The domain or a generated problem does not parse.
    #[error("CartPole PDDL: {0}")]
    Pddl(Diagnostic),
    /// The planner refused the model or the options.
    #[error("CartPole planner: {0}")]
    Plan(#[from] PlanError),
    /// The options are out of range.
    #[error("CartPole controller: {0}")]
    Options(String),
    /// The grounded domain lacks an action the controller executes.
    #[error("CartPole domain has no ground action `{0}`")]
    MissingAction(&'static str),
}

/// The grounded model of one set of constants.
#[derive(Debug, Clone)]
struct Grounding {
    planner: Planner,
}

/// The receding-horizon controller.
#[derive(Debug, Clone)]
pub struct Controller {
    domain: Domain,
    tau: f64,
    opts: ControlOptions,
    model: Physics,
    grounding: Option<Grounding>,
    plan: VecDeque<Action>,
    since_plan: u32,
    push: Action,
    /// The last `assumed_delay_steps` commands, oldest first: pushes still to come.
    committed: VecDeque<Action>,
    stats: ControlStats,
}

impl Controller {
    /// A controller on the shipped domain.
    pub fn new(model: Physics, tau: f64, opts: ControlOptions) -> Result<Controller, ControlError> {
        let domain = parse_domain(DOMAIN_PDDL, "domains/cartpole/domain.pddl")
            .map_err(ControlError::Pddl)?;
        Controller::with_domain(domain, model, tau, opts)
    }

    /// A controller on the PDDL+ domain `text` (read from `file`, named in errors), or on
    /// the shipped domain when `text` is `None`.
    pub fn with_text(
        text: Option<(&str, &str)>,
        model: Physics,
        tau: f64,
        opts: ControlOptions,
    ) -> Result<Controller, ControlError> {
        match text {
            None => Controller::new(model, tau, opts),
            Some((file, text)) => {
                let domain = parse_domain(text, file).map_err(ControlError::Pddl)?;
                Controller::with_domain(domain, model, tau, opts)
            }
        }
    }

    /// A controller on `domain` (a CartPole domain with the shipped one's symbols).
    pub fn with_domain(
        domain: Domain,
        model: Physics,
        tau: f64,
        opts: ControlOptions,
    ) -> Result<Controller, ControlError> {
        if opts.horizon_steps == 0
            || opts.replan_every == 0
            || opts.replan_every > opts.horizon_steps
        {
            return Err(ControlError::Options(format!(
                "need 1 ≤ replan_every ({}) ≤ horizon_steps ({})",
                opts.replan_every, opts.horizon_steps
            )));
        }
        if !(tau.is_finite() && tau > 0.0) {
            return Err(ControlError::Options(format!("τ must be > 0, got {tau}")));
        }
        Ok(Controller {
            domain,
            tau,
            opts,
            model,
            grounding: None,
            plan: VecDeque::new(),
            since_plan: 0,
            push: Action::Right,
            committed: VecDeque::new(),
            stats: ControlStats::default(),
        })
    }

    /// The model constants plans are made with.
    pub fn model(&self) -> &Physics {
        &self.model
    }

    /// Plan with new model constants from now on (after a repair); drops the current plan.
    pub fn set_model(&mut self, model: Physics) {
        if model != self.model {
            self.model = model;
            self.grounding = None;
        }
        self.plan.clear();
    }

    /// Forget the current plan at the start of an episode.
    pub fn start_episode(&mut self) {
        self.plan.clear();
        self.since_plan = 0;
        self.push = Action::Right;
        self.committed.clear();
    }

    /// The counts so far.
    pub fn stats(&self) -> ControlStats {
        self.stats
    }

    fn horizon(&self) -> Horizon {
        Horizon {
            steps: self.opts.horizon_steps,
            tau: self.tau,
        }
    }

    /// The grounding of the current model, made from `now`'s problem text if there is none.
    fn grounding(&mut self, now: &Snapshot) -> Result<&mut Grounding, ControlError> {
        let g = match self.grounding.take() {
            Some(g) => g,
            None => self.ground(now)?,
        };
        Ok(self.grounding.insert(g))
    }

    /// The planning step of the current model and horizon.
    fn step_planning(&self) -> StepPlanning {
        StepPlanning {
            model: self.model,
            horizon: self.horizon(),
            limits: self.opts.limits,
        }
    }

    fn ground(&self, now: &Snapshot) -> Result<Grounding, ControlError> {
        let step = self.step_planning();
        let problem = parse_problem(&step.problem_text(now), step.problem_file())
            .map_err(ControlError::Pddl)?;
        let planner = Planner::from_model(&self.domain, &problem, &Default::default())?;
        for &(name, _) in step.command_actions() {
            planner
                .grounded()
                .action_index(name, &[])
                .ok_or(ControlError::MissingAction(name))?;
        }
        Ok(Grounding { planner })
    }

    /// One planning call from `now`: the pushes of each step of the plan, or `None` if no
    /// plan was found within the node limit.
    pub fn plan_from(&mut self, now: &Snapshot) -> Result<Option<Vec<Action>>, ControlError> {
        let force = now.push.force(self.model.force_mag);
        let opts = PlanOptions {
            delta: self.tau,
            search: self.opts.search,
            heuristic: self.opts.heuristic,
            node_limit: Some(self.opts.node_limit),
            time_limit: None,
            ..PlanOptions::default()
        };
        let step = self.step_planning();
        let g = self.grounding(now)?;
        let s = &now.state;
        for (name, v) in [
            ("x", s.x),
            ("x_dot", s.x_dot),
            ("theta", s.theta),
            ("theta_dot", s.theta_dot),
            ("force", force),
        ] {
            g.planner.set_initial_value(name, &[], v)?;
        }
        let result = g.planner.plan(&opts)?;
        let steps = match &result.outcome {
            Outcome::Solved(found) => Some(step.commands(now, g.planner.grounded(), found)),
            _ => None,
        };
        self.stats.plans += 1;
        self.stats.expanded += result.stats.expanded;
        match steps {
            Some(_) => self.stats.solved += 1,
            None => self.stats.unsolved += 1,
        }
        Ok(steps)
    }

    /// The push for the next step, given the latest observation.
    pub fn act(&mut self, obs: &Observation) -> Result<Action, ControlError> {
        if self.plan.is_empty() || self.since_plan >= self.opts.replan_every {
            let now = self.predicted(obs);
            if let Some(steps) = self.plan_from(&now)? {
                self.plan = steps.into();
                self.since_plan = 0;
            }
        }
        let a = match self.plan.pop_front() {
            Some(a) => a,
            None => {
                self.stats.unplanned_steps += 1;
                self.push
            }
        };
        self.since_plan += 1;
        self.push = a;
        if self.opts.assumed_delay_steps > 0 {
            self.committed.push_back(a);
            while self.committed.len() > self.opts.assumed_delay_steps as usize {
                self.committed.pop_front();
            }
        }
        Ok(a)
    }

    /// Where planning starts: the observation, advanced by the model through the pushes
    /// commanded but not yet applied (none without an assumed delay; 0 N for the steps
    /// before the first command, as the actuator does).
    fn predicted(&self, obs: &Observation) -> Snapshot {
        let d = self.opts.assumed_delay_steps as usize;
        let mut state = obs.state();
        let unfilled = d.saturating_sub(self.committed.len());
        for _ in 0..unfilled {
            state = model_step(&self.model, &state, 0.0, self.tau);
        }
        for a in &self.committed {
            state = model_step(&self.model, &state, a.force(self.model.force_mag), self.tau);
        }
        Snapshot {
            state,
            push: self.push,
        }
    }
}

/// sin θ as the domain approximates it, θ(1 − θ²/6).
pub fn model_sin(theta: f64) -> f64 {
    theta * (1.0 - theta * theta / 6.0)
}

/// cos θ as the domain approximates it, 1 − θ²/2.
pub fn model_cos(theta: f64) -> f64 {
    1.0 - theta * theta / 2.0
}

/// The planning model's predicted state after one step of `force` from `s` (Euler with
/// the domain's sin/cos), for tests of the domain against [`super::dynamics`].
pub fn model_step(p: &Physics, s: &State, force: f64, tau: f64) -> State {
    let (sn, cs) = (model_sin(s.theta), model_cos(s.theta));
    let total = p.masscart + p.masspole;
    let pml = p.masspole * p.length;
    let temp = (force - p.friction * s.x_dot + pml * (s.theta_dot * s.theta_dot * sn)) / total;
    let thetaacc =
        (p.gravity * sn - cs * temp) / (p.length * (4.0 / 3.0 - p.masspole * (cs * cs) / total));
    let xacc = temp - pml * thetaacc * cs / total;
    State {
        x: s.x + tau * s.x_dot,
        x_dot: s.x_dot + tau * xacc,
        theta: s.theta + tau * s.theta_dot,
        theta_dot: s.theta_dot + tau * thetaacc,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domains::cartpole::dynamics::euler_step;
    use crate::domains::cartpole::env::{CartPole, Environment, Novelty};
    use crate::domains::cartpole::numeric::sin_cos;
    use crate::domains::cartpole::preset::Preset;
    use crate::domains::cartpole::problem::problem_text;
    use crate::world::preset::Fidelity;

    #[test]
    fn the_stated_approximation_bounds_hold_on_twelve_degrees() {
        let lim = 12.0 * 2.0 * std::f64::consts::PI / 360.0;
        let (mut es, mut ec) = (0.0f64, 0.0f64);
        for i in -10_000..=10_000 {
            let t = lim * f64::from(i) / 10_000.0;
            let (s, c) = sin_cos(t);
            es = es.max((model_sin(t) - s).abs());
            ec = ec.max((model_cos(t) - c).abs());
        }
        // domain.pddl states 3.36e-6 and 8.02e-5 (the first omitted Taylor terms).
        assert!(es <= 3.36e-6 && es > 3.0e-6, "{es:e}");
        assert!(ec <= 8.02e-5 && ec > 7.5e-5, "{ec:e}");
    }

    #[test]
    fn one_planner_step_is_the_model_step() {
        // The PDDL+ process, integrated by the planner's own time step, gives the state
        // model_step computes (same formula), and is within the approximation of the
        // exact Euler step.
        let s = State {
            x: 0.3,
            x_dot: -0.4,
            theta: 0.15,
            theta_dot: 0.8,
        };
        let p = Physics {
            friction: 0.2,
            ..Physics::GYMNASIUM
        };
        let now = Snapshot {
            state: s,
            push: Action::Left,
        };
        let text = problem_text(
            &now,
            &p,
            &Horizon {
                steps: 1,
                tau: 0.02,
            },
            &PlanLimits {
                theta: 1.0,
                x: 10.0,
                x_goal: 100.0,
                lookahead: 0.0,
            },
        );
        let domain = parse_domain(DOMAIN_PDDL, "domain.pddl").unwrap();
        let problem = parse_problem(&text, "p.pddl").unwrap();
        let planner = Planner::from_model(&domain, &problem, &Default::default()).unwrap();
        let g = planner.grounded();
        let mut st = g.init.clone();
        let mut scratch = g.scratch();
        g.step_processes(&mut st, 0.02, &mut scratch);
        let got = State {
            x: g.value_of(&st, "x", &[]).unwrap(),
            x_dot: g.value_of(&st, "x_dot", &[]).unwrap(),
            theta: g.value_of(&st, "theta", &[]).unwrap(),
            theta_dot: g.value_of(&st, "theta_dot", &[]).unwrap(),
        };
        let want = model_step(&p, &s, -10.0, 0.02);
        let exact = euler_step(&p, &s, -10.0, 0.02);
        for ((a, b), e) in got
            .to_array()
            .iter()
            .zip(want.to_array())
            .zip(exact.to_array())
        {
            assert!((a - b).abs() <= 1e-12, "{got:?} vs {want:?}");
            assert!((a - e).abs() <= 1e-5, "{got:?} vs exact {exact:?}");
        }
    }

    #[test]
    fn plans_keep_the_model_up_for_the_horizon() {
        let mut c = Controller::new(Physics::GYMNASIUM, 0.02, ControlOptions::default()).unwrap();
        let now = Snapshot {
            state: State {
                x: 0.0,
                x_dot: 0.1,
                theta: 0.03,
                theta_dot: -0.1,
            },
            push: Action::Left,
        };
        let steps = c.plan_from(&now).unwrap().expect("a plan");
        assert_eq!(steps.len(), 20);
        // Replaying the pushes through the model keeps it inside the planning limits.
        let lim = ControlOptions::default().limits;
        let mut s = now.state;
        for a in &steps {
            s = model_step(&Physics::GYMNASIUM, &s, a.force(10.0), 0.02);
            assert!(s.theta.abs() <= lim.theta && s.x.abs() <= lim.x, "{s:?}");
        }
        // Deterministic: the same call gives the same plan.
        assert_eq!(c.plan_from(&now).unwrap(), Some(steps));
    }

    #[test]
    fn an_assumed_delay_plans_from_the_predicted_state() {
        let gym = Physics::GYMNASIUM;
        let opts = ControlOptions {
            assumed_delay_steps: 1,
            ..ControlOptions::default()
        };
        let mut c = Controller::new(gym, 0.02, opts).unwrap();
        let o = Observation([0.0, 0.1, 0.02, -0.1]);
        // Before any command the actuator pushes with 0 N.
        let p0 = c.predicted(&o);
        assert_eq!(p0.state, model_step(&gym, &o.state(), 0.0, 0.02));
        let a = c.act(&o).unwrap();
        let p1 = c.predicted(&o);
        assert_eq!(p1.state, model_step(&gym, &o.state(), a.force(10.0), 0.02));
        assert_eq!(p1.push, a);
        // Without an assumed delay the plan starts from the observation itself.
        let c0 = Controller::new(gym, 0.02, ControlOptions::default()).unwrap();
        assert_eq!(c0.predicted(&o).state, o.state());
    }

    #[test]
    fn the_controller_balances_a_medium_episode() {
        let mut env = CartPole::new(Preset::shipped(Fidelity::Medium).unwrap());
        let mut c = Controller::new(Physics::GYMNASIUM, 0.02, ControlOptions::default()).unwrap();
        for seed in 0..3 {
            let mut obs = env.reset(seed, &Novelty::none()).unwrap();
            c.start_episode();
            let mut steps = 0;
            loop {
                let st = env.step(c.act(&obs).unwrap()).unwrap();
                steps += 1;
                obs = st.observation;
                if st.done {
                    break;
                }
            }
            assert_eq!(
                steps,
                200,
                "seed {seed}: fell after {steps} steps, {:?}",
                c.stats()
            );
        }
        let st = c.stats();
        assert_eq!(st.unplanned_steps, 0, "{st:?}");
        assert!(st.plans >= 3 * 40, "{st:?}");
    }
}
