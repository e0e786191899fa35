//! Tsitouras 5(4) (Tsit5) with its free 4th-order dense output.
//!
//! Ch. Tsitouras, "Runge–Kutta pairs of order 5(4) satisfying only the
//! first column simplifying assumption", Comput. Math. Appl. 62 (2011)
//! 770–775. Seven stages, the last one first-same-as-last as in DOPRI5;
//! its coefficients were chosen to minimise the principal error of the
//! 5th-order solution rather than of the embedded 4th-order one, so for
//! the same tolerance it usually takes fewer steps than DOPRI5. The dense
//! output `x(t_old + θh) = x_old + h Σ b_i(θ) k_i` uses the paper's
//! quartic weights `b_i(θ)` and needs no extra stage. Step control is
//! DOPRI5's (Hairer's `hinit` and PI controller, β = 0.04). The tableau's
//! order conditions are checked in this module's tests.

use crate::rk54::{LastStep, Pair54, Rk54Stepper};

// Nodes `c`, stage weights `a` (row 7 = the 5th-order weights `b`, FSAL),
// the error weights `e = b - b̂` and the dense-output weights
// `b_i(θ) = Σ_j R_ij θ^j`, as f64 nearest to the paper's values (rounded
// from the 80-digit values in OrdinaryDiffEq.jl's tableau, and checked in
// 60-digit arithmetic, by `tests/tsit5_tableau.py`, which prints them).
const C2: f64 = 0.161;
const C3: f64 = 0.327;
const C4: f64 = 0.9;
const C5: f64 = 0.9800255409045097;
const A21: f64 = 0.161;
const A31: f64 = -0.008480655492356989;
const A32: f64 = 0.335480655492357;
const A41: f64 = 2.8971530571054935;
const A42: f64 = -6.359448489975075;
const A43: f64 = 4.3622954328695815;
const A51: f64 = 5.325864828439257;
const A52: f64 = -11.748883564062828;
const A53: f64 = 7.4955393428898365;
const A54: f64 = -0.09249506636175525;
const A61: f64 = 5.86145544294642;
const A62: f64 = -12.92096931784711;
const A63: f64 = 8.159367898576159;
const A64: f64 = -0.071584973281401;
const A65: f64 = -0.028269050394068383;
const A71: f64 = 0.09646076681806523;
const A72: f64 = 0.01;
const A73: f64 = 0.4798896504144996;
const A74: f64 = 1.379008574103742;
const A75: f64 = -3.290069515436081;
const A76: f64 = 2.324710524099774;
const E1: f64 = -0.0017800110522257714;
const E2: f64 = -0.0008164344596567469;
const E3: f64 = 0.007880878010261995;
const E4: f64 = -0.1447110071732629;
const E5: f64 = 0.5823571654525552;
const E6: f64 = -0.45808210592918697;
const E7: f64 = 0.015151515151515152;
const R11: f64 = 1.0;
const R12: f64 = -2.763706197274826;
const R13: f64 = 2.9132554618219126;
const R14: f64 = -1.0530884977290216;
const R22: f64 = 0.13169999999999998;
const R23: f64 = -0.2234;
const R24: f64 = 0.1017;
const R32: f64 = 3.9302962368947516;
const R33: f64 = -5.941033872131505;
const R34: f64 = 2.490627285651253;
const R42: f64 = -12.411077166933676;
const R43: f64 = 30.33818863028232;
const R44: f64 = -16.548102889244902;
const R52: f64 = 37.50931341651104;
const R53: f64 = -88.1789048947664;
const R54: f64 = 47.37952196281928;
const R62: f64 = -27.896526289197286;
const R63: f64 = 65.09189467479366;
const R64: f64 = -34.87065786149661;
const R72: f64 = 1.5;
const R73: f64 = -4.0;
const R74: f64 = 2.5;

/// The Tsit5 pair.
#[derive(Debug)]
pub(crate) struct Tsit5Pair;

/// Tsit5 state and workspace.
pub(crate) type Tsit5 = Rk54Stepper<Tsit5Pair>;

impl Pair54 for Tsit5Pair {
    const C: [f64; 4] = [C2, C3, C4, C5];
    const A: [[f64; 6]; 6] = [
        [A21, 0.0, 0.0, 0.0, 0.0, 0.0],
        [A31, A32, 0.0, 0.0, 0.0, 0.0],
        [A41, A42, A43, 0.0, 0.0, 0.0],
        [A51, A52, A53, A54, 0.0, 0.0],
        [A61, A62, A63, A64, A65, 0.0],
        [A71, A72, A73, A74, A75, A76],
    ];
    const E: [f64; 7] = [E1, E2, E3, E4, E5, E6, E7];

