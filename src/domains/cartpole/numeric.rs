//! Elementary functions and a random generator built from IEEE-754 `+ − × ÷` and `sqrt`
//! only, so that tests/cartpole_env.py (Python, standard library) computes every CartPole
//! step and every sensor draw bit for bit like this file.
//!
//! Why not `f64::sin` or `libm`: the standard library calls the platform's libm (glibc on
//! Linux, another on macOS) and the `libm` crate is a port of musl's; neither promises the
//! same last bit as the other or as Python's `math` module. The four IEEE operations and
//! `sqrt` are correctly rounded everywhere, so a fixed sequence of them gives the same
//! double on every machine and in every language.
//!
//! Invariants: no `mul_add`, no function of `std`/`libm` beyond `sqrt` and `floor`
//! (exact); every constant is written as the same decimal literal in the Python twin;
//! the order of operations is the one written here (the Python file repeats it line for
//! line). Accuracy: `sin`/`cos` within about 1 ulp for |x| < 2²⁰·π/2 (argument reduction
//! by a two-part π/2, then Taylor polynomials on [−π/4, π/4] truncated below 2⁻⁵⁵), `ln`
//! within a few ulp on normal positive numbers. Not correctly rounded: results can differ
//! from glibc's in the last bit, which only matters against gymnasium itself.

// `FRAC_2_PI`, `SQRT_2` and `TAU` are the doubles nearest 2/π, √2 and 2π (the Python twin
// writes them as 0.6366197723675814, 1.4142135623730951 and 6.283185307179586).
use std::f64::consts::{FRAC_2_PI, SQRT_2, TAU};

/// π/2 in two parts (fdlibm's `pio2_1`, 33 bits, and its tail): `k·HI` is exact for
/// |k| < 2²⁰.
const FRAC_PI_2_HI: f64 = 1.570_796_326_734_125_6;
const FRAC_PI_2_LO: f64 = 6.077_100_506_506_192e-11;
/// ln 2 in two parts (fdlibm's `ln2_hi`, `ln2_lo`): `e·HI` is exact for |e| < 2¹¹.
const LN2_HI: f64 = 6.931_471_803_691_238e-1;
const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;

/// sin r for |r| ≤ π/4: r + r·s·(−1/3! + s·(1/5! − …)), s = r², through r¹⁹/19!.
fn sin_kernel(r: f64) -> f64 {
    let s = r * r;
    let mut p = -1.0 / 121_645_100_408_832_000.0; // −1/19!
    p = 1.0 / 355_687_428_096_000.0 + s * p; // 1/17!
    p = -1.0 / 1_307_674_368_000.0 + s * p; // −1/15!
    p = 1.0 / 6_227_020_800.0 + s * p; // 1/13!
    p = -1.0 / 39_916_800.0 + s * p; // −1/11!
    p = 1.0 / 362_880.0 + s * p; // 1/9!
    p = -1.0 / 5_040.0 + s * p; // −1/7!
    p = 1.0 / 120.0 + s * p; // 1/5!
    p = -1.0 / 6.0 + s * p; // −1/3!
    r + r * s * p
}

/// cos r for |r| ≤ π/4: 1 + s·(−1/2! + s·(1/4! + s·(−1/6! + …))), s = r², through r¹⁸/18!.
fn cos_kernel(r: f64) -> f64 {
    let s = r * r;
    let mut p = -1.0 / 6_402_373_705_728_000.0; // −1/18!
    p = 1.0 / 20_922_789_888_000.0 + s * p; // 1/16!
    p = -1.0 / 87_178_291_200.0 + s * p; // −1/14!
    p = 1.0 / 479_001_600.0 + s * p; // 1/12!
    p = -1.0 / 3_628_800.0 + s * p; // −1/10!
    p = 1.0 / 40_320.0 + s * p; // 1/8!
    p = -1.0 / 720.0 + s * p; // −1/6!
    p = 1.0 / 24.0 + s * p; // 1/4!
    p = -0.5 + s * p; // −1/2!
    1.0 + s * p
}

/// (sin x, cos x). NaN for a non-finite `x`.
pub fn sin_cos(x: f64) -> (f64, f64) {
    if !x.is_finite() {
        return (f64::NAN, f64::NAN);
    }
    let k = (x * FRAC_2_PI + 0.5).floor();
    let r = (x - k * FRAC_PI_2_HI) - k * FRAC_PI_2_LO;
    let (s, c) = (sin_kernel(r), cos_kernel(r));
    // k is an integral double; its quadrant is k mod 4 (Euclidean), computed exactly.
    let q = k - 4.0 * (k / 4.0).floor();
    if q == 0.0 {
        (s, c)
    } else if q == 1.0 {
        (c, -s)
    } else if q == 2.0 {
        (-s, -c)
    } else {
        (-c, s)
    }
}

