//! The two-lane helper modules: the `preserve_all` functions that paired scalar calls
//! ([`PairKind`]) and the two-lane code's rare library fallbacks call, each kind's compiled once
//! per process into a JIT module of its own (never freed) whose symbols kernels import.

use std::sync::OnceLock;

use cranelift_codegen::Context;
use cranelift_frontend::FunctionBuilderContext;
use cranelift_jit::JITModule;
use cranelift_module::{FuncId, Module};

use crate::callee::PairKind;
use crate::codegen::{HelperBody, codegen_err, define_helper};
use crate::error::{JitError, Result};
use crate::target::{has_fma, isa, math_builder};

/// Declares and defines in `module` the two-lane helper of `kind` (named [`PairKind::symbol`]):
/// the inline two-lane math of [`crate::vmath`] on its argument, exactly what the two-lane kernel
/// computes inline, as a `preserve_all` function ([`helper_signature`]). Its rare library
/// fallback (`sin`/`cos` of huge arguments) goes through a second `preserve_all` helper that
/// calls the library on each lane, so the registers those calls clobber are saved only on that
/// path, not in the helper's own prologue.
fn define_pair_helper(
    module: &mut JITModule,
    ctx: &mut Context,
    fctx: &mut FunctionBuilderContext,
    kind: PairKind,
    fma: bool,
) -> Result<Vec<(&'static str, FuncId)>> {
    let mut ids = Vec::with_capacity(2);
    let fallback = define_fallback_helper(module, ctx, fctx, kind, fma)?;
    ids.extend(fallback);
    let fallback = fallback.map(|(_, id)| id);
    let body = HelperBody::Pair(kind);
    let id = define_helper(module, ctx, fctx, kind.symbol(), fma, fallback, body)?;
    ids.push((kind.symbol(), id));
    Ok(ids)
}

/// Declares and defines in `module` the `preserve_all` helper ([`helper_signature`]) that calls
/// the library on each lane of its argument for `kind`'s out-of-range arguments
/// ([`PairKind::fallback_symbol`]), if the kind has one. The two-lane code calls it from its cold
/// path instead of the library itself: a call that clobbers no register costs the usual path no
/// spills (System V keeps no float register across a library call, so every value live across
/// the cold call would be spilled where it is defined, on the usual path too).
fn define_fallback_helper(
    module: &mut JITModule,
    ctx: &mut Context,
    fctx: &mut FunctionBuilderContext,
    kind: PairKind,
    fma: bool,
) -> Result<Option<(&'static str, FuncId)>> {
    match (kind.fallback(), kind.fallback_symbol()) {
        (Some(c), Some(name)) => {
            let body = HelperBody::PerLane(c);
            let id = define_helper(module, ctx, fctx, name, fma, None, body)?;
            Ok(Some((name, id)))
        }
        _ => Ok(None),
    }
}

/// The symbols and addresses of the two-lane helper of `kind` (and of its library fallback, if
/// it has one) that paired calls go to ([`CompileOptions::pair_calls`]), compiled once per process
/// on first use and never freed.
pub(crate) fn pair_helpers(kind: PairKind) -> Result<&'static [(&'static str, usize)]> {
    type Helpers = OnceLock<std::result::Result<Vec<(&'static str, usize)>, String>>;
    static HELPERS: [Helpers; PairKind::ALL.len()] = [const { OnceLock::new() }; 7];
    let k = PairKind::ALL.iter().position(|&p| p == kind).unwrap_or(0);
    HELPERS[k]
        .get_or_init(|| compile_pair_helpers(kind).map_err(|e| e.to_string()))
        .as_deref()
        .map_err(|e| JitError::Codegen(e.clone()))
}

/// Compiles `kind`'s helpers into a module of their own, which it leaks (the helpers serve every
/// kernel of the process).
fn compile_pair_helpers(kind: PairKind) -> Result<Vec<(&'static str, usize)>> {
    compile_helpers(|module, ctx, fctx, fma| define_pair_helper(module, ctx, fctx, kind, fma))
}

/// The symbol and address of the `preserve_all` helper that calls the library per lane for
/// `kind`'s out-of-range arguments (`sin`/`cos` of huge ones), if the kind has one: the cold path
/// of every two-lane `sin`/`cos`/`sincos` calls it ([`define_fallback_helper`]). Compiled once per
/// process on first use and never freed.
pub(crate) fn fallback_helper(kind: PairKind) -> Result<Option<(&'static str, usize)>> {
    type Helper = OnceLock<std::result::Result<Option<(&'static str, usize)>, String>>;
    static HELPERS: [Helper; PairKind::ALL.len()] = [const { OnceLock::new() }; 7];
    let k = PairKind::ALL.iter().position(|&p| p == kind).unwrap_or(0);
    HELPERS[k]
        .get_or_init(|| {
            compile_helpers(|module, ctx, fctx, fma| {
                Ok(define_fallback_helper(module, ctx, fctx, kind, fma)?
                    .into_iter()
                    .collect())
            })
            .map(|helpers| helpers.first().copied())
            .map_err(|e| e.to_string())
        })
        .clone()
        .map_err(JitError::Codegen)
}

/// Compiles the helpers `define` declares into a module of their own and leaks it (kernels
/// compiled later call into its code): their symbols and addresses.
fn compile_helpers(
    define: impl FnOnce(
        &mut JITModule,
        &mut Context,
        &mut FunctionBuilderContext,
        bool,
    ) -> Result<Vec<(&'static str, FuncId)>>,
) -> Result<Vec<(&'static str, usize)>> {
    let isa = isa(cfg!(debug_assertions))?;
    let fma = has_fma(&isa);
    let mut module = JITModule::new(math_builder(isa));
    let mut ctx = module.make_context();
    let mut fctx = FunctionBuilderContext::new();
    let ids = define(&mut module, &mut ctx, &mut fctx, fma)?;
    module.finalize_definitions().map_err(codegen_err)?;
    let helpers = ids
        .iter()
        .map(|&(name, id)| (name, module.get_finalized_function(id) as usize))
        .collect();
    // Never freed: kernels compiled later call into this module's code.
    std::mem::forget(module);
    Ok(helpers)
}
