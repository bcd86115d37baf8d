//! High-fidelity physics components (SIMULATION.md §4): Swerling I detection, the α-β
//! tracker, the exact OU gust step, the Rankine vortex, the SAM launch computer, the
//! proportional-navigation missile and the weapon impact error. Pure functions of their
//! inputs and an explicit [`Rng`]; the battle loop composes them.
//!
//! Invariants: SI units (m, s, rad); `libm` for transcendental functions; no `mul_add`;
//! every parameter comes from the [`HighPreset`](crate::world::preset::HighPreset).

use crate::rng::Rng;
use crate::world::preset::{HighSam, Missile, Radar, Vortex, Weapon};

/// A 2-D vector (m or m/s).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct V2 {
    /// East.
    pub x: f64,
    /// North.
    pub y: f64,
}

impl V2 {
    /// A vector.
    pub const fn new(x: f64, y: f64) -> Self {
        V2 { x, y }
    }
    /// Sum.
    pub fn plus(self, o: V2) -> V2 {
        V2::new(self.x + o.x, self.y + o.y)
    }
    /// Difference.
    pub fn minus(self, o: V2) -> V2 {
        V2::new(self.x - o.x, self.y - o.y)
    }
    /// Scaled.
    pub fn scale(self, k: f64) -> V2 {
        V2::new(self.x * k, self.y * k)
    }
    /// Dot product.
    pub fn dot(self, o: V2) -> f64 {
        self.x * o.x + self.y * o.y
    }
    /// z of the cross product.
    pub fn cross(self, o: V2) -> f64 {
        self.x * o.y - self.y * o.x
    }
    /// Length.
    pub fn norm(self) -> f64 {
        libm::sqrt(self.dot(self))
    }
    /// Unit vector at angle `a` from +x, counter-clockwise.
    pub fn polar(a: f64) -> V2 {
        let (s, c) = libm::sincos(a);
        V2::new(c, s)
    }
}

/// Wraps an angle to (−π, π].
pub fn wrap(a: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    let q = a / two_pi;
    // floor(q) is exact, so its two common values need no libm call (±0 and every other
    // q go through libm::floor, which returns the same value anyway).
    let f = if q > 0.0 && q < 1.0 {
        0.0
    } else if (-1.0..0.0).contains(&q) {
        -1.0
    } else {
        libm::floor(q)
    };
    let mut x = a - two_pi * f;
    if x > std::f64::consts::PI {
        x -= two_pi;
    }
    x
}

/// `SNR(R) = SNR₀ (σ/σ₀)(R₀/R)⁴ 10^{b/10}`.
pub fn snr(snr0: f64, rcs: f64, rcs0: f64, r0: f64, range: f64, bias_db: f64) -> f64 {
    snr_with_gain(snr0, rcs, rcs0, r0, range, snr_gain(bias_db))
}

/// The bias gain `10^{b/10}` of [`snr`] (constant in a battle, so computed once).
pub fn snr_gain(bias_db: f64) -> f64 {
    libm::pow(10.0, bias_db / 10.0)
}

/// [`snr`] with its bias gain already computed ([`snr_gain`]); the same operations in
/// the same order, so the same value.
pub fn snr_with_gain(snr0: f64, rcs: f64, rcs0: f64, r0: f64, range: f64, gain: f64) -> f64 {
    let q = r0 / range.max(1.0);
    snr0 * (rcs / rcs0) * q * q * q * q * gain
}

/// Swerling I: `P_d = P_fa^{1/(1+SNR)}`.
fn detection_probability(pfa: f64, snr: f64) -> f64 {
    libm::pow(pfa, 1.0 / (1.0 + snr))
}

/// A Swerling I detection decided for a drawn uniform `u`: exactly
/// `u < detection_probability(pfa, snr)`, with the `pow` evaluated only when `u` falls
/// inside a cheap bracket of `P_d` (well under 1 % of scans).
///
/// `P_d = e^{−a}` with `a = −ln(P_fa)/(1 + SNR)`, and for `0 ≤ a < n`
/// `(1 − a/n)^n ≤ e^{−a} ≤ (1 + a/n)^{−n}` (from `1 + t ≤ e^t`); n = 64 (six squarings).
/// The computed `P_d`, `a` and the bounds are within 10⁻¹³ relative of their exact values,
/// so widening the bracket by 10⁻⁹ makes both early answers exact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Swerling {
    pfa: f64,
    neg_ln_pfa: f64,
}

