//! Mechanical systems as data: coordinates, parameters, and one of a Lagrangian, particles
//! with positions and a potential, or a Hamiltonian; optional Rayleigh dissipation,
//! holonomic constraints and named equilibria.
//!
//! Formulas are parsed once, when the system is compiled. In them, each coordinate `q`
//! has its velocity `dq` (or the dotted letter, `θ̇`), time is `t`, and the parameters are
//! the system's own names. With particles, the kinetic energy is derived, not typed:
//! `T = Σ ½ m |ṙ|²`, where each `ṙ` is the derivative of the position formula along the
//! motion (one dual-number pass per component), as the notes' recipe says: choose
//! coordinates, write the positions, differentiate.

use super::BuildError;
use crate::expr::{Dim, Expr, Scope, names, parse_formula};
use crate::physics::hamiltonian::PhaseFunction;
use crate::physics::lagrangian::{Lagrangian, Scalar};
use num_dual::Dual;
use serde::Deserialize;
use smallvec::SmallVec;
use std::collections::BTreeMap;

/// Most coordinates a system may have.
pub const MAX_DOF: usize = 12;

/// A coordinate: its ASCII name, with extra spellings.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum CoordinateSpec {
    Name(String),
    Full {
        name: String,
        #[serde(default)]
        aliases: Vec<String>,
        /// Its dimension (`"1"` for an angle, `"L"` for a length).
        #[serde(default)]
        dimension: Option<String>,
    },
}

