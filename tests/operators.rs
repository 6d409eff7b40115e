//! The system operators added for the whole course, each against its closed form over
//! random parameters: damped exponents and driven amplitudes, Hamilton's principal
//! function by shooting, the density ∫ δ(H − E) dp, the growth rate of a linear flow, the
//! action along a path, the pendulum's period ratio and the small-oscillation period.
//!
//! Tolerances: the linear-algebra results (damped, response, lyapunov) are exact up to
//! rounding: 1e-10. The shooting and the action integrate ODEs at rtol 1e-13 / use 64
//! Gauss-Legendre panels: 1e-9. The period ratio uses the libration quadrature: 1e-9.

use lagrange::models::{ModelSpec, Systems, Value, build, compute_checked};
use lagrange::rng::SplitMix64;
use std::f64::consts::PI;

fn model(json: &str) -> std::sync::Arc<dyn lagrange::models::Model> {
    let spec: ModelSpec = serde_json::from_str(json).unwrap_or_else(|e| panic!("{json}: {e}"));
    build(&spec, &Systems::default()).unwrap_or_else(|e| panic!("{json}: {e}"))
}

fn value(m: &std::sync::Arc<dyn lagrange::models::Model>, x: &[f64]) -> Vec<f64> {
    match compute_checked(m.as_ref(), x) {
        Ok(Value::Numbers(v)) => v,
        other => panic!("{other:?} at {x:?}"),
    }
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

const DAMPED: &str = r#"{"name": "d", "coordinates": ["x"], "params": [{"name": "m"}, {"name": "k"}, {"name": "gamma"}],
    "lagrangian": "m dx^2/2 - k x^2/2", "dissipation": "gamma dx^2/2", "equilibria": [{"name": "rest", "q": {"x": "0"}}]}"#;

