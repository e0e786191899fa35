//! The math functions compiled code calls: `extern "C"` wrappers of Rust's `f64` methods (and of
//! [`sinew_sym::asinh`]), so the JIT computes exactly what the interpreter and the symbolic core
//! compute.

use crate::op::{MathFn, MathFn2};

macro_rules! wrappers {
    ($($name:ident => $method:ident),* $(,)?) => {
        $( extern "C" fn $name(x: f64) -> f64 { x.$method() } )*
    };
}

wrappers! {
    sinew_sin => sin, sinew_cos => cos, sinew_tan => tan,
    sinew_asin => asin, sinew_acos => acos, sinew_atan => atan,
    sinew_sinh => sinh, sinew_cosh => cosh, sinew_tanh => tanh,
    sinew_acosh => acosh, sinew_atanh => atanh,
    sinew_exp => exp, sinew_log => ln,
}

/// [`sinew_sym::asinh`], Sinew's own (cheaper) `asinh`.
extern "C" fn sinew_asinh(x: f64) -> f64 {
    sinew_sym::asinh(x)
}

extern "C" fn sinew_pow(a: f64, b: f64) -> f64 {
    a.powf(b)
}

extern "C" fn sinew_atan2(a: f64, b: f64) -> f64 {
    a.atan2(b)
}

/// Both results of `sincos`, returned in two float registers (`xmm0`, `xmm1` on x86-64 System V;
/// `d0`, `d1` on AArch64), which is how Cranelift receives a call returning two `f64`s.
#[repr(C)]
pub(crate) struct SinCos {
    sin: f64,
    cos: f64,
}

extern "C" fn sinew_sincos(x: f64) -> SinCos {
    SinCos {
        sin: x.sin(),
        cos: x.cos(),
    }
}

/// The symbol name of a one-argument function.
pub(crate) fn symbol(f: MathFn) -> &'static str {
    match f {
        MathFn::Sin => "sinew_sin",
        MathFn::Cos => "sinew_cos",
        MathFn::Tan => "sinew_tan",
        MathFn::Asin => "sinew_asin",
        MathFn::Acos => "sinew_acos",
        MathFn::Atan => "sinew_atan",
        MathFn::Sinh => "sinew_sinh",
        MathFn::Cosh => "sinew_cosh",
        MathFn::Tanh => "sinew_tanh",
        MathFn::Asinh => "sinew_asinh",
        MathFn::Acosh => "sinew_acosh",
        MathFn::Atanh => "sinew_atanh",
        MathFn::Exp => "sinew_exp",
        MathFn::Log => "sinew_log",
    }
}

/// The symbol name of a two-argument function.
pub(crate) fn symbol2(f: MathFn2) -> &'static str {
    match f {
        MathFn2::Pow => "sinew_pow",
        MathFn2::Atan2 => "sinew_atan2",
    }
}

/// The symbol name of the `sincos` wrapper.
pub(crate) const SINCOS: &str = "sinew_sincos";

/// Every wrapper with its address, for `JITBuilder::symbol`.
pub(crate) fn symbols() -> Vec<(&'static str, *const u8)> {
    let one: [(MathFn, extern "C" fn(f64) -> f64); 14] = [
        (MathFn::Sin, sinew_sin),
        (MathFn::Cos, sinew_cos),
        (MathFn::Tan, sinew_tan),
        (MathFn::Asin, sinew_asin),
        (MathFn::Acos, sinew_acos),
        (MathFn::Atan, sinew_atan),
        (MathFn::Sinh, sinew_sinh),
        (MathFn::Cosh, sinew_cosh),
        (MathFn::Tanh, sinew_tanh),
        (MathFn::Asinh, sinew_asinh),
        (MathFn::Acosh, sinew_acosh),
        (MathFn::Atanh, sinew_atanh),
        (MathFn::Exp, sinew_exp),
        (MathFn::Log, sinew_log),
    ];
    let two: [(MathFn2, extern "C" fn(f64, f64) -> f64); 2] =
        [(MathFn2::Pow, sinew_pow), (MathFn2::Atan2, sinew_atan2)];
    let mut v: Vec<(&'static str, *const u8)> = one
        .iter()
        .map(|&(f, p)| (symbol(f), p as *const u8))
        .collect();
    v.extend(two.iter().map(|&(f, p)| (symbol2(f), p as *const u8)));
    v.push((
        SINCOS,
        sinew_sincos as extern "C" fn(f64) -> SinCos as *const u8,
    ));
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_function_has_a_symbol() {
        let s = symbols();
        for f in MathFn::ALL {
            assert!(s.iter().any(|(n, _)| *n == symbol(f)));
        }
        assert_eq!(s.len(), 17);
    }
}
