//! Pathways: the path along which a force actuator (a spring, a damper, a musculotendon) acts.
//!
//! A pathway provides its length `L(q)`, its extension velocity `dL/dt`, and the loads that a
//! force of a given magnitude along it applies to the bodies. **Sign convention (SymPy's):** a
//! positive force is *expansile*, it pushes the attachments apart; a tension is a negative force.
//! Every pathway here then has the generalised force `Q_j = F·∂L̇/∂u_j` — the virtual-work
//! identity a pathway must satisfy, and what the tests check for each.
//!
//! Write your own by implementing [`Pathway`] (the tutorial's `ExtensorPathway` is implemented in
//! `examples/extensor_pathway.rs` and in the tests).

use sinew_mech::{Load, Point, Vector};
use sinew_sym::Expr;

use crate::error::{BioError, Result};

/// A path between attachment points along which a scalar force acts.
///
/// Implementations must be consistent: `to_loads(F)` must do virtual power `F·L̇` (the generalised
/// force of the loads is `F·∂L̇/∂u`), with `F > 0` pushing the attachments apart.
pub trait Pathway<'w> {
    /// The attachment points, in order (at least one).
    fn attachments(&self) -> Vec<Point<'w>>;

    /// The length `L`, an expression of the coordinates.
    fn length(&self) -> Result<Expr>;

    /// The extension velocity `L̇`. The default is the total time derivative of
    /// [`Pathway::length`] (in terms of the coordinates' derivatives `q̇`, as SymPy's
    /// `length.diff(t)`; Kane's method substitutes `q̇ → u`).
    fn extension_velocity(&self) -> Result<Expr> {
        let w = self.attachments()[0].world();
        Ok(w.dt(self.length()?))
    }

    /// The loads a force of magnitude `force` along the pathway applies (positive = expansile).
    fn to_loads(&self, force: Expr) -> Result<Vec<Load<'w>>>;
}

impl<'w, P: Pathway<'w> + ?Sized> Pathway<'w> for &P {
    fn attachments(&self) -> Vec<Point<'w>> {
        (**self).attachments()
    }
    fn length(&self) -> Result<Expr> {
        (**self).length()
    }
    fn extension_velocity(&self) -> Result<Expr> {
        (**self).extension_velocity()
    }
    fn to_loads(&self, force: Expr) -> Result<Vec<Load<'w>>> {
        (**self).to_loads(force)
    }
}

impl<'w, P: Pathway<'w> + ?Sized> Pathway<'w> for Box<P> {
    fn attachments(&self) -> Vec<Point<'w>> {
        (**self).attachments()
    }
    fn length(&self) -> Result<Expr> {
        (**self).length()
    }
    fn extension_velocity(&self) -> Result<Expr> {
        (**self).extension_velocity()
    }
    fn to_loads(&self, force: Expr) -> Result<Vec<Load<'w>>> {
        (**self).to_loads(force)
    }
}

/// The pair of loads `−F·r̂` on `from` and `+F·r̂` on `to` of one straight segment, `r̂` the unit
/// vector from `from` to `to`.
fn segment_loads<'w>(from: Point<'w>, to: Point<'w>, force: Expr) -> Result<[Load<'w>; 2]> {
    let a = from.world().arena();
    let r: Vector<'w> = to.pos_from(from)?;
    let f_over_l = a.div(force, r.magnitude()?);
    let on_to = r.scale(f_over_l);
    Ok([Load::force(from, -on_to.clone()), Load::force(to, on_to)])
}

/// A straight line between two points (SymPy's `LinearPathway`): `L = |r_B − r_A|`, loads
/// `−F·r̂` on A and `+F·r̂` on B.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LinearPathway<'w> {
    /// The first attachment (origin).
    pub origin: Point<'w>,
    /// The second attachment (insertion).
    pub insertion: Point<'w>,
}

impl<'w> LinearPathway<'w> {
    /// The straight pathway from `origin` to `insertion`.
    pub fn new(origin: Point<'w>, insertion: Point<'w>) -> Self {
        Self { origin, insertion }
    }
}

impl<'w> Pathway<'w> for LinearPathway<'w> {
    fn attachments(&self) -> Vec<Point<'w>> {
        vec![self.origin, self.insertion]
    }

    fn length(&self) -> Result<Expr> {
        Ok(self.insertion.pos_from(self.origin)?.magnitude()?)
    }

    fn to_loads(&self, force: Expr) -> Result<Vec<Load<'w>>> {
        Ok(segment_loads(self.origin, self.insertion, force)?.to_vec())
    }
}

/// Straight segments through fixed via points (SymPy's `ObstacleSetPathway`):
/// `L = Σ |P_{i+1} − P_i|`; each segment applies its own pair of loads, so an interior point
/// receives the resultant of its two segments.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ObstacleSetPathway<'w> {
    points: Vec<Point<'w>>,
}

impl<'w> ObstacleSetPathway<'w> {
    /// The pathway through `points` in order; at least two.
    pub fn new(points: impl IntoIterator<Item = Point<'w>>) -> Result<Self> {
        let points: Vec<Point<'w>> = points.into_iter().collect();
        if points.len() < 2 {
            return Err(BioError::TooFewAttachments {
                what: "ObstacleSetPathway".to_owned(),
                min: 2,
                got: points.len(),
            });
        }
        Ok(Self { points })
    }
}

impl<'w> Pathway<'w> for ObstacleSetPathway<'w> {
    fn attachments(&self) -> Vec<Point<'w>> {
        self.points.clone()
    }

    fn length(&self) -> Result<Expr> {
        let a = self.points[0].world().arena();
        let mut terms = Vec::with_capacity(self.points.len() - 1);
        for pair in self.points.windows(2) {
            terms.push(pair[1].pos_from(pair[0])?.magnitude()?);
        }
        Ok(a.sum(terms))
    }

    fn to_loads(&self, force: Expr) -> Result<Vec<Load<'w>>> {
        let mut loads = Vec::with_capacity(2 * (self.points.len() - 1));
        for pair in self.points.windows(2) {
            loads.extend(segment_loads(pair[0], pair[1], force)?);
        }
        Ok(loads)
    }
}
