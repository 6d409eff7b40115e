//! Index expressions: sums of products of δ and ε with numeric coefficients, under the
//! summation convention (an index repeated in a term is summed over 1..3).
//!
//! A parsed expression is expanded into monomials; each monomial's indices are classified
//! as free (once) or dummy (twice). Every term must carry the same free indices. Then the
//! expression is evaluated for any assignment of the free indices by summing each monomial
//! over its dummies.

use super::expr::{Expr, Index, Node};
use crate::physics::tensor;
use std::collections::BTreeMap;

/// Expansion limits: answers to these exercises have a handful of terms.
const MAX_MONOMIALS: usize = 512;
const MAX_DUMMIES: usize = 6;
const MAX_FREE: usize = 4;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Atom {
    Delta(Index, Index),
    Eps(Index, Index, Index),
}

#[derive(Debug, Clone, PartialEq)]
struct Monomial {
    coef: f64,
    atoms: Vec<Atom>,
}

/// An index position in a compiled term: a slot in the assignment array, or a fixed value.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Pos {
    Slot(usize),
    Fixed(usize),
}

/// A monomial with its indices resolved to slots: free indices first, then its dummies.
#[derive(Debug, Clone, PartialEq)]
struct Term {
    coef: f64,
    deltas: Vec<[Pos; 2]>,
    epsilons: Vec<[Pos; 3]>,
    dummies: usize,
}

/// An index expression ready to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub struct IndexForm {
    terms: Vec<Term>,
    /// The free indices, sorted.
    pub free: Vec<char>,
}

/// Why an index expression is not a well-formed tensor expression.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IndexError {
    #[error("{0}")]
    NotPolynomial(String),
    #[error("the index {0} appears {1} times in one term; an index may appear once (free) or twice (summed)")]
    TooManyRepeats(char, usize),
    #[error("the terms have different free indices ({0} and {1}); every term must carry the same ones")]
    MixedFree(String, String),
    #[error("the expression is too large to expand (over {MAX_MONOMIALS} terms or {MAX_DUMMIES} summed indices)")]
    TooLarge,
}

fn names(ix: &[char]) -> String {
    if ix.is_empty() { "none".into() } else { ix.iter().map(char::to_string).collect::<Vec<_>>().join(",") }
}

fn product(a: &[Monomial], b: &[Monomial]) -> Result<Vec<Monomial>, IndexError> {
    if a.len() * b.len() > MAX_MONOMIALS {
        return Err(IndexError::TooLarge);
    }
    let mut out = Vec::with_capacity(a.len() * b.len());
    for x in a {
        for y in b {
            let mut atoms = x.atoms.clone();
            atoms.extend_from_slice(&y.atoms);
            out.push(Monomial { coef: x.coef * y.coef, atoms });
        }
    }
    Ok(out)
}

fn constant_of(p: &[Monomial]) -> Option<f64> {
    match p {
        [] => Some(0.0),
        [m] if m.atoms.is_empty() => Some(m.coef),
        _ => None,
    }
}

