//! What the numeric kinds share: evaluating formulas at the points, explaining a wrong
//! component, and noticing a variable the answer wrongly uses or leaves out.

use super::feedback::{Diagnosis, diagnose, factor_message};
use super::{Judged, Judging, Message};
use crate::expr::{Expr, NonFinite};
use crate::models::Value;
use crate::numbers::{close, short};

/// `got[c][i]`: formula `c` at point `i`. A value that is infinite only because finite
/// numbers overflowed or were divided by zero becomes NaN: only a typed `inf` may match an
/// infinite reference.
pub fn evaluate(exprs: &[Expr], points: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut scratch = Vec::new();
    exprs
        .iter()
        .map(|e| {
            points
                .iter()
                .map(|p| {
                    let x = e.eval_with(p, &mut scratch);
                    if x.is_infinite() && e.non_finite_cause(p).is_some() { f64::NAN } else { x }
                })
                .collect()
        })
        .collect()
}

/// Why formula `e` has no value at point `i`, in words, for a NaN or infinite value there;
/// the correct value there is a value piece.
fn undefined_why(cx: &Judging, e: &Expr, i: usize, want: f64) -> Message {
    let at = at_point(cx, &cx.points[i]);
    let correct = cx.shown(want);
    match e.non_finite_cause(&cx.points[i]) {
        Some(NonFinite::Overflow) => Message::words(format!(
            "your answer overflows{at}: it exceeds about 1.8e308, the largest number the checker can hold; if you mean infinity, write inf"
        ))
        .and_value(format!(" (the correct value is {correct})")),
        Some(NonFinite::DivisionByZero) => Message::words(format!(
            "your answer divides by zero{at}, which is undefined, not infinite (if you mean infinity, write inf)"
        ))
        .and_value(format!("; the correct value is {correct}")),
        Some(NonFinite::Domain(what)) => Message::words(format!("your answer is undefined{at}: it takes {what}"))
            .and_value(format!("; the correct value is {correct}")),
        Some(NonFinite::Indeterminate) => Message::words(format!(
            "your answer is undefined{at}: it combines infinities into something with no value (inf - inf, 0·inf, inf/inf)"
        ))
        .and_value(format!("; the correct value is {correct}")),
        None if want.is_finite() => {
            Message::words(format!("your answer is infinite{at} but the correct value is finite"))
                .and_value(format!(" ({correct})"))
        }
        None => Message::words(format!("your answer is undefined{at} where the correct value is not"))
            .and_value(format!(" (it is {correct})")),
    }
}

/// `want[c][i]`: component `c` of the reference at point `i` (NaN where missing).
pub fn components(references: &[Value], len: usize) -> Vec<Vec<f64>> {
    (0..len).map(|c| references.iter().map(|r| r.numbers().get(c).copied().unwrap_or(f64::NAN)).collect()).collect()
}

/// `(x, y, …)` as the tool read a list.
pub fn printed_list(exprs: &[Expr]) -> String {
    format!("({})", exprs.iter().map(std::string::ToString::to_string).collect::<Vec<_>>().join(", "))
}

pub fn point_text(cx: &Judging, point: &[f64]) -> String {
    cx.names.iter().zip(point).map(|(n, x)| format!("{n} = {}", short(*x))).collect::<Vec<_>>().join(", ")
}

/// " at g = 9.81, l = 1" (empty without variables).
pub fn at_point(cx: &Judging, point: &[f64]) -> String {
    if point.is_empty() { String::new() } else { format!(" at {}", point_text(cx, point)) }
}

/// A near miss: decimals typed where an exact value is wanted, or an answer that rounds to
/// other figures than the reference.
pub fn close_message(cx: &Judging) -> String {
    match cx.tolerance.digits {
        Some(d) => format!(
            "close, but it does not agree with the correct value to {d} significant figures: rounded to {d} figures, the two are different numbers"
        ),
        None => "close, but not exact: write the exact value (sqrt(2), not 1.414)".to_string(),
    }
}

