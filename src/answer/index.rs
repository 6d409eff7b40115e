//! Index expressions: sums of products of δ and ε with numeric coefficients, under the
//! summation convention (an index repeated in a term is summed over 1..3).
//!
//! A parsed expression is expanded into monomials; each monomial's indices are classified
//! as free (once) or dummy (twice). Every term must carry the same free indices. Then the
//! expression is evaluated for any assignment of the free indices by summing each monomial
//! over its dummies.
//!
//! # Bounded work
//!
//! Answers are untrusted, and powers and products multiply the size of an expansion, so the
//! work is budgeted before anything is allocated, not only the length of the text:
//!
//! - no intermediate polynomial has more than [`MAX_TERMS`] monomials;
//! - the expansion as a whole creates at most [`EXPANSION_BUDGET`] units, a unit being one
//!   monomial or one δ/ε factor in it (at most 32 bytes each), so the expansion of any
//!   answer holds less than 1 MiB;
//! - evaluating the result over every assignment of its free indices and of each term's
//!   summed indices takes at most [`EVAL_BUDGET`] factor evaluations. The factors of a term
//!   that share summed indices form a group, summed on its own; a group with `k` summed
//!   indices and `f` factors costs `3^k (f + 1)` per free assignment.
//!
//! Three exact simplifications keep realistic answers far below these limits: δ and ε with
//! only fixed indices (`δ_11`, `ε_123`) are numbers at once, like terms are merged (so
//! `(1+1)^4` is one term, not sixteen), and a δ with a summed index is contracted
//! (`δ_ab X_b = X_a`, `δ_aa = 3`), which removes that summation.

use crate::expr::{Expr, Index, Node};
use crate::physics::tensor;
use std::collections::BTreeMap;

/// Most monomials in any polynomial met while expanding.
pub const MAX_TERMS: usize = 512;
/// Most monomials plus δ/ε factors created over a whole expansion.
pub const EXPANSION_BUDGET: usize = 20_000;
/// Most factor evaluations an index answer may need over all its assignments.
pub const EVAL_BUDGET: usize = 200_000;
/// Most distinct letters (free and summed) in one term.
const MAX_LETTERS: usize = 64;

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Atom {
    Delta([Index; 2]),
    Eps([Index; 3]),
}

impl Atom {
    fn indices(&self) -> &[Index] {
        match self {
            Atom::Delta(ix) => ix,
            Atom::Eps(ix) => ix,
        }
    }

    fn indices_mut(&mut self) -> &mut [Index] {
        match self {
            Atom::Delta(ix) => ix,
            Atom::Eps(ix) => ix,
        }
    }

    /// The value when every index is fixed.
    fn fixed_value(&self) -> Option<f64> {
        let mut v = [0usize; 3];
        for (slot, i) in v.iter_mut().zip(self.indices()) {
            let Index::Fixed(n) = i else { return None };
            *slot = usize::from(*n);
        }
        Some(match self {
            Atom::Delta(_) => tensor::delta(v[0], v[1]),
            Atom::Eps(_) => tensor::eps(v[0], v[1], v[2]),
        })
    }
}

/// A coefficient times a product of δ and ε factors, kept sorted so like terms compare equal.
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

/// Factors of a term that share summed indices, summed together: a term's sum over its
/// dummies is the product of these sums, so independent contractions cost what each costs,
/// not the product of their costs.
#[derive(Debug, Clone, PartialEq)]
struct Group {
    deltas: Vec<[Pos; 2]>,
    epsilons: Vec<[Pos; 3]>,
    /// The assignment slots of this group's summed indices.
    dummies: std::ops::Range<usize>,
}

/// A monomial with its indices resolved to slots: free indices first, then the dummies of
/// each group in turn.
#[derive(Debug, Clone, PartialEq)]
struct Term {
    coef: f64,
    groups: Vec<Group>,
}

/// An index expression ready to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub struct IndexForm {
    terms: Vec<Term>,
    /// The free indices, sorted.
    pub free: Vec<char>,
    /// Units the expansion created (at most [`EXPANSION_BUDGET`]).
    pub expansion_units: usize,
    /// Factor evaluations one full evaluation over all free assignments takes (at most
    /// [`EVAL_BUDGET`]).
    pub eval_work: usize,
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
    #[error("this expression expands to more than {MAX_TERMS} terms; simplify it first")]
    TooManyTerms,
    #[error(
        "this expression needs more than {EVAL_BUDGET} evaluations to sum over its repeated indices; simplify it first (contract the δ's, drop factors that are 1)"
    )]
    TooMuchSumming,
}

