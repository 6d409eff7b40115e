//! Rotation without angular momentum: the "falling cat" as a deformable triangle.
//!
//! Three point masses in a plane keep their total angular momentum exactly zero while
//! internal forces change the triangle's edge lengths around a cycle. After one cycle the
//! shape is back where it started but the triangle has turned by a net angle, which depends
//! only on the loop traced in shape space (a geometric phase), not on how fast it is run.
//!
//! Shape: `l12 = L(1 + A cos 2πs)`, `l23 = L(1 + A sin 2πs)`, `l31 = L`, with s = ±t/duration.
//! Body frame: vertex 1 at the origin, vertex 2 on the +x axis, vertex 3 above it, then the
//! centre of mass subtracted, giving positions `b_i(t)`. In the lab `r_i = R(φ) b_i`, so
//! `ṙ_i = R(φ)(ḃ_i + φ̇ ẑ × b_i)`; rotations keep the planar cross product, hence
//! `r_i × ṙ_i = b_i × ḃ_i + φ̇ |b_i|²` and zero total angular momentum gives
//! `I φ̇ = −Σ m_i b_i × ḃ_i` with `I = Σ m_i |b_i|²`. The right side does not involve φ, so
//! φ(t) is a quadrature: ḃ_i from dual numbers in t, the integral by adaptive Gauss-Legendre.

use super::CoreError;
use super::quadrature::integrate;
use num_dual::{Dual64, DualNum};
use std::f64::consts::{FRAC_1_SQRT_2, TAU};

/// Relative tolerance of the orientation integral (relative to ∫ |φ̇| dt).
const RTOL: f64 = 1e-14;

/// A triangle of point masses run once around the shape cycle with zero angular momentum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShapeCycle {
    /// The masses divided by the heaviest: the motion depends only on their ratios, and
    /// these cannot overflow when summed.
    weights: [f64; 3],
    base: f64,
    amplitude: f64,
    duration: f64,
    direction: f64,
}

impl ShapeCycle {
    /// Checks the parameters: positive masses, base length L and duration, direction ±1 (the
    /// sense in which s runs), and an amplitude that keeps the triangle non-degenerate.
    ///
    /// The slacks of the triangle inequality are `L(1 + A(cos 2πs + sin 2πs))`,
    /// `L(1 + A(sin 2πs − cos 2πs))` and `L(1 + A(cos 2πs − sin 2πs))`; each has minimum
    /// `L(1 − √2|A|)` over the cycle, so the triangle stays proper exactly when √2|A| < 1.
    pub fn new(masses: [f64; 3], base: f64, amplitude: f64, duration: f64, direction: f64) -> Result<Self, CoreError> {
        for (i, m) in masses.iter().enumerate() {
            if !(m.is_finite() && *m > 0.0) {
                return Err(CoreError::Domain(format!("mass m{} = {m} must be positive and finite", i + 1)));
            }
        }
        if !(base.is_finite() && base > 0.0) {
            return Err(CoreError::Domain(format!("the base length L = {base} must be positive and finite")));
        }
        if !(amplitude.is_finite() && amplitude.abs() < FRAC_1_SQRT_2) {
            return Err(CoreError::Domain(format!(
                "amplitude A = {amplitude}: the triangle inequality fails during the cycle unless |A| < 1/√2"
            )));
        }
        if !(duration.is_finite() && duration > 0.0) {
            return Err(CoreError::Domain(format!("the duration {duration} must be positive and finite")));
        }
        if direction != 1.0 && direction != -1.0 {
            return Err(CoreError::Domain(format!("the direction {direction} must be +1 or −1")));
        }
        let heaviest = masses.iter().fold(0.0, |a: f64, &m| a.max(m));
        Ok(Self { weights: masses.map(|m| m / heaviest), base, amplitude, duration, direction })
    }

    /// Body-frame positions relative to the centre of mass at time t, for base length 1 (the
    /// rotation is independent of the size, and unit lengths cannot overflow).
    fn body_frame<D: DualNum<Primitive = f64> + Copy>(&self, t: D) -> [[D; 2]; 3] {
        let (sin, cos) = (t * (self.direction * TAU / self.duration)).sin_cos();
        let l12 = cos * self.amplitude + 1.0;
        let l23 = sin * self.amplitude + 1.0;
        let l31 = D::from(1.0);
        // Vertex 3: x by the law of cosines, y = 2·area/l12 with the area from Heron's formula
        // in product form (16 area² = (a+b+c)(−a+b+c)(a−b+c)(a+b−c)), which unlike √(l31² − x3²)
        // does not cancel for flat triangles.
        let x3 = (l12 * l12 + l31 * l31 - l23 * l23) / (l12 * 2.0);
        let heron = (l12 + l23 + l31) * (-l12 + l23 + l31) * (l12 - l23 + l31) * (l12 + l23 - l31);
        let y3 = heron.sqrt() / (l12 * 2.0);
        let zero = D::from(0.0);
        let vertices = [[zero, zero], [l12, zero], [x3, y3]];
        let total: f64 = self.weights.iter().sum();
        let centre: [D; 2] = std::array::from_fn(|k| {
            let moment = (0..3).fold(zero, |acc, i| acc + vertices[i][k] * self.weights[i]);
            moment / total
        });
        vertices.map(|p| [p[0] - centre[0], p[1] - centre[1]])
    }

