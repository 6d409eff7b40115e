//! One number: a constant expression (`6`, `2*pi`, `sqrt(2)/2`, `inf`).

use crate::answer::{Judged, Judging, Kind};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {}

impl Kind for Spec {
    fn name(&self) -> &'static str {
        "number"
    }
    fn value_answer(&self) -> bool {
        true
    }
    fn reference_len(&self) -> Option<usize> {
        Some(1)
    }
    fn describe(&self) -> String {
        "a number or constant expression, e.g. 2.5, 3*pi/2, sqrt(3)/2, inf".into()
    }
    fn format_examples(&self) -> &'static [&'static str] {
        &["2.5", "3*pi/2", "sqrt(3)/2", "inf"]
    }
    fn judge(&self, input: &str, cx: &Judging) -> Judged {
        // Too few figures is a format problem, refused before the value is looked at.
        if let Ok(e) = crate::expr::parse_formula(input, cx.scope)
            && let Some(j) = crate::answer::values::too_few_figures(cx, input)
        {
            return j.with_parsed(e.to_string());
        }
        super::formula::judge_single(input, cx)
    }
}
