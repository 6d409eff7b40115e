//! Property tests for the answer parsers: no input panics, limits hold, and printing a
//! parsed formula gives text that parses back to the same values.

use lagrange::answer::index::IndexForm;
use lagrange::expr::{Scope, parse_formula, parse_index, parse_list};
use proptest::prelude::*;

fn scope() -> Scope {
    let empty: Vec<String> = Vec::new();
    Scope::new(["g", "l", "omega0", "dtheta", "p1"].iter().map(|n| (*n, empty.as_slice())))
}

/// Formula-like text: tokens students type, glued in random order.
fn formula_text() -> impl Strategy<Value = String> {
    let token = prop_oneof![
        Just("g".to_string()),
        Just("l".to_string()),
        Just("ω0".to_string()),
        Just("θ̇".to_string()),
        Just("p1".to_string()),
        Just("pi".to_string()),
        Just("e".to_string()),
        Just("inf".to_string()),
        (0u32..1000).prop_map(|n| n.to_string()),
        Just("1.5e3".to_string()),
        Just("+".to_string()),
        Just("-".to_string()),
        Just("−".to_string()),
        Just("*".to_string()),
        Just("/".to_string()),
        Just("^".to_string()),
        Just("**".to_string()),
        Just("²".to_string()),
        Just("√".to_string()),
        Just("(".to_string()),
        Just(")".to_string()),
        Just(",".to_string()),
        Just(" ".to_string()),
        Just("sqrt(".to_string()),
        Just("sin(".to_string()),
        Just("abs(".to_string()),
        Just("ln(".to_string()),
        Just("delta(j,k)".to_string()),
        Just("|".to_string()),
        Just("½".to_string()),
        Just("⅔".to_string()),
        Just("1,5".to_string()),
    ];
    prop::collection::vec(token, 0..40).prop_map(|v| v.concat())
}

/// A scope with Unicode-spelled, dotted and subscripted names, and a definition.
fn notation_scope() -> Scope {
    let empty: Vec<String> = Vec::new();
    let names = ["r", "phi", "dr", "dphi", "theta", "dtheta", "omega", "omega0", "t", "m2", "m", "v", "c"];
    let base = Scope::new(names.iter().map(|n| (*n, empty.as_slice())));
    let gamma = parse_formula("1/sqrt(1 + v^2/c^2)", &base).unwrap();
    base.with_definitions(vec![lagrange::expr::Definition {
        name: "gamma".into(),
        text: "1/sqrt(1 + v^2/c^2)".into(),
        expr: gamma,
    }])
}

/// The notes' notation: bare function arguments, powers on functions, glued names.
fn notation_text() -> impl Strategy<Value = String> {
    let token = prop_oneof![
        Just("r".to_string()),
        Just("φ".to_string()),
        Just("φ̇".to_string()),
        Just("ṙ".to_string()),
        Just("θ".to_string()),
        Just("θ̇".to_string()),
        Just("ω".to_string()),
        Just("ω₀".to_string()),
        Just("t".to_string()),
        Just("m₂".to_string()),
        Just("m".to_string()),
        Just("γ".to_string()),
        Just("gamma".to_string()),
        Just("rφ̇".to_string()),
        Just("ωt".to_string()),
        Just("mγv".to_string()),
        Just("ṙφ̇".to_string()),
        (1u32..10).prop_map(|n| n.to_string()),
        Just(" ".to_string()),
        Just(" ".to_string()),
        Just("sin ".to_string()),
        Just("cos".to_string()),
        Just("cot ".to_string()),
        Just("sin^2 ".to_string()),
        Just("cos² ".to_string()),
        Just("sin(".to_string()),
        Just("(".to_string()),
        Just(")".to_string()),
        Just("+".to_string()),
        Just("-".to_string()),
        Just("*".to_string()),
        Just("/".to_string()),
        Just("^".to_string()),
        Just("²".to_string()),
    ];
    prop::collection::vec(token, 1..14).prop_map(|v| v.concat())
}

/// Whether every name in `text` is one the scope knows, a function or a constant.
fn names_known(text: &str, sc: &Scope) -> bool {
    lagrange::expr::identifiers(text).is_ok_and(|names| names.iter().all(|n| sc.knows(n) || n == "pi" || n == "e"))
}