fn names(ix: &[char]) -> String {
    if ix.is_empty() { "none".into() } else { ix.iter().map(char::to_string).collect::<Vec<_>>().join(",") }
}

/// The running cost of an expansion, charged before each allocation.
struct Budget {
    used: usize,
}

impl Budget {
    fn charge(&mut self, units: usize) -> Result<(), IndexError> {
        self.used = self.used.saturating_add(units);
        if self.used > EXPANSION_BUDGET { Err(IndexError::TooManyTerms) } else { Ok(()) }
    }
}

fn letter_counts(atoms: &[Atom]) -> BTreeMap<char, usize> {
    let mut count: BTreeMap<char, usize> = BTreeMap::new();
    for i in atoms.iter().flat_map(Atom::indices) {
        if let Index::Name(c) = i {
            *count.entry(*c).or_default() += 1;
        }
    }
    count
}

/// Rejects a monomial where some index appears three times or more: multiplying further
/// can only add occurrences, so such a term can never become well-formed.
fn check_repeats(atoms: &[Atom]) -> Result<(), IndexError> {
    match letter_counts(atoms).into_iter().find(|(_, n)| *n > 2) {
        Some((c, n)) => Err(IndexError::TooManyRepeats(c, n)),
        None => Ok(()),
    }
}

/// Sorts and merges like terms. A zero constant is dropped beside other terms; zero terms
/// with indices are kept, because their free indices still count (`0 δ_jk` has free j, k).
fn normalize(mut p: Vec<Monomial>) -> Vec<Monomial> {
    p.sort_by(|a, b| a.atoms.cmp(&b.atoms));
    let mut out: Vec<Monomial> = Vec::with_capacity(p.len());
    for m in p {
        match out.last_mut() {
            Some(last) if last.atoms == m.atoms => last.coef += m.coef,
            _ => out.push(m),
        }
    }
    if out.len() > 1 {
        out.retain(|m| !(m.atoms.is_empty() && m.coef == 0.0));
    }
    out
}

fn product(a: &[Monomial], b: &[Monomial], budget: &mut Budget) -> Result<Vec<Monomial>, IndexError> {
    let terms = a.len().saturating_mul(b.len());
    if terms > MAX_TERMS {
        return Err(IndexError::TooManyTerms);
    }
    let factors = |p: &[Monomial]| p.iter().map(|m| m.atoms.len()).sum::<usize>();
    let units =
        terms.saturating_add(factors(a).saturating_mul(b.len())).saturating_add(factors(b).saturating_mul(a.len()));
    budget.charge(units)?;
    let mut out = Vec::with_capacity(terms);
    for x in a {
        for y in b {
            let mut atoms = Vec::with_capacity(x.atoms.len() + y.atoms.len());
            atoms.extend_from_slice(&x.atoms);
            atoms.extend_from_slice(&y.atoms);
            atoms.sort_unstable();
            check_repeats(&atoms)?;
            out.push(Monomial { coef: x.coef * y.coef, atoms });
        }
    }
    Ok(normalize(out))
}

fn constant_of(p: &[Monomial]) -> Option<f64> {
    match p {
        [] => Some(0.0),
        [m] if m.atoms.is_empty() => Some(m.coef),
        _ => None,
    }
}

/// A δ or ε factor: a number when all its indices are fixed.
fn atom(a: Atom, budget: &mut Budget) -> Result<Vec<Monomial>, IndexError> {
    budget.charge(2)?;
    Ok(match a.fixed_value() {
        Some(v) => normalize(vec![Monomial { coef: v, atoms: vec![] }]),
        None => {
            check_repeats(&[a])?;
            vec![Monomial { coef: 1.0, atoms: vec![a] }]
        }
    })
}

