//! The checker on every flagship exercise: equivalent forms accepted, common wrong answers
//! rejected with the right feedback. References come from the numeric core at check time.

mod common;
use lagrange::answer::Outcome;
use lagrange::course::Course;
use lagrange::course::check;

fn verdict(course: &Course, id: &str, answer: &str) -> lagrange::answer::Verdict {
    let ex = course.find(id).unwrap_or_else(|| panic!("no exercise {id}"));
    check(ex, &ex.default_params(), answer)
}

fn accepts(course: &Course, id: &str, answers: &[&str]) {
    for a in answers {
        let v = verdict(course, id, a);
        assert_eq!(v.verdict, Outcome::Correct, "{id}: '{a}' should be correct: {}", v.feedback);
        assert_eq!(v.score, 1.0);
    }
}

/// Each wrong answer with a fragment its feedback must contain.
fn rejects(course: &Course, id: &str, answers: &[(&str, &str)]) {
    for (a, why) in answers {
        let v = verdict(course, id, a);
        assert_eq!(v.verdict, Outcome::Incorrect, "{id}: '{a}' should be incorrect: {}", v.feedback);
        assert!(v.feedback.contains(why), "{id}: '{a}': feedback '{}' lacks '{why}'", v.feedback);
    }
}

fn invalid(course: &Course, id: &str, answers: &[(&str, &str)]) {
    for (a, why) in answers {
        let v = verdict(course, id, a);
        assert_eq!(v.verdict, Outcome::Invalid, "{id}: '{a}' should be invalid: {}", v.feedback);
        assert!(v.feedback.contains(why), "{id}: '{a}': feedback '{}' lacks '{why}'", v.feedback);
    }
}

#[test]
fn levi_civita_family() {
    let c = common::bundled();
    accepts(
        &c,
        "2.10-eps-delta",
        &[
            "delta(j,l) delta(k,m) - delta(j,m) delta(k,l)",
            "δ(j,l)δ(k,m) − δ(j,m)δ(k,l)",
            "δ_jl δ_km - δ_jm δ_kl",
            "delta(l,j)*delta(m,k) - delta(k,l)*delta(m,j)",
            "delta(j,l) delta(k,m) - delta(j,m) delta(k,l) + 0 delta(j,k) delta(l,m)",
        ],
    );
    rejects(
        &c,
        "2.10-eps-delta",
        &[
            ("eps(i,j,k) eps(i,l,m)", "without ε (eps)"),
            ("delta(j,m) delta(k,l) - delta(j,l) delta(k,m)", "overall sign is wrong"),
            ("2 delta(j,l) delta(k,m) - 2 delta(j,m) delta(k,l)", "2 times"),
            ("delta(j,l) delta(k,m)", "Wrong on 9 of 81"),
            ("delta(j,l) delta(k,m) + delta(j,m) delta(k,l)", "delta(j,m)*delta(k,l) has the wrong sign"),
            ("delta(j,l)", "free indices j,l"),
            ("delta(j,k) delta(l,m) - delta(j,m) delta(k,l)", "Wrong on"),
        ],
    );
    invalid(
        &c,
        "2.10-eps-delta",
        &[
            ("delta(j,k) + delta(l,m)", "different free indices"),
            ("delta(i,i) delta(i,j) delta(k,l) delta(m,m)", "appears 3 times"),
            ("delta(j,l", "never closed"),
            ("g", "unknown name"),
        ],
    );
    accepts(&c, "2.10-eps-contract-two", &["2 delta(k,m)", "2δ_km", "delta(k,m) + delta(m,k)"]);
    rejects(
        &c,
        "2.10-eps-contract-two",
        &[
            ("eps(i,j,k) eps(i,j,m)", "without ε (eps)"),
            ("3 delta(k,m)", "3/2 times"),
            ("delta(k,m)", "1/2 times"),
            ("-2 delta(k,m)", "sign"),
        ],
    );
    accepts(&c, "2.10-eps-contract-all", &["6", "2*3", "6.0", "12/2", "3 + 3"]);
    rejects(&c, "2.10-eps-contract-all", &[("3", "1/2 times"), ("-6", "sign"), ("27", "differs")]);
    invalid(&c, "2.10-eps-contract-all", &[("k", "uses no variables"), ("", "empty")]);
    accepts(&c, "2.10-delta-trace", &["3"]);
}