impl CoordinateSpec {
    fn name(&self) -> &str {
        match self {
            CoordinateSpec::Name(n) | CoordinateSpec::Full { name: n, .. } => n,
        }
    }
    /// The declared dimension, if any.
    pub fn dimension(&self) -> Option<&str> {
        match self {
            CoordinateSpec::Name(_) => None,
            CoordinateSpec::Full { dimension, .. } => dimension.as_deref(),
        }
    }
    fn aliases(&self) -> &[String] {
        match self {
            CoordinateSpec::Name(_) => &[],
            CoordinateSpec::Full { aliases, .. } => aliases,
        }
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SystemParamSpec {
    pub name: String,
    /// A value for the lab and for plots.
    #[serde(default)]
    pub default: Option<f64>,
    /// Masses, lengths and the like: refused when not positive.
    #[serde(default)]
    pub positive: bool,
    #[serde(default)]
    pub meaning: Option<String>,
    /// Its physical dimension (`"L T^-2"` for g).
    #[serde(default)]
    pub dimension: Option<String>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticleSpec {
    /// The mass, a formula in the parameters.
    pub mass: String,
    /// Cartesian position components (one to three), formulas in the coordinates and `t`.
    pub position: Vec<String>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EquilibriumSpec {
    pub name: String,
    /// Coordinate values, formulas in the parameters (`"acos(g/(R Omega^2))"` or `"0"`).
    pub q: BTreeMap<String, String>,
    /// Whether `q` is a starting guess that Newton's method refines (else it is exact).
    #[serde(default)]
    pub guess: bool,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SystemSpec {
    pub name: String,
    #[serde(default)]
    pub title: Option<String>,
    #[serde(default)]
    pub about: Option<String>,
    pub coordinates: Vec<CoordinateSpec>,
    #[serde(default)]
    pub params: Vec<SystemParamSpec>,
    #[serde(default)]
    pub lagrangian: Option<String>,
    #[serde(default)]
    pub particles: Option<Vec<ParticleSpec>>,
    /// With particles: `U(q, q̇, t)`, so `L = T − U` (velocity-dependent for a charge).
    #[serde(default)]
    pub potential: Option<String>,
    /// `H(q, p, t)` with momenta `p_<q>` (or the names in `momenta`).
    #[serde(default)]
    pub hamiltonian: Option<String>,
    #[serde(default)]
    pub momenta: Option<Vec<String>>,
    /// Rayleigh's dissipation function `F(q, q̇, t)`.
    #[serde(default)]
    pub dissipation: Option<String>,
    /// Holonomic constraints `g(q, t) = 0`.
    #[serde(default)]
    pub constraints: Vec<String>,
    #[serde(default)]
    pub equilibria: Vec<EquilibriumSpec>,
    /// A state to start from in the lab: coordinate and velocity values.
    #[serde(default)]
    pub state: BTreeMap<String, f64>,
}

/// A parameter of a compiled system.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    pub name: String,
    pub default: Option<f64>,
    pub positive: bool,
    pub meaning: Option<String>,
    /// Its declared dimension.
    pub dimension: Option<Dim>,
}

#[derive(Debug, Clone)]
enum Form {
    Lagrangian(Expr),
    Particles { particles: Vec<(Expr, Vec<Expr>)>, potential: Option<Expr> },
    Hamiltonian(Expr),
}

#[derive(Debug, Clone)]
pub struct Equilibrium {
    pub name: String,
    /// One formula per coordinate, in the parameters.
    pub q: Vec<Expr>,
    pub guess: bool,
}

/// A compiled system: formulas parsed in the layout `[q, q̇ (or p), t, parameters]`.
#[derive(Debug, Clone)]
pub struct System {
    pub name: String,
    pub title: String,
    pub about: String,
    pub coords: Vec<String>,
    /// Spellings accepted for each coordinate (folded to the ASCII name).
    pub coord_aliases: Vec<Vec<String>>,
    /// Each coordinate's declared dimension.
    pub coord_dims: Vec<Option<Dim>>,
    pub momenta: Vec<String>,
    pub params: Vec<Param>,
    form: Form,
    dissipation: Option<Expr>,
    constraints: Vec<Expr>,
    pub equilibria: Vec<Equilibrium>,
    pub state: BTreeMap<String, f64>,
    /// The source formulas, for display.
    pub source: String,
}

impl System {
    /// The declared dimensions of the layout `[q, q̇, t, parameters]` (`phase`: `[q, p, t,
    /// parameters]`, a momentum being energy × time per coordinate), None where undeclared.
    fn layout_dims(&self, phase: bool) -> Vec<Option<Dim>> {
        let time = Dim::of([0, 0, 1, 0, 0]);
        let second = self
            .coord_dims
            .iter()
            .map(|d| d.and_then(|d| if phase { Dim::of(Dim::ACTION).per(d) } else { d.per(time) }));
        self.coord_dims
            .iter()
            .copied()
            .chain(second)
            .chain(std::iter::once(Some(time)))
            .chain(self.params.iter().map(|p| p.dimension))
            .collect()
    }

    /// The declared dimension of a model slot of this system: a coordinate, a velocity
    /// `dq`, `t`, or a parameter.
    pub fn slot_dimension(&self, slot: &str) -> Option<Dim> {
        let dims = self.layout_dims(false);
        let velocities = self.coords.iter().map(|c| format!("d{c}"));
        let names: Vec<String> = self
            .coords
            .iter()
            .cloned()
            .chain(velocities)
            .chain(std::iter::once("t".to_string()))
            .chain(self.params.iter().map(|p| p.name.clone()))
            .collect();
        names.iter().position(|n| n == slot).and_then(|i| dims[i])
    }

    /// Whether any coordinate or parameter declares a dimension.
    pub fn declares_dimensions(&self) -> bool {
        self.coord_dims.iter().chain(self.params.iter().map(|p| &p.dimension)).any(Option::is_some)
    }

    /// Where the system's formulas are not dimensionally what they must be: a Lagrangian or
    /// Hamiltonian an energy, a particle's mass a mass and its position a length, the
    /// dissipation function an energy per time, an equilibrium a coordinate's value. Each
    /// problem names the formula (`the Lagrangian '…': …`).
    pub fn dimension_problems(&self) -> Vec<String> {
        use crate::expr::dimension::{check, explain_as};
        if !self.declares_dimensions() {
            return Vec::new();
        }
        let energy = Dim::of(Dim::ENERGY);
        let state = self.layout_dims(false);
        let mut out = Vec::new();
        let mut test = |what: &str, e: &Expr, vars: &[Option<Dim>], want: Option<Dim>| {
            if let Some(p) = check(e, vars, want) {
                let why = explain_as(e, vars, &p, "it");
                out.push(format!("{what} '{e}': {why}"));
            }
        };
        match &self.form {
            Form::Lagrangian(l) => test("the Lagrangian", l, &state, Some(energy)),
            Form::Hamiltonian(h) => test("the Hamiltonian", h, &self.layout_dims(true), Some(energy)),
            Form::Particles { particles, potential } => {
                for (k, (mass, position)) in particles.iter().enumerate() {
                    test(&format!("particle {} mass", k + 1), mass, &state, Some(Dim::of([1, 0, 0, 0, 0])));
                    for x in position {
                        test(&format!("particle {} position", k + 1), x, &state, Some(Dim::of([0, 1, 0, 0, 0])));
                    }
                }
                if let Some(u) = potential {
                    test("the potential", u, &state, Some(energy));
                }
            }
        }
        if let Some(f) = &self.dissipation {
            test("the dissipation function", f, &state, energy.per(Dim::of([0, 0, 1, 0, 0])));
        }
        for g in &self.constraints {
            test("a constraint", g, &state, None);
        }
        let params: Vec<Option<Dim>> = self.params.iter().map(|p| p.dimension).collect();
        for eq in &self.equilibria {
            for (q, want) in eq.q.iter().zip(&self.coord_dims) {
                test(&format!("equilibrium {}", eq.name), q, &params, *want);
            }
        }
        out
    }
}

fn err(system: &str, message: impl Into<String>) -> BuildError {
    BuildError::System { system: system.to_string(), message: message.into() }
}

fn valid_name(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic()) && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

impl System {
    /// Checks and parses a system spec.
    #[allow(
        clippy::too_many_lines,
        reason = "validation of every field of a spec in file order, each with its own message"
    )]
    pub fn compile(spec: &SystemSpec) -> Result<System, BuildError> {
        let name = spec.name.as_str();
        let n = spec.coordinates.len();
        if n == 0 || n > MAX_DOF {
            return Err(err(name, format!("needs 1 to {MAX_DOF} coordinates, not {n}")));
        }
        let coords: Vec<String> = spec.coordinates.iter().map(|c| c.name().to_string()).collect();
        let momenta: Vec<String> = match &spec.momenta {
            Some(m) if m.len() != n => return Err(err(name, "give one momentum name per coordinate")),
            Some(m) => m.clone(),
            None => coords.iter().map(|c| format!("p_{c}")).collect(),
        };
        let velocities: Vec<String> = coords.iter().map(|c| format!("d{c}")).collect();
        let dim = |what: String, text: Option<&str>| -> Result<Option<Dim>, BuildError> {
            text.map(|t| Dim::parse(t).map_err(|e| err(name, format!("{what}: dimension \"{t}\": {e}")))).transpose()
        };
        let params: Vec<Param> = spec
            .params
            .iter()
            .map(|p| {
                Ok(Param {
                    name: p.name.clone(),
                    default: p.default,
                    positive: p.positive,
                    meaning: p.meaning.clone(),
                    dimension: dim(format!("parameter {}", p.name), p.dimension.as_deref())?,
                })
            })
            .collect::<Result<_, BuildError>>()?;
        let coord_dims: Vec<Option<Dim>> = spec
            .coordinates
            .iter()
            .map(|c| dim(format!("coordinate {}", c.name()), c.dimension()))
            .collect::<Result<_, _>>()?;
        let mut seen = std::collections::BTreeSet::new();
        for s in coords.iter().chain(&velocities).chain(&momenta).chain(params.iter().map(|p| &p.name)) {
            if !valid_name(s) || !seen.insert(names::fold(s)) {
                return Err(err(name, format!("the name '{s}' is invalid or used twice")));
            }
            if let Some(why) = names::reserved(s) {
                return Err(err(name, format!("the name '{s}' {why}")));
            }
        }
        if seen.contains("t") {
            return Err(err(name, "t is time; give the coordinate or parameter another name"));
        }
        let forms = [spec.lagrangian.is_some(), spec.particles.is_some(), spec.hamiltonian.is_some()];
        if forms.iter().filter(|x| **x).count() != 1 {
            return Err(err(name, "give exactly one of lagrangian, particles (with potential) or hamiltonian"));
        }
        if spec.potential.is_some() && spec.particles.is_none() {
            return Err(err(name, "a potential goes with particles; with a lagrangian, write L = T − U"));
        }
        let empty: Vec<String> = Vec::new();
        let aliases: Vec<Vec<String>> = spec.coordinates.iter().map(|c| c.aliases().to_vec()).collect();
        // [q, q̇, t, params] and [q, p, t, params].
        let layout = |second: &[String]| -> Scope {
            let mut entries: Vec<(&str, &[String])> = Vec::new();
            for (c, a) in coords.iter().zip(&aliases) {
                entries.push((c, a));
            }
            for s in second {
                entries.push((s, &empty));
            }
            entries.push(("t", &empty));
            for p in &params {
                entries.push((&p.name, &empty));
            }
            Scope::new(entries)
        };
        let state_scope = layout(&velocities);
        let phase_scope = layout(&momenta);
        let parse = |what: &str, text: &str, scope: &Scope| -> Result<Expr, BuildError> {
            parse_formula(text, scope).map_err(|e| err(name, format!("{what} '{text}': {e}")))
        };
        let form = if let Some(l) = &spec.lagrangian {
            Form::Lagrangian(parse("lagrangian", l, &state_scope)?)
        } else if let Some(ps) = &spec.particles {
            if ps.is_empty() {
                return Err(err(name, "particles must not be empty"));
            }
            let mut particles = Vec::new();
            for (k, p) in ps.iter().enumerate() {
                if p.position.is_empty() || p.position.len() > 3 {
                    return Err(err(name, format!("particle {}: a position has 1 to 3 components", k + 1)));
                }
                let mass = parse(&format!("particle {} mass", k + 1), &p.mass, &state_scope)?;
                let pos = p
                    .position
                    .iter()
                    .map(|x| parse(&format!("particle {} position", k + 1), x, &state_scope))
                    .collect::<Result<Vec<_>, _>>()?;
                particles.push((mass, pos));
            }
            let potential = spec.potential.as_ref().map(|u| parse("potential", u, &state_scope)).transpose()?;
            Form::Particles { particles, potential }
        } else {
            Form::Hamiltonian(parse("hamiltonian", spec.hamiltonian.as_deref().unwrap_or("0"), &phase_scope)?)
        };
        let dissipation = spec.dissipation.as_ref().map(|f| parse("dissipation", f, &state_scope)).transpose()?;
        let constraints =
            spec.constraints.iter().map(|g| parse("constraint", g, &state_scope)).collect::<Result<Vec<_>, _>>()?;
        let param_scope = Scope::new(params.iter().map(|p| (p.name.as_str(), &empty[..])));
        let mut equilibria = Vec::new();
        for e in &spec.equilibria {
            if let Some(extra) = e.q.keys().find(|k| !coords.contains(k)) {
                return Err(err(name, format!("equilibrium {}: '{extra}' is not a coordinate", e.name)));
            }
            let q = coords
                .iter()
                .map(|c| {
                    let text = e.q.get(c).map_or("0", String::as_str);
                    parse(&format!("equilibrium {} {c}", e.name), text, &param_scope)
                })
                .collect::<Result<Vec<_>, _>>()?;
            equilibria.push(Equilibrium { name: e.name.clone(), q, guess: e.guess });
        }
        for k in spec.state.keys() {
            if !coords.contains(k) && !velocities.contains(k) {
                return Err(err(name, format!("state: '{k}' is not a coordinate or velocity")));
            }
        }
        let source = spec
            .lagrangian
            .as_ref()
            .map(|l| format!("L = {l}"))
            .or_else(|| spec.hamiltonian.as_ref().map(|h| format!("H = {h}")))
            .unwrap_or_else(|| {
                let ps = spec.particles.as_deref().unwrap_or(&[]);
                let parts: Vec<String> =
                    ps.iter().map(|p| format!("m = {}, r = ({})", p.mass, p.position.join(", "))).collect();
                format!("{}; U = {}", parts.join("; "), spec.potential.as_deref().unwrap_or("0"))
            });
        Ok(System {
            name: name.to_string(),
            title: spec.title.clone().unwrap_or_else(|| name.to_string()),
            about: spec.about.clone().unwrap_or_default(),
            coords,
            coord_aliases: aliases,
            coord_dims,
            momenta,
            params,
            form,
            dissipation,
            constraints,
            equilibria,
            state: spec.state.clone(),
            source,
        })
    }

    pub fn dof(&self) -> usize {
        self.coords.len()
    }

    /// Whether the system is given by a Hamiltonian (its L-based operators are refused).
    pub fn is_hamiltonian(&self) -> bool {
        matches!(self.form, Form::Hamiltonian(_))
    }

    pub fn velocity_names(&self) -> Vec<String> {
        self.coords.iter().map(|c| format!("d{c}")).collect()
    }

    /// The scope of phase-space formulas: `[q, p, t, params]`.
    pub fn phase_scope(&self) -> Scope {
        let empty: Vec<String> = Vec::new();
        let mut entries: Vec<(&str, &[String])> = Vec::new();
        for (c, a) in self.coords.iter().zip(&self.coord_aliases) {
            entries.push((c, a));
        }
        for m in &self.momenta {
            entries.push((m, &empty));
        }
        entries.push(("t", &empty));
        for p in &self.params {
            entries.push((&p.name, &empty));
        }
        Scope::new(entries)
    }

    /// Parses an observable `f(q, p, t)` of this system.
    pub fn parse_phase(&self, text: &str) -> Result<Expr, BuildError> {
        parse_formula(text, &self.phase_scope()).map_err(|e| err(&self.name, format!("observable '{text}': {e}")))
    }

    /// The system with its parameters set: every formula specialized to these values, so
    /// the many derivative passes that follow evaluate only what depends on the state.
    pub fn bind<'a>(&'a self, params: &'a [f64]) -> Bound<'a> {
        let n = self.dof();
        let fixed: Vec<Option<f64>> =
            std::iter::repeat_n(None, 2 * n + 1).chain(params.iter().map(|&p| Some(p))).collect();
        let sp = |e: &Expr| e.specialize(&fixed);
        let form = match &self.form {
            Form::Lagrangian(l) => Form::Lagrangian(sp(l)),
            Form::Particles { particles, potential } => Form::Particles {
                particles: particles.iter().map(|(m, r)| (sp(m), r.iter().map(sp).collect())).collect(),
                potential: potential.as_ref().map(sp),
            },
            Form::Hamiltonian(h) => Form::Hamiltonian(sp(h)),
        };
        let dissipation = self.dissipation.as_ref().map(sp);
        let constraints = self.constraints.iter().map(sp).collect();
        // The time's slot in the layout [q, q̇, t, params]: used anywhere in L?
        let uses_time = |e: &Expr| e.used_vars().contains(&(2 * n));
        let time_dependent = match &form {
            Form::Lagrangian(l) => uses_time(l),
            Form::Particles { particles, potential } => {
                particles.iter().any(|(m, r)| uses_time(m) || r.iter().any(uses_time))
                    || potential.as_ref().is_some_and(uses_time)
            }
            Form::Hamiltonian(h) => uses_time(h),
        };
        Bound { sys: self, params, fixed, form, dissipation, constraints, time_dependent }
    }

    /// Where the named equilibrium is, for these parameters (before any refinement).
    pub fn equilibrium_guess(&self, name: &str, params: &[f64]) -> Option<(Vec<f64>, bool)> {
        let e = self.equilibria.iter().find(|e| e.name == name)?;
        Some((e.q.iter().map(|x| x.eval(params)).collect(), e.guess))
    }
}

/// A system with its parameter values: a [`Lagrangian`] (or a Hamiltonian) to differentiate.
#[derive(Debug, Clone)]
pub struct Bound<'a> {
    pub sys: &'a System,
    pub params: &'a [f64],
    /// The layout's parameter slots, fixed (to specialize observables alike).
    fixed: Vec<Option<f64>>,
    form: Form,
    dissipation: Option<Expr>,
    constraints: Vec<Expr>,
    /// Whether the time appears in L (or T and U) at all.
    time_dependent: bool,
}

impl Bound<'_> {
    /// An observable `f(q, p, t)` of the system, specialized to these parameters.
    pub fn observable(&self, f: &Expr) -> Observable<'_> {
        Observable { bound: self, f: f.specialize(&self.fixed) }
    }
}

