//! Grading submissions: one file or a whole class, each answer against that student's
//! variant, never stopping at a bad file or entry.
//!
//! **The pipeline.** Grading streams: it reads the folder twice and keeps only a small
//! summary per student in between, so memory does not grow with the class beyond that.
//!
//! 1. *Identify* (in parallel): each file's student (normalized identity, or the one the LMS
//!    gives), course version and time; for every value answer (a number, a vector, a
//!    matrix … without variables) the student's variant and its reference, computed once.
//! 2. *Decide*: two files of one student are a problem, or one of them is graded
//!    (`--duplicates`); the value references are indexed for copy detection.
//! 3. *Grade* (in parallel, in chunks, in file-name order): each file is judged, its report
//!    handed to the [`report::Writer`] at once and then dropped; the summary keeps scores and
//!    per-exercise tallies (for statistics and gradebooks).
//!
//! With an assignment, a submission is graded on the assignment's exercises only, out of
//! their points; answers to other exercises are reported, not judged. Without one, only the
//! answered exercises are judged (the score is out of the whole course), so the cost of a
//! file does not grow with the course.

pub mod autograder;
pub mod copies;
pub mod report;
pub mod roster;
pub mod stats;
pub mod submission;

use crate::answer::{Outcome, Reveal};
use crate::clock::Timestamp;
use crate::course::sampling::Samples;
use crate::course::{Assignment, Course, Exercise, variant};
use crate::models::Value;
use serde::Serialize;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use submission::{cut, kind_of};

/// Report format version; bumped only with incompatible changes.
pub const REPORT_SCHEMA_VERSION: u32 = 1;
/// Most bytes read from one submission file; a larger file is reported, not read.
pub const MAX_SUBMISSION_BYTES: u64 = 1 << 20;
/// Unknown ids per file that get "did you mean" suggestions; the rest are only reported,
/// so a file of 200,000 made-up keys costs no more than one of 50.
const MAX_SUGGESTIONS: usize = 50;
/// Files graded between two writes of the report (times the thread count).
const CHUNK_PER_JOB: usize = 64;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    Correct,
    Incorrect,
    /// Unreadable answer: graded 0.
    Invalid,
    /// The exercise was not answered: graded 0.
    Unanswered,
    /// The entry could not be graded (unknown id, duplicate key, not a string).
    Ungraded,
    /// An answer to an exercise that is not part of the assignment: reported, not judged.
    NotAssigned,
}

