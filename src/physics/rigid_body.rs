//! The free rigid body: Euler's equations in the principal frame, their conserved quantities,
//! and the linear stability of steady rotation about each principal axis.

use super::CoreError;
use nalgebra::Matrix3;
use num_dual::{Dual64, DualNum};

/// Principal moments of inertia `(I1, I2, I3)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Moments(pub [f64; 3]);

impl Moments {
    /// Checks that the moments are positive, finite and pairwise distinct (relative gap
    /// `min_gap`); equal moments make the stability question degenerate.
    pub fn distinct(i: [f64; 3], min_gap: f64) -> Result<Self, CoreError> {
        if i.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
            return Err(CoreError::Domain(format!("moments {i:?} must be positive")));
        }
        for (a, b) in [(0, 1), (1, 2), (0, 2)] {
            if (i[a] - i[b]).abs() <= min_gap * i[a].max(i[b]) {
                return Err(CoreError::Domain(format!(
                    "I{} = {} and I{} = {} are equal: every axis in their plane is principal",
                    a + 1,
                    i[a],
                    b + 1,
                    i[b]
                )));
            }
        }
        Ok(Self(i))
    }
}

/// Euler's equations for the torque-free body, `ω̇ = f(ω)` with
/// `I1 ω̇1 = (I2 − I3) ω2 ω3` and cyclic.
pub fn euler_rhs<T: DualNum<Primitive = f64> + Copy>(m: Moments, w: [T; 3]) -> [T; 3] {
    let [i1, i2, i3] = m.0;
    [w[1] * w[2] * ((i2 - i3) / i1), w[2] * w[0] * ((i3 - i1) / i2), w[0] * w[1] * ((i1 - i2) / i3)]
}

/// Kinetic energy `½ Σ Iᵢ ωᵢ²` and squared angular momentum `Σ (Iᵢ ωᵢ)²`, both conserved.
pub fn invariants(m: Moments, w: [f64; 3]) -> (f64, f64) {
    let e = 0.5 * (0..3).map(|i| m.0[i] * w[i] * w[i]).sum::<f64>();
    let j2 = (0..3).map(|i| (m.0[i] * w[i]).powi(2)).sum::<f64>();
    (e, j2)
}

/// The Jacobian `∂f/∂ω` of Euler's equations at `w`, column by column with dual numbers.
pub fn jacobian(m: Moments, w: [f64; 3]) -> Matrix3<f64> {
    let mut jac = Matrix3::zeros();
    for col in 0..3 {
        let seeded: [Dual64; 3] = std::array::from_fn(|i| Dual64::new(w[i], if i == col { 1.0 } else { 0.0 }));
        let f = euler_rhs(m, seeded);
        for row in 0..3 {
            jac[(row, col)] = f[row].eps;
        }
    }
    jac
}

/// The largest real part among the eigenvalues of the linearization about steady spin `ω0`
/// about principal axis `axis` (0-based). Positive: small wobbles grow like `e^{λt}`.
pub fn growth_rate(m: Moments, axis: usize, omega0: f64) -> Result<f64, CoreError> {
    if axis > 2 || !omega0.is_finite() {
        return Err(CoreError::Domain(format!("axis {axis} / ω0 = {omega0} out of range")));
    }
    let mut w = [0.0; 3];
    w[axis] = omega0;
    let eig = eigenvalues(jacobian(m, w))?;
    Ok(eig.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max))
}

/// Iterations the Schur decomposition may take; a 3×3 needs a handful.
const MAX_SCHUR_ITERATIONS: usize = 1000;

/// The eigenvalues of a real 3×3 matrix. Refuses non-finite entries and stops after
/// `MAX_SCHUR_ITERATIONS`: nalgebra's unbounded iteration never ends on NaN or on entries
/// whose squares overflow.
pub fn eigenvalues(a: Matrix3<f64>) -> Result<Vec<nalgebra::Complex<f64>>, CoreError> {
    if a.iter().any(|x| !x.is_finite()) {
        return Err(CoreError::Domain("the linearized equations are not finite (parameters too large?)".into()));
    }
    let schur = nalgebra::linalg::Schur::try_new(a, f64::EPSILON, MAX_SCHUR_ITERATIONS)
        .ok_or_else(|| CoreError::NoConvergence("eigenvalues of the linearized equations".into()))?;
    let eig: Vec<_> = schur.complex_eigenvalues().iter().copied().collect();
    if eig.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
        return Err(CoreError::Domain("the eigenvalues overflow (parameters too large?)".into()));
    }
    Ok(eig)
}

