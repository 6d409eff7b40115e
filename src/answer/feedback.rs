//! Mistake diagnosis: what a wrong series of values has in common with the right one.
//!
//! The checker hands over the student's and the reference values at the same points; this
//! module says whether they agree, and if not, whether the difference is a sign, a constant
//! factor, a reciprocal, a near miss from typed decimals, or something else.

use crate::numbers::{Tolerance, close, short};

#[derive(Debug, Clone, PartialEq)]
pub enum Diagnosis {
    Correct,
    /// The student's value is NaN at this point, or infinite while the reference is finite.
    Undefined(usize),
    Sign,
    Reciprocal,
    /// Student = √reference (ω typed where ω² is asked).
    SquareRoot,
    /// Student = reference² (ω² typed where ω is asked).
    Square,
    /// Student = factor × reference at every point.
    Factor(f64),
    /// Within this relative error everywhere, but outside the tolerance.
    Close(f64),
    /// Different at this point, with no pattern found.
    Differs(usize),
}

/// Relative errors below this are near misses (decimals for exact values), never "a
/// factor of 1.0002".
pub const CLOSE_BAND: f64 = 1e-2;

/// Compares the student's values with the reference values at the same points.
pub fn diagnose(got: &[f64], want: &[f64], tol: Tolerance) -> Diagnosis {
    let n = got.len().min(want.len());
    let all = |f: &dyn Fn(f64, f64) -> bool| (0..n).all(|i| f(got[i], want[i]));
    if all(&|g, w| close(g, w, tol)) {
        return Diagnosis::Correct;
    }
    if let Some(i) = (0..n).find(|&i| got[i].is_nan() || (got[i].is_infinite() && want[i].is_finite())) {
        return Diagnosis::Undefined(i);
    }
    let first_bad = (0..n).find(|&i| !close(got[i], want[i], tol)).unwrap_or(0);
    if want[..n].iter().any(|w| !w.is_finite()) {
        return Diagnosis::Differs(first_bad);
    }
    if all(&|g, w| close(-g, w, tol)) {
        return Diagnosis::Sign;
    }
    if (0..n).all(|i| want[i].abs() > 1e-12)
        && !(0..n).all(|i| (want[i].abs() - 1.0).abs() < 1e-9)
        && all(&|g, w| g != 0.0 && close(1.0 / g, w, tol))
    {
        return Diagnosis::Reciprocal;
    }
    // Squares and roots, unless the values are all 0 or 1 (where both read the same).
    let trivial = (0..n).all(|i| want[i].abs() < 1e-9 || (want[i].abs() - 1.0).abs() < 1e-9);
    if !trivial && (0..n).all(|i| want[i] >= 0.0) && all(&|g, w| close(g * g, w, tol)) {
        return Diagnosis::SquareRoot;
    }
    if !trivial && all(&|g, w| g >= 0.0 && close(g, w * w, tol)) {
        return Diagnosis::Square;
    }
    let ratio_points: Vec<usize> = (0..n).filter(|&i| want[i].abs() > 1e-9).collect();
    if let Some(&i0) = ratio_points.first() {
        let c = got[i0] / want[i0];
        let loose = Tolerance::new(1e-6, 1e-12);
        let consistent = ratio_points.iter().all(|&i| close(got[i] / want[i], c, loose))
            && (0..n).filter(|i| !ratio_points.contains(i)).all(|i| got[i].abs() <= 1e-9);
        // With one point every value is "a constant times" the answer: only name the small
        // factors a slip produces (2, 1/2, 3/2, π, 2π, √2 …).
        let believable = ratio_points.len() >= 2 || is_slip_factor(c);
        if consistent && believable && c.is_finite() && c != 0.0 && (c - 1.0).abs() >= CLOSE_BAND {
            return Diagnosis::Factor(c);
        }
    }
    // Relative to the values there, but never to less than a tenth of the largest: where the
    // reference passes near zero (an end of a range, a cancellation) a tiny difference is
    // still a near miss.
    let floor = 0.1 * crate::numbers::scale_of(want[..n].iter().copied());
    let rel = (0..n)
        .map(|i| (got[i] - want[i]).abs() / want[i].abs().max(got[i].abs()).max(floor).max(1e-300))
        .fold(0.0, f64::max);
    if rel < CLOSE_BAND {
        return Diagnosis::Close(rel);
    }
    Diagnosis::Differs(first_bad)
}

/// A readable name for a factor that is a small fraction p/q, or such a fraction times or
/// over π, √2 or √3: `2`, `1/2`, `2π`, `π/2`, `1/(2π)`, `√2`.
pub fn nice_factor(c: f64) -> Option<String> {
    let sign = if c < 0.0 { "-" } else { "" };
    let a = c.abs();
    let bases: [(f64, &str); 4] = [(1.0, ""), (std::f64::consts::PI, "π"), (2f64.sqrt(), "√2"), (3f64.sqrt(), "√3")];
    let integer = |x: f64| {
        let r = x.round();
        ((1.0..=64.0).contains(&r) && (x - r).abs() < 1e-9 * x.max(1.0)).then_some(r as u32)
    };
    for (b, name) in bases {
        for q in 1..=12u32 {
            // a = (p/q)·b
            if let Some(p) = integer(a / b * f64::from(q)) {
                let g = gcd(p, q);
                let (p, q) = (p / g, q / g);
                let s = match (p, q) {
                    (1, 1) if !name.is_empty() => name.to_string(),
                    (p, 1) => format!("{p}{name}"),
                    (1, q) if !name.is_empty() => format!("{name}/{q}"),
                    (p, q) => format!("{p}{name}/{q}"),
                };
                return Some(format!("{sign}{s}"));
            }
            // a = p/(q·b)
            if !name.is_empty()
                && let Some(p) = integer(a * b * f64::from(q))
            {
                let g = gcd(p, q);
                let (p, q) = (p / g, q / g);
                let s = if q == 1 { format!("{p}/{name}") } else { format!("{p}/({q}{name})") };
                return Some(format!("{sign}{s}"));
            }
        }
    }
    None
}

