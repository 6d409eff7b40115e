//! Chapter files → [`Course`], with every problem reported by file and exercise id.
//!
//! A broken exercise is left out and reported; the rest of the course still loads, so the
//! TUI always starts.

use super::exercise::{Exercise, MAX_SYMBOLS, Slot};
use super::references::{self, Shape, Value};
use super::sampling;
use super::schema::{AnswerSpec, ChapterFile, ExerciseSpec, Scale};
use super::{Chapter, Course};
use crate::answer::expr::{Scope, format_number, parse_formula};
use std::collections::{BTreeSet, HashMap};
use std::path::Path;

/// One thing wrong with the exercise files.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Problem {
    pub file: String,
    pub exercise: Option<String>,
    pub message: String,
}

impl std::fmt::Display for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.exercise {
            Some(id) => write!(f, "{}: exercise {id}: {}", self.file, self.message),
            None => write!(f, "{}: {}", self.file, self.message),
        }
    }
}

/// The loaded course and what was wrong on the way.
#[derive(Debug, Clone)]
pub struct Loaded {
    pub course: Course,
    pub problems: Vec<Problem>,
}

/// Upper bound on the samples an exercise may ask for.
const MAX_SAMPLES: usize = 200;

fn valid_id(id: &str) -> bool {
    let Some((section, slug)) = id.split_once('-') else { return false };
    !section.is_empty()
        && section.chars().all(|c| c.is_ascii_alphanumeric() || c == '.')
        && section.chars().next().is_some_and(|c| c.is_ascii_alphanumeric())
        && !slug.is_empty()
        && slug.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')
}

fn valid_name(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic()) && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Most points one exercise may be worth (so that a class total stays a sane number).
const MAX_POINTS: f64 = 1000.0;

/// Why a symbol may not be spelled `s`, if it may not: the formula language already gives
/// the spelling a meaning (a function, a constant, δ or ε), so a variable of that name
/// would change how answers read (`sin(p)` read as `p·p`).
fn reserved(s: &str) -> Option<&'static str> {
    let folded = crate::answer::expr::names::fold(s);
    if folded.trim().is_empty() {
        Some("is empty")
    } else if crate::answer::expr::Func::lookup(&folded).is_some() {
        Some("is the name of a function")
    } else if crate::answer::expr::Constant::lookup(&folded).is_some() {
        Some("is the name of a constant")
    } else if ["delta", "eps", "epsilon", "kronecker", "levi"].contains(&folded.as_str()) {
        Some("is reserved for index answers")
    } else {
        None
    }
}

/// Texts shown to students may not hold control or bidi characters (line breaks only in
/// the long texts), so nothing in a course file can drive the terminal.
fn check_texts(spec: &ExerciseSpec, errs: &mut Vec<String>) {
    let mut check = |what: &str, text: &str, multiline: bool| {
        if let Some(c) = text.chars().find(|&c| crate::text::is_unsafe(c) && !(multiline && c == '\n')) {
            errs.push(format!("{what} contains the control character U+{:04X}", c as u32));
        }
    };
    check("the title", &spec.title, false);
    check("the prompt", &spec.prompt, true);
    check("the solution", &spec.solution, true);
    for h in &spec.hints {
        check("a hint", h, true);
    }
    check("the format", spec.format.as_deref().unwrap_or(""), false);
    for p in &spec.params {
        check("a parameter label", p.label.as_deref().unwrap_or(""), false);
    }
    for v in &spec.variables {
        check("a variable's meaning", v.meaning.as_deref().unwrap_or(""), false);
        for a in &v.aliases {
            check("an alias", a, false);
        }
    }
    if let AnswerSpec::Choice { options } = &spec.answer {
        for o in options {
            check("an option", &format!("{} {} {}", o.key, o.label, o.aliases.join(" ")), false);
        }
    }
}

/// The same message repeated (a placeholder used a thousand times) is reported once.
fn dedup(errs: Vec<String>) -> Vec<String> {
    let mut out: Vec<(String, usize)> = Vec::new();
    for e in errs {
        match out.iter_mut().find(|(m, _)| *m == e) {
            Some((_, n)) => *n += 1,
            None => out.push((e, 1)),
        }
    }
    out.into_iter().map(|(m, n)| if n > 1 { format!("{m} ({n} times)") } else { m }).collect()
}

