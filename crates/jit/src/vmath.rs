//! Inline `exp`, `log`, `sin`/`cos`/`sincos`, `tanh` and `asinh`, emitted as Cranelift IR for either one
//! lane (`f64`) or two (`f64x2`), so the two-lane kernels need no call (and no spill of every live
//! xmm register around it: all of them are caller-saved in System V).
//!
//! Every function is straight-line arithmetic: range reduction with integer tricks on the bit
//! pattern, a polynomial or rational kernel, then selects for special values ([`Vm::sel_rare`])
//! and the few data-dependent choices ([`Vm::sel`]); on two lanes a select branches on the lane
//! mask (blending only when the lanes disagree), on one lane it is Cranelift's `select`. The same
//! arithmetic is emitted for one and two lanes and a select's result does not depend on how it is
//! computed, so a two-lane kernel computes, lane by lane, exactly what the one-lane inline variant
//! computes (bit for bit). Polynomials use `fma`
//! only if the ISA has it ([`Vm::fma`]); the error-compensated steps never do.
//!
//! The algorithms and coefficients are those of Sun's fdlibm (as carried by musl and FreeBSD's
//! msun: `e_exp.c`, `e_log.c`, `e_rem_pio2.c`, `k_sin.c`, `k_cos.c`) and, for `tanh`, Cephes
//! (`tanh.c`, S. L. Moshier). Measured accuracy against Rust's `f64` methods (the glibc libm) is in
//! `tests/vmath.rs` (max ulp over 10^6 arguments per function, asserted there).
//!
//! `sin`/`cos` reduce exactly only for `|x| ≤` [`TRIG_INLINE_MAX`]; larger (and infinite)
//! arguments are flagged per lane and the code generator calls the scalar library function for
//! those lanes (see `codegen.rs`).

// The coefficients are quoted with the digits their sources print (fdlibm's 21 significant
// digits), so they can be checked against them; they round to the intended doubles.
#![allow(clippy::excessive_precision)]

use cranelift_codegen::entity::EntityRef;
use cranelift_codegen::ir::condcodes::{FloatCC, IntCC};
use cranelift_codegen::ir::{
    BlockArg, Constant, ConstantData, InstBuilder, MemFlagsData, Type, types,
};
use cranelift_frontend::FunctionBuilder;

use crate::lanes::Lanes;

type V = cranelift_codegen::ir::Value;

/// Largest `|x|` whose `sin`/`cos` the inline code computes: the three-part Cody–Waite reduction by
/// `π/2` is exact while the quadrant `n = round(x·2/π)` has at most 20 bits (`n·pio2_k` exact), as
/// in fdlibm's "medium" case (`|x| < 2^20·π/2 ≈ 1.6e6`); `1e6` keeps a margin.
pub(crate) const TRIG_INLINE_MAX: f64 = 1.0e6;

/// `1.5·2^52`: adding it to a double of magnitude below `2^51` rounds to an integer, which then sits
/// in the low mantissa bits (two's complement), so `bits(x + SHIFT) - bits(SHIFT)` is that integer.
const SHIFT: f64 = 6_755_399_441_055_744.0;

/// An emitter of inline math on one or two lanes.
pub(crate) struct Vm<'x, 'b> {
    pub(crate) b: &'x mut FunctionBuilder<'b>,
    pub(crate) lanes: Lanes,
    /// Use `fma` in polynomial evaluation (only when the ISA has a fused multiply-add; Cranelift
    /// would otherwise call a library routine).
    pub(crate) fma: bool,
}

impl Vm<'_, '_> {
    fn fty(&self) -> Type {
        self.lanes.float()
    }

    fn ity(&self) -> Type {
        self.lanes.int()
    }

    /// A float constant (a 128-bit constant-pool load for two lanes).
    pub(crate) fn c(&mut self, x: f64) -> V {
        match self.lanes {
            Lanes::One => self.b.ins().f64const(x),
            Lanes::Two => self.vconst(types::F64X2, x.to_bits()),
        }
    }

    /// An integer constant in every lane.
    fn ci(&mut self, x: u64) -> V {
        match self.lanes {
            Lanes::One => self.b.ins().iconst(types::I64, x as i64),
            Lanes::Two => self.vconst(types::I64X2, x),
        }
    }

    /// A vector constant under a fresh constant-pool handle. With the usual deduplicating `insert`,
    /// every use of, say, `2.0` would be one value live across the whole function, which the
    /// register allocator spills and reloads (vector constants are not rematerialized the way
    /// `f64const` is); a handle per use keeps each constant a load right before its user. The
    /// x86-64 backend of Cranelift 0.135 does not fold a `vconst` into the user's memory operand
    /// (nor a `load` whose value feeds, even indirectly, a value used twice), so each use costs
    /// one load instruction; a table of constants behind one base pointer measured no better.
    fn vconst(&mut self, ty: Type, lane_bits: u64) -> V {
        let mut bytes = lane_bits.to_le_bytes().to_vec();
        bytes.extend_from_slice(&lane_bits.to_le_bytes());
        let pool = &mut self.b.func.dfg.constants;
        let h = Constant::new(pool.len());
        pool.set(h, ConstantData::from(bytes));
        self.b.ins().vconst(ty, h)
    }

