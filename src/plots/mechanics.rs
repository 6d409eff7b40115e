//! The plots themselves, one builder each.

use super::{Params, PlotError, PlotSpec, get, positive, result_entry, short, solve};
use crate::physics::ode;
use crate::plot::{Layer, Panel, Plot, Style};
use std::f64::consts::PI;

pub static PLOTS: &[PlotSpec] = &[
    PlotSpec {
        name: "levi-civita",
        about: "the values of ε_ijk ε_ilm (9×9, rows (j,k), columns (l,m)) and of ε_ijk ε_ijm (3×3)",
        params: &[],
        build: levi_civita,
    },
    PlotSpec {
        name: "pendulum",
        about: "phase portrait on the cylinder: librations, rotations, the separatrix, centre and saddles",
        params: &[
            ("g", 9.81, "gravitational acceleration"),
            ("l", 1.0, "length"),
            ("theta0", 1.0, "trajectory start angle (rad)"),
            ("p0", 0.0, "trajectory start momentum (per m l², i.e. θ̇)"),
            ("t", 2.0, "trajectory duration"),
        ],
        build: pendulum,
    },
    PlotSpec {
        name: "oscillator",
        about: "harmonic-oscillator orbits: ellipses in (q, p), circles in (ω q, p)",
        params: &[("omega", 2.0, "angular frequency")],
        build: oscillator,
    },
    PlotSpec {
        name: "damped",
        about: "under-, critically and over-damped trajectories in phase space",
        params: &[("omega", 1.0, "undamped angular frequency"), ("q0", 1.0, "start position"), ("t", 12.0, "duration")],
        build: damped,
    },
    PlotSpec {
        name: "kapitza",
        about: "the inverted pendulum on a vibrating pivot, started near the top: does it stay up?",
        params: &[
            ("g", 9.81, "gravitational acceleration"),
            ("l", 0.2, "length"),
            ("a", 0.02, "drive amplitude"),
            ("omega", 200.0, "drive angular frequency"),
            ("phi0", 0.1, "start angle from the upward vertical"),
            ("t", 2.0, "duration"),
        ],
        build: kapitza,
    },
    PlotSpec {
        name: "kepler",
        about: "effective potential with the energy and turning points, and the orbit in the plane",
        params: &[
            ("k", 1.0, "force constant"),
            ("mu", 1.0, "reduced mass"),
            ("E", -0.3, "energy"),
            ("J", 0.9, "angular momentum"),
        ],
        build: kepler,
    },
    PlotSpec {
        name: "double-pendulum",
        about: "the two normal modes as sketches, and a chaotic trajectory at high energy",
        params: &[
            ("g", 9.81, "gravitational acceleration"),
            ("l", 1.0, "rod length"),
            ("theta0", 2.0, "start angles (rad)"),
            ("t", 20.0, "duration"),
        ],
        build: double_pendulum,
    },
    PlotSpec {
        name: "chain",
        about: "dispersion ω(q) of a ring of springs with the discrete modes marked",
        params: &[("n", 8.0, "number of masses"), ("k", 1.0, "spring constant"), ("m", 1.0, "mass")],
        build: chain,
    },
    PlotSpec {
        name: "legendre",
        about: "f(v) (|v|^β/β, |v| or e^v) with the tangent of slope p and its intercept, and Lf beside it",
        params: &[
            ("beta", 3.0, "exponent β > 1 (kind 0)"),
            ("p", 1.5, "slope"),
            ("kind", 0.0, "0: |v|^β/β, 1: |v|, 2: e^v"),
        ],
        build: legendre,
    },
    PlotSpec {
        name: "rigid-body",
        about: "ω1, ω2, ω3 for a spin near each principal axis, and the polhodes",
        params: &[
            ("I1", 1.0, "smallest moment"),
            ("I2", 2.0, "middle moment"),
            ("I3", 3.0, "largest moment"),
            ("omega0", 1.0, "spin rate"),
            ("eps", 0.02, "initial wobble"),
            ("t", 40.0, "duration"),
        ],
        build: rigid_body,
    },
];

