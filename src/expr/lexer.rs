//! Tokens of the formula language, with the character spans the error messages point at.
//!
//! Accepts the ASCII spellings and the Unicode ones students paste from elsewhere:
//! `−` (minus), `×` `·` `⋅` (times), `÷`, `√`, superscript powers `x²`, `∞`, Greek letters
//! and dotted names such as `θ̇` (the combining dot U+0307 is part of a name).

use super::ParseError;

/// A half-open range of character positions (not bytes) in the input.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Span {
    pub start: usize,
    pub end: usize,
}

impl Span {
    pub fn new(start: usize, end: usize) -> Self {
        Self { start, end }
    }
    pub fn to(self, other: Span) -> Span {
        Span::new(self.start.min(other.start), self.end.max(other.end))
    }
}

/// The Unicode vulgar fractions as (numerator, denominator).
fn vulgar_fraction(c: char) -> Option<(u8, u8)> {
    Some(match c {
        '½' => (1, 2),
        '⅓' => (1, 3),
        '⅔' => (2, 3),
        '¼' => (1, 4),
        '¾' => (3, 4),
        '⅕' => (1, 5),
        '⅖' => (2, 5),
        '⅗' => (3, 5),
        '⅘' => (4, 5),
        '⅙' => (1, 6),
        '⅚' => (5, 6),
        '⅐' => (1, 7),
        '⅛' => (1, 8),
        '⅜' => (3, 8),
        '⅝' => (5, 8),
        '⅞' => (7, 8),
        '⅑' => (1, 9),
        '⅒' => (1, 10),
        _ => return None,
    })
}

#[derive(Debug, Clone, PartialEq)]
pub enum Tok {
    Num(f64),
    /// `|`, opening or closing an absolute value `|x|`.
    Bar,
    Ident(String),
    Plus,
    Minus,
    Star,
    Slash,
    Caret,
    /// A superscript integer power such as `²` or `⁻¹`.
    Sup(i32),
    /// `√`, applied to the following factor.
    Root,
    Open(char),
    Close(char),
    Comma,
}

