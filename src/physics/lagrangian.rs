//! Lagrangian mechanics from a Lagrangian alone: the Euler-Lagrange equations, momenta,
//! energy, equilibria and small oscillations, the Hamiltonian by a numeric Legendre
//! transform, and period and action of one degree of freedom, all by exact derivatives.
//!
//! A system is anything implementing [`Lagrangian`]: `L(q, q̇, t)` evaluated on any scalar
//! of num-dual's. Every derivative comes from hyper-dual numbers (`HyperDual64`, Copy), one
//! second partial per pass: `M_ij = ∂²L/∂q̇_i∂q̇_j` takes one pass per pair, and the
//! velocity-dependent force `(∂²L/∂q̇∂q) q̇ + ∂²L/∂q̇∂t` one pass per coordinate, as the
//! mixed derivative of `∂L/∂q̇_i` along the direction `(q̇, 0, 1)` of `(q, q̇, t)`. So
//! n coordinates cost n(n+1)/2 + 2n passes, with no Hessian of size (2n+1)² ever formed.
//!
//! Conventions: holonomic constraints `g_k(q, t) = 0` enter as `L + λ_k g_k`, so the
//! multipliers reported are the λ_k of that sum; Rayleigh dissipation `F(q, q̇)` adds the
//! generalized force `−∂F/∂q̇`.

use super::CoreError;
use nalgebra::{DMatrix, DVector};
use num_dual::{Dual64, DualNum, HyperDual64, HyperHyperDual64};
use smallvec::SmallVec;

/// The scalars a Lagrangian is evaluated on: `f64`, `Dual64`, `HyperDual64` and nestings.
pub trait Scalar: DualNum<Primitive = f64> + Copy {}
impl<T: DualNum<Primitive = f64> + Copy> Scalar for T {}

/// A mechanical system given by its Lagrangian.
pub trait Lagrangian {
    /// The number of coordinates.
    fn dof(&self) -> usize;
    /// `L(q, q̇, t)`.
    fn value<S: Scalar>(&self, q: &[S], qd: &[S], t: S) -> S;
    /// Rayleigh's dissipation function `F(q, q̇, t)`, if the system has one.
    fn dissipation<S: Scalar>(&self, _q: &[S], _qd: &[S], _t: S) -> Option<S> {
        None
    }
    /// How many holonomic constraints `g_k(q, t) = 0` the system has.
    fn constraint_count(&self) -> usize {
        0
    }
    /// Constraint `k` at `(q, t)`.
    fn constraint<S: Scalar>(&self, _k: usize, _q: &[S], _t: S) -> S {
        S::from(0.0)
    }
    /// Whether `L` may depend on `t` explicitly. `false` is a promise that it does not (the
    /// time appears nowhere in it), which spares the numeric check of the linearization's
    /// time dependence; the default makes no promise.
    fn may_depend_on_time(&self) -> bool {
        true
    }
}

/// A point of the system's state space.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub t: f64,
}

/// A direction in `(q, q̇, t)` along which a dual part is seeded.
#[derive(Clone, Copy)]
enum Dir<'a> {
    Q(usize),
    Qd(usize),
    /// `(q, q̇, t) + ε (v, 0, 1)`: the total time derivative along a trajectory with q̇ = v.
    Flow(&'a [f64]),
    None,
}

/// Seeded coordinates, inline for up to 12 degrees of freedom (one pass allocates nothing).
type Seeded = SmallVec<[HyperDual64; 12]>;

fn seed_h(s: &State, d1: Dir, d2: Dir) -> (Seeded, Seeded, HyperDual64) {
    let n = s.q.len();
    let mut q: Seeded = s.q.iter().map(|&x| HyperDual64::from_re(x)).collect();
    let mut qd: Seeded = s.qd.iter().map(|&x| HyperDual64::from_re(x)).collect();
    let mut t = HyperDual64::from_re(s.t);
    for (which, d) in [(1, d1), (2, d2)] {
        let set = |x: &mut HyperDual64, v: f64| {
            if which == 1 { x.eps1 += v } else { x.eps2 += v }
        };
        match d {
            Dir::Q(i) if i < n => set(&mut q[i], 1.0),
            Dir::Qd(i) if i < n => set(&mut qd[i], 1.0),
            Dir::Flow(v) => {
                for (x, &vi) in q.iter_mut().zip(v) {
                    set(x, vi);
                }
                set(&mut t, 1.0);
            }
            _ => {}
        }
    }
    (q, qd, t)
}

/// `∂²f/∂d1∂d2` with `∂f/∂d1` and `∂f/∂d2`, of `f` = the Lagrangian at `s`.
fn second(l: &impl Lagrangian, s: &State, d1: Dir, d2: Dir) -> HyperDual64 {
    let (q, qd, t) = seed_h(s, d1, d2);
    l.value(&q, &qd, t)
}

fn first(l: &impl Lagrangian, s: &State, d: Dir) -> f64 {
    second(l, s, d, Dir::None).eps1
}

fn check_state(l: &impl Lagrangian, s: &State) -> Result<(), CoreError> {
    let n = l.dof();
    if s.q.len() != n || s.qd.len() != n {
        return Err(CoreError::Domain(format!("a state needs {n} coordinates and {n} velocities")));
    }
    if s.q.iter().chain(&s.qd).chain(std::iter::once(&s.t)).any(|x| !x.is_finite()) {
        return Err(CoreError::Domain("the state is not finite".into()));
    }
    Ok(())
}

/// The mass matrix `M = ∂²L/∂q̇²` at `s`.
pub fn mass_matrix(l: &impl Lagrangian, s: &State) -> DMatrix<f64> {
    let n = l.dof();
    let mut m = DMatrix::zeros(n, n);
    for i in 0..n {
        for j in i..n {
            let v = second(l, s, Dir::Qd(i), Dir::Qd(j)).eps1eps2;
            m[(i, j)] = v;
            m[(j, i)] = v;
        }
    }
    m
}

/// The condition number of a symmetric matrix after symmetric scaling `D^{-1/2} M D^{-1/2}`,
/// `D = diag(‖row_i‖)` (ratio of largest to smallest |eigenvalue|). The scaling makes it
/// blind to the units of the coordinates: polar coordinates far out (`M = diag(m, m r²)`)
/// are well-conditioned at any r, while a mass matrix that is singular in every scaling
/// (two coordinates moving together) stays infinite. Row norms rather than the diagonal
/// (Jacobi scaling): an indefinite M such as that of `L = ẋẏ − xy`, `[[0, 1], [1, 0]]`,
/// has a zero diagonal and is still perfectly regular; only a zero row is singular.
pub fn condition_number(m: &DMatrix<f64>) -> f64 {
    if m.iter().any(|x| !x.is_finite()) {
        return f64::INFINITY;
    }
    let d: Vec<f64> = m.row_iter().map(|r| r.norm().sqrt()).collect();
    if d.contains(&0.0) {
        return f64::INFINITY;
    }
    let scaled = DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)] / (d[i] * d[j]));
    let Some(e) = nalgebra::linalg::SymmetricEigen::try_new(scaled, f64::EPSILON, 1000) else {
        return f64::INFINITY;
    };
    let (lo, hi) = e.eigenvalues.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), x| (lo.min(x.abs()), hi.max(x.abs())));
    if lo == 0.0 { f64::INFINITY } else { hi / lo }
}

/// Mass matrices with a larger condition number are refused as singular.
pub const MAX_CONDITION: f64 = 1e12;

/// The generalized force side of `M q̈ = f`: `∂L/∂q − (∂²L/∂q̇∂q) q̇ − ∂²L/∂q̇∂t − ∂F/∂q̇`.
pub fn force(l: &impl Lagrangian, s: &State) -> DVector<f64> {
    let n = l.dof();
    DVector::from_iterator(
        n,
        (0..n).map(|i| {
            let grad = first(l, s, Dir::Q(i));
            let flow = second(l, s, Dir::Qd(i), Dir::Flow(&s.qd)).eps1eps2;
            grad - flow - dissipative_force(l, s, i)
        }),
    )
}

fn dissipative_force(l: &impl Lagrangian, s: &State, i: usize) -> f64 {
    let q: Vec<Dual64> = s.q.iter().map(|&x| Dual64::from_re(x)).collect();
    let qd: Vec<Dual64> =
        s.qd.iter().enumerate().map(|(j, &x)| Dual64::new(x, if i == j { 1.0 } else { 0.0 })).collect();
    l.dissipation(&q, &qd, Dual64::from_re(s.t)).map_or(0.0, |f| f.eps)
}