fn expand(e: &Expr) -> Result<(Vec<Monomial>, usize), IndexError> {
    let mut budget = Budget { used: 0 };
    // Every node is the child of exactly one parent, so a child's polynomial is moved out
    // (never copied) when its parent is built.
    let mut polys: Vec<Vec<Monomial>> = Vec::with_capacity(e.nodes.len());
    let konst = |c: f64, budget: &mut Budget| -> Result<Vec<Monomial>, IndexError> {
        budget.charge(1)?;
        Ok(normalize(vec![Monomial { coef: c, atoms: vec![] }]))
    };
    for node in &e.nodes {
        let p = match *node {
            Node::Num(c) => konst(c, &mut budget)?,
            Node::Const(c) => konst(c.value(), &mut budget)?,
            Node::Var(_) => return Err(IndexError::NotPolynomial("variables have no place in an index answer".into())),
            Node::Delta(a, b) => atom(Atom::Delta([a, b]), &mut budget)?,
            Node::Eps(a, b, c) => atom(Atom::Eps([a, b, c]), &mut budget)?,
            Node::Neg(a) => {
                let mut p = std::mem::take(&mut polys[a]);
                p.iter_mut().for_each(|m| m.coef = -m.coef);
                p
            }
            Node::Add(a, b) | Node::Sub(a, b) => {
                let sign = if matches!(node, Node::Sub(..)) { -1.0 } else { 1.0 };
                let mut p = std::mem::take(&mut polys[a]);
                let q = std::mem::take(&mut polys[b]);
                p.extend(q.into_iter().map(|m| Monomial { coef: sign * m.coef, ..m }));
                let p = normalize(p);
                if p.len() > MAX_TERMS {
                    return Err(IndexError::TooManyTerms);
                }
                p
            }
            Node::Mul(a, b) => {
                let (x, y) = (std::mem::take(&mut polys[a]), std::mem::take(&mut polys[b]));
                product(&x, &y, &mut budget)?
            }
            Node::Div(a, b) => match constant_of(&polys[b]) {
                Some(c) => {
                    let mut p = std::mem::take(&mut polys[a]);
                    p.iter_mut().for_each(|m| m.coef /= c);
                    p
                }
                None => return Err(IndexError::NotPolynomial("division by δ or ε is not a tensor expression".into())),
            },
            Node::Pow(a, b) => {
                let Some(n) = constant_of(&polys[b]) else {
                    return Err(IndexError::NotPolynomial("an exponent must be a number".into()));
                };
                let base = std::mem::take(&mut polys[a]);
                if let Some(c) = constant_of(&base) {
                    konst(c.powf(n), &mut budget)?
                } else if n == n.round() && (1.0..=4.0).contains(&n) {
                    let mut acc = base.clone();
                    for _ in 1..(n as usize) {
                        acc = product(&acc, &base, &mut budget)?;
                    }
                    acc
                } else {
                    return Err(IndexError::NotPolynomial("δ or ε may only be raised to a power 1 to 4".into()));
                }
            }
            Node::Call(f, a) => match constant_of(&polys[a]) {
                Some(c) => {
                    let single = Expr::new(vec![Node::Num(c), Node::Call(f, 0)], vec![]);
                    konst(single.eval(&[] as &[f64]), &mut budget)?
                }
                None => {
                    return Err(IndexError::NotPolynomial(format!(
                        "{}( ) of δ or ε is not a tensor expression",
                        f.name()
                    )));
                }
            },
        };
        polys.push(p);
    }
    Ok((polys.pop().unwrap_or_default(), budget.used))
}

/// Contracts every δ that carries a summed index: `δ_ab X_b → X_a`, `δ_aa → 3`. Returns
/// None when the term vanishes (an ε with a repeated index, or `δ_12`).
fn contract_deltas(mut m: Monomial) -> Option<Monomial> {
    loop {
        let counts = letter_counts(&m.atoms);
        let dummy = |i: &Index| matches!(i, Index::Name(c) if counts.get(c) == Some(&2));
        let found = m.atoms.iter().enumerate().find_map(|(k, a)| match a {
            Atom::Delta([x, y]) if x == y => Some((k, None)),
            Atom::Delta([x, y]) if dummy(x) => Some((k, Some((*x, *y)))),
            Atom::Delta([x, y]) if dummy(y) => Some((k, Some((*y, *x)))),
            _ => None,
        });
        let Some((k, rename)) = found else { break };
        m.atoms.remove(k);
        match rename {
            // δ_aa summed over a.
            None => m.coef *= tensor::DIM as f64,
            Some((from, to)) => {
                for i in m.atoms.iter_mut().flat_map(Atom::indices_mut) {
                    if *i == from {
                        *i = to;
                    }
                }
            }
        }
        // Renaming may have fixed every index of a factor: fold it into the coefficient.
        let mut kept = Vec::with_capacity(m.atoms.len());
        for a in m.atoms.drain(..) {
            match a.fixed_value() {
                Some(v) => m.coef *= v,
                None => kept.push(a),
            }
        }
        m.atoms = kept;
    }
    // An ε with a repeated index vanishes; so does a zero coefficient.
    let repeated = |a: &Atom| {
        let ix = a.indices();
        matches!(a, Atom::Eps(_)) && (ix[0] == ix[1] || ix[0] == ix[2] || ix[1] == ix[2])
    };
    if m.coef == 0.0 || m.atoms.iter().any(repeated) {
        return None;
    }
    m.atoms.sort_unstable();
    Some(m)
}

