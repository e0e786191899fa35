//! Accuracy of the inline `exp`, `log`, `sin`, `cos`, `sincos` and `tanh` (`src/vmath.rs`) against
//! Rust's `f64` methods, measured through compiled kernels: the two-lane variant (always inline)
//! and the scalar variant compiled with `CompileOptions::inline_math`.
//!
//! Bound: **[`ULP_BOUND`] = 2 ulp**, the target. The fdlibm algorithms are documented at
//! < 1 ulp from the exact value, Cephes `tanh` at a peak relative error of 2.5e-16 (≈ 1.1 ulp), and
//! the reference (glibc) is itself within about 0.5 ulp, so 2 ulp between the two is the sum of both
//! errors with no slack for a wrong coefficient (one bad digit in a coefficient shows up as many
//! ulps on some argument among the 10^6). The maximum measured error is printed per function
//! (`cargo test -p sinew-jit --test vmath -- --nocapture`).
//!
//! Every test also checks that the two-lane results equal the scalar inline results bit for bit:
//! the same instruction sequence is emitted for one and two lanes.

use sinew_jit_testkit as common;

use common::{Rng, same, ulps};
use sinew_jit::{CompileOptions, Kernel, KernelSpec};
use sinew_sym::{Arena, Func};

/// See the module docs.
const ULP_BOUND: u64 = 2;

/// Elements per kernel call (each lane of the two-lane kernel holds `BATCH` arguments).
const BATCH: usize = 16;

/// Arguments per function (spread over the distributions each test chooses).
const SAMPLES: usize = 1_000_000;

/// A kernel `y[i] = f(x[i])`, `i < BATCH`, compiled scalar-inline and two-lane, with its own
/// evaluators; `sincos` outputs `sin` then `cos` of each element (`2·BATCH` outputs).
struct Harness {
    scalar: sinew_jit::Evaluator,
    x2: sinew_jit::EvaluatorX2,
    reference: fn(f64) -> Vec<f64>,
    name: &'static str,
    /// Max ulp seen and where.
    worst: (u64, f64),
}

#[derive(Clone, Copy)]
enum Which {
    F(Func),
    SinCos,
}

impl Harness {
    fn new(w: Which) -> Harness {
        let a = Arena::new();
        let xs: Vec<_> = (0..BATCH).map(|i| a.symbol(&format!("x{i}"))).collect();
        let outs: Vec<_> = match w {
            Which::F(f) => xs.iter().map(|&x| a.func(f, x)).collect(),
            Which::SinCos => xs.iter().flat_map(|&x| [a.sin(x), a.cos(x)]).collect(),
        };
        let spec = KernelSpec::new("f").input("x", xs).output("y", outs);
        let ir = sinew_jit::Ir::lower(&a, &spec).unwrap();
        if matches!(w, Which::SinCos) {
            assert_eq!(
                ir.op_counts().by_name("sincos"),
                BATCH,
                "sin/cos pairs fused"
            );
        }
        let k = Kernel::from_ir(
            ir,
            &CompileOptions {
                x2: true,
                inline_math: true,
                ..CompileOptions::default()
            },
        )
        .unwrap();
        let (reference, name): (fn(f64) -> Vec<f64>, &str) = match w {
            Which::F(Func::Exp) => (|x| vec![x.exp()], "exp"),
            Which::F(Func::Log) => (|x| vec![x.ln()], "log"),
            Which::F(Func::Sin) => (|x| vec![x.sin()], "sin"),
            Which::F(Func::Cos) => (|x| vec![x.cos()], "cos"),
            Which::F(Func::Tanh) => (|x| vec![x.tanh()], "tanh"),
            Which::F(Func::Asinh) => (|x| vec![sinew_sym::asinh(x)], "asinh"),
            Which::SinCos => (|x| vec![x.sin(), x.cos()], "sincos"),
            Which::F(f) => panic!("{f:?} has no inline version"),
        };
        Harness {
            scalar: k.evaluator(),
            x2: k.evaluator_x2().unwrap(),
            reference,
            name,
            worst: (0, 0.0),
        }
    }

