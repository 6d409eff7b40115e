//! A validated exercise, bound to its reference model.

use super::references::{Model, Value};
use super::sampling::{IndexSamples, Samples};
use super::schema::{AnswerSpec, ExerciseSpec, Tolerance};
use crate::answer::expr::{Expr, Scope, format_number};
use crate::physics::CoreError;
use std::sync::{Arc, Mutex};

/// Most inputs a reference model takes.
pub const MAX_MODEL_INPUTS: usize = 8;
/// Most parameters, and most variables, an exercise declares.
pub const MAX_SYMBOLS: usize = 16;

/// Where a model input comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Slot {
    Param(usize),
    Var(usize),
    /// Position among the answer's free indices.
    Index(usize),
}

#[derive(Debug, Clone)]
pub struct Exercise {
    pub spec: ExerciseSpec,
    /// Chapter number, as in the file.
    pub chapter: String,
    /// The file it came from, for messages.
    pub source: String,
    pub model: &'static Model,
    /// The variables a formula answer may use.
    pub scope: Scope,
    pub(super) inputs: Vec<Slot>,
    /// `require_positive` formulas, in the scope params ++ variables.
    pub(super) constraints: Vec<Expr>,
    pub tolerance: Tolerance,
    pub samples: usize,
    /// The sample points and references for the last parameter values checked: the same
    /// exercise with the same parameters always gets the same points, so repeated checks
    /// (a student retrying, a class on one variant) skip the core.
    pub(super) cache: CacheSlot,
}

/// Recently used parameter values (as bits) with what was computed for them, most recent
/// first; a few entries so that parallel graders working on different students share it.
pub(super) type CacheSlot = Arc<Mutex<Vec<(Vec<u64>, Cached)>>>;

/// Entries kept per exercise.
pub(super) const CACHE_ENTRIES: usize = 8;

/// What the cache holds: samples for formula-like kinds, assignments for index kinds.
#[derive(Debug, Clone)]
pub(super) enum Cached {
    Samples(Arc<Samples>),
    Index(Arc<IndexSamples>),
}

impl Exercise {
    pub fn id(&self) -> &str {
        &self.spec.id
    }

    pub fn answer(&self) -> &AnswerSpec {
        &self.spec.answer
    }

    pub fn param_names(&self) -> Arc<[String]> {
        self.spec.params.iter().map(|p| p.name.clone()).collect()
    }

    pub fn variable_names(&self) -> Arc<[String]> {
        self.spec.variables.iter().map(|v| v.name.clone()).collect()
    }

    /// Forgets the cached sample points (benchmarks measure the cold path with it).
    pub fn clear_cache(&self) {
        if let Ok(mut c) = self.cache.lock() {
            c.clear();
        }
    }

    /// Parameter values as the exercise file gives them.
    pub fn default_params(&self) -> Vec<f64> {
        self.spec.params.iter().map(|p| p.default).collect()
    }

    /// The reference at one point: parameter values, variable values, free-index values.
    pub fn reference(&self, params: &[f64], vars: &[f64], indices: &[usize]) -> Result<Value, CoreError> {
        // Models take at most MAX_MODEL_INPUTS numbers (checked at load): no allocation here,
        // this runs at every sample point.
        let mut args = [f64::NAN; MAX_MODEL_INPUTS];
        for (a, s) in args.iter_mut().zip(&self.inputs) {
            *a = match *s {
                Slot::Param(i) => params.get(i).copied().unwrap_or(f64::NAN),
                Slot::Var(i) => vars.get(i).copied().unwrap_or(f64::NAN),
                Slot::Index(i) => indices.get(i).map(|&v| v as f64).unwrap_or(f64::NAN),
            };
        }
        let args = &args[..self.inputs.len()];
        // Every model is guarded the same way: no core routine sees a non-finite number,
        // and declared positive inputs are checked under the exercise's own names.
        for (name, &v) in self.model.inputs.iter().zip(args) {
            if !v.is_finite() {
                return Err(CoreError::Domain(format!("{name} = {} is not a finite number", format_number(v))));
            }
            if v <= 0.0 && self.model.positive.contains(name) {
                return Err(CoreError::Domain(format!("{name} = {} must be positive", format_number(v))));
            }
        }
        (self.model.compute)(args)
    }

