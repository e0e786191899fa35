//! Vectors: sums of parts, each three components in one reference frame (SymPy's `Vector`).

use std::fmt;
use std::ops;

use sinew_sym::{Ex, Expr, FxHashMap};

use crate::dyadic::Dyadic;
use crate::error::Result;
use crate::frame::Frame;
use crate::matrix::Matrix;
use crate::rotation::{cross3, dot3, mat_vec};
use crate::world::{FrameId, World};

/// Components of a vector in one frame.
pub(crate) type Comps = [Expr; 3];
/// A vector's parts: `(frame, components in that frame)`, one part per frame, no all-zero part.
pub(crate) type Parts = Vec<(FrameId, Comps)>;

/// A vector: a sum of parts `c₁ f̂₁ + c₂ f̂₂ + c₃ f̂₃`, each in one reference frame, as SymPy stores it.
///
/// Parts in different frames are kept apart until an operation needs one frame (`dot`, `cross`,
/// `express`, …), which then uses the direction cosine matrices of the frame tree. Vectors add,
/// subtract and scale with `+ - *` and `/` by a scalar (an [`Expr`], an [`Ex`], an `f64` or an `i64`).
///
/// ```
/// use sinew_mech::World;
/// let w = World::new();
/// let [q] = w.dynamicsymbols("q");
/// let [n, b] = w.frames("N, B");
/// b.orient_axis(n, q, n.z())?;
/// let v = n.x() + 2 * b.x();
/// assert_eq!(n.x() * 2 - n.y() / 2, 2 * n.x() - n.y() / 2i64 + w.zero());
/// assert_eq!((n.x() * 2 - n.y() / 2).to_string(), "2*N.x - 1/2*N.y");
/// assert_eq!(v.dot(&n.x())?, w.arena().add(w.arena().int(1), w.arena().mul(w.arena().int(2), w.arena().cos(q))));
/// assert_eq!(b.x().cross(&b.y())?.to_string(), "B.z");
/// # Ok::<(), sinew_mech::MechError>(())
/// ```
#[derive(Clone)]
pub struct Vector<'w> {
    pub(crate) w: &'w World,
    pub(crate) parts: Parts,
}

fn is_zero(w: &World, e: Expr) -> bool {
    w.arena().as_number(e).is_some_and(|n| n.is_zero())
}

impl<'w> Vector<'w> {
    /// The zero vector.
    pub fn zero(w: &'w World) -> Vector<'w> {
        Vector {
            w,
            parts: Vec::new(),
        }
    }

    /// `c[0]·f̂ₓ + c[1]·f̂ᵧ + c[2]·f̂_z`.
    pub fn new(frame: Frame<'w>, c: [Expr; 3]) -> Vector<'w> {
        Vector::from_parts(frame.w, vec![(frame.id, c)])
    }

    /// Builds a vector from parts, merging parts of the same frame and dropping all-zero parts.
    pub(crate) fn from_parts(w: &'w World, parts: Parts) -> Vector<'w> {
        let a = w.arena();
        let mut out: Parts = Vec::with_capacity(parts.len());
        for (f, c) in parts {
            if let Some((_, acc)) = out.iter_mut().find(|(g, _)| *g == f) {
                for k in 0..3 {
                    acc[k] = a.add(acc[k], c[k]);
                }
            } else {
                out.push((f, c));
            }
        }
        out.retain(|(_, c)| !c.iter().all(|&e| is_zero(w, e)));
        Vector { w, parts: out }
    }

    /// The world the vector lives in.
    pub fn world(&self) -> &'w World {
        self.w
    }

    /// True if the vector has no nonzero component (structurally: every stored component is the
    /// number 0; a component that is zero only after simplification is not detected).
    pub fn is_zero(&self) -> bool {
        self.parts.is_empty()
    }

    /// The parts `(frame, components in that frame)`, in the order they were first added.
    pub fn parts(&self) -> Vec<(Frame<'w>, [Expr; 3])> {
        self.parts
            .iter()
            .map(|&(f, c)| (Frame::from_id(self.w, f), c))
            .collect()
    }

    /// The frames the vector has parts in.
    pub fn frames(&self) -> Vec<Frame<'w>> {
        self.parts
            .iter()
            .map(|&(f, _)| Frame::from_id(self.w, f))
            .collect()
    }

    /// Every component expression, part after part.
    pub(crate) fn component_exprs(&self) -> impl Iterator<Item = Expr> + '_ {
        self.parts.iter().flat_map(|(_, c)| c.iter().copied())
    }

