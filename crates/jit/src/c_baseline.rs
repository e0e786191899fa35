//! The gcc -O2 builds of the tutorial's `(M, F)` kernel that this crate's `build.rs` links with the
//! `c-baseline` feature: Sinew's own C (`benches/c/tutorial_sinew.c`, `sinew emit-c`) and SymPy's
//! `cse` + `ccode` C (`benches/c/tutorial_sympy.c`), the codegen baselines of the facade's
//! `benches/tutorial_kernel.rs` and `tests/c_baseline.rs` (root feature `c-baseline`). They live
//! here because this crate is the one boundary where Sinew calls native code through `unsafe`.
//!
//! The C functions take bare pointers; they are declared here with fixed-length array
//! references, so the lengths are part of the (safe) Rust signature and no caller writes
//! `unsafe`. Array layout (`src/compile.rs`, `tests/data/arm_lever.json`): `t` the time (1), `x`
//! the states (10), `r` the inputs (2), `p` the parameters (19), `cache` the parameter-only
//! values the prelude computes ([`CACHE_LEN`]), `m` the mass matrix row-major (100), `f` the
//! forcing (10).

/// Number of states.
pub const N_X: usize = 10;
/// Number of inputs.
pub const N_R: usize = 2;
/// Number of parameters.
pub const N_P: usize = 19;
/// Length of the parameter cache of Sinew's kernel: `mass_forcing_CACHE_LEN` in
/// `benches/c/tutorial_sinew.c` (the `c_baseline` test checks it against the JIT kernel).
pub const CACHE_LEN: usize = 49;

// SAFETY: the declarations match the definitions in benches/c/tutorial_sinew.c and
// benches/c/tutorial_sympy.c (generated for exactly these array lengths; the `c_baseline` test
// checks that tutorial_sinew.c is the current `emit_c` output of the kernel whose array
// declarations have these lengths). Each function reads only the elements of its `const`
// arrays and writes only the elements of its output arrays, all within the stated lengths, keeps
// no state and touches no global, so calling it with any valid references is sound, and the
// `&mut` arguments cannot alias the shared ones (the C's `restrict` qualifiers hold).
unsafe extern "C" {
    /// Sinew's prelude: the parameter-only values into `cache`.
    #[link_name = "mass_forcing_prelude"]
    pub safe fn sinew_prelude(
        t: &[f64; 1],
        x: &[f64; N_X],
        r: &[f64; N_R],
        p: &[f64; N_P],
        cache: &mut [f64; CACHE_LEN],
    );
    /// Sinew's main function: `M` and `F` from the inputs and the cache.
    #[link_name = "mass_forcing"]
    pub safe fn sinew_main(
        t: &[f64; 1],
        x: &[f64; N_X],
        r: &[f64; N_R],
        p: &[f64; N_P],
        cache: &[f64; CACHE_LEN],
        m: &mut [f64; N_X * N_X],
        f: &mut [f64; N_X],
    );
    /// SymPy's function: `M` and `F` from the inputs, everything recomputed.
    pub safe fn tutorial_sympy(
        t: &[f64; 1],
        x: &[f64; N_X],
        r: &[f64; N_R],
        p: &[f64; N_P],
        m: &mut [f64; N_X * N_X],
        f: &mut [f64; N_X],
    );
}
