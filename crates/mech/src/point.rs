//! Points: positions in a tree, velocities and accelerations set, derived by the one- and two-point
//! theorems, or found automatically along the position tree (SymPy's `Point`).

use std::collections::VecDeque;
use std::fmt;

use sinew_sym::Expr;

use crate::error::{MechError, Result};
use crate::frame::{Frame, bfs_path, upsert};
use crate::vector::Vector;
use crate::world::{PointId, World};

/// A point of a [`World`]: a `Copy` handle, created by [`World::point`] or [`Point::locatenew`].
#[derive(Clone, Copy)]
pub struct Point<'w> {
    pub(crate) w: &'w World,
    pub(crate) id: PointId,
}

impl PartialEq for Point<'_> {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.w, other.w) && self.id == other.id
    }
}
impl Eq for Point<'_> {}

impl fmt::Display for Point<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.name())
    }
}

impl fmt::Debug for Point<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Point({})", self.name())
    }
}

impl<'w> Point<'w> {
    pub(crate) fn from_id(w: &'w World, id: PointId) -> Point<'w> {
        Point { w, id }
    }

    /// The world the point lives in.
    pub fn world(self) -> &'w World {
        self.w
    }

    /// The point's name.
    pub fn name(self) -> String {
        self.w.point_name(self.id)
    }

    /// Sets the position of this point from `other` (and `−value` for `other` from this one).
    pub fn set_pos(self, other: Point<'w>, value: Vector<'w>) {
        let neg = -value.clone();
        let mut t = self.w.tables_mut();
        upsert(&mut t.points[self.id.0 as usize].pos, other.id, value.parts);
        upsert(&mut t.points[other.id.0 as usize].pos, self.id, neg.parts);
    }

