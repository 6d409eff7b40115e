//! Adaptive Gauss-Legendre quadrature.
//!
//! The integrals in the core (the time spent along part of a path, the angle a shape cycle
//! sweeps) have smooth integrands that can still be sharply peaked: a car crawling near the
//! top of a loop, a nearly flat triangle. A 16-point Gauss-Legendre panel is exact for
//! polynomials of degree 31 and converges geometrically for analytic integrands. Each panel's
//! error is estimated as the difference between its 16-point value and the sum over its two
//! halves, and the panel with the largest estimate is halved until the estimates add up to
//! the tolerance (a global strategy, as in QUADPACK: a peak gets many small panels without
//! each having to meet a share of the tolerance proportional to its width). The finer value
//! is kept, so for smooth integrands the real error is far below the estimate.

use super::CoreError;

/// Nodes (positive half) and weights of the 16-point rule on [−1, 1] (Abramowitz & Stegun
/// 25.4.30), shared by the fixed composite rule and the adaptive one.
const X: [f64; 8] = [
    0.095_012_509_837_637_44,
    0.281_603_550_779_258_9,
    0.458_016_777_657_227_4,
    0.617_876_244_402_643_7,
    0.755_404_408_355_003,
    0.865_631_202_387_831_7,
    0.944_575_023_073_232_6,
    0.989_400_934_991_649_9,
];
const W: [f64; 8] = [
    0.189_450_610_455_068_5,
    0.182_603_415_044_923_6,
    0.169_156_519_395_002_5,
    0.149_595_988_816_576_7,
    0.124_628_971_255_533_9,
    0.095_158_511_682_492_78,
    0.062_253_523_938_647_89,
    0.027_152_459_411_754_1,
];

/// Composite Gauss-Legendre quadrature of `f` on `[a, b]` with `panels` equal panels of 16
/// nodes: for integrands already made smooth (the libration integrals, actions along paths).
pub fn gauss_legendre(f: impl Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
    let h = (b - a) / panels as f64;
    (0..panels).map(|k| rule(&f, a + k as f64 * h, a + (k + 1) as f64 * h).0).sum()
}

/// Panels the interval starts with, and the most it may be cut into.
const INITIAL_PANELS: usize = 8;
const MAX_PANELS: usize = 20_000;

/// The 16-point rule on `[lo, hi]`: `(∫ f, ∫ |f|)`.
fn rule(f: &impl Fn(f64) -> f64, lo: f64, hi: f64) -> (f64, f64) {
    let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    let (mut sum, mut abs) = (0.0, 0.0);
    for (x, w) in X.iter().zip(&W) {
        let (a, b) = (f(mid - half * x), f(mid + half * x));
        sum += w * (a + b);
        abs += w * (a.abs() + b.abs());
    }
    (half * sum, half.abs() * abs)
}

/// A panel with the 16-point values on its two halves and its error estimate.
#[derive(Debug, Clone, Copy)]
struct Panel {
    lo: f64,
    hi: f64,
    left: f64,
    right: f64,
    error: f64,
}

impl Panel {
    /// Evaluates the halves of `[lo, hi]`, whose own 16-point value is `coarse`.
    fn new(f: &impl Fn(f64) -> f64, lo: f64, hi: f64, coarse: f64) -> (Self, f64) {
        let mid = 0.5 * (lo + hi);
        let ((left, left_abs), (right, right_abs)) = (rule(f, lo, mid), rule(f, mid, hi));
        (Self { lo, hi, left, right, error: (left + right - coarse).abs() }, left_abs + right_abs)
    }
}

impl PartialEq for Panel {
    fn eq(&self, other: &Self) -> bool {
        self.error.total_cmp(&other.error).is_eq()
    }
}
impl Eq for Panel {}
impl PartialOrd for Panel {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Panel {
    /// By error estimate, so that the heap yields the worst panel first.
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.error.total_cmp(&other.error)
    }
}

