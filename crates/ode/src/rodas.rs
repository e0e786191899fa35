//! Rodas5P (Steinebach 2023): an 8-stage, stiffly accurate Rosenbrock
//! method of order 5 with an embedded order-4 solution and a stiffly
//! accurate order-4 dense output. Coefficients as in OrdinaryDiffEq.jl's
//! `Rodas5PTableau`. Constant mass matrices (also singular: index-1 DAEs)
//! enter as `W = M/(h gamma) - J`; the Jacobian is recomputed at every
//! accepted step (exact or finite differences) and `df/dt` by a forward
//! difference.
//!
//! A state-dependent `M(t, x)` is handled by integrating the explicit form
//! `x' = g(t, x) = M(t, x)^-1 f(t, x)` (so `M` must be nonsingular): every
//! stage evaluates `f` and `M` and solves with `M`'s LU, and the Jacobian is
//! the exact derivative of `g`, `M^-1 (df/dx - d(M v)/dx)` with `v = g`, from
//! [`System::mass_jacobian`] or finite differences of `M`. With it the
//! method keeps its order 5 (`tests/state_mass.rs`; without the
//! `d(M v)/dx` term the observed order falls to 3). A Rosenbrock method
//! linearises the whole residual, so simply freezing `M` in `W` as in the
//! constant case would lose order. `g_t` is a forward difference of `g`.
//! A singular `M(t0, x0)` is refused with [`Error::BadInput`], one met
//! during the integration rejects the step (and if that persists ends it
//! with [`Error::SingularMatrix`]); RADAU5 and BDF handle singular `M(t, x)`.

#![allow(clippy::excessive_precision)] // coefficients kept exactly as published

use crate::error::Error;
use crate::jacobian::jacobian;
use crate::linalg::Lu;
use crate::mass::{Mass, mass_jacobian};
use crate::stepper::{Ctx, Stepper, clamp_step, error_norm, hinit, step_too_small};
use crate::system::{MassKind, System};

