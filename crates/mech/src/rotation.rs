//! Direction cosine matrices: the elementary rotations, Rodrigues' formula, quaternions and the
//! products that compose them, as `sympy.physics.vector.frame` builds them.
//!
//! Convention (SymPy's): `B.dcm(A)` = ᴮCᴬ with `[b̂₁ b̂₂ b̂₃]ᵀ = ᴮCᴬ [â₁ â₂ â₃]ᵀ`, so row `i` of ᴮCᴬ holds
//! `b̂ᵢ` in A components and `v_B = ᴮCᴬ v_A`. The `orient_*` constructors below return
//! `R = A.dcm(B)` = (ᴮCᴬ)ᵀ, the matrix SymPy names `parent_orient`.

use sinew_sym::{Arena, Expr};

/// A 3×3 matrix of expressions, row-major.
pub(crate) type Mat3 = [[Expr; 3]; 3];

/// The identity.
pub(crate) fn identity(a: &Arena) -> Mat3 {
    let (z, o) = (a.int(0), a.int(1));
    [[o, z, z], [z, o, z], [z, z, o]]
}

/// `mᵀ`.
pub(crate) fn transpose(m: &Mat3) -> Mat3 {
    let mut t = *m;
    for (i, row) in m.iter().enumerate() {
        for (j, &x) in row.iter().enumerate() {
            t[j][i] = x;
        }
    }
    t
}

/// `x · y` for two 3-vectors of expressions.
pub(crate) fn dot3(a: &Arena, x: &[Expr; 3], y: &[Expr; 3]) -> Expr {
    a.sum((0..3).map(|i| a.mul(x[i], y[i])))
}

/// `x × y`.
pub(crate) fn cross3(a: &Arena, x: &[Expr; 3], y: &[Expr; 3]) -> [Expr; 3] {
    let c = |i: usize, j: usize| a.sub(a.mul(x[i], y[j]), a.mul(x[j], y[i]));
    [c(1, 2), c(2, 0), c(0, 1)]
}

/// `m · v`.
pub(crate) fn mat_vec(a: &Arena, m: &Mat3, v: &[Expr; 3]) -> [Expr; 3] {
    [dot3(a, &m[0], v), dot3(a, &m[1], v), dot3(a, &m[2], v)]
}

/// `mᵀ · v`.
pub(crate) fn mat_t_vec(a: &Arena, m: &Mat3, v: &[Expr; 3]) -> [Expr; 3] {
    mat_vec(a, &transpose(m), v)
}

/// `x · y`.
pub(crate) fn mat_mul(a: &Arena, x: &Mat3, y: &Mat3) -> Mat3 {
    let yt = transpose(y);
    let mut out = identity(a);
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = dot3(a, &x[i], &yt[j]);
        }
    }
    out
}

/// SymPy's `_rot(axis, θ)`: the elementary rotation about axis 1, 2 or 3 (as `A.dcm(B)`).
pub(crate) fn elementary(a: &Arena, axis: u8, theta: Expr) -> Mat3 {
    let (z, o) = (a.int(0), a.int(1));
    let (c, s) = (a.cos(theta), a.sin(theta));
    let ms = a.neg(s);
    match axis {
        1 => [[o, z, z], [z, c, ms], [z, s, c]],
        2 => [[c, z, s], [z, o, z], [ms, z, c]],
        _ => [[c, ms, z], [s, c, z], [z, z, o]],
    }
}

/// Rodrigues' formula `(I − k̂k̂ᵀ)cos θ + [k̂]× sin θ + k̂k̂ᵀ` for a unit axis `k` (parent components).
pub(crate) fn axis_angle(a: &Arena, k: &[Expr; 3], theta: Expr) -> Mat3 {
    let (c, s) = (a.cos(theta), a.sin(theta));
    let one_minus_c = a.sub(a.int(1), c);
    let skew = [
        [a.int(0), a.neg(k[2]), k[1]],
        [k[2], a.int(0), a.neg(k[0])],
        [a.neg(k[1]), k[0], a.int(0)],
    ];
    let mut m = identity(a);
    for i in 0..3 {
        for j in 0..3 {
            let kk = a.mul(k[i], k[j]);
            let delta = if i == j { c } else { a.int(0) };
            // δ_ij cos θ + k_i k_j (1 − cos θ) + [k]×_ij sin θ, which is the formula above.
            m[i][j] = a.sum([delta, a.mul(kk, one_minus_c), a.mul(skew[i][j], s)]);
        }
    }
    m
}

/// SymPy's quaternion DCM (`A.dcm(B)`) for `(q0, q1, q2, q3)`, `q0` the scalar part.
pub(crate) fn quaternion(a: &Arena, q: &[Expr; 4]) -> Mat3 {
    let [q0, q1, q2, q3] = *q;
    let sq = |x: Expr| a.powi(x, 2);
    // ±x² summed with the given signs.
    let squares = |s: [i64; 4]| a.sum(q.iter().zip(s).map(|(&x, k)| a.mul(a.int(k), sq(x))));
    // 2(x·y + sign·u·v).
    let pair = |x: Expr, y: Expr, sign: i64, u: Expr, v: Expr| {
        let uv = a.mul(a.int(sign), a.mul(u, v));
        a.mul(a.int(2), a.add(a.mul(x, y), uv))
    };
    [
        [
            squares([1, 1, -1, -1]),
            pair(q1, q2, -1, q0, q3),
            pair(q0, q2, 1, q1, q3),
        ],
        [
            pair(q1, q2, 1, q0, q3),
            squares([1, -1, 1, -1]),
            pair(q2, q3, -1, q0, q1),
        ],
        [
            pair(q1, q3, -1, q0, q2),
            pair(q0, q1, 1, q2, q3),
            squares([1, -1, -1, 1]),
        ],
    ]
}

/// Parses a rotation order (`"123"`, `"XYZ"`, `"zxy"`…) into axis numbers; `None` if not one of the
/// 12 valid orders.
pub(crate) fn parse_order(order: &str) -> Option<[u8; 3]> {
    const VALID: [&str; 12] = [
        "123", "231", "312", "132", "213", "321", "121", "131", "212", "232", "313", "323",
    ];
    let digits: String = order
        .chars()
        .map(|c| match c.to_ascii_uppercase() {
            'X' => '1',
            'Y' => '2',
            'Z' => '3',
            other => other,
        })
        .collect();
    if !VALID.contains(&digits.as_str()) {
        return None;
    }
    let b = digits.as_bytes();
    Some([b[0] - b'0', b[1] - b'0', b[2] - b'0'])
}

/// `Rᵀ v` where `R = _rot(axis, θ)`, without forming `R`'s transpose explicitly.
pub(crate) fn elementary_t_vec(a: &Arena, axis: u8, theta: Expr, v: &[Expr; 3]) -> [Expr; 3] {
    mat_t_vec(a, &elementary(a, axis, theta), v)
}
