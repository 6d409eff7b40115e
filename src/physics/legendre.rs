//! Legendre-Fenchel transforms `Lf(p) = sup_v (p·v − f(v))`, computed numerically.
//!
//! Three routines, for three uses:
//! - [`conjugate_1d`]: the supremum at one slope `p` for a convex `f` of one variable, found by
//!   bracketing the stationary point `f′(v) = p` and refining it (derivatives by dual numbers).
//!   Works for non-smooth `f` (the bracket closes on the kink) and reports `+∞` when the
//!   supremum is unbounded. Accuracy: the stationary point to about 1e-15 relative, so the value
//!   to a few ulps times the size of the terms `p·v` and `f(v)`.
//! - [`conjugate_nd`]: the same in n variables for a smooth, strictly convex `f`, by Newton's
//!   method on `∇f(v) = p` with exact Hessians (dual numbers) and a backtracking line search.
//! - [`discrete_conjugate`]: the linear-time discrete transform of sampled values (Lucet 1997):
//!   lower convex hull, then a merge of increasing slopes. For convex `f` sampled with spacing
//!   `h` its error is at most about `h² max f″ / 8` for slopes inside the sampled range; outside
//!   it the true transform is unknown, which [`DiscreteConjugate`] says.

use super::CoreError;
use nalgebra::{SMatrix, SVector};
use num_dual::{Dual2Vec, Dual64, DualNum};

/// The domain of a function of one variable: an open or closed interval, possibly infinite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    pub lo: f64,
    pub hi: f64,
}

impl Interval {
    pub const REAL_LINE: Interval = Interval { lo: f64::NEG_INFINITY, hi: f64::INFINITY };
}

/// How far the bracket search walks before it calls the supremum unbounded.
const REACH: f64 = 1e12;

/// `sup_v (p v − f(v))` for a convex `f` on `domain`, starting the search at `start`.
///
/// `f` is called on dual numbers so that `f′` comes exactly with `f`. Returns `+∞` when
/// `p v − f(v)` keeps growing to the edge of the search, as for `f = |v|` and `|p| > 1`.
pub fn conjugate_1d(f: impl Fn(Dual64) -> Dual64, p: f64, domain: Interval, start: f64) -> Result<f64, CoreError> {
    if !p.is_finite() {
        return Err(CoreError::Domain(format!("slope p = {p} is not finite")));
    }
    let eval = |v: f64| {
        let y = f(Dual64::from_re(v).derivative());
        (p * v - y.re, p - y.eps) // g(v) and g′(v)
    };
    let (g0, s0) = eval(start);
    if !g0.is_finite() || !s0.is_finite() {
        return Err(CoreError::Domain(format!("f is not finite at the start point v = {start}")));
    }
    if s0 == 0.0 {
        return Ok(g0);
    }
    // Walk in the direction of increase until the slope of g changes sign.
    let dir = s0.signum();
    let edge = if dir > 0.0 { domain.hi } else { domain.lo };
    let (mut a, mut ga, mut sa) = (start, g0, s0);
    let mut step = 1.0_f64.max(start.abs() * 1e-3);
    let bracket = loop {
        let b = if edge.is_finite() {
            // Approach a finite edge geometrically, never touching it.
            let b = a + (edge - a) * 0.5;
            if b == a || (b - edge).abs() < 1e-15 * (1.0 + edge.abs()) {
                break None;
            }
            b
        } else {
            a + dir * step
        };
        let (gb, sb) = eval(b);
        if !gb.is_finite() || !sb.is_finite() {
            break None;
        }
        if sb == 0.0 {
            // The stationary point itself (regula falsi would stall on a zero end).
            return Ok(gb);
        }
        if sb * dir < 0.0 {
            break Some((a, sa, b, sb));
        }
        (a, ga, sa) = (b, gb, sb);
        step *= 2.0;
        if (a - start).abs() > REACH {
            break None;
        }
    };
    let Some((mut lo, mut slo, mut hi, mut shi)) = bracket else {
        // No stationary point: g increases all the way to the edge of the search. It is
        // unbounded when it still grows at that scale, otherwise it approaches a limit.
        let (g_half, _) = eval(start + (a - start) * 0.5);
        return Ok(if ga - g_half > 1e-9 * (1.0 + ga.abs()) { f64::INFINITY } else { ga });
    };
    // Illinois regula falsi on g′, with bisection when it stalls; the bracket always shrinks.
    let mut side = 0i8;
    for _ in 0..200 {
        if (hi - lo).abs() <= 2.0 * f64::EPSILON * lo.abs().max(hi.abs()).max(1e-300) {
            break;
        }
        let mut m = if slo.is_finite() && shi.is_finite() && slo != shi {
            lo - slo * (hi - lo) / (shi - slo)
        } else {
            0.5 * (lo + hi)
        };
        if !(m.min(lo.min(hi)) == lo.min(hi) && m.max(lo.max(hi)) == lo.max(hi)) || m == lo || m == hi {
            m = 0.5 * (lo + hi);
        }
        let (_, sm) = eval(m);
        if sm == 0.0 {
            (lo, hi) = (m, m);
            break;
        }
        if sm.signum() == slo.signum() {
            (lo, slo) = (m, sm);
            if side == -1 {
                shi *= 0.5;
            }
            side = -1;
        } else {
            (hi, shi) = (m, sm);
            if side == 1 {
                slo *= 0.5;
            }
            side = 1;
        }
    }
    // The supremum is the larger of g at the two ends of the final bracket (they agree to
    // rounding for smooth f, and straddle the kink for non-smooth f).
    Ok(eval(lo).0.max(eval(hi).0))
}

