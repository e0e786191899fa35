//! The SymPy biomechanics tutorial's arm-and-lever model, built natively (mechanics + biomechanics)
//! and assembled as an [`OdeModel`] in the same layout as the SymPy export `arm_lever.json`.
//!
//! States `q1..q4, u1..u4, a_biceps, a_triceps`; inputs `e_biceps, e_triceps`; the 19 parameters in
//! the tutorial's order; `M = blockdiag(I₄, M_d, I₂)` and `F = [u; g_d; g_a]` where `M_d, g_d` are
//! Kane's mass matrix and forcing with the three acceleration-level constraint rows; outputs
//! `l_MT_*`, `v_MT_*`, `F_T_*` (pulling positive), `F_M_*` and the fibre quantities (`l_M_*`,
//! `v_M_*`, `l_T_*`, `cos_alpha_*`, normalised ones) for both muscles. The test
//! `tests/tutorial_native.rs`, the benches, the CLI's default model and the sweep use this
//! function; `examples/arm_lever.rs` writes the same model out step by step and checks that it is
//! this one.

use sinew_bio::tutorial::{PARAMETER_VALUES, arm_system};
use sinew_mech::World;

use crate::error::Error;
use crate::model::OdeModel;

/// Seconds spent in each stage of building the model.
#[derive(Debug, Clone, Copy, Default)]
pub struct BuildTiming {
    /// Frames, points, bodies, muscles, loads and Kane's equations.
    pub derive_s: f64,
}

/// The tutorial's initial guess for the fsolve of the holonomic constraints: q1 = 5° and
/// (q2, q3, q4) = (−10°, 0°, 75°), speeds and activations zero.
pub fn initial_guess() -> Vec<f64> {
    let d = std::f64::consts::PI / 180.0;
    let mut x = vec![0.0; 10];
    x[..4].copy_from_slice(&[5.0 * d, -10.0 * d, 0.0, 75.0 * d]);
    x
}

/// The tutorial's parameter names, in its order (the order of
/// [`PARAMETER_VALUES`](sinew_bio::tutorial::PARAMETER_VALUES)).
pub const PARAMETER_NAMES: [&str; 19] = [
    "dx",
    "dy",
    "dz",
    "lA",
    "lC",
    "lD",
    "mA",
    "mC",
    "mD",
    "g",
    "k",
    "c",
    "r",
    "F_M_max_biceps",
    "l_M_opt_biceps",
    "l_T_slack_biceps",
    "F_M_max_triceps",
    "l_M_opt_triceps",
    "l_T_slack_triceps",
];

/// Builds the model through [`System`](sinew_mech::System) (`sinew_bio::tutorial::arm_system`,
/// `form_eoms`, [`OdeModel::from_system`]). Its `initial_state` is [`initial_guess`]: make it
/// consistent with [`consistent_state`](crate::consistent_state) as the tutorial does with
/// `fsolve`.
pub fn arm_lever() -> Result<(OdeModel, BuildTiming), Error> {
    let start = std::time::Instant::now();
    let w = World::new();
    let eoms = arm_system(&w)?.system.form_eoms()?;
    let guess = initial_guess();
    let mut values: Vec<(&str, f64)> = PARAMETER_NAMES
        .iter()
        .copied()
        .zip(PARAMETER_VALUES)
        .collect();
    values.extend(["q1", "q2", "q3", "q4"].into_iter().zip(guess));
    let model = OdeModel::from_system("arm_lever", w.into_arena(), &eoms, &values)?;
    Ok((
        model,
        BuildTiming {
            derive_s: start.elapsed().as_secs_f64(),
        },
    ))
}
