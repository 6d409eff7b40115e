//! A validated exercise, bound to its reference model.

use super::sampling::Samples;
use super::schema::{AnswerSpec, ExerciseSpec, Tolerance};
use crate::answer::Kind;
use crate::expr::{Expr, Scope};
use crate::models::{Model, ModelError, Value};
use crate::numbers::format_number;
use std::sync::{Arc, Mutex};

/// Most parameters, and most variables, an exercise declares.
pub const MAX_SYMBOLS: usize = 16;

/// How one model slot gets its value: a formula in the exercise's symbols, or the slot's
/// default (time is 0 unless the exercise binds it).
#[derive(Debug, Clone)]
pub(super) enum Binding {
    Formula { expr: Expr, text: String },
    Default(f64),
}

/// Why the reference could not be computed at a point, in the exercise's own terms.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct ReferenceError(pub String);

#[derive(Debug, Clone)]
pub struct Exercise {
    pub spec: ExerciseSpec,
    /// Chapter number, as in the file.
    pub chapter: String,
    /// The file it came from, for messages.
    pub source: String,
    pub(super) model: Arc<dyn Model>,
    /// One per model slot, over the layout `[parameters, point]`.
    pub(super) bindings: Vec<Binding>,
    /// The variables a formula answer may use.
    pub scope: Scope,
    /// The names of a point's coordinates: the variables, or the free indices.
    pub(super) point_names: Arc<[String]>,
    /// The parameters' names (shared by every verdict's parameter list).
    pub(super) param_names: Arc<[String]>,
    /// `require_positive` formulas on the parameters alone, in the scope params ++ variables.
    pub(super) param_rules: Vec<Expr>,
    /// `require_positive` formulas that involve a variable: they hold at every sample point.
    pub(super) point_rules: Vec<Expr>,
    /// Built-in symbols the answer may not use (canonical names).
    pub(super) forbid: Vec<&'static str>,
    /// The dimensions answers are checked against (None: none declared, or exempt).
    pub dimensions: Option<Arc<crate::answer::dimensions::Dimensions>>,
    pub tolerance: Tolerance,
    pub samples: usize,
    /// The sample points and references for the last parameter values checked: the same
    /// exercise with the same parameters always gets the same points, so repeated checks
    /// (a student retrying, a class on one variant) skip the core.
    pub(super) cache: CacheSlot,
    /// References at the points feedback probes ([`Exercise::reference_probe`]).
    pub(super) probes: ProbeCache,
    /// Which layer of the course it came from: 0 the first (the bundled course, when an
    /// instructor's folder is added to it), 1 the added folder.
    pub layer: usize,
}

/// Recently used parameter values (as bits) with their samples, most recent first; a few
/// entries so that parallel graders working on different students share it.
pub(super) type CacheSlot = Arc<Mutex<Vec<(Vec<u64>, Arc<Samples>)>>>;

/// Entries kept per exercise.
pub(super) const CACHE_ENTRIES: usize = 8;

/// References at probe points, by the bits of the parameters and the point.
pub(super) type ProbeCache = Arc<Mutex<std::collections::HashMap<Vec<u64>, Option<Value>>>>;

/// Probe points remembered per exercise (then the cache starts afresh).
const PROBE_ENTRIES: usize = 4096;

impl Exercise {
    pub fn id(&self) -> &str {
        &self.spec.id
    }

    pub fn answer(&self) -> &AnswerSpec {
        &self.spec.answer
    }

    /// The answer kind's behaviour.
    pub fn kind(&self) -> &dyn Kind {
        self.spec.answer.kind()
    }

    pub fn model(&self) -> &dyn Model {
        self.model.as_ref()
    }

    pub fn param_names(&self) -> Arc<[String]> {
        self.param_names.clone()
    }

    pub fn variable_names(&self) -> Arc<[String]> {
        self.spec.variables.iter().map(|v| v.name.clone()).collect()
    }

    /// Whether the answer is a value (see [`Kind::value_answer`]), or has no variables, so
    /// that the reference's value is the answer: study mode keeps it back.
    pub fn value_answer(&self) -> bool {
        self.kind().value_answer() || self.point_names.is_empty()
    }

    /// The names of a sample point's coordinates (variables, or free indices).
    pub fn point_names(&self) -> Arc<[String]> {
        self.point_names.clone()
    }

    /// Forgets the cached sample points (benchmarks measure the cold path with it).
    pub fn clear_cache(&self) {
        if let Ok(mut c) = self.cache.lock() {
            c.clear();
        }
        if let Ok(mut c) = self.probes.lock() {
            c.clear();
        }
    }

