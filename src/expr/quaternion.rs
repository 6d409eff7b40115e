//! A quaternion typed as `a + b i + c j + d k`, read as its four components (real, i, j, k)
//! for answers that are a list of four: the notes write quaternions this way.

use super::{Expr, Node, NodeId, ParseError, Scope, parse_formula};

/// The unit names, in component order after the real part.
const UNITS: [&str; 3] = ["i", "j", "k"];

/// The four components of `src` read as a quaternion, when it is one: it names one of
/// `i`, `j`, `k` (which the scope does not know as variables) and is a single formula, not
/// a list. `None` otherwise, so the caller reads the answer as a plain list.
pub fn parse_quaternion(src: &str, scope: &Scope) -> Option<Result<Vec<Expr>, ParseError>> {
    let names = super::identifiers(src).ok()?;
    let units: Vec<&str> = UNITS.iter().copied().filter(|u| names.iter().any(|n| n == u) && !scope.knows(u)).collect();
    if units.is_empty() || super::lexer::lex(src).ok()?.iter().any(|t| t.tok == super::lexer::Tok::Comma) {
        return None;
    }
    let n = scope.len();
    let extended = scope.with_extra(&units);
    let slot = |u: &str| units.iter().position(|x| *x == u).map(|p| n + p);
    Some(components(src, scope, &extended, slot))
}

fn components(
    src: &str,
    scope: &Scope,
    extended: &Scope,
    slot: impl Fn(&str) -> Option<usize>,
) -> Result<Vec<Expr>, ParseError> {
    let e = parse_formula(src, extended)?;
    let whole = super::Span::new(0, src.chars().count());
    let unit_of = |id: NodeId| match e.nodes[id] {
        Node::Var(s) => UNITS.iter().position(|u| slot(u) == Some(s)),
        _ => None,
    };
    // Per component, the signed terms as text (each printed with its unit set to 1).
    let mut parts: [Vec<String>; 4] = Default::default();
    for (sign, term) in e.top_level_terms() {
        let found: Vec<NodeId> = (0..=term).filter(|&id| unit_of(id).is_some() && reaches(&e, term, id)).collect();
        let component = match found.as_slice() {
            [] => 0,
            [u] if straight(&e, term, *u) => 1 + unit_of(*u).unwrap_or(0),
            _ => {
                return Err(ParseError::new(
                    "a quaternion is written a + b i + c j + d k: each term a number (or formula) times at most one of i, j, k; multiply out products of units first",
                    whole,
                ));
            }
        };
        let mut nodes = e.nodes.clone();
        if let [u] = found.as_slice() {
            drop_unit(&mut nodes, term, *u);
        }
        let text = Expr::new(nodes, e.var_names.clone()).subtree(term).to_string();
        // A term is a product, quotient, power or atom, so a bare sign before it is safe.
        let part = &mut parts[component];
        part.push(match (sign < 0.0, part.is_empty()) {
            (true, true) => format!("-{text}"),
            (true, false) => format!(" - {text}"),
            (false, true) => text,
            (false, false) => format!(" + {text}"),
        });
    }
    parts
        .iter()
        .map(|p| {
            let text = if p.is_empty() { "0".to_string() } else { p.concat() };
            parse_formula(&text, scope)
        })
        .collect()
}

/// Removes the unit at `unit` from the term at `root`: `7 i` becomes `7`, `i/2` becomes
/// `1/2`, a lone `i` becomes `1`.
fn drop_unit(nodes: &mut [Node], root: NodeId, unit: NodeId) {
    let parent = (unit + 1..=root).find(|&p| match nodes[p] {
        Node::Mul(a, b) | Node::Div(a, b) => a == unit || b == unit,
        Node::Neg(a) => a == unit,
        _ => false,
    });
    match parent.map(|p| (p, nodes[p].clone())) {
        // The other factor takes the product's place (its children come before it).
        Some((p, Node::Mul(a, b))) => nodes[p] = nodes[if a == unit { b } else { a }].clone(),
        _ => nodes[unit] = Node::Num(1.0),
    }
}

/// Whether node `id` is inside the subtree rooted at `root`.
fn reaches(e: &Expr, root: NodeId, id: NodeId) -> bool {
    if root == id {
        return true;
    }
    match e.nodes[root] {
        Node::Neg(a) | Node::Call(_, a) => reaches(e, a, id),
        Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) | Node::Pow(a, b) => {
            reaches(e, a, id) || reaches(e, b, id)
        }
        _ => false,
    }
}

/// Whether the unit at `id` is a plain factor of the term at `root`: reached through
/// products, numerators and negations only (`3 i`, `i/2`, `-(2 i)`), not `i^2` or `sin(i)`.
fn straight(e: &Expr, root: NodeId, id: NodeId) -> bool {
    if root == id {
        return true;
    }
    match e.nodes[root] {
        Node::Mul(a, _) if reaches(e, a, id) => straight(e, a, id),
        Node::Mul(_, b) => straight(e, b, id),
        Node::Div(a, _) if reaches(e, a, id) => straight(e, a, id),
        Node::Neg(a) => straight(e, a, id),
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(src: &str) -> Option<Result<Vec<f64>, String>> {
        let scope = Scope::new([("a", &[][..])]);
        parse_quaternion(src, &scope)
            .map(|r| r.map(|v| v.iter().map(|e| e.eval(&[2.0])).collect()).map_err(|e| e.message))
    }

    #[test]
    fn quaternions_are_read_as_four_components() {
        assert_eq!(read("5 + 7i - 3j + k"), Some(Ok(vec![5.0, 7.0, -3.0, 1.0])));
        assert_eq!(read("-1 + 4 i + 7 j - 2 k"), Some(Ok(vec![-1.0, 4.0, 7.0, -2.0])));
        assert_eq!(read("a k - i/2 + 3 - (2 j)"), Some(Ok(vec![3.0, -0.5, -2.0, 2.0])));
        assert_eq!(read("i + i"), Some(Ok(vec![0.0, 2.0, 0.0, 0.0])));
        assert_eq!(read("2*3 + a^2 j"), Some(Ok(vec![6.0, 0.0, 4.0, 0.0])));
        // Not a quaternion: a list, or no unit named.
        assert_eq!(read("1, 2, 3, 4"), None);
        assert_eq!(read("a + 1"), None);
        for bad in ["i j", "(1 + i)(1 + j)", "i^2", "sin(i)", "1/i"] {
            let r = read(bad);
            assert!(matches!(&r, Some(Err(m)) if m.contains("a + b i + c j + d k")), "{bad}: {r:?}");
        }
    }
}
