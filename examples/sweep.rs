//! Parameter sweeps: one compiled model, many runs in parallel, one CSV row per run.
//!
//! ```text
//! cargo run --release --example sweep -- SPEC.json [--model FILE.json] [--threads N] [--shard K/N] [--out results.csv] [--trajectories DIR]
//! cargo run --release --example sweep -- merge OUT.csv SHARD1.csv SHARD2.csv ... [--expect RUNS]
//! ```
//!
//! The model is the native tutorial model (`sinew::tutorial::arm_lever`, initial state made
//! consistent with its constraints for every run's parameters) unless `--model` names a
//! `sympy-ode/1` file. The spec:
//!
//! ```json
//! {
//!   "parameters": [
//!     {"name": "k", "low": 1, "high": 10},
//!     {"name": "level:e_biceps:1", "low": 0.2, "high": 1.0},
//!     {"name": "break:1", "low": 1.0, "high": 2.0}
//!   ],
//!   "design": {"kind": "latin_hypercube", "n": 64, "seed": 7},
//!   "t_span": [0, 3], "n_samples": 301,
//!   "input_schedule": {"type": "piecewise_constant", "breaks": [0.5, 1.5],
//!                      "values": [[0, 0], [0.8, 0], [0, 0]]},
//!   "method": "dopri5", "rtol": 1e-6, "atol": 1e-8,
//!   "metrics": ["final:q1", "max:F_T_biceps", "integral:F_M_biceps"]
//! }
//! ```
//!
//! Swept names are model parameters, `level:<input>:<segment>` (an input's value in one segment of
//! the schedule) or `break:<k>` (a break time). Designs: `{"kind": "grid", "points": 5}` (or
//! `points` per parameter; the first parameter varies slowest), `{"kind": "uniform", "n", "seed"}`,
//! `{"kind": "latin_hypercube", "n", "seed"}` (SplitMix64, so the same seed gives the same runs on
//! every machine). Samples: `t_eval`, or `n_samples` evenly spaced, or every accepted step.
//! Metrics: `final:`, `min:`, `max:`, `integral:` (trapezoid rule on the samples) of a state or
//! output. Every name is checked before the first run. A failed run is a row with status `failed`
//! and its message; the others go on. Rows are in run order and bit-for-bit independent of
//! `--threads`.
//!
//! The model is compiled once and shared by reference across the rayon threads; each worker keeps
//! one `sinew::Simulator` (kernel evaluators and integrator workspace, reset between runs, so no
//! state leaks from one run to the next and rows stay bit-identical for any thread count) and one
//! trajectory it runs into (`Simulator::simulate_into`), so a run allocates nothing but its row.
//! Outputs are evaluated only when a metric reads one, and then only those the metrics read, by a
//! kernel cut down to them (`CompiledModel::select_outputs`, compiled with the model, before the
//! clock starts); a spec that keeps trajectories evaluates all of them. Ctrl-C stops starting runs, lets the running ones
//! finish, writes the finished rows and exits with an `interrupted` error (run `merge --expect` on
//! the pieces to find the missing runs).
//! For a constrained model each run's initial state is made consistent with its parameters by
//! Newton's method on the compiled constraint kernels (`CompiledModel::consistent_state`), inside
//! the parallel loop, so geometry sweeps (the tutorial's `lC`, `dC`, …) scale like the others.
//!
//! CSV columns: `run,status,message,<swept names>,<metrics>,nfev,naccept,nreject`.
//!
//! `"lanes": 2` integrates runs in pairs on the two-lane (`f64x2`) rhs kernel
//! (`sinew::PairSimulator`, explicit methods only). Partners are neighbours in parameter space
//! (the runs sorted by the Z-order key of their design points), because similar runs take similar
//! steps: on the tutorial's 200-run `k` × biceps-level sweep the pairs need 1.7% more rhs calls
//! than the runs alone, against 6.4% for partners taken in run order. The two runs share one step
//! sequence, and a step is accepted only when each run's own error norm passes at its own
//! tolerance (`sinew::ode::Options::norm_groups`); the run left over from an odd list (the last in
//! pairing order) goes alone, and a pair whose integration fails is redone run by run. Rows still do not depend
//! on the thread count, but a run's step sequence (not its accuracy) depends on its partner, so a
//! sharded two-lane sweep pairs differently from an unsharded one.
//!
//! Full trajectories for a subset of runs: `"trajectories": {"runs": [0, 17], "every": 100}` in
//! the spec keeps runs 0 and 17 and every 100th run, written as `DIR/run_<i>.csv` (states and
//! outputs at the samples) with `--trajectories DIR`.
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
//! `./target/release/examples/sweep merge results.csv shards/shard_*.csv` (checks that no run index
//! is missing or duplicated; `--expect RUNS` also catches missing trailing runs).

