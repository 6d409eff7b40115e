//! Grading a generated class of 1,000 students × every exercise (formula, set, index,
//! number, choice answers; about 60% right, 25% wrong, 15% unreadable), from files on disk,
//! on 1 and 2 threads. Baseline: reading and parsing the same files as JSON, no grading.

use criterion::{Criterion, criterion_group, criterion_main};
use lagrange::course::variant::params_for;
use std::hint::black_box;

/// One answer for a student: right for the variant where the exercise has a closed form
/// here, otherwise a plausible wrong one or a parse error.
fn answer(ex: &lagrange::course::Exercise, version: &str, student: &str, k: usize) -> String {
    let p = params_for(ex, version, student);
    let right = match ex.id() {
        "2.10-eps-delta" => "delta(j,l) delta(k,m) - delta(j,m) delta(k,l)".to_string(),
        "2.10-eps-contract-two" => "2 delta(k,m)".into(),
        "2.10-eps-contract-all" => "6".into(),
        "2.10-delta-trace" => "3".into(),
        "8.4-double-pendulum-frequencies" => "(g/l)(2-sqrt(2)), (g/l)(2+sqrt(2))".into(),
        "8.4-double-pendulum-modes" => "1, sqrt(2)".into(),
        "8.5-ring-of-three" => "0, 3k/m, 3k/m".into(),
        "9.2-legendre-power" => format!("abs(p)^({a}) / {a}", a = p[0] / (p[0] - 1.0)),
        "9.2-legendre-exp" => "p ln(p) - p".into(),
        "8.2-bead-on-hoop" => "Omega^2 - g^2/(R^2 Omega^2)".into(),
        "9.1-legendre-quadratic" => {
            format!("({c} p1^2 - 2 ({b}) p1 p2 + {a} p2^2) / (2 ({a}*{c} - ({b})^2))", a = p[0], b = p[1], c = p[2])
        }
        "9.3-legendre-abs" => "inf".into(),
        "9.3-legendre-abs-inside" => "0".into(),
        "12.7-euler-omega" => "dtheta cos(psi) + dphi sin(theta) sin(psi), -dtheta sin(psi) + dphi sin(theta) cos(psi), dpsi + dphi cos(theta)".into(),
        "13.2-growth-rate" => "omega0 sqrt((I3-I2)(I2-I1)/(I1 I3))".into(),
        "13.2-stable-wobble" => "omega0 sqrt((I3-I1)(I3-I2)/(I1 I2))".into(),
        _ => "1".into(),
    };
    match k % 20 {
        0..=11 => right,
        12..=16 => format!("2 ({right})").replace("2 (inf)", "0"),
        _ => format!("{right} +* gl"),
    }
}

/// Writes `n` submissions; `correct_formulas` keeps only the formula exercises, each
/// answered right (the realistic best case the throughput goal is stated for).
fn class(dir: &std::path::Path, n: usize, correct_formulas: bool) -> usize {
    let course = lagrange::course::bundled().course;
    let mut answers = 0;
    for s in 0..n {
        let student = format!("student-{s:04}");
        let mut map = serde_json::Map::new();
        for (k, ex) in course.exercises().enumerate() {
            if correct_formulas && ex.kind().name() != "formula" {
                continue;
            }
            let k = if correct_formulas { 0 } else { s + k };
            map.insert(ex.id().to_string(), serde_json::Value::String(answer(ex, &course.version, &student, k)));
            answers += 1;
        }
        let doc = serde_json::json!({ "student": student, "answers": map });
        std::fs::write(dir.join(format!("{student}.json")), serde_json::to_vec(&doc).unwrap()).unwrap();
    }
    answers
}

fn grading(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let answers = class(dir.path(), 1000, false);
    let course = lagrange::course::bundled().course;
    let files = lagrange::grade::submission_files(dir.path()).unwrap();
    let mut g = c.benchmark_group(format!("grade 1000 students ({answers} answers)"));
    g.sample_size(10);
    g.bench_function("baseline: read and parse the files", |b| {
        b.iter(|| {
            let docs: Vec<serde_json::Value> =
                files.iter().map(|f| serde_json::from_slice(&std::fs::read(f).unwrap()).unwrap()).collect();
            docs.len()
        });
    });
    for jobs in [1, 2] {
        g.bench_function(format!("grade, {jobs} thread(s)"), |b| {
            b.iter(|| lagrange::grade::grade_files(&course, black_box(&files), jobs));
        });
    }
    g.bench_function("grade + JSON report, 2 threads", |b| {
        b.iter(|| {
            let r = lagrange::grade::grade_files(&course, &files, 2);
            lagrange::grade::report::render(&r, lagrange::grade::report::Format::Json).len()
        });
    });
    g.finish();

    let dir = tempfile::tempdir().unwrap();
    let answers = class(dir.path(), 1000, true);
    let files = lagrange::grade::submission_files(dir.path()).unwrap();
    let report = lagrange::grade::grade_files(&course, &files, 1);
    let wrong: Vec<String> = report
        .students
        .iter()
        .flat_map(|s| s.entries.iter().filter(|e| e.answer.is_some() && e.score < e.max_score))
        .map(|e| format!("{} {:?}: {}", e.id, e.answer, e.message))
        .collect();
    assert!(
        wrong.is_empty(),
        "the correct-formula class must score full marks: {} wrong, e.g. {:?}",
        wrong.len(),
        wrong.first()
    );
    let mut g = c.benchmark_group(format!("grade 1000 students, correct formulas ({answers} answers)"));
    g.sample_size(10);
    g.bench_function("grade, 1 thread", |b| b.iter(|| lagrange::grade::grade_files(&course, black_box(&files), 1)));
    g.finish();
}

criterion_group!(benches, grading);
criterion_main!(benches);
