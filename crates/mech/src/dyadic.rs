//! Dyadics (second-order tensors) and the inertia constructors (SymPy's `Dyadic`, `inertia`,
//! `inertia_of_point_mass`).

use std::fmt;
use std::ops;

use sinew_sym::Expr;

use crate::error::Result;
use crate::frame::Frame;
use crate::matrix::Matrix;
use crate::rotation::{Mat3, mat_mul, mat_vec, transpose};
use crate::vector::{Scalar, Vector};
use crate::world::{FrameId, World};

/// A dyadic `Σ Mᵢⱼ âᵢ ⊗ b̂ⱼ`, stored as parts `(A, B, M)` with the left unit vectors in frame `A` and
/// the right ones in frame `B`.
#[derive(Clone)]
pub struct Dyadic<'w> {
    w: &'w World,
    parts: Vec<(FrameId, FrameId, Mat3)>,
}

impl<'w> Dyadic<'w> {
    /// The zero dyadic.
    pub fn zero(w: &'w World) -> Dyadic<'w> {
        Dyadic {
            w,
            parts: Vec::new(),
        }
    }

    /// `Σ m[i][j] âᵢ ⊗ b̂ⱼ` with `âᵢ` the unit vectors of `left` and `b̂ⱼ` those of `right`.
    pub fn from_matrix(left: Frame<'w>, right: Frame<'w>, m: Mat3) -> Dyadic<'w> {
        Dyadic::from_parts(left.w, vec![(left.id, right.id, m)])
    }

    pub(crate) fn from_parts(w: &'w World, parts: Vec<(FrameId, FrameId, Mat3)>) -> Dyadic<'w> {
        let a = w.arena();
        let mut out: Vec<(FrameId, FrameId, Mat3)> = Vec::with_capacity(parts.len());
        for (f, g, m) in parts {
            if let Some((_, _, acc)) = out.iter_mut().find(|(f2, g2, _)| *f2 == f && *g2 == g) {
                for i in 0..3 {
                    for j in 0..3 {
                        acc[i][j] = a.add(acc[i][j], m[i][j]);
                    }
                }
            } else {
                out.push((f, g, m));
            }
        }
        out.retain(|(_, _, m)| {
            !m.iter()
                .flatten()
                .all(|&e| a.as_number(e).is_some_and(|n| n.is_zero()))
        });
        Dyadic { w, parts: out }
    }

    /// True if every stored component is the number 0.
    pub fn is_zero(&self) -> bool {
        self.parts.is_empty()
    }

    /// `D · v`, a vector in the frames of the left unit vectors.
    pub fn dot(&self, v: &Vector<'w>) -> Result<Vector<'w>> {
        let a = self.w.arena();
        let mut parts = Vec::with_capacity(self.parts.len());
        for &(f, g, m) in &self.parts {
            let vg = v.components_in(Frame::from_id(self.w, g))?;
            parts.push((f, mat_vec(a, &m, &vg)));
        }
        Ok(Vector::from_parts(self.w, parts))
    }

    /// `v · D`, a vector in the frames of the right unit vectors.
    pub fn rdot(&self, v: &Vector<'w>) -> Result<Vector<'w>> {
        let a = self.w.arena();
        let mut parts = Vec::with_capacity(self.parts.len());
        for &(f, g, m) in &self.parts {
            let vf = v.components_in(Frame::from_id(self.w, f))?;
            parts.push((g, mat_vec(a, &transpose(&m), &vf)));
        }
        Ok(Vector::from_parts(self.w, parts))
    }

    /// The matrix of components `[âᵢ · D · b̂ⱼ]` with `â` from `left` and `b̂` from `right`.
    pub fn components_in(&self, left: Frame<'w>, right: Frame<'w>) -> Result<Mat3> {
        let a = self.w.arena();
        let mut acc: Option<Mat3> = None;
        for &(f, g, m) in &self.parts {
            let cl = left.dcm_raw(f)?;
            let cr = Frame::from_id(self.w, g).dcm_raw(right.id)?;
            let part = mat_mul(a, &mat_mul(a, &cl, &m), &cr);
            acc = Some(match acc {
                None => part,
                Some(s) => [0, 1, 2].map(|i| [0, 1, 2].map(|j| a.add(s[i][j], part[i][j]))),
            });
        }
        Ok(acc.unwrap_or([[a.int(0); 3]; 3]))
    }

    /// The dyadic re-expressed with left unit vectors of `left` and right ones of `right`.
    pub fn express(&self, left: Frame<'w>, right: Frame<'w>) -> Result<Dyadic<'w>> {
        Ok(Dyadic::from_matrix(
            left,
            right,
            self.components_in(left, right)?,
        ))
    }

    /// The components as a 3×3 [`Matrix`] (SymPy's `to_matrix(frame, second_frame)`).
    pub fn to_matrix(&self, left: Frame<'w>, right: Frame<'w>) -> Result<Matrix<'w>> {
        let m = self.components_in(left, right)?;
        Ok(Matrix::new(
            self.w.arena(),
            3,
            3,
            m.iter().flatten().copied().collect(),
        ))
    }

    /// The time derivative as seen from `frame`: the components in `frame` differentiated.
    pub fn dt(&self, frame: Frame<'w>) -> Result<Dyadic<'w>> {
        let m = self.components_in(frame, frame)?;
        let flat: Vec<Expr> = m.iter().flatten().copied().collect();
        let d = self.w.arena().dt_many(&flat);
        let dm = [0, 1, 2].map(|i| [0, 1, 2].map(|j| d[3 * i + j]));
        Ok(Dyadic::from_matrix(frame, frame, dm))
    }

    /// `s · D`.
    pub fn scale(&self, s: Expr) -> Dyadic<'w> {
        let a = self.w.arena();
        let parts = self
            .parts
            .iter()
            .map(|&(f, g, m)| (f, g, m.map(|row| row.map(|e| a.mul(s, e)))))
            .collect();
        Dyadic::from_parts(self.w, parts)
    }
}

impl<'w> ops::Add for Dyadic<'w> {
    type Output = Dyadic<'w>;
    fn add(self, rhs: Dyadic<'w>) -> Dyadic<'w> {
        let mut parts = self.parts;
        parts.extend(rhs.parts);
        Dyadic::from_parts(self.w, parts)
    }
}

impl<'w> ops::Neg for Dyadic<'w> {
    type Output = Dyadic<'w>;
    fn neg(self) -> Dyadic<'w> {
        let m1 = self.w.arena().int(-1);
        self.scale(m1)
    }
}

impl<'w> ops::Sub for Dyadic<'w> {
    type Output = Dyadic<'w>;
    fn sub(self, rhs: Dyadic<'w>) -> Dyadic<'w> {
        self + (-rhs)
    }
}

impl<'w, S: Scalar> ops::Mul<S> for Dyadic<'w> {
    type Output = Dyadic<'w>;
    fn mul(self, s: S) -> Dyadic<'w> {
        let e = s.to_expr(self.w);
        self.scale(e)
    }
}

impl fmt::Display for Dyadic<'_> {
    /// `(expr)*(A.x|B.y) + …`, SymPy's notation for unit dyads.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.w.arena();
        let axes = ["x", "y", "z"];
        let mut first = true;
        for &(l, r, m) in &self.parts {
            let (ln, rn) = (self.w.frame_name(l), self.w.frame_name(r));
            for i in 0..3 {
                for j in 0..3 {
                    let e = m[i][j];
                    if a.as_number(e).is_some_and(|n| n.is_zero()) {
                        continue;
                    }
                    if !first {
                        write!(f, " + ")?;
                    }
                    write!(f, "({})*({ln}.{}|{rn}.{})", a.display(e), axes[i], axes[j])?;
                    first = false;
                }
            }
        }
        if first {
            write!(f, "0")?;
        }
        Ok(())
    }
}

