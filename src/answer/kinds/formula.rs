//! One formula in the exercise's variables, compared at the sample points.

use crate::answer::feedback::{Diagnosis, diagnose};
use crate::answer::values::{components, evaluate, explain_component};
use crate::answer::{Judged, Judging, Kind, Message};
use crate::expr::{Expr, parse_readings};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    /// The answer's physical dimension (one for every component, or one each).
    #[serde(default)]
    pub dimension: Option<crate::answer::DimSpec>,
}

impl Kind for Spec {
    fn name(&self) -> &'static str {
        "formula"
    }
    fn reference_len(&self) -> Option<usize> {
        Some(1)
    }
    fn describe(&self) -> String {
        // Examples of the syntax that are no common answer (`sqrt(g/l)` was one: the
        // pendulum's frequency).
        "a formula in the variables, e.g. 2 x^2 - sqrt(y)/3".into()
    }
    fn format_examples(&self) -> &'static [&'static str] {
        &["2 x^2 - sqrt(y)/3"]
    }
    fn judge(&self, input: &str, cx: &Judging) -> Judged {
        judge_single(input, cx)
    }
}

/// Reads one formula and compares it at every point.
pub(crate) fn judge_single(input: &str, cx: &Judging) -> Judged {
    let (e, other) = match parse_readings(input, cx.scope) {
        Ok(readings) => readings,
        Err(err) => return Judged::parse_failed(input, &err),
    };
    let got = evaluate(std::slice::from_ref(&e), cx.points);
    let want = components(cx.references, 1);
    let per_point: Vec<Vec<f64>> = got[0].iter().map(|g| vec![*g]).collect();
    let right = diagnose(&got[0], &want[0], cx.tolerance) == Diagnosis::Correct;
    if !right && let Some(other) = other.filter(|o| right_under(o, cx, &want[0])) {
        return ambiguous(&e, &other);
    }
    let judged = if right {
        Judged::scored(1.0, Message::words("Correct."))
    } else {
        Judged::scored(0.0, explain_component(cx, &e, 0, &got[0], &want[0]).capitalized())
    };
    judged.with_parsed(e.to_string()).with_got(per_point).with_formulas(vec![e])
}

/// Whether the other reading of the answer agrees with the reference everywhere.
fn right_under(other: &Expr, cx: &Judging, want: &[f64]) -> bool {
    let got = evaluate(std::slice::from_ref(other), cx.points);
    diagnose(&got[0], want, cx.tolerance) == Diagnosis::Correct
}

/// `γ/2m`, wrong as read `(γ/2)·m` but right as `γ/(2m)`: not graded, since the student
/// most likely meant what the notation says on paper; how it was read and how to write the
/// other reading, as format words (the answer's own two readings, no reference value).
fn ambiguous(read: &Expr, other: &Expr) -> Judged {
    Judged::invalid(format!("the answer was read as {read}; if you mean {other}, write it with parentheses"))
        .with_parsed(read.to_string())
}
