//! Every error of the lecture notes that curriculum.md lists, and those found while writing
//! the course, pinned: the core's reference for the exercise that uses the result agrees
//! with the correct closed form over many variants and sample points, and the notes'
//! printed form is rejected by the same comparison.

mod common;

use lagrange::course::Exercise;
use lagrange::course::sampling::samples;
use lagrange::course::variant::params_for;
use std::collections::HashMap;

type Form = fn(&HashMap<&str, f64>) -> Vec<f64>;

/// Relative (to the scale of the values) difference of two lists.
fn rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1e-300f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).map(|(x, y)| (x - y).abs() / scale).fold(0.0, f64::max)
}

/// Over 20 students' variants and every sample point: the reference matches `right` to
/// `tol` and differs from `printed` somewhere by at least 1 %. Returns the worst match.
fn pin(ex: &Exercise, right: Form, printed: Form, tol: f64) -> f64 {
    let mut worst: f64 = 0.0;
    let mut printed_off: f64 = 0.0;
    for k in 0..20 {
        let params = params_for(ex, "errata", &format!("s{k}"));
        let s = samples(ex, &params).unwrap_or_else(|e| panic!("{}: {e}", ex.id()));
        for (point, reference) in s.points.iter().zip(&s.references) {
            let mut at: HashMap<&str, f64> = HashMap::new();
            for (p, v) in ex.spec.params.iter().zip(&params) {
                at.insert(p.name.as_str(), *v);
            }
            for (p, v) in ex.spec.variables.iter().zip(point) {
                at.insert(p.name.as_str(), *v);
            }
            let got = reference.numbers();
            let d = rel(got, &right(&at));
            assert!(d <= tol, "{} at {at:?}: core {got:?}, correct form {:?}", ex.id(), right(&at));
            worst = worst.max(d);
            printed_off = printed_off.max(rel(got, &printed(&at)));
        }
    }
    assert!(printed_off > 1e-2, "{}: the notes' form is not told apart ({printed_off})", ex.id());
    worst
}

fn course() -> lagrange::course::Course {
    common::bundled()
}

#[test]
fn exercise_3_1_the_high_g_sector_takes_1_317_sqrt_r_over_g() {
    let c = course();
    let ex = c.find("3.2-roller-coaster-time").unwrap();
    let theta0 = (-1.0f64 / 3.0).acos();
    let factor = 2.0 * (1.0 / (theta0 / 4.0).tan()).ln();
    assert!((factor - 1.317).abs() < 5e-4, "{factor}");
    let right: Form = |v| {
        let theta0 = (-1.0f64 / 3.0).acos();
        vec![2.0 * (1.0 / (theta0 / 4.0).tan()).ln() * (v["R"] / v["g"]).sqrt()]
    };
    pin(ex, right, |v| vec![2.0 * (v["R"] / v["g"]).sqrt()], 1e-9);
}

#[test]
fn remark_4_1_the_azimuthal_kinetic_term_is_r2_sin2_theta() {
    let c = course();
    let sys = c.systems.get("free-spherical").unwrap();
    let mut r = lagrange::rng::SplitMix64::new(41);
    for _ in 0..100 {
        let (m, rad, th) = (r.uniform(0.5, 3.0), r.uniform(0.5, 3.0), r.uniform(0.2, 2.9));
        let s = lagrange::physics::lagrangian::State { q: vec![rad, th, 0.3], qd: vec![0.0; 3], t: 0.0 };
        let mm = lagrange::physics::lagrangian::mass_matrix(&sys.bind(&[m]), &s);
        let right = m * rad * rad * th.sin().powi(2);
        assert!((mm[(2, 2)] - right).abs() <= 1e-13 * right);
        assert!(
            (mm[(2, 2)] - m * rad * rad * th.cos().powi(2)).abs() > 1e-6
                || (th - std::f64::consts::FRAC_PI_4).abs() < 0.01
        );
    }
}

#[test]
fn section_7_2_the_relative_mass_matrix_is_symmetric_with_minus_m1_m2_over_m() {
    let c = course();
    let ex = c.find("7.2-three-body-mass-matrix").unwrap();
    /// Coordinates X, r13, r23: T = M Ẋ²/2 plus the relative block, whose upper
    /// off-diagonal entry is `upper`.
    fn matrix(v: &HashMap<&str, f64>, upper: f64) -> Vec<f64> {
        let (m1, m2, m3) = (v["m1"], v["m2"], v["m3"]);
        let big = m1 + m2 + m3;
        vec![big, 0.0, 0.0, 0.0, m1 * (m2 + m3) / big, upper, 0.0, -m1 * m2 / big, m2 * (m1 + m3) / big]
    }
    let right: Form = |v| matrix(v, -v["m1"] * v["m2"] / (v["m1"] + v["m2"] + v["m3"]));
    let printed: Form = |v| matrix(v, -v["m2"] * v["m2"] / (v["m1"] + v["m2"] + v["m3"]));
    pin(ex, right, printed, 1e-12);
}

#[test]
fn section_8_4_the_double_pendulum_matrices_carry_no_half() {
    let c = course();
    let ex = c.find("8.4-double-pendulum-mass-matrix").unwrap();
    pin(
        ex,
        |v| [2.0, 1.0, 1.0, 1.0].iter().map(|x| x * v["m"] * v["l"] * v["l"]).collect(),
        |v| [1.0, 0.5, 0.5, 0.5].iter().map(|x| x * v["m"] * v["l"] * v["l"]).collect(),
        1e-12,
    );
    // The stated frequencies ω² = (g/ℓ)(2 ∓ √2) are right.
    let ex = c.find("8.4-double-pendulum-frequencies").unwrap();
    pin(
        ex,
        |v| {
            let w = v["g"] / v["l"];
            vec![w * (2.0 - 2f64.sqrt()), w * (2.0 + 2f64.sqrt())]
        },
        |v| {
            let w = v["g"] / v["l"];
            vec![w * (1.0 - 2f64.sqrt() / 2.0), w * (1.0 + 2f64.sqrt() / 2.0)]
        },
        1e-12,
    );
}