/// `∂g_c/∂q_i` at `s`.
fn constraint_gradient(l: &impl Lagrangian, s: &State, c: usize, i: usize) -> f64 {
    let q: Vec<Dual64> = s.q.iter().enumerate().map(|(j, &x)| Dual64::new(x, if i == j { 1.0 } else { 0.0 })).collect();
    l.constraint(c, &q, Dual64::from_re(s.t)).eps
}

/// Accelerations, with the constraint multipliers when the system has constraints.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    pub qdd: Vec<f64>,
    pub multipliers: Vec<f64>,
}

/// `q̈` from the Euler-Lagrange equations at `s` (and the multipliers of the constraints).
/// A singular mass matrix is refused with its condition number. M need only be invertible,
/// not positive definite (`L = ẋẏ − xy` is regular with det M = −1): Cholesky is the fast
/// path for the usual positive-definite M, partial-pivoting LU solves the rest.
pub fn accelerations(l: &impl Lagrangian, s: &State) -> Result<Motion, CoreError> {
    check_state(l, s)?;
    let n = l.dof();
    let m = mass_matrix(l, s);
    let f = force(l, s);
    let k = l.constraint_count();
    // The usual case, a positive-definite M: Cholesky, with the squared ratio of the
    // factor's diagonal as a cheap condition estimate; anything else gets the exact one.
    if k == 0
        && let Some(chol) = m.clone().cholesky()
    {
        // L_ii²/M_ii ∈ (0, 1] is the pivot's share of its diagonal: its smallest value
        // estimates the inverse condition of the Jacobi-scaled M (see condition_number).
        let l = chol.l_dirty();
        let worst = (0..n).map(|i| l[(i, i)] * l[(i, i)] / m[(i, i)]).fold(f64::INFINITY, f64::min);
        if worst > 0.0 && worst.recip() <= MAX_CONDITION {
            let qdd = chol.solve(&f);
            if qdd.iter().all(|x| x.is_finite()) {
                return Ok(Motion { qdd: qdd.iter().copied().collect(), multipliers: Vec::new() });
            }
        }
    }
    let cond = condition_number(&m);
    if cond.is_nan() || cond > MAX_CONDITION {
        return Err(CoreError::Singular { what: "the mass matrix ∂²L/∂q̇²".into(), condition: cond });
    }
    if k == 0 {
        let qdd =
            m.lu().solve(&f).ok_or_else(|| CoreError::Singular { what: "the mass matrix".into(), condition: cond })?;
        return Ok(Motion { qdd: qdd.iter().copied().collect(), multipliers: Vec::new() });
    }
    // [M −Gᵀ; G 0] [q̈; λ] = [f; −h] with G = ∂g/∂q and h = d²g/dt² at q̈ = 0.
    let mut a = DMatrix::zeros(n + k, n + k);
    let mut b = DVector::zeros(n + k);
    a.view_mut((0, 0), (n, n)).copy_from(&m);
    b.rows_mut(0, n).copy_from(&f);
    for c in 0..k {
        for i in 0..n {
            let g = constraint_gradient(l, s, c, i);
            a[(n + c, i)] = g;
            a[(i, n + c)] = -g;
        }
        let flow: Vec<f64> = s.qd.clone();
        let (q, _, t) = seed_h(s, Dir::Flow(&flow), Dir::Flow(&flow));
        b[n + c] = -l.constraint(c, &q, t).eps1eps2;
    }
    let x = a.lu().solve(&b).ok_or_else(|| CoreError::Singular {
        what: "the constrained equations (are the constraints independent?)".into(),
        condition: f64::INFINITY,
    })?;
    Ok(Motion { qdd: x.rows(0, n).iter().copied().collect(), multipliers: x.rows(n, k).iter().copied().collect() })
}

/// Canonical momenta `p = ∂L/∂q̇`.
pub fn momenta(l: &impl Lagrangian, s: &State) -> Vec<f64> {
    (0..l.dof()).map(|i| first(l, s, Dir::Qd(i))).collect()
}

/// The energy function `E = q̇·p − L`.
pub fn energy(l: &impl Lagrangian, s: &State) -> f64 {
    energy_and_scale(l, s).0
}

/// `E = q̇·p − L` with the size of its parts, `max(|q̇·p|, |L|)` (twice the kinetic energy
/// and the Lagrangian for `L = T − V`): the scale an energy error is measured against when
/// E itself is near zero.
pub fn energy_and_scale(l: &impl Lagrangian, s: &State) -> (f64, f64) {
    let p = momenta(l, s);
    let lv = l.value(&s.q, &s.qd, s.t);
    let qp = s.qd.iter().zip(&p).map(|(a, b)| a * b).sum::<f64>();
    (qp - lv, qp.abs().max(lv.abs()))
}

/// `∂L/∂t` at `s` (zero unless L depends on the time explicitly).
pub fn time_rate(l: &impl Lagrangian, s: &State) -> f64 {
    let zero = vec![0.0; l.dof()];
    first(l, s, Dir::Flow(&zero))
}

/// `∂g_k/∂t` of each constraint at `s` (a constraint that moves with time does work).
pub fn constraint_time_rates(l: &impl Lagrangian, s: &State) -> Vec<f64> {
    let q: Vec<Dual64> = s.q.iter().map(|&x| Dual64::from_re(x)).collect();
    (0..l.constraint_count()).map(|c| l.constraint(c, &q, Dual64::new(s.t, 1.0)).eps).collect()
}

/// Coordinates `L` does not depend on, tested at `s` and at `probes` further states
/// around it (a coordinate is cyclic when `∂L/∂q_i` vanishes at all of them).
pub fn cyclic(l: &impl Lagrangian, s: &State, probes: &[State]) -> Vec<bool> {
    let scale =
        |st: &State| 1.0 + l.value(&st.q, &st.qd, st.t).abs() + momenta(l, st).iter().map(|p| p.abs()).sum::<f64>();
    (0..l.dof())
        .map(|i| std::iter::once(s).chain(probes).all(|st| first(l, st, Dir::Q(i)).abs() <= 1e-12 * scale(st)))
        .collect()
}

/// Why the momentum of a cyclic coordinate may still change: `None` when `p_i` is
/// conserved, else the constraint force or friction that acts along `q_i` (tested at `s`
/// and at `probes`, like [`cyclic`]).
pub fn momentum_leak(l: &impl Lagrangian, s: &State, probes: &[State], i: usize) -> Option<&'static str> {
    let states = || std::iter::once(s).chain(probes);
    if states().any(|st| (0..l.constraint_count()).any(|c| constraint_gradient(l, st, c, i).abs() > 1e-12)) {
        return Some("a constraint depends on it");
    }
    if states().any(|st| dissipative_force(l, st, i).abs() > 1e-12 * (1.0 + momenta(l, st)[i].abs())) {
        return Some("friction acts on it");
    }
    None
}

fn solve(a: DMatrix<f64>, b: &DVector<f64>) -> Option<DVector<f64>> {
    a.lu().solve(b).filter(|x| x.iter().all(|v| v.is_finite()))
}

/// An equilibrium near `guess` at time `t`: `∂L/∂q (q, 0, t) = 0` by Newton's method with
/// the exact Hessian and a backtracking line search.
pub fn equilibrium(l: &impl Lagrangian, guess: &[f64], t: f64) -> Result<Vec<f64>, CoreError> {
    equilibrium_search(l, guess, t).map(|s| s.q)
}

/// An equilibrium found by [`equilibrium_search`].
#[derive(Debug, Clone, PartialEq)]
pub struct Search {
    pub q: Vec<f64>,
    /// Newton converged linearly: the root is degenerate (the force vanishes to a higher
    /// order than the displacement, as `x³` at a quartic well), and K is singular there.
    pub degenerate: bool,
}

/// Newton's steps shrinking by a steady ratio ρ in this range, three times running
/// (within [`STEADY`]), mark a degenerate root: at a simple root they shrink quadratically.
pub const LINEAR_RATIO: (f64, f64) = (0.3, 0.99);
pub const STEADY: f64 = 0.02;

