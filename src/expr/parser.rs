//! Pratt parser: tokens → [`Expr`]. Binding powers (left, right): `+ −` (1, 2);
//! `* /` and juxtaposition (3, 4); prefix `−` 5; `^` (8, 7), right-associative; `√` takes
//! its operand at 8 so `√x²` is `√(x²)` and `√2 g` is `√2·g`.

use super::lexer::{Span, Tok, Token, lex};
use super::names::{self, Constant, Func};
use super::{Expr, Index, MAX_DEPTH, MAX_INPUT_BYTES, MAX_NODES, Node, NodeId, ParseError, Scope};

#[derive(Clone, Copy)]
enum Mode<'a> {
    Formula(&'a Scope),
    Index,
}

struct Parser<'a> {
    toks: Vec<Token>,
    pos: usize,
    nodes: Vec<Node>,
    mode: Mode<'a>,
    depth: usize,
    end: usize,
    /// How many `|` bars are open: inside one, a `|` closes it instead of starting a factor.
    bars: usize,
    /// The input, for suggestions that quote what was typed.
    chars: Vec<char>,
    /// The other reading of `a/bc`: implicit products bind tighter than `/` (`a/(b·c)`).
    juxtaposition_first: bool,
    /// Whether a `/`'s right operand was followed by an implicit product, so that the
    /// other reading differs.
    ambiguous: bool,
    /// Inlined definitions: (root node, name).
    labels: Vec<(NodeId, std::sync::Arc<str>)>,
}

fn check_size(src: &str) -> Result<(), ParseError> {
    if src.len() > MAX_INPUT_BYTES {
        return Err(ParseError::new(
            format!("the answer is {} bytes long; at most {MAX_INPUT_BYTES} are read", src.len()),
            Span::new(0, src.chars().count()),
        ));
    }
    if src.trim().is_empty() {
        return Err(ParseError::new("the answer is empty", Span::new(0, 0)));
    }
    Ok(())
}

/// Parses one formula in the variables of `scope`.
pub fn parse_formula(src: &str, scope: &Scope) -> Result<Expr, ParseError> {
    check_size(src)?;
    let toks = lex(src)?;
    parse_one(toks, Mode::Formula(scope), src, scope, false).map(|(e, _)| e)
}

/// Parses one formula as [`parse_formula`] does, with the other reading when the text has
/// one: `γ/2m` is read `(γ/2)·m`, and `γ/(2m)` is the other reading (an implicit product
/// right after a `/`'s operand binding tighter than the division). `None` when there is no
/// such product, or both readings are the same tree.
pub fn parse_readings(src: &str, scope: &Scope) -> Result<(Expr, Option<Expr>), ParseError> {
    check_size(src)?;
    let toks = lex(src)?;
    let (e, ambiguous) = parse_one(toks.clone(), Mode::Formula(scope), src, scope, false)?;
    if !ambiguous {
        return Ok((e, None));
    }
    let other = parse_one(toks, Mode::Formula(scope), src, scope, true).ok().map(|(o, _)| o).filter(|o| *o != e);
    Ok((e, other))
}

/// Parses an index expression (δ, ε, numbers, + − * /); indices are single letters or 1..3.
pub fn parse_index(src: &str) -> Result<Expr, ParseError> {
    check_size(src)?;
    let toks = lex(src)?;
    parse_one(toks, Mode::Index, src, &Scope::default(), false).map(|(e, _)| e)
}

