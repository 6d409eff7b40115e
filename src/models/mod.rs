//! Reference models: where the formula language meets the numeric core. This is the only
//! module that joins `expr` and `physics`.
//!
//! A model is built at load time from a serde spec tagged by its operator ([`ModelSpec`]),
//! holds its formulas already parsed, and implements one trait, [`Model`]: named input
//! slots, an output shape, and `compute` at a point with typed errors. An exercise binds
//! every slot to a formula in its own parameters and variables (`"l1": "l"`; a slot with
//! the name of one of the exercise's symbols binds to it by default).
//!
//! Two families of operators:
//! - on a mechanical system declared as data ([`system`]): accelerations, momenta, energy,
//!   cyclic coordinates, equilibria and normal modes, the Hamiltonian, Hamilton's equations,
//!   Poisson brackets, period and action, trajectories ([`mechanics`]); and the Legendre
//!   transform of any formula;
//! - built in ([`builtin`]): δ and ε contractions, the body angular velocity from Euler
//!   angles, and the stability of a free rigid body's principal axes.

pub mod builtin;
pub mod mechanics;
pub mod routines;
pub mod system;

use crate::physics::CoreError;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::sync::Arc;
pub use system::{System, SystemSpec};

/// What a model returns at one point.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Numbers(Vec<f64>),
    Choice(String),
}

impl Value {
    /// The numbers of a numeric value (none for a choice).
    pub fn numbers(&self) -> &[f64] {
        match self {
            Value::Numbers(x) => x,
            Value::Choice(_) => &[],
        }
    }
}

/// The shape of a model's output, checked against the answer kind at load time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    Numbers(usize),
    /// One of these option keys.
    Choice,
}

/// One named input of a model.
#[derive(Debug, Clone, PartialEq)]
pub struct Slot {
    pub name: String,
    /// Used when the exercise binds nothing to the slot (time defaults to 0).
    pub default: Option<f64>,
    /// Checked before the core is called, so the message names the exercise's symbol.
    pub positive: bool,
}

impl Slot {
    pub fn new(name: impl Into<String>) -> Self {
        Self { name: name.into(), default: None, positive: false }
    }
    pub fn positive(name: impl Into<String>) -> Self {
        Self { positive: true, ..Self::new(name) }
    }
    pub fn with_default(name: impl Into<String>, v: f64) -> Self {
        Self { default: Some(v), ..Self::new(name) }
    }
}

/// Why a model could not compute its value at a point.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    #[error("{slot} = {value} must be positive")]
    NotPositive { slot: String, value: f64 },
    #[error("{slot} = {value} is not a finite number")]
    NotFinite { slot: String, value: f64 },
    #[error("{0}")]
    Core(#[from] CoreError),
    #[error("{0}")]
    Unsupported(String),
}

/// A reference model: named slots in, a value of a fixed shape out.
pub trait Model: Send + Sync + std::fmt::Debug {
    /// The operator, as exercise files name it.
    fn op(&self) -> &str;
    fn slots(&self) -> &[Slot];
    fn output(&self) -> Shape;
    /// The value at `inputs` (one per slot, in order). Inputs are already checked to be
    /// finite and, where the slot says so, positive.
    fn compute(&self, inputs: &[f64]) -> Result<Value, ModelError>;
    /// The mechanical system the model works on, if any.
    fn system(&self) -> Option<&Arc<System>> {
        None
    }
}

/// Some components of an inner model's numbers.
#[derive(Debug)]
struct Pick {
    inner: Arc<dyn Model>,
    components: Vec<usize>,
}

impl Pick {
    fn new(inner: Arc<dyn Model>, components: &[usize]) -> Result<Self, BuildError> {
        let Shape::Numbers(n) = inner.output() else {
            return Err(BuildError::Spec(format!("pick: {} gives a choice, not numbers", inner.op())));
        };
        if components.is_empty() || components.iter().any(|&c| c == 0 || c > n) {
            return Err(BuildError::Spec(format!(
                "pick: components {components:?} must be between 1 and {n} ({} gives {n} numbers)",
                inner.op()
            )));
        }
        Ok(Self { inner, components: components.to_vec() })
    }
}

