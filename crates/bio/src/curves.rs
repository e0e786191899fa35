//! The DeGroote et al. (2016) characteristic curves of a Hill-type musculotendon, their inverses and
//! their derivatives, as symbolic expressions.
//!
//! Each curve is plain data: its constants as [`Expr`]s (numbers or symbols) plus methods that build
//! the curve at an input expression. Three constant sets are provided for every curve:
//!
//! * `with_defaults`: the constants SymPy 1.14 uses (`CurveCls.with_defaults`), to the last digit;
//! * `symbolic(name)`: every constant a symbol named as SymPy names them
//!   (`c_0_fl_T_{name}`, `c_0_fl_M_pas_{name}`, `c_0_fl_M_act_{name}`, `c_0_fv_M_{name}`), so that
//!   derivatives with respect to the constants (SymPy's `fdiff`) are ordinary [`Arena::diff`]s;
//! * `opensim`: OpenSim's `DeGrooteFregly2016Muscle` re-fit, in which the active force–length curve
//!   is exactly 1 at the optimal length, the force–velocity curve is exactly 1 at zero velocity and 0
//!   at maximal shortening, the tendon curve is 0 at slack and the passive curve is 0 at `l̃_M = 0.2`.
//!
//! Inputs are normalised: `l̃_T = l_T/l_T_slack`, `l̃_M = l_M/l_M_opt`, `ṽ_M = v_M/v_M_max` (positive
//! when lengthening), forces divided by `F_M_max`.

use sinew_sym::{Arena, Cmp, Expr, Number};

fn floats<const N: usize>(a: &Arena, v: [f64; N]) -> [Expr; N] {
    v.map(|x| a.float(x))
}

fn symbols<const N: usize>(a: &Arena, curve: &str, name: &str) -> [Expr; N] {
    std::array::from_fn(|i| a.symbol(&format!("c_{i}_{curve}_{name}")))
}

// ---------------------------------------------------------------------------------------------
// Tendon force–length
// ---------------------------------------------------------------------------------------------

/// Tendon force–length curve `fl_T(l̃_T) = c0·exp(c3·(l̃_T − c1)) − c2`, with its inverse
/// `fl_T⁻¹(f) = ln((f + c2)/c0)/c3 + c1` (defined for `f > −c2`).
///
/// With SymPy's constants `fl_T(1) = −0.0130` (not 0) and `fl_T(1.049) = 1` (4.9 % strain at unit
/// force); with OpenSim's constants `fl_T(1) = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TendonForceLength {
    /// The constants `[c0, c1, c2, c3]`.
    pub c: [Expr; 4],
}

impl TendonForceLength {
    /// SymPy 1.14's `with_defaults` constants. `c3 = 33.93669377311689 ≈ ln(6.25)/0.054`.
    pub const SYMPY_DEFAULTS: [f64; 4] = [0.2, 0.995, 0.25, 33.93669377311689];

    /// OpenSim's tendon strain at unit normalised force (`tendon_strain_at_one_norm_force`).
    pub const OPENSIM_STRAIN_AT_ONE: f64 = 0.049;

    /// A curve with the given constants.
    pub fn new(c: [Expr; 4]) -> Self {
        Self { c }
    }

    /// A curve with numeric constants.
    pub fn from_values(a: &Arena, c: [f64; 4]) -> Self {
        Self::new(floats(a, c))
    }

    /// SymPy's `TendonForceLengthDeGroote2016.with_defaults` constants.
    pub fn with_defaults(a: &Arena) -> Self {
        Self::from_values(a, Self::SYMPY_DEFAULTS)
    }

    /// Every constant a symbol `c_{i}_fl_T_{name}`.
    pub fn symbolic(a: &Arena, name: &str) -> Self {
        Self::new(symbols(a, "fl_T", name))
    }

    /// OpenSim's curve with unit force at 4.9 % strain: `c = [0.2, 1, 0.2, ln 6 / 0.049]`.
    pub fn opensim(a: &Arena) -> Self {
        Self::opensim_with_strain(a, Self::OPENSIM_STRAIN_AT_ONE)
    }

    /// OpenSim's curve with unit force at the given strain: `c = [0.2, 1, 0.2, ln 6 / strain]`,
    /// zero force at slack.
    pub fn opensim_with_strain(a: &Arena, strain_at_one: f64) -> Self {
        Self::from_values(a, [0.2, 1.0, 0.2, (1.2f64 / 0.2).ln() / strain_at_one])
    }

