//! Adaptive integrators for `M(t, x) x' = f(t, x)`: explicit
//! Dormand–Prince 5(4) and 8(5,3), Radau IIA order 5, the Rosenbrock
//! method Rodas5P and variable-order BDF, with dense output, events, stop
//! times and index-1 DAEs.
//!
//! The crate knows nothing symbolic: it integrates anything implementing
//! [`System`] (see [`FnSystem`] for closures).
//!
//! ```
//! use sinew_ode::{solve, Direction, Event, FnSystem, Method, Options, Status};
//! // A falling ball, stopped when it hits the ground.
//! let mut ball = FnSystem::new(2, |_t, x: &[f64], dx: &mut [f64]| {
//!     dx[0] = x[1];
//!     dx[1] = -9.81;
//! });
//! let o = Options::new(Method::Dopri5)
//!     .rtol(1e-8)
//!     .event(Event::new(|_t: f64, x: &[f64]| x[0]).direction(Direction::Falling).terminal(true));
//! let sol = solve(&mut ball, 0.0, 10.0, &[10.0, 0.0], &o).unwrap();
//! assert_eq!(sol.status, Status::Terminated { event: 0 });
//! assert!((sol.events[0].t - (20.0f64 / 9.81).sqrt()).abs() < 1e-9);
//! ```
//!
//! # Public API
//!
//! * [`System`] — `dim`, `rhs`, optional exact `jacobian` (row-major),
//!   `mass_kind`/`mass`, `enter_segment` (piecewise-constant inputs switch
//!   there). [`FnSystem`] adapts a closure, optionally with a constant mass.
//! * [`Options`] — [`Method`], `rtol`/`atol` ([`Tolerance`]: scalar or
//!   per component), `h0`, `h_max`, `max_steps`, `t_eval` (by dense output,
//!   never by shortening steps), `every_step`, `tstops`, `events`
//!   ([`Event`]: [`EventFunction`] + [`Direction`] + terminal flag).
//! * [`solve`]`(&mut sys, t0, t1, &x0, &options) -> Result<Solution, Failure>`,
//!   or [`Solver::new`]`(n)` then [`Solver::solve`] with the same arguments
//!   to reuse all buffers across a parameter sweep.
//! * [`Solution`] — `t`, flat row-major `x` (use [`Solution::state`]),
//!   `events` ([`EventRecord`]: index, t, x), [`Stats`] (`nfev`, `njev`,
//!   `nlu`, `naccept`, `nreject`) and [`Status`].
//! * [`Failure`] — the [`Error`] (`StepSizeTooSmall`, `TooManySteps`,
//!   `ConvergenceFailure`, `NonFiniteDerivative { component, t }`,
//!   `SingularMatrix`, `BadInput`), the last accepted `t` and `x`, and the
//!   partial [`Solution`] up to there.
//!
//! # Driver semantics
//!
//! * The span `[t0, t1]` (`t0 < t1`; backward integration is not supported)
//!   is split at the `tstops` into segments. Before segment `k` starts, the
//!   solver calls `System::enter_segment(k, t_k)`, then restarts the method:
//!   fresh first derivative, initial step, Jacobian and controller memory.
//!   No step crosses a stop; the last step of a segment lands exactly on it
//!   and its final stage is evaluated at exactly the stop time.
//! * Without `t_eval`, every accepted step is output (and `t0`). With
//!   `t_eval`, only those times are output, by the method's dense output,
//!   unless `every_step` is also set (then both, merged in time order).
//! * Events: after each accepted step every root function is evaluated at
//!   the step end; a sign change matching its [`Direction`] is located on
//!   the dense output by the Illinois method to a few ulps. Roots inside a
//!   step are reported in time order; a terminal one ends the integration
//!   there (the output's last point is the root). A root function that
//!   changes sign twice within one step is missed.
//! * Derivatives are checked after every evaluation. A non-finite value
//!   inside a trial step is treated as a rejection (the step is cut); if the
//!   step size collapses while that persists, [`Error::NonFiniteDerivative`]
//!   names the first offending component. Step attempts (accepted plus
//!   rejected) are limited by `max_steps`.
//!
//! # Methods
//!
//! | method | kind | order (dense) | mass matrix | notes |
//! |---|---|---|---|---|
//! | [`Method::Dopri5`] | explicit RK | 5(4) (4) | identity | Hairer's DOPRI5: `hinit`, PI control β = 0.04 |
//! | [`Method::Dop853`] | explicit RK | 8(5,3) (7) | identity | Hairer's DOP853, three extra stages for dense output only when needed |
//! | [`Method::Radau5`] | implicit RK, collocation | 5 (3, the collocation polynomial) | constant or `M(t, x)`, may be singular | Hairer's RADAU5 |
//! | [`Method::Rodas5P`] | Rosenbrock, stiffly accurate | 5(4) (4) | constant, may be singular | Steinebach (2023) |
//! | [`Method::Bdf`] | multistep BDF/NDF | variable 1–5 (interpolating polynomial) | constant, may be singular | SciPy's `BDF` |
//!
//! **RADAU5** follows Hairer's Fortran closely: Hairer's tolerance
//! transformation (`rtol' = 0.1 rtol^(2/3)`), simplified Newton on the
//! system transformed by `T^-1 A^-1 T = diag(γ, [[α, -β], [β, α]])` with one
//! real and one complex `n x n` LU, at most 7 iterations, convergence
//! monitored by the contraction estimate θ with early divergence detection,
//! Newton starting values extrapolated from the last collocation
//! polynomial, the Jacobian reused while θ ≤ 0.001 and the LU kept when
//! `1 ≤ h_new/h ≤ 1.2`, Hairer's ESTRAD error estimate (with the extra
//! evaluation after a rejection), and Gustafsson's predictive controller.
//! For a state-dependent mass the Newton residual uses `M(Y_i)` at every
//! stage (the iteration matrix freezes `M` at the step start).
//!
//! **Rodas5P** recomputes the Jacobian at every accepted step and `df/dt` by
//! one forward difference; step control is Hairer's RODAS controller with
//! Gustafsson's predictor (exponent 1/5). A state-dependent mass matrix is
//! refused with [`Error::BadInput`] (it would need `d(M v)/dx` in `W`).
//!
//! **BDF** is SciPy's `BDF` (NDF variant of Shampine & Reichelt, orders
//! 1–5, quasi-constant step with rescaled backward differences, order
//! change after `k + 1` equal steps, 4 simplified Newton iterations, the
//! Jacobian refreshed only on Newton failure). A constant mass enters as
//! `M - c J`; a state-dependent one is refused.
//!
//! Jacobians not provided by the system are formed by forward differences
//! with Hairer's increment `sqrt(eps max(1e-5, |x_j|))`. Badly scaled
//! problems (components far below 1e-5, such as ROBER's `y2 ~ 1e-13`)
//! should supply an exact Jacobian, especially for Rodas5P.
//!
//! **Linear algebra.** Iteration matrices (real `n x n`, and RADAU5's
//! complex `n x n`) are factored in place with partial pivoting in buffers
//! allocated once per [`Solver`]: below 64 unknowns by this crate's own
//! small LU (measured as fast as faer's there), from 64 on by faer 0.24's
//! blocked `lu_in_place` / `solve_in_place` (2.2x faster at n = 120, 3.4x
//! at n = 240 on the project machine), with faer's matrices, permutations
//! and scratch also allocated once. faer does not report a zero pivot, so
//! the diagonal of `U` is checked by this crate in both cases. A zero (or
//! non-finite) pivot halves the step; five in a row give
//! [`Error::SingularMatrix`].
//!
//! # Accuracy and work–precision
//!
//! Scores are the Test Set for IVP Solvers' (Mazzia & Magherini, Bari)
//! significant correct digits of the mixed error,
//! `scd = -log10( max_i |y_i - ref_i| / (atol/rtol + |ref_i|) )`, against
//! the reference end values of the Test Set's `solut` routines (HIRES at
//! `t = 321.8122`, VDPOL with ε = 1e-6 at `t = 2`, ROBER at `t = 1e11`),
//! run with `atol = ratio * rtol`, ratio 1e-4 (HIRES), 1 (VDPOL), 1e-10
//! (ROBER), exact Jacobians. Times: `cargo bench -p sinew-ode --bench
//! work_precision` (criterion, median) on the project's 2-core Xeon VM; SciPy
//! 1.17.1 figures from `python3 crates/ode/benches/scipy_reference.py` on
//! the same machine (best of 3, exact Jacobians, same tolerances).
//!
//! | problem | method | rtol | scd | steps | nfev | njev | nlu | time |
//! |---|---|---|---|---|---|---|---|---|
//! | HIRES | Radau5 | 1e-6 | 6.47 | 115 | 1134 | 72 | 210 | 0.55 ms |
//! | HIRES | Radau5 | 1e-8 | 7.52 | 233 | 2038 | 134 | 328 | 0.69 ms |
//! | HIRES | Rodas5P | 1e-6 | 6.73 | 210 | 1899 | 210 | 211 | 0.80 ms |
//! | HIRES | Rodas5P | 1e-8 | 9.11 | 784 | 7086 | 784 | 788 | 3.6 ms |
//! | HIRES | Bdf | 1e-6 | 5.08 | 320 | 912 | 26 | 107 | 0.72 ms |
//! | HIRES | Bdf | 1e-8 | 7.32 | 663 | 1962 | 32 | 174 | 1.31 ms |
//! | HIRES | SciPy Radau | 1e-6 | 7.16 | | 1931 | 75 | 232 | 91 ms |
//! | HIRES | SciPy Radau | 1e-8 | 9.30 | | 5329 | 174 | 426 | 374 ms |
//! | HIRES | SciPy BDF | 1e-6 | 5.07 | | 911 | 25 | 85 | 103 ms |
//! | HIRES | SciPy BDF | 1e-8 | 7.12 | | 1981 | 32 | 147 | 130 ms |
//! | ROBER | Radau5 | 1e-6 | 7.72 | 302 | 2239 | 277 | 592 | 0.54 ms |
//! | ROBER | Radau5 | 1e-8 | 9.57 | 623 | 4666 | 377 | 804 | 1.14 ms |
//! | ROBER | Rodas5P | 1e-6 | 6.61 | 288 | 2608 | 288 | 290 | 0.51 ms |
//! | ROBER | Rodas5P | 1e-8 | 8.43 | 726 | 6557 | 726 | 729 | 1.22 ms |
//! | ROBER | Bdf | 1e-6 | 5.25 | 888 | 2543 | 18 | 228 | 0.85 ms |
//! | ROBER | Bdf | 1e-8 | 6.90 | 1737 | 5370 | 25 | 374 | 1.77 ms |
//! | ROBER | SciPy Radau | 1e-6 | 7.70 | | 4232 | 132 | 506 | 213 ms |
//! | ROBER | SciPy Radau | 1e-8 | 10.22 | | 12817 | 357 | 974 | 504 ms |
//! | ROBER | SciPy BDF | 1e-6 | 5.25 | | 2534 | 22 | 174 | 169 ms |
//! | ROBER | SciPy BDF | 1e-8 | 6.89 | | 5348 | 26 | 320 | 301 ms |
//! | VDPOL | Radau5 | 1e-6 | 6.76 | 485 | 3938 | 303 | 812 | 0.67 ms |
//! | VDPOL | Radau5 | 1e-8 | 9.00 | 1044 | 8244 | 479 | 1692 | 1.17 ms |
//! | VDPOL | Rodas5P | 1e-6 | 6.47 | 619 | 5671 | 619 | 633 | 1.05 ms |
//! | VDPOL | Rodas5P | 1e-8 | 8.25 | 1985 | 17965 | 1985 | 1999 | 3.58 ms |
//! | VDPOL | Bdf | 1e-6 | 5.00 | 1201 | 3760 | 63 | 318 | 1.08 ms |
//! | VDPOL | Bdf | 1e-8 | 7.15 | 2683 | 8350 | 87 | 572 | 2.69 ms |
//! | VDPOL | SciPy Radau | 1e-6 | 8.52 | | 7336 | 207 | 602 | 314 ms |
//! | VDPOL | SciPy Radau | 1e-8 | 10.98 | | 21934 | 523 | 1304 | 796 ms |
//! | VDPOL | SciPy BDF | 1e-6 | 5.12 | | 3775 | 79 | 281 | 214 ms |
//! | VDPOL | SciPy BDF | 1e-8 | 7.05 | | 8272 | 87 | 543 | 561 ms |
//!
//! SciPy's Radau reaches more digits per rtol because it applies rtol
//! directly where RADAU5 transforms it to `0.1 rtol^(2/3)` (looser at tight
//! tolerances); compare at equal digits, not equal rtol. SciPy's times are
//! dominated by Python overhead per evaluation. [`Method::Bdf`] follows
//! SciPy's BDF step for step: same digits and function counts within 1%.
//!
//! The acceptance tests (`tests/stiff_accuracy.rs`,
//! `tests/explicit_accuracy.rs`) assert these digits minus stated margins;
//! `tests/convergence.rs` measures the orders (DOPRI5, DOP853, RADAU5,
//! Rodas5P: 5, 8, 5, 5 under fixed step halving; dense output at least
//! 4, 7, 4, 4) and tolerance proportionality for all five methods.
#![forbid(unsafe_code)]
// Numeric kernels index several arrays in lockstep; explicit ranges read clearer.
#![allow(clippy::needless_range_loop)]

mod bdf;
mod control;
mod dop853;
mod dopri5;
mod driver;
mod error;
mod events;
mod jacobian;
mod linalg;
mod mass;
mod options;
mod radau5;
mod rodas;
mod solution;
mod stepper;
mod system;

pub use driver::{Solver, solve};
pub use error::{Error, Failure};
pub use options::{Direction, Event, EventFunction, Method, Options, Tolerance};
pub use solution::{EventRecord, Solution, Stats, Status};
pub use system::{FnSystem, MassKind, System};
