//! The hanging chain: a uniform chain of given length between poles at x = ±a at equal height.
//!
//! Minimizing the potential energy `∫ y ds` at fixed length `∫ ds = ℓ` gives the catenary
//! `y = c cosh(x/c) + const` (notes, Example 3.14), and the length fixes c through
//! `2c sinh(a/c) = ℓ`. With `u = a/c` this reads `sinh(u)/u = ℓ/(2a)`; the left side
//! increases from 1, so a solution exists exactly when ℓ > 2a, and it is unique.
//!
//! The core solves `ln(sinh u / u) = ln(ℓ/(2a))` for u by safeguarded Newton. The logarithm
//! keeps the equation well scaled from a nearly taut chain (u → 0) to one hanging almost
//! straight down (u in the hundreds, where sinh overflows); both sides are evaluated without
//! cancellation (series near u = 0, `ln_1p` near ℓ = 2a), so c and the sag keep full relative
//! precision even for a chain only 1e-12 longer than the gap.

use super::CoreError;
use super::roots::newton_bracketed;

/// The catenary `y = c cosh(x/c) + const` through the two poles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Catenary {
    /// The parameter c: the radius of curvature at the lowest point, and the ratio of the
    /// horizontal tension to the weight per unit length.
    pub c: f64,
    /// Depth of the lowest point below the poles, `c (cosh(a/c) − 1)`.
    pub sag: f64,
}

impl Catenary {
    /// Height of the chain at x (|x| ≤ a) relative to the poles: `c (cosh(x/c) − 1) − sag`.
    pub fn height(&self, x: f64) -> f64 {
        let h = (0.5 * x / self.c).sinh();
        2.0 * self.c * h * h - self.sag
    }
}

/// `ln(sinh u / u)` for u ≥ 0, to full relative precision.
fn ln_sinhc(u: f64) -> f64 {
    if u <= 1.0 {
        // sinh(u)/u − 1 = Σ_{k≥1} u^{2k}/(2k+1)!; ten terms reach 1/21! ≈ 2e-20.
        let (u2, mut term, mut sum) = (u * u, 1.0, 0.0);
        for k in 1..=10 {
            let k = f64::from(k);
            term *= u2 / ((2.0 * k) * (2.0 * k + 1.0));
            sum += term;
        }
        sum.ln_1p()
    } else if u <= 20.0 {
        (u.sinh() / u).ln()
    } else {
        // sinh u = eᵘ (1 − e^{−2u}) / 2, without overflow.
        u - (2.0 * u).ln() + (-(-2.0 * u).exp()).ln_1p()
    }
}

/// `d/du ln(sinh u / u) = coth u − 1/u`; only steers Newton, so a short series suffices near 0.
fn ln_sinhc_slope(u: f64) -> f64 {
    if u < 0.5 {
        let u2 = u * u;
        u * (1.0 / 3.0 - u2 * (1.0 / 45.0 - u2 * (2.0 / 945.0 - u2 / 4725.0)))
    } else {
        1.0 / u.tanh() - 1.0 / u
    }
}

