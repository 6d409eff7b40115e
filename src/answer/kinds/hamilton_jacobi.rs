//! Hamilton's principal function `S(q, t; q0)` of one coordinate, accepted when it does what
//! a principal function must at every sample point: `∂S/∂q = p` and `−∂S/∂q0 = p0`, the
//! momenta at the two ends of the true motion from `q0` (time 0) to `q` (time `t`), and
//! `−∂S/∂t = E`, its energy. The reference comes from the `principal` operator, which finds
//! that motion by shooting; the derivatives of the answer are exact (dual numbers). Together
//! the three conditions fix S up to an additive constant, which is accepted.

use super::lagrangian::require_variables;
use crate::answer::feedback::{Diagnosis, diagnose};
use crate::answer::values::{at_point, components};
use crate::answer::{Judged, Judging, Kind, Message, SpecContext};
use crate::expr::parse_formula;
use crate::numbers::close;
use num_dual::Dual64;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    /// The coordinate at the end, `q`.
    pub coordinate: String,
    /// The coordinate at the start, `q0`.
    pub initial: String,
    /// The elapsed time, `t`.
    pub time: String,
}

impl Spec {
    fn names(&self) -> [String; 3] {
        [self.coordinate.clone(), self.time.clone(), self.initial.clone()]
    }
}

impl Kind for Spec {
    fn name(&self) -> &'static str {
        "hamilton_jacobi"
    }
    fn reference_len(&self) -> Option<usize> {
        Some(3)
    }
    fn describe(&self) -> String {
        format!(
            "Hamilton's principal function S as a formula in {}, {} and {}",
            self.coordinate, self.time, self.initial
        )
    }
    fn check_spec(&self, cx: &SpecContext) -> Vec<String> {
        require_variables(cx, &self.names(), "principal-function argument")
    }

    fn judge(&self, input: &str, cx: &Judging) -> Judged {
        let expr = match parse_formula(input, cx.scope) {
            Ok(e) => e,
            Err(e) => return Judged::parse_failed(input, &e),
        };
        let parsed = expr.to_string();
        if let Some(m) = super::lagrangian::not_finite(&expr, cx, "principal function") {
            return Judged::scored(0.0, m).with_parsed(parsed);
        }
        let Some(slots) = self.names().iter().map(|n| cx.scope.resolve(n)).collect::<Option<Vec<usize>>>() else {
            return Judged::invalid("this exercise cannot be checked: its arguments are not variables");
        };
        // (∂S/∂q, −∂S/∂t, −∂S/∂q0) at each point.
        let per_point: Vec<Vec<f64>> = cx
            .points
            .iter()
            .map(|p| {
                let d = |slot: usize| {
                    let vars: Vec<Dual64> =
                        p.iter().enumerate().map(|(i, &x)| Dual64::new(x, if i == slot { 1.0 } else { 0.0 })).collect();
                    expr.eval(&vars).eps
                };
                vec![d(slots[0]), -d(slots[1]), -d(slots[2])]
            })
            .collect();
        let got: Vec<Vec<f64>> = (0..3).map(|c| per_point.iter().map(|a| a[c]).collect()).collect();
        let want = components(cx.references, 3);
        let done =
            |j: Judged| j.with_parsed(parsed.clone()).with_got(per_point.clone()).with_formulas(vec![expr.clone()]);
        let wrong: Vec<usize> =
            (0..3).filter(|&c| diagnose(&got[c], &want[c], cx.tolerance) != Diagnosis::Correct).collect();
        let Some(&c) = wrong.first() else {
            return done(Judged::scored(
                1.0,
                Message::words("Correct: ∂S/∂q is the final momentum, −∂S/∂q0 the initial one and −∂S/∂t the energy."),
            ));
        };
        let (q, t, q0) = (&self.coordinate, &self.time, &self.initial);
        let what = [
            format!("∂S/∂{q} should be the momentum at the end"),
            format!("−∂S/∂{t} should be the energy of the motion"),
            format!("−∂S/∂{q0} should be the momentum at the start"),
        ];
        let i = (0..cx.points.len()).find(|&i| !close(got[c][i], want[c][i], cx.tolerance)).unwrap_or(0);
        let also = if wrong.len() > 1 { " (and more of the three conditions fail)" } else { "" };
        let (yours, correct) = crate::answer::values::shown_pair(cx, got[c][i], want[c][i]);
        done(Judged::scored(
            0.0,
            Message::words(format!("{}{}", what[c], at_point(cx, &cx.points[i])))
                .and_value(format!(": yours gives {yours}, the true motion {correct}"))
                .and_words(format!("{also}.")),
        ))
    }
}
