//! Grading submissions: one file or a whole class, each answer against that student's
//! variant, never stopping at a bad file or entry.
//!
//! A submission is a JSON object `{"student": "...", "course_version": "1", "answers":
//! {"<exercise id>": "<answer>", ...}}` (schema: `schemas/submission.schema.json`). Problems
//! with the file as a whole (not UTF-8, not JSON, no student, no answers object) are
//! reported for the file; problems with one entry (unknown id, duplicate key, an answer that
//! is not a string) for that entry; everything else is graded.

pub mod report;

use crate::answer::Outcome;
use crate::course::Course;
use crate::course::check_summary;
use crate::course::variant;
use serde::Serialize;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Report format version; bumped only with incompatible changes.
pub const REPORT_SCHEMA_VERSION: u32 = 1;
/// Longest answer (or unknown id) echoed back in reports.
const ECHO_CHARS: usize = 200;
/// Most bytes read from one submission file; a larger file is reported, not read.
pub const MAX_SUBMISSION_BYTES: u64 = 1 << 20;
/// Unknown ids per file that get "did you mean" suggestions; the rest are only reported,
/// so a file of 200,000 made-up keys costs no more than one of 50.
const MAX_SUGGESTIONS: usize = 50;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    Correct,
    Incorrect,
    /// Unreadable answer: graded 0.
    Invalid,
    /// The exercise was not answered: graded 0.
    Unanswered,
    /// The entry could not be graded (unknown id, duplicate key, not a string).
    Ungraded,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Entry {
    pub id: String,
    pub status: Status,
    pub score: f64,
    pub max_score: f64,
    pub message: String,
    /// The answer as submitted (cut at 200 characters).
    pub answer: Option<String>,
    /// The answer as the checker read it.
    pub parsed: Option<String>,
    /// The variant's seed and parameter values.
    pub seed: Option<String>,
    pub params: crate::answer::Named,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudentReport {
    pub file: String,
    pub student: Option<String>,
    pub course_version: String,
    /// Problems with the file as a whole.
    pub problems: Vec<String>,
    pub entries: Vec<Entry>,
    pub score: f64,
    pub max_score: f64,
    pub percent: f64,
}

impl StudentReport {
    /// Whether anything in this file could not be graded.
    pub fn has_ungraded(&self) -> bool {
        !self.problems.is_empty() || self.entries.iter().any(|e| e.status == Status::Ungraded)
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClassReport {
    pub schema_version: u32,
    pub students: Vec<StudentReport>,
}

/// Answers in file order, duplicates kept so they can be reported; or, when "answers" is
/// not an object, the kind of value it was.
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

fn cut(s: &str) -> String {
    if s.chars().count() <= ECHO_CHARS { s.to_string() } else { s.chars().take(ECHO_CHARS).collect::<String>() + "…" }
}

fn kind_of(v: &serde_json::Value) -> &'static str {
    match v {
        serde_json::Value::Null => "null",
        serde_json::Value::Bool(_) => "a boolean",
        serde_json::Value::Number(_) => "a number",
        serde_json::Value::String(_) => "a string",
        serde_json::Value::Array(_) => "an array",
        serde_json::Value::Object(_) => "an object",
    }
}

/// Grades one submission from its bytes.
pub fn grade_bytes(course: &Course, file: &str, bytes: &[u8]) -> StudentReport {
    let mut r = StudentReport {
        file: file.to_string(),
        student: None,
        course_version: course.version.clone(),
        problems: Vec::new(),
        entries: Vec::new(),
        score: 0.0,
        max_score: 0.0,
        percent: 0.0,
    };
    let text = match std::str::from_utf8(bytes) {
        // Editors on some systems start UTF-8 files with a byte-order mark: not an error.
        Ok(t) => t.strip_prefix('\u{FEFF}').unwrap_or(t),
        Err(e) => {
            r.problems.push(format!("not UTF-8 text (invalid byte at offset {})", e.valid_up_to()));
            return finish(course, r, None);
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
        return finish(course, r, None);
    };
    // A key given twice is ambiguous (which student? which answers?): say so and grade
    // nothing rather than silently keep one of them.
    let mut duplicated = Vec::new();
    for key in ["student", "course_version", "answers"] {
        let n = top.0.iter().filter(|(k, _)| k == key).count();
        if n > 1 {
            duplicated.push(key);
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
    let mut answers = None;
    let mut seen_student = false;
    for (key, field) in top.0 {
        match (key.as_str(), field) {
            ("student", Field::Value(serde_json::Value::String(s))) if !s.trim().is_empty() => {
                r.student = Some(s.trim().to_string());
                seen_student = true;
            }
            ("student", Field::Value(v)) => {
                seen_student = true;
                r.problems.push(format!(
                    "\"student\" must be a non-empty string, not {}",
                    if v.is_string() { "an empty one" } else { kind_of(&v) }
                ));
            }
            ("course_version", Field::Value(serde_json::Value::String(v))) => r.course_version = v,
            ("course_version", Field::Value(v)) => {
                r.problems.push(format!("\"course_version\" must be a string, not {}", kind_of(&v)));
            }
            ("answers", Field::Answers(Answers::Map(m))) => answers = Some(m),
            ("answers", Field::Answers(Answers::Not(kind))) => {
                r.problems.push(format!("\"answers\" must be an object keyed by exercise id, not {kind}"));
            }
            (other, _) => {
                r.problems.push(format!("unknown field \"{other}\" (expected student, course_version, answers)"));
            }
        }
    }
    if !seen_student {
        r.problems.push("missing \"student\"".into());
    }
    if answers.is_none() && !r.problems.iter().any(|p| p.contains("\"answers\"")) {
        r.problems.push("missing \"answers\" (an object keyed by exercise id)".into());
    }
    if !duplicated.is_empty() {
        r.student = None;
    }
    // Without a student there is no variant to grade against.
    let answers = if r.student.is_some() { answers } else { None };
    finish(course, r, answers)
}

fn ungraded(id: &str, message: String) -> Entry {
    Entry {
        id: id.to_string(),
        status: Status::Ungraded,
        score: 0.0,
        max_score: 0.0,
        message,
        answer: None,
        parsed: None,
        seed: None,
        params: Default::default(),
    }
}

/// Grades the answers (if any) and fills in unanswered exercises and totals.
fn finish(course: &Course, mut r: StudentReport, answers: Option<Vec<(String, serde_json::Value)>>) -> StudentReport {
    let student = r.student.clone().unwrap_or_default();
    let answers = answers.unwrap_or_default();
    // The first answer for each id; later ones are reported. Linear in the number of keys.
    let mut first: HashMap<&str, &serde_json::Value> = HashMap::with_capacity(answers.len());
    let mut extra = Vec::new();
    for (id, value) in &answers {
        if first.contains_key(id.as_str()) {
            extra.push(ungraded(
                &cut(id),
                "duplicate key: this exercise is answered more than once; only the first is graded".into(),
            ));
            continue;
        }
        first.insert(id, value);
        if course.find(id).is_none() {
            let similar = if extra.len() < MAX_SUGGESTIONS { course.similar_ids(id) } else { Vec::new() };
            let hint =
                if similar.is_empty() { String::new() } else { format!(" (did you mean {}?)", similar.join(", ")) };
            extra.push(ungraded(&cut(id), format!("no exercise with this id{hint}")));
        }
    }
    for ex in course.exercises() {
        let max = ex.points();
        let Some(value) = first.get(ex.id()) else {
            if r.problems.is_empty() {
                r.entries.push(Entry {
                    status: Status::Unanswered,
                    max_score: max,
                    message: "not answered".into(),
                    ..ungraded(ex.id(), String::new())
                });
            }
            r.max_score += max;
            continue;
        };
        r.max_score += max;
        let text = match value {
            serde_json::Value::String(s) => s.clone(),
            serde_json::Value::Number(n) => n.to_string(),
            other => {
                let mut e = ungraded(ex.id(), format!("the answer is {}; write it as a string", kind_of(other)));
                e.max_score = max;
                r.entries.push(e);
                continue;
            }
        };
        let params = variant::params_for(ex, &r.course_version, &student);
        let v = check_summary(ex, &params, &text);
        let status = match v.verdict {
            Outcome::Correct => Status::Correct,
            Outcome::Incorrect => Status::Incorrect,
            Outcome::Invalid => Status::Invalid,
        };
        let fraction = match status {
            Status::Correct => 1.0,
            Status::Incorrect if ex.spec.partial_credit => v.score,
            _ => 0.0,
        };
        let score = fraction * max;
        r.score += score;
        r.entries.push(Entry {
            id: ex.id().to_string(),
            status,
            score,
            max_score: max,
            message: v.feedback.clone(),
            answer: Some(cut(&text)),
            parsed: v.parsed.clone(),
            seed: (!ex.spec.params.is_empty())
                .then(|| format!("{:016x}", variant::seed(&r.course_version, &student, ex.id()))),
            params: v.params.clone(),
        });
    }
    r.entries.extend(extra);
    r.percent = if r.max_score > 0.0 { 100.0 * r.score / r.max_score } else { 0.0 };
    r
}

/// The submission files at `path`: the file itself, or every `*.json` in the folder, sorted.
pub fn submission_files(path: &Path) -> Result<Vec<PathBuf>, String> {
    if path.is_dir() {
        crate::course::load::json_files(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
    } else if path.exists() {
        Ok(vec![path.to_path_buf()])
    } else {
        Err(format!("no such file or folder: {}", path.display()))
    }
}

/// Grades many files with `jobs` threads; the report is in file order whatever the count.
pub fn grade_files(course: &Course, files: &[PathBuf], jobs: usize) -> ClassReport {
    let jobs = jobs.clamp(1, 64).min(files.len().max(1));
    let grade_one = |path: &PathBuf| {
        let name = path.display().to_string();
        match crate::files::read_regular(path, MAX_SUBMISSION_BYTES) {
            Ok(bytes) => grade_bytes(course, &name, &bytes),
            Err(e) => {
                let mut r = grade_bytes(course, &name, b"");
                r.problems = vec![format!("not graded: {e}")];
                r
            }
        }
    };
    let mut slots: Vec<Option<StudentReport>> = vec![None; files.len()];
    std::thread::scope(|scope| {
        let chunk = files.len().div_ceil(jobs).max(1);
        let handles: Vec<_> = files
            .chunks(chunk)
            .enumerate()
            .map(|(k, part)| (k * chunk, scope.spawn(move || part.iter().map(grade_one).collect::<Vec<_>>())))
            .collect();
        for (start, h) in handles {
            if let Ok(reports) = h.join() {
                for (i, rep) in reports.into_iter().enumerate() {
                    slots[start + i] = Some(rep);
                }
            }
        }
    });
    let students = slots
        .into_iter()
        .zip(files)
        .map(|(s, f)| {
            s.unwrap_or_else(|| {
                let mut r = grade_bytes(course, &f.display().to_string(), b"");
                r.problems = vec!["internal error while grading this file".into()];
                r
            })
        })
        .collect();
    ClassReport { schema_version: REPORT_SCHEMA_VERSION, students }
}
