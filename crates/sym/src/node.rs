//! The node kinds of the expression DAG.

use crate::number::Number;

/// An expression: a small `Copy` id naming one node of an [`Arena`](crate::Arena).
///
/// Ids are handed out in creation order and a node's children are always created before it, so
/// sorting ids ascending gives a topological order (children first). Two ids from the same arena are
/// equal exactly when the expressions are structurally equal after canonicalisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Expr(pub(crate) u32);

impl Expr {
    /// The id as an index into the arena (`0..arena.len()`).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// An interned name (of a constant symbol or a dynamic symbol).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Name(pub(crate) u32);

/// A unary elementary function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[allow(missing_docs)]
pub enum Func {
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Asinh,
    Acosh,
    Atanh,
    Exp,
    Log,
    Abs,
    /// `sign(x)`: −1, 0 or 1 (NaN for NaN).
    Sign,
}

impl Func {
    /// Every unary function, for tests and parsers.
    pub const ALL: [Func; 16] = [
        Func::Sin,
        Func::Cos,
        Func::Tan,
        Func::Asin,
        Func::Acos,
        Func::Atan,
        Func::Sinh,
        Func::Cosh,
        Func::Tanh,
        Func::Asinh,
        Func::Acosh,
        Func::Atanh,
        Func::Exp,
        Func::Log,
        Func::Abs,
        Func::Sign,
    ];

    /// The lower-case name, as SymPy prints it (except `Abs`, printed `abs` here).
    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Asin => "asin",
            Func::Acos => "acos",
            Func::Atan => "atan",
            Func::Sinh => "sinh",
            Func::Cosh => "cosh",
            Func::Tanh => "tanh",
            Func::Asinh => "asinh",
            Func::Acosh => "acosh",
            Func::Atanh => "atanh",
            Func::Exp => "exp",
            Func::Log => "log",
            Func::Abs => "abs",
            Func::Sign => "sign",
        }
    }

    /// The IEEE double semantics of the function (the reference for the JIT).
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Func::Sin => x.sin(),
            Func::Cos => x.cos(),
            Func::Tan => x.tan(),
            Func::Asin => x.asin(),
            Func::Acos => x.acos(),
            Func::Atan => x.atan(),
            Func::Sinh => x.sinh(),
            Func::Cosh => x.cosh(),
            Func::Tanh => x.tanh(),
            Func::Asinh => asinh(x),
            Func::Acosh => x.acosh(),
            Func::Atanh => x.atanh(),
            Func::Exp => x.exp(),
            Func::Log => x.ln(),
            Func::Abs => x.abs(),
            Func::Sign => sign(x),
        }
    }
}

/// `asinh x` as Sinew evaluates it everywhere (interpreter, JIT, C emitter):
/// `copysign(ln_1p(|x| + x²/(1 + √(1 + x²))), x)`, and `copysign(ln|x| + ln 2, x)` for
/// `|x| > 2²⁸` (fdlibm's split; within 2 ulp of the exact value, checked against `f64::asinh` in
/// the tests). About half the work of `f64::asinh`, which calls `hypot` and `ln_1p`: it is the
/// DeGroote force–velocity curve's one expensive call.
pub fn asinh(x: f64) -> f64 {
    let ax = x.abs();
    let r = if ax > ASINH_BIG {
        ax.ln() + std::f64::consts::LN_2
    } else {
        let t = ax * ax;
        (ax + t / (1.0 + (1.0 + t).sqrt())).ln_1p()
    };
    r.copysign(x)
}

/// `2²⁸`: beyond it `√(1 + x²) = |x|` to double precision and `asinh x = ln 2|x|`.
const ASINH_BIG: f64 = 268_435_456.0;

/// `sign(x)` with `sign(±0) = 0` and `sign(NaN) = NaN`, as SymPy's `sign` on reals.
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        x * 0.0 // ±0 stays 0, NaN stays NaN
    }
}

