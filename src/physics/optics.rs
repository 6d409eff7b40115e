//! Fermat's principle: light between two points takes the path of least travel time.
//!
//! A = (0, h1) lies in a medium of speed v1 above the interface y = 0, B = (d, −h2) in a
//! medium of speed v2 below it. The path is two straight segments meeting the interface at
//! (x, 0), and the travel time `T(x) = √(x² + h1²)/v1 + √((d − x)² + h2²)/v2` is strictly
//! convex, so its minimizer is the unique root of `T′` on [0, d]. The core finds it by a
//! safeguarded Newton iteration on `T′ = 0`, with `T′` and `T″` differentiated from `T` by
//! hand (the tests compare them with dual numbers applied to `T`). Snell's law is never
//! used, so the tests can recover it as a check.
//!
//! Two details keep every digit: the root is sought from the nearer end of [0, d], so
//! neither x nor d − x is a difference of nearly equal numbers; and when both segments are
//! nearly parallel to the interface, `T′` is a difference of two sines close to 1, so it is
//! evaluated through `1 − sin θ = h²/(r (r + x))` instead.
//!
//! Reflection in a mirror y = 0 with both points above it has a path length of the same
//! form (equal speeds, B at height h2), so it shares the minimizer.

use super::CoreError;
use super::roots::newton_bracketed;

/// `T′(s)` and `T″(s)` for `T(s) = wa √(s² + ha²) + wb √((d − s)² + hb²)`, 0 ≤ s ≤ d.
fn slope_and_curvature(s: f64, ha: f64, hb: f64, d: f64, wa: f64, wb: f64) -> (f64, f64) {
    let u = d - s;
    let (ra, rb) = (s.hypot(ha), u.hypot(hb));
    let (sin_a, sin_b) = (s / ra, u / rb);
    let (cos_a, cos_b) = (ha / ra, hb / rb);
    let slope = if sin_a.min(sin_b) > 0.5 {
        let (one_minus_sin_a, one_minus_sin_b) = (cos_a * (ha / (ra + s)), cos_b * (hb / (rb + u)));
        (wa - wb) - wa * one_minus_sin_a + wb * one_minus_sin_b
    } else {
        wa * sin_a - wb * sin_b
    };
    (slope, wa * cos_a * cos_a / ra + wb * cos_b * cos_b / rb)
}

/// The minimizer of `wa √(x² + ha²) + wb √((d − x)² + hb²)` over x ∈ [0, d/2], given that
/// it lies there. Returns (x, d − x).
fn minimize_on_near_half(ha: f64, hb: f64, d: f64, wa: f64, wb: f64) -> Result<(f64, f64), CoreError> {
    let s = newton_bracketed(|s| slope_and_curvature(s, ha, hb, d, wa, wb), 0.0, 0.5 * d)?;
    Ok((s, d - s))
}

/// The minimizer of `√(x² + h1²)/v1 + √((d − x)² + h2²)/v2` as (x, d − x), each to full
/// relative precision.
fn minimize_two_segments(h1: f64, h2: f64, d: f64, v1: f64, v2: f64) -> Result<(f64, f64), CoreError> {
    for (name, value) in [("h1", h1), ("h2", h2), ("v1", v1), ("v2", v2)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(CoreError::Domain(format!("{name} = {value} must be positive and finite")));
        }
    }
    if !(d.is_finite() && d >= 0.0) {
        return Err(CoreError::Domain(format!("the horizontal distance d = {d} must be finite and ≥ 0")));
    }
    if 0.5 * d == 0.0 {
        // d = 0, or the smallest subnormal, which has no midpoint: the crossing is at a foot.
        return Ok((0.0, d));
    }
    // Only the ratio of the speeds matters; weights in (0, 1] cannot overflow.
    let slowest = v1.min(v2);
    let (w1, w2) = (slowest / v1, slowest / v2);
    if slope_and_curvature(0.5 * d, h1, h2, d, w1, w2).0 >= 0.0 {
        minimize_on_near_half(h1, h2, d, w1, w2)
    } else {
        let (u, x) = minimize_on_near_half(h2, h1, d, w2, w1)?;
        Ok((x, u))
    }
}

/// The x of the point where the fastest ray from A = (0, h1) to B = (d, −h2) crosses the
/// interface y = 0 (speeds v1 above, v2 below), by minimizing the travel time.
pub fn fermat_crossing(h1: f64, h2: f64, d: f64, v1: f64, v2: f64) -> Result<f64, CoreError> {
    Ok(minimize_two_segments(h1, h2, d, v1, v2)?.0)
}

/// `sin θ1 / sin θ2` at the crossing of [`fermat_crossing`], angles from the normal.
///
/// For d = 0 the ray goes straight down, both sines vanish and the ratio is 0/0: that is a
/// domain error, not the limit (the limit is the Snell ratio this function is meant to test).
pub fn snell_ratio(h1: f64, h2: f64, d: f64, v1: f64, v2: f64) -> Result<f64, CoreError> {
    let (x, rest) = minimize_two_segments(h1, h2, d, v1, v2)?;
    let sin1 = x / x.hypot(h1);
    let sin2 = rest / rest.hypot(h2);
    if d == 0.0 || sin1 == 0.0 || sin2 == 0.0 {
        return Err(CoreError::Domain(format!(
            "d = {d}: the ray is (numerically) normal to the interface, so sin θ1 / sin θ2 is 0/0"
        )));
    }
    Ok(sin1 / sin2)
}

