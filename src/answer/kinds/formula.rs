//! One formula in the exercise's variables, compared at the sample points.

use crate::answer::feedback::{Diagnosis, diagnose};
use crate::answer::values::{components, evaluate, explain_component};
use crate::answer::{Judged, Judging, Kind, Message};
use crate::expr::parse_formula;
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
    let e = match parse_formula(input, cx.scope) {
        Ok(e) => e,
        Err(err) => return Judged::parse_failed(input, &err),
    };
    let got = evaluate(std::slice::from_ref(&e), cx.points);
    let want = components(cx.references, 1);
    let per_point: Vec<Vec<f64>> = got[0].iter().map(|g| vec![*g]).collect();
    let judged = if diagnose(&got[0], &want[0], cx.tolerance) == Diagnosis::Correct {
        Judged::scored(1.0, Message::words("Correct."))
    } else {
        Judged::scored(0.0, explain_component(cx, &e, 0, &got[0], &want[0]).capitalized())
    };
    judged.with_parsed(e.to_string()).with_got(per_point).with_formulas(vec![e])
}
