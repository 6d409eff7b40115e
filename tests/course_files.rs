//! Exercise files: every problem is reported with file and exercise id, and a broken
//! exercise never takes the others down.

use lagrange::course::load::{load_dir, load_sources};

fn load(json: &str) -> lagrange::course::Loaded {
    load_sources(&[("exercises/test.json".to_string(), json.to_string())])
}

fn exercise(extra: &str) -> String {
    format!(
        r#"{{"chapter": "9", "title": "T", "exercises": [{{
            "id": "9.2-test", "title": "t", "prompt": "p at {{beta}}",
            "answer": {{"kind": "formula"}}, "model": "legendre.power",
            "params": [{{"name": "beta", "default": 3, "range": [1.5, 6]}}],
            "variables": [{{"name": "p", "range": [-2, 2]}}],
            "hints": ["h"], "solution": "s" {extra} }}]}}"#
    )
}

#[test]
fn a_good_file_loads() {
    let l = load(&exercise(""));
    assert!(l.problems.is_empty(), "{:?}", l.problems);
    assert_eq!(l.course.exercises().count(), 1);
}

#[test]
fn problems_name_file_and_exercise() {
    let cases = [
        (exercise("").replace("legendre.power", "legendre.nope"), "unknown model 'legendre.nope'"),
        (exercise("").replace("\"name\": \"p\"", "\"name\": \"q\""), "needs 'p'"),
        (exercise("").replace("\"default\": 3", "\"default\": 9"), "outside its range"),
        (exercise("").replace("[-2, 2]", "[2, -2]"), "bad range"),
        (exercise("").replace("{beta}", "{gamma}"), "no parameter gamma"),
        (exercise("").replace("9.2-test", "Bad Id"), "not of the form"),
        (exercise("").replace("9.2-test", "8.1-test"), "chapter number 9"),
        (exercise("").replace("[\"h\"]", "[]"), "at least one hint"),
        (exercise(", \"require_positive\": [\"p +\"]"), "require_positive"),
        (exercise(", \"require_positive\": [\"-1\"]"), "must be positive and never are: -1"),
        (exercise(", \"tolerance\": {\"rel\": -1, \"abs\": 0}"), "tolerance"),
        (
            exercise("").replace("\"kind\": \"formula\"", "\"kind\": \"list\", \"length\": 2"),
            "does not fit a list answer",
        ),
        (
            exercise("")
                .replace("\"range\": [1.5, 6]", "\"range\": [0.5, 6]")
                .replace("\"default\": 3", "\"default\": 0.8"),
            "β = 0.8",
        ),
    ];
    for (json, want) in cases {
        let l = load(&json);
        assert_eq!(l.course.exercises().count(), 0, "{want}");
        let p = l.problems.first().unwrap_or_else(|| panic!("no problem reported for {want}"));
        assert_eq!(p.file, "exercises/test.json");
        assert!(p.exercise.is_some() || want.contains("id"), "{p}");
        assert!(l.problems.iter().any(|p| p.message.contains(want)), "wanted '{want}' in {:?}", l.problems);
    }
}

#[test]
fn unknown_fields_bad_json_and_duplicates() {
    let l = load(&exercise(", \"hint\": \"typo\""));
    assert!(l.problems[0].message.contains("unknown field `hint`"), "{:?}", l.problems);
    let l = load("{ not json");
    assert!(l.problems[0].message.contains("line 1"), "{:?}", l.problems);
    let l = load_sources(&[
        ("a.json".into(), exercise("")),
        (
            "b.json".into(),
            exercise("").replace("\"chapter\": \"9\"", "\"chapter\": \"9.5\"").replace("9.2-test", "9.5-test"),
        ),
        (
            "c.json".into(),
            exercise("")
                .replace("\"chapter\": \"9\"", "\"chapter\": \"10\"")
                .replace("9.2-test", "10.1-test")
                .replace("10.1-test", "9.2-test"),
        ),
    ]);
    assert!(l.problems.iter().any(|p| p.file == "c.json" && p.message.contains("duplicate id")), "{:?}", l.problems);
    assert_eq!(l.course.exercises().count(), 2);
}

#[test]
fn a_broken_exercise_leaves_the_rest_loaded() {
    let two = exercise("").replace(
        "}]}",
        r#"}, {"id": "9.2-other", "title": "t", "prompt": "p", "answer": {"kind": "number"},
             "model": "no.such", "hints": ["h"], "solution": "s"}]}"#,
    );
    let l = load(&two);
    assert_eq!(l.course.exercises().count(), 1);
    assert_eq!(l.problems.len(), 1);
    assert_eq!(l.problems[0].exercise.as_deref(), Some("9.2-other"));
}

#[test]
fn folders_report_unreadable_files_and_the_bundle_is_clean() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("a.json"), exercise("")).unwrap();
    std::fs::write(dir.path().join("b.json"), b"\xff\xfe").unwrap();
    std::fs::write(dir.path().join("notes.txt"), "ignored").unwrap();
    let l = load_dir(dir.path()).unwrap();
    assert_eq!(l.course.exercises().count(), 1);
    assert!(l.problems.iter().any(|p| p.file.ends_with("b.json") && p.message.contains("UTF-8")));
    assert!(load_dir(&dir.path().join("missing")).is_err());
    let empty = tempfile::tempdir().unwrap();
    assert!(load_dir(empty.path()).unwrap().problems[0].message.contains("no chapter files"));
    // The shipped folder and the bundled copy agree and are clean.
    let shipped = load_dir(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/exercises"))).unwrap();
    assert!(shipped.problems.is_empty(), "{:?}", shipped.problems);
    assert_eq!(shipped.course.exercises().count(), lagrange::course::bundled().course.exercises().count());
}
