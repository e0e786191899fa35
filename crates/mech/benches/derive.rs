//! Derivation time of the n-link pendulum on a cart, from an empty world to `mass_matrix_full` and
//! `forcing_full` (`cargo bench -p sinew-mech --bench derive`).
// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use sinew_mech::World;
use sinew_mech::models::n_link_pendulum_on_cart;

fn derive(c: &mut Criterion) {
    let mut group = c.benchmark_group("n_link_pendulum_on_cart");
    group.sample_size(10);
    for n in [5usize, 10, 20, 40] {
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, &n| {
            b.iter(|| {
                let w = World::new();
                let m = n_link_pendulum_on_cart(&w, n, true, false).expect("model builds");
                let mm = m.kane.mass_matrix_full().expect("formed");
                let f = m.kane.forcing_full().expect("formed");
                (mm.len(), f.len(), w.arena().len())
            })
        });
    }
    group.finish();
}

criterion_group!(benches, derive);
criterion_main!(benches);
