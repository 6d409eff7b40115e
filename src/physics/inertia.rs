//! The inertia tensor of point masses, their centre of mass, and principal axes (12.3–12.4).
//!
//! `I_jk = Σ_a m_a (|r_a|² δ_jk − r_aj r_ak)` with `r_a` measured from a chosen point. The
//! principal moments are the eigenvalues of I, found with nalgebra's symmetric eigensolver
//! under an iteration bound (its unbounded version never stops on NaN).

use super::CoreError;
use nalgebra::{Matrix3, SymmetricEigen, Vector3};

/// Iterations allowed to the symmetric eigensolver; a 3×3 needs a handful.
const MAX_EIGEN_ITERATIONS: usize = 1000;

/// Relative asymmetry `|I − Iᵀ|` tolerated in [`principal`] (rounding of a computed tensor).
const SYMMETRY_TOLERANCE: f64 = 1e-12;

/// Checks the masses and positions: as many of one as of the other, at least one, every mass
/// finite and non-negative, every coordinate finite.
fn check_cloud(masses: &[f64], positions: &[[f64; 3]]) -> Result<(), CoreError> {
    if masses.is_empty() {
        return Err(CoreError::Domain("there are no masses".into()));
    }
    if masses.len() != positions.len() {
        return Err(CoreError::Domain(format!(
            "{} masses but {} positions: there must be one position per mass",
            masses.len(),
            positions.len()
        )));
    }
    if let Some((a, m)) = masses.iter().enumerate().find(|(_, m)| !(m.is_finite() && **m >= 0.0)) {
        return Err(CoreError::Domain(format!("mass {a} is {m}: masses must be finite and non-negative")));
    }
    if let Some((a, r)) = positions.iter().enumerate().find(|(_, r)| r.iter().any(|x| !x.is_finite())) {
        return Err(CoreError::Domain(format!("position {a} is {r:?}: coordinates must be finite")));
    }
    Ok(())
}