    /// `fl_T(l̃_T)`.
    pub fn value(&self, a: &Arena, l_t: Expr) -> Expr {
        let [c0, c1, c2, c3] = self.c.map(|c| a.ex(c));
        let l = a.ex(l_t);
        (c0 * (c3 * (l - c1)).exp() - c2).id()
    }

    /// `d fl_T / d l̃_T = c0·c3·exp(c3·(l̃_T − c1))`.
    pub fn derivative(&self, a: &Arena, l_t: Expr) -> Expr {
        let [c0, c1, _, c3] = self.c.map(|c| a.ex(c));
        let l = a.ex(l_t);
        (c0 * c3 * (c3 * (l - c1)).exp()).id()
    }

    /// `fl_T⁻¹(f) = ln((f + c2)/c0)/c3 + c1`.
    pub fn inverse(&self, a: &Arena, f: Expr) -> Expr {
        let [c0, c1, c2, c3] = self.c.map(|c| a.ex(c));
        let f = a.ex(f);
        (((f + c2) / c0).log() / c3 + c1).id()
    }

    /// `d fl_T⁻¹ / d f = 1/(c3·(f + c2))`.
    pub fn inverse_derivative(&self, a: &Arena, f: Expr) -> Expr {
        let [_, _, c2, c3] = self.c.map(|c| a.ex(c));
        let f = a.ex(f);
        (1i64 / (c3 * (f + c2))).id()
    }

    /// The stiffness at a given force, `fl_T′(fl_T⁻¹(f)) = c3·(f + c2)`: the slope written in terms
    /// of the force, exact for any constants (this is what the tendon-force formulations use).
    pub fn stiffness_at_force(&self, a: &Arena, f: Expr) -> Expr {
        let [_, _, c2, c3] = self.c.map(|c| a.ex(c));
        let f = a.ex(f);
        (c3 * (f + c2)).id()
    }

    /// The lower bound `−c2` of the inverse's domain (the force as `l̃_T → −∞`).
    pub fn force_lower_bound(&self, a: &Arena) -> Expr {
        a.neg(self.c[2])
    }
}

// ---------------------------------------------------------------------------------------------
// Passive fibre force–length
// ---------------------------------------------------------------------------------------------

/// Passive fibre force–length curve
/// `fl_pas(l̃) = (exp(c1·(l̃ − 1)/c0) − o)/(exp(c1) − o)` with `o = exp(c1·(l̃₀ − 1)/c0)`, and its
/// inverse `fl_pas⁻¹(f) = c0·ln(f·(exp(c1) − o) + o)/c1 + 1`.
///
/// `c0` is the strain at unit force, `c1` the shape factor `k_PE` and `l̃₀` the normalised length at
/// which the passive force is zero. DeGroote 2016 and SymPy use `l̃₀ = 1` (the exact integer), so
/// `o = 1` and the formula is SymPy's `(exp(c1(l̃−1)/c0) − 1)/(exp(c1) − 1)` exactly; that curve is
/// slightly negative below `l̃ = 1`. OpenSim uses `l̃₀ = 0.2`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct FiberForceLengthPassive {
    /// The constants `[c0, c1]`.
    pub c: [Expr; 2],
    /// The normalised fibre length `l̃₀` at which the curve is zero (exactly 1 unless re-fitted).
    pub zero_force_length: Expr,
}

impl FiberForceLengthPassive {
    /// SymPy 1.14's `with_defaults` constants `[c0, c1] = [0.6, 4]`.
    pub const SYMPY_DEFAULTS: [f64; 2] = [0.6, 4.0];

    /// OpenSim's zero-force length `l̃₀ = 0.2`.
    pub const OPENSIM_ZERO_FORCE_LENGTH: f64 = 0.2;

    /// A curve with the given constants, zero at `l̃ = 1` (the DeGroote form).
    pub fn new(a: &Arena, c: [Expr; 2]) -> Self {
        Self {
            c,
            zero_force_length: a.int(1),
        }
    }

    /// A curve with numeric constants, zero at `l̃ = 1`.
    pub fn from_values(a: &Arena, c: [f64; 2]) -> Self {
        Self::new(a, floats(a, c))
    }

    /// SymPy's `FiberForceLengthPassiveDeGroote2016.with_defaults` constants.
    pub fn with_defaults(a: &Arena) -> Self {
        Self::from_values(a, Self::SYMPY_DEFAULTS)
    }

    /// Every constant a symbol `c_{i}_fl_M_pas_{name}` (zero force at `l̃ = 1`, as SymPy).
    pub fn symbolic(a: &Arena, name: &str) -> Self {
        Self::new(a, symbols(a, "fl_M_pas", name))
    }

