//! Small oscillations: the generalized symmetric eigenproblem `K a = ω² M a` and the systems
//! built on it (double pendulum, ring of springs).

use super::CoreError;
use nalgebra::{DMatrix, DVector};

/// Normal modes of `K a = ω² M a`, sorted by increasing `ω²`.
#[derive(Debug, Clone)]
pub struct NormalModes {
    /// Squared angular frequencies, ascending. Zero modes come out as zeros up to ~ε‖K‖.
    pub omega_squared: Vec<f64>,
    /// Mode shapes, M-orthonormal: `aᵢᵀ M aⱼ = δᵢⱼ`.
    pub shapes: Vec<DVector<f64>>,
    /// Largest residual `‖K a − ω² M a‖` over the modes, a check on the answer.
    pub residual: f64,
}

/// Solves `K a = ω² M a` for symmetric K and symmetric positive-definite M by Cholesky
/// reduction. Here M must be positive definite, not only invertible: normal modes with real
/// ω² and an M-orthonormal basis exist only for a positive kinetic energy. The reduction: `M = L Lᵀ`, `C = L⁻¹ K L⁻ᵀ`, `C y = ω² y`, `a = L⁻ᵀ y` (triangular solves).
pub fn normal_modes(m: &DMatrix<f64>, k: &DMatrix<f64>) -> Result<NormalModes, CoreError> {
    let n = m.nrows();
    if m.ncols() != n || k.nrows() != n || k.ncols() != n || n == 0 {
        return Err(CoreError::Domain("M and K must be square and of the same size".into()));
    }
    let asym = |a: &DMatrix<f64>| (a - a.transpose()).norm() > 1e-12 * (1.0 + a.norm());
    if asym(m) || asym(k) {
        return Err(CoreError::Domain("M and K must be symmetric".into()));
    }
    if m.iter().chain(k.iter()).any(|x| !x.is_finite()) {
        return Err(CoreError::Domain("M and K must be finite".into()));
    }
    let chol =
        m.clone().cholesky().ok_or_else(|| CoreError::Domain(
            "the mass matrix M is not positive definite (normal modes need a positive kinetic energy; M may still be invertible)".into(),
        ))?;
    let l = chol.l();
    // X = L⁻¹ K, then C = L⁻¹ Xᵀ = L⁻¹ K L⁻ᵀ (K symmetric).
    let x = l.solve_lower_triangular(k).ok_or_else(|| CoreError::Domain("singular Cholesky factor".into()))?;
    let mut c =
        l.solve_lower_triangular(&x.transpose()).ok_or_else(|| CoreError::Domain("singular Cholesky factor".into()))?;
    c = (&c + c.transpose()) * 0.5; // remove rounding asymmetry before the symmetric solver
    // Bounded iteration: the default never stops on NaN, and C can overflow for huge M, K.
    if c.iter().any(|x| !x.is_finite()) {
        return Err(CoreError::Domain("M⁻¹K is not finite (parameters too large or too small?)".into()));
    }
    let eig = nalgebra::linalg::SymmetricEigen::try_new(c, f64::EPSILON, 10_000)
        .ok_or_else(|| CoreError::NoConvergence("eigenvalues of the reduced stiffness matrix".into()))?;
    // SymmetricEigen does not sort its eigenvalues: sort them here.
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let lt = l.transpose();
    let mut omega_squared = Vec::with_capacity(n);
    let mut shapes = Vec::with_capacity(n);
    let mut residual: f64 = 0.0;
    for &i in &order {
        let y = eig.eigenvectors.column(i).into_owned();
        let a = lt.solve_upper_triangular(&y).ok_or_else(|| CoreError::Domain("singular Cholesky factor".into()))?;
        let w2 = eig.eigenvalues[i];
        residual = residual.max((k * &a - m * &a * w2).norm());
        omega_squared.push(w2);
        shapes.push(a);
    }
    Ok(NormalModes { omega_squared, shapes, residual })
}

/// Mass and stiffness matrices of a double pendulum in absolute angles (θ1, θ2) about the
/// hanging position: masses m1 (upper), m2, rod lengths l1, l2.
///
/// `T = ½(m1+m2) l1² θ̇1² + m2 l1 l2 θ̇1 θ̇2 + ½ m2 l2² θ̇2²`,
/// `U ≈ ½(m1+m2) g l1 θ1² + ½ m2 g l2 θ2²`. (The notes' 8.4 mixes relative and absolute
/// angles and carries a spurious ½; these are the consistent matrices.)
pub fn double_pendulum_matrices(
    m1: f64,
    m2: f64,
    l1: f64,
    l2: f64,
    g: f64,
) -> Result<(DMatrix<f64>, DMatrix<f64>), CoreError> {
    for (name, v) in [("m1", m1), ("m2", m2), ("l1", l1), ("l2", l2), ("g", g)] {
        if !(v > 0.0 && v.is_finite()) {
            return Err(CoreError::Domain(format!("{name} = {v} must be positive")));
        }
    }
    let mm = DMatrix::from_row_slice(2, 2, &[(m1 + m2) * l1 * l1, m2 * l1 * l2, m2 * l1 * l2, m2 * l2 * l2]);
    let kk = DMatrix::from_row_slice(2, 2, &[(m1 + m2) * g * l1, 0.0, 0.0, m2 * g * l2]);
    Ok((mm, kk))
}

