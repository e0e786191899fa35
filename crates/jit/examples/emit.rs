//! Writes the C of the synthetic benchmark kernels to `benches/c/` (the gcc baseline the `eval`
//! bench links with `--features c-baseline`): `cargo run -p sinew-jit --example emit`.
//! With arguments `NODES SEED` it prints one synthetic kernel's C to stdout instead.

use sinew_jit_testkit as common;

/// The baseline kernels: (name, nodes, seed), as the benches build them.
const BASELINE: [(&str, usize, u64); 2] = [("synthetic_1k", 200, 1), ("synthetic_10k", 2000, 1)];

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let [n, seed] = &args[..] {
        let s = common::synthetic(n.parse().unwrap(), seed.parse().unwrap());
        let ir = sinew_jit::Ir::lower(&s.arena, &s.spec).unwrap();
        print!("{}", sinew_jit::emit_c(&ir));
        return;
    }
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/c");
    std::fs::create_dir_all(&dir).unwrap();
    for (name, nodes, seed) in BASELINE {
        let s = common::synthetic_named(nodes, seed, name);
        let ir = sinew_jit::Ir::lower(&s.arena, &s.spec).unwrap();
        let path = dir.join(format!("{name}.c"));
        std::fs::write(&path, sinew_jit::emit_c(&ir)).unwrap();
        println!("{}: {}", path.display(), ir.op_counts());
    }
}
