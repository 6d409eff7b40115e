//! Sample points for checking: variable values drawn inside the declared physical ranges,
//! with the reference computed at each.
//!
//! Deterministic: the generator is seeded from the exercise id and the parameter values, so
//! the same answer always gets the same verdict. Points where a constraint fails or the
//! reference is undefined are redrawn.

use super::exercise::{Cached, Exercise};
use super::references::Value;
use super::schema::{AnswerSpec, Scale};
use crate::physics::tensor;
use crate::rng::{SplitMix64, fnv1a64};
use std::sync::Arc;

/// Draws per point before giving up on a region where the reference is undefined.
const MAX_TRIES: usize = 200;

/// Variable values at each point, with the reference there.
#[derive(Debug, Clone, PartialEq)]
pub struct Samples {
    pub points: Vec<Vec<f64>>,
    pub references: Vec<Value>,
}

/// Free-index assignments with the reference value at each.
#[derive(Debug, Clone, PartialEq)]
pub struct IndexSamples {
    pub assignments: Vec<Vec<usize>>,
    pub references: Vec<f64>,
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

/// Sample points for a non-index exercise: one point when there are no variables.
pub fn sample(ex: &Exercise, params: &[f64]) -> Result<Samples, SampleError> {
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
            match ex.reference(params, &point, &[]) {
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

/// Every assignment of the free indices of an index exercise, with the reference values.
pub fn index_samples(ex: &Exercise, params: &[f64]) -> Result<IndexSamples, SampleError> {
    let AnswerSpec::Index { free } = ex.answer() else {
        return Err(SampleError("not an index exercise".into()));
    };
    let mut out = IndexSamples { assignments: Vec::new(), references: Vec::new() };
    let mut err = None;
    tensor::for_each_assignment(free.len(), |a| {
        match ex.reference(params, &[], a) {
            Ok(Value::Numbers(v)) if v.len() == 1 && v[0].is_finite() => {
                out.assignments.push(a.to_vec());
                out.references.push(v[0]);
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

/// Looks `params` up in the exercise's small cache, computing and storing on a miss.
fn cached<T>(
    ex: &Exercise,
    params: &[f64],
    get: fn(&Cached) -> Option<&Arc<T>>,
    wrap: fn(Arc<T>) -> Cached,
    compute: impl FnOnce() -> Result<T, SampleError>,
) -> Result<Arc<T>, SampleError> {
    let k = key(params);
    if let Ok(guard) = ex.cache.lock()
        && let Some(hit) = guard.iter().find(|(ck, _)| *ck == k).and_then(|(_, c)| get(c))
    {
        return Ok(hit.clone());
    }
    let value = Arc::new(compute()?);
    if let Ok(mut guard) = ex.cache.lock() {
        guard.insert(0, (k, wrap(value.clone())));
        guard.truncate(super::exercise::CACHE_ENTRIES);
    }
    Ok(value)
}

/// [`sample`], remembered for the exercise's last parameter values.
pub fn sample_cached(ex: &Exercise, params: &[f64]) -> Result<Arc<Samples>, SampleError> {
    fn get(c: &Cached) -> Option<&Arc<Samples>> {
        if let Cached::Samples(s) = c { Some(s) } else { None }
    }
    cached(ex, params, get, Cached::Samples, || sample(ex, params))
}

/// [`index_samples`], remembered for the exercise's last parameter values.
pub fn index_samples_cached(ex: &Exercise, params: &[f64]) -> Result<Arc<IndexSamples>, SampleError> {
    fn get(c: &Cached) -> Option<&Arc<IndexSamples>> {
        if let Cached::Index(s) = c { Some(s) } else { None }
    }
    cached(ex, params, get, Cached::Index, || index_samples(ex, params))
}
