//! One [`Simulator`] reused across runs with different parameters and inputs gives bit-identical
//! trajectories to fresh [`simulate`] calls: no state (parameter caches, inputs, step size, failure
//! flags) leaks from one run into the next.

use sinew::import::{load_checks, load_model};
use sinew::{CompiledModel, PairSimulator, SimOptions, Simulator, simulate};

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
        let mut sc = checks.scenarios[s].scenario.clone();
        let mut p = sc
            .parameter_values
            .as_ref()
            .unwrap()
            .as_vector()
            .unwrap()
            .to_vec();
        p[k] *= stiffness;
        sc.parameter_values = Some(p.into());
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

/// A simulator (one lane or two) given an output selection returns just those outputs, in the
/// selection's order, with the values the full outputs kernel computes: the same IR instructions
/// evaluate them, but a transcendental call that the full scalar kernel evaluated two at a time
/// inline may go to the math library in the smaller kernel (both within an ulp of the exact value),
/// and the tendon force curve's cancellation near zero force amplifies that ulp. Measured: no
/// difference here; over a 2,000-run Tsit5 sweep of `k` and the biceps level, the largest change of
/// the `max:F_T_biceps` metric was 7e-13 relative; the bound is 1e-12 of the output's largest
/// magnitude.
#[test]
fn output_selections_match_the_full_outputs() {
    let model = load_model("tests/data/arm_lever.json").expect("model");
    let checks = load_checks("tests/data/arm_lever_checks.json").expect("checks");
    let compiled = CompiledModel::new(&model).expect("compile");
    let names = [
        compiled.output_names[2].as_str(),
        compiled.output_names[0].as_str(),
    ];
    let selection = compiled.select_outputs(&names).expect("selection");
    assert_eq!(selection.indices(), [2, 0]);
    let pulse = &checks.scenarios[1].scenario;
    let opts = SimOptions::default();
    let full = simulate(&compiled, pulse, &opts).expect("full outputs");
    let one = Simulator::new(&compiled)
        .with_output_selection(&selection)
        .simulate(pulse, &opts)
        .expect("selected");
    // the same run in both lanes takes the single run's steps exactly (tests/pair.rs)
    let [two, _] = PairSimulator::new(&compiled)
        .expect("two-lane kernel")
        .with_output_selection(&selection)
        .simulate([pulse, pulse], &opts);
    let two = two.expect("paired");
    // `with_outputs(true)` afterwards returns to all the outputs, on one lane and on two
    let all = Simulator::new(&compiled)
        .with_output_selection(&selection)
        .with_outputs(true)
        .simulate(pulse, &opts)
        .expect("all outputs");
    assert_eq!(all.outputs, full.outputs);
    let [all2, _] = PairSimulator::new(&compiled)
        .expect("two-lane kernel")
        .with_output_selection(&selection)
        .with_outputs(true)
        .simulate([pulse, pulse], &opts);
    assert_eq!(all2.expect("paired").outputs.len(), full.outputs.len());
    for traj in [&one, &two] {
        assert_eq!(traj.x, full.x);
        let got: Vec<&str> = traj.outputs.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(got, names);
        for ((_, sel), &k) in traj.outputs.iter().zip(selection.indices()) {
            let reference = &full.outputs[k].1;
            let scale = reference.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let gap = sel
                .iter()
                .zip(reference)
                .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
            println!("{}: gap {gap:e} of scale {scale:e}", full.outputs[k].0);
            assert!(gap <= 1e-12 * scale, "{}: {gap:e}", full.outputs[k].0);
        }
    }
}
