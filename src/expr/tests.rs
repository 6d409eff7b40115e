use super::*;

fn scope(names: &[&str]) -> Scope {
    let empty: Vec<String> = Vec::new();
    Scope::new(names.iter().map(|n| (*n, empty.as_slice())))
}

fn val(src: &str, names: &[&str], vars: &[f64]) -> f64 {
    let s = scope(names);
    parse_formula(src, &s).unwrap_or_else(|e| panic!("{src}: {e}")).eval(vars)
}

fn err(src: &str, names: &[&str]) -> ParseError {
    parse_formula(src, &scope(names)).expect_err(src)
}

#[test]
fn precedence_and_associativity() {
    assert_eq!(val("-x^2", &["x"], &[3.0]), -9.0);
    assert_eq!(val("2^-1", &[], &[]), 0.5);
    assert_eq!(val("2^3^2", &[], &[]), 512.0);
    assert_eq!(val("2**3", &[], &[]), 8.0);
    assert_eq!(val("1 - 2 - 3", &[], &[]), -4.0);
    assert_eq!(val("8/4/2", &[], &[]), 1.0);
    assert_eq!(val("2/3x", &["x"], &[3.0]), 2.0);
    assert_eq!(val("(-2)^3", &[], &[]), -8.0);
    assert_eq!(val("-2^2", &[], &[]), -4.0);
    assert_eq!(val("exp(-x^2)", &["x"], &[2.0]), (-4.0f64).exp());
}

#[test]
fn implicit_multiplication() {
    let v = &[2.0, 5.0];
    assert_eq!(val("2 g", &["g", "l"], v), 4.0);
    assert_eq!(val("2g", &["g", "l"], v), 4.0);
    assert_eq!(val("g l", &["g", "l"], v), 10.0);
    assert_eq!(val("(g)(l)", &["g", "l"], v), 10.0);
    assert_eq!(val("2 sqrt(2)", &[], &[]), 2.0 * 2f64.sqrt());
    assert_eq!(val("g(l+1)", &["g", "l"], v), 12.0);
    assert!(err("2 3", &[]).message.contains("two numbers"));
}

#[test]
fn unicode_spellings() {
    let names = &["g", "l", "omega", "dtheta", "theta"];
    let v = &[9.0, 4.0, 2.0, 3.0, 0.5];
    assert_eq!(val("√(g/l)", names, v), 1.5);
    assert_eq!(val("√2", names, v), 2f64.sqrt());
    assert_eq!(val("ω²", names, v), 4.0);
    assert_eq!(val("−ω × θ̇ · 2", names, v), -12.0);
    assert_eq!(val("cos(θ)", names, v), 0.5f64.cos());
    assert_eq!(val("π", names, v), std::f64::consts::PI);
    assert_eq!(val("∞", names, v), f64::INFINITY);
    assert_eq!(val("√x²", &["x"], &[-3.0]), 3.0);
    assert_eq!(val("√2 g", names, v), 2f64.sqrt() * 9.0);
}

#[test]
fn functions_and_constants() {
    let x = 0.7f64;
    for (src, want) in [
        ("sqrt(x)", x.sqrt()),
        ("exp(x)", x.exp()),
        ("ln(x)", x.ln()),
        ("log(x)", x.ln()),
        ("log10(x)", x.log10()),
        ("sin(x)+cos(x)+tan(x)", x.sin() + x.cos() + x.tan()),
        ("asin(x)+acos(x)+atan(x)", x.asin() + x.acos() + x.atan()),
        ("sinh(x)+cosh(x)+tanh(x)", x.sinh() + x.cosh() + x.tanh()),
        ("abs(-x)", x),
        ("e^x", x.exp()),
        ("inf", f64::INFINITY),
    ] {
        let got = val(src, &["x"], &[x]);
        assert!(got == want || (got - want).abs() < 1e-15, "{src}");
    }
    // A variable named e shadows the constant.
    assert_eq!(val("e", &["e"], &[0.3]), 0.3);
}

#[test]
fn display_shows_how_the_answer_was_read() {
    let s = scope(&["g", "l", "x", "omega"]);
    let show = |src: &str| parse_formula(src, &s).unwrap().to_string();
    assert_eq!(show("2/3x"), "(2/3)*x");
    assert_eq!(show("(g/l)(2-sqrt(2))"), "(g/l)*(2 - sqrt(2))");
    assert_eq!(show("-x^2"), "-x^2");
    assert_eq!(show("(-x)^2"), "(-x)^2");
    assert_eq!(show("ω²"), "omega^2");
    assert_eq!(show("a - (b - c)".replace(['a', 'b', 'c'], "x").as_str()), "x - (x - x)");
    assert_eq!(show("2^-1"), "2^(-1)");
    assert_eq!(show("1e-7"), "1e-7");
}

