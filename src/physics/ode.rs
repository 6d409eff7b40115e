//! Integrators for the dynamics behind the plots.
//!
//! - [`dopri5`]: the Dormand-Prince 5(4) embedded pair with error control, for general ODEs.
//! - [`leapfrog`] (velocity Verlet) and [`yoshida4`] (its 4th-order composition), symplectic
//!   for separable Hamiltonians `H = p²/2 + V(q)`: their energy error stays bounded.
//! - [`implicit_midpoint`]: the 2nd-order Gauss method; it conserves every quadratic
//!   invariant, so for the free rigid body both energy and |J|² are kept to the tolerance
//!   of its fixed-point solve.
//!
//! Written here rather than taken from a crate: each is a few dozen lines, the candidates
//! have one maintainer or known coefficient bugs (see shared/stack.md), and the tests below
//! measure each method's order and long-time behaviour directly.

use super::CoreError;
use crate::numbers::short;

/// A state vector of fixed dimension.
pub type State<const N: usize> = [f64; N];

fn axpy<const N: usize>(y: &State<N>, h: f64, k: &State<N>) -> State<N> {
    std::array::from_fn(|i| y[i] + h * k[i])
}

/// Tolerances and limits for [`dopri5`].
#[derive(Debug, Clone, Copy)]
pub struct Tolerances {
    pub rtol: f64,
    pub atol: f64,
    /// Largest step; also the spacing of recorded points when positive.
    pub max_step: f64,
    pub max_steps: usize,
}

impl Default for Tolerances {
    /// Mechanics needs tight defaults (scipy's 1e-3 drifts visibly): 1e-10 relative.
    fn default() -> Self {
        Self { rtol: 1e-10, atol: 1e-12, max_step: f64::INFINITY, max_steps: 1_000_000 }
    }
}

/// Accepted steps of an integration.
#[derive(Debug, Clone)]
pub struct Trajectory<const N: usize> {
    pub t: Vec<f64>,
    pub y: Vec<State<N>>,
    pub rejected: usize,
}

// Dormand-Prince 5(4) coefficients (Hairer, Nørsett, Wanner, Table 5.2).
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
const B5: [f64; 7] = [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0];
const B4: [f64; 7] =
    [5179.0 / 57600.0, 0.0, 7571.0 / 16695.0, 393.0 / 640.0, -92097.0 / 339200.0, 187.0 / 2100.0, 1.0 / 40.0];

/// Integrates `y′ = f(t, y)` from `t0` to `t1` with adaptive Dormand-Prince 5(4) steps.
pub fn dopri5<const N: usize>(
    f: impl Fn(f64, &State<N>) -> State<N>,
    t0: f64,
    y0: State<N>,
    t1: f64,
    tol: Tolerances,
) -> Result<Trajectory<N>, CoreError> {
    match run_dopri5(f, t0, y0, t1, tol, None) {
        (traj, None) => Ok(traj),
        (_, Some(e)) => Err(e),
    }
}

/// [`dopri5`] for a long integration someone waits for. `keep_going(t)` is called after
/// every accepted step with the time reached; `false` stops with [`CoreError::Stopped`]
/// (how a caller cancels or shows progress, without the core knowing of threads or
/// clocks). The step budget `tol.max_steps` is enforced by projection: once the steps so
/// far plus the remaining time at the recent pace would exceed it, the integration stops
/// with [`CoreError::TooManySteps`] at once, rather than after spending the whole budget
/// (a stiff system or a collapse shows in the step size long before). Returns the
/// trajectory reached and, when it stopped early, why.
pub fn dopri5_watched<const N: usize>(
    f: impl Fn(f64, &State<N>) -> State<N>,
    t0: f64,
    y0: State<N>,
    t1: f64,
    tol: Tolerances,
    keep_going: &mut dyn FnMut(f64) -> bool,
) -> (Trajectory<N>, Option<CoreError>) {
    run_dopri5(f, t0, y0, t1, tol, Some(keep_going))
}

