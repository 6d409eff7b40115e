//! Rotation matrices, Euler angles and angular velocity.
//!
//! Convention of the notes (eq. 12.1, active, z-x-z): the lab-from-body rotation is
//! `R = Rz(φ) Rx(θ) Rz(ψ)`. The body-frame angular velocity is the axial vector of `Rᵀ Ṙ`;
//! here Ṙ comes from differentiating R exactly (dual numbers carry the angle rates), so the
//! component formulas a student is asked for are never used to compute them.

use num_dual::{Dual64, DualNum};

/// A 3×3 matrix over any scalar, row-major.
pub type Mat3<T> = [[T; 3]; 3];

/// Active rotation about z by angle `a`.
pub fn rot_z<T: DualNum<Primitive = f64> + Copy>(a: T) -> Mat3<T> {
    let (s, c) = a.sin_cos();
    let (o, l) = (T::from(0.0), T::from(1.0));
    [[c, -s, o], [s, c, o], [o, o, l]]
}

/// Active rotation about x by angle `a`.
pub fn rot_x<T: DualNum<Primitive = f64> + Copy>(a: T) -> Mat3<T> {
    let (s, c) = a.sin_cos();
    let (o, l) = (T::from(0.0), T::from(1.0));
    [[l, o, o], [o, c, -s], [o, s, c]]
}

/// Active rotation by angle `a` about the unit vector `u` (Rodrigues' formula).
pub fn rot_axis(u: [f64; 3], a: f64) -> Mat3<f64> {
    let (s, c) = a.sin_cos();
    let mut r = [[0.0; 3]; 3];
    let k = super::tensor::hat(u);
    for i in 0..3 {
        for j in 0..3 {
            let kk: f64 = (0..3).map(|m| k[i][m] * k[m][j]).sum();
            r[i][j] = if i == j { 1.0 } else { 0.0 } + s * k[i][j] + (1.0 - c) * kk;
        }
    }
    r
}