    /// A new point called `name` at `value` from this one.
    pub fn locatenew(self, name: &str, value: Vector<'w>) -> Point<'w> {
        let p = self.w.point(name);
        p.set_pos(self, value);
        p
    }

    /// The position of this point from `other`, summed along the shortest chain of positions.
    pub fn pos_from(self, other: Point<'w>) -> Result<Vector<'w>> {
        if other.id == self.id {
            return Ok(Vector::zero(self.w));
        }
        let t = self.w.tables();
        let path = bfs_path(self.id, other.id, |p| {
            t.points[p.0 as usize].pos.iter().map(|(q, _)| *q).collect()
        })
        .ok_or_else(|| MechError::NoPositionPath {
            point: self.name(),
            other: other.name(),
        })?;
        let mut parts = Vec::new();
        for win in path.windows(2) {
            let edge = t.points[win[0].0 as usize]
                .pos
                .iter()
                .find(|(q, _)| *q == win[1])
                .expect("edge on the path");
            parts.extend(edge.1.iter().copied());
        }
        drop(t);
        Ok(Vector::from_parts(self.w, parts))
    }

    /// Sets the velocity of this point in `frame`.
    pub fn set_vel(self, frame: Frame<'w>, value: Vector<'w>) {
        let mut t = self.w.tables_mut();
        upsert(&mut t.points[self.id.0 as usize].vel, frame.id, value.parts);
    }

    /// Sets the acceleration of this point in `frame`.
    pub fn set_acc(self, frame: Frame<'w>, value: Vector<'w>) {
        let mut t = self.w.tables_mut();
        upsert(&mut t.points[self.id.0 as usize].acc, frame.id, value.parts);
    }

    fn stored_vel(self, frame: Frame<'w>) -> Option<Vector<'w>> {
        let t = self.w.tables();
        t.points[self.id.0 as usize]
            .vel
            .iter()
            .find(|(f, _)| *f == frame.id)
            .map(|(_, p)| Vector::from_parts(self.w, p.clone()))
    }

    /// The velocity of this point in `frame`.
    ///
    /// If none was set, it is derived as SymPy does: a breadth-first search over the position tree
    /// finds the nearest point `P` with a velocity set in `frame` (whose relative position can be
    /// expressed in `frame`), and the velocity `v_P + d/dt(r_{self/P})` in `frame` is stored and
    /// returned. Errors with [`MechError::NoVelocity`] if there is no such point.
    pub fn vel(self, frame: Frame<'w>) -> Result<Vector<'w>> {
        if let Some(v) = self.stored_vel(frame) {
            return Ok(v);
        }
        let mut visited = vec![self.id];
        let mut queue = VecDeque::from([self.id]);
        while let Some(node) = queue.pop_front() {
            let neighbours: Vec<(PointId, Vector<'w>)> = {
                let t = self.w.tables();
                t.points[node.0 as usize]
                    .pos
                    .iter()
                    .map(|(q, parts)| (*q, Vector::from_parts(self.w, parts.clone())))
                    .collect()
            };
            for (nb, pos) in neighbours {
                if visited.contains(&nb) || pos.components_in(frame).is_err() {
                    continue;
                }
                let nbp = Point::from_id(self.w, nb);
                match nbp.stored_vel(frame) {
                    Some(v_nb) => {
                        let v = self.pos_from(nbp)?.dt(frame)? + v_nb;
                        self.set_vel(frame, v.clone());
                        return Ok(v);
                    }
                    None => {
                        visited.push(nb);
                        queue.push_back(nb);
                    }
                }
            }
        }
        Err(MechError::NoVelocity {
            point: self.name(),
            frame: frame.name(),
        })
    }

    /// The acceleration of this point in `frame`: the one set, else `vel(frame).dt(frame)`.
    pub fn acc(self, frame: Frame<'w>) -> Result<Vector<'w>> {
        let set = {
            let t = self.w.tables();
            t.points[self.id.0 as usize]
                .acc
                .iter()
                .find(|(f, _)| *f == frame.id)
                .map(|(_, p)| p.clone())
        };
        match set {
            Some(p) => Ok(Vector::from_parts(self.w, p)),
            None => self.vel(frame)?.dt(frame),
        }
    }

    /// The two-point theorem for points fixed in `fixed`: sets and returns
    /// `v = v_other + ω_{fixed/out} × r_{self/other}` in `out`.
    pub fn v2pt_theory(
        self,
        other: Point<'w>,
        out: Frame<'w>,
        fixed: Frame<'w>,
    ) -> Result<Vector<'w>> {
        let dist = self.pos_from(other)?;
        let v = other.vel(out)?;
        let omega = fixed.ang_vel_in(out)?;
        let value = v + omega.cross(&dist)?;
        self.set_vel(out, value.clone());
        Ok(value)
    }

    /// The one-point theorem for this point moving in `inter`: sets and returns
    /// `v = v_{self/inter} + v_other + ω_{inter/out} × r_{self/other}` in `out`.
    pub fn v1pt_theory(
        self,
        other: Point<'w>,
        out: Frame<'w>,
        inter: Frame<'w>,
    ) -> Result<Vector<'w>> {
        let dist = self.pos_from(other)?;
        let v1 = self.vel(inter)?;
        let v2 = other.vel(out)?;
        let omega = inter.ang_vel_in(out)?;
        let value = v1 + v2 + omega.cross(&dist)?;
        self.set_vel(out, value.clone());
        Ok(value)
    }

    /// The two-point theorem for accelerations of points fixed in `fixed`: sets and returns
    /// `a = a_other + α × r + ω × (ω × r)` in `out`.
    pub fn a2pt_theory(
        self,
        other: Point<'w>,
        out: Frame<'w>,
        fixed: Frame<'w>,
    ) -> Result<Vector<'w>> {
        let dist = self.pos_from(other)?;
        let a = other.acc(out)?;
        let omega = fixed.ang_vel_in(out)?;
        let alpha = fixed.ang_acc_in(out)?;
        let value = a + alpha.cross(&dist)? + omega.cross(&omega.cross(&dist)?)?;
        self.set_acc(out, value.clone());
        Ok(value)
    }

    /// The one-point theorem for accelerations of this point moving in `inter`: sets and returns
    /// `a = a_{self/inter} + 2ω × v_{self/inter} + a_other + α × r + ω × (ω × r)` in `out`.
    pub fn a1pt_theory(
        self,
        other: Point<'w>,
        out: Frame<'w>,
        inter: Frame<'w>,
    ) -> Result<Vector<'w>> {
        let dist = self.pos_from(other)?;
        let a1 = self.acc(inter)?;
        let v = self.vel(inter)?;
        let a2 = other.acc(out)?;
        let omega = inter.ang_vel_in(out)?;
        let alpha = inter.ang_acc_in(out)?;
        let two = self.w.arena().int(2);
        let value = a2
            + omega.cross(&v)?.scale(two)
            + a1
            + alpha.cross(&dist)?
            + omega.cross(&omega.cross(&dist)?)?;
        self.set_acc(out, value.clone());
        Ok(value)
    }

    /// The partial velocities `∂v/∂uᵢ` of this point in `frame`.
    pub fn partial_velocity(self, frame: Frame<'w>, speeds: &[Expr]) -> Result<Vec<Vector<'w>>> {
        self.vel(frame)?.partial_velocity(speeds)
    }
}
