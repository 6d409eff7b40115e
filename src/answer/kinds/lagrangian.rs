//! A Lagrangian typed by the student, in the exercise's coordinates. It is accepted when its
//! Euler-Lagrange equations are the reference system's: the accelerations are compared at
//! the sample states, so `c·L` (c ≠ 0), `L + const` and `L + dF(q, t)/dt` are all right.

use crate::answer::feedback::{Diagnosis, diagnose, factor_message};
use crate::answer::values::{at_point, components};
use crate::answer::{Judged, Judging, Kind, Message, SpecContext};
use crate::expr::{Expr, Scope, parse_formula};
use crate::models::Value;
use crate::numbers::{close, short};
use crate::physics::CoreError;
use crate::physics::lagrangian::{Lagrangian, Scalar, State, accelerations};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    /// The coordinates, as exercise variables; their velocities are the variables `d<q>`.
    pub coordinates: Vec<String>,
}

/// A formula in the exercise's variables read as `L(q, q̇, t)`: the coordinates and
/// velocities (and `t`, if the exercise has it) vary; every other variable keeps its value
/// at the sample point.
pub(crate) struct StudentFunction<'a> {
    pub expr: &'a Expr,
    pub base: &'a [f64],
    pub first: Vec<usize>,
    pub second: Vec<usize>,
    pub time: Option<usize>,
}

impl StudentFunction<'_> {
    pub fn vars<S: Scalar>(&self, a: &[S], b: &[S], t: S) -> Vec<S> {
        let mut v: Vec<S> = self.base.iter().map(|&x| S::from(x)).collect();
        for (&slot, &x) in self.first.iter().zip(a) {
            v[slot] = x;
        }
        for (&slot, &x) in self.second.iter().zip(b) {
            v[slot] = x;
        }
        if let Some(s) = self.time {
            v[s] = t;
        }
        v
    }

    /// `(first, second, t)` at the base point.
    pub fn state(&self) -> (Vec<f64>, Vec<f64>, f64) {
        let pick = |slots: &[usize]| slots.iter().map(|&s| self.base[s]).collect();
        (pick(&self.first), pick(&self.second), self.time.map_or(0.0, |s| self.base[s]))
    }
}

impl Lagrangian for StudentFunction<'_> {
    fn dof(&self) -> usize {
        self.first.len()
    }
    fn value<S: Scalar>(&self, q: &[S], qd: &[S], t: S) -> S {
        self.expr.eval(&self.vars(q, qd, t))
    }
}

/// The variable slots of the coordinates and of their partners (`d<q>` or momenta).
pub(crate) fn slots(scope: &Scope, names: &[String]) -> Option<Vec<usize>> {
    names.iter().map(|n| scope.resolve(n)).collect()
}

/// Every name must be one of the exercise's variables.
pub(crate) fn require_variables(cx: &SpecContext, names: &[String], what: &str) -> Vec<String> {
    names
        .iter()
        .filter(|n| !cx.variables.contains(n))
        .map(|n| format!("{what} '{n}' must be one of the exercise's variables (so that it is sampled)"))
        .collect()
}

/// Refuses a function that is not a real-valued function of the state: an infinite (or
/// undefined) constant term, whose derivatives are all zero and would pass every
/// comparison of equations, or a value that is not finite at a sample state. `what` names
/// the function ("Lagrangian", "Hamiltonian", "principal function").
pub(crate) fn not_finite(expr: &Expr, cx: &Judging, what: &str) -> Option<Message> {
    let mut scratch = Vec::new();
    for (sign, id) in expr.top_level_terms() {
        let term = expr.subtree(id);
        if term.used_vars().is_empty() {
            let x: f64 = sign * term.eval_with(&[] as &[f64], &mut scratch);
            if !x.is_finite() {
                return Some(Message::words(format!(
                    "Your {what} has the constant term {term}, which is {}: an infinite constant is not a real-valued function, so it has no equations of motion. Leave it out (a finite constant may stay).",
                    if x.is_nan() { "undefined" } else { "infinite" }
                )));
            }
        }
    }
    cx.points.iter().find(|p| !expr.eval_with(p, &mut scratch).is_finite()).map(|p| {
        Message::words(format!(
            "Your {what} is not finite{}: a {what} is a real-valued function of the state, finite wherever the motion goes.",
            at_point(cx, p)
        ))
    })
}