    /// OpenSim's curve: `c = [0.6, 4]`, shifted to be zero at `l̃ = 0.2`; still 1 at `l̃ = 1.6`.
    pub fn opensim(a: &Arena) -> Self {
        Self {
            c: floats(a, Self::SYMPY_DEFAULTS),
            zero_force_length: a.float(Self::OPENSIM_ZERO_FORCE_LENGTH),
        }
    }

    /// `(o, exp(c1) − o)`.
    fn offset_and_scale(&self, a: &Arena) -> (Expr, Expr) {
        let [c0, c1] = self.c.map(|c| a.ex(c));
        let l0 = a.ex(self.zero_force_length);
        let o = (c1 * (l0 - 1i64) / c0).exp();
        (o.id(), (c1.exp() - o).id())
    }

    /// `fl_pas(l̃)`.
    pub fn value(&self, a: &Arena, l_m: Expr) -> Expr {
        let [c0, c1] = self.c.map(|c| a.ex(c));
        let (o, s) = self.offset_and_scale(a);
        let l = a.ex(l_m);
        (((c1 * (l - 1i64) / c0).exp() - o) / s).id()
    }

    /// `d fl_pas / d l̃ = c1·exp(c1(l̃ − 1)/c0)/(c0·(exp(c1) − o))`.
    pub fn derivative(&self, a: &Arena, l_m: Expr) -> Expr {
        let [c0, c1] = self.c.map(|c| a.ex(c));
        let (_, s) = self.offset_and_scale(a);
        let l = a.ex(l_m);
        (c1 * (c1 * (l - 1i64) / c0).exp() / (c0 * s)).id()
    }

    /// `fl_pas⁻¹(f) = c0·ln(f·(exp(c1) − o) + o)/c1 + 1`.
    pub fn inverse(&self, a: &Arena, f: Expr) -> Expr {
        let [c0, c1] = self.c.map(|c| a.ex(c));
        let (o, s) = self.offset_and_scale(a);
        let f = a.ex(f);
        (c0 * (f * s + o).log() / c1 + 1i64).id()
    }

    /// `d fl_pas⁻¹ / d f = c0·(exp(c1) − o)/(c1·(f·(exp(c1) − o) + o))`.
    pub fn inverse_derivative(&self, a: &Arena, f: Expr) -> Expr {
        let [c0, c1] = self.c.map(|c| a.ex(c));
        let (o, s) = self.offset_and_scale(a);
        let f = a.ex(f);
        (c0 * s / (c1 * (f * s + o))).id()
    }
}

// ---------------------------------------------------------------------------------------------
// Active fibre force–length
// ---------------------------------------------------------------------------------------------

/// Active fibre force–length curve, a sum of three Gaussian-like bumps with length-dependent width:
/// `fl_act(l̃) = Σ_k c_{4k}·exp(−½·((l̃ − c_{4k+1})/(c_{4k+2} + c_{4k+3}·l̃))²)`. It has no inverse.
///
/// A bump whose width `s = c_{4k+2} + c_{4k+3}·l̃` can vanish (SymPy's second bump at
/// `l̃ = 0.1495`) is wrapped in a select that gives its limit 0 when `s² = 0`, so the value *and every
/// derivative taken of it* are finite there (unguarded, IEEE arithmetic gives `0·∞ = NaN` for the
/// derivative). Bumps of constant width are not wrapped.
///
/// With SymPy's constants `fl_act(1) = 0.99414` (peak 0.99648 at 1.0196); with OpenSim's
/// `fl_act(1) = 1` to rounding.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct FiberForceLengthActive {
    /// The constants `[c0, …, c11]`: amplitude, centre, width offset and width slope of each bump.
    pub c: [Expr; 12],
}

impl FiberForceLengthActive {
    /// SymPy 1.14's `with_defaults` constants.
    pub const SYMPY_DEFAULTS: [f64; 12] = [
        0.814, 1.06, 0.162, 0.0633, 0.433, 0.717, -0.0299, 0.2, 0.1, 1.0, 0.354, 0.0,
    ];

    /// OpenSim's full-precision constants (`DeGrooteFregly2016Muscle.h`), with `b11` chosen so that
    /// the curve is 1 at `l̃ = 1`.
    pub const OPENSIM: [f64; 12] = [
        0.8150671134243542,
        1.055033428970575,
        0.162384573599574,
        0.063303448465465,
        0.433004984392647,
        0.71677541339776,
        -0.029947116970696,
        0.200356847296188,
        0.1,
        1.0,
        0.353553390593274,
        0.0,
    ];

    /// A curve with the given constants.
    pub fn new(c: [Expr; 12]) -> Self {
        Self { c }
    }

