//! Copy detection: a wrong answer that is right for another student's variant.
//!
//! Only value answers are compared (an exercise without variables whose reference is a
//! list of numbers: numbers, vectors, directions, matrices, index contractions …; choices
//! are left out, since among a few options a wrong one is always someone's right one).
//! The first pass computes each student's reference once ([`prepare`]); [`Index`] sorts
//! them by a fingerprint per exercise, so a wrong answer is looked up by binary search in a
//! window the exercise's tolerance allows and confirmed component by component, never
//! compared with every other student.

use crate::answer::AnswerSpec;
use crate::answer::kinds::matrix::Compare;
use crate::course::{Exercise, sampling, variant};
use crate::models::Value;
use crate::numbers::close;

/// Most identities listed per flagged answer.
pub const MAX_LISTED: usize = 20;

/// A student's variant of one value exercise and the reference for it.
#[derive(Debug, Clone)]
pub struct Prepared {
    /// The exercise (index into the course's exercises).
    pub exercise: u32,
    pub params: Box<[f64]>,
    /// None where the reference could not be computed (then grading reports why).
    pub reference: Option<Value>,
}

/// Whether answers to `ex` are compared across the class.
pub fn detectable(ex: &Exercise) -> bool {
    ex.point_names().is_empty() && ex.kind().reference_len().is_some() && !ex.spec.params.is_empty()
}

/// The student's variant of `ex` and its reference (computed once, reused for grading).
pub fn prepare(ex: &Exercise, k: u32, version: &str, identity: &str) -> Prepared {
    let params = variant::params_for(ex, version, identity);
    let reference = sampling::samples_cached(ex, &params).ok().and_then(|s| s.references.first().cloned());
    Prepared { exercise: k, params: params.into_boxed_slice(), reference }
}

/// Whether the answer is compared up to a factor (directions, matrices up to a factor).
fn scale_free(ex: &Exercise) -> bool {
    matches!(&ex.spec.answer, AnswerSpec::Direction(_))
        || matches!(&ex.spec.answer, AnswerSpec::Matrix(m) if m.compare == Compare::UpToFactor)
}

/// The values in the form they are compared in: sorted for a set, scaled so that the
/// largest is 1 (sign included) where only the direction counts.
fn fingerprint(ex: &Exercise, values: &[f64]) -> Option<Vec<f64>> {
    if values.is_empty() || values.iter().any(|x| !x.is_finite()) {
        return None;
    }
    if matches!(&ex.spec.answer, AnswerSpec::Set(_)) {
        // A set in any order: compared sorted.
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        return Some(v);
    }
    if !scale_free(ex) {
        return Some(values.to_vec());
    }
    let big = values.iter().copied().fold(0.0f64, |m, x| if x.abs() > m.abs() { x } else { m });
    (big != 0.0).then(|| values.iter().map(|x| x / big).collect())
}

/// The class's value references, by exercise, sorted by their fingerprint's first value.
/// An entry is only that value and where the reference is kept (the file and its prepared
/// answer): the references themselves stay where the first pass put them.
#[derive(Debug, Default)]
pub struct Index {
    by_exercise: std::collections::HashMap<u32, Vec<Entry>>,
}

#[derive(Debug, Clone, Copy)]
struct Entry {
    key: f64,
    file: u32,
    answer: u32,
}

impl Index {
    /// Indexes the references of the files to grade: `files[i]` is file `i`'s prepared value
    /// answers, or None where the file is not graded.
    pub fn build(files: &[Option<&[Prepared]>], exercises: &[&Exercise]) -> Self {
        let mut by_exercise: std::collections::HashMap<u32, Vec<Entry>> = Default::default();
        for (file, prepared) in files.iter().enumerate() {
            let Some(prepared) = prepared else { continue };
            for (answer, p) in prepared.iter().enumerate() {
                if let Some(Value::Numbers(v)) = &p.reference
                    && let Some(fp) = fingerprint(exercises[p.exercise as usize], v)
                {
                    by_exercise.entry(p.exercise).or_default().push(Entry {
                        key: fp[0],
                        file: file as u32,
                        answer: answer as u32,
                    });
                }
            }
        }
        for list in by_exercise.values_mut() {
            list.sort_by(|a, b| a.key.total_cmp(&b.key).then(a.file.cmp(&b.file)));
        }
        Index { by_exercise }
    }

    /// The other files for whose student's variant of `ex` the values `got` are right, in
    /// file order; `reference(file, answer)` gives back an indexed reference.
    pub fn matches(
        &self,
        ex: &Exercise,
        k: u32,
        got: &[f64],
        me: usize,
        reference: &dyn Fn(u32, u32) -> Option<Vec<f64>>,
    ) -> Vec<u32> {
        let (Some(list), Some(fp)) = (self.by_exercise.get(&k), fingerprint(ex, got)) else { return Vec::new() };
        let tol = ex.tolerance;
        // |a − b| ≤ abs + r·max(|a|, |b|) bounds |a − b| by (abs + r|a|)/(1 − r).
        let r = match tol.digits {
            Some(d) => 10f64.powi(1 - i32::from(d)) * 1.01,
            None => tol.rel * 1.01,
        };
        let a = fp[0];
        let (lo, hi) = if r < 0.5 {
            let w = (tol.abs + r * a.abs()) / (1.0 - r) * (1.0 + 1e-9) + f64::MIN_POSITIVE;
            (a - w, a + w)
        } else {
            (f64::NEG_INFINITY, f64::INFINITY)
        };
        let start = list.partition_point(|e| e.key < lo);
        let mut out: Vec<u32> = Vec::new();
        for e in list[start..].iter().take_while(|e| e.key <= hi) {
            if e.file as usize == me {
                continue;
            }
            let Some(x) = reference(e.file, e.answer).and_then(|v| fingerprint(ex, &v)) else { continue };
            if x.len() == fp.len() && x.iter().zip(&fp).all(|(w, g)| close(*g, *w, tol)) {
                out.push(e.file);
            }
        }
        out.sort_unstable();
        out.dedup();
        out.truncate(MAX_LISTED);
        out
    }
}