/// The contractions as grids of signs: where they are +1, −1 (or 2) and 0. Index pairs are
/// numbered n = 3(a − 1) + b, so 1 = (1,1), 2 = (1,2), …, 9 = (3,3).
fn levi_civita(_: &Params, results: bool) -> Result<Plot, PlotError> {
    use crate::physics::tensor::{eps_eps_one, eps_eps_two, for_each_assignment};
    let glyph = |v: f64| {
        if v > 0.5 {
            '+'
        } else if v < -0.5 {
            '-'
        } else {
            '.'
        }
    };
    let mut one = Vec::new();
    for_each_assignment(4, |x| {
        let row = (3 * (x[0] - 1) + x[1]) as f64;
        let col = (3 * (x[2] - 1) + x[3]) as f64;
        one.push((col, 10.0 - row, glyph(eps_eps_one(x[0], x[1], x[2], x[3]))));
    });
    let mut two = Vec::new();
    for_each_assignment(2, |x| two.push((x[1] as f64, 4.0 - x[0] as f64, glyph(eps_eps_two(x[0], x[1])))));
    let mut left = Panel::new("ε_ijk ε_ilm: rows (j,k), columns (l,m)", (0.5, 9.5), (0.5, 9.5), "11 12 13 21 … 33", "")
        .with(Layer::Marks { points: one });
    let mut right = Panel::new("ε_ijk ε_ijm: rows k, columns m", (0.5, 3.5), (0.5, 3.5), "1 2 3", "")
        .with(Layer::Marks { points: two });
    left.ticks = false;
    right.ticks = false;
    // The grids are the values; which deltas they are (2.10's identities) is the result.
    if !results {
        return Ok(Plot {
            title: "Levi-Civita contractions: + is positive, - is negative, . is 0".into(),
            rows: vec![vec![left, right]],
            legend: vec![("".into(), "pairs in reading order 11, 12, 13, 21, …, 33".into())],
        });
    }
    Ok(Plot {
        title: "Levi-Civita contractions: + is +1 (or 2), - is −1, . is 0".into(),
        rows: vec![vec![left, right]],
        legend: vec![
            ("+".into(), "(l,m) = (j,k), j ≠ k: δ_jl δ_km".into()),
            ("-".into(), "(l,m) = (k,j), j ≠ k: −δ_jm δ_kl".into()),
            ("".into(), "pairs in reading order 11, 12, 13, 21, …, 33; the 3×3 panel is 2 δ_km, trace 6".into()),
        ],
    })
}

fn oscillator(p: &Params, results: bool) -> Result<Plot, PlotError> {
    let w = positive(p, "omega")?;
    let period = 2.0 * PI / w;
    let amps = [0.4, 0.8, 1.2];
    let mut left = Panel::new("(q, p)", (-1.5, 1.5), (-1.5 * w, 1.5 * w), "q", "p");
    let mut right = Panel::new("scaled (ω q, p)", (-1.5 * w, 1.5 * w), (-1.5 * w, 1.5 * w), "ω q", "p");
    right.equal_aspect = true;
    for a in amps {
        let n = 400;
        let traj = ode::yoshida4(|q: &[f64; 1]| [-w * w * q[0]], [a], [0.0], period / n as f64, n);
        left =
            left.with(Layer::Curve { points: traj.iter().map(|(q, pp)| (q[0], pp[0])).collect(), style: Style::Line });
        right = right
            .with(Layer::Curve { points: traj.iter().map(|(q, pp)| (w * q[0], pp[0])).collect(), style: Style::Line });
    }
    // The Hamiltonian flow (q̇, ṗ) = (p, −ω² q), as arrows between the orbits.
    left = left.with(Layer::Arrows { f: Box::new(move |q, pp| (pp, -w * w * q)), spacing: 8 });
    left = left.with(Layer::Marks { points: vec![(0.0, 0.0, 'o')] });
    right = right.with(Layer::Marks { points: vec![(0.0, 0.0, 'o')] });
    Ok(Plot {
        title: format!("Harmonic oscillator, ω = {}: one period per orbit (Yoshida-4)", short(w)),
        rows: vec![vec![left, right]],
        legend: std::iter::once(("o".into(), "equilibrium".into()))
            .chain(result_entry(results, "z = ω q + i p rotates at rate ω", String::new()))
            .collect(),
    })
}

