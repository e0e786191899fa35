//! `sinew sweep` end to end: help, exit statuses and messages for bad input, an inconsistent
//! initial state, a sweep whose every run failed, the summary line, merging with every missing
//! run reported, rerunning a selection, resuming an interrupted sweep (truncated by hand, and
//! stopped by SIGINT).

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use serde_json::{Value, json};

fn sinew(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sinew"))
        .args(args)
        .output()
        .expect("run sinew")
}

fn dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("sinew-cli-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn tmp(name: &str, content: &str) -> PathBuf {
    let p = dir().join(name);
    std::fs::write(&p, content).unwrap();
    p
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Asserts that `message` appears verbatim in `docs/errors.md`.
fn documented(message: &str) {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/errors.md"))
        .expect("docs/errors.md");
    assert!(
        doc.contains(&format!("`{message}`")) || doc.contains(&format!("`` {message} ``")),
        "docs/errors.md does not show the message as printed:\n{message}"
    );
}

/// The damped oscillator `q'' = -k q - c q'` from `q = 1` (unit mass), named `damped_oscillator`.
fn oscillator() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../sweep/tests/data/damped_oscillator.json")
}

/// A Latin hypercube of `n` runs over `k` and `c`, final `q` at t = 5.
fn lhs(n: usize) -> Value {
    json!({
        "parameters": [{"name": "k", "low": 1, "high": 10}, {"name": "c", "low": 0.1, "high": 1}],
        "design": {"kind": "latin_hypercube", "n": n, "seed": 42},
        "t_span": [0, 5], "n_samples": 11,
        "metrics": ["final:q", "final:u"]
    })
}

/// `q(t)` of the underdamped oscillator from `q = 1, u = 0`.
fn analytic_q(k: f64, c: f64, t: f64) -> f64 {
    let (a, w) = (c / 2.0, (k - c * c / 4.0).sqrt());
    (-a * t).exp() * ((w * t).cos() + a / w * (w * t).sin())
}

fn sweep_file(name: &str, spec: &Value, extra: &[&str]) -> (Output, PathBuf) {
    let spec_file = tmp(&format!("{name}.json"), &spec.to_string());
    let out = dir().join(format!("{name}.csv"));
    let model = oscillator();
    let mut args = vec![
        "sweep",
        s(&spec_file),
        "--model",
        s(&model),
        "--threads",
        "2",
    ];
    args.extend_from_slice(extra);
    if !extra.contains(&"--resume") {
        args.extend_from_slice(&["--out", s(&out)]);
    }
    let o = sinew(&args);
    (o, out)
}

#[test]
fn help_shows_examples() {
    let o = sinew(&["sweep", "--help"]);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    for needle in [
        "Examples:",
        "sinew sweep merge",
        "--resume",
        "--runs",
        "--consistent",
    ] {
        assert!(text.contains(needle), "help lacks {needle}:\n{text}");
    }
    let o = sinew(&["sweep", "merge", "--help"]);
    assert!(o.status.success());
}

/// A good sweep: exit 0, the summary line with its counts, rows that match the analytic solution.
#[test]
fn a_sweep_writes_rows_and_its_summary() {
    let (o, out) = sweep_file("good", &lhs(8), &[]);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(err.contains(": 8 ok, 0 failed"), "{err}");
    let csv = std::fs::read_to_string(out).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("run,status,message,k,c,final:q,final:u,nfev,naccept,nreject")
    );
    let mut n = 0;
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f[1], "ok");
        let (k, c, q): (f64, f64, f64) = (
            f[3].parse().unwrap(),
            f[4].parse().unwrap(),
            f[5].parse().unwrap(),
        );
        // rtol 1e-6 (the default) on |q| ≤ 1 over 5 s: global error well below 1e-4
        assert!((q - analytic_q(k, c, 5.0)).abs() < 1e-4, "{line}");
        n += 1;
    }
    assert_eq!(n, 8);
}

