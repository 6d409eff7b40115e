//! The adiabatic invariant E/ω of an oscillator whose frequency is ramped (notes, 11.11).
//!
//! `m ẍ = −m ω(t)² x` with `ω(t) = ω0 + (ω1 − ω0) S(t/τ)` for 0 ≤ t ≤ τ, where
//! `S(s) = s³(10 − 15s + 6s²)` is the quintic smooth step: S(0) = 0, S(1) = 1, and S′, S″
//! vanish at both ends, so ω(t) joins the constant frequencies before and after the ramp with
//! continuous first and second derivatives. The choice matters for what E/ω measures: it is
//! only the leading term of the adiabatic invariant, whose corrections involve ω̇ and ω̈. With
//! both zero at the ends of the ramp, E/ω there agrees with the full invariant through second
//! order, and the change that remains, of order (ωτ)⁻³ (the tests measure the exponent), comes
//! from the jump in the third derivative of ω where the ramp starts and stops; a ramp smooth to
//! all orders would leave an exponentially small change. A linear ramp (ω̇ jumping) would
//! leave a phase-dependent change of order (ωτ)⁻¹ and hide the invariance.
//!
//! The oscillator starts at its turning point `x0 = √(2E0/(mω0²))` at rest and is integrated
//! to t = τ with [`dopri5`] at tight tolerances (the right-hand side depends on time). Internally
//! time is in units of 1/ω0, length of x0 and energy of m ω0² x0² = 2E0.

use super::CoreError;
use super::ode::{State, Tolerances, dopri5};

/// The oscillator before and after the ramp.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ramp {
    /// `½mv² + ½mω1²x²` at t = τ.
    pub e_final: f64,
    /// E/ω at t = 0 (from the initial state: E0/ω0).
    pub invariant_initial: f64,
    /// E/ω at t = τ: `e_final/ω1`.
    pub invariant_final: f64,
}

/// Integration tolerances in the scaled units: rtol 1e-12 costs ~530 steps per period and
/// adds ~6e-13 per period to the relative error of E (measured on a fixed oscillator).
const TOL: Tolerances = Tolerances { rtol: 1e-12, atol: 1e-14, max_step: f64::INFINITY, max_steps: 10_000_000 };

/// Longest ramp accepted, in periods of the faster frequency. The integration error grows
/// linearly with the ramp and overtakes the true change of E/ω near ωτ ≈ 500 (1e-8 there).
pub const MAX_PERIODS: f64 = 1e4;

/// The quintic smooth step `s³(10 − 15s + 6s²)`, clamped to [0, 1] outside 0 ≤ s ≤ 1.
pub fn smooth_step(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 + s * (-15.0 + 6.0 * s))
}