impl Swerling {
    /// The test for false-alarm probability `pfa`.
    pub fn new(pfa: f64) -> Self {
        Swerling {
            pfa,
            neg_ln_pfa: -libm::log(pfa),
        }
    }

    /// Whether the draw `u` detects at this SNR (`u < P_fa^{1/(1+SNR)}`).
    pub fn detected(&self, u: f64, snr: f64) -> bool {
        let x = 1.0 / (1.0 + snr);
        let a = x * self.neg_ln_pfa;
        if (0.0..64.0).contains(&a) {
            let pow64 = |b: f64| {
                let mut p = b;
                for _ in 0..6 {
                    p *= p;
                }
                p
            };
            let upper = 1.0 / pow64(1.0 + a / 64.0);
            if u >= upper * (1.0 + 1e-9) {
                return false;
            }
            let lower = pow64(1.0 - a / 64.0);
            if u < lower * (1.0 - 1e-9) {
                return true;
            }
        }
        u < libm::pow(self.pfa, x)
    }
}

/// `d.norm() <= r`, exactly, mostly without the square root: the computed norm is the
/// correctly rounded `√(d·d)`, so `d·d` clearly below (above) `r²` decides it; only a
/// relative 10⁻¹² band around `r²` (where `r·r` itself is exact to 10⁻¹⁶) takes the root.
pub fn within(d: V2, r: f64) -> bool {
    let d2 = d.dot(d);
    if (1e-100..=1e100).contains(&r) {
        let r2 = r * r;
        if d2 <= r2 * (1.0 - 1e-12) {
            return true;
        }
        if d2 >= r2 * (1.0 + 1e-12) {
            return false;
        }
    }
    libm::sqrt(d2) <= r
}

/// The SAM radar's P_d at `range` (no bias).
pub fn sam_radar_pd(r: &Radar, range: f64, bias_db: f64) -> f64 {
    detection_probability(
        r.false_alarm,
        snr(
            r.snr0,
            r.rcs_m2,
            r.reference_rcs_m2,
            r.reference_range_m,
            range,
            bias_db,
        ),
    )
}

/// An α-β track filter (per axis), updated at scan times. Start-up uses the
/// least-squares gains `α_k = 2(2k−1)/(k(k+1))`, `β_k = 6/(k(k+1))` for the k-th
/// measurement until they fall to the steady (α, β): a zero initial velocity, or a raw
/// two-point velocity, would mislead the launch computer for many scans.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AlphaBeta {
    /// Estimated position.
    pub pos: V2,
    /// Estimated velocity.
    pub vel: V2,
    /// Measurements absorbed.
    pub hits: u32,
}

impl AlphaBeta {
    /// Predicts `dt` ahead and corrects with measurement `z`.
    pub fn update(&mut self, z: V2, dt: f64, alpha: f64, beta: f64) {
        self.hits = self.hits.saturating_add(1);
        if self.hits == 1 {
            self.pos = z;
            self.vel = V2::default();
            return;
        }
        let k = f64::from(self.hits);
        let a = alpha.max(2.0 * (2.0 * k - 1.0) / (k * (k + 1.0)));
        let b = beta.max(6.0 / (k * (k + 1.0)));
        let pred = self.pos.plus(self.vel.scale(dt));
        let r = z.minus(pred);
        self.pos = pred.plus(r.scale(a));
        self.vel = self.vel.plus(r.scale(b / dt));
    }

    /// Whether the filter holds a velocity estimate.
    pub fn ready(&self) -> bool {
        self.hits >= 2
    }
}

/// The exact OU step: `g' = g e^{−Δ/τ} + σ √(1 − e^{−2Δ/τ}) ξ`.
pub fn ou_step(g: f64, sigma: f64, tau: f64, delta: f64, rng: &mut Rng) -> f64 {
    OuStep::new(sigma, tau, delta).step(g, rng)
}

/// [`ou_step`] with its coefficients computed once (they are constant in a battle).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OuStep {
    decay: f64,
    scale: f64,
}