/// Validates one exercise and binds it to its model. Returns the problems found instead.
fn build(spec: &ExerciseSpec, chapter: &str, file: &str) -> Result<Exercise, Vec<String>> {
    let mut errs = Vec::new();
    if !valid_id(&spec.id) {
        errs.push(format!("id '{}' is not of the form <section>-<slug> (e.g. 8.4-double-pendulum-modes)", spec.id));
    } else if !(spec.id.starts_with(&format!("{chapter}.")) || spec.id.starts_with(&format!("{chapter}-"))) {
        errs.push(format!("id '{}' does not start with this file's chapter number {chapter}", spec.id));
    }
    if spec.title.trim().is_empty() || spec.prompt.trim().is_empty() {
        errs.push("title and prompt must not be empty".into());
    }
    if spec.hints.is_empty() || spec.hints.iter().any(|h| h.trim().is_empty()) {
        errs.push("needs at least one hint, and no empty ones".into());
    }
    if spec.solution.trim().is_empty() {
        errs.push("needs a worked solution".into());
    }
    if spec.params.len() > MAX_SYMBOLS || spec.variables.len() > MAX_SYMBOLS {
        errs.push(format!("at most {MAX_SYMBOLS} parameters and {MAX_SYMBOLS} variables"));
    }
    let mut seen = BTreeSet::new();
    for p in &spec.params {
        if !valid_name(&p.name) || !seen.insert(p.name.clone()) {
            errs.push(format!("parameter name '{}' is invalid or repeated", p.name));
        }
        let [lo, hi] = p.range;
        if !(lo.is_finite() && hi.is_finite() && lo <= hi && (hi - lo).is_finite()) {
            errs.push(format!(
                "parameter {}: bad range [{}, {}] (need finite low ≤ high, a finite width)",
                p.name,
                format_number(lo),
                format_number(hi)
            ));
        } else if !(lo..=hi).contains(&p.default) {
            errs.push(format!("parameter {}: default {} is outside its range [{lo}, {hi}]", p.name, p.default));
        } else if let Some(bad) = p.values.iter().flatten().find(|x| !(lo..=hi).contains(*x)) {
            errs.push(format!("parameter {}: value {bad} in values is outside its range [{lo}, {hi}]", p.name));
        }
        if p.step.is_some_and(|s| !(s > 0.0 && s.is_finite())) {
            errs.push(format!("parameter {}: step must be positive", p.name));
        }
        if p.values.as_ref().is_some_and(|v| v.is_empty() || v.iter().any(|x| !x.is_finite())) {
            errs.push(format!("parameter {}: values must be a non-empty list of numbers", p.name));
        }
        if let Some(why) = reserved(&p.name) {
            errs.push(format!("parameter name '{}' {why}", p.name));
        }
    }
    for v in &spec.variables {
        if !valid_name(&v.name) || !seen.insert(v.name.clone()) {
            errs.push(format!("variable name '{}' is invalid or repeated", v.name));
        }
        let [lo, hi] = v.range;
        if !(lo.is_finite() && hi.is_finite() && lo < hi && (hi - lo).is_finite()) {
            errs.push(format!(
                "variable {}: bad range [{}, {}] (need finite low < high, a finite width)",
                v.name,
                format_number(lo),
                format_number(hi)
            ));
        }
        for s in std::iter::once(&v.name).chain(&v.aliases) {
            if let Some(why) = reserved(s) {
                errs.push(format!("variable {}: the spelling '{s}' {why}", v.name));
            }
        }
        if v.scale == Scale::Log && lo <= 0.0 {
            errs.push(format!("variable {}: a log scale needs a positive range", v.name));
        }
    }
    let scope = Scope::new(spec.variables.iter().map(|v| (v.name.as_str(), v.aliases.as_slice())));
    // Aliases must not collide with another variable's spelling.
    let mut spell: HashMap<String, &str> = HashMap::new();
    for v in &spec.variables {
        for s in std::iter::once(&v.name).chain(&v.aliases) {
            let folded = crate::answer::expr::names::fold(s);
            if let Some(other) = spell.insert(folded.clone(), &v.name)
                && other != v.name
            {
                errs.push(format!("spelling '{s}' names both {other} and {}", v.name));
            }
        }
    }
    // Placeholders in the texts must be parameters.
    let texts = std::iter::once(("prompt", &spec.prompt))
        .chain(spec.hints.iter().map(|h| ("a hint", h)))
        .chain(std::iter::once(("the solution", &spec.solution)));
    for (what, text) in texts {
        let mut rest = text.as_str();
        while let Some(open) = rest.find('{') {
            let after = &rest[open + 1..];
            let Some(close) = after.find('}') else { break };
            let name = &after[..close];
            if valid_name(name) && !spec.params.iter().any(|p| p.name == name) {
                errs.push(format!("{what} mentions {{{name}}} but there is no parameter {name}"));
            }
            rest = &after[close + 1..];
        }
    }
    let all_names: Vec<(&str, &[String])> = spec
        .params
        .iter()
        .map(|p| (p.name.as_str(), &[][..]))
        .chain(spec.variables.iter().map(|v| (v.name.as_str(), &[][..])))
        .collect();
    let constraint_scope = Scope::new(all_names);
    let mut constraints = Vec::new();
    for c in &spec.require_positive {
        match parse_formula(c, &constraint_scope) {
            Ok(e) => constraints.push(e),
            Err(e) => errs.push(format!("require_positive '{c}': {e}")),
        }
    }
    match &spec.answer {
        AnswerSpec::List { length }
        | AnswerSpec::Vector { length }
        | AnswerSpec::Direction { length }
        | AnswerSpec::Set { length }
            if *length == 0 || *length > 16 =>
        {
            errs.push(format!("answer length {length} must be between 1 and 16"))
        }
        AnswerSpec::Index { free } => {
            let mut s = BTreeSet::new();
            if free.len() > 4
                || free
                    .iter()
                    .any(|f| f.chars().count() != 1 || !f.chars().all(|c| c.is_ascii_lowercase()) || !s.insert(f))
            {
                errs.push("free indices must be at most 4 distinct single lowercase letters".into());
            }
            if !spec.variables.is_empty() {
                errs.push("an index answer takes no variables".into());
            }
        }
        AnswerSpec::Choice { options } => {
            let mut keys = BTreeSet::new();
            if options.len() < 2
                || options.iter().any(|o| o.key.trim().is_empty() || !keys.insert(o.key.to_lowercase()))
            {
                errs.push("a choice needs at least two options with distinct, non-empty keys".into());
            }
        }
        _ => {}
    }
    if let Some(t) = spec.tolerance
        && !(t.rel >= 0.0 && t.abs >= 0.0 && t.rel < 1.0 && t.rel.is_finite() && t.abs.is_finite())
    {
        errs.push(format!("tolerance rel {} abs {} must be finite, non-negative, rel < 1", t.rel, t.abs));
    }
    if let Some(link) = &spec.plot {
        match crate::plots::find(&link.name) {
            None => errs.push(format!("unknown plot '{}' (see lagrange plot)", link.name)),
            Some(plot) => {
                let known = |n: &str| plot.params.iter().any(|(p, _, _)| *p == n);
                for n in link.params.keys().chain(&link.from_params) {
                    if !known(n) {
                        errs.push(format!("plot {} has no parameter '{n}'", link.name));
                    }
                }
                for n in &link.from_params {
                    if !spec.params.iter().any(|p| &p.name == n) {
                        errs.push(format!("plot from_params names '{n}', which is not a parameter of the exercise"));
                    }
                }
            }
        }
    }
    if spec.points.is_some_and(|p| !(0.0..=MAX_POINTS).contains(&p)) {
        errs.push(format!("points must be a number from 0 to {MAX_POINTS}"));
    }
    check_texts(spec, &mut errs);
    let samples = spec.samples.unwrap_or(12);
    if samples == 0 || samples > MAX_SAMPLES {
        errs.push(format!("samples must be between 1 and {MAX_SAMPLES}"));
    }
    let Some(model) = references::find(&spec.model) else {
        let names: Vec<&str> = references::MODELS.iter().map(|m| m.name).collect();
        errs.push(format!("unknown model '{}' (known: {})", spec.model, names.join(", ")));
        return Err(errs);
    };
    let free = match &spec.answer {
        AnswerSpec::Index { free } => free.clone(),
        _ => Vec::new(),
    };
    let mut inputs = Vec::new();
    for input in model.inputs {
        if let Some(i) = spec.params.iter().position(|p| p.name == *input) {
            inputs.push(Slot::Param(i));
        } else if let Some(i) = spec.variables.iter().position(|v| v.name == *input) {
            inputs.push(Slot::Var(i));
        } else if let Some(i) = free.iter().position(|f| f == input) {
            inputs.push(Slot::Index(i));
        } else {
            errs.push(format!(
                "model {} needs '{input}', which is not a parameter, variable or free index",
                model.name
            ));
        }
    }
    match (model.output, spec.answer.reference_len()) {
        (Shape::Numbers(n), Some(m)) if n == m => {}
        (Shape::Choice, None) => {}
        (shape, _) => errs.push(format!(
            "model {} returns {shape:?}, which does not fit a {} answer",
            model.name,
            spec.answer.kind_name()
        )),
    }
    if !errs.is_empty() {
        return Err(errs);
    }
    let ex = Exercise {
        spec: spec.clone(),
        chapter: chapter.to_string(),
        source: file.to_string(),
        model,
        scope,
        inputs,
        constraints,
        tolerance: spec.tolerance.unwrap_or_else(|| spec.answer.default_tolerance()),
        samples,
        cache: Default::default(),
    };
    // The reference must be computable at the defaults and at sample points.
    let params = ex.default_params();
    let check = match ex.answer() {
        AnswerSpec::Index { .. } => sampling::index_samples(&ex, &params).map(|_| ()),
        AnswerSpec::Choice { options } => sampling::sample(&ex, &params).and_then(|s| {
            for r in &s.references {
                if let Value::Choice(k) = r
                    && !options.iter().any(|o| &o.key == k)
                {
                    return Err(sampling::SampleError(format!("the model answers '{k}', which is not an option key")));
                }
            }
            Ok(())
        }),
        _ => sampling::sample(&ex, &params).map(|_| ()),
    };
    if let Err(e) = check {
        return Err(vec![e.0]);
    }
    // Variants must be drawable: a few sample students must each get usable parameters
    // (not the fallback to the defaults).
    if !ex.spec.params.is_empty() {
        for student in ["validate-a", "validate-b", "validate-c"] {
            if super::variant::try_params(&ex, super::variant::COURSE_VERSION, student).is_none() {
                return Err(vec![format!("no usable variant could be drawn for a sample student ({student})")]);
            }
        }
    }
    Ok(ex)
}

