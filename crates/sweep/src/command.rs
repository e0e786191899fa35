//! The command-line driver shared by `sinew sweep` and `examples/sweep.rs` (feature `cli`): read
//! the spec and the model, plan, run with a progress bar and Ctrl-C, write the CSV (and selected
//! trajectories), print a summary line; merge shard files.
//!
//! Exit statuses ([`SweepError::exit_code`]): 0 when the sweep ran (some runs may have failed:
//! their rows say why), 1 when every run failed or the sweep was interrupted (the finished rows
//! are written; `--resume FILE` runs the others), 2 for bad input.

use std::collections::BTreeMap;
use std::error::Error as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressState, ProgressStyle};
use sinew::{BuildOptions, CompiledModel, OdeModel};

use crate::csv::{format_row, header, read_rows};
use crate::error::SweepError;
use crate::merge::merge;
use crate::plan::Plan;
use crate::progress::Progress;
use crate::runner::{Control, Sweep};
use crate::select::parse_runs;
use crate::spec::Spec;
use crate::summary::Summary;

/// The model argument naming the tutorial's arm-and-lever model, derived natively.
pub const TUTORIAL: &str = "@tutorial";

/// One sweep as a command line asks for it.
#[derive(Debug, Clone, PartialEq)]
pub struct Job {
    /// The spec file (JSON).
    pub spec: PathBuf,
    /// A `sympy-ode/1` model file; `None` or [`TUTORIAL`]: the tutorial model, whose initial state
    /// is a guess and is always made consistent.
    pub model: Option<PathBuf>,
    /// Worker threads.
    pub threads: usize,
    /// Shard `k` of `n`: the runs `i % n == k`.
    pub shard: (usize, usize),
    /// Only these runs (a selection such as `0-99,150`), within the shard.
    pub runs: Option<String>,
    /// A CSV of an interrupted sweep of the same spec: its runs are kept, only the missing ones
    /// run, and the completed CSV replaces it (or goes to `out`).
    pub resume: Option<PathBuf>,
    /// Make every run's initial state consistent with the constraints (as the spec's
    /// `make_consistent`).
    pub consistent: bool,
    /// Where the CSV goes (default stdout, or the `resume` file).
    pub out: Option<PathBuf>,
    /// Where the selected runs' trajectories go (`DIR/run_<i>.csv`).
    pub trajectories: Option<PathBuf>,
}

impl Job {
    /// A job of `spec` with defaults: the tutorial model, one thread per core, no shard.
    pub fn new(spec: impl Into<PathBuf>) -> Job {
        Job {
            spec: spec.into(),
            model: None,
            threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
            shard: (0, 1),
            runs: None,
            resume: None,
            consistent: false,
            out: None,
            trajectories: None,
        }
    }
}

/// `K/N` with `0 <= K < N`.
pub fn parse_shard(text: &str) -> Result<(usize, usize), SweepError> {
    text.split_once('/')
        .and_then(|(k, n)| Some((k.parse().ok()?, n.parse().ok()?)))
        .filter(|&(k, n): &(usize, usize)| n > 0 && k < n)
        .ok_or_else(|| SweepError::Usage {
            message: format!("--shard `{text}`: expected K/N with 0 <= K < N"),
        })
}

fn read(path: &Path) -> Result<String, SweepError> {
    std::fs::read_to_string(path).map_err(|source| SweepError::Io {
        path: path.display().to_string(),
        source,
    })
}

fn write(path: &Path, text: &str) -> Result<(), SweepError> {
    std::fs::write(path, text).map_err(|source| SweepError::Io {
        path: path.display().to_string(),
        source,
    })
}

