//! Chapter files → [`Course`], with every problem reported by file and exercise id.
//!
//! A broken exercise is left out and reported; the rest of the course still loads, so the
//! TUI always starts.
//!
//! Loading runs the cheap, structural checks as named steps (`build`); the semantic
//! checks that cost (references computable at the samples, variants drawable, the
//! exercise's own examples judged as they say) are [`check_semantics`], run by
//! `lagrange validate` and by one test over the bundled course, not at every start.

use super::exercise::{Binding, Exercise, MAX_SYMBOLS};
use super::sampling::MIN_SAMPLES;
use super::schema::{AnswerSpec, ChapterFile, ExerciseSpec, Scale, SystemsFile};
use super::{Chapter, Course};
use crate::answer::SpecContext;
use crate::expr::{Definition, Expr, Scope, parse_formula};
use crate::models::{Model, Shape, Systems};
use crate::numbers::{Tolerance, format_number};
use std::collections::{BTreeSet, HashMap};
use std::path::Path;
use std::sync::Arc;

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
    for o in spec.answer.kind().options() {
        check("an option", &format!("{} {} {}", o.key, o.label, o.aliases.join(" ")), false);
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

/// The id, title, prompt, hints and solution are there and well formed.
fn check_identity(spec: &ExerciseSpec, chapter: &str, errs: &mut Vec<String>) {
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
}

/// Parameters and variables: names, ranges, values, spellings.
fn check_symbols(spec: &ExerciseSpec, errs: &mut Vec<String>) {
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
        if let Some(why) = crate::expr::names::reserved(&p.name) {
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
            if let Some(why) = crate::expr::names::reserved(s) {
                errs.push(format!("variable {}: the spelling '{s}' {why}", v.name));
            }
        }
        if v.scale == Scale::Log && lo <= 0.0 {
            errs.push(format!("variable {}: a log scale needs a positive range", v.name));
        }
    }
    // Aliases must not collide with another variable's spelling.
    let mut spell: HashMap<String, &str> = HashMap::new();
    for v in &spec.variables {
        for s in std::iter::once(&v.name).chain(&v.aliases) {
            let folded = crate::expr::names::fold(s);
            if let Some(other) = spell.insert(folded.clone(), &v.name)
                && other != v.name
            {
                errs.push(format!("spelling '{s}' names both {other} and {}", v.name));
            }
        }
    }
}

/// Placeholders in the texts must be parameters.
fn check_placeholders(spec: &ExerciseSpec, errs: &mut Vec<String>) {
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
}

/// Tolerance, sample count and points are in range.
fn check_numbers(spec: &ExerciseSpec, errs: &mut Vec<String>) {
    if let Some(t) = spec.tolerance
        && !(t.rel >= 0.0 && t.abs >= 0.0 && t.rel < 1.0 && t.rel.is_finite() && t.abs.is_finite())
    {
        errs.push(format!("tolerance rel {} abs {} must be finite, non-negative, rel < 1", t.rel, t.abs));
    }
    match spec.significant_figures {
        Some(d) if !(1..=15).contains(&d) => errs.push(format!("significant_figures {d} must be from 1 to 15")),
        Some(_) if spec.tolerance.is_some() => {
            errs.push("give either tolerance or significant_figures, not both".to_string());
        }
        _ => {}
    }
    let samples = spec.samples.unwrap_or(MIN_SAMPLES);
    if !(MIN_SAMPLES..=MAX_SAMPLES).contains(&samples) {
        errs.push(format!(
            "samples must be between {MIN_SAMPLES} and {MAX_SAMPLES} (fewer points would leave a tenth of some range untested)"
        ));
    }
    if spec.points.is_some_and(|p| !(0.0..=MAX_POINTS).contains(&p)) {
        errs.push(format!("points must be a number from 0 to {MAX_POINTS}"));
    }
}

/// `forbid` entries, each a built-in symbol, under its one name.
fn forbidden_symbols(spec: &ExerciseSpec, errs: &mut Vec<String>) -> Vec<&'static str> {
    let mut out = Vec::new();
    for f in &spec.forbid {
        match crate::expr::names::builtin(f) {
            Some(b) if !out.contains(&b) => out.push(b),
            Some(_) => {}
            None => errs.push(format!(
                "forbid: '{}' is not a built-in function, constant, delta or eps",
                crate::text::clean(f)
            )),
        }
    }
    out
}