/// Resolves a monomial's indices to slots and splits its factors into groups connected
/// by summed indices. Returns the term and its cost per assignment of the free indices.
fn compile(m: &Monomial, free: &[char]) -> Result<(Term, usize), IndexError> {
    let count = letter_counts(&m.atoms);
    let dummy = |i: &Index| matches!(i, Index::Name(c) if count.get(c) == Some(&2));
    // Union-find over factors: two factors sharing a summed index are in one group.
    let mut parent: Vec<usize> = (0..m.atoms.len()).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    // Factors without summed indices are all one group (nothing to sum).
    let plain: Vec<usize> = (0..m.atoms.len()).filter(|&k| !m.atoms[k].indices().iter().any(dummy)).collect();
    for w in plain.windows(2) {
        parent[w[1]] = w[0];
    }
    let mut first_seen: BTreeMap<char, usize> = BTreeMap::new();
    for (k, a) in m.atoms.iter().enumerate() {
        for i in a.indices().iter().filter(|i| dummy(i)) {
            let Index::Name(c) = i else { continue };
            match first_seen.get(c) {
                Some(&other) => {
                    let (x, y) = (root(&mut parent, k), root(&mut parent, other));
                    parent[x] = y;
                }
                None => {
                    first_seen.insert(*c, k);
                }
            }
        }
    }
    let mut roots: Vec<usize> = (0..m.atoms.len()).map(|k| root(&mut parent, k)).collect();
    let mut order = roots.clone();
    order.sort_unstable();
    order.dedup();
    let mut slot_of: BTreeMap<char, usize> = free.iter().enumerate().map(|(i, c)| (*c, i)).collect();
    let mut next = free.len();
    let mut groups = Vec::with_capacity(order.len());
    let mut cost = 1usize;
    for r in order {
        let members: Vec<&Atom> = m.atoms.iter().zip(&mut roots).filter(|(_, x)| **x == r).map(|(a, _)| a).collect();
        let start = next;
        for i in members.iter().flat_map(|a| a.indices()) {
            if let Index::Name(c) = i
                && dummy(i)
                && !slot_of.contains_key(c)
            {
                slot_of.insert(*c, next);
                next += 1;
            }
        }
        if next > MAX_LETTERS {
            return Err(IndexError::TooMuchSumming);
        }
        let pos = |i: &Index| match i {
            Index::Fixed(n) => Pos::Fixed(usize::from(*n)),
            Index::Name(c) => Pos::Slot(slot_of.get(c).copied().unwrap_or(0)),
        };
        let mut g = Group { deltas: Vec::new(), epsilons: Vec::new(), dummies: start..next };
        for a in &members {
            match a {
                Atom::Delta([x, y]) => g.deltas.push([pos(x), pos(y)]),
                Atom::Eps([x, y, z]) => g.epsilons.push([pos(x), pos(y), pos(z)]),
            }
        }
        let k = (next - start) as u32;
        cost = cost.saturating_add(3usize.saturating_pow(k).saturating_mul(members.len() + 1));
        groups.push(g);
    }
    Ok((Term { coef: m.coef, groups }, cost))
}

