//! Product factoring: common sub-products of a function's products are computed once.
//!
//! CSE shares only identical values, so `a·b·c·d` and `a·b·x·c` (binary `fmul` chains in the
//! order of the symbolic factor lists) share at most a common prefix. This pass flattens every
//! product tree into its list of factors ("leaves"), then, like SymPy's `match_common_args`,
//! greedily extracts the unordered pair of factors that occurs in the most products into a new
//! value and substitutes it, until no pair occurs twice; each remaining product is multiplied out
//! as a tree of minimal depth (the two shallowest operands first, numeric constants last so a
//! negation can still fold into them). Extraction runs twice: first over the parameter-only
//! factors of every product (which [`hoist`](crate::hoist) then moves into the prelude, so each
//! product's parameter part costs the main function one cached value), then over the varying
//! factors plus that one parameter value.
//!
//! Leaves are anything but a product: loads, constants, calls, sums, quotients, and integer
//! *powers* — a multiplication whose operands are powers of the same base (`x·x`, `x·(x·x)`, ...,
//! what [`Builder::powi`] emits) stays an opaque leaf, so powers keep `powi`'s exact chain.
//!
//! Only products are reassociated (sums never: cancellation would amplify the change). A product
//! of `k` factors is rounded `k - 1` times in any association, so its value moves by at most about
//! `2(k-1)` units of relative rounding error (see `tests/factor.rs`). If factoring would not lower
//! the function's multiplication count (those left in the main function first, then all), the
//! function is returned unchanged.
//!
//! Cost: flattening stops at [`MAX_LEAVES`] factors per product (a larger tree keeps its two
//! operands as leaves), so counting pairs is `O(Σ k²) ≤ O(MAX_LEAVES · L)` for `L` leaves in all;
//! each extraction updates only the pairs of the removed and added factors in the products holding
//! the pair (`O(k)` each), with a lazily updated max-heap of counts: near-linear in the function's
//! size overall (`O(L · MAX_LEAVES · log L)`).

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use sinew_sym::FxHashMap;

use crate::hoist::param_only;
use crate::ir::{Function, Inst, Value};
use crate::op::{BinaryOp, MathFn2, UnaryOp};
use crate::passes::dce;
use crate::rewrite::Builder;

/// The most factors a product is flattened into.
pub(crate) const MAX_LEAVES: usize = 32;

/// A value made by extraction (ids `n..` after the function's `n` values).
enum Def {
    /// The product of two ids.
    Pair(u32, u32),
    /// The product of several ids (a product's parameter-only part), multiplied by depth.
    Group(Vec<u32>),
}

/// Factors the products of `f` (see the module docs); `hoist` tells whether parameter-only values
/// will move to the prelude. Expects `f` without dead values.
pub(crate) fn factor_products(f: &Function, hoist: bool) -> Function {
    let n = f.insts.len();
    let param_only = param_only(f, hoist);
    let mul_args = |i: usize| match f.insts[i] {
        Inst::Binary(BinaryOp::Mul, a, b) => Some((a.index(), b.index())),
        _ => None,
    };
    // Powers: products of powers of one base; `base[i]` is that base (`i` itself otherwise).
    let mut base: Vec<u32> = (0..n as u32).collect();
    let mut product = vec![false; n];
    for i in 0..n {
        if let Some((a, b)) = mul_args(i) {
            if base[a] == base[b] {
                base[i] = base[a];
            } else {
                product[i] = true;
            }
        }
    }
    // Flattening, bottom-up; a tree over MAX_LEAVES keeps its operands whole ("opaque").
    let mut leaves: Vec<Vec<u32>> = vec![Vec::new(); n];
    let mut opaque = vec![false; n];
    let mut nonproduct_use = vec![false; n];
    for r in f.results.iter().flatten() {
        nonproduct_use[r.index()] = true;
    }
    for i in 0..n {
        if !product[i] {
            f.insts[i].for_each_arg(|a| nonproduct_use[a.index()] = true);
            continue;
        }
        let (a, b) = mul_args(i).expect("a product");
        let width = |x: usize| if product[x] { leaves[x].len() } else { 1 };
        let list = if width(a) + width(b) <= MAX_LEAVES {
            let mut l = Vec::with_capacity(width(a) + width(b));
            for x in [a, b] {
                if product[x] {
                    l.extend_from_slice(&leaves[x]);
                } else {
                    l.push(x as u32);
                }
            }
            l
        } else {
            opaque[a] |= product[a];
            opaque[b] |= product[b];
            vec![a as u32, b as u32]
        };
        leaves[i] = list;
    }
    let roots: Vec<usize> = (0..n)
        .filter(|&i| product[i] && (nonproduct_use[i] || opaque[i]))
        .collect();
    if roots.is_empty() {
        return f.clone();
    }

    // Phase 1: the parameter-only factors of every product.
    let n32 = n as u32;
    let mut defs: Vec<Def> = Vec::new();
    let (mut params, mut varying): (Vec<Vec<u32>>, Vec<Vec<u32>>) = roots
        .iter()
        .map(|&r| {
            leaves[r]
                .iter()
                .partition::<Vec<u32>, _>(|&&x| param_only[x as usize])
        })
        .unzip();
    extract(&mut params, &mut defs, n32);
    // Phase 2: the varying factors and the product's one parameter value.
    let mut groups: FxHashMap<Vec<u32>, u32> = FxHashMap::default();
    for (p, v) in params.iter_mut().zip(&mut varying) {
        match p.len() {
            0 => {}
            1 => v.push(p[0]),
            _ => {
                p.sort_unstable();
                let id = *groups.entry(std::mem::take(p)).or_insert_with_key(|k| {
                    defs.push(Def::Group(k.clone()));
                    n32 + defs.len() as u32 - 1
                });
                v.push(id);
            }
        }
    }
    extract(&mut varying, &mut defs, n32);

    // Emission in the original order; extracted values on first use.
    let mut e = Emitter {
        b: Builder::with_capacity(n),
        map: vec![None; n],
        virt: vec![None; defs.len()],
        depth: Vec::new(),
        defs: &defs,
        n: n32,
    };
    let mut root_list: Vec<Option<Vec<u32>>> = vec![None; n];
    for (&r, l) in roots.iter().zip(varying) {
        root_list[r] = Some(l);
    }
    for (i, inst) in f.insts.iter().enumerate() {
        if let Some(l) = root_list[i].take() {
            e.map[i] = Some(e.combine(&l));
        } else if !product[i] {
            let new = inst.map_args(|a| e.map[a.index()].expect("operand emitted"));
            e.map[i] = Some(if matches!(inst, Inst::CosOf(_)) {
                e.b.push_unique(new)
            } else {
                e.b.push(new)
            });
        }
    }
    let map = e.map;
    let factored = dce(&Function {
        name: f.name.clone(),
        inputs: f.inputs.clone(),
        outputs: f.outputs.clone(),
        insts: e.b.finish(),
        results: f
            .results
            .iter()
            .map(|r| r.iter().map(|v| map[v.index()].expect("output")).collect())
            .collect(),
    });
    // (multiplications left in the main function, all multiplications)
    let muls = |g: &Function| {
        let param_only = crate::hoist::param_only(g, hoist);
        let mut main = 0;
        let mut all = 0;
        for (i, inst) in g.insts.iter().enumerate() {
            if matches!(inst, Inst::Binary(BinaryOp::Mul, ..)) {
                all += 1;
                main += usize::from(!param_only[i]);
            }
        }
        (main, all)
    };
    if muls(&factored) < muls(f) {
        factored
    } else {
        f.clone()
    }
}