#[test]
fn legendre_family() {
    let c = common::bundled();
    accepts(
        &c,
        "9.1-legendre-quadratic",
        &["(3 p1^2 - 2 p1 p2 + 2 p2^2)/10", "0.3 p1² − 0.2 p1 p2 + 0.2 p2²", "(p₁(3p₁ - p₂) + p₂(2p₂ - p₁))/10"],
    );
    rejects(
        &c,
        "9.1-legendre-quadratic",
        &[
            ("(3 p1^2 - 2 p1 p2 + 2 p2^2)/5", "2 times"),
            ("-(3 p1^2 - 2 p1 p2 + 2 p2^2)/10", "sign"),
            ("(2 p1^2 + 2 p1 p2 + 3 p2^2)/2", "differs"),
            ("(3 p1^2 + 2 p2^2)/10", "differs"),
            ("3 p1^2/10", "does not depend on p2"),
        ],
    );
    accepts(
        &c,
        "9.2-legendre-power",
        &["2/3 abs(p)^(3/2)", "(2/3) abs(p)^1.5", "2 sqrt(abs(p))^3/3", "abs(p)^(3/2)/(3/2)"],
    );
    rejects(
        &c,
        "9.2-legendre-power",
        &[
            ("2/3 p^(3/2)", "undefined at p = -"),
            ("abs(p)^(3/2)/3", "1/2 times"),
            ("abs(p)^3/3", "differs"),
            ("2/3 abs(p)^(3/2) + 1", "The term 1 should not be there"),
        ],
    );
    accepts(&c, "9.2-legendre-exp", &["p ln(p) - p", "p (log(p) - 1)", "p*ln(p/e)"]);
    rejects(
        &c,
        "9.2-legendre-exp",
        &[("p ln(p) + p", "The sign of the term p is wrong"), ("1/(p ln(p) - p)", "reciprocal")],
    );
    accepts(&c, "9.3-legendre-abs", &["inf", "∞", "infinity"]);
    rejects(&c, "9.3-legendre-abs", &[("0", "differs"), ("-inf", "differs"), ("1.5", "differs")]);
    accepts(&c, "9.3-legendre-abs-inside", &["0", "0.0", "-0"]);
    rejects(&c, "9.3-legendre-abs-inside", &[("inf", "infinite"), ("0.4", "differs")]);
}

#[test]
fn normal_mode_family() {
    let c = common::bundled();
    accepts(
        &c,
        "8.4-double-pendulum-frequencies",
        &[
            "(g/l)(2-sqrt(2)), (g/l)(2+sqrt(2))",
            "{(2+√2) g/l, (2−√2) g/l}",
            "[g (2 - 2^(1/2)) / l, g (2 + 2^0.5)/l]",
            "sqrt(g)^2/l*(2+sqrt(2)), (2 g - sqrt(2) g)/l",
        ],
    );
    rejects(
        &c,
        "8.4-double-pendulum-frequencies",
        &[
            ("(g/l)(2-sqrt(2)), 2 g/l", "1 of 2 elements is right"),
            ("(g/l)(2-sqrt(2))/2, (g/l)(2+sqrt(2))/2", "0 of 2"),
            ("(g/l)(2-sqrt(2)), (g/(m l))(2+sqrt(2))", "depends on m"),
            ("(l/g)(2-sqrt(2)), (g/l)(2+sqrt(2))", "1 of 2"),
        ],
    );
    invalid(
        &c,
        "8.4-double-pendulum-frequencies",
        &[("(g/l)(2-sqrt(2))", "expected 2"), ("gl, 2", "did you mean g*l")],
    );
    accepts(&c, "8.4-double-pendulum-modes", &["1, sqrt(2)", "(1/sqrt(2), 1)", "[-1, -√2]", "(2, 2 sqrt(2))"]);
    rejects(
        &c,
        "8.4-double-pendulum-modes",
        &[
            ("1, -sqrt(2)", "wrong relative sign"),
            ("1, 1.414", "Very nearly parallel"),
            ("1, 1", "Not parallel"),
            ("0, 0", "zero vector"),
        ],
    );
    accepts(&c, "8.4-double-pendulum-unequal", &["2*9.81/0.5, 2*9.81/1.5", "13.08, 39.24"]);
    rejects(&c, "8.4-double-pendulum-unequal", &[("9.81/0.5*(2-sqrt(2)), 9.81/0.5*(2+sqrt(2))", "0 of 2")]);
    accepts(&c, "8.5-ring-of-three", &["0, 3k/m, 3k/m", "3k/m, 0, 3 k / m"]);
    rejects(&c, "8.5-ring-of-three", &[("0, 3k/m, 2k/m", "2 of 3"), ("0, 0, 3k/m", "2 of 3")]);
}