    /// Nothing to prepare: the dense output reads the step's stages directly.
    fn dense(_h: f64, _x: &[f64], _x_new: &[f64], _k: &[Vec<f64>; 7], _d: &mut [Vec<f64>; 5]) {}

    /// `x(t_old + θh) = x_old + h Σ_i b_i(θ) k_i` with `b_i(θ) = θ(R_i1 + θ(R_i2 + θ(R_i3 +
    /// θ R_i4)))`: seven weights per sample and seven terms per component. Building the
    /// polynomial's coefficients at every step instead (`4 × 7` terms per component) costs more
    /// than it saves at the few samples a step usually holds.
    fn interpolate(s: f64, step: &LastStep<'_>, _d: &[Vec<f64>; 5], out: &mut [f64]) {
        let horner =
            |r1: f64, r2: f64, r3: f64, r4: f64| step.h * s * (r1 + s * (r2 + s * (r3 + s * r4)));
        let w = [
            horner(R11, R12, R13, R14),
            horner(0.0, R22, R23, R24),
            horner(0.0, R32, R33, R34),
            horner(0.0, R42, R43, R44),
            horner(0.0, R52, R53, R54),
            horner(0.0, R62, R63, R64),
            horner(0.0, R72, R73, R74),
        ];
        let n = out.len();
        let x = &step.x_old[..n];
        let [k1, k2, k3, k4, k5, k6, k7] = step.k;
        let (k1, k2, k3, k4, k5, k6, k7) = (
            &k1[..n],
            &k2[..n],
            &k3[..n],
            &k4[..n],
            &k5[..n],
            &k6[..n],
            &k7[..n],
        );
        for i in 0..n {
            out[i] = x[i]
                + (w[0] * k1[i]
                    + w[1] * k2[i]
                    + w[2] * k3[i]
                    + w[3] * k4[i]
                    + w[4] * k5[i]
                    + w[5] * k6[i]
                    + w[6] * k7[i]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stage matrix (row `i` = stage `i + 1`), its nodes and the two
    /// weight vectors `b` (5th order) and `b̂ = b - e` (4th order).
    fn tableau() -> ([[f64; 7]; 7], [f64; 7], [f64; 7], [f64; 7]) {
        let mut a = [[0.0; 7]; 7];
        for (row, coeffs) in a[1..].iter_mut().zip(Tsit5Pair::A) {
            row[..6].copy_from_slice(&coeffs);
        }
        let cs = Tsit5Pair::C;
        let c = [0.0, cs[0], cs[1], cs[2], cs[3], 1.0, 1.0];
        let b = a[6];
        let e = Tsit5Pair::E;
        let bh = std::array::from_fn(|i| b[i] - e[i]);
        (a, c, b, bh)
    }

    /// The residuals of the order conditions up to `order` (≤ 5) of the
    /// weights `w`: `Σ w Φ(τ) - 1/γ(τ)` over the rooted trees `τ`.
    fn residuals(a: &[[f64; 7]; 7], c: &[f64; 7], w: &[f64; 7], order: usize) -> Vec<f64> {
        let mv = |v: &[f64; 7]| -> [f64; 7] {
            std::array::from_fn(|i| (0..7).map(|j| a[i][j] * v[j]).sum())
        };
        let pw = |p: i32| -> [f64; 7] { std::array::from_fn(|i| c[i].powi(p)) };
        let hadamard =
            |u: &[f64; 7], v: &[f64; 7]| -> [f64; 7] { std::array::from_fn(|i| u[i] * v[i]) };
        let dot = |v: &[f64; 7]| -> f64 { (0..7).map(|i| w[i] * v[i]).sum() };
        let (ac, ac2, ac3) = (mv(c), mv(&pw(2)), mv(&pw(3)));
        let aac = mv(&ac);
        let mut r = vec![
            dot(&[1.0; 7]) - 1.0,
            dot(c) - 1.0 / 2.0,
            dot(&pw(2)) - 1.0 / 3.0,
            dot(&ac) - 1.0 / 6.0,
            dot(&pw(3)) - 1.0 / 4.0,
            dot(&hadamard(c, &ac)) - 1.0 / 8.0,
            dot(&ac2) - 1.0 / 12.0,
            dot(&aac) - 1.0 / 24.0,
        ];
        if order >= 5 {
            r.extend([
                dot(&pw(4)) - 1.0 / 5.0,
                dot(&hadamard(&pw(2), &ac)) - 1.0 / 10.0,
                dot(&hadamard(&ac, &ac)) - 1.0 / 20.0,
                dot(&hadamard(c, &ac2)) - 1.0 / 15.0,
                dot(&ac3) - 1.0 / 20.0,
                dot(&hadamard(c, &aac)) - 1.0 / 30.0,
                dot(&mv(&hadamard(c, &ac))) - 1.0 / 40.0,
                dot(&mv(&ac2)) - 1.0 / 60.0,
                dot(&mv(&aac)) - 1.0 / 120.0,
            ]);
        }
        r
    }

    // Tolerance 1e-14: the residuals are sums of at most seven products of
    // coefficients below 13 in magnitude, each rounded to f64 (relative
    // error 1.1e-16), so rounding alone stays near 1e-15 (1.1e-15
    // measured); a wrong digit in any coefficient gives 1e-6 or more.
    #[test]
    fn tableau_has_order_five_with_an_embedded_order_four() {
        let (a, c, b, bh) = tableau();
        for (i, row) in a.iter().enumerate() {
            let s: f64 = row.iter().sum();
            assert!(
                (s - c[i]).abs() < 1e-14,
                "row {i} sums to {s}, c = {}",
                c[i]
            );
        }
        for (k, r) in residuals(&a, &c, &b, 5).iter().enumerate() {
            assert!(r.abs() < 1e-14, "order condition {k} of b: residual {r:e}");
        }
        for (k, r) in residuals(&a, &c, &bh, 4).iter().enumerate() {
            assert!(r.abs() < 1e-14, "order condition {k} of b̂: residual {r:e}");
        }
        // b̂ must be of order exactly 4 (else the estimate would vanish).
        let r5 = residuals(&a, &c, &bh, 5);
        assert!(r5[8..].iter().any(|r| r.abs() > 1e-6));
    }

    /// The dense weights `b_i(θ)` reduce to `b` at θ = 1 and satisfy the
    /// continuous order conditions up to 4 (`Σ b_i(θ) Φ_i(τ) = θ^ρ/γ(τ)`).
    ///
    /// Tolerance 5e-14: the weights' coefficients reach 88 in magnitude and
    /// carry the rounding of their 16-digit values, so the residuals come
    /// to ~1e-14 (7.3e-15 measured, 2.7e-15 for `b_i(1) - b_i`); a wrong
    /// digit gives 1e-6 or more.
    #[test]
    fn dense_output_has_order_four() {
        let (a, c, b, _) = tableau();
        let weights = |th: f64| -> [f64; 7] {
            let r = [
                [R11, R12, R13, R14],
                [0.0, R22, R23, R24],
                [0.0, R32, R33, R34],
                [0.0, R42, R43, R44],
                [0.0, R52, R53, R54],
                [0.0, R62, R63, R64],
                [0.0, R72, R73, R74],
            ];
            std::array::from_fn(|i| (0..4).map(|j| r[i][j] * th.powi(j as i32 + 1)).sum())
        };
        let w1 = weights(1.0);
        for i in 0..7 {
            assert!(
                (w1[i] - b[i]).abs() < 5e-14,
                "b_{}(1) = {} != {}",
                i + 1,
                w1[i],
                b[i]
            );
        }
        for th in [0.1, 0.35, 0.5, 0.8] {
            let w = weights(th);
            let mv = |v: &[f64; 7]| -> [f64; 7] {
                std::array::from_fn(|i| (0..7).map(|j| a[i][j] * v[j]).sum())
            };
            let ac = mv(&c);
            let ac2 = mv(&std::array::from_fn(|i| c[i] * c[i]));
            let aac = mv(&ac);
            let sum = |f: &dyn Fn(usize) -> f64| (0..7).map(|i| w[i] * f(i)).sum::<f64>();
            let checks = [
                (sum(&|_| 1.0), th),
                (sum(&|i| c[i]), th.powi(2) / 2.0),
                (sum(&|i| c[i] * c[i]), th.powi(3) / 3.0),
                (sum(&|i| ac[i]), th.powi(3) / 6.0),
                (sum(&|i| c[i].powi(3)), th.powi(4) / 4.0),
                (sum(&|i| c[i] * ac[i]), th.powi(4) / 8.0),
                (sum(&|i| ac2[i]), th.powi(4) / 12.0),
                (sum(&|i| aac[i]), th.powi(4) / 24.0),
            ];
            for (k, (got, want)) in checks.iter().enumerate() {
                assert!(
                    (got - want).abs() < 5e-14,
                    "θ = {th}, condition {k}: {got} vs {want}"
                );
            }
        }
    }
}
