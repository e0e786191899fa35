//! Kane's method (SymPy's `KanesMethod`), reproducing `sympy/physics/mechanics/kane.py` 1.14.
//!
//! With `n` coordinates `q = [q_ind; q_dep]`, `o` speeds `u = [u_ind (p); u_dep (m)]`:
//!
//! - kinematic differential equations `K_q̇ q̇ + K_u u + f_k = 0` (linear in `q̇` and `u`, any
//!   nonsingular `K_q̇`) give the map `q̇ = −K_q̇⁻¹(K_u u + f_k)`, substituted into every velocity
//!   before the partial velocities are taken;
//! - velocity constraints `K_nh u + f_nh = 0` (given in `q̇` or `u`) and acceleration constraints
//!   `K_dnh u̇ + f_dnh = 0` (by default the time derivative of the velocity constraints);
//! - `A_rs = −B_dep⁻¹ B_ind`, with `B_ind = K_nh[:, :p]` and `B_dep = K_nh[:, p:]`;
//! - `Fr_j = Σ_forces ∂v/∂u_j · F + Σ_torques ∂ω/∂u_j · T`;
//! - per body, `MM_jk += m ∂v_j·∂v_k + (I·∂ω_j)·∂ω_k` and
//!   `nonMM_j += (ṁ v + m a|_{u̇=0})·∂v_j + (İ·ω + I·α|_{u̇=0} + ω × (I·ω))·∂ω_j`;
//! - reduced with `[I_p  A_rsᵀ]` when there are dependent speeds;
//! - `mass_matrix = [MM̃; K_dnh]`, `forcing = [F̃r − nonMM̃; −f_dnh]`,
//!   `mass_matrix_full = blockdiag(K_kin, mass_matrix)`, `forcing_full = [f_kin; forcing]`.
//!
//! The unreduced generalized forces are formed by `generalized.rs`.

use sinew_sym::{Arena, Expr, FxHashMap, FxHashSet, Node};

use crate::body::Body;
use crate::error::{MechError, Result};
use crate::frame::Frame;
use crate::generalized::{Unreduced, generalized_forces};
use crate::loads::Load;
use crate::matrix::Matrix;
use crate::solve::solve;
use crate::world::World;

/// How the dependent speeds are eliminated from Kane's equations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ConstraintSolver {
    /// `A_rs = −B_dep⁻¹ B_ind` solved symbolically by Gaussian elimination whose pivots are chosen
    /// numerically at a random sample point (never a pivot that vanishes identically; compare
    /// SymPy's `constraint_solver='LU'`, which can pick one: sympy#24780). SymPy's reduced
    /// `mass_matrix`, `forcing`, `Fr`, `Fr*` are available. Cheap for the usual handful of
    /// constraints; the entries of `A_rs` are rational functions of the state.
    #[default]
    Symbolic,
    /// No symbolic elimination: only the augmented forms
    /// ([`KanesMethod::augmented_mass_matrix_full`], …) that keep `B_dep` inside the matrix and
    /// leave the solve to the numeric linear algebra at each evaluation. For many constraints, or
    /// when the pivots of any fixed elimination order can become small along a trajectory.
    Numeric,
}

/// The arguments of [`KanesMethod`], set one by one as SymPy's keyword arguments.
pub struct KanesMethodBuilder<'w> {
    frame: Frame<'w>,
    q_ind: Vec<Expr>,
    u_ind: Vec<Expr>,
    kd_eqs: Vec<Expr>,
    q_dep: Vec<Expr>,
    config: Vec<Expr>,
    u_dep: Vec<Expr>,
    vel: Vec<Expr>,
    acc: Option<Vec<Expr>>,
    explicit_kinematics: bool,
    solver: ConstraintSolver,
}

impl<'w> KanesMethodBuilder<'w> {
    /// The kinematic differential equations `f(q̇, u, q, t) = 0`, linear in `q̇` and `u`, one per
    /// coordinate (e.g. `u1 − q1'`).
    pub fn kd_eqs(mut self, eqs: impl AsRef<[Expr]>) -> Self {
        self.kd_eqs = eqs.as_ref().to_vec();
        self
    }

