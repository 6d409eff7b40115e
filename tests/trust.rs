//! Issue 9, a checker students can trust: one regression test per defect, with the inputs
//! the issue quotes, plus the bump property (a wrong answer confined to 12 % of one
//! variable's range is always caught).

mod common;
use lagrange::answer::{Outcome, Verdict};
use lagrange::course::{Course, check};

fn verdict(course: &Course, id: &str, params: Option<&[f64]>, answer: &str) -> Verdict {
    let ex = course.find(id).unwrap_or_else(|| panic!("no exercise {id}"));
    let p = params.map_or_else(|| ex.default_params(), <[f64]>::to_vec);
    check(ex, &p, answer)
}

/// `answer` gets `outcome`, with feedback containing `says`.
fn expect(course: &Course, id: &str, answer: &str, outcome: Outcome, says: &str) -> Verdict {
    let v = verdict(course, id, None, answer);
    assert_eq!(v.verdict, outcome, "{id}: '{answer}': {}", v.feedback);
    assert!(v.feedback.contains(says), "{id}: '{answer}': feedback '{}' lacks '{says}'", v.feedback);
    v
}

// ---- Samples must cover the range ----

#[test]
fn answers_wrong_on_an_eighth_of_the_range_are_caught() {
    let c = common::bundled();
    // Wrong only for p > 3, 12.5 % of [−4, 4].
    expect(&c, "9.2-legendre-power", "2/3 abs(p)^(3/2) + (abs(p-3)+(p-3))", Outcome::Incorrect, "");
    // Wrong only for θ > 2.75, 11 % of [0.05, 3.09].
    let right = "dtheta cos(psi) + dphi sin(theta) sin(psi), -dtheta sin(psi) + dphi sin(theta) cos(psi), dpsi + dphi cos(theta)";
    expect(&c, "12.7-euler-omega", right, Outcome::Correct, "");
    let wrong = format!("{right} + (abs(theta-2.75)+(theta-2.75))");
    expect(&c, "12.7-euler-omega", &wrong, Outcome::Incorrect, "");
}

// ---- Overflow is not infinity ----

#[test]
fn only_a_typed_infinity_matches_an_infinite_reference() {
    let c = common::bundled();
    // At the default p the supremum is +∞.
    for a in ["inf", "∞", "+inf", "infinity", "2 inf"] {
        expect(&c, "9.3-legendre-abs", a, Outcome::Correct, "Correct");
    }
    for a in ["exp(1000)", "10^400", "1e308*10"] {
        expect(&c, "9.3-legendre-abs", a, Outcome::Incorrect, "overflows");
        expect(&c, "9.3-legendre-abs", a, Outcome::Incorrect, "if you mean infinity, write inf");
    }
    expect(&c, "9.3-legendre-abs", "1/0", Outcome::Incorrect, "divides by zero, which is undefined, not infinite");
    expect(&c, "9.3-legendre-abs", "-inf", Outcome::Incorrect, "");
    expect(&c, "9.3-legendre-abs", "inf - inf", Outcome::Incorrect, "undefined");
}

// ---- Answer the question that was asked ----

#[test]
fn a_forbidden_symbol_is_refused_whatever_its_value() {
    let c = common::bundled();
    for a in ["eps(i,j,k) eps(i,l,m)", "ε_ijk ε_ilm", "levi(i,j,k) epsilon(i,l,m)"] {
        expect(&c, "2.10-eps-delta", a, Outcome::Incorrect, "without ε (eps)");
    }
    expect(&c, "2.10-eps-delta", "delta(j,l) delta(k,m) - delta(j,m) delta(k,l)", Outcome::Correct, "Correct");
    let ex = c.find("2.10-eps-delta").unwrap();
    assert!(ex.format_text().contains("not allowed: ε (eps)"), "{}", ex.format_text());
}

