//! Activation dynamics: how the neural excitation `e(t)` (an input) becomes the muscle activation
//! `a(t)`.
//!
//! Both models keep SymPy's bookkeeping of the linear system `M·ẋ = F`: states `x`, inputs `r`
//! (the excitation), symbolic constants `p`, the mass matrix `M`, the forcing `F` and `rhs() = M⁻¹F`.
//! Names follow SymPy: the excitation is the dynamic symbol `e_{name}`, the activation `a_{name}`.

use sinew_sym::{Arena, Expr, Number};

use crate::error::{BioError, Result};
use crate::symbols::{constant_symbols, numeric};

fn check_name(name: &str) -> Result<()> {
    if name.is_empty() {
        Err(BioError::EmptyName)
    } else {
        Ok(())
    }
}

/// Fails if `e` is a number that is not strictly positive (symbols pass: checked later with values).
pub(crate) fn check_positive(a: &Arena, e: Expr, what: impl FnOnce() -> String) -> Result<()> {
    match numeric(a, e) {
        Some(v) if !(v > 0.0 && v.is_finite()) => Err(BioError::NonPositive {
            name: what(),
            value: v,
        }),
        _ => Ok(()),
    }
}

/// Fails if `v` is not strictly positive and finite.
pub(crate) fn require_positive(v: f64, what: impl FnOnce() -> String) -> Result<()> {
    if v > 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(BioError::NonPositive {
            name: what(),
            value: v,
        })
    }
}

/// Zeroth-order activation: the activation *is* the excitation (`a ≡ e`); no state, no equation.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct ZerothOrderActivation {
    name: String,
    excitation: Expr,
}

impl ZerothOrderActivation {
    /// Zeroth-order activation named `name` (excitation `e_{name}`).
    pub fn new(a: &Arena, name: &str) -> Result<Self> {
        check_name(name)?;
        Ok(Self {
            name: name.to_owned(),
            excitation: a.dynamic(&format!("e_{name}")),
        })
    }

    /// The same as [`Self::new`] (SymPy has `with_defaults` here too, with nothing to default).
    pub fn with_defaults(a: &Arena, name: &str) -> Result<Self> {
        Self::new(a, name)
    }

    /// The name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The excitation `e_{name}(t)`, which is also the activation.
    pub fn excitation(&self) -> Expr {
        self.excitation
    }
}

/// First-order activation dynamics of DeGroote et al. (2016):
///
/// ```text
/// f     = ½·tanh(b·(e − a))
/// z     = ½ + (3/2)·a
/// da/dt = [ (½ + f)/(τ_a·z) + z·(½ − f)/τ_d ]·(e − a)
/// ```
///
/// `b` smooths the switch between the activation time constant `τ_a` (when `e > a`) and the
/// deactivation time constant `τ_d`. SymPy's `with_defaults` uses `τ_a = 0.015 s`, `τ_d = 0.060 s`,
/// `b = 10` (the paper, and OpenSim until 2025, use `b = 0.1`, which is almost linear).
/// Neither `a` nor `e` is clamped.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct FirstOrderActivationDeGroote2016 {
    name: String,
    excitation: Expr,
    activation: Expr,
    activation_time_constant: Expr,
    deactivation_time_constant: Expr,
    smoothing_rate: Expr,
    rate: Expr,
}

impl FirstOrderActivationDeGroote2016 {
    /// SymPy's `with_defaults` activation time constant `τ_a`, in seconds.
    pub const DEFAULT_ACTIVATION_TIME_CONSTANT: f64 = 0.015;
    /// SymPy's `with_defaults` deactivation time constant `τ_d`, in seconds.
    pub const DEFAULT_DEACTIVATION_TIME_CONSTANT: f64 = 0.060;
    /// SymPy's `with_defaults` smoothing rate `b`.
    pub const DEFAULT_SMOOTHING_RATE: f64 = 10.0;

