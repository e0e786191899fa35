//! Radau IIA of order 5 following Hairer's RADAU5 (Hairer & Wanner,
//! *Solving ODEs II*, §IV.8): simplified Newton on the transformed
//! collocation system (one real and one complex `n x n` LU), Jacobian
//! reuse governed by the Newton contraction, Gustafsson's predictive
//! step-size controller, mass matrices (possibly singular: index-1 DAEs)
//! and dense output by the collocation polynomial.

#![allow(clippy::excessive_precision)] // coefficients kept exactly as published

use crate::error::Error;
use crate::jacobian::jacobian;
use crate::linalg::{ComplexLu, Lu};
use crate::mass::{Mass, floor_algebraic_scale};
use crate::stepper::{Ctx, Stepper, clamp_step, hinit, step_too_small};
use crate::system::{MassKind, System};

// T and T^-1 transforming A^-1 to diag(gamma, [[alpha, -beta], [beta, alpha]]).
const T11: f64 = 9.1232394870892942792e-02;
const T12: f64 = -0.14125529502095420843;
const T13: f64 = -3.0029194105147424492e-02;
const T21: f64 = 0.24171793270710701896;
const T22: f64 = 0.20412935229379993199;
const T23: f64 = 0.38294211275726193779;
const T31: f64 = 0.96604818261509293619;
const TI11: f64 = 4.3255798900631553510;
const TI12: f64 = 0.33919925181580986954;
const TI13: f64 = 0.54177053993587487119;
const TI21: f64 = -4.1787185915519047273;
const TI22: f64 = -0.32768282076106238708;
const TI23: f64 = 0.47662355450055045196;
const TI31: f64 = -0.50287263494578687595;
const TI32: f64 = 2.5719269498556054292;
const TI33: f64 = -0.59603920482822492497;

/// Newton iterations per step (Hairer's `NIT`).
const NIT: usize = 7;
/// Jacobian reuse threshold on the contraction (Hairer's `THET`).
const THET: f64 = 0.001;
const SAFE: f64 = 0.9;
/// Step-size ratio limits: `1/FACL <= hnew/h <= 1/FACR`.
const FACL: f64 = 5.0;
const FACR: f64 = 1.0 / 8.0;
/// Keep `h` (and the LU) when `QUOT1 <= hnew/h <= QUOT2`.
const QUOT1: f64 = 1.0;
const QUOT2: f64 = 1.2;

#[derive(Debug, Clone, Copy)]
struct Consts {
    c1: f64,
    c2: f64,
    c1m1: f64,
    c2m1: f64,
    c1mc2: f64,
    dd1: f64,
    dd2: f64,
    dd3: f64,
    u1: f64,
    alph: f64,
    beta: f64,
}

fn consts() -> Consts {
    let sq6 = 6f64.sqrt();
    let c1 = (4.0 - sq6) / 10.0;
    let c2 = (4.0 + sq6) / 10.0;
    let st9 = 9f64.cbrt();
    let u1 = 1.0 / ((6.0 + 81f64.cbrt() - st9) / 30.0);
    let alph0 = (12.0 - 81f64.cbrt() + st9) / 60.0;
    let beta0 = (81f64.cbrt() + st9) * 3f64.sqrt() / 60.0;
    let cno = alph0 * alph0 + beta0 * beta0;
    Consts {
        c1,
        c2,
        c1m1: c1 - 1.0,
        c2m1: c2 - 1.0,
        c1mc2: c1 - c2,
        dd1: -(13.0 + 7.0 * sq6) / 3.0,
        dd2: (-13.0 + 7.0 * sq6) / 3.0,
        dd3: -1.0 / 3.0,
        u1,
        alph: alph0 / cno,
        beta: beta0 / cno,
    }
}

/// Why a step attempt failed before the error test.
enum Failed {
    /// Newton diverged or was too slow: retry with `h * factor`.
    Newton(f64),
    /// A stage derivative was not finite: retry with `h / 2`.
    NonFinite(Error),
}

