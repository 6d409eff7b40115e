//! The catalog of plots `lagrange plot` and the TUI offer. Each builds a [`Plot`] from
//! named parameters by running the numeric core (integrations, eigenproblems, transforms);
//! the plot engine only draws. Exercises link a plot by name ([`for_exercise`]); the links
//! are checked by `lagrange validate` ([`check_links`]), since the course knows no plots.

pub mod course;
pub mod mechanics;

use crate::course::{Course, Exercise, Problem};
use crate::physics::CoreError;
use crate::plot::Plot;
use std::collections::BTreeMap;

/// Parameter values by name.
pub type Params = BTreeMap<String, f64>;

/// Why a plot could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlotError {
    #[error("--param takes NAME=VALUE, got '{0}'")]
    Syntax(String),
    #[error("plot {plot} has no parameter '{name}'; it has {known}")]
    UnknownParam { plot: String, name: String, known: String },
    #[error("--param {name}: '{value}' is not a number")]
    NotANumber { name: String, value: String },
    #[error("--param {name}: {} is not finite", crate::numbers::format_number(*.value))]
    NotFinite { name: String, value: f64 },
    #[error("{name} = {} must be positive", crate::numbers::format_number(*.value))]
    NotPositive { name: String, value: f64 },
    /// Parameters that do not make sense together (a bound orbit needs E < 0, …).
    #[error("{0}")]
    Params(String),
    /// The parameters push an axis out of the finite numbers (see `Plot::check`).
    #[error("{0}; try less extreme parameters")]
    Axis(String),
    #[error("{0}")]
    Core(#[from] CoreError),
}

pub struct PlotSpec {
    pub name: &'static str,
    pub about: &'static str,
    /// (name, default, meaning)
    pub params: &'static [(&'static str, f64, &'static str)],
    /// Builds the plot; with `results` false, the titles, panel titles and legend entries
    /// that state a result an exercise asks for (a frequency, a verdict, an identity) are
    /// left out or said without it, and the drawing (the dynamics) is the same.
    pub build: fn(&Params, bool) -> Result<Plot, PlotError>,
}

/// Every plot, in the order `lagrange plot` lists them.
pub fn all() -> impl Iterator<Item = &'static PlotSpec> {
    mechanics::PLOTS.iter().chain(course::PLOTS)
}

pub fn find(name: &str) -> Option<&'static PlotSpec> {
    all().find(|p| p.name == name)
}

impl PlotSpec {
    /// Defaults overridden by `overrides` (NAME=VALUE strings); unknown names are errors.
    pub fn params(&self, overrides: &[String]) -> Result<Params, PlotError> {
        let mut p: Params = self.params.iter().map(|(n, v, _)| (n.to_string(), *v)).collect();
        for o in overrides {
            let (name, value) = o.split_once('=').ok_or_else(|| PlotError::Syntax(o.clone()))?;
            let name = name.trim();
            if !p.contains_key(name) {
                let known: Vec<&str> = self.params.iter().map(|(n, _, _)| *n).collect();
                return Err(PlotError::UnknownParam {
                    plot: self.name.to_string(),
                    name: name.to_string(),
                    known: known.join(", "),
                });
            }
            let v: f64 = value
                .trim()
                .parse()
                .map_err(|_| PlotError::NotANumber { name: name.to_string(), value: value.to_string() })?;
            if !v.is_finite() {
                return Err(PlotError::NotFinite { name: name.to_string(), value: v });
            }
            p.insert(name.to_string(), v);
        }
        Ok(p)
    }

    /// The plot with defaults overridden (`results` as in [`PlotSpec::build`]), refused when
    /// they make an axis non-finite.
    pub fn build_with(&self, overrides: &[String], results: bool) -> Result<Plot, PlotError> {
        let plot = (self.build)(&self.params(overrides)?, results)?;
        plot.check().map_err(PlotError::Axis)?;
        Ok(plot)
    }
}

/// A number for a title or legend: a few significant digits.
pub(crate) fn short(x: f64) -> String {
    crate::numbers::short(x)
}

/// Integrates from t = 0 with tight tolerances and a step cap, for smooth curves.
pub(crate) fn solve<const N: usize>(
    f: impl Fn(f64, &[f64; N]) -> [f64; N],
    y0: [f64; N],
    t: f64,
    max_step: f64,
) -> Result<crate::physics::ode::Trajectory<N>, PlotError> {
    let tol = crate::physics::ode::Tolerances { rtol: 1e-10, atol: 1e-12, max_step, max_steps: 2_000_000 };
    Ok(crate::physics::ode::dopri5(f, 0.0, y0, t, tol)?)
}

/// A legend entry that is kept only where results may be shown.
pub(crate) fn result_entry(results: bool, glyph: &str, text: String) -> Option<(String, String)> {
    results.then(|| (glyph.to_string(), text))
}

pub(crate) fn get(p: &Params, name: &str) -> f64 {
    p.get(name).copied().unwrap_or(f64::NAN)
}

pub(crate) fn positive(p: &Params, name: &str) -> Result<f64, PlotError> {
    let v = get(p, name);
    if v > 0.0 && v.is_finite() { Ok(v) } else { Err(PlotError::NotPositive { name: name.to_string(), value: v }) }
}

/// The plot that explains an exercise, built with the student's parameter values. With
/// `results` false (before a first attempt and before the solution is shown) it shows the
/// dynamics but no text that states a result ([`PlotSpec::build`]).
pub fn for_exercise(ex: &Exercise, params: &[f64], results: bool) -> Option<Result<Plot, PlotError>> {
    let link = ex.spec.plot.as_ref()?;
    let spec = find(&link.name)?;
    let mut overrides: Vec<String> = link.params.iter().map(|(k, v)| format!("{k}={v}")).collect();
    for name in &link.from_params {
        if let Some(i) = ex.spec.params.iter().position(|p| &p.name == name) {
            overrides.push(format!("{name}={}", params[i]));
        }
    }
    Some(spec.build_with(&overrides, results))
}

/// Every exercise's plot link: a known plot, known parameters, parameters of its own.
pub fn check_links(course: &Course) -> Vec<Problem> {
    let mut out = Vec::new();
    for ex in course.exercises() {
        let Some(link) = &ex.spec.plot else { continue };
        let mut problem = |message: String| {
            out.push(Problem { file: ex.source.clone(), exercise: Some(ex.id().to_string()), message });
        };
        let Some(plot) = find(&link.name) else {
            problem(format!("unknown plot '{}' (see lagrange plot)", link.name));
            continue;
        };
        let known = |n: &str| plot.params.iter().any(|(p, _, _)| *p == n);
        for n in link.params.keys().chain(&link.from_params) {
            if !known(n) {
                problem(format!("plot {} has no parameter '{n}'", link.name));
            }
        }
        for n in &link.from_params {
            if !ex.spec.params.iter().any(|p| &p.name == n) {
                problem(format!("plot from_params names '{n}', which is not a parameter of the exercise"));
            }
        }
    }
    out
}
