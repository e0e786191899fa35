//! Compiled kernels: the JIT module that owns the machine code and the safe, checked calling
//! wrappers (the evaluators for hot loops are in `evaluator.rs`).
//!
//! This module and `evaluator.rs` (with the function-pointer cast at compile time) are the crate's
//! only `unsafe` boundary: calling compiled code, freeing it, and the evaluators' raw buffers.

use std::ptr;
use std::sync::{Arc, Mutex, PoisonError};

use cranelift_frontend::FunctionBuilderContext;
use cranelift_jit::JITModule;
use cranelift_module::{FuncId, Module};
use sinew_sym::Arena;

use crate::callee::PairKind;
use crate::chunk::{Plan, plan};
use crate::codegen::{Mode, codegen_err, define};
use crate::error::Result;
use crate::evaluator::{Evaluator, EvaluatorX2, write_constants};
use crate::helpers::{fallback_helper, pair_helpers};
use crate::interp::check_arrays;
use crate::ir::{ArrayDecl, F64, Function, Inst, Ir};
use crate::lanes::Lanes;
use crate::spec::KernelSpec;
use crate::target::{has_fma, isa, math_builder};

/// The machine-level signature of every compiled chunk (the platform's C convention):
/// `inputs[i]` points at the first element of input array `i`, `outputs[j]` at output array `j`,
/// `scratch` at [`Kernel::scratch_len`] elements of scratch memory.
///
/// The main function takes the kernel's input arrays followed by the parameter cache; the prelude
/// takes the same input arrays (it reads only the constant ones) and writes the cache as its only
/// output. Each is a sequence of chunks (one for small kernels) called in order with the same
/// arguments; values cross chunks through `scratch`. In the two-lane variants every array element
/// (scratch included) is a pair of doubles (lane 0, lane 1), so `n` elements span `2n` doubles.
/// The code reads the input elements it needs, writes every output element that is not a
/// constant ([`Kernel::constant_outputs`]; those the callers write) and its scratch slots, and
/// touches nothing else. Callers never need this: [`Kernel::eval`] and [`Evaluator`] are the
/// safe interface.
pub type RawKernelFn =
    unsafe extern "C" fn(inputs: *const *const f64, outputs: *const *mut f64, scratch: *mut f64);

/// Code-generation choices.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CompileOptions {
    /// Also compile the two-lane (`f64x2`) variant for [`Kernel::eval_x2`] and [`EvaluatorX2`]
    /// (default false: with its inline math it costs several times the scalar compile time, ~15 ms
    /// vs ~3 ms for the tutorial-mix bench kernel).
    pub x2: bool,
    /// Run Cranelift's IR verifier (default: on in debug builds, off in release builds).
    pub verifier: bool,
    /// Functions longer than this many IR instructions are split into chunks of this size
    /// (default 4096), bounding register-allocation time for huge kernels.
    pub chunk: usize,
    /// Emit `exp`, `log`, `sin`, `cos`, `sincos`, `tanh` and `asinh` inline in the *scalar* variant too, as
    /// the two-lane variant always does (default false). Inline results are within 2 ulp of Rust's
    /// `f64` functions (see the crate docs), not bit-identical to the interpreter. Default off
    /// because it does not pay for one lane: on the tutorial-mix bench kernel the scalar inline
    /// kernel measured ~9% *slower* than calling the library (342 vs 314 ns per evaluation,
    /// `examples/x2_ratio.rs`) and compiles ~3× slower; [`pair_calls`](Self::pair_calls) is
    /// what pays (two calls for the price of one).
    pub inline_math: bool,
    /// Evaluate pairs of independent `exp`, `log`, `tanh`, `asinh`, `sin`, `cos` or `sincos` calls of the
    /// scalar variant as one two-lane evaluation each (default true; no effect with
    /// [`inline_math`](Self::inline_math)): inline for `exp`, `log` and `tanh`, for the other kinds a
    /// call of a two-lane helper that clobbers no register (compiled once per process, on the
    /// first kernel that needs it). Paired results are within 2 ulp of Rust's `f64`
    /// functions, as inline ones are; with this off the scalar variant is bit-identical to
    /// [`Ir::eval`] and [`emit_c`](crate::emit_c).
    pub pair_calls: bool,
    /// With [`pair_calls`](Self::pair_calls): evaluate every paired kind inline, `sincos` and
    /// `asinh` too, instead of calling their helpers (default false). A helper call costs its
    /// register saves and restores and the call (the tutorial's rhs kernel, three pairs: about 65
    /// fewer instructions per evaluation inline, callgrind); inline code is longer to compile (earlier
    /// measured at about +1 ms on the `(M, F)` kernel, within noise on `sinew bench @tutorial`'s
    /// total), so this is for kernels evaluated at every integration stage.
    pub inline_pairs: bool,
}