/// `sup_v (p·v − f(v))` for a smooth, strictly convex `f` of `N` variables, by Newton's method.
pub fn conjugate_nd<const N: usize>(
    f: impl Fn(SVector<Dual2Vec<f64, nalgebra::Const<N>>, N>) -> Dual2Vec<f64, nalgebra::Const<N>>,
    p: SVector<f64, N>,
) -> Result<f64, CoreError> {
    let value = |v: &SVector<f64, N>| {
        let (fv, _, _) = num_dual::hessian(&f, v);
        p.dot(v) - fv
    };
    let mut v = SVector::<f64, N>::zeros();
    let mut g = value(&v);
    for _ in 0..100 {
        let (_, grad_f, hess_f): (f64, SVector<f64, N>, SMatrix<f64, N, N>) = num_dual::hessian(&f, &v);
        let grad_g = p - grad_f;
        // ∇f = H v rounds to about ε‖H‖‖v‖ when its terms cancel (large v, small p).
        let scale = 1.0 + p.norm() + grad_f.norm() + hess_f.norm() * v.norm();
        if grad_g.norm() <= 1e-14 * scale {
            return Ok(g);
        }
        let chol = hess_f
            .cholesky()
            .ok_or_else(|| CoreError::Domain(format!("f is not strictly convex at v = {:?}", v.as_slice())))?;
        let dv = chol.solve(&grad_g);
        // A step below rounding of v: converged. (The gradient test alone fails when the
        // Hessian is ill-conditioned, where the gradient's rounding floor is cond(H)·ε.)
        if dv.norm() <= 1e-13 * (1.0 + v.norm()) {
            return Ok(g.max(value(&(v + dv))));
        }
        // Backtracking keeps every step an ascent of g = p·v − f.
        let mut t = 1.0;
        loop {
            let trial = v + dv * t;
            let gt = value(&trial);
            if gt.is_finite() && gt >= g - 1e-15 * g.abs().max(1.0) {
                v = trial;
                g = gt;
                break;
            }
            t *= 0.5;
            if t < 1e-12 {
                return Ok(g);
            }
        }
    }
    Err(CoreError::NoConvergence("Newton iteration for the Legendre transform".into()))
}

