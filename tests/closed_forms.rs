//! Exercises whose answer has a closed form: the core's reference (through the exercise's
//! own model and bindings) against that form, written out here independently, for the
//! default and 30 students' variants. Formula exercises are covered by their `examples`
//! (checked at every sample point by `lagrange validate`); these are the number, list and
//! set exercises with per-student parameters.

mod common;

use lagrange::course::sampling::samples;
use lagrange::course::variant::params_for;
use std::collections::HashMap;
use std::f64::consts::PI;

type Vars = HashMap<String, f64>;

/// The arithmetic-geometric mean route to the complete elliptic integrals K(k), E(k).
fn elliptic_ke(k: f64) -> (f64, f64) {
    let (mut a, mut b, mut c) = (1.0f64, (1.0 - k * k).sqrt(), k);
    let (mut sum, mut pow) = (0.5 * c * c, 0.5);
    // Quadratic convergence: 8 rounds reach rounding for any k < 1; the cap keeps rounding
    // from cycling a − b at one ulp forever.
    for _ in 0..40 {
        if c.abs() <= 1e-17 * a {
            break;
        }
        let (an, bn) = ((a + b) / 2.0, (a * b).sqrt());
        c = (a - b) / 2.0;
        a = an;
        b = bn;
        pow *= 2.0;
        sum += pow * c * c;
    }
    let kk = PI / (2.0 * a);
    (kk, kk * (1.0 - sum))
}

/// Checks `id` against `form` (a list; sets compared sorted) to relative `tol`; returns the
/// worst relative difference.
fn check(id: &str, tol: f64, form: impl Fn(&Vars) -> Vec<f64>) -> f64 {
    let course = common::bundled();
    let ex = course.find(id).unwrap_or_else(|| panic!("no exercise {id}"));
    let is_set = ex.kind().name() == "set";
    let mut worst: f64 = 0.0;
    let mut variants = vec![ex.default_params()];
    variants.extend((0..30).map(|k| params_for(ex, "closed-forms", &format!("student{k}"))));
    for params in variants {
        let v: Vars = ex.spec.params.iter().map(|p| p.name.clone()).zip(params.iter().copied()).collect();
        let s = samples(ex, &params).unwrap_or_else(|e| panic!("{id} {v:?}: {e}"));
        let mut got = s.references[0].numbers().to_vec();
        let mut want = form(&v);
        if is_set {
            got.sort_by(f64::total_cmp);
            want.sort_by(f64::total_cmp);
        }
        assert_eq!(got.len(), want.len(), "{id}");
        let scale = want.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
        let d = got.iter().zip(&want).map(|(g, w)| (g - w).abs() / scale).fold(0.0, f64::max);
        assert!(d <= tol, "{id} at {v:?}: core {got:?}, closed form {want:?} ({d:e})");
        worst = worst.max(d);
    }
    eprintln!("{id}: worst relative difference {worst:.1e} over 31 variants");
    worst
}

#[test]
fn pendulum_period_ratio_is_two_over_pi_k() {
    check("1.3-pendulum-period-ratio", 1e-10, |v| vec![2.0 / PI * elliptic_ke((v["theta0"] / 2.0).sin()).0]);
}

#[test]
fn fermat_crossing_obeys_snell() {
    // Bisection on sin θ1 = n sin θ2 (v1 = 1, v2 = 1/n), independent of the core's minimizer.
    check("2.2-fermat-crossing", 1e-12, |v| {
        let (h1, h2, d, n) = (v["h1"], v["h2"], v["d"], v["n"]);
        let g = |x: f64| x / x.hypot(h1) - n * (d - x) / (d - x).hypot(h2);
        let (mut lo, mut hi) = (0.0, d);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if g(mid) < 0.0 { lo = mid } else { hi = mid }
        }
        vec![0.5 * (lo + hi)]
    });
}