    /// Rebuilds the vector with each component replaced by `f(component)` (the frames unchanged).
    pub fn map_components(&self, mut f: impl FnMut(Expr) -> Expr) -> Vector<'w> {
        let parts = self
            .parts
            .iter()
            .map(|&(fr, c)| (fr, [f(c[0]), f(c[1]), f(c[2])]))
            .collect();
        Vector::from_parts(self.w, parts)
    }

    /// Rebuilds the vector from a flat list of new components (as [`Vector::component_exprs`] lists
    /// them).
    pub(crate) fn with_components(&self, flat: &[Expr]) -> Vector<'w> {
        debug_assert_eq!(flat.len(), 3 * self.parts.len());
        let parts = self
            .parts
            .iter()
            .enumerate()
            .map(|(i, &(fr, _))| (fr, [flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]]))
            .collect();
        Vector::from_parts(self.w, parts)
    }

    /// `s · self`.
    pub fn scale(&self, s: Expr) -> Vector<'w> {
        let a = self.w.arena();
        self.map_components(|c| a.mul(s, c))
    }

    /// The components of the vector in `frame`.
    pub fn components_in(&self, frame: Frame<'w>) -> Result<[Expr; 3]> {
        let a = self.w.arena();
        let mut terms: [Vec<Expr>; 3] = Default::default();
        for &(f, c) in &self.parts {
            let cf = if f == frame.id {
                c
            } else {
                let dcm = frame.dcm_raw(f)?;
                mat_vec(a, &dcm, &c)
            };
            for k in 0..3 {
                terms[k].push(cf[k]);
            }
        }
        Ok(terms.map(|t| a.sum(t)))
    }

    /// The vector with all its parts re-expressed in `frame` (one part).
    pub fn express(&self, frame: Frame<'w>) -> Result<Vector<'w>> {
        Ok(Vector::new(frame, self.components_in(frame)?))
    }

    /// The components in `frame` as a 3×1 column matrix.
    pub fn to_matrix(&self, frame: Frame<'w>) -> Result<Matrix<'w>> {
        let c = self.components_in(frame)?;
        Ok(Matrix::column(self.w.arena(), c.to_vec()))
    }

    /// The dot product `self · other`.
    pub fn dot(&self, other: &Vector<'w>) -> Result<Expr> {
        let a = self.w.arena();
        let mut terms = Vec::with_capacity(3 * self.parts.len());
        for &(f, c) in &self.parts {
            let o = other.components_in(Frame::from_id(self.w, f))?;
            terms.push(dot3(a, &c, &o));
        }
        Ok(a.sum(terms))
    }

    /// `self · D`, a vector.
    pub fn dot_dyadic(&self, d: &Dyadic<'w>) -> Result<Vector<'w>> {
        d.rdot(self)
    }

    /// The cross product `self × other`, expressed in the frames of `other`'s parts (as SymPy does).
    pub fn cross(&self, other: &Vector<'w>) -> Result<Vector<'w>> {
        let a = self.w.arena();
        let mut parts = Vec::with_capacity(other.parts.len());
        for &(f, c) in &other.parts {
            let s = self.components_in(Frame::from_id(self.w, f))?;
            parts.push((f, cross3(a, &s, &c)));
        }
        Ok(Vector::from_parts(self.w, parts))
    }

    /// The outer product `self ⊗ other`, a dyadic.
    pub fn outer(&self, other: &Vector<'w>) -> Dyadic<'w> {
        let a = self.w.arena();
        let mut parts = Vec::new();
        for &(f, c) in &self.parts {
            for &(g, d) in &other.parts {
                let m = [0, 1, 2].map(|i| [0, 1, 2].map(|j| a.mul(c[i], d[j])));
                parts.push((f, g, m));
            }
        }
        Dyadic::from_parts(self.w, parts)
    }

    /// `√(self · self)`.
    pub fn magnitude(&self) -> Result<Expr> {
        let a = self.w.arena();
        Ok(a.sqrt(self.dot(self)?))
    }

    /// `self / |self|`.
    pub fn normalize(&self) -> Result<Vector<'w>> {
        let a = self.w.arena();
        let m = self.magnitude()?;
        Ok(self.scale(a.recip(m)))
    }

    /// The angle between two vectors, `acos(a·b / (|a| |b|))`.
    pub fn angle_between(&self, other: &Vector<'w>) -> Result<Expr> {
        let a = self.w.arena();
        let num = self.dot(other)?;
        let den = a.mul(self.magnitude()?, other.magnitude()?);
        Ok(a.acos(a.div(num, den)))
    }

    /// The time derivative of the vector as seen from `frame` (SymPy's `v.dt(frame)`):
    /// `Σ_F [(d/dt components)_F + ω_{F/frame} × v_F]`, each part staying in its frame.
    pub fn dt(&self, frame: Frame<'w>) -> Result<Vector<'w>> {
        let a = self.w.arena();
        let flat: Vec<Expr> = self.component_exprs().collect();
        let d = a.dt_many(&flat);
        let mut parts = Vec::with_capacity(self.parts.len());
        for (i, &(f, c)) in self.parts.iter().enumerate() {
            let mut dc = [d[3 * i], d[3 * i + 1], d[3 * i + 2]];
            if f != frame.id {
                let ff = Frame::from_id(self.w, f);
                let w = ff.ang_vel_in(frame)?;
                let wf = w.components_in(ff)?;
                let wxc = cross3(a, &wf, &c);
                for k in 0..3 {
                    dc[k] = a.add(dc[k], wxc[k]);
                }
            }
            parts.push((f, dc));
        }
        Ok(Vector::from_parts(self.w, parts))
    }

    /// The partial derivative with respect to the atom `var` as seen from `frame` (SymPy's
    /// `v.diff(var, frame)`): a part whose frame's orientation relative to `frame` depends on `var`
    /// is first expressed in `frame`; other parts are differentiated component-wise in place.
    pub fn diff(&self, var: Expr, frame: Frame<'w>) -> Result<Vector<'w>> {
        let a = self.w.arena();
        let mut parts = Vec::with_capacity(self.parts.len());
        for &(f, c) in &self.parts {
            let ff = Frame::from_id(self.w, f);
            let c = if f != frame.id && frame.dcm_depends_on(ff, var)? {
                (frame, Vector::new(ff, c).components_in(frame)?)
            } else {
                (ff, c)
            };
            let d = a.diff_many(&c.1, var)?;
            parts.push((c.0.id, [d[0], d[1], d[2]]));
        }
        Ok(Vector::from_parts(self.w, parts))
    }

    /// Substitutes expressions for atoms (or any subexpressions) in every component.
    pub fn subs(&self, map: &FxHashMap<Expr, Expr>) -> Vector<'w> {
        let flat: Vec<Expr> = self.component_exprs().collect();
        let new = self.w.arena().subs_many(&flat, map);
        self.with_components(&new)
    }

    /// The partial velocities `∂self/∂uᵢ` in `frame`, one per speed (SymPy's
    /// `partial_velocity([v], u, frame)`). Speeds never enter a direction cosine matrix, so the
    /// components are differentiated in place.
    pub fn partial_velocity(&self, speeds: &[Expr]) -> Result<Vec<Vector<'w>>> {
        let a = self.w.arena();
        let flat: Vec<Expr> = self.component_exprs().collect();
        speeds
            .iter()
            .map(|&u| Ok(self.with_components(&a.diff_many(&flat, u)?)))
            .collect()
    }
}

impl fmt::Display for Vector<'_> {
    /// SymPy-like printing: `l*u1(t)*A.y - m*N.x`; the zero vector prints `0`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.w.arena();
        let mut first = true;
        for &(fr, c) in &self.parts {
            let name = self.w.frame_name(fr);
            for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                let e = c[k];
                if is_zero(self.w, e) {
                    continue;
                }
                let (coef, rest) = a.split_coefficient(e);
                let negative = coef.is_negative();
                let mag = if negative { -coef } else { coef };
                let body = if rest == a.int(1) {
                    format!("{mag}")
                } else if mag.is_one() {
                    format!("{}", a.display(rest))
                } else {
                    format!("{}", a.display(a.mul(a.number(mag), rest)))
                };
                let body = if needs_parens(&body) {
                    format!("({body})")
                } else {
                    body
                };
                let term = if body == "1" {
                    format!("{name}.{axis}")
                } else {
                    format!("{body}*{name}.{axis}")
                };
                match (first, negative) {
                    (true, false) => write!(f, "{term}")?,
                    (true, true) => write!(f, "- {term}")?,
                    (false, false) => write!(f, " + {term}")?,
                    (false, true) => write!(f, " - {term}")?,
                }
                first = false;
            }
        }
        if first {
            write!(f, "0")?;
        }
        Ok(())
    }
}

