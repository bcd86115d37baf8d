//! Deterministic randomness: one ChaCha20 key per battle, split into named streams.
//!
//! Owns the key derivation and the explicit samplers of ../shared/SIMULATION.md §1.
//! Invariants: every random draw in a campaign comes from a [`BattleKey`] and a [`Stream`];
//! the key ignores the agent (baseline and HYDRA in a trial share every draw: the paired
//! design of METRICS.md); samplers use only `next_u64` and `libm`, never `rand_distr`
//! (which does not promise value stability across versions), so the same key gives the
//! same numbers on every machine and every crate version.

use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha20Rng;

/// The battle index used for trial-level draws (onset, strength, placement).
pub const TRIAL_LEVEL: u32 = 0xFFFF_FFFF;

/// Identifies one battle of one trial of a campaign; the root of all its randomness.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct BattleKey {
    /// The experiment's `seed`.
    pub seed: u64,
    /// The trial (campaign index within a matrix cell).
    pub trial: u32,
    /// The battle (0-based), or [`TRIAL_LEVEL`].
    pub battle: u32,
    /// The novelty column ([`column_of`] its variant, `none` for a control campaign): each
    /// novelty column of a table is an independent sample (SIMULATION.md §1 decision 3).
    /// The key ignores the agent and the fidelity, so those stay paired.
    pub column: u64,
}

/// The column word of a novelty `variant` (`none` for a control campaign): the first 8
/// bytes, little-endian, of the SHA-256 of its name.
pub fn column_of(variant: &str) -> u64 {
    use sha2::{Digest, Sha256};
    let d = Sha256::digest(variant.as_bytes());
    let mut w = [0u8; 8];
    w.copy_from_slice(&d[..8]);
    u64::from_le_bytes(w)
}

/// The variant name of a control campaign's column.
pub const CONTROL_COLUMN: &str = "none";

/// Named streams isolate subsystems' draws (SIMULATION.md §1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u64)]
pub enum Stream {
    /// Onset, strength, placement (trial level).
    Trial = 0,
    /// Slips, Gamma delays.
    Actuation = 1,
    /// Zones, wind, vortex.
    Environment = 2,
    /// Target choice, Pk, swarm.
    Threat = 3,
    /// Swerling, warning, telemetry, BDA.
    Sensor = 4,
    /// Communication frames.
    Comms = 5,
    /// Lock, CEP, dud.
    Weapon = 6,
    /// Per-battle nuisance, drawn at reset in a fixed order.
    Nuisance = 7,
    /// Mobile SAM and enemy aircraft motion.
    EnemyMotion = 8,
}

/// The splitmix64 finaliser (wrapping arithmetic).
fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The per-trial seed shown by `expand`: the first word of every battle key of the trial.
pub fn trial_seed(seed: u64, trial: u32) -> u64 {
    splitmix64(seed ^ u64::from(trial))
}

impl BattleKey {
    /// The key for trial-level draws of `trial`.
    pub fn trial_level(seed: u64, trial: u32, column: u64) -> Self {
        BattleKey {
            seed,
            trial,
            battle: TRIAL_LEVEL,
            column,
        }
    }

    /// The 32-byte ChaCha20 key (SIMULATION.md §1).
    fn chacha_key(&self) -> [u8; 32] {
        let mut key = [0u8; 32];
        let mut s = self.seed;
        let words = [
            u64::from(self.trial),
            u64::from(self.battle),
            self.column,
            0x5349_4D5F_5345_4544,
        ];
        for (i, v) in words.into_iter().enumerate() {
            s = splitmix64(s ^ v);
            key[8 * i..8 * i + 8].copy_from_slice(&s.to_le_bytes());
        }
        key
    }

    /// A fresh generator positioned at the start of `stream`.
    pub fn rng(&self, stream: Stream) -> Rng {
        let mut inner = ChaCha20Rng::from_seed(self.chacha_key());
        inner.set_stream(stream as u64);
        Rng { inner }
    }
}

/// The generator of a report's campaign-cluster bootstrap (METRICS.md §2c) for one
/// resampling unit `label` (e.g. `high/weather_zone`): ChaCha20 keyed by the SHA-256 of
/// `"hydra-exp bootstrap"`, a 0 byte, the experiment seed (8 bytes, little-endian) and the
/// label's UTF-8 bytes, stream 0. Independent of every battle key (no campaign draw can
/// coincide with it) and of which other labels a report resamples.
pub fn bootstrap_rng(seed: u64, label: &str) -> Rng {
    use sha2::{Digest, Sha256};
    let mut h = Sha256::new();
    h.update(b"hydra-exp bootstrap\0");
    h.update(seed.to_le_bytes());
    h.update(label.as_bytes());
    let key: [u8; 32] = h.finalize().into();
    Rng {
        inner: ChaCha20Rng::from_seed(key),
    }
}

/// A generator with the project's explicit, value-stable samplers.
#[derive(Debug, Clone)]
pub struct Rng {
    inner: ChaCha20Rng,
}

impl Rng {
    /// The next raw 64-bit word.
    pub fn next_u64(&mut self) -> u64 {
        self.inner.next_u64()
    }

    /// `U = (next_u64 >> 11) · 2⁻⁵³`, uniform on [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Bernoulli draw with probability `p` (one uniform consumed).
    pub fn chance(&mut self, p: f64) -> bool {
        self.uniform() < p
    }