impl Default for CompileOptions {
    fn default() -> Self {
        CompileOptions {
            x2: false,
            verifier: cfg!(debug_assertions),
            chunk: DEFAULT_CHUNK,
            inline_math: false,
            pair_calls: true,
            inline_pairs: false,
        }
    }
}

/// The default [`CompileOptions::chunk`].
pub const DEFAULT_CHUNK: usize = 4096;

/// A JIT-compiled kernel. Cloning is cheap (a reference count); the machine code is freed when the
/// last clone (and the last [`Evaluator`]) drops. `Send + Sync`: one kernel serves many threads.
#[derive(Clone)]
pub struct Kernel {
    inner: Arc<Compiled>,
}

struct Compiled {
    ir: Ir,
    /// Chunks of the prelude (empty if it computes nothing) and of the main function, scalar and
    /// two-lane (the latter empty unless compiled).
    prelude: Vec<RawKernelFn>,
    main: Vec<RawKernelFn>,
    prelude_x2: Vec<RawKernelFn>,
    main_x2: Vec<RawKernelFn>,
    /// Scratch elements any chunk sequence needs (prelude and main run one after the other).
    scratch_len: usize,
    /// Per output array, the `(index, value)` of the elements that are constants, which the
    /// main function does not store ([`Kernel::constant_outputs`]).
    constants: Vec<Vec<(usize, f64)>>,
    /// Owns the executable memory the pointers above point into.
    module: Mutex<Option<JITModule>>,
}

impl Drop for Compiled {
    fn drop(&mut self) {
        let slot = self
            .module
            .get_mut()
            .unwrap_or_else(PoisonError::into_inner);
        if let Some(module) = slot.take() {
            // SAFETY: the function pointers into this module live only in `self`, which is being
            // dropped: no handle (Kernel, Evaluator) remains, so no call is running or can start.
            unsafe { module.free_memory() };
        }
    }
}

impl Kernel {
    /// Lowers `spec` (default [`LowerOptions`](crate::LowerOptions)) and compiles it (default
    /// [`CompileOptions`]).
    pub fn compile(arena: &Arena, spec: &KernelSpec) -> Result<Kernel> {
        Kernel::from_ir(Ir::lower(arena, spec)?, &CompileOptions::default())
    }

