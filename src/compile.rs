//! From a symbolic model to compiled kernels: `(M, F)` fused, the explicit right-hand side
//! `ẋ = M⁻¹F` with the solve inside the kernel, outputs, the Jacobian of the explicit right-hand
//! side, and the planned numeric solve `M ẋ = F`.
//!
//! Kernel arrays, in call order: `t` (the time, 1), `x` (states, n), `r` (inputs, m), `p`
//! (parameters, k; everything depending only on `p` is hoisted into the kernel's prelude), and for
//! the Jacobian kernel `v` (a direction, n).

use std::sync::OnceLock;
use std::time::Instant;

use sinew_jit::{CompileOptions, Ir, Kernel, KernelSpec, OpCounts};
use sinew_sym::{Arena, Cmp, Expr, FxHashMap, Node};

use crate::error::Error;
use crate::explicit::{ExplicitRhs, PIVOT_THRESHOLD, explicit_rhs, pivot_order};
use crate::init::{InitError, InitOptions, levels, newton_with, residual_and_jacobian};
use crate::linsolve::MassSolver;
use crate::model::OdeModel;
use crate::scenario::Signature;
use sinew_jit::Evaluator;

/// Index of `name` among `names`, or [`Error::UnknownName`] with the nearest one.
pub(crate) fn index_of(kind: &'static str, name: &str, names: &[String]) -> Result<usize, Error> {
    names
        .iter()
        .position(|n| n == name)
        .ok_or_else(|| Error::UnknownName {
            kind,
            name: name.to_owned(),
            suggestion: crate::names::nearest(name, names.iter().map(String::as_str))
                .map(str::to_owned),
        })
}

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
    /// `t, x, r, p → ẋ = M⁻¹F (n), pivot checks, verdict (1)`: the solve unrolled in the kernel,
    /// the hot path of every explicit method. See [`RhsChecks`] for the second and third outputs.
    pub rhs: Kernel,
    /// How to read the rhs kernel's pivot magnitudes.
    pub rhs_checks: RhsChecks,
    /// The rhs kernel with its two-lane variant, compiled on first use by [`Self::rhs_x2`].
    rhs_x2: OnceLock<Result<Kernel, sinew_jit::JitError>>,
    /// `t, x, r, p → outputs`.
    pub outputs: Kernel,
    /// The outputs kernel with its two-lane variant, compiled on first use by
    /// [`Self::outputs_x2`].
    outputs_x2: OnceLock<Result<Kernel, sinew_jit::JitError>>,
    /// `t, x, r, p, v → ∂(F − M v)/∂x` (n·n, row-major): with `v = ẋ`, `M⁻¹` times it is the
    /// Jacobian of the explicit right-hand side. `None` when compiled without it (explicit methods
    /// need none; implicit ones then difference the right-hand side).
    pub jacobian: Option<Kernel>,
    /// The planned solve of `M ẋ = F`.
    pub mass_solver: MassSolver,
    /// The constraint levels compiled for [`CompiledModel::consistent_state`], or why the model's
    /// constraints cannot be solved (no partition, counts that differ).
    pub constraints: Result<Vec<ConstraintKernel>, InitError>,
    /// `t, x, r, p → [g (holonomic), h (velocity)]`: the constraint residuals, to check an initial
    /// state; `None` for a model without constraints.
    pub constraint_residuals: Option<Kernel>,
    /// How many of [`Self::constraint_residuals`]' values are holonomic (the rest are velocity
    /// constraints).
    pub n_holonomic: usize,
    /// IR operation counts of the `(M, F)` kernel.
    pub mass_forcing_ops: OpCounts,
    /// Seconds spent lowering (building the specs and the symbolic Jacobian included).
    pub lower_s: f64,
    /// Seconds spent compiling.
    pub compile_s: f64,
    /// Seconds spent compiling each kernel, named as its C function (`mass_forcing`,
    /// `outputs`, `rhs`, `jacobian` when built, `holonomic`/`velocity` for the constraint
    /// levels), in compile order; they add up to about [`Self::compile_s`].
    pub kernel_compile_s: Vec<(String, f64)>,
}