impl fmt::Debug for Vector<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

/// True if a printed coefficient contains a top-level `+` or `-` and needs parentheses before `*`.
fn needs_parens(s: &str) -> bool {
    let mut depth = 0i32;
    for (i, ch) in s.char_indices() {
        match ch {
            '(' => depth += 1,
            ')' => depth -= 1,
            '+' | '-' if depth == 0 && i > 0 => return true,
            _ => {}
        }
    }
    false
}

impl PartialEq for Vector<'_> {
    /// Structural equality after merging by frame: same frames with identical component ids.
    /// (Two vectors equal only after re-expression or simplification compare unequal.)
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.w, other.w)
            && self.parts.len() == other.parts.len()
            && self
                .parts
                .iter()
                .all(|p| other.parts.iter().any(|q| q == p))
    }
}

// ---- arithmetic ----

impl<'w> ops::Add for Vector<'w> {
    type Output = Vector<'w>;
    fn add(self, rhs: Vector<'w>) -> Vector<'w> {
        debug_assert!(std::ptr::eq(self.w, rhs.w), "vectors of different worlds");
        let mut parts = self.parts;
        parts.extend(rhs.parts);
        Vector::from_parts(self.w, parts)
    }
}

impl<'w> ops::Add<&Vector<'w>> for &Vector<'w> {
    type Output = Vector<'w>;
    fn add(self, rhs: &Vector<'w>) -> Vector<'w> {
        self.clone() + rhs.clone()
    }
}

impl<'w> ops::Add<&Vector<'w>> for Vector<'w> {
    type Output = Vector<'w>;
    fn add(self, rhs: &Vector<'w>) -> Vector<'w> {
        self + rhs.clone()
    }
}

impl<'w> ops::Neg for Vector<'w> {
    type Output = Vector<'w>;
    fn neg(self) -> Vector<'w> {
        let m1 = self.w.arena().int(-1);
        self.scale(m1)
    }
}