/// Parses a comma-separated list of formulas, optionally wrapped in `( )`, `[ ]` or `{ }`.
pub fn parse_list(src: &str, scope: &Scope) -> Result<Vec<Expr>, ParseError> {
    check_size(src)?;
    let mut toks = lex(src)?;
    strip_outer_brackets(&mut toks);
    let mut out = Vec::new();
    let mut start = 0;
    let mut depth = 0i32;
    for i in 0..=toks.len() {
        let at_end = i == toks.len();
        if !at_end {
            match toks[i].tok {
                Tok::Open(_) => depth += 1,
                Tok::Close(_) => depth -= 1,
                _ => {}
            }
        }
        if at_end || (depth == 0 && toks[i].tok == Tok::Comma) {
            let part: Vec<Token> = toks[start..i].to_vec();
            if part.is_empty() {
                let at = toks.get(i).or(toks.last()).map(|t| t.span).unwrap_or_default();
                return Err(ParseError::new(format!("element {} of the list is empty", out.len() + 1), at));
            }
            out.push(parse_one(part, Mode::Formula(scope), src, scope, false)?.0);
            start = i + 1;
        }
    }
    Ok(out)
}

/// Removes one pair of brackets that encloses the whole token list, e.g. `(1, √2)`.
fn strip_outer_brackets(toks: &mut Vec<Token>) {
    let (Some(first), Some(last)) = (toks.first(), toks.last()) else { return };
    let (Tok::Open(o), Tok::Close(c)) = (&first.tok, &last.tok) else { return };
    if closing(*o) != *c {
        return;
    }
    // The first bracket must close at the very end, not earlier as in `(a)(b)`.
    let mut depth = 0;
    let mut has_comma = false;
    for (i, t) in toks.iter().enumerate() {
        match t.tok {
            Tok::Open(_) => depth += 1,
            Tok::Close(_) => {
                depth -= 1;
                if depth == 0 && i + 1 != toks.len() {
                    return;
                }
            }
            Tok::Comma if depth == 1 => has_comma = true,
            _ => {}
        }
    }
    if has_comma || *o != '(' {
        toks.pop();
        toks.remove(0);
    }
}

fn closing(open: char) -> char {
    match open {
        '[' => ']',
        '{' => '}',
        _ => ')',
    }
}

/// One formula from its tokens, and whether it has another reading (see [`parse_readings`]).
fn parse_one(
    toks: Vec<Token>,
    mode: Mode,
    src: &str,
    scope: &Scope,
    juxtaposition_first: bool,
) -> Result<(Expr, bool), ParseError> {
    let chars: Vec<char> = src.chars().collect();
    let end = chars.len();
    let mut p = Parser {
        toks,
        pos: 0,
        nodes: Vec::new(),
        mode,
        depth: 0,
        end,
        bars: 0,
        chars,
        juxtaposition_first,
        ambiguous: false,
        labels: Vec::new(),
    };
    p.expr(0)?;
    if let Some(t) = p.peek() {
        let msg = match t.tok {
            Tok::Close(c) => format!("unmatched '{c}'"),
            Tok::Comma => match super::decimal_comma(src) {
                Some(fix) => format!("use a point for decimals: {fix}"),
                None => "a list is not expected here: give a single formula".to_string(),
            },
            Tok::Bar => "a '|' with no opening '|' before it".to_string(),
            _ => "unexpected text after the formula".to_string(),
        };
        return Err(ParseError::new(msg, t.span));
    }
    let mut e = Expr::new(p.nodes, scope.names().to_vec());
    e.labels = p.labels;
    Ok((e, p.ambiguous))
}

