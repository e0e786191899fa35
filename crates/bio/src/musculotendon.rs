//! The DeGroote et al. (2016) Hill-type musculotendon in five formulations.
//!
//! A [`MusculotendonDeGroote2016`] is plain data: a name, a [`Formulation`], the six
//! [`MusculotendonConstants`], the [`DeGroote2016Curves`] and an [`Activation`] model. Given the
//! musculotendon path length `l_MT` and its extension velocity `v_MT` (expressions in the
//! generalised coordinates and speeds, usually from a pathway), [`MusculotendonDeGroote2016::equations`]
//! builds the [`MusculotendonEquations`]: states, inputs, constants, the rows `M·ẋ = F`, the force
//! and named outputs.
//!
//! Notation: `l̃_T = l_T/l_T_slack`, `l̃_M = l_M/l_M_opt`, `ṽ_M = v_M/v_M_max` (`v_M_max` is an
//! absolute velocity, as in SymPy), forces over `F_M_max`; the fibre width
//! `w = l_M_opt·sin(α_opt)` is constant, the pennation angle `α` follows from `l_M·sin α = w`.
//!
//! Differences from SymPy 1.14, all deliberate:
//!
//! * **Rigid tendon**: the tendon force is `F_T = F_M·cos α` with the *current* pennation angle,
//!   the same angle the fibre velocity uses (SymPy projects with `cos α_opt`, so its power
//!   `F_T·v_MT` differs from the fibre's `F_M·v_M`; the two agree when `α_opt = 0`).
//! * **Tendon force explicit**: `dF̃_T/dt = c3·(F̃_T + c2)·ṽ_T`, correct for symbolic curve constants
//!   too (SymPy's substitution fails there and returns the tautology `dF̃_T/dt = dF̃_T/dt`).
//! * **Implicit formulations** (SymPy raises `NotImplementedError`): index-1 DAEs in the OpenSim
//!   `DeGrooteFregly2016Muscle` form, with an algebraic variable and a zero mass-matrix row.
//! * `p` lists only the constants the equations use: the explicit elastic formulations ignore the
//!   fibre damping `β` (as SymPy and OpenSim do: with damping the force–velocity relation has no
//!   closed-form inverse), so `β` is not listed for them. The implicit formulations do include `β·ṽ_M`,
//!   as the rigid tendon does; with `β = 0` they are the explicit ones' exact DAE counterparts.
//!
//! The force follows SymPy's expansile sign convention: `force = −F_T`, so a pathway given this
//! force pulls its attachments together when the tendon is in tension.

use std::f64::consts::FRAC_PI_2;

use sinew_sym::{Arena, Expr};

use crate::activation::{Activation, check_positive, require_positive};
use crate::curves::DeGroote2016Curves;
use crate::error::{BioError, Result};
use crate::symbols::{numeric, used_constant_symbols};

/// How the tendon and fibre dynamics are written. The discriminants are SymPy's
/// `MusculotendonFormulation` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Formulation {
    /// Inextensible tendon: no musculotendon state, the fibre follows the path.
    #[default]
    RigidTendon = 0,
    /// Elastic tendon, state `l̃_M` (`l_M_tilde_{name}`), explicit ODE (singular at `a = 0`).
    FiberLengthExplicit = 1,
    /// Elastic tendon, state `F̃_T` (`F_T_tilde_{name}`), explicit ODE (singular at `a = 0`).
    TendonForceExplicit = 2,
    /// Elastic tendon, state `l̃_M`, algebraic variable `ṽ_M` (`v_M_tilde_{name}`): an index-1 DAE
    /// with the equilibrium residual `fl_T(l̃_T) − F̃_M·cos α = 0`. The residual's slope in `ṽ_M`
    /// is `−(a·fl_act·fv′ + β)·cos α`, so the DAE stays index 1 at zero activation as long as the
    /// fibre damping `β` is positive (SymPy's default 0.1): no singularity at `a = 0`.
    FiberLengthImplicit = 3,
    /// Elastic tendon, state `F̃_T`, algebraic variable `dF̃_T/dt` (`dF_T_tilde_{name}`): an index-1
    /// DAE with the residual `F̃_T − F̃_M·cos α = 0` (index 1 under the same condition, `β > 0` or
    /// `a·fl_act > 0`).
    TendonForceImplicit = 4,
}

