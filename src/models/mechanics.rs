//! The operators on a system ([`SystemModel`]) and the Legendre transform of a formula
//! ([`LegendreModel`]). Each computes by exact derivatives through
//! `physics::lagrangian` and `physics::hamiltonian`; this file only lays out slots and
//! reads the system's formulas.

use super::system::{Bound, System};
use super::{BuildError, DampedOutput, LibrationOutput, Model, ModelError, ModesOutput, Shape, Slot, Value};
use crate::expr::{Expr, Scope, parse_formula};
use crate::physics::lagrangian::{self as lag, Lagrangian, State};
use crate::physics::{CoreError, hamiltonian, legendre, ode};
use smallvec::SmallVec;
use std::sync::Arc;

/// What a [`SystemModel`] computes.
#[derive(Debug, Clone)]
pub enum Op {
    Accelerations,
    Momenta,
    Energy,
    Multipliers,
    Cyclic,
    Equilibrium(String),
    Modes { at: String, output: ModesOutput, mode: usize },
    Hamiltonian,
    Hamilton,
    Poisson(Box<(Expr, Expr)>),
    Libration { at: String, output: LibrationOutput },
    Trajectory,
    Damped { at: String, output: DampedOutput },
    Response(String),
    Principal,
    LevelDensity,
    Lyapunov,
    Action(Box<Path>),
}

/// A path `q(t)` as formulas in `t`, the system's parameters and the path's own parameters.
#[derive(Debug, Clone)]
pub struct Path {
    /// One formula per coordinate, in the scope `[t, system params, path params]`.
    coords: Vec<Expr>,
    params: Vec<String>,
}

impl Path {
    pub fn parse(
        sys: &System,
        path: &std::collections::BTreeMap<String, String>,
        params: &[String],
    ) -> Result<Self, BuildError> {
        let empty: Vec<String> = Vec::new();
        let names: Vec<&str> = std::iter::once("t")
            .chain(sys.params.iter().map(|p| p.name.as_str()))
            .chain(params.iter().map(String::as_str))
            .collect();
        let scope = Scope::new(names.iter().map(|n| (*n, &empty[..])));
        if let Some(extra) = path.keys().find(|k| !sys.coords.contains(k)) {
            return Err(BuildError::Spec(format!("path: '{extra}' is not a coordinate of {}", sys.name)));
        }
        let coords = sys
            .coords
            .iter()
            .map(|c| {
                let text =
                    path.get(c).ok_or_else(|| BuildError::Spec(format!("path: no formula for coordinate {c}")))?;
                parse_formula(text, &scope).map_err(|e| BuildError::Spec(format!("path {c} '{text}': {e}")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self { coords, params: params.to_vec() })
    }
}

/// Which extra slots an operator takes after the system's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Layout {
    /// Coordinates, velocities `d<q>`, `t`.
    State,
    /// Coordinates, momenta, `t`.
    Phase,
    /// `t` only.
    Time,
    /// The energy `E`, then `t`.
    Energy,
    /// The initial coordinates and velocities, the time `duration`, the start time `t`.
    Evolution,
    /// `force`, `drive`, then `t`.
    Drive,
    /// The final coordinates `<q>`, the initial ones `<q>0`, the elapsed time `t`.
    Boundary,
    /// The coordinates, the energy `E`, then `t`.
    Level,
    /// The path's parameters, the end time `T`, then `t`.
    Path,
}

#[derive(Debug)]
pub struct SystemModel {
    sys: Arc<System>,
    op: Op,
    layout: Layout,
    slots: Vec<Slot>,
    output: Shape,
}

impl SystemModel {
    #[allow(
        clippy::too_many_lines,
        reason = "one arm per operator laying out its slots; splitting would scatter the table"
    )]
    pub fn new(sys: Arc<System>, op: Op) -> Result<Self, BuildError> {
        let n = sys.dof();
        let needs_lagrangian = !matches!(op, Op::Hamiltonian | Op::Hamilton | Op::Poisson(_) | Op::Lyapunov);
        if matches!(op, Op::Lyapunov) && !sys.is_hamiltonian() {
            return Err(BuildError::Spec(format!(
                "lyapunov needs a system given by its Hamiltonian; {} is not",
                sys.name
            )));
        }
        let one_coordinate = |what: &str| -> Result<(), BuildError> {
            if n == 1 {
                Ok(())
            } else {
                Err(BuildError::Spec(format!("{what} needs one coordinate; {} has {n}", sys.name)))
            }
        };
        if needs_lagrangian && sys.is_hamiltonian() {
            return Err(BuildError::Spec(format!(
                "system {} is given by its Hamiltonian; this operator needs a Lagrangian (use hamilton or poisson)",
                sys.name
            )));
        }
        let named = |at: &str| -> Result<(), BuildError> {
            if sys.equilibria.iter().any(|e| e.name == at) {
                Ok(())
            } else {
                let known: Vec<&str> = sys.equilibria.iter().map(|e| e.name.as_str()).collect();
                Err(BuildError::Spec(format!(
                    "system {} has no equilibrium '{at}' (it has: {})",
                    sys.name,
                    if known.is_empty() { "none".to_string() } else { known.join(", ") }
                )))
            }
        };
        let (layout, output) = match &op {
            Op::Accelerations | Op::Momenta => (Layout::State, Shape::Numbers(n)),
            Op::Energy => (Layout::State, Shape::Numbers(1)),
            Op::Multipliers => {
                if sys.bind(&[]).constraint_count() == 0 {
                    return Err(BuildError::Spec(format!("system {} has no constraints", sys.name)));
                }
                (Layout::State, Shape::Numbers(sys.bind(&[]).constraint_count()))
            }
            Op::Cyclic => (Layout::State, Shape::Numbers(n)),
            Op::Equilibrium(at) => {
                named(at)?;
                (Layout::Time, Shape::Numbers(n))
            }
            Op::Modes { at, output, mode } => {
                named(at)?;
                if *mode == 0 || *mode > n {
                    return Err(BuildError::Spec(format!("mode {mode}: the system has modes 1 to {n}")));
                }
                let shape = match output {
                    ModesOutput::Omega2 | ModesOutput::Omega | ModesOutput::Period | ModesOutput::Shape => {
                        Shape::Numbers(n)
                    }
                    ModesOutput::MassMatrix | ModesOutput::StiffnessMatrix => Shape::Numbers(n * n),
                    ModesOutput::Stability => Shape::Choice,
                };
                (Layout::Time, shape)
            }
            Op::Hamiltonian | Op::Poisson(_) => (Layout::Phase, Shape::Numbers(1)),
            Op::Hamilton => (Layout::Phase, Shape::Numbers(2 * n)),
            Op::Libration { at, .. } => {
                named(at)?;
                if n != 1 {
                    return Err(BuildError::Spec(format!("libration needs one coordinate; {} has {n}", sys.name)));
                }
                (Layout::Energy, Shape::Numbers(1))
            }
            Op::Trajectory => (Layout::Evolution, Shape::Numbers(2 * n)),
            Op::Damped { at, .. } => {
                named(at)?;
                (Layout::Time, Shape::Numbers(n))
            }
            Op::Response(at) => {
                named(at)?;
                (Layout::Drive, Shape::Numbers(n))
            }
            Op::Principal => {
                one_coordinate("principal")?;
                (Layout::Boundary, Shape::Numbers(3))
            }
            Op::LevelDensity => {
                one_coordinate("level_density")?;
                (Layout::Level, Shape::Numbers(1))
            }
            Op::Lyapunov => (Layout::Phase, Shape::Numbers(1)),
            Op::Action(_) => (Layout::Path, Shape::Numbers(1)),
        };
        let mut slots: Vec<Slot> = sys
            .params
            .iter()
            .map(|p| Slot { name: p.name.clone(), default: p.default, positive: p.positive })
            .collect();
        // Parameter defaults serve the lab; an exercise binds every parameter explicitly.
        for s in &mut slots {
            s.default = None;
        }
        let coords = sys.coords.iter().cloned();
        match layout {
            Layout::State | Layout::Evolution => {
                slots.extend(coords.map(Slot::new));
                slots.extend(sys.velocity_names().into_iter().map(Slot::new));
            }
            Layout::Phase => {
                slots.extend(coords.map(Slot::new));
                slots.extend(sys.momenta.iter().cloned().map(Slot::new));
            }
            Layout::Energy => slots.push(Slot::new("E")),
            Layout::Time => {}
            Layout::Drive => {
                slots.push(Slot::new("force"));
                slots.push(Slot::positive("drive"));
            }
            Layout::Boundary => {
                slots.extend(coords.clone().map(Slot::new));
                slots.extend(coords.map(|c| Slot::new(format!("{c}0"))));
            }
            Layout::Level => {
                slots.extend(coords.map(Slot::new));
                slots.push(Slot::new("E"));
            }
            Layout::Path => {
                if let Op::Action(path) = &op {
                    slots.extend(path.params.iter().cloned().map(Slot::new));
                }
                slots.push(Slot::positive("T"));
            }
        }
        if layout == Layout::Evolution {
            slots.push(Slot::new("duration"));
        }
        // For the boundary problem t is the elapsed time, which an exercise must bind.
        slots.push(if layout == Layout::Boundary { Slot::positive("t") } else { Slot::with_default("t", 0.0) });
        Ok(Self { sys, op, layout, slots, output })
    }

