//! The Lagrangian lab: a system (a preset from `systems.json`, or a Lagrangian or
//! Hamiltonian typed by the user) analysed at a state: accelerations, momenta, energy,
//! cyclic coordinates, the equilibrium near the state with its normal modes, the
//! Hamiltonian, and optionally an integration with its energy error and a phase plot.
//!
//! Pure: `lagrange lab` prints an [`Analysis`] as text or JSON, the TUI's lab screen shows
//! the same text.

use crate::expr::{Scope, identifiers, parse_formula};
use crate::models::mechanics::{Evolution, evolve, evolve_phase, probe_states};
use crate::models::{System, SystemSpec, Systems};
use crate::numbers::{Num, short};
use crate::physics::CoreError;
use crate::physics::hamiltonian::{self as ham, PhaseFunction};
use crate::physics::lagrangian::{self as lag, State};
use crate::plot::{Layer, Panel, Plot, Style};
use serde::Serialize;
use std::collections::BTreeMap;
use std::sync::Arc;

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
}

/// A system ready to analyse, with its parameter values and the state.
#[derive(Debug, Clone)]
pub struct Lab {
    pub system: Arc<System>,
    pub params: Vec<f64>,
    /// Parameters that got the value 1 because none was given.
    pub defaulted: Vec<String>,
    pub state: State,
}

fn formula_error(text: &str, scope: &Scope, what: &str) -> Option<LabError> {
    parse_formula(text, scope).err().map(|e| LabError::Formula(format!("{what}:\n{}", e.render(text))))
}

