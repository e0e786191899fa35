//! Whole-function passes: dead-value removal, folding of leftover negations, `sin`/`cos` pairing.

use sinew_sym::FxHashMap;

use crate::ir::{F64, Function, Inst, Value};
use crate::op::{BinaryOp, MathFn, UnaryOp};
use crate::rewrite::Builder;

/// Removes instructions no output depends on and renumbers densely (order preserved).
///
/// A `sincos` whose cosine is dead becomes a `sin` call, one whose sine is dead a `cos` call.
pub(crate) fn dce(f: &Function) -> Function {
    let n = f.insts.len();
    let mut live = vec![false; n];
    for r in f.results.iter().flatten() {
        live[r.index()] = true;
    }
    for i in (0..n).rev() {
        if !live[i] {
            continue;
        }
        match f.insts[i] {
            // The projection needs the sincos' argument, not the sine itself.
            Inst::CosOf(s) => match f.insts[s.index()] {
                Inst::SinCos(x) => live[x.index()] = true,
                _ => unreachable!("cos.of must follow a sincos"),
            },
            inst => inst.for_each_arg(|a| live[a.index()] = true),
        }
    }
    let mut b = Builder::with_capacity(f.insts.len());
    let mut map: Vec<Option<Value>> = vec![None; n];
    let m = |map: &[Option<Value>], v: Value| map[v.index()].expect("argument is live");
    let mut i = 0;
    while i < n {
        match f.insts[i] {
            Inst::SinCos(x) => {
                let (sin_live, cos_live) = (live[i], live[i + 1]);
                let x = if sin_live || cos_live { m(&map, x) } else { x };
                match (sin_live, cos_live) {
                    (true, true) => {
                        let s = b.push_unique(Inst::SinCos(x));
                        map[i] = Some(s);
                        map[i + 1] = Some(b.push_unique(Inst::CosOf(s)));
                    }
                    (true, false) => map[i] = Some(b.push(Inst::Call(MathFn::Sin, x))),
                    (false, true) => map[i + 1] = Some(b.push(Inst::Call(MathFn::Cos, x))),
                    (false, false) => {}
                }
                i += 2;
                continue;
            }
            // Renumbering is injective on live values, so distinct instructions stay distinct:
            // no value numbering needed.
            inst if live[i] => {
                let inst = inst.map_args(|a| m(&map, a));
                map[i] = Some(b.push_unique(inst));
            }
            _ => {}
        }
        i += 1;
    }
    finish(f, b, |v| m(&map, v))
}

fn finish(f: &Function, b: Builder, remap: impl Fn(Value) -> Value) -> Function {
    Function {
        name: f.name.clone(),
        inputs: f.inputs.clone(),
        outputs: f.outputs.clone(),
        results: f
            .results
            .iter()
            .map(|r| r.iter().map(|&v| remap(v)).collect())
            .collect(),
        insts: b.finish(),
    }
}

/// How often each value of `f` is read: by instructions, and once per appearance among the results.
pub(crate) fn use_counts(f: &Function) -> Vec<u32> {
    let mut uses = vec![0u32; f.insts.len()];
    for inst in &f.insts {
        inst.for_each_arg(|a| uses[a.index()] += 1);
    }
    for r in f.results.iter().flatten() {
        uses[r.index()] += 1;
    }
    uses
}

