//! Dimensional analysis of answers, end to end: the messages a student gets before the
//! verdict's words, and what `validate` holds an exercise's data to (accepted examples, a
//! system's Lagrangian, the formulas bound to a system's slots).

use lagrange::course::load::{check_semantics, load_sources};
use lagrange::course::{Loaded, check};

const PENDULUM: &str = r#"{"name": "pendulum-d", "coordinates": [{"name": "theta", "dimension": "1"}],
    "params": [{"name": "m", "default": 1, "positive": true, "dimension": "M"},
               {"name": "l", "default": 1, "positive": true, "dimension": "L"},
               {"name": "g", "default": 9.81, "positive": true, "dimension": "L T^-2"}],
    "particles": [{"mass": "m", "position": ["l sin(theta)", "-l cos(theta)"]}],
    "potential": "POTENTIAL",
    "equilibria": [{"name": "down", "q": {"theta": "0"}}]}"#;

/// The small-swing period of a pendulum, with dimensions declared (`extra` goes into the
/// exercise object, `potential` into the system), as a chapter file.
fn chapter(extra: &str, potential: &str, accept: &str) -> String {
    let system = PENDULUM.replace("POTENTIAL", potential);
    format!(
        r#"{{"chapter": "1", "title": "T", "exercises": [{{
            "id": "1.3-period", "title": "t", "prompt": "Find the period T in l and g.",
            "answer": {{"kind": "formula", "dimension": "T"}},
            "model": {{"op": "modes", "system": {system}, "at": "down", "output": "period"}},
            "variables": [
                {{"name": "l", "range": [0.1, 10], "dimension": "L"}},
                {{"name": "g", "range": [1, 25], "dimension": "L T^-2"}},
                {{"name": "m", "range": [0.1, 10], "dimension": "M"}},
                {{"name": "w", "range": [0.1, 10], "dimension": "T^-1"}},
                {{"name": "t", "range": [0.1, 10], "dimension": "T"}}],
            "hints": ["h"], "solution": "s", "examples": {{"accept": ["{accept}"]}} {extra} }}]}}"#
    )
}

fn course(extra: &str, potential: &str, accept: &str) -> Loaded {
    load_sources(&[("exercises/test.json".to_string(), chapter(extra, potential, accept))])
}

fn good() -> Loaded {
    course("", "-m g l cos(theta)", "2 pi sqrt(l/g)")
}

fn feedback(answer: &str) -> (lagrange::answer::Outcome, String) {
    let l = good();
    assert!(l.problems.is_empty(), "{:?}", l.problems);
    let ex = l.course.exercises().next().unwrap();
    let v = check(ex, &ex.default_params(), answer);
    (v.verdict, v.feedback)
}

#[test]
fn a_frequency_given_for_a_period_is_named_first() {
    let (verdict, f) = feedback("sqrt(g/l)");
    assert_eq!(verdict, lagrange::answer::Outcome::Incorrect);
    assert!(f.starts_with("Your answer is 1/time (a frequency), but a time is asked"), "{f}");
    assert!(f.contains("2π/ω"), "{f}");
    // The value's words follow: the verdict is the value's.
    assert!(f.contains("times the correct") || f.contains("differs"), "{f}");
}

#[test]
fn unlike_terms_and_dimensional_arguments_are_named() {
    let (_, f) = feedback("l + 2 pi sqrt(l/g)");
    assert!(f.starts_with("This adds a length (l) to a time (2*pi*sqrt(l/g))"), "{f}");
    let (_, f) = feedback("t sin(w)");
    assert!(f.contains("The argument of sin must be a pure number, but w is 1/time (a frequency) here"), "{f}");
    assert!(f.contains("did you mean sin(w t)?"), "{f}");
    let (verdict, f) = feedback("2 pi sqrt(l/g)");
    assert_eq!(verdict, lagrange::answer::Outcome::Correct);
    assert_eq!(f, "Correct.");
}