    /// Splits the inputs into (parameters, first block, second block, extra, t).
    fn split<'a>(&self, x: &'a [f64]) -> (&'a [f64], &'a [f64], &'a [f64], Option<f64>, f64) {
        let (np, n) = (self.sys.params.len(), self.sys.dof());
        let params = &x[..np];
        let t = x[x.len() - 1];
        match self.layout {
            Layout::State | Layout::Phase => (params, &x[np..np + n], &x[np + n..np + 2 * n], None, t),
            Layout::Evolution => (params, &x[np..np + n], &x[np + n..np + 2 * n], Some(x[np + 2 * n]), t),
            Layout::Energy => (params, &[], &[], Some(x[np]), t),
            Layout::Time => (params, &[], &[], None, t),
            Layout::Drive => (params, &x[np..np + 2], &[], None, t),
            Layout::Boundary => (params, &x[np..np + n], &x[np + n..np + 2 * n], None, t),
            Layout::Level => (params, &x[np..np + n], &[], Some(x[np + n]), t),
            Layout::Path => (params, &x[np..x.len() - 2], &[], Some(x[x.len() - 2]), t),
        }
    }

    fn equilibrium(&self, b: &Bound, at: &str, t: f64) -> Result<Vec<f64>, ModelError> {
        let (q, guess) = self
            .sys
            .equilibrium_guess(at, b.params)
            .ok_or_else(|| ModelError::Unsupported(format!("no equilibrium {at}")))?;
        if q.iter().any(|x| !x.is_finite()) {
            return Err(CoreError::Domain(format!("equilibrium {at} is not defined for these parameters")).into());
        }
        Ok(if guess { lag::equilibrium(b, &q, t)? } else { q })
    }
}

impl Model for SystemModel {
    fn op(&self) -> &str {
        match self.op {
            Op::Accelerations => "accelerations",
            Op::Momenta => "momenta",
            Op::Energy => "energy",
            Op::Multipliers => "multipliers",
            Op::Cyclic => "cyclic",
            Op::Equilibrium(_) => "equilibrium",
            Op::Modes { .. } => "modes",
            Op::Hamiltonian => "hamiltonian",
            Op::Hamilton => "hamilton",
            Op::Poisson(_) => "poisson",
            Op::Libration { .. } => "libration",
            Op::Trajectory => "trajectory",
            Op::Damped { .. } => "damped",
            Op::Response(_) => "response",
            Op::Principal => "principal",
            Op::LevelDensity => "level_density",
            Op::Lyapunov => "lyapunov",
            Op::Action(_) => "action",
        }
    }