    /// `|a|`: the sign bit cleared with a constant-pool mask, one load and an `and` (Cranelift's
    /// own `fabs` builds its mask in two instructions: `movabs`+`movq`, or all-ones and a shift).
    pub(crate) fn abs(&mut self, a: V) -> V {
        let m = self.pooled(!(1u64 << 63));
        self.b.ins().band(a, m)
    }

    /// A float whose bits are `bits` in every lane, loaded from the constant pool (one lane: lane
    /// 0 of the 128-bit pool entry, still one load, where `f64const` is `movabs` + `movq`).
    pub(crate) fn pooled(&mut self, bits: u64) -> V {
        let v = self.vconst(types::F64X2, bits);
        match self.lanes {
            Lanes::One => self.b.ins().extractlane(v, 0),
            Lanes::Two => v,
        }
    }

    fn bits(&mut self, x: V) -> V {
        let t = self.ity();
        self.b.ins().bitcast(t, MemFlagsData::new(), x)
    }

    fn float(&mut self, i: V) -> V {
        let t = self.fty();
        self.b.ins().bitcast(t, MemFlagsData::new(), i)
    }

    fn add(&mut self, a: V, b: V) -> V {
        self.b.ins().fadd(a, b)
    }

    fn sub(&mut self, a: V, b: V) -> V {
        self.b.ins().fsub(a, b)
    }

    fn mul(&mut self, a: V, b: V) -> V {
        self.b.ins().fmul(a, b)
    }

    fn div(&mut self, a: V, b: V) -> V {
        self.b.ins().fdiv(a, b)
    }

    /// `a·k` for a constant `k`.
    fn mulc(&mut self, a: V, k: f64) -> V {
        let k = self.c(k);
        self.mul(a, k)
    }

    /// `a + k` for a constant `k`.
    fn addc(&mut self, a: V, k: f64) -> V {
        let k = self.c(k);
        self.add(a, k)
    }

    /// `a·b + c`, fused when the ISA has `fma`.
    fn mla(&mut self, a: V, b: V, c: V) -> V {
        if self.fma {
            self.b.ins().fma(a, b, c)
        } else {
            let p = self.mul(a, b);
            self.add(p, c)
        }
    }

    /// `Σ coef[i]·x^(n-1-i)` by Horner's rule (highest degree first).
    fn horner(&mut self, x: V, coef: &[f64]) -> V {
        let mut acc = self.c(coef[0]);
        for &k in &coef[1..] {
            let k = self.c(k);
            acc = self.mla(acc, x, k);
        }
        acc
    }

    fn iadd(&mut self, a: V, b: u64) -> V {
        let b = self.ci(b);
        self.b.ins().iadd(a, b)
    }

    fn band(&mut self, a: V, b: u64) -> V {
        let b = self.ci(b);
        self.b.ins().band(a, b)
    }

    fn shl(&mut self, a: V, s: i64) -> V {
        let s = self.b.ins().iconst(types::I64, s);
        self.b.ins().ishl(a, s)
    }

    fn ushr(&mut self, a: V, s: i64) -> V {
        let s = self.b.ins().iconst(types::I64, s);
        self.b.ins().ushr(a, s)
    }

    /// A float comparison with a constant: a condition for [`Vm::sel`].
    pub(crate) fn cmpc(&mut self, cc: FloatCC, a: V, k: f64) -> V {
        let k = self.c(k);
        self.b.ins().fcmp(cc, a, k)
    }

    /// `if cond { a } else { b }` for a comparison result (an `i8` for one lane, a lane mask for
    /// two). One lane: Cranelift's `select` (a branch on x86-64). Two lanes: branches on the
    /// lane mask too (see [`Vm::sel_many`]).
    pub(crate) fn sel(&mut self, cond: V, a: V, b: V) -> V {
        self.sel_many(cond, &[(a, b)], false)[0]
    }

    /// [`Vm::sel`] for a condition that is rarely true in any lane (a special argument: NaN,
    /// infinity, zero, overflow): two lanes branch once on "any lane true" to a cold block.
    pub(crate) fn sel_rare(&mut self, cond: V, a: V, b: V) -> V {
        self.sel_many(cond, &[(a, b)], true)[0]
    }

    /// `y` with each `(cond, v)` of `rare` applied in order (`y = if cond { v } else { y }`), for
    /// conditions rarely true in any lane (special arguments): the same result as that chain of
    /// [`Vm::sel_rare`], but two lanes test all conditions with one branch to one cold block
    /// (which applies the chain), so the usual path has one test instead of one per condition.
    pub(crate) fn sel_rare_chain(&mut self, rare: &[(V, V)], y: V) -> V {
        if self.lanes == Lanes::One {
            return rare
                .iter()
                .fold(y, |y, &(cond, v)| self.b.ins().select(cond, v, y));
        }
        let conds: Vec<V> = rare.iter().map(|&(cond, _)| cond).collect();
        self.rare_path(&conds, y, |vm| {
            rare.iter().fold(y, |y, &(cond, v)| vm.blend(cond, v, y))
        })
    }

