//! The SymPy biomechanics tutorial ("Biomechanical Model Example") as a library model: an arm
//! pressing a lever, a biceps on a [`LinearPathway`] and a triceps on `ExtensorPathway`, a pathway
//! that wraps a circular arc around the elbow.
//!
//! `ExtensorPathway` is written purely against the public [`Pathway`] trait, exactly as a user
//! writes their own pathway (attachments, length, extension velocity, loads); it lives here so that
//! the tutorial example, its tests and the facade's end-to-end example share one implementation.
//! `cargo run -p sinew-bio --example extensor_pathway` prints the tutorial's numbers.

use crate::{
    Actuator, FirstOrderActivationDeGroote2016, LinearPathway, MusculotendonActuator,
    MusculotendonDeGroote2016, Pathway,
};
use sinew_mech::{ConstraintSolver, KanesMethod, Load, Matrix, Point, System, Vector, World};
use sinew_sym::Expr;

/// A pathway wrapping a circular arc of radius `r` around a pin joint (the tutorial's
/// `ExtensorPathway`): two straight segments of fixed length, tangent to the arc, and the arc,
/// whose angle grows with the joint coordinate. Valid for `coordinate ≥ 0`, with the joint point
/// and both attachments in the plane normal to the joint axis.
pub struct ExtensorPathway<'w> {
    origin: Point<'w>,
    insertion: Point<'w>,
    axis_point: Point<'w>,
    axis: Vector<'w>,
    parent_axis: Vector<'w>,
    child_axis: Vector<'w>,
    radius: Expr,
    coordinate: Expr,
    origin_distance: Expr,
    insertion_distance: Expr,
    origin_angle: Expr,
    insertion_angle: Expr,
    /// `(cos, sin)` of the origin angle, `(√(1 − x²), x)` for `x = r / origin_distance`.
    origin_cos_sin: (Expr, Expr),
    /// `(cos, sin)` of the insertion angle.
    insertion_cos_sin: (Expr, Expr),
}

/// `(cos asin x, sin asin x) = (√(1 − x²), x)`, as SymPy evaluates them on construction (the
/// tutorial writes `cos(asin(r/d))`): no trigonometric call on a constant angle.
fn cos_sin_of_asin(a: &sinew_sym::Arena, x: Expr) -> (Expr, Expr) {
    (a.sqrt(a.sub(a.int(1), a.powi(x, 2))), x)
}

impl<'w> ExtensorPathway<'w> {
    /// `origin` is fixed on the parent body, `insertion` on the child, `axis_point` is the joint,
    /// `axis` the joint axis, `parent_axis`/`child_axis` the directions (fixed in the parent/child)
    /// from the joint to the origin/insertion, `radius` the arc's radius and `coordinate` the joint
    /// angle (zero when the bodies align, positive about `axis`).
    #[allow(clippy::too_many_arguments)] // the tutorial's signature
    pub fn new(
        origin: Point<'w>,
        insertion: Point<'w>,
        axis_point: Point<'w>,
        axis: Vector<'w>,
        parent_axis: Vector<'w>,
        child_axis: Vector<'w>,
        radius: Expr,
        coordinate: Expr,
    ) -> crate::Result<Self> {
        let a = origin.world().arena();
        let origin_distance = axis_point.pos_from(origin)?.magnitude()?;
        let insertion_distance = axis_point.pos_from(insertion)?.magnitude()?;
        Ok(Self {
            origin,
            insertion,
            axis_point,
            axis: axis.normalize()?,
            parent_axis: parent_axis.normalize()?,
            child_axis: child_axis.normalize()?,
            radius,
            coordinate,
            origin_distance,
            insertion_distance,
            origin_angle: a.asin(a.div(radius, origin_distance)),
            insertion_angle: a.asin(a.div(radius, insertion_distance)),
            origin_cos_sin: cos_sin_of_asin(a, a.div(radius, origin_distance)),
            insertion_cos_sin: cos_sin_of_asin(a, a.div(radius, insertion_distance)),
        })
    }
}

