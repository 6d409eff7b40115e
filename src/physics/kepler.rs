//! Orbital elements of the Kepler problem measured from an integrated orbit (notes, ch. 7).
//!
//! The two-body problem reduces to one body of reduced mass μ in `U = −k/r` (k > 0). It starts
//! at `(r0, 0)` with velocity `(vr0, vt0)` and is integrated in the plane with
//! [`dopri5`](super::ode::dopri5) at tight tolerances. The turning points r_min and r_max are
//! zeros of ṙ (of `r·v`, which has its sign), located on the integration ([`super::events`]);
//! the period is the time between two successive perihelion passages, or for e < 1e-4, where
//! that time is ill-conditioned, the time of one revolution of the polar angle. The semi-major
//! axis and eccentricity follow from the turning points alone, `a = (r_min + r_max)/2` and
//! `e = (r_max − r_min)/(r_max + r_min)`, and the Laplace-Runge-Lenz vector
//! `A = p × L − μk r̂` is evaluated at every accepted step.
//!
//! No closed form of the Kepler problem is used, so the tests can check the numbers against
//! `a = −k/(2E)`, `e = √(1 + 2EJ²/(μk²))`, `T = 2π √(μa³/k)` and `|A| = μke`.
//!
//! Scale safety: internally lengths are in units of r0, times of `√(μ r0³/k)` and speeds of
//! the circular speed `√(k/(μ r0))`, so the integration sees μ = k = r0 = 1 whether the input
//! is in metres or astronomical units.

use super::CoreError;
use super::events::{Direction, Search, next_event};
use super::ode::{State, Tolerances, Trajectory};
use super::systems::kepler;
use std::f64::consts::PI;

/// Orbital elements, all but E and J measured on the integrated orbit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elements {
    /// Semi-major axis `(r_min + r_max)/2`.
    pub a: f64,
    /// Eccentricity `(r_max − r_min)/(r_max + r_min)`.
    pub e: f64,
    /// Time between successive perihelion passages (one revolution of the polar angle when
    /// e < 1e-4, where perihelion times are ill-conditioned).
    pub period: f64,
    pub r_min: f64,
    pub r_max: f64,
    /// Mean of |A|/(μk) over the accepted steps of one period.
    pub runge_lenz: f64,
    /// Largest `|A(t) − A(0)|/(μk)` over the integration: the change of A relative to its
    /// natural scale μk (|A| = μke), which stays meaningful for circular orbits where A → 0.
    pub runge_lenz_drift: f64,
    /// `E = ½μ(vr0² + vt0²) − k/r0`, from the initial state.
    pub energy: f64,
    /// `J = μ r0 vt0` (its sign gives the sense of rotation), from the initial state.
    pub angular_momentum: f64,
}

/// Below this radial velocity and radial-force imbalance (relative, in scaled units) the orbit
/// is treated as circular: its turning points would drown in rounding (ṙ is computed as
/// `r·v/r`, a cancellation), so r_min, r_max come from the extremes of r along one revolution
/// and the period is the time of that revolution. Both are exact to ~1e-9 in e there.
const CIRCULAR: f64 = 1e-9;

/// Below this eccentricity the period is timed by the polar angle, not by perihelion passages:
/// the integration leaves ~1e-15 of noise in ṙ, so a perihelion time is uncertain by about
/// 1e-15/e of a period, 1e-11 at this threshold.
const NEAR_CIRCULAR: f64 = 1e-4;

/// Integration tolerances in the scaled units.
const TOL: Tolerances = Tolerances { rtol: 1e-13, atol: 1e-15, max_step: f64::INFINITY, max_steps: 1_000_000 };

/// A turning point is searched for over this many circular periods of the start radius.
const MAX_PERIODS: usize = 10_000;