/// The principal axes (0-based) about which steady rotation is linearly unstable.
pub fn unstable_axes(m: Moments) -> Result<Vec<usize>, CoreError> {
    let mut out = Vec::new();
    for axis in 0..3 {
        // Unit spin; eigenvalues scale with ω0. Marginal (imaginary) pairs come out with real
        // parts at rounding level, far below 1e-8 × the natural rate 1.
        if growth_rate(m, axis, 1.0)? > 1e-8 {
            out.push(axis);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    fn random_moments(r: &mut SplitMix64) -> [f64; 3] {
        loop {
            let i = [r.uniform(0.5, 5.0), r.uniform(0.5, 5.0), r.uniform(0.5, 5.0)];
            if Moments::distinct(i, 1e-3).is_ok() {
                return i;
            }
        }
    }

    #[test]
    fn only_the_middle_axis_is_unstable() {
        let mut r = SplitMix64::from_text("middle-axis");
        for _ in 0..500 {
            let i = random_moments(&mut r);
            let mut sorted = [0, 1, 2];
            sorted.sort_by(|&a, &b| i[a].total_cmp(&i[b]));
            let m = Moments::distinct(i, 1e-3).unwrap();
            assert_eq!(unstable_axes(m).unwrap(), vec![sorted[1]], "{i:?}");
        }
    }

    #[test]
    fn growth_rate_matches_the_closed_form() {
        let mut r = SplitMix64::from_text("growth");
        for _ in 0..500 {
            let mut i = random_moments(&mut r);
            i.sort_by(f64::total_cmp);
            let w0 = r.uniform(-10.0, 10.0);
            let m = Moments(i);
            let lambda = growth_rate(m, 1, w0).unwrap();
            let closed = w0.abs() * ((i[2] - i[1]) * (i[1] - i[0]) / (i[0] * i[2])).sqrt();
            assert!((lambda - closed).abs() < 1e-12 * (1.0 + closed), "{lambda} vs {closed}");
            // The outer axes oscillate at ω0 √((I3−I1)(I2−I1)/(I2 I3)) and do not grow.
            assert!(growth_rate(m, 0, w0).unwrap().abs() < 1e-12 * (1.0 + w0.abs()));
        }
    }

    #[test]
    fn euler_rhs_conserves_energy_and_momentum_to_first_order() {
        let mut r = SplitMix64::from_text("invariants");
        for _ in 0..200 {
            let m = Moments(random_moments(&mut r));
            let w = [r.uniform(-2.0, 2.0), r.uniform(-2.0, 2.0), r.uniform(-2.0, 2.0)];
            let f = euler_rhs(m, w);
            // dE/dt = Σ Iᵢ ωᵢ ω̇ᵢ = 0 and d|J|²/dt = 2 Σ Iᵢ² ωᵢ ω̇ᵢ = 0 identically.
            let de: f64 = (0..3).map(|i| m.0[i] * w[i] * f[i]).sum();
            let dj: f64 = (0..3).map(|i| m.0[i] * m.0[i] * w[i] * f[i]).sum();
            assert!(de.abs() < 1e-12 && dj.abs() < 1e-11, "{de} {dj}");
        }
        let (e, j2) = invariants(Moments([1.0, 2.0, 3.0]), [1.0, 1.0, 1.0]);
        assert_eq!((e, j2), (3.0, 14.0));
    }

    #[test]
    fn huge_or_non_finite_inputs_end_with_an_error() {
        let m = Moments::distinct([1.0, 2.0, 3.0], 1e-9).unwrap();
        for w in [1e308, -1e308, 1e200, f64::INFINITY, f64::NAN] {
            let r = growth_rate(m, 2, w);
            assert!(r.is_err() || r.as_ref().is_ok_and(|x| x.is_finite()), "{w}: {r:?}");
        }
        assert!(eigenvalues(Matrix3::from_element(f64::NAN)).is_err());
    }

    #[test]
    fn degenerate_moments_are_rejected() {
        assert!(Moments::distinct([1.0, 1.0, 2.0], 1e-6).is_err());
        assert!(Moments::distinct([1.0, -1.0, 2.0], 1e-6).is_err());
        assert!(Moments::distinct([1.0, f64::NAN, 2.0], 1e-6).is_err());
        assert!(growth_rate(Moments([1.0, 2.0, 3.0]), 3, 1.0).is_err());
    }
}
