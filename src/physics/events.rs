//! Event location on [`dopri5`] integrations: the first time a scalar function of the state
//! changes sign in a given direction, refined to the integrator's own accuracy.
//!
//! Turning points of an orbit (ṙ = 0), perihelion passages and completed revolutions are all
//! zeros of a function `g` of the state. [`dopri5`] has no dense output, so a zero is first
//! bracketed between two accepted steps and then refined by a safeguarded Newton iteration in
//! time, each iterate integrating afresh from the start of the bracket. The state at the event
//! is therefore as accurate as any accepted step; an interpolant between steps would lose
//! accuracy exactly where the orbit turns. Quantities carried as extra components of the
//! state (time integrals, for instance) come out at the event time with the same accuracy.

use super::CoreError;
use super::ode::{State, Tolerances, Trajectory, dopri5};

/// Which sign changes of the event function count as events.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// From negative to zero or positive.
    Rising,
    /// From positive to zero or negative.
    Falling,
}

impl Direction {
    /// The other direction.
    pub fn reversed(self) -> Self {
        match self {
            Direction::Rising => Direction::Falling,
            Direction::Falling => Direction::Rising,
        }
    }

    fn crossed(self, before: f64, after: f64) -> bool {
        match self {
            Direction::Rising => before < 0.0 && after >= 0.0,
            Direction::Falling => before > 0.0 && after <= 0.0,
        }
    }
}

/// Integration settings and the search limit for [`next_event`].
#[derive(Debug, Clone, Copy)]
pub struct Search {
    pub tol: Tolerances,
    /// Length of each integration piece; the search gives up after `max_chunks` of them.
    pub chunk: f64,
    pub max_chunks: usize,
}

/// A located event: the time and the state there.
#[derive(Debug, Clone, Copy)]
pub struct Event<const N: usize> {
    pub t: f64,
    pub y: State<N>,
}

/// Newton iterations allowed when refining one event (bisection fallback included).
const MAX_REFINE: usize = 100;

/// Integrates `y′ = f(t, y)` forward from `start` until `g` changes sign in `direction`.
///
/// `g(y, y′)` returns the event function and its time derivative along the flow (`y′` is
/// `f(t, y)`, passed in so the derivative costs no extra evaluation). A zero of `g` at the
/// start does not count, and sign changes in the other direction are skipped, so a search can
/// be restarted from the previous event. Returns the event and the accepted steps from the
/// start up to it, the event itself being the last point.
pub fn next_event<const N: usize>(
    f: &impl Fn(f64, &State<N>) -> State<N>,
    g: &impl Fn(&State<N>, &State<N>) -> (f64, f64),
    start: (f64, State<N>),
    direction: Direction,
    search: Search,
) -> Result<(Event<N>, Trajectory<N>), CoreError> {
    if !(search.chunk > 0.0 && search.chunk.is_finite()) {
        return Err(CoreError::Domain(format!("the search chunk = {} must be positive", search.chunk)));
    }
    let value = |t: f64, y: &State<N>| g(y, &f(t, y)).0;
    let (mut t, mut y) = start;
    let mut out = Trajectory { t: vec![t], y: vec![y], rejected: 0 };
    let mut g_prev = value(t, &y);
    if !g_prev.is_finite() {
        return Err(CoreError::Domain(format!("the event function is not finite at the start, t = {t}")));
    }
    for _ in 0..search.max_chunks {
        let piece = dopri5(f, t, y, t + search.chunk, search.tol)?;
        out.rejected += piece.rejected;
        for i in 1..piece.t.len() {
            let g_here = value(piece.t[i], &piece.y[i]);
            if !g_here.is_finite() {
                // dopri5's error norm skips NaN, so a state gone bad is caught here.
                return Err(CoreError::Domain(format!("the state is not finite at t = {}", piece.t[i])));
            }
            if direction.crossed(g_prev, g_here) {
                let bracket = ((piece.t[i - 1], piece.y[i - 1], g_prev), (piece.t[i], g_here));
                let event = refine(f, g, bracket, search.tol)?;
                out.t.push(event.t);
                out.y.push(event.y);
                return Ok((event, out));
            }
            out.t.push(piece.t[i]);
            out.y.push(piece.y[i]);
            g_prev = g_here;
        }
        t = piece.t[piece.t.len() - 1];
        y = piece.y[piece.y.len() - 1];
    }
    Err(CoreError::NoConvergence(format!(
        "no event within {} time units of t = {}",
        search.chunk * search.max_chunks as f64,
        start.0
    )))
}

