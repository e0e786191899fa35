//! Integration options: method, tolerances, output, stops and events.

use std::fmt;
use std::sync::Arc;

/// Integration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Dormand–Prince 5(4) with 4th-order dense output (Hairer's DOPRI5). Non-stiff.
    #[default]
    Dopri5,
    /// Tsitouras 5(4) with its 4th-order dense output (Tsit5). Non-stiff; for the
    /// same tolerance it usually needs fewer steps than DOPRI5.
    Tsit5,
    /// Dormand–Prince 8(5,3) with 7th-order dense output (Hairer's DOP853). Non-stiff.
    Dop853,
    /// Radau IIA, order 5, 3 stages (Hairer's RADAU5). Stiff, DAEs of index 1.
    Radau5,
    /// Rosenbrock method Rodas5P (Steinebach 2023), order 5(4). Stiff, DAEs of index 1.
    Rodas5P,
    /// Variable-order (1–5) BDF/NDF as SciPy's `BDF`. Stiff, DAEs of index 1.
    Bdf,
}

impl Method {
    /// Every method, nonstiff first.
    pub const ALL: [Method; 6] = [
        Method::Dopri5,
        Method::Tsit5,
        Method::Dop853,
        Method::Radau5,
        Method::Rodas5P,
        Method::Bdf,
    ];

    /// Whether the method uses a Jacobian (and supports non-identity mass matrices).
    pub fn is_implicit(self) -> bool {
        matches!(self, Method::Radau5 | Method::Rodas5P | Method::Bdf)
    }

    /// The method's name as command lines and sweep specs spell it: `dopri5`, `tsit5`, `dop853`,
    /// `radau5`, `rodas5p`, `bdf`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Dopri5 => "dopri5",
            Method::Tsit5 => "tsit5",
            Method::Dop853 => "dop853",
            Method::Radau5 => "radau5",
            Method::Rodas5P => "rodas5p",
            Method::Bdf => "bdf",
        }
    }

    /// The method called `name` ([`Method::name`], any letter case), or `None`.
    ///
    /// ```
    /// use sinew_ode::Method;
    /// assert_eq!(Method::from_name("Rodas5P"), Some(Method::Rodas5P));
    /// assert_eq!(Method::from_name("rk45"), None);
    /// ```
    pub fn from_name(name: &str) -> Option<Method> {
        Method::ALL
            .into_iter()
            .find(|m| m.name().eq_ignore_ascii_case(name))
    }
}

/// How a method turns the user's `rtol`/`atol` into the target its local
/// error estimate is held to.
///
/// Every method estimates the local error of a step and accepts the step
/// when the RMS of `err_i / (atol_i + rtol_i |x_i|)` is at most 1. By
/// default ([`ToleranceMode::Local`]) that is the whole story, for every
/// method: `rtol` and `atol` are the local error target as given, in
/// Hairer's and SUNDIALS' sense, with no hidden factor. The achieved global
/// error then differs from method to method (RADAU5 and Rodas5P advance the
/// higher-order solution of an embedded pair and land below the tolerance;
/// BDF's errors of many short steps accumulate): the ratios measured on the
/// Test Set problems are in the crate docs. The other modes change the
/// target on purpose and say so in their name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ToleranceMode {
    /// Default. The tolerances are the local error target of every method,
    /// as given (SciPy's and SUNDIALS' interpretation; [`Method::Bdf`] then
    /// follows SciPy's `BDF` step for step, up to the rounding of its step,
    /// see the crate docs).
    #[default]
    Local,
    /// As [`ToleranceMode::Local`], except that RADAU5 applies Hairer's
    /// transformation `rtol' = 0.1 rtol^(2/3)`, `atol' = rtol' atol / rtol`
    /// (Hairer & Wanner II, §IV.8, the default of Hairer's Fortran code:
    /// looser than `rtol` below `1e-3`, tighter above). Other methods are
    /// unaffected.
    Hairer,
    /// Tighten the implicit methods' internal tolerances by a measured
    /// factor per method (see [`ToleranceMode::factor_at`]) so that at equal
    /// `rtol` they deliver at least the significant digits of SciPy's
    /// `Radau` on the Test Set problems HIRES, ROBER, VDPOL, OREGO and POLLU:
    /// RADAU5 by `0.1`, Rodas5P by `1e-3`, BDF by `rtol' = 0.1 rtol^1.5`
    /// down to `1e-13`. The explicit methods use the tolerances as given.
    /// A run in this mode costs what the tighter tolerance costs: choose it
    /// only to reproduce another library's digits at its nominal tolerance.
    TightenToScipyRadauDigits,
}

