//! Operator syntax: an [`Expr`] bound to its arena, so models read like math (`m * g * q.sin()`).

use std::ops;

use crate::arena::Arena;
use crate::node::{Expr, Func};

/// An expression id together with its arena, for building with `+ - * /` and method calls.
///
/// `f64`, `i64` and plain [`Expr`] ids stand on either side of an operator, and an `Ex` converts
/// into an [`Expr`] wherever an API takes `impl Into<Expr>`.
///
/// ```
/// use sinew_sym::{Arena, Expr};
/// let a = Arena::new();
/// let [x, y] = a.symbols_ex(["x", "y"]);
/// let e = (x * 2.0 + y.sin()) / x;
/// assert_eq!(e.to_string(), "(2.0*x + sin(y))/x");
/// let [k, q0] = a.symbols_ex(["k", "q0"]);
/// let q = a.dynamic_ex("q");
/// let torque = -k * (q - q0) - 0.5 * q.dt();
/// assert_eq!(torque.to_string(), "-k*(q(t) - q0) - 0.5*Derivative(q(t), t)");
/// let id: Expr = torque.into(); // an id for the APIs that store plain ids
/// assert_eq!(id, torque.id());
/// ```
#[derive(Clone, Copy)]
pub struct Ex<'a> {
    arena: &'a Arena,
    id: Expr,
}

impl Arena {
    /// Binds `e` to this arena for operator syntax.
    pub fn ex(&self, e: Expr) -> Ex<'_> {
        Ex { arena: self, id: e }
    }
}

impl Arena {
    /// Constant symbols bound to this arena, for operator syntax: `let [k, c] = a.symbols_ex(["k", "c"])`.
    pub fn symbols_ex<const K: usize>(&self, names: [&str; K]) -> [Ex<'_>; K] {
        names.map(|n| self.ex(self.symbol(n)))
    }

    /// The dynamic symbol `name(t)` bound to this arena.
    pub fn dynamic_ex(&self, name: &str) -> Ex<'_> {
        self.ex(self.dynamic(name))
    }

    /// A float constant bound to this arena.
    pub fn float_ex(&self, x: f64) -> Ex<'_> {
        self.ex(self.float(x))
    }
}

impl<'a> Ex<'a> {
    /// The plain id.
    pub fn id(self) -> Expr {
        self.id
    }

    /// The arena it lives in.
    pub fn arena(self) -> &'a Arena {
        self.arena
    }

    fn wrap(self, id: Expr) -> Ex<'a> {
        Ex {
            arena: self.arena,
            id,
        }
    }

    /// `self ^ e`.
    pub fn pow(self, e: impl Into<Operand<'a>>) -> Ex<'a> {
        let e = e.into().resolve(self.arena);
        self.wrap(self.arena.pow(self.id, e))
    }

    /// `self ^ n` for an integer `n`.
    pub fn powi(self, n: i64) -> Ex<'a> {
        self.wrap(self.arena.powi(self.id, n))
    }

    /// `√self`.
    pub fn sqrt(self) -> Ex<'a> {
        self.wrap(self.arena.sqrt(self.id))
    }

    /// `f(self)` for a unary function.
    pub fn apply(self, f: Func) -> Ex<'a> {
        self.wrap(self.arena.func(f, self.id))
    }

    /// `d self / dt`.
    pub fn dt(self) -> Ex<'a> {
        self.wrap(self.arena.dt(self.id))
    }
}

macro_rules! ex_unary {
    ($($name:ident => $f:ident),* $(,)?) => {
        impl<'a> Ex<'a> {
            $( #[doc = concat!("`", stringify!($name), "(self)`.")]
               pub fn $name(self) -> Ex<'a> { self.apply(Func::$f) } )*
        }
    };
}
ex_unary!(sin => Sin, cos => Cos, tan => Tan, asin => Asin, acos => Acos, atan => Atan,
    sinh => Sinh, cosh => Cosh, tanh => Tanh, asinh => Asinh, acosh => Acosh, atanh => Atanh,
    exp => Exp, log => Log, abs => Abs, sign => Sign);

/// Anything that can stand on the other side of an operator: an [`Ex`], an [`Expr`], an `f64` (a
/// float constant) or an `i64` (an exact integer).
#[derive(Clone, Copy)]
pub enum Operand<'a> {
    /// A bound expression.
    Ex(Ex<'a>),
    /// A plain id of the same arena.
    Id(Expr),
    /// A float constant.
    Float(f64),
    /// An exact integer.
    Int(i64),
}

impl Operand<'_> {
    fn resolve(self, arena: &Arena) -> Expr {
        match self {
            Operand::Ex(e) => e.id,
            Operand::Id(e) => e,
            Operand::Float(x) => arena.float(x),
            Operand::Int(n) => arena.int(n),
        }
    }
}