impl Tok {
    /// Whether this token can begin a factor (so juxtaposition means multiplication).
    pub fn starts_factor(&self) -> bool {
        matches!(self, Tok::Num(_) | Tok::Ident(_) | Tok::Root | Tok::Open('('))
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Token {
    pub tok: Tok,
    pub span: Span,
}

fn superscript_digit(c: char) -> Option<i32> {
    Some(match c {
        '⁰' => 0,
        '¹' => 1,
        '²' => 2,
        '³' => 3,
        '⁴' => 4,
        '⁵' => 5,
        '⁶' => 6,
        '⁷' => 7,
        '⁸' => 8,
        '⁹' => 9,
        _ => return None,
    })
}

/// A combining mark (the dots over `θ̇`): part of the name before it, never a name's start.
pub fn is_combining(c: char) -> bool {
    ('\u{0300}'..='\u{036F}').contains(&c)
}

/// Letters, digits after the first character, `_`, subscript digits, and combining marks
/// (dots over a name, as in `θ̇` or `ẍ`).
fn is_name_char(c: char, first: bool) -> bool {
    c.is_alphabetic()
        || c == '_'
        || (!first && (c.is_ascii_digit() || ('₀'..='₉').contains(&c) || ('\u{0300}'..='\u{036F}').contains(&c)))
}

#[allow(clippy::too_many_lines, reason = "one match over the token classes reads best as a single scanner loop")]
pub fn lex(src: &str) -> Result<Vec<Token>, ParseError> {
    let chars: Vec<char> = src.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let start = i;
        let single = |tok: Tok| Token { tok, span: Span::new(start, start + 1) };
        match c {
            c if c.is_whitespace() => {
                i += 1;
                continue;
            }
            '0'..='9' | '.' => {
                let mut j = i;
                while j < chars.len() && chars[j].is_ascii_digit() {
                    j += 1;
                }
                if j < chars.len() && chars[j] == '.' {
                    j += 1;
                    while j < chars.len() && chars[j].is_ascii_digit() {
                        j += 1;
                    }
                }
                // An exponent only when digits follow: `2e3` is 2000 but `2e` is 2·e.
                if j < chars.len() && (chars[j] == 'e' || chars[j] == 'E') {
                    let mut k = j + 1;
                    if k < chars.len() && (chars[k] == '+' || chars[k] == '-') {
                        k += 1;
                    }
                    if k < chars.len() && chars[k].is_ascii_digit() {
                        while k < chars.len() && chars[k].is_ascii_digit() {
                            k += 1;
                        }
                        j = k;
                    }
                }
                // `1.37.3`: a second decimal point, not a product of two numbers.
                if j < chars.len() && chars[j] == '.' && chars[i..j].contains(&'.') {
                    let mut k = j + 1;
                    while k < chars.len() && (chars[k].is_ascii_digit() || chars[k] == '.') {
                        k += 1;
                    }
                    let typed: String = chars[i..k].iter().collect();
                    return Err(ParseError::new(
                        format!("the number {typed} has more than one decimal point"),
                        Span::new(i, k),
                    ));
                }
                let text: String = chars[i..j].iter().collect();
                let span = Span::new(i, j);
                if text == "." {
                    return Err(ParseError::new("a lone '.' is not a number", span));
                }
                let value: f64 =
                    text.parse().map_err(|_| ParseError::new(format!("'{text}' is not a number"), span))?;
                if !value.is_finite() {
                    return Err(ParseError::new(
                        format!("the number {text} is too large (write inf for infinity)"),
                        span,
                    ));
                }
                out.push(Token { tok: Tok::Num(value), span });
                i = j;
                continue;
            }
            c if is_name_char(c, true) => {
                let mut j = i + 1;
                while j < chars.len() && is_name_char(chars[j], false) {
                    j += 1;
                }
                let name: String = chars[i..j].iter().collect();
                out.push(Token { tok: Tok::Ident(name), span: Span::new(i, j) });
                i = j;
                continue;
            }
            '∞' => out.push(single(Tok::Ident("inf".into()))),
            '|' => out.push(single(Tok::Bar)),
            c if vulgar_fraction(c).is_some() => {
                let (p, q) = vulgar_fraction(c).unwrap_or((1, 1));
                if i > 0 && chars[i - 1].is_ascii_digit() {
                    return Err(ParseError::new(
                        format!("a mixed number is ambiguous here: write 2 + 1/2 (or 5/2) rather than 2{c}"),
                        Span::new(i, i + 1),
                    ));
                }
                // `½` reads as `(1/2)`, so `x^½` is a square root and `½ m v²` a product.
                for tok in [Tok::Open('('), Tok::Num(f64::from(p)), Tok::Slash, Tok::Num(f64::from(q)), Tok::Close(')')]
                {
                    out.push(single(tok));
                }
            }
            '+' => out.push(single(Tok::Plus)),
            '-' | '−' | '–' => out.push(single(Tok::Minus)),
            '*' if chars.get(i + 1) == Some(&'*') => {
                out.push(Token { tok: Tok::Caret, span: Span::new(i, i + 2) });
                i += 2;
                continue;
            }
            '*' | '×' | '·' | '⋅' => out.push(single(Tok::Star)),
            '/' | '÷' => out.push(single(Tok::Slash)),
            '^' => out.push(single(Tok::Caret)),
            '√' => out.push(single(Tok::Root)),
            '(' | '[' | '{' => out.push(single(Tok::Open(c))),
            ')' | ']' | '}' => out.push(single(Tok::Close(c))),
            ',' | ';' => out.push(single(Tok::Comma)),
            '⁻' | '⁰'..='⁹' | '¹' | '²' | '³' => {
                let mut j = i;
                let negative = chars[j] == '⁻';
                if negative {
                    j += 1;
                }
                let mut n: i64 = 0;
                let digits_start = j;
                while j < chars.len() {
                    let Some(d) = superscript_digit(chars[j]) else { break };
                    n = (n * 10 + i64::from(d)).min(1_000_000);
                    j += 1;
                }
                if j == digits_start {
                    return Err(ParseError::new("a superscript minus needs digits after it", Span::new(i, j)));
                }
                let n = if negative { -n } else { n } as i32;
                out.push(Token { tok: Tok::Sup(n), span: Span::new(i, j) });
                i = j;
                continue;
            }
            _ => {
                let hint = match c {
                    '=' => " (give only the right-hand side of the equation)",
                    '<' | '>' => " (comparisons are not part of an answer)",
                    '!' => " (factorials are not supported)",
                    _ => "",
                };
                let what = crate::text::describe_char(c);
                return Err(ParseError::new(format!("unexpected character {what}{hint}"), Span::new(i, i + 1)));
            }
        }
        i += 1;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn toks(s: &str) -> Vec<Tok> {
        lex(s).unwrap().into_iter().map(|t| t.tok).collect()
    }

    #[test]
    fn numbers_and_names() {
        assert_eq!(toks("2g"), vec![Tok::Num(2.0), Tok::Ident("g".into())]);
        assert_eq!(toks("1e3"), vec![Tok::Num(1000.0)]);
        assert_eq!(toks("2e"), vec![Tok::Num(2.0), Tok::Ident("e".into())]);
        assert_eq!(toks(".5e-1"), vec![Tok::Num(0.05)]);
        assert_eq!(toks("θ̇1"), vec![Tok::Ident("θ̇1".into())]);
        assert_eq!(toks("x²"), vec![Tok::Ident("x".into()), Tok::Sup(2)]);
        assert_eq!(toks("p⁻¹"), vec![Tok::Ident("p".into()), Tok::Sup(-1)]);
        assert_eq!(toks("a**b"), vec![Tok::Ident("a".into()), Tok::Caret, Tok::Ident("b".into())]);
        assert_eq!(toks("−1×2·3"), vec![Tok::Minus, Tok::Num(1.0), Tok::Star, Tok::Num(2.0), Tok::Star, Tok::Num(3.0)]);
    }

    #[test]
    fn vulgar_fractions_and_bars() {
        let half = [Tok::Open('('), Tok::Num(1.0), Tok::Slash, Tok::Num(2.0), Tok::Close(')')];
        assert_eq!(toks("½"), half.to_vec());
        assert_eq!(toks("⅔")[1], Tok::Num(2.0));
        assert_eq!(toks("|p|"), vec![Tok::Bar, Tok::Ident("p".into()), Tok::Bar]);
        assert!(lex("2½").unwrap_err().message.contains("mixed number"));
    }

    #[test]
    fn errors_point_at_the_character() {
        let e = lex("g = 2").unwrap_err();
        assert_eq!(e.span, Span::new(2, 3));
        assert!(e.message.contains("right-hand side"));
        assert!(lex("1e999").unwrap_err().message.contains("too large"));
        assert!(lex(".").is_err());
        let two_points = lex("1.37.3").unwrap_err();
        assert_eq!(two_points.message, "the number 1.37.3 has more than one decimal point");
        assert_eq!(two_points.span, Span::new(0, 6));
        assert_eq!(toks("1.5 .5"), vec![Tok::Num(1.5), Tok::Num(0.5)]);
        let esc = lex("1\u{1b}]0;x").unwrap_err();
        assert_eq!(esc.message, "unexpected character U+001B (an invisible character)");
        assert_eq!(esc.span, Span::new(1, 2));
    }
}