/// How far rounding can move the accelerations of a Lagrangian at a state: the
/// Euler-Lagrange force `∂L/∂q − (∂²L/∂q̇∂q)·q̇ − ∂²L/∂q̇∂t` is a difference of terms that
/// may be huge and cancel (a total derivative `d/dt(10¹² sin θ)` adds ±10¹² cos θ θ̇ to
/// both), so its rounding is relative to the size of those terms, not to the result; the
/// mass matrix carries it into q̈. Zero where nothing can be said (a singular M).
fn rounding_slack(f: &StudentFunction, s: &State) -> Vec<f64> {
    use num_dual::{Dual64, HyperDual64};
    let n = f.first.len();
    let sizes: Vec<f64> = (0..n)
        .map(|i| {
            let q: Vec<Dual64> =
                s.q.iter().enumerate().map(|(j, &x)| Dual64::new(x, if i == j { 1.0 } else { 0.0 })).collect();
            let qd: Vec<Dual64> = s.qd.iter().map(|&x| Dual64::from_re(x)).collect();
            let grad = Lagrangian::value(f, &q, &qd, Dual64::from_re(s.t)).eps;
            let q: Vec<HyperDual64> = s.q.iter().zip(&s.qd).map(|(&x, &v)| HyperDual64::new(x, 0.0, v, 0.0)).collect();
            let qd: Vec<HyperDual64> =
                s.qd.iter()
                    .enumerate()
                    .map(|(j, &x)| HyperDual64::new(x, if i == j { 1.0 } else { 0.0 }, 0.0, 0.0))
                    .collect();
            let flow = Lagrangian::value(f, &q, &qd, HyperDual64::new(s.t, 0.0, 1.0, 0.0)).eps1eps2;
            grad.abs() + flow.abs()
        })
        .collect();
    let m = crate::physics::lagrangian::mass_matrix(f, s);
    let Some(inv) = m.try_inverse() else { return vec![0.0; n] };
    (0..n)
        .map(|i| {
            let x: f64 = (0..n).map(|j| inv[(i, j)].abs() * sizes[j]).sum();
            if x.is_finite() { ROUNDING * x } else { 0.0 }
        })
        .collect()
}

/// Sets the answer's accelerations to the reference's where they differ by less than the
/// rounding of the answer's own terms ([`rounding_slack`]): an exact total derivative of any
/// size is accepted, and a real error is still not.
fn snap_rounding(
    expr: &Expr,
    cx: &Judging,
    (first, second, time): (&[usize], &[usize], Option<usize>),
    got: &mut [Vec<f64>],
    want: &[Vec<f64>],
) {
    for (k, p) in cx.points.iter().enumerate() {
        let f = StudentFunction { expr, base: p, first: first.to_vec(), second: second.to_vec(), time };
        let (q, qd, t) = f.state();
        let slack = rounding_slack(&f, &State { q, qd, t });
        for (c, s) in slack.iter().enumerate() {
            if (got[c][k] - want[c][k]).abs() <= *s {
                got[c][k] = want[c][k];
            }
        }
    }
}

/// The relative rounding allowed in the Euler-Lagrange force's terms: a few hundred units
/// in the last place, for the derivative passes and the sums over coordinates.
const ROUNDING: f64 = 256.0 * f64::EPSILON;

impl Spec {
    fn velocities(&self) -> Vec<String> {
        self.coordinates.iter().map(|c| format!("d{c}")).collect()
    }
}