/// The name characters of a text, in order: what a suggestion must keep.
fn letters(text: &str) -> String {
    text.chars().filter(|c| !c.is_whitespace() && !"*()".contains(*c)).collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1500, ..ProptestConfig::default() })]

    /// The printed "read as" of anything in the notes' notation parses back to the same tree.
    #[test]
    fn printed_notation_parses_back_to_the_same_tree(s in notation_text()) {
        let sc = notation_scope();
        if let Ok(e) = parse_formula(&s, &sc) {
            let printed = e.to_string();
            let back = parse_formula(&printed, &sc);
            prop_assert!(back.is_ok(), "'{}' printed as '{}' does not parse: {:?}", s, printed, back);
            let back = back.unwrap();
            prop_assert_eq!(back.to_string(), printed.clone(), "'{}'", s);
            let x: [f64; 13] = [1.3, 0.4, 0.7, 1.1, 0.5, 0.9, 2.0, 1.5, 0.3, 1.7, 2.2, 0.6, 1.9];
            let (a, b) = (e.eval(&x), back.eval(&x));
            prop_assert!(a == b || (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-12 * a.abs().max(1.0),
                "'{}' → '{}': {} vs {}", s, printed, a, b);
        }
    }

    /// A suggestion re-parses in the same scope, names only what the scope knows, and keeps
    /// the typed characters of what it replaces (splits and brackets only); spelling fixes
    /// (a case or a typo in one name) replace that one name.
    #[test]
    fn suggestions_reparse_and_keep_the_typed_names(s in notation_text()) {
        let sc = notation_scope();
        if let Err(err) = parse_formula(&s, &sc)
            && let Some(sugg) = &err.suggestion
        {
            // A function's name is suggested only before its '(' and parses with it.
            let call = s.chars().skip(err.span.end).find(|c| !c.is_whitespace()) == Some('(');
            let alone = if call { format!("{sugg}(1)") } else { sugg.clone() };
            prop_assert!(parse_formula(&alone, &sc).is_ok(), "'{}': suggestion '{}' does not parse", s, sugg);
            prop_assert!(names_known(&alone, &sc), "'{}': suggestion '{}' uses an unknown name", s, sugg);
            let replaced: String = s.chars().skip(err.span.start).take(err.span.end - err.span.start).collect();
            let respelled = !err.message.contains("product") && !err.message.contains("parentheses");
            prop_assert!(respelled || letters(&replaced) == letters(sugg),
                "'{}': '{}' suggested for '{}' drops or changes a name", s, sugg, replaced);
            // In place, the suggestion binds as one unit with what surrounds it (unless a
            // power follows: `ml²` is m·l², as m l² is): it changes no value.
            let after = s.chars().skip(err.span.end).find(|c| !c.is_whitespace());
            if !matches!(after, Some('^' | '²')) {
                let fixed: String = s.chars().take(err.span.start).chain(sugg.chars()).chain(s.chars().skip(err.span.end)).collect();
                let grouped: String = s.chars().take(err.span.start).chain(format!("({sugg})").chars()).chain(s.chars().skip(err.span.end)).collect();
                if let (Ok(a), Ok(b)) = (parse_formula(&fixed, &sc), parse_formula(&grouped, &sc)) {
                    let x: [f64; 13] = [1.3, 0.4, 0.7, 1.1, 0.5, 0.9, 2.0, 1.5, 0.3, 1.7, 2.2, 0.6, 1.9];
                    let (a, b) = (a.eval(&x), b.eval(&x));
                    prop_assert!(a == b || (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-12 * a.abs().max(1.0),
                        "'{}': with the suggestion '{}' in place it reads {} but grouped {}", s, sugg, a, b);
                }
            }
        }
    }

    /// The other reading of a/bc differs only where the text has an implicit product after
    /// a '/', and both readings print and parse back.
    #[test]
    fn the_other_reading_parses_back(s in notation_text()) {
        let sc = notation_scope();
        if let Ok((e, Some(other))) = lagrange::expr::parse_readings(&s, &sc) {
            prop_assert!(s.contains('/'), "'{}' has another reading without a '/'", s);
            prop_assert!(e != other);
            let back = parse_formula(&other.to_string(), &sc);
            prop_assert!(back.is_ok(), "'{}': the other reading '{}' does not parse", s, other);
            prop_assert_eq!(back.unwrap(), other);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_text_never_panics(s in any::<String>()) {
        let sc = scope();
        let _ = parse_formula(&s, &sc);
        let _ = parse_list(&s, &sc);
        if let Ok(e) = parse_index(&s) {
            let _ = IndexForm::new(&e);
        }
        // The helpers feedback reads typed text with.
        for n in lagrange::expr::bare_numbers(&s) {
            prop_assert!(lagrange::expr::significant_digits(&n) >= 1);
        }
        let _ = lagrange::expr::decimal_comma(&s);
        let _ = lagrange::expr::builtins_used(&s);
    }

    #[test]
    fn formula_like_text_never_panics_and_evaluates(s in formula_text(), x in prop::array::uniform5(-10.0f64..10.0)) {
        let sc = scope();
        if let Ok(e) = parse_formula(&s, &sc) {
            let v = e.eval(&x);
            // A finite value has no cause to name; a non-finite one names one unless a typed
            // `inf` explains it.
            let cause = e.non_finite_cause(&x);
            prop_assert!(!v.is_finite() || cause.is_none(), "{s}: {v} with cause {cause:?}");
            prop_assert!(v.is_finite() || cause.is_some() || s.contains("inf"), "{s}: {v} with no cause");
        }
        let _ = parse_list(&s, &sc);
    }

    #[test]
    fn printed_form_parses_back_to_the_same_values(s in formula_text(), x in prop::array::uniform5(0.1f64..3.0)) {
        let sc = scope();
        if let Ok(e) = parse_formula(&s, &sc) {
            let printed = e.to_string();
            let back = parse_formula(&printed, &sc).unwrap_or_else(|err| panic!("'{s}' printed as '{printed}' does not parse: {err}"));
            let (a, b) = (e.eval(&x), back.eval(&x));
            prop_assert!(a == b || (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-12 * a.abs().max(1.0),
                "'{}' → '{}': {} vs {}", s, printed, a, b);
        }
    }

    #[test]
    fn errors_point_inside_the_input(s in formula_text()) {
        if let Err(e) = parse_formula(&s, &scope()) {
            let n = s.chars().count();
            prop_assert!(e.span.start <= n + 1 && e.span.end <= n + 1, "span {:?} for {} chars", e.span, n);
            let _ = e.render(&s);
        }
    }

    #[test]
    fn deep_nesting_is_refused_not_overflowed(depth in 60usize..5000, kind in 0usize..4) {
        let s = match kind {
            0 => format!("{}1{}", "(".repeat(depth), ")".repeat(depth)),
            1 => format!("{}1", "-".repeat(depth)),
            2 => format!("{}1", "√".repeat(depth)),
            _ => vec!["2"; depth].join("^"),
        };
        let sc = scope();
        let r = parse_formula(&s, &sc);
        if depth > 64 {
            prop_assert!(r.is_err());
        }
    }
}

#[test]
fn hundred_thousand_parentheses_are_refused_quickly() {
    let s = format!("{}1{}", "(".repeat(100_000), ")".repeat(100_000));
    let e = parse_formula(&s, &scope()).unwrap_err();
    assert!(e.message.contains("bytes"), "{}", e.message);
    // Within the byte limit, nesting is what stops it.
    let s = format!("{}1{}", "(".repeat(2000), ")".repeat(2000));
    assert!(parse_formula(&s, &scope()).unwrap_err().message.contains("deeply"));
    let s = format!("{}delta(i,j){}", "(".repeat(2000), ")".repeat(2000));
    assert!(parse_index(&s).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    /// Exercise files, submissions and progress files are untrusted too.
    #[test]
    fn file_parsers_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400), text in any::<String>()) {
        let course = lagrange::course::bundled().course;
        let _ = lagrange::course::load::load_sources(&[("f.json".into(), text.clone())]);
        let _ = lagrange::grade::grade_bytes(&course, "s.json", &bytes);
        let _ = lagrange::grade::grade_bytes(&course, "s.json", text.as_bytes());
        let quoted = serde_json::to_string(&text).unwrap();
        let wrapped = format!(r#"{{"student": "x", "answers": {{"2.10-eps-delta": {quoted}, "9.2-legendre-power": {quoted}}}}}"#);
        let r = lagrange::grade::grade_bytes(&course, "s.json", wrapped.as_bytes());
        prop_assert!(r.problems.is_empty());
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("progress.json");
        std::fs::write(&path, &bytes).unwrap();
        let _ = lagrange::progress::load(&path);
        // Assignments, rosters and times are read from files instructors and LMSs write.
        let _ = lagrange::course::Assignment::parse(&text, &course);
        let _ = lagrange::grade::roster::Roster::parse(&bytes);
        let _ = lagrange::grade::roster::Roster::parse(text.as_bytes());
        let _ = lagrange::clock::Timestamp::parse(&text);
    }

    /// Assignments with random field values are read or refused with problems, never a panic;
    /// a refused one names the fields.
    #[test]
    fn random_assignment_fields_are_reported_not_fatal(
        id in "[a-z0-9 ./-]{0,8}",
        version in prop_oneof![Just("2".to_string()), "[0-9]{1,2}"],
        points in prop_oneof![(-1e4f64..1e4).prop_map(|p| p.to_string()), Just("\"3\"".to_string()), Just("null".to_string())],
        exercise in prop_oneof![Just("2.10-eps-delta".to_string()), "[0-9.a-z-]{0,16}"],
        reveal in prop_oneof![Just("feedback"), Just("values"), Just("verdict"), Just("all")],
        due in prop_oneof![Just("2027-02-01T23:59:00Z".to_string()), "[0-9T:Z-]{0,22}"],
    ) {
        let course = lagrange::course::bundled().course;
        let text = format!(
            r#"{{"assignment": {}, "course_version": {}, "reveal": "{reveal}", "due": {},
                "exercises": [{{"id": {}, "points": {points}}}]}}"#,
            serde_json::to_string(&id).unwrap(),
            serde_json::to_string(&version).unwrap(),
            serde_json::to_string(&due).unwrap(),
            serde_json::to_string(&exercise).unwrap()
        );
        match lagrange::course::Assignment::parse(&text, &course) {
            Ok(a) => {
                prop_assert_eq!(&a.course_version, &course.version);
                prop_assert!(a.total().is_finite() && a.total() >= 0.0);
            }
            Err(problems) => prop_assert!(!problems.is_empty() && problems.iter().all(|p| !p.is_empty())),
        }
    }

    /// Structurally valid chapter files with random field values load or report problems.
    #[test]
    fn random_exercise_fields_are_reported_not_fatal(lo in -1e3f64..1e3, hi in -1e3f64..1e3, def in -1e3f64..1e3,
                                                       kind in 0usize..4, model in 0usize..6) {
        let kinds = [r#"{"kind": "formula"}"#, r#"{"kind": "set", "length": 2}"#, r#"{"kind": "index", "free": ["k","m"]}"#, r#"{"kind": "choice", "options": []}"#];
        let models = ["legendre.power", "modes.double_pendulum_omega2", "levi_civita.contract_two", "rigid_body.unstable_axis", "nope", "legendre.abs"];
        let json = format!(
            r#"{{"chapter": "9", "title": "t", "exercises": [{{"id": "9.1-x", "title": "t", "prompt": "p",
               "answer": {}, "model": "{}",
               "params": [{{"name": "beta", "default": {def}, "range": [{lo}, {hi}]}}],
               "variables": [{{"name": "p", "range": [{lo}, {hi}]}}, {{"name": "g", "range": [1, 2]}}, {{"name": "l", "range": [1, 2]}}, {{"name": "m", "range": [1, 2]}}],
               "hints": ["h"], "solution": "s"}}]}}"#,
            kinds[kind], models[model]);
        let l = lagrange::course::load::load_sources(&[("f.json".into(), json)]);
        prop_assert!(l.course.exercises().count() + l.problems.len() >= 1);
        for ex in l.course.exercises() {
            let _ = lagrange::course::check(ex, &ex.default_params(), "p");
        }
    }
}

