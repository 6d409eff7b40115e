//! Stability of linear ODEs with periodic coefficients by Floquet multipliers, and the
//! Kapitza pendulum (notes, 2.15) linearized about its inverted and hanging positions.
//!
//! For `x′ = A(t) x` with `A(t + T) = A(t)`, the monodromy matrix M = X(T), where `X′ = A X`
//! and X(0) = I, maps a state to the state one period later; its eigenvalues are the Floquet
//! multipliers. For the area-preserving systems here (tr A = 0, so det M = 1 by Liouville)
//! the multipliers are `λ = tr M/2 ± √((tr M/2)² − 1)`: a conjugate pair on the unit circle
//! when |tr M| < 2 (bounded motion, stable) and a real pair λ, 1/λ when |tr M| > 2 (one
//! solution grows as |λ|ⁿ over n periods, unstable).
//!
//! Kapitza pendulum. The pivot moves as `y_p = a cos ωt` (the notes write `−a cos ωt`, which is
//! the same drive shifted by half a period and has the same multipliers). With θ measured from
//! the downward vertical the bob is at `(ℓ sin θ, a cos ωt − ℓ cos θ)`, and
//! `L = ½m(ℓ²θ̇² − 2aωℓ sin ωt sin θ θ̇ + a²ω² sin² ωt) − mg(a cos ωt − ℓ cos θ)`.
//! Dropping total time derivatives (`2aωℓ sin ωt sin θ θ̇ = −d/dt(2aωℓ sin ωt cos θ) +
//! 2aω²ℓ cos ωt cos θ`, and functions of t alone) leaves
//! `L = ½mℓ²θ̇² + mℓ(g − aω² cos ωt) cos θ`: a pendulum in the effective gravity
//! `g + ÿ_p = g − aω² cos ωt` of the pivot's accelerating frame. Hence
//! `θ̈ = −((g − aω² cos ωt)/ℓ) sin θ`. In the dimensionless time τ = ωt, with
//! `ratio2 = (ω_g/ω)²` and `ω_g² = g/ℓ`, linearizing about
//! - the inverted position θ = π + φ: `φ″ = (ratio2 − (a/ℓ) cos τ) φ`;
//! - the hanging position θ = φ: `φ″ = −(ratio2 − (a/ℓ) cos τ) φ`.
//!
//! Both are Mathieu equations `y″ + (α − 2q cos 2z) y = 0` with z = τ/2, α = ∓4 ratio2 and
//! |q| = 2a/ℓ; the period in τ is 2π. Averaging over the fast drive gives the criterion
//! `(a/ℓ)² > 2 ratio2` for the inverted position; the Floquet multipliers decide exactly.

use super::CoreError;
use super::ode::{State, Tolerances, dopri5};
use nalgebra::Complex;
use std::f64::consts::PI;

/// A 2×2 matrix, row-major.
pub type Mat2 = [[f64; 2]; 2];

/// Floquet multipliers of a period map with det M = 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Floquet {
    /// tr M.
    pub trace: f64,
    /// The eigenvalues of M (a conjugate pair, or two reals with product det M).
    pub multipliers: [Complex<f64>; 2],
    /// |tr M| < 2: both multipliers on the unit circle, every solution bounded.
    pub stable: bool,
}

/// Points with `||tr M| − 2| ≤ MARGIN` are on a stability boundary to within the integration
/// error (measured ≤ 2e-13 on tr M) and are reported as [`CoreError::Domain`] rather than
/// decided: there the multipliers are a double ±1, and whether solutions stay bounded (M = ±I)
/// or grow linearly (a Jordan block) is structurally fragile. An exercise should not sample
/// such a point.
pub const MARGIN: f64 = 1e-9;

/// Integration tolerances; the entries of X are O(1) at the start and grow at most as |λ|.
const TOL: Tolerances = Tolerances { rtol: 1e-13, atol: 1e-15, max_step: f64::INFINITY, max_steps: 1_000_000 };