impl Model for Pick {
    fn op(&self) -> &str {
        self.inner.op()
    }
    fn slots(&self) -> &[Slot] {
        self.inner.slots()
    }
    fn output(&self) -> Shape {
        Shape::Numbers(self.components.len())
    }
    fn compute(&self, inputs: &[f64]) -> Result<Value, ModelError> {
        let all = self.inner.compute(inputs)?;
        let v = all.numbers();
        Ok(Value::Numbers(self.components.iter().map(|&c| v.get(c - 1).copied().unwrap_or(f64::NAN)).collect()))
    }
    fn system(&self) -> Option<&Arc<System>> {
        self.inner.system()
    }
}

/// Checks the inputs against the slots, then computes.
pub fn compute_checked(model: &dyn Model, inputs: &[f64]) -> Result<Value, ModelError> {
    for (slot, &v) in model.slots().iter().zip(inputs) {
        if !v.is_finite() {
            return Err(ModelError::NotFinite { slot: slot.name.clone(), value: v });
        }
        if slot.positive && v <= 0.0 {
            return Err(ModelError::NotPositive { slot: slot.name.clone(), value: v });
        }
    }
    model.compute(inputs)
}

/// A system named in `systems.json`, or declared in place.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum SystemRef {
    Named(String),
    Inline(Box<SystemSpec>),
}

/// What the `modes` operator reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ModesOutput {
    /// ω² of every mode, ascending.
    #[default]
    Omega2,
    /// ω of every mode, ascending.
    Omega,
    /// The period 2π/ω of every mode, longest first.
    Period,
    /// The shape of mode `mode` (1 = slowest), M-orthonormal.
    Shape,
    /// M, row by row.
    MassMatrix,
    /// K, row by row.
    StiffnessMatrix,
    /// "stable" or "unstable".
    Stability,
}

/// What the `libration` operator reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LibrationOutput {
    Period,
    Action,
    Frequency,
    /// The period over the small-oscillation period 2π/ω0 of the same well.
    PeriodRatio,
}

/// What the `damped` operator reports, one value per mode (slowest-decaying first).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DampedOutput {
    /// The decay rate −Re λ.
    Decay,
    /// The angular frequency |Im λ| (0 when overdamped).
    Frequency,
}

