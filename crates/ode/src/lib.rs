//! Adaptive integrators for `M(t, x) x' = f(t, x)`: explicit
//! Dormand–Prince 5(4) and 8(5,3) and Tsitouras 5(4), Radau IIA order 5,
//! the Rosenbrock method Rodas5P and variable-order BDF, with dense output, events, stop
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
//!   `mass_kind`/`mass`, optional exact `mass_jacobian` (`d(M v)/dx` for a
//!   state-dependent mass; finite differences otherwise), `enter_segment`
//!   (piecewise-constant inputs switch there). [`FnSystem`] adapts a closure, optionally with a constant mass.
//! * [`Options`] — [`Method`], `rtol`/`atol` ([`Tolerance`]: scalar or
//!   per component), `h0`, `h_max`, `max_steps`, `t_eval` (by dense output,
//!   never by shortening steps), `every_step`, `tstops`, `events`
//!   ([`Event`]: [`EventFunction`] + [`Direction`] + terminal flag), `norm_groups`
//!   (interleaved independent systems, each held to its own error norm: explicit methods).
//! * [`solve`]`(&mut sys, t0, t1, &x0, &options) -> Result<Solution, Failure>`,
//!   or [`Solver::new`]`(n)` then [`Solver::solve`] with the same arguments
//!   to reuse all buffers across a parameter sweep.
//! * [`Solution`] — `t`, flat row-major `x` (use [`Solution::state`]),
//!   `events` ([`EventRecord`]: index, t, x), [`Stats`] (`nfev`, `njev`,
//!   `nlu`, `naccept`, `nreject`) and [`Status`].
//! * [`Failure`] — the [`Error`] (`StepSizeTooSmall`, `TooManySteps`,
//!   `ConvergenceFailure`, `ErrorTestFailures`, `Stalled`,
//!   `NonFiniteDerivative { component, t }`,
//!   `SingularMatrix`, `BadInput`), the last accepted `t` and `x`, and the
//!   partial [`Solution`] up to there.
//!
//! # Driver semantics
//!
//! * The span from `t0` to `t1` is split at the `tstops` into segments. Before segment `k` starts, the
//!   solver calls `System::enter_segment(k, t_k)`, then restarts the method:
//!   fresh first derivative, initial step, Jacobian and controller memory.
//!   No step crosses a stop; the last step of a segment lands exactly on it
//!   and its final stage is evaluated at exactly the stop time.
//! * Backward integration (`t1 < t0`) runs the same methods on the
//!   time-reversed problem `M(-s, x) dx/ds = -f(-s, x)`, `s = -t`, and maps
//!   all times back: output times (and `t_eval`, which must be decreasing)
//!   run from `t0` down to `t1`, and an event [`Direction`] refers to the
//!   order in which the states are visited (`Rising`: from negative to
//!   non-negative as `t` decreases). Step sizes in errors are then negative.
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
//! | [`Method::Tsit5`] | explicit RK | 5(4) (4) | identity | Tsitouras (2011), DOPRI5's step control |
//! | [`Method::Dop853`] | explicit RK | 8(5,3) (7) | identity | Hairer's DOP853, three extra stages for dense output only when needed |
//! | [`Method::Radau5`] | implicit RK, collocation | 5 (3, the collocation polynomial) | constant or `M(t, x)`, may be singular | Hairer's RADAU5 |
//! | [`Method::Rodas5P`] | Rosenbrock, stiffly accurate | 5(4) (4) | constant, may be singular; `M(t, x)` nonsingular | Steinebach (2023) |
//! | [`Method::Bdf`] | multistep BDF/NDF | variable 1–5 (interpolating polynomial) | constant or `M(t, x)`, may be singular | SciPy's `BDF` |
//!
//! **Tolerances.** Every method accepts a step when the RMS of
//! `err_i / (atol_i + rtol_i |x_i|)` over its local error estimate is at
//! most 1, and by default ([`ToleranceMode::Local`]) `rtol`/`atol` are that
//! target as given, for every method, in Hairer's and SUNDIALS' sense: no
//! hidden factor. [`ToleranceMode::Hairer`] applies Hairer's RADAU5
//! transformation `rtol' = 0.1 rtol^(2/3)`; the explicit
//! [`ToleranceMode::TightenToScipyRadauDigits`] tightens each implicit
//! method's pair by a measured factor ([`ToleranceMode::factor_at`]) to
//! reproduce SciPy Radau's digits at its nominal tolerance.
//! Measured achieved global error over `rtol` with the default
//! (`tests/stiff_accuracy.rs`, HIRES, VDPOL, ROBER, OREGO, POLLU at rtol
//! 1e-4, 1e-6, 1e-8, the Test Set's mixed error): RADAU5 4e-4 to 3.6,
//! Rodas5P 0.01 to 1.1, BDF 0.04 to 135 (OREGO at 1e-8; BDF's local
//! errors accumulate over its many steps). On E5 (`tests/e5.rs`, atol
//! 1.7e-24, rtol 1e-4 to 1e-10) the end error is at most 0.67 atol for
//! RADAU5 and BDF, and 12 atol (rtol 1e-4), 5 atol (1e-6), 0.2 atol below
//! for Rodas5P. The work–precision table below was measured with the old
//! calibrated default (now [`ToleranceMode::TightenToScipyRadauDigits`]).
//!
//! **Badly scaled problems.** The implicit methods factor their iteration
//! matrices equilibrated by the error weights, `D^-1 (M/(h γ) - J) D` with
//! `D = diag(atol + rtol |x|)`, so that the elimination's round-off lands
//! on each component in proportion to its own tolerance: without it the
//! rounding of E5's 1e-3 components' increments swamped its 1e-22 ones
//! (Rodas5P ended a component 52 atol off, i.e. at zero, at every rtol).
//! A problem can still be ill-conditioned in the rounding of its right-hand
//! side: E5 conserves `y2 - y3 - y4`, and written with the expanded
//! `f3 = k1 y1 - k2 y2 y3 - k3 y1 y3 + k4 y4` instead of the Test Set's
//! `f3 = f2 - f4` its computed derivative breaks the invariant by
//! `eps k3 y1 y3`, enough to remove y2 or y3 by t = 1e13 in every method
//! (here and in SciPy); no local error estimate can see that.
//!
//! **Giving up.** A step's attempts end with [`Error::ErrorTestFailures`]
//! after 20 consecutive error-test failures, with
//! [`Error::ConvergenceFailure`] after 20 consecutive Newton failures, with
//! [`Error::StepSizeTooSmall`] below Hairer's floor `10 eps |t|`, and a run
//! ends with [`Error::Stalled`] after 1000 accepted steps in a row shorter
//! than `1e-12 |t|` (`tests/give_up.rs`: an oscillation needing 1e15 steps
//! is given up after 1000 steps, 2.6k to 16k right-hand sides, at most
//! 2.1 ms in a debug build). A chattering discontinuity near `t = 0` (where
//! the relative floors vanish) still runs until `max_steps`.

