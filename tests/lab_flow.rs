//! The lab never freezes and never reports nonsense as success: integrations that stop keep
//! the static analysis and say why, stiff systems stop within their step budget, NaN and
//! infinity are errors, numbers print at display precision, cancellation works, messages
//! speak the front end's language, plots refuse axes they cannot draw.

use insta_cmd::get_cargo_bin;
use lagrange::lab::{self, Analysis, Control, Front, Lab, LabError, Request};
use lagrange::models::mechanics::{DOPRI5_BUDGET, YOSHIDA_BUDGET};
use lagrange::physics::CoreError;
use lagrange::physics::ode::{self, Tolerances};
use std::process::Command;

fn presets() -> lagrange::models::Systems {
    lagrange::course::bundled().course.systems
}

fn typed(l: &str, params: &[(&str, f64)], state: &[(&str, f64)], evolve: Option<f64>) -> Request {
    Request {
        lagrangian: Some(l.into()),
        params: params.iter().map(|(n, v)| (n.to_string(), *v)).collect(),
        state: state.iter().map(|(n, v)| (n.to_string(), *v)).collect(),
        evolve,
        ..Default::default()
    }
}

fn run(req: &Request) -> Result<Analysis, LabError> {
    lab::analyse(lab::prepare(&presets(), req)?, req)
}

fn stopped(a: &Analysis) -> &lab::Stopped {
    match &a.evolution {
        Some(Err(s)) => s,
        other => panic!("expected a stopped integration, got {other:?}"),
    }
}

#[test]
fn the_lab_types_can_move_to_a_worker_thread() {
    fn send<T: Send>() {}
    send::<Lab>();
    send::<Request>();
    send::<Analysis>();
    send::<LabError>();
    send::<Control>();
}

#[test]
fn a_stiff_fixed_step_integration_is_refused_before_it_starts() {
    let req = typed("m dx^2/2 - k x^2/2", &[("k", 1e15)], &[("x", 1.0)], Some(20.0));
    let a = run(&req).unwrap();
    // The static analysis stands.
    assert!((a.accelerations[0] + 1e15).abs() < 1e3, "{:?}", a.accelerations);
    let s = stopped(&a);
    let CoreError::Stiff { omega, needed, budget, .. } = s.cause else { panic!("{:?}", s.cause) };
    assert_eq!(budget, YOSHIDA_BUDGET);
    assert!(needed > budget as f64, "{needed}");
    assert!((omega - 1e15f64.sqrt()).abs() < 1e-6 * omega);
    assert_eq!(s.steps, 0);
    assert!(s.reason.contains("ω ≈ 3.162e7") && s.reason.contains("stiff"), "{}", s.reason);
    assert!(!a.text().join("\n").contains("NaN"));
}

#[test]
fn a_stiff_adaptive_integration_stops_by_projection_well_inside_its_budget() {
    // M = 1 + x²/10 depends on x, so DOPRI5 runs: ω ≈ 1e5 over T = 20 is ~10⁸ steps.
    let req = typed("(1 + x^2/10) dx^2/2 - k x^2/2", &[("k", 1e10)], &[("x", 1.0)], Some(20.0));
    let a = run(&req).unwrap();
    let s = stopped(&a);
    let CoreError::TooManySteps { needed, budget, h, .. } = s.cause else { panic!("{:?}", s.cause) };
    assert_eq!(budget, DOPRI5_BUDGET);
    assert!(needed > budget as f64 && h > 0.0, "{needed} {h}");
    assert!(s.steps <= budget / 50, "{} steps", s.steps);
    assert!(s.reason.contains("budget") && s.reason.contains("ω ≈ 95346"), "{}", s.reason);
}