impl Status {
    pub fn word(self) -> &'static str {
        match self {
            Status::Correct => "correct",
            Status::Incorrect => "incorrect",
            Status::Invalid => "invalid",
            Status::Unanswered => "unanswered",
            Status::Ungraded => "ungraded",
            Status::NotAssigned => "not assigned",
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Entry {
    pub id: String,
    pub status: Status,
    pub score: f64,
    pub max_score: f64,
    /// The feedback, at the assignment's `reveal` (what the student is shown).
    pub message: String,
    /// The answer as submitted (cut at 200 characters).
    pub answer: Option<String>,
    /// The answer as the checker read it.
    pub parsed: Option<String>,
    /// The variant's seed and parameter values.
    pub seed: Option<String>,
    pub params: crate::answer::Named,
    /// Students (identities) in the graded folder for whose variant this wrong answer is
    /// right: a sign of copying. At most [`copies::MAX_LISTED`].
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub matches_variant_of: Vec<String>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudentReport {
    pub file: String,
    /// The student as the file (or the LMS) names them.
    pub student: Option<String>,
    /// The normalized identity that seeds the student's variants.
    pub identity: Option<String>,
    pub course_version: String,
    /// Problems with the file as a whole; then nothing is graded.
    pub problems: Vec<String>,
    /// Remarks that are no problem: a duplicate left out, where the identity came from.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
    pub entries: Vec<Entry>,
    pub score: f64,
    pub max_score: f64,
    pub percent: f64,
    /// Left out by `--duplicates first|latest` (a note says which file was graded).
    #[serde(skip)]
    pub superseded: bool,
}

impl StudentReport {
    /// Whether anything in this file could not be graded.
    pub fn has_ungraded(&self) -> bool {
        !self.problems.is_empty() || self.entries.iter().any(|e| e.status == Status::Ungraded)
    }
}

/// What to do with two submissions of one student.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Duplicates {
    /// Report both files as a problem and grade neither.
    #[default]
    Report,
    /// Grade the earliest (by `submitted_at`, else the file's modification time).
    First,
    /// Grade the latest.
    Latest,
}

/// How a class is graded.
#[derive(Debug, Clone)]
pub struct Options<'a> {
    pub assignment: Option<&'a Assignment>,
    /// What the messages disclose (the assignment's `reveal`, unless overridden).
    pub reveal: Reveal,
    pub duplicates: Duplicates,
    /// The student every file belongs to, from the LMS (Gradescope's metadata): the files'
    /// own `student` fields are ignored then.
    pub identity: Option<String>,
    /// Where `identity` came from, for the note in the report ("Gradescope").
    pub identity_source: &'static str,
    /// When the LMS received the submission (Gradescope's `created_at`): a time after the
    /// assignment's due date is noted (the grade is not changed).
    pub submitted_at: Option<Timestamp>,
    /// The due date the LMS knows (Gradescope's, with extensions), in place of the
    /// assignment file's for that note.
    pub due: Option<Timestamp>,
    /// Notes from the LMS for every report (a group submission, say).
    pub notes: Vec<String>,
    pub jobs: usize,
}

impl Default for Options<'_> {
    fn default() -> Self {
        Options {
            assignment: None,
            reveal: Reveal::Feedback,
            duplicates: Duplicates::Report,
            identity: None,
            identity_source: "the LMS",
            submitted_at: None,
            due: None,
            notes: Vec::new(),
            jobs: 1,
        }
    }
}

/// One student's line in the class summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudentSummary {
    pub file: String,
    pub student: Option<String>,
    pub identity: Option<String>,
    pub score: f64,
    pub max_score: f64,
    pub percent: f64,
    /// Problems with the file plus entries that could not be graded.
    pub problems: usize,
    /// Whether the file was graded (no problem with it as a whole, not left out as a
    /// duplicate).
    pub graded: bool,
    /// Left out by `--duplicates`: another file of the student was graded.
    pub superseded: bool,
}

/// A wrong answer as the class gave it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WrongAnswer {
    /// How the answer was read (or, if unreadable, as typed).
    pub answer: String,
    pub count: usize,
    /// The feedback the first of them got.
    pub feedback: String,
}

/// How one exercise went across the class.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Tally {
    pub id: String,
    pub max_score: f64,
    pub correct: usize,
    pub incorrect: usize,
    pub invalid: usize,
    pub unanswered: usize,
    /// Answers that could not be graded (not a string, say).
    pub ungraded: usize,
    /// Points earned, summed over graded submissions.
    pub score_sum: f64,
    /// Wrong and unreadable answers by how they were read.
    pub wrong: HashMap<String, WrongAnswer>,
    /// Wrong answers not kept in `wrong` (beyond [`stats::MAX_DISTINCT`] readings).
    pub wrong_other: usize,
}

impl Tally {
    /// Submissions that answered it.
    pub fn submitted(&self) -> usize {
        self.correct + self.incorrect + self.invalid
    }
}

/// A wrong answer that is right for other students' variants.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CopyFlag {
    pub file: String,
    pub student: Option<String>,
    pub id: String,
    pub matches: Vec<String>,
}

/// What grading keeps of a class: small per student, fixed per exercise.
#[derive(Debug, Clone, Default)]
pub struct ClassSummary {
    pub students: Vec<StudentSummary>,
    pub exercises: Vec<Tally>,
    pub copies: Vec<CopyFlag>,
}

impl ClassSummary {
    /// Files that had something that could not be graded.
    pub fn ungraded(&self) -> usize {
        self.students.iter().filter(|s| s.problems > 0).count()
    }

    /// The students whose grade counts (not left out as duplicates).
    pub fn counted(&self) -> impl Iterator<Item = &StudentSummary> {
        self.students.iter().filter(|s| !s.superseded)
    }

