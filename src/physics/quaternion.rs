//! Quaternions and the rotations they represent (appendix A of the notes).
//!
//! `q = w + x i + y j + z k` with Hamilton's rules `i² = j² = k² = ijk = −1`. A non-zero `q`
//! rotates vectors by conjugation, `v ↦ q v q⁻¹` (v as the pure quaternion `x i + y j + z k`);
//! `cos(a/2) + sin(a/2) û` is the rotation by `a` about û, so `q` and `−q` give the same one.
//! Everything here is computed with the Hamilton product; the quadratic formula for the
//! rotation matrix appears only in the tests.
//!
//! The Pauli-matrix form is `q ↦ w·1 − i (x σ1 + y σ2 + z σ3)`, a homomorphism. The notes'
//! identification `i = iσx, j = iσy, k = iσz` (A.2) reverses products: it gives `ij = −k`.
//! Errata of A.4 and of eq. (A.1) in A.6 (see curriculum.md): `q⁻¹ = q*/‖q‖²`, and the notes' unitary
//! `cos φ + i sin φ û·σ` rotates by `−2φ`, `v ↦ cos 2φ v − sin 2φ û×v` for `v ⊥ û`.

use super::CoreError;
use crate::physics::rotation::Mat3;
use nalgebra::{Complex, Matrix2};
use std::ops::{Add, Mul, Neg, Sub};

/// The quaternion `w + x i + y j + z k`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quaternion {
    pub w: f64,
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// Euclidean length of a vector, scaled so that huge or tiny components neither overflow
/// nor underflow. NaN if any component is NaN.
fn scaled_norm(c: &[f64]) -> f64 {
    if c.iter().any(|v| v.is_nan()) {
        return f64::NAN;
    }
    let big = c.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if big == 0.0 || big.is_infinite() {
        return big;
    }
    big * c.iter().map(|v| (v / big).powi(2)).sum::<f64>().sqrt()
}

impl Quaternion {
    /// The unit quaternion 1 (no rotation).
    pub const ONE: Self = Self::new(1.0, 0.0, 0.0, 0.0);

    pub const fn new(w: f64, x: f64, y: f64, z: f64) -> Self {
        Self { w, x, y, z }
    }

    /// The pure quaternion `v1 i + v2 j + v3 k` representing a vector.
    pub const fn pure(v: [f64; 3]) -> Self {
        Self::new(0.0, v[0], v[1], v[2])
    }

    /// The vector part `(x, y, z)`.
    pub const fn vector(&self) -> [f64; 3] {
        [self.x, self.y, self.z]
    }

    /// The conjugate `q* = w − x i − y j − z k`.
    pub const fn conjugate(&self) -> Self {
        Self::new(self.w, -self.x, -self.y, -self.z)
    }

    /// The norm `‖q‖ = √(q* q) = √(w² + x² + y² + z²)`, without overflow for huge components.
    pub fn norm(&self) -> f64 {
        scaled_norm(&[self.w, self.x, self.y, self.z])
    }

    /// `q` times a real number.
    pub fn scale(&self, s: f64) -> Self {
        Self::new(s * self.w, s * self.x, s * self.y, s * self.z)
    }

    /// The inverse `q⁻¹ = q*/‖q‖²` (not `q*/‖q‖` as the notes print). Err for the zero
    /// quaternion and for non-finite components or results.
    pub fn inverse(&self) -> Result<Self, CoreError> {
        let n = self.checked_norm("inverted")?;
        // Divide twice rather than by ‖q‖², which can overflow or underflow on its own.
        let inv = self.conjugate().divide(n).divide(n);
        if [inv.w, inv.x, inv.y, inv.z].iter().all(|c| c.is_finite()) {
            Ok(inv)
        } else {
            Err(CoreError::Domain(format!("‖q‖ = {n:e} is too small for q⁻¹ to be representable")))
        }
    }

