//! Functions on phase space: Hamilton's equations and Poisson brackets, by exact
//! derivatives (dual numbers).
//!
//! The sign convention is the notes', the opposite of Goldstein's:
//! `{f, g} = Σ_i (∂f/∂p_i ∂g/∂q_i − ∂g/∂p_i ∂f/∂q_i)`, so `{p, q} = 1` and `ḟ = {H, f} + ∂f/∂t`.

use super::lagrangian::Scalar;
use num_dual::Dual64;

/// A function `f(q, p, t)` on phase space (a Hamiltonian or an observable).
pub trait PhaseFunction {
    /// The number of coordinates (and of momenta).
    fn dof(&self) -> usize;
    fn value<S: Scalar>(&self, q: &[S], p: &[S], t: S) -> S;
}

/// `(∂f/∂q, ∂f/∂p)` at `(q, p, t)`.
pub fn gradient(f: &impl PhaseFunction, q: &[f64], p: &[f64], t: f64) -> (Vec<f64>, Vec<f64>) {
    let n = f.dof();
    let lift = |x: &[f64], seed: Option<usize>| -> Vec<Dual64> {
        x.iter().enumerate().map(|(j, &v)| Dual64::new(v, if seed == Some(j) { 1.0 } else { 0.0 })).collect()
    };
    let t = Dual64::from_re(t);
    let dq = (0..n).map(|i| f.value(&lift(q, Some(i)), &lift(p, None), t).eps).collect();
    let dp = (0..n).map(|i| f.value(&lift(q, None), &lift(p, Some(i)), t).eps).collect();
    (dq, dp)
}

/// Hamilton's equations: `(q̇, ṗ) = (∂H/∂p, −∂H/∂q)`.
pub fn flow(h: &impl PhaseFunction, q: &[f64], p: &[f64], t: f64) -> (Vec<f64>, Vec<f64>) {
    let (dq, dp) = gradient(h, q, p, t);
    (dp, dq.into_iter().map(|x| -x).collect())
}

/// The Jacobian of Hamilton's flow `∂(q̇, ṗ)/∂(q, p) = Ω ∇²H` at `(q, p, t)`, by exact second
/// derivatives (hyper-dual numbers).
pub fn flow_jacobian(h: &impl PhaseFunction, q: &[f64], p: &[f64], t: f64) -> nalgebra::DMatrix<f64> {
    use num_dual::HyperDual64;
    let n = h.dof();
    // Coordinate k of z = (q, p): seeds ε1 on i and ε2 on j.
    let hess = |i: usize, j: usize| {
        let lift = |x: &[f64], off: usize| -> Vec<HyperDual64> {
            x.iter()
                .enumerate()
                .map(|(k, &v)| {
                    let k = k + off;
                    HyperDual64::new(v, if k == i { 1.0 } else { 0.0 }, if k == j { 1.0 } else { 0.0 }, 0.0)
                })
                .collect()
        };
        h.value(&lift(q, 0), &lift(p, n), HyperDual64::from_re(t)).eps1eps2
    };
    let d2 = nalgebra::DMatrix::from_fn(2 * n, 2 * n, hess);
    // q̇ = ∂H/∂p, ṗ = −∂H/∂q.
    nalgebra::DMatrix::from_fn(2 * n, 2 * n, |i, j| if i < n { d2[(i + n, j)] } else { -d2[(i - n, j)] })
}

/// The largest real part of the eigenvalues of the flow's Jacobian at a point: for a linear
/// flow (quadratic H) the largest Lyapunov exponent, the rate at which nearby orbits part.
pub fn largest_growth_rate(h: &impl PhaseFunction, q: &[f64], p: &[f64], t: f64) -> Result<f64, super::CoreError> {
    let jac = flow_jacobian(h, q, p, t);
    if jac.iter().any(|x| !x.is_finite()) {
        return Err(super::CoreError::Domain("the flow's Jacobian is not finite here".into()));
    }
    let schur = nalgebra::linalg::Schur::try_new(jac, f64::EPSILON, 10_000)
        .ok_or_else(|| super::CoreError::NoConvergence("eigenvalues of the flow's Jacobian".into()))?;
    Ok(schur.complex_eigenvalues().iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max))
}

