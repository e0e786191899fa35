//! What generated code calls: the library functions (one or two arguments, `sincos`) and the
//! two-lane helpers of paired calls, with the kinds of call the scalar code evaluates in pairs
//! ([`PairKind`]), the helpers' symbols and their `preserve_all` signature.

use cranelift_codegen::ir::{AbiParam, Signature, types};
use cranelift_codegen::isa::CallConv;
use cranelift_jit::JITModule;
use cranelift_module::Module;

use crate::ir::{Function, Inst};
use crate::math;
use crate::op::MathFn;

/// True for the functions [`crate::vmath`] implements inline.
pub(crate) fn has_inline(f: MathFn) -> bool {
    matches!(
        f,
        MathFn::Exp | MathFn::Log | MathFn::Sin | MathFn::Cos | MathFn::Tanh | MathFn::Asinh
    )
}

/// Which imported function a call goes to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum Callee {
    One(&'static str),
    Two(&'static str),
    SinCos,
    /// A two-lane helper of paired calls ([`PairKind::symbol`], [`PairKind::fallback_symbol`]).
    Helper(&'static str),
}

/// A kind of call the scalar code generator evaluates two at a time
/// ([`pair_key`](crate::passes::pair_key)): an `exp`, `log`, `tanh`, `asinh`, `sin` or `cos`, or a
/// `sincos`. A pair is one two-lane evaluation of [`crate::vmath`]'s code, emitted inline
/// ([`PairKind::inline`]) or in an out-of-line helper the kernel calls ([`define_pair_helper`](crate::helpers)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum PairKind {
    Call(MathFn),
    SinCos,
}

impl PairKind {
    /// Every kind, in [`pair_key`](crate::passes::pair_key) order.
    pub(crate) const ALL: [PairKind; 7] = [
        PairKind::Call(MathFn::Exp),
        PairKind::Call(MathFn::Log),
        PairKind::Call(MathFn::Tanh),
        PairKind::Call(MathFn::Sin),
        PairKind::Call(MathFn::Cos),
        PairKind::SinCos,
        PairKind::Call(MathFn::Asinh),
    ];

    /// The kind of a pairable instruction.
    pub(crate) fn of(inst: Inst) -> Option<PairKind> {
        match inst {
            Inst::Call(g, _) if has_inline(g) => Some(PairKind::Call(g)),
            Inst::SinCos(_) => Some(PairKind::SinCos),
            _ => None,
        }
    }

    /// True for the kinds a kernel evaluates inline rather than by calling the helper: `exp`,
    /// `log` and `tanh`. Measured on the tutorial `(M, F)` kernel (4 `exp` pairs, 2 `sincos`, 1
    /// `log`, 1 `tanh`), an earlier build with Cranelift's `speed` level (interleaved minima
    /// against SymPy's C): every kind inline 0.807×, `exp` and `log` inline 0.821×, `exp` only
    /// 0.830×, none 0.854×; Cranelift time about 4.4, 3.6, 3.4 and 2.6 ms. With `opt_level =
    /// none` (see `kernel.rs`) and callgrind per evaluation: `exp`+`log` 1708 instructions,
    /// `tanh` also 1678 (+0.27 ms of Cranelift), `sincos` also 1639 (+1.0 ms more, which would
    /// take the kernel's lower + compile to the 5 ms budget). `sincos` and `asinh` stay helpers.
    /// No inline kind has a library fallback (`sin`/`cos` of huge arguments); one that had would
    /// call the library from its cold path directly, as the two-lane kernels do.
    pub(crate) fn inline(self) -> bool {
        matches!(
            self,
            PairKind::Call(MathFn::Exp | MathFn::Log | MathFn::Tanh)
        )
    }

    /// The kind of every pairable instruction of `f` (with repeats).
    pub(crate) fn in_function(f: &Function) -> impl Iterator<Item = PairKind> + '_ {
        f.insts.iter().filter_map(|&i| PairKind::of(i))
    }

    /// Whether kernels call this kind's helper (else its code is inline).
    pub(crate) fn uses_helper(self) -> bool {
        !self.inline()
    }

    /// The symbol the kernels import the helper under.
    pub(crate) fn symbol(self) -> &'static str {
        match self {
            PairKind::Call(MathFn::Exp) => "sinew_pair_exp",
            PairKind::Call(MathFn::Log) => "sinew_pair_log",
            PairKind::Call(MathFn::Tanh) => "sinew_pair_tanh",
            PairKind::Call(MathFn::Sin) => "sinew_pair_sin",
            PairKind::Call(MathFn::Cos) => "sinew_pair_cos",
            PairKind::Call(MathFn::Asinh) => "sinew_pair_asinh",
            PairKind::Call(_) => "sinew_pair_none",
            PairKind::SinCos => "sinew_pair_sincos",
        }
    }

    /// The symbol of the helper that calls the library on each lane (for arguments out of the
    /// inline range), if the kind has one.
    pub(crate) fn fallback_symbol(self) -> Option<&'static str> {
        match self {
            PairKind::Call(MathFn::Sin) => Some("sinew_pair_sin_fallback"),
            PairKind::Call(MathFn::Cos) => Some("sinew_pair_cos_fallback"),
            PairKind::SinCos => Some("sinew_pair_sincos_fallback"),
            PairKind::Call(_) => None,
        }
    }

    /// Number of results (two for `sincos`: sine, cosine).
    pub(crate) fn results(self) -> usize {
        match self {
            PairKind::SinCos => 2,
            PairKind::Call(_) => 1,
        }
    }

    /// The library function called for lanes out of the inline range, if any.
    pub(crate) fn fallback(self) -> Option<Callee> {
        match self {
            PairKind::Call(g @ (MathFn::Sin | MathFn::Cos)) => Some(Callee::One(math::symbol(g))),
            PairKind::SinCos => Some(Callee::SinCos),
            PairKind::Call(_) => None,
        }
    }
}

/// The symbol of the `preserve_all` helper ([`crate::helpers`]) that calls library
/// function `c` per lane, if there is one (kernels import it, see `kernel.rs`).
pub(crate) fn fallback_helper_symbol(c: Callee) -> Option<&'static str> {
    PairKind::ALL
        .iter()
        .find(|k| k.fallback() == Some(c))
        .and_then(|k| k.fallback_symbol())
}

/// The signature of a two-lane helper, `fn(x: f64x2, out: *mut f64x2)` under the `preserve_all`
/// convention: the helper saves every register it writes, so a call clobbers nothing and the
/// caller keeps its values in registers across it. The results go to `out[0..n]` (16 bytes
/// each), not to registers: Cranelift's `preserve_all` prologue saves and its epilogue restores
/// the return registers too, which would undo register results.
pub(crate) fn helper_signature(module: &JITModule) -> Signature {
    let mut sig = module.make_signature();
    sig.call_conv = CallConv::PreserveAll;
    sig.params.push(AbiParam::new(types::F64X2));
    sig.params
        .push(AbiParam::new(module.target_config().pointer_type()));
    sig
}

/// Bytes of the result buffer of a helper call (two `f64x2`).
pub(crate) const HELPER_OUT: u32 = 32;