/// The inertia tensor of point masses about the point `about`:
/// `I_jk = Σ m (|r|² δ_jk − r_j r_k)`, `r = position − about`.
pub fn point_masses(masses: &[f64], positions: &[[f64; 3]], about: [f64; 3]) -> Result<Matrix3<f64>, CoreError> {
    check_cloud(masses, positions)?;
    if about.iter().any(|x| !x.is_finite()) {
        return Err(CoreError::Domain(format!("the reference point {about:?} must be finite")));
    }
    let origin = Vector3::from(about);
    let mut inertia = Matrix3::zeros();
    for (&m, &p) in masses.iter().zip(positions) {
        let r = Vector3::from(p) - origin;
        inertia += (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * m;
    }
    if inertia.iter().any(|x| !x.is_finite()) {
        return Err(CoreError::Domain("the inertia tensor overflows (masses or distances too large)".into()));
    }
    Ok(inertia)
}

/// The centre of mass `Σ m r / Σ m`. Err when the total mass is zero.
pub fn centre_of_mass(masses: &[f64], positions: &[[f64; 3]]) -> Result<[f64; 3], CoreError> {
    check_cloud(masses, positions)?;
    let total: f64 = masses.iter().sum();
    if !(total > 0.0 && total.is_finite()) {
        return Err(CoreError::Domain(format!("the total mass is {total}: it must be positive and finite")));
    }
    let mut sum = Vector3::zeros();
    for (&m, &p) in masses.iter().zip(positions) {
        sum += Vector3::from(p) * (m / total);
    }
    if sum.iter().any(|x| !x.is_finite()) {
        return Err(CoreError::Domain("the centre of mass overflows (positions too large)".into()));
    }
    Ok([sum.x, sum.y, sum.z])
}

/// Principal moments of a symmetric tensor, ascending, with orthonormal principal axes as
/// the columns of a proper rotation (determinant +1, so it can serve as a body frame).
/// Err for non-finite or non-symmetric input and for a clearly negative moment (below
/// −1e-12 × the largest), which no mass distribution has.
pub fn principal(i: &Matrix3<f64>) -> Result<([f64; 3], Matrix3<f64>), CoreError> {
    if i.iter().any(|x| !x.is_finite()) {
        return Err(CoreError::Domain("the inertia tensor must be finite".into()));
    }
    let scale = i.amax();
    if scale == 0.0 {
        // Every direction is principal, every moment zero (a single point at the origin).
        return Ok(([0.0; 3], Matrix3::identity()));
    }
    let unit = i / scale; // eigenvalues of O(1): no overflow inside the solver
    if (unit - unit.transpose()).amax() > SYMMETRY_TOLERANCE {
        return Err(CoreError::Domain(format!("the inertia tensor {i} is not symmetric")));
    }
    let eig = SymmetricEigen::try_new((unit + unit.transpose()) * 0.5, f64::EPSILON, MAX_EIGEN_ITERATIONS)
        .ok_or_else(|| CoreError::NoConvergence("eigenvalues of the inertia tensor".into()))?;
    // SymmetricEigen does not sort: order ascending and carry the axes along.
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let moments = order.map(|k| eig.eigenvalues[k] * scale);
    let mut axes = Matrix3::from_columns(&order.map(|k| eig.eigenvectors.column(k).into_owned()));
    if axes.determinant() < 0.0 {
        axes.set_column(2, &(-axes.column(2)));
    }
    if moments[0] < -1e-12 * moments[2].abs() {
        return Err(CoreError::Domain(format!("principal moment {} < 0: not an inertia tensor", moments[0])));
    }
    Ok((moments, axes))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::rotation::rot_axis;
    use crate::rng::SplitMix64;

    /// A random cloud of 1 to 12 masses in a box of side 4 around a random centre.
    fn random_cloud(r: &mut SplitMix64) -> (Vec<f64>, Vec<[f64; 3]>) {
        let n = 1 + r.below(12);
        let c = [r.uniform(-3.0, 3.0), r.uniform(-3.0, 3.0), r.uniform(-3.0, 3.0)];
        let masses = (0..n).map(|_| r.uniform(0.1, 5.0)).collect();
        let positions = (0..n).map(|_| std::array::from_fn(|k| c[k] + r.uniform(-2.0, 2.0))).collect();
        (masses, positions)
    }

    fn random_rotation(r: &mut SplitMix64) -> Matrix3<f64> {
        let u = [r.uniform(-1.0, 1.0), r.uniform(-1.0, 1.0), r.uniform(-1.0, 1.0) + 2.0];
        let n = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
        let m = rot_axis([u[0] / n, u[1] / n, u[2] / n], r.uniform(-3.0, 3.0));
        Matrix3::from_fn(|i, j| m[i][j])
    }

    #[test]
    fn the_parallel_axis_theorem_holds() {
        // I_about = I_cm + M (|d|² 1 − d dᵀ), d = about − cm (Exercise 12.2). Entries are sums of
        // O(10²) terms of size O(10²): 1e-12 relative to the largest entry.
        let mut r = SplitMix64::from_text("parallel-axis");
        let mut worst: f64 = 0.0;
        for _ in 0..300 {
            let (m, p) = random_cloud(&mut r);
            let cm = centre_of_mass(&m, &p).unwrap();
            let about = [r.uniform(-5.0, 5.0), r.uniform(-5.0, 5.0), r.uniform(-5.0, 5.0)];
            let total: f64 = m.iter().sum();
            let d = Vector3::from(about) - Vector3::from(cm);
            let shift = (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * total;
            let lhs = point_masses(&m, &p, about).unwrap();
            let rhs = point_masses(&m, &p, cm).unwrap() + shift;
            worst = worst.max((lhs - rhs).amax() / lhs.amax());
        }
        println!("parallel axis: max relative residual {worst:e}");
        assert!(worst < 1e-12);
    }

    #[test]
    fn the_tensor_is_symmetric_positive_semidefinite_and_rotates_as_r_i_rt() {
        let mut r = SplitMix64::from_text("inertia-psd");
        let (mut worst_rot, mut worst_rec): (f64, f64) = (0.0, 0.0);
        for _ in 0..300 {
            let (m, p) = random_cloud(&mut r);
            let about = [r.uniform(-1.0, 1.0), r.uniform(-1.0, 1.0), r.uniform(-1.0, 1.0)];
            let inertia = point_masses(&m, &p, about).unwrap();
            assert_eq!(inertia, inertia.transpose(), "symmetric by construction");
            let (moments, axes) = principal(&inertia).unwrap();
            // I ≥ 0 (Exercise 12.3): the least moment, and any quadratic form, up to rounding.
            let scale = inertia.amax();
            assert!(moments[0] >= -1e-13 * scale, "{moments:?}");
            let v = Vector3::new(r.uniform(-1.0, 1.0), r.uniform(-1.0, 1.0), r.uniform(-1.0, 1.0));
            assert!((v.transpose() * inertia * v)[0] >= -1e-13 * scale);
            // Ascending, orthonormal, proper, and A diag(I) Aᵀ = I (1e-13: eigensolver rounding).
            assert!(moments[0] <= moments[1] && moments[1] <= moments[2]);
            assert!((axes.transpose() * axes - Matrix3::identity()).amax() < 1e-13);
            assert!((axes.determinant() - 1.0).abs() < 1e-13);
            let rebuilt = axes * Matrix3::from_diagonal(&Vector3::from(moments)) * axes.transpose();
            worst_rec = worst_rec.max((rebuilt - inertia).amax() / scale);
            // Rotating the cloud about `about` by R gives R I Rᵀ.
            let rot = random_rotation(&mut r);
            let o = Vector3::from(about);
            let moved: Vec<[f64; 3]> = p
                .iter()
                .map(|x| {
                    let y = o + rot * (Vector3::from(*x) - o);
                    [y.x, y.y, y.z]
                })
                .collect();
            let rotated = point_masses(&m, &moved, about).unwrap();
            worst_rot = worst_rot.max((rotated - rot * inertia * rot.transpose()).amax() / scale);
        }
        println!("max relative |A diag Aᵀ − I| {worst_rec:e}, |I(Rx) − R I Rᵀ| {worst_rot:e}");
        assert!(worst_rec < 1e-13 && worst_rot < 1e-13);
    }

    #[test]
    fn symmetric_shapes_have_the_expected_principal_moments() {
        // Equal masses on a regular n-gon in the xy plane: I1 = I2 (Theorem 12.13) and, the
        // body being planar, I3 = I1 + I2 (perpendicular axes); 1e-13 relative (rounding).
        let mut r = SplitMix64::from_text("n-gon");
        let mut worst: f64 = 0.0;
        for _ in 0..200 {
            let n = 3 + r.below(10);
            let (radius, mass, phase) = (r.uniform(0.1, 10.0), r.uniform(0.1, 10.0), r.uniform(0.0, 7.0));
            let positions: Vec<[f64; 3]> = (0..n)
                .map(|k| {
                    let a = phase + 2.0 * std::f64::consts::PI * k as f64 / n as f64;
                    [radius * a.cos(), radius * a.sin(), 0.0]
                })
                .collect();
            let masses = vec![mass; n];
            let inertia = point_masses(&masses, &positions, [0.0; 3]).unwrap();
            let (i, axes) = principal(&inertia).unwrap();
            let scale = i[2];
            // Closed form: I3 = n m R², the largest moment, along ±z.
            let errors = [i[0] - i[1], i[2] - i[0] - i[1], i[2] - n as f64 * mass * radius * radius];
            worst = worst.max(errors.iter().fold(0.0, |m: f64, e| m.max(e.abs() / scale)));
            assert!((axes[(2, 2)].abs() - 1.0).abs() < 1e-12);
        }
        println!("n-gon: max relative |I1 − I2|, |I3 − I1 − I2|, |I3 − n m R²| {worst:e}");
        assert!(worst < 1e-13);
        // A rod of points along z: I3 ≈ 0 along z, I1 = I2 = Σ m z² about its centre of mass.
        let masses = [1.0, 2.0, 3.0, 4.0];
        let positions = [[0.0, 0.0, -1.0], [0.0, 0.0, 0.5], [0.0, 0.0, 2.0], [0.0, 0.0, 3.0]];
        let cm = centre_of_mass(&masses, &positions).unwrap();
        assert!((cm[2] - 1.8).abs() < 1e-15 && cm[0] == 0.0);
        let (i, axes) = principal(&point_masses(&masses, &positions, cm).unwrap()).unwrap();
        let expect: f64 = masses.iter().zip(&positions).map(|(m, p)| m * (p[2] - cm[2]).powi(2)).sum();
        assert!(i[0].abs() < 1e-15 * expect, "{i:?}");
        assert!((i[1] - expect).abs() < 1e-14 * expect && (i[2] - expect).abs() < 1e-14 * expect);
        assert!((axes[(2, 0)].abs() - 1.0).abs() < 1e-14);
        // A regular tetrahedron about its centre: I ∝ 1 (Theorem 12.14).
        let tetra = [[1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]];
        let inertia = point_masses(&[1.0; 4], &tetra, [0.0; 3]).unwrap();
        assert!((inertia - Matrix3::identity() * 8.0).amax() < 1e-14, "{inertia}");
    }

    #[test]
    fn bad_input_is_an_error() {
        let p = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        assert!(point_masses(&[], &[], [0.0; 3]).is_err());
        assert!(point_masses(&[1.0], &p, [0.0; 3]).is_err());
        let e = point_masses(&[1.0, -2.0], &p, [0.0; 3]).unwrap_err();
        assert!(e.to_string().contains("-2"), "{e}");
        assert!(point_masses(&[1.0, f64::NAN], &p, [0.0; 3]).is_err());
        assert!(point_masses(&[1.0, 1.0], &[[0.0, f64::INFINITY, 0.0], [0.0; 3]], [0.0; 3]).is_err());
        assert!(point_masses(&[1.0, 1.0], &p, [f64::NAN, 0.0, 0.0]).is_err());
        assert!(point_masses(&[1e300, 1e300], &[[1e200, 0.0, 0.0]; 2], [0.0; 3]).is_err());
        assert!(centre_of_mass(&[0.0, 0.0], &p).is_err());
        assert!(centre_of_mass(&[], &[]).is_err());
        assert!(centre_of_mass(&[1.0, -1.0], &p).is_err());
        // Zero masses are allowed and contribute nothing.
        assert_eq!(point_masses(&[0.0, 0.0], &p, [0.0; 3]).unwrap(), Matrix3::zeros());
        assert_eq!(principal(&Matrix3::zeros()).unwrap().0, [0.0; 3]);
        assert!(principal(&Matrix3::new(1.0, 2.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)).is_err());
        assert!(principal(&Matrix3::from_element(f64::NAN)).is_err());
        assert!(principal(&-Matrix3::identity()).is_err());
        // Huge but finite tensors are scaled before the solver.
        let (i, _) = principal(&(Matrix3::from_diagonal(&Vector3::new(3.0, 1.0, 2.0)) * 1e307)).unwrap();
        assert!(i.iter().zip([1e307, 2e307, 3e307]).all(|(a, b)| (a - b).abs() < 1e-15 * b), "{i:?}");
    }
}
