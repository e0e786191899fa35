//! "No allocation per simulation in the hot loop" (issue #9): a counting global allocator shows
//! that a warm [`Simulator`] or [`PairSimulator`] running into reused trajectories allocates
//! nothing per run, with and without outputs, whatever the run's parameters and schedule (the
//! runs differ, so the step sequences and sample counts of the raw solution do too).

use sinew::import::{load_checks, load_model};
use sinew::ode::Method;
use sinew::{CompiledModel, PairSimulator, SimOptions, Simulator, Trajectory};
use sinew::{InputSchedule, Scenario};

// dhat's allocator counts every allocation (without unsafe code here).
#[global_allocator]
static ALLOC: dhat::Alloc = dhat::Alloc;

/// Heap blocks allocated while `f` runs.
fn allocations_during(f: impl FnOnce()) -> u64 {
    let before = dhat::HeapStats::get().total_blocks;
    f();
    dhat::HeapStats::get().total_blocks - before
}

/// Sweep-like scenarios: the tutorial's `biceps_pulse` with the biceps level and the parameter
/// `k` (stiffness of the lever's spring) varied.
fn scenarios(model: &CompiledModel, base: &Scenario, n: usize) -> Vec<Scenario> {
    let k = model
        .parameter_names
        .iter()
        .position(|s| s == "k")
        .expect("parameter k");
    (0..n)
        .map(|i| {
            let mut sc = base.clone();
            let mut p = model.parameter_values.clone();
            p[k] *= 0.5 + 0.25 * i as f64;
            sc.parameter_values = Some(p.into());
            let s: &mut InputSchedule = sc.input_schedule.as_mut().expect("schedule");
            s.values_mut()[1][0] = 0.3 + 0.1 * i as f64;
            sc
        })
        .collect()
}

#[test]
fn warm_simulators_allocate_nothing_per_run() {
    let _profiler = dhat::Profiler::builder().testing().build();
    let model = load_model("tests/data/arm_lever.json").expect("model");
    let checks = load_checks("tests/data/arm_lever_checks.json").expect("checks");
    let compiled = CompiledModel::new(&model).expect("compile");
    let base = checks
        .scenarios
        .iter()
        .find(|s| s.scenario.name.as_deref() == Some("biceps_pulse"))
        .expect("biceps_pulse")
        .scenario
        .clone();
    let runs = scenarios(&compiled, &base, 6);
    let opts = SimOptions {
        method: Method::Tsit5,
        ..SimOptions::default()
    };
    for outputs in [true, false] {
        let mut sim = Simulator::new(&compiled).with_outputs(outputs);
        let mut out = Trajectory::default();
        // warm-up: buffers grow to the run's size
        sim.simulate_into(&runs[0], &opts, &mut out).expect("run 0");
        let n = allocations_during(|| {
            for sc in &runs[1..] {
                sim.simulate_into(sc, &opts, &mut out).expect("run");
            }
        });
        assert_eq!(
            n, 0,
            "Simulator (outputs {outputs}): {n} allocations in 5 warm runs"
        );
        assert_eq!(out.outputs.is_empty(), !outputs);
        assert_eq!(out.t.len(), base.t_eval.as_ref().map_or(0, Vec::len));

        let mut pair = PairSimulator::new(&compiled)
            .expect("two-lane kernel")
            .with_outputs(outputs);
        let [mut a, mut b] = [Trajectory::default(), Trajectory::default()];
        let [ra, rb] = pair.simulate_into([&runs[0], &runs[1]], &opts, [&mut a, &mut b]);
        ra.and(rb).expect("pair 0");
        let n = allocations_during(|| {
            for w in runs[2..].chunks(2) {
                let [ra, rb] = pair.simulate_into([&w[0], &w[1]], &opts, [&mut a, &mut b]);
                ra.and(rb).expect("pair");
            }
        });
        assert_eq!(
            n, 0,
            "PairSimulator (outputs {outputs}): {n} allocations in 2 warm pairs"
        );
        // the reused trajectories hold the last pair's runs: each equal to that run alone (the
        // step sequence is shared, so the values agree to the tolerance, not bit for bit)
        let alone = sim.simulate(&runs[5], &opts).expect("run 5 alone");
        assert_eq!(b.x.len(), alone.x.len());
        let gap =
            b.x.iter()
                .zip(&alone.x)
                .flat_map(|(p, q)| p.iter().zip(q).map(|(u, v)| (u - v).abs()))
                .fold(0.0, f64::max);
        // two solutions at rtol 1e-6, atol 1e-8 on states of order 1: each within ~1e-5 of the
        // exact solution (tests/pair.rs), so within 2e-5 of each other
        assert!(gap < 2e-5, "paired lane vs alone: {gap:e}");
    }
}
