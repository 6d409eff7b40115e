//! The numeric core: pure functions of numbers, no I/O, no UI, no knowledge of exercises.
//!
//! Everything the checker grades against is computed here. Each routine is tested against
//! closed forms and invariants in its own module; the closed forms never leak back into the
//! routines themselves (the core does not grade against the formula it is checking).

pub mod adiabatic;
pub mod attitude;
pub mod catenary;
pub mod crossing;
pub mod events;
pub mod flip;
pub mod floquet;
pub mod hamiltonian;
pub mod inertia;
pub mod kepler;
pub mod lagrangian;
pub mod legendre;
pub mod loop_ride;
pub mod nutation;
pub mod ode;
pub mod optics;
pub mod oscillations;
pub mod quadrature;
pub mod quaternion;
pub mod rigid_body;
pub mod roots;
pub mod rotation;
pub mod shape_cycle;
pub mod sphere;
pub mod systems;
pub mod tensor;
pub mod top;
pub mod virial;

/// Errors the core reports for parameters outside a routine's domain.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CoreError {
    /// A parameter is outside the domain where the routine is defined (a length ≤ 0, a mass
    /// matrix that is not positive definite, two equal moments of inertia...).
    #[error("{0}")]
    Domain(String),
    /// An iterative method did not reach its tolerance.
    #[error("no convergence: {0}")]
    NoConvergence(String),
    /// A matrix that must be inverted is singular, or too close to it to trust the result.
    #[error("{what} is singular{}", condition_text(*condition))]
    Singular { what: String, condition: f64 },
    /// A quantity came out NaN or infinite at time `t` of an integration.
    #[error("{what} is not finite at t = {}", crate::numbers::short(*t))]
    NotFinite { what: String, t: f64 },
    /// An integration would need more steps than its budget: at `t` the steps take `h`
    /// each, so the rest of the time needs about `needed` steps in all. The step size is
    /// the sign of a stiff system or of a motion running into a singularity.
    #[error(
        "at t = {} the steps are down to h ≈ {}: the whole time would need about {} steps, more than the budget of {}",
        crate::numbers::short(*t), crate::numbers::short(*h), crate::numbers::short(*needed), crate::numbers::short(*budget as f64)
    )]
    TooManySteps { t: f64, h: f64, needed: f64, budget: usize },
    /// A fixed-step integration would need more steps than its budget to resolve the
    /// fastest oscillation `omega` over `duration` (a stiff system).
    #[error(
        "the fastest oscillation, ω ≈ {}, would need about {} steps over T = {}, more than the budget of {}",
        crate::numbers::short(*omega), crate::numbers::short(*needed), crate::numbers::short(*duration), crate::numbers::short(*budget as f64)
    )]
    Stiff { omega: f64, needed: f64, duration: f64, budget: usize },
    /// The caller asked an integration to stop (see `ode::dopri5_watched`).
    #[error("stopped")]
    Stopped,
}

fn condition_text(condition: f64) -> String {
    if condition.is_finite() { format!(" (condition number {condition:.3e})") } else { String::new() }
}
