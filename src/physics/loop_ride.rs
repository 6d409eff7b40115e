//! A car released from rest at the top of a vertical circular loop of radius R (riding on
//! the inside, no friction): the acceleration the rider feels, and how long it stays high.
//!
//! θ is the angle from the top, so the car is at `(R sin θ, R cos θ)` from the centre. The
//! rider feels the normal force per unit mass N/m, not gravity. Two principles give it, and
//! the code follows them rather than a final formula: energy conservation from rest at the
//! top gives the speed at each angle, `½v² = g (R − y)`; the radial equation of motion,
//! `N/m + (gravity's component towards the centre) = v²/R`, then gives N/m.
//!
//! The track is taken to hold the car on both sides (roller-coaster wheels): near the top
//! N/m is negative (−g at the very top), which a one-sided track could not supply.

use super::CoreError;
use super::quadrature::integrate;
use super::roots::newton_bracketed;
use num_dual::{DualNum, first_derivative};
use std::f64::consts::PI;

/// The radius and gravity, checked; v² reaches 4gR, which must be a normal double too.
fn check(r: f64, g: f64) -> Result<(), CoreError> {
    for (name, value) in [("the loop radius R", r), ("gravity g", g)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(CoreError::Domain(format!("{name} = {value} must be positive and finite")));
        }
    }
    if !(4.0 * r * g).is_normal() {
        return Err(CoreError::Domain(format!(
            "R = {r:e}, g = {g:e}: the squared speed 4gR is outside the double range"
        )));
    }
    Ok(())
}

/// The squared speed at angle θ: energy conservation from rest at the top, `½v² = g × drop`,
/// with the drop below the top `R − R cos θ` written as `2R sin²(θ/2)` (no cancellation
/// near the top).
fn speed_squared<D: DualNum<Primitive = f64> + Copy>(r: f64, g: f64, theta: D) -> D {
    let drop = (theta * 0.5).sin().powi(2) * (2.0 * r);
    drop * (2.0 * g)
}

/// N/m at angle θ from the radial equation of motion.
fn normal_per_mass<D: DualNum<Primitive = f64> + Copy>(r: f64, g: f64, theta: D) -> D {
    let (sin, cos) = theta.sin_cos();
    // Unit vector from the car towards the centre, and gravity's component along it.
    let inward = [-sin, -cos];
    let gravity = [0.0, -g];
    let gravity_inward = inward[0] * gravity[0] + inward[1] * gravity[1];
    speed_squared(r, g, theta) / r - gravity_inward
}

/// The felt acceleration N/m at angle θ from the top, in the units of g (positive presses
/// the rider into the seat).
pub fn felt_acceleration(r: f64, g: f64, theta: f64) -> Result<f64, CoreError> {
    check(r, g)?;
    if !theta.is_finite() {
        return Err(CoreError::Domain(format!("the angle θ = {theta} must be finite")));
    }
    Ok(normal_per_mass(r, g, theta))
}

