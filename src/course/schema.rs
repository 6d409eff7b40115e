//! The JSON form of the course: one file per chapter under `exercises/`.
//!
//! Unknown fields are rejected so that a typo in a key is reported, not silently ignored.
//! Nothing here is a grade: reference answers come from the model the exercise names.
//! Mechanical systems several exercises share live in `systems.json` ([`SystemsFile`]).

pub use crate::answer::AnswerSpec;
pub use crate::answer::kinds::choice::ChoiceOption;
pub use crate::models::{ModelSpec, SystemSpec};
pub use crate::numbers::Tolerance;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChapterFile<'a> {
    /// The chapter's number in the notes ("2", "13", "A").
    pub chapter: String,
    pub title: String,
    /// Each exercise as its text, parsed into an [`ExerciseSpec`] one by one, so that one
    /// malformed exercise does not take the chapter with it.
    #[serde(borrow)]
    pub exercises: Vec<&'a serde_json::value::RawValue>,
}

/// `systems.json`: the systems exercises name (and the lab's presets).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SystemsFile {
    pub systems: Vec<SystemSpec>,
}

/// Answers an exercise must accept, and wrong ones with what their feedback must say;
/// `lagrange validate` and one test run them for every exercise.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Examples {
    #[serde(default)]
    pub accept: Vec<String>,
    #[serde(default)]
    pub reject: Vec<Rejection>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rejection {
    pub answer: String,
    /// A fragment the feedback must contain.
    pub says: String,
    /// `invalid` when the answer must be refused as unreadable, `incorrect` (the default)
    /// when it must be judged wrong.
    #[serde(default)]
    pub verdict: Option<String>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExerciseSpec {
    /// `<section>-<slug>`, e.g. `8.4-double-pendulum-modes`.
    pub id: String,
    pub title: String,
    /// The question. `{name}` is replaced by the value of parameter `name`.
    pub prompt: String,
    pub answer: AnswerSpec,
    /// The reference model that computes the answer (see `lagrange validate --models`).
    pub model: ModelSpec,
    /// Formulas for the model's slots in the exercise's parameters and variables
    /// (`"l1": "l"`); a slot named like one of the exercise's symbols binds to it.
    #[serde(default)]
    pub bind: BTreeMap<String, String>,
    /// Fixed numbers the prompt states; defaults now, per-student variants later.
    #[serde(default)]
    pub params: Vec<ParamSpec>,
    /// Symbols a formula answer is written in; sampled over their ranges when checking.
    #[serde(default)]
    pub variables: Vec<VariableSpec>,
    /// Named shorthands in the variables that answers may use (`"gamma": "1/sqrt(1 -
    /// v^2/c^2)"`), under the name and its Unicode spellings (`γ`); inlined when an answer
    /// is read, so grading sees the expansion.
    #[serde(default)]
    pub definitions: BTreeMap<String, String>,
    /// Formulas in params and variables that must be positive at every sample point
    /// (e.g. `I2 - I1` to keep moments ordered).
    #[serde(default)]
    pub require_positive: Vec<String>,
    /// Built-in symbols the answer may not use (`["eps"]` when the question is to rewrite ε
    /// in deltas): an answer that uses one is wrong, whatever its value.
    #[serde(default)]
    pub forbid: Vec<String>,
    #[serde(default)]
    pub tolerance: Option<Tolerance>,
    /// For answers in decimals (a number in units): the significant figures expected. An
    /// answer agrees within one unit in the last of them; the prompt says how many, and an
    /// answer typed with fewer is told so. Replaces `tolerance`.
    #[serde(default)]
    pub significant_figures: Option<u8>,
    /// How many sample points a formula is compared at (default 12).
    #[serde(default)]
    pub samples: Option<usize>,
    /// How to type the answer; a default per answer kind is shown when absent.
    #[serde(default)]
    pub format: Option<String>,
    pub hints: Vec<String>,
    pub solution: String,
    /// Points for a fully correct answer (default 1).
    #[serde(default)]
    pub points: Option<f64>,
    /// Whether a partly right list or set earns the right fraction of the points.
    #[serde(default)]
    pub partial_credit: bool,
    /// The plot that explains the exercise, shown with `p` in the TUI.
    #[serde(default)]
    pub plot: Option<PlotLink>,
    #[serde(default)]
    pub examples: Examples,
    /// Units in which a combination of the symbols is 1 (`"m = l = 1"`), so that
    /// dimensions cannot be checked: the exercise is exempt from dimensional analysis.
    #[serde(default)]
    pub natural_units: Option<String>,
}

/// Which plot an exercise shows, with which parameters.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PlotLink {
    /// A name from `lagrange plot`.
    pub name: String,
    /// Plot parameters set to fixed values.
    #[serde(default)]
    pub params: std::collections::BTreeMap<String, f64>,
    /// Exercise parameters passed to the plot parameter of the same name (so a student's
    /// own numbers show up in the plot).
    #[serde(default)]
    pub from_params: Vec<String>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ParamSpec {
    pub name: String,
    pub default: f64,
    /// Allowed values `[low, high]` for variants.
    pub range: [f64; 2],
    /// How the prompt shows the name, e.g. `β`.
    #[serde(default)]
    pub label: Option<String>,
    /// Variants are rounded to a multiple of this (default: about 1/100 of the range, a
    /// round number), so a student sees short numbers and is graded on exactly those.
    #[serde(default)]
    pub step: Option<f64>,
    /// Variants pick from these values instead of the range.
    #[serde(default)]
    pub values: Option<Vec<f64>>,
    /// Its physical dimension, as for a variable.
    #[serde(default)]
    pub dimension: Option<String>,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Scale {
    #[default]
    Linear,
    /// Log-uniform sampling, for positive quantities spanning decades.
    Log,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct VariableSpec {
    /// ASCII name, e.g. `omega0` or `dtheta`. Unicode spellings that fold to it (`ω0`, `θ̇`)
    /// are accepted automatically.
    pub name: String,
    /// Sampling range `[low, high]`: physical values only (lengths and masses positive).
    pub range: [f64; 2],
    #[serde(default)]
    pub scale: Scale,
    /// Further accepted spellings.
    #[serde(default)]
    pub aliases: Vec<String>,
    /// What the symbol means, shown with the prompt.
    #[serde(default)]
    pub meaning: Option<String>,
    /// Its physical dimension over M, L, T (Q, Θ): `"L T^-2"` for g, `"1"` for an angle.
    #[serde(default)]
    pub dimension: Option<String>,
}
