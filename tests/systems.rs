//! The systems of `exercises/systems.json` (the lab's presets): their accelerations, derived
//! from positions or a Lagrangian by exact derivatives (Hamilton's equations for those given
//! by H), and their constraint multipliers, against equations of motion worked out by hand,
//! over random parameters and states; rings of springs up to eleven masses; invariants along
//! integrations.

use lagrange::models::{ModelSpec, Systems, build, compute_checked};
use lagrange::physics::lagrangian::{State, accelerations, energy, momenta};
use lagrange::rng::SplitMix64;

fn systems() -> Systems {
    lagrange::course::bundled().course.systems
}

/// Hand-derived q̈ for each preset: (name, parameters → state → q̈).
type Hand = fn(&[f64], &State) -> Vec<f64>;

fn hand_written() -> Vec<(&'static str, Hand)> {
    vec![
        ("pendulum", |p, s| vec![-(p[2] / p[1]) * s.q[0].sin()]),
        ("double-pendulum", |p, s| {
            let f = lagrange::physics::systems::double_pendulum(p[0], p[1], p[2], p[3], p[4]);
            let d = f(0.0, &[s.q[0], s.q[1], s.qd[0], s.qd[1]]);
            vec![d[2], d[3]]
        }),
        ("ring-of-three", |p, s| {
            let (k, m) = (p[0], p[1]);
            (0..3).map(|i| k / m * (s.q[(i + 1) % 3] + s.q[(i + 2) % 3] - 2.0 * s.q[i])).collect()
        }),
        ("kapitza", |p, s| {
            // Pivot at a cos(Ωt): the bob feels g − a Ω² cos(Ωt).
            let (l, g, a, w) = (p[1], p[2], p[3], p[4]);
            vec![-(g - a * w * w * (w * s.t).cos()) / l * s.q[0].sin()]
        }),
        ("central-potential", |p, s| {
            let (m, k) = (p[0], p[1]);
            let (r, rd, phid) = (s.q[0], s.qd[0], s.qd[1]);
            vec![r * phid * phid - k / (m * r * r), -2.0 * rd * phid / r]
        }),
        ("ring-two-masses", |p, s| {
            let (m1, m2, r, k, l0) = (p[0], p[1], p[2], p[3], p[4]);
            let f = k * r * (r * (s.q[1] - s.q[0]) - l0);
            vec![f / (m1 * r * r), -f / (m2 * r * r)]
        }),
        ("charged-particle", |p, s| {
            let (m, q, b, v0) = (p[0], p[1], p[2], p[3]);
            vec![(q * b * s.qd[1] - q * v0 * s.q[0]) / m, (-q * b * s.qd[0] - q * v0 * s.q[1]) / m]
        }),
        ("rotating-frame", |p, s| {
            let (w, om) = (p[2], p[1]);
            let c = om * om - w * w;
            vec![2.0 * om * s.qd[1] + c * s.q[0], -2.0 * om * s.qd[0] + c * s.q[1]]
        }),
        ("relativistic-particle", |p, s| {
            let (m, c, k) = (p[0], p[1], p[2]);
            let gamma = 1.0 / (1.0 - s.qd[0] * s.qd[0] / (c * c)).sqrt();
            vec![-k * s.q[0] / (m * gamma.powi(3))]
        }),
        ("bead-on-sphere", |p, s| {
            // m a = −m g ẑ + λ x, with λ fixed by d²g/dt² = |v|² + x·a = 0.
            let (m, r, g) = (p[0], p[1], p[2]);
            let v2: f64 = s.qd.iter().map(|v| v * v).sum();
            let lambda = m * (g * s.q[2] - v2) / (r * r);
            (0..3).map(|i| lambda * s.q[i] / m - if i == 2 { g } else { 0.0 }).collect()
        }),
        ("damped-oscillator", |p, s| vec![(-p[1] * s.q[0] - p[2] * s.qd[0]) / p[0]]),
        ("bead-on-hoop", |p, s| {
            let (r, g, om) = (p[1], p[2], p[3]);
            let th = s.q[0];
            vec![th.sin() * (om * om * th.cos() - g / r)]
        }),
        ("cylinder-on-incline", |p, _| {
            // Rolling: a = g sin α/(1 + I/(mR²)) down the slope, φ̈ = a/R.
            let (m, i, r, g, alpha) = (p[0], p[1], p[2], p[3], p[4]);
            let a = g * alpha.sin() / (1.0 + i / (m * r * r));
            vec![a, a / r]
        }),
        ("loop-track", |p, s| vec![0.0, p[2] * s.q[1].sin() / p[1]]),
        ("skier-line", |p, _| {
            // Only the component of −γ e_x along the skis (cos β, sin β) survives.
            let (gamma, beta) = (p[1], p[2]);
            vec![-gamma * beta.cos() * beta.cos(), -gamma * beta.cos() * beta.sin()]
        }),
        ("ring-chord-spring", |p, s| {
            let (m1, m2, k) = (p[0], p[1], p[3]);
            let sin = s.q[1].sin();
            vec![-k * sin / m1, -k * (m1 + m2) * sin / (m1 * m2)]
        }),
        ("homogeneous-kinetic", |p, s| {
            // d/dt(c n |v|^(n−1) sgn v) = c n (n − 1) |v|^(n−2) a = −k x.
            let (c, n, k) = (p[0], p[1], p[2]);
            vec![-k * s.q[0] / (c * n * (n - 1.0) * s.qd[0].abs().powf(n - 2.0))]
        }),
        ("driven-oscillator", |p, s| vec![(-p[1] * s.q[0] + p[2] * (p[3] * s.t).sin()) / p[0]]),
        ("relativistic-free", |_, _| vec![0.0]),
        ("free-polar", |_, s| {
            let (r, rd, phid) = (s.q[0], s.qd[0], s.qd[1]);
            vec![r * phid * phid, -2.0 * rd * phid / r]
        }),
        ("oscillator-gqq", |p, s| vec![-p[1] * s.q[0] / p[0]]),
        ("free-spherical", |_, s| {
            let (r, th) = (s.q[0], s.q[1]);
            let (rd, thd, phid) = (s.qd[0], s.qd[1], s.qd[2]);
            vec![
                r * thd * thd + r * th.sin().powi(2) * phid * phid,
                -2.0 * rd * thd / r + th.sin() * th.cos() * phid * phid,
                -2.0 * rd * phid / r - 2.0 * thd * phid / th.tan(),
            ]
        }),
        ("oscillator", |p, s| vec![-p[1] * p[1] * s.q[0]]),
        ("free-particle", |_, _| vec![0.0]),
        ("falling-particle", |p, _| vec![-p[1]]),
        ("two-body-line", |p, s| {
            let (m1, m2, k, l0) = (p[0], p[1], p[2], p[3]);
            vec![0.0, -k * (s.q[1] - l0) * (m1 + m2) / (m1 * m2)]
        }),
        ("three-body-line", |_, _| vec![0.0; 3]),
        ("relativistic-central", |p, s| {
            // d(mγv)/dt = F gives a = (F − (F·v) v/c²)/(mγ); F = −k r̂/r², in polar components.
            let (m, c, k) = (p[0], p[1], p[2]);
            let (r, rd, thd) = (s.q[0], s.qd[0], s.qd[1]);
            let gamma = 1.0 / (1.0 - (rd * rd + r * r * thd * thd) / (c * c)).sqrt();
            let (fr, fv) = (-k / (r * r), -k * rd / (r * r));
            let a_r = (fr - fv * rd / (c * c)) / (m * gamma);
            let a_t = (-fv * r * thd / (c * c)) / (m * gamma);
            vec![a_r + r * thd * thd, (a_t - 2.0 * rd * thd) / r]
        }),
        ("kepler-radial", |p, s| {
            let (mu, k, j, r) = (p[0], p[1], p[2], s.q[0]);
            vec![(-k / (r * r) + j * j / (mu * r * r * r)) / mu]
        }),
        ("caldirola-kanai", |p, s| vec![-p[2] * s.qd[0] - p[1] * s.q[0] / p[0]]),
        ("gauge-oscillator", |p, s| vec![-p[1] * s.q[0] / p[0]]),
        ("elevator", |p, _| vec![-p[1] - p[2]]),
        ("spinning-frame", |p, s| {
            let (w, alpha) = (p[1] + p[2] * s.t, p[2]);
            let (x, y, xd, yd) = (s.q[0], s.q[1], s.qd[0], s.qd[1]);
            vec![w * w * x + 2.0 * w * yd + alpha * y, w * w * y - 2.0 * w * xd - alpha * x]
        }),
        ("kapitza-scaled", |p, s| vec![-(p[0] * s.t.cos() + p[1]) * s.q[0].sin()]),
    ]
}