impl<'w> Pathway<'w> for ExtensorPathway<'w> {
    fn attachments(&self) -> Vec<Point<'w>> {
        vec![self.origin, self.insertion]
    }

    /// The two fixed segments plus the arc `r·(origin angle + coordinate + insertion angle)`.
    fn length(&self) -> crate::Result<Expr> {
        let a = self.origin.world().arena();
        let angle = a.sum([self.origin_angle, self.coordinate, self.insertion_angle]);
        let arc = a.mul(self.radius, angle);
        let origin_segment = a.mul(self.origin_distance, self.origin_cos_sin.0);
        let insertion_segment = a.mul(self.insertion_distance, self.insertion_cos_sin.0);
        Ok(a.sum([origin_segment, arc, insertion_segment]))
    }

    /// Only the arc changes: `r·q̇`.
    fn extension_velocity(&self) -> crate::Result<Expr> {
        let a = self.origin.world().arena();
        Ok(a.mul(self.radius, a.dt(self.coordinate)))
    }

    /// Forces along the straight segments at the attachments, and their resultant on the joint.
    fn to_loads(&self, force: Expr) -> crate::Result<Vec<Load<'w>>> {
        let w = self.origin.world();
        let a = w.arena();
        let r = self.radius;
        let parent_tangency = w.point("Aw");
        let child_tangency = w.point("Bw");
        let (co, so) = self.origin_cos_sin;
        let (ci, si) = self.insertion_cos_sin;
        parent_tangency.set_pos(
            self.axis_point,
            -(self.parent_axis.cross(&self.axis)? * a.mul(r, co))
                + self.parent_axis.scale(a.mul(r, so)),
        );
        child_tangency.set_pos(
            self.axis_point,
            self.child_axis.cross(&self.axis)? * a.mul(r, ci) + self.child_axis.scale(a.mul(r, si)),
        );
        let on_parent = self
            .origin
            .pos_from(parent_tangency)?
            .normalize()?
            .scale(force);
        let on_child = self
            .insertion
            .pos_from(child_tangency)?
            .normalize()?
            .scale(force);
        Ok(vec![
            Load::force(self.origin, on_parent.clone()),
            Load::force(self.axis_point, -(on_parent + on_child.clone())),
            Load::force(self.insertion, on_child),
        ])
    }
}

/// The tutorial's model with its equations formed.
pub struct ArmModel<'w> {
    /// Kane's method after `kanes_equations` (1 independent speed, 3 dependent).
    pub kane: KanesMethod<'w>,
    /// The biceps on its linear pathway.
    pub biceps: MusculotendonActuator<LinearPathway<'w>>,
    /// The triceps on its extensor pathway.
    pub triceps: MusculotendonActuator<ExtensorPathway<'w>>,
    /// `[q1, q2, q3, q4]`.
    pub q: [Expr; 4],
    /// `[u1, u2, u3, u4]`.
    pub u: [Expr; 4],
    /// The parameters, in the tutorial's order.
    pub parameters: Vec<Expr>,
    /// The three holonomic constraints (hand on the lever).
    pub holonomic: Matrix<'w>,
}

/// The tutorial's two musculotendons on the arm's points: the biceps on a straight line from
/// `Cm` to `Dm`, the triceps wrapped around the elbow by [`ExtensorPathway`].
#[allow(clippy::type_complexity)]
fn muscles<'w>(
    w: &'w World,
    arm: &sinew_mech::models::ArmLever<'w>,
) -> crate::Result<(
    MusculotendonActuator<LinearPathway<'w>>,
    MusculotendonActuator<ExtensorPathway<'w>>,
)> {
    let a = w.arena();
    let [_, _, fb, fc, fd] = arm.frames;
    let p3 = arm.points[3];
    let [_, _, cm, dm, _] = arm.centres;
    let [q4] = [arm.q[3]];
    let r = arm.parameters[12];
    let biceps_activation = FirstOrderActivationDeGroote2016::with_defaults(a, "biceps")?;
    let biceps = MusculotendonDeGroote2016::with_defaults(a, "biceps", biceps_activation)?
        .on_pathway(LinearPathway::new(cm, dm))?;
    let triceps_pathway = ExtensorPathway::new(cm, dm, p3, fb.y(), -fc.z(), fd.z(), r, q4)?;
    let triceps_activation = FirstOrderActivationDeGroote2016::with_defaults(a, "triceps")?;
    let triceps = MusculotendonDeGroote2016::with_defaults(a, "triceps", triceps_activation)?
        .on_pathway(triceps_pathway)?;
    Ok((biceps, triceps))
}

