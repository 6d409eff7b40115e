//! Evaluation (one forward pass over the node list) and the canonical printed form that
//! tells a student how their answer was read.

use super::{Expr, Func, Node};
use crate::numbers::format_number;
use num_dual::DualNum;
use smallvec::SmallVec;
use std::fmt;

/// `|x|` for any dual scalar (derivative `sign x`, 0 at the kink).
fn abs<T: DualNum<Primitive = f64> + Copy>(x: T) -> T {
    if x < 0.0 { -x } else { x }
}

fn call<T: DualNum<Primitive = f64> + Copy>(f: Func, x: T) -> T {
    match f {
        Func::Sqrt => x.sqrt(),
        Func::Exp => x.exp(),
        Func::Ln => x.ln(),
        Func::Log10 => x.log10(),
        Func::Sin => x.sin(),
        Func::Cos => x.cos(),
        Func::Tan => x.tan(),
        Func::Asin => x.asin(),
        Func::Acos => x.acos(),
        Func::Atan => x.atan(),
        Func::Sinh => x.sinh(),
        Func::Cosh => x.cosh(),
        Func::Tanh => x.tanh(),
        Func::Asinh => x.asinh(),
        Func::Acosh => x.acosh(),
        Func::Atanh => x.atanh(),
        // Reciprocals as quotients, so that cot(π/2) is 0 rather than 1/tan's overflow.
        Func::Cot => x.cos() / x.sin(),
        Func::Sec => x.cos().recip(),
        Func::Csc => x.sin().recip(),
        Func::Coth => x.cosh() / x.sinh(),
        Func::Abs => abs(x),
    }
}

/// `base ^ exponent`: integer powers by repeated multiplication so that negative bases work
/// (`(−2)^3 = −8`); other constant powers by `powf`; variable exponents by `exp(y ln x)`.
fn pow<T: DualNum<Primitive = f64> + Copy>(base: T, exponent: T, exponent_is_constant: bool) -> T {
    let y = exponent.re();
    if exponent_is_constant && y == y.round() && y.abs() <= 1024.0 {
        return base.powi(y as i32);
    }
    // At a zero base num-dual's powers form 0^(y−3) or ln 0 and give NaN, though for y > 1
    // the power is flat there (value and slope 0), as `|v|^β` is at v = 0.
    if y > 1.0 && base.re() == 0.0 {
        return T::from(0.0);
    }
    if exponent_is_constant { base.powf(y) } else { base.powd(exponent) }
}

/// Why a formula has no finite value at a point (see [`Expr::non_finite_cause`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NonFinite {
    /// Finite numbers gave a result too large for a double (`exp(1000)`, `10^400`).
    Overflow,
    /// `x/0` or `0^−1`: undefined, not infinite.
    DivisionByZero,
    /// Outside a function's domain: `sqrt(−1)`, `ln(0)`, `asin(2)`.
    Domain(&'static str),
    /// `inf − inf`, `0·inf`, `sin(inf)`.
    Indeterminate,
}

/// Nodes evaluated in an inline buffer by [`Expr::eval`] before it spills to the heap.
const INLINE_NODES: usize = 48;

/// The value stack of an evaluation: a `Vec` the caller reuses, or an inline buffer.
trait Scratch<T>: std::ops::Deref<Target = [T]> {
    fn clear(&mut self);
    fn push(&mut self, x: T);
}

impl<T> Scratch<T> for Vec<T> {
    fn clear(&mut self) {
        Vec::clear(self);
    }
    fn push(&mut self, x: T) {
        Vec::push(self, x);
    }
}

impl<T, const N: usize> Scratch<T> for SmallVec<[T; N]> {
    fn clear(&mut self) {
        SmallVec::clear(self);
    }
    fn push(&mut self, x: T) {
        SmallVec::push(self, x);
    }
}

impl Expr {
    /// Evaluates the formula with `vars[slot]` for each variable. Index symbols (δ, ε) have
    /// no value here and give NaN; they are evaluated by `answer::index`.
    pub fn eval<T: DualNum<Primitive = f64> + Copy>(&self, vars: &[T]) -> T {
        // Most formulas fit the inline buffer, so the core's many small evaluations on dual
        // numbers allocate nothing.
        let mut scratch: SmallVec<[T; INLINE_NODES]> = SmallVec::new();
        self.eval_in(vars, &mut scratch)
    }

    /// As [`Expr::eval`], reusing a buffer across calls (the checker's hot loop).
    pub fn eval_with<T: DualNum<Primitive = f64> + Copy>(&self, vars: &[T], v: &mut Vec<T>) -> T {
        self.eval_in(vars, v)
    }

