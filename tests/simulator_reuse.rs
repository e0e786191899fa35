//! One [`Simulator`] reused across runs with different parameters and inputs gives bit-identical
//! trajectories to fresh [`simulate`] calls: no state (parameter caches, inputs, step size, failure
//! flags) leaks from one run into the next.

use sinew::import::{load_checks, load_model};
use sinew::{CompiledModel, SimOptions, Simulator, simulate};

#[test]
fn reused_simulator_is_bit_identical_to_fresh_runs() {
    let model = load_model("tests/data/arm_lever.json").expect("model");
    let checks = load_checks("tests/data/arm_lever_checks.json").expect("checks");
    let compiled = CompiledModel::new(&model).expect("compile");
    let k = compiled
        .parameter_names
        .iter()
        .position(|n| n == "k")
        .expect("the lever spring k");
    let opts = SimOptions::default();
    let mut sim = Simulator::new(&compiled);
    let mut runs = Vec::new();
    // pulse, rest, pulse with a stiffer spring, then the first again: each must match a fresh run
    for (s, stiffness) in [(1, 1.0), (0, 1.0), (1, 1.7), (1, 1.0)] {
        let mut sc = checks.scenarios[s].clone();
        let mut p = sc.parameter_values.clone().unwrap();
        p[k] *= stiffness;
        sc.parameter_values = Some(p);
        let reused = sim.simulate(&sc, &opts).expect("reused");
        let fresh = simulate(&compiled, &sc, &opts).expect("fresh");
        assert_eq!(reused.t, fresh.t, "scenario {s} x{stiffness}: sample times");
        assert_eq!(reused.x, fresh.x, "scenario {s} x{stiffness}: states");
        assert_eq!(reused.outputs, fresh.outputs, "scenario {s}: outputs");
        runs.push(reused);
    }
    assert_eq!(runs[0].x, runs[3].x, "the same run twice");
    assert_ne!(runs[0].x, runs[2].x, "the spring changed the motion");
}
