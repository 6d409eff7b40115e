//! From answer text to [`Verdict`]: parse by answer kind, evaluate at the sample points the
//! course draws, compare with the reference the core computes there, explain mistakes.
//!
//! This is the one place answers are judged; the TUI, `lagrange check` and `lagrange grade`
//! all call [`check`].

use super::expr::{Expr, ParseError, parse_formula, parse_index, parse_list};
use super::feedback::{Diagnosis, close, diagnose, factor_message, short};
use super::index::IndexForm;
use crate::course::Exercise;
use crate::course::references::Value;
use crate::course::sampling::{self, Samples};
use crate::course::schema::{AnswerSpec, Tolerance};
use serde::Serialize;
use std::sync::Arc;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    Correct,
    Incorrect,
    /// The answer could not be read or has the wrong form; it counts as no attempt.
    Invalid,
}

/// A number in a report: JSON has no infinity, so non-finite values are written as strings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl Serialize for Num {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        if self.0 == self.0.trunc() && self.0.abs() < 1e15 {
            s.serialize_i64(self.0 as i64)
        } else if self.0.is_finite() {
            s.serialize_f64(self.0)
        } else {
            s.serialize_str(&crate::answer::expr::format_number(self.0))
        }
    }
}

/// Named values, written as a JSON object in their given order. The names are shared by
/// all points of a verdict, so reporting 81 index assignments costs no string copies.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Named {
    pub names: Arc<[String]>,
    pub values: Vec<f64>,
}

impl Named {
    pub fn get(&self, name: &str) -> Option<f64> {
        self.names.iter().position(|n| n == name).and_then(|i| self.values.get(i).copied())
    }
}

impl Serialize for Named {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.values.len()))?;
        for (k, v) in self.names.iter().zip(&self.values) {
            m.serialize_entry(k, &Num(*v))?;
        }
        m.end()
    }
}

/// One comparison point: where, what the core computed, what the answer gave.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SamplePoint {
    /// Variable values (or free-index values) at this point, in declaration order.
    pub at: Named,
    pub expected: Vec<Num>,
    pub got: Vec<Num>,
}

/// Where an unreadable answer went wrong.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InputError {
    pub message: String,
    /// 1-based display column.
    pub column: usize,
    /// Display width of the offending text (at least 1).
    pub width: usize,
    pub suggestion: Option<String>,
    /// The answer with a caret line under the problem.
    pub display: String,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    pub id: String,
    pub verdict: Outcome,
    /// What to tell the student.
    pub feedback: String,
    /// The answer as the tool read it, in canonical form.
    pub parsed: Option<String>,
    pub error: Option<InputError>,
    /// Fraction of the answer that is right (partial credit for lists and sets).
    pub score: f64,
    pub tolerance: Tolerance,
    /// Parameter values the reference was computed with.
    pub params: Named,
    pub samples: Vec<SamplePoint>,
}

impl Verdict {
    fn new(ex: &Exercise, params: &[f64]) -> Self {
        Verdict {
            id: ex.id().to_string(),
            verdict: Outcome::Invalid,
            feedback: String::new(),
            parsed: None,
            error: None,
            score: 0.0,
            tolerance: ex.tolerance,
            params: Named { names: ex.param_names(), values: params.to_vec() },
            samples: Vec::new(),
        }
    }

    fn invalid(mut self, message: impl Into<String>) -> Self {
        self.verdict = Outcome::Invalid;
        self.feedback = message.into();
        self
    }

    fn parse_failed(mut self, src: &str, e: &ParseError) -> Self {
        self.error = Some(InputError {
            message: e.message.clone(),
            column: e.column(src),
            width: e.width(src),
            suggestion: e.suggestion.clone(),
            display: e.render(src),
        });
        let mut msg = format!("could not read the answer: {} (column {})", e.message, e.column(src));
        if let Some(s) = &e.suggestion {
            msg.push_str(&format!("; did you mean {s}?"));
        }
        self.invalid(msg)
    }

    fn judged(mut self, score: f64, feedback: String) -> Self {
        self.score = score;
        self.verdict = if score >= 1.0 { Outcome::Correct } else { Outcome::Incorrect };
        self.feedback = feedback;
        self
    }
}