    /// Two lanes: `fast`, unless any of `conds` holds (rarely, in any lane); then what `slow`
    /// computes, in a cold block, so the usual path pays one test and none of `slow`'s work.
    /// `slow` must give `fast`'s value wherever `fast` is right (it serves both lanes). One lane
    /// has no use for it: a caller there computes `slow`'s value alone (a `select` would compute
    /// both).
    fn rare_path(&mut self, conds: &[V], fast: V, slow: impl FnOnce(&mut Self) -> V) -> V {
        debug_assert!(self.lanes == Lanes::Two, "rare_path is for two lanes");
        let mut any = conds[0];
        for &c in &conds[1..] {
            any = self.b.ins().bor(any, c);
        }
        let any = self.b.ins().vany_true(any);
        let special = self.b.create_block();
        let merge = self.b.create_block();
        let param = self.b.append_block_param(merge, types::F64X2);
        self.b
            .ins()
            .brif(any, special, &[], merge, &[BlockArg::Value(fast)]);
        self.b.set_cold_block(special);
        self.b.switch_to_block(special);
        self.b.seal_block(special);
        let v = slow(self);
        self.b.ins().jump(merge, &[BlockArg::Value(v)]);
        // Every block `slow` made is cold too (its own selects branch), so the whole slow path
        // is laid out after the usual one: those blocks follow `special` in the layout.
        let mut block = Some(special);
        while let Some(k) = block {
            self.b.set_cold_block(k);
            block = self.b.func.layout.next_block(k);
        }
        self.b.switch_to_block(merge);
        self.b.seal_block(merge);
        param
    }

    /// `if cond { a } else { b }` lane by lane, with no branch: `select` on one lane, a blend on
    /// two (for cold paths, where the lanes may disagree).
    fn choose_lanes(&mut self, cond: V, a: V, b: V) -> V {
        match self.lanes {
            Lanes::One => self.b.ins().select(cond, a, b),
            Lanes::Two => self.blend(cond, a, b),
        }
    }

    /// The plain lane-wise select of two lanes: `bitselect` (a `blendv`) on the mask.
    pub(crate) fn blend(&mut self, cond: V, a: V, b: V) -> V {
        let mask = self
            .b
            .ins()
            .bitcast(types::F64X2, MemFlagsData::new(), cond);
        self.b.ins().bitselect(mask, a, b)
    }

    /// `if cond { a_i } else { b_i }` for each pair, one condition.
    ///
    /// Two lanes branch on the mask instead of blending: the usual case has both lanes agree, and
    /// a (predicted) branch takes the chosen operand with no data dependence on the comparison,
    /// where a blend waits for the comparison and adds its own latency to the dependence chain
    /// (measured on the tutorial rhs kernel with its partial-pivoting selects: 453 → 383 ns per
    /// call for the inline math's selects alone, 356 with the kernel's own; on the statically
    /// pivoted rhs, with the cheaper `min`/`max`, 458 → 349 ns, scalar 292 ns: interleaved minima,
    /// `benches/tutorial_kernel.rs`). Lanes that disagree blend in a cold block. With `rare` the condition is
    /// expected false in both lanes: one test of "any lane true"; otherwise the lane-mask bits are
    /// tested for all false, then all true. Results equal the blend's in every case.
    pub(crate) fn sel_many(&mut self, cond: V, pairs: &[(V, V)], rare: bool) -> Vec<V> {
        if self.lanes == Lanes::One {
            return pairs
                .iter()
                .map(|&(a, b)| self.b.ins().select(cond, a, b))
                .collect();
        }
        let mixed = self.b.create_block();
        let merge = self.b.create_block();
        let params: Vec<V> = pairs
            .iter()
            .map(|_| self.b.append_block_param(merge, types::F64X2))
            .collect();
        let falses: Vec<BlockArg> = pairs.iter().map(|&(_, b)| BlockArg::Value(b)).collect();
        if rare {
            let any = self.b.ins().vany_true(cond);
            self.b.ins().brif(any, mixed, &[], merge, &falses);
        } else {
            let bits = self.b.ins().vhigh_bits(types::I8, cond);
            let some = self.b.create_block();
            self.b.ins().brif(bits, some, &[], merge, &falses);
            self.b.switch_to_block(some);
            self.b.seal_block(some);
            let all = self.b.ins().icmp_imm_u(IntCC::Equal, bits, 0b11);
            let trues: Vec<BlockArg> = pairs.iter().map(|&(a, _)| BlockArg::Value(a)).collect();
            self.b.ins().brif(all, merge, &trues, mixed, &[]);
        }
        self.b.set_cold_block(mixed);
        self.b.switch_to_block(mixed);
        self.b.seal_block(mixed);
        let blended: Vec<BlockArg> = pairs
            .iter()
            .map(|&(a, b)| BlockArg::Value(self.blend(cond, a, b)))
            .collect();
        self.b.ins().jump(merge, &blended);
        self.b.switch_to_block(merge);
        self.b.seal_block(merge);
        params
    }

