//! A CartPole episode behind one interface ([`Environment`]): `reset(seed, novelty)` gives
//! the first observation, `step(action)` the next one and whether the episode is done.
//! [`CartPole`] is the built-in simulator of a [`Preset`]; an external process speaking
//! the JSON-lines protocol of [`crate::domains::external`] is the other implementation
//! ([`RemoteCartPole`](super::remote::RemoteCartPole)).
//!
//! A novelty is a set of changed constants ([`Novelty`]: a constant set to a value or
//! scaled by a factor), applied to the preset's physics at reset.
//!
//! Invariants: the built-in episode is a pure function of (preset, seed, novelty, actions):
//! the initial state draws from `Stream::Reset`, sensor noise from `Stream::Sensor`, in a
//! fixed order (one normal per noisy component, x, ẋ, θ, θ̇, per observation, the reset
//! observation included); termination reads the true state, never the observation;
//! nothing here panics on input (a bad novelty or a step after the end is an
//! [`EnvError`]).

use super::dynamics::{euler_step, rk4_step, Physics, State};
use super::numeric::{SplitMix64, Stream};
use super::preset::{Integrator, Preset, Sensor};
use std::collections::{BTreeMap, VecDeque};

/// A push of the cart (gymnasium's discrete actions: 0 left, 1 right).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Action {
    /// Push towards −x with `force_mag`.
    Left,
    /// Push towards +x with `force_mag`.
    Right,
}

impl Action {
    /// Gymnasium's action index.
    pub fn index(self) -> u8 {
        match self {
            Action::Left => 0,
            Action::Right => 1,
        }
    }

    /// The signed force of this push (N).
    pub fn force(self, force_mag: f64) -> f64 {
        match self {
            Action::Left => -force_mag,
            Action::Right => force_mag,
        }
    }
}

/// What the agent sees: (x, ẋ, θ, θ̇), noisy and quantised in the high preset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation(pub [f64; 4]);

impl Observation {
    /// The observed values read as a state.
    pub fn state(&self) -> State {
        State::from_array(self.0)
    }
}

/// The result of one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// The observation after the step.
    pub observation: Observation,
    /// The episode ended (a limit crossed or the last step taken).
    pub done: bool,
}

/// A constant a novelty may change; the names are those of the preset files, the MMOs and
/// the protocol's `novelty` object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Constant {
    /// g.
    Gravity,
    /// m_c.
    Masscart,
    /// m_p.
    Masspole,
    /// l (half the pole's length).
    Length,
    /// |F|.
    ForceMag,
    /// Viscous cart friction.
    Friction,
}

impl Constant {
    /// Every constant, in protocol order.
    pub const ALL: [Constant; 6] = [
        Constant::Gravity,
        Constant::Masscart,
        Constant::Masspole,
        Constant::Length,
        Constant::ForceMag,
        Constant::Friction,
    ];

    /// The name in YAML and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Constant::Gravity => "gravity",
            Constant::Masscart => "masscart",
            Constant::Masspole => "masspole",
            Constant::Length => "length",
            Constant::ForceMag => "force_mag",
            Constant::Friction => "friction",
        }
    }

    /// The constant of a name.
    pub fn parse(name: &str) -> Option<Constant> {
        Constant::ALL.into_iter().find(|c| c.name() == name)
    }

    /// Its value in `p`.
    pub fn get(self, p: &Physics) -> f64 {
        match self {
            Constant::Gravity => p.gravity,
            Constant::Masscart => p.masscart,
            Constant::Masspole => p.masspole,
            Constant::Length => p.length,
            Constant::ForceMag => p.force_mag,
            Constant::Friction => p.friction,
        }
    }

    /// `p` with this constant set to `v`.
    pub fn set(self, p: &mut Physics, v: f64) {
        match self {
            Constant::Gravity => p.gravity = v,
            Constant::Masscart => p.masscart = v,
            Constant::Masspole => p.masspole = v,
            Constant::Length => p.length = v,
            Constant::ForceMag => p.force_mag = v,
            Constant::Friction => p.friction = v,
        }
    }

    /// Gravity and friction may be 0; masses, length and force must be > 0.
    fn may_be_zero(self) -> bool {
        matches!(self, Constant::Gravity | Constant::Friction)
    }
}

