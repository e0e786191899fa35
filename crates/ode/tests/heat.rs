//! A larger stiff system with a finite-difference Jacobian: the 1-D heat
//! equation by the method of lines, whose semi-discrete solution is known
//! exactly (an eigenvector of the discrete Laplacian).

use sinew_ode::{Method, Options, Solver, System};

struct Heat {
    n: usize,
}

impl System for Heat {
    fn dim(&self) -> usize {
        self.n
    }
    fn rhs(&mut self, _t: f64, u: &[f64], du: &mut [f64]) {
        let n = self.n;
        let dx = 1.0 / (n + 1) as f64;
        let c = 1.0 / (dx * dx);
        for i in 0..n {
            let l = if i > 0 { u[i - 1] } else { 0.0 };
            let r = if i + 1 < n { u[i + 1] } else { 0.0 };
            du[i] = c * (l - 2.0 * u[i] + r);
        }
    }
}

#[test]
fn heat_equation_with_fd_jacobian() {
    // n = 80 takes the faer LU path (n >= 64), n = 40 the small one.
    for n in [40, 80] {
        heat(n);
    }
}

fn heat(n: usize) {
    let dx = 1.0 / (n + 1) as f64;
    let pi = std::f64::consts::PI;
    // Semi-discrete eigenpair: u_i = sin(pi x_i), lambda = -4/dx^2 sin^2(pi dx / 2).
    let lambda = -4.0 / (dx * dx) * (pi * dx / 2.0).sin().powi(2);
    // Add the highest mode (eigenvalue ~ -6.7e3) to make the problem stiff.
    let k = n;
    let lambda_k = -4.0 / (dx * dx) * (k as f64 * pi * dx / 2.0).sin().powi(2);
    let u0: Vec<f64> = (1..=n)
        .map(|i| {
            let x = i as f64 * dx;
            (pi * x).sin() + (k as f64 * pi * x).sin()
        })
        .collect();
    let t1 = 0.1;
    let exact: Vec<f64> = (1..=n)
        .map(|i| {
            let x = i as f64 * dx;
            (pi * x).sin() * (lambda * t1).exp() + (k as f64 * pi * x).sin() * (lambda_k * t1).exp()
        })
        .collect();
    let mut solver = Solver::new(n);
    for m in [Method::Radau5, Method::Rodas5P, Method::Bdf] {
        let rtol = 1e-6;
        // The default mode: the tolerances as given (the step bound below
        // checks stiffness handling at this rtol).
        let o = Options::new(m).rtol(rtol).atol(1e-9);
        let sol = solver.solve(&mut Heat { n }, 0.0, t1, &u0, &o).unwrap();
        let err = sol
            .last_state()
            .unwrap()
            .iter()
            .zip(&exact)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        println!("{m:?}: heat n={n} err {err:.2e} {:?}", sol.stats);
        // |u| ~ 0.37 at t1: 100 rtol covers global accumulation (BDF with
        // its tolerance as given is ~1.5 digits short of rtol on the Test
        // Set, see stiff_accuracy).
        assert!(err < 100.0 * rtol, "{m:?}: {err}");
        // Stiffness handled: far fewer steps than an explicit method's
        // stability limit would need (t1 |lambda_max| / 3.3 ~ 200 for n = 40).
        assert!(
            sol.stats.naccept < 150,
            "{m:?}: {} steps",
            sol.stats.naccept
        );
        // Finite-difference Jacobians were used (n evaluations each).
        assert!(sol.stats.njev > 0);
        if m == Method::Radau5 {
            // Jacobian reuse: on a linear problem the Newton contraction is
            // at round-off level (< 0.001), so RADAU5 keeps its first Jacobian.
            assert_eq!(sol.stats.njev, 1);
        }
    }
}