/// RADAU5 state and workspace.
#[derive(Debug)]
pub(crate) struct Radau5 {
    n: usize,
    t: f64,
    t_old: f64,
    h: f64,
    h_old: f64,
    h_lu: f64,
    x: Vec<f64>,
    /// `f(t, x)` at the current point.
    y0: Vec<f64>,
    z: [Vec<f64>; 3],
    w: [Vec<f64>; 3],
    fz: [Vec<f64>; 3],
    mw: [Vec<f64>; 3],
    cont: [Vec<f64>; 4],
    scal: Vec<f64>,
    /// Algebraic components of a constant mass (zero columns of `M`): their
    /// error scale is floored at the round-off of the state.
    algebraic: Vec<bool>,
    any_algebraic: bool,
    tmp: Vec<f64>,
    tmp2: Vec<f64>,
    jac: Vec<f64>,
    mstage: Vec<f64>,
    mass: Mass,
    e1: Lu,
    e2: ComplexLu,
    rtol: Vec<f64>,
    atol: Vec<f64>,
    fnewt: f64,
    faccon: f64,
    theta: f64,
    hacc: f64,
    erracc: f64,
    first: bool,
    reject: bool,
    caljac: bool,
    need_jac: bool,
    need_lu: bool,
    nsing: usize,
    last_fail: Option<Error>,
    k: Consts,
}

impl Radau5 {
    pub(crate) fn new(n: usize) -> Self {
        let v = || vec![0.0; n];
        Self {
            n,
            t: 0.0,
            t_old: 0.0,
            h: 0.0,
            h_old: 0.0,
            h_lu: f64::NAN,
            x: v(),
            y0: v(),
            z: std::array::from_fn(|_| v()),
            w: std::array::from_fn(|_| v()),
            fz: std::array::from_fn(|_| v()),
            mw: std::array::from_fn(|_| v()),
            cont: std::array::from_fn(|_| v()),
            scal: v(),
            algebraic: vec![false; n],
            any_algebraic: false,
            tmp: v(),
            tmp2: v(),
            jac: vec![0.0; n * n],
            mstage: vec![0.0; n * n],
            mass: Mass::new(n),
            e1: Lu::new(n),
            e2: ComplexLu::new(n),
            rtol: v(),
            atol: v(),
            fnewt: 0.0,
            faccon: 1.0,
            theta: 0.0,
            hacc: 0.0,
            erracc: 0.0,
            first: true,
            reject: false,
            caljac: false,
            need_jac: true,
            need_lu: true,
            nsing: 0,
            last_fail: None,
            k: consts(),
        }
    }

    fn update_scal(&mut self) {
        for i in 0..self.n {
            self.scal[i] = self.atol[i] + self.rtol[i] * self.x[i].abs();
        }
        if self.any_algebraic {
            floor_algebraic_scale(&mut self.scal, &self.algebraic, &self.x);
        }
    }

    /// Factor `E1 = (gamma/h) M - J` and `E2 = ((alpha + i beta)/h) M - J`.
    fn factor(&mut self, ctx: &mut Ctx<'_>, h: f64) -> Result<(), usize> {
        let k = self.k;
        let n = self.n;
        let fac1 = k.u1 / h;
        let alphn = k.alph / h;
        let betan = k.beta / h;
        for i in 0..n {
            for j in 0..n {
                let m = self.mass.at(i, j);
                let jij = self.jac[i * n + j];
                self.e1.a[i * n + j] = fac1 * m - jij;
                self.e2.re[i * n + j] = alphn * m - jij;
                self.e2.im[i * n + j] = betan * m;
            }
        }
        ctx.stats.nlu += 2;
        // Equilibrated by the error weights at the step start (see `linalg::equilibrate`).
        self.e1.factor_equilibrated(&self.scal)?;
        self.e2.factor_equilibrated(&self.scal)?;
        self.h_lu = h;
        Ok(())
    }