impl OuStep {
    /// `e^{−Δ/τ}` and `σ √(1 − e^{−2Δ/τ})`.
    pub fn new(sigma: f64, tau: f64, delta: f64) -> Self {
        let a = libm::exp(-delta / tau);
        OuStep {
            decay: a,
            scale: sigma * libm::sqrt(1.0 - a * a),
        }
    }

    /// One step from `g` (one standard normal drawn).
    pub fn step(&self, g: f64, rng: &mut Rng) -> f64 {
        g * self.decay + self.scale * rng.standard_normal()
    }
}

/// Rankine vortex wind at offset `d` from the centre with core radius `rc`: tangential
/// (counter-clockwise) `V_max r/r_c` inside, `V_max r_c/r` outside, radial inflow
/// `−inflow·v_θ`, tapered linearly to 0 over `[taper_start, taper_end]·r_c`.
pub fn rankine(v: &Vortex, rc: f64, d: V2) -> V2 {
    let r = d.norm();
    if r <= 0.0 || rc <= 0.0 {
        return V2::default();
    }
    let mut vt = if r <= rc {
        v.max_speed_mps * r / rc
    } else {
        v.max_speed_mps * rc / r
    };
    let (a, b) = (v.taper_start * rc, v.taper_end * rc);
    if r >= b {
        vt = 0.0;
    } else if r > a {
        vt *= (b - r) / (b - a);
    }
    let radial = d.scale(1.0 / r);
    let tangential = V2::new(-radial.y, radial.x);
    tangential.scale(vt).plus(radial.scale(-v.inflow * vt))
}

/// The launch computer's predicted intercept time `t*`, if one exists (SIMULATION.md §4):
/// `a = v·v − V_m²`, `b = 2(r·v + V_m² t₀)`, `c = r·r − V_m² t₀²`.
pub fn intercept_time(s: &HighSam, r: V2, v: V2) -> Option<f64> {
    let vm2 = s.missile_speed_mps * s.missile_speed_mps;
    let t0 = s.flyout_delay_s;
    let a = v.dot(v) - vm2;
    let b = 2.0 * (r.dot(v) + vm2 * t0);
    let c = r.dot(r) - vm2 * t0 * t0;
    let disc = b * b - 4.0 * a * c;
    if a >= 0.0 || disc < 0.0 {
        return None;
    }
    let t = (-b - libm::sqrt(disc)) / (2.0 * a);
    (t > 0.0).then_some(t)
}

/// The launch rule: track age, predicted intercept inside `R_max`, `t* ≤ t_fmax`.
pub fn launch_ok(s: &HighSam, track_age: f64, react: f64, rel: V2, vel: V2) -> Option<f64> {
    if track_age < react {
        return None;
    }
    let t = intercept_time(s, rel, vel)?;
    let t_fmax = s.max_range_m / s.missile_speed_mps + s.flyout_margin_s;
    let p = rel.plus(vel.scale(t));
    let present = s
        .launch_present_range
        .is_none_or(|k| rel.norm() <= k * s.max_range_m);
    (present && p.norm() <= s.max_range_m && t <= t_fmax).then_some(t)
}

/// A SAM missile in flight (proportional navigation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MissileState {
    /// Position.
    pub pos: V2,
    /// Heading, rad.
    pub heading: f64,
    /// Time since launch, s.
    pub age: f64,
    /// Previous line-of-sight angle.
    pub los: f64,
    /// Previous range to the target.
    pub range: f64,
    /// Launch site.
    pub site: V2,
}

impl MissileState {
    /// A missile launched from `site` toward `aim`.
    pub fn launch(site: V2, aim: V2, target: V2) -> Self {
        let d = aim.minus(site);
        let t = target.minus(site);
        MissileState {
            pos: site,
            heading: libm::atan2(d.y, d.x),
            age: 0.0,
            los: libm::atan2(t.y, t.x),
            range: t.norm(),
            site,
        }
    }

    /// Speed at its age: boost linearly to V_m over `boost_s` (SIMULATION.md §4).
    pub fn speed(&self, s: &HighSam) -> f64 {
        s.missile_speed_mps * (self.age / s.boost_s).min(1.0)
    }
}

/// A closest approach: miss distance and the point where it happened.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cpa {
    /// Miss distance, m.
    pub d_min: f64,
    /// Missile position at closest approach.
    pub point: V2,
}