#[test]
fn errors_name_the_column_and_suggest() {
    let e = err("2 gl", &["g", "l"]);
    assert_eq!(e.span, Span::new(2, 4));
    assert_eq!(e.suggestion.as_deref(), Some("g*l"));
    let e = err("omgea", &["omega"]);
    assert_eq!(e.suggestion.as_deref(), Some("omega"));
    let e = err("L", &["l"]);
    assert!(e.message.contains("case-sensitive"));
    assert!(err("x", &["g", "l"]).message.contains("may use g, l"));
    assert!(err("sqrt 2", &[]).message.contains("parentheses"));
    assert!(err("(1+2", &[]).message.contains("never closed"));
    assert!(err("1+", &[]).message.contains("ends"));
    assert!(err("", &[]).message.contains("empty"));
    assert!(err("   ", &[]).message.contains("empty"));
    assert!(err("1)", &[]).message.contains("unmatched"));
    assert!(err("sin(1,2)", &[]).message.contains("one argument"));
    assert!(err("delta(j,k)", &[]).message.contains("index"));
    assert!(err("[1]+2", &[]).message.contains("list"));
    let e = err("g = 2", &["g"]);
    assert_eq!(e.column("g = 2"), 3);
    let r = err("2 gl", &["g", "l"]).render("2 gl");
    assert_eq!(r, "2 gl\n  ^^ unknown name 'gl' (write a product with * or a space)\ndid you mean: g*l");
}

#[test]
fn untrusted_input_is_bounded() {
    let deep = format!("{}1{}", "(".repeat(100_000), ")".repeat(100_000));
    assert!(deep.len() > MAX_INPUT_BYTES);
    assert!(err(&deep, &[]).message.contains("bytes"));
    let nested = format!("{}1{}", "(".repeat(1000), ")".repeat(1000));
    assert!(err(&nested, &[]).message.contains("bytes") || err(&nested, &[]).message.contains("deeply"));
    let nested = format!("{}1{}", "(".repeat(100), ")".repeat(100));
    assert!(err(&nested, &[]).message.contains("deeply"));
    let negs = "-".repeat(2000) + "1";
    assert!(err(&negs, &[]).message.contains("deeply"));
    let long = vec!["1"; 2000].join("+");
    assert!(err(&long, &[]).message.contains("too long"));
    assert_eq!(val("10^10^10", &[], &[]), f64::INFINITY);
    assert!(val("(-1)^0.5", &[], &[]).is_nan());
    assert!(val("0/0", &[], &[]).is_nan());
    assert_eq!(val("2^1e9", &[], &[]), f64::INFINITY);
}

#[test]
fn lists_and_index_expressions() {
    let s = scope(&["g", "l"]);
    let l = parse_list("(g/l)(2-√2), (g/l)(2+√2)", &s).unwrap();
    assert_eq!(l.len(), 2);
    assert_eq!(parse_list("(1, 2, 3)", &s).unwrap().len(), 3);
    assert_eq!(parse_list("[1, 2]", &s).unwrap().len(), 2);
    assert_eq!(parse_list("{g, l}", &s).unwrap().len(), 2);
    assert_eq!(parse_list("(g)(l)", &s).unwrap().len(), 1);
    assert_eq!(parse_list("(g + l)", &s).unwrap().len(), 1);
    assert!(parse_list("1,,2", &s).unwrap_err().message.contains("empty"));
    let ix = parse_index("delta(j,l) δ(k,m) - δ_jm δ_kl").unwrap();
    assert!(ix.has_index_symbols());
    assert!(parse_index("eps(i,j)").unwrap_err().message.contains("3 indices"));
    assert!(parse_index("delta(j,4)").unwrap_err().message.contains("index"));
    assert!(parse_index("x").unwrap_err().message.contains("index answer"));
}

#[test]
fn dual_evaluation_gives_derivatives() {
    use num_dual::Dual64;
    let s = scope(&["x"]);
    let e = parse_formula("x^3 + sin(x) + 2^x", &s).unwrap();
    let x = 0.8;
    let d = e.eval(&[Dual64::new(x, 1.0)]);
    let want = 3.0 * x * x + x.cos() + 2f64.powf(x) * 2f64.ln();
    assert!((d.eps - want).abs() < 1e-14);
}