    /// Body-frame positions of the three masses relative to their centre of mass at time t.
    pub fn body_positions(&self, t: f64) -> [[f64; 2]; 3] {
        self.body_frame(t).map(|p| p.map(|x| x * self.base))
    }

    /// `φ̇ = −Σ m_i b_i × ḃ_i / Σ m_i |b_i|²` at time t.
    fn rotation_rate(&self, t: f64) -> f64 {
        let b = self.body_frame(Dual64::new(t, 1.0));
        let (mut spin, mut inertia) = (0.0, 0.0);
        for (m, p) in self.weights.iter().zip(&b) {
            let ([x, y], [vx, vy]) = ([p[0].re, p[1].re], [p[0].eps, p[1].eps]);
            spin += m * (x * vy - y * vx);
            inertia += m * (x * x + y * y);
        }
        -spin / inertia
    }

    /// The lab orientation φ(t) − φ(0) of the body frame (counter-clockwise positive).
    pub fn orientation(&self, t: f64) -> Result<f64, CoreError> {
        if !t.is_finite() {
            return Err(CoreError::Domain(format!("the time t = {t} must be finite")));
        }
        integrate(|t| self.rotation_rate(t), 0.0, t, RTOL)
    }

    /// Lab positions `R(φ(t)) b_i(t)` of the three masses, with φ(0) = 0.
    pub fn lab_positions(&self, t: f64) -> Result<[[f64; 2]; 3], CoreError> {
        let (sin, cos) = self.orientation(t)?.sin_cos();
        Ok(self.body_positions(t).map(|[x, y]| [cos * x - sin * y, sin * x + cos * y]))
    }
}