/// Layout of the rhs kernel's second output (present when `len() > 0`): the magnitudes of the
/// `direct` non-constant pivots of the substitution rows (must be nonzero), then the `block` pivots
/// of the dense elimination, then the sum of the block's magnitudes `s = Σ|M_block|` (a block pivot
/// must exceed `b·ε·s`, never looser than the numeric solver's `b·ε·max|M_block|`). A third output, one value, is the kernel's own verdict
/// on them: `1` exactly when [`RhsChecks::pass`] holds, `0` otherwise; the simulators read only
/// that value per right-hand side.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RhsChecks {
    /// Number of direct-row pivots.
    pub direct: usize,
    /// Number of block pivots (the block size).
    pub block: usize,
    /// Number of threshold-test candidates: the block size minus one with static pivoting (the
    /// block's rows eliminated in the order partial pivoting chose at the initial state), zero
    /// when the kernel pivots by selects.
    pub candidates: usize,
}

impl RhsChecks {
    /// Length of the checks output: direct pivots, block pivots, the block scale, candidates.
    pub fn len(&self) -> usize {
        self.direct + self.block + usize::from(self.block > 0) + self.candidates
    }

    /// True when there is nothing to check (`M` is constant on its pivots).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether the in-kernel solve is trustworthy for these check values: every direct pivot
    /// nonzero and finite, every block pivot above `b·ε·s`, and with static pivoting every pivot at
    /// least `τ = 0.1` times the largest candidate below it. False sends the caller to the numeric
    /// solver (partial pivoting), which also names a singular row.
    #[inline]
    pub fn pass(&self, values: &[f64]) -> bool {
        // Short-circuiting: every check passes in the hot loop (predicted branches), and a slice
        // of the wrong length fails (the caller then solves numerically).
        let (d, b) = (self.direct, self.block);
        let Some(v) = values.get(..self.len()) else {
            return false;
        };
        let (direct, rest) = v.split_at(d);
        if !direct.iter().all(|&p| (p > 0.0) & (p < f64::INFINITY)) {
            return false;
        }
        if b == 0 {
            return true;
        }
        let (pivots, rest) = rest.split_at(b);
        let (scale, candidates) = (rest[0], &rest[1..]);
        let tiny = scale * (f64::EPSILON * b as f64);
        scale < f64::INFINITY
            && pivots.iter().all(|&p| p > tiny)
            && pivots
                .iter()
                .zip(candidates)
                .all(|(&p, &q)| p >= PIVOT_THRESHOLD * q)
    }
}

/// `1` when every test of [`RhsChecks::pass`] holds for the kernel's check values, else `0`
/// (a NaN fails every comparison, so it gives `0`), as a product of selects: the hot loop reads
/// this one value instead of testing the checks in Rust (on two lanes one vector compare tests
/// both). The comparisons are `pass`'s, on the same doubles (`tiny` and `τ·q` rounded alike), so
/// the two agree exactly; `p < ∞` is written `p ≤ f64::MAX`.
fn checks_verdict(a: &Arena, e: &ExplicitRhs) -> Expr {
    let (one, zero) = (a.int(1), a.int(0));
    let test = |cmp, lhs, rhs| a.select(cmp, lhs, rhs, one, zero);
    let finite = a.float(f64::MAX);
    let mut factors = Vec::new();
    for &p in &e.direct_pivots {
        factors.push(test(Cmp::Gt, p, zero));
        factors.push(test(Cmp::Le, p, finite));
    }
    if let Some(scale) = e.block_scale {
        factors.push(test(Cmp::Le, scale, finite));
        let b = e.block_pivots.len() as f64;
        let tiny = a.mul(scale, a.float(f64::EPSILON * b));
        for &p in &e.block_pivots {
            factors.push(test(Cmp::Gt, p, tiny));
        }
        for (&p, &q) in e.block_pivots.iter().zip(&e.block_candidates) {
            factors.push(test(Cmp::Ge, p, a.mul(a.float(PIVOT_THRESHOLD), q)));
        }
    }
    a.product(factors)
}

