//! The cart-pole system: its state, its physical constants, the equations of motion and
//! the two integrators of the presets (gymnasium's explicit Euler step for medium, RK4 for
//! high).
//!
//! The equations are those of a pole hinged on a cart on a straight track (Barto, Sutton
//! and Anderson 1983, with the sign of the cart-acceleration term as corrected by Florian
//! 2007, which gymnasium's CartPole-v1 implements), with viscous cart friction added as a
//! horizontal force `−friction·ẋ` on the cart (0 in medium, so medium is CartPole-v1):
//!
//! ```text
//! temp = (F − friction·ẋ + m_p·l·θ̇²·sin θ) / (m_c + m_p)
//! θ̈    = (g·sin θ − cos θ·temp) / (l·(4/3 − m_p·cos²θ / (m_c + m_p)))
//! ẍ    = temp − m_p·l·θ̈·cos θ / (m_c + m_p)
//! ```
//!
//! `l` is half the pole's length (gymnasium's `length`). θ = 0 is upright, positive
//! clockwise; F > 0 pushes the cart towards +x.
//!
//! Invariants: every operation is written in the order of tests/cartpole_env.py and uses
//! [`numeric`](super::numeric) for sin and cos, so the Python twin is bit-identical; no
//! `mul_add`; the integrators are pure functions of (constants, state, force).

use super::numeric::sin_cos;

/// The state (x, ẋ, θ, θ̇) in m, m/s, rad, rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    /// Cart position (m), 0 at the track's centre.
    pub x: f64,
    /// Cart velocity (m/s).
    pub x_dot: f64,
    /// Pole angle from upright (rad).
    pub theta: f64,
    /// Pole angular velocity (rad/s).
    pub theta_dot: f64,
}

impl State {
    /// (x, ẋ, θ, θ̇) as an array, the order of observations and of the protocol.
    pub fn to_array(self) -> [f64; 4] {
        [self.x, self.x_dot, self.theta, self.theta_dot]
    }

    /// The state of an array in (x, ẋ, θ, θ̇) order.
    pub fn from_array(a: [f64; 4]) -> Self {
        State {
            x: a[0],
            x_dot: a[1],
            theta: a[2],
            theta_dot: a[3],
        }
    }

    /// `self + h·d`, component by component.
    fn plus(self, h: f64, d: Derivative) -> State {
        State {
            x: self.x + h * d.x_dot,
            x_dot: self.x_dot + h * d.x_ddot,
            theta: self.theta + h * d.theta_dot,
            theta_dot: self.theta_dot + h * d.theta_ddot,
        }
    }
}

/// The physical constants a novelty may change (SI units); the names are gymnasium's
/// attribute names and the MMO variables of domains/cartpole/mmo.yaml.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Physics {
    /// g (m/s²).
    pub gravity: f64,
    /// m_c (kg).
    pub masscart: f64,
    /// m_p (kg).
    pub masspole: f64,
    /// l, half the pole's length (m).
    pub length: f64,
    /// |F| of a push (N).
    pub force_mag: f64,
    /// Viscous cart friction (N·s/m).
    pub friction: f64,
}

impl Physics {
    /// CartPole-v1's constants, no friction.
    pub const GYMNASIUM: Physics = Physics {
        gravity: 9.8,
        masscart: 1.0,
        masspole: 0.1,
        length: 0.5,
        force_mag: 10.0,
        friction: 0.0,
    };
}

/// d/dt of the state.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Derivative {
    x_dot: f64,
    x_ddot: f64,
    theta_dot: f64,
    theta_ddot: f64,
}

/// (ẍ, θ̈) under force `force` (N), in gymnasium's order of operations.
pub fn accelerations(p: &Physics, s: &State, force: f64) -> (f64, f64) {
    let (sintheta, costheta) = sin_cos(s.theta);
    let total_mass = p.masspole + p.masscart;
    let polemass_length = p.masspole * p.length;
    let temp = (force - p.friction * s.x_dot
        + polemass_length * (s.theta_dot * s.theta_dot) * sintheta)
        / total_mass;
    let thetaacc = (p.gravity * sintheta - costheta * temp)
        / (p.length * (4.0 / 3.0 - p.masspole * (costheta * costheta) / total_mass));
    let xacc = temp - polemass_length * thetaacc * costheta / total_mass;
    (xacc, thetaacc)
}

fn derivative(p: &Physics, s: &State, force: f64) -> Derivative {
    let (x_ddot, theta_ddot) = accelerations(p, s, force);
    Derivative {
        x_dot: s.x_dot,
        x_ddot,
        theta_dot: s.theta_dot,
        theta_ddot,
    }
}

/// Gymnasium's `euler` step: positions advance with the old velocities, velocities with
/// the accelerations of the old state.
pub fn euler_step(p: &Physics, s: &State, force: f64, tau: f64) -> State {
    s.plus(tau, derivative(p, s, force))
}