/// The net rotation of the triangle after one full shape cycle at zero angular momentum
/// (direction +1 runs s forward, −1 backward); see [`ShapeCycle`].
pub fn net_rotation(
    masses: [f64; 3],
    base: f64,
    amplitude: f64,
    duration: f64,
    direction: f64,
) -> Result<f64, CoreError> {
    ShapeCycle::new(masses, base, amplitude, duration, direction)?.orientation(duration)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    #[test]
    fn lab_angular_momentum_stays_zero() {
        // From the lab positions alone: velocities by 6th-order central differences with step
        // h = 1e-3·duration (truncation ~(2πh/T)⁶/140 ≈ 4e-16 per harmonic of the shape; the
        // orientation integral's ~1e-15 irregularity in t divided by h gives ~1e-12), then
        // L = Σ m r × ṙ relative to Σ m |r||ṙ|, which must vanish to 1e-10 (measured 1.2e-12).
        // |A| ≥ 0.05 keeps the velocities well above that noise. The centre of mass stays at
        // the origin to rounding.
        let mut r = SplitMix64::from_text("cat/angular-momentum");
        let mut worst: f64 = 0.0;
        for _ in 0..40 {
            let masses = [r.uniform(0.2, 5.0), r.uniform(0.2, 5.0), r.uniform(0.2, 5.0)];
            let amp = r.uniform(0.05, 0.3) * if r.next_f64() < 0.5 { 1.0 } else { -1.0 };
            let direction = if r.next_f64() < 0.5 { 1.0 } else { -1.0 };
            let (base, duration) = (r.uniform(0.1, 10.0), r.uniform(0.1, 20.0));
            let cycle = ShapeCycle::new(masses, base, amp, duration, direction).unwrap();
            let h = 1e-3 * duration;
            for k in 0..=10 {
                let t = duration * (f64::from(k) / 10.0);
                let at = |steps: f64| cycle.lab_positions(t + steps * h).unwrap();
                let p = at(0.0);
                let diff = |n: f64| {
                    let (plus, minus) = (at(n), at(-n));
                    std::array::from_fn::<[f64; 2], 3, _>(|i| [plus[i][0] - minus[i][0], plus[i][1] - minus[i][1]])
                };
                let (d1, d2, d3) = (diff(1.0), diff(2.0), diff(3.0));
                let (mut spin, mut scale, mut centre) = (0.0, 0.0, [0.0; 2]);
                for i in 0..3 {
                    let v: [f64; 2] =
                        std::array::from_fn(|c| (45.0 * d1[i][c] - 9.0 * d2[i][c] + d3[i][c]) / (60.0 * h));
                    spin += masses[i] * (p[i][0] * v[1] - p[i][1] * v[0]);
                    scale += masses[i] * p[i][0].hypot(p[i][1]) * v[0].hypot(v[1]);
                    centre = [centre[0] + masses[i] * p[i][0], centre[1] + masses[i] * p[i][1]];
                }
                worst = worst.max((spin / scale).abs());
                assert!(centre[0].hypot(centre[1]) < 1e-14 * base * masses.iter().sum::<f64>(), "{centre:?}");
            }
        }
        println!("cat: max |L| / Σ m|r||ṙ| along the motion = {worst:e}");
        assert!(worst < 1e-10, "{worst:e}");
    }

    #[test]
    fn the_net_rotation_is_a_geometric_phase() {
        // Independent of the duration, of the overall mass scale and of the size L, and
        // reversed with the cycle. The integrals differ only in rounding: 1e-12 relative
        // (measured 2.1e-14 for the duration, 8.9e-15 for reversal).
        let mut r = SplitMix64::from_text("cat/phase");
        let (mut worst_time, mut worst_reverse): (f64, f64) = (0.0, 0.0);
        for _ in 0..100 {
            let masses = [r.uniform(0.2, 5.0), r.uniform(0.2, 5.0), r.uniform(0.2, 5.0)];
            let (base, amp) = (r.uniform(0.1, 10.0), r.uniform(0.01, 0.3));
            let reference = net_rotation(masses, base, amp, 1.0, 1.0).unwrap();
            assert!(reference.abs() > 1e-8, "{reference}");
            for duration in [1e-3, 0.37, 50.0, 1e4] {
                let other = net_rotation(masses, base, amp, duration, 1.0).unwrap();
                worst_time = worst_time.max((other / reference - 1.0).abs());
            }
            let reversed = net_rotation(masses, base, amp, 2.5, -1.0).unwrap();
            worst_reverse = worst_reverse.max((reversed / reference + 1.0).abs());
            let scaled = net_rotation(masses.map(|m| 3.0 * m), 7.0 * base, amp, 1.0, 1.0).unwrap();
            assert!((scaled / reference - 1.0).abs() < 1e-12, "{scaled} vs {reference}");
        }
        println!("cat: duration independence {worst_time:e}, reversal {worst_reverse:e}");
        assert!(worst_time < 1e-12 && worst_reverse < 1e-12, "{worst_time:e} {worst_reverse:e}");
    }

    #[test]
    fn small_cycles_rotate_by_the_enclosed_area() {
        // The net rotation is even in A (A → −A is the same loop started half a cycle later)
        // and ∝ A² for small A (the area of the loop in shape space), so the ratio for 2A and
        // A is 4(1 + O(A²)). Measured: 4 + 6.6e-4 at A = 0.01, 4 + 6.6e-6 at A = 0.001.
        let masses = [1.0, 2.0, 3.0];
        assert_eq!(net_rotation(masses, 1.0, 0.0, 1.0, 1.0), Ok(0.0));
        for (amp, allowed) in [(1e-2, 1e-2), (1e-3, 1e-4)] {
            let (one, two) = (
                net_rotation(masses, 1.0, amp, 1.0, 1.0).unwrap(),
                net_rotation(masses, 1.0, 2.0 * amp, 1.0, 1.0).unwrap(),
            );
            let minus = net_rotation(masses, 1.0, -amp, 1.0, 1.0).unwrap();
            println!("A = {amp}: Δφ = {one:e}, Δφ(2A)/Δφ(A) = {}", two / one);
            assert!((two / one - 4.0).abs() < allowed, "{}", two / one);
            assert!((minus / one - 1.0).abs() < 1e-9, "{minus} vs {one}");
        }
    }

    #[test]
    fn the_masses_matter() {
        // Equal and unequal masses both turn, by different amounts.
        let equal = net_rotation([1.0; 3], 1.0, 0.25, 1.0, 1.0).unwrap();
        let unequal = net_rotation([1.0, 4.0, 0.5], 1.0, 0.25, 1.0, 1.0).unwrap();
        println!("cat, A = 0.25: equal masses {equal:.12}, masses (1, 4, 0.5) {unequal:.12}");
        assert!(equal.abs() > 1e-3 && unequal.abs() > 1e-3 && (equal - unequal).abs() > 1e-3);
    }

    /// An independent body frame (vertex 2 at the origin, vertex 3 on the +x axis, vertex 1
    /// above it) written separately, with its own zero-angular-momentum integral.
    fn net_rotation_other_gauge(masses: [f64; 3], base: f64, amp: f64) -> f64 {
        let frame = |t: Dual64| -> [[Dual64; 2]; 3] {
            let (sin, cos) = (t * TAU).sin_cos();
            let (l12, l23, l31) = ((cos * amp + 1.0) * base, (sin * amp + 1.0) * base, Dual64::from(base));
            // Vertex 1 at distance l12 from 2 and l31 from 3, above the 2→3 axis: 2, 3, 1 and
            // so 1, 2, 3 counter-clockwise, as in the core's frame (the mirror image would
            // turn the other way).
            let x1 = (l12 * l12 + l23 * l23 - l31 * l31) / (l23 * 2.0);
            let y1 = (l12 * l12 - x1 * x1).sqrt();
            let zero = Dual64::from(0.0);
            let v = [[x1, y1], [zero, zero], [l23, zero]];
            let total: f64 = masses.iter().sum();
            let c: [Dual64; 2] =
                std::array::from_fn(|k| (v[0][k] * masses[0] + v[1][k] * masses[1] + v[2][k] * masses[2]) / total);
            v.map(|p| [p[0] - c[0], p[1] - c[1]])
        };
        let rate = |t: f64| {
            let b = frame(Dual64::new(t, 1.0));
            let spin: f64 = (0..3).map(|i| masses[i] * (b[i][0].re * b[i][1].eps - b[i][1].re * b[i][0].eps)).sum();
            let inertia: f64 = (0..3).map(|i| masses[i] * (b[i][0].re.powi(2) + b[i][1].re.powi(2))).sum();
            -spin / inertia
        };
        integrate(rate, 0.0, 1.0, 1e-14).unwrap()
    }

    #[test]
    fn the_net_rotation_does_not_depend_on_the_body_frame() {
        // The two frames differ by a rotation that is a single-valued function of the shape,
        // so over a closed cycle they turn by the same angle (measured 1.2e-14 relative).
        let mut r = SplitMix64::from_text("cat/gauge");
        let mut worst: f64 = 0.0;
        for _ in 0..50 {
            let masses = [r.uniform(0.2, 5.0), r.uniform(0.2, 5.0), r.uniform(0.2, 5.0)];
            let amp = r.uniform(0.02, 0.6);
            let core = net_rotation(masses, 1.0, amp, 1.0, 1.0).unwrap();
            let other = net_rotation_other_gauge(masses, 1.0, amp);
            worst = worst.max((other / core - 1.0).abs());
        }
        println!("cat: two body frames agree to {worst:e}");
        assert!(worst < 1e-12, "{worst:e}");
    }

    #[test]
    fn bad_parameters_are_domain_errors() {
        let ok = |m: [f64; 3], l: f64, a: f64, t: f64, d: f64| net_rotation(m, l, a, t, d);
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(ok([1.0, bad, 1.0], 1.0, 0.1, 1.0, 1.0).is_err());
            assert!(ok([1.0; 3], bad, 0.1, 1.0, 1.0).is_err());
            assert!(ok([1.0; 3], 1.0, 0.1, bad, 1.0).is_err());
        }
        for bad in [0.0, 0.5, 2.0, f64::NAN] {
            assert!(ok([1.0; 3], 1.0, 0.1, 1.0, bad).is_err());
        }
        for bad in [FRAC_1_SQRT_2, -0.75, 1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(ok([1.0; 3], 1.0, bad, 1.0, 1.0), Err(CoreError::Domain(_))), "A = {bad}");
        }
        // Close to the limit the triangle flattens once per cycle; still a finite answer. The
        // ends of the double range in masses and size change nothing.
        let near_flat = ok([1.0; 3], 1.0, 0.7, 1.0, 1.0).unwrap();
        assert!(near_flat.is_finite());
        let reference = ok([1.0, 2.0, 3.0], 1.0, 0.2, 1.0, 1.0).unwrap();
        for (scale, base) in [(1e300, 1e300), (1e-300, 1e-300), (1e307, 5e-324)] {
            let extreme = ok([scale, 2.0 * scale, 3.0 * scale], base, 0.2, 1.0, 1.0).unwrap();
            assert!((extreme / reference - 1.0).abs() < 1e-15, "{scale:e} {base:e}: {extreme}");
        }
        let msg = format!("{}", ok([1.0, 1.0, -2.0], 1.0, 0.1, 1.0, 1.0).unwrap_err());
        assert!(msg.contains("m3 = -2"), "{msg}");
        let cycle = ShapeCycle::new([1.0; 3], 1.0, 0.1, 1.0, 1.0).unwrap();
        assert!(cycle.orientation(f64::NAN).is_err() && cycle.lab_positions(f64::INFINITY).is_err());
    }
}