impl Kind for Spec {
    fn name(&self) -> &'static str {
        "lagrangian"
    }
    fn reference_len(&self) -> Option<usize> {
        Some(self.coordinates.len())
    }
    fn describe(&self) -> String {
        format!(
            "a Lagrangian L in {} and their velocities {} (any equivalent L is accepted)",
            self.coordinates.join(", "),
            self.velocities().join(", ")
        )
    }
    fn check_spec(&self, cx: &SpecContext) -> Vec<String> {
        let mut e = require_variables(cx, &self.coordinates, "coordinate");
        e.extend(require_variables(cx, &self.velocities(), "velocity"));
        if self.coordinates.is_empty() {
            e.push("a lagrangian answer needs at least one coordinate".into());
        }
        e
    }

    // One reading of the answer, step by step (refusals, equations, the sign of T − U, the
    // first differing equation): split further, the steps would only pass their state on.
    #[allow(clippy::too_many_lines)]
    fn judge(&self, input: &str, cx: &Judging) -> Judged {
        let expr = match parse_formula(input, cx.scope) {
            Ok(e) => e,
            Err(e) => return Judged::parse_failed(input, &e),
        };
        let parsed = expr.to_string();
        let (Some(first), Some(second)) = (slots(cx.scope, &self.coordinates), slots(cx.scope, &self.velocities()))
        else {
            return Judged::invalid("this exercise cannot be checked: its coordinates are not variables");
        };
        if let Some(m) = not_finite(&expr, cx, "Lagrangian") {
            return Judged::scored(0.0, m).with_parsed(parsed);
        }
        let time = cx.scope.resolve("t");
        let n = self.coordinates.len();
        let student = |base: &[f64]| -> Result<Vec<f64>, CoreError> {
            let f = StudentFunction { expr: &expr, base, first: first.clone(), second: second.clone(), time };
            let (q, qd, t) = f.state();
            Ok(accelerations(&f, &State { q, qd, t })?.qdd)
        };
        let mut per_point = Vec::with_capacity(cx.points.len());
        for p in cx.points {
            match student(p) {
                Ok(a) => per_point.push(a),
                Err(CoreError::Singular { condition, .. }) => {
                    let cond = if condition.is_finite() {
                        format!(" (condition number {})", short(condition))
                    } else {
                        String::new()
                    };
                    return Judged::scored(
                        0.0,
                        Message::words(format!(
                            "The mass matrix ∂²L/∂q̇² of your Lagrangian is singular{}{cond}: does L contain every velocity, squared?",
                            at_point(cx, p)
                        )),
                    )
                    .with_parsed(parsed);
                }
                Err(e) => {
                    return Judged::scored(
                        0.0,
                        Message::words(format!("Your Lagrangian has no equations of motion{}: {e}", at_point(cx, p))),
                    )
                    .with_parsed(parsed);
                }
            }
        }
        let mut got: Vec<Vec<f64>> = (0..n).map(|c| per_point.iter().map(|a| a[c]).collect()).collect();
        let want = components(cx.references, n);
        snap_rounding(&expr, cx, (&first, &second, time), &mut got, &want);
        let wrong: Vec<usize> =
            (0..n).filter(|&c| diagnose(&got[c], &want[c], cx.tolerance) != Diagnosis::Correct).collect();
        let done =
            |j: Judged| j.with_parsed(parsed.clone()).with_got(per_point.clone()).with_formulas(vec![expr.clone()]);
        if wrong.is_empty() {
            return done(Judged::scored(
                1.0,
                Message::words("Correct: its Euler-Lagrange equations are the system's."),
            ));
        }
        // At rest the velocity terms vanish and q̈ = −M⁻¹∂U/∂q: a flipped sign there means
        // T and U were combined with the wrong relative sign.
        let at_rest = |p: &[f64]| {
            let mut r = p.to_vec();
            for &s in &second {
                r[s] = 0.0;
            }
            r
        };
        // Rest points without a reference force tell nothing; at least one must have one.
        let (mut flipped, mut forced) = (true, 0);
        for p in cx.points {
            let rest = at_rest(p);
            match ((cx.reference_at)(&rest), student(&rest)) {
                (Some(Value::Numbers(r)), Ok(s)) => {
                    if r.iter().all(|x| x.abs() <= 1e-9) {
                        continue;
                    }
                    forced += 1;
                    if !r.iter().zip(&s).all(|(a, b)| close(-a, *b, cx.tolerance)) {
                        flipped = false;
                        break;
                    }
                }
                _ => {
                    flipped = false;
                    break;
                }
            }
        }
        let flipped = flipped && forced > 0;
        if flipped {
            return done(Judged::scored(
                0.0,
                Message::simple_slip(
                    "T and U have the wrong relative sign: the Lagrangian is L = T − U (kinetic minus potential energy).",
                )
                .capitalized(),
            ));
        }
        let c = wrong[0];
        let coordinate = &self.coordinates[c];
        let i = (0..cx.points.len()).find(|&i| !close(got[c][i], want[c][i], cx.tolerance)).unwrap_or(0);
        let (yours, correct) = crate::answer::values::shown_pair(cx, got[c][i], want[c][i]);
        let differs = Message::words(at_point(cx, &cx.points[i]))
            .and_value(format!(": your L gives d²{coordinate}/dt² = {yours}, the correct one is {correct}"));
        let detail = match diagnose(&got[c], &want[c], cx.tolerance) {
            Diagnosis::Factor(f) => Message::slip(
                Message::words(format!(": its acceleration is off by a factor: {}", factor_message(f))),
                differs,
            ),
            Diagnosis::Sign => Message::slip(Message::words(": its acceleration has the wrong sign"), differs),
            _ => differs,
        };
        let others = if wrong.len() > 1 {
            let rest: Vec<&str> = wrong[1..].iter().map(|&k| self.coordinates[k].as_str()).collect();
            format!(" (the equation for {} differs too)", rest.join(", "))
        } else {
            String::new()
        };
        done(Judged::scored(
            0.0,
            Message::words(format!("The equation of motion for {coordinate} differs"))
                .and(detail)
                .and_words(format!("{others}.")),
        ))
    }
}