impl<'w> ops::Neg for &Vector<'w> {
    type Output = Vector<'w>;
    fn neg(self) -> Vector<'w> {
        -self.clone()
    }
}

impl<'w> ops::Sub for Vector<'w> {
    type Output = Vector<'w>;
    fn sub(self, rhs: Vector<'w>) -> Vector<'w> {
        self + (-rhs)
    }
}

impl<'w> ops::Sub<&Vector<'w>> for &Vector<'w> {
    type Output = Vector<'w>;
    fn sub(self, rhs: &Vector<'w>) -> Vector<'w> {
        self.clone() - rhs.clone()
    }
}

impl<'w> ops::Sub<&Vector<'w>> for Vector<'w> {
    type Output = Vector<'w>;
    fn sub(self, rhs: &Vector<'w>) -> Vector<'w> {
        self - rhs.clone()
    }
}

impl<'w> std::iter::Sum for Vector<'w> {
    /// Sums vectors.
    ///
    /// # Panics
    /// On an empty iterator (there is no world to build the zero vector in); start from
    /// [`World::zero`] with `fold` instead.
    fn sum<I: Iterator<Item = Vector<'w>>>(mut iter: I) -> Vector<'w> {
        let first = iter.next().expect("sum of no vectors: use World::zero()");
        iter.fold(first, |acc, v| acc + v)
    }
}

/// A scalar that can multiply a vector: an [`Expr`], an [`Ex`], an `f64` or an integer.
pub trait Scalar: Copy {
    /// The scalar as an expression of `w`'s arena.
    fn to_expr(self, w: &World) -> Expr;
}

impl Scalar for Expr {
    fn to_expr(self, _: &World) -> Expr {
        self
    }
}
impl Scalar for Ex<'_> {
    fn to_expr(self, _: &World) -> Expr {
        self.id()
    }
}
impl Scalar for f64 {
    fn to_expr(self, w: &World) -> Expr {
        w.arena().float(self)
    }
}
impl Scalar for i64 {
    fn to_expr(self, w: &World) -> Expr {
        w.arena().int(self)
    }
}
impl Scalar for i32 {
    fn to_expr(self, w: &World) -> Expr {
        w.arena().int(i64::from(self))
    }
}