/// Natural logarithm of a positive normal number (NaN otherwise): x = m·2ᵉ with
/// m ∈ [√½, √2), ln m = 2 atanh((m−1)/(m+1)) by its series through z¹²/25.
pub fn ln(x: f64) -> f64 {
    if !(x.is_normal() && x > 0.0) {
        return f64::NAN;
    }
    let bits = x.to_bits();
    let mut e = ((bits >> 52) & 0x7FF) as i64 - 1023;
    let mut m = f64::from_bits((bits & 0x000F_FFFF_FFFF_FFFF) | (1023 << 52));
    if m > SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    let s = (m - 1.0) / (m + 1.0);
    let z = s * s;
    let mut p = 2.0 / 25.0;
    p = 2.0 / 23.0 + z * p;
    p = 2.0 / 21.0 + z * p;
    p = 2.0 / 19.0 + z * p;
    p = 2.0 / 17.0 + z * p;
    p = 2.0 / 15.0 + z * p;
    p = 2.0 / 13.0 + z * p;
    p = 2.0 / 11.0 + z * p;
    p = 2.0 / 9.0 + z * p;
    p = 2.0 / 7.0 + z * p;
    p = 2.0 / 5.0 + z * p;
    p = 2.0 / 3.0 + z * p;
    p = 2.0 + z * p;
    let ef = e as f64;
    ef * LN2_HI + (s * p + ef * LN2_LO)
}

/// The SplitMix64 finaliser.
fn mix(x: u64) -> u64 {
    let mut z = x;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The named streams of a CartPole episode: the initial state and the sensor noise draw
/// from separate generators, so a preset with noise starts where one without does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u64)]
pub enum Stream {
    /// The four uniforms of the initial state.
    Reset = 1,
    /// Sensor noise, four normals per observation.
    Sensor = 2,
    /// A trial's episode seeds (one word per episode, in order; the agent's trial, not the
    /// simulator, draws from it).
    Trial = 3,
}

/// SplitMix64 (Steele, Lea, Flood 2014), seeded per (episode seed, stream) by
/// `state₀ = mix(seed + mix(stream))` (wrapping): small enough to repeat in Python.
#[derive(Debug, Clone)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// The generator of `stream` for the episode `seed`.
    pub fn new(seed: u64, stream: Stream) -> Self {
        SplitMix64 {
            state: mix(seed.wrapping_add(mix(stream as u64))),
        }
    }

    /// The next 64-bit word.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        mix(self.state)
    }

    /// `(next >> 11)·2⁻⁵³`, uniform on [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
    }

    /// Standard normal by Box–Muller, `√(−2 ln(1−U₁))·cos(2πU₂)` (two uniforms); `1−U₁`
    /// is in [2⁻⁵³, 1], a normal positive number.
    pub fn standard_normal(&mut self) -> f64 {
        let u1 = self.uniform();
        let u2 = self.uniform();
        (-2.0 * ln(1.0 - u1)).sqrt() * sin_cos(TAU * u2).1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sin_cos_are_accurate_and_odd_even() {
        // Against the platform's libm, within 2 ulp over several periods.
        let mut worst: f64 = 0.0;
        for i in -20_000..=20_000 {
            let x = f64::from(i) * 0.000_731_3;
            let (s, c) = sin_cos(x);
            worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
            let (sn, cn) = sin_cos(-x);
            assert_eq!(sn, -s, "sin is odd at {x}");
            assert_eq!(cn, c, "cos is even at {x}");
        }
        assert!(worst <= 4.5e-16, "worst {worst:e}");
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert!(sin_cos(f64::INFINITY).0.is_nan());
    }

    #[test]
    fn ln_is_accurate() {
        let mut x = 1.0e-300;
        while x < 1.0e300 {
            let rel = (ln(x) - x.ln()).abs() / x.ln().abs().max(1e-300);
            assert!(rel <= 4.0e-16 || (ln(x) - x.ln()).abs() <= 2.3e-16, "{x}");
            x *= 1.37;
        }
        assert_eq!(ln(1.0), 0.0);
        assert!(ln(0.0).is_nan() && ln(-1.0).is_nan());
        for u in [0.5, 0.75, 0.999_999, 1.0 / 9_007_199_254_740_992.0] {
            assert!(
                (ln(u) - u.ln()).abs() <= 1e-15 * u.ln().abs().max(1.0),
                "{u}"
            );
        }
    }

    #[test]
    fn splitmix_reference_words() {
        // The standard SplitMix64 sequence from state 0 (the first output is the
        // finaliser of the golden-ratio increment).
        let mut g = SplitMix64 { state: 0 };
        assert_eq!(g.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(g.next_u64(), 0x6E78_9E6A_A1B9_65F4);
    }

    #[test]
    fn normals_have_unit_moments() {
        // 40 000 draws: the mean's sd is 0.005, the variance's about 0.007.
        let mut g = SplitMix64::new(3, Stream::Sensor);
        let n = 40_000;
        let xs: Vec<f64> = (0..n).map(|_| g.standard_normal()).collect();
        let mean = xs.iter().sum::<f64>() / f64::from(n);
        let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / f64::from(n);
        assert!(mean.abs() < 0.025, "{mean}");
        assert!((var - 1.0).abs() < 0.035, "{var}");
    }
}