    fn slots(&self) -> &[Slot] {
        &self.slots
    }

    fn output(&self) -> Shape {
        self.output
    }

    fn system(&self) -> Option<&Arc<System>> {
        Some(&self.sys)
    }

    fn compute(&self, x: &[f64]) -> Result<Value, ModelError> {
        let (params, a, bb, extra, t) = self.split(x);
        let b = self.sys.bind(params);
        let state = || State { q: a.to_vec(), qd: bb.to_vec(), t };
        let numbers = |v: Vec<f64>| Ok(Value::Numbers(v));
        match &self.op {
            Op::Accelerations => numbers(lag::accelerations(&b, &state())?.qdd),
            Op::Multipliers => numbers(lag::accelerations(&b, &state())?.multipliers),
            Op::Momenta => numbers(lag::momenta(&b, &state())),
            Op::Energy => numbers(vec![lag::energy(&b, &state())]),
            Op::Cyclic => {
                let s = state();
                let probes = probe_states(&s);
                numbers(lag::cyclic(&b, &s, &probes).into_iter().map(|c| if c { 1.0 } else { 0.0 }).collect())
            }
            Op::Equilibrium(at) => numbers(self.equilibrium(&b, at, t)?),
            Op::Modes { at, output, mode } => {
                let q = self.equilibrium(&b, at, t)?;
                let osc = lag::oscillations(&b, &q, t)?;
                let flat = |m: &nalgebra::DMatrix<f64>| m.transpose().iter().copied().collect::<Vec<f64>>();
                match output {
                    ModesOutput::Omega2 => numbers(osc.omega_squared),
                    ModesOutput::Omega => numbers(osc.omega_squared.iter().map(|w| w.max(0.0).sqrt()).collect()),
                    ModesOutput::Period => numbers(
                        osc.omega_squared.iter().map(|w| 2.0 * std::f64::consts::PI / w.max(0.0).sqrt()).collect(),
                    ),
                    ModesOutput::Shape => match osc.shapes.get(mode - 1) {
                        Some(s) => numbers(s.clone()),
                        None => Err(ModelError::Unsupported("gyroscopic modes have no real shapes".into())),
                    },
                    ModesOutput::MassMatrix => numbers(flat(&osc.m)),
                    ModesOutput::StiffnessMatrix => numbers(flat(&osc.k)),
                    ModesOutput::Stability => {
                        Ok(Value::Choice(if osc.stable { "stable" } else { "unstable" }.to_string()))
                    }
                }
            }
            Op::Hamiltonian => {
                if self.sys.is_hamiltonian() {
                    numbers(vec![hamiltonian::PhaseFunction::value(&b, a, bb, t)])
                } else {
                    numbers(vec![lag::hamiltonian(&b, a, bb, t)?])
                }
            }
            Op::Hamilton => {
                let (qd, pd) = if self.sys.is_hamiltonian() {
                    hamiltonian::flow(&b, a, bb, t)
                } else {
                    lag::hamilton_flow(&b, a, bb, t)?
                };
                numbers(qd.into_iter().chain(pd).collect())
            }
            Op::Poisson(fg) => {
                let (f, g) = (b.observable(&fg.0), b.observable(&fg.1));
                numbers(vec![hamiltonian::poisson(&f, &g, a, bb, t)])
            }
            Op::Libration { at, output } => {
                let q = self.equilibrium(&b, at, t)?;
                let lib = lag::libration(&b, q[0], extra.unwrap_or(f64::NAN), t)?;
                numbers(vec![match output {
                    LibrationOutput::Period => lib.period,
                    LibrationOutput::Action => lib.action,
                    LibrationOutput::Frequency => lib.omega,
                    LibrationOutput::PeriodRatio => {
                        let w2 = lag::oscillations(&b, &q, t)?.omega_squared[0];
                        if w2 <= 0.0 {
                            return Err(CoreError::Domain("the well has no small oscillations (ω0² ≤ 0)".into()).into());
                        }
                        lib.period * w2.sqrt() / (2.0 * std::f64::consts::PI)
                    }
                }])
            }
            Op::Trajectory => {
                let ev = evolve(&b, &state(), extra.unwrap_or(0.0))?;
                numbers(ev.last.q.into_iter().chain(ev.last.qd).collect())
            }
            Op::Damped { at, output } => {
                let q = self.equilibrium(&b, at, t)?;
                let n = self.sys.dof();
                // One exponent per mode: drop the conjugate partner (Im λ < 0) of each pair.
                let mut kept: Vec<_> = lag::damped_exponents(&b, &q, t)?.into_iter().filter(|z| z.im >= 0.0).collect();
                kept.truncate(n);
                numbers(
                    kept.iter()
                        .map(|z| match output {
                            DampedOutput::Decay => -z.re,
                            DampedOutput::Frequency => z.im,
                        })
                        .collect(),
                )
            }
            Op::Response(at) => {
                let q = self.equilibrium(&b, at, t)?;
                numbers(lag::driven_amplitudes(&b, &q, t, a[0], a[1])?)
            }
            Op::Principal => {
                let (start, end) = lag::two_point_motion(&b, bb[0], a[0], t)?;
                let p_end = lag::momenta(&b, &end)[0];
                let p_start = lag::momenta(&b, &start)[0];
                numbers(vec![p_end, lag::energy(&b, &end), p_start])
            }
            Op::LevelDensity => numbers(vec![lag::level_density(&b, a[0], extra.unwrap_or(f64::NAN), t)?]),
            Op::Lyapunov => numbers(vec![hamiltonian::largest_growth_rate(&b, a, bb, t)?]),
            Op::Action(path) => {
                let duration = extra.unwrap_or(f64::NAN);
                let at = |time: f64| -> (Vec<f64>, Vec<f64>) {
                    let tt = num_dual::Dual64::new(time, 1.0);
                    let mut vars: SmallVec<[num_dual::Dual64; 16]> = SmallVec::new();
                    vars.push(tt);
                    vars.extend(params.iter().chain(a).map(|&c| num_dual::Dual64::from_re(c)));
                    let values: Vec<num_dual::Dual64> = path.coords.iter().map(|e| e.eval(&vars)).collect();
                    (values.iter().map(|v| v.re).collect(), values.iter().map(|v| v.eps).collect())
                };
                numbers(vec![lag::path_action(&b, at, duration)?])
            }
        }
    }
}

