//! Lagrange's method (SymPy's `LagrangesMethod`), reproducing `mechanics/lagrange.py` 1.14.
//!
//! With coordinates `q` (n), constraints `C = [d/dt hol; nonhol]` (m, linear in `q̇`) and
//! multipliers `λ = lam1…lamm`:
//! `term1 = d/dt(∂L/∂q̇)`, `term2 = ∂L/∂q`, `term4_j = Σ_loads (∂v/∂q̇_j)·F`,
//! `Λ = −∂C/∂q̇`, `eom = term1 − term2 − term4 − Λᵀλ`; `m_d = ∂(term1 − term2 − term4)/∂q̈`,
//! `f_d = −(term1 − term2 − term4)|_{q̈=0}`, `m_cd = ∂Ċ/∂q̈`, `f_cd = −Ċ|_{q̈=0}`;
//! `mass_matrix = [m_d | Λᵀ]`, `mass_matrix_full = [[I,0,0],[0,m_d,Λᵀ],[0,m_cd,0]]`,
//! `forcing_full = [q̇; f_d; f_cd]` for the unknowns `[q̇; q̈; λ]`.

use sinew_sym::{Arena, Expr};

use crate::body::Body;
use crate::error::{MechError, Result};
use crate::frame::Frame;
use crate::loads::Load;
use crate::matrix::Matrix;
use crate::world::World;

/// The Lagrangian `Σ T − V` of `bodies` in `frame` with potential energy `potential` (SymPy's
/// `Lagrangian(frame, *bodies)` after `set_potential_energy`).
pub fn lagrangian<'w>(frame: Frame<'w>, bodies: &[Body<'w>], potential: Expr) -> Result<Expr> {
    let a = frame.w.arena();
    Ok(a.sub(crate::body::kinetic_energy(frame, bodies)?, potential))
}

/// Lagrange's equations of the second kind.
///
/// ```
/// use sinew_mech::{LagrangesMethod, World};
/// let w = World::new();
/// let a = w.arena();
/// let [q] = w.dynamicsymbols("q");
/// let [m, k] = w.symbols("m k");
/// // L = m q̇²/2 − k q²/2
/// let l = a.sub(
///     a.product([a.rational(1, 2)?, m, a.powi(a.dt(q), 2)]),
///     a.product([a.rational(1, 2)?, k, a.powi(q, 2)]),
/// );
/// let mut lm = LagrangesMethod::builder(&w, l, [q]).build()?;
/// lm.form_lagranges_equations()?;
/// assert_eq!(lm.mass_matrix()?[(0, 0)], m);
/// assert_eq!(lm.forcing()?[0], a.neg(a.mul(k, q)));
/// # Ok::<(), sinew_mech::MechError>(())
/// ```
pub struct LagrangesMethod<'w> {
    w: &'w World,
    lagrangian: Expr,
    q: Vec<Expr>,
    qd: Vec<Expr>,
    qdd: Vec<Expr>,
    loads: Vec<Load<'w>>,
    frame: Option<Frame<'w>>,
    coneqs: Vec<Expr>,
    hol: Vec<Expr>,
    lam: Vec<Expr>,
    formed: Option<Formed>,
}

struct Formed {
    eom: Vec<Expr>,
    m_d: Vec<Expr>,
    f_d: Vec<Expr>,
    lam_coeffs: Vec<Expr>,
    m_cd: Vec<Expr>,
    f_cd: Vec<Expr>,
}

/// The arguments of [`LagrangesMethod`].
pub struct LagrangesMethodBuilder<'w> {
    w: &'w World,
    lagrangian: Expr,
    q: Vec<Expr>,
    loads: Vec<Load<'w>>,
    frame: Option<Frame<'w>>,
    hol: Vec<Expr>,
    nonhol: Vec<Expr>,
}