    /// The dependent coordinates (listed after the independent ones in `q`).
    pub fn q_dependent(mut self, q: impl AsRef<[Expr]>) -> Self {
        self.q_dep = q.as_ref().to_vec();
        self
    }

    /// The configuration (holonomic) constraints, one per dependent coordinate. As in SymPy they
    /// are only stored: the equations are reduced with the velocity constraints.
    pub fn configuration_constraints(mut self, c: impl AsRef<[Expr]>) -> Self {
        self.config = c.as_ref().to_vec();
        self
    }

    /// The dependent speeds (listed after the independent ones in `u`).
    pub fn u_dependent(mut self, u: impl AsRef<[Expr]>) -> Self {
        self.u_dep = u.as_ref().to_vec();
        self
    }

    /// The velocity constraints, one per dependent speed, linear in the speeds once `q̇` is replaced
    /// by the kinematic map (e.g. the time derivative of the holonomic constraints).
    pub fn velocity_constraints(mut self, c: impl AsRef<[Expr]>) -> Self {
        self.vel = c.as_ref().to_vec();
        self
    }

    /// The acceleration constraints, linear in `u̇`; by default the time derivative of the velocity
    /// constraints.
    pub fn acceleration_constraints(mut self, c: impl AsRef<[Expr]>) -> Self {
        self.acc = Some(c.as_ref().to_vec());
        self
    }

    /// With `true` (the default) the kinematic block of `mass_matrix_full` is the identity and
    /// `forcing_full` starts with the solved `q̇`; with `false` it is `K_q̇` and `−(K_u u + f_k)`.
    pub fn explicit_kinematics(mut self, explicit: bool) -> Self {
        self.explicit_kinematics = explicit;
        self
    }

    /// How the dependent speeds are eliminated (default [`ConstraintSolver::Symbolic`]).
    pub fn constraint_solver(mut self, solver: ConstraintSolver) -> Self {
        self.solver = solver;
        self
    }

    /// Validates the coordinates and speeds, solves the kinematic differential equations and forms
    /// the constraint matrices (what SymPy's constructor does).
    pub fn build(self) -> Result<KanesMethod<'w>> {
        KanesMethod::from_builder(self)
    }
}

/// The equations once formed by [`KanesMethod::kanes_equations`].
struct Formed {
    /// Unreduced generalized active forces, `o`.
    fr: Vec<Expr>,
    /// Unreduced coefficient of `u̇` in `−Fr*`, `o × o`.
    mm: Vec<Expr>,
    /// Unreduced remainder of `−Fr*`, `o`.
    nonmm: Vec<Expr>,
    /// Reduced `(Fr, MM, nonMM)`, `p`, `p × o`, `p` (equal to the unreduced without dependent speeds).
    reduced: Option<(Vec<Expr>, Vec<Expr>, Vec<Expr>)>,
}