    pub(crate) fn add(&mut self, r: &StudentReport) {
        let superseded = r.superseded;
        let graded = r.problems.is_empty() && !superseded;
        self.students.push(StudentSummary {
            file: r.file.clone(),
            student: r.student.clone(),
            identity: r.identity.clone(),
            score: r.score,
            max_score: r.max_score,
            percent: r.percent,
            problems: r.problems.len() + r.entries.iter().filter(|e| e.status == Status::Ungraded).count(),
            graded,
            superseded,
        });
        if !graded {
            return;
        }
        for e in &r.entries {
            if !e.matches_variant_of.is_empty() {
                self.copies.push(CopyFlag {
                    file: r.file.clone(),
                    student: r.student.clone(),
                    id: e.id.clone(),
                    matches: e.matches_variant_of.clone(),
                });
            }
            let Some(t) = self.exercises.iter_mut().find(|t| t.id == e.id) else { continue };
            t.score_sum += e.score;
            match e.status {
                Status::Correct => t.correct += 1,
                Status::Incorrect => t.incorrect += 1,
                Status::Invalid => t.invalid += 1,
                Status::Unanswered => t.unanswered += 1,
                // An answer that could not be judged; a repeated key or an unknown id is not
                // an answer to the exercise (its max score is 0).
                Status::Ungraded if e.max_score > 0.0 => t.ungraded += 1,
                Status::Ungraded => continue,
                Status::NotAssigned => continue,
            }
            if matches!(e.status, Status::Incorrect | Status::Invalid) {
                stats::tally_wrong(t, e);
            }
        }
    }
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

/// What the identify pass learns of one file.
#[derive(Debug, Default)]
struct Header {
    identity: Option<String>,
    /// The file's `submitted_at` (the modification time is looked up only for duplicates).
    when: Option<Timestamp>,
    /// The file as read, kept for the grading pass while the class's budget lasts
    /// ([`KEEP_BYTES`]); beyond it the file is read and parsed again.
    parsed: Option<submission::Submission>,
    /// Course exercises answered (indices into [`Context::exercises`]), for the report's
    /// columns without an assignment.
    answered: Vec<u32>,
    /// Value answers' variants and references (see [`copies`]).
    prepared: Vec<copies::Prepared>,
    /// Whether the file can be graded as far as the first pass sees.
    usable: bool,
}

/// What a file's grading may use of the whole class.
struct Context<'a> {
    course: &'a Course,
    opts: &'a Options<'a>,
    exercises: Vec<&'a Exercise>,
    by_id: HashMap<&'a str, u32>,
    /// The course version submissions must be for.
    version: String,
    /// Points possible without an assignment: the whole course.
    course_total: f64,
    copies: copies::Index,
    /// Per file: grade it, or the problem (duplicates) / note (superseded) instead.
    decisions: Vec<Decision>,
    /// Bytes kept from the first pass so far.
    kept: std::sync::atomic::AtomicUsize,
    /// What the first pass learnt of each file, in file order.
    headers: Vec<Header>,
}

/// File bytes kept between the two passes, over the whole class: a class of small files is
/// read once, a larger one streams (memory stays bounded whatever the class size).
const KEEP_BYTES: usize = 64 << 20;

#[derive(Debug, Clone, PartialEq)]
enum Decision {
    Grade,
    /// Another file of the same student: a problem, nothing graded.
    Duplicate(String),
    /// Left out by `--duplicates first|latest`: the note says which file was graded.
    Superseded(String),
}

impl<'a> Context<'a> {
    fn new(course: &'a Course, opts: &'a Options<'a>) -> Self {
        let exercises: Vec<&Exercise> = course.exercises().collect();
        let by_id = exercises.iter().enumerate().map(|(i, e)| (e.id(), i as u32)).collect();
        Context {
            course,
            opts,
            course_total: exercises.iter().map(|e| e.points()).sum(),
            exercises,
            by_id,
            version: opts.assignment.map_or_else(|| course.version.clone(), |a| a.course_version.clone()),
            copies: copies::Index::default(),
            decisions: Vec::new(),
            kept: std::sync::atomic::AtomicUsize::new(0),
            headers: Vec::new(),
        }
    }

