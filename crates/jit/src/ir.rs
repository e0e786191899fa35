//! The SSA IR: flat lists of instructions in topological order, one value per instruction.

use std::collections::BTreeMap;
use std::fmt;

use sinew_sym::Cmp;

use crate::error::JitError;
use crate::op::{BinaryOp, MathFn, MathFn2, UnaryOp};

/// An SSA value: the result of the instruction at the same position of its [`Function`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Value(pub(crate) u32);

impl Value {
    /// The position of the defining instruction.
    pub fn index(self) -> usize {
        self.0 as usize
    }

    pub(crate) fn from_index(i: usize) -> Value {
        Value(u32::try_from(i).expect("more than 2^32 IR values"))
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "v{}", self.0)
    }
}

/// A double compared and hashed by its bit pattern (so constants pool exactly: `0.0` and `-0.0`
/// stay distinct, NaNs with equal payloads are equal).
#[derive(Debug, Clone, Copy)]
pub struct F64(pub f64);

impl PartialEq for F64 {
    fn eq(&self, other: &F64) -> bool {
        self.0.to_bits() == other.0.to_bits()
    }
}
impl Eq for F64 {}
impl std::hash::Hash for F64 {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        state.write_u64(self.0.to_bits())
    }
}

/// One instruction. Arguments always name earlier instructions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Inst {
    /// A constant.
    Const(F64),
    /// Element `index` of input array `array`.
    Load {
        /// Index into [`Function::inputs`].
        array: u32,
        /// Element index.
        index: u32,
    },
    /// A native one-argument operation.
    Unary(UnaryOp, Value),
    /// A native two-argument operation.
    Binary(BinaryOp, Value, Value),
    /// `a·b + c` rounded once (a fused multiply-add), made by the contraction pass
    /// ([`LowerOptions::contract`](crate::LowerOptions)).
    MulAdd(Value, Value, Value),
    /// A call of a one-argument math function.
    Call(MathFn, Value),
    /// A call of a two-argument math function.
    Call2(MathFn2, Value, Value),
    /// `sin` and `cos` of the same argument in one call; this value is the sine, the
    /// [`Inst::CosOf`] right after it is the cosine.
    SinCos(Value),
    /// The cosine computed by the [`Inst::SinCos`] named (always the instruction just before).
    CosOf(Value),
    /// `if lhs <cmp> rhs { then } else { otherwise }` (false, so `otherwise`, when either is NaN);
    /// both branches are computed.
    Select {
        /// The comparison.
        cmp: Cmp,
        /// Left operand of the comparison.
        lhs: Value,
        /// Right operand of the comparison.
        rhs: Value,
        /// Value when the comparison holds.
        then: Value,
        /// Value otherwise.
        otherwise: Value,
    },
}

impl Inst {
    /// Calls `f` on every argument, in order.
    pub fn for_each_arg(&self, mut f: impl FnMut(Value)) {
        match *self {
            Inst::Const(_) | Inst::Load { .. } => {}
            Inst::Unary(_, a) | Inst::Call(_, a) | Inst::SinCos(a) | Inst::CosOf(a) => f(a),
            Inst::Binary(_, a, b) | Inst::Call2(_, a, b) => {
                f(a);
                f(b)
            }
            Inst::MulAdd(a, b, c) => {
                f(a);
                f(b);
                f(c)
            }
            Inst::Select {
                lhs,
                rhs,
                then,
                otherwise,
                ..
            } => {
                f(lhs);
                f(rhs);
                f(then);
                f(otherwise)
            }
        }
    }

    /// The same instruction with every argument replaced by `f(argument)`.
    pub fn map_args(&self, mut f: impl FnMut(Value) -> Value) -> Inst {
        match *self {
            Inst::Const(_) | Inst::Load { .. } => *self,
            Inst::Unary(op, a) => Inst::Unary(op, f(a)),
            Inst::Call(op, a) => Inst::Call(op, f(a)),
            Inst::SinCos(a) => Inst::SinCos(f(a)),
            Inst::CosOf(a) => Inst::CosOf(f(a)),
            Inst::Binary(op, a, b) => Inst::Binary(op, f(a), f(b)),
            Inst::MulAdd(a, b, c) => Inst::MulAdd(f(a), f(b), f(c)),
            Inst::Call2(op, a, b) => Inst::Call2(op, f(a), f(b)),
            Inst::Select {
                cmp,
                lhs,
                rhs,
                then,
                otherwise,
            } => Inst::Select {
                cmp,
                lhs: f(lhs),
                rhs: f(rhs),
                then: f(then),
                otherwise: f(otherwise),
            },
        }
    }

    /// The kind counted by [`OpCounts`].
    pub fn kind(&self) -> OpKind {
        match *self {
            Inst::Const(_) => OpKind::Const,
            Inst::Load { .. } => OpKind::Load,
            Inst::Unary(op, _) => OpKind::Unary(op),
            Inst::Binary(op, ..) => OpKind::Binary(op),
            Inst::MulAdd(..) => OpKind::MulAdd,
            Inst::Call(f, _) => OpKind::Call(f),
            Inst::Call2(f, ..) => OpKind::Call2(f),
            Inst::SinCos(_) => OpKind::SinCos,
            Inst::CosOf(_) => OpKind::CosOf,
            Inst::Select { .. } => OpKind::Select,
        }
    }
}

