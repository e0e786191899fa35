//! Why an integration went non-finite: the first operation that turned finite arguments into NaN or
//! ±∞ (`sqrt` or `log` of a negative, `log(0)`, `asin(1.2)`, `1/0`, overflow, …), found with the
//! symbolic interpreter.
//!
//! The integrator only sees that component `i` of `ẋ = M⁻¹F` is not finite. [`diagnose`] evaluates
//! every node of `M` and `F` (then of the outputs) at the failing `(t, x, r, p)` in topological
//! order, children first, and reports the first node whose value is not finite although all its
//! arguments are: that node is where the NaN or infinity was born, every later one only propagates
//! it. [`locate_nonfinite`] finds the failing point itself by repeating the integration with a
//! recorder around the right-hand side (the integrator's failure report holds only the last
//! *accepted* state, at which the derivative was still finite); [`explain_failure`] does both.
//!
//! ```no_run
//! # fn main() -> Result<(), sinew::Error> {
//! let model = sinew::import::load_model("model.json")?;
//! let compiled = sinew::CompiledModel::new(&model)?;
//! let scenario = sinew::Scenario::span(0.0, 1.0);
//! let opts = sinew::SimOptions::default();
//! if let Err(sinew::Error::Integration { .. }) = sinew::simulate(&compiled, &scenario, &opts) {
//!     if let Some(d) = sinew::explain_failure(&model, &compiled, &scenario, &opts)? {
//!         eprintln!("{d}"); // sqrt(-0.0003) = NaN in forcing[1] at t = 0.5003: sqrt(-1/2 + x(t))
//!     }
//! }
//! # Ok(()) }
//! ```

use std::fmt::{self, Write as _};

use sinew_ode::{Options, Solver, System};
use sinew_sym::{Arena, Expr, Node, Number};

use crate::compile::CompiledModel;
use crate::error::Error;
use crate::model::OdeModel;
use crate::scenario::{InputSchedule, Scenario};
use crate::simulate::{ModelSystem, SimOptions};

/// Longest expression text kept in a [`Diagnosis`], in characters.
pub const MAX_EXPRESSION_CHARS: usize = 160;

/// Where a non-finite value was born.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnosis {
    /// The operation: `sqrt`, `log`, `asin`, …, `division` (`1/x`), `pow`, `add`, `mul` (overflow),
    /// `atan2`, `min`, `max`, `constant` (a NaN or ±∞ literal in the model), or `state`, `input`,
    /// `parameter`, `time` when the value given for that atom is itself not finite.
    pub function: String,
    /// The (finite) argument values of the operation; for an atom, its name is in `expression`
    /// and this is empty.
    pub arguments: Vec<f64>,
    /// The non-finite result.
    pub value: f64,
    /// The first equation fed by the operation, preferring one whose value is itself not finite:
    /// `mass_matrix[i][j]`, `forcing[i]` or `outputs.<name>`.
    pub equation: String,
    /// The operation printed, cut to [`MAX_EXPRESSION_CHARS`] characters (`…` marks a cut).
    pub expression: String,
    /// Time of the evaluation.
    pub t: f64,
    /// State of the evaluation.
    pub x: Vec<f64>,
}

/// A number as messages print it: the shortest text that reads back exactly, in `{:e}` form
/// from `1e16` up and below `1e-5` (`1e308`, not 309 digits; `1e-8`, not `0.00000001`).
pub fn number(x: f64) -> String {
    let a = x.abs();
    if x.is_finite() && x != 0.0 && !(1e-5..1e16).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// A vector of numbers as messages print it: `[a, b, …]`, each as [`number`] writes it.
pub fn numbers(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|&x| number(x)).collect();
    format!("[{}]", items.join(", "))
}

impl fmt::Display for Diagnosis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (value, t) = (number(self.value), number(self.t));
        match self.function.as_str() {
            "state" | "input" | "parameter" | "time" => write!(
                f,
                "{} `{}` is {value} in {} at t = {t}",
                self.function, self.expression, self.equation
            ),
            "constant" => write!(
                f,
                "the model constant {value} in {} at t = {t}",
                self.equation
            ),
            "division" => write!(
                f,
                "division by {} = {value} in {} at t = {t}: {}",
                number(self.arguments.first().copied().unwrap_or(f64::NAN)),
                self.equation,
                self.expression
            ),
            name => {
                let args: Vec<String> = self.arguments.iter().map(|&a| number(a)).collect();
                write!(
                    f,
                    "{name}({}) = {value} in {} at t = {t}: {}",
                    args.join(", "),
                    self.equation,
                    self.expression
                )
            }
        }
    }
}

/// The atoms' values and kinds at one point.
struct Point<'a> {
    model: &'a OdeModel,
    t: f64,
    x: &'a [f64],
}