/// The exercise's `definitions`, each parsed in its variables. A name must be a plain
/// name that is neither a variable's or parameter's spelling nor built in, so that no answer
/// reads differently for it; a formula must parse in the variables alone.
fn parse_definitions(spec: &ExerciseSpec, errs: &mut Vec<String>) -> Vec<Definition> {
    use crate::expr::names;
    let variables = Scope::new(spec.variables.iter().map(|v| (v.name.as_str(), v.aliases.as_slice())))
        .with_fixed(spec.params.iter().map(|p| (p.name.as_str(), p.label.as_deref())));
    let mut seen: BTreeSet<String> = BTreeSet::new();
    let mut out = Vec::new();
    for (name, text) in &spec.definitions {
        let shown = crate::text::clean(name);
        let folded = names::fold(name);
        let problem = if !valid_name(name) {
            Some("is not a plain ASCII name (letters, digits, _; Unicode spellings such as γ are accepted from answers automatically)".to_string())
        } else if let Some(why) = names::reserved(name).or_else(|| names::builtin(name).map(|_| "is built in")) {
            Some(why.to_string())
        } else if let Some(v) = variables.canonical(&folded) {
            Some(format!("shadows the variable {v}"))
        } else if variables.is_fixed(&folded) {
            Some("shadows a parameter".to_string())
        } else if !seen.insert(folded) {
            Some("is defined twice".to_string())
        } else {
            None
        };
        if let Some(why) = problem {
            errs.push(format!("definitions: '{shown}' {why}"));
            continue;
        }
        match parse_formula(text, &variables) {
            Ok(expr) => out.push(Definition { name: name.clone(), text: text.clone(), expr }),
            Err(e) => errs.push(format!(
                "definitions: '{shown}': '{}' does not read in the variables: {e}",
                crate::text::clean(text)
            )),
        }
    }
    out
}

/// `require_positive` formulas, parsed in the scope parameters ++ variables.
fn parse_constraints(spec: &ExerciseSpec, errs: &mut Vec<String>) -> Vec<Expr> {
    let all_names: Vec<(&str, &[String])> = spec
        .params
        .iter()
        .map(|p| (p.name.as_str(), &[][..]))
        .chain(spec.variables.iter().map(|v| (v.name.as_str(), &[][..])))
        .collect();
    let scope = Scope::new(all_names);
    let mut out = Vec::new();
    for c in &spec.require_positive {
        match parse_formula(c, &scope) {
            Ok(e) => out.push(e),
            Err(e) => errs.push(format!("require_positive '{c}': {e}")),
        }
    }
    out
}

/// The names of a point's coordinates: the variables, or an index answer's free indices.
fn point_names(spec: &ExerciseSpec) -> Vec<String> {
    match &spec.answer {
        AnswerSpec::Index(k) => k.free.clone(),
        _ => spec.variables.iter().map(|v| v.name.clone()).collect(),
    }
}

/// Builds the model and binds each of its slots to a formula in the exercise's symbols;
/// checks that the model's output fits the answer kind.
fn bind_model(
    spec: &ExerciseSpec,
    systems: &Systems,
    errs: &mut Vec<String>,
) -> Option<(Arc<dyn Model>, Vec<Binding>)> {
    let model = match crate::models::build(&spec.model, systems) {
        Ok(m) => m,
        Err(e) => {
            errs.push(format!("model: {e}"));
            return None;
        }
    };
    let symbols: Vec<String> = spec.params.iter().map(|p| p.name.clone()).chain(point_names(spec)).collect();
    let empty: Vec<String> = Vec::new();
    let scope = Scope::new(symbols.iter().map(|n| (n.as_str(), &empty[..])));
    let slot_names: Vec<&str> = model.slots().iter().map(|s| s.name.as_str()).collect();
    for extra in spec.bind.keys().filter(|k| !slot_names.contains(&k.as_str())) {
        errs.push(format!(
            "bind: the model ({}) has no slot '{extra}'; its slots are {}",
            model.op(),
            slot_names.join(", ")
        ));
    }
    let mut bindings = Vec::new();
    for slot in model.slots() {
        let text =
            spec.bind.get(&slot.name).cloned().or_else(|| symbols.contains(&slot.name).then(|| slot.name.clone()));
        match (text, slot.default) {
            (Some(text), _) => match parse_formula(&text, &scope) {
                Ok(expr) => bindings.push(Binding::Formula { expr, text }),
                Err(e) => errs.push(format!("bind {}: '{text}': {e}", slot.name)),
            },
            (None, Some(v)) => bindings.push(Binding::Default(v)),
            (None, None) => errs.push(format!(
                "model {} needs '{}', which is not a parameter, variable or free index (bind it: \"bind\": {{\"{}\": \"…\"}})",
                model.op(),
                slot.name,
                slot.name
            )),
        }
    }
    let kind = spec.answer.kind();
    match (model.output(), kind.reference_len()) {
        (Shape::Numbers(n), Some(m)) if n == m => {}
        (Shape::Choice, None) => {}
        (shape, _) => {
            errs.push(format!("model {} returns {shape:?}, which does not fit a {} answer", model.op(), kind.name()));
        }
    }
    Some((model, bindings))
}