impl Formulation {
    /// All five formulations, in SymPy's order.
    pub const ALL: [Formulation; 5] = [
        Formulation::RigidTendon,
        Formulation::FiberLengthExplicit,
        Formulation::TendonForceExplicit,
        Formulation::FiberLengthImplicit,
        Formulation::TendonForceImplicit,
    ];

    /// True for the two DAE formulations.
    pub fn is_implicit(self) -> bool {
        matches!(
            self,
            Formulation::FiberLengthImplicit | Formulation::TendonForceImplicit
        )
    }

    /// True for the formulations whose state is the normalised fibre length.
    pub fn has_fiber_length_state(self) -> bool {
        matches!(
            self,
            Formulation::FiberLengthExplicit | Formulation::FiberLengthImplicit
        )
    }

    /// True for the formulations whose state is the normalised tendon force.
    pub fn has_tendon_force_state(self) -> bool {
        matches!(
            self,
            Formulation::TendonForceExplicit | Formulation::TendonForceImplicit
        )
    }
}

/// The six musculotendon constants. Each is an expression: a number, a symbol or anything else.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct MusculotendonConstants {
    /// Tendon slack length `l_T_slack` (SymPy symbol `l_T_slack_{name}`).
    pub tendon_slack_length: Expr,
    /// Peak isometric force `F_M_max` (`F_M_max_{name}`).
    pub peak_isometric_force: Expr,
    /// Optimal fibre length `l_M_opt` (`l_M_opt_{name}`).
    pub optimal_fiber_length: Expr,
    /// Maximal fibre velocity `v_M_max`, an absolute velocity (`v_M_max_{name}`).
    pub maximal_fiber_velocity: Expr,
    /// Pennation angle at the optimal fibre length `α_opt` (`alpha_opt_{name}`).
    pub optimal_pennation_angle: Expr,
    /// Fibre damping coefficient `β` (`beta_{name}`).
    pub fiber_damping_coefficient: Expr,
}

impl MusculotendonConstants {
    /// SymPy's `with_defaults` default for `v_M_max`.
    pub const DEFAULT_MAXIMAL_FIBER_VELOCITY: f64 = 10.0;
    /// SymPy's `with_defaults` default for `α_opt`.
    pub const DEFAULT_OPTIMAL_PENNATION_ANGLE: f64 = 0.0;
    /// SymPy's `with_defaults` default for `β`.
    pub const DEFAULT_FIBER_DAMPING_COEFFICIENT: f64 = 0.1;

    /// Every constant a symbol named as SymPy names them.
    pub fn symbolic(a: &Arena, name: &str) -> Self {
        Self {
            tendon_slack_length: a.symbol(&format!("l_T_slack_{name}")),
            peak_isometric_force: a.symbol(&format!("F_M_max_{name}")),
            optimal_fiber_length: a.symbol(&format!("l_M_opt_{name}")),
            maximal_fiber_velocity: a.symbol(&format!("v_M_max_{name}")),
            optimal_pennation_angle: a.symbol(&format!("alpha_opt_{name}")),
            fiber_damping_coefficient: a.symbol(&format!("beta_{name}")),
        }
    }

    /// SymPy's `with_defaults`: `v_M_max = 10`, `α_opt = 0`, `β = 0.1`; `l_T_slack`, `F_M_max` and
    /// `l_M_opt` symbolic.
    pub fn with_defaults(a: &Arena, name: &str) -> Self {
        Self {
            maximal_fiber_velocity: a.float(Self::DEFAULT_MAXIMAL_FIBER_VELOCITY),
            optimal_pennation_angle: a.float(Self::DEFAULT_OPTIMAL_PENNATION_ANGLE),
            fiber_damping_coefficient: a.float(Self::DEFAULT_FIBER_DAMPING_COEFFICIENT),
            ..Self::symbolic(a, name)
        }
    }

    /// The constants in SymPy's order `[l_T_slack, F_M_max, l_M_opt, v_M_max, α_opt, β]`.
    pub fn to_array(&self) -> [Expr; 6] {
        [
            self.tendon_slack_length,
            self.peak_isometric_force,
            self.optimal_fiber_length,
            self.maximal_fiber_velocity,
            self.optimal_pennation_angle,
            self.fiber_damping_coefficient,
        ]
    }
}

/// Descriptions of [`MusculotendonConstants::to_array`]'s entries, for error messages.
const CONSTANT_NAMES: [&str; 6] = [
    "tendon slack length",
    "peak isometric force",
    "optimal fibre length",
    "maximal fibre velocity",
    "optimal pennation angle",
    "fibre damping coefficient",
];

