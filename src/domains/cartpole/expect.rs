//! What the agent's model expects of the pushes it executed, and how far the observations
//! were from it: the trajectory inconsistency of issue #19 item 4, model side.
//!
//! The cart-pole is unstable (small errors grow like e^{t·√(g/l)}), so one simulation over
//! a whole episode would measure the instability, not the model. The expectation is
//! re-anchored instead: the episode is cut into windows of `window` steps (the
//! controller's replanning period), each simulated from its first observation by
//! [`model_step`] (the PDDL+ process's own step, to 1e-12) with the pushes executed in
//! it; the inconsistency is the mean over windows of `Σ_{j=1..w} γʲ·‖o_{s+j} − ŝ_{s+j}‖₂`
//! over (x, ẋ, θ, θ̇).
//!
//! Under noisy sensors that mean of norms has a floor set by the noise, and a small model
//! error barely moves it; [`shifts`] is the second measure, for that case: the signed
//! one-step velocity residuals projected on the direction each constant would move the
//! prediction, standardised by their variance under a white-sensor-noise model (a score
//! test per MMO, which pools over episodes by adding).
//!
//! Invariants: a pure function of (model, τ, observations, pushes, delay, window, γ); the
//! forces are the agent's commands as it believes them applied (after the delay it
//! assumes, 0 N before the first arrives); an episode without steps gives 0; [`shifts`]
//! is a pure function of (model, τ, delay, observations, pushes, directions, region).

use super::control::model_step;
use super::dynamics::{Physics, State};
use super::env::{Action, Constant, Observation};

/// The states the model expects from `start` under the applied `forces` (N), one per
/// step.
pub fn expected(model: &Physics, tau: f64, start: State, forces: &[f64]) -> Vec<State> {
    let mut s = start;
    forces
        .iter()
        .map(|&f| {
            s = model_step(model, &s, f, tau);
            s
        })
        .collect()
}

/// The forces the commands `pushes` apply under an actuation delay of `delay` steps
/// (0 N before the first command arrives), with the model's `force_mag`.
pub fn applied_forces(model: &Physics, pushes: &[Action], delay: usize) -> Vec<f64> {
    (0..pushes.len())
        .map(|t| {
            t.checked_sub(delay)
                .and_then(|i| pushes.get(i))
                .map_or(0.0, |a| a.force(model.force_mag))
        })
        .collect()
}

/// Why an inconsistency cannot be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExpectError {
    /// There must be one more observation than pushes.
    #[error("{observations} observations for {pushes} pushes: expected one more observation than pushes")]
    Lengths {
        /// Observations given.
        observations: usize,
        /// Pushes given.
        pushes: usize,
    },
    /// `window` must be ≥ 1, γ in (0, 1] and every scale > 0.
    #[error(
        "window {window} and gamma {gamma}: expected window ≥ 1, 0 < gamma ≤ 1 and scales > 0"
    )]
    Parameters {
        /// The window.
        window: usize,
        /// The discount.
        gamma: f64,
    },
}

/// The windowed, discounted trajectory inconsistency of an episode: `observations[t]` is
/// the observation before the command `pushes[t]`; `delay` the actuation delay the agent
/// assumes (0 for the PDDL+ model as it stands). The components' errors are unscaled
/// ([`Measure`] with every scale 1).
pub fn inconsistency(
    model: &Physics,
    tau: f64,
    observations: &[Observation],
    pushes: &[Action],
    delay: usize,
    window: usize,
    gamma: f64,
) -> Result<f64, ExpectError> {
    Measure {
        delay,
        window,
        gamma,
        scale: [1.0; 4],
    }
    .inconsistency(model, tau, observations, pushes)
}

/// How the trajectory inconsistency is measured: the assumed actuation delay, the window,
/// the discount, and a scale per component of (x, ẋ, θ, θ̇) that each error is divided by
/// before the norm, so a component with a large sensor noise (ẋ, θ̇ in the high preset)
/// need not drown one that shows a model error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measure {
    /// Steps between a command and its push, as the agent assumes.
    pub delay: usize,
    /// Steps per re-anchored window (≥ 1).
    pub window: usize,
    /// The discount γ in (0, 1].
    pub gamma: f64,
    /// Each component's error is divided by its scale (> 0; 1 = unscaled).
    pub scale: [f64; 4],
}