/// The monodromy matrix of `X′ = A(t) X`, X(0) = I, over one `period`: [`dopri5`] on the four
/// entries of X.
pub fn monodromy(a: impl Fn(f64) -> Mat2, period: f64) -> Result<Mat2, CoreError> {
    if !(period > 0.0 && period.is_finite()) {
        return Err(CoreError::Domain(format!("the period = {period} must be positive and finite")));
    }
    // State (X00, X01, X10, X11); (A X)_ij = Σ_k A_ik X_kj.
    let rhs = |t: f64, x: &State<4>| {
        let m = a(t);
        [
            m[0][0] * x[0] + m[0][1] * x[2],
            m[0][0] * x[1] + m[0][1] * x[3],
            m[1][0] * x[0] + m[1][1] * x[2],
            m[1][0] * x[1] + m[1][1] * x[3],
        ]
    };
    let sol = dopri5(rhs, 0.0, [1.0, 0.0, 0.0, 1.0], period, TOL)?;
    let x = sol.y[sol.y.len() - 1];
    // dopri5's error norm skips NaN (f64::max ignores it), so check the result itself.
    if x.iter().any(|v| !v.is_finite()) {
        return Err(CoreError::Domain(format!("the monodromy matrix {x:?} is not finite: A(t) is not finite")));
    }
    Ok([[x[0], x[1]], [x[2], x[3]]])
}

/// Multipliers and stability of a monodromy matrix with det M = 1 (checked to 1e-8 relative
/// to ‖M‖²); see [`MARGIN`] for points on a stability boundary.
pub fn classify(m: Mat2) -> Result<Floquet, CoreError> {
    if m.iter().flatten().any(|x| !x.is_finite()) {
        return Err(CoreError::Domain(format!("the monodromy matrix {m:?} is not finite")));
    }
    let trace = m[0][0] + m[1][1];
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let scale = m.iter().flatten().fold(1.0f64, |s, x| s.max(x.abs()));
    if (det - 1.0).abs() > 1e-8 * scale * scale {
        return Err(CoreError::Domain(format!("det M = {det} is not 1: the system does not preserve area")));
    }
    if (trace.abs() - 2.0).abs() <= MARGIN {
        return Err(CoreError::Domain(format!(
            "tr M = {trace} is within {MARGIN:e} of ±2: the point lies on a stability boundary"
        )));
    }
    let half = 0.5 * trace;
    let disc = half * half - det;
    let multipliers = if disc < 0.0 {
        let im = (-disc).sqrt();
        [Complex::new(half, im), Complex::new(half, -im)]
    } else {
        // The larger root first, the other from the product (no cancellation).
        let big = half + half.signum() * disc.sqrt();
        [Complex::new(big, 0.0), Complex::new(det / big, 0.0)]
    };
    Ok(Floquet { trace, multipliers, stable: trace.abs() < 2.0 })
}

/// Floquet analysis of the Kapitza pendulum linearized about the inverted position,
/// `φ″ = (ratio2 − (a/ℓ) cos τ) φ` (see the module docs), with `ratio2 = (ω_g/ω)²`.
///
/// Errors: a/ℓ or ratio2 negative or not finite; a point on a stability boundary ([`MARGIN`]).
pub fn kapitza_inverted(a_over_l: f64, ratio2: f64) -> Result<Floquet, CoreError> {
    kapitza(a_over_l, ratio2, 1.0)
}

/// The same about the hanging position, `φ″ = −(ratio2 − (a/ℓ) cos τ) φ`.
pub fn kapitza_hanging(a_over_l: f64, ratio2: f64) -> Result<Floquet, CoreError> {
    kapitza(a_over_l, ratio2, -1.0)
}