/// Hand-derived Hamilton's equations `(q̇, ṗ)` for the presets given by H: (parameters, q, p).
type HandFlow = fn(&[f64], &[f64], &[f64]) -> Vec<f64>;

fn hand_written_flows() -> Vec<(&'static str, HandFlow)> {
    vec![
        ("pendulum-hamiltonian", |a, q, p| {
            let (m, l, g) = (a[0], a[1], a[2]);
            vec![p[0] / (m * l * l), -m * g * l * q[0].sin()]
        }),
        ("oscillator-phase-circle", |a, q, p| vec![a[0] * p[0], -a[0] * q[0]]),
        ("free-particle-3d", |a, _, p| vec![p[0] / a[0], p[1] / a[0], p[2] / a[0], 0.0, 0.0, 0.0]),
        ("inverted-oscillator", |a, q, p| vec![a[0] * p[0], a[0] * q[0]]),
        ("squeeze", |a, q, p| vec![a[0] * q[0], -a[0] * p[0]]),
        ("line-scaling", |a, _, p| vec![p[0] / a[0], 0.0]),
    ]
}

/// Puts a random state where the preset's oracle holds: on its constraints, below the speed
/// of light, away from coordinate singularities.
fn prepare(name: &str, r: &mut SplitMix64, p: &mut [f64], s: &mut State) {
    match name {
        "central-potential" | "free-polar" | "kepler-radial" | "relativistic-central" => s.q[0] = r.uniform(0.5, 3.0),
        "free-spherical" => {
            s.q[0] = r.uniform(0.5, 3.0);
            s.q[1] = r.uniform(0.3, 2.8);
        }
        "relativistic-particle" => s.qd[0] = r.uniform(-0.9, 0.9) * p[1],
        "relativistic-free" => s.qd[0] = r.uniform(-0.9, 0.9) * p[1],
        "homogeneous-kinetic" => {
            p[1] = r.uniform(1.5, 4.0);
            s.qd[0] = r.uniform(0.3, 0.9) * if r.next_f64() < 0.5 { -1.0 } else { 1.0 };
        }
        "bead-on-sphere" => {
            // On the sphere, moving along it.
            let norm = s.q.iter().map(|x| x * x).sum::<f64>().sqrt();
            s.q.iter_mut().for_each(|x| *x *= p[1] / norm);
            let radial = s.q.iter().zip(&s.qd).map(|(x, v)| x * v).sum::<f64>() / (p[1] * p[1]);
            let q = s.q.clone();
            s.qd.iter_mut().zip(&q).for_each(|(v, x)| *v -= radial * x);
        }
        "cylinder-on-incline" => {
            s.q[1] = s.q[0] / p[2];
            s.qd[1] = s.qd[0] / p[2];
        }
        "loop-track" => {
            s.q[0] = p[1];
            s.qd[0] = 0.0;
        }
        "skier-line" => {
            let (c, sn) = (p[2].cos(), p[2].sin());
            s.q = vec![s.q[0] * c, s.q[0] * sn];
            s.qd = vec![s.qd[0] * c, s.qd[0] * sn];
        }
        _ => {}
    }
    if name == "relativistic-central" {
        // |v| below c.
        let v = (s.qd[0].powi(2) + (s.q[0] * s.qd[1]).powi(2)).sqrt();
        let f = r.uniform(0.1, 0.9) * p[1] / v.max(1e-9);
        s.qd.iter_mut().for_each(|x| *x *= f);
    }
}

