//! Reading one submission file with every problem kept: the file as a whole (not UTF-8, not
//! JSON, a key given twice, no student) or one of its fields.
//!
//! `{"student": "ada@uni.edu", "course_version": "2", "assignment": "hw1",
//!   "submitted_at": "2027-01-30T18:00:00Z", "answers": {"<exercise id>": "<answer>", ...}}`
//! (schema: `schemas/submission.schema.json`; `lagrange submit` writes them).

use crate::clock::Timestamp;
use std::path::Path;

/// Longest text (answer, name, unknown id) echoed back in reports.
pub const ECHO_CHARS: usize = 200;

/// What a submission file holds, as far as it could be read.
#[derive(Debug, Clone, Default)]
pub struct Submission {
    /// The `student` field, trimmed (None when missing or unusable).
    pub student: Option<String>,
    pub course_version: Option<String>,
    /// The `assignment` field, if given.
    pub assignment: Option<String>,
    pub submitted_at: Option<Timestamp>,
    /// Answers in file order, duplicates kept so they can be reported (None: no usable
    /// answers object).
    pub answers: Option<Vec<(String, serde_json::Value)>>,
    /// Problems with the file as a whole: when there are any, nothing is graded.
    pub problems: Vec<String>,
}

/// `s` cut to [`ECHO_CHARS`] characters (with an ellipsis when cut).
pub fn cut(s: &str) -> String {
    if s.chars().count() <= ECHO_CHARS { s.to_string() } else { s.chars().take(ECHO_CHARS).collect::<String>() + "…" }
}

pub fn kind_of(v: &serde_json::Value) -> &'static str {
    match v {
        serde_json::Value::Null => "null",
        serde_json::Value::Bool(_) => "a boolean",
        serde_json::Value::Number(_) => "a number",
        serde_json::Value::String(_) => "a string",
        serde_json::Value::Array(_) => "an array",
        serde_json::Value::Object(_) => "an object",
    }
}

/// Answers in file order, or, when "answers" is not an object, the kind of value it was.
enum Answers {
    Map(Vec<(String, serde_json::Value)>),
    Not(&'static str),
}

impl<'de> serde::Deserialize<'de> for Answers {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Answers;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an object of answers keyed by exercise id")
            }
            fn visit_map<M: serde::de::MapAccess<'de>>(self, mut m: M) -> Result<Answers, M::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = m.next_entry::<String, serde_json::Value>()? {
                    out.push((k, v));
                }
                Ok(Answers::Map(out))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut a: A) -> Result<Answers, A::Error> {
                while a.next_element::<serde::de::IgnoredAny>()?.is_some() {}
                Ok(Answers::Not("an array"))
            }
            fn visit_str<E>(self, _: &str) -> Result<Answers, E> {
                Ok(Answers::Not("a string"))
            }
            fn visit_bool<E>(self, _: bool) -> Result<Answers, E> {
                Ok(Answers::Not("a boolean"))
            }
            fn visit_i64<E>(self, _: i64) -> Result<Answers, E> {
                Ok(Answers::Not("a number"))
            }
            fn visit_u64<E>(self, _: u64) -> Result<Answers, E> {
                Ok(Answers::Not("a number"))
            }
            fn visit_f64<E>(self, _: f64) -> Result<Answers, E> {
                Ok(Answers::Not("a number"))
            }
            fn visit_unit<E>(self) -> Result<Answers, E> {
                Ok(Answers::Not("null"))
            }
        }
        d.deserialize_any(V)
    }
}

/// The top level of a submission, fields in file order.
struct Top(Vec<(String, Field)>);

enum Field {
    Answers(Answers),
    Value(serde_json::Value),
}

impl<'de> serde::Deserialize<'de> for Top {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Top;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an object with \"student\" and \"answers\"")
            }
            fn visit_map<M: serde::de::MapAccess<'de>>(self, mut m: M) -> Result<Top, M::Error> {
                let mut out = Vec::new();
                while let Some(k) = m.next_key::<String>()? {
                    let v =
                        if k == "answers" { Field::Answers(m.next_value()?) } else { Field::Value(m.next_value()?) };
                    out.push((k, v));
                }
                Ok(Top(out))
            }
        }
        d.deserialize_map(V)
    }
}

/// The fields a submission may have.
const FIELDS: [&str; 6] = ["student", "course_version", "assignment", "submitted_at", "answers", "$schema"];