fn damped(p: &Params, results: bool) -> Result<Plot, PlotError> {
    let w = positive(p, "omega")?;
    let (q0, t) = (get(p, "q0"), positive(p, "t")?.min(1000.0));
    // Which damping is critical, and the eigenvalues, are what chapter 8 asks.
    let cases = if results {
        [
            (0.4 * w, '1', "under-damped γ = 0.4ω"),
            (2.0 * w, '2', "critical γ = 2ω"),
            (4.0 * w, '3', "over-damped γ = 4ω"),
        ]
    } else {
        [(0.4 * w, '1', "weak damping"), (2.0 * w, '2', "stronger damping"), (4.0 * w, '3', "strongest damping")]
    };
    let span = q0.abs().max(1e-9) * 1.2;
    let mut panel = Panel::new("", (-span, span), (-span * w, span * w), "q", "q̇");
    let mut legend = Vec::new();
    for (gamma, glyph, what) in cases {
        let sol = solve(crate::physics::systems::damped_oscillator(w * w, gamma), [q0, 0.0], t, t / 800.0)?;
        panel = panel
            .with(Layer::Curve { points: sol.y.iter().map(|y| (y[0], y[1])).collect(), style: Style::Glyph(glyph) });
        legend.push((glyph.to_string(), what.to_string()));
    }
    panel = panel.with(Layer::Marks { points: vec![(q0, 0.0, '@'), (0.0, 0.0, 'o')] });
    legend.push(("@".into(), "start".into()));
    legend.push(("o".into(), "rest".into()));
    Ok(Plot {
        title: if results {
            format!("Damped oscillator, ω = {}: λ = −γ/2 ± √(γ²/4 − ω²)", short(w))
        } else {
            format!("Damped oscillator, ω = {}", short(w))
        },
        rows: vec![vec![panel]],
        legend,
    })
}

/// Runs the driven pendulum and says whether it stayed near the top (|φ| < 1 rad).
pub fn kapitza_run(
    g: f64,
    l: f64,
    a: f64,
    omega: f64,
    phi0: f64,
    t: f64,
) -> Result<(Vec<(f64, f64)>, bool), PlotError> {
    let drive_period = 2.0 * PI / omega;
    let sol = solve(crate::physics::systems::kapitza(g, l, a, omega), [phi0, 0.0], t, drive_period / 20.0)?;
    let points: Vec<(f64, f64)> = sol.t.iter().zip(&sol.y).map(|(t, y)| (*t, y[0])).collect();
    let stable = points.iter().all(|(_, phi)| phi.abs() < 1.0);
    Ok((points, stable))
}

fn kapitza(p: &Params, results: bool) -> Result<Plot, PlotError> {
    let (g, l, a, w) = (positive(p, "g")?, positive(p, "l")?, positive(p, "a")?, positive(p, "omega")?);
    let (phi0, t) = (get(p, "phi0"), positive(p, "t")?.min(100.0));
    let (points, stable) = kapitza_run(g, l, a, w, phi0, t)?;
    let (lhs, rhs) = (a * a * w * w, 2.0 * g * l);
    let verdict = if stable { "stays up" } else { "falls" };
    let ymax = points.iter().map(|(_, y)| y.abs()).fold(phi0.abs(), f64::max).clamp(0.2, PI) * 1.1;
    let panel = Panel::new("", (0.0, t), (-ymax, ymax), "t (s)", "φ (rad) from the top")
        .with(Layer::Curve { points, style: Style::Line });
    // What the simulation did is the dynamics; the criterion that predicts it is 2.15's result.
    if !results {
        return Ok(Plot {
            title: format!("Kapitza pendulum started {} rad from the top: it {verdict}", short(phi0)),
            rows: vec![vec![panel]],
            legend: Vec::new(),
        });
    }
    Ok(Plot {
        title: format!(
            "Kapitza pendulum: {verdict}; a²ω² = {} {} 2gl = {}",
            short(lhs),
            if lhs > rhs { ">" } else { "<" },
            short(rhs)
        ),
        rows: vec![vec![panel]],
        legend: vec![(
            "criterion".into(),
            "(a/l)² > 2 (ω_g/ω)², ω_g² = g/l, predicts a stable inverted position".into(),
        )],
    })
}