    /// `q/‖q‖`. Err for the zero quaternion and for non-finite components.
    pub fn normalized(&self) -> Result<Self, CoreError> {
        let n = self.checked_norm("normalized")?;
        Ok(self.divide(n))
    }

    /// The unit quaternion `cos(a/2) + sin(a/2) û` of the rotation by `angle` about `u`.
    /// Err for a zero or non-finite axis and a non-finite angle.
    pub fn from_axis_angle(u: [f64; 3], angle: f64) -> Result<Self, CoreError> {
        let n = scaled_norm(&u);
        if !(n.is_finite() && n > 0.0) {
            return Err(CoreError::Domain(format!("the rotation axis u = {u:?} must be finite and non-zero")));
        }
        if !angle.is_finite() {
            return Err(CoreError::Domain(format!("the rotation angle {angle} must be finite")));
        }
        let (s, c) = (0.5 * angle).sin_cos();
        Ok(Self::new(c, s * u[0] / n, s * u[1] / n, s * u[2] / n))
    }

    /// The rotated vector `q v q⁻¹`, for any non-zero `q` (the scale of `q` cancels; it is
    /// computed as `p v p*` with `p = q/‖q‖`). Err for a zero or non-finite `q` or `v`, and
    /// if the image overflows.
    pub fn rotate(&self, v: [f64; 3]) -> Result<[f64; 3], CoreError> {
        if v.iter().any(|c| !c.is_finite()) {
            return Err(CoreError::Domain(format!("the vector {v:?} must be finite")));
        }
        let p = self.normalized()?;
        let image = (p * Self::pure(v) * p.conjugate()).vector();
        if image.iter().all(|c| c.is_finite()) {
            Ok(image)
        } else {
            Err(CoreError::Domain(format!("the rotated image of {v:?} overflows")))
        }
    }

    /// The rotation matrix of `v ↦ q v q⁻¹`: column j is the image of the unit vector e_j.
    /// A non-unit `q` is normalised first (it gives the same rotation); Err for zero or
    /// non-finite `q`.
    pub fn to_matrix(&self) -> Result<Mat3<f64>, CoreError> {
        let mut r = [[0.0; 3]; 3];
        for j in 0..3 {
            let mut e = [0.0; 3];
            e[j] = 1.0;
            let col = self.rotate(e)?;
            for (i, row) in r.iter_mut().enumerate() {
                row[j] = col[i];
            }
        }
        Ok(r)
    }

    /// The 2×2 complex matrix `w·1 − i (x σ1 + y σ2 + z σ3)`: a homomorphism of the
    /// quaternions onto real multiples of SU(2), with `q*` mapped to the adjoint.
    pub fn pauli_matrix(&self) -> Matrix2<Complex<f64>> {
        let i = Complex::new(0.0, 1.0);
        let [s1, s2, s3] = pauli();
        let vec = (s1 * Complex::from(self.x) + s2 * Complex::from(self.y) + s3 * Complex::from(self.z)) * i;
        Matrix2::identity() * Complex::from(self.w) - vec
    }

    /// `q/s` component by component (no reciprocal, which overflows for subnormal s).
    fn divide(&self, s: f64) -> Self {
        Self::new(self.w / s, self.x / s, self.y / s, self.z / s)
    }

    fn checked_norm(&self, what: &str) -> Result<f64, CoreError> {
        let n = self.norm();
        if n.is_finite() && n > 0.0 {
            Ok(n)
        } else {
            Err(CoreError::Domain(format!("q = {self:?} has norm {n}: only a finite non-zero q can be {what}")))
        }
    }
}

/// The Pauli matrices σ1, σ2, σ3 (σx, σy, σz of the notes).
pub fn pauli() -> [Matrix2<Complex<f64>>; 3] {
    let (o, l, i) = (Complex::new(0.0, 0.0), Complex::new(1.0, 0.0), Complex::new(0.0, 1.0));
    [Matrix2::new(o, l, l, o), Matrix2::new(o, -i, i, o), Matrix2::new(l, o, o, -l)]
}