    /// One simplified-Newton solve of the collocation system for step `h`.
    /// On success `z` holds the stage increments and the return value is
    /// the number of iterations.
    fn newton<S: System + ?Sized>(
        &mut self,
        ctx: &mut Ctx<'_>,
        sys: &mut S,
        h: f64,
        t_new: f64,
    ) -> Result<usize, Failed> {
        let k = self.k;
        let n = self.n;
        // Starting values: extrapolated collocation polynomial of the last step.
        if self.first {
            for s in 0..3 {
                self.z[s].fill(0.0);
                self.w[s].fill(0.0);
            }
        } else {
            let c3q = h / self.h_old;
            let c1q = k.c1 * c3q;
            let c2q = k.c2 * c3q;
            for i in 0..n {
                let (ak1, ak2, ak3) = (self.cont[1][i], self.cont[2][i], self.cont[3][i]);
                let z1 = c1q * (ak1 + (c1q - k.c2m1) * (ak2 + (c1q - k.c1m1) * ak3));
                let z2 = c2q * (ak1 + (c2q - k.c2m1) * (ak2 + (c2q - k.c1m1) * ak3));
                let z3 = c3q * (ak1 + (c3q - k.c2m1) * (ak2 + (c3q - k.c1m1) * ak3));
                self.z[0][i] = z1;
                self.z[1][i] = z2;
                self.z[2][i] = z3;
                self.w[0][i] = TI11 * z1 + TI12 * z2 + TI13 * z3;
                self.w[1][i] = TI21 * z1 + TI22 * z2 + TI23 * z3;
                self.w[2][i] = TI31 * z1 + TI32 * z2 + TI33 * z3;
            }
        }
        self.faccon = self.faccon.max(f64::EPSILON).powf(0.8);
        self.theta = THET;
        let fac1 = k.u1 / h;
        let alphn = k.alph / h;
        let betan = k.beta / h;
        let ts = [self.t + k.c1 * h, self.t + k.c2 * h, t_new];
        let mut newt = 0;
        let mut dynold = 0.0f64;
        let mut thqold = 0.0f64;
        loop {
            if newt >= NIT {
                return Err(Failed::Newton(0.5));
            }
            let state_mass = self.mass.kind() == MassKind::StateDependent;
            if state_mass {
                // Stage derivatives K = (A^-1 x I) Z / h = (T Lambda W) / h.
                for i in 0..n {
                    let (w1, w2, w3) = (self.w[0][i], self.w[1][i], self.w[2][i]);
                    let l1 = k.u1 * w1;
                    let l2 = k.alph * w2 - k.beta * w3;
                    let l3 = k.beta * w2 + k.alph * w3;
                    self.mw[0][i] = (T11 * l1 + T12 * l2 + T13 * l3) / h;
                    self.mw[1][i] = (T21 * l1 + T22 * l2 + T23 * l3) / h;
                    self.mw[2][i] = (T31 * l1 + l2) / h;
                }
            }
            for s in 0..3 {
                for i in 0..n {
                    self.tmp[i] = self.x[i] + self.z[s][i];
                }
                if let Err(e) = ctx.rhs(sys, ts[s], &self.tmp, &mut self.fz[s]) {
                    return Err(Failed::NonFinite(e));
                }
                if state_mass {
                    // M(Y_s) K_s, with M evaluated at the stage.
                    sys.mass(ts[s], &self.tmp, &mut self.mstage);
                    for i in 0..n {
                        let row = &self.mstage[i * n..(i + 1) * n];
                        self.tmp2[i] = row.iter().zip(&self.mw[s]).map(|(a, b)| a * b).sum();
                    }
                    self.mw[s].copy_from_slice(&self.tmp2);
                }
            }
            // Transformed right-hand sides (Hairer's SLVRAD); for a
            // state-dependent mass, -(T^-1 x I)(M(Y_i) K_i - f_i).
            let [d1, d2, d3] = &mut self.z;
            let [f1, f2, f3] = &self.fz;
            if state_mass {
                let [m1, m2, m3] = &self.mw;
                for i in 0..n {
                    let (a1, a2, a3) = (f1[i] - m1[i], f2[i] - m2[i], f3[i] - m3[i]);
                    d1[i] = TI11 * a1 + TI12 * a2 + TI13 * a3;
                    d2[i] = TI21 * a1 + TI22 * a2 + TI23 * a3;
                    d3[i] = TI31 * a1 + TI32 * a2 + TI33 * a3;
                }
            } else {
                for s in 0..3 {
                    self.mass.apply(&self.w[s], &mut self.mw[s]);
                }
                let [m1, m2, m3] = &self.mw;
                for i in 0..n {
                    let (a1, a2, a3) = (f1[i], f2[i], f3[i]);
                    let g1 = TI11 * a1 + TI12 * a2 + TI13 * a3;
                    let g2 = TI21 * a1 + TI22 * a2 + TI23 * a3;
                    let g3 = TI31 * a1 + TI32 * a2 + TI33 * a3;
                    d1[i] = g1 - fac1 * m1[i];
                    d2[i] = g2 - alphn * m2[i] + betan * m3[i];
                    d3[i] = g3 - alphn * m3[i] - betan * m2[i];
                }
            }
            self.e1.solve(d1);
            self.e2.solve(d2, d3);
            newt += 1;
            let mut dyno = 0.0;
            for i in 0..n {
                let s = self.scal[i];
                dyno += (d1[i] / s).powi(2) + (d2[i] / s).powi(2) + (d3[i] / s).powi(2);
            }
            let dyno = (dyno / (3 * n) as f64).sqrt();
            if newt > 1 && newt < NIT {
                let thq = dyno / dynold;
                self.theta = if newt == 2 {
                    thq
                } else {
                    (thq * thqold).sqrt()
                };
                thqold = thq;
                if self.theta < 0.99 {
                    self.faccon = self.theta / (1.0 - self.theta);
                    let dyth =
                        self.faccon * dyno * self.theta.powi((NIT - 1 - newt) as i32) / self.fnewt;
                    if dyth >= 1.0 {
                        let qnewt = dyth.clamp(1e-4, 20.0);
                        let hhfac = 0.8 * qnewt.powf(-1.0 / (4.0 + (NIT - 1 - newt) as f64));
                        return Err(Failed::Newton(hhfac));
                    }
                } else {
                    return Err(Failed::Newton(0.5));
                }
            }
            dynold = dyno.max(f64::EPSILON);
            for i in 0..n {
                let w1 = self.w[0][i] + d1[i];
                let w2 = self.w[1][i] + d2[i];
                let w3 = self.w[2][i] + d3[i];
                self.w[0][i] = w1;
                self.w[1][i] = w2;
                self.w[2][i] = w3;
                d1[i] = T11 * w1 + T12 * w2 + T13 * w3;
                d2[i] = T21 * w1 + T22 * w2 + T23 * w3;
                d3[i] = T31 * w1 + w2;
            }
            if self.faccon * dyno <= self.fnewt {
                return Ok(newt);
            }
        }
    }

