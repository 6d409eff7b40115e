//! The Lagrangian lab: a system (a preset from `systems.json`, or a Lagrangian or
//! Hamiltonian typed by the user) analysed at a state: accelerations, momenta, energy,
//! cyclic coordinates, the equilibrium near the state with its normal modes, the
//! Hamiltonian, and optionally an integration with its energy error and a phase plot.
//!
//! Pure: `lagrange lab` prints an [`Analysis`] as text or JSON, the TUI's lab screen shows
//! the same text.
//!
//! Never frozen, never nonsense: [`analyse_with`] takes a [`Control`] shared with whoever
//! waits (the UI sets `cancel`, the integrator reports the fraction `done`); a step budget
//! stops a stiff or collapsing integration early (the fixed step of Yoshida-4 is known
//! before it starts, DOPRI5's pace is projected, see `ode::dopri5_watched`); an
//! integration that stops keeps the static analysis and says why in physics terms
//! ([`Stopped`]); a NaN or infinity anywhere is a [`LabError::NotFinite`] naming the
//! quantity and the state.

use crate::expr::{Scope, identifiers, parse_formula};
use crate::models::mechanics::{Evolution, Halted, evolve_phase_watched, evolve_watched, probe_states};
use crate::models::{System, SystemSpec, Systems};
use crate::numbers::{Num, short};
use crate::physics::CoreError;
use crate::physics::hamiltonian::{self as ham, PhaseFunction};
use crate::physics::lagrangian::{self as lag, State};
use crate::plot::{Layer, Panel, Plot, Style};
use serde::Serialize;
use std::collections::BTreeMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// Which front end asks: messages name its own way of doing things (a CLI flag, or the
/// TUI's `; name=value` settings and keys).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Front {
    #[default]
    Cli,
    Tui,
}

impl Front {
    /// The wording for this front end.
    pub fn say<'a>(self, cli: &'a str, tui: &'a str) -> &'a str {
        match self {
            Front::Cli => cli,
            Front::Tui => tui,
        }
    }
}

/// Shared with a worker thread: the UI sets `cancel`; the integrator reads it between steps
/// and writes the time it has reached.
#[derive(Debug, Clone, Default)]
pub struct Control {
    pub cancel: Arc<AtomicBool>,
    /// Fraction of the integration done, 0..=1, as f64 bits (f64::to_bits), updated now and then.
    pub done: Arc<AtomicU64>,
}

impl Control {
    /// The fraction of the integration done so far (0 before it starts).
    pub fn fraction(&self) -> f64 {
        f64::from_bits(self.done.load(Ordering::Relaxed)).clamp(0.0, 1.0)
    }

    /// Asks the analysis to stop at the next step; it returns [`LabError::Cancelled`].
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    fn report(&self, fraction: f64) {
        self.done.store(fraction.clamp(0.0, 1.0).to_bits(), Ordering::Relaxed);
    }

    /// The integrator's "keep going?" hook: the fraction from the time reached, every 256
    /// steps (an atomic store per step would be cheap too, but nobody looks that often),
    /// and false once cancelled.
    fn watch(&self, t0: f64, duration: f64) -> impl FnMut(f64) -> bool + '_ {
        let mut calls = 0u32;
        move |t| {
            calls = calls.wrapping_add(1);
            if calls.is_multiple_of(256) && duration > 0.0 {
                self.report((t - t0) / duration);
            }
            !self.cancelled()
        }
    }
}

/// What the user asks the lab for.
#[derive(Debug, Clone, Default)]
pub struct Request {
    pub preset: Option<String>,
    pub lagrangian: Option<String>,
    pub hamiltonian: Option<String>,
    /// Coordinates of a typed formula (else read off it: `x` when `dx` appears).
    pub coords: Option<Vec<String>>,
    pub params: Vec<(String, f64)>,
    /// Coordinates and velocities (`theta=1`, `dtheta=0`), or momenta for a Hamiltonian.
    pub state: Vec<(String, f64)>,
    /// A guess for the equilibrium; without one the search starts at the state.
    pub equilibrium: Option<Vec<(String, f64)>>,
    /// Integrate for this long.
    pub evolve: Option<f64>,
    /// Who asks, for the wording of messages.
    pub front: Front,
    /// Declared dimensions of a typed formula's parameters and coordinates (name, `"L T^-2"`).
    pub dims: Vec<(String, String)>,
}

/// Why the lab cannot analyse the request.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LabError {
    #[error("no preset '{name}'; the presets are {known}")]
    UnknownPreset { name: String, known: String },
    /// A formula that does not parse: the caret display.
    #[error("{0}")]
    Formula(String),
    #[error("{0}")]
    Input(String),
    #[error("{0}")]
    Core(#[from] CoreError),
    /// A quantity came out NaN or infinite: which, and at what state.
    #[error("{what} is not finite at {at}")]
    NotFinite { what: String, at: String },
    /// [`Control::cancel`] was called during the analysis.
    #[error("cancelled")]
    Cancelled,
}

/// A system ready to analyse, with its parameter values and the state.
#[derive(Debug, Clone)]
pub struct Lab {
    pub system: Arc<System>,
    pub params: Vec<f64>,
    /// Parameters that got the value 1 because none was given.
    pub defaulted: Vec<String>,
    pub state: State,
    /// Where the system's formulas are not dimensionally right (a Lagrangian that is no
    /// energy), when its parameters and coordinates declare dimensions.
    pub dimension_problems: Vec<String>,
}

fn formula_error(text: &str, scope: &Scope, what: &str) -> Option<LabError> {
    parse_formula(text, scope).err().map(|e| LabError::Formula(format!("{what}:\n{}", e.render(text))))
}

/// The system a typed formula describes: coordinates given or read off the velocities it
/// mentions (`x` for `dx`), every other name a parameter.
fn typed_system(formula: &str, hamiltonian: bool, req: &Request, front: Front) -> Result<SystemSpec, LabError> {
    let (coords, given) = (req.coords.as_deref(), &req.params);
    let names = identifiers(formula).map_err(|e| LabError::Formula(format!("the formula:\n{}", e.render(formula))))?;
    let coords: Vec<String> = match coords {
        Some(c) => c.to_vec(),
        None if hamiltonian => {
            return Err(LabError::Input(
                front
                    .say(
                        "a Hamiltonian needs its coordinates: --coords q1,q2 (momenta are p_q1, p_q2)",
                        "a Hamiltonian needs its coordinates, which this screen cannot take: type a Lagrangian, or use `lagrange lab --hamiltonian H --coords q1,q2`",
                    )
                    .into(),
            ));
        }
        None => names
            .iter()
            .filter_map(|n| n.strip_prefix('d').filter(|rest| !rest.is_empty()).map(str::to_string))
            .filter(|q| !q.starts_with('d'))
            .collect(),
    };
    if coords.is_empty() {
        return Err(LabError::Input(
            front
                .say(
                    "no coordinates: name them with --coords, or write the velocities as d<q> (dtheta for θ̇)",
                    "no coordinates: write the velocities as d<q> (dtheta for θ̇), e.g. m dx^2/2 - k x^2/2; k=2",
                )
                .into(),
        ));
    }
    let second: Vec<String> =
        coords.iter().map(|c| if hamiltonian { format!("p_{c}") } else { format!("d{c}") }).collect();
    let mut params: Vec<String> =
        names.iter().filter(|n| !coords.contains(n) && !second.contains(n) && *n != "t").cloned().collect();
    for (p, _) in given {
        if !params.contains(p) {
            params.push(p.clone());
        }
    }
    let empty: Vec<String> = Vec::new();
    let scope = Scope::new(
        coords
            .iter()
            .chain(&second)
            .chain(std::iter::once(&"t".to_string()))
            .chain(&params)
            .map(|n| (n.as_str(), &empty[..])),
    );
    if let Some(e) = formula_error(formula, &scope, if hamiltonian { "the Hamiltonian" } else { "the Lagrangian" }) {
        return Err(e);
    }
    let dim_of = |name: &str| req.dims.iter().rev().find(|(n, _)| n == name).map(|(_, d)| d.clone());
    if let Some((n, _)) = req.dims.iter().find(|(n, _)| !coords.contains(n) && !params.contains(n)) {
        return Err(LabError::Input(format!(
            "--dim {n}: '{n}' is not a coordinate or parameter of the formula (velocities and momenta follow from the coordinates, t is a time)"
        )));
    }
    let spec = serde_json::json!({
        "name": "typed",
        "title": if hamiltonian { "Your Hamiltonian" } else { "Your Lagrangian" },
        "coordinates": coords.iter().map(|c| serde_json::json!({"name": c, "dimension": dim_of(c)})).collect::<Vec<_>>(),
        "params": params.iter().map(|p| SystemParamSpecJson { name: p.clone(), dimension: dim_of(p) }).collect::<Vec<_>>(),
    });
    let mut spec: SystemSpec = serde_json::from_value(spec).map_err(|e| LabError::Input(e.to_string()))?;
    if hamiltonian {
        spec.hamiltonian = Some(formula.to_string());
    } else {
        spec.lagrangian = Some(formula.to_string());
    }
    Ok(spec)
}

