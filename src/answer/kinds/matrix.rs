//! A matrix (mass and stiffness matrices, inertia tensors, rotations), entry by entry or up
//! to a common factor, with feedback that names the entries.

use crate::answer::feedback::{Diagnosis, diagnose, factor_message};
use crate::answer::values::{at_point, capitalize, components, evaluate, shown_pair};
use crate::answer::{Judged, Judging, Kind, Message, SpecContext};
use crate::expr::{Expr, Node, NodeId, parse_formula, parse_list};
use crate::numbers::close;
use serde::{Deserialize, Serialize};

/// How the entries are compared.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Compare {
    #[default]
    Exact,
    /// Equal up to one non-zero factor (at each point), e.g. M up to m l².
    UpToFactor,
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    pub rows: usize,
    pub cols: usize,
    #[serde(default)]
    pub compare: Compare,
    /// The answer's physical dimension (one for every component, or one each).
    #[serde(default)]
    pub dimension: Option<crate::answer::DimSpec>,
}

/// The rows of a typed matrix: `[[a, b], [c, d]]`, `[a, b; c, d]` or `a, b; c, d`.
fn split_rows(input: &str) -> Result<Vec<String>, String> {
    let s = input.trim();
    let inner = s.strip_prefix('[').and_then(|x| x.strip_suffix(']')).map(str::trim);
    let top_level = |text: &str, sep: char| -> Vec<String> {
        let (mut depth, mut start, mut out) = (0i32, 0, Vec::new());
        for (i, c) in text.char_indices() {
            match c {
                '(' | '[' | '{' => depth += 1,
                ')' | ']' | '}' => depth -= 1,
                c if c == sep && depth == 0 => {
                    out.push(text[start..i].trim().to_string());
                    start = i + c.len_utf8();
                }
                _ => {}
            }
        }
        out.push(text[start..].trim().to_string());
        out
    };
    if let Some(inner) = inner.filter(|x| x.starts_with('[')) {
        let rows = top_level(inner, ',');
        if rows.iter().all(|r| r.starts_with('[') && r.ends_with(']')) {
            return Ok(rows);
        }
        return Err("write each row in brackets: [[a, b], [c, d]]".into());
    }
    let body = inner.unwrap_or(s);
    if body.contains(';') {
        return Ok(top_level(body, ';'));
    }
    Err("write the matrix row by row: [[a, b], [c, d]] or a, b; c, d".into())
}