/// `-(c·y) → (-c)·y`, `-(c/y) → (-c)/y` and `-(y/c) → y/(-c)` for a constant `c` when the product
/// or quotient has no other use: a negation no sum absorbed costs nothing then. Exact.
/// Leaves the replaced product dead (run [`dce`] after).
pub(crate) fn fold_negations(f: &Function) -> Function {
    let uses = use_counts(f);
    let mut b = Builder::with_capacity(f.insts.len());
    let mut map: Vec<Value> = Vec::with_capacity(f.insts.len());
    let konst = |v: Value| match f.insts[v.index()] {
        Inst::Const(F64(c)) => Some(c),
        _ => None,
    };
    for inst in &f.insts {
        let mut new = inst.map_args(|a| map[a.index()]);
        if let Inst::Unary(UnaryOp::Neg, m) = *inst
            && uses[m.index()] == 1
            && let Inst::Binary(op @ (BinaryOp::Mul | BinaryOp::Div), x, y) = f.insts[m.index()]
        {
            let folded = match (konst(x), konst(y)) {
                (Some(c), _) => Some((b.constant(-c), map[y.index()], true)),
                (None, Some(c)) => Some((b.constant(-c), map[x.index()], false)),
                _ => None,
            };
            if let Some((c, other, const_first)) = folded {
                new = match (op, const_first) {
                    (BinaryOp::Div, false) => Inst::Binary(op, other, c),
                    (BinaryOp::Div, true) => Inst::Binary(op, c, other),
                    _ if other < c => Inst::Binary(op, other, c),
                    _ => Inst::Binary(op, c, other),
                };
            }
        }
        map.push(b.push(new));
    }
    finish(f, b, |v| map[v.index()])
}

/// `a·(1/x) → a/x` when the reciprocal has no other use: one division instead of a division and a
/// product, no `1.0` to materialize for it, and one rounding instead of two (so the quotient is
/// the correctly rounded `a/x`, as C code written `a/x` computes). Runs after hoisting, so a
/// reciprocal of parameters stays a cached value times `a`. Leaves the reciprocal dead (run
/// [`dce`] after).
pub(crate) fn fold_reciprocals(f: &Function) -> Function {
    let uses = use_counts(f);
    let mut b = Builder::with_capacity(f.insts.len());
    let mut map: Vec<Value> = Vec::with_capacity(f.insts.len());
    // `Some(x)` when value `v` is `1/x` used once.
    let reciprocal = |v: Value| match f.insts[v.index()] {
        Inst::Binary(BinaryOp::Div, one, x)
            if uses[v.index()] == 1
                && matches!(f.insts[one.index()], Inst::Const(F64(c)) if c == 1.0) =>
        {
            Some(x)
        }
        _ => None,
    };
    for inst in &f.insts {
        let mut new = inst.map_args(|a| map[a.index()]);
        if let Inst::Binary(BinaryOp::Mul, p, q) = *inst {
            let folded = match (reciprocal(q), reciprocal(p)) {
                (Some(x), _) => Some((p, x)),
                (None, Some(x)) => Some((q, x)),
                _ => None,
            };
            if let Some((a, x)) = folded {
                new = Inst::Binary(BinaryOp::Div, map[a.index()], map[x.index()]);
            }
        }
        map.push(b.push(new));
    }
    finish(f, b, |v| map[v.index()])
}

/// Merges `sin x` and `cos x` of the same `x` into one `sincos x`, placed where the first of the two
/// was. Run after [`dce`] (both calls must be live).
pub(crate) fn merge_sincos(f: &Function) -> Function {
    let mut sin_of: FxHashMap<Value, usize> = FxHashMap::default();
    let mut cos_of: FxHashMap<Value, usize> = FxHashMap::default();
    for (i, inst) in f.insts.iter().enumerate() {
        match *inst {
            Inst::Call(MathFn::Sin, x) => {
                sin_of.insert(x, i);
            }
            Inst::Call(MathFn::Cos, x) => {
                cos_of.insert(x, i);
            }
            _ => {}
        }
    }
    if !sin_of.keys().any(|x| cos_of.contains_key(x)) {
        return f.clone();
    }
    let mut b = Builder::with_capacity(f.insts.len());
    let mut map: Vec<Option<Value>> = vec![None; f.insts.len()];
    for (i, inst) in f.insts.iter().enumerate() {
        if map[i].is_some() {
            continue; // the second half of a pair, already defined
        }
        let pair = match *inst {
            Inst::Call(MathFn::Sin, x) => cos_of.get(&x).map(|&c| (x, i, c)),
            Inst::Call(MathFn::Cos, x) => sin_of.get(&x).map(|&s| (x, s, i)),
            _ => None,
        };
        match pair {
            Some((x, si, ci)) => {
                let x = map[x.index()].expect("defined earlier");
                let s = b.push_unique(Inst::SinCos(x));
                map[si] = Some(s);
                map[ci] = Some(b.push_unique(Inst::CosOf(s)));
            }
            None => {
                let new = inst.map_args(|a| map[a.index()].expect("defined earlier"));
                map[i] = Some(b.push(new));
            }
        }
    }
    finish(f, b, |v| map[v.index()].expect("defined"))
}