/// [`equilibrium`], telling whether the root is degenerate. At a root of multiplicity m,
/// Newton's steps shrink by ρ = (m − 1)/m each time (2/3 for the force `x³`) and would stop
/// short, at the residual tolerance, with a spurious `K ≈ 3x²`; once the ratio is steady
/// (see [`LINEAR_RATIO`]) the steps are multiplied by m = 1/(1 − ρ) (Schröder's modified
/// Newton), which lands the root to rounding.
pub fn equilibrium_search(l: &impl Lagrangian, guess: &[f64], t: f64) -> Result<Search, CoreError> {
    let n = l.dof();
    let mut sizes: Vec<f64> = Vec::new();
    let mut multiplicity: Option<f64> = None;
    let state = |q: &[f64]| State { q: q.to_vec(), qd: vec![0.0; n], t };
    let residual = |q: &[f64]| rest_force(l, &state(q));
    let mut q = guess.to_vec();
    let mut r = residual(&q);
    let scale = 1.0 + rest_stiffness(l, &state(&q)).norm();
    for _ in 0..100 {
        if !r.iter().all(|x| x.is_finite()) {
            return Err(CoreError::Domain("the forces are not finite near the guess".into()));
        }
        if r.norm() <= 1e-13 * scale * (1.0 + q.iter().map(|x| x.abs()).fold(0.0, f64::max)) {
            return Ok(Search { q, degenerate: multiplicity.is_some() });
        }
        let h = -rest_stiffness(l, &state(&q));
        let Some(dq) = solve(h, &(-&r)) else {
            if multiplicity.is_some() {
                // Landed on the degenerate root itself, where K is singular.
                return Ok(Search { q, degenerate: true });
            }
            return Err(CoreError::NoConvergence("the Hessian of L is singular near the guess".into()));
        };
        sizes.push(dq.norm());
        if multiplicity.is_none() && sizes.len() >= 4 {
            let k = sizes.len();
            let ratios: Vec<f64> = (k - 3..k).map(|i| sizes[i] / sizes[i - 1]).collect();
            let (lo, hi) = ratios.iter().fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(*x), b.max(*x)));
            if lo >= LINEAR_RATIO.0 && hi <= LINEAR_RATIO.1 && hi - lo <= STEADY {
                multiplicity = Some((1.0 / (1.0 - ratios[2])).round().max(2.0));
            }
        }
        let dq = dq * multiplicity.unwrap_or(1.0);
        let mut step = 1.0;
        loop {
            let trial: Vec<f64> = q.iter().zip(dq.iter()).map(|(a, d)| a + step * d).collect();
            let rt = residual(&trial);
            if rt.norm() < r.norm() || step < 1e-10 {
                q = trial;
                r = rt;
                break;
            }
            step *= 0.5;
        }
    }
    Err(CoreError::NoConvergence("no equilibrium found near the guess".into()))
}

/// The generalized force on the system held at rest at `s.q`:
/// `Q_i = ∂L/∂q_i − ∂²L/∂q̇_i∂t` (the Euler-Lagrange equations at q̇ = 0 read `M q̈ = Q`).
/// The time derivative matters when L carries a gauge term `dF(q, t)/dt`.
pub fn rest_force(l: &impl Lagrangian, s: &State) -> DVector<f64> {
    let n = l.dof();
    let rest = State { qd: vec![0.0; n], ..s.clone() };
    let zero = vec![0.0; n];
    DVector::from_iterator(
        n,
        (0..n).map(|i| first(l, &rest, Dir::Q(i)) - second(l, &rest, Dir::Qd(i), Dir::Flow(&zero)).eps1eps2),
    )
}

/// `∂³L/∂q̇_i ∂t ∂q_j` at `s`, by hyper-hyper-dual numbers.
fn velocity_time_coordinate(l: &impl Lagrangian, s: &State, i: usize, j: usize) -> f64 {
    let seed = |x: f64, e1: bool, e2: bool, e3: bool| {
        let one = |b: bool| if b { 1.0 } else { 0.0 };
        HyperHyperDual64::new(x, one(e1), one(e2), one(e3), 0.0, 0.0, 0.0, 0.0)
    };
    let q: SmallVec<[HyperHyperDual64; 12]> =
        s.q.iter().enumerate().map(|(k, &x)| seed(x, false, false, k == j)).collect();
    let qd: SmallVec<[HyperHyperDual64; 12]> =
        s.qd.iter().enumerate().map(|(k, &x)| seed(x, k == i, false, false)).collect();
    l.value(&q, &qd, seed(s.t, false, true, false)).eps1eps2eps3
}

/// `K = −∂Q/∂q` at rest: the stiffness of the linearized equations,
/// `−∂²L/∂q_i∂q_j + ∂³L/∂q̇_i∂t∂q_j`. The second term is zero unless L depends on time
/// through its velocity terms (it cancels the stiffness a gauge term `d(b t q²)/dt` adds).
pub fn rest_stiffness(l: &impl Lagrangian, s: &State) -> DMatrix<f64> {
    let n = l.dof();
    let rest = State { qd: vec![0.0; n], ..s.clone() };
    let mut k = stiffness(l, &rest);
    for i in 0..n {
        for j in 0..n {
            k[(i, j)] += velocity_time_coordinate(l, &rest, i, j);
        }
    }
    k
}

/// Refuses a linearization that changes with time (a driven or time-scaled system such as
/// Kapitza's pendulum or `e^{γt} L`): small oscillations about it have no fixed modes.
/// Compares M, G and K at `t` with two later times; a time-independent system gives the
/// same matrices exactly, so the tolerance only absorbs rounding.
fn check_autonomous(l: &impl Lagrangian, q: &[f64], t: f64) -> Result<(), CoreError> {
    if !l.may_depend_on_time() {
        return Ok(());
    }
    let n = l.dof();
    let at = |t: f64| {
        let s = State { q: q.to_vec(), qd: vec![0.0; n], t };
        let c = coupling(l, &s);
        (mass_matrix(l, &s), &c - c.transpose(), rest_stiffness(l, &s))
    };
    let (m0, g0, k0) = at(t);
    let scale = 1.0 + m0.norm() + g0.norm() + k0.norm();
    for dt in [0.731, 2.417] {
        let (m, g, k) = at(t + dt);
        let change = (&m - &m0).norm() + (&g - &g0).norm() + (&k - &k0).norm();
        if change.is_nan() || change > 1e-9 * scale {
            return Err(CoreError::Domain(
                "the linearized equations change with time (L depends on t beyond a total derivative): \
                 small oscillations have no fixed modes here"
                    .into(),
            ));
        }
    }
    Ok(())
}

/// `K = −∂²L/∂q²` at `s` (the Hessian of the effective potential at rest).
pub fn stiffness(l: &impl Lagrangian, s: &State) -> DMatrix<f64> {
    let n = l.dof();
    let mut k = DMatrix::zeros(n, n);
    for i in 0..n {
        for j in i..n {
            let v = -second(l, s, Dir::Q(i), Dir::Q(j)).eps1eps2;
            k[(i, j)] = v;
            k[(j, i)] = v;
        }
    }
    k
}

/// The velocity–coordinate coupling `C_ij = ∂²L/∂q̇_i∂q_j` at `s`.
pub fn coupling(l: &impl Lagrangian, s: &State) -> DMatrix<f64> {
    let n = l.dof();
    DMatrix::from_fn(n, n, |i, j| second(l, s, Dir::Qd(i), Dir::Q(j)).eps1eps2)
}

/// Small oscillations about an equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct Oscillations {
    pub m: DMatrix<f64>,
    pub k: DMatrix<f64>,
    /// The gyroscopic matrix `G = C − Cᵀ` (zero for most systems).
    pub g: DMatrix<f64>,
    /// ω² of each mode, ascending (negative: the mode grows).
    pub omega_squared: Vec<f64>,
    /// Mode shapes, M-orthonormal (`aᵀ M a = 1`), for systems without gyroscopic terms.
    pub shapes: Vec<Vec<f64>>,
    /// Whether every mode oscillates (no ω² below zero, no growing gyroscopic mode).
    pub stable: bool,
    pub gyroscopic: bool,
    /// ω² that are not real, one per conjugate pair (`(Re, |Im|)`): only an indefinite M
    /// has them (each is a mode that grows while it oscillates).
    pub complex: Vec<(f64, f64)>,
}

