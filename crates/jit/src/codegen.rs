//! Emission: Cranelift code for one chunk of an IR [`Function`] (planned by `chunk.rs`), scalar or
//! two-lane (`f64x2`), and the bodies of the two-lane helpers (`helpers.rs` compiles them).
//!
//! Generated signature (the platform C convention): `fn(inputs: *const *const f64,
//! outputs: *const *mut f64, scratch: *mut f64)`. `inputs[i]` points at input array `i`,
//! `outputs[j]` at output array `j`. In the two-lane variant element `k` of every array is the pair
//! at `[2k, 2k + 1]` (lane 0, lane 1), so an array of `n` elements holds `2n` doubles. A value
//! used in a later chunk than its own goes through `scratch` ([`Plan`]).

use cranelift_codegen::Context;
use cranelift_codegen::ir::condcodes::FloatCC;
use cranelift_codegen::ir::{
    AbiParam, BlockArg, FuncRef, InstBuilder, MemFlagsData, Signature, StackSlot, StackSlotData,
    StackSlotKind, Type, UserFuncName, types,
};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};
use cranelift_jit::JITModule;
use cranelift_module::{FuncId, Linkage, Module};
use std::ops::Range;

use sinew_sym::{Cmp, FxHashMap};

use crate::callee::{
    Callee, HELPER_OUT, PairKind, fallback_helper_symbol, has_inline, helper_signature,
};
use crate::chunk::Plan;
use crate::error::{JitError, Result};
use crate::ir::{F64, Function, Inst, Value};
use crate::lanes::Lanes;
use crate::math;
use crate::op::{BinaryOp, MathFn, UnaryOp};
use crate::passes::partner;
use crate::vmath::Vm;

/// How one machine function is generated: lane count, and whether `exp`, `log`, `sin`, `cos`,
/// `sincos`, `tanh` and `asinh` are emitted inline ([`crate::vmath`]) rather than called.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Mode {
    pub(crate) lanes: Lanes,
    pub(crate) inline_math: bool,
    /// The ISA has a fused multiply-add (used in the inline polynomials).
    pub(crate) fma: bool,
    /// Scalar code without inline math: evaluate two adjacent calls of the same kind
    /// ([`pair_key`](crate::passes::pair_key)) as one two-lane evaluation ([`PairKind`]).
    pub(crate) pair_calls: bool,
    /// Every paired kind inline (no helper calls; [`crate::CompileOptions::inline_pairs`]).
    pub(crate) inline_pairs: bool,
}

/// A Cranelift or module failure as the crate's error.
pub(crate) fn codegen_err(e: impl std::fmt::Display) -> JitError {
    JitError::Codegen(e.to_string())
}

/// True for the constant `+0.0` (all bits zero).
fn is_plus_zero(inst: &Inst) -> bool {
    matches!(inst, Inst::Const(F64(z)) if z.to_bits() == 0)
}

/// Declares the local function `name` with `sig` in `module` and readies `ctx` to build its body.
fn begin_function(
    module: &mut JITModule,
    ctx: &mut Context,
    name: &str,
    sig: Signature,
) -> Result<FuncId> {
    let id = module
        .declare_function(name, Linkage::Local, &sig)
        .map_err(codegen_err)?;
    module.clear_context(ctx);
    ctx.func.signature = sig;
    ctx.func.name = UserFuncName::user(0, id.as_u32());
    Ok(id)
}

/// Compiles the body built in `ctx` as function `id` of `module`, then clears `ctx`.
fn finish_function(module: &mut JITModule, ctx: &mut Context, id: FuncId) -> Result<()> {
    module.define_function(id, ctx).map_err(|err| match err {
        cranelift_module::ModuleError::Compilation(c) => JitError::Codegen(format!("{c:?}")),
        other => codegen_err(other),
    })?;
    module.clear_context(ctx);
    Ok(())
}

/// What a two-lane helper ([`helper_signature`]) computes on its argument.
pub(crate) enum HelperBody {
    /// The two-lane evaluation of a paired kind ([`Emitter::pair_math`]).
    Pair(PairKind),
    /// The library function `c` called on each lane ([`Emitter::call`]).
    PerLane(Callee),
}

