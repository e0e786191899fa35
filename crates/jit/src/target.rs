//! The compilation target: the host ISA with the crate's Cranelift settings, whether it has a fused
//! multiply-add, and a JIT builder that resolves the math library's symbols.

use std::sync::OnceLock;

use cranelift_codegen::isa::OwnedTargetIsa;
use cranelift_codegen::settings::{self, Configurable};
use cranelift_jit::JITBuilder;
use cranelift_module::default_libcall_names;

use crate::error::{JitError, Result};
use crate::math;

/// A JIT builder for `isa` that resolves the math library's symbols ([`math::symbols`]).
pub(crate) fn math_builder(isa: OwnedTargetIsa) -> JITBuilder {
    let mut jb = JITBuilder::with_isa(isa, default_libcall_names());
    for (name, p) in math::symbols() {
        jb.symbol(name, p);
    }
    jb
}

/// The host ISA with the crate's Cranelift settings (with or without the verifier), built once
/// per process.
pub(crate) fn isa(verifier: bool) -> Result<OwnedTargetIsa> {
    static ISAS: [OnceLock<std::result::Result<OwnedTargetIsa, String>>; 2] =
        [OnceLock::new(), OnceLock::new()];
    ISAS[verifier as usize]
        .get_or_init(|| {
            let mut fb = settings::builder();
            let set = |fb: &mut settings::Builder, k: &str, v: &str| {
                fb.set(k, v).map_err(|e| format!("setting {k}={v}: {e}"))
            };
            // `none`: no e-graph pass. The IR arrives with its values computed once, constants
            // pooled and folded, negations and products fused and the instructions scheduled for
            // register pressure; the e-graph found nothing to remove and re-placed loads and
            // constants (live longer, more spills). Measured on the tutorial model (callgrind):
            // `(M, F)` 1749 -> 1708 instructions per evaluation, its Cranelift time -17%, the
            // results bit for bit the same.
            set(&mut fb, "opt_level", "none")?;
            set(
                &mut fb,
                "enable_verifier",
                if verifier { "true" } else { "false" },
            )?;
            set(&mut fb, "use_colocated_libcalls", "false")?;
            set(&mut fb, "is_pic", "false")?;
            let builder = cranelift_native::builder().map_err(|e| e.to_string())?;
            builder
                .finish(settings::Flags::new(fb))
                .map_err(|e| e.to_string())
        })
        .clone()
        .map_err(JitError::Codegen)
}

/// True if the ISA has a fused multiply-add Cranelift emits natively (x86-64 `has_fma`; other
/// ISAs are treated as not having one, which costs speed, not accuracy).
pub(crate) fn has_fma(isa: &OwnedTargetIsa) -> bool {
    isa.isa_flags()
        .iter()
        .any(|f| f.name == "has_fma" && f.as_bool() == Some(true))
}