impl IndexForm {
    /// Expands and checks an index expression, refusing it when its expansion or its
    /// evaluation would exceed the budgets above.
    pub fn new(e: &Expr) -> Result<Self, IndexError> {
        let (monomials, expansion_units) = expand(e)?;
        let mut free: Option<Vec<char>> = None;
        let mut contracted = Vec::with_capacity(monomials.len());
        for m in monomials {
            let count = letter_counts(&m.atoms);
            if let Some((c, n)) = count.iter().find(|(_, n)| **n > 2) {
                return Err(IndexError::TooManyRepeats(*c, *n));
            }
            let f: Vec<char> = count.iter().filter(|(_, n)| **n == 1).map(|(c, _)| *c).collect();
            match &free {
                Some(prev) if *prev != f => return Err(IndexError::MixedFree(names(prev), names(&f))),
                _ => free = Some(f),
            }
            contracted.extend(contract_deltas(m));
        }
        let free = free.unwrap_or_default();
        let contracted = normalize(contracted);
        // The cost of one evaluation over all free assignments, counted before any is done.
        let mut work: usize = 0;
        let mut terms = Vec::with_capacity(contracted.len());
        for m in contracted {
            let (term, cost) = compile(&m, &free)?;
            work = work.saturating_add(cost);
            terms.push(term);
        }
        let eval_work = work.saturating_mul(3usize.saturating_pow(free.len() as u32));
        if eval_work > EVAL_BUDGET {
            return Err(IndexError::TooMuchSumming);
        }
        Ok(Self { terms, free, expansion_units, eval_work })
    }

    /// The value for an assignment of the free indices (`values[i]` for `self.free[i]`).
    pub fn eval(&self, values: &[usize]) -> f64 {
        let nf = self.free.len();
        let mut slots = [1usize; MAX_LETTERS];
        for (s, v) in slots.iter_mut().zip(values.iter().take(nf)) {
            *s = *v;
        }
        let mut total = 0.0;
        for t in &self.terms {
            let mut value = t.coef;
            for g in &t.groups {
                if value == 0.0 {
                    break;
                }
                let mut sum = 0.0;
                slots[g.dummies.clone()].fill(1);
                loop {
                    let get = |p: Pos| match p {
                        Pos::Slot(i) => slots[i],
                        Pos::Fixed(n) => n,
                    };
                    let mut prod = 1.0;
                    for [a, b] in &g.deltas {
                        prod *= tensor::delta(get(*a), get(*b));
                    }
                    if prod != 0.0 {
                        for [a, b, c] in &g.epsilons {
                            prod *= tensor::eps(get(*a), get(*b), get(*c));
                        }
                    }
                    sum += prod;
                    if !tensor::next_assignment(&mut slots[g.dummies.clone()]) {
                        break;
                    }
                }
                value *= sum;
            }
            total += value;
        }
        total
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::parse_index;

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
        // Six sums of three terms: 729 products, over the term limit.
        let big: Vec<String> = "abcdef".chars().map(|x| format!("(delta({x},1)+delta({x},2)+delta({x},3))")).collect();
        assert!(matches!(form(&big.join("*")), Err(IndexError::TooManyTerms)));
    }

    #[test]
    fn hostile_expansions_are_refused_or_simplified_before_they_grow() {
        // Nested powers of a fixed δ: a number at once (was 4^16 factors, an OOM abort).
        let nested = format!("{}δ_11{}", "(".repeat(16), ")^4".repeat(16));
        let f = form(&nested).unwrap();
        assert_eq!(f.eval(&[]), 1.0);
        assert!(f.expansion_units < 100, "{}", f.expansion_units);
        // (1+1)^4 is one constant term, and δ_aa contracts to 3: no summation left.
        let f = form("(1+1)^4 (1+1)^4 (1+1) δ_aa δ_bb δ_cc δ_dd δ_ee δ_ff δ_jk δ_lm").unwrap();
        assert_eq!(f.free, vec!['j', 'k', 'l', 'm']);
        assert_eq!(f.eval(&[1, 1, 2, 2]), 512.0 * 729.0);
        assert!(f.eval_work <= 81 * 4, "{}", f.eval_work);
        // Powers of a δ with letters repeat an index: refused at the first product.
        assert!(matches!(form("((δ_ab)^4)^4"), Err(IndexError::TooManyRepeats('a', 3))));
        // Independent contractions are summed one by one: 4 × 27 assignments, not 27^4.
        let f = form("ε_abc ε_abc ε_def ε_def ε_ghi ε_ghi ε_kln ε_kln").unwrap();
        assert_eq!(f.eval(&[]), 6f64.powi(4));
        assert!(f.eval_work <= 4 * 27 * 3 + 1, "{}", f.eval_work);
        // A chain of ε's sharing nine summed indices, times 81 free assignments: refused.
        let chain = "ε_abc ε_ade ε_bdf ε_cgh ε_egi ε_fhi";
        assert!(form(chain).is_ok());
        assert!(matches!(form(&format!("{chain} δ_jk δ_lm")), Err(IndexError::TooMuchSumming)));
    }