/// A model as exercise files write it: `{"op": "...", ...}`.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "op", deny_unknown_fields)]
pub enum ModelSpec {
    /// `q̈` from the Euler-Lagrange equations at the state (coordinates, velocities `d<q>`, `t`).
    #[serde(rename = "accelerations")]
    Accelerations { system: SystemRef },
    /// `p = ∂L/∂q̇` at the state.
    #[serde(rename = "momenta")]
    Momenta { system: SystemRef },
    /// `E = q̇·p − L` at the state.
    #[serde(rename = "energy")]
    Energy { system: SystemRef },
    /// The multipliers λ of the system's constraints at the state.
    #[serde(rename = "multipliers")]
    Multipliers { system: SystemRef },
    /// 1 for each coordinate L does not depend on, else 0.
    #[serde(rename = "cyclic")]
    Cyclic { system: SystemRef },
    /// The coordinates of a named equilibrium (refined by Newton where it is a guess).
    #[serde(rename = "equilibrium")]
    Equilibrium { system: SystemRef, at: String },
    /// Small oscillations about a named equilibrium.
    #[serde(rename = "modes")]
    Modes {
        system: SystemRef,
        at: String,
        #[serde(default)]
        output: ModesOutput,
        /// Which mode's shape, 1 = the slowest.
        #[serde(default)]
        mode: Option<usize>,
    },
    /// `H(q, p, t)` at a phase-space point (momenta `p_<q>`).
    #[serde(rename = "hamiltonian")]
    Hamiltonian { system: SystemRef },
    /// Hamilton's equations `(q̇, ṗ)` at a phase-space point.
    #[serde(rename = "hamilton")]
    Hamilton { system: SystemRef },
    /// The Poisson bracket `{f, g}` (notes' sign) at a phase-space point.
    #[serde(rename = "poisson")]
    Poisson { system: SystemRef, f: String, g: String },
    /// Period, action or frequency of a one-dimensional motion at energy `E` in the well of
    /// a named equilibrium.
    #[serde(rename = "libration")]
    Libration { system: SystemRef, at: String, output: LibrationOutput },
    /// The state `(q, q̇)` after time `duration` from the state given.
    #[serde(rename = "trajectory")]
    Trajectory { system: SystemRef },
    /// The exponents of the motions about a named equilibrium with friction.
    #[serde(rename = "damped")]
    Damped { system: SystemRef, at: String, output: DampedOutput },
    /// Steady-state amplitudes under a force `force·cos(drive·t)` on the first coordinate.
    #[serde(rename = "response")]
    Response { system: SystemRef, at: String },
    /// The true motion from `<q>0` at time 0 to `<q>` at time `t` (one coordinate):
    /// `[p at the end, energy, p at the start]`, what Hamilton's principal function obeys.
    #[serde(rename = "principal")]
    Principal { system: SystemRef },
    /// `∫ δ(H − E) dp` at a coordinate value (one coordinate).
    #[serde(rename = "level_density")]
    LevelDensity { system: SystemRef },
    /// The largest real part of the eigenvalues of the Hamiltonian flow's Jacobian.
    #[serde(rename = "lyapunov")]
    Lyapunov { system: SystemRef },
    /// Some components of another model's output (1-based), in the order given: the final
    /// momentum of `principal`, one coordinate's acceleration.
    #[serde(rename = "pick")]
    Pick { of: Box<ModelSpec>, components: Vec<usize> },
    /// The action along a given path `q(t)` from time 0 to `T`.
    #[serde(rename = "action")]
    Action {
        system: SystemRef,
        /// A formula in `t`, the system's parameters and `path_params` per coordinate.
        path: BTreeMap<String, String>,
        #[serde(default)]
        path_params: Vec<String>,
    },
    /// `sup_v (p·v − f(v))` of a formula `f` in `variables` (and `params`), at slopes `slopes`.
    #[serde(rename = "legendre")]
    Legendre {
        f: String,
        variables: Vec<String>,
        slopes: Vec<String>,
        #[serde(default)]
        params: Vec<String>,
    },
    #[serde(rename = "legendre.biconjugate")]
    Biconjugate {
        f: String,
        variable: String,
        range: [f64; 2],
        #[serde(default)]
        params: Vec<String>,
    },
    #[serde(rename = "kronecker.trace")]
    KroneckerTrace {},
    #[serde(rename = "levi_civita.contract_one")]
    LeviCivitaOne {},
    #[serde(rename = "levi_civita.contract_two")]
    LeviCivitaTwo {},
    #[serde(rename = "levi_civita.contract_all")]
    LeviCivitaAll {},
    #[serde(rename = "rotation.body_omega")]
    BodyOmega {},
    #[serde(rename = "rigid_body.unstable_axis")]
    UnstableAxis {},
    #[serde(rename = "rigid_body.unstable_growth_rate")]
    GrowthRate {},
    #[serde(rename = "rigid_body.largest_axis_wobble")]
    Wobble {},
    #[serde(rename = "optics.snell_ratio")]
    SnellRatio {},
    #[serde(rename = "optics.fermat_crossing")]
    FermatCrossing {},
    #[serde(rename = "optics.reflection_point")]
    ReflectionPoint {},
    #[serde(rename = "catenary")]
    Catenary { output: routines::CatenaryOutput },
    #[serde(rename = "loop.high_g_time")]
    LoopHighG {},
    #[serde(rename = "cat.net_rotation")]
    ShapeCycle {},
    #[serde(rename = "virial")]
    Virial { output: routines::VirialOutput },
    #[serde(rename = "kepler")]
    Kepler { output: routines::KeplerOutput },
    #[serde(rename = "orbit.escape_angle")]
    EscapeAngle {},
    #[serde(rename = "orbit.radius")]
    OrbitRadius {},
    #[serde(rename = "adiabatic")]
    Adiabatic { output: routines::AdiabaticOutput },
    #[serde(rename = "kapitza.inverted")]
    KapitzaInverted {},
    #[serde(rename = "quaternion.product")]
    QuaternionProduct {},
    #[serde(rename = "quaternion.conjugate")]
    QuaternionConjugate {},
    #[serde(rename = "quaternion.inverse")]
    QuaternionInverse {},
    #[serde(rename = "quaternion.rotate")]
    QuaternionRotate {},
    #[serde(rename = "quaternion.matrix")]
    QuaternionMatrix {},
    #[serde(rename = "inertia")]
    Inertia { points: usize, output: routines::InertiaOutput },
    #[serde(rename = "top.free")]
    FreeTop { output: routines::TopOutput },
    #[serde(rename = "top.sleeping")]
    SleepingTop {},
    #[serde(rename = "rigid_body.flip_interval")]
    FlipInterval {},
    #[serde(rename = "rigid_body.euler_rhs")]
    EulerRhs {},
    #[serde(rename = "rotation.axis_angle")]
    AxisAngle {},
    #[serde(rename = "sphere.centre_of_mass")]
    SphereCentre {
        order: [usize; 3],
        #[serde(default)]
        compare: Option<[usize; 3]>,
    },
    #[serde(rename = "rotation.product")]
    RotationProduct {
        axes: Vec<routines::Axis>,
        #[serde(default)]
        output: routines::ProductOutput,
    },
}