/// The distinct unordered pairs of `l` that contain `z` (`{z, z}` if `z` occurs twice), appended to
/// `out`.
fn pairs_with(l: &[u32], z: u32, out: &mut Vec<(u32, u32)>) {
    let mut seen_z = false;
    for &x in l {
        if x == z {
            if seen_z {
                out.push((z, z));
            }
            seen_z = true;
        } else {
            out.push((x.min(z), x.max(z)));
        }
    }
}

/// Greedy pair extraction over the factor lists `lists` (multisets of ids): while some unordered
/// pair occurs in two lists or more, the most frequent (ties: smallest ids) becomes a new [`Def::Pair`]
/// that replaces it in every list holding it.
fn extract(lists: &mut [Vec<u32>], defs: &mut Vec<Def>, n: u32) {
    // Per pair: the number of lists holding it, and its holders as a linked list in `links`
    // (`(list, next)`, newest first; a holder can be stale, so each is re-checked on use). One
    // table and one flat arena instead of a `Vec` per pair: the pairs number in the thousands.
    let mut pairs: FxHashMap<(u32, u32), PairInfo> = FxHashMap::default();
    let mut links: Vec<(u32, u32)> = Vec::new();
    let mut scratch: Vec<(u32, u32)> = Vec::new();
    for (p, l) in lists.iter().enumerate() {
        if l.len() < 2 {
            continue;
        }
        scratch.clear();
        for (i, &x) in l.iter().enumerate() {
            for &y in &l[i + 1..] {
                scratch.push((x.min(y), x.max(y)));
            }
        }
        scratch.sort_unstable();
        scratch.dedup();
        for &pair in &scratch {
            add_holder(&mut pairs, &mut links, pair, p as u32);
        }
    }
    let mut heap: BinaryHeap<(u32, Reverse<(u32, u32)>)> = pairs
        .iter()
        .filter(|&(_, info)| info.count >= 2)
        .map(|(&pair, info)| (info.count, Reverse(pair)))
        .collect();
    let mut before: Vec<(u32, u32)> = Vec::new();
    let mut holders: Vec<u32> = Vec::new();
    while let Some((c, Reverse(pair))) = heap.pop() {
        let Some(info) = pairs.get_mut(&pair) else {
            continue;
        };
        let cur = info.count;
        if cur != c {
            if (2..c).contains(&cur) {
                heap.push((cur, Reverse(pair)));
            }
            continue;
        }
        let (a, b) = pair;
        let t = n + defs.len() as u32;
        defs.push(Def::Pair(a, b));
        // The holders, oldest first; the pair's holder list is emptied (it is extracted).
        holders.clear();
        let mut k = std::mem::replace(&mut info.head, NONE);
        while k != NONE {
            let (p, next) = links[k as usize];
            holders.push(p);
            k = next;
        }
        holders.reverse();
        for &p in &holders {
            let l = &mut lists[p as usize];
            let Some(ia) = l.iter().position(|&x| x == a) else {
                continue;
            };
            let ib = l.iter().enumerate().position(|(i, &x)| x == b && i != ia);
            let Some(ib) = ib else { continue };
            before.clear();
            pairs_with(l, a, &mut before);
            pairs_with(l, b, &mut before);
            before.sort_unstable();
            before.dedup();
            l.swap_remove(ia.max(ib));
            l.swap_remove(ia.min(ib));
            l.push(t);
            scratch.clear();
            pairs_with(l, a, &mut scratch);
            pairs_with(l, b, &mut scratch);
            pairs_with(l, t, &mut scratch);
            scratch.sort_unstable();
            scratch.dedup();
            for q in &before {
                if scratch.binary_search(q).is_err() {
                    pairs.get_mut(q).expect("counted").count -= 1;
                }
            }
            for &q in &scratch {
                if before.binary_search(&q).is_err() {
                    let c = add_holder(&mut pairs, &mut links, q, p);
                    if c >= 2 {
                        heap.push((c, Reverse(q)));
                    }
                }
            }
        }
    }
}