    /// Compiles lowered IR.
    pub fn from_ir(ir: Ir, options: &CompileOptions) -> Result<Kernel> {
        let isa = isa(options.verifier)?;
        let fma = has_fma(&isa);
        let mut jb = math_builder(isa);
        let mut kinds: Vec<PairKind> = PairKind::in_function(&ir.prelude)
            .chain(PairKind::in_function(&ir.main))
            .collect();
        kinds.sort_by_key(|k| PairKind::ALL.iter().position(|p| p == k));
        kinds.dedup();
        // Two-lane `sin`/`cos`/`sincos` (the x2 variant's, and paired ones inline) call a
        // register-preserving helper for huge arguments.
        for &kind in &kinds {
            if let Some((name, p)) = fallback_helper(kind)? {
                jb.symbol(name, p as *const u8);
            }
        }
        if options.pair_calls && !options.inline_math {
            for kind in kinds {
                if kind.uses_helper() && !options.inline_pairs {
                    for &(name, p) in pair_helpers(kind)? {
                        jb.symbol(name, p as *const u8);
                    }
                }
            }
        }
        let mut module = JITModule::new(jb);
        let mut ctx = module.make_context();
        let mut fctx = FunctionBuilderContext::new();
        let has_prelude = !ir.prelude.is_empty();
        let prelude_plan = plan(&ir.prelude, options.chunk);
        let mut main_plan = plan(&ir.main, options.chunk);
        main_plan.store_constants = false;
        let constants = constant_results(&ir.main);
        let scratch_len = prelude_plan.scratch_len.max(main_plan.scratch_len);
        let variants: &[Lanes] = if options.x2 {
            &[Lanes::One, Lanes::Two]
        } else {
            &[Lanes::One]
        };
        let mut ids: Vec<(Vec<FuncId>, Vec<FuncId>)> = Vec::new();
        for &lanes in variants {
            let mode = Mode {
                lanes,
                inline_math: lanes == Lanes::Two || options.inline_math,
                fma,
                pair_calls: options.pair_calls,
                inline_pairs: options.inline_pairs,
            };
            let suffix = if lanes == Lanes::Two { "_x2" } else { "" };
            let mut chunks = |f: &Function, p: &Plan| -> Result<Vec<FuncId>> {
                (0..p.chunks.len())
                    .map(|c| {
                        let name = format!("{}{suffix}_c{c}", f.name);
                        define(&mut module, &mut ctx, &mut fctx, f, p, c, &name, mode)
                    })
                    .collect()
            };
            let prelude = if has_prelude {
                chunks(&ir.prelude, &prelude_plan)?
            } else {
                Vec::new()
            };
            let main = chunks(&ir.main, &main_plan)?;
            ids.push((prelude, main));
        }
        module.finalize_definitions().map_err(codegen_err)?;
        let get = |ids: &[FuncId]| -> Vec<RawKernelFn> {
            ids.iter()
                .map(|&id| {
                    let p = module.get_finalized_function(id);
                    // SAFETY: `id` was defined by `define` with exactly the signature
                    // `RawKernelFn` describes (three pointer arguments, no result, the module's
                    // default C convention).
                    unsafe { std::mem::transmute::<*const u8, RawKernelFn>(p) }
                })
                .collect()
        };
        let (prelude, main) = (get(&ids[0].0), get(&ids[0].1));
        let (prelude_x2, main_x2) = match ids.get(1) {
            Some((p, m)) => (get(p), get(m)),
            None => (Vec::new(), Vec::new()),
        };
        Ok(Kernel {
            inner: Arc::new(Compiled {
                ir,
                prelude,
                main,
                prelude_x2,
                main_x2,
                scratch_len,
                constants,
                module: Mutex::new(Some(module)),
            }),
        })
    }

    /// The IR this kernel was compiled from.
    pub fn ir(&self) -> &Ir {
        &self.inner.ir
    }

    /// The elements of output array `j` that are constants, as `(index, value)` (panics if `j` is
    /// out of range). The machine code does not store them on every call: an [`Evaluator`] or
    /// [`EvaluatorX2`] writes them into its own outputs once, and [`Kernel::eval`] and the
    /// `run_io` methods into the caller's slices. 86 of the tutorial's 110 `(M, F)` outputs are
    /// constants (zeros and ones of the mass matrix).
    pub fn constant_outputs(&self, j: usize) -> &[(usize, f64)] {
        &self.inner.constants[j]
    }

    /// The input arrays, in call order (without the cache).
    pub fn inputs(&self) -> &[ArrayDecl] {
        self.inner.ir.inputs()
    }

    /// The output arrays, in call order.
    pub fn outputs(&self) -> &[ArrayDecl] {
        self.inner.ir.outputs()
    }

    /// True if the two-lane variant was compiled.
    pub fn has_x2(&self) -> bool {
        !self.inner.main_x2.is_empty()
    }

