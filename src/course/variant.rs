//! Per-student variants: every exercise's parameters drawn for one student.
//!
//! A variant is a pure function of (course version, student, exercise id), so a grade can be
//! reproduced years later on any machine:
//!
//! 1. seed = FNV-1a 64 of the UTF-8 bytes `"lagrange-variant-1\0" + course_version + "\0" +
//!    student + "\0" + exercise_id`, the student's identity normalized by
//!    [`normalize_identity`] (trimmed, inner runs of white space made one space, lower-cased),
//!    so that ` Ada@Uni.edu` and `ada@uni.edu` are one student. Course version "1" predates
//!    the normalization: its identities are only trimmed, so its variants stay as they were;
//! 2. a SplitMix64 stream from that seed; for each parameter in file order, one draw
//!    `u = next_f64()`: from `values` the element `floor(u · len)`, otherwise
//!    `low + u · (high − low)` rounded to the nearest multiple of the step (kept in range);
//! 3. the draw is kept when the exercise's rules hold (`require_positive` formulas that use
//!    only parameters are positive, and the reference can be computed); otherwise the stream
//!    continues with a fresh draw of all parameters, up to 100 times, then the defaults.
//!
//! Parameters whose range is a single point keep that value and consume no draw.

use super::exercise::Exercise;
use super::sampling;
use super::schema::ParamSpec;
use crate::rng::{SplitMix64, fnv1a64};

const TRIES: usize = 100;

/// The seed of a student's variant of an exercise (reported with grades).
pub fn seed(course_version: &str, student: &str, exercise_id: &str) -> u64 {
    let identity = if course_version == "1" { student.trim().to_string() } else { normalize_identity(student) };
    let text = format!("lagrange-variant-1\0{course_version}\0{identity}\0{exercise_id}");
    fnv1a64(text.as_bytes())
}

/// A student's identity as variants, duplicates and gradebooks compare it: surrounding
/// white space dropped, inner runs of white space made one space, lower-cased (Unicode's
/// lower-case mapping, so `Ada@Uni.edu`, `ADA@uni.edu ` and `ada@uni.edu` are one student,
/// and so are `S1234` and `s1234`). Emails, student ids and names are compared alike.
pub fn normalize_identity(identity: &str) -> String {
    let mut out = String::with_capacity(identity.len());
    for word in identity.split_whitespace() {
        if !out.is_empty() {
            out.push(' ');
        }
        out.extend(word.chars().flat_map(char::to_lowercase));
    }
    out
}

/// The rounding step of a parameter: its own, or a round number near 1/100 of the range.
pub fn step(p: &ParamSpec) -> f64 {
    if let Some(s) = p.step.filter(|s| *s > 0.0 && s.is_finite()) {
        return s;
    }
    let span = p.range[1] - p.range[0];
    if span <= 0.0 {
        return 1.0;
    }
    10f64.powf((span / 100.0).log10().floor())
}

fn draw(p: &ParamSpec, rng: &mut SplitMix64) -> f64 {
    if let Some(values) = p.values.as_ref().filter(|v| !v.is_empty()) {
        let i = ((rng.next_f64() * values.len() as f64) as usize).min(values.len() - 1);
        return values[i];
    }
    let [lo, hi] = p.range;
    if lo == hi {
        return lo;
    }
    let s = step(p);
    let x = lo + rng.next_f64() * (hi - lo);
    // Round to the step, stay inside the range, and print cleanly (no 0.30000000000000004).
    let rounded = ((x / s).round() * s).clamp(lo, hi);
    let decimals = (-s.log10().floor()).max(0.0) as i32;
    let f = 10f64.powi(decimals);
    (rounded * f).round() / f
}

/// Whether a drawn parameter set is usable: parameter-only rules hold and the reference can
/// be computed at the sample points.
pub fn usable(ex: &Exercise, params: &[f64]) -> bool {
    if !ex.param_rules_hold(params) {
        return false;
    }
    // Cached: the check that usually follows reuses these samples.
    sampling::samples_cached(ex, params).is_ok()
}

/// A student's parameter values, or None when no usable draw was found in 100 tries.
pub fn try_params(ex: &Exercise, course_version: &str, student: &str) -> Option<Vec<f64>> {
    if ex.spec.params.is_empty() {
        return Some(Vec::new());
    }
    let mut rng = SplitMix64::new(seed(course_version, student, ex.id()));
    for _ in 0..TRIES {
        let p: Vec<f64> = ex.spec.params.iter().map(|p| draw(p, &mut rng)).collect();
        if usable(ex, &p) {
            return Some(p);
        }
    }
    None
}

/// A student's parameter values for an exercise (the defaults if no draw was usable, which
/// `lagrange validate` reports).
pub fn params_for(ex: &Exercise, course_version: &str, student: &str) -> Vec<f64> {
    try_params(ex, course_version, student).unwrap_or_else(|| ex.default_params())
}
