//! Root finding: a safeguarded Newton iteration on a bracket.
//!
//! Newton's method converges quadratically near a simple root but can jump out of the region
//! where the function is defined; bisection always converges, slowly. The hybrid keeps a
//! bracket with a sign change and takes the Newton step only when it lands inside the bracket
//! and at least halves the step before last ("rtsafe", Press et al., Numerical Recipes 9.4);
//! otherwise it bisects. So it converges for any continuous function with a sign change, and
//! quadratically near a simple root.

use super::CoreError;

/// Enough halvings to shrink any finite bracket to adjacent doubles (about 2 100 binades
/// separate the largest double from the smallest subnormal); Newton steps need far fewer.
const MAX_ITERATIONS: usize = 2_200;

/// A root of `f` in the bracket `[a, b]` (either order), where `f(x)` returns the value and
/// the derivative and `f(a)`, `f(b)` differ in sign (or one is zero). Converges to a few ulps.
pub fn newton_bracketed(f: impl Fn(f64) -> (f64, f64), a: f64, b: f64) -> Result<f64, CoreError> {
    if !(a.is_finite() && b.is_finite()) {
        return Err(CoreError::Domain(format!("the bracket [{a}, {b}] must be finite")));
    }
    let (fa, fb) = (f(a).0, f(b).0);
    if fa.is_nan() || fb.is_nan() {
        return Err(CoreError::Domain(format!("the function is undefined at the bracket ends {a}, {b}")));
    }
    if fa == 0.0 {
        return Ok(a);
    }
    if fb == 0.0 {
        return Ok(b);
    }
    if (fa < 0.0) == (fb < 0.0) {
        return Err(CoreError::Domain(format!("no sign change on [{a}, {b}]: f = {fa:e}, {fb:e}")));
    }
    // Invariant: f(neg) < 0 < f(pos); neg may lie on either side of pos.
    let (mut neg, mut pos) = if fa < 0.0 { (a, b) } else { (b, a) };
    let mut x = 0.5 * (a + b);
    let (mut step_before_last, mut last_step) = ((b - a).abs(), (b - a).abs());
    for _ in 0..MAX_ITERATIONS {
        let (fx, dfx) = f(x);
        if fx.is_nan() {
            return Err(CoreError::Domain(format!("the function is undefined at x = {x} inside the bracket")));
        }
        if fx == 0.0 {
            return Ok(x);
        }
        if fx < 0.0 {
            neg = x;
        } else {
            pos = x;
        }
        let newton = x - fx / dfx;
        let inside = (newton - neg) * (newton - pos) < 0.0;
        let fast = (2.0 * fx).abs() <= (step_before_last * dfx).abs();
        let next = if newton.is_finite() && inside && fast { newton } else { 0.5 * (neg + pos) };
        step_before_last = last_step;
        last_step = (next - x).abs();
        let bracket_exhausted = next == neg || next == pos;
        if bracket_exhausted || last_step <= 2.0 * f64::EPSILON * next.abs() {
            return Ok(next);
        }
        x = next;
    }
    Err(CoreError::NoConvergence(format!("root finding on [{a}, {b}] after {MAX_ITERATIONS} iterations")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_simple_roots_to_the_last_bits() {
        // x² = 2 on [0, 2]: Newton from the midpoint, quadratic convergence.
        let r = newton_bracketed(|x| (x * x - 2.0, 2.0 * x), 0.0, 2.0).unwrap();
        assert!((r - std::f64::consts::SQRT_2).abs() <= 2.0 * f64::EPSILON, "{r}");
        // Reversed bracket and a decreasing function.
        let r = newton_bracketed(|x: f64| (x.cos() - x, -x.sin() - 1.0), 1.0, 0.0).unwrap();
        assert!((r.cos() - r).abs() < 4.0 * f64::EPSILON, "{r}");
    }

    #[test]
    fn survives_bad_derivatives_and_reports_bad_brackets() {
        // A wrong (zero or NaN) derivative forces bisection, which still converges.
        let r = newton_bracketed(|x| (x.powi(3) - 0.5, 0.0), 0.0, 1.0).unwrap();
        assert!((r - 0.5f64.cbrt()).abs() < 4.0 * f64::EPSILON, "{r}");
        let r = newton_bracketed(|x| (x - 0.3, f64::NAN), 0.0, 1.0).unwrap();
        assert!((r - 0.3).abs() < 4.0 * f64::EPSILON, "{r}");
        // A root very close to zero (relative convergence there too).
        let r = newton_bracketed(|x| (x - 1e-200, 1.0), 0.0, 1.0).unwrap();
        assert!((r / 1e-200 - 1.0).abs() < 4.0 * f64::EPSILON, "{r:e}");
        assert!(newton_bracketed(|x| (x * x + 1.0, 2.0 * x), -1.0, 1.0).is_err());
        assert!(newton_bracketed(|x| (x, 1.0), f64::NAN, 1.0).is_err());
        assert!(newton_bracketed(|x: f64| (x.ln(), 1.0 / x), -1.0, 2.0).is_err());
        assert_eq!(newton_bracketed(|x| (x, 1.0), 0.0, 1.0), Ok(0.0));
    }
}
