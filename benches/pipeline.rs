//! Pipeline benchmarks (placeholder).
fn main() {}
