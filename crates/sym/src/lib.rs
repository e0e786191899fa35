//! # sinew-sym: the symbolic core of Sinew
//!
//! A hash-consed expression DAG built for code generation. Every distinct expression is stored once
//! in an [`Arena`] and named by a `Copy` id ([`Expr`], a `u32`), so structurally equal subexpressions
//! are shared automatically and equality is an id comparison. On top of it: cheap canonical forms
//! (flattened, sorted sums and products, collected coefficients and powers, exact rational folding),
//! partial and total time derivatives, substitution, linear extraction (mass matrices), an f64
//! interpreter whose semantics the JIT reproduces, SymPy-like printing and size metrics. Every
//! traversal is iterative and memoised per node, so a DAG of 10⁶ nodes is walked in O(nodes) with no
//! recursion (printing excepted).
//!
//! ```
//! use sinew_sym::Arena;
//! let a = Arena::new();
//! let q = a.dynamic("q");            // q(t)
//! let l = a.symbol("l");
//! let x = a.mul(l, a.sin(q));         // l*sin(q(t))
//! let v = a.dt(x);                    // l*q'(t)*cos(q(t))
//! assert_eq!(a.display(v).to_string(), "l*Derivative(q(t), t)*cos(q(t))");
//! ```
#![forbid(unsafe_code)]

mod arena;
mod build;
mod calculus;
mod display;
mod error;
mod eval;
mod hash;
mod linear;
mod metrics;
mod node;
mod number;
mod ops;
mod subs;

pub use arena::Arena;
pub use display::Display;
pub use error::{Result, SymError};
pub use eval::{Binding, pow_f64};
pub use hash::{FxHashMap, FxHashSet, FxHasher};
pub use linear::Linear;
pub use metrics::Metrics;
pub use node::{Cmp, Expr, Func, Func2, Name, Node, asinh, sign};
pub use number::Number;
pub use ops::{Ex, Operand};
