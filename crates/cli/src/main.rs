//! `sinew`: run `sympy-ode/1` models from the command line.
//!
//! Errors are one line on stderr; the exit status is 2 for bad input and 1 for a failed integration
//! (whose partial trajectory is still written). When the integration failed on a NaN or infinity,
//! the line and the written trajectory's `message` end with its cause: the operation that produced
//! it (`sqrt(-0.3)`, `log(0)`, …), the equation it feeds and the time (see `docs/errors.md`).
//!
//! One module per subcommand (its arguments and `run`); adding one is a variant of [`Command`]
//! and a line of [`main`]'s dispatch.
#![forbid(unsafe_code)]

mod bench;
mod emit_c;
mod eval;
mod fail;
mod failure;
mod init;
mod input;
mod options;
mod simulate;
mod sweep;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "sinew",
    version,
    about = "Compile and simulate sympy-ode/1 models",
    after_help = "Examples:
  sinew simulate @tutorial --t-end 1 --out states.csv --plot states.png
  sinew simulate model.json --scenario scenario.json --method radau --out run.npz
  sinew SUBCOMMAND --help    (each has its own examples)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate a model over a scenario and write the trajectory.
    Simulate(simulate::SimulateArgs),
    /// Evaluate M, F, xdot and the outputs at given points.
    Eval(eval::EvalArgs),
    /// Make the initial state consistent with the constraints and print it.
    Init(init::InitArgs),
    /// Time parsing, lowering, compiling, kernel evaluation and (with a scenario) simulation.
    Bench(bench::BenchArgs),
    /// Write the model's kernels as a C translation unit and header.
    EmitC(emit_c::EmitCArgs),
    /// Run a parameter sweep (or merge its shards): one row per run.
    Sweep(sweep::SweepArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Simulate(a) => simulate::run(a),
        Command::Eval(a) => eval::run(a),
        Command::Init(a) => init::run(a),
        Command::Bench(a) => bench::run(a),
        Command::EmitC(a) => emit_c::run(a),
        Command::Sweep(a) => sweep::run(a.clone()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("sinew: {}", f.message.replace('\n', " "));
            ExitCode::from(f.code)
        }
    }
}