    /// Evaluates `2·BATCH` arguments (lane 0 the first half, lane 1 the second), checks the lanes
    /// against the scalar inline kernel bit for bit and against the reference within the bound.
    fn check(&mut self, args: &[f64]) {
        assert_eq!(args.len(), 2 * BATCH);
        let (l0, l1) = args.split_at(BATCH);
        self.x2.set_lane(0, 0, l0).unwrap();
        self.x2.set_lane(1, 0, l1).unwrap();
        self.x2.run();
        let per = self.x2.output(0).len() / BATCH;
        for (lane, xs) in [l0, l1].into_iter().enumerate() {
            self.scalar.input_mut(0).copy_from_slice(xs);
            self.scalar.run();
            for (i, &x) in xs.iter().enumerate() {
                let want = (self.reference)(x);
                for (k, &w) in want.iter().enumerate() {
                    let got = self.x2.output(0)[i * per + k][lane];
                    let s = self.scalar.output(0)[i * per + k];
                    assert!(
                        same(got, s),
                        "{}({x:e}) lane {lane}: x2 {got:e} vs scalar inline {s:e}",
                        self.name
                    );
                    let u = if w.is_finite() && w != 0.0 {
                        ulps(got, w)
                    } else if same(got, w) {
                        0 // specials (NaN, ±inf, ±0, sign of zero included) must match exactly
                    } else {
                        u64::MAX
                    };
                    assert!(
                        u <= ULP_BOUND,
                        "{}({x:e}) [{k}] = {got:e}, reference {w:e}: {u} ulp",
                        self.name
                    );
                    if u > self.worst.0 {
                        self.worst = (u, x);
                    }
                }
            }
        }
    }

    /// Checks `n` arguments drawn by `gen` (rounded up to whole batches).
    fn sweep(&mut self, n: usize, mut generate: impl FnMut() -> f64) {
        let mut buf = vec![0.0; 2 * BATCH];
        for _ in 0..n.div_ceil(2 * BATCH) {
            buf.iter_mut().for_each(|x| *x = generate());
            self.check(&buf);
        }
    }

    fn report(&self) {
        eprintln!(
            "{}: max error {} ulp (at x = {:e})",
            self.name, self.worst.0, self.worst.1
        );
    }
}

/// Special and boundary arguments every function sees, in both lanes and mixed with normal ones.
fn specials() -> Vec<f64> {
    let mut v = vec![
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.5,
        2.0,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        -f64::NAN,
        f64::MAX,
        -f64::MAX,
        f64::MIN_POSITIVE,
        -f64::MIN_POSITIVE,
        5e-324,
        -5e-324,
        1e-310,
        1e-300,
        1e300,
        -1e300,
        709.782712893384,
        709.7827128933841,
        -708.3964185322641,
        -745.1332191019411,
        -745.1332191019412,
        -746.0,
        // the edges of exp's one-product scaling (-708 ≤ x ≤ 709) and of k = 1023/1024, -1022/-1023
        709.0,
        709.000_000_000_1,
        -708.0,
        -708.000_000_000_1,
        709.436_139_303_1,
        709.436_139_303_2,
        -708.742_276_613_3,
        -708.742_276_613_4,
        0.625,
        -0.625,
        0.624_999_999_999_999_9,
        22.0,
        -22.0,
        1e6,
        -1e6,
        1.000_000_000_000_1e6,
        1e7,
        1e22,
        std::f64::consts::FRAC_PI_2,
        std::f64::consts::FRAC_PI_4,
        std::f64::consts::PI,
        1e-20,
        -1e-20,
    ];
    let n = v.len();
    for i in 0..n {
        v.push(v[i] * 0.999_999_999);
    }
    v
}

