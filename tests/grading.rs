//! Grading: per-student variants, whole-class batches, every report format, bad input.

mod common;
use common::snapshot_settings;
use insta_cmd::{assert_cmd_snapshot, get_cargo_bin};
use lagrange::course::variant::{params_for, seed, try_params};
use lagrange::grade::report::{Format, render};
use lagrange::grade::{Status, grade_bytes, grade_files, submission_files};
use std::process::Command;

/// A small class with every kind of bad input, written into `dir/class`.
fn write_class(dir: &std::path::Path) {
    let class = dir.join("class");
    std::fs::create_dir_all(&class).unwrap();
    // The class is graded on the fixture course: ada answers her own variant of 9.2
    // correctly, β from her parameters under the fixture's course version.
    let course = common::fixture();
    let ex = course.find("9.2-legendre-power").unwrap();
    let beta = params_for(ex, &course.version, "ada")[0];
    let alpha = beta / (beta - 1.0);
    let files: Vec<(&str, Vec<u8>)> = vec![
        (
            "ada.json",
            format!(
                r#"{{"student": "ada", "answers": {{
                "2.10-eps-contract-all": "6",
                "2.10-eps-delta": "delta(j,l) delta(k,m) - delta(j,m) delta(k,l)",
                "9.2-legendre-power": "abs(p)^({alpha}) / {alpha}",
                "8.4-double-pendulum-frequencies": "(g/l)(2-sqrt(2)), 2 g/l",
                "8.5-ring-of-three": "0, 3k/m, 2k/m",
                "13.2-growth-rate": "omega0 sqrt((I3-I2)(I2-I1)/(I1 I3))"
            }}}}"#
            )
            .into_bytes(),
        ),
        (
            "bob.json",
            br#"{"student": "bob", "course_version": "1", "answers": {
            "2.10-eps-contract-all": 6,
            "2.10-delta-trace": "",
            "9.3-legendre-abs": "inf",
            "12.7-euler-omega": ["not", "a", "string"],
            "9.9-no-such-exercise": "1",
            "2.10-eps-contract-all": "7",
            "13.2-unstable-axis": "4"
        }}"#
            .to_vec(),
        ),
        (
            "carol.json",
            format!(r#"{{"student": "carol", "answers": {{"9.2-legendre-exp": "{}"}}}}"#, "p ".repeat(3000))
                .into_bytes(),
        ),
        ("broken.json", b"{ \"student\": \"dan\", ".to_vec()),
        ("nameless.json", br#"{"answers": {"2.10-eps-contract-all": "6"}}"#.to_vec()),
        ("latin1.json", b"{\"student\": \"\xe9ve\", \"answers\": {}}".to_vec()),
        ("array.json", b"[1, 2, 3]".to_vec()),
        // Numbers of another course version would not be this student's: not graded.
        (
            "old.json",
            br#"{"student": "old", "course_version": "0", "answers": {"2.10-eps-contract-all": "6"}}"#.to_vec(),
        ),
    ];
    for (name, bytes) in files {
        std::fs::write(class.join(name), bytes).unwrap();
    }
}

