//! Dormand–Prince 5(4) (Hairer's DOPRI5) with its 4th-order dense output.

use crate::rk54::{LastStep, Pair54, Rk54Stepper};

const C2: f64 = 0.2;
const C3: f64 = 0.3;
const C4: f64 = 0.8;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 0.2;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// The DOPRI5 pair (Hairer's coefficients and dense output).
#[derive(Debug)]
pub(crate) struct Dopri5Pair;

/// DOPRI5 state and workspace.
pub(crate) type Dopri5 = Rk54Stepper<Dopri5Pair>;

impl Pair54 for Dopri5Pair {
    const C: [f64; 4] = [C2, C3, C4, C5];
    const A: [[f64; 6]; 6] = [
        [A21, 0.0, 0.0, 0.0, 0.0, 0.0],
        [A31, A32, 0.0, 0.0, 0.0, 0.0],
        [A41, A42, A43, 0.0, 0.0, 0.0],
        [A51, A52, A53, A54, 0.0, 0.0],
        [A61, A62, A63, A64, A65, 0.0],
        [A71, 0.0, A73, A74, A75, A76],
    ];
    const E: [f64; 7] = [E1, 0.0, E3, E4, E5, E6, E7];

    /// Hairer's continuous extension `x_old + s(r1 + (1-s)(r2 + s(r3 + (1-s) r4)))`,
    /// with `d = [x_old, r1, r2, r3, r4]`.
    fn dense(h: f64, x: &[f64], x_new: &[f64], k: &[Vec<f64>; 7], d: &mut [Vec<f64>; 5]) {
        let n = x.len();
        let [k1, _, k3, k4, k5, k6, k7] = k;
        let [r0, r1, r2, r3, r4] = d;
        let (k1, k3, k4, k5, k6, k7) = (&k1[..n], &k3[..n], &k4[..n], &k5[..n], &k6[..n], &k7[..n]);
        let (r0, r1, r2, r3, r4) = (
            &mut r0[..n],
            &mut r1[..n],
            &mut r2[..n],
            &mut r3[..n],
            &mut r4[..n],
        );
        let x_new = &x_new[..n];
        for i in 0..n {
            let dx = x_new[i] - x[i];
            let bspl = h * k1[i] - dx;
            r0[i] = x[i];
            r1[i] = dx;
            r2[i] = bspl;
            r3[i] = dx - h * k7[i] - bspl;
            r4[i] =
                h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
        }
    }

    fn interpolate(s: f64, _step: &LastStep<'_>, d: &[Vec<f64>; 5], out: &mut [f64]) {
        let s1 = 1.0 - s;
        let [r0, r1, r2, r3, r4] = d;
        for i in 0..out.len() {
            out[i] = r0[i] + s * (r1[i] + s1 * (r2[i] + s * (r3[i] + s1 * r4[i])));
        }
    }
}
