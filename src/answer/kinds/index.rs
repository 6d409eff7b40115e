//! An index expression in δ and ε (summation over repeated indices), compared with the
//! reference on every assignment of its free indices.

use crate::answer::feedback::{Diagnosis, diagnose, factor_message};
use crate::answer::index::IndexForm;
use crate::answer::values::capitalize;
use crate::answer::{Judged, Judging, Kind, Message, Plan, SpecContext};
use crate::expr::parse_index;
use crate::numbers::{Tolerance, close};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    pub free: Vec<String>,
}

impl Spec {
    pub fn letters(&self) -> Vec<char> {
        self.free.iter().filter_map(|s| s.chars().next()).collect()
    }
}

impl Kind for Spec {
    fn name(&self) -> &'static str {
        "index"
    }
    fn reference_len(&self) -> Option<usize> {
        Some(1)
    }
    /// Index values are small integers.
    fn default_tolerance(&self) -> Tolerance {
        Tolerance::new(0.0, 1e-9)
    }
    fn describe(&self) -> String {
        format!(
            "an expression in delta(a,b) and eps(a,b,c) with free indices {}; repeated indices are summed",
            self.free.join(",")
        )
    }
    fn plan(&self) -> Plan {
        Plan::Assignments(self.free.len())
    }
    fn check_spec(&self, cx: &SpecContext) -> Vec<String> {
        let mut errs = Vec::new();
        let mut s = BTreeSet::new();
        if self.free.len() > 4
            || self
                .free
                .iter()
                .any(|f| f.chars().count() != 1 || !f.chars().all(|c| c.is_ascii_lowercase()) || !s.insert(f))
        {
            errs.push("free indices must be at most 4 distinct single lowercase letters".into());
        }
        if !cx.variables.is_empty() {
            errs.push("an index answer takes no variables".into());
        }
        errs
    }

    fn judge(&self, input: &str, cx: &Judging) -> Judged {
        let expr = match parse_index(input) {
            Ok(e) => e,
            Err(e) => return Judged::parse_failed(input, &e),
        };
        let parsed = expr.to_string();
        let form = match IndexForm::new(&expr) {
            Ok(f) => f,
            Err(e) => return Judged::invalid(capitalize(&e.to_string())).with_parsed(parsed),
        };
        let declared = self.letters();
        let mut sorted = declared.clone();
        sorted.sort_unstable();
        let list = |x: &[char]| {
            if x.is_empty() { "none".to_string() } else { x.iter().map(char::to_string).collect::<Vec<_>>().join(",") }
        };
        if form.free != sorted {
            return Judged::scored(
                0.0,
                Message::words(format!(
                    "Your answer has free indices {}, but it must have {}: an index that appears once on the left must appear once in every term on the right",
                    list(&form.free),
                    list(&declared)
                )),
            )
            .with_parsed(parsed);
        }
        // The form orders its free indices alphabetically; the exercise declares an order.
        let order: Vec<usize> = form.free.iter().map(|c| declared.iter().position(|d| d == c).unwrap_or(0)).collect();
        let values_of = |form: &IndexForm| -> Vec<f64> {
            let mut values = vec![0usize; order.len()];
            cx.points
                .iter()
                .map(|a| {
                    for (v, &k) in values.iter_mut().zip(&order) {
                        *v = a.get(k).map_or(0, |x| *x as usize);
                    }
                    form.eval(&values)
                })
                .collect()
        };
        let got = values_of(&form);
        let want: Vec<f64> = cx.references.iter().map(|r| r.numbers().first().copied().unwrap_or(f64::NAN)).collect();
        let per_point = got.iter().map(|g| vec![*g]).collect();
        // The first wrong value, for where everything may be shown.
        let first_values = || {
            let i = (0..got.len()).find(|&i| !close(got[i], want[i], cx.tolerance)).unwrap_or(0);
            let at: Vec<String> =
                declared.iter().zip(&cx.points[i]).map(|(c, x)| format!("{c}={}", *x as usize)).collect();
            let at = if at.is_empty() { String::new() } else { format!("at {}: ", at.join(", ")) };
            let (yours, correct) = crate::answer::values::shown_pair(cx, got[i], want[i]);
            format!(" ({at}yours is {yours}, the correct value {correct})")
        };
        let named = |text: String| Message::words(text).and_value(first_values());
        // Where the values differ, in words and values: also what a withheld slip says.
        let wrong_on = || {
            let bad: Vec<usize> = (0..got.len()).filter(|&i| !close(got[i], want[i], cx.tolerance)).collect();
            let i = bad.first().copied().unwrap_or(0);
            let (yours, correct) = crate::answer::values::shown_pair(cx, got[i], want[i]);
            let values = format!(": yours is {yours}, the correct value {correct}");
            if declared.is_empty() {
                // No free indices: the one value is the answer.
                return Message::words("Not the value of this contraction").and_value(values);
            }
            let at: Vec<String> =
                declared.iter().zip(&cx.points[i]).map(|(c, x)| format!("{c}={}", *x as usize)).collect();
            Message::words(format!(
                "Wrong on {} of {} index assignments; e.g. at {}",
                bad.len(),
                got.len(),
                at.join(", ")
            ))
            .and_value(values)
        };
        let msg = match diagnose(&got, &want, cx.tolerance) {
            Diagnosis::Correct => {
                let msg = if declared.is_empty() {
                    "Correct.".to_string()
                } else {
                    format!("Correct on all {} index assignments.", got.len())
                };
                return Judged::scored(1.0, Message::words(msg)).with_parsed(parsed).with_got(per_point);
            }
            Diagnosis::Sign if expr.top_level_terms().len() > 1 => {
                Message::slip(named("The overall sign is wrong: every term has the opposite sign".into()), wrong_on())
            }
            Diagnosis::Sign => Message::slip(named("The sign is wrong".into()), wrong_on()),
            Diagnosis::Factor(c) => Message::slip(named(capitalize(&factor_message(c))), wrong_on()),
            _ if let Some(term) = wrong_sign_term(&expr, &got, &want, cx, &values_of) => Message::slip(
                named(format!("The term {term} has the wrong sign; the other terms are right")),
                wrong_on(),
            ),
            _ => wrong_on(),
        };
        Judged::scored(0.0, msg).with_parsed(parsed).with_got(per_point)
    }
}

/// The one typed term whose sign, flipped, makes the answer right (as printed with its
/// sign), if there is one: `δ(j,m) δ(k,l)` in `δ(j,l) δ(k,m) + δ(j,m) δ(k,l)`.
fn wrong_sign_term(
    expr: &crate::expr::Expr,
    got: &[f64],
    want: &[f64],
    cx: &Judging,
    values_of: &dyn Fn(&IndexForm) -> Vec<f64>,
) -> Option<String> {
    let terms = expr.top_level_terms();
    if terms.len() < 2 {
        return None;
    }
    terms.iter().find_map(|&(sign, id)| {
        let sub = expr.subtree(id);
        let t = values_of(&IndexForm::new(&sub).ok()?);
        let fixed = (0..got.len()).all(|i| close(got[i] - 2.0 * sign * t[i], want[i], cx.tolerance));
        let text = sub.to_string();
        fixed.then(|| match (sign < 0.0, text.strip_prefix('-')) {
            (true, Some(positive)) => positive.to_string(),
            (true, None) => format!("-{text}"),
            (false, _) => text,
        })
    })
}
