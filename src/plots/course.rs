//! Plots for the chapters the first catalog did not reach: the hanging chain, the cat's
//! shape cycle, Kapitza's effective potential with the Floquet verdict, the flip of a
//! body spinning about its middle axis, the invariant torus of two oscillators in
//! action-angle variables, and the nodding (nutation) of a heavy symmetric top.

use super::{Params, PlotError, PlotSpec, get, positive, short, solve};
use crate::physics::{catenary, floquet, nutation, rigid_body, shape_cycle};
use crate::plot::{Layer, Panel, Plot, Style};
use std::f64::consts::PI;

pub static PLOTS: &[PlotSpec] = &[
    PlotSpec {
        name: "catenary",
        about: "the hanging chain y = c cosh(x/c) between poles at ±a, with its sag, beside the parabola of the same sag",
        params: &[("a", 1.0, "half the distance between the poles"), ("length", 3.0, "length of the chain")],
        build: chain,
    },
    PlotSpec {
        name: "cat",
        about: "the triangle with zero angular momentum: its orientation over one shape cycle, start and end shapes",
        params: &[
            ("m1", 1.0, "mass 1"),
            ("m2", 2.0, "mass 2"),
            ("m3", 3.0, "mass 3"),
            ("L", 1.0, "side length"),
            ("A", 0.3, "cycle amplitude"),
        ],
        build: cat,
    },
    PlotSpec {
        name: "kapitza-potential",
        about: "Kapitza's averaged potential with the inverted position, and the Floquet verdict on it",
        params: &[("a_over_l", 0.2, "drive amplitude over length a/l"), ("ratio2", 0.01, "(omega_g/omega)^2")],
        build: kapitza_potential,
    },
    PlotSpec {
        name: "flip",
        about: "ω1, ω2, ω3 of a body spun about its middle axis: ω2 flips sign again and again",
        params: &[
            ("I1", 1.0, "moment 1"),
            ("I2", 2.0, "moment 2 (the middle)"),
            ("I3", 3.0, "moment 3"),
            ("omega0", 1.0, "spin about axis 2"),
            ("eps0", 0.01, "initial ω1"),
            ("t", 60.0, "duration"),
        ],
        build: flip,
    },
    PlotSpec {
        name: "torus",
        about: "two oscillators in action-angle variables: the angles wind on the torus, the positions trace a Lissajous figure",
        params: &[
            ("omega1", 1.0, "frequency of oscillator 1"),
            ("omega2", 1.618, "frequency of oscillator 2"),
            ("J1", 1.0, "action of oscillator 1"),
            ("J2", 0.5, "action of oscillator 2"),
            ("t", 15.0, "duration"),
        ],
        build: torus,
    },
    PlotSpec {
        name: "nutation",
        about: "the heavy symmetric top released at tilt theta0 (theta-dot = 0): its axis nods between two tilts as it precesses",
        params: &[
            ("I1", 1.0, "moment about a transverse axis through the tip"),
            ("I3", 0.5, "moment about the symmetry axis"),
            ("mgl", 1.0, "m g l, the weight times the height of the centre of mass"),
            ("omega3", 5.0, "spin about the symmetry axis"),
            ("theta0", 0.6, "initial tilt from the vertical (rad)"),
            ("dphi0", 0.0, "initial precession rate"),
            ("t", 12.0, "duration"),
        ],
        build: nutation,
    },
];

