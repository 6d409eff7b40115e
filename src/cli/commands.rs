//! One function per subcommand. Each writes to the given writers and returns an exit code.

use super::args::{Cli, Command};
use crate::answer::{Outcome, Verdict, check};
use crate::course::{self, Course, Exercise, Loaded, references};
use crate::progress::{self, Progress, Status};
use crate::text::{fit, wrap};
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Exit codes shared by the commands.
pub const OK: i32 = 0;
pub const FAILED: i32 = 1;
pub const USAGE: i32 = 2;

type Out<'a> = &'a mut dyn Write;

/// Runs a parsed command line.
pub fn run(cli: Cli, out: Out, err: Out) -> i32 {
    let code = match &cli.command {
        Some(Command::Plot { name, params, width, height, unicode }) => {
            return plot(name.as_deref(), params, *width, *height, *unicode, out, err);
        }
        Some(Command::Validate { dir, json, models }) => {
            if *models {
                return list_models(out);
            }
            let dir = dir.clone().or(cli.global.exercises.clone());
            return validate(dir.as_deref(), *json, out, err);
        }
        _ => None,
    };
    if let Some(c) = code {
        return c;
    }
    let loaded = match load_course(cli.global.exercises.as_deref()) {
        Ok(l) => l,
        Err(e) => {
            let _ = writeln!(err, "lagrange: {e}");
            return USAGE;
        }
    };
    if !loaded.problems.is_empty() && !matches!(cli.command, None | Some(Command::Study)) {
        let _ = writeln!(
            err,
            "warning: {} problem(s) in the exercise files; the affected exercises are left out (run `lagrange validate` for details)",
            loaded.problems.len()
        );
    }
    let progress_path = cli.global.progress.clone().or_else(progress::default_path);
    match cli.command.unwrap_or(Command::Study) {
        Command::Study => study(loaded, progress_path, err),
        Command::List { json } => list(&loaded.course, progress_path.as_deref(), json, out),
        Command::Show { id, json } => show(&loaded.course, &id, json, out, err),
        Command::Check { id, answer, json, params } => check_one(&loaded.course, &id, &answer, &params, json, out, err),
        Command::Grade { file, json } => grade(&loaded.course, &file, json, out, err),
        Command::Validate { .. } | Command::Plot { .. } => unreachable!("handled above"),
    }
}

fn load_course(dir: Option<&Path>) -> Result<Loaded, String> {
    match dir {
        Some(d) => course::load::load_dir(d),
        None => Ok(course::bundled()),
    }
}

fn study(loaded: Loaded, progress_path: Option<PathBuf>, err: Out) -> i32 {
    use std::io::IsTerminal;
    if !std::io::stdin().is_terminal() || !std::io::stdout().is_terminal() {
        let _ = writeln!(
            err,
            "lagrange: the study TUI needs a terminal; for scripts use `lagrange list`, `show`, `check` or `grade` (see --help)"
        );
        return USAGE;
    }
    match crate::tui::run(loaded, progress_path) {
        Ok(()) => OK,
        Err(e) => {
            let _ = writeln!(err, "lagrange: {e}");
            FAILED
        }
    }
}

fn unknown_id(course: &Course, id: &str, err: Out) -> i32 {
    let similar = course.similar_ids(id);
    let hint = if similar.is_empty() {
        "run `lagrange list` to see the ids".to_string()
    } else {
        format!("did you mean {}?", similar.join(", "))
    };
    let _ = writeln!(err, "lagrange: no exercise with id '{id}'; {hint}");
    USAGE
}

fn status_word(s: Status) -> &'static str {
    match s {
        Status::New => "new",
        Status::Attempted => "tried",
        Status::Solved => "solved",
    }
}

#[derive(Serialize)]
struct ListRow<'a> {
    id: &'a str,
    chapter: &'a str,
    title: &'a str,
    kind: &'static str,
    status: Status,
}

