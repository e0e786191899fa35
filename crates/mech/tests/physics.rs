//! Physics checks by integration with a fixed-step RK4 written here (the ODE crate is developed in
//! parallel): energy conservation of the conservative double pendulum, and the holonomic and
//! velocity constraint residuals of the arm and lever along a trajectory.

mod common;

use common::*;
use sinew_mech::{ConstraintSolver, Matrix, World};
use sinew_sym::{Expr, FxHashMap};

/// `ẋ = M⁻¹ F` for the state `[q; u]` of a model, evaluated by the interpreter.
struct Rhs<'a> {
    m: Matrix<'a>,
    f: Matrix<'a>,
    states: Vec<Expr>,
    values: FxHashMap<Expr, f64>,
}

impl<'a> Rhs<'a> {
    fn new(model: &Model<'a>, params: &[f64]) -> Rhs<'a> {
        let k = &model.kane;
        let states: Vec<Expr> = k
            .q()
            .as_slice()
            .iter()
            .chain(k.u().as_slice())
            .copied()
            .collect();
        let mut values = FxHashMap::default();
        for (&p, &v) in model.params.iter().zip(params) {
            values.insert(p, v);
        }
        Rhs {
            m: k.mass_matrix_full().unwrap(),
            f: k.forcing_full().unwrap(),
            states,
            values,
        }
    }

    fn bind(&mut self, x: &[f64]) {
        for (&s, &v) in self.states.iter().zip(x) {
            self.values.insert(s, v);
        }
    }

    fn eval(&mut self, x: &[f64]) -> Vec<f64> {
        self.bind(x);
        let m = eval(&self.m, &self.values);
        let f = eval(&self.f, &self.values);
        lu_solve(x.len(), &m, &f)
    }

    fn value(&mut self, e: &[Expr], x: &[f64]) -> Vec<f64> {
        self.bind(x);
        self.m
            .arena()
            .eval_many(e, |a| self.values.get(&a).copied())
            .unwrap()
    }
}

fn rk4_step(rhs: &mut Rhs<'_>, x: &[f64], h: f64) -> Vec<f64> {
    let axpy = |x: &[f64], k: &[f64], s: f64| -> Vec<f64> {
        x.iter().zip(k).map(|(a, b)| a + s * b).collect()
    };
    let k1 = rhs.eval(x);
    let k2 = rhs.eval(&axpy(x, &k1, h / 2.0));
    let k3 = rhs.eval(&axpy(x, &k2, h / 2.0));
    let k4 = rhs.eval(&axpy(x, &k3, h));
    (0..x.len())
        .map(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
        .collect()
}

/// Largest relative energy change over `t ∈ [0, 2]` s with step `h`.
fn energy_drift(h: f64) -> f64 {
    let w = World::new();
    let model = double_pendulum(&w).unwrap();
    let energy = model.energy.unwrap();
    // m1, m2, l1, l2, g
    let mut rhs = Rhs::new(&model, &[1.3, 0.7, 0.9, 1.1, 9.81]);
    let mut x = vec![1.2, -0.8, 0.5, -1.5];
    let e0 = rhs.value(&[energy], &x)[0];
    let steps = (2.0 / h).round() as usize;
    let mut worst = 0.0f64;
    for _ in 0..steps {
        x = rk4_step(&mut rhs, &x, h);
        let e = rhs.value(&[energy], &x)[0];
        worst = worst.max(((e - e0) / e0).abs());
    }
    worst
}

/// The double pendulum of uniform rods under gravity conserves energy. With RK4 the energy error is
/// the global error O(h⁴): at h = 2 ms the drift over 2 s (a large-amplitude motion, 1000 steps) is
/// measured at 1.1e-8 relative, and halving h divides it by 15.6. A wrong inertia term, a missing
/// gyroscopic term or a sign error would change the energy at first order in time (relative drift
/// ≳ 1e-2 over 2 s), so the thresholds 1e-7 and a ratio above 10 are safe both ways.
#[test]
fn double_pendulum_conserves_energy() {
    let coarse = energy_drift(2e-3);
    let fine = energy_drift(1e-3);
    println!(
        "energy drift: h = 2 ms {coarse:.2e}, h = 1 ms {fine:.2e}, ratio {:.1}",
        coarse / fine
    );
    assert!(coarse < 1e-7, "energy drift {coarse:e} at h = 2 ms");
    assert!(
        coarse / fine > 10.0,
        "RK4 energy error must shrink like h^4: {coarse:e} -> {fine:e}"
    );
}

/// Along an RK4 integration of the arm and lever (no muscles) from the tutorial's consistent initial
/// configuration with a consistent initial velocity, the three holonomic and three velocity
/// constraints, which the equations enforce only at acceleration level, stay satisfied to the
/// integration error: ≤ 1e-9 over 0.5 s at h = 1 ms (measured 1.1e-12 holonomic, 1.6e-12 velocity:
/// the initial configuration from the tutorial's fsolve already has a residual of 1.1e-12). Wrong constraint rows in the mass matrix make
/// the hand leave the lever at first order (residual ~1e-2 within the first 0.1 s).
#[test]
fn arm_lever_constraints_hold_along_a_trajectory() {
    let w = World::new();
    let model = arm_lever(&w, ConstraintSolver::Symbolic).unwrap();
    let holonomic = model.holonomic.clone().unwrap();
    let params = [
        0.31, 0.15, -0.31, 0.2, 0.3, 0.3, 1.0, 2.3, 1.7, 9.81, 5.0, 0.5, 0.03,
    ];
    let mut rhs = Rhs::new(&model, &params);
    let q0 = [
        0.08726646259971647,
        -0.010644176003745788,
        0.16491940548323492,
        1.54789984841225,
    ];
    // A consistent initial velocity: u1 = 0.8 rad/s, the dependent speeds from the constraints.
    let u_dep = model.kane.u_dependent_solution().unwrap();
    let mut x = q0.to_vec();
    x.extend([0.8, 0.0, 0.0, 0.0]);
    let ud = rhs.value(u_dep.as_slice(), &x);
    x[5..8].copy_from_slice(&ud);
    let a = w.arena();
    // Velocity constraints: K_nh u + f_nh.
    let k_nh = model.kane.k_nh();
    let f_nh = model.kane.f_nh();
    let u = model.kane.u();
    let vel_res: Vec<Expr> = (0..3)
        .map(|i| {
            let t = (0..4).map(|j| a.mul(k_nh[(i, j)], u[j]));
            a.add(a.sum(t), f_nh[i])
        })
        .collect();
    let residual = |rhs: &mut Rhs<'_>, x: &[f64]| {
        let h = rhs.value(holonomic.as_slice(), x);
        let v = rhs.value(&vel_res, x);
        (
            h.iter().fold(0.0f64, |m, r| m.max(r.abs())),
            v.iter().fold(0.0f64, |m, r| m.max(r.abs())),
        )
    };
    let (h0, v0) = residual(&mut rhs, &x);
    assert!(h0 < 2e-12 && v0 < 1e-12, "initial residuals {h0:e}, {v0:e}");
    let mut worst = (0.0f64, 0.0f64);
    for _ in 0..500 {
        x = rk4_step(&mut rhs, &x, 1e-3);
        let (hr, vr) = residual(&mut rhs, &x);
        worst = (worst.0.max(hr), worst.1.max(vr));
    }
    println!(
        "arm: max holonomic residual {:.2e}, velocity {:.2e}; q1(0.5 s) = {:.6}",
        worst.0, worst.1, x[0]
    );
    assert!(worst.0 < 1e-9, "holonomic residual {:e}", worst.0);
    assert!(worst.1 < 1e-9, "velocity residual {:e}", worst.1);
    // The lever did move (the check is not vacuous).
    assert!(
        (x[0] - q0[0]).abs() > 1e-2,
        "q1 moved from {} to {}",
        q0[0],
        x[0]
    );
}
