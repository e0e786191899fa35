//! Evaluators: a kernel with owned, correctly sized buffers, for hot loops.
//!
//! Every buffer is an [`Array`], an allocation this module owns through a raw pointer, so the
//! kernel's pointer tables (inputs then cache; outputs) are built once, when the evaluator is
//! made, and stay valid for its whole life: a call is the chunk loop and nothing else, and
//! [`Evaluator::run_io`] only patches the two entries it redirects to the caller's slices (an
//! integrator's state and derivative) and restores them after. Building the tables on every call
//! cost about 130 instructions, 6% of the tutorial model's right-hand side.

use std::marker::PhantomData;
use std::ptr::{self, NonNull};

use crate::error::{JitError, Result};
use crate::kernel::{Kernel, RawKernelFn};

/// `len` elements of `T` (zeroed at creation), owned through a raw pointer that never changes.
///
/// Slices are lent out by [`Array::as_slice`] / [`Array::as_mut_slice`] under the usual borrow
/// rules; the raw pointer itself is what the pointer tables hold.
struct Array<T> {
    ptr: NonNull<T>,
    len: usize,
    owns: PhantomData<Box<[T]>>,
}

impl<T: Copy + Default> Array<T> {
    fn zeroed(len: usize) -> Array<T> {
        let boxed: Box<[T]> = vec![T::default(); len].into_boxed_slice();
        let raw = Box::into_raw(boxed);
        Array {
            // SAFETY: `Box::into_raw` never returns null (a dangling, aligned pointer if empty).
            ptr: unsafe { NonNull::new_unchecked(raw as *mut T) },
            len,
            owns: PhantomData,
        }
    }
}

impl<T> Array<T> {
    fn as_slice(&self) -> &[T] {
        // SAFETY: `ptr` is the live allocation of `len` initialized elements made in `zeroed`;
        // `&self` rules out a concurrent `&mut` from `as_mut_slice`.
        unsafe { std::slice::from_raw_parts(self.ptr.as_ptr(), self.len) }
    }

    fn as_mut_slice(&mut self) -> &mut [T] {
        // SAFETY: as in `as_slice`; `&mut self` makes the slice the only access while it lives.
        unsafe { std::slice::from_raw_parts_mut(self.ptr.as_ptr(), self.len) }
    }

    /// The allocation as the kernel ABI sees it (doubles; `[f64; 2]` is two doubles per element).
    fn raw(&self) -> *mut f64 {
        self.ptr.as_ptr() as *mut f64
    }
}

impl<T> Drop for Array<T> {
    fn drop(&mut self) {
        // SAFETY: `ptr`/`len` came from `Box::into_raw` of a boxed slice of exactly `len`
        // elements, and this is the only place that frees it.
        drop(unsafe { Box::from_raw(ptr::slice_from_raw_parts_mut(self.ptr.as_ptr(), self.len)) });
    }
}

/// An evaluator's arrays and the main function's pointer tables over them.
struct Buffers<T> {
    inputs: Vec<Array<T>>,
    outputs: Vec<Array<T>>,
    cache: Array<T>,
    scratch: Array<T>,
    /// Every input array, then the cache (the main function's input table; the prelude reads the
    /// same table and only its first `inputs.len()` entries).
    in_table: Box<[*const f64]>,
    /// Every output array.
    out_table: Box<[*mut f64]>,
    /// Whether any output has constant elements (the code does not store them; `run_io` writes
    /// them into the caller's slice).
    any_constants: bool,
}

// SAFETY: every pointer in the tables points into an `Array` these buffers own (or, during a
// `run_io` call only, into the caller's borrowed slices); nothing else holds them, so moving the
// buffers to another thread moves sole ownership, and `&Buffers` only reads.
unsafe impl<T: Send> Send for Buffers<T> {}
// SAFETY: as above; shared access reads the arrays and never writes the tables.
unsafe impl<T: Sync> Sync for Buffers<T> {}

/// An array element: one double or a two-lane pair.
pub(crate) trait Element: Copy + Default {
    /// `x` in every lane.
    fn splat(x: f64) -> Self;
}

impl Element for f64 {
    fn splat(x: f64) -> f64 {
        x
    }
}

