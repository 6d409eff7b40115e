//! The intermediate-axis flip (Dzhanibekov effect).
//!
//! Steady spin about the axis of the middle moment is unstable (13.2). Started at
//! `ω = (ε, ω0, 0)`, spin about axis 2 with a small component along axis 1, the body turns
//! over again and again: ω2 changes sign at equal intervals. [`flip_interval`] integrates
//! Euler's equations (dopri5 at 1e-12) and measures the time between two successive sign
//! changes of ω2, each located by re-integration ([`crate::physics::crossing`]). The closed form,
//! through the complete elliptic integral K (Landau–Lifshitz §37), is only in the tests.
//!
//! For small ε the accuracy is limited by rounding, not by the integrator. The interval
//! depends on the state through `J² − 2E I2 = Σ Iᵢ (Iᵢ − I2) ωᵢ²`, which is of order ε², while
//! during a flip the components that enter it are of order ω0; rounding them perturbs it by
//! about 1e-16 ω0², a relative 1e-16 (ω0/ε)². Measured relative errors: 1e-13 at
//! ε/ω0 = 1e-1, 1e-10 at 1e-3, 1e-8 at 1e-4, 1e-6 at 1e-5, 2e-4 at 1e-6. Below
//! [`MIN_RELATIVE_EPS`] the interval would be set by rounding rather than by ε, and is refused.

use super::CoreError;
use crate::physics::crossing::locate_crossing;
use crate::physics::ode::{State, Tolerances, dopri5};
use crate::physics::rigid_body::{Moments, euler_rhs};

/// The least `|eps/omega0|` accepted (rounding gives relative errors near 2e-4 there).
pub const MIN_RELATIVE_EPS: f64 = 1e-6;

/// Relative integration tolerance; the absolute one is this times the smaller initial
/// component, so ω1 is followed to relative accuracy while it is small.
const RTOL: f64 = 1e-12;

/// Integration chunk, in units of `1/max(|ε|, |ω0|)`.
const CHUNK: f64 = 16.0;

/// Accepted steps allowed before giving up (a nearly degenerate body flips very slowly).
const MAX_STEPS: usize = 2_000_000;

/// The time between successive sign changes of ω2 for a body with principal moments
/// `i1, i2, i3`, `i2` strictly between the other two, started at `ω = (eps, omega0, 0)`.
/// Every non-zero `eps` gives sign changes; the flip picture needs `|eps| ≪ |omega0|`.
///
/// Err for non-positive or non-finite moments, for `i2` not strictly between `i1` and `i3`,
/// for `omega0 = 0` or `eps = 0` (steady spin: no flip ever), and for
/// `|eps/omega0| < MIN_RELATIVE_EPS`.
pub fn flip_interval(i1: f64, i2: f64, i3: f64, omega0: f64, eps: f64) -> Result<f64, CoreError> {
    let times = sign_changes(i1, i2, i3, omega0, eps, 2, |_| {})?;
    Ok(times[1] - times[0])
}

