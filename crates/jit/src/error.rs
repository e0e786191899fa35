//! The crate's one error type.

use thiserror::Error;

/// Everything that can go wrong while specifying, lowering, compiling or calling a kernel.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum JitError {
    /// An output depends on an atom that no input array lists.
    #[error("`{name}` is used by an output but listed in no input array")]
    UnboundAtom {
        /// Display form of the atom, e.g. `q1(t)` or `mA`.
        name: String,
    },
    /// An input array lists something that is not a symbol, the time or a dynamic symbol.
    #[error("input `{array}`[{index}] is `{expr}`, which is not an atom")]
    NotAnAtom {
        /// The input array.
        array: String,
        /// Position in the array.
        index: usize,
        /// Display form of the offending expression.
        expr: String,
    },
    /// The same atom is listed twice among the input arrays.
    #[error("`{name}` is listed twice: in `{first}` and in `{second}`")]
    DuplicateAtom {
        /// Display form of the atom.
        name: String,
        /// The array (and index) where it was first listed.
        first: String,
        /// The array (and index) where it was listed again.
        second: String,
    },
    /// Two arrays of a kernel have the same name.
    #[error("array name `{name}` is used twice")]
    DuplicateArray {
        /// The repeated name.
        name: String,
    },
    /// A kernel or array name is not a C identifier (`[A-Za-z_][A-Za-z0-9_]*`, not a C keyword).
    #[error("`{name}` is not a valid kernel or array name (want a C identifier)")]
    InvalidName {
        /// The rejected name.
        name: String,
    },
    /// A call passed the wrong number of input or output arrays.
    #[error("expected {expected} {what} arrays, got {got}")]
    ArrayCount {
        /// `"input"` or `"output"`.
        what: &'static str,
        /// Number the kernel takes.
        expected: usize,
        /// Number passed.
        got: usize,
    },
    /// A call passed an array of the wrong length.
    #[error("array `{array}` must have length {expected}, got {got}")]
    ArrayLength {
        /// Name of the array.
        array: String,
        /// Length the kernel takes.
        expected: usize,
        /// Length passed.
        got: usize,
    },
    /// An output element asked for is not in the kernel ([`crate::Ir::keep_outputs`]).
    #[error(
        "output array #{array} has {len} elements (and the kernel {arrays} arrays): no element {element}"
    )]
    NoSuchOutput {
        /// Index of the output array asked for.
        array: usize,
        /// Element asked for.
        element: usize,
        /// Length of that array (0 if the array does not exist).
        len: usize,
        /// Number of output arrays of the kernel.
        arrays: usize,
    },
    /// The two-lane entry point was called on a kernel compiled without it.
    #[error(
        "this kernel was compiled without its two-lane (f64x2) variant; set CompileOptions::x2"
    )]
    NoX2Variant,
    /// Cranelift rejected the generated code or could not map memory (a bug or an exhausted system).
    #[error("code generation failed: {0}")]
    Codegen(String),
}

/// Result alias for the crate.
pub type Result<T> = std::result::Result<T, JitError>;
