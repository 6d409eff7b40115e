//! Feedback that names the slip, and numbers shown and judged right: one test per defect
//! students reported, each an accept/reject pair with the fragment the feedback must carry
//! (and, where a piece is a slip or a value, the disclosure it must stay behind).

mod common;
use lagrange::answer::{Disclosure, Outcome, Verdict};
use lagrange::course::{Course, check, check_with};

fn verdict(course: &Course, id: &str, params: Option<&[f64]>, answer: &str) -> Verdict {
    let ex = course.find(id).unwrap_or_else(|| panic!("no exercise {id}"));
    let p = params.map_or_else(|| ex.default_params(), <[f64]>::to_vec);
    check(ex, &p, answer)
}

fn expect(course: &Course, id: &str, answer: &str, outcome: Outcome, says: &str) -> Verdict {
    let v = verdict(course, id, None, answer);
    assert_eq!(v.verdict, outcome, "{id}: '{answer}': {}", v.feedback);
    assert!(v.feedback.contains(says), "{id}: '{answer}': feedback '{}' lacks '{says}'", v.feedback);
    v
}

/// `id` with its default parameters, with `answer`, at `d`.
fn at(course: &Course, id: &str, answer: &str, d: Disclosure) -> Verdict {
    let ex = course.find(id).unwrap();
    check_with(ex, &ex.default_params(), answer, d)
}

// ---- 1. One-term slips in formulas ----

#[test]
fn a_slip_in_one_term_is_named_as_a_slip() {
    let c = common::bundled();
    expect(&c, "9.2-legendre-exp", "p ln(p) - p", Outcome::Correct, "Correct");
    expect(&c, "9.2-legendre-exp", "p ln(p) + p", Outcome::Incorrect, "The sign of the term p is wrong");
    expect(&c, "9.2-legendre-exp", "p ln(p) - 2p", Outcome::Incorrect, "The term 2*p is twice what it should be");
    expect(&c, "9.2-legendre-exp", "p ln(p) - p/2", Outcome::Incorrect, "The term p/2 is half what it should be");
    expect(&c, "9.2-legendre-exp", "p ln(p) - p + 1", Outcome::Incorrect, "The term 1 should not be there");
    // Two terms wrong: no single change fits, so nothing is named.
    let v = expect(&c, "9.2-legendre-exp", "2 p ln(p) + p", Outcome::Incorrect, "differs");
    assert!(!v.feedback.contains("term"), "{}", v.feedback);
    // Two equal terms: halving either fixes it, so no one term is to blame.
    let v = expect(&c, "9.2-legendre-exp", "p ln(p) + p/2 + p/2", Outcome::Incorrect, "differs");
    assert!(!v.feedback.contains("term"), "{}", v.feedback);
    // A slip: named at Slips, withheld below it, values only at Values.
    let slips = at(&c, "9.2-legendre-exp", "p ln(p) + p", Disclosure::Slips).feedback;
    assert!(slips.contains("sign of the term p") && !slips.contains("yours is"), "{slips}");
    let diagnosis = at(&c, "9.2-legendre-exp", "p ln(p) + p", Disclosure::Diagnosis).feedback;
    assert!(!diagnosis.contains("term") && diagnosis.contains("differs"), "{diagnosis}");
}

// ---- 2. Matrices ----

#[test]
fn matrices_with_factors_and_sums_are_read() {
    let c = common::bundled();
    for answer in [
        "m l^2 [[2, 1], [1, 1]]",
        "-m l^2 [[-2, -1], [-1, -1]]",
        "[[2, 1], [1, 1]] m l^2",
        "[[4, 2], [2, 2]] m l^2 / 2",
        "[[m l^2, 0], [0, 0]] + m l^2 [[1, 1], [1, 1]]",
    ] {
        let v = expect(&c, "8.4-double-pendulum-mass-matrix", answer, Outcome::Correct, "Correct");
        assert!(v.parsed.is_some(), "{answer}");
    }
    expect(&c, "8.4-double-pendulum-mass-matrix", "m l^2 [[2, 1], [1, 1]", Outcome::Invalid, "could not read");
    expect(
        &c,
        "8.4-double-pendulum-mass-matrix",
        "m [[2, 1], [1, 1]] [[1, 0], [0, 1]]",
        Outcome::Invalid,
        "one matrix",
    );
    expect(&c, "8.4-double-pendulum-mass-matrix", "m l^2 [[2, 1], [1, 1, 3]]", Outcome::Invalid, "row 2");
    // A matrix inside parentheses is not one of the forms: said so, not misread.
    expect(
        &c,
        "8.4-double-pendulum-mass-matrix",
        "m l^2 ([[2, 1], [1, 1]])",
        Outcome::Invalid,
        "could not read the matrix",
    );
}

