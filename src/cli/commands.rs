//! One function per subcommand. Each writes to the given writers and returns an exit code.

use super::args::{Cli, Command, LabArgs};
use crate::answer::{Outcome, Verdict};
use crate::course::{self, Course, Exercise, Loaded};
use crate::progress::{self, Progress, Status};
use crate::text::{clean, fit, wrap};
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
        Some(Command::Plot { name, params, width, height, unicode, results }) => {
            return plot(name.as_deref(), params, (*width, *height), (*unicode, *results), out, err);
        }
        Some(Command::Validate { dir, json, models }) => {
            let dir = dir.clone().or(cli.global.exercises.clone());
            return validate(dir.as_deref(), cli.global.no_bundled, *json, *models, out, err);
        }
        Some(Command::Completions { shell }) => return completions(*shell, out, err),
        Some(Command::Man) => return man_page(out, err),
        _ => None,
    };
    if let Some(c) = code {
        return c;
    }
    if cli.global.no_bundled && cli.global.exercises.is_none() {
        let _ = writeln!(err, "lagrange: --no-bundled needs --exercises DIR (the course to use instead)");
        return USAGE;
    }
    let loaded = match load_course(cli.global.exercises.as_deref(), cli.global.no_bundled) {
        Ok(l) => l,
        Err(e) => {
            let _ = writeln!(err, "lagrange: {}", clean(&e.clone()));
            return USAGE;
        }
    };
    if let Some(code) = refuse_broken_course(cli.command.as_ref(), &loaded, err) {
        return code;
    }
    if !loaded.problems.is_empty() && !matches!(cli.command, None | Some(Command::Study { .. })) {
        let _ = writeln!(
            err,
            "warning: {} problem(s) in the exercise files; the affected exercises are left out (run `lagrange validate` for details)",
            loaded.problems.len()
        );
    }
    let progress_path = cli.global.progress.clone().or_else(progress::default_path);
    match cli.command.unwrap_or(Command::Study { student: None, assignment: None, out: None }) {
        Command::Study { student, assignment, out: submission } => {
            let no_color = std::env::var_os("NO_COLOR").map(|v| v.to_string_lossy().into_owned());
            let colored = cli.global.color.colored(no_color.as_deref());
            let assignment_path = assignment.clone();
            let assignment = match assignment.map(|a| super::coursework::load_assignment(&a, &loaded.course, err)) {
                Some(Ok(a)) => Some(a),
                Some(Err(code)) => return code,
                None => None,
            };
            let session = crate::tui::Session {
                student: student.or(cli.global.student.clone()),
                assignment,
                assignment_path,
                submission,
                colored,
            };
            study(loaded, progress_path, session, err)
        }
        Command::List { json } => list(&loaded.course, progress_path.as_deref(), json, out),
        Command::Show { id, json } => show(&loaded.course, &id, json, out, err),
        Command::Check { id, answer, json, params, student, assignment, reveal } => {
            let how = CheckHow { student: student.as_deref(), assignment: assignment.as_deref(), reveal, json };
            check_one(&loaded.course, &id, &answer, &params, &how, out, err)
        }
        Command::Grade(g) => super::coursework::grade(&loaded.course, &g, out, err),
        Command::Stats { path, assignment, json, duplicates, jobs } => {
            super::coursework::stats(&loaded.course, &path, assignment.as_deref(), json, duplicates, jobs, out, err)
        }
        Command::Handout { assignment, student, roster, out: dir, format } => super::coursework::handout(
            &loaded.course,
            &assignment,
            student.as_deref(),
            roster.as_deref(),
            dir.as_deref(),
            format,
            out,
            err,
        ),
        Command::Submit { assignment, student, out: file } => super::coursework::submit(
            &loaded.course,
            &assignment,
            student.as_deref(),
            progress_path.as_deref(),
            file.as_deref(),
            out,
            err,
        ),
        Command::Autograder { assignment, out: zip, binary } => super::coursework::autograder(
            &loaded.course,
            &assignment,
            cli.global.exercises.as_deref(),
            cli.global.no_bundled,
            &zip,
            binary.as_deref(),
            out,
            err,
        ),
        Command::Variant { id, student, course_version, json } => {
            let version = course_version.unwrap_or_else(|| loaded.course.version.clone());
            variant(&loaded.course, &id, &student, &version, json, out, err)
        }
        Command::Lab(a) => lab(&loaded.course, &a, out, err),
        Command::Key { id, params, student, course_version, json } => {
            let version = course_version.unwrap_or_else(|| loaded.course.version.clone());
            key(&loaded.course, id.as_deref(), &params, student.as_deref(), &version, json, out, err)
        }
        Command::Validate { .. } | Command::Plot { .. } | Command::Completions { .. } | Command::Man => {
            unreachable!("handled above")
        }
    }
}