#[test]
fn every_report_format_on_a_class_with_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    write_class(dir.path());
    // The frozen fixture course: the reports list every exercise, and new bundled ones
    // should not rewrite these snapshots.
    let course = common::fixture();
    let files = submission_files(&dir.path().join("class")).unwrap();
    assert_eq!(files.len(), 8);
    let mut report = grade_files(&course, &files, 2);
    // Paths relative to the temporary folder keep the reports reproducible.
    let prefix = format!("{}/", dir.path().display());
    for s in &mut report.students {
        s.file = s.file.trim_start_matches(&prefix).to_string();
    }
    // The reports as the CLI streams them, paths made relative.
    snapshot_settings().bind(|| {
        for (format, name) in [
            (Format::Table, "grade_table"),
            (Format::Json, "grade_json"),
            (Format::Csv, "grade_csv"),
            (Format::Junit, "grade_junit"),
            (Format::Markdown, "grade_markdown"),
        ] {
            let opts = lagrange::grade::Options { jobs: 2, ..Default::default() };
            let mut writer = lagrange::grade::report::writer(format);
            let (text, _) = lagrange::grade::grade_to_string(&course, &files, &opts, writer.as_mut());
            insta::assert_snapshot!(name, text.replace(&prefix, ""));
        }
    });
    gradescope_results_follow_the_published_fields(&course, &report);
    let by = |f: &str| report.students.iter().find(|s| s.file.ends_with(f)).unwrap();
    let ada = by("ada.json");
    let status = |s: &lagrange::grade::StudentReport, id: &str| s.entries.iter().find(|e| e.id == id).map(|e| e.status);
    assert_eq!(
        status(ada, "9.2-legendre-power"),
        Some(Status::Correct),
        "graded against her own β = {}",
        params_for(course.find("9.2-legendre-power").unwrap(), "1", "ada")[0]
    );
    assert_eq!(status(ada, "2.10-eps-delta"), Some(Status::Correct));
    assert_eq!(status(ada, "13.2-growth-rate"), Some(Status::Correct));
    assert!(!ada.has_ungraded());
    let bob = by("bob.json");
    assert_eq!(
        status(bob, "2.10-eps-contract-all"),
        Some(Status::Correct),
        "a number answer is read; the duplicate is not graded"
    );
    assert!(
        bob.entries.iter().any(|e| e.id == "2.10-eps-contract-all"
            && e.status == Status::Ungraded
            && e.message.contains("duplicate"))
    );
    assert_eq!(status(bob, "2.10-delta-trace"), Some(Status::Invalid));
    assert_eq!(status(bob, "12.7-euler-omega"), Some(Status::Ungraded));
    assert_eq!(status(bob, "9.9-no-such-exercise"), Some(Status::Ungraded));
    assert_eq!(status(bob, "13.2-unstable-axis"), Some(Status::Invalid));
    assert!(bob.has_ungraded());
    let carol = by("carol.json");
    let huge = carol.entries.iter().find(|e| e.id == "9.2-legendre-exp").unwrap();
    assert_eq!(huge.status, Status::Invalid);
    assert!(huge.answer.as_ref().unwrap().chars().count() <= 201);
    assert!(by("old.json").problems[0].contains("course version \"0\""), "{:?}", by("old.json").problems);
    for f in ["broken.json", "nameless.json", "latin1.json", "array.json", "old.json"] {
        assert!(!by(f).problems.is_empty(), "{f}");
        assert_eq!(by(f).score, 0.0);
    }
    // Partial credit only where an exercise declares it.
    assert_eq!(ada.entries.iter().find(|e| e.id == "8.4-double-pendulum-frequencies").unwrap().score, 0.5);
    assert_eq!(ada.entries.iter().find(|e| e.id == "8.5-ring-of-three").unwrap().score, 2.0 / 3.0);
}

#[test]
fn reports_are_byte_identical_whatever_the_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    write_class(dir.path());
    // The frozen fixture course: the reports list every exercise, and new bundled ones
    // should not rewrite these snapshots.
    let course = common::fixture();
    let files = submission_files(&dir.path().join("class")).unwrap();
    let one = render(&grade_files(&course, &files, 1), Format::Json);
    for jobs in [2, 3, 8] {
        assert_eq!(render(&grade_files(&course, &files, jobs), Format::Json), one, "jobs = {jobs}");
    }
}

