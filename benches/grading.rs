//! Grading a generated class from files on disk: 1,000 students, each answering the same 9
//! exercises (index, number, set, direction, formula answers; about 60 % right, 25 % wrong,
//! 15 % unreadable), graded as a 9-exercise assignment and, beside it, as today's
//! whole-course grading (no assignment: every answered exercise, out of the course). The
//! baseline in the same run reads and parses the same files as JSON, with no grading.
//! Reports are streamed to a sink, as `lagrange grade` streams them to a file.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use lagrange::course::variant::params_for;
use lagrange::grade::{Options, report};
use std::hint::black_box;

/// The assignment: nine exercises of five answer kinds.
const IDS: [&str; 9] = [
    "2.10-eps-delta",
    "2.10-eps-contract-two",
    "2.10-eps-contract-all",
    "2.10-delta-trace",
    "8.4-double-pendulum-frequencies",
    "8.4-double-pendulum-modes",
    "9.2-legendre-power",
    "9.2-legendre-exp",
    "13.2-growth-rate",
];

/// One answer for a student: right for their variant, a plausible wrong one, or a parse error.
fn answer(ex: &lagrange::course::Exercise, version: &str, student: &str, k: usize) -> String {
    let p = params_for(ex, version, student);
    let right = match ex.id() {
        "2.10-eps-delta" => "delta(j,l) delta(k,m) - delta(j,m) delta(k,l)".to_string(),
        "2.10-eps-contract-two" => "2 delta(k,m)".into(),
        "2.10-eps-contract-all" => "6".into(),
        "2.10-delta-trace" => "3".into(),
        "8.4-double-pendulum-frequencies" => "(g/l)(2-sqrt(2)), (g/l)(2+sqrt(2))".into(),
        "8.4-double-pendulum-modes" => "1, sqrt(2)".into(),
        "9.2-legendre-power" => format!("abs(p)^({a}) / {a}", a = p[0] / (p[0] - 1.0)),
        "9.2-legendre-exp" => "p ln(p) - p".into(),
        "13.2-growth-rate" => "omega0 sqrt((I3-I2)(I2-I1)/(I1 I3))".into(),
        other => panic!("no answer for {other}"),
    };
    match k % 20 {
        0..=11 => right,
        12..=16 => format!("2 ({right})"),
        _ => format!("{right} +* gl"),
    }
}

/// Writes `n` submissions answering [`IDS`]; returns the number of answers.
fn class(dir: &std::path::Path, course: &lagrange::course::Course, n: usize) -> usize {
    let mut answers = 0;
    for s in 0..n {
        let student = format!("student-{s:04}@uni.edu");
        let mut map = serde_json::Map::new();
        for (k, id) in IDS.iter().enumerate() {
            let ex = course.find(id).expect("a bundled exercise");
            map.insert((*id).to_string(), serde_json::Value::String(answer(ex, &course.version, &student, s + k)));
            answers += 1;
        }
        let doc = serde_json::json!({ "student": student, "answers": map });
        std::fs::write(dir.join(format!("s{s:04}.json")), serde_json::to_vec(&doc).unwrap()).unwrap();
    }
    answers
}

fn assignment(course: &lagrange::course::Course) -> lagrange::course::Assignment {
    let items: Vec<serde_json::Value> = IDS.iter().map(|id| serde_json::json!({ "id": id })).collect();
    let doc = serde_json::json!({ "assignment": "bench", "course_version": course.version, "exercises": items });
    lagrange::course::Assignment::parse(&doc.to_string(), course).expect("a valid assignment")
}

fn grade(course: &lagrange::course::Course, files: &[std::path::PathBuf], opts: &Options) -> usize {
    let mut writer = report::writer(report::Format::Json);
    let mut sink = std::io::sink();
    lagrange::grade::grade(course, black_box(files), opts, writer.as_mut(), &mut sink).unwrap().students.len()
}

fn grading(c: &mut Criterion) {
    let course = lagrange::course::bundled().course;
    let hw = assignment(&course);
    let dir = tempfile::tempdir().unwrap();
    let answers = class(dir.path(), &course, 1000);
    let files = lagrange::grade::submission_files(dir.path()).unwrap();
    // The right answers are right: the class scores what the generator intends.
    let opts = Options { assignment: Some(&hw), jobs: 1, ..Options::default() };
    let (report, _) = lagrange::grade::grade_files_with(&course, &files, &opts);
    let correct = report
        .students
        .iter()
        .flat_map(|s| &s.entries)
        .filter(|e| e.status == lagrange::grade::Status::Correct)
        .count();
    assert_eq!(correct, answers * 12 / 20, "60 % of the answers are right");

    let mut g = c.benchmark_group(format!("grade 1000 students × 9 exercises ({answers} answers)"));
    g.sample_size(10);
    g.throughput(Throughput::Elements(answers as u64));
    g.bench_function("baseline: read and parse the files", |b| {
        b.iter(|| {
            let docs: Vec<serde_json::Value> =
                files.iter().map(|f| serde_json::from_slice(&std::fs::read(f).unwrap()).unwrap()).collect();
            docs.len()
        });
    });
    let whole = Options { jobs: 1, ..Options::default() };
    g.bench_function("whole course (no assignment), 1 thread", |b| b.iter(|| grade(&course, &files, &whole)));
    for jobs in [1, 2] {
        let opts = Options { assignment: Some(&hw), jobs, ..Options::default() };
        g.bench_function(format!("assignment, {jobs} thread(s)"), |b| b.iter(|| grade(&course, &files, &opts)));
    }
    g.finish();
}

criterion_group!(benches, grading);
criterion_main!(benches);
