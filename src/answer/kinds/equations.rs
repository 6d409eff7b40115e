//! Equations of motion, one per coordinate, as `ddq = …` (or `q̈ = …`, or the right-hand
//! sides in coordinate order), compared with the system's accelerations at sample states.

use crate::answer::feedback::{Diagnosis, diagnose};
use crate::answer::values::{components, evaluate, explain_component};
use crate::answer::{Judged, Judging, Kind, Message, SpecContext};
use crate::expr::{Expr, names, parse_formula};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    pub coordinates: Vec<String>,
}

/// Splits at commas outside brackets.
/// How a half-typed list of equations reads (the TUI's live line): each `lhs = rhs` with the
/// right side as parsed, or the first part that does not parse. Nothing is compared.
pub fn read_as(input: &str, scope: &crate::expr::Scope) -> Result<String, String> {
    let mut out = Vec::new();
    for (k, part) in top_level_parts(input).into_iter().enumerate() {
        let (lhs, rhs) = match part.split_once('=') {
            Some((l, r)) => (format!("{} = ", l.trim()), r),
            None => (String::new(), part),
        };
        match parse_formula(rhs, scope) {
            Ok(e) => out.push(format!("{lhs}{e}")),
            Err(e) => return Err(format!("equation {}: {}", k + 1, e.message)),
        }
    }
    Ok(out.join(", "))
}

fn top_level_parts(s: &str) -> Vec<&str> {
    let (mut depth, mut start, mut out) = (0i32, 0, Vec::new());
    for (i, c) in s.char_indices() {
        match c {
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth -= 1,
            ',' | ';' if depth == 0 => {
                out.push(&s[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(&s[start..]);
    out
}

impl Kind for Spec {
    fn name(&self) -> &'static str {
        "equations"
    }
    fn reference_len(&self) -> Option<usize> {
        Some(self.coordinates.len())
    }
    fn describe(&self) -> String {
        let eqs: Vec<String> = self.coordinates.iter().map(|c| format!("dd{c} = …")).collect();
        format!("one equation per coordinate: {}", eqs.join(", "))
    }
    fn check_spec(&self, cx: &SpecContext) -> Vec<String> {
        super::lagrangian::require_variables(cx, &self.coordinates, "coordinate")
    }

    fn judge(&self, input: &str, cx: &Judging) -> Judged {
        let n = self.coordinates.len();
        let parts = top_level_parts(input);
        if parts.len() != n {
            return Judged::invalid(format!("expected {n} equations, got {}: {}", parts.len(), self.describe()));
        }
        let mut rhs: Vec<Option<Expr>> = vec![None; n];
        for (k, part) in parts.iter().enumerate() {
            let (slot, text) = match part.split_once('=') {
                Some((lhs, r)) => {
                    let folded = names::fold(lhs.trim());
                    let Some(c) = self.coordinates.iter().position(|c| folded == format!("dd{c}")) else {
                        let want: Vec<String> = self.coordinates.iter().map(|c| format!("dd{c}")).collect();
                        return Judged::invalid(format!(
                            "equation {}: the left side must be one of {} (the second derivatives)",
                            k + 1,
                            want.join(", ")
                        ));
                    };
                    (c, r)
                }
                None => (k, *part),
            };
            if rhs[slot].is_some() {
                return Judged::invalid(format!("the equation for {} is given twice", self.coordinates[slot]));
            }
            match parse_formula(text, cx.scope) {
                Ok(e) => rhs[slot] = Some(e),
                Err(e) => {
                    let mut j = Judged::parse_failed(text, &e);
                    j.feedback = j.feedback.prefixed(format!("equation {}: ", k + 1));
                    return j;
                }
            }
        }
        let exprs: Vec<Expr> = rhs.into_iter().flatten().collect();
        let parsed =
            self.coordinates.iter().zip(&exprs).map(|(c, e)| format!("dd{c} = {e}")).collect::<Vec<_>>().join(", ");
        let got = evaluate(&exprs, cx.points);
        let want = components(cx.references, n);
        let per_point = (0..cx.points.len()).map(|i| (0..n).map(|c| got[c][i]).collect()).collect();
        let wrong: Vec<usize> =
            (0..n).filter(|&c| diagnose(&got[c], &want[c], cx.tolerance) != Diagnosis::Correct).collect();
        let j = match wrong.first() {
            None => Judged::scored(1.0, Message::words("Correct.")),
            Some(&c) => {
                let why = explain_component(cx, &exprs[c], c, &got[c], &want[c]);
                Judged::scored(
                    (n - wrong.len()) as f64 / n as f64,
                    Message::words(format!("The equation for {} is wrong: ", self.coordinates[c]))
                        .and(why)
                        .and_words("."),
                )
            }
        };
        j.with_parsed(parsed).with_got(per_point).with_formulas(exprs)
    }
}