#[test]
fn specializing_fixes_variables_and_folds_what_is_left_constant() {
    let empty: Vec<String> = Vec::new();
    let sc = Scope::new(["x", "a", "b"].iter().map(|n| (*n, empty.as_slice())));
    let e = parse_formula("(a + b)^2 x^2 / 2 + sin(b) + a^b x", &sc).unwrap();
    let s = e.specialize(&[None, Some(1.5), Some(2.0)]);
    assert!(s.nodes.len() < e.nodes.len(), "{} vs {}", s.nodes.len(), e.nodes.len());
    for x in [-2.0, 0.3, 1.7] {
        let (full, short) = (e.eval(&[x, 1.5, 2.0]), s.eval(&[x, f64::NAN, f64::NAN]));
        assert!((full - short).abs() <= 1e-14 * full.abs().max(1.0), "{full} vs {short}");
    }
    assert_eq!(e.specialize(&[Some(1.0), Some(2.0), Some(3.0)]).nodes.len(), 1);
}

#[test]
fn non_finite_values_name_their_cause() {
    use super::NonFinite::*;
    let scope = Scope::new([("x", &[][..])]);
    let cause = |src: &str, x: f64| parse_formula(src, &scope).unwrap().non_finite_cause(&[x]);
    assert_eq!(cause("exp(1000)", 0.0), Some(Overflow));
    assert_eq!(cause("10^400", 0.0), Some(Overflow));
    assert_eq!(cause("x*1e308*10", 1.0), Some(Overflow));
    assert_eq!(cause("1/x", 0.0), Some(DivisionByZero));
    assert_eq!(cause("x^(-2)", 0.0), Some(DivisionByZero));
    assert_eq!(cause("ln(x)", 0.0), Some(Domain("the logarithm of 0")));
    assert_eq!(cause("sqrt(x)", -1.0), Some(Domain("the square root of a negative number")));
    assert_eq!(cause("inf - inf", 0.0), Some(Indeterminate));
    assert_eq!(cause("x inf", 0.0), Some(Indeterminate));
    // A typed infinity is meant, and finite values have no cause.
    assert_eq!(cause("inf", 0.0), None);
    assert_eq!(cause("2 inf + x", 3.0), None);
    assert_eq!(cause("1/(1/x)", 0.0), None, "1/0 = inf inside, but 1/inf = 0 is finite");
    assert_eq!(cause("x + 1", 2.0), None);
}

fn sugg(src: &str, names: &[&str]) -> Option<String> {
    err(src, names).suggestion
}

const POLAR: &[&str] =
    &["r", "phi", "dr", "dphi", "theta", "dtheta", "omega", "omega0", "t", "m2", "gamma", "psi", "x"];

#[test]
fn functions_apply_to_a_single_name() {
    let v = &[2.0, 0.3, 0.5, 0.7, 0.4, 1.1, 3.0, 1.5, 0.25, 2.0, 0.9, 0.6, 0.2];
    let at = |src: &str| val(src, POLAR, v);
    assert_eq!(at("cos θ"), 0.4f64.cos());
    assert_eq!(at("sin θ̇"), 1.1f64.sin());
    assert_eq!(at("cos ω₀"), 1.5f64.cos());
    assert_eq!(at("sin phi"), 0.3f64.sin());
    assert_eq!(at("sin θ cos φ"), 0.4f64.sin() * 0.3f64.cos());
    assert_eq!(at("2 sin θ"), 2.0 * 0.4f64.sin());
    assert_eq!(at("sin θ/2"), 0.4f64.sin() / 2.0);
    assert_eq!(at("θ̇ cos ψ"), 1.1 * 0.6f64.cos());
    assert_eq!(at("-sin θ + 1"), 1.0 - 0.4f64.sin());
    assert_eq!(at("sin pi"), std::f64::consts::PI.sin());
    let s = scope(POLAR);
    assert_eq!(parse_formula("sin θ cos φ", &s).unwrap().to_string(), "sin(theta)*cos(phi)");
}

