//! The IR interpreter: the executable reference for the code generators.

use crate::error::{JitError, Result};
use crate::ir::{ArrayDecl, F64, Function, Inst, Ir};

/// Checks that `got` matches the declared arrays in count and lengths.
pub(crate) fn check_arrays(
    what: &'static str,
    decls: &[ArrayDecl],
    lens: impl ExactSizeIterator<Item = usize>,
) -> Result<()> {
    if lens.len() != decls.len() {
        return Err(JitError::ArrayCount {
            what,
            expected: decls.len(),
            got: lens.len(),
        });
    }
    for (d, len) in decls.iter().zip(lens) {
        if d.len != len {
            return Err(JitError::ArrayLength {
                array: d.name.clone(),
                expected: d.len,
                got: len,
            });
        }
    }
    Ok(())
}

impl Function {
    /// Interprets the function. `inputs` and `outputs` must match [`Function::inputs`] and
    /// [`Function::outputs`] in count and lengths.
    pub fn eval(&self, inputs: &[&[f64]], outputs: &mut [&mut [f64]]) -> Result<()> {
        check_arrays("input", &self.inputs, inputs.iter().map(|a| a.len()))?;
        check_arrays("output", &self.outputs, outputs.iter().map(|a| a.len()))?;
        let mut v: Vec<f64> = Vec::with_capacity(self.insts.len());
        for inst in &self.insts {
            let x = match *inst {
                Inst::Const(F64(c)) => c,
                Inst::Load { array, index } => inputs[array as usize][index as usize],
                Inst::Unary(op, a) => op.apply(v[a.index()]),
                Inst::Binary(op, a, b) => op.apply(v[a.index()], v[b.index()]),
                Inst::MulAdd(a, b, c) => v[a.index()].mul_add(v[b.index()], v[c.index()]),
                Inst::Call(f, a) => f.apply(v[a.index()]),
                Inst::Call2(f, a, b) => f.apply(v[a.index()], v[b.index()]),
                Inst::SinCos(a) => v[a.index()].sin(),
                Inst::CosOf(s) => match self.insts[s.index()] {
                    Inst::SinCos(a) => v[a.index()].cos(),
                    _ => unreachable!("cos.of must name a sincos"),
                },
                Inst::Select {
                    cmp,
                    lhs,
                    rhs,
                    then,
                    otherwise,
                } => {
                    if cmp.holds(v[lhs.index()], v[rhs.index()]) {
                        v[then.index()]
                    } else {
                        v[otherwise.index()]
                    }
                }
            };
            v.push(x);
        }
        for (out, res) in outputs.iter_mut().zip(&self.results) {
            for (o, r) in out.iter_mut().zip(res) {
                *o = v[r.index()];
            }
        }
        Ok(())
    }
}

impl Ir {
    /// Interprets the kernel: the prelude into a fresh cache, then the main function. `inputs` and
    /// `outputs` are the kernel's arrays ([`Ir::inputs`], [`Ir::outputs`]), without the cache.
    pub fn eval(&self, inputs: &[&[f64]], outputs: &mut [&mut [f64]]) -> Result<()> {
        let mut cache = vec![0.0; self.cache_len()];
        self.prelude.eval(inputs, &mut [&mut cache])?;
        let mut all: Vec<&[f64]> = inputs.to_vec();
        all.push(&cache);
        self.main.eval(&all, outputs)
    }
}
