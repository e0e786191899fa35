//! [`Options::norm_groups`]: several independent systems interleaved in one state, each held to
//! its own tolerance (the layout of a two-lane SIMD right-hand side).

use sinew_ode::{Error, FnSystem, Method, Options, Solver, System};

const EXPLICIT: [Method; 3] = [Method::Dopri5, Method::Tsit5, Method::Dop853];

/// Van der Pol (μ = 2) twice, interleaved: `[a_1, b_1, a_2, b_2]`.
fn two_vdp(mu: [f64; 2]) -> impl System {
    FnSystem::new(4, move |_t, x: &[f64], dx: &mut [f64]| {
        for lane in 0..2 {
            let (y, v) = (x[lane], x[2 + lane]);
            dx[lane] = v;
            dx[2 + lane] = mu[lane] * (1.0 - y * y) * v - y;
        }
    })
}

fn one_vdp(mu: f64) -> impl System {
    FnSystem::new(2, move |_t, x: &[f64], dx: &mut [f64]| {
        dx[0] = x[1];
        dx[1] = mu * (1.0 - x[0] * x[0]) * x[1] - x[0];
    })
}

/// Two identical systems take exactly the steps of one, and each lane equals the single solve bit
/// for bit: each system's norm sums its own components in the single solve's order, and the
/// initial step is chosen per system the same way. The single solve's work counters are the pair's.
#[test]
fn identical_systems_take_the_steps_of_one() {
    for m in EXPLICIT {
        for t_eval in [
            None,
            Some((0..=40).map(|k| 0.25 * f64::from(k)).collect::<Vec<_>>()),
        ] {
            let mut o = Options::new(m).rtol(1e-7).atol(1e-9).tstops(vec![3.3]);
            if let Some(te) = &t_eval {
                o = o.t_eval(te.clone());
            }
            let single = Solver::new(2)
                .solve(&mut one_vdp(2.0), 0.0, 10.0, &[2.0, 0.0], &o)
                .unwrap();
            let pair = Solver::new(4)
                .solve(
                    &mut two_vdp([2.0, 2.0]),
                    0.0,
                    10.0,
                    &[2.0, 2.0, 0.0, 0.0],
                    &o.clone().norm_groups(2),
                )
                .unwrap();
            assert_eq!(pair.t, single.t, "{m:?}");
            for (p, s) in pair.states().zip(single.states()) {
                assert_eq!([p[0], p[2]], [s[0], s[1]], "{m:?}");
                assert_eq!([p[1], p[3]], [s[0], s[1]], "{m:?}");
            }
            assert_eq!(pair.stats, single.stats, "{m:?}");
        }
    }
}

/// Two different systems (μ = 0.5 and μ = 3): every accepted step passes both systems' own error
/// tests, so each lane is about as accurate as alone. Against a single solve at rtol 1e-12
/// (reference), each lane's error at t = 10 is at most 2× the single solve's own error at the same
/// tolerance: the shared step sequence is the finer of the two, but the global error is not
/// monotone in the steps (measured: 0.4–1.13× for DOPRI5 and Tsit5, ≤ 0.05× for DOP853). The pair
/// takes at least as many steps as the harder system alone.
#[test]
fn each_system_meets_its_own_tolerance() {
    let mu = [0.5, 3.0];
    for m in EXPLICIT {
        let o = Options::new(m).rtol(1e-7).atol(1e-9).t_eval(vec![10.0]);
        let fine = Options::new(m).rtol(1e-12).atol(1e-14).t_eval(vec![10.0]);
        let pair = Solver::new(4)
            .solve(
                &mut two_vdp(mu),
                0.0,
                10.0,
                &[2.0, 2.0, 0.0, 0.0],
                &o.clone().norm_groups(2),
            )
            .unwrap();
        let end = pair.states().last().unwrap().to_vec();
        let mut max_single_steps = 0;
        for lane in 0..2 {
            let solve = |o: &Options| {
                Solver::new(2)
                    .solve(&mut one_vdp(mu[lane]), 0.0, 10.0, &[2.0, 0.0], o)
                    .unwrap()
            };
            let (alone, reference) = (solve(&o), solve(&fine));
            max_single_steps = max_single_steps.max(alone.stats.naccept);
            let r = reference.states().last().unwrap();
            let a = alone.states().last().unwrap();
            let err = |y: [f64; 2]| ((y[0] - r[0]).powi(2) + (y[1] - r[1]).powi(2)).sqrt();
            let (e_pair, e_alone) = (err([end[lane], end[2 + lane]]), err([a[0], a[1]]));
            assert!(
                e_pair <= 2.0 * e_alone,
                "{m:?} lane {lane}: paired error {e_pair:e}, alone {e_alone:e}"
            );
        }
        assert!(pair.stats.naccept >= max_single_steps, "{m:?}");
    }
}

