//! Reference frames: orientations in a tree, direction cosine matrices composed along it (and
//! cached), angular velocities and accelerations (SymPy's `ReferenceFrame`).

use std::collections::VecDeque;
use std::fmt;

use sinew_sym::{Ex, Expr, Node};

use crate::dyadic::Dyadic;
use crate::error::{MechError, Result};
use crate::matrix::Matrix;
use crate::rotation::{
    Mat3, axis_angle, elementary, elementary_t_vec, identity, mat_mul, parse_order, quaternion,
    transpose,
};
use crate::vector::{Parts, Vector};
use crate::world::{FrameId, World};

/// A reference frame of a [`World`]: a `Copy` handle, created by [`World::frame`].
///
/// Orientation methods follow SymPy 1.14: each relates this frame (the child) to a `parent`, stores
/// the direction cosine matrix and sets the angular velocity `ω_{self/parent}` from the time
/// derivatives of the orientation variables; [`Frame::set_ang_vel`] overrides it (e.g. with
/// generalized speeds).
#[derive(Clone, Copy)]
pub struct Frame<'w> {
    pub(crate) w: &'w World,
    pub(crate) id: FrameId,
}

impl PartialEq for Frame<'_> {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.w, other.w) && self.id == other.id
    }
}
impl Eq for Frame<'_> {}

impl fmt::Display for Frame<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.name())
    }
}

impl fmt::Debug for Frame<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Frame({})", self.name())
    }
}

/// One argument of [`Frame::orient_axis`]: the axis (a vector) or the angle (a scalar). SymPy accepts
/// them in either order, and so does Sinew.
#[derive(Clone)]
pub enum AxisArg<'w> {
    /// The rotation axis.
    Axis(Vector<'w>),
    /// The rotation angle.
    Angle(Expr),
}

impl<'w> From<Vector<'w>> for AxisArg<'w> {
    fn from(v: Vector<'w>) -> Self {
        AxisArg::Axis(v)
    }
}
impl<'w> From<&Vector<'w>> for AxisArg<'w> {
    fn from(v: &Vector<'w>) -> Self {
        AxisArg::Axis(v.clone())
    }
}
impl From<Expr> for AxisArg<'_> {
    fn from(e: Expr) -> Self {
        AxisArg::Angle(e)
    }
}
impl From<Ex<'_>> for AxisArg<'_> {
    fn from(e: Ex<'_>) -> Self {
        AxisArg::Angle(e.id())
    }
}

/// Breadth-first shortest path from `from` to `to` over `edges(node)`; `None` if unreachable.
pub(crate) fn bfs_path<I: Copy + Eq + std::hash::Hash>(
    from: I,
    to: I,
    edges: impl Fn(I) -> Vec<I>,
) -> Option<Vec<I>> {
    let mut prev: sinew_sym::FxHashMap<I, I> = Default::default();
    let mut queue = VecDeque::from([from]);
    let mut seen = sinew_sym::FxHashSet::default();
    seen.insert(from);
    while let Some(n) = queue.pop_front() {
        if n == to {
            let mut path = vec![to];
            let mut cur = to;
            while cur != from {
                cur = prev[&cur];
                path.push(cur);
            }
            path.reverse();
            return Some(path);
        }
        for m in edges(n) {
            if seen.insert(m) {
                prev.insert(m, n);
                queue.push_back(m);
            }
        }
    }
    None
}

impl<'w> Frame<'w> {
    pub(crate) fn from_id(w: &'w World, id: FrameId) -> Frame<'w> {
        Frame { w, id }
    }

    /// The world the frame lives in.
    pub fn world(self) -> &'w World {
        self.w
    }

    /// The frame's name.
    pub fn name(self) -> String {
        self.w.frame_name(self.id)
    }