/// Checks `input` against exercise `ex` with parameter values `params`.
pub fn check(ex: &Exercise, params: &[f64], input: &str) -> Verdict {
    let v = Verdict::new(ex, params);
    match ex.answer() {
        AnswerSpec::Index { .. } => check_index(ex, params, input, v),
        AnswerSpec::Choice { .. } => check_choice(ex, params, input, v),
        _ => check_numeric(ex, params, input, v),
    }
}

fn point_text(ex: &Exercise, point: &[f64]) -> String {
    ex.spec
        .variables
        .iter()
        .zip(point)
        .map(|(v, x)| format!("{} = {}", v.name, short(*x)))
        .collect::<Vec<_>>()
        .join(", ")
}

fn at_point(ex: &Exercise, point: &[f64]) -> String {
    if point.is_empty() { String::new() } else { format!(" at {}", point_text(ex, point)) }
}

fn reference_numbers(v: &Value) -> &[f64] {
    match v {
        Value::Numbers(x) => x,
        Value::Choice(_) => &[],
    }
}

/// Explains a wrong component given its diagnosis.
fn explain(d: &Diagnosis, ex: &Exercise, s: &Samples, got: &[f64], want: &[f64]) -> String {
    match *d {
        Diagnosis::Correct => "correct".into(),
        Diagnosis::Undefined(i) if got[i].is_infinite() => format!(
            "your answer is infinite{} but the correct value is finite ({})",
            at_point(ex, &s.points[i]),
            short(want[i])
        ),
        Diagnosis::Undefined(i) => format!(
            "your answer is undefined{} (a square root or logarithm of a negative number, or a division by zero?) where the correct value is {}",
            at_point(ex, &s.points[i]),
            short(want[i])
        ),
        Diagnosis::Sign => "the sign is wrong".into(),
        Diagnosis::Reciprocal => "your answer is the reciprocal of the correct one".into(),
        Diagnosis::Factor(c) => factor_message(c),
        Diagnosis::Close(rel) => format!(
            "close, but off by a relative {} (the tolerance is {}): use exact values such as sqrt(2) or pi instead of decimals",
            short(rel),
            short(ex.tolerance.rel)
        ),
        Diagnosis::Differs(i) => format!(
            "it differs from the correct value{}: yours is {}, the correct one {}",
            at_point(ex, &s.points[i]),
            short(got[i]),
            short(want[i])
        ),
    }
}

/// Which variables change `f` (values at the base points vs. with one variable swapped).
fn dependence(ex: &Exercise, params: &[f64], s: &Samples, f: &dyn Fn(&[f64]) -> Option<f64>) -> Vec<bool> {
    let n = ex.spec.variables.len();
    let mut out = vec![false; n];
    let pairs = s.points.len().saturating_sub(1).min(4);
    for (var, dep) in out.iter_mut().enumerate() {
        for a in 0..pairs {
            let mut q = s.points[a].clone();
            q[var] = s.points[a + 1][var];
            if !ex.constraints_hold(params, &q) {
                continue;
            }
            if let (Some(x), Some(y)) = (f(&s.points[a]), f(&q))
                && !close(x, y, ex.tolerance)
            {
                *dep = true;
                break;
            }
        }
    }
    out
}

/// A note on variables the answer wrongly uses or leaves out, if any.
fn dependency_note(ex: &Exercise, params: &[f64], s: &Samples, expr: &Expr, component: usize) -> Option<String> {
    if ex.spec.variables.is_empty() || s.points.len() < 2 {
        return None;
    }
    let reference = |p: &[f64]| match ex.reference(params, p, &[]) {
        Ok(Value::Numbers(v)) => v.get(component).copied(),
        _ => None,
    };
    let student = |p: &[f64]| Some(expr.eval(p)).filter(|x| x.is_finite());
    let r = dependence(ex, params, s, &reference);
    let st = dependence(ex, params, s, &student);
    let names = |pick: &dyn Fn(usize) -> bool| -> Vec<String> {
        (0..r.len()).filter(|&i| pick(i)).map(|i| ex.spec.variables[i].name.clone()).collect()
    };
    let missing = names(&|i| r[i] && !st[i]);
    let extra = names(&|i| st[i] && !r[i]);
    let mut notes = Vec::new();
    if !missing.is_empty() {
        notes.push(format!("your answer does not depend on {}, but the correct one does", missing.join(", ")));
    }
    if !extra.is_empty() {
        notes.push(format!("your answer depends on {}, but the correct one does not", extra.join(", ")));
    }
    (!notes.is_empty()).then(|| notes.join("; "))
}