/// The time the car spends where N/m ≥ `threshold_g`·g.
///
/// N/m rises monotonically from the top (θ = 0) to the bottom (θ = π) and falls back, so that
/// region is one sector around the bottom. Its ends are the roots of N/m − threshold·g on the
/// way down, θ ∈ [0, π], and on the way back up, taken as θ − 2π ∈ [−π, 0] (the same points
/// of the loop, with angles near the top small and exactly representable). The time is
/// `∫ dθ/θ̇` over the sector by adaptive Gauss-Legendre, θ̇ = v/R from energy conservation.
///
/// A threshold above N/m at the bottom gives an empty sector and `Ok(0.0)`; one at or below
/// N/m at the top is a domain error: the car starts there at rest and would never leave.
pub fn high_g_time(r: f64, g: f64, threshold_g: f64) -> Result<f64, CoreError> {
    check(r, g)?;
    if !threshold_g.is_finite() {
        return Err(CoreError::Domain(format!("the threshold {threshold_g} g must be finite")));
    }
    let level = threshold_g * g;
    let excess = |theta: f64| {
        let (n, dn) = first_derivative(|t| normal_per_mass(r, g, t), theta);
        (n - level, dn)
    };
    let (at_top, at_bottom) = (excess(0.0).0, excess(PI).0);
    if at_top >= 0.0 {
        return Err(CoreError::Domain(format!(
            "threshold {threshold_g} g is not above the felt acceleration at the top ({} g), where the car \
             starts at rest: it would stay above the threshold forever",
            (at_top + level) / g
        )));
    }
    if at_bottom <= 0.0 {
        return Ok(0.0);
    }
    let enter = newton_bracketed(excess, 0.0, PI)?;
    let leave = newton_bracketed(excess, -PI, 0.0)?;
    let dt_dtheta = |theta: f64| r / speed_squared(r, g, theta).sqrt();
    let time = integrate(dt_dtheta, enter, PI, 1e-14)? + integrate(dt_dtheta, -PI, leave, 1e-14)?;
    if time.is_finite() {
        Ok(time)
    } else {
        Err(CoreError::Domain(format!("the time in the sector is not finite for R = {r}, g = {g}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::ode::{State, Tolerances, dopri5};
    use crate::rng::SplitMix64;

    /// The closed form (curriculum errata, Exercise 3.1, for any threshold k in (−1, 5)):
    /// N/m ≥ k g for cos θ ≤ (2 − k)/3, and the sector takes 2 ln cot(θ0/4) √(R/g). θ0 is
    /// taken from 1 − cos θ0 = 2 sin²(θ0/2) = (1 + k)/3, accurate also for k near −1.
    fn closed_form_time(r: f64, g: f64, k: f64) -> f64 {
        let theta0 = 2.0 * ((1.0 + k) / 6.0).sqrt().asin();
        2.0 * (1.0 / (0.25 * theta0).tan()).ln() * (r / g).sqrt()
    }

    #[test]
    fn felt_acceleration_is_g_times_two_minus_three_cos() {
        // N/m = g (2 − 3 cos θ), independent of R; rounding-limited (measured 1.5e-15 of g).
        let mut rng = SplitMix64::from_text("loop/felt");
        let mut worst: f64 = 0.0;
        for _ in 0..500 {
            let (r, g, theta) = (rng.uniform(0.1, 100.0), rng.uniform(0.5, 30.0), rng.uniform(-7.0, 7.0));
            let n = felt_acceleration(r, g, theta).unwrap();
            worst = worst.max((n - g * (2.0 - 3.0 * theta.cos())).abs() / g);
        }
        println!("felt acceleration: max |N/m − g(2 − 3cos θ)|/g = {worst:e}");
        assert!(worst < 4e-15, "{worst:e}");
        assert_eq!(felt_acceleration(2.0, 9.81, 0.0), Ok(-9.81));
        assert!((felt_acceleration(2.0, 9.81, PI).unwrap() - 5.0 * 9.81).abs() < 1e-13);
    }

    #[test]
    fn three_g_sector_time_matches_the_corrected_closed_form() {
        // 2 ln cot(θ0/4) √(R/g) ≈ 1.3170 √(R/g) with cos θ0 = −1/3 (the notes' "about 2" is
        // wrong). Root and quadrature are rounding-limited: 1e-12 (measured 9e-16).
        let unit = high_g_time(1.0, 1.0, 3.0).unwrap();
        println!("3g sector: t = {unit:.15} √(R/g)");
        assert!((unit - 1.316_957_896_924_816_7).abs() < 1e-14, "{unit}");
        let mut rng = SplitMix64::from_text("loop/3g");
        let mut worst: f64 = 0.0;
        for _ in 0..300 {
            let (r, g) = (rng.uniform(0.5, 50.0), rng.uniform(1.0, 25.0));
            let t = high_g_time(r, g, 3.0).unwrap();
            worst = worst.max((t / closed_form_time(r, g, 3.0) - 1.0).abs());
        }
        println!("3g sector over random R, g: max relative error {worst:e}");
        assert!(worst < 1e-12, "{worst:e}");
    }

    #[test]
    fn other_thresholds_match_the_closed_form() {
        // Thresholds in (−0.99, 4.99): the sector runs from nearly the whole loop down to a
        // sliver at the bottom. 1e-12 allows for the integrand's peak
        // near θ0 → 0 (measured 9e-15).
        let mut rng = SplitMix64::from_text("loop/thresholds");
        let mut worst: f64 = 0.0;
        for _ in 0..300 {
            let (r, g, k) = (rng.uniform(0.5, 50.0), rng.uniform(1.0, 25.0), rng.uniform(-0.99, 4.99));
            let t = high_g_time(r, g, k).unwrap();
            worst = worst.max((t / closed_form_time(r, g, k) - 1.0).abs());
        }
        println!("thresholds in (−0.99, 4.99): max relative error {worst:e}");
        assert!(worst < 1e-12, "{worst:e}");
        // Longer above a lower threshold.
        let times: Vec<f64> = [-0.5, 0.0, 1.0, 3.0, 4.5].iter().map(|&k| high_g_time(3.0, 9.81, k).unwrap()).collect();
        assert!(times.windows(2).all(|w| w[0] > w[1]), "{times:?}");
    }

    /// The time at which θ(t), integrated from (t0, y0), reaches `target` (θ increasing):
    /// Newton on the span τ with θ̇ as the derivative, each θ(t0 + τ) from dopri5.
    fn crossing_time(t0: f64, y0: State<2>, target: f64, tol: Tolerances, g_over_r: f64) -> f64 {
        let rhs = |_: f64, y: &State<2>| [y[1], g_over_r * y[0].sin()];
        let mut tau = (target - y0[0]) / y0[1];
        for _ in 0..20 {
            let y = *dopri5(rhs, t0, y0, t0 + tau, tol).unwrap().y.last().unwrap();
            let step = (y[0] - target) / y[1];
            tau -= step;
            if step.abs() < 1e-15 * tau.abs() {
                break;
            }
        }
        t0 + tau
    }

    #[test]
    fn integrating_the_equation_of_motion_gives_the_same_time() {
        // θ̈ = (g/R) sin θ from rest at θ = 1e-7 (the infinitesimal push; starting at rest there
        // instead of on the exact top-start orbit changes the energy by a relative 1e-14, the
        // sector time by less). dopri5 at rtol 1e-12 times the sector's ends; agreement with
        // the quadrature is limited by the integrator: 1e-9 (measured 1.6e-13).
        let tol = Tolerances { rtol: 1e-12, atol: 1e-22, ..Tolerances::default() };
        let theta0 = (-1.0f64 / 3.0).acos();
        for (r, g) in [(1.0, 1.0), (20.0, 9.81), (0.3, 1.62)] {
            let rhs = |_: f64, y: &State<2>| [y[1], g / r * y[0].sin()];
            let sol = dopri5(rhs, 0.0, [1e-7, 0.0], 60.0 * (r / g).sqrt(), tol).unwrap();
            let first_past = |angle: f64| sol.y.iter().position(|y| y[0] >= angle).unwrap();
            let (i, j) = (first_past(theta0) - 1, first_past(2.0 * PI - theta0) - 1);
            let enter = crossing_time(sol.t[i], sol.y[i], theta0, tol, g / r);
            let leave = crossing_time(sol.t[j], sol.y[j], 2.0 * PI - theta0, tol, g / r);
            let quadrature = high_g_time(r, g, 3.0).unwrap();
            let rel = ((leave - enter) / quadrature - 1.0).abs();
            println!("R = {r}, g = {g}: integrated {:.12}, quadrature {quadrature:.12}, rel {rel:e}", leave - enter);
            assert!(rel < 1e-9, "{rel:e}");
        }
    }

    #[test]
    fn empty_sectors_and_bad_input() {
        // Above 5 g (the bottom) the sector is empty: Ok(0). At or below −1 g (the top, where
        // the car starts at rest) the time is infinite: Err.
        assert_eq!(high_g_time(2.0, 9.81, 5.5), Ok(0.0));
        assert_eq!(high_g_time(2.0, 9.81, 1e300), Ok(0.0));
        assert!(high_g_time(2.0, 9.81, 4.999_999).unwrap() > 0.0);
        assert!(matches!(high_g_time(2.0, 9.81, -1.0), Err(CoreError::Domain(_))));
        assert!(matches!(high_g_time(2.0, 9.81, -3.0), Err(CoreError::Domain(_))));
        // Just above −1 g the sector is nearly the whole loop: long, but finite. Accuracy
        // degrades like ε/(1 + k): N/m − k g near the top is a difference of nearly equal
        // numbers of size g, which moves θ0 by ~ε/(1 + k) relative (measured 2e-12 at
        // k = −1 + 1e-6, 3e-7 at k = −1 + 1e-12).
        let t = high_g_time(1.0, 1.0, -0.999_999).unwrap();
        let rel = (t / closed_form_time(1.0, 1.0, -0.999_999) - 1.0).abs();
        println!("threshold −0.999999: t = {t}, relative error {rel:e}");
        assert!(rel < 1e-9, "{rel:e}");
        let k = -1.0 + 1e-12;
        let t_extreme = high_g_time(1.0, 1.0, k).unwrap();
        let rel = (t_extreme / closed_form_time(1.0, 1.0, k) - 1.0).abs();
        println!("threshold −1 + 1e-12: t = {t_extreme}, relative error {rel:e}");
        assert!(t_extreme > t && rel < 1e-5, "{t_extreme}");
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(high_g_time(bad, 9.81, 3.0).is_err());
            assert!(high_g_time(1.0, bad, 3.0).is_err());
            assert!(felt_acceleration(bad, 9.81, 1.0).is_err());
        }
        assert!(high_g_time(1.0, 9.81, f64::NAN).is_err());
        // Extreme but representable scales keep t ∝ √(R/g); 4gR out of range is an error.
        let t = high_g_time(1e150, 1e-150, 3.0).unwrap();
        assert!((t / (1.316_957_896_924_816_7 * 1e150) - 1.0).abs() < 1e-14, "{t:e}");
        assert!(high_g_time(1e300, 1e300, 3.0).is_err() && high_g_time(1e-200, 1e-200, 3.0).is_err());
        assert!(felt_acceleration(1.0, 9.81, f64::INFINITY).is_err());
        let msg = format!("{}", high_g_time(-2.0, 9.81, 3.0).unwrap_err());
        assert!(msg.contains("R = -2"), "{msg}");
    }
}