/// Why a model spec could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BuildError {
    #[error("no system named '{0}' (systems are declared in systems.json; {1})")]
    UnknownSystem(String, String),
    #[error("system {system}: {message}")]
    System { system: String, message: String },
    #[error("{0}")]
    Spec(String),
}

/// The systems of a course by name, compiled the first time one is asked for: most runs
/// use a few of them (the lab all), and `lagrange validate` compiles every one.
#[derive(Debug, Default)]
pub struct Systems {
    specs: BTreeMap<String, SystemSpec>,
    compiled: std::sync::Mutex<BTreeMap<String, Arc<System>>>,
}

impl Clone for Systems {
    fn clone(&self) -> Self {
        let compiled = self.compiled.lock().map(|c| c.clone()).unwrap_or_default();
        Systems { specs: self.specs.clone(), compiled: std::sync::Mutex::new(compiled) }
    }
}

impl Systems {
    /// Adds a system; false (and nothing added) when the name is taken.
    pub fn insert(&mut self, spec: SystemSpec) -> bool {
        if self.specs.contains_key(&spec.name) {
            return false;
        }
        self.specs.insert(spec.name.clone(), spec);
        true
    }

    pub fn names(&self) -> impl Iterator<Item = &String> {
        self.specs.keys()
    }

    /// The system's title, without compiling it.
    pub fn title(&self, name: &str) -> Option<&str> {
        self.specs.get(name).map(|s| s.title.as_deref().unwrap_or(&s.name))
    }

    /// The compiled system.
    pub fn get(&self, name: &str) -> Result<Arc<System>, BuildError> {
        if let Ok(c) = self.compiled.lock()
            && let Some(s) = c.get(name)
        {
            return Ok(s.clone());
        }
        let spec = self.specs.get(name).ok_or_else(|| {
            BuildError::UnknownSystem(name.to_string(), {
                let known = self.specs.keys().cloned().collect::<Vec<_>>().join(", ");
                if known.is_empty() { "none are".into() } else { format!("known: {known}") }
            })
        })?;
        let sys = Arc::new(System::compile(spec)?);
        if let Ok(mut c) = self.compiled.lock() {
            c.insert(name.to_string(), sys.clone());
        }
        Ok(sys)
    }

    /// Compiles every system, returning the problems.
    pub fn check_all(&self) -> Vec<BuildError> {
        self.specs.keys().filter_map(|n| self.get(n).err()).collect()
    }
}

fn resolve(r: &SystemRef, systems: &Systems) -> Result<Arc<System>, BuildError> {
    match r {
        SystemRef::Named(name) => systems.get(name),
        SystemRef::Inline(spec) => Ok(Arc::new(System::compile(spec)?)),
    }
}