/// How a novelty changes a constant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Change {
    /// The constant takes this value.
    Set(f64),
    /// The constant is multiplied by this factor (the SAIL-ON levels: length ×4 = 0.5 → 2).
    Scale(f64),
}

/// The constants a novelty changes (empty: no novelty).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Novelty {
    changes: BTreeMap<Constant, Change>,
}

impl Novelty {
    /// No change.
    pub fn none() -> Novelty {
        Novelty::default()
    }

    /// This novelty with `constant` changed by `change` as well (replacing an earlier
    /// change of the same constant).
    pub fn with(mut self, constant: Constant, change: Change) -> Novelty {
        self.changes.insert(constant, change);
        self
    }

    /// The changes, by constant.
    pub fn changes(&self) -> &BTreeMap<Constant, Change> {
        &self.changes
    }

    /// The absolute values of the changed constants over `base` (what the protocol sends).
    pub fn resolve(&self, base: &Physics) -> Result<BTreeMap<Constant, f64>, EnvError> {
        let mut out = BTreeMap::new();
        for (&c, &ch) in &self.changes {
            let v = match ch {
                Change::Set(v) => v,
                Change::Scale(k) => c.get(base) * k,
            };
            let ok = v.is_finite() && (v > 0.0 || (c.may_be_zero() && v == 0.0));
            if !ok {
                return Err(EnvError::BadNovelty {
                    constant: c.name(),
                    value: v,
                });
            }
            out.insert(c, v);
        }
        Ok(out)
    }

    /// `base` with the novelty applied.
    pub fn apply(&self, base: &Physics) -> Result<Physics, EnvError> {
        let mut p = *base;
        for (c, v) in self.resolve(base)? {
            c.set(&mut p, v);
        }
        Ok(p)
    }
}

/// Why an episode could not go on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EnvError {
    /// A novelty gives a constant an impossible value.
    #[error("novelty sets `{constant}` to {value}, expected a finite value > 0 (≥ 0 for gravity and friction)")]
    BadNovelty {
        /// The constant.
        constant: &'static str,
        /// The value it would take.
        value: f64,
    },
    /// `step` before `reset`, or after the episode was done.
    #[error("no episode is running (step before reset, or after done)")]
    NotRunning,
    /// An external simulator failed.
    #[error(transparent)]
    External(#[from] crate::domains::external::ExternalError),
    /// An external simulator answered with the wrong number of values.
    #[error(
        "the simulator sent {got} observation values, expected 4 (x, x_dot, theta, theta_dot)"
    )]
    ObservationSize {
        /// How many values came.
        got: usize,
    },
}

/// One CartPole episode at a time.
pub trait Environment {
    /// Start an episode with `seed` under `novelty`; the first observation.
    fn reset(&mut self, seed: u64, novelty: &Novelty) -> Result<Observation, EnvError>;
    /// Command `action` for the next step.
    fn step(&mut self, action: Action) -> Result<Step, EnvError>;
}

/// The running part of a built-in episode.
#[derive(Debug, Clone)]
struct Episode {
    physics: Physics,
    state: State,
    steps: u32,
    /// Forces commanded but not yet applied, oldest first (`delay_steps` long).
    pending: VecDeque<f64>,
    sensor: SplitMix64,
    done: bool,
}

/// The built-in simulator of a preset.
#[derive(Debug, Clone)]
pub struct CartPole {
    preset: Preset,
    episode: Option<Episode>,
}

impl CartPole {
    /// A simulator of `preset`, no episode yet.
    pub fn new(preset: Preset) -> CartPole {
        CartPole {
            preset,
            episode: None,
        }
    }

    /// The preset.
    pub fn preset(&self) -> &Preset {
        &self.preset
    }

    /// The true state and constants of the running episode (for records and the oracle
    /// agent, never for the agent's model).
    pub fn truth(&self) -> Option<(State, Physics)> {
        self.episode.as_ref().map(|e| (e.state, e.physics))
    }

    /// Steps taken in the running episode.
    pub fn steps(&self) -> u32 {
        self.episode.as_ref().map_or(0, |e| e.steps)
    }

