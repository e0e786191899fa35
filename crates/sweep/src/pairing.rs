//! The pairing order of a two-lane sweep: partners are neighbours in parameter space (Z-order of
//! the design points), because similar runs take similar steps and share one step sequence.

/// The positions of `runs` in pairing order: sorted by the Z-order (Morton) key of their design
/// points, each coordinate scaled to the range it spans over these runs, so that consecutive
/// positions are close in parameter space. Ties keep run order; deterministic for a run list.
pub fn pairing_order(points: &[Vec<f64>], runs: &[usize]) -> Vec<usize> {
    let d = points.first().map_or(0, Vec::len);
    let bits = (63 / d.max(1)).clamp(1, 16) as u32;
    let dims = d.min(63);
    let span: Vec<(f64, f64)> = (0..dims)
        .map(|j| {
            runs.iter()
                .map(|&i| points[i][j])
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(v), hi.max(v))
                })
        })
        .collect();
    let key = |i: usize| -> u64 {
        let q: Vec<u64> = span
            .iter()
            .enumerate()
            .map(|(j, &(lo, hi))| {
                let u = if hi > lo {
                    (points[i][j] - lo) / (hi - lo)
                } else {
                    0.0
                };
                (u * f64::from((1u32 << bits) - 1)).round() as u64
            })
            .collect();
        let mut k = 0u64;
        for b in (0..bits).rev() {
            for qj in &q {
                k = (k << 1) | ((qj >> b) & 1);
            }
        }
        k
    };
    let mut order: Vec<(u64, usize)> = runs.iter().enumerate().map(|(k, &i)| (key(i), k)).collect();
    order.sort_unstable();
    order.into_iter().map(|(_, k)| k).collect()
}