impl Bound<'_> {
    /// `[q, second, t, params]` lifted to the scalar `S`.
    fn layout<S: Scalar>(&self, q: &[S], second: &[S], t: S) -> SmallVec<[S; 24]> {
        let mut v = SmallVec::with_capacity(2 * q.len() + 1 + self.params.len());
        v.extend_from_slice(q);
        v.extend_from_slice(second);
        v.push(t);
        v.extend(self.params.iter().map(|&p| S::from(p)));
        v
    }
}

impl Lagrangian for Bound<'_> {
    fn dof(&self) -> usize {
        self.sys.dof()
    }

    fn value<S: Scalar>(&self, q: &[S], qd: &[S], t: S) -> S {
        let vars = self.layout(q, qd, t);
        match &self.form {
            Form::Lagrangian(l) => l.eval(&vars),
            Form::Particles { particles, potential } => {
                // ṙ is the derivative of r(q(τ), τ) along q̇: one pass of Dual<S> per component.
                let lifted: SmallVec<[Dual<S>; 24]> = q
                    .iter()
                    .zip(qd)
                    .map(|(&x, &v)| Dual::new(x, v))
                    .chain(qd.iter().map(|&v| Dual::from_re(v)))
                    .chain(std::iter::once(Dual::new(t, S::from(1.0))))
                    .chain(self.params.iter().map(|&p| Dual::from_re(S::from(p))))
                    .collect();
                let mut kinetic = S::from(0.0);
                for (mass, position) in particles {
                    let m = mass.eval(&vars);
                    let mut v2 = S::from(0.0);
                    for x in position {
                        let rd = x.eval(&lifted).eps;
                        v2 += rd * rd;
                    }
                    kinetic += m * v2 * 0.5;
                }
                kinetic - potential.as_ref().map_or(S::from(0.0), |u| u.eval(&vars))
            }
            // Hamiltonian systems have no Lagrangian here; their operators use H.
            Form::Hamiltonian(_) => S::from(f64::NAN),
        }
    }

    fn dissipation<S: Scalar>(&self, q: &[S], qd: &[S], t: S) -> Option<S> {
        self.dissipation.as_ref().map(|f| f.eval(&self.layout(q, qd, t)))
    }

    fn may_depend_on_time(&self) -> bool {
        self.time_dependent
    }

    fn constraint_count(&self) -> usize {
        self.constraints.len()
    }

    fn constraint<S: Scalar>(&self, k: usize, q: &[S], t: S) -> S {
        let zero: SmallVec<[S; 12]> = smallvec::smallvec![S::from(0.0); q.len()];
        self.constraints.get(k).map_or(S::from(0.0), |g| g.eval(&self.layout(q, &zero, t)))
    }
}