fn chain(p: &Params, results: bool) -> Result<Plot, PlotError> {
    let (a, length) = (positive(p, "a")?, positive(p, "length")?);
    let c = catenary::catenary(a, length)?;
    let xs: Vec<f64> = (0..=400).map(|i| -a + 2.0 * a * i as f64 / 400.0).collect();
    let curve: Vec<(f64, f64)> = xs.iter().map(|&x| (x, c.height(x))).collect();
    // The parabola through the poles with the same lowest point, for comparison.
    let parabola: Vec<(f64, f64)> = xs.iter().map(|&x| (x, c.sag * ((x / a).powi(2) - 1.0))).collect();
    let mut panel = Panel::new("", (-1.2 * a, 1.2 * a), (-1.2 * c.sag, 0.2 * c.sag.max(a)), "x", "y")
        .with(Layer::Curve { points: parabola, style: Style::Glyph('.') })
        .with(Layer::Curve { points: curve, style: Style::Line })
        .with(Layer::Marks { points: vec![(-a, 0.0, '|'), (a, 0.0, '|'), (0.0, -c.sag, 'v')] });
    panel.equal_aspect = true;
    Ok(Plot {
        // c and the sag are 3.4's answers.
        title: if results {
            format!(
                "Hanging chain, length {} between x = ±{}: c = {}, sag = {}",
                short(length),
                short(a),
                short(c.c),
                short(c.sag)
            )
        } else {
            format!("Hanging chain, length {} between x = ±{}", short(length), short(a))
        },
        rows: vec![vec![panel]],
        legend: vec![
            ("|".into(), "poles".into()),
            ("v".into(), "lowest point".into()),
            (".".into(), "parabola with the same sag".into()),
        ],
    })
}

fn cat(p: &Params, results: bool) -> Result<Plot, PlotError> {
    let masses = [positive(p, "m1")?, positive(p, "m2")?, positive(p, "m3")?];
    let (side, amp) = (positive(p, "L")?, positive(p, "A")?);
    let cycle = shape_cycle::ShapeCycle::new(masses, side, amp, 1.0, 1.0)?;
    let ts: Vec<f64> = (0..=200).map(|i| i as f64 / 200.0).collect();
    let angle: Vec<(f64, f64)> = ts.iter().map(|&t| cycle.orientation(t).map(|a| (t, a))).collect::<Result<_, _>>()?;
    let (lo, hi) = angle.iter().fold((0.0f64, 0.0f64), |(l, h), &(_, a)| (l.min(a), h.max(a)));
    let pad = 0.1 * (hi - lo).max(1e-3);
    let left = Panel::new("orientation φ(t)", (0.0, 1.0), (lo - pad, hi + pad), "t/τ", "φ")
        .with(Layer::Curve { points: angle.clone(), style: Style::Line });
    let outline = |t: f64| -> Result<Vec<(f64, f64)>, PlotError> {
        let v = cycle.lab_positions(t)?;
        Ok([v[0], v[1], v[2], v[0]].iter().map(|q| (q[0], q[1])).collect())
    };
    let (start, end) = (outline(0.0)?, outline(1.0)?);
    let span = start.iter().chain(&end).fold(0.0f64, |m, (x, y)| m.max(x.abs()).max(y.abs())) * 1.2;
    let mut right = Panel::new("start (.) and end (line)", (-span, span), (-span, span), "x", "y")
        .with(Layer::Curve { points: start, style: Style::Glyph('.') })
        .with(Layer::Curve { points: end, style: Style::Line })
        .with(Layer::Marks { points: vec![(0.0, 0.0, '+')] });
    right.equal_aspect = true;
    let net = angle.last().map_or(0.0, |&(_, a)| a);
    Ok(Plot {
        // The net rotation is 5.1's answer.
        title: if results {
            format!("Zero angular momentum, one shape cycle: net rotation {} rad", short(net))
        } else {
            "Zero angular momentum, one shape cycle".to_string()
        },
        rows: vec![vec![left, right]],
        legend: vec![("+".into(), "centre of mass (fixed)".into())],
    })
}