    /// A scalar `i8` condition true if `cond` holds in any lane (for a branch).
    pub(crate) fn any(&mut self, cond: V) -> V {
        match self.lanes {
            Lanes::One => cond,
            Lanes::Two => self.b.ins().vany_true(cond),
        }
    }

    /// `2^k` for integer lanes `k` with `-1022 ≤ k ≤ 1023`: the exponent field `(k + 1023) << 52`.
    fn pow2(&mut self, k: V) -> V {
        let e = self.iadd(k, 1023);
        let e = self.shl(e, 52);
        self.float(e)
    }

    /// `e^x` (fdlibm `e_exp.c`). Reduction `x = k·ln2 + r`, `|r| ≤ ln2/2`, with `ln2 = ln2_hi +
    /// ln2_lo` (`ln2_hi` has 32 significant bits, so `k·ln2_hi` and `x - k·ln2_hi` are exact). Then
    /// `e^r = 1 + 2r/(2 - c)` with `c = r - r²·P(r²)`, `P` of degree 4 in `r²` (fdlibm's P1..P5: the
    /// Remez fit `r·(e^r + 1)/(e^r - 1) ≈ 2 + r²·P(r²)`, error `< 2^-59`),
    /// evaluated as `1 - ((lo - r·c/(2-c)) - hi)`. The scaling by `2^k` is one product for
    /// `-708 ≤ x ≤ 709`; elsewhere (a cold path) it is split into `2^k1·2^k2` (`k1 = ⌊k/2⌋`), so
    /// results down to the subnormal range round once. `x > 709.78…` → `+∞`,
    /// `x < -745.13…` → `+0`, NaN → NaN.
    pub(crate) fn exp(&mut self, x: V) -> V {
        const INV_LN2: f64 = std::f64::consts::LOG2_E; // fdlibm's invln2, 0x3ff71547_652b82fe
        const LN2_HI: f64 = 6.931_471_803_691_238_164_90e-1;
        const LN2_LO: f64 = 1.908_214_929_270_587_700_02e-10;
        // The range of the usual path: `k = round(x/ln2)` within [-1021, 1023], 2^k normal.
        const FAST_MAX: f64 = 709.0;
        const FAST_MIN: f64 = -708.0;
        let inv = self.c(INV_LN2);
        let shift = self.c(SHIFT);
        let kd = self.mla(x, inv, shift);
        let kf = self.sub(kd, shift);
        let t = self.mulc(kf, LN2_HI);
        let hi = self.sub(x, t);
        let lo = self.mulc(kf, LN2_LO);
        let r = self.sub(hi, lo);
        let y = self.exp_kernel(r, hi, lo);
        let kb = self.bits(kd);
        if self.lanes == Lanes::One {
            return self.exp_scale(x, y, kb);
        }
        // Usual path, `-708 ≤ x ≤ 709` (so `-1021 ≤ k ≤ 1023`): one product with 2^k, whose
        // exponent field is `bits(kd) - bits(SHIFT) + 1023` (one integer add).
        let e = self.iadd(kb, 1023u64.wrapping_sub(SHIFT.to_bits()));
        let e = self.shl(e, 52);
        let s = self.float(e);
        let fast = self.mul(y, s);
        let high = self.cmpc(FloatCC::GreaterThan, x, FAST_MAX);
        let low = self.cmpc(FloatCC::LessThan, x, FAST_MIN);
        // Elsewhere (a cold path): 2^k = 2^k1 · 2^k2 with k1 = ⌊k/2⌋ (`+2048` keeps the shift
        // logical), so results down to the subnormal range round once; then overflow and
        // underflow. Where the usual path is exact the two agree bit for bit (each rounds
        // `y·2^k` once), so the cold path's result serves every lane.
        self.rare_path(&[high, low], fast, |vm| vm.exp_scale(x, y, kb))
    }

    /// `e^x = y·2^k` for every `x`, from `y = e^r` and `kb`, the bits of `kd` (see [`Vm::exp`]):
    /// `2^k = 2^k1 · 2^k2` with `k1 = ⌊k/2⌋` (`+2048` keeps the shift logical), so results down
    /// to the subnormal range round once; then overflow to `+∞` and underflow to `+0`.
    fn exp_scale(&mut self, x: V, y: V, kb: V) -> V {
        const OVERFLOW: f64 = 7.097_827_128_933_839_730_96e2;
        const UNDERFLOW: f64 = -7.451_332_191_019_411_084_20e2;
        let sb = self.ci(SHIFT.to_bits());
        let k = self.b.ins().isub(kb, sb);
        let k1 = self.iadd(k, 2048);
        let k1 = self.ushr(k1, 1);
        let k1 = self.iadd(k1, (-1024i64) as u64);
        let k2 = self.b.ins().isub(k, k1);
        let s1 = self.pow2(k1);
        let s2 = self.pow2(k2);
        let y = self.mul(y, s1);
        let y = self.mul(y, s2);
        let over = self.cmpc(FloatCC::GreaterThan, x, OVERFLOW);
        let inf = self.c(f64::INFINITY);
        let under = self.cmpc(FloatCC::LessThan, x, UNDERFLOW);
        let zero = self.c(0.0);
        let y = self.choose_lanes(over, inf, y);
        self.choose_lanes(under, zero, y)
    }

