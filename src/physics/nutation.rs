//! The heavy symmetric top away from the vertical, in Euler angles: precession and nutation.
//!
//! With the tip fixed, `L = ½ I1 (θ̇² + φ̇² sin²θ) + ½ I3 (ψ̇ + φ̇ cos θ)² − m g ℓ cos θ`.
//! The spin `ω3 = ψ̇ + φ̇ cos θ` and `p_φ = I1 φ̇ sin²θ + I3 ω3 cos θ` are conserved, so with
//! `a = I3 ω3/I1`, `b = p_φ/I1` and `k = m g ℓ/I1`
//!
//! ```text
//! φ̇ = (b − a cos θ)/sin²θ,    θ̈ = φ̇² sin θ cos θ − a φ̇ sin θ + k sin θ,
//! ```
//!
//! and `½ (θ̇² + φ̇² sin²θ) + k cos θ` is conserved. θ oscillates between two turning
//! circles (nutation) while φ advances (precession). The core integrates (θ, θ̇, φ); the
//! turning points, roots of a cubic in cos θ, appear only in the tests.

use super::CoreError;
use super::ode::{Tolerances, dopri5};

/// A heavy symmetric top released at tilt θ0 with θ̇ = 0 and precession rate φ̇0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeavyTop {
    /// `I3 ω3/I1`.
    a: f64,
    /// `p_φ/I1`.
    b: f64,
    /// `m g ℓ/I1`.
    k: f64,
    theta0: f64,
}

/// One recorded instant of the motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopSample {
    pub t: f64,
    pub theta: f64,
    pub dtheta: f64,
    pub phi: f64,
}

/// Closest approach to the vertical (in sin θ) the Euler-angle equations are followed to.
const MIN_SIN: f64 = 1e-6;

impl HeavyTop {
    pub fn new(i1: f64, i3: f64, mgl: f64, omega3: f64, theta0: f64, dphi0: f64) -> Result<Self, CoreError> {
        if [i1, i3, mgl, omega3, theta0, dphi0].iter().any(|x| !x.is_finite()) || i1 <= 0.0 || i3 <= 0.0 || mgl < 0.0 {
            return Err(CoreError::Domain(
                "the top needs finite I1 > 0, I3 > 0, m g l ≥ 0, spin, tilt and precession rate".into(),
            ));
        }
        if !(theta0 > 0.0 && theta0 < std::f64::consts::PI) {
            return Err(CoreError::Domain(format!("the tilt θ0 = {theta0} must lie strictly between 0 and π")));
        }
        if theta0.sin() < MIN_SIN {
            return Err(CoreError::Domain(format!(
                "tilt {theta0} is on the vertical, where the Euler angles φ and ψ are not separate"
            )));
        }
        let a = i3 * omega3 / i1;
        let b = dphi0 * theta0.sin().powi(2) + a * theta0.cos();
        Ok(Self { a, b, k: mgl / i1, theta0 })
    }

    /// φ̇ at tilt θ.
    pub fn phi_rate(&self, theta: f64) -> f64 {
        (self.b - self.a * theta.cos()) / theta.sin().powi(2)
    }

    /// The conserved energy per I1, `½ (θ̇² + φ̇² sin²θ) + k cos θ` (the spin's constant part left out).
    pub fn energy(&self, theta: f64, dtheta: f64) -> f64 {
        let dphi = self.phi_rate(theta);
        0.5 * (dtheta * dtheta + (dphi * theta.sin()).powi(2)) + self.k * theta.cos()
    }