impl<'w, S: Scalar> ops::Mul<S> for Vector<'w> {
    type Output = Vector<'w>;
    fn mul(self, s: S) -> Vector<'w> {
        let e = s.to_expr(self.w);
        self.scale(e)
    }
}

impl<'w, S: Scalar> ops::Mul<S> for &Vector<'w> {
    type Output = Vector<'w>;
    fn mul(self, s: S) -> Vector<'w> {
        self.scale(s.to_expr(self.w))
    }
}

impl<'w, S: Scalar> ops::Div<S> for Vector<'w> {
    type Output = Vector<'w>;
    fn div(self, s: S) -> Vector<'w> {
        let a = self.w.arena();
        let e = a.recip(s.to_expr(self.w));
        self.scale(e)
    }
}

impl<'w, S: Scalar> ops::Div<S> for &Vector<'w> {
    type Output = Vector<'w>;
    fn div(self, s: S) -> Vector<'w> {
        self.clone() / s
    }
}

macro_rules! scalar_times_vector {
    ($($t:ty),*) => {$(
        impl<'w> ops::Mul<Vector<'w>> for $t {
            type Output = Vector<'w>;
            fn mul(self, v: Vector<'w>) -> Vector<'w> {
                v * self
            }
        }
        impl<'w> ops::Mul<&Vector<'w>> for $t {
            type Output = Vector<'w>;
            fn mul(self, v: &Vector<'w>) -> Vector<'w> {
                v * self
            }
        }
    )*};
}
// Integers on the left only as i64, so that `2 * n.x()` infers its literal (a second integer
// impl would make it ambiguous); on the right `n.x() * 2` works through `Scalar for i32`.
scalar_times_vector!(Expr, f64, i64);

impl<'w> ops::Mul<Vector<'w>> for Ex<'_> {
    type Output = Vector<'w>;
    fn mul(self, v: Vector<'w>) -> Vector<'w> {
        v * self.id()
    }
}

impl<'w> ops::Mul<&Vector<'w>> for Ex<'_> {
    type Output = Vector<'w>;
    fn mul(self, v: &Vector<'w>) -> Vector<'w> {
        v * self.id()
    }
}
