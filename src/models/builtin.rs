//! Built-in operators: the ones that are not about a system given by its Lagrangian.
//! δ and ε contractions (their slots are the free indices), the body angular velocity from
//! Euler angles and their rates, and the linear stability of a free rigid body.

use super::{Model, ModelError, Shape, Slot, Value};
use crate::physics::{CoreError, rigid_body, rotation, tensor};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    KroneckerTrace,
    ContractOne,
    ContractTwo,
    ContractAll,
    BodyOmega,
    UnstableAxis,
    GrowthRate,
    Wobble,
}

#[derive(Debug)]
pub struct Builtin {
    kind: Kind,
    slots: Vec<Slot>,
}

impl Builtin {
    pub fn new(kind: Kind) -> Self {
        let names: &[&str] = match kind {
            Kind::KroneckerTrace | Kind::ContractAll => &[],
            Kind::ContractOne => &["j", "k", "l", "m"],
            Kind::ContractTwo => &["k", "m"],
            Kind::BodyOmega => &["phi", "theta", "psi", "dphi", "dtheta", "dpsi"],
            Kind::UnstableAxis => &["I1", "I2", "I3"],
            Kind::GrowthRate | Kind::Wobble => &["I1", "I2", "I3", "omega0"],
        };
        let moments = matches!(kind, Kind::UnstableAxis | Kind::GrowthRate | Kind::Wobble);
        let slots = names
            .iter()
            .map(|n| if moments && n.starts_with('I') { Slot::positive(*n) } else { Slot::new(*n) })
            .collect();
        Self { kind, slots }
    }
}

/// An index value given as a number: must be 1, 2 or 3.
fn index(x: f64) -> Result<usize, ModelError> {
    if [1.0, 2.0, 3.0].contains(&x) {
        Ok(x as usize)
    } else {
        Err(CoreError::Domain(format!("index value {x} is not 1, 2 or 3")).into())
    }
}

fn one(x: f64) -> Result<Value, ModelError> {
    Ok(Value::Numbers(vec![x]))
}

/// The moments with the middle one identified (0-based).
fn middle_axis(i: [f64; 3]) -> Result<(rigid_body::Moments, usize), ModelError> {
    let m = rigid_body::Moments::distinct(i, 1e-9)?;
    let unstable = rigid_body::unstable_axes(m)?;
    match unstable.as_slice() {
        [a] => Ok((m, *a)),
        _ => Err(CoreError::Domain(format!("expected one unstable axis for {i:?}, found {unstable:?}")).into()),
    }
}

impl Model for Builtin {
    fn op(&self) -> &str {
        match self.kind {
            Kind::KroneckerTrace => "kronecker.trace",
            Kind::ContractOne => "levi_civita.contract_one",
            Kind::ContractTwo => "levi_civita.contract_two",
            Kind::ContractAll => "levi_civita.contract_all",
            Kind::BodyOmega => "rotation.body_omega",
            Kind::UnstableAxis => "rigid_body.unstable_axis",
            Kind::GrowthRate => "rigid_body.unstable_growth_rate",
            Kind::Wobble => "rigid_body.largest_axis_wobble",
        }
    }

    fn slots(&self) -> &[Slot] {
        &self.slots
    }

    fn output(&self) -> Shape {
        match self.kind {
            Kind::BodyOmega => Shape::Numbers(3),
            Kind::UnstableAxis => Shape::Choice,
            _ => Shape::Numbers(1),
        }
    }

    fn compute(&self, x: &[f64]) -> Result<Value, ModelError> {
        match self.kind {
            Kind::KroneckerTrace => one((1..=tensor::DIM).map(|i| tensor::delta(i, i)).sum()),
            Kind::ContractOne => one(tensor::eps_eps_one(index(x[0])?, index(x[1])?, index(x[2])?, index(x[3])?)),
            Kind::ContractTwo => one(tensor::eps_eps_two(index(x[0])?, index(x[1])?)),
            Kind::ContractAll => one(tensor::eps_eps_all()),
            Kind::BodyOmega => {
                Ok(Value::Numbers(rotation::body_angular_velocity([x[0], x[1], x[2]], [x[3], x[4], x[5]]).to_vec()))
            }
            Kind::UnstableAxis => {
                let (_, axis) = middle_axis([x[0], x[1], x[2]])?;
                Ok(Value::Choice((axis + 1).to_string()))
            }
            Kind::GrowthRate => {
                // The axis is picked by ordering the moments; the rate itself comes from the
                // eigenvalues of the linearized equations about that axis.
                let i = [x[0], x[1], x[2]];
                let m = rigid_body::Moments::distinct(i, 1e-9)?;
                let mut order = [0, 1, 2];
                order.sort_by(|&a, &b| i[a].total_cmp(&i[b]));
                one(rigid_body::growth_rate(m, order[1], x[3])?)
            }
            Kind::Wobble => {
                let i = [x[0], x[1], x[2]];
                let m = rigid_body::Moments::distinct(i, 1e-9)?;
                let axis = (0..3).max_by(|&a, &b| i[a].total_cmp(&i[b])).unwrap_or(2);
                let mut w = [0.0; 3];
                w[axis] = x[3];
                let eig = rigid_body::eigenvalues(rigid_body::jacobian(m, w))?;
                one(eig.iter().map(|z| z.im.abs()).fold(0.0, f64::max))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(kind: Kind, x: &[f64]) -> Result<Value, ModelError> {
        super::super::compute_checked(&Builtin::new(kind), x)
    }

    #[test]
    fn builtins_compute_what_they_say() {
        let v = run(Kind::BodyOmega, &[0.1, 0.2, 0.3, 1.0, 2.0, 3.0]).unwrap();
        assert!(matches!(v, Value::Numbers(ref x) if x.len() == 3));
        assert_eq!(run(Kind::UnstableAxis, &[3.0, 1.0, 2.0]).unwrap(), Value::Choice("3".into()));
        assert!(run(Kind::UnstableAxis, &[1.0, 1.0, 2.0]).is_err());
        assert!(matches!(run(Kind::UnstableAxis, &[-1.0, 1.0, 2.0]), Err(ModelError::NotPositive { .. })));
        assert_eq!(run(Kind::ContractAll, &[]).unwrap(), Value::Numbers(vec![6.0]));
        assert_eq!(run(Kind::ContractTwo, &[1.0, 1.0]).unwrap(), Value::Numbers(vec![2.0]));
        assert!(run(Kind::ContractTwo, &[1.0, 4.0]).is_err());
    }

    #[test]
    fn wobble_frequency_matches_the_closed_form() {
        let (i1, i2, i3, w) = (1.0, 2.0, 3.5, 1.7);
        let Value::Numbers(v) = run(Kind::Wobble, &[i1, i2, i3, w]).unwrap() else { panic!() };
        let closed = w * ((i3 - i1) * (i3 - i2) / (i1 * i2)).sqrt();
        assert!((v[0] - closed).abs() < 1e-12);
    }
}