/// Elements of the bound Kepler orbit of a body of reduced mass `mu` in `U = −k/r` starting at
/// `(r0, 0)` with velocity `(vr0, vt0)`.
///
/// Errors: non-positive or non-finite μ, k, r0; an orbit that is not bound (E ≥ 0); a radial
/// plunge (vt0 = 0: J = 0 and the body falls into the centre). A nearly radial orbit, whose
/// perihelion is below ~1e-8 r0, gives [`CoreError::NoConvergence`] (the step size underflows).
pub fn orbit_elements(mu: f64, k: f64, r0: f64, vr0: f64, vt0: f64) -> Result<Elements, CoreError> {
    for (name, value) in [("mu", mu), ("k", k), ("r0", r0)] {
        if !(value > 0.0 && value.is_finite()) {
            return Err(CoreError::Domain(format!("{name} = {value} must be positive and finite")));
        }
    }
    if !(vr0.is_finite() && vt0.is_finite()) {
        return Err(CoreError::Domain(format!("the initial velocity ({vr0}, {vt0}) must be finite")));
    }
    let energy = 0.5 * mu * (vr0 * vr0 + vt0 * vt0) - k / r0;
    let angular_momentum = mu * r0 * vt0;
    if !(energy.is_finite() && angular_momentum.is_finite()) {
        return Err(CoreError::Domain(format!(
            "E = {energy}, J = {angular_momentum}: the parameters differ by too many orders of magnitude"
        )));
    }
    if energy >= 0.0 {
        return Err(CoreError::Domain(format!("the orbit is not bound: E = {energy} ≥ 0")));
    }
    if vt0 == 0.0 {
        return Err(CoreError::Domain(
            "vt0 = 0 is a radial plunge: J = 0 and the body falls into the centre, so the orbit has no elements".into(),
        ));
    }
    let time_unit = (mu * r0 * r0 * r0 / k).sqrt();
    let speed_unit = r0 / time_unit;
    let (vr, vt) = (vr0 / speed_unit, vt0 / speed_unit);
    if !(time_unit.is_finite() && time_unit > 0.0 && vr.is_finite() && vt.is_finite() && vt != 0.0) {
        return Err(CoreError::Domain(format!(
            "μ = {mu}, k = {k}, r0 = {r0}: the time scale √(μ r0³/k) = {time_unit} is not a usable number"
        )));
    }
    let scaled = measure(vr, vt)?;
    // A/(μk) in scaled units (μ = k = 1): (v_y J − x/r, −v_x J − y/r) with J = x v_y − y v_x.
    let lrl = |s: &State<4>| {
        let j = s[0] * s[3] - s[1] * s[2];
        let r = s[0].hypot(s[1]);
        [s[3] * j - s[0] / r, -s[2] * j - s[1] / r]
    };
    let a0 = lrl(&scaled.all.y[0]);
    let runge_lenz_drift = scaled.all.y.iter().map(|s| {
        let a = lrl(s);
        (a[0] - a0[0]).hypot(a[1] - a0[1])
    });
    let runge_lenz_drift = runge_lenz_drift.fold(0.0, f64::max);
    let samples = scaled.orbit.y.len() as f64;
    let runge_lenz = scaled.orbit.y.iter().map(lrl).map(|a| a[0].hypot(a[1])).sum::<f64>() / samples;
    let (r_min, r_max) = (scaled.r_min * r0, scaled.r_max * r0);
    Ok(Elements {
        a: 0.5 * (r_min + r_max),
        e: (scaled.r_max - scaled.r_min) / (scaled.r_max + scaled.r_min),
        period: scaled.period * time_unit,
        r_min,
        r_max,
        runge_lenz,
        runge_lenz_drift,
        energy,
        angular_momentum,
    })
}

