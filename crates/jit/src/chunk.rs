//! Chunk planning: a large function is cut into *chunks* of consecutive instructions, each its own
//! machine function, called in order with the same arguments. Register allocation is superlinear
//! in function size, and chunks keep a 10⁵-operation kernel within the compile budget. A value
//! computed in one chunk and used in a later one goes through `scratch` (its slot, one element
//! wide); constants and loads are simply repeated in each chunk that uses them.

use std::ops::Range;

use crate::ir::{Function, Inst};
use crate::passes::use_counts;

/// How a function is cut into chunks.
pub(crate) struct Plan {
    /// Instruction ranges, in order.
    pub(crate) chunks: Vec<Range<usize>>,
    /// Scratch slot of each value used outside its chunk.
    pub(crate) slot: Vec<Option<u32>>,
    /// Number of scratch slots.
    pub(crate) scratch_len: usize,
    /// Whether results that are constants are stored (false for a kernel's main function: its
    /// evaluators write them once, see [`crate::Kernel::constant_outputs`]).
    pub(crate) store_constants: bool,
    /// How often each value is read ([`use_counts`]): a one-lane constant read more than once is
    /// loaded from the constant pool.
    pub(crate) uses: Vec<u32>,
}

/// Cuts `f` into chunks of about `chunk` instructions (never between a `sincos` and its `cos.of`).
pub(crate) fn plan(f: &Function, chunk: usize) -> Plan {
    let n = f.insts.len();
    let mut chunks = Vec::new();
    let mut start = 0;
    while start < n {
        let mut end = (start + chunk.max(1)).min(n);
        if end < n && matches!(f.insts[end], Inst::CosOf(_)) {
            end += 1;
        }
        chunks.push(start..end);
        start = end;
    }
    if chunks.is_empty() {
        chunks.push(0..0);
    }
    let mut chunk_of = vec![0u32; n];
    for (c, r) in chunks.iter().enumerate() {
        chunk_of[r.clone()].fill(c as u32);
    }
    let mut slot = vec![None; n];
    let mut scratch_len = 0u32;
    for (i, inst) in f.insts.iter().enumerate() {
        inst.for_each_arg(|a| {
            let a = a.index();
            let leaf = matches!(f.insts[a], Inst::Const(_) | Inst::Load { .. });
            // A projection's operand is its own sincos, always in the same chunk.
            if !leaf && chunk_of[a] != chunk_of[i] && slot[a].is_none() {
                slot[a] = Some(scratch_len);
                scratch_len += 1;
            }
        });
    }
    Plan {
        chunks,
        slot,
        scratch_len: scratch_len as usize,
        store_constants: true,
        uses: use_counts(f),
    }
}