/// The multipliers worked out by hand for the presets with constraints (of L + λ g).
fn hand_multipliers(name: &str, p: &[f64], s: &State) -> Option<f64> {
    match name {
        "bead-on-sphere" => {
            // m a = −m g ẑ + λ x with |v|² + x·a = 0.
            let v2: f64 = s.qd.iter().map(|v| v * v).sum();
            Some(p[0] * (p[2] * s.q[2] - v2) / (p[1] * p[1]))
        }
        "cylinder-on-incline" => {
            // I φ̈ = −λ R: the friction force.
            let (m, i, r, g, alpha) = (p[0], p[1], p[2], p[3], p[4]);
            let a = g * alpha.sin() / (1.0 + i / (m * r * r));
            Some(-i * a / (r * r))
        }
        // Radial, with r̈ = 0 on the track: 0 = m R θ̇² − m g cos θ + λ.
        "loop-track" => Some(p[0] * p[2] * s.q[1].cos() - p[0] * p[1] * s.qd[1] * s.qd[1]),
        "skier-line" => Some(p[0] * p[1] * p[2].sin()),
        _ => None,
    }
}

#[test]
fn every_preset_accelerates_as_the_hand_derived_equations_say() {
    let lib = systems();
    let (hand, flows) = (hand_written(), hand_written_flows());
    let mut names: Vec<&str> = hand.iter().map(|h| h.0).chain(flows.iter().map(|h| h.0)).collect();
    names.sort_unstable();
    let mut presets: Vec<&str> = lib.names().map(String::as_str).collect();
    presets.sort_unstable();
    assert_eq!(names, presets, "a hand-written oracle for every preset");
    let mut r = SplitMix64::new(21);
    for (name, f) in hand {
        let sys = lib.get(name).unwrap();
        for _ in 0..200 {
            let mut p: Vec<f64> = sys.params.iter().map(|_| r.uniform(0.3, 3.0)).collect();
            let n = sys.dof();
            let mut s = State {
                q: (0..n).map(|_| r.uniform(-2.0, 2.0)).collect(),
                qd: (0..n).map(|_| r.uniform(-0.9, 0.9)).collect(),
                t: r.uniform(0.0, 5.0),
            };
            prepare(name, &mut r, &mut p, &mut s);
            let b = sys.bind(&p);
            let motion = accelerations(&b, &s).unwrap();
            let (got, want) = (motion.qdd, f(&p, &s));
            if let Some(lambda) = hand_multipliers(name, &p, &s) {
                let m = motion.multipliers[0];
                assert!((m - lambda).abs() <= 1e-12 * (1.0 + lambda.abs()), "{name} {p:?} {s:?}: λ {m} vs {lambda}");
            }
            for i in 0..n {
                let scale = 1.0 + want[i].abs();
                assert!((got[i] - want[i]).abs() <= 1e-12 * scale, "{name} {p:?} {s:?}: {got:?} vs {want:?}");
            }
        }
    }
    for (name, f) in flows {
        let sys = lib.get(name).unwrap();
        assert!(sys.is_hamiltonian(), "{name}");
        for _ in 0..200 {
            let a: Vec<f64> = sys.params.iter().map(|_| r.uniform(0.3, 3.0)).collect();
            let n = sys.dof();
            let q: Vec<f64> = (0..n).map(|_| r.uniform(-2.0, 2.0)).collect();
            let p: Vec<f64> = (0..n).map(|_| r.uniform(-2.0, 2.0)).collect();
            let (dq, dp) = lagrange::physics::hamiltonian::flow(&sys.bind(&a), &q, &p, 0.0);
            let got: Vec<f64> = dq.into_iter().chain(dp).collect();
            let want = f(&a, &q, &p);
            for (g, w) in got.iter().zip(&want) {
                assert!((g - w).abs() <= 1e-12 * (1.0 + w.abs()), "{name} {a:?} {q:?} {p:?}: {got:?} vs {want:?}");
            }
        }
    }
}