/// Reorders instructions into a demand-driven schedule: outputs in order, each computed by a
/// depth-first post-order walk of its operands, so values are defined right before their first
/// use and loads sit next to their consumers; `cos.of` stays right after its `sincos`. The
/// arena's id order (atoms first, then every call on them) would otherwise keep inputs and early
/// call results live across the whole function and spill them around every call (measured: a
/// 1.5k-operation model runs 2.6x faster with this schedule). Operands containing a call are
/// visited first and loads and constants last, so fewer values are live across each call. Then
/// every call and the values its argument needs move, in that order, ahead of the call-free rest
/// (System V keeps no float register across a call): on the tutorial's rhs kernel the spill
/// traffic around its 16 calls fell from 582 to 567 moves, the in-kernel solve's hundreds of
/// products no longer wait in stack slots across the muscle model's `exp` calls.
pub(crate) fn schedule(f: &Function) -> Function {
    let n = f.insts.len();
    // Operand visiting order: subtrees containing a call first (so fewer values are live across
    // the call), then other computed values, then loads and constants (cheap, needed last).
    let mut rank = vec![1u8; n];
    for (i, inst) in f.insts.iter().enumerate() {
        rank[i] = match inst {
            Inst::Const(_) | Inst::Load { .. } => 2,
            Inst::Call(..) | Inst::Call2(..) | Inst::SinCos(_) | Inst::CosOf(_) => 0,
            _ => {
                let mut r = 1;
                inst.for_each_arg(|a| r = r.min(rank[a.index()]));
                r
            }
        };
    }
    let mut order: Vec<usize> = Vec::with_capacity(n);
    let mut done = vec![false; n];
    let mut stack: Vec<(usize, usize)> = Vec::new();
    for &root in f.results.iter().flatten() {
        if done[root.index()] {
            continue;
        }
        stack.push((root.index(), 0));
        while let Some(&mut (i, ref mut next)) = stack.last_mut() {
            if done[i] {
                stack.pop();
                continue;
            }
            let mut a = [Value(0); 4];
            let mut k = 0;
            f.insts[i].for_each_arg(|v| {
                a[k] = v;
                k += 1;
            });
            a[..k].sort_by_key(|v| rank[v.index()]);
            if *next < k {
                let c = a[*next].index();
                *next += 1;
                if !done[c] {
                    stack.push((c, 0));
                }
                continue;
            }
            stack.pop();
            if let Inst::SinCos(_) = f.insts[i] {
                order.extend([i, i + 1]);
                done[i + 1] = true;
            } else {
                order.push(i);
            }
            done[i] = true;
        }
    }
    // Calls first: every call and the values its argument needs move, in demand order, ahead of
    // the call-free rest. System V saves no float register across a call, so every value live
    // across one is spilled and reloaded; with the calls up front only call results and the
    // arguments of later calls are (the mechanics' hundreds of products no longer are).
    let mut in_cone = vec![false; n];
    for i in (0..n).rev() {
        if rank[i] == 0
            && matches!(
                f.insts[i],
                Inst::Call(..) | Inst::Call2(..) | Inst::SinCos(_)
            )
        {
            in_cone[i] = true;
        }
        if in_cone[i] {
            f.insts[i].for_each_arg(|a| in_cone[a.index()] = true);
        }
    }
    // `cos.of` follows its sincos wherever that goes.
    for i in 0..n {
        if let Inst::CosOf(s) = f.insts[i] {
            in_cone[i] = in_cone[s.index()];
        }
    }
    let order: Vec<usize> = order
        .iter()
        .copied()
        .filter(|&i| in_cone[i])
        .chain(order.iter().copied().filter(|&i| !in_cone[i]))
        .collect();
    reordered(f, &order)
}