/// A binary function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Func2 {
    /// `atan2(y, x)`, the angle of the point `(x, y)`.
    Atan2,
    /// The smaller argument; NaN if either is NaN (IEEE 754-2019 `minimum`).
    Min,
    /// The larger argument; NaN if either is NaN (IEEE 754-2019 `maximum`).
    Max,
}

impl Func2 {
    /// The name as printed.
    pub fn name(self) -> &'static str {
        match self {
            Func2::Atan2 => "atan2",
            Func2::Min => "min",
            Func2::Max => "max",
        }
    }

    /// The IEEE double semantics.
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Func2::Atan2 => a.atan2(b),
            Func2::Min => {
                if a.is_nan() || b.is_nan() {
                    f64::NAN
                } else {
                    a.min(b)
                }
            }
            Func2::Max => {
                if a.is_nan() || b.is_nan() {
                    f64::NAN
                } else {
                    a.max(b)
                }
            }
        }
    }
}

/// A comparison used by [`Node::Select`]. Comparisons with NaN are false.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Cmp {
    /// `a < b`
    Lt,
    /// `a <= b`
    Le,
    /// `a > b`
    Gt,
    /// `a >= b`
    Ge,
}

impl Cmp {
    /// The operator as printed.
    pub fn symbol(self) -> &'static str {
        match self {
            Cmp::Lt => "<",
            Cmp::Le => "<=",
            Cmp::Gt => ">",
            Cmp::Ge => ">=",
        }
    }

    /// Evaluate on doubles (false whenever either side is NaN).
    pub fn holds(self, a: f64, b: f64) -> bool {
        match self {
            Cmp::Lt => a < b,
            Cmp::Le => a <= b,
            Cmp::Gt => a > b,
            Cmp::Ge => a >= b,
        }
    }
}

/// One node of the DAG. Children are [`Expr`] ids of the same arena.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Node {
    /// A numeric constant.
    Num(Number),
    /// A named constant (a parameter).
    Symbol(Name),
    /// The time `t`.
    Time,
    /// A dynamic symbol `name(t)` differentiated `order` times in time (`order == 0`: the function).
    Dynamic(Name, u32),
    /// A sum of at least two terms, flattened, like terms collected, sorted by id (a numeric term first).
    Add(Box<[Expr]>),
    /// A product of at least two factors, flattened, powers collected, sorted by id (a numeric
    /// coefficient first).
    Mul(Box<[Expr]>),
    /// `base ^ exponent`.
    Pow(Expr, Expr),
    /// A unary function application.
    Func(Func, Expr),
    /// A binary function application.
    Func2(Func2, Expr, Expr),
    /// `if lhs <cmp> rhs { then } else { otherwise }`: the building block of piecewise functions.
    Select {
        /// The comparison.
        cmp: Cmp,
        /// Left operand of the comparison.
        lhs: Expr,
        /// Right operand of the comparison.
        rhs: Expr,
        /// Value when the comparison holds.
        then: Expr,
        /// Value otherwise (also when an operand is NaN).
        otherwise: Expr,
    },
}

impl Node {
    /// True for the atoms: symbols, time and dynamic symbols (not numbers).
    pub fn is_atom(&self) -> bool {
        matches!(self, Node::Symbol(_) | Node::Time | Node::Dynamic(..))
    }

    /// Calls `f` on every child, in order.
    pub fn for_each_child(&self, mut f: impl FnMut(Expr)) {
        match self {
            Node::Num(_) | Node::Symbol(_) | Node::Time | Node::Dynamic(..) => {}
            Node::Add(xs) | Node::Mul(xs) => xs.iter().copied().for_each(f),
            Node::Pow(a, b) | Node::Func2(_, a, b) => {
                f(*a);
                f(*b)
            }
            Node::Func(_, a) => f(*a),
            Node::Select {
                lhs,
                rhs,
                then,
                otherwise,
                ..
            } => {
                f(*lhs);
                f(*rhs);
                f(*then);
                f(*otherwise)
            }
        }
    }
}