/// The pace over the last `window` accepted steps (time per step): a passage through a
/// pericentre does not look like a collapse, a collapse does not hide behind an early
/// stretch of long steps.
struct Pace {
    times: Vec<f64>,
    window: usize,
    next: usize,
}

impl Pace {
    /// A window of 1% of the budget (100 to 10 000 steps): decided within a percent of it.
    fn new(budget: usize) -> Self {
        let window = (budget / 100).clamp(100, 10_000);
        Self { times: Vec::with_capacity(window), window, next: 0 }
    }

    /// Records the time of an accepted step; the time per step over the window once full.
    fn record(&mut self, t: f64) -> Option<f64> {
        let cap = self.window;
        if self.times.len() < cap {
            self.times.push(t);
            return None;
        }
        let oldest = std::mem::replace(&mut self.times[self.next], t);
        self.next = (self.next + 1) % cap;
        Some((t - oldest).abs() / cap as f64)
    }
}

fn run_dopri5<const N: usize>(
    f: impl Fn(f64, &State<N>) -> State<N>,
    t0: f64,
    y0: State<N>,
    t1: f64,
    tol: Tolerances,
    mut watch: Option<&mut dyn FnMut(f64) -> bool>,
) -> (Trajectory<N>, Option<CoreError>) {
    let span = t1 - t0;
    let mut out = Trajectory { t: vec![t0], y: vec![y0], rejected: 0 };
    if !span.is_finite() || y0.iter().any(|x| !x.is_finite()) {
        return (out, Some(CoreError::Domain("the time span and the initial state must be finite".into())));
    }
    let dir = if span >= 0.0 { 1.0 } else { -1.0 };
    if span == 0.0 {
        return (out, None);
    }
    let (mut t, mut y) = (t0, y0);
    let mut h = (span.abs() * 1e-3).min(tol.max_step) * dir;
    // Below this a step no longer moves t: relative to t, or to the span when it is short
    // (an integration over 1e-300 takes steps of 1e-303).
    let floor = |t: f64| 1e-14 * t.abs().max(span.abs().min(1.0));
    let mut pace = Pace::new(tol.max_steps);
    let mut k1 = f(t, &y);
    for _ in 0..tol.max_steps {
        if (t1 - t) * dir <= 0.0 {
            return (out, None);
        }
        if (t + h - t1) * dir > 0.0 {
            h = t1 - t;
        }
        let mut k = [[0.0; N]; 7];
        k[0] = k1;
        for s in 1..7 {
            let mut ys = y;
            for (j, kj) in k.iter().enumerate().take(s) {
                ys = axpy(&ys, h * A[s][j], kj);
            }
            k[s] = f(t + C[s] * h, &ys);
        }
        let mut y5 = y;
        let mut err: f64 = 0.0;
        for i in 0..N {
            let (mut d5, mut d4) = (0.0, 0.0);
            for s in 0..7 {
                d5 += B5[s] * k[s][i];
                d4 += B4[s] * k[s][i];
            }
            y5[i] = y[i] + h * d5;
            let sc = tol.atol + tol.rtol * y[i].abs().max(y5[i].abs());
            err = err.max((h * (d5 - d4) / sc).abs());
        }
        // f64::max skips a NaN, so a NaN derivative is caught on the new state itself.
        if !err.is_finite() || y5.iter().any(|v| !v.is_finite()) {
            return (out, Some(CoreError::NotFinite { what: "the solution".into(), t }));
        }
        if err <= 1.0 {
            t += h;
            y = y5;
            k1 = k[6]; // first-same-as-last
            out.t.push(t);
            out.y.push(y);
            if let Some(keep_going) = watch.as_mut() {
                if !keep_going(t) {
                    return (out, Some(CoreError::Stopped));
                }
                let steps = out.t.len() - 1;
                if let Some(per_step) = pace.record(t) {
                    let needed = steps as f64 + (t1 - t).abs() / per_step;
                    if needed > tol.max_steps as f64 && (t1 - t) * dir > 0.0 {
                        return (out, Some(CoreError::TooManySteps { t, h: per_step, needed, budget: tol.max_steps }));
                    }
                }
            }
        } else {
            out.rejected += 1;
        }
        // Step-size control with safety factor 0.9, growth limited to [0.2, 5].
        let factor = if err == 0.0 { 5.0 } else { (0.9 * err.powf(-0.2)).clamp(0.2, 5.0) };
        h = (h * factor).abs().min(tol.max_step) * dir;
        if h.abs() < floor(t) {
            return (out, Some(CoreError::NoConvergence(format!("step size underflow at t = {}", short(t)))));
        }
    }
    (out, Some(CoreError::NoConvergence(format!("more than {} steps", tol.max_steps))))
}

