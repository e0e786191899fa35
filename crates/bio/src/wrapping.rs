//! Wrapping surfaces (sphere, cylinder) and the pathway that follows a geodesic over one.
//!
//! Both attachment points must lie on the surface (as in SymPy; no tangent-line computation is
//! done). That is checked numerically with a relative tolerance on the radius
//! ([`DEFAULT_SURFACE_TOLERANCE`]), not with SymPy's exact symbolic equality, which rejects
//! floating-point points that are on the surface (SymPy bug B4).

use std::f64::consts::TAU;

use sinew_mech::{Frame, Load, Point, Vector};
use sinew_sym::{Cmp, Expr, SymError};

use crate::error::{BioError, Result};
use crate::pathway::Pathway;

/// Default relative tolerance of the on-surface check: a point is on the surface when its distance
/// from the centre (sphere) or the axis (cylinder) is within `tolerance·R` of the radius `R`.
/// Positions built from rounded trigonometric values are off by a few ulps (~1e-16 relative);
/// 1e-9 accepts any such rounding and still rejects a point misplaced by a micrometre on a metre.
pub const DEFAULT_SURFACE_TOLERANCE: f64 = 1e-9;

/// A surface a pathway can wrap over.
pub trait WrappingGeometry<'w> {
    /// The reference point (centre of a sphere, a point on a cylinder's axis). The reaction of a
    /// wrapped pathway is applied here.
    fn point(&self) -> Point<'w>;

    /// The length of the geodesic from `a` to `b` on the surface.
    fn geodesic_length(&self, a: Point<'w>, b: Point<'w>) -> Result<Expr>;

    /// The unit tangents of the geodesic at `a` and at `b`, each pointing along the geodesic
    /// towards the other end.
    fn geodesic_end_vectors(&self, a: Point<'w>, b: Point<'w>) -> Result<(Vector<'w>, Vector<'w>)>;

    /// Checks numerically (atoms valued by `value`) that `a` and `b` are on the surface within the
    /// geometry's tolerance and that their geodesic is well defined.
    fn validate(
        &self,
        a: Point<'w>,
        b: Point<'w>,
        value: &dyn Fn(Expr) -> Option<f64>,
    ) -> Result<()>;

    /// The frame the surface is fixed in, when the wrapped pathway must also apply the moment of
    /// its contact forces to it (see [`WrappingCylinder::fixed_in`]). `None` by default.
    fn frame(&self) -> Option<Frame<'w>> {
        None
    }
}

fn eval(a: &sinew_sym::Arena, e: &[Expr], value: &dyn Fn(Expr) -> Option<f64>) -> Result<Vec<f64>> {
    Ok(a.eval_many(e, value)?)
}