/// Refines a zero of `g` bracketed by `(ta, ya)`, where `g = ga ≠ 0`, and `tb`, where `g = gb`
/// has the other sign or is zero.
fn refine<const N: usize>(
    f: &impl Fn(f64, &State<N>) -> State<N>,
    g: &impl Fn(&State<N>, &State<N>) -> (f64, f64),
    ((ta, ya, ga), (tb, gb)): ((f64, State<N>, f64), (f64, f64)),
    tol: Tolerances,
) -> Result<Event<N>, CoreError> {
    // `lo` keeps the sign of ga, `hi` the other sign (or zero). Start from the secant.
    let (mut lo, mut hi) = (ta, tb);
    let mut t = ta + (tb - ta) * ga / (ga - gb);
    for _ in 0..MAX_REFINE {
        let y = advance(f, ta, ya, t, tol)?;
        let (gt, dg) = g(&y, &f(t, &y));
        if gt == 0.0 {
            return Ok(Event { t, y });
        }
        if gt.signum() == ga.signum() {
            lo = t;
        } else {
            hi = t;
        }
        let (left, right) = (lo.min(hi), lo.max(hi));
        let newton = t - gt / dg;
        // Newton's step unless it leaves the bracket (or dg = 0 made it NaN): then bisect.
        let next = if newton > left && newton < right { newton } else { 0.5 * (left + right) };
        let resolution = 4.0 * f64::EPSILON * t.abs().max(tb - ta);
        if (next - t).abs() <= resolution || right - left <= resolution {
            return Ok(Event { t, y });
        }
        t = next;
    }
    Err(CoreError::NoConvergence(format!("locating an event in [{ta}, {tb}]")))
}

/// The state at `t` starting from `(t0, y0)`; spans too short for [`dopri5`]'s step control
/// (which refuses steps below ~1e-14·|t|) take one classical Runge-Kutta step, whose error
/// O(Δt⁵) is then far below rounding.
fn advance<const N: usize>(
    f: &impl Fn(f64, &State<N>) -> State<N>,
    t0: f64,
    y0: State<N>,
    t: f64,
    tol: Tolerances,
) -> Result<State<N>, CoreError> {
    let h = t - t0;
    if h == 0.0 {
        return Ok(y0);
    }
    if h.abs() > 1e-8 * t0.abs().max(1.0) {
        let sol = dopri5(f, t0, y0, t, tol)?;
        return Ok(sol.y[sol.y.len() - 1]);
    }
    let shifted = |y: &State<N>, k: &State<N>, c: f64| -> State<N> { std::array::from_fn(|i| y[i] + c * h * k[i]) };
    let k1 = f(t0, &y0);
    let k2 = f(t0 + 0.5 * h, &shifted(&y0, &k1, 0.5));
    let k3 = f(t0 + 0.5 * h, &shifted(&y0, &k2, 0.5));
    let k4 = f(t, &shifted(&y0, &k3, 1.0));
    Ok(std::array::from_fn(|i| y0[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn search() -> Search {
        Search { tol: Tolerances::default(), chunk: 1.0, max_chunks: 100 }
    }

    #[test]
    fn finds_the_zeros_of_a_harmonic_oscillator_in_order() {
        // x = cos t: x rises through 0 at 3π/2 and falls through 0 at π/2 (and 5π/2).
        let f = |_: f64, y: &State<2>| [y[1], -y[0]];
        let g = |y: &State<2>, dy: &State<2>| (y[0], dy[0]);
        let (rise, traj) = next_event(&f, &g, (0.0, [1.0, 0.0]), Direction::Rising, search()).unwrap();
        // Tolerance 1e-10: the event time inherits the phase error of the integration at the
        // default rtol 1e-10 (measured 2.4e-12); the root itself is found to rounding.
        assert!((rise.t - 1.5 * PI).abs() < 1e-10, "{}", rise.t - 1.5 * PI);
        assert!(rise.y[0].abs() < 1e-14 && (rise.y[1] - 1.0).abs() < 1e-10);
        assert_eq!(*traj.t.last().unwrap(), rise.t);
        assert!(traj.t.windows(2).all(|w| w[1] > w[0]));
        // Restarting from the event skips its own zero and finds the next falling one.
        let (fall, _) = next_event(&f, &g, (rise.t, rise.y), Direction::Falling, search()).unwrap();
        assert!((fall.t - 2.5 * PI).abs() < 1e-10, "{}", fall.t - 2.5 * PI);
    }

    #[test]
    fn reports_a_missing_event_and_a_bad_chunk() {
        let f = |_: f64, y: &State<1>| [-y[0]];
        let g = |y: &State<1>, dy: &State<1>| (y[0], dy[0]);
        let s = Search { max_chunks: 3, ..search() };
        assert!(matches!(next_event(&f, &g, (0.0, [1.0]), Direction::Falling, s), Err(CoreError::NoConvergence(_))));
        let s = Search { chunk: f64::NAN, ..search() };
        assert!(matches!(next_event(&f, &g, (0.0, [1.0]), Direction::Falling, s), Err(CoreError::Domain(_))));
    }
}