/// Every special in every lane position, next to ordinary arguments (lanes in different regimes).
fn check_specials(h: &mut Harness) {
    let sp = specials();
    let mut rng = Rng(99);
    for &s in &sp {
        for pos in [0, BATCH - 1, BATCH, 2 * BATCH - 1] {
            let mut args: Vec<f64> = (0..2 * BATCH).map(|_| rng.uniform(-2.0, 2.0)).collect();
            args[pos] = s;
            h.check(&args);
        }
    }
    // All lanes special at once.
    for w in sp.chunks(2 * BATCH) {
        let mut args = w.to_vec();
        args.resize(2 * BATCH, 1.0);
        h.check(&args);
    }
}

/// A double with uniformly random bits (any sign, exponent, mantissa; NaNs and infinities rare).
fn random_bits(rng: &mut Rng) -> f64 {
    f64::from_bits(rng.next_u64())
}

#[test]
fn exp_within_bound() {
    let mut h = Harness::new(Which::F(Func::Exp));
    check_specials(&mut h);
    let mut rng = Rng(1);
    let n = SAMPLES / 4;
    h.sweep(n, || rng.uniform(-746.0, 710.0)); // whole range incl. overflow/underflow
    h.sweep(n, || rng.uniform(-2.0, 2.0));
    h.sweep(n, || rng.uniform(-745.2, -708.0)); // subnormal results
    h.sweep(n / 4, || rng.uniform(705.0, 710.0)); // around the cold path's upper edge
    h.sweep(n, || {
        rng.uniform(-1e-6, 1e-6) * rng.uniform(0.0, 1.0).powi(20)
    });
    h.report();
}

#[test]
fn log_within_bound() {
    let mut h = Harness::new(Which::F(Func::Log));
    check_specials(&mut h);
    let mut rng = Rng(2);
    let n = SAMPLES / 4;
    // Positive doubles of every magnitude, subnormals included (random bit patterns, sign cleared).
    h.sweep(n, || random_bits(&mut rng).abs());
    h.sweep(n, || rng.uniform(0.5, 2.0));
    h.sweep(n, || 1.0 + rng.uniform(-1e-6, 1e-6)); // near 1, where ln x → 0
    h.sweep(n, || random_bits(&mut rng)); // negatives → NaN, NaN → NaN
    h.report();
}

fn trig_sweeps(h: &mut Harness, seed: u64) {
    check_specials(h);
    let mut rng = Rng(seed);
    let n = SAMPLES / 5;
    h.sweep(n, || rng.uniform(-4.0, 4.0));
    h.sweep(n, || rng.uniform(-1e3, 1e3));
    h.sweep(n, || rng.uniform(-1e6, 1e6)); // the whole inline range
    // Doubles nearest to multiples of π/2 (the worst cancellation in the reduction), and their
    // neighbours.
    let near = |rng: &mut Rng| {
        let k = rng.uniform(-636_000.0, 636_000.0).round();
        let x = k * std::f64::consts::FRAC_PI_2;
        f64::from_bits((x.to_bits() as i64 + rng.below(5) as i64 - 2) as u64)
    };
    h.sweep(n, || near(&mut rng));
    // Those mixed at random with ordinary arguments: lanes that need the three-part reduction
    // next to lanes that keep the first round (each lane must still equal the one-lane result).
    h.sweep(n, || {
        if rng.below(2) == 0 {
            near(&mut rng)
        } else {
            rng.uniform(-4.0, 4.0)
        }
    });
    // Beyond the inline range (library fallback per lane) and tiny arguments.
    h.sweep(n / 2, || rng.uniform(-1e12, 1e12));
    h.sweep(n / 2, || rng.uniform(-1e-9, 1e-9));
    h.report();
}

#[test]
fn sin_within_bound() {
    trig_sweeps(&mut Harness::new(Which::F(Func::Sin)), 3);
}

#[test]
fn cos_within_bound() {
    trig_sweeps(&mut Harness::new(Which::F(Func::Cos)), 4);
}

#[test]
fn sincos_within_bound() {
    trig_sweeps(&mut Harness::new(Which::SinCos), 5);
}