    /// The motion over `[0, duration]`, at least `points` samples, to relative accuracy 1e-11.
    pub fn integrate(&self, duration: f64, points: usize) -> Result<Vec<TopSample>, CoreError> {
        if !(duration.is_finite() && duration > 0.0) || points == 0 {
            return Err(CoreError::Domain("the duration must be positive and finite".into()));
        }
        let tol = Tolerances { rtol: 1e-11, atol: 1e-13, max_step: duration / points as f64, max_steps: 5_000_000 };
        let rhs = |_: f64, y: &[f64; 3]| {
            let (th, dth) = (y[0], y[1]);
            let (s, c) = th.sin_cos();
            let dphi = self.phi_rate(th);
            [dth, dphi * dphi * s * c - self.a * dphi * s + self.k * s, dphi]
        };
        let sol = dopri5(rhs, 0.0, [self.theta0, 0.0, 0.0], duration, tol)?;
        let out: Vec<TopSample> =
            sol.t.iter().zip(&sol.y).map(|(&t, y)| TopSample { t, theta: y[0], dtheta: y[1], phi: y[2] }).collect();
        if out.iter().any(|s| !s.theta.is_finite() || s.theta.sin() < MIN_SIN) {
            return Err(CoreError::Domain(
                "the axis passes through the vertical, where the Euler angles are singular".into(),
            ));
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    /// cos θ at the far turning point of a top released at rest (θ̇ = φ̇ = 0) at cos θ0 = u0:
    /// the root in [−1, u0] of a²(u0 − u) = 2k(1 − u²).
    fn far_turning_cos(a: f64, k: f64, u0: f64) -> f64 {
        let d = (a * a - 4.0 * k * u0).powi(2) + 16.0 * k * k * (1.0 - u0 * u0);
        (a * a - d.sqrt()) / (4.0 * k)
    }

    #[test]
    fn released_at_rest_it_nods_between_its_tilt_and_the_far_root() {
        let mut rng = SplitMix64::new(77);
        for _ in 0..40 {
            let (i1, i3, mgl) = (rng.uniform(0.5, 2.0), rng.uniform(0.2, 1.5), rng.uniform(0.3, 2.0));
            let (w3, th0) = (rng.uniform(3.0, 12.0), rng.uniform(0.3, 1.4));
            let top = HeavyTop::new(i1, i3, mgl, w3, th0, 0.0).unwrap();
            let path = top.integrate(20.0, 20_000).unwrap();
            let e0 = top.energy(th0, 0.0);
            let drift = path.iter().map(|s| (top.energy(s.theta, s.dtheta) - e0).abs()).fold(0.0, f64::max);
            assert!(drift < 1e-9 * e0.abs().max(top.k), "energy drift {drift}");
            let (lo, hi) =
                path.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), s| (l.min(s.theta), h.max(s.theta)));
            let want = far_turning_cos(i3 * w3 / i1, mgl / i1, th0.cos()).acos();
            // Samples every 1e-3 in t: the extremes are found to θ̈ Δt²/8 ≲ 1e-6.
            assert!((lo - th0).abs() < 1e-6, "near turning point {lo} vs {th0}");
            assert!((hi - want).abs() < 1e-6, "far turning point {hi} vs {want}");
            // Released at rest, φ̇ = a (cos θ0 − cos θ)/sin²θ ≥ 0: the cusps point up.
            assert!(path.iter().all(|s| top.phi_rate(s.theta) >= -1e-9));
        }
    }

    #[test]
    fn steady_precession_does_not_nod() {
        // φ̇ solving k = φ̇ (a − φ̇ cos θ) (θ̈ = 0 at θ̇ = 0): the slow root of the quadratic.
        let (i1, i3, mgl, w3, th) = (1.0, 0.6, 0.8, 9.0, 0.7);
        let (a, k, c) = (i3 * w3 / i1, mgl / i1, f64::cos(th));
        let slow = (a - (a * a - 4.0 * k * c).sqrt()) / (2.0 * c);
        let top = HeavyTop::new(i1, i3, mgl, w3, th, slow).unwrap();
        let path = top.integrate(10.0, 2000).unwrap();
        let spread = path.iter().map(|s| (s.theta - th).abs()).fold(0.0, f64::max);
        assert!(spread < 1e-9, "{spread}");
        let last = path.last().unwrap();
        assert!((last.phi - slow * last.t).abs() < 1e-8 * last.phi.abs());
    }

    #[test]
    fn refuses_the_vertical_and_bad_numbers() {
        assert!(HeavyTop::new(1.0, 1.0, 1.0, 1.0, 0.0, 0.0).is_err());
        assert!(HeavyTop::new(-1.0, 1.0, 1.0, 1.0, 0.5, 0.0).is_err());
        assert!(HeavyTop::new(1.0, 1.0, 1.0, f64::NAN, 0.5, 0.0).is_err());
        let top = HeavyTop::new(1.0, 1.0, 1.0, 1.0, 0.5, 0.0).unwrap();
        assert!(top.integrate(0.0, 10).is_err());
    }
}