    fn eval_in<T: DualNum<Primitive = f64> + Copy, B: Scratch<T>>(&self, vars: &[T], v: &mut B) -> T {
        v.clear();
        for (i, node) in self.nodes.iter().enumerate() {
            let x = match *node {
                Node::Num(n) => T::from(n),
                Node::Const(c) => T::from(c.value()),
                Node::Var(s) => vars.get(s).copied().unwrap_or(T::from(f64::NAN)),
                Node::Neg(a) => -v[a],
                Node::Add(a, b) => v[a] + v[b],
                Node::Sub(a, b) => v[a] - v[b],
                Node::Mul(a, b) => v[a] * v[b],
                Node::Div(a, b) => v[a] / v[b],
                Node::Pow(a, b) => pow(v[a], v[b], self.constant[b]),
                Node::Call(f, a) => call(f, v[a]),
                Node::Delta(..) | Node::Eps(..) => T::from(f64::NAN),
            };
            debug_assert_eq!(v.len(), i);
            v.push(x);
        }
        v.last().copied().unwrap_or(T::from(f64::NAN))
    }

    /// Why the formula is not finite at `vars`, found by evaluating it again node by node:
    /// the first operation that turned finite operands into an infinity or NaN. `None`
    /// when every infinity comes from a typed `inf` (the formula means infinity) or the
    /// value is finite. Called only for the rare non-finite value, so the hot path stays
    /// one plain pass.
    pub fn non_finite_cause(&self, vars: &[f64]) -> Option<NonFinite> {
        let mut v: Vec<f64> = Vec::with_capacity(self.nodes.len());
        let mut first = None;
        for node in &self.nodes {
            let (x, a, b) = match *node {
                Node::Num(n) => (n, None, None),
                Node::Const(c) => (c.value(), None, None),
                Node::Var(s) => (vars.get(s).copied().unwrap_or(f64::NAN), None, None),
                Node::Neg(a) => (-v[a], Some(v[a]), None),
                Node::Add(a, b) => (v[a] + v[b], Some(v[a]), Some(v[b])),
                Node::Sub(a, b) => (v[a] - v[b], Some(v[a]), Some(v[b])),
                Node::Mul(a, b) => (v[a] * v[b], Some(v[a]), Some(v[b])),
                Node::Div(a, b) => (v[a] / v[b], Some(v[a]), Some(v[b])),
                Node::Pow(a, b) => (pow(v[a], v[b], self.constant[b]), Some(v[a]), Some(v[b])),
                Node::Call(f, a) => (call(f, v[a]), Some(v[a]), None),
                Node::Delta(..) | Node::Eps(..) => return None,
            };
            if !x.is_finite() {
                let operands = [a, b];
                let finite_in = operands.iter().flatten().all(|o| o.is_finite());
                let nan_in = operands.iter().flatten().any(|o| o.is_nan());
                let (a, b) = (a.unwrap_or(f64::NAN), b.unwrap_or(f64::NAN));
                let cause = match *node {
                    // Leaves: a typed `inf` means infinity.
                    Node::Num(_) | Node::Const(_) | Node::Var(_) => None,
                    _ if finite_in => Some(match *node {
                        Node::Div(..) if b == 0.0 => NonFinite::DivisionByZero,
                        Node::Pow(..) if a == 0.0 && b < 0.0 => NonFinite::DivisionByZero,
                        Node::Call(Func::Ln | Func::Log10, _) if a == 0.0 => NonFinite::Domain("the logarithm of 0"),
                        Node::Call(Func::Cot | Func::Csc | Func::Coth, _) if a == 0.0 => NonFinite::DivisionByZero,
                        // atanh(±1) is infinite: the edge of its domain, not an overflow.
                        Node::Call(Func::Atanh, _) if a.abs() >= 1.0 => NonFinite::Domain(Func::Atanh.domain_note()),
                        Node::Call(f, _) if x.is_nan() => NonFinite::Domain(f.domain_note()),
                        Node::Pow(..) if x.is_nan() => NonFinite::Domain("a fractional power of a negative number"),
                        _ => NonFinite::Overflow,
                    }),
                    _ if x.is_nan() && !nan_in => Some(NonFinite::Indeterminate),
                    _ => None,
                };
                first = first.or(cause);
            }
            v.push(x);
        }
        if v.last().is_some_and(|x| x.is_finite()) { None } else { first }
    }