/// The x of the point on the mirror y = 0 where the shortest path from A = (0, h1) to
/// B = (d, h2), both above the mirror, reflects.
pub fn reflection_point(h1: f64, h2: f64, d: f64) -> Result<f64, CoreError> {
    Ok(minimize_two_segments(h1, h2, d, 1.0, 1.0)?.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    /// Log-uniform in [lo, hi].
    fn log_uniform(r: &mut SplitMix64, lo: f64, hi: f64) -> f64 {
        r.uniform(lo.ln(), hi.ln()).exp()
    }

    fn travel_time(h1: f64, h2: f64, d: f64, v1: f64, v2: f64, x: f64) -> f64 {
        x.hypot(h1) / v1 + (d - x).hypot(h2) / v2
    }

    #[test]
    fn the_fastest_path_obeys_snell() {
        // Heights, distance and speed ratio over six decades. The crossing is found to a few
        // ulps and each sine to ~2 ulps, so the ratio should match v1/v2 to ~1e-15; 1e-13 allows
        // for the conditioning when the crossing lies close to a foot (measured 4.4e-16).
        let mut r = SplitMix64::from_text("optics/snell");
        let mut worst: f64 = 0.0;
        for _ in 0..500 {
            let (h1, h2) = (log_uniform(&mut r, 1e-3, 1e3), log_uniform(&mut r, 1e-3, 1e3));
            let d = log_uniform(&mut r, 1e-3, 1e3);
            let (v1, v2) = (log_uniform(&mut r, 1e-3, 1e3), log_uniform(&mut r, 1e-3, 1e3));
            let ratio = snell_ratio(h1, h2, d, v1, v2).unwrap();
            worst = worst.max((ratio / (v1 / v2) - 1.0).abs());
        }
        println!("snell: max |ratio/(v1/v2) − 1| = {worst:e}");
        assert!(worst < 1e-13, "{worst:e}");
    }

    #[test]
    fn hand_derivatives_match_dual_numbers() {
        // T′ and T″ as coded (both branches of T′) against hyper-dual differentiation of T
        // itself, to 1e-12 relative to the size of the terms (wa + wb for T′, wa/ra + wb/rb for
        // T″): near grazing the dual numbers form T″ as (1 − sin²θ)/r and lose digits there,
        // which is why the core uses the hand-written form.
        use num_dual::{Dual2_64, DualNum, second_derivative};
        let mut r = SplitMix64::from_text("optics/derivatives");
        let mut branches = [0, 0];
        for _ in 0..500 {
            let (ha, hb) = (log_uniform(&mut r, 1e-2, 1e2), log_uniform(&mut r, 1e-2, 1e2));
            let d = log_uniform(&mut r, 1e-2, 1e2);
            let (wa, wb) = (r.uniform(0.1, 1.0), r.uniform(0.1, 1.0));
            let s = r.uniform(0.0, d);
            let t = |x: Dual2_64| (x * x + ha * ha).sqrt() * wa + ((-x + d).powi(2) + hb * hb).sqrt() * wb;
            let (_, t1, t2) = second_derivative(t, s);
            let (slope, curvature) = slope_and_curvature(s, ha, hb, d, wa, wb);
            branches[usize::from(s / s.hypot(ha) > 0.5 && (d - s) / (d - s).hypot(hb) > 0.5)] += 1;
            assert!((slope - t1).abs() <= 1e-12 * (wa + wb), "T′ {slope} vs {t1}");
            let scale = wa / s.hypot(ha) + wb / (d - s).hypot(hb);
            assert!((curvature - t2).abs() <= 1e-12 * scale, "T″ {curvature} vs {t2}");
        }
        assert!(branches.iter().all(|&n| n > 50), "both branches exercised: {branches:?}");
    }

    #[test]
    fn the_crossing_minimizes_the_travel_time() {
        // Independent of the Newton iteration: T at the crossing is no larger than T on a grid
        // of 1000 points of [0, d] and at relative offsets ±1e-6 (T is flat to second order,
        // so compare with a margin of a few ulps of T).
        let mut r = SplitMix64::from_text("optics/minimum");
        for _ in 0..200 {
            let (h1, h2, d) = (r.uniform(0.1, 3.0), r.uniform(0.1, 3.0), r.uniform(0.0, 5.0));
            let (v1, v2) = (r.uniform(0.2, 2.0), r.uniform(0.2, 2.0));
            let x = fermat_crossing(h1, h2, d, v1, v2).unwrap();
            assert!((0.0..=d).contains(&x), "x = {x} outside [0, {d}]");
            let t = travel_time(h1, h2, d, v1, v2, x);
            let margin = 4.0 * f64::EPSILON * t;
            for k in 0..=1000 {
                let xk = d * f64::from(k) / 1000.0;
                assert!(t <= travel_time(h1, h2, d, v1, v2, xk) + margin, "x = {x}, beaten at {xk}");
            }
            for off in [-1e-6, 1e-6] {
                let xo = x + off * d.max(1e-300);
                assert!(t <= travel_time(h1, h2, d, v1, v2, xo) + margin);
            }
        }
    }

    #[test]
    fn swapping_the_endpoints_mirrors_the_crossing() {
        // Exchanging (h1, v1) with (h2, v2) runs the problem from the other end: x → d − x,
        // to the rounding of the subtraction (asserted: 2 ulps of d).
        let mut r = SplitMix64::from_text("optics/swap");
        for _ in 0..300 {
            let (h1, h2, d) = (r.uniform(0.1, 3.0), r.uniform(0.1, 3.0), r.uniform(0.0, 5.0));
            let (v1, v2) = (r.uniform(0.2, 2.0), r.uniform(0.2, 2.0));
            let x = fermat_crossing(h1, h2, d, v1, v2).unwrap();
            let y = fermat_crossing(h2, h1, d, v2, v1).unwrap();
            assert!((x + y - d).abs() <= 2.0 * f64::EPSILON * d, "{x} + {y} ≠ {d}");
        }
    }

    #[test]
    fn reflection_has_equal_angles() {
        // Equal angles: x/h1 = (d − x)/h2, i.e. x = d h1/(h1 + h2). The distance from B's foot,
        // d − x, comes from the mirrored problem (a subtraction here would lose digits when x is
        // close to d). Both are found to a few ulps: measured below 1e-15.
        let mut r = SplitMix64::from_text("optics/reflection");
        let mut worst: f64 = 0.0;
        for _ in 0..500 {
            let (h1, h2) = (log_uniform(&mut r, 1e-3, 1e3), log_uniform(&mut r, 1e-3, 1e3));
            let d = log_uniform(&mut r, 1e-3, 1e3);
            let x = reflection_point(h1, h2, d).unwrap();
            let rest = reflection_point(h2, h1, d).unwrap();
            let (tan_i, tan_r) = (x / h1, rest / h2);
            worst = worst.max((tan_i / tan_r - 1.0).abs());
            worst = worst.max((x / (d * h1 / (h1 + h2)) - 1.0).abs());
        }
        println!("reflection: max relative error {worst:e}");
        assert!(worst < 1e-14, "{worst:e}");
        assert_eq!(reflection_point(1.0, 2.0, 0.0), Ok(0.0));
    }

    #[test]
    fn straight_down_and_bad_input() {
        // d = 0: the crossing is the foot of A; the ratio is 0/0 and reported as such.
        assert_eq!(fermat_crossing(1.0, 2.0, 0.0, 1.0, 0.75), Ok(0.0));
        assert!(matches!(snell_ratio(1.0, 2.0, 0.0, 1.0, 0.75), Err(CoreError::Domain(_))));
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(fermat_crossing(bad, 1.0, 1.0, 1.0, 1.0).is_err());
            assert!(fermat_crossing(1.0, bad, 1.0, 1.0, 1.0).is_err());
            assert!(fermat_crossing(1.0, 1.0, 1.0, bad, 1.0).is_err());
            assert!(fermat_crossing(1.0, 1.0, 1.0, 1.0, bad).is_err());
            assert!(reflection_point(bad, 1.0, 1.0).is_err());
        }
        for bad in [-1e-300, f64::NAN, f64::INFINITY] {
            assert!(fermat_crossing(1.0, 1.0, bad, 1.0, 1.0).is_err());
            assert!(snell_ratio(1.0, 1.0, bad, 1.0, 1.0).is_err());
        }
        let msg = format!("{}", fermat_crossing(1.0, -2.0, 1.0, 1.0, 1.0).unwrap_err());
        assert!(msg.contains("h2 = -2"), "{msg}");
    }

    #[test]
    fn extreme_scales_give_answers_not_panics() {
        // Lengths and speeds near the ends of the double range: still a crossing in [0, d],
        // and where both sines are representable, still Snell to 1e-12.
        let values = [5e-324, 1e-300, 1e-150, 1e-8, 1.0, 1e8, 1e150, 1e300, f64::MAX];
        for &h1 in &values {
            for &d in &values {
                for &v1 in &[1e-300, 1.0, 1e300] {
                    let x = fermat_crossing(h1, 1.0, d, v1, 1.0).unwrap();
                    assert!((0.0..=d).contains(&x), "h1 {h1:e} d {d:e} v1 {v1:e}: x {x:e}");
                    if let Ok(ratio) = snell_ratio(h1, 1.0, d, v1, 1.0)
                        && v1 == 1.0
                        && (1e-150..=1e150).contains(&h1)
                        && (1e-150..=1e150).contains(&d)
                    {
                        assert!((ratio - 1.0).abs() < 1e-12, "h1 {h1:e} d {d:e}: {ratio}");
                    }
                }
            }
        }
    }
}