/// Builds the model a spec describes.
pub fn build(spec: &ModelSpec, systems: &Systems) -> Result<Arc<dyn Model>, BuildError> {
    use mechanics::{Op, SystemModel};
    let on = |r: &SystemRef, op: Op| -> Result<Arc<dyn Model>, BuildError> {
        Ok(Arc::new(SystemModel::new(resolve(r, systems)?, op)?))
    };
    match spec {
        ModelSpec::Accelerations { system } => on(system, Op::Accelerations),
        ModelSpec::Momenta { system } => on(system, Op::Momenta),
        ModelSpec::Energy { system } => on(system, Op::Energy),
        ModelSpec::Multipliers { system } => on(system, Op::Multipliers),
        ModelSpec::Cyclic { system } => on(system, Op::Cyclic),
        ModelSpec::Equilibrium { system, at } => on(system, Op::Equilibrium(at.clone())),
        ModelSpec::Modes { system, at, output, mode } => {
            on(system, Op::Modes { at: at.clone(), output: *output, mode: mode.unwrap_or(1) })
        }
        ModelSpec::Hamiltonian { system } => on(system, Op::Hamiltonian),
        ModelSpec::Hamilton { system } => on(system, Op::Hamilton),
        ModelSpec::Poisson { system, f, g } => {
            let sys = resolve(system, systems)?;
            let (f, g) = (sys.parse_phase(f)?, sys.parse_phase(g)?);
            Ok(Arc::new(SystemModel::new(sys, Op::Poisson(Box::new((f, g))))?))
        }
        ModelSpec::Libration { system, at, output } => on(system, Op::Libration { at: at.clone(), output: *output }),
        ModelSpec::Trajectory { system } => on(system, Op::Trajectory),
        ModelSpec::Damped { system, at, output } => on(system, Op::Damped { at: at.clone(), output: *output }),
        ModelSpec::Response { system, at } => on(system, Op::Response(at.clone())),
        ModelSpec::Principal { system } => on(system, Op::Principal),
        ModelSpec::LevelDensity { system } => on(system, Op::LevelDensity),
        ModelSpec::Lyapunov { system } => on(system, Op::Lyapunov),
        ModelSpec::Pick { of, components } => Ok(Arc::new(Pick::new(build(of, systems)?, components)?)),
        ModelSpec::Action { system, path, path_params } => {
            let sys = resolve(system, systems)?;
            let path = mechanics::Path::parse(&sys, path, path_params)?;
            Ok(Arc::new(SystemModel::new(sys, Op::Action(Box::new(path)))?))
        }
        ModelSpec::Legendre { f, variables, slopes, params } => {
            Ok(Arc::new(mechanics::LegendreModel::new(f, variables, slopes, params)?))
        }
        ModelSpec::Biconjugate { f, variable, range, params } => {
            Ok(Arc::new(mechanics::BiconjugateModel::new(f, variable, *range, params)?))
        }
        ModelSpec::KroneckerTrace {} => Ok(Arc::new(builtin::Builtin::new(builtin::Kind::KroneckerTrace))),
        ModelSpec::LeviCivitaOne {} => Ok(Arc::new(builtin::Builtin::new(builtin::Kind::ContractOne))),
        ModelSpec::LeviCivitaTwo {} => Ok(Arc::new(builtin::Builtin::new(builtin::Kind::ContractTwo))),
        ModelSpec::LeviCivitaAll {} => Ok(Arc::new(builtin::Builtin::new(builtin::Kind::ContractAll))),
        ModelSpec::BodyOmega {} => Ok(Arc::new(builtin::Builtin::new(builtin::Kind::BodyOmega))),
        ModelSpec::UnstableAxis {} => Ok(Arc::new(builtin::Builtin::new(builtin::Kind::UnstableAxis))),
        ModelSpec::GrowthRate {} => Ok(Arc::new(builtin::Builtin::new(builtin::Kind::GrowthRate))),
        ModelSpec::Wobble {} => Ok(Arc::new(builtin::Builtin::new(builtin::Kind::Wobble))),
        _ => routine(spec),
    }
}