#[test]
fn catenary_and_reflection() {
    for id in ["3.4-catenary-parameter", "3.4-catenary-sag"] {
        check(id, 1e-12, |v| {
            let (a, len) = (v["a"], v["length"]);
            // 2 c sinh(a/c) = length, decreasing in c: bisection.
            let (mut lo, mut hi) = (1e-3 * a, 1e3 * a);
            for _ in 0..300 {
                let mid = (lo * hi).sqrt();
                if 2.0 * mid * (a / mid).sinh() > len { lo = mid } else { hi = mid }
            }
            let c = (lo * hi).sqrt();
            vec![if id.ends_with("parameter") { c } else { c * ((a / c).cosh() - 1.0) }]
        });
    }
    check("3.1-billiard-cushion", 1e-12, |v| vec![v["d"] * v["h1"] / (v["h1"] + v["h2"])]);
}

#[test]
fn virial_ratios_and_kepler_elements() {
    check("6.1-virial-oscillator-ratio", 1e-9, |_| vec![1.0]);
    check("6.1-virial-gravity-ratio", 1e-9, |_| vec![-0.5]);
    check("7.6-mars-eccentricity", 1e-9, |v| vec![(v["ra"] - v["rp"]) / (v["ra"] + v["rp"])]);
    check("7.4-turning-point-perihelion", 1e-9, |v| {
        let (mu, k, r0, vr, vt) = (v["mu"], v["k"], v["r0"], v["vr0"], v["vt0"]);
        let e = 0.5 * mu * (vr * vr + vt * vt) - k / r0;
        let j = mu * r0 * vt;
        let a = -k / (2.0 * e);
        vec![a * (1.0 - (1.0 + 2.0 * e * j * j / (mu * k * k)).sqrt())]
    });
    // Exercise 7.4: e = √2 for every variant, so the asymptote is at arccos(−1/√2) = 3π/4.
    check("7.6-hyperbola-quadrant", 1e-12, |_| vec![0.75 * PI]);
    check("7.5-radial-period", 1e-9, |v| {
        let a = -v["k"] / (2.0 * v["E"]);
        vec![2.0 * PI * (v["mu"] * a * a * a / v["k"]).sqrt()]
    });
}

/// ω² of the double pendulum: det(K − ω² M) = 0 for M = [[(m1+m2) l1², m2 l1 l2],
/// [m2 l1 l2, m2 l2²]], K = diag((m1+m2) g l1, m2 g l2).
fn double_pendulum(m1: f64, m2: f64, l1: f64, l2: f64, g: f64) -> Vec<f64> {
    let (a, b, c) = ((m1 + m2) * l1 * l1, m2 * l1 * l2, m2 * l2 * l2);
    let (p, q) = ((m1 + m2) * g * l1, m2 * g * l2);
    // (a c − b²) w² − (a q + c p) w + p q = 0.
    let (qa, qb, qc) = (a * c - b * b, -(a * q + c * p), p * q);
    let disc = (qb * qb - 4.0 * qa * qc).sqrt();
    vec![(-qb - disc) / (2.0 * qa), (-qb + disc) / (2.0 * qa)]
}

#[test]
fn double_pendulum_frequencies_and_the_swinging_leg() {
    check("8.4-double-pendulum-general", 1e-11, |v| double_pendulum(v["m1"], v["m2"], v["l1"], v["l2"], v["g"]));
    check("8.4-double-pendulum-unequal", 1e-11, |v| double_pendulum(v["m1"], v["m2"], v["l"], v["l"], v["g"]));
    check("8.1-walking-leg-period", 1e-12, |v| vec![2.0 * PI * (2.0 * v["l"] / (3.0 * 9.81)).sqrt()]);
}

#[test]
fn pendulum_action_and_frequency_are_elliptic() {
    check("11.7-pendulum-action", 1e-9, |v| {
        let (m, l, g) = (v["m"], v["l"], v["g"]);
        let k = (v["theta0"] * PI / 360.0).sin();
        let (kk, ee) = elliptic_ke(k);
        vec![16.0 * m * (g * l * l * l).sqrt() * (ee - (1.0 - k * k) * kk)]
    });
    check("11.8-pendulum-frequency", 1e-9, |v| {
        let k = (v["theta0"] * PI / 360.0).sin();
        vec![PI * (v["g"] / v["l"]).sqrt() / (2.0 * elliptic_ke(k).0)]
    });
}

