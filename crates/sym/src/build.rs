//! Constructors that put every new node in canonical form before interning it.
//!
//! The forms are cheap and always valid where the expression is defined: sums and products are
//! flattened and sorted by id with numeric constants folded exactly; like terms (`2x + 3x → 5x`) and
//! powers of a common base (`x·x → x²`) are collected; identities `x+0`, `x·1`, `x·0`, `x⁰`, `x¹`,
//! `−(−x)`, `(xᵃ)ⁿ → xᵃⁿ` and `(xy)ⁿ → xⁿyⁿ` (integer `n`) are applied, and in sums the
//! Pythagorean identity `a·R·sin²x + b·R·cos²x → b·R + (a − b)·R·sin²x`. Nothing expensive (no
//! other trigonometric simplification, no expansion): sharing and CSE do that work downstream.

use crate::arena::Arena;
use crate::hash::FxHashMap;
use crate::node::{Cmp, Expr, Func, Func2, Node};
use crate::number::Number;

impl Arena {
    /// `a + b`.
    pub fn add(&self, a: Expr, b: Expr) -> Expr {
        self.sum([a, b])
    }

    /// `a − b`.
    pub fn sub(&self, a: Expr, b: Expr) -> Expr {
        let nb = self.neg(b);
        self.sum([a, nb])
    }

    /// `−a`.
    pub fn neg(&self, a: Expr) -> Expr {
        let m1 = self.int(-1);
        self.product([m1, a])
    }

    /// `a · b`.
    pub fn mul(&self, a: Expr, b: Expr) -> Expr {
        self.product([a, b])
    }

    /// `a / b`, i.e. `a · b⁻¹`.
    pub fn div(&self, a: Expr, b: Expr) -> Expr {
        let rb = self.recip(b);
        self.product([a, rb])
    }

    /// `1 / a`.
    pub fn recip(&self, a: Expr) -> Expr {
        let m1 = self.int(-1);
        self.pow(a, m1)
    }

    /// `a^n` for an integer `n`.
    pub fn powi(&self, a: Expr, n: i64) -> Expr {
        let n = self.int(n);
        self.pow(a, n)
    }

    /// `√a`, i.e. `a^(1/2)`.
    pub fn sqrt(&self, a: Expr) -> Expr {
        let h = self.number(Number::HALF);
        self.pow(a, h)
    }

    /// The sum of any number of terms (0 for none).
    pub fn sum(&self, terms: impl IntoIterator<Item = Expr>) -> Expr {
        let mut constant = Number::ZERO;
        // (rest, coefficient) in first-seen order; linear search is faster than hashing for the
        // short sums that dominate, a side index takes over for long ones.
        let mut acc: Vec<(Expr, Number)> = Vec::new();
        let mut index: FxHashMap<Expr, usize> = FxHashMap::default();
        let mut push = |t: Expr, constant: &mut Number| {
            if let Some(n) = self.as_number(t) {
                *constant = *constant + n;
                return;
            }
            let (c, rest) = self.split_coefficient(t);
            let pos = if acc.len() < LINEAR_SCAN {
                acc.iter().position(|&(r, _)| r == rest)
            } else {
                if index.is_empty() {
                    index.extend(acc.iter().enumerate().map(|(i, &(r, _))| (r, i)));
                }
                index.get(&rest).copied()
            };
            match pos {
                Some(i) => acc[i].1 = acc[i].1 + c,
                None => {
                    if !index.is_empty() || acc.len() >= LINEAR_SCAN {
                        index.insert(rest, acc.len());
                    }
                    acc.push((rest, c));
                }
            }
        };
        for t in terms {
            let children = self.with_node(t, |n| match n {
                Node::Add(xs) => Some(xs.clone()),
                _ => None,
            });
            match children {
                Some(xs) => xs.iter().for_each(|&x| push(x, &mut constant)),
                None => push(t, &mut constant),
            }
        }
        if acc.len() >= 2 {
            constant = constant + self.pythagoras(&mut acc);
        }
        let mut out: Vec<Expr> = Vec::with_capacity(acc.len() + 1);
        for (rest, c) in acc {
            if !c.is_zero() {
                out.push(self.scale(c, rest));
            }
        }
        out.sort_unstable();
        if !constant.is_zero() {
            out.insert(0, self.number(constant));
        }
        match out.len() {
            0 => self.number(constant_zero_like(constant)),
            1 => out[0],
            _ => self.intern(Node::Add(out.into_boxed_slice())),
        }
    }