/// Graded coursework runs only on a course that loaded whole: a left-out exercise (say a
/// private one whose id collides with a bundled one) must not be graded as another. The
/// exit code when the command must not run.
fn refuse_broken_course(command: Option<&Command>, loaded: &Loaded, err: Out) -> Option<i32> {
    let coursework = match command {
        Some(Command::Grade(g)) => g.assignment.is_some(),
        Some(Command::Stats { .. } | Command::Handout { .. } | Command::Submit { .. } | Command::Autograder { .. }) => {
            true
        }
        Some(Command::Study { assignment, .. }) => assignment.is_some(),
        _ => false,
    };
    if !coursework || loaded.problems.is_empty() {
        return None;
    }
    let _ = writeln!(
        err,
        "lagrange: the course has {} problem(s), and graded coursework runs only on a course that loads whole:",
        loaded.problems.len()
    );
    for p in loaded.problems.iter().take(10) {
        let _ = writeln!(err, "  {}", clean(&p.to_string()));
    }
    if loaded.problems.len() > 10 {
        let _ = writeln!(err, "  … and {} more (`lagrange validate` lists them)", loaded.problems.len() - 10);
    }
    Some(USAGE)
}

/// The course: the bundled one, with `--exercises DIR` added to it. A folder that is a
/// course of its own (it has a `course.json` manifest), or any folder with `--no-bundled`,
/// is used instead of the bundled exercises.
pub(super) fn load_course(dir: Option<&Path>, no_bundled: bool) -> Result<Loaded, String> {
    match dir {
        Some(d) if no_bundled || d.join(course::load::MANIFEST).is_file() => course::load::load_dir(d),
        Some(d) => course::load::load_dir_over(d, &course::load::bundled_sources()),
        None => Ok(course::bundled()),
    }
}

/// Whether a folder adds to the bundled course (rather than being a course of its own).
fn adds_to_bundled(dir: Option<&Path>, no_bundled: bool) -> bool {
    dir.is_some_and(|d| !no_bundled && !d.join(course::load::MANIFEST).is_file())
}

fn study(loaded: Loaded, progress_path: Option<PathBuf>, session: crate::tui::Session, err: Out) -> i32 {
    use std::io::IsTerminal;
    if !std::io::stdin().is_terminal() || !std::io::stdout().is_terminal() {
        let _ = writeln!(
            err,
            "lagrange: the study TUI needs a terminal; for scripts use `lagrange list`, `show`, `check` or `grade` (see --help)"
        );
        return USAGE;
    }
    match crate::tui::run(loaded, progress_path, session) {
        Ok(()) => OK,
        Err(e) => {
            let _ = writeln!(err, "lagrange: {}", clean(&e.to_string()));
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
    let _ = writeln!(err, "lagrange: no exercise with id '{}'; {hint}", clean(id));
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
    path.map(progress::peek).unwrap_or_default()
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
                kind: e.kind().name(),
                status: progress.status(e.id()),
            })
            .collect();
        let _ = writeln!(out, "{}", crate::json::to_string(&rows));
        return OK;
    }
    for ch in &course.chapters {
        let solved = ch.exercises.iter().filter(|e| progress.status(e.id()) == Status::Solved).count();
        let _ = writeln!(
            out,
            "{} · {} ({solved}/{} solved)",
            crate::course::chapter_label(&ch.number),
            ch.title,
            ch.exercises.len()
        );
        for e in &ch.exercises {
            let _ = writeln!(
                out,
                "  {} {} {} {}",
                fit(e.id(), 32),
                fit(e.kind().name(), 11),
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
    /// Declared dimensions of the variables (`"L T^-2"`), by name.
    variable_dimensions: std::collections::BTreeMap<String, String>,
    /// The answer's dimension, one per component when they differ; null when none is
    /// declared.
    answer_dimension: Option<Vec<crate::expr::Dim>>,
    /// Set when the exercise is written in units where a combination is 1.
    natural_units: Option<&'a str>,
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
            kind: ex.kind().name(),
            format: ex.format_text(),
            params: ex.spec.params.iter().map(|p| (p.name.clone(), p.default)).collect(),
            variables: ex.spec.variables.iter().map(|v| v.name.clone()).collect(),
            variable_dimensions: ex
                .spec
                .variables
                .iter()
                .filter_map(|v| {
                    Some((v.name.clone(), crate::expr::Dim::parse(v.dimension.as_deref()?).ok()?.to_string()))
                })
                .collect(),
            answer_dimension: ex.dimensions.as_ref().map(|d| d.answer.clone()).filter(|a| !a.is_empty()),
            natural_units: ex.spec.natural_units.as_deref(),
            hints: ex.spec.hints.len(),
        };
        let _ = writeln!(out, "{}", crate::json::to_string(&j));
        return OK;
    }
    let _ = write!(out, "{}", show_text(course, ex));
    OK
}