/// For an exercise that asks for `d` significant figures, an answer with a plain number
/// typed with fewer is refused as a format problem (not counted as an attempt), whatever
/// the variant: that 1.5 happens to be 1.50 in one variant must not make it right there and
/// wrong in the next. A whole number typed without a decimal point (`8`, `0`) is taken as
/// exact and judged by its value.
pub fn too_few_figures(cx: &Judging, input: &str) -> Option<Judged> {
    let d = cx.tolerance.digits?;
    let short: Vec<String> = crate::expr::bare_numbers(input)
        .into_iter()
        .filter(|n| n.contains(['.', 'e', 'E']))
        .filter_map(|n| {
            let k = crate::expr::significant_digits(&n);
            (k < usize::from(d)).then(|| format!("{} has {k}", crate::text::clean(&n)))
        })
        .collect();
    (!short.is_empty()).then(|| {
        Judged::invalid(format!(
            "Give {d} significant figures: {}. An answer is right when, rounded to {d} significant figures, it is the correct value rounded to {d}.",
            short.join(", ")
        ))
    })
}

/// The named slips of a diagnosis, as a message (None for the others).
pub fn slip_message(d: &Diagnosis) -> Option<Message> {
    Some(match *d {
        Diagnosis::Sign => Message::simple_slip("the sign is wrong"),
        Diagnosis::Reciprocal => Message::simple_slip("your answer is the reciprocal of the correct one"),
        Diagnosis::SquareRoot => {
            Message::simple_slip("your answer is the square root of the correct one (ω given where ω² is asked?)")
        }
        Diagnosis::Square => {
            Message::simple_slip("your answer is the square of the correct one (ω² given where ω is asked?)")
        }
        Diagnosis::Factor(c) => Message::simple_slip(factor_message(c)),
        _ => return None,
    })
}

/// Explains a wrong component (formula `e`) given its diagnosis.
pub fn explain(d: &Diagnosis, cx: &Judging, e: &Expr, got: &[f64], want: &[f64]) -> Message {
    if let Some(m) = slip_message(d) {
        // Where everything may be shown, the values too.
        let i = (0..got.len().min(want.len())).find(|&i| !close(got[i], want[i], cx.tolerance)).unwrap_or(0);
        let (yours, correct) = distinct_pair(
            got.get(i).copied().unwrap_or(f64::NAN),
            want.get(i).copied().unwrap_or(f64::NAN),
            cx.scale(),
        );
        let at = at_point(cx, cx.points.get(i).map_or(&[][..], Vec::as_slice));
        return m.and_value(format!(
            " ({}yours is {yours}, the correct one {correct})",
            if at.is_empty() { String::new() } else { format!("{}: ", at.trim_start()) }
        ));
    }
    match *d {
        Diagnosis::Undefined(i) => undefined_why(cx, e, i, want[i]),
        Diagnosis::Close(_) => Message::words(close_message(cx)),
        Diagnosis::Differs(i) => differs(cx, i, got[i], want[i]),
        _ => Message::words("correct"),
    }
}

/// "it differs from the correct value at x = 1", then the two values.
pub fn differs(cx: &Judging, i: usize, got: f64, want: f64) -> Message {
    let (yours, correct) = distinct_pair(got, want, cx.scale());
    Message::words(format!("it differs from the correct value{}", at_point(cx, &cx.points[i])))
        .and_value(format!(": yours is {yours}, the correct one {correct}"))
}

/// Two values in the short display, with as many more digits as it takes for them to read
/// differently ("yours is 12.77, the correct one 12.77" tells a student nothing; 1.5539
/// beside 1.5541 needs five). Rounding noise against `scale` (the reference's,
/// [`Judging::scale`]) is 0.
pub(crate) fn distinct_pair(a: f64, b: f64, scale: f64) -> (String, String) {
    let (a, b) = (crate::numbers::denoised(a, scale), crate::numbers::denoised(b, scale));
    let (sa, sb) = (short(a), short(b));
    if sa != sb || a == b {
        return (sa, sb);
    }
    for digits in 5..=17 {
        let (sa, sb) = (crate::numbers::short_digits(a, digits), crate::numbers::short_digits(b, digits));
        if sa != sb {
            return (sa, sb);
        }
    }
    (crate::numbers::format_number(a), crate::numbers::format_number(b))
}

