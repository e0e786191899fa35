//! The extension module `sinew._sinew` of the `sinew` Python package: a compiled model, its
//! simulation with NumPy results, its right-hand side and Jacobian as Python callables, and the
//! builder that turns the expression tape of `sinew.from_sympy` into the Rust arena.
//!
//! Everything user-facing (argument checks by name, `Solution`, `IntegrationError`, pickling) is
//! in the pure-Python package (`crates/py/python/sinew/`); this module takes positional vectors
//! already checked there and checks them again (a wrong length is a `ValueError`, never a panic).
//! Long calls (compiling, simulating) release the GIL.

mod tape;

use std::sync::{Arc, Mutex};

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyList;
use sinew::jit::Evaluator;
use sinew::linsolve::MassSolver;
use sinew::ode::{Method, System};
use sinew::{CompiledModel, InitOptions, InputSchedule, ModelSystem, Scenario, SimOptions};

pyo3::create_exception!(
    _sinew,
    SinewError,
    PyException,
    "Base class of Sinew's errors (compiling, initial states, integration)."
);

/// A facade error as a Python exception: bad vectors and scenarios are `ValueError`, the rest
/// `SinewError`.
fn py_err(e: sinew::Error) -> PyErr {
    match e {
        sinew::Error::Shape { .. } | sinew::Error::Scenario(_) | sinew::Error::Import(_) => {
            PyValueError::new_err(e.to_string())
        }
        e => SinewError::new_err(e.to_string()),
    }
}

/// A model compiled to native kernels (immutable, shared by every thread).
#[pyclass(frozen, module = "sinew._sinew", name = "CompiledModel")]
struct PyCompiled {
    model: Arc<CompiledModel>,
    name: String,
}

fn compile(py: Python<'_>, model: sinew::OdeModel) -> PyResult<PyCompiled> {
    let name = model.name.clone();
    let compiled = py.detach(move || CompiledModel::new(&model));
    Ok(PyCompiled {
        model: Arc::new(compiled.map_err(py_err)?),
        name,
    })
}

/// A length check with a message naming the vector.
fn check_len(what: &str, v: &[f64], n: usize) -> PyResult<()> {
    if v.len() == n {
        Ok(())
    } else {
        Err(PyValueError::new_err(format!(
            "{what} has {} entries, expected {n}",
            v.len()
        )))
    }
}

/// The method called `name` (Sinew's names, any case).
fn method(name: &str) -> PyResult<Method> {
    Method::from_name(name).ok_or_else(|| {
        let known: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
        PyValueError::new_err(format!(
            "unknown method `{name}`: expected one of {}",
            known.join(", ")
        ))
    })
}

/// A validated schedule from its breaks and values (`values` empty: all inputs zero).
fn schedule(
    model: &CompiledModel,
    breaks: Vec<f64>,
    values: Vec<Vec<f64>>,
) -> PyResult<InputSchedule> {
    if values.is_empty() {
        return Ok(InputSchedule::constant(vec![0.0; model.n_inputs()]));
    }
    let s = InputSchedule::piecewise_constant(breaks, values);
    s.validate(&model.input_names)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(s)
}

/// What a simulation hands back to Python: `(t, y, outputs, stats, failure, integrate_s)`.
type SimResult<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray2<f64>>,
    Vec<(String, Bound<'py, PyArray1<f64>>)>,
    (usize, usize, usize, usize, usize),
    Option<String>,
    f64,
);

#[pymethods]
impl PyCompiled {
    /// Reads a `sympy-ode/1` document and compiles it.
    #[staticmethod]
    fn from_json(py: Python<'_>, text: &str) -> PyResult<PyCompiled> {
        let model =
            sinew::import::parse_model(text).map_err(|e| PyValueError::new_err(e.to_string()))?;
        compile(py, model)
    }

    /// The tutorial's arm-and-lever model, derived natively, compiled.
    #[staticmethod]
    fn arm_lever(py: Python<'_>) -> PyResult<PyCompiled> {
        let (model, _) = py.detach(sinew::tutorial::arm_lever).map_err(py_err)?;
        compile(py, model)
    }

    /// Builds a model from the expression tape of `sinew.from_sympy` and compiles it.
    #[staticmethod]
    fn from_tape(
        py: Python<'_>,
        nodes: &Bound<'_, PyList>,
        spec: &Bound<'_, PyAny>,
    ) -> PyResult<PyCompiled> {
        let model = tape::build(nodes, spec)?;
        compile(py, model)
    }

    /// Model name.
    #[getter]
    fn name(&self) -> String {
        self.name.clone()
    }

    /// State names.
    #[getter]
    fn state_names(&self) -> Vec<String> {
        self.model.state_names.clone()
    }

    /// Input names.
    #[getter]
    fn input_names(&self) -> Vec<String> {
        self.model.input_names.clone()
    }

