//! From a symbolic model to compiled kernels: `(M, F)` fused, outputs, the Jacobian of the explicit
//! right-hand side, and the planned solve `M ẋ = F`.
//!
//! Kernel arrays, in call order: `t` (the time, 1), `x` (states, n), `r` (inputs, m), `p`
//! (parameters, k; everything depending only on `p` is hoisted into the kernel's prelude), and for
//! the Jacobian kernel `v` (a direction, n).

use std::time::Instant;

use sinew_jit::{CompileOptions, Ir, Kernel, KernelSpec, OpCounts};
use sinew_sym::{Expr, Node};

use crate::error::Error;
use crate::linsolve::MassSolver;
use crate::model::OdeModel;

/// A model compiled to native kernels, ready to simulate from many threads.
pub struct CompiledModel {
    /// State names, in order.
    pub state_names: Vec<String>,
    /// Input names.
    pub input_names: Vec<String>,
    /// Parameter names.
    pub parameter_names: Vec<String>,
    /// Output names, in the order of the outputs kernel.
    pub output_names: Vec<String>,
    /// Default parameter values.
    pub parameter_values: Vec<f64>,
    /// Default initial state.
    pub initial_state: Vec<f64>,
    /// `t, x, r, p → M (n·n, row-major), F (n)`.
    pub mass_forcing: Kernel,
    /// `t, x, r, p → outputs`.
    pub outputs: Kernel,
    /// `t, x, r, p, v → ∂(F − M v)/∂x` (n·n, row-major): with `v = ẋ`, `M⁻¹` times it is the
    /// Jacobian of the explicit right-hand side. `None` when compiled without it (explicit methods
    /// need none; implicit ones then difference the right-hand side).
    pub jacobian: Option<Kernel>,
    /// The planned solve of `M ẋ = F`.
    pub mass_solver: MassSolver,
    /// IR operation counts of the `(M, F)` kernel.
    pub mass_forcing_ops: OpCounts,
    /// Seconds spent lowering (building the specs and the symbolic Jacobian included).
    pub lower_s: f64,
    /// Seconds spent compiling.
    pub compile_s: f64,
}

fn spec(name: &str, model: &OdeModel) -> KernelSpec {
    KernelSpec::new(name)
        .input("t", [model.time])
        .input("x", model.states.iter().copied())
        .input("r", model.inputs.iter().copied())
        .params("p", model.parameters.iter().copied())
}

/// What to compile besides `(M, F)` and the outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BuildOptions {
    /// The exact Jacobian kernel, for the implicit methods (RADAU5, Rodas5P, BDF). It is the
    /// largest kernel (n² derivative entries), so explicit-only use can skip it.
    pub jacobian: bool,
}

impl Default for BuildOptions {
    fn default() -> Self {
        BuildOptions { jacobian: true }
    }
}

/// The spec of `∂(F − M v)/∂x` with `v` an independent direction (row-major n × n).
fn jacobian_spec(model: &OdeModel) -> Result<KernelSpec, Error> {
    let a = &model.arena;
    let n = model.n_states();
    let v: Vec<Expr> = (0..n).map(|i| a.symbol(&format!("__sinew_v{i}"))).collect();
    let residual: Vec<Expr> = (0..n)
        .map(|i| {
            let mv = a.sum((0..n).map(|j| a.mul(model.mass_matrix[i][j], v[j])));
            a.sub(model.forcing[i], mv)
        })
        .collect();
    let cols: Vec<Vec<Expr>> = model
        .states
        .iter()
        .map(|&s| a.diff_many(&residual, s))
        .collect::<Result<_, _>>()?;
    let jac = (0..n).flat_map(|i| cols.iter().map(move |col| col[i]));
    Ok(spec("jacobian", model).input("v", v).output("j", jac))
}

impl CompiledModel {
    /// Compiles every kernel of `model`, the Jacobian included.
    pub fn new(model: &OdeModel) -> Result<CompiledModel, Error> {
        Self::build(model, BuildOptions::default())
    }

    /// Compiles the kernels that `options` asks for.
    pub fn build(model: &OdeModel, options: BuildOptions) -> Result<CompiledModel, Error> {
        let a = &model.arena;
        let n = model.n_states();
        let start = Instant::now();
        let flat_m: Vec<Expr> = model.mass_matrix.iter().flatten().copied().collect();
        let pattern: Vec<bool> = flat_m
            .iter()
            .map(|&e| !matches!(a.node(e), Node::Num(c) if c.is_zero()))
            .collect();
        let mass_solver = MassSolver::new(n, &pattern).map_err(|s| Error::SingularMass {
            row: s.row,
            detail: "the row has no nonzero entry".into(),
        })?;
        let mf = spec("mass_forcing", model)
            .output("m", flat_m.iter().copied())
            .output("f", model.forcing.iter().copied());
        let outs = spec("outputs", model).output("y", model.outputs.iter().map(|(_, e)| *e));
        let jacobian_ir = if options.jacobian {
            Some(Ir::lower(a, &jacobian_spec(model)?)?)
        } else {
            None
        };
        let irs = [Ir::lower(a, &mf)?, Ir::lower(a, &outs)?];
        let lower_s = start.elapsed().as_secs_f64();
        let start = Instant::now();
        let opts = CompileOptions::default();
        let [mass_forcing, outputs] = irs.map(|ir| Kernel::from_ir(ir, &opts));
        let (mass_forcing, outputs) = (mass_forcing?, outputs?);
        let jacobian = jacobian_ir
            .map(|ir| Kernel::from_ir(ir, &opts))
            .transpose()?;
        let compile_s = start.elapsed().as_secs_f64();
        Ok(CompiledModel {
            state_names: model.state_names.clone(),
            input_names: model.input_names.clone(),
            parameter_names: model.parameter_names.clone(),
            output_names: model.outputs.iter().map(|(k, _)| k.clone()).collect(),
            parameter_values: model.parameter_values.clone(),
            initial_state: model.initial_state.clone(),
            mass_forcing_ops: mass_forcing.ir().op_counts(),
            mass_forcing,
            outputs,
            jacobian,
            mass_solver,
            lower_s,
            compile_s,
        })
    }

    /// The C source of every kernel (prelude and main function each), for `sinew emit-c`.
    pub fn emit_c(&self) -> String {
        [
            Some(&self.mass_forcing),
            Some(&self.outputs),
            self.jacobian.as_ref(),
        ]
        .into_iter()
        .flatten()
        .map(|k| sinew_jit::emit_c(k.ir()))
        .collect::<Vec<_>>()
        .join("\n")
    }

    /// Number of states.
    pub fn n_states(&self) -> usize {
        self.state_names.len()
    }

    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.input_names.len()
    }

    /// Number of parameters.
    pub fn n_parameters(&self) -> usize {
        self.parameter_names.len()
    }
}
