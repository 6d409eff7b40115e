//! Operators that call one routine of the core on plain numbers: optics by least time, the
//! catenary, the loop ride, the zero-angular-momentum shape cycle, virial averages, Kepler
//! elements and orbits in the angle (Binet), the adiabatic ramp, Kapitza's pendulum by Floquet multipliers, quaternions,
//! inertia tensors, centres of mass on a sphere, the symmetric top, the intermediate-axis flip and rotation matrices.
//!
//! Each is a [`Routine`] (which routine, and which of its outputs) behind one [`Model`]; the
//! slots are the routine's arguments by the names exercise files use.

use super::{Model, ModelError, Shape, Slot, Value};
use crate::physics::quaternion::Quaternion;
use crate::physics::{
    CoreError, adiabatic, catenary, flip, floquet, inertia, kepler, loop_ride, optics, rigid_body, rotation,
    shape_cycle, sphere, top, virial,
};
use serde::Deserialize;

/// What the `catenary` operator reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CatenaryOutput {
    /// c in `y = c cosh(x/c)`.
    C,
    /// The depth of the lowest point below the poles.
    Sag,
}

/// What the `virial` operator reports: time averages over whole radial periods.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VirialOutput {
    Kinetic,
    Potential,
    /// ⟨T⟩/⟨U⟩.
    Ratio,
    /// ⟨T⟩ + ⟨U⟩.
    Energy,
}

/// What the `kepler` operator reports, measured on the integrated orbit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum KeplerOutput {
    A,
    E,
    Period,
    RMin,
    RMax,
    /// |A|/(μk), the length of the Laplace-Runge-Lenz vector in the notes' scaling.
    RungeLenz,
}

/// What the `adiabatic` operator reports at the end of the ramp.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AdiabaticOutput {
    Energy,
    /// E/ω.
    Invariant,
}

/// What the `inertia` operator reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InertiaOutput {
    /// The tensor, row by row.
    Tensor,
    /// The principal moments, ascending.
    Principal,
}

/// What the `top.free` operator reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TopOutput {
    /// φ̇, the turning of the symmetry axis about J.
    Precession,
    /// ψ̇ in the notes' convention.
    BodyRate,
    /// θ between the symmetry axis and J.
    ConeAngle,
}

/// What `rotation.product` reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ProductOutput {
    /// The product matrix, row by row.
    #[default]
    Matrix,
    /// Its rotation angle in [0, π], from the trace.
    Angle,
}

/// A coordinate axis of a factor of `rotation.product`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    fn unit(self) -> [f64; 3] {
        match self {
            Axis::X => [1.0, 0.0, 0.0],
            Axis::Y => [0.0, 1.0, 0.0],
            Axis::Z => [0.0, 0.0, 1.0],
        }
    }
}

/// Which routine, with the choices that fix its output.
#[derive(Debug, Clone, PartialEq)]
pub enum Routine {
    SnellRatio,
    FermatCrossing,
    ReflectionPoint,
    Catenary(CatenaryOutput),
    LoopHighG,
    ShapeCycle,
    Virial(VirialOutput),
    Kepler(KeplerOutput),
    EscapeAngle,
    OrbitRadius,
    Adiabatic(AdiabaticOutput),
    KapitzaInverted,
    QuaternionProduct,
    QuaternionConjugate,
    QuaternionInverse,
    QuaternionRotate,
    QuaternionMatrix,
    Inertia {
        points: usize,
        output: InertiaOutput,
    },
    FreeTop(TopOutput),
    SleepingTop,
    FlipInterval,
    EulerRhs,
    AxisAngle,
    /// Three equal masses on a sphere joined pairwise along geodesics, points numbered from 1.
    SphereCentre {
        order: [usize; 3],
        compare: Option<[usize; 3]>,
    },
    RotationProduct {
        axes: Vec<Axis>,
        output: ProductOutput,
    },
}

/// Most point masses an `inertia` model takes (the slots are spelled out per point).
pub const MAX_POINTS: usize = 12;