/// Declares and defines in `module` the helper `name` with [`helper_signature`], emitting `body`
/// on two lanes (with the inline math); `fallback` is the `preserve_all` helper its cold path
/// calls for out-of-range arguments, if any.
#[allow(clippy::too_many_arguments)]
pub(crate) fn define_helper(
    module: &mut JITModule,
    ctx: &mut Context,
    fctx: &mut FunctionBuilderContext,
    name: &str,
    fma: bool,
    fallback: Option<FuncId>,
    body: HelperBody,
) -> Result<FuncId> {
    let sig = helper_signature(module);
    let id = begin_function(module, ctx, name, sig)?;
    {
        let mut b = FunctionBuilder::new(&mut ctx.func, fctx);
        let entry = b.create_block();
        b.append_block_params_for_function_params(entry);
        b.switch_to_block(entry);
        b.seal_block(entry);
        let (x, out) = (b.block_params(entry)[0], b.block_params(entry)[1]);
        let fallback = fallback.map(|f| (module.declare_func_in_func(f, b.func), out));
        let ptr = module.target_config().pointer_type();
        let mut e = Emitter {
            b: &mut b,
            module,
            callees: FxHashMap::default(),
            ptr,
            lanes: Lanes::Two,
            inline_math: true,
            fma,
            pair_calls: false,
            inline_pairs: false,
            fallback,
            helper_out: None,
            now: 0,
            born: FxHashMap::default(),
            remat: usize::MAX,
        };
        let r = match body {
            HelperBody::Pair(kind) => e.pair_math(kind, x)?,
            HelperBody::PerLane(c) => e.call(c, &[x])?,
        };
        for (k, v) in r.into_iter().enumerate() {
            b.ins()
                .store(MemFlagsData::trusted(), v, out, 16 * k as i32);
        }
        b.ins().return_(&[]);
        b.finalize(module.target_config());
    }
    finish_function(module, ctx, id)?;
    Ok(id)
}

/// Declares, defines and returns the id of the machine function computing chunk `c` of `f`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn define(
    module: &mut JITModule,
    ctx: &mut Context,
    fctx: &mut FunctionBuilderContext,
    f: &Function,
    plan: &Plan,
    c: usize,
    symbol: &str,
    mode: Mode,
) -> Result<FuncId> {
    let ptr = module.target_config().pointer_type();
    let mut sig = module.make_signature();
    for _ in 0..3 {
        sig.params.push(AbiParam::new(ptr));
    }
    let id = begin_function(module, ctx, symbol, sig)?;
    {
        let mut b = FunctionBuilder::new(&mut ctx.func, fctx);
        let mut e = Emitter {
            b: &mut b,
            module,
            callees: FxHashMap::default(),
            ptr,
            lanes: mode.lanes,
            inline_math: mode.inline_math,
            fma: mode.fma,
            pair_calls: mode.pair_calls && mode.lanes == Lanes::One && !mode.inline_math,
            inline_pairs: mode.inline_pairs,
            fallback: None,
            helper_out: None,
            now: 0,
            born: FxHashMap::default(),
            remat: REMAT_DISTANCE,
        };
        e.body(f, plan, c)?;
        b.finalize(module.target_config());
    }
    finish_function(module, ctx, id)?;
    Ok(id)
}

/// An input element used again more than this many instructions after it was loaded is loaded
/// again rather than kept in a register: Cranelift does not rematerialize loads, so a long-lived
/// one costs a spill store and a reload anyway, and holds a register in between. Measured on the
/// tutorial's rhs kernel (callgrind, Tsit5 run): 1575 → 1530 instructions per scalar evaluation,
/// 2596 → 2564 per two-lane one; 10, 25, 50 and 200 saved less than 100.
const REMAT_DISTANCE: usize = 100;

struct Emitter<'a, 'b, 'm> {
    b: &'a mut FunctionBuilder<'b>,
    module: &'m mut JITModule,
    callees: FxHashMap<Callee, FuncRef>,
    ptr: Type,
    lanes: Lanes,
    inline_math: bool,
    fma: bool,
    pair_calls: bool,
    /// Paired calls inline, whatever their kind ([`Mode::inline_pairs`]).
    inline_pairs: bool,
    /// In a two-lane helper: the `preserve_all` helper that calls the library per lane for
    /// [`Emitter::with_fallback`] (instead of calling it directly).
    fallback: Option<(FuncRef, CValue)>,
    /// The stack slot paired calls' helpers write their results to (created on first use).
    helper_out: Option<StackSlot>,
    /// Index of the instruction being emitted.
    now: usize,
    /// Where each input load's machine value was last emitted.
    born: FxHashMap<usize, usize>,
    /// Distance in instructions beyond which an input load is emitted again
    /// ([`REMAT_DISTANCE`]; `usize::MAX` in helpers, which load nothing).
    remat: usize,
}