    #[test]
    fn delta_contraction_is_exact() {
        let same = |a: &str, b: &str| {
            let (x, y) = (form(a).unwrap(), form(b).unwrap());
            assert_eq!(x.free, y.free, "{a} vs {b}");
            tensor::for_each_assignment(x.free.len(), |v| assert_eq!(x.eval(v), y.eval(v), "{a} vs {b} at {v:?}"));
        };
        same("δ_ab δ_bc", "δ_ac");
        same("δ_ab δ_ab", "3");
        same("δ_ab ε_bcd", "ε_acd");
        same("δ_a1 ε_abc", "ε_1bc");
        same("ε_ijk δ_jk", "0 ε_i11");
        same("0 δ_jk", "δ_jk - δ_jk");
        same("δ_jk + 0", "δ_jk");
        same("δ_ij δ_jk δ_ki", "3");
        same("δ_jk - δ_jk + δ_jk", "δ_jk");
        same("(δ_jk + δ_jk)^2 δ_lm", "4 δ_jk δ_jk δ_lm");
    }

    /// Brute force over every letter of a product of factors, as the summation convention
    /// says: the oracle for contraction and merging.
    fn brute(atoms: &[(char, Vec<char>)], free: &[char], values: &[usize]) -> f64 {
        let mut letters: Vec<char> = atoms.iter().flat_map(|(_, ix)| ix.iter().copied()).collect();
        letters.sort_unstable();
        letters.dedup();
        let dummies: Vec<char> = letters.iter().copied().filter(|c| !free.contains(c)).collect();
        let mut total = 0.0;
        tensor::for_each_assignment(dummies.len(), |d| {
            let val = |c: char| match free.iter().position(|&f| f == c) {
                Some(i) => values[i],
                None => d[dummies.iter().position(|&x| x == c).unwrap()],
            };
            total += atoms
                .iter()
                .map(|(k, ix)| match k {
                    'd' => tensor::delta(val(ix[0]), val(ix[1])),
                    _ => tensor::eps(val(ix[0]), val(ix[1]), val(ix[2])),
                })
                .product::<f64>();
        });
        total
    }

    #[test]
    fn random_products_agree_with_brute_force_summation() {
        let mut rng = crate::rng::SplitMix64::new(7);
        let pool = ['a', 'b', 'c', 'j', 'k'];
        let mut tried = 0;
        while tried < 300 {
            let n = 1 + (rng.next_f64() * 4.0) as usize;
            let atoms: Vec<(char, Vec<char>)> = (0..n)
                .map(|_| {
                    let kind = if rng.next_f64() < 0.5 { 'd' } else { 'e' };
                    let len = if kind == 'd' { 2 } else { 3 };
                    (kind, (0..len).map(|_| pool[(rng.next_f64() * pool.len() as f64) as usize]).collect())
                })
                .collect();
            let mut count: BTreeMap<char, usize> = BTreeMap::new();
            for c in atoms.iter().flat_map(|(_, ix)| ix.iter()) {
                *count.entry(*c).or_default() += 1;
            }
            if count.values().any(|&n| n > 2) {
                continue;
            }
            tried += 1;
            let free: Vec<char> = count.iter().filter(|(_, n)| **n == 1).map(|(c, _)| *c).collect();
            let text: Vec<String> = atoms
                .iter()
                .map(|(k, ix)| {
                    let args: Vec<String> = ix.iter().map(char::to_string).collect();
                    format!("{}({})", if *k == 'd' { "delta" } else { "eps" }, args.join(","))
                })
                .collect();
            let f = form(&text.join(" ")).unwrap();
            assert_eq!(f.free, free);
            tensor::for_each_assignment(free.len(), |v| {
                assert_eq!(f.eval(v), brute(&atoms, &free, v), "{} at {v:?}", text.join(" "));
            });
        }
    }
}
