//! The formula language students answer in: a lexer, a Pratt parser and a tree evaluator
//! generic over the scalar (plain `f64` for grading, dual numbers for derivatives).
//!
//! Grammar, loosest binding first: `+ −`; `* /` and implicit multiplication (`2g`, `2 g`,
//! `(a)(b)`); prefix `−`; `^` / `**` (right-associative, so `−x^2 = −(x^2)` and
//! `2^−1 = 0.5`); then factors: numbers, names, `f(x)`, `√x`, `( … )`. Limits keep untrusted
//! input bounded: [`MAX_INPUT_BYTES`], [`MAX_DEPTH`], [`MAX_NODES`].

mod eval;
mod lexer;
pub mod names;
mod parser;

pub use lexer::Span;
pub use names::{Constant, Func};
pub use parser::{parse_formula, parse_index, parse_list};

/// The names a formula mentions (folded to ASCII, in order of first use), without the
/// functions it calls and the constants it uses: what the lab reads coordinates and
/// parameters from.
pub fn identifiers(src: &str) -> Result<Vec<String>, ParseError> {
    let toks = lexer::lex(src)?;
    let mut out: Vec<String> = Vec::new();
    for (i, t) in toks.iter().enumerate() {
        let lexer::Tok::Ident(name) = &t.tok else { continue };
        let folded = names::fold(name);
        let called = matches!(toks.get(i + 1).map(|n| &n.tok), Some(lexer::Tok::Open('(')));
        if (called && Func::lookup(&folded).is_some()) || Constant::lookup(&folded).is_some() {
            continue;
        }
        if !out.contains(&folded) {
            out.push(folded);
        }
    }
    Ok(out)
}

use std::collections::HashMap;
use unicode_width::UnicodeWidthStr;

pub const MAX_INPUT_BYTES: usize = 4096;
pub const MAX_DEPTH: usize = 64;
pub const MAX_NODES: usize = 2000;

/// Why an answer could not be read, with the span it concerns.
#[derive(Debug, Clone, PartialEq)]
pub struct ParseError {
    pub message: String,
    pub span: Span,
    /// A corrected spelling to offer, e.g. `g*l` for `gl`.
    pub suggestion: Option<String>,
}

impl ParseError {
    pub fn new(message: impl Into<String>, span: Span) -> Self {
        Self { message: message.into(), span, suggestion: None }
    }

    pub fn with_suggestion(mut self, s: impl Into<String>) -> Self {
        self.suggestion = Some(s.into());
        self
    }

    /// The display column (1-based) where the problem starts.
    pub fn column(&self, src: &str) -> usize {
        let prefix: String = shown(src).take(self.span.start).collect();
        prefix.width() + 1
    }

    /// Display width of the offending span (at least 1).
    pub fn width(&self, src: &str) -> usize {
        let inside: String =
            shown(src).skip(self.span.start).take(self.span.end.saturating_sub(self.span.start)).collect();
        inside.width().max(1)
    }

    /// The input line with a caret line under the offending span, then the message.
    /// Invisible and control characters are shown as `�`, so the line is safe to print and
    /// the caret stays under the character it points at.
    pub fn render(&self, src: &str) -> String {
        let line: String = shown(src).collect();
        let mut out =
            format!("{line}\n{}{} {}", " ".repeat(self.column(src) - 1), "^".repeat(self.width(src)), self.message);
        if let Some(s) = &self.suggestion {
            out.push_str(&format!("\ndid you mean: {s}"));
        }
        out
    }
}

/// The characters of an answer as an error display shows them: one per input character,
/// spaces for line breaks and tabs, `�` for other control and bidi characters.
fn shown(src: &str) -> impl Iterator<Item = char> + '_ {
    src.chars().map(|c| match c {
        '\n' | '\t' | '\r' => ' ',
        c if crate::text::is_unsafe(c) => '\u{FFFD}',
        c => c,
    })
}

impl std::fmt::Display for ParseError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "column {}: {}", self.span.start + 1, self.message)?;
        if let Some(s) = &self.suggestion {
            write!(f, " (did you mean {s}?)")?;
        }
        Ok(())
    }
}