#[derive(Debug)]
pub struct RoutineModel {
    routine: Routine,
    op: &'static str,
    slots: Vec<Slot>,
}

fn names(list: &[&str]) -> Vec<Slot> {
    list.iter().map(|n| Slot::new(*n)).collect()
}

fn positive(list: &[&str]) -> Vec<Slot> {
    list.iter().map(|n| Slot::positive(*n)).collect()
}

impl RoutineModel {
    pub fn new(routine: Routine) -> Result<Self, String> {
        use Routine as R;
        let (op, slots) = match &routine {
            R::SnellRatio => ("optics.snell_ratio", positive(&["h1", "h2", "d", "v1", "v2"])),
            R::FermatCrossing => ("optics.fermat_crossing", positive(&["h1", "h2", "d", "v1", "v2"])),
            R::ReflectionPoint => ("optics.reflection_point", positive(&["h1", "h2", "d"])),
            R::Catenary(_) => ("catenary", positive(&["a", "length"])),
            R::LoopHighG => {
                let mut s = positive(&["R", "g"]);
                s.push(Slot::with_default("threshold", 3.0));
                ("loop.high_g_time", s)
            }
            R::ShapeCycle => {
                let mut s = positive(&["m1", "m2", "m3", "L", "A"]);
                s.push(Slot { positive: true, ..Slot::with_default("duration", 1.0) });
                s.push(Slot::with_default("direction", 1.0));
                ("cat.net_rotation", s)
            }
            R::Virial(_) => {
                let mut s = positive(&["m"]);
                s.extend(names(&["k", "n"]));
                s.extend(positive(&["r0"]));
                s.extend(names(&["v0"]));
                ("virial", s)
            }
            R::Kepler(_) => {
                let mut s = positive(&["mu", "k", "r0"]);
                s.extend(names(&["vr0", "vt0"]));
                ("kepler", s)
            }
            R::EscapeAngle => ("orbit.escape_angle", positive(&["mu", "k", "rp", "vp"])),
            R::OrbitRadius => {
                let mut s = positive(&["mu", "k", "rp", "vp"]);
                s.push(Slot::new("phi"));
                ("orbit.radius", s)
            }
            R::Adiabatic(_) => ("adiabatic", positive(&["m", "E0", "omega0", "omega1", "tau"])),
            R::KapitzaInverted => ("kapitza.inverted", positive(&["a_over_l", "ratio2"])),
            R::QuaternionProduct => ("quaternion.product", names(&["a1", "b1", "c1", "d1", "a2", "b2", "c2", "d2"])),
            R::QuaternionConjugate => ("quaternion.conjugate", names(&["a", "b", "c", "d"])),
            R::QuaternionInverse => ("quaternion.inverse", names(&["a", "b", "c", "d"])),
            R::QuaternionRotate => ("quaternion.rotate", names(&["a", "b", "c", "d", "vx", "vy", "vz"])),
            R::QuaternionMatrix => ("quaternion.matrix", names(&["a", "b", "c", "d"])),
            R::Inertia { points, .. } => {
                if *points == 0 || *points > MAX_POINTS {
                    return Err(format!("inertia: points must be between 1 and {MAX_POINTS}, not {points}"));
                }
                let mut s = Vec::new();
                for i in 1..=*points {
                    s.push(Slot::positive(format!("m{i}")));
                    s.extend(["x", "y", "z"].iter().map(|c| Slot::new(format!("{c}{i}"))));
                }
                s.extend(["ax", "ay", "az"].iter().map(|c| Slot::with_default(*c, 0.0)));
                ("inertia", s)
            }
            R::FreeTop(_) => {
                let mut s = positive(&["I1", "I3"]);
                s.extend(names(&["w1", "w2", "w3"]));
                ("top.free", s)
            }
            R::SleepingTop => {
                let mut s = positive(&["I1", "I3", "m", "g", "l"]);
                s.push(Slot::new("omega3"));
                ("top.sleeping", s)
            }
            R::FlipInterval => {
                let mut s = positive(&["I1", "I2", "I3"]);
                s.extend(names(&["omega0", "eps"]));
                ("rigid_body.flip_interval", s)
            }
            R::EulerRhs => {
                let mut s = positive(&["I1", "I2", "I3"]);
                s.extend(names(&["w1", "w2", "w3"]));
                ("rigid_body.euler_rhs", s)
            }
            R::AxisAngle => ("rotation.axis_angle", names(&["ux", "uy", "uz", "angle"])),
            R::SphereCentre { order, compare } => {
                for o in std::iter::once(order).chain(compare) {
                    let mut sorted = *o;
                    sorted.sort_unstable();
                    if sorted != [1, 2, 3] {
                        return Err(format!(
                            "sphere.centre_of_mass: an order lists the points 1, 2, 3 once each, not {o:?}"
                        ));
                    }
                }
                let mut s = names(&["theta1", "phi1", "theta2", "phi2", "theta3", "phi3"]);
                s.push(Slot { positive: true, ..Slot::with_default("R", 1.0) });
                ("sphere.centre_of_mass", s)
            }
            R::RotationProduct { axes, .. } => {
                if axes.is_empty() || axes.len() > 8 {
                    return Err(format!("rotation.product: between 1 and 8 axes, not {}", axes.len()));
                }
                ("rotation.product", (1..=axes.len()).map(|i| Slot::new(format!("angle{i}"))).collect())
            }
        };
        Ok(Self { routine, op, slots })
    }
}

