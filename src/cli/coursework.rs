//! The instructor's and the student's coursework commands: `grade`, `stats`, `handout`,
//! `submit` and `autograder`. Each is a thin front end over `crate::grade` and
//! `crate::course::Assignment`.

use super::args::{GradeArgs, HandoutFormat};
use super::commands::{FAILED, OK, USAGE};
use crate::course::{Assignment, Course, Exercise, Identity, variant};
use crate::grade::report::{self, Format};
use crate::grade::{self, Duplicates, Options};
use crate::text::{clean, wrap};
use std::io::Write;
use std::path::{Path, PathBuf};

type Out<'a> = &'a mut dyn Write;

/// Reads `--assignment FILE`, or says why not.
pub fn load_assignment(path: &Path, course: &Course, err: Out) -> Result<Assignment, i32> {
    Assignment::load(path, course).map_err(|e| {
        for line in e.lines() {
            let _ = writeln!(err, "lagrange: {}", clean(line));
        }
        USAGE
    })
}

fn fail(err: Out, message: &str) -> i32 {
    let _ = writeln!(err, "lagrange: {}", clean(message));
    USAGE
}

fn jobs(n: Option<usize>) -> usize {
    n.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, std::num::NonZero::get))
}

/// What Gradescope's `submission_metadata.json` says of a submission.
struct Metadata {
    /// `users[0].email`, `.sid` or `.name`, as the assignment identifies students; empty
    /// when Gradescope left it out (the submission is then reported, not graded under the
    /// file's own `student`).
    identity: String,
    /// `created_at`.
    at: Option<crate::clock::Timestamp>,
    /// `assignment.due_date` (the student's own, with extensions).
    due: Option<crate::clock::Timestamp>,
    notes: Vec<String>,
}

fn metadata(path: &Path, identity: Identity) -> Result<Metadata, String> {
    let bytes = crate::files::read_regular(path, 1 << 20)
        .map_err(|e| format!("cannot read the submission metadata {}: {e}", path.display()))?;
    let v: serde_json::Value = serde_json::from_slice(&bytes)
        .map_err(|e| format!("the submission metadata {} is not JSON: {e}", path.display()))?;
    let of = |user: &serde_json::Value| match &user[identity.name()] {
        serde_json::Value::String(s) => s.trim().to_string(),
        serde_json::Value::Number(n) => n.to_string(),
        _ => String::new(),
    };
    let users = v["users"].as_array().cloned().unwrap_or_default();
    let mut notes = Vec::new();
    if users.len() > 1 {
        let others: Vec<String> = users[1..].iter().map(of).filter(|s| !s.is_empty()).collect();
        notes.push(format!(
            "a group submission: graded on the numbers of {}, the first of the group{}",
            users.first().map(of).unwrap_or_default(),
            if others.is_empty() { String::new() } else { format!(" (also {})", others.join(", ")) }
        ));
    }
    let time = |t: &serde_json::Value| t.as_str().and_then(|t| crate::clock::Timestamp::parse(t).ok());
    Ok(Metadata {
        identity: users.first().map(of).unwrap_or_default(),
        at: time(&v["created_at"]),
        due: time(&v["assignment"]["due_date"]),
        notes,
    })
}

