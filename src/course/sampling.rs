//! The points an answer is compared at, with the reference computed at each: variable
//! values spread over the declared physical ranges, or every assignment of an index
//! answer's free indices.
//!
//! **Design.** A Latin hypercube on a grid: for each variable the `n` points take `n`
//! levels spaced evenly from 1 % to 99 % of its range (of its log range for log-scaled
//! variables), each jittered by at most ±5 % of the spacing, and every variable's levels
//! are shuffled independently, so the points pair the levels at random. With the minimum
//! of [`MIN_SAMPLES`] = 12 points the gap between neighbouring levels is at most
//! 0.98 · 1.1 / 11 < 9.8 % of the range and the ends are within 1.5 % of a level: every
//! interval of 10 % of a range holds a sample, and both ends are probed. Independent
//! draws (the design before) left up to a fifth of a range untested.
//!
//! A point where a constraint fails or the reference is undefined is repaired by swapping
//! one variable's level with another point's, which keeps every variable's levels. When
//! constraints couple the variables (`I1 < I2 < I3`) swaps often cannot help; such points
//! are filled from a pool of random points that satisfy the constraints, each chosen to
//! close the widest gap any variable's values still leave in the feasible span, so the
//! coverage holds within the part of each range the constraints allow.
//!
//! Then the ends themselves: each variable at the exact low and high end of its range (the
//! others at a hypercube point), and corners of the box (all of them for up to three
//! variables, else the all-low and all-high ones), where the constraints allow and the
//! reference is defined (`add_ends`).
//!
//! Deterministic: the generator is seeded from the exercise id and the parameter values, so
//! the same answer always gets the same verdict.

use super::exercise::Exercise;
use super::schema::Scale;
use crate::answer::Plan;
use crate::models::Value;
use crate::physics::tensor;
use crate::rng::{SplitMix64, fnv1a64};
use std::sync::Arc;

/// Level swaps tried per point before it is filled from the pool.
const MAX_SWAPS: usize = 50;
/// References computed per point, when adding points, before giving up on a region where
/// the reference is undefined.
const MAX_TRIES: usize = 200;
/// The widest stretch of a range a constrained exercise's points may leave empty where
/// feasible points exist (an end stretch counts double).
const TARGET_GAP: f64 = 0.07;
/// Random proposals drawn per added point (constraint checks only) …
const PROPOSALS: usize = 1024;
/// … of which at most this many feasible ones are compared.
const MAX_CANDIDATES: usize = 24;
/// The fewest points an exercise with variables is compared at: what the coverage
/// guarantee above needs.
pub const MIN_SAMPLES: usize = 12;
/// The share of a range left before the first level and after the last.
const END_INSET: f64 = 0.01;
/// How far a level may move from its grid position, as a share of the spacing.
const JITTER: f64 = 0.05;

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

/// The value at share `u` ∈ [0, 1] of a range, on its scale.
pub fn at_share(range: [f64; 2], scale: Scale, u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    // The ends exactly, whatever the rounding of the arithmetic below.
    if u == 0.0 {
        return range[0];
    }
    if u == 1.0 {
        return range[1];
    }
    match scale {
        Scale::Linear => range[0] + (range[1] - range[0]) * u,
        Scale::Log => (range[0].ln() + (range[1].ln() - range[0].ln()) * u).exp(),
    }
}

/// Where `x` lies in a range on its scale, as a share in [0, 1] (the inverse of [`at_share`]).
pub fn share_of(range: [f64; 2], scale: Scale, x: f64) -> f64 {
    match scale {
        Scale::Linear => (x - range[0]) / (range[1] - range[0]),
        Scale::Log => (x.ln() - range[0].ln()) / (range[1].ln() - range[0].ln()),
    }
}