#[test]
fn the_watched_integrator_stops_when_asked_and_projects_its_budget() {
    let tol = Tolerances { max_steps: 100_000, ..Tolerances::default() };
    let mut calls = 0;
    let (traj, stop) = ode::dopri5_watched(|_, y: &[f64; 2]| [y[1], -y[0]], 0.0, [1.0, 0.0], 100.0, tol, &mut |_| {
        calls += 1;
        calls < 10
    });
    assert_eq!(stop, Some(CoreError::Stopped));
    assert_eq!(traj.t.len(), 11);
    // ω = 1e4 over T = 1e3 needs ~10⁸ steps: refused after the first window of 1000.
    let (traj, stop) =
        ode::dopri5_watched(|_, y: &[f64; 2]| [y[1], -1e8 * y[0]], 0.0, [1.0, 0.0], 1e3, tol, &mut |_| true);
    assert!(matches!(stop, Some(CoreError::TooManySteps { .. })), "{stop:?}");
    assert!(traj.t.len() <= 2_000, "{}", traj.t.len());
}

#[test]
fn a_collapsing_orbit_keeps_its_static_analysis_and_names_r_to_0() {
    let req = Request { preset: Some("relativistic-central".into()), evolve: Some(10.0), ..Default::default() };
    let a = run(&req).unwrap();
    assert_eq!(a.accelerations.len(), 2);
    assert!(a.energy.is_finite() && a.momenta.iter().all(|p| p.is_finite()));
    let s = stopped(&a);
    assert!(s.reason.contains("r → 0") && s.reason.contains("r = 0"), "{}", s.reason);
    assert!(s.last.q[0] < 0.01, "{:?}", s.last);
    let text = a.text().join("\n");
    assert!(text.contains("accelerations:") && text.contains("the integration stopped: r → 0"), "{text}");
    let json = a.json();
    assert!(json["evolution_error"].as_str().unwrap().contains("r → 0"));
    assert!(json.get("accelerations").is_some() && json.get("stopped_at").is_some());
    assert!(json.get("final_state").is_none());
    assert!(a.plot().is_none());
}

#[test]
fn a_kinetic_term_that_vanishes_is_a_singular_mass_matrix_along_the_path() {
    let req = Request { preset: Some("homogeneous-kinetic".into()), evolve: Some(10.0), ..Default::default() };
    let s = run(&req).unwrap().evolution.unwrap().unwrap_err();
    assert!(s.reason.contains("mass matrix") && s.reason.contains("singular along the path"), "{}", s.reason);
    assert!(!s.reason.contains("underflow at t = 2.468338762813311"));
}

#[test]
fn a_motion_that_blows_up_in_finite_time_runs_off_to_infinity() {
    // ẍ = 4x³ from x = 1 at rest: x reaches infinity at t ≈ 0.93.
    let s = run(&typed("dx^2/2 + x^4", &[], &[("x", 1.0)], Some(20.0))).unwrap().evolution.unwrap().unwrap_err();
    assert!(s.reason.starts_with("x runs off to infinity") && s.reason.contains("t ≈ 0.9"), "{}", s.reason);
    let h = Request {
        hamiltonian: Some("p_x^2/2 - 1/abs(x)".into()),
        coords: Some(vec!["x".into()]),
        state: vec![("x".into(), 1.0)],
        evolve: Some(20.0),
        ..Default::default()
    };
    let s = run(&h).unwrap().evolution.unwrap().unwrap_err();
    assert!(s.reason.contains("x → 0") && s.reason.contains("where H is not finite"), "{}", s.reason);
}

