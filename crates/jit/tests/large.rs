//! A 10^5-operation kernel compiles (in chunks) and agrees with the interpreter bit for bit.
//! (Compile time is measured by the `compile` bench, not asserted here: tests are not timing-based.)

use sinew_jit_testkit as common;

use common::{same, synthetic, synthetic_inputs};
use sinew_jit::{CompileOptions, Ir, Kernel};

#[test]
fn hundred_thousand_operations_compile_in_chunks_and_agree() {
    let s = synthetic(20_000, 5);
    let ir = Ir::lower(&s.arena, &s.spec).unwrap();
    let ops = ir.op_counts().operations();
    assert!(ops >= 90_000, "{ops} operations");
    let opts = CompileOptions {
        x2: true,
        verifier: false,
        ..CompileOptions::default()
    };
    let k = Kernel::from_ir(ir.clone(), &opts).unwrap();
    assert!(k.chunks().1 > 10, "{:?}", k.chunks());
    assert!(k.scratch_len() > 0);
    let p = synthetic_inputs(&s, 9);
    let ins: Vec<&[f64]> = p.iter().map(|x| x.as_slice()).collect();
    let n = k.outputs()[0].len;
    let (mut jit, mut interp) = (vec![0.0; n], vec![0.0; n]);
    k.eval(&ins, &mut [&mut jit]).unwrap();
    ir.eval(&ins, &mut [&mut interp]).unwrap();
    assert!(jit.iter().zip(&interp).all(|(&a, &b)| same(a, b)));
    let q = synthetic_inputs(&s, 10);
    let qins: Vec<&[f64]> = q.iter().map(|x| x.as_slice()).collect();
    let mut other = vec![0.0; n];
    k.eval(&qins, &mut [&mut other]).unwrap();
    let (mut l0, mut l1) = (vec![0.0; n], vec![0.0; n]);
    k.eval_x2([&ins, &qins], [&mut [&mut l0], &mut [&mut l1]])
        .unwrap();
    assert!(l0.iter().zip(&jit).all(|(&a, &b)| same(a, b)));
    assert!(l1.iter().zip(&other).all(|(&a, &b)| same(a, b)));
}
