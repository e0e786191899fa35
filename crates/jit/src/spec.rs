//! Kernel specifications: which atoms arrive in which input array, and which expressions go to which
//! output array.

use sinew_sym::{Arena, Expr, FxHashMap};

use crate::error::{JitError, Result};

/// The name of the parameter cache array (reserved).
pub const CACHE_NAME: &str = "cache";

/// A named input array: element `i` is the value of `atoms[i]`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputArray {
    /// The array's name (a C identifier).
    pub name: String,
    /// The atoms (symbols, `t`, dynamic symbols) whose values the array holds, in order.
    pub atoms: Vec<Expr>,
    /// True if the values stay constant across calls (parameters): everything computed from
    /// constant arrays alone moves to the prelude.
    pub constant: bool,
}

/// A named output array: element `i` receives the value of `exprs[i]`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputArray {
    /// The array's name (a C identifier).
    pub name: String,
    /// The expressions computed, in order.
    pub exprs: Vec<Expr>,
}

/// What a kernel takes and computes.
///
/// ```
/// use sinew_sym::Arena;
/// use sinew_jit::KernelSpec;
/// let a = Arena::new();
/// let (q, l, g) = (a.dynamic("q"), a.symbol("l"), a.symbol("g"));
/// let qd = a.dynamic_derivative("q", 1);
/// let acc = a.mul(a.neg(a.div(g, l)), a.sin(q));
/// let spec = KernelSpec::new("pendulum")
///     .input("x", [q, qd])
///     .params("p", [l, g])
///     .output("xdot", [qd, acc]);
/// assert_eq!(spec.inputs().len(), 2);
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct KernelSpec {
    name: String,
    inputs: Vec<InputArray>,
    outputs: Vec<OutputArray>,
}

impl KernelSpec {
    /// An empty spec for a kernel called `name` (a C identifier: it names the emitted C function).
    pub fn new(name: impl Into<String>) -> KernelSpec {
        KernelSpec {
            name: name.into(),
            inputs: Vec::new(),
            outputs: Vec::new(),
        }
    }

    /// Adds an input array whose values change from call to call (time, states, inputs, ...).
    pub fn input(mut self, name: impl Into<String>, atoms: impl IntoIterator<Item = Expr>) -> Self {
        self.inputs.push(InputArray {
            name: name.into(),
            atoms: atoms.into_iter().collect(),
            constant: false,
        });
        self
    }

    /// Adds an input array of parameters: values constant across calls, so that everything depending
    /// only on them (and on other constant arrays) is hoisted into the prelude.
    pub fn params(
        mut self,
        name: impl Into<String>,
        atoms: impl IntoIterator<Item = Expr>,
    ) -> Self {
        self.inputs.push(InputArray {
            name: name.into(),
            atoms: atoms.into_iter().collect(),
            constant: true,
        });
        self
    }

    /// Adds an output array.
    pub fn output(
        mut self,
        name: impl Into<String>,
        exprs: impl IntoIterator<Item = Expr>,
    ) -> Self {
        self.outputs.push(OutputArray {
            name: name.into(),
            exprs: exprs.into_iter().collect(),
        });
        self
    }

    /// The kernel's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The input arrays, in call order.
    pub fn inputs(&self) -> &[InputArray] {
        &self.inputs
    }

    /// The output arrays, in call order.
    pub fn outputs(&self) -> &[OutputArray] {
        &self.outputs
    }

    /// Checks names and atoms, and maps every listed atom to its (array, index).
    pub(crate) fn atom_map(&self, arena: &Arena) -> Result<FxHashMap<Expr, (u32, u32)>> {
        check_name(&self.name)?;
        let mut names: Vec<&str> = Vec::new();
        for n in self
            .inputs
            .iter()
            .map(|a| a.name.as_str())
            .chain(self.outputs.iter().map(|a| a.name.as_str()))
        {
            check_name(n)?;
            if n == CACHE_NAME {
                return Err(JitError::InvalidName { name: n.into() });
            }
            if names.contains(&n) {
                return Err(JitError::DuplicateArray { name: n.into() });
            }
            names.push(n);
        }
        let mut map: FxHashMap<Expr, (u32, u32)> = FxHashMap::default();
        for (ai, arr) in self.inputs.iter().enumerate() {
            for (i, &e) in arr.atoms.iter().enumerate() {
                if !arena.is_atom(e) {
                    return Err(JitError::NotAnAtom {
                        array: arr.name.clone(),
                        index: i,
                        expr: arena.display(e).to_string(),
                    });
                }
                let here = (ai as u32, i as u32);
                if let Some(&(fa, fi)) = map.get(&e) {
                    return Err(JitError::DuplicateAtom {
                        name: arena.display(e).to_string(),
                        first: format!("{}[{fi}]", self.inputs[fa as usize].name),
                        second: format!("{}[{i}]", arr.name),
                    });
                }
                map.insert(e, here);
            }
        }
        Ok(map)
    }
}

const C_KEYWORDS: &[&str] = &[
    "auto", "break", "case", "char", "const", "continue", "default", "do", "double", "else",
    "enum", "extern", "float", "for", "goto", "if", "inline", "int", "long", "register",
    "restrict", "return", "short", "signed", "sizeof", "static", "struct", "switch", "typedef",
    "union", "unsigned", "void", "volatile", "while",
];

/// Accepts `[A-Za-z_][A-Za-z0-9_]*` that is not a C keyword.
fn check_name(name: &str) -> Result<()> {
    let mut chars = name.chars();
    let ok = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !C_KEYWORDS.contains(&name);
    if ok {
        Ok(())
    } else {
        Err(JitError::InvalidName { name: name.into() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_checked() {
        let a = Arena::new();
        let x = a.symbol("x");
        for bad in ["", "1x", "a-b", "double", "cache"] {
            let s = KernelSpec::new("k").input(bad, [x]);
            assert_eq!(
                s.atom_map(&a),
                Err(JitError::InvalidName { name: bad.into() })
            );
        }
        let s = KernelSpec::new("k").input("x", [x]).output("x", [x]);
        assert_eq!(
            s.atom_map(&a),
            Err(JitError::DuplicateArray { name: "x".into() })
        );
    }

    #[test]
    fn atoms_are_checked() {
        let a = Arena::new();
        let (x, y) = (a.symbol("x"), a.symbol("y"));
        let s = KernelSpec::new("k").input("u", [x, a.add(x, y)]);
        assert!(matches!(
            s.atom_map(&a),
            Err(JitError::NotAnAtom { index: 1, .. })
        ));
        let s = KernelSpec::new("k").input("u", [x]).params("p", [y, x]);
        assert_eq!(
            s.atom_map(&a),
            Err(JitError::DuplicateAtom {
                name: "x".into(),
                first: "u[0]".into(),
                second: "p[1]".into()
            })
        );
    }
}