    /// A curve with numeric constants.
    pub fn from_values(a: &Arena, c: [f64; 12]) -> Self {
        Self::new(floats(a, c))
    }

    /// SymPy's `FiberForceLengthActiveDeGroote2016.with_defaults` constants.
    pub fn with_defaults(a: &Arena) -> Self {
        Self::from_values(a, Self::SYMPY_DEFAULTS)
    }

    /// Every constant a symbol `c_{i}_fl_M_act_{name}`.
    pub fn symbolic(a: &Arena, name: &str) -> Self {
        Self::new(symbols(a, "fl_M_act", name))
    }

    /// OpenSim's re-fitted constants ([`Self::OPENSIM`]).
    pub fn opensim(a: &Arena) -> Self {
        Self::from_values(a, Self::OPENSIM)
    }

    /// `term` where the width `s` is non-zero, its limit 0 where `s = 0`.
    fn guarded(a: &Arena, s: Expr, term: Expr) -> Expr {
        let zero = a.int(0);
        a.select(Cmp::Gt, a.powi(s, 2), zero, term, zero)
    }

    /// `fl_act(l̃)`.
    pub fn value(&self, a: &Arena, l_m: Expr) -> Expr {
        let l = a.ex(l_m);
        let minus_half = a.number(Number::Rational(-1, 2));
        let terms = self.c.chunks_exact(4).map(|k| {
            let [amp, centre, offset, slope] = [k[0], k[1], k[2], k[3]].map(|c| a.ex(c));
            let s = offset + slope * l;
            let g = amp * (((l - centre) / s).powi(2) * minus_half).exp();
            Self::guarded(a, s.id(), g.id())
        });
        let terms: Vec<Expr> = terms.collect();
        a.sum(terms)
    }

    /// `d fl_act / d l̃ = Σ_k c_{4k}·[c_{4k+3}(l̃ − c_{4k+1})²/s³ + (c_{4k+1} − l̃)/s²]·exp(−(l̃ −
    /// c_{4k+1})²/(2s²))`, guarded like the value.
    pub fn derivative(&self, a: &Arena, l_m: Expr) -> Expr {
        let l = a.ex(l_m);
        let minus_half = a.number(Number::Rational(-1, 2));
        let terms: Vec<Expr> = self
            .c
            .chunks_exact(4)
            .map(|k| {
                let [amp, centre, offset, slope] = [k[0], k[1], k[2], k[3]].map(|c| a.ex(c));
                let s = offset + slope * l;
                let d = l - centre;
                let bracket = slope * d.powi(2) / s.powi(3) - d / s.powi(2);
                let g = amp * bracket * ((d / s).powi(2) * minus_half).exp();
                Self::guarded(a, s.id(), g.id())
            })
            .collect();
        a.sum(terms)
    }
}

// ---------------------------------------------------------------------------------------------
// Force–velocity
// ---------------------------------------------------------------------------------------------

/// Fibre force–velocity curve `fv(ṽ) = c0·asinh(c1·ṽ + c2) + c3` (SymPy writes the same function as
/// `c0·ln(c1ṽ + c2 + √((c1ṽ + c2)² + 1)) + c3`, which cancels catastrophically for large `ṽ`), and
/// its inverse `fv⁻¹(f) = (sinh((f − c3)/c0) − c2)/c1`.
///
/// `ṽ > 0` is lengthening, `ṽ = −1` maximal shortening. With SymPy's constants `fv(0) = 1.00232`
/// and `fv(−1) = 0.01208`; with OpenSim's, 1 and 0 to rounding.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct FiberForceVelocity {
    /// The constants `[c0, c1, c2, c3]`.
    pub c: [Expr; 4],
}

impl FiberForceVelocity {
    /// SymPy 1.14's `with_defaults` constants.
    #[allow(clippy::approx_constant)] // −0.318 is DeGroote's fitted c0, not −1/π
    pub const SYMPY_DEFAULTS: [f64; 4] = [-0.318, -8.149, -0.374, 0.886];

    /// OpenSim's re-fitted constants (`d1`, `d4` changed so that `fv(0) = 1` and `fv(−1) = 0`).
    pub const OPENSIM: [f64; 4] = [-0.3211346127989808, -8.149, -0.374, 0.8825327733249912];

    /// A curve with the given constants.
    pub fn new(c: [Expr; 4]) -> Self {
        Self { c }
    }

    /// A curve with numeric constants.
    pub fn from_values(a: &Arena, c: [f64; 4]) -> Self {
        Self::new(floats(a, c))
    }

    /// SymPy's `FiberForceVelocityDeGroote2016.with_defaults` constants.
    pub fn with_defaults(a: &Arena) -> Self {
        Self::from_values(a, Self::SYMPY_DEFAULTS)
    }

