//! Judging one answer to one exercise: the sample points and references for the student's
//! parameters, the answer kind's judgement, and the verdict a front end shows.
//!
//! This is the one place answers are judged; the TUI, `lagrange check` and `lagrange grade`
//! all call [`check`].

use super::Exercise;
use super::sampling;
use crate::answer::{Disclosure, Judging, Message, Named, Outcome, SamplePoint, Verdict};
use crate::numbers::Num;
use std::sync::Arc;

/// Checks `input` against exercise `ex` with parameter values `params`, with feedback that
/// discloses everything (for instructors, `validate` and tests; front ends that face
/// students use [`check_with`]).
pub fn check(ex: &Exercise, params: &[f64], input: &str) -> Verdict {
    judge(ex, params, input, true, Disclosure::Values, None)
}

/// [`check`] with feedback rendered at `disclosure`; sample values of the reference are
/// reported only at [`Disclosure::Values`].
pub fn check_with(ex: &Exercise, params: &[f64], input: &str, disclosure: Disclosure) -> Verdict {
    judge(ex, params, input, true, disclosure, None)
}

/// [`check_with`] without the per-point values (`Verdict::samples` left empty): what grading
/// a class needs, at a dozen fewer allocations per answer.
pub fn check_summary(ex: &Exercise, params: &[f64], input: &str, disclosure: Disclosure) -> Verdict {
    judge(ex, params, input, false, disclosure, None)
}

/// [`check_with`] on samples computed before (grading computes a class's value answers'
/// references once, for copy detection, and judges with them).
pub fn check_prepared(
    ex: &Exercise,
    params: &[f64],
    samples: Arc<sampling::Samples>,
    input: &str,
    disclosure: Disclosure,
) -> Verdict {
    judge(ex, params, input, true, disclosure, Some(samples))
}

fn judge(
    ex: &Exercise,
    params: &[f64],
    input: &str,
    with_samples: bool,
    disclosure: Disclosure,
    prepared: Option<Arc<sampling::Samples>>,
) -> Verdict {
    let mut v = Verdict {
        id: ex.id().to_string(),
        verdict: Outcome::Invalid,
        feedback: String::new(),
        disclosure,
        message: Message::new(),
        parsed: None,
        error: None,
        score: 0.0,
        tolerance: ex.tolerance,
        params: Named { names: ex.param_names(), values: params.to_vec() },
        dimension_problem: None,
        samples: Vec::new(),
    };
    let samples = match prepared.map_or_else(|| sampling::samples_cached(ex, params), Ok) {
        Ok(s) => s,
        Err(e) => {
            v.message = Message::format(format!("this exercise cannot be checked: {e}"));
            v.disclose(disclosure);
            return v;
        }
    };
    if let Some(used) = forbidden_use(ex, input) {
        v.verdict = Outcome::Incorrect;
        v.message = Message::format(format!(
            "This exercise asks for an answer without {used}, and yours uses it: write it in the other symbols."
        ));
        v.disclose(disclosure);
        return v;
    }
    // A probe that lands on a sample point (always, with one variable) has its reference;
    // any other is computed once per variant (`Exercise::reference_probe`).
    let reference_at = |p: &[f64]| {
        let same = |q: &Vec<f64>| q.len() == p.len() && q.iter().zip(p).all(|(a, b)| a.to_bits() == b.to_bits());
        match samples.points.iter().position(same) {
            Some(i) => samples.references.get(i).cloned(),
            None => ex.reference_probe(params, p),
        }
    };
    let admissible = |p: &[f64]| ex.constraints_hold(params, p);
    let names = ex.point_names();
    let cx = Judging {
        scope: &ex.scope,
        names: &names,
        points: &samples.points,
        references: &samples.references,
        tolerance: ex.tolerance,
        reference_at: &reference_at,
        admissible: &admissible,
        system: ex.model().system(),
    };
    let j = ex.kind().judge(input, &cx);
    if with_samples && !j.got.is_empty() {
        v.samples = samples
            .points
            .iter()
            .zip(&samples.references)
            .zip(&j.got)
            .map(|((p, r), g)| SamplePoint {
                at: Named { names: names.clone(), values: p.clone() },
                // The reference's values are shown only where everything may be.
                expected: if disclosure >= Disclosure::Values {
                    r.numbers().iter().map(|x| Num(*x)).collect()
                } else {
                    Vec::new()
                },
                got: g.iter().map(|x| Num(*x)).collect(),
            })
            .collect();
    }
    v.verdict = j.outcome;
    v.message = match too_few_digits(ex, input) {
        Some(note) if j.outcome == Outcome::Incorrect => j.feedback.prefixed(format!("{note} ")),
        _ => j.feedback,
    };
    // The dimension comes first; the verdict stays the value's.
    if j.outcome != Outcome::Invalid
        && let Some(dims) = ex.dimensions.as_deref()
        && let Some(note) = dims.note_naming(&j.formulas, &|c| component_name(ex, c))
    {
        v.dimension_problem = Some(note.render(Disclosure::Values).trim_end().to_string());
        v.message = note.and(v.message);
    }
    v.disclose(disclosure);
    v.parsed = j.parsed;
    v.error = j.error;
    v.score = j.score;
    v
}

/// How a dimension message names component `c` of the answer.
fn component_name(ex: &Exercise, c: usize) -> String {
    match ex.answer() {
        crate::answer::AnswerSpec::Matrix(m) if m.cols > 0 => format!("entry ({}, {})", c / m.cols + 1, c % m.cols + 1),
        crate::answer::AnswerSpec::Equations(e) if c < e.coordinates.len() => {
            format!("the equation for {}", e.coordinates[c])
        }
        _ => format!("component {}", c + 1),
    }
}

/// The first forbidden symbol the answer uses, as students see it written.
fn forbidden_use(ex: &Exercise, input: &str) -> Option<String> {
    if ex.forbidden().is_empty() {
        return None;
    }
    let used = crate::expr::builtins_used(input).ok()?;
    ex.forbidden().iter().find(|f| used.contains(f)).map(|f| super::exercise::shown_symbol(f))
}

/// For an exercise that asks for significant figures, the numbers typed with fewer.
fn too_few_digits(ex: &Exercise, input: &str) -> Option<String> {
    let d = usize::from(ex.tolerance.digits?);
    let short: Vec<String> = crate::expr::bare_numbers(input)
        .into_iter()
        .filter_map(|n| {
            let k = crate::expr::significant_digits(&n);
            (k < d).then(|| format!("{} has {k}", crate::text::clean(&n)))
        })
        .collect();
    (!short.is_empty()).then(|| format!("Give {d} significant figures: {}.", short.join(", ")))
}
