//! With the `c-baseline` feature, compiles the committed C of the tutorial's `(M, F)` kernel,
//! Sinew's own (`benches/c/tutorial_sinew.c`, from `sinew emit-c`) and SymPy's `cse` + `ccode`
//! output (`benches/c/tutorial_sympy.c`), with the system C compiler at `-O2
//! -ffp-contract=off` (no fused multiply-adds, so that gcc evaluates the same roundings as the
//! JIT), for the `tutorial_kernel` bench and the `c_baseline` test (issue #3). Without the
//! feature it does nothing. Regenerate the C with `benches/c/regenerate.sh`.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    #[cfg(feature = "c-baseline")]
    {
        println!("cargo:rerun-if-changed=benches/c");
        cc::Build::new()
            .file("benches/c/tutorial_sinew.c")
            .file("benches/c/tutorial_sympy.c")
            .opt_level(2)
            .flag("-ffp-contract=off")
            .flag("-fno-fast-math")
            .warnings(false)
            .compile("sinew_tutorial_c_baseline");
        println!("cargo:rustc-link-lib=m");
    }
}
