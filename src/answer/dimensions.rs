//! Dimensional analysis of an answer's formulas, before their values are compared: what
//! the formulas' dimensions are, given the exercise's declared ones, and what to tell a
//! student whose answer adds unlike terms, takes the sine of a frequency, or has the
//! dimension of something other than what is asked.
//!
//! The verdict stays the value's: a dimension message is words put in front of it.

use super::Message;
use crate::expr::dimension::{Dim, DimError, analyse};
use crate::expr::{Expr, Node};

/// The declared dimensions an exercise's answers are checked against.
#[derive(Debug, Clone, PartialEq)]
pub struct Dimensions {
    /// Per variable slot of the answer's scope (None: not declared, a wildcard).
    pub vars: Vec<Option<Dim>>,
    /// Per answer component; one entry stands for every component.
    pub answer: Vec<Dim>,
}

/// What is wrong with one formula's dimension.
#[derive(Debug, Clone, PartialEq)]
pub enum Problem {
    /// The formula itself is inconsistent (a sum of unlike terms, …).
    Inconsistent(DimError),
    /// Consistent, but not the dimension asked.
    Mismatch { got: Dim, want: Dim },
}

impl Dimensions {
    /// The dimension asked of component `c`.
    pub fn expected(&self, c: usize) -> Option<Dim> {
        match self.answer.as_slice() {
            [one] => Some(*one),
            each => each.get(c).copied(),
        }
    }

    /// What is wrong with component `c`'s dimension, if anything. A formula whose dimension
    /// is left open by an undeclared symbol passes.
    pub fn problem(&self, e: &Expr, c: usize) -> Option<Problem> {
        if e.nodes.is_empty() {
            return None;
        }
        match analyse(e, &self.vars) {
            Err(err) => Some(Problem::Inconsistent(err)),
            Ok(Some(got)) => match self.expected(c) {
                Some(want) if want != got => Some(Problem::Mismatch { got, want }),
                _ => None,
            },
            Ok(None) => None,
        }
    }

    /// The words for the first component with a dimension problem ("component 2: …" when
    /// there are several), or None when every component is consistent.
    pub fn note(&self, formulas: &[Expr]) -> Option<Message> {
        let (c, e, p) = formulas.iter().enumerate().find_map(|(c, e)| self.problem(e, c).map(|p| (c, e, p)))?;
        let text = self.explain(e, &p);
        let text = if formulas.len() > 1 { format!("component {}: {text}", c + 1) } else { text };
        let stop = if text.ends_with('?') { "" } else { "." };
        Some(Message::words(format!("{}{stop} ", super::message::capitalize(&text))))
    }

    /// A problem in words, naming the subformulas it concerns.
    pub fn explain(&self, e: &Expr, p: &Problem) -> String {
        let text = |id: usize| e.subtree(id).to_string();
        match *p {
            Problem::Mismatch { got, want } => {
                let mut s = format!("your answer is {}, but {} is asked", got.describe(), want.describe());
                if got == want.inverse() && !got.is_none() {
                    if want == Dim::of([0, 0, 1, 0, 0]) {
                        s.push_str(": did you give a frequency ω where a time such as the period 2π/ω is meant?");
                    } else {
                        s.push_str(": is it upside down?");
                    }
                }
                s
            }
            Problem::Inconsistent(DimError::Sum { left, right, left_dim, right_dim }) => format!(
                "this adds {} ({}) to {} ({}); only like quantities can be added",
                left_dim.describe(),
                text(left),
                right_dim.describe(),
                text(right)
            ),
            Problem::Inconsistent(DimError::Argument { func, arg, dim }) => {
                let arg_text = text(arg);
                let mut s = format!(
                    "the argument of {} must be a pure number, but {arg_text} is {} here",
                    func.name(),
                    dim.describe()
                );
                // A symbol whose dimension cancels the argument's: ω and t, k and x.
                if let Some(name) = self.cancelling(e, dim) {
                    let grouped = if matches!(e.nodes[arg], Node::Add(..) | Node::Sub(..)) {
                        format!("({arg_text})")
                    } else {
                        arg_text
                    };
                    s.push_str(&format!(": did you mean {}({grouped} {name})?", func.name()));
                }
                s
            }
            Problem::Inconsistent(DimError::Exponent { exponent, dim }) => {
                format!("an exponent must be a pure number, but {} is {}", text(exponent), dim.describe())
            }
            Problem::Inconsistent(DimError::Power { base, dim }) => format!(
                "{} is {} and can be raised only to a fixed number, such as 2 or 1/2",
                text(base),
                dim.describe()
            ),
        }
    }

    /// A variable of the formula's scope whose dimension is the inverse of `dim`.
    fn cancelling(&self, e: &Expr, dim: Dim) -> Option<String> {
        let want = dim.inverse();
        self.vars.iter().position(|d| *d == Some(want)).and_then(|slot| e.var_names.get(slot).cloned())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::{Scope, parse_formula};

    fn pendulum() -> (Scope, Dimensions) {
        let empty: [String; 0] = [];
        let scope = Scope::new(["l", "g", "w", "t"].iter().map(|n| (*n, &empty[..])));
        let d = |s: &str| Some(Dim::parse(s).unwrap());
        let dims =
            Dimensions { vars: vec![d("L"), d("L T^-2"), d("T^-1"), d("T")], answer: vec![Dim::parse("T").unwrap()] };
        (scope, dims)
    }

    fn note(src: &str) -> Option<String> {
        let (scope, dims) = pendulum();
        let e = parse_formula(src, &scope).unwrap();
        dims.note(&[e]).map(|m| m.render(crate::answer::Disclosure::Diagnosis))
    }

    #[test]
    fn a_frequency_for_a_time_is_named() {
        let n = note("sqrt(g/l)").unwrap();
        assert!(n.starts_with("Your answer is 1/time (a frequency), but a time is asked"), "{n}");
        assert!(n.contains("period 2π/ω"), "{n}");
        assert_eq!(note("2 pi sqrt(l/g)"), None);
        assert_eq!(note("2 pi/w"), None);
    }

    #[test]
    fn unlike_terms_and_dimensional_arguments_are_named() {
        let n = note("l + 2 pi sqrt(l/g)").unwrap();
        assert!(n.contains("adds a length (l) to a time (2*pi*sqrt(l/g))"), "{n}");
        let n = note("t sin(w)").unwrap();
        assert!(n.contains("The argument of sin must be a pure number, but w is 1/time (a frequency) here"), "{n}");
        assert!(n.contains("did you mean sin(w t)?"), "{n}");
        let n = note("t exp(l)").unwrap();
        assert!(n.contains("The argument of exp must be a pure number, but l is a length"), "{n}");
        assert!(!n.contains("did you mean"), "{n}");
    }
}