fn check_radius(
    p: Point<'_>,
    geometry: &str,
    distance: f64,
    radius: f64,
    tolerance: f64,
) -> Result<()> {
    if (distance - radius).abs() <= tolerance * radius.abs() {
        Ok(())
    } else {
        Err(BioError::PointNotOnSurface {
            point: p.name(),
            geometry: geometry.to_owned(),
            distance,
            radius,
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Sphere
// ---------------------------------------------------------------------------------------------

/// A sphere of radius `R` centred at `point` (SymPy's `WrappingSphere`). The geodesic is the minor
/// great-circle arc: `L = R·θ` with `θ = atan2(|r_A × r_B|, r_A·r_B)` (the same angle as SymPy's
/// `acos(â·b̂)`, better conditioned near 0 and π). Antipodal and coincident points have no unique
/// arc and are rejected by [`WrappingGeometry::validate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WrappingSphere<'w> {
    /// The radius.
    pub radius: Expr,
    /// The centre.
    pub point: Point<'w>,
    /// Relative tolerance of the on-surface check.
    pub tolerance: f64,
}

impl<'w> WrappingSphere<'w> {
    /// A sphere of `radius` centred at `point`, with the default tolerance.
    pub fn new(radius: Expr, point: Point<'w>) -> Self {
        Self {
            radius,
            point,
            tolerance: DEFAULT_SURFACE_TOLERANCE,
        }
    }
}

impl<'w> WrappingGeometry<'w> for WrappingSphere<'w> {
    fn point(&self) -> Point<'w> {
        self.point
    }

    fn geodesic_length(&self, a: Point<'w>, b: Point<'w>) -> Result<Expr> {
        let ar = self.point.world().arena();
        let ra = a.pos_from(self.point)?;
        let rb = b.pos_from(self.point)?;
        let sin_part = ra.cross(&rb)?.magnitude()?;
        let theta = ar.atan2(sin_part, ra.dot(&rb)?);
        Ok(ar.mul(self.radius, theta))
    }

    fn geodesic_end_vectors(&self, a: Point<'w>, b: Point<'w>) -> Result<(Vector<'w>, Vector<'w>)> {
        let ra = a.pos_from(self.point)?;
        let rb = b.pos_from(self.point)?;
        let ab = b.pos_from(a)?;
        let va = ra.cross(&ab)?.cross(&ra)?.normalize()?;
        let vb = rb.cross(&(-ab))?.cross(&rb)?.normalize()?;
        Ok((va, vb))
    }

    fn validate(
        &self,
        a: Point<'w>,
        b: Point<'w>,
        value: &dyn Fn(Expr) -> Option<f64>,
    ) -> Result<()> {
        let ar = self.point.world().arena();
        let ra = a.pos_from(self.point)?;
        let rb = b.pos_from(self.point)?;
        let exprs = [
            self.radius,
            ra.magnitude()?,
            rb.magnitude()?,
            ra.cross(&rb)?.magnitude()?,
            ra.dot(&rb)?,
        ];
        let v = eval(ar, &exprs, value)?;
        let (r, da, db, sin_part, cos_part) = (v[0], v[1], v[2], v[3], v[4]);
        check_radius(a, "sphere", da, r, self.tolerance)?;
        check_radius(b, "sphere", db, r, self.tolerance)?;
        if sin_part <= self.tolerance * r * r {
            let reason = if cos_part > 0.0 {
                "the points coincide"
            } else {
                "the points are antipodal: every great circle through them is a geodesic"
            };
            return Err(BioError::DegenerateGeodesic {
                a: a.name(),
                b: b.name(),
                geometry: "sphere".to_owned(),
                reason: reason.to_owned(),
            });
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------
// Cylinder
// ---------------------------------------------------------------------------------------------

/// An infinite circular cylinder of radius `R` about the axis through `point` along `axis`
/// (SymPy's `WrappingCylinder`). The geodesic is the helix turning in the **right-handed sense
/// about the axis** from A to B through `θ ∈ [0, 2π)` (flip the axis to go the other way):
/// `L = √(h² + (Rθ)²)` with `h` the axial rise. Numeric and symbolic angles agree (SymPy's
/// symbolic path gives `R|θ|` for negative angles instead).
#[derive(Clone, Debug, PartialEq)]
pub struct WrappingCylinder<'w> {
    /// The radius.
    pub radius: Expr,
    /// A point on the axis.
    pub point: Point<'w>,
    axis: Vector<'w>,
    frame: Option<Frame<'w>>,
    /// Relative tolerance of the on-surface check.
    pub tolerance: f64,
}

impl<'w> WrappingCylinder<'w> {
    /// A cylinder of `radius` about the axis through `point` along `axis` (normalised here).
    pub fn new(radius: impl Into<Expr>, point: Point<'w>, axis: Vector<'w>) -> Result<Self> {
        Ok(Self {
            radius: radius.into(),
            point,
            axis: axis.normalize()?,
            frame: None,
            tolerance: DEFAULT_SURFACE_TOLERANCE,
        })
    }

    /// Declares the frame the cylinder (its point and axis) is fixed in. A wrapped pathway then
    /// also applies to that frame the moment `F·(r_A × v̂_A + r_B × v̂_B)` of its contact forces about
    /// the axis point, which is non-zero for a helix; without it the loads are exact only while
    /// the cylinder does not rotate about an axis other than its own (fixed, or on a pin joint
    /// about its axis, the usual case). A sphere needs no such moment: its contact forces all pass
    /// through the centre.
    pub fn fixed_in(mut self, frame: Frame<'w>) -> Self {
        self.frame = Some(frame);
        self
    }

    /// The unit axis.
    pub fn axis(&self) -> &Vector<'w> {
        &self.axis
    }

    /// The component of `r` perpendicular to the axis.
    fn perpendicular(&self, r: &Vector<'w>) -> Result<Vector<'w>> {
        let along = r.dot(&self.axis)?;
        Ok(r.clone() - self.axis.scale(along))
    }

    /// `(θ ∈ [0, 2π), h)` from A to B.
    fn angle_and_rise(&self, a: Point<'w>, b: Point<'w>) -> Result<(Expr, Expr)> {
        let ar = self.point.world().arena();
        let pa = self.perpendicular(&a.pos_from(self.point)?)?;
        let pb = self.perpendicular(&b.pos_from(self.point)?)?;
        let sin_part = pa.cross(&pb)?.dot(&self.axis)?;
        let theta0 = ar.atan2(sin_part, pa.dot(&pb)?);
        let zero = ar.int(0);
        let wrapped = ar.add(theta0, ar.float(TAU));
        let theta = ar.select(Cmp::Lt, theta0, zero, wrapped, theta0);
        let h = b.pos_from(a)?.dot(&self.axis)?;
        Ok((theta, h))
    }
}

impl<'w> WrappingGeometry<'w> for WrappingCylinder<'w> {
    fn point(&self) -> Point<'w> {
        self.point
    }

    fn geodesic_length(&self, a: Point<'w>, b: Point<'w>) -> Result<Expr> {
        let ar = self.point.world().arena();
        let (theta, h) = self.angle_and_rise(a, b)?;
        let s = ar.mul(self.radius, theta);
        Ok(ar.sqrt(ar.add(ar.powi(h, 2), ar.powi(s, 2))))
    }

    fn geodesic_end_vectors(&self, a: Point<'w>, b: Point<'w>) -> Result<(Vector<'w>, Vector<'w>)> {
        let ar = self.point.world().arena();
        let (theta, h) = self.angle_and_rise(a, b)?;
        let s = ar.mul(self.radius, theta);
        let pa = self.perpendicular(&a.pos_from(self.point)?)?;
        let pb = self.perpendicular(&b.pos_from(self.point)?)?;
        let ta = self.axis.cross(&pa)?.normalize()?;
        let tb = -self.axis.cross(&pb)?.normalize()?;
        let va = (ta.scale(s) + self.axis.scale(h)).normalize()?;
        let vb = (tb.scale(s) - self.axis.scale(h)).normalize()?;
        Ok((va, vb))
    }

    fn validate(
        &self,
        a: Point<'w>,
        b: Point<'w>,
        value: &dyn Fn(Expr) -> Option<f64>,
    ) -> Result<()> {
        let ar = self.point.world().arena();
        let pa = self.perpendicular(&a.pos_from(self.point)?)?;
        let pb = self.perpendicular(&b.pos_from(self.point)?)?;
        let exprs = [
            self.radius,
            pa.magnitude()?,
            pb.magnitude()?,
            b.pos_from(a)?.magnitude()?,
        ];
        let v = eval(ar, &exprs, value)?;
        check_radius(a, "cylinder", v[1], v[0], self.tolerance)?;
        check_radius(b, "cylinder", v[2], v[0], self.tolerance)?;
        if v[3] <= self.tolerance * v[0].abs() {
            return Err(BioError::DegenerateGeodesic {
                a: a.name(),
                b: b.name(),
                geometry: "cylinder".to_owned(),
                reason: "the points coincide".to_owned(),
            });
        }
        Ok(())
    }

    fn frame(&self) -> Option<Frame<'w>> {
        self.frame
    }
}

