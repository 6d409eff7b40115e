//! Judging one answer to one exercise: the sample points and references for the student's
//! parameters, the answer kind's judgement, and the verdict a front end shows.
//!
//! This is the one place answers are judged; the TUI, `lagrange check` and `lagrange grade`
//! all call [`check`].

use super::Exercise;
use super::sampling;
use crate::answer::{Judging, Named, Outcome, SamplePoint, Verdict};
use crate::numbers::Num;

/// Checks `input` against exercise `ex` with parameter values `params`.
pub fn check(ex: &Exercise, params: &[f64], input: &str) -> Verdict {
    let mut v = Verdict {
        id: ex.id().to_string(),
        verdict: Outcome::Invalid,
        feedback: String::new(),
        parsed: None,
        error: None,
        score: 0.0,
        tolerance: ex.tolerance,
        params: Named { names: ex.param_names(), values: params.to_vec() },
        samples: Vec::new(),
    };
    let samples = match sampling::samples_cached(ex, params) {
        Ok(s) => s,
        Err(e) => {
            v.feedback = format!("this exercise cannot be checked: {e}");
            return v;
        }
    };
    let reference_at = |p: &[f64]| ex.reference(params, p).ok();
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
    if !j.got.is_empty() {
        v.samples = samples
            .points
            .iter()
            .zip(&samples.references)
            .zip(&j.got)
            .map(|((p, r), g)| SamplePoint {
                at: Named { names: names.clone(), values: p.clone() },
                expected: r.numbers().iter().map(|x| Num(*x)).collect(),
                got: g.iter().map(|x| Num(*x)).collect(),
            })
            .collect();
    }
    v.verdict = j.outcome;
    v.feedback = j.feedback;
    v.parsed = j.parsed;
    v.error = j.error;
    v.score = j.score;
    v
}