impl<'a> From<Ex<'a>> for Operand<'a> {
    fn from(e: Ex<'a>) -> Self {
        Operand::Ex(e)
    }
}
impl From<Expr> for Operand<'_> {
    fn from(e: Expr) -> Self {
        Operand::Id(e)
    }
}
impl From<f64> for Operand<'_> {
    fn from(x: f64) -> Self {
        Operand::Float(x)
    }
}
impl From<i64> for Operand<'_> {
    fn from(n: i64) -> Self {
        Operand::Int(n)
    }
}
impl From<i32> for Operand<'_> {
    fn from(n: i32) -> Self {
        Operand::Int(i64::from(n))
    }
}

macro_rules! binop {
    ($tr:ident, $m:ident, $arena_fn:ident) => {
        impl<'a, R: Into<Operand<'a>>> ops::$tr<R> for Ex<'a> {
            type Output = Ex<'a>;
            fn $m(self, rhs: R) -> Ex<'a> {
                let r = rhs.into().resolve(self.arena);
                self.wrap(self.arena.$arena_fn(self.id, r))
            }
        }
        impl<'a> ops::$tr<Ex<'a>> for f64 {
            type Output = Ex<'a>;
            fn $m(self, rhs: Ex<'a>) -> Ex<'a> {
                let l = rhs.arena.float(self);
                rhs.wrap(rhs.arena.$arena_fn(l, rhs.id))
            }
        }
        impl<'a> ops::$tr<Ex<'a>> for Expr {
            type Output = Ex<'a>;
            fn $m(self, rhs: Ex<'a>) -> Ex<'a> {
                rhs.wrap(rhs.arena.$arena_fn(self, rhs.id))
            }
        }
        impl<'a> ops::$tr<Ex<'a>> for i32 {
            type Output = Ex<'a>;
            fn $m(self, rhs: Ex<'a>) -> Ex<'a> {
                let l = rhs.arena.int(i64::from(self));
                rhs.wrap(rhs.arena.$arena_fn(l, rhs.id))
            }
        }
        impl<'a> ops::$tr<Ex<'a>> for i64 {
            type Output = Ex<'a>;
            fn $m(self, rhs: Ex<'a>) -> Ex<'a> {
                let l = rhs.arena.int(self);
                rhs.wrap(rhs.arena.$arena_fn(l, rhs.id))
            }
        }
    };
}
binop!(Add, add, add);
binop!(Sub, sub, sub);
binop!(Mul, mul, mul);
binop!(Div, div, div);

impl<'a> ops::Neg for Ex<'a> {
    type Output = Ex<'a>;
    fn neg(self) -> Ex<'a> {
        self.wrap(self.arena.neg(self.id))
    }
}

impl From<Ex<'_>> for Expr {
    fn from(e: Ex<'_>) -> Expr {
        e.id
    }
}

impl From<&Expr> for Expr {
    fn from(e: &Expr) -> Expr {
        *e
    }
}

impl From<&Ex<'_>> for Expr {
    fn from(e: &Ex<'_>) -> Expr {
        e.id
    }
}

impl PartialEq<Expr> for Ex<'_> {
    fn eq(&self, other: &Expr) -> bool {
        self.id == *other
    }
}

impl PartialEq<Ex<'_>> for Expr {
    fn eq(&self, other: &Ex<'_>) -> bool {
        *self == other.id
    }
}

impl PartialEq for Ex<'_> {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.arena, other.arena) && self.id == other.id
    }
}

impl std::fmt::Debug for Ex<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.arena.display(self.id))
    }
}

impl std::fmt::Display for Ex<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.arena.display(self.id))
    }
}