/// The model of an operator that calls one core routine (see [`routines`]).
fn routine(spec: &ModelSpec) -> Result<Arc<dyn Model>, BuildError> {
    use routines::Routine as R;
    let r = match spec {
        ModelSpec::SnellRatio {} => R::SnellRatio,
        ModelSpec::FermatCrossing {} => R::FermatCrossing,
        ModelSpec::ReflectionPoint {} => R::ReflectionPoint,
        ModelSpec::Catenary { output } => R::Catenary(*output),
        ModelSpec::LoopHighG {} => R::LoopHighG,
        ModelSpec::ShapeCycle {} => R::ShapeCycle,
        ModelSpec::Virial { output } => R::Virial(*output),
        ModelSpec::Kepler { output } => R::Kepler(*output),
        ModelSpec::EscapeAngle {} => R::EscapeAngle,
        ModelSpec::OrbitRadius {} => R::OrbitRadius,
        ModelSpec::Adiabatic { output } => R::Adiabatic(*output),
        ModelSpec::KapitzaInverted {} => R::KapitzaInverted,
        ModelSpec::QuaternionProduct {} => R::QuaternionProduct,
        ModelSpec::QuaternionConjugate {} => R::QuaternionConjugate,
        ModelSpec::QuaternionInverse {} => R::QuaternionInverse,
        ModelSpec::QuaternionRotate {} => R::QuaternionRotate,
        ModelSpec::QuaternionMatrix {} => R::QuaternionMatrix,
        ModelSpec::Inertia { points, output } => R::Inertia { points: *points, output: *output },
        ModelSpec::FreeTop { output } => R::FreeTop(*output),
        ModelSpec::SleepingTop {} => R::SleepingTop,
        ModelSpec::FlipInterval {} => R::FlipInterval,
        ModelSpec::EulerRhs {} => R::EulerRhs,
        ModelSpec::AxisAngle {} => R::AxisAngle,
        ModelSpec::SphereCentre { order, compare } => R::SphereCentre { order: *order, compare: *compare },
        ModelSpec::RotationProduct { axes, output } => R::RotationProduct { axes: axes.clone(), output: *output },
        other => return Err(BuildError::Spec(format!("{other:?} is not a core-routine operator"))),
    };
    Ok(Arc::new(routines::RoutineModel::new(r).map_err(BuildError::Spec)?))
}