    /// Every constant a symbol `c_{i}_fv_M_{name}`.
    pub fn symbolic(a: &Arena, name: &str) -> Self {
        Self::new(symbols(a, "fv_M", name))
    }

    /// OpenSim's re-fitted constants ([`Self::OPENSIM`]).
    pub fn opensim(a: &Arena) -> Self {
        Self::from_values(a, Self::OPENSIM)
    }

    /// `fv(ṽ)`.
    pub fn value(&self, a: &Arena, v_m: Expr) -> Expr {
        let [c0, c1, c2, c3] = self.c.map(|c| a.ex(c));
        let v = a.ex(v_m);
        (c0 * (c1 * v + c2).asinh() + c3).id()
    }

    /// `d fv / d ṽ = c0·c1/√((c1ṽ + c2)² + 1)`.
    pub fn derivative(&self, a: &Arena, v_m: Expr) -> Expr {
        let [c0, c1, c2, _] = self.c.map(|c| a.ex(c));
        let v = a.ex(v_m);
        (c0 * c1 / ((c1 * v + c2).powi(2) + 1i64).sqrt()).id()
    }

    /// `fv⁻¹(f) = (sinh((f − c3)/c0) − c2)/c1`.
    pub fn inverse(&self, a: &Arena, f: Expr) -> Expr {
        let [c0, c1, c2, c3] = self.c.map(|c| a.ex(c));
        let f = a.ex(f);
        ((((f - c3) / c0).sinh() - c2) / c1).id()
    }

    /// `d fv⁻¹ / d f = cosh((f − c3)/c0)/(c0·c1)`.
    pub fn inverse_derivative(&self, a: &Arena, f: Expr) -> Expr {
        let [c0, c1, _, c3] = self.c.map(|c| a.ex(c));
        let f = a.ex(f);
        (((f - c3) / c0).cosh() / (c0 * c1)).id()
    }
}

// ---------------------------------------------------------------------------------------------
// The collection
// ---------------------------------------------------------------------------------------------

/// The four DeGroote 2016 curves a musculotendon uses (the inverses share their curve's constants).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct DeGroote2016Curves {
    /// Tendon force–length (and its inverse).
    pub tendon_force_length: TendonForceLength,
    /// Passive fibre force–length (and its inverse).
    pub fiber_force_length_passive: FiberForceLengthPassive,
    /// Active fibre force–length.
    pub fiber_force_length_active: FiberForceLengthActive,
    /// Fibre force–velocity (and its inverse).
    pub fiber_force_velocity: FiberForceVelocity,
}

impl DeGroote2016Curves {
    /// SymPy 1.14's `with_defaults` constants for every curve.
    pub fn with_defaults(a: &Arena) -> Self {
        Self {
            tendon_force_length: TendonForceLength::with_defaults(a),
            fiber_force_length_passive: FiberForceLengthPassive::with_defaults(a),
            fiber_force_length_active: FiberForceLengthActive::with_defaults(a),
            fiber_force_velocity: FiberForceVelocity::with_defaults(a),
        }
    }

    /// Every constant a symbol, named as SymPy names them for the musculotendon `name`.
    pub fn symbolic(a: &Arena, name: &str) -> Self {
        Self {
            tendon_force_length: TendonForceLength::symbolic(a, name),
            fiber_force_length_passive: FiberForceLengthPassive::symbolic(a, name),
            fiber_force_length_active: FiberForceLengthActive::symbolic(a, name),
            fiber_force_velocity: FiberForceVelocity::symbolic(a, name),
        }
    }

    /// OpenSim's `DeGrooteFregly2016Muscle` re-fit of every curve.
    pub fn opensim(a: &Arena) -> Self {
        Self {
            tendon_force_length: TendonForceLength::opensim(a),
            fiber_force_length_passive: FiberForceLengthPassive::opensim(a),
            fiber_force_length_active: FiberForceLengthActive::opensim(a),
            fiber_force_velocity: FiberForceVelocity::opensim(a),
        }
    }

    /// Every constant expression, in SymPy's order: tendon, passive, active, force–velocity.
    pub fn constants(&self) -> Vec<Expr> {
        let mut v = Vec::with_capacity(4 + 3 + 12 + 4);
        v.extend(self.tendon_force_length.c);
        v.extend(self.fiber_force_length_passive.c);
        v.push(self.fiber_force_length_passive.zero_force_length);
        v.extend(self.fiber_force_length_active.c);
        v.extend(self.fiber_force_velocity.c);
        v
    }
}
