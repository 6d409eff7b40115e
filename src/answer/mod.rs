//! Answer kinds: how an answer of each kind is read, compared with the core's reference at
//! the sample points, and explained. One module per kind ([`kinds`]) behind one interface
//! ([`Kind`]); [`AnswerSpec`] is the kind as exercise files write it, and
//! [`AnswerSpec::kind`] the one place that dispatches on it.
//!
//! This layer knows nothing of exercise files: the course hands it a [`Judging`] context
//! (the points, the references there, the tolerance, and a way to compute the reference at
//! other points) and gets a [`Judged`] back. Adding a kind means a module in `kinds/`, its
//! variant in [`AnswerSpec`] and its line in [`AnswerSpec::kind`].

pub mod dimensions;
pub mod feedback;
pub mod index;
pub mod kinds;
pub mod message;
mod values;

pub use message::{Disclosure, Message, Reveal};

use crate::expr::{ParseError, Scope};
use crate::models::{System, Value};
use crate::numbers::{Num, Tolerance};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    Correct,
    Incorrect,
    /// The answer could not be read or has the wrong form; it counts as no attempt.
    Invalid,
}

/// Named values, written as a JSON object in their given order. The names are shared by
/// all points of a verdict, so reporting 81 index assignments costs no string copies.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Named {
    pub names: Arc<[String]>,
    pub values: Vec<f64>,
}

impl Named {
    pub fn get(&self, name: &str) -> Option<f64> {
        self.names.iter().position(|n| n == name).and_then(|i| self.values.get(i).copied())
    }
}

impl Serialize for Named {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.values.len()))?;
        for (k, v) in self.names.iter().zip(&self.values) {
            m.serialize_entry(k, &Num(*v))?;
        }
        m.end()
    }
}

/// One comparison point: where, what the core computed, what the answer gave.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SamplePoint {
    /// Variable values (or free-index values) at this point, in declaration order.
    pub at: Named,
    /// The reference's values: left out below [`Disclosure::Values`].
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub expected: Vec<Num>,
    pub got: Vec<Num>,
}

/// Where an unreadable answer went wrong.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InputError {
    pub message: String,
    /// 1-based display column.
    pub column: usize,
    /// Display width of the offending text (at least 1).
    pub width: usize,
    pub suggestion: Option<String>,
    /// The answer with a caret line under the problem.
    pub display: String,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    pub id: String,
    pub verdict: Outcome,
    /// What to tell the student: [`Verdict::message`] rendered at [`Verdict::disclosure`].
    pub feedback: String,
    /// How much `feedback` discloses.
    pub disclosure: Disclosure,
    /// The feedback in pieces, to render again at another disclosure (the TUI, when the
    /// worked solution is unlocked).
    #[serde(skip)]
    pub message: Message,
    /// The answer as the tool read it, in canonical form.
    pub parsed: Option<String>,
    pub error: Option<InputError>,
    /// Fraction of the answer that is right (partial credit for lists and sets).
    pub score: f64,
    pub tolerance: Tolerance,
    /// Parameter values the reference was computed with.
    pub params: Named,
    /// What is wrong with the answer's dimension, when the exercise declares dimensions
    /// (the same words lead `message`); `validate` holds accepted examples to it.
    #[serde(skip)]
    pub dimension_problem: Option<String>,
    pub samples: Vec<SamplePoint>,
}

impl Verdict {
    /// The feedback at another disclosure: the message rendered again, or the outcome in
    /// words where nothing of it may be shown.
    pub fn feedback_at(&self, d: Disclosure) -> String {
        let text = self.message.render(d);
        if !text.is_empty() {
            return text;
        }
        match self.verdict {
            Outcome::Correct => "Correct.",
            Outcome::Incorrect => "Not correct.",
            Outcome::Invalid => "The answer could not be read.",
        }
        .to_string()
    }

    /// Renders the feedback at `d` (and records that it did).
    pub fn disclose(&mut self, d: Disclosure) {
        self.feedback = self.feedback_at(d);
        self.disclosure = d;
    }
}