/// Normal modes of the double pendulum (see [`double_pendulum_matrices`]).
pub fn double_pendulum(m1: f64, m2: f64, l1: f64, l2: f64, g: f64) -> Result<NormalModes, CoreError> {
    let (mm, kk) = double_pendulum_matrices(m1, m2, l1, l2, g)?;
    normal_modes(&mm, &kk)
}

/// Mass and stiffness matrices of n equal masses m on a ring joined by n equal springs k.
pub fn ring_matrices(n: usize, m: f64, k: f64) -> Result<(DMatrix<f64>, DMatrix<f64>), CoreError> {
    if n < 2 || !(m.is_finite() && m > 0.0 && k.is_finite() && k > 0.0) {
        return Err(CoreError::Domain("a ring needs n ≥ 2 masses, m > 0 and k > 0".into()));
    }
    let mm = DMatrix::identity(n, n) * m;
    let mut kk = DMatrix::zeros(n, n);
    for i in 0..n {
        let j = (i + 1) % n;
        // Spring between i and j: energy ½ k (x_i − x_j)².
        kk[(i, i)] += k;
        kk[(j, j)] += k;
        kk[(i, j)] -= k;
        kk[(j, i)] -= k;
    }
    Ok((mm, kk))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    #[test]
    fn equal_double_pendulum_matches_the_closed_form() {
        let mut r = SplitMix64::from_text("double-pendulum");
        for _ in 0..300 {
            let (m, l, g) = (r.uniform(0.1, 10.0), r.uniform(0.1, 5.0), r.uniform(1.0, 25.0));
            let modes = double_pendulum(m, m, l, l, g).unwrap();
            let s2 = 2f64.sqrt();
            let expect = [(g / l) * (2.0 - s2), (g / l) * (2.0 + s2)];
            for (got, want) in modes.omega_squared.iter().zip(expect) {
                assert!((got - want).abs() <= 1e-13 * want, "{got} vs {want}");
            }
            // Slow mode ∝ (1, √2), fast mode ∝ (1, −√2).
            let slow = &modes.shapes[0];
            let fast = &modes.shapes[1];
            assert!((slow[1] / slow[0] - s2).abs() < 1e-12);
            assert!((fast[1] / fast[0] + s2).abs() < 1e-12);
            assert!(modes.residual < 1e-11 * (m * g * l));
        }
    }

    #[test]
    fn modes_are_m_orthonormal_for_unequal_pendulums() {
        let mut r = SplitMix64::from_text("unequal");
        for _ in 0..200 {
            let (m1, m2) = (r.uniform(0.1, 5.0), r.uniform(0.1, 5.0));
            let (l1, l2, g) = (r.uniform(0.2, 3.0), r.uniform(0.2, 3.0), 9.81);
            let (mm, kk) = double_pendulum_matrices(m1, m2, l1, l2, g).unwrap();
            let modes = normal_modes(&mm, &kk).unwrap();
            for i in 0..2 {
                for j in 0..2 {
                    let ip = modes.shapes[i].dot(&(&mm * &modes.shapes[j]));
                    let want = if i == j { 1.0 } else { 0.0 };
                    assert!((ip - want).abs() < 1e-12, "{ip}");
                }
            }
            // Characteristic polynomial det(K − ω² M) = 0 at both roots.
            for &w2 in &modes.omega_squared {
                let d = (&kk - &mm * w2).determinant();
                assert!(d.abs() < 1e-9 * kk.norm() * kk.norm());
            }
            assert!(modes.omega_squared[0] <= modes.omega_squared[1]);
        }
    }

    #[test]
    fn ring_of_springs_has_the_dispersion_relation_and_one_zero_mode() {
        for n in 2..12 {
            let (m, k) = (1.3, 2.1);
            let (mm, kk) = ring_matrices(n, m, k).unwrap();
            let modes = normal_modes(&mm, &kk).unwrap();
            let mut expect: Vec<f64> = (0..n)
                .map(|j| (2.0 * k / m) * (1.0 - (2.0 * std::f64::consts::PI * j as f64 / n as f64).cos()))
                .collect();
            expect.sort_by(f64::total_cmp);
            for (got, want) in modes.omega_squared.iter().zip(&expect) {
                // Absolute tolerance: the zero mode is zero only up to ε‖K‖.
                assert!((got - want).abs() < 1e-12 * kk.norm(), "n={n}: {got} vs {want}");
            }
            assert!(modes.omega_squared[0].abs() < 1e-12 * kk.norm());
        }
    }

    #[test]
    fn bad_matrices_are_rejected() {
        let m = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
        let k = DMatrix::identity(2, 2);
        assert!(normal_modes(&m, &k).is_err());
        assert!(normal_modes(&k, &DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 0.0, 1.0])).is_err());
        assert!(normal_modes(&k, &DMatrix::identity(3, 3)).is_err());
        assert!(double_pendulum(1.0, 1.0, -1.0, 1.0, 9.8).is_err());
        assert!(ring_matrices(1, 1.0, 1.0).is_err());
    }
}