type CValue = cranelift_codegen::ir::Value;

impl<'b> Emitter<'_, 'b, '_> {
    fn ty(&self) -> Type {
        self.lanes.float()
    }

    fn stride(&self) -> i32 {
        match self.lanes {
            Lanes::One => 8,
            Lanes::Two => 16,
        }
    }

    /// Flags for element accesses: never trapping; aligned only for scalars (a pair of doubles is
    /// 8-byte aligned).
    fn elem_flags(&self) -> MemFlagsData {
        match self.lanes {
            Lanes::One => MemFlagsData::trusted(),
            Lanes::Two => MemFlagsData::new().with_notrap(),
        }
    }

    fn callee(&mut self, c: Callee) -> Result<FuncRef> {
        if let Some(&r) = self.callees.get(&c) {
            return Ok(r);
        }
        let mut sig: Signature = self.module.make_signature();
        let (name, nargs, nrets) = match c {
            Callee::One(n) => (n, 1, 1),
            Callee::Two(n) => (n, 2, 1),
            Callee::SinCos => (math::SINCOS, 1, 2),
            Callee::Helper(name) => {
                let sig = helper_signature(self.module);
                let id = self
                    .module
                    .declare_function(name, Linkage::Import, &sig)
                    .map_err(codegen_err)?;
                let r = self.module.declare_func_in_func(id, self.b.func);
                self.callees.insert(c, r);
                return Ok(r);
            }
        };
        for _ in 0..nargs {
            sig.params.push(AbiParam::new(types::F64));
        }
        for _ in 0..nrets {
            sig.returns.push(AbiParam::new(types::F64));
        }
        let id = self
            .module
            .declare_function(name, Linkage::Import, &sig)
            .map_err(codegen_err)?;
        let r = self.module.declare_func_in_func(id, self.b.func);
        self.callees.insert(c, r);
        Ok(r)
    }

    /// Calls a scalar function on each lane of `args`, returning its results per lane combined.
    fn call(&mut self, c: Callee, args: &[CValue]) -> Result<Vec<CValue>> {
        let r = self.callee(c)?;
        match self.lanes {
            Lanes::One => {
                let inst = self.b.ins().call(r, args);
                Ok(self.b.inst_results(inst).to_vec())
            }
            Lanes::Two => {
                let mut per_lane: Vec<Vec<CValue>> = Vec::with_capacity(2);
                for lane in 0..2u8 {
                    let a: Vec<CValue> = args
                        .iter()
                        .map(|&v| self.b.ins().extractlane(v, lane))
                        .collect();
                    let inst = self.b.ins().call(r, &a);
                    per_lane.push(self.b.inst_results(inst).to_vec());
                }
                Ok((0..per_lane[0].len())
                    .map(|k| {
                        let v = self.b.ins().scalar_to_vector(types::F64X2, per_lane[0][k]);
                        self.b.ins().insertlane(v, per_lane[1][k], 1)
                    })
                    .collect())
            }
        }
    }

    fn vm(&mut self) -> Vm<'_, 'b> {
        Vm {
            b: &mut *self.b,
            lanes: self.lanes,
            fma: self.fma,
        }
    }

    /// An inline `exp`, `log`, `tanh`, `asinh`, `sin` or `cos` (the last two with the library fallback for
    /// huge arguments).
    fn inline_call(&mut self, g: MathFn, x: CValue) -> Result<CValue> {
        Ok(match g {
            MathFn::Exp => self.vm().exp(x),
            MathFn::Log => self.vm().log(x),
            MathFn::Tanh => self.vm().tanh(x),
            MathFn::Asinh => self.vm().asinh(x),
            MathFn::Sin | MathFn::Cos => {
                let (s, c, big) = self.vm().sincos(x);
                let v = if g == MathFn::Sin { s } else { c };
                self.with_fallback(Callee::One(math::symbol(g)), x, big, &[v])?[0]
            }
            _ => return Err(codegen_err(format!("no inline {}", g.name()))),
        })
    }

