//! With the `c-baseline` feature, compiles the committed C of the synthetic benchmark kernels
//! (`benches/c/synthetic_*.c`, written by `cargo run -p sinew-jit --example emit`) and of the
//! tutorial's `(M, F)` kernel (`benches/c/tutorial_*.c`, Sinew's and SymPy's C, see
//! `benches/c/regenerate_tutorial.sh`) with the system C compiler at `-O2 -ffp-contract=off`, for
//! the gcc comparisons: gcc keeps every product and sum as the C states it. The committed Sinew C
//! is the uncontracted IR, bit-identical to the uncontracted JIT kernel the bench shows beside the
//! default one (which fuses products into multiply-adds explicitly, `LowerOptions::contract`).
//! Without the feature, does nothing.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    #[cfg(feature = "c-baseline")]
    {
        println!("cargo:rerun-if-changed=benches/c");
        cc::Build::new()
            .file("benches/c/synthetic_1k.c")
            .file("benches/c/synthetic_10k.c")
            .file("benches/c/tutorial_sinew.c")
            .file("benches/c/tutorial_sympy.c")
            .opt_level(2)
            .flag("-ffp-contract=off")
            .flag("-fno-fast-math")
            .warnings(false)
            .compile("sinew_c_baseline");
        println!("cargo:rustc-link-lib=m");
    }
}