impl Measure {
    /// The mean over windows of `Σ_{j=1..w} γʲ·‖(o_{s+j} − ŝ_{s+j}) / scale‖₂`.
    pub fn inconsistency(
        &self,
        model: &Physics,
        tau: f64,
        observations: &[Observation],
        pushes: &[Action],
    ) -> Result<f64, ExpectError> {
        let (window, gamma, scale) = (self.window, self.gamma, self.scale);
        if observations.len() != pushes.len() + 1 {
            return Err(ExpectError::Lengths {
                observations: observations.len(),
                pushes: pushes.len(),
            });
        }
        if window == 0
            || !(gamma > 0.0 && gamma <= 1.0)
            || !scale.iter().all(|s| s.is_finite() && *s > 0.0)
        {
            return Err(ExpectError::Parameters { window, gamma });
        }
        let (mut total, mut windows) = (0.0, 0u32);
        let forces = applied_forces(model, pushes, self.delay);
        for (w, chunk) in forces.chunks(window).enumerate() {
            let s = w * window;
            let mut state = observations[s].state();
            let mut discount = 1.0;
            let mut sum = 0.0;
            for (j, &f) in chunk.iter().enumerate() {
                state = model_step(model, &state, f, tau);
                discount *= gamma;
                let o = observations[s + j + 1].0;
                let d = state.to_array();
                let err2: f64 = (0..4)
                    .map(|i| {
                        let e = (o[i] - d[i]) / scale[i];
                        e * e
                    })
                    .sum();
                sum += discount * err2.sqrt();
            }
            total += sum;
            windows += 1;
        }
        Ok(if windows == 0 {
            0.0
        } else {
            total / f64::from(windows)
        })
    }
}

impl Measure {
    /// The mean of [`Measure::inconsistency`] over `episodes` (each its observations and
    /// pushes; 0 for none): noise independent per episode averages down, a persistent
    /// model error does not.
    pub fn mean_inconsistency(
        &self,
        model: &Physics,
        tau: f64,
        episodes: &[(&[Observation], &[Action])],
    ) -> Result<f64, ExpectError> {
        let mut total = 0.0;
        for (observations, pushes) in episodes {
            total += self.inconsistency(model, tau, observations, pushes)?;
        }
        Ok(total / episodes.len().max(1) as f64)
    }
}

/// The evidence of one episode (or several, added) that one constant of the model is
/// off: the score statistic of the one-step velocity residuals along the direction in
/// which changing that constant moves the model's prediction.
///
/// For step t, the residual is `r_t = o_{t+1} − step(model, o_t, F_t)` on (ẋ, θ̇) and the
/// direction `g_t = (step(model + δ, o_t, F_t) − step(model, o_t, F_t)) / δ` for the
/// constant's step δ. The statistic is `sum = Σ_t Σ_c g_{t,c}·r_{t,c} / σ_c²`, which is
/// 0 in expectation when the model is right and grows linearly in the number of steps
/// when that constant is off (the sign says which way), while the noise only grows like
/// its square root. Its variance under the stated noise model (each observed velocity is
/// the true one plus white noise of variance σ_c², the one-step prediction otherwise
/// right) is `var = Σ_c Σ_u (g_{u−1,c} − g_{u,c})² / σ_c²` (with `g_{−1} = g_n = 0`): a
/// residual is `n_{t+1} − n_t`, so the sum telescopes over each observation's noise.
/// σ_c² is estimated from the episode itself, from the residuals' autocovariance at lags
/// 0 and 1, so that a wrong model's larger residuals do not pass for noise.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Shift {
    /// `Σ g·r / σ²`.
    pub sum: f64,
    /// Its variance under the noise model.
    pub var: f64,
}

impl Shift {
    /// The evidence of two independent data sets together.
    pub fn pooled_with(self, other: Shift) -> Shift {
        Shift {
            sum: self.sum + other.sum,
            var: self.var + other.var,
        }
    }

    /// The standardised statistic `sum / √var` (0 without variance): ≈ N(0, 1) when the
    /// model is right.
    pub fn z(&self) -> f64 {
        if self.var > 0.0 {
            self.sum / self.var.sqrt()
        } else {
            0.0
        }
    }
}

/// Where the shift test uses a step: the observation's |x| and |θ| within these.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Region {
    /// |x| at most this (m).
    pub x: f64,
    /// |θ| at most this (rad).
    pub theta: f64,
}

impl Region {
    /// Every step.
    pub const ALL: Region = Region {
        x: f64::INFINITY,
        theta: f64::INFINITY,
    };
}