/// The plain-text form of an exercise with its default parameters.
pub fn show_text(course: &Course, ex: &Exercise) -> String {
    show_text_with(course, ex, &ex.default_params())
}

/// The plain-text form of an exercise with the given parameter values.
pub fn show_text_with(course: &Course, ex: &Exercise, params: &[f64]) -> String {
    let params = params.to_vec();
    let chapter_title = course.chapters.iter().find(|c| c.number == ex.chapter).map_or("", |c| c.title.as_str());
    let mut s = format!(
        "{} · {}\n{} · {}\n\n",
        ex.id(),
        ex.spec.title,
        crate::course::chapter_label(&ex.chapter),
        chapter_title
    );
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
    let options = ex.kind().options();
    if !options.is_empty() {
        s.push_str("Options:\n");
        for o in options {
            s.push_str(&format!("  {}  {}\n", o.key, o.label));
        }
    }
    if let Some(units) = &ex.spec.natural_units {
        s.push_str(&format!("Units: {units} (dimensions are not checked)\n"));
    }
    match ex.dimensions.as_ref().map(|d| d.answer.as_slice()) {
        Some([one]) => s.push_str(&format!("Answer ({}, {} [{one}]): ", ex.kind().name(), one.describe())),
        Some(each) if !each.is_empty() => {
            let dims: Vec<String> = each.iter().map(ToString::to_string).collect();
            s.push_str(&format!("Answer ({}, dimensions [{}]): ", ex.kind().name(), dims.join("], [")));
        }
        _ => s.push_str(&format!("Answer ({}): ", ex.kind().name())),
    }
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
            return Err(format!("--param takes NAME=VALUE, got '{}'", clean(o)));
        };
        let names: Vec<&str> = ex.spec.params.iter().map(|p| p.name.as_str()).collect();
        let Some(i) = names.iter().position(|n| *n == name.trim()) else {
            let known =
                if names.is_empty() { "it has none".to_string() } else { format!("it has {}", names.join(", ")) };
            return Err(format!("exercise {} has no parameter '{}'; {known}", ex.id(), clean(name.trim())));
        };
        let v: f64 =
            value.trim().parse().map_err(|_| format!("--param {}: '{}' is not a number", clean(name), clean(value)))?;
        let [lo, hi] = ex.spec.params[i].range;
        if !(lo..=hi).contains(&v) {
            let n = crate::numbers::format_number;
            return Err(format!(
                "--param {}={} is outside the allowed range [{}, {}]",
                clean(name.trim()),
                n(v),
                n(lo),
                n(hi)
            ));
        }
        params[i] = v;
    }
    Ok(params)
}

/// `base` (a student's variant, or the defaults) with the `--param` overrides on top.
fn with_overrides(ex: &Exercise, base: Vec<f64>, overrides: &[String]) -> Result<Vec<f64>, String> {
    if overrides.is_empty() {
        return Ok(base);
    }
    let mut p = apply_params(ex, overrides)?;
    for (i, spec) in ex.spec.params.iter().enumerate() {
        if !overrides.iter().any(|o| o.split_once('=').is_some_and(|(n, _)| n.trim() == spec.name)) {
            p[i] = base[i];
        }
    }
    Ok(p)
}

/// The human-readable report of one verdict.
pub fn verdict_text(v: &Verdict) -> String {
    let word = match v.verdict {
        Outcome::Correct => "correct",
        Outcome::Incorrect => "incorrect",
        Outcome::Invalid => "invalid",
    };
    // Everything printed is cleaned: a verdict echoes parts of the answer.
    let mut s = format!("{word}: {}\n", v.id);
    if let Some(p) = &v.parsed {
        s.push_str(&format!("  read as: {}\n", clean(p)));
    }
    if let Some(e) = &v.error {
        for line in e.display.lines() {
            s.push_str(&format!("  {}\n", clean(line)));
        }
    } else {
        for line in wrap(&v.feedback, 76) {
            s.push_str(&format!("  {}\n", clean(&line)));
        }
    }
    if v.verdict == Outcome::Incorrect && v.score > 0.0 {
        s.push_str(&format!("  partial credit: {:.0}%\n", v.score * 100.0));
    }
    s
}