/// Lagrangian-like text: velocities, coordinates, functions and operators, glued.
fn lagrangian_text() -> impl Strategy<Value = String> {
    let token = prop_oneof![
        Just("x".to_string()),
        Just("dx".to_string()),
        Just("y".to_string()),
        Just("dy".to_string()),
        Just("k".to_string()),
        Just("t".to_string()),
        (0u32..20).prop_map(|n| n.to_string()),
        Just("+".to_string()),
        Just("-".to_string()),
        Just("*".to_string()),
        Just("/".to_string()),
        Just("^".to_string()),
        Just("^2".to_string()),
        Just("(".to_string()),
        Just(")".to_string()),
        Just(" ".to_string()),
        Just("sqrt(".to_string()),
        Just("cos(".to_string()),
        Just("exp(".to_string()),
        Just("ln(".to_string()),
    ];
    prop::collection::vec(token, 1..30).prop_map(|v| v.concat())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    /// Any formula as a Lagrangian: the lab analyses it, integrates it or explains why not,
    /// and the lagrangian answer kind judges it; nothing panics.
    #[test]
    fn random_formulas_as_lagrangians_never_panic(l in lagrangian_text(), x in -2.0f64..2.0, v in -2.0f64..2.0) {
        thread_local!(static COURSE: lagrange::course::Course = lagrange::course::bundled().course);
        COURSE.with(|course| {
            let req = lagrange::lab::Request {
                lagrangian: Some(format!("dx^2/2 + dy^2/2 + {l}")),
                state: vec![("x".into(), x), ("dx".into(), v)],
                evolve: Some(0.5),
                ..Default::default()
            };
            if let Ok(lab) = lagrange::lab::prepare(&course.systems, &req)
                && let Ok(a) = lagrange::lab::analyse(lab, &req)
            {
                let _ = a.text();
                let _ = a.json();
                let _ = a.plot();
            }
            let ex = course.find("8.4-double-pendulum-lagrangian").unwrap();
            let _ = lagrange::course::check(ex, &[], &l.replace('x', "theta1").replace('y', "theta2"));
        });
    }
}