impl Element for [f64; 2] {
    fn splat(x: f64) -> [f64; 2] {
        [x, x]
    }
}

/// Writes each `(index, value)` of `constants` ([`Kernel::constant_outputs`]) into `out`, in
/// every lane: the output elements the machine code never stores.
pub(crate) fn write_constants<T: Element>(out: &mut [T], constants: &[(usize, f64)]) {
    for &(i, c) in constants {
        out[i] = T::splat(c);
    }
}

impl<T: Element> Buffers<T> {
    /// Buffers for `kernel`, elements of `T` (`f64` or `[f64; 2]`): zeroed, except the constant
    /// outputs ([`Kernel::constant_outputs`]), written here once because the code never does.
    fn new(kernel: &Kernel) -> Buffers<T> {
        let ir = kernel.ir();
        let inputs: Vec<Array<T>> = ir.inputs().iter().map(|d| Array::zeroed(d.len)).collect();
        let mut outputs: Vec<Array<T>> =
            ir.outputs().iter().map(|d| Array::zeroed(d.len)).collect();
        let mut any_constants = false;
        for (j, out) in outputs.iter_mut().enumerate() {
            let constants = kernel.constant_outputs(j);
            any_constants |= !constants.is_empty();
            write_constants(out.as_mut_slice(), constants);
        }
        let cache = Array::zeroed(ir.cache_len());
        let scratch = Array::zeroed(kernel.scratch_len());
        let in_table = inputs
            .iter()
            .chain(std::iter::once(&cache))
            .map(|a| a.raw() as *const f64)
            .collect();
        let out_table = outputs.iter().map(|a| a.raw()).collect();
        Buffers {
            inputs,
            outputs,
            cache,
            scratch,
            in_table,
            out_table,
            any_constants,
        }
    }
}

impl<T> Buffers<T> {
    /// Runs `prelude` (into the cache) if `stale`, then `main`.
    ///
    /// # Safety
    /// The chunks must have been compiled for these buffers' kernel in the lane layout of `T`,
    /// and every table entry must point at an array of its declared length, no output
    /// overlapping an input or another output.
    unsafe fn run(&mut self, prelude: &[RawKernelFn], main: &[RawKernelFn], stale: bool) {
        let scratch = self.scratch.raw();
        if stale {
            let cache = [self.cache.raw()];
            for chunk in prelude {
                // SAFETY: per this function's contract; the prelude reads the inputs (the first
                // entries of the table) and writes only the cache and scratch.
                unsafe { chunk(self.in_table.as_ptr(), cache.as_ptr(), scratch) }
            }
        }
        for chunk in main {
            // SAFETY: per this function's contract; the cache is valid (the prelude ran since
            // the last write of a constant array, which the caller tracks with `stale`).
            unsafe { chunk(self.in_table.as_ptr(), self.out_table.as_ptr(), scratch) }
        }
    }
}

/// [`JitError::ArrayLength`] unless `values` has the length of `kernel`'s input array `i`.
fn check_len(kernel: &Kernel, i: usize, values: &[f64]) -> Result<()> {
    let d = &kernel.ir().inputs()[i];
    if values.len() != d.len {
        return Err(JitError::ArrayLength {
            array: d.name.clone(),
            expected: d.len,
            got: values.len(),
        });
    }
    Ok(())
}

impl<T> Buffers<T> {
    /// [`Buffers::run`] with the main function's input `input` read from `values` and its output
    /// `output` written to `dst` (the table entries restored after). The output's constant
    /// elements are not written (the code never stores them).
    ///
    /// # Safety
    /// As for [`Buffers::run`]; `values` and `dst` must point at arrays of the declared lengths
    /// (in the layout of `T`), valid for the call, `dst` overlapping nothing else the kernel
    /// reads or writes.
    #[allow(clippy::too_many_arguments)]
    unsafe fn run_redirected(
        &mut self,
        prelude: &[RawKernelFn],
        main: &[RawKernelFn],
        stale: bool,
        input: usize,
        values: *const f64,
        output: usize,
        dst: *mut f64,
    ) {
        let (in_own, out_own) = (self.in_table[input], self.out_table[output]);
        self.in_table[input] = values;
        self.out_table[output] = dst;
        // SAFETY: per this function's contract.
        unsafe { self.run(prelude, main, stale) };
        self.in_table[input] = in_own;
        self.out_table[output] = out_own;
    }
}

