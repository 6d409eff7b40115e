//! Physical dimensions of formulas: a dimension is a vector of rational exponents over the
//! base dimensions M, L, T, Q, Θ, and the dimension of a parse tree follows from its
//! symbols' dimensions in one forward pass over the nodes (children precede parents).
//!
//! The rules are the physicist's: sums need like terms, functions other than roots and
//! absolute values take dimensionless arguments, an exponent is dimensionless and, on a
//! dimensional base, a fixed rational number. A symbol whose dimension is not declared is
//! a wildcard, so is a literal 0 (`0` is a length as well as a time) and `inf`.

use super::{Constant, Expr, Func, Node, NodeId};
use std::fmt;

/// The base dimensions, in the order of [`Dim`]'s exponents.
pub const BASES: [&str; 5] = ["M", "L", "T", "Q", "Θ"];

/// A small exact fraction `num/den` (den > 0, in lowest terms): dimension exponents.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Ratio {
    num: i32,
    den: i32,
}

const fn gcd(a: i64, b: i64) -> i64 {
    let (mut a, mut b) = (a.abs(), b.abs());
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

impl Ratio {
    pub const ZERO: Ratio = Ratio { num: 0, den: 1 };

    /// `num/den` reduced, or None when it does not fit (den 0, or beyond i32).
    pub fn new(num: i64, den: i64) -> Option<Ratio> {
        if den == 0 {
            return None;
        }
        let g = gcd(num, den).max(1);
        let (mut n, mut d) = (num / g, den / g);
        if d < 0 {
            n = -n;
            d = -d;
        }
        Some(Ratio { num: i32::try_from(n).ok()?, den: i32::try_from(d).ok()? })
    }

    pub fn int(n: i32) -> Ratio {
        Ratio { num: n, den: 1 }
    }

    pub fn is_zero(self) -> bool {
        self.num == 0
    }

    fn add(self, o: Ratio) -> Option<Ratio> {
        Ratio::new(
            i64::from(self.num) * i64::from(o.den) + i64::from(o.num) * i64::from(self.den),
            i64::from(self.den) * i64::from(o.den),
        )
    }

    fn mul(self, o: Ratio) -> Option<Ratio> {
        Ratio::new(i64::from(self.num) * i64::from(o.num), i64::from(self.den) * i64::from(o.den))
    }

    /// The fraction with a denominator of at most 12 that `x` is (to 1e-9), if any: the
    /// exponents a formula raises a dimensional quantity to (`x^2`, `x^(1/2)`, `x^-1.5`).
    pub fn from_f64(x: f64) -> Option<Ratio> {
        if !x.is_finite() || x.abs() > 1e6 {
            return None;
        }
        (1..=12i64).find_map(|d| {
            let n = (x * d as f64).round();
            ((x * d as f64 - n).abs() < 1e-9 * d as f64).then(|| Ratio::new(n as i64, d)).flatten()
        })
    }
}

impl fmt::Display for Ratio {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 { write!(f, "{}", self.num) } else { write!(f, "({}/{})", self.num, self.den) }
    }
}

/// A physical dimension: exponents of M, L, T, Q, Θ.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Dim(pub [Ratio; 5]);

/// Dimensions that have a name students know, for messages.
const NAMED: &[([i32; 5], &str)] = &[
    ([0, 0, 0, 0, 0], "a pure number (dimensionless)"),
    ([1, 0, 0, 0, 0], "a mass"),
    ([0, 1, 0, 0, 0], "a length"),
    ([0, 0, 1, 0, 0], "a time"),
    ([0, 0, -1, 0, 0], "1/time (a frequency)"),
    ([0, 0, -2, 0, 0], "1/time² (a squared frequency)"),
    ([0, 1, -1, 0, 0], "a speed"),
    ([0, 1, -2, 0, 0], "an acceleration"),
    ([1, 1, -1, 0, 0], "a momentum"),
    ([1, 1, -2, 0, 0], "a force"),
    ([1, 2, -2, 0, 0], "an energy"),
    ([1, 2, -1, 0, 0], "an angular momentum (or action)"),
    ([1, 2, 0, 0, 0], "a moment of inertia"),
    ([1, 0, -2, 0, 0], "a stiffness (force per length)"),
    ([1, 0, -1, 0, 0], "a mass per time (a damping constant)"),
    ([0, 2, 0, 0, 0], "an area"),
    ([0, 3, 0, 0, 0], "a volume"),
    ([0, 2, -1, 0, 0], "an area per time"),
    ([1, 2, -3, 0, 0], "a power"),
    ([0, 0, 0, 1, 0], "a charge"),
    ([0, 0, 0, 0, 1], "a temperature"),
];