/// Validates one exercise and binds it to its model, step by step. Returns every problem
/// found instead when there are any.
fn build(spec: &ExerciseSpec, chapter: &str, file: &str, systems: &Systems) -> Result<Exercise, Vec<String>> {
    let mut errs = Vec::new();
    check_identity(spec, chapter, &mut errs);
    check_texts(spec, &mut errs);
    check_symbols(spec, &mut errs);
    check_placeholders(spec, &mut errs);
    check_numbers(spec, &mut errs);
    let constraints = parse_constraints(spec, &mut errs);
    let definitions = parse_definitions(spec, &mut errs);
    let forbid = forbidden_symbols(spec, &mut errs);
    let dimensions = super::dimensions::resolve(spec, &mut errs).map(Arc::new);
    let variables: Vec<String> = spec.variables.iter().map(|v| v.name.clone()).collect();
    errs.extend(spec.answer.kind().check_spec(&SpecContext { variables: &variables }));
    let bound = bind_model(spec, systems, &mut errs);
    let Some((model, bindings)) = bound.filter(|_| errs.is_empty()) else {
        return Err(errs);
    };
    let kind = spec.answer.kind();
    Ok(Exercise {
        spec: spec.clone(),
        chapter: chapter.to_string(),
        source: file.to_string(),
        model,
        bindings,
        scope: Scope::new(spec.variables.iter().map(|v| (v.name.as_str(), v.aliases.as_slice())))
            .with_fixed(spec.params.iter().map(|p| (p.name.as_str(), p.label.as_deref())))
            .with_definitions(definitions),
        point_names: point_names(spec).into(),
        param_names: spec.params.iter().map(|p| p.name.clone()).collect(),
        param_rules: constraints
            .iter()
            .filter(|c| c.used_vars().iter().all(|&v| v < spec.params.len()))
            .cloned()
            .collect(),
        point_rules: constraints
            .into_iter()
            .filter(|c| c.used_vars().iter().any(|&v| v >= spec.params.len()))
            .collect(),
        forbid,
        dimensions,
        tolerance: match spec.significant_figures {
            Some(d) => Tolerance::digits(d),
            None => spec.tolerance.unwrap_or_else(|| kind.default_tolerance()),
        },
        samples: spec.samples.unwrap_or(MIN_SAMPLES),
        cache: Default::default(),
        probes: Default::default(),
        layer: 0,
    })
}

/// The formula a worked solution ends with, on its `Answer:` line: the text after the last
/// `=` (or all of it), without a closing full stop.
fn stated_answer(solution: &str) -> Option<String> {
    let line = solution.lines().rev().find_map(|l| l.trim().strip_prefix("Answer:"))?;
    let rhs = line.rsplit('=').next().unwrap_or(line).trim();
    let rhs = rhs.strip_suffix('.').unwrap_or(rhs).trim();
    (!rhs.is_empty()).then(|| rhs.to_string())
}

/// Where the exercise's declared dimensions disagree with its model: the system's own
/// formulas, and each formula the exercise binds to a system's slot (a length bound to a
/// length). Exercises in natural units are exempt.
fn dimension_problems(ex: &Exercise) -> Vec<String> {
    let Some(system) = ex.model().system() else { return Vec::new() };
    let mut out: Vec<String> =
        system.dimension_problems().into_iter().map(|p| format!("system {}: {p}", system.name)).collect();
    if ex.spec.natural_units.is_some() {
        return out;
    }
    let mut ignore = Vec::new();
    let symbols: Vec<Option<crate::expr::Dim>> = super::dimensions::param_dimensions(&ex.spec, &mut ignore)
        .into_iter()
        .chain(super::dimensions::variable_dimensions(&ex.spec, &mut ignore))
        .collect();
    for (slot, binding) in ex.model().slots().iter().zip(&ex.bindings) {
        let (Binding::Formula { expr, text }, Some(want)) = (binding, system.slot_dimension(&slot.name)) else {
            continue;
        };
        // A bare number bound to a slot (`"g": "9.81"`, a point `"x": "0.3"`) is in the
        // exercise's units: nothing to check.
        if expr.used_vars().is_empty() {
            continue;
        }
        if let Some(p) = crate::expr::dimension::check(expr, &symbols, Some(want)) {
            let why = crate::expr::dimension::explain_as(expr, &symbols, &p, "it");
            out.push(format!("bind {} = '{text}': {why}", slot.name));
        }
    }
    out
}

