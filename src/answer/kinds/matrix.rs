//! A matrix (mass and stiffness matrices, inertia tensors, rotations), entry by entry or up
//! to a common factor, with feedback that names the entries.

use crate::answer::feedback::{Diagnosis, diagnose, factor_message};
use crate::answer::values::{at_point, capitalize, components, evaluate};
use crate::answer::{Judged, Judging, Kind, Message, SpecContext};
use crate::expr::{Expr, parse_list};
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
        let rows = match split_rows(input) {
            Ok(r) => r,
            Err(msg) => return Judged::invalid(format!("could not read the matrix: {msg}")),
        };
        if rows.len() != self.rows {
            return Judged::invalid(format!("expected {} rows, got {}: {}", self.rows, rows.len(), self.describe()));
        }
        let mut entries: Vec<Expr> = Vec::new();
        for (k, row) in rows.iter().enumerate() {
            match parse_list(row, cx.scope) {
                Ok(r) if r.len() == self.cols => entries.extend(r),
                Ok(r) => {
                    return Judged::invalid(format!("row {} has {} entries, not {}", k + 1, r.len(), self.cols));
                }
                Err(e) => {
                    let mut j = Judged::parse_failed(row, &e);
                    j.feedback = j.feedback.prefixed(format!("row {}: ", k + 1));
                    return j;
                }
            }
        }
        let parsed = format!(
            "[{}]",
            entries
                .chunks(self.cols)
                .map(|r| format!("[{}]", r.iter().map(std::string::ToString::to_string).collect::<Vec<_>>().join(", ")))
                .collect::<Vec<_>>()
                .join(", ")
        );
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
        let entry_ok = |c: usize| (0..cx.points.len()).all(|i| close(got[c][i], want[c][i], cx.tolerance));
        let wrong: Vec<usize> = (0..n).filter(|&c| !entry_ok(c)).collect();
        let done = |j: Judged| j.with_parsed(parsed.clone()).with_got(per_point.clone());
        if wrong.is_empty() {
            return done(Judged::scored(1.0, Message::words("Correct.")));
        }
        let name = |c: usize| format!("({}, {})", c / self.cols + 1, c % self.cols + 1);
        // Entry by entry: what is said where the patterns below are withheld, too.
        let first = wrong[0];
        let i = (0..cx.points.len()).find(|&i| !close(got[first][i], want[first][i], cx.tolerance)).unwrap_or(0);
        let right = n - wrong.len();
        let mut msg = Message::words(format!(
            "{right} of {n} entries {} right. Entry {} is wrong{}",
            if right == 1 { "is" } else { "are" },
            name(first),
            at_point(cx, &cx.points[i])
        ))
        .and_value(format!(": yours is {}, the correct one {}", cx.shown(got[first][i]), cx.shown(want[first][i])))
        .and_words(".");
        if wrong.len() > 1 {
            msg = msg.and_words(format!(
                " Also wrong: {}.",
                wrong[1..].iter().map(|&c| name(c)).collect::<Vec<_>>().join(", ")
            ));
        }
        let entry_values = || {
            format!(
                " (entry {}{}: yours is {}, the correct one {})",
                name(first),
                at_point(cx, &cx.points[i]),
                cx.shown(got[first][i]),
                cx.shown(want[first][i])
            )
        };
        // Patterns over the whole matrix first: a factor, a transpose.
        let flat = |v: &[Vec<f64>]| v.iter().flat_map(|x| x.iter().copied()).collect::<Vec<f64>>();
        if let Diagnosis::Factor(f) = diagnose(&flat(&got), &flat(&want), cx.tolerance) {
            let named =
                Message::words(capitalize(&format!("{} (every entry).", factor_message(f)))).and_value(entry_values());
            return done(Judged::scored(right as f64 / n as f64, Message::slip(named, msg)));
        }
        if self.rows == self.cols {
            let t = |c: usize| (c % self.cols) * self.cols + c / self.cols;
            let transposed =
                (0..n).all(|c| (0..cx.points.len()).all(|i| close(got[c][i], want[t(c)][i], cx.tolerance)));
            if transposed {
                let named =
                    Message::words("You gave the transpose of the correct matrix: rows and columns are swapped.")
                        .and_value(entry_values());
                return done(Judged::scored(right as f64 / n as f64, Message::slip(named, msg)));
            }
        }
        let symmetric_reference = self.rows == self.cols
            && (0..n).all(|c| {
                let t = (c % self.cols) * self.cols + c / self.cols;
                (0..cx.points.len()).all(|i| close(want[c][i], want[t][i], cx.tolerance))
            });
        let symmetric_answer = (0..n).all(|c| {
            let t = (c % self.cols) * self.cols + c / self.cols;
            (0..cx.points.len()).all(|i| close(got[c][i], got[t][i], cx.tolerance))
        });
        if symmetric_reference && !symmetric_answer {
            msg = msg.and_words(" The correct matrix is symmetric; yours is not.");
        }
        done(Judged::scored((n - wrong.len()) as f64 / n as f64, msg))
    }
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
}