/// Linearizes about the equilibrium `q` (at rest, time `t`): `M q̈ + G q̇ + K q = 0`.
pub fn oscillations(l: &impl Lagrangian, q: &[f64], t: f64) -> Result<Oscillations, CoreError> {
    let n = l.dof();
    let s = State { q: q.to_vec(), qd: vec![0.0; n], t };
    let m = mass_matrix(l, &s);
    let cond = condition_number(&m);
    if cond.is_nan() || cond > MAX_CONDITION {
        return Err(CoreError::Singular {
            what: "the mass matrix ∂²L/∂q̇² at rest (q̇ = 0)".into(), condition: cond
        });
    }
    check_autonomous(l, q, t)?;
    let k = rest_stiffness(l, &s);
    let c = coupling(l, &s);
    let g = &c - c.transpose();
    let scale = m.norm() * (1.0 + (k.norm() / m.norm()).sqrt());
    if g.norm() <= 1e-12 * scale && m.clone().cholesky().is_none() {
        return indefinite_modes(m, k, cond);
    }
    if g.norm() <= 1e-12 * scale {
        let mut modes = super::oscillations::normal_modes(&m, &k)?;
        // Zero modes (a free rotation, a ring) come out at rounding level: make them exact,
        // so that a student's 0 matches.
        let zero = 1e-12 * k.norm() / m.norm();
        for w in &mut modes.omega_squared {
            if w.abs() <= zero {
                *w = 0.0;
            }
        }
        let tol = 1e-10 * k.norm().max(f64::MIN_POSITIVE) / m.norm();
        let stable = modes.omega_squared.iter().all(|&w| w > -tol);
        return Ok(Oscillations {
            shapes: modes.shapes.iter().map(|a| a.iter().copied().collect()).collect(),
            omega_squared: modes.omega_squared,
            m,
            k,
            g: DMatrix::zeros(n, n),
            stable,
            gyroscopic: false,
            complex: Vec::new(),
        });
    }
    // First-order form x = (q, q̇): ẋ = [[0, I], [−M⁻¹K, −M⁻¹G]] x; modes e^{λt}, λ = iω.
    let minv = m.clone().try_inverse().ok_or_else(|| CoreError::Singular { what: "M".into(), condition: cond })?;
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    a.view_mut((0, n), (n, n)).fill_with_identity();
    a.view_mut((n, 0), (n, n)).copy_from(&(-&minv * &k));
    a.view_mut((n, n), (n, n)).copy_from(&(-&minv * &g));
    if a.iter().any(|x| !x.is_finite()) {
        return Err(CoreError::Domain("the linearized equations are not finite".into()));
    }
    let schur = nalgebra::linalg::Schur::try_new(a, f64::EPSILON, 10_000)
        .ok_or_else(|| CoreError::NoConvergence("eigenvalues of the gyroscopic system".into()))?;
    let lambdas = schur.complex_eigenvalues();
    let size = lambdas.iter().map(|z| z.norm()).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
    let stable = lambdas.iter().all(|z| z.re.abs() <= 1e-9 * size);
    // One frequency per conjugate pair: the eigenvalues with Im λ ≥ 0, as ω² = −λ².
    let mut w2: Vec<f64> = lambdas.iter().filter(|z| z.im >= 0.0).map(|z| (-(z * z)).re).collect();
    w2.sort_by(f64::total_cmp);
    w2.truncate(n);
    Ok(Oscillations { m, k, g, omega_squared: w2, shapes: Vec::new(), stable, gyroscopic: true, complex: Vec::new() })
}

/// Small oscillations `M q̈ + K q = 0` with a regular but indefinite M (`L = ẋẏ − xy`):
/// the modes `e^{iωt} a` solve `K a = ω² M a`, so ω² are the eigenvalues of M⁻¹K, real or
/// in conjugate pairs. A real ω² has the shapes spanning the null space of `K − ω² M` (unit
/// length: `aᵀMa` need not be positive); the motion is stable when every ω² is real and
/// positive (or zero) and has as many shapes as its multiplicity (no secular growth).
fn indefinite_modes(m: DMatrix<f64>, k: DMatrix<f64>, cond: f64) -> Result<Oscillations, CoreError> {
    let n = m.nrows();
    let a = m.clone().lu().solve(&k).ok_or_else(|| CoreError::Singular { what: "M".into(), condition: cond })?;
    if a.iter().any(|x| !x.is_finite()) {
        return Err(CoreError::Domain("M⁻¹K is not finite".into()));
    }
    let size = a.norm().max(f64::MIN_POSITIVE);
    let schur = nalgebra::linalg::Schur::try_new(a, f64::EPSILON, 10_000)
        .ok_or_else(|| CoreError::NoConvergence("eigenvalues of M⁻¹K".into()))?;
    let eig = schur.complex_eigenvalues();
    let tol = 1e-9 * size;
    let mut real: Vec<f64> = eig.iter().filter(|z| z.im.abs() <= tol).map(|z| z.re).collect();
    real.sort_by(f64::total_cmp);
    let complex: Vec<(f64, f64)> = eig.iter().filter(|z| z.im > tol).map(|z| (z.re, z.im)).collect();
    let mut omega_squared = Vec::new();
    let mut shapes = Vec::new();
    let mut stable = complex.is_empty();
    let mut i = 0;
    while i < real.len() {
        // A cluster of equal ω² (within rounding): one multiple eigenvalue.
        let mut j = i + 1;
        while j < real.len() && real[j] - real[i] <= 1e-7 * size {
            j += 1;
        }
        let w2 = real[i..j].iter().sum::<f64>() / (j - i) as f64;
        let w2 = if w2.abs() <= 1e-12 * size { 0.0 } else { w2 };
        let svd = (&k - &m * w2).svd(false, true);
        let v_t = svd.v_t.ok_or_else(|| CoreError::NoConvergence("mode shapes".into()))?;
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&x, &y| svd.singular_values[x].total_cmp(&svd.singular_values[y]));
        let top = svd.singular_values.max().max(f64::MIN_POSITIVE) + k.norm() + m.norm() * w2.abs();
        let found = order.iter().filter(|&&x| svd.singular_values[x] <= 1e-7 * top).count();
        if found < j - i || w2 < 0.0 {
            stable = false;
        }
        for &x in order.iter().take(j - i) {
            let mut shape: Vec<f64> = v_t.row(x).iter().copied().collect();
            if shape.iter().find(|v| v.abs() > 1e-12).is_some_and(|v| *v < 0.0) {
                shape.iter_mut().for_each(|v| *v = -*v);
            }
            omega_squared.push(w2);
            shapes.push(shape);
        }
        i = j;
    }
    Ok(Oscillations { g: DMatrix::zeros(n, n), m, k, omega_squared, shapes, stable, gyroscopic: false, complex })
}

/// The damping matrix `C_ij = ∂²F/∂q̇_i∂q̇_j` of Rayleigh's dissipation function at `s`
/// (zero without one).
pub fn damping_matrix(l: &impl Lagrangian, s: &State) -> DMatrix<f64> {
    let n = l.dof();
    DMatrix::from_fn(n, n, |i, j| {
        let (q, qd, t) = seed_h(s, Dir::Qd(i), Dir::Qd(j));
        l.dissipation(&q, &qd, t).map_or(0.0, |f| f.eps1eps2)
    })
}

/// `(M, C + G, K)` of a linearization `M q̈ + (C + G) q̇ + K q = 0`.
type Linearized = (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>);

/// The linearization about the equilibrium `q` with friction: `M q̈ + (C + G) q̇ + K q = 0`.
fn linear_friction(l: &impl Lagrangian, q: &[f64], t: f64) -> Result<Linearized, CoreError> {
    let n = l.dof();
    let s = State { q: q.to_vec(), qd: vec![0.0; n], t };
    let m = mass_matrix(l, &s);
    let cond = condition_number(&m);
    if cond.is_nan() || cond > MAX_CONDITION {
        return Err(CoreError::Singular { what: "the mass matrix ∂²L/∂q̇²".into(), condition: cond });
    }
    check_autonomous(l, q, t)?;
    let c = coupling(l, &s);
    let friction = damping_matrix(l, &s) + (&c - c.transpose());
    Ok((m, friction, rest_stiffness(l, &s)))
}

/// The exponents λ of the motions `e^{λt}` about the equilibrium `q`, friction included
/// (eigenvalues of the first-order form), sorted by decay rate `−Re λ`, slowest first.
pub fn damped_exponents(l: &impl Lagrangian, q: &[f64], t: f64) -> Result<Vec<nalgebra::Complex<f64>>, CoreError> {
    let n = l.dof();
    let (m, c, k) = linear_friction(l, q, t)?;
    let minv = m.try_inverse().ok_or_else(|| CoreError::Singular { what: "M".into(), condition: f64::INFINITY })?;
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    a.view_mut((0, n), (n, n)).fill_with_identity();
    a.view_mut((n, 0), (n, n)).copy_from(&(-&minv * &k));
    a.view_mut((n, n), (n, n)).copy_from(&(-&minv * &c));
    if a.iter().any(|x| !x.is_finite()) {
        return Err(CoreError::Domain("the linearized equations are not finite".into()));
    }
    let schur = nalgebra::linalg::Schur::try_new(a, f64::EPSILON, 10_000)
        .ok_or_else(|| CoreError::NoConvergence("eigenvalues of the damped linearization".into()))?;
    let mut lambdas: Vec<nalgebra::Complex<f64>> = schur.complex_eigenvalues().iter().copied().collect();
    lambdas.sort_by(|x, y| (-x.re).total_cmp(&-y.re).then(y.im.total_cmp(&x.im)));
    Ok(lambdas)
}