/// One velocity-Verlet step for `q̈ = a(q)` (unit mass): kick, drift, kick.
pub fn leapfrog_step<const N: usize>(
    accel: &impl Fn(&State<N>) -> State<N>,
    q: &mut State<N>,
    p: &mut State<N>,
    h: f64,
) {
    let a = accel(q);
    *p = axpy(p, 0.5 * h, &a);
    *q = axpy(q, h, p);
    let a = accel(q);
    *p = axpy(p, 0.5 * h, &a);
}

/// Runs `n` fixed steps of a splitting method `step(accel, q, p, h)`; returns every state
/// (n + 1 of them). Generic over the step so it inlines.
fn run_fixed<const N: usize, A: Fn(&State<N>) -> State<N>>(
    step: impl Fn(&A, &mut State<N>, &mut State<N>, f64),
    accel: A,
    (q0, p0): (State<N>, State<N>),
    h: f64,
    n: usize,
) -> Vec<(State<N>, State<N>)> {
    let (mut q, mut p) = (q0, p0);
    let mut out = Vec::with_capacity(n + 1);
    out.push((q, p));
    for _ in 0..n {
        step(&accel, &mut q, &mut p, h);
        out.push((q, p));
    }
    out
}

/// Fixed-step velocity Verlet: `n` steps of size `h`; returns every state (n + 1 of them).
pub fn leapfrog<const N: usize>(
    accel: impl Fn(&State<N>) -> State<N>,
    q0: State<N>,
    p0: State<N>,
    h: f64,
    n: usize,
) -> Vec<(State<N>, State<N>)> {
    run_fixed(leapfrog_step, accel, (q0, p0), h, n)
}

/// Yoshida's 4th-order composition of three leapfrog steps (w1, w0, w1).
pub fn yoshida4_step<const N: usize>(
    accel: &impl Fn(&State<N>) -> State<N>,
    q: &mut State<N>,
    p: &mut State<N>,
    h: f64,
) {
    let cbrt2 = 2f64.cbrt();
    let w1 = 1.0 / (2.0 - cbrt2);
    let w0 = -cbrt2 * w1;
    leapfrog_step(accel, q, p, w1 * h);
    leapfrog_step(accel, q, p, w0 * h);
    leapfrog_step(accel, q, p, w1 * h);
}

/// Fixed-step Yoshida-4: `n` steps of size `h`; returns every state.
pub fn yoshida4<const N: usize>(
    accel: impl Fn(&State<N>) -> State<N>,
    q0: State<N>,
    p0: State<N>,
    h: f64,
    n: usize,
) -> Vec<(State<N>, State<N>)> {
    run_fixed(yoshida4_step, accel, (q0, p0), h, n)
}

/// One implicit-midpoint step `y₁ = y₀ + h f((y₀ + y₁)/2)`, solved by fixed-point iteration
/// to machine precision (converges for h‖∂f/∂y‖ < 1).
pub fn implicit_midpoint_step<const N: usize>(
    f: &impl Fn(&State<N>) -> State<N>,
    y: &State<N>,
    h: f64,
) -> Result<State<N>, CoreError> {
    let mut y1 = axpy(y, h, &f(y));
    for _ in 0..100 {
        let mid: State<N> = std::array::from_fn(|i| 0.5 * (y[i] + y1[i]));
        let next = axpy(y, h, &f(&mid));
        let change = (0..N).map(|i| (next[i] - y1[i]).abs()).fold(0.0, f64::max);
        let scale = next.iter().map(|x| x.abs()).fold(1e-300, f64::max);
        y1 = next;
        if change <= 4.0 * f64::EPSILON * scale {
            return Ok(y1);
        }
    }
    Err(CoreError::NoConvergence("implicit midpoint iteration; take a smaller step".into()))
}

