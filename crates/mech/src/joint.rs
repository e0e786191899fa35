//! Joints between rigid bodies (SymPy's `PinJoint` and `PrismaticJoint`): they orient the child,
//! set its angular velocity and the velocities of the attachment points and of its mass centre, and
//! provide the kinematic differential equations `u − q̇ = 0`.

use sinew_sym::Expr;

use crate::body::RigidBody;
use crate::error::{MechError, Result};
use crate::frame::Frame;
use crate::point::Point;
use crate::vector::Vector;

/// The kind of a [`Joint`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation of the child about an axis fixed in both interframes (one coordinate, an angle).
    Pin,
    /// Translation of the child along an axis fixed in the parent interframe (one coordinate, a
    /// distance); the interframes stay aligned.
    Prismatic,
}

/// Where a joint attaches to a body: a point fixed in it, or an offset from its mass centre (SymPy
/// accepts a `Point` or a `Vector`).
#[derive(Clone, Debug)]
pub enum Attachment<'w> {
    /// A point fixed in the body.
    Point(Point<'w>),
    /// The point at this position from the body's mass centre (created as
    /// `{joint}_{body}_joint`).
    Offset(Vector<'w>),
}

impl<'w> From<Point<'w>> for Attachment<'w> {
    fn from(p: Point<'w>) -> Self {
        Attachment::Point(p)
    }
}
impl<'w> From<Vector<'w>> for Attachment<'w> {
    fn from(v: Vector<'w>) -> Self {
        Attachment::Offset(v)
    }
}

/// The arguments of a joint, set as SymPy's keyword arguments.
pub struct JointBuilder<'w> {
    kind: JointKind,
    name: String,
    parent: RigidBody<'w>,
    child: RigidBody<'w>,
    coordinate: Option<Expr>,
    speed: Option<Expr>,
    parent_point: Option<Attachment<'w>>,
    child_point: Option<Attachment<'w>>,
    parent_interframe: Option<Frame<'w>>,
    child_interframe: Option<Frame<'w>>,
    joint_axis: Option<Vector<'w>>,
}

/// A joint, once built: its coordinate and speed, attachment points and frames, axis and kinematic
/// differential equation.
#[derive(Clone, Debug)]
pub struct Joint<'w> {
    /// Name.
    pub name: String,
    /// Pin or prismatic.
    pub kind: JointKind,
    /// The generalized coordinate (default `q_{name}`).
    pub coordinate: Expr,
    /// The generalized speed (default `u_{name}`).
    pub speed: Expr,
    /// The attachment point on the parent.
    pub parent_point: Point<'w>,
    /// The attachment point on the child.
    pub child_point: Point<'w>,
    /// The frame fixed in the parent in which the joint axis is fixed.
    pub parent_interframe: Frame<'w>,
    /// The frame fixed in the child that the joint moves relative to the parent interframe.
    pub child_interframe: Frame<'w>,
    /// The joint axis (default `parent_interframe.x`).
    pub joint_axis: Vector<'w>,
    /// The parent body.
    pub parent: RigidBody<'w>,
    /// The child body.
    pub child: RigidBody<'w>,
    kde: Expr,
}

/// SymPy's `PinJoint(name, parent, child, ...)`.
pub struct PinJoint;

/// SymPy's `PrismaticJoint(name, parent, child, ...)`.
pub struct PrismaticJoint;

impl PinJoint {
    /// Starts a pin joint between two rigid bodies with its coordinate and speed, as SymPy's
    /// positional `PinJoint(name, parent, child, coordinates, speeds)`. Named `new` after SymPy's
    /// constructor, though it returns the builder.
    #[allow(clippy::new_ret_no_self)]
    pub fn new<'w>(
        name: &str,
        parent: &RigidBody<'w>,
        child: &RigidBody<'w>,
        coordinate: impl Into<Expr>,
        speed: impl Into<Expr>,
    ) -> JointBuilder<'w> {
        Self::builder(name, parent, child)
            .coordinates(coordinate)
            .speeds(speed)
    }

    /// Starts a pin joint between two rigid bodies.
    pub fn builder<'w>(
        name: &str,
        parent: &RigidBody<'w>,
        child: &RigidBody<'w>,
    ) -> JointBuilder<'w> {
        JointBuilder::new(JointKind::Pin, name, parent, child)
    }
}

impl PrismaticJoint {
    /// Starts a prismatic joint between two rigid bodies.
    pub fn builder<'w>(
        name: &str,
        parent: &RigidBody<'w>,
        child: &RigidBody<'w>,
    ) -> JointBuilder<'w> {
        JointBuilder::new(JointKind::Prismatic, name, parent, child)
    }
}

impl<'w> JointBuilder<'w> {
    fn new(kind: JointKind, name: &str, parent: &RigidBody<'w>, child: &RigidBody<'w>) -> Self {
        JointBuilder {
            kind,
            name: name.to_owned(),
            parent: parent.clone(),
            child: child.clone(),
            coordinate: None,
            speed: None,
            parent_point: None,
            child_point: None,
            parent_interframe: None,
            child_interframe: None,
            joint_axis: None,
        }
    }

    /// The generalized coordinate (a dynamic symbol).
    pub fn coordinates(mut self, q: impl Into<Expr>) -> Self {
        self.coordinate = Some(q.into());
        self
    }