/// Steady-state amplitudes `|X_i|` of the response to a force `F cos(Ωt)` on the first
/// coordinate about the equilibrium `q`: `(K − Ω²M + iΩ(C + G)) X = F e₁`.
pub fn driven_amplitudes(
    l: &impl Lagrangian,
    q: &[f64],
    t: f64,
    force: f64,
    drive: f64,
) -> Result<Vec<f64>, CoreError> {
    use nalgebra::Complex;
    let n = l.dof();
    let (m, c, k) = linear_friction(l, q, t)?;
    let z = DMatrix::from_fn(n, n, |i, j| Complex::new(k[(i, j)] - drive * drive * m[(i, j)], drive * c[(i, j)]));
    let mut f = nalgebra::DVector::from_element(n, Complex::new(0.0, 0.0));
    f[0] = Complex::new(force, 0.0);
    let x = z.lu().solve(&f).filter(|x| x.iter().all(|v| v.re.is_finite() && v.im.is_finite())).ok_or_else(|| {
        CoreError::Domain(format!("the response diverges at the drive frequency {drive} (undamped resonance)"))
    })?;
    Ok(x.iter().map(|v| v.norm()).collect())
}

/// The motion from `q0` with velocity `v0` at time `t0`, `duration` later, by DOPRI5 on the
/// Euler-Lagrange equations of one coordinate: `(q, q̇)` at the end.
pub fn flow_1d(l: &impl Lagrangian, q0: f64, v0: f64, t0: f64, duration: f64) -> Result<(f64, f64), CoreError> {
    if l.dof() != 1 {
        return Err(CoreError::Domain(format!("this needs one coordinate, not {}", l.dof())));
    }
    let failure = std::cell::RefCell::new(None);
    let rhs = |t: f64, y: &[f64; 2]| -> [f64; 2] {
        match accelerations(l, &State { q: vec![y[0]], qd: vec![y[1]], t }) {
            Ok(m) => [y[1], m.qdd[0]],
            Err(e) => {
                failure.borrow_mut().get_or_insert(e);
                [f64::NAN; 2]
            }
        }
    };
    let tol = super::ode::Tolerances { rtol: 1e-13, atol: 1e-15, ..Default::default() };
    let traj = super::ode::dopri5(rhs, t0, [q0, v0], t0 + duration, tol).map_err(|e| failure.take().unwrap_or(e))?;
    let end = traj.y.last().copied().unwrap_or([q0, v0]);
    Ok((end[0], end[1]))
}

/// The true motion of one coordinate from `q0` at time 0 to `q1` at time `duration`,
/// found by shooting on the initial velocity (secant steps from the straight-line guess):
/// the initial and final states `((q0, v0), (q1, v1))`. Hamilton's principal function
/// `S(q1, t; q0)` has `∂S/∂q1 = p(v1)`, `∂S/∂q0 = −p(v0)` and `∂S/∂t = −E`.
pub fn two_point_motion(l: &impl Lagrangian, q0: f64, q1: f64, duration: f64) -> Result<(State, State), CoreError> {
    if !(duration.is_finite() && duration > 0.0) {
        return Err(CoreError::Domain(format!("the time t = {duration} must be positive")));
    }
    let miss = |v: f64| flow_1d(l, q0, v, 0.0, duration).map(|(q, _)| q - q1);
    let scale = 1.0 + q0.abs().max(q1.abs());
    let (mut va, mut vb) = ((q1 - q0) / duration, (q1 - q0) / duration + 0.1 * scale / duration);
    let (mut fa, mut fb) = (miss(va)?, miss(vb)?);
    for _ in 0..60 {
        if fb.abs() <= 1e-13 * scale {
            let (q, v) = flow_1d(l, q0, vb, 0.0, duration)?;
            return Ok((State { q: vec![q0], qd: vec![vb], t: 0.0 }, State { q: vec![q], qd: vec![v], t: duration }));
        }
        if fb == fa || !fb.is_finite() {
            break;
        }
        let vc = vb - fb * (vb - va) / (fb - fa);
        (va, fa) = (vb, fb);
        vb = vc;
        fb = miss(vb)?;
    }
    Err(CoreError::NoConvergence(format!(
        "no motion from q = {q0} to q = {q1} in time {duration} was found (past a focal point the two-point problem has no unique solution)"
    )))
}

/// `∫ δ(H(q, p) − E) dp` at `q`: the sum over the momenta with `H = E` of `1/|∂H/∂p|`, which
/// is `1/|q̇|` at each velocity with energy `E` (found by bracketing outward from rest).
pub fn level_density(l: &impl Lagrangian, q: f64, e: f64, t: f64) -> Result<f64, CoreError> {
    if l.dof() != 1 {
        return Err(CoreError::Domain(format!("this needs one coordinate, not {}", l.dof())));
    }
    let energy_at = |v: f64| energy(l, &State { q: vec![q], qd: vec![v], t });
    if energy_at(0.0) >= e {
        return Err(CoreError::Domain(format!("E = {e} is below the potential at q = {q}: no momentum reaches it")));
    }
    let mut total = 0.0;
    for dir in [-1.0, 1.0] {
        let (mut a, mut step) = (0.0, 1e-3);
        let root = loop {
            let b = a + dir * step;
            let eb = energy_at(b);
            if !eb.is_finite() || step > 1e12 {
                return Err(CoreError::Domain("the energy does not reach E at any velocity".into()));
            }
            if eb >= e {
                break bisect(|v| energy_at(v) - e, a, b);
            }
            a = b;
            step *= 2.0;
        };
        // ∂H/∂p = q̇ at the root.
        total += 1.0 / root.abs();
    }
    Ok(total)
}

/// The action `∫ L(q(t), q̇(t), t) dt` from 0 to `duration` along a given path `path(t) =
/// (q, q̇)`, by composite Gauss-Legendre quadrature.
pub fn path_action(
    l: &impl Lagrangian,
    path: impl Fn(f64) -> (Vec<f64>, Vec<f64>),
    duration: f64,
) -> Result<f64, CoreError> {
    if !(duration.is_finite() && duration > 0.0) {
        return Err(CoreError::Domain(format!("the duration {duration} must be positive")));
    }
    let s = gauss_legendre(
        |t| {
            let (q, qd) = path(t);
            l.value(&q, &qd, t)
        },
        0.0,
        duration,
        64,
    );
    if s.is_finite() { Ok(s) } else { Err(CoreError::Domain("the action along the path is not finite".into())) }
}

/// The velocities with momenta `p` at `(q, t)`: Newton on `∂L/∂q̇ = p` from rest.
pub fn velocities(l: &impl Lagrangian, q: &[f64], p: &[f64], t: f64) -> Result<Vec<f64>, CoreError> {
    velocities_from(l, q, p, t, &vec![0.0; l.dof()])
}

/// [`velocities`] with Newton started at `guess` (a state's own velocity: a kinetic term
/// like |q̇|⁴ has a singular M at rest only, and is invertible at the state).
pub fn velocities_from(
    l: &impl Lagrangian,
    q: &[f64],
    p: &[f64],
    t: f64,
    guess: &[f64],
) -> Result<Vec<f64>, CoreError> {
    let mut s = State { q: q.to_vec(), qd: guess.to_vec(), t };
    let target = DVector::from_column_slice(p);
    let residual = |s: &State| DVector::from_vec(momenta(l, s)) - &target;
    let mut r = residual(&s);
    for _ in 0..200 {
        if !r.iter().all(|x| x.is_finite()) {
            return Err(CoreError::Domain("the momenta are not finite".into()));
        }
        if r.norm() <= 1e-14 * (1.0 + target.norm()) {
            return Ok(s.qd);
        }
        let Some(dv) = solve(mass_matrix(l, &s), &(-&r)) else {
            let at: Vec<String> = s.qd.iter().map(|v| crate::numbers::short(*v)).collect();
            return Err(CoreError::Singular {
                what: format!("the mass matrix ∂²L/∂q̇² at q̇ = ({}), on the way to inverting p = ∂L/∂q̇,", at.join(", ")),
                condition: f64::INFINITY,
            });
        };
        // Backtracking: a full step can leave the domain of L (|v| > c for a relativistic
        // particle); halve it until the residual is finite and smaller.
        let mut step = 1.0;
        loop {
            let trial = State { qd: s.qd.iter().zip(dv.iter()).map(|(v, d)| v + step * d).collect(), ..s.clone() };
            let rt = residual(&trial);
            if (rt.iter().all(|x| x.is_finite()) && rt.norm() < r.norm()) || step < 1e-12 {
                s = trial;
                r = rt;
                break;
            }
            step *= 0.5;
        }
    }
    Err(CoreError::NoConvergence("q̇(p): the Legendre map could not be inverted".into()))
}