/// Fixed-step implicit midpoint: `n` steps of size `h`; returns every state.
pub fn implicit_midpoint<const N: usize>(
    f: impl Fn(&State<N>) -> State<N>,
    y0: State<N>,
    h: f64,
    n: usize,
) -> Result<Vec<State<N>>, CoreError> {
    let mut out = Vec::with_capacity(n + 1);
    out.push(y0);
    let mut y = y0;
    for _ in 0..n {
        y = implicit_midpoint_step(&f, &y, h)?;
        out.push(y);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::rigid_body::{Moments, euler_rhs, invariants};

    fn pendulum_energy(q: f64, p: f64) -> f64 {
        0.5 * p * p - q.cos()
    }

    #[test]
    fn dopri5_refuses_a_derivative_that_turns_nan() {
        // Finite for t < 0.5, NaN after: the step that meets it must fail, not be accepted.
        let f = |t: f64, y: &State<2>| if t < 0.5 { [y[1], -y[0]] } else { [f64::NAN, -y[0]] };
        let err = dopri5(f, 0.0, [1.0, 0.0], 2.0, Tolerances::default()).unwrap_err();
        assert!(err.to_string().contains("not finite"), "{err}");
    }

    #[test]
    fn dopri5_is_accurate_and_fifth_order() {
        // y′ = y + t, y(0) = 1: y = 2eᵗ − t − 1.
        let exact = |t: f64| 2.0 * t.exp() - t - 1.0;
        let sol = dopri5(|t, y: &State<1>| [y[0] + t], 0.0, [1.0], 2.0, Tolerances::default()).unwrap();
        let end = *sol.y.last().unwrap();
        assert!((end[0] - exact(2.0)).abs() / exact(2.0) < 1e-9, "{}", end[0]);
        assert_eq!(*sol.t.last().unwrap(), 2.0);
        // Order: with the tolerance loosened 10⁵× the step grows about 10 times (10⁵ ^ 1/5).
        let steps = |rtol: f64| {
            let tol = Tolerances { rtol, atol: rtol * 1e-2, ..Tolerances::default() };
            dopri5(|t, y: &State<1>| [y[0] + t], 0.0, [1.0], 2.0, tol).unwrap().t.len() as f64
        };
        let ratio = steps(1e-11) / steps(1e-6);
        assert!((6.0..16.0).contains(&ratio), "step ratio {ratio}");
        // Harmonic oscillator over 10 periods: the orbit closes.
        let tp = 2.0 * std::f64::consts::PI;
        let sol = dopri5(|_, y: &State<2>| [y[1], -y[0]], 0.0, [1.0, 0.0], 10.0 * tp, Tolerances::default()).unwrap();
        let e = sol.y.last().unwrap();
        assert!((e[0] - 1.0).abs() < 1e-8 && e[1].abs() < 1e-8, "{e:?}");
        assert!(dopri5(|_, y: &State<1>| [y[0] * y[0]], 0.0, [1.0], 2.0, Tolerances::default()).is_err());
    }

    /// Max energy error of the pendulum from q0 = 2 over `periods` periods, h = T/steps.
    /// One step of a method for the 1-D pendulum (accel, q, p, h).
    type Step = fn(&dyn Fn(&State<1>) -> State<1>, &mut State<1>, &mut State<1>, f64);

    fn energy_error(method: Step, steps: usize, periods: usize) -> (f64, f64) {
        let accel = |q: &State<1>| [-q[0].sin()];
        let (mut q, mut p) = ([2.0], [0.0]);
        let e0 = pendulum_energy(2.0, 0.0);
        let period = 4.0 * crate::physics::systems::elliptic_k(1f64.sin()); // q0 = 2: 4K(sin 1) ≈ 8.35
        let h = period / steps as f64;
        let (mut first, mut last) = (0.0f64, 0.0f64);
        let n = steps * periods;
        for i in 0..n {
            method(&accel, &mut q, &mut p, h);
            let err = (pendulum_energy(q[0], p[0]) - e0).abs() / e0.abs();
            if i < n / 10 {
                first = first.max(err);
            } else if i >= n - n / 10 {
                last = last.max(err);
            }
        }
        (first, last)
    }

    fn lf(a: &dyn Fn(&State<1>) -> State<1>, q: &mut State<1>, p: &mut State<1>, h: f64) {
        leapfrog_step(&a, q, p, h);
    }
    fn y4(a: &dyn Fn(&State<1>) -> State<1>, q: &mut State<1>, p: &mut State<1>, h: f64) {
        yoshida4_step(&a, q, p, h);
    }

    #[test]
    fn symplectic_methods_have_their_order_and_no_drift() {
        // Order from halving h: leapfrog errors fall ~4×, Yoshida-4 ~16×.
        let (l1, _) = energy_error(lf, 64, 20);
        let (l2, _) = energy_error(lf, 128, 20);
        assert!((3.0..5.5).contains(&(l1 / l2)), "leapfrog ratio {}", l1 / l2);
        let (y1, _) = energy_error(y4, 64, 20);
        let (y2, _) = energy_error(y4, 128, 20);
        assert!((10.0..24.0).contains(&(y1 / y2)), "yoshida ratio {}", y1 / y2);
        // 10⁴ periods: the error in the last tenth is no larger than in the first tenth (no
        // secular drift), up to a small factor for the phase of the sampling.
        for m in [lf as Step, y4 as Step] {
            let (first, last) = energy_error(m, 64, 10_000);
            println!("max |ΔE/E| over the first and last 1000 of 10⁴ periods: {first:e} {last:e}");
            assert!(last <= 1.5 * first, "first {first}, last {last}");
            assert!(last < 2e-2);
        }
    }

    #[test]
    fn rk_drifts_where_symplectic_does_not() {
        // The contrast the notes describe: dopri5 with a loose tolerance drifts in energy.
        let tol = Tolerances { rtol: 1e-4, atol: 1e-6, ..Tolerances::default() };
        let sol = dopri5(|_, y: &State<2>| [y[1], -y[0].sin()], 0.0, [2.0, 0.0], 2000.0, tol).unwrap();
        let e0 = pendulum_energy(2.0, 0.0);
        let err_at = |i: usize| (pendulum_energy(sol.y[i][0], sol.y[i][1]) - e0).abs();
        let n = sol.y.len();
        assert!(err_at(n - 1) > 5.0 * err_at(n / 20).max(1e-12), "RK45 energy error should grow");
    }

    #[test]
    fn implicit_midpoint_keeps_both_rigid_body_invariants() {
        let m = Moments([1.0, 2.0, 3.0]);
        let w0 = [0.01, 1.0, 0.01]; // near the unstable middle axis: it flips repeatedly
        let (e0, j0) = invariants(m, w0);
        let traj = implicit_midpoint(|w: &State<3>| euler_rhs(m, *w), w0, 0.01, 100_000).unwrap();
        let mut flips = 0;
        let mut max_de: f64 = 0.0;
        let mut max_dj: f64 = 0.0;
        for w in traj.windows(2) {
            if w[0][1].signum() != w[1][1].signum() {
                flips += 1;
            }
            let (e, j) = invariants(m, w[1]);
            max_de = max_de.max((e - e0).abs() / e0);
            max_dj = max_dj.max((j - j0).abs() / j0);
        }
        assert!(flips >= 10, "{flips} flips");
        println!("{flips} flips, max relative ΔE {max_de:e}, ΔJ² {max_dj:e} over 10⁵ steps");
        assert!(max_de < 1e-12 && max_dj < 1e-12, "ΔE {max_de:e}, ΔJ² {max_dj:e}");
    }
}
