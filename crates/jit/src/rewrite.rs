//! The instruction builder: every instruction goes through local rewrites, constant folding and
//! value numbering (CSE) before it is appended.
//!
//! All rewrites here are exact in IEEE double arithmetic (bit for bit, up to NaN payloads), so they
//! never change a result:
//! - constant folding with the interpreter's semantics;
//! - `a + (-b) → a - b`, `(-a) + b → b - a`, `a - (-b) → a + b`, `-(-a) → a`;
//! - `(-a)·b → -(a·b)`, `(-a)·(-b) → a·b`, the same for `/`, `(-1)·a → -a`, `1·a → a`, `a/1 → a`,
//!   `|-a| → |a|`;
//! - commutative operands (`+ · min max`) in a canonical order, so `a·b` and `b·a` are one value;
//! - integer powers as square-and-multiply chains in exactly the order `powi` (compiler-rt's
//!   `__powidf2`) multiplies, negative powers as `1/chain`.

use std::collections::hash_map::Entry;

use sinew_sym::{Cmp, FxHashMap};

use crate::ir::{F64, Inst, Value};
use crate::op::{BinaryOp, MathFn, MathFn2, UnaryOp};

/// Appends instructions with rewriting and CSE.
#[derive(Default)]
pub(crate) struct Builder {
    insts: Vec<Inst>,
    memo: FxHashMap<Inst, Value>,
}

impl Builder {
    /// A builder with room for `n` instructions (and their value-numbering entries), so that a
    /// pass rebuilding an `n`-instruction function never regrows its tables.
    pub(crate) fn with_capacity(n: usize) -> Builder {
        Builder {
            insts: Vec::with_capacity(n),
            memo: FxHashMap::with_capacity_and_hasher(n, Default::default()),
        }
    }

    /// The instructions appended so far.
    pub(crate) fn insts(&self) -> &[Inst] {
        &self.insts
    }

    pub(crate) fn finish(self) -> Vec<Inst> {
        self.insts
    }

    /// Appends `inst` unless an identical instruction exists (no rewriting).
    pub(crate) fn push(&mut self, inst: Inst) -> Value {
        // A `sincos` projection is tied to its position; never share or move it.
        if matches!(inst, Inst::CosOf(_)) {
            return self.push_unique(inst);
        }
        let v = Value::from_index(self.insts.len());
        match self.memo.entry(inst) {
            Entry::Occupied(e) => *e.get(),
            Entry::Vacant(e) => {
                e.insert(v);
                self.insts.push(inst);
                v
            }
        }
    }

    /// Appends an instruction without looking it up (the caller guarantees uniqueness).
    pub(crate) fn push_unique(&mut self, inst: Inst) -> Value {
        let v = Value::from_index(self.insts.len());
        self.insts.push(inst);
        v
    }

    pub(crate) fn constant(&mut self, x: f64) -> Value {
        self.push(Inst::Const(F64(x)))
    }

    pub(crate) fn load(&mut self, array: u32, index: u32) -> Value {
        self.push(Inst::Load { array, index })
    }

    fn as_const(&self, v: Value) -> Option<f64> {
        match self.insts[v.index()] {
            Inst::Const(F64(x)) => Some(x),
            _ => None,
        }
    }

    /// `x` if `v` is `-x`.
    fn negated(&self, v: Value) -> Option<Value> {
        match self.insts[v.index()] {
            Inst::Unary(UnaryOp::Neg, x) => Some(x),
            _ => None,
        }
    }

    pub(crate) fn unary(&mut self, op: UnaryOp, x: Value) -> Value {
        if let Some(c) = self.as_const(x) {
            return self.constant(op.apply(c));
        }
        match op {
            UnaryOp::Neg => {
                if let Some(y) = self.negated(x) {
                    return y;
                }
            }
            UnaryOp::Abs => {
                if let Some(y) = self.negated(x) {
                    return self.unary(UnaryOp::Abs, y);
                }
            }
            UnaryOp::Sqrt | UnaryOp::Sign => {}
        }
        self.push(Inst::Unary(op, x))
    }