    /// First-order activation named `name`. A constant given as `None` becomes the symbol
    /// `tau_a_{name}`, `tau_d_{name}` or `b_{name}`. Numeric constants must be positive.
    pub fn new(
        a: &Arena,
        name: &str,
        activation_time_constant: Option<Expr>,
        deactivation_time_constant: Option<Expr>,
        smoothing_rate: Option<Expr>,
    ) -> Result<Self> {
        check_name(name)?;
        let tau_a = activation_time_constant.unwrap_or_else(|| a.symbol(&format!("tau_a_{name}")));
        let tau_d =
            deactivation_time_constant.unwrap_or_else(|| a.symbol(&format!("tau_d_{name}")));
        let b = smoothing_rate.unwrap_or_else(|| a.symbol(&format!("b_{name}")));
        check_positive(a, tau_a, || format!("activation time constant of {name}"))?;
        check_positive(a, tau_d, || format!("deactivation time constant of {name}"))?;
        check_positive(a, b, || format!("smoothing rate of {name}"))?;
        let excitation = a.dynamic(&format!("e_{name}"));
        let activation = a.dynamic(&format!("a_{name}"));
        let rate = Self::rate_expr(a, excitation, activation, tau_a, tau_d, b);
        Ok(Self {
            name: name.to_owned(),
            excitation,
            activation,
            activation_time_constant: tau_a,
            deactivation_time_constant: tau_d,
            smoothing_rate: b,
            rate,
        })
    }

    /// SymPy's `with_defaults`: `τ_a = 0.015`, `τ_d = 0.060`, `b = 10` (floats).
    pub fn with_defaults(a: &Arena, name: &str) -> Result<Self> {
        Self::new(
            a,
            name,
            Some(a.float(Self::DEFAULT_ACTIVATION_TIME_CONSTANT)),
            Some(a.float(Self::DEFAULT_DEACTIVATION_TIME_CONSTANT)),
            Some(a.float(Self::DEFAULT_SMOOTHING_RATE)),
        )
    }

    /// Every constant symbolic (`tau_a_{name}`, `tau_d_{name}`, `b_{name}`).
    pub fn symbolic(a: &Arena, name: &str) -> Result<Self> {
        Self::new(a, name, None, None, None)
    }

    fn rate_expr(a: &Arena, e: Expr, act: Expr, tau_a: Expr, tau_d: Expr, b: Expr) -> Expr {
        let half = a.ex(a.number(Number::HALF));
        let three_halves = a.number(Number::Rational(3, 2));
        let (e, act) = (a.ex(e), a.ex(act));
        let (tau_a, tau_d, b) = (a.ex(tau_a), a.ex(tau_d), a.ex(b));
        let f = half * (b * (e - act)).tanh();
        let z = half + act * three_halves;
        (((half + f) / (tau_a * z) + z * (half - f) / tau_d) * (e - act)).id()
    }

    /// The name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The excitation `e_{name}(t)` (an input).
    pub fn excitation(&self) -> Expr {
        self.excitation
    }

    /// The activation `a_{name}(t)` (the state).
    pub fn activation(&self) -> Expr {
        self.activation
    }

    /// `τ_a`.
    pub fn activation_time_constant(&self) -> Expr {
        self.activation_time_constant
    }

    /// `τ_d`.
    pub fn deactivation_time_constant(&self) -> Expr {
        self.deactivation_time_constant
    }

    /// `b`.
    pub fn smoothing_rate(&self) -> Expr {
        self.smoothing_rate
    }

    /// `da/dt` as a function of `a` and `e`.
    pub fn rate(&self) -> Expr {
        self.rate
    }
}

/// Either activation model; what a musculotendon holds.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Activation {
    /// `a ≡ e`.
    ZerothOrder(ZerothOrderActivation),
    /// DeGroote 2016 first-order dynamics.
    FirstOrder(FirstOrderActivationDeGroote2016),
}

impl From<ZerothOrderActivation> for Activation {
    fn from(z: ZerothOrderActivation) -> Self {
        Activation::ZerothOrder(z)
    }
}