/// Runs `job`; prints a start line, a progress bar and the summary line on stderr. Returns the
/// summary, or [`SweepError::AllFailed`] / [`SweepError::Interrupted`] after writing the rows.
pub fn run_job(job: &Job) -> Result<Summary, SweepError> {
    let mut spec = Spec::parse(&read(&job.spec)?).map_err(|e| match e {
        SweepError::Parse { message } => SweepError::Parse {
            message: format!("{}: {message}", job.spec.display()),
        },
        e => e,
    })?;
    let start = Instant::now();
    let tutorial = job
        .model
        .as_deref()
        .is_none_or(|m| m == Path::new(TUTORIAL));
    let model: OdeModel = if tutorial {
        sinew::tutorial::arm_lever()?.0
    } else {
        let path = job.model.as_deref().expect("a model file");
        sinew::import::load_model(path).map_err(sinew::Error::from)?
    };
    // The tutorial model's initial state is its `fsolve` guess, made consistent for every run.
    spec.make_consistent |= job.consistent || tutorial;
    let compiled = CompiledModel::build(
        &model,
        BuildOptions {
            jacobian: spec.method()?.is_implicit(),
        },
    )?;
    let plan = Plan::new(&spec, &compiled)?;
    if plan.keeps_trajectories() && job.trajectories.is_none() {
        return Err(SweepError::Usage {
            message: "the spec keeps trajectories: give --trajectories DIR to say where they go"
                .into(),
        });
    }
    let mut runs = plan.shard(job.shard.0, job.shard.1);
    if let Some(sel) = &job.runs {
        let chosen = parse_runs(sel, plan.n_runs())?;
        runs.retain(|i| chosen.binary_search(i).is_ok());
    }
    let head = header(&plan);
    let mut kept: BTreeMap<usize, String> = BTreeMap::new();
    if let Some(file) = &job.resume {
        let (_, rows) = read_rows(&file.display().to_string(), &read(file)?, Some(&head))?;
        runs.retain(|i| !rows.contains_key(i));
        kept = rows;
    }
    // Kernels (the two-lane rhs, the outputs the metrics read) are compiled here, before the clock.
    let sweep = Sweep::new(&compiled, &plan)?;
    // Ctrl-C (installed before the start line, which tells a caller the sweep is under way):
    // stop starting runs, let the running ones finish, write what is done.
    let stop = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&stop);
    if let Err(e) = ctrlc::set_handler(move || flag.store(true, Ordering::Relaxed)) {
        eprintln!("warning: no Ctrl-C handler ({e}); an interrupt loses the sweep");
    }
    eprintln!(
        "model {} built and compiled in {:.2} s; {} of {} runs (shard {}/{}{}) on {} threads",
        model.name,
        start.elapsed().as_secs_f64(),
        runs.len(),
        plan.n_runs(),
        job.shard.0,
        job.shard.1,
        if kept.is_empty() {
            String::new()
        } else {
            format!(", {} already done", kept.len())
        },
        job.threads
    );
    let bar = progress_bar(runs.len());
    let t = Instant::now();
    let rows = sweep.run(
        &runs,
        &Control {
            threads: job.threads,
            stop: Some(&stop),
            progress: Some(&|_| bar.inc(1)),
        },
    )?;
    bar.finish_and_clear();
    let summary = Summary::of(&rows, runs.len(), t.elapsed().as_secs_f64());
    eprintln!("{summary}");
    let mut lines = kept;
    for r in &rows {
        lines.insert(r.run, format_row(r, plan.metric_names.len()));
    }
    let mut csv = head;
    csv.push('\n');
    for line in lines.values() {
        csv.push_str(line);
        csv.push('\n');
    }
    let out = job.out.as_deref().or(job.resume.as_deref());
    match out {
        Some(p) => {
            // through a temporary file: a resumed file is never left half written
            let tmp = p.with_extension("csv.partial");
            write(&tmp, &csv)?;
            std::fs::rename(&tmp, p).map_err(|source| SweepError::Io {
                path: p.display().to_string(),
                source,
            })?;
        }
        None => print!("{csv}"),
    }
    if let Some(dir) = &job.trajectories {
        write_trajectories(dir, &rows)?;
    }
    if summary.missing() > 0 {
        return Err(SweepError::Interrupted {
            done: summary.done(),
            total: summary.requested,
            missing: summary.missing(),
            out: out.map_or("stdout".into(), |p| p.display().to_string()),
        });
    }
    if summary.done() > 0 && summary.ok == 0 {
        let first = &rows[0];
        return Err(SweepError::AllFailed {
            total: summary.done(),
            run: first.run,
            message: first.failure.clone().unwrap_or_default(),
        });
    }
    Ok(summary)
}

/// The progress bar on stderr, its time estimate from the runs finished (`-` before the first).
fn progress_bar(len: usize) -> ProgressBar {
    let bar = ProgressBar::new(len as u64);
    let style = ProgressStyle::with_template(
        "{elapsed_precise} [{bar:40}] {pos}/{len} runs  {per_sec}  ETA {measured_eta}",
    )
    .unwrap_or_else(|_| ProgressStyle::default_bar())
    .with_key(
        "measured_eta",
        |state: &ProgressState, w: &mut dyn std::fmt::Write| {
            let p = Progress {
                done: state.pos() as usize,
                total: state.len().unwrap_or(0) as usize,
                elapsed: state.elapsed(),
            };
            let _ = match p.eta() {
                Some(eta) => write!(w, "{:.0} s", eta.as_secs_f64().ceil()),
                None => write!(w, "-"),
            };
        },
    )
    .progress_chars("=> ");
    bar.set_style(style);
    bar
}

fn write_trajectories(dir: &Path, rows: &[crate::Row]) -> Result<(), SweepError> {
    std::fs::create_dir_all(dir).map_err(|source| SweepError::Io {
        path: dir.display().to_string(),
        source,
    })?;
    let mut written = 0;
    for row in rows {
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
    Ok(())
}

/// Merges the shard CSVs `shards` into `out` (see [`merge`]); prints what it did on stderr.
pub fn run_merge(out: &Path, shards: &[PathBuf], expect: Option<usize>) -> Result<(), SweepError> {
    let texts = shards
        .iter()
        .map(|f| Ok((f.display().to_string(), read(f)?)))
        .collect::<Result<Vec<_>, SweepError>>()?;
    let merged = merge(&texts, expect)?;
    write(out, &merged)?;
    eprintln!(
        "merged {} rows from {} shards into {}",
        merged.lines().count() - 1,
        texts.len(),
        out.display()
    );
    Ok(())
}

/// The message of `e` on one line, with its causes.
pub fn message(e: &SweepError) -> String {
    let mut msg = e.to_string();
    let mut src = e.source();
    while let Some(s) = src {
        let s_text = s.to_string();
        if !msg.contains(&s_text) {
            msg.push_str(": ");
            msg.push_str(&s_text);
        }
        src = s.source();
    }
    msg.replace(['\n', '\r'], " ")
}
