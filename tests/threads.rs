//! One compiled model used from many threads at once: the tutorial model (`tests/data/arm_lever.json`
//! through the importer) is compiled once, then 8 threads evaluate its kernels and the solved
//! right-hand side at 400 points and simulate both reference scenarios, all at the same time. Every
//! result must be bit-equal to the single-threaded one: the kernels are pure functions of their
//! arguments and each thread has its own evaluator buffers, so any difference would be shared
//! mutable state leaking between threads.

use std::sync::Barrier;

use sinew::Scenario;
use sinew::import::{load_checks, load_model};
use sinew::ode::{Method, System};
use sinew::{CompiledModel, ModelSystem, SimOptions, simulate};

const THREADS: usize = 8;
const POINTS: usize = 400;

/// The check points, each perturbed deterministically (±2.5e-3 in the states) so that the 400
/// points are all different.
fn points(base: &[(f64, Vec<f64>, Vec<f64>)]) -> Vec<(f64, Vec<f64>, Vec<f64>)> {
    (0..POINTS)
        .map(|k| {
            let (t, x, r) = &base[k % base.len()];
            let x = x
                .iter()
                .enumerate()
                .map(|(i, v)| v + 5e-4 * (((k * 7 + i * 13) % 11) as f64 - 5.0))
                .collect();
            (*t, x, r.clone())
        })
        .collect()
}

/// Every number one thread computes, as bit patterns: `(M, F)` and outputs at each point, the
/// solved `ẋ` and its Jacobian, then the trajectories of both scenarios with DOPRI5 and RADAU5.
fn work(
    model: &CompiledModel,
    pts: &[(f64, Vec<f64>, Vec<f64>)],
    scenarios: &[Scenario],
) -> Vec<u64> {
    let n = model.n_states();
    let p = &model.parameter_values;
    let mut bits = Vec::new();
    let mut mf = model.mass_forcing.evaluator();
    let mut ys = model.outputs.evaluator();
    for (t, x, r) in pts {
        for ev in [&mut mf, &mut ys] {
            ev.input_mut(0)[0] = *t;
            ev.input_mut(1).copy_from_slice(x);
            ev.input_mut(2).copy_from_slice(r);
            ev.input_mut(3).copy_from_slice(p);
            ev.run();
        }
        bits.extend(mf.output(0).iter().chain(mf.output(1)).map(|v| v.to_bits()));
        bits.extend(ys.output(0).iter().map(|v| v.to_bits()));
        let schedule = sinew::InputSchedule::constant(r.clone());
        let mut sys = ModelSystem::new(model, p, schedule);
        let (mut dx, mut jac) = (vec![0.0; n], vec![0.0; n * n]);
        sys.rhs(*t, x, &mut dx);
        assert!(sys.jacobian(*t, x, &mut jac));
        bits.extend(dx.iter().chain(&jac).map(|v| v.to_bits()));
    }
    for sc in scenarios {
        for method in [Method::Dopri5, Method::Radau5] {
            let opts = SimOptions {
                method,
                ..SimOptions::default()
            };
            let traj = simulate(model, sc, &opts).expect("the reference scenarios integrate");
            bits.extend(traj.t.iter().map(|v| v.to_bits()));
            bits.extend(traj.x.iter().flatten().map(|v| v.to_bits()));
            bits.extend(
                traj.outputs
                    .iter()
                    .flat_map(|(_, o)| o.iter().map(|v| v.to_bits())),
            );
        }
    }
    bits
}

#[test]
fn one_compiled_model_from_eight_threads_is_bit_identical() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data");
    let model = load_model(format!("{dir}/arm_lever.json")).unwrap();
    let checks = load_checks(format!("{dir}/arm_lever_checks.json")).unwrap();
    let compiled = CompiledModel::new(&model).unwrap();
    let base: Vec<_> = checks
        .points
        .iter()
        .map(|p| (p.t, p.x.clone(), p.r.clone()))
        .collect();
    let pts = points(&base);
    let scenarios: Vec<Scenario> = checks
        .scenarios
        .iter()
        .map(|s| s.scenario.clone())
        .collect();
    assert_eq!(scenarios.len(), 2);

    let single = work(&compiled, &pts, &scenarios);
    // 400 points × (110 M/F + outputs + 10 ẋ + 100 J) plus 4 trajectories: the check is not vacuous.
    assert!(single.len() > POINTS * 220, "{} values", single.len());

    // Each thread starts at a different point (rotated list) so that different points are
    // evaluated at the same instant; results are compared in the original order.
    let barrier = Barrier::new(THREADS);
    let results: Vec<Vec<u64>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..THREADS)
            .map(|k| {
                let (compiled, pts, scenarios, barrier) = (&compiled, &pts, &scenarios, &barrier);
                s.spawn(move || {
                    let shift = k * POINTS / THREADS;
                    let mut rotated = pts.clone();
                    rotated.rotate_left(shift);
                    barrier.wait();
                    let bits = work(compiled, &rotated, scenarios);
                    // Undo the rotation of the per-point part.
                    let per_point = (single_point_len(compiled)) * POINTS;
                    let (head, tail) = bits.split_at(per_point);
                    let mut head = head.to_vec();
                    head.rotate_right(shift * single_point_len(compiled));
                    head.extend_from_slice(tail);
                    head
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (k, r) in results.iter().enumerate() {
        assert_eq!(r.len(), single.len(), "thread {k}");
        if let Some(i) = r.iter().zip(&single).position(|(a, b)| a != b) {
            panic!(
                "thread {k} differs at value {i}: {} vs {}",
                f64::from_bits(r[i]),
                f64::from_bits(single[i])
            );
        }
    }
}

/// Values recorded per point by [`work`]: `M` (n²), `F` (n), outputs, `ẋ` (n), Jacobian (n²).
fn single_point_len(model: &CompiledModel) -> usize {
    let n = model.n_states();
    2 * n * n + 2 * n + model.output_names.len()
}
