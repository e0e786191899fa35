//! Parameter hoisting: values that depend only on constant arrays move into a prelude that fills a
//! cache; the main function reads the cache instead of recomputing them.

use crate::ir::{ArrayDecl, Function, Inst, Ir, Value};
use crate::passes::dce;
use crate::rewrite::Builder;
use crate::spec::CACHE_NAME;

/// Which values of `f` are *parameter-only* (see [`hoist`]); all false when hoisting is disabled.
pub(crate) fn param_only(f: &Function, enabled: bool) -> Vec<bool> {
    let mut param_only = vec![false; f.insts.len()];
    if enabled {
        for (i, inst) in f.insts.iter().enumerate() {
            param_only[i] = match *inst {
                Inst::Const(_) => true,
                Inst::Load { array, .. } => f.inputs[array as usize].constant,
                _ => {
                    let mut all = true;
                    inst.for_each_arg(|a| all &= param_only[a.index()]);
                    all
                }
            };
        }
    }
    param_only
}

/// Splits `f` into prelude and main. With `enabled == false` the prelude is empty and the cache has
/// length 0.
///
/// A value is *parameter-only* if it is a constant, a load from a constant array, or computed from
/// parameter-only values. Parameter-only values other than constants and loads that the main
/// function needs (an operand of a varying value, or an output) get a cache slot, in value order.
pub(crate) fn hoist(f: &Function, enabled: bool) -> Ir {
    let n = f.insts.len();
    let param_only = param_only(f, enabled);
    let cacheable =
        |i: usize| param_only[i] && !matches!(f.insts[i], Inst::Const(_) | Inst::Load { .. });
    let mut needed = vec![false; n];
    for (i, inst) in f.insts.iter().enumerate() {
        if !param_only[i] {
            inst.for_each_arg(|a| needed[a.index()] |= cacheable(a.index()));
        }
    }
    for r in f.results.iter().flatten() {
        needed[r.index()] |= cacheable(r.index());
    }
    let slots: Vec<Value> = (0..n)
        .filter(|&i| needed[i])
        .map(Value::from_index)
        .collect();

    // The prelude: the parameter-only instructions, storing the needed ones into the cache.
    let cache_decl = ArrayDecl {
        name: CACHE_NAME.to_owned(),
        len: slots.len(),
        constant: false,
    };
    let prelude = dce(&Function {
        name: format!("{}_prelude", f.name),
        inputs: f.inputs.clone(),
        outputs: vec![cache_decl.clone()],
        insts: f.insts.clone(),
        results: vec![slots.clone()],
    });

    // The main function: cached values become loads from the cache array.
    let cache_array = u32::try_from(f.inputs.len()).expect("too many arrays");
    let mut slot_of: Vec<Option<u32>> = vec![None; n];
    for (k, v) in slots.iter().enumerate() {
        slot_of[v.index()] = Some(k as u32);
    }
    let mut b = Builder::with_capacity(n);
    let mut map: Vec<Option<Value>> = vec![None; n];
    for (i, inst) in f.insts.iter().enumerate() {
        map[i] = if let Some(k) = slot_of[i] {
            Some(b.load(cache_array, k))
        } else if cacheable(i) {
            None // only feeds other hoisted values
        } else {
            let new = inst.map_args(|a| map[a.index()].expect("operand available in main"));
            Some(if matches!(inst, Inst::CosOf(_)) {
                b.push_unique(new)
            } else {
                b.push(new)
            })
        };
    }
    let mut inputs = f.inputs.clone();
    inputs.push(cache_decl);
    let main = dce(&Function {
        name: f.name.clone(),
        inputs,
        outputs: f.outputs.clone(),
        insts: b.finish(),
        results: f
            .results
            .iter()
            .map(|r| r.iter().map(|v| map[v.index()].expect("output")).collect())
            .collect(),
    });
    Ir {
        name: f.name.clone(),
        prelude,
        main,
    }
}