    /// The inline results `inline` of a function of `x`, except in lanes where `big` holds (the
    /// argument is outside the inline code's range): there the library function `c` is called.
    /// A branch skips the (cold) calls unless some lane needs them.
    fn with_fallback(
        &mut self,
        c: Callee,
        x: CValue,
        big: CValue,
        inline: &[CValue],
    ) -> Result<Vec<CValue>> {
        let any = self.vm().any(big);
        let slow = self.b.create_block();
        let merge = self.b.create_block();
        let ty = self.ty();
        let mut params = Vec::with_capacity(inline.len());
        for _ in inline {
            params.push(self.b.append_block_param(merge, ty));
        }
        let fast_args: Vec<BlockArg> = inline.iter().map(|&v| BlockArg::Value(v)).collect();
        self.b.ins().brif(any, slow, &[], merge, &fast_args);
        self.b.set_cold_block(slow);
        self.b.switch_to_block(slow);
        self.b.seal_block(slow);
        // A register-preserving helper when there is one: a two-lane helper's own fallback, or
        // in a kernel on two lanes the per-lane library helper ([`fallback_helper_symbol`]).
        let helper = match (self.fallback, self.lanes, fallback_helper_symbol(c)) {
            (Some(h), ..) => Some(h),
            (None, Lanes::Two, Some(name)) => {
                Some((self.callee(Callee::Helper(name))?, self.helper_out()))
            }
            _ => None,
        };
        let called = match helper {
            Some((r, out)) => {
                self.b.ins().call(r, &[x, out]);
                let flags = MemFlagsData::trusted();
                (0..inline.len())
                    .map(|k| self.b.ins().load(types::F64X2, flags, out, 16 * k as i32))
                    .collect()
            }
            None => self.call(c, &[x])?,
        };
        let mut slow_args = Vec::with_capacity(inline.len());
        for (&r, &v) in called.iter().zip(inline) {
            let r = match self.lanes {
                Lanes::One => r,
                Lanes::Two => self.vm().blend(big, r, v),
            };
            slow_args.push(BlockArg::Value(r));
        }
        self.b.ins().jump(merge, &slow_args);
        self.b.switch_to_block(merge);
        self.b.seal_block(merge);
        Ok(params)
    }

    /// One two-lane evaluation of two scalar calls of the kind of `inst`
    /// ([`pair_key`](crate::passes::pair_key)), with arguments `a` and `b`, inline
    /// ([`PairKind::inline`]) or by a call of the kind's `preserve_all` helper
    /// ([`crate::helpers`]): the results as `(for a, for b)`, one pair per result
    /// (`[sin, cos]` for a `sincos`). The lanes are independent and the helper runs the same
    /// code, so each result is what the two-lane kernel computes for that argument.
    fn paired(&mut self, inst: Inst, a: CValue, b: CValue) -> Result<Vec<(CValue, CValue)>> {
        let kind = PairKind::of(inst).ok_or_else(|| codegen_err("only calls pair"))?;
        // [a, b] as a splat of `a` with lane 1 replaced: two instructions on x86-64 (a shuffle and
        // `vmovlhps`), where `scalar_to_vector` first zeroes the register.
        let x = self.b.ins().splat(types::F64X2, a);
        let x = self.b.ins().insertlane(x, b, 1);
        if kind.inline() || self.inline_pairs {
            let saved = self.lanes;
            self.lanes = Lanes::Two;
            let r = self.pair_math(kind, x);
            self.lanes = saved;
            return Ok(r?
                .into_iter()
                .map(|v| {
                    (
                        self.b.ins().extractlane(v, 0),
                        self.b.ins().extractlane(v, 1),
                    )
                })
                .collect());
        }
        let r = self.callee(Callee::Helper(kind.symbol()))?;
        let out = self.helper_out();
        self.b.ins().call(r, &[x, out]);
        Ok((0..kind.results() as i32)
            .map(|k| {
                let flags = MemFlagsData::trusted();
                (
                    self.b.ins().load(types::F64, flags, out, 16 * k),
                    self.b.ins().load(types::F64, flags, out, 16 * k + 8),
                )
            })
            .collect())
    }