/// Factors of the form (p/q)·b or p/(q·b) with p, q ≤ 4 and b one of 1, π, √2, √3.
pub fn is_slip_factor(c: f64) -> bool {
    let a = c.abs();
    [1.0, std::f64::consts::PI, 2f64.sqrt(), 3f64.sqrt()].iter().any(|&b| {
        (1..=4).any(|p| {
            (1..=4).any(|q| {
                let (p, q) = (f64::from(p), f64::from(q));
                (a - p / q * b).abs() < 1e-9 * a || (a - p / (q * b)).abs() < 1e-9 * a
            })
        })
    })
}

fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 { a } else { gcd(b, a % b) }
}

/// The message for a factor: "2 times", "1/2 times", "-3.14 times" …
pub fn factor_message(c: f64) -> String {
    match nice_factor(c) {
        Some(name) => format!("your answer is {name} times the correct one"),
        None => format!(
            "your answer is {} times the correct one everywhere: the dependence on the variables is right, the constant is not",
            short(c)
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: Tolerance = Tolerance::new(1e-6, 1e-9);

    #[test]
    fn patterns_are_recognized() {
        let want = [1.0, 2.5, -3.0];
        assert_eq!(diagnose(&want, &want, T), Diagnosis::Correct);
        assert_eq!(diagnose(&[-1.0, -2.5, 3.0], &want, T), Diagnosis::Sign);
        assert_eq!(diagnose(&[2.0, 5.0, -6.0], &want, T), Diagnosis::Factor(2.0));
        assert_eq!(diagnose(&[1.0, 0.4, -1.0 / 3.0], &want, T), Diagnosis::Reciprocal);
        let squares = [4.0, 9.0, 0.25];
        assert_eq!(diagnose(&[2.0, 3.0, 0.5], &squares, T), Diagnosis::SquareRoot);
        assert_eq!(diagnose(&[-2.0, 3.0, 0.5], &squares, T), Diagnosis::SquareRoot, "either root");
        assert_eq!(diagnose(&[16.0, 81.0, 0.0625], &squares, T), Diagnosis::Square);
        // A factor within the closeness band of 1 is a near miss, not "1.0002 times".
        assert!(matches!(diagnose(&[1.0002, 2.5005, -3.0006], &want, T), Diagnosis::Close(_)));
        assert!(matches!(diagnose(&[1.0001, 2.5, -3.0], &want, T), Diagnosis::Close(_)));
        assert_eq!(diagnose(&[1.0, f64::NAN, -3.0], &want, T), Diagnosis::Undefined(1));
        assert_eq!(diagnose(&[1.0, 7.0, -3.0], &want, T), Diagnosis::Differs(1));
        assert_eq!(diagnose(&[f64::INFINITY], &[f64::INFINITY], T), Diagnosis::Correct);
        assert_eq!(diagnose(&[0.0], &[f64::INFINITY], T), Diagnosis::Differs(0));
        // One point: only tidy factors are named.
        assert_eq!(diagnose(&[12.0], &[6.0], T), Diagnosis::Factor(2.0));
        assert_eq!(diagnose(&[6.37], &[6.0], T), Diagnosis::Differs(0));
        assert_eq!(diagnose(&[27.0], &[6.0], T), Diagnosis::Differs(0));
        assert_eq!(diagnose(&[6.0 * std::f64::consts::PI], &[6.0], T), Diagnosis::Factor(std::f64::consts::PI));
    }

    #[test]
    fn factors_have_readable_names() {
        assert_eq!(nice_factor(2.0).as_deref(), Some("2"));
        assert_eq!(nice_factor(0.5).as_deref(), Some("1/2"));
        assert_eq!(nice_factor(-0.5).as_deref(), Some("-1/2"));
        assert_eq!(nice_factor(2.0 * std::f64::consts::PI).as_deref(), Some("2π"));
        assert_eq!(nice_factor(1.0 / std::f64::consts::PI).as_deref(), Some("1/π"));
        assert_eq!(nice_factor(2f64.sqrt()).as_deref(), Some("√2"));
        assert_eq!(nice_factor(1.5).as_deref(), Some("3/2"));
        assert_eq!(nice_factor(std::f64::consts::FRAC_PI_2).as_deref(), Some("π/2"));
        assert_eq!(nice_factor(0.5 / std::f64::consts::PI).as_deref(), Some("1/(2π)"));
        assert_eq!(nice_factor(0.123456), None);
        assert_eq!(short(9.8123456), "9.812");
        assert_eq!(short(1234.5678), "1235");
        assert_eq!(short(0.5), "0.5");
        assert_eq!(short(-2.0), "-2");
        assert_eq!(short(1e-7), "1.000e-7");
    }
}
