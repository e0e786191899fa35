//! The SymPy biomechanics tutorial model (arm and lever) read from `sympy-ode/1` and evaluated
//! against the 50-digit reference values of its checks file.

use sinew::OdeModel;
use sinew::import::{Checks, PointValues, load_checks, load_model};

fn data(name: &str) -> String {
    format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn model_and_checks() -> (OdeModel, Checks) {
    let model = load_model(data("arm_lever.json")).expect("model");
    let checks = load_checks(data("arm_lever_checks.json")).expect("checks");
    checks.validate(&model).expect("checks match the model");
    (model, checks)
}

/// Largest elementwise relative difference `|a - b| / |b|` (exact zeros must be matched exactly).
fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |m: f64, (&x, &y)| {
        let d = if y == 0.0 {
            if x == 0.0 { 0.0 } else { f64::INFINITY }
        } else {
            ((x - y) / y).abs()
        };
        m.max(d)
    })
}

#[test]
fn measure() {
    let (model, checks) = model_and_checks();
    let mut worst = [0.0f64; 3];
    for p in &checks.points {
        let v = model
            .evaluate(p.t, &p.x, &p.r, &model.parameter_values)
            .unwrap();
        let PointValues {
            mass_matrix,
            forcing,
            outputs,
            ..
        } = &p.reference;
        let mm: Vec<f64> = mass_matrix.iter().flatten().copied().collect();
        let vm: Vec<f64> = v.mass_matrix.iter().flatten().copied().collect();
        worst[0] = worst[0].max(max_rel(&vm, &mm));
        worst[1] = worst[1].max(max_rel(&v.forcing, forcing));
        let refo: Vec<f64> = model
            .outputs
            .iter()
            .map(|(n, _)| *outputs.get(n).unwrap())
            .collect();
        worst[2] = worst[2].max(max_rel(&v.outputs, &refo));
        for (i, (a, b)) in v.forcing.iter().zip(forcing).enumerate() {
            if ((a - b) / b).abs() > 1e-15 {
                println!("F[{i}] {a:e} {b:e} {:e}", ((a - b) / b).abs());
            }
        }
    }
    println!("{worst:?}");
    let m = model.arena.metrics(&model.expressions());
    println!("{m:?} arena {}", model.arena.len());
}

#[test]
#[ignore = "timing; run with --release --ignored"]
fn parse_time() {
    let text = std::fs::read_to_string(data("arm_lever.json")).unwrap();
    let n = 50;
    let start = std::time::Instant::now();
    for _ in 0..n {
        std::hint::black_box(sinew::import::parse_model(&text).unwrap());
    }
    println!(
        "parse_model: {:.3} ms",
        start.elapsed().as_secs_f64() * 1e3 / n as f64
    );
}