/// What an explanation needs besides the values: the exercise, its parameters, the points.
struct Ctx<'a> {
    ex: &'a Exercise,
    params: &'a [f64],
    s: &'a Samples,
}

/// Explains component `c` (answer `e`), adding a note on variable dependence when the
/// values alone do not tell the story.
fn diagnosis_with_dependency(cx: &Ctx, d: &Diagnosis, e: &Expr, c: usize, got: &[f64], want: &[f64]) -> String {
    let base = explain(d, cx.ex, cx.s, got, want);
    match d {
        Diagnosis::Differs(_) | Diagnosis::Factor(_) => match dependency_note(cx.ex, cx.params, cx.s, e, c) {
            Some(note) => format!("{note}; {base}"),
            None => base,
        },
        _ => base,
    }
}

fn check_numeric(ex: &Exercise, params: &[f64], input: &str, v: Verdict) -> Verdict {
    let spec = ex.answer();
    let exprs: Vec<Expr> = match spec {
        AnswerSpec::Number {} | AnswerSpec::Formula {} => match parse_formula(input, &ex.scope) {
            Ok(e) => vec![e],
            Err(e) => return v.parse_failed(input, &e),
        },
        _ => match parse_list(input, &ex.scope) {
            Ok(list) => list,
            Err(e) => return v.parse_failed(input, &e),
        },
    };
    let want_len = spec.reference_len().unwrap_or(1);
    let mut v = v;
    v.parsed = Some(if exprs.len() == 1 && matches!(spec, AnswerSpec::Number {} | AnswerSpec::Formula {}) {
        exprs[0].to_string()
    } else {
        format!("({})", exprs.iter().map(|e| e.to_string()).collect::<Vec<_>>().join(", "))
    });
    if exprs.len() != want_len {
        return v.invalid(format!(
            "expected {want_len} {}, got {}: {}",
            if want_len == 1 { "value" } else { "values separated by commas" },
            exprs.len(),
            spec.default_format()
        ));
    }
    let samples = match sampling::sample_cached(ex, params) {
        Ok(s) => s,
        Err(e) => return v.invalid(format!("this exercise cannot be checked: {e}")),
    };
    // got[c][i]: component c at sample i.
    let got: Vec<Vec<f64>> = {
        let mut scratch = Vec::new();
        exprs.iter().map(|e| samples.points.iter().map(|p| e.eval_with(p, &mut scratch)).collect()).collect()
    };
    let want: Vec<Vec<f64>> = (0..want_len)
        .map(|c| samples.references.iter().map(|r| reference_numbers(r).get(c).copied().unwrap_or(f64::NAN)).collect())
        .collect();
    let names = ex.variable_names();
    v.samples = samples
        .points
        .iter()
        .enumerate()
        .map(|(i, p)| SamplePoint {
            at: Named { names: names.clone(), values: p.clone() },
            expected: (0..want_len).map(|c| Num(want[c][i])).collect(),
            got: (0..want_len).map(|c| Num(got[c][i])).collect(),
        })
        .collect();
    let tol = ex.tolerance;
    match spec {
        AnswerSpec::Number {} | AnswerSpec::Formula {} => {
            let d = diagnose(&got[0], &want[0], tol);
            if d == Diagnosis::Correct {
                return v.judged(1.0, "Correct.".into());
            }
            let msg = diagnosis_with_dependency(&Ctx { ex, params, s: &samples }, &d, &exprs[0], 0, &got[0], &want[0]);
            v.judged(0.0, capitalize(&msg))
        }
        AnswerSpec::List { .. } | AnswerSpec::Vector { .. } => {
            let mut wrong = Vec::new();
            let mut first_message = None;
            for c in 0..want_len {
                let d = diagnose(&got[c], &want[c], tol);
                if d != Diagnosis::Correct {
                    if first_message.is_none() {
                        let msg = diagnosis_with_dependency(
                            &Ctx { ex, params, s: &samples },
                            &d,
                            &exprs[c],
                            c,
                            &got[c],
                            &want[c],
                        );
                        first_message = Some(format!("Component {}: {msg}.", c + 1));
                    }
                    wrong.push(c + 1);
                }
            }
            let Some(first) = first_message else {
                return v.judged(1.0, "Correct.".into());
            };
            let right = want_len - wrong.len();
            let score = right as f64 / want_len as f64;
            let mut msg = format!("{right} of {want_len} components are right. {first}");
            if wrong.len() > 1 {
                let rest: Vec<String> = wrong[1..].iter().map(|c| c.to_string()).collect();
                msg.push_str(&format!(" Also wrong: component {}.", rest.join(", ")));
            }
            v.judged(score, msg)
        }
        AnswerSpec::Set { .. } => judge_set(ex, params, &samples, &exprs, &got, &want, v),
        AnswerSpec::Direction { .. } => judge_direction(ex, &samples, &got, &want, v),
        AnswerSpec::Index { .. } | AnswerSpec::Choice { .. } => v.invalid("internal: wrong checker for this kind"),
    }
}

