//! The points an answer is compared at, with the reference computed at each: variable
//! values drawn inside the declared physical ranges, or every assignment of an index
//! answer's free indices.
//!
//! Deterministic: the generator is seeded from the exercise id and the parameter values, so
//! the same answer always gets the same verdict. Points where a constraint fails or the
//! reference is undefined are redrawn.

use super::exercise::Exercise;
use super::schema::Scale;
use crate::answer::Plan;
use crate::models::Value;
use crate::physics::tensor;
use crate::rng::{SplitMix64, fnv1a64};
use std::sync::Arc;

/// Draws per point before giving up on a region where the reference is undefined.
const MAX_TRIES: usize = 200;

/// Point coordinates (variable or free-index values) with the reference at each.
#[derive(Debug, Clone, PartialEq)]
pub struct Samples {
    pub points: Vec<Vec<f64>>,
    pub references: Vec<Value>,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct SampleError(pub String);

fn seed(ex: &Exercise, params: &[f64]) -> u64 {
    let mut bytes = ex.id().as_bytes().to_vec();
    for p in params {
        bytes.extend_from_slice(&p.to_bits().to_le_bytes());
    }
    fnv1a64(&bytes)
}

fn draw(rng: &mut SplitMix64, range: [f64; 2], scale: Scale) -> f64 {
    match scale {
        Scale::Linear => rng.uniform(range[0], range[1]),
        Scale::Log => rng.uniform(range[0].ln(), range[1].ln()).exp(),
    }
}

fn usable(v: &Value) -> bool {
    match v {
        Value::Numbers(x) => x.iter().all(|x| !x.is_nan()),
        Value::Choice(_) => true,
    }
}

/// The comparison points of an exercise for these parameters.
pub fn samples(ex: &Exercise, params: &[f64]) -> Result<Samples, SampleError> {
    match ex.kind().plan() {
        Plan::Sample => sample(ex, params),
        Plan::Assignments(n) => assignments(ex, params, n),
    }
}

/// Sample points inside the variables' ranges: one point when there are no variables.
fn sample(ex: &Exercise, params: &[f64]) -> Result<Samples, SampleError> {
    let vars = &ex.spec.variables;
    let count = if vars.is_empty() { 1 } else { ex.samples };
    let mut rng = SplitMix64::new(seed(ex, params));
    let mut out = Samples { points: Vec::with_capacity(count), references: Vec::with_capacity(count) };
    let mut last_error = None;
    for _ in 0..count {
        let mut found = false;
        for _ in 0..MAX_TRIES {
            let point: Vec<f64> = vars.iter().map(|v| draw(&mut rng, v.range, v.scale)).collect();
            if !ex.constraints_hold(params, &point) {
                continue;
            }
            match ex.reference(params, &point) {
                Ok(v) if usable(&v) => {
                    out.points.push(point);
                    out.references.push(v);
                    found = true;
                    break;
                }
                Ok(_) => last_error = Some("the reference is undefined (NaN)".to_string()),
                Err(e) => last_error = Some(e.to_string()),
            }
            if vars.is_empty() {
                break;
            }
        }
        if !found {
            let why = last_error.unwrap_or_else(|| {
                format!("these must be positive and never are: {}", ex.spec.require_positive.join(", "))
            });
            return Err(SampleError(format!("no sample point where the reference can be computed: {why}")));
        }
    }
    Ok(out)
}

/// Every assignment of `n` free indices, with the reference at each.
fn assignments(ex: &Exercise, params: &[f64], n: usize) -> Result<Samples, SampleError> {
    let mut out = Samples { points: Vec::new(), references: Vec::new() };
    let mut err = None;
    tensor::for_each_assignment(n, |a| {
        let point: Vec<f64> = a.iter().map(|&x| x as f64).collect();
        match ex.reference(params, &point) {
            Ok(Value::Numbers(v)) if v.len() == 1 && v[0].is_finite() => {
                out.points.push(point);
                out.references.push(Value::Numbers(v));
            }
            Ok(_) => err = Some("the model does not return one finite number".to_string()),
            Err(e) => err = Some(e.to_string()),
        };
    });
    match err {
        Some(e) => Err(SampleError(e)),
        None => Ok(out),
    }
}

fn key(params: &[f64]) -> Vec<u64> {
    params.iter().map(|p| p.to_bits()).collect()
}

/// [`samples`], remembered for the exercise's last few parameter values.
pub fn samples_cached(ex: &Exercise, params: &[f64]) -> Result<Arc<Samples>, SampleError> {
    let k = key(params);
    if let Ok(guard) = ex.cache.lock()
        && let Some((_, hit)) = guard.iter().find(|(ck, _)| *ck == k)
    {
        return Ok(hit.clone());
    }
    let value = Arc::new(samples(ex, params)?);
    if let Ok(mut guard) = ex.cache.lock() {
        guard.insert(0, (k, value.clone()));
        guard.truncate(super::exercise::CACHE_ENTRIES);
    }
    Ok(value)
}