/// Pinned variants: these must never change, or old grades could not be reproduced.
#[test]
fn variants_are_pinned() {
    let course = common::bundled();
    let pinned: &[(&str, &str, &[f64])] = &[
        ("ada", "9.2-legendre-power", &[5.5]),
        ("ada", "13.2-unstable-axis", &PINNED_ADA_AXIS),
        ("bob", "9.1-legendre-quadratic", &PINNED_BOB_QUAD),
        ("s1234567", "8.4-double-pendulum-unequal", &PINNED_S_UNEQUAL),
        ("Zoë Ångström", "9.3-legendre-abs", &PINNED_ZOE_ABS),
    ];
    for (student, id, want) in pinned {
        let ex = course.find(id).unwrap();
        assert_eq!(params_for(ex, &course.version, student), want.to_vec(), "{student} {id}");
    }
    assert_eq!(format!("{:016x}", seed("2", "ada", "9.2-legendre-power")), "e6809a2d6c5b9fb2");
    // Course version 1 predates the normalization of identities: its seeds are as they were.
    assert_eq!(format!("{:016x}", seed("1", "ada", "9.2-legendre-power")), "971a9f8b9b95182d");
    assert_ne!(seed("1", "Ada", "x"), seed("1", "ada", "x"));
    // From version 2 an identity is trimmed, its spaces collapsed, its case folded.
    assert_eq!(seed("2", "  ada ", "x"), seed("2", "ada", "x"));
    assert_eq!(seed("2", " Ada@Uni.edu", "x"), seed("2", "ada@uni.edu", "x"));
    assert_eq!(seed("2", "Zoë  ÅNGSTRÖM", "x"), seed("2", "zoë ångström", "x"));
    assert_ne!(seed("2", "ada", "x"), seed("1", "ada", "x"));
}

const PINNED_ADA_AXIS: [f64; 3] = [0.71, 2.93, 3.01];
const PINNED_BOB_QUAD: [f64; 3] = [1.66, -1.73, 2.01];
const PINNED_S_UNEQUAL: [f64; 4] = [9.08, 8.82, 0.64, 9.85];
const PINNED_ZOE_ABS: [f64; 1] = [1.48];

#[test]
fn every_variant_is_usable_and_physical() {
    let course = common::bundled();
    for k in 0..200 {
        let student = format!("student-{k}");
        for ex in course.exercises() {
            let p = try_params(ex, &course.version, &student)
                .unwrap_or_else(|| panic!("{student} {}: no usable variant", ex.id()));
            for (spec, v) in ex.spec.params.iter().zip(&p) {
                assert!((spec.range[0]..=spec.range[1]).contains(v), "{} {}: {v} outside range", ex.id(), spec.name);
            }
            if let Ok(lagrange::models::Value::Numbers(v)) = ex.reference(&p, &sample_point(ex)) {
                assert!(v.iter().all(|x| !x.is_nan()), "{} {p:?}", ex.id());
            }
        }
        let axis = course.find("13.2-unstable-axis").unwrap();
        let i = params_for(axis, &course.version, &student);
        assert!(
            i[0] + i[1] > i[2] && i[1] + i[2] > i[0] && i[0] + i[2] > i[1],
            "moments {i:?} violate the triangle inequality"
        );
        let q = course.find("9.1-legendre-quadratic").unwrap();
        let m = params_for(q, &course.version, &student);
        assert!(m[0] * m[2] - m[1] * m[1] > 0.0, "M not positive definite: {m:?}");
    }
}

/// The middle of every variable's range (or index 1 for each free index).
fn sample_point(ex: &lagrange::course::Exercise) -> Vec<f64> {
    if ex.spec.variables.is_empty() {
        return vec![1.0; ex.point_names().len()];
    }
    ex.spec.variables.iter().map(|v| 0.5 * (v.range[0] + v.range[1])).collect()
}

