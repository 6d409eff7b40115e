//! A student's answer, from text to verdict: `expr` reads formulas, `index` evaluates index
//! expressions, `compare` judges an answer against the core, `feedback` explains mistakes.
pub mod compare;
pub mod expr;
pub mod feedback;
pub mod index;

pub use compare::{Outcome, Verdict, check};