/// A few states around `s` at which a property that must hold everywhere is tested.
pub fn probe_states(s: &State) -> Vec<State> {
    let shift = [0.37, -0.61, 1.13, -0.29];
    (0..3)
        .map(|k| State {
            q: s.q.iter().enumerate().map(|(i, x)| x + shift[(i + k) % 4]).collect(),
            qd: s.qd.iter().enumerate().map(|(i, v)| v - 0.5 * shift[(i + k + 1) % 4]).collect(),
            t: s.t + 0.3 * k as f64,
        })
        .collect()
}

/// An integration of the equations of motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Evolution {
    /// The states along the way, `(t, q, q̇)` (at most about 2000 of them, for plots).
    pub samples: Vec<State>,
    pub last: State,
    /// The largest `|E(t) − E(0)|` seen over the energy scale of the motion,
    /// `max(|E(0)|, |q̇·p|, |L|)` along the path (`|H|` and `|p·∂H/∂p|` for a Hamiltonian),
    /// so that it stays meaningful when E(0) = 0. An error only where E is conserved.
    pub max_energy_error: f64,
    /// `E = q̇·p − L` (or H) at the start and at the end.
    pub energy_start: f64,
    pub energy_end: f64,
    /// "yoshida4" (symplectic, for `L = ½ q̇ᵀMq̇ − U(q)` with constant M) or "dopri5".
    pub method: &'static str,
}

/// Calls `$body` with `N` set to the const `$n` (1 to 12); else `$none`.
macro_rules! with_dim {
    ($n:expr, $N:ident => $body:expr, else $none:expr) => {
        match $n {
            1 => {
                const $N: usize = 1;
                $body
            }
            2 => {
                const $N: usize = 2;
                $body
            }
            3 => {
                const $N: usize = 3;
                $body
            }
            4 => {
                const $N: usize = 4;
                $body
            }
            5 => {
                const $N: usize = 5;
                $body
            }
            6 => {
                const $N: usize = 6;
                $body
            }
            7 => {
                const $N: usize = 7;
                $body
            }
            8 => {
                const $N: usize = 8;
                $body
            }
            9 => {
                const $N: usize = 9;
                $body
            }
            10 => {
                const $N: usize = 10;
                $body
            }
            11 => {
                const $N: usize = 11;
                $body
            }
            12 => {
                const $N: usize = 12;
                $body
            }
            _ => $none,
        }
    };
}

/// Steps an integration may take: DOPRI5 steps cost a mass matrix and a solve each, so
/// a million is some seconds; the fixed-step Yoshida-4 costs a force per stage.
pub const DOPRI5_BUDGET: usize = 1_000_000;
pub const YOSHIDA_BUDGET: usize = 50_000_000;

/// An integration that stopped before its end: why, after how many steps, and the last
/// state it reached (finite), where a caller can look for the cause in physics terms (a
/// coordinate at a singular point, a mass matrix gone singular, a value running off).
#[derive(Debug, Clone, PartialEq)]
pub struct Halted {
    pub error: CoreError,
    pub steps: usize,
    pub last: State,
}

impl Halted {
    fn at_start(error: CoreError, s0: &State) -> Self {
        Self { error, steps: 0, last: s0.clone() }
    }
}

/// Integrates from `s0` for time `duration`: Yoshida-4 with a fixed step when the system is
/// separable with a constant mass matrix (energy error bounded, no drift), else DOPRI5 at
/// rtol 1e-12.
pub fn evolve(l: &impl Lagrangian, s0: &State, duration: f64) -> Result<Evolution, CoreError> {
    evolve_watched(l, s0, duration, &mut |_| true).map_err(|h| h.error)
}