impl ToleranceMode {
    /// The factor by which `method` multiplies both `rtol` and `atol` in
    /// this mode (RADAU5's `Hairer` transformation is not a plain factor and
    /// is applied by the method itself; this returns 1 for it).
    ///
    /// The factors of [`ToleranceMode::TightenToScipyRadauDigits`] were
    /// measured (`benches/work_precision.rs` and `benches/scipy_reference.py`)
    /// as the largest of `1, 0.5, 0.3, 10^-k` meeting SciPy Radau's digits
    /// with a lead of at least 0.2 digit on HIRES, ROBER, VDPOL, OREGO and
    /// POLLU at rtol `1e-6` and `1e-8`: RADAU5 `0.1` (POLLU at `1e-6`),
    /// Rodas5P `1e-3` (VDPOL). BDF's factor depends on the tolerance, so this
    /// returns its value at `rtol = 1e-6` (`1e-4`); see
    /// [`ToleranceMode::factor_at`].
    pub fn factor(self, method: Method) -> f64 {
        match (self, method) {
            (ToleranceMode::TightenToScipyRadauDigits, Method::Radau5) => RADAU5_FACTOR,
            (ToleranceMode::TightenToScipyRadauDigits, Method::Rodas5P) => RODAS5P_FACTOR,
            (ToleranceMode::TightenToScipyRadauDigits, Method::Bdf) => bdf_factor(1e-6),
            _ => 1.0,
        }
    }

    /// The factor actually applied to `method`'s tolerances when the
    /// smallest positive component of the user's `rtol` is `rtol_min`:
    /// [`ToleranceMode::factor`] for every method but BDF, which in
    /// [`ToleranceMode::TightenToScipyRadauDigits`] runs at the internal
    /// `rtol' = 0.1 rtol^1.5` (factor `0.1 sqrt(rtol)`), floored at `1e-13`
    /// and never looser than the user's (a multistep method without local
    /// extrapolation gains about 0.8 digit per decade of its own tolerance,
    /// SciPy's Radau about 1.2 per decade of `rtol`, so no fixed factor
    /// serves both `1e-6` and `1e-8`).
    pub fn factor_at(self, method: Method, rtol_min: f64) -> f64 {
        if self == ToleranceMode::TightenToScipyRadauDigits && method == Method::Bdf {
            bdf_factor(rtol_min)
        } else {
            self.factor(method)
        }
    }
}

/// BDF's factor in [`ToleranceMode::TightenToScipyRadauDigits`] at the
/// user's smallest rtol `rtol_min` (see [`ToleranceMode::factor_at`]).
fn bdf_factor(rtol_min: f64) -> f64 {
    if !(rtol_min.is_finite() && rtol_min > 0.0) {
        return 1.0;
    }
    let f = BDF_FACTOR_SCALE * rtol_min.sqrt();
    f.max(BDF_RTOL_FLOOR / rtol_min).min(1.0)
}

/// Smallest internal rtol to which [`ToleranceMode::TightenToScipyRadauDigits`]
/// takes BDF's.
const BDF_RTOL_FLOOR: f64 = 1e-13;
/// `a` of BDF's `rtol' = a rtol^1.5` in [`ToleranceMode::TightenToScipyRadauDigits`].
const BDF_FACTOR_SCALE: f64 = 0.1;
/// RADAU5's factor in [`ToleranceMode::TightenToScipyRadauDigits`].
const RADAU5_FACTOR: f64 = 0.1;
/// Rodas5P's factor in [`ToleranceMode::TightenToScipyRadauDigits`].
const RODAS5P_FACTOR: f64 = 1e-3;

/// A tolerance, either one value for all components or one per component.
#[derive(Debug, Clone, PartialEq)]
pub enum Tolerance {
    /// The same value for every component.
    Scalar(f64),
    /// One value per component (length must equal the system dimension).
    PerComponent(Vec<f64>),
}

impl From<f64> for Tolerance {
    fn from(v: f64) -> Self {
        Tolerance::Scalar(v)
    }
}

impl From<Vec<f64>> for Tolerance {
    fn from(v: Vec<f64>) -> Self {
        Tolerance::PerComponent(v)
    }
}

impl From<&[f64]> for Tolerance {
    fn from(v: &[f64]) -> Self {
        Tolerance::PerComponent(v.to_vec())
    }
}