fn read_progress(path: Option<&Path>) -> Progress {
    // Listing only reads: an unreadable file is not moved aside here (the TUI does that).
    path.and_then(|p| std::fs::read(p).ok())
        .and_then(|b| serde_json::from_slice::<Progress>(&b).ok())
        .filter(|p| p.version == progress::VERSION)
        .unwrap_or_default()
}

fn list(course: &Course, progress_path: Option<&Path>, json: bool, out: Out) -> i32 {
    let progress = read_progress(progress_path);
    if json {
        let rows: Vec<ListRow> = course
            .exercises()
            .map(|e| ListRow {
                id: e.id(),
                chapter: &e.chapter,
                title: &e.spec.title,
                kind: e.answer().kind_name(),
                status: progress.status(e.id()),
            })
            .collect();
        let _ = writeln!(out, "{}", serde_json::to_string_pretty(&rows).unwrap_or_default());
        return OK;
    }
    for ch in &course.chapters {
        let solved = ch.exercises.iter().filter(|e| progress.status(e.id()) == Status::Solved).count();
        let _ = writeln!(out, "Chapter {} · {} ({solved}/{} solved)", ch.number, ch.title, ch.exercises.len());
        for e in &ch.exercises {
            let _ = writeln!(
                out,
                "  {} {} {} {}",
                fit(e.id(), 32),
                fit(e.answer().kind_name(), 9),
                fit(status_word(progress.status(e.id())), 6),
                e.spec.title
            );
        }
    }
    OK
}

#[derive(Serialize)]
struct ShowJson<'a> {
    id: &'a str,
    chapter: &'a str,
    title: &'a str,
    prompt: String,
    kind: &'static str,
    format: String,
    params: Vec<(String, f64)>,
    variables: Vec<String>,
    hints: usize,
}

fn show(course: &Course, id: &str, json: bool, out: Out, err: Out) -> i32 {
    let Some(ex) = course.find(id) else { return unknown_id(course, id, err) };
    let params = ex.default_params();
    if json {
        let j = ShowJson {
            id: ex.id(),
            chapter: &ex.chapter,
            title: &ex.spec.title,
            prompt: ex.prompt_text(&params),
            kind: ex.answer().kind_name(),
            format: ex.format_text(),
            params: ex.spec.params.iter().map(|p| (p.name.clone(), p.default)).collect(),
            variables: ex.spec.variables.iter().map(|v| v.name.clone()).collect(),
            hints: ex.spec.hints.len(),
        };
        let _ = writeln!(out, "{}", serde_json::to_string_pretty(&j).unwrap_or_default());
        return OK;
    }
    let _ = write!(out, "{}", show_text(course, ex));
    OK
}

/// The plain-text form of an exercise (also used by tests).
pub fn show_text(course: &Course, ex: &Exercise) -> String {
    let params = ex.default_params();
    let chapter_title = course.chapters.iter().find(|c| c.number == ex.chapter).map(|c| c.title.as_str()).unwrap_or("");
    let mut s = format!("{} · {}\nChapter {} · {}\n\n", ex.id(), ex.spec.title, ex.chapter, chapter_title);
    for line in wrap(&ex.prompt_text(&params), 78) {
        s.push_str(&line);
        s.push('\n');
    }
    s.push('\n');
    let vars = ex.variable_lines();
    if !vars.is_empty() {
        s.push_str("Variables:\n");
        for v in vars {
            s.push_str(&format!("  {v}\n"));
        }
    }
    if let crate::course::schema::AnswerSpec::Choice { options } = ex.answer() {
        s.push_str("Options:\n");
        for o in options {
            s.push_str(&format!("  {}  {}\n", o.key, o.label));
        }
    }
    s.push_str(&format!("Answer ({}): ", ex.answer().kind_name()));
    let fmt = wrap(&ex.format_text(), 60);
    s.push_str(&fmt.join("\n    "));
    s.push('\n');
    s.push_str(&format!(
        "Hints: {} (one at a time with h in the TUI)\nCheck with: lagrange check {} '<answer>'\n",
        ex.spec.hints.len(),
        ex.id()
    ));
    s
}

