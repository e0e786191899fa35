//! Call pairing in the scalar kernel (`CompileOptions::pair_calls`): two independent calls of one
//! kind run as one two-lane inline evaluation. Checked exactly: a paired call must compute what the
//! inline code computes (the scalar inline kernel, itself checked lane by lane against the two-lane
//! kernel and within 2 ulp of the library in `tests/vmath.rs`), an unpaired one what the library
//! computes; a call must never pair with one that depends on it.

use sinew_jit_testkit as common;

use common::{Rng, same, ulps};
use sinew_jit::{CompileOptions, Ir, Kernel, KernelSpec};
use sinew_sym::{Arena, Expr, Func};

/// Arguments: ordinary values of every sign and size the functions see in models, and the special
/// values (NaN, ±inf, ±0, huge trigonometric arguments that take the library fallback lane).
fn points(n_inputs: usize) -> Vec<Vec<f64>> {
    let special = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        0.0,
        -0.0,
        1e300,
        -3e7,
        710.0,
        -746.0,
        1e-310,
    ];
    let mut rng = Rng(0x5eed_f00d_9a1e);
    let mut pts = Vec::new();
    for k in 0..400 {
        pts.push(
            (0..n_inputs)
                .map(|i| match (k + i) % 4 {
                    0 if k < 40 => special[(k + 3 * i) % special.len()],
                    1 => rng.uniform(-30.0, 30.0),
                    2 => rng.uniform(1e-3, 5.0),
                    _ => rng.uniform(-1.0, 1.0),
                })
                .collect(),
        );
    }
    pts
}

struct Kernels {
    paired: Kernel,
    inline: Kernel,
    library: Kernel,
    /// The default options with chunks of 3 instructions (pairs never straddle a chunk).
    chunked: Kernel,
    ir: Ir,
}

fn kernels(a: &Arena, xs: Vec<Expr>, outs: Vec<Expr>) -> Kernels {
    let spec = KernelSpec::new("pairs").input("x", xs).output("y", outs);
    let ir = Ir::lower(a, &spec).unwrap();
    let with = |o: CompileOptions| Kernel::from_ir(ir.clone(), &o).unwrap();
    Kernels {
        paired: with(CompileOptions::default()),
        inline: with(CompileOptions {
            inline_math: true,
            ..CompileOptions::default()
        }),
        library: with(CompileOptions {
            pair_calls: false,
            ..CompileOptions::default()
        }),
        chunked: with(CompileOptions {
            chunk: 3,
            ..CompileOptions::default()
        }),
        ir,
    }
}

fn eval(k: &Kernel, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; k.outputs()[0].len];
    k.eval(&[x], &mut [&mut y]).unwrap();
    y
}

#[test]
fn fully_paired_kernel_is_the_inline_kernel() {
    let a = Arena::new();
    let xs: Vec<Expr> = (0..6).map(|i| a.symbol(&format!("x{i}"))).collect();
    let x = |i: usize| xs[i];
    // Two of each kind, independent; `sin`/`cos` of the same argument fuse into `sincos`.
    let outs = vec![
        a.func(Func::Exp, x(0)),
        a.func(Func::Exp, x(1)),
        a.func(Func::Log, x(2)),
        a.func(Func::Log, x(3)),
        a.func(Func::Tanh, x(4)),
        a.func(Func::Tanh, x(5)),
        a.sin(x(0)),
        a.cos(x(0)),
        a.sin(x(1)),
        a.cos(x(1)),
        a.sin(x(2)),
        a.sin(x(3)),
        a.cos(x(4)),
        a.cos(x(5)),
        // A chain: the outer exp depends on an inner one, so they cannot pair with each other.
        a.func(Func::Exp, a.func(Func::Exp, a.add(x(2), x(3)))),
        a.func(Func::Exp, a.mul(x(4), a.func(Func::Exp, x(5)))),
    ];
    let k = kernels(&a, xs, outs);
    assert_eq!(k.ir.main().paired_calls(), (16, 0), "{}", k.ir);
    for p in points(6) {
        let (got, inline, lib) = (
            eval(&k.paired, &p),
            eval(&k.inline, &p),
            eval(&k.library, &p),
        );
        for j in 0..got.len() {
            assert!(
                same(got[j], inline[j]),
                "output {j} at {p:?}: paired {:e} vs inline {:e}",
                got[j],
                inline[j]
            );
            // And within the inline code's 2 ulp of the library, for the single calls (the
            // chains' outer exp amplifies the inner one's error by its argument).
            if j < 14 && lib[j].is_finite() && lib[j].abs() > 1e-300 {
                assert!(ulps(got[j], lib[j]) <= 2, "output {j} at {p:?}");
            }
        }
    }
}

#[test]
fn unpaired_calls_stay_library_calls() {
    let a = Arena::new();
    let xs: Vec<Expr> = (0..3).map(|i| a.symbol(&format!("x{i}"))).collect();
    // Three independent `exp` (one pair, one left over) and a lone `log`.
    let outs = vec![
        a.func(Func::Exp, xs[0]),
        a.func(Func::Exp, xs[1]),
        a.func(Func::Exp, xs[2]),
        a.func(Func::Log, xs[0]),
    ];
    let k = kernels(&a, xs, outs);
    assert_eq!(k.ir.main().paired_calls(), (2, 2), "{}", k.ir);
    let mut from = [0usize; 2]; // outputs where the inline and library values differ: [inline, library]
    for p in points(3) {
        let (got, inline, lib) = (
            eval(&k.paired, &p),
            eval(&k.inline, &p),
            eval(&k.library, &p),
        );
        let chunked = eval(&k.chunked, &p);
        for j in 0..got.len() {
            for (tag, v) in [("paired", got[j]), ("chunked", chunked[j])] {
                assert!(
                    same(v, inline[j]) || same(v, lib[j]),
                    "{tag} output {j} at {p:?}: {v:e} is neither inline {:e} nor library {:e}",
                    inline[j],
                    lib[j]
                );
            }
            if !same(inline[j], lib[j]) {
                from[same(got[j], lib[j]) as usize] += 1;
                // The lone log is always the library's.
                if j == 3 {
                    assert!(same(got[j], lib[j]));
                }
            }
        }
    }
    // Both kinds of result occur (the pair is inline, the leftover exp and the log are not).
    assert!(from[0] > 0 && from[1] > 0, "{from:?}");
}
