//! Loads: forces on points and torques on frames (SymPy's `Force`, `Torque`, `gravity`).

use crate::body::{Body, Particle, RigidBody};
use crate::frame::Frame;
use crate::point::Point;
use crate::vector::Vector;

/// A load on a system: a force applied at a point, or a torque applied to a frame.
#[derive(Clone, Debug)]
pub enum Load<'w> {
    /// A force (SymPy's `Force(point, vector)`).
    Force {
        /// The point of application.
        point: Point<'w>,
        /// The force.
        vector: Vector<'w>,
    },
    /// A torque (SymPy's `Torque(frame, vector)`).
    Torque {
        /// The frame it acts on.
        frame: Frame<'w>,
        /// The torque.
        vector: Vector<'w>,
    },
}

/// What a force can be applied to: a point, or a body (its mass centre), as in SymPy's
/// `Force(u_arm, m*g*N.z)`.
pub trait ForceTarget<'w> {
    /// The point of application.
    fn force_point(&self) -> Point<'w>;
}

impl<'w> ForceTarget<'w> for Point<'w> {
    fn force_point(&self) -> Point<'w> {
        *self
    }
}
impl<'w> ForceTarget<'w> for RigidBody<'w> {
    fn force_point(&self) -> Point<'w> {
        self.masscenter
    }
}
impl<'w> ForceTarget<'w> for Particle<'w> {
    fn force_point(&self) -> Point<'w> {
        self.point
    }
}
impl<'w> ForceTarget<'w> for Body<'w> {
    fn force_point(&self) -> Point<'w> {
        self.masscenter()
    }
}
impl<'w, T: ForceTarget<'w>> ForceTarget<'w> for &T {
    fn force_point(&self) -> Point<'w> {
        (*self).force_point()
    }
}

/// What a torque can be applied to: a frame, or a rigid body (its frame), as in SymPy's `Torque`.
pub trait TorqueTarget<'w> {
    /// The frame acted on.
    fn torque_frame(&self) -> Frame<'w>;
}

impl<'w> TorqueTarget<'w> for Frame<'w> {
    fn torque_frame(&self) -> Frame<'w> {
        *self
    }
}
impl<'w> TorqueTarget<'w> for RigidBody<'w> {
    fn torque_frame(&self) -> Frame<'w> {
        self.frame
    }
}
impl<'w, T: TorqueTarget<'w>> TorqueTarget<'w> for &T {
    fn torque_frame(&self) -> Frame<'w> {
        (*self).torque_frame()
    }
}

impl<'w> Load<'w> {
    /// A force applied at a point or at a body's mass centre.
    pub fn force(target: impl ForceTarget<'w>, vector: Vector<'w>) -> Load<'w> {
        Load::Force {
            point: target.force_point(),
            vector,
        }
    }

    /// A torque applied to a frame or to a rigid body's frame.
    pub fn torque(target: impl TorqueTarget<'w>, vector: Vector<'w>) -> Load<'w> {
        Load::Torque {
            frame: target.torque_frame(),
            vector,
        }
    }

    /// The force or torque vector.
    pub fn vector(&self) -> &Vector<'w> {
        match self {
            Load::Force { vector, .. } | Load::Torque { vector, .. } => vector,
        }
    }
}

/// The weight of every body in a uniform field: `Force(masscenter, m·acc)` per body (SymPy's
/// `gravity(acc, *bodies)`; `acc` is the gravitational acceleration, e.g. `-g * n.y()`).
pub fn gravity<'w>(acc: &Vector<'w>, bodies: &[Body<'w>]) -> Vec<Load<'w>> {
    bodies
        .iter()
        .map(|b| Load::force(b.masscenter(), acc.scale(b.mass())))
        .collect()
}