/// `φ″ = sign·(ratio2 − (a/ℓ) cos τ) φ` over τ ∈ [0, 2π].
fn kapitza(a_over_l: f64, ratio2: f64, sign: f64) -> Result<Floquet, CoreError> {
    for (name, value) in [("a/ℓ", a_over_l), ("(ω_g/ω)²", ratio2)] {
        if !(value >= 0.0 && value.is_finite()) {
            return Err(CoreError::Domain(format!("{name} = {value} must be finite and non-negative")));
        }
    }
    let a = |tau: f64| [[0.0, 1.0], [sign * (ratio2 - a_over_l * tau.cos()), 0.0]];
    classify(monodromy(a, 2.0 * PI)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;
    use nalgebra::{DMatrix, SymmetricEigen};

    fn det(m: &Mat2) -> f64 {
        m[0][0] * m[1][1] - m[0][1] * m[1][0]
    }

    /// exp(tA) for a constant 2×2 A: e^{tr/2}(c I + s (A − tr/2 I)) with c = cosh δ (cos),
    /// s = sinh δ/δ (sin δ/δ), δ² = (tr/2)² − det, all times t.
    fn expm(a: &Mat2, t: f64) -> Mat2 {
        let half = 0.5 * (a[0][0] + a[1][1]);
        let d2 = (half * half - det(a)) * t * t;
        let (c, s) = if d2 > 1e-12 {
            let d = d2.sqrt();
            (d.cosh(), d.sinh() / d)
        } else if d2 < -1e-12 {
            let d = (-d2).sqrt();
            (d.cos(), d.sin() / d)
        } else {
            (1.0 + d2 / 2.0, 1.0 + d2 / 6.0)
        };
        let g = (half * t).exp();
        let n = [[a[0][0] - half, a[0][1]], [a[1][0], a[1][1] - half]];
        [[g * (c + s * t * n[0][0]), g * s * t * n[0][1]], [g * s * t * n[1][0], g * (c + s * t * n[1][1])]]
    }

    #[test]
    fn liouville_and_the_matrix_exponential() {
        let mut r = SplitMix64::from_text("floquet-liouville");
        let mut worst_det = 0.0f64;
        let mut worst_exp = 0.0f64;
        for _ in 0..100 {
            let c: Vec<f64> = (0..12).map(|_| r.uniform(-1.0, 1.0)).collect();
            let period = r.uniform(0.5, 3.0);
            let w = 2.0 * PI / period;
            let a = |t: f64| {
                let (s, co) = (w * t).sin_cos();
                [[c[0] + c[1] * co + c[2] * s, c[3] + c[4] * co], [c[5] + c[6] * s, c[7] + c[8] * co + c[9] * s]]
            };
            let m = monodromy(a, period).unwrap();
            // ∫₀ᵀ tr A dt = T (c0 + c7): the oscillating parts integrate to zero.
            let liouville = (period * (c[0] + c[7])).exp();
            let err = (det(&m) - liouville).abs() / liouville;
            worst_det = worst_det.max(err);
            // Tolerance 1e-10 (the brief's): rtol 1e-13 on entries of size ≤ e^6.
            assert!(err < 1e-10, "det {} vs {liouville}", det(&m));
            // Constant A: M = exp(T A).
            let k = [[c[0], c[3]], [c[5], c[7]]];
            let m = monodromy(|_| k, period).unwrap();
            let e = expm(&k, period);
            let scale = e.iter().flatten().fold(1.0f64, |s, x| s.max(x.abs()));
            let diff = (0..4).map(|i| (m[i / 2][i % 2] - e[i / 2][i % 2]).abs()).fold(0.0, f64::max) / scale;
            worst_exp = worst_exp.max(diff);
            assert!(diff < 1e-10, "{m:?} vs {e:?}");
        }
        println!("worst relative det error {worst_det:e}, worst |M − exp(TA)|/max|exp| {worst_exp:e}");
    }

    #[test]
    fn undriven_pendulum_falls_inverted_and_swings_hanging() {
        let mut r = SplitMix64::from_text("kapitza-undriven");
        let (mut worst_up, mut worst_down) = (0.0f64, 0.0f64);
        for _ in 0..50 {
            let ratio2 = r.uniform(0.01, 2.0);
            let w = 2.0 * PI * ratio2.sqrt(); // ω_g × (one drive period)
            // Inverted: tr M = 2 cosh(2π ω_g/ω), multipliers e^{±2π ω_g/ω}. Tolerance 1e-11
            // relative: rtol 1e-13 over one period.
            let up = kapitza_inverted(0.0, ratio2).unwrap();
            let err = (up.trace - 2.0 * w.cosh()).abs() / up.trace;
            worst_up = worst_up.max(err);
            assert!(!up.stable && err < 1e-11, "{up:?}");
            assert!((up.multipliers[0].re - w.exp()).abs() < 1e-11 * w.exp());
            assert!((up.multipliers[1].re - (-w).exp()).abs() < 1e-11);
            // Hanging: tr M = 2 cos(2π ω_g/ω), stable unless ω_g/ω is a multiple of ½ (M = ±I
            // there, a boundary point): skip draws within 1e-3 of those.
            if (2.0 * ratio2.sqrt() - (2.0 * ratio2.sqrt()).round()).abs() < 1e-3 {
                continue;
            }
            let down = kapitza_hanging(0.0, ratio2).unwrap();
            let err = (down.trace - 2.0 * w.cos()).abs();
            worst_down = worst_down.max(err);
            assert!(down.stable && err < 1e-11, "{down:?}");
            assert!(down.multipliers.iter().all(|z| (z.norm() - 1.0).abs() < 1e-11));
        }
        println!("undriven: worst relative tr M error inverted {worst_up:e}, absolute hanging {worst_down:e}");
        // ω_g/ω = ½ exactly: M = −I, a boundary point, reported rather than decided.
        assert!(matches!(kapitza_hanging(0.0, 0.25), Err(CoreError::Domain(_))));
    }

    #[test]
    fn det_is_one_and_small_drives_match_the_averaged_criterion() {
        let mut r = SplitMix64::from_text("kapitza-averaged");
        let (mut stable, mut unstable, mut worst_det) = (0, 0, 0.0f64);
        for _ in 0..200 {
            let a = r.uniform(0.01, 0.2);
            // Away from the boundary (a/ℓ)² = 2 ratio2 by a factor 1.5 either way; its O((a/ℓ)⁴)
            // shift is below 2% here, and the upper tongue starts near a/ℓ = 0.45.
            let expect_stable = r.next_f64() < 0.5;
            let ratio2 = a * a / 2.0 * if expect_stable { r.uniform(0.05, 0.67) } else { r.uniform(1.5, 5.0) };
            let f = kapitza_inverted(a, ratio2).unwrap();
            let m = monodromy(|t| [[0.0, 1.0], [ratio2 - a * t.cos(), 0.0]], 2.0 * PI).unwrap();
            worst_det = worst_det.max((det(&m) - 1.0).abs());
            assert_eq!(f.stable, expect_stable, "a/ℓ {a}, ratio2 {ratio2}: {f:?}");
            let product = f.multipliers[0] * f.multipliers[1];
            assert!((product.re - 1.0).abs() < 1e-10 && product.im.abs() < 1e-10, "{f:?}");
            if f.stable {
                stable += 1;
                assert!(f.multipliers.iter().all(|z| (z.norm() - 1.0).abs() < 1e-10));
            } else {
                unstable += 1;
            }
        }
        assert!(stable > 50 && unstable > 50);
        // Tolerance 1e-10 on det M (tr A = 0, so exactly 1); measured worst printed.
        assert!(worst_det < 1e-10, "{worst_det:e}");
        println!("{stable} stable, {unstable} unstable; worst |det M − 1| = {worst_det:e}");
    }

    /// Lowest eigenvalue of a symmetric tridiagonal Hill matrix (size 40, ample for |q| ≤ 3).
    fn lowest(diagonal: impl Fn(usize) -> f64, off: impl Fn(usize) -> f64) -> f64 {
        let n = 40;
        let h = DMatrix::from_fn(n, n, |i, j| match i.abs_diff(j) {
            0 => diagonal(i),
            1 => off(i.min(j)),
            _ => 0.0,
        });
        SymmetricEigen::new(h).eigenvalues.min()
    }

    /// Mathieu characteristic values for y″ + (α − 2q cos 2z) y = 0 from their Hill matrices:
    /// a0 (even, π-periodic: cos 2mz, with √2 symmetrizing the first coupling) and b1 (odd,
    /// 2π-periodic: sin (2m+1)z).
    fn a0(q: f64) -> f64 {
        lowest(|i| (2 * i * 2 * i) as f64, |i| if i == 0 { 2f64.sqrt() * q } else { q })
    }
    fn b1(q: f64) -> f64 {
        lowest(|i| if i == 0 { 1.0 - q } else { ((2 * i + 1) * (2 * i + 1)) as f64 }, |_| q)
    }

    /// The ratio2 where the inverted pendulum changes stability between `lo` and `hi` (either
    /// order), by bisection on the Floquet verdict; a boundary error ends it, as |tr M| is
    /// within 1e-9 of 2 there.
    fn boundary(a: f64, mut lo: f64, mut hi: f64) -> f64 {
        let stable_lo = kapitza_inverted(a, lo).unwrap().stable;
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            match kapitza_inverted(a, mid) {
                Ok(f) if f.stable == stable_lo => lo = mid,
                Ok(_) => hi = mid,
                Err(_) => return mid,
            }
            if (hi - lo).abs() < 1e-13 {
                break;
            }
        }
        0.5 * (lo + hi)
    }

    #[test]
    fn stability_boundaries_match_the_mathieu_characteristic_values() {
        // The inverted position is stable for −4 ratio2 between a0(2a/ℓ) and b1(2a/ℓ), i.e.
        // ratio2 ∈ (−b1/4, −a0/4). The averaged criterion is the first term of −a0/4 =
        // (a/ℓ)²/2 − (7/32)(a/ℓ)⁴ + …, and knows nothing of the b1 (upper tongue) boundary.
        for a in [0.1, 0.3, 0.6, 0.8] {
            let q = 2.0 * a;
            let (lower_exact, upper_exact) = (-b1(q) / 4.0, -a0(q) / 4.0);
            let inside = 0.5 * (lower_exact.max(0.0) + upper_exact); // well inside the stable band
            let upper = boundary(a, inside, 1.5 * upper_exact);
            // Tolerance 1e-8 on ratio2: bisection ends within ~1e-9 of |tr M| = 2, and the
            // Hill matrices converge to rounding.
            assert!((upper - upper_exact).abs() < 1e-8, "a/ℓ {a}: {upper} vs {upper_exact}");
            println!(
                "a/ℓ = {a}: stable below ratio2 = {upper:.10} (Mathieu {upper_exact:.10}, averaged {:.10})",
                a * a / 2.0
            );
            if lower_exact > 0.0 {
                let lower = boundary(a, inside, 0.0);
                assert!((lower - lower_exact).abs() < 1e-8, "a/ℓ {a}: {lower} vs {lower_exact}");
                println!("  and unstable again below ratio2 = {lower:.10} (Mathieu {lower_exact:.10})");
            }
        }
    }

    #[test]
    fn strong_drive_is_unstable_where_the_averaged_criterion_says_stable() {
        // a/ℓ = 0.6, (ω_g/ω)² = 0.01: (a/ℓ)² = 0.36 > 0.02, yet this lies in the upper
        // instability tongue (b1(1.2) < −0.04): the exercise decides by Floquet.
        let f = kapitza_inverted(0.6, 0.01).unwrap();
        assert!(!f.stable && f.trace.abs() > 2.1, "{f:?}");
        println!("a/ℓ = 0.6, ratio2 = 0.01: tr M = {}, multipliers {:?}", f.trace, f.multipliers);
        // Without gravity (ratio2 = 0) the tongue starts where b1(2a/ℓ) = 0, a/ℓ ≈ 0.454.
        assert!(kapitza_inverted(0.44, 0.0).unwrap().stable && !kapitza_inverted(0.47, 0.0).unwrap().stable);
    }

    #[test]
    fn bad_input_is_an_error() {
        let domain = |res: Result<Floquet, CoreError>| matches!(res, Err(CoreError::Domain(_)));
        assert!(domain(kapitza_inverted(-0.1, 0.1)));
        assert!(domain(kapitza_inverted(0.1, -0.1)));
        assert!(domain(kapitza_inverted(f64::NAN, 0.1)));
        assert!(domain(kapitza_hanging(0.1, f64::INFINITY)));
        assert!(monodromy(|_| [[0.0, 1.0], [-1.0, 0.0]], 0.0).is_err());
        assert!(monodromy(|_| [[0.0, 1.0], [-1.0, 0.0]], f64::NAN).is_err());
        assert!(monodromy(|_| [[f64::NAN, 1.0], [-1.0, 0.0]], 1.0).is_err());
        // Absurd rates: the step size underflows; an error, not a panic.
        assert!(monodromy(|_| [[1e300, 0.0], [0.0, 0.0]], 1.0).is_err());
        assert!(domain(classify([[2.0, 0.0], [0.0, 2.0]]))); // det 4
        assert!(domain(classify([[1.0, 5.0], [0.0, 1.0]]))); // a Jordan block: tr = 2
        assert!(domain(classify([[f64::NAN, 0.0], [0.0, 1.0]])));
    }
}