fn kapitza_potential(p: &Params, results: bool) -> Result<Plot, PlotError> {
    let (alpha, beta) = (positive(p, "a_over_l")?, positive(p, "ratio2")?);
    // Averaged over the fast drive, in units of m l² ω²: U = −β cos θ + (α²/4) sin² θ
    // (θ from the hanging position); the top θ = π is a minimum when α² > 2β.
    let u = |th: f64| -beta * th.cos() + alpha * alpha / 4.0 * th.sin().powi(2);
    let pts: Vec<(f64, f64)> = (0..=400).map(|i| -PI + 2.0 * PI * i as f64 / 400.0).map(|t| (t, u(t))).collect();
    let (lo, hi) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &(_, y)| (l.min(y), h.max(y)));
    let pad = 0.1 * (hi - lo).max(1e-9);
    let verdict = match floquet::kapitza_inverted(alpha, beta) {
        Ok(f) => {
            format!("Floquet: {} (|tr M| = {})", if f.stable { "stable" } else { "unstable" }, short(f.trace.abs()))
        }
        Err(e) => format!("Floquet: undecided ({e})"),
    };
    let averaged = if alpha * alpha > 2.0 * beta { "stable" } else { "unstable" };
    let panel = Panel::new("", (-PI, PI), (lo - pad, hi + pad), "theta", "U_eff")
        .with(Layer::Curve { points: pts, style: Style::Line })
        .with(Layer::Marks { points: vec![(-PI, u(PI), 'T'), (PI, u(PI), 'T'), (0.0, u(0.0), 'o')] });
    Ok(Plot {
        title: format!("Kapitza pendulum, a/l = {}, (omega_g/omega)^2 = {}", short(alpha), short(beta)),
        rows: vec![vec![panel]],
        // Whether the top is stable is 2.15's answer: the curve shows it, the legend says it
        // only with results.
        legend: vec![
            (
                "T".into(),
                if results {
                    format!("inverted: averaged criterion says {averaged}; {verdict}")
                } else {
                    "inverted".into()
                },
            ),
            ("o".into(), "hanging".into()),
        ],
    })
}

fn flip(p: &Params, results: bool) -> Result<Plot, PlotError> {
    let i = [positive(p, "I1")?, positive(p, "I2")?, positive(p, "I3")?];
    let (w0, eps, t) = (get(p, "omega0"), get(p, "eps0"), positive(p, "t")?.min(10_000.0));
    let m = rigid_body::Moments::distinct(i, 1e-9)?;
    let sol = solve(|_, w: &[f64; 3]| rigid_body::euler_rhs(m, *w), [eps, w0, 0.0], t, t / 800.0)?;
    let span = sol.y.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs())) * 1.1;
    let mut panel = Panel::new("", (0.0, t), (-span, span), "t", "omega");
    for (k, glyph) in [(0, '1'), (1, '2'), (2, '3')] {
        let pts = sol.t.iter().zip(&sol.y).map(|(&s, y)| (s, y[k])).collect();
        panel = panel.with(Layer::Curve { points: pts, style: Style::Glyph(glyph) });
    }
    // The interval between flips is 13.2's answer.
    let interval = if results {
        crate::physics::flip::flip_interval(i[0], i[1], i[2], w0, eps)
            .map_or_else(|e| format!("no flip interval ({e})"), |d| format!("flips every {}", short(d)))
    } else {
        format!("omega0 = {}", short(w0))
    };
    Ok(Plot {
        title: format!(
            "Spin about the middle axis, I = ({}, {}, {}): {interval}",
            short(i[0]),
            short(i[1]),
            short(i[2])
        ),
        rows: vec![vec![panel]],
        legend: vec![("1 2 3".into(), "omega1, omega2, omega3 (body frame)".into())],
    })
}

/// The smallest q ≤ 12 with ω1/ω2 = p/q to 1e-9, if any: then the orbit closes.
fn small_ratio(w1: f64, w2: f64) -> Option<(u32, u32)> {
    let r = w1 / w2;
    (1..=12u32).find_map(|q| {
        let p = (r * f64::from(q)).round();
        ((r * f64::from(q) - p).abs() < 1e-9 * f64::from(q) && p >= 1.0).then_some((p as u32, q))
    })
}