/// The catenary of length `length` hanging between poles at x = ±a at equal height.
pub fn catenary(a: f64, length: f64) -> Result<Catenary, CoreError> {
    if !(a.is_finite() && a > 0.0) {
        return Err(CoreError::Domain(format!("the half-distance between the poles a = {a} must be positive")));
    }
    if !(length.is_finite() && 0.5 * length > a) {
        return Err(CoreError::Domain(format!(
            "the chain length {length} must be finite and exceed the distance between the poles 2a = {}",
            2.0 * a
        )));
    }
    let half = 0.5 * length;
    // ln(ℓ/(2a)): through ln_1p when the chain is nearly taut, through a difference of
    // logarithms only when the ratio itself overflows.
    let excess = (half - a) / a;
    let ratio = half / a;
    let target = if excess <= 1.0 {
        excess.ln_1p()
    } else if ratio.is_finite() {
        ratio.ln()
    } else {
        half.ln() - a.ln()
    };
    // sinh(u)/u ≥ 1 + u²/6 bounds u by √(6·excess); sinh(u)/u ≥ eᵘ/(4u) for u ≥ 1 bounds it by
    // 2 ln(ℓ/2a) + 4. Doubling the smaller keeps the sign change clear of rounding.
    let upper = 2.0 * (6.0 * excess).sqrt().min(2.0 * target + 4.0);
    let u = newton_bracketed(|u| (ln_sinhc(u) - target, ln_sinhc_slope(u)), 0.0, upper)?;
    let c = a / u;
    // sag = c (cosh u − 1) = c sinh u · tanh(u/2) = (ℓ/2) tanh(u/2) by the length equation.
    // This form cannot overflow and is the least sensitive to the rounding of u: for a long
    // chain (u ~ 700) c cosh u would inherit the absolute error of u, ~1e-13, as relative error.
    let sag = half * (0.5 * u).tanh();
    if !(c > 0.0 && c.is_finite() && sag > 0.0 && sag.is_finite()) {
        return Err(CoreError::Domain(format!(
            "a = {a:e}, length = {length:e}: c or the sag is outside the double range"
        )));
    }
    Ok(Catenary { c, sag })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::quadrature::integrate;
    use crate::rng::SplitMix64;

    fn log_uniform(r: &mut SplitMix64, lo: f64, hi: f64) -> f64 {
        r.uniform(lo.ln(), hi.ln()).exp()
    }

    #[test]
    fn pinned_values_for_poles_at_one_and_length_three() {
        // The course's example (curriculum, chapter 3). References from a 30-digit solve:
        // c = 0.616472939472080791, sag = 1.005266523296630337. Rounding in ln(sinh u/u) moves
        // the root by about an ulp, so allow 4 ulps (measured: c 2e-16, sag 3.5e-16).
        let cat = catenary(1.0, 3.0).unwrap();
        println!("a = 1, ℓ = 3: c = {:.17}, sag = {:.17}", cat.c, cat.sag);
        assert!((cat.c - 0.616_472_939_472_080_8).abs() < 5e-16, "{}", cat.c);
        assert!((cat.sag - 1.005_266_523_296_630_3).abs() < 1e-15, "{}", cat.sag);
        assert_eq!((cat.c * 1e5).round() / 1e5, 0.61647);
        assert_eq!((cat.sag * 1e5).round() / 1e5, 1.00527);
        assert!((cat.height(1.0)).abs() < 1e-15 && (cat.height(-1.0)).abs() < 1e-15);
        assert_eq!(cat.height(0.0), -cat.sag);
    }

    #[test]
    fn the_length_equation_holds() {
        // Residual of 2c sinh(a/c) = ℓ, and the sag against c (cosh(a/c) − 1) written as
        // c expm1(u)²/(2eᵘ) (free of cancellation, and not the core's 2c sinh²(u/2)), over
        // a ∈ [1e-3, 1e3] and ℓ/(2a) − 1 ∈ [1e-6, 1e6]. Both are rounding-limited: 1e-14
        // (measured 3.1e-15 for both).
        let mut r = SplitMix64::from_text("catenary/residual");
        let (mut worst_len, mut worst_sag): (f64, f64) = (0.0, 0.0);
        for _ in 0..500 {
            let a = log_uniform(&mut r, 1e-3, 1e3);
            let length = 2.0 * a * (1.0 + log_uniform(&mut r, 1e-6, 1e6));
            let cat = catenary(a, length).unwrap();
            let u = a / cat.c;
            worst_len = worst_len.max((2.0 * cat.c * u.sinh() / length - 1.0).abs());
            let cosh_minus_one = u.exp_m1().powi(2) / (2.0 * u.exp());
            worst_sag = worst_sag.max((cat.c * cosh_minus_one / cat.sag - 1.0).abs());
        }
        println!("catenary residuals: length {worst_len:e}, sag {worst_sag:e}");
        assert!(worst_len < 1e-14 && worst_sag < 1e-14, "{worst_len:e} {worst_sag:e}");
    }

    #[test]
    fn scaling_the_problem_scales_the_answer() {
        // (a, ℓ) → (s a, s ℓ) gives (s c, s sag). Only ℓ/(2a) enters the root, so for s a power
        // of two the answer scales exactly. For other s the rounding of s a and s ℓ perturbs
        // ℓ/(2a) − 1 by ~2ε_mach/(ℓ/2a − 1), and a nearly taut chain amplifies that: with
        // ℓ/(2a) − 1 ≥ 1e-2 the bound is ~1e-13 (measured 7.3e-15).
        let mut r = SplitMix64::from_text("catenary/scaling");
        let mut worst: f64 = 0.0;
        for _ in 0..300 {
            let a = r.uniform(0.1, 2.0);
            let length = 2.0 * a * (1.0 + log_uniform(&mut r, 1e-2, 1e3));
            let one = catenary(a, length).unwrap();
            let p = 2f64.powi(r.below(200) as i32 - 100);
            let exact = catenary(p * a, p * length).unwrap();
            assert_eq!((exact.c, exact.sag), (p * one.c, p * one.sag), "s = {p:e}");
            let s = log_uniform(&mut r, 1e-6, 1e6);
            let scaled = catenary(s * a, s * length).unwrap();
            worst = worst.max((scaled.c / (s * one.c) - 1.0).abs()).max((scaled.sag / (s * one.sag) - 1.0).abs());
        }
        println!("catenary scaling: max relative deviation {worst:e}");
        assert!(worst < 1e-13, "{worst:e}");
    }

    #[test]
    fn nearly_taut_and_nearly_vertical_chains() {
        // Nearly taut, ℓ = 2a(1 + ε): u² = 6ε (1 − 3ε/10 + …), sag = a u/2 (1 + u²/12 + …), so
        // sag = a √(3ε/2) (1 + O(ε)). At ε = 1e-12 the O(ε) term is 1e-13; a cancelling
        // evaluation would be off by ε_mach/ε ~ 1e-4. (ε is the excess as represented: 1 + 1e-12
        // itself rounds by 1e-4 of 1e-12.)
        let length = 2.0 * (1.0 + 1e-12);
        let eps = 0.5 * length - 1.0;
        let cat = catenary(1.0, length).unwrap();
        let taut = (1.5 * eps).sqrt();
        assert!((cat.sag / taut - 1.0).abs() < 1e-12, "{} vs {taut}", cat.sag);
        // Hanging almost straight down, ℓ ≫ a: c sinh(a/c) = ℓ/2 and cosh ≈ sinh give
        // sag = ℓ/2 − c + O(ℓ e^{−2u}); here u ≈ 16.5 and 2e^{−2u} ≈ 1e-14.
        let cat = catenary(1.0, 1e6).unwrap();
        assert!((cat.sag / (5e5 - cat.c) - 1.0).abs() < 3e-14, "{}", cat.sag);
        // The ends of the double range: finite answers, sag below ℓ/2; c = a/u underflows for
        // the smallest subnormal a, which is a domain error.
        for (a, length) in [(1.0, 1e300), (1e-300, 1.0), (1e-300, f64::MAX), (1e300, f64::MAX), (1e-300, 3e-300)] {
            let cat = catenary(a, length).unwrap();
            assert!(cat.sag.is_finite() && cat.sag <= 0.5 * length && cat.c > 0.0, "{a:e} {length:e}: {cat:?}");
        }
        assert!(matches!(catenary(5e-324, f64::MAX), Err(CoreError::Domain(_))));
    }

    #[test]
    fn bad_input_is_a_domain_error() {
        for (a, length) in [
            (1.0, 2.0),
            (1.0, 1.5),
            (0.0, 1.0),
            (-1.0, 3.0),
            (f64::NAN, 3.0),
            (1.0, f64::NAN),
            (f64::INFINITY, f64::INFINITY),
            (1.0, f64::INFINITY),
        ] {
            assert!(matches!(catenary(a, length), Err(CoreError::Domain(_))), "{a} {length}");
        }
        let msg = format!("{}", catenary(1.5, 2.5).unwrap_err());
        assert!(msg.contains("2.5") && msg.contains("2a = 3"), "{msg}");
    }

    /// `(∫ y ds, ∫ ds)` of the curve y(x) on [−a, a] given y and y′, by adaptive quadrature.
    fn energy_and_length(y: impl Fn(f64) -> (f64, f64), a: f64) -> (f64, f64) {
        let ds = |x: f64| y(x).1.hypot(1.0);
        let u = integrate(|x| y(x).0 * ds(x), -a, a, 1e-15).unwrap();
        let l = integrate(ds, -a, a, 1e-15).unwrap();
        (u, l)
    }

    #[test]
    fn the_catenary_minimizes_the_energy_among_shapes_of_its_length() {
        // Independent of the length equation: the shape's length by quadrature is ℓ (1e-14),
        // and adding εη_k + δη_1 (η_k = sin(kπ(x + a)/2a), δ solving the length constraint) raises
        // ∫ y ds, by an amount quadratic in ε (the first variation vanishes). Quadrature error
        // is ~1e-15, far below the energy changes (≥ 1e-7 here).
        let (a, length) = (1.0, 3.0);
        let cat = catenary(a, length).unwrap();
        let shape = |x: f64| (cat.height(x), (x / cat.c).sinh());
        let (u0, l0) = energy_and_length(shape, a);
        assert!((l0 / length - 1.0).abs() < 1e-14, "length by quadrature {l0}");
        let mode = |k: f64, x: f64| {
            let w = k * std::f64::consts::PI / (2.0 * a);
            ((w * (x + a)).sin(), w * (w * (x + a)).cos())
        };
        let perturbed = |k: f64, eps: f64, delta: f64| {
            move |x: f64| {
                let ((y0, dy0), (e, de), (b, db)) = (shape(x), mode(k, x), mode(1.0, x));
                (y0 + eps * e + delta * b, dy0 + eps * de + delta * db)
            }
        };
        for k in [2.0, 3.0, 4.0] {
            let mut rises = Vec::new();
            for eps in [1e-2, 1e-3, -1e-3] {
                // Newton on δ: d(length)/dδ = ∫ y′ η_1′ / √(1 + y′²).
                let mut delta = 0.0;
                for _ in 0..30 {
                    let y = perturbed(k, eps, delta);
                    let (_, l) = energy_and_length(y, a);
                    let dl = integrate(|x| y(x).1 * mode(1.0, x).1 / y(x).1.hypot(1.0), -a, a, 1e-15).unwrap();
                    let step = (l - length) / dl;
                    delta -= step;
                    if step.abs() < 1e-16 {
                        break;
                    }
                }
                let (u, l) = energy_and_length(perturbed(k, eps, delta), a);
                assert!((l / length - 1.0).abs() < 1e-14);
                assert!(u > u0, "mode {k}, ε = {eps}: energy {u} not above {u0}");
                rises.push(u - u0);
            }
            // Quadratic: a tenth of ε gives a hundredth of the rise, to within the cubic term
            // (measured ratios 100.02, 98.30, 100.12 for k = 2, 3, 4).
            let ratio = rises[0] / rises[1];
            println!("mode {k}: ΔU(1e-2) = {:e}, ΔU(1e-3) = {:e}, ratio {ratio:.3}", rises[0], rises[1]);
            assert!((ratio / 100.0 - 1.0).abs() < 0.05, "mode {k}: ratio {ratio}");
            assert!((rises[2] / rises[1] - 1.0).abs() < 0.05, "mode {k}: ±ε asymmetric");
        }
    }

    /// A chain of n uniform rigid links of length ℓ/n between the poles, solved independently
    /// of the continuum: stationarity of the discrete energy with multipliers λ (horizontal)
    /// and μ (vertical) for the two end constraints gives tan φ_j = (μ − w_j)/λ, w_j = n − j + ½
    /// (link j's weight counts for itself at its midpoint and for every link after it), and
    /// symmetry gives μ = n/2; λ is the root of Σ cos φ_j = 2a n/ℓ. Returns the sag.
    fn discrete_chain_sag(a: f64, length: f64, n: usize) -> f64 {
        let link = length / n as f64;
        let q: Vec<f64> = (1..=n).map(|j| j as f64 - 0.5 - 0.5 * n as f64).collect();
        let span = |lambda: f64| {
            let value = q.iter().map(|&qj| lambda / lambda.hypot(qj)).sum::<f64>() - 2.0 * a / link;
            let slope = q.iter().map(|&qj| qj * qj / lambda.hypot(qj).powi(3)).sum::<f64>();
            (value, slope)
        };
        let mut hi = 1.0;
        while span(hi).0 < 0.0 {
            hi *= 2.0;
        }
        let lambda = newton_bracketed(span, 1e-300, hi).unwrap();
        -link * q[..n / 2].iter().map(|&qj| qj / lambda.hypot(qj)).sum::<f64>()
    }

    #[test]
    fn a_chain_of_rigid_links_converges_to_the_catenary() {
        // The discrete chain differs from the continuum at second order in the link length:
        // sag_n − sag ≈ C/n² (C = 0.65 for the course's example). Checked: the error falls 4×
        // per doubling of n, to within 3% from n = 200 on (higher orders: the longest chain
        // here gives 4.06 and 4.02), and at n = 800 it is below 1e-5 ℓ.
        for (a, length) in [(1.0, 3.0), (2.0, 4.5), (0.5, 10.0)] {
            let sag = catenary(a, length).unwrap().sag;
            let err: Vec<f64> = [200, 400, 800].iter().map(|&n| discrete_chain_sag(a, length, n) - sag).collect();
            println!("a = {a}, ℓ = {length}: sag errors at n = 200, 400, 800: {err:?}");
            for w in err.windows(2) {
                assert!((w[0] / w[1] / 4.0 - 1.0).abs() < 0.03, "not second order: {err:?}");
            }
            assert!(err[2].abs() < 1e-5 * length, "{err:?}");
        }
    }
}