/// `H(q, p, t) = p·q̇ − L` with `q̇` from [`velocities`].
pub fn hamiltonian(l: &impl Lagrangian, q: &[f64], p: &[f64], t: f64) -> Result<f64, CoreError> {
    hamiltonian_from(l, q, p, t, &vec![0.0; l.dof()])
}

/// [`hamiltonian`] with the Legendre map inverted by Newton from `guess`.
pub fn hamiltonian_from(l: &impl Lagrangian, q: &[f64], p: &[f64], t: f64, guess: &[f64]) -> Result<f64, CoreError> {
    let qd = velocities_from(l, q, p, t, guess)?;
    let lv = l.value(q, &qd, t);
    Ok(p.iter().zip(&qd).map(|(a, b)| a * b).sum::<f64>() - lv)
}

/// Hamilton's equations from the Lagrangian: `(q̇, ṗ)` at `(q, p, t)`.
pub fn hamilton_flow(l: &impl Lagrangian, q: &[f64], p: &[f64], t: f64) -> Result<(Vec<f64>, Vec<f64>), CoreError> {
    let qd = velocities(l, q, p, t)?;
    let s = State { q: q.to_vec(), qd: qd.clone(), t };
    let pd: Vec<f64> = (0..l.dof()).map(|i| first(l, &s, Dir::Q(i)) - dissipative_force(l, &s, i)).collect();
    Ok((qd, pd))
}

/// Whether `L = ½ q̇ᵀ M q̇ − U(q)` with a constant `M` and no explicit time: then the
/// equations of motion are `q̈ = M⁻¹ ∂L/∂q(q, 0)` and a symplectic splitting applies.
pub fn is_separable(l: &impl Lagrangian, probes: &[State]) -> bool {
    let Some(s0) = probes.first() else { return false };
    let m0 = mass_matrix(l, s0);
    let tol = 1e-12 * (1.0 + m0.norm());
    l.dissipation(&s0.q, &s0.qd, s0.t).is_none()
        && l.constraint_count() == 0
        && probes.iter().all(|s| {
            let n = l.dof();
            let rest = State { q: s.q.clone(), qd: vec![0.0; n], t: s.t };
            (mass_matrix(l, s) - &m0).norm() <= tol
                && coupling(l, s).norm() <= tol
                && (0..n).all(|i| (first(l, s, Dir::Q(i)) - first(l, &rest, Dir::Q(i))).abs() <= tol)
                && second(l, s, Dir::Flow(&vec![0.0; n]), Dir::None).eps1.abs() <= tol
        })
}

/// Period, action and angular frequency of a bounded one-dimensional motion at energy `E`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Libration {
    pub period: f64,
    /// `S = ∮ p dq`.
    pub action: f64,
    /// `ω = 2π / T`, which equals `dE/dS`.
    pub omega: f64,
    pub turning_points: (f64, f64),
}

/// For one coordinate with `E = ½ m(q) q̇² + V(q)`: the motion at energy `e` in the well
/// around `q0` (where `V(q0) < e`). The integrals `T = ∮ dq/q̇` and `S = ∮ p dq` are taken in
/// the angle φ of `q = c + r sin φ`, which removes the square-root singularities at the
/// turning points; composite Gauss-Legendre then converges to rounding.
pub fn libration(l: &impl Lagrangian, q0: f64, e: f64, t: f64) -> Result<Libration, CoreError> {
    if l.dof() != 1 {
        return Err(CoreError::Domain(format!("period and action need one coordinate, not {}", l.dof())));
    }
    let at = |q: f64, qd: f64| State { q: vec![q], qd: vec![qd], t };
    let v = |q: f64| energy(l, &at(q, 0.0));
    let mass = |q: f64| mass_matrix(l, &at(q, 0.0))[(0, 0)];
    // The energy must be quadratic in q̇ (a natural system).
    let e1 = energy(l, &at(q0, 1.0));
    if (e1 - (0.5 * mass(q0) + v(q0))).abs() > 1e-9 * (1.0 + e1.abs()) {
        return Err(CoreError::Domain("the energy is not of the form ½ m(q) q̇² + V(q)".into()));
    }
    if v(q0).is_nan() || v(q0) >= e {
        return Err(CoreError::Domain(format!("E = {e} is not above V(q0) = {}", v(q0))));
    }
    let turning = |dir: f64| -> Result<f64, CoreError> {
        let (mut a, mut step) = (q0, 1e-3 * (1.0 + q0.abs()));
        loop {
            let b = a + dir * step;
            if !v(b).is_finite() || (b - q0).abs() > 1e6 {
                return Err(CoreError::Domain("no turning point: the motion is unbounded or a rotation".into()));
            }
            if v(b) >= e {
                return Ok(bisect(|q| v(q) - e, a, b));
            }
            a = b;
            step *= 1.6;
        }
    };
    let (q1, q2) = (turning(-1.0)?, turning(1.0)?);
    let (c, r) = (0.5 * (q1 + q2), 0.5 * (q2 - q1));
    let integrand = |phi: f64, kind: u8| {
        let q = c + r * phi.sin();
        let gap = (e - v(q)).max(0.0);
        let jac = r * phi.cos();
        if kind == 0 {
            if gap == 0.0 { 0.0 } else { (mass(q) / (2.0 * gap)).sqrt() * jac }
        } else {
            (2.0 * mass(q) * gap).sqrt() * jac
        }
    };
    let half = std::f64::consts::FRAC_PI_2;
    let period = 2.0 * gauss_legendre(|x| integrand(x, 0), -half, half, 32);
    let action = 2.0 * gauss_legendre(|x| integrand(x, 1), -half, half, 32);
    if !(period.is_finite() && period > 0.0) {
        return Err(CoreError::NoConvergence("the period integral".into()));
    }
    Ok(Libration { period, action, omega: 2.0 * std::f64::consts::PI / period, turning_points: (q1, q2) })
}