/// How `check` judges and what it shows.
struct CheckHow<'a> {
    student: Option<&'a str>,
    assignment: Option<&'a Path>,
    reveal: bool,
    json: bool,
}

fn check_one(course: &Course, id: &str, answer: &str, overrides: &[String], how: &CheckHow, out: Out, err: Out) -> i32 {
    let Some(ex) = course.find(id) else { return unknown_id(course, id, err) };
    let assignment = match how.assignment.map(|a| super::coursework::load_assignment(a, course, err)).transpose() {
        Ok(a) => a,
        Err(code) => return code,
    };
    if let Some(a) = &assignment
        && a.position(ex.id()).is_none()
    {
        let _ = writeln!(err, "lagrange: {} is not part of the assignment {} ({})", ex.id(), a.id, a.title);
        return USAGE;
    }
    if how.student.is_some_and(|s| s.trim().is_empty()) {
        let _ = writeln!(err, "lagrange: --student must not be empty");
        return USAGE;
    }
    let version = assignment.as_ref().map_or(course.version.as_str(), |a| a.course_version.as_str());
    let base = match how.student {
        Some(s) => crate::course::variant::params_for(ex, version, s),
        None => ex.default_params(),
    };
    let params = match with_overrides(ex, base, overrides) {
        Ok(p) => p,
        Err(e) => {
            let _ = writeln!(err, "lagrange: {}", clean(&e.clone()));
            return USAGE;
        }
    };
    let disclosure = if how.reveal {
        crate::answer::Disclosure::Values
    } else if let Some(a) = &assignment {
        a.reveal.disclosure(ex.value_answer())
    } else {
        crate::answer::message::study_disclosure(ex.value_answer(), false)
    };
    let v = crate::course::check_with(ex, &params, answer, disclosure);
    let json = how.json;
    if json {
        let _ = writeln!(out, "{}", crate::json::to_string(&v));
    } else {
        let _ = write!(out, "{}", verdict_text(&v));
    }
    match v.verdict {
        Outcome::Correct => OK,
        Outcome::Incorrect => FAILED,
        Outcome::Invalid => USAGE,
    }
}

fn variant(course: &Course, id: &str, student: &str, version: &str, json: bool, out: Out, err: Out) -> i32 {
    let Some(ex) = course.find(id) else { return unknown_id(course, id, err) };
    if student.trim().is_empty() {
        let _ = writeln!(err, "lagrange: --student must not be empty");
        return USAGE;
    }
    let params = crate::course::variant::params_for(ex, version, student);
    let seed = format!("{:016x}", crate::course::variant::seed(version, student, ex.id()));
    if json {
        #[derive(Serialize)]
        struct V<'a> {
            id: &'a str,
            student: &'a str,
            course_version: &'a str,
            seed: String,
            params: crate::answer::Named,
            prompt: String,
        }
        let v = V {
            id: ex.id(),
            student: student.trim(),
            course_version: version,
            seed,
            params: crate::answer::Named { names: ex.param_names(), values: params.clone() },
            prompt: ex.prompt_text(&params),
        };
        let _ = writeln!(out, "{}", crate::json::to_string(&v));
        return OK;
    }
    let _ = writeln!(out, "student: {} · course version {} · seed {seed}", clean(student.trim()), clean(version));
    if !ex.spec.params.is_empty() {
        let p: Vec<String> = ex
            .spec
            .params
            .iter()
            .zip(&params)
            .map(|(s, v)| format!("{} = {}", s.name, crate::numbers::format_number(*v)))
            .collect();
        let _ = writeln!(out, "parameters: {}", p.join(", "));
    } else {
        let _ = writeln!(out, "parameters: none (every student gets the same exercise)");
    }
    let _ = writeln!(out);
    let _ = write!(out, "{}", show_text_with(course, ex, &params));
    OK
}