#[derive(Serialize)]
struct SystemParamSpecJson {
    name: String,
    dimension: Option<String>,
}

/// Resolves the request to a system, parameter values and a state.
pub fn prepare(presets: &Systems, req: &Request) -> Result<Lab, LabError> {
    let system: Arc<System> = match (&req.preset, &req.lagrangian, &req.hamiltonian) {
        (Some(name), None, None) => match presets.get(name) {
            Ok(s) => s,
            Err(crate::models::BuildError::UnknownSystem(..)) => {
                return Err(LabError::UnknownPreset {
                    name: name.clone(),
                    known: presets.names().cloned().collect::<Vec<_>>().join(", "),
                });
            }
            Err(e) => return Err(LabError::Input(e.to_string())),
        },
        (None, Some(l), None) => Arc::new(
            System::compile(&typed_system(l, false, req, req.front)?).map_err(|e| LabError::Input(e.to_string()))?,
        ),
        (None, None, Some(h)) => Arc::new(
            System::compile(&typed_system(h, true, req, req.front)?).map_err(|e| LabError::Input(e.to_string()))?,
        ),
        (None, None, None) => {
            return Err(LabError::Input(
                req.front
                    .say(
                        "name a preset (lagrange lab --list) or give --lagrangian or --hamiltonian",
                        "choose a system with ↑↓ and Enter, or press Tab to type your own Lagrangian",
                    )
                    .into(),
            ));
        }
        _ => {
            return Err(LabError::Input(
                req.front
                    .say(
                        "give one of a preset, --lagrangian or --hamiltonian",
                        "choose a system with ↑↓ and Enter, or press Tab to type your own Lagrangian",
                    )
                    .into(),
            ));
        }
    };
    let mut params = Vec::new();
    let mut defaulted = Vec::new();
    for p in &system.params {
        let given = req.params.iter().rev().find(|(n, _)| *n == p.name).map(|(_, v)| *v);
        let v = given.or(p.default).unwrap_or_else(|| {
            defaulted.push(p.name.clone());
            1.0
        });
        if !v.is_finite() || (p.positive && v <= 0.0) {
            return Err(LabError::Input(format!(
                "parameter {} = {} must be {}",
                p.name,
                short(v),
                if p.positive { "positive" } else { "finite" }
            )));
        }
        params.push(v);
    }
    if let Some((n, _)) = req.params.iter().find(|(n, _)| !system.params.iter().any(|p| &p.name == n)) {
        let known: Vec<&str> = system.params.iter().map(|p| p.name.as_str()).collect();
        return Err(LabError::Input(format!("{} has no parameter '{n}'; it has {}", system.title, known.join(", "))));
    }
    let n = system.dof();
    let second: Vec<String> = if system.is_hamiltonian() { system.momenta.clone() } else { system.velocity_names() };
    let mut q: Vec<f64> = system.coords.iter().map(|c| system.state.get(c).copied().unwrap_or(0.0)).collect();
    let mut qd: Vec<f64> = second.iter().map(|c| system.state.get(c).copied().unwrap_or(0.0)).collect();
    let mut t = 0.0;
    for (name, v) in &req.state {
        if let Some(i) = system.coords.iter().position(|c| c == name) {
            q[i] = *v;
        } else if let Some(i) = second.iter().position(|c| c == name) {
            qd[i] = *v;
        } else if name == "t" {
            t = *v;
        } else {
            let all: Vec<&str> = system.coords.iter().chain(&second).map(String::as_str).collect();
            return Err(LabError::Input(format!("the state has no '{name}'; give {}", all.join(", "))));
        }
    }
    if q.iter().chain(&qd).any(|x| !x.is_finite()) {
        return Err(LabError::Input("the state must be finite".into()));
    }
    debug_assert_eq!(q.len(), n);
    let dimension_problems = system.dimension_problems();
    Ok(Lab { system, params, defaulted, state: State { q, qd, t }, dimension_problems })
}

/// Small oscillations about an equilibrium, for output.
#[derive(Debug, Clone, PartialEq)]
pub struct EquilibriumReport {
    pub q: Vec<f64>,
    pub m: Vec<Vec<f64>>,
    pub k: Vec<Vec<f64>>,
    pub omega2: Vec<f64>,
    pub shapes: Vec<Vec<f64>>,
    pub stable: bool,
    pub gyroscopic: bool,
    /// ω² that are not real (`(Re, |Im|)`, one per pair): only an indefinite M has them.
    pub complex: Vec<(f64, f64)>,
    /// Modes without a linear restoring force (a degenerate equilibrium such as the bottom
    /// of `V = x⁴/4`): their ω² is 0 and the small oscillations along them are not harmonic.
    pub flat: Vec<bool>,
    /// The forces at rest at `q` change with time (a driven system): `q` is a point of
    /// rest at the analysed time only.
    pub moves: bool,
}

/// Everything the lab reports at one state.
#[derive(Debug, Clone)]
pub struct Analysis {
    pub lab: Lab,
    /// q̈ (Lagrangian systems), or (q̇, ṗ) from Hamilton's equations.
    pub accelerations: Vec<f64>,
    pub multipliers: Vec<f64>,
    pub momenta: Vec<f64>,
    pub energy: f64,
    /// Coordinates L does not depend on.
    pub cyclic: Vec<Cyclic>,
    /// The equilibrium near the guess or the state, or why there is none.
    pub equilibrium: Result<EquilibriumReport, String>,
    /// H at the state's (q, p), by a numeric Legendre transform.
    pub hamiltonian: Result<f64, String>,
    /// The integration asked for: its result, or why it stopped before the end. Either
    /// way the static analysis above stands.
    pub evolution: Option<Result<Evolution, Stopped>>,
    /// Why the accelerations are not determined at this state (a singular mass matrix:
    /// `accelerations` is then empty), in physics terms.
    pub undetermined: Option<String>,
    /// Why E = q̇·p − L (or H) is not conserved (L or H depends on t, friction, a moving
    /// constraint); `None` when it is, and only then is its change an integration error.
    pub unconserved: Option<&'static str>,
}

