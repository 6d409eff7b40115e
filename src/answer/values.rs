//! What the numeric kinds share: evaluating formulas at the points, explaining a wrong
//! component, and noticing a variable the answer wrongly uses or leaves out.

use super::Judging;
use super::feedback::{Diagnosis, diagnose, factor_message};
use crate::expr::Expr;
use crate::models::Value;
use crate::numbers::{close, short};

/// `got[c][i]`: formula `c` at point `i`.
pub fn evaluate(exprs: &[Expr], points: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut scratch = Vec::new();
    exprs.iter().map(|e| points.iter().map(|p| e.eval_with(p, &mut scratch)).collect()).collect()
}

/// `want[c][i]`: component `c` of the reference at point `i` (NaN where missing).
pub fn components(references: &[Value], len: usize) -> Vec<Vec<f64>> {
    (0..len).map(|c| references.iter().map(|r| r.numbers().get(c).copied().unwrap_or(f64::NAN)).collect()).collect()
}

/// `(x, y, …)` as the tool read a list.
pub fn printed_list(exprs: &[Expr]) -> String {
    format!("({})", exprs.iter().map(|e| e.to_string()).collect::<Vec<_>>().join(", "))
}

pub fn point_text(cx: &Judging, point: &[f64]) -> String {
    cx.names.iter().zip(point).map(|(n, x)| format!("{n} = {}", short(*x))).collect::<Vec<_>>().join(", ")
}

/// " at g = 9.81, l = 1" (empty without variables).
pub fn at_point(cx: &Judging, point: &[f64]) -> String {
    if point.is_empty() { String::new() } else { format!(" at {}", point_text(cx, point)) }
}

/// Explains a wrong component given its diagnosis.
pub fn explain(d: &Diagnosis, cx: &Judging, got: &[f64], want: &[f64]) -> String {
    match *d {
        Diagnosis::Correct => "correct".into(),
        Diagnosis::Undefined(i) if got[i].is_infinite() => format!(
            "your answer is infinite{} but the correct value is finite ({})",
            at_point(cx, &cx.points[i]),
            short(want[i])
        ),
        Diagnosis::Undefined(i) => format!(
            "your answer is undefined{} (a square root or logarithm of a negative number, or a division by zero?) where the correct value is {}",
            at_point(cx, &cx.points[i]),
            short(want[i])
        ),
        Diagnosis::Sign => "the sign is wrong".into(),
        Diagnosis::Reciprocal => "your answer is the reciprocal of the correct one".into(),
        Diagnosis::Factor(c) => factor_message(c),
        Diagnosis::Close(rel) => format!(
            "close, but off by a relative {} (the tolerance is {}): use exact values such as sqrt(2) or pi instead of decimals",
            short(rel),
            short(cx.tolerance.rel)
        ),
        Diagnosis::Differs(i) => format!(
            "it differs from the correct value{}: yours is {}, the correct one {}",
            at_point(cx, &cx.points[i]),
            short(got[i]),
            short(want[i])
        ),
    }
}

/// Which point coordinates change `f` (values at the base points vs. with one swapped).
fn dependence(cx: &Judging, f: &dyn Fn(&[f64]) -> Option<f64>) -> Vec<bool> {
    let n = cx.names.len();
    let mut out = vec![false; n];
    let pairs = cx.points.len().saturating_sub(1).min(4);
    for (var, dep) in out.iter_mut().enumerate() {
        for a in 0..pairs {
            let mut q = cx.points[a].clone();
            q[var] = cx.points[a + 1][var];
            if !(cx.admissible)(&q) {
                continue;
            }
            if let (Some(x), Some(y)) = (f(&cx.points[a]), f(&q))
                && !close(x, y, cx.tolerance)
            {
                *dep = true;
                break;
            }
        }
    }
    out
}

/// A note on variables the answer wrongly uses or leaves out, if any.
pub fn dependency_note(cx: &Judging, expr: &Expr, component: usize) -> Option<String> {
    if cx.names.is_empty() || cx.points.len() < 2 {
        return None;
    }
    let reference = |p: &[f64]| (cx.reference_at)(p).and_then(|v| v.numbers().get(component).copied());
    let student = |p: &[f64]| Some(expr.eval(p)).filter(|x| x.is_finite());
    let r = dependence(cx, &reference);
    let st = dependence(cx, &student);
    let names = |pick: &dyn Fn(usize) -> bool| -> Vec<String> {
        (0..r.len()).filter(|&i| pick(i)).map(|i| cx.names[i].clone()).collect()
    };
    let missing = names(&|i| r[i] && !st[i]);
    let extra = names(&|i| st[i] && !r[i]);
    let mut notes = Vec::new();
    if !missing.is_empty() {
        notes.push(format!("your answer does not depend on {}, but the correct one does", missing.join(", ")));
    }
    if !extra.is_empty() {
        notes.push(format!("your answer depends on {}, but the correct one does not", extra.join(", ")));
    }
    (!notes.is_empty()).then(|| notes.join("; "))
}

/// Explains component `c` (answer `e`), adding a note on variable dependence when the
/// values alone do not tell the story.
pub fn explain_component(cx: &Judging, e: &Expr, c: usize, got: &[f64], want: &[f64]) -> String {
    let d = diagnose(got, want, cx.tolerance);
    let base = explain(&d, cx, got, want);
    match d {
        Diagnosis::Differs(_) | Diagnosis::Factor(_) => match dependency_note(cx, e, c) {
            Some(note) => format!("{note}; {base}"),
            None => base,
        },
        _ => base,
    }
}

pub fn capitalize(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().collect::<String>() + c.as_str(),
        None => String::new(),
    }
}