/// Loads a course and runs every check: the loader's, then the semantic ones (references
/// at the samples, variants, examples) and the plot links.
/// With a folder that adds to the bundled course, only its own exercises get the semantic
/// checks (the bundled ones are checked by the test suite).
pub fn validated(dir: Option<&Path>, no_bundled: bool) -> Result<Loaded, String> {
    let mut loaded = load_course(dir, no_bundled)?;
    let own = |ex: &Exercise| !adds_to_bundled(dir, no_bundled) || ex.layer > 0;
    // A shared system's dimension problem is reported once, at the first exercise using it.
    let mut seen_system_problems = std::collections::HashSet::new();
    for ex in loaded.course.exercises().filter(|e| own(e)) {
        for message in course::load::check_semantics(ex, &loaded.course.version) {
            if message.starts_with("system ") && !seen_system_problems.insert(message.clone()) {
                continue;
            }
            loaded.problems.push(course::Problem {
                file: ex.source.clone(),
                exercise: Some(ex.id().to_string()),
                message,
            });
        }
    }
    loaded.problems.extend(crate::plots::check_links(&loaded.course));
    for e in loaded.course.systems.check_all() {
        loaded.problems.push(course::Problem { file: "systems".into(), exercise: None, message: e.to_string() });
    }
    Ok(loaded)
}

