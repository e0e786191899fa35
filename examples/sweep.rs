//! Parameter sweeps from the command line: one compiled model, many runs in parallel, one CSV row
//! per run. A thin binary over the `sinew-sweep` crate (the same driver as `sinew sweep`; the spec
//! format, designs, metrics, constraints and two-lane pairs are documented there).
//!
//! ```text
//! cargo run --release --example sweep -- SPEC.json [--model FILE.json] [--threads N] [--shard K/N]
//!     [--runs SEL] [--resume FILE.csv] [--consistent] [--out results.csv] [--trajectories DIR]
//! cargo run --release --example sweep -- merge OUT.csv SHARD1.csv SHARD2.csv ... [--expect RUNS]
//! ```
//!
//! The model is the native tutorial model (its initial state, a guess, made consistent with the
//! constraints for every run's parameters) unless `--model` names a `sympy-ode/1` file. `--runs
//! 0-99,150` runs only those runs; `--resume FILE` keeps the rows of an interrupted sweep's CSV
//! and runs the missing ones. Ctrl-C stops starting runs, lets the running ones finish and writes
//! the finished rows. Exit status 0 when the sweep ran, 1 when every run failed or it was
//! interrupted, 2 for bad input.
//!
//! ## On a cluster (SLURM array)
//!
//! Shard `K` of `N` (`K` in `0..N`) runs the run indices `i` with `i % N == K`:
//!
//! ```bash
//! #!/bin/bash
//! #SBATCH --job-name=sinew-sweep
//! #SBATCH --array=0-15
//! #SBATCH --cpus-per-task=8
//! #SBATCH --time=00:30:00
//! #SBATCH --output=logs/sweep_%A_%a.log
//! ./target/release/examples/sweep spec.json --threads "$SLURM_CPUS_PER_TASK" \
//!     --shard "$SLURM_ARRAY_TASK_ID/16" --out "shards/shard_$SLURM_ARRAY_TASK_ID.csv"
//! ```
//!
//! Build once on the login node (`cargo build --release --example sweep`), submit with
//! `sbatch sweep.sh`, then merge with a dependent job or by hand:
//! `./target/release/examples/sweep merge results.csv shards/shard_*.csv --expect RUNS` (reports
//! every missing or duplicated run; rerun the missing ones with `--runs`).

use std::path::PathBuf;
use std::process::ExitCode;

use sinew_sweep::SweepError;
use sinew_sweep::command::{Job, message, parse_shard, run_job, run_merge};

const USAGE: &str = "usage: sweep SPEC.json [--model FILE.json] [--threads N] [--shard K/N] [--runs SEL] [--resume FILE.csv] [--consistent] [--out results.csv] [--trajectories DIR]\n       sweep merge OUT.csv SHARD.csv... [--expect RUNS]";

fn usage(msg: impl std::fmt::Display) -> SweepError {
    SweepError::Usage {
        message: format!("{msg}\n{USAGE}"),
    }
}

fn parse_args(argv: &[String]) -> Result<Job, SweepError> {
    let mut job = Job::new(PathBuf::new());
    let mut spec = None;
    let mut it = argv.iter();
    while let Some(a) = it.next() {
        let mut value = |flag: &str| {
            it.next()
                .cloned()
                .ok_or_else(|| usage(format!("{flag} needs a value")))
        };
        match a.as_str() {
            "--model" => job.model = Some(value("--model")?.into()),
            "--out" => job.out = Some(value("--out")?.into()),
            "--trajectories" => job.trajectories = Some(value("--trajectories")?.into()),
            "--runs" => job.runs = Some(value("--runs")?),
            "--resume" => job.resume = Some(value("--resume")?.into()),
            "--consistent" => job.consistent = true,
            "--threads" => {
                let v = value("--threads")?;
                job.threads = v.parse().ok().filter(|&n| n > 0).ok_or_else(|| {
                    usage(format!("--threads `{v}`: expected a positive integer"))
                })?;
            }
            "--shard" => job.shard = parse_shard(&value("--shard")?)?,
            f if f.starts_with("--") => return Err(usage(format!("unknown option `{f}`"))),
            _ if spec.is_none() => spec = Some(PathBuf::from(a)),
            _ => return Err(usage(format!("unexpected argument `{a}`"))),
        }
    }
    job.spec = spec.ok_or_else(|| usage("no spec file given"))?;
    Ok(job)
}

fn merge(argv: &[String]) -> Result<(), SweepError> {
    let mut files = Vec::new();
    let mut expect = None;
    let mut it = argv.iter();
    while let Some(a) = it.next() {
        if a == "--expect" {
            let v = it.next().ok_or_else(|| usage("--expect needs a value"))?;
            expect = Some(
                v.parse()
                    .map_err(|_| usage(format!("--expect `{v}`: expected a run count")))?,
            );
        } else {
            files.push(PathBuf::from(a));
        }
    }
    if files.len() < 2 {
        return Err(usage("merge needs OUT.csv and at least one shard"));
    }
    let out = files.remove(0);
    run_merge(&out, &files, expect)
}

fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let result = if argv.first().map(String::as_str) == Some("merge") {
        merge(&argv[1..])
    } else {
        parse_args(&argv).and_then(|job| run_job(&job).map(drop))
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", message(&e));
            ExitCode::from(e.exit_code())
        }
    }
}