impl Point<'_> {
    /// `state`, `input`, `parameter` or `time` for an atom of the model.
    fn kind(&self, e: Expr) -> &'static str {
        let m = self.model;
        if e == m.time {
            "time"
        } else if m.states.contains(&e) {
            "state"
        } else if m.inputs.contains(&e) {
            "input"
        } else {
            "parameter"
        }
    }
}

/// The operation at a node, with its arguments; `None` for a node that cannot create a
/// non-finite value from finite arguments (a `Select` only passes one on).
fn operation(a: &Arena, node: &Node) -> Option<(String, Vec<Expr>)> {
    Some(match node {
        Node::Add(xs) => ("add".into(), xs.to_vec()),
        Node::Mul(xs) => ("mul".into(), xs.to_vec()),
        Node::Pow(b, x) => match a.as_number(*x) {
            // Square roots and reciprocals have one argument, the base.
            Some(Number::Rational(1, 2)) => ("sqrt".into(), vec![*b]),
            Some(Number::Rational(-1, 2)) => ("1/sqrt".into(), vec![*b]),
            Some(Number::Rational(-1, 1)) => ("division".into(), vec![*b]),
            _ => ("pow".into(), vec![*b, *x]),
        },
        Node::Func(f, x) => (f.name().into(), vec![*x]),
        Node::Func2(f, x, y) => (f.name().into(), vec![*x, *y]),
        Node::Num(_) | Node::Symbol(_) | Node::Time | Node::Dynamic(..) | Node::Select { .. } => {
            return None;
        }
    })
}

/// `e` printed, cut after [`MAX_EXPRESSION_CHARS`] characters. The printer stops at the cut (the
/// writer refuses further text), so a huge shared subexpression costs nothing.
fn truncated(a: &Arena, e: Expr) -> String {
    struct Cut {
        out: String,
        chars: usize,
        cut: bool,
    }
    impl fmt::Write for Cut {
        fn write_str(&mut self, s: &str) -> fmt::Result {
            for c in s.chars() {
                if self.chars == MAX_EXPRESSION_CHARS {
                    self.cut = true;
                    return Err(fmt::Error);
                }
                self.out.push(c);
                self.chars += 1;
            }
            Ok(())
        }
    }
    let mut w = Cut {
        out: String::new(),
        chars: 0,
        cut: false,
    };
    let _ = write!(w, "{}", a.display(e));
    if w.cut {
        w.out.push('…');
    }
    w.out
}

/// The model's equations that [`diagnose`] searches, in order: `M` row-major, `F`, then the outputs.
fn equations(model: &OdeModel) -> Vec<(String, Expr)> {
    let mut out = Vec::new();
    for (i, row) in model.mass_matrix.iter().enumerate() {
        for (j, &e) in row.iter().enumerate() {
            out.push((format!("mass_matrix[{i}][{j}]"), e));
        }
    }
    for (i, &e) in model.forcing.iter().enumerate() {
        out.push((format!("forcing[{i}]"), e));
    }
    for (name, e) in &model.outputs {
        out.push((format!("outputs.{name}"), *e));
    }
    out
}

/// The first node of `M`, `F` and then the outputs that is not finite at `(t, x, r, p)` although
/// its arguments are, and the equation it feeds. `None` if every value is finite.
///
/// `M` and `F` are searched before the outputs (they are what the integrator evaluates), and
/// within them nodes are taken in topological order (children first), so the node reported is the
/// origin of the non-finite value, not a place it merely propagated to.
///
/// # Errors
/// [`Error::Import`] if `x`, `r` or `p` has the wrong length; [`Error::Sym`] if the model uses an
/// atom it does not declare.
pub fn diagnose(
    model: &OdeModel,
    t: f64,
    x: &[f64],
    r: &[f64],
    p: &[f64],
) -> Result<Option<Diagnosis>, Error> {
    let binding = model.atom_values(t, x, r, p)?;
    let a = &model.arena;
    let eqs = equations(model);
    let n_dynamics = model.n_states() * (model.n_states() + 1);
    let point = Point { model, t, x };
    for group in [&eqs[..n_dynamics], &eqs[n_dynamics..]] {
        let roots: Vec<Expr> = group.iter().map(|(_, e)| *e).collect();
        let order = a.reachable(&roots);
        let values = a.eval_many(&order, |atom| binding.get(&atom).copied())?;
        let value = |e: Expr| values[order.binary_search(&e).expect("reachable")];
        for (k, &e) in order.iter().enumerate() {
            if values[k].is_finite() {
                continue;
            }
            let node = a.node(e);
            let (function, arguments) = match operation(a, &node) {
                Some((name, args)) => {
                    let args: Vec<f64> = args.into_iter().map(value).collect();
                    if !args.iter().all(|v| v.is_finite()) {
                        continue;
                    }
                    (name, args)
                }
                None if node.is_atom() => (point.kind(e).to_owned(), Vec::new()),
                None if matches!(node, Node::Num(_)) => ("constant".to_owned(), Vec::new()),
                None => continue,
            };
            return Ok(Some(Diagnosis {
                function,
                arguments,
                value: values[k],
                equation: feeding(a, group, e, &value),
                expression: truncated(a, e),
                t: point.t,
                x: point.x.to_vec(),
            }));
        }
    }
    Ok(None)
}