#[test]
fn euler_angle_family() {
    let c = common::bundled();
    accepts(
        &c,
        "12.7-euler-omega",
        &[
            "dtheta cos(psi) + dphi sin(theta) sin(psi), -dtheta sin(psi) + dphi sin(theta) cos(psi), dpsi + dphi cos(theta)",
            "θ̇ cos(ψ) + φ̇ sin(θ) sin(ψ), −θ̇ sin(ψ) + φ̇ sin(θ) cos(ψ), ψ̇ + φ̇ cos(θ)",
            "(sin(theta) sin(psi) dphi + cos(psi) dtheta, sin(theta) cos(psi) dphi - sin(psi) dtheta, cos(theta) dphi + dpsi)",
        ],
    );
    rejects(
        &c,
        "12.7-euler-omega",
        &[
            // The lab-frame components instead of the body ones.
            (
                "dtheta cos(phi) + dpsi sin(theta) sin(phi), dtheta sin(phi) - dpsi sin(theta) cos(phi), dphi + dpsi cos(theta)",
                "0 of 3",
            ),
            (
                "dtheta cos(psi) + dphi sin(theta) sin(psi), dtheta sin(psi) + dphi sin(theta) cos(psi), dpsi + dphi cos(theta)",
                "2 of 3 components are right. Component 2",
            ),
            ("dtheta cos(psi), -dtheta sin(psi), dpsi + dphi", "does not depend on theta"),
        ],
    );
    invalid(&c, "12.7-euler-omega", &[("dtheta, dphi", "expected 3")]);
}

#[test]
fn principal_axis_family() {
    let c = common::bundled();
    // I1 = 2, I2 = 4.5, I3 = 3: the middle moment is I3.
    accepts(&c, "13.2-unstable-axis", &["3", "axis 3", "I3", " e3 "]);
    rejects(&c, "13.2-unstable-axis", &[("2", "not the right option"), ("1", "not the right option")]);
    invalid(&c, "13.2-unstable-axis", &[("4", "not an option"), ("", "empty")]);
    accepts(
        &c,
        "13.2-growth-rate",
        &[
            "omega0 sqrt((I3-I2)(I2-I1)/(I1 I3))",
            "ω0 √((I3−I2)(I2−I1)/(I1 I3))",
            "ω₀ sqrt(I3-I2) sqrt(I2-I1) / sqrt(I1 I3)",
        ],
    );
    rejects(
        &c,
        "13.2-growth-rate",
        &[
            ("sqrt((I3-I2)(I2-I1)/(I1 I3))", "does not depend on omega0"),
            ("2 omega0 sqrt((I3-I2)(I2-I1)/(I1 I3))", "2 times"),
            ("omega0 sqrt((I3-I1)(I2-I1)/(I2 I3))", "differs"),
            ("omega0 sqrt((I1 I3)/((I3-I2)(I2-I1)))", "differs"),
            ("omega0^2 (I3-I2)(I2-I1)/(I1 I3)", "square of the correct one"),
        ],
    );
    accepts(&c, "13.2-stable-wobble", &["omega0 sqrt((I3-I1)(I3-I2)/(I1 I2))"]);
    rejects(&c, "13.2-stable-wobble", &[("omega0 sqrt((I3-I2)(I2-I1)/(I1 I3))", "differs")]);
}

#[test]
fn variants_change_the_reference() {
    let c = common::bundled();
    let ex = c.find("9.2-legendre-power").unwrap();
    // β = 4: α = 4/3, Lf = (3/4)|p|^(4/3).
    assert_eq!(check(ex, &[4.0], "3/4 abs(p)^(4/3)").verdict, Outcome::Correct);
    assert_eq!(check(ex, &[4.0], "2/3 abs(p)^(3/2)").verdict, Outcome::Incorrect);
    let ex = c.find("13.2-unstable-axis").unwrap();
    assert_eq!(check(ex, &[1.0, 2.0, 3.0], "2").verdict, Outcome::Correct);
    assert_eq!(check(ex, &[4.0, 2.0, 3.0], "3").verdict, Outcome::Correct);
    let ex = c.find("9.3-legendre-abs").unwrap();
    assert_eq!(check(ex, &[1.0], "0").verdict, Outcome::Correct, "p = 1 is on the edge: Lf = 0");
}