/// [`evolve`] watched: `keep_going(t)` after every step (`false` stops it with
/// [`CoreError::Stopped`]), a step budget enforced before it is spent (the fixed step is
/// known in advance; DOPRI5's pace is projected, see [`ode::dopri5_watched`]), and every
/// state checked finite. A failure keeps the last good state.
pub fn evolve_watched(
    l: &impl Lagrangian,
    s0: &State,
    duration: f64,
    keep_going: &mut dyn FnMut(f64) -> bool,
) -> Result<Evolution, Halted> {
    if !(duration.is_finite() && duration >= 0.0) || duration > 1e6 {
        return Err(Halted::at_start(
            CoreError::Domain(format!("duration {} must be between 0 and 10⁶", crate::numbers::short(duration))),
            s0,
        ));
    }
    let n = l.dof();
    let e0 = lag::energy(l, s0);
    if !e0.is_finite() {
        return Err(Halted::at_start(CoreError::NotFinite { what: "the energy".into(), t: s0.t }, s0));
    }
    let mut probes = vec![s0.clone()];
    probes.extend(probe_states(s0));
    let samples_every = |steps: usize| (steps / 2000).max(1);
    if lag::is_separable(l, &probes) {
        let m = lag::mass_matrix(l, s0);
        // M need only be invertible here (an indefinite M is a regular Lagrangian): LU.
        let minv =
            m.clone().lu().try_inverse().ok_or_else(|| {
                Halted::at_start(CoreError::Singular { what: "M".into(), condition: f64::INFINITY }, s0)
            })?;
        // Steps: 2000 per period of the fastest local oscillation, at least 1000 in all.
        let k = lag::stiffness(l, &State { qd: vec![0.0; n], ..s0.clone() });
        let w2 = (&minv * &k).iter().map(|x| x.abs()).fold(0.0, f64::max).max(1e-12);
        if !w2.is_finite() {
            return Err(Halted::at_start(CoreError::NotFinite { what: "the stiffness M⁻¹K".into(), t: s0.t }, s0));
        }
        let h_target = (2.0 * std::f64::consts::PI / w2.sqrt() / 2000.0).min(duration / 1000.0);
        let needed = if duration == 0.0 { 0.0 } else { (duration / h_target).ceil() };
        if needed > YOSHIDA_BUDGET as f64 {
            let error = CoreError::Stiff { omega: w2.sqrt(), needed, duration, budget: YOSHIDA_BUDGET };
            return Err(Halted::at_start(error, s0));
        }
        let steps = needed as usize;
        let h = if steps == 0 { 0.0 } else { duration / steps as f64 };
        let t0 = s0.t;
        let force = |q: &[f64]| -> Vec<f64> {
            let s = State { q: q.to_vec(), qd: vec![0.0; n], t: t0 };
            let f = lag::force(l, &s);
            (&minv * f).iter().copied().collect()
        };
        return with_dim!(n, N => {
            let accel = |q: &[f64; N]| -> [f64; N] {
                let a = force(q);
                std::array::from_fn(|i| a[i])
            };
            let mut q: [f64; N] = std::array::from_fn(|i| s0.q[i]);
            let mut v: [f64; N] = std::array::from_fn(|i| s0.qd[i]);
            let mut samples = vec![s0.clone()];
            let mut last = s0.clone();
            let mut drift = Drift::new(e0, lag::energy_and_scale(l, s0).1);
            let every = samples_every(steps);
            for k in 1..=steps {
                ode::yoshida4_step(&accel, &mut q, &mut v, h);
                let s = State { q: q.to_vec(), qd: v.to_vec(), t: t0 + k as f64 * h };
                let (e, size) = lag::energy_and_scale(l, &s);
                if !e.is_finite() {
                    let what = if s.q.iter().chain(&s.qd).all(|x| x.is_finite()) { "the energy" } else { "the state" };
                    return Err(Halted { error: CoreError::NotFinite { what: what.into(), t: s.t }, steps: k - 1, last });
                }
                drift.see(e, size);
                if k % every == 0 || k == steps {
                    samples.push(s.clone());
                }
                if !keep_going(s.t) {
                    return Err(Halted { error: CoreError::Stopped, steps: k, last: s });
                }
                last = s;
            }
            Ok(drift.evolution(samples, last, "yoshida4"))
        }, else Err(Halted::at_start(too_many(), s0)));
    }
    let failure = std::cell::RefCell::new(None);
    with_dim!(2 * n, N => {
        let rhs = |t: f64, y: &[f64; N]| -> [f64; N] {
            let s = State { q: y[..n].to_vec(), qd: y[n..].to_vec(), t };
            match lag::accelerations(l, &s) {
                Ok(m) => std::array::from_fn(|i| if i < n { y[n + i] } else { m.qdd[i - n] }),
                Err(e) => {
                    failure.borrow_mut().get_or_insert(e);
                    [f64::NAN; N]
                }
            }
        };
        let y0: [f64; N] = std::array::from_fn(|i| if i < n { s0.q[i] } else { s0.qd[i - n] });
        let tol = ode::Tolerances { rtol: 1e-12, atol: 1e-14, max_steps: DOPRI5_BUDGET, ..Default::default() };
        let (traj, stop) = ode::dopri5_watched(rhs, s0.t, y0, s0.t + duration, tol, keep_going);
        let at = |k: usize| State { q: traj.y[k][..n].to_vec(), qd: traj.y[k][n..].to_vec(), t: traj.t[k] };
        if let Some(e) = stop {
            let e = match e {
                CoreError::NotFinite { .. } => failure.take().unwrap_or(e),
                e => e,
            };
            return Err(Halted { error: e, steps: traj.t.len() - 1, last: at(traj.t.len() - 1) });
        }
        let every = samples_every(traj.t.len());
        let mut samples = Vec::new();
        let mut drift = Drift::new(e0, 0.0);
        for k in 0..traj.t.len() {
            let s = at(k);
            let (e, size) = lag::energy_and_scale(l, &s);
            if !e.is_finite() {
                let error = CoreError::NotFinite { what: "the energy".into(), t: s.t };
                return Err(Halted { error, steps: k, last: at(k.saturating_sub(1)) });
            }
            drift.see(e, size);
            if k % every == 0 || k + 1 == traj.t.len() {
                samples.push(s);
            }
        }
        let last = samples.last().cloned().unwrap_or_else(|| s0.clone());
        Ok(drift.evolution(samples, last, "dopri5"))
    }, else Err(Halted::at_start(too_many(), s0)))
}

/// The energy along an integration: its largest departure from the start and the energy
/// scale of the motion, for [`Evolution::max_energy_error`].
struct Drift {
    e0: f64,
    end: f64,
    worst: f64,
    scale: f64,
}

impl Drift {
    fn new(e0: f64, size0: f64) -> Self {
        Self { e0, end: e0, worst: 0.0, scale: e0.abs().max(size0) }
    }

    fn see(&mut self, e: f64, size: f64) {
        self.end = e;
        self.worst = self.worst.max((e - self.e0).abs());
        self.scale = self.scale.max(size);
    }

    /// The relative error: 0 when nothing moved (a system at rest with E = 0 everywhere).
    fn relative(&self) -> f64 {
        if self.worst == 0.0 { 0.0 } else { self.worst / self.scale.max(f64::MIN_POSITIVE) }
    }

    fn evolution(&self, samples: Vec<State>, last: State, method: &'static str) -> Evolution {
        Evolution {
            samples,
            last,
            max_energy_error: self.relative(),
            energy_start: self.e0,
            energy_end: self.end,
            method,
        }
    }
}