    /// fdlibm's `e^r` for `r = hi - lo`, `|r| ≤ ln2/2`: `1 - ((lo - r·c/(2-c)) - hi)`.
    fn exp_kernel(&mut self, r: V, hi: V, lo: V) -> V {
        const P: [f64; 5] = [
            4.138_136_797_057_238_460_39e-8,
            -1.653_390_220_546_525_153_90e-6,
            6.613_756_321_437_934_361_17e-5,
            -2.777_777_777_701_559_338_42e-3,
            1.666_666_666_666_660_190_37e-1,
        ];
        let t = self.mul(r, r);
        let p = self.horner(t, &P);
        let tp = self.mul(t, p);
        let c = self.sub(r, tp);
        let rc = self.mul(r, c);
        let two = self.c(2.0);
        let d = self.sub(two, c);
        let q = self.div(rc, d);
        let u = self.sub(lo, q);
        let u = self.sub(u, hi);
        let one = self.c(1.0);
        self.sub(one, u)
    }

    /// `ln x` (fdlibm/musl `log.c`). `x = 2^k·(1+f)` with `√2/2 < 1+f < √2` (integer arithmetic on
    /// the bit pattern; subnormals are first scaled by `2^54`); `s = f/(2+f)`,
    /// `ln(1+f) = f - hfsq + s·(hfsq + R(s²))`, `hfsq = f²/2`, `R` of degree 7 in `s²` (Remez, error
    /// `< 2^-58.45`); `ln x = k·ln2_hi + (ln(1+f) + k·ln2_lo)`. `ln 0 = -∞`, `ln(x<0) = NaN`,
    /// `ln ∞ = ∞`, NaN → NaN.
    pub(crate) fn log(&mut self, x: V) -> V {
        if self.lanes == Lanes::One {
            return self.log_full(x);
        }
        // Usual path, a finite normal `x > 0`: no subnormal scaling, no special values.
        let fast = self.log_core(x, None);
        let min = self.c(f64::MIN_POSITIVE);
        let low = self.b.ins().fcmp(FloatCC::UnorderedOrLessThan, x, min);
        let high = self.cmpc(FloatCC::GreaterThan, x, f64::MAX);
        self.rare_path(&[low, high], fast, |vm| vm.log_full(x))
    }

    /// [`Vm::log`] for every `x`: subnormals scaled by `2^54` first, then the special values
    /// (`ln 0 = -∞`, `ln(x<0) = NaN`, `ln ∞ = ∞`, NaN → NaN). For a normal `x` it computes what
    /// the usual path does, bit for bit (the scaling and the selects leave `x` as it is).
    fn log_full(&mut self, x: V) -> V {
        let sub = self.cmpc(FloatCC::LessThan, x, f64::MIN_POSITIVE);
        let scaled = self.mulc(x, 18_014_398_509_481_984.0); // 2^54
        let adj = self.c(54.0);
        let zero = self.c(0.0);
        let sa = self.sel_many(sub, &[(scaled, x), (adj, zero)], true);
        let (xs, adj) = (sa[0], sa[1]);
        let y = self.log_core(xs, Some(adj));
        let neg = self.cmpc(FloatCC::LessThan, x, 0.0);
        let nan = self.c(f64::NAN);
        let zero_in = self.cmpc(FloatCC::Equal, x, 0.0);
        let ninf = self.c(f64::NEG_INFINITY);
        let inf_in = self.cmpc(FloatCC::Equal, x, f64::INFINITY);
        let nan_in = self.b.ins().fcmp(FloatCC::Unordered, x, x);
        self.sel_rare_chain(&[(neg, nan), (zero_in, ninf), (inf_in, x), (nan_in, x)], y)
    }

