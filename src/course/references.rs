//! Reference models: where an exercise meets the numeric core.
//!
//! Each model names its inputs (parameters, variables or free indices of the exercise, by
//! name) and computes the reference answer from their values by calling `physics`. The
//! loader checks that an exercise supplies every input and that the output has the shape
//! its answer kind needs; the checker calls [`Model::compute`] at every sample point.

use crate::physics::{CoreError, legendre, oscillations, rigid_body, rotation, tensor};

/// What a model returns at one point.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Numbers(Vec<f64>),
    Choice(String),
}

/// The shape of a model's output, checked against the answer kind at load time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    Numbers(usize),
    Choice,
}

pub struct Model {
    pub name: &'static str,
    pub inputs: &'static [&'static str],
    /// Inputs that must be positive. Checked before the core is called, so that a message
    /// names the exercise's own symbol (`l`), not an argument of the core routine (`l1`).
    pub positive: &'static [&'static str],
    pub output: Shape,
    pub doc: &'static str,
    /// Inputs in the order of [`Model::inputs`].
    pub compute: fn(&[f64]) -> Result<Value, CoreError>,
}

impl std::fmt::Debug for Model {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Model").field("name", &self.name).finish()
    }
}

fn one(x: f64) -> Result<Value, CoreError> {
    Ok(Value::Numbers(vec![x]))
}

/// An index value given as a number: must be 1, 2 or 3.
fn index(x: f64) -> Result<usize, CoreError> {
    if [1.0, 2.0, 3.0].contains(&x) {
        Ok(x as usize)
    } else {
        Err(CoreError::Domain(format!("index value {x} is not 1, 2 or 3")))
    }
}

fn positive(name: &str, x: f64) -> Result<f64, CoreError> {
    if x > 0.0 && x.is_finite() { Ok(x) } else { Err(CoreError::Domain(format!("{name} = {x} must be positive"))) }
}

/// The moments with the middle one identified (0-based), for the stability models.
fn middle_axis(i: [f64; 3]) -> Result<(rigid_body::Moments, usize), CoreError> {
    let m = rigid_body::Moments::distinct(i, 1e-9)?;
    let unstable = rigid_body::unstable_axes(m)?;
    match unstable.as_slice() {
        [a] => Ok((m, *a)),
        _ => Err(CoreError::Domain(format!("expected one unstable axis for {i:?}, found {unstable:?}"))),
    }
}