impl std::error::Error for ParseError {}

/// An index in an index expression: a letter such as `j`, or a fixed value 1..=3.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Index {
    Name(char),
    Fixed(u8),
}

impl std::fmt::Display for Index {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Index::Name(c) => write!(f, "{c}"),
            Index::Fixed(n) => write!(f, "{n}"),
        }
    }
}

pub type NodeId = usize;

/// One node of a parsed formula. Children always precede their parent in [`Expr::nodes`],
/// so evaluation is a single forward pass.
#[derive(Debug, Clone, PartialEq)]
pub enum Node {
    Num(f64),
    Const(Constant),
    /// A variable, by its slot in the [`Scope`].
    Var(usize),
    Neg(NodeId),
    Add(NodeId, NodeId),
    Sub(NodeId, NodeId),
    Mul(NodeId, NodeId),
    Div(NodeId, NodeId),
    Pow(NodeId, NodeId),
    Call(Func, NodeId),
    Delta(Index, Index),
    Eps(Index, Index, Index),
}

/// A parsed formula.
#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    pub nodes: Vec<Node>,
    /// Names of the variable slots, as the scope spells them (for display).
    pub var_names: std::sync::Arc<[String]>,
    /// For each node: does its value depend on no variable? (Chooses how to raise powers.)
    constant: Vec<bool>,
}

impl Expr {
    pub fn new(nodes: Vec<Node>, var_names: impl Into<std::sync::Arc<[String]>>) -> Self {
        let var_names = var_names.into();
        let mut constant: Vec<bool> = Vec::with_capacity(nodes.len());
        for node in &nodes {
            let k = match *node {
                Node::Num(_) | Node::Const(_) | Node::Delta(..) | Node::Eps(..) => true,
                Node::Var(_) => false,
                Node::Neg(a) | Node::Call(_, a) => constant[a],
                Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) | Node::Pow(a, b) => {
                    constant[a] && constant[b]
                }
            };
            constant.push(k);
        }
        Self { nodes, var_names, constant }
    }

    pub fn root(&self) -> NodeId {
        self.nodes.len() - 1
    }

    /// The variable slots this formula actually uses.
    pub fn used_vars(&self) -> Vec<usize> {
        let mut v: Vec<usize> =
            self.nodes.iter().filter_map(|n| if let Node::Var(i) = n { Some(*i) } else { None }).collect();
        v.sort_unstable();
        v.dedup();
        v
    }

    pub fn has_index_symbols(&self) -> bool {
        self.nodes.iter().any(|n| matches!(n, Node::Delta(..) | Node::Eps(..)))
    }
}

/// The variables a formula may use: canonical ASCII names and their accepted spellings.
#[derive(Debug, Clone, Default)]
pub struct Scope {
    names: Vec<String>,
    lookup: HashMap<String, usize>,
}

impl Scope {
    /// A scope from (canonical name, extra aliases). Unicode spellings that fold to a
    /// canonical name (`ω` for `omega`, `θ̇` for `dtheta`) are accepted automatically.
    pub fn new<'a>(vars: impl IntoIterator<Item = (&'a str, &'a [String])>) -> Self {
        let mut s = Scope::default();
        for (name, aliases) in vars {
            let slot = s.names.len();
            s.names.push(name.to_string());
            s.lookup.insert(names::fold(name), slot);
            for a in aliases {
                s.lookup.insert(names::fold(a), slot);
            }
        }
        s
    }

    pub fn names(&self) -> &[String] {
        &self.names
    }

    pub fn len(&self) -> usize {
        self.names.len()
    }

    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// The slot of a name as typed, after folding.
    pub fn resolve(&self, typed: &str) -> Option<usize> {
        self.lookup.get(&names::fold(typed)).copied()
    }

    /// Every spelling the scope knows (folded), for suggestions.
    pub fn spellings(&self) -> Vec<&str> {
        self.lookup.keys().map(String::as_str).collect()
    }

    /// Canonical name of a folded spelling.
    pub fn canonical(&self, folded: &str) -> Option<&str> {
        self.lookup.get(folded).map(|&i| self.names[i].as_str())
    }
}

#[cfg(test)]
mod tests;