#[test]
fn rings_of_two_to_eleven_springs_have_one_zero_mode() {
    for n in 2..=11usize {
        let coords: Vec<String> = (1..=n).map(|i| format!("\"x{i}\"")).collect();
        let springs: Vec<String> = (1..=n).map(|i| format!("(x{} - x{i})^2", i % n + 1)).collect();
        let kinetic: Vec<String> = (1..=n).map(|i| format!("dx{i}^2")).collect();
        let json = format!(
            r#"{{"op": "modes", "at": "rest", "system": {{"name": "ring", "coordinates": [{}],
                "params": [{{"name": "k"}}, {{"name": "m"}}],
                "lagrangian": "m ({})/2 - k ({})/2", "equilibria": [{{"name": "rest", "q": {{}}}}]}}}}"#,
            coords.join(", "),
            kinetic.join(" + "),
            springs.join(" + ")
        );
        let spec: ModelSpec = serde_json::from_str(&json).unwrap();
        let model = build(&spec, &Systems::default()).unwrap();
        let mut r = SplitMix64::new(n as u64);
        for _ in 0..20 {
            let (k, m) = (r.uniform(0.1, 10.0), r.uniform(0.1, 10.0));
            let got = compute_checked(model.as_ref(), &[k, m, 0.0]).unwrap();
            let mut want: Vec<f64> = (0..n)
                .map(|j| 2.0 * k / m * (1.0 - (2.0 * std::f64::consts::PI * j as f64 / n as f64).cos()))
                .collect();
            want.sort_by(f64::total_cmp);
            assert_eq!(got.numbers()[0], 0.0, "n = {n}: the zero mode is exact");
            for (a, b) in got.numbers().iter().zip(&want) {
                assert!((a - b).abs() <= 1e-11 * (k / m), "n = {n}: {a} vs {b}");
            }
        }
    }
}