    /// Parameter values as the exercise file gives them.
    pub fn default_params(&self) -> Vec<f64> {
        self.spec.params.iter().map(|p| p.default).collect()
    }

    /// The model's slot values at a point: each binding evaluated over `[params, point]`.
    pub fn slot_values(&self, params: &[f64], point: &[f64]) -> Vec<f64> {
        let mut all = Vec::with_capacity(params.len() + point.len());
        all.extend_from_slice(params);
        all.extend_from_slice(point);
        let mut scratch = Vec::new();
        self.bindings
            .iter()
            .map(|b| match b {
                Binding::Formula { expr, .. } => expr.eval_with(&all, &mut scratch),
                Binding::Default(v) => *v,
            })
            .collect()
    }

    /// The reference at a point feedback probes (a variable swapped between two samples, a
    /// state at rest), remembered: every wrong answer of a class on one variant probes the
    /// same points, so only the first pays for the model.
    pub fn reference_probe(&self, params: &[f64], point: &[f64]) -> Option<Value> {
        let key: Vec<u64> = params.iter().chain(point).map(|x| x.to_bits()).collect();
        if let Ok(c) = self.probes.lock()
            && let Some(v) = c.get(&key)
        {
            return v.clone();
        }
        let v = self.reference(params, point).ok();
        if let Ok(mut c) = self.probes.lock() {
            if c.len() >= PROBE_ENTRIES {
                c.clear();
            }
            c.insert(key, v.clone());
        }
        v
    }

    /// The reference at one point (variable values, or free-index values).
    pub fn reference(&self, params: &[f64], point: &[f64]) -> Result<Value, ReferenceError> {
        let slots = self.slot_values(params, point);
        crate::models::compute_checked(self.model.as_ref(), &slots).map_err(|e| self.explain(e))
    }

    /// A model error in the exercise's own terms: `l = -0.5 must be positive`, or for a
    /// slot bound to a formula, `l1 = 2 l = -1 must be positive`.
    fn explain(&self, e: ModelError) -> ReferenceError {
        let described = |slot: &str, value: f64, what: &str| {
            let i = self.model.slots().iter().position(|s| s.name == slot);
            let text = i.and_then(|i| match &self.bindings[i] {
                Binding::Formula { text, .. } => Some(text.clone()),
                Binding::Default(_) => None,
            });
            match text {
                Some(t) if t.trim() != slot => format!("{slot} = {t} = {} {what}", format_number(value)),
                _ => format!("{slot} = {} {what}", format_number(value)),
            }
        };
        ReferenceError(match e {
            ModelError::NotPositive { slot, value } => described(&slot, value, "must be positive"),
            ModelError::NotFinite { slot, value } => described(&slot, value, "is not a finite number"),
            other => other.to_string(),
        })
    }

    /// Whether the `require_positive` formulas that use only parameters hold for `params`
    /// (the rules a variant must satisfy before any variable is sampled).
    pub fn param_rules_hold(&self, params: &[f64]) -> bool {
        let np = self.spec.params.len();
        let mut scratch = Vec::new();
        let mut all = vec![f64::NAN; np + self.spec.variables.len()];
        all[..np].copy_from_slice(&params[..np.min(params.len())]);
        self.param_rules.iter().all(|c| c.eval_with(&all, &mut scratch) > 0.0)
    }

    /// Points for a fully correct answer.
    pub fn points(&self) -> f64 {
        self.spec.points.unwrap_or(1.0)
    }

    /// Whether every `require_positive` formula that involves a variable is positive at
    /// this point. (Rules on the parameters alone constrain variants, see
    /// [`Exercise::param_rules_hold`]; a check with parameters given by hand is judged on
    /// whatever the core can compute for them.)
    pub fn constraints_hold(&self, params: &[f64], vars: &[f64]) -> bool {
        if self.point_rules.is_empty() {
            return true;
        }
        let mut all = [f64::NAN; 2 * MAX_SYMBOLS];
        let n = (params.len() + vars.len()).min(all.len());
        for (a, v) in all.iter_mut().zip(params.iter().chain(vars)) {
            *a = *v;
        }
        // The sampler calls this thousands of times per variant: one buffer per thread.
        thread_local! {
            static SCRATCH: std::cell::RefCell<Vec<f64>> = const { std::cell::RefCell::new(Vec::new()) };
        }
        SCRATCH.with(|s| {
            let mut scratch = s.borrow_mut();
            self.point_rules.iter().all(|c| c.eval_with(&all[..n], &mut scratch) > 0.0)
        })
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
        let text = self.fill(&self.spec.prompt, params);
        match self.tolerance.digits {
            Some(d) if !text.contains("significant figure") => {
                format!("{text} Give the answer to {d} significant figures.")
            }
            _ => text,
        }
    }