/// The static pivot order of the dense block of `M` (see [`crate::explicit`]): partial pivoting
/// at `t = 0`, the model's initial state and parameter values, inputs zero. `None` (pivoting by
/// selects in the kernel) when those values are missing or `M`'s block is singular there.
fn static_pivot_order(model: &OdeModel, mass: &[Expr], plan: &MassSolver) -> Option<Vec<usize>> {
    if model.initial_state.len() != model.n_states()
        || model.parameter_values.len() != model.parameters.len()
    {
        return None;
    }
    let mut at: FxHashMap<Expr, f64> = FxHashMap::default();
    at.insert(model.time, 0.0);
    at.extend(model.inputs.iter().map(|&r| (r, 0.0)));
    at.extend(
        model
            .states
            .iter()
            .copied()
            .zip(model.initial_state.iter().copied()),
    );
    at.extend(
        model
            .parameters
            .iter()
            .copied()
            .zip(model.parameter_values.iter().copied()),
    );
    pivot_order(&model.arena, mass, plan, |s| at.get(&s).copied())
}

/// One level of constraints compiled: `t, x, r, p → g (m), ∂g/∂x_dep (m × m, row-major)`.
pub struct ConstraintKernel {
    /// "holonomic" or "velocity".
    pub what: &'static str,
    /// The states the level determines.
    pub dependent: Vec<usize>,
    /// The kernel.
    pub kernel: Kernel,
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
        let order = static_pivot_order(model, &flat_m, &mass_solver);
        let explicit = explicit_rhs(a, &flat_m, &model.forcing, &mass_solver, order.as_deref());
        let rhs_checks = RhsChecks {
            direct: explicit.direct_pivots.len(),
            block: explicit.block_pivots.len(),
            candidates: explicit.block_candidates.len(),
        };
        let checks: Vec<Expr> = explicit
            .direct_pivots
            .iter()
            .chain(&explicit.block_pivots)
            .chain(&explicit.block_scale)
            .chain(&explicit.block_candidates)
            .copied()
            .collect();
        let mut rhs = spec("rhs", model).output("xdot", explicit.xdot.iter().copied());
        if !checks.is_empty() {
            let verdict = checks_verdict(a, &explicit);
            rhs = rhs.output("checks", checks).output("verdict", [verdict]);
        }
        let outs = spec("outputs", model).output("y", model.outputs.iter().map(|(_, e)| *e));
        let jacobian_ir = if options.jacobian {
            Some(Ir::lower(a, &jacobian_spec(model)?)?)
        } else {
            None
        };
        let irs = [
            Ir::lower(a, &mf)?,
            Ir::lower(a, &outs)?,
            Ir::lower(a, &rhs)?,
        ];
        let constraint_irs = match levels(model).and_then(|ls| {
            ls.iter()
                .map(|l| {
                    let e = residual_and_jacobian(model, l.constraints, l.dependent, l.what)?;
                    let m = l.constraints.len();
                    let s = spec(l.what, model)
                        .output("g", e[..m].iter().copied())
                        .output("jac", e[m..].iter().copied());
                    Ok((l.what, l.dependent.to_vec(), s))
                })
                .collect::<Result<Vec<_>, InitError>>()
        }) {
            Ok(specs) => Ok(specs
                .into_iter()
                .map(|(w, d, s)| Ok((w, d, Ir::lower(a, &s)?)))
                .collect::<Result<Vec<_>, Error>>()?),
            Err(e) => Err(e),
        };
        let residuals: Vec<Expr> = model
            .holonomic
            .iter()
            .chain(&model.velocity_constraints)
            .copied()
            .collect();
        let residual_ir = if residuals.is_empty() {
            None
        } else {
            Some(Ir::lower(
                a,
                &spec("constraint_residuals", model).output("g", residuals),
            )?)
        };
        let lower_s = start.elapsed().as_secs_f64();
        let start = Instant::now();
        // The kernels evaluated at every stage or output sample pair their calls (two-lane
        // inline math, ~10% faster per evaluation, but ~1.6× the compile time), the rhs kernel
        // with every pair inline (no helper calls: about 65 instructions fewer per tutorial
        // evaluation); the Jacobian (once per step of the stiff methods) and the constraint
        // kernels (initial state only) call the library.
        let hot = CompileOptions::default();
        let rhs_options = CompileOptions {
            inline_pairs: true,
            ..CompileOptions::default()
        };
        let unpaired = CompileOptions {
            pair_calls: false,
            ..CompileOptions::default()
        };
        let [mass_forcing, outputs, rhs] = irs;
        let mut kernel_compile_s: Vec<(String, f64)> = Vec::new();
        let mut timed = |ir: Ir, options: &CompileOptions| -> Result<Kernel, Error> {
            let start = Instant::now();
            let name = ir.name().to_owned();
            let k = Kernel::from_ir(ir, options)?;
            kernel_compile_s.push((name, start.elapsed().as_secs_f64()));
            Ok(k)
        };
        let mass_forcing = timed(mass_forcing, &hot)?;
        let outputs = timed(outputs, &hot)?;
        let rhs = timed(rhs, &rhs_options)?;
        let jacobian = jacobian_ir.map(|ir| timed(ir, &unpaired)).transpose()?;
        let constraints = match constraint_irs {
            Ok(irs) => Ok(irs
                .into_iter()
                .map(|(what, dependent, ir)| {
                    Ok(ConstraintKernel {
                        what,
                        dependent,
                        kernel: timed(ir, &unpaired)?,
                    })
                })
                .collect::<Result<Vec<_>, Error>>()?),
            Err(e) => Err(e),
        };
        let constraint_residuals = residual_ir
            .map(|ir| Kernel::from_ir(ir, &unpaired))
            .transpose()?;
        let compile_s = start.elapsed().as_secs_f64();
        Ok(CompiledModel {
            constraint_residuals,
            n_holonomic: model.holonomic.len(),
            state_names: model.state_names.clone(),
            input_names: model.input_names.clone(),
            parameter_names: model.parameter_names.clone(),
            output_names: model.outputs.iter().map(|(k, _)| k.clone()).collect(),
            parameter_values: model.parameter_values.clone(),
            initial_state: model.initial_state.clone(),
            mass_forcing_ops: mass_forcing.ir().op_counts(),
            mass_forcing,
            rhs,
            rhs_checks,
            rhs_x2: OnceLock::new(),
            outputs,
            outputs_x2: OnceLock::new(),
            jacobian,
            mass_solver,
            constraints,
            lower_s,
            compile_s,
            kernel_compile_s,
        })
    }

    /// Every kernel as one C translation unit named `unit` and its header (`sinew emit-c`):
    /// `mass_forcing`, `rhs`, `outputs`, the Jacobian when compiled, and the constraint levels,
    /// with the layout of each array (the names of the states, inputs, parameters and outputs,
    /// in order) documented in the header. See [`sinew_jit::emit_c_unit`] for the calling
    /// convention and the `-DSINEW_MAIN` driver.
    pub fn c_unit(&self, unit: &str) -> sinew_jit::CUnit {
        let n = self.n_states();
        let names = |what: &str, v: &[String]| {
            if v.is_empty() {
                format!("no {what}")
            } else {
                format!("{what} {}", v.join(", "))
            }
        };
        let common = [
            ("t".to_owned(), "the time".to_owned()),
            ("x".to_owned(), names("states", &self.state_names)),
            ("r".to_owned(), names("inputs", &self.input_names)),
            ("p".to_owned(), names("parameters", &self.parameter_names)),
        ];
        fn with_layouts<'k>(
            k: &'k Kernel,
            common: &[(String, String)],
            summary: &str,
            more: &[(&str, String)],
        ) -> sinew_jit::CKernel<'k> {
            let mut c = sinew_jit::CKernel::new(k.ir());
            c.summary = summary.to_owned();
            c.layouts = common.to_vec();
            c.layouts
                .extend(more.iter().map(|(a, d)| ((*a).to_owned(), d.clone())));
            c
        }
        let mut kernels = vec![
            with_layouts(
                &self.mass_forcing,
                &common,
                "The equations of motion M(t, x, r, p) xdot = F(t, x, r, p).",
                &[
                    (
                        "m",
                        format!("M, {n}x{n}, row-major: m[i*{n} + j] = M[i][j]"),
                    ),
                    ("f", format!("F, {n} values, one per equation")),
                ],
            ),
            with_layouts(
                &self.rhs,
                &common,
                "xdot = M^-1 F with the solve unrolled (pivots in the order chosen at the initial state).",
                &[
                    (
                        "xdot",
                        names("derivatives of the states", &self.state_names),
                    ),
                    (
                        "checks",
                        "the pivots' magnitudes and the block scale (see sinew::RhsChecks)".into(),
                    ),
                    (
                        "verdict",
                        "1 when the unrolled solve is trustworthy, 0 otherwise".into(),
                    ),
                ],
            ),
            with_layouts(
                &self.outputs,
                &common,
                "The model's outputs.",
                &[("y", names("outputs", &self.output_names))],
            ),
        ];
        if let Some(j) = &self.jacobian {
            kernels.push(with_layouts(
                j,
                &common,
                "d(F - M v)/dx at a direction v; with v = xdot, M^-1 times it is the Jacobian of xdot.",
                &[
                    ("v", format!("the direction, {n} values")),
                    ("j", format!("{n}x{n}, row-major: j[i*{n} + k] = d(F - M v)[i]/dx[k]")),
                ],
            ));
        }
        if let Ok(levels) = &self.constraints {
            for c in levels {
                let m = c.dependent.len();
                let dep: Vec<String> = c
                    .dependent
                    .iter()
                    .map(|&i| self.state_names[i].clone())
                    .collect();
                kernels.push(with_layouts(
                    &c.kernel,
                    &common,
                    &format!("The {} constraints g(t, x, r, p) = 0.", c.what),
                    &[
                        ("g", format!("the {m} constraint residuals")),
                        (
                            "jac",
                            format!(
                                "dg/dx_dep, {m}x{m}, row-major, columns the dependent states {}",
                                dep.join(", ")
                            ),
                        ),
                    ],
                ));
            }
        }
        sinew_jit::emit_c_unit(unit, &kernels)
    }

    /// The C source of every kernel: [`Self::c_unit`]'s source, for a unit named `sinew_model`.
    pub fn emit_c(&self) -> String {
        self.c_unit("sinew_model").source
    }

    /// The state `x0` with its dependent coordinates and speeds changed so that the constraints
    /// hold at parameters `p`: the damped Newton iteration of [`crate::consistent_state`] on the
    /// compiled constraint kernels (at `t = 0`, inputs zero). Safe to call from many threads.
    pub fn consistent_state(
        &self,
        x0: &[f64],
        p: &[f64],
        opts: InitOptions,
    ) -> Result<Vec<f64>, InitError> {
        let levels = self.constraints.as_ref().map_err(Clone::clone)?;
        for (what, v, n) in [
            ("initial_state", x0, self.n_states()),
            ("parameter_values", p, self.n_parameters()),
        ] {
            if v.len() != n {
                return Err(InitError::Shape {
                    what,
                    expected: n,
                    got: v.len(),
                });
            }
        }
        let mut x = x0.to_vec();
        for level in levels {
            let mut ev = level.kernel.evaluator();
            ev.input_mut(3).copy_from_slice(p);
            let m = level.dependent.len();
            newton_with(m, &level.dependent, &mut x, opts, level.what, |x| {
                ev.input_mut(1).copy_from_slice(x);
                ev.run();
                let mut v = Vec::with_capacity(m + m * m);
                v.extend_from_slice(ev.output(0));
                v.extend_from_slice(ev.output(1));
                Ok(v)
            })?;
        }
        Ok(x)
    }

    /// The parameters (indices) the constraint kernels read, sorted: [`Self::consistent_state`]
    /// depends on `p` only through these, so runs that differ elsewhere (a sweep over stiffness
    /// or excitation) share one consistent initial state. Empty without constraints.
    pub fn constraint_parameters(&self) -> Vec<usize> {
        let mut read = Vec::new();
        for level in self.constraints.iter().flatten() {
            let ir = level.kernel.ir();
            let Some(p) = ir.input_index("p") else {
                continue;
            };
            for f in [ir.prelude(), ir.main()] {
                for inst in f.insts() {
                    if let sinew_jit::Inst::Load { array, index } = *inst
                        && array as usize == p
                    {
                        read.push(index as usize);
                    }
                }
            }
        }
        read.sort_unstable();
        read.dedup();
        read
    }

    /// The rhs kernel compiled with its two-lane (`f64x2`) variant, for paired simulation
    /// ([`crate::PairSimulator`]); compiled once, on first call, from any thread.
    pub fn rhs_x2(&self) -> Result<&Kernel, Error> {
        with_x2(&self.rhs_x2, &self.rhs)
    }

    /// The outputs kernel compiled with its two-lane (`f64x2`) variant, for the outputs of paired
    /// runs (two samples per call); compiled once, on first call, from any thread.
    pub fn outputs_x2(&self) -> Result<&Kernel, Error> {
        with_x2(&self.outputs_x2, &self.outputs)
    }

    /// The model's names and defaults, for resolving scenarios.
    pub fn signature(&self) -> Signature<'_> {
        Signature {
            state_names: &self.state_names,
            input_names: &self.input_names,
            parameter_names: &self.parameter_names,
            initial_state: &self.initial_state,
            parameter_values: &self.parameter_values,
        }
    }

    /// The largest constraint residual at `(t, x, r, p)` above `tol`, as (`"holonomic"` or
    /// `"velocity"`, index among its kind, residual); `None` if every constraint holds to `tol`.
    /// `ev` is an evaluator of [`Self::constraint_residuals`].
    pub fn constraint_violation(
        &self,
        ev: &mut Evaluator,
        t: f64,
        x: &[f64],
        r: &[f64],
        p: &[f64],
        tol: f64,
    ) -> Option<(&'static str, usize, f64)> {
        ev.input_mut(0)[0] = t;
        ev.input_mut(1).copy_from_slice(x);
        ev.input_mut(2).copy_from_slice(r);
        ev.input_mut(3).copy_from_slice(p);
        ev.run();
        let g = ev.output(0);
        // NaN counts as a violation: `!(|g| <= tol)`.
        let (i, v) = g
            .iter()
            .enumerate()
            .filter(|(_, v)| v.abs() > tol || v.is_nan())
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))?;
        let h = self.n_holonomic;
        Some(if i < h {
            ("holonomic", i, *v)
        } else {
            ("velocity", i - h, *v)
        })
    }

    /// Index of the parameter `name`.
    pub fn parameter_index(&self, name: &str) -> Result<usize, Error> {
        index_of("parameter", name, &self.parameter_names)
    }

    /// The default value of parameter `name`.
    pub fn parameter(&self, name: &str) -> Result<f64, Error> {
        Ok(self.parameter_values[self.parameter_index(name)?])
    }

    /// Sets the default value of parameter `name` (what runs use unless their scenario says
    /// otherwise).
    pub fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), Error> {
        let i = self.parameter_index(name)?;
        self.parameter_values[i] = value;
        Ok(())
    }

    /// Index of the state `name`.
    pub fn state_index(&self, name: &str) -> Result<usize, Error> {
        index_of("state", name, &self.state_names)
    }

    /// Index of the input `name`.
    pub fn input_index(&self, name: &str) -> Result<usize, Error> {
        index_of("input", name, &self.input_names)
    }

    /// Index of the output `name` in the outputs kernel.
    pub fn output_index(&self, name: &str) -> Result<usize, Error> {
        index_of("output", name, &self.output_names)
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

/// `kernel` recompiled with its two-lane variant, once per `cell`.
pub(crate) fn with_x2<'a>(
    cell: &'a OnceLock<Result<Kernel, sinew_jit::JitError>>,
    kernel: &Kernel,
) -> Result<&'a Kernel, Error> {
    let options = CompileOptions {
        x2: true,
        ..CompileOptions::default()
    };
    cell.get_or_init(|| Kernel::from_ir(kernel.ir().clone(), &options))
        .as_ref()
        .map_err(|e| Error::Jit(e.clone()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The kernel's verdict (`checks_verdict`, evaluated by the symbolic interpreter) is exactly
    /// [`RhsChecks::pass`] on every mix of ordinary, tiny, zero, infinite and NaN check values,
    /// and each test rejects what it should.
    #[test]
    fn the_kernel_verdict_is_the_pivot_test() {
        let c = RhsChecks {
            direct: 2,
            block: 3,
            candidates: 2,
        };
        let a = Arena::new();
        let v: Vec<Expr> = (0..8).map(|i| a.symbol(&format!("c{i}"))).collect();
        let e = ExplicitRhs {
            xdot: Vec::new(),
            direct_pivots: v[0..2].to_vec(),
            block_pivots: v[2..5].to_vec(),
            block_scale: Some(v[5]),
            block_candidates: v[6..8].to_vec(),
        };
        let verdict = checks_verdict(&a, &e);
        let kernel_says = |vals: &[f64; 8]| {
            let at = |x: Expr| v.iter().position(|&s| s == x).map(|i| vals[i]);
            let got = a.eval_many(&[verdict], at).expect("all bound")[0];
            assert!(got == 0.0 || got == 1.0, "{vals:?}: {got}");
            got == 1.0
        };
        // direct (2), pivots (3), scale, candidates (2)
        let good = [1.0, 2.0, 0.5, 0.4, 0.3, 1.0, 0.6, 0.9];
        assert!(c.pass(&good) && kernel_says(&good));
        let specials = [0.0, -1.0, 1e-300, f64::INFINITY, f64::NAN, 10.0];
        let mut seen_fail = 0;
        for i in 0..good.len() {
            for &s in &specials {
                let mut vals = good;
                vals[i] = s;
                let pass = c.pass(&vals);
                assert_eq!(kernel_says(&vals), pass, "{vals:?}");
                seen_fail += usize::from(!pass);
            }
        }
        // a zero/negative/NaN/∞ direct pivot, a pivot at rounding level of the scale, an ∞ or
        // NaN scale, a pivot below τ = 0.1 of its candidate: each rejected
        assert!(!c.pass(&[0.0, 2.0, 0.5, 0.4, 0.3, 1.0, 0.6, 0.9]));
        assert!(!c.pass(&[1.0, 2.0, 1e-17, 0.4, 0.3, 1.0, 0.6, 0.9]));
        assert!(!c.pass(&[1.0, 2.0, 0.5, 0.4, 0.3, f64::NAN, 0.6, 0.9]));
        assert!(!c.pass(&[1.0, 2.0, 0.5, 0.04, 0.3, 1.0, 0.6, 0.9]));
        assert!(seen_fail > 10);
    }
}