#[test]
fn damped_oscillator_exponents_and_resonance() {
    let decay = model(&format!(r#"{{"op": "damped", "at": "rest", "output": "decay", "system": {DAMPED}}}"#));
    let freq = model(&format!(r#"{{"op": "damped", "at": "rest", "output": "frequency", "system": {DAMPED}}}"#));
    let resp = model(&format!(r#"{{"op": "response", "at": "rest", "system": {DAMPED}}}"#));
    let mut r = SplitMix64::from_text("damped");
    for _ in 0..300 {
        let (m, k) = (r.uniform(0.2, 5.0), r.uniform(0.2, 20.0));
        let gamma = r.uniform(0.0, 1.9) * (k * m).sqrt(); // underdamped: γ < 2√(km)
        let w = (k / m - gamma * gamma / (4.0 * m * m)).sqrt();
        assert!(close(value(&decay, &[m, k, gamma, 0.0])[0], gamma / (2.0 * m), 1e-10));
        assert!(close(value(&freq, &[m, k, gamma, 0.0])[0], w, 1e-10));
        let (f, drive) = (r.uniform(0.1, 3.0), r.uniform(0.1, 5.0));
        let want = f / ((k - m * drive * drive).powi(2) + (gamma * drive).powi(2)).sqrt();
        assert!(close(value(&resp, &[m, k, gamma, f, drive, 0.0])[0], want, 1e-10));
    }
    // Overdamped: no oscillation, the slow exponent −γ/2m + √(γ²/4m² − k/m).
    let (m, k, gamma) = (1.0, 1.0, 5.0);
    assert_eq!(value(&freq, &[m, k, gamma, 0.0])[0], 0.0);
    let slow = gamma / 2.0 - (gamma * gamma / 4.0 - k).sqrt();
    assert!(close(value(&decay, &[m, k, gamma, 0.0])[0], slow, 1e-10));
    // Undamped resonance has no steady state.
    assert!(compute_checked(resp.as_ref(), &[1.0, 4.0, 0.0, 1.0, 2.0, 0.0]).is_err());
}

#[test]
fn principal_function_derivatives_by_shooting() {
    let free = r#"{"name": "free", "coordinates": ["q"], "params": [{"name": "m"}], "lagrangian": "m dq^2/2"}"#;
    let osc = r#"{"name": "osc", "coordinates": ["q"], "params": [{"name": "m"}, {"name": "w"}],
        "lagrangian": "m dq^2/2 - m w^2 q^2/2"}"#;
    let fall = r#"{"name": "fall", "coordinates": ["q"], "params": [{"name": "m"}, {"name": "g"}],
        "lagrangian": "m dq^2/2 - m g q"}"#;
    let free = model(&format!(r#"{{"op": "principal", "system": {free}}}"#));
    let osc = model(&format!(r#"{{"op": "principal", "system": {osc}}}"#));
    let fall = model(&format!(r#"{{"op": "principal", "system": {fall}}}"#));
    let mut r = SplitMix64::from_text("principal");
    for _ in 0..60 {
        let (m, q0, q, t) = (r.uniform(0.5, 3.0), r.uniform(-2.0, 2.0), r.uniform(-2.0, 2.0), r.uniform(0.2, 3.0));
        // S = m (q − q0)²/(2t): p = m(q − q0)/t at both ends, E = p²/2m.
        let v = value(&free, &[m, q, q0, t]);
        let p = m * (q - q0) / t;
        assert!(close(v[0], p, 1e-9) && close(v[1], p * p / (2.0 * m), 1e-9) && close(v[2], p, 1e-9), "{v:?}");
        // Oscillator, ωt < π: S = mω((q0² + q²) cos ωt − 2 q0 q)/(2 sin ωt).
        let w = r.uniform(0.3, 0.95) * PI / t;
        let (c, s) = ((w * t).cos(), (w * t).sin());
        let v = value(&osc, &[m, w, q, q0, t]);
        let p1 = m * w * (q * c - q0) / s;
        let p0 = m * w * (q - q0 * c) / s;
        let e = p0 * p0 / (2.0 * m) + m * w * w * q0 * q0 / 2.0;
        assert!(close(v[0], p1, 1e-9) && close(v[2], p0, 1e-9) && close(v[1], e, 1e-9), "{v:?} vs {p1} {e} {p0}");
        // Uniform gravity: p0 = m((q − q0)/t + g t/2), p1 = p0 − m g t.
        let g = r.uniform(1.0, 10.0);
        let v = value(&fall, &[m, g, q, q0, t]);
        let p0 = m * ((q - q0) / t + g * t / 2.0);
        assert!(close(v[2], p0, 1e-9) && close(v[0], p0 - m * g * t, 1e-9), "{v:?}");
    }
}

#[test]
fn density_of_an_energy_level() {
    let free = r#"{"name": "free", "coordinates": ["q"], "params": [{"name": "m"}], "lagrangian": "m dq^2/2"}"#;
    let osc = r#"{"name": "osc", "coordinates": ["q"], "params": [{"name": "m"}, {"name": "w"}],
        "lagrangian": "m dq^2/2 - m w^2 q^2/2"}"#;
    let free = model(&format!(r#"{{"op": "level_density", "system": {free}}}"#));
    let osc = model(&format!(r#"{{"op": "level_density", "system": {osc}}}"#));
    let mut r = SplitMix64::from_text("density");
    for _ in 0..200 {
        let (m, e, q) = (r.uniform(0.2, 5.0), r.uniform(0.1, 10.0), r.uniform(-3.0, 3.0));
        // Two momenta ±√(2mE), each contributing m/|p|: 2m/|p| (the notes print 4m/|p|).
        assert!(close(value(&free, &[m, q, e, 0.0])[0], 2.0 * m / (2.0 * m * e).sqrt(), 1e-12));
        let w = r.uniform(0.2, 3.0);
        let q = r.uniform(-0.9, 0.9) * (2.0 * e / (m * w * w)).sqrt();
        let p = (2.0 * m * (e - m * w * w * q * q / 2.0)).sqrt();
        assert!(close(value(&osc, &[m, w, q, e, 0.0])[0], 2.0 * m / p, 1e-11));
    }
    // Above the level no momentum reaches E.
    let spec = r#"{"name": "o", "coordinates": ["q"], "params": [], "lagrangian": "dq^2/2 - q^2/2"}"#;
    let m = model(&format!(r#"{{"op": "level_density", "system": {spec}}}"#));
    assert!(compute_checked(m.as_ref(), &[3.0, 1.0, 0.0]).is_err());
}

#[test]
fn growth_rates_of_linear_flows() {
    let saddle =
        r#"{"name": "s", "coordinates": ["x"], "params": [{"name": "w"}], "hamiltonian": "w (p_x^2 - x^2)/2"}"#;
    let shear = r#"{"name": "h", "coordinates": ["x"], "params": [{"name": "w"}], "hamiltonian": "w p_x x"}"#;
    let centre =
        r#"{"name": "c", "coordinates": ["x"], "params": [{"name": "w"}], "hamiltonian": "w (p_x^2 + x^2)/2"}"#;
    let [saddle, shear, centre] =
        [saddle, shear, centre].map(|s| model(&format!(r#"{{"op": "lyapunov", "system": {s}}}"#)));
    let mut r = SplitMix64::from_text("lyapunov");
    for _ in 0..100 {
        let (w, x, p) = (r.uniform(0.1, 5.0), r.uniform(-2.0, 2.0), r.uniform(-2.0, 2.0));
        assert!(close(value(&saddle, &[w, x, p, 0.0])[0], w, 1e-10));
        assert!(close(value(&shear, &[w, x, p, 0.0])[0], w, 1e-10));
        assert!(value(&centre, &[w, x, p, 0.0])[0].abs() < 1e-10);
    }
}

#[test]
fn action_along_paths() {
    let osc = r#"{"name": "osc", "coordinates": ["x"], "params": [{"name": "m"}, {"name": "w"}],
        "lagrangian": "m dx^2/2 - m w^2 x^2/2"}"#;
    // The true path from q0 to q1 in time T0: its action is Hamilton's principal function
    // S = mω((q0² + q1²) cos ωT0 − 2 q0 q1)/(2 sin ωT0).
    let true_path = model(&format!(
        r#"{{"op": "action", "system": {osc}, "path_params": ["q0", "q1", "T0"],
            "path": {{"x": "q0 cos(w t) + (q1 - q0 cos(w T0)) sin(w t)/sin(w T0)"}}}}"#
    ));
    // The family of the notes (2.16): x = xf ω t/π + A sin ω t on [0, π/ω], whose action the
    // notes give as S = −m xf² ω (A/xf + (π² − 3)/(6π)).
    let family = model(&format!(
        r#"{{"op": "action", "system": {osc}, "path_params": ["xf", "A"], "path": {{"x": "xf w t/pi + A sin(w t)"}}}}"#
    ));
    let mut r = SplitMix64::from_text("action");
    for _ in 0..100 {
        let (m, w, xf, amp) = (r.uniform(0.5, 3.0), r.uniform(0.5, 3.0), r.uniform(0.2, 2.0), r.uniform(-2.0, 2.0));
        let t = PI / w;
        // ∫ (m/2)(ẋ² − ω²x²) dt for this path, worked out by hand.
        let want = m * w * xf * xf * (1.0 / (2.0 * PI) - PI / 6.0) - m * w * xf * amp;
        let got = value(&family, &[m, w, xf, amp, t, 0.0])[0];
        assert!(close(got, want, 1e-9), "{got} vs {want}");
        let notes = -m * xf * xf * w * (amp / xf + (PI * PI - 3.0) / (6.0 * PI));
        assert!(close(got, notes, 1e-9), "{got} vs the notes' {notes}");
        let (q0, q1) = (r.uniform(-2.0, 2.0), r.uniform(-2.0, 2.0));
        let t0 = r.uniform(0.2, 0.9) * PI / w;
        let s = m * w * ((q0 * q0 + q1 * q1) * (w * t0).cos() - 2.0 * q0 * q1) / (2.0 * (w * t0).sin());
        let got = value(&true_path, &[m, w, q0, q1, t0, t0, 0.0])[0];
        assert!(close(got, s, 1e-9), "{got} vs {s}");
    }
}

#[test]
fn pendulum_period_ratio_and_small_angle_period() {
    let pendulum = r#"{"name": "p", "coordinates": ["theta"], "params": [{"name": "m"}, {"name": "l"}, {"name": "g"}],
        "lagrangian": "m l^2 dtheta^2/2 + m g l cos(theta)", "equilibria": [{"name": "down", "q": {"theta": "0"}}]}"#;
    let ratio =
        model(&format!(r#"{{"op": "libration", "at": "down", "output": "period_ratio", "system": {pendulum}}}"#));
    let period = model(&format!(r#"{{"op": "modes", "at": "down", "output": "period", "system": {pendulum}}}"#));
    let mut r = SplitMix64::from_text("period-ratio");
    for _ in 0..100 {
        let (m, l, g, theta0) = (r.uniform(0.2, 3.0), r.uniform(0.2, 3.0), r.uniform(1.0, 20.0), r.uniform(0.05, 3.0));
        let e = -m * g * l * theta0.cos();
        let want = 2.0 / PI * lagrange::physics::systems::elliptic_k((theta0 / 2.0).sin());
        let got = value(&ratio, &[m, l, g, e, 0.0])[0];
        // E − V(q) loses digits near the turning points (both are about mgl): at θ0 = 0.05 the
        // quadrature nodes next to the ends see a gap of 1e-10 mgl, so 1e-9 here.
        assert!(close(got, want, 1e-9), "θ0 = {theta0}: {got} vs {want}");
        assert!(close(value(&period, &[m, l, g, 0.0])[0], 2.0 * PI * (l / g).sqrt(), 1e-12));
    }
    // 120°: T/T0 = 1.3729 (curriculum).
    let got = value(&ratio, &[1.0, 1.0, 9.81, -9.81 * (2.0 * PI / 3.0).cos(), 0.0])[0];
    assert!((got - 1.3729).abs() < 5e-5, "{got}");
}
