//! Sinew's own `asinh` against the standard library's, over every binade that matters.

/// Distance in units in the last place between two finite doubles of the same sign.
fn ulps(a: f64, b: f64) -> u64 {
    (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
}

/// Within 2 ulp of `f64::asinh` (itself within about 1 ulp of the exact value) on 2·10⁵
/// log-uniform arguments in ±[1e-300, 1e300], odd, and exact on the special values.
#[test]
fn asinh_matches_the_standard_library() {
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut worst = 0;
    for _ in 0..200_000 {
        let x = 10f64.powf(-300.0 + 600.0 * next());
        for x in [x, -x] {
            let (got, want) = (sinew_sym::asinh(x), x.asinh());
            let d = ulps(got, want);
            assert!(d <= 2, "asinh({x:e}) = {got:e}, std {want:e}: {d} ulp");
            worst = worst.max(d);
        }
    }
    // the moderate range the force–velocity curve uses, densely
    for i in -100_000..=100_000 {
        let x = i as f64 * 1e-4;
        let d = ulps(sinew_sym::asinh(x), x.asinh());
        assert!(d <= 2, "asinh({x}) off by {d} ulp");
        worst = worst.max(d);
    }
    assert!(worst <= 2);
    for x in [0.0, -0.0, f64::INFINITY, f64::NEG_INFINITY, 5e-324, -5e-324] {
        assert_eq!(sinew_sym::asinh(x).to_bits(), x.asinh().to_bits(), "{x}");
    }
    assert!(sinew_sym::asinh(f64::NAN).is_nan());
}
