//! The CartPole fidelity presets (domains/cartpole/fidelity/{medium,high}.yaml): every
//! constant of the built-in simulator, read into typed values and checked.
//!
//! Invariants: unknown keys are errors (`deny_unknown_fields`); a preset that loads has
//! finite, physically meaningful values (positive masses, length, force, step; friction,
//! noise and quanta ≥ 0); errors are [`PresetError`] values naming the file, never panics.
//! The shipped files are compiled in ([`Preset::shipped`]) so the simulator needs no
//! working directory.

use super::dynamics::Physics;
use crate::world::preset::Fidelity;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// How the simulator advances the state by one step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// Gymnasium's explicit Euler step.
    Euler,
    /// Classical fourth-order Runge–Kutta.
    Rk4,
}

/// Limits whose crossing ends an episode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// |θ| beyond this many degrees ends the episode.
    pub theta_deg: f64,
    /// |x| beyond this many metres ends the episode.
    pub x: f64,
}

impl Limits {
    /// The angle limit in radians, in gymnasium's order of operations (θ°·2·π/360).
    pub fn theta_rad(&self) -> f64 {
        self.theta_deg * 2.0 * std::f64::consts::PI / 360.0
    }
}

/// The initial-state distribution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reset {
    /// Each component uniform on [−bound, bound).
    pub bound: f64,
}

/// What the sensors add to the true state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sensor {
    /// Gaussian noise sd of (x, ẋ, θ, θ̇); 0 draws nothing for that component.
    pub noise_sd: [f64; 4],
    /// Quantisation step of each component (round half up to a multiple); 0 = none.
    pub quantum: [f64; 4],
}

/// The actuator.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Actuation {
    /// Steps between a command and its push; the first `delay_steps` steps push with 0 N.
    pub delay_steps: u32,
}

/// One preset file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Preset {
    /// Which preset this is.
    pub fidelity: Fidelity,
    /// The step rule.
    pub integrator: Integrator,
    /// Seconds per step τ.
    pub tau_s: f64,
    /// Steps after which an episode is done.
    pub max_steps: u32,
    /// The true constants (before any novelty).
    #[serde(with = "PhysicsDef")]
    pub physics: Physics,
    /// Episode-ending limits.
    pub limits: Limits,
    /// Initial-state distribution.
    pub reset: Reset,
    /// Sensor noise and quantisation.
    pub sensor: Sensor,
    /// Actuation delay.
    pub actuation: Actuation,
}

/// The YAML form of [`Physics`] (which stays free of serde), for `#[serde(with)]`: the six
/// constants by name.
#[derive(Serialize, Deserialize)]
#[serde(remote = "Physics", deny_unknown_fields)]
pub struct PhysicsDef {
    /// g, m/s².
    gravity: f64,
    /// Cart mass, kg.
    masscart: f64,
    /// Pole mass, kg.
    masspole: f64,
    /// Half the pole's length, m.
    length: f64,
    /// Push magnitude, N.
    force_mag: f64,
    /// Viscous cart friction, N·s/m.
    friction: f64,
}

/// Why a preset did not load.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PresetError {
    /// The file could not be read.
    #[error("{file}: cannot read: {message}")]
    Read {
        /// The file.
        file: String,
        /// The I/O error.
        message: String,
    },
    /// The YAML does not have the preset's shape.
    #[error("{file}: {message}")]
    Shape {
        /// The file.
        file: String,
        /// The parser's message (with line and column).
        message: String,
    },
    /// A value is out of range.
    #[error("{file}: `{key}` = {value}: expected {expected}")]
    Value {
        /// The file.
        file: String,
        /// The key path.
        key: String,
        /// The value found.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
}

const MEDIUM: &str = include_str!("../../../domains/cartpole/fidelity/medium.yaml");
const HIGH: &str = include_str!("../../../domains/cartpole/fidelity/high.yaml");

impl Preset {
    /// The shipped preset of `fidelity` (the file compiled into the binary).
    pub fn shipped(fidelity: Fidelity) -> Result<Preset, PresetError> {
        match fidelity {
            Fidelity::Medium => Preset::parse(MEDIUM, "domains/cartpole/fidelity/medium.yaml"),
            Fidelity::High => Preset::parse(HIGH, "domains/cartpole/fidelity/high.yaml"),
        }
    }

