//! Bodies: rigid bodies and particles, their inertia, momenta and kinetic energy (SymPy's
//! `RigidBody`, `Particle`, `Inertia`).

use sinew_sym::Expr;

use crate::dyadic::{Dyadic, inertia, inertia_of_point_mass};
use crate::error::Result;
use crate::frame::Frame;
use crate::point::Point;
use crate::vector::Vector;
use crate::world::World;

/// An inertia dyadic about a reference point (SymPy's `Inertia(dyadic, point)`).
#[derive(Clone, Debug)]
pub struct Inertia<'w> {
    /// The inertia dyadic.
    pub dyadic: Dyadic<'w>,
    /// The point it is taken about.
    pub point: Point<'w>,
}

impl<'w> Inertia<'w> {
    /// `dyadic` about `point`.
    pub fn new(dyadic: Dyadic<'w>, point: Point<'w>) -> Inertia<'w> {
        Inertia { dyadic, point }
    }
}

/// A rigid body: mass centre, body-fixed frame, mass and inertia (SymPy's `RigidBody`).
#[derive(Clone, Debug)]
pub struct RigidBody<'w> {
    /// Name, for messages.
    pub name: String,
    /// The mass centre.
    pub masscenter: Point<'w>,
    /// The frame fixed in the body.
    pub frame: Frame<'w>,
    /// The mass.
    pub mass: Expr,
    /// The inertia, about the mass centre or any other point fixed in the body.
    pub inertia: Inertia<'w>,
}

impl<'w> RigidBody<'w> {
    /// A rigid body with every property given.
    pub fn new(
        name: &str,
        masscenter: Point<'w>,
        frame: Frame<'w>,
        mass: impl Into<Expr>,
        inertia: Inertia<'w>,
    ) -> RigidBody<'w> {
        RigidBody {
            name: name.to_owned(),
            masscenter,
            frame,
            mass: mass.into(),
            inertia,
        }
    }

    /// A fixed ground body: `frame` and `masscenter` are the inertial frame and a point fixed in it
    /// (its velocity in `frame` is set to zero), with zero mass and inertia, so it brings no symbol
    /// into the equations. SymPy's idiom is `ground = RigidBody('ground')` followed by
    /// `System.from_newtonian(ground)`; pass it to [`System::from_newtonian`](crate::System::from_newtonian).
    pub fn ground(name: &str, masscenter: Point<'w>, frame: Frame<'w>) -> RigidBody<'w> {
        let a = frame.w.arena();
        let z = a.int(0);
        masscenter.set_vel(frame, frame.w.zero());
        RigidBody::new(
            name,
            masscenter,
            frame,
            z,
            Inertia::new(inertia(frame, z, z, z, z, z, z), masscenter),
        )
    }

    /// A rigid body with SymPy's defaults for everything: point `{name}_masscenter`, frame
    /// `{name}_frame`, mass `{name}_mass`, and inertia symbols `{name}_ixx`, `_iyy`, `_izz`, `_ixy`,
    /// `_iyz`, `_izx` about the mass centre (SymPy's `RigidBody(name)`).
    pub fn with_defaults(w: &'w World, name: &str) -> RigidBody<'w> {
        let a = w.arena();
        let masscenter = w.point(&format!("{name}_masscenter"));
        let frame = w.frame(&format!("{name}_frame"));
        let mass = a.symbol(&format!("{name}_mass"));
        let s = |k: &str| a.symbol(&format!("{name}_{k}"));
        let d = inertia(
            frame,
            s("ixx"),
            s("iyy"),
            s("izz"),
            s("ixy"),
            s("iyz"),
            s("izx"),
        );
        RigidBody::new(name, masscenter, frame, mass, Inertia::new(d, masscenter))
    }

    /// The body frame's unit vector `x̂` (SymPy's `body.x`).
    pub fn x(&self) -> Vector<'w> {
        self.frame.x()
    }

    /// The body frame's unit vector `ŷ`.
    pub fn y(&self) -> Vector<'w> {
        self.frame.y()
    }

    /// The body frame's unit vector `ẑ`.
    pub fn z(&self) -> Vector<'w> {
        self.frame.z()
    }

    /// The inertia about the mass centre: the given one, or, if it was given about another point
    /// `P`, `I_P − m[(r·r)U − r⊗r]` with `r = r_{G/P}` in the body frame.
    pub fn central_inertia(&self) -> Result<Dyadic<'w>> {
        if self.inertia.point == self.masscenter {
            return Ok(self.inertia.dyadic.clone());
        }
        let r = self.masscenter.pos_from(self.inertia.point)?;
        let shift = inertia_of_point_mass(self.mass, &r, self.frame)?;
        Ok(self.inertia.dyadic.clone() - shift)
    }

    /// The inertia about `point` by the parallel axis theorem, expressed in `frame`.
    pub fn parallel_axis(&self, point: Point<'w>, frame: Frame<'w>) -> Result<Dyadic<'w>> {
        let r = self.masscenter.pos_from(point)?;
        Ok(self.central_inertia()? + inertia_of_point_mass(self.mass, &r, frame)?)
    }

    /// `m v_G` in `frame`.
    pub fn linear_momentum(&self, frame: Frame<'w>) -> Result<Vector<'w>> {
        Ok(self.masscenter.vel(frame)?.scale(self.mass))
    }

    /// The angular momentum about `point` in `frame`: `I_G · ω + r_{G/point} × m v_G`.
    pub fn angular_momentum(&self, point: Point<'w>, frame: Frame<'w>) -> Result<Vector<'w>> {
        let omega = self.frame.ang_vel_in(frame)?;
        let r = self.masscenter.pos_from(point)?;
        let own = self.central_inertia()?.dot(&omega)?;
        Ok(own + r.cross(&self.linear_momentum(frame)?)?)
    }

    /// The kinetic energy in `frame`: `½ m v_G·v_G + ½ ω·I_G·ω`.
    pub fn kinetic_energy(&self, frame: Frame<'w>) -> Result<Expr> {
        let a = self.frame.w.arena();
        let v = self.masscenter.vel(frame)?;
        let omega = self.frame.ang_vel_in(frame)?;
        let iw = self.central_inertia()?.dot(&omega)?;
        let trans = a.mul(self.mass, v.dot(&v)?);
        let rot = omega.dot(&iw)?;
        Ok(a.mul(a.rational(1, 2)?, a.add(trans, rot)))
    }
}