fn too_many() -> CoreError {
    CoreError::Domain("too many coordinates to integrate (at most 6)".into())
}

/// Integrates Hamilton's equations of `h` from `(q0, p0)` at `t0` for `duration` by DOPRI5
/// (rtol 1e-12). In the returned states `qd` holds the momenta; the energy error is H's.
pub fn evolve_phase(
    h: &impl hamiltonian::PhaseFunction,
    q0: &[f64],
    p0: &[f64],
    t0: f64,
    duration: f64,
) -> Result<Evolution, CoreError> {
    evolve_phase_watched(h, q0, p0, t0, duration, &mut |_| true).map_err(|h| h.error)
}

/// [`evolve_phase`] watched like [`evolve_watched`].
pub fn evolve_phase_watched(
    h: &impl hamiltonian::PhaseFunction,
    q0: &[f64],
    p0: &[f64],
    t0: f64,
    duration: f64,
    keep_going: &mut dyn FnMut(f64) -> bool,
) -> Result<Evolution, Halted> {
    let start = State { q: q0.to_vec(), qd: p0.to_vec(), t: t0 };
    if !(duration.is_finite() && duration >= 0.0) || duration > 1e6 {
        return Err(Halted::at_start(
            CoreError::Domain(format!("duration {} must be between 0 and 10⁶", crate::numbers::short(duration))),
            &start,
        ));
    }
    let n = h.dof();
    let e0 = h.value(q0, p0, t0);
    if !e0.is_finite() {
        return Err(Halted::at_start(CoreError::NotFinite { what: "H".into(), t: t0 }, &start));
    }
    with_dim!(2 * n, N => {
        let rhs = |t: f64, y: &[f64; N]| -> [f64; N] {
            let (qd, pd) = hamiltonian::flow(h, &y[..n], &y[n..], t);
            std::array::from_fn(|i| if i < n { qd[i] } else { pd[i - n] })
        };
        let y0: [f64; N] = std::array::from_fn(|i| if i < n { q0[i] } else { p0[i - n] });
        let tol = ode::Tolerances { rtol: 1e-12, atol: 1e-14, max_steps: DOPRI5_BUDGET, ..Default::default() };
        let (traj, stop) = ode::dopri5_watched(rhs, t0, y0, t0 + duration, tol, keep_going);
        let at = |k: usize| State { q: traj.y[k][..n].to_vec(), qd: traj.y[k][n..].to_vec(), t: traj.t[k] };
        if let Some(e) = stop {
            return Err(Halted { error: e, steps: traj.t.len() - 1, last: at(traj.t.len() - 1) });
        }
        let every = (traj.t.len() / 2000).max(1);
        let mut samples = Vec::new();
        let mut drift = Drift::new(e0, 0.0);
        for k in 0..traj.t.len() {
            let s = at(k);
            let e = h.value(&s.q, &s.qd, s.t);
            if !e.is_finite() {
                let error = CoreError::NotFinite { what: "H".into(), t: s.t };
                return Err(Halted { error, steps: k, last: at(k.saturating_sub(1)) });
            }
            // p·∂H/∂p is twice the kinetic energy of H = p²/2m + V.
            let (_, dp) = hamiltonian::gradient(h, &s.q, &s.qd, s.t);
            let pv: f64 = s.qd.iter().zip(&dp).map(|(a, b)| a * b).sum();
            drift.see(e, e.abs().max(pv.abs()));
            if k % every == 0 || k + 1 == traj.t.len() {
                samples.push(s);
            }
        }
        let last = samples.last().cloned().unwrap_or(start.clone());
        Ok(drift.evolution(samples, last, "dopri5"))
    }, else Err(Halted::at_start(too_many(), &start)))
}

/// `sup_v (p·v − f(v))` for a formula `f`: one variable by bracketing (non-smooth `f` and
/// unbounded suprema included), two or three by Newton's method with exact Hessians.
#[derive(Debug)]
pub struct LegendreModel {
    f: Expr,
    dim: usize,
    slots: Vec<Slot>,
}

impl LegendreModel {
    pub fn new(f: &str, variables: &[String], slopes: &[String], params: &[String]) -> Result<Self, BuildError> {
        let dim = variables.len();
        if dim == 0 || dim > 3 || slopes.len() != dim {
            return Err(BuildError::Spec("legendre takes 1 to 3 variables and as many slopes".into()));
        }
        let empty: Vec<String> = Vec::new();
        let scope = Scope::new(variables.iter().chain(params).map(|n| (n.as_str(), &empty[..])));
        let f = parse_formula(f, &scope).map_err(|e| BuildError::Spec(format!("legendre f '{f}': {e}")))?;
        let slots = slopes.iter().chain(params).map(|n| Slot::new(n.clone())).collect();
        Ok(Self { f, dim, slots })
    }
}

impl Model for LegendreModel {
    fn op(&self) -> &str {
        "legendre"
    }
    fn slots(&self) -> &[Slot] {
        &self.slots
    }
    fn output(&self) -> Shape {
        Shape::Numbers(1)
    }
    fn compute(&self, x: &[f64]) -> Result<Value, ModelError> {
        let (p, params) = x.split_at(self.dim);
        let f = &self.f;
        let value = match self.dim {
            1 => {
                let f = |v: num_dual::Dual64| {
                    let mut vars: SmallVec<[num_dual::Dual64; 8]> = SmallVec::from_elem(v, 1);
                    vars.extend(params.iter().map(|&c| num_dual::Dual64::from_re(c)));
                    f.eval(&vars)
                };
                legendre::conjugate_1d(f, p[0], legendre::Interval::REAL_LINE, 0.0)?
            }
            2 => nd::<2>(f, p, params)?,
            _ => nd::<3>(f, p, params)?,
        };
        Ok(Value::Numbers(vec![value]))
    }
}

