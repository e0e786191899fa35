//! Two runs integrated together on the two-lane rhs kernel ([`PairSimulator`]) against the
//! SymPy/SciPy reference trajectories and against single runs.

use sinew::import::{Checks, load_checks, load_model};
use sinew::ode::Method;
use sinew::{CompiledModel, PairSimulator, SimOptions, simulate};

fn setup() -> (Checks, CompiledModel) {
    let model = load_model("tests/data/arm_lever.json").expect("model");
    let checks = load_checks("tests/data/arm_lever_checks.json").expect("checks");
    (checks, CompiledModel::new(&model).expect("compile"))
}

fn max_err(x: &[Vec<f64>], reference: &[Vec<f64>]) -> f64 {
    assert_eq!(x.len(), reference.len());
    x.iter()
        .zip(reference)
        .flat_map(|(a, b)| a.iter().zip(b).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f64::max)
}

/// `rest` and `biceps_pulse` paired (different input schedules: the pulse lane switches at 0.5 s
/// and 1.5 s, the rest lane never) at rtol 1e-10 stay within 1e-7 of the reference, as single runs
/// do (tests/simulate_arm_lever.rs); at the default tolerances each lane is within 1e-5 (single
/// runs measure 1.0e-6 there, and pairing only tightens each lane's tolerance).
#[test]
fn paired_runs_match_the_reference() {
    let (checks, compiled) = setup();
    let mut pair = PairSimulator::new(&compiled).expect("two-lane kernel");
    let [rest_ref, pulse_ref] = [&checks.scenarios[0], &checks.scenarios[1]];
    let [rest, pulse] = [&rest_ref.scenario, &pulse_ref.scenario];
    for (opts, bound) in [
        (
            SimOptions {
                rtol: 1e-10,
                atol: 1e-12,
                ..SimOptions::default()
            },
            1e-7,
        ),
        (SimOptions::default(), 1e-5),
    ] {
        let [a, b] = pair.simulate([rest, pulse], &opts);
        let (a, b) = (a.expect("rest"), b.expect("pulse"));
        assert_eq!(a.t, b.t, "one step sequence");
        let ea = max_err(&a.x, rest_ref.x.as_ref().unwrap());
        let eb = max_err(&b.x, pulse_ref.x.as_ref().unwrap());
        assert!(
            ea <= bound && eb <= bound,
            "rtol {}: errors {ea:e}, {eb:e}",
            opts.rtol
        );
        assert_eq!(a.outputs.len(), compiled.output_names.len());
    }
}

/// The same run in both lanes: both lanes agree exactly and equal a single run bit for bit. With
/// `norm_groups = 2` each lane's error norm is its own, summed in the single run's order, so
/// identical lanes take exactly the single run's steps; and the tutorial's transcendental calls
/// all pair up (`passes::pair_calls`: 4 `sincos`, 8 `exp`, 2 `log`, 2 `tanh` in `(M, F)`), so the
/// scalar kernel evaluates every one with the same two-lane code as the `f64x2` kernel.
#[test]
fn identical_lanes_equal_a_single_run() {
    let (checks, compiled) = setup();
    let mut pair = PairSimulator::new(&compiled).expect("two-lane kernel");
    let pulse = &checks.scenarios[1].scenario;
    for opts in [
        SimOptions::default(),
        SimOptions {
            method: Method::Tsit5,
            rtol: 1e-8,
            atol: 1e-10,
            ..SimOptions::default()
        },
    ] {
        let [a, b] = pair.simulate([pulse, pulse], &opts);
        let (a, b) = (a.unwrap(), b.unwrap());
        assert_eq!(a.x, b.x);
        let single = simulate(&compiled, pulse, &opts).unwrap();
        assert_eq!(a.t, single.t, "{:?}", opts.method);
        assert_eq!(a.x, single.x, "{:?}", opts.method);
        assert_eq!(
            (a.stats.naccept, a.stats.nreject),
            (single.stats.naccept, single.stats.nreject)
        );
        assert_eq!(a.outputs, b.outputs);
        // The pair's outputs come from the two-lane outputs kernel, the single run's from the
        // scalar one, at the same states: the same IR, so they differ only where a transcendental
        // call of the scalar kernel found no partner and went to the C library (the inline
        // two-lane math is within 2 ulp of it, crate docs of sinew-jit).
        let names: Vec<&String> = a.outputs.iter().map(|(n, _)| n).collect();
        assert_eq!(
            names,
            single.outputs.iter().map(|(n, _)| n).collect::<Vec<_>>()
        );
        let mut worst: f64 = 0.0;
        for ((_, pa), (_, sa)) in a.outputs.iter().zip(&single.outputs) {
            assert_eq!(pa.len(), single.t.len());
            for (&p, &s) in pa.iter().zip(sa) {
                worst = worst.max((p - s).abs() / s.abs().max(1e-300));
            }
        }
        assert!(
            worst <= OUTPUT_RTOL,
            "{:?}: outputs differ by {worst:e}",
            opts.method
        );
    }
}

/// How far the paired and the single outputs may differ, relatively: a 2-ulp difference in a
/// transcendental (2·2⁻⁵² ≈ 4.4e-16) amplified by the few operations after it in an output
/// expression (condition numbers up to ~10 in the tutorial's musculotendon outputs).
const OUTPUT_RTOL: f64 = 1e-14;

/// Implicit methods are not paired: each run goes alone, bit-identical to `simulate`.
#[test]
fn implicit_methods_fall_back_to_single_runs() {
    let (checks, compiled) = setup();
    let mut pair = PairSimulator::new(&compiled).expect("two-lane kernel");
    let opts = SimOptions {
        method: Method::Radau5,
        ..SimOptions::default()
    };
    let [rest, pulse] = [&checks.scenarios[0].scenario, &checks.scenarios[1].scenario];
    let [a, b] = pair.simulate([rest, pulse], &opts);
    assert_eq!(a.unwrap().x, simulate(&compiled, rest, &opts).unwrap().x);
    assert_eq!(b.unwrap().x, simulate(&compiled, pulse, &opts).unwrap().x);
}

/// A run that fails does not take its partner down: with a 1e9 N·m/rad lever spring the explicit
/// method needs far more than 2,000 steps, so the pair fails and both runs are redone alone; the
/// normal run then succeeds exactly as a single run and the stiff one reports its own failure.
#[test]
fn a_failing_run_does_not_take_its_partner_down() {
    let (checks, compiled) = setup();
    let mut pair = PairSimulator::new(&compiled).expect("two-lane kernel");
    let k = compiled
        .parameter_names
        .iter()
        .position(|n| n == "k")
        .unwrap();
    let good = checks.scenarios[1].scenario.clone();
    let mut stiff = good.clone();
    let mut p = stiff
        .parameter_values
        .as_ref()
        .unwrap()
        .as_vector()
        .unwrap()
        .to_vec();
    p[k] = 1e9;
    stiff.parameter_values = Some(p.into());
    let opts = SimOptions {
        max_steps: 2_000,
        ..SimOptions::default()
    };
    let [a, b] = pair.simulate([&good, &stiff], &opts);
    assert_eq!(a.unwrap().x, simulate(&compiled, &good, &opts).unwrap().x);
    match b {
        Err(sinew::Error::Integration { partial, .. }) => assert!(!partial.t.is_empty()),
        other => panic!(
            "expected an integration failure, got {:?}",
            other.map(|t| t.t.len())
        ),
    }
}