    /// Whether an exercise is graded in this run (in the assignment, or any without one).
    fn in_scope(&self, id: &str) -> bool {
        self.opts.assignment.is_none_or(|a| a.position(id).is_some())
    }

    /// The identity a file is graded as, and its display form.
    fn identity_of(&self, sub: &submission::Submission) -> (Option<String>, Option<String>) {
        let shown = match &self.opts.identity {
            Some(lms) => Some(lms.clone()).filter(|s| !s.trim().is_empty()),
            None => sub.student.clone(),
        };
        let identity = shown.as_deref().map(variant::normalize_identity).filter(|s| !s.is_empty());
        (shown, identity)
    }
}

fn read(path: &Path) -> Result<Vec<u8>, String> {
    crate::files::read_regular(path, MAX_SUBMISSION_BYTES).map_err(|e| format!("not graded: {e}"))
}

/// Pass 1 on one file.
fn identify(cx: &Context, path: &Path) -> Header {
    let Ok(bytes) = read(path) else { return Header::default() };
    let sub = submission::parse(&bytes, cx.opts.identity.is_none());
    let mut h = identify_parsed(cx, &sub);
    // Parsed, a submission takes several times its size in memory (strings, JSON values and
    // their vectors): counted at ten times, so the budget holds for dense answer maps too.
    let cost = 10 * bytes.len();
    let kept = cx.kept.fetch_add(cost, std::sync::atomic::Ordering::Relaxed) + cost;
    if kept <= KEEP_BYTES {
        h.parsed = Some(sub);
    }
    h
}

/// Pass 1 on a parsed file.
fn identify_parsed(cx: &Context, sub: &submission::Submission) -> Header {
    let (_, identity) = cx.identity_of(sub);
    let mut h = Header { when: sub.submitted_at, ..Header::default() };
    let version_ok = sub.course_version.as_deref().is_none_or(|v| v == cx.version);
    let assignment_ok =
        sub.assignment.as_deref().is_none_or(|named| cx.opts.assignment.is_none_or(|a| named.trim() == a.id));
    let identity_ok =
        identity.as_deref().is_some_and(|i| cx.opts.assignment.is_none_or(|a| a.identity.refuses(i).is_none()));
    h.usable = sub.problems.is_empty() && version_ok && identity_ok && assignment_ok;
    h.identity = identity;
    let (Some(identity), true) = (h.identity.as_deref(), h.usable) else { return h };
    let mut seen = std::collections::HashSet::new();
    for (id, value) in sub.answers.iter().flatten() {
        let Some(&k) = cx.by_id.get(id.as_str()) else { continue };
        if !cx.in_scope(id) || !seen.insert(k) {
            continue;
        }
        h.answered.push(k);
        let ex = cx.exercises[k as usize];
        if copies::detectable(ex) && (value.is_string() || value.is_number()) {
            h.prepared.push(copies::prepare(ex, k, &cx.version, identity));
        }
    }
    h
}

/// Pass 2 on one file: its report.
fn grade_file(cx: &Context, k: usize, path: &Path, header: &Header) -> StudentReport {
    let sub = match &header.parsed {
        Some(s) => Ok(std::borrow::Cow::Borrowed(s)),
        None => read(path).map(|b| std::borrow::Cow::Owned(submission::parse(&b, cx.opts.identity.is_none()))),
    };
    grade_read(cx, k, path.display().to_string(), sub, header)
}