#[test]
fn validate_holds_examples_systems_and_bindings_to_their_dimensions() {
    let semantic = |l: &Loaded| -> Vec<String> {
        assert!(l.problems.is_empty(), "{:?}", l.problems);
        let ex = l.course.exercises().next().unwrap();
        check_semantics(ex, &l.course.version)
    };
    assert_eq!(semantic(&good()), Vec::<String>::new());
    // An accepted example that is right by value but adds unlike terms.
    let l = course("", "-m g l cos(theta)", "2 pi sqrt(l/g) + l - l");
    let p = semantic(&l);
    assert!(p.iter().any(|m| m.contains("dimensionally wrong") && m.contains("adds a time")), "{p:?}");
    // A potential that is not an energy (m g instead of m g l).
    let p = semantic(&course("", "-m g cos(theta)", "2 pi sqrt(l/g)"));
    assert!(p.iter().any(|m| m.contains("system pendulum-d: the potential") && m.contains("a force")), "{p:?}");
    // A slot bound to a formula of the wrong dimension.
    let p = semantic(&course(r#", "bind": {"l": "l/g"}"#, "-m g l cos(theta)", "2 pi sqrt(l/g)"));
    assert!(p.iter().any(|m| m.starts_with("bind l = 'l/g'")), "{p:?}");
}

#[test]
fn declarations_are_read_and_checked_when_loading() {
    let l = course("", "-m g l cos(theta)", "2 pi sqrt(l/g)");
    assert!(l.problems.is_empty());
    let bad = |from: &str, to: &str| {
        let json = good_json().replace(from, to);
        load_sources(&[("exercises/test.json".to_string(), json)]).problems
    };
    let p = bad(r#""dimension": "T^-1""#, r#""dimension": "T^-x""#);
    assert!(p.iter().any(|p| p.message.contains("variable w: dimension \"T^-x\"")), "{p:?}");
    let p = bad(r#"{"name": "m", "range": [0.1, 10], "dimension": "M"}"#, r#"{"name": "m", "range": [0.1, 10]}"#);
    assert!(p.iter().any(|p| p.message.contains("m do not: declare every one")), "{p:?}");
    let p = bad(r#""kind": "formula", "dimension": "T""#, r#""kind": "formula", "dimension": "Z""#);
    assert!(p.iter().any(|p| p.message.contains("answer: dimension \"Z\"")), "{p:?}");
}

fn good_json() -> String {
    chapter("", "-m g l cos(theta)", "2 pi sqrt(l/g)")
}

#[test]
fn show_prints_each_symbols_dimension_and_the_answers() {
    let l = good();
    let ex = l.course.exercises().next().unwrap();
    let text = lagrange::cli::show_text(&l.course, ex);
    assert!(text.contains("  g [L T^-2]\n"), "{text}");
    assert!(text.contains("Answer (formula, a time [T]): "), "{text}");
}

#[test]
fn the_lab_checks_a_typed_lagrangian_whose_symbols_declare_dimensions() {
    use lagrange::lab::{Request, prepare};
    let systems = lagrange::models::Systems::default();
    let dims = |list: &[(&str, &str)]| list.iter().map(|(n, d)| (n.to_string(), d.to_string())).collect();
    let pendulum = [("m", "M"), ("l", "L"), ("g", "L T^-2"), ("theta", "1")];
    let lab = |l: &str, d: &[(&str, &str)]| {
        prepare(&systems, &Request { lagrangian: Some(l.into()), dims: dims(d), ..Default::default() })
    };
    assert_eq!(lab("m l^2 dtheta^2/2 + m g l cos(theta)", &pendulum).unwrap().dimension_problems, Vec::<String>::new());
    let p = lab("m l^2 dtheta^2/2 + m g cos(theta)", &pendulum).unwrap().dimension_problems;
    assert!(p.len() == 1 && p[0].contains("adds an energy (m*l^2*dtheta^2/2) to a force"), "{p:?}");
    let p = lab("m l dtheta^2/2", &[("m", "M"), ("l", "L"), ("theta", "1")]).unwrap().dimension_problems;
    assert!(p[0].contains("it is a force, but an energy is asked"), "{p:?}");
    // Without declarations nothing is checked; a name that is not in the formula is an error.
    assert!(lab("m l dtheta^2/2", &[]).unwrap().dimension_problems.is_empty());
    let e = lab("m l dtheta^2/2", &[("q", "L")]).unwrap_err().to_string();
    assert!(e.contains("'q' is not a coordinate or parameter"), "{e}");
}

#[test]
fn validate_checks_the_dimension_of_the_solutions_stated_answer() {
    let with_solution = |s: &str| {
        let json = good_json().replace(r#""solution": "s""#, &format!(r#""solution": "{s}""#));
        let l = load_sources(&[("exercises/test.json".to_string(), json)]);
        let ex = l.course.exercises().next().unwrap();
        check_semantics(ex, &l.course.version)
    };
    assert!(with_solution("For small swings …\\n\\nAnswer: T = 2 pi sqrt(l/g).").is_empty());
    let p = with_solution("For small swings …\\n\\nAnswer: T = 2 pi sqrt(l/g) + l - l.");
    assert!(p.iter().any(|m| m.contains("stated answer '2 pi sqrt(l/g) + l - l' is dimensionally wrong")), "{p:?}");
}