    /// Parameter names.
    #[getter]
    fn parameter_names(&self) -> Vec<String> {
        self.model.parameter_names.clone()
    }

    /// Output names.
    #[getter]
    fn output_names(&self) -> Vec<String> {
        self.model.output_names.clone()
    }

    /// Default parameter values.
    #[getter]
    fn parameter_values(&self) -> Vec<f64> {
        self.model.parameter_values.clone()
    }

    /// Default initial state.
    #[getter]
    fn initial_state(&self) -> Vec<f64> {
        self.model.initial_state.clone()
    }

    /// Whether the model has constraints that `consistent_state` can solve.
    #[getter]
    fn has_constraints(&self) -> bool {
        matches!(&self.model.constraints, Ok(levels) if !levels.is_empty())
    }

    /// `x` with its dependent coordinates and speeds solved from the constraints at `p`.
    fn consistent_state<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
        p: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (x, p) = (x.as_slice()?.to_vec(), p.as_slice()?.to_vec());
        check_len("x", &x, self.model.n_states())?;
        check_len("parameters", &p, self.model.n_parameters())?;
        let model = Arc::clone(&self.model);
        let x = py
            .detach(move || model.consistent_state(&x, &p, InitOptions::default()))
            .map_err(|e| SinewError::new_err(e.to_string()))?;
        Ok(x.into_pyarray(py))
    }

    /// Simulates from `t0` to `t1`; returns `(t, y, outputs, (nfev, njev, nlu, naccept,
    /// nreject), failure, integrate_s)` with `y` of shape `(n_states, n_t)`, `failure` the
    /// message of an integration that stopped early (`t`, `y` then hold what was computed) and
    /// `integrate_s` the seconds the Rust `Simulator` call took (set-up, integration and outputs;
    /// for a failed run, the integration alone).
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (t0, t1, x0, p, t_eval, breaks, values, method_name, rtol, atol, max_steps))]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        t0: f64,
        t1: f64,
        x0: PyReadonlyArray1<'py, f64>,
        p: PyReadonlyArray1<'py, f64>,
        t_eval: Option<PyReadonlyArray1<'py, f64>>,
        breaks: Vec<f64>,
        values: Vec<Vec<f64>>,
        method_name: &str,
        rtol: f64,
        atol: f64,
        max_steps: usize,
    ) -> PyResult<SimResult<'py>> {
        let model = Arc::clone(&self.model);
        let scenario = Scenario {
            t_span: Some([t0, t1]),
            t_eval: t_eval
                .map(|t| t.as_slice().map(<[f64]>::to_vec))
                .transpose()?,
            initial_state: Some(x0.as_slice()?.to_vec().into()),
            parameter_values: Some(p.as_slice()?.to_vec().into()),
            input_schedule: Some(schedule(&model, breaks, values)?),
            ..Default::default()
        };
        let opts = SimOptions {
            method: method(method_name)?,
            rtol,
            atol,
            max_steps,
            ..SimOptions::default()
        };
        let run = py.detach(move || {
            let start = std::time::Instant::now();
            let run = sinew::Simulator::new(&model).simulate(&scenario, &opts);
            // the Rust call's own time, workspace set-up and outputs included
            run.map(|mut traj| {
                traj.timing.integrate_s = start.elapsed().as_secs_f64();
                traj
            })
        });
        let (traj, failure) = match run {
            Ok(traj) => (traj, None),
            Err(sinew::Error::Integration { partial, .. }) => {
                let message = partial.failure.clone().unwrap_or_default();
                (*partial, Some(message))
            }
            Err(e) => return Err(py_err(e)),
        };
        let n = self.model.n_states();
        let nt = traj.t.len();
        // SciPy's layout: row i is state i over time.
        let mut y = vec![0.0; n * nt];
        for (s, row) in traj.x.iter().enumerate() {
            for (i, v) in row.iter().enumerate() {
                y[i * nt + s] = *v;
            }
        }
        let y = Array2::from_shape_vec((n, nt), y)
            .map_err(|e| SinewError::new_err(e.to_string()))?
            .into_pyarray(py);
        let outputs = traj
            .outputs
            .into_iter()
            .map(|(k, v)| (k, v.into_pyarray(py)))
            .collect();
        let st = traj.stats;
        let integrate_s = traj.timing.integrate_s;
        Ok((
            traj.t.into_pyarray(py),
            y,
            outputs,
            (st.nfev, st.njev, st.nlu, st.naccept, st.nreject),
            failure,
            integrate_s,
        ))
    }

    /// The right-hand side `f(t, y) = M⁻¹F` at parameters `p` and inputs `breaks`/`values`.
    fn rhs_function(
        &self,
        p: Vec<f64>,
        breaks: Vec<f64>,
        values: Vec<Vec<f64>>,
    ) -> PyResult<PyRhs> {
        check_len("parameters", &p, self.model.n_parameters())?;
        let schedule = schedule(&self.model, breaks, values)?;
        let m = &self.model;
        let mut rhs = m.rhs.evaluator();
        let mut mf = m.mass_forcing.evaluator();
        rhs.input_mut(3).copy_from_slice(&p);
        mf.input_mut(3).copy_from_slice(&p);
        Ok(PyRhs {
            model: Arc::clone(m),
            state: Mutex::new(RhsState {
                rhs,
                mf,
                solver: m.mass_solver.clone(),
                schedule,
            }),
        })
    }

    /// The Jacobian `∂f/∂y` of the right-hand side at parameters `p` and the inputs.
    fn jacobian_function(
        &self,
        p: Vec<f64>,
        breaks: Vec<f64>,
        values: Vec<Vec<f64>>,
    ) -> PyResult<PyJacobian> {
        check_len("parameters", &p, self.model.n_parameters())?;
        Ok(PyJacobian {
            model: Arc::clone(&self.model),
            p,
            schedule: schedule(&self.model, breaks, values)?,
        })
    }
}