/// The checks that compute: the reference at the default parameters and at the sample
/// points, choice keys, variants for a few students, and the exercise's own examples.
pub fn check_semantics(ex: &Exercise, course_version: &str) -> Vec<String> {
    let params = ex.default_params();
    let samples = match super::sampling::samples(ex, &params) {
        Ok(s) => s,
        Err(e) => return vec![e.0],
    };
    let options = ex.kind().options();
    for r in &samples.references {
        if let crate::models::Value::Choice(k) = r
            && !options.iter().any(|o| &o.key == k)
        {
            return vec![format!("the model answers '{k}', which is not an option key")];
        }
    }
    let mut errs = Vec::new();
    if !ex.spec.params.is_empty() {
        for student in ["validate-a", "validate-b", "validate-c"] {
            if super::variant::try_params(ex, course_version, student).is_none() {
                errs.push(format!("no usable variant could be drawn for a sample student ({student})"));
                break;
            }
        }
    }
    errs.extend(check_giveaways(ex, course_version));
    let examples = &ex.spec.examples;
    for a in &examples.accept {
        let v = super::check(ex, &params, a);
        if v.verdict != crate::answer::Outcome::Correct {
            errs.push(format!("example '{a}' should be accepted but is {:?}: {}", v.verdict, v.feedback));
        } else if let Some(p) = &v.dimension_problem {
            errs.push(format!("example '{a}' is accepted but dimensionally wrong: {p}"));
        }
    }
    errs.extend(dimension_problems(ex));
    // Only a stated answer the checker accepts is the answer as typed (some solutions end
    // on values in units of a scale, `0, 1, 2` for ω² in k/m).
    if let Some(stated) = stated_answer(&ex.spec.solution)
        && let v = super::check(ex, &params, &stated)
        && v.verdict == crate::answer::Outcome::Correct
        && let Some(p) = v.dimension_problem
    {
        errs.push(format!("the solution's stated answer '{stated}' is dimensionally wrong: {p}"));
    }
    for r in &examples.reject {
        let v = super::check(ex, &params, &r.answer);
        let want = match r.verdict.as_deref() {
            Some("invalid") => crate::answer::Outcome::Invalid,
            Some("incorrect") | None => crate::answer::Outcome::Incorrect,
            Some(other) => {
                errs.push(format!("example '{}': verdict must be incorrect or invalid, not {other}", r.answer));
                continue;
            }
        };
        if v.verdict != want {
            errs.push(format!("example '{}' should be {want:?} but is {:?}: {}", r.answer, v.verdict, v.feedback));
        } else if !v.feedback.contains(&r.says) {
            errs.push(format!("example '{}': the feedback should say '{}' but says: {}", r.answer, r.says, v.feedback));
        }
    }
    errs
}

/// Whether `needle` occurs in `text` as a whole token: not inside a word or a number, and
/// not as a piece of a longer formula. Next to it may be the text's end, punctuation that
/// ends a phrase (`, ; : ( ) = .`), or a space before or after a word of prose. These
/// continue it instead, so the occurrence does not count: a letter, digit, `_`, `^ * / · ×`
/// or `(` right against it, a `.` that is part of a number; and across spaces an operator
/// (`+ - − * / ^ · ×`), a number, a one-letter symbol or a function name (`m g l` is not
/// found in `− m g l cos θ`, nor `2 g` in `2 g/l`; it is found in `E = m g l (at θ = 0)`).
pub fn contains_token(text: &str, needle: &str) -> bool {
    if needle.is_empty() {
        return false;
    }
    text.match_indices(needle).any(|(at, _)| {
        free_side(text[..at].chars().rev(), needle.starts_with(|c: char| c.is_ascii_digit()), false)
            && free_side(text[at + needle.len()..].chars(), false, true)
    })
}