/// The discrete conjugate of samples `(v_i, f_i)` (v strictly increasing), evaluated at slopes.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteConjugate {
    /// `max_i (p v_i − f_i)` at each requested slope, in the order given.
    pub values: Vec<f64>,
    /// Slopes between the first and last hull edge: only there is the value a faithful
    /// approximation of the continuous transform.
    pub trusted_slopes: (f64, f64),
}

/// Lower convex hull of sample points (indices into the input), by Andrew's monotone chain.
fn lower_hull(vs: &[f64], fs: &[f64]) -> Vec<usize> {
    let mut hull: Vec<usize> = Vec::with_capacity(vs.len());
    for i in 0..vs.len() {
        while hull.len() >= 2 {
            let (a, b) = (hull[hull.len() - 2], hull[hull.len() - 1]);
            // Drop b when it lies on or above the chord from a to i.
            let cross = (vs[b] - vs[a]) * (fs[i] - fs[a]) - (fs[b] - fs[a]) * (vs[i] - vs[a]);
            if cross <= 0.0 {
                hull.pop();
            } else {
                break;
            }
        }
        hull.push(i);
    }
    hull
}

fn check_samples(vs: &[f64], fs: &[f64]) -> Result<(), CoreError> {
    if vs.len() != fs.len() || vs.len() < 2 {
        return Err(CoreError::Domain("need at least two samples, as many v as f".into()));
    }
    if vs.windows(2).any(|w| w[1] <= w[0] || w[1].is_nan() || w[0].is_nan()) || fs.iter().any(|f| !f.is_finite()) {
        return Err(CoreError::Domain("samples need strictly increasing v and finite f".into()));
    }
    Ok(())
}

/// Linear-time discrete Legendre transform: O(n + m) for n samples and m sorted slopes
/// (slopes in any order cost a sort).
pub fn discrete_conjugate(vs: &[f64], fs: &[f64], ps: &[f64]) -> Result<DiscreteConjugate, CoreError> {
    check_samples(vs, fs)?;
    let hull = lower_hull(vs, fs);
    let slope = |k: usize| (fs[hull[k + 1]] - fs[hull[k]]) / (vs[hull[k + 1]] - vs[hull[k]]);
    let mut order: Vec<usize> = (0..ps.len()).collect();
    order.sort_by(|&a, &b| ps[a].total_cmp(&ps[b]));
    let mut values = vec![0.0; ps.len()];
    let mut k = 0; // current hull vertex: optimal while slope(k-1) <= p <= slope(k)
    for &i in &order {
        while k + 1 < hull.len() && slope(k) < ps[i] {
            k += 1;
        }
        let j = hull[k];
        values[i] = ps[i] * vs[j] - fs[j];
    }
    let trusted = (slope(0), slope(hull.len() - 2));
    Ok(DiscreteConjugate { values, trusted_slopes: trusted })
}

/// The convex envelope of samples, evaluated at the sample points (the double transform).
pub fn convex_envelope(vs: &[f64], fs: &[f64]) -> Result<Vec<f64>, CoreError> {
    check_samples(vs, fs)?;
    let hull = lower_hull(vs, fs);
    let mut out = Vec::with_capacity(vs.len());
    let mut k = 0;
    for &v in vs {
        while k + 2 < hull.len() && vs[hull[k + 1]] < v {
            k += 1;
        }
        let (a, b) = (hull[k], hull[(k + 1).min(hull.len() - 1)]);
        if a == b || vs[b] == vs[a] {
            out.push(fs[a]);
        } else {
            let t = (v - vs[a]) / (vs[b] - vs[a]);
            out.push(fs[a] + t * (fs[b] - fs[a]));
        }
    }
    Ok(out)
}

/// Grid points [`biconjugate_1d`] samples f on before it refines the touching points.
const BICONJUGATE_GRID: usize = 4001;

