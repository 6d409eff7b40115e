//! Symmetric tops (`I1 = I2`): the free top, measured from a simulation, and the stability
//! of the sleeping heavy top, decided from the eigenvalues of its linearisation.
//!
//! Free top (12.8–12.9): Euler's equations are integrated together with the orientation
//! (quaternion kinematics, [`crate::physics::attitude`]) and the motion is *measured*: how fast the
//! lab-frame symmetry axis `R e3` circles the fixed angular momentum J, how fast the body
//! turns about e3, and the angle between e3 and J. The closed forms of Theorems 12.20–12.22
//! appear only in the tests.
//!
//! Heavy top (12.10): with the tip fixed, `dJ/dt = ℓ a × (−m g Z)` for the symmetry axis a,
//! `J = I1 a × ȧ + I3 ω3 a` and the spin ω3 conserved. Solved for ä this is regular at the
//! upright position in the coordinates `(a_x, a_y)`; its Jacobian there (by dual numbers)
//! gives a first-order 4×4 system whose eigenvalues decide stability. The criterion
//! `(I3 ω3)² > 4 I1 m g ℓ` (eq. 12.17) appears only in the tests.

use super::CoreError;
use crate::physics::attitude::{attitude_rhs, body_omega, lab_angular_momentum, orientation, renormalised, state};
use crate::physics::crossing::locate_crossing;
use crate::physics::ode::{State, Tolerances, dopri5};
use crate::physics::quaternion::Quaternion;
use crate::physics::rigid_body::Moments;
use nalgebra::{Complex, Matrix4};
use num_dual::{Dual64, DualNum};
use std::f64::consts::PI;

/// Whole turns of the symmetry axis about J over which the rates are averaged.
const TURNS: f64 = 3.0;

/// Integration chunk, in units of `1/|ω|` (about two turns of the body).
const CHUNK: f64 = 4.0 * PI;

/// Accepted steps allowed in one measurement before giving up.
const MAX_STEPS: usize = 2_000_000;

/// The least `sin θ` (θ the angle between e3 and J) for which the precession is measured.
/// The axis circles J on a cone of radius sin θ; its small transverse components are
/// followed to relative accuracy while they exceed the absolute tolerance 1e-14 (measured:
/// rates exact to 1e-14 down to sin θ = 2e-13), below which the azimuth becomes noise, and at
/// θ = 0 it is undefined. 1e-10 keeps a wide margin.
const MIN_SIN_CONE: f64 = 1e-10;

/// Integration tolerances in the scaled variables (|ω| = 1, I1 = 1): every state component
/// is O(1).
const TOL: Tolerances = Tolerances { rtol: 1e-12, atol: 1e-14, max_step: f64::INFINITY, max_steps: 1_000_000 };

/// Measured motion of a free symmetric top.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeTop {
    /// Rate (rad per unit of time, as ω) at which the lab-frame symmetry axis `R e3` turns
    /// about J, positive in the right-handed sense about J: the notes' φ̇ in a lab frame with
    /// Z ∥ J.
    pub precession_rate: f64,
    /// The notes' ψ̇ for that lab frame: the rate of ψ, where the body components of J/|J| are
    /// `(sin θ sin ψ, sin θ cos ψ, cos θ)`. Seen from the body, ω and J circle e3 at −ψ̇
    /// (counter-clockwise about e3 positive).
    pub body_rate: f64,
    /// The angle θ (rad) between the symmetry axis e3 and J, in [0, π].
    pub cone_angle: f64,
}

/// An angle tracked continuously from its values in (−π, π], assuming each new value is
/// within π of the previous one.
#[derive(Debug, Clone, Copy)]
struct Unwrapped {
    total: f64,
    last: f64,
}

impl Unwrapped {
    fn new(angle: f64) -> Self {
        Self { total: 0.0, last: angle }
    }

    /// The accumulated angle if the next value were `angle`.
    fn peek(&self, angle: f64) -> f64 {
        let d = angle - self.last;
        self.total + (d + PI).rem_euclid(2.0 * PI) - PI
    }

