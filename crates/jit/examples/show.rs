//! Prints the IR of a small kernel.
use sinew_jit::{Ir, Kernel, KernelSpec};
use sinew_sym::Arena;

fn main() {
    let a = Arena::new();
    let (q, qd) = (a.dynamic("q"), a.dynamic_derivative("q", 1));
    let (l, g, m) = (a.symbol("l"), a.symbol("g"), a.symbol("m"));
    let x = a.symbol("x");
    let e1 = a.mul(a.neg(a.div(g, l)), a.sin(q));
    let e2 = a.add(a.mul(m, a.cos(q)), a.powi(x, 5));
    let e3 = a.sub(a.sqrt(qd), a.mul(a.int(3), a.pow(x, a.float(-2.0))));
    let spec = KernelSpec::new("demo")
        .input("s", [q, qd, x])
        .params("p", [l, g, m])
        .output("f", [e1, e2, e3]);
    let ir = Ir::lower(&a, &spec).unwrap();
    println!("{ir}");
    println!("{}", ir.op_counts());
    let k = Kernel::compile(&a, &spec).unwrap();
    let mut out = [0.0; 3];
    k.eval(&[&[0.3, 2.0, 1.5], &[1.0, 9.81, 2.0]], &mut [&mut out])
        .unwrap();
    let mut out2 = [0.0; 3];
    ir.eval(&[&[0.3, 2.0, 1.5], &[1.0, 9.81, 2.0]], &mut [&mut out2])
        .unwrap();
    println!("{out:?}\n{out2:?}");
}