    /// `ln xs` for a finite normal `xs > 0`, less `adj·ln2` when given (the exponent added by
    /// scaling a subnormal).
    fn log_core(&mut self, xs: V, adj: Option<V>) -> V {
        const LN2_HI: f64 = 6.931_471_803_691_238_164_90e-1;
        const LN2_LO: f64 = 1.908_214_929_270_587_700_02e-10;
        const LG: [f64; 7] = [
            6.666_666_666_666_735_130e-1,
            3.999_999_999_940_941_908e-1,
            2.857_142_874_366_239_149e-1,
            2.222_219_843_214_978_396e-1,
            1.818_357_216_161_805_012e-1,
            1.531_383_769_920_937_332e-1,
            1.479_819_860_511_658_591e-1,
        ];
        // Shift the mantissa range so the exponent field counts from √2/2 (musl's trick).
        let u = self.bits(xs);
        let u = self.iadd(u, (0x3ff0_0000u64 - 0x3fe6_a09e) << 32);
        let e = self.ushr(u, 52);
        // dk = e - 1023 as a double: 2^52 + e has e in its low mantissa bits.
        let eb = self.iadd(e, 0x4330_0000_0000_0000);
        let ef = self.float(eb);
        let dk = self.addc(ef, -(4_503_599_627_370_496.0 + 1023.0));
        let dk = match adj {
            Some(adj) => self.sub(dk, adj),
            None => dk,
        };
        let m = self.band(u, 0x000f_ffff_ffff_ffff);
        let m = self.iadd(m, 0x3fe6_a09e_u64 << 32);
        let m = self.float(m);
        let f = self.addc(m, -1.0);
        let ff = self.mul(f, f);
        let hfsq = self.mulc(ff, 0.5);
        let two = self.c(2.0);
        let d = self.add(two, f);
        let s = self.div(f, d);
        let z = self.mul(s, s);
        let w = self.mul(z, z);
        let p1 = self.horner(w, &[LG[5], LG[3], LG[1]]);
        let t1 = self.mul(w, p1);
        let p2 = self.horner(w, &[LG[6], LG[4], LG[2], LG[0]]);
        let t2 = self.mul(z, p2);
        let rr = self.add(t2, t1);
        // s·(hfsq+R) + dk·ln2_lo - hfsq + f + dk·ln2_hi, left to right.
        let h = self.add(hfsq, rr);
        let y = self.mul(s, h);
        let kl = self.mulc(dk, LN2_LO);
        let y = self.add(y, kl);
        let y = self.sub(y, hfsq);
        let y = self.add(y, f);
        let kh = self.mulc(dk, LN2_HI);
        self.add(y, kh)
    }

    /// `asinh x`, as [`sinew_sym::asinh`] computes it: `ln(1 + t)` with `t = |x| + x²/(1 + √(1 + x²))`,
    /// the `ln(1 + t)` as `ln u + (t − (u − 1))/u` with `u = fl(1 + t)` (the correction restores
    /// what rounding `1 + t` lost, as fdlibm's `log1p` does), and `ln|x| + ln 2` beyond `|x| > 2^28`
    /// (where `√(1 + x²) = |x|` in doubles); the sign of `x` copied onto the result, so
    /// `asinh(±0) = ±0`, `asinh(±∞) = ±∞`, NaN → NaN.
    pub(crate) fn asinh(&mut self, x: V) -> V {
        const BIG: f64 = 268_435_456.0; // 2^28
        let ax = self.abs(x);
        let big = self.cmpc(FloatCC::GreaterThan, ax, BIG);
        let x2 = self.mul(ax, ax);
        let r = self.addc(x2, 1.0);
        let r = self.b.ins().sqrt(r);
        let d = self.addc(r, 1.0);
        let q = self.div(x2, d);
        let t = self.add(ax, q);
        let u = self.addc(t, 1.0);
        let um1 = self.addc(u, -1.0);
        let lost = self.sub(t, um1);
        let c = self.div(lost, u);
        // Beyond 2^28 the small-argument terms may be ∞ or NaN: there (rarely, a cold path on two
        // lanes) ln|x| + ln 2 instead.
        let y = match self.lanes {
            Lanes::One => {
                let ln2 = self.c(std::f64::consts::LN_2);
                let arg = self.sel(big, ax, u);
                let corr = self.sel(big, ln2, c);
                let l = self.log(arg);
                self.add(l, corr)
            }
            Lanes::Two => {
                let l = self.log(u);
                let small = self.add(l, c);
                self.rare_path(&[big], small, |vm| {
                    let ln2 = vm.c(std::f64::consts::LN_2);
                    let lx = vm.log(ax);
                    let large = vm.add(lx, ln2);
                    vm.blend(big, large, small)
                })
            }
        };
        // copysign(y, x): y ≥ 0.
        let yb = self.bits(y);
        let xb = self.bits(x);
        let sign = self.band(xb, 1 << 63);
        let yb = self.b.ins().bor(yb, sign);
        self.float(yb)
    }