    /// The two-lane evaluation of `kind` at `x` (in two-lane mode): the body of its helper
    /// ([`crate::helpers`]) and the inline code of a pair ([`PairKind::inline`]), so both
    /// compute the same.
    fn pair_math(&mut self, kind: PairKind, x: CValue) -> Result<Vec<CValue>> {
        match kind {
            PairKind::Call(g) => self.inline_call(g, x).map(|v| vec![v]),
            PairKind::SinCos => {
                let (s, c, big) = self.vm().sincos(x);
                self.with_fallback(Callee::SinCos, x, big, &[s, c])
            }
        }
    }

    /// The address of the buffer helpers write their results to ([`helper_signature`]): a stack
    /// slot of this function, created on first use.
    fn helper_out(&mut self) -> CValue {
        let slot = match self.helper_out {
            Some(slot) => slot,
            None => {
                let data = StackSlotData::new(StackSlotKind::ExplicitSlot, HELPER_OUT, 4);
                let slot = self.b.create_sized_stack_slot(data);
                self.helper_out = Some(slot);
                slot
            }
        };
        self.b.ins().stack_addr(self.ptr, slot, 0)
    }

    /// A constant: `f64const`, or for two lanes a 128-bit constant-pool load (which instructions
    /// can take as a memory operand, unlike a splat).
    fn constant(&mut self, c: f64) -> CValue {
        self.vm().c(c)
    }

    /// `if cond { a } else { b }` where `cond` is an `fcmp` result (a mask per lane for vectors;
    /// two lanes branch on it, see [`Vm::sel_many`]).
    fn choose(&mut self, cond: CValue, a: CValue, b: CValue) -> CValue {
        match self.lanes {
            Lanes::One => self.b.ins().select(cond, a, b),
            Lanes::Two => self.vm().sel(cond, a, b),
        }
    }

    /// x86's `maxpd a, b` (`b < a ? a : b`, so `b` if either is NaN or they are equal), in the
    /// one CLIF form the x86-64 backend lowers to that single instruction.
    fn x86_max(&mut self, a: CValue, b: CValue) -> CValue {
        let lt = self.b.ins().fcmp(FloatCC::LessThan, b, a);
        let m = self.b.ins().bitcast(types::F64X2, MemFlagsData::new(), lt);
        self.b.ins().bitselect(m, a, b)
    }

    /// x86's `minpd a, b` (`a < b ? a : b`), likewise.
    fn x86_min(&mut self, a: CValue, b: CValue) -> CValue {
        let lt = self.b.ins().fcmp(FloatCC::LessThan, a, b);
        let m = self.b.ins().bitcast(types::F64X2, MemFlagsData::new(), lt);
        self.b.ins().bitselect(m, a, b)
    }

    /// IEEE 754-2019 `minimum`/`maximum` of two lanes in 3 and 5 instructions (Cranelift's own
    /// `fmin`/`fmax` on `f64x2` take 7 and canonicalize NaN payloads, which the kernels need not:
    /// the NaN's payload is unspecified, as it is for the scalar code). With `m1 = minpd(a, b)`,
    /// `m2 = minpd(b, a)`: equal where the inputs are ordered and distinct; for `±0` they are the
    /// two zeros, whose OR is `-0`; with a NaN one of them is it, and the OR keeps an all-ones
    /// exponent and a nonzero mantissa: a NaN. For the maximum the AND of the two `maxpd` gives
    /// `+0` from `±0`, and the unordered mask ORed in makes NaN lanes all ones (a NaN).
    fn min_max(&mut self, max: bool, a: CValue, b: CValue) -> CValue {
        if max {
            let m1 = self.x86_max(a, b);
            let m2 = self.x86_max(b, a);
            let both = self.b.ins().band(m1, m2);
            let uno = self.b.ins().fcmp(FloatCC::Unordered, a, b);
            let uno = self.b.ins().bitcast(types::F64X2, MemFlagsData::new(), uno);
            self.b.ins().bor(both, uno)
        } else {
            let m1 = self.x86_min(a, b);
            let m2 = self.x86_min(b, a);
            self.b.ins().bor(m1, m2)
        }
    }

