//! One function per subcommand. Each writes to the given writers and returns an exit code.

use super::args::{Cli, Command, GradeArgs, LabArgs};
use crate::answer::{Outcome, Verdict};
use crate::course::{self, Course, Exercise, Loaded, check};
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
        Some(Command::Plot { name, params, width, height, unicode }) => {
            return plot(name.as_deref(), params, *width, *height, *unicode, out, err);
        }
        Some(Command::Validate { dir, json, models }) => {
            let dir = dir.clone().or(cli.global.exercises.clone());
            return validate(dir.as_deref(), *json, *models, out, err);
        }
        Some(Command::Completions { shell }) => return completions(*shell, out, err),
        Some(Command::Man) => return man_page(out, err),
        _ => None,
    };
    if let Some(c) = code {
        return c;
    }
    let loaded = match load_course(cli.global.exercises.as_deref()) {
        Ok(l) => l,
        Err(e) => {
            let _ = writeln!(err, "lagrange: {}", clean(&e.clone()));
            return USAGE;
        }
    };
    if !loaded.problems.is_empty() && !matches!(cli.command, None | Some(Command::Study { .. })) {
        let _ = writeln!(
            err,
            "warning: {} problem(s) in the exercise files; the affected exercises are left out (run `lagrange validate` for details)",
            loaded.problems.len()
        );
    }
    let progress_path = cli.global.progress.clone().or_else(progress::default_path);
    match cli.command.unwrap_or(Command::Study { student: None }) {
        Command::Study { student } => {
            let no_color = std::env::var_os("NO_COLOR").map(|v| v.to_string_lossy().into_owned());
            let colored = cli.global.color.colored(no_color.as_deref());
            study(loaded, progress_path, student.or(cli.global.student.clone()), colored, err)
        }
        Command::List { json } => list(&loaded.course, progress_path.as_deref(), json, out),
        Command::Show { id, json } => show(&loaded.course, &id, json, out, err),
        Command::Check { id, answer, json, params } => check_one(&loaded.course, &id, &answer, &params, json, out, err),
        Command::Grade(g) => grade(&loaded.course, &g, out, err),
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

fn load_course(dir: Option<&Path>) -> Result<Loaded, String> {
    match dir {
        Some(d) => course::load::load_dir(d),
        None => Ok(course::bundled()),
    }
}

fn study(loaded: Loaded, progress_path: Option<PathBuf>, student: Option<String>, colored: bool, err: Out) -> i32 {
    use std::io::IsTerminal;
    if !std::io::stdin().is_terminal() || !std::io::stdout().is_terminal() {
        let _ = writeln!(
            err,
            "lagrange: the study TUI needs a terminal; for scripts use `lagrange list`, `show`, `check` or `grade` (see --help)"
        );
        return USAGE;
    }
    match crate::tui::run(loaded, progress_path, student, crate::tui::theme::Theme::new(colored)) {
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
        let _ = writeln!(out, "{}", serde_json::to_string_pretty(&rows).unwrap_or_default());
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
            hints: ex.spec.hints.len(),
        };
        let _ = writeln!(out, "{}", serde_json::to_string_pretty(&j).unwrap_or_default());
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
    s.push_str(&format!("Answer ({}): ", ex.kind().name()));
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

fn check_one(course: &Course, id: &str, answer: &str, overrides: &[String], json: bool, out: Out, err: Out) -> i32 {
    let Some(ex) = course.find(id) else { return unknown_id(course, id, err) };
    let params = match apply_params(ex, overrides) {
        Ok(p) => p,
        Err(e) => {
            let _ = writeln!(err, "lagrange: {}", clean(&e.clone()));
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

fn grade(course: &Course, g: &GradeArgs, out: Out, err: Out) -> i32 {
    let files = match crate::grade::submission_files(&g.path) {
        Ok(f) => f,
        Err(e) => {
            let _ = writeln!(err, "lagrange: {}", clean(&e.clone()));
            return USAGE;
        }
    };
    if files.is_empty() {
        let _ = writeln!(err, "lagrange: no submission files (*.json) in {}", clean(&g.path.display().to_string()));
        return USAGE;
    }
    if g.format == crate::grade::report::Format::Gradescope && !g.json && files.len() != 1 {
        let _ = writeln!(
            err,
            "lagrange: --format gradescope writes the results.json of one submission; {} holds {} (grade each file, or use --format json)",
            clean(&g.path.display().to_string()),
            files.len()
        );
        return USAGE;
    }
    if let Some(out_path) = &g.output
        && let Some(why) = overwrites_graded(&g.path, out_path, &files)
    {
        let _ = writeln!(err, "lagrange: refusing to write the report to {}: {why}", out_path.display());
        return USAGE;
    }
    let jobs = g.jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, std::num::NonZero::get));
    let report = crate::grade::grade_files(course, &files, jobs);
    let format = if g.json { crate::grade::report::Format::Json } else { g.format };
    let text = crate::grade::report::render(&report, format);
    match &g.output {
        Some(path) => {
            if let Err(e) = std::fs::write(path, &text) {
                let _ = writeln!(err, "lagrange: cannot write {}: {e}", path.display());
                return USAGE;
            }
        }
        None => {
            let _ = write!(out, "{text}");
        }
    }
    let ungraded = report.students.iter().filter(|s| s.has_ungraded()).count();
    if ungraded > 0 {
        let _ =
            writeln!(err, "lagrange: {ungraded} submission(s) had entries that could not be graded (see the report)");
        return FAILED;
    }
    if let Some(min) = g.fail_under {
        let below: Vec<String> = report
            .students
            .iter()
            .filter(|s| s.percent < min)
            .map(|s| format!("{} ({:.1}%)", clean(s.student.as_deref().unwrap_or(&s.file)), s.percent))
            .collect();
        if !below.is_empty() {
            let _ = writeln!(err, "lagrange: below {min}%: {}", below.join(", "));
            return FAILED;
        }
    }
    OK
}

/// Why writing the report to `output` would clobber what is being graded, if it would: a
/// submission itself, or any file inside the graded folder (the next run would read it).
fn overwrites_graded(graded: &Path, output: &Path, files: &[PathBuf]) -> Option<String> {
    // The output may not exist yet: resolve its folder, then add the name.
    let resolved = std::fs::canonicalize(output).ok().or_else(|| {
        let parent = output.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        Some(std::fs::canonicalize(parent).ok()?.join(output.file_name()?))
    })?;
    let graded = std::fs::canonicalize(graded).ok()?;
    if graded.is_dir() && resolved.starts_with(&graded) {
        return Some(format!("it is inside the folder being graded ({}); write it elsewhere", graded.display()));
    }
    files
        .iter()
        .filter_map(|f| std::fs::canonicalize(f).ok())
        .any(|f| f == resolved)
        .then(|| "it is a submission being graded".to_string())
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
        let _ = writeln!(out, "{}", serde_json::to_string_pretty(&v).unwrap_or_default());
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
pub fn validated(dir: Option<&Path>) -> Result<Loaded, String> {
    let mut loaded = load_course(dir)?;
    for ex in loaded.course.exercises() {
        for message in course::load::check_semantics(ex, &loaded.course.version) {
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

fn validate(dir: Option<&Path>, json: bool, models: bool, out: Out, err: Out) -> i32 {
    if models {
        return match load_course(dir) {
            Ok(l) => list_models(&l.course, out),
            Err(e) => {
                let _ = writeln!(err, "lagrange: {}", clean(&e));
                USAGE
            }
        };
    }
    let loaded = match validated(dir) {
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
        let _ = writeln!(out, "{}", serde_json::to_string_pretty(&v).unwrap_or_default());
    } else {
        for p in &loaded.problems {
            let _ = writeln!(out, "{}", clean(&p.to_string()));
        }
        let where_ = dir.map_or_else(|| "bundled exercises".into(), |d| d.display().to_string());
        if loaded.problems.is_empty() {
            let _ = writeln!(out, "ok: {where_}: {count} exercises in {chapters} chapters, no problems");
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

fn plot(name: Option<&str>, params: &[String], width: usize, height: usize, unicode: bool, out: Out, err: Out) -> i32 {
    let Some(name) = name else {
        // Plain ASCII like the plots themselves, unless --unicode.
        let text = |s: &str| if unicode { s.to_string() } else { crate::plot::ascii::to_ascii(s) };
        let _ = writeln!(out, "Plots (lagrange plot NAME [--param k=v] [--width W --height H] [--unicode]):");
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
    match spec.build_with(params) {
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
        return fail(err, &format!("--evolve {t} must be a time from 0 to 10⁶"));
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
    };
    let analysis = match lab::prepare(&course.systems, &req).and_then(|l| lab::analyse(l, &req)) {
        Ok(x) => x,
        Err(e) => return fail(err, &e),
    };
    if a.json {
        let _ = writeln!(out, "{}", serde_json::to_string_pretty(&analysis.json()).unwrap_or_default());
        return OK;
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
        match analysis.plot() {
            Some(p) => {
                let _ = writeln!(out);
                for line in crate::plot::render(&p, 80, 24, crate::plot::Mode::Ascii).lines {
                    let _ = writeln!(out, "{line}");
                }
            }
            None => {
                let _ = writeln!(err, "lagrange: --plot draws an integration: add --evolve T");
            }
        }
    }
    OK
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
        let params = if overrides.is_empty() {
            base
        } else {
            match apply_params(ex, overrides) {
                Ok(mut p) => {
                    // Overrides on top of the student's variant.
                    for (i, spec) in ex.spec.params.iter().enumerate() {
                        if !overrides.iter().any(|o| o.split_once('=').is_some_and(|(n, _)| n.trim() == spec.name)) {
                            p[i] = base[i];
                        }
                    }
                    p
                }
                Err(e) => {
                    let _ = writeln!(err, "lagrange: {e}");
                    return USAGE;
                }
            }
        };
        entries.push((key_entry(ex, params), ex.spec.title.as_str()));
    }
    if json {
        let list: Vec<&KeyEntry> = entries.iter().map(|(e, _)| e).collect();
        let text =
            if id.is_some() { serde_json::to_string_pretty(list[0]) } else { serde_json::to_string_pretty(&list) };
        let _ = writeln!(out, "{}", text.unwrap_or_default());
    } else {
        let blocks: Vec<String> = entries.iter().map(|(e, t)| key_text(e, t)).collect();
        let _ = write!(out, "{}", blocks.join("\n"));
    }
    let failed = entries.iter().any(|(e, _)| matches!(e.reference, KeyReference::Unavailable { .. }));
    if failed { FAILED } else { OK }
}