#[test]
fn an_indefinite_mass_matrix_is_regular() {
    // L = ẋẏ − xy: p_x = ẏ, p_y = ẋ, and Euler-Lagrange gives ÿ = −y, ẍ = −x; det M = −1.
    let (x, y, dx, dy) = (0.3, -0.7, 0.2, 0.5);
    let req = typed("dx dy - x y", &[], &[("x", x), ("y", y), ("dx", dx), ("dy", dy)], Some(2.0));
    let a = run(&req).unwrap();
    assert!((a.accelerations[0] + x).abs() < 1e-12 && (a.accelerations[1] + y).abs() < 1e-12, "{:?}", a.accelerations);
    assert!((a.momenta[0] - dy).abs() < 1e-12 && (a.momenta[1] - dx).abs() < 1e-12);
    // Each coordinate oscillates on its own: x(t) = x cos t + ẋ sin t.
    let ev = a.evolution.as_ref().unwrap().as_ref().unwrap();
    let t = ev.last.t;
    assert!((ev.last.q[0] - (x * t.cos() + dx * t.sin())).abs() < 1e-8, "{:?}", ev.last);
    assert!((ev.last.q[1] - (y * t.cos() + dy * t.sin())).abs() < 1e-8, "{:?}", ev.last);
    // Its small oscillations solve K a = ω² M a through M⁻¹K = I: ω² = 1 twice, stable,
    // though M is indefinite (Cholesky would refuse it).
    let e = a.equilibrium.as_ref().unwrap();
    assert!(e.q.iter().all(|x| x.abs() < 1e-12) && e.stable && e.complex.is_empty(), "{e:?}");
    assert_eq!(e.omega2.len(), 2);
    assert!(e.omega2.iter().all(|w| (w - 1.0).abs() < 1e-12), "{:?}", e.omega2);
    for a in &e.shapes {
        // K a = ω² M a with ω² = 1.
        let (ka, ma) = ([a[1], a[0]], [a[1], a[0]]);
        assert!(
            (ka[0] - ma[0]).abs() < 1e-12 && (ka[1] - ma[1]).abs() < 1e-12 && (a[0].hypot(a[1]) - 1.0).abs() < 1e-12
        );
    }
    let text = a.text().join("\n");
    assert!(text.contains("ω² = 1, 1 (stable)") && !text.contains("positive definite"), "{text}");
    // L = ẋẏ − x²/2 + y²/2 − 3xy: M⁻¹K = [[3, −1], [1, 3]], ω² = 3 ± i: no real mode, unstable.
    let c = run(&typed("dx dy - x^2/2 + y^2/2 - 3 x y", &[], &[], None)).unwrap();
    let e = c.equilibrium.as_ref().unwrap();
    assert!(e.omega2.is_empty() && !e.stable, "{e:?}");
    assert!((e.complex[0].0 - 3.0).abs() < 1e-12 && (e.complex[0].1 - 1.0).abs() < 1e-12, "{:?}", e.complex);
    assert!(c.text().join("\n").contains("ω² = 3 ± 1i (unstable)"));
    // A mass matrix that is singular in every scaling still is: q̈ is not determined.
    let a = run(&typed("(dx + dy)^2/2 - x^2 - y^2", &[], &[], None)).unwrap();
    assert!(a.undetermined.as_ref().is_some_and(|e| e.contains("singular")), "{:?}", a.undetermined);
}

#[test]
fn nan_and_infinity_are_errors_naming_the_quantity_and_the_state() {
    let e = run(&typed("0/0 + dx^2", &[], &[("x", 1.0)], None)).unwrap_err();
    let LabError::NotFinite { what, at } = &e else { panic!("{e}") };
    assert!(what.contains("Lagrangian") && at.contains("x = 1"), "{e}");
    let h = Request { hamiltonian: Some("inf".into()), coords: Some(vec!["x".into()]), ..Default::default() };
    assert!(matches!(run(&h), Err(LabError::NotFinite { .. })));
    let h =
        Request { hamiltonian: Some("p_x^2/2 + inf*x".into()), coords: Some(vec!["x".into()]), ..Default::default() };
    assert!(matches!(run(&h), Err(LabError::NotFinite { .. })));
}

#[test]
fn cancelling_returns_cancelled_and_progress_reaches_one() {
    let req = Request { preset: Some("double-pendulum".into()), evolve: Some(1000.0), ..Default::default() };
    let control = Control::default();
    control.cancel();
    let lab = lab::prepare(&presets(), &req).unwrap();
    assert_eq!(lab::analyse_with(lab, &req, &control).unwrap_err(), LabError::Cancelled);
    assert_eq!(LabError::Cancelled.to_string(), "cancelled");
    // From another thread, as the TUI does.
    let control = Control::default();
    let worker = {
        let (lab, req, control) = (lab::prepare(&presets(), &req).unwrap(), req.clone(), control.clone());
        std::thread::spawn(move || lab::analyse_with(lab, &req, &control))
    };
    control.cancel();
    assert!(matches!(worker.join().unwrap(), Err(LabError::Cancelled)));
    let short = Request { preset: Some("pendulum".into()), evolve: Some(5.0), ..Default::default() };
    let control = Control::default();
    lab::analyse_with(lab::prepare(&presets(), &short).unwrap(), &short, &control).unwrap();
    assert_eq!(control.fraction(), 1.0);
}

