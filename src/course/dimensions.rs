//! An exercise's declared dimensions, read and resolved at load time: each variable's and
//! parameter's, and the answer's (declared, or implied by the kind: a Lagrangian is an
//! energy, an action has the dimension of energy × time, `q̈` that of q per time²).

use super::schema::ExerciseSpec;
use crate::answer::dimensions::Dimensions;
use crate::answer::{AnswerSpec, DimSpec};
use crate::expr::Dim;

/// Reads a declared dimension, with the problem named for the exercise's author.
fn read(what: &str, text: &str, errs: &mut Vec<String>) -> Option<Dim> {
    match Dim::parse(text) {
        Ok(d) => Some(d),
        Err(e) => {
            errs.push(format!("{what}: dimension \"{text}\": {e}"));
            None
        }
    }
}

/// Every parameter's declared dimension, by position (None where none is declared).
pub fn param_dimensions(spec: &ExerciseSpec, errs: &mut Vec<String>) -> Vec<Option<Dim>> {
    spec.params
        .iter()
        .map(|p| p.dimension.as_deref().and_then(|t| read(&format!("parameter {}", p.name), t, errs)))
        .collect()
}

/// Every variable's declared dimension, by position.
pub fn variable_dimensions(spec: &ExerciseSpec, errs: &mut Vec<String>) -> Vec<Option<Dim>> {
    spec.variables
        .iter()
        .map(|v| v.dimension.as_deref().and_then(|t| read(&format!("variable {}", v.name), t, errs)))
        .collect()
}

/// What the answer's dimension must be, per component (one entry: all of them).
fn answer_dimensions(spec: &ExerciseSpec, vars: &[Option<Dim>], errs: &mut Vec<String>) -> Vec<Dim> {
    let var = |name: &str| spec.variables.iter().position(|v| v.name == name).and_then(|i| vars[i]);
    let per_time2 = Dim::of([0, 0, -2, 0, 0]);
    match (&spec.answer, spec.answer.declared_dimension()) {
        (_, Some(DimSpec::One(t))) => read("answer", t, errs).into_iter().collect(),
        (AnswerSpec::Set(_), Some(DimSpec::Each(_))) => {
            errs.push("answer: a set's members are unordered, so they share one dimension: give one".into());
            Vec::new()
        }
        (_, Some(DimSpec::Each(list))) => {
            let out: Vec<Dim> = list
                .iter()
                .enumerate()
                .filter_map(|(i, t)| read(&format!("answer component {}", i + 1), t, errs))
                .collect();
            match spec.answer.kind().reference_len() {
                Some(n) if n != list.len() => {
                    errs.push(format!("answer: {} dimensions given for {n} components", list.len()));
                    Vec::new()
                }
                _ => out,
            }
        }
        (AnswerSpec::Lagrangian(_) | AnswerSpec::Hamiltonian(_), None) => vec![Dim::of(Dim::ENERGY)],
        (AnswerSpec::HamiltonJacobi(_), None) => vec![Dim::of(Dim::ACTION)],
        (AnswerSpec::Equations(k), None) => {
            let each: Option<Vec<Dim>> = k.coordinates.iter().map(|c| var(c).and_then(|d| d.mul(per_time2))).collect();
            each.unwrap_or_default()
        }
        (_, None) => Vec::new(),
    }
}

/// The dimensions the checker holds the exercise's answers to; None when the exercise is
/// exempt (`natural_units`) or declares none.
pub fn resolve(spec: &ExerciseSpec, errs: &mut Vec<String>) -> Option<Dimensions> {
    let vars = variable_dimensions(spec, errs);
    param_dimensions(spec, errs);
    let declared = vars.iter().filter(|d| d.is_some()).count();
    if declared > 0 && declared < vars.len() {
        let missing: Vec<&str> =
            spec.variables.iter().zip(&vars).filter(|(_, d)| d.is_none()).map(|(v, _)| v.name.as_str()).collect();
        errs.push(format!(
            "some variables declare a dimension and {} do not: declare every one (\"1\" for a pure number)",
            missing.join(", ")
        ));
    }
    let answer = answer_dimensions(spec, &vars, errs);
    if spec.natural_units.is_some() || (declared == 0 && spec.answer.declared_dimension().is_none()) {
        return None;
    }
    Some(Dimensions { vars, answer })
}

/// Whether every symbol of the exercise and its answer has a declared dimension (what the
/// coverage figure of `validate` counts), or the exercise is exempt.
pub fn fully_declared(spec: &ExerciseSpec) -> bool {
    let mut ignore = Vec::new();
    let vars = variable_dimensions(spec, &mut ignore);
    vars.iter().all(Option::is_some)
        && spec.params.iter().all(|p| p.dimension.is_some())
        && !answer_dimensions(spec, &vars, &mut ignore).is_empty()
}

/// How many exercises with formula answers declare their dimensions (`validate` prints it).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Coverage {
    /// Exercises whose answer is read as formulas in variables.
    pub formula_exercises: usize,
    /// Of those, the ones declaring every symbol's dimension and the answer's.
    pub declared: usize,
    /// Of those, the ones exempt as written in natural units.
    pub natural_units: usize,
}

/// The dimension coverage of a set of exercises.
pub fn coverage<'a>(exercises: impl Iterator<Item = &'a super::Exercise>) -> Coverage {
    let mut c = Coverage::default();
    for ex in exercises {
        let formulas = matches!(
            ex.spec.answer,
            AnswerSpec::Formula(_)
                | AnswerSpec::List(_)
                | AnswerSpec::Set(_)
                | AnswerSpec::Matrix(_)
                | AnswerSpec::Equations(_)
                | AnswerSpec::Lagrangian(_)
                | AnswerSpec::Hamiltonian(_)
                | AnswerSpec::HamiltonJacobi(_)
        );
        if !formulas || ex.spec.variables.is_empty() {
            continue;
        }
        c.formula_exercises += 1;
        if ex.spec.natural_units.is_some() {
            c.natural_units += 1;
        } else if fully_declared(&ex.spec) {
            c.declared += 1;
        }
    }
    c
}