/// The operators, with what they compute and the slots they add (for `validate --models`).
pub const OPERATORS: &[(&str, &str)] = &[
    (
        "accelerations",
        "q̈ from the Euler-Lagrange equations; slots: the system's parameters, its coordinates, velocities d<q>, t",
    ),
    ("momenta", "p = ∂L/∂q̇ at a state; slots as for accelerations"),
    ("energy", "E = q̇·p − L at a state; slots as for accelerations"),
    ("multipliers", "the Lagrange multipliers of the system's constraints at a state"),
    ("cyclic", "1 for each coordinate L does not depend on, else 0"),
    ("equilibrium", "the coordinates of the equilibrium \"at\" (Newton from its guess); slots: parameters, t"),
    (
        "modes",
        "small oscillations about \"at\": output omega2 | omega | period | shape (with mode) | mass_matrix | stiffness_matrix | stability",
    ),
    (
        "hamiltonian",
        "H(q, p, t) by a numeric Legendre transform (or the system's own H); slots: parameters, q, p_<q>, t",
    ),
    (
        "legendre.biconjugate",
        "L(Lf) at the point <variable>: the convex envelope of f on range [lo, hi]; slots: the variable, then params",
    ),
    ("hamilton", "Hamilton's equations (q̇..., ṗ...) at a phase-space point"),
    ("poisson", "{f, g} = Σ ∂f/∂p ∂g/∂q − ∂g/∂p ∂f/∂q of formulas f, g in q, p_<q>, t and parameters"),
    (
        "libration",
        "one coordinate: output period | action | frequency | period_ratio at energy E in the well of \"at\"; slots: parameters, E",
    ),
    ("trajectory", "the state (q..., q̇...) after time duration from the given state"),
    ("damped", "motions e^{λt} about \"at\" with friction: output decay (−Re λ) | frequency (|Im λ|), one per mode"),
    ("response", "steady amplitudes |X| under force·cos(drive·t) on the first coordinate about \"at\""),
    ("principal", "one coordinate: the true motion from <q>0 at time 0 to <q> at time t: [p(t), E, p(0)]"),
    ("level_density", "one coordinate: ∫ δ(H − E) dp at <q>, the sum of 1/|∂H/∂p| over the momenta with H = E"),
    ("lyapunov", "the largest Re λ of the Hamiltonian flow's Jacobian at a phase-space point (a Hamiltonian system)"),
    ("action", "∫ L dt along the path q(t) given as formulas, from 0 to T; slots: parameters, path_params, T"),
    ("pick", "components (1-based) of another model's output: {\"op\": \"pick\", \"of\": {…}, \"components\": [1]}"),
    ("legendre", "sup_v (p·v − f(v)) of the formula f in variables, at slopes; slots: slopes, params"),
    ("kronecker.trace", "δ_ii summed: the dimension of space"),
    ("levi_civita.contract_one", "Σ_i ε_ijk ε_ilm at the free indices j, k, l, m"),
    ("levi_civita.contract_two", "Σ_ij ε_ijk ε_ijm at the free indices k, m"),
    ("levi_civita.contract_all", "ε_ijk ε_ijk, all indices summed"),
    (
        "rotation.body_omega",
        "body components of ω: the axial vector of Rᵀ Ṙ for R = Rz(φ)Rx(θ)Rz(ψ); slots phi, theta, psi, dphi, dtheta, dpsi",
    ),
    (
        "rigid_body.unstable_axis",
        "the principal axis (\"1\", \"2\", \"3\") whose steady rotation is unstable; slots I1, I2, I3",
    ),
    (
        "rigid_body.unstable_growth_rate",
        "largest real eigenvalue of Euler's equations linearized about spin omega0 about the unstable axis",
    ),
    ("rigid_body.largest_axis_wobble", "frequency of small wobbles about spin omega0 about the axis of largest moment"),
    ("optics.snell_ratio", "sin θ1/sin θ2 of the least-time ray from (0, h1) to (d, −h2), speeds v1 above, v2 below"),
    ("optics.fermat_crossing", "x where that least-time ray crosses the interface y = 0; slots h1, h2, d, v1, v2"),
    ("optics.reflection_point", "x where the shortest path from (0, h1) to (d, h2) touches the mirror y = 0"),
    ("catenary", "the chain of given length between poles at x = ±a: output c (in y = c cosh(x/c)) | sag"),
    ("loop.high_g_time", "time a car released at rest at the top of a loop of radius R spends with N/m ≥ threshold·g"),
    (
        "cat.net_rotation",
        "net rotation of a triangle of masses m1..m3 (sides L, cycle amplitude A) after one shape cycle at J = 0",
    ),
    (
        "virial",
        "time averages on the orbit in U = k rⁿ from (r0, 0), velocity (0, v0): output kinetic | potential | ratio | energy",
    ),
    (
        "kepler",
        "elements of the orbit in U = −k/r from (r0, 0), velocity (vr0, vt0): output a | e | period | r_min | r_max | runge_lenz",
    ),
    (
        "adiabatic",
        "an oscillator of energy E0 ramped from omega0 to omega1 over tau: output energy | invariant (E/ω) at the end",
    ),
    (
        "kapitza.inverted",
        "\"stable\" or \"unstable\": the inverted Kapitza pendulum by its Floquet multipliers; slots a_over_l, ratio2",
    ),
    ("quaternion.product", "(a1 + b1 i + c1 j + d1 k)(a2 + b2 i + c2 j + d2 k) as its four components"),
    ("quaternion.conjugate", "a − b i − c j − d k"),
    ("quaternion.inverse", "q⁻¹ = q*/‖q‖²"),
    ("quaternion.rotate", "q v q⁻¹ for v = (vx, vy, vz)"),
    ("quaternion.matrix", "the rotation matrix of v ↦ q v q⁻¹, row by row"),
    (
        "inertia",
        "point masses m<i> at (x<i>, y<i>, z<i>), i = 1..points, about (ax, ay, az): output tensor | principal",
    ),
    (
        "top.free",
        "free symmetric top I1 = I2, I3 spinning at body ω (w1, w2, w3): output precession | body_rate | cone_angle",
    ),
    ("top.sleeping", "\"stable\" or \"unstable\": the upright heavy top; slots I1, I3, m, g, l, omega3"),
    ("rigid_body.flip_interval", "time between sign changes of ω2 from ω = (eps, omega0, 0), I2 the middle moment"),
    ("rigid_body.euler_rhs", "ω̇ from Euler's equations at body ω (w1, w2, w3)"),
    (
        "sphere.centre_of_mass",
        "three equal masses at (theta<i>, phi<i>) on a sphere of radius R, joined pairwise along geodesics in `order` \
         (e.g. [1, 2, 3]): the centre as a unit vector, or with `compare` the arc length between the two orders' centres",
    ),
    ("rotation.axis_angle", "the active rotation by angle about (ux, uy, uz) (normalized), row by row"),
    (
        "rotation.product",
        "the product of rotations about the listed axes by angle1, angle2, ... (left to right): output matrix | angle",
    ),
];