    fn advance(&mut self, angle: f64) {
        self.total = self.peek(angle);
        self.last = angle;
    }
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross<T: DualNum<Primitive = f64> + Copy>(a: [T; 3], b: [T; 3]) -> [T; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt();
    a.map(|x| x / n)
}

/// Measures the motion of a free symmetric top with moments `I1 = I2 = i1`, `I3 = i3`,
/// starting with body-frame angular velocity `omega_body`: integrates Euler's equations and
/// the orientation over three whole turns of the symmetry axis about J and returns the
/// averaged rates and the cone angle at the end.
///
/// `i1 = i3` (a spherical top) is allowed: the marked axis e3 then turns rigidly with the body.
/// `I3 ≤ 2 I1`, true of every real body, is not required. Err for non-positive or non-finite
/// moments, a non-finite or zero ω, and for J within 1e-10 rad of ±e3 (sin θ < 1e-10),
/// where the axis hardly moves.
pub fn free_top(i1: f64, i3: f64, omega_body: [f64; 3]) -> Result<FreeTop, CoreError> {
    simulate(i1, i3, omega_body, |_| {})
}

/// [`free_top`], calling `observe` with every accepted state of the scaled integration
/// (`|ω| = 1`, `I1 = 1`, time in units of `1/|ω|`).
fn simulate(i1: f64, i3: f64, omega_body: [f64; 3], mut observe: impl FnMut(&State<7>)) -> Result<FreeTop, CoreError> {
    if !(i1.is_finite() && i1 > 0.0 && i3.is_finite() && i3 > 0.0) {
        return Err(CoreError::Domain(format!("the moments I1 = {i1}, I3 = {i3} must be positive and finite")));
    }
    let speed = Quaternion::pure(omega_body).norm(); // |ω| without overflow
    if !(speed.is_finite() && speed > 0.0) {
        return Err(CoreError::Domain(format!("ω = {omega_body:?} must be finite and non-zero")));
    }
    // Euler's equations are homogeneous in ω and in the moments: scale both out.
    let ratio = i3 / i1;
    if !(ratio.is_finite() && ratio > 0.0) {
        return Err(CoreError::Domain(format!("the ratio I3/I1 = {i3}/{i1} is not representable")));
    }
    let m = Moments([1.0, 1.0, ratio]);
    let w0 = omega_body.map(|x| x / speed);
    let y0 = state(w0, Quaternion::ONE);
    let j_lab = lab_angular_momentum(m, &y0)?;
    let j_hat = unit(j_lab);
    let sin_cone = dot(cross([0.0, 0.0, 1.0], j_hat), cross([0.0, 0.0, 1.0], j_hat)).sqrt();
    if sin_cone < MIN_SIN_CONE {
        return Err(CoreError::Domain(format!(
            "for ω = {omega_body:?} the angular momentum is within {sin_cone:.1e} rad of the symmetry axis: \
             the axis hardly moves and its precession cannot be measured"
        )));
    }
    // A right-handed basis (u, v, Ĵ): the azimuth of R e3 about J is atan2(a·v, a·u).
    let least = (0..3).min_by(|&a, &b| j_hat[a].abs().total_cmp(&j_hat[b].abs())).unwrap_or(0);
    let mut e = [0.0; 3];
    e[least] = 1.0;
    let u = unit(cross(j_hat, e));
    let v = cross(j_hat, u);
    let azimuth = |y: &State<7>| -> Result<f64, CoreError> {
        let a = orientation(y).rotate([0.0, 0.0, 1.0])?;
        Ok(dot(a, v).atan2(dot(a, u)))
    };
    // ψ from the body components of J = I ω (I1 = I2 = 1 here): J1 : J2 = sin ψ : cos ψ.
    let spin_angle = |y: &State<7>| {
        let w = body_omega(y);
        w[0].atan2(w[1])
    };
    let f = move |_: f64, y: &State<7>| attitude_rhs(m, y);
    let target = 2.0 * PI * TURNS;
    let (mut t, mut y) = (0.0, y0);
    let mut precession = Unwrapped::new(azimuth(&y0)?);
    let mut spin = Unwrapped::new(spin_angle(&y0));
    let mut steps = 0;
    observe(&y0);
    while steps < MAX_STEPS {
        let traj = dopri5(f, t, y, t + CHUNK, TOL)?;
        steps += traj.t.len() - 1;
        for k in 1..traj.t.len() {
            let yk = traj.y[k];
            let swept = precession.peek(azimuth(&yk)?);
            if swept.abs() >= target {
                // Pin down the time of the last whole turn by re-integrating from step k − 1.
                let before = precession;
                let g = |s: &State<7>| azimuth(s).map_or(f64::NAN, |a| before.peek(a).abs() - target);
                let (tc, yc) = locate_crossing(&f, &g, (traj.t[k - 1], traj.y[k - 1]), traj.t[k], TOL)?;
                observe(&yc);
                let a = orientation(&yc).rotate([0.0, 0.0, 1.0])?;
                let along = dot(a, j_hat);
                let across = cross(a, j_hat);
                return Ok(FreeTop {
                    precession_rate: target.copysign(swept) / tc * speed,
                    body_rate: spin.peek(spin_angle(&yc)) / tc * speed,
                    cone_angle: dot(across, across).sqrt().atan2(along),
                });
            }
            observe(&yk);
            precession.advance(azimuth(&yk)?);
            spin.advance(spin_angle(&yk));
        }
        t = traj.t[traj.t.len() - 1];
        y = renormalised(&traj.y[traj.y.len() - 1])?;
    }
    Err(CoreError::NoConvergence(format!(
        "the symmetry axis did not complete {TURNS} turns about J within {MAX_STEPS} steps"
    )))
}

/// Parameters of the heavy top's equation of motion `ä = −|ȧ|² a + s a × ȧ + γ ((a·Z) a − Z)`
/// for the unit symmetry axis a: spin `s = I3 ω3 / I1` and gravity `γ = m g ℓ / I1`.
#[derive(Debug, Clone, Copy)]
struct HeavyTop {
    spin: f64,
    gravity: f64,
}

/// The heavy top's first-order system in the coordinates `(a_x, a_y, ȧ_x, ȧ_y)` (Z up, tip
/// at the origin), regular where `a_z > 0`. From `I1 a × ä + I3 ω3 ȧ = −m g ℓ a × Z`, crossed
/// with a, using `|a| = 1` (so `a·ä = −|ȧ|²`).
fn heavy_top_rhs<T: DualNum<Primitive = f64> + Copy>(p: HeavyTop, u: [T; 4]) -> [T; 4] {
    let [x, y, vx, vy] = u;
    let one = T::from(1.0);
    let z = (one - x * x - y * y).sqrt();
    let vz = -(x * vx + y * vy) / z;
    let a = [x, y, z];
    let adot = [vx, vy, vz];
    let speed2 = vx * vx + vy * vy + vz * vz;
    let twist = cross(a, adot);
    let acc = |i: usize| {
        let down = if i == 2 { one } else { T::from(0.0) };
        -speed2 * a[i] + twist[i] * p.spin + (z * a[i] - down) * p.gravity
    };
    [vx, vy, acc(0), acc(1)]
}

/// Iterations the Schur decomposition may take; a 4×4 needs a handful.
const MAX_SCHUR_ITERATIONS: usize = 1000;

/// Imaginary shifts, as fractions of the largest entry, tried in [`eigenvalues`].
const SHIFTS: [f64; 3] = [0.37, 1.0, 0.61];

/// The eigenvalues (in units of 1/time, as ω3) of the heavy symmetric top linearised about
/// the upright sleeping state: moments `I1 = I2 = i1`, `I3 = i3`, mass `m`, gravity `g`,
/// centre of mass at `l` above the tip, spin `omega3` about the vertical. Err unless all of
/// `i1, i3, m, g, l` are positive and finite and `omega3` is finite.
pub fn sleeping_top_eigenvalues(
    i1: f64,
    i3: f64,
    m: f64,
    g: f64,
    l: f64,
    omega3: f64,
) -> Result<[Complex<f64>; 4], CoreError> {
    let (eig, tau) = scaled_eigenvalues(i1, i3, m, g, l, omega3)?;
    Ok(eig.map(|z| z / tau))
}

/// Whether the sleeping heavy top (see [`sleeping_top_eigenvalues`]) is linearly stable: every
/// eigenvalue on the imaginary axis, `|Re λ| ≤ 1e-7 max(1, |λ|)` in units of `1/τ`,
/// `τ = √(I1/(m g ℓ))`. Rounding moves a double eigenvalue (at the threshold of stability)
/// by about √ε ≈ 1e-8, while an unstable pair at relative distance μ below the threshold has
/// `Re λ = √μ`: decisions are reliable for μ above about 1e-14. The upright top without spin
/// is unstable.
pub fn sleeping_top_stable(i1: f64, i3: f64, m: f64, g: f64, l: f64, omega3: f64) -> Result<bool, CoreError> {
    let (eig, _) = scaled_eigenvalues(i1, i3, m, g, l, omega3)?;
    let scale = eig.iter().map(|z| z.norm()).fold(1.0, f64::max);
    Ok(eig.iter().all(|z| z.re.abs() <= 1e-7 * scale))
}

/// The eigenvalues of the linearised heavy top in units of `1/τ`, `τ = √(I1/(m g ℓ))`, and τ.
/// In those units γ = 1 and the matrix entries are O(1 + |s|).
fn scaled_eigenvalues(
    i1: f64,
    i3: f64,
    m: f64,
    g: f64,
    l: f64,
    omega3: f64,
) -> Result<([Complex<f64>; 4], f64), CoreError> {
    for (name, value) in [("I1", i1), ("I3", i3), ("m", m), ("g", g), ("ℓ", l)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(CoreError::Domain(format!("{name} = {value} must be positive and finite")));
        }
    }
    if !omega3.is_finite() {
        return Err(CoreError::Domain(format!("ω3 = {omega3} must be finite")));
    }
    let tau = (i1 / m / g / l).sqrt();
    let spin = i3 / i1 * omega3 * tau;
    if !(tau.is_finite() && tau > 0.0 && spin.is_finite()) {
        return Err(CoreError::Domain(format!(
            "the time scale √(I1/(m g ℓ)) = {tau:e} or the scaled spin {spin:e} is not representable"
        )));
    }
    let p = HeavyTop { spin, gravity: 1.0 };
    let mut jac = Matrix4::zeros();
    for col in 0..4 {
        let seeded: [Dual64; 4] = std::array::from_fn(|i| Dual64::new(0.0, if i == col { 1.0 } else { 0.0 }));
        let f = heavy_top_rhs(p, seeded);
        for (row, fi) in f.iter().enumerate() {
            jac[(row, col)] = fi.eps;
        }
    }
    Ok((eigenvalues(&jac)?, tau))
}