/// Advances a missile one step against a target at `tp` moving at `tv`; returns the closest
/// approach when the range rate turns positive or the flight time runs out. `d_min` comes
/// from linear relative motion within the step.
pub fn missile_step(
    m: &mut MissileState,
    s: &HighSam,
    mp: &Missile,
    g: f64,
    tp: V2,
    tv: V2,
    dt: f64,
) -> Option<Cpa> {
    let rel0 = tp.minus(m.pos);
    let los = libm::atan2(rel0.y, rel0.x);
    let v = m.speed(s);
    let vm = V2::polar(m.heading).scale(v);
    let closing = -(tv.minus(vm)).dot(rel0) / rel0.norm().max(1e-9);
    let los_rate = if m.age > 0.0 {
        wrap(los - m.los) / dt
    } else {
        0.0
    };
    let a_max = mp.max_accel_g * g;
    let a = (mp.nav_constant * closing.max(0.0) * los_rate).clamp(-a_max, a_max);
    if v > 1.0 {
        m.heading = wrap(m.heading + a / v * dt);
    }
    m.los = los;
    m.age += dt;
    let v1 = m.speed(s);
    let vm1 = V2::polar(m.heading).scale(v1);
    let start = m.pos;
    m.pos = m.pos.plus(vm1.scale(dt));
    // Linear relative motion over the step: rel(τ) = rel0 + (tv − vm1) τ, τ ∈ [0, dt].
    let dv = tv.minus(vm1);
    let tau = if dv.dot(dv) > 0.0 {
        (-(rel0.dot(dv)) / dv.dot(dv)).clamp(0.0, dt)
    } else {
        0.0
    };
    let rel_min = rel0.plus(dv.scale(tau));
    let t_fmax = s.max_range_m / s.missile_speed_mps + s.flyout_margin_s;
    m.range = rel0.plus(dv.scale(dt)).norm();
    // Closest approach: the range rate turns positive within the step (after the boost,
    // when a slow missile may still be outrun), or the flight time runs out.
    if (tau < dt && m.age > s.boost_s) || m.age >= t_fmax {
        return Some(Cpa {
            d_min: rel_min.norm(),
            point: start.plus(vm1.scale(tau)),
        });
    }
    None
}

/// `Pk = pk·g_R·g_M` (SIMULATION.md §4).
pub fn missile_pk(mp: &Missile, s: &HighSam, cpa_point: V2, site: V2, load_factor: f64) -> f64 {
    let rho = cpa_point.minus(site).norm() / s.max_range_m;
    let g_r = 1.0
        - mp.range_falloff
            * ((rho - mp.range_falloff_start) / (1.0 - mp.range_falloff_start)).clamp(0.0, 1.0);
    let g_m = 1.0 - mp.maneuver_falloff * (load_factor - 1.0).clamp(0.0, 1.0);
    mp.pk * g_r * g_m
}

/// The guidance error of one release: circular normal with σ_e = CEP/1.1774 per axis.
pub fn guidance_error(w: &Weapon, degraded: bool, rng: &mut Rng) -> V2 {
    let cep = if degraded {
        w.gps_degraded_cep_m
    } else {
        w.cep_m
    };
    // CEP = σ √(2 ln 2) = 1.1774 σ for a circular normal.
    let sigma = cep / libm::sqrt(2.0 * libm::log(2.0));
    V2::new(rng.normal(0.0, sigma), rng.normal(0.0, sigma))
}

#[cfg(test)]
mod tests {
    //! The shortcuts decide exactly what the direct formulas decide (same booleans, same
    //! values), on the HF preset's false-alarm probability and around every boundary.
    use super::*;
    use crate::rng::{BattleKey, Stream};

    fn rng() -> Rng {
        BattleKey {
            seed: 5,
            trial: 0,
            battle: 0,
            column: 0,
        }
        .rng(Stream::Sensor)
    }