/// A root of `f` in `[a, b]` where `f(a) < 0 ≤ f(b)` (or the reverse), by bisection to the
/// last bit.
fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let fa_neg = f(a) < 0.0;
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m == a || m == b {
            break;
        }
        if (f(m) < 0.0) == fa_neg {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

pub use super::quadrature::gauss_legendre;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::{oscillations, systems};
    use crate::rng::SplitMix64;

    /// The double pendulum in absolute angles, written by hand.
    struct DoublePendulum {
        m1: f64,
        m2: f64,
        l1: f64,
        l2: f64,
        g: f64,
    }

    impl Lagrangian for DoublePendulum {
        fn dof(&self) -> usize {
            2
        }
        fn value<S: Scalar>(&self, q: &[S], qd: &[S], _t: S) -> S {
            let (m1, m2, l1, l2, g) = (self.m1, self.m2, self.l1, self.l2, self.g);
            let t = qd[0] * qd[0] * (0.5 * (m1 + m2) * l1 * l1)
                + qd[1] * qd[1] * (0.5 * m2 * l2 * l2)
                + qd[0] * qd[1] * (q[0] - q[1]).cos() * (m2 * l1 * l2);
            let u = -(q[0].cos() * ((m1 + m2) * g * l1)) - q[1].cos() * (m2 * g * l2);
            t - u
        }
    }

    fn random_pendulum(r: &mut SplitMix64) -> DoublePendulum {
        DoublePendulum {
            m1: r.uniform(0.2, 5.0),
            m2: r.uniform(0.2, 5.0),
            l1: r.uniform(0.2, 3.0),
            l2: r.uniform(0.2, 3.0),
            g: r.uniform(1.0, 20.0),
        }
    }

    #[test]
    fn double_pendulum_accelerations_match_the_hand_written_equations() {
        let mut r = SplitMix64::new(1);
        for _ in 0..300 {
            let p = random_pendulum(&mut r);
            let s = State {
                q: vec![r.uniform(-3.0, 3.0), r.uniform(-3.0, 3.0)],
                qd: vec![r.uniform(-4.0, 4.0), r.uniform(-4.0, 4.0)],
                t: 0.0,
            };
            let got = accelerations(&p, &s).unwrap().qdd;
            let f = systems::double_pendulum(p.m1, p.m2, p.l1, p.l2, p.g);
            let want = f(0.0, &[s.q[0], s.q[1], s.qd[0], s.qd[1]]);
            for i in 0..2 {
                let scale = 1.0 + want[2 + i].abs();
                assert!((got[i] - want[2 + i]).abs() <= 1e-12 * scale, "{got:?} vs {want:?}");
            }
            let e = energy(&p, &s);
            let e_hand =
                systems::double_pendulum_energy(p.m1, p.m2, p.l1, p.l2, p.g, &[s.q[0], s.q[1], s.qd[0], s.qd[1]]);
            assert!((e - e_hand).abs() <= 1e-12 * (1.0 + e_hand.abs()));
        }
    }

    #[test]
    fn small_oscillations_match_the_hand_written_matrices() {
        let mut r = SplitMix64::new(2);
        for _ in 0..200 {
            let p = random_pendulum(&mut r);
            let q = equilibrium(&p, &[0.3, -0.2], 0.0).unwrap();
            assert!(q.iter().all(|x| x.abs() < 1e-10), "{q:?}");
            let osc = oscillations(&p, &q, 0.0).unwrap();
            let (mm, kk) = oscillations::double_pendulum_matrices(p.m1, p.m2, p.l1, p.l2, p.g).unwrap();
            assert!((&osc.m - &mm).norm() <= 1e-12 * mm.norm());
            assert!((&osc.k - &kk).norm() <= 1e-12 * kk.norm());
            let hand = oscillations::double_pendulum(p.m1, p.m2, p.l1, p.l2, p.g).unwrap();
            for (a, b) in osc.omega_squared.iter().zip(&hand.omega_squared) {
                assert!((a - b).abs() <= 1e-12 * b.abs());
            }
            assert!(osc.stable && !osc.gyroscopic);
        }
        // Equal masses and rods: ω² = (g/l)(2 ∓ √2).
        let p = DoublePendulum { m1: 1.3, m2: 1.3, l1: 0.7, l2: 0.7, g: 9.81 };
        let osc = oscillations(&p, &[0.0, 0.0], 0.0).unwrap();
        let w = 9.81 / 0.7;
        assert!((osc.omega_squared[0] - w * (2.0 - 2f64.sqrt())).abs() < 1e-12 * w);
        assert!((osc.omega_squared[1] - w * (2.0 + 2f64.sqrt())).abs() < 1e-12 * w);
        // The upside-down equilibrium is unstable.
        let up = equilibrium(&p, &[3.0, 3.1], 0.0).unwrap();
        assert!((up[0] - std::f64::consts::PI).abs() < 1e-10);
        assert!(!oscillations(&p, &up, 0.0).unwrap().stable);
    }

    /// A random positive-definite quadratic Lagrangian `½ q̇ᵀMq̇ − ½ qᵀKq`.
    struct Quadratic {
        m: DMatrix<f64>,
        k: DMatrix<f64>,
    }

    impl Lagrangian for Quadratic {
        fn dof(&self) -> usize {
            self.m.nrows()
        }
        fn value<S: Scalar>(&self, q: &[S], qd: &[S], _t: S) -> S {
            let n = self.dof();
            let mut s = S::from(0.0);
            for i in 0..n {
                for j in 0..n {
                    s += qd[i] * qd[j] * (0.5 * self.m[(i, j)]) - q[i] * q[j] * (0.5 * self.k[(i, j)]);
                }
            }
            s
        }
    }

    fn spd(r: &mut SplitMix64, n: usize) -> DMatrix<f64> {
        let a = DMatrix::from_fn(n, n, |_, _| r.uniform(-1.0, 1.0));
        &a * a.transpose() + DMatrix::identity(n, n) * 0.5
    }

    #[test]
    fn quadratic_lagrangians_give_minus_m_inverse_k_q() {
        let mut r = SplitMix64::new(3);
        for n in 1..=4 {
            for _ in 0..50 {
                let sys = Quadratic { m: spd(&mut r, n), k: spd(&mut r, n) };
                let s = State {
                    q: (0..n).map(|_| r.uniform(-2.0, 2.0)).collect(),
                    qd: (0..n).map(|_| r.uniform(-2.0, 2.0)).collect(),
                    t: 0.0,
                };
                let got = accelerations(&sys, &s).unwrap().qdd;
                let want = sys.m.clone().lu().solve(&(-&sys.k * DVector::from_vec(s.q.clone()))).unwrap();
                for i in 0..n {
                    assert!((got[i] - want[i]).abs() <= 1e-11 * (1.0 + want.norm()));
                }
                assert!(is_separable(&sys, std::slice::from_ref(&s)));
                // The Hamiltonian is ½ pᵀM⁻¹p + ½ qᵀKq, and Hamilton's q̇ inverts p = M q̇.
                let p = momenta(&sys, &s);
                let h = hamiltonian(&sys, &s.q, &p, 0.0).unwrap();
                assert!((h - energy(&sys, &s)).abs() <= 1e-11 * (1.0 + h.abs()));
                let (qd, _) = hamilton_flow(&sys, &s.q, &p, 0.0).unwrap();
                for (a, b) in qd.iter().zip(&s.qd) {
                    assert!((a - b).abs() <= 1e-11 * (1.0 + b.abs()));
                }
            }
        }
    }

    /// A pendulum, `L = ½ m l² θ̇² + m g l cos θ`.
    struct Pendulum {
        ml2: f64,
        mgl: f64,
    }

    impl Lagrangian for Pendulum {
        fn dof(&self) -> usize {
            1
        }
        fn value<S: Scalar>(&self, q: &[S], qd: &[S], _t: S) -> S {
            qd[0] * qd[0] * (0.5 * self.ml2) + q[0].cos() * self.mgl
        }
    }

    #[test]
    fn pendulum_period_matches_the_elliptic_integral() {
        let mut r = SplitMix64::new(4);
        for _ in 0..100 {
            let (m, l, g) = (r.uniform(0.1, 5.0), r.uniform(0.1, 5.0), r.uniform(1.0, 20.0));
            let p = Pendulum { ml2: m * l * l, mgl: m * g * l };
            let theta0 = r.uniform(0.05, 3.0);
            let e = -p.mgl * theta0.cos();
            let lib = libration(&p, 0.0, e, 0.0).unwrap();
            let want = 4.0 * systems::elliptic_k((theta0 / 2.0).sin()) * (l / g).sqrt();
            assert!((lib.period - want).abs() <= 1e-9 * want, "θ0 {theta0}: {} vs {want}", lib.period);
            assert!((lib.turning_points.1 - theta0).abs() < 1e-12);
            // dS/dE = T (central difference on the action).
            let h = 1e-5 * p.mgl;
            let ds = (libration(&p, 0.0, e + h, 0.0).unwrap().action - libration(&p, 0.0, e - h, 0.0).unwrap().action)
                / (2.0 * h);
            assert!((ds - lib.period).abs() <= 1e-5 * lib.period, "{ds} vs {}", lib.period);
        }
    }

    #[test]
    fn oscillator_action_is_two_pi_e_over_omega() {
        let mut r = SplitMix64::new(5);
        for _ in 0..100 {
            let (m, w) = (r.uniform(0.1, 5.0), r.uniform(0.1, 5.0));
            let sys = Quadratic { m: DMatrix::from_element(1, 1, m), k: DMatrix::from_element(1, 1, m * w * w) };
            let e = r.uniform(0.1, 10.0);
            let lib = libration(&sys, 0.0, e, 0.0).unwrap();
            let two_pi = 2.0 * std::f64::consts::PI;
            assert!((lib.action - two_pi * e / w).abs() <= 1e-11 * lib.action);
            assert!((lib.period - two_pi / w).abs() <= 1e-11 * lib.period);
        }
    }

    /// A bead on a hoop of radius R spinning at Ω about the vertical: equilibrium off-axis
    /// when Ω² > g/R, with cos θ* = g/(RΩ²) and ω² = Ω² sin²θ*.
    struct Hoop {
        r: f64,
        omega: f64,
        g: f64,
    }

    impl Lagrangian for Hoop {
        fn dof(&self) -> usize {
            1
        }
        fn value<S: Scalar>(&self, q: &[S], qd: &[S], _t: S) -> S {
            let s = q[0].sin();
            qd[0] * qd[0] * (0.5 * self.r * self.r)
                + s * s * (0.5 * self.r * self.r * self.omega * self.omega)
                + q[0].cos() * (self.g * self.r)
        }
    }

    #[test]
    fn a_bead_on_a_spinning_hoop_finds_its_off_axis_equilibrium() {
        let h = Hoop { r: 0.5, omega: 7.0, g: 9.81 };
        let q = equilibrium(&h, &[0.8], 0.0).unwrap();
        let c = h.g / (h.r * h.omega * h.omega);
        assert!((q[0].cos() - c).abs() < 1e-12);
        let osc = oscillations(&h, &q, 0.0).unwrap();
        let want = h.omega * h.omega * (1.0 - c * c);
        assert!((osc.omega_squared[0] - want).abs() < 1e-10 * want);
        assert!(osc.stable);
        // The bottom is now unstable.
        assert!(!oscillations(&h, &[0.0], 0.0).unwrap().stable);
    }

    /// A particle in the plane seen from a frame rotating at Ω, in a harmonic well of
    /// frequency w: `L = ½|ẋ + Ω×x|² − ½ w² |x|²`. Gyroscopic; stable for any Ω when w > 0,
    /// with frequencies |w ± Ω|.
    struct Rotating {
        omega: f64,
        w: f64,
    }

    impl Lagrangian for Rotating {
        fn dof(&self) -> usize {
            2
        }
        fn value<S: Scalar>(&self, q: &[S], qd: &[S], _t: S) -> S {
            let vx = qd[0] - q[1] * self.omega;
            let vy = qd[1] + q[0] * self.omega;
            (vx * vx + vy * vy) * 0.5 - (q[0] * q[0] + q[1] * q[1]) * (0.5 * self.w * self.w)
        }
    }

    #[test]
    fn gyroscopic_modes_come_from_the_first_order_form() {
        for (omega, w) in [(0.3, 1.0), (2.5, 1.0), (1.0, 0.4)] {
            let sys = Rotating { omega, w };
            let osc = oscillations(&sys, &[0.0, 0.0], 0.0).unwrap();
            assert!(osc.gyroscopic && osc.stable);
            let mut want = [(w - omega).powi(2), (w + omega).powi(2)];
            want.sort_by(f64::total_cmp);
            for (a, b) in osc.omega_squared.iter().zip(&want) {
                assert!((a - b).abs() < 1e-9 * (1.0 + b), "{:?} vs {want:?}", osc.omega_squared);
            }
            // The same system integrated: the energy function E = q̇·p − L is conserved.
        }
    }

    /// A bead on a sphere of radius R in Cartesian coordinates with g = (|x|² − R²)/2:
    /// moving on a great circle at speed v, λ = −m v²/R².
    struct Sphere {
        m: f64,
        r: f64,
    }

    impl Lagrangian for Sphere {
        fn dof(&self) -> usize {
            3
        }
        fn value<S: Scalar>(&self, _q: &[S], qd: &[S], _t: S) -> S {
            (qd[0] * qd[0] + qd[1] * qd[1] + qd[2] * qd[2]) * (0.5 * self.m)
        }
        fn constraint_count(&self) -> usize {
            1
        }
        fn constraint<S: Scalar>(&self, _k: usize, q: &[S], _t: S) -> S {
            (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] - self.r * self.r) * 0.5
        }
    }

    #[test]
    fn constraint_multipliers_are_reported() {
        let (m, r, v) = (2.0, 1.5, 3.0);
        let s = State { q: vec![r, 0.0, 0.0], qd: vec![0.0, v, 0.0], t: 0.0 };
        let motion = accelerations(&Sphere { m, r }, &s).unwrap();
        assert!((motion.multipliers[0] + m * v * v / (r * r)).abs() < 1e-12);
        assert!((motion.qdd[0] + v * v / r).abs() < 1e-12, "centripetal: {:?}", motion.qdd);
    }

    struct Damped {
        gamma: f64,
    }

    impl Lagrangian for Damped {
        fn dof(&self) -> usize {
            1
        }
        fn value<S: Scalar>(&self, q: &[S], qd: &[S], _t: S) -> S {
            (qd[0] * qd[0] - q[0] * q[0]) * 0.5
        }
        fn dissipation<S: Scalar>(&self, _q: &[S], qd: &[S], _t: S) -> Option<S> {
            Some(qd[0] * qd[0] * (0.5 * self.gamma))
        }
    }

    #[test]
    fn rayleigh_dissipation_adds_a_friction_force() {
        let s = State { q: vec![0.5], qd: vec![2.0], t: 0.0 };
        let a = accelerations(&Damped { gamma: 0.3 }, &s).unwrap().qdd[0];
        assert!((a - (-0.5 - 0.3 * 2.0)).abs() < 1e-14);
    }

    #[test]
    fn momenta_of_cyclic_coordinates_leak_through_constraints_and_friction() {
        // On the sphere L has no q at all, yet the constraint force changes every p_i.
        let s = State { q: vec![1.0, 0.0, 0.0], qd: vec![0.0, 1.0, 0.0], t: 0.0 };
        let sphere = Sphere { m: 1.0, r: 1.0 };
        assert_eq!(cyclic(&sphere, &s, &[]), vec![true, true, true]);
        // At (1, 0, 0) the constraint's gradient has no y or z part: the probe finds them.
        assert_eq!(momentum_leak(&sphere, &s, &[], 0), Some("a constraint depends on it"));
        assert_eq!(momentum_leak(&sphere, &s, &[], 1), None);
        let probe = State { q: vec![0.6, 0.48, 0.64], qd: vec![0.0, 0.8, -0.6], t: 0.0 };
        let probes = [probe];
        assert!((0..3).all(|i| momentum_leak(&sphere, &s, &probes, i) == Some("a constraint depends on it")));
        // A free particle with friction along x only: p_y is conserved, p_x is not.
        struct Sliding;
        impl Lagrangian for Sliding {
            fn dof(&self) -> usize {
                2
            }
            fn value<S: Scalar>(&self, _q: &[S], qd: &[S], _t: S) -> S {
                (qd[0] * qd[0] + qd[1] * qd[1]) * 0.5
            }
            fn dissipation<S: Scalar>(&self, _q: &[S], qd: &[S], _t: S) -> Option<S> {
                Some(qd[0] * qd[0] * 0.2)
            }
        }
        let s = State { q: vec![0.0, 0.0], qd: vec![1.0, 1.0], t: 0.0 };
        assert_eq!(momentum_leak(&Sliding, &s, &[], 0), Some("friction acts on it"));
        assert_eq!(momentum_leak(&Sliding, &s, &[], 1), None);
    }

    struct Degenerate;

    impl Lagrangian for Degenerate {
        fn dof(&self) -> usize {
            2
        }
        fn value<S: Scalar>(&self, q: &[S], qd: &[S], _t: S) -> S {
            (qd[0] + qd[1]) * (qd[0] + qd[1]) * 0.5 - q[0] * q[0]
        }
    }

    #[test]
    fn a_singular_mass_matrix_is_refused_with_its_condition() {
        let s = State { q: vec![0.1, 0.2], qd: vec![0.0, 0.0], t: 0.0 };
        match accelerations(&Degenerate, &s) {
            Err(CoreError::Singular { condition, .. }) => assert!(condition > MAX_CONDITION),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn polar_coordinates_far_from_the_origin_are_not_singular() {
        // M = diag(1, r²): badly scaled at r = 1e7 (condition 1e14 unscaled), not singular.
        struct Free;
        impl Lagrangian for Free {
            fn dof(&self) -> usize {
                2
            }
            fn value<S: Scalar>(&self, q: &[S], qd: &[S], _t: S) -> S {
                (qd[0] * qd[0] + q[0] * q[0] * qd[1] * qd[1]) * 0.5
            }
        }
        for r in [1e-4, 1.0, 1e7] {
            let s = State { q: vec![r, 0.3], qd: vec![0.2, 1e-3], t: 0.0 };
            let a = accelerations(&Free, &s).unwrap().qdd;
            assert!((a[0] - r * 1e-6).abs() <= 1e-12 * (r * 1e-6), "{r}: {a:?}");
            assert!((a[1] + 2.0 * 0.2 * 1e-3 / r).abs() <= 1e-12 * (0.4e-3 / r), "{r}: {a:?}");
        }
        let m = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 1e14]);
        assert!((condition_number(&m) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn cyclic_coordinates_are_found() {
        let p = DoublePendulum { m1: 1.0, m2: 1.0, l1: 1.0, l2: 1.0, g: 9.81 };
        let s = State { q: vec![0.2, 0.3], qd: vec![0.1, 0.4], t: 0.0 };
        assert_eq!(cyclic(&p, &s, &[]), vec![false, false]);
        // A free particle in polar coordinates: θ is cyclic, r is not.
        struct Central;
        impl Lagrangian for Central {
            fn dof(&self) -> usize {
                2
            }
            fn value<S: Scalar>(&self, q: &[S], qd: &[S], _t: S) -> S {
                (qd[0] * qd[0] + q[0] * q[0] * qd[1] * qd[1]) * 0.5 + q[0].recip()
            }
        }
        let s = State { q: vec![1.2, 0.3], qd: vec![0.1, 0.4], t: 0.0 };
        let probe = State { q: vec![0.7, 2.0], qd: vec![-0.3, 1.0], t: 0.0 };
        assert_eq!(cyclic(&Central, &s, &[probe]), vec![false, true]);
    }
}
