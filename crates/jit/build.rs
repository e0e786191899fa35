//! With the `c-baseline` feature, compiles the committed C of the synthetic benchmark kernels
//! (`benches/c/*.c`, written by `cargo run -p sinew-jit --example emit`) with the system C compiler
//! at `-O2 -ffp-contract=off`, for the `eval` bench's gcc comparison. Without it, does nothing.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    #[cfg(feature = "c-baseline")]
    {
        println!("cargo:rerun-if-changed=benches/c");
        cc::Build::new()
            .file("benches/c/synthetic_1k.c")
            .file("benches/c/synthetic_10k.c")
            .opt_level(2)
            .flag("-ffp-contract=off")
            .flag("-fno-fast-math")
            .warnings(false)
            .compile("sinew_c_baseline");
        println!("cargo:rustc-link-lib=m");
    }
}