    fn body(&mut self, f: &Function, plan: &Plan, c: usize) -> Result<()> {
        let entry = self.b.create_block();
        self.b.append_block_params_for_function_params(entry);
        self.b.switch_to_block(entry);
        self.b.seal_block(entry);
        let (in_pp, out_pp, scratch) = {
            let p = self.b.block_params(entry);
            (p[0], p[1], p[2])
        };
        let store_flags = self.elem_flags();
        let range = plan.chunks[c].clone();

        // Stores happen right after the stored value is defined, to keep live ranges short.
        let mut stores: FxHashMap<usize, Vec<(usize, usize)>> = FxHashMap::default();
        for (j, res) in f.results.iter().enumerate() {
            for (k, v) in res.iter().enumerate() {
                let constant = matches!(f.insts[v.index()], Inst::Const(_));
                if range.contains(&v.index()) && (plan.store_constants || !constant) {
                    stores.entry(v.index()).or_default().push((j, k));
                }
            }
        }
        let mut in_ptr: Vec<Option<CValue>> = vec![None; f.inputs.len()];
        let mut out_ptr: Vec<Option<CValue>> = vec![None; f.outputs.len()];
        // Values available in this chunk: defined here, or brought in (leaf or scratch).
        let mut vals: FxHashMap<usize, CValue> = FxHashMap::default();
        let cc = |c: Cmp| match c {
            Cmp::Lt => FloatCC::LessThan,
            Cmp::Le => FloatCC::LessThanOrEqual,
            Cmp::Gt => FloatCC::GreaterThan,
            Cmp::Ge => FloatCC::GreaterThanOrEqual,
        };
        let no_stores: Vec<(usize, usize)> = Vec::new();
        let mut i = range.start;
        while i < range.end {
            let inst = f.insts[i];
            self.now = i;
            let mut args: [CValue; 4] = [CValue::from_u32(0); 4];
            let mut nargs = 0;
            let mut arg_err = None;
            inst.for_each_arg(|a| {
                if matches!(inst, Inst::CosOf(_)) {
                    return;
                }
                match self.operand(f, plan, &range, &mut vals, &mut in_ptr, in_pp, scratch, a) {
                    Ok(v) => args[nargs] = v,
                    Err(e) => arg_err = Some(e),
                }
                nargs += 1;
            });
            if let Some(e) = arg_err {
                return Err(e);
            }
            if let Some(g) = partner(f, i, range.end).filter(|_| self.pair_calls) {
                let l = g - i;
                let mut b_arg = None;
                f.insts[g].for_each_arg(|a| b_arg = Some(a));
                if let Some(b_arg) = b_arg {
                    let b = self.operand(
                        f,
                        plan,
                        &range,
                        &mut vals,
                        &mut in_ptr,
                        in_pp,
                        scratch,
                        b_arg,
                    )?;
                    let r = self.paired(inst, args[0], b)?;
                    for (k, &(v0, v1)) in r.iter().enumerate() {
                        for (at, v) in [(i + k, v0), (g + k, v1)] {
                            self.define_value(
                                at,
                                v,
                                plan,
                                &mut vals,
                                scratch,
                                stores.get(&at).unwrap_or(&no_stores),
                                &mut out_ptr,
                                out_pp,
                                store_flags,
                            );
                        }
                    }
                    i = g + l;
                    continue;
                }
            }
            let value = match inst {
                // One lane: a constant read once stays an `f64const`, which the x86-64 backend
                // folds into its user as a constant-pool operand; one read more often is loaded
                // from the pool into a register (one instruction) instead of built in a
                // general register and moved over (`movabs` + `movq`, Cranelift's `f64const`).
                Inst::Const(F64(x)) if self.lanes == Lanes::One && plan.uses[i] > 1 => {
                    self.vm().pooled(x.to_bits())
                }
                Inst::Const(F64(x)) => self.constant(x),
                Inst::Load { array, index } => {
                    self.born.insert(i, i);
                    self.load_input(&mut in_ptr, in_pp, array as usize, index as usize)
                }
                Inst::Unary(op, _) => {
                    let a = args[0];
                    match op {
                        // `fneg` stays: the backend folds one feeding an `fma` into `vfnmadd`.
                        UnaryOp::Neg => self.b.ins().fneg(a),
                        UnaryOp::Abs => self.vm().abs(a),
                        UnaryOp::Sqrt => self.b.ins().sqrt(a),
                        UnaryOp::Sign => {
                            let zero = self.constant(0.0);
                            let one = self.constant(1.0);
                            let minus_one = self.constant(-1.0);
                            let gt = self.b.ins().fcmp(FloatCC::GreaterThan, a, zero);
                            let lt = self.b.ins().fcmp(FloatCC::LessThan, a, zero);
                            let z = self.b.ins().fmul(a, zero); // ±0 stays, NaN stays
                            let neg = self.choose(lt, minus_one, z);
                            self.choose(gt, one, neg)
                        }
                    }
                }
                Inst::Binary(op @ (BinaryOp::Min | BinaryOp::Max), ..)
                    if self.lanes == Lanes::Two =>
                {
                    self.min_max(op == BinaryOp::Max, args[0], args[1])
                }
                Inst::Binary(op, ..) => {
                    let (a, c) = (args[0], args[1]);
                    let ins = self.b.ins();
                    match op {
                        BinaryOp::Add => ins.fadd(a, c),
                        BinaryOp::Sub => ins.fsub(a, c),
                        BinaryOp::Mul => ins.fmul(a, c),
                        BinaryOp::Div => ins.fdiv(a, c),
                        BinaryOp::Min => ins.fmin(a, c),
                        BinaryOp::Max => ins.fmax(a, c),
                    }
                }
                Inst::MulAdd(..) if self.fma || self.lanes == Lanes::One => {
                    // Without a hardware FMA Cranelift calls the library's `fma` (exact, slow).
                    self.b.ins().fma(args[0], args[1], args[2])
                }
                Inst::MulAdd(..) => {
                    // Two lanes without a hardware FMA: the library's `fma` per lane.
                    let lane = |e: &mut Self, l: u8| {
                        let [a, b, c] =
                            [args[0], args[1], args[2]].map(|v| e.b.ins().extractlane(v, l));
                        e.b.ins().fma(a, b, c)
                    };
                    let (l0, l1) = (lane(self, 0), lane(self, 1));
                    let v = self.b.ins().scalar_to_vector(types::F64X2, l0);
                    self.b.ins().insertlane(v, l1, 1)
                }
                Inst::Call(g, _) if self.inline_math && has_inline(g) => {
                    self.inline_call(g, args[0])?
                }
                Inst::Call(g, _) => self.call(Callee::One(math::symbol(g)), &args[..1])?[0],
                Inst::Call2(g, ..) => self.call(Callee::Two(math::symbol2(g)), &args[..2])?[0],
                Inst::SinCos(_) => {
                    let r = if self.inline_math {
                        let (s, c, big) = self.vm().sincos(args[0]);
                        self.with_fallback(Callee::SinCos, args[0], big, &[s, c])?
                    } else {
                        self.call(Callee::SinCos, &args[..1])?
                    };
                    // The sine is this value; the cosine is the `cos.of` right after.
                    self.define_value(
                        i,
                        r[0],
                        plan,
                        &mut vals,
                        scratch,
                        stores.get(&i).unwrap_or(&no_stores),
                        &mut out_ptr,
                        out_pp,
                        store_flags,
                    );
                    i += 1;
                    debug_assert!(matches!(f.insts[i], Inst::CosOf(_)));
                    r[1]
                }
                Inst::CosOf(_) => unreachable!("cos.of follows its sincos"),
                Inst::Select {
                    cmp,
                    then,
                    otherwise,
                    ..
                } => {
                    let cond = self.b.ins().fcmp(cc(cmp), args[0], args[1]);
                    // Two lanes, an arm +0.0 (all bits zero): the other arm and-ed with the lane
                    // mask (or its complement), no branch (the rhs kernel's pivot verdict and the
                    // force-length curves' `max(·, 0)`-like selects).
                    let zero = |v: Value| is_plus_zero(&f.insts[v.index()]);
                    let (then_zero, else_zero) = (zero(then), zero(otherwise));
                    if self.lanes == Lanes::Two && (then_zero || else_zero) {
                        let flags = MemFlagsData::new();
                        let m = self.b.ins().bitcast(types::F64X2, flags, cond);
                        if else_zero {
                            self.b.ins().band(m, args[2])
                        } else {
                            self.b.ins().band_not(args[3], m)
                        }
                    } else {
                        self.choose(cond, args[2], args[3])
                    }
                }
            };
            self.define_value(
                i,
                value,
                plan,
                &mut vals,
                scratch,
                stores.get(&i).unwrap_or(&no_stores),
                &mut out_ptr,
                out_pp,
                store_flags,
            );
            i += 1;
        }
        self.b.ins().return_(&[]);
        Ok(())
    }