/// Whether the characters on one side of a match (nearest first) leave it a whole token:
/// see [`contains_token`]. `digit_needle`: the match starts with a digit (so a `.` before it
/// makes it part of a number); `right`: the side after the match.
fn free_side(mut side: impl Iterator<Item = char> + Clone, digit_needle: bool, right: bool) -> bool {
    let joins = |c: char| c.is_alphanumeric() || matches!(c, '_' | '^' | '*' | '/' | '·' | '×');
    let operator = |c: char| matches!(c, '+' | '-' | '−' | '*' | '/' | '^' | '·' | '×');
    let Some(c) = side.next() else { return true };
    match c {
        '.' if right => !side.next().is_some_and(|d| d.is_ascii_digit()),
        '.' => !digit_needle,
        '(' if right => false,
        c if joins(c) => false,
        c if c.is_whitespace() => {
            let mut rest = side.skip_while(|c| c.is_whitespace()).peekable();
            let Some(&q) = rest.peek() else { return true };
            if operator(q) || q.is_ascii_digit() || (!right && q == ')') {
                return false;
            }
            let word: String = rest.take_while(|c| c.is_alphanumeric() || *c == '_').collect();
            let word: String = if right { word } else { word.chars().rev().collect() };
            let symbol = word.chars().count() == 1 && word.chars().all(char::is_alphabetic);
            !(symbol || (right && crate::expr::names::builtin(&word).is_some()))
        }
        _ => true,
    }
}

