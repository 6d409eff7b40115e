//! The catalog of plots `lagrange plot` and the TUI offer. Each builds a [`Plot`] from
//! named parameters by running the numeric core (integrations, eigenproblems, transforms);
//! the plot engine only draws.

pub mod mechanics;

use crate::plot::Plot;
use std::collections::BTreeMap;

/// Parameter values by name.
pub type Params = BTreeMap<String, f64>;

pub struct PlotSpec {
    pub name: &'static str,
    pub about: &'static str,
    /// (name, default, meaning)
    pub params: &'static [(&'static str, f64, &'static str)],
    pub build: fn(&Params) -> Result<Plot, String>,
}

pub static PLOTS: &[PlotSpec] = mechanics::PLOTS;

pub fn find(name: &str) -> Option<&'static PlotSpec> {
    PLOTS.iter().find(|p| p.name == name)
}

impl PlotSpec {
    /// Defaults overridden by `overrides` (NAME=VALUE strings); unknown names are errors.
    pub fn params(&self, overrides: &[String]) -> Result<Params, String> {
        let mut p: Params = self.params.iter().map(|(n, v, _)| (n.to_string(), *v)).collect();
        for o in overrides {
            let (name, value) = o.split_once('=').ok_or_else(|| format!("--param takes NAME=VALUE, got '{o}'"))?;
            let name = name.trim();
            if !p.contains_key(name) {
                let known: Vec<&str> = self.params.iter().map(|(n, _, _)| *n).collect();
                return Err(format!("plot {} has no parameter '{name}'; it has {}", self.name, known.join(", ")));
            }
            let v: f64 = value.trim().parse().map_err(|_| format!("--param {name}: '{value}' is not a number"))?;
            if !v.is_finite() {
                return Err(format!("--param {name}: {v} is not finite"));
            }
            p.insert(name.to_string(), v);
        }
        Ok(p)
    }

    pub fn build_with(&self, overrides: &[String]) -> Result<Plot, String> {
        (self.build)(&self.params(overrides)?)
    }
}

pub(crate) fn get(p: &Params, name: &str) -> f64 {
    p.get(name).copied().unwrap_or(f64::NAN)
}

pub(crate) fn positive(p: &Params, name: &str) -> Result<f64, String> {
    let v = get(p, name);
    if v > 0.0 && v.is_finite() { Ok(v) } else { Err(format!("{name} = {v} must be positive")) }
}