#[test]
fn forbid_entries_must_be_built_in_symbols() {
    let src =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/exercises/02-euler-lagrange.json")).unwrap();
    let bad = src.replace(r#""forbid": ["eps"]"#, r#""forbid": ["eps", "frobnicate"]"#);
    assert_ne!(bad, src);
    let loaded = lagrange::course::load::load_sources(&[("02.json".into(), bad)]);
    let text: Vec<String> = loaded.problems.iter().map(std::string::ToString::to_string).collect();
    assert!(
        text.iter().any(|p| p.contains("2.10-eps-delta") && p.contains("forbid: 'frobnicate' is not a built-in")),
        "{text:?}"
    );
}

// ---- Decimals where the prompt asks for them ----

/// `x` rounded to `d` significant figures, as a student would type it.
fn rounded(x: f64, d: usize) -> String {
    let e = x.abs().log10().floor() as i32;
    let decimals = (d as i32 - 1 - e).max(0) as usize;
    format!("{x:.decimals$}")
}

#[test]
fn answers_to_the_declared_significant_figures_are_accepted() {
    let c = common::bundled();
    let ex = c.find("8.4-double-pendulum-unequal").unwrap();
    assert!(ex.prompt_text(&ex.default_params()).contains("Give the answer to 4 significant figures."));
    let mut seen_short = 0;
    for k in 0..40 {
        let params = lagrange::course::variant::params_for(ex, "sigfigs", &format!("s{k}"));
        let want = check(ex, &params, "0, 0").samples[0].expected.iter().map(|n| n.0).collect::<Vec<_>>();
        let four = format!("{}, {}", rounded(want[0], 4), rounded(want[1], 4));
        let v = check(ex, &params, &four);
        assert_eq!(v.verdict, Outcome::Correct, "{params:?}: '{four}' (exact {want:?}): {}", v.feedback);
        let two = format!("{}, {}", rounded(want[0], 2), rounded(want[1], 2));
        let v = check(ex, &params, &two);
        if v.verdict != Outcome::Correct {
            seen_short += 1;
            assert!(v.feedback.starts_with("Give 4 significant figures:"), "'{two}': {}", v.feedback);
        }
    }
    assert!(seen_short > 30, "two-figure answers were rejected only {seen_short} times of 40");
}

#[test]
fn the_quoted_four_figure_answer_is_accepted() {
    // ω² = (g/l)/(1 ± √μ) with μ = m2/(m1 + m2): m1 = 5, m2 = 2, l = 1.3, g = 9.7 give
    // 4.8625… and 16.0298…, the variant the issue quotes as "4.862, 16.03".
    let c = common::bundled();
    let ex = c.find("8.4-double-pendulum-unequal").unwrap();
    let params = [5.0, 2.0, 1.3, 9.7];
    let (g, mu) = (9.7 / 1.3, 2.0f64 / 7.0);
    let v = check(ex, &params, "4.862, 16.03");
    assert_eq!(v.verdict, Outcome::Correct, "{}", v.feedback);
    let want: Vec<f64> = v.samples[0].expected.iter().map(|n| n.0).collect();
    assert!((want[0] - g / (1.0 + mu.sqrt())).abs() < 1e-12 && (want[1] - g / (1.0 - mu.sqrt())).abs() < 1e-12);
    let v = check(ex, &params, "4.86, 16.0");
    assert!(v.feedback.starts_with("Give 4 significant figures: 4.86 has 3, 16.0 has 3."), "{}", v.feedback);
}

// ---- Feedback ----

#[test]
fn close_decimals_are_near_misses_in_every_kind_never_a_factor_of_one() {
    let c = common::bundled();
    let exact = "lose, but not exact: write the exact value (sqrt(2), not 1.414)";
    let v = expect(&c, "9.2-legendre-power", "0.6667 abs(p)^1.5", Outcome::Incorrect, exact);
    assert!(!v.feedback.contains("times the correct one"), "{}", v.feedback);
    let v = expect(&c, "8.4-double-pendulum-frequencies", "0.5858 g/l, 3.414 g/l", Outcome::Incorrect, exact);
    assert!(!v.feedback.contains("1 times"), "{}", v.feedback);
    let list = "dtheta cos(psi) + dphi sin(theta) sin(psi), -dtheta sin(psi) + dphi sin(theta) cos(psi), dpsi + 0.9999 dphi cos(theta)";
    expect(&c, "12.7-euler-omega", list, Outcome::Incorrect, exact);
    // Outside the closeness band a factor is still named.
    expect(&c, "9.2-legendre-power", "0.5 abs(p)^1.5", Outcome::Incorrect, "3/4 times the correct one");
}

#[test]
fn an_index_sign_error_names_the_term() {
    let c = common::bundled();
    expect(
        &c,
        "2.10-eps-delta",
        "delta(j,l) delta(k,m) + delta(j,m) delta(k,l)",
        Outcome::Incorrect,
        "The term delta(j,m)*delta(k,l) has the wrong sign",
    );
    expect(
        &c,
        "2.10-eps-delta",
        "-delta(j,l) delta(k,m) - delta(j,m) delta(k,l)",
        Outcome::Incorrect,
        "The term -delta(j,l)*delta(k,m) has the wrong sign",
    );
    let v = expect(
        &c,
        "2.10-eps-delta",
        "delta(j,m) delta(k,l) - delta(j,l) delta(k,m)",
        Outcome::Incorrect,
        "overall sign is wrong",
    );
    assert!(!v.feedback.contains("order of the indices"), "δ is symmetric: {}", v.feedback);
}

#[test]
fn suggestions_are_near_and_parameters_are_named_as_such() {
    let c = common::bundled();
    for (typed, not) in [("g", "log"), ("t", "tan")] {
        let v = expect(&c, "9.2-legendre-power", typed, Outcome::Invalid, "unknown name");
        assert!(!v.feedback.contains(not), "'{typed}' must not suggest {not}: {}", v.feedback);
    }
    // β is a parameter of 9.2 (its value is in the prompt), not a variable.
    for typed in ["beta abs(p)", "β abs(p)"] {
        let v = expect(&c, "9.2-legendre-power", typed, Outcome::Invalid, "is a fixed parameter of this exercise");
        assert!(v.feedback.contains("write its value"), "{}", v.feedback);
    }
    // 8.4's variables are g, l, m: `p` is no parameter there, and pi is one edit away.
    expect(
        &c,
        "8.4-double-pendulum-frequencies",
        "p g/l, 2 g/l",
        Outcome::Invalid,
        "unknown name 'p': this answer may use g, l, m (column 1)",
    );
    expect(&c, "8.4-double-pendulum-frequencies", "(2-sqrt(2)) G/l, 2 g/l", Outcome::Invalid, "case-sensitive");
}

#[test]
fn notations_students_type() {
    let c = common::bundled();
    for a in ["2/3 |p|^(3/2)", "⅔ |p|^(3/2)", "2|p|^(3/2)/3", "⅔|p|^1.5"] {
        expect(&c, "9.2-legendre-power", a, Outcome::Correct, "Correct");
    }
    expect(&c, "9.2-legendre-power", "⅔ |p|^1,5", Outcome::Invalid, "use a point for decimals: write 1.5, not 1,5");
    expect(
        &c,
        "8.4-double-pendulum-unequal",
        "13,08, 39,24",
        Outcome::Invalid,
        "use a point for decimals: write 13.08, not 13,08",
    );
    expect(&c, "9.2-legendre-power", "sin 2p", Outcome::Invalid, "write sin(2p)");
    expect(&c, "9.2-legendre-power", "|p", Outcome::Invalid, "never closed");
    expect(&c, "9.2-legendre-power", "2½ p", Outcome::Invalid, "mixed number");
}

#[test]
fn common_mistakes_are_named() {
    let c = common::bundled();
    // ω where ω² is asked: the values are the square roots of the reference.
    expect(
        &c,
        "8.4-double-pendulum-frequencies",
        "sqrt((2-sqrt(2)) g/l), sqrt((2+sqrt(2)) g/l)",
        Outcome::Incorrect,
        "square root of the correct one (ω given where ω² is asked?)",
    );
    // One root listed twice.
    expect(
        &c,
        "8.4-double-pendulum-frequencies",
        "(2-sqrt(2)) g/l, (2-sqrt(2)) g/l",
        Outcome::Incorrect,
        "is listed twice",
    );
    // A reciprocal inside a set element.
    expect(
        &c,
        "8.4-double-pendulum-frequencies",
        "(2-sqrt(2)) g/l, l/((2+sqrt(2)) g)",
        Outcome::Incorrect,
        "reciprocal of the correct one",
    );
    // Swapped components of a list, with the score of one right component of three.
    let v = expect(
        &c,
        "12.7-euler-omega",
        "-dtheta sin(psi) + dphi sin(theta) cos(psi), dtheta cos(psi) + dphi sin(theta) sin(psi), dpsi + dphi cos(theta)",
        Outcome::Incorrect,
        "Components 1 and 2 are swapped",
    );
    assert!((v.score - 1.0 / 3.0).abs() < 1e-12, "{}", v.score);
}