impl From<FirstOrderActivationDeGroote2016> for Activation {
    fn from(f: FirstOrderActivationDeGroote2016) -> Self {
        Activation::FirstOrder(f)
    }
}

impl Activation {
    /// The name.
    pub fn name(&self) -> &str {
        match self {
            Activation::ZerothOrder(z) => z.name(),
            Activation::FirstOrder(f) => f.name(),
        }
    }

    /// The excitation `e_{name}(t)`.
    pub fn excitation(&self) -> Expr {
        match self {
            Activation::ZerothOrder(z) => z.excitation(),
            Activation::FirstOrder(f) => f.excitation(),
        }
    }

    /// The activation: `a_{name}(t)`, or the excitation for zeroth order.
    pub fn activation(&self) -> Expr {
        match self {
            Activation::ZerothOrder(z) => z.excitation(),
            Activation::FirstOrder(f) => f.activation(),
        }
    }

    /// The order of the dynamics (0 or 1), the number of states.
    pub fn order(&self) -> usize {
        match self {
            Activation::ZerothOrder(_) => 0,
            Activation::FirstOrder(_) => 1,
        }
    }

    /// The states `x` (`[a]` or empty).
    pub fn state(&self) -> Vec<Expr> {
        match self {
            Activation::ZerothOrder(_) => vec![],
            Activation::FirstOrder(f) => vec![f.activation()],
        }
    }

    /// The inputs `r` (`[e]`).
    pub fn inputs(&self) -> Vec<Expr> {
        vec![self.excitation()]
    }

    /// SymPy's alias `x` of [`Self::state`].
    pub fn x(&self) -> Vec<Expr> {
        self.state()
    }

    /// SymPy's alias `r` of [`Self::inputs`].
    pub fn r(&self) -> Vec<Expr> {
        self.inputs()
    }

    /// Every constant expression of the model (`[τ_a, τ_d, b]` or empty).
    pub fn constant_exprs(&self) -> Vec<Expr> {
        match self {
            Activation::ZerothOrder(_) => vec![],
            Activation::FirstOrder(f) => vec![
                f.activation_time_constant,
                f.deactivation_time_constant,
                f.smoothing_rate,
            ],
        }
    }

    /// The constant symbols `p` the constants depend on, in order.
    pub fn constants(&self, a: &Arena) -> Vec<Expr> {
        constant_symbols(a, &self.constant_exprs())
    }

    /// The mass matrix `M` (`[[1]]` or empty), row-major.
    pub fn mass_matrix(&self, a: &Arena) -> Vec<Vec<Expr>> {
        match self {
            Activation::ZerothOrder(_) => vec![],
            Activation::FirstOrder(_) => vec![vec![a.int(1)]],
        }
    }

    /// The forcing `F` (`[da/dt]` or empty).
    pub fn forcing(&self) -> Vec<Expr> {
        match self {
            Activation::ZerothOrder(_) => vec![],
            Activation::FirstOrder(f) => vec![f.rate()],
        }
    }

    /// `ẋ = M⁻¹F` (here simply `F`).
    pub fn rhs(&self) -> Vec<Expr> {
        self.forcing()
    }

    /// Checks a numeric state: the constants positive and the activation (for zeroth order the
    /// excitation) in `[0, 1]`. `value` gives the value of each atom, as for
    /// [`Arena::eval_many`].
    pub fn validate(&self, a: &Arena, value: impl Fn(Expr) -> Option<f64>) -> Result<()> {
        let mut exprs = self.constant_exprs();
        exprs.push(self.activation());
        let v = a.eval_many(&exprs, value)?;
        let (consts, act) = v.split_at(v.len() - 1);
        let what = [
            "activation time constant",
            "deactivation time constant",
            "smoothing rate",
        ];
        for (&c, w) in consts.iter().zip(what) {
            require_positive(c, || format!("{w} of {}", self.name()))?;
        }
        let act = act[0];
        if !(0.0..=1.0).contains(&act) {
            return Err(BioError::ActivationOutOfRange {
                name: self.name().to_owned(),
                value: act,
            });
        }
        Ok(())
    }
}