fn validate(dir: Option<&Path>, no_bundled: bool, json: bool, models: bool, out: Out, err: Out) -> i32 {
    if models {
        return match load_course(dir, no_bundled) {
            Ok(l) => list_models(&l.course, out),
            Err(e) => {
                let _ = writeln!(err, "lagrange: {}", clean(&e));
                USAGE
            }
        };
    }
    let loaded = match validated(dir, no_bundled) {
        Ok(l) => l,
        Err(e) => {
            let _ = writeln!(err, "lagrange: {}", clean(&e.clone()));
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
        let _ = writeln!(out, "{}", crate::json::to_string(&v));
    } else {
        for p in &loaded.problems {
            let _ = writeln!(out, "{}", clean(&p.to_string()));
        }
        let where_ = dir.map_or_else(|| "bundled exercises".into(), |d| d.display().to_string());
        let d = course::dimensions::coverage(loaded.course.exercises());
        if d.formula_exercises > 0 {
            let _ = writeln!(
                out,
                "dimensions: {} of {} formula exercises declare every symbol's and the answer's ({:.0} %); {} in natural units",
                d.declared,
                d.formula_exercises,
                100.0 * d.declared as f64 / d.formula_exercises as f64,
                d.natural_units
            );
        }
        if loaded.problems.is_empty() {
            let plural = |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
            let _ = writeln!(
                out,
                "ok: {where_}: {} in {}, no problems",
                plural(count, "exercise", "exercises"),
                plural(chapters, "chapter", "chapters")
            );
        } else {
            let _ = writeln!(out, "{where_}: {} problem(s); {count} exercises load", loaded.problems.len());
        }
    }
    if loaded.problems.is_empty() { OK } else { FAILED }
}

/// The completion script clap_complete generates from the command definitions, so it can
/// never disagree with the parser.
fn completions(shell: clap_complete::Shell, out: Out, err: Out) -> i32 {
    use clap_complete::Generator;
    let mut cmd = <Cli as clap::CommandFactory>::command();
    cmd.set_bin_name("lagrange");
    cmd.build();
    written(shell.try_generate(&cmd, out), "the completion script", err)
}

/// The man page clap_mangen renders from the same definitions (subcommands as sections).
fn man_page(out: Out, err: Out) -> i32 {
    let cmd = <Cli as clap::CommandFactory>::command();
    written(clap_mangen::Man::new(cmd).render(out), "the man page", err)
}

/// The exit code of writing `what`: a reader that stopped early (`| head`) is no error.
fn written(result: std::io::Result<()>, what: &str, err: Out) -> i32 {
    match result {
        Ok(()) => OK,
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => OK,
        Err(e) => {
            let _ = writeln!(err, "lagrange: could not write {what}: {e}");
            FAILED
        }
    }
}

/// `lagrange plot`: `(unicode, results)` are the flags of the same names.
fn plot(
    name: Option<&str>,
    params: &[String],
    (width, height): (usize, usize),
    (unicode, results): (bool, bool),
    out: Out,
    err: Out,
) -> i32 {
    let Some(name) = name else {
        // Plain ASCII like the plots themselves, unless --unicode.
        let text = |s: &str| if unicode { s.to_string() } else { crate::plot::ascii::to_ascii(s) };
        let _ =
            writeln!(out, "Plots (lagrange plot NAME [--param k=v] [--width W --height H] [--unicode] [--results]):");
        for p in crate::plots::all() {
            let _ = writeln!(out, "\n  {:<16} {}", p.name, text(p.about));
            for (n, v, what) in p.params {
                let _ = writeln!(out, "      {n:<8} = {:<8} {}", crate::numbers::format_number(*v), text(what));
            }
        }
        return OK;
    };
    let Some(spec) = crate::plots::find(name) else {
        let names: Vec<&str> = crate::plots::all().map(|p| p.name).collect();
        let _ = writeln!(err, "lagrange: no plot '{}'; the plots are {}", clean(name), names.join(", "));
        return USAGE;
    };
    if width < 40 || height < 12 || width > 1000 || height > 500 {
        let _ = writeln!(err, "lagrange: --width must be 40..1000 and --height 12..500 (got {width}x{height})");
        return USAGE;
    }
    match spec.build_with(params, results) {
        Ok(p) => {
            let mode = if unicode { crate::plot::Mode::Unicode } else { crate::plot::Mode::Ascii };
            for line in crate::plot::render(&p, width, height, mode).lines {
                let _ = writeln!(out, "{line}");
            }
            OK
        }
        Err(e) => {
            let _ = writeln!(err, "lagrange: plot {name}: {}", clean(&e.to_string()));
            USAGE
        }
    }
}

fn list_models(course: &Course, out: Out) -> i32 {
    let _ = writeln!(out, "Operators (\"model\": {{\"op\": …}} in an exercise; bind slots with \"bind\"):");
    for (name, doc) in crate::models::OPERATORS {
        let _ = writeln!(out, "  {name}\n      {doc}");
    }
    let _ = writeln!(out, "\nSystems (systems.json), for the operators that take \"system\":");
    for s in course.systems.names().filter_map(|n| course.systems.get(n).ok()) {
        let params: Vec<&str> = s.params.iter().map(|p| p.name.as_str()).collect();
        let eq: Vec<&str> = s.equilibria.iter().map(|e| e.name.as_str()).collect();
        let _ = writeln!(
            out,
            "  {}: {}\n      coordinates {}; parameters {}; equilibria {}",
            s.name,
            s.title,
            s.coords.join(", "),
            if params.is_empty() { "none".to_string() } else { params.join(", ") },
            if eq.is_empty() { "none".to_string() } else { eq.join(", ") }
        );
    }
    OK
}

fn lab(course: &Course, a: &LabArgs, out: Out, err: Out) -> i32 {
    use crate::lab::{self, Request};
    if a.list {
        let _ = writeln!(out, "Presets (lagrange lab NAME):");
        for line in lab::preset_lines(&course.systems) {
            let _ = writeln!(out, "  {line}");
        }
        return OK;
    }
    let fail = |err: Out, e: &dyn std::fmt::Display| {
        for line in e.to_string().lines() {
            let _ = writeln!(err, "lagrange: {}", clean(line));
        }
        USAGE
    };
    let mut params = Vec::new();
    for p in &a.params {
        match lab::assignments(p) {
            Ok(mut v) => params.append(&mut v),
            Err(e) => return fail(err, &e),
        }
    }
    let parse = |s: &Option<String>| s.as_deref().map(lab::assignments).transpose();
    let (state, equilibrium) = match (parse(&a.state), parse(&a.equilibrium)) {
        (Ok(s), Ok(e)) => (s.unwrap_or_default(), e),
        (Err(e), _) | (_, Err(e)) => return fail(err, &e),
    };
    if let Some(t) = a.evolve
        && !(t.is_finite() && (0.0..=1e6).contains(&t))
    {
        return fail(err, &format!("--evolve {} must be a time from 0 to 10⁶", crate::numbers::format_number(t)));
    }
    let req = Request {
        preset: a.preset.clone(),
        lagrangian: a.lagrangian.clone(),
        hamiltonian: a.hamiltonian.clone(),
        coords: a.coords.clone(),
        params,
        state,
        equilibrium,
        evolve: a.evolve,
        front: lab::Front::Cli,
        dims: match a
            .dims
            .iter()
            .map(|d| {
                d.split_once('=')
                    .map(|(n, v)| (n.trim().to_string(), v.trim().to_string()))
                    .ok_or_else(|| format!("--dim {}: write NAME=DIMENSION, e.g. --dim 'g=L T^-2'", clean(d)))
            })
            .collect::<Result<Vec<_>, _>>()
        {
            Ok(d) => d,
            Err(e) => return fail(err, &e),
        },
    };
    let analysis = match lab::prepare(&course.systems, &req).and_then(|l| analyse_showing_progress(l, &req)) {
        Ok(x) => x,
        Err(e) => return fail(err, &e),
    };
    // The static analysis stands when the integration stopped; the exit code says it did.
    let code = match &analysis.evolution {
        Some(Err(stop)) => {
            let _ = writeln!(err, "lagrange: the integration stopped: {}", clean(&stop.reason));
            USAGE
        }
        _ => OK,
    };
    if a.json {
        let _ = writeln!(out, "{}", crate::json::to_string(&analysis.json()));
        return code;
    }
    for line in analysis.text() {
        // Wrap long lines, keeping their indentation.
        let body = line.trim_start();
        let indent = " ".repeat(line.len() - body.len());
        for w in wrap(body, 100 - indent.len()) {
            let _ = writeln!(out, "{indent}{}", clean(&w));
        }
    }
    if a.plot {
        match analysis.plot().map(|p| p.check().map(|()| p)) {
            Some(Ok(p)) => {
                let _ = writeln!(out);
                for line in crate::plot::render(&p, 80, 24, crate::plot::Mode::Ascii).lines {
                    let _ = writeln!(out, "{line}");
                }
            }
            Some(Err(why)) => return fail(err, &format!("--plot: {why}")),
            None if a.evolve.is_some() => {
                let _ = writeln!(err, "lagrange: --plot draws a finished integration; this one stopped");
            }
            None => {
                let _ = writeln!(err, "lagrange: --plot draws an integration: add --evolve T");
            }
        }
    }
    code
}

/// Runs the analysis on a worker thread; when it takes longer than half a second and
/// stderr is a terminal, shows the fraction done on stderr, updated in place (stdout and
/// JSON stay clean). Ctrl-C ends the process as usual, so a long integration can be
/// cancelled.
fn analyse_showing_progress(
    lab: crate::lab::Lab,
    req: &crate::lab::Request,
) -> Result<crate::lab::Analysis, crate::lab::LabError> {
    use std::io::IsTerminal;
    use std::time::{Duration, Instant};
    let control = crate::lab::Control::default();
    let start = Instant::now();
    let show = std::io::stderr().is_terminal();
    std::thread::scope(|scope| {
        let worker = scope.spawn(|| crate::lab::analyse_with(lab, req, &control));
        let mut shown = String::new();
        while !worker.is_finished() {
            std::thread::sleep(Duration::from_millis(50));
            if show && start.elapsed() > Duration::from_millis(500) {
                let done = control.fraction();
                let eta = if done > 0.0 { start.elapsed().as_secs_f64() * (1.0 / done - 1.0) } else { f64::NAN };
                let eta = if eta.is_finite() { format!(", about {:.0} s to go", eta.ceil()) } else { String::new() };
                let line = format!("lagrange: integrating… {:>3.0}%{eta} (Ctrl-C stops)", 100.0 * done);
                if line != shown {
                    eprint!("\r{line:<60}");
                    shown = line;
                }
            }
        }
        if !shown.is_empty() {
            eprint!("\r{}\r", " ".repeat(60));
        }
        worker.join().unwrap_or_else(|_| Err(crate::lab::LabError::Input("the analysis failed unexpectedly".into())))
    })
}

/// One exercise's key: the reference for its parameters.
#[derive(Serialize)]
struct KeyEntry<'a> {
    id: &'a str,
    params: crate::answer::Named,
    kind: &'static str,
    reference: KeyReference,
    #[serde(skip)]
    solution_end: String,
}