/// The Poisson bracket `{f, g}` at `(q, p, t)`, in the notes' sign.
pub fn poisson(f: &impl PhaseFunction, g: &impl PhaseFunction, q: &[f64], p: &[f64], t: f64) -> f64 {
    let (fq, fp) = gradient(f, q, p, t);
    let (gq, gp) = gradient(g, q, p, t);
    (0..f.dof()).map(|i| fp[i] * gq[i] - gp[i] * fq[i]).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    /// A closure-free observable: a polynomial `Σ c · Π q_i^a_i p_i^b_i` in three dimensions.
    struct Poly(Vec<(f64, [i32; 3], [i32; 3])>);

    impl PhaseFunction for Poly {
        fn dof(&self) -> usize {
            3
        }
        fn value<S: Scalar>(&self, q: &[S], p: &[S], _t: S) -> S {
            let mut s = S::from(0.0);
            for (c, a, b) in &self.0 {
                let mut term = S::from(*c);
                for i in 0..3 {
                    term *= q[i].powi(a[i]) * p[i].powi(b[i]);
                }
                s += term;
            }
            s
        }
    }

    fn coord(i: usize, momentum: bool) -> Poly {
        let mut e = [0; 3];
        e[i] = 1;
        Poly(vec![(1.0, if momentum { [0; 3] } else { e }, if momentum { e } else { [0; 3] })])
    }

    /// Angular momentum J_k = ε_kij q_i p_j.
    fn j(k: usize) -> Poly {
        let (a, b) = ((k + 1) % 3, (k + 2) % 3);
        let mut qa = [0; 3];
        qa[a] = 1;
        let mut pb = [0; 3];
        pb[b] = 1;
        let mut qb = [0; 3];
        qb[b] = 1;
        let mut pa = [0; 3];
        pa[a] = 1;
        Poly(vec![(1.0, qa, pb), (-1.0, qb, pa)])
    }

    fn eps(i: usize, j: usize, k: usize) -> f64 {
        crate::physics::tensor::eps(i + 1, j + 1, k + 1)
    }

    #[test]
    fn brackets_follow_the_notes_sign() {
        let mut r = SplitMix64::new(9);
        for _ in 0..50 {
            let q: Vec<f64> = (0..3).map(|_| r.uniform(-2.0, 2.0)).collect();
            let p: Vec<f64> = (0..3).map(|_| r.uniform(-2.0, 2.0)).collect();
            for a in 0..3 {
                for b in 0..3 {
                    let pq = poisson(&coord(a, true), &coord(b, false), &q, &p, 0.0);
                    assert_eq!(pq, if a == b { 1.0 } else { 0.0 }, "{{p{a}, q{b}}}");
                }
            }
            // {J_j, J_k} = −ε_ijk J_i (curriculum.md).
            for jj in 0..3 {
                for kk in 0..3 {
                    let got = poisson(&j(jj), &j(kk), &q, &p, 0.0);
                    let want: f64 = (0..3).map(|i| -eps(i, jj, kk) * j(i).value(&q, &p, 0.0)).sum();
                    assert!((got - want).abs() < 1e-12, "{{J{jj}, J{kk}}}: {got} vs {want}");
                }
            }
        }
    }

    fn random_poly(r: &mut SplitMix64) -> Poly {
        let mut e = || std::array::from_fn(|_| (r.next_f64() * 3.0) as i32);
        Poly((0..3).map(|_| (1.0, e(), e())).collect())
    }

    /// `{f, g}` of two polynomials as a polynomial would need algebra; the Jacobi identity is
    /// checked instead through nested brackets evaluated by finite composition: each bracket
    /// is itself a phase function.
    struct Bracket<'a, F: PhaseFunction, G: PhaseFunction>(&'a F, &'a G);

    impl<F: PhaseFunction, G: PhaseFunction> PhaseFunction for Bracket<'_, F, G> {
        fn dof(&self) -> usize {
            self.0.dof()
        }
        fn value<S: Scalar>(&self, q: &[S], p: &[S], t: S) -> S {
            // Σ ∂f/∂p ∂g/∂q − ∂g/∂p ∂f/∂q on S, by nested duals.
            let n = self.dof();
            let lift = |x: &[S], seed: Option<usize>| -> Vec<num_dual::Dual<S>> {
                x.iter()
                    .enumerate()
                    .map(|(j, &v)| num_dual::Dual::new(v, if seed == Some(j) { S::from(1.0) } else { S::from(0.0) }))
                    .collect()
            };
            let tt = num_dual::Dual::from_re(t);
            let mut s = S::from(0.0);
            for i in 0..n {
                let fp = self.0.value(&lift(q, None), &lift(p, Some(i)), tt).eps;
                let fq = self.0.value(&lift(q, Some(i)), &lift(p, None), tt).eps;
                let gp = self.1.value(&lift(q, None), &lift(p, Some(i)), tt).eps;
                let gq = self.1.value(&lift(q, Some(i)), &lift(p, None), tt).eps;
                s += fp * gq - gp * fq;
            }
            s
        }
    }

    #[test]
    fn the_jacobi_identity_holds_for_random_polynomials() {
        let mut r = SplitMix64::new(10);
        for _ in 0..100 {
            let (f, g, h) = (random_poly(&mut r), random_poly(&mut r), random_poly(&mut r));
            let q: Vec<f64> = (0..3).map(|_| r.uniform(-1.5, 1.5)).collect();
            let p: Vec<f64> = (0..3).map(|_| r.uniform(-1.5, 1.5)).collect();
            let (gh, hf, fg) = (Bracket(&g, &h), Bracket(&h, &f), Bracket(&f, &g));
            let total = poisson(&f, &gh, &q, &p, 0.0) + poisson(&g, &hf, &q, &p, 0.0) + poisson(&h, &fg, &q, &p, 0.0);
            let scale = 1.0 + poisson(&f, &gh, &q, &p, 0.0).abs();
            assert!(total.abs() < 1e-10 * scale, "{total}");
        }
    }
}