fn apply_params(ex: &Exercise, overrides: &[String]) -> Result<Vec<f64>, String> {
    let mut params = ex.default_params();
    for o in overrides {
        let Some((name, value)) = o.split_once('=') else {
            return Err(format!("--param takes NAME=VALUE, got '{o}'"));
        };
        let names: Vec<&str> = ex.spec.params.iter().map(|p| p.name.as_str()).collect();
        let Some(i) = names.iter().position(|n| *n == name.trim()) else {
            let known =
                if names.is_empty() { "it has none".to_string() } else { format!("it has {}", names.join(", ")) };
            return Err(format!("exercise {} has no parameter '{}'; {known}", ex.id(), name.trim()));
        };
        let v: f64 = value.trim().parse().map_err(|_| format!("--param {name}: '{value}' is not a number"))?;
        let [lo, hi] = ex.spec.params[i].range;
        if !(lo..=hi).contains(&v) {
            return Err(format!("--param {name}={v} is outside the allowed range [{lo}, {hi}]"));
        }
        params[i] = v;
    }
    Ok(params)
}

/// The human-readable report of one verdict.
pub fn verdict_text(v: &Verdict) -> String {
    let word = match v.verdict {
        Outcome::Correct => "correct",
        Outcome::Incorrect => "incorrect",
        Outcome::Invalid => "invalid",
    };
    let mut s = format!("{word}: {}\n", v.id);
    if let Some(p) = &v.parsed {
        s.push_str(&format!("  read as: {p}\n"));
    }
    if let Some(e) = &v.error {
        for line in e.display.lines() {
            s.push_str(&format!("  {line}\n"));
        }
    } else {
        for line in wrap(&v.feedback, 76) {
            s.push_str(&format!("  {line}\n"));
        }
    }
    if v.verdict == Outcome::Incorrect && v.score > 0.0 {
        s.push_str(&format!("  partial credit: {:.0}%\n", v.score * 100.0));
    }
    s
}

fn check_one(course: &Course, id: &str, answer: &str, overrides: &[String], json: bool, out: Out, err: Out) -> i32 {
    let Some(ex) = course.find(id) else { return unknown_id(course, id, err) };
    let params = match apply_params(ex, overrides) {
        Ok(p) => p,
        Err(e) => {
            let _ = writeln!(err, "lagrange: {e}");
            return USAGE;
        }
    };
    let v = check(ex, &params, answer);
    if json {
        let _ = writeln!(out, "{}", serde_json::to_string_pretty(&v).unwrap_or_default());
    } else {
        let _ = write!(out, "{}", verdict_text(&v));
    }
    match v.verdict {
        Outcome::Correct => OK,
        Outcome::Incorrect => FAILED,
        Outcome::Invalid => USAGE,
    }
}

/// One graded (or ungradable) entry of a submission.
#[derive(Serialize)]
pub struct Entry {
    pub id: String,
    #[serde(flatten)]
    pub verdict: Option<Verdict>,
    /// Why the entry could not be graded.
    pub problem: Option<String>,
}

/// The result of grading one submission file.
#[derive(Serialize)]
pub struct GradeReport {
    pub file: String,
    pub student: Option<String>,
    pub entries: Vec<Entry>,
    /// Exercises of the course the submission did not answer.
    pub unanswered: Vec<String>,
    pub score: f64,
    pub max_score: f64,
    /// Problems with the file as a whole (not JSON, no student, no answers).
    pub problems: Vec<String>,
}

fn grade(course: &Course, file: &Path, json: bool, out: Out, err: Out) -> i32 {
    let bytes = match std::fs::read(file) {
        Ok(b) => b,
        Err(e) => {
            let _ = writeln!(err, "lagrange: cannot read submission {}: {e}", file.display());
            return USAGE;
        }
    };
    let report = grade_bytes(course, &file.display().to_string(), &bytes);
    if json {
        let _ = writeln!(out, "{}", serde_json::to_string_pretty(&report).unwrap_or_default());
    } else {
        let _ = write!(out, "{}", grade_text(&report));
    }
    if report.problems.is_empty() && report.entries.iter().all(|e| e.problem.is_none()) { OK } else { FAILED }
}