impl Tolerance {
    /// Expand into `out` (length `n`); `Err` with a message if lengths differ
    /// or a value is negative or not finite.
    pub(crate) fn expand(&self, name: &str, out: &mut [f64]) -> Result<(), String> {
        match self {
            Tolerance::Scalar(v) => out.fill(*v),
            Tolerance::PerComponent(v) => {
                if v.len() != out.len() {
                    return Err(format!(
                        "{name} has {} components, system has {}",
                        v.len(),
                        out.len()
                    ));
                }
                out.copy_from_slice(v);
            }
        }
        if out.iter().any(|v| !v.is_finite() || *v < 0.0) {
            return Err(format!("{name} must be finite and non-negative"));
        }
        Ok(())
    }
}

/// Which sign changes of an event function count.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Direction {
    /// `g` going from negative to non-negative.
    Rising,
    /// `g` going from positive to non-positive.
    Falling,
    /// Either.
    #[default]
    Both,
}

/// A root function `g(t, x)` whose zeros are events.
///
/// Implemented for every `Fn(f64, &[f64]) -> f64 + Send + Sync` closure.
pub trait EventFunction: Send + Sync {
    /// Value of the root function at `(t, x)`.
    fn value(&self, t: f64, x: &[f64]) -> f64;
}

impl<F: Fn(f64, &[f64]) -> f64 + Send + Sync> EventFunction for F {
    fn value(&self, t: f64, x: &[f64]) -> f64 {
        self(t, x)
    }
}

/// An event: a root function, the crossing direction that counts, and
/// whether it ends the integration.
///
/// Roots are located on the dense output of each accepted step (Illinois
/// method, to a few ulps of `t`); a root function that changes sign twice
/// within one step is not seen.
#[derive(Clone)]
pub struct Event {
    /// The root function.
    pub function: Arc<dyn EventFunction>,
    /// Which crossings count.
    pub direction: Direction,
    /// Stop the integration at the first counted crossing.
    pub terminal: bool,
}

impl fmt::Debug for Event {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Event")
            .field("direction", &self.direction)
            .field("terminal", &self.terminal)
            .finish_non_exhaustive()
    }
}

impl Event {
    /// A non-terminal event counting crossings in both directions.
    pub fn new(function: impl EventFunction + 'static) -> Self {
        Self {
            function: Arc::new(function),
            direction: Direction::Both,
            terminal: false,
        }
    }

    /// Set the direction.
    pub fn direction(mut self, direction: Direction) -> Self {
        self.direction = direction;
        self
    }

    /// Set whether the event is terminal.
    pub fn terminal(mut self, terminal: bool) -> Self {
        self.terminal = terminal;
        self
    }
}

/// Options of one integration. Build with [`Options::new`] and the setters,
/// or set the public fields.
#[derive(Debug, Clone)]
pub struct Options {
    /// Integration method.
    pub method: Method,
    /// Relative tolerance (default `1e-6`). May be 0 for a component with a
    /// positive `atol` (pure absolute control). Error norms are Hairer's RMS
    /// of `err_i / (atol_i + rtol_i |x_i|)`; how each method interprets the
    /// pair is set by [`Options::tolerance_mode`].
    pub rtol: Tolerance,
    /// Absolute tolerance (default `1e-9`).
    pub atol: Tolerance,
    /// How `rtol`/`atol` map to each method's local error target (default
    /// [`ToleranceMode::Local`]: as given, for every method).
    pub tolerance_mode: ToleranceMode,
    /// Initial step size; `None` lets the method choose (Hairer's `hinit`
    /// for identity mass matrices, `1e-6` otherwise). Used again at every
    /// segment start.
    pub h0: Option<f64>,
    /// Largest step size (default: unlimited).
    pub h_max: f64,
    /// Maximum number of step attempts, accepted plus rejected, over the
    /// whole integration (default `100_000`).
    pub max_steps: usize,
    /// Output times (sorted in the direction of integration, within the
    /// span). Computed by dense output,
    /// never by shortening steps. When `None`, every accepted step is output.
    pub t_eval: Option<Vec<f64>>,
    /// Also output every accepted step when `t_eval` is given (merged in
    /// time order).
    pub every_step: bool,
    /// Times strictly inside the span at which the solver stops exactly and
    /// restarts (fresh first stage, initial step and Jacobian). They split
    /// the span into segments, announced by [`crate::System::enter_segment`].
    /// Need not be sorted; values outside the span are ignored.
    pub tstops: Vec<f64>,
    /// Event (root) functions; reported with their index in this vector.
    pub events: Vec<Event>,
    /// The state is this many independent systems of equal size, interleaved: component `i`
    /// belongs to system `i mod norm_groups` (default 1). The error norm of a step is then the
    /// largest of the systems' own RMS norms (and the initial step the smallest of their own
    /// choices, a system at rest not voting), so every system meets its tolerance exactly as it
    /// would integrated alone while
    /// all take one step sequence — what a two-lane SIMD right-hand side needs. Two identical
    /// systems take exactly the steps of one. Explicit methods only (RADAU5, Rodas5P and BDF
    /// reject a value above 1); must divide the dimension.
    pub norm_groups: usize,
}