    #[test]
    fn swerling_decides_as_the_pow() {
        let mut r = rng();
        let mut exact = 0;
        for pfa in [1e-6, 1e-3, 0.5] {
            let s = Swerling::new(pfa);
            for k in 0..200_000 {
                let snr = libm::pow(10.0, 6.0 * r.uniform() - 3.0);
                let pd = detection_probability(pfa, snr);
                // Every fourth draw sits right at P_d (the band where the pow decides).
                let u = if k % 4 == 0 {
                    pd * (1.0 + 1e-10 * (2.0 * r.uniform() - 1.0))
                } else {
                    r.uniform()
                };
                assert_eq!(s.detected(u, snr), u < pd, "pfa {pfa} snr {snr} u {u}");
                exact += usize::from((u - pd).abs() < 1e-9 * pd);
            }
        }
        assert!(exact > 100_000, "{exact}");
    }

    #[test]
    fn within_decides_as_the_norm() {
        let mut r = rng();
        for rad in [1500.0, 20_000.0, 1e-3, 0.0, 7.3e5] {
            for k in 0..100_000 {
                let th = 2.0 * std::f64::consts::PI * r.uniform();
                // Lengths within a few ulps of the radius, and anywhere up to 2×.
                let len = if k % 2 == 0 {
                    rad * (1.0 + 4e-16 * (2.0 * r.uniform() - 1.0))
                } else {
                    2.0 * rad * r.uniform()
                };
                let d = V2::polar(th).scale(len);
                assert_eq!(within(d, rad), d.norm() <= rad, "{d:?} {rad}");
            }
        }
        assert!(!within(V2::new(f64::NAN, 0.0), 1.0));
        assert!(within(V2::new(3.0, 4.0), 5.0));
        assert!(!within(V2::new(3.0, 4.0), 5.0 - 1e-15));
    }

    #[test]
    fn wrap_matches_the_floor_formula() {
        let two_pi = 2.0 * std::f64::consts::PI;
        let direct = |a: f64| {
            let mut x = a - two_pi * libm::floor(a / two_pi);
            if x > std::f64::consts::PI {
                x -= two_pi;
            }
            x
        };
        let mut r = rng();
        let special = [
            0.0,
            -0.0,
            two_pi,
            -two_pi,
            std::f64::consts::PI,
            1e-300,
            -1e-300,
        ];
        for a in special
            .into_iter()
            .chain((0..100_000).map(|_| 30.0 * r.uniform() - 15.0))
        {
            assert_eq!(wrap(a).to_bits(), direct(a).to_bits(), "{a}");
        }
    }

    #[test]
    fn ou_coefficients_once_give_the_same_steps() {
        let (mut a, mut b) = (rng(), rng());
        let ou = OuStep::new(2.0, 120.0, 1.0);
        let (mut g, mut h) = (0.3, 0.3);
        for _ in 0..1000 {
            g = ou_step_direct(g, 2.0, 120.0, 1.0, &mut a);
            h = ou.step(h, &mut b);
            assert_eq!(g.to_bits(), h.to_bits());
        }
    }

    /// The formula `ou_step` had before the coefficients were cached.
    fn ou_step_direct(g: f64, sigma: f64, tau: f64, delta: f64, rng: &mut Rng) -> f64 {
        let a = libm::exp(-delta / tau);
        g * a + sigma * libm::sqrt(1.0 - a * a) * rng.standard_normal()
    }

    /// The present-range gate only ever removes launches: a target heading at the site from
    /// 35 km has its intercept inside 30 km (a launch without the gate), but with the
    /// preset's gate (k_p 0.95) the target itself must be within 28.5 km now.
    #[test]
    fn present_range_rule_gates_distant_launches() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("domains/military/fidelity/high.yaml");
        let h = crate::config::load_high(&path, None).expect("high preset");
        let mut s = h.sam.clone();
        assert_eq!(s.launch_present_range, Some(0.95));
        s.max_range_m = 30_000.0;
        let rel = V2::new(35_000.0, 0.0);
        let vel = V2::new(-250.0, 0.0);
        assert!(launch_ok(&s, 100.0, 8.0, rel, vel).is_none());
        assert!(launch_ok(&s, 100.0, 8.0, V2::new(29_000.0, 0.0), vel).is_none());
        assert!(launch_ok(&s, 100.0, 8.0, V2::new(28_000.0, 0.0), vel).is_some());
        s.launch_present_range = None;
        assert!(launch_ok(&s, 100.0, 8.0, rel, vel).is_some());
    }
}
