//! Printing the IR as text in the style of Cranelift's CLIF: `v12 = fmul v3, v7`.

use std::fmt;

use crate::ir::{ArrayDecl, F64, Function, Inst, Ir};

fn write_decls(f: &mut fmt::Formatter<'_>, decls: &[ArrayDecl]) -> fmt::Result {
    for (i, d) in decls.iter().enumerate() {
        if i > 0 {
            write!(f, ", ")?;
        }
        write!(f, "{}: f64[{}]", d.name, d.len)?;
        if d.constant {
            write!(f, " const")?;
        }
    }
    Ok(())
}

impl fmt::Display for Function {
    /// ```text
    /// function k(x: f64[2], p: f64[1] const, cache: f64[1]) -> (y: f64[1]) {
    ///     v0 = load x[0]
    ///     v1, v2 = call sincos v0
    ///     v3 = fmul v1, v2
    ///     store y[0], v3
    /// }
    /// ```
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "function {}(", self.name)?;
        write_decls(f, &self.inputs)?;
        write!(f, ") -> (")?;
        write_decls(f, &self.outputs)?;
        writeln!(f, ") {{")?;
        for (i, inst) in self.insts.iter().enumerate() {
            match *inst {
                Inst::CosOf(_) => continue, // printed with its sincos
                Inst::SinCos(x) => writeln!(f, "    v{i}, v{} = call sincos {x}", i + 1)?,
                Inst::Const(F64(c)) => writeln!(f, "    v{i} = fconst {c:?}")?,
                Inst::Load { array, index } => {
                    let name = &self.inputs[array as usize].name;
                    writeln!(f, "    v{i} = load {name}[{index}]")?
                }
                Inst::Unary(op, a) => writeln!(f, "    v{i} = {} {a}", op.name())?,
                Inst::Binary(op, a, b) => writeln!(f, "    v{i} = {} {a}, {b}", op.name())?,
                Inst::MulAdd(a, b, c) => writeln!(f, "    v{i} = fma {a}, {b}, {c}")?,
                Inst::Call(g, a) => writeln!(f, "    v{i} = call {} {a}", g.name())?,
                Inst::Call2(g, a, b) => writeln!(f, "    v{i} = call {} {a}, {b}", g.name())?,
                Inst::Select {
                    cmp,
                    lhs,
                    rhs,
                    then,
                    otherwise,
                } => writeln!(
                    f,
                    "    v{i} = select {lhs} {} {rhs}, {then}, {otherwise}",
                    cmp.symbol()
                )?,
            }
        }
        for (d, res) in self.outputs.iter().zip(&self.results) {
            for (j, v) in res.iter().enumerate() {
                writeln!(f, "    store {}[{j}], {v}", d.name)?;
            }
        }
        writeln!(f, "}}")
    }
}

impl fmt::Display for Ir {
    /// The prelude, then the main function.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.prelude)?;
        write!(f, "{}", self.main)
    }
}
