//! One simulation repeated in a warm [`Simulator`]: the tutorial's `biceps_pulse` run (3 s, the
//! biceps excited at 0.8 from 0.5 to 1.5 s, 301 samples), states only, into a reused trajectory,
//! as a sweep runs it. Prints the time per run; it is the loop a profiler should count, since
//! building and compiling the model stay outside it. The README's per-run instruction counts are
//!
//! ```text
//! cargo build --release --example repeat_run
//! valgrind --tool=callgrind ./target/release/examples/repeat_run 200 tsit5 2e-5
//! valgrind --tool=callgrind ./target/release/examples/repeat_run 100 tsit5 2e-5
//! ```
//!
//! (the difference of the two totals over 100). Arguments: runs (default 1000), method (`dopri5`,
//! `tsit5`, `dop853`, `radau5`, `rodas5p` or `bdf`; default `tsit5`), `rtol` (default `2e-5`;
//! `atol = rtol / 100`), then `--export` to run SymPy's export (`tests/data/arm_lever.json`)
//! instead of the natively derived model.

use std::error::Error;
use std::time::Instant;

use sinew::import::{load_checks, load_model};
use sinew::ode::Method;
use sinew::{CompiledModel, SimOptions, Simulator, Trajectory};

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let runs: usize = args.first().map_or(Ok(1000), |a| a.parse())?;
    let name = args.get(1).map_or("tsit5", String::as_str);
    let method = Method::from_name(name).ok_or_else(|| format!("unknown method {name:?}"))?;
    let rtol: f64 = args.get(2).map_or(Ok(2e-5), |a| a.parse())?;
    let export = args.iter().any(|a| a == "--export");

    let root = env!("CARGO_MANIFEST_DIR");
    let model = if export {
        load_model(format!("{root}/tests/data/arm_lever.json"))?
    } else {
        sinew::tutorial::arm_lever()?.0
    };
    let compiled = CompiledModel::new(&model)?;
    let checks = load_checks(format!("{root}/tests/data/arm_lever_checks.json"))?;
    let scenario = checks
        .scenarios
        .iter()
        .find(|s| s.scenario.name.as_deref() == Some("biceps_pulse"))
        .map(|s| &s.scenario)
        .ok_or("no biceps_pulse scenario in the checks file")?;
    let opts = SimOptions {
        method,
        rtol,
        atol: rtol / 100.0,
        ..SimOptions::default()
    };
    let mut sim = Simulator::new(&compiled).with_outputs(false);
    let mut traj = Trajectory::default();
    sim.simulate_into(scenario, &opts, &mut traj)?;
    let start = Instant::now();
    for _ in 0..runs {
        sim.simulate_into(scenario, &opts, &mut traj)?;
    }
    let per_run = start.elapsed().as_secs_f64() / runs.max(1) as f64;
    let s = &traj.stats;
    println!(
        "{} {method:?} rtol {rtol:e}: {:.4} ms per run ({runs} runs); {} right-hand sides, {} steps ({} rejected)",
        if export { "export" } else { "native" },
        per_run * 1e3,
        s.nfev,
        s.naccept + s.nreject,
        s.nreject
    );
    Ok(())
}