impl Mul for Quaternion {
    type Output = Self;

    /// The Hamilton product: `(a + u)(b + v) = ab − u·v + a v + b u + u × v`.
    fn mul(self, q: Self) -> Self {
        let p = self;
        Self::new(
            p.w * q.w - p.x * q.x - p.y * q.y - p.z * q.z,
            p.w * q.x + p.x * q.w + p.y * q.z - p.z * q.y,
            p.w * q.y - p.x * q.z + p.y * q.w + p.z * q.x,
            p.w * q.z + p.x * q.y - p.y * q.x + p.z * q.w,
        )
    }
}

impl Add for Quaternion {
    type Output = Self;

    fn add(self, q: Self) -> Self {
        Self::new(self.w + q.w, self.x + q.x, self.y + q.y, self.z + q.z)
    }
}

impl Sub for Quaternion {
    type Output = Self;

    fn sub(self, q: Self) -> Self {
        Self::new(self.w - q.w, self.x - q.x, self.y - q.y, self.z - q.z)
    }
}

impl Neg for Quaternion {
    type Output = Self;

    fn neg(self) -> Self {
        Self::new(-self.w, -self.x, -self.y, -self.z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::rotation::{mat_mul, rot_axis};
    use crate::rng::SplitMix64;

    const I: Quaternion = Quaternion::new(0.0, 1.0, 0.0, 0.0);
    const J: Quaternion = Quaternion::new(0.0, 0.0, 1.0, 0.0);
    const K: Quaternion = Quaternion::new(0.0, 0.0, 0.0, 1.0);

    fn random_quaternion(r: &mut SplitMix64) -> Quaternion {
        Quaternion::new(r.uniform(-2.0, 2.0), r.uniform(-2.0, 2.0), r.uniform(-2.0, 2.0), r.uniform(-2.0, 2.0))
    }

    fn random_vector(r: &mut SplitMix64) -> [f64; 3] {
        [r.uniform(-2.0, 2.0), r.uniform(-2.0, 2.0), r.uniform(-2.0, 2.0)]
    }

    fn distance(p: Quaternion, q: Quaternion) -> f64 {
        (p - q).norm()
    }

    fn max_abs_diff(a: &Mat3<f64>, b: &Mat3<f64>) -> f64 {
        (0..9).map(|n| (a[n / 3][n % 3] - b[n / 3][n % 3]).abs()).fold(0.0, f64::max)
    }

    fn apply(m: &Mat3<f64>, v: [f64; 3]) -> [f64; 3] {
        std::array::from_fn(|i| (0..3).map(|j| m[i][j] * v[j]).sum())
    }

    fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    }

    fn matrix_distance(a: &Matrix2<Complex<f64>>, b: &Matrix2<Complex<f64>>) -> f64 {
        (a - b).iter().map(|z| z.norm()).fold(0.0, f64::max)
    }

    /// `v·σ`, the traceless Hermitian matrix of a vector.
    fn v_sigma(v: [f64; 3]) -> Matrix2<Complex<f64>> {
        let [s1, s2, s3] = pauli();
        s1 * Complex::from(v[0]) + s2 * Complex::from(v[1]) + s3 * Complex::from(v[2])
    }

    #[test]
    fn hamiltons_rules_hold_exactly() {
        let minus_one = -Quaternion::ONE;
        assert_eq!(I * I, minus_one);
        assert_eq!(J * J, minus_one);
        assert_eq!(K * K, minus_one);
        assert_eq!(I * J * K, minus_one);
        assert_eq!(I * J, K);
        assert_eq!(J * I, -K);
        assert_eq!(J * K, I);
        assert_eq!(K * I, J);
        assert_eq!(I.conjugate(), -I);
    }

    #[test]
    fn the_product_is_associative_and_the_norm_multiplicative() {
        // Sums of a few products of O(1) numbers: rounding is a few ulp, so 1e-14 relative.
        let mut r = SplitMix64::from_text("quaternion-algebra");
        let (mut worst_assoc, mut worst_norm): (f64, f64) = (0.0, 0.0);
        for _ in 0..500 {
            let (p, q, s) = (random_quaternion(&mut r), random_quaternion(&mut r), random_quaternion(&mut r));
            let scale = p.norm() * q.norm() * s.norm();
            worst_assoc = worst_assoc.max(distance((p * q) * s, p * (q * s)) / scale);
            worst_norm = worst_norm.max(((p * q).norm() - p.norm() * q.norm()).abs() / (p.norm() * q.norm()));
            // The conjugate reverses products and q* q = ‖q‖².
            assert!(distance((p * q).conjugate(), q.conjugate() * p.conjugate()) < 1e-14 * p.norm() * q.norm());
            assert!(distance(p.conjugate() * p, Quaternion::ONE.scale(p.norm().powi(2))) < 1e-14 * p.norm().powi(2));
        }
        println!("associativity {worst_assoc:e}, ‖pq‖ = ‖p‖‖q‖ {worst_norm:e}");
        assert!(worst_assoc < 1e-14 && worst_norm < 1e-14);
        // Not commutative.
        assert!(distance(I * J, J * I) > 1.0);
    }

    #[test]
    fn the_inverse_is_conjugate_over_norm_squared() {
        // Random q over 200 orders of magnitude: q q⁻¹ = q⁻¹ q = 1 to rounding (1e-14).
        let mut r = SplitMix64::from_text("quaternion-inverse");
        let mut worst: f64 = 0.0;
        for _ in 0..500 {
            let q = random_quaternion(&mut r).scale(10f64.powf(r.uniform(-100.0, 100.0)));
            let inv = q.inverse().unwrap();
            worst = worst.max(distance(q * inv, Quaternion::ONE)).max(distance(inv * q, Quaternion::ONE));
        }
        println!("max |q q⁻¹ − 1| = {worst:e}");
        assert!(worst < 1e-14);
        // The erratum: q*/‖q‖ is not the inverse unless ‖q‖ = 1.
        let q = Quaternion::new(1.0, 1.0, 1.0, 1.0); // ‖q‖ = 2
        assert!(distance(q * q.conjugate().scale(1.0 / q.norm()), Quaternion::ONE) > 0.5);
        assert_eq!(q.inverse().unwrap(), Quaternion::new(0.25, -0.25, -0.25, -0.25));
    }

    #[test]
    fn rotate_agrees_with_rodrigues_and_turns_by_twice_the_half_angle() {
        // Both are a handful of products of O(1) numbers: 1e-14 absolute on O(1) vectors.
        let mut r = SplitMix64::from_text("quaternion-rodrigues");
        let mut worst: f64 = 0.0;
        for _ in 0..500 {
            let u = random_vector(&mut r);
            let a = r.uniform(-7.0, 7.0);
            let v = random_vector(&mut r);
            let q = Quaternion::from_axis_angle(u, a).unwrap();
            assert!((q.norm() - 1.0).abs() < 1e-15);
            let n = scaled_norm(&u);
            let rodrigues = rot_axis([u[0] / n, u[1] / n, u[2] / n], a);
            let got = q.rotate(v).unwrap();
            let want = apply(&rodrigues, v);
            worst = worst.max((0..3).map(|i| (got[i] - want[i]).abs()).fold(0.0, f64::max));
            worst = worst.max(max_abs_diff(&q.to_matrix().unwrap(), &rodrigues));
            // A non-unit multiple rotates the same way.
            let big = q.scale(r.uniform(0.1, 10.0));
            worst = worst.max(max_abs_diff(&big.to_matrix().unwrap(), &rodrigues));
            // Half-angle φ: the trace gives cos of the rotation angle, Tr R = 1 + 2 cos 2φ
            // (compared as a cosine: acos loses half the digits near 0 and π).
            let phi = r.uniform(-4.0, 4.0);
            let (s, c) = phi.sin_cos();
            let h = Quaternion::new(c, s * u[0] / n, s * u[1] / n, s * u[2] / n).to_matrix().unwrap();
            let cos_angle = (h[0][0] + h[1][1] + h[2][2] - 1.0) / 2.0;
            assert!((cos_angle - (2.0 * phi).cos()).abs() < 1e-14, "{phi}");
        }
        println!("max |q v q⁻¹ − Rodrigues| = {worst:e}");
        assert!(worst < 1e-14);
        // The closed form of the matrix of a unit quaternion, row by row.
        let q = Quaternion::from_axis_angle([1.0, -2.0, 0.5], 1.3).unwrap();
        let (w, x, y, z) = (q.w, q.x, q.y, q.z);
        let closed = [
            [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)],
            [2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)],
            [2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)],
        ];
        assert!(max_abs_diff(&q.to_matrix().unwrap(), &closed) < 1e-15);
    }

    #[test]
    fn u_and_minus_u_give_the_same_rotation_and_products_compose() {
        let mut r = SplitMix64::from_text("quaternion-composition");
        let mut worst: f64 = 0.0;
        for _ in 0..500 {
            let (p, q) = (random_quaternion(&mut r).normalized().unwrap(), random_quaternion(&mut r));
            // Negation is exact in floating point, so the matrices agree bit for bit.
            assert_eq!(p.to_matrix().unwrap(), (-p).to_matrix().unwrap());
            // (p q) ↦ R(p) R(q): 1e-14 absolute on the entries (rounding of O(1) products).
            let lhs = (p * q).to_matrix().unwrap();
            let rhs = mat_mul(&p.to_matrix().unwrap(), &q.to_matrix().unwrap());
            worst = worst.max(max_abs_diff(&lhs, &rhs));
        }
        println!("max |R(pq) − R(p)R(q)| = {worst:e}");
        assert!(worst < 1e-14);
        // A full turn is −1, which rotates nothing.
        let full = Quaternion::from_axis_angle([0.0, 0.0, 1.0], 2.0 * std::f64::consts::PI).unwrap();
        assert!(distance(full, -Quaternion::ONE) < 1e-15);
    }

    #[test]
    fn the_pauli_form_is_a_homomorphism_and_the_notes_form_reverses_products() {
        // Entries are short sums of products of O(1) numbers: 1e-14 absolute.
        let mut r = SplitMix64::from_text("quaternion-pauli");
        let notes = |q: Quaternion| q.conjugate().pauli_matrix(); // q0 + i q·σ, as printed in A.2
        let mut worst: f64 = 0.0;
        for _ in 0..500 {
            let (p, q) = (random_quaternion(&mut r), random_quaternion(&mut r));
            worst = worst.max(matrix_distance(&(p * q).pauli_matrix(), &(p.pauli_matrix() * q.pauli_matrix())));
            // The notes' identification is an anti-homomorphism.
            worst = worst.max(matrix_distance(&notes(p * q), &(notes(q) * notes(p))));
            // q* ↦ adjoint, det = ‖q‖².
            worst = worst.max(matrix_distance(&q.conjugate().pauli_matrix(), &q.pauli_matrix().adjoint()));
            worst = worst.max((q.pauli_matrix().determinant() - Complex::from(q.norm().powi(2))).norm());
            // Conjugating v·σ by U = P(q), q unit, gives (R(q) v)·σ.
            let u = q.normalized().unwrap().pauli_matrix();
            let v = random_vector(&mut r);
            let rotated = v_sigma(q.rotate(v).unwrap());
            worst = worst.max(matrix_distance(&(u * v_sigma(v) * u.adjoint()), &rotated));
        }
        println!("max Pauli-representation residual {worst:e}");
        assert!(worst < 1e-14);
        let c = |w: f64| Complex::from(w);
        assert_eq!(I.pauli_matrix() * J.pauli_matrix(), K.pauli_matrix());
        // With i = iσx, j = iσy, k = iσz (the notes), ij comes out as −k.
        assert_eq!(notes(I) * notes(J), notes(K) * c(-1.0));
    }

    #[test]
    fn the_notes_unitary_rotates_by_minus_twice_its_angle() {
        // Erratum A.1: U = cos φ + i sin φ û·σ maps v·σ to v′·σ with v′ = cos 2φ v − sin 2φ û×v
        // for v ⊥ û (the notes print 2 sin 2φ). 1e-14: rounding of O(1) products.
        let mut r = SplitMix64::from_text("quaternion-erratum");
        for _ in 0..200 {
            let u = random_vector(&mut r);
            let n = scaled_norm(&u);
            let uh = [u[0] / n, u[1] / n, u[2] / n];
            let w = random_vector(&mut r);
            let v = cross(uh, w); // ⊥ û
            let phi = r.uniform(-3.0, 3.0);
            let i = Complex::new(0.0, 1.0);
            let unitary = Matrix2::identity() * Complex::from(phi.cos()) + v_sigma(uh) * (i * phi.sin());
            let got = unitary * v_sigma(v) * unitary.adjoint();
            let uxv = cross(uh, v);
            let want: [f64; 3] = std::array::from_fn(|k| (2.0 * phi).cos() * v[k] - (2.0 * phi).sin() * uxv[k]);
            assert!(matrix_distance(&got, &v_sigma(want)) < 1e-14);
            let q = Quaternion::from_axis_angle(uh, -2.0 * phi).unwrap();
            assert!(matrix_distance(&v_sigma(q.rotate(v).unwrap()), &v_sigma(want)) < 1e-14);
        }
    }

    #[test]
    fn degenerate_input_is_an_error() {
        let zero = Quaternion::new(0.0, 0.0, 0.0, 0.0);
        assert!(zero.inverse().is_err());
        assert!(zero.normalized().is_err());
        assert!(zero.rotate([1.0, 0.0, 0.0]).is_err());
        assert!(zero.to_matrix().is_err());
        let nan = Quaternion::new(f64::NAN, 0.0, 0.0, 1.0);
        assert!(nan.norm().is_nan());
        assert!(nan.inverse().is_err() && nan.rotate([1.0, 0.0, 0.0]).is_err());
        assert!(Quaternion::new(f64::INFINITY, 0.0, 0.0, 0.0).inverse().is_err());
        assert!(Quaternion::ONE.rotate([f64::NAN, 0.0, 0.0]).is_err());
        let diagonal = Quaternion::from_axis_angle([1.0, 1.0, 1.0], 1.0).unwrap();
        assert!(diagonal.rotate([f64::MAX, f64::MAX, f64::MAX]).is_err());
        // Too small for its inverse to be representable, yet fine to rotate with.
        let tiny = Quaternion::new(1e-310, 0.0, 0.0, 0.0);
        assert!(tiny.inverse().is_err());
        assert_eq!(tiny.rotate([1.0, 2.0, 3.0]).unwrap(), [1.0, 2.0, 3.0]);
        let huge = Quaternion::new(1e300, 1e300, 0.0, 0.0);
        assert!((huge.norm() / 1e300 - 2f64.sqrt()).abs() < 1e-15);
        assert!(distance(huge * huge.inverse().unwrap(), Quaternion::ONE) < 1e-15);
        assert!(Quaternion::from_axis_angle([0.0; 3], 1.0).is_err());
        assert!(Quaternion::from_axis_angle([1.0, f64::NAN, 0.0], 1.0).is_err());
        assert!(Quaternion::from_axis_angle([1.0, 0.0, 0.0], f64::INFINITY).is_err());
        let e = Quaternion::from_axis_angle([0.0, 0.0, 0.0], 1.0).unwrap_err();
        assert!(e.to_string().contains("axis"), "{e}");
    }
}
