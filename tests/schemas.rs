//! `schemas/submission.schema.json` and `schemas/report.schema.json` checked against what the
//! code really reads and writes, with a JSON Schema validator, so they cannot drift: the
//! schemas are valid 2020-12 schemas, every report the grader writes validates and declares
//! no field the schema does not name, and the schema and the grader agree on which
//! submissions are well formed.

mod common;

use lagrange::grade::report::{Format, render};
use lagrange::grade::{ClassReport, grade_bytes};
use serde_json::{Value, json};

fn schema(name: &str) -> Value {
    let path = format!("{}/schemas/{name}", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap()
}

fn errors(schema: &Value, instance: &Value) -> Vec<String> {
    let v = jsonschema::validator_for(schema).expect("a valid schema");
    v.iter_errors(instance).map(|e| format!("{} at {}", e, e.instance_path())).collect()
}

/// Object keys in `value` that `schema` does not declare (where it lists `properties`):
/// the schema may stay open for readers, but it must name everything the code writes.
fn undeclared(schema: &Value, value: &Value, path: &str, out: &mut Vec<String>) {
    match value {
        Value::Object(map) => {
            if let Some(props) = schema.get("properties").and_then(Value::as_object) {
                for (k, v) in map {
                    match props.get(k) {
                        Some(s) => undeclared(s, v, &format!("{path}/{k}"), out),
                        None => out.push(format!("{path}/{k}")),
                    }
                }
            }
        }
        Value::Array(items) => {
            if let Some(s) = schema.get("items") {
                for (i, v) in items.iter().enumerate() {
                    undeclared(s, v, &format!("{path}/{i}"), out);
                }
            }
        }
        _ => {}
    }
}

/// A class with right, wrong, unreadable and missing answers and broken files.
fn class(course: &lagrange::course::Course) -> ClassReport {
    let files: Vec<(&str, Vec<u8>)> = vec![
        ("ada.json", br#"{"student": "ada", "answers": {"2.10-eps-contract-all": "6", "2.10-eps-delta": "delta(j,l) delta(k,m) - delta(j,m) delta(k,l)", "8.4-double-pendulum-modes": "1, sqrt(2"}}"#.to_vec()),
        ("bob.json", br#"{"student": "bob", "answers": {"2.10-eps-contract-all": 5, "9.9-no-such": "1", "2.10-delta-trace": ["3"]}}"#.to_vec()),
        ("broken.json", b"{\"student\": ".to_vec()),
        ("nameless.json", br#"{"answers": {}}"#.to_vec()),
        ("latin1.json", b"{\"student\": \"Zo\xeb\", \"answers\": {}}".to_vec()),
    ];
    let students = files.iter().map(|(f, b)| grade_bytes(course, f, b)).collect();
    ClassReport { schema_version: 1, students }
}

/// A class graded on an assignment: unanswered exercises, an answer outside the assignment,
/// and a wrong answer that is another student's right one. Returns the JSON report.
fn assignment_class(course: &lagrange::course::Course) -> Value {
    let dir = tempfile::tempdir().unwrap();
    let ex = course.find("8.4-double-pendulum-unequal").unwrap();
    let ada = lagrange::course::variant::params_for(ex, &course.version, "ada@uni.edu");
    let Ok(lagrange::models::Value::Numbers(v)) = ex.reference(&ada, &[]) else { panic!("a reference") };
    let adas: Vec<String> = v.iter().map(|x| format!("{x:e}")).collect();
    let a = lagrange::course::Assignment::parse(
        &format!(
            r#"{{"assignment": "hw1", "course_version": "{}", "exercises": [{{"id": "8.4-double-pendulum-unequal", "points": 2}}, {{"id": "2.10-eps-contract-two"}}]}}"#,
            course.version
        ),
        course,
    )
    .unwrap();
    std::fs::write(
        dir.path().join("ada.json"),
        format!(r#"{{"student": "ada@uni.edu", "answers": {{"8.4-double-pendulum-unequal": "{}"}}}}"#, adas.join(", ")),
    )
    .unwrap();
    std::fs::write(
        dir.path().join("bob.json"),
        format!(
            r#"{{"student": "bob@uni.edu", "answers": {{"8.4-double-pendulum-unequal": "{}", "2.10-delta-trace": "3"}}}}"#,
            adas.join(", ")
        ),
    )
    .unwrap();
    let files = lagrange::grade::submission_files(dir.path()).unwrap();
    let opts = lagrange::grade::Options { assignment: Some(&a), ..Default::default() };
    let mut json = lagrange::grade::report::writer(Format::Json);
    let (text, _) = lagrange::grade::grade_to_string(course, &files, &opts, json.as_mut());
    let v: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["assignment"], "hw1");
    let bob = &v["students"][1];
    assert_eq!(bob["entries"][0]["status"], "incorrect", "{bob}");
    assert_eq!(bob["entries"][0]["matches_variant_of"], json!(["ada@uni.edu"]), "{bob}");
    v
}

#[test]
fn both_schemas_are_valid_json_schemas() {
    for name in ["submission.schema.json", "report.schema.json"] {
        let s = schema(name);
        jsonschema::meta::validate(&s).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(s["$schema"], "https://json-schema.org/draft/2020-12/schema", "{name}");
    }
}

#[test]
fn every_report_the_grader_writes_validates_and_names_only_declared_fields() {
    let s = schema("report.schema.json");
    for course in [common::fixture(), common::bundled()] {
        let report: Value = serde_json::from_str(&render(&class(&course), Format::Json)).unwrap();
        let with_assignment = assignment_class(&course);
        let mut text = String::new();
        for report in [&report, &with_assignment] {
            let errs = errors(&s, report);
            assert!(errs.is_empty(), "{errs:#?}");
            let mut extra = Vec::new();
            undeclared(&s, report, "", &mut extra);
            assert!(extra.is_empty(), "written but not in the schema: {extra:?}");
            text.push_str(&report.to_string());
        }
        // Every status the schema names shows up, so the enum is exercised.
        for status in ["correct", "incorrect", "invalid", "unanswered", "ungraded", "not_assigned"] {
            assert!(text.contains(&format!("\"status\":\"{status}\"")), "no {status} entry");
        }
    }
    // The schema is not a rubber stamp: a report with a wrong field type fails.
    let mut bad: Value = serde_json::from_str(&render(&class(&common::fixture()), Format::Json)).unwrap();
    bad["students"][0]["score"] = json!("five");
    assert!(!errors(&s, &bad).is_empty());
    bad["students"][0]["score"] = json!(5.0);
    bad["students"][0]["entries"][0]["status"] = json!("great");
    assert!(!errors(&s, &bad).is_empty());
}

#[test]
fn the_schema_and_the_grader_agree_on_well_formed_submissions() {
    let s = schema("submission.schema.json");
    let course = common::fixture();
    let cases: Vec<(Value, bool)> = vec![
        (json!({"student": "ada", "course_version": "1", "answers": {"2.10-eps-contract-all": "6"}}), true),
        (json!({"student": "ada", "answers": {"2.10-eps-contract-all": 6}}), true),
        (json!({"student": "ada", "answers": {}}), true),
        (json!({"answers": {"2.10-eps-contract-all": "6"}}), false),
        (json!({"student": "", "answers": {}}), false),
        (json!({"student": "ada", "answers": ["6"]}), false),
        (json!({"student": "ada", "answers": {"2.10-eps-contract-all": ["6"]}}), false),
        (json!({"student": "ada", "answers": {}, "grade": "A+"}), false),
        (json!({"student": 7, "answers": {}}), false),
        (json!({"student": "ada", "course_version": 1, "answers": {}}), false),
        (json!(["ada"]), false),
    ];
    for (doc, valid) in cases {
        let by_schema = errors(&s, &doc).is_empty();
        assert_eq!(by_schema, valid, "schema on {doc}");
        let r = grade_bytes(&course, "s.json", doc.to_string().as_bytes());
        let by_grader =
            r.problems.is_empty() && r.entries.iter().all(|e| e.status != lagrange::grade::Status::Ungraded);
        assert_eq!(by_grader, valid, "grader on {doc}: {:?}", r.problems);
    }
}