#[test]
fn grade_cli_exit_codes_output_and_fail_under() {
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        let out = Command::new(get_cargo_bin("lagrange")).current_dir(dir.path()).args(args).output().unwrap();
        (
            out.status.code().unwrap(),
            String::from_utf8_lossy(&out.stdout).to_string(),
            String::from_utf8_lossy(&out.stderr).to_string(),
        )
    };
    std::fs::write(dir.path().join("good.json"), r#"{"student": "eve", "answers": {"2.10-eps-contract-all": "6"}}"#)
        .unwrap();
    let (code, out, _) = run(&["grade", "good.json"]);
    assert_eq!(code, 0, "{out}");
    let (code, _, err) = run(&["grade", "good.json", "--fail-under", "50"]);
    assert_eq!(code, 1);
    assert!(err.contains("below 50%: eve"), "{err}");
    let (code, out, _) = run(&["grade", "good.json", "--format", "junit", "--output", "r.xml"]);
    assert_eq!((code, out.as_str()), (0, ""));
    assert!(std::fs::read_to_string(dir.path().join("r.xml")).unwrap().contains("<testsuite name=\"eve\""));
    assert_eq!(run(&["grade", "missing.json"]).0, 2);
    assert_eq!(run(&["grade", "good.json", "--format", "yaml"]).0, 2);
    std::fs::create_dir(dir.path().join("empty")).unwrap();
    assert_eq!(run(&["grade", "empty"]).0, 2);
    std::fs::write(dir.path().join("bad.json"), "nope").unwrap();
    assert_eq!(run(&["grade", "bad.json"]).0, 1);
}

#[test]
fn variant_command_and_student_tui() {
    let dir = tempfile::tempdir().unwrap();
    snapshot_settings().bind(|| {
        let mut c = Command::new(get_cargo_bin("lagrange"));
        c.current_dir(dir.path()).env("LAGRANGE_PROGRESS", "progress.json").args([
            "variant",
            "9.2-legendre-power",
            "--student",
            "ada",
        ]);
        assert_cmd_snapshot!("cli_variant", c);
    });
    let path = dir.path().join("p.json");
    let (mut app, _) = lagrange::tui::build_app_for(lagrange::course::bundled(), Some(&path), Some("ada".into()));
    app.viewport = (80, 24);
    common::open(&mut app, "9.2-legendre-power");
    assert!(common::screen_text(&app).contains("β = 5.5"));
    lagrange::progress::save(&path, &app.progress).unwrap();
    // Remembered: the next start without --student shows the same variant.
    let mut again = lagrange::tui::build_app(lagrange::course::bundled(), Some(&path));
    again.viewport = (80, 24);
    common::open(&mut again, "9.2-legendre-power");
    assert!(common::screen_text(&again).contains("β = 5.5"));
    let _ = grade_bytes;
}

/// Gradescope's results.json for one submission: the field names of its autograder
/// specification, one test per exercise, scores that add up.
fn gradescope_results_follow_the_published_fields(
    course: &lagrange::course::Course,
    class: &lagrange::grade::ClassReport,
) {
    let ada = class.students.iter().find(|s| s.file.ends_with("ada.json")).unwrap();
    let one = lagrange::grade::ClassReport { schema_version: class.schema_version, students: vec![ada.clone()] };
    let text = render(&one, Format::Gradescope);
    snapshot_settings().bind(|| insta::assert_snapshot!("grade_gradescope", text));
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let allowed_top = ["score", "output", "visibility", "stdout_visibility", "extra_data", "tests"];
    for k in v.as_object().unwrap().keys() {
        assert!(allowed_top.contains(&k.as_str()), "unexpected top-level field {k}");
    }
    let tests = v["tests"].as_array().unwrap();
    assert_eq!(tests.len(), ada.entries.len());
    let mut sum = 0.0;
    for t in tests {
        for k in t.as_object().unwrap().keys() {
            assert!(
                ["name", "number", "score", "max_score", "status", "output", "visibility"].contains(&k.as_str()),
                "unexpected test field {k}"
            );
        }
        assert!(["passed", "failed"].contains(&t["status"].as_str().unwrap()));
        assert!(course.find(t["name"].as_str().unwrap()).is_some() || t["status"] == "failed");
        sum += t["score"].as_f64().unwrap();
    }
    assert!((sum - v["score"].as_f64().unwrap()).abs() < 1e-9, "the tests add up to the score");
    assert_eq!(v["extra_data"]["max_score"].as_f64().unwrap(), ada.max_score);
}