/// Sets: at every point the answer's values must equal the reference values as multisets.
/// An element counts as right when it matches some reference element at every point.
fn judge_set(
    ex: &Exercise,
    params: &[f64],
    s: &Samples,
    exprs: &[Expr],
    got: &[Vec<f64>],
    want: &[Vec<f64>],
    v: Verdict,
) -> Verdict {
    let n = want.len();
    let tol = ex.tolerance;
    let points = s.points.len();
    let matches = |c: usize, r: usize| (0..points).all(|i| close(got[c][i], want[r][i], tol));
    // Maximum matching by trying every assignment (n ≤ 16, but sets are tiny: greedy with
    // augmenting is enough for these sizes).
    let mut owner: Vec<Option<usize>> = vec![None; n];
    fn augment(c: usize, seen: &mut [bool], owner: &mut [Option<usize>], m: &dyn Fn(usize, usize) -> bool) -> bool {
        for r in 0..owner.len() {
            if !seen[r] && m(c, r) {
                seen[r] = true;
                if owner[r].is_none_or(|o| augment(o, seen, owner, m)) {
                    owner[r] = Some(c);
                    return true;
                }
            }
        }
        false
    }
    let mut right = 0;
    let mut matched_answer = vec![false; n];
    for c in 0..n {
        let mut seen = vec![false; n];
        if augment(c, &mut seen, &mut owner, &matches) {
            right += 1;
        }
    }
    for o in owner.iter().flatten() {
        matched_answer[*o] = true;
    }
    if right == n {
        return v.judged(1.0, "Correct.".into());
    }
    let mut parts = vec![format!("{right} of {n} elements are right")];
    if right > 0 {
        let good: Vec<String> = (0..n).filter(|&c| matched_answer[c]).map(|c| exprs[c].to_string()).collect();
        parts.push(format!("right: {}", good.join(", ")));
    }
    // Explain the first unmatched element against the nearest missing reference element.
    let misfit = |c: usize, r: usize| {
        (0..points).map(|i| (got[c][i] - want[r][i]).abs() / want[r][i].abs().max(1e-300)).sum::<f64>()
    };
    if let Some(c) = (0..n).find(|&c| !matched_answer[c]) {
        let missing = (0..n).filter(|&r| owner[r].is_none());
        if let Some(r) = missing.min_by(|&a, &b| misfit(c, a).total_cmp(&misfit(c, b))) {
            let d = diagnose(&got[c], &want[r], tol);
            let why = diagnosis_with_dependency(&Ctx { ex, params, s }, &d, &exprs[c], r, &got[c], &want[r]);
            parts.push(format!("for {}, compared with the nearest missing value: {why}", exprs[c]));
        }
    }
    v.judged(right as f64 / n as f64, capitalize(&parts.join("; ")))
}