fn numbers(v: impl Into<Vec<f64>>) -> Result<Value, ModelError> {
    Ok(Value::Numbers(v.into()))
}

fn rows(m: &rotation::Mat3<f64>) -> Result<Value, ModelError> {
    numbers(m.iter().flatten().copied().collect::<Vec<_>>())
}

fn choice(yes: bool, if_yes: &str, if_no: &str) -> Result<Value, ModelError> {
    Ok(Value::Choice(if yes { if_yes } else { if_no }.to_string()))
}

fn quaternion(x: &[f64]) -> Quaternion {
    Quaternion::new(x[0], x[1], x[2], x[3])
}

fn components(q: Quaternion) -> Result<Value, ModelError> {
    numbers([q.w, q.x, q.y, q.z])
}

/// The unit vector along `u`; Err for the zero vector.
fn unit(u: [f64; 3]) -> Result<[f64; 3], ModelError> {
    let n = u.iter().map(|c| c * c).sum::<f64>().sqrt();
    if n == 0.0 || !n.is_finite() {
        return Err(CoreError::Domain(format!("the axis {u:?} must be a non-zero finite vector")).into());
    }
    Ok(u.map(|c| c / n))
}

impl Model for RoutineModel {
    fn op(&self) -> &str {
        self.op
    }

    fn slots(&self) -> &[Slot] {
        &self.slots
    }

    fn output(&self) -> Shape {
        use Routine as R;
        match &self.routine {
            R::KapitzaInverted | R::SleepingTop => Shape::Choice,
            R::QuaternionProduct | R::QuaternionConjugate | R::QuaternionInverse => Shape::Numbers(4),
            R::QuaternionRotate | R::EulerRhs | R::SphereCentre { compare: None, .. } => Shape::Numbers(3),
            R::QuaternionMatrix | R::AxisAngle => Shape::Numbers(9),
            R::Inertia { output: InertiaOutput::Tensor, .. } => Shape::Numbers(9),
            R::Inertia { output: InertiaOutput::Principal, .. } => Shape::Numbers(3),
            R::RotationProduct { output: ProductOutput::Matrix, .. } => Shape::Numbers(9),
            _ => Shape::Numbers(1),
        }
    }