    /// The generalized speed (a dynamic symbol).
    pub fn speeds(mut self, u: impl Into<Expr>) -> Self {
        self.speed = Some(u.into());
        self
    }

    /// The attachment on the parent (default its mass centre).
    pub fn parent_point(mut self, p: impl Into<Attachment<'w>>) -> Self {
        self.parent_point = Some(p.into());
        self
    }

    /// The attachment on the child (default its mass centre).
    pub fn child_point(mut self, p: impl Into<Attachment<'w>>) -> Self {
        self.child_point = Some(p.into());
        self
    }

    /// A frame fixed in the parent (default the parent's frame).
    pub fn parent_interframe(mut self, f: Frame<'w>) -> Self {
        self.parent_interframe = Some(f);
        self
    }

    /// A frame fixed in the child (default the child's frame).
    pub fn child_interframe(mut self, f: Frame<'w>) -> Self {
        self.child_interframe = Some(f);
        self
    }

    /// The joint axis, fixed in the parent interframe (default its `x̂`).
    pub fn joint_axis(mut self, axis: Vector<'w>) -> Self {
        self.joint_axis = Some(axis);
        self
    }

    /// Sets the kinematics as SymPy's joint does.
    pub fn build(self) -> Result<Joint<'w>> {
        let w = self.parent.frame.w;
        let a = w.arena();
        let parent_point = self.locate(&self.parent, self.parent_point.clone())?;
        let child_point = self.locate(&self.child, self.child_point.clone())?;
        let parent_interframe = self.interframe(&self.parent, self.parent_interframe)?;
        let child_interframe = self.interframe(&self.child, self.child_interframe)?;
        let q = self
            .coordinate
            .unwrap_or_else(|| a.dynamic(&format!("q_{}", self.name)));
        let u = self
            .speed
            .unwrap_or_else(|| a.dynamic(&format!("u_{}", self.name)));
        let joint_axis = match self.joint_axis {
            None => parent_interframe.x(),
            Some(ax) => {
                let d = ax.dt(parent_interframe)?;
                if !d.is_zero() {
                    return Err(MechError::AxisNotFixed {
                        frame: child_interframe.name(),
                        parent: parent_interframe.name(),
                        atom: d.to_string(),
                    });
                }
                ax
            }
        };
        let unit = joint_axis.normalize()?;
        let (pf, cf) = (self.parent.frame, self.child.frame);
        match self.kind {
            JointKind::Pin => {
                child_interframe.orient_axis(parent_interframe, joint_axis.clone(), q)?;
                child_interframe.set_ang_vel(parent_interframe, unit.scale(u));
                child_point.set_pos(parent_point, w.zero());
                parent_point.set_vel(pf, w.zero());
                child_point.set_vel(cf, w.zero());
                self.child.masscenter.v2pt_theory(parent_point, pf, cf)?;
            }
            JointKind::Prismatic => {
                child_interframe.orient_axis(parent_interframe, joint_axis.clone(), a.int(0))?;
                child_interframe.set_ang_vel(parent_interframe, w.zero());
                child_point.set_pos(parent_point, unit.scale(q));
                parent_point.set_vel(pf, w.zero());
                child_point.set_vel(cf, w.zero());
                child_point.set_vel(pf, unit.scale(u));
                self.child.masscenter.set_vel(pf, unit.scale(u));
            }
        }
        Ok(Joint {
            name: self.name,
            kind: self.kind,
            coordinate: q,
            speed: u,
            parent_point,
            child_point,
            parent_interframe,
            child_interframe,
            joint_axis,
            parent: self.parent.clone(),
            child: self.child.clone(),
            kde: a.sub(u, a.dt(q)),
        })
    }

    fn locate(&self, body: &RigidBody<'w>, at: Option<Attachment<'w>>) -> Result<Point<'w>> {
        let p = match at {
            None => return Ok(body.masscenter),
            Some(Attachment::Point(p)) => p,
            Some(Attachment::Offset(v)) => body
                .masscenter
                .locatenew(&format!("{}_{}_joint", self.name, body.name), v),
        };
        if !p.pos_from(body.masscenter)?.dt(body.frame)?.is_zero() {
            return Err(MechError::NotFixedInBody {
                what: format!("point `{}`", p.name()),
                body: body.name.clone(),
            });
        }
        Ok(p)
    }

    fn interframe(&self, body: &RigidBody<'w>, f: Option<Frame<'w>>) -> Result<Frame<'w>> {
        let Some(f) = f else {
            return Ok(body.frame);
        };
        if f != body.frame && !f.ang_vel_in(body.frame)?.is_zero() {
            return Err(MechError::NotFixedInBody {
                what: format!("frame `{}`", f.name()),
                body: body.name.clone(),
            });
        }
        Ok(f)
    }
}

impl<'w> Joint<'w> {
    /// The kinematic differential equation `u − q̇` (SymPy's `joint.kdes`).
    pub fn kdes(&self) -> Vec<Expr> {
        vec![self.kde]
    }

    /// The coordinates (one).
    pub fn coordinates(&self) -> Vec<Expr> {
        vec![self.coordinate]
    }

    /// The speeds (one).
    pub fn speeds(&self) -> Vec<Expr> {
        vec![self.speed]
    }
}