/// A named array of doubles passed to or returned from a function.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ArrayDecl {
    /// The name (a C identifier).
    pub name: String,
    /// Number of elements.
    pub len: usize,
    /// True for an input array whose values are constant across calls (parameters); these feed the
    /// prelude. Always false for outputs and for the cache.
    pub constant: bool,
}

/// One straight-line function: loads from its input arrays, instructions, and the values stored
/// into each output array.
#[derive(Debug, Clone, PartialEq)]
pub struct Function {
    pub(crate) name: String,
    pub(crate) inputs: Vec<ArrayDecl>,
    pub(crate) outputs: Vec<ArrayDecl>,
    pub(crate) insts: Vec<Inst>,
    pub(crate) results: Vec<Vec<Value>>,
}

impl Function {
    /// The function's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The input arrays, in call order.
    pub fn inputs(&self) -> &[ArrayDecl] {
        &self.inputs
    }

    /// The output arrays, in call order.
    pub fn outputs(&self) -> &[ArrayDecl] {
        &self.outputs
    }

    /// The instructions; value `v` is defined by `insts()[v.index()]`.
    pub fn insts(&self) -> &[Inst] {
        &self.insts
    }

    /// The values stored into output array `j`, element by element.
    pub fn results(&self, j: usize) -> &[Value] {
        &self.results[j]
    }

    /// The instruction defining `v`.
    pub fn inst(&self, v: Value) -> &Inst {
        &self.insts[v.index()]
    }

    /// True if the function computes nothing and stores nothing.
    pub fn is_empty(&self) -> bool {
        self.insts.is_empty() && self.results.iter().all(Vec::is_empty)
    }

    /// How the scalar kernel (with [`CompileOptions::pair_calls`](crate::CompileOptions)) evaluates
    /// this function's `exp`, `log`, `tanh`, `asinh`, `sin`, `cos` and `sincos` calls: `(paired, single)`,
    /// the number of calls evaluated two at a time inline and the number left to the library.
    /// Ignores chunk boundaries (a pair never straddles one).
    pub fn paired_calls(&self) -> (usize, usize) {
        let (mut paired, mut single) = (0, 0);
        let mut i = 0;
        while i < self.insts.len() {
            if let Some(g) = crate::passes::partner(self, i, self.insts.len()) {
                paired += 2;
                i = 2 * g - i; // past the partner (and its `cos.of`)
            } else {
                if crate::passes::pair_key(&self.insts[i]).is_some() {
                    single += 1;
                }
                i += 1;
            }
        }
        (paired, single)
    }

    /// Counts of instructions by kind.
    pub fn op_counts(&self) -> OpCounts {
        let mut c = OpCounts::default();
        for inst in &self.insts {
            c.add(inst.kind(), 1);
        }
        c.add(OpKind::Store, self.results.iter().map(Vec::len).sum());
        c
    }
}

/// A compiled model: the parameter prelude and the main function, with the arrays they share.
///
/// Calling convention of both functions: `inputs` are the kernel's input arrays in spec order; the
/// main function additionally takes the parameter cache as its last input array; the prelude's
/// single output array is that cache. Values depending only on constant arrays are computed by the
/// prelude once per parameter set and read back by the main function.
#[derive(Debug, Clone, PartialEq)]
pub struct Ir {
    pub(crate) name: String,
    pub(crate) prelude: Function,
    pub(crate) main: Function,
}

impl Ir {
    /// The kernel's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The kernel's input arrays (without the cache), in call order.
    pub fn inputs(&self) -> &[ArrayDecl] {
        &self.prelude.inputs
    }

    /// The kernel's output arrays, in call order.
    pub fn outputs(&self) -> &[ArrayDecl] {
        &self.main.outputs
    }

    /// The prelude: constant arrays → cache.
    pub fn prelude(&self) -> &Function {
        &self.prelude
    }

    /// The main function: all inputs and the cache → outputs.
    pub fn main(&self) -> &Function {
        &self.main
    }

    /// Number of doubles in the parameter cache.
    pub fn cache_len(&self) -> usize {
        self.prelude.outputs[0].len
    }