/// How the points an answer is compared at are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plan {
    /// Variable values drawn inside their ranges (one point when there are none).
    Sample,
    /// Every assignment of this many free indices, each 1 to 3.
    Assignments(usize),
}

/// What a kind gets to judge an answer: the points, the core's reference at each, and ways
/// to ask for more.
pub struct Judging<'a> {
    /// The variables the answer may use.
    pub scope: &'a Scope,
    /// The names of a point's coordinates (variables, or free indices), for messages.
    pub names: &'a Arc<[String]>,
    pub points: &'a [Vec<f64>],
    pub references: &'a [Value],
    pub tolerance: Tolerance,
    /// The reference at another point (None where it is undefined).
    pub reference_at: &'a dyn Fn(&[f64]) -> Option<Value>,
    /// Whether a point satisfies the exercise's constraints.
    pub admissible: &'a dyn Fn(&[f64]) -> bool,
    /// The system behind the reference, for kinds that read its coordinates.
    pub system: Option<&'a Arc<System>>,
}

impl Judging<'_> {
    /// The scale of the reference: its largest magnitude over every component and sample
    /// point. Values shown beside it that are zero up to rounding are shown as 0.
    pub fn scale(&self) -> f64 {
        crate::numbers::scale_of(self.references.iter().flat_map(|r| r.numbers().iter().copied()))
    }

    /// A value (the reference's or the answer's) as feedback shows it: four significant
    /// digits, rounding noise against [`Judging::scale`] as 0.
    pub fn shown(&self, x: f64) -> String {
        crate::numbers::short_at(x, self.scale())
    }
}

/// A kind's judgement of one answer; the course adds the exercise's id and parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Judged {
    pub outcome: Outcome,
    pub feedback: Message,
    pub parsed: Option<String>,
    pub error: Option<InputError>,
    pub score: f64,
    /// The answer's values at each point (empty when it was not evaluated).
    pub got: Vec<Vec<f64>>,
    /// The formulas read, one per reference component, for the dimension check the
    /// course runs on every judged answer (empty when the kind reads no formula).
    pub formulas: Vec<crate::expr::Expr>,
}

impl Judged {
    /// An answer that cannot be judged (its form is wrong): the message is format words,
    /// shown at every disclosure.
    pub fn invalid(message: impl Into<String>) -> Self {
        Judged {
            outcome: Outcome::Invalid,
            feedback: Message::format(message),
            parsed: None,
            error: None,
            score: 0.0,
            got: Vec::new(),
            formulas: Vec::new(),
        }
    }

    /// An answer that could not be parsed, with the caret display.
    pub fn parse_failed(src: &str, e: &ParseError) -> Self {
        let mut msg = format!("could not read the answer: {} (column {})", e.message, e.column(src));
        if let Some(s) = &e.suggestion {
            msg.push_str(&format!("; did you mean {s}?"));
        }
        Judged {
            error: Some(InputError {
                message: e.message.clone(),
                column: e.column(src),
                width: e.width(src),
                suggestion: e.suggestion.clone(),
                display: e.render(src),
            }),
            ..Judged::invalid(msg)
        }
    }

    /// A judged answer: correct when the score is 1.
    pub fn scored(score: f64, feedback: Message) -> Self {
        Judged {
            outcome: if score >= 1.0 { Outcome::Correct } else { Outcome::Incorrect },
            feedback,
            score,
            ..Judged::invalid("")
        }
    }

    pub fn with_parsed(mut self, parsed: impl Into<String>) -> Self {
        self.parsed = Some(parsed.into());
        self
    }

    pub fn with_got(mut self, got: Vec<Vec<f64>>) -> Self {
        self.got = got;
        self
    }

    /// The formulas the answer was read as, in component order.
    pub fn with_formulas(mut self, formulas: Vec<crate::expr::Expr>) -> Self {
        self.formulas = formulas;
        self
    }
}

/// What a kind may check of its own spec at load time.
pub struct SpecContext<'a> {
    /// The exercise's variable names.
    pub variables: &'a [String],
}