#[test]
fn energy_and_cyclic_momenta_are_conserved_along_integrations() {
    let lib = systems();
    // A Kepler orbit in polar coordinates: φ is cyclic, so p_φ = m r² φ̇ stays put.
    let sys = lib.get("central-potential").unwrap();
    let p = [1.3, 2.0];
    let b = sys.bind(&p);
    let s0 = State { q: vec![1.0, 0.0], qd: vec![0.1, 1.1], t: 0.0 };
    let ev = lagrange::models::mechanics::evolve(&b, &s0, 30.0).unwrap();
    let (e0, l0) = (energy(&b, &s0), momenta(&b, &s0)[1]);
    for s in &ev.samples {
        assert!((energy(&b, s) - e0).abs() <= 1e-9 * e0.abs(), "energy drifts at t = {}", s.t);
        assert!((momenta(&b, s)[1] - l0).abs() <= 1e-9 * l0.abs(), "p_φ drifts at t = {}", s.t);
    }
    // The bead on the spinning hoop is time-dependent in the lab, not in L: its energy
    // function (Jacobi's integral) is conserved.
    let hoop = lib.get("bead-on-hoop").unwrap();
    let hp = [1.0, 0.5, 9.81, 7.0];
    let b = hoop.bind(&hp);
    let ev = lagrange::models::mechanics::evolve(&b, &State { q: vec![0.3], qd: vec![0.0], t: 0.0 }, 20.0).unwrap();
    assert!(ev.max_energy_error < 1e-9, "{}", ev.max_energy_error);
    // Two masses on a ring: total angular momentum p_φ1 + p_φ2 is conserved (rotation).
    let ring = lib.get("ring-two-masses").unwrap();
    let rp = [1.0, 2.0, 1.0, 3.0, 1.0];
    let b = ring.bind(&rp);
    let s0 = State { q: vec![0.0, 1.4], qd: vec![0.5, -0.1], t: 0.0 };
    let total = |s: &State| momenta(&b, s).iter().sum::<f64>();
    let ev = lagrange::models::mechanics::evolve(&b, &s0, 20.0).unwrap();
    for s in &ev.samples {
        assert!((total(s) - total(&s0)).abs() <= 1e-10, "{} vs {}", total(s), total(&s0));
    }
    // Its relative oscillation has ω² = k/μ.
    let osc = lagrange::physics::lagrangian::oscillations(&b, &[0.0, 1.0], 0.0).unwrap();
    let mu = rp[0] * rp[1] / (rp[0] + rp[1]);
    assert_eq!(osc.omega_squared[0], 0.0);
    assert!((osc.omega_squared[1] - rp[3] / mu).abs() < 1e-12 * rp[3] / mu);
}