/// Integrates the scaled orbit (μ = k = r0 = 1) from `(1, 0)` with velocity `(vr, vt)`.
fn measure(vr: f64, vt: f64) -> Result<Measured, CoreError> {
    let f = kepler(1.0, 1.0);
    let start = (0.0, [1.0, 0.0, vr, vt]);
    let search = Search { tol: TOL, chunk: 2.0 * PI, max_chunks: MAX_PERIODS };
    // One revolution: y returns to 0 moving in the sense of rotation.
    let revolution = || {
        let angle = |y: &State<4>, dy: &State<4>| (y[1], dy[1]);
        next_event(&f, &angle, start, if vt > 0.0 { Direction::Rising } else { Direction::Falling }, search)
    };
    if vr.abs() <= CIRCULAR && (vt * vt - 1.0).abs() <= CIRCULAR {
        let (turn, traj) = revolution()?;
        let radii = traj.y.iter().map(|s| s[0].hypot(s[1]));
        let r_min = radii.clone().fold(f64::INFINITY, f64::min);
        let r_max = radii.fold(0.0, f64::max);
        return Ok(Measured { r_min, r_max, period: turn.t, orbit: traj.clone(), all: traj });
    }
    // r·v has the sign of ṙ; its time derivative is v² + r·a.
    let radial = |y: &State<4>, dy: &State<4>| {
        (y[0] * y[2] + y[1] * y[3], y[2] * y[2] + y[3] * y[3] + y[0] * dy[2] + y[1] * dy[3])
    };
    let (peri, lead) = next_event(&f, &radial, start, Direction::Rising, search)?;
    let (apo, out) = next_event(&f, &radial, (peri.t, peri.y), Direction::Falling, search)?;
    let (peri2, back) = next_event(&f, &radial, (apo.t, apo.y), Direction::Rising, search)?;
    let (r_min, r_max) = (peri.y[0].hypot(peri.y[1]), apo.y[0].hypot(apo.y[1]));
    // The time of ṙ = 0 is ill-conditioned as 1/e (ṙ ∝ e), while the turning radii are not
    // (r is stationary there). For e < NEAR_CIRCULAR the period is therefore timed as one
    // revolution of the polar angle, the same number for the closed Kepler orbits.
    let period = if (r_max - r_min) / (r_max + r_min) >= NEAR_CIRCULAR { peri2.t - peri.t } else { revolution()?.0.t };
    let mut orbit = out;
    append(&mut orbit, &back);
    let mut all = lead;
    append(&mut all, &orbit);
    Ok(Measured { r_min, r_max, period, orbit, all })
}

/// What the integration measured, in scaled units.
struct Measured {
    r_min: f64,
    r_max: f64,
    period: f64,
    /// The accepted steps of one period.
    orbit: Trajectory<4>,
    /// Every accepted step from the start to the end of that period.
    all: Trajectory<4>,
}

/// Appends `next`, which starts where `traj` ends, without repeating the joint.
fn append(traj: &mut Trajectory<4>, next: &Trajectory<4>) {
    traj.t.extend_from_slice(&next.t[1..]);
    traj.y.extend_from_slice(&next.y[1..]);
    traj.rejected += next.rejected;
}

/// Binet's equation for the Kepler orbit through the perihelion (or aphelion) `rp` with the
/// sideways speed `vp`: `w = rp/r` as a function of the polar angle φ from there obeys
/// `w″ = K − w`, `K = k/(μ rp vp²)`, `w(0) = 1`, `w′(0) = 0` (Theorem 7.8 in scaled form).
fn binet(mu: f64, k: f64, rp: f64, vp: f64) -> Result<impl Fn(f64, &State<2>) -> State<2>, CoreError> {
    for (name, v) in [("μ", mu), ("k", k), ("r_p", rp), ("v_p", vp)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(CoreError::Domain(format!("{name} = {v} must be positive and finite")));
        }
    }
    let big_k = k / (mu * rp * vp * vp);
    if !big_k.is_finite() || big_k == 0.0 {
        return Err(CoreError::Domain(format!("k/(μ r_p v_p²) = {big_k} must be finite and non-zero")));
    }
    Ok(move |_: f64, w: &State<2>| [w[1], big_k - w[0]])
}

/// Tolerances for Binet's equation: w is O(1) in these units.
const BINET_TOL: Tolerances = Tolerances { rtol: 1e-13, atol: 1e-15, max_step: f64::INFINITY, max_steps: 100_000 };

/// The distance r at the polar angle `phi` (from the start) of the orbit of `binet`,
/// integrated in the angle. Err where the orbit has escaped before `phi` (w reaches 0).
pub fn radius_at_angle(mu: f64, k: f64, rp: f64, vp: f64, phi: f64) -> Result<f64, CoreError> {
    let f = binet(mu, k, rp, vp)?;
    if !phi.is_finite() || phi.abs() > 100.0 * PI {
        return Err(CoreError::Domain(format!("the angle {phi} must be finite and within 100π")));
    }
    // The orbit is symmetric about the start; integrate forward over |φ|.
    let span = phi.abs();
    if span > 0.0
        && let Ok(phi_inf) = escape_angle(mu, k, rp, vp)
        && span >= phi_inf
    {
        return Err(CoreError::Domain(format!("the orbit escapes at φ = {phi_inf} before reaching {span}")));
    }
    let w = super::crossing::state_at(&f, (0.0, [1.0, 0.0]), span, BINET_TOL)?;
    Ok(rp / w[0])
}