/// Pass 2 on a file's bytes (or why it could not be read).
fn grade_read(
    cx: &Context,
    k: usize,
    name: String,
    sub: Result<std::borrow::Cow<submission::Submission>, String>,
    header: &Header,
) -> StudentReport {
    let max_total = cx.opts.assignment.map_or(cx.course_total, Assignment::total);
    let mut r = StudentReport {
        file: name,
        student: None,
        identity: None,
        course_version: cx.version.clone(),
        problems: Vec::new(),
        notes: Vec::new(),
        entries: Vec::new(),
        score: 0.0,
        max_score: max_total,
        percent: 0.0,
        superseded: false,
    };
    let sub = match sub {
        Ok(s) => s,
        Err(e) => {
            r.problems.push(e);
            return r;
        }
    };
    r.problems.extend(sub.problems.iter().cloned());
    let (shown, identity) = cx.identity_of(&sub);
    r.student = shown;
    r.identity = identity.clone();
    if let Some(v) = &sub.course_version {
        r.course_version.clone_from(v);
        if *v != cx.version {
            r.problems.push(format!(
                "this submission is for course version \"{}\", but it is graded with course version \"{}\": its numbers \
                 would not be the student's; grade it with the course it was handed out with",
                cut(v),
                cx.version
            ));
        }
    }
    if let (Some(a), Some(named)) = (cx.opts.assignment, &sub.assignment)
        && named.trim() != a.id
    {
        r.problems.push(format!("this submission is for assignment \"{}\", not \"{}\"", cut(named), a.id));
    }
    if let Some(lms) = &cx.opts.identity {
        if identity.is_none() {
            let kind = cx.opts.assignment.map_or("email", |a| a.identity.name());
            r.problems.push(format!(
                "{} gives no {kind} for this submission, and the assignment identifies students by their {kind}: ask the course staff to add it, then submit again",
                cx.opts.identity_source
            ));
        } else if let Some(own) = &sub.student
            && variant::normalize_identity(own) != identity.clone().unwrap_or_default()
        {
            r.notes.push(format!(
                "graded as {} (from {}); the file's \"student\" field (\"{}\") is not used",
                cut(lms),
                cx.opts.identity_source,
                cut(own)
            ));
        }
    }
    if let (Some(a), Some(id)) = (cx.opts.assignment, &identity)
        && let Some(why) = a.identity.refuses(id)
    {
        r.problems.push(why);
    }
    r.notes.extend(cx.opts.notes.iter().cloned());
    let due = cx.opts.due.or_else(|| cx.opts.assignment.and_then(|a| a.due));
    if let (Some(due), Some(at)) = (due, cx.opts.submitted_at.or(sub.submitted_at))
        && at > due
    {
        r.notes.push(format!("submitted {at}, after the due date {due} (the grade is not changed for it)"));
    }
    match &cx.decisions[k] {
        Decision::Grade => {}
        Decision::Duplicate(p) => r.problems.push(p.clone()),
        Decision::Superseded(n) => {
            r.notes.push(n.clone());
            r.superseded = true;
            return r;
        }
    }
    let answers = if r.problems.is_empty() { sub.answers.as_deref() } else { None };
    if let (Some(answers), Some(identity)) = (answers, identity) {
        grade_answers(cx, &mut r, answers, &identity, (k, header));
    }
    r.percent = if r.max_score > 0.0 { 100.0 * r.score / r.max_score } else { 0.0 };
    r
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
        matches_variant_of: Vec::new(),
    }
}

/// Judges the answers of a readable submission into `r`.
fn grade_answers(
    cx: &Context,
    r: &mut StudentReport,
    answers: &[(String, serde_json::Value)],
    identity: &str,
    (file, header): (usize, &Header),
) {
    // The first answer for each id; later ones are reported. Linear in the number of keys.
    let mut first: HashMap<&str, &serde_json::Value> = HashMap::with_capacity(answers.len());
    let mut extra = Vec::new();
    let mut suggested = 0;
    for (id, value) in answers {
        if first.contains_key(id.as_str()) {
            extra.push(ungraded(
                &cut(id),
                "duplicate key: this exercise is answered more than once; only the first is graded".into(),
            ));
            continue;
        }
        first.insert(id, value);
        if !cx.by_id.contains_key(id.as_str()) {
            let similar = if suggested < MAX_SUGGESTIONS { cx.course.similar_ids(id) } else { Vec::new() };
            suggested += 1;
            let hint =
                if similar.is_empty() { String::new() } else { format!(" (did you mean {}?)", similar.join(", ")) };
            extra.push(ungraded(&cut(id), format!("no exercise with this id{hint}")));
        } else if let Some(a) = cx.opts.assignment
            && a.position(id).is_none()
        {
            extra.push(Entry {
                status: Status::NotAssigned,
                message: format!("not part of {}, so not graded", a.id),
                answer: value.as_str().map(cut),
                ..ungraded(&cut(id), String::new())
            });
        }
    }
    // The graded exercises: the assignment's, in its order (unanswered ones too), or the
    // answered ones in course order.
    let graded: Vec<(u32, f64)> = match cx.opts.assignment {
        Some(a) => a.items.iter().filter_map(|it| cx.by_id.get(it.id.as_str()).map(|&k| (k, it.points))).collect(),
        None => {
            let mut ks: Vec<u32> = first.keys().filter_map(|id| cx.by_id.get(id).copied()).collect();
            ks.sort_unstable();
            ks.into_iter().map(|k| (k, cx.exercises[k as usize].points())).collect()
        }
    };
    for (k, max) in graded {
        let ex = cx.exercises[k as usize];
        let Some(value) = first.get(ex.id()) else {
            r.entries.push(Entry {
                status: Status::Unanswered,
                max_score: max,
                message: "not answered".into(),
                ..ungraded(ex.id(), String::new())
            });
            continue;
        };
        let entry = judge(cx, ex, k, value, max, identity, (file, header));
        r.score += entry.score;
        r.entries.push(entry);
    }
    r.entries.extend(extra);
}