/// The definition of a DeGroote 2016 musculotendon: plain data, every field public.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct MusculotendonDeGroote2016 {
    /// The name, used in every generated symbol (`l_M_tilde_{name}`, `F_M_max_{name}`, …).
    pub name: String,
    /// The formulation.
    pub formulation: Formulation,
    /// The six constants.
    pub constants: MusculotendonConstants,
    /// The characteristic curves.
    pub curves: DeGroote2016Curves,
    /// The activation dynamics.
    pub activation: Activation,
}

impl MusculotendonDeGroote2016 {
    /// SymPy's `MusculotendonDeGroote2016.with_defaults`: curve constants from SymPy,
    /// `v_M_max = 10`, `α_opt = 0`, `β = 0.1`, `l_T_slack`, `F_M_max`, `l_M_opt` symbolic, rigid
    /// tendon (change `formulation` or use [`Self::with_formulation`]).
    pub fn with_defaults(a: &Arena, name: &str, activation: impl Into<Activation>) -> Result<Self> {
        Self::new(
            name,
            Formulation::RigidTendon,
            MusculotendonConstants::with_defaults(a, name),
            DeGroote2016Curves::with_defaults(a),
            activation,
        )
    }

    /// Everything symbolic (SymPy's constructor with every constant `None` and
    /// `with_defaults=False`), rigid tendon.
    pub fn symbolic(a: &Arena, name: &str, activation: impl Into<Activation>) -> Result<Self> {
        Self::new(
            name,
            Formulation::RigidTendon,
            MusculotendonConstants::symbolic(a, name),
            DeGroote2016Curves::symbolic(a, name),
            activation,
        )
    }

    /// A musculotendon from its parts. Fails on an empty name.
    pub fn new(
        name: &str,
        formulation: Formulation,
        constants: MusculotendonConstants,
        curves: DeGroote2016Curves,
        activation: impl Into<Activation>,
    ) -> Result<Self> {
        if name.is_empty() {
            return Err(BioError::EmptyName);
        }
        Ok(Self {
            name: name.to_owned(),
            formulation,
            constants,
            curves,
            activation: activation.into(),
        })
    }

    /// The same musculotendon in another formulation.
    pub fn with_formulation(mut self, formulation: Formulation) -> Self {
        self.formulation = formulation;
        self
    }

    /// SymPy's keyword `musculotendon_dynamics=`: the formulation.
    pub fn musculotendon_dynamics(self, formulation: Formulation) -> Self {
        self.with_formulation(formulation)
    }

    /// SymPy's keyword `tendon_slack_length=`: `l_T_slack` (a number bakes in, a symbol becomes a
    /// parameter).
    pub fn tendon_slack_length(mut self, value: impl Into<Expr>) -> Self {
        self.constants.tendon_slack_length = value.into();
        self
    }

    /// SymPy's keyword `peak_isometric_force=`: `F_M_max`.
    pub fn peak_isometric_force(mut self, value: impl Into<Expr>) -> Self {
        self.constants.peak_isometric_force = value.into();
        self
    }

    /// SymPy's keyword `optimal_fiber_length=`: `l_M_opt`.
    pub fn optimal_fiber_length(mut self, value: impl Into<Expr>) -> Self {
        self.constants.optimal_fiber_length = value.into();
        self
    }

    /// SymPy's keyword `maximal_fiber_velocity=`: `v_M_max`, an absolute velocity.
    pub fn maximal_fiber_velocity(mut self, value: impl Into<Expr>) -> Self {
        self.constants.maximal_fiber_velocity = value.into();
        self
    }

    /// SymPy's keyword `optimal_pennation_angle=`: `α_opt`.
    pub fn optimal_pennation_angle(mut self, value: impl Into<Expr>) -> Self {
        self.constants.optimal_pennation_angle = value.into();
        self
    }

    /// SymPy's keyword `fiber_damping_coefficient=`: `β`.
    pub fn fiber_damping_coefficient(mut self, value: impl Into<Expr>) -> Self {
        self.constants.fiber_damping_coefficient = value.into();
        self
    }