/// The polar angle φ∞ (from the closest approach) along which an unbound orbit recedes:
/// the first zero of w = rp/r in Binet's equation, located as an event. Err for a bound or
/// parabolic orbit (w stays positive through φ = π).
pub fn escape_angle(mu: f64, k: f64, rp: f64, vp: f64) -> Result<f64, CoreError> {
    let f = binet(mu, k, rp, vp)?;
    if vp * vp * mu * rp <= k {
        return Err(CoreError::Domain(format!(
            "v_p = {vp} is at or below the circular speed √(k/(μ r_p)): the start is not the closest approach of an escaping orbit"
        )));
    }
    let g = |w: &State<2>, dw: &State<2>| (w[0], dw[0]);
    let search = Search { tol: BINET_TOL, chunk: PI / 8.0, max_chunks: 8 };
    match next_event(&f, &g, (0.0, [1.0, 0.0]), Direction::Falling, search) {
        Ok((event, _)) if event.t < PI => Ok(event.t),
        Ok(_) | Err(CoreError::NoConvergence(_)) => Err(CoreError::Domain(format!(
            "the orbit with v_p = {vp} is bound or parabolic (v_p² ≤ 2k/(μ r_p)): it never escapes"
        ))),
        Err(e) => Err(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    /// Closed-form elements (a, e, T) of the orbit from `(r0, 0)` with velocity `(vr0, vt0)`.
    /// `e = √(1 + 2EJ²/(μk²))` is evaluated as `√((w − 1)² + (μ r0 vr0 vt0/k)²)` with
    /// `w = μ r0 vt0²/k`: the same expression expanded, free of the cancellation that makes
    /// `1 + 2EJ²/(μk²)` useless for e < 1e-8.
    fn closed_form(mu: f64, k: f64, r0: f64, vr0: f64, vt0: f64) -> (f64, f64, f64) {
        let energy = 0.5 * mu * (vr0 * vr0 + vt0 * vt0) - k / r0;
        let a = -k / (2.0 * energy);
        let e = (mu * r0 * vt0 * vt0 / k - 1.0).hypot(mu * r0 * vr0 * vt0 / k);
        (a, e, 2.0 * PI * (mu * a * a * a / k).sqrt())
    }

    /// Largest relative/absolute deviations seen, printed at the end of a test.
    #[derive(Default)]
    struct Worst {
        a: f64,
        e: f64,
        period: f64,
        lrl: f64,
        drift: f64,
    }

    impl Worst {
        /// Checks one orbit against the closed forms. Tolerances: a and T relative 1e-10, e and
        /// |A|/(μk) absolute 1e-10 (e can be ~0). The integration runs at rtol 1e-13 over at most
        /// two periods; the turning radii are stationary, so their time error does not enter.
        fn check(&mut self, mu: f64, k: f64, r0: f64, vr0: f64, vt0: f64) {
            let el = orbit_elements(mu, k, r0, vr0, vt0).unwrap();
            let energy = 0.5 * mu * (vr0 * vr0 + vt0 * vt0) - k / r0;
            let (a, e, period) = closed_form(mu, k, r0, vr0, vt0);
            let errs = [
                (el.a - a).abs() / a,
                (el.e - e).abs(),
                (el.period - period).abs() / period,
                (el.runge_lenz - e).abs(),
                el.runge_lenz_drift,
            ];
            let ctx = format!("μ {mu} k {k} r0 {r0} v ({vr0}, {vt0}) e {e}: {el:?}");
            assert!(errs[0] < 1e-10 && errs[1] < 1e-10 && errs[2] < 1e-10, "{errs:?} {ctx}");
            assert!(errs[3] < 1e-10 && errs[4] < 1e-10, "{errs:?} {ctx}");
            assert!((el.r_min - a * (1.0 - e)).abs() < 1e-10 * a && (el.r_max - a * (1.0 + e)).abs() < 1e-10 * a);
            assert_eq!((el.energy, el.angular_momentum), (energy, mu * r0 * vt0));
            for (w, x) in
                [&mut self.a, &mut self.e, &mut self.period, &mut self.lrl, &mut self.drift].into_iter().zip(errs)
            {
                *w = w.max(x);
            }
        }

        fn report(&self, what: &str) {
            println!(
                "{what}: worst Δa/a {:e}, Δe {:e}, ΔT/T {:e}, Δ|A|/(μk) {:e}, drift {:e}",
                self.a, self.e, self.period, self.lrl, self.drift
            );
        }
    }

    #[test]
    fn random_bound_orbits_match_the_closed_forms() {
        let mut r = SplitMix64::from_text("kepler-elements");
        let (mut worst, mut count) = (Worst::default(), 0);
        for _ in 0..110 {
            let (mu, k, r0) = (r.uniform(0.1, 10.0), r.uniform(0.1, 10.0), r.uniform(0.1, 10.0));
            // Speed 0.2 to 0.85 of the escape speed (a ≤ 1.8 r0, to bound the test's run time),
            // direction anywhere but within ~5° of radial.
            let speed = (2.0 * k / (mu * r0)).sqrt() * r.uniform(0.2, 0.85);
            let side = if r.next_f64() < 0.5 { 1.0 } else { -1.0 };
            let angle = side * r.uniform(0.1, PI - 0.1);
            let (vr0, vt0) = (speed * angle.cos(), speed * angle.sin());
            // e ≤ 0.99 here (e → 1 is covered separately, with its own tolerance).
            if closed_form(mu, k, r0, vr0, vt0).1 > 0.99 {
                continue;
            }
            worst.check(mu, k, r0, vr0, vt0);
            count += 1;
        }
        assert!(count > 90, "{count} orbits");
        worst.report(&format!("{count} random orbits"));
    }

    #[test]
    fn near_circular_circular_and_eccentric_orbits() {
        let mut worst = Worst::default();
        // Circular speed √(k/(μr0)), exactly and perturbed: e from 1e-8 to 1e-3, on both sides
        // of the 1e-4 switch from angle-timed to perihelion-timed periods.
        let (mu, k, r0): (f64, f64, f64) = (2.0, 3.0, 1.5);
        let vc = (k / (mu * r0)).sqrt();
        for (vr, dv) in [(0.0, 0.0), (0.0, 1e-6), (1e-8, 0.0), (0.0, -1e-8), (0.0, 1.5e-4), (1e-3, 0.0)] {
            worst.check(mu, k, r0, vr * vc, vc * (1.0 + dv));
        }
        let el = orbit_elements(mu, k, r0, 0.0, -vc).unwrap();
        assert!(el.e < 1e-9 && el.angular_momentum < 0.0);
        // e = 0.9 and 0.99 from perihelion, aphelion and r = a (vis-viva speeds).
        for e in [0.9, 0.99] {
            let rp: f64 = 1.0;
            let a = rp / (1.0 - e);
            let vp = (k / mu * (2.0 / rp - 1.0 / a)).sqrt();
            let va = (k / mu * (2.0 / (a * (1.0 + e)) - 1.0 / a)).sqrt();
            worst.check(mu, k, rp, 0.0, vp);
            worst.check(mu, k, a * (1.0 + e), 0.0, va);
            // At r = a on the same orbit, moving inwards: v² = k/(μa), J² = μka(1 − e²).
            let vt = (k * a * (1.0 - e * e) / mu).sqrt() / a;
            worst.check(mu, k, a, -(k / (mu * a) - vt * vt).sqrt(), -vt);
        }
        worst.report("circular to e = 0.99");
    }

    #[test]
    fn mars_in_kilometres_and_seconds() {
        // Notes, Example 7.2: r_p = 2.0e8 km, r_a = 2.5e8 km, so e = 0.5/4.5 = 1/9 ≈ 0.111.
        // GM_sun = 1.327e11 km³/s², per unit mass (μ = 1, k = GM). Start at perihelion with the
        // vis-viva speed; the routine must be indifferent to the 1e8 scale of the numbers.
        let (gm, rp, ra): (f64, f64, f64) = (1.327e11, 2.0e8, 2.5e8);
        let a = 0.5 * (rp + ra);
        let vp = (gm * (2.0 / rp - 1.0 / a)).sqrt();
        let el = orbit_elements(1.0, gm, rp, 0.0, vp).unwrap();
        // Tolerances: relative 1e-10, as for the scaled random orbits (scaling is exact).
        assert!((el.e - 1.0 / 9.0).abs() < 1e-10, "e = {}", el.e);
        assert!((el.r_min - rp).abs() < 1e-10 * rp && (el.r_max - ra).abs() < 1e-10 * ra, "{el:?}");
        let period = 2.0 * PI * (a * a * a / gm).sqrt();
        assert!((el.period - period).abs() < 1e-10 * period, "{} vs {period}", el.period);
        println!("Mars: e = {}, period = {:.6} years", el.e, el.period / (365.25 * 86400.0));
        // The same orbit in metres and kg-scale μ gives the same e and period.
        let si = orbit_elements(6.4e23, 6.4e23 * gm * 1e9, rp * 1e3, 0.0, vp * 1e3).unwrap();
        assert!((si.e - el.e).abs() < 1e-12 && (si.period - el.period).abs() < 1e-10 * period);
    }

    #[test]
    fn unbound_plunging_and_bad_input_are_errors() {
        let escape = 2f64.sqrt();
        let err = orbit_elements(1.0, 1.0, 1.0, 0.0, escape).unwrap_err();
        assert!(err.to_string().contains("not bound: E ="), "{err}");
        assert!(orbit_elements(1.0, 1.0, 1.0, 1.0, 1.0).unwrap_err().to_string().contains("not bound"));
        assert!(orbit_elements(1.0, 1.0, 1.0, 0.5, 0.0).unwrap_err().to_string().contains("radial plunge"));
        let domain = |res: Result<Elements, CoreError>| matches!(res, Err(CoreError::Domain(_)));
        assert!(domain(orbit_elements(0.0, 1.0, 1.0, 0.0, 1.0)));
        assert!(domain(orbit_elements(1.0, -1.0, 1.0, 0.0, 1.0)));
        assert!(domain(orbit_elements(1.0, 1.0, f64::NAN, 0.0, 1.0)));
        assert!(domain(orbit_elements(1.0, 1.0, 1.0, f64::INFINITY, 1.0)));
        assert!(domain(orbit_elements(1e-300, 1e300, 1e-300, 0.0, 1.0)));
        // Nearly radial (e = 1 − 1e-24, r_min ~ 1e-24 r0): the step size underflows at the
        // perihelion, and that is reported rather than a wrong number or a panic.
        let res = orbit_elements(1.0, 1.0, 1.0, 0.0, 1e-12);
        assert!(matches!(res, Err(CoreError::NoConvergence(_))), "{res:?}");
    }

    #[test]
    fn binet_gives_the_conic_and_the_escape_angle() {
        let mut r = crate::rng::SplitMix64::from_text("binet");
        for _ in 0..200 {
            let (mu, k, rp) = (r.uniform(0.5, 3.0), r.uniform(0.5, 3.0), r.uniform(0.5, 3.0));
            // From the circular speed up to three times the escape speed.
            let vc = (k / (mu * rp)).sqrt();
            let vp = vc * r.uniform(1.01, 4.0);
            let e = mu * rp * vp * vp / k - 1.0;
            let p = rp * (1.0 + e);
            let phi_max = if e > 1.0 { (-1.0 / e).acos() * 0.97 } else { 3.0 * PI };
            let phi = r.uniform(-phi_max, phi_max);
            let want = p / (1.0 + e * phi.cos());
            let got = radius_at_angle(mu, k, rp, vp, phi).unwrap();
            assert!((got - want).abs() <= 1e-10 * want, "e = {e}, φ = {phi}: {got} vs {want}");
            if e > 1.0 {
                let got = escape_angle(mu, k, rp, vp).unwrap();
                assert!((got - (-1.0 / e).acos()).abs() <= 1e-12, "e = {e}: {got}");
            } else {
                assert!(escape_angle(mu, k, rp, vp).is_err(), "e = {e} is bound");
            }
        }
        // e = √2: the asymptote at 3π/4 (Exercise 7.4).
        let vp = (1.0 + 2f64.sqrt()).sqrt();
        assert!((escape_angle(1.0, 1.0, 1.0, vp).unwrap() - 0.75 * PI).abs() < 1e-13);
        assert!(radius_at_angle(1.0, 1.0, 1.0, vp, 2.5).is_err());
        assert!(escape_angle(1.0, 1.0, 1.0, 0.9).is_err());
    }
}