    /// Sensor model: add noise, then quantise, component by component.
    fn observe(sensor: &Sensor, rng: &mut SplitMix64, s: State) -> Observation {
        let mut v = s.to_array();
        for (i, vi) in v.iter_mut().enumerate() {
            let sd = sensor.noise_sd[i];
            if sd > 0.0 {
                *vi += sd * rng.standard_normal();
            }
            let q = sensor.quantum[i];
            if q > 0.0 {
                *vi = q * (*vi / q + 0.5).floor();
            }
        }
        Observation(v)
    }

    fn terminated(&self, s: &State) -> bool {
        let x_lim = self.preset.limits.x;
        let th_lim = self.preset.limits.theta_rad();
        // gymnasium's test, strict on both sides; a NaN state ends the episode too.
        !(s.x >= -x_lim && s.x <= x_lim && s.theta >= -th_lim && s.theta <= th_lim)
    }
}

impl Environment for CartPole {
    fn reset(&mut self, seed: u64, novelty: &Novelty) -> Result<Observation, EnvError> {
        let physics = novelty.apply(&self.preset.physics)?;
        let mut init = SplitMix64::new(seed, Stream::Reset);
        let b = self.preset.reset.bound;
        let mut draw = || -b + (b - -b) * init.uniform();
        let state = State {
            x: draw(),
            x_dot: draw(),
            theta: draw(),
            theta_dot: draw(),
        };
        let mut sensor = SplitMix64::new(seed, Stream::Sensor);
        let obs = CartPole::observe(&self.preset.sensor, &mut sensor, state);
        self.episode = Some(Episode {
            physics,
            state,
            steps: 0,
            pending: std::iter::repeat_n(0.0, self.preset.actuation.delay_steps as usize).collect(),
            sensor,
            done: false,
        });
        Ok(obs)
    }

