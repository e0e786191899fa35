//! Shared test and bench support of `sinew-jit` (its tests, benches and examples depend on it):
//! a seeded PRNG, synthetic model-like kernels, ulp distances.

use sinew_jit::KernelSpec;
use sinew_sym::{Arena, Expr};

/// SplitMix64: small, seeded, good enough for synthetic models.
pub struct Rng(
    /// The state (the seed at the start).
    pub u64,
);

impl Rng {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n`.
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

/// A synthetic kernel shaped like a multibody/muscle model: `n` coordinates `q` with speeds `u`,
/// a few inputs `r`, parameters `p`, and about `nodes` intermediate expressions mixing products
/// with parameters, trigonometry of coordinate sums, square roots of squared lengths, quotients
/// and the odd `exp`, `max` or piecewise term. Outputs `f` (2n values) collect everything.
pub struct Synthetic {
    /// The expressions.
    pub arena: Arena,
    /// The kernel: inputs `t`, `x` (the `q` then the `u`), `r`, parameters `p`; its outputs.
    pub spec: KernelSpec,
    /// Lengths of the four input arrays.
    pub n_inputs: [usize; 4],
}

/// A synthetic kernel of about `nodes` intermediate expressions, named `synthetic`.
pub fn synthetic(nodes: usize, seed: u64) -> Synthetic {
    synthetic_named(nodes, seed, "synthetic")
}

/// [`synthetic`] with the kernel called `name`.
pub fn synthetic_named(nodes: usize, seed: u64, name: &str) -> Synthetic {
    let a = Arena::new();
    let mut rng = Rng(seed);
    let n = (nodes / 60).clamp(4, 64);
    let np = (nodes / 40).clamp(4, 256);
    let nr = 4;
    let t = a.time();
    let q: Vec<Expr> = (0..n).map(|i| a.dynamic(&format!("q{i}"))).collect();
    let u: Vec<Expr> = (0..n)
        .map(|i| a.dynamic_derivative(&format!("q{i}"), 1))
        .collect();
    let r: Vec<Expr> = (0..nr).map(|i| a.symbol(&format!("r{i}"))).collect();
    let p: Vec<Expr> = (0..np).map(|i| a.symbol(&format!("p{i}"))).collect();
    let mut pool: Vec<Expr> = Vec::new();
    for &qi in &q {
        pool.push(a.sin(qi));
        pool.push(a.cos(qi));
    }
    pool.extend(u.iter().copied());
    let mut unused: Vec<Expr> = Vec::new();
    let pick = |rng: &mut Rng, pool: &[Expr]| {
        // Prefer recent values, as real models chain through kinematics.
        let k = pool.len();
        let back = rng.below(k.min(64));
        pool[k - 1 - back]
    };
    for _ in 0..nodes {
        let (x, y) = (pick(&mut rng, &pool), pick(&mut rng, &pool));
        let pp = p[rng.below(np)];
        let e = match rng.below(20) {
            0..=5 => a.add(a.mul(pp, x), y),
            6..=9 => a.sub(a.mul(x, y), a.mul(pp, pick(&mut rng, &pool))),
            10..=11 => {
                let (i, j) = (rng.below(n), rng.below(n));
                let s = a.add(q[i], q[j]);
                a.add(a.mul(a.sin(s), x), a.mul(a.cos(s), y))
            }
            12..=13 => a.sqrt(a.add(a.add(a.mul(x, x), a.mul(y, y)), a.mul(pp, pp))),
            14 => a.div(x, a.add(a.int(1), a.mul(y, y))),
            15 => a.mul(a.exp(a.neg(a.mul(x, x))), pp),
            16 => a.max(a.sub(x, pp), a.int(0)),
            17 => a.mul(a.add(a.mul(p[rng.below(np)], pp), a.int(2)), x),
            18 => a.add(a.mul(r[rng.below(nr)], x), a.mul(t, a.float(0.25))),
            _ => a.select(sinew_sym::Cmp::Lt, x, pp, y, a.mul(pp, y)),
        };
        pool.push(e);
        unused.push(e);
    }
    // Every node reaches an output: chunk them into 2n sums.
    let outs = 2 * n;
    let mut sums: Vec<Vec<Expr>> = vec![Vec::new(); outs];
    for (i, e) in unused.into_iter().enumerate() {
        sums[i % outs].push(e);
    }
    let f: Vec<Expr> = sums.into_iter().map(|s| a.sum(s)).collect();
    let spec = KernelSpec::new(name)
        .input("t", [t])
        .input("x", q.iter().chain(u.iter()).copied())
        .input("r", r)
        .params("p", p)
        .output("f", f);
    Synthetic {
        arena: a,
        spec,
        n_inputs: [1, 2 * n, nr, np],
    }
}

/// Random input arrays for a synthetic kernel.
pub fn synthetic_inputs(s: &Synthetic, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = Rng(seed);
    s.n_inputs
        .iter()
        .map(|&len| (0..len).map(|_| rng.uniform(-1.0, 1.0)).collect())
        .collect()
}

/// Distance in units in the last place (adjacent doubles are 1 apart; ±0 are 0 apart).
pub fn ulps(a: f64, b: f64) -> u64 {
    let key = |x: f64| {
        let i = x.to_bits() as i64;
        if i < 0 { i64::MIN.wrapping_sub(i) } else { i }
    };
    key(a).wrapping_sub(key(b)).unsigned_abs()
}

/// Bit-identical, or both NaN (payloads may differ).
pub fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// The filler count giving [`tutorial_like`] its ≈580 arithmetic operations.
pub const TUTORIAL_FILLER: usize = 135;

/// A kernel with the operation mix of the tutorial arm model's `(M, F)` main function (issue #3):
/// about 580 arithmetic operations, 8 `exp`, 4 `sincos` (sine and cosine of one angle), 2 `tanh`,
/// 2 `log` and 6 `sqrt`, over 6 coordinates, 6 speeds, 6 excitations `r` and 40 parameters. The
/// transcendental arguments stay in a model's ranges (Gaussian force–length curves `exp(-d²/2)`
/// with `|d| ≤ 2`, softplus-like `log(1 + x²)`), so no lane meets subnormals or overflow.
/// `arith` filler nodes (about 3 operations each) chain the rest like kinematics do.
pub fn tutorial_like(arith: usize, seed: u64) -> Synthetic {
    let a = Arena::new();
    let mut rng = Rng(seed);
    let (n, np, nr) = (6, 40, 6);
    let t = a.time();
    let q: Vec<Expr> = (0..n).map(|i| a.dynamic(&format!("q{i}"))).collect();
    let u: Vec<Expr> = (0..n)
        .map(|i| a.dynamic_derivative(&format!("q{i}"), 1))
        .collect();
    let r: Vec<Expr> = (0..nr).map(|i| a.symbol(&format!("r{i}"))).collect();
    let p: Vec<Expr> = (0..np).map(|i| a.symbol(&format!("p{i}"))).collect();
    let mut pool: Vec<Expr> = u.clone();
    let pick = |rng: &mut Rng, pool: &[Expr]| {
        let k = pool.len();
        pool[k - 1 - rng.below(k.min(24))]
    };
    // Bounded filler: products with parameters, sums, and quotients by 1 + y².
    let filler = |rng: &mut Rng, pool: &mut Vec<Expr>, count: usize| {
        for _ in 0..count {
            let (x, y) = (pick(rng, pool), pick(rng, pool));
            let pp = p[rng.below(np)];
            let e = match rng.below(6) {
                0 | 1 => a.add(a.mul(pp, x), y),
                2 => a.sub(a.mul(a.mul(x, y), a.float(0.5)), a.mul(pp, x)),
                3 => a.div(x, a.add(a.int(1), a.mul(y, y))),
                4 => a.mul(a.add(a.mul(r[rng.below(nr)], x), pp), a.float(0.25)),
                _ => a.sub(a.mul(pp, y), a.mul(a.float(0.75), x)),
            };
            pool.push(e);
        }
    };
    // Four joint angles: sine and cosine of each.
    for i in 0..4 {
        let ang = a.add(q[i], a.mul(p[i], q[(i + 1) % n]));
        pool.push(a.sin(ang));
        pool.push(a.cos(ang));
    }
    filler(&mut rng, &mut pool, arith / 3);
    // Six muscle path lengths.
    // Every transcendental result also feeds an output directly (none is dead code).
    let mut lengths = Vec::new();
    for _ in 0..6 {
        let (dx, dy) = (pick(&mut rng, &pool), pick(&mut rng, &pool));
        let pp = p[rng.below(np)];
        let l = a.sqrt(a.add(a.add(a.mul(dx, dx), a.mul(dy, dy)), a.mul(pp, pp)));
        lengths.push(l);
        pool.push(l);
    }
    filler(&mut rng, &mut pool, arith / 3);
    // Eight Gaussian curves of bounded arguments (cosines of the angles minus a parameter).
    for k in 0..8 {
        let c = pool[n + 2 * (k % 4) + 1]; // a cosine
        let d = a.sub(c, p[10 + k]);
        let e = a.exp(a.mul(a.mul(d, d), a.float(-0.5)));
        lengths.push(e);
        pool.push(e);
    }
    // Two smooth steps and two softplus-like terms.
    for k in 0..2 {
        let x = pick(&mut rng, &pool);
        let th = a.tanh(a.mul(p[20 + k], x));
        lengths.push(th);
        pool.push(th);
        let y = pick(&mut rng, &pool);
        let lg = a.log(a.add(a.int(1), a.mul(y, y)));
        lengths.push(lg);
        pool.push(lg);
    }
    filler(&mut rng, &mut pool, arith - 2 * (arith / 3));
    // Outputs: a 6x6 "mass matrix" and a 6-vector "force" from the last values.
    let m: Vec<Expr> = (0..n * n)
        .map(|_| {
            let (x, y) = (pick(&mut rng, &pool), pick(&mut rng, &pool));
            a.add(x, y)
        })
        .collect();
    let tail = pool.len().saturating_sub(60);
    let mut f: Vec<Vec<Expr>> = vec![Vec::new(); n];
    for (i, &e) in pool[tail..].iter().chain(&lengths).enumerate() {
        f[i % n].push(e);
    }
    let f: Vec<Expr> = f.into_iter().map(|s| a.sum(s)).collect();
    let spec = KernelSpec::new("tutorial_like")
        .input("t", [t])
        .input("x", q.iter().chain(u.iter()).copied())
        .input("r", r)
        .params("p", p)
        .output("M", m)
        .output("F", f);
    Synthetic {
        arena: a,
        spec,
        n_inputs: [1, 2 * n, nr, np],
    }
}
