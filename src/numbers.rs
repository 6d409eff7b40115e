//! Numbers as people read them and as the checker compares them: the one home for
//! formatting (round-trip, short, JSON) and for tolerance comparison, used by every layer
//! from the formula language up to the reports.

use serde::{Deserialize, Serialize};

/// Shortest round-trip decimal form; integers without a trailing `.0`, `inf` for infinity,
/// exponent notation outside 1e-4..1e15.
pub fn format_number(x: f64) -> String {
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    if x == x.trunc() && x.abs() < 1e15 {
        return format!("{}", x as i64);
    }
    let a = x.abs();
    if !(1e-4..1e15).contains(&a) {
        return format!("{x:e}");
    }
    format!("{x}")
}

/// A number for a message: four significant digits.
pub fn short(x: f64) -> String {
    short_digits(x, 4)
}

/// A number for a message with `digits` significant digits (at least 1): fixed decimals
/// from 1e-3 to 1e5, exponent notation outside, trailing zeros of the decimals dropped.
pub fn short_digits(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return format_number(x);
    }
    if x == 0.0 {
        return "0".into();
    }
    let digits = digits.clamp(1, 17);
    let a = x.abs();
    if (1e-3..1e5).contains(&a) {
        let decimals = (digits as i32 - 1 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
    } else {
        let decimals = digits - 1;
        format!("{x:.decimals$e}")
    }
}

/// Below this fraction of the scale of the values it is shown with, a value is rounding
/// noise of the core (whose references are accurate to about 1e-12 relative), not a value.
pub const ROUNDING_ZERO: f64 = 1e-12;

/// `x`, or 0 where it is zero up to rounding against `scale`, the largest magnitude among
/// the values it is shown with (the other components, the reference at every sample
/// point): `cos(π/2)`'s 6.1e-17 beside a 1 is a 0. A scale of 0 changes nothing.
pub fn denoised(x: f64, scale: f64) -> f64 {
    if x.is_finite() && scale.is_finite() && x.abs() <= ROUNDING_ZERO * scale { 0.0 } else { x }
}

/// [`short`] of a value shown beside values of magnitude up to `scale` ([`denoised`]).
pub fn short_at(x: f64, scale: f64) -> String {
    short(denoised(x, scale))
}

/// The largest finite magnitude among `values` (0 for none): the scale for [`denoised`].
pub fn scale_of(values: impl IntoIterator<Item = f64>) -> f64 {
    values.into_iter().filter(|x| x.is_finite()).fold(0.0, |m, x| m.max(x.abs()))
}

/// A number in a report: JSON has no infinity, so non-finite values are written as strings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl Serialize for Num {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        if self.0 == self.0.trunc() && self.0.abs() < 1e15 {
            s.serialize_i64(self.0 as i64)
        } else if self.0.is_finite() {
            s.serialize_f64(self.0)
        } else {
            s.serialize_str(&format_number(self.0))
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerance {
    /// Relative tolerance.
    pub rel: f64,
    /// Absolute tolerance, for values near zero.
    pub abs: f64,
    /// Significant figures the answer must agree to (an exercise's `significant_figures`):
    /// when set, values agree when they round to the same `digits` figures, in place of
    /// `rel` ([`same_figures`]).
    #[serde(default, skip_deserializing, skip_serializing_if = "Option::is_none")]
    pub digits: Option<u8>,
}

impl Tolerance {
    pub const fn new(rel: f64, abs: f64) -> Self {
        Self { rel, abs, digits: None }
    }

    /// Agreement to `d` significant figures: the same value once both are rounded to them.
    pub const fn digits(d: u8) -> Self {
        Self { rel: 0.0, abs: 0.0, digits: Some(d) }
    }
}

/// One unit in the `d`-th significant digit of `x` (`unit(4.862, 4) = 0.001`).
pub fn unit_in_digit(x: f64, d: u8) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return 0.0;
    }
    10f64.powi(x.abs().log10().floor() as i32 - i32::from(d) + 1)
}

/// How near a half a value must lie, in units of its last kept digit, to count as one: a
/// typed `1.555` is 1.55499999999999993782 in binary, and a reference computed as a half
/// carries rounding of about 1e-12 relative.
const HALF_BAND: f64 = 1e-6;

/// `x` rounded to `d` significant figures, in units of the last kept digit: `(k, unit)`
/// with `x ≈ k·unit`, `10^(d−1) ≤ |k| ≤ 10^d` (`|k| = 10^d` only where rounding carries
/// into a new digit, 9.996 → 10.0, which is then one figure at the larger unit). A value
/// within [`HALF_BAND`] of a half gives both neighbours.
fn rounded_figures(x: f64, d: u8) -> Vec<f64> {
    if x == 0.0 {
        return vec![0.0];
    }
    let unit = unit_in_digit(x, d);
    let k = x / unit;
    let below = k.floor();
    let frac = k - below;
    let mut out = if (frac - 0.5).abs() <= HALF_BAND {
        vec![below * unit, (below + 1.0) * unit]
    } else {
        // Half away from zero, as people round.
        vec![k.round() * unit]
    };
    out.dedup();
    out
}

