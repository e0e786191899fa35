//! `sinew bench`: time reading, lowering, compiling (each kernel named), kernel evaluation and,
//! with a scenario, simulation; what was measured is printed even when the simulation fails.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use serde_json::json;
use sinew::import::load_scenario;
use sinew::{BuildOptions, CompiledModel, Error};

use crate::fail::Fail;
use crate::failure::integration_failure;
use crate::input::{load, write_text};
use crate::options::SolverArgs;

/// `sinew bench`.
#[derive(Args, Debug)]
#[command(after_help = "Examples:
  sinew bench @tutorial
  sinew bench model.json --scenario scenario.json --method radau5 --json")]
pub struct BenchArgs {
    /// The model file, or `@tutorial` for the tutorial model derived natively.
    pub model: PathBuf,
    /// Scenario to simulate.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    #[command(flatten)]
    pub solver: SolverArgs,
    /// One JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Median nanoseconds per call of `f`, over 15 batches sized to take about a millisecond each.
pub fn median_ns(mut f: impl FnMut()) -> f64 {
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

/// Runs `sinew bench`: builds the kernels `simulate` builds for the chosen method (the Jacobian
/// only for an implicit one) and reports each kernel's compile time.
pub fn run(a: &BenchArgs) -> Result<(), Fail> {
    let opts = a.solver.sim_options()?;
    let (model, parse_s) = load(&a.model)?;
    let compiled = CompiledModel::build(
        &model,
        BuildOptions {
            jacobian: opts.method.is_implicit(),
        },
    )?;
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
    use sinew::ode::System;
    let rhs_ns = median_ns(|| sys.rhs(0.0, &x0, &mut dx));
    let jac_ns = if compiled.jacobian.is_some() {
        let mut jac = vec![0.0; n * n];
        Some(median_ns(|| {
            sys.jacobian(0.0, &x0, &mut jac);
        }))
    } else {
        None
    };
    let ops: serde_json::Map<String, serde_json::Value> = compiled
        .mass_forcing_ops
        .iter()
        .filter(|(_, c)| *c > 0)
        .map(|(k, c)| (k.name().to_string(), json!(c)))
        .collect();
    let kernels: serde_json::Map<String, serde_json::Value> = compiled
        .kernel_compile_s
        .iter()
        .map(|(k, s)| (k.clone(), json!(s)))
        .collect();
    let mut eval = json!({"mass_forcing": mf_ns, "rhs": rhs_ns});
    if let Some(j) = jac_ns {
        eval["jacobian"] = json!(j);
    }
    let mut doc = json!({
        "model": model.name,
        "n_states": n,
        "method": opts.method.name(),
        "parse_s": parse_s,
        "lower_s": compiled.lower_s,
        "compile_s": compiled.compile_s,
        "compile_kernels_s": kernels,
        "ir_ops": ops,
        "eval_ns": eval,
    });
    let mut text = format!(
        "model {} ({n} states), kernels for {}\nparse    {:9.3} ms\nlower    {:9.3} ms\ncompile  {:9.3} ms: {}\nIR ops (mass_forcing): {}\neval     mass_forcing {mf_ns:.0} ns, rhs {rhs_ns:.0} ns{}\n",
        model.name,
        opts.method.name(),
        parse_s * 1e3,
        compiled.lower_s * 1e3,
        compiled.compile_s * 1e3,
        compiled
            .kernel_compile_s
            .iter()
            .map(|(k, s)| format!("{k} {:.3} ms", s * 1e3))
            .collect::<Vec<_>>()
            .join(", "),
        doc["ir_ops"],
        jac_ns.map_or(String::new(), |j| format!(", jacobian {j:.0} ns")),
    );
    let mut failure = None;
    if let Some(p) = &a.scenario {
        let sc = load_scenario(p)?;
        sc.validate(&model.signature()).map_err(Error::from)?;
        // A warm, reused workspace and trajectory (as in a sweep: no allocation per run); the
        // median of 21 runs, with the outputs at every sample and without.
        let median = |outputs: bool| -> Result<(f64, usize), Error> {
            let mut sim = sinew::Simulator::new(&compiled).with_outputs(outputs);
            let mut traj = sinew::Trajectory::default();
            let mut runs: Vec<f64> = Vec::new();
            let mut nfev = 0;
            for _ in 0..21 {
                let s = Instant::now();
                sim.simulate_into(&sc, &opts, &mut traj)?;
                runs.push(s.elapsed().as_secs_f64());
                nfev = traj.stats.nfev;
            }
            runs.sort_by(f64::total_cmp);
            Ok((runs[runs.len() / 2], nfev))
        };
        match median(true).and_then(|w| Ok((w, median(false)?))) {
            Ok(((with, nfev), (states_only, _))) => {
                doc["simulate_s"] = json!(with);
                doc["simulate_states_only_s"] = json!(states_only);
                doc["simulate_nfev"] = json!(nfev);
                text.push_str(&format!(
                    "simulate {:9.3} ms with outputs, {:.3} ms states only (median of 21, {} rtol {:e} atol {:e}, {nfev} rhs)\n",
                    with * 1e3,
                    states_only * 1e3,
                    opts.method.name(),
                    opts.rtol,
                    opts.atol
                ));
            }
            Err(Error::Integration { partial, .. }) => {
                let message = partial.failure.unwrap_or_default();
                let message = integration_failure(&model, &compiled, &sc, &opts, message);
                doc["simulate_failure"] = json!(message);
                failure = Some(Fail {
                    message: format!("integration failed: {message}"),
                    code: 1,
                });
            }
            Err(e) => return Err(e.into()),
        }
    }
    // What was measured is printed before a failure of the timed simulation is reported.
    if a.json {
        write_text("-", &doc.to_string())?;
    } else {
        write_text("-", text.trim_end())?;
    }
    failure.map_or(Ok(()), Err)
}
