//! Parsing and building the arm-lever tutorial model (`tests/data/arm_lever.json`, 360 KB of
//! `srepr` text) from a string already in memory, and the `srepr` parser alone on its largest
//! expression.
#![allow(
    missing_docs,
    reason = "criterion_group! generates an undocumented public function"
)]

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn arm_lever(c: &mut Criterion) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/arm_lever.json");
    let text = std::fs::read_to_string(path).expect("tests/data/arm_lever.json");
    c.bench_function("import/parse_model arm_lever", |b| {
        b.iter(|| sinew::import::parse_model(black_box(&text)).expect("valid model"))
    });
    let model = sinew::import::parse_model(&text).expect("valid model");
    let json: serde_json::Value = serde_json::from_str(&text).expect("json");
    let biggest = json["outputs"]
        .as_object()
        .expect("outputs")
        .values()
        .chain(json["forcing"].as_array().expect("forcing"))
        .filter_map(|v| v.as_str())
        .max_by_key(|s| s.len())
        .expect("an expression")
        .to_owned();
    c.bench_function("import/parse_expr largest expression", |b| {
        b.iter(|| {
            let arena = sinew::sym::Arena::new();
            sinew::import::parse_expr(&arena, black_box(&biggest), "t").expect("valid expression")
        })
    });
    drop(model);
}

criterion_group!(benches, arm_lever);
criterion_main!(benches);