impl Kind for Spec {
    fn name(&self) -> &'static str {
        "matrix"
    }
    fn value_answer(&self) -> bool {
        true
    }
    fn reference_len(&self) -> Option<usize> {
        Some(self.rows * self.cols)
    }
    fn describe(&self) -> String {
        let factor = if self.compare == Compare::UpToFactor { "; any non-zero multiple is accepted" } else { "" };
        format!("a {}×{} matrix, row by row: [[a, b], [c, d]] or a, b; c, d{factor}", self.rows, self.cols)
    }
    fn check_spec(&self, _cx: &SpecContext) -> Vec<String> {
        if self.rows == 0 || self.cols == 0 || self.rows > 6 || self.cols > 6 {
            return vec![format!("a matrix answer has 1 to 6 rows and columns, not {}×{}", self.rows, self.cols)];
        }
        Vec::new()
    }

    fn judge(&self, input: &str, cx: &Judging) -> Judged {
        let read = match read_matrix(input, cx, self) {
            Ok(r) => r,
            Err(j) => return *j,
        };
        let entries = read.entries;
        let parsed = read.shown;
        let n = entries.len();
        let got = evaluate(&entries, cx.points);
        let mut want = components(cx.references, n);
        let per_point: Vec<Vec<f64>> = (0..cx.points.len()).map(|i| (0..n).map(|c| got[c][i]).collect()).collect();
        if self.compare == Compare::UpToFactor {
            // Scale the reference at each point by the factor its largest entry suggests.
            for i in 0..cx.points.len() {
                let big = (0..n).max_by(|&a, &b| want[a][i].abs().total_cmp(&want[b][i].abs())).unwrap_or(0);
                let c = got[big][i] / want[big][i];
                if c.is_finite() && c != 0.0 {
                    for w in &mut want {
                        w[i] *= c;
                    }
                }
            }
        }
        let points = cx.points.len();
        let entry_ok = |c: usize| (0..points).all(|i| close(got[c][i], want[c][i], cx.tolerance));
        let wrong: Vec<usize> = (0..n).filter(|&c| !entry_ok(c)).collect();
        let done = |j: Judged| j.with_parsed(parsed.clone()).with_got(per_point.clone()).with_formulas(entries.clone());
        if wrong.is_empty() {
            return done(Judged::scored(1.0, Message::words("Correct.")));
        }
        let score = partial_credit(&got, &want, &wrong, cx);
        let name = |c: usize| format!("({}, {})", c / self.cols + 1, c % self.cols + 1);
        // Entry by entry: what is said where the patterns below are withheld, too.
        let first = wrong[0];
        let i = (0..points).find(|&i| !close(got[first][i], want[first][i], cx.tolerance)).unwrap_or(0);
        let (yours, correct) = shown_pair(cx, got[first][i], want[first][i]);
        let right = n - wrong.len();
        let mut msg = Message::words(format!(
            "{right} of {n} entries {} right. Entry {} is wrong{}",
            if right == 1 { "is" } else { "are" },
            name(first),
            at_point(cx, &cx.points[i])
        ))
        .and_value(format!(": yours is {yours}, the correct one {correct}"))
        .and_words(".");
        if wrong.len() > 1 {
            msg = msg.and_words(format!(
                " Also wrong: {}.",
                wrong[1..].iter().map(|&c| name(c)).collect::<Vec<_>>().join(", ")
            ));
        }
        let entry_values = format!(
            " (entry {}{}: yours is {yours}, the correct one {correct})",
            name(first),
            at_point(cx, &cx.points[i])
        );
        let slip = |words: String| {
            done(Judged::scored(
                score,
                Message::slip(Message::words(words).and_value(entry_values.clone()), msg.clone()),
            ))
        };
        // Patterns over the whole matrix first: a sign, a factor, a transpose, an inverse.
        let flat = |v: &[Vec<f64>]| v.iter().flat_map(|x| x.iter().copied()).collect::<Vec<f64>>();
        match diagnose(&flat(&got), &flat(&want), cx.tolerance) {
            Diagnosis::Sign => {
                return slip(
                    "The sign of the whole matrix is wrong: every entry is the negative of the correct one.".into(),
                );
            }
            Diagnosis::Factor(f) => return slip(capitalize(&format!("{} (every entry).", factor_message(f)))),
            _ => {}
        }
        if self.rows == self.cols {
            let t = |c: usize| (c % self.cols) * self.cols + c / self.cols;
            let transposed = (0..n).all(|c| (0..points).all(|i| close(got[c][i], want[t(c)][i], cx.tolerance)));
            if transposed {
                return slip("You gave the transpose of the correct matrix: rows and columns are swapped.".into());
            }
            if (0..n).all(|c| (0..points).all(|i| close(-got[c][i], want[t(c)][i], cx.tolerance))) {
                return slip("You gave minus the transpose of the correct matrix.".into());
            }
            if is_inverse(&got, &want, self.rows, cx) {
                return slip(
                    "You gave the inverse of the correct matrix: yours times the correct one is the identity.".into(),
                );
            }
        }
        let symmetric_reference = self.rows == self.cols
            && (0..n).all(|c| {
                let t = (c % self.cols) * self.cols + c / self.cols;
                (0..points).all(|i| close(want[c][i], want[t][i], cx.tolerance))
            });
        let symmetric_answer = (0..n).all(|c| {
            let t = (c % self.cols) * self.cols + c / self.cols;
            (0..points).all(|i| close(got[c][i], got[t][i], cx.tolerance))
        });
        if symmetric_reference && !symmetric_answer {
            msg = msg.and_words(" The correct matrix is symmetric; yours is not.");
        }
        done(Judged::scored(score, msg))
    }
}