fn torus(p: &Params, results: bool) -> Result<Plot, PlotError> {
    let (w1, w2) = (positive(p, "omega1")?, positive(p, "omega2")?);
    let (j1, j2, t) = (positive(p, "J1")?, positive(p, "J2")?, positive(p, "t")?.min(10_000.0));
    // At least 200 samples per turn of the faster angle, so no wrap of the square is missed.
    let turns = t * w1.max(w2) / (2.0 * PI);
    let n = (200.0 * turns).clamp(4000.0, 200_000.0) as u32;
    let ts: Vec<f64> = (0..=n).map(|i| t * f64::from(i) / f64::from(n)).collect();
    // θ_i = ω_i t on the square [0, 2π)² with opposite edges glued: one curve per stretch
    // between two crossings of an edge, so no line is drawn across the square.
    let mut left = Panel::new("angles, edges glued", (0.0, 2.0 * PI), (0.0, 2.0 * PI), "theta1", "theta2");
    let mut stretch: Vec<(f64, f64)> = Vec::new();
    let mut last = (0.0, 0.0);
    for &s in &ts {
        let (a, b) = ((w1 * s).rem_euclid(2.0 * PI), (w2 * s).rem_euclid(2.0 * PI));
        if !stretch.is_empty() && (a < last.0 || b < last.1) {
            left = left.with(Layer::Curve { points: std::mem::take(&mut stretch), style: Style::Line });
        }
        stretch.push((a, b));
        last = (a, b);
    }
    left = left.with(Layer::Curve { points: stretch, style: Style::Line });
    left.equal_aspect = true;
    // q_i = √(2J_i/ω_i) sin θ_i (unit masses): the torus seen in the (q1, q2) plane.
    let (a1, a2) = ((2.0 * j1 / w1).sqrt(), (2.0 * j2 / w2).sqrt());
    let lissajous: Vec<(f64, f64)> = ts.iter().map(|&s| (a1 * (w1 * s).sin(), a2 * (w2 * s).sin())).collect();
    let span = a1.max(a2) * 1.15;
    let mut right = Panel::new("positions (q1, q2)", (-span, span), (-span, span), "q1", "q2")
        .with(Layer::Curve { points: lissajous, style: Style::Line })
        .with(Layer::Marks { points: vec![(a1, 0.0, '|'), (-a1, 0.0, '|'), (0.0, a2, '-'), (0.0, -a2, '-')] });
    right.equal_aspect = true;
    let closes = match small_ratio(w1, w2) {
        Some((p, q)) => format!("closes ({p}:{q})"),
        None => "no ratio p:q with q <= 12".to_string(),
    };
    Ok(Plot {
        title: format!("Torus J = ({}, {}), omega = ({}, {}): {closes}", short(j1), short(j2), short(w1), short(w2)),
        rows: vec![vec![left, right]],
        legend: vec![("| -".into(), if results { "amplitudes sqrt(2 J/omega)" } else { "amplitudes" }.into())],
    })
}

fn nutation(p: &Params, _results: bool) -> Result<Plot, PlotError> {
    let (i1, i3, mgl) = (positive(p, "I1")?, positive(p, "I3")?, positive(p, "mgl")?);
    let (w3, theta0, dphi0, t) = (get(p, "omega3"), get(p, "theta0"), get(p, "dphi0"), positive(p, "t")?.min(1000.0));
    if !(0.05..=PI - 0.05).contains(&theta0) {
        return Err(PlotError::Params(format!(
            "theta0 = {} must lie in [0.05, 3.09], away from the vertical",
            crate::numbers::format_number(theta0)
        )));
    }
    let top = nutation::HeavyTop::new(i1, i3, mgl, w3, theta0, dphi0)?;
    let path = top.integrate(t, 3000)?;
    let (lo, hi) = path.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), s| (l.min(s.theta), h.max(s.theta)));
    // The axis traced against the precession angle: at the tilt it was released at, φ̇ = 0
    // and the path has cusps; in time (right) the same nodding is smooth.
    let (p_lo, p_hi) = path.iter().fold((0.0f64, 1e-3f64), |(l, h), s| (l.min(s.phi), h.max(s.phi)));
    let pad = 0.1 * (hi - lo).max(1e-3);
    let line = |th: f64| vec![(p_lo, th), (p_hi, th)];
    let left = Panel::new("axis path, theta against phi", (p_lo, p_hi), (lo - pad, hi + pad), "phi", "theta")
        .with(Layer::Curve { points: line(lo), style: Style::Glyph('.') })
        .with(Layer::Curve { points: line(hi), style: Style::Glyph('.') })
        .with(Layer::Curve { points: path.iter().map(|s| (s.phi, s.theta)).collect(), style: Style::Line });
    let right = Panel::new("tilt theta(t)", (0.0, t), (lo - pad, hi + pad), "t", "theta")
        .with(Layer::Curve { points: path.iter().map(|s| (s.t, s.theta)).collect(), style: Style::Line });
    Ok(Plot {
        title: format!("Heavy symmetric top, spin {}: theta nods between {} and {}", short(w3), short(lo), short(hi)),
        rows: vec![vec![left, right]],
        legend: vec![(".".into(), "the two turning tilts".into())],
    })
}
