//! The operations of the IR and their IEEE double semantics, shared by constant folding, the
//! interpreter and (as the reference) the code generators.

use sinew_sym::Func;

/// A native one-argument operation (no call).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum UnaryOp {
    /// `-x`.
    Neg,
    /// `|x|`.
    Abs,
    /// `√x` (correctly rounded).
    Sqrt,
    /// `sign(x)`: −1, 0 (with the sign of `x`) or 1; NaN for NaN, as [`sinew_sym::sign`].
    Sign,
}

impl UnaryOp {
    /// The instruction name as printed (CLIF style).
    pub fn name(self) -> &'static str {
        match self {
            UnaryOp::Neg => "fneg",
            UnaryOp::Abs => "fabs",
            UnaryOp::Sqrt => "sqrt",
            UnaryOp::Sign => "sign",
        }
    }

    /// The value on doubles.
    pub fn apply(self, x: f64) -> f64 {
        match self {
            UnaryOp::Neg => -x,
            UnaryOp::Abs => x.abs(),
            UnaryOp::Sqrt => x.sqrt(),
            UnaryOp::Sign => sinew_sym::sign(x),
        }
    }
}

/// A native two-argument operation (no call).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum BinaryOp {
    /// `a + b`.
    Add,
    /// `a - b`.
    Sub,
    /// `a * b`.
    Mul,
    /// `a / b`.
    Div,
    /// IEEE 754-2019 `minimum`: NaN if either is NaN, `-0 < +0`.
    Min,
    /// IEEE 754-2019 `maximum`: NaN if either is NaN, `-0 < +0`.
    Max,
}

impl BinaryOp {
    /// The instruction name as printed (CLIF style).
    pub fn name(self) -> &'static str {
        match self {
            BinaryOp::Add => "fadd",
            BinaryOp::Sub => "fsub",
            BinaryOp::Mul => "fmul",
            BinaryOp::Div => "fdiv",
            BinaryOp::Min => "fmin",
            BinaryOp::Max => "fmax",
        }
    }

    /// True when `a op b == b op a` bit for bit (so operands may be put in a canonical order).
    pub fn is_commutative(self) -> bool {
        matches!(
            self,
            BinaryOp::Add | BinaryOp::Mul | BinaryOp::Min | BinaryOp::Max
        )
    }

    /// The value on doubles.
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            BinaryOp::Add => a + b,
            BinaryOp::Sub => a - b,
            BinaryOp::Mul => a * b,
            BinaryOp::Div => a / b,
            BinaryOp::Min => minimum(a, b),
            BinaryOp::Max => maximum(a, b),
        }
    }
}

/// IEEE 754-2019 `minimum`: NaN if either argument is NaN, and `-0.0` below `+0.0` (what Cranelift's
/// `fmin` computes).
pub fn minimum(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else if a < b {
        a
    } else if b < a {
        b
    } else {
        // Equal: identical bits, or zeros of either sign (the negative one wins).
        f64::from_bits(a.to_bits() | b.to_bits())
    }
}

/// IEEE 754-2019 `maximum`: NaN if either argument is NaN, and `+0.0` above `-0.0` (what Cranelift's
/// `fmax` computes).
pub fn maximum(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else if a > b {
        a
    } else if b > a {
        b
    } else {
        f64::from_bits(a.to_bits() & b.to_bits())
    }
}

/// A one-argument math-library function, called out of line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[allow(missing_docs)]
pub enum MathFn {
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
}

impl MathFn {
    /// Every function, for tests and symbol tables.
    pub const ALL: [MathFn; 14] = [
        MathFn::Sin,
        MathFn::Cos,
        MathFn::Tan,
        MathFn::Asin,
        MathFn::Acos,
        MathFn::Atan,
        MathFn::Sinh,
        MathFn::Cosh,
        MathFn::Tanh,
        MathFn::Asinh,
        MathFn::Acosh,
        MathFn::Atanh,
        MathFn::Exp,
        MathFn::Log,
    ];

    /// The function of the symbolic core this implements, if any.
    pub fn from_func(f: Func) -> Option<MathFn> {
        Some(match f {
            Func::Sin => MathFn::Sin,
            Func::Cos => MathFn::Cos,
            Func::Tan => MathFn::Tan,
            Func::Asin => MathFn::Asin,
            Func::Acos => MathFn::Acos,
            Func::Atan => MathFn::Atan,
            Func::Sinh => MathFn::Sinh,
            Func::Cosh => MathFn::Cosh,
            Func::Tanh => MathFn::Tanh,
            Func::Asinh => MathFn::Asinh,
            Func::Acosh => MathFn::Acosh,
            Func::Atanh => MathFn::Atanh,
            Func::Exp => MathFn::Exp,
            Func::Log => MathFn::Log,
            Func::Abs | Func::Sign => return None,
        })
    }

    /// The C (libm) name; also the name printed in the IR.
    pub fn name(self) -> &'static str {
        match self {
            MathFn::Sin => "sin",
            MathFn::Cos => "cos",
            MathFn::Tan => "tan",
            MathFn::Asin => "asin",
            MathFn::Acos => "acos",
            MathFn::Atan => "atan",
            MathFn::Sinh => "sinh",
            MathFn::Cosh => "cosh",
            MathFn::Tanh => "tanh",
            MathFn::Asinh => "asinh",
            MathFn::Acosh => "acosh",
            MathFn::Atanh => "atanh",
            MathFn::Exp => "exp",
            MathFn::Log => "log",
        }
    }

    /// The value on doubles: Rust's `f64` methods, exactly what [`Func::apply`] computes.
    pub fn apply(self, x: f64) -> f64 {
        match self {
            MathFn::Sin => x.sin(),
            MathFn::Cos => x.cos(),
            MathFn::Tan => x.tan(),
            MathFn::Asin => x.asin(),
            MathFn::Acos => x.acos(),
            MathFn::Atan => x.atan(),
            MathFn::Sinh => x.sinh(),
            MathFn::Cosh => x.cosh(),
            MathFn::Tanh => x.tanh(),
            MathFn::Asinh => sinew_sym::asinh(x),
            MathFn::Acosh => x.acosh(),
            MathFn::Atanh => x.atanh(),
            MathFn::Exp => x.exp(),
            MathFn::Log => x.ln(),
        }
    }
}

/// A two-argument math-library function, called out of line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MathFn2 {
    /// `a^b` (`powf`).
    Pow,
    /// `atan2(y, x)`.
    Atan2,
}

impl MathFn2 {
    /// The C (libm) name; also the name printed in the IR.
    pub fn name(self) -> &'static str {
        match self {
            MathFn2::Pow => "pow",
            MathFn2::Atan2 => "atan2",
        }
    }

    /// The value on doubles (Rust's `powf` and `atan2`).
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            MathFn2::Pow => a.powf(b),
            MathFn2::Atan2 => a.atan2(b),
        }
    }
}