#[test]
fn a_gauge_term_leaves_modes_alone_and_driven_systems_have_none() {
    let modes = |lagrangian: &str| {
        let json = format!(
            r#"{{"op": "modes", "at": "rest", "system": {{"name": "pair", "coordinates": ["x", "y"],
                "params": [{{"name": "k1"}}, {{"name": "k2"}}, {{"name": "c"}}, {{"name": "b"}}],
                "lagrangian": "{lagrangian}", "equilibria": [{{"name": "rest", "q": {{"x": "0.1", "y": "-0.1"}}}}]}}}}"#
        );
        build(&serde_json::from_str(&json).unwrap(), &Systems::default()).unwrap()
    };
    let plain = modes("(dx^2 + dy^2)/2 - (k1 x^2 + k2 y^2 + c x y)/2");
    // + d/dt(b t x y): shifts ∂L/∂q and the momenta, not the equations of motion.
    let gauged = modes("(dx^2 + dy^2)/2 - (k1 x^2 + k2 y^2 + c x y)/2 + b (x y + t (dx y + x dy))");
    let mut r = SplitMix64::new(8);
    for _ in 0..100 {
        let (k1, k2, b) = (r.uniform(1.0, 5.0), r.uniform(1.0, 5.0), r.uniform(-3.0, 3.0));
        let c = r.uniform(-1.0, 1.0) * (k1 * k2).sqrt();
        let t = r.uniform(0.0, 10.0);
        let want = compute_checked(plain.as_ref(), &[k1, k2, c, b, t]).unwrap();
        let got = compute_checked(gauged.as_ref(), &[k1, k2, c, b, t]).unwrap();
        for (g, w) in got.numbers().iter().zip(want.numbers()) {
            assert!((g - w).abs() <= 1e-12 * w.abs(), "b = {b}: {got:?} vs {want:?}");
        }
    }
    // Driven (Kapitza) and time-scaled (e^{γt} L) systems change their linearization with time.
    let lib = systems();
    for name in ["kapitza", "caldirola-kanai"] {
        let sys = lib.get(name).unwrap();
        let p: Vec<f64> = sys.params.iter().map(|_| 1.0).collect();
        let err = lagrange::physics::lagrangian::oscillations(&sys.bind(&p), &vec![0.0; sys.dof()], 0.0).unwrap_err();
        assert!(err.to_string().contains("change with time"), "{name}: {err}");
    }
    // Only a system whose L mentions t is checked numerically; the others promise it.
    use lagrange::physics::lagrangian::Lagrangian;
    for name in lib.names() {
        let sys = lib.get(name).unwrap();
        let p: Vec<f64> = sys.params.iter().map(|_| 1.0).collect();
        let bound = sys.bind(&p);
        if !bound.may_depend_on_time() {
            // Then L is the same at any time, at any state.
            let (q, qd): (Vec<f64>, Vec<f64>) = (vec![0.3; sys.dof()], vec![-0.2; sys.dof()]);
            assert_eq!(bound.value(&q, &qd, 0.0_f64).to_bits(), bound.value(&q, &qd, 7.3_f64).to_bits(), "{name}");
        }
    }
    for name in ["kapitza", "caldirola-kanai", "bead-on-hoop"] {
        assert!(
            lib.get(name).unwrap().bind(&[1.0; 8][..lib.get(name).unwrap().params.len()]).may_depend_on_time(),
            "{name}"
        );
    }
    // The gauge oscillator preset: ω² = k/m, not (k − 2b)/m.
    let sys = lib.get("gauge-oscillator").unwrap();
    let osc = lagrange::physics::lagrangian::oscillations(&sys.bind(&[2.0, 5.0, 0.7]), &[0.0], 3.0).unwrap();
    assert!((osc.omega_squared[0] - 2.5).abs() < 1e-13, "{:?}", osc.omega_squared);
}