/// `n` jittered grid levels in [0, 1], shuffled.
fn levels(rng: &mut SplitMix64, n: usize) -> Vec<f64> {
    let mut out: Vec<f64> = (0..n)
        .map(|k| {
            let jitter = JITTER * (2.0 * rng.next_f64() - 1.0);
            if n == 1 {
                0.5 + jitter
            } else {
                END_INSET + (1.0 - 2.0 * END_INSET) * (k as f64 + jitter) / (n - 1) as f64
            }
        })
        .map(|u| u.clamp(0.0, 1.0))
        .collect();
    for i in (1..n).rev() {
        out.swap(i, rng.below(i + 1));
    }
    out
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

/// The reference at a point, or why there is none.
fn reference_at(ex: &Exercise, params: &[f64], point: &[f64]) -> Result<Value, String> {
    if !ex.constraints_hold(params, point) {
        return Err(format!("these must be positive and never are: {}", ex.spec.require_positive.join(", ")));
    }
    match ex.reference(params, point) {
        Ok(v) if usable(&v) => Ok(v),
        Ok(_) => Err("the reference is undefined (NaN)".to_string()),
        Err(e) => Err(e.to_string()),
    }
}

/// The design above: one point when there are no variables.
fn sample(ex: &Exercise, params: &[f64]) -> Result<Samples, SampleError> {
    let vars = &ex.spec.variables;
    if vars.is_empty() {
        let r = reference_at(ex, params, &[]).map_err(|why| SampleError(no_point(&why)))?;
        return Ok(Samples { points: vec![Vec::new()], references: vec![r] });
    }
    let n = ex.samples;
    let mut rng = SplitMix64::new(seed(ex, params));
    let columns: Vec<Vec<f64>> = vars.iter().map(|_| levels(&mut rng, n)).collect();
    // Points as shares of the ranges; `value` maps a share point to variable values.
    let mut shares: Vec<Vec<f64>> = (0..n).map(|k| columns.iter().map(|c| c[k]).collect()).collect();
    let value = |u: &[f64]| -> Vec<f64> { vars.iter().zip(u).map(|(v, &u)| at_share(v.range, v.scale, u)).collect() };
    let mut refs: Vec<Result<Value, String>> = shares.iter().map(|u| reference_at(ex, params, &value(u))).collect();
    for k in 0..n {
        for _ in 0..MAX_SWAPS {
            if refs[k].is_ok() || n < 2 {
                break;
            }
            let (j, m) = (rng.below(vars.len()), rng.below(n));
            if m == k {
                continue;
            }
            swap_level(&mut shares, k, m, j);
            let rk = reference_at(ex, params, &value(&shares[k]));
            // A point already repaired (m < k) or fine must stay fine.
            let rm = if rk.is_ok() { reference_at(ex, params, &value(&shares[m])) } else { Err(String::new()) };
            if rk.is_ok() && (rm.is_ok() || (m > k && refs[m].is_err())) {
                refs[k] = rk;
                refs[m] = rm;
            } else {
                swap_level(&mut shares, k, m, j);
            }
        }
    }
    // What swaps could not repair (constraints that couple the variables, regions where the
    // reference is undefined) is dropped, and points are added until there are `n` and no
    // variable leaves a gap wider than TARGET_GAP that feasible points could fill (at most
    // 2n points).
    let mut kept: Vec<(Vec<f64>, Value)> =
        shares.into_iter().zip(refs).filter_map(|(u, r)| Some((u, r.ok()?))).collect();
    if kept.len() < n {
        let last_error = fill_gaps(ex, params, n, &mut rng, &mut kept);
        if kept.len() < n {
            let why = last_error.unwrap_or_else(|| {
                format!("these must be positive and never are: {}", ex.spec.require_positive.join(", "))
            });
            return Err(SampleError(no_point(&why)));
        }
    }
    add_ends(ex, params, &mut kept);
    let (shares, references): (Vec<Vec<f64>>, Vec<Value>) = kept.into_iter().unzip();
    Ok(Samples { points: shares.iter().map(|u| value(u)).collect(), references })
}

/// With at most this many variables every corner of the box is probed (2³ = 8 points).
const ALL_CORNERS_UP_TO: usize = 3;

/// Points at the exact ends of the ranges, after the hypercube's: each variable at its low
/// and its high end with the others at one of the hypercube's points (a different one for
/// each), the two corners where all are low or all high, and with few variables every
/// corner. An answer wrong only on the last few percent of a range (beyond the hypercube's
/// outermost level, within 1.5 % of an end) is caught there. At most 2d + 8 points; a point
/// where a constraint fails or the reference is undefined (an end where it divides by
/// zero) is skipped, as are repeats. The same for the same exercise and parameters, as the
/// hypercube is.
fn add_ends(ex: &Exercise, params: &[f64], kept: &mut Vec<(Vec<f64>, Value)>) {
    let vars = &ex.spec.variables;
    let d = vars.len();
    if d == 0 || kept.is_empty() {
        return;
    }
    let base: Vec<Vec<f64>> = kept.iter().map(|(u, _)| u.clone()).collect();
    let mut candidates: Vec<Vec<f64>> = Vec::new();
    for j in 0..d {
        for (end, offset) in [(0.0, 0), (1.0, base.len() / 2)] {
            let mut u = base[(j + offset) % base.len()].clone();
            u[j] = end;
            candidates.push(u);
        }
    }
    if d <= ALL_CORNERS_UP_TO {
        for mask in 0..(1usize << d) {
            candidates.push((0..d).map(|j| if mask >> j & 1 == 1 { 1.0 } else { 0.0 }).collect());
        }
    } else {
        candidates.push(vec![0.0; d]);
        candidates.push(vec![1.0; d]);
    }
    let value = |u: &[f64]| -> Vec<f64> { vars.iter().zip(u).map(|(v, &u)| at_share(v.range, v.scale, u)).collect() };
    for u in candidates {
        if kept.iter().any(|(k, _)| *k == u) {
            continue;
        }
        if let Ok(r) = reference_at(ex, params, &value(&u)) {
            kept.push((u, r));
        }
    }
}

fn no_point(why: &str) -> String {
    format!("no sample point where the reference can be computed: {why}")
}

fn swap_level(shares: &mut [Vec<f64>], k: usize, m: usize, j: usize) {
    let t = shares[k][j];
    shares[k][j] = shares[m][j];
    shares[m][j] = t;
}

/// An empty stretch `(a, b)` of variable `j`'s shares, with its weight: its width, doubled
/// at an end of the range so that the ends get probed.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Gap {
    weight: f64,
    j: usize,
    a: f64,
    b: f64,
}