/// Whitespace collapsed, for comparing texts as written.
fn collapsed(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The same answer written the same way, up to spaces and `*` (`pi sqrt(l/g)` and
/// `pi*sqrt(l/g)`).
fn same_text(a: &str, b: &str) -> bool {
    let key = |s: &str| s.chars().filter(|c| !c.is_whitespace() && *c != '*').collect::<String>();
    key(a) == key(b)
}

/// Two readable answers that are the same answer: the same values at every sample point
/// (the same option, for a choice).
fn same_answer(ex: &Exercise, a: &crate::answer::Verdict, b: &crate::answer::Verdict) -> bool {
    use crate::answer::Outcome::Invalid;
    if a.verdict == Invalid || b.verdict == Invalid {
        return false;
    }
    if a.samples.is_empty() || b.samples.is_empty() {
        return a.samples.is_empty() && b.samples.is_empty() && a.parsed.is_some() && a.parsed == b.parsed;
    }
    a.samples.len() == b.samples.len()
        && a.samples.iter().zip(&b.samples).all(|(x, y)| {
            x.got.len() == y.got.len()
                && x.got.iter().zip(&y.got).all(|(u, v)| crate::numbers::close(u.0, v.0, ex.tolerance))
        })
}

/// Texts that give the answer away before the student has earned it:
///
/// - (a) a format example (marked with backticks in `format`, or the answer kind's own
///   default examples) that the exercise's checker accepts, at the default parameters or
///   for a few sample students' variants;
/// - (b) a format example that is one of the exercise's `examples.reject` (a known wrong
///   answer, shown as if it were the syntax to follow);
/// - (c) a prompt or format line that contains one of its `examples.accept` verbatim, as a
///   whole token ([`contains_token`]), for accepted forms of at least 3 characters other than
///   spaces; exempt are a choice's option keys, labels and aliases (they are shown anyway)
///   and a lone name of the exercise's own symbols or of a constant (`omega`, `inf`).
///
/// Also: a format line that says "e.g." or "such as" must mark its examples in backticks, so
/// that none escapes these checks.
pub fn check_giveaways(ex: &Exercise, course_version: &str) -> Vec<String> {
    let mut errs = Vec::new();
    let format = ex.spec.format.as_deref().unwrap_or("");
    if format.matches('`').count() % 2 == 1 {
        errs.push("format: a ` opens an example that is never closed".to_string());
    }
    let marked = super::exercise::marked_examples(format);
    let lower = format.to_lowercase();
    if marked.is_empty() && ["e.g.", "such as", "for example"].iter().any(|m| lower.contains(m)) {
        errs.push(
            "format: it gives an example without marking it: put each example in backticks (`2 m l^2`) so validate can check it"
                .to_string(),
        );
    }
    let examples = ex.format_examples();
    let mut param_sets = vec![ex.default_params()];
    if !ex.spec.params.is_empty() {
        for student in ["validate-a", "validate-b"] {
            if let Some(p) = super::variant::try_params(ex, course_version, student)
                && !param_sets.contains(&p)
            {
                param_sets.push(p);
            }
        }
    }
    for e in &examples {
        let shown = crate::text::clean(e);
        for params in &param_sets {
            if super::check(ex, params, e).verdict == crate::answer::Outcome::Correct {
                let at = if params == &param_sets[0] {
                    "its default parameters".to_string()
                } else {
                    "a sample student's variant".to_string()
                };
                errs.push(format!(
                    "format: the example `{shown}` is accepted by the exercise's own checker at {at}: an example must show how to write an answer, not the answer"
                ));
                break;
            }
        }
        let shown_as = super::check(ex, &param_sets[0], e);
        for r in &ex.spec.examples.reject {
            let alike =
                same_text(e, &r.answer) || same_answer(ex, &shown_as, &super::check(ex, &param_sets[0], &r.answer));
            if alike {
                errs.push(format!(
                    "format: the example `{shown}` is the wrong answer '{}' of examples.reject (whose feedback says '{}'): an example must not be a known mistake",
                    crate::text::clean(&r.answer),
                    crate::text::clean(&r.says)
                ));
            }
        }
    }
    let options = ex.kind().options();
    let is_option = |a: &str| {
        let a = a.to_lowercase();
        options.iter().any(|o| {
            o.key.to_lowercase() == a || o.label.to_lowercase() == a || o.aliases.iter().any(|x| x.to_lowercase() == a)
        })
    };
    // A lone name of the exercise's own symbols (`omega`, `p_y`) or a constant (`inf`) is
    // vocabulary every prompt and format line names; it is not the answer given away.
    let is_vocabulary = |a: &str| {
        ex.spec.params.iter().map(|p| &p.name).chain(ex.spec.variables.iter().map(|v| &v.name)).any(|n| n == a)
            || ex.spec.variables.iter().any(|v| v.aliases.iter().any(|x| x == a))
            || crate::expr::names::builtin(a).is_some()
    };
    let texts = [
        ("prompt", collapsed(&ex.spec.prompt)),
        ("prompt", collapsed(&ex.prompt_text(&param_sets[0]))),
        ("format", collapsed(&ex.format_text())),
    ];
    let mut flagged = BTreeSet::new();
    for a in &ex.spec.examples.accept {
        let a = collapsed(a);
        if a.chars().filter(|c| !c.is_whitespace()).count() < 3 || is_option(&a) || is_vocabulary(&a) {
            continue;
        }
        for (field, text) in &texts {
            if contains_token(text, &a) && flagged.insert((*field, a.clone())) {
                errs.push(format!(
                    "{field}: it contains the accepted answer '{}' verbatim: the {field} must not state the answer",
                    crate::text::clean(&a)
                ));
            }
        }
    }
    errs
}

/// How a malformed exercise is named: its id if that much can be read, else its place.
fn exercise_label(raw: &str, n: usize) -> String {
    #[derive(serde::Deserialize)]
    struct IdOnly {
        id: String,
    }
    serde_json::from_str::<IdOnly>(raw).map_or_else(|_| format!("#{} in the file", n + 1), |x| x.id)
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

/// One part of a section number: numbers in numeric order, before any letters.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub enum SectionPart {
    Number(u64),
    Text(String),
}

/// The notes' section of an exercise id, in natural order: the id's leading `N.M` (the part
/// before the first `-`) split at the dots, so 2.2 < 2.4 < 2.10 < 2.16 and `10-…` (the
/// chapter as a whole) comes before 10.1.
pub fn section_key(id: &str) -> Vec<SectionPart> {
    let section = id.split_once('-').map_or(id, |(s, _)| s);
    section
        .split('.')
        .map(|p| p.parse().map_or_else(|_| SectionPart::Text(p.to_string()), SectionPart::Number))
        .collect()
}

/// Whether a file is a systems file (`{"systems": [...]}`) rather than a chapter: read
/// from its first key only, without parsing the rest.
fn is_systems_file(text: &str) -> bool {
    use serde::Deserializer;
    use serde::de::{MapAccess, Visitor};
    struct FirstKey<'a>(&'a std::cell::Cell<bool>);
    impl<'de> Visitor<'de> for FirstKey<'_> {
        type Value = ();
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("an object")
        }
        fn visit_map<A: MapAccess<'de>>(self, mut m: A) -> Result<(), A::Error> {
            self.0.set(m.next_key::<String>()?.as_deref() == Some("systems"));
            // Stop here: the deserializer then reports an unfinished map, which is ignored.
            Ok(())
        }
    }
    let found = std::cell::Cell::new(false);
    let _ = serde_json::Deserializer::from_str(text).deserialize_map(FirstKey(&found));
    found.get()
}

/// Compiles the systems of every systems file.
fn load_systems(files: &[&(String, String)], problems: &mut Vec<Problem>) -> Systems {
    let mut systems = Systems::default();
    let mut defined_in: HashMap<String, String> = HashMap::new();
    for (file, text) in files.iter().map(|f| (&f.0, &f.1)) {
        let parsed: SystemsFile = match serde_json::from_str(text) {
            Ok(f) => f,
            Err(e) => {
                problems.push(Problem {
                    file: file.clone(),
                    exercise: None,
                    message: format!("not a valid systems file: {e}"),
                });
                continue;
            }
        };
        for spec in parsed.systems {
            let name = spec.name.clone();
            if !systems.insert(spec) {
                let other = defined_in.get(&name).cloned().unwrap_or_else(|| file.clone());
                let message = if other == *file {
                    format!("system {name} is defined twice")
                } else {
                    format!("system {name} is defined both here and in {other}; rename one of them")
                };
                problems.push(Problem { file: file.clone(), exercise: None, message });
            } else {
                defined_in.insert(name, file.clone());
            }
        }
    }
    systems
}