/// `x` scaled so that its largest component is ±1, or None for the zero vector. Scaling
/// first keeps norms and dot products finite and exact for any magnitude from the smallest
/// subnormal to the largest double (1e-170 or 1e160 squared would underflow or overflow).
fn scaled(x: &[f64]) -> Option<Vec<f64>> {
    let m = x.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    (m > 0.0 && m.is_finite()).then(|| x.iter().map(|a| a / m).collect())
}

/// Sine and cosine of the angle between two non-zero vectors given scaled (see [`scaled`]).
/// The sine comes from the part of `g` orthogonal to `w`, accurate for nearly parallel
/// vectors where `1 − cos²` would lose half the digits. NaN in, NaN out.
fn sin_cos(g: &[f64], w: &[f64]) -> (f64, f64) {
    let norm = |x: &[f64]| x.iter().map(|a| a * a).sum::<f64>().sqrt();
    let (ng, nw) = (norm(g), norm(w));
    let proj = g.iter().zip(w).map(|(a, b)| a * b).sum::<f64>() / nw;
    let perp = g.iter().zip(w).map(|(a, b)| a - proj * b / nw).map(|x| x * x).sum::<f64>().sqrt();
    (perp / ng, proj / ng)
}

/// Directions: parallel (either sense) to the reference at every point. Every comparison
/// is written so that NaN fails it.
fn judge_direction(ex: &Exercise, s: &Samples, got: &[Vec<f64>], want: &[Vec<f64>], v: Verdict) -> Verdict {
    let n = want.len();
    let tol = ex.tolerance.rel.max(1e-12);
    for i in 0..s.points.len() {
        let g: Vec<f64> = (0..n).map(|c| got[c][i]).collect();
        let w: Vec<f64> = (0..n).map(|c| want[c][i]).collect();
        if g.iter().any(|x| !x.is_finite()) {
            return v.judged(0.0, format!("A component of your vector is undefined{}.", at_point(ex, &s.points[i])));
        }
        let Some(g) = scaled(&g) else {
            return v.judged(0.0, "The zero vector has no direction: give a non-zero vector.".into());
        };
        let Some(w) = scaled(&w).filter(|w| w.iter().all(|x| x.is_finite())) else {
            return v.invalid("this exercise cannot be checked: its reference direction is zero or undefined");
        };
        let (sin, cos) = sin_cos(&g, &w);
        if sin <= tol {
            continue;
        }
        let angle = sin.atan2(cos.abs()).to_degrees();
        let mut msg = if sin < 1e-2 {
            format!(
                "Very nearly parallel (the angle is {}°) but outside the tolerance: use exact values such as sqrt(2) instead of decimals",
                short(angle)
            )
        } else if angle.is_finite() {
            format!("Not parallel to the correct direction: the angle between them is {}°", short(angle))
        } else {
            "Not parallel to the correct direction".to_string()
        };
        // A single flipped sign is a common slip: say which component.
        for c in 0..n {
            let mut flipped = g.clone();
            flipped[c] = -flipped[c];
            if g[c] != 0.0 && sin_cos(&flipped, &w).0 <= tol {
                msg = if n == 2 {
                    "The two components have the wrong relative sign: the sizes are right".to_string()
                } else {
                    format!("Component {} has the wrong sign relative to the others", c + 1)
                };
                break;
            }
        }
        return v.judged(0.0, format!("{msg}{}.", at_point(ex, &s.points[i])));
    }
    v.judged(1.0, "Correct (any non-zero multiple is accepted).".into())
}