    /// Number of scratch elements the compiled chunks exchange values through (0 for kernels
    /// small enough to be one chunk).
    pub fn scratch_len(&self) -> usize {
        self.inner.scratch_len
    }

    /// Number of machine functions (chunks) of the prelude and of the main function.
    pub fn chunks(&self) -> (usize, usize) {
        (self.inner.prelude.len(), self.inner.main.len())
    }

    /// Evaluates once: checks array counts and lengths, runs the prelude into a temporary cache,
    /// then the main function. For repeated calls use an [`Evaluator`], which skips the checks and
    /// reruns the prelude only when parameters change.
    pub fn eval(&self, inputs: &[&[f64]], outputs: &mut [&mut [f64]]) -> Result<()> {
        let ir = &self.inner.ir;
        check_arrays("input", ir.inputs(), inputs.iter().map(|a| a.len()))?;
        check_arrays("output", ir.outputs(), outputs.iter().map(|a| a.len()))?;
        let k = &self.inner;
        let (cache_len, scratch_len) = (ir.cache_len(), k.scratch_len);
        // Small caches and scratch live on the stack (no allocation per call).
        let mut stack = [0.0; STACK_BUFFER];
        let mut heap = Vec::new();
        let buf: &mut [f64] = if cache_len + scratch_len <= STACK_BUFFER {
            &mut stack[..cache_len + scratch_len]
        } else {
            heap.resize(cache_len + scratch_len, 0.0);
            &mut heap
        };
        let (cache, scratch) = buf.split_at_mut(cache_len);
        let ins = inputs.iter().map(|a| a.as_ptr());
        let outs = outputs.iter_mut().map(|a| a.as_mut_ptr());
        // SAFETY: the lengths were checked against the declarations the code was generated from;
        // cache and scratch have the lengths the code was generated for.
        unsafe { run(&k.prelude, &k.main, ins, cache, scratch, outs) };
        for (out, constants) in outputs.iter_mut().zip(&k.constants) {
            write_constants(out, constants);
        }
        Ok(())
    }

    /// Evaluates two argument sets at once with the two-lane variant: `inputs[lane]` and
    /// `outputs[lane]` are laid out as for [`Kernel::eval`]. Checks everything, copies into and
    /// out of interleaved buffers; an [`EvaluatorX2`] avoids the copies.
    pub fn eval_x2(&self, inputs: [&[&[f64]]; 2], outputs: [&mut [&mut [f64]]; 2]) -> Result<()> {
        let ir = &self.inner.ir;
        for lane in inputs {
            check_arrays("input", ir.inputs(), lane.iter().map(|a| a.len()))?;
        }
        for lane in &outputs {
            check_arrays("output", ir.outputs(), lane.iter().map(|a| a.len()))?;
        }
        let mut ev = self.evaluator_x2()?;
        for (lane, arrays) in inputs.iter().enumerate() {
            for (i, a) in arrays.iter().enumerate() {
                for (slot, &x) in ev.input_mut(i).iter_mut().zip(a.iter()) {
                    slot[lane] = x;
                }
            }
        }
        ev.run();
        for (lane, arrays) in outputs.into_iter().enumerate() {
            for (j, a) in arrays.iter_mut().enumerate() {
                for (o, pair) in a.iter_mut().zip(ev.output(j)) {
                    *o = pair[lane];
                }
            }
        }
        Ok(())
    }

    /// An evaluator with zeroed buffers for this kernel.
    pub fn evaluator(&self) -> Evaluator {
        Evaluator::new(self.clone())
    }

    /// A two-lane evaluator with zeroed buffers, or [`JitError::NoX2Variant`].
    pub fn evaluator_x2(&self) -> Result<EvaluatorX2> {
        EvaluatorX2::new(self.clone())
    }

    /// The scalar prelude's and main function's chunks.
    pub(crate) fn chunks_scalar(&self) -> (&[RawKernelFn], &[RawKernelFn]) {
        (&self.inner.prelude, &self.inner.main)
    }