/// The name of a course folder's manifest.
pub const MANIFEST: &str = "course.json";

/// The chapter-file format this lagrange reads.
pub const FORMAT_VERSION: u32 = 1;

/// A course folder's `course.json`: which course, which version of its variants, which
/// format its chapter files are written in.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    #[serde(default)]
    pub course: Option<String>,
    pub course_version: String,
    pub format_version: u32,
}

impl Default for Manifest {
    /// A folder without a manifest: version "1" of the first format.
    fn default() -> Self {
        Manifest { course: None, course_version: "1".into(), format_version: FORMAT_VERSION }
    }
}

fn is_manifest(file: &str) -> bool {
    Path::new(file).file_name().is_some_and(|n| n == MANIFEST)
}

/// The manifest among the sources (defaults without one); problems go to `problems`.
fn read_manifest(files: &[&(String, String)], problems: &mut Vec<Problem>) -> Manifest {
    let Some((file, text)) = files.first() else { return Manifest::default() };
    let problem = |message: String| Problem { file: file.clone(), exercise: None, message };
    match serde_json::from_str::<Manifest>(text) {
        Ok(m) if m.course_version.trim().is_empty() || m.course_version.chars().any(crate::text::is_unsafe) => {
            problems.push(problem("course_version must be a non-empty printable string, e.g. \"1\"".into()));
            Manifest { course_version: "1".into(), ..m }
        }
        Ok(m) => m,
        Err(e) => {
            problems.push(problem(format!(
                "not a valid manifest ({{\"course_version\": \"1\", \"format_version\": 1}}): {e}"
            )));
            Manifest::default()
        }
    }
}

/// Loads chapter and systems files given as (file name, contents), with the folder's
/// manifest `course.json` if there is one.
pub fn load_sources(sources: &[(String, String)]) -> Loaded {
    load_layers(&[sources])
}

/// Loads layers of course files, each a folder's (file name, contents): the bundled course
/// first, then an instructor's folder that adds to it. Systems and exercises of all layers
/// are one course (an exercise of a later layer may use an earlier layer's system); a
/// system name or exercise id defined twice is a problem naming both files; a chapter of a
/// later layer with a number an earlier one has adds its exercises to that chapter. The
/// manifest of the last layer that has one gives the course version.
pub fn load_layers(layers: &[&[(String, String)]]) -> Loaded {
    let mut problems = Vec::new();
    let mut manifest = Manifest::default();
    let mut manifest_file = MANIFEST.to_string();
    // Each file with the layer it came from (names may repeat across layers).
    let mut sources: Vec<(usize, &(String, String))> = Vec::new();
    for (n, layer) in layers.iter().enumerate() {
        let (manifests, files): (Vec<_>, Vec<_>) = layer.iter().partition(|(f, _)| is_manifest(f));
        if let Some((file, _)) = manifests.first() {
            manifest = read_manifest(&manifests, &mut problems);
            manifest_file.clone_from(file);
            if manifest.format_version != FORMAT_VERSION {
                break;
            }
        }
        sources.extend(files.into_iter().map(|f| (n, f)));
    }
    if manifest.format_version != FORMAT_VERSION {
        // Chapter files of another format would be misread: load nothing, say why.
        let file = manifest_file;
        let why = if manifest.format_version > FORMAT_VERSION { "newer than" } else { "not" };
        problems.push(Problem {
            file,
            exercise: None,
            message: format!(
                "format_version {} is {why} the chapter-file format this lagrange reads ({FORMAT_VERSION}); nothing was loaded",
                manifest.format_version
            ),
        });
        return Loaded { course: Course { version: manifest.course_version, ..Course::default() }, problems };
    }
    let (system_files, chapter_files): (Vec<_>, Vec<_>) =
        sources.into_iter().partition(|(_, (_, t))| is_systems_file(t));
    let system_files: Vec<&(String, String)> = system_files.into_iter().map(|(_, f)| f).collect();
    let systems = load_systems(&system_files, &mut problems);
    let mut chapters: Vec<Chapter> = Vec::new();
    // The layer each chapter number was first defined in.
    let mut chapter_layer: HashMap<String, (usize, String)> = HashMap::new();
    let mut ids: HashMap<String, String> = HashMap::new();
    for (layer, (file, text)) in chapter_files {
        let problem = |exercise: Option<String>, message: String| Problem { file: file.clone(), exercise, message };
        let Some((number, title, specs)) = parse_chapter(file, text, &mut problems) else { continue };
        if let Some(c) = format!("{number}{title}").chars().find(|&c| crate::text::is_unsafe(c)) {
            problems.push(problem(
                None,
                format!("the chapter number or title contains the control character U+{:04X}", c as u32),
            ));
            continue;
        }
        let merge_into = match chapter_layer.get(&number) {
            Some((l, other)) if *l == layer => {
                problems.push(problem(None, format!("chapter {number} is defined in {other} too")));
                continue;
            }
            Some(_) => chapters.iter().position(|c| c.number == number),
            None => {
                chapter_layer.insert(number.clone(), (layer, file.clone()));
                None
            }
        };
        let mut exercises = Vec::new();
        for spec in specs {
            if let Some(other) = ids.insert(spec.id.clone(), file.clone()) {
                problems.push(problem(Some(spec.id.clone()), format!("duplicate id (also in {other})")));
                continue;
            }
            match build(&spec, &number, file, &systems) {
                Ok(mut ex) => {
                    ex.layer = layer;
                    exercises.push(ex);
                }
                Err(errs) => {
                    problems.extend(dedup(errs).into_iter().map(|message| problem(Some(spec.id.clone()), message)));
                }
            }
        }
        match merge_into {
            Some(i) => chapters[i].exercises.extend(exercises),
            None => chapters.push(Chapter { number, title, exercises }),
        }
    }
    chapters.sort_by_key(|c| chapter_order(&c.number));
    // The notes' order in every chapter: by section, then as written (a stable sort), so the
    // TUI, `list` and everything else see one order, added layers included.
    for c in &mut chapters {
        c.exercises.sort_by_key(|e| section_key(e.id()));
    }
    Loaded { course: Course { version: manifest.course_version, chapters, systems }, problems }
}