    /// Index of an input array by name.
    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.inputs().iter().position(|a| a.name == name)
    }

    /// Index of an output array by name.
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.outputs().iter().position(|a| a.name == name)
    }

    /// This kernel with output array `array` cut down to `elements` (in that order) and every
    /// value no remaining output needs removed: each kept element is computed by the same
    /// instructions as here. For runs that read only some outputs (a sweep's metrics). The
    /// prelude and the cache layout are unchanged.
    ///
    /// ```
    /// use sinew_jit::{Ir, KernelSpec};
    /// use sinew_sym::{Arena, Func};
    /// let a = Arena::new();
    /// let x = a.symbol("x");
    /// let spec = KernelSpec::new("k")
    ///     .input("x", [x])
    ///     .output("y", [a.func(Func::Exp, x), a.mul(x, x)]);
    /// let ir = Ir::lower(&a, &spec)?;
    /// let square = ir.keep_outputs(0, &[1])?;
    /// assert_eq!(square.outputs()[0].len, 1);
    /// assert_eq!(square.op_counts().calls(), 0); // the exp is gone
    /// # Ok::<(), sinew_jit::JitError>(())
    /// ```
    pub fn keep_outputs(&self, array: usize, elements: &[usize]) -> Result<Ir, JitError> {
        let arrays = self.main.outputs.len();
        let all = self.main.results.get(array);
        let len = all.map_or(0, Vec::len);
        if let Some(&element) = elements.iter().find(|&&e| e >= len) {
            return Err(JitError::NoSuchOutput {
                array,
                element,
                len,
                arrays,
            });
        }
        let mut main = self.main.clone();
        main.results[array] = elements
            .iter()
            .map(|&e| self.main.results[array][e])
            .collect();
        main.outputs[array].len = elements.len();
        Ok(Ir {
            name: self.name.clone(),
            prelude: self.prelude.clone(),
            main: crate::passes::dce(&main),
        })
    }

    /// Counts of instructions by kind, prelude and main together.
    pub fn op_counts(&self) -> OpCounts {
        let mut c = self.prelude.op_counts();
        c.merge(&self.main.op_counts());
        c
    }
}

/// What an instruction is, for counting.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum OpKind {
    /// A constant.
    Const,
    /// A load of an input element.
    Load,
    /// A store of an output element.
    Store,
    /// A native unary operation.
    Unary(UnaryOp),
    /// A native binary operation.
    Binary(BinaryOp),
    /// A fused multiply-add.
    MulAdd,
    /// A one-argument math call.
    Call(MathFn),
    /// A two-argument math call.
    Call2(MathFn2),
    /// A `sincos` call.
    SinCos,
    /// The second result of a `sincos` (free).
    CosOf,
    /// A select.
    Select,
}

impl OpKind {
    /// The printed name.
    pub fn name(self) -> &'static str {
        match self {
            OpKind::Const => "fconst",
            OpKind::Load => "load",
            OpKind::Store => "store",
            OpKind::Unary(op) => op.name(),
            OpKind::Binary(op) => op.name(),
            OpKind::Call(f) => f.name(),
            OpKind::Call2(f) => f.name(),
            OpKind::SinCos => "sincos",
            OpKind::CosOf => "cos.of",
            OpKind::Select => "select",
            OpKind::MulAdd => "fma",
        }
    }

    /// True for operations that compute something (not constants, loads, stores or projections).
    pub fn is_operation(self) -> bool {
        !matches!(
            self,
            OpKind::Const | OpKind::Load | OpKind::Store | OpKind::CosOf
        )
    }

    /// True for out-of-line math-library calls.
    pub fn is_call(self) -> bool {
        matches!(self, OpKind::Call(_) | OpKind::Call2(_) | OpKind::SinCos)
    }
}

/// Instruction counts by kind.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct OpCounts {
    counts: BTreeMap<OpKind, usize>,
}

impl OpCounts {
    fn add(&mut self, k: OpKind, n: usize) {
        if n > 0 {
            *self.counts.entry(k).or_insert(0) += n;
        }
    }

    fn merge(&mut self, other: &OpCounts) {
        for (&k, &n) in &other.counts {
            self.add(k, n);
        }
    }

    /// The count of one kind (0 if absent).
    pub fn get(&self, k: OpKind) -> usize {
        self.counts.get(&k).copied().unwrap_or(0)
    }

    /// The count of the kind printed as `name` (`"fmul"`, `"sincos"`, `"sin"`, ...), 0 if absent.
    pub fn by_name(&self, name: &str) -> usize {
        self.counts
            .iter()
            .filter(|(k, _)| k.name() == name)
            .map(|(_, &n)| n)
            .sum()
    }

    /// Number of operations (everything but constants, loads, stores and `cos.of` projections).
    pub fn operations(&self) -> usize {
        self.counts
            .iter()
            .filter(|(k, _)| k.is_operation())
            .map(|(_, &n)| n)
            .sum()
    }

    /// Number of out-of-line math calls (a `sincos` counts once).
    pub fn calls(&self) -> usize {
        self.counts
            .iter()
            .filter(|(k, _)| k.is_call())
            .map(|(_, &n)| n)
            .sum()
    }

    /// Every (kind, count) pair with a nonzero count.
    pub fn iter(&self) -> impl Iterator<Item = (OpKind, usize)> + '_ {
        self.counts.iter().map(|(&k, &n)| (k, n))
    }
}

impl fmt::Display for OpCounts {
    /// `fadd 3, fmul 7, sincos 1, ... (operations 11)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, n) in self.iter() {
            write!(f, "{} {n}, ", k.name())?;
        }
        write!(f, "(operations {})", self.operations())
    }
}