    /// Read and check a preset file.
    pub fn load(path: &Path) -> Result<Preset, PresetError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| PresetError::Read {
            file: file.clone(),
            message: e.to_string(),
        })?;
        Preset::parse(&text, &file)
    }

    /// Parse and check preset text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Preset, PresetError> {
        let p: Preset = yaml_serde::from_str(text).map_err(|e| PresetError::Shape {
            file: file.to_string(),
            message: e.to_string(),
        })?;
        p.check(file)?;
        Ok(p)
    }

    fn check(&self, file: &str) -> Result<(), PresetError> {
        match self.problems().into_iter().next() {
            None => Ok(()),
            Some(p) => Err(PresetError::Value {
                file: file.to_string(),
                key: p.key,
                value: p.value,
                expected: p.expected,
            }),
        }
    }

    /// Every value out of its range, in file order (empty for a usable preset).
    pub fn problems(&self) -> Vec<Problem> {
        let ph = &self.physics;
        let positive = "a finite number > 0";
        let non_negative = "a finite number ≥ 0";
        let mut checks: Vec<(String, f64, bool)> = vec![
            ("tau_s".into(), self.tau_s, true),
            ("physics.gravity".into(), ph.gravity, false),
            ("physics.masscart".into(), ph.masscart, true),
            ("physics.masspole".into(), ph.masspole, true),
            ("physics.length".into(), ph.length, true),
            ("physics.force_mag".into(), ph.force_mag, true),
            ("physics.friction".into(), ph.friction, false),
            ("limits.theta_deg".into(), self.limits.theta_deg, true),
            ("limits.x".into(), self.limits.x, true),
            ("reset.bound".into(), self.reset.bound, false),
        ];
        for i in 0..4 {
            checks.push((
                format!("sensor.noise_sd[{i}]"),
                self.sensor.noise_sd[i],
                false,
            ));
            checks.push((
                format!("sensor.quantum[{i}]"),
                self.sensor.quantum[i],
                false,
            ));
        }
        let mut out: Vec<Problem> = checks
            .into_iter()
            .filter(|(_, value, strict)| {
                !(value.is_finite() && if *strict { *value > 0.0 } else { *value >= 0.0 })
            })
            .map(|(key, value, strict)| Problem {
                key,
                value,
                expected: if strict { positive } else { non_negative },
            })
            .collect();
        if self.max_steps == 0 {
            out.push(Problem {
                key: "max_steps".into(),
                value: 0.0,
                expected: "at least 1 step",
            });
        }
        out
    }
}

/// A preset value out of its range.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// The key path (`physics.length`, `sensor.quantum[2]`).
    pub key: String,
    /// The value found.
    pub value: f64,
    /// What it must be.
    pub expected: &'static str,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_presets_load_with_the_documented_values() {
        let m = Preset::shipped(Fidelity::Medium).unwrap();
        assert_eq!(m.physics, Physics::GYMNASIUM);
        assert_eq!(m.integrator, Integrator::Euler);
        assert_eq!((m.tau_s, m.max_steps), (0.02, 200));
        assert_eq!(
            m.limits.theta_rad(),
            12.0 * 2.0 * std::f64::consts::PI / 360.0
        );
        assert_eq!(m.actuation.delay_steps, 0);
        let h = Preset::shipped(Fidelity::High).unwrap();
        assert_eq!(h.integrator, Integrator::Rk4);
        assert!(h.physics.friction > 0.0 && h.actuation.delay_steps == 1);
        assert!(h.sensor.noise_sd.iter().all(|&s| s > 0.0));
    }

    #[test]
    fn bad_presets_are_errors_naming_the_key() {
        let bad = MEDIUM.replace("masspole: 0.1", "masspole: -0.1");
        let e = Preset::parse(&bad, "m.yaml").unwrap_err();
        assert!(e.to_string().contains("physics.masspole"), "{e}");
        let unknown = MEDIUM.replace("friction: 0.0", "friction: 0.0\n  drag: 1.0");
        let e = Preset::parse(&unknown, "m.yaml").unwrap_err();
        assert!(e.to_string().contains("drag"), "{e}");
        let e = Preset::parse("fidelity: medium", "m.yaml").unwrap_err();
        assert!(matches!(e, PresetError::Shape { .. }), "{e}");
    }
}