/// How a malformed exercise is named: its id if that much can be read, else its place.
fn exercise_label(raw: &str, n: usize) -> String {
    #[derive(serde::Deserialize)]
    struct IdOnly {
        id: String,
    }
    serde_json::from_str::<IdOnly>(raw).map(|x| x.id).unwrap_or_else(|_| format!("#{} in the file", n + 1))
}

/// serde's message without its own position (which counts from the exercise, not the file).
fn error_text(e: &serde_json::Error) -> String {
    let s = e.to_string();
    match s.rfind(" at line ") {
        Some(i) => s[..i].to_string(),
        None => s,
    }
}

/// "line L, column C" of an error inside the exercise text `raw`, a slice of `file`.
fn position(file: &str, raw: &str, e: &serde_json::Error) -> String {
    let offset = (raw.as_ptr() as usize).saturating_sub(file.as_ptr() as usize).min(file.len());
    let before = &file[..offset];
    let start_line = before.matches('\n').count() + 1;
    let start_col = before.rsplit('\n').next().map_or(0, |l| l.chars().count());
    if e.line() == 0 {
        return format!("in the exercise starting at line {start_line}");
    }
    let line = start_line + e.line() - 1;
    let col = if e.line() == 1 { start_col + e.column() } else { e.column() };
    format!("line {line}, column {col}")
}

