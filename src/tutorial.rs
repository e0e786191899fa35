//! The SymPy biomechanics tutorial's arm-and-lever model, built natively (mechanics + biomechanics)
//! and assembled as an [`OdeModel`] in the same layout as the SymPy export `arm_lever.json`.
//!
//! States `q1..q4, u1..u4, a_biceps, a_triceps`; inputs `e_biceps, e_triceps`; the 19 parameters in
//! the tutorial's order; `M = blockdiag(I₄, M_d, I₂)` and `F = [u; g_d; g_a]` where `M_d, g_d` are
//! Kane's mass matrix and forcing with the three acceleration-level constraint rows; outputs
//! `l_MT_*`, `v_MT_*`, `F_T_*` (pulling positive) and `F_M_*` for both muscles. The example
//! `examples/arm_lever.rs` and the test `tests/tutorial_native.rs` both use this function.

use sinew_bio::tutorial::{PARAMETER_VALUES, arm_model};
use sinew_mech::World;
use sinew_sym::Expr;

use crate::error::Error;
use crate::model::{OdeModel, Partition};
use crate::native::ModelParts;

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

fn err(e: impl std::fmt::Display) -> Error {
    Error::Model(e.to_string())
}

/// Builds the model. Its `initial_state` is [`initial_guess`]: make it consistent with
/// [`consistent_state`](crate::consistent_state) as the tutorial does with `fsolve`.
pub fn arm_lever() -> Result<(OdeModel, BuildTiming), Error> {
    let start = std::time::Instant::now();
    let w = World::new();
    let parts = {
        let m = arm_model(&w).map_err(err)?;
        let a = w.arena();
        let md = m.kane.mass_matrix().map_err(err)?.to_rows();
        let gd = m.kane.forcing().map_err(err)?.into_vec();
        let (q, u) = (m.q, m.u);
        let acts = [
            m.biceps.equations.activation(),
            m.triceps.equations.activation(),
        ];
        let excs = [
            m.biceps.equations.excitation(),
            m.triceps.equations.excitation(),
        ];
        let mut dadt = m.biceps.equations.rhs().map_err(err)?;
        dadt.extend(m.triceps.equations.rhs().map_err(err)?);
        let states: Vec<Expr> = q.iter().chain(&u).chain(&acts).copied().collect();
        let n = states.len();
        let (zero, one) = (a.int(0), a.int(1));
        let mut mass = vec![vec![zero; n]; n];
        let mut forcing = Vec::with_capacity(n);
        for i in 0..4 {
            mass[i][i] = one;
            forcing.push(u[i]);
        }
        for (i, row) in md.iter().enumerate() {
            for (j, &e) in row.iter().enumerate() {
                mass[4 + i][4 + j] = e;
            }
            forcing.push(gd[i]);
        }
        for (i, &f) in dadt.iter().enumerate() {
            mass[8 + i][8 + i] = one;
            forcing.push(f);
        }
        // Outputs are written in q̇ by the pathways; the kinematic equations replace q̇ by u.
        let kin = m.kane.kindiffdict().clone();
        let holonomic = m.holonomic.into_vec();
        let velocity = a.subs_many(&a.dt_many(&holonomic), &kin);
        let mut outputs = Vec::new();
        for (name, eq) in [
            ("biceps", &m.biceps.equations),
            ("triceps", &m.triceps.equations),
        ] {
            let o = eq.outputs();
            let neg_force = a.neg(eq.force());
            for (label, e) in [
                ("l_MT", eq.length()),
                ("v_MT", eq.extension_velocity()),
                ("F_T", neg_force),
                ("F_M", o.fiber_force),
            ] {
                outputs.push((format!("{label}_{name}"), a.subs(e, &kin)));
            }
        }
        ModelParts {
            name: "arm_lever".into(),
            states,
            inputs: excs.to_vec(),
            parameters: m.parameters.clone(),
            parameter_values: PARAMETER_VALUES.to_vec(),
            initial_state: initial_guess(),
            mass_matrix: mass,
            forcing,
            holonomic,
            velocity_constraints: velocity,
            coordinates: Some(Partition {
                independent: vec![0],
                dependent: vec![1, 2, 3],
            }),
            speeds: Some(Partition {
                independent: vec![4],
                dependent: vec![5, 6, 7],
            }),
            outputs,
        }
    };
    let arena = w.into_arena();
    let model = OdeModel::from_parts(arena, parts)?;
    Ok((
        model,
        BuildTiming {
            derive_s: start.elapsed().as_secs_f64(),
        },
    ))
}