/// `L(Lf)(x)`, the double transform of `f` on `[lo, hi]` at `x`: the convex envelope of f
/// there (Theorem 9.4), which is f itself where f is convex and a bitangent line across
/// each dent.
///
/// The lower hull of f sampled on a grid locates the hull edges near x. An edge that spans
/// more than one grid cell is a bitangent; its touching points are refined, each by a
/// golden-section minimization of `f(v) − s v` within one cell of the grid vertex, with s
/// the slope between them, a few rounds in turn. A touching point off by δ moves the line's
/// value only by O(f″ δ²), because the line is tangent there, so the refined value is good
/// to rounding even though the grid is coarse. If x lies under a refined bitangent (the edge
/// over x or a neighbour, whose ends may have moved across x), the line's value is
/// returned; otherwise f is convex there and f(x) is. `f` must be finite on the interval; the envelope of
/// the interval's restriction is what is computed (the ends count as hull points).
pub fn biconjugate_1d(f: impl Fn(f64) -> f64, x: f64, lo: f64, hi: f64) -> Result<f64, CoreError> {
    if !(lo.is_finite() && hi.is_finite() && lo < hi && (lo..=hi).contains(&x)) {
        return Err(CoreError::Domain(format!("x = {x} must lie in the finite interval [{lo}, {hi}]")));
    }
    let n = BICONJUGATE_GRID;
    let h = (hi - lo) / (n - 1) as f64;
    let vs: Vec<f64> = (0..n).map(|i| if i + 1 == n { hi } else { lo + h * i as f64 }).collect();
    let fs: Vec<f64> = vs.iter().map(|&v| f(v)).collect();
    check_samples(&vs, &fs)?;
    let hull = lower_hull(&vs, &fs);
    let k = hull.windows(2).position(|w| vs[w[1]] >= x).unwrap_or(hull.len() - 2);
    // A touching point at an end of the interval stays there; an inner one moves within a cell.
    let refine = |v0: usize, s: f64| -> f64 {
        if v0 == 0 || v0 == n - 1 {
            return vs[v0];
        }
        golden_min(|v| f(v) - s * v, vs[v0] - h, vs[v0] + h)
    };
    // The bitangents near x: the hull edge over it and its neighbours that span more than one
    // cell, since refining moves their touching points by up to a cell, possibly across x.
    for e in [k.checked_sub(1), Some(k), Some(k + 1)].into_iter().flatten().filter(|&e| e + 1 < hull.len()) {
        let (ia, ib) = (hull[e], hull[e + 1]);
        if ib == ia + 1 {
            continue;
        }
        let (mut a, mut b) = (vs[ia], vs[ib]);
        for _ in 0..4 {
            let s = (f(b) - f(a)) / (b - a);
            a = refine(ia, s);
            b = refine(ib, s);
        }
        if (a..=b).contains(&x) {
            let (fa, fb) = (f(a), f(b));
            let value = fa + (x - a) * (fb - fa) / (b - a);
            return if value.is_finite() {
                Ok(value)
            } else {
                Err(CoreError::Domain(format!("the envelope at {x} is not finite")))
            };
        }
    }
    // Under no bitangent: f is its own envelope here.
    let fx = f(x);
    if fx.is_finite() { Ok(fx) } else { Err(CoreError::Domain(format!("f({x}) is not finite"))) }
}

/// The minimizer of a unimodal `g` on `[a, b]` by golden sections, to rounding.
fn golden_min(g: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - r * (b - a), a + r * (b - a));
    let (mut gc, mut gd) = (g(c), g(d));
    for _ in 0..200 {
        if (b - a).abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs()).max(1e-300) {
            break;
        }
        if gc < gd {
            (b, d, gd) = (d, c, gc);
            c = b - r * (b - a);
            gc = g(c);
        } else {
            (a, c, gc) = (c, d, gd);
            d = a + r * (b - a);
            gd = g(d);
        }
    }
    0.5 * (a + b)
}