    /// `(sin x, cos x, big)` (fdlibm `e_rem_pio2.c` medium case, `k_sin.c`, `k_cos.c`).
    ///
    /// Reduction: `n = round(x·2/π)`, `x - n·π/2 = y0 + y1` with `π/2` in three 33-bit parts plus a
    /// tail (fdlibm's `pio2_1 + pio2_2 + pio2_3 + pio2_3t`, 151 bits). As in fdlibm the first round
    /// (`pio2_1 + pio2_1t`, about 85 bits) is kept unless it cancelled (`y0`'s exponent more than
    /// 16 below `x`'s); only then, in a cold block and for those lanes, are the later parts
    /// subtracted, with exact TwoSum steps instead of fdlibm's conditional ones, so `y0 + y1` is
    /// exact to far below an ulp of `y0` for `|x| ≤` [`TRIG_INLINE_MAX`]. A lane's result does
    /// not depend on the other lane's (the cold block blends per lane).
    /// Kernels on `[-π/4, π/4]`: `sin(y) = y + y³·S(y²)` (degree 13, error `< 2^-58`) and
    /// `cos(y) = 1 - y²/2 + y⁴·C(y²)` (degree 14, error `< 2^-58`), both using the tail `y1`.
    /// The quadrant `n mod 4` swaps and negates them (sign bits flipped by `xor`).
    ///
    /// `big` is true (per lane) where `|x| > TRIG_INLINE_MAX` or `x = ±∞`: those lanes' results are
    /// meaningless and the caller must replace them. NaN gives NaN.
    pub(crate) fn sincos(&mut self, x: V) -> (V, V, V) {
        const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI; // fdlibm's invpio2, 0x3fe45f30_6dc9c883
        const PIO2_1: f64 = 1.570_796_326_734_125_614_17;
        const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11;
        // 2^-16: fdlibm's cancellation threshold (exponent drop) for the second round.
        const CANCEL: f64 = 1.0 / 65536.0;
        const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
        const PIO2_3: f64 = 2.022_266_248_711_166_455_80e-21;
        const PIO2_3T: f64 = 8.478_427_660_368_899_569_97e-32;
        const S: [f64; 5] = [
            1.589_690_995_211_550_102_21e-10,
            -2.505_076_025_340_686_341_95e-8,
            2.755_731_370_707_006_767_89e-6,
            -1.984_126_982_985_794_931_34e-4,
            8.333_333_333_322_489_461_24e-3,
        ];
        const S1: f64 = -1.666_666_666_666_663_243_48e-1;
        const C: [f64; 6] = [
            -1.135_964_755_778_819_482_65e-11,
            2.087_572_321_298_174_827_90e-9,
            -2.755_731_435_139_066_330_35e-7,
            2.480_158_728_947_672_941_78e-5,
            -1.388_888_888_887_410_957_49e-3,
            4.166_666_666_666_660_190_37e-2,
        ];
        let inv = self.c(INV_PIO2);
        let shift = self.c(SHIFT);
        let kd = self.mla(x, inv, shift);
        let fnn = self.sub(kd, shift);
        // fdlibm's first round: x - fn·π/2 ≈ r - fn·pio2_1t, r = x - fn·pio2_1 exact (33-bit
        // pio2_1, |fn| < 2^20), good to about 85 bits, so to far below an ulp of y0 unless r
        // cancelled: fdlibm's test, y0's exponent more than 16 below x's, here
        // |y0| < 2^-16·|x|. Only then (x within ~2^-16 relative of a multiple of π/2, in some
        // lane) does a cold block compute the three-part reduction, and take it in those lanes.
        let a = self.mulc(fnn, PIO2_1);
        let r1 = self.sub(x, a);
        let w1 = self.mulc(fnn, PIO2_1T);
        let y0f = self.sub(r1, w1);
        let d = self.sub(r1, y0f);
        let y1f = self.sub(d, w1);
        let ay = self.abs(y0f);
        let ax = self.abs(x);
        let lim = self.mulc(ax, CANCEL);
        let cancel = self.b.ins().fcmp(FloatCC::LessThan, ay, lim);
        let any = self.any(cancel);
        let full = self.b.create_block();
        let merge = self.b.create_block();
        let fty = self.fty();
        let y0 = self.b.append_block_param(merge, fty);
        let y1 = self.b.append_block_param(merge, fty);
        self.b.ins().brif(
            any,
            full,
            &[],
            merge,
            &[BlockArg::Value(y0f), BlockArg::Value(y1f)],
        );
        self.b.set_cold_block(full);
        self.b.switch_to_block(full);
        self.b.seal_block(full);
        // x - fn·π/2 = r1 - fn·pio2_2 - fn·pio2_3 - fn·pio2_3t with both products by pio2_2,
        // pio2_3 exact (33-bit parts, |fn| < 2^20); the two subtractions are error-free
        // transformations (Knuth's TwoSum), so only fn·pio2_3t and the tail sum round.
        let w2 = self.mulc(fnn, -PIO2_2);
        let (s2, e2) = self.two_sum(r1, w2);
        let w3 = self.mulc(fnn, -PIO2_3);
        let (s3, e3) = self.two_sum(s2, w3);
        let w4 = self.mulc(fnn, PIO2_3T);
        let tail = self.add(e3, e2);
        let tail = self.sub(tail, w4);
        let y0s = self.add(s3, tail);
        let d = self.sub(s3, y0s);
        let y1s = self.add(d, tail);
        let (y0s, y1s) = match self.lanes {
            Lanes::One => (y0s, y1s),
            Lanes::Two => (self.blend(cancel, y0s, y0f), self.blend(cancel, y1s, y1f)),
        };
        self.b
            .ins()
            .jump(merge, &[BlockArg::Value(y0s), BlockArg::Value(y1s)]);
        self.b.switch_to_block(merge);
        self.b.seal_block(merge);

        let z = self.mul(y0, y0);
        // sin: y0 - ((z·(y1/2 - v·r) - y1) - v·S1), v = z·y0, r = S(z) (fdlibm's grouping, Horner).
        let rs = self.horner(z, &S);
        let v = self.mul(z, y0);
        let h = self.mulc(y1, 0.5);
        let vr = self.mul(v, rs);
        let t = self.sub(h, vr);
        let t = self.mul(z, t);
        let t = self.sub(t, y1);
        let vs = self.mulc(v, S1);
        let t = self.sub(t, vs);
        let sin = self.sub(y0, t);
        // cos: w + (((1 - w) - hz) + (z·r - y0·y1)), hz = z/2, w = 1 - hz, r = z·C(z).
        let rc = self.horner(z, &C);
        let rc = self.mul(z, rc);
        let hz = self.mulc(z, 0.5);
        let one = self.c(1.0);
        let w = self.sub(one, hz);
        let t = self.sub(one, w);
        let t = self.sub(t, hz);
        let zr = self.mul(z, rc);
        let xy = self.mul(y0, y1);
        let u = self.sub(zr, xy);
        let t = self.add(t, u);
        let cos = self.add(w, t);

        // Quadrant n mod 4: odd n swaps; bit 1 of n (of n+1) negates the sine (cosine).
        let kb = self.bits(kd);
        let sb = self.ci(SHIFT.to_bits());
        let n = self.b.ins().isub(kb, sb);
        let odd = self.band(n, 1);
        let one_i = self.ci(1);
        let swap = self.b.ins().icmp(IntCC::Equal, odd, one_i);
        let sc = self.sel_many(swap, &[(cos, sin), (sin, cos)], false);
        let (s, c) = (sc[0], sc[1]);
        let sn = self.band(n, 2);
        let sn = self.shl(sn, 62);
        let n1 = self.iadd(n, 1);
        let cn = self.band(n1, 2);
        let cn = self.shl(cn, 62);
        let sbits = self.bits(s);
        let sbits = self.b.ins().bxor(sbits, sn);
        let s = self.float(sbits);
        let cbits = self.bits(c);
        let cbits = self.b.ins().bxor(cbits, cn);
        let c = self.float(cbits);
        // sin(±0) = ±0 exactly (the sign of zero survives no arithmetic above reliably).
        let is_zero = self.cmpc(FloatCC::Equal, x, 0.0);
        let s = self.sel_rare(is_zero, x, s);
        let ax = self.abs(x);
        let big = self.cmpc(FloatCC::GreaterThan, ax, TRIG_INLINE_MAX);
        (s, c, big)
    }