#[test]
fn tanh_within_bound() {
    let mut h = Harness::new(Which::F(Func::Tanh));
    check_specials(&mut h);
    let mut rng = Rng(6);
    let n = SAMPLES / 4;
    h.sweep(n, || rng.uniform(-0.7, 0.7)); // both sides of the 0.625 switch
    h.sweep(n, || rng.uniform(-25.0, 25.0)); // up to saturation
    h.sweep(n, || rng.uniform(-1e-5, 1e-5));
    h.sweep(n, || random_bits(&mut rng));
    h.report();
}

/// Against [`sinew_sym::asinh`] (itself within 2 ulp of `f64::asinh`, `crates/sym/tests/asinh.rs`):
/// both compute `ln(1 + t)` from the same `t`, the library with `ln_1p`, the inline code with `ln`
/// and the `log1p` correction, so 2 ulp apart at most.
#[test]
fn asinh_within_bound() {
    let mut h = Harness::new(Which::F(Func::Asinh));
    check_specials(&mut h);
    let mut rng = Rng(7);
    let n = SAMPLES / 4;
    h.sweep(n, || rng.uniform(-2.0, 2.0));
    h.sweep(n, || rng.uniform(-1e-6, 1e-6)); // where ln(1 + t) needs the correction
    h.sweep(n, || {
        let e = rng.uniform(-40.0, 40.0);
        rng.uniform(-1.0, 1.0) * 2f64.powf(e) // every binade around the 2^28 switch and below
    });
    h.sweep(n, || random_bits(&mut rng));
    h.report();
}

/// The bench kernel of issue #3 (`common::tutorial_like`) has the tutorial model's operation mix,
/// and its two-lane evaluation equals the scalar inline kernel lane by lane, bit for bit, with two
/// different argument sets in the lanes.
#[test]
fn tutorial_mix_kernel_has_the_mix_and_lanes_match_scalar_inline() {
    let s = common::tutorial_like(common::TUTORIAL_FILLER, 7);
    let ir = sinew_jit::Ir::lower(&s.arena, &s.spec).unwrap();
    let c = ir.main().op_counts();
    let arith: usize = ["fadd", "fsub", "fmul", "fdiv", "fneg"]
        .iter()
        .map(|n| c.by_name(n))
        .sum::<usize>()
        + 2 * c.by_name("fma"); // a fused multiply-add is a product and a sum
    eprintln!("tutorial_like main: {arith} arithmetic; {c}");
    assert!(
        (540..=620).contains(&arith),
        "{arith} arithmetic operations"
    );
    for (name, n) in [
        ("exp", 8),
        ("sincos", 4),
        ("tanh", 2),
        ("log", 2),
        ("sqrt", 6),
    ] {
        assert_eq!(c.by_name(name), n, "{name}");
    }
    let k = Kernel::from_ir(
        ir.clone(),
        &CompileOptions {
            x2: true,
            ..CompileOptions::default()
        },
    )
    .unwrap();
    let k_inline = Kernel::from_ir(
        ir,
        &CompileOptions {
            inline_math: true,
            ..CompileOptions::default()
        },
    )
    .unwrap();
    let sets = [
        common::synthetic_inputs(&s, 3),
        common::synthetic_inputs(&s, 4),
    ];
    let mut ev2 = k.evaluator_x2().unwrap();
    for (lane, set) in sets.iter().enumerate() {
        for (i, x) in set.iter().enumerate() {
            ev2.set_lane(lane, i, x).unwrap();
        }
    }
    ev2.run();
    let mut ev = k_inline.evaluator();
    for (lane, set) in sets.iter().enumerate() {
        for (i, x) in set.iter().enumerate() {
            ev.input_mut(i).copy_from_slice(x);
        }
        ev.run();
        for j in 0..2 {
            for (e, (&pair, &scalar)) in ev2.output(j).iter().zip(ev.output(j)).enumerate() {
                assert!(scalar.is_finite());
                assert!(same(pair[lane], scalar), "output {j}[{e}] lane {lane}");
            }
        }
    }
}