    /// Checks the constants that are numbers (symbolic ones are checked by
    /// [`MusculotendonEquations::validate`] once they have values).
    fn check_numeric_constants(&self, a: &Arena) -> Result<()> {
        let k = self.constants.to_array();
        for (i, &c) in k.iter().enumerate().take(4) {
            check_positive(a, c, || format!("{} of {}", CONSTANT_NAMES[i], self.name))?;
        }
        if let Some(alpha) = numeric(a, k[4]) {
            check_pennation(&self.name, alpha)?;
        }
        if let Some(beta) = numeric(a, k[5]) {
            check_non_negative(beta, || format!("{} of {}", CONSTANT_NAMES[5], self.name))?;
        }
        Ok(())
    }

    /// Builds the equations for the musculotendon path length `length` (`l_MT`) and its extension
    /// velocity `extension_velocity` (`v_MT = dl_MT/dt`, in terms of the speeds).
    ///
    /// Fails on numeric constants out of range (non-positive lengths, force or velocity, pennation
    /// outside `[0, π/2)`, negative damping) and, when the length is a number, on a tendon slack
    /// length not shorter than it.
    pub fn equations(
        &self,
        a: &Arena,
        length: Expr,
        extension_velocity: Expr,
    ) -> Result<MusculotendonEquations> {
        self.check_numeric_constants(a)?;
        if let (Some(l_mt), Some(l_ts)) = (
            numeric(a, length),
            numeric(a, self.constants.tendon_slack_length),
        ) && l_ts >= l_mt
        {
            return Err(BioError::TendonTooLong {
                name: self.name.clone(),
                tendon_length: l_ts,
                path_length: l_mt,
            });
        }
        Ok(Builder {
            a,
            mt: self,
            l_mt: length,
            v_mt: extension_velocity,
        }
        .build())
    }
}

fn check_pennation(name: &str, alpha: f64) -> Result<()> {
    if (0.0..FRAC_PI_2).contains(&alpha) {
        Ok(())
    } else {
        Err(BioError::PennationOutOfRange {
            name: name.to_owned(),
            value: alpha,
        })
    }
}

fn check_non_negative(v: f64, what: impl FnOnce() -> String) -> Result<()> {
    if v >= 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(BioError::Negative {
            name: what(),
            value: v,
        })
    }
}

/// Named outputs of a musculotendon, as expressions of its states, inputs, the path and constants.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct MusculotendonOutputs {
    /// Tendon length `l_T`.
    pub tendon_length: Expr,
    /// Normalised tendon length `l̃_T`.
    pub normalized_tendon_length: Expr,
    /// Fibre length `l_M`.
    pub fiber_length: Expr,
    /// Normalised fibre length `l̃_M`.
    pub normalized_fiber_length: Expr,
    /// Fibre velocity `v_M` (positive when lengthening).
    pub fiber_velocity: Expr,
    /// Normalised fibre velocity `ṽ_M`.
    pub normalized_fiber_velocity: Expr,
    /// Cosine of the current pennation angle, `cos α`.
    pub cos_pennation: Expr,
    /// Tendon force `F_T` (positive in tension): the force the musculotendon exerts along its path.
    pub tendon_force: Expr,
    /// Normalised tendon force `F̃_T`.
    pub normalized_tendon_force: Expr,
    /// Muscle (fibre) force `F_M`, along the fibre: active, passive and (where modelled) damping.
    /// At a consistent state `F_T = F_M·cos α`.
    pub fiber_force: Expr,
    /// Normalised fibre force `F̃_M`.
    pub normalized_fiber_force: Expr,
}

/// The equations of a musculotendon on a given path: `M·ẋ = F` plus the force and outputs.
#[derive(Debug, Clone, PartialEq)]
pub struct MusculotendonEquations {
    name: String,
    formulation: Formulation,
    constants: MusculotendonConstants,
    curves: DeGroote2016Curves,
    activation: Activation,
    length: Expr,
    extension_velocity: Expr,
    state: Vec<Expr>,
    algebraic: Vec<Expr>,
    inputs: Vec<Expr>,
    parameters: Vec<Expr>,
    mass_matrix: Vec<Vec<Expr>>,
    forcing: Vec<Expr>,
    force: Expr,
    outputs: MusculotendonOutputs,
}

impl MusculotendonEquations {
    /// The name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The formulation.
    pub fn formulation(&self) -> Formulation {
        self.formulation
    }

    /// The constants.
    pub fn constants(&self) -> &MusculotendonConstants {
        &self.constants
    }

    /// The curves.
    pub fn curves(&self) -> &DeGroote2016Curves {
        &self.curves
    }

    /// The activation model.
    pub fn activation_dynamics(&self) -> &Activation {
        &self.activation
    }

