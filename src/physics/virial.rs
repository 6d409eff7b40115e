//! Time averages of the kinetic and potential energy along a bound orbit in a central
//! power-law potential `U(r) = k rⁿ`, the numbers behind the virial theorem `2⟨T⟩ = n⟨U⟩`
//! (notes, chapter 6, where it reads `m⟨T⟩ = n⟨U⟩` with m = 2 the degree of T, not a mass).
//!
//! The particle (mass m) starts at distance r0 with a tangential velocity v0, so its angular
//! momentum `J = m r0 v0` is conserved and the radius obeys `m r̈ = J²/(m r³) − n k r^(n−1)`.
//! The integrals `∫T dt` and `∫U dt`, with `T = ½mṙ² + J²/(2mr²)`, ride along as two extra
//! components of the state, so they carry the same accuracy as the orbit. The average runs
//! from the start, a radial turning point since ṙ(0) = 0, to a later turning point of the same
//! kind, located by root-finding on ṙ ([`super::events`]).
//!
//! Why whole radial periods give the exact time average: T and U depend on (r, ṙ) only, and
//! (r, ṙ) is periodic with the radial period even when the orbit itself does not close (the
//! apsides advance by an angle that is in general not a rational multiple of 2π). So over any
//! whole number of radial periods the average of T or U equals its long-time limit
//! `lim 1/t ∫₀ᵗ F dt`; no truncation error enters, only integration error. (The virial
//! `G = p·q = m r ṙ` vanishes at every turning point, so `∫(2T − nU) dt = ΔG = 0` there too.)
//! Averaging over an arbitrary span instead would leave an error of order period/span.
//!
//! Internally lengths are in units of r0, speeds of |v0| and energies of m v0², so every
//! integrated number is O(1) whatever the physical scale.

use super::CoreError;
use super::events::{Direction, Search, next_event};
use super::ode::{State, Tolerances, dopri5};
use std::f64::consts::PI;

/// Time averages along the orbit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Averages {
    /// ⟨T⟩.
    pub kinetic: f64,
    /// ⟨U⟩.
    pub potential: f64,
    /// ⟨T⟩ + ⟨U⟩ (a check: it equals the initial energy to integration accuracy).
    pub energy: f64,
    /// Whole radial periods averaged over; 0 for a circular orbit, whose radius never turns
    /// (it is then averaged over whole revolutions).
    pub radial_periods: usize,
}

/// Below this relative radial-force imbalance at the start, `|r̈(0)| r0 / v0²`, the orbit is
/// treated as circular: T and U then vary along it by about that much over (n + 2), so any
/// averaging span is exact to ~1e-12, while a radial oscillation that small would drown in
/// rounding.
const CIRCULAR: f64 = 1e-12;

/// Integration tolerances in the scaled units (all components O(1) there).
const TOL: Tolerances = Tolerances { rtol: 1e-13, atol: 1e-15, max_step: f64::INFINITY, max_steps: 1_000_000 };

/// The search for a turning point goes on for this many initial revolutions (2π each in
/// scaled units) before it reports non-convergence.
const MAX_REVOLUTIONS: usize = 2000;

/// Most radial periods one call averages over (the average is already exact over one).
pub const MAX_PERIODS: usize = 1000;

/// ⟨T⟩ and ⟨U⟩ over one radial period of the orbit in `U = k rⁿ` from `(r0, 0)` with velocity
/// `(0, v0)`; see [`time_averages_over`].
pub fn time_averages(m: f64, k: f64, n: f64, r0: f64, v0: f64) -> Result<Averages, CoreError> {
    time_averages_over(m, k, n, r0, v0, 1)
}