fn chapter_order(number: &str) -> (u32, String) {
    (number.parse().unwrap_or(u32::MAX), number.to_string())
}

/// Loads chapter files given as (file name, contents).
pub fn load_sources(sources: &[(String, String)]) -> Loaded {
    let mut problems = Vec::new();
    let mut chapters: Vec<Chapter> = Vec::new();
    let mut ids: HashMap<String, String> = HashMap::new();
    for (file, text) in sources {
        // The file's outline first, each exercise on its own after: a type error in one
        // exercise is reported against that exercise, and the others still load.
        let parsed: ChapterFile = match serde_json::from_str(text) {
            Ok(c) => c,
            Err(e) => {
                problems.push(Problem {
                    file: file.clone(),
                    exercise: None,
                    message: format!("not a valid chapter file: {e}"),
                });
                continue;
            }
        };
        if let Some(c) = format!("{}{}", parsed.chapter, parsed.title).chars().find(|&c| crate::text::is_unsafe(c)) {
            problems.push(Problem {
                file: file.clone(),
                exercise: None,
                message: format!("the chapter number or title contains the control character U+{:04X}", c as u32),
            });
            continue;
        }
        if chapters.iter().any(|c| c.number == parsed.chapter) {
            problems.push(Problem {
                file: file.clone(),
                exercise: None,
                message: format!("chapter {} is defined in another file too", parsed.chapter),
            });
            continue;
        }
        let mut exercises = Vec::new();
        for (n, raw) in parsed.exercises.iter().enumerate() {
            let spec: ExerciseSpec = match serde_json::from_str(raw.get()) {
                Ok(spec) => spec,
                Err(e) => {
                    problems.push(Problem {
                        file: file.clone(),
                        exercise: Some(exercise_label(raw.get(), n)),
                        message: format!("{} ({})", error_text(&e), position(text, raw.get(), &e)),
                    });
                    continue;
                }
            };
            if let Some(other) = ids.insert(spec.id.clone(), file.clone()) {
                problems.push(Problem {
                    file: file.clone(),
                    exercise: Some(spec.id.clone()),
                    message: format!("duplicate id (also in {other})"),
                });
                continue;
            }
            match build(&spec, &parsed.chapter, file) {
                Ok(ex) => exercises.push(ex),
                Err(errs) => problems.extend(dedup(errs).into_iter().map(|message| Problem {
                    file: file.clone(),
                    exercise: Some(spec.id.clone()),
                    message,
                })),
            }
        }
        chapters.push(Chapter { number: parsed.chapter, title: parsed.title, exercises });
    }
    chapters.sort_by_key(|c| chapter_order(&c.number));
    Loaded { course: Course { chapters }, problems }
}