/// What was uploaded in place of a submission file, for the student's results.
fn uploaded(dir: &Path) -> String {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(Result::ok)
                .map(|e| {
                    let name = e.file_name().to_string_lossy().into_owned();
                    if e.path().is_dir() { format!("{name}/ (a folder)") } else { name }
                })
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    if names.is_empty() {
        " Nothing was uploaded.".into()
    } else {
        let shown: Vec<String> = names.iter().take(10).map(|n| clean(n).into_owned()).collect();
        format!(" Uploaded: {} (the submission is a .json file at the top level of the upload).", shown.join(", "))
    }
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

/// Runs the grader into `out` (a file written atomically, or standard output).
fn run_grader(
    course: &Course,
    files: &[PathBuf],
    opts: &Options,
    writer: &mut dyn report::Writer,
    output: Option<&Path>,
    out: Out,
) -> Result<grade::ClassSummary, String> {
    match output {
        Some(path) => {
            let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
            if !dir.is_dir() {
                return Err(format!("cannot write {}: there is no folder {}", path.display(), dir.display()));
            }
            let tmp = tempfile::NamedTempFile::new_in(dir)
                .map_err(|e| format!("cannot write {}: {}", path.display(), std::io::Error::from(e.kind())))?;
            let mut w = std::io::BufWriter::new(tmp);
            let summary = grade::grade(course, files, opts, writer, &mut w)
                .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            let tmp = w.into_inner().map_err(|e| format!("cannot write {}: {}", path.display(), e.error()))?;
            crate::files::publish(tmp, path).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            Ok(summary)
        }
        None => {
            let mut w = std::io::BufWriter::new(out);
            let summary = grade::grade(course, files, opts, writer, &mut w);
            let flushed = w.flush();
            match (summary, flushed) {
                (Ok(s), Ok(())) => Ok(s),
                (Err(e), _) | (_, Err(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => {
                    Err("the reader of the report stopped early".into())
                }
                (Err(e), _) | (_, Err(e)) => Err(format!("cannot write the report: {e}")),
            }
        }
    }
}

pub fn grade(course: &Course, g: &GradeArgs, out: Out, err: Out) -> i32 {
    let files = match grade::submission_files(&g.path) {
        Ok(f) => f,
        Err(e) => return fail(err, &e),
    };
    let assignment = match g.assignment.as_deref().map(|p| load_assignment(p, course, err)).transpose() {
        Ok(a) => a,
        Err(code) => return code,
    };
    let format = if g.json { Format::Json } else { g.format };
    let lms = match &g.metadata {
        Some(m) => match metadata(m, assignment.as_ref().map_or(Identity::Email, |a| a.identity)) {
            Ok(meta) => Some(meta),
            Err(e) => return fail(err, &e),
        },
        None => None,
    };
    let identity = lms.as_ref().map(|m| m.identity.clone());
    // With Gradescope's metadata the folder is one student's upload: an empty one is graded
    // (the results say nothing was uploaded); without it, an empty folder is a mistake.
    if files.is_empty() && identity.is_none() {
        return fail(err, &format!("no submission files (*.json) in {}", g.path.display()));
    }
    if format == Format::Gradescope && identity.is_none() && files.len() != 1 {
        return fail(
            err,
            &format!(
                "--format gradescope writes the results.json of one submission; {} holds {} (grade each file, pass Gradescope's --metadata, or use --format json)",
                g.path.display(),
                files.len()
            ),
        );
    }
    if let Some(out_path) = &g.output
        && let Some(why) = overwrites_graded(&g.path, out_path, &files)
    {
        return fail(err, &format!("refusing to write the report to {}: {why}", out_path.display()));
    }
    let mut writer: Box<dyn report::Writer> = match format {
        Format::Canvas => {
            let Some(roster) = &g.roster else {
                return fail(
                    err,
                    "--format canvas fills in the course's gradebook: give its Canvas export with --roster FILE.csv",
                );
            };
            match grade::roster::Roster::load(roster) {
                Ok(r) if r.is_canvas() => Box::new(report::Canvas::new(r, g.column.clone().unwrap_or_default())),
                Ok(_) => {
                    return fail(
                        err,
                        &format!(
                            "{} is not a Canvas gradebook export (it needs the columns Student, ID, SIS User ID, SIS Login ID)",
                            roster.display()
                        ),
                    );
                }
                Err(e) => return fail(err, &e),
            }
        }
        Format::Gradescope => {
            let mut w = report::gradescope::Gradescope::default();
            if files.is_empty() {
                w.nothing_found = Some(uploaded(&g.path));
            }
            Box::new(w)
        }
        other => report::writer(other),
    };
    let opts = Options {
        assignment: assignment.as_ref(),
        reveal: g.reveal.or(assignment.as_ref().map(|a| a.reveal)).unwrap_or_default(),
        duplicates: g.duplicates,
        identity,
        identity_source: "Gradescope's submission metadata",
        submitted_at: lms.as_ref().and_then(|m| m.at),
        due: lms.as_ref().and_then(|m| m.due),
        notes: lms.map(|m| m.notes).unwrap_or_default(),
        jobs: jobs(g.jobs),
    };
    let summary = match run_grader(course, &files, &opts, writer.as_mut(), g.output.as_deref(), out) {
        Ok(s) => s,
        Err(e) => return fail(err, &e),
    };
    for w in writer.warnings() {
        let _ = writeln!(err, "lagrange: {w}");
    }
    let ungraded = summary.ungraded();
    if ungraded > 0 {
        let _ =
            writeln!(err, "lagrange: {ungraded} submission(s) had entries that could not be graded (see the report)");
        return FAILED;
    }
    if let Some(min) = g.fail_under {
        let below: Vec<String> = summary
            .counted()
            .filter(|s| s.percent < min)
            .map(|s| format!("{} ({:.1}%)", clean(s.student.as_deref().unwrap_or(&s.file)), s.percent))
            .collect();
        if !below.is_empty() {
            let _ = writeln!(err, "lagrange: below {}%: {}", crate::numbers::format_number(min), below.join(", "));
            return FAILED;
        }
    }
    OK
}

#[allow(clippy::too_many_arguments, reason = "one per command-line option")]
pub fn stats(
    course: &Course,
    path: &Path,
    assignment: Option<&Path>,
    json: bool,
    duplicates: Duplicates,
    n_jobs: Option<usize>,
    out: Out,
    err: Out,
) -> i32 {
    let files = match grade::submission_files(path) {
        Ok(f) if f.is_empty() => return fail(err, &format!("no submission files (*.json) in {}", path.display())),
        Ok(f) => f,
        Err(e) => return fail(err, &e),
    };
    let assignment = match assignment.map(|p| load_assignment(p, course, err)).transpose() {
        Ok(a) => a,
        Err(code) => return code,
    };
    let opts = Options {
        assignment: assignment.as_ref(),
        reveal: assignment.as_ref().map(|a| a.reveal).unwrap_or_default(),
        duplicates,
        jobs: jobs(n_jobs),
        ..Options::default()
    };
    let mut sink = std::io::sink();
    let summary = match grade::grade(course, &files, &opts, &mut report::Nothing, &mut sink) {
        Ok(s) => s,
        Err(e) => return fail(err, &format!("grading failed: {e}")),
    };
    let stats = grade::stats::compute(&summary, assignment.as_ref());
    if json {
        let _ = writeln!(out, "{}", crate::json::to_string(&stats));
    } else {
        let title = assignment.as_ref().map_or_else(|| "the course".to_string(), |a| format!("{} ({})", a.title, a.id));
        let _ = write!(out, "{}", grade::stats::text(&stats, &title));
    }
    let ungraded = summary.ungraded();
    if ungraded > 0 {
        let _ =
            writeln!(err, "lagrange: {ungraded} submission(s) could not be graded in full (`lagrange grade` says why)");
        return FAILED;
    }
    OK
}

/// The assignment file as a student would name it: its file name.
fn assignment_file(path: &Path) -> String {
    path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned())
}

/// An option as a handout lists it: its key, and its label where that says more.
fn option_text(o: &crate::answer::kinds::choice::ChoiceOption) -> String {
    if o.label.trim().eq_ignore_ascii_case(o.key.trim()) { o.key.clone() } else { format!("{}  {}", o.key, o.label) }
}

/// Markdown text with HTML escaped (titles and prompts come from files; line breaks kept).
fn md(s: &str) -> String {
    s.replace('<', "&lt;")
}

/// One exercise of a handout, as text or Markdown.
fn handout_item(ex: &Exercise, n: usize, points: f64, params: &[f64], format: HandoutFormat) -> String {
    let pts = format!("{} point{}", report::num(points), if (points - 1.0).abs() < 1e-12 { "" } else { "s" });
    let prompt = ex.prompt_text(params);
    let vars = ex.variable_lines();
    let options = ex.kind().options();
    let mut s = String::new();
    match format {
        HandoutFormat::Text => {
            s.push_str(&format!("{n}. {} · {} · {pts}\n", ex.id(), ex.spec.title));
            for line in wrap(&prompt, 76) {
                s.push_str(&format!("   {line}\n"));
            }
            if !vars.is_empty() {
                s.push_str("   Variables:\n");
                for v in &vars {
                    s.push_str(&format!("     {v}\n"));
                }
            }
            if !options.is_empty() {
                s.push_str("   Options:\n");
                for o in options {
                    s.push_str(&format!("     {}\n", option_text(o)));
                }
            }
            let fmt = wrap(&ex.format_text(), 64);
            s.push_str(&format!("   Answer ({}): {}\n", ex.kind().name(), fmt.join("\n     ")));
        }
        HandoutFormat::Markdown => {
            s.push_str(&format!("## {n}. {} ({pts})\n\n`{}`\n\n{}\n\n", md(&ex.spec.title), ex.id(), md(&prompt)));
            if !vars.is_empty() {
                s.push_str("Variables:\n\n");
                for v in &vars {
                    s.push_str(&format!("- {v}\n"));
                }
                s.push('\n');
            }
            if !options.is_empty() {
                s.push_str("Options:\n\n");
                for o in options {
                    s.push_str(&format!("- {}\n", option_text(o)));
                }
                s.push('\n');
            }
            s.push_str(&format!("Answer ({}): {}\n", ex.kind().name(), ex.format_text()));
        }
    }
    s
}

/// The whole handout of one student; `file` is the assignment file as students get it.
pub fn handout_text(course: &Course, a: &Assignment, file: &str, student: &str, format: HandoutFormat) -> String {
    let due = a.due.map_or_else(String::new, |d| format!(" · due {d}"));
    let total = report::num(a.total());
    let mut s = match format {
        HandoutFormat::Text => format!(
            "{} ({}) · {total} points{due}\nStudent: {} · course version {}\n\n",
            a.title,
            a.id,
            clean(student.trim()),
            a.course_version
        ),
        HandoutFormat::Markdown => format!(
            "# {}\n\n{} · {total} points{due}  \nStudent: {} · course version {}\n\n",
            md(&a.title),
            a.id,
            md(&clean(student.trim())),
            a.course_version
        ),
    };
    for (n, item) in a.items.iter().enumerate() {
        let Some(ex) = course.find(&item.id) else { continue };
        let params = variant::params_for(ex, &a.course_version, student);
        s.push_str(&handout_item(ex, n + 1, item.points, &params, format));
        s.push('\n');
    }
    let how = format!(
        "To hand in: answer in `lagrange study --assignment {file} --student {st}` and press w, or run `lagrange submit {file} --student {st} --out {id}-submission.json`; upload the file.",
        id = a.id,
        file = clean(file),
        st = clean(student.trim())
    );
    match format {
        HandoutFormat::Text => {
            for line in wrap(&how, 78) {
                s.push_str(&line);
                s.push('\n');
            }
        }
        HandoutFormat::Markdown => {
            s.push_str(&how);
            s.push('\n');
        }
    }
    s
}

/// A file name for a student's handout: the identity with anything but letters, digits,
/// `@ . - _` replaced, so no identity can name a path outside the folder.
fn handout_name(identity: &str, format: HandoutFormat) -> String {
    let stem: String = variant::normalize_identity(identity)
        .chars()
        .map(|c| if c.is_alphanumeric() || matches!(c, '@' | '.' | '-' | '_') { c } else { '_' })
        .collect();
    let stem = stem.trim_start_matches('.');
    let stem = if stem.is_empty() { "student" } else { stem };
    let stem: String = stem.chars().take(100).collect();
    format!("{stem}.{}", if format == HandoutFormat::Markdown { "md" } else { "txt" })
}

#[allow(clippy::too_many_arguments)]
pub fn handout(
    course: &Course,
    path: &Path,
    student: Option<&str>,
    roster: Option<&Path>,
    out_dir: Option<&Path>,
    format: HandoutFormat,
    out: Out,
    err: Out,
) -> i32 {
    let a = match load_assignment(path, course, err) {
        Ok(a) => a,
        Err(code) => return code,
    };
    if let Some(student) = student {
        if let Some(why) = a.identity.refuses(student) {
            return fail(err, &format!("--student: {why}"));
        }
        let _ = write!(out, "{}", handout_text(course, &a, &assignment_file(path), student, format));
        return OK;
    }
    let (Some(roster), Some(dir)) = (roster, out_dir) else {
        return fail(err, "give --student ID, or --roster CSV with --out DIR");
    };
    let roster = match grade::roster::Roster::load(roster) {
        Ok(r) => r,
        Err(e) => return fail(err, &e),
    };
    if let Err(e) = std::fs::create_dir_all(dir) {
        return fail(err, &format!("cannot create {}: {e}", dir.display()));
    }
    let mut written = 0;
    let mut names = std::collections::HashSet::new();
    for (n, row) in roster.rows.iter().enumerate() {
        if roster.is_meta_row(row) {
            continue;
        }
        let Some(identity) = roster.identity_of(row, a.identity) else {
            let _ = writeln!(err, "lagrange: roster row {}: no {} in it; skipped", n + 2, a.identity.name());
            continue;
        };
        let name = handout_name(&identity, format);
        if !names.insert(name.clone()) {
            let _ = writeln!(err, "lagrange: roster row {}: {} is listed twice; skipped", n + 2, clean(&identity));
            continue;
        }
        let file = dir.join(&name);
        if let Err(e) = std::fs::write(&file, handout_text(course, &a, &assignment_file(path), &identity, format)) {
            return fail(err, &format!("cannot write {}: {e}", file.display()));
        }
        written += 1;
    }
    let _ = writeln!(out, "wrote {written} handout(s) into {}", dir.display());
    if written == 0 { FAILED } else { OK }
}

pub fn submit(
    course: &Course,
    path: &Path,
    student: Option<&str>,
    progress_path: Option<&Path>,
    out_path: Option<&Path>,
    out: Out,
    err: Out,
) -> i32 {
    let a = match load_assignment(path, course, err) {
        Ok(a) => a,
        Err(code) => return code,
    };
    let Some(progress_path) = progress_path else {
        return fail(err, "no progress file (set --progress PATH)");
    };
    let progress = match read_progress(progress_path) {
        Ok(p) => p,
        Err(e) => return fail(err, &e),
    };
    let Some(student) = student.map(str::to_string).or_else(|| progress.student.clone()) else {
        return fail(err, "whose submission? give --student ID (your email, sid or name, as the assignment says)");
    };
    if let Some(why) = a.identity.refuses(&student) {
        return fail(err, &format!("--student: {why}"));
    }
    let me = variant::normalize_identity(&student);
    match progress.student.as_deref().map(variant::normalize_identity) {
        Some(other) if other != me => {
            return fail(
                err,
                &format!(
                    "the answers in {} were checked against the numbers of {}, not of {}: they would be graded against the wrong variants. Study with --student {} (or point --progress at your own file)",
                    progress_path.display(),
                    other,
                    me,
                    clean(&student)
                ),
            );
        }
        None => {
            // Answers given without a student were checked against the default numbers.
            let with_numbers: Vec<&str> = a
                .items
                .iter()
                .filter(|i| progress.get(&i.id).is_some_and(|p| !p.attempts.is_empty()))
                .filter(|i| course.find(&i.id).is_some_and(|e| !e.spec.params.is_empty()))
                .map(|i| i.id.as_str())
                .collect();
            if !with_numbers.is_empty() {
                return fail(
                    err,
                    &format!(
                        "the answers in {} were checked against the exercises' default numbers, not yours ({} has parameters): study with --student {} so that they are checked against your own",
                        progress_path.display(),
                        with_numbers.join(", "),
                        clean(&student)
                    ),
                );
            }
        }
        _ => {}
    }
    let (doc, missing) = grade::submission::from_progress(&a, &student, &progress);
    if missing.len() == a.items.len() {
        return fail(
            err,
            &format!(
                "{} has no answer to any exercise of {} yet: answer in `lagrange study --assignment …` first",
                progress_path.display(),
                a.id
            ),
        );
    }
    let target = out_path.map_or_else(|| PathBuf::from(format!("{}-submission.json", a.id)), Path::to_path_buf);
    if let Some(why) = grade::submission::refuses_target(&target, Some(path)) {
        return fail(err, &format!("refusing to write {}: {why}", target.display()));
    }
    if let Err(e) = grade::submission::write(&target, &doc) {
        return fail(err, &e);
    }
    let _ = writeln!(
        out,
        "wrote {}: {} of {} exercises answered{}",
        target.display(),
        a.items.len() - missing.len(),
        a.items.len(),
        if missing.is_empty() { String::new() } else { format!(" (no answer yet: {})", missing.join(", ")) }
    );
    OK
}

/// The progress file, read strictly: a missing, unreadable or corrupt file is an error here
/// (a submission from it would silently be empty).
fn read_progress(path: &Path) -> Result<crate::progress::Progress, String> {
    let bytes = match crate::files::read_regular(path, crate::progress::MAX_BYTES) {
        Ok(b) => b,
        Err(crate::files::ReadError::NotFound) => {
            return Err(format!(
                "no progress file at {}: nothing to submit (answer in the TUI first, or point --progress at your file)",
                path.display()
            ));
        }
        Err(e) => return Err(format!("cannot read the progress file {}: {e}", path.display())),
    };
    let p: crate::progress::Progress = serde_json::from_slice(&bytes)
        .map_err(|e| format!("the progress file {} is not readable progress: {e}", path.display()))?;
    if p.version != crate::progress::VERSION {
        return Err(format!(
            "the progress file {} has version {}, and this lagrange reads version {}",
            path.display(),
            p.version,
            crate::progress::VERSION
        ));
    }
    Ok(p)
}

#[allow(clippy::too_many_arguments, reason = "one per command-line option")]
pub fn autograder(
    course: &Course,
    path: &Path,
    exercises: Option<&Path>,
    no_bundled: bool,
    out_path: &Path,
    binary: Option<&Path>,
    out: Out,
    err: Out,
) -> i32 {
    if let Err(code) = load_assignment(path, course, err) {
        return code;
    }
    let text = match crate::files::read_regular(path, crate::course::assignment::MAX_BYTES) {
        Ok(b) => String::from_utf8_lossy(&b).into_owned(),
        Err(e) => return fail(err, &format!("cannot read {}: {e}", path.display())),
    };
    let mut private = Vec::new();
    if let Some(dir) = exercises {
        match crate::course::load::json_files(dir) {
            Ok(files) => {
                for f in files {
                    let Some(name) = f.file_name().map(|n| n.to_string_lossy().into_owned()) else { continue };
                    match crate::files::read_regular(&f, 32 << 20) {
                        Ok(b) => private.push((name, b)),
                        Err(e) => return fail(err, &format!("cannot read {}: {e}", f.display())),
                    }
                }
            }
            Err(e) => return fail(err, &format!("cannot read {}: {e}", dir.display())),
        }
    }
    let exe = match binary.map_or_else(std::env::current_exe, |b| Ok(b.to_path_buf())) {
        Ok(b) => b,
        Err(e) => return fail(err, &format!("cannot find this lagrange's binary: {e}")),
    };
    let bundle = grade::autograder::Bundle { binary: &exe, assignment: &text, exercises: private, no_bundled };
    if let Err(e) = grade::autograder::write(&bundle, out_path) {
        return fail(err, &e);
    }
    let _ = writeln!(
        out,
        "wrote {}: setup.sh, run_autograder, lagrange ({}), assignment.json{}",
        out_path.display(),
        exe.display(),
        if exercises.is_some() { ", exercises/" } else { "" }
    );
    OK
}