/// The classical fourth-order Runge–Kutta step of the same ODE, force held over the step.
pub fn rk4_step(p: &Physics, s: &State, force: f64, tau: f64) -> State {
    let half = tau * 0.5;
    let k1 = derivative(p, s, force);
    let k2 = derivative(p, &s.plus(half, k1), force);
    let k3 = derivative(p, &s.plus(half, k2), force);
    let k4 = derivative(p, &s.plus(tau, k3), force);
    let avg = |a: f64, b: f64, c: f64, d: f64| a + 2.0 * b + 2.0 * c + d;
    let sixth = tau / 6.0;
    s.plus(
        sixth,
        Derivative {
            x_dot: avg(k1.x_dot, k2.x_dot, k3.x_dot, k4.x_dot),
            x_ddot: avg(k1.x_ddot, k2.x_ddot, k3.x_ddot, k4.x_ddot),
            theta_dot: avg(k1.theta_dot, k2.theta_dot, k3.theta_dot, k4.theta_dot),
            theta_ddot: avg(k1.theta_ddot, k2.theta_ddot, k3.theta_ddot, k4.theta_ddot),
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_from_rest_matches_the_hand_computation() {
        // From the upright rest state with F = +10 N (gymnasium constants):
        //   total_mass = 1.1, polemass_length = 0.05, sin 0 = 0, cos 0 = 1
        //   temp = 10/1.1 = 9.0909…
        //   θ̈ = (0 − 9.0909…) / (0.5·(4/3 − 0.1/1.1)) = −9.0909…/0.621212… = −14.634146…
        //   ẍ = 9.0909… − 0.05·(−14.634146…)/1.1 = 9.0909… + 0.665188… = 9.756097…
        // Euler with τ = 0.02: x = 0, ẋ = 0.195122, θ = 0, θ̇ = −0.292683.
        let p = Physics::GYMNASIUM;
        let s1 = euler_step(&p, &State::default(), 10.0, 0.02);
        assert_eq!(s1.x, 0.0);
        assert_eq!(s1.theta, 0.0);
        assert!((s1.x_dot - 0.195_121_95).abs() < 1e-8, "{s1:?}");
        assert!((s1.theta_dot + 0.292_682_93).abs() < 1e-8, "{s1:?}");
        // Second step (F = +10 again): positions move with the old velocities,
        //   x = 0.02·0.195122 = 0.00390244, θ = 0.02·(−0.292683) = −0.00585366,
        // and the accelerations are those of s1 (θ still 0, so the same as before):
        //   ẋ = 0.390244, θ̇ = −0.585366.
        let s2 = euler_step(&p, &s1, 10.0, 0.02);
        assert!((s2.x - 0.003_902_44).abs() < 1e-8, "{s2:?}");
        assert!((s2.theta + 0.005_853_66).abs() < 1e-8, "{s2:?}");
        assert!((s2.x_dot - 0.390_243_9).abs() < 1e-7, "{s2:?}");
        assert!((s2.theta_dot + 0.585_365_9).abs() < 1e-7, "{s2:?}");
    }

    #[test]
    fn a_tilted_pole_falls_its_way_and_gravity_sets_the_rate() {
        // θ = 0.1, no force: θ̈ = g·sin θ·(1 − …) > 0 (the pole falls further), the cart
        // recoils (ẍ < 0). Hand value: temp = 0, θ̈ = 9.8·sin 0.1 / (0.5·(4/3 − 0.1·cos²0.1/1.1))
        //   = 0.978366 / 0.621664 = 1.573785…, ẍ = −0.05·1.573785·0.995004/1.1 = −0.071179.
        let p = Physics::GYMNASIUM;
        let s = State {
            theta: 0.1,
            ..State::default()
        };
        let (xacc, thetaacc) = accelerations(&p, &s, 0.0);
        assert!((thetaacc - 1.573_785).abs() < 1e-5, "{thetaacc}");
        assert!((xacc + 0.071_179).abs() < 1e-5, "{xacc}");
        let heavy = Physics {
            gravity: 2.0 * p.gravity,
            ..p
        };
        assert!((accelerations(&heavy, &s, 0.0).1 - 2.0 * thetaacc).abs() < 1e-12);
    }

    #[test]
    fn friction_slows_the_cart_and_zero_friction_is_gymnasium() {
        let s = State {
            x_dot: 1.0,
            ..State::default()
        };
        let p = Physics::GYMNASIUM;
        let rough = Physics { friction: 0.5, ..p };
        assert!(accelerations(&rough, &s, 0.0).0 < accelerations(&p, &s, 0.0).0);
        assert_eq!(accelerations(&p, &s, 0.0), (0.0, 0.0));
    }

    #[test]
    fn rk4_agrees_with_fine_euler_and_differs_from_one_euler_step() {
        let p = Physics::GYMNASIUM;
        let s = State {
            x: 0.01,
            x_dot: -0.2,
            theta: 0.05,
            theta_dot: 0.3,
        };
        let rk = rk4_step(&p, &s, 10.0, 0.02);
        let mut fine = s;
        for _ in 0..2000 {
            fine = euler_step(&p, &fine, 10.0, 0.00001);
        }
        let coarse = euler_step(&p, &s, 10.0, 0.02);
        for (a, b) in rk.to_array().into_iter().zip(fine.to_array()) {
            assert!((a - b).abs() < 1e-5, "{rk:?} vs {fine:?}");
        }
        assert!(
            (coarse.x - rk.x).abs() > 1e-4,
            "one Euler step is first order"
        );
    }
}