/// The tutorial's parameters in its order: the 13 of the mechanics, then `F_M_max`, `l_M_opt`,
/// `l_T_slack` of the biceps and of the triceps.
fn tutorial_parameters(
    arm: &sinew_mech::models::ArmLever<'_>,
    b: &MusculotendonActuator<LinearPathway<'_>>,
    t: &MusculotendonActuator<ExtensorPathway<'_>>,
) -> Vec<Expr> {
    let k_b = *b.equations().constants();
    let k_t = *t.equations().constants();
    let mut parameters = arm.parameters.to_vec();
    parameters.extend([
        k_b.peak_isometric_force,
        k_b.optimal_fiber_length,
        k_b.tendon_slack_length,
        k_t.peak_isometric_force,
        k_t.optimal_fiber_length,
        k_t.tendon_slack_length,
    ]);
    parameters
}

/// Builds the tutorial's arm and lever, line for line, with Kane's method called directly.
pub fn arm_model(w: &World) -> crate::Result<ArmModel<'_>> {
    let arm = sinew_mech::models::arm_lever(w)?;
    let [q1, q2, q3, q4] = arm.q;
    let [u1, u2, u3, u4] = arm.u;
    let n = arm.frames[0];
    let (biceps, triceps) = muscles(w, &arm)?;
    let parameters = tutorial_parameters(&arm, &biceps, &triceps);
    let holonomic = arm.holonomic;
    let [lever, u_arm, l_arm] = arm.bodies;
    let [lever_resistance, grav_c, grav_d] = arm.loads;

    let mut loads = biceps.to_loads()?;
    loads.extend(triceps.to_loads()?);
    loads.extend([lever_resistance, grav_c, grav_d]);

    let mut kane = KanesMethod::builder(n, [q1], [u1])
        .kd_eqs(arm.kd_eqs)
        .q_dependent([q2, q3, q4])
        .configuration_constraints(&holonomic)
        .velocity_constraints(holonomic.dt())
        .u_dependent([u2, u3, u4])
        .constraint_solver(ConstraintSolver::Symbolic)
        .build()?;
    kane.kanes_equations(&[lever.into(), u_arm.into(), l_arm.into()], &loads)?;
    Ok(ArmModel {
        kane,
        biceps,
        triceps,
        q: [q1, q2, q3, q4],
        u: [u1, u2, u3, u4],
        parameters,
        holonomic,
    })
}

/// The tutorial's model as a [`System`]: the kinematics of [`sinew_mech::models::arm_lever`], the
/// two musculotendons as actuators (bringing `a_biceps`, `a_triceps`, `e_biceps`, `e_triceps` and
/// their outputs), the lever's spring-damper and gravity as loads, `q1`/`u1` independent.
pub struct ArmSystem<'w> {
    /// The system, ready for `form_eoms`.
    pub system: System<'w>,
    /// The parameters, in the tutorial's order (as [`PARAMETER_VALUES`]).
    pub parameters: Vec<Expr>,
}

/// Builds [`ArmSystem`] in `w`.
pub fn arm_system(w: &World) -> crate::Result<ArmSystem<'_>> {
    let arm = sinew_mech::models::arm_lever(w)?;
    let [q1, q2, q3, q4] = arm.q;
    let [u1, u2, u3, u4] = arm.u;
    let (biceps, triceps) = muscles(w, &arm)?;
    let parameters = tutorial_parameters(&arm, &biceps, &triceps);
    let [n, ..] = arm.frames;
    let [o, ..] = arm.points;
    let mut system = System::new(n, o);
    system
        .add_coordinates([q1])?
        .add_dependent_coordinates([q2, q3, q4])?
        .add_speeds([u1])?
        .add_dependent_speeds([u2, u3, u4])?
        .add_kdes(arm.kd_eqs)?
        .add_holonomic_constraints(arm.holonomic.into_vec())?
        .add_bodies(arm.bodies)?
        .add_loads(arm.loads)?
        .add_actuator(biceps)?
        .add_actuator(triceps)?;
    Ok(ArmSystem { system, parameters })
}

/// The tutorial's parameter values, in [`ArmModel::parameters`] order.
pub const PARAMETER_VALUES: [f64; 19] = [
    0.31,
    0.15,
    -0.31,
    0.2,
    0.3,
    0.3,
    1.0,
    2.3,
    1.7,
    9.81,
    5.0,
    0.5,
    0.03,
    500.0,
    0.6 * 0.3,
    0.55 * 0.3,
    500.0,
    0.6 * 0.3,
    0.65 * 0.3,
];
