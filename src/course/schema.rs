//! The JSON form of the course: one file per chapter under `exercises/`.
//!
//! Unknown fields are rejected so that a typo in a key is reported, not silently ignored.
//! Nothing here is a grade: reference answers come from the model the exercise names.

use serde::{Deserialize, Serialize};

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

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ExerciseSpec {
    /// `<section>-<slug>`, e.g. `8.4-double-pendulum-modes`.
    pub id: String,
    pub title: String,
    /// The question. `{name}` is replaced by the value of parameter `name`.
    pub prompt: String,
    pub answer: AnswerSpec,
    /// The reference model that computes the answer (see `lagrange validate --models`).
    pub model: String,
    /// Fixed numbers the prompt states; defaults now, per-student variants later.
    #[serde(default)]
    pub params: Vec<ParamSpec>,
    /// Symbols a formula answer is written in; sampled over their ranges when checking.
    #[serde(default)]
    pub variables: Vec<VariableSpec>,
    /// Formulas in params and variables that must be positive at every sample point
    /// (e.g. `I2 - I1` to keep moments ordered).
    #[serde(default)]
    pub require_positive: Vec<String>,
    #[serde(default)]
    pub tolerance: Option<Tolerance>,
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
}

#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerance {
    /// Relative tolerance.
    pub rel: f64,
    /// Absolute tolerance, for values near zero.
    pub abs: f64,
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ChoiceOption {
    pub key: String,
    pub label: String,
    /// Other accepted spellings, e.g. `I2` for the option `2`.
    #[serde(default)]
    pub aliases: Vec<String>,
}

/// What shape of answer is expected and how it is compared.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum AnswerSpec {
    /// One number (a constant expression; `inf` allowed). Written with braces so that
    /// serde rejects unknown keys here too (it ignores them for unit variants).
    Number {},
    /// One formula in the variables.
    Formula {},
    /// Ordered formulas, compared component by component.
    List { length: usize },
    /// Ordered numbers, compared component by component.
    Vector { length: usize },
    /// Numbers compared up to a non-zero scale factor (sign included): a direction or mode shape.
    Direction { length: usize },
    /// Formulas in any order.
    Set { length: usize },
    /// An index expression whose free indices are these.
    Index { free: Vec<String> },
    /// One of the options, by key or label.
    Choice { options: Vec<ChoiceOption> },
}

impl AnswerSpec {
    pub fn kind_name(&self) -> &'static str {
        match self {
            AnswerSpec::Number {} => "number",
            AnswerSpec::Formula {} => "formula",
            AnswerSpec::List { .. } => "list",
            AnswerSpec::Vector { .. } => "vector",
            AnswerSpec::Direction { .. } => "direction",
            AnswerSpec::Set { .. } => "set",
            AnswerSpec::Index { .. } => "index",
            AnswerSpec::Choice { .. } => "choice",
        }
    }

    /// How many numbers the reference model must return.
    pub fn reference_len(&self) -> Option<usize> {
        match self {
            AnswerSpec::Number {} | AnswerSpec::Formula {} | AnswerSpec::Index { .. } => Some(1),
            AnswerSpec::List { length }
            | AnswerSpec::Vector { length }
            | AnswerSpec::Direction { length }
            | AnswerSpec::Set { length } => Some(*length),
            AnswerSpec::Choice { .. } => None,
        }
    }

    /// Default tolerance per kind: the references are exact to ~1e-12, so a relative 1e-6
    /// accepts exact answers with margin and rejects typed decimals like 1.414 for √2
    /// (the feedback then says the answer is close). Index values are small integers.
    pub fn default_tolerance(&self) -> Tolerance {
        match self {
            AnswerSpec::Index { .. } => Tolerance { rel: 0.0, abs: 1e-9 },
            _ => Tolerance { rel: 1e-6, abs: 1e-9 },
        }
    }

    /// How to type this kind of answer, when the exercise does not say.
    pub fn default_format(&self) -> String {
        match self {
            AnswerSpec::Number {} => "a number or constant expression, e.g. 6, 2*pi, sqrt(2)/2, inf".into(),
            AnswerSpec::Formula {} => "a formula in the variables, e.g. sqrt(g/l) or 2 m l^2".into(),
            AnswerSpec::List { length } => format!("{length} formulas separated by commas, in order"),
            AnswerSpec::Vector { length } => format!("{length} numbers separated by commas, in order"),
            AnswerSpec::Direction { length } => {
                format!("{length} numbers separated by commas; any non-zero multiple is accepted")
            }
            AnswerSpec::Set { length } => format!("{length} formulas separated by commas, in any order"),
            AnswerSpec::Index { free } => format!(
                "an expression in delta(a,b) and eps(a,b,c) with free indices {}; repeated indices are summed",
                free.join(",")
            ),
            AnswerSpec::Choice { options } => {
                format!("one of: {}", options.iter().map(|o| o.key.as_str()).collect::<Vec<_>>().join(", "))
            }
        }
    }
}