/// One answer's entry.
fn judge(
    cx: &Context,
    ex: &Exercise,
    k: u32,
    value: &serde_json::Value,
    max: f64,
    identity: &str,
    (file, header): (usize, &Header),
) -> Entry {
    let text = match value {
        serde_json::Value::String(s) => s.clone(),
        serde_json::Value::Number(n) => n.to_string(),
        other => {
            let mut e = ungraded(ex.id(), format!("the answer is {}; write it as a string", kind_of(other)));
            e.max_score = max;
            return e;
        }
    };
    let disclosure = cx.opts.reveal.disclosure(ex.value_answer());
    let prepared = header.prepared.iter().find(|p| p.exercise == k && p.reference.is_some());
    let v = match prepared {
        Some(p) => {
            let samples = Samples {
                points: vec![Vec::new()],
                references: vec![p.reference.clone().unwrap_or(Value::Numbers(vec![]))],
            };
            crate::course::check_prepared(ex, &p.params, Arc::new(samples), &text, disclosure)
        }
        None => {
            let params = variant::params_for(ex, &cx.version, identity);
            crate::course::check_summary(ex, &params, &text, disclosure)
        }
    };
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
    let matches_variant_of = match (status, prepared, v.samples.first()) {
        (Status::Incorrect, Some(_), Some(sample)) => {
            let got: Vec<f64> = sample.got.iter().map(|x| x.0).collect();
            let reference = |file: u32, answer: u32| {
                let p = cx.headers.get(file as usize)?.prepared.get(answer as usize)?;
                p.reference.as_ref().map(|r| r.numbers().to_vec())
            };
            cx.copies
                .matches(ex, k, &got, file, &reference)
                .into_iter()
                .filter_map(|f| cx.headers.get(f as usize).and_then(|h| h.identity.clone()))
                .filter(|who| who != identity)
                .collect()
        }
        _ => Vec::new(),
    };
    Entry {
        id: ex.id().to_string(),
        status,
        score: fraction * max,
        max_score: max,
        message: v.feedback,
        answer: Some(cut(&text)),
        parsed: v.parsed,
        seed: (!ex.spec.params.is_empty()).then(|| format!("{:016x}", variant::seed(&cx.version, identity, ex.id()))),
        params: v.params,
        matches_variant_of,
    }
}

/// A file's own name, for messages to a student (the folder is the grader's).
fn file_name(path: &Path) -> String {
    path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned())
}

/// Runs `f` over `items` on `jobs` threads, results in order.
fn parallel<T: Sync, R: Send>(items: &[T], jobs: usize, f: &(dyn Fn(usize, &T) -> R + Sync)) -> Vec<R> {
    let jobs = jobs.clamp(1, 64).min(items.len().max(1));
    if jobs == 1 {
        return items.iter().enumerate().map(|(i, t)| f(i, t)).collect();
    }
    let chunk = items.len().div_ceil(jobs).max(1);
    std::thread::scope(|scope| {
        let handles: Vec<_> = items
            .chunks(chunk)
            .enumerate()
            .map(|(c, part)| {
                scope.spawn(move || part.iter().enumerate().map(|(i, t)| f(c * chunk + i, t)).collect::<Vec<R>>())
            })
            .collect();
        handles.into_iter().flat_map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e))).collect()
    })
}