    /// Hairer's ESTRAD error estimate for the converged step.
    fn error<S: System + ?Sized>(&mut self, ctx: &mut Ctx<'_>, sys: &mut S, h: f64) -> f64 {
        let k = self.k;
        let n = self.n;
        for i in 0..n {
            self.tmp2[i] = (k.dd1 * self.z[0][i] + k.dd2 * self.z[1][i] + k.dd3 * self.z[2][i]) / h;
        }
        // mw[0] is free now: M * (e . Z / h).
        let (mf, rest) = self.mw.split_at_mut(1);
        let mf = &mut mf[0];
        self.mass.apply(&self.tmp2, mf);
        let err_v = &mut rest[0];
        for i in 0..n {
            err_v[i] = mf[i] + self.y0[i];
        }
        self.e1.solve(err_v);
        let norm = |e: &[f64], scal: &[f64]| {
            let s: f64 = e.iter().zip(scal).map(|(a, b)| (a / b).powi(2)).sum();
            (s / n as f64).sqrt().max(1e-10)
        };
        let mut err = norm(err_v, &self.scal);
        if err >= 1.0 && (self.first || self.reject) {
            for i in 0..n {
                self.tmp[i] = self.x[i] + err_v[i];
            }
            if ctx.rhs(sys, self.t, &self.tmp, &mut self.tmp2).is_ok() {
                for i in 0..n {
                    err_v[i] = self.tmp2[i] + mf[i];
                }
                self.e1.solve(err_v);
                err = norm(err_v, &self.scal);
            }
        }
        err
    }
}