    /// Knuth's TwoSum: `(s, e)` with `s = fl(a + b)` and `a + b = s + e` exactly (no condition on
    /// the magnitudes; six operations, none fused).
    fn two_sum(&mut self, a: V, b: V) -> (V, V) {
        let s = self.add(a, b);
        let bb = self.sub(s, a);
        let ab = self.sub(s, bb);
        let da = self.sub(a, ab);
        let db = self.sub(b, bb);
        let e = self.add(da, db);
        (s, e)
    }

    /// `tanh x` (Cephes `tanh.c`). `|x| < 0.625`: `x + x·z·P(z)/Q(z)`, `z = x²`, `P` degree 2, `Q`
    /// monic degree 3 (Cody & Waite's form; Cephes reports a peak relative error of `2.5e-16` on
    /// `[-2, 2]`). Otherwise `sign(x)·(1 - 2/(e^{2|x|} + 1))` with the inline [`Vm::exp`], which
    /// saturates to ±1 once `e^{2|x|}` overflows. `tanh(±0) = ±0`, NaN → NaN.
    pub(crate) fn tanh(&mut self, x: V) -> V {
        const P: [f64; 3] = [
            -9.643_991_794_250_522_386_28e-1,
            -9.928_772_310_019_185_865_64e1,
            -1.614_687_684_417_084_479_52e3,
        ];
        const Q: [f64; 4] = [
            1.0,
            1.128_116_784_916_329_314_02e2,
            2.235_488_390_601_005_845_83e3,
            4.844_063_053_251_254_860_48e3,
        ];
        let ax = self.abs(x);
        let large = self.cmpc(FloatCC::GreaterThanOrEqual, ax, 0.625);
        let two_ax = self.add(ax, ax);
        let e = self.exp(two_ax);
        let e1 = self.addc(e, 1.0);
        let z = self.mul(x, x);
        let p = self.horner(z, &P);
        let qq = self.horner(z, &Q);
        let xz = self.mul(x, z);
        let xzp = self.mul(xz, p);
        // One division for both branches: 2/(e+1) (large) or x·z·P/Q (small). (The small branch
        // thus rounds x·z·P before dividing by Q, where Cephes divides P/Q first; measured within
        // the same bound.)
        // y = a + b·frac: 1 - frac (large) or x + frac (small), both exact as one fma (b = ∓1),
        // so one select of the four operands serves both steps.
        let two = self.c(2.0);
        let one = self.c(1.0);
        let minus_one = self.c(-1.0);
        let one_b = self.c(1.0);
        let ops = self.sel_many(
            large,
            &[(two, xzp), (e1, qq), (one, x), (minus_one, one_b)],
            false,
        );
        let frac = self.div(ops[0], ops[1]);
        let y = self.mla(ops[3], frac, ops[2]);
        // x's sign on y: `big ≥ 0`, and `small` already has it (|frac| < |x|) but for x = -0,
        // where it is +0; or-ing the sign bit in gives -0 there and changes nothing else.
        let yb = self.bits(y);
        let xb = self.bits(x);
        let sign = self.band(xb, 1 << 63);
        let yb = self.b.ins().bor(yb, sign);
        self.float(yb)
    }
}