/// Which files two or more of which are one student's, and what becomes of them.
fn decide_duplicates(files: &[PathBuf], headers: &[Header], how: Duplicates, uploads: bool) -> Vec<Decision> {
    let mut decisions = vec![Decision::Grade; files.len()];
    let mut by_identity: HashMap<&str, Vec<usize>> = HashMap::new();
    // Only files that can be graded compete: a broken second file must not hide a good one.
    for (i, h) in headers.iter().enumerate().filter(|(_, h)| h.usable) {
        if let Some(id) = h.identity.as_deref() {
            by_identity.entry(id).or_default().push(i);
        }
    }
    for (identity, mut group) in by_identity {
        if group.len() < 2 {
            continue;
        }
        let name = |i: usize| files[i].display().to_string();
        match how {
            Duplicates::Report => {
                for &i in &group {
                    let others: Vec<String> = group.iter().filter(|&&j| j != i).map(|&j| name(j)).collect();
                    // One student's upload (Gradescope): said to the student.
                    decisions[i] = Decision::Duplicate(if uploads {
                        let all: Vec<String> = group.iter().map(|&j| file_name(&files[j])).collect();
                        format!(
                            "{} submission files were uploaded ({}): upload only the one to be graded",
                            group.len(),
                            all.join(", ")
                        )
                    } else {
                        format!(
                            "the same student ({}) also submitted {}: nothing was graded; choose one with --duplicates first|latest",
                            cut(identity),
                            others.join(", ")
                        )
                    });
                }
            }
            Duplicates::First | Duplicates::Latest => {
                // By time (submitted_at, else the file's modification time), ties by name.
                let when = |i: usize| {
                    headers[i]
                        .when
                        .or_else(|| std::fs::metadata(&files[i]).ok().as_ref().and_then(Timestamp::of_modified))
                };
                let times: HashMap<usize, Option<Timestamp>> = group.iter().map(|&i| (i, when(i))).collect();
                group.sort_by(|&a, &b| times[&a].cmp(&times[&b]).then(files[a].cmp(&files[b])));
                let keep = if how == Duplicates::First { group[0] } else { group[group.len() - 1] };
                let word = if how == Duplicates::First { "first" } else { "latest" };
                for &i in group.iter().filter(|&&i| i != keep) {
                    decisions[i] = Decision::Superseded(format!(
                        "not graded: {} also submitted {}, which --duplicates {word} grades",
                        cut(identity),
                        name(keep)
                    ));
                }
            }
        }
    }
    decisions
}

