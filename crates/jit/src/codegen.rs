//! Cranelift code generation for one IR [`Function`], scalar or two-lane (`f64x2`).
//!
//! Generated signature (the platform C convention): `fn(inputs: *const *const f64,
//! outputs: *const *mut f64)`. `inputs[i]` points at input array `i`, `outputs[j]` at output array
//! `j`. In the two-lane variant element `k` of every array is the pair at `[2k, 2k + 1]` (lane 0,
//! lane 1), so an array of `n` elements holds `2n` doubles.

use cranelift_codegen::Context;
use cranelift_codegen::ir::condcodes::FloatCC;
use cranelift_codegen::ir::{
    AbiParam, FuncRef, InstBuilder, MemFlagsData, Signature, Type, UserFuncName, types,
};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};
use cranelift_jit::JITModule;
use cranelift_module::{FuncId, Linkage, Module};
use sinew_sym::{Cmp, FxHashMap};

use crate::error::{JitError, Result};
use crate::ir::{F64, Function, Inst};
use crate::math;
use crate::op::{BinaryOp, UnaryOp};

/// Scalar or two lanes at once.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Lanes {
    One,
    Two,
}

pub(crate) fn codegen_err(e: impl std::fmt::Display) -> JitError {
    JitError::Codegen(e.to_string())
}

/// Which imported function a call goes to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Callee {
    One(&'static str),
    Two(&'static str),
    SinCos,
}

/// Declares, defines and returns the id of a function computing `f`.
pub(crate) fn define(
    module: &mut JITModule,
    ctx: &mut Context,
    fctx: &mut FunctionBuilderContext,
    f: &Function,
    symbol: &str,
    lanes: Lanes,
) -> Result<FuncId> {
    let ptr = module.target_config().pointer_type();
    let mut sig = module.make_signature();
    sig.params.push(AbiParam::new(ptr));
    sig.params.push(AbiParam::new(ptr));
    let id = module
        .declare_function(symbol, Linkage::Local, &sig)
        .map_err(codegen_err)?;
    module.clear_context(ctx);
    ctx.func.signature = sig;
    ctx.func.name = UserFuncName::user(0, id.as_u32());
    {
        let mut b = FunctionBuilder::new(&mut ctx.func, fctx);
        let mut e = Emitter {
            b: &mut b,
            module,
            callees: FxHashMap::default(),
            ptr,
            lanes,
        };
        e.body(f)?;
        b.finalize(module.target_config());
    }
    module.define_function(id, ctx).map_err(|err| match err {
        cranelift_module::ModuleError::Compilation(c) => JitError::Codegen(format!("{c:?}")),
        other => codegen_err(other),
    })?;
    module.clear_context(ctx);
    Ok(id)
}

fn get(vals: &[CValue], x: crate::ir::Value) -> CValue {
    vals[x.index()]
}

struct Emitter<'a, 'b, 'm> {
    b: &'a mut FunctionBuilder<'b>,
    module: &'m mut JITModule,
    callees: FxHashMap<Callee, FuncRef>,
    ptr: Type,
    lanes: Lanes,
}

type CValue = cranelift_codegen::ir::Value;