#[test]
fn messages_name_the_front_ends_own_way() {
    let cli = run(&typed("x^2", &[], &[], None)).unwrap_err().to_string();
    assert!(cli.contains("--coords"), "{cli}");
    let tui = Request { front: Front::Tui, ..typed("x^2", &[], &[], None) };
    let tui = run(&tui).unwrap_err().to_string();
    assert!(!tui.contains("--") && tui.contains("dx^2"), "{tui}");
    let stiff = typed("m dx^2/2 - k x^2/2", &[("k", 1e15)], &[("x", 1.0)], Some(20.0));
    assert!(stopped(&run(&stiff).unwrap()).reason.contains("--evolve"));
    let stiff = Request { front: Front::Tui, ..stiff };
    let reason = stopped(&run(&stiff).unwrap()).reason.clone();
    assert!(!reason.contains("--") && reason.contains("stiff"), "{reason}");
    let none = Request { front: Front::Tui, ..Default::default() };
    let e = run(&none).unwrap_err().to_string();
    assert!(!e.contains("--") && e.contains("Tab"), "{e}");
}

#[test]
fn plots_refuse_axes_that_are_not_finite() {
    use lagrange::plot::{Layer, Panel, Plot, Style};
    let panel = Panel::new("wide", (-1e308, 1e308), (0.0, 1.0), "q", "p")
        .with(Layer::Curve { points: vec![(0.0, 0.0)], style: Style::Line });
    let plot = Plot { title: "t".into(), rows: vec![vec![panel]], legend: Vec::new() };
    let e = plot.check().unwrap_err();
    assert!(e.contains("x axis (q)") && e.contains("'wide'"), "{e}");
    assert!(lagrange::plot::ticks::ticks(-1e308, 1e308, 5).is_empty());
    // Every plot of the catalog at extreme parameter values: refused, or drawn without NaN.
    for spec in lagrange::plots::all() {
        for (name, _, _) in spec.params {
            for (v, results) in [("1e300", true), ("-1e300", false), ("1e-300", true)] {
                if let Ok(p) = spec.build_with(&[format!("{name}={v}")], results) {
                    let lines = lagrange::plot::render(&p, 80, 24, lagrange::plot::Mode::Ascii).lines;
                    let text = lines.join("\n");
                    assert!(!text.contains("NaN"), "{} {name}={v}:\n{text}", spec.name);
                }
            }
        }
    }
}