    /// Uniform integer on `min..=max` (one uniform consumed). Requires `min <= max`.
    pub fn uniform_int(&mut self, min: u32, max: u32) -> u32 {
        let span = u64::from(max.saturating_sub(min)) + 1;
        let k = (self.uniform() * span as f64) as u64;
        // U < 1 keeps k < span; the min() guards against rounding at the top edge.
        min + k.min(span - 1) as u32
    }

    /// Standard normal by Box–Muller: `√(−2 ln(1−U₁))·cos(2πU₂)` (two uniforms).
    pub fn standard_normal(&mut self) -> f64 {
        let u1 = self.uniform();
        let u2 = self.uniform();
        libm::sqrt(-2.0 * libm::log(1.0 - u1)) * libm::cos(2.0 * std::f64::consts::PI * u2)
    }

    /// Normal with the given mean and standard deviation.
    pub fn normal(&mut self, mean: f64, sd: f64) -> f64 {
        mean + sd * self.standard_normal()
    }

    /// `Gamma(2, θ) = −θ(ln(1−U₁)+ln(1−U₂))`.
    pub fn gamma2(&mut self, theta: f64) -> f64 {
        let u1 = self.uniform();
        let u2 = self.uniform();
        -theta * (libm::log(1.0 - u1) + libm::log(1.0 - u2))
    }

    /// Truncated normal on [min, max] by rejection: at most 10 000 tries, then clamp.
    pub fn truncated_normal(&mut self, mean: f64, sd: f64, min: f64, max: f64) -> f64 {
        let mut x = mean;
        for _ in 0..10_000 {
            x = self.normal(mean, sd);
            if (min..=max).contains(&x) {
                return x;
            }
        }
        x.clamp(min, max)
    }
}

pub use crate::world::settings::round_half_away;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_known_values() {
        // Reference values of the splitmix64 finaliser for x = 0 and x = 1.
        assert_eq!(splitmix64(0), 0xE220_A839_7B1D_CDAF);
        assert_eq!(splitmix64(1), 0x910A_2DEC_8902_5CC1);
    }

    #[test]
    fn keys_differ_by_trial_and_battle_but_not_stream_start() {
        let a = BattleKey {
            seed: 7,
            trial: 0,
            battle: 0,
            column: 0,
        }
        .chacha_key();
        let b = BattleKey {
            seed: 7,
            trial: 1,
            battle: 0,
            column: 0,
        }
        .chacha_key();
        let c = BattleKey {
            seed: 7,
            trial: 0,
            battle: 1,
            column: 0,
        }
        .chacha_key();
        assert_ne!(a, b);
        assert_ne!(a, c);
        assert_eq!(a[..8], trial_seed(7, 0).to_le_bytes());
    }

    #[test]
    fn streams_are_independent_and_repeatable() {
        let key = BattleKey {
            seed: 1,
            trial: 2,
            battle: 3,
            column: 0,
        };
        let x: Vec<u64> = (0..4).map(|_| key.rng(Stream::Trial).next_u64()).collect();
        assert!(x.windows(2).all(|w| w[0] == w[1]));
        assert_ne!(
            key.rng(Stream::Trial).next_u64(),
            key.rng(Stream::Threat).next_u64()
        );
    }

    #[test]
    fn uniform_int_covers_range_evenly() {
        let mut rng = BattleKey::trial_level(11, 0, 0).rng(Stream::Trial);
        let mut counts = [0u32; 10];
        for _ in 0..100_000 {
            let k = rng.uniform_int(3, 12);
            assert!((3..=12).contains(&k));
            counts[(k - 3) as usize] += 1;
        }
        // 10 000 expected per value; 4 sd ≈ 380.
        assert!(
            counts.iter().all(|&c| (9_600..=10_400).contains(&c)),
            "{counts:?}"
        );
    }

    #[test]
    fn truncated_normal_stays_in_bounds_with_right_mean() {
        let mut rng = BattleKey::trial_level(5, 0, 0).rng(Stream::Trial);
        let n = 20_000;
        let mut sum = 0.0;
        for _ in 0..n {
            let x = rng.truncated_normal(1.0, 0.5, 0.5, 3.0);
            assert!((0.5..=3.0).contains(&x));
            sum += x;
        }
        // TN(1, 0.5) on [0.5, 3]: mean = 1 + 0.5(φ(−1) − φ(4))/(Φ(4) − Φ(−1)) ≈ 1.1437.
        let mean = sum / n as f64;
        assert!((mean - 1.1437).abs() < 0.01, "{mean}");
    }

    #[test]
    fn gamma2_moments() {
        let mut rng = BattleKey::trial_level(9, 0, 0).rng(Stream::Actuation);
        let n = 50_000;
        let xs: Vec<f64> = (0..n).map(|_| rng.gamma2(1.0)).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!((mean - 2.0).abs() < 0.05, "{mean}");
        assert!((var - 2.0).abs() < 0.15, "{var}");
    }

    #[test]
    fn rounding_is_half_away_from_zero() {
        assert_eq!(round_half_away(1.5), 2.0);
        assert_eq!(round_half_away(2.5), 3.0);
        assert_eq!(round_half_away(-1.5), -2.0);
    }
}