pub static MODELS: &[Model] = &[
    Model {
        name: "kronecker.trace",
        inputs: &[],
        positive: &[],
        output: Shape::Numbers(1),
        doc: "δ_ii, summed: the dimension of space",
        compute: |_| one((1..=tensor::DIM).map(|i| tensor::delta(i, i)).sum()),
    },
    Model {
        name: "levi_civita.contract_one",
        inputs: &["j", "k", "l", "m"],
        positive: &[],
        output: Shape::Numbers(1),
        doc: "Σ_i ε_ijk ε_ilm at the given free indices",
        compute: |x| one(tensor::eps_eps_one(index(x[0])?, index(x[1])?, index(x[2])?, index(x[3])?)),
    },
    Model {
        name: "levi_civita.contract_two",
        inputs: &["k", "m"],
        positive: &[],
        output: Shape::Numbers(1),
        doc: "Σ_ij ε_ijk ε_ijm at the given free indices",
        compute: |x| one(tensor::eps_eps_two(index(x[0])?, index(x[1])?)),
    },
    Model {
        name: "levi_civita.contract_all",
        inputs: &[],
        positive: &[],
        output: Shape::Numbers(1),
        doc: "ε_ijk ε_ijk, all indices summed",
        compute: |_| one(tensor::eps_eps_all()),
    },
    Model {
        name: "legendre.quadratic_2d",
        inputs: &["M11", "M12", "M22", "p1", "p2"],
        positive: &[],
        output: Shape::Numbers(1),
        doc: "sup_v (p·v − ½ vᵀMv) for symmetric positive-definite M, by Newton's method",
        compute: |x| one(legendre::quadratic_form_2d([[x[0], x[1]], [x[1], x[2]]], [x[3], x[4]])?),
    },
    Model {
        name: "legendre.power",
        inputs: &["beta", "p"],
        positive: &[],
        output: Shape::Numbers(1),
        doc: "sup_v (p v − |v|^β/β), β > 1",
        compute: |x| one(legendre::power_over_exponent(x[0], x[1])?),
    },
    Model {
        name: "legendre.abs",
        inputs: &["p"],
        positive: &[],
        output: Shape::Numbers(1),
        doc: "sup_v (p v − |v|): 0 or +∞",
        compute: |x| one(legendre::absolute_value(x[0])?),
    },
    Model {
        name: "legendre.exp",
        inputs: &["p"],
        positive: &["p"],
        output: Shape::Numbers(1),
        doc: "sup_v (p v − e^v), p > 0",
        compute: |x| one(legendre::exponential(positive("p", x[0])?)?),
    },
    Model {
        name: "modes.double_pendulum_omega2",
        inputs: &["m", "l", "g"],
        positive: &["m", "l", "g"],
        output: Shape::Numbers(2),
        doc: "ω² of both modes of the equal double pendulum, ascending (generalized eigenproblem)",
        compute: |x| Ok(Value::Numbers(oscillations::double_pendulum(x[0], x[0], x[1], x[1], x[2])?.omega_squared)),
    },
    Model {
        name: "modes.double_pendulum_slow_shape",
        inputs: &["m", "l", "g"],
        positive: &["m", "l", "g"],
        output: Shape::Numbers(2),
        doc: "(θ1, θ2) amplitudes of the slower mode of the equal double pendulum",
        compute: |x| {
            let modes = oscillations::double_pendulum(x[0], x[0], x[1], x[1], x[2])?;
            Ok(Value::Numbers(modes.shapes[0].iter().copied().collect()))
        },
    },
    Model {
        name: "modes.double_pendulum_general_omega2",
        inputs: &["m1", "m2", "l1", "l2", "g"],
        positive: &["m1", "m2", "l1", "l2", "g"],
        output: Shape::Numbers(2),
        doc: "ω² of both modes of a double pendulum with any masses and lengths, ascending",
        compute: |x| Ok(Value::Numbers(oscillations::double_pendulum(x[0], x[1], x[2], x[3], x[4])?.omega_squared)),
    },
    Model {
        name: "modes.double_pendulum_equal_rods_omega2",
        inputs: &["m1", "m2", "l", "g"],
        positive: &["m1", "m2", "l", "g"],
        output: Shape::Numbers(2),
        doc: "ω² of both modes of a double pendulum with masses m1 (upper), m2 and two rods of length l, ascending",
        compute: |x| Ok(Value::Numbers(oscillations::double_pendulum(x[0], x[1], x[2], x[2], x[3])?.omega_squared)),
    },
    Model {
        name: "modes.ring_of_three_omega2",
        inputs: &["k", "m"],
        positive: &["k", "m"],
        output: Shape::Numbers(3),
        doc: "ω² of three equal masses on a ring of three equal springs, ascending",
        compute: |x| {
            let (mm, kk) = oscillations::ring_matrices(3, x[1], x[0])?;
            let mut w2 = oscillations::normal_modes(&mm, &kk)?.omega_squared;
            // The zero mode is zero only to rounding; a student's 0 must match it exactly.
            for w in &mut w2 {
                if w.abs() < 1e-12 * kk.norm() {
                    *w = 0.0;
                }
            }
            Ok(Value::Numbers(w2))
        },
    },
    Model {
        name: "rotation.body_omega",
        inputs: &["phi", "theta", "psi", "dphi", "dtheta", "dpsi"],
        positive: &[],
        output: Shape::Numbers(3),
        doc: "body components of ω: the axial vector of Rᵀ Ṙ for R = Rz(φ)Rx(θ)Rz(ψ), Ṙ by exact differentiation",
        compute: |x| {
            Ok(Value::Numbers(rotation::body_angular_velocity([x[0], x[1], x[2]], [x[3], x[4], x[5]]).to_vec()))
        },
    },
    Model {
        name: "rigid_body.unstable_axis",
        inputs: &["I1", "I2", "I3"],
        positive: &["I1", "I2", "I3"],
        output: Shape::Choice,
        doc: "the principal axis (\"1\", \"2\" or \"3\") whose steady rotation is linearly unstable",
        compute: |x| {
            let (_, axis) = middle_axis([x[0], x[1], x[2]])?;
            Ok(Value::Choice((axis + 1).to_string()))
        },
    },
    Model {
        name: "rigid_body.unstable_growth_rate",
        inputs: &["I1", "I2", "I3", "omega0"],
        positive: &["I1", "I2", "I3"],
        output: Shape::Numbers(1),
        doc: "largest real part of the eigenvalues of Euler's equations linearized about spin ω0 about the unstable axis",
        compute: |x| {
            // The axis is picked by ordering the moments; the rate itself comes from the
            // eigenvalues of the linearized equations about that axis.
            let i = [x[0], x[1], x[2]];
            let m = rigid_body::Moments::distinct(i, 1e-9)?;
            let mut order = [0, 1, 2];
            order.sort_by(|&a, &b| i[a].total_cmp(&i[b]));
            one(rigid_body::growth_rate(m, order[1], x[3])?)
        },
    },
    Model {
        name: "rigid_body.largest_axis_wobble",
        inputs: &["I1", "I2", "I3", "omega0"],
        positive: &["I1", "I2", "I3"],
        output: Shape::Numbers(1),
        doc: "angular frequency of small wobbles about steady spin ω0 about the axis of largest moment",
        compute: |x| {
            let i = [x[0], x[1], x[2]];
            let m = rigid_body::Moments::distinct(i, 1e-9)?;
            let axis = (0..3).max_by(|&a, &b| i[a].total_cmp(&i[b])).unwrap_or(2);
            let mut w = [0.0; 3];
            w[axis] = x[3];
            let eig = rigid_body::eigenvalues(rigid_body::jacobian(m, w))?;
            one(eig.iter().map(|z| z.im.abs()).fold(0.0, f64::max))
        },
    },
];

