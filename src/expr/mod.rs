//! The formula language students answer in: a lexer, a Pratt parser and a tree evaluator
//! generic over the scalar (plain `f64` for grading, dual numbers for derivatives).
//!
//! Grammar, loosest binding first: `+ −`; `* /` and implicit multiplication (`2g`, `2 g`,
//! `(a)(b)`); prefix `−`; `^` / `**` (right-associative, so `−x^2 = −(x^2)` and
//! `2^−1 = 0.5`); then factors: numbers, names, `f(x)`, `√x`, `( … )`. Limits keep untrusted
//! input bounded: [`MAX_INPUT_BYTES`], [`MAX_DEPTH`], [`MAX_NODES`].

pub mod dimension;
mod eval;
mod lexer;
pub mod names;
mod parser;
mod quaternion;

pub use dimension::{Dim, DimError};
pub use eval::NonFinite;
pub use lexer::Span;
pub use names::{Constant, Func};
pub use parser::{parse_formula, parse_index, parse_list, parse_readings};
pub use quaternion::parse_quaternion;

/// The names a formula mentions (folded to ASCII, in order of first use), without the
/// functions it calls and the constants it uses: what the lab reads coordinates and
/// parameters from.
pub fn identifiers(src: &str) -> Result<Vec<String>, ParseError> {
    let toks = lexer::lex(src)?;
    let mut out: Vec<String> = Vec::new();
    for (i, t) in toks.iter().enumerate() {
        let lexer::Tok::Ident(name) = &t.tok else { continue };
        let folded = names::fold(name);
        // `sin(x)`, `sin x`, `sin^2 x`, `sin² x`.
        let called = matches!(
            toks.get(i + 1).map(|n| &n.tok),
            Some(lexer::Tok::Open('(') | lexer::Tok::Ident(_) | lexer::Tok::Caret | lexer::Tok::Sup(_))
        );
        if (called && Func::lookup(&folded).is_some()) || Constant::lookup(&folded).is_some() {
            continue;
        }
        if !out.contains(&folded) {
            out.push(folded);
        }
    }
    Ok(out)
}

/// The built-in symbols a formula mentions (see [`names::builtin`]: functions, constants,
/// δ and ε under one name each), in order of first use.
pub fn builtins_used(src: &str) -> Result<Vec<&'static str>, ParseError> {
    let mut out: Vec<&'static str> = Vec::new();
    for t in lexer::lex(src)? {
        if let lexer::Tok::Ident(name) = &t.tok
            && let Some(b) = names::builtin(name)
            && !out.contains(&b)
        {
            out.push(b);
        }
    }
    Ok(out)
}

/// The components of a comma-separated answer that are one plain number (with an
/// optional sign), as typed: what the significant-figure feedback counts digits in.
pub fn bare_numbers(src: &str) -> Vec<String> {
    let Ok(toks) = lexer::lex(src) else { return Vec::new() };
    let chars: Vec<char> = src.chars().collect();
    let mut out = Vec::new();
    let mut depth = 0usize;
    let mut component: Vec<&lexer::Token> = Vec::new();
    let mut flush = |component: &mut Vec<&lexer::Token>| {
        let number = match component.as_slice() {
            [n] | [lexer::Token { tok: lexer::Tok::Plus | lexer::Tok::Minus, .. }, n] => Some(n),
            _ => None,
        };
        if let Some(n) = number
            && matches!(n.tok, lexer::Tok::Num(_))
        {
            out.push(chars[n.span.start..n.span.end].iter().collect());
        }
        component.clear();
    };
    for t in &toks {
        match t.tok {
            lexer::Tok::Open(_) => depth += 1,
            lexer::Tok::Close(_) => depth = depth.saturating_sub(1),
            lexer::Tok::Comma if depth <= 1 => {
                flush(&mut component);
                continue;
            }
            _ => {}
        }
        if !matches!(t.tok, lexer::Tok::Open(_) | lexer::Tok::Close(_)) || depth > 1 {
            component.push(t);
        }
    }
    flush(&mut component);
    out
}