    /// Records `value` as the result of instruction `i`: stores it to its outputs and, if a later
    /// chunk uses it, to its scratch slot.
    #[allow(clippy::too_many_arguments)]
    fn define_value(
        &mut self,
        i: usize,
        value: CValue,
        plan: &Plan,
        vals: &mut FxHashMap<usize, CValue>,
        scratch: CValue,
        stores: &[(usize, usize)],
        out_ptr: &mut [Option<CValue>],
        out_pp: CValue,
        store_flags: MemFlagsData,
    ) {
        vals.insert(i, value);
        self.store_all(stores, out_ptr, out_pp, value, store_flags);
        if let Some(k) = plan.slot[i] {
            let (off, flags) = (self.stride() * k as i32, self.elem_flags());
            self.b.ins().store(flags, value, scratch, off);
        }
    }

    /// Element `index` of input array `a` (its pointer loaded from the table on first use).
    fn load_input(
        &mut self,
        in_ptr: &mut [Option<CValue>],
        in_pp: CValue,
        a: usize,
        index: usize,
    ) -> CValue {
        let p = match in_ptr[a] {
            Some(p) => p,
            None => {
                let table_flags = MemFlagsData::trusted().with_readonly();
                let p = self
                    .b
                    .ins()
                    .load(self.ptr, table_flags, in_pp, 8 * a as i32);
                in_ptr[a] = Some(p);
                p
            }
        };
        let (ty, stride, flags) = (self.ty(), self.stride(), self.elem_flags().with_readonly());
        self.b.ins().load(ty, flags, p, stride * index as i32)
    }