impl Parser<'_> {
    fn peek(&self) -> Option<&Token> {
        self.toks.get(self.pos)
    }

    fn peek_at(&self, ahead: usize) -> Option<&Tok> {
        self.toks.get(self.pos + ahead).map(|t| &t.tok)
    }

    /// Whether the next token multiplies what came before without a `*`.
    fn implicit_product_follows(&self) -> bool {
        match self.peek_at(0) {
            Some(Tok::Bar) => self.bars == 0,
            Some(k) => k.starts_factor(),
            None => false,
        }
    }

    /// The input as typed over a span (for suggestions that keep the student's spelling).
    fn typed(&self, span: Span) -> String {
        self.chars[span.start.min(self.end)..span.end.min(self.end)].iter().collect()
    }

    /// Whether a name token is one a bare function argument may be: a variable, a
    /// definition or a constant (not a function, nor δ or ε).
    fn is_bare_symbol(&self, typed: &str) -> bool {
        let Mode::Formula(scope) = self.mode else { return false };
        let folded = names::fold(typed);
        scope.knows(typed) || (Func::lookup(&folded).is_none() && Constant::lookup(&folded).is_some())
    }

    fn is_function_name(&self, typed: &str) -> bool {
        let Mode::Formula(scope) = self.mode else { return false };
        !scope.knows(typed) && Func::lookup(&names::fold(typed)).is_some()
    }

    fn next(&mut self) -> Option<Token> {
        let t = self.toks.get(self.pos).cloned();
        self.pos += 1;
        t
    }

    fn end_span(&self) -> Span {
        Span::new(self.end, self.end + 1)
    }

    fn push(&mut self, n: Node, span: Span) -> Result<NodeId, ParseError> {
        if self.nodes.len() >= MAX_NODES {
            return Err(ParseError::new(format!("the formula is too long (over {MAX_NODES} terms)"), span));
        }
        self.nodes.push(n);
        Ok(self.nodes.len() - 1)
    }

    fn expr(&mut self, min_bp: u8) -> Result<NodeId, ParseError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            let span = self.peek().map_or(self.end_span(), |t| t.span);
            return Err(ParseError::new(format!("the formula is nested too deeply (over {MAX_DEPTH} levels)"), span));
        }
        let result = self.expr_inner(min_bp);
        self.depth -= 1;
        result
    }

    fn expr_inner(&mut self, min_bp: u8) -> Result<NodeId, ParseError> {
        let mut lhs = self.prefix()?;
        while let Some(t) = self.peek().cloned() {
            let (lbp, rbp, explicit) = match t.tok {
                Tok::Plus | Tok::Minus => (1, 2, true),
                Tok::Star | Tok::Slash => (3, 4, true),
                Tok::Caret => (8, 7, true),
                Tok::Sup(n) => {
                    if 8 < min_bp {
                        break;
                    }
                    self.pos += 1;
                    let e = self.push(Node::Num(f64::from(n)), t.span)?;
                    lhs = self.push(Node::Pow(lhs, e), t.span)?;
                    continue;
                }
                // In the other reading of `a/bc`, implicit products bind tighter than `/`.
                ref k if k.starts_factor() && self.juxtaposition_first => (5, 6, false),
                ref k if k.starts_factor() => (3, 4, false),
                // Outside bars, `2|p|` multiplies; inside, a bar closes the absolute value.
                Tok::Bar if self.bars == 0 && self.juxtaposition_first => (5, 6, false),
                Tok::Bar if self.bars == 0 => (3, 4, false),
                _ => break,
            };
            if lbp < min_bp {
                break;
            }
            if explicit {
                self.pos += 1;
            } else if let (Tok::Num(_), Some(Node::Num(_))) = (&t.tok, self.nodes.get(lhs))
                && self.pos > 0
                && matches!(self.toks[self.pos - 1].tok, Tok::Num(_))
            {
                return Err(ParseError::new("two numbers in a row: write * between them", t.span));
            }
            if explicit && self.peek().is_none() {
                return Err(ParseError::new("the formula ends after an operator", t.span));
            }
            let rhs = self.expr(rbp)?;
            if t.tok == Tok::Slash && self.implicit_product_follows() {
                self.ambiguous = true;
            }
            let node = match t.tok {
                Tok::Plus => Node::Add(lhs, rhs),
                Tok::Minus => Node::Sub(lhs, rhs),
                Tok::Slash => Node::Div(lhs, rhs),
                Tok::Caret => Node::Pow(lhs, rhs),
                _ => Node::Mul(lhs, rhs),
            };
            lhs = self.push(node, t.span)?;
        }
        Ok(lhs)
    }

    fn prefix(&mut self) -> Result<NodeId, ParseError> {
        let Some(t) = self.next() else {
            return Err(ParseError::new("the formula ends too early", self.end_span()));
        };
        match t.tok {
            Tok::Num(v) => self.push(Node::Num(v), t.span),
            Tok::Minus => {
                let operand = self.expr(5)?;
                self.push(Node::Neg(operand), t.span)
            }
            Tok::Plus => self.expr(5),
            Tok::Root => {
                let operand = self.expr(8)?;
                self.push(Node::Call(Func::Sqrt, operand), t.span)
            }
            Tok::Open('(') => {
                let inner = self.expr(0)?;
                match self.next() {
                    Some(Token { tok: Tok::Close(')'), .. }) => Ok(inner),
                    Some(Token { tok: Tok::Close(c), span }) => {
                        Err(ParseError::new(format!("'(' closed by '{c}'"), t.span.to(span)))
                    }
                    Some(Token { tok: Tok::Comma, span }) => Err(ParseError::new(
                        "a comma inside parentheses: functions take one argument, and a list is written without nesting",
                        span,
                    )),
                    _ => Err(ParseError::new("this '(' is never closed", t.span)),
                }
            }
            Tok::Open(c) => Err(ParseError::new(format!("'{c}' may only wrap a whole list; group with ( )"), t.span)),
            Tok::Bar => {
                self.bars += 1;
                let inner = self.expr(0);
                self.bars -= 1;
                let inner = inner?;
                match self.next() {
                    Some(Token { tok: Tok::Bar, .. }) => self.push(Node::Call(Func::Abs, inner), t.span),
                    _ => Err(ParseError::new("this '|' is never closed: write |x| for the absolute value", t.span)),
                }
            }
            Tok::Ident(name) => self.name(name, t.span),
            Tok::Close(c) => Err(ParseError::new(format!("unexpected '{c}'"), t.span)),
            Tok::Comma => Err(ParseError::new("unexpected ','", t.span)),
            Tok::Sup(_) => Err(ParseError::new("a superscript power needs something before it", t.span)),
            Tok::Star | Tok::Slash | Tok::Caret => {
                Err(ParseError::new("an operator needs something on its left", t.span))
            }
        }
    }

    /// A definition's tree copied in place of its name, its root labelled with the name.
    fn inline(&mut self, def: Expr, name: &str, span: Span) -> Result<NodeId, ParseError> {
        let base = self.nodes.len();
        for node in &def.nodes {
            self.push(node.with_children(|x| x + base), span)?;
        }
        let root = self.nodes.len() - 1;
        self.labels.push((root, name.into()));
        Ok(root)
    }

    /// A function applied: `f(x)`, `f x` for a single name `x`, and a power written on the
    /// function, `sin^2(x)`, `sin² x`, `cos^2 θ` for `sin(x)^2`.
    fn application(&mut self, f: Func, fname: &str, span: Span) -> Result<NodeId, ParseError> {
        let power = self.function_power(f, fname, span)?;
        // How the function was typed, power included (`sin^2`), for messages and suggestions.
        let head = match power {
            Some((_, at)) => self.typed(span.to(at)),
            None => fname.to_string(),
        };
        let (fname, span) = (head.as_str(), power.map_or(span, |(_, at)| span.to(at)));
        let arg = match self.peek().cloned() {
            Some(Token { tok: Tok::Open('('), .. }) => self.call_argument(fname, span)?,
            Some(Token { tok: Tok::Ident(name), span: at }) if self.is_bare_symbol(&name) => {
                self.pos += 1;
                let arg = self.name(name.clone(), at)?;
                self.check_bare_argument_ends(fname, &name, span.to(at))?;
                arg
            }
            Some(Token { tok: Tok::Ident(name), span: at })
                if !self.is_function_name(&name)
                    && matches!(self.mode, Mode::Formula(scope) if split_name(scope, &name).is_none()) =>
            {
                // An unknown name or a fixed parameter: the message about the name itself.
                self.pos += 1;
                self.name(name, at)?;
                return Err(ParseError::new(format!("{fname} needs its argument in parentheses: {fname}(…)"), span));
            }
            _ => self.call_argument(fname, span)?,
        };
        let call = self.push(Node::Call(f, arg), span)?;
        match power {
            Some((n, at)) => {
                let e = self.push(Node::Num(f64::from(n)), at)?;
                self.push(Node::Pow(call, e), at)
            }
            None => Ok(call),
        }
    }

    /// A power written right after a function's name (`sin^2`, `sin²`): positive integers
    /// only. `sin^-1` is refused: it is read as the inverse function and as the reciprocal.
    fn function_power(&mut self, f: Func, fname: &str, span: Span) -> Result<Option<(i32, Span)>, ParseError> {
        let inverse = |at: Span| {
            let inverse = match f {
                Func::Sin => Some("asin"),
                Func::Cos => Some("acos"),
                Func::Tan => Some("atan"),
                Func::Sinh => Some("asinh"),
                Func::Cosh => Some("acosh"),
                Func::Tanh => Some("atanh"),
                _ => None,
            };
            let how = match inverse {
                Some(g) => format!("write {g}(x) for the inverse function or 1/{fname}(x) for the reciprocal"),
                None => format!("write 1/{fname}(x) for the reciprocal"),
            };
            ParseError::new(format!("{fname}^-1 is ambiguous (inverse or reciprocal?): {how}"), span.to(at))
        };
        match self.peek().cloned() {
            Some(Token { tok: Tok::Sup(n), span: at }) => {
                if n < 0 {
                    return Err(inverse(at));
                }
                self.pos += 1;
                Ok(Some((n, at)))
            }
            Some(Token { tok: Tok::Caret, span: at }) => match self.peek_at(1).cloned() {
                Some(Tok::Num(v)) if (1.0..=100.0).contains(&v) && v.fract() == 0.0 => {
                    let exponent_span = self.toks[self.pos + 1].span;
                    self.pos += 2;
                    Ok(Some((v as i32, at.to(exponent_span))))
                }
                Some(Tok::Minus) => Err(inverse(at)),
                Some(Tok::Open('(')) if self.peek_at(2) == Some(&Tok::Minus) => Err(inverse(at)),
                _ => Err(ParseError::new(
                    format!("a power on {fname} is a whole number, as in {fname}^2(x); otherwise write {fname}(x)^…"),
                    span.to(at),
                )),
            },
            _ => Ok(None),
        }
    }

    /// After `f θ`, what follows must end the argument: an operator, a closing bracket, the
    /// end, or another function (`sin θ cos φ`). A power (`sin θ^2`) or a further factor
    /// (`sin θ φ`) has two readings, and both are offered.
    fn check_bare_argument_ends(&self, fname: &str, arg: &str, span: Span) -> Result<(), ParseError> {
        let Some(next) = self.peek() else { return Ok(()) };
        match &next.tok {
            Tok::Caret | Tok::Sup(_) => {
                let exponent_end = match next.tok {
                    Tok::Caret => self.toks.get(self.pos + 1).map_or(next.span.end, |t| t.span.end),
                    _ => next.span.end,
                };
                let power = self.typed(Span::new(next.span.start, exponent_end));
                let power = power.trim();
                Err(ParseError::new(
                    format!(
                        "'{fname} {arg}{power}' has two readings: write {fname}({arg}{power}) for the power inside, or {fname}({arg}){power} for the power of the {fname}"
                    ),
                    span.to(next.span),
                ))
            }
            Tok::Ident(name) if self.is_function_name(name) => Ok(()),
            Tok::Bar if self.bars > 0 => Ok(()),
            k if k.starts_factor() || matches!(k, Tok::Bar) => Err(ParseError::new(
                format!(
                    "'{fname} {arg}' followed by another factor has two readings: write {fname}({arg})*… for a product, or put the whole argument in parentheses, {fname}(…)"
                ),
                span.to(next.span),
            )),
            _ => Ok(()),
        }
    }

    /// Refuses `f 2θ`, `f ωt` (a name that splits into a product), `f 2 θ`, with the
    /// argument in parentheses as the suggestion when the argument's end is clear.
    fn unbracketed_argument(&self, fname: &str, span: Span) -> ParseError {
        let message = |arg: &str| {
            format!("write {fname}({arg}): a function's argument goes in parentheses unless it is a single name")
        };
        let Mode::Formula(scope) = self.mode else {
            return ParseError::new(format!("{fname} needs its argument in parentheses: {fname}(…)"), span);
        };
        let Some(first) = self.peek() else {
            return ParseError::new(format!("{fname} needs its argument in parentheses: {fname}(…)"), span);
        };
        // The run of a number and names the student most likely meant as the argument.
        let mut pieces: Vec<String> = Vec::new();
        let mut split = false;
        let mut last = first.span;
        let mut k = self.pos;
        while let Some(t) = self.toks.get(k) {
            match &t.tok {
                Tok::Num(_) if k == self.pos => pieces.push(self.typed(t.span)),
                Tok::Ident(name) if self.is_bare_symbol(name) => pieces.push(name.clone()),
                Tok::Ident(name) if !self.is_function_name(name) => {
                    let Some(parts) = split_name(scope, name) else { break };
                    pieces.extend(parts);
                    split = true;
                }
                _ => break,
            }
            last = t.span;
            k += 1;
        }
        if pieces.is_empty() {
            return ParseError::new(format!("{fname} needs its argument in parentheses: {fname}(…)"), span);
        }
        // As typed (`2θ`, `2 θ`), unless a name had to be split (`ωt` → `ω t`).
        let arg = if split { pieces.join(" ") } else { self.typed(Span::new(first.span.start, last.end)) };
        let err = ParseError::new(message(&arg), span.to(last));
        // Only when what follows ends the argument unmistakably: not a power, a '/', a
        // '*' or a further factor, which could belong inside as well.
        let clear_end = match self.toks.get(k).map(|t| &t.tok) {
            None | Some(Tok::Plus | Tok::Minus | Tok::Close(_) | Tok::Comma) => true,
            Some(Tok::Ident(name)) => self.is_function_name(name),
            _ => false,
        };
        if clear_end { err.with_suggestion(format!("{fname}({arg})")) } else { err }
    }

    /// The single argument of `f( … )`.
    fn call_argument(&mut self, fname: &str, span: Span) -> Result<NodeId, ParseError> {
        match self.peek() {
            Some(Token { tok: Tok::Open('('), .. }) => {
                self.pos += 1;
            }
            Some(Token { tok: Tok::Ident(_) | Tok::Num(_), .. }) => {
                return Err(self.unbracketed_argument(fname, span));
            }
            _ => {
                return Err(ParseError::new(format!("{fname} needs its argument in parentheses: {fname}(…)"), span));
            }
        }
        let arg = self.expr(0)?;
        match self.next() {
            Some(Token { tok: Tok::Close(')'), .. }) => Ok(arg),
            Some(Token { tok: Tok::Comma, span }) => Err(ParseError::new(format!("{fname} takes one argument"), span)),
            _ => Err(ParseError::new(format!("the '(' after {fname} is never closed"), span)),
        }
    }

    /// Index arguments `(j, l)` of δ or ε.
    fn index_arguments(&mut self, fname: &str, count: usize, span: Span) -> Result<Vec<Index>, ParseError> {
        if !matches!(self.next(), Some(Token { tok: Tok::Open('('), .. })) {
            return Err(ParseError::new(format!("{fname} needs {count} indices in parentheses"), span));
        }
        let mut out = Vec::new();
        loop {
            let Some(t) = self.next() else {
                return Err(ParseError::new(format!("the '(' after {fname} is never closed"), span));
            };
            let idx = match &t.tok {
                Tok::Ident(s) if s.chars().count() == 1 && s.chars().all(char::is_alphabetic) => {
                    Index::Name(s.chars().next().unwrap_or('i'))
                }
                Tok::Num(v) if [1.0, 2.0, 3.0].contains(v) => Index::Fixed(*v as u8),
                _ => {
                    return Err(ParseError::new("an index is a single letter (i, j, k, …) or one of 1, 2, 3", t.span));
                }
            };
            out.push(idx);
            match self.next() {
                Some(Token { tok: Tok::Comma, .. }) => continue,
                Some(Token { tok: Tok::Close(')'), span: close }) => {
                    if out.len() != count {
                        return Err(ParseError::new(
                            format!("{fname} takes {count} indices, not {}", out.len()),
                            span.to(close),
                        ));
                    }
                    return Ok(out);
                }
                Some(t) => return Err(ParseError::new("expected ',' or ')' between indices", t.span)),
                None => return Err(ParseError::new(format!("the '(' after {fname} is never closed"), span)),
            }
        }
    }

    fn name(&mut self, typed: String, span: Span) -> Result<NodeId, ParseError> {
        let folded = names::fold(&typed);
        if let Mode::Formula(scope) = self.mode
            && let Some(slot) = scope.resolve(&typed)
        {
            return self.push(Node::Var(slot), span);
        }
        if matches!(self.mode, Mode::Index) {
            if let Some(node) = self.index_symbol(&folded, span)? {
                return self.push(node, span);
            }
        } else if ["delta", "eps", "epsilon", "kronecker", "levi"].contains(&folded.as_str())
            || folded.starts_with("delta_")
            || folded.starts_with("eps_")
        {
            return Err(ParseError::new(format!("'{typed}' belongs to index answers; this answer is a formula"), span));
        }
        if let Mode::Formula(scope) = self.mode
            && let Some(d) = scope.definition(&typed)
        {
            return self.inline(d.expr.clone(), &d.name, span);
        }
        if let Some(f) = Func::lookup(&folded) {
            return self.application(f, &typed, span);
        }
        if let Some(c) = Constant::lookup(&folded) {
            return self.push(Node::Const(c), span);
        }
        Err(self.unknown_name(&typed, &folded, span))
    }

    /// `delta(j,l)`, `eps(i,j,k)`, and the subscript spellings `delta_jl`, `eps_ijk`.
    fn index_symbol(&mut self, folded: &str, span: Span) -> Result<Option<Node>, ParseError> {
        let parse_suffix = |s: &str| -> Option<Vec<Index>> {
            s.chars()
                .map(|c| match c {
                    '1'..='3' => Some(Index::Fixed(c as u8 - b'0')),
                    c if c.is_alphabetic() => Some(Index::Name(c)),
                    _ => None,
                })
                .collect()
        };
        let delta = |ix: &[Index]| Node::Delta(ix[0], ix[1]);
        let eps = |ix: &[Index]| Node::Eps(ix[0], ix[1], ix[2]);
        if ["delta", "kronecker"].contains(&folded) {
            let ix = self.index_arguments("delta", 2, span)?;
            return Ok(Some(delta(&ix)));
        }
        if ["eps", "epsilon", "levi"].contains(&folded) {
            let ix = self.index_arguments("eps", 3, span)?;
            return Ok(Some(eps(&ix)));
        }
        for (prefix, n) in [("delta_", 2), ("eps_", 3), ("epsilon_", 3)] {
            if let Some(rest) = folded.strip_prefix(prefix) {
                return match parse_suffix(rest) {
                    Some(ix) if ix.len() == n => Ok(Some(if n == 2 { delta(&ix) } else { eps(&ix) })),
                    _ => Err(ParseError::new(
                        format!("{prefix}… takes exactly {n} index letters (leave a space before the next symbol)"),
                        span,
                    )),
                };
            }
        }
        Ok(None)
    }

    fn unknown_name(&self, typed: &str, folded: &str, span: Span) -> ParseError {
        let Mode::Formula(scope) = self.mode else {
            return ParseError::new(
                format!("unknown name '{typed}': an index answer uses delta(a,b), eps(a,b,c), numbers and + − * /"),
                span,
            );
        };
        let allowed = if scope.is_empty() {
            "this answer is a number and uses no variables".to_string()
        } else {
            format!("this answer may use {}", scope.names().join(", "))
        };
        if scope.is_fixed(folded) {
            return ParseError::new(
                format!(
                    "'{typed}' is a fixed parameter of this exercise, not a variable: write its value, which the prompt gives ({allowed})"
                ),
                span,
            );
        }
        let spellings = scope.spellings();
        // `tsin(x)`: names glued to a function called right after.
        let called = matches!(self.peek_at(0), Some(Tok::Open('(')));
        let mut functions: Vec<&str> = Func::ALL_NAMES.to_vec();
        functions.sort_by_key(|f| std::cmp::Reverse(f.len()));
        for f in functions.iter().filter(|_| called) {
            let Some(before) = typed.strip_suffix(f).filter(|b| !b.is_empty()) else { continue };
            let pieces = if scope.knows(before) { Some(vec![before.to_string()]) } else { split_name(scope, before) };
            if let Some(pieces) = pieces {
                return ParseError::new(format!("unknown name '{typed}' (write a product with * or a space)"), span)
                    .with_suggestion(format!("{}*{f}", pieces.join("*")));
            }
        }
        if let Some(parts) = split_name(scope, typed) {
            let err = ParseError::new(format!("unknown name '{typed}' (write a product with * or a space)"), span);
            // After '/' or '^' the product may be meant whole (`2/gl`) or not: no safe
            // suggestion there.
            // Past signs: `a/-gl` is still after a '/'.
            let before = self.toks[..self.pos.saturating_sub(1)]
                .iter()
                .rev()
                .map(|t| &t.tok)
                .find(|t| !matches!(t, Tok::Plus | Tok::Minus));
            if matches!(before, Some(Tok::Slash | Tok::Caret)) {
                return ParseError::new(
                    format!(
                        "unknown name '{typed}': write a product with * or a space, and put it in parentheses if it is all of the {}",
                        if matches!(before, Some(Tok::Slash)) { "denominator" } else { "exponent" }
                    ),
                    span,
                );
            }
            return err.with_suggestion(parts.join("*"));
        }
        let lower = folded.to_lowercase();
        if let Some(c) = spellings.iter().find(|s| s.len() == folded.len() && s.to_lowercase() == lower) {
            let c = scope.canonical(c).unwrap_or(c);
            return ParseError::new(format!("unknown name '{typed}': names are case-sensitive"), span)
                .with_suggestion(c.to_string());
        }
        // The exercise's own names first, then functions and constants; a suggestion must be
        // near: one edit for names of up to three letters (so `g` does not become `log`,
        // nor `t` `tan`), two for longer ones.
        // A single letter is a symbol, not a misspelling (`i` is no typo of `pi`).
        if folded.chars().count() == 1 {
            return ParseError::new(format!("unknown name '{typed}': {allowed}"), span);
        }
        let cut = if folded.chars().count() <= 3 { 1 } else { 2 };
        // A function's name only where a call follows (`sinn(x)` → `sin`), so that the
        // correction reads as a call: `rsin` is no misspelling of `asin`.
        let functions = Func::ALL_NAMES.iter().filter(move |_| called);
        let builtins = functions.chain(&["pi", "inf"]).copied();
        let best = spellings
            .iter()
            .map(|c| (0, *c))
            .chain(builtins.map(|c| (1, c)))
            .filter_map(|(rank, c)| names::edit_distance_within(folded, c, cut).map(|d| (d, rank, c)))
            .filter(|(d, _, c)| *d < c.chars().count())
            .min();
        let mut err = ParseError::new(format!("unknown name '{typed}': {allowed}"), span);
        if let Some((_, _, c)) = best {
            err = err.with_suggestion(scope.canonical(c).unwrap_or(c).to_string());
        }
        err
    }
}

/// A run-together name split into names the scope knows, as typed (`ωt` → `ω`, `t`),
/// with `pi` and `e` as a last resort.
fn split_name(scope: &Scope, typed: &str) -> Option<Vec<String>> {
    names::segment_typed(typed, |p| scope.knows(p))
        .or_else(|| names::segment_typed(typed, |p| scope.knows(p) || matches!(names::fold(p).as_str(), "pi" | "e")))
}
