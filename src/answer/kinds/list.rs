//! Ordered formulas, compared component by component, with partial credit for the ones
//! that are right.

use crate::answer::feedback::{Diagnosis, diagnose};
use crate::answer::values::{components, evaluate, explain_component, printed_list, too_few_figures};
use crate::answer::{Judged, Judging, Kind, Message, SpecContext};
use crate::expr::{Expr, parse_list};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    pub length: usize,
    /// The answer's physical dimension (one for every component, or one each).
    #[serde(default)]
    pub dimension: Option<crate::answer::DimSpec>,
}

impl Kind for Spec {
    fn name(&self) -> &'static str {
        "list"
    }
    fn value_answer(&self) -> bool {
        true
    }
    fn reference_len(&self) -> Option<usize> {
        Some(self.length)
    }
    fn describe(&self) -> String {
        format!("{} formulas separated by commas, in order", self.length)
    }
    fn check_spec(&self, _cx: &SpecContext) -> Vec<String> {
        super::check_length(self.length)
    }
    fn judge(&self, input: &str, cx: &Judging) -> Judged {
        match read_list(input, cx, self.length, &self.describe()) {
            Ok(exprs) => judge_components(&exprs, cx),
            Err(j) => *j,
        }
    }
}

/// Parses a list of exactly `length` formulas.
pub(crate) fn read_list(input: &str, cx: &Judging, length: usize, format: &str) -> Result<Vec<Expr>, Box<Judged>> {
    // Four components may be typed as the quaternion a + b i + c j + d k.
    if length == 4
        && let Some(read) = crate::expr::parse_quaternion(input, cx.scope)
    {
        return read.map_err(|e| Box::new(Judged::parse_failed(input, &e)));
    }
    let exprs = parse_list(input, cx.scope).map_err(|mut e| {
        if length == 4 && ["'i'", "'j'", "'k'"].iter().any(|u| e.message.starts_with(&format!("unknown name {u}"))) {
            e.message.push_str(
                "; a quaternion is given as its four components separated by commas, or as a + b i + c j + d k",
            );
        }
        Box::new(Judged::parse_failed(input, &e))
    })?;
    if exprs.len() != length {
        let comma = crate::expr::decimal_comma(input).map(|fix| format!(" (use a point for decimals: {fix})"));
        return Err(Box::new(
            Judged::invalid(format!(
                "expected {length} {}, got {}: {format}{}",
                if length == 1 { "value" } else { "values separated by commas" },
                exprs.len(),
                comma.unwrap_or_default()
            ))
            .with_parsed(printed_list(&exprs)),
        ));
    }
    if let Some(j) = too_few_figures(cx, input) {
        return Err(Box::new(j.with_parsed(printed_list(&exprs))));
    }
    Ok(exprs)
}

/// Compares each component with the reference's; the score is the fraction right.
pub(crate) fn judge_components(exprs: &[Expr], cx: &Judging) -> Judged {
    let n = exprs.len();
    let got = evaluate(exprs, cx.points);
    let want = components(cx.references, n);
    let mut wrong = Vec::new();
    let mut first_message = None;
    for c in 0..n {
        if diagnose(&got[c], &want[c], cx.tolerance) != Diagnosis::Correct {
            if first_message.is_none() {
                let msg = explain_component(cx, &exprs[c], c, &got[c], &want[c]);
                first_message = Some(Message::words(format!("Component {}: ", c + 1)).and(msg).and_words("."));
            }
            wrong.push(c + 1);
        }
    }
    // Two components in each other's place.
    let fits = |c: usize, d: usize| diagnose(&got[c], &want[d], cx.tolerance) == Diagnosis::Correct;
    let swapped = wrong
        .iter()
        .flat_map(|&c| wrong.iter().map(move |&d| (c - 1, d - 1)))
        .find(|&(c, d)| c < d && fits(c, d) && fits(d, c));
    let right = n - wrong.len();
    let of = if right == 1 { "is" } else { "are" };
    // The first wrong component explained, the others listed after it.
    let message = |first: Message, explained: &[usize]| {
        let mut msg = Message::words(format!("{right} of {n} components {of} right. ")).and(first);
        let rest: Vec<String> =
            wrong.iter().filter(|c| !explained.contains(c)).map(std::string::ToString::to_string).collect();
        if !rest.is_empty() {
            let s = if rest.len() == 1 { "" } else { "s" };
            msg = msg.and_words(format!(" Also wrong: component{s} {}.", rest.join(", ")));
        }
        msg
    };
    let per_point = (0..cx.points.len()).map(|i| (0..n).map(|c| got[c][i]).collect()).collect();
    let judged = match (first_message, swapped) {
        (None, _) => Judged::scored(1.0, Message::words("Correct.")),
        (Some(first), None) => Judged::scored(right as f64 / n as f64, message(first, &wrong[..1])),
        (Some(first), Some((c, d))) => {
            // Where slips are withheld, exactly what any two wrong components would get.
            let swap =
                Message::words(format!("Components {} and {} are swapped: each is the other's value.", c + 1, d + 1));
            let msg = Message::slip(message(swap, &[c + 1, d + 1]), message(first, &wrong[..1]));
            Judged::scored(right as f64 / n as f64, msg)
        }
    };
    judged.with_parsed(printed_list(exprs)).with_got(per_point).with_formulas(exprs.to_vec())
}