    /// The machine value of operand `a`: defined in this chunk, or a constant or load repeated
    /// here, or read from scratch.
    #[allow(clippy::too_many_arguments)]
    fn operand(
        &mut self,
        f: &Function,
        plan: &Plan,
        range: &Range<usize>,
        vals: &mut FxHashMap<usize, CValue>,
        in_ptr: &mut [Option<CValue>],
        in_pp: CValue,
        scratch: CValue,
        a: crate::ir::Value,
    ) -> Result<CValue> {
        let ai = a.index();
        // Two lanes: a constant is re-emitted at each use (a single-use constant-pool operand, see
        // `Vm::c`) rather than kept live in a vector register that would be spilled.
        if let (Lanes::Two, Inst::Const(F64(x))) = (self.lanes, f.insts[ai]) {
            return Ok(self.constant(x));
        }
        let is_load = matches!(f.insts[ai], Inst::Load { .. });
        if let Some(&v) = vals.get(&ai) {
            let born = self.born.get(&ai).copied().unwrap_or(self.now);
            if !is_load || self.now - born <= self.remat {
                return Ok(v);
            }
        }
        debug_assert!(
            is_load || !range.contains(&ai),
            "operand defined later in its chunk"
        );
        let v = match f.insts[ai] {
            Inst::Const(F64(x)) => self.constant(x),
            Inst::Load { array, index } => {
                self.load_input(in_ptr, in_pp, array as usize, index as usize)
            }
            _ => {
                let k = plan.slot[ai]
                    .ok_or_else(|| codegen_err("value crosses chunks without a slot"))?;
                let flags = self.elem_flags().with_readonly();
                let ty = self.ty();
                let off = self.stride() * k as i32;
                self.b.ins().load(ty, flags, scratch, off)
            }
        };
        vals.insert(ai, v);
        self.born.insert(ai, self.now);
        Ok(v)
    }

    fn store_all(
        &mut self,
        targets: &[(usize, usize)],
        out_ptr: &mut [Option<CValue>],
        out_pp: CValue,
        value: CValue,
        flags: MemFlagsData,
    ) {
        for &(j, k) in targets {
            let p = match out_ptr[j] {
                Some(p) => p,
                None => {
                    let flags = MemFlagsData::trusted().with_readonly();
                    let p = self.b.ins().load(self.ptr, flags, out_pp, 8 * j as i32);
                    out_ptr[j] = Some(p);
                    p
                }
            };
            let off = self.stride() * k as i32;
            self.b.ins().store(flags, value, p, off);
        }
    }
}