/// Counts list `p` as a holder of `pair`; returns the new count.
fn add_holder(
    pairs: &mut FxHashMap<(u32, u32), PairInfo>,
    links: &mut Vec<(u32, u32)>,
    pair: (u32, u32),
    p: u32,
) -> u32 {
    let info = pairs.entry(pair).or_insert(PairInfo {
        count: 0,
        head: NONE,
    });
    info.count += 1;
    links.push((p, info.head));
    info.head = links.len() as u32 - 1;
    info.count
}

/// No link (the end of a holder list).
const NONE: u32 = u32::MAX;

/// A pair's entry in [`extract`]: how many lists hold it and the newest link of its holders.
struct PairInfo {
    count: u32,
    head: u32,
}

/// Emits extracted values and products into a builder.
struct Emitter<'a> {
    b: Builder,
    /// Old value → new value (products that are not roots stay `None`).
    map: Vec<Option<Value>>,
    /// Extracted id `n + k` → new value, once emitted.
    virt: Vec<Option<Value>>,
    /// Latency estimate of every new value, extended on demand.
    depth: Vec<u32>,
    defs: &'a [Def],
    n: u32,
}

impl Emitter<'_> {
    fn id(&mut self, id: u32) -> Value {
        if id < self.n {
            return self.map[id as usize].expect("factor emitted before its product");
        }
        let k = (id - self.n) as usize;
        if let Some(v) = self.virt[k] {
            return v;
        }
        let defs = self.defs;
        let v = match &defs[k] {
            &Def::Pair(x, y) => {
                let (x, y) = (self.id(x), self.id(y));
                self.b.mul(x, y)
            }
            Def::Group(l) => self.combine(l),
        };
        self.virt[k] = Some(v);
        v
    }

    fn depth_of(&mut self, v: Value) -> u32 {
        let insts = self.b.insts();
        for inst in &insts[self.depth.len()..] {
            let mut d = 0;
            inst.for_each_arg(|a| d = d.max(self.depth[a.index()]));
            d += match *inst {
                Inst::Const(_) | Inst::Load { .. } | Inst::CosOf(_) => 0,
                Inst::Call(..)
                | Inst::SinCos(_)
                | Inst::Call2(MathFn2::Pow | MathFn2::Atan2, ..) => 20,
                Inst::Binary(BinaryOp::Div, ..) | Inst::Unary(UnaryOp::Sqrt, _) => 8,
                _ => 1,
            };
            self.depth.push(d);
        }
        self.depth[v.index()]
    }

    /// The product of `ids`: the two shallowest operands first, constants last.
    fn combine(&mut self, ids: &[u32]) -> Value {
        let vals: Vec<Value> = ids.iter().map(|&x| self.id(x)).collect();
        let is_const = |b: &Builder, v: Value| matches!(b.insts()[v.index()], Inst::Const(_));
        let mut heap: BinaryHeap<Reverse<(u32, Value)>> = BinaryHeap::new();
        let mut consts: Vec<Value> = Vec::new();
        for v in vals {
            if is_const(&self.b, v) {
                consts.push(v);
            } else {
                let d = self.depth_of(v);
                heap.push(Reverse((d, v)));
            }
        }
        while heap.len() >= 2 {
            let Reverse((_, x)) = heap.pop().expect("two");
            let Reverse((_, y)) = heap.pop().expect("two");
            let m = self.b.mul(x, y);
            let d = self.depth_of(m);
            heap.push(Reverse((d, m)));
        }
        let mut acc = heap.pop().map(|Reverse((_, v))| v);
        for c in consts {
            acc = Some(match acc {
                None => c,
                Some(a) => self.b.mul(a, c),
            });
        }
        acc.expect("a product has factors")
    }
}