/// Partial credit for a wrong matrix: the share of right entries among those that are not
/// zero in the correct matrix or in the answer (at some point). Zeros the two share earn
/// nothing, so −R for a rotation, whose zeros all match, earns no credit; a wrong entry is
/// always counted, so a matrix with a wrong entry never scores 1.
fn partial_credit(got: &[Vec<f64>], want: &[Vec<f64>], wrong: &[usize], cx: &Judging) -> f64 {
    let zero = |x: f64| x.abs() <= cx.tolerance.abs.max(1e-12 * cx.scale());
    let counted: Vec<usize> = (0..got.len())
        .filter(|&c| wrong.contains(&c) || !(got[c].iter().all(|&x| zero(x)) && want[c].iter().all(|&x| zero(x))))
        .collect();
    if counted.is_empty() {
        return 0.0;
    }
    let right = counted.iter().filter(|c| !wrong.contains(c)).count();
    right as f64 / counted.len() as f64
}

/// Whether the answer is the inverse of the reference at every point: their product is the
/// identity (to the tolerance, against the size of the products' terms).
fn is_inverse(got: &[Vec<f64>], want: &[Vec<f64>], n: usize, cx: &Judging) -> bool {
    (0..cx.points.len()).all(|p| {
        (0..n).all(|r| {
            (0..n).all(|c| {
                let terms = (0..n).map(|k| got[r * n + k][p] * want[k * n + c][p]);
                let (sum, size) = terms.fold((0.0, 0.0), |(s, m), x: f64| (s + x, m + x.abs()));
                let target = if r == c { 1.0 } else { 0.0 };
                sum.is_finite() && (sum - target).abs() <= 1e-9 + 1e-6 * size.max(1.0)
            })
        })
    })
}

/// A matrix as read: its entries row by row, and how it was read.
struct Read {
    entries: Vec<Expr>,
    shown: String,
}

/// Reads one matrix literal into its entries (rows × cols formulas).
fn read_literal(text: &str, cx: &Judging, spec: &Spec) -> Result<Vec<Expr>, Box<Judged>> {
    let (rows_wanted, cols) = (spec.rows, spec.cols);
    let rows =
        split_rows(text).map_err(|msg| Box::new(Judged::invalid(format!("could not read the matrix: {msg}"))))?;
    if rows.len() != rows_wanted {
        return Err(Box::new(Judged::invalid(format!(
            "expected {rows_wanted} rows, got {}: {}",
            rows.len(),
            spec.describe()
        ))));
    }
    let mut entries: Vec<Expr> = Vec::new();
    for (k, row) in rows.iter().enumerate() {
        match parse_list(row, cx.scope) {
            Ok(r) if r.len() == cols => entries.extend(r),
            Ok(r) => {
                return Err(Box::new(Judged::invalid(format!("row {} has {} entries, not {cols}", k + 1, r.len()))));
            }
            Err(e) => {
                let mut j = Judged::parse_failed(row, &e);
                j.feedback = j.feedback.prefixed(format!("row {}: ", k + 1));
                return Err(Box::new(j));
            }
        }
    }
    Ok(entries)
}