pub fn mat_mul<T: DualNum<Primitive = f64> + Copy>(a: &Mat3<T>, b: &Mat3<T>) -> Mat3<T> {
    let mut out = [[T::from(0.0); 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, cell) in row.iter_mut().enumerate() {
            *cell = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    out
}

pub fn transpose<T: Copy>(a: &Mat3<T>) -> Mat3<T> {
    let mut out = *a;
    for (i, row) in out.iter_mut().enumerate() {
        for (j, cell) in row.iter_mut().enumerate() {
            *cell = a[j][i];
        }
    }
    out
}

/// `R = Rz(φ) Rx(θ) Rz(ψ)` over any scalar (dual numbers give Ṙ alongside R).
pub fn euler_zxz<T: DualNum<Primitive = f64> + Copy>(phi: T, theta: T, psi: T) -> Mat3<T> {
    mat_mul(&mat_mul(&rot_z(phi), &rot_x(theta)), &rot_z(psi))
}

/// The axial vector of an antisymmetric matrix A (A x = w × x): `w = (A32, A13, A21)`.
pub fn axial(a: &Mat3<f64>) -> [f64; 3] {
    [a[2][1], a[0][2], a[1][0]]
}

/// R and Ṙ for Euler angles moving at the given rates.
pub fn euler_zxz_with_rate(angles: [f64; 3], rates: [f64; 3]) -> (Mat3<f64>, Mat3<f64>) {
    let d = |x: f64, dx: f64| Dual64::new(x, dx);
    let r = euler_zxz(d(angles[0], rates[0]), d(angles[1], rates[1]), d(angles[2], rates[2]));
    (r.map(|row| row.map(|x| x.re)), r.map(|row| row.map(|x| x.eps)))
}

/// Body-frame angular velocity `(ω1, ω2, ω3)` for z-x-z Euler angles `(φ, θ, ψ)` and their
/// rates `(φ̇, θ̇, ψ̇)`: the axial vector of `Rᵀ Ṙ`.
pub fn body_angular_velocity(angles: [f64; 3], rates: [f64; 3]) -> [f64; 3] {
    let (r, rdot) = euler_zxz_with_rate(angles, rates);
    let omega = mat_mul(&transpose(&r), &rdot);
    axial(&omega)
}

/// Lab-frame angular velocity: the axial vector of `Ṙ Rᵀ`.
pub fn lab_angular_velocity(angles: [f64; 3], rates: [f64; 3]) -> [f64; 3] {
    let (r, rdot) = euler_zxz_with_rate(angles, rates);
    axial(&mat_mul(&rdot, &transpose(&r)))
}

/// Rotation angle from the trace, `Tr R = 1 + 2 cos ψ`, clamped against rounding.
pub fn rotation_angle(r: &Mat3<f64>) -> f64 {
    ((r[0][0] + r[1][1] + r[2][2] - 1.0) / 2.0).clamp(-1.0, 1.0).acos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    fn max_abs_diff(a: &Mat3<f64>, b: &Mat3<f64>) -> f64 {
        let mut m: f64 = 0.0;
        for i in 0..3 {
            for j in 0..3 {
                m = m.max((a[i][j] - b[i][j]).abs());
            }
        }
        m
    }

    #[test]
    fn body_omega_matches_the_component_formulas() {
        let mut r = SplitMix64::from_text("euler-omega");
        for _ in 0..1000 {
            let a = [r.uniform(-3.0, 3.0), r.uniform(0.0, 3.1), r.uniform(-3.0, 3.0)];
            let d = [r.uniform(-5.0, 5.0), r.uniform(-5.0, 5.0), r.uniform(-5.0, 5.0)];
            let w = body_angular_velocity(a, d);
            let (ph, th, ps) = (a[0], a[1], a[2]);
            let (dph, dth, dps) = (d[0], d[1], d[2]);
            let expect = [
                dth * ps.cos() + dph * th.sin() * ps.sin(),
                -dth * ps.sin() + dph * th.sin() * ps.cos(),
                dps + dph * th.cos(),
            ];
            let _ = ph;
            for i in 0..3 {
                assert!((w[i] - expect[i]).abs() < 1e-13, "component {i}");
            }
            // |ω| is the same in body and lab frames.
            let wl = lab_angular_velocity(a, d);
            let n = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            assert!((n(w) - n(wl)).abs() < 1e-12);
        }
    }

    #[test]
    fn rt_rdot_is_antisymmetric_and_r_is_orthogonal() {
        let (r, rd) = euler_zxz_with_rate([0.3, 1.1, -0.7], [1.0, -2.0, 0.5]);
        let rtr = mat_mul(&transpose(&r), &r);
        let id = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        assert!(max_abs_diff(&rtr, &id) < 1e-15);
        let om = mat_mul(&transpose(&r), &rd);
        let omt = transpose(&om);
        assert!(om.iter().flatten().zip(omt.iter().flatten()).all(|(a, b)| (a + b).abs() < 1e-15));
    }

    #[test]
    fn composition_identity_and_rodrigues() {
        // R3(ψ) RN(θ) RZ(φ) = RZ(φ) RX(θ) RZ(ψ): rotations about the moved axes in reverse order.
        let (ph, th, ps) = (0.4, 1.2, -0.9);
        let rz = rot_axis([0.0, 0.0, 1.0], ph);
        let n = [ph.cos(), ph.sin(), 0.0]; // line of nodes after the first rotation
        let rn = rot_axis(n, th);
        let e3 = mat_mul(&rn, &rz);
        let body_z = [e3[0][2], e3[1][2], e3[2][2]];
        let r3 = rot_axis(body_z, ps);
        let lhs = mat_mul(&mat_mul(&r3, &rn), &rz);
        assert!(max_abs_diff(&lhs, &euler_zxz(ph, th, ps)) < 1e-14);
        // Rodrigues agrees with the elementary rotations and the trace gives the angle.
        assert!(max_abs_diff(&rot_axis([0.0, 0.0, 1.0], 0.8), &rot_z(0.8)) < 1e-15);
        assert!(max_abs_diff(&rot_axis([1.0, 0.0, 0.0], -0.3), &rot_x(-0.3)) < 1e-15);
        assert!((rotation_angle(&rot_axis([0.6, 0.0, 0.8], 2.0)) - 2.0).abs() < 1e-14);
        // Rz(π/2) and Rx(π/2) do not commute.
        let h = std::f64::consts::FRAC_PI_2;
        let (a, b) = (mat_mul(&rot_z(h), &rot_x(h)), mat_mul(&rot_x(h), &rot_z(h)));
        assert!(max_abs_diff(&a, &b) > 0.5);
    }
}