/// The system a typed formula describes: coordinates given or read off the velocities it
/// mentions (`x` for `dx`), every other name a parameter.
fn typed_system(
    formula: &str,
    hamiltonian: bool,
    coords: Option<&[String]>,
    given: &[(String, f64)],
) -> Result<SystemSpec, LabError> {
    let names = identifiers(formula).map_err(|e| LabError::Formula(format!("the formula:\n{}", e.render(formula))))?;
    let coords: Vec<String> = match coords {
        Some(c) => c.to_vec(),
        None if hamiltonian => {
            return Err(LabError::Input(
                "a Hamiltonian needs its coordinates: --coords q1,q2 (momenta are p_q1, p_q2)".into(),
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
            "no coordinates: name them with --coords, or write the velocities as d<q> (dtheta for θ̇)".into(),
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
    let spec = serde_json::json!({
        "name": "typed",
        "title": if hamiltonian { "Your Hamiltonian" } else { "Your Lagrangian" },
        "coordinates": coords,
        "params": params.iter().map(|p| SystemParamSpecJson { name: p.clone() }).collect::<Vec<_>>(),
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
            System::compile(&typed_system(l, false, req.coords.as_deref(), &req.params)?)
                .map_err(|e| LabError::Input(e.to_string()))?,
        ),
        (None, None, Some(h)) => Arc::new(
            System::compile(&typed_system(h, true, req.coords.as_deref(), &req.params)?)
                .map_err(|e| LabError::Input(e.to_string()))?,
        ),
        (None, None, None) => {
            return Err(LabError::Input(
                "name a preset (lagrange lab --list) or give --lagrangian or --hamiltonian".into(),
            ));
        }
        _ => return Err(LabError::Input("give one of a preset, --lagrangian or --hamiltonian".into())),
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
                "parameter {} = {v} must be {}",
                p.name,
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
    Ok(Lab { system, params, defaulted, state: State { q, qd, t } })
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
    pub evolution: Option<Evolution>,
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

/// Analyses the prepared system at its state.
pub fn analyse(lab: Lab, req: &Request) -> Result<Analysis, LabError> {
    let sys = lab.system.clone();
    let b = sys.bind(&lab.params);
    let s = lab.state.clone();
    let probes = probe_states(&s);
    if sys.is_hamiltonian() {
        let (qd, pd) = ham::flow(&b, &s.q, &s.qd, s.t);
        let cyclic = (0..sys.dof())
            .filter(|&i| {
                std::iter::once(&s).chain(&probes).all(|st| {
                    ham::gradient(&b, &st.q, &st.qd, st.t).0[i].abs()
                        <= 1e-12 * (1.0 + b.value(&st.q, &st.qd, st.t).abs())
                })
            })
            .map(|i| Cyclic { coord: sys.coords[i].clone(), momentum: s.qd[i], leak: None })
            .collect();
        let energy = b.value(&s.q, &s.qd, s.t);
        let evolution = req.evolve.map(|t| evolve_phase(&b, &s.q, &s.qd, s.t, t)).transpose()?;
        return Ok(Analysis {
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
    let motion = lag::accelerations(&b, &s)?;
    let momenta = lag::momenta(&b, &s);
    let energy = lag::energy(&b, &s);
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
    let guess: Vec<f64> = match &req.equilibrium {
        Some(g) => {
            let mut q = s.q.clone();
            for (name, v) in g {
                let i = sys.coords.iter().position(|c| c == name).ok_or_else(|| {
                    LabError::Input(format!("--equilibrium: '{name}' is not a coordinate ({})", sys.coords.join(", ")))
                })?;
                q[i] = *v;
            }
            q
        }
        None => s.q.clone(),
    };
    let equilibrium = if lag::Lagrangian::constraint_count(&b) > 0 {
        Err(CoreError::Domain(
            "not searched for constrained systems; describe the system in coordinates that solve the constraints"
                .into(),
        ))
    } else {
        lag::equilibrium(&b, &guess, s.t)
    };
    let equilibrium = match equilibrium {
        Ok(q) => match lag::oscillations(&b, &q, s.t) {
            Ok(osc) => Ok(EquilibriumReport {
                m: rows(&osc.m),
                k: rows(&osc.k),
                omega2: osc.omega_squared,
                shapes: osc.shapes,
                stable: osc.stable,
                gyroscopic: osc.gyroscopic,
                q,
            }),
            // The equilibrium is there; only its small oscillations are not defined.
            Err(e) => Err(format!("{} at t = {}; no modes: {e}", pairs(&sys.coords, &q), s.t)),
        },
        Err(e) if req.equilibrium.is_some() => {
            return Err(LabError::Input(format!("no equilibrium near the guess: {e}")));
        }
        Err(e) => Err(format!("none near the state ({e})")),
    };
    let hamiltonian = lag::hamiltonian(&b, &s.q, &momenta, s.t).map_err(|e| e.to_string());
    let evolution = req.evolve.map(|t| evolve(&b, &s, t)).transpose()?;
    Ok(Analysis {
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
        let s = &self.lab.state;
        out.push(format!(
            "state: {}, {}, t = {}",
            pairs(&sys.coords, &s.q),
            pairs(&self.second_names(), &s.qd),
            short(s.t)
        ));
        out.push(String::new());
        let n = sys.dof();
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
            out.push(format!("accelerations: {}", pairs(&names, &self.accelerations)));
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
            match &self.equilibrium {
                Ok(e) => {
                    out.push(format!("equilibrium: {}", pairs(&sys.coords, &e.q)));
                    out.push(format!("  M = {}, K = {}", matrix(&e.m), matrix(&e.k)));
                    let kind = if e.gyroscopic { ", gyroscopic" } else { "" };
                    let w: Vec<String> = e.omega2.iter().map(|x| short(*x)).collect();
                    out.push(format!(
                        "  ω² = {} ({}{kind})",
                        w.join(", "),
                        if e.stable { "stable" } else { "unstable" }
                    ));
                    for (k, shape) in e.shapes.iter().enumerate().take(n) {
                        out.push(format!(
                            "  mode {}: ω² = {}, shape {}",
                            k + 1,
                            short(e.omega2[k]),
                            pairs(&sys.coords, shape)
                        ));
                    }
                }
                Err(e) => out.push(format!("equilibrium: {e}")),
            }
        }
        if let Some(ev) = &self.evolution {
            out.push(format!(
                "after t = {} ({}): {}, {}",
                short(ev.last.t - s.t),
                ev.method,
                pairs(&sys.coords, &ev.last.q),
                pairs(&self.second_names(), &ev.last.qd)
            ));
            out.push(format!("  largest relative energy error on the way: {}", short(ev.max_energy_error)));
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
        let ev = self.evolution.as_ref()?;
        let sys = &self.lab.system;
        let range = |xs: &mut dyn Iterator<Item = f64>| {
            let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
            let pad = 0.05 * (hi - lo).max(1e-9);
            (lo - pad, hi + pad)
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
            title: format!(
                "{}: {} over t = {} (energy error {})",
                sys.title,
                ev.method,
                short(ev.last.t - self.lab.state.t),
                short(ev.max_energy_error)
            ),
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
            "cyclic": self.cyclic.iter().map(|c| (c.coord.clone(), serde_json::json!({"momentum": Num(c.momentum), "conserved": c.leak.is_none(), "why_not": c.leak}))).collect::<BTreeMap<_, _>>(),
        });
        if sys.is_hamiltonian() {
            let names: Vec<String> =
                sys.coords.iter().map(|c| format!("d{c}")).chain(sys.momenta.iter().map(|p| format!("d{p}"))).collect();
            out["flow"] = serde_json::json!(keyed(&names, &self.accelerations));
            out["hamiltonian"] = serde_json::json!(Num(self.energy));
        } else {
            out["accelerations"] = serde_json::json!(keyed(&sys.coords, &self.accelerations));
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
        }
        if let Some(ev) = &self.evolution {
            out["final_state"] = serde_json::json!(keyed(
                &sys.coords.iter().chain(&second).cloned().collect::<Vec<_>>(),
                &ev.last.q.iter().chain(&ev.last.qd).copied().collect::<Vec<_>>()
            ));
            out["final_time"] = serde_json::json!(Num(ev.last.t));
            out["max_energy_error"] = serde_json::json!(Num(ev.max_energy_error));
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
        let e = analyse(prepare(&p, &singular).unwrap(), &singular).unwrap_err();
        assert!(e.to_string().contains("singular"), "{e}");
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
