//! Hostile answers (issue 7): inputs built to crash, stall or fool the checker. Each test
//! uses the inputs that broke it, and the budgets are asserted on work and memory counted
//! by the code (time is measured in benches/hostile.rs, never asserted here).
#![allow(unsafe_code, reason = "a counting global allocator measures the memory hostile answers take")]

mod common;
use lagrange::answer::Outcome;
use lagrange::answer::index::{EVAL_BUDGET, EXPANSION_BUDGET, IndexError, IndexForm};
use lagrange::course::Course;
use lagrange::course::check;
use lagrange::expr::parse_index;
use proptest::prelude::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Counts the bytes this thread has live and the peak since the last reset, so a test can
/// state how much memory one answer may take (other test threads do not disturb it).
struct Counting;

thread_local! {
    static LIVE: Cell<usize> = const { Cell::new(0) };
    static PEAK: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = LIVE.try_with(|l| {
            l.set(l.get() + layout.size());
            let _ = PEAK.try_with(|p| p.set(p.get().max(l.get())));
        });
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        let _ = LIVE.try_with(|l| l.set(l.get().saturating_sub(layout.size())));
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// The peak of extra memory `f` used on this thread, in bytes.
fn peak_bytes<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let base = LIVE.with(Cell::get);
    PEAK.with(|p| p.set(base));
    let out = f();
    (out, PEAK.with(Cell::get) - base)
}

/// What one answer may take at most, whatever it is (README, "Limits").
const ANSWER_MEMORY: usize = 4 << 20;

/// The bundled course with 2.10-eps-delta's ban on ε lifted, so that ε answers are
/// expanded and evaluated in full.
fn course() -> Course {
    let loaded = lagrange::course::bundled_without_forbid();
    assert!(loaded.problems.is_empty(), "{:?}", loaded.problems);
    assert!(loaded.course.find("2.10-eps-delta").is_some_and(|e| e.forbidden().is_empty()));
    loaded.course
}

fn verdict(course: &Course, id: &str, answer: &str, params: &[(&str, f64)]) -> lagrange::answer::Verdict {
    let ex = course.find(id).unwrap();
    let mut p = ex.default_params();
    for (name, v) in params {
        let i = ex.spec.params.iter().position(|s| s.name == *name).unwrap();
        p[i] = *v;
    }
    check(ex, &p, answer)
}

#[test]
fn nested_powers_of_a_fixed_delta_are_judged_in_bounded_memory() {
    let course = course();
    // 68 bytes that tried to allocate 1.6 GB and aborted the process.
    let answer = "((((((((((((((((δ_11)^4)^4)^4)^4)^4)^4)^4)^4)^4)^4)^4)^4)^4)^4)^4)^4";
    let ex = course.find("2.10-eps-delta").unwrap();
    ex.clear_cache();
    let (v, bytes) = peak_bytes(|| check(ex, &[], answer));
    assert_eq!(v.verdict, Outcome::Incorrect, "{}", v.feedback);
    assert!(v.feedback.contains("free indices"), "{}", v.feedback);
    assert!(bytes < ANSWER_MEMORY, "{bytes} bytes");
    // Letters instead of fixed indices: refused at the first product that repeats one.
    let v = verdict(&course, "2.10-eps-delta", &answer.replace("δ_11", "δ_jk"), &[]);
    assert_eq!(v.verdict, Outcome::Invalid);
    assert!(v.feedback.contains("appears 3 times"), "{}", v.feedback);
}

#[test]
fn constant_sums_and_summed_deltas_do_not_multiply_the_work() {
    // Took 0.29 s: (1+1) was two terms, so the product had 512 terms of 6 summed indices.
    let e = parse_index("(1+1)^4 (1+1)^4 (1+1) δ_aa δ_bb δ_cc δ_dd δ_ee δ_ff δ_jk δ_lm").unwrap();
    let f = IndexForm::new(&e).unwrap();
    assert!(f.eval_work <= 4 * 81, "work {}", f.eval_work);
    let v = verdict(&course(), "2.10-eps-delta", "(1+1)^4 (1+1)^4 (1+1) δ_aa δ_bb δ_cc δ_dd δ_ee δ_ff δ_jk δ_lm", &[]);
    assert_eq!(v.verdict, Outcome::Incorrect);
    // Each extra nesting level of ((δ_11)^4) used to cost 4× more.
    for depth in 1..=20 {
        let s = format!("(1+1)^4 (1+1) {}δ_11{} δ_jk δ_lm", "(".repeat(depth), ")^4".repeat(depth));
        let f = IndexForm::new(&parse_index(&s).unwrap()).unwrap();
        assert!(
            f.expansion_units < 200 && f.eval_work <= 4 * 81,
            "depth {depth}: {} / {}",
            f.expansion_units,
            f.eval_work
        );
    }
}