/// The first `count` times at which ω2 changes sign (see [`flip_interval`]), calling `observe`
/// with every accepted state of the scaled integration: moments over the largest, ω over
/// `max(|eps|, |omega0|)`, time in units of its inverse.
fn sign_changes(
    i1: f64,
    i2: f64,
    i3: f64,
    omega0: f64,
    eps: f64,
    count: usize,
    mut observe: impl FnMut(&State<3>),
) -> Result<Vec<f64>, CoreError> {
    let i = [i1, i2, i3];
    if i.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
        return Err(CoreError::Domain(format!(
            "the moments I1 = {i1}, I2 = {i2}, I3 = {i3} must be positive and finite"
        )));
    }
    if !((i1 < i2 && i2 < i3) || (i3 < i2 && i2 < i1)) {
        return Err(CoreError::Domain(format!(
            "I2 = {i2} must lie strictly between I1 = {i1} and I3 = {i3}: only spin about the middle axis flips"
        )));
    }
    if !(omega0.is_finite() && omega0 != 0.0) {
        return Err(CoreError::Domain(format!("the spin ω0 = {omega0} must be finite and non-zero")));
    }
    if !eps.is_finite() {
        return Err(CoreError::Domain(format!("the perturbation eps = {eps} must be finite")));
    }
    if eps == 0.0 {
        return Err(CoreError::Domain("eps = 0: steady spin about the middle axis never flips".into()));
    }
    if (eps / omega0).abs() < MIN_RELATIVE_EPS {
        return Err(CoreError::Domain(format!(
            "|eps/ω0| = {:e} is below {MIN_RELATIVE_EPS:e}: the interval would be set by rounding errors, not by eps",
            (eps / omega0).abs()
        )));
    }
    // Euler's equations are homogeneous in the moments and quadratic in ω: scale both.
    let big = i1.max(i2).max(i3);
    let m = Moments(i.map(|x| x / big));
    let rate = eps.abs().max(omega0.abs());
    let w0 = [eps / rate, omega0 / rate, 0.0];
    let tol = Tolerances {
        rtol: RTOL,
        atol: RTOL * 1e-2 * eps.abs().min(omega0.abs()) / rate,
        max_step: f64::INFINITY,
        max_steps: MAX_STEPS,
    };
    let f = move |_: f64, w: &State<3>| euler_rhs(m, *w);
    let g = |w: &State<3>| w[1];
    let mut times = Vec::with_capacity(count);
    let (mut t, mut y) = (0.0, w0);
    let mut steps = 0;
    observe(&w0);
    while times.len() < count {
        if steps > MAX_STEPS {
            return Err(CoreError::NoConvergence(format!(
                "ω2 changed sign {} times in {MAX_STEPS} steps; {count} were wanted",
                times.len()
            )));
        }
        let traj = dopri5(f, t, y, t + CHUNK, tol)?;
        steps += traj.t.len() - 1;
        for k in 1..traj.t.len() {
            let (a, b) = (traj.y[k - 1], traj.y[k]);
            observe(&b);
            if a[1] != 0.0 && (b[1] == 0.0 || a[1].signum() != b[1].signum()) && times.len() < count {
                let (tc, _) = locate_crossing(&f, &g, (traj.t[k - 1], a), traj.t[k], tol)?;
                times.push(tc / rate);
            }
        }
        t = traj.t[traj.t.len() - 1];
        y = traj.y[traj.y.len() - 1];
    }
    Ok(times)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::rigid_body::invariants;
    use crate::physics::systems::elliptic_k;
    use crate::rng::SplitMix64;
    use std::f64::consts::PI;

    /// K from the complementary modulus k′ = √(1 − k²), `K = π / (2 AGM(1, k′))`: accurate as
    /// k → 1, where forming k′ from k (as `systems::elliptic_k` does) cancels.
    fn elliptic_k_complement(kp: f64) -> f64 {
        let (mut a, mut b) = (1.0f64, kp);
        for _ in 0..60 {
            if (a - b).abs() <= 1e-16 * a {
                break;
            }
            (a, b) = (0.5 * (a + b), (a * b).sqrt());
        }
        PI / (2.0 * a)
    }

    /// The growth rate of small perturbations of the spin about axis 2,
    /// `λ = |ω0| √((I2 − I1)(I3 − I2)/(I1 I3))`.
    fn growth(i: [f64; 3], omega0: f64) -> f64 {
        omega0.abs() * ((i[1] - i[0]) * (i[2] - i[1]) / (i[0] * i[2])).sqrt()
    }

    /// The interval in closed form. Landau–Lifshitz §37 solves Euler's equations for
    /// I1 < I2 < I3 and J² > 2E I2 with ω3 ∝ dn, ω1 ∝ cn, ω2 ∝ sn of τ = ν t. Here
    /// `J² − 2E I2 = I1 (I1 − I2) ε²`, so the motion circles axis 1 instead: swap the labels
    /// 1 and 3 in their formulas (which then also cover I1 > I2 > I3). With
    /// `Q = J² − 2E I2 = Σ Iᵢ(Iᵢ − I2)ωᵢ²` (no cancellation) and ω1 ∝ dn, ω2 ∝ cn, ω3 ∝ sn:
    ///   `ν² = (I1 − I2)(J² − 2E I3) / (I1 I2 I3)`,
    ///   `k′² = 1 − k² = (I1 − I3) Q / ((I1 − I2)(J² − 2E I3))`.
    /// ω2 ∝ cn(ν t) changes sign every 2K(k)/ν. (With ε = 0 exactly this reduces to
    /// `ν = λ/k` and `k′² = I1 ε²(I3 − I1) / (I1 ε²(I3 − I1) + I2 ω0²(I3 − I2))`.)
    fn closed_interval(i: [f64; 3], omega0: f64, eps: f64) -> f64 {
        let w = [eps, omega0, 0.0];
        let (e2, j2) = {
            let (e, j2) = invariants(Moments(i), w);
            (2.0 * e, j2)
        };
        let q: f64 = (0..3).map(|n| i[n] * (i[n] - i[1]) * w[n] * w[n]).sum();
        let j2_minus_2e_i3 = j2 - e2 * i[2];
        let nu = ((i[0] - i[1]) * j2_minus_2e_i3 / (i[0] * i[1] * i[2])).sqrt();
        let kp2 = (i[0] - i[2]) * q / ((i[0] - i[1]) * j2_minus_2e_i3);
        2.0 * elliptic_k_complement(kp2.sqrt()) / nu
    }

    /// Random moments with the middle one on axis 2 (either ordering), distinct by ≥ 5%.
    fn random_moments(r: &mut SplitMix64) -> [f64; 3] {
        loop {
            let mut i = [r.uniform(0.2, 5.0), r.uniform(0.2, 5.0), r.uniform(0.2, 5.0)];
            i.sort_by(f64::total_cmp);
            if i[1] > 1.05 * i[0] && i[2] > 1.05 * i[1] {
                if r.next_f64() < 0.5 {
                    i.reverse();
                }
                return i;
            }
        }
    }

    fn random_sign(r: &mut SplitMix64) -> f64 {
        if r.next_f64() < 0.5 { -1.0 } else { 1.0 }
    }

    #[test]
    fn the_complementary_k_agrees_with_systems_elliptic_k() {
        for k in [0.0f64, 0.3, 0.7, 0.9, 0.99] {
            let kp = (1.0 - k * k).sqrt();
            assert!((elliptic_k_complement(kp) - elliptic_k(k)).abs() < 1e-14, "{k}");
        }
        // K ≈ ln(4/k′) + (k′²/4)(ln(4/k′) − 1) for small k′.
        let kp = 1e-4f64;
        let series = (4.0 / kp).ln() + kp * kp / 4.0 * ((4.0 / kp).ln() - 1.0);
        assert!((elliptic_k_complement(kp) - series).abs() < 1e-15 * series);
    }

    #[test]
    fn the_interval_matches_the_elliptic_integral() {
        // ε/ω0 log-uniform in [1e-3, 0.5]; by the rounding estimate in the module docs the
        // errors stay below about 1e-10 there. Tolerance 1e-8 relative.
        let mut r = SplitMix64::from_text("flip-interval");
        let mut worst: f64 = 0.0;
        for _ in 0..150 {
            let i = random_moments(&mut r);
            let omega0 = random_sign(&mut r) * r.uniform(0.1, 10.0);
            let eps = random_sign(&mut r) * omega0.abs() * 10f64.powf(r.uniform(-3.0, -0.3));
            let got = flip_interval(i[0], i[1], i[2], omega0, eps).unwrap();
            let want = closed_interval(i, omega0, eps);
            worst = worst.max((got - want).abs() / want);
        }
        println!("flip interval: max relative error {worst:e}");
        assert!(worst < 1e-8);
    }

    #[test]
    fn sign_changes_are_equally_spaced_and_the_invariants_hold() {
        // Along the scaled integration, E and |J|² stay within 1e-10 (relative) of their
        // initial values; three intervals agree to 1e-9 relative (rounding, module docs).
        let mut r = SplitMix64::from_text("flip-invariants");
        let (mut worst_inv, mut worst_spacing): (f64, f64) = (0.0, 0.0);
        for _ in 0..20 {
            let i = random_moments(&mut r);
            let eps = 10f64.powf(r.uniform(-3.0, -1.0));
            let m = Moments(i.map(|x| x / i[0].max(i[1]).max(i[2])));
            let (e0, j0) = invariants(m, [eps, 1.0, 0.0]);
            let times = sign_changes(i[0], i[1], i[2], 1.0, eps, 4, |w| {
                let (e, j) = invariants(m, *w);
                worst_inv = worst_inv.max(((e - e0) / e0).abs()).max(((j - j0) / j0).abs());
            })
            .unwrap();
            let gaps: Vec<f64> = times.windows(2).map(|t| t[1] - t[0]).collect();
            for g in &gaps {
                worst_spacing = worst_spacing.max((g - gaps[0]).abs() / gaps[0]);
            }
            // The first sign change comes after a quarter period, half an interval.
            worst_spacing = worst_spacing.max((2.0 * times[0] - gaps[0]).abs() / gaps[0]);
        }
        println!("flip: max relative drift of E, |J|² {worst_inv:e}; spacing {worst_spacing:e}");
        assert!(worst_inv < 1e-10 && worst_spacing < 1e-9);
    }

    #[test]
    fn small_eps_gives_the_logarithmic_growth() {
        // For k′ → 0, K = ln(4/k′) + (k′²/4)(ln(4/k′) − 1) + O(k′⁴ ln k′) and k = 1 − k′²/2 + …,
        // so T/2 = (2/λ) k K = (2/λ) [ln(4/k′) − (k′²/4)(1 + ln(4/k′))] + O(k′⁴ ln k′), with
        // k′ = c ε/|ω0| + O(ε³), c = √(I1 (I3 − I1) / (I2 (I3 − I2))). The body spends
        // (1/λ) ln(1/ε) leaving the saddle and as long approaching the next one, so dividing ε by
        // 10 adds (2/λ) ln 10. Checked at ε/ω0 = 1e-3 and 1e-4:
        // - the difference against (2/λ) ln 10: the neglected terms, (k′²/4) ln(4/k′) relative
        //   to ln 10, reach 1e-5 for the drawn moments (c up to about 5); tolerance 1e-4;
        // - the difference against the two-term expansion: 3e-7 (rounding at ε/ω0 = 1e-4, about
        //   1e-8 of T, is up to 1e-7 of the difference, T being 5 to 10 times larger);
        // - T itself at ε/ω0 = 1e-4 against (2/λ) ln(4/(c ε/|ω0|)): 1e-6.
        let mut r = SplitMix64::from_text("flip-log");
        let (mut worst_lead, mut worst_two, mut worst_abs): (f64, f64, f64) = (0.0, 0.0, 0.0);
        let mut max_c: f64 = 0.0;
        for _ in 0..25 {
            let i = random_moments(&mut r);
            let omega0 = r.uniform(0.5, 5.0);
            let eps = 1e-3 * omega0;
            let lambda = growth(i, omega0);
            let t1 = flip_interval(i[0], i[1], i[2], omega0, eps).unwrap();
            let t2 = flip_interval(i[0], i[1], i[2], omega0, eps / 10.0).unwrap();
            let two_term = |e: f64| {
                let a = i[0] * e * e * (i[2] - i[0]);
                let kp = (a / (a + i[1] * omega0 * omega0 * (i[2] - i[1]))).sqrt();
                2.0 / lambda * ((4.0 / kp).ln() - kp * kp / 4.0 * (1.0 + (4.0 / kp).ln()))
            };
            let lead = 2.0 / lambda * 10f64.ln();
            worst_lead = worst_lead.max(((t2 - t1) - lead).abs() / lead);
            let expanded = two_term(eps / 10.0) - two_term(eps);
            worst_two = worst_two.max(((t2 - t1) - expanded).abs() / expanded);
            let c = (i[0] * (i[2] - i[0]) / (i[1] * (i[2] - i[1]))).sqrt();
            max_c = max_c.max(c);
            let leading = 2.0 / lambda * (4.0 / (c * 1e-4)).ln();
            worst_abs = worst_abs.max((t2 - leading).abs() / leading);
        }
        println!(
            "flip: Δ(ε → ε/10) vs (2/λ) ln 10 {worst_lead:e}, vs two terms {worst_two:e}; \
             T vs (2/λ) ln(4/k′) {worst_abs:e}; largest c {max_c:.2}"
        );
        assert!(worst_lead < 1e-4 && worst_two < 3e-7 && worst_abs < 1e-6);
    }

    #[test]
    fn near_the_floor_rounding_takes_over() {
        // The estimate 1e-16 (ω0/ε)² of the module docs: at ε/ω0 = 1e-5 and 1e-6 (the floor)
        // the errors stay below 1e-5 and 1e-3.
        let mut r = SplitMix64::from_text("flip-floor");
        for (ratio, tolerance) in [(1e-5, 1e-5), (MIN_RELATIVE_EPS, 1e-3)] {
            let mut worst: f64 = 0.0;
            for _ in 0..4 {
                let i = random_moments(&mut r);
                let got = flip_interval(i[0], i[1], i[2], 1.0, ratio).unwrap();
                let want = closed_interval(i, 1.0, ratio);
                worst = worst.max((got - want).abs() / want);
            }
            println!("flip at ε/ω0 = {ratio:e}: max relative error {worst:e}");
            assert!(worst < tolerance);
        }
    }

    #[test]
    fn bad_input_is_an_error() {
        let named = |r: Result<f64, CoreError>, what: &str| match r {
            Err(CoreError::Domain(msg)) => assert!(msg.contains(what), "{msg}"),
            other => panic!("expected a domain error naming {what}, got {other:?}"),
        };
        named(flip_interval(1.0, 2.0, 3.0, 1.0, 0.0), "eps = 0");
        named(flip_interval(1.0, 3.0, 2.0, 1.0, 0.01), "I2 = 3");
        named(flip_interval(2.0, 1.0, 3.0, 1.0, 0.01), "I2 = 1");
        named(flip_interval(1.0, 1.0, 3.0, 1.0, 0.01), "strictly between");
        named(flip_interval(0.0, 2.0, 3.0, 1.0, 0.01), "positive");
        named(flip_interval(1.0, -2.0, 3.0, 1.0, 0.01), "positive");
        named(flip_interval(1.0, 2.0, f64::NAN, 1.0, 0.01), "positive");
        named(flip_interval(1.0, 2.0, 3.0, 0.0, 0.01), "ω0");
        named(flip_interval(1.0, 2.0, 3.0, f64::INFINITY, 0.01), "ω0");
        named(flip_interval(1.0, 2.0, 3.0, 1.0, f64::NAN), "eps");
        named(flip_interval(1.0, 2.0, 3.0, 1.0, 1e-9), "rounding");
        // Large eps is no flip in the usual sense, but ω2 still changes sign periodically.
        let big = flip_interval(1.0, 2.0, 3.0, 1.0, 5.0).unwrap();
        assert!((big - closed_interval([1.0, 2.0, 3.0], 1.0, 5.0)).abs() < 1e-9 * big);
        // Extreme but representable scales work: only ratios and the product ω t matter.
        let t = flip_interval(1e-200, 2e-200, 3e-200, 1e150, 1e147).unwrap();
        assert!((t * 1e150 - flip_interval(1.0, 2.0, 3.0, 1.0, 1e-3).unwrap()).abs() < 1e-9 * t * 1e150);
    }
}