#[test]
fn unbracketed_arguments_that_are_not_one_name_are_refused_with_brackets() {
    assert_eq!(sugg("sin 2θ", POLAR).as_deref(), Some("sin(2θ)"));
    assert_eq!(sugg("sin 2 θ", POLAR).as_deref(), Some("sin(2 θ)"));
    assert_eq!(sugg("sin ωt", POLAR).as_deref(), Some("sin(ω t)"));
    assert_eq!(sugg("sin ωt + 1", POLAR).as_deref(), Some("sin(ω t)"));
    assert!(err("sin 2θ", POLAR).message.contains("parentheses"));
    // Where the argument's end is not clear, no suggestion.
    assert_eq!(sugg("sin 2θ/3", POLAR), None);
    assert_eq!(sugg("sin 2θ^2", POLAR), None);
    // An unknown name gets the message about the name.
    assert!(err("sin q", POLAR).message.contains("unknown name 'q'"));
    assert!(err("sqrt 2", &[]).message.contains("parentheses"));
}

#[test]
fn a_power_after_a_bare_argument_is_refused_with_both_readings() {
    for src in ["sin θ^2", "sin θ²"] {
        let e = err(src, POLAR);
        assert!(e.message.contains("two readings"), "{src}: {}", e.message);
        assert!(e.message.contains("sin(θ^2)") || e.message.contains("sin(θ²)"), "{}", e.message);
        assert!(e.message.contains("sin(θ)^2") || e.message.contains("sin(θ)²"), "{}", e.message);
        assert_eq!(e.suggestion, None);
    }
    assert!(err("sin θ φ", POLAR).message.contains("two readings"));
    assert!(err("sin θ (1 + r)", POLAR).message.contains("two readings"));
}

#[test]
fn powers_written_on_the_function() {
    let x = 0.7f64;
    assert_eq!(val("sin^2(x)", &["x"], &[x]), x.sin().powi(2));
    assert_eq!(val("sin²(x)", &["x"], &[x]), x.sin().powi(2));
    assert_eq!(val("cos^2 x", &["x"], &[x]), x.cos().powi(2));
    assert_eq!(val("cos² x + sin² x", &["x"], &[x]), x.cos().powi(2) + x.sin().powi(2));
    for src in ["sin^-1(x)", "sin⁻¹(x)", "sin^(-1)(x)", "sin^-1 x"] {
        let e = err(src, &["x"]);
        assert!(e.message.contains("ambiguous") && e.message.contains("asin(x)"), "{src}: {}", e.message);
        assert!(e.message.contains("1/sin(x)"), "{}", e.message);
    }
    assert!(err("sin^x(x)", &["x"]).message.contains("whole number"));
    let s = scope(&["x"]);
    assert_eq!(parse_formula("sin^2(x)", &s).unwrap().to_string(), "sin(x)^2");
}

#[test]
fn inverse_hyperbolic_and_reciprocal_functions() {
    use num_dual::Dual64;
    let x = 0.4f64;
    let y = 1.7f64;
    for (src, at, want) in [
        ("asinh(x)", x, x.asinh()),
        ("arsinh(x)", x, x.asinh()),
        ("arcsinh(x)", x, x.asinh()),
        ("acosh(x)", y, y.acosh()),
        ("arcosh(x)", y, y.acosh()),
        ("arccosh(x)", y, y.acosh()),
        ("atanh(x)", x, x.atanh()),
        ("artanh(x)", x, x.atanh()),
        ("arctanh(x)", x, x.atanh()),
        ("arcsin(x)", x, x.asin()),
        ("arccos(x)", x, x.acos()),
        ("arctan(x)", x, x.atan()),
        ("cot(x)", x, 1.0 / x.tan()),
        ("sec(x)", x, 1.0 / x.cos()),
        ("csc(x)", x, 1.0 / x.sin()),
        ("coth(x)", x, 1.0 / x.tanh()),
    ] {
        let got = val(src, &["x"], &[at]);
        assert!((got - want).abs() < 1e-14 * want.abs().max(1.0), "{src}: {got} vs {want}");
        // The dual evaluation's slope agrees with a central difference.
        let e = parse_formula(src, &scope(&["x"])).unwrap();
        let d: f64 = e.eval(&[Dual64::new(at, 1.0)]).eps;
        let h = 1e-6;
        let fd: f64 = (e.eval(&[at + h]) - e.eval(&[at - h])) / (2.0 * h);
        assert!((d - fd).abs() < 1e-6 * d.abs().max(1.0), "{src}: {d} vs {fd}");
    }
    use super::NonFinite::*;
    let cause = |src: &str, x: f64| parse_formula(src, &scope(&["x"])).unwrap().non_finite_cause(&[x]);
    assert_eq!(cause("acosh(x)", 0.5), Some(Domain("acosh of a number below 1")));
    assert_eq!(cause("atanh(x)", 2.0), Some(Domain("atanh of a number outside (-1, 1)")));
    assert_eq!(cause("atanh(x)", 1.0), Some(Domain("atanh of a number outside (-1, 1)")));
    assert_eq!(cause("cot(x)", 0.0), Some(DivisionByZero));
    assert_eq!(cause("csc(x)", 0.0), Some(DivisionByZero));
    assert_eq!(cause("coth(x)", 0.0), Some(DivisionByZero));
    // `cot` is a function now, not a misspelling of `cos`.
    assert!(parse_formula("cot x", &scope(&["x"])).is_ok());
}

