//! The worst answers and submissions we know how to build (issue 7), each against a
//! baseline from the same run: an ordinary correct answer of the same kind, or parsing the
//! same bytes as JSON without grading. Goals: every answer up to 4 KiB judged in ≤ 1 ms
//! (formula) and ≤ 5 ms (index); a file of 200,000 unknown ids graded in under a second.

use criterion::{Criterion, criterion_group, criterion_main};
use lagrange::course::check;
use std::hint::black_box;

fn answers(c: &mut Criterion) {
    // ε answers must be expanded, not refused by 2.10-eps-delta's ban on ε.
    let course = lagrange::course::bundled_without_forbid().course;
    let power = course.find("9.2-legendre-power").unwrap();
    let pp = power.default_params();
    let mut g = c.benchmark_group("hostile formula (4 KiB)");
    g.bench_function("baseline: correct formula, warm", |b| {
        b.iter(|| check(power, &pp, black_box("2/3 abs(p)^(3/2)")));
    });
    let cases = [
        ("unknown identifier", "x".repeat(4096)),
        ("combining dots", "p".to_string() + &"\u{307}".repeat(2047)),
        ("2047 products", "p*".repeat(2047) + "p"),
        ("nesting at the limit", format!("{}p{}", "(".repeat(64), ")".repeat(64)).repeat(30)),
        ("deep powers", "p^".repeat(63) + "1"),
        ("long sum", "p + ".repeat(1000) + "p"),
        ("unexpected characters", "\u{1b}[2J".repeat(1000)),
    ];
    for (name, answer) in &cases {
        let answer = &answer[..answer.len().min(4096)];
        g.bench_function(*name, |b| b.iter(|| check(power, &pp, black_box(answer))));
    }
    g.finish();

    let eps = course.find("2.10-eps-delta").unwrap();
    let mut g = c.benchmark_group("hostile index (4 KiB)");
    g.bench_function("baseline: the identity, warm", |b| {
        b.iter(|| check(eps, &[], black_box("delta(j,l) delta(k,m) - delta(j,m) delta(k,l)")));
    });
    let sums: Vec<String> = "abcdef".chars().map(|x| format!("(δ_{x}1+δ_{x}2+δ_{x}3)")).collect();
    let cases = [
        ("nested powers of δ_11", format!("{}δ_11{}", "(".repeat(16), ")^4".repeat(16))),
        ("(1+1)^4 with six summed δ", "(1+1)^4 (1+1)^4 (1+1) δ_aa δ_bb δ_cc δ_dd δ_ee δ_ff δ_jk δ_lm".into()),
        ("over the term limit", sums.join(" ")),
        (
            "81 terms, summation at the budget",
            "(δ_j1+δ_j2+δ_j3)(δ_k1+δ_k2+δ_k3)(δ_l1+δ_l2+δ_l3)(δ_m1+δ_m2+δ_m3)".into(),
        ),
        ("nine summed indices in a chain", "ε_abc ε_ade ε_bdf ε_cgh ε_egi ε_fhi δ_jk δ_lm".into()),
        ("340-term sum", "δ_jk δ_lm + ".repeat(340) + "δ_jk δ_lm"),
        ("280 constant powers", format!("{}δ_jk δ_lm", "(δ_11+δ_22)^4 ".repeat(280))),
    ];
    for (name, answer) in &cases {
        let cut: String = answer
            .chars()
            .scan(0, |n, ch| {
                *n += ch.len_utf8();
                (*n <= 4096).then_some(ch)
            })
            .collect();
        g.bench_function(*name, |b| b.iter(|| check(eps, &[], black_box(&cut))));
    }
    // The evaluation itself near the summation budget: 3^9 assignments of 6 factors, no
    // free index (69% of EVAL_BUDGET), so the cost per factor evaluation can be read off.
    let chain = lagrange::expr::parse_index("ε_abc ε_ade ε_bdf ε_cgh ε_egi ε_fhi").unwrap();
    let form = lagrange::answer::index::IndexForm::new(&chain).unwrap();
    assert!(form.eval_work > lagrange::answer::index::EVAL_BUDGET / 2);
    g.bench_function("evaluate a chain of nine summed indices (69% of the budget)", |b| {
        b.iter(|| black_box(&form).eval(&[]));
    });
    g.finish();
}

fn submissions(c: &mut Criterion) {
    let course = lagrange::course::bundled().course;
    let ids: Vec<String> = (0..200_000).map(|i| format!("\"no-such-exercise-{i}\": \"1\"")).collect();
    let many = format!("{{\"student\": \"x\", \"answers\": {{{}}}}}", ids.join(","));
    let huge = format!("{{\"student\": \"x\", \"answers\": {{\"{}\": \"1\"}}}}", "9".repeat(1 << 20));
    let mut g = c.benchmark_group("hostile submission");
    g.sample_size(10);
    g.bench_function("baseline: parse 200k ids as JSON", |b| {
        b.iter(|| serde_json::from_str::<serde_json::Value>(black_box(&many)).map(|v| v.is_object()));
    });
    g.bench_function("grade 200k unknown ids", |b| {
        b.iter(|| lagrange::grade::grade_bytes(&course, "many.json", black_box(many.as_bytes())).entries.len());
    });
    g.bench_function("grade one 1 MiB unknown id", |b| {
        b.iter(|| lagrange::grade::grade_bytes(&course, "huge.json", black_box(huge.as_bytes())).entries.len());
    });
    g.finish();
}

criterion_group!(benches, answers, submissions);
criterion_main!(benches);