impl Emitter<'_, '_, '_> {
    fn ty(&self) -> Type {
        match self.lanes {
            Lanes::One => types::F64,
            Lanes::Two => types::F64X2,
        }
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

    fn constant(&mut self, c: f64) -> CValue {
        let s = self.b.ins().f64const(c);
        match self.lanes {
            Lanes::One => s,
            Lanes::Two => self.b.ins().splat(types::F64X2, s),
        }
    }

    /// `if cond { a } else { b }` where `cond` is an `fcmp` result (a mask per lane for vectors).
    fn choose(&mut self, cond: CValue, a: CValue, b: CValue) -> CValue {
        match self.lanes {
            Lanes::One => self.b.ins().select(cond, a, b),
            Lanes::Two => {
                let mask = self
                    .b
                    .ins()
                    .bitcast(types::F64X2, MemFlagsData::new(), cond);
                self.b.ins().bitselect(mask, a, b)
            }
        }
    }

    fn body(&mut self, f: &Function) -> Result<()> {
        let entry = self.b.create_block();
        self.b.append_block_params_for_function_params(entry);
        self.b.switch_to_block(entry);
        self.b.seal_block(entry);
        let (in_pp, out_pp) = {
            let p = self.b.block_params(entry);
            (p[0], p[1])
        };
        let table_flags = MemFlagsData::trusted().with_readonly();
        let load_flags = self.elem_flags().with_readonly();
        let store_flags = self.elem_flags();
        let (ty, stride) = (self.ty(), self.stride());

        // Stores happen right after the stored value is defined, to keep live ranges short.
        let mut stores: Vec<Vec<(usize, usize)>> = vec![Vec::new(); f.insts.len()];
        for (j, res) in f.results.iter().enumerate() {
            for (k, v) in res.iter().enumerate() {
                stores[v.index()].push((j, k));
            }
        }
        let mut in_ptr: Vec<Option<CValue>> = vec![None; f.inputs.len()];
        let mut out_ptr: Vec<Option<CValue>> = vec![None; f.outputs.len()];
        let mut vals: Vec<CValue> = Vec::with_capacity(f.insts.len());
        let cc = |c: Cmp| match c {
            Cmp::Lt => FloatCC::LessThan,
            Cmp::Le => FloatCC::LessThanOrEqual,
            Cmp::Gt => FloatCC::GreaterThan,
            Cmp::Ge => FloatCC::GreaterThanOrEqual,
        };
        let mut i = 0;
        while i < f.insts.len() {
            let value = match f.insts[i] {
                Inst::Const(F64(c)) => self.constant(c),
                Inst::Load { array, index } => {
                    let a = array as usize;
                    let p = match in_ptr[a] {
                        Some(p) => p,
                        None => {
                            let p = self
                                .b
                                .ins()
                                .load(self.ptr, table_flags, in_pp, 8 * a as i32);
                            in_ptr[a] = Some(p);
                            p
                        }
                    };
                    self.b.ins().load(ty, load_flags, p, stride * index as i32)
                }
                Inst::Unary(op, a) => {
                    let a = get(&vals, a);
                    match op {
                        UnaryOp::Neg => self.b.ins().fneg(a),
                        UnaryOp::Abs => self.b.ins().fabs(a),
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
                Inst::Binary(op, a, c) => {
                    let (a, c) = (get(&vals, a), get(&vals, c));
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
                Inst::Call(g, a) => {
                    let a = get(&vals, a);
                    self.call(Callee::One(math::symbol(g)), &[a])?[0]
                }
                Inst::Call2(g, a, c) => {
                    let (a, c) = (get(&vals, a), get(&vals, c));
                    self.call(Callee::Two(math::symbol2(g)), &[a, c])?[0]
                }
                Inst::SinCos(a) => {
                    let a = get(&vals, a);
                    let r = self.call(Callee::SinCos, &[a])?;
                    // The sine is this value; the cosine is the `cos.of` right after.
                    vals.push(r[0]);
                    self.store_all(&stores[i], &mut out_ptr, out_pp, r[0], store_flags);
                    i += 1;
                    debug_assert!(matches!(f.insts[i], Inst::CosOf(_)));
                    r[1]
                }
                Inst::CosOf(_) => unreachable!("cos.of follows its sincos"),
                Inst::Select {
                    cmp,
                    lhs,
                    rhs,
                    then,
                    otherwise,
                } => {
                    let c = self.b.ins().fcmp(cc(cmp), get(&vals, lhs), get(&vals, rhs));
                    let (t, o) = (get(&vals, then), get(&vals, otherwise));
                    self.choose(c, t, o)
                }
            };
            vals.push(value);
            self.store_all(&stores[i], &mut out_ptr, out_pp, value, store_flags);
            i += 1;
        }
        self.b.ins().return_(&[]);
        Ok(())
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