/// An integration that stopped before the time asked for.
#[derive(Debug, Clone, PartialEq)]
pub struct Stopped {
    /// Why, in physics terms where the last state shows it (`r → 0`, a mass matrix gone
    /// singular, a coordinate running off, a stiff system), numbers at display precision.
    pub reason: String,
    /// The integrator's own account (step size, budget).
    pub cause: CoreError,
    /// Accepted steps before it stopped.
    pub steps: usize,
    /// The last state it reached (finite).
    pub last: State,
}

fn rows(m: &nalgebra::DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows()).map(|i| m.row(i).iter().copied().collect()).collect()
}

/// A coordinate L does not depend on, with its momentum and, when a constraint or
/// friction acts along it, why that momentum is not conserved after all.
#[derive(Debug, Clone, PartialEq)]
pub struct Cyclic {
    pub coord: String,
    pub momentum: f64,
    pub leak: Option<&'static str>,
}

/// Analyses the prepared system at its state (see [`analyse_with`]).
pub fn analyse(lab: Lab, req: &Request) -> Result<Analysis, LabError> {
    analyse_with(lab, req, &Control::default())
}

/// The state `s` in the system's own names (`x = 1, dx = 0, t = 0`), for messages.
fn state_text(sys: &System, s: &State) -> String {
    let second: Vec<String> = if sys.is_hamiltonian() { sys.momenta.clone() } else { sys.velocity_names() };
    format!("{}, {}, t = {}", pairs(&sys.coords, &s.q), pairs(&second, &s.qd), short(s.t))
}

/// Refuses a NaN or an infinity in `values`, naming the quantity and the state.
fn finite(what: &str, values: &[f64], sys: &System, s: &State) -> Result<(), LabError> {
    if values.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(LabError::NotFinite { what: what.to_string(), at: state_text(sys, s) })
    }
}

/// Analyses the prepared system at its state, integrating under `control`: it returns
/// [`LabError::Cancelled`] once `control.cancel` is set, and keeps `control.done` at the
/// fraction of the integration done.
pub fn analyse_with(lab: Lab, req: &Request, control: &Control) -> Result<Analysis, LabError> {
    let sys = lab.system.clone();
    let b = sys.bind(&lab.params);
    let s = lab.state.clone();
    let probes = probe_states(&s);
    control.report(0.0);
    if sys.is_hamiltonian() {
        let energy = b.value(&s.q, &s.qd, s.t);
        finite("H", &[energy], &sys, &s)?;
        let (qd, pd) = ham::flow(&b, &s.q, &s.qd, s.t);
        finite("Hamilton's equations (∂H/∂p, −∂H/∂q)", &[qd.as_slice(), pd.as_slice()].concat(), &sys, &s)?;
        let cyclic = (0..sys.dof())
            .filter(|&i| {
                std::iter::once(&s).chain(&probes).all(|st| {
                    ham::gradient(&b, &st.q, &st.qd, st.t).0[i].abs()
                        <= 1e-12 * (1.0 + b.value(&st.q, &st.qd, st.t).abs())
                })
            })
            .map(|i| Cyclic { coord: sys.coords[i].clone(), momentum: s.qd[i], leak: None })
            .collect();
        let evolution =
            integrate(&b, &sys, &s, req, control, |watch, t| evolve_phase_watched(&b, &s.q, &s.qd, s.t, t, watch))?;
        control.report(1.0);
        let unconserved = std::iter::once(&s).chain(&probes).any(|st| {
            let lift = |x: &[f64]| x.iter().map(|&v| num_dual::Dual64::from_re(v)).collect::<Vec<_>>();
            let rate = PhaseFunction::value(&b, &lift(&st.q), &lift(&st.qd), num_dual::Dual64::new(st.t, 1.0)).eps;
            rate.abs() > 1e-12 * (1.0 + PhaseFunction::value(&b, &st.q, &st.qd, st.t).abs())
        });
        return Ok(Analysis {
            unconserved: unconserved.then_some("H depends on t"),
            undetermined: None,
            accelerations: qd.into_iter().chain(pd).collect(),
            multipliers: Vec::new(),
            momenta: s.qd.clone(),
            energy,
            cyclic,
            equilibrium: Err("equilibria are found for Lagrangian systems".into()),
            hamiltonian: Ok(energy),
            evolution,
            lab,
        });
    }
    finite("the Lagrangian L", &[lag::Lagrangian::value(&b, &s.q, &s.qd, s.t)], &sys, &s)?;
    // A singular mass matrix leaves q̈ undetermined; what does not need q̈ still stands.
    let (motion, undetermined) = match lag::accelerations(&b, &s) {
        Ok(m) => (m, None),
        Err(CoreError::Singular { what, condition }) if what.starts_with("the mass matrix") => (
            lag::Motion { qdd: Vec::new(), multipliers: Vec::new() },
            Some(undetermined_motion(&b, &sys, &s, condition)),
        ),
        Err(e) => return Err(e.into()),
    };
    finite("the accelerations", &motion.qdd, &sys, &s)?;
    finite("the constraint multipliers", &motion.multipliers, &sys, &s)?;
    let momenta = lag::momenta(&b, &s);
    finite("the momenta ∂L/∂q̇", &momenta, &sys, &s)?;
    let energy = lag::energy(&b, &s);
    finite("the energy", &[energy], &sys, &s)?;
    let cyclic = lag::cyclic(&b, &s, &probes)
        .into_iter()
        .enumerate()
        .filter(|(_, c)| *c)
        .map(|(i, _)| Cyclic {
            coord: sys.coords[i].clone(),
            momentum: momenta[i],
            leak: lag::momentum_leak(&b, &s, &probes, i),
        })
        .collect();
    let homogeneous = undetermined.is_some() && homogeneous_of_degree_one(&b, &s, &probes);
    let equilibrium = if homogeneous {
        Ok(Err("not searched: L is homogeneous of degree 1 in the velocities, so it has no motion from rest".into()))
    } else {
        equilibrium_near(&b, &sys, req, &s)
    }?;
    // Inverted from the state's own velocity: the Legendre map is judged at the state.
    let hamiltonian = if undetermined.is_some() {
        Err("the Legendre map q̇ → p = ∂L/∂q̇ cannot be inverted at this state (M is singular): no H(q, p) here".into())
    } else {
        lag::hamiltonian_from(&b, &s.q, &momenta, s.t, &s.qd)
            .map_err(|e| e.to_string())
            .and_then(|h| if h.is_finite() { Ok(h) } else { Err("H(q, p) is not finite at this state".to_string()) })
    };
    let evolution = match (&undetermined, req.evolve) {
        (Some(why), Some(_)) => Some(Err(Stopped {
            reason: format!("not integrated: {why}"),
            cause: CoreError::Singular { what: "the mass matrix ∂²L/∂q̇²".into(), condition: f64::INFINITY },
            steps: 0,
            last: s.clone(),
        })),
        _ => integrate(&b, &sys, &s, req, control, |watch, t| evolve_watched(&b, &s, t, watch))?,
    };
    control.report(1.0);
    Ok(Analysis {
        unconserved: unconserved(&b, &s, &probes),
        undetermined,
        lab,
        accelerations: motion.qdd,
        multipliers: motion.multipliers,
        momenta,
        energy,
        cyclic,
        equilibrium,
        hamiltonian,
        evolution,
    })
}