/// The Legendre transform of `½ vᵀ M v` at `p` for a symmetric positive-definite 2×2 `M`.
pub fn quadratic_form_2d(m: [[f64; 2]; 2], p: [f64; 2]) -> Result<f64, CoreError> {
    let mm = SMatrix::<f64, 2, 2>::new(m[0][0], m[0][1], m[1][0], m[1][1]);
    if (m[0][1] - m[1][0]).abs() > 1e-12 * mm.norm() || mm.cholesky().is_none() {
        return Err(CoreError::Domain("M must be symmetric and positive definite".into()));
    }
    conjugate_nd(
        |v| {
            let mv0 = v[0] * m[0][0] + v[1] * m[0][1];
            let mv1 = v[0] * m[1][0] + v[1] * m[1][1];
            (v[0] * mv0 + v[1] * mv1) * 0.5
        },
        SVector::<f64, 2>::new(p[0], p[1]),
    )
}

/// `|x|` on dual numbers, with derivative `sign(x)` (0 at the kink).
pub fn abs<D: DualNum<Primitive = f64> + Copy>(x: D) -> D {
    if x < 0.0 { -x } else { x }
}

/// The Legendre transform of `|v|^β / β` at `p`, for β > 1.
pub fn power_over_exponent(beta: f64, p: f64) -> Result<f64, CoreError> {
    if !(beta > 1.0 && beta.is_finite()) {
        return Err(CoreError::Domain(format!("β = {beta} must be finite and greater than 1")));
    }
    // At v = 0 the dual power would form 0·∞; the value and slope there are both 0 for β > 1.
    let f = |v: Dual64| if v.re == 0.0 { Dual64::from_re(0.0) } else { abs(v).powf(beta) / beta };
    conjugate_1d(f, p, Interval::REAL_LINE, 0.0)
}

/// The Legendre transform of `|v|` at `p`: 0 for |p| ≤ 1 and +∞ beyond.
pub fn absolute_value(p: f64) -> Result<f64, CoreError> {
    conjugate_1d(abs, p, Interval::REAL_LINE, 0.0)
}

/// The Legendre transform of `e^v` at `p` (`p ln p − p` for p > 0, 0 at p = 0, +∞ below).
pub fn exponential(p: f64) -> Result<f64, CoreError> {
    conjugate_1d(|v| v.exp(), p, Interval::REAL_LINE, 0.0)
}

#[cfg(test)]
mod tests {

    #[test]
    fn the_double_transform_of_a_double_well_is_its_convex_envelope() {
        // f = v⁴ − a v²: minima −a²/4 at ±√(a/2); the envelope is flat between them and f outside.
        let mut rng = crate::rng::SplitMix64::new(94);
        for _ in 0..100 {
            let a = rng.uniform(0.3, 4.0);
            let f = |v: f64| v.powi(4) - a * v * v;
            let edge = (a / 2.0).sqrt();
            let inside = rng.uniform(-edge, edge);
            let got = biconjugate_1d(f, inside, -3.0, 3.0).unwrap();
            assert!((got + a * a / 4.0).abs() < 1e-13 * (a * a).max(1.0), "a = {a}, x = {inside}: {got}");
            // Right at the touching points, within a grid cell (1.5e-3) on either side.
            for near in [edge - 1e-4, edge + 1e-4, -edge + 3e-4, -edge - 7e-4] {
                let want = if near.abs() < edge { -a * a / 4.0 } else { f(near) };
                let got = biconjugate_1d(f, near, -3.0, 3.0).unwrap();
                assert!((got - want).abs() < 1e-13 * (a * a).max(1.0), "a = {a}, x = {near}: {got} vs {want}");
            }
            let outside = edge + rng.uniform(0.01, 1.0);
            let got = biconjugate_1d(f, outside, -3.0, 3.0).unwrap();
            assert!((got - f(outside)).abs() < 1e-13 * f(outside).abs().max(1.0), "{got} vs {}", f(outside));
        }
        // Convex f: L²f = f (Theorem 9.4's other half).
        let g = |v: f64| v.cosh() + 0.3 * v;
        for x in [-1.5, 0.0, 0.7] {
            assert!((biconjugate_1d(g, x, -2.0, 2.0).unwrap() - g(x)).abs() < 1e-15 * g(x).abs());
        }
        // An asymmetric dent: f = (v² − 1)² + 0.3 v has its bitangent's slope from the tilt:
        // f − 0.3 v = (v² − 1)² touches 0 at ±1, so the envelope at 0 is the line's value 0.
        let t = |v: f64| (v * v - 1.0).powi(2) + 0.3 * v;
        assert!(biconjugate_1d(t, 0.0, -3.0, 3.0).unwrap().abs() < 1e-14);
        assert!(biconjugate_1d(t, 5.0, -3.0, 3.0).is_err());
        assert!(biconjugate_1d(|v| 1.0 / v, 0.5, -1.0, 1.0).is_err());
    }