/// Whether `a` and `b` agree to `d` significant figures: each rounded to `d` figures
/// (half away from zero; at an exact half either neighbour), the two roundings are the
/// same number. So 1.55 and 1.554 agree with 1.5539, 1.56 and 1.562 do not; 10.0 agrees
/// with 9.996.
pub fn same_figures(a: f64, b: f64, d: u8) -> bool {
    if !a.is_finite() || !b.is_finite() {
        return a == b;
    }
    let ra = rounded_figures(a, d);
    let rb = rounded_figures(b, d);
    ra.iter().any(|x| rb.iter().any(|y| (x - y).abs() <= 1e-9 * x.abs().max(y.abs())))
}

/// Whether two values agree: equal infinities, or within `abs + rel·max(|a|,|b|)`, or
/// with `digits` set, the same when both are rounded to that many significant figures
/// ([`same_figures`]; `abs` still lets values near zero agree).
pub fn close(a: f64, b: f64, tol: Tolerance) -> bool {
    if a.is_infinite() || b.is_infinite() {
        return a == b;
    }
    if let Some(d) = tol.digits {
        return (a - b).abs() <= tol.abs || same_figures(a, b, d);
    }
    (a - b).abs() <= tol.abs + tol.rel * a.abs().max(b.abs())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formatting_and_closeness() {
        assert_eq!(format_number(2.0), "2");
        assert_eq!(format_number(0.5), "0.5");
        assert_eq!(format_number(f64::INFINITY), "inf");
        assert_eq!(format_number(1e20), "1e20");
        assert_eq!(short(9.8123456), "9.812");
        assert_eq!(short(1234.5678), "1235");
        assert_eq!(short(1e-7), "1.000e-7");
        let t = Tolerance::new(1e-6, 1e-9);
        assert!(close(1.0, 1.0 + 1e-7, t));
        assert!(!close(1.0, 1.001, t));
        assert!(!close(f64::NAN, f64::NAN, t), "NaN never compares equal");
        assert!(close(f64::INFINITY, f64::INFINITY, t));
        assert!(!close(1.7e308, -1.7e308, t));
        // Four significant figures: one unit in the fourth digit.
        let t = Tolerance::digits(4);
        assert_eq!(unit_in_digit(4.862, 4), 0.001);
        assert_eq!(unit_in_digit(16.03, 4), 0.01);
        assert_eq!(unit_in_digit(-0.0123, 2), 0.001);
        assert!(close(4.862, 4.86237, t) && close(16.03, 16.0289, t));
        // One unit off in the last figure is a different rounding, not agreement.
        assert!(!close(4.863, 4.86237, t) && !close(4.861, 4.86237, t));
        assert!(!close(4.86, 4.86237 + 0.001, t) && !close(4.9, 4.86237, t) && !close(16.0, 16.0289, t));
    }

    #[test]
    fn significant_figures_compare_roundings() {
        let t = Tolerance::digits(3);
        // 1.5539 rounds to 1.55.
        for ok in [1.55, 1.554, 1.5549, 1.5539, 1.545] {
            assert!(close(ok, 1.5539, t), "{ok}");
        }
        for bad in [1.56, 1.562, 1.54, 1.5551] {
            assert!(!close(bad, 1.5539, t), "{bad}");
        }
        // Rounding carries into a new digit: 9.996 is 10.0 to three figures.
        assert!(close(10.0, 9.996, t) && close(9.9951, 9.996, t) && close(10.04, 9.996, t));
        assert!(!close(9.99, 9.996, t) && !close(10.1, 9.996, t));
        // Exact halves: the typed 1.555 is either neighbour, as is a reference at a half.
        assert!(close(1.555, 1.5551, t) && close(1.555, 1.5549, t));
        assert!(close(1.56, 1.555 + 1e-13, t) && close(1.55, 1.555 - 1e-13, t));
        // Negative values round the same way; zero agrees with zero.
        assert!(close(-1.55, -1.5539, t) && !close(-1.56, -1.5539, t) && close(0.0, 0.0, t));
        assert!(!close(f64::NAN, 1.0, t) && close(f64::INFINITY, f64::INFINITY, t));
    }

    #[test]
    fn rounding_noise_is_shown_as_zero_against_its_scale() {
        let m = [1.1102230246251565e-16, -1.1102230246251565e-16, 1.0, 0.9999999999999998];
        let scale = scale_of(m);
        assert_eq!(scale, 1.0);
        let shown: Vec<String> = m.iter().map(|x| short_at(*x, scale)).collect();
        assert_eq!(shown, ["0", "0", "1", "1"]);
        assert_eq!(short_at(-7.1e-15, 69.0), "0", "no minus sign on a rounded zero");
        // A small value that is not noise beside its scale keeps its digits.
        assert_eq!(short_at(1e-7, 1.0), "1.000e-7");
        assert_eq!(short_at(2.5e-16, 1e-15), "2.500e-16", "tiny everywhere is a scale of its own");
        // Nothing to compare with: the value as it is.
        assert_eq!(short_at(1.1e-16, 0.0), "1.100e-16");
        assert_eq!(scale_of([f64::NAN, f64::INFINITY, -3.0]), 3.0);
        assert_eq!(short_at(f64::INFINITY, 1.0), "inf");
    }
}