fn kepler(p: &Params, results: bool) -> Result<Plot, PlotError> {
    let (k, mu, e, j) = (positive(p, "k")?, positive(p, "mu")?, get(p, "E"), positive(p, "J")?);
    if e.is_nan() || e >= 0.0 {
        return Err(PlotError::Params(format!(
            "E = {} must be negative for a bound orbit",
            crate::numbers::format_number(e)
        )));
    }
    let ueff = |r: f64| j * j / (2.0 * mu * r * r) - k / r;
    // Turning points: E r² + k r − J²/2μ = 0.
    let disc = k * k + 2.0 * e * j * j / mu;
    if disc < 0.0 {
        return Err(PlotError::Params(format!(
            "E = {} is below the minimum of the effective potential, {}",
            crate::numbers::format_number(e),
            short(-mu * k * k / (2.0 * j * j))
        )));
    }
    let (r_minus, r_plus) = ((-k + disc.sqrt()) / (2.0 * e), (-k - disc.sqrt()) / (2.0 * e));
    let rmax = r_plus * 1.4;
    let rs: Vec<f64> = (1..=400).map(|i| rmax * i as f64 / 400.0).collect();
    let umin = -mu * k * k / (2.0 * j * j);
    let curve: Vec<(f64, f64)> = rs.iter().map(|r| (*r, ueff(*r))).collect();
    let left = Panel::new("effective potential", (0.0, rmax), (umin * 1.3, -umin * 1.5), "r", "U_eff")
        .with(Layer::Curve { points: curve, style: Style::Line })
        .with(Layer::Curve { points: vec![(0.0, e), (rmax, e)], style: Style::Glyph('=') })
        .with(Layer::Marks { points: vec![(r_minus, e, '<'), (r_plus, e, '>')] });
    // The orbit, from perihelion, integrated over one period T = 2π √(μ a³/k).
    let a = -k / (2.0 * e);
    let period = 2.0 * PI * (mu * a * a * a / k).sqrt();
    let v = j / (mu * r_minus);
    let sol = solve(crate::physics::systems::kepler(k, mu), [r_minus, 0.0, 0.0, v], period, period / 400.0)?;
    let orbit: Vec<(f64, f64)> = sol.y.iter().map(|s| (s[0], s[1])).collect();
    let ecc = (1.0 + 2.0 * e * j * j / (mu * k * k)).max(0.0).sqrt();
    // a, T and e are chapter 7's answers (the period here is 7.5's at its own numbers).
    let mut right = Panel::new(
        &if results { format!("orbit, e = {}", short(ecc)) } else { "orbit".to_string() },
        (-r_plus * 1.2, r_minus * 1.5),
        (-a * 1.1, a * 1.1),
        "x",
        "y",
    )
    .with(Layer::Curve { points: orbit, style: Style::Line })
    .with(Layer::Marks { points: vec![(0.0, 0.0, '*'), (r_minus, 0.0, 'p'), (-r_plus, 0.0, 'a')] });
    right.equal_aspect = true;
    Ok(Plot {
        title: if results {
            format!("Kepler orbit: E = {}, J = {}, a = {}, T = {}", short(e), short(j), short(a), short(period))
        } else {
            format!("Kepler orbit: E = {}, J = {}, one period", short(e), short(j))
        },
        rows: vec![vec![left, right]],
        legend: vec![
            ("=".into(), "energy E".into()),
            ("< >".into(), "turning points".into()),
            ("*".into(), "centre of force".into()),
            ("p a".into(), "perihelion, aphelion".into()),
        ],
    })
}