    /// The formula with some variables fixed (`fixed[slot]`): each replaced by its value,
    /// and every subtree that then depends on no free variable folded to one number,
    /// evaluated as [`Expr::eval`] would. A system's parameters are bound this way once,
    /// before the formula is differentiated many times.
    pub fn specialize(&self, fixed: &[Option<f64>]) -> Expr {
        let n = self.nodes.len();
        let mut folded: Vec<Option<f64>> = Vec::with_capacity(n);
        for node in &self.nodes {
            let v = |i: usize| folded[i];
            let x = match *node {
                Node::Num(x) => Some(x),
                Node::Const(c) => Some(c.value()),
                Node::Var(s) => fixed.get(s).copied().flatten(),
                Node::Neg(a) => v(a).map(|x| -x),
                Node::Add(a, b) => v(a).zip(v(b)).map(|(x, y)| x + y),
                Node::Sub(a, b) => v(a).zip(v(b)).map(|(x, y)| x - y),
                Node::Mul(a, b) => v(a).zip(v(b)).map(|(x, y)| x * y),
                Node::Div(a, b) => v(a).zip(v(b)).map(|(x, y)| x / y),
                Node::Pow(a, b) => v(a).zip(v(b)).map(|(x, y)| pow(x, y, self.constant[b])),
                Node::Call(f, a) => v(a).map(|x| call(f, x)),
                Node::Delta(..) | Node::Eps(..) => None,
            };
            folded.push(x);
        }
        // Keep only the nodes the root still needs (children of folded nodes are not).
        let mut needed = vec![false; n];
        if n > 0 {
            needed[n - 1] = true;
        }
        for i in (0..n).rev() {
            if !needed[i] || folded[i].is_some() {
                continue;
            }
            match self.nodes[i] {
                Node::Neg(a) | Node::Call(_, a) => needed[a] = true,
                Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) | Node::Pow(a, b) => {
                    needed[a] = true;
                    needed[b] = true;
                }
                _ => {}
            }
        }
        let mut map = vec![usize::MAX; n];
        let mut nodes = Vec::new();
        for i in (0..n).filter(|&i| needed[i]) {
            let m = |j: usize| map[j];
            let node = match (folded[i], &self.nodes[i]) {
                (Some(x), _) => Node::Num(x),
                (None, Node::Neg(a)) => Node::Neg(m(*a)),
                (None, Node::Add(a, b)) => Node::Add(m(*a), m(*b)),
                (None, Node::Sub(a, b)) => Node::Sub(m(*a), m(*b)),
                (None, Node::Mul(a, b)) => Node::Mul(m(*a), m(*b)),
                (None, Node::Div(a, b)) => Node::Div(m(*a), m(*b)),
                (None, Node::Pow(a, b)) => Node::Pow(m(*a), m(*b)),
                (None, Node::Call(f, a)) => Node::Call(*f, m(*a)),
                (None, other) => other.clone(),
            };
            map[i] = nodes.len();
            nodes.push(node);
        }
        Expr::new(nodes, self.var_names.clone())
    }

    fn prec(&self, id: usize) -> u8 {
        if self.label(id).is_some() {
            return 5;
        }
        match self.nodes[id] {
            Node::Add(..) | Node::Sub(..) => 1,
            Node::Mul(..) | Node::Div(..) => 2,
            Node::Neg(_) => 3,
            Node::Pow(..) => 4,
            Node::Num(n) if n < 0.0 => 3,
            _ => 5,
        }
    }

    fn write_node(&self, id: usize, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let wrap = |this: &Self, child: usize, need: bool, f: &mut fmt::Formatter<'_>| -> fmt::Result {
            if need {
                write!(f, "(")?;
                this.write_node(child, f)?;
                write!(f, ")")
            } else {
                this.write_node(child, f)
            }
        };
        if let Some(name) = self.label(id) {
            return write!(f, "{name}");
        }
        match self.nodes[id] {
            Node::Num(n) => write!(f, "{}", format_number(n)),
            Node::Const(c) => write!(f, "{}", c.name()),
            Node::Var(s) => write!(f, "{}", self.var_names.get(s).map_or("?", String::as_str)),
            Node::Neg(a) => {
                write!(f, "-")?;
                wrap(self, a, self.prec(a) < 4, f)
            }
            Node::Add(a, b) | Node::Sub(a, b) => {
                let op = if matches!(self.nodes[id], Node::Add(..)) { " + " } else { " - " };
                wrap(self, a, self.prec(a) < 1, f)?;
                write!(f, "{op}")?;
                wrap(self, b, self.prec(b) <= 1 || matches!(self.nodes[b], Node::Neg(_)), f)
            }
            Node::Mul(a, b) | Node::Div(a, b) => {
                let is_div = matches!(self.nodes[id], Node::Div(..));
                // Show `2/3x` as `(2/3)*x`: a quotient on the left of a product is bracketed.
                let left_needs = self.prec(a) < 2 || (!is_div && matches!(self.nodes[a], Node::Div(..)));
                wrap(self, a, left_needs, f)?;
                write!(f, "{}", if is_div { "/" } else { "*" })?;
                wrap(self, b, self.prec(b) <= 2 || self.prec(b) == 3, f)
            }
            Node::Pow(a, b) => {
                wrap(self, a, self.prec(a) <= 4, f)?;
                write!(f, "^")?;
                wrap(self, b, self.prec(b) < 4 || self.prec(b) == 3, f)
            }
            Node::Call(func, a) => {
                write!(f, "{}(", func.name())?;
                self.write_node(a, f)?;
                write!(f, ")")
            }
            Node::Delta(i, j) => write!(f, "delta({i},{j})"),
            Node::Eps(i, j, k) => write!(f, "eps({i},{j},{k})"),
        }
    }
}

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.nodes.is_empty() {
            return Ok(());
        }
        self.write_node(self.root(), f)
    }
}