/// ⟨T⟩ and ⟨U⟩ over `periods` whole radial periods (whole revolutions for a circular orbit).
///
/// Requires m > 0, r0 > 0, v0 ≠ 0 (v0 = 0 is a radial fall through the centre), n ≠ 0 with
/// n > −2 (for n ≤ −2 the particle can spiral into the centre), an attractive force (k > 0
/// for n > 0, k < 0 for n < 0) and, for n < 0, a negative energy: U → 0 at infinity, so an
/// orbit with E ≥ 0 is not bound and has no time average.
pub fn time_averages_over(m: f64, k: f64, n: f64, r0: f64, v0: f64, periods: usize) -> Result<Averages, CoreError> {
    for (name, value) in [("m", m), ("r0", r0)] {
        if !(value > 0.0 && value.is_finite()) {
            return Err(CoreError::Domain(format!("{name} = {value} must be positive and finite")));
        }
    }
    if !(n.is_finite() && n != 0.0 && n > -2.0) {
        return Err(CoreError::Domain(format!("the exponent n = {n} must be finite, nonzero and greater than −2")));
    }
    if !k.is_finite() || n * k <= 0.0 {
        return Err(CoreError::Domain(format!(
            "k = {k} with n = {n} is not an attractive potential (need k > 0 for n > 0, k < 0 for n < 0)"
        )));
    }
    if !v0.is_finite() || v0 == 0.0 {
        return Err(CoreError::Domain(format!(
            "v0 = {v0} must be finite and nonzero (v0 = 0 is a radial fall through the centre)"
        )));
    }
    if !(1..=MAX_PERIODS).contains(&periods) {
        return Err(CoreError::Domain(format!(
            "periods = {periods}: the number of radial periods to average over must be 1 to {MAX_PERIODS}"
        )));
    }
    let energy_unit = m * v0 * v0;
    let ks = k * r0.powf(n) / energy_unit; // k in scaled units: U(r0)/(m v0²)
    if !(ks.is_finite() && ks != 0.0) {
        return Err(CoreError::Domain(format!(
            "U(r0)/(m v0²) = {ks} is not a usable number: the parameters differ by too many orders of magnitude"
        )));
    }
    let energy = energy_unit * (0.5 + ks);
    if n < 0.0 && energy >= 0.0 {
        return Err(CoreError::Domain(format!(
            "the orbit is not bound: E = {energy} ≥ 0, the potential's limit at infinity (n = {n} < 0)"
        )));
    }
    // State (r, ṙ, ∫T dt, ∫U dt) in scaled units, where J = m = r0 = |v0| = 1.
    let rhs = move |_: f64, y: &State<4>| {
        let r = y[0];
        let rn = r.powf(n);
        [y[1], 1.0 / (r * r * r) - n * ks * rn / r, 0.5 * (y[1] * y[1] + 1.0 / (r * r)), ks * rn]
    };
    let start = [1.0, 0.0, 0.0, 0.0];
    let imbalance = rhs(0.0, &start)[1]; // r̈(0) r0 / v0²
    let (t, end, radial_periods) = if imbalance.abs() <= CIRCULAR {
        let span = 2.0 * PI * periods as f64; // θ̇ = J/(m r²) = 1
        let sol = dopri5(rhs, 0.0, start, span, TOL)?;
        (span, sol.y[sol.y.len() - 1], 0)
    } else {
        // ṙ leaves 0 with the sign of r̈(0): from a pericentre it rises, so the next turning
        // point is where it falls back through 0, and the one after closes the radial period.
        let first = if imbalance > 0.0 { Direction::Falling } else { Direction::Rising };
        let turning = |y: &State<4>, dy: &State<4>| (y[1], dy[1]);
        let search = Search { tol: TOL, chunk: 2.0 * PI, max_chunks: MAX_REVOLUTIONS };
        let mut at = (0.0, start);
        for half in 0..2 * periods {
            let direction = if half % 2 == 0 { first } else { first.reversed() };
            let (event, _) = next_event(&rhs, &turning, at, direction, search).map_err(|err| match err {
                CoreError::NoConvergence(msg) => CoreError::NoConvergence(format!(
                    "{msg} while looking for a radial turning point (E = {energy} may be too close to the \
                     unbinding limit, or n = {n} too close to −2)"
                )),
                other => other,
            })?;
            at = (event.t, event.y);
        }
        (at.0, at.1, periods)
    };
    let kinetic = energy_unit * end[2] / t;
    let potential = energy_unit * end[3] / t;
    Ok(Averages { kinetic, potential, energy: kinetic + potential, radial_periods })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    /// Draws (m, k, n, r0, v0) giving a bound, non-circular orbit with a moderate eccentricity:
    /// v0 is a random fraction of the circular speed (and, for n < 0, below the escape speed).
    fn bound_orbit(r: &mut SplitMix64) -> (f64, f64, f64, f64, f64) {
        let n = if r.next_f64() < 0.5 { r.uniform(-1.8, -0.2) } else { r.uniform(0.2, 6.0) };
        let (m, r0) = (r.uniform(0.1, 10.0), r.uniform(0.1, 10.0));
        let k = n.signum() * r.uniform(0.1, 10.0);
        let v_circ = (n * k * r0.powf(n) / m).sqrt(); // m v²/r = U′(r) = n k r^(n−1)
        // For n < 0, E < 0 needs v0² < 2|k| r0ⁿ/m = (2/|n|) v_circ²; stay below 0.9 of that.
        let top = if n < 0.0 { 0.9 * (2.0 / -n).sqrt() } else { 2.0 };
        let v0 = v_circ * r.uniform(0.5, top.min(2.0));
        (m, k, n, r0, if r.next_f64() < 0.5 { v0 } else { -v0 })
    }

    #[test]
    fn virial_theorem_and_energy_over_random_bound_orbits() {
        let mut r = SplitMix64::from_text("virial-random");
        let (mut worst_virial, mut worst_energy) = (0.0f64, 0.0f64);
        for _ in 0..120 {
            let (m, k, n, r0, v0) = bound_orbit(&mut r);
            let avg = time_averages(m, k, n, r0, v0).unwrap();
            let e0 = 0.5 * m * v0 * v0 + k * r0.powf(n);
            // Relative to ⟨T⟩ (the natural scale: |n⟨U⟩| = 2⟨T⟩ and |E| ≤ ⟨T⟩ max(1, 2/|n|)).
            let virial = (2.0 * avg.kinetic - n * avg.potential).abs() / avg.kinetic;
            let energy = (avg.energy - e0).abs() / avg.kinetic;
            worst_virial = worst_virial.max(virial);
            worst_energy = worst_energy.max(energy);
            assert_eq!(avg.radial_periods, 1);
            // Tolerance 1e-9 for both. The virial residual is pure integration error of the two
            // averages (measured worst 1.4e-14). The energy residual is larger on orbits that
            // dive deep towards the centre (n near −2, small v0), where T and U are huge and
            // nearly cancel and the step count is large: measured worst 1.1e-10.
            assert!(virial < 1e-9, "2⟨T⟩ − n⟨U⟩ = {virial:e} ⟨T⟩ for {m} {k} {n} {r0} {v0}");
            assert!(energy < 1e-9, "⟨T⟩ + ⟨U⟩ − E0 = {energy:e} ⟨T⟩ for {m} {k} {n} {r0} {v0}");
        }
        println!("worst relative virial residual {worst_virial:e}, energy residual {worst_energy:e}");
    }

    #[test]
    fn gravity_has_e_equal_to_minus_mean_kinetic_energy() {
        let mut r = SplitMix64::from_text("virial-gravity");
        let mut worst = 0.0f64;
        for _ in 0..30 {
            let (m, r0) = (r.uniform(0.1, 10.0), r.uniform(0.1, 10.0));
            let k = -r.uniform(0.1, 10.0);
            let v0 = (-k / (m * r0)).sqrt() * r.uniform(0.3, 1.35); // below escape speed √2
            let avg = time_averages(m, k, -1.0, r0, v0).unwrap();
            let e0 = 0.5 * m * v0 * v0 + k / r0;
            let err = (avg.kinetic + e0).abs() / avg.kinetic;
            worst = worst.max(err);
            // Tolerance 1e-9, as above; measured worst case printed.
            assert!(err < 1e-9, "⟨T⟩ = {}, −E = {}", avg.kinetic, -e0);
            assert!((2.0 * avg.kinetic + avg.potential).abs() < 1e-9 * avg.kinetic);
        }
        println!("gravity: worst |⟨T⟩ + E|/⟨T⟩ = {worst:e}");
    }

    #[test]
    fn oscillator_has_equal_mean_energies_and_whole_periods_agree() {
        // n = 2: ⟨T⟩ = ⟨U⟩ = E/2 (equipartition of the notes' first bullet).
        let avg = time_averages(2.0, 3.0, 2.0, 1.5, 0.7).unwrap();
        let e0 = 0.5 * 2.0 * 0.49 + 3.0 * 2.25;
        assert!((avg.kinetic - 0.5 * e0).abs() < 1e-10 * e0 && (avg.potential - 0.5 * e0).abs() < 1e-10 * e0);
        // The orbit in n = 0.5 does not close, yet one and three radial periods give the same
        // averages (tolerance 1e-10: integration error only, measured ~1e-13).
        let one = time_averages(1.0, 1.0, 0.5, 1.0, 0.4).unwrap();
        let three = time_averages_over(1.0, 1.0, 0.5, 1.0, 0.4, 3).unwrap();
        assert_eq!(three.radial_periods, 3);
        assert!((one.kinetic - three.kinetic).abs() < 1e-10 * one.kinetic, "{one:?} {three:?}");
        assert!((one.potential - three.potential).abs() < 1e-10 * one.kinetic);
    }

    #[test]
    fn circular_orbits_average_to_their_constant_values() {
        for (m, k, n, r0) in
            [(1.0, 1.0, 2.0, 1.0), (2.0, -3.0, -1.0, 0.5), (0.5, 4.0, 3.5, 2.0), (1.0, -1.0, -1.9, 3.0)]
        {
            let v0 = (n * k * f64::powf(r0, n) / m).sqrt();
            let avg = time_averages(m, k, n, r0, v0).unwrap();
            let (t, u) = (0.5 * m * v0 * v0, k * f64::powf(r0, n));
            // The exact circular speed may be off by rounding: then the radial oscillation has
            // relative size ~1e-16 and is either averaged over or treated as circular.
            assert!((avg.kinetic - t).abs() < 1e-10 * t && (avg.potential - u).abs() < 1e-10 * u.abs(), "{avg:?}");
            assert!((2.0 * avg.kinetic - n * avg.potential).abs() < 1e-10 * t);
        }
        // Slightly off circular (relative imbalance 1e-9 ≫ CIRCULAR): found turning points.
        let v0 = (1.0 + 1e-9f64).sqrt();
        let avg = time_averages(1.0, 1.0, 2.0, 1.0, v0 * 2f64.sqrt()).unwrap();
        assert_eq!(avg.radial_periods, 1);
        assert!((2.0 * avg.kinetic - 2.0 * avg.potential).abs() < 1e-10 * avg.kinetic);
    }

    #[test]
    fn bad_input_and_unbound_orbits_are_errors() {
        let domain = |res: Result<Averages, CoreError>| matches!(res, Err(CoreError::Domain(_)));
        // E = ½ − 1/1 + ... : escape speed for k = −1, n = −1, r0 = 1 is √2.
        let err = time_averages(1.0, -1.0, -1.0, 1.0, 2f64.sqrt()).unwrap_err();
        assert!(err.to_string().contains("not bound"), "{err}");
        assert!(time_averages(1.0, -1.0, -1.0, 1.0, 3.0).unwrap_err().to_string().contains("not bound"));
        assert!(domain(time_averages(1.0, 1.0, -1.0, 1.0, 1.0))); // repulsive
        assert!(domain(time_averages(1.0, -1.0, 2.0, 1.0, 1.0))); // repulsive
        assert!(domain(time_averages(1.0, -1.0, -2.0, 1.0, 0.5))); // n ≤ −2
        assert!(domain(time_averages(1.0, 1.0, 0.0, 1.0, 1.0)));
        assert!(domain(time_averages(0.0, 1.0, 2.0, 1.0, 1.0)));
        assert!(domain(time_averages(1.0, 1.0, 2.0, -1.0, 1.0)));
        assert!(domain(time_averages(1.0, 1.0, 2.0, 1.0, 0.0)));
        assert!(domain(time_averages(1.0, f64::NAN, 2.0, 1.0, 1.0)));
        assert!(domain(time_averages(1.0, 1.0, f64::INFINITY, 1.0, 1.0)));
        assert!(domain(time_averages(1.0, 1.0, 2.0, 1.0, f64::INFINITY)));
        assert!(domain(time_averages(1.0, 1e300, 300.0, 1e10, 1.0))); // U(r0) overflows
        assert!(domain(time_averages_over(1.0, 1.0, 2.0, 1.0, 1.0, 0)));
        assert!(domain(time_averages_over(1.0, 1.0, 2.0, 1.0, 1.0, usize::MAX)));
        // Barely bound: the radial period is too long to find; an error, not a hang or panic.
        let res = time_averages(1.0, -1.0, -1.0, 1.0, (2.0 - 1e-9f64).sqrt());
        assert!(matches!(res, Err(CoreError::NoConvergence(_))), "{res:?}");
    }
}