fn double_pendulum(p: &Params, results: bool) -> Result<Plot, PlotError> {
    let (g, l, th0, t) = (positive(p, "g")?, positive(p, "l")?, get(p, "theta0"), positive(p, "t")?.min(200.0));
    let modes = crate::physics::oscillations::double_pendulum(1.0, 1.0, l, l, g)?;
    let mut sketch = Panel::new("normal modes", (-2.6 * l, 2.6 * l), (-2.2 * l, 0.3 * l), "", "");
    sketch.equal_aspect = true;
    let mut marks = Vec::new();
    for (i, (shape, x0)) in modes.shapes.iter().zip([-1.3 * l, 1.3 * l]).enumerate() {
        let scale = 0.45 / shape.iter().map(|x| x.abs()).fold(0.0, f64::max);
        let (t1, t2) = (shape[0] * scale, shape[1] * scale);
        let b1 = (x0 + l * t1.sin(), -l * t1.cos());
        let b2 = (b1.0 + l * t2.sin(), b1.1 - l * t2.cos());
        let glyph = if i == 0 { '1' } else { '2' };
        sketch = sketch.with(Layer::Curve { points: vec![(x0, 0.0), b1, b2], style: Style::Glyph(glyph) });
        marks.extend([(x0, 0.0, '+'), (b1.0, b1.1, 'O'), (b2.0, b2.1, 'O')]);
    }
    sketch = sketch.with(Layer::Marks { points: marks });
    let f = crate::physics::systems::double_pendulum(1.0, 1.0, l, l, g);
    let sol = solve(f, [th0, th0, 0.0, 0.0], t, 0.01)?;
    let wrap = |x: f64| (x + PI).rem_euclid(2.0 * PI) - PI;
    let section: Vec<(f64, f64)> = sol.y.iter().map(|s| (wrap(s[0]), wrap(s[1]))).collect();
    let chaos = Panel::new(&format!("θ1, θ2 from {} rad", short(th0)), (-PI, PI), (-PI, PI), "θ1", "θ2")
        .with(Layer::Scatter { points: section, glyph: '.' });
    let w: Vec<String> = modes.omega_squared.iter().map(|x| short(x.sqrt())).collect();
    // The frequencies and mode shapes are 8.4's answers: the sketches show them, the
    // texts name them only with results.
    if !results {
        return Ok(Plot {
            title: format!("Double pendulum (equal masses, l = {}): the two normal modes", short(l)),
            rows: vec![vec![sketch, chaos]],
            legend: vec![
                ("1".into(), "slow mode".into()),
                ("2".into(), "fast mode".into()),
                (".".into(), "high-energy trajectory (dopri5)".into()),
            ],
        });
    }
    Ok(Plot {
        title: format!("Double pendulum (equal masses, l = {}): ω = {} and {} 1/s", short(l), w[0], w[1]),
        rows: vec![vec![sketch, chaos]],
        legend: vec![
            ("1".into(), "slow mode (1, √2)".into()),
            ("2".into(), "fast mode (1, −√2)".into()),
            (".".into(), "high-energy trajectory (dopri5)".into()),
        ],
    })
}

fn chain(p: &Params, results: bool) -> Result<Plot, PlotError> {
    let n = get(p, "n").round();
    if !(2.0..=200.0).contains(&n) {
        return Err(PlotError::Params(format!("n = {} must be between 2 and 200", crate::numbers::format_number(n))));
    }
    let n = n as usize;
    let (k, m) = (positive(p, "k")?, positive(p, "m")?);
    let (mm, kk) = crate::physics::oscillations::ring_matrices(n, m, k)?;
    let modes = crate::physics::oscillations::normal_modes(&mm, &kk)?;
    let top = 2.0 * (k / m).sqrt();
    let curve: Vec<(f64, f64)> =
        (0..=400).map(|i| -PI + 2.0 * PI * i as f64 / 400.0).map(|q| (q, top * (q / 2.0).sin().abs())).collect();
    // Wave numbers 2πj/n in (−π, π], sorted by |q|, paired with the core's sorted frequencies.
    let mut qs: Vec<f64> = (0..n).map(|j| (2.0 * PI * j as f64 / n as f64 + PI).rem_euclid(2.0 * PI) - PI).collect();
    qs.sort_by(|a, b| a.abs().total_cmp(&b.abs()).then(a.total_cmp(b)));
    let marks: Vec<(f64, f64, char)> = qs
        .iter()
        .zip(&modes.omega_squared)
        .map(|(q, w2)| (if *q == -PI { PI } else { *q }, w2.max(0.0).sqrt(), 'o'))
        .collect();
    let panel = Panel::new("", (-PI, PI), (0.0, top * 1.15), "wave number q", "ω")
        .with(Layer::Curve { points: curve, style: Style::Line })
        .with(Layer::Marks { points: marks });
    // The dispersion formula and the zero mode are 8.5's answers.
    Ok(Plot {
        title: if results {
            format!("Ring of {n} masses: ω(q) = 2√(k/m) |sin(q/2)|")
        } else {
            format!("Ring of {n} masses: frequency against wave number")
        },
        rows: vec![vec![panel]],
        legend: vec![(
            "o".into(),
            if results {
                "normal modes from K a = ω² M a (one zero mode)"
            } else {
                "normal modes from K a = ω² M a"
            }
            .into(),
        )],
    })
}