impl fmt::Debug for Dyadic<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

/// The symmetric inertia dyadic with the given moments and products in `frame` (SymPy's
/// `inertia(frame, ixx, iyy, izz, ixy=0, iyz=0, izx=0)`; pass `arena.int(0)` for absent products).
pub fn inertia<'w>(
    frame: Frame<'w>,
    ixx: Expr,
    iyy: Expr,
    izz: Expr,
    ixy: Expr,
    iyz: Expr,
    izx: Expr,
) -> Dyadic<'w> {
    let m = [[ixx, ixy, izx], [ixy, iyy, iyz], [izx, iyz, izz]];
    Dyadic::from_matrix(frame, frame, m)
}

/// [`inertia`] with the products of inertia zero.
pub fn inertia_principal<'w>(
    frame: Frame<'w>,
    ixx: impl Scalar,
    iyy: impl Scalar,
    izz: impl Scalar,
) -> Dyadic<'w> {
    let w = frame.w;
    let z = w.arena().int(0);
    inertia(
        frame,
        ixx.to_expr(w),
        iyy.to_expr(w),
        izz.to_expr(w),
        z,
        z,
        z,
    )
}

/// The inertia of a point mass `m` at `r` from the reference point, `m[(r·r)U − r⊗r]`, expressed in
/// `frame` (SymPy's `inertia_of_point_mass(mass, pos_vec, frame)`).
pub fn inertia_of_point_mass<'w>(
    mass: Expr,
    r: &Vector<'w>,
    frame: Frame<'w>,
) -> Result<Dyadic<'w>> {
    let a = frame.w.arena();
    let c = r.components_in(frame)?;
    let rr = a.sum(c.map(|x| a.powi(x, 2)));
    let m = [0, 1, 2].map(|i| {
        [0, 1, 2].map(|j| {
            let d = if i == j { rr } else { a.int(0) };
            a.mul(mass, a.sub(d, a.mul(c[i], c[j])))
        })
    });
    Ok(Dyadic::from_matrix(frame, frame, m))
}