/// A point mass (SymPy's `Particle`).
#[derive(Clone, Debug)]
pub struct Particle<'w> {
    /// Name, for messages.
    pub name: String,
    /// Where the mass is.
    pub point: Point<'w>,
    /// The mass.
    pub mass: Expr,
}

impl<'w> Particle<'w> {
    /// A particle of `mass` at `point`.
    pub fn new(name: &str, point: Point<'w>, mass: impl Into<Expr>) -> Particle<'w> {
        Particle {
            name: name.to_owned(),
            point,
            mass: mass.into(),
        }
    }

    /// `m v` in `frame`.
    pub fn linear_momentum(&self, frame: Frame<'w>) -> Result<Vector<'w>> {
        Ok(self.point.vel(frame)?.scale(self.mass))
    }

    /// `r_{self/point} × m v` in `frame`.
    pub fn angular_momentum(&self, point: Point<'w>, frame: Frame<'w>) -> Result<Vector<'w>> {
        self.point
            .pos_from(point)?
            .cross(&self.linear_momentum(frame)?)
    }

    /// `½ m v·v` in `frame`.
    pub fn kinetic_energy(&self, frame: Frame<'w>) -> Result<Expr> {
        let a = self.point.w.arena();
        let v = self.point.vel(frame)?;
        Ok(a.mul(a.rational(1, 2)?, a.mul(self.mass, v.dot(&v)?)))
    }

    /// The inertia of the particle about `point`, expressed in `frame`.
    pub fn parallel_axis(&self, point: Point<'w>, frame: Frame<'w>) -> Result<Dyadic<'w>> {
        inertia_of_point_mass(self.mass, &self.point.pos_from(point)?, frame)
    }
}

/// A body of a system: what [`KanesMethod::kanes_equations`](crate::KanesMethod::kanes_equations)
/// takes (SymPy's body list mixes `RigidBody` and `Particle`).
#[derive(Clone, Debug)]
pub enum Body<'w> {
    /// A rigid body.
    Rigid(RigidBody<'w>),
    /// A particle.
    Particle(Particle<'w>),
}

impl<'w> Body<'w> {
    /// The name.
    pub fn name(&self) -> &str {
        match self {
            Body::Rigid(b) => &b.name,
            Body::Particle(p) => &p.name,
        }
    }

    /// The mass.
    pub fn mass(&self) -> Expr {
        match self {
            Body::Rigid(b) => b.mass,
            Body::Particle(p) => p.mass,
        }
    }

    /// The mass centre (the particle's point).
    pub fn masscenter(&self) -> Point<'w> {
        match self {
            Body::Rigid(b) => b.masscenter,
            Body::Particle(p) => p.point,
        }
    }

    /// The kinetic energy in `frame`.
    pub fn kinetic_energy(&self, frame: Frame<'w>) -> Result<Expr> {
        match self {
            Body::Rigid(b) => b.kinetic_energy(frame),
            Body::Particle(p) => p.kinetic_energy(frame),
        }
    }
}

impl<'w> From<RigidBody<'w>> for Body<'w> {
    fn from(b: RigidBody<'w>) -> Self {
        Body::Rigid(b)
    }
}
impl<'w> From<&RigidBody<'w>> for Body<'w> {
    fn from(b: &RigidBody<'w>) -> Self {
        Body::Rigid(b.clone())
    }
}
impl<'w> From<Particle<'w>> for Body<'w> {
    fn from(p: Particle<'w>) -> Self {
        Body::Particle(p)
    }
}
impl<'w> From<&Particle<'w>> for Body<'w> {
    fn from(p: &Particle<'w>) -> Self {
        Body::Particle(p.clone())
    }
}

/// The kinetic energy of several bodies in `frame`.
pub fn kinetic_energy<'w>(frame: Frame<'w>, bodies: &[Body<'w>]) -> Result<Expr> {
    let a = frame.w.arena();
    let terms = bodies
        .iter()
        .map(|b| b.kinetic_energy(frame))
        .collect::<Result<Vec<_>>>()?;
    Ok(a.sum(terms))
}