#[test]
fn matrix_slips_are_named_and_zeros_earn_no_credit() {
    let c = common::bundled();
    let r = "[[cos(theta), -sin(theta), 0], [sin(theta), cos(theta), 0], [0, 0, 1]]";
    expect(&c, "4.2-rotation-about-z", r, Outcome::Correct, "Correct");
    // −R: every non-zero entry wrong; its zeros match, which earns nothing.
    let v = expect(&c, "4.2-rotation-about-z", &format!("-{r}"), Outcome::Incorrect, "sign of the whole matrix");
    assert_eq!(v.score, 0.0, "−R earns no credit for matching zeros");
    let v = expect(&c, "4.2-rotation-about-z", &format!("-1 * {r}"), Outcome::Incorrect, "sign of the whole matrix");
    assert_eq!(v.score, 0.0);
    // The transpose: the diagonal is right, 3 of the 5 non-zero entries.
    let t = "[[cos(theta), sin(theta), 0], [-sin(theta), cos(theta), 0], [0, 0, 1]]";
    let v = expect(&c, "4.2-rotation-about-z", t, Outcome::Incorrect, "transpose");
    assert!((v.score - 0.6).abs() < 1e-12, "{}", v.score);
    // The inverse of a flow map that is not orthogonal.
    let inv = "[[cosh(omega t), -sinh(omega t)/omega], [-omega sinh(omega t), cosh(omega t)]]";
    expect(&c, "9.10-liouville-flow-map", inv, Outcome::Incorrect, "inverse of the correct matrix");
    // One wrong zero entry costs credit, and the answer is never correct.
    let v =
        expect(&c, "12.1-noncommuting-rotations", "[[0, 0, 1], [1, 0, 0], [0, 1, 1]]", Outcome::Incorrect, "8 of 9");
    assert!((v.score - 0.75).abs() < 1e-12, "{}", v.score);
    // On a value answer the slip stays behind the feedback level.
    let d = at(&c, "12.1-noncommuting-rotations", "-[[0, 0, 1], [1, 0, 0], [0, 1, 0]]", Disclosure::Diagnosis).feedback;
    assert!(!d.contains("sign") && d.contains("entries"), "{d}");
}

// ---- 3. Values shown ----

#[test]
fn rounding_noise_is_zero_and_close_values_read_differently() {
    let c = common::bundled();
    for answer in [
        "[[0, 1, 0], [0, 0, 1], [1, 0, 0]]",
        "-[[0, 0, 1], [1, 0, 0], [0, 1, 0]]",
        "[[0, 0, 1], [1, 0, 0], [0, 1, 1]]",
        "[[1, 0, 1], [1, 0, 0], [0, 1, 0]]",
    ] {
        let v = expect(&c, "12.1-noncommuting-rotations", answer, Outcome::Incorrect, "yours is");
        assert!(!v.feedback.contains("e-1"), "{answer}: {}", v.feedback);
    }
    let (a, b) = lagrange_pair(1.5539, 1.5541);
    assert_ne!(a, b);
    assert_eq!((a.as_str(), b.as_str()), ("1.5539", "1.5541"));
}

fn lagrange_pair(a: f64, b: f64) -> (String, String) {
    // The digits it takes for two values to read differently, as feedback shows them.
    (5..=17)
        .map(|d| (lagrange::numbers::short_digits(a, d), lagrange::numbers::short_digits(b, d)))
        .find(|(x, y)| x != y)
        .unwrap()
}

// ---- 4 and 5. Significant figures ----

#[test]
fn significant_figures_are_rounding_and_too_few_are_refused_in_every_variant() {
    let c = common::bundled();
    // The default l gives 1.5539…, which is 1.55 to three figures.
    expect(&c, "8.1-walking-leg-period", "1.55", Outcome::Correct, "Correct");
    expect(&c, "8.1-walking-leg-period", "1.554", Outcome::Correct, "Correct");
    for wrong in ["1.56", "1.562", "1.54"] {
        expect(
            &c,
            "8.1-walking-leg-period",
            wrong,
            Outcome::Incorrect,
            "rounded to 3 figures, the two are different numbers",
        );
    }
    // Too few figures: a format problem, whatever the variant (1.5 is 1.50 at l = 0.83).
    let ex = c.find("8.1-walking-leg-period").unwrap();
    let index = ex.spec.params.iter().position(|p| p.name == "l").unwrap();
    for l in [ex.default_params()[index], 0.83] {
        let mut p = ex.default_params();
        p[index] = l;
        let v = check(ex, &p, "1.5");
        assert_eq!(v.verdict, Outcome::Invalid, "l = {l}: {}", v.feedback);
        assert!(v.feedback.starts_with("Give 3 significant figures: 1.5 has 2."), "{}", v.feedback);
        assert!(v.feedback.contains("rounded to 3 significant figures"), "the policy in words: {}", v.feedback);
    }
    // The close message is a whole sentence, the policy stated.
    let v = expect(&c, "8.1-walking-leg-period", "1.56", Outcome::Incorrect, "Close, but");
    assert!(!v.feedback.contains("(within one unit"), "{}", v.feedback);
}