//! **RADAU5** follows Hairer's Fortran closely: simplified Newton on the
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
//! handled by integrating the explicit form `x' = M(t, x)^-1 f(t, x)`
//! (one LU of `M` per stage): a Rosenbrock method linearises the whole
//! residual, so its Jacobian is that of `M^-1 f`,
//! `M^-1 (df/dx - d(M v)/dx)` with `v = x'`, with `d(M v)/dx` from
//! [`System::mass_jacobian`] or finite differences of `M`; order 5 is kept
//! (measured in `tests/state_mass.rs`; without the term it falls to 3).
//! `M(t, x)` must be nonsingular (a singular `M(t0, x0)` is
//! [`Error::BadInput`]; use RADAU5 or BDF for singular `M(t, x)`).
//! Per step the small LU (below 17 unknowns) runs with the dimension fixed
//! at compile time, so factors and right-hand sides stay in registers,
//! and the dense-output combination of the stages is formed only when
//! interpolated.
//!
//! **BDF** is SciPy's `BDF` (NDF variant of Shampine & Reichelt, orders
//! 1–5, quasi-constant step with rescaled backward differences, order
//! change after `k + 1` equal steps, 4 simplified Newton iterations, the
//! Jacobian refreshed only on Newton failure), except that it corrects
//! with the nominal step its differences assume, not the rounded
//! `t_new - t` (see the work-precision notes below). The error scale of an
//! algebraic component (a zero column of a constant `M`) is floored at
//! `100 eps max|y|`, its round-off when the constraint cancels larger
//! terms (ROBER's `y3 = 1 - y1 - y2`), so a smaller `atol` cannot collapse
//! the step. A mass matrix enters as
//! `M - c J`; a state-dependent `M(t, x)` is evaluated at every Newton
//! iterate in the residual and frozen with the Jacobian in the iteration
//! matrix `M - c (J - d(M v)/dx)`, `v ≈ x'` (the residual's derivative).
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
//! `t = 321.8122`, VDPOL with ε = 1e-6 at `t = 2`, ROBER at `t = 1e11`,
//! OREGO at `t = 360`, POLLU, 20 species, at `t = 60`), run with
//! `atol = ratio * rtol`, ratio 1e-4 (HIRES), 1e-10 (ROBER), 1 (VDPOL,
//! OREGO, POLLU), exact Jacobians, the then-default calibrated mode (now
//! [`ToleranceMode::TightenToScipyRadauDigits`]), before the equilibrated
//! factorizations.
//! Measured in one session, side by side, on the project's 2-core Xeon VM
//! (`uptime` load average 1.4 at the start of the Rust run, 1.1 at the end
//! of the SciPy run), 2026-12-13: times by `cargo bench -p sinew-ode
//! --bench work_precision` (criterion, median of 10 samples), immediately
//! followed by SciPy 1.17.1 figures from `python3
//! crates/ode/benches/scipy_reference.py` (best of 3, exact Jacobians, same
//! tolerances). The last column is SciPy Radau's time divided by ours (the
//! target is at least 20). Single timings vary by 10–30% between runs on
//! this shared machine, SciPy's as much as ours.
//!
//! | problem | method | rtol | scd | steps | nfev | njev | nlu | time | SciPy Radau time / time |
//! |---|---|---|---|---|---|---|---|---|---|
//! | HIRES | Radau5 | 1e-6 | 7.95 | 340 | 2886 | 183 | 428 | 559 µs | 88 |
//! | HIRES | Radau5 | 1e-8 | 10.47 | 1083 | 8495 | 367 | 944 | 1.61 ms | 84 |
//! | HIRES | Rodas5P | 1e-6 | 10.11 | 1503 | 13550 | 1503 | 1506 | 1.54 ms | 32 |
//! | HIRES | Rodas5P | 1e-8 | 11.80 | 5304 | 47766 | 5304 | 5308 | 5.56 ms | 24 |
//! | HIRES | Bdf | 1e-6 | 8.67 | 1356 | 4152 | 48 | 280 | 1.07 ms | 46 |
//! | HIRES | Bdf | 1e-8 | 11.23 | 3999 | 9345 | 7 | 679 | 2.66 ms | 51 |
//! | HIRES | SciPy Radau | 1e-6 | 7.16 | | 1931 | 75 | 232 | 48.9 ms | |
//! | HIRES | SciPy Radau | 1e-8 | 9.30 | | 5329 | 174 | 426 | 135.9 ms | |
//! | HIRES | SciPy BDF | 1e-6 | 5.07 | | 911 | 25 | 85 | 36.8 ms | |
//! | HIRES | SciPy BDF | 1e-8 | 7.12 | | 1981 | 32 | 147 | 73.9 ms | |
//! | ROBER | Radau5 | 1e-6 | 10.42 | 905 | 6793 | 438 | 938 | 595 µs | 166 |
//! | ROBER | Radau5 | 1e-8 | 12.37 | 2876 | 21571 | 783 | 1812 | 1.9 ms | 163 |
//! | ROBER | Rodas5P | 1e-6 | 9.38 | 1276 | 11507 | 1276 | 1279 | 642 µs | 154 |
//! | ROBER | Rodas5P | 1e-8 | 11.33 | 4866 | 43929 | 4866 | 4885 | 2.61 ms | 118 |
//! | ROBER | Bdf | 1e-6 | 8.46 | 3532 | 11345 | 34 | 629 | 1.5 ms | 66 |
//! | ROBER | Bdf | 1e-8 | 10.88 | 10026 | 24274 | 11 | 1688 | 3.33 ms | 93 |
//! | ROBER | SciPy Radau | 1e-6 | 7.70 | | 4232 | 132 | 506 | 98.8 ms | |
//! | ROBER | SciPy Radau | 1e-8 | 10.22 | | 12817 | 357 | 974 | 309.3 ms | |
//! | ROBER | SciPy BDF | 1e-6 | 5.25 | | 2534 | 22 | 174 | 89.0 ms | |
//! | ROBER | SciPy BDF | 1e-8 | 6.89 | | 5348 | 26 | 320 | 182.0 ms | |
//! | VDPOL | Radau5 | 1e-6 | 9.87 | 1538 | 11892 | 528 | 2370 | 817 µs | 200 |
//! | VDPOL | Radau5 | 1e-8 | 12.15 | 4913 | 37038 | 959 | 7338 | 2.96 ms | 164 |
//! | VDPOL | Rodas5P | 1e-6 | 9.25 | 3667 | 33096 | 3667 | 3680 | 1.79 ms | 91 |
//! | VDPOL | Rodas5P | 1e-8 | 11.24 | 13334 | 120092 | 13334 | 13346 | 7.22 ms | 67 |
//! | VDPOL | Bdf | 1e-6 | 8.84 | 5876 | 18632 | 104 | 1100 | 2.33 ms | 70 |
//! | VDPOL | Bdf | 1e-8 | 11.47 | 17192 | 38425 | 17 | 2898 | 5.29 ms | 92 |
//! | VDPOL | SciPy Radau | 1e-6 | 8.52 | | 7336 | 207 | 602 | 163.5 ms | |
//! | VDPOL | SciPy Radau | 1e-8 | 10.98 | | 21934 | 523 | 1304 | 485.3 ms | |
//! | VDPOL | SciPy BDF | 1e-6 | 5.12 | | 3775 | 79 | 281 | 129.9 ms | |
//! | VDPOL | SciPy BDF | 1e-8 | 7.05 | | 8272 | 87 | 543 | 288.9 ms | |
//! | OREGO | Radau5 | 1e-6 | 8.48 | 1620 | 13176 | 822 | 2418 | 1.42 ms | 161 |
//! | OREGO | Radau5 | 1e-8 | 10.94 | 5157 | 39423 | 1366 | 6570 | 3.47 ms | 163 |
//! | OREGO | Rodas5P | 1e-6 | 9.63 | 4214 | 37956 | 4214 | 4218 | 2.38 ms | 96 |
//! | OREGO | Rodas5P | 1e-8 | 11.74 | 13585 | 122337 | 13585 | 13595 | 7.12 ms | 79 |
//! | OREGO | Bdf | 1e-6 | 7.47 | 6157 | 19127 | 183 | 1221 | 2.8 ms | 81 |
//! | OREGO | Bdf | 1e-8 | 9.96 | 18233 | 42256 | 44 | 3093 | 7.21 ms | 78 |
//! | OREGO | SciPy Radau | 1e-6 | 7.25 | | 8648 | 309 | 870 | 228.0 ms | |
//! | OREGO | SciPy Radau | 1e-8 | 9.81 | | 24260 | 681 | 1648 | 564.4 ms | |
//! | OREGO | SciPy BDF | 1e-6 | 4.14 | | 3947 | 123 | 338 | 142.6 ms | |
//! | OREGO | SciPy BDF | 1e-8 | 5.80 | | 8721 | 145 | 620 | 316.7 ms | |
//! | POLLU | Radau5 | 1e-6 | 7.67 | 41 | 322 | 26 | 70 | 612 µs | 64 |
//! | POLLU | Radau5 | 1e-8 | 11.25 | 118 | 852 | 32 | 100 | 951 µs | 92 |
//! | POLLU | Rodas5P | 1e-6 | 9.49 | 61 | 551 | 61 | 61 | 339 µs | 115 |
//! | POLLU | Rodas5P | 1e-8 | 11.87 | 173 | 1559 | 173 | 173 | 978 µs | 89 |
//! | POLLU | Bdf | 1e-6 | 9.02 | 263 | 643 | 7 | 59 | 534 µs | 73 |
//! | POLLU | Bdf | 1e-8 | 11.46 | 726 | 1489 | 3 | 132 | 1.27 ms | 69 |
//! | POLLU | SciPy Radau | 1e-6 | 7.30 | | 276 | 12 | 60 | 38.9 ms | |
//! | POLLU | SciPy Radau | 1e-8 | 9.48 | | 581 | 17 | 82 | 87.4 ms | |
//! | POLLU | SciPy BDF | 1e-6 | 5.96 | | 173 | 7 | 26 | 28.3 ms | |
//! | POLLU | SciPy BDF | 1e-8 | 7.71 | | 340 | 7 | 36 | 53.3 ms | |
//!
//! Against the issue's target (at equal rtol at least SciPy Radau's digits
//! in at most 1/20 of its time) all three stiff methods hold in all ten
//! cases. **RADAU5**: 0.37–2.7 digits above SciPy, 64–200x faster; its
//! factor `0.1` is set by POLLU at `1e-6` (34 steps at `0.3`, 0.9 digit
//! short). **Rodas5P**: its factor `1e-3` is set by VDPOL, where it leads
//! by 0.3–0.7 digit (elsewhere 1.1–3 digits above SciPy); 67–154x faster
//! except on HIRES (32x and 24x), where it takes 1503 and 5304 steps with
//! a Jacobian and an LU each. **BDF**: 0.15–2.0 digits above SciPy Radau
//! (the least on OREGO at `1e-8`), 46–93x faster, with the calibrated
//! `rtol' = 0.1 rtol^1.5` ([`ToleranceMode::factor_at`]).
//!
//! BDF had been 0.6–2.2 digits short, for a reason that is a property of
//! SciPy's code, not of the method: SciPy's `BDF` takes the step it
//! corrects with as `t_new - t`, while its differences assume the nominal
//! step `h`. At VDPOL's jumps (t = 0.807, steps near 1e-10) the two differ
//! by about 1e-6 relative, an error of that size in every step's increment
//! that no step reduction removes, and from an internal rtol of `1e-11` on
//! the step collapsed there (SciPy's BDF collapses at the same place).
//! Correcting with the nominal step, as CVODE does, removed it: with
//! [`ToleranceMode::Local`] BDF now completes HIRES, ROBER and VDPOL down
//! to rtol `1e-14`. Scored at rtol `1e-8` ... `1e-14` (one decade apart;
//! `cargo run --release -p sinew-ode --example tolerance_scan`):
//! HIRES 7.32, 7.89, 8.67, 9.69, 10.49, 11.41, 12.02; ROBER 6.90, 7.69,
//! 8.46, 9.26, 10.00, 10.88, 11.62; VDPOL 7.14, 7.81, 8.84, 9.64, 10.60,
//! 11.45, 12.24 (before the correction VDPOL failed from `1e-11` on). A
//! multistep method without local extrapolation gains about 0.8 digit per
//! decade of its tolerance and SciPy's Radau about 1.2 per decade, hence
//! the power law rather than a fixed factor. SciPy's times are dominated
//! by Python overhead per evaluation. For our models (stiff, 10–200
//! states, exact Jacobians from the JIT) RADAU5 serves best: fewest steps
//! per digit, with Jacobian and LU reuse; BDF needs the fewest Jacobians
//! (7–104 here) and LUs per step, which pays when they are expensive.
//!
//! With [`ToleranceMode::Hairer`] RADAU5 reproduces Hairer's code (fewer
//! digits at tight rtol: HIRES 7.52 at 1e-8); with [`ToleranceMode::Local`]
//! Rodas5P scores 6.73/9.11 (HIRES), 6.61/8.43 (ROBER), 6.47/8.25 (VDPOL)
//! at 1e-6/1e-8, below SciPy's Radau.
//!
//! The acceptance tests (`tests/stiff_accuracy.rs`,
//! `tests/explicit_accuracy.rs`) assert these digits minus stated margins,
//! and that RADAU5 and Rodas5P reach SciPy Radau's digits (committed in
//! `tests/data/scipy_radau_scd.csv` by `scipy_reference.py --write-scd`);
//! `tests/convergence.rs` measures the orders (DOPRI5, Tsit5, DOP853,
//! RADAU5, Rodas5P: 5, 5, 8, 5, 5 under fixed step halving; dense output
//! at least 4, 4, 7, 4, 4) and tolerance proportionality for all six
//! methods (BDF, being variable-order, has no fixed-step order to measure);
//! Tsit5's tableau is checked against the order conditions in its module's
//! unit tests;
//! `tests/state_mass.rs` checks a state-dependent mass against a known
//! solution (RADAU5, Rodas5P, BDF; exact and finite-difference
//! `d(M v)/dx`; Rodas5P's order 5 with it);
//! `tests/backward.rs` covers backward integration for every method and
//! `tests/allocation.rs` counts heap allocations (with dhat) to show that
//! none happens per step.
#![forbid(unsafe_code)]
// Numeric kernels index several arrays in lockstep; explicit ranges read clearer.
#![allow(clippy::needless_range_loop)]

mod bdf;
mod control;
mod dop853;
mod dopri5;
mod driver;
mod erk;
mod error;
mod events;
mod jacobian;
mod linalg;
mod mass;
mod options;
mod radau5;
mod reverse;
mod rk54;
mod rodas;
mod solution;
mod stepper;
mod system;
mod tsit5;

pub use driver::{Solver, solve};
pub use error::{Error, Failure};
pub use linalg::Lu;
pub use options::{Direction, Event, EventFunction, Method, Options, Tolerance, ToleranceMode};
pub use solution::{EventRecord, Solution, Stats, Status};
pub use system::{FnSystem, MassKind, System};