use std::error::Error as _;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use sinew::{BuildOptions, CompiledModel, OdeModel};

#[path = "sweep/core.rs"]
mod core;

use core::{Plan, Spec, SweepError};

/// Parsed command line of a sweep run.
struct Args {
    spec: PathBuf,
    model: Option<PathBuf>,
    threads: usize,
    shard: (usize, usize),
    out: Option<PathBuf>,
    trajectories: Option<PathBuf>,
}

const USAGE: &str = "usage: sweep SPEC.json [--model FILE.json] [--threads N] [--shard K/N] [--out results.csv] [--trajectories DIR]\n       sweep merge OUT.csv SHARD.csv... [--expect RUNS]";

fn usage(msg: impl std::fmt::Display) -> SweepError {
    SweepError::Usage(format!("{msg}\n{USAGE}"))
}

fn parse_args(argv: &[String]) -> Result<Args, SweepError> {
    let mut args = Args {
        spec: PathBuf::new(),
        model: None,
        threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
        shard: (0, 1),
        out: None,
        trajectories: None,
    };
    let mut spec = None;
    let mut it = argv.iter();
    while let Some(a) = it.next() {
        let mut value = |flag: &str| {
            it.next()
                .cloned()
                .ok_or_else(|| usage(format!("{flag} needs a value")))
        };
        match a.as_str() {
            "--model" => args.model = Some(value("--model")?.into()),
            "--out" => args.out = Some(value("--out")?.into()),
            "--trajectories" => args.trajectories = Some(value("--trajectories")?.into()),
            "--threads" => {
                let v = value("--threads")?;
                args.threads = v.parse().ok().filter(|&n| n > 0).ok_or_else(|| {
                    usage(format!("--threads `{v}`: expected a positive integer"))
                })?;
            }
            "--shard" => {
                let v = value("--shard")?;
                let parsed = v
                    .split_once('/')
                    .and_then(|(k, n)| Some((k.parse().ok()?, n.parse().ok()?)))
                    .filter(|&(k, n): &(usize, usize)| n > 0 && k < n);
                args.shard = parsed
                    .ok_or_else(|| usage(format!("--shard `{v}`: expected K/N with 0 <= K < N")))?;
            }
            f if f.starts_with("--") => return Err(usage(format!("unknown option `{f}`"))),
            _ if spec.is_none() => spec = Some(PathBuf::from(a)),
            _ => return Err(usage(format!("unexpected argument `{a}`"))),
        }
    }
    args.spec = spec.ok_or_else(|| usage("no spec file given"))?;
    Ok(args)
}

fn read(path: &std::path::Path) -> Result<String, SweepError> {
    std::fs::read_to_string(path).map_err(|source| SweepError::Io {
        path: path.display().to_string(),
        source,
    })
}

fn write(path: &std::path::Path, text: &str) -> Result<(), SweepError> {
    std::fs::write(path, text).map_err(|source| SweepError::Io {
        path: path.display().to_string(),
        source,
    })
}

fn run_merge(argv: &[String]) -> Result<(), SweepError> {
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
    let shards = files
        .iter()
        .map(|f| Ok((f.display().to_string(), read(f)?)))
        .collect::<Result<Vec<_>, SweepError>>()?;
    let merged = core::merge(&shards, expect)?;
    write(&out, &merged)?;
    eprintln!(
        "merged {} rows from {} shards into {}",
        merged.lines().count() - 1,
        shards.len(),
        out.display()
    );
    Ok(())
}