/// Kane's method for a system of coordinates, speeds, constraints, bodies and loads.
///
/// ```
/// use sinew_mech::{KanesMethod, Load, Particle, World};
/// let w = World::new();
/// let a = w.arena();
/// let [q, u] = w.dynamicsymbols("q, u");
/// let [m, l, g] = w.symbols("m, l, g");
/// let [n, b] = w.frames("N, B");
/// let [o, p] = w.points("O, P");
/// b.orient_axis(n, n.z(), q)?;
/// b.set_ang_vel(n, u * n.z());
/// o.set_vel(n, w.zero());
/// p.set_pos(o, l * b.x());
/// p.v2pt_theory(o, n, b)?;
/// let bob = Particle::new("bob", p, m);
/// let mut kane = KanesMethod::builder(n, [q], [u])
///     .kd_eqs([a.sub(u, a.dt(q))])
///     .build()?;
/// kane.kanes_equations(&[bob.into()], &[Load::force(p, a.mul(m, g) * n.x())])?;
/// let mm = kane.mass_matrix_full()?;
/// assert_eq!(mm.shape(), (2, 2));
/// assert_eq!(mm[(1, 1)], a.mul(m, a.powi(l, 2)));
/// # Ok::<(), sinew_mech::MechError>(())
/// ```
pub struct KanesMethod<'w> {
    w: &'w World,
    frame: Frame<'w>,
    q: Vec<Expr>,
    u: Vec<Expr>,
    n_qdep: usize,
    n_udep: usize,
    udot: Vec<Expr>,
    /// `q̇ᵢ` → its solved value, for every coordinate.
    qdot_map: FxHashMap<Expr, Expr>,
    /// The solved `q̇` in coordinate order.
    qdot_solved: Vec<Expr>,
    k_kqdot: Vec<Expr>,
    k_ku: Vec<Expr>,
    f_k: Vec<Expr>,
    explicit_kinematics: bool,
    f_h: Vec<Expr>,
    k_nh: Vec<Expr>,
    f_nh: Vec<Expr>,
    k_dnh: Vec<Expr>,
    f_dnh: Vec<Expr>,
    ars: Option<Vec<Expr>>,
    solver: ConstraintSolver,
    formed: Option<Formed>,
}

fn check_dynamic(w: &World, e: Expr, what: &str) -> Result<()> {
    if w.arena().with_node(e, |n| matches!(n, Node::Dynamic(_, 0))) {
        Ok(())
    } else {
        Err(MechError::NotADynamicSymbol {
            what: what.to_owned(),
            expr: w.show(e),
        })
    }
}

fn count(what: &str, other: &str, got: usize, expected: usize) -> Result<()> {
    if got == expected {
        Ok(())
    } else {
        Err(MechError::Count {
            what: what.to_owned(),
            other: other.to_owned(),
            got,
            expected,
        })
    }
}

/// Row-major Jacobian of `exprs` with respect to the atoms `vars`.
fn jacobian(a: &Arena, exprs: &[Expr], vars: &[Expr]) -> Result<Vec<Expr>> {
    let mut out = vec![a.int(0); exprs.len() * vars.len()];
    for (j, &v) in vars.iter().enumerate() {
        for (i, d) in a.diff_many(exprs, v)?.into_iter().enumerate() {
            out[i * vars.len() + j] = d;
        }
    }
    Ok(out)
}

/// Errors if any of `exprs` depends on one of `vars`.
fn check_free_of(w: &World, exprs: &[Expr], vars: &[Expr], what: &str) -> Result<()> {
    let set: FxHashSet<Expr> = vars.iter().copied().collect();
    if let Some(&v) = w.arena().atoms(exprs).iter().find(|x| set.contains(x)) {
        return Err(MechError::NotLinear {
            what: what.to_owned(),
            var: w.show(v),
        });
    }
    Ok(())
}

/// `map` with every key sent to zero.
fn zero_map(a: &Arena, keys: &[Expr]) -> FxHashMap<Expr, Expr> {
    keys.iter().map(|&k| (k, a.int(0))).collect()
}