fn expand(e: &Expr) -> Result<Vec<Monomial>, IndexError> {
    let mut polys: Vec<Vec<Monomial>> = Vec::with_capacity(e.nodes.len());
    let konst = |c: f64| vec![Monomial { coef: c, atoms: vec![] }];
    for (i, node) in e.nodes.iter().enumerate() {
        let p = match *node {
            Node::Num(c) => konst(c),
            Node::Const(c) => konst(c.value()),
            Node::Var(_) => return Err(IndexError::NotPolynomial("variables have no place in an index answer".into())),
            Node::Delta(a, b) => vec![Monomial { coef: 1.0, atoms: vec![Atom::Delta(a, b)] }],
            Node::Eps(a, b, c) => vec![Monomial { coef: 1.0, atoms: vec![Atom::Eps(a, b, c)] }],
            Node::Neg(a) => polys[a].iter().map(|m| Monomial { coef: -m.coef, ..m.clone() }).collect(),
            Node::Add(a, b) | Node::Sub(a, b) => {
                let sign = if matches!(node, Node::Sub(..)) { -1.0 } else { 1.0 };
                let mut p = polys[a].clone();
                p.extend(polys[b].iter().map(|m| Monomial { coef: sign * m.coef, ..m.clone() }));
                if p.len() > MAX_MONOMIALS {
                    return Err(IndexError::TooLarge);
                }
                p
            }
            Node::Mul(a, b) => product(&polys[a], &polys[b])?,
            Node::Div(a, b) => match constant_of(&polys[b]) {
                Some(c) => polys[a].iter().map(|m| Monomial { coef: m.coef / c, ..m.clone() }).collect(),
                None => return Err(IndexError::NotPolynomial("division by δ or ε is not a tensor expression".into())),
            },
            Node::Pow(a, b) => {
                let Some(n) = constant_of(&polys[b]) else {
                    return Err(IndexError::NotPolynomial("an exponent must be a number".into()));
                };
                if let Some(c) = constant_of(&polys[a]) {
                    konst(c.powf(n))
                } else if n == n.round() && (1.0..=4.0).contains(&n) {
                    let mut acc = polys[a].clone();
                    for _ in 1..(n as usize) {
                        acc = product(&acc, &polys[a])?;
                    }
                    acc
                } else {
                    return Err(IndexError::NotPolynomial("δ or ε may only be raised to a power 1 to 4".into()));
                }
            }
            Node::Call(f, a) => match constant_of(&polys[a]) {
                Some(c) => {
                    let single = Expr::new(vec![Node::Num(c), Node::Call(f, 0)], vec![]);
                    konst(single.eval(&[] as &[f64]))
                }
                None => {
                    return Err(IndexError::NotPolynomial(format!(
                        "{}( ) of δ or ε is not a tensor expression",
                        f.name()
                    )));
                }
            },
        };
        debug_assert_eq!(polys.len(), i);
        polys.push(p);
    }
    Ok(polys.pop().unwrap_or_default())
}

impl IndexForm {
    /// Expands and checks an index expression.
    pub fn new(e: &Expr) -> Result<Self, IndexError> {
        let monomials: Vec<Monomial> = expand(e)?.into_iter().filter(|m| m.coef != 0.0).collect();
        let mut terms = Vec::new();
        let mut free: Option<Vec<char>> = None;
        for m in monomials {
            let mut count: BTreeMap<char, usize> = BTreeMap::new();
            for atom in &m.atoms {
                let ix: &[Index] = match atom {
                    Atom::Delta(a, b) => &[*a, *b],
                    Atom::Eps(a, b, c) => &[*a, *b, *c],
                };
                for i in ix {
                    if let Index::Name(c) = i {
                        *count.entry(*c).or_default() += 1;
                    }
                }
            }
            if let Some((c, n)) = count.iter().find(|(_, n)| **n > 2) {
                return Err(IndexError::TooManyRepeats(*c, *n));
            }
            let f: Vec<char> = count.iter().filter(|(_, n)| **n == 1).map(|(c, _)| *c).collect();
            let d: Vec<char> = count.iter().filter(|(_, n)| **n == 2).map(|(c, _)| *c).collect();
            if d.len() > MAX_DUMMIES || f.len() + d.len() > MAX_FREE + MAX_DUMMIES {
                return Err(IndexError::TooLarge);
            }
            match &free {
                Some(prev) if *prev != f => return Err(IndexError::MixedFree(names(prev), names(&f))),
                _ => free = Some(f.clone()),
            }
            // Resolve letters to slots: free indices (sorted) first, then this term's dummies.
            let pos = |i: &Index| match i {
                Index::Fixed(n) => Pos::Fixed(usize::from(*n)),
                Index::Name(c) => Pos::Slot(
                    f.iter()
                        .position(|x| x == c)
                        .unwrap_or_else(|| f.len() + d.iter().position(|x| x == c).unwrap_or(0)),
                ),
            };
            let mut term = Term { coef: m.coef, deltas: Vec::new(), epsilons: Vec::new(), dummies: d.len() };
            for atom in &m.atoms {
                match atom {
                    Atom::Delta(a, b) => term.deltas.push([pos(a), pos(b)]),
                    Atom::Eps(a, b, c) => term.epsilons.push([pos(a), pos(b), pos(c)]),
                }
            }
            terms.push(term);
        }
        Ok(Self { terms, free: free.unwrap_or_default() })
    }

