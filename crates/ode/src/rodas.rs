//! Rodas5P (in progress).

use crate::error::Error;
use crate::stepper::{Ctx, Stepper};
use crate::system::System;

/// Rodas5P state and workspace.
#[derive(Debug)]
pub(crate) struct Rodas5P {
    t: f64,
    x: Vec<f64>,
}

impl Rodas5P {
    pub(crate) fn new(n: usize) -> Self {
        Self {
            t: 0.0,
            x: vec![0.0; n],
        }
    }
}

impl Stepper for Rodas5P {
    fn begin<S: System + ?Sized>(
        &mut self,
        _ctx: &mut Ctx<'_>,
        _sys: &mut S,
        t: f64,
        x: &[f64],
        _t_end: f64,
    ) -> Result<(), Error> {
        self.t = t;
        self.x.copy_from_slice(x);
        Err(Error::BadInput {
            what: "not implemented".into(),
        })
    }
    fn step<S: System + ?Sized>(
        &mut self,
        _ctx: &mut Ctx<'_>,
        _sys: &mut S,
        _t_end: f64,
    ) -> Result<(), Error> {
        unreachable!()
    }
    fn t(&self) -> f64 {
        self.t
    }
    fn x(&self) -> &[f64] {
        &self.x
    }
    fn t_old(&self) -> f64 {
        self.t
    }
    fn interpolate(&self, _t: f64, out: &mut [f64]) {
        out.copy_from_slice(&self.x)
    }
}