/// Ramps the frequency of an oscillator of mass `m` and energy `e0` from `omega0` to `omega1`
/// over `ramp_time`, starting at a turning point; see the module docs.
pub fn slow_ramp(m: f64, e0: f64, omega0: f64, omega1: f64, ramp_time: f64) -> Result<Ramp, CoreError> {
    for (name, value) in [("m", m), ("e0", e0), ("omega0", omega0), ("omega1", omega1), ("ramp_time", ramp_time)] {
        if !(value > 0.0 && value.is_finite()) {
            return Err(CoreError::Domain(format!("{name} = {value} must be positive and finite")));
        }
    }
    let ratio = omega1 / omega0;
    let tau = ramp_time * omega0;
    if !(ratio > 0.0 && ratio.is_finite() && tau > 0.0 && tau.is_finite()) {
        return Err(CoreError::Domain(format!(
            "omega1/omega0 = {ratio} and omega0·ramp_time = {tau} must be positive, finite numbers"
        )));
    }
    let periods = tau * ratio.max(1.0) / (2.0 * std::f64::consts::PI);
    if periods > MAX_PERIODS {
        return Err(CoreError::Domain(format!(
            "the ramp lasts {periods:.3e} periods of the faster frequency; at most {MAX_PERIODS:e} are integrated"
        )));
    }
    let omega = |t: f64| 1.0 + (ratio - 1.0) * smooth_step(t / tau);
    let rhs = |t: f64, y: &State<2>| {
        let w = omega(t);
        [y[1], -w * w * y[0]]
    };
    let energy = |t: f64, y: &State<2>| 0.5 * y[1] * y[1] + 0.5 * (omega(t) * y[0]).powi(2);
    let start = [1.0, 0.0];
    let sol = dopri5(rhs, 0.0, start, tau, TOL)?;
    let end = sol.y[sol.y.len() - 1];
    if end.iter().any(|v| !v.is_finite()) {
        return Err(CoreError::Domain(format!("the final state {end:?} is not finite")));
    }
    let energy_unit = 2.0 * e0;
    let e_initial = energy_unit * energy(0.0, &start);
    let e_final = energy_unit * energy(tau, &end);
    Ok(Ramp { e_final, invariant_initial: e_initial / omega0, invariant_final: e_final / omega1 })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    fn relative_change(r: &Ramp) -> f64 {
        (r.invariant_final - r.invariant_initial).abs() / r.invariant_initial
    }

    #[test]
    fn smooth_step_is_c2_at_both_ends() {
        // One-sided first and second differences with step h into the ramp. S′ vanishes at the
        // ends like 30 s², S″ like 60 s, so the differences are O(h²) and O(h) (bounds 40h²,
        // 100h); a merely C¹ step would leave S″ = O(1).
        let h = 1e-4;
        for (end, into) in [(0.0, h), (1.0, -h)] {
            let s = |i: f64| smooth_step(end + i * into);
            let d1 = (s(1.0) - s(0.0)) / into;
            let d2 = (s(2.0) - 2.0 * s(1.0) + s(0.0)) / (h * h);
            assert!(d1.abs() < 40.0 * h * h && d2.abs() < 100.0 * h, "S′ ≈ {d1}, S″ ≈ {d2} at {end}");
        }
        assert_eq!((smooth_step(0.0), smooth_step(1.0), smooth_step(-1.0), smooth_step(2.0)), (0.0, 1.0, 0.0, 1.0));
        assert!((smooth_step(0.5) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn slow_ramps_keep_e_over_omega() {
        // τ ≥ 200/min(ω0, ω1): the invariant changes by far less than the 1e-5 the brief
        // demands (the (ωτ)⁻³ law gives ~1e-6 at the edge; measured worst printed).
        let mut r = SplitMix64::from_text("adiabatic-slow");
        let mut worst = 0.0f64;
        for _ in 0..20 {
            let (m, e0) = (r.uniform(0.1, 10.0), r.uniform(0.1, 10.0));
            // ω1/ω0 log-uniform in [1/3, 3]: a frequency change of up to a factor 3 either way.
            let w0 = r.uniform(0.2, 5.0);
            let w1 = w0 * 3f64.powf(r.uniform(-1.0, 1.0));
            let tau = 200.0 / w0.min(w1) * r.uniform(1.0, 1.2);
            let ramp = slow_ramp(m, e0, w0, w1, tau).unwrap();
            let change = relative_change(&ramp);
            worst = worst.max(change);
            assert!(change < 1e-5, "ΔI/I = {change:e} for ω {w0} → {w1}, τ = {tau}");
            assert!((ramp.invariant_initial - e0 / w0).abs() < 1e-15 * e0 / w0);
        }
        println!("τ ≥ 200/min ω: worst relative change of E/ω {worst:e}");
    }

    #[test]
    fn the_change_of_the_invariant_falls_as_the_cube_of_the_ramp_time() {
        // ω: 1 → 2. The change oscillates with the phase at the end of the ramp, so take the
        // largest over a few neighbouring τ as the envelope; per doubling of τ it must fall by
        // 2^p with p between 2.5 and 3.7 (the asymptotic p = 3, approached from above).
        let envelope = |tau: f64| {
            (0..8)
                .map(|i| relative_change(&slow_ramp(1.0, 1.0, 1.0, 2.0, tau + 0.4 * i as f64).unwrap()))
                .fold(0.0, f64::max)
        };
        let taus = [25.0, 50.0, 100.0, 200.0];
        let changes: Vec<f64> = taus.iter().map(|&t| envelope(t)).collect();
        let shown: Vec<String> = changes.iter().map(|c| format!("{c:.2e}")).collect();
        println!("ω 1 → 2: max relative change of E/ω at ωτ ≈ {taus:?}: {}", shown.join(", "));
        for w in changes.windows(2) {
            let p = (w[0] / w[1]).log2();
            assert!((2.5..3.7).contains(&p), "exponent {p} in {changes:?}");
        }
    }

    #[test]
    fn a_sudden_ramp_at_a_turning_point_multiplies_e_by_the_frequency_ratio_squared() {
        // τ ≪ period: x has no time to move, so E → ½mω1²x0² = E0 ω1²/ω0². The residual comes
        // from the velocity picked up during the ramp, v ~ ω0² x0 τ, so it is O((ω0² τ/ω1)²):
        // tolerance 1e-6 with max(ω0, ω1) τ = 1e-4 (measured 3e-10 to 6e-8), while the
        // adiabatic invariant E/ω changes by a factor ω1/ω0.
        for (w0, w1) in [(1.0, 2.0), (3.0, 0.5), (0.7, 7.0)] {
            let ramp = slow_ramp(1.5, 2.0, w0, w1, 1e-4 / f64::max(w0, w1)).unwrap();
            let sudden = 2.0 * w1 * w1 / (w0 * w0);
            let err = (ramp.e_final - sudden).abs() / sudden;
            println!("sudden ω {w0} → {w1}: E_f = {}, E0 ω1²/ω0² = {sudden}, rel. err {err:e}", ramp.e_final);
            assert!(err < 1e-6);
            assert!(relative_change(&ramp) > 0.4);
        }
    }

    #[test]
    fn constant_frequency_conserves_energy_to_the_integration_tolerance() {
        let mut worst = 0.0f64;
        for (w, tau) in [(1.0, 100.0), (3.7, 250.0), (0.2, 1000.0)] {
            let ramp = slow_ramp(2.0, 0.5, w, w, tau).unwrap();
            let err = (ramp.e_final - 0.5).abs() / 0.5;
            worst = worst.max(err);
            // Tolerance 1e-9: the energy error of rtol 1e-12 grows linearly, ~1e-12 per period,
            // over up to 150 periods here (measured worst 1.7e-10).
            assert!(err < 1e-9, "ΔE/E = {err:e}");
            assert!((ramp.invariant_final - ramp.invariant_initial).abs() < 1e-9 * ramp.invariant_initial);
        }
        println!("ω0 = ω1: worst relative energy change {worst:e}");
    }

    #[test]
    fn bad_input_is_an_error() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            for args in [[bad, 1.0, 1.0, 1.0, 1.0], [1.0, bad, 1.0, 1.0, 1.0], [1.0, 1.0, 1.0, bad, 1.0]] {
                let res = slow_ramp(args[0], args[1], args[2], args[3], args[4]);
                assert!(matches!(res, Err(CoreError::Domain(_))), "{args:?}");
            }
            assert!(matches!(slow_ramp(1.0, 1.0, bad, 1.0, 1.0), Err(CoreError::Domain(_))));
            assert!(matches!(slow_ramp(1.0, 1.0, 1.0, 1.0, bad), Err(CoreError::Domain(_))));
        }
        assert!(matches!(slow_ramp(1.0, 1.0, 1e-300, 1e300, 1.0), Err(CoreError::Domain(_))));
        // 3·10⁸ periods: refused up front, not integrated for minutes.
        assert!(matches!(slow_ramp(1.0, 1.0, 1.0, 2.0, 1e9), Err(CoreError::Domain(_))));
    }
}
