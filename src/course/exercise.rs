//! A validated exercise, bound to its reference model.

use super::references::{Model, Value};
use super::schema::{AnswerSpec, ExerciseSpec, Tolerance};
use crate::answer::expr::{Expr, Scope, format_number};
use crate::physics::CoreError;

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
}

impl Exercise {
    pub fn id(&self) -> &str {
        &self.spec.id
    }

    pub fn answer(&self) -> &AnswerSpec {
        &self.spec.answer
    }

    /// Parameter values as the exercise file gives them.
    pub fn default_params(&self) -> Vec<f64> {
        self.spec.params.iter().map(|p| p.default).collect()
    }

    /// The reference at one point: parameter values, variable values, free-index values.
    pub fn reference(&self, params: &[f64], vars: &[f64], indices: &[usize]) -> Result<Value, CoreError> {
        let args: Vec<f64> = self
            .inputs
            .iter()
            .map(|s| match *s {
                Slot::Param(i) => params.get(i).copied().unwrap_or(f64::NAN),
                Slot::Var(i) => vars.get(i).copied().unwrap_or(f64::NAN),
                Slot::Index(i) => indices.get(i).map(|&v| v as f64).unwrap_or(f64::NAN),
            })
            .collect();
        (self.model.compute)(&args)
    }

    /// Whether every `require_positive` formula is positive at this point.
    pub fn constraints_hold(&self, params: &[f64], vars: &[f64]) -> bool {
        if self.constraints.is_empty() {
            return true;
        }
        let all: Vec<f64> = params.iter().chain(vars).copied().collect();
        self.constraints.iter().all(|c| c.eval(&all) > 0.0)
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

    pub fn free_indices(&self) -> Vec<char> {
        match &self.spec.answer {
            AnswerSpec::Index { free } => free.iter().filter_map(|s| s.chars().next()).collect(),
            _ => Vec::new(),
        }
    }
}