#[test]
fn a_misspelt_key_is_exit_2_naming_the_nearest_key() {
    let mut spec = lhs(4);
    spec["input_shedule"] = json!({"type": "piecewise_constant", "values": [[]]});
    let (o, _) = sweep_file("misspelt", &spec, &[]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(
        err.trim_end(),
        "sinew: spec: top level: unknown key `input_shedule` (did you mean `input_schedule`?)"
    );
}

/// Every run fails (a swept break time before the one it must follow): the rows are still
/// written, the summary says 0 ok, the exit status is 1 and the message quotes the first failure.
#[test]
fn a_sweep_whose_every_run_failed_exits_1() {
    let spec = json!({
        "parameters": [{"name": "break:1", "low": 0.1, "high": 0.2}],
        "design": {"kind": "grid", "points": 2},
        "t_span": [0, 1],
        "input_schedule": {"type": "piecewise_constant", "breaks": [0.5, 0.7], "values": [[], [], []]},
        "metrics": ["final:q"]
    });
    let (o, out) = sweep_file("all_failed", &spec, &[]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains(": 0 ok, 2 failed"), "{err}");
    let last = err.trim_end().lines().last().unwrap();
    let msg = last.strip_prefix("sinew: ").expect("the error line");
    assert_eq!(
        msg,
        "all 2 runs failed; the first, run 0: input_schedule.breaks[1] = 0.1 is not after breaks[0] = 0.5"
    );
    documented(msg);
    let csv = std::fs::read_to_string(out).unwrap();
    assert_eq!(csv.lines().filter(|l| l.contains(",failed,")).count(), 2);
}

/// The tutorial's SymPy export with its lever angle `q4` (a dependent coordinate) moved by
/// 0.01 rad: exit 2 before any run, naming the constraint and its residual; with `--consistent`
/// the sweep runs and gives the exported state's results (the same consistent state).
#[test]
fn an_inconsistent_initial_state_is_exit_2_unless_made_consistent() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/arm_lever.json");
    let mut model: Value = serde_json::from_str(&std::fs::read_to_string(&data).unwrap()).unwrap();
    let q4 = model["initial_state"][3].as_f64().unwrap();
    model["initial_state"][3] = json!(q4 + 0.01);
    let moved = tmp("arm_moved.json", &model.to_string());
    let spec = tmp(
        "arm_spec.json",
        &json!({
            "parameters": [{"name": "k", "low": 1, "high": 10}],
            "design": {"kind": "grid", "points": 2},
            "t_span": [0, 0.2], "n_samples": 3,
            "metrics": ["final:q1", "final:q4"]
        })
        .to_string(),
    );
    let o = sinew(&["sweep", s(&spec), "--model", s(&moved)]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(
        err.trim_end()
            .lines()
            .filter(|l| l.starts_with("sinew:"))
            .count(),
        1,
        "fails before any run: {err}"
    );
    let msg = err.lines().find_map(|l| l.strip_prefix("sinew: ")).unwrap();
    assert!(
        msg.starts_with("initial state of run 0 violates holonomic constraint")
            && msg.contains("residual")
            && msg.contains("make_consistent"),
        "{msg}"
    );
    let exported = dir().join("arm_exported.csv");
    let fixed = dir().join("arm_fixed.csv");
    let o = sinew(&[
        "sweep",
        s(&spec),
        "--model",
        s(&data),
        "--out",
        s(&exported),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = sinew(&[
        "sweep",
        s(&spec),
        "--model",
        s(&moved),
        "--consistent",
        "--out",
        s(&fixed),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let metrics = |p: &Path| -> Vec<f64> {
        let csv = std::fs::read_to_string(p).unwrap();
        csv.lines()
            .skip(1)
            .flat_map(|l| {
                let f: Vec<String> = l.split(',').map(str::to_owned).collect();
                assert_eq!(f[1], "ok", "{l}");
                [f[4].parse().unwrap(), f[5].parse().unwrap()]
            })
            .collect()
    };
    let (a, b) = (metrics(&exported), metrics(&fixed));
    assert_eq!(a.len(), 4);
    for (x, y) in a.iter().zip(&b) {
        // the same state to Newton's 1e-13 and fsolve's ~1e-12, integrated at rtol 1e-6
        assert!((x - y).abs() < 1e-6, "{x} vs {y}");
    }
}

/// Shards merged with one left out: every missing run is named (exit 2); rerunning exactly those
/// with `--runs` and merging again gives the unsharded sweep's file byte for byte.
#[test]
fn merge_reports_every_missing_run_and_runs_reruns_them() {
    let spec = lhs(10);
    let (o, whole) = sweep_file("whole", &spec, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut shards = Vec::new();
    for k in 0..3 {
        let (o, out) = sweep_file(&format!("shard{k}"), &spec, &["--shard", &format!("{k}/3")]);
        assert!(o.status.success(), "{}", stderr(&o));
        shards.push(out);
    }
    let merged = dir().join("merged.csv");
    let o = sinew(&[
        "sweep",
        "merge",
        s(&merged),
        s(&shards[0]),
        s(&shards[2]),
        "--expect",
        "10",
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    let msg = err.lines().find_map(|l| l.strip_prefix("sinew: ")).unwrap();
    assert_eq!(msg, "merge: 3 of 10 runs missing: 1, 4, 7");
    documented(msg);
    let (o, missing) = sweep_file("missing", &spec, &["--runs", "1,4,7"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = sinew(&[
        "sweep",
        "merge",
        s(&merged),
        s(&shards[0]),
        s(&shards[2]),
        s(&missing),
        "--expect",
        "10",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(merged).unwrap(),
        std::fs::read_to_string(whole).unwrap()
    );
}

/// `--resume FILE` on a sweep's CSV with rows removed runs only the missing runs and completes
/// the file to the uninterrupted sweep's, byte for byte; a CSV of another spec is refused.
#[test]
fn resume_runs_only_the_missing_runs() {
    let spec = lhs(12);
    let (o, whole) = sweep_file("resume_whole", &spec, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let full = std::fs::read_to_string(&whole).unwrap();
    let partial: String = full
        .lines()
        .enumerate()
        .filter(|(i, _)| ![2, 3, 9].contains(i))
        .map(|(_, l)| format!("{l}\n"))
        .collect();
    let part = tmp("resume_part.csv", &partial);
    let (o, _) = sweep_file("resume_whole", &spec, &["--resume", s(&part)]);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("3 of 12 runs") && err.contains("9 already done"),
        "{err}"
    );
    assert!(
        err.contains("3 runs in") && err.contains(": 3 ok, 0 failed"),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(&part).unwrap(), full);
    // another spec's file (other metrics): refused, naming the file
    let mut other = spec.clone();
    other["metrics"] = json!(["final:q"]);
    let (o, _) = sweep_file("resume_other", &other, &["--resume", s(&part)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("resume_part.csv"), "{}", stderr(&o));
}

/// SIGINT (Ctrl-C) during a long sweep: the finished rows are written, exit 1 with the
/// `interrupted` message; `--resume` then completes the file to the uninterrupted sweep's.
#[cfg(unix)]
#[test]
fn an_interrupted_sweep_resumes() {
    use std::io::{BufRead, BufReader};
    // 4,000 runs of 50 s each: seconds of work on two threads, far more than the wait below
    let mut spec = lhs(4000);
    spec["t_span"] = json!([0, 50]);
    let spec_file = tmp("interrupt.json", &spec.to_string());
    let out = dir().join("interrupt.csv");
    let model = oscillator();
    let mut child = Command::new(env!("CARGO_BIN_EXE_sinew"))
        .args([
            "sweep",
            s(&spec_file),
            "--model",
            s(&model),
            "--threads",
            "2",
            "--out",
            s(&out),
        ])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stderr.take().unwrap()).lines();
    let first = lines.next().unwrap().unwrap();
    assert!(
        first.starts_with("model damped_oscillator built"),
        "{first}"
    );
    // the handler is installed before that line is printed; let some runs finish
    std::thread::sleep(std::time::Duration::from_millis(300));
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let rest: Vec<String> = lines.map(Result::unwrap).collect();
    let status = child.wait().unwrap();
    let last = rest.last().cloned().unwrap_or_default();
    if status.success() {
        // the machine finished all 4,000 runs within the wait: nothing to resume
        assert!(last.contains("4000 ok"), "{rest:?}");
        return;
    }
    assert_eq!(status.code(), Some(1), "{rest:?}");
    let msg = last
        .strip_prefix("sinew: interrupted: ")
        .expect("interrupted");
    assert!(msg.contains(&format!("written to {}", s(&out))), "{msg}");
    assert!(msg.contains(&format!("`--resume {}`", s(&out))), "{msg}");
    let written = std::fs::read_to_string(&out).unwrap().lines().count() - 1;
    assert!(written > 0 && written < 4000, "{written} rows");
    let o = sinew(&[
        "sweep",
        s(&spec_file),
        "--model",
        s(&model),
        "--resume",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (o, whole) = sweep_file("interrupt_whole", &spec, &[]);
    assert!(o.status.success());
    assert_eq!(
        std::fs::read_to_string(out).unwrap(),
        std::fs::read_to_string(whole).unwrap()
    );
}