/// One kind of answer.
pub trait Kind {
    /// The kind's name, as files write it.
    fn name(&self) -> &'static str;
    /// How many numbers the reference must give per point (None: an option key).
    fn reference_len(&self) -> Option<usize>;
    /// The tolerance when the exercise sets none.
    fn default_tolerance(&self) -> Tolerance {
        Tolerance::new(1e-6, 1e-9)
    }
    /// How to type an answer of this kind.
    fn describe(&self) -> String;
    /// The example answers [`Kind::describe`] shows (`validate` checks that an exercise
    /// using this default does not accept one of them).
    fn format_examples(&self) -> &'static [&'static str] {
        &[]
    }
    /// How the comparison points are chosen.
    fn plan(&self) -> Plan {
        Plan::Sample
    }
    /// Problems with the kind's own fields, given the exercise.
    fn check_spec(&self, _cx: &SpecContext) -> Vec<String> {
        Vec::new()
    }
    /// Reads and judges one answer.
    fn judge(&self, input: &str, cx: &Judging) -> Judged;
    /// Whether the answer is a value (a number, a list, a set, a matrix, a choice …), so
    /// that the reference's value is the answer itself and study mode keeps it back.
    fn value_answer(&self) -> bool {
        false
    }
    /// Options to list with the prompt (choices).
    fn options(&self) -> &[kinds::choice::ChoiceOption] {
        &[]
    }
}

/// What shape of answer is expected and how it is compared (the `answer` field).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum AnswerSpec {
    /// One number (a constant expression; `inf` allowed).
    Number(kinds::number::Spec),
    /// One formula in the variables.
    Formula(kinds::formula::Spec),
    /// Ordered formulas, compared component by component.
    List(kinds::list::Spec),
    /// Ordered numbers, compared component by component.
    Vector(kinds::vector::Spec),
    /// Numbers compared up to a non-zero factor (sign included): a direction or mode shape.
    Direction(kinds::direction::Spec),
    /// Formulas in any order.
    Set(kinds::set::Spec),
    /// An index expression whose free indices are these.
    Index(kinds::index::Spec),
    /// One of the options, by key, label or alias.
    Choice(kinds::choice::Spec),
    /// A matrix `[[a, b], [c, d]]`, entry by entry.
    Matrix(kinds::matrix::Spec),
    /// A Lagrangian, accepted when its Euler-Lagrange equations are the reference's.
    Lagrangian(kinds::lagrangian::Spec),
    /// Equations of motion `ddq = …`, one per coordinate.
    Equations(kinds::equations::Spec),
    /// A Hamiltonian, accepted when Hamilton's equations are the reference's.
    Hamiltonian(kinds::hamiltonian::Spec),
    /// Hamilton's principal function, accepted when its derivatives are the true motion's
    /// momenta and energy.
    HamiltonJacobi(kinds::hamilton_jacobi::Spec),
}

/// A declared answer dimension: one for every component, or one per component (a list of
/// a position and a momentum).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(untagged)]
pub enum DimSpec {
    One(String),
    Each(Vec<String>),
}

impl AnswerSpec {
    /// The dimension the exercise declares for its answer, where the kind takes one.
    pub fn declared_dimension(&self) -> Option<&DimSpec> {
        match self {
            AnswerSpec::Formula(k) => k.dimension.as_ref(),
            AnswerSpec::List(k) => k.dimension.as_ref(),
            AnswerSpec::Set(k) => k.dimension.as_ref(),
            AnswerSpec::Matrix(k) => k.dimension.as_ref(),
            _ => None,
        }
    }

    /// The kind's behaviour: the one dispatch on the kind.
    pub fn kind(&self) -> &dyn Kind {
        match self {
            AnswerSpec::Number(k) => k,
            AnswerSpec::Formula(k) => k,
            AnswerSpec::List(k) => k,
            AnswerSpec::Vector(k) => k,
            AnswerSpec::Direction(k) => k,
            AnswerSpec::Set(k) => k,
            AnswerSpec::Index(k) => k,
            AnswerSpec::Choice(k) => k,
            AnswerSpec::Matrix(k) => k,
            AnswerSpec::Lagrangian(k) => k,
            AnswerSpec::Equations(k) => k,
            AnswerSpec::Hamiltonian(k) => k,
            AnswerSpec::HamiltonJacobi(k) => k,
        }
    }
}
