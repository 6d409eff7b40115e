//! The time at which a scalar function of an ODE solution crosses zero.
//!
//! [`dopri5`] returns its accepted steps and no dense output, and a low-order interpolant
//! between steps would cap the accuracy of a located event well above the integration's own.
//! So a crossing bracketed by two steps is pinned down by re-integrating from the step before
//! it to each trial time: regula falsi with the Illinois modification, falling back to
//! bisection when the bracket stops shrinking. The located state is then as accurate as the
//! integration itself.

use super::CoreError;
use crate::physics::ode::{State, Tolerances, dopri5};

/// Iterations allowed; bisection alone reaches machine precision in about 60.
const MAX_ITERATIONS: usize = 200;

/// Spans (relative to `max(1, |t0|)`) below which [`state_at`] takes one RK4 step instead of
/// calling [`dopri5`], which starts with a step of 1e-3 of the span and refuses steps below
/// 1e-14 `max(1, |t|)`. The RK4 error, of order span⁵, is then far below rounding.
const SHORT_SPAN: f64 = 1e-8;

/// The state at time `t` of the solution through `(t0, y0)`.
pub fn state_at<const N: usize>(
    f: &impl Fn(f64, &State<N>) -> State<N>,
    (t0, y0): (f64, State<N>),
    t: f64,
    tol: Tolerances,
) -> Result<State<N>, CoreError> {
    let h = t - t0;
    if h.abs() < SHORT_SPAN * t0.abs().max(1.0) {
        let shifted = |y: &State<N>, k: &State<N>, c: f64| -> State<N> { std::array::from_fn(|i| y[i] + c * k[i]) };
        let k1 = f(t0, &y0);
        let k2 = f(t0 + 0.5 * h, &shifted(&y0, &k1, 0.5 * h));
        let k3 = f(t0 + 0.5 * h, &shifted(&y0, &k2, 0.5 * h));
        let k4 = f(t, &shifted(&y0, &k3, h));
        return Ok(std::array::from_fn(|i| y0[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])));
    }
    let sol = dopri5(f, t0, y0, t, tol)?;
    sol.y.last().copied().ok_or_else(|| CoreError::NoConvergence("the integration recorded no state".into()))
}

/// Whether `a` and `b` are non-zero and of opposite signs (without forming `a b`, which can
/// underflow).
fn opposite(a: f64, b: f64) -> bool {
    (a < 0.0 && b > 0.0) || (a > 0.0 && b < 0.0)
}

/// The time `t` in `[t0, t1]` where `g(y(t)) = 0`, and the state there, for the solution of
/// `y′ = f(t, y)` through `(t0, y0)`. `g` must have opposite signs (or a zero) at the two ends.
/// Stops when the bracket is a few ulp of `max(|t|, |t1 − t0|)` wide.
pub fn locate_crossing<const N: usize>(
    f: &impl Fn(f64, &State<N>) -> State<N>,
    g: &impl Fn(&State<N>) -> f64,
    start: (f64, State<N>),
    t1: f64,
    tol: Tolerances,
) -> Result<(f64, State<N>), CoreError> {
    let (t0, y0) = start;
    let (mut a, mut b) = (t0, t1);
    let mut yb = state_at(f, start, t1, tol)?;
    let (mut ga, mut gb) = (g(&y0), g(&yb));
    if !(ga.is_finite() && gb.is_finite()) || !(ga == 0.0 || gb == 0.0 || opposite(ga, gb)) {
        return Err(CoreError::Domain(format!(
            "g = {ga} at t = {t0} and g = {gb} at t = {t1} do not bracket a crossing"
        )));
    }
    if ga == 0.0 {
        return Ok(start);
    }
    let resolution = 4.0 * f64::EPSILON * (t1 - t0).abs();
    // Bracket widths one and two iterations ago.
    let mut widths = [f64::INFINITY; 2];
    for _ in 0..MAX_ITERATIONS {
        // b is the latest trial and the best estimate (a's g may have been halved).
        let width = (b - a).abs();
        if gb == 0.0 || width <= resolution.max(4.0 * f64::EPSILON * b.abs()) {
            return Ok((b, yb));
        }
        // Illinois step, unless the last two steps have not halved the bracket: then bisect.
        let secant = b - gb * (b - a) / (gb - ga);
        let inside = (secant - a) * (secant - b) < 0.0;
        let c = if inside && width <= 0.5 * widths[1] { secant } else { 0.5 * (a + b) };
        widths = [width, widths[0]];
        let yc = state_at(f, start, c, tol)?;
        let gc = g(&yc);
        if !gc.is_finite() {
            return Err(CoreError::Domain(format!("g is not finite at t = {c}")));
        }
        if opposite(gc, gb) {
            (a, ga) = (b, gb);
        } else {
            ga *= 0.5;
        }
        (b, yb, gb) = (c, yc, gc);
    }
    Err(CoreError::NoConvergence(format!("locating the crossing between t = {t0} and t = {t1}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_zeros_of_the_harmonic_oscillator() {
        // x = cos t crosses zero at π/2: to within the integration tolerance (1e-10 relative,
        // giving about 1e-11 absolute in x and so in t since |ẋ| = 1 there).
        let f = |_: f64, y: &State<2>| [y[1], -y[0]];
        let g = |y: &State<2>| y[0];
        let (t, y) = locate_crossing(&f, &g, (1.0, [1f64.cos(), -1f64.sin()]), 2.0, Tolerances::default()).unwrap();
        println!("crossing error {:e}", (t - std::f64::consts::FRAC_PI_2).abs());
        assert!((t - std::f64::consts::FRAC_PI_2).abs() < 1e-10, "{t}");
        assert!(y[0].abs() < 1e-10 && (y[1] + 1.0).abs() < 1e-10, "{y:?}");
    }

    #[test]
    fn short_spans_are_bridged_by_one_step() {
        // y′ = y: e^h to rounding for spans far below dopri5's smallest step.
        let f = |_: f64, y: &State<1>| [y[0]];
        for h in [0.0, 1e-20, 1e-12, -1e-9, 2e-8, 1e-3] {
            let y = state_at(&f, (0.0, [1.0]), h, Tolerances::default()).unwrap();
            assert!((y[0] - h.exp()).abs() < 1e-15, "{h}: {}", y[0]);
        }
    }

    #[test]
    fn an_unbracketed_interval_is_an_error() {
        let f = |_: f64, y: &State<1>| [-y[0]];
        let g = |y: &State<1>| y[0];
        assert!(locate_crossing(&f, &g, (0.0, [1.0]), 1.0, Tolerances::default()).is_err());
        // A crossing next to t0 = 0 ends at the resolution of the interval, not of 0.
        let f1 = |_: f64, _: &State<1>| [1.0];
        let (t, _) = locate_crossing(&f1, &g, (0.0, [-1e-300]), 1.0, Tolerances::default()).unwrap();
        assert!(t < 1e-15, "{t}");
        // A zero at the start is returned as is.
        let (t, _) = locate_crossing(&f, &|y: &State<1>| y[0] - 1.0, (0.0, [1.0]), 1.0, Tolerances::default()).unwrap();
        assert_eq!(t, 0.0);
    }
}