    /// The unit vector `x̂`.
    pub fn x(self) -> Vector<'w> {
        self.unit(0)
    }

    /// The unit vector `ŷ`.
    pub fn y(self) -> Vector<'w> {
        self.unit(1)
    }

    /// The unit vector `ẑ`.
    pub fn z(self) -> Vector<'w> {
        self.unit(2)
    }

    /// The three unit vectors `[x̂, ŷ, ẑ]` (SymPy's iteration over a frame).
    pub fn units(self) -> [Vector<'w>; 3] {
        [self.x(), self.y(), self.z()]
    }

    fn unit(self, k: usize) -> Vector<'w> {
        let a = self.w.arena();
        let mut c = [a.int(0); 3];
        c[k] = a.int(1);
        Vector::new(self, c)
    }

    /// The unit dyadic `x̂x̂ + ŷŷ + ẑẑ` (SymPy's `frame.u`).
    pub fn unit_dyadic(self) -> Dyadic<'w> {
        Dyadic::from_matrix(self, self, identity(self.w.arena()))
    }

    // ---- orientation ----

    /// Rotates this frame relative to `parent` by an angle about an axis fixed in `parent` (right
    /// hand rule; the axis need not be a unit vector). The axis and the angle can come in either
    /// order, as in SymPy: `a.orient_axis(n, q1, n.z())` or `a.orient_axis(n, n.z(), q1)`.
    ///
    /// Sets `ω_{self/parent} = θ̇·k̂`. Errors if the axis varies in time in `parent`, if both or
    /// neither argument is a vector, or if the orientation would close a loop.
    pub fn orient_axis(
        self,
        parent: Frame<'w>,
        first: impl Into<AxisArg<'w>>,
        second: impl Into<AxisArg<'w>>,
    ) -> Result<()> {
        let (axis, angle) = match (first.into(), second.into()) {
            (AxisArg::Axis(v), AxisArg::Angle(e)) | (AxisArg::Angle(e), AxisArg::Axis(v)) => (v, e),
            _ => {
                return Err(MechError::AxisAngleArguments { frame: self.name() });
            }
        };
        let a = self.w.arena();
        let k = axis.components_in(parent)?;
        for atom in a.atoms(&k) {
            if a.with_node(atom, |n| matches!(n, Node::Time | Node::Dynamic(..))) {
                return Err(MechError::AxisNotFixed {
                    frame: self.name(),
                    parent: parent.name(),
                    atom: self.w.show(atom),
                });
            }
        }
        let unit = Vector::new(parent, k).normalize()?;
        let kh = unit.components_in(parent)?;
        let r = axis_angle(a, &kh, angle);
        let omega = unit.scale(a.dt(angle));
        self.set_orientation(parent, r, omega.parts)
    }

    /// Three successive body-fixed rotations: through `angles[0]` about this frame's axis
    /// `order[0]`, then `angles[1]` about the new `order[1]` axis, then `angles[2]` (SymPy's
    /// `orient_body_fixed`; `order` is one of the 12 orders such as `"123"`, `"313"` or `"XYZ"`).
    ///
    /// `A.dcm(B) = R_i(θ₁)·R_j(θ₂)·R_k(θ₃)` and `ω` in this frame's components is
    /// `θ̇₃ e_k + R_kᵀ(θ̇₂ e_j + R_jᵀ θ̇₁ e_i)`.
    pub fn orient_body_fixed(
        self,
        parent: Frame<'w>,
        angles: [Expr; 3],
        order: &str,
    ) -> Result<()> {
        let [i, j, k] = self.order(order)?;
        let a = self.w.arena();
        let ri = elementary(a, i, angles[0]);
        let rj = elementary(a, j, angles[1]);
        let rk = elementary(a, k, angles[2]);
        let r = mat_mul(a, &mat_mul(a, &ri, &rj), &rk);
        let rates = angles.map(|t| a.dt(t));
        let e = |axis: u8, rate: Expr| {
            let mut v = [a.int(0); 3];
            v[(axis - 1) as usize] = rate;
            v
        };
        let inner = elementary_t_vec(a, j, angles[1], &e(i, rates[0]));
        let mid = add3(self.w, &e(j, rates[1]), &inner);
        let w = add3(
            self.w,
            &e(k, rates[2]),
            &elementary_t_vec(a, k, angles[2], &mid),
        );
        self.set_orientation(parent, r, vec![(self.id, w)])
    }

    /// Three successive space-fixed rotations about the `parent`'s axes `order[0]`, `order[1]`,
    /// `order[2]` (SymPy's `orient_space_fixed`): `A.dcm(B) = R_k(θ₃)·R_j(θ₂)·R_i(θ₁)` and `ω` in this
    /// frame's components is `θ̇₁ e_i + R_iᵀ(θ̇₂ e_j + R_jᵀ θ̇₃ e_k)`.
    pub fn orient_space_fixed(
        self,
        parent: Frame<'w>,
        angles: [Expr; 3],
        order: &str,
    ) -> Result<()> {
        let [i, j, k] = self.order(order)?;
        let a = self.w.arena();
        let ri = elementary(a, i, angles[0]);
        let rj = elementary(a, j, angles[1]);
        let rk = elementary(a, k, angles[2]);
        let r = mat_mul(a, &mat_mul(a, &rk, &rj), &ri);
        let rates = angles.map(|t| a.dt(t));
        let e = |axis: u8, rate: Expr| {
            let mut v = [a.int(0); 3];
            v[(axis - 1) as usize] = rate;
            v
        };
        let inner = elementary_t_vec(a, j, angles[1], &e(k, rates[2]));
        let mid = add3(self.w, &e(j, rates[1]), &inner);
        let w = add3(
            self.w,
            &e(i, rates[0]),
            &elementary_t_vec(a, i, angles[0], &mid),
        );
        self.set_orientation(parent, r, vec![(self.id, w)])
    }

    /// Orientation by the quaternion `(q0, q1, q2, q3)`, `q0` the scalar part, not normalised (SymPy's
    /// `orient_quaternion`). `ω` in this frame's components is
    /// `2[q̇₁q₀+q̇₂q₃−q̇₃q₂−q̇₀q₁, q̇₂q₀+q̇₃q₁−q̇₁q₃−q̇₀q₂, q̇₃q₀+q̇₁q₂−q̇₂q₁−q̇₀q₃]` (valid for unit q).
    pub fn orient_quaternion(self, parent: Frame<'w>, q: [Expr; 4]) -> Result<()> {
        let a = self.w.arena();
        let r = quaternion(a, &q);
        let [q0, q1, q2, q3] = q;
        let [d0, d1, d2, d3] = q.map(|x| a.dt(x));
        let comb = |t: [(Expr, Expr, i64); 4]| {
            let s = a.sum(t.map(|(x, y, k)| a.mul(a.int(k), a.mul(x, y))));
            a.mul(a.int(2), s)
        };
        let w = [
            comb([(d1, q0, 1), (d2, q3, 1), (d3, q2, -1), (d0, q1, -1)]),
            comb([(d2, q0, 1), (d3, q1, 1), (d1, q3, -1), (d0, q2, -1)]),
            comb([(d3, q0, 1), (d1, q2, 1), (d2, q1, -1), (d0, q3, -1)]),
        ];
        self.set_orientation(parent, r, vec![(self.id, w)])
    }

    /// Orientation by the direction cosine matrix `dcm` = `self.dcm(parent)` (ᶜᴴᴵᴸᴰCᴾᴬᴿᴱᴺᵀ, SymPy's
    /// `orient_dcm`). `ω` comes from `Ω = Ṙ Rᵀ` with `R = dcmᵀ`: `(Ω₃₂, Ω₁₃, Ω₂₁)` in parent
    /// components, unsimplified (SymPy `trigsimp`s it; the values agree for orthonormal `dcm`).
    pub fn orient_dcm(self, parent: Frame<'w>, dcm: &Matrix<'_>) -> Result<()> {
        let m = mat3_of(dcm, "the direction cosine matrix")?;
        let a = self.w.arena();
        let r = transpose(&m);
        let flat: Vec<Expr> = r.iter().flatten().copied().collect();
        let d = a.dt_many(&flat);
        let rd = [0, 1, 2].map(|i| [0, 1, 2].map(|j| d[3 * i + j]));
        let omega = mat_mul(a, &rd, &transpose(&r));
        let w = [omega[2][1], omega[0][2], omega[1][0]];
        self.set_orientation(parent, r, vec![(parent.id, w)])
    }

    /// Orientation by `parent.dcm(self)` (the transpose of what [`Frame::orient_dcm`] takes; SymPy's
    /// `orient_explicit`).
    pub fn orient_explicit(self, parent: Frame<'w>, dcm: &Matrix<'_>) -> Result<()> {
        let m = mat3_of(dcm, "the direction cosine matrix")?;
        let t = transpose(&m);
        let flat: Vec<Expr> = t.iter().flatten().copied().collect();
        self.orient_dcm(parent, &Matrix::new(self.w.arena(), 3, 3, flat))
    }

    fn order(self, order: &str) -> Result<[u8; 3]> {
        parse_order(order).ok_or_else(|| MechError::InvalidRotationOrder {
            order: order.to_owned(),
        })
    }

    /// Records `parent.dcm(self) = r` and `ω_{self/parent} = omega`, replacing an existing direct
    /// orientation between the two and refusing one that closes a loop.
    fn set_orientation(self, parent: Frame<'w>, r: Mat3, omega: Parts) -> Result<()> {
        if parent.id == self.id {
            return Err(MechError::SelfOrientation { frame: self.name() });
        }
        let direct = self.w.tables().frames[self.id.0 as usize]
            .dcm
            .iter()
            .any(|(f, _)| *f == parent.id);
        if !direct && let Some(path) = self.dcm_path(parent.id) {
            let names: Vec<String> = path.iter().map(|&f| self.w.frame_name(f)).collect();
            return Err(MechError::OrientationLoop {
                frame: self.name(),
                parent: parent.name(),
                path: names.join(" -> "),
            });
        }
        let rt = transpose(&r);
        {
            let mut t = self.w.tables_mut();
            upsert(&mut t.frames[self.id.0 as usize].dcm, parent.id, rt);
            upsert(&mut t.frames[parent.id.0 as usize].dcm, self.id, r);
            t.dcm_cache.clear();
        }
        self.set_ang_vel(parent, Vector::from_parts(self.w, omega));
        Ok(())
    }

    /// The shortest chain of orientations from this frame to `to` (both ends included).
    pub(crate) fn dcm_path(self, to: FrameId) -> Option<Vec<FrameId>> {
        let t = self.w.tables();
        bfs_path(self.id, to, |f| {
            t.frames[f.0 as usize].dcm.iter().map(|(g, _)| *g).collect()
        })
    }

    /// `self.dcm(other)` = ˢᵉˡᶠCᵒᵗʰᵉʳ: row `i` holds this frame's `i`-th unit vector in `other`'s
    /// components. Composed along the orientation tree and cached.
    pub fn dcm(self, other: Frame<'w>) -> Result<Matrix<'w>> {
        let m = self.dcm_raw(other.id)?;
        let flat: Vec<Expr> = m.iter().flatten().copied().collect();
        Ok(Matrix::new(self.w.arena(), 3, 3, flat))
    }

    pub(crate) fn dcm_raw(self, other: FrameId) -> Result<Mat3> {
        let a = self.w.arena();
        if other == self.id {
            return Ok(identity(a));
        }
        if let Some(m) = self.w.tables().dcm_cache.get(&(self.id, other)) {
            return Ok(*m);
        }
        let path = self
            .dcm_path(other)
            .ok_or_else(|| MechError::NoOrientationPath {
                from: self.name(),
                to: self.w.frame_name(other),
            })?;
        // Compose from the far end so that every suffix product lands in the cache:
        // self.dcm(other) = self.dcm(p1) · p1.dcm(other), p1.dcm(other) = p1.dcm(p2) · p2.dcm(other)…
        let mut acc: Option<Mat3> = None;
        for win in path.windows(2).rev() {
            let (from, to) = (win[0], win[1]);
            let cached = self.w.tables().dcm_cache.get(&(from, other)).copied();
            if let Some(m) = cached {
                acc = Some(m);
                continue;
            }
            let edge = {
                let t = self.w.tables();
                t.frames[from.0 as usize]
                    .dcm
                    .iter()
                    .find(|(g, _)| *g == to)
                    .map(|(_, m)| *m)
                    .expect("edge on the path")
            };
            let m = match acc {
                None => edge,
                Some(rest) => mat_mul(a, &edge, &rest),
            };
            let mut t = self.w.tables_mut();
            t.dcm_cache.insert((from, other), m);
            t.dcm_cache.insert((other, from), transpose(&m));
            acc = Some(m);
        }
        Ok(acc.expect("path of at least one edge"))
    }

    /// True if `self.dcm(other)` depends on the atom `var`.
    pub(crate) fn dcm_depends_on(self, other: Frame<'w>, var: Expr) -> Result<bool> {
        let m = self.dcm_raw(other.id)?;
        let flat: Vec<Expr> = m.iter().flatten().copied().collect();
        Ok(self.w.arena().atoms(&flat).contains(&var))
    }

    // ---- angular velocity and acceleration ----

    /// Sets the angular velocity of this frame in `other` (and `−value` for `other` in this frame).
    pub fn set_ang_vel(self, other: Frame<'w>, value: Vector<'w>) {
        let neg = -value.clone();
        let mut t = self.w.tables_mut();
        upsert(
            &mut t.frames[self.id.0 as usize].ang_vel,
            other.id,
            value.parts,
        );
        upsert(
            &mut t.frames[other.id.0 as usize].ang_vel,
            self.id,
            neg.parts,
        );
    }

    /// The angular velocity `ω` of this frame in `other`, summed along the shortest chain of
    /// angular velocity relations.
    pub fn ang_vel_in(self, other: Frame<'w>) -> Result<Vector<'w>> {
        if other.id == self.id {
            return Ok(Vector::zero(self.w));
        }
        let path = {
            let t = self.w.tables();
            bfs_path(self.id, other.id, |f| {
                t.frames[f.0 as usize]
                    .ang_vel
                    .iter()
                    .map(|(g, _)| *g)
                    .collect()
            })
        }
        .ok_or_else(|| MechError::NoAngVelPath {
            frame: self.name(),
            other: other.name(),
        })?;
        let t = self.w.tables();
        let mut parts = Vec::new();
        for win in path.windows(2) {
            let edge = t.frames[win[0].0 as usize]
                .ang_vel
                .iter()
                .find(|(g, _)| *g == win[1])
                .expect("edge on the path");
            parts.extend(edge.1.iter().copied());
        }
        drop(t);
        Ok(Vector::from_parts(self.w, parts))
    }

    /// Sets the angular acceleration of this frame in `other` (and `−value` the other way).
    pub fn set_ang_acc(self, other: Frame<'w>, value: Vector<'w>) {
        let neg = -value.clone();
        let mut t = self.w.tables_mut();
        upsert(
            &mut t.frames[self.id.0 as usize].ang_acc,
            other.id,
            value.parts,
        );
        upsert(
            &mut t.frames[other.id.0 as usize].ang_acc,
            self.id,
            neg.parts,
        );
    }

    /// The angular acceleration of this frame in `other`: the one set, else `ω.dt(other)`.
    pub fn ang_acc_in(self, other: Frame<'w>) -> Result<Vector<'w>> {
        let set = self.w.tables().frames[self.id.0 as usize]
            .ang_acc
            .iter()
            .find(|(g, _)| *g == other.id)
            .map(|(_, p)| p.clone());
        match set {
            Some(p) => Ok(Vector::from_parts(self.w, p)),
            None => self.ang_vel_in(other)?.dt(other),
        }
    }

    /// The partial angular velocities `∂ω_{self/frame}/∂uᵢ`.
    pub fn partial_velocity(self, frame: Frame<'w>, speeds: &[Expr]) -> Result<Vec<Vector<'w>>> {
        self.ang_vel_in(frame)?.partial_velocity(speeds)
    }
}

/// Inserts or replaces the entry for `key`.
pub(crate) fn upsert<K: PartialEq, V>(list: &mut Vec<(K, V)>, key: K, value: V) {
    match list.iter_mut().find(|(k, _)| *k == key) {
        Some(slot) => slot.1 = value,
        None => list.push((key, value)),
    }
}

fn add3(w: &World, x: &[Expr; 3], y: &[Expr; 3]) -> [Expr; 3] {
    let a = w.arena();
    [a.add(x[0], y[0]), a.add(x[1], y[1]), a.add(x[2], y[2])]
}

/// A 3×3 [`Matrix`] as a [`Mat3`], or a shape error naming `what`.
pub(crate) fn mat3_of(m: &Matrix<'_>, what: &str) -> Result<Mat3> {
    if m.rows() != 3 || m.cols() != 3 {
        return Err(MechError::Shape {
            what: what.to_owned(),
            expected_rows: 3,
            expected_cols: 3,
            rows: m.rows(),
            cols: m.cols(),
        });
    }
    Ok([0, 1, 2].map(|i| [0, 1, 2].map(|j| m[(i, j)])))
}