impl Stepper for Radau5 {
    fn begin<S: System + ?Sized>(
        &mut self,
        ctx: &mut Ctx<'_>,
        sys: &mut S,
        t: f64,
        x: &[f64],
        t_end: f64,
        segment: usize,
    ) -> Result<(), Error> {
        self.t = t;
        self.t_old = t;
        self.x.copy_from_slice(x);
        self.h_old = 0.0;
        if segment == 0 {
            self.mass.start(sys, t, x);
            self.any_algebraic = self.mass.algebraic_components(&mut self.algebraic);
        } else {
            self.mass.refresh(sys, t, x);
        }
        // Hairer's tolerance transformation for RADAU5 (rtol' = 0.1 rtol^(2/3),
        // atol' = rtol' atol / rtol) when asked for; a component with
        // rtol = 0 keeps its absolute tolerance untransformed. Otherwise the
        // tolerances are the local error target as given (SciPy's Radau).
        let mut rmin = f64::INFINITY;
        for i in 0..self.n {
            let r = ctx.rtol[i];
            if r > 0.0 && ctx.hairer_radau {
                let r = r.max(10.0 * f64::EPSILON);
                self.rtol[i] = 0.1 * r.powf(2.0 / 3.0);
                self.atol[i] = self.rtol[i] * (ctx.atol[i] / r);
            } else {
                // As SciPy: below 100 eps the Newton tolerance
                // 10 eps / rtol would exceed 0.1 and no step would be solved.
                self.rtol[i] = if r > 0.0 {
                    r.max(100.0 * f64::EPSILON)
                } else {
                    0.0
                };
                self.atol[i] = ctx.atol[i];
            }
            if self.rtol[i] > 0.0 {
                rmin = rmin.min(self.rtol[i]);
            }
        }
        if !rmin.is_finite() {
            rmin = 1e-6;
        }
        self.fnewt = (10.0 * f64::EPSILON / rmin).max(0.03f64.min(rmin.sqrt()));
        self.update_scal();
        self.faccon = 1.0;
        self.first = true;
        self.reject = false;
        self.caljac = false;
        self.need_jac = true;
        self.need_lu = true;
        self.nsing = 0;
        self.last_fail = None;
        self.h_lu = f64::NAN;
        ctx.rhs(sys, t, x, &mut self.y0)?;
        self.h = match ctx.h0 {
            Some(h) => h,
            None if self.mass.kind() == MassKind::Identity => {
                let [a, ..] = &mut self.fz;
                hinit(ctx, sys, t, x, &self.y0, 5, t_end - t, &mut self.tmp, a)?
            }
            None => 1e-6f64.min(t_end - t),
        };
        Ok(())
    }