#[test]
fn exercise_11_2_and_section_11_10_the_level_density_is_2m_over_p_and_z_the_period() {
    let c = course();
    let ex = c.find("11.10-level-density").unwrap();
    // H = p²/2m + k x²/2 = E has p = ±√(2m(E − k x²/2)); |∂H/∂p| = |p|/m at each.
    fn momentum(v: &HashMap<&str, f64>) -> f64 {
        (2.0 * v["m"] * (v["E"] - v["k"] * v["x"] * v["x"] / 2.0)).sqrt()
    }
    pin(ex, |v| vec![2.0 * v["m"] / momentum(v)], |v| vec![4.0 * v["m"] / momentum(v)], 1e-10);
    let ex = c.find("11.10-oscillator-phase-volume").unwrap();
    pin(
        ex,
        |v| vec![2.0 * std::f64::consts::PI / v["omega"]],
        |v| vec![4.0 * std::f64::consts::PI / v["omega"]],
        1e-10,
    );
}

#[test]
fn theorem_12_21_the_free_top_precesses_at_j_over_i1() {
    let c = course();
    let ex = c.find("12.9-free-top-precession").unwrap();
    fn j(v: &HashMap<&str, f64>) -> f64 {
        ((v["I1"] * v["w1"]).powi(2) + (v["I1"] * v["w2"]).powi(2) + (v["I3"] * v["w3"]).powi(2)).sqrt()
    }
    // The notes print |J|/I2; for a symmetric top I2 = I1 and the rate is |J|/I1, while the
    // form a reader might take from the misprint's neighbourhood, |J|/I3, is told apart.
    pin(ex, |v| vec![j(v) / v["I1"]], |v| vec![j(v) / v["I3"]], 1e-9);
}

#[test]
fn section_a_4_the_inverse_is_the_conjugate_over_the_squared_norm() {
    let c = course();
    let ex = c.find("A.4-quaternion-inverse").unwrap();
    fn conjugate_over(v: &HashMap<&str, f64>, d: f64) -> Vec<f64> {
        vec![v["a"] / d, -v["b"] / d, -v["c"] / d, -v["d"] / d]
    }
    fn norm2(v: &HashMap<&str, f64>) -> f64 {
        v["a"] * v["a"] + v["b"] * v["b"] + v["c"] * v["c"] + v["d"] * v["d"]
    }
    pin(ex, |v| conjugate_over(v, norm2(v)), |v| conjugate_over(v, norm2(v).sqrt()), 1e-14);
}

#[test]
fn section_a_1_a_unit_quaternion_turns_by_twice_its_half_angle() {
    let c = course();
    let ex = c.find("A.6-quaternion-rotate").unwrap();
    // q = cos φ + sin φ k turns v by 2φ about z (Rodrigues with û = z).
    let right: Form = |v| {
        let (s, c) = (2.0 * v["phi"]).sin_cos();
        vec![c * v["vx"] - s * v["vy"], s * v["vx"] + c * v["vy"], v["vz"]]
    };
    // The notes: cos 2φ v − 2 sin 2φ û × v, with no (1 − cos 2φ)(û·v)û term.
    let printed: Form = |v| {
        let (s, c) = (2.0 * v["phi"]).sin_cos();
        vec![c * v["vx"] + 2.0 * s * v["vy"], c * v["vy"] - 2.0 * s * v["vx"], c * v["vz"]]
    };
    pin(ex, right, printed, 1e-13);
}

#[test]
fn example_12_3_the_tilted_minimum_has_a_factor_4() {
    let c = course();
    let ex = c.find("12.10-nearly-sleeping-top").unwrap();
    // Leading order θ* = (4 (p_ψ − p_φ)²/(p_ψ² − 4 I1 m g ℓ))^(1/4); the notes print 8.
    fn form(factor: f64, v: &HashMap<&str, f64>) -> Vec<f64> {
        let (i1, m, l, pp, dp) = (v["I1"], v["m"], v["l"], v["p_psi"], v["dp"]);
        vec![(factor * dp * dp / (pp * pp - 4.0 * i1 * m * 9.81 * l)).powf(0.25)]
    }
    pin(ex, |v| form(4.0, v), |v| form(8.0, v), 2e-3);
}

#[test]
fn equation_2_17_and_section_2_8_the_signs_and_powers_the_notes_drop() {
    let c = course();
    // The elevator frame: ẍ = −(g + a0); the notes name −m v̇0 as the force, which is +m a0.
    let ex = c.find("2.8-elevator").unwrap();
    pin(ex, |v| vec![-(v["g"] + v["a0"])], |v| vec![-(v["g"] - v["a0"])], 1e-12);
}

#[test]
fn theorem_7_7_binet_has_plus_mu_k_over_j2() {
    let c = course();
    let ex = c.find("7.8-orbit-equation").unwrap();
    // u″ = +μk/J² − u from u(0) = 1/rp, u′(0) = 0; the printed sign would give u″ = −μk/J² − u.
    fn r(v: &HashMap<&str, f64>, sign: f64) -> Vec<f64> {
        let kk = v["k"] / (v["mu"] * v["rp"] * v["rp"] * v["vp"] * v["vp"]);
        vec![1.0 / (sign * kk + (1.0 / v["rp"] - sign * kk) * v["phi"].cos())]
    }
    pin(ex, |v| r(v, 1.0), |v| r(v, -1.0), 1e-10);
}