/// A value, a choice key, or the reference at the sample points.
#[derive(Serialize)]
#[serde(untagged)]
enum KeyReference {
    Numbers(Vec<crate::numbers::Num>),
    Choice(String),
    Samples { samples: Vec<KeySample> },
    Unavailable { error: String },
}

#[derive(Serialize)]
struct KeySample {
    point: crate::answer::Named,
    value: Vec<crate::numbers::Num>,
}

fn key_entry<'a>(ex: &'a Exercise, params: Vec<f64>) -> KeyEntry<'a> {
    use crate::models::Value;
    use crate::numbers::Num;
    let reference = match crate::course::sampling::samples(ex, &params) {
        Err(e) => KeyReference::Unavailable { error: e.to_string() },
        Ok(s) if ex.spec.variables.is_empty() && !matches!(ex.kind().plan(), crate::answer::Plan::Assignments(_)) => {
            match s.references.first() {
                Some(Value::Choice(k)) => KeyReference::Choice(k.clone()),
                Some(Value::Numbers(v)) => KeyReference::Numbers(v.iter().map(|x| Num(*x)).collect()),
                None => KeyReference::Unavailable { error: "no reference".into() },
            }
        }
        Ok(s) => KeyReference::Samples {
            samples: s
                .points
                .iter()
                .zip(&s.references)
                .map(|(p, r)| KeySample {
                    point: crate::answer::Named { names: ex.point_names(), values: p.clone() },
                    value: r.numbers().iter().map(|x| Num(*x)).collect(),
                })
                .collect(),
        },
    };
    let solution = ex.solution_text(&params);
    let solution_end = solution.lines().rev().find(|l| !l.trim().is_empty()).unwrap_or("").trim().to_string();
    KeyEntry {
        id: ex.id(),
        params: crate::answer::Named { names: ex.param_names(), values: params },
        kind: ex.kind().name(),
        reference,
        solution_end,
    }
}