/// Whether `L(q, λq̇) = λ L(q, q̇)` (λ = 2 and ½) at `s` and at `probes`: the length of a
/// path, the free relativistic action; then q̇·p = L and E = 0 identically.
fn homogeneous_of_degree_one<B: lag::Lagrangian>(b: &B, s: &State, probes: &[State]) -> bool {
    s.qd.iter().any(|v| *v != 0.0)
        && std::iter::once(s).chain(probes).all(|st| {
            let l = b.value(&st.q, &st.qd, st.t);
            [2.0, 0.5].iter().all(|&k| {
                let scaled: Vec<f64> = st.qd.iter().map(|v| k * v).collect();
                let lk = b.value(&st.q, &scaled, st.t);
                l.is_finite() && (lk - k * l).abs() <= 1e-12 * (1.0 + (k * l).abs())
            })
        })
}

/// Why q̈ is not determined at `s` (M = ∂²L/∂q̇² singular, condition `condition`): the
/// velocity combinations along M's null vectors, what the Euler-Lagrange equations still
/// demand along them, and reparametrisation invariance when L is homogeneous of degree 1.
fn undetermined_motion(b: &crate::models::system::Bound<'_>, sys: &System, s: &State, condition: f64) -> String {
    let m = lag::mass_matrix(b, s);
    let accel: Vec<String> = sys.coords.iter().map(|c| format!("dd{c}")).collect();
    let null: Vec<Vec<f64>> = nalgebra::linalg::SymmetricEigen::try_new(m.clone(), f64::EPSILON, 1000)
        .map(|e| {
            let top = e.eigenvalues.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            (0..m.nrows())
                .filter(|&i| e.eigenvalues[i].abs() <= 1e-9 * top || top == 0.0)
                .map(|i| {
                    let mut v: Vec<f64> = e.eigenvectors.column(i).iter().copied().collect();
                    if v.iter().find(|x| x.abs() > 1e-12).is_some_and(|x| *x < 0.0) {
                        v.iter_mut().for_each(|x| *x = -*x);
                    }
                    v
                })
                .collect()
        })
        .unwrap_or_default();
    let along = |v: &[f64]| {
        format!(
            "({}) ∝ ({})",
            accel.join(", "),
            v.iter().map(|x| short(if x.abs() < 1e-12 { 0.0 } else { *x })).collect::<Vec<_>>().join(", ")
        )
    };
    let free: Vec<String> = null.iter().map(|v| along(v)).collect();
    let probes = probe_states(s);
    let cond = if condition.is_finite() { format!(" (condition number {})", short(condition)) } else { String::new() };
    if homogeneous_of_degree_one(b, s, &probes) {
        return format!(
            "L does not determine q̈: it is homogeneous of degree 1 in the velocities (q̇·p = L, so E = 0), so the action ∫L dt is the same for the path run through at any speed (reparametrisation invariance); the Euler-Lagrange equations fix the path but not the motion along it{}; no equations of motion to integrate",
            if free.is_empty() { String::new() } else { format!(": q̈ along {} is free", free.join(" and ")) }
        );
    }
    let f = lag::force(b, s);
    let demands: Vec<String> = null
        .iter()
        .filter_map(|v| {
            let af: f64 = v.iter().zip(f.iter()).map(|(a, b)| a * b).sum();
            (af.abs() > 1e-9 * (1.0 + f.norm())).then(|| short(af))
        })
        .collect();
    let mut why = format!("L does not determine q̈: the mass matrix ∂²L/∂q̇² is singular at this state{cond}");
    if !free.is_empty() {
        why.push_str(&format!("; the Euler-Lagrange equations do not fix q̈ along {}", free.join(" and ")));
    }
    if !demands.is_empty() {
        why.push_str(&format!(
            ", and along it they demand that the force vanish, which it does not here ({}): no motion passes through this state",
            demands.join(", ")
        ));
    }
    why
}

/// Why the energy function E = q̇·p − L of a Lagrangian system is not conserved, tested at
/// `s` and at `probes` (dE/dt = −∂L/∂t − q̇·∂F/∂q̇ + the work of moving constraints):
/// `None` when it is.
fn unconserved<B: lag::Lagrangian>(b: &B, s: &State, probes: &[State]) -> Option<&'static str> {
    let states = || std::iter::once(s).chain(probes);
    let size = |st: &State| 1.0 + lag::energy_and_scale(b, st).1;
    if b.may_depend_on_time() && states().any(|st| lag::time_rate(b, st).abs() > 1e-12 * size(st)) {
        return Some("L depends on t");
    }
    if states().any(|st| b.dissipation(&st.q, &st.qd, st.t).is_some_and(|f| f.abs() > 1e-12 * size(st))) {
        return Some("friction dissipates it");
    }
    if states().any(|st| lag::constraint_time_rates(b, st).iter().any(|r| r.abs() > 1e-12)) {
        return Some("a constraint moves with t");
    }
    None
}

/// The equilibrium near the guess (`req.equilibrium`) or the state, with its normal modes;
/// an `Err` inside when there is none near the state, an error when there is none near a
/// guess the user gave.
fn equilibrium_near(
    b: &crate::models::system::Bound<'_>,
    sys: &System,
    req: &Request,
    s: &State,
) -> Result<Result<EquilibriumReport, String>, LabError> {
    let guess: Vec<f64> = match &req.equilibrium {
        Some(g) => {
            let mut q = s.q.clone();
            for (name, v) in g {
                let i = sys.coords.iter().position(|c| c == name).ok_or_else(|| {
                    LabError::Input(format!(
                        "{}: '{name}' is not a coordinate ({})",
                        req.front.say("--equilibrium", "the equilibrium guess"),
                        sys.coords.join(", ")
                    ))
                })?;
                q[i] = *v;
            }
            q
        }
        None => s.q.clone(),
    };
    let equilibrium = if lag::Lagrangian::constraint_count(b) > 0 {
        Err(CoreError::Domain(
            "not searched for constrained systems; describe the system in coordinates that solve the constraints"
                .into(),
        ))
    } else {
        lag::equilibrium_search(b, &guess, s.t)
    };
    // The size of M⁻¹K where the search started, against which a degenerate root's modes
    // are judged flat.
    let start = State { q: guess.clone(), qd: vec![0.0; guess.len()], t: s.t };
    let k0 = lag::rest_stiffness(b, &start).norm() / lag::mass_matrix(b, &start).norm().max(f64::MIN_POSITIVE);
    let flatten = |report: &mut Result<EquilibriumReport, String>, degenerate: bool| {
        if let (Ok(r), true) = (report, degenerate) {
            flatten_degenerate(r, k0);
        }
    };
    Ok(match equilibrium {
        Ok(found) if rest_point_moves(b, &found.q, s.t) => {
            let mut report = modes_at(b, sys, found.q, s.t);
            flatten(&mut report, found.degenerate);
            match &mut report {
                Ok(r) => r.moves = true,
                Err(e) => e.push_str(" (a point of rest at this t only: the forces change with t)"),
            }
            report
        }
        Ok(found) => {
            let mut report = modes_at(b, sys, found.q, s.t);
            flatten(&mut report, found.degenerate);
            report
        }
        Err(e) if req.equilibrium.is_some() => {
            return Err(LabError::Input(format!("no equilibrium near the guess: {e}")));
        }
        Err(e) if rest_point_moves(b, &guess, s.t) => Err(format!("none near the state at t = {} ({e})", short(s.t))),
        Err(e) => Err(format!("none near the state ({e})")),
    })
}