#[test]
fn verdicts_are_deterministic_and_report_samples() {
    let c = common::bundled();
    let a = verdict(&c, "13.2-growth-rate", "omega0 sqrt((I3-I2)/I1)");
    let b = verdict(&c, "13.2-growth-rate", "omega0 sqrt((I3-I2)/I1)");
    assert_eq!(a, b);
    // Coupled constraints (I1 < I2 < I3): the design adds points until every variable's
    // feasible range is covered, up to twice the 12 asked for, then the ends of the ranges
    // where the constraints allow (at most 2d + 8 more).
    let d = a.samples[0].at.values.len();
    assert!((12..=24 + 2 * d + 8).contains(&a.samples.len()), "{} samples", a.samples.len());
    for s in &a.samples {
        let v = &s.at.values;
        assert!(v[0] < v[1] && v[1] < v[2] && v[2] < v[0] + v[1], "sampled moments obey the constraints: {v:?}");
    }
    let idx = verdict(&c, "2.10-eps-delta", "delta(j,l)");
    assert!(idx.samples.is_empty(), "free-index mismatch is reported before evaluation");
    let idx = verdict(&c, "2.10-eps-delta", "delta(j,l) delta(k,m)");
    assert_eq!(idx.samples.len(), 81);
}

#[test]
fn the_notes_errata_are_pinned_by_the_core() {
    // 8.4: with consistent matrices (no spurious ½) the frequencies are (g/l)(2 ∓ √2).
    let m = lagrange::physics::oscillations::double_pendulum(1.0, 1.0, 1.0, 1.0, 1.0).unwrap();
    assert!((m.omega_squared[0] - (2.0 - 2f64.sqrt())).abs() < 1e-14);
    // 7.2-style check of the mass matrix: the off-diagonal is m2 l1 l2, not m2 m2.
    let (mm, _) = lagrange::physics::oscillations::double_pendulum_matrices(2.0, 3.0, 1.0, 1.0, 9.8).unwrap();
    assert_eq!(mm[(0, 1)], 3.0);
    // Theorem 12.21: a free symmetric top precesses at |J|/I1; its wobble about the largest
    // axis is ω0 (I3 − I1)/I1 when I1 = I2 (checked through the near-symmetric limit).
    let c = common::bundled();
    let ex = c.find("13.2-stable-wobble").unwrap();
    let v = ex.reference(&[], &[1.0, 1.0 + 1e-6, 1.5, 2.0]).unwrap();
    let lagrange::models::Value::Numbers(w) = v else { panic!() };
    assert!((w[0] - 2.0 * 0.5 / 1.0).abs() < 1e-5);
}

/// The closed forms the solutions state, checked against the core over random parameter
/// values inside each exercise's declared ranges (the variants of the grading issue).
#[test]
fn solution_closed_forms_hold_over_random_parameters() {
    let c = common::bundled();
    let mut rng = lagrange::rng::SplitMix64::from_text("closed-forms");
    let mut draw = |ex: &lagrange::course::Exercise| -> Vec<f64> {
        ex.spec.params.iter().map(|p| rng.uniform(p.range[0], p.range[1])).collect()
    };
    let fmt = |x: f64| format!("({x:e})");
    for _ in 0..100 {
        let ex = c.find("9.1-legendre-quadratic").unwrap();
        let mut p = draw(ex);
        // Keep M positive definite: |M12| < √(M11 M22).
        p[1] = p[1].clamp(-0.9, 0.9) * (p[0] * p[2]).sqrt() / 2.0;
        let (a, b, d) = (fmt(p[0]), fmt(p[1]), fmt(p[2]));
        let answer = format!("({d} p1^2 - 2 {b} p1 p2 + {a} p2^2) / (2 ({a} {d} - {b}^2))");
        let v = check(ex, &p, &answer);
        assert_eq!(v.verdict, Outcome::Correct, "{p:?}: {}", v.feedback);

        let ex = c.find("9.2-legendre-power").unwrap();
        let p = draw(ex);
        let alpha = fmt(p[0] / (p[0] - 1.0));
        let v = check(ex, &p, &format!("abs(p)^{alpha} / {alpha}"));
        assert_eq!(v.verdict, Outcome::Correct, "β = {}: {}", p[0], v.feedback);

        let ex = c.find("8.4-double-pendulum-unequal").unwrap();
        let p = draw(ex);
        let (g_over_l, mu) = (p[3] / p[2], p[1] / (p[0] + p[1]));
        let answer = format!("{}/(1 - sqrt({})), {}/(1 + sqrt({}))", fmt(g_over_l), fmt(mu), fmt(g_over_l), fmt(mu));
        let v = check(ex, &p, &answer);
        assert_eq!(v.verdict, Outcome::Correct, "{p:?}: {}", v.feedback);

        let ex = c.find("13.2-unstable-axis").unwrap();
        let p = draw(ex);
        let mut order = [0usize, 1, 2];
        order.sort_by(|&i, &j| p[i].total_cmp(&p[j]));
        if (p[order[1]] - p[order[0]]).abs() > 1e-6 && (p[order[2]] - p[order[1]]).abs() > 1e-6 {
            let v = check(ex, &p, &(order[1] + 1).to_string());
            assert_eq!(v.verdict, Outcome::Correct, "{p:?}: {}", v.feedback);
        }

        let ex = c.find("9.3-legendre-abs").unwrap();
        assert_eq!(check(ex, &draw(ex), "inf").verdict, Outcome::Correct);
        let ex = c.find("9.3-legendre-abs-inside").unwrap();
        assert_eq!(check(ex, &draw(ex), "0").verdict, Outcome::Correct);

        let ex = c.find("8.4-double-pendulum-modes").unwrap();
        assert_eq!(check(ex, &draw(ex), "1, sqrt(2)").verdict, Outcome::Correct);
    }
}

