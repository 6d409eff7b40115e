//! Points on a sphere and the centre of mass built from geodesics (notes, Example 4.4 and
//! Exercise 4.5).
//!
//! On a sphere there is no vector sum of positions, so a "centre of mass" has to be built
//! from geodesics: two equal masses sit at the midpoint of the shorter great-circle arc, a
//! third joins that pair at one third of the way along the arc from the pair to it (the
//! weights 2 : 1 on a line). In flat space the order of these steps does not matter; on the
//! sphere it does, and the construction fails for antipodal points, where every great
//! circle through them is a geodesic.
//!
//! Points are unit vectors. The point a fraction f along the arc is computed by the
//! spherical interpolation `(sin((1−f)w) a + sin(f w) b)/sin w` with the angle
//! `w = atan2(|a×b|, a·b)`, which keeps full precision for nearly equal points (where
//! `acos(a·b)` loses half the digits).

use super::CoreError;

type Vec3 = [f64; 3];

fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn norm(a: Vec3) -> f64 {
    dot(a, a).sqrt()
}

/// The unit vector at polar angle θ (from +z) and azimuth φ.
pub fn from_angles(theta: f64, phi: f64) -> Vec3 {
    [theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos()]
}

/// The angle between two unit vectors, in [0, π], accurate for nearly equal and nearly
/// opposite vectors alike.
pub fn angle(a: Vec3, b: Vec3) -> f64 {
    norm(cross(a, b)).atan2(dot(a, b))
}

/// The point a fraction `f` of the way from `a` to `b` along the shorter great-circle arc.
///
/// Err when the arc is not unique: `a` and `b` antipodal (Example 4.4), or not unit vectors.
pub fn along_geodesic(a: Vec3, b: Vec3, f: f64) -> Result<Vec3, CoreError> {
    for p in [a, b] {
        if !p.iter().all(|c| c.is_finite()) || (norm(p) - 1.0).abs() > 1e-9 {
            return Err(CoreError::Domain(format!("{p:?} is not a unit vector on the sphere")));
        }
    }
    let w = angle(a, b);
    if w == 0.0 {
        return Ok(a);
    }
    // Within 1e-8 of π the direction of the arc is decided by rounding.
    if std::f64::consts::PI - w < 1e-8 {
        return Err(CoreError::Domain(
            "the two points are antipodal: every great circle through them is a geodesic, so the arc between \
             them (and its midpoint) is not defined"
                .into(),
        ));
    }
    let (s, ca, cb) = (w.sin(), ((1.0 - f) * w).sin(), (f * w).sin());
    let p = [0, 1, 2].map(|i| (ca * a[i] + cb * b[i]) / s);
    // Renormalize away the last rounding so that repeated steps stay on the sphere.
    let n = norm(p);
    Ok(p.map(|c| c / n))
}

/// The centre of mass of three equal masses at `points` built pairwise along geodesics:
/// `order[0]` and `order[1]` first (their midpoint carries weight 2), then `order[2]`, one
/// third of the way from that midpoint. `order` is a permutation of 0, 1, 2.
pub fn pairwise_centre(points: [Vec3; 3], order: [usize; 3]) -> Result<Vec3, CoreError> {
    let mut seen = [false; 3];
    for &i in &order {
        if i > 2 || std::mem::replace(&mut seen[i], true) {
            return Err(CoreError::Domain(format!("order {order:?} must list each of the three points once")));
        }
    }
    let pair = along_geodesic(points[order[0]], points[order[1]], 0.5)?;
    along_geodesic(pair, points[order[2]], 1.0 / 3.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64 as Rng;

    fn random_point(rng: &mut Rng) -> Vec3 {
        from_angles(rng.uniform(0.2, 2.9), rng.uniform(-3.0, 3.0))
    }

    #[test]
    fn midpoint_is_the_normalized_sum_and_equidistant() {
        let mut rng = Rng::new(41);
        for _ in 0..200 {
            let (a, b) = (random_point(&mut rng), random_point(&mut rng));
            if angle(a, b) > 3.0 {
                continue;
            }
            let m = along_geodesic(a, b, 0.5).unwrap();
            let s = [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
            let n = norm(s);
            for i in 0..3 {
                assert!((m[i] - s[i] / n).abs() < 1e-14, "{a:?} {b:?}");
            }
            assert!((angle(a, m) - angle(m, b)).abs() < 1e-13);
        }
    }

    #[test]
    fn fraction_along_the_arc_splits_the_angle() {
        let mut rng = Rng::new(42);
        for _ in 0..200 {
            let (a, b, f) = (random_point(&mut rng), random_point(&mut rng), rng.uniform(0.0, 1.0));
            let w = angle(a, b);
            if w > 3.0 {
                continue;
            }
            let p = along_geodesic(a, b, f).unwrap();
            assert!((norm(p) - 1.0).abs() < 1e-15);
            assert!((angle(a, p) - f * w).abs() < 1e-12, "{f} {w}");
            assert!((angle(p, b) - (1.0 - f) * w).abs() < 1e-12);
            // On the great circle through a and b: p is in their plane.
            assert!(dot(p, cross(a, b)).abs() < 1e-13);
        }
    }

    #[test]
    fn antipodal_points_have_no_midpoint() {
        let e = along_geodesic([0.0, 0.0, 1.0], [0.0, 0.0, -1.0], 0.5).unwrap_err();
        assert!(e.to_string().contains("antipodal"), "{e}");
        assert!(along_geodesic([0.0, 0.0, 2.0], [1.0, 0.0, 0.0], 0.5).is_err());
        assert!(along_geodesic([f64::NAN, 0.0, 1.0], [1.0, 0.0, 0.0], 0.5).is_err());
    }

    #[test]
    fn the_order_matters_at_third_order_in_the_spread() {
        // Flat limit: three points within s of each other give centres that differ by O(s³);
        // halving s divides the difference by about 8.
        let base = |s: f64| {
            let p =
                [from_angles(1.0, 0.3), from_angles(1.0 + s, 0.3 + 0.3 * s), from_angles(1.0 + 0.2 * s, 0.3 + 1.1 * s)];
            angle(pairwise_centre(p, [0, 1, 2]).unwrap(), pairwise_centre(p, [1, 2, 0]).unwrap())
        };
        let (d1, d2) = (base(0.2), base(0.1));
        assert!(d1 > 1e-5, "{d1}");
        let ratio = d1 / d2;
        assert!((7.0..9.0).contains(&ratio), "{d1} {d2} {ratio}");
        // Closed form: three points at polar angle θ0, 120° apart in azimuth. The pair's
        // midpoint lies at polar angle θm with tan θm = tan θ0 cos 60° (a right spherical
        // triangle), on the great circle through the pole and the third point, so the centre
        // is |θm − (θm + θ0)/3| from the pole for every order, not at the pole.
        for theta0 in [0.05, 0.4, 1.2] {
            let p = [0.0, 2.0, 4.0].map(|k| from_angles(theta0, k * std::f64::consts::PI / 3.0));
            let theta_m = (0.5 * theta0.tan()).atan();
            let want = (theta_m - (theta_m + theta0) / 3.0).abs();
            for order in [[0, 1, 2], [1, 2, 0], [2, 0, 1], [1, 0, 2]] {
                let c = pairwise_centre(p, order).unwrap();
                assert!((angle(c, [0.0, 0.0, 1.0]) - want).abs() < 1e-13, "{theta0} {order:?}");
            }
        }
        assert!(pairwise_centre([from_angles(0.1, 0.0); 3], [0, 0, 1]).is_err());
    }
}
