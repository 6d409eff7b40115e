//! A direction or mode shape: numbers compared up to a non-zero factor (either sense).
//! Every comparison is written so that NaN fails it.

use crate::answer::values::{at_point, components, evaluate, printed_list};
use crate::answer::{Judged, Judging, Kind, Message, SpecContext};
use crate::numbers::short;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    pub length: usize,
}

/// `x` scaled so that its largest component is ±1, or None for the zero vector. Scaling
/// first keeps norms and dot products finite and exact for any magnitude from the smallest
/// subnormal to the largest double (1e-170 or 1e160 squared would underflow or overflow).
fn scaled(x: &[f64]) -> Option<Vec<f64>> {
    let m = x.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    (m > 0.0 && m.is_finite()).then(|| x.iter().map(|a| a / m).collect())
}

/// A direction as it is written, scaled so that its largest component is ±1 (`(1, 1.414)`).
fn direction_text(w: &[f64]) -> String {
    let scale = crate::numbers::scale_of(w.iter().copied());
    format!("({})", w.iter().map(|x| crate::numbers::short_at(*x, scale)).collect::<Vec<_>>().join(", "))
}

/// Sine and cosine of the angle between two non-zero vectors given scaled (see [`scaled`]).
/// The sine comes from the part of `g` orthogonal to `w`, accurate for nearly parallel
/// vectors where `1 − cos²` would lose half the digits. NaN in, NaN out.
fn sin_cos(g: &[f64], w: &[f64]) -> (f64, f64) {
    let norm = |x: &[f64]| x.iter().map(|a| a * a).sum::<f64>().sqrt();
    let (ng, nw) = (norm(g), norm(w));
    let proj = g.iter().zip(w).map(|(a, b)| a * b).sum::<f64>() / nw;
    let perp = g.iter().zip(w).map(|(a, b)| a - proj * b / nw).map(|x| x * x).sum::<f64>().sqrt();
    (perp / ng, proj / ng)
}

impl Kind for Spec {
    fn name(&self) -> &'static str {
        "direction"
    }
    fn value_answer(&self) -> bool {
        true
    }
    fn reference_len(&self) -> Option<usize> {
        Some(self.length)
    }
    fn describe(&self) -> String {
        format!("{} numbers separated by commas; any non-zero multiple is accepted", self.length)
    }
    fn check_spec(&self, _cx: &SpecContext) -> Vec<String> {
        super::check_length(self.length)
    }
    fn judge(&self, input: &str, cx: &Judging) -> Judged {
        let exprs = match super::list::read_list(input, cx, self.length, &self.describe()) {
            Ok(e) => e,
            Err(j) => return *j,
        };
        let n = self.length;
        let got = evaluate(&exprs, cx.points);
        let want = components(cx.references, n);
        let per_point: Vec<Vec<f64>> = (0..cx.points.len()).map(|i| (0..n).map(|c| got[c][i]).collect()).collect();
        let done = |j: Judged| j.with_parsed(printed_list(&exprs)).with_got(per_point.clone());
        let tol = cx.tolerance.rel.max(1e-12);
        for i in 0..cx.points.len() {
            let g = &per_point[i];
            let w: Vec<f64> = (0..n).map(|c| want[c][i]).collect();
            if g.iter().any(|x| !x.is_finite()) {
                return done(Judged::scored(
                    0.0,
                    Message::words(format!("A component of your vector is undefined{}.", at_point(cx, &cx.points[i]))),
                ));
            }
            let Some(g) = scaled(g) else {
                return done(Judged::scored(
                    0.0,
                    Message::words("The zero vector has no direction: give a non-zero vector."),
                ));
            };
            let Some(w) = scaled(&w).filter(|w| w.iter().all(|x| x.is_finite())) else {
                return Judged::invalid(
                    "this exercise cannot be checked: its reference direction is zero or undefined",
                );
            };
            let (sin, cos) = sin_cos(&g, &w);
            if sin <= tol {
                continue;
            }
            let degrees = short(sin.atan2(cos.abs()).to_degrees());
            // The angle, with the answer, pins the direction down: it is a value.
            let angle = if sin < 1e-2 {
                Message::words(
                    "Very nearly parallel but outside the tolerance: use exact values such as sqrt(2) instead of decimals",
                )
                .and_value(format!(" (the angle between them is {degrees}°)"))
            } else {
                Message::words("Not parallel to the correct direction").and_value(format!(
                    ": the angle between them is {degrees}°, and the correct direction is {}",
                    direction_text(&w)
                ))
            };
            let mut msg = angle.clone();
            // A single flipped sign is a common slip: say which component.
            for c in 0..n {
                let mut flipped = g.clone();
                flipped[c] = -flipped[c];
                if g[c] != 0.0 && sin_cos(&flipped, &w).0 <= tol {
                    let named = if n == 2 {
                        "The two components have the wrong relative sign: the sizes are right".to_string()
                    } else {
                        format!("Component {} has the wrong sign relative to the others", c + 1)
                    };
                    msg = Message::slip(Message::words(named), angle);
                    break;
                }
            }
            return done(Judged::scored(0.0, msg.and_words(format!("{}.", at_point(cx, &cx.points[i])))));
        }
        done(Judged::scored(1.0, Message::words("Correct (any non-zero multiple is accepted).")))
    }
}
