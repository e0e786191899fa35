//! `sinew sweep`: parameter sweeps of one compiled model (the `sinew-sweep` crate's driver).

use std::path::PathBuf;

use clap::{Args, Subcommand};
use sinew_sweep::command::{Job, TUTORIAL, message, parse_shard, run_job, run_merge};

use crate::fail::Fail;

const EXAMPLES: &str = "\
Examples:
  sinew sweep spec.json --threads 2 --out results.csv
  sinew sweep spec.json --model arm.json --consistent --out results.csv
  sinew sweep spec.json --shard 3/16 --out shards/shard_3.csv
  sinew sweep merge results.csv shards/shard_*.csv --expect 2000
  sinew sweep spec.json --runs 4,9,14-19 --out missing.csv
  sinew sweep spec.json --resume results.csv

A spec (JSON):
  {\"parameters\": [{\"name\": \"k\", \"low\": 1, \"high\": 10},
                  {\"name\": \"level:e_biceps:1\", \"low\": 0.2, \"high\": 1.0}],
   \"design\": {\"kind\": \"latin_hypercube\", \"n\": 2000, \"seed\": 7},
   \"t_span\": [0, 3], \"n_samples\": 301, \"rtol\": 1e-6,
   \"input_schedule\": {\"type\": \"piecewise_constant\", \"breaks\": [0.5, 1.5],
                      \"values\": [[0, 0], [0.8, 0], [0, 0]]},
   \"metrics\": [\"final:q1\", \"max:F_T_biceps\"]}
Other keys: t_eval, initial_state and parameter_values (vectors or by name), make_consistent,
constraint_tolerance, method, atol, max_steps, trajectories, lanes (see the sinew-sweep docs).

One CSV row per run: run,status,message,<swept>,<metrics>,nfev,naccept,nreject. Exit status 0
when the sweep ran (failed runs are rows with their message), 1 when every run failed or it was
interrupted (Ctrl-C: the finished rows are written; --resume FILE runs the others), 2 for bad
input.";

/// `sinew sweep` arguments.
#[derive(Args, Clone)]
#[command(
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true,
    after_help = EXAMPLES
)]
pub struct SweepArgs {
    #[command(subcommand)]
    merge: Option<SweepCommand>,
    /// The sweep spec (JSON): swept parameters, design, time span, metrics.
    #[arg(required = true)]
    spec: Option<PathBuf>,
    /// The model file (sympy-ode/1 JSON), or `@tutorial` (its initial state, a guess, is made
    /// consistent for every run).
    #[arg(long, default_value = TUTORIAL)]
    model: PathBuf,
    /// Worker threads (default: one per core).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    threads: Option<u32>,
    /// Run shard K of N (the runs whose index i has i % N == K).
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Run only these runs, such as `0-99,150` (within the shard).
    #[arg(long, value_name = "SEL")]
    runs: Option<String>,
    /// Keep the rows of this CSV of an interrupted sweep of the same spec and run only the missing
    /// runs; the completed CSV replaces it (or goes to --out).
    #[arg(long, value_name = "FILE.csv")]
    resume: Option<PathBuf>,
    /// Make every run's initial state consistent with the model's constraints (the spec's
    /// `make_consistent`).
    #[arg(long)]
    consistent: bool,
    /// Output CSV (default stdout).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Directory for the trajectories the spec's `trajectories` selects (`run_<i>.csv`).
    #[arg(long, value_name = "DIR")]
    trajectories: Option<PathBuf>,
}

#[derive(Subcommand, Clone)]
enum SweepCommand {
    /// Merge shard CSVs into one, checking that no run is missing or duplicated.
    Merge {
        /// The merged CSV.
        out: PathBuf,
        /// The shard CSVs.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// The number of runs of the sweep (also catches missing last runs).
        #[arg(long)]
        expect: Option<usize>,
    },
}

/// Runs `sinew sweep`.
pub fn run(args: SweepArgs) -> Result<(), Fail> {
    let fail = |e: sinew_sweep::SweepError| Fail {
        message: message(&e),
        code: e.exit_code(),
    };
    if let Some(SweepCommand::Merge {
        out,
        shards,
        expect,
    }) = args.merge
    {
        return run_merge(&out, &shards, expect).map_err(fail);
    }
    let mut job = Job::new(args.spec.expect("clap requires SPEC without a subcommand"));
    job.model = Some(args.model);
    if let Some(n) = args.threads {
        job.threads = n as usize;
    }
    if let Some(s) = &args.shard {
        job.shard = parse_shard(s).map_err(fail)?;
    }
    job.runs = args.runs;
    job.resume = args.resume;
    job.consistent = args.consistent;
    job.out = args.out;
    job.trajectories = args.trajectories;
    run_job(&job).map(drop).map_err(fail)
}