fn legendre(p: &Params, results: bool) -> Result<Plot, PlotError> {
    use crate::physics::legendre as lg;
    let (beta, slope, kind) = (get(p, "beta"), get(p, "p"), get(p, "kind"));
    // The function, its name, the sampled v range and the exact transform at the slope.
    type Choice = (Box<dyn Fn(f64) -> f64>, String, (f64, f64), f64);
    let (f, name, (v0, v1), lf): Choice = match kind as i64 {
        0 => {
            if !(beta > 1.0 && beta <= 10.0) {
                return Err(PlotError::Params(format!(
                    "beta = {} must be in (1, 10]",
                    crate::numbers::format_number(beta)
                )));
            }
            let lf = lg::power_over_exponent(beta, slope)?;
            (
                Box::new(move |v: f64| v.abs().powf(beta) / beta),
                format!("f(v) = |v|^{b}/{b}", b = short(beta)),
                (-2.5, 2.5),
                lf,
            )
        }
        1 => (Box::new(|v: f64| v.abs()), "f(v) = |v|".into(), (-2.5, 2.5), lg::absolute_value(slope)?),
        2 => (Box::new(|v: f64| v.exp()), "f(v) = e^v".into(), (-3.0, 2.0), lg::exponential(slope)?),
        _ => {
            return Err(PlotError::Params(format!(
                "kind = {}: use 0 for |v|^β/β, 1 for |v|, 2 for e^v",
                crate::numbers::format_number(kind)
            )));
        }
    };
    let vs: Vec<f64> = (0..=800).map(|i| v0 + (v1 - v0) * i as f64 / 800.0).collect();
    let fs: Vec<f64> = vs.iter().map(|v| f(*v)).collect();
    let ymax = fs.iter().copied().fold(0.0, f64::max);
    let mut left = Panel::new(&name, (v0, v1), (-ymax * 0.5, ymax), "v", "f")
        .with(Layer::Curve { points: vs.iter().zip(&fs).map(|(v, y)| (*v, *y)).collect(), style: Style::Line });
    let mut legend = Vec::new();
    if lf.is_finite() {
        // The tangent of slope p touches where p v − f(v) is largest; its intercept is −Lf(p).
        let touch =
            vs.iter().copied().max_by(|a, b| (slope * a - f(*a)).total_cmp(&(slope * b - f(*b)))).unwrap_or(0.0);
        left = left
            .with(Layer::Curve { points: vec![(v0, v0 * slope - lf), (v1, v1 * slope - lf)], style: Style::Glyph('~') })
            .with(Layer::Marks { points: vec![(touch, f(touch), 'o'), (0.0, -lf, 'i')] });
        legend.push(("~".into(), format!("tangent of slope {}", short(slope))));
        legend.push(("o".into(), "touching point".into()));
        legend.push(("i".into(), "intercept −Lf(p)".into()));
    }
    // The transform by the linear-time discrete algorithm, only over the slopes the samples
    // can speak for; outside them the transform is not known from these samples.
    let probe = lg::discrete_conjugate(&vs, &fs, &[0.0])?;
    let (s0, s1) = probe.trusted_slopes;
    let (p0, p1) = (s0 + 0.02 * (s1 - s0), s1 - 0.02 * (s1 - s0));
    let ps: Vec<f64> = (0..=400).map(|i| p0 + (p1 - p0) * i as f64 / 400.0).collect();
    let dc = lg::discrete_conjugate(&vs, &fs, &ps)?;
    let lmax = dc.values.iter().copied().fold(0.0, f64::max).max(0.5);
    let lmin = dc.values.iter().copied().fold(0.0, f64::min);
    let mut right = Panel::new("Lf(p) = sup (p v − f)", (p0, p1), (lmin - 0.1 * lmax, lmax * 1.1), "p", "Lf")
        .with(Layer::Curve { points: ps.iter().zip(&dc.values).map(|(a, b)| (*a, *b)).collect(), style: Style::Line });
    if lf.is_finite() {
        right = right.with(Layer::Marks { points: vec![(slope, lf, '@')] });
        legend.push(("@".into(), "(p, Lf(p))".into()));
    } else if results {
        legend.push(("".into(), format!("at p = {} the supremum is +∞: no tangent of that slope", short(slope))));
    }
    // Lf at the slope is chapter 9's answer (9.3's at the student's own p).
    let shown = name.trim_start_matches("f(v) = ");
    Ok(Plot {
        title: if results {
            format!("Legendre transform of {shown}: at p = {}, Lf(p) = {}", short(slope), short(lf))
        } else {
            format!("Legendre transform of {shown}, slope p = {}", short(slope))
        },
        rows: vec![vec![left, right]],
        legend,
    })
}