    fn step(&mut self, action: Action) -> Result<Step, EnvError> {
        let tau = self.preset.tau_s;
        let integrator = self.preset.integrator;
        let max_steps = self.preset.max_steps;
        let Some(mut e) = self.episode.take().filter(|e| !e.done) else {
            return Err(EnvError::NotRunning);
        };
        e.pending.push_back(action.force(e.physics.force_mag));
        let force = e.pending.pop_front().unwrap_or(0.0);
        e.state = match integrator {
            Integrator::Euler => euler_step(&e.physics, &e.state, force, tau),
            Integrator::Rk4 => rk4_step(&e.physics, &e.state, force, tau),
        };
        e.steps += 1;
        e.done = self.terminated(&e.state) || e.steps >= max_steps;
        let observation = CartPole::observe(&self.preset.sensor, &mut e.sensor, e.state);
        let done = e.done;
        self.episode = Some(e);
        Ok(Step { observation, done })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::preset::Fidelity;

    fn sim(f: Fidelity) -> CartPole {
        CartPole::new(Preset::shipped(f).unwrap())
    }

    /// Push against the pole's lean: keeps the pole up for the whole episode.
    fn lean_policy(o: &Observation) -> Action {
        if o.0[2] + 0.5 * o.0[3] > 0.0 {
            Action::Right
        } else {
            Action::Left
        }
    }

    fn run(
        env: &mut CartPole,
        seed: u64,
        novelty: &Novelty,
        policy: impl Fn(&Observation) -> Action,
    ) -> Vec<Observation> {
        let mut obs = vec![env.reset(seed, novelty).unwrap()];
        loop {
            let a = policy(obs.last().unwrap());
            let st = env.step(a).unwrap();
            obs.push(st.observation);
            if st.done {
                return obs;
            }
        }
    }

    #[test]
    fn medium_steps_are_gymnasium_euler_steps_on_the_true_state() {
        let mut env = sim(Fidelity::Medium);
        let o0 = env.reset(7, &Novelty::none()).unwrap();
        assert!(o0.0.iter().all(|v| (-0.05..0.05).contains(v)), "{o0:?}");
        // Medium observes the state exactly: each step is euler_step of the last one.
        let mut s = o0.state();
        for a in [Action::Right, Action::Right, Action::Left] {
            let st = env.step(a).unwrap();
            s = euler_step(&Physics::GYMNASIUM, &s, a.force(10.0), 0.02);
            assert_eq!(st.observation.0, s.to_array());
            assert!(!st.done);
        }
    }

    #[test]
    fn an_episode_ends_at_the_angle_limit_and_at_200_steps() {
        let mut env = sim(Fidelity::Medium);
        // Always pushing right tips the pole left past 12° long before 200 steps.
        let obs = run(&mut env, 1, &Novelty::none(), |_| Action::Right);
        let last = obs.last().unwrap().0;
        let lim = 12.0 * 2.0 * std::f64::consts::PI / 360.0;
        assert!(
            obs.len() < 40 && last[2].abs() > lim,
            "{} steps, {last:?}",
            obs.len() - 1
        );
        for o in &obs[..obs.len() - 1] {
            assert!(o.0[2].abs() <= lim && o.0[0].abs() <= 2.4);
        }
        assert_eq!(env.step(Action::Left), Err(EnvError::NotRunning));
        // A balancing policy survives to the step limit.
        let obs = run(&mut env, 1, &Novelty::none(), lean_policy);
        assert_eq!(obs.len(), 201);
        assert_eq!(env.steps(), 200);
    }

    #[test]
    fn an_episode_ends_when_the_cart_leaves_the_track() {
        let mut env = sim(Fidelity::Medium);
        // Balancing while tracking a cart speed of 1.5 m/s runs off the track with the
        // pole still up (after 120 steps from seed 3, as the Python twin also finds).
        let obs = run(&mut env, 3, &Novelty::none(), |o| {
            if o.0[2] + 0.5 * o.0[3] + 0.1 * (o.0[1] - 1.5) > 0.0 {
                Action::Right
            } else {
                Action::Left
            }
        });
        assert!(obs.len() - 1 < 200);
        let (s, _) = env.truth().unwrap();
        assert!(s.x.abs() > 2.4, "{s:?} after {} steps", obs.len() - 1);
        assert!(s.theta.abs() <= 12.0 * 2.0 * std::f64::consts::PI / 360.0);
    }

    #[test]
    fn same_seed_same_episode_other_seed_other_start() {
        for f in Fidelity::ALL {
            let a = run(&mut sim(f), 11, &Novelty::none(), lean_policy);
            let b = run(&mut sim(f), 11, &Novelty::none(), lean_policy);
            let bits = |v: &[Observation]| {
                v.iter()
                    .flat_map(|o| o.0.map(f64::to_bits))
                    .collect::<Vec<_>>()
            };
            assert_eq!(bits(&a), bits(&b), "{f:?}");
            let c = run(&mut sim(f), 12, &Novelty::none(), lean_policy);
            assert_ne!(a[0], c[0]);
        }
    }

    #[test]
    fn high_differs_from_medium_in_the_ways_the_preset_says() {
        let mut m = sim(Fidelity::Medium);
        let mut h = sim(Fidelity::High);
        let om = m.reset(5, &Novelty::none()).unwrap();
        let oh = h.reset(5, &Novelty::none()).unwrap();
        // Same true initial state (paired draws), but high observes it with noise.
        assert_eq!(m.truth().unwrap().0, h.truth().unwrap().0);
        assert_ne!(om, oh);
        // Quantised: every high observation is a multiple of its quantum.
        let q = h.preset().sensor.quantum;
        for (v, q) in oh.0.iter().zip(q) {
            let k = v / q;
            assert!((k - k.round()).abs() < 1e-6, "{v} not a multiple of {q}");
        }
        // One-step delay: the first high step pushes with 0 N, so the true states differ
        // after one step in the direction of the missing push.
        m.step(Action::Right).unwrap();
        h.step(Action::Right).unwrap();
        let (sm, _) = m.truth().unwrap();
        let (sh, _) = h.truth().unwrap();
        assert!(sh.x_dot < sm.x_dot - 0.1, "{sh:?} vs {sm:?}");
    }

    #[test]
    fn novelty_changes_the_true_constants() {
        let mut env = sim(Fidelity::Medium);
        let n = Novelty::none()
            .with(Constant::Length, Change::Scale(4.0))
            .with(Constant::Gravity, Change::Set(12.0));
        env.reset(0, &n).unwrap();
        let (_, p) = env.truth().unwrap();
        assert_eq!((p.length, p.gravity, p.masspole), (2.0, 12.0, 0.1));
        let bad = Novelty::none().with(Constant::Masspole, Change::Scale(0.0));
        assert!(matches!(
            env.reset(0, &bad),
            Err(EnvError::BadNovelty {
                constant: "masspole",
                ..
            })
        ));
        assert_eq!(Constant::parse("force_mag"), Some(Constant::ForceMag));
    }
}