    fn step<S: System + ?Sized>(
        &mut self,
        ctx: &mut Ctx<'_>,
        sys: &mut S,
        t_end: f64,
    ) -> Result<(), Error> {
        let k = self.k;
        let n = self.n;
        loop {
            if self.need_jac {
                let [a, b, _] = &mut self.fz;
                jacobian(ctx, sys, self.t, &self.x, &self.y0, &mut self.jac, a, b)?;
                self.need_jac = false;
                self.caljac = true;
                self.need_lu = true;
            }
            let (h, last) = clamp_step(self.t, self.h, ctx.h_max, t_end);
            if let Some(e) = step_too_small(self.t, h) {
                return Err(self.last_fail.take().unwrap_or(e));
            }
            ctx.count_step(self.t)?;
            if self.need_lu || h != self.h_lu {
                if let Err(column) = self.factor(ctx, h) {
                    self.nsing += 1;
                    if self.nsing >= 5 {
                        return Err(Error::SingularMatrix { t: self.t, column });
                    }
                    ctx.stats.nreject += 1;
                    self.h = 0.5 * h;
                    self.reject = true;
                    self.h_lu = f64::NAN;
                    continue;
                }
                self.nsing = 0;
                self.need_lu = false;
            }
            let t_new = if last { t_end } else { self.t + h };
            let newt = match self.newton(ctx, sys, h, t_new) {
                Ok(newt) => newt,
                Err(fail) => {
                    let factor = match fail {
                        Failed::Newton(f) => {
                            ctx.newton_failed(self.t, h)?;
                            self.last_fail = Some(ctx.convergence_failure(self.t, h));
                            f
                        }
                        Failed::NonFinite(e) => {
                            self.last_fail = Some(e);
                            ctx.stats.nreject += 1;
                            0.5
                        }
                    };
                    self.reject = true;
                    self.h = h * factor;
                    if !self.caljac {
                        self.need_jac = true;
                    }
                    continue;
                }
            };
            let err = self.error(ctx, sys, h);
            let fac = SAFE.min((1 + 2 * NIT) as f64 * SAFE / (newt + 2 * NIT) as f64);
            let mut quot = FACR.max(FACL.min(err.powf(0.25) / fac));
            let mut hnew = h / quot;
            if err < 1.0 {
                // New point and its derivative before committing.
                for i in 0..n {
                    self.tmp[i] = self.x[i] + self.z[2][i];
                }
                if let Err(e) = ctx.rhs(sys, t_new, &self.tmp, &mut self.tmp2) {
                    self.last_fail = Some(e);
                    ctx.stats.nreject += 1;
                    self.reject = true;
                    self.h = 0.5 * h;
                    if !self.caljac {
                        self.need_jac = true;
                    }
                    continue;
                }
                self.last_fail = None;
                // Gustafsson's predictive controller.
                if !self.first {
                    let facgus = (self.hacc / h) * (err * err / self.erracc).powf(0.25) / SAFE;
                    let facgus = FACR.max(FACL.min(facgus));
                    quot = quot.max(facgus);
                    hnew = h / quot;
                }
                self.hacc = h;
                self.erracc = err.max(1e-2);
                self.first = false;
                std::mem::swap(&mut self.x, &mut self.tmp);
                std::mem::swap(&mut self.y0, &mut self.tmp2);
                let [z1, z2, z3] = &self.z;
                let [c0, c1, c2, c3] = &mut self.cont;
                for i in 0..n {
                    c0[i] = self.x[i];
                    c1[i] = (z2[i] - z3[i]) / k.c2m1;
                    let ak = (z1[i] - z2[i]) / k.c1mc2;
                    let acont3 = (ak - z1[i] / k.c1) / k.c2;
                    c2[i] = (ak - c1[i]) / k.c1m1;
                    c3[i] = c2[i] - acont3;
                }
                self.t_old = self.t;
                self.t = t_new;
                self.h_old = h;
                self.update_scal();
                hnew = hnew.min(ctx.h_max);
                if self.reject {
                    hnew = hnew.min(h);
                }
                self.reject = false;
                self.caljac = false;
                if self.mass.kind() == MassKind::StateDependent {
                    self.mass.refresh(sys, self.t, &self.x);
                    self.need_lu = true;
                }
                let qt = hnew / h;
                if self.theta <= THET && (QUOT1..=QUOT2).contains(&qt) {
                    self.h = h;
                } else {
                    self.h = hnew;
                    if self.theta > THET {
                        self.need_jac = true;
                    }
                }
                return Ok(());
            }
            // Error test failed.
            self.last_fail = None;
            self.reject = true;
            ctx.error_test_failed(self.t, h)?;
            self.h = if self.first { 0.1 * h } else { hnew };
            if !self.caljac {
                self.need_jac = true;
            }
        }
    }

    fn t(&self) -> f64 {
        self.t
    }

    fn x(&self) -> &[f64] {
        &self.x
    }

    fn t_old(&self) -> f64 {
        self.t_old
    }

    fn interpolate(&self, t: f64, out: &mut [f64]) {
        if self.h_old == 0.0 {
            out.copy_from_slice(&self.x);
            return;
        }
        let k = self.k;
        let s = (t - self.t) / self.h_old;
        let [c0, c1, c2, c3] = &self.cont;
        for i in 0..out.len() {
            out[i] = c0[i] + s * (c1[i] + (s - k.c2m1) * (c2[i] + (s - k.c1m1) * c3[i]));
        }
    }
}