/// The first equation of `group` that depends on `e`, preferring one whose value is not finite.
fn feeding(a: &Arena, group: &[(String, Expr)], e: Expr, value: &dyn Fn(Expr) -> f64) -> String {
    let uses = |root: Expr| a.reachable(&[root]).binary_search(&e).is_ok();
    group
        .iter()
        .find(|(_, root)| !value(*root).is_finite() && uses(*root))
        .or_else(|| group.iter().find(|(_, root)| uses(*root)))
        .map_or_else(String::new, |(name, _)| name.clone())
}

/// The first point at which the compiled right-hand side (or its Jacobian) was not finite.
#[derive(Debug, Clone, PartialEq)]
pub struct FailingPoint {
    /// Time of the evaluation.
    pub t: f64,
    /// State of the evaluation (a trial stage, not necessarily an accepted step).
    pub x: Vec<f64>,
    /// Inputs in force.
    pub r: Vec<f64>,
    /// Parameters of the run.
    pub p: Vec<f64>,
}

/// Records the first evaluation with a non-finite result.
struct Recorder<'a> {
    inner: ModelSystem<'a>,
    schedule: InputSchedule,
    first: Option<(f64, Vec<f64>)>,
}

impl Recorder<'_> {
    fn note(&mut self, t: f64, x: &[f64], values: &[f64]) {
        if self.first.is_none() && values.iter().any(|v| !v.is_finite()) {
            self.first = Some((t, x.to_vec()));
        }
    }
}

impl System for Recorder<'_> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }

    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.inner.rhs(t, x, dx);
        self.note(t, x, dx);
    }

    fn jacobian(&mut self, t: f64, x: &[f64], jac: &mut [f64]) -> bool {
        let has = self.inner.jacobian(t, x, jac);
        if has {
            self.note(t, x, jac);
        }
        has
    }

    fn enter_segment(&mut self, index: usize, t: f64) {
        self.inner.enter_segment(index, t);
    }
}

/// Repeats the integration of `scenario` (defaults as in [`simulate`](crate::simulate())) with a
/// recorder around the right-hand side and returns the first point where it was not finite, or
/// `None` if the run never met one. The integrator is deterministic, so the repeated run takes
/// the same steps as the failed one.
///
/// # Errors
/// The scenario's own errors, as [`simulate`](crate::simulate()) reports them.
pub fn locate_nonfinite(
    model: &CompiledModel,
    scenario: &Scenario,
    opts: &SimOptions,
) -> Result<Option<FailingPoint>, Error> {
    let zero = crate::simulate::zero_schedule(model);
    let mut rs = crate::simulate::resolve(model, scenario, &zero, opts)?;
    let mut constraints = model.constraint_residuals.as_ref().map(|k| k.evaluator());
    crate::simulate::initial_state(
        model,
        constraints.as_mut(),
        &mut rs,
        scenario.make_consistent,
        opts.constraint_tol,
    )?;
    let (t0, t1) = (rs.t0, rs.t1);
    let (x0, p, schedule) = (rs.x0.to_vec(), rs.p.to_vec(), rs.schedule.clone());
    let mut options = Options::default();
    crate::simulate::set_run_options(&mut options, opts, &[&schedule], t0, t1, rs.t_eval);
    let mut rec = Recorder {
        inner: ModelSystem::new(model, &p, schedule.clone()),
        schedule,
        first: None,
    };
    let mut solver = Solver::new(model.n_states());
    // Only the recorded point matters; the run's own outcome was already reported by `simulate`.
    let _ = solver.solve(&mut rec, t0, t1, &x0, &options);
    Ok(rec.first.map(|(t, x)| FailingPoint {
        r: rec.schedule.value_at(t).to_vec(),
        t,
        x,
        p,
    }))
}

/// [`locate_nonfinite`] then [`diagnose`] there: why a failed simulation of `scenario` went
/// non-finite, or `None` if no non-finite value is found (a failure of another kind).
///
/// # Errors
/// As [`locate_nonfinite`] and [`diagnose`].
pub fn explain_failure(
    model: &OdeModel,
    compiled: &CompiledModel,
    scenario: &Scenario,
    opts: &SimOptions,
) -> Result<Option<Diagnosis>, Error> {
    match locate_nonfinite(compiled, scenario, opts)? {
        Some(fp) => diagnose(model, fp.t, &fp.x, &fp.r, &fp.p),
        None => Ok(None),
    }
}