/// A decimal comma such as `1,5` (digits on both sides, no space), as the fix to show:
/// "write 1.5, not 1,5".
pub fn decimal_comma(src: &str) -> Option<String> {
    let chars: Vec<char> = src.chars().collect();
    let i = (1..chars.len().saturating_sub(1))
        .find(|&i| chars[i] == ',' && chars[i - 1].is_ascii_digit() && chars[i + 1].is_ascii_digit())?;
    let start = (0..i).rev().take_while(|&k| chars[k].is_ascii_digit()).last().unwrap_or(i);
    let end = (i + 1..chars.len()).take_while(|&k| chars[k].is_ascii_digit()).last().map_or(i + 1, |k| k + 1);
    let typed: String = chars[start..end].iter().collect();
    Some(format!("write {}, not {typed}", typed.replace(',', ".")))
}

/// Significant digits of a decimal as typed: `4.9` has 2, `0.0120` has 3, `16.03` has 4,
/// `1.5e3` has 2. Trailing zeros of an integer count (`1200` has 4).
pub fn significant_digits(literal: &str) -> usize {
    let mantissa = literal.split(['e', 'E']).next().unwrap_or("");
    let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    digits.trim_start_matches('0').len().max(1)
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

impl Node {
    /// The same node with its children's ids mapped by `m`: what copying a tree into
    /// another node list (a subtree, an inlined definition, a factor times a matrix) needs.
    pub fn with_children(&self, m: impl Fn(NodeId) -> NodeId) -> Node {
        match *self {
            Node::Neg(a) => Node::Neg(m(a)),
            Node::Call(f, a) => Node::Call(f, m(a)),
            Node::Add(a, b) => Node::Add(m(a), m(b)),
            Node::Sub(a, b) => Node::Sub(m(a), m(b)),
            Node::Mul(a, b) => Node::Mul(m(a), m(b)),
            Node::Div(a, b) => Node::Div(m(a), m(b)),
            Node::Pow(a, b) => Node::Pow(m(a), m(b)),
            ref leaf => leaf.clone(),
        }
    }
}

/// A parsed formula.
#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    pub nodes: Vec<Node>,
    /// Names of the variable slots, as the scope spells them (for display).
    pub var_names: std::sync::Arc<[String]>,
    /// For each node: does its value depend on no variable? (Chooses how to raise powers.)
    constant: Vec<bool>,
    /// Nodes that are an exercise's definition inlined (`gamma`), with the definition's
    /// name: the tree holds the expansion (evaluation and analysis see it), the printed
    /// form shows the name the student wrote.
    labels: Vec<(NodeId, std::sync::Arc<str>)>,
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
        Self { nodes, var_names, constant, labels: Vec::new() }
    }

    /// The name a node prints as, when it is an inlined definition.
    pub fn label(&self, id: NodeId) -> Option<&str> {
        self.labels.iter().find(|(n, _)| *n == id).map(|(_, l)| &**l)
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

    /// The terms of the top-level sum, each with its sign: `a − (b − c)` gives
    /// `[(+1, a), (−1, b), (+1, c)]`.
    pub fn top_level_terms(&self) -> Vec<(f64, NodeId)> {
        let mut out = Vec::new();
        let mut stack = vec![(1.0, self.root())];
        while let Some((sign, id)) = stack.pop() {
            match self.nodes[id] {
                // Pushed right first so that terms come out in typed order.
                Node::Add(a, b) => stack.extend([(sign, b), (sign, a)]),
                Node::Sub(a, b) => stack.extend([(-sign, b), (sign, a)]),
                Node::Neg(a) => stack.push((-sign, a)),
                _ => out.push((sign, id)),
            }
        }
        out
    }

    /// The sub-formula rooted at node `id`, as a formula of its own.
    pub fn subtree(&self, id: NodeId) -> Expr {
        let mut keep = vec![false; id + 1];
        keep[id] = true;
        for i in (0..=id).rev() {
            if !keep[i] {
                continue;
            }
            match self.nodes[i] {
                Node::Neg(a) | Node::Call(_, a) => keep[a] = true,
                Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) | Node::Pow(a, b) => {
                    keep[a] = true;
                    keep[b] = true;
                }
                _ => {}
            }
        }
        let mut new_id = vec![usize::MAX; id + 1];
        let mut nodes = Vec::new();
        for i in 0..=id {
            if !keep[i] {
                continue;
            }
            nodes.push(self.nodes[i].with_children(|x| new_id[x]));
            new_id[i] = nodes.len() - 1;
        }
        Expr::new(nodes, self.var_names.clone())
    }

    pub fn has_index_symbols(&self) -> bool {
        self.nodes.iter().any(|n| matches!(n, Node::Delta(..) | Node::Eps(..)))
    }
}

