//! Step-size controllers.

/// Hairer's PI (Lund-stabilised) controller of DOPRI5/DOP853:
/// `fac = err^(1/q - 0.75β or 0.2β) / facold^β`, limited to `[1/fac2, 1/fac1]`
/// after dividing by the safety factor.
#[derive(Debug, Clone)]
pub(crate) struct PiController {
    expo1: f64,
    beta: f64,
    /// Largest step decrease factor inverse (`1/fac1`).
    facc1: f64,
    /// Largest step increase factor inverse (`1/fac2`).
    facc2: f64,
    safe: f64,
    /// `ln facold`: the log of the last accepted error norm (at least `1e-4`).
    ln_facold: f64,
}

/// `ln 1e-4`, the controller's memory at a (re)start.
const LN_FACOLD0: f64 = -9.210340371976182;

/// Outcome of a controller decision.
pub(crate) enum Decision {
    /// Accept the step; propose the next size.
    Accept(f64),
    /// Reject the step; retry with this size.
    Reject(f64),
}

impl PiController {
    /// DOPRI5 defaults: β = 0.04, fac1 = 0.2, fac2 = 10, safe = 0.9.
    pub(crate) fn dopri5() -> Self {
        let beta = 0.04;
        Self {
            expo1: 0.2 - beta * 0.75,
            beta,
            facc1: 1.0 / 0.2,
            facc2: 1.0 / 10.0,
            safe: 0.9,
            ln_facold: LN_FACOLD0,
        }
    }

    /// DOP853 defaults: β = 0, fac1 = 0.333, fac2 = 6, safe = 0.9.
    pub(crate) fn dop853() -> Self {
        let beta = 0.0;
        Self {
            expo1: 1.0 / 8.0 - beta * 0.2,
            beta,
            facc1: 1.0 / 0.333,
            facc2: 1.0 / 6.0,
            safe: 0.9,
            ln_facold: LN_FACOLD0,
        }
    }

    /// Reset the memory at a (re)start.
    pub(crate) fn reset(&mut self) {
        self.ln_facold = LN_FACOLD0;
    }

    /// Decide on a step of size `h` with error norm `err`.
    ///
    /// The powers go through one logarithm and one exponential per step,
    /// `err^expo1 / facold^β = exp(expo1·ln err − β·ln facold)`, with `ln facold` kept from the
    /// last acceptance: two `powf` calls cost about three times as much (callgrind, tutorial
    /// Tsit5 run: 23 k of 1.49 M instructions). The result differs from Hairer's `pow` form by a
    /// few ulps of the step-size factor.
    pub(crate) fn decide(&mut self, h: f64, err: f64) -> Decision {
        let ln_err = err.ln();
        let fac = (self.expo1 * ln_err - self.beta * self.ln_facold).exp();
        let fac = (fac / self.safe).min(self.facc1).max(self.facc2);
        if err <= 1.0 {
            self.ln_facold = ln_err.max(LN_FACOLD0);
            Decision::Accept(h / fac)
        } else {
            let fac11 = (self.expo1 * ln_err).exp();
            Decision::Reject(h / self.facc1.min(fac11 / self.safe))
        }
    }
}