    /// `a·R·sin²x + b·R·cos²x → b·R + (a − b)·R·sin²x` on the collected terms of a sum, repeated
    /// until no pair is left: the Pythagorean identity, where it removes a term. Kinematics produces
    /// these pairs whenever an inertia or a length is expressed across rotated frames; SymPy's
    /// exported equations have them simplified, ours would otherwise carry them into the kernels.
    /// Each rewrite removes a `cos²` factor, so the loop ends. Returns the constant produced where
    /// `R = 1`.
    fn pythagoras(&self, acc: &mut Vec<(Expr, Number)>) -> Number {
        let two = self.int(2);
        // The (x, R) of a term R·sin²x, for every term that has a sin² factor.
        let sin2 = |rest: Expr| -> Option<(Expr, Expr)> {
            let is_sin2 = |f: Expr| {
                self.with_node(f, |n| match *n {
                    Node::Pow(b, e) if e == two => self.with_node(b, |m| match *m {
                        Node::Func(Func::Sin, x) => Some(x),
                        _ => None,
                    }),
                    _ => None,
                })
            };
            if let Some(x) = is_sin2(rest) {
                return Some((x, self.int(1)));
            }
            let factors = self.with_node(rest, |n| match n {
                Node::Mul(xs) => Some(xs.clone()),
                _ => None,
            })?;
            let (k, x) = factors
                .iter()
                .enumerate()
                .find_map(|(k, &f)| is_sin2(f).map(|x| (k, x)))?;
            let others = factors
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != k)
                .map(|(_, &f)| f);
            Some((x, self.product(others)))
        };
        let has_sin2 = |rest: Expr| {
            self.with_node(rest, |n| match n {
                Node::Pow(..) => true,
                Node::Mul(xs) => xs
                    .iter()
                    .any(|&f| self.with_node(f, |m| matches!(m, Node::Pow(_, e) if *e == two))),
                _ => false,
            })
        };
        let mut constant = Number::ZERO;
        if !acc.iter().any(|&(r, _)| has_sin2(r)) {
            return constant;
        }
        'rewrite: loop {
            for i in 0..acc.len() {
                let Some((x, r)) = sin2(acc[i].0) else {
                    continue;
                };
                let cos2 = self.pow(self.func(Func::Cos, x), two);
                let partner = self.product([r, cos2]);
                let Some(j) = acc.iter().position(|&(t, _)| t == partner) else {
                    continue;
                };
                let (a, b) = (acc[i].1, acc[j].1);
                acc[i].1 = a + (-b);
                acc.remove(j);
                if let Some(n) = self.as_number(r) {
                    constant = constant + b * n;
                } else {
                    match acc.iter().position(|&(t, _)| t == r) {
                        Some(k) => acc[k].1 = acc[k].1 + b,
                        None => acc.push((r, b)),
                    }
                }
                continue 'rewrite;
            }
            return constant;
        }
    }

    /// Splits a term into its numeric coefficient and the rest: `3·x·y → (3, x·y)`, `x → (1, x)`.
    pub fn split_coefficient(&self, t: Expr) -> (Number, Expr) {
        match self.node(t) {
            Node::Mul(xs) => match self.as_number(xs[0]) {
                Some(c) if xs.len() == 2 => (c, xs[1]),
                Some(c) => (c, self.intern(Node::Mul(xs[1..].into()))),
                None => (Number::ONE, t),
            },
            Node::Num(n) => (n, self.int(1)),
            _ => (Number::ONE, t),
        }
    }

    /// `c · rest` for a `rest` without numeric coefficient.
    fn scale(&self, c: Number, rest: Expr) -> Expr {
        if c.is_one() {
            return rest;
        }
        let cn = self.number(c);
        match self.node(rest) {
            Node::Mul(xs) => {
                let mut v = Vec::with_capacity(xs.len() + 1);
                v.push(cn);
                v.extend_from_slice(&xs);
                self.intern(Node::Mul(v.into_boxed_slice()))
            }
            _ => self.intern(Node::Mul(Box::new([cn, rest]))),
        }
    }

    /// The product of any number of factors (1 for none).
    pub fn product(&self, factors: impl IntoIterator<Item = Expr>) -> Expr {
        let mut coeff = Number::ONE;
        // (base, exponents) in first-seen order, found by linear search (products are short).
        let mut powers: Vec<(Expr, Vec<Expr>)> = Vec::new();
        let one = self.int(1);
        let mut stack: Vec<Expr> = factors.into_iter().collect();
        stack.reverse();
        while let Some(f) = stack.pop() {
            let (base, e) = match self.node(f) {
                Node::Num(n) => {
                    coeff = coeff * n;
                    continue;
                }
                Node::Mul(xs) => {
                    stack.extend(xs.iter().rev().copied());
                    continue;
                }
                Node::Pow(b, e) => (b, e),
                _ => (f, one),
            };
            match powers.iter_mut().find(|(b, _)| *b == base) {
                Some((_, es)) => es.push(e),
                None => powers.push((base, vec![e])),
            }
        }
        if coeff.is_zero() {
            return self.number(coeff);
        }
        let mut out: Vec<Expr> = Vec::with_capacity(powers.len());
        let mut needs_pass = false;
        for (base, e) in powers {
            let exp = if e.len() == 1 { e[0] } else { self.sum(e) };
            let p = self.pow(base, exp);
            match self.node(p) {
                Node::Num(n) => coeff = coeff * n,
                Node::Mul(_) => {
                    needs_pass = true;
                    out.push(p)
                }
                _ => out.push(p),
            }
        }
        if needs_pass {
            let c = self.number(coeff);
            out.push(c);
            return self.product(out);
        }
        if coeff.is_zero() {
            return self.number(coeff);
        }
        out.sort_unstable();
        if !coeff.is_one() {
            out.insert(0, self.number(coeff));
        }
        match out.len() {
            0 => self.number(coeff),
            1 => out[0],
            _ => self.intern(Node::Mul(out.into_boxed_slice())),
        }
    }

    /// `base ^ exponent`, simplified for real values: numbers fold, `(b^m)^k = b^(m·k)` for an
    /// integer `k`, `(b^(2m))^n = |b|^(2m·n)` when `2m·n` is an integer (so `√(b²) = |b|`),
    /// `|b|^(2m) = b^(2m)`, and `(x·y)^k = x^k·y^k` for an integer `k`.
    pub fn pow(&self, base: Expr, exponent: Expr) -> Expr {
        if let Some(n) = self.as_number(exponent) {
            if n.is_zero() {
                return self.int(1);
            }
            if n.is_one() {
                return base;
            }
            match self.node(base) {
                Node::Num(b) => {
                    if let Some(r) = b.pow(n) {
                        return self.number(r);
                    }
                }
                Node::Pow(b, e) if n.as_integer().is_some() => {
                    let ne = self.mul(e, exponent);
                    return self.pow(b, ne);
                }
                // |b|^(2m) = b^(2m) for real b.
                Node::Func(Func::Abs, b) if n.as_integer().is_some_and(|k| k % 2 == 0) => {
                    return self.pow(b, exponent);
                }
                Node::Pow(b, e) => {
                    // (b^(2m))^n = |b|^(2m·n) for real b when 2m·n is an integer: √(b²) = |b|,
                    // exact in floating point too (`sqrt(fl(b·b)) = |b|` in binary64 unless
                    // `b·b` over- or underflows), and one `fabs` where the kernel would
                    // square and take a square root (latency on the kernel's critical path).
                    let product = self.as_number(e).and_then(|e| {
                        let even = e.as_integer().is_some_and(|k| k % 2 == 0);
                        let p = e * n;
                        (even && p.as_integer().is_some()).then_some(p)
                    });
                    if let Some(p) = product {
                        let abs = self.func(Func::Abs, b);
                        let p = self.number(p);
                        return self.pow(abs, p);
                    }
                }
                Node::Mul(xs) if n.as_integer().is_some() => {
                    let parts: Vec<Expr> = xs.iter().map(|&x| self.pow(x, exponent)).collect();
                    return self.product(parts);
                }
                _ => {}
            }
        }
        if let Some(b) = self.as_number(base) {
            if b == Number::ONE {
                return base;
            }
            if b == Number::ZERO
                && self
                    .as_number(exponent)
                    .is_some_and(|e| !e.is_negative() && !e.is_zero())
            {
                return base;
            }
        }
        self.intern(Node::Pow(base, exponent))
    }

    /// `f(x)`, folded when `x` is a float constant or an exact value with an exact result.
    pub fn func(&self, f: Func, x: Expr) -> Expr {
        match self.node(x) {
            Node::Num(Number::Float(v)) => return self.float(f.apply(v)),
            Node::Num(n @ Number::Rational(..)) => {
                if n.is_zero() {
                    match f {
                        Func::Cos | Func::Cosh | Func::Exp => return self.int(1),
                        Func::Log | Func::Acos | Func::Acosh => {}
                        _ => return self.int(0),
                    }
                }
                if n.is_one() && f == Func::Log {
                    return self.int(0);
                }
                if f == Func::Abs {
                    return self.number(if n.is_negative() { -n } else { n });
                }
                if f == Func::Sign {
                    return self.int(if n.is_negative() { -1 } else { 1 });
                }
            }
            Node::Func(g, _) if g == f && matches!(f, Func::Abs | Func::Sign) => return x,
            _ => {}
        }
        self.intern(Node::Func(f, x))
    }

    /// `f(a, b)`, folded for float constants and for `min(x, x)`, `max(x, x)`.
    pub fn func2(&self, f: Func2, a: Expr, b: Expr) -> Expr {
        if a == b && matches!(f, Func2::Min | Func2::Max) {
            return a;
        }
        if let (Some(x), Some(y)) = (self.as_number(a), self.as_number(b)) {
            let both_exact = matches!((x, y), (Number::Rational(..), Number::Rational(..)));
            match f {
                Func2::Min | Func2::Max if both_exact => {
                    let pick_a = (x.total_cmp(y) == std::cmp::Ordering::Less) == (f == Func2::Min);
                    return if pick_a { a } else { b };
                }
                _ if !both_exact => return self.float(f.apply(x.to_f64(), y.to_f64())),
                _ => {}
            }
        }
        self.intern(Node::Func2(f, a, b))
    }

    /// `atan2(y, x)`.
    pub fn atan2(&self, y: Expr, x: Expr) -> Expr {
        self.func2(Func2::Atan2, y, x)
    }

    /// `min(a, b)`.
    pub fn min(&self, a: Expr, b: Expr) -> Expr {
        self.func2(Func2::Min, a, b)
    }

    /// `max(a, b)`.
    pub fn max(&self, a: Expr, b: Expr) -> Expr {
        self.func2(Func2::Max, a, b)
    }

    /// `if lhs <cmp> rhs { then } else { otherwise }`, folded when the comparison is constant or the
    /// branches are equal.
    pub fn select(&self, cmp: Cmp, lhs: Expr, rhs: Expr, then: Expr, otherwise: Expr) -> Expr {
        if then == otherwise {
            return then;
        }
        if let (Some(x), Some(y)) = (self.as_number(lhs), self.as_number(rhs)) {
            return if cmp.holds(x.to_f64(), y.to_f64()) {
                then
            } else {
                otherwise
            };
        }
        self.intern(Node::Select {
            cmp,
            lhs,
            rhs,
            then,
            otherwise,
        })
    }

    /// SymPy's `Heaviside(x, h0)`: 0 for `x < 0`, `h0` at 0, 1 for `x > 0`.
    pub fn heaviside(&self, x: Expr, h0: Expr) -> Expr {
        let (zero, one) = (self.int(0), self.int(1));
        let inner = self.select(Cmp::Lt, x, zero, zero, h0);
        self.select(Cmp::Gt, x, zero, one, inner)
    }
}