/// The [`Shift`] of each `(constant, step)` in `directions` for one episode
/// (`observations[t]` before the command `pushes[t]`, under an actuation delay of `delay`
/// steps as [`applied_forces`]). Only the steps from an observation inside `region`
/// (|x| ≤ `region.x`, |θ| ≤ `region.theta`: where the model is used to plan) count: a
/// falling pole or a cart at the track's end shows what the model leaves out (the
/// integrator, unmodelled friction at speed) far more than a change of its constants.
/// An episode without such steps, or whose residuals do not vary (no noise to measure
/// them against), gives no evidence (all zero).
pub fn shifts(
    model: &Physics,
    tau: f64,
    delay: usize,
    observations: &[Observation],
    pushes: &[Action],
    directions: &[(Constant, f64)],
    region: &Region,
) -> Result<Vec<Shift>, ExpectError> {
    if observations.len() != pushes.len() + 1 {
        return Err(ExpectError::Lengths {
            observations: observations.len(),
            pushes: pushes.len(),
        });
    }
    let n = pushes.len();
    let mut out = vec![Shift::default(); directions.len()];
    let inside: Vec<bool> = (0..n)
        .map(|t| {
            let o = observations[t].0;
            o[0].abs() <= region.x && o[2].abs() <= region.theta
        })
        .collect();
    let counted = inside.iter().filter(|&&i| i).count();
    if counted < 2 {
        return Ok(out);
    }
    let velocities = |s: State| [s.x_dot, s.theta_dot];
    let forces = applied_forces(model, pushes, delay);
    let predicted: Vec<[f64; 2]> = (0..n)
        .map(|t| velocities(model_step(model, &observations[t].state(), forces[t], tau)))
        .collect();
    let residuals: Vec<[f64; 2]> = (0..n)
        .map(|t| {
            let o = observations[t + 1].0;
            [o[1] - predicted[t][0], o[3] - predicted[t][1]]
        })
        .collect();
    // The sensor noise: a residual is n_{t+1} − n_t + δ_t with δ the model's error, slowly
    // varying, so lag 0 of the residuals' autocovariance is 2σ² + var δ and lag 1 is
    // −σ² + var δ; (lag 0 − lag 1) / 3 = σ² whatever the model's error.
    let mut noise = [0.0; 2];
    for (c, sigma2) in noise.iter_mut().enumerate() {
        let used = || residuals.iter().zip(&inside).filter(|(_, &i)| i);
        let m = used().map(|(r, _)| r[c]).sum::<f64>() / counted as f64;
        let (mut lag0, mut lag1, mut pairs) = (0.0, 0.0, 0usize);
        for t in 0..n {
            if inside[t] {
                lag0 += (residuals[t][c] - m).powi(2);
                if t + 1 < n && inside[t + 1] {
                    lag1 += (residuals[t][c] - m) * (residuals[t + 1][c] - m);
                    pairs += 1;
                }
            }
        }
        let lag1 = if pairs > 0 { lag1 / pairs as f64 } else { 0.0 };
        *sigma2 = (lag0 / counted as f64 - lag1) / 3.0;
    }
    if !noise.iter().all(|s| s.is_finite() && *s > 0.0) {
        return Ok(out);
    }
    for (shift, &(constant, step)) in out.iter_mut().zip(directions) {
        let mut moved = *model;
        constant.set(&mut moved, constant.get(model) + step);
        let moved_forces = applied_forces(&moved, pushes, delay);
        let mut previous = [0.0; 2];
        for t in 0..n {
            let m = velocities(model_step(
                &moved,
                &observations[t].state(),
                moved_forces[t],
                tau,
            ));
            for c in 0..2 {
                // A step left out has no weight, so the telescoping sum stays exact.
                let g = if inside[t] {
                    (m[c] - predicted[t][c]) / step
                } else {
                    0.0
                };
                shift.sum += g * residuals[t][c] / noise[c];
                shift.var += (g - previous[c]).powi(2) / noise[c];
                previous[c] = g;
            }
        }
        shift.var += previous
            .iter()
            .zip(noise)
            .map(|(g, s)| g * g / s)
            .sum::<f64>();
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domains::cartpole::control::{ControlOptions, Controller};
    use crate::domains::cartpole::env::{CartPole, Change, Constant, Environment, Novelty};
    use crate::domains::cartpole::preset::Preset;
    use crate::world::preset::Fidelity;

    /// One controlled episode (the controller on gymnasium's constants): observations
    /// and pushes.
    fn episode(
        fidelity: Fidelity,
        novelty: &Novelty,
        seed: u64,
    ) -> (Vec<Observation>, Vec<Action>) {
        let mut env = CartPole::new(Preset::shipped(fidelity).unwrap());
        let opts = ControlOptions {
            assumed_delay_steps: u32::from(fidelity == Fidelity::High),
            ..ControlOptions::default()
        };
        let mut c = Controller::new(Physics::GYMNASIUM, 0.02, opts).unwrap();
        let mut obs = vec![env.reset(seed, novelty).unwrap()];
        let mut pushes = Vec::new();
        loop {
            let a = c.act(obs.last().unwrap()).unwrap();
            let st = env.step(a).unwrap();
            pushes.push(a);
            obs.push(st.observation);
            if st.done {
                return (obs, pushes);
            }
        }
    }

    fn score(model: &Physics, ep: &(Vec<Observation>, Vec<Action>)) -> f64 {
        inconsistency(model, 0.02, &ep.0, &ep.1, 0, 5, 0.9).unwrap()
    }

    #[test]
    fn the_true_model_is_consistent_and_novelties_are_not() {
        let gym = Physics::GYMNASIUM;
        let none = episode(Fidelity::Medium, &Novelty::none(), 1);
        // Medium with the true constants: only the sin/cos polynomials differ.
        let c0 = score(&gym, &none);
        assert!(c0 < 1e-5, "{c0:e}");
        for (constant, factor) in [
            (Constant::Length, 4.0),
            (Constant::Gravity, 1.5),
            (Constant::ForceMag, 0.6),
        ] {
            let n = Novelty::none().with(constant, Change::Scale(factor));
            let ep = episode(Fidelity::Medium, &n, 1);
            let c = score(&gym, &ep);
            assert!(
                c > 100.0 * c0.max(1e-6),
                "{constant:?} x{factor}: {c:e} vs {c0:e}"
            );
            // The repaired model (the true constant) is consistent again.
            let repaired = n.apply(&gym).unwrap();
            assert!(score(&repaired, &ep) < 1e-5, "{constant:?}");
        }
        // High: noise, friction, RK4 and the delay make even the true constants inconsistent;
        // assuming the delay removes most of it, leaving the sensors' noise.
        let high = episode(Fidelity::High, &Novelty::none(), 1);
        let raw = score(&gym, &high);
        let delayed = inconsistency(&gym, 0.02, &high.0, &high.1, 1, 5, 0.9).unwrap();
        assert!(raw > 1e-3 && delayed < raw / 3.0, "{raw} {delayed}");
        assert_eq!(
            applied_forces(&gym, &[Action::Left, Action::Right], 1),
            vec![0.0, -10.0]
        );
    }

    #[test]
    fn the_shift_test_sees_inside_the_noise_floor_what_c_does_not() {
        use crate::domains::cartpole::repair::CartMmo;
        let gym = Physics::GYMNASIUM;
        let dirs: Vec<(Constant, f64)> = CartMmo::shipped_set()
            .iter()
            .map(|m| (m.constant, m.delta))
            .collect();
        let region = Region {
            x: 2.0,
            theta: 6f64.to_radians(),
        };
        let z = |ep: &(Vec<Observation>, Vec<Action>)| {
            let s = shifts(&gym, 0.02, 1, &ep.0, &ep.1, &dirs, &region).unwrap();
            s.iter().map(|s| s.z().abs()).fold(0.0, f64::max)
        };
        let c = |ep: &(Vec<Observation>, Vec<Action>)| {
            inconsistency(&gym, 0.02, &ep.0, &ep.1, 1, 5, 0.9).unwrap()
        };
        let heavy = Novelty::none().with(Constant::Masspole, Change::Scale(1.5));
        for seed in 1..4 {
            let none = episode(Fidelity::High, &Novelty::none(), seed);
            let novel = episode(Fidelity::High, &heavy, seed);
            // C moves by less than its episode-to-episode spread (±0.004); z by far more.
            assert!((c(&novel) - c(&none)).abs() < 0.02, "{seed}");
            assert!(
                z(&none) < 5.0 && z(&novel) > 10.0,
                "{seed}: {} {}",
                z(&none),
                z(&novel)
            );
            // The true constants make the novel episode consistent again.
            let truth = heavy.apply(&gym).unwrap();
            let s = shifts(&truth, 0.02, 1, &novel.0, &novel.1, &dirs, &region).unwrap();
            assert!(s.iter().all(|s| s.z().abs() < 5.0), "{s:?}");
        }
        // Evidence adds over episodes; no steps, no evidence.
        let a = Shift { sum: 3.0, var: 4.0 };
        assert_eq!(a.pooled_with(a), Shift { sum: 6.0, var: 8.0 });
        assert_eq!(Shift::default().z(), 0.0);
        let o = [Observation([0.0; 4])];
        assert_eq!(
            shifts(&gym, 0.02, 0, &o, &[], &dirs, &Region::ALL).unwrap(),
            vec![Shift::default(); 6]
        );
        assert!(shifts(&gym, 0.02, 0, &o, &[Action::Left], &dirs, &Region::ALL).is_err());
    }

    #[test]
    fn bad_arguments_are_errors() {
        let o = [Observation([0.0; 4])];
        let gym = Physics::GYMNASIUM;
        assert!(matches!(
            inconsistency(&gym, 0.02, &o, &[Action::Left], 0, 5, 0.9),
            Err(ExpectError::Lengths { .. })
        ));
        assert!(matches!(
            inconsistency(&gym, 0.02, &o, &[], 0, 0, 0.9),
            Err(ExpectError::Parameters { .. })
        ));
        assert_eq!(inconsistency(&gym, 0.02, &o, &[], 0, 5, 0.9), Ok(0.0));
    }
}
