//! The lane count of generated code, scalar (`f64`) or two lanes (`f64x2`), and the Cranelift
//! types that go with it; shared by the code generator (`codegen.rs`) and the inline math
//! (`vmath.rs`).

use cranelift_codegen::ir::{Type, types};

/// Scalar or two lanes at once.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Lanes {
    One,
    Two,
}

impl Lanes {
    /// The float type of one value: `f64` or `f64x2`.
    pub(crate) fn float(self) -> Type {
        match self {
            Lanes::One => types::F64,
            Lanes::Two => types::F64X2,
        }
    }

    /// The integer type of the same width: `i64` or `i64x2`.
    pub(crate) fn int(self) -> Type {
        match self {
            Lanes::One => types::I64,
            Lanes::Two => types::I64X2,
        }
    }
}