fn nd<const N: usize>(f: &Expr, p: &[f64], params: &[f64]) -> Result<f64, CoreError> {
    use num_dual::Dual2Vec;
    type D<const N: usize> = Dual2Vec<f64, nalgebra::Const<N>>;
    let g = |v: nalgebra::SVector<D<N>, N>| -> D<N> {
        let mut vars: SmallVec<[D<N>; 8]> = v.iter().copied().collect();
        vars.extend(params.iter().map(|&c| D::<N>::from_re(c)));
        f.eval(&vars)
    };
    legendre::conjugate_nd(g, nalgebra::SVector::<f64, N>::from_column_slice(p))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::{ModelSpec, Systems, build, compute_checked};
    use crate::physics::{oscillations, systems};
    use crate::rng::SplitMix64;

    fn systems_from(json: &str) -> Systems {
        let spec: crate::models::SystemSpec = serde_json::from_str(json).unwrap();
        let mut m = Systems::default();
        m.insert(spec);
        m
    }

    const PENDULUM: &str = r#"{"name": "pendulum", "coordinates": ["theta"],
        "params": [{"name": "m", "positive": true}, {"name": "l", "positive": true}, {"name": "g", "positive": true}],
        "lagrangian": "m l^2 dtheta^2/2 + m g l cos(theta)",
        "equilibria": [{"name": "down", "q": {"theta": "0"}}, {"name": "up", "q": {"theta": "3"}, "guess": true}]}"#;

    fn model(json: &str, systems: &Systems) -> Arc<dyn Model> {
        let spec: ModelSpec = serde_json::from_str(json).unwrap();
        build(&spec, systems).unwrap()
    }

    #[test]
    fn pendulum_operators() {
        let sys = systems_from(PENDULUM);
        let (m, l, g) = (1.3, 0.8, 9.81);
        let acc = model(r#"{"op": "accelerations", "system": "pendulum"}"#, &sys);
        let names: Vec<&str> = acc.slots().iter().map(|s| s.name.as_str()).collect();
        assert_eq!(names, ["m", "l", "g", "theta", "dtheta", "t"]);
        let v = compute_checked(acc.as_ref(), &[m, l, g, 0.7, 0.2, 0.0]).unwrap();
        assert!((v.numbers()[0] + g / l * 0.7f64.sin()).abs() < 1e-13);
        assert!(matches!(
            compute_checked(acc.as_ref(), &[m, -l, g, 0.7, 0.2, 0.0]),
            Err(ModelError::NotPositive { .. })
        ));
        let up = model(r#"{"op": "modes", "system": "pendulum", "at": "up", "output": "stability"}"#, &sys);
        assert_eq!(compute_checked(up.as_ref(), &[m, l, g, 0.0]).unwrap(), Value::Choice("unstable".into()));
        let w2 = model(r#"{"op": "modes", "system": "pendulum", "at": "down"}"#, &sys);
        assert!((compute_checked(w2.as_ref(), &[m, l, g, 0.0]).unwrap().numbers()[0] - g / l).abs() < 1e-12);
        let period = model(r#"{"op": "libration", "system": "pendulum", "at": "down", "output": "period"}"#, &sys);
        let theta0: f64 = 2.0;
        let e = -m * g * l * theta0.cos();
        let t = compute_checked(period.as_ref(), &[m, l, g, e, 0.0]).unwrap().numbers()[0];
        let want = 4.0 * systems::elliptic_k((theta0 / 2.0).sin()) * (l / g).sqrt();
        assert!((t - want).abs() < 1e-9 * want);
        let h = model(r#"{"op": "hamiltonian", "system": "pendulum"}"#, &sys);
        let pth = 0.4;
        let hv = compute_checked(h.as_ref(), &[m, l, g, 0.7, pth, 0.0]).unwrap().numbers()[0];
        let want = pth * pth / (2.0 * m * l * l) - m * g * l * 0.7f64.cos();
        assert!((hv - want).abs() < 1e-12 * want.abs().max(1.0));
        let pb = model(r#"{"op": "poisson", "system": "pendulum", "f": "p_theta", "g": "theta"}"#, &sys);
        assert_eq!(compute_checked(pb.as_ref(), &[m, l, g, 0.7, pth, 0.0]).unwrap().numbers()[0], 1.0);
    }

    #[test]
    fn a_pendulum_keeps_its_energy_over_a_hundred_time_units() {
        let sys = systems_from(PENDULUM);
        let s = sys.get("pendulum").unwrap();
        let p = [1.0, 1.0, 1.0];
        let b = s.bind(&p);
        let ev = evolve(&b, &State { q: vec![2.0], qd: vec![0.0], t: 0.0 }, 100.0).unwrap();
        assert_eq!(ev.method, "yoshida4");
        assert!(ev.max_energy_error < 1e-8, "{}", ev.max_energy_error);
        // The same run by DOPRI5 (a double pendulum is not separable) keeps energy to 1e-9.
        let dp = systems_from(
            r#"{"name": "dp", "coordinates": ["a", "b"], "params": [],
            "lagrangian": "da^2 + da db cos(a - b) + db^2/2 + 2 cos(a) + cos(b)"}"#,
        );
        let dp = dp.get("dp").unwrap();
        let b = dp.bind(&[]);
        let ev = evolve(&b, &State { q: vec![1.0, -0.5], qd: vec![0.0, 0.0], t: 0.0 }, 20.0).unwrap();
        assert_eq!(ev.method, "dopri5");
        assert!(ev.max_energy_error < 1e-8, "{}", ev.max_energy_error);
    }

    #[test]
    fn generic_modes_equal_the_hand_written_matrices_for_random_double_pendulums() {
        let sys = systems_from(
            r#"{"name": "dp", "coordinates": ["theta1", "theta2"],
            "params": [{"name": "m1"}, {"name": "m2"}, {"name": "l1"}, {"name": "l2"}, {"name": "g"}],
            "particles": [{"mass": "m1", "position": ["l1 sin(theta1)", "-l1 cos(theta1)"]},
                          {"mass": "m2", "position": ["l1 sin(theta1) + l2 sin(theta2)", "-l1 cos(theta1) - l2 cos(theta2)"]}],
            "potential": "-(m1 + m2) g l1 cos(theta1) - m2 g l2 cos(theta2)",
            "equilibria": [{"name": "hanging", "q": {}}]}"#,
        );
        let w2 = model(r#"{"op": "modes", "system": "dp", "at": "hanging"}"#, &sys);
        let shape = model(r#"{"op": "modes", "system": "dp", "at": "hanging", "output": "shape", "mode": 1}"#, &sys);
        let mm = model(r#"{"op": "modes", "system": "dp", "at": "hanging", "output": "mass_matrix"}"#, &sys);
        let mut r = SplitMix64::new(12);
        for _ in 0..200 {
            let p = [
                r.uniform(0.2, 5.0),
                r.uniform(0.2, 5.0),
                r.uniform(0.2, 3.0),
                r.uniform(0.2, 3.0),
                r.uniform(1.0, 20.0),
            ];
            let mut x = p.to_vec();
            x.push(0.0);
            let hand = oscillations::double_pendulum(p[0], p[1], p[2], p[3], p[4]).unwrap();
            let got = compute_checked(w2.as_ref(), &x).unwrap();
            for (a, b) in got.numbers().iter().zip(&hand.omega_squared) {
                assert!((a - b).abs() <= 1e-12 * b.abs());
            }
            let s = compute_checked(shape.as_ref(), &x).unwrap();
            let h = &hand.shapes[0];
            let sign = if s.numbers()[0] * h[0] < 0.0 { -1.0 } else { 1.0 };
            for i in 0..2 {
                assert!((sign * s.numbers()[i] - h[i]).abs() <= 1e-10 * (1.0 + h[i].abs()));
            }
            let (hm, _) = oscillations::double_pendulum_matrices(p[0], p[1], p[2], p[3], p[4]).unwrap();
            let m = compute_checked(mm.as_ref(), &x).unwrap();
            for (a, b) in m.numbers().iter().zip(hm.transpose().iter()) {
                assert!((a - b).abs() <= 1e-12 * hm.norm());
            }
        }
    }

    #[test]
    fn legendre_of_formulas_matches_the_closed_forms() {
        let power = LegendreModel::new("abs(v)^beta/beta", &["v".into()], &["p".into()], &["beta".into()]).unwrap();
        let quad = LegendreModel::new(
            "(M11 v1^2 + 2 M12 v1 v2 + M22 v2^2)/2",
            &["v1".into(), "v2".into()],
            &["p1".into(), "p2".into()],
            &["M11".into(), "M12".into(), "M22".into()],
        )
        .unwrap();
        let abs = LegendreModel::new("abs(v)", &["v".into()], &["p".into()], &[]).unwrap();
        let mut r = SplitMix64::new(13);
        for _ in 0..200 {
            let (beta, p) = (r.uniform(1.5, 6.0), r.uniform(-4.0, 4.0));
            let alpha = beta / (beta - 1.0);
            let got = power.compute(&[p, beta]).unwrap().numbers()[0];
            let want = p.abs().powf(alpha) / alpha;
            assert!((got - want).abs() <= 1e-12 * (1.0 + want));
            let (a, b, c) = (r.uniform(0.5, 3.0), r.uniform(-0.4, 0.4), r.uniform(0.5, 3.0));
            let (p1, p2) = (r.uniform(-2.0, 2.0), r.uniform(-2.0, 2.0));
            let det = a * c - b * b;
            let want = (c * p1 * p1 - 2.0 * b * p1 * p2 + a * p2 * p2) / (2.0 * det);
            let got = quad.compute(&[p1, p2, a, b, c]).unwrap().numbers()[0];
            assert!((got - want).abs() <= 1e-12 * (1.0 + want.abs()));
        }
        assert_eq!(abs.compute(&[0.4]).unwrap().numbers()[0], 0.0);
        assert_eq!(abs.compute(&[1.5]).unwrap().numbers()[0], f64::INFINITY);
    }
}

/// `L(Lf)` of a function of one variable on an interval: its convex envelope (Theorem 9.4).
#[derive(Debug)]
pub struct BiconjugateModel {
    f: Expr,
    range: [f64; 2],
    slots: Vec<Slot>,
}

impl BiconjugateModel {
    pub fn new(f: &str, variable: &str, range: [f64; 2], params: &[String]) -> Result<Self, BuildError> {
        if !(range[0].is_finite() && range[1].is_finite() && range[0] < range[1]) {
            return Err(BuildError::Spec(format!("legendre.biconjugate: range {range:?} must be finite, lo < hi")));
        }
        let empty: Vec<String> = Vec::new();
        let names = std::iter::once(variable).chain(params.iter().map(String::as_str));
        let scope = Scope::new(names.map(|n| (n, &empty[..])));
        let f = parse_formula(f, &scope).map_err(|e| BuildError::Spec(format!("legendre.biconjugate f '{f}': {e}")))?;
        let slots = std::iter::once(variable).chain(params.iter().map(String::as_str)).map(Slot::new).collect();
        Ok(Self { f, range, slots })
    }
}

impl Model for BiconjugateModel {
    fn op(&self) -> &str {
        "legendre.biconjugate"
    }
    fn slots(&self) -> &[Slot] {
        &self.slots
    }
    fn output(&self) -> Shape {
        Shape::Numbers(1)
    }
    fn compute(&self, x: &[f64]) -> Result<Value, ModelError> {
        // f at v with the parameters of this call (slot 0 is the variable).
        let f = |v: f64| {
            let mut vars: SmallVec<[f64; 8]> = SmallVec::from_slice(x);
            vars[0] = v;
            self.f.eval(&vars)
        };
        let value = legendre::biconjugate_1d(f, x[0], self.range[0], self.range[1])?;
        Ok(Value::Numbers(vec![value]))
    }
}
