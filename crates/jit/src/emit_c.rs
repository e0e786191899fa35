//! placeholder
use crate::ir::Ir;
/// Emits C.
pub fn emit_c(ir: &Ir) -> String {
    let _ = ir;
    String::new()
}
