//! The mass matrix `M(t, x)`: storage, refresh and products.

use crate::system::{MassKind, System};

/// Mass matrix storage (empty for the identity).
#[derive(Debug, Clone)]
pub(crate) struct Mass {
    n: usize,
    kind: MassKind,
    m: Vec<f64>,
}

impl Mass {
    pub(crate) fn new(n: usize) -> Self {
        Self {
            n,
            kind: MassKind::Identity,
            m: Vec::new(),
        }
    }

    /// At the start of a solve: record the kind, fetch a constant matrix.
    pub(crate) fn start<S: System + ?Sized>(&mut self, sys: &mut S, t: f64, x: &[f64]) {
        self.kind = sys.mass_kind();
        if self.kind != MassKind::Identity {
            self.m.resize(self.n * self.n, 0.0);
            self.m.fill(0.0);
            sys.mass(t, x, &mut self.m);
        }
    }

    /// Re-evaluate a state-dependent matrix at `(t, x)`.
    pub(crate) fn refresh<S: System + ?Sized>(&mut self, sys: &mut S, t: f64, x: &[f64]) {
        if self.kind == MassKind::StateDependent {
            sys.mass(t, x, &mut self.m);
        }
    }

    pub(crate) fn kind(&self) -> MassKind {
        self.kind
    }

    /// `out = M v`.
    pub(crate) fn apply(&self, v: &[f64], out: &mut [f64]) {
        if self.kind == MassKind::Identity {
            out.copy_from_slice(v);
            return;
        }
        let n = self.n;
        for i in 0..n {
            let row = &self.m[i * n..(i + 1) * n];
            out[i] = row.iter().zip(v).map(|(a, b)| a * b).sum();
        }
    }

    /// Entry `(i, j)` of `M`.
    pub(crate) fn at(&self, i: usize, j: usize) -> f64 {
        if self.kind == MassKind::Identity {
            if i == j { 1.0 } else { 0.0 }
        } else {
            self.m[i * self.n + j]
        }
    }
}