/// ω(t) for a spin near principal axis `axis` (0-based), by implicit midpoint.
pub fn rigid_body_run(i: [f64; 3], axis: usize, w0: f64, eps: f64, t: f64) -> Result<Vec<[f64; 3]>, PlotError> {
    use crate::physics::rigid_body::{Moments, euler_rhs};
    let m = Moments::distinct(i, 1e-9)?;
    let mut start = [eps * w0; 3];
    start[axis] = w0;
    let h = 0.01 / w0.abs().max(1e-9);
    let n = ((t / h) as usize).clamp(1, 2_000_000);
    Ok(ode::implicit_midpoint(|w: &[f64; 3]| euler_rhs(m, *w), start, h, n)?)
}

fn rigid_body(p: &Params, results: bool) -> Result<Plot, PlotError> {
    let i = [positive(p, "I1")?, positive(p, "I2")?, positive(p, "I3")?];
    if !(i[0] < i[1] && i[1] < i[2]) {
        return Err(PlotError::Params("give the moments in increasing order, I1 < I2 < I3".into()));
    }
    let (w0, eps, t) = (positive(p, "omega0")?, get(p, "eps"), positive(p, "t")?.min(1000.0));
    let mut panels = Vec::new();
    for axis in 0..3 {
        let traj = rigid_body_run(i, axis, w0, eps, t)?;
        let h = t / (traj.len() - 1) as f64;
        let every = (traj.len() / 600).max(1);
        let mut panel = Panel::new(&format!("spin near axis {}", axis + 1), (0.0, t), (-1.2 * w0, 1.2 * w0), "t", "ω");
        for (c, glyph) in ['1', '2', '3'].iter().enumerate() {
            let pts: Vec<(f64, f64)> =
                traj.iter().enumerate().step_by(every).map(|(k, w)| (k as f64 * h, w[c])).collect();
            panel = panel.with(Layer::Curve { points: pts, style: Style::Glyph(*glyph) });
        }
        panels.push(panel);
    }
    // Polhodes: on the energy ellipsoid of a spin w0 about axis 2, contours of |J|² in the
    // (ω1, ω3) projection; the separatrix |J|² = 2 E I2 passes through the middle axis.
    let e2 = i[1] * w0 * w0; // 2E
    let (a1, a3) = ((e2 / i[0]).sqrt(), (e2 / i[2]).sqrt());
    let j2 = move |w1: f64, w3: f64| {
        let w2sq = (e2 - i[0] * w1 * w1 - i[2] * w3 * w3) / i[1];
        if w2sq < 0.0 { f64::NAN } else { i[0] * i[0] * w1 * w1 + i[1] * i[1] * w2sq + i[2] * i[2] * w3 * w3 }
    };
    let sep = e2 * i[1];
    let levels: Vec<f64> = [0.15, 0.45, 0.7, 1.3, 1.6, 1.85]
        .iter()
        .map(|s| e2 * (i[0] + s / 2.0 * (i[2] - i[0])))
        .filter(|l| (l - sep).abs() > 1e-9 * sep)
        .collect();
    let mut polhodes = Panel::new("polhodes (|J|² on E)", (-a1 * 1.1, a1 * 1.1), (-a3 * 1.1, a3 * 1.1), "ω1", "ω3")
        .with(Layer::Contour { f: Box::new(j2), levels, emphasized: vec![sep] })
        .with(Layer::Marks {
            points: vec![(a1, 0.0, 'o'), (-a1, 0.0, 'o'), (0.0, a3, 'o'), (0.0, -a3, 'o'), (0.0, 0.0, 'x')],
        });
    polhodes.equal_aspect = false;
    let bottom = vec![panels.pop().unwrap_or_else(|| Panel::new("", (0.0, 1.0), (0.0, 1.0), "", "")), polhodes];
    let moments = format!("I = ({}, {}, {})", short(i[0]), short(i[1]), short(i[2]));
    // Which axis is unstable, and the separatrix's energy, are chapter 13's answers.
    let said = |with: &str, without: &str| if results { with.to_string() } else { without.to_string() };
    Ok(Plot {
        title: format!("Free rigid body, {moments}: {}", said("only the middle axis flips", "a spin near each axis")),
        rows: vec![panels, bottom],
        legend: vec![
            ("1 2 3".into(), "ω1 ω2 ω3".into()),
            ("#".into(), said("separatrix |J|² = 2E I2", "separatrix")),
            ("o".into(), said("stable axes 1, 3", "axes 1, 3")),
            ("x".into(), said("middle axis (seen end-on)", "axis 2 (seen end-on)")),
        ],
    })
}