/// Relative size, against ‖K‖/‖M‖ where the search started, below which a mode of a
/// degenerate root (see `lag::equilibrium_search`) has no linear restoring force.
pub const FLAT: f64 = 1e-6;

/// At a degenerate root: the modes with |ω²| ≤ [`FLAT`]·`k0` get ω² = 0 and are marked
/// flat, and K's entries below [`FLAT`]·`k0`·‖M‖ (what is left of the search's last steps)
/// are 0. A free coordinate's exact zero mode is not degenerate (its force is 0 everywhere,
/// Newton converges at once) and is left alone.
fn flatten_degenerate(r: &mut EquilibriumReport, k0: f64) {
    let tol = FLAT * k0;
    r.flat = r.omega2.iter().map(|w| w.abs() <= tol).collect();
    if !r.flat.iter().any(|f| *f) {
        return;
    }
    for (w, f) in r.omega2.iter_mut().zip(&r.flat) {
        if *f {
            *w = 0.0;
        }
    }
    let m = r.m.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
    for x in r.k.iter_mut().flatten() {
        if x.abs() <= tol * m {
            *x = 0.0;
        }
    }
    for x in &mut r.q {
        // The root to the search's accuracy: rounding around 0 is 0.
        if x.abs() <= 1e-12 {
            *x = 0.0;
        }
    }
}

/// Whether the generalized force at rest at `q` changes with time (a drive `F q sin νt`):
/// then `q` is a point of rest at `t` only. Compared at two later times, as
/// `lag::oscillations` compares the linearization.
fn rest_point_moves<B: lag::Lagrangian>(b: &B, q: &[f64], t: f64) -> bool {
    if !b.may_depend_on_time() {
        return false;
    }
    let n = q.len();
    let at = |t: f64| lag::rest_force(b, &State { q: q.to_vec(), qd: vec![0.0; n], t });
    let f0 = at(t);
    let scale = 1.0 + lag::rest_stiffness(b, &State { q: q.to_vec(), qd: vec![0.0; n], t }).norm();
    [0.731, 2.417].iter().any(|dt| {
        let change = (at(t + dt) - &f0).norm();
        change.is_nan() || change > 1e-9 * scale * (1.0 + q.iter().fold(0.0f64, |a, x| a.max(x.abs())))
    })
}

/// The small oscillations about the equilibrium `q` at time `t`, or why there are none.
fn modes_at(
    b: &crate::models::system::Bound<'_>,
    sys: &System,
    q: Vec<f64>,
    t: f64,
) -> Result<EquilibriumReport, String> {
    let s = State { q: q.clone(), qd: vec![0.0; q.len()], t };
    {
        match lag::oscillations(b, &q, s.t) {
            Ok(osc) => {
                let all = [osc.m.as_slice(), osc.k.as_slice(), osc.omega_squared.as_slice()].concat();
                let shapes: Vec<f64> = osc.shapes.iter().flatten().copied().collect();
                if all.iter().chain(&shapes).all(|x| x.is_finite()) {
                    Ok(EquilibriumReport {
                        m: rows(&osc.m),
                        k: rows(&osc.k),
                        flat: vec![false; osc.omega_squared.len()],
                        omega2: osc.omega_squared,
                        shapes: osc.shapes,
                        stable: osc.stable,
                        gyroscopic: osc.gyroscopic,
                        moves: false,
                        complex: osc.complex,
                        q,
                    })
                } else {
                    Err(format!(
                        "{} at t = {}; no modes: M, K or ω² is not finite there",
                        pairs(&sys.coords, &q),
                        short(s.t)
                    ))
                }
            }
            // The equilibrium is there; only its small oscillations are not defined.
            Err(e) => Err(format!("{} at t = {}; no modes: {e}", pairs(&sys.coords, &q), short(s.t))),
        }
    }
}

/// The integration `req.evolve` asks for, run by `run(watch, duration)` under `control`:
/// `None` when none is asked, the evolution or why it stopped (diagnosed from its last
/// state), [`LabError::Cancelled`] when the control cancelled it.
fn integrate(
    b: &crate::models::system::Bound<'_>,
    sys: &System,
    s: &State,
    req: &Request,
    control: &Control,
    run: impl FnOnce(&mut dyn FnMut(f64) -> bool, f64) -> Result<Evolution, Halted>,
) -> Result<Option<Result<Evolution, Stopped>>, LabError> {
    let Some(duration) = req.evolve else { return Ok(None) };
    let mut watch = control.watch(s.t, duration);
    match run(&mut watch, duration) {
        Ok(ev) => Ok(Some(Ok(ev))),
        Err(h) if h.error == CoreError::Stopped => Err(LabError::Cancelled),
        Err(h) => Ok(Some(Err(Stopped {
            reason: diagnose(b, sys, s, &h, duration, req.front),
            cause: h.error,
            steps: h.steps,
            last: h.last,
        }))),
    }
}

