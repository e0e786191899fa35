//! # sinew-sweep
//!
//! Parameter sweeps of one compiled Sinew model: a [`Spec`] (what to sweep, the design, the
//! integration, the metrics), checked against the model into a [`Plan`] (every name resolved, the
//! run list built), run in parallel by a [`Sweep`] into [`Row`]s (plain data, in run order,
//! bit-identical for any thread count), written as CSV ([`to_csv`]); shards of a run list merged
//! back ([`merge`]).
//!
//! A damped oscillator `q'' = -k q - c q'` from `q(0) = 1`, swept over `k` on a grid of three:
//!
//! ```
//! use sinew_sweep::{Plan, Spec, Sweep, Control, to_csv};
//!
//! let q = "Function('q')(Symbol('t'))";
//! let u = "Function('u')(Symbol('t'))";
//! let model = sinew::import::parse_model(&format!(r#"{{
//!     "format": "sympy-ode/1", "name": "oscillator", "time": "Symbol('t')",
//!     "states": ["{q}", "{u}"], "parameters": ["Symbol('k')", "Symbol('c')"],
//!     "mass_matrix": [["Integer(1)", "Integer(0)"], ["Integer(0)", "Integer(1)"]],
//!     "forcing": ["{u}", "Add(Mul(Integer(-1), Symbol('k'), {q}), Mul(Integer(-1), Symbol('c'), {u}))"],
//!     "parameter_values": [4.0, 0.0], "initial_state": [1.0, 0.0]
//! }}"#))?;
//! let compiled = sinew::CompiledModel::new(&model)?;
//! let spec = Spec::parse(r#"{
//!     "parameters": [{"name": "k", "low": 1, "high": 9}],
//!     "design": {"kind": "grid", "points": 3},
//!     "t_span": [0, 1], "rtol": 1e-10, "atol": 1e-12,
//!     "metrics": ["final:q"]
//! }"#)?;
//! let plan = Plan::new(&spec, &compiled)?;
//! let rows = Sweep::new(&compiled, &plan)?.run(&[0, 1, 2], &Control::threads(2))?;
//! // undamped (c = 0): q(1) = cos(√k)
//! for (row, k) in rows.iter().zip([1.0_f64, 5.0, 9.0]) {
//!     assert_eq!(row.params, [k]);
//!     assert!((row.metrics[0] - k.sqrt().cos()).abs() < 1e-8);
//! }
//! let csv = to_csv(&plan, &rows);
//! assert!(csv.starts_with("run,status,message,k,final:q,nfev,naccept,nreject\n0,ok,,1.0,"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## The spec
//!
//! ```json
//! {
//!   "parameters": [
//!     {"name": "k", "low": 1, "high": 10},
//!     {"name": "level:e_biceps:1", "low": 0.2, "high": 1.0},
//!     {"name": "break:1", "low": 1.0, "high": 2.0}
//!   ],
//!   "design": {"kind": "latin_hypercube", "n": 64, "seed": 7},
//!   "t_span": [0, 3], "n_samples": 301,
//!   "input_schedule": {"type": "piecewise_constant", "breaks": [0.5, 1.5],
//!                      "values": [[0, 0], [0.8, 0], [0, 0]]},
//!   "initial_state": {"q1": 0.1}, "make_consistent": true,
//!   "method": "dopri5", "rtol": 1e-6, "atol": 1e-8,
//!   "metrics": ["final:q1", "max:F_T_biceps", "integral:F_M_biceps"]
//! }
//! ```
//!
//! Swept names are model parameters, `level:<input>:<segment>` (an input's value in one segment of
//! the schedule) or `break:<k>` (a break time). Designs: `{"kind": "grid", "points": 5}` (or
//! `points` per parameter; the first parameter varies slowest), `{"kind": "uniform", "n", "seed"}`,
//! `{"kind": "latin_hypercube", "n", "seed"}` (SplitMix64, so the same seed gives the same runs on
//! every machine). Samples: `t_eval`, or `n_samples` evenly spaced, or every accepted step.
//! Metrics: `final:`, `min:`, `max:`, `integral:` (trapezoid rule on the samples) of a state or
//! output. `initial_state` and `parameter_values` (of the parameters not swept) are full vectors
//! or some values by name; the others keep the model's defaults.
//!
//! Every key and name is checked before the first run: an unknown key is an error naming the
//! nearest valid one ([`SweepError::UnknownKey`]), an unknown name lists the model's names.
//!
//! ## Constraints
//!
//! For a model with holonomic or velocity constraints, each run's initial state must satisfy them
//! within `constraint_tolerance` (default [`CONSTRAINT_TOLERANCE`]) at its parameters; the first
//! run that does not stops the sweep before anything runs ([`SweepError::Inconsistent`], naming the
//! run, the constraint and its residual). With `"make_consistent": true` each run's state is made
//! consistent at its parameters instead, by Newton's method on the compiled constraint kernels
//! (`CompiledModel::consistent_state`), inside the parallel loop, cached per worker by the values
//! of the parameters the constraints read (a sweep over stiffness solves once per thread).
//!
//! ## Running
//!
//! The model is compiled once and shared by reference across the rayon threads; each worker keeps
//! one `sinew::Simulator` (reset between runs, so rows stay bit-identical for any thread count) and
//! one trajectory it runs into, so a run allocates nothing but its row. Outputs are evaluated only
//! when a metric reads one, and then only those, by a kernel cut down to them. A failed run is a
//! row with status `failed` and its message; the others go on. [`Control`] holds the thread
//! count, a stop flag (no run starts once it is set; the finished rows come back) and a progress
//! callback ([`Progress`], whose [`Progress::eta`] is measured from the runs finished).
//!
//! `"lanes": 2` integrates runs in pairs on the two-lane (`f64x2`) rhs kernel
//! (`sinew::PairSimulator`, explicit methods only). Partners are neighbours in parameter space
//! ([`pairing_order`]), because similar runs take similar steps. A step is accepted only when each
//! run's own error norm passes at its own tolerance; the run left over from an odd list goes
//! alone, and a pair whose integration fails is redone run by run. A run's step sequence (not its
//! accuracy) depends on its partner, so a sharded two-lane sweep pairs differently from an
//! unsharded one.
//!
//! ## Shards, selections and merging
//!
//! [`Plan::shard`] `k` of `n` holds the runs `i % n == k`; [`parse_runs`] reads selections such as
//! `0-99,150`; [`merge`] joins shard CSVs, checking headers and reporting every missing or
//! duplicated run. With the `cli` feature, [`command`] is the command-line driver shared by
//! `sinew sweep` and `examples/sweep.rs` (progress bar, Ctrl-C, `--resume`).
#![forbid(unsafe_code)]

#[cfg(feature = "cli")]
pub mod command;
mod consistency;
mod csv;
mod design;
mod error;
mod keys;
mod merge;
mod metric;
mod outputs;
mod pairing;
mod plan;
mod progress;
mod rng;
mod row;
mod runner;
mod select;
mod spec;
mod summary;

pub use consistency::check_initial_states;
pub use csv::{format_row, header, read_rows, split_csv, to_csv};
pub use design::{MAX_RUNS, MAX_VALUES, design_points};
pub use error::SweepError;
pub use keys::{edit_distance, nearest};
pub use merge::merge;
pub use pairing::pairing_order;
pub use plan::Plan;
pub use progress::Progress;
pub use rng::SplitMix64;
pub use row::Row;
pub use runner::{Control, Sweep, run};
pub use select::{parse_runs, ranges};
pub use spec::{
    CONSTRAINT_TOLERANCE, Design, Range, ScheduleSpec, Spec, TrajectorySubset, Values, parse_method,
};
pub use summary::Summary;
