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