impl<'w> KanesMethod<'w> {
    /// Starts a Kane's method in the inertial `frame` with independent coordinates `q_ind` and
    /// independent speeds `u_ind` (SymPy's `KanesMethod(frame, q_ind, u_ind, ...)`).
    pub fn builder(
        frame: Frame<'w>,
        q_ind: impl AsRef<[Expr]>,
        u_ind: impl AsRef<[Expr]>,
    ) -> KanesMethodBuilder<'w> {
        KanesMethodBuilder {
            frame,
            q_ind: q_ind.as_ref().to_vec(),
            u_ind: u_ind.as_ref().to_vec(),
            kd_eqs: Vec::new(),
            q_dep: Vec::new(),
            config: Vec::new(),
            u_dep: Vec::new(),
            vel: Vec::new(),
            acc: None,
            explicit_kinematics: true,
            solver: ConstraintSolver::Symbolic,
        }
    }

    fn from_builder(b: KanesMethodBuilder<'w>) -> Result<KanesMethod<'w>> {
        let w = b.frame.w;
        let a = w.arena();
        let q: Vec<Expr> = b.q_ind.iter().chain(&b.q_dep).copied().collect();
        let u: Vec<Expr> = b.u_ind.iter().chain(&b.u_dep).copied().collect();
        let mut seen = FxHashSet::default();
        for &x in &q {
            check_dynamic(w, x, "coordinate")?;
        }
        for &x in &u {
            check_dynamic(w, x, "speed")?;
        }
        for &x in q.iter().chain(&u) {
            if !seen.insert(x) {
                return Err(MechError::Duplicate { name: w.show(x) });
            }
        }
        let (n, o, m) = (q.len(), u.len(), b.u_dep.len());
        count(
            "kinematic differential equations",
            "coordinates",
            b.kd_eqs.len(),
            n,
        )?;
        count(
            "configuration constraints",
            "dependent coordinates",
            b.config.len(),
            b.q_dep.len(),
        )?;
        count("velocity constraints", "dependent speeds", b.vel.len(), m)?;
        if let Some(acc) = &b.acc {
            count("acceleration constraints", "dependent speeds", acc.len(), m)?;
        }
        let qdot: Vec<Expr> = q.iter().map(|&x| a.dt(x)).collect();
        let udot: Vec<Expr> = u.iter().map(|&x| a.dt(x)).collect();

        // Kinematic differential equations: K_q̇ q̇ + K_u u + f_k = 0.
        let k_ku = jacobian(a, &b.kd_eqs, &u)?;
        let k_kqdot = jacobian(a, &b.kd_eqs, &qdot)?;
        let mut zero_qu = zero_map(a, &u);
        zero_qu.extend(zero_map(a, &qdot));
        let f_k = a.subs_many(&b.kd_eqs, &zero_qu);
        let both: Vec<Expr> = u.iter().chain(&qdot).copied().collect();
        let all: Vec<Expr> = k_ku.iter().chain(&k_kqdot).chain(&f_k).copied().collect();
        check_free_of(w, &all, &both, "kinematic differential equations")?;
        // q̇ = −K_q̇⁻¹ (K_u u + f_k).
        let rhs: Vec<Expr> = (0..n)
            .map(|i| {
                let terms = (0..o).map(|j| a.mul(k_ku[i * o + j], u[j]));
                a.add(a.sum(terms), f_k[i])
            })
            .collect();
        let sol = solve(a, n, &k_kqdot, 1, &rhs).map_err(|s| MechError::SingularKinematics {
            coordinates: s.columns.iter().map(|&j| w.show(q[j])).collect(),
        })?;
        let qdot_solved: Vec<Expr> = sol.iter().map(|&x| a.neg(x)).collect();
        let qdot_map: FxHashMap<Expr, Expr> = qdot
            .iter()
            .copied()
            .zip(qdot_solved.iter().copied())
            .collect();

        // Velocity constraints K_nh u + f_nh = 0, after q̇ → map.
        let vel = a.subs_many(&b.vel, &qdot_map);
        let k_nh = jacobian(a, &vel, &u)?;
        check_free_of(w, &k_nh, &u, "velocity constraints")?;
        let f_nh = a.subs_many(&vel, &zero_map(a, &u));
        let (k_dnh, f_dnh) = match &b.acc {
            Some(acc) => {
                let acc = a.subs_many(acc, &qdot_map);
                let k = jacobian(a, &acc, &udot)?;
                check_free_of(w, &k, &udot, "acceleration constraints")?;
                (k, a.subs_many(&acc, &zero_map(a, &udot)))
            }
            None => {
                // d/dt(K_nh u + f_nh) with u̇ = 0 is (d/dt K_nh) u + d/dt f_nh; then q̇ → map.
                let d = a.dt_many(&vel);
                let mut map = qdot_map.clone();
                map.extend(zero_map(a, &udot));
                (k_nh.clone(), a.subs_many(&d, &map))
            }
        };
        let p = o - m;
        let ars = if m > 0 && b.solver == ConstraintSolver::Symbolic {
            let b_ind: Vec<Expr> = (0..m)
                .flat_map(|i| k_nh[i * o..i * o + p].to_vec())
                .collect();
            let b_dep: Vec<Expr> = (0..m)
                .flat_map(|i| k_nh[i * o + p..(i + 1) * o].to_vec())
                .collect();
            let x = solve(a, m, &b_dep, p, &b_ind).map_err(|s| MechError::UndeterminedSpeeds {
                speeds: s.columns.iter().map(|&j| w.show(b.u_dep[j])).collect(),
            })?;
            Some(x.into_iter().map(|e| a.neg(e)).collect())
        } else if m > 0 {
            // Even without eliminating, refuse constraints that do not determine the dependent
            // speeds: the augmented system would be singular.
            let b_dep: Vec<Expr> = (0..m)
                .flat_map(|i| k_nh[i * o + p..(i + 1) * o].to_vec())
                .collect();
            let zeros = vec![a.int(0); m];
            solve(a, m, &b_dep, 1, &zeros).map_err(|s| MechError::UndeterminedSpeeds {
                speeds: s.columns.iter().map(|&j| w.show(b.u_dep[j])).collect(),
            })?;
            None
        } else {
            None
        };
        Ok(KanesMethod {
            w,
            frame: b.frame,
            q,
            u,
            n_qdep: b.q_dep.len(),
            n_udep: m,
            udot,
            qdot_map,
            qdot_solved,
            k_kqdot,
            k_ku,
            f_k,
            explicit_kinematics: b.explicit_kinematics,
            f_h: b.config,
            k_nh,
            f_nh,
            k_dnh,
            f_dnh,
            ars,
            solver: b.solver,
            formed: None,
        })
    }

    fn arena(&self) -> &'w Arena {
        self.w.arena()
    }

    fn o(&self) -> usize {
        self.u.len()
    }

    fn p(&self) -> usize {
        self.u.len() - self.n_udep
    }

    /// The coordinates `[q_ind; q_dep]` as a column.
    pub fn q(&self) -> Matrix<'w> {
        Matrix::column(self.arena(), self.q.clone())
    }

    /// The speeds `[u_ind; u_dep]` as a column.
    pub fn u(&self) -> Matrix<'w> {
        Matrix::column(self.arena(), self.u.clone())
    }

    /// The independent coordinates.
    pub fn q_ind(&self) -> &[Expr] {
        &self.q[..self.q.len() - self.n_qdep]
    }

    /// The dependent coordinates.
    pub fn q_dep(&self) -> &[Expr] {
        &self.q[self.q.len() - self.n_qdep..]
    }

    /// The independent speeds.
    pub fn u_ind(&self) -> &[Expr] {
        &self.u[..self.p()]
    }

    /// The dependent speeds.
    pub fn u_dep(&self) -> &[Expr] {
        &self.u[self.p()..]
    }

    /// The map `q̇ᵢ → (solved expression in q, u, t)` (SymPy's `kindiffdict()`).
    pub fn kindiffdict(&self) -> &FxHashMap<Expr, Expr> {
        &self.qdot_map
    }

    /// The configuration constraints as given (stored for linearisation, as in SymPy).
    pub fn configuration_constraints(&self) -> Matrix<'w> {
        Matrix::column(self.arena(), self.f_h.clone())
    }

    /// `K_nh` of the velocity constraints `K_nh u + f_nh = 0`, `m × o`.
    pub fn k_nh(&self) -> Matrix<'w> {
        Matrix::new(self.arena(), self.n_udep, self.o(), self.k_nh.clone())
    }

    /// `f_nh` of the velocity constraints, `m × 1`.
    pub fn f_nh(&self) -> Matrix<'w> {
        Matrix::column(self.arena(), self.f_nh.clone())
    }

    /// `A_rs = −B_dep⁻¹ B_ind` (`m × p`): `u_dep = A_rs u_ind` when `f_nh = 0`.
    pub fn ars(&self) -> Result<Matrix<'w>> {
        if self.n_udep == 0 {
            return Ok(Matrix::zeros(self.arena(), 0, self.p()));
        }
        let ars = self
            .ars
            .as_ref()
            .ok_or_else(|| MechError::EliminationSkipped {
                what: "A_rs".to_owned(),
            })?;
        Ok(Matrix::new(
            self.arena(),
            self.n_udep,
            self.p(),
            ars.clone(),
        ))
    }

    /// The dependent speeds in terms of the independent ones: `−B_dep⁻¹ (B_ind u_ind + f_nh)`.
    pub fn u_dependent_solution(&self) -> Result<Matrix<'w>> {
        let a = self.arena();
        let (o, p, m) = (self.o(), self.p(), self.n_udep);
        if m == 0 {
            return Ok(Matrix::zeros(a, 0, 1));
        }
        let b_dep: Vec<Expr> = (0..m)
            .flat_map(|i| self.k_nh[i * o + p..(i + 1) * o].to_vec())
            .collect();
        let rhs: Vec<Expr> = (0..m)
            .map(|i| {
                let t = (0..p).map(|j| a.mul(self.k_nh[i * o + j], self.u[j]));
                a.add(a.sum(t), self.f_nh[i])
            })
            .collect();
        let x = solve(a, m, &b_dep, 1, &rhs).map_err(|s| MechError::UndeterminedSpeeds {
            speeds: s
                .columns
                .iter()
                .map(|&j| self.w.show(self.u[p + j]))
                .collect(),
        })?;
        Ok(Matrix::column(a, x.into_iter().map(|e| a.neg(e)).collect()))
    }

    /// Forms Kane's equations `Fr + Fr* = 0` for `bodies` under `loads` and returns `(Fr, Fr*)`.
    ///
    /// With dependent speeds and [`ConstraintSolver::Symbolic`] these are SymPy's reduced vectors
    /// (`p` rows); with [`ConstraintSolver::Numeric`] they are the unreduced ones (`o` rows), the
    /// reduction needing `B_dep⁻¹`.
    pub fn kanes_equations(
        &mut self,
        bodies: &[Body<'w>],
        loads: &[Load<'w>],
    ) -> Result<(Matrix<'w>, Matrix<'w>)> {
        let a = self.arena();

        // Substitutions: S1 = {q̇ → map} for velocities and loads; S2 = {q̈ → d/dt(map)|, q̇ → map,
        // u̇ → 0} for the acceleration terms (the u̇ terms are carried by the partial velocities).
        let s1 = self.qdot_map.clone();
        let mut s2 = s1.clone();
        s2.extend(zero_map(a, &self.udot));
        let qdd = a.subs_many(&a.dt_many(&self.qdot_solved), &s2);
        for (&qi, &v) in self.q.iter().zip(&qdd) {
            s2.insert(a.dt(a.dt(qi)), v);
        }

        let Unreduced { fr, mm, nonmm } =
            generalized_forces(self.frame, &self.u, &s1, &s2, bodies, loads)?;

        let reduced = self.reduce(&fr, &mm, &nonmm);
        self.formed = Some(Formed {
            fr,
            mm,
            nonmm,
            reduced,
        });
        Ok((self.fr()?, self.frstar()?))
    }

    /// `x[:p] + A_rsᵀ x[p:]` for the rows of an `o × cols` matrix; `None` without `A_rs`.
    fn reduce_rows(&self, x: &[Expr], cols: usize) -> Option<Vec<Expr>> {
        let a = self.arena();
        let (p, m) = (self.p(), self.n_udep);
        if m == 0 {
            return Some(x.to_vec());
        }
        let ars = self.ars.as_ref()?;
        let mut out = Vec::with_capacity(p * cols);
        for i in 0..p {
            for c in 0..cols {
                let mut t = Vec::with_capacity(m + 1);
                t.push(x[i * cols + c]);
                for d in 0..m {
                    t.push(a.mul(ars[d * p + i], x[(p + d) * cols + c]));
                }
                out.push(a.sum(t));
            }
        }
        Some(out)
    }

    fn reduce(
        &self,
        fr: &[Expr],
        mm: &[Expr],
        nonmm: &[Expr],
    ) -> Option<(Vec<Expr>, Vec<Expr>, Vec<Expr>)> {
        Some((
            self.reduce_rows(fr, 1)?,
            self.reduce_rows(mm, self.o())?,
            self.reduce_rows(nonmm, 1)?,
        ))
    }

    fn formed(&self, what: &str) -> Result<&Formed> {
        self.formed.as_ref().ok_or_else(|| MechError::NotFormed {
            what: what.to_owned(),
        })
    }

    fn reduced(&self, what: &str) -> Result<(&[Expr], &[Expr], &[Expr])> {
        let f = self.formed(what)?;
        let (fr, mm, nonmm) = f
            .reduced
            .as_ref()
            .ok_or_else(|| MechError::EliminationSkipped {
                what: what.to_owned(),
            })?;
        Ok((fr, mm, nonmm))
    }

    /// The generalized active forces `Fr` (reduced when there are dependent speeds; unreduced with
    /// [`ConstraintSolver::Numeric`]).
    pub fn fr(&self) -> Result<Matrix<'w>> {
        let f = self.formed("Fr")?;
        match &f.reduced {
            Some((fr, _, _)) => Ok(Matrix::column(self.arena(), fr.clone())),
            None => Ok(Matrix::column(self.arena(), f.fr.clone())),
        }
    }

    /// The generalized inertia forces `Fr* = −(MM u̇ + nonMM)` (reduced as [`KanesMethod::fr`]).
    pub fn frstar(&self) -> Result<Matrix<'w>> {
        let a = self.arena();
        let f = self.formed("Fr*")?;
        let o = self.o();
        let (mm, nonmm) = match &f.reduced {
            Some((_, mm, nonmm)) => (mm, nonmm),
            None => (&f.mm, &f.nonmm),
        };
        let rows = nonmm.len();
        let out = (0..rows)
            .map(|i| {
                let t = (0..o).map(|j| a.mul(mm[i * o + j], self.udot[j]));
                a.neg(a.add(a.sum(t), nonmm[i]))
            })
            .collect();
        Ok(Matrix::column(a, out))
    }

    /// SymPy's `mass_matrix`: `[MM̃; K_dnh]`, `o × o` (with dependent speeds: the `p` reduced
    /// dynamical rows, then the `m` acceleration-constraint rows).
    pub fn mass_matrix(&self) -> Result<Matrix<'w>> {
        let (_, mm, _) = self.reduced("mass_matrix")?;
        let o = self.o();
        let mut data = mm.to_vec();
        data.extend_from_slice(&self.k_dnh);
        Ok(Matrix::new(self.arena(), o, o, data))
    }

    /// SymPy's `forcing`: `[F̃r − nonMM̃; −f_dnh]`, `o × 1`.
    pub fn forcing(&self) -> Result<Matrix<'w>> {
        let a = self.arena();
        let (fr, _, nonmm) = self.reduced("forcing")?;
        let mut data: Vec<Expr> = fr.iter().zip(nonmm).map(|(&f, &x)| a.sub(f, x)).collect();
        data.extend(self.f_dnh.iter().map(|&x| a.neg(x)));
        Ok(Matrix::column(a, data))
    }

    /// The kinematic "mass matrix": the identity with explicit kinematics, else `K_q̇`.
    pub fn mass_matrix_kin(&self) -> Matrix<'w> {
        let n = self.q.len();
        if self.explicit_kinematics {
            Matrix::eye(self.arena(), n)
        } else {
            Matrix::new(self.arena(), n, n, self.k_kqdot.clone())
        }
    }

    /// The kinematic forcing: the solved `q̇` with explicit kinematics, else `−(K_u u + f_k)`.
    pub fn forcing_kin(&self) -> Matrix<'w> {
        let a = self.arena();
        if self.explicit_kinematics {
            return Matrix::column(a, self.qdot_solved.clone());
        }
        let (n, o) = (self.q.len(), self.o());
        let data = (0..n)
            .map(|i| {
                let t = (0..o).map(|j| a.mul(self.k_ku[i * o + j], self.u[j]));
                a.neg(a.add(a.sum(t), self.f_k[i]))
            })
            .collect();
        Matrix::column(a, data)
    }

    /// SymPy's `mass_matrix_full`: `blockdiag(mass_matrix_kin, mass_matrix)`, `(n+o) × (n+o)`, for
    /// the state `[q; u]`.
    pub fn mass_matrix_full(&self) -> Result<Matrix<'w>> {
        Ok(self.mass_matrix_kin().block_diag(&self.mass_matrix()?))
    }

    /// SymPy's `forcing_full`: `[forcing_kin; forcing]`.
    pub fn forcing_full(&self) -> Result<Matrix<'w>> {
        Ok(self.forcing_kin().col_join(&self.forcing()?))
    }

    /// The dynamics with the constraint forces kept as unknowns, no `B_dep⁻¹` anywhere:
    ///
    /// ```text
    /// [ MM     −K_nhᵀ ] [ u̇ ]   [ Fr − nonMM ]
    /// [ K_dnh   0     ] [ λ ] = [ −f_dnh     ]      ((o+m) × (o+m), unreduced MM, nonMM, Fr)
    /// ```
    ///
    /// The constraint forces `K_nhᵀ λ` are orthogonal to every admissible velocity, so projecting the
    /// first block row on `[I_p  A_rsᵀ]` gives SymPy's reduced equations: the `u̇` of a numeric solve
    /// equal SymPy's for any nonsingular `B_dep`, while the pivoting is done numerically at each
    /// evaluation. Without dependent speeds this is [`KanesMethod::mass_matrix`].
    pub fn augmented_mass_matrix(&self) -> Result<Matrix<'w>> {
        let a = self.arena();
        let f = self.formed("augmented_mass_matrix")?;
        let (o, m) = (self.o(), self.n_udep);
        let s = o + m;
        let mut data = vec![a.int(0); s * s];
        for i in 0..o {
            for j in 0..o {
                data[i * s + j] = f.mm[i * o + j];
            }
            for d in 0..m {
                data[i * s + o + d] = a.neg(self.k_nh[d * o + i]);
            }
        }
        for d in 0..m {
            for j in 0..o {
                data[(o + d) * s + j] = self.k_dnh[d * o + j];
            }
        }
        Ok(Matrix::new(a, s, s, data))
    }

    /// The right-hand side of [`KanesMethod::augmented_mass_matrix`]: `[Fr − nonMM; −f_dnh]`.
    pub fn augmented_forcing(&self) -> Result<Matrix<'w>> {
        let a = self.arena();
        let f = self.formed("augmented_forcing")?;
        let mut data: Vec<Expr> =
            f.fr.iter()
                .zip(&f.nonmm)
                .map(|(&x, &y)| a.sub(x, y))
                .collect();
        data.extend(self.f_dnh.iter().map(|&x| a.neg(x)));
        Ok(Matrix::column(a, data))
    }

    /// `blockdiag(mass_matrix_kin, augmented_mass_matrix)`, for the unknowns `[q̇; u̇; λ]`.
    pub fn augmented_mass_matrix_full(&self) -> Result<Matrix<'w>> {
        Ok(self
            .mass_matrix_kin()
            .block_diag(&self.augmented_mass_matrix()?))
    }

    /// `[forcing_kin; augmented_forcing]`.
    pub fn augmented_forcing_full(&self) -> Result<Matrix<'w>> {
        Ok(self.forcing_kin().col_join(&self.augmented_forcing()?))
    }

    /// The constraint solver the method was built with.
    pub fn constraint_solver(&self) -> ConstraintSolver {
        self.solver
    }
}