/// Grades the bytes of one submission file; never fails, problems go into the report.
pub fn grade_bytes(course: &Course, file: &str, bytes: &[u8]) -> GradeReport {
    let mut report = GradeReport {
        file: file.to_string(),
        student: None,
        entries: Vec::new(),
        unanswered: Vec::new(),
        score: 0.0,
        max_score: course.exercises().count() as f64,
        problems: Vec::new(),
    };
    let text = match std::str::from_utf8(bytes) {
        Ok(t) => t,
        Err(e) => {
            report.problems.push(format!("not UTF-8 text (invalid byte at offset {})", e.valid_up_to()));
            return report;
        }
    };
    let doc: serde_json::Value = match serde_json::from_str(text) {
        Ok(d) => d,
        Err(e) => {
            report.problems.push(format!("not valid JSON: {e}"));
            return report;
        }
    };
    let Some(obj) = doc.as_object() else {
        report.problems.push("the submission must be a JSON object with \"student\" and \"answers\"".into());
        return report;
    };
    match obj.get("student") {
        Some(serde_json::Value::String(s)) if !s.trim().is_empty() => report.student = Some(s.clone()),
        Some(_) => report.problems.push("\"student\" must be a non-empty string".into()),
        None => report.problems.push("missing \"student\"".into()),
    }
    let Some(answers) = obj.get("answers").and_then(|a| a.as_object()) else {
        report.problems.push("missing \"answers\" object (keys are exercise ids, values the answers)".into());
        return report;
    };
    for (id, value) in answers {
        let answer = match value {
            serde_json::Value::String(s) => s.clone(),
            serde_json::Value::Number(n) => n.to_string(),
            other => {
                let kind = match other {
                    serde_json::Value::Null => "null",
                    serde_json::Value::Bool(_) => "a boolean",
                    serde_json::Value::Array(_) => "an array",
                    _ => "an object",
                };
                report.entries.push(Entry {
                    id: id.clone(),
                    verdict: None,
                    problem: Some(format!("the answer is {kind}; write it as a string")),
                });
                continue;
            }
        };
        let Some(ex) = course.find(id) else {
            let similar = course.similar_ids(id);
            let hint =
                if similar.is_empty() { String::new() } else { format!(" (did you mean {}?)", similar.join(", ")) };
            report.entries.push(Entry {
                id: id.clone(),
                verdict: None,
                problem: Some(format!("no exercise with this id{hint}")),
            });
            continue;
        };
        let v = check(ex, &ex.default_params(), &answer);
        report.score += v.score;
        report.entries.push(Entry { id: id.clone(), verdict: Some(v), problem: None });
    }
    // Course order, unknown ids last, so reports read like the course.
    let position = |id: &str| course.exercises().position(|e| e.id() == id).unwrap_or(usize::MAX);
    report.entries.sort_by_key(|e| (position(&e.id), e.id.clone()));
    report.unanswered = course.exercises().map(|e| e.id().to_string()).filter(|id| !answers.contains_key(id)).collect();
    report
}