// ---------------------------------------------------------------------------------------------
// The pathway
// ---------------------------------------------------------------------------------------------

/// A pathway along the geodesic from `a` to `b` over a [`WrappingGeometry`] (SymPy's
/// `WrappingPathway`).
///
/// Loads for a force `F` (positive = expansile, as every pathway here): `−F·v̂_A` on A, `−F·v̂_B` on
/// B and `+F·(v̂_A + v̂_B)` on the geometry's point (plus, for a cylinder declared
/// [`fixed_in`](WrappingCylinder::fixed_in) a frame, the moment of the contact forces on that
/// frame). With the geodesic's first variation `dL = −v̂_A·dr_A − v̂_B·dr_B + (v̂_A + v̂_B)·dr_O` these
/// give the generalised force `F·∂L̇/∂u`, the same sign convention as [`LinearPathway`](crate::LinearPathway).
///
/// **Difference from SymPy 1.14 (bug B3):** SymPy applies `+F·v̂_A`, `+F·v̂_B` and `−F(v̂_A + v̂_B)`,
/// i.e. generalised force `−F·∂L/∂q`, the opposite of its own `LinearPathway` and docstring: a
/// spring, damper or muscle on a SymPy `WrappingPathway` pushes where it should pull. To reproduce a
/// SymPy model's numbers, negate the force given to this pathway.
#[derive(Clone, Debug, PartialEq)]
pub struct WrappingPathway<'w, G> {
    /// The first attachment.
    pub origin: Point<'w>,
    /// The second attachment.
    pub insertion: Point<'w>,
    /// The surface.
    pub geometry: G,
}