fn check_index(ex: &Exercise, params: &[f64], input: &str, mut v: Verdict) -> Verdict {
    let expr = match parse_index(input) {
        Ok(e) => e,
        Err(e) => return v.parse_failed(input, &e),
    };
    v.parsed = Some(expr.to_string());
    let form = match IndexForm::new(&expr) {
        Ok(f) => f,
        Err(e) => return v.invalid(capitalize(&e.to_string())),
    };
    let declared = ex.free_indices();
    let mut sorted = declared.clone();
    sorted.sort_unstable();
    if form.free != sorted {
        let list = |x: &[char]| {
            if x.is_empty() { "none".to_string() } else { x.iter().map(char::to_string).collect::<Vec<_>>().join(",") }
        };
        return v.judged(
            0.0,
            format!(
                "Your answer has free indices {}, but it must have {}: an index that appears once on the left must appear once in every term on the right",
                list(&form.free),
                list(&declared)
            ),
        );
    }
    let samples = match sampling::index_samples_cached(ex, params) {
        Ok(s) => s,
        Err(e) => return v.invalid(format!("this exercise cannot be checked: {e}")),
    };
    // The form orders its free indices alphabetically; the exercise declares an order.
    let order: Vec<usize> = form.free.iter().map(|c| declared.iter().position(|d| d == c).unwrap_or(0)).collect();
    let mut values = vec![0usize; order.len()];
    let got: Vec<f64> = samples
        .assignments
        .iter()
        .map(|a| {
            for (v, &k) in values.iter_mut().zip(&order) {
                *v = a[k];
            }
            form.eval(&values)
        })
        .collect();
    let names: Arc<[String]> = declared.iter().map(char::to_string).collect();
    v.samples = samples
        .assignments
        .iter()
        .zip(&samples.references)
        .zip(&got)
        .map(|((a, r), g)| SamplePoint {
            at: Named { names: names.clone(), values: a.iter().map(|&x| x as f64).collect() },
            expected: vec![Num(*r)],
            got: vec![Num(*g)],
        })
        .collect();
    let d = diagnose(&got, &samples.references, ex.tolerance);
    let msg = match d {
        Diagnosis::Correct => return v.judged(1.0, format!("Correct on all {} index assignments.", got.len())),
        Diagnosis::Sign => "The sign is wrong (check the order of the indices in each δ pair)".to_string(),
        Diagnosis::Factor(c) => capitalize(&factor_message(c)),
        _ => {
            let i = (0..got.len()).find(|&i| !close(got[i], samples.references[i], ex.tolerance)).unwrap_or(0);
            let at: Vec<String> =
                declared.iter().zip(&samples.assignments[i]).map(|(c, x)| format!("{c}={x}")).collect();
            let bad = (0..got.len()).filter(|&i| !close(got[i], samples.references[i], ex.tolerance)).count();
            format!(
                "Wrong on {bad} of {} index assignments; e.g. at {}: yours is {}, the correct value {}",
                got.len(),
                at.join(", "),
                short(got[i]),
                short(samples.references[i])
            )
        }
    };
    v.judged(0.0, msg)
}

fn check_choice(ex: &Exercise, params: &[f64], input: &str, mut v: Verdict) -> Verdict {
    let AnswerSpec::Choice { options } = ex.answer() else {
        return v.invalid("internal: not a choice");
    };
    let typed = input.trim().to_lowercase();
    let chosen = options.iter().find(|o| {
        o.key.to_lowercase() == typed
            || o.label.to_lowercase() == typed
            || o.aliases.iter().any(|a| a.to_lowercase() == typed)
    });
    let keys: Vec<&str> = options.iter().map(|o| o.key.as_str()).collect();
    let Some(chosen) = chosen else {
        if typed.is_empty() {
            return v.invalid(format!("the answer is empty: choose one of {}", keys.join(", ")));
        }
        let typed = crate::text::clean(input.trim());
        return v.invalid(format!("'{typed}' is not an option: choose one of {}", keys.join(", ")));
    };
    v.parsed = Some(format!("{} ({})", chosen.key, chosen.label));
    let reference = match ex.reference(params, &[], &[]) {
        Ok(Value::Choice(k)) => k,
        Ok(_) => return v.invalid("this exercise cannot be checked: its model does not answer with an option"),
        Err(e) => return v.invalid(format!("this exercise cannot be checked: {e}")),
    };
    if chosen.key == reference {
        v.judged(1.0, "Correct.".into())
    } else {
        v.judged(0.0, format!("Not {}. Look at the hints, then try again.", chosen.label))
    }
}

fn capitalize(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().collect::<String>() + c.as_str(),
        None => String::new(),
    }
}
