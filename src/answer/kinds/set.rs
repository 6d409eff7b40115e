//! Formulas in any order: at every point the answer's values must equal the reference's as
//! multisets. An element counts as right when it matches some reference element at every
//! point (a maximum matching by augmenting paths), with partial credit.

use crate::answer::feedback::Diagnosis;
use crate::answer::feedback::diagnose;
use crate::answer::values::{components, evaluate, explain, printed_list, with_dependency};
use crate::answer::{Judged, Judging, Kind, Message, SpecContext};
use crate::numbers::close;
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
        "set"
    }
    fn value_answer(&self) -> bool {
        true
    }
    fn reference_len(&self) -> Option<usize> {
        Some(self.length)
    }
    fn describe(&self) -> String {
        format!("{} formulas separated by commas, in any order", self.length)
    }
    fn check_spec(&self, _cx: &SpecContext) -> Vec<String> {
        super::check_length(self.length)
    }
    fn judge(&self, input: &str, cx: &Judging) -> Judged {
        let exprs = match super::list::read_list(input, cx, self.length, &self.describe()) {
            Ok(e) => e,
            Err(j) => return *j,
        };
        let n = exprs.len();
        let got = evaluate(&exprs, cx.points);
        let want = components(cx.references, n);
        let points = cx.points.len();
        let matches = |c: usize, r: usize| (0..points).all(|i| close(got[c][i], want[r][i], cx.tolerance));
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
        for c in 0..n {
            let mut seen = vec![false; n];
            if augment(c, &mut seen, &mut owner, &matches) {
                right += 1;
            }
        }
        let mut matched_answer = vec![false; n];
        for o in owner.iter().flatten() {
            matched_answer[*o] = true;
        }
        let per_point = (0..points).map(|i| (0..n).map(|c| got[c][i]).collect()).collect();
        let done = |j: Judged| j.with_parsed(printed_list(&exprs)).with_got(per_point).with_formulas(exprs.clone());
        if right == n {
            return done(Judged::scored(1.0, Message::words("Correct.")));
        }
        let of = if right == 1 { "is" } else { "are" };
        let mut msg = Message::words(format!("{right} of {n} elements {of} right"));
        if right > 0 {
            let good: Vec<String> = (0..n).filter(|&c| matched_answer[c]).map(|c| exprs[c].to_string()).collect();
            msg = msg.and_words(format!("; right: {}", good.join(", ")));
        }
        // The same value twice: a double root listed twice, or one root found twice.
        let same = |c: usize, d: usize| (0..points).all(|i| close(got[c][i], got[d][i], cx.tolerance));
        let twice = (0..n).flat_map(|c| (c + 1..n).map(move |d| (c, d))).find(|&(c, d)| same(c, d));
        if let Some((c, _)) = twice {
            msg = msg.and_words(format!(
                "; {} is listed twice, but the {n} values of the set are different: one of them is missing",
                exprs[c]
            ));
            let values: Vec<String> = (0..n).map(|r| cx.shown(want[r][0])).collect();
            let at = crate::answer::values::at_point(cx, &cx.points[0]);
            msg = msg.and_value(format!(" (the correct values{at} are {})", values.join(", ")));
        }
        // Explain the first unmatched element: against a missing value it is a named slip of
        // (a sign, a reciprocal, a root, a factor, decimals), else against the nearest one.
        let misfit = |c: usize, r: usize| {
            (0..points).map(|i| (got[c][i] - want[r][i]).abs() / want[r][i].abs().max(1e-300)).sum::<f64>()
        };
        let named = |d: &Diagnosis| !matches!(d, Diagnosis::Differs(_) | Diagnosis::Undefined(_) | Diagnosis::Correct);
        if let Some(c) = (0..n).find(|&c| !matched_answer[c]).filter(|_| twice.is_none()) {
            let missing: Vec<usize> = (0..n).filter(|&r| owner[r].is_none()).collect();
            let slip = missing.iter().copied().find(|&r| named(&diagnose(&got[c], &want[r], cx.tolerance)));
            let nearest = missing.iter().copied().min_by(|&a, &b| misfit(c, a).total_cmp(&misfit(c, b)));
            let against = |r: usize, words: &str| {
                let d = diagnose(&got[c], &want[r], cx.tolerance);
                let base = explain(&d, cx, &exprs[c], &got[c], &want[r]);
                Message::words(format!("; for {}, compared with {words}: ", exprs[c]))
                    .and(with_dependency(cx, &exprs[c], r, &d, base))
            };
            let to_nearest = nearest.map(|r| against(r, "the nearest missing value"));
            match (slip, to_nearest) {
                // Where slips are withheld, the words any wrong element would get.
                (Some(r), Some(plain)) => msg = msg.and(Message::slip(against(r, "a missing value"), plain)),
                (Some(r), None) => msg = msg.and(against(r, "a missing value")),
                (None, Some(plain)) => msg = msg.and(plain),
                (None, None) => {}
            }
        }
        done(Judged::scored(right as f64 / n as f64, msg.capitalized()))
    }
}
