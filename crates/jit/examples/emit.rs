//! Writes the C of a synthetic kernel: `cargo run -p sinew-jit --example emit NODES SEED > k.c`.

#[path = "../tests/common/mod.rs"]
mod common;

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().map_or(3000, |s| s.parse().unwrap());
    let seed: u64 = args.next().map_or(1, |s| s.parse().unwrap());
    let s = common::synthetic(n, seed);
    let ir = sinew_jit::Ir::lower(&s.arena, &s.spec).unwrap();
    print!("{}", sinew_jit::emit_c(&ir));
}