    pub fn hint_text(&self, i: usize, params: &[f64]) -> Option<String> {
        self.spec.hints.get(i).map(|h| self.fill(h, params))
    }

    pub fn solution_text(&self, params: &[f64]) -> String {
        self.fill(&self.spec.solution, params)
    }

    /// How to type the answer, with the symbols it may not use and the significant figures
    /// it needs.
    pub fn format_text(&self) -> String {
        // Examples are marked with backticks in the file (for `validate`); shown without.
        let mut out = self.spec.format.as_deref().map_or_else(|| self.kind().describe(), |f| f.replace('`', ""));
        let defs: Vec<String> = self
            .scope
            .definitions()
            .iter()
            .map(|d| format!("{} for {}", crate::expr::names::unicode_spelling(&d.name), d.text))
            .collect();
        if !defs.is_empty() {
            out.push_str(&format!("; you may write {}", defs.join(", ")));
        }
        if !self.forbid.is_empty() {
            let shown: Vec<String> = self.forbid.iter().map(|f| shown_symbol(f)).collect();
            out.push_str(&format!("; not allowed: {}", shown.join(", ")));
        }
        out
    }

    /// How a half-typed answer reads, for the live line under the answer field: the parsed
    /// formula (or list) as the checker will see it, or why it does not parse yet. Parse
    /// only — nothing is compared, so nothing about the reference can show. None for kinds
    /// whose reading is not a formula, a list or equations (choices, matrices) and for an
    /// empty field.
    pub fn preview(&self, input: &str) -> Option<Result<String, String>> {
        use crate::expr::{parse_formula, parse_index, parse_list};
        if input.trim().is_empty() {
            return None;
        }
        let one =
            |r: Result<crate::expr::Expr, crate::expr::ParseError>| r.map(|e| e.to_string()).map_err(|e| e.message);
        Some(match self.kind().name() {
            "number" | "formula" | "lagrangian" | "hamiltonian" | "hamilton_jacobi" => {
                one(parse_formula(input, &self.scope))
            }
            "index" => one(parse_index(input)),
            "equations" => crate::answer::kinds::equations::read_as(input, &self.scope),
            "list" | "vector" | "set" | "direction" => parse_list(input, &self.scope)
                .map(|v| v.iter().map(ToString::to_string).collect::<Vec<_>>().join(", "))
                .map_err(|e| e.message),
            _ => return None,
        })
    }

    /// The examples the format line shows a student: the ones marked with backticks in the
    /// exercise's `format`, or without one the answer kind's default examples.
    pub fn format_examples(&self) -> Vec<String> {
        match &self.spec.format {
            Some(f) => marked_examples(f),
            None => self.kind().format_examples().iter().map(|s| (*s).to_string()).collect(),
        }
    }

    /// The built-in symbols the answer may not use.
    pub fn forbidden(&self) -> &[&'static str] {
        &self.forbid
    }

    /// One line per variable: names with their Unicode spelling and meaning.
    pub fn variable_lines(&self) -> Vec<String> {
        self.spec
            .variables
            .iter()
            .map(|v| {
                let mut spell = vec![v.name.clone()];
                spell.extend(v.aliases.iter().cloned());
                let meaning = v.meaning.as_deref().map(|m| format!(": {m}")).unwrap_or_default();
                let dim = v
                    .dimension
                    .as_deref()
                    .and_then(|d| crate::expr::Dim::parse(d).ok())
                    .map(|d| format!(" [{d}]"))
                    .unwrap_or_default();
                format!("{}{meaning}{dim}", spell.join(" or "))
            })
            .collect()
    }
}

/// The examples a format line marks with backticks (`` e.g. `pi sqrt(l/g)` ``), trimmed.
pub fn marked_examples(format: &str) -> Vec<String> {
    format.split('`').skip(1).step_by(2).map(str::trim).filter(|s| !s.is_empty()).map(str::to_string).collect()
}

/// A built-in symbol as students see it written: `ε (eps)`, `δ (delta)`, `π (pi)`, `sin`.
pub fn shown_symbol(name: &str) -> String {
    match name {
        "eps" => "ε (eps)".to_string(),
        "delta" => "δ (delta)".to_string(),
        "pi" => "π (pi)".to_string(),
        other => other.to_string(),
    }
}
