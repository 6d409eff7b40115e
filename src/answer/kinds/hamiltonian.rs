//! A Hamiltonian `H(q, p)`, accepted when Hamilton's equations agree with the reference
//! system's at the sample points (so `H + const` is right, `2H` is not).

use super::lagrangian::{StudentFunction, require_variables, slots};
use crate::answer::feedback::{Diagnosis, diagnose, factor_message};
use crate::answer::values::{at_point, capitalize, components};
use crate::answer::{Judged, Judging, Kind, Message, SpecContext};
use crate::expr::parse_formula;
use crate::numbers::close;
use crate::physics::hamiltonian::{PhaseFunction, flow};
use crate::physics::lagrangian::Scalar;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    pub coordinates: Vec<String>,
    pub momenta: Vec<String>,
}

impl PhaseFunction for StudentFunction<'_> {
    fn dof(&self) -> usize {
        self.first.len()
    }
    fn value<S: Scalar>(&self, q: &[S], p: &[S], t: S) -> S {
        self.expr.eval(&self.vars(q, p, t))
    }
}

impl Kind for Spec {
    fn name(&self) -> &'static str {
        "hamiltonian"
    }
    fn reference_len(&self) -> Option<usize> {
        Some(2 * self.coordinates.len())
    }
    fn describe(&self) -> String {
        format!("a Hamiltonian H in {} and the momenta {}", self.coordinates.join(", "), self.momenta.join(", "))
    }
    fn check_spec(&self, cx: &SpecContext) -> Vec<String> {
        let mut e = require_variables(cx, &self.coordinates, "coordinate");
        e.extend(require_variables(cx, &self.momenta, "momentum"));
        if self.momenta.len() != self.coordinates.len() || self.coordinates.is_empty() {
            e.push("give one momentum per coordinate".into());
        }
        e
    }

    fn judge(&self, input: &str, cx: &Judging) -> Judged {
        let expr = match parse_formula(input, cx.scope) {
            Ok(e) => e,
            Err(e) => return Judged::parse_failed(input, &e),
        };
        let parsed = expr.to_string();
        if let Some(m) = super::lagrangian::not_finite(&expr, cx, "Hamiltonian") {
            return Judged::scored(0.0, m).with_parsed(parsed);
        }
        let (Some(first), Some(second)) = (slots(cx.scope, &self.coordinates), slots(cx.scope, &self.momenta)) else {
            return Judged::invalid("this exercise cannot be checked: its coordinates are not variables");
        };
        let time = cx.scope.resolve("t");
        let n = self.coordinates.len();
        let per_point: Vec<Vec<f64>> = cx
            .points
            .iter()
            .map(|p| {
                let f = StudentFunction { expr: &expr, base: p, first: first.clone(), second: second.clone(), time };
                let (q, mom, t) = f.state();
                let (qd, pd) = flow(&f, &q, &mom, t);
                qd.into_iter().chain(pd).collect()
            })
            .collect();
        let got: Vec<Vec<f64>> = (0..2 * n).map(|c| per_point.iter().map(|a| a[c]).collect()).collect();
        let want = components(cx.references, 2 * n);
        let wrong: Vec<usize> =
            (0..2 * n).filter(|&c| diagnose(&got[c], &want[c], cx.tolerance) != Diagnosis::Correct).collect();
        let done =
            |j: Judged| j.with_parsed(parsed.clone()).with_got(per_point.clone()).with_formulas(vec![expr.clone()]);
        if wrong.is_empty() {
            return done(Judged::scored(1.0, Message::words("Correct: Hamilton's equations are the system's.")));
        }
        let all: Vec<f64> = got.iter().flatten().copied().collect();
        let all_want: Vec<f64> = want.iter().flatten().copied().collect();
        let factor = diagnose(&all, &all_want, cx.tolerance);
        let c = wrong[0];
        let what = if c < n {
            format!("d{}/dt = ∂H/∂{}", self.coordinates[c], self.momenta[c])
        } else {
            format!("d{}/dt = −∂H/∂{}", self.momenta[c - n], self.coordinates[c - n])
        };
        let i = (0..cx.points.len()).find(|&i| !close(got[c][i], want[c][i], cx.tolerance)).unwrap_or(0);
        let (yours, correct) = crate::answer::values::shown_pair(cx, got[c][i], want[c][i]);
        let differs = Message::words(format!("Hamilton's equation {what} differs{}", at_point(cx, &cx.points[i])))
            .and_value(format!(": yours gives {yours}, the correct value is {correct}"))
            .and_words(".");
        if let Diagnosis::Factor(f) = factor {
            let named = Message::words(capitalize(&format!("the flow of your H: {}", factor_message(f))));
            return done(Judged::scored(0.0, Message::slip(named, differs)));
        }
        done(Judged::scored(0.0, differs))
    }
}