fn grade_text(r: &GradeReport) -> String {
    let mut s = format!("submission: {}\nstudent: {}\n", r.file, r.student.as_deref().unwrap_or("(unknown)"));
    for p in &r.problems {
        s.push_str(&format!("  problem: {p}\n"));
    }
    for e in &r.entries {
        match (&e.verdict, &e.problem) {
            (Some(v), _) => {
                let word = match v.verdict {
                    Outcome::Correct => "correct",
                    Outcome::Incorrect => "incorrect",
                    Outcome::Invalid => "invalid",
                };
                let note = if v.verdict == Outcome::Correct { String::new() } else { v.feedback.clone() };
                s.push_str(&format!(
                    "  {} {} {:>4.2}  {}\n",
                    fit(&e.id, 32),
                    fit(word, 9),
                    v.score,
                    fit(&note, 30).trim_end()
                ));
            }
            (None, Some(p)) => s.push_str(&format!("  {} {}  {p}\n", fit(&e.id, 32), fit("ungraded", 9))),
            (None, None) => {}
        }
    }
    if !r.unanswered.is_empty() {
        s.push_str(&format!("  unanswered: {}\n", r.unanswered.len()));
    }
    let pct = if r.max_score > 0.0 { 100.0 * r.score / r.max_score } else { 0.0 };
    s.push_str(&format!("total: {:.2} / {} ({pct:.1}%)\n", r.score, r.max_score));
    s
}

fn validate(dir: Option<&Path>, json: bool, out: Out, err: Out) -> i32 {
    let loaded = match load_course(dir) {
        Ok(l) => l,
        Err(e) => {
            let _ = writeln!(err, "lagrange: {e}");
            return USAGE;
        }
    };
    let count = loaded.course.exercises().count();
    let chapters = loaded.course.chapters.len();
    if json {
        #[derive(Serialize)]
        struct V<'a> {
            exercises: usize,
            chapters: usize,
            problems: &'a [course::Problem],
        }
        let v = V { exercises: count, chapters, problems: &loaded.problems };
        let _ = writeln!(out, "{}", serde_json::to_string_pretty(&v).unwrap_or_default());
    } else {
        for p in &loaded.problems {
            let _ = writeln!(out, "{p}");
        }
        let where_ = dir.map(|d| d.display().to_string()).unwrap_or_else(|| "bundled exercises".into());
        if loaded.problems.is_empty() {
            let _ = writeln!(out, "ok: {where_}: {count} exercises in {chapters} chapters, no problems");
        } else {
            let _ = writeln!(out, "{where_}: {} problem(s); {count} exercises load", loaded.problems.len());
        }
    }
    if loaded.problems.is_empty() { OK } else { FAILED }
}

fn plot(name: Option<&str>, params: &[String], width: usize, height: usize, unicode: bool, out: Out, err: Out) -> i32 {
    let Some(name) = name else {
        let _ = writeln!(out, "Plots (lagrange plot NAME [--param k=v] [--width W --height H] [--unicode]):");
        for p in crate::plots::PLOTS {
            let _ = writeln!(out, "\n  {:<16} {}", p.name, p.about);
            for (n, v, what) in p.params {
                let _ = writeln!(out, "      {n:<8} = {:<8} {what}", crate::answer::expr::format_number(*v));
            }
        }
        return OK;
    };
    let Some(spec) = crate::plots::find(name) else {
        let names: Vec<&str> = crate::plots::PLOTS.iter().map(|p| p.name).collect();
        let _ = writeln!(err, "lagrange: no plot '{name}'; the plots are {}", names.join(", "));
        return USAGE;
    };
    if width < 40 || height < 12 || width > 1000 || height > 500 {
        let _ = writeln!(err, "lagrange: --width must be 40..1000 and --height 12..500 (got {width}×{height})");
        return USAGE;
    }
    match spec.build_with(params) {
        Ok(p) => {
            let mode = if unicode { crate::plot::Mode::Unicode } else { crate::plot::Mode::Ascii };
            for line in crate::plot::render(&p, width, height, mode).lines {
                let _ = writeln!(out, "{line}");
            }
            OK
        }
        Err(e) => {
            let _ = writeln!(err, "lagrange: plot {name}: {e}");
            USAGE
        }
    }
}

fn list_models(out: Out) -> i32 {
    for m in references::MODELS {
        let inputs = if m.inputs.is_empty() { "-".to_string() } else { m.inputs.join(", ") };
        let _ = writeln!(out, "{}\n    inputs: {inputs}\n    {}", m.name, m.doc);
    }
    OK
}