/// A reference component that is zero up to rounding (cos(π/2) in a product of rotations,
/// 1.1e-16 beside entries of 1) is shown as 0 wherever feedback shows values.
#[test]
fn rounding_noise_in_references_is_shown_as_zero() {
    let c = common::bundled();
    let ex = c.find("12.1-noncommuting-rotations").unwrap();
    let r = lagrange::course::sampling::samples(ex, &[]).unwrap().references[0].numbers().to_vec();
    assert!(r.iter().any(|x| *x != 0.0 && x.abs() < 1e-15), "the core's product has rounding noise: {r:?}");
    let v = verdict(&c, "12.1-noncommuting-rotations", "[[1, 0, 0], [0, 1, 0], [0, 0, 1]]");
    assert_eq!(v.verdict, Outcome::Incorrect);
    assert!(v.feedback.contains("the correct one 0"), "{}", v.feedback);
    assert!(!v.feedback.contains("e-1"), "noise shown as a value: {}", v.feedback);
}

/// Counts take the verb they agree with: "1 of 2 components is right".
#[test]
fn counts_agree_with_their_verb() {
    let c = common::bundled();
    let v = verdict(&c, "2.14-double-pendulum-momenta", "0, 0");
    assert!(v.feedback.contains("0 of 2 components are right"), "{}", v.feedback);
    let ex = c.find("2.14-double-pendulum-momenta").unwrap();
    let right = &ex.spec.examples.accept[0];
    let first = right.split(',').next().unwrap();
    let v = verdict(&c, "2.14-double-pendulum-momenta", &format!("{first}, 0"));
    assert!(v.feedback.contains("1 of 2 components is right"), "{right}: {}", v.feedback);
}

/// A wrong pick of a choice is told it is wrong, never what the remaining options are:
/// on a two-way choice "not unstable" is the answer. Below the values (before the solution
/// is unlocked) no other option is named or implied; with the values the right one is.
#[test]
fn choice_feedback_never_names_the_remaining_options() {
    use lagrange::answer::Disclosure;
    use lagrange::course::load::contains_token;
    let c = common::bundled();
    let mut two_way = 0;
    for ex in c.exercises().filter(|e| e.kind().name() == "choice") {
        let options = ex.kind().options();
        two_way += usize::from(options.len() == 2);
        let params = ex.default_params();
        let right = lagrange::course::sampling::samples(ex, &params).unwrap().references[0].clone();
        let lagrange::models::Value::Choice(right) = right else { panic!("{}: not a choice reference", ex.id()) };
        for pick in options.iter().filter(|o| o.key != right) {
            for d in [Disclosure::Verdict, Disclosure::Diagnosis, Disclosure::Slips] {
                let v = lagrange::course::check_with(ex, &params, &pick.key, d);
                assert_eq!(v.verdict, Outcome::Incorrect, "{}", ex.id());
                let said = v.feedback.to_lowercase();
                for other in options.iter().filter(|o| o.key != pick.key) {
                    for word in std::iter::once(&other.key).chain([&other.label]).chain(&other.aliases) {
                        assert!(
                            !contains_token(&said, &word.to_lowercase()),
                            "{} at {d:?}: picking {} names '{word}': {}",
                            ex.id(),
                            pick.key,
                            v.feedback
                        );
                    }
                }
            }
            let v = lagrange::course::check_with(ex, &params, &pick.key, Disclosure::Values);
            let o = options.iter().find(|o| o.key == right).unwrap();
            assert!(v.feedback.contains(&format!("{} ({})", o.key, o.label)), "{}: {}", ex.id(), v.feedback);
        }
    }
    assert!(two_way >= 2, "the course has two-way choices to test");
}