// ---- 6. The ends of the ranges ----

#[test]
fn answers_wrong_only_at_the_end_of_a_range_are_caught() {
    let c = common::bundled();
    // Wrong only for p > 19 of [0.05, 20]: the top 5 %.
    expect(&c, "9.2-legendre-exp", "p ln(p) - p + (abs(p-19)+(p-19))", Outcome::Incorrect, "p = 20");
    // And at the low end.
    let v = verdict(&c, "9.2-legendre-exp", None, "p ln(p) - p + (abs(p-0.1)-(p-0.1))");
    assert_eq!(v.verdict, Outcome::Incorrect, "{}", v.feedback);
    // Sampling is deterministic: the same points twice.
    let ex = c.find("3.1-sphere-lagrangian").unwrap();
    let a = lagrange::course::sampling::samples(ex, &ex.default_params()).unwrap();
    let b = lagrange::course::sampling::samples(ex, &ex.default_params()).unwrap();
    assert_eq!(a.points, b.points);
    // Every variable is probed at both exact ends.
    for (j, var) in ex.spec.variables.iter().enumerate() {
        for end in var.range {
            assert!(a.points.iter().any(|p| p[j] == end), "{} never at {end}", var.name);
        }
    }
}

// ---- 7. Lagrangians, Hamiltonians, actions ----

#[test]
fn an_infinite_constant_is_refused_and_a_huge_total_derivative_accepted() {
    let c = common::bundled();
    let infinite = "an infinite constant is not a real-valued function";
    let l = "(m R^2/2)(dtheta^2 + sin(theta)^2 dphi^2) - m g R cos(theta)";
    expect(&c, "3.1-sphere-lagrangian", &format!("{l} + inf"), Outcome::Incorrect, infinite);
    expect(&c, "3.1-sphere-lagrangian", &format!("{l} - ∞"), Outcome::Incorrect, infinite);
    expect(&c, "9.4-pendulum-hamiltonian", "p^2/(2 m l^2) - m g l cos(theta) + inf", Outcome::Incorrect, infinite);
    expect(&c, "10-free-particle-action", "m (q - q0)^2/(2 t) + inf", Outcome::Incorrect, infinite);
    // d/dt(10¹² sin θ) = 10¹² cos θ θ̇, in the exercise's spelling, of any size.
    for k in ["1e6", "1e12", "1e15"] {
        expect(&c, "3.1-sphere-lagrangian", &format!("{l} + {k} cos(θ) θ̇"), Outcome::Correct, "Correct");
    }
    expect(
        &c,
        "3.1-sphere-lagrangian",
        &format!("{l} + 1e12 cos(theta) dtheta + 1e12 sin(phi) dphi"),
        Outcome::Correct,
        "Correct",
    );
    // A real error beside it is still caught, and so is a small one alone.
    expect(
        &c,
        "3.1-sphere-lagrangian",
        &format!("{l} + 1e12 cos(theta) dtheta + 0.001 m g R cos(theta)"),
        Outcome::Incorrect,
        "differs",
    );
    expect(&c, "3.1-sphere-lagrangian", &format!("{l} + 1e-4 m g R cos(theta)"), Outcome::Incorrect, "differs");
    // Not a total derivative: 1e12 θ̇² changes the mass matrix.
    expect(&c, "3.1-sphere-lagrangian", &format!("{l} + 1e12 cos(theta) dtheta^2"), Outcome::Incorrect, "");
}

// ---- 8. The question is not its own answer ----

#[test]
fn eps_contract_two_forbids_the_question() {
    let c = common::bundled();
    expect(&c, "2.10-eps-contract-two", "2 delta(k,m)", Outcome::Correct, "Correct");
    expect(&c, "2.10-eps-contract-two", "eps(i,j,k) eps(i,j,m)", Outcome::Incorrect, "without ε (eps)");
}