/// `[[a, b], [c, d]]` for entries row by row.
fn printed(entries: &[Expr], cols: usize) -> String {
    format!(
        "[{}]",
        entries
            .chunks(cols.max(1))
            .map(|r| format!("[{}]", r.iter().map(std::string::ToString::to_string).collect::<Vec<_>>().join(", ")))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// Reads the answer: one matrix, or a sum of matrices each with an optional scalar factor
/// in front of it (or after it, `/ 2` or `* m`), as the notes write them: `m l^2 [[2, 1],
/// [1, 1]]`, `[[1, 0], [0, 1]] + a [[0, 1], [1, 0]]`, `-[[…]]`.
fn read_matrix(input: &str, cx: &Judging, spec: &Spec) -> Result<Read, Box<Judged>> {
    let (rows, cols) = (spec.rows, spec.cols);
    let s = input.trim();
    let groups = bracket_groups(s);
    let whole = groups.len() == 1 && groups[0] == (0, s.len());
    if groups.is_empty() || whole {
        let entries = read_literal(s, cx, spec)?;
        let shown = printed(&entries, cols);
        return Ok(Read { entries, shown });
    }
    let mut terms: Vec<Term> = Vec::new();
    let mut shown_terms: Vec<String> = Vec::new();
    for (sign, term) in split_terms(s) {
        let g = bracket_groups(term);
        let [(a, b)] = g[..] else {
            return Err(Box::new(Judged::invalid(format!(
                "could not read the matrix: each term of a sum of matrices is one matrix in brackets, with a factor in front if you like (2 [[a, b], [c, d]]); '{}' is not",
                crate::text::clean(term.trim())
            ))));
        };
        let scalar = |text: &str, what: &str| -> Result<Expr, Box<Judged>> {
            parse_formula(text, cx.scope).map_err(|e| {
                let mut j = Judged::parse_failed(text, &e);
                j.feedback = j.feedback.prefixed(format!("the factor {what} the matrix: "));
                Box::new(j)
            })
        };
        let before = term[..a].trim().trim_end_matches(['*', '×', '·']).trim();
        let after = term[b..].trim();
        let prefix = if before.is_empty() { None } else { Some(scalar(before, "before")?) };
        let suffix = if after.is_empty() {
            None
        } else if let Some(d) = after.strip_prefix('/') {
            Some((true, scalar(d.trim(), "after")?))
        } else {
            Some((false, scalar(after.trim_start_matches(['*', '×', '·']).trim(), "after")?))
        };
        let entries = read_literal(&term[a..b], cx, spec)?;
        let mut text = String::new();
        if let Some(p) = &prefix {
            text.push_str(&format!("({p}) "));
        }
        text.push_str(&printed(&entries, cols));
        if let Some((div, e)) = &suffix {
            text.push_str(&format!(" {} ({e})", if *div { "/" } else { "*" }));
        }
        shown_terms.push(match (shown_terms.is_empty(), sign > 0.0) {
            (true, true) => text,
            (true, false) => format!("-{text}"),
            (false, plus) => format!("{} {text}", if plus { "+" } else { "-" }),
        });
        terms.push((sign, prefix, entries, suffix));
    }
    let names = cx.scope.names().to_vec();
    let entries = (0..rows * cols)
        .map(|c| {
            let mut nodes: Vec<Node> = Vec::new();
            let mut total: Option<NodeId> = None;
            for (sign, prefix, entries, suffix) in &terms {
                let mut x = append(&mut nodes, &entries[c]);
                if let Some(p) = prefix {
                    let p = append(&mut nodes, p);
                    nodes.push(Node::Mul(p, x));
                    x = nodes.len() - 1;
                }
                if let Some((div, e)) = suffix {
                    let e = append(&mut nodes, e);
                    nodes.push(if *div { Node::Div(x, e) } else { Node::Mul(x, e) });
                    x = nodes.len() - 1;
                }
                total = Some(match (total, *sign < 0.0) {
                    (None, false) => x,
                    (None, true) => {
                        nodes.push(Node::Neg(x));
                        nodes.len() - 1
                    }
                    (Some(t), neg) => {
                        nodes.push(if neg { Node::Sub(t, x) } else { Node::Add(t, x) });
                        nodes.len() - 1
                    }
                });
            }
            Expr::new(nodes, names.clone())
        })
        .collect();
    Ok(Read { entries, shown: shown_terms.join(" ") })
}

/// One term of a sum of matrices: its sign, the factor in front, the entries, and the
/// factor after (`true`: divided by it).
type Term = (f64, Option<Expr>, Vec<Expr>, Option<(bool, Expr)>);

/// Copies `e`'s nodes onto `nodes`, returning the new id of its root.
fn append(nodes: &mut Vec<Node>, e: &Expr) -> NodeId {
    let offset = nodes.len();
    nodes.extend(e.nodes.iter().map(|n| n.with_children(|x| x + offset)));
    nodes.len() - 1
}

/// The byte spans of the bracketed groups `[ … ]` at the top level of `s` (outside any
/// parentheses); an unclosed one runs to the end.
fn bracket_groups(s: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let (mut depth, mut start) = (0i32, None);
    for (i, c) in s.char_indices() {
        match c {
            '[' => {
                if depth == 0 {
                    start = Some(i);
                }
                depth += 1;
            }
            ']' => {
                depth -= 1;
                if depth == 0
                    && let Some(a) = start.take()
                {
                    out.push((a, i + 1));
                }
            }
            '(' | '{' => depth += 1,
            ')' | '}' => depth -= 1,
            _ => {}
        }
    }
    if let Some(a) = start {
        out.push((a, s.len()));
    }
    out
}

/// The terms of a top-level sum, each with its sign: `A - 2 B` gives `[(1, "A"), (-1, " 2 B")]`.
/// A `+` or `-` after an operator, an opening bracket or a number's `e` is a sign, not a split.
fn split_terms(s: &str) -> Vec<(f64, &str)> {
    let mut out = Vec::new();
    let (mut depth, mut start, mut sign) = (0i32, 0usize, 1.0);
    let mut prev: Option<char> = None;
    let mut prev2: Option<char> = None;
    for (i, c) in s.char_indices() {
        match c {
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth -= 1,
            '+' | '-' | '−' if depth == 0 => {
                let exponent = matches!(prev, Some('e' | 'E')) && prev2.is_some_and(|d| d.is_ascii_digit() || d == '.');
                let unary = matches!(prev, None | Some('*' | '/' | '^' | '×' | '·' | '+' | '-' | '−'));
                if unary && s[start..i].trim().is_empty() {
                    if c != '+' {
                        sign = -sign;
                    }
                    start = i + c.len_utf8();
                } else if !unary && !exponent {
                    out.push((sign, &s[start..i]));
                    sign = if c == '+' { 1.0 } else { -1.0 };
                    start = i + c.len_utf8();
                    prev2 = prev;
                    prev = Some(c);
                    continue;
                }
            }
            _ => {}
        }
        if !c.is_whitespace() {
            prev2 = prev;
            prev = Some(c);
        }
    }
    out.push((sign, &s[start..]));
    out
}

#[cfg(test)]
mod tests {
    use super::split_rows;

    #[test]
    fn rows_are_split_in_every_spelling() {
        assert_eq!(split_rows("[[a, b], [c, d]]").unwrap(), vec!["[a, b]", "[c, d]"]);
        assert_eq!(split_rows("[a, b; c, d]").unwrap(), vec!["a, b", "c, d"]);
        assert_eq!(split_rows("a, f(b, c); d, e").unwrap(), vec!["a, f(b, c)", "d, e"]);
        assert!(split_rows("a, b, c, d").is_err());
        assert!(split_rows("[[a, b], c]").is_err());
    }

    #[test]
    fn sums_of_matrices_split_into_signed_terms() {
        use super::{bracket_groups, split_terms};
        let t = |s: &str| split_terms(s).into_iter().map(|(k, x)| (k, x.trim().to_string())).collect::<Vec<_>>();
        assert_eq!(t("[[1]] + a [[2]]"), vec![(1.0, "[[1]]".into()), (1.0, "a [[2]]".into())]);
        assert_eq!(t("-[[1]]"), vec![(-1.0, "[[1]]".into())]);
        assert_eq!(t("− 2 [[1]] - (a - b) [[2]]"), vec![(-1.0, "2 [[1]]".into()), (-1.0, "(a - b) [[2]]".into())]);
        assert_eq!(t("1e-3 [[1, -2]]"), vec![(1.0, "1e-3 [[1, -2]]".into())]);
        assert_eq!(t("2 * -1 [[1]]"), vec![(1.0, "2 * -1 [[1]]".into())]);
        assert_eq!(bracket_groups("m [[1, 2], [3, 4]] + [x]"), vec![(2, 18), (21, 24)]);
        assert_eq!(bracket_groups("f([a]) [b"), vec![(7, 9)]);
    }
}
