//! The orientation of a torque-free rigid body, integrated together with its angular velocity.
//!
//! The state is `(ω1, ω2, ω3, w, x, y, z)`: the body-frame angular velocity, driven by Euler's
//! equations, and the quaternion `q` of the lab-from-body rotation R. The notes' kinematics
//! `Rᵀ Ṙ = [ω]×` (ω in the body frame, section 12.2's hat map) reads `q̇ = ½ q ω` with ω as
//! a pure quaternion. That flow keeps ‖q‖ = 1; an integrator keeps it only to its tolerance,
//! so R is always read from `q/‖q‖` (which is what [`Quaternion::rotate`] does) and callers
//! may renormalise between integrations with [`renormalised`].

use super::CoreError;
use crate::physics::ode::State;
use crate::physics::quaternion::Quaternion;
use crate::physics::rigid_body::{Moments, euler_rhs};

/// The state for a body-frame angular velocity and an orientation.
pub fn state(omega_body: [f64; 3], q: Quaternion) -> State<7> {
    let [w1, w2, w3] = omega_body;
    [w1, w2, w3, q.w, q.x, q.y, q.z]
}

/// The body-frame angular velocity of a state.
pub fn body_omega(y: &State<7>) -> [f64; 3] {
    [y[0], y[1], y[2]]
}

/// The (not necessarily normalised) orientation quaternion of a state.
pub fn orientation(y: &State<7>) -> Quaternion {
    Quaternion::new(y[3], y[4], y[5], y[6])
}

/// The right-hand side: Euler's equations for ω and `q̇ = ½ q ω`.
pub fn attitude_rhs(m: Moments, y: &State<7>) -> State<7> {
    let w = body_omega(y);
    let dw = euler_rhs(m, w);
    let dq = (orientation(y) * Quaternion::pure(w)).scale(0.5);
    [dw[0], dw[1], dw[2], dq.w, dq.x, dq.y, dq.z]
}

/// The angular momentum in the lab frame, `R (I ω)`; constant for the free body.
pub fn lab_angular_momentum(m: Moments, y: &State<7>) -> Result<[f64; 3], CoreError> {
    let w = body_omega(y);
    orientation(y).rotate([m.0[0] * w[0], m.0[1] * w[1], m.0[2] * w[2]])
}

/// The same state with its quaternion scaled back to unit length.
pub fn renormalised(y: &State<7>) -> Result<State<7>, CoreError> {
    Ok(state(body_omega(y), orientation(y).normalized()?))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::ode::{Tolerances, dopri5};
    use crate::physics::rotation::{Mat3, mat_mul, transpose};
    use crate::physics::tensor::hat;
    use crate::rng::SplitMix64;

    #[test]
    fn quaternion_kinematics_give_rt_rdot_equal_to_hat_omega() {
        // Central difference of R(q(t)) along q̇ = ½ q ω: Rᵀ Ṙ = [ω]× to O(h²) ≈ 1e-10
        // (h = 1e-5, third derivatives O(1); rounding ε/h ≈ 1e-11); tolerance 1e-9.
        let mut r = SplitMix64::from_text("attitude-kinematics");
        let m = Moments([1.0, 2.0, 3.0]);
        for _ in 0..100 {
            let q = Quaternion::new(r.uniform(-1.0, 1.0), r.uniform(-1.0, 1.0), r.uniform(-1.0, 1.0), 0.5);
            let q = q.normalized().unwrap();
            let w = [r.uniform(-2.0, 2.0), r.uniform(-2.0, 2.0), r.uniform(-2.0, 2.0)];
            let y = state(w, q);
            let dy = attitude_rhs(m, &y);
            let h = 1e-5;
            let at =
                |s: f64| -> Mat3<f64> { orientation(&std::array::from_fn(|i| y[i] + s * dy[i])).to_matrix().unwrap() };
            let (plus, minus, r0) = (at(h), at(-h), q.to_matrix().unwrap());
            let rdot: Mat3<f64> =
                std::array::from_fn(|i| std::array::from_fn(|j| (plus[i][j] - minus[i][j]) / (2.0 * h)));
            let omega = mat_mul(&transpose(&r0), &rdot);
            let want = hat(w);
            for i in 0..3 {
                for j in 0..3 {
                    assert!((omega[i][j] - want[i][j]).abs() < 1e-9, "{omega:?} vs {want:?}");
                }
            }
        }
    }

    #[test]
    fn lab_angular_momentum_is_constant_for_an_asymmetric_body() {
        // dopri5 at 1e-12 over 20 time units: J drifts by about the tolerance times the
        // number of steps; 1e-10 relative.
        let m = Moments([1.0, 2.0, 3.5]);
        let y0 = state([0.3, -1.0, 0.7], Quaternion::ONE);
        let tol = Tolerances { rtol: 1e-12, atol: 1e-14, ..Tolerances::default() };
        let sol = dopri5(|_, y: &State<7>| attitude_rhs(m, y), 0.0, y0, 20.0, tol).unwrap();
        let j0 = lab_angular_momentum(m, &y0).unwrap();
        let n0 = (j0[0] * j0[0] + j0[1] * j0[1] + j0[2] * j0[2]).sqrt();
        let mut worst: f64 = 0.0;
        for y in &sol.y {
            let j = lab_angular_momentum(m, y).unwrap();
            worst = worst.max((0..3).map(|i| (j[i] - j0[i]).abs()).fold(0.0, f64::max) / n0);
        }
        println!("max |ΔJ_lab|/|J| = {worst:e} over {} steps", sol.t.len());
        assert!(worst < 1e-10);
        let end = renormalised(sol.y.last().unwrap()).unwrap();
        assert!((orientation(&end).norm() - 1.0).abs() < 1e-15);
    }
}