impl Dim {
    /// Dimensionless.
    pub const NONE: Dim = Dim([Ratio::ZERO; 5]);

    fn base(i: usize) -> Dim {
        let mut d = Dim::NONE;
        d.0[i] = Ratio::int(1);
        d
    }

    /// A dimension from integer exponents of M, L, T, Q, Θ.
    pub fn of(exponents: [i32; 5]) -> Dim {
        Dim(exponents.map(Ratio::int))
    }

    pub const ENERGY: [i32; 5] = [1, 2, -2, 0, 0];
    pub const ACTION: [i32; 5] = [1, 2, -1, 0, 0];

    pub fn is_none(self) -> bool {
        self.0.iter().all(|r| r.is_zero())
    }

    pub fn times(self, o: Dim) -> Option<Dim> {
        let mut out = Dim::NONE;
        for i in 0..5 {
            out.0[i] = self.0[i].add(o.0[i])?;
        }
        Some(out)
    }

    pub fn pow(self, k: Ratio) -> Option<Dim> {
        let mut out = Dim::NONE;
        for i in 0..5 {
            out.0[i] = self.0[i].mul(k)?;
        }
        Some(out)
    }

    pub fn inverse(self) -> Dim {
        Dim(self.0.map(|r| Ratio { num: -r.num, den: r.den }))
    }

    pub fn per(self, o: Dim) -> Option<Dim> {
        self.times(o.inverse())
    }

    /// Reads `"M L^2 T^-2"`, `"L/T^2"`, `"T^(1/2)"`, `"1"` (dimensionless). Factors are
    /// separated by spaces, `*` or `·`; one `/` divides by everything after it.
    pub fn parse(text: &str) -> Result<Dim, String> {
        let t = text.trim();
        if t.is_empty() {
            return Err("a dimension is empty: write 1 for a dimensionless quantity".into());
        }
        // A '/' outside parentheses divides; inside, it is a fractional power `T^(1/2)`.
        let mut depth = 0i32;
        let slashes: Vec<usize> = t
            .char_indices()
            .filter_map(|(i, c)| {
                match c {
                    '(' => depth += 1,
                    ')' => depth -= 1,
                    '/' if depth == 0 => return Some(i),
                    _ => {}
                }
                None
            })
            .collect();
        let (num, den) = match slashes.as_slice() {
            [] => (t, None),
            [i] if !t[..*i].trim().is_empty() => (&t[..*i], Some(&t[i + 1..])),
            _ => return Err(format!("'{t}': write at most one '/', with factors on both sides")),
        };
        let mut dim = product(num)?;
        if let Some(d) = den {
            dim = dim.per(product(d)?).ok_or_else(|| format!("'{t}': the exponents are too large"))?;
        }
        Ok(dim)
    }

    /// How a message names it: "a time", "1/time (a frequency)", else by its formula:
    /// "a quantity of dimension M L T^-3".
    pub fn describe(self) -> String {
        for (exps, name) in NAMED {
            if Dim::of(*exps) == self {
                return (*name).to_string();
            }
        }
        format!("a quantity of dimension {self}")
    }
}

/// A product of powers of base dimensions: `M L^2 T^-2`, or `1`.
fn product(text: &str) -> Result<Dim, String> {
    let mut dim = Dim::NONE;
    for factor in text.split([' ', '*', '·', '⋅']).filter(|f| !f.is_empty()) {
        if factor == "1" {
            continue;
        }
        let (name, power) = match factor.split_once('^') {
            Some((n, p)) => (
                n,
                exponent(p).ok_or_else(|| {
                    format!("'{factor}': the power must be a whole number or a fraction in parentheses, like (1/2)")
                })?,
            ),
            None => (factor, Ratio::int(1)),
        };
        let i = match name {
            "M" => 0,
            "L" => 1,
            "T" => 2,
            "Q" => 3,
            "Θ" | "Theta" | "K" => 4,
            _ => {
                return Err(format!(
                    "'{name}' is not a base dimension: use M (mass), L (length), T (time), Q (charge), Θ (temperature), or 1"
                ));
            }
        };
        let d = Dim::base(i).pow(power).ok_or_else(|| format!("'{factor}': the power is too large"))?;
        dim = dim.times(d).ok_or_else(|| format!("'{factor}': the powers are too large"))?;
    }
    Ok(dim)
}

