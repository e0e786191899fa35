//! Shared test problems and scoring.
#![allow(dead_code)]
#![allow(clippy::excessive_precision)] // reference values kept as published

use sinew_ode::{MassKind, System};

/// Test Set for IVP Solvers "mixed error" significant correct digits:
/// `scd = -log10( max_i |y_i - ref_i| / (atol/rtol + |ref_i|) )`.
pub fn scd(y: &[f64], reference: &[f64], atol_over_rtol: f64) -> f64 {
    let m = y
        .iter()
        .zip(reference)
        .map(|(a, r)| (a - r).abs() / (atol_over_rtol + r.abs()))
        .fold(0.0f64, f64::max);
    -m.max(1e-300).log10()
}

/// HIRES (Test Set, hires.f), t in [0, 321.8122].
pub struct Hires;
pub const HIRES_T1: f64 = 321.8122;
pub const HIRES_Y0: [f64; 8] = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0057];
/// Reference solution at t = 321.8122 (hires.f, subroutine `solut`).
pub const HIRES_REF: [f64; 8] = [
    0.7371312573325668e-3,
    0.1442485726316185e-3,
    0.5888729740967575e-4,
    0.1175651343283149e-2,
    0.2386356198831331e-2,
    0.6238968252742796e-2,
    0.2849998395185769e-2,
    0.2850001604814231e-2,
];
impl System for Hires {
    fn dim(&self) -> usize {
        8
    }
    fn rhs(&mut self, _t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = -1.71 * y[0] + 0.43 * y[1] + 8.32 * y[2] + 0.0007;
        f[1] = 1.71 * y[0] - 8.75 * y[1];
        f[2] = -10.03 * y[2] + 0.43 * y[3] + 0.035 * y[4];
        f[3] = 8.32 * y[1] + 1.71 * y[2] - 1.12 * y[3];
        f[4] = -1.745 * y[4] + 0.43 * y[5] + 0.43 * y[6];
        f[5] = -280.0 * y[5] * y[7] + 0.69 * y[3] + 1.71 * y[4] - 0.43 * y[5] + 0.69 * y[6];
        f[6] = 280.0 * y[5] * y[7] - 1.81 * y[6];
        f[7] = -f[6];
    }
    fn jacobian(&mut self, _t: f64, y: &[f64], j: &mut [f64]) -> bool {
        j.fill(0.0);
        let mut s = |r: usize, c: usize, v: f64| j[r * 8 + c] = v;
        s(0, 0, -1.71);
        s(0, 1, 0.43);
        s(0, 2, 8.32);
        s(1, 0, 1.71);
        s(1, 1, -8.75);
        s(2, 2, -10.03);
        s(2, 3, 0.43);
        s(2, 4, 0.035);
        s(3, 1, 8.32);
        s(3, 2, 1.71);
        s(3, 3, -1.12);
        s(4, 4, -1.745);
        s(4, 5, 0.43);
        s(4, 6, 0.43);
        s(5, 3, 0.69);
        s(5, 4, 1.71);
        s(5, 5, -0.43 - 280.0 * y[7]);
        s(5, 6, 0.69);
        s(5, 7, -280.0 * y[5]);
        s(6, 5, 280.0 * y[7]);
        s(6, 6, -1.81);
        s(6, 7, 280.0 * y[5]);
        s(7, 5, -280.0 * y[7]);
        s(7, 6, 1.81);
        s(7, 7, -280.0 * y[5]);
        true
    }
}

/// VDPOL, Test Set scaled form with eps = 1e-6 (vdpol.f), t in [0, 2].
pub struct Vdpol;
pub const VDPOL_EPS: f64 = 1e-6;
pub const VDPOL_Y0: [f64; 2] = [2.0, 0.0];
/// Reference at t = 2 (vdpol.f, subroutine `solut`).
pub const VDPOL_REF: [f64; 2] = [0.1706167732170483e1, -0.8928097010247975];
impl System for Vdpol {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = y[1];
        f[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / VDPOL_EPS;
    }
    fn jacobian(&mut self, _t: f64, y: &[f64], j: &mut [f64]) -> bool {
        j[0] = 0.0;
        j[1] = 1.0;
        j[2] = (-2.0 * y[0] * y[1] - 1.0) / VDPOL_EPS;
        j[3] = (1.0 - y[0] * y[0]) / VDPOL_EPS;
        true
    }
}

/// ROBER (Test Set, rober.f), t in [0, 1e11].
pub struct Rober;
pub const ROBER_T1: f64 = 1e11;
/// Reference at t = 1e11 (rober.f, subroutine `solut`).
pub const ROBER_REF: [f64; 3] = [
    0.2083340149701255e-7,
    0.8333360770334713e-13,
    0.9999999791665050,
];
impl System for Rober {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&mut self, _t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
        f[2] = 3e7 * y[1] * y[1];
        f[1] = -f[0] - f[2];
    }
    fn jacobian(&mut self, _t: f64, y: &[f64], j: &mut [f64]) -> bool {
        j[0] = -0.04;
        j[1] = 1e4 * y[2];
        j[2] = 1e4 * y[1];
        j[6] = 0.0;
        j[7] = 6e7 * y[1];
        j[8] = 0.0;
        j[3] = 0.04;
        j[4] = -1e4 * y[2] - 6e7 * y[1];
        j[5] = -1e4 * y[1];
        true
    }
}