const GAMMA: f64 = 0.21193756319429014;
/// Stage coefficients a[i][j] (i = 1..5, j < i), stage 6 weights a[5][..].
const A: [[f64; 5]; 6] = [
    [0.0; 5],
    [3.0, 0.0, 0.0, 0.0, 0.0],
    [2.849394379747939, 0.45842242204463923, 0.0, 0.0, 0.0],
    [
        -6.954028509809101,
        2.489845061869568,
        -10.358996098473584,
        0.0,
        0.0,
    ],
    [
        2.8029986275628964,
        0.5072464736228206,
        -0.3988312541770524,
        -0.04721187230404641,
        0.0,
    ],
    [
        -7.502846399306121,
        2.561846144803919,
        -11.627539656261098,
        -0.18268767659942256,
        0.030198172008377946,
    ],
];
/// C[i][j]: stage i (0-based, 1..7), previous stages j < i.
const C: [[f64; 7]; 8] = [
    [0.0; 7],
    [-14.155112264123755, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [
        -17.97296035885952,
        -2.859693295451294,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        147.12150275711716,
        -1.41221402718213,
        71.68940251302358,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        165.43517024871676,
        -0.4592823456491126,
        42.90938336958603,
        -5.961986721573306,
        0.0,
        0.0,
        0.0,
    ],
    [
        24.854864614690072,
        -3.0009227002832186,
        47.4931110020768,
        5.5814197821558125,
        -0.6610691825249471,
        0.0,
        0.0,
    ],
    [
        30.91273214028599,
        -3.1208243349937974,
        77.79954646070892,
        34.28646028294783,
        -19.097331116725623,
        -28.087943162872662,
        0.0,
    ],
    [
        37.80277123390563,
        -3.2571969029072276,
        112.26918849496327,
        66.9347231244047,
        -40.06618937091002,
        -54.66780262877968,
        -9.48861652309627,
    ],
];
/// Stage times c[i] (stages 6..8 are at c = 1).
const CT: [f64; 8] = [
    0.0,
    0.6358126895828704,
    0.4095798393397535,
    0.9769306725060716,
    0.4288403609558664,
    1.0,
    1.0,
    1.0,
];
/// Time-derivative weights d[i] (zero for stages 6..8).
const D: [f64; 8] = [
    0.21193756319429014,
    -0.42387512638858027,
    -0.3384627126235924,
    1.8046452872882734,
    2.325825639765069,
    0.0,
    0.0,
    0.0,
];
/// Dense-output weights (rows: the three interpolation vectors).
const H: [[f64; 8]; 3] = [
    [
        25.948786856663858,
        -2.5579724845846235,
        10.433815404888879,
        -2.3679251022685204,
        0.524948541321073,
        1.1241088310450404,
        0.4272876194431874,
        -0.17202221070155493,
    ],
    [
        -9.91568850695171,
        -0.9689944594115154,
        3.0438037242978453,
        -24.495224566215796,
        20.176138334709044,
        15.98066361424651,
        -6.789040303419874,
        -6.710236069923372,
    ],
    [
        11.419903575922262,
        2.8879645146136994,
        72.92137995996029,
        80.12511834622643,
        -52.072871366152654,
        -59.78993625266729,
        -0.15582684282751913,
        4.883087185713722,
    ],
];

const SAFE: f64 = 0.9;
/// Step ratio limits `1/FAC_MAX_DEC <= hnew/h <= FAC_MAX_INC`.
const FAC_MAX_INC: f64 = 6.0;
const FAC_MAX_DEC: f64 = 5.0;

/// Rodas5P state and workspace.
#[derive(Debug)]
pub(crate) struct Rodas5P {
    n: usize,
    t: f64,
    t_old: f64,
    h: f64,
    h_used: f64,
    x: Vec<f64>,
    x_old: Vec<f64>,
    x_new: Vec<f64>,
    f0: Vec<f64>,
    dfdt: Vec<f64>,
    xs: Vec<f64>,
    fs: Vec<f64>,
    acc: Vec<f64>,
    macc: Vec<f64>,
    k: [Vec<f64>; 8],
    /// Stage increments of the last accepted step; the dense output
    /// combines them with `H` only when asked (most steps are never
    /// interpolated).
    kd: [Vec<f64>; 8],
    jac: Vec<f64>,
    mass: Mass,
    lu: Lu,
    /// Error weights `atol + rtol |x|` at the step start: the equilibration of `lu`.
    eq: Vec<f64>,
    /// A state-dependent mass: integrate the explicit form
    /// `x' = g(t, x) = M(t, x)^-1 f(t, x)` (see the module docs).
    explicit_form: bool,
    /// LU of `M(t, x)` for the explicit form (allocated at the first such solve).
    mlu: Option<Lu>,
    /// `d(M v)/dx` and mass scratch for the explicit form (`n*n` each, allocated with `mlu`).
    dm: Vec<f64>,
    mp: Vec<f64>,
    first: bool,
    reject: bool,
    need_jac: bool,
    hacc: f64,
    erracc: f64,
    nsing: usize,
    last_fail: Option<Error>,
}

impl Rodas5P {
    pub(crate) fn new(n: usize) -> Self {
        let v = || vec![0.0; n];
        Self {
            n,
            t: 0.0,
            t_old: 0.0,
            h: 0.0,
            h_used: 0.0,
            x: v(),
            x_old: v(),
            x_new: v(),
            f0: v(),
            dfdt: v(),
            xs: v(),
            fs: v(),
            acc: v(),
            macc: v(),
            k: std::array::from_fn(|_| v()),
            kd: std::array::from_fn(|_| v()),
            jac: vec![0.0; n * n],
            mass: Mass::new(n),
            lu: Lu::new(n),
            eq: v(),
            explicit_form: false,
            mlu: None,
            dm: Vec::new(),
            mp: Vec::new(),
            first: true,
            reject: false,
            need_jac: true,
            hacc: 0.0,
            erracc: 0.0,
            nsing: 0,
            last_fail: None,
        }
    }

    /// The eight stages for step `h`; fills `k` and `x_new`.
    fn stages<S: System + ?Sized>(
        &mut self,
        ctx: &mut Ctx<'_>,
        sys: &mut S,
        h: f64,
        t_new: f64,
    ) -> Result<(), Error> {
        let identity = self.mass.kind() == MassKind::Identity || self.explicit_form;
        for s in 0..8 {
            if s == 0 {
                self.fs.copy_from_slice(&self.f0);
            } else {
                // Stage argument: x + sum a_sj k_j for s <= 5; the stiffly
                // accurate stages 6, 7 add the previous increment.
                if s <= 5 {
                    self.xs.copy_from_slice(&self.x);
                    for j in 0..s {
                        let a = A[s][j];
                        for (xi, kj) in self.xs.iter_mut().zip(&self.k[j]) {
                            *xi += a * kj;
                        }
                    }
                } else {
                    for (xi, kj) in self.xs.iter_mut().zip(&self.k[s - 1]) {
                        *xi += kj;
                    }
                }
                let ts = if CT[s] == 1.0 {
                    t_new
                } else {
                    self.t + CT[s] * h
                };
                let mlu = self.mlu.as_mut().filter(|_| self.explicit_form);
                eval(ctx, sys, mlu, ts, &self.xs, &mut self.fs)?;
            }
            // rhs = f_s + h d_s f_t + M sum_j (C_sj / h) k_j
            let hd = h * D[s];
            let (done, rest) = self.k.split_at_mut(s);
            let ks = &mut rest[0];
            for ((kv, f), ft) in ks.iter_mut().zip(&self.fs).zip(&self.dfdt) {
                *kv = f + hd * ft;
            }
            if identity {
                for (j, kj) in done.iter().enumerate() {
                    let c = C[s][j] / h;
                    for (kv, kjv) in ks.iter_mut().zip(kj) {
                        *kv += c * kjv;
                    }
                }
            } else if s > 0 {
                self.acc.fill(0.0);
                for (j, kj) in done.iter().enumerate() {
                    let c = C[s][j] / h;
                    for (a, kjv) in self.acc.iter_mut().zip(kj) {
                        *a += c * kjv;
                    }
                }
                self.mass.apply(&self.acc, &mut self.macc);
                for (kv, m) in ks.iter_mut().zip(&self.macc) {
                    *kv += m;
                }
            }
            self.lu.solve(ks);
        }
        let n = self.n;
        for i in 0..n {
            self.x_new[i] = self.xs[i] + self.k[7][i];
        }
        Ok(())
    }

    fn factor(&mut self, ctx: &mut Ctx<'_>, h: f64) -> Result<(), usize> {
        let n = self.n;
        let fac = 1.0 / (h * GAMMA);
        if self.mass.kind() == MassKind::Identity || self.explicit_form {
            for (w, j) in self.lu.a.iter_mut().zip(&self.jac) {
                *w = -j;
            }
            for i in 0..n {
                self.lu.a[i * n + i] += fac;
            }
        } else {
            for i in 0..n {
                for j in 0..n {
                    self.lu.a[i * n + j] = fac * self.mass.at(i, j) - self.jac[i * n + j];
                }
            }
        }
        ctx.stats.nlu += 1;
        // Equilibrated by the error weights at the step start (see `linalg::equilibrate`):
        // without it, on E5 (components 1e-3 next to 1e-22, atol 1.7e-24) the round-off of
        // the large components' stage increments ends y2 and y3 50 atol off at rtol 1e-6.
        for i in 0..n {
            self.eq[i] = ctx.atol[i] + ctx.rtol[i] * self.x[i].abs();
        }
        self.lu.factor_equilibrated(&self.eq)
    }
}

/// `out = g(t, x)`: `f(t, x)`, or with `mlu` (the explicit form of a
/// state-dependent mass) `M(t, x)^-1 f(t, x)`, factoring `M(t, x)` into
/// `mlu`. A singular `M` is [`Error::SingularMatrix`] at `t`.
fn eval<S: System + ?Sized>(
    ctx: &mut Ctx<'_>,
    sys: &mut S,
    mlu: Option<&mut Lu>,
    t: f64,
    x: &[f64],
    out: &mut [f64],
) -> Result<(), Error> {
    ctx.rhs(sys, t, x, out)?;
    if let Some(lu) = mlu {
        lu.a.fill(0.0);
        sys.mass(t, x, &mut lu.a);
        lu.factor()
            .map_err(|column| Error::SingularMatrix { t, column })?;
        lu.solve(out);
        if let Some(component) = out.iter().position(|v| !v.is_finite()) {
            return Err(Error::NonFiniteDerivative { component, t });
        }
    }
    Ok(())
}

impl Rodas5P {
    /// The Jacobian of the explicit form at the step start,
    /// `dg/dx = M^-1 (df/dx - d(M v)/dx)` with `v = g(t, x)` (`f0`): the
    /// derivative of `M(x) g(x) = f(x)`. Costs one more `f` (for a
    /// finite-difference `df/dx`), one `M` and its LU, and `n` solves.
    fn explicit_jacobian<S: System + ?Sized>(
        &mut self,
        ctx: &mut Ctx<'_>,
        sys: &mut S,
    ) -> Result<(), Error> {
        let n = self.n;
        let t = self.t;
        ctx.rhs(sys, t, &self.x, &mut self.acc)?;
        jacobian(
            ctx,
            sys,
            t,
            &self.x,
            &self.acc,
            &mut self.jac,
            &mut self.xs,
            &mut self.fs,
        )?;
        mass_jacobian(
            sys,
            t,
            &self.x,
            &self.f0,
            &mut self.dm,
            &mut self.xs,
            &mut self.mp,
            &mut self.macc,
        )?;
        let Some(lu) = self.mlu.as_mut() else {
            return Ok(());
        };
        lu.a.fill(0.0);
        sys.mass(t, &self.x, &mut lu.a);
        lu.factor()
            .map_err(|column| Error::SingularMatrix { t, column })?;
        for j in 0..n {
            for i in 0..n {
                self.acc[i] = self.jac[i * n + j] - self.dm[i * n + j];
            }
            lu.solve(&mut self.acc);
            for i in 0..n {
                self.jac[i * n + j] = self.acc[i];
            }
        }
        Ok(())
    }
}

impl Stepper for Rodas5P {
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
        self.h_used = 0.0;
        let n = self.n;
        if segment == 0 {
            self.mass.start(sys, t, x);
            self.explicit_form = self.mass.kind() == MassKind::StateDependent;
            if self.explicit_form && self.mlu.is_none() {
                self.mlu = Some(Lu::new(n));
                self.dm = vec![0.0; n * n];
                self.mp = vec![0.0; n * n];
            }
        } else if !self.explicit_form {
            self.mass.refresh(sys, t, x);
        }
        self.first = true;
        self.reject = false;
        self.need_jac = true;
        self.nsing = 0;
        self.last_fail = None;
        let mlu = self.mlu.as_mut().filter(|_| self.explicit_form);
        match eval(ctx, sys, mlu, t, x, &mut self.f0) {
            Err(Error::SingularMatrix { column, .. }) => {
                return Err(Error::BadInput {
                    what: format!(
                        "Rodas5P with a state-dependent mass integrates x' = M(t, x)^-1 f(t, x) \
                         and needs M nonsingular, but M(t0, x0) is singular (column {column}); \
                         use Radau5 or Bdf for a singular M(t, x)"
                    ),
                });
            }
            r => r?,
        }
        self.h = match ctx.h0 {
            Some(h) => h,
            None if self.mass.kind() == MassKind::Identity => hinit(
                ctx,
                sys,
                t,
                x,
                &self.f0,
                5,
                t_end - t,
                &mut self.xs,
                &mut self.fs,
            )?,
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
        let n = self.n;
        loop {
            if self.need_jac {
                if self.explicit_form {
                    self.explicit_jacobian(ctx, sys)?;
                } else {
                    jacobian(
                        ctx,
                        sys,
                        self.t,
                        &self.x,
                        &self.f0,
                        &mut self.jac,
                        &mut self.xs,
                        &mut self.fs,
                    )?;
                }
                // df/dt by a forward difference (backward at the segment end).
                let mut dt = f64::EPSILON.sqrt() * self.t.abs().max(self.h.abs()).max(1e-10);
                if self.t + dt > t_end {
                    dt = -dt;
                }
                let mlu = self.mlu.as_mut().filter(|_| self.explicit_form);
                eval(ctx, sys, mlu, self.t + dt, &self.x, &mut self.fs)?;
                for i in 0..n {
                    self.dfdt[i] = (self.fs[i] - self.f0[i]) / dt;
                }
                self.need_jac = false;
            }
            let (h, last) = clamp_step(self.t, self.h, ctx.h_max, t_end);
            if let Some(e) = step_too_small(self.t, h) {
                return Err(self.last_fail.take().unwrap_or(e));
            }
            ctx.count_step(self.t)?;
            if let Err(column) = self.factor(ctx, h) {
                self.nsing += 1;
                if self.nsing >= 5 {
                    return Err(Error::SingularMatrix { t: self.t, column });
                }
                ctx.stats.nreject += 1;
                self.reject = true;
                self.h = 0.5 * h;
                continue;
            }
            self.nsing = 0;
            let t_new = if last { t_end } else { self.t + h };
            match self.stages(ctx, sys, h, t_new) {
                Ok(()) => {}
                // A non-finite derivative, or a singular M(t, x) at a stage
                // of the explicit form: reject, retry shorter.
                Err(e @ (Error::NonFiniteDerivative { .. } | Error::SingularMatrix { .. })) => {
                    self.last_fail = Some(e);
                    ctx.stats.nreject += 1;
                    self.reject = true;
                    self.h = 0.25 * h;
                    continue;
                }
                Err(e) => return Err(e),
            }
            let err = error_norm(&self.k[7], &self.x, &self.x_new, ctx.rtol, ctx.atol, 1);
            let mut fac = (err.powf(0.2) / SAFE).clamp(1.0 / FAC_MAX_INC, FAC_MAX_DEC);
            if err <= 1.0 {
                // Derivative at the new point (first stage of the next step).
                let mlu = self.mlu.as_mut().filter(|_| self.explicit_form);
                if let Err(e) = eval(ctx, sys, mlu, t_new, &self.x_new, &mut self.fs) {
                    self.last_fail = Some(e);
                    ctx.stats.nreject += 1;
                    self.reject = true;
                    self.h = 0.25 * h;
                    continue;
                }
                self.last_fail = None;
                if !self.first {
                    // Gustafsson's predictive controller (as in Hairer's RODAS).
                    let facgus = ((self.hacc / h) * (err * err / self.erracc).powf(0.2) / SAFE)
                        .clamp(1.0 / FAC_MAX_INC, FAC_MAX_DEC);
                    fac = fac.max(facgus);
                }
                self.hacc = h;
                self.erracc = err.max(1e-2);
                std::mem::swap(&mut self.kd, &mut self.k);
                std::mem::swap(&mut self.x_old, &mut self.x);
                std::mem::swap(&mut self.x, &mut self.x_new);
                std::mem::swap(&mut self.f0, &mut self.fs);
                self.t_old = self.t;
                self.t = t_new;
                self.h_used = h;
                let mut hnew = (h / fac).min(ctx.h_max);
                if self.reject {
                    hnew = hnew.min(h);
                }
                self.reject = false;
                self.first = false;
                self.need_jac = true;
                if !self.explicit_form {
                    self.mass.refresh(sys, self.t, &self.x);
                }
                self.h = hnew;
                return Ok(());
            }
            self.last_fail = None;
            ctx.error_test_failed(self.t, h)?;
            self.h = if self.first && self.reject {
                0.1 * h
            } else {
                h / fac
            };
            self.reject = true;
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
        if self.h_used == 0.0 {
            out.copy_from_slice(&self.x);
            return;
        }
        let s = (t - self.t_old) / self.h_used;
        let s1 = 1.0 - s;
        for i in 0..out.len() {
            let mut d = [0.0; 3];
            for (r, dr) in d.iter_mut().enumerate() {
                for j in 0..8 {
                    *dr += H[r][j] * self.kd[j][i];
                }
            }
            out[i] = s1 * self.x_old[i] + s * (self.x[i] + s1 * (d[0] + s * (d[1] + s * d[2])));
        }
    }
}