fn constant_zero_like(c: Number) -> Number {
    match c {
        Number::Float(_) => Number::Float(0.0),
        Number::Rational(..) => Number::ZERO,
    }
}

/// Below this many distinct terms a sum finds like terms by linear search.
const LINEAR_SCAN: usize = 16;

macro_rules! unary {
    ($($(#[$doc:meta])* $name:ident => $f:ident;)*) => {
        impl Arena {
            $( $(#[$doc])* pub fn $name(&self, x: Expr) -> Expr { self.func(Func::$f, x) } )*
        }
    };
}

unary! {
    /// `sin x`.
    sin => Sin;
    /// `cos x`.
    cos => Cos;
    /// `tan x`.
    tan => Tan;
    /// `asin x`.
    asin => Asin;
    /// `acos x`.
    acos => Acos;
    /// `atan x`.
    atan => Atan;
    /// `sinh x`.
    sinh => Sinh;
    /// `cosh x`.
    cosh => Cosh;
    /// `tanh x`.
    tanh => Tanh;
    /// `asinh x`.
    asinh => Asinh;
    /// `acosh x`.
    acosh => Acosh;
    /// `atanh x`.
    atanh => Atanh;
    /// `exp x`.
    exp => Exp;
    /// `log x` (natural).
    log => Log;
    /// `|x|`.
    abs => Abs;
    /// `sign x`.
    sign => Sign;
}