/// A key value to 10 significant figures (the JSON keeps every digit).
fn key_number(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || !(1e-4..1e9).contains(&x.abs()) {
        return crate::numbers::format_number(if x.is_finite() && x != 0.0 { (x * 1e10).round() / 1e10 } else { x });
    }
    let decimals = (9 - x.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
}

fn key_text(e: &KeyEntry, title: &str) -> String {
    let format_number = key_number;
    let mut s = format!("{} · {}\n", e.id, clean(title));
    let named = |n: &crate::answer::Named| {
        n.names
            .iter()
            .zip(&n.values)
            .map(|(k, v)| format!("{k} = {}", format_number(*v)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if !e.params.values.is_empty() {
        s.push_str(&format!("  parameters: {}\n", named(&e.params)));
    }
    let values = |v: &[crate::numbers::Num]| v.iter().map(|x| format_number(x.0)).collect::<Vec<_>>().join(", ");
    match &e.reference {
        KeyReference::Numbers(v) => s.push_str(&format!("  {}: {}\n", e.kind, values(v))),
        KeyReference::Choice(k) => s.push_str(&format!("  choice: {k}\n")),
        KeyReference::Unavailable { error } => s.push_str(&format!("  no reference: {}\n", clean(error))),
        KeyReference::Samples { samples } => {
            s.push_str(&format!("  {} at the {} sample points:\n", e.kind, samples.len()));
            for p in samples {
                s.push_str(&format!("    {}  →  {}\n", named(&p.point), values(&p.value)));
            }
        }
    }
    if matches!(e.reference, KeyReference::Samples { .. }) && !e.solution_end.is_empty() {
        for line in wrap(&format!("solution: {}", e.solution_end), 76) {
            s.push_str(&format!("  {}\n", clean(&line)));
        }
    }
    s
}

#[allow(clippy::too_many_arguments)]
fn key(
    course: &Course,
    id: Option<&str>,
    overrides: &[String],
    student: Option<&str>,
    version: &str,
    json: bool,
    out: Out,
    err: Out,
) -> i32 {
    if student.is_some_and(|s| s.trim().is_empty()) {
        let _ = writeln!(err, "lagrange: --student must not be empty");
        return USAGE;
    }
    let exercises: Vec<&Exercise> = match id {
        Some(id) => match course.find(id) {
            Some(ex) => vec![ex],
            None => return unknown_id(course, id, err),
        },
        None if !overrides.is_empty() => {
            let _ = writeln!(err, "lagrange: --param needs an exercise id (parameters differ between exercises)");
            return USAGE;
        }
        None => course.exercises().collect(),
    };
    let mut entries = Vec::new();
    for ex in exercises {
        let base = match student {
            Some(s) => crate::course::variant::params_for(ex, version, s.trim()),
            None => ex.default_params(),
        };
        let params = match with_overrides(ex, base, overrides) {
            Ok(p) => p,
            Err(e) => {
                let _ = writeln!(err, "lagrange: {e}");
                return USAGE;
            }
        };
        entries.push((key_entry(ex, params), ex.spec.title.as_str()));
    }
    if json {
        let list: Vec<&KeyEntry> = entries.iter().map(|(e, _)| e).collect();
        let text = if id.is_some() { crate::json::to_string(list[0]) } else { crate::json::to_string(&list) };
        let _ = writeln!(out, "{text}");
    } else {
        let blocks: Vec<String> = entries.iter().map(|(e, t)| key_text(e, t)).collect();
        let _ = write!(out, "{}", blocks.join("\n"));
    }
    let failed = entries.iter().any(|(e, _)| matches!(e.reference, KeyReference::Unavailable { .. }));
    if failed { FAILED } else { OK }
}
