//! Dimensional analysis of an answer's formulas, before their values are compared: what
//! the formulas' dimensions are, given the exercise's declared ones, and what to tell a
//! student whose answer adds unlike terms, takes the sine of a frequency, or has the
//! dimension of something other than what is asked.
//!
//! The verdict stays the value's: a dimension message is words put in front of it.

use super::Message;
use crate::expr::Expr;
use crate::expr::dimension::{Dim, Problem, check, explain};

/// The declared dimensions an exercise's answers are checked against.
#[derive(Debug, Clone, PartialEq)]
pub struct Dimensions {
    /// Per variable slot of the answer's scope (None: not declared, a wildcard).
    pub vars: Vec<Option<Dim>>,
    /// Per answer component; one entry stands for every component.
    pub answer: Vec<Dim>,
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
        check(e, &self.vars, self.expected(c))
    }

    /// The words for the first component with a dimension problem ("component 2: …" when
    /// there are several), or None when every component is consistent.
    pub fn note(&self, formulas: &[Expr]) -> Option<Message> {
        self.note_naming(formulas, &|c| format!("component {}", c + 1))
    }

    /// [`Dimensions::note`], naming component `c` as `name(c)` says ("entry (1, 2)", "the
    /// equation for theta").
    pub fn note_naming(&self, formulas: &[Expr], name: &dyn Fn(usize) -> String) -> Option<Message> {
        let (c, e, p) = formulas.iter().enumerate().find_map(|(c, e)| self.problem(e, c).map(|p| (c, e, p)))?;
        let text = explain(e, &self.vars, &p);
        let text = if formulas.len() > 1 { format!("{}: {text}", name(c)) } else { text };
        let stop = if text.ends_with('?') { "" } else { "." };
        Some(Message::words(format!("{}{stop} ", super::message::capitalize(&text))))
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
