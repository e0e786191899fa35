//! Shared helpers for the integration tests: reference data and comparisons.
#![allow(dead_code)]

use serde_json::Value;
use sinew_sym::{Arena, Expr, FxHashMap};

/// The reference vectors, copied from the spec into `tests/data/`.
pub fn data(name: &str) -> Value {
    let text = match name {
        "curve_values" => include_str!("../data/curve_values.json"),
        "musculotendon_vectors" => include_str!("../data/musculotendon_vectors.json"),
        "wrapping_vectors" => include_str!("../data/wrapping_vectors.json"),
        "tutorial_reference" => include_str!("../data/tutorial_reference.json"),
        _ => panic!("no data file {name}"),
    };
    serde_json::from_str(text).expect("valid JSON")
}

/// `v` as an `f64`.
pub fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// `v` as a vector of `f64`.
pub fn fs(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(f).collect()
}

/// Asserts `|got − want| ≤ rel·|want|` (or `got == want` exactly when `want` is 0).
#[track_caller]
pub fn assert_rel(got: f64, want: f64, rel: f64, what: &str) {
    if want == 0.0 {
        assert!(got.abs() <= rel, "{what}: got {got:e}, want exactly 0");
        return;
    }
    let err = (got - want).abs() / want.abs();
    assert!(
        err <= rel,
        "{what}: got {got:.17e}, want {want:.17e}, relative error {err:.3e} > {rel:e}"
    );
}

/// Asserts `|got − want| ≤ abs`.
#[track_caller]
pub fn assert_abs(got: f64, want: f64, abs: f64, what: &str) {
    let err = (got - want).abs();
    assert!(
        err <= abs,
        "{what}: got {got:.17e}, want {want:.17e}, error {err:.3e} > {abs:e}"
    );
}

/// An atom → value table usable as `eval_many`'s lookup.
#[derive(Default, Clone)]
pub struct Values(pub FxHashMap<Expr, f64>);

impl Values {
    pub fn new() -> Self {
        Self::default()
    }
    pub fn set(&mut self, e: Expr, v: f64) -> &mut Self {
        self.0.insert(e, v);
        self
    }
    pub fn sym(&mut self, a: &Arena, name: &str, v: f64) -> &mut Self {
        self.set(a.symbol(name), v)
    }
    pub fn dynamic(&mut self, a: &Arena, name: &str, v: f64) -> &mut Self {
        self.set(a.dynamic(name), v)
    }
    pub fn get(&self) -> impl Fn(Expr) -> Option<f64> + '_ {
        |e| self.0.get(&e).copied()
    }
    pub fn eval(&self, a: &Arena, e: Expr) -> f64 {
        a.eval_many(&[e], self.get()).expect("all atoms bound")[0]
    }
    pub fn eval_all(&self, a: &Arena, es: &[Expr]) -> Vec<f64> {
        a.eval_many(es, self.get()).expect("all atoms bound")
    }
}

/// Evaluates a one-variable expression builder `build(x)` at `x`.
pub fn eval1(a: &Arena, build: impl Fn(Expr) -> Expr, x: f64) -> f64 {
    let s = a.symbol("__x");
    let e = build(s);
    a.eval_many(&[e], |atom| (atom == s).then_some(x))
        .expect("only x is free")[0]
}