    /// The value for an assignment of the free indices (`values[i]` for `self.free[i]`).
    pub fn eval(&self, values: &[usize]) -> f64 {
        let nf = self.free.len();
        let mut slots = [1usize; MAX_FREE + MAX_DUMMIES];
        slots[..nf].copy_from_slice(&values[..nf]);
        let mut total = 0.0;
        for t in &self.terms {
            slots[nf..nf + t.dummies].fill(1);
            loop {
                let get = |p: Pos| match p {
                    Pos::Slot(i) => slots[i],
                    Pos::Fixed(n) => n,
                };
                let mut prod = t.coef;
                for [a, b] in &t.deltas {
                    prod *= tensor::delta(get(*a), get(*b));
                }
                if prod != 0.0 {
                    for [a, b, c] in &t.epsilons {
                        prod *= tensor::eps(get(*a), get(*b), get(*c));
                    }
                }
                total += prod;
                if !tensor::next_assignment(&mut slots[nf..nf + t.dummies]) {
                    break;
                }
            }
        }
        total
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::answer::expr::parse_index;

    fn form(s: &str) -> Result<IndexForm, IndexError> {
        IndexForm::new(&parse_index(s).unwrap())
    }

    #[test]
    fn the_contraction_identities_evaluate_correctly() {
        let lhs = form("eps(i,j,k) eps(i,l,m)").unwrap();
        let rhs = form("delta(j,l)delta(k,m) - delta(j,m)delta(k,l)").unwrap();
        assert_eq!(lhs.free, vec!['j', 'k', 'l', 'm']);
        assert_eq!(rhs.free, vec!['j', 'k', 'l', 'm']);
        tensor::for_each_assignment(4, |a| assert_eq!(lhs.eval(a), rhs.eval(a)));
        let two = form("eps(i,j,k) eps(i,j,m)").unwrap();
        tensor::for_each_assignment(2, |a| assert_eq!(two.eval(a), 2.0 * tensor::delta(a[0], a[1])));
        assert_eq!(form("eps(i,j,k)^2").unwrap().eval(&[]), 6.0);
        assert_eq!(form("delta(i,i)").unwrap().eval(&[]), 3.0);
        assert_eq!(form("2 delta(k,m)").unwrap().eval(&[1, 1]), 2.0);
        assert_eq!(form("(delta(k,m) + delta(k,m))/2").unwrap().eval(&[2, 2]), 1.0);
        assert_eq!(form("eps(1,2,3) + delta(1,1)").unwrap().eval(&[]), 2.0);
        assert_eq!(form("δ_jk").unwrap().eval(&[3, 3]), 1.0);
    }

    #[test]
    fn ill_formed_expressions_are_explained() {
        assert!(matches!(form("delta(i,i) delta(i,j)"), Err(IndexError::TooManyRepeats('i', 3))));
        assert!(matches!(form("delta(j,k) + delta(j,l)"), Err(IndexError::MixedFree(..))));
        assert!(matches!(form("delta(j,k) + 1"), Err(IndexError::MixedFree(..))));
        assert!(matches!(form("1/delta(j,k)"), Err(IndexError::NotPolynomial(_))));
        assert!(matches!(form("sqrt(delta(j,k))"), Err(IndexError::NotPolynomial(_))));
        let big = ["(delta(a,b)+delta(c,d))"; 12].join("*");
        assert!(matches!(form(&big), Err(IndexError::TooLarge)));
    }
}