/// A chapter file's number, title and exercise specs. A well-formed file is parsed in one
/// pass; otherwise its outline first and each exercise on its own, so that a type error in
/// one exercise is reported against that exercise (with its line) and the others load.
fn parse_chapter(file: &str, text: &str, problems: &mut Vec<Problem>) -> Option<(String, String, Vec<ExerciseSpec>)> {
    #[derive(serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Whole {
        chapter: String,
        title: String,
        exercises: Vec<ExerciseSpec>,
    }
    if let Ok(w) = serde_json::from_str::<Whole>(text) {
        return Some((w.chapter, w.title, w.exercises));
    }
    let outline: ChapterFile = match serde_json::from_str(text) {
        Ok(c) => c,
        Err(e) => {
            problems.push(Problem {
                file: file.to_string(),
                exercise: None,
                message: format!("not a valid chapter file: {e}"),
            });
            return None;
        }
    };
    let mut specs = Vec::new();
    for (n, raw) in outline.exercises.iter().enumerate() {
        match serde_json::from_str::<ExerciseSpec>(raw.get()) {
            Ok(spec) => specs.push(spec),
            Err(e) => problems.push(Problem {
                file: file.to_string(),
                exercise: Some(exercise_label(raw.get(), n)),
                message: format!("{} ({})", error_text(&e), position(text, raw.get(), &e)),
            }),
        }
    }
    Some((outline.chapter, outline.title, specs))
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
    load_dir_over(dir, &[])
}

/// The bundled course's files, named as `validate` and messages show them.
pub fn bundled_sources() -> Vec<(String, String)> {
    super::BUNDLED.iter().map(|(name, text)| (format!("exercises/{name}"), text.to_string())).collect()
}

/// Loads a directory's files on top of `base` (the bundled course's sources, or nothing).
pub fn load_dir_over(dir: &Path, base: &[(String, String)]) -> Result<Loaded, String> {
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
    let mut loaded = load_layers(&[base, &sources]);
    problems.append(&mut loaded.problems);
    loaded.problems = problems;
    let nothing = if base.is_empty() { loaded.course.chapters.is_empty() } else { sources.is_empty() };
    if nothing && loaded.problems.is_empty() {
        loaded.problems.push(Problem {
            file: dir.display().to_string(),
            exercise: None,
            message: if base.is_empty() {
                "no chapter files (*.json) here".into()
            } else {
                "no chapter or systems files (*.json) here".into()
            },
        });
    }
    Ok(loaded)
}