    /// The activation (`a_{name}(t)`, or the excitation for zeroth order).
    pub fn activation(&self) -> Expr {
        self.activation.activation()
    }

    /// The excitation `e_{name}(t)`.
    pub fn excitation(&self) -> Expr {
        self.activation.excitation()
    }

    /// The path length `l_MT` the equations were built on.
    pub fn length(&self) -> Expr {
        self.length
    }

    /// The path extension velocity `v_MT`.
    pub fn extension_velocity(&self) -> Expr {
        self.extension_velocity
    }

    /// The state vector `x` (SymPy's `x`/`state_vars`): the musculotendon state (if any), then
    /// the algebraic variable (implicit formulations only), then the activation state (if any).
    pub fn state(&self) -> &[Expr] {
        &self.state
    }

    /// SymPy's alias `x` of [`Self::state`].
    pub fn x(&self) -> &[Expr] {
        self.state()
    }

    /// SymPy's alias `r` of [`Self::inputs`].
    pub fn r(&self) -> &[Expr] {
        self.inputs()
    }

    /// SymPy's alias `p` of [`Self::parameters`].
    pub fn p(&self) -> &[Expr] {
        self.parameters()
    }

    /// The algebraic variables among [`Self::state`] (`ṽ_M` or `dF̃_T/dt`; empty when explicit).
    /// Their mass-matrix rows and columns are zero.
    pub fn algebraic(&self) -> &[Expr] {
        &self.algebraic
    }

    /// The inputs `r` (`[e]`).
    pub fn inputs(&self) -> &[Expr] {
        &self.inputs
    }

    /// The constant symbols `p` the equations use, in SymPy's order: musculotendon constants,
    /// activation constants, curve constants (the symbols of the path are not included).
    pub fn parameters(&self) -> &[Expr] {
        &self.parameters
    }

    /// `M` in `M·ẋ = F`, row-major, square of side `state().len()`. Block diagonal: the
    /// musculotendon block (`[[1]]`, or `[[1, 0], [0, 0]]` for an implicit formulation), then the
    /// activation block.
    pub fn mass_matrix(&self) -> &[Vec<Expr>] {
        &self.mass_matrix
    }

    /// `F` in `M·ẋ = F`: the state equations, the algebraic residual (implicit), the activation rate.
    pub fn forcing(&self) -> &[Expr] {
        &self.forcing
    }

    /// `ẋ` for the explicit formulations (`M` is the identity there, so this is `F`). Fails for the
    /// implicit ones, whose algebraic row has no derivative.
    ///
    /// Like SymPy's, the elastic formulations' rows contain the path's extension velocity, hence
    /// the coordinates' derivatives `q̇`; substitute Kane's `kindiffdict()` (`q̇ → u`) to get a
    /// first-order system in `(q, u, x)`.
    pub fn rhs(&self) -> Result<Vec<Expr>> {
        if self.formulation.is_implicit() {
            return Err(BioError::NotExplicit {
                formulation: self.formulation,
            });
        }
        Ok(self.forcing.clone())
    }

    /// The force in SymPy's expansile convention, `−F_T` (negative when the tendon pulls): what a
    /// pathway's `to_loads` takes.
    pub fn force(&self) -> Expr {
        self.force
    }

    /// The named outputs.
    pub fn outputs(&self) -> &MusculotendonOutputs {
        &self.outputs
    }

    /// The outputs as `(name, expression)` pairs: `l_M_{name}` (fibre length), `v_M_{name}` (fibre
    /// velocity), `F_T_{name}` (tendon force), `F_M_{name}` (muscle force), then `l_T_{name}`,
    /// `cos_alpha_{name}`, `l_M_tilde_{name}`, `v_M_tilde_{name}`, `F_T_tilde_{name}`,
    /// `F_M_tilde_{name}`. (The normalised names are also those of the state symbols; as outputs
    /// they are expressions, which for a state is the state itself.)
    pub fn named_outputs(&self) -> Vec<(String, Expr)> {
        let o = &self.outputs;
        let n = &self.name;
        vec![
            (format!("l_M_{n}"), o.fiber_length),
            (format!("v_M_{n}"), o.fiber_velocity),
            (format!("F_T_{n}"), o.tendon_force),
            (format!("F_M_{n}"), o.fiber_force),
            (format!("l_T_{n}"), o.tendon_length),
            (format!("cos_alpha_{n}"), o.cos_pennation),
            (format!("l_M_tilde_{n}"), o.normalized_fiber_length),
            (format!("v_M_tilde_{n}"), o.normalized_fiber_velocity),
            (format!("F_T_tilde_{n}"), o.normalized_tendon_force),
            (format!("F_M_tilde_{n}"), o.normalized_fiber_force),
        ]
    }

