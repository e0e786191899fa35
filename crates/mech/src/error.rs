//! The crate's one error type.

use sinew_sym::SymError;
use thiserror::Error;

/// Everything that can go wrong while building a mechanics model or forming its equations.
///
/// Every variant names the frames, points, coordinates or speeds involved (by their display names),
/// so that a message points at the line of the model that caused it.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MechError {
    /// Two frames are not connected by any chain of orientations (`orient_*` calls).
    #[error("no orientation path between frames `{from}` and `{to}`")]
    NoOrientationPath {
        /// The frame asked about.
        from: String,
        /// The frame it was to be related to.
        to: String,
    },
    /// Orienting `frame` relative to `parent` would close a loop in the orientation tree (they are
    /// already related through other frames).
    #[error(
        "orienting `{frame}` relative to `{parent}` closes an orientation loop: they are already \
         related through {path}"
    )]
    OrientationLoop {
        /// The frame being oriented.
        frame: String,
        /// The parent it was to be oriented in.
        parent: String,
        /// The existing chain of frames between them, e.g. `A -> B -> N`.
        path: String,
    },
    /// A frame was oriented relative to itself.
    #[error("frame `{frame}` cannot be oriented relative to itself")]
    SelfOrientation {
        /// The frame.
        frame: String,
    },
    /// No chain of angular velocities (set explicitly or by an orientation) joins two frames.
    #[error("no angular velocity path between frames `{frame}` and `{other}`")]
    NoAngVelPath {
        /// The frame whose angular velocity was asked.
        frame: String,
        /// The frame it was asked in.
        other: String,
    },
    /// Two points are not connected by any chain of `set_pos` calls.
    #[error("no position path between points `{point}` and `{other}`")]
    NoPositionPath {
        /// The point asked about.
        point: String,
        /// The point its position was asked from.
        other: String,
    },
    /// The velocity of a point in a frame is neither set nor derivable: no point connected to it
    /// by positions has a velocity in that frame.
    #[error(
        "velocity of point `{point}` in frame `{frame}` is not set and no point connected to it by \
         positions has a velocity in `{frame}`"
    )]
    NoVelocity {
        /// The point.
        point: String,
        /// The frame.
        frame: String,
    },
    /// The axis given to `orient_axis` changes in time as seen from the parent frame.
    #[error(
        "the axis for orienting `{frame}` is not fixed in parent `{parent}`: it depends on `{atom}`"
    )]
    AxisNotFixed {
        /// The frame being oriented.
        frame: String,
        /// The parent.
        parent: String,
        /// A time-varying quantity the axis depends on.
        atom: String,
    },
    /// A joint's attachment point or interframe is not fixed in its body.
    #[error("{what} is not fixed in body `{body}`")]
    NotFixedInBody {
        /// The point or frame, e.g. "point `P`".
        what: String,
        /// The body's name.
        body: String,
    },
    /// `orient_axis` needs one vector (the axis) and one scalar (the angle).
    #[error("orient_axis of `{frame}` needs one axis vector and one scalar angle")]
    AxisAngleArguments {
        /// The frame being oriented.
        frame: String,
    },
    /// An orientation's rotation order is not one of the 12 valid ones.
    #[error(
        "`{order}` is not a valid rotation order (valid: 123, 231, 312, 132, 213, 321, 121, 131, 212, 232, 313, 323, or XYZ letters)"
    )]
    InvalidRotationOrder {
        /// The order given.
        order: String,
    },
    /// A matrix argument has the wrong shape.
    #[error("{what} must be {expected_rows}x{expected_cols}, got {rows}x{cols}")]
    Shape {
        /// What the matrix is.
        what: String,
        /// Rows expected.
        expected_rows: usize,
        /// Columns expected.
        expected_cols: usize,
        /// Rows given.
        rows: usize,
        /// Columns given.
        cols: usize,
    },
    /// Two lists that must have the same length do not.
    #[error("there must be as many {what} as {other}: got {got}, expected {expected}")]
    Count {
        /// The list that has the wrong length, e.g. `kinematic differential equations`.
        what: String,
        /// What it is counted against, e.g. `coordinates`.
        other: String,
        /// Its length.
        got: usize,
        /// The length required.
        expected: usize,
    },
    /// A generalized coordinate or speed is not a plain dynamic symbol `x(t)`.
    #[error("{what} `{expr}` must be a dynamic symbol such as q1(t)")]
    NotADynamicSymbol {
        /// `coordinate` or `speed`.
        what: String,
        /// Display form of the offending expression.
        expr: String,
    },
    /// The same dynamic symbol is used twice among the coordinates and speeds.
    #[error("`{name}` appears more than once among the coordinates and speeds")]
    Duplicate {
        /// Display form of the symbol.
        name: String,
    },
    /// Equations that must be linear in some quantities are not.
    #[error("the {what} are not linear in `{var}`")]
    NotLinear {
        /// Which equations, e.g. `kinematic differential equations`.
        what: String,
        /// The quantity they are nonlinear in.
        var: String,
    },
    /// The kinematic differential equations do not determine these coordinate derivatives
    /// (their coefficient matrix is singular).
    #[error(
        "the kinematic differential equations do not determine the derivatives of {coordinates:?}"
    )]
    SingularKinematics {
        /// Coordinates whose derivatives are left undetermined.
        coordinates: Vec<String>,
    },
    /// The velocity constraints do not determine these dependent speeds (`B_dep` is singular,
    /// structurally or at a random sample point).
    #[error("the velocity constraints do not determine the dependent speeds {speeds:?}")]
    UndeterminedSpeeds {
        /// Dependent speeds left undetermined.
        speeds: Vec<String>,
    },
    /// A body was given no mass centre velocity or angular velocity in the inertial frame.
    #[error("body `{body}`: {source}")]
    Body {
        /// The body's name.
        body: String,
        /// What failed.
        #[source]
        source: Box<MechError>,
    },
    /// The equations of motion were asked before `kanes_equations` formed them.
    #[error("call kanes_equations before asking for {what}")]
    NotFormed {
        /// What was asked.
        what: String,
    },
    /// SymPy's reduced form (with `B_dep⁻¹` eliminated symbolically) was asked although the method
    /// was built with [`ConstraintSolver::Numeric`](crate::ConstraintSolver::Numeric).
    #[error(
        "{what} needs the symbolic elimination of the dependent speeds, which this KanesMethod was \
         built without (ConstraintSolver::Numeric): use the augmented_* forms"
    )]
    EliminationSkipped {
        /// What was asked.
        what: String,
    },
    /// Something added to a [`System`](crate::System) is already in it (for equations and
    /// constraints: it, or its negative).
    #[error("{what} `{name}` is already in the system")]
    AlreadyInSystem {
        /// What was added, e.g. `coordinate`, `body`, `kinematic differential equation`.
        what: String,
        /// Its name or display form.
        name: String,
    },
    /// An expression added to a [`System`](crate::System) is zero.
    #[error("{what} number {index} of those added is zero")]
    ZeroExpression {
        /// What was added, e.g. `holonomic constraint`.
        what: String,
        /// Its position among those added in the call (0-based).
        index: usize,
    },
    /// A [`System`](crate::System) has no coordinates.
    #[error("the system has no coordinates: add joints or call add_coordinates")]
    NoCoordinates,
    /// An actuator's own dynamics do not have one row per state variable.
    #[error("actuator `{actuator}`: its {what} has {got} entries for {expected} state variables")]
    ActuatorShape {
        /// The actuator's name.
        actuator: String,
        /// `forcing` or `mass_matrix rows`.
        what: String,
        /// Entries given.
        got: usize,
        /// Its number of state variables.
        expected: usize,
    },
    /// An actuator defined in another crate failed.
    #[error("actuator `{actuator}`: {message}")]
    Actuator {
        /// The actuator's name.
        actuator: String,
        /// Its error, as printed.
        message: String,
    },
    /// Lagrange's method was asked for a system with constraints (they would add multipliers
    /// that the first-order model has no state for).
    #[error(
        "Lagrange's method cannot form this system's equations: it has {holonomic} holonomic and \
         {velocity} velocity constraints (use Kane's method)"
    )]
    LagrangeWithConstraints {
        /// Number of holonomic constraints.
        holonomic: usize,
        /// Number of velocity constraints.
        velocity: usize,
    },
    /// Lagrange's method needs every speed to be its coordinate's derivative.
    #[error(
        "Lagrange's method needs u = q': speed `{speed}` is not the derivative of coordinate `{coordinate}` by the kinematic differential equations"
    )]
    SpeedNotCoordinateRate {
        /// The speed.
        speed: String,
        /// The coordinate at the same position.
        coordinate: String,
    },
    /// [`System::validate`](crate::System::validate) found problems; all of them are listed.
    #[error("the system is not valid ({} problem(s)): {}", .problems.len(), join(.problems))]
    InvalidSystem {
        /// Every problem found.
        problems: Vec<MechError>,
    },
    /// A derivative of a coordinate (or another time derivative) is left in a formed equation
    /// after the kinematic differential equations were substituted.
    #[error(
        "`{derivative}` remains in {field} after substituting the kinematic differential \
         equations: write it in the coordinates and speeds"
    )]
    UnsubstitutedDerivative {
        /// Where, e.g. `forcing[9]` or `outputs[F_T_biceps]`.
        field: String,
        /// The derivative, e.g. `Derivative(q4(t), (t, 2))`.
        derivative: String,
    },
    /// An error from the symbolic core.
    #[error(transparent)]
    Sym(#[from] SymError),
}

fn join(problems: &[MechError]) -> String {
    problems
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join("; ")
}

/// Result alias for the crate.
pub type Result<T> = std::result::Result<T, MechError>;