impl<'w> LagrangesMethodBuilder<'w> {
    /// Non-conservative loads, with the inertial frame in which their points' velocities are taken.
    pub fn forcelist(mut self, loads: &[Load<'w>], frame: Frame<'w>) -> Self {
        self.loads = loads.to_vec();
        self.frame = Some(frame);
        self
    }

    /// Holonomic constraints `f(q, t) = 0`.
    pub fn hol_coneqs(mut self, c: impl AsRef<[Expr]>) -> Self {
        self.hol = c.as_ref().to_vec();
        self
    }

    /// Nonholonomic constraints, linear in `q̇`.
    pub fn nonhol_coneqs(mut self, c: impl AsRef<[Expr]>) -> Self {
        self.nonhol = c.as_ref().to_vec();
        self
    }

    /// Validates the coordinates and forms the constraint list.
    pub fn build(self) -> Result<LagrangesMethod<'w>> {
        let a = self.w.arena();
        for &x in &self.q {
            if !a.with_node(x, |n| matches!(n, sinew_sym::Node::Dynamic(_, 0))) {
                return Err(MechError::NotADynamicSymbol {
                    what: "coordinate".into(),
                    expr: self.w.show(x),
                });
            }
        }
        let qd: Vec<Expr> = self.q.iter().map(|&x| a.dt(x)).collect();
        let qdd: Vec<Expr> = qd.iter().map(|&x| a.dt(x)).collect();
        let mut coneqs = a.dt_many(&self.hol);
        coneqs.extend(self.nonhol.iter().copied());
        let lam = (1..=coneqs.len())
            .map(|i| a.dynamic(&format!("lam{i}")))
            .collect();
        Ok(LagrangesMethod {
            w: self.w,
            lagrangian: self.lagrangian,
            q: self.q,
            qd,
            qdd,
            loads: self.loads,
            frame: self.frame,
            coneqs,
            hol: self.hol,
            lam,
            formed: None,
        })
    }
}

fn jac(a: &Arena, exprs: &[Expr], vars: &[Expr]) -> Result<Vec<Expr>> {
    let mut out = vec![a.int(0); exprs.len() * vars.len()];
    for (j, &v) in vars.iter().enumerate() {
        for (i, d) in a.diff_many(exprs, v)?.into_iter().enumerate() {
            out[i * vars.len() + j] = d;
        }
    }
    Ok(out)
}

impl<'w> LagrangesMethod<'w> {
    /// Starts Lagrange's method for the Lagrangian `l` in the coordinates `q`.
    pub fn builder(w: &'w World, l: Expr, q: impl AsRef<[Expr]>) -> LagrangesMethodBuilder<'w> {
        LagrangesMethodBuilder {
            w,
            lagrangian: l,
            q: q.as_ref().to_vec(),
            loads: Vec::new(),
            frame: None,
            hol: Vec::new(),
            nonhol: Vec::new(),
        }
    }

    /// Forms the equations of motion and returns `eom` (SymPy's `form_lagranges_equations`).
    pub fn form_lagranges_equations(&mut self) -> Result<Matrix<'w>> {
        let a = self.w.arena();
        let n = self.q.len();
        let l = [self.lagrangian];
        let dl_dqd = jac(a, &l, &self.qd)?;
        let term1 = a.dt_many(&dl_dqd);
        let term2 = jac(a, &l, &self.q)?;
        let m = self.coneqs.len();
        let lam_coeffs: Vec<Expr> = jac(a, &self.coneqs, &self.qd)?
            .into_iter()
            .map(|x| a.neg(x))
            .collect();
        let dcon = a.dt_many(&self.coneqs);
        let m_cd = jac(a, &dcon, &self.qdd)?;
        let qdd_zero = self.qdd.iter().map(|&x| (x, a.int(0))).collect();
        let f_cd: Vec<Expr> = a
            .subs_many(&dcon, &qdd_zero)
            .into_iter()
            .map(|x| a.neg(x))
            .collect();
        let mut term4 = vec![a.int(0); n];
        if let Some(frame) = self.frame {
            let mut terms: Vec<Vec<Expr>> = vec![Vec::new(); n];
            for load in &self.loads {
                let (v, f) = match load {
                    Load::Force { point, vector } => (point.vel(frame)?, vector),
                    Load::Torque { frame: fr, vector } => (fr.ang_vel_in(frame)?, vector),
                };
                for (i, &qd) in self.qd.iter().enumerate() {
                    let dv = v.diff(qd, frame)?;
                    if !dv.is_zero() {
                        terms[i].push(dv.dot(f)?);
                    }
                }
            }
            term4 = terms.into_iter().map(|t| a.sum(t)).collect();
        }
        let without: Vec<Expr> = (0..n)
            .map(|i| a.sum([term1[i], a.neg(term2[i]), a.neg(term4[i])]))
            .collect();
        let m_d = jac(a, &without, &self.qdd)?;
        let f_d: Vec<Expr> = a
            .subs_many(&without, &qdd_zero)
            .into_iter()
            .map(|x| a.neg(x))
            .collect();
        let eom: Vec<Expr> = (0..n)
            .map(|i| {
                let t3 = (0..m).map(|k| a.mul(lam_coeffs[k * n + i], self.lam[k]));
                a.sub(without[i], a.sum(t3))
            })
            .collect();
        self.formed = Some(Formed {
            eom: eom.clone(),
            m_d,
            f_d,
            lam_coeffs,
            m_cd,
            f_cd,
        });
        Ok(Matrix::column(a, eom))
    }