/// The eigenvalues of a real 4×4 matrix, by nalgebra's Schur decomposition of `A + i c 1`.
///
/// nalgebra's double-shift QR has no exceptional shifts. On the heavy top's real matrix it
/// stalls for slow spins (scaled spin |s| ≲ 0.28, about 3% of spins in [−8, 8]), where the
/// spectrum `±λ, ±λ̄` is symmetric about both axes; a real shift keeps that symmetry, an
/// imaginary one breaks it. In a sweep of 4·10⁵ spins over 25 decades the first of
/// [`SHIFTS`] never stalled; the others are fallbacks (0.5 and 0.62 alone stalled once or
/// twice).
fn eigenvalues(a: &Matrix4<f64>) -> Result<[Complex<f64>; 4], CoreError> {
    if a.iter().any(|x| !x.is_finite()) {
        return Err(CoreError::Domain("the linearised equations are not finite".into()));
    }
    let scale = a.amax().max(1.0);
    for factor in SHIFTS {
        let shift = Complex::new(0.0, factor * scale);
        let shifted = a.map(Complex::from) + Matrix4::identity() * shift;
        if let Some(schur) = nalgebra::linalg::Schur::try_new(shifted, f64::EPSILON, MAX_SCHUR_ITERATIONS) {
            let t = schur.unpack().1;
            return Ok(std::array::from_fn(|k| t[(k, k)] - shift));
        }
    }
    Err(CoreError::NoConvergence("eigenvalues of the linearised heavy top".into()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    fn norm(a: [f64; 3]) -> f64 {
        dot(a, a).sqrt()
    }

    /// Random moments `(I1, I3)` of a physical symmetric top (`I3 ≤ 2 I1`), and a random ω
    /// whose transverse part is at least 1e-2 of its length.
    fn random_top(r: &mut SplitMix64) -> (f64, f64, [f64; 3]) {
        let i1 = r.uniform(0.2, 5.0);
        let i3 = i1 * r.uniform(0.05, 2.0);
        loop {
            let s = r.uniform(0.1, 10.0);
            let w = [s * r.uniform(-1.0, 1.0), s * r.uniform(-1.0, 1.0), s * r.uniform(-1.0, 1.0)];
            if w[0].hypot(w[1]) > 1e-2 * norm(w) {
                return (i1, i3, w);
            }
        }
    }

    #[test]
    fn the_free_top_matches_theorems_12_20_to_12_22() {
        // Closed forms, with J = (I1 ω1, I1 ω2, I3 ω3) in the body frame:
        //   φ̇ = |J|/I1 (the notes print |J|/I2, the same here), ψ̇ = (1 − I3/I1) ω3,
        //   cos θ = J3/|J| = I3 ω3/|J|.
        // The rates are swept angles (6π or ψ̇ t) over a located time, integrated at 1e-12:
        // tolerance 1e-9 relative for φ̇ and θ, 1e-9 |ω| absolute for ψ̇ (which can be near 0).
        let mut r = SplitMix64::from_text("free-symmetric-top");
        let (mut e_phi, mut e_psi, mut e_theta): (f64, f64, f64) = (0.0, 0.0, 0.0);
        for _ in 0..150 {
            let (i1, i3, w) = random_top(&mut r);
            let top = free_top(i1, i3, w).unwrap();
            let j = [i1 * w[0], i1 * w[1], i3 * w[2]];
            let phi_dot = norm(j) / i1;
            let psi_dot = (1.0 - i3 / i1) * w[2];
            let theta = (j[2] / norm(j)).acos();
            e_phi = e_phi.max((top.precession_rate - phi_dot).abs() / phi_dot);
            e_psi = e_psi.max((top.body_rate - psi_dot).abs() / norm(w));
            e_theta = e_theta.max((top.cone_angle - theta).abs() / theta.max(1e-300));
        }
        println!("free top: max relative error φ̇ {e_phi:e}, ψ̇ (of |ω|) {e_psi:e}, θ {e_theta:e}");
        assert!(e_phi < 1e-9 && e_psi < 1e-9 && e_theta < 1e-9);
    }

    #[test]
    fn seen_from_the_body_omega_circles_e3_at_minus_the_body_rate() {
        // Euler's equations alone, without the orientation: the angle of (ω1, ω2) advances at
        // (I3/I1 − 1) ω3 = −ψ̇. Measured over t = 20/|ω| at 1e-12; tolerance 1e-9 |ω|.
        let mut r = SplitMix64::from_text("free-top-body-frame");
        for _ in 0..20 {
            let (i1, i3, w) = random_top(&mut r);
            let m = Moments([i1, i1, i3]);
            let t1 = 20.0 / norm(w);
            let tol = Tolerances { rtol: 1e-12, atol: 1e-14 * norm(w), ..Tolerances::default() };
            let sol = dopri5(|_, y: &State<3>| crate::physics::rigid_body::euler_rhs(m, *y), 0.0, w, t1, tol).unwrap();
            let mut angle = Unwrapped::new(w[1].atan2(w[0]));
            for y in &sol.y {
                angle.advance(y[1].atan2(y[0]));
            }
            let body_frame_rate = angle.total / t1;
            let top = free_top(i1, i3, w).unwrap();
            assert!((body_frame_rate + top.body_rate).abs() < 1e-9 * norm(w), "{body_frame_rate} {top:?}");
        }
    }

    #[test]
    fn lab_angular_momentum_and_the_cone_stay_fixed() {
        // Along the integration (scaled to |ω| = 1): J_lab constant to 1e-10 relative, the
        // angle between R e3 and J constant to 1e-10 rad, and ‖q‖ = 1 to 1e-10.
        let mut r = SplitMix64::from_text("free-top-invariants");
        let mut worst: f64 = 0.0;
        for _ in 0..20 {
            let (i1, i3, w) = random_top(&mut r);
            let m = Moments([1.0, 1.0, i3 / i1]);
            let speed = norm(w);
            let j0 = [w[0] / speed, w[1] / speed, i3 / i1 * w[2] / speed];
            let cos0 = j0[2] / norm(j0);
            simulate(i1, i3, w, |y| {
                let j = lab_angular_momentum(m, y).unwrap();
                let a = orientation(y).rotate([0.0, 0.0, 1.0]).unwrap();
                let dj = norm([j[0] - j0[0], j[1] - j0[1], j[2] - j0[2]]) / norm(j0);
                let dcos = (dot(a, j0) / norm(j0) - cos0).abs();
                let dq = (orientation(y).norm() - 1.0).abs();
                worst = worst.max(dj).max(dcos).max(dq);
            })
            .unwrap();
        }
        println!("free top: max drift of J_lab, cos θ, ‖q‖ {worst:e}");
        assert!(worst < 1e-10);
    }

    #[test]
    fn free_top_edge_cases() {
        // Spherical top: e3 turns rigidly about J = I ω at |ω|; no body rate.
        let w = [0.6, 0.0, 0.8];
        let top = free_top(2.0, 2.0, w).unwrap();
        assert!((top.precession_rate - 1.0).abs() < 1e-9 && top.body_rate.abs() < 1e-12, "{top:?}");
        assert!((top.cone_angle - 0.8f64.acos()).abs() < 1e-9);
        // ω3 = 0: J ⊥ e3, θ = π/2, ψ̇ = 0.
        let top = free_top(1.0, 1.5, [0.0, 2.0, 0.0]).unwrap();
        assert!((top.cone_angle - PI / 2.0).abs() < 1e-9 && top.body_rate.abs() < 1e-12, "{top:?}");
        assert!((top.precession_rate - 2.0).abs() < 1e-9);
        // Negative ω3: θ > π/2, ψ̇ changes sign, φ̇ stays positive.
        let top = free_top(1.0, 0.5, [0.3, 0.4, -2.0]).unwrap();
        assert!(top.cone_angle > PI / 2.0 && top.body_rate < 0.0 && top.precession_rate > 0.0);
        // Close to the refused limit (sin θ = 2e-9, e3 nearly antiparallel to J): still exact.
        let top = free_top(1.0, 0.5, [6e-10, -8e-10, -1.0]).unwrap();
        let (want, theta) = ((1e-18f64 + 0.25).sqrt(), PI - 2e-9f64.atan());
        let (e_rate, e_angle) = ((top.precession_rate - want).abs() / want, (top.cone_angle - theta).abs() / theta);
        println!("free top at sin θ = 2e-9: relative errors φ̇ {e_rate:e}, θ {e_angle:e}");
        assert!(e_rate < 1e-12 && e_angle < 1e-12 && (top.body_rate + 0.5).abs() < 1e-12, "{top:?}");
        // Units: the rates scale with |ω|, the angle does not.
        let (a, b) = (free_top(1.0, 0.5, [0.3, 0.4, 2.0]).unwrap(), free_top(1.0, 0.5, [3e3, 4e3, 2e4]).unwrap());
        assert!(
            (b.precession_rate / a.precession_rate - 1e4).abs() < 1e-5 && (a.cone_angle - b.cone_angle).abs() < 1e-9
        );
        for bad in [
            free_top(0.0, 1.0, [1.0, 0.0, 0.0]),
            free_top(1.0, -1.0, [1.0, 0.0, 0.0]),
            free_top(f64::NAN, 1.0, [1.0, 0.0, 0.0]),
            free_top(1.0, 1.0, [0.0; 3]),
            free_top(1.0, 1.0, [f64::INFINITY, 0.0, 0.0]),
            free_top(1.0, 2.0, [0.0, 0.0, 1.0]),
            free_top(1.0, 2.0, [1e-11, 0.0, 1.0]),
            free_top(1e-300, 1e300, [1.0, 0.0, 1.0]),
        ] {
            assert!(matches!(bad, Err(CoreError::Domain(_))), "{bad:?}");
        }
    }

    /// The closed-form eigenvalues `i (p ± √(p² − 4 I1 m g ℓ)) / (2 I1)`, p = I3 ω3, and their
    /// complex conjugates (from `I1 z̈ = m g ℓ z + i p ż` for z = a_x + i a_y).
    fn closed_eigenvalues(i1: f64, i3: f64, mgl: f64, omega3: f64) -> Vec<Complex<f64>> {
        let p = i3 * omega3;
        let disc = Complex::from(p * p - 4.0 * i1 * mgl).sqrt();
        let i = Complex::new(0.0, 1.0);
        let roots = [(i * p + i * disc) / (2.0 * i1), (i * p - i * disc) / (2.0 * i1)];
        roots.iter().flat_map(|z| [*z, z.conj()]).collect()
    }

    fn random_heavy_top(r: &mut SplitMix64) -> (f64, f64, f64, f64, f64) {
        let scale = 10f64.powf(r.uniform(-3.0, 3.0));
        (
            r.uniform(0.1, 5.0) * scale,
            r.uniform(0.1, 5.0) * scale,
            r.uniform(0.1, 5.0),
            r.uniform(1.0, 20.0),
            r.uniform(0.01, 1.0),
        )
    }

    #[test]
    fn linearised_heavy_top_has_the_closed_form_eigenvalues() {
        // Away from the threshold (|ratio − 1| > 1e-2, where the eigenvalues are simple and
        // separated by ≥ 0.1 of their size), the Schur eigenvalues match to 1e-12 relative.
        let mut r = SplitMix64::from_text("heavy-top-eigenvalues");
        let mut worst: f64 = 0.0;
        for _ in 0..300 {
            let (i1, i3, m, g, l) = random_heavy_top(&mut r);
            let critical = (4.0 * i1 * m * g * l).sqrt() / i3;
            let omega3 = critical * r.uniform(-3.0, 3.0);
            if ((omega3 / critical).abs() - 1.0).abs() < 1e-2 {
                continue;
            }
            let got = sleeping_top_eigenvalues(i1, i3, m, g, l, omega3).unwrap();
            let want = closed_eigenvalues(i1, i3, m * g * l, omega3);
            let size = want.iter().map(|z| z.norm()).fold(0.0, f64::max);
            for z in &got {
                let nearest = want.iter().map(|w| (z - w).norm()).fold(f64::INFINITY, f64::min);
                worst = worst.max(nearest / size);
            }
        }
        println!("heavy top: max relative eigenvalue error {worst:e}");
        assert!(worst < 1e-12);
    }

    #[test]
    fn the_eigenvalues_converge_for_every_spin() {
        // The plain real Schur decomposition stalls for slow spins (see `eigenvalues`): sweep
        // the scaled spin over the stalling band and 24 decades; the closed form to 1e-12 of
        // the largest eigenvalue away from the threshold |s| = 2.
        let mut worst: f64 = 0.0;
        for k in 0..1000 {
            let s = if k < 500 {
                -0.3 + 0.6 * (k as f64 + 0.5) / 500.0
            } else {
                10f64.powf(-12.0 + 0.048 * (k - 500) as f64)
            };
            let eig = sleeping_top_eigenvalues(1.0, 1.0, 1.0, 1.0, 1.0, s).unwrap();
            if (s.abs() - 2.0).abs() > 1e-2 {
                let want = closed_eigenvalues(1.0, 1.0, 1.0, s);
                let size = want.iter().map(|z| z.norm()).fold(0.0, f64::max);
                for z in &eig {
                    worst = worst.max(want.iter().map(|w| (z - w).norm()).fold(f64::INFINITY, f64::min) / size);
                }
            }
        }
        println!("heavy top spin sweep: max relative eigenvalue error {worst:e}");
        assert!(worst < 1e-12);
    }

    #[test]
    fn sleeping_top_is_stable_iff_it_spins_fast_enough() {
        // (I3 ω3)² > 4 I1 m g ℓ (eq. 12.17, p_ψ = I3 ω3), checked at random parameters with
        // the ratio (I3 ω3)²/(4 I1 m g ℓ) drawn away from 1 (relative margin ≥ 1e-6) and at
        // ratios exactly 1 ± 1e-6.
        let mut r = SplitMix64::from_text("sleeping-top");
        let (mut stable, mut unstable) = (0, 0);
        for n in 0..360 {
            let (i1, i3, m, g, l) = random_heavy_top(&mut r);
            let ratio = match n % 3 {
                0 => r.uniform(0.0, 4.0),
                1 => 1.0 + 1e-6,
                _ => 1.0 - 1e-6,
            };
            if (ratio - 1.0).abs() < 1e-6 * (1.0 - 1e-9) {
                continue;
            }
            let sign = if r.next_f64() < 0.5 { -1.0 } else { 1.0 };
            let omega3 = sign * (ratio * 4.0 * i1 * m * g * l).sqrt() / i3;
            let expect = (i3 * omega3).powi(2) > 4.0 * i1 * m * g * l;
            assert_eq!(sleeping_top_stable(i1, i3, m, g, l, omega3).unwrap(), expect, "ratio {ratio}");
            if expect { stable += 1 } else { unstable += 1 }
        }
        assert!(stable > 100 && unstable > 100, "{stable} stable, {unstable} unstable");
        // No spin: unstable, with the inverted-pendulum rate √(m g ℓ / I1).
        assert!(!sleeping_top_stable(1.0, 0.5, 2.0, 9.81, 0.1, 0.0).unwrap());
        let rate =
            sleeping_top_eigenvalues(1.0, 0.5, 2.0, 9.81, 0.1, 0.0).unwrap().iter().map(|z| z.re).fold(0.0, f64::max);
        assert!((rate - (2.0f64 * 9.81 * 0.1).sqrt()).abs() < 1e-12, "{rate}");
        // A very fast top is stable.
        assert!(sleeping_top_stable(1.0, 0.5, 2.0, 9.81, 0.1, 1e9).unwrap());
    }

    #[test]
    fn heavy_top_bad_input_is_an_error() {
        for (i1, i3, m, g, l, w) in [
            (0.0, 1.0, 1.0, 1.0, 1.0, 1.0),
            (1.0, -1.0, 1.0, 1.0, 1.0, 1.0),
            (1.0, 1.0, 0.0, 1.0, 1.0, 1.0),
            (1.0, 1.0, 1.0, -9.8, 1.0, 1.0),
            (1.0, 1.0, 1.0, 1.0, 0.0, 1.0),
            (1.0, 1.0, 1.0, 1.0, f64::NAN, 1.0),
            (1.0, 1.0, 1.0, 1.0, 1.0, f64::INFINITY),
            (1e300, 1.0, 1e-300, 1e-10, 1e-10, 1.0),
            (1.0, 1e300, 1.0, 1.0, 1.0, 1e300),
        ] {
            let e = sleeping_top_stable(i1, i3, m, g, l, w);
            assert!(matches!(e, Err(CoreError::Domain(_))), "{e:?}");
        }
    }
}