impl PhaseFunction for Bound<'_> {
    fn dof(&self) -> usize {
        self.sys.dof()
    }
    fn value<S: Scalar>(&self, q: &[S], p: &[S], t: S) -> S {
        match &self.form {
            Form::Hamiltonian(h) => h.eval(&self.layout(q, p, t)),
            _ => S::from(f64::NAN),
        }
    }
}

/// An observable `f(q, p, t)` of a bound system.
#[derive(Debug, Clone)]
pub struct Observable<'a> {
    pub bound: &'a Bound<'a>,
    pub f: Expr,
}

impl PhaseFunction for Observable<'_> {
    fn dof(&self) -> usize {
        self.bound.sys.dof()
    }
    fn value<S: Scalar>(&self, q: &[S], p: &[S], t: S) -> S {
        self.f.eval(&self.bound.layout(q, p, t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::lagrangian::{State, accelerations, energy};
    use crate::physics::systems;
    use crate::rng::SplitMix64;

    fn spec(json: &str) -> SystemSpec {
        serde_json::from_str(json).unwrap()
    }

    const DOUBLE: &str = r#"{
        "name": "double-pendulum",
        "coordinates": ["theta1", "theta2"],
        "params": [{"name": "m1", "positive": true}, {"name": "m2", "positive": true},
                   {"name": "l1", "positive": true}, {"name": "l2", "positive": true}, {"name": "g"}],
        "particles": [
            {"mass": "m1", "position": ["l1 sin(theta1)", "-l1 cos(theta1)"]},
            {"mass": "m2", "position": ["l1 sin(theta1) + l2 sin(theta2)", "-l1 cos(theta1) - l2 cos(theta2)"]}
        ],
        "potential": "-(m1 + m2) g l1 cos(theta1) - m2 g l2 cos(theta2)",
        "equilibria": [{"name": "hanging", "q": {"theta1": "0", "theta2": "0"}}]
    }"#;

    #[test]
    fn particles_give_the_double_pendulum_lagrangian() {
        let sys = System::compile(&spec(DOUBLE)).unwrap();
        let mut r = SplitMix64::new(11);
        for _ in 0..200 {
            let p: Vec<f64> = vec![
                r.uniform(0.2, 5.0),
                r.uniform(0.2, 5.0),
                r.uniform(0.2, 3.0),
                r.uniform(0.2, 3.0),
                r.uniform(1.0, 20.0),
            ];
            let s = State {
                q: vec![r.uniform(-3.0, 3.0), r.uniform(-3.0, 3.0)],
                qd: vec![r.uniform(-4.0, 4.0), r.uniform(-4.0, 4.0)],
                t: 0.0,
            };
            let b = sys.bind(&p);
            let got = accelerations(&b, &s).unwrap().qdd;
            let want = systems::double_pendulum(p[0], p[1], p[2], p[3], p[4])(0.0, &[s.q[0], s.q[1], s.qd[0], s.qd[1]]);
            for i in 0..2 {
                assert!((got[i] - want[2 + i]).abs() <= 1e-12 * (1.0 + want[2 + i].abs()), "{got:?} {want:?}");
            }
            let e = systems::double_pendulum_energy(p[0], p[1], p[2], p[3], p[4], &[s.q[0], s.q[1], s.qd[0], s.qd[1]]);
            assert!((energy(&b, &s) - e).abs() <= 1e-12 * (1.0 + e.abs()));
        }
    }

    #[test]
    fn bad_systems_are_explained() {
        let bad = [
            (DOUBLE.replace("\"particles\"", "\"lagrangian\": \"0\", \"particles\""), "exactly one of"),
            (DOUBLE.replace("-l1 cos(theta1)\"]}", "-l1 cos(theta3)\"]}"), "unknown name 'theta3'"),
            (DOUBLE.replace("\"theta2\"]", "\"theta1\"]"), "used twice"),
            (DOUBLE.replace("\"name\": \"g\"", "\"name\": \"e\""), "constant"),
            (DOUBLE.replace("\"theta1\": \"0\",", "\"phi\": \"0\","), "not a coordinate"),
        ];
        for (json, want) in bad {
            let e = System::compile(&spec(&json)).unwrap_err().to_string();
            assert!(e.contains(want), "{want}: {e}");
        }
    }
}