    /// The two-lane prelude's and main function's chunks (empty without the variant).
    pub(crate) fn chunks_x2(&self) -> (&[RawKernelFn], &[RawKernelFn]) {
        (&self.inner.prelude_x2, &self.inner.main_x2)
    }
}

/// Per output array of `f`, the `(index, value)` of the results that are constants.
fn constant_results(f: &Function) -> Vec<Vec<(usize, f64)>> {
    f.results
        .iter()
        .map(|res| {
            res.iter()
                .enumerate()
                .filter_map(|(k, v)| match f.insts[v.index()] {
                    Inst::Const(F64(c)) => Some((k, c)),
                    _ => None,
                })
                .collect()
        })
        .collect()
}

/// Up to this many doubles of cache and scratch, [`Kernel::eval`] keeps them on the stack.
const STACK_BUFFER: usize = 256;

/// Up to this many arrays the pointer tables live on the stack.
const STACK_TABLE: usize = 16;

/// Calls `f` with a pointer to a table holding `ptrs` (on the stack when short).
fn with_table<T, R>(
    ptrs: impl ExactSizeIterator<Item = *const T>,
    f: impl FnOnce(*const *const T) -> R,
) -> R {
    if ptrs.len() <= STACK_TABLE {
        let mut t = [ptr::null::<T>(); STACK_TABLE];
        for (slot, p) in t.iter_mut().zip(ptrs) {
            *slot = p;
        }
        f(t.as_ptr())
    } else {
        let t: Vec<*const T> = ptrs.collect();
        f(t.as_ptr())
    }
}

/// Runs the prelude chunks (if any) into `cache`, then the main chunks.
///
/// # Safety
/// `ins` and `outs` must point at arrays of exactly the lengths the functions were compiled for
/// (in the lane layout they were compiled for), `cache` and `scratch` must have the lengths the
/// code was compiled for, and no output array may overlap an input array or another output.
unsafe fn run<T>(
    prelude: &[RawKernelFn],
    main: &[RawKernelFn],
    ins: impl ExactSizeIterator<Item = *const T> + Clone,
    cache: &mut [T],
    scratch: &mut [T],
    outs: impl ExactSizeIterator<Item = *mut T>,
) {
    let scratch = scratch.as_mut_ptr() as *mut f64;
    if !prelude.is_empty() {
        let cache_ptr = cache.as_mut_ptr() as *mut f64;
        with_table(ins.clone().map(|p| p as *const f64), |it| {
            with_table(std::iter::once(cache_ptr as *const f64), |ot| {
                for chunk in prelude {
                    // SAFETY: per this function's contract; the prelude reads the inputs and
                    // writes only the cache and scratch.
                    unsafe { chunk(it, ot as *const *mut f64, scratch) }
                }
            })
        });
    }
    let cache_ptr = cache.as_ptr() as *const f64;
    let all_ins = ins
        .map(|p| p as *const f64)
        .chain(std::iter::once(cache_ptr));
    with_table(ExactChain(all_ins), |it| {
        with_table(outs.map(|p| p as *const f64), |ot| {
            for chunk in main {
                // SAFETY: per this function's contract; the main function reads inputs and cache
                // and writes only the outputs and scratch.
                unsafe { chunk(it, ot as *const *mut f64, scratch) }
            }
        })
    });
}

/// An iterator adapter restoring `ExactSizeIterator` for a chain (the lengths are known).
struct ExactChain<I>(I);

impl<I: Iterator> Iterator for ExactChain<I> {
    type Item = I::Item;
    fn next(&mut self) -> Option<I::Item> {
        self.0.next()
    }
    fn size_hint(&self) -> (usize, Option<usize>) {
        self.0.size_hint()
    }
}
impl<I: Iterator> ExactSizeIterator for ExactChain<I> {}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_send_sync<T: Send + Sync>() {}

    #[test]
    fn handles_are_thread_safe() {
        assert_send_sync::<Kernel>();
    }
}