#[test]
fn flip_interval_is_an_elliptic_period() {
    // ω2 ∝ cn(ν t, k): sign changes every 2K(k)/ν, ν = λ/k.
    check("13.2-flip-interval", 1e-8, |v| {
        let (i1, i2, i3, w0, e) = (v["I1"], v["I2"], v["I3"], v["omega0"], v["eps0"]);
        let lambda = w0.abs() * ((i2 - i1) * (i3 - i2) / (i1 * i3)).abs().sqrt();
        let a = i1 * (i3 - i1) * e * e;
        let kp2 = a / (a + i2 * (i3 - i2) * w0 * w0);
        let k = (1.0 - kp2).sqrt();
        vec![2.0 * elliptic_ke(k).0 * k / lambda]
    });
}

#[test]
fn principal_moments_of_a_flat_body() {
    // Masses at (2, 0), (0, 1), (1, 1) in the plane z = 0: I3 = I1 + I2, the in-plane pair
    // from the 2×2 tensor.
    check("12.4-principal-moments", 1e-12, |v| {
        let pts = [(v["m1"], 2.0, 0.0), (v["m2"], 0.0, 1.0), (v["m3"], 1.0, 1.0)];
        let ixx: f64 = pts.iter().map(|(m, _, y)| m * y * y).sum();
        let iyy: f64 = pts.iter().map(|(m, x, _)| m * x * x).sum();
        let ixy: f64 = pts.iter().map(|(m, x, y)| -m * x * y).sum();
        let r = (((ixx - iyy) / 2.0).powi(2) + ixy * ixy).sqrt();
        vec![(ixx + iyy) / 2.0 - r, (ixx + iyy) / 2.0 + r, ixx + iyy]
    });
}

#[test]
fn hamilton_products() {
    check("A.2-quaternion-product", 1e-15, |v| {
        let (a1, b1, c1, d1) = (v["a1"], v["b1"], v["c1"], v["d1"]);
        let (a2, b2, c2, d2) = (v["a2"], v["b2"], v["c2"], v["d2"]);
        vec![
            a1 * a2 - b1 * b2 - c1 * c2 - d1 * d2,
            a1 * b2 + b1 * a2 + c1 * d2 - d1 * c2,
            a1 * c2 - b1 * d2 + c1 * a2 + d1 * b2,
            a1 * d2 + b1 * c2 - c1 * b2 + d1 * a2,
        ]
    });
    check("A.4-conjugate-norm", 1e-15, |v| {
        vec![v["a"] * v["a"] + v["b"] * v["b"] + v["c"] * v["c"] + v["d"] * v["d"], 0.0, 0.0, 0.0]
    });
}

/// The unit vector at polar angle θ and azimuth φ.
fn on_sphere(theta: f64, phi: f64) -> [f64; 3] {
    [theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos()]
}

/// Pairwise geodesic centre of three equal masses, the pair (a, b) first: the pair's
/// midpoint is the normalized sum, and the third point pulls it a third of the way by a
/// rotation about the normal of their great circle (Rodrigues), not by interpolation.
fn pairwise_centre(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> [f64; 3] {
    let unit = |v: [f64; 3]| {
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        v.map(|x| x / n)
    };
    let dot = |u: [f64; 3], v: [f64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    let cross =
        |u: [f64; 3], v: [f64; 3]| [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
    let m = unit([a[0] + b[0], a[1] + b[1], a[2] + b[2]]);
    let k = unit(cross(m, c));
    let turn = dot(m, c).acos() / 3.0;
    // Rodrigues with k ⟂ m: m cos t + (k × m) sin t.
    let km = cross(k, m);
    [0, 1, 2].map(|i| m[i] * turn.cos() + km[i] * turn.sin())
}

#[test]
fn centres_of_mass_on_a_sphere() {
    let points = |v: &Vars| [1, 2, 3].map(|i| on_sphere(v[&format!("theta{i}")], v[&format!("phi{i}")]));
    check("4.5-sphere-centre-of-mass", 1e-13, |v| {
        let [a, b, c] = points(v);
        pairwise_centre(a, b, c).to_vec()
    });
    // The separation of two nearly equal unit vectors from their chord: 2 asin(|Δ|/2).
    check("4.5-sphere-centre-ambiguity", 1e-9, |v| {
        let [a, b, c] = points(v);
        let (p, q) = (pairwise_centre(a, b, c), pairwise_centre(b, c, a));
        let chord = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt();
        vec![v["R"] * 2.0 * (chord / 2.0).asin()]
    });
}