/// Grades `files`, handing each report to `writer` (which writes to `out`) as soon as it is
/// ready, in file order: the output is byte-identical whatever `opts.jobs` is.
pub fn grade(
    course: &Course,
    files: &[PathBuf],
    opts: &Options,
    writer: &mut dyn report::Writer,
    out: &mut dyn std::io::Write,
) -> std::io::Result<ClassSummary> {
    let mut cx = Context::new(course, opts);
    cx.headers = parallel(files, opts.jobs, &|_, p: &PathBuf| identify(&cx, p));
    cx.decisions = decide_duplicates(files, &cx.headers, opts.duplicates, opts.identity.is_some());
    let indexed: Vec<Option<&[copies::Prepared]>> = cx
        .headers
        .iter()
        .zip(&cx.decisions)
        .map(|(h, d)| (h.usable && *d == Decision::Grade).then_some(&h.prepared[..]))
        .collect();
    let index = copies::Index::build(&indexed, &cx.exercises);
    drop(indexed);
    cx.copies = index;
    let headers = &cx.headers;
    // The report's columns: the assignment's exercises, or every one answered.
    let ids: Vec<(String, f64)> = match opts.assignment {
        Some(a) => a.items.iter().map(|i| (i.id.clone(), i.points)).collect(),
        None => {
            let mut seen = vec![false; cx.exercises.len()];
            for &k in headers.iter().flat_map(|h| &h.answered) {
                seen[k as usize] = true;
            }
            cx.exercises.iter().zip(&seen).filter(|(_, s)| **s).map(|(e, _)| (e.id().to_string(), e.points())).collect()
        }
    };
    let mut summary = ClassSummary {
        exercises: ids.iter().map(|(id, max)| Tally { id: id.clone(), max_score: *max, ..Tally::default() }).collect(),
        ..ClassSummary::default()
    };
    let class = report::Class {
        ids: ids.iter().map(|(id, _)| id.as_str()).collect(),
        assignment: opts.assignment,
        course_version: &cx.version,
        points_possible: opts.assignment.map_or(cx.course_total, Assignment::total),
        due: opts.due.or_else(|| opts.assignment.and_then(|a| a.due)),
    };
    writer.begin(out, &class)?;
    let chunk = CHUNK_PER_JOB * opts.jobs.clamp(1, 64);
    for (c, part) in files.chunks(chunk).enumerate() {
        let base = c * chunk;
        let reports = parallel(part, opts.jobs, &|i, p: &PathBuf| grade_file(&cx, base + i, p, &cx.headers[base + i]));
        for r in reports {
            writer.student(out, &r)?;
            summary.add(&r);
        }
    }
    if opts.assignment.is_none() {
        // Without an assignment unanswered exercises have no entries: count them here.
        let graded = summary.students.iter().filter(|s| s.graded).count();
        for t in &mut summary.exercises {
            t.unanswered = graded.saturating_sub(t.submitted() + t.ungraded);
        }
    }
    writer.finish(out, &summary)?;
    Ok(summary)
}

/// A class's reports kept in memory: for one submission, a small class or a test (a large
/// class streams through [`grade`] instead).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClassReport {
    pub schema_version: u32,
    pub students: Vec<StudentReport>,
}

/// A writer that keeps every report.
#[derive(Default)]
struct Collect(Vec<StudentReport>);

impl report::Writer for Collect {
    fn begin(&mut self, _: &mut dyn std::io::Write, _: &report::Class) -> std::io::Result<()> {
        Ok(())
    }
    fn student(&mut self, _: &mut dyn std::io::Write, r: &StudentReport) -> std::io::Result<()> {
        self.0.push(r.clone());
        Ok(())
    }
    fn finish(&mut self, _: &mut dyn std::io::Write, _: &ClassSummary) -> std::io::Result<()> {
        Ok(())
    }
}

/// Grades files with the given options, keeping every report in memory.
pub fn grade_files_with(course: &Course, files: &[PathBuf], opts: &Options) -> (ClassReport, ClassSummary) {
    let mut collect = Collect::default();
    let summary = grade(course, files, opts, &mut collect, &mut std::io::sink()).unwrap_or_default();
    (ClassReport { schema_version: REPORT_SCHEMA_VERSION, students: collect.0 }, summary)
}

/// Grades files on the whole course (no assignment), keeping every report in memory.
pub fn grade_files(course: &Course, files: &[PathBuf], jobs: usize) -> ClassReport {
    grade_files_with(course, files, &Options { jobs, ..Options::default() }).0
}

/// Grades one submission from its bytes, on the whole course (no assignment).
pub fn grade_bytes(course: &Course, file: &str, bytes: &[u8]) -> StudentReport {
    let opts = Options::default();
    let mut cx = Context::new(course, &opts);
    let sub = submission::parse(bytes, true);
    let header = identify_parsed(&cx, &sub);
    cx.decisions = vec![Decision::Grade];
    cx.copies = copies::Index::default();
    grade_read(&cx, 0, file.to_string(), Ok(std::borrow::Cow::Owned(sub)), &header)
}

/// Grades files into a report kept in memory (one small class, or a test).
pub fn grade_to_string(
    course: &Course,
    files: &[PathBuf],
    opts: &Options,
    writer: &mut dyn report::Writer,
) -> (String, ClassSummary) {
    let mut out = Vec::new();
    let summary = grade(course, files, opts, writer, &mut out).unwrap_or_default();
    (String::from_utf8_lossy(&out).into_owned(), summary)
}