    fn formed(&self, what: &str) -> Result<&Formed> {
        self.formed.as_ref().ok_or_else(|| MechError::NotFormed {
            what: what.to_owned(),
        })
    }

    /// The coordinates.
    pub fn q(&self) -> Matrix<'w> {
        Matrix::column(self.w.arena(), self.q.clone())
    }

    /// The Lagrange multipliers `lam1…lamm` (one per constraint).
    pub fn lam_vec(&self) -> Matrix<'w> {
        Matrix::column(self.w.arena(), self.lam.clone())
    }

    /// The holonomic constraints as given.
    pub fn hol_coneqs(&self) -> Matrix<'w> {
        Matrix::column(self.w.arena(), self.hol.clone())
    }

    /// The equations of motion `term1 − term2 − term4 − Λᵀλ`.
    pub fn eom(&self) -> Result<Matrix<'w>> {
        Ok(Matrix::column(
            self.w.arena(),
            self.formed("eom")?.eom.clone(),
        ))
    }

    /// `[m_d | Λᵀ]`, `n × (n + m)`.
    pub fn mass_matrix(&self) -> Result<Matrix<'w>> {
        let f = self.formed("mass_matrix")?;
        let a = self.w.arena();
        let (n, m) = (self.q.len(), self.coneqs.len());
        let md = Matrix::new(a, n, n, f.m_d.clone());
        let lt = Matrix::new(a, m, n, f.lam_coeffs.clone()).transpose();
        Ok(md.row_join(&lt))
    }

    /// `f_d`, `n × 1`.
    pub fn forcing(&self) -> Result<Matrix<'w>> {
        Ok(Matrix::column(
            self.w.arena(),
            self.formed("forcing")?.f_d.clone(),
        ))
    }

    /// `[[I, 0, 0], [0, m_d, Λᵀ], [0, m_cd, 0]]`, `(2n + m)²`, for the unknowns `[q̇; q̈; λ]`.
    pub fn mass_matrix_full(&self) -> Result<Matrix<'w>> {
        let f = self.formed("mass_matrix_full")?;
        let a = self.w.arena();
        let (n, m) = (self.q.len(), self.coneqs.len());
        let row1 = Matrix::eye(a, n).row_join(&Matrix::zeros(a, n, n + m));
        let row2 = Matrix::zeros(a, n, n).row_join(&self.mass_matrix()?);
        let mut full = row1.col_join(&row2);
        if m > 0 {
            let row3 = Matrix::zeros(a, m, n)
                .row_join(&Matrix::new(a, m, n, f.m_cd.clone()))
                .row_join(&Matrix::zeros(a, m, m));
            full = full.col_join(&row3);
        }
        Ok(full)
    }

    /// `[q̇; f_d; f_cd]`.
    pub fn forcing_full(&self) -> Result<Matrix<'w>> {
        let f = self.formed("forcing_full")?;
        let a = self.w.arena();
        let mut data = self.qd.clone();
        data.extend(f.f_d.iter().copied());
        data.extend(f.f_cd.iter().copied());
        Ok(Matrix::column(a, data))
    }
}