/// The student's value and the reference's, as feedback shows them side by side
/// ([`distinct_pair`] against the reference's scale).
pub fn shown_pair(cx: &Judging, got: f64, want: f64) -> (String, String) {
    distinct_pair(got, want, cx.scale())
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
/// values alone do not tell the story. Where no pattern fits the whole answer (or it is
/// only close), a slip in one of its terms is looked for ([`term_slip`]).
pub fn explain_component(cx: &Judging, e: &Expr, c: usize, got: &[f64], want: &[f64]) -> Message {
    let d = diagnose(got, want, cx.tolerance);
    let plain = with_dependency(cx, e, c, &d, explain(&d, cx, e, got, want));
    // A near miss may be a slip in a small term too: the exact change is the better word.
    let first_bad = || (0..got.len().min(want.len())).find(|&i| !close(got[i], want[i], cx.tolerance));
    let at_point_index = match d {
        Diagnosis::Differs(i) => Some(i),
        Diagnosis::Close(_) => first_bad(),
        _ => None,
    };
    if let Some(i) = at_point_index
        && let Some(named) = term_slip(cx, e, want)
    {
        let (yours, correct) = shown_pair(cx, got[i], want[i]);
        let at = at_point(cx, &cx.points[i]);
        let values = format!(
            " ({}yours is {yours}, the correct one {correct})",
            if at.is_empty() { String::new() } else { format!("{}: ", at.trim_start()) }
        );
        let named = match dependency_note(cx, e, c) {
            Some(note) => Message::words(format!("{note}; {named}")),
            None => Message::words(named),
        };
        return Message::slip(named.and_value(values), plain);
    }
    plain
}

/// The most top-level terms [`term_slip`] tries (each costs one evaluation per point and
/// four sums).
const MAX_TERMS_TRIED: usize = 12;

/// A slip in one top-level term of the answer: if exactly one change to exactly one term
/// (its sign flipped, it halved, doubled or dropped) makes the answer right at every point,
/// that change in words ("the sign of the term p is wrong"). The reference follows from it,
/// so callers make it a slip. None with fewer than two terms (the whole-answer patterns
/// cover one), fewer than two points (one value fits too many changes), or a term that has
/// no value somewhere.
fn term_slip(cx: &Judging, e: &Expr, want: &[f64]) -> Option<String> {
    let terms = e.top_level_terms();
    let n = want.len().min(cx.points.len());
    if terms.len() < 2 || n < 2 {
        return None;
    }
    let exprs: Vec<Expr> = terms.iter().map(|&(_, id)| e.subtree(id)).collect();
    let mut scratch = Vec::new();
    let mut values: Vec<Vec<f64>> = Vec::with_capacity(terms.len());
    for (&(sign, _), t) in terms.iter().zip(&exprs) {
        let v: Vec<f64> = cx.points[..n].iter().map(|p| sign * t.eval_with(p, &mut scratch)).collect();
        if v.iter().any(|x| !x.is_finite()) {
            return None;
        }
        values.push(v);
    }
    // (factor on the term that makes the answer right, what the term's slip is)
    let changes: [(f64, &str); 4] = [
        (-1.0, "the sign of the term {} is wrong"),
        (0.5, "the term {} is twice what it should be"),
        (2.0, "the term {} is half what it should be"),
        (0.0, "the term {} should not be there"),
    ];
    let mut found: Option<String> = None;
    for (t, term) in exprs.iter().enumerate().take(MAX_TERMS_TRIED) {
        for (k, words) in changes {
            let fixed: Vec<f64> = (0..n)
                .map(|i| values.iter().enumerate().map(|(s, v)| if s == t { k * v[i] } else { v[i] }).sum())
                .collect();
            if (0..n).all(|i| close(fixed[i], want[i], cx.tolerance)) {
                if found.is_some() {
                    return None;
                }
                found = Some(words.replace("{}", &term.to_string()));
            }
        }
    }
    found
}

/// `base` with the note on variable dependence in front, for the diagnoses whose values
/// alone do not tell the story.
pub fn with_dependency(cx: &Judging, e: &Expr, c: usize, d: &Diagnosis, base: Message) -> Message {
    match d {
        Diagnosis::Differs(_) | Diagnosis::Factor(_) => match dependency_note(cx, e, c) {
            Some(note) => Message::words(format!("{note}; ")).and(base),
            None => base,
        },
        _ => base,
    }
}

pub use super::message::capitalize;

#[cfg(test)]
mod tests {
    #[test]
    fn values_that_differ_never_read_alike() {
        let (a, b) = super::distinct_pair(12.7701, 12.7712, 12.7712);
        assert_ne!(a, b, "{a} vs {b}");
        assert_eq!(super::distinct_pair(2.0, 3.0, 3.0), ("2".to_string(), "3".to_string()));
    }
}