/// The `*.json` files of a folder, sorted by name.
pub fn json_files(dir: &Path) -> std::io::Result<Vec<std::path::PathBuf>> {
    let mut files: Vec<_> = std::fs::read_dir(dir)?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    Ok(files)
}

/// Loads every `*.json` file of a directory, in name order.
pub fn load_dir(dir: &Path) -> Result<Loaded, String> {
    let files = json_files(dir).map_err(|e| format!("cannot read the exercise folder {}: {e}", dir.display()))?;
    let mut sources = Vec::new();
    let mut problems = Vec::new();
    for path in files {
        let name = path.display().to_string();
        match std::fs::read(&path) {
            Ok(bytes) => match String::from_utf8(bytes) {
                Ok(text) => sources.push((name, text)),
                Err(_) => problems.push(Problem { file: name, exercise: None, message: "not UTF-8 text".into() }),
            },
            Err(e) => problems.push(Problem { file: name, exercise: None, message: format!("cannot read: {e}") }),
        }
    }
    let mut loaded = load_sources(&sources);
    problems.append(&mut loaded.problems);
    loaded.problems = problems;
    if loaded.course.chapters.is_empty() && loaded.problems.is_empty() {
        loaded.problems.push(Problem {
            file: dir.display().to_string(),
            exercise: None,
            message: "no chapter files (*.json) here".into(),
        });
    }
    Ok(loaded)
}