    /// Checks a numeric state, with `value` giving every atom's value (as for
    /// [`Arena::eval_many`]): constants in range (lengths, force and velocity positive, pennation in
    /// `[0, π/2)`, damping non-negative), activation in `[0, 1]`, the tendon slack length shorter
    /// than the path, and for the elastic formulations a state that fits the path (fibre longer than
    /// its width and shorter than the path; tendon force in the inverse curve's domain, tendon
    /// shorter than the path).
    pub fn validate(&self, a: &Arena, value: impl Fn(Expr) -> Option<f64>) -> Result<()> {
        let k = self.constants.to_array();
        let mut exprs = k.to_vec();
        exprs.push(self.length);
        let width = self.width(a);
        exprs.push(width);
        let state = self.state.first().copied();
        let domain_min = self.curves.tendon_force_length.force_lower_bound(a);
        exprs.push(domain_min);
        let v = a.eval_many(&exprs, &value)?;
        for (i, &c) in v.iter().enumerate().take(4) {
            require_positive(c, || format!("{} of {}", CONSTANT_NAMES[i], self.name))?;
        }
        check_pennation(&self.name, v[4])?;
        check_non_negative(v[5], || format!("{} of {}", CONSTANT_NAMES[5], self.name))?;
        self.activation.validate(a, &value)?;
        let (l_ts, l_mopt, l_mt, w, f_min) = (v[0], v[2], v[6], v[7], v[8]);
        let too_long = |tendon_length: f64| BioError::TendonTooLong {
            name: self.name.clone(),
            tendon_length,
            path_length: l_mt,
        };
        if l_ts >= l_mt {
            return Err(too_long(l_ts));
        }
        let Some(x0) = state else { return Ok(()) };
        if self.formulation == Formulation::RigidTendon {
            return Ok(());
        }
        let x0 = a.eval_many(&[x0], &value)?[0];
        if self.formulation.has_fiber_length_state() {
            let l_m = x0 * l_mopt;
            if l_m.is_nan() || l_m <= w {
                return Err(BioError::FiberShorterThanWidth {
                    name: self.name.clone(),
                    fiber_length: l_m,
                    width: w,
                });
            }
            let l_t = l_mt - (l_m * l_m - w * w).sqrt();
            require_positive(l_t, || {
                format!("tendon length of {} implied by its fibre length", self.name)
            })?;
        } else {
            if x0.is_nan() || x0 <= f_min {
                return Err(BioError::TendonForceOutOfDomain {
                    name: self.name.clone(),
                    value: x0,
                    min: f_min,
                });
            }
            let l_t = a.eval_many(&[self.outputs.tendon_length], &value)?[0];
            if l_t >= l_mt {
                return Err(too_long(l_t));
            }
        }
        Ok(())
    }

    /// The fibre width `w = l_M_opt·sin(α_opt)`.
    pub fn width(&self, a: &Arena) -> Expr {
        fiber_width(a, &self.constants)
    }
}

fn fiber_width(a: &Arena, k: &MusculotendonConstants) -> Expr {
    a.mul(k.optimal_fiber_length, a.sin(k.optimal_pennation_angle))
}

/// Shared construction state.
struct Builder<'a> {
    a: &'a Arena,
    mt: &'a MusculotendonDeGroote2016,
    l_mt: Expr,
    v_mt: Expr,
}

/// Geometry of an elastic musculotendon: everything that follows from the lengths.
struct Geometry {
    l_t: Expr,
    l_t_tilde: Expr,
    l_m: Expr,
    l_m_tilde: Expr,
    cos_alpha: Expr,
}