/// `f` with its instructions in `order` (a topological permutation of all of them; `cos.of` right
/// after its `sincos`), renumbered.
fn reordered(f: &Function, order: &[usize]) -> Function {
    let mut b = Builder::with_capacity(f.insts.len());
    let mut map: Vec<Option<Value>> = vec![None; f.insts.len()];
    for &i in order {
        let new = f.insts[i].map_args(|a| map[a.index()].expect("scheduled before use"));
        map[i] = Some(b.push_unique(new));
    }
    finish(f, b, |v| map[v.index()].expect("scheduled"))
}

/// The kind of a call the scalar code generator evaluates two at a time (one `f64x2` inline
/// evaluation, [`crate::vmath`]), or `None`. Kinds: `exp`, `log`, `tanh`, `sin`, `cos`, `sincos`,
/// `asinh`.
pub(crate) fn pair_key(inst: &Inst) -> Option<u8> {
    match *inst {
        Inst::Call(MathFn::Exp, _) => Some(0),
        Inst::Call(MathFn::Log, _) => Some(1),
        Inst::Call(MathFn::Tanh, _) => Some(2),
        Inst::Call(MathFn::Sin, _) => Some(3),
        Inst::Call(MathFn::Cos, _) => Some(4),
        Inst::SinCos(_) => Some(5),
        Inst::Call(MathFn::Asinh, _) => Some(6),
        _ => None,
    }
}

/// The partner of the call at `i` when the scalar code generator evaluates the two together: the
/// call of the same kind ([`pair_key`]) right after it (after its `cos.of` for a `sincos`), before
/// `end`, whose argument is not `i`'s result.
pub(crate) fn partner(f: &Function, i: usize, end: usize) -> Option<usize> {
    let key = pair_key(&f.insts[i])?;
    let g = i + group_len(&f.insts[i]);
    let second = f.insts.get(g).filter(|_| g < end)?;
    let mut arg = None;
    second.for_each_arg(|a| arg = Some(a));
    (pair_key(second) == Some(key) && arg?.index() < i).then_some(g)
}

/// Instructions a call occupies: two for a `sincos` (its `cos.of` follows), else one.
fn group_len(inst: &Inst) -> usize {
    if matches!(inst, Inst::SinCos(_)) {
        2
    } else {
        1
    }
}

/// How far ahead (in instructions) [`pair_calls`] looks for a partner.
const PAIR_WINDOW: usize = 4096;