    fn compute(&self, x: &[f64]) -> Result<Value, ModelError> {
        use Routine as R;
        match &self.routine {
            R::SnellRatio => numbers([optics::snell_ratio(x[0], x[1], x[2], x[3], x[4])?]),
            R::FermatCrossing => numbers([optics::fermat_crossing(x[0], x[1], x[2], x[3], x[4])?]),
            R::ReflectionPoint => numbers([optics::reflection_point(x[0], x[1], x[2])?]),
            R::Catenary(out) => {
                let c = catenary::catenary(x[0], x[1])?;
                numbers([match out {
                    CatenaryOutput::C => c.c,
                    CatenaryOutput::Sag => c.sag,
                }])
            }
            R::LoopHighG => numbers([loop_ride::high_g_time(x[0], x[1], x[2])?]),
            R::ShapeCycle => numbers([shape_cycle::net_rotation([x[0], x[1], x[2]], x[3], x[4], x[5], x[6])?]),
            R::Virial(out) => {
                let a = virial::time_averages(x[0], x[1], x[2], x[3], x[4])?;
                numbers([match out {
                    VirialOutput::Kinetic => a.kinetic,
                    VirialOutput::Potential => a.potential,
                    VirialOutput::Ratio => a.kinetic / a.potential,
                    VirialOutput::Energy => a.energy,
                }])
            }
            R::Kepler(out) => {
                let e = kepler::orbit_elements(x[0], x[1], x[2], x[3], x[4])?;
                numbers([match out {
                    KeplerOutput::A => e.a,
                    KeplerOutput::E => e.e,
                    KeplerOutput::Period => e.period,
                    KeplerOutput::RMin => e.r_min,
                    KeplerOutput::RMax => e.r_max,
                    KeplerOutput::RungeLenz => e.runge_lenz,
                }])
            }
            R::EscapeAngle => numbers([kepler::escape_angle(x[0], x[1], x[2], x[3])?]),
            R::OrbitRadius => numbers([kepler::radius_at_angle(x[0], x[1], x[2], x[3], x[4])?]),
            R::Adiabatic(out) => {
                let r = adiabatic::slow_ramp(x[0], x[1], x[2], x[3], x[4])?;
                numbers([match out {
                    AdiabaticOutput::Energy => r.e_final,
                    AdiabaticOutput::Invariant => r.invariant_final,
                }])
            }
            R::KapitzaInverted => choice(floquet::kapitza_inverted(x[0], x[1])?.stable, "stable", "unstable"),
            R::QuaternionProduct => components(quaternion(x) * quaternion(&x[4..])),
            R::QuaternionConjugate => components(quaternion(x).conjugate()),
            R::QuaternionInverse => components(quaternion(x).inverse()?),
            R::QuaternionRotate => numbers(quaternion(x).rotate([x[4], x[5], x[6]])?),
            R::QuaternionMatrix => rows(&quaternion(x).to_matrix()?),
            R::Inertia { points, output } => {
                let masses: Vec<f64> = (0..*points).map(|i| x[4 * i]).collect();
                let positions: Vec<[f64; 3]> =
                    (0..*points).map(|i| [x[4 * i + 1], x[4 * i + 2], x[4 * i + 3]]).collect();
                let about = [x[4 * points], x[4 * points + 1], x[4 * points + 2]];
                let tensor = inertia::point_masses(&masses, &positions, about)?;
                match output {
                    InertiaOutput::Tensor => numbers(tensor.transpose().iter().copied().collect::<Vec<_>>()),
                    InertiaOutput::Principal => {
                        let (mut moments, _) = inertia::principal(&tensor)?;
                        moments.sort_by(f64::total_cmp);
                        numbers(moments)
                    }
                }
            }
            R::FreeTop(out) => {
                let t = top::free_top(x[0], x[1], [x[2], x[3], x[4]])?;
                numbers([match out {
                    TopOutput::Precession => t.precession_rate,
                    TopOutput::BodyRate => t.body_rate,
                    TopOutput::ConeAngle => t.cone_angle,
                }])
            }
            R::SleepingTop => {
                choice(top::sleeping_top_stable(x[0], x[1], x[2], x[3], x[4], x[5])?, "stable", "unstable")
            }
            R::FlipInterval => numbers([flip::flip_interval(x[0], x[1], x[2], x[3], x[4])?]),
            R::EulerRhs => {
                // Equal moments are fine here (a symmetric body); the slots are positive.
                numbers(rigid_body::euler_rhs(rigid_body::Moments([x[0], x[1], x[2]]), [x[3], x[4], x[5]]))
            }
            R::SphereCentre { order, compare } => {
                let points = [0, 1, 2].map(|i| sphere::from_angles(x[2 * i], x[2 * i + 1]));
                let centre = |o: &[usize; 3]| sphere::pairwise_centre(points, o.map(|k| k - 1));
                match compare {
                    None => numbers(centre(order)?),
                    Some(other) => numbers([x[6] * sphere::angle(centre(order)?, centre(other)?)]),
                }
            }
            R::AxisAngle => rows(&rotation::rot_axis(unit([x[0], x[1], x[2]])?, x[3])),
            R::RotationProduct { axes, output } => {
                let mut r = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
                for (axis, &angle) in axes.iter().zip(x) {
                    r = rotation::mat_mul(&r, &rotation::rot_axis(axis.unit(), angle));
                }
                match output {
                    ProductOutput::Matrix => rows(&r),
                    ProductOutput::Angle => numbers([rotation::rotation_angle(&r)]),
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(r: Routine, x: &[f64]) -> Result<Value, ModelError> {
        let m = RoutineModel::new(r).unwrap();
        assert_eq!(m.slots().len(), x.len(), "{}", m.op());
        super::super::compute_checked(&m, x)
    }

    fn num(r: Routine, x: &[f64]) -> Vec<f64> {
        run(r, x).unwrap().numbers().to_vec()
    }

    #[test]
    fn each_output_matches_its_closed_form() {
        // Catenary of the curriculum: poles at ±1, length 3.
        let c = num(Routine::Catenary(CatenaryOutput::C), &[1.0, 3.0])[0];
        assert!((c - 0.616_47).abs() < 5e-6, "{c}");
        // Loop ride: 2 ln cot(θ0/4) √(R/g), cos θ0 = −1/3.
        let theta0 = (-1.0f64 / 3.0).acos();
        let closed = 2.0 * (1.0 / (theta0 / 4.0).tan()).ln() * (2.0f64 / 9.81).sqrt();
        let t = num(Routine::LoopHighG, &[2.0, 9.81, 3.0])[0];
        assert!((t - closed).abs() < 1e-9 * closed, "{t} {closed}");
        // Virial: oscillator ⟨T⟩/⟨U⟩ = 1, gravity −1/2.
        let r = num(Routine::Virial(VirialOutput::Ratio), &[1.3, 0.7, 2.0, 1.1, 0.4])[0];
        assert!((r - 1.0).abs() < 1e-9, "{r}");
        let r = num(Routine::Virial(VirialOutput::Ratio), &[1.0, -1.0, -1.0, 1.0, 0.8])[0];
        assert!((r + 0.5).abs() < 1e-9, "{r}");
        // Kepler: a = −k/(2E).
        let (mu, k, r0, vr, vt) = (1.2, 2.0, 1.0, 0.3, 1.1);
        let energy = 0.5 * mu * (vr * vr + vt * vt) - k / r0;
        let a = num(Routine::Kepler(KeplerOutput::A), &[mu, k, r0, vr, vt])[0];
        assert!((a + k / (2.0 * energy)).abs() < 1e-8 * a, "{a}");
        // Quaternions: ij = k, inverse q*/|q|².
        assert_eq!(num(Routine::QuaternionProduct, &[0., 1., 0., 0., 0., 0., 1., 0.]), vec![0., 0., 0., 1.]);
        let inv = num(Routine::QuaternionInverse, &[1.0, 2.0, 0.0, 2.0]);
        assert_eq!(inv, vec![1.0 / 9.0, -2.0 / 9.0, 0.0, -2.0 / 9.0]);
        // Inertia of two unit masses at ±x about the origin: diag(0, 2, 2).
        let i = num(
            Routine::Inertia { points: 2, output: InertiaOutput::Tensor },
            &[1., 1., 0., 0., 1., -1., 0., 0., 0., 0., 0.],
        );
        assert_eq!(i, vec![0., 0., 0., 0., 2., 0., 0., 0., 2.]);
        // Rz(π/2) Rx(π/2) is a rotation by 2π/3.
        let angle = num(
            Routine::RotationProduct { axes: vec![Axis::Z, Axis::X], output: ProductOutput::Angle },
            &[std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2],
        )[0];
        assert!((angle - 2.0 * std::f64::consts::FRAC_PI_3).abs() < 1e-12);
        // An axis given unnormalized is normalized: R(1,1,1) = (1,1,1).
        let m = num(Routine::AxisAngle, &[1.0, 1.0, 1.0, 0.9]);
        for row in m.chunks(3) {
            assert!((row.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        }
        // Euler's equations: I1 ω̇1 = (I2 − I3) ω2 ω3.
        let w = num(Routine::EulerRhs, &[1.0, 2.0, 3.0, 0.5, 0.7, 1.1]);
        assert!((w[0] - (2.0 - 3.0) * 0.7 * 1.1).abs() < 1e-15);
        // Sphere: points 1 and 2 on the equator 0.6 apart, 3 at the pole; (12)3 lies on the
        // meridian φ = 0.3 at polar angle π/2 − (π/2)/3, and R scales the separation.
        let pts = [std::f64::consts::FRAC_PI_2, 0.0, std::f64::consts::FRAC_PI_2, 0.6, 0.0, 0.0, 2.0];
        let c = num(Routine::SphereCentre { order: [1, 2, 3], compare: None }, &pts);
        let want = crate::physics::sphere::from_angles(std::f64::consts::FRAC_PI_3, 0.3);
        assert!(c.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-15), "{c:?}");
        let d1 = num(Routine::SphereCentre { order: [1, 2, 3], compare: Some([2, 3, 1]) }, &pts)[0];
        let mut unit_radius = pts;
        unit_radius[6] = 1.0;
        let d2 = num(Routine::SphereCentre { order: [1, 2, 3], compare: Some([2, 3, 1]) }, &unit_radius)[0];
        assert!(d1 > 1e-3 && (d1 - 2.0 * d2).abs() < 1e-15, "{d1} {d2}");
    }

    #[test]
    fn choices_and_refusals() {
        assert_eq!(run(Routine::KapitzaInverted, &[0.1, 0.001]).unwrap(), Value::Choice("stable".into()));
        assert_eq!(run(Routine::KapitzaInverted, &[0.1, 0.02]).unwrap(), Value::Choice("unstable".into()));
        assert_eq!(
            run(Routine::SleepingTop, &[1.0, 0.5, 1.0, 9.8, 0.1, 0.0]).unwrap(),
            Value::Choice("unstable".into())
        );
        assert!(run(Routine::QuaternionInverse, &[0.0; 4]).is_err());
        assert!(run(Routine::AxisAngle, &[0.0, 0.0, 0.0, 1.0]).is_err());
        assert!(matches!(
            run(Routine::Catenary(CatenaryOutput::Sag), &[-1.0, 3.0]),
            Err(ModelError::NotPositive { .. })
        ));
        assert!(RoutineModel::new(Routine::Inertia { points: 0, output: InertiaOutput::Tensor }).is_err());
        assert!(RoutineModel::new(Routine::SphereCentre { order: [1, 1, 3], compare: None }).is_err());
        assert!(RoutineModel::new(Routine::SphereCentre { order: [1, 2, 3], compare: Some([0, 1, 2]) }).is_err());
        let antipodal = [0.0, 0.0, std::f64::consts::PI, 0.0, 1.0, 1.0, 1.0];
        let e = run(Routine::SphereCentre { order: [1, 2, 3], compare: None }, &antipodal).unwrap_err();
        assert!(e.to_string().contains("antipodal"), "{e}");
    }
}
