//! `sinew`: run `sympy-ode/1` models from the command line.
//!
//! Errors are one line on stderr; the exit status is 2 for bad input and 1 for a failed integration
//! (whose partial trajectory is still written). When the integration failed on a NaN or infinity,
//! the line and the written trajectory's `message` end with its cause: the operation that produced
//! it (`sqrt(-0.3)`, `log(0)`, …), the equation it feeds and the time (see `docs/errors.md`).
#![forbid(unsafe_code)]

mod sweep;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, Subcommand, ValueEnum};
use serde_json::json;
use sinew::Scenario;
use sinew::import::{load_model, load_scenario};
use sinew::ode::Method;
use sinew::{
    BuildOptions, CompiledModel, Error, InitOptions, OdeModel, SimOptions, Trajectory,
    consistent_state, simulate,
};

#[derive(Parser)]
#[command(
    name = "sinew",
    version,
    about = "Compile and simulate sympy-ode/1 models"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum MethodArg {
    Dopri5,
    Tsit5,
    Dop853,
    Radau5,
    Rodas5p,
    Bdf,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate a model over a scenario and write the trajectory.
    Simulate {
        /// The model file (sympy-ode/1 JSON), or `@tutorial` for the tutorial model derived natively.
        model: PathBuf,
        /// Scenario JSON: t_span, t_eval, initial_state, parameter_values, input_schedule.
        #[arg(long)]
        scenario: Option<PathBuf>,
        /// End time (overrides the scenario's t_span end; start 0 if the scenario has none).
        #[arg(long)]
        t_end: Option<f64>,
        /// Integration method.
        #[arg(long, value_enum, default_value = "dopri5")]
        method: MethodArg,
        /// Relative tolerance.
        #[arg(long, default_value_t = 1e-6)]
        rtol: f64,
        /// Absolute tolerance.
        #[arg(long, default_value_t = 1e-8)]
        atol: f64,
        /// Output: FILE.json, FILE.csv, or - for JSON on stdout.
        #[arg(long, default_value = "-")]
        out: String,
        /// Also draw the states to this PNG.
        #[arg(long)]
        plot: Option<PathBuf>,
    },
    /// Evaluate M, F, xdot and the outputs at given points.
    Eval {
        /// The model file, or `@tutorial` for the tutorial model derived natively.
        model: PathBuf,
        /// JSON list of {"t", "x", "r", optional "p"}.
        #[arg(long)]
        points: PathBuf,
        /// Output file (default stdout).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Make the initial state consistent with the constraints and print it.
    Init {
        /// The model file, or `@tutorial` for the tutorial model derived natively.
        model: PathBuf,
        /// Scenario with initial_state / parameter_values to start from.
        #[arg(long)]
        scenario: Option<PathBuf>,
    },
    /// Time parsing, lowering, compiling, kernel evaluation and (with a scenario) simulation.
    Bench {
        /// The model file, or `@tutorial` for the tutorial model derived natively.
        model: PathBuf,
        /// Scenario to simulate.
        #[arg(long)]
        scenario: Option<PathBuf>,
        /// Integration method of the timed simulation.
        #[arg(long, value_enum, default_value = "dopri5")]
        method: MethodArg,
        /// Relative tolerance of the timed simulation.
        #[arg(long, default_value_t = 1e-6)]
        rtol: f64,
        /// Absolute tolerance of the timed simulation.
        #[arg(long, default_value_t = 1e-8)]
        atol: f64,
        /// One JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Run a parameter sweep (or merge its shards): one CSV row per run.
    Sweep(sweep::SweepArgs),
    /// Print the model's kernels as a standalone C file.
    EmitC {
        /// The model file, or `@tutorial` for the tutorial model derived natively.
        model: PathBuf,
    },
}

/// A failure of the command: its message and exit status.
struct Fail {
    message: String,
    code: u8,
}

impl From<Error> for Fail {
    fn from(e: Error) -> Fail {
        let code = if matches!(e, Error::Integration { .. }) {
            1
        } else {
            2
        };
        Fail {
            message: e.to_string(),
            code,
        }
    }
}

impl From<sinew::import::ImportError> for Fail {
    fn from(e: sinew::import::ImportError) -> Fail {
        Fail::from(Error::from(e))
    }
}

fn bad(message: impl Into<String>) -> Fail {
    Fail {
        message: message.into(),
        code: 2,
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("sinew: {}", f.message.replace('\n', " "));
            ExitCode::from(f.code)
        }
    }
}

fn method(m: MethodArg) -> Method {
    match m {
        MethodArg::Dopri5 => Method::Dopri5,
        MethodArg::Tsit5 => Method::Tsit5,
        MethodArg::Dop853 => Method::Dop853,
        MethodArg::Radau5 => Method::Radau5,
        MethodArg::Rodas5p => Method::Rodas5P,
        MethodArg::Bdf => Method::Bdf,
    }
}

/// The model argument naming the built-in tutorial model instead of a file.
const TUTORIAL: &str = "@tutorial";

/// The model of a `MODEL` argument (a file, or [`TUTORIAL`]: the tutorial's arm-and-lever model
/// derived natively) and the seconds it took to read or derive.
fn load(path: &Path) -> Result<(OdeModel, f64), Fail> {
    let start = Instant::now();
    let model = if path == Path::new(TUTORIAL) {
        sinew::tutorial::arm_lever()?.0
    } else {
        load_model(path)?
    };
    Ok((model, start.elapsed().as_secs_f64()))
}

fn scenario(path: Option<&Path>) -> Result<Scenario, Fail> {
    Ok(match path {
        Some(p) => load_scenario(p)?,
        None => Scenario::default(),
    })
}

fn write_out(out: &str, text: &str) -> Result<(), Fail> {
    if out == "-" {
        let mut s = std::io::stdout().lock();
        writeln!(s, "{text}").map_err(|e| bad(format!("cannot write stdout: {e}")))
    } else {
        std::fs::write(out, format!("{text}\n"))
            .map_err(|e| bad(format!("cannot write {out}: {e}")))
    }
}

fn write_trajectory(traj: &Trajectory, out: &str) -> Result<(), Fail> {
    if out.ends_with(".csv") {
        let file =
            std::fs::File::create(out).map_err(|e| bad(format!("cannot write {out}: {e}")))?;
        traj.write_csv(std::io::BufWriter::new(file))
            .map_err(|e| bad(format!("cannot write {out}: {e}")))
    } else {
        write_out(out, &traj.to_json().to_string())
    }
}

#[allow(clippy::too_many_arguments)]
fn cmd_simulate(
    model: &Path,
    scen: Option<&Path>,
    t_end: Option<f64>,
    m: MethodArg,
    rtol: f64,
    atol: f64,
    out: &str,
    plot: Option<&Path>,
) -> Result<(), Fail> {
    let (model, parse_s) = load(model)?;
    let mut sc = scenario(scen)?;
    sc.validate(&model.signature()).map_err(Error::from)?;
    if let Some(t1) = t_end {
        let t0 = sc.t_span.map_or(0.0, |s| s[0]);
        sc.t_span = Some([t0, t1]);
    }
    if !(rtol > 0.0 && atol > 0.0) {
        return Err(bad(format!(
            "tolerances must be positive (rtol {rtol}, atol {atol})"
        )));
    }
    let method = method(m);
    let compiled = CompiledModel::build(
        &model,
        BuildOptions {
            jacobian: method.is_implicit(),
        },
    )?;
    let opts = SimOptions {
        method,
        rtol,
        atol,
        ..SimOptions::default()
    };
    let (mut traj, err) = match simulate(&compiled, &sc, &opts) {
        Ok(t) => (t, None),
        Err(e @ Error::Integration { .. }) => {
            let message = e.to_string();
            let message = message
                .strip_prefix("integration failed: ")
                .unwrap_or(&message)
                .to_owned();
            let Error::Integration { partial, .. } = e else {
                unreachable!()
            };
            let message = with_cause(&model, &compiled, &sc, &opts, message);
            let mut traj = *partial;
            traj.failure = Some(message.clone());
            (traj, Some(message))
        }
        Err(e) => return Err(e.into()),
    };
    traj.timing.parse_s = parse_s;
    traj.timing.compile_s = compiled.lower_s + compiled.compile_s;
    write_trajectory(&traj, out)?;
    if let Some(p) = plot {
        sinew::plot::plot_states(p, &model.name, &traj, 2).map_err(|e| bad(e.to_string()))?;
    }
    match err {
        None => Ok(()),
        Some(message) => Err(Fail {
            message: format!("integration failed: {message}"),
            code: 1,
        }),
    }
}

/// `message` of a failed integration, followed by the origin of the non-finite value when the
/// failure was one ([`sinew::explain_failure`]: the operation, its arguments, the equation and
/// the time). The facade reports the failure as text only, so its kind is recognised by the
/// integrator's wording `non-finite`; the diagnosis repeats the integration, which a
/// non-finite failure has cut short.
fn with_cause(
    model: &OdeModel,
    compiled: &CompiledModel,
    sc: &Scenario,
    opts: &SimOptions,
    message: String,
) -> String {
    if !message.contains("non-finite") {
        return message;
    }
    match sinew::explain_failure(model, compiled, sc, opts) {
        Ok(Some(d)) => format!("{message}; cause: {d}"),
        Ok(None) => format!("{message}; cause: no operation of M or F is non-finite there"),
        Err(e) => format!("{message}; no diagnosis: {e}"),
    }
}

fn cmd_eval(model: &Path, points: &Path, out: Option<&Path>) -> Result<(), Fail> {
    let (model, _) = load(model)?;
    let compiled = CompiledModel::new(&model)?;
    let text = std::fs::read_to_string(points)
        .map_err(|e| bad(format!("cannot read {}: {e}", points.display())))?;
    let pts: Vec<serde_json::Value> = serde_json::from_str(&text).map_err(|e| {
        bad(format!(
            "{}: invalid JSON at line {}, column {}: {e}",
            points.display(),
            e.line(),
            e.column()
        ))
    })?;
    let (n, m, k) = (
        compiled.n_states(),
        compiled.n_inputs(),
        compiled.n_parameters(),
    );
    let mut mf = compiled.mass_forcing.evaluator();
    let mut ys = compiled.outputs.evaluator();
    let mut solver = compiled.mass_solver.clone();
    let mut results = Vec::with_capacity(pts.len());
    for (i, pt) in pts.iter().enumerate() {
        let vec_of = |key: &str, len: usize, default: Option<&[f64]>| -> Result<Vec<f64>, Fail> {
            let v: Vec<f64> = match pt.get(key) {
                Some(serde_json::Value::Array(a)) => a
                    .iter()
                    .map(|x| {
                        x.as_f64()
                            .ok_or_else(|| bad(format!("points[{i}].{key}: not a number")))
                    })
                    .collect::<Result<_, _>>()?,
                Some(_) => return Err(bad(format!("points[{i}].{key}: not an array"))),
                None => match default {
                    Some(d) => d.to_vec(),
                    None => return Err(bad(format!("points[{i}]: missing `{key}`"))),
                },
            };
            if v.len() != len || v.iter().any(|x| !x.is_finite()) {
                return Err(bad(format!(
                    "points[{i}].{key}: expected {len} finite numbers, got {}",
                    v.len()
                )));
            }
            Ok(v)
        };
        let t = pt.get("t").and_then(|v| v.as_f64()).unwrap_or(0.0);
        let x = vec_of("x", n, None)?;
        let r = vec_of("r", m, Some(&vec![0.0; m]))?;
        let p = vec_of("p", k, Some(&compiled.parameter_values))?;
        for ev in [&mut mf, &mut ys] {
            ev.input_mut(0)[0] = t;
            ev.input_mut(1).copy_from_slice(&x);
            ev.input_mut(2).copy_from_slice(&r);
            ev.input_mut(3).copy_from_slice(&p);
            ev.run();
        }
        let (mm, f) = (mf.output(0), mf.output(1));
        let mut xdot = vec![0.0; n];
        solver
            .solve(mm, f, &mut xdot)
            .map_err(|s| bad(format!("points[{i}]: singular mass matrix (row {})", s.row)))?;
        let rows: Vec<&[f64]> = mm.chunks(n).collect();
        let outputs: serde_json::Map<String, serde_json::Value> = compiled
            .output_names
            .iter()
            .zip(ys.output(0))
            .map(|(k, v)| (k.clone(), json!(v)))
            .collect();
        results.push(json!({"mass_matrix": rows, "forcing": f, "xdot": xdot, "outputs": outputs}));
    }
    let text = serde_json::Value::Array(results).to_string();
    match out {
        Some(p) => write_out(&p.display().to_string(), &text),
        None => write_out("-", &text),
    }
}

fn cmd_init(model: &Path, scen: Option<&Path>) -> Result<(), Fail> {
    let (model, _) = load(model)?;
    let sc = scenario(scen)?;
    sc.validate(&model.signature()).map_err(Error::from)?;
    let (x0, p) = sc.values(&model.signature()).map_err(Error::from)?;
    let x = consistent_state(&model, &x0, &p, InitOptions::default()).map_err(Error::from)?;
    let text = json!({"state_names": model.state_names, "initial_state": x});
    write_out("-", &text.to_string())
}

/// Median nanoseconds per call of `f`, over 15 batches sized to take about a millisecond each.
fn median_ns(mut f: impl FnMut()) -> f64 {
    let start = Instant::now();
    let mut calls = 0u64;
    while start.elapsed().as_secs_f64() < 1e-3 {
        f();
        calls += 1;
    }
    let batch = calls.max(1);
    let mut samples: Vec<f64> = (0..15)
        .map(|_| {
            let s = Instant::now();
            for _ in 0..batch {
                f();
            }
            s.elapsed().as_secs_f64() * 1e9 / batch as f64
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

fn cmd_bench(
    model_path: &Path,
    scen: Option<&Path>,
    opts: &SimOptions,
    as_json: bool,
) -> Result<(), Fail> {
    let (model, parse_s) = load(model_path)?;
    let compiled = CompiledModel::new(&model)?;
    let n = compiled.n_states();
    let x0 = compiled.initial_state.clone();
    let r0 = vec![0.0; compiled.n_inputs()];
    let mut mf = compiled.mass_forcing.evaluator();
    mf.input_mut(1).copy_from_slice(&x0);
    mf.input_mut(2).copy_from_slice(&r0);
    mf.input_mut(3).copy_from_slice(&compiled.parameter_values);
    let mf_ns = median_ns(|| mf.run());
    let mut sys = sinew::ModelSystem::new(
        &compiled,
        &compiled.parameter_values,
        sinew::InputSchedule::constant(r0.clone()),
    );
    let mut dx = vec![0.0; n];
    let mut jac = vec![0.0; n * n];
    use sinew::ode::System;
    let rhs_ns = median_ns(|| sys.rhs(0.0, &x0, &mut dx));
    let jac_ns = median_ns(|| {
        sys.jacobian(0.0, &x0, &mut jac);
    });
    let simulate_s = match scen {
        Some(p) => {
            let sc = load_scenario(p)?;
            sc.validate(&model.signature()).map_err(Error::from)?;
            // A warm, reused workspace and trajectory (as in a sweep: no allocation per run); the
            // median of 21 runs, with the outputs at every sample and without.
            let median = |outputs: bool| -> Result<(f64, usize), Fail> {
                let mut sim = sinew::Simulator::new(&compiled).with_outputs(outputs);
                let mut traj = sinew::Trajectory::default();
                let mut runs: Vec<f64> = Vec::new();
                let mut nfev = 0;
                for _ in 0..21 {
                    let s = Instant::now();
                    sim.simulate_into(&sc, opts, &mut traj)?;
                    runs.push(s.elapsed().as_secs_f64());
                    nfev = traj.stats.nfev;
                }
                runs.sort_by(f64::total_cmp);
                Ok((runs[runs.len() / 2], nfev))
            };
            let (with, nfev) = median(true)?;
            let (states_only, _) = median(false)?;
            Some((with, states_only, nfev))
        }
        None => None,
    };
    let ops: serde_json::Map<String, serde_json::Value> = compiled
        .mass_forcing_ops
        .iter()
        .filter(|(_, c)| *c > 0)
        .map(|(k, c)| (k.name().to_string(), json!(c)))
        .collect();
    let mut doc = json!({
        "parse_s": parse_s,
        "lower_s": compiled.lower_s,
        "compile_s": compiled.compile_s,
        "ir_ops": ops,
        "eval_ns": {"mass_forcing": mf_ns, "rhs": rhs_ns, "jacobian": jac_ns},
    });
    if let Some((with, states_only, nfev)) = simulate_s {
        doc["simulate_s"] = json!(with);
        doc["simulate_states_only_s"] = json!(states_only);
        doc["simulate_nfev"] = json!(nfev);
    }
    if as_json {
        return write_out("-", &doc.to_string());
    }
    let mut text = format!(
        "model {} ({} states)\nparse    {:9.3} ms\nlower    {:9.3} ms\ncompile  {:9.3} ms\nIR ops (mass_forcing): {}\neval     mass_forcing {:.0} ns, rhs {:.0} ns, jacobian {:.0} ns\n",
        model.name,
        n,
        parse_s * 1e3,
        compiled.lower_s * 1e3,
        compiled.compile_s * 1e3,
        doc["ir_ops"],
        mf_ns,
        rhs_ns,
        jac_ns
    );
    if let Some((with, states_only, nfev)) = simulate_s {
        text.push_str(&format!(
            "simulate {:9.3} ms with outputs, {:.3} ms states only (median of 21, {:?} rtol {:e} atol {:e}, {nfev} rhs)\n",
            with * 1e3,
            states_only * 1e3,
            opts.method,
            opts.rtol,
            opts.atol
        ));
    }
    write_out("-", text.trim_end())
}

fn run(cmd: Command) -> Result<(), Fail> {
    match cmd {
        Command::Simulate {
            model,
            scenario,
            t_end,
            method,
            rtol,
            atol,
            out,
            plot,
        } => cmd_simulate(
            &model,
            scenario.as_deref(),
            t_end,
            method,
            rtol,
            atol,
            &out,
            plot.as_deref(),
        ),
        Command::Eval { model, points, out } => cmd_eval(&model, &points, out.as_deref()),
        Command::Init { model, scenario } => cmd_init(&model, scenario.as_deref()),
        Command::Bench {
            model,
            scenario,
            method,
            rtol,
            atol,
            json,
        } => {
            let opts = SimOptions {
                method: crate::method(method),
                rtol,
                atol,
                ..SimOptions::default()
            };
            cmd_bench(&model, scenario.as_deref(), &opts, json)
        }
        Command::Sweep(args) => sweep::run(args),
        Command::EmitC { model } => {
            let (model, _) = load(&model)?;
            let compiled = CompiledModel::new(&model)?;
            write_out("-", &compiled.emit_c())
        }
    }
}