/// H = θ̇²/2 − ω² cos θ (energy per m l²); the separatrix is H = ω², through the saddles.
fn pendulum(p: &Params, results: bool) -> Result<Plot, PlotError> {
    let (g, l) = (positive(p, "g")?, positive(p, "l")?);
    let w2 = g / l;
    let pmax = 2.0 * w2.sqrt() * 1.4;
    let levels: Vec<f64> = [-0.7, -0.2, 0.4, 1.6, 2.4].iter().map(|e| e * w2).collect();
    let h = move |th: f64, pp: f64| 0.5 * pp * pp - w2 * th.cos();
    // A trajectory by the symplectic Yoshida-4 method, wrapped onto the cylinder.
    let (th0, p0, t) = (get(p, "theta0"), get(p, "p0"), get(p, "t").clamp(0.0, 1000.0));
    let steps = ((t / 0.002).ceil() as usize).clamp(1, 500_000);
    let dt = t / steps as f64;
    let traj = ode::yoshida4(|q: &[f64; 1]| [-w2 * q[0].sin()], [th0], [p0], dt, steps);
    let mut segments: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    let wrap = |x: f64| (x + PI).rem_euclid(2.0 * PI) - PI;
    let mut last = f64::NAN;
    for (q, pp) in &traj {
        let th = wrap(q[0]);
        if (th - last).abs() > PI {
            segments.push(Vec::new()); // crossing the seam of the cylinder
        }
        last = th;
        if let Some(s) = segments.last_mut() {
            s.push((th, pp[0]));
        }
    }
    let end = traj.last().map_or((th0, p0), |(q, pp)| (wrap(q[0]), pp[0]));
    let mut panel = Panel::new("", (-PI, PI), (-pmax, pmax), "θ (rad)", "p = θ̇ (1/s)").with(Layer::Contour {
        f: Box::new(h),
        levels,
        emphasized: vec![w2],
    });
    for s in segments.into_iter().filter(|s| !s.is_empty()) {
        panel = panel.with(Layer::Curve { points: s, style: Style::Glyph('.') });
    }
    panel = panel
        .with(Layer::Marks { points: vec![(0.0, 0.0, 'o'), (-PI, 0.0, 'x'), (PI, 0.0, 'x'), (end.0, end.1, '@')] });
    Ok(Plot {
        title: format!("Pendulum phase portrait, g/l = {}", crate::numbers::short(w2)),
        rows: vec![vec![panel]],
        legend: vec![
            // The separatrix's energy is 9.9's answer.
            (
                "#".into(),
                if results {
                    format!("separatrix E = m g l (p = ±{} at θ = 0)", crate::numbers::short(2.0 * w2.sqrt()))
                } else {
                    "separatrix".into()
                },
            ),
            ("o".into(), "centre".into()),
            ("x".into(), "saddle".into()),
            (".".into(), "trajectory".into()),
            ("@".into(), "state".into()),
        ],
    })
}
