//! Equations of motion of the systems the plots show, as right-hand sides `y′ = f(t, y)`.

/// Simple pendulum, `θ̈ = −ω² sin θ`; state (θ, θ̇).
pub fn pendulum(w2: f64) -> impl Fn(f64, &[f64; 2]) -> [f64; 2] {
    move |_, y| [y[1], -w2 * y[0].sin()]
}

/// Damped oscillator, `q̈ = −ω² q − γ q̇`; state (q, q̇).
pub fn damped_oscillator(w2: f64, gamma: f64) -> impl Fn(f64, &[f64; 2]) -> [f64; 2] {
    move |_, y| [y[1], -w2 * y[0] - gamma * y[1]]
}

/// Pendulum on a pivot driven vertically as `a cos ωt`, angle φ from the upward vertical:
/// `φ̈ = ((g − a ω² cos ωt)/l) sin φ`; state (φ, φ̇).
pub fn kapitza(g: f64, l: f64, a: f64, omega: f64) -> impl Fn(f64, &[f64; 2]) -> [f64; 2] {
    move |t, y| [y[1], (g - a * omega * omega * (omega * t).cos()) / l * y[0].sin()]
}

/// Planar Kepler problem `μ r̈ = −k r/|r|³`; state (x, y, ẋ, ẏ).
pub fn kepler(k: f64, mu: f64) -> impl Fn(f64, &[f64; 4]) -> [f64; 4] {
    move |_, s| {
        let r3 = (s[0] * s[0] + s[1] * s[1]).powf(1.5);
        [s[2], s[3], -k * s[0] / (mu * r3), -k * s[1] / (mu * r3)]
    }
}

/// Double pendulum in absolute angles, masses m1 (upper), m2, rods l1, l2; state
/// (θ1, θ2, θ̇1, θ̇2). Accelerations from the Euler-Lagrange equations `M(θ) θ̈ = F(θ, θ̇)`,
/// solved as a 2×2 system.
pub fn double_pendulum(m1: f64, m2: f64, l1: f64, l2: f64, g: f64) -> impl Fn(f64, &[f64; 4]) -> [f64; 4] {
    move |_, s| {
        let (t1, t2, w1, w2) = (s[0], s[1], s[2], s[3]);
        let (sd, cd) = (t1 - t2).sin_cos();
        let a = (m1 + m2) * l1 * l1;
        let b = m2 * l1 * l2 * cd;
        let d = m2 * l2 * l2;
        let f1 = -m2 * l1 * l2 * sd * w2 * w2 - (m1 + m2) * g * l1 * t1.sin();
        let f2 = m2 * l1 * l2 * sd * w1 * w1 - m2 * g * l2 * t2.sin();
        let det = a * d - b * b;
        [w1, w2, (d * f1 - b * f2) / det, (a * f2 - b * f1) / det]
    }
}

/// Energy of the double pendulum state (for checks).
pub fn double_pendulum_energy(m1: f64, m2: f64, l1: f64, l2: f64, g: f64, s: &[f64; 4]) -> f64 {
    let (t1, t2, w1, w2) = (s[0], s[1], s[2], s[3]);
    let t =
        0.5 * (m1 + m2) * l1 * l1 * w1 * w1 + m2 * l1 * l2 * w1 * w2 * (t1 - t2).cos() + 0.5 * m2 * l2 * l2 * w2 * w2;
    let u = -(m1 + m2) * g * l1 * t1.cos() - m2 * g * l2 * t2.cos();
    t + u
}

/// Complete elliptic integral of the first kind K(k) by the arithmetic-geometric mean.
pub fn elliptic_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0, (1.0 - k * k).sqrt());
    for _ in 0..60 {
        if (a - b).abs() <= 1e-16 * a {
            break;
        }
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    std::f64::consts::PI / (2.0 * a)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::ode::{Tolerances, dopri5};

    #[test]
    fn large_amplitude_period_matches_the_elliptic_integral() {
        // T/T0 = (2/π) K(sin(θ0/2)): 1.3729 at 120°.
        let th0 = 120f64.to_radians();
        let ratio = 2.0 / std::f64::consts::PI * elliptic_k((th0 / 2.0).sin());
        assert!((ratio - 1.3729).abs() < 1e-4, "{ratio}");
        // Integrate a quarter period: θ reaches 0 at T/4.
        let t = 2.0 * std::f64::consts::PI * ratio;
        let sol = dopri5(pendulum(1.0), 0.0, [th0, 0.0], t / 4.0, Tolerances::default()).unwrap();
        assert!(sol.y.last().unwrap()[0].abs() < 1e-8);
        assert!((elliptic_k(0.0) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    }

    #[test]
    fn double_pendulum_conserves_energy_and_matches_the_small_oscillation_limit() {
        let f = double_pendulum(1.0, 1.0, 1.0, 1.0, 9.81);
        let s0 = [2.0, 2.5, 0.0, 0.0];
        let e0 = double_pendulum_energy(1.0, 1.0, 1.0, 1.0, 9.81, &s0);
        let sol = dopri5(&f, 0.0, s0, 20.0, Tolerances::default()).unwrap();
        for s in &sol.y {
            let e = double_pendulum_energy(1.0, 1.0, 1.0, 1.0, 9.81, s);
            assert!((e - e0).abs() < 1e-7 * e0.abs(), "{e} vs {e0}");
        }
        // A tiny slow-mode start (1, √2) stays in that mode: the ratio is kept.
        let eps = 1e-4;
        let s0 = [eps, eps * 2f64.sqrt(), 0.0, 0.0];
        let sol = dopri5(&f, 0.0, s0, 0.3, Tolerances::default()).unwrap();
        let e = sol.y.last().unwrap();
        assert!((e[1] / e[0] - 2f64.sqrt()).abs() < 1e-4, "{}", e[1] / e[0]);
    }

    #[test]
    fn kepler_orbits_close_and_keep_the_runge_lenz_vector() {
        // μ ≠ 1 and k ≠ 1, so a misplaced μ or k in A = p × J − μ k r̂ shows.
        let (k, mu) = (2.3, 1.7);
        let f = kepler(k, mu);
        let (r0, v0) = (0.5, 1.9); // bound: E = μv²/2 − k/r = −1.53
        let e = 0.5 * mu * v0 * v0 - k / r0;
        let a = -k / (2.0 * e);
        let period = 2.0 * std::f64::consts::PI * (mu * a * a * a / k).sqrt();
        let sol = dopri5(&f, 0.0, [r0, 0.0, 0.0, v0], period, Tolerances::default()).unwrap();
        let end = sol.y.last().unwrap();
        assert!((end[0] - r0).abs() < 1e-7 && end[1].abs() < 1e-7, "{end:?}");
        let lrl = |s: &[f64; 4]| {
            let j = mu * (s[0] * s[3] - s[1] * s[2]);
            let r = s[0].hypot(s[1]);
            (mu * s[3] * j - mu * k * s[0] / r, -mu * s[2] * j - mu * k * s[1] / r)
        };
        let a0 = lrl(&sol.y[0]);
        let ecc = (1.0 + 2.0 * e * (mu * r0 * v0).powi(2) / (mu * k * k)).sqrt();
        assert!((a0.0.hypot(a0.1) / (mu * k) - ecc).abs() < 1e-12);
        for s in &sol.y {
            let a1 = lrl(s);
            assert!((a1.0 - a0.0).abs() < 1e-7 && (a1.1 - a0.1).abs() < 1e-7);
        }
    }
}