/// Every variable's gaps between the points' shares, widest first.
fn gaps(points: &[(Vec<f64>, Value)], d: usize) -> Vec<Gap> {
    let mut out = Vec::new();
    for j in 0..d {
        let mut cuts: Vec<f64> = points.iter().map(|(u, _)| u[j]).collect();
        cuts.sort_by(f64::total_cmp);
        let mut edges = vec![0.0];
        edges.extend(&cuts);
        edges.push(1.0);
        let last = edges.len() - 2;
        for (i, w) in edges.windows(2).enumerate() {
            let end = cuts.is_empty() || i == 0 || i == last;
            let weight = if end && !cuts.is_empty() { 2.0 } else { 1.0 } * (w[1] - w[0]);
            out.push(Gap { weight, j, a: w[0], b: w[1] });
        }
    }
    out.sort_by(|x, y| y.weight.total_cmp(&x.weight));
    out
}

/// Adds feasible points where the gaps are widest: for the widest gap not known to be
/// infeasible, random proposals inside it (the other variables anywhere), of which the one
/// that shrinks the gaps most over all variables is kept. Returns the last reason a
/// proposal's reference could not be computed.
fn fill_gaps(
    ex: &Exercise,
    params: &[f64],
    n: usize,
    rng: &mut SplitMix64,
    kept: &mut Vec<(Vec<f64>, Value)>,
) -> Option<String> {
    let vars = &ex.spec.variables;
    let d = vars.len();
    let value = |u: &[f64]| -> Vec<f64> { vars.iter().zip(u).map(|(v, &u)| at_share(v.range, v.scale, u)).collect() };
    let mut infeasible: Vec<Gap> = Vec::new();
    let mut last_error = None;
    let mut evaluations = 0;
    while kept.len() < 2 * n && evaluations < MAX_TRIES * n {
        let all = gaps(kept, d);
        let inside_known = |g: &Gap| infeasible.iter().any(|x| x.j == g.j && x.a <= g.a && g.b <= x.b);
        let target = all.iter().find(|g| g.weight > TARGET_GAP && !inside_known(g)).copied();
        if target.is_none() && kept.len() >= n {
            break;
        }
        let mut proposals: Vec<Vec<f64>> = Vec::new();
        let (mut u, mut x) = (vec![0.0; d], vec![0.0; d]);
        for _ in 0..PROPOSALS {
            for (k, (u, x)) in u.iter_mut().zip(x.iter_mut()).enumerate() {
                *u = match target {
                    Some(g) if g.j == k => g.a + (g.b - g.a) * rng.next_f64(),
                    _ => rng.next_f64(),
                };
                *x = at_share(vars[k].range, vars[k].scale, *u);
            }
            if ex.constraints_hold(params, &x) {
                proposals.push(u.clone());
                if proposals.len() == MAX_CANDIDATES {
                    break;
                }
            }
        }
        let Some(best) = best_proposal(&all, kept, &proposals) else {
            match target {
                Some(g) => {
                    infeasible.push(g);
                    continue;
                }
                None => break,
            }
        };
        evaluations += 1;
        let u = proposals.swap_remove(best);
        match reference_at(ex, params, &value(&u)) {
            Ok(r) => kept.push((u, r)),
            Err(why) => last_error = Some(why),
        }
    }
    last_error
}

/// The proposal that most reduces how far the gaps exceed [`TARGET_GAP`], summed over the
/// variables; ties go to the one farthest from the points in all variables together.
fn best_proposal(gaps: &[Gap], kept: &[(Vec<f64>, Value)], proposals: &[Vec<f64>]) -> Option<usize> {
    let excess = |w: f64| (w - TARGET_GAP).max(0.0);
    let gain = |j: usize, x: f64| -> f64 {
        let Some(g) = gaps.iter().find(|g| g.j == j && g.a <= x && x <= g.b) else { return 0.0 };
        let scale = g.weight / (g.b - g.a).max(f64::MIN_POSITIVE);
        excess(g.weight) - excess(scale * (x - g.a).max(g.b - x))
    };
    let nearest = |j: usize, x: f64| kept.iter().map(|(u, _)| (u[j] - x).abs()).fold(1.0, f64::min);
    let score = |u: &[f64]| -> (f64, f64) {
        let d = u.len();
        ((0..d).map(|j| gain(j, u[j])).sum(), (0..d).map(|j| nearest(j, u[j])).sum())
    };
    let scored: Vec<(f64, f64)> = proposals.iter().map(|u| score(u)).collect();
    (0..proposals.len()).max_by(|&x, &y| scored[x].0.total_cmp(&scored[y].0).then(scored[x].1.total_cmp(&scored[y].1)))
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