fn lagrange(args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(get_cargo_bin("lagrange"))
        .args(args)
        .env("LAGRANGE_PROGRESS", "/nonexistent/progress.json")
        .env_remove("LAGRANGE_EXERCISES")
        .output()
        .unwrap();
    (out.status.code(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

#[test]
fn the_cli_keeps_the_analysis_and_exits_2_when_an_integration_stops() {
    let (code, out, err) =
        lagrange(&["lab", "--lagrangian", "m dx^2/2 - k x^2/2", "--param", "k=1e15", "--evolve", "20"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(out.contains("accelerations:") && out.contains("ω ≈ 3.162e7"), "{out}");
    assert!(err.contains("the integration stopped") && !out.contains("NaN"), "{err}");
    let (code, out, _) = lagrange(&["lab", "relativistic-central", "--evolve", "10", "--json"]);
    assert_eq!(code, Some(2));
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(json["evolution_error"].as_str().unwrap().contains("r → 0"));
}

#[test]
fn the_cli_refuses_nan_and_infinity_with_exit_2() {
    for args in [
        vec!["lab", "--lagrangian", "0/0 + dx^2"],
        vec!["lab", "--hamiltonian", "inf", "--coords", "x"],
        vec!["lab", "--lagrangian", "0/0 + dx^2", "--json"],
    ] {
        let (code, out, err) = lagrange(&args);
        assert_eq!(code, Some(2), "{args:?}");
        assert!(err.contains("not finite"), "{args:?}: {err}");
        assert!(!out.contains("NaN") && !out.to_lowercase().contains("inf"), "{args:?}: {out}");
    }
}

#[test]
fn tiny_and_huge_times_print_at_display_precision() {
    let long_number = long_digit_run;
    for args in [
        vec!["lab", "pendulum", "--evolve", "1e-300", "--plot"],
        vec!["lab", "double-pendulum", "--evolve", "1e-300"],
        vec!["lab", "relativistic-central", "--evolve", "1e-300"],
        vec!["lab", "--hamiltonian", "p_x^2/2 + x^2/2", "--coords", "x", "--evolve", "1e-300"],
        vec!["lab", "pendulum", "--evolve", "1e-320"],
        vec!["lab", "pendulum", "--evolve", "1e300"],
    ] {
        let (code, out, err) = lagrange(&args);
        assert!(code.is_some(), "{args:?}");
        for text in [&out, &err] {
            assert!(long_number(text).is_none(), "{args:?}: {:?} in\n{text}", long_number(text));
        }
    }
}

/// The first run of more than 8 digits (display precision is 4 significant digits; the
/// longest honest run is an exponent or a step count like 10000000).
fn long_digit_run(text: &str) -> Option<String> {
    let mut run = String::new();
    for c in text.chars().chain(std::iter::once(' ')) {
        if c.is_ascii_digit() {
            run.push(c);
        } else if run.len() > 8 {
            return Some(run);
        } else {
            run.clear();
        }
    }
    None
}

#[test]
fn an_energy_that_is_not_conserved_is_reported_as_a_change_not_an_error() {
    // The driven oscillator from rest (m = 1, k = 4, F = 1, ν = 1):
    // q = (sin t − ½ sin 2t)/3, and E = q̇²/2 + 2q² − q sin t goes from 0 to E(10).
    let a =
        run(&Request { preset: Some("driven-oscillator".into()), evolve: Some(10.0), ..Default::default() }).unwrap();
    let ev = a.evolution.as_ref().unwrap().as_ref().unwrap();
    let t: f64 = 10.0;
    let (q, dq) = (((t.sin()) - 0.5 * (2.0 * t).sin()) / 3.0, (t.cos() - (2.0 * t).cos()) / 3.0);
    assert!((ev.last.q[0] - q).abs() < 1e-8 && (ev.last.qd[0] - dq).abs() < 1e-8, "{:?}", ev.last);
    let e = dq * dq / 2.0 + 2.0 * q * q - q * t.sin();
    assert!(ev.energy_start == 0.0 && (ev.energy_end - e).abs() < 1e-8, "{} {}", ev.energy_end, e);
    assert_eq!(a.unconserved, Some("L depends on t"));
    let text = a.text().join("\n");
    assert!(!text.contains("energy error"), "{text}");
    assert!(
        text.contains(&format!(
            "E is not conserved here (L depends on t): from 0 to {} over T = 10",
            lagrange::numbers::short(e)
        )),
        "{text}"
    );
    // Its rest point q = 0 holds at t = 0 only (the drive F sin νt pushes it later).
    assert!(text.contains("equilibrium at t = 0 only"), "{text}");
    let json = a.json();
    assert!(json.get("max_energy_error").is_none() && json["energy_change"]["not_conserved"] == "L depends on t");
    assert!(a.plot().unwrap().title.contains("not conserved"));
    // L = ẋ²/2 + ẋxt − x²/2: ẍ = −2x, E = ẋ²/2 + x²/2 changes (dE/dt = −∂L/∂t = −xẋ).
    let a = run(&typed("dx^2/2 + dx*x*t - x^2/2", &[], &[("x", 1.0)], Some(5.0))).unwrap();
    let ev = a.evolution.as_ref().unwrap().as_ref().unwrap();
    let w = 2f64.sqrt();
    let (x, v) = ((w * 5.0).cos(), -w * (w * 5.0).sin());
    assert!((ev.energy_end - (v * v + x * x) / 2.0).abs() < 1e-8, "{}", ev.energy_end);
    assert!(a.text().join("\n").contains("E is not conserved here (L depends on t): from 0.5 to 0.7512 over T = 5"));
    // A gauge term d(b t x²)/dt keeps the rest point x = 0 at every time.
    let g = run(&Request { preset: Some("gauge-oscillator".into()), evolve: Some(1.0), ..Default::default() }).unwrap();
    let text = g.text().join("\n");
    assert!(text.contains("equilibrium: x = 0") && text.contains("E is not conserved"), "{text}");
    // Friction.
    let d =
        run(&Request { preset: Some("damped-oscillator".into()), evolve: Some(5.0), ..Default::default() }).unwrap();
    assert_eq!(d.unconserved, Some("friction dissipates it"));
}

#[test]
fn a_conserved_energy_near_zero_has_a_finite_relative_error() {
    // E = 0 exactly: ẋ²/2 − x²/2 from x = 1, ẋ = 1 (an inverted oscillator, x = eᵗ).
    // The error is measured against the kinetic and potential scale, not against |E(0)| = 0.
    let a = run(&typed("dx^2/2 + x^2/2", &[], &[("x", 1.0), ("dx", 1.0)], Some(3.0))).unwrap();
    assert_eq!(a.energy, 0.0);
    assert!(a.unconserved.is_none());
    let ev = a.evolution.as_ref().unwrap().as_ref().unwrap();
    assert!((ev.last.q[0] - 3f64.exp()).abs() < 1e-8 * 3f64.exp(), "{:?}", ev.last);
    assert!(ev.max_energy_error < 1e-9, "{}", ev.max_energy_error);
    assert!(a.text().join("\n").contains("largest relative energy error on the way"));
    // Nothing moves at all: 0, not 0/0.
    let rest = run(&typed("dx^2/2", &[], &[], Some(1.0))).unwrap();
    assert_eq!(rest.evolution.unwrap().unwrap().max_energy_error, 0.0);
}

#[test]
fn the_legendre_map_is_judged_at_the_state() {
    // L = |ẋ|⁴ − x²/2 at x = 0.5, ẋ = 1: M = 12ẋ² = 12 here (singular only at ẋ = 0), p = 4ẋ³
    // = 4 is inverted, and H(q, p) = pẋ − L = 4 − (1 − 0.125) = 3.125 = E.
    let a = run(&Request { preset: Some("homogeneous-kinetic".into()), ..Default::default() }).unwrap();
    assert!((a.momenta[0] - 4.0).abs() < 1e-12);
    let h = a.hamiltonian.as_ref().unwrap();
    assert!((h - 3.125).abs() < 1e-12 && (a.energy - 3.125).abs() < 1e-12, "{h} {}", a.energy);
    // Its rest point has no modes, and the message says where M is singular: at rest.
    let why = a.equilibrium.as_ref().unwrap_err();
    assert!(why.contains("at rest (q̇ = 0)"), "{why}");
}

#[test]
fn a_singular_mass_matrix_keeps_what_can_be_computed() {
    // The length of a path, L = √(ẋ² + ẏ²), at ẋ = 1: p = q̇/|q̇| = (1, 0), E = q̇·p − L = 0,
    // x and y cyclic; M = (I − q̂̇ q̂̇ᵀ)/|q̇| = [[0, 0], [0, 1]] annihilates q̇: the speed along the
    // path is not fixed by L (reparametrisation invariance).
    let a = run(&typed("sqrt(dx^2 + dy^2)", &[], &[("dx", 1.0)], Some(1.0))).unwrap();
    assert!(a.accelerations.is_empty());
    assert!((a.momenta[0] - 1.0).abs() < 1e-12 && a.momenta[1].abs() < 1e-12, "{:?}", a.momenta);
    assert!(a.energy.abs() < 1e-12);
    let cyclic: Vec<&str> = a.cyclic.iter().map(|c| c.coord.as_str()).collect();
    assert_eq!(cyclic, ["x", "y"]);
    let why = a.undetermined.as_deref().unwrap();
    assert!(why.contains("homogeneous of degree 1") && why.contains("reparametrisation"), "{why}");
    assert!(why.contains("(ddx, ddy) ∝ (1, 0)"), "{why}");
    assert!(a.hamiltonian.is_err());
    let stop = stopped(&a);
    assert!(stop.reason.starts_with("not integrated") && stop.steps == 0, "{}", stop.reason);
    let text = a.text().join("\n");
    assert!(text.contains("momenta: p_x = 1, p_y = 0") && text.contains("E = q̇·p − L = 0"), "{text}");
    assert!(a.json()["accelerations"].is_null() && a.json()["undetermined"].is_string());
    // M = [[1, 1], [1, 1]] at x = 0.1, y = 0.3: q̈ along (1, −1)/√2 is free, and Euler-Lagrange
    // along it demands (−2x + 2y)/√2 = 0, which fails: no motion passes through this state.
    let a = run(&typed("(dx + dy)^2/2 - x^2 - y^2", &[], &[("x", 0.1), ("y", 0.3)], None)).unwrap();
    let why = a.undetermined.as_deref().unwrap();
    assert!(why.contains("(ddx, ddy) ∝ (0.7071, -0.7071)") && why.contains("(0.2828)"), "{why}");
    assert!(why.contains("no motion passes through this state") && !why.contains("homogeneous"), "{why}");
}

#[test]
fn a_degenerate_equilibrium_has_no_harmonic_mode() {
    // V = k x⁴/4: the force −k x³ vanishes to third order at x = 0, K = 3k x² = 0 there.
    for k in [1.0, 1e5] {
        let a = run(&typed("dx^2/2 - k x^4/4", &[("k", k)], &[("x", 1.0)], None)).unwrap();
        let e = a.equilibrium.as_ref().unwrap();
        assert!(e.q[0].abs() < 1e-12, "k = {k}: {e:?}");
        assert_eq!(e.k, vec![vec![0.0]], "k = {k}");
        assert_eq!(e.omega2, vec![0.0]);
        assert_eq!(e.flat, vec![true]);
        let text = a.text().join("\n");
        assert!(text.contains("equilibrium: x = 0\n") && text.contains("K = [[0]]"), "{text}");
        assert!(text.contains("no linear restoring force") && text.contains("not harmonic"), "{text}");
        assert!(!text.contains("(stable)") && !text.contains("e-8") && !text.contains("0.001059"), "{text}");
    }
    // Beside an ordinary mode: only the quartic direction is flat; ω² = 1 for y stays.
    let a = run(&typed("dx^2/2 + dy^2/2 - x^4/4 - y^2/2", &[], &[("x", 1.0), ("y", 1.0)], None)).unwrap();
    let e = a.equilibrium.as_ref().unwrap();
    assert_eq!(e.flat, vec![true, false]);
    assert!(e.omega2[0] == 0.0 && (e.omega2[1] - 1.0).abs() < 1e-12, "{:?}", e.omega2);
    assert!(a.text().join("\n").contains("no linear restoring force along mode 1"));
    // A free coordinate keeps its exact zero mode, reported as stable, not flat.
    let f = run(&Request { preset: Some("free-polar".into()), ..Default::default() }).unwrap();
    let e = f.equilibrium.as_ref().unwrap();
    assert!(e.flat.iter().all(|f| !f) && e.stable && e.omega2 == vec![0.0, 0.0], "{e:?}");
    // An ordinary pendulum is untouched: ω² = g/l.
    let p = run(&Request { preset: Some("pendulum".into()), ..Default::default() }).unwrap();
    let e = p.equilibrium.as_ref().unwrap();
    assert!(e.flat == vec![false] && (e.omega2[0] - 9.81).abs() < 1e-9, "{e:?}");
}
