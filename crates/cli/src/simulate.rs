//! `sinew simulate`: integrate a model over a scenario, write the trajectory, draw the states.

use std::path::{Path, PathBuf};

use clap::Args;
use sinew::output::{Format, write_trajectory};
use sinew::{BuildOptions, CompiledModel, Error, OdeModel, Trajectory, simulate};

use crate::fail::{Fail, bad};
use crate::failure::integration_failure;
use crate::input::{TUTORIAL, load, scenario, write_text};
use crate::options::SolverArgs;

/// `sinew simulate`.
#[derive(Args, Debug)]
#[command(after_help = "Examples:
  sinew simulate @tutorial --t-end 1 --out states.csv
  sinew simulate @tutorial --t-end 2 --method RK45 --rtol 1e-8 --out run.npz --plot states.png
  sinew simulate model.json --scenario scenario.json --out run.parquet --plot states.svg --radians")]
pub struct SimulateArgs {
    /// The model file (sympy-ode/1 JSON), or `@tutorial` for the tutorial model derived natively.
    pub model: PathBuf,
    /// Scenario JSON: t_span, t_eval, initial_state, parameter_values, input_schedule.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// End time (overrides the scenario's t_span end; start 0 if the scenario has none).
    #[arg(long, allow_negative_numbers = true)]
    pub t_end: Option<f64>,
    /// Make the initial state consistent with the model's constraints before integrating (as
    /// `sinew init` does); without it, a state that violates them is refused.
    #[arg(long)]
    pub consistent: bool,
    #[command(flatten)]
    pub solver: SolverArgs,
    /// Output file, format by extension: .csv, .json, .npy (states, n_states × n_t), .npz (t, y,
    /// outputs), .parquet; or - for JSON on stdout.
    #[arg(long, default_value = "-")]
    pub out: String,
    /// Also draw the states to this file: .png or .svg.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Plot angles in radians (default degrees).
    #[arg(long)]
    pub radians: bool,
    /// Units of states for the plot, overriding what the equations tell: NAME=UNIT,…
    /// (e.g. `q3=m,u3=m/s`; `1` for dimensionless, `rad` for an angle).
    #[arg(long, value_delimiter = ',')]
    pub units: Vec<String>,
}

/// Runs `sinew simulate`.
pub fn run(a: &SimulateArgs) -> Result<(), Fail> {
    // Refuse what cannot be written before the work whose results would be lost.
    if a.out != "-" {
        Format::of(Path::new(&a.out))?;
    }
    if let Some(p) = &a.plot {
        sinew::plot::check_extension(p)?;
    }
    let overrides = units(&a.units)?;
    let opts = a.solver.sim_options()?;
    let (model, parse_s) = load(&a.model)?;
    let mut sc = scenario(a.scenario.as_deref())?;
    sc.make_consistent |= a.consistent;
    sc.validate(&model.signature()).map_err(Error::from)?;
    if let Some(t1) = a.t_end {
        let t0 = sc.t_span.map_or(0.0, |s| s[0]);
        sc.t_span = Some([t0, t1]);
    }
    let compiled = CompiledModel::build(
        &model,
        BuildOptions {
            jacobian: opts.method.is_implicit(),
        },
    )?;
    let (mut traj, err) = match simulate(&compiled, &sc, &opts) {
        Ok(t) => (t, None),
        Err(Error::Integration { partial, .. }) => {
            let message = partial.failure.clone().unwrap_or_default();
            let message = integration_failure(&model, &compiled, &sc, &opts, message);
            let mut traj = *partial;
            traj.failure = Some(message.clone());
            (traj, Some(message))
        }
        Err(e) => return Err(e.into()),
    };
    traj.timing.parse_s = parse_s;
    traj.timing.compile_s = compiled.lower_s + compiled.compile_s;
    if a.out == "-" {
        write_text("-", &traj.to_json().to_string())?;
    } else {
        write_trajectory(Path::new(&a.out), &traj)?;
    }
    if let Some(p) = &a.plot {
        let mut overrides = overrides;
        if a.model == Path::new(TUTORIAL) {
            // The tutorial's activations are dimensionless.
            for s in ["a_biceps", "a_triceps"] {
                if !overrides.iter().any(|(k, _)| k == s) {
                    overrides.push((s.into(), "1".into()));
                }
            }
        }
        let units = sinew::plot::state_units(&model, &overrides);
        let title = title(&model, &a.scenario, &sc, &traj, &opts);
        sinew::plot::plot_states(p, &title, &traj, &units, a.radians, 2)?;
    }
    match err {
        None => Ok(()),
        Some(message) => Err(Fail {
            message: format!("integration failed: {message}"),
            code: 1,
        }),
    }
}

/// `NAME=UNIT` pairs.
fn units(list: &[String]) -> Result<Vec<(String, String)>, Fail> {
    list.iter()
        .map(|s| match s.split_once('=') {
            Some((k, u)) if !k.trim().is_empty() => Ok((k.trim().to_owned(), u.trim().to_owned())),
            _ => Err(bad(format!("--units: expected NAME=UNIT, got `{s}`"))),
        })
        .collect()
}

/// The figure's title: the model's name, the scenario (its name or file), the interval and the
/// method, and `(failed at t = …)` for a partial run.
fn title(
    model: &OdeModel,
    file: &Option<PathBuf>,
    sc: &sinew::Scenario,
    traj: &Trajectory,
    opts: &sinew::SimOptions,
) -> String {
    use sinew::diagnose::number;
    let scenario = sc
        .name
        .clone()
        .or_else(|| {
            file.as_ref()
                .and_then(|f| f.file_stem())
                .map(|s| s.to_string_lossy().into_owned())
        })
        .unwrap_or_else(|| "default scenario".into());
    let (t0, t1) = (
        traj.t.first().copied().unwrap_or(0.0),
        traj.t.last().copied().unwrap_or(0.0),
    );
    let failed = if traj.is_ok() { "" } else { ", failed" };
    format!(
        "{}: {scenario} (t = {} to {} s, {}{failed})",
        model.name,
        number(t0),
        number(t1),
        opts.method.name()
    )
}
