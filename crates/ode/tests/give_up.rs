//! Giving up at a bounded cost: a run that creeps stops with the cause named
//! ([`Error::Stalled`]) after a bounded number of right-hand sides, instead of
//! running until `max_steps`. The wall time of each give-up is printed
//! (`cargo test -p sinew-ode --release --test give_up -- --nocapture`).

use sinew_ode::{Error, FnSystem, Method, Options, solve};
use std::time::Instant;

/// `x' = cos(1e8 t)` from t = 1e6: resolving the oscillation needs steps near
/// 1e-9, a billionth of t, so 1e15 steps to reach t = 2e6. The run stops
/// after 1000 such steps with [`Error::Stalled`].
#[test]
fn creeping_steps_end_the_run() {
    for m in Method::ALL {
        let mut sys = FnSystem::new(1, |t, _x: &[f64], dx: &mut [f64]| {
            dx[0] = (1e8 * t).cos();
        });
        let o = Options::new(m).max_steps(1_000_000);
        let start = Instant::now();
        let f = solve(&mut sys, 1e6, 2e6, &[0.0], &o).unwrap_err();
        let nfev = f.solution.stats.nfev;
        println!("{m:?}: {} after {nfev} rhs, {:?}", f.error, start.elapsed());
        match f.error {
            Error::Stalled {
                steps, ratio, t, ..
            } => {
                assert_eq!(steps, 1000, "{m:?}");
                assert_eq!(ratio, 1e-12, "{m:?}");
                assert!(t > 1e6 && t < 1e6 * (1.0 + 1e-8), "{m:?}: t = {t}");
            }
            ref e => panic!("{m:?}: {e}"),
        }
        assert!(f.solution.stats.naccept == 1000, "{m:?}");
    }
}