impl Builder<'_> {
    fn dynamic(&self, prefix: &str) -> Expr {
        self.a.dynamic(&format!("{prefix}_{}", self.mt.name))
    }

    /// Geometry when the fibre length is known (state `l̃_M`).
    fn geometry_at_fiber_length(&self, l_m_tilde: Expr) -> Geometry {
        let a = self.a;
        let k = &self.mt.constants;
        let w = a.ex(fiber_width(a, k));
        let l_m = a.ex(l_m_tilde) * k.optimal_fiber_length;
        let along = (l_m.powi(2) - w.powi(2)).sqrt();
        let l_t = a.ex(self.l_mt) - along;
        Geometry {
            l_t: l_t.id(),
            l_t_tilde: (l_t / k.tendon_slack_length).id(),
            l_m: l_m.id(),
            l_m_tilde,
            cos_alpha: (along / l_m).id(),
        }
    }

    /// Geometry when the tendon length is known (rigid tendon, or state `F̃_T`).
    fn geometry_at_tendon_length(&self, l_t_tilde: Expr) -> Geometry {
        let a = self.a;
        let k = &self.mt.constants;
        let w = a.ex(fiber_width(a, k));
        let l_t = a.ex(l_t_tilde) * k.tendon_slack_length;
        let along = a.ex(self.l_mt) - l_t;
        let l_m = (along.powi(2) + w.powi(2)).sqrt();
        Geometry {
            l_t: l_t.id(),
            l_t_tilde,
            l_m: l_m.id(),
            l_m_tilde: (l_m / k.optimal_fiber_length).id(),
            cos_alpha: (along / l_m).id(),
        }
    }

    /// `F̃_M = a·fl_act(l̃_M)·fv(ṽ_M) + fl_pas(l̃_M) + β·ṽ_M`.
    fn fiber_force_from_velocity(&self, g: &Geometry, v_m_tilde: Expr) -> Expr {
        let a = self.a;
        let c = &self.mt.curves;
        let act = a.ex(self.mt.activation.activation());
        let fl_act = c.fiber_force_length_active.value(a, g.l_m_tilde);
        let fl_pas = c.fiber_force_length_passive.value(a, g.l_m_tilde);
        let fv = c.fiber_force_velocity.value(a, v_m_tilde);
        let beta = self.mt.constants.fiber_damping_coefficient;
        (act * fl_act * fv + fl_pas + a.ex(beta) * v_m_tilde).id()
    }

    /// `ṽ_M = fv⁻¹((F̃_M − fl_pas)/(a·fl_act))`: the undamped explicit inversion.
    fn velocity_from_fiber_force(&self, g: &Geometry, f_m_tilde: Expr) -> Expr {
        let a = self.a;
        let c = &self.mt.curves;
        let act = a.ex(self.mt.activation.activation());
        let fl_act = c.fiber_force_length_active.value(a, g.l_m_tilde);
        let fl_pas = c.fiber_force_length_passive.value(a, g.l_m_tilde);
        let fv = (a.ex(f_m_tilde) - fl_pas) / (act * fl_act);
        c.fiber_force_velocity.inverse(a, fv.id())
    }

    fn build(self) -> MusculotendonEquations {
        let a = self.a;
        let mt = self.mt;
        let k = &mt.constants;
        let c = &mt.curves;
        let fmax = a.ex(k.peak_isometric_force);
        let vmax = a.ex(k.maximal_fiber_velocity);
        let l_mopt = a.ex(k.optimal_fiber_length);
        let l_ts = a.ex(k.tendon_slack_length);
        let v_mt = a.ex(self.v_mt);
        let one = a.int(1);
        let zero = a.int(0);

        // (geometry, ṽ_M, F̃_M, F̃_T, mt states, algebraic variables, mt forcing rows)
        let (g, v_m_tilde, f_m_tilde, f_t_tilde, mt_state, mt_alg, mt_rows) = match mt.formulation {
            Formulation::RigidTendon => {
                let g = self.geometry_at_tendon_length(one);
                let v_m = v_mt * g.cos_alpha;
                let v_m_tilde = (v_m / vmax).id();
                let f_m_tilde = self.fiber_force_from_velocity(&g, v_m_tilde);
                let f_t_tilde = a.mul(f_m_tilde, g.cos_alpha);
                (g, v_m_tilde, f_m_tilde, f_t_tilde, vec![], vec![], vec![])
            }
            Formulation::FiberLengthExplicit | Formulation::FiberLengthImplicit => {
                let l_m_tilde = self.dynamic("l_M_tilde");
                let g = self.geometry_at_fiber_length(l_m_tilde);
                let f_t_tilde = c.tendon_force_length.value(a, g.l_t_tilde);
                if mt.formulation == Formulation::FiberLengthExplicit {
                    let f_m_tilde = a.div(f_t_tilde, g.cos_alpha);
                    let v_m_tilde = self.velocity_from_fiber_force(&g, f_m_tilde);
                    let rate = (vmax / l_mopt * v_m_tilde).id();
                    (
                        g,
                        v_m_tilde,
                        f_m_tilde,
                        f_t_tilde,
                        vec![l_m_tilde],
                        vec![],
                        vec![rate],
                    )
                } else {
                    let v_m_tilde = self.dynamic("v_M_tilde");
                    let f_m_tilde = self.fiber_force_from_velocity(&g, v_m_tilde);
                    let rate = (vmax / l_mopt * v_m_tilde).id();
                    let residual = a.sub(f_t_tilde, a.mul(f_m_tilde, g.cos_alpha));
                    (
                        g,
                        v_m_tilde,
                        f_m_tilde,
                        f_t_tilde,
                        vec![l_m_tilde],
                        vec![v_m_tilde],
                        vec![rate, residual],
                    )
                }
            }
            Formulation::TendonForceExplicit | Formulation::TendonForceImplicit => {
                let f_t_tilde = self.dynamic("F_T_tilde");
                let tendon = &c.tendon_force_length;
                let g = self.geometry_at_tendon_length(tendon.inverse(a, f_t_tilde));
                let stiffness = a.ex(tendon.stiffness_at_force(a, f_t_tilde));
                if mt.formulation == Formulation::TendonForceExplicit {
                    let f_m_tilde = a.div(f_t_tilde, g.cos_alpha);
                    let v_m_tilde = self.velocity_from_fiber_force(&g, f_m_tilde);
                    let v_m = vmax * v_m_tilde;
                    let v_t = v_mt - v_m / g.cos_alpha;
                    let rate = (stiffness * (v_t / l_ts)).id();
                    (
                        g,
                        v_m_tilde,
                        f_m_tilde,
                        f_t_tilde,
                        vec![f_t_tilde],
                        vec![],
                        vec![rate],
                    )
                } else {
                    let df = self.dynamic("dF_T_tilde");
                    let v_t = a.ex(df) / stiffness * l_ts;
                    let v_m = (v_mt - v_t) * g.cos_alpha;
                    let v_m_tilde = (v_m / vmax).id();
                    let f_m_tilde = self.fiber_force_from_velocity(&g, v_m_tilde);
                    let residual = a.sub(f_t_tilde, a.mul(f_m_tilde, g.cos_alpha));
                    (
                        g,
                        v_m_tilde,
                        f_m_tilde,
                        f_t_tilde,
                        vec![f_t_tilde],
                        vec![df],
                        vec![df, residual],
                    )
                }
            }
        };

        let tendon_force = (fmax * f_t_tilde).id();
        let outputs = MusculotendonOutputs {
            tendon_length: g.l_t,
            normalized_tendon_length: g.l_t_tilde,
            fiber_length: g.l_m,
            normalized_fiber_length: g.l_m_tilde,
            fiber_velocity: (vmax * v_m_tilde).id(),
            normalized_fiber_velocity: v_m_tilde,
            cos_pennation: g.cos_alpha,
            tendon_force,
            normalized_tendon_force: f_t_tilde,
            fiber_force: (fmax * f_m_tilde).id(),
            normalized_fiber_force: f_m_tilde,
        };
        let force = a.neg(tendon_force);

        let mut state = mt_state.clone();
        state.extend(&mt_alg);
        state.extend(mt.activation.state());
        let mut forcing = mt_rows;
        forcing.extend(mt.activation.forcing());
        let n = state.len();
        let mut mass_matrix = vec![vec![zero; n]; n];
        for (i, row) in mass_matrix.iter_mut().enumerate().take(mt_state.len()) {
            row[i] = one;
        }
        let offset = mt_state.len() + mt_alg.len();
        for (i, row) in mt.activation.mass_matrix(a).into_iter().enumerate() {
            for (j, m) in row.into_iter().enumerate() {
                mass_matrix[offset + i][offset + j] = m;
            }
        }

        let mut candidates = k.to_array().to_vec();
        candidates.extend(mt.activation.constant_exprs());
        candidates.extend(c.constants());
        let mut used = forcing.clone();
        used.push(force);
        let parameters = used_constant_symbols(a, &candidates, &used);

        MusculotendonEquations {
            name: mt.name.clone(),
            formulation: mt.formulation,
            constants: mt.constants,
            curves: mt.curves,
            activation: mt.activation.clone(),
            length: self.l_mt,
            extension_velocity: self.v_mt,
            state,
            algebraic: mt_alg,
            inputs: mt.activation.inputs(),
            parameters,
            mass_matrix,
            forcing,
            force,
            outputs,
        }
    }
}
