//! The systems of `exercises/systems.json` (the lab's presets): their accelerations, derived
//! from positions or a Lagrangian by exact derivatives, against equations of motion worked
//! out by hand, over random parameters and states; rings of springs up to eleven masses;
//! invariants along integrations.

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
    ]
}

#[test]
fn every_preset_accelerates_as_the_hand_derived_equations_say() {
    let lib = systems();
    let hand = hand_written();
    let names: Vec<&String> = lib.names().collect();
    assert_eq!(names.len(), hand.len(), "a hand-written oracle for every preset");
    let mut r = SplitMix64::new(21);
    for (name, f) in hand {
        let sys = lib.get(name).unwrap();
        for _ in 0..200 {
            let p: Vec<f64> = sys.params.iter().map(|_| r.uniform(0.3, 3.0)).collect();
            let n = sys.dof();
            let mut s = State {
                q: (0..n).map(|_| r.uniform(-2.0, 2.0)).collect(),
                qd: (0..n).map(|_| r.uniform(-0.9, 0.9)).collect(),
                t: r.uniform(0.0, 5.0),
            };
            if name == "central-potential" {
                s.q[0] = r.uniform(0.5, 3.0);
            }
            if name == "relativistic-particle" {
                s.qd[0] = r.uniform(-0.9, 0.9) * p[1];
            }
            if name == "bead-on-sphere" {
                // On the sphere, moving along it.
                let norm = s.q.iter().map(|x| x * x).sum::<f64>().sqrt();
                s.q.iter_mut().for_each(|x| *x *= p[1] / norm);
                let radial = s.q.iter().zip(&s.qd).map(|(x, v)| x * v).sum::<f64>() / (p[1] * p[1]);
                let q = s.q.clone();
                s.qd.iter_mut().zip(&q).for_each(|(v, x)| *v -= radial * x);
            }
            let b = sys.bind(&p);
            let motion = accelerations(&b, &s).unwrap();
            let (got, want) = (motion.qdd, f(&p, &s));
            if name == "bead-on-sphere" {
                let v2: f64 = s.qd.iter().map(|v| v * v).sum();
                let lambda = p[0] * (p[2] * s.q[2] - v2) / (p[1] * p[1]);
                assert!((motion.multipliers[0] - lambda).abs() <= 1e-12 * (1.0 + lambda.abs()));
            }
            for i in 0..n {
                let scale = 1.0 + want[i].abs();
                assert!((got[i] - want[i]).abs() <= 1e-12 * scale, "{name} {p:?} {s:?}: {got:?} vs {want:?}");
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