/// Makes calls of the same kind ([`pair_key`]) adjacent in pairs, so that the scalar code
/// generator can evaluate both in one two-lane evaluation instead of two library calls.
/// Each unpaired call `c` takes as partner the next call of its kind (within [`PAIR_WINDOW`]) that
/// does not depend on it; `c` moves down next to its partner, together with the values between
/// them that depend on `c` (which move right after the pair), so the order stays topological.
/// The tutorial's `(M, F)` kernel has 4 `sincos`, 8 `exp`, 2 `log` and 2 `tanh`: 8 pairs.
pub(crate) fn pair_calls(f: &Function) -> Function {
    let n = f.insts.len();
    let mut order: Vec<usize> = (0..n).collect();
    let mut paired = vec![false; n];
    // `mark[v] == s` when `v` depends on the call tried with stamp `s` (every call is tried as the
    // first of a pair at most once, so stamps are unique).
    let mut mark = vec![0usize; n];
    let len = |i: usize| group_len(&f.insts[i]);
    let mut p = 0;
    while p < n {
        let i = order[p];
        let key = pair_key(&f.insts[i]);
        let (Some(k), false) = (key, paired[i]) else {
            p += 1;
            continue;
        };
        let l1 = len(i);
        let stamp = i + 1;
        for s in &order[p..p + l1] {
            mark[*s] = stamp;
        }
        let mut found = None;
        let end = n.min(p + PAIR_WINDOW);
        let mut q = p + l1;
        while q < end {
            let c = order[q];
            let mut dep = false;
            f.insts[c].for_each_arg(|a| dep |= mark[a.index()] == stamp);
            if dep {
                mark[c] = stamp;
            } else if pair_key(&f.insts[c]) == Some(k) && !paired[c] {
                found = Some(q);
                break;
            }
            q += 1;
        }
        let Some(q) = found else {
            p += l1;
            continue;
        };
        let c = order[q];
        let l2 = len(c);
        let between = &order[p + l1..q];
        let mut seg: Vec<usize> = between
            .iter()
            .copied()
            .filter(|&v| mark[v] != stamp)
            .collect();
        seg.extend_from_slice(&order[p..p + l1]);
        seg.extend_from_slice(&order[q..q + l2]);
        seg.extend(between.iter().copied().filter(|&v| mark[v] == stamp));
        order[p..q + l2].copy_from_slice(&seg);
        paired[i] = true;
        paired[c] = true;
    }
    reordered(f, &order)
}

/// Fuses every product used only by one sum or difference into it, as one fused multiply-add
/// ([`Inst::MulAdd`], one rounding instead of two): `x + a·b` and `a·b + x` → `fma(a, b, x)`,
/// `x − a·b` → `fma(−a, b, x)`, `a·b − y` → `fma(a, b, −y)` (code generators fold the negations
/// into `vfnmadd`/`vfmsub`). A product with another use stays a product. Leaves the fused
/// products dead (run [`dce`] after).
pub(crate) fn contract(f: &Function) -> Function {
    let uses = use_counts(f);
    let mut b = Builder::with_capacity(f.insts.len());
    let mut map: Vec<Value> = Vec::with_capacity(f.insts.len());
    let product = |v: Value| match f.insts[v.index()] {
        Inst::Binary(BinaryOp::Mul, a, c) if uses[v.index()] == 1 => Some((a, c)),
        _ => None,
    };
    for inst in &f.insts {
        let fused = match *inst {
            Inst::Binary(op @ (BinaryOp::Add | BinaryOp::Sub), x, y) => {
                match (product(x), product(y), op) {
                    (Some((p, q)), _, BinaryOp::Add) => Some((p, q, y, false, false)),
                    (_, Some((p, q)), BinaryOp::Add) => Some((p, q, x, false, false)),
                    (_, Some((p, q)), _) => Some((p, q, x, true, false)),
                    (Some((p, q)), None, _) => Some((p, q, y, false, true)),
                    _ => None,
                }
            }
            _ => None,
        };
        let new = match fused {
            Some((p, q, other, neg_product, neg_other)) => {
                let (mut p, mut q, other) = (map[p.index()], map[q.index()], map[other.index()]);
                // Negate a constant factor (folded) or a negation (cancelled) when there is one,
                // so that no `fneg` is left to compute.
                let cheap = |b: &Builder, v: Value| {
                    matches!(
                        b.insts()[v.index()],
                        Inst::Const(_) | Inst::Unary(UnaryOp::Neg, _)
                    )
                };
                if neg_product && !cheap(&b, p) && cheap(&b, q) {
                    std::mem::swap(&mut p, &mut q);
                }
                let p = if neg_product { b.neg(p) } else { p };
                let other = if neg_other { b.neg(other) } else { other };
                b.push(Inst::MulAdd(p, q, other))
            }
            None => b.push(inst.map_args(|a| map[a.index()])),
        };
        map.push(new);
    }
    finish(f, b, |v| map[v.index()])
}