/// `2`, `-2`, `1/2`, `(1/2)`, `(-3/2)`.
fn exponent(text: &str) -> Option<Ratio> {
    let t = text.trim().trim_start_matches('(').trim_end_matches(')');
    let (n, d) = t.split_once('/').unwrap_or((t, "1"));
    let n: i64 = n.trim().parse().ok()?;
    let d: i64 = d.trim().parse().ok()?;
    (n.abs() <= 1000 && d.abs() <= 1000).then(|| Ratio::new(n, d)).flatten()
}

impl fmt::Display for Dim {
    /// `M L^2 T^-2`, `1` when dimensionless.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_none() {
            return write!(f, "1");
        }
        let mut first = true;
        for (r, name) in self.0.iter().zip(BASES) {
            if r.is_zero() {
                continue;
            }
            if !first {
                write!(f, " ")?;
            }
            first = false;
            if *r == Ratio::int(1) { write!(f, "{name}")? } else { write!(f, "{name}^{r}")? }
        }
        Ok(())
    }
}

impl serde::Serialize for Dim {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// What is wrong with a formula's dimensions, at which node.
#[derive(Debug, Clone, PartialEq)]
pub enum DimError {
    /// `a + b` (or `a − b`) with unlike dimensions.
    Sum { left: NodeId, right: NodeId, left_dim: Dim, right_dim: Dim },
    /// A function that needs a dimensionless argument got a dimensional one.
    Argument { func: Func, arg: NodeId, dim: Dim },
    /// A power whose exponent has a dimension.
    Exponent { exponent: NodeId, dim: Dim },
    /// A dimensional base raised to a power that is not a fixed fraction.
    Power { base: NodeId, dim: Dim },
}

/// The dimension of every node of `e` given its variables' (None: undeclared, a wildcard);
/// the root's is the last. None for a node whose dimension is open (it involves a
/// wildcard), which then matches anything.
pub fn analyse(e: &Expr, vars: &[Option<Dim>]) -> Result<Option<Dim>, DimError> {
    let mut dims: Vec<Option<Dim>> = Vec::with_capacity(e.nodes.len());
    // Values of constant nodes, for exponents (`x^(1/2)`).
    let mut values: Vec<Option<f64>> = Vec::with_capacity(e.nodes.len());
    for node in &e.nodes {
        let (d, v) = match *node {
            // 0 is every dimension's zero.
            Node::Num(x) => (if x == 0.0 { None } else { Some(Dim::NONE) }, Some(x)),
            Node::Const(Constant::Inf) => (None, None),
            Node::Const(c) => (Some(Dim::NONE), Some(c.value())),
            Node::Var(slot) => (vars.get(slot).copied().flatten(), None),
            Node::Delta(..) | Node::Eps(..) => (Some(Dim::NONE), None),
            Node::Neg(a) => (dims[a], values[a].map(|x| -x)),
            Node::Add(a, b) | Node::Sub(a, b) => {
                let v = match (values[a], values[b]) {
                    (Some(x), Some(y)) => Some(if matches!(node, Node::Add(..)) { x + y } else { x - y }),
                    _ => None,
                };
                let d = match (dims[a], dims[b]) {
                    (Some(x), Some(y)) if x != y => {
                        return Err(DimError::Sum { left: a, right: b, left_dim: x, right_dim: y });
                    }
                    (Some(x), _) | (None, Some(x)) => Some(x),
                    (None, None) => None,
                };
                (d, v)
            }
            Node::Mul(a, b) | Node::Div(a, b) => {
                let mul = matches!(node, Node::Mul(..));
                let v = match (values[a], values[b]) {
                    (Some(x), Some(y)) => Some(if mul { x * y } else { x / y }),
                    _ => None,
                };
                let d = match (dims[a], dims[b]) {
                    (Some(x), Some(y)) => {
                        if mul {
                            x.times(y)
                        } else {
                            x.per(y)
                        }
                    }
                    _ => None,
                };
                (d, v)
            }
            Node::Pow(a, b) => {
                if let Some(db) = dims[b]
                    && !db.is_none()
                {
                    return Err(DimError::Exponent { exponent: b, dim: db });
                }
                let v = match (values[a], values[b]) {
                    (Some(x), Some(y)) => Some(x.powf(y)),
                    _ => None,
                };
                let d = match dims[a] {
                    Some(da) if da.is_none() => Some(Dim::NONE),
                    Some(da) => match values[b].and_then(Ratio::from_f64) {
                        Some(k) => da.pow(k),
                        None => return Err(DimError::Power { base: a, dim: da }),
                    },
                    None => None,
                };
                (d, v)
            }
            Node::Call(f, a) => {
                let v = match f {
                    Func::Sqrt => values[a].map(f64::sqrt),
                    _ => None,
                };
                let d = match f {
                    Func::Sqrt => dims[a].and_then(|d| d.pow(Ratio { num: 1, den: 2 })),
                    Func::Abs => dims[a],
                    _ => match dims[a] {
                        Some(da) if !da.is_none() => return Err(DimError::Argument { func: f, arg: a, dim: da }),
                        _ => Some(Dim::NONE),
                    },
                };
                (d, v)
            }
        };
        dims.push(d);
        values.push(v);
    }
    Ok(dims.last().copied().flatten())
}

/// What is wrong with one formula's dimension.
#[derive(Debug, Clone, PartialEq)]
pub enum Problem {
    /// The formula itself is inconsistent (a sum of unlike terms, …).
    Inconsistent(DimError),
    /// Consistent, but not the dimension asked.
    Mismatch { got: Dim, want: Dim },
}

/// What is wrong with `e`'s dimension given its variables', when `want` is asked (None:
/// anything consistent). A formula left open by an undeclared symbol passes.
pub fn check(e: &Expr, vars: &[Option<Dim>], want: Option<Dim>) -> Option<Problem> {
    if e.nodes.is_empty() {
        return None;
    }
    match analyse(e, vars) {
        Err(err) => Some(Problem::Inconsistent(err)),
        Ok(Some(got)) => match want {
            Some(want) if want != got => Some(Problem::Mismatch { got, want }),
            _ => None,
        },
        Ok(None) => None,
    }
}

/// A problem in words, naming the subformulas it concerns.
pub fn explain(e: &Expr, vars: &[Option<Dim>], p: &Problem) -> String {
    explain_as(e, vars, p, "your answer")
}

/// [`explain`], with a mismatch said of `subject` ("your answer", or "it" for a formula of
/// an exercise file).
pub fn explain_as(e: &Expr, vars: &[Option<Dim>], p: &Problem, subject: &str) -> String {
    let text = |id: usize| e.subtree(id).to_string();
    match *p {
        Problem::Mismatch { got, want } => {
            let mut s = format!("{subject} is {}, but {} is asked", got.describe(), want.describe());
            if got == want.inverse() && !got.is_none() {
                if want == Dim::of([0, 0, 1, 0, 0]) {
                    s.push_str(": did you give a frequency ω where a time such as the period 2π/ω is meant?");
                } else {
                    s.push_str(": is it upside down?");
                }
            }
            s
        }
        Problem::Inconsistent(DimError::Sum { left, right, left_dim, right_dim }) => format!(
            "this adds {} ({}) to {} ({}); only like quantities can be added",
            left_dim.describe(),
            text(left),
            right_dim.describe(),
            text(right)
        ),
        Problem::Inconsistent(DimError::Argument { func, arg, dim }) => {
            let arg_text = text(arg);
            let mut s = format!(
                "the argument of {} must be a pure number, but {arg_text} is {} here",
                func.name(),
                dim.describe()
            );
            // A symbol whose dimension cancels the argument's: ω and t, k and x.
            if let Some(name) = cancelling(e, vars, dim) {
                let grouped = if matches!(e.nodes[arg], Node::Add(..) | Node::Sub(..)) {
                    format!("({arg_text})")
                } else {
                    arg_text
                };
                s.push_str(&format!(": did you mean {}({grouped} {name})?", func.name()));
            }
            s
        }
        Problem::Inconsistent(DimError::Exponent { exponent, dim }) => {
            format!("an exponent must be a pure number, but {} is {}", text(exponent), dim.describe())
        }
        Problem::Inconsistent(DimError::Power { base, dim }) => {
            format!("{} is {} and can be raised only to a fixed number, such as 2 or 1/2", text(base), dim.describe())
        }
    }
}

/// A variable of the formula's scope whose dimension is the inverse of `dim`.
fn cancelling(e: &Expr, vars: &[Option<Dim>], dim: Dim) -> Option<String> {
    let want = dim.inverse();
    vars.iter().position(|d| *d == Some(want)).and_then(|slot| e.var_names.get(slot).cloned())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::{Scope, parse_formula};

    fn dim(s: &str) -> Dim {
        Dim::parse(s).unwrap()
    }

    /// The dimension of `src` with the pendulum's symbols: m mass, l length, g
    /// acceleration, t time, w frequency, theta an angle; `x` undeclared.
    fn of(src: &str) -> Result<Option<Dim>, DimError> {
        let names = ["m", "l", "g", "t", "w", "theta", "x"];
        let empty: [String; 0] = [];
        let scope = Scope::new(names.iter().map(|n| (*n, &empty[..])));
        let e = parse_formula(src, &scope).unwrap();
        let vars = [
            Some(dim("M")),
            Some(dim("L")),
            Some(dim("L T^-2")),
            Some(dim("T")),
            Some(dim("T^-1")),
            Some(Dim::NONE),
            None,
        ];
        analyse(&e, &vars)
    }

    #[test]
    fn dimensions_parse_and_print() {
        assert_eq!(dim("M L^2 T^-2"), Dim::of(Dim::ENERGY));
        assert_eq!(dim("M*L^2/T^2"), Dim::of(Dim::ENERGY));
        assert_eq!(dim("1"), Dim::NONE);
        assert_eq!(dim("L^(1/2)").to_string(), "L^(1/2)");
        assert_eq!(dim("T^-1 L").to_string(), "L T^-1");
        assert_eq!(dim("T^-1").describe(), "1/time (a frequency)");
        assert_eq!(dim("M L T^-3").describe(), "a quantity of dimension M L T^-3");
        for bad in ["", "X", "L^", "L^a", "L/T/M", "/T", "L^99999"] {
            assert!(Dim::parse(bad).is_err(), "{bad}");
        }
        for s in ["M", "L T^-2", "M L^2 T^-1", "Q Θ^-1", "L^(3/2) T^-1"] {
            assert_eq!(Dim::parse(&dim(s).to_string()).unwrap(), dim(s), "{s}");
        }
    }

    #[test]
    fn formulas_have_the_dimension_physics_gives() {
        assert_eq!(of("2 pi sqrt(l/g)").unwrap(), Some(dim("T")));
        assert_eq!(of("m g l (1 - cos(theta))").unwrap(), Some(dim("M L^2 T^-2")));
        assert_eq!(of("m l^2 w^2/2 + m g l cos(theta)").unwrap(), Some(dim("M L^2 T^-2")));
        assert_eq!(of("l^(3/2) g^-0.5").unwrap(), Some(dim("L T")));
        assert_eq!(of("sin(w t)").unwrap(), Some(Dim::NONE));
        assert_eq!(of("abs(l) + 0").unwrap(), Some(dim("L")));
        // An undeclared symbol leaves its subtree open.
        assert_eq!(of("x l").unwrap(), None);
        assert_eq!(of("x + l").unwrap(), Some(dim("L")));
    }

    #[test]
    fn errors_point_at_the_subtree() {
        let Err(DimError::Sum { left_dim, right_dim, .. }) = of("l + 2 pi sqrt(l/g)") else { panic!() };
        assert_eq!((left_dim, right_dim), (dim("L"), dim("T")));
        let Err(DimError::Argument { func, dim: d, .. }) = of("sin(w)") else { panic!() };
        assert_eq!((func, d), (Func::Sin, dim("T^-1")));
        assert!(matches!(of("exp(l)"), Err(DimError::Argument { .. })));
        assert!(matches!(of("2^t"), Err(DimError::Exponent { .. })));
        assert!(matches!(of("l^theta"), Err(DimError::Power { .. })));
        assert!(matches!(of("l^pi"), Err(DimError::Power { .. })));
    }
}