#[test]
fn expressions_over_the_budget_are_refused_with_a_message() {
    let course = course();
    let sums: Vec<String> = "abcdef".chars().map(|x| format!("(δ_{x}1+δ_{x}2+δ_{x}3)")).collect();
    let v = verdict(&course, "2.10-eps-delta", &sums.join(" "), &[]);
    assert_eq!(v.verdict, Outcome::Invalid);
    assert!(v.feedback.contains("expands to more than 512 terms; simplify it first"), "{}", v.feedback);
    let v = verdict(&course, "2.10-eps-delta", "ε_abc ε_ade ε_bdf ε_cgh ε_egi ε_fhi δ_jk δ_lm", &[]);
    assert_eq!(v.verdict, Outcome::Invalid);
    assert!(v.feedback.contains("simplify it first"), "{}", v.feedback);
}

#[test]
fn the_largest_answers_stay_within_memory() {
    let course = course();
    let cut = |s: String| {
        s.chars()
            .scan(0, |n, c| {
                *n += c.len_utf8();
                (*n <= 4096).then_some(c)
            })
            .collect::<String>()
    };
    let worst_index = [
        // 4 KiB of products of sums: refused at the term limit.
        "(δ_a1+δ_a2+δ_a3+δ_b1+δ_b2+δ_b3+δ_c1+δ_c2)^3 ".repeat(40),
        // 81 terms of four δ's times a contracted factor, evaluated at all 81 assignments.
        "(δ_j1+δ_j2+δ_j3)(δ_k1+δ_k2+δ_k3)(δ_l1+δ_l2+δ_l3)(δ_m1+δ_m2+δ_m3)(δ_ab δ_ab + ε_abc ε_abc)".to_string(),
        format!("{}δ_jk δ_lm", "(δ_11+δ_22)^4 ".repeat(280)),
        "δ_jk δ_lm + ".repeat(340) + "δ_jk δ_lm",
    ];
    for a in worst_index.map(cut) {
        let ex = course.find("2.10-eps-delta").unwrap();
        let (v, bytes) = peak_bytes(|| check(ex, &[], &a));
        let head: String = a.chars().take(24).collect();
        eprintln!("index answer {head:?}…: {:?}, peak {bytes} bytes", v.verdict);
        assert!(bytes < ANSWER_MEMORY, "{bytes} bytes for {head} ({:?})", v.verdict);
    }
    let worst_formula = [
        "x".repeat(4096),
        "θ".to_string() + &"\u{307}".repeat(2047),
        "sqrt(".repeat(60) + &"p".repeat(3000),
        "p*".repeat(2047) + "p",
    ];
    for a in &worst_formula {
        let ex = course.find("9.2-legendre-power").unwrap();
        let (v, bytes) = peak_bytes(|| check(ex, &ex.default_params(), a));
        eprintln!("formula answer {:?}…: {:?}, peak {bytes} bytes", a.chars().take(12).collect::<String>(), v.verdict);
        assert_ne!(v.verdict, Outcome::Correct);
        assert!(bytes < ANSWER_MEMORY, "{bytes} bytes");
    }
}

#[test]
fn long_unknown_names_get_no_suggestion_search() {
    let course = course();
    let v = verdict(&course, "9.2-legendre-power", &"x".repeat(4096), &[]);
    assert_eq!(v.verdict, Outcome::Invalid);
    assert!(v.error.as_ref().is_some_and(|e| e.suggestion.is_none()));
    let dots = "p".to_string() + &"\u{307}".repeat(2047);
    let v = verdict(&course, "9.2-legendre-power", &dots, &[]);
    assert_eq!(v.verdict, Outcome::Invalid);
    // Short typos still get their suggestion.
    let v = verdict(&course, "13.2-growth-rate", "omgea0", &[]);
    assert_eq!(v.error.and_then(|e| e.suggestion).as_deref(), Some("omega0"));
}

#[test]
fn overflowing_mode_shapes_are_never_graded_correct() {
    let course = course();
    let v = verdict(&course, "8.4-double-pendulum-modes", "(1.7e308, 0)", &[("m", 0.1), ("l", 0.1)]);
    assert_eq!(v.verdict, Outcome::Incorrect, "{}", v.feedback);
    // For every student's variant, not only some.
    let ex = course.find("8.4-double-pendulum-modes").unwrap();
    for i in 0..200 {
        let p = lagrange::course::variant::params_for(ex, "1", &format!("student-{i}"));
        for wrong in ["4, 1.7976931348623157e308", "1.7976931348623157e308, 4", "1e308, -1e308", "1e308, 1e308"] {
            let v = check(ex, &p, wrong);
            assert_eq!(v.verdict, Outcome::Incorrect, "{wrong} at {p:?}: {}", v.feedback);
        }
    }
}