    pub(crate) fn neg(&mut self, x: Value) -> Value {
        self.unary(UnaryOp::Neg, x)
    }

    pub(crate) fn binary(&mut self, op: BinaryOp, a: Value, b: Value) -> Value {
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            return self.constant(op.apply(x, y));
        }
        let (na, nb) = (self.negated(a), self.negated(b));
        match op {
            BinaryOp::Add => {
                if let Some(y) = nb {
                    return self.binary(BinaryOp::Sub, a, y);
                }
                if let Some(x) = na {
                    return self.binary(BinaryOp::Sub, b, x);
                }
            }
            BinaryOp::Sub => {
                if let Some(y) = nb {
                    return self.binary(BinaryOp::Add, a, y);
                }
            }
            BinaryOp::Mul | BinaryOp::Div => {
                match (na, nb) {
                    (Some(x), Some(y)) => return self.binary(op, x, y),
                    (Some(x), None) => {
                        let p = self.binary(op, x, b);
                        return self.neg(p);
                    }
                    (None, Some(y)) => {
                        let p = self.binary(op, a, y);
                        return self.neg(p);
                    }
                    (None, None) => {}
                }
                let (ca, cb) = (self.as_const(a), self.as_const(b));
                if cb == Some(1.0) || (op == BinaryOp::Mul && ca == Some(1.0)) {
                    return if cb == Some(1.0) { a } else { b };
                }
                if cb == Some(-1.0) {
                    return self.neg(a);
                }
                if op == BinaryOp::Mul && ca == Some(-1.0) {
                    return self.neg(b);
                }
            }
            BinaryOp::Min | BinaryOp::Max => {
                if a == b {
                    return a;
                }
            }
        }
        let (a, b) = if op.is_commutative() && b < a {
            (b, a)
        } else {
            (a, b)
        };
        self.push(Inst::Binary(op, a, b))
    }

    pub(crate) fn add(&mut self, a: Value, b: Value) -> Value {
        self.binary(BinaryOp::Add, a, b)
    }

    pub(crate) fn mul(&mut self, a: Value, b: Value) -> Value {
        self.binary(BinaryOp::Mul, a, b)
    }

    pub(crate) fn div(&mut self, a: Value, b: Value) -> Value {
        self.binary(BinaryOp::Div, a, b)
    }

    pub(crate) fn call(&mut self, f: MathFn, x: Value) -> Value {
        if let Some(c) = self.as_const(x) {
            return self.constant(f.apply(c));
        }
        self.push(Inst::Call(f, x))
    }

    pub(crate) fn call2(&mut self, f: MathFn2, a: Value, b: Value) -> Value {
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            return self.constant(f.apply(x, y));
        }
        self.push(Inst::Call2(f, a, b))
    }

    pub(crate) fn select(
        &mut self,
        cmp: Cmp,
        lhs: Value,
        rhs: Value,
        then: Value,
        otherwise: Value,
    ) -> Value {
        if then == otherwise {
            return then;
        }
        if let (Some(x), Some(y)) = (self.as_const(lhs), self.as_const(rhs)) {
            return if cmp.holds(x, y) { then } else { otherwise };
        }
        self.push(Inst::Select {
            cmp,
            lhs,
            rhs,
            then,
            otherwise,
        })
    }

    /// `x^n` by square-and-multiply, associating exactly as `powi` does: the accumulator takes the
    /// powers `x^(2^k)` of the set bits of `|n|` from the lowest up; `1/acc` for `n < 0`.
    pub(crate) fn powi(&mut self, x: Value, n: i64) -> Value {
        let mut k = n.unsigned_abs();
        let mut acc: Option<Value> = None;
        let mut sq = x;
        while k > 0 {
            if k & 1 == 1 {
                acc = Some(match acc {
                    None => sq,
                    Some(a) => self.mul(a, sq),
                });
            }
            k >>= 1;
            if k > 0 {
                sq = self.mul(sq, sq);
            }
        }
        let one = self.constant(1.0);
        match acc {
            None => one,
            Some(a) if n < 0 => self.div(one, a),
            Some(a) => a,
        }
    }
}