/// `∫ₐᵇ f(x) dx` to the relative tolerance `rtol` (relative to `∫ |f|`), for `f` smooth on
/// `[a, b]` (`b < a` gives the negative). Non-finite values of `f` are a domain error.
pub fn integrate(f: impl Fn(f64) -> f64, a: f64, b: f64, rtol: f64) -> Result<f64, CoreError> {
    if !(a.is_finite() && b.is_finite()) {
        return Err(CoreError::Domain(format!("the integration limits {a}, {b} must be finite")));
    }
    if !(rtol.is_finite() && rtol >= f64::EPSILON) {
        return Err(CoreError::Domain(format!("the tolerance {rtol:e} must be at least machine epsilon")));
    }
    if a == b {
        return Ok(0.0);
    }
    let width = (b - a) / INITIAL_PANELS as f64;
    let mut heap = std::collections::BinaryHeap::with_capacity(2 * INITIAL_PANELS);
    let mut scale = 0.0;
    for k in 0..INITIAL_PANELS {
        let lo = a + k as f64 * width;
        let hi = if k + 1 == INITIAL_PANELS { b } else { lo + width };
        let (panel, abs) = Panel::new(&f, lo, hi, rule(&f, lo, hi).0);
        scale += abs;
        heap.push(panel);
    }
    if !scale.is_finite() {
        return Err(CoreError::Domain(format!("the integrand is not finite on [{a}, {b}]")));
    }
    let tolerance = rtol * scale;
    // A running sum of the estimates, recomputed exactly before it is trusted.
    let mut error: f64 = heap.iter().map(|p| p.error).sum();
    loop {
        if error <= tolerance {
            error = heap.iter().map(|p| p.error).sum();
            if error <= tolerance {
                return Ok(heap.iter().map(|p| p.left + p.right).sum());
            }
        }
        let Some(worst) = heap.pop() else {
            return Err(CoreError::NoConvergence(format!("quadrature on [{a}, {b}]: no panels")));
        };
        let mid = 0.5 * (worst.lo + worst.hi);
        if heap.len() + 2 > MAX_PANELS || mid == worst.lo || mid == worst.hi {
            return Err(CoreError::NoConvergence(format!("quadrature on [{a}, {b}] near x = {mid}")));
        }
        let (left, right) = (Panel::new(&f, worst.lo, mid, worst.left).0, Panel::new(&f, mid, worst.hi, worst.right).0);
        if !(left.left + left.right + right.left + right.right).is_finite() {
            return Err(CoreError::Domain(format!("the integrand is not finite near x = {mid}")));
        }
        error += left.error + right.error - worst.error;
        heap.push(left);
        heap.push(right);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_panel_rule_is_exact_to_degree_31() {
        // ∫₀¹ xᵏ dx = 1/(k+1) for k ≤ 31; rounding of the 16-digit table limits it to ~1e-15.
        for k in 0..=31 {
            let (v, _) = rule(&|x: f64| x.powi(k), 0.0, 1.0);
            let exact = 1.0 / f64::from(k + 1);
            assert!((v - exact).abs() < 2e-15 * exact.max(1e-2), "k = {k}: {v} vs {exact}");
        }
    }

    #[test]
    fn adaptive_integration_handles_peaks_and_reversed_limits() {
        // A peaked integrand: ∫₀¹ ε/(x² + ε²) dx = atan(1/ε), with ε = 1e-4.
        let eps = 1e-4;
        let v = integrate(|x| eps / (x * x + eps * eps), 0.0, 1.0, 1e-14).unwrap();
        assert!((v / (1.0 / eps).atan() - 1.0).abs() < 1e-13, "{v}");
        let v = integrate(f64::exp, 1.0, 0.0, 1e-14).unwrap();
        assert!((v + (std::f64::consts::E - 1.0)).abs() < 1e-15, "{v}");
        // An odd integrand: the tolerance is relative to ∫|f|, so zero comes out as ~1e-17.
        assert!(integrate(f64::sin, -1.0, 1.0, 1e-14).unwrap().abs() < 1e-16);
        assert_eq!(integrate(|_| 0.0, 0.0, 1.0, 1e-14), Ok(0.0));
    }

    #[test]
    fn reports_bad_input_and_non_integrable_singularities() {
        assert!(integrate(|x| x, 0.0, f64::INFINITY, 1e-12).is_err());
        assert!(integrate(|x| x, 0.0, 1.0, 0.0).is_err());
        assert!(integrate(|x| 1.0 / x, 0.0, 1.0, 1e-12).is_err());
        // An integrable singularity inside: the global strategy still converges (panels shrink
        // towards it), to ∫ |x|^{-1/2} = 2 + 2√2.
        let v = integrate(|x: f64| x.abs().sqrt().recip(), -1.0, 2.0, 1e-14).unwrap();
        assert!((v - (2.0 + 2.0 * std::f64::consts::SQRT_2)).abs() < 1e-12, "{v}");
    }
}