impl Default for Options {
    fn default() -> Self {
        Self::new(Method::default())
    }
}

impl Options {
    /// Defaults for `method`: `rtol = 1e-6`, `atol = 1e-9`, output at every step.
    pub fn new(method: Method) -> Self {
        Self {
            method,
            rtol: Tolerance::Scalar(1e-6),
            atol: Tolerance::Scalar(1e-9),
            tolerance_mode: ToleranceMode::default(),
            h0: None,
            h_max: f64::INFINITY,
            max_steps: 100_000,
            t_eval: None,
            every_step: false,
            tstops: Vec::new(),
            events: Vec::new(),
            norm_groups: 1,
        }
    }

    /// Set the relative tolerance.
    pub fn rtol(mut self, rtol: impl Into<Tolerance>) -> Self {
        self.rtol = rtol.into();
        self
    }

    /// Set the absolute tolerance.
    pub fn atol(mut self, atol: impl Into<Tolerance>) -> Self {
        self.atol = atol.into();
        self
    }

    /// Set how the tolerances are interpreted (see [`ToleranceMode`]).
    pub fn tolerance_mode(mut self, mode: ToleranceMode) -> Self {
        self.tolerance_mode = mode;
        self
    }

    /// Set the initial step size.
    pub fn h0(mut self, h0: f64) -> Self {
        self.h0 = Some(h0);
        self
    }

    /// Set the largest step size.
    pub fn h_max(mut self, h_max: f64) -> Self {
        self.h_max = h_max;
        self
    }

    /// Set the step-attempt limit.
    pub fn max_steps(mut self, max_steps: usize) -> Self {
        self.max_steps = max_steps;
        self
    }

    /// Output at these times (by dense output).
    pub fn t_eval(mut self, t_eval: Vec<f64>) -> Self {
        self.t_eval = Some(t_eval);
        self
    }

    /// Also record every accepted step when `t_eval` is set.
    pub fn every_step(mut self, every_step: bool) -> Self {
        self.every_step = every_step;
        self
    }

    /// Set the stop times.
    pub fn tstops(mut self, tstops: Vec<f64>) -> Self {
        self.tstops = tstops;
        self
    }

    /// Add an event.
    pub fn event(mut self, event: Event) -> Self {
        self.events.push(event);
        self
    }

    /// Set the number of interleaved independent systems the error norm treats separately
    /// (see [`Options::norm_groups`]).
    pub fn norm_groups(mut self, groups: usize) -> Self {
        self.norm_groups = groups;
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scipy_digits_bdf_factor_follows_the_power_law_down_to_the_floor() {
        let c = ToleranceMode::TightenToScipyRadauDigits;
        // Factors are 0.1 sqrt(rtol) or exact quotients: compare to 1e-12 relative.
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b;
        // rtol' = 0.1 rtol^1.5: 1e-4 -> 1e-7, 1e-6 -> 1e-10, 1e-8 -> 1e-13.
        assert!(close(c.factor_at(Method::Bdf, 1e-4), 1e-3));
        assert!(close(c.factor_at(Method::Bdf, 1e-6), 1e-4));
        assert!(close(c.factor_at(Method::Bdf, 1e-8), 1e-5));
        assert!(close(c.factor(Method::Bdf), 1e-4));
        // Internal rtol 1e-13, not 3e-15.
        assert!(close(c.factor_at(Method::Bdf, 1e-9), 1e-4));
        // Below the floor the user's tolerance is used as given, and the
        // factor never loosens it.
        assert!(close(c.factor_at(Method::Bdf, 1e-14), 1.0));
        assert!(close(c.factor_at(Method::Bdf, 1e3), 1.0));
        assert!(close(c.factor_at(Method::Bdf, f64::INFINITY), 1.0));
        assert!(close(c.factor_at(Method::Rodas5P, 1e-12), 1e-3));
        assert!(close(
            ToleranceMode::Local.factor_at(Method::Bdf, 1e-6),
            1.0
        ));
    }
}