/// Paired with a much easier system (a slow decay, whose norm stays below the Van der Pol
/// oscillator's and whose initial step is longer), a system takes exactly its own steps and its
/// lane equals the single solve bit for bit: the norm is the larger of the two systems' norms, not
/// their mean (with the mean, the pair would take different, fewer steps).
#[test]
fn an_easier_partner_does_not_change_the_steps() {
    let mut pair_sys = FnSystem::new(4, |_t, x: &[f64], dx: &mut [f64]| {
        dx[0] = x[2];
        dx[2] = 2.0 * (1.0 - x[0] * x[0]) * x[2] - x[0];
        dx[1] = -0.01 * x[1];
        dx[3] = -0.01 * x[3];
    });
    for m in EXPLICIT {
        let o = Options::new(m).rtol(1e-7).atol(1e-9);
        let single = Solver::new(2)
            .solve(&mut one_vdp(2.0), 0.0, 10.0, &[2.0, 0.0], &o)
            .unwrap();
        let x0 = [2.0, 1.0, 0.0, 1.0];
        let pair = Solver::new(4)
            .solve(&mut pair_sys, 0.0, 10.0, &x0, &o.clone().norm_groups(2))
            .unwrap();
        assert_eq!(pair.t, single.t, "{m:?}");
        for (p, s) in pair.states().zip(single.states()) {
            assert_eq!([p[0], p[2]], [s[0], s[1]], "{m:?}");
        }
        let mean = Solver::new(4)
            .solve(&mut pair_sys, 0.0, 10.0, &x0, &o)
            .unwrap();
        assert_ne!(mean.t.len(), single.t.len(), "{m:?}");
    }
}

/// A partner at rest (`x' = 0`, no information for the initial step) neither shortens the first
/// step nor any other: the oscillator takes exactly its own steps. (Before the rest partner was
/// kept out of the initial-step vote, it imposed Hairer's 1e-6 fallback on the pair: checked,
/// the step sequences then differ.)
#[test]
fn a_partner_at_rest_does_not_change_the_steps() {
    let mut pair_sys = FnSystem::new(4, |_t, x: &[f64], dx: &mut [f64]| {
        dx[0] = x[2];
        dx[2] = 2.0 * (1.0 - x[0] * x[0]) * x[2] - x[0];
        dx[1] = 0.0;
        dx[3] = 0.0;
    });
    for m in EXPLICIT {
        let o = Options::new(m).rtol(1e-7).atol(1e-9);
        let single = Solver::new(2)
            .solve(&mut one_vdp(2.0), 0.0, 10.0, &[2.0, 0.0], &o)
            .unwrap();
        let pair = Solver::new(4)
            .solve(
                &mut pair_sys,
                0.0,
                10.0,
                &[2.0, 0.3, 0.0, -0.7],
                &o.clone().norm_groups(2),
            )
            .unwrap();
        assert_eq!(pair.t, single.t, "{m:?}");
        for (p, s) in pair.states().zip(single.states()) {
            assert_eq!([p[0], p[2]], [s[0], s[1]], "{m:?}");
            assert_eq!([p[1], p[3]], [0.3, -0.7], "{m:?}");
        }
    }
}

/// `norm_groups` must divide the dimension, be at least 1, and is for explicit methods only.
#[test]
fn bad_norm_groups_are_reported() {
    let mut sys = two_vdp([1.0, 1.0]);
    let x0 = [2.0, 2.0, 0.0, 0.0];
    for (m, g) in [
        (Method::Dopri5, 0),
        (Method::Dopri5, 3),
        (Method::Radau5, 2),
        (Method::Rodas5P, 2),
        (Method::Bdf, 2),
    ] {
        let o = Options::new(m).norm_groups(g);
        match Solver::new(4).solve(&mut sys, 0.0, 1.0, &x0, &o) {
            Err(f) => match f.error {
                Error::BadInput { what } => assert!(what.contains("norm_groups"), "{what}"),
                other => panic!("{m:?} {g}: {other:?}"),
            },
            Ok(_) => panic!("{m:?} with norm_groups {g} accepted"),
        }
    }
}