/// Why an integration from `s0` stopped, read off the last state it reached, in the terms
/// of the physics where possible:
///
/// 1. a coordinate near 0 where L is not finite (`r → 0` in a central potential: the
///    orbit falls into the centre);
/// 2. the mass matrix ∂²L/∂q̇² gone singular along the path (a kinetic term like |ẋ|⁴ at
///    ẋ = 0: the equations no longer give ẍ);
/// 3. a coordinate or velocity running off to infinity;
/// 4. else the integrator's own reason (a stiff system, a step budget), with the time.
///
/// The advice at the end is worded for `front` (the TUI integrates over a fixed time).
fn diagnose<B: lag::Lagrangian + PhaseFunction>(
    b: &B,
    sys: &System,
    s0: &State,
    h: &Halted,
    duration: f64,
    front: Front,
) -> String {
    let last = &h.last;
    let when = format!("t ≈ {}", short(last.t));
    let of = format!("(stopped after {} steps, of T = {})", h.steps, short(duration));
    let here = {
        let second: Vec<String> = if sys.is_hamiltonian() { sys.momenta.clone() } else { sys.velocity_names() };
        format!("{}, {}", pairs(&sys.coords, &last.q), pairs(&second, &last.qd))
    };
    match &h.error {
        CoreError::Stiff { .. } => {
            let advice = front.say("shorten --evolve T or soften the fast part", "soften the fast part");
            return format!("{}: a stiff system; {advice}", h.error);
        }
        CoreError::Domain(_) if h.steps == 0 => return h.error.to_string(),
        _ => {}
    }
    let value = |q: &[f64], qd: &[f64], t: f64| {
        if sys.is_hamiltonian() { PhaseFunction::value(b, q, qd, t) } else { lag::Lagrangian::value(b, q, qd, t) }
    };
    let what = if sys.is_hamiltonian() { "H" } else { "L" };
    for (i, c) in sys.coords.iter().enumerate() {
        let near = last.q[i].abs() <= 1e-2 * (1.0 + s0.q[i].abs());
        let mut at_zero = last.q.clone();
        at_zero[i] = 0.0;
        if near && !value(&at_zero, &last.qd, last.t).is_finite() {
            return format!(
                "{c} → 0: the motion runs into {c} = 0, where {what} is not finite, at {when} ({c} = {} when the integration stopped after {} steps, of T = {})",
                short(last.q[i]),
                h.steps,
                short(duration)
            );
        }
    }
    if !sys.is_hamiltonian() {
        let sigma = |s: &State| {
            let m = lag::mass_matrix(b, s);
            let sv = m.singular_values();
            (sv.min(), sv.max())
        };
        let (_, start) = sigma(s0);
        let (small, _) = sigma(last);
        let cond = lag::condition_number(&lag::mass_matrix(b, last));
        if start > 0.0 && (small <= 1e-6 * start || cond > 1e8) {
            return format!(
                "the mass matrix ∂²L/∂q̇² becomes singular along the path at {when}, at {here} (its smallest singular value is {}, against {} at the start): the equations of motion no longer give q̈ {of}",
                short(small),
                short(start)
            );
        }
    }
    let names: Vec<String> = if sys.is_hamiltonian() {
        sys.coords.iter().chain(&sys.momenta).cloned().collect()
    } else {
        sys.coords.iter().cloned().chain(sys.velocity_names()).collect()
    };
    let start_size = s0.q.iter().chain(&s0.qd).fold(1.0f64, |a, x| a.max(x.abs()));
    let values: Vec<f64> = last.q.iter().chain(&last.qd).copied().collect();
    // A coordinate first: when x runs off, so does ẋ, and "x runs off" is the news.
    if let Some((k, v)) = values.iter().enumerate().find(|(_, v)| v.abs() > 1e6 * start_size) {
        return format!("{} runs off to infinity: {} = {} at {when} {of}", names[k], names[k], short(*v));
    }
    if let CoreError::TooManySteps { h: step, budget, .. } = &h.error {
        // The fastest oscillation at the start, √max|M⁻¹K|, says whether the pace is that of
        // a stiff spring (a few steps a period of a large ω) or only of a long time.
        let fast = (!sys.is_hamiltonian())
            .then(|| {
                let rest = State { qd: vec![0.0; s0.qd.len()], ..s0.clone() };
                let k = lag::stiffness(b, &rest);
                lag::mass_matrix(b, &rest).lu().solve(&k).map(|x| x.iter().fold(0.0f64, |a, v| a.max(v.abs())).sqrt())
            })
            .flatten()
            .filter(|w| w.is_finite() && *w > 0.0)
            .map(|w| {
                format!(
                    "; the fastest oscillation, ω ≈ {}, takes about {} steps a period",
                    short(w),
                    short((2.0 * std::f64::consts::PI / (w * step)).max(1.0).round())
                )
            })
            .unwrap_or_default();
        let fits = match front {
            Front::Cli => format!("; about --evolve {} fits in the budget at this pace", short(*step * *budget as f64)),
            Front::Tui => String::new(),
        };
        return format!("{}{fast} {of}{fits}", h.error);
    }
    format!("{} at {here} {of}", h.error)
}

/// `name = value` pairs for the text report; values within 1e-12 of zero (an equilibrium
/// found by Newton's method) are shown as 0. The JSON report keeps every digit.
fn pairs(names: &[String], values: &[f64]) -> String {
    let tidy = |v: f64| if v.abs() < 1e-12 { 0.0 } else { v };
    names.iter().zip(values).map(|(n, v)| format!("{n} = {}", short(tidy(*v)))).collect::<Vec<_>>().join(", ")
}