pub fn find(name: &str) -> Option<&'static Model> {
    MODELS.iter().find(|m| m.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_names_are_unique_and_outputs_match_their_shape() {
        for (i, a) in MODELS.iter().enumerate() {
            assert!(a.inputs.len() <= crate::course::exercise::MAX_MODEL_INPUTS, "{}", a.name);
            assert!(MODELS[i + 1..].iter().all(|b| b.name != a.name), "{}", a.name);
        }
        let v = (find("rotation.body_omega").unwrap().compute)(&[0.1, 0.2, 0.3, 1.0, 2.0, 3.0]).unwrap();
        assert!(matches!(v, Value::Numbers(ref x) if x.len() == 3));
        let c = (find("rigid_body.unstable_axis").unwrap().compute)(&[3.0, 1.0, 2.0]).unwrap();
        assert_eq!(c, Value::Choice("3".into()));
        assert!((find("rigid_body.unstable_axis").unwrap().compute)(&[1.0, 1.0, 2.0]).is_err());
        // Three masses, k = 2, m = 1: ω² = (2k/m)(1 − cos 2πj/3) = 0, 6, 6.
        let Value::Numbers(ring) = (find("modes.ring_of_three_omega2").unwrap().compute)(&[2.0, 1.0]).unwrap() else {
            panic!("ring model returns numbers")
        };
        assert_eq!(ring[0], 0.0);
        assert!((ring[1] - 6.0).abs() < 1e-12 && (ring[2] - 6.0).abs() < 1e-12);
    }

    #[test]
    fn wobble_frequency_matches_the_closed_form() {
        let f = find("rigid_body.largest_axis_wobble").unwrap();
        let (i1, i2, i3, w) = (1.0, 2.0, 3.5, 1.7);
        let Value::Numbers(v) = (f.compute)(&[i1, i2, i3, w]).unwrap() else { panic!() };
        let closed = w * ((i3 - i1) * (i3 - i2) / (i1 * i2)).sqrt();
        assert!((v[0] - closed).abs() < 1e-12);
    }
}