/// Reads a submission from its bytes; `needs_student` is false where the identity comes
/// from elsewhere (Gradescope's metadata), so a missing `student` is no problem.
pub fn parse(bytes: &[u8], needs_student: bool) -> Submission {
    let mut r = Submission::default();
    let text = match std::str::from_utf8(bytes) {
        // Editors on some systems start UTF-8 files with a byte-order mark: not an error.
        Ok(t) => t.strip_prefix('\u{FEFF}').unwrap_or(t),
        Err(e) => {
            r.problems.push(format!("not UTF-8 text (invalid byte at offset {})", e.valid_up_to()));
            return r;
        }
    };
    let Ok(top) = serde_json::from_str::<Top>(text) else {
        // Say what the document is, if it is JSON at all.
        let what = match serde_json::from_str::<serde_json::Value>(text) {
            Ok(v) => {
                format!("the submission is {}; it must be an object with \"student\" and \"answers\"", kind_of(&v))
            }
            Err(e) => format!("not valid JSON: {e}"),
        };
        r.problems.push(what);
        return r;
    };
    // A key given twice is ambiguous (which student? which answers?): say so and grade
    // nothing rather than silently keep one of them.
    let mut duplicated = false;
    for key in FIELDS {
        let n = top.0.iter().filter(|(k, _)| k == key).count();
        if n > 1 {
            duplicated = true;
            let values: Vec<String> = top
                .0
                .iter()
                .filter(|(k, _)| k == key)
                .filter_map(|(_, f)| match f {
                    Field::Value(serde_json::Value::String(s)) => Some(format!("\"{}\"", cut(s))),
                    _ => None,
                })
                .collect();
            let shown = if values.is_empty() { String::new() } else { format!(" ({})", values.join(", ")) };
            r.problems.push(format!(
                "\"{key}\" is given {n} times{shown}; a submission has it once, so nothing in this file was graded"
            ));
        }
    }
    let mut seen_student = false;
    for (key, field) in top.0 {
        let text_field = |what: &str, v: serde_json::Value, problems: &mut Vec<String>| match v {
            serde_json::Value::String(s) => Some(s),
            other => {
                problems.push(format!("\"{what}\" must be a string, not {}", kind_of(&other)));
                None
            }
        };
        match (key.as_str(), field) {
            ("student", Field::Value(serde_json::Value::String(s))) if !s.trim().is_empty() => {
                r.student = Some(s.trim().to_string());
                seen_student = true;
            }
            ("student", Field::Value(v)) => {
                seen_student = true;
                if needs_student {
                    r.problems.push(format!(
                        "\"student\" must be a non-empty string, not {}",
                        if v.is_string() { "an empty one" } else { kind_of(&v) }
                    ));
                }
            }
            ("course_version", Field::Value(v)) => r.course_version = text_field("course_version", v, &mut r.problems),
            ("assignment", Field::Value(v)) => r.assignment = text_field("assignment", v, &mut r.problems),
            ("submitted_at", Field::Value(v)) => {
                if let Some(s) = text_field("submitted_at", v, &mut r.problems) {
                    match Timestamp::parse(&s) {
                        Ok(t) => r.submitted_at = Some(t),
                        Err(e) => r.problems.push(format!("\"submitted_at\": {e}")),
                    }
                }
            }
            ("$schema", _) => {}
            ("answers", Field::Answers(Answers::Map(m))) => r.answers = Some(m),
            ("answers", Field::Answers(Answers::Not(kind))) => {
                r.problems.push(format!("\"answers\" must be an object keyed by exercise id, not {kind}"));
            }
            (other, _) => r.problems.push(format!(
                "unknown field \"{}\" (expected student, course_version, assignment, submitted_at, answers)",
                cut(other)
            )),
        }
    }
    if !seen_student && needs_student {
        r.problems.push("missing \"student\"".into());
    }
    if r.answers.is_none() && !r.problems.iter().any(|p| p.contains("\"answers\"")) {
        r.problems.push("missing \"answers\" (an object keyed by exercise id)".into());
    }
    if duplicated {
        r.student = None;
        r.answers = None;
    }
    r
}

/// A submission of `assignment` from study progress: the last answer given to each of its
/// exercises (what `lagrange submit` and the TUI's w key write), and the exercises with no
/// answer yet.
pub fn from_progress(
    assignment: &crate::course::Assignment,
    student: &str,
    progress: &crate::progress::Progress,
) -> (serde_json::Value, Vec<String>) {
    let mut answers = serde_json::Map::new();
    let mut missing = Vec::new();
    for item in &assignment.items {
        match progress.get(&item.id).and_then(|p| p.attempts.last()) {
            Some(last) => {
                answers.insert(item.id.clone(), serde_json::Value::String(last.answer.clone()));
            }
            None => missing.push(item.id.clone()),
        }
    }
    let doc = serde_json::json!({
        "assignment": assignment.id,
        "student": student.trim(),
        "course_version": assignment.course_version,
        "submitted_at": Timestamp::now().to_string(),
        "answers": answers,
    });
    (doc, missing)
}

/// Why `target` must not be written over by a submission, if it must not: it is the
/// assignment, or an existing file that is not a submission (a resubmission may replace an
/// older one).
pub fn refuses_target(target: &Path, assignment: Option<&Path>) -> Option<String> {
    let same = |a: &Path, b: &Path| matches!((a.canonicalize(), b.canonicalize()), (Ok(x), Ok(y)) if x == y);
    if assignment.is_some_and(|a| same(target, a)) {
        return Some("it is the assignment file".into());
    }
    if std::fs::symlink_metadata(target).is_err() {
        return None;
    }
    let is_submission = crate::files::read_regular(target, super::MAX_SUBMISSION_BYTES)
        .ok()
        .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok())
        .is_some_and(|doc| doc.get("answers").is_some());
    (!is_submission).then(|| "it exists and is not a submission (choose another --out)".into())
}

/// Writes a submission file (atomically: a half-written file is never left to upload).
pub fn write(path: &std::path::Path, doc: &serde_json::Value) -> Result<(), String> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
    let fail = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", path.display());
    let mut tmp = tempfile::NamedTempFile::new_in(dir).map_err(|e| fail(&e))?;
    std::io::Write::write_all(&mut tmp, (crate::json::to_string(doc) + "\n").as_bytes()).map_err(|e| fail(&e))?;
    crate::files::publish(tmp, path).map_err(|e| fail(&e))
}