fn matrix(m: &[Vec<f64>]) -> String {
    format!(
        "[{}]",
        m.iter()
            .map(|r| format!("[{}]", r.iter().map(|x| short(*x)).collect::<Vec<_>>().join(", ")))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

impl Analysis {
    /// The names of the state's second half: velocities, or momenta.
    fn second_names(&self) -> Vec<String> {
        let s = &self.lab.system;
        if s.is_hamiltonian() { s.momenta.clone() } else { s.velocity_names() }
    }

    /// What became of the energy over the integration `ev`: an error where E is conserved,
    /// else how it changed and why.
    fn energy_line(&self, ev: &Evolution) -> String {
        let e = if self.lab.system.is_hamiltonian() { "H" } else { "E" };
        match self.unconserved {
            None => format!("  largest relative energy error on the way: {}", short(ev.max_energy_error)),
            Some(why) => format!(
                "  {e} is not conserved here ({why}): from {} to {} over T = {}",
                short(ev.energy_start),
                short(ev.energy_end),
                short(ev.last.t - self.lab.state.t)
            ),
        }
    }

    /// The equilibrium and its small oscillations, for [`Analysis::text`].
    fn equilibrium_lines(&self, out: &mut Vec<String>) {
        let sys = &self.lab.system;
        let s = &self.lab.state;
        let n = sys.dof();
        match &self.equilibrium {
            Ok(e) => {
                if e.moves {
                    out.push(format!(
                        "equilibrium at t = {} only (the forces at rest change with t, so the point of rest moves): {}",
                        short(s.t),
                        pairs(&sys.coords, &e.q)
                    ));
                } else {
                    out.push(format!("equilibrium: {}", pairs(&sys.coords, &e.q)));
                }
                out.push(format!("  M = {}, K = {}", matrix(&e.m), matrix(&e.k)));
                let kind = if e.gyroscopic { ", gyroscopic" } else { "" };
                let mut w: Vec<String> = e.omega2.iter().map(|x| short(*x)).collect();
                w.extend(e.complex.iter().map(|(re, im)| format!("{} ± {}i", short(*re), short(*im))));
                if e.flat.iter().any(|f| *f) {
                    let along: Vec<String> =
                        e.flat.iter().enumerate().filter(|(_, f)| **f).map(|(k, _)| (k + 1).to_string()).collect();
                    let along = if along.len() == e.flat.len() {
                        String::new()
                    } else {
                        format!(" along mode {}", along.join(", "))
                    };
                    out.push(format!(
                    "  ω² = {}; no linear restoring force{along} (the force grows as a higher power of the displacement): the small oscillations are not harmonic and have no frequency of their own, and stability is decided beyond this order",
                    w.join(", ")
                ));
                } else {
                    out.push(format!(
                        "  ω² = {} ({}{kind})",
                        w.join(", "),
                        if e.stable { "stable" } else { "unstable" }
                    ));
                }
                for (k, shape) in e.shapes.iter().enumerate().take(n) {
                    let flat = if e.flat.get(k) == Some(&true) { " (not harmonic)" } else { "" };
                    out.push(format!(
                        "  mode {}: ω² = {}{flat}, shape {}",
                        k + 1,
                        short(e.omega2[k]),
                        pairs(&sys.coords, shape)
                    ));
                }
            }
            Err(e) => out.push(format!("equilibrium: {e}")),
        }
    }

    /// The analysis as plain text lines.
    pub fn text(&self) -> Vec<String> {
        let sys = &self.lab.system;
        let mut out = vec![sys.title.clone()];
        let pnames: Vec<String> = sys.params.iter().map(|p| p.name.clone()).collect();
        if !pnames.is_empty() {
            let mut line = format!("parameters: {}", pairs(&pnames, &self.lab.params));
            if !self.lab.defaulted.is_empty() {
                line.push_str(&format!(" ({} not given, so 1)", self.lab.defaulted.join(", ")));
            }
            out.push(line);
        }
        for p in &self.lab.dimension_problems {
            out.push(format!("dimensions: {p}"));
        }
        let s = &self.lab.state;
        out.push(format!(
            "state: {}, {}, t = {}",
            pairs(&sys.coords, &s.q),
            pairs(&self.second_names(), &s.qd),
            short(s.t)
        ));
        out.push(String::new());
        if sys.is_hamiltonian() {
            let names: Vec<String> = sys
                .coords
                .iter()
                .map(|c| format!("d{c}/dt"))
                .chain(sys.momenta.iter().map(|p| format!("d{p}/dt")))
                .collect();
            out.push(format!("Hamilton's equations: {}", pairs(&names, &self.accelerations)));
            out.push(format!("energy: H = {}", short(self.energy)));
        } else {
            let names: Vec<String> = sys.coords.iter().map(|c| format!("dd{c}")).collect();
            match &self.undetermined {
                None => out.push(format!("accelerations: {}", pairs(&names, &self.accelerations))),
                Some(why) => out.push(format!("accelerations: {why}")),
            }
            if !self.multipliers.is_empty() {
                let names: Vec<String> = (1..=self.multipliers.len()).map(|k| format!("λ{k}")).collect();
                out.push(format!("constraint multipliers: {}", pairs(&names, &self.multipliers)));
            }
            let names: Vec<String> = sys.coords.iter().map(|c| format!("p_{c}")).collect();
            out.push(format!("momenta: {}", pairs(&names, &self.momenta)));
            out.push(format!("energy: E = q̇·p − L = {}", short(self.energy)));
        }
        out.push(if self.cyclic.is_empty() {
            "cyclic coordinates: none".into()
        } else {
            let c: Vec<String> = self
                .cyclic
                .iter()
                .map(|c| match c.leak {
                    None => format!("{q} (p_{q} = {} is conserved)", short(c.momentum), q = c.coord),
                    Some(why) => format!("{q} (p_{q} = {} is not conserved: {why})", short(c.momentum), q = c.coord),
                })
                .collect();
            format!("cyclic coordinates: {}", c.join(", "))
        });
        if !sys.is_hamiltonian() {
            match &self.hamiltonian {
                Ok(h) => out.push(format!("Hamiltonian at this state: H(q, p) = {}", short(*h))),
                Err(e) => out.push(format!("Hamiltonian: {e}")),
            }
            self.equilibrium_lines(&mut out);
        }
        match &self.evolution {
            Some(Ok(ev)) => {
                out.push(format!(
                    "after t = {} ({}): {}, {}",
                    short(ev.last.t - s.t),
                    ev.method,
                    pairs(&sys.coords, &ev.last.q),
                    pairs(&self.second_names(), &ev.last.qd)
                ));
                out.push(self.energy_line(ev));
            }
            Some(Err(stop)) => out.push(format!("the integration stopped: {}", stop.reason)),
            None => {}
        }
        // What the system is comes last: the results fit first on a small screen.
        out.push(String::new());
        if !sys.about.is_empty() {
            out.push(sys.about.clone());
        }
        out.push(sys.source.clone());
        out
    }

    /// The phase plot of the evolution: (q, q̇) for one coordinate, q_i(t) for several.
    pub fn plot(&self) -> Option<Plot> {
        let ev = self.evolution.as_ref()?.as_ref().ok()?;
        let sys = &self.lab.system;
        // Padded by 5% of the half-width, computed so that values near f64::MAX do not
        // overflow the span (`crate::plot::check` refuses what still would).
        let range = |xs: &mut dyn Iterator<Item = f64>| {
            let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
            let half = (0.5 * hi - 0.5 * lo).max(1e-9 * (1.0 + 0.5 * lo.abs() + 0.5 * hi.abs()));
            let mid = 0.5 * lo + 0.5 * hi;
            (mid - 1.1 * half, mid + 1.1 * half)
        };
        let second = self.second_names();
        let panel = if sys.dof() == 1 {
            let pts: Vec<(f64, f64)> = ev.samples.iter().map(|s| (s.q[0], s.qd[0])).collect();
            let xr = range(&mut pts.iter().map(|p| p.0));
            let yr = range(&mut pts.iter().map(|p| p.1));
            Panel::new("phase portrait", xr, yr, &sys.coords[0], &second[0])
                .with(Layer::Curve { points: pts, style: Style::Line })
        } else {
            let tr = range(&mut ev.samples.iter().map(|s| s.t));
            let yr = range(&mut ev.samples.iter().flat_map(|s| s.q.iter().copied()));
            let mut p = Panel::new("coordinates against time", tr, yr, "t", "q");
            for i in 0..sys.dof() {
                p = p.with(Layer::Curve {
                    points: ev.samples.iter().map(|s| (s.t, s.q[i])).collect(),
                    style: Style::Line,
                });
            }
            p
        };
        Some(Plot {
            title: match self.unconserved {
                None => format!(
                    "{}: {} over t = {} (energy error {})",
                    sys.title,
                    ev.method,
                    short(ev.last.t - self.lab.state.t),
                    short(ev.max_energy_error)
                ),
                Some(_) => format!(
                    "{}: {} over t = {} (energy {} → {}, not conserved)",
                    sys.title,
                    ev.method,
                    short(ev.last.t - self.lab.state.t),
                    short(ev.energy_start),
                    short(ev.energy_end)
                ),
            },
            rows: vec![vec![panel]],
            legend: if sys.dof() == 1 { Vec::new() } else { vec![(String::new(), sys.coords.join(", "))] },
        })
    }

    /// The analysis as JSON: every quantity keyed by coordinate name.
    pub fn json(&self) -> serde_json::Value {
        let sys = &self.lab.system;
        let keyed = |names: &[String], v: &[f64]| -> BTreeMap<String, Num> {
            names.iter().cloned().zip(v.iter().map(|x| Num(*x))).collect()
        };
        let second = self.second_names();
        let mut out = serde_json::json!({
            "system": sys.name,
            "title": sys.title,
            "params": keyed(&sys.params.iter().map(|p| p.name.clone()).collect::<Vec<_>>(), &self.lab.params),
            "state": keyed(&sys.coords.iter().chain(&second).cloned().collect::<Vec<_>>(), &self.lab.state.q.iter().chain(&self.lab.state.qd).copied().collect::<Vec<_>>()),
            "energy": Num(self.energy),
            "dimension_problems": self.lab.dimension_problems,
            "dimension_problems": self.lab.dimension_problems,
            "cyclic": self.cyclic.iter().map(|c| (c.coord.clone(), serde_json::json!({"momentum": Num(c.momentum), "conserved": c.leak.is_none(), "why_not": c.leak}))).collect::<BTreeMap<_, _>>(),
        });
        if sys.is_hamiltonian() {
            let names: Vec<String> =
                sys.coords.iter().map(|c| format!("d{c}")).chain(sys.momenta.iter().map(|p| format!("d{p}"))).collect();
            out["flow"] = serde_json::json!(keyed(&names, &self.accelerations));
            out["hamiltonian"] = serde_json::json!(Num(self.energy));
        } else {
            out["accelerations"] = match &self.undetermined {
                None => serde_json::json!(keyed(&sys.coords, &self.accelerations)),
                Some(_) => serde_json::Value::Null,
            };
            if let Some(why) = &self.undetermined {
                out["undetermined"] = serde_json::json!(why);
            }
            out["momenta"] = serde_json::json!(keyed(&sys.coords, &self.momenta));
            if !self.multipliers.is_empty() {
                out["multipliers"] = serde_json::json!(self.multipliers.iter().map(|x| Num(*x)).collect::<Vec<_>>());
            }
            out["hamiltonian"] = match &self.hamiltonian {
                Ok(h) => serde_json::json!(Num(*h)),
                Err(_) => serde_json::Value::Null,
            };
            out["equilibrium"] = match &self.equilibrium {
                Ok(e) => serde_json::json!({
                    "q": keyed(&sys.coords, &e.q),
                    "M": e.m.iter().map(|r| r.iter().map(|x| Num(*x)).collect::<Vec<_>>()).collect::<Vec<_>>(),
                    "K": e.k.iter().map(|r| r.iter().map(|x| Num(*x)).collect::<Vec<_>>()).collect::<Vec<_>>(),
                    "omega2": e.omega2.iter().map(|x| Num(*x)).collect::<Vec<_>>(),
                    "modes": e.shapes.iter().zip(&e.omega2).map(|(s, w)| serde_json::json!({"omega2": Num(*w), "shape": keyed(&sys.coords, s)})).collect::<Vec<_>>(),
                    "stable": e.stable,
                    "gyroscopic": e.gyroscopic,
                }),
                Err(why) => serde_json::json!({ "error": why }),
            };
            if let Ok(e) = &self.equilibrium
                && e.moves
            {
                out["equilibrium"]["only_at_time"] = serde_json::json!(Num(self.lab.state.t));
            }
            if let Ok(e) = &self.equilibrium
                && e.flat.iter().any(|f| *f)
            {
                out["equilibrium"]["no_linear_restoring_force"] = serde_json::json!(e.flat);
            }
            if let Ok(e) = &self.equilibrium
                && !e.complex.is_empty()
            {
                out["equilibrium"]["complex_omega2"] = e
                    .complex
                    .iter()
                    .map(|(re, im)| serde_json::json!({"re": Num(*re), "im": Num(*im)}))
                    .collect::<Vec<_>>()
                    .into();
            }
        }
        if let Some(Err(stop)) = &self.evolution {
            out["evolution_error"] = serde_json::json!(stop.reason);
            out["stopped_at"] = serde_json::json!(keyed(
                &sys.coords.iter().chain(&second).cloned().collect::<Vec<_>>(),
                &stop.last.q.iter().chain(&stop.last.qd).copied().collect::<Vec<_>>()
            ));
            out["stopped_time"] = serde_json::json!(Num(stop.last.t));
            out["steps"] = serde_json::json!(stop.steps);
        }
        if let Some(Ok(ev)) = &self.evolution {
            out["final_state"] = serde_json::json!(keyed(
                &sys.coords.iter().chain(&second).cloned().collect::<Vec<_>>(),
                &ev.last.q.iter().chain(&ev.last.qd).copied().collect::<Vec<_>>()
            ));
            out["final_time"] = serde_json::json!(Num(ev.last.t));
            match self.unconserved {
                None => out["max_energy_error"] = serde_json::json!(Num(ev.max_energy_error)),
                Some(why) => {
                    out["energy_change"] = serde_json::json!({
                        "from": Num(ev.energy_start),
                        "to": Num(ev.energy_end),
                        "not_conserved": why,
                    });
                }
            }
            out["integrator"] = serde_json::json!(ev.method);
        }
        out
    }
}

/// The presets, one line each: name, title, coordinates.
pub fn preset_lines(presets: &Systems) -> Vec<String> {
    let w = presets.names().map(|n| n.chars().count()).max().unwrap_or(0);
    presets
        .names()
        .map(|n| match presets.get(n) {
            Ok(s) => format!("{:<w$}  {} ({})", s.name, s.title, s.coords.join(", ")),
            Err(e) => format!("{n:<w$}  (cannot be used: {e})"),
        })
        .collect()
}

/// Splits `name=value` settings for a typed Lagrangian into the state (coordinates and
/// velocities, read off the formula as [`prepare`] does) and the parameters.
pub fn split_settings(formula: &str, settings: Settings) -> (Settings, Settings) {
    let names = identifiers(formula).unwrap_or_default();
    let coords: Vec<String> =
        names.iter().filter_map(|n| n.strip_prefix('d').filter(|r| !r.is_empty())).map(str::to_string).collect();
    settings
        .into_iter()
        .partition(|(n, _)| coords.contains(n) || n.strip_prefix('d').is_some_and(|r| coords.iter().any(|c| c == r)))
}

/// `name=value` pairs.
pub type Settings = Vec<(String, f64)>;

/// Parses `a=1,b=2` (the `--state` and `--equilibrium` values).
pub fn assignments(text: &str) -> Result<Vec<(String, f64)>, LabError> {
    text.split(',')
        .filter(|p| !p.trim().is_empty())
        .map(|p| {
            let (n, v) = p
                .split_once('=')
                .ok_or_else(|| LabError::Input(format!("'{}' is not NAME=VALUE", crate::text::clean(p.trim()))))?;
            let v: f64 = v.trim().parse().map_err(|_| {
                LabError::Input(format!("{}: '{}' is not a number", n.trim(), crate::text::clean(v.trim())))
            })?;
            Ok((crate::expr::names::fold(n.trim()), v))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn presets() -> Systems {
        crate::course::bundled().course.systems
    }

    #[test]
    fn a_typed_lagrangian_reads_its_coordinates_and_parameters() {
        let req = Request {
            lagrangian: Some("m l^2 dtheta^2/2 + m g l cos(theta)".into()),
            params: vec![("g".into(), 9.81)],
            state: vec![("theta".into(), 0.5)],
            ..Default::default()
        };
        let lab = prepare(&presets(), &req).unwrap();
        assert_eq!(lab.system.coords, vec!["theta"]);
        assert_eq!(lab.defaulted, vec!["m", "l"]);
        let a = analyse(lab, &req).unwrap();
        assert!((a.accelerations[0] + 9.81 * 0.5f64.sin()).abs() < 1e-12);
        let e = a.equilibrium.unwrap();
        assert!(e.q[0].abs() < 1e-12 && e.stable);
        assert!((e.omega2[0] - 9.81).abs() < 1e-12);
    }

    #[test]
    fn presets_analyse_and_bad_input_is_explained() {
        let p = presets();
        for name in p.names() {
            let req = Request { preset: Some(name.clone()), evolve: Some(1.0), ..Default::default() };
            let a = analyse(prepare(&p, &req).unwrap(), &req).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(!a.text().is_empty());
            assert!(a.json().get("energy").is_some());
        }
        let bad = Request { lagrangian: Some("dx^2/2 - k x^^2".into()), ..Default::default() };
        let LabError::Formula(msg) = prepare(&p, &bad).unwrap_err() else { panic!() };
        assert!(msg.contains('^'), "{msg}");
        let singular = Request { lagrangian: Some("(dx + dy)^2/2 - x^2 - y^2".into()), ..Default::default() };
        let a = analyse(prepare(&p, &singular).unwrap(), &singular).unwrap();
        assert!(a.undetermined.as_ref().is_some_and(|e| e.contains("singular")), "{:?}", a.undetermined);
        let hoop = Request {
            preset: Some("bead-on-hoop".into()),
            equilibrium: Some(vec![("theta".into(), 1.0)]),
            ..Default::default()
        };
        let a = analyse(prepare(&p, &hoop).unwrap(), &hoop).unwrap();
        let e = a.equilibrium.unwrap();
        assert!((e.q[0].cos() - 9.81 / (0.5 * 49.0)).abs() < 1e-12);
        let none = Request {
            preset: Some("central-potential".into()),
            equilibrium: Some(vec![("r".into(), 1.0)]),
            ..Default::default()
        };
        assert!(analyse(prepare(&p, &none).unwrap(), &none).is_err());
    }
}