#[test]
fn suggestions_split_names_as_typed() {
    assert_eq!(sugg("rφ̇", POLAR).as_deref(), Some("r*φ̇"));
    assert_eq!(sugg("γṙ", POLAR).as_deref(), Some("γ*ṙ"));
    assert_eq!(sugg("ṙφ̇", POLAR).as_deref(), Some("ṙ*φ̇"));
    assert_eq!(sugg("m₂θ̇", POLAR).as_deref(), Some("m₂*θ̇"));
    assert_eq!(sugg("2 gl", &["g", "l"]).as_deref(), Some("g*l"));
    // After '/', the product may be all of the denominator or not: no suggestion.
    let e = err("1/gl", &["g", "l"]);
    assert_eq!(e.suggestion, None);
    assert!(e.message.contains("denominator"));
    // A single letter is no misspelling of pi.
    for letter in ["i", "j", "k"] {
        let e = err(letter, &[]);
        assert_eq!(e.suggestion, None, "{letter}");
    }
}

#[test]
fn a_number_with_two_decimal_points_says_so() {
    let e = err("1.37.3", &[]);
    assert!(e.message.contains("more than one decimal point"), "{}", e.message);
    assert!(err("2 3", &[]).message.contains("two numbers"));
}

#[test]
fn a_division_followed_by_an_implicit_product_has_the_other_reading() {
    let s = scope(&["gamma", "m", "q", "q0", "t", "a", "b", "c"]);
    let readings = |src: &str| {
        let (e, o) = parse_readings(src, &s).unwrap();
        (e.to_string(), o.map(|o| o.to_string()))
    };
    assert_eq!(readings("gamma/2m"), ("(gamma/2)*m".into(), Some("gamma/(2*m)".into())));
    assert_eq!(readings("γ/2 m"), ("(gamma/2)*m".into(), Some("gamma/(2*m)".into())));
    assert_eq!(readings("a/b c"), ("(a/b)*c".into(), Some("a/(b*c)".into())));
    assert_eq!(readings("m(q-q0)^2/2t"), ("(m*(q - q0)^2/2)*t".into(), Some("m*(q - q0)^2/(2*t)".into())));
    assert_eq!(readings("a/(b c)"), ("a/(b*c)".into(), None));
    assert_eq!(readings("a b/c"), ("a*b/c".into(), None));
    assert_eq!(readings("a/b + c"), ("a/b + c".into(), None));
    assert_eq!(readings("a/b*c"), ("(a/b)*c".into(), None));
}

#[test]
fn definitions_are_inlined_and_print_by_name() {
    let s = scope(&["v", "c", "m"]);
    let gamma = parse_formula("1/sqrt(1 - v^2/c^2)", &s).unwrap();
    let s =
        s.with_definitions(vec![Definition { name: "gamma".into(), text: "1/sqrt(1 - v^2/c^2)".into(), expr: gamma }]);
    let v = [0.6f64, 1.0, 2.0];
    for src in ["m γ v", "m*gamma*v", "gamma m v"] {
        let e = parse_formula(src, &s).unwrap();
        assert!((e.eval::<f64>(&v) - 2.0 * 0.6 / 0.8).abs() < 1e-12, "{src}");
        let shown = e.to_string();
        assert!(shown.contains("gamma") && !shown.contains("sqrt"), "{shown}");
        assert_eq!(parse_formula(&shown, &s).unwrap(), e);
    }
    assert_eq!(parse_formula("γ^2", &s).unwrap().to_string(), "gamma^2");
    assert_eq!(parse_formula("mγv", &s).unwrap_err().suggestion.as_deref(), Some("m*γ*v"));
}

#[test]
fn a_name_glued_to_a_called_function_is_split_before_it() {
    assert_eq!(sugg("tsin(θ)", POLAR).as_deref(), Some("t*sin"));
    // A function's name is offered for a misspelling only where a call follows.
    assert_eq!(sugg("sinn(θ)", POLAR).as_deref(), Some("sin"));
    assert_ne!(sugg("rsin", POLAR).as_deref(), Some("asin"));
}
