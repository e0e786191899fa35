//! # sinew-jit: symbolic expressions → SSA IR → native code
//!
//! The pipeline: a [`KernelSpec`] names input arrays of atoms and output arrays of expressions of a
//! [`sinew_sym::Arena`]; [`Ir::lower`] turns it into a flat SSA [`Ir`] (CSE, constant pooling and
//! folding, power chains, shared sub-products of products computed once, `sincos` pairing,
//! negations folded into subtractions, single-use products fused into multiply-adds, dead values
//! removed) split into a parameter *prelude* and a *main* function; [`Kernel::compile`]
//! JIT-compiles both with Cranelift. The IR prints as text, counts its operations ([`Ir::op_counts`]), has an
//! interpreter ([`Ir::eval`]) and a C emitter ([`emit_c`]).
//!
//! ```
//! use sinew_sym::Arena;
//! use sinew_jit::{Kernel, KernelSpec};
//! let a = Arena::new();
//! let (q, qd) = (a.dynamic("q"), a.dynamic_derivative("q", 1));
//! let (l, g) = (a.symbol("l"), a.symbol("g"));
//! let acc = a.mul(a.neg(a.div(g, l)), a.sin(q)); // -g/l*sin(q)
//! let spec = KernelSpec::new("pendulum")
//!     .input("x", [q, qd])
//!     .params("p", [l, g])
//!     .output("xdot", [qd, acc]);
//! let k = Kernel::compile(&a, &spec).unwrap();
//! let mut xdot = [0.0; 2];
//! k.eval(&[&[0.5, 0.1], &[2.0, 9.81]], &mut [&mut xdot]).unwrap();
//! assert_eq!(xdot, [0.1, -9.81 / 2.0 * 0.5f64.sin()]);
//!
//! // Hot loops: an evaluator owns its buffers (lengths fixed once), and reruns the prelude only
//! // when a parameter array was written.
//! let mut ev = k.evaluator();
//! ev.input_mut(1).copy_from_slice(&[2.0, 9.81]);
//! ev.input_mut(0).copy_from_slice(&[0.5, 0.1]);
//! ev.run();
//! assert_eq!(ev.output(0), &xdot);
//! ```
//!
//! ## Pipeline and calling convention
//! - [`KernelSpec`]: named input arrays of atoms ([`KernelSpec::input`]; [`KernelSpec::params`]
//!   marks an array constant across calls) and named output arrays of expressions.
//! - [`Ir::lower`] / [`lower`]: SSA [`Function`]s in topological order. The *prelude* computes every
//!   value that depends only on constant arrays (and is needed by the main function) into a cache
//!   of [`Ir::cache_len`] doubles; the *main* function takes the input arrays plus the cache.
//! - [`Kernel::from_ir`] compiles both with Cranelift (`opt_level=none`: the IR is already
//!   optimized, and Cranelift's e-graph pass only moved loads and constants, costing spills and
//!   17% of the compile time, see `kernel.rs`; verifier on in debug builds); huge functions are
//!   cut into chunks ([`CompileOptions::chunk`]) exchanging values through a scratch buffer.
//!   Machine-level signature: [`RawKernelFn`].
//! - Calling: [`Kernel::eval`] checks counts and lengths and runs prelude + main;
//!   [`Evaluator`] owns buffers sized once and runs with no checks, rerunning the prelude only
//!   after a constant array was written. [`EvaluatorX2`] / [`Kernel::eval_x2`] run the two-lane
//!   (`f64x2`) variant ([`CompileOptions::x2`]): element `k` of every array is `[lane0, lane1]`.
//! - [`Kernel`] is `Send + Sync` and cheap to clone; the code is freed with the last handle.
//! - [`emit_c_unit`] writes kernels as one C translation unit (one preamble of `static inline`
//!   helpers) and a header documenting their signatures and array layouts, with a `-DSINEW_MAIN`
//!   driver; [`emit_c`] one kernel. Bit-identical results with gcc `-O2 -ffp-contract=off`.
//!
//! ## The two-lane variant and inline math
//! [`EvaluatorX2`] / [`Kernel::eval_x2`] run `f64x2` code: every arithmetic operation, `sqrt`,
//! comparison and select works on both lanes at once. `exp`, `log`, `sin`, `cos`, `sincos`,
//! `tanh` and `asinh` are emitted *inline* as `f64x2` Cranelift code (no call, so no spill of the
//! live vector registers, all caller-saved in System V): fdlibm's `exp`, `log`, Cody–Waite
//! reduction by `π/2` with the `sin`/`cos` kernels, Cephes' `tanh`, and [`sinew_sym::asinh`]'s
//! formula on the inline `log` with the `log1p` correction, with `fma` in the polynomials when the
//! ISA has it. Accuracy: **within 2 ulp** of Rust's `f64` functions (of [`sinew_sym::asinh`] for
//! `asinh`; maximum over 10^6 arguments per function measured in `tests/vmath.rs`); NaN, ±∞, ±0, overflow to `∞`, underflow to `0` and
//! subnormal results, `ln 0 = -∞` and `ln(x < 0) = NaN` as the library gives them. `sin`/`cos`
//! fall back to the library function, per lane, for `|x| > 10^6` (and `±∞`), beyond which the
//! three-part reduction is no longer exact; a branch skips those calls unless some lane needs
//! them. The other functions (`tan`, the other inverse and hyperbolic functions, `pow`, `atan2`) are
//! called once per lane. Each lane equals, bit for bit, the scalar kernel compiled with
//! [`CompileOptions::inline_math`] (the same instructions on one lane).
//!
//! The scalar kernel uses the same two-lane code for *pairs* of calls
//! ([`CompileOptions::pair_calls`], default on): lowering places independent calls of one kind
//! (`exp`, `log`, `tanh`, `asinh`, `sin`, `cos`, `sincos`) next to each other, and the code generator packs
//! the two arguments into one `f64x2` and evaluates both inline, for about the cost of one library
//! call. The tutorial's `(M, F)` kernel has 4 `sincos`, 8 `exp`, 2 `log` and 2 `tanh`: 8 pairs and
//! no library call left. A call left without a partner calls the library.
//!
//! ## Semantics
//! Three references, from the IR up:
//! - The IR interpreter [`Ir::eval`] and the C emitter ([`emit_c`]) compute exactly the IR's
//!   operations, `fma` included (`f64::mul_add`, C's `fma`).
//! - The scalar kernel compiled with `pair_calls: false` equals [`Ir::eval`] bit for bit (NaN
//!   payloads aside); tests check this on random expressions with special values. With the
//!   default pairing, a paired call returns the inline result (within 2 ulp of the library's),
//!   an unpaired one the library's, each exactly (`tests/pairing.rs`).
//! - The IR itself equals [`sinew_sym::Arena::eval_many`] bit for bit when lowered with
//!   [`LowerOptions`] `{ factor: false, contract: false }`, with one documented exception:
//!   integral *float* exponents `x^k.0` with `|k| ≤ 4` become multiplication chains (≤ 5 ulp from
//!   `powf`). The default lowering reassociates products to share sub-products (`factor`) and
//!   rounds each fused `a·b + c` once (`contract`, on when the CPU has an FMA), so its results
//!   differ from the symbolic interpreter's in the last bits, and between machines with and
//!   without FMA unless `contract` is set explicitly.
//!
//! `min`/`max` follow IEEE 754-2019 `minimum`/`maximum` (NaN if either
//! argument is NaN, `-0 < +0`), as the symbolic core documents them.

#[cfg(feature = "c-baseline")]
pub mod c_baseline;
mod callee;
mod chunk;
mod codegen;
mod emit_c;
mod error;
mod evaluator;
mod factor;
mod helpers;
mod hoist;
mod interp;
mod ir;
mod kernel;
mod lanes;
mod lower;
mod math;
mod op;
mod passes;
mod print;
mod rewrite;
mod spec;
mod target;
mod vmath;

pub use emit_c::{C_BUILD, CKernel, CUnit, emit_c, emit_c_unit};
pub use error::{JitError, Result};
pub use evaluator::{Evaluator, EvaluatorX2};
pub use ir::{ArrayDecl, F64, Function, Inst, Ir, OpCounts, OpKind, Value};
pub use kernel::{CompileOptions, DEFAULT_CHUNK, Kernel, RawKernelFn};
pub use lower::{LowerOptions, MAX_FLOAT_POWI, host_has_fma, lower};
pub use op::{BinaryOp, MathFn, MathFn2, UnaryOp, maximum, minimum};
pub use spec::{CACHE_NAME, InputArray, KernelSpec, OutputArray};