/// The evaluators of a right-hand side function.
struct RhsState {
    rhs: Evaluator,
    mf: Evaluator,
    solver: MassSolver,
    schedule: InputSchedule,
}

/// `f(t, y) -> dy/dt` for `scipy.integrate.solve_ivp`.
#[pyclass(frozen, module = "sinew._sinew", name = "RhsFunction")]
struct PyRhs {
    model: Arc<CompiledModel>,
    state: Mutex<RhsState>,
}

/// The state vector `y` as a slice of length `n`, or a `ValueError` naming the shape.
fn state_slice<'a>(y: &'a PyReadonlyArray1<'_, f64>, n: usize) -> PyResult<&'a [f64]> {
    let y = y.as_slice()?;
    check_len("y", y, n)?;
    Ok(y)
}

#[pymethods]
impl PyRhs {
    /// `dy/dt` at `(t, y)`: the rhs kernel (the solve inside it), or the numeric solve when its
    /// pivot checks fail (NaN where `M` is singular), exactly as the simulator evaluates it.
    fn __call__<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        y: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let n = self.model.n_states();
        let x = state_slice(&y, n)?;
        let mut dx = vec![0.0; n];
        let mut st = self
            .state
            .lock()
            .map_err(|_| SinewError::new_err("the rhs function was poisoned by a panic"))?;
        let RhsState {
            rhs,
            mf,
            solver,
            schedule,
        } = &mut *st;
        let r = schedule.value_at(t);
        rhs.input_mut(0)[0] = t;
        rhs.input_mut(2).copy_from_slice(r);
        rhs.run_io(1, x, 0, &mut dx);
        if !(self.model.rhs_checks.is_empty() || rhs.output(2)[0] == 1.0) {
            mf.input_mut(0)[0] = t;
            mf.input_mut(1).copy_from_slice(x);
            mf.input_mut(2).copy_from_slice(r);
            mf.run();
            if solver.solve(mf.output(0), mf.output(1), &mut dx).is_err() {
                dx.fill(f64::NAN);
            }
        }
        Ok(dx.into_pyarray(py))
    }
}

/// `jac(t, y) -> ∂f/∂y` (shape `(n, n)`), for `solve_ivp(..., jac=jac)`.
#[pyclass(frozen, module = "sinew._sinew", name = "JacobianFunction")]
struct PyJacobian {
    model: Arc<CompiledModel>,
    p: Vec<f64>,
    schedule: InputSchedule,
}

#[pymethods]
impl PyJacobian {
    /// The exact Jacobian `M⁻¹ ∂(F − M ẋ)/∂x` at `(t, y)`, as the implicit integrators use it.
    fn __call__<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        y: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.model.n_states();
        let x = state_slice(&y, n)?;
        if self.model.jacobian.is_none() {
            return Err(SinewError::new_err(
                "the model was compiled without its Jacobian",
            ));
        }
        let mut sys = ModelSystem::new(&self.model, &self.p, self.schedule.clone());
        sys.enter_segment(self.schedule.segment(t), t);
        let mut jac = vec![0.0; n * n];
        sys.jacobian(t, x, &mut jac);
        let jac =
            Array2::from_shape_vec((n, n), jac).map_err(|e| SinewError::new_err(e.to_string()))?;
        Ok(jac.into_pyarray(py))
    }
}

/// The extension module.
#[pymodule]
fn _sinew(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyCompiled>()?;
    m.add_class::<PyRhs>()?;
    m.add_class::<PyJacobian>()?;
    m.add("SinewError", m.py().get_type::<SinewError>())?;
    Ok(())
}