impl<'w, G: WrappingGeometry<'w>> WrappingPathway<'w, G> {
    /// The pathway from `origin` to `insertion` over `geometry`. Points whose positions are numbers
    /// are checked now (on the surface within tolerance, geodesic well defined); points that move
    /// are checked by [`Self::validate`] at a numeric state.
    pub fn new(origin: Point<'w>, insertion: Point<'w>, geometry: G) -> Result<Self> {
        let p = Self {
            origin,
            insertion,
            geometry,
        };
        match p.validate(|_| None) {
            Ok(()) | Err(BioError::Sym(SymError::UnboundAtom { .. })) => Ok(p),
            Err(e) => Err(e),
        }
    }

    /// Checks the attachments at a numeric state (atoms valued by `value`).
    pub fn validate(&self, value: impl Fn(Expr) -> Option<f64>) -> Result<()> {
        self.geometry.validate(self.origin, self.insertion, &value)
    }
}

impl<'w, G: WrappingGeometry<'w>> Pathway<'w> for WrappingPathway<'w, G> {
    fn attachments(&self) -> Vec<Point<'w>> {
        vec![self.origin, self.insertion]
    }

    fn length(&self) -> Result<Expr> {
        self.geometry.geodesic_length(self.origin, self.insertion)
    }

    fn to_loads(&self, force: Expr) -> Result<Vec<Load<'w>>> {
        let (va, vb) = self
            .geometry
            .geodesic_end_vectors(self.origin, self.insertion)?;
        let o = self.geometry.point();
        let mut loads = vec![
            Load::force(self.origin, -va.scale(force)),
            Load::force(self.insertion, -vb.scale(force)),
            Load::force(o, (va.clone() + vb.clone()).scale(force)),
        ];
        if let Some(frame) = self.geometry.frame() {
            let ra = self.origin.pos_from(o)?;
            let rb = self.insertion.pos_from(o)?;
            let moment = ra.cross(&va)? + rb.cross(&vb)?;
            loads.push(Load::torque(frame, moment.scale(force)));
        }
        Ok(loads)
    }
}