    /// Whether the `require_positive` formulas that use only parameters hold for `params`
    /// (the rules a variant must satisfy before any variable is sampled).
    pub fn param_rules_hold(&self, params: &[f64]) -> bool {
        let np = self.spec.params.len();
        let mut scratch = Vec::new();
        let mut all = vec![f64::NAN; np + self.spec.variables.len()];
        all[..np].copy_from_slice(&params[..np.min(params.len())]);
        self.constraints
            .iter()
            .filter(|c| c.used_vars().iter().all(|&v| v < np))
            .all(|c| c.eval_with(&all, &mut scratch) > 0.0)
    }

    /// Points for a fully correct answer.
    pub fn points(&self) -> f64 {
        self.spec.points.unwrap_or(1.0)
    }

    /// Whether every `require_positive` formula is positive at this point.
    pub fn constraints_hold(&self, params: &[f64], vars: &[f64]) -> bool {
        if self.constraints.is_empty() {
            return true;
        }
        let mut all = [f64::NAN; 2 * MAX_SYMBOLS];
        let n = (params.len() + vars.len()).min(all.len());
        for (a, v) in all.iter_mut().zip(params.iter().chain(vars)) {
            *a = *v;
        }
        let mut scratch = Vec::new();
        self.constraints.iter().all(|c| c.eval_with(&all[..n], &mut scratch) > 0.0)
    }

    /// `text` with `{param}` placeholders replaced by the parameter values.
    pub fn fill(&self, text: &str, params: &[f64]) -> String {
        let mut text = text.to_string();
        for (p, v) in self.spec.params.iter().zip(params) {
            text = text.replace(&format!("{{{}}}", p.name), &format_number(*v));
        }
        text
    }

    /// The prompt with the parameter values filled in.
    pub fn prompt_text(&self, params: &[f64]) -> String {
        self.fill(&self.spec.prompt, params)
    }

    pub fn hint_text(&self, i: usize, params: &[f64]) -> Option<String> {
        self.spec.hints.get(i).map(|h| self.fill(h, params))
    }

    pub fn solution_text(&self, params: &[f64]) -> String {
        self.fill(&self.spec.solution, params)
    }

    /// How to type the answer.
    pub fn format_text(&self) -> String {
        self.spec.format.clone().unwrap_or_else(|| self.spec.answer.default_format())
    }

    /// One line per variable: `g (9.81 ± …)`: names with their Unicode spelling and meaning.
    pub fn variable_lines(&self) -> Vec<String> {
        self.spec
            .variables
            .iter()
            .map(|v| {
                let mut spell = vec![v.name.clone()];
                spell.extend(v.aliases.iter().cloned());
                let meaning = v.meaning.as_deref().map(|m| format!(": {m}")).unwrap_or_default();
                format!("{}{meaning}", spell.join(" or "))
            })
            .collect()
    }

    /// The plot that explains this exercise, built with the given parameter values.
    pub fn build_plot(&self, params: &[f64]) -> Option<Result<crate::plot::Plot, String>> {
        let link = self.spec.plot.as_ref()?;
        let spec = crate::plots::find(&link.name)?;
        let mut overrides: Vec<String> = link.params.iter().map(|(k, v)| format!("{k}={v}")).collect();
        for name in &link.from_params {
            if let Some(i) = self.spec.params.iter().position(|p| &p.name == name) {
                overrides.push(format!("{name}={}", params[i]));
            }
        }
        Some(spec.build_with(&overrides))
    }

    pub fn free_indices(&self) -> Vec<char> {
        match &self.spec.answer {
            AnswerSpec::Index { free } => free.iter().filter_map(|s| s.chars().next()).collect(),
            _ => Vec::new(),
        }
    }
}