/// ROBER as an index-1 DAE: the third equation replaced by
/// `0 = y1 + y2 + y3 - 1` (singular constant mass matrix diag(1, 1, 0)).
pub struct RoberDae;
impl System for RoberDae {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&mut self, _t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
        f[1] = 0.04 * y[0] - 1e4 * y[1] * y[2] - 3e7 * y[1] * y[1];
        f[2] = y[0] + y[1] + y[2] - 1.0;
    }
    // Exact Jacobian: forward differences with Hairer's increment
    // sqrt(eps * 1e-5) ~ 5e-11 are far larger than y2 ~ 1e-13 late in the
    // run, and Rosenbrock methods (unlike Newton-based RADAU5) lose accuracy
    // with an inexact Jacobian.
    fn jacobian(&mut self, _t: f64, y: &[f64], j: &mut [f64]) -> bool {
        j.copy_from_slice(&[
            -0.04,
            1e4 * y[2],
            1e4 * y[1],
            0.04,
            -1e4 * y[2] - 6e7 * y[1],
            -1e4 * y[1],
            1.0,
            1.0,
            1.0,
        ]);
        true
    }
    fn mass_kind(&self) -> MassKind {
        MassKind::Constant
    }
    fn mass(&mut self, _t: f64, _x: &[f64], m: &mut [f64]) {
        m.fill(0.0);
        m[0] = 1.0;
        m[4] = 1.0;
    }
}

/// Arenstorf orbit (restricted three-body problem), Hairer–Nørsett–Wanner I.
pub struct Arenstorf;
pub const ARENSTORF_PERIOD: f64 = 17.0652165601579625588917206249;
pub const ARENSTORF_Y0: [f64; 4] = [0.994, 0.0, 0.0, -2.00158510637908252240537862224];
impl System for Arenstorf {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&mut self, _t: f64, y: &[f64], f: &mut [f64]) {
        let mu = 0.012277471;
        let mup = 1.0 - mu;
        let d1 = ((y[0] + mu).powi(2) + y[1] * y[1]).powf(1.5);
        let d2 = ((y[0] - mup).powi(2) + y[1] * y[1]).powf(1.5);
        f[0] = y[2];
        f[1] = y[3];
        f[2] = y[0] + 2.0 * y[3] - mup * (y[0] + mu) / d1 - mu * (y[0] - mup) / d2;
        f[3] = y[1] - 2.0 * y[2] - mup * y[1] / d1 - mu * y[1] / d2;
    }
}

/// Kepler problem `q'' = -q/|q|^3` with eccentricity `e`, started at
/// pericentre; period 2*pi.
pub struct Kepler;
impl System for Kepler {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&mut self, _t: f64, y: &[f64], f: &mut [f64]) {
        let r3 = (y[0] * y[0] + y[1] * y[1]).powf(1.5);
        f[0] = y[2];
        f[1] = y[3];
        f[2] = -y[0] / r3;
        f[3] = -y[1] / r3;
    }
}

pub fn kepler_y0(e: f64) -> [f64; 4] {
    [1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt()]
}

/// Exact Kepler solution at time `t` (Newton on Kepler's equation E - e sin E = t).
pub fn kepler_exact(e: f64, t: f64) -> [f64; 4] {
    let mut ea = t;
    for _ in 0..100 {
        let d = (ea - e * ea.sin() - t) / (1.0 - e * ea.cos());
        ea -= d;
        if d.abs() < 1e-16 {
            break;
        }
    }
    let (s, c) = ea.sin_cos();
    let w = (1.0 - e * e).sqrt();
    let den = 1.0 - e * c;
    [c - e, w * s, -s / den, w * c / den]
}

pub fn kepler_energy(y: &[f64]) -> f64 {
    0.5 * (y[2] * y[2] + y[3] * y[3]) - 1.0 / (y[0] * y[0] + y[1] * y[1]).sqrt()
}

pub fn kepler_angular_momentum(y: &[f64]) -> f64 {
    y[0] * y[3] - y[1] * y[2]
}

/// A stiff Test Set problem as the benches and examples run it: name, end
/// time, initial state, reference end state, the atol/rtol ratio it is
/// scored at, and its system.
pub struct Problem {
    pub name: &'static str,
    pub t1: f64,
    pub y0: &'static [f64],
    pub reference: &'static [f64],
    pub ratio: f64,
    pub make: fn() -> Box<dyn System>,
}

/// HIRES, ROBER and VDPOL (eps = 1e-6).
pub fn test_set_problems() -> [Problem; 3] {
    [
        Problem {
            name: "hires",
            t1: HIRES_T1,
            y0: &HIRES_Y0,
            reference: &HIRES_REF,
            ratio: 1e-4,
            make: || Box::new(Hires),
        },
        Problem {
            name: "rober",
            t1: ROBER_T1,
            y0: &[1.0, 0.0, 0.0],
            reference: &ROBER_REF,
            ratio: 1e-10,
            make: || Box::new(Rober),
        },
        Problem {
            name: "vdpol",
            t1: 2.0,
            y0: &VDPOL_Y0,
            reference: &VDPOL_REF,
            ratio: 1.0,
            make: || Box::new(Vdpol),
        },
    ]
}