#[test]
fn mode_shapes_are_judged_alike_at_every_scale() {
    let course = course();
    for k in -30..=30 {
        let s = format!("1e{}", 10 * k);
        let right = verdict(&course, "8.4-double-pendulum-modes", &format!("({s}, sqrt(2)*{s})"), &[]);
        assert_eq!(right.verdict, Outcome::Correct, "scale {s}: {}", right.feedback);
        let flipped = verdict(&course, "8.4-double-pendulum-modes", &format!("({s}, -sqrt(2)*{s})"), &[]);
        assert_eq!(flipped.verdict, Outcome::Incorrect, "scale {s}");
        assert!(flipped.feedback.contains("relative sign"), "scale {s}: {}", flipped.feedback);
        let other = verdict(&course, "8.4-double-pendulum-modes", &format!("({s}, 2*{s})"), &[]);
        assert_eq!(other.verdict, Outcome::Incorrect, "scale {s}");
    }
    let tiny = verdict(&course, "8.4-double-pendulum-modes", "(1e-170, sqrt(2)*1e-170)", &[]);
    assert_eq!(tiny.verdict, Outcome::Correct, "{}", tiny.feedback);
    let big = verdict(&course, "8.4-double-pendulum-modes", "(1e160, sqrt(2)*1e160)", &[]);
    assert_eq!(big.verdict, Outcome::Correct, "{}", big.feedback);
    let zero = verdict(&course, "8.4-double-pendulum-modes", "(0, 0)", &[]);
    assert!(zero.feedback.contains("zero vector"), "{}", zero.feedback);
}

#[test]
fn control_characters_in_an_answer_are_named_not_echoed() {
    let course = course();
    for id in ["9.2-legendre-power", "13.2-unstable-axis", "2.10-eps-delta"] {
        let v = verdict(&course, id, "\u{1b}]0;PWNED\u{7}\u{1b}[2J\u{9b}31m", &[]);
        assert_eq!(v.verdict, Outcome::Invalid);
        let text = lagrange::cli::verdict_text(&v);
        assert!(!text.chars().any(|c| c != '\n' && lagrange::text::is_unsafe(c)), "{id}: {text:?}");
        let json = serde_json::to_string(&v).unwrap();
        assert!(!json.contains('\u{1b}') || json.contains("\\u001b"));
    }
}

/// Index expressions from powers, sums, products and repeated indices, nested.
fn index_expr() -> impl Strategy<Value = String> {
    let atom = prop_oneof![
        "[a-dj-m1-3]{2}".prop_map(|ix| format!("δ_{ix}")),
        "[a-dj-m1-3]{3}".prop_map(|ix| format!("ε_{ix}")),
        (0u32..4).prop_map(|n| n.to_string()),
        Just("(1+1)".to_string()),
    ];
    atom.prop_recursive(6, 64, 4, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("({a} + {b})")),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("{a} {b}")),
            (inner.clone(), 1u32..5).prop_map(|(a, n)| format!("({a})^{n}")),
            inner.prop_map(|a| format!("-{a}")),
        ]
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1500, ..ProptestConfig::default() })]

    /// Whatever the expression, it is judged within the stated budgets and memory.
    #[test]
    fn random_index_expressions_are_judged_within_the_budget(s in index_expr()) {
        let Ok(e) = parse_index(&s) else { return Ok(()) };
        let (r, bytes) = peak_bytes(|| IndexForm::new(&e));
        prop_assert!(bytes < ANSWER_MEMORY, "{} bytes for {}", bytes, s);
        match r {
            Ok(f) => {
                prop_assert!(f.expansion_units <= EXPANSION_BUDGET);
                prop_assert!(f.eval_work <= EVAL_BUDGET);
                let values = vec![1usize; f.free.len()];
                prop_assert!(!f.eval(&values).is_nan() || s.contains('/'));
            }
            Err(IndexError::TooManyTerms | IndexError::TooMuchSumming | IndexError::TooManyRepeats(..)
                | IndexError::MixedFree(..) | IndexError::NotPolynomial(_)) => {}
        }
    }
}

thread_local! {
    static COURSE: Course = course();
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    /// The whole pipeline (parse, expand, sample, compare, explain) on random index answers.
    #[test]
    fn random_index_answers_are_checked_within_memory(s in index_expr()) {
        COURSE.with(|course| {
            let ex = course.find("2.10-eps-delta").unwrap();
            let (v, bytes) = peak_bytes(|| check(ex, &[], &s));
            assert!(bytes < ANSWER_MEMORY, "{bytes} bytes for {s} ({:?})", v.verdict);
        });
    }
}