    use super::*;
    use crate::rng::SplitMix64;

    /// Relative-plus-absolute closeness used throughout: the methods are exact up to rounding,
    /// so the tolerance is a small multiple of ε times the size of the terms.
    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
    }

    #[test]
    fn quadratic_matches_the_inverse_form_over_random_matrices() {
        let mut r = SplitMix64::from_text("legendre-quadratic");
        for _ in 0..500 {
            let (a, d) = (r.uniform(0.2, 5.0), r.uniform(0.2, 5.0));
            // Up to det/(a d) = 1e-6: the nearly singular forms an exercise's ranges allow.
            let b = r.uniform(-0.999_999_5, 0.999_999_5) * (a * d).sqrt();
            let p = [r.uniform(-5.0, 5.0), r.uniform(-5.0, 5.0)];
            let det = a * d - b * b;
            let closed = (d * p[0] * p[0] - 2.0 * b * p[0] * p[1] + a * p[1] * p[1]) / (2.0 * det);
            let got = quadratic_form_2d([[a, b], [b, d]], p).unwrap();
            // Rounding grows with the condition number (a d)/det of M.
            let cond = a * d / det;
            assert!(close(got, closed, 1e-13 * cond.max(10.0)), "{got} vs {closed} (cond {cond:.1e})");
        }
        assert!(quadratic_form_2d([[1.0, 2.0], [2.0, 1.0]], [1.0, 0.0]).is_err());
        assert!(quadratic_form_2d([[1.0, 0.5], [0.0, 1.0]], [1.0, 0.0]).is_err());
    }

    #[test]
    fn power_matches_the_dual_exponent_over_random_parameters() {
        let mut r = SplitMix64::from_text("legendre-power");
        for _ in 0..500 {
            let beta = r.uniform(1.2, 6.0);
            let alpha = beta / (beta - 1.0);
            let p = r.uniform(-5.0, 5.0);
            let closed = p.abs().powf(alpha) / alpha;
            let got = power_over_exponent(beta, p).unwrap();
            assert!(close(got, closed, 1e-12), "β={beta} p={p}: {got} vs {closed}");
        }
        assert_eq!(power_over_exponent(3.0, 0.0).unwrap(), 0.0);
        // A slope whose stationary point the bracket search lands on exactly (v = 1 for
        // β = 3, p = 1): found at once, not by fifty bisections against a zero end.
        let calls = std::cell::Cell::new(0);
        let f = |v: Dual64| {
            calls.set(calls.get() + 1);
            abs(v).powf(3.0) / 3.0
        };
        assert!(close(conjugate_1d(f, 1.0, Interval::REAL_LINE, 0.0).unwrap(), 2.0 / 3.0, 1e-15));
        assert!(calls.get() <= 4, "{} evaluations", calls.get());
        assert!(power_over_exponent(1.0, 0.5).is_err());
    }

    #[test]
    fn absolute_value_is_an_indicator() {
        for p in [-1.0, -0.999, -0.3, 0.0, 0.5, 1.0] {
            assert_eq!(absolute_value(p).unwrap(), 0.0, "p = {p}");
        }
        for p in [-3.0, -1.001, 1.0001, 1.5, 40.0] {
            assert_eq!(absolute_value(p).unwrap(), f64::INFINITY, "p = {p}");
        }
    }

    #[test]
    fn exponential_and_relativistic_and_shift_rules() {
        let mut r = SplitMix64::from_text("legendre-misc");
        for _ in 0..200 {
            let p = r.uniform(0.05, 20.0);
            let got = conjugate_1d(|v| v.exp(), p, Interval::REAL_LINE, 0.0).unwrap();
            assert!(close(got, p * p.ln() - p, 1e-12));
            // Relativistic free particle: −mc²√(1 − v²/c²) → √(p²c² + m²c⁴), v in (−c, c).
            let (m, c) = (r.uniform(0.5, 3.0), r.uniform(0.5, 3.0));
            let q = r.uniform(-10.0, 10.0);
            let dom = Interval { lo: -c, hi: c };
            let got = conjugate_1d(|v| -(-(v * v) / (c * c) + 1.0).sqrt() * (m * c * c), q, dom, 0.0).unwrap();
            assert!(close(got, (q * q * c * c + m * m * c.powi(4)).sqrt(), 1e-11));
            // Shift: f(v − w) → p w + Lf(p).
            let w = r.uniform(-2.0, 2.0);
            let shifted = conjugate_1d(|v| (v - w).powi(2) * 0.5, q, Interval::REAL_LINE, 0.0).unwrap();
            assert!(close(shifted, q * w + q * q / 2.0, 1e-12));
        }
        // e^v at p = 0: the supremum 0 is approached as v → −∞; p < 0: unbounded.
        let at0 = conjugate_1d(|v| v.exp(), 0.0, Interval::REAL_LINE, 0.0).unwrap();
        assert!(at0.abs() < 1e-12);
        assert_eq!(conjugate_1d(|v| v.exp(), -1.0, Interval::REAL_LINE, 0.0).unwrap(), f64::INFINITY);
    }

    #[test]
    fn discrete_transform_agrees_with_brute_force_and_the_error_bound() {
        let n = 801;
        let h = 8.0 / (n - 1) as f64;
        let vs: Vec<f64> = (0..n).map(|i| -4.0 + h * i as f64).collect();
        let fs: Vec<f64> = vs.iter().map(|v| v * v * v * v / 4.0 + v * v).collect();
        let ps: Vec<f64> = (0..300).map(|i| -20.0 + 40.0 * i as f64 / 299.0).collect();
        let d = discrete_conjugate(&vs, &fs, &ps).unwrap();
        for (i, &p) in ps.iter().enumerate() {
            let brute = vs.iter().zip(&fs).map(|(v, f)| p * v - f).fold(f64::NEG_INFINITY, f64::max);
            assert!((d.values[i] - brute).abs() < 1e-12 * (1.0 + brute.abs()));
            let exact = conjugate_1d(|v| v.powi(4) / 4.0 + v * v, p, Interval::REAL_LINE, 0.0).unwrap();
            // f″ = 3v² + 2 ≤ 50 on [−4, 4]: the bound h² f″/8.
            assert!(exact - d.values[i] <= h * h * 50.0 / 8.0 + 1e-12, "p={p}");
            assert!(d.values[i] <= exact + 1e-12);
        }
        assert!(d.trusted_slopes.0 < -20.0 && d.trusted_slopes.1 > 20.0);
    }

    #[test]
    fn double_transform_is_the_convex_envelope() {
        let n = 401;
        let vs: Vec<f64> = (0..n).map(|i| -2.0 + 4.0 * i as f64 / (n - 1) as f64).collect();
        // A double well: its envelope is flat (0) between the minima at ±1.
        let fs: Vec<f64> = vs.iter().map(|v| (v * v - 1.0).powi(2)).collect();
        let env = convex_envelope(&vs, &fs).unwrap();
        for (i, &v) in vs.iter().enumerate() {
            let expect = if v.abs() <= 1.0 { 0.0 } else { fs[i] };
            assert!((env[i] - expect).abs() < 1e-9, "v={v}: {} vs {expect}", env[i]);
        }
        // For convex f the envelope is f itself.
        let conv: Vec<f64> = vs.iter().map(num_dual::DualNum::exp).collect();
        assert_eq!(convex_envelope(&vs, &conv).unwrap(), conv);
        assert!(discrete_conjugate(&[1.0, 1.0], &[0.0, 0.0], &[0.0]).is_err());
    }
}