fn run(argv: &[String]) -> Result<(), SweepError> {
    if argv.first().map(String::as_str) == Some("merge") {
        return run_merge(&argv[1..]);
    }
    let args = parse_args(argv)?;
    let spec = Spec::parse(&read(&args.spec)?).map_err(|e| match e {
        SweepError::Parse(m) => SweepError::Parse(format!("{}: {m}", args.spec.display())),
        e => e,
    })?;
    let start = Instant::now();
    let model: OdeModel = match &args.model {
        Some(path) => sinew::import::load_model(path).map_err(sinew::Error::from)?,
        None => sinew::tutorial::arm_lever()?.0,
    };
    let compiled = CompiledModel::build(
        &model,
        BuildOptions {
            jacobian: spec.method()?.is_implicit(),
        },
    )?;
    let plan = Plan::new(&spec, &compiled)?;
    if spec.lanes == Some(2) {
        // The two-lane kernel is compiled here, with the model, not inside the timed runs.
        compiled.rhs_x2()?;
    }
    if plan.keeps_trajectories() && args.trajectories.is_none() {
        return Err(usage(
            "the spec keeps trajectories: give --trajectories DIR to say where they go",
        ));
    }
    let runs = plan.shard(args.shard.0, args.shard.1);
    eprintln!(
        "model {} built and compiled in {:.2} s; {} of {} runs (shard {}/{}) on {} threads",
        model.name,
        start.elapsed().as_secs_f64(),
        runs.len(),
        plan.points.len(),
        args.shard.0,
        args.shard.1,
        args.threads
    );
    let bar = ProgressBar::new(runs.len() as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {pos}/{len} runs  {per_sec}  ETA {eta}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    // Ctrl-C: stop starting runs, let the running ones finish, write what is done.
    let stop = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&stop);
    if let Err(e) = ctrlc::set_handler(move || flag.store(true, Ordering::Relaxed)) {
        eprintln!("warning: no Ctrl-C handler ({e}); an interrupt loses the sweep");
    }
    // The kernel of the outputs the metrics read is compiled here too, before the clock starts.
    let outputs = core::SweepOutputs::new(&plan, &compiled)?;
    let t = Instant::now();
    let rows = core::run_sweep_until(
        &compiled,
        Some(&model),
        &plan,
        &outputs,
        &runs,
        args.threads,
        &|| bar.inc(1),
        &stop,
    )?;
    bar.finish_and_clear();
    let failed = rows.iter().filter(|r| r.failure.is_some()).count();
    let secs = t.elapsed().as_secs_f64();
    eprintln!(
        "{} runs in {secs:.3} s ({:.1} runs/s), {failed} failed",
        rows.len(),
        rows.len() as f64 / secs.max(1e-12)
    );
    let csv = core::to_csv(&plan, &rows);
    match &args.out {
        Some(p) => write(p, &csv)?,
        None => print!("{csv}"),
    }
    if let Some(dir) = &args.trajectories {
        std::fs::create_dir_all(dir).map_err(|source| SweepError::Io {
            path: dir.display().to_string(),
            source,
        })?;
        let mut written = 0;
        for row in &rows {
            if let Some(traj) = &row.trajectory {
                let path = dir.join(format!("run_{}.csv", row.run));
                let mut text = Vec::new();
                traj.write_csv(&mut text)
                    .and_then(|()| std::fs::write(&path, &text))
                    .map_err(|source| SweepError::Io {
                        path: path.display().to_string(),
                        source,
                    })?;
                written += 1;
            }
        }
        eprintln!("{written} trajectories written to {}", dir.display());
    }
    if rows.len() < runs.len() {
        return Err(SweepError::Interrupted {
            done: rows.len(),
            total: runs.len(),
        });
    }
    Ok(())
}

fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    match run(&argv) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let mut msg = e.to_string();
            let mut src = e.source();
            while let Some(s) = src {
                if !msg.contains(&s.to_string()) {
                    msg.push_str(&format!(": {s}"));
                }
                src = s.source();
            }
            eprintln!("error: {msg}");
            ExitCode::FAILURE
        }
    }
}
