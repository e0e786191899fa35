//! Numbers are read exactly: 100,000 random `f64` (uniform over bit patterns, so every exponent,
//! subnormals and both zeros, the non-finite ones skipped), printed by Python's `repr` (what
//! `json.dump` writes, so what the exporter writes) and by Rust (`{:?}` and serde_json), read back
//! bit for bit through every file kind: a model's `parameter_values` and `initial_state`, a
//! scenario, a checks file and a points file (the JSON reader of `sinew eval`).
//!
//! Python (CI has python3) prints the numbers in-test from a fixed seed, with the bit pattern of
//! each beside it in hex, so the test knows which double every printed text must read as.

use std::process::Command;

use sinew::Values;
use sinew::import::{parse_checks, parse_json, parse_model, parse_scenario};

const N: usize = 100_000;

/// `(bits, repr)` of `N` random finite doubles, printed by Python.
fn python_printed() -> Vec<(u64, String)> {
    let script = format!(
        r#"
import random, struct, math
rng = random.Random(20261225)
out = []
while len(out) < {N}:
    b = rng.getrandbits(64)
    x = struct.unpack('<d', struct.pack('<Q', b))[0]
    if math.isfinite(x):
        out.append('%016x %r' % (b, x))
print('\n'.join(out))
"#
    );
    let out = Command::new("python3")
        .args(["-c", &script])
        .output()
        .expect("python3 (CI has it) prints the reference numbers");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| {
            let (bits, repr) = l.split_once(' ').unwrap();
            (u64::from_str_radix(bits, 16).unwrap(), repr.to_owned())
        })
        .collect()
}

fn check(what: &str, expected: &[u64], got: &[f64]) {
    assert_eq!(got.len(), expected.len(), "{what}: count");
    let wrong: Vec<(usize, u64, f64)> = expected
        .iter()
        .zip(got)
        .enumerate()
        .filter(|(_, (b, x))| **b != x.to_bits())
        .map(|(i, (b, x))| (i, *b, *x))
        .collect();
    assert!(
        wrong.is_empty(),
        "{what}: {} of {} misread, first: {:?} read as {:e}",
        wrong.len(),
        expected.len(),
        wrong.first().map(|w| f64::from_bits(w.1)),
        wrong.first().map_or(0.0, |w| w.2)
    );
}

/// Every file kind, with the numbers written as `texts` (JSON number literals).
fn through_every_file_kind(printer: &str, bits: &[u64], texts: &[String]) {
    let list = format!("[{}]", texts.join(", "));
    // A model with one state and N parameters: parameter_values (N), initial_state (1 each, in
    // chunks would be the same reader; the whole list goes through parameter_values).
    let params: Vec<String> = (0..bits.len())
        .map(|i| format!("\"Symbol('p{i}')\""))
        .collect();
    let model = format!(
        r#"{{"format": "sympy-ode/1", "name": "many", "time": "Symbol('t')",
        "states": ["Function('x')(Symbol('t'))"], "inputs": [], "parameters": [{}],
        "mass_matrix": [["Integer(1)"]], "forcing": ["Integer(0)"],
        "parameter_values": {list}, "initial_state": [{}]}}"#,
        params.join(", "),
        texts[0]
    );
    let m = parse_model(&model).unwrap_or_else(|e| panic!("{printer} model: {e}"));
    check(
        &format!("{printer}: model parameter_values"),
        bits,
        &m.parameter_values,
    );
    check(
        &format!("{printer}: model initial_state"),
        &bits[..1],
        &m.initial_state,
    );

    let sc = parse_scenario(&format!(
        r#"{{"initial_state": {list}, "parameter_values": {list}, "t_eval": {list},
        "input_schedule": {{"type": "piecewise_constant", "breaks": [], "values": [{list}]}}}}"#
    ))
    .unwrap_or_else(|e| panic!("{printer} scenario: {e}"));
    check(
        &format!("{printer}: scenario initial_state"),
        bits,
        sc.initial_state
            .as_ref()
            .and_then(Values::as_vector)
            .unwrap(),
    );
    check(
        &format!("{printer}: scenario parameter_values"),
        bits,
        sc.parameter_values
            .as_ref()
            .and_then(Values::as_vector)
            .unwrap(),
    );
    check(
        &format!("{printer}: scenario t_eval"),
        bits,
        sc.t_eval.as_deref().unwrap(),
    );
    check(
        &format!("{printer}: scenario input_schedule"),
        bits,
        sc.input_schedule.as_ref().unwrap().values()[0].as_slice(),
    );

    let checks = parse_checks(&format!(
        r#"{{"format": "sympy-ode-checks/1", "parameter_values": {list}, "points": []}}"#
    ))
    .unwrap_or_else(|e| panic!("{printer} checks: {e}"));
    check(
        &format!("{printer}: checks parameter_values"),
        bits,
        checks.parameter_values.as_deref().unwrap(),
    );

    let points: Vec<serde_json::Value> =
        parse_json(&format!(r#"[{{"t": 0, "x": {list}}}]"#)).unwrap();
    let x: Vec<f64> = points[0]["x"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    check(&format!("{printer}: points x"), bits, &x);
}

#[test]
fn python_and_rust_printed_floats_read_back_bit_for_bit() {
    let py = python_printed();
    assert_eq!(py.len(), N);
    let bits: Vec<u64> = py.iter().map(|(b, _)| *b).collect();
    let reprs: Vec<String> = py.iter().map(|(_, r)| r.clone()).collect();
    // Sanity of the sample: subnormals, huge and tiny exponents and negative numbers are there.
    let xs: Vec<f64> = bits.iter().map(|&b| f64::from_bits(b)).collect();
    assert!(xs.iter().any(|x| x.is_subnormal()));
    assert!(xs.iter().any(|x| x.abs() > 1e300) && xs.iter().any(|x| x.abs() < 1e-300));
    assert!(xs.iter().filter(|x| x.is_sign_negative()).count() > N / 3);
    through_every_file_kind("Python repr", &bits, &reprs);

    let debug: Vec<String> = xs.iter().map(|x| format!("{x:?}")).collect();
    through_every_file_kind("Rust {:?}", &bits, &debug);
    let serde: Vec<String> = xs
        .iter()
        .map(|x| serde_json::to_string(x).unwrap())
        .collect();
    through_every_file_kind("serde_json", &bits, &serde);
}

/// The issue's example: Python's `-0.20732335136313607` is not Rust's `-0.2073233513631361`
/// (one unit in the last place apart); both read back as the number that printed them.
#[test]
fn the_whipple_state_value_reads_back() {
    for text in ["-0.20732335136313607", "-0.2073233513631361"] {
        let sc = parse_scenario(&format!(r#"{{"initial_state": [{text}]}}"#)).unwrap();
        let x = sc
            .initial_state
            .as_ref()
            .and_then(Values::as_vector)
            .unwrap()[0];
        assert_eq!(x, text.parse::<f64>().unwrap(), "{text}");
    }
}