/// The checks of a `run_io` call: panics unless input `input` has `values` elements and output
/// `output` has `dst` elements; whether that input is constant (then it must go through the
/// buffer, where the prelude reads it).
#[inline]
fn io_input_is_constant(
    kernel: &Kernel,
    input: usize,
    values: usize,
    output: usize,
    dst: usize,
) -> bool {
    let ir = kernel.ir();
    let decl = &ir.inputs()[input];
    assert_eq!(values, decl.len, "input array length");
    assert_eq!(dst, ir.outputs()[output].len, "output array length");
    decl.constant
}

/// Owned, correctly sized buffers for repeated evaluation without checks.
///
/// Write inputs with [`Evaluator::input_mut`] (or [`Evaluator::set_input`]), call
/// [`Evaluator::run`], read [`Evaluator::output`]. Writing a constant (parameter) array marks the
/// cache stale; the next `run` recomputes it first. `Send`: give each thread its own evaluator of a
/// shared [`Kernel`].
pub struct Evaluator {
    kernel: Kernel,
    bufs: Buffers<f64>,
    stale: bool,
}

impl Evaluator {
    /// An evaluator with zeroed buffers for `kernel`.
    pub(crate) fn new(kernel: Kernel) -> Evaluator {
        Evaluator {
            bufs: Buffers::new(&kernel),
            kernel,
            stale: true,
        }
    }

    /// The kernel evaluated.
    pub fn kernel(&self) -> &Kernel {
        &self.kernel
    }

    /// Input array `i` (panics if out of range).
    pub fn input(&self, i: usize) -> &[f64] {
        self.bufs.inputs[i].as_slice()
    }

    /// Input array `i` for writing (panics if out of range). Marks the parameter cache stale if the
    /// array is constant.
    pub fn input_mut(&mut self, i: usize) -> &mut [f64] {
        self.stale |= self.kernel.ir().inputs()[i].constant;
        self.bufs.inputs[i].as_mut_slice()
    }

    /// Copies `values` into input array `i`, checking the length.
    pub fn set_input(&mut self, i: usize, values: &[f64]) -> Result<()> {
        check_len(&self.kernel, i, values)?;
        self.input_mut(i).copy_from_slice(values);
        Ok(())
    }

    /// Output array `j` as of the last [`Evaluator::run`] (panics if out of range).
    pub fn output(&self, j: usize) -> &[f64] {
        self.bufs.outputs[j].as_slice()
    }

    /// Evaluates: the prelude if a parameter array changed since the last run, then the main
    /// function. No checks: the buffers were sized at construction.
    pub fn run(&mut self) {
        let (prelude, main) = self.kernel.chunks_scalar();
        // SAFETY: the buffers were made for this kernel (scalar layout) and the tables point at
        // them; the cache is recomputed first whenever a constant array was written (`stale`,
        // initially true).
        unsafe { self.bufs.run(prelude, main, self.stale) };
        self.stale = false;
    }

    /// [`Evaluator::run`] reading input array `input` from `values` instead of this evaluator's
    /// buffer and writing output array `output` into `dst`: no copies in or out (the hot loop
    /// of an integrator). Panics if an index is out of range or a slice has the wrong length.
    #[inline]
    pub fn run_io(&mut self, input: usize, values: &[f64], output: usize, dst: &mut [f64]) {
        if io_input_is_constant(&self.kernel, input, values.len(), output, dst.len()) {
            // a parameter array: the prelude must see it, so it goes into the buffer
            self.input_mut(input).copy_from_slice(values);
            self.run();
            dst.copy_from_slice(self.output(output));
            return;
        }
        let (prelude, main) = self.kernel.chunks_scalar();
        let (v, d) = (values.as_ptr(), dst.as_mut_ptr());
        // SAFETY: as in `run`; the two redirected entries point at the caller's slices, whose
        // lengths were checked above, `dst` is a unique borrow (distinct from every buffer here
        // and from `values`), and both entries are restored before the borrows end.
        unsafe {
            self.bufs
                .run_redirected(prelude, main, self.stale, input, v, output, d)
        };
        self.stale = false;
        if self.bufs.any_constants {
            write_constants(dst, self.kernel.constant_outputs(output));
        }
    }
}

