//! The crate's one error type.

use thiserror::Error;

/// Everything that can go wrong in the symbolic core.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SymError {
    /// An atom reached by evaluation has no value in the binding.
    #[error("no value bound for `{name}`")]
    UnboundAtom {
        /// Display form of the atom, e.g. `q1(t)` or `mA`.
        name: String,
    },
    /// A derivative or a linear extraction was asked with respect to something that is not an atom.
    #[error(
        "cannot differentiate with respect to `{expr}`: not a symbol, the time or a dynamic symbol"
    )]
    NotAnAtom {
        /// Display form of the offending expression.
        expr: String,
    },
    /// A rational number with a zero denominator.
    #[error("rational {num}/0 has a zero denominator")]
    ZeroDenominator {
        /// The numerator given.
        num: i64,
    },
    /// An expression passed to linear extraction is not linear in the given atoms.
    #[error("row {row} is not linear in `{var}`: its coefficient still depends on it")]
    NotLinear {
        /// Index of the offending expression.
        row: usize,
        /// Display form of the atom.
        var: String,
    },
}

/// Result alias for the crate.
pub type Result<T> = std::result::Result<T, SymError>;