/// A named shorthand an exercise lets answers use (`gamma` for `1/sqrt(1 - v^2/c^2)`),
/// parsed in the exercise's variables.
#[derive(Debug, Clone, PartialEq)]
pub struct Definition {
    /// The name as the exercise file writes it (ASCII, e.g. `gamma`).
    pub name: String,
    /// The formula as the exercise file writes it.
    pub text: String,
    pub expr: Expr,
}

/// The variables a formula may use: canonical ASCII names and their accepted spellings.
#[derive(Debug, Clone, Default)]
pub struct Scope {
    names: Vec<String>,
    lookup: HashMap<String, usize>,
    /// Folded spellings of the exercise's fixed parameters (not variables here), so that
    /// typing one gets "write its value".
    fixed: std::collections::HashSet<String>,
    definitions: Vec<Definition>,
    /// Folded spelling → index into `definitions`.
    defined: HashMap<String, usize>,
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

    /// The same scope, knowing the exercise's fixed parameters by name and label.
    pub fn with_fixed<'a>(mut self, params: impl IntoIterator<Item = (&'a str, Option<&'a str>)>) -> Self {
        for (name, label) in params {
            for spelling in std::iter::once(name).chain(label) {
                let folded = names::fold(spelling);
                if !self.lookup.contains_key(&folded) {
                    self.fixed.insert(folded);
                }
            }
        }
        self
    }

    /// The same scope with the exercise's definitions, usable in answers under their
    /// name and its Unicode spellings (`γ` for `gamma`). Each must be parsed in this scope
    /// without definitions (the loader checks names do not collide).
    pub fn with_definitions(mut self, defs: Vec<Definition>) -> Self {
        for (i, d) in defs.iter().enumerate() {
            self.defined.insert(names::fold(&d.name), i);
        }
        self.definitions = defs;
        self
    }

    pub fn definitions(&self) -> &[Definition] {
        &self.definitions
    }

    /// The definition a name as typed refers to, after folding.
    pub fn definition(&self, typed: &str) -> Option<&Definition> {
        self.defined.get(&names::fold(typed)).map(|&i| &self.definitions[i])
    }

    /// Whether a name as typed is one an answer may use here: a variable or a definition.
    pub fn knows(&self, typed: &str) -> bool {
        self.resolve(typed).is_some() || self.definition(typed).is_some()
    }

    /// The same scope with further variables after its own (slots `len()..`).
    pub fn with_extra(&self, extra: &[&str]) -> Scope {
        let mut s = self.clone();
        for name in extra {
            s.lookup.insert(names::fold(name), s.names.len());
            s.names.push((*name).to_string());
        }
        s
    }

    /// Whether a folded spelling names one of the exercise's fixed parameters.
    pub fn is_fixed(&self, folded: &str) -> bool {
        self.fixed.contains(folded)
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

    /// Every spelling the scope knows (folded, definitions included), for suggestions.
    pub fn spellings(&self) -> Vec<&str> {
        self.lookup.keys().chain(self.defined.keys()).map(String::as_str).collect()
    }

    /// Canonical name of a folded spelling (a variable's or a definition's).
    pub fn canonical(&self, folded: &str) -> Option<&str> {
        self.lookup
            .get(folded)
            .map(|&i| self.names[i].as_str())
            .or_else(|| self.defined.get(folded).map(|&i| self.definitions[i].name.as_str()))
    }
}

#[cfg(test)]
mod tests;