/// Owned two-lane buffers: element `k` of every array is `[lane0, lane1]`.
///
/// Each lane has its own parameter cache entry, so the lanes may use different parameters.
pub struct EvaluatorX2 {
    kernel: Kernel,
    bufs: Buffers<[f64; 2]>,
    stale: bool,
}

impl EvaluatorX2 {
    /// A two-lane evaluator with zeroed buffers, or [`JitError::NoX2Variant`].
    pub(crate) fn new(kernel: Kernel) -> Result<EvaluatorX2> {
        if !kernel.has_x2() {
            return Err(JitError::NoX2Variant);
        }
        Ok(EvaluatorX2 {
            bufs: Buffers::new(&kernel),
            kernel,
            stale: true,
        })
    }

    /// The kernel evaluated.
    pub fn kernel(&self) -> &Kernel {
        &self.kernel
    }

    /// Input array `i` (panics if out of range).
    pub fn input(&self, i: usize) -> &[[f64; 2]] {
        self.bufs.inputs[i].as_slice()
    }

    /// Input array `i` for writing (panics if out of range); marks the cache stale if constant.
    pub fn input_mut(&mut self, i: usize) -> &mut [[f64; 2]] {
        self.stale |= self.kernel.ir().inputs()[i].constant;
        self.bufs.inputs[i].as_mut_slice()
    }

    /// Copies `values` into lane `lane` (0 or 1) of input array `i`, checking the length.
    pub fn set_lane(&mut self, lane: usize, i: usize, values: &[f64]) -> Result<()> {
        check_len(&self.kernel, i, values)?;
        for (slot, &x) in self.input_mut(i).iter_mut().zip(values) {
            slot[lane] = x;
        }
        Ok(())
    }

    /// Output array `j` as of the last run (panics if out of range).
    pub fn output(&self, j: usize) -> &[[f64; 2]] {
        self.bufs.outputs[j].as_slice()
    }

    /// [`EvaluatorX2::run`] reading input array `input` from `values` and writing output array
    /// `output` into `dst`, both in the two-lane layout: no copies in or out (a pair of runs
    /// integrated with their states interleaved). Panics if an index is out of range or a slice
    /// has the wrong length; a constant input goes through the buffer (the prelude reads it).
    #[inline]
    pub fn run_io(
        &mut self,
        input: usize,
        values: &[[f64; 2]],
        output: usize,
        dst: &mut [[f64; 2]],
    ) {
        if io_input_is_constant(&self.kernel, input, values.len(), output, dst.len()) {
            self.input_mut(input).copy_from_slice(values);
            self.run();
            dst.copy_from_slice(self.output(output));
            return;
        }
        let (prelude, main) = self.kernel.chunks_x2();
        let (v, d) = (values.as_ptr() as *const f64, dst.as_mut_ptr() as *mut f64);
        // SAFETY: as in `run`, in the two-lane layout; the redirected entries point at the
        // caller's slices (lengths checked above, `dst` a unique borrow distinct from every
        // buffer and from `values`), restored before the borrows end.
        unsafe {
            self.bufs
                .run_redirected(prelude, main, self.stale, input, v, output, d)
        };
        self.stale = false;
        if self.bufs.any_constants {
            write_constants(dst, self.kernel.constant_outputs(output));
        }
    }

    /// Evaluates both lanes (the prelude first if a parameter array changed).
    pub fn run(&mut self) {
        let (prelude, main) = self.kernel.chunks_x2();
        // SAFETY: as for `Evaluator::run`, in the two-lane layout ([f64; 2] per element); an
        // `EvaluatorX2` exists only for kernels with a two-lane variant.
        unsafe { self.bufs.run(prelude, main, self.stale) };
        self.stale = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_send_sync<T: Send + Sync>() {}

    #[test]
    fn evaluators_are_thread_safe() {
        assert_send_sync::<Evaluator>();
        assert_send_sync::<EvaluatorX2>();
    }
}
