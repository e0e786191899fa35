//! The model context: the expression arena plus the registry of frames and points.

use std::cell::{Ref, RefCell, RefMut};

use sinew_sym::{Arena, Ex, Expr, FxHashMap};

use crate::frame::Frame;
use crate::names::parse_names;
use crate::point::Point;
use crate::rotation::Mat3;
use crate::vector::{Parts, Vector};

/// Index of a frame in its [`World`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) struct FrameId(pub(crate) u32);

/// Index of a point in its [`World`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) struct PointId(pub(crate) u32);

/// What is known about one frame.
#[derive(Default)]
pub(crate) struct FrameData {
    pub(crate) name: String,
    /// Orientation edges `(other, self.dcm(other))`, in insertion order.
    pub(crate) dcm: Vec<(FrameId, Mat3)>,
    /// Angular velocity edges `(other, ω of self in other)`.
    pub(crate) ang_vel: Vec<(FrameId, Parts)>,
    /// Angular accelerations set explicitly `(other, α of self in other)`.
    pub(crate) ang_acc: Vec<(FrameId, Parts)>,
}

/// What is known about one point.
#[derive(Default)]
pub(crate) struct PointData {
    pub(crate) name: String,
    /// Position edges `(other, position of self from other)`, in insertion order.
    pub(crate) pos: Vec<(PointId, Parts)>,
    /// Velocities `(frame, velocity of self in frame)`, set or derived.
    pub(crate) vel: Vec<(FrameId, Parts)>,
    /// Accelerations set explicitly `(frame, acceleration of self in frame)`.
    pub(crate) acc: Vec<(FrameId, Parts)>,
}

#[derive(Default)]
pub(crate) struct Tables {
    pub(crate) frames: Vec<FrameData>,
    pub(crate) points: Vec<PointData>,
    /// `a.dcm(b)` for pairs already composed along the tree; cleared whenever an orientation changes.
    pub(crate) dcm_cache: FxHashMap<(FrameId, FrameId), Mat3>,
}

/// The context of a mechanics model: it owns the expression [`Arena`] and every reference frame and
/// point created in it.
///
/// Frames and points are small `Copy` handles ([`Frame`], [`Point`]) borrowing the world, and every
/// method takes `&self`, so a model reads like SymPy's:
///
/// ```
/// use sinew_mech::World;
/// let w = World::new();
/// let [q1, u1] = w.dynamicsymbols("q1, u1");
/// let [l] = w.symbols("l");
/// let [n, a] = w.frames("N, A");
/// let [o, p] = w.points("O, P");
/// a.orient_axis(n, q1, n.z())?;
/// a.set_ang_vel(n, u1 * n.z());
/// p.set_pos(o, l * a.x());
/// o.set_vel(n, w.zero());
/// let v = p.v2pt_theory(o, n, a)?;
/// assert_eq!(v.to_string(), "u1(t)*l*A.y");
/// # Ok::<(), sinew_mech::MechError>(())
/// ```
#[derive(Default)]
pub struct World {
    arena: Arena,
    tables: RefCell<Tables>,
}

impl World {
    /// An empty world with a fresh arena.
    pub fn new() -> World {
        World::default()
    }

    /// An empty world building its expressions in `arena` (which may already hold expressions).
    pub fn with_arena(arena: Arena) -> World {
        World {
            arena,
            tables: RefCell::default(),
        }
    }

    /// The expression arena.
    pub fn arena(&self) -> &Arena {
        &self.arena
    }

    /// Gives the arena back, dropping the frames and points.
    pub fn into_arena(self) -> Arena {
        self.arena
    }

    pub(crate) fn tables(&self) -> Ref<'_, Tables> {
        self.tables.borrow()
    }

    pub(crate) fn tables_mut(&self) -> RefMut<'_, Tables> {
        self.tables.borrow_mut()
    }

    /// A new reference frame called `name` (SymPy's `ReferenceFrame(name)`), unrelated to any other
    /// until oriented.
    pub fn frame(&self, name: &str) -> Frame<'_> {
        let mut t = self.tables_mut();
        let id = FrameId(u32::try_from(t.frames.len()).expect("fewer than 2^32 frames"));
        t.frames.push(FrameData {
            name: name.to_owned(),
            ..FrameData::default()
        });
        Frame::from_id(self, id)
    }

    /// Several frames at once, as `sympy.symbols('N, A', cls=ReferenceFrame)`.
    ///
    /// # Panics
    /// If `names` does not hold exactly `K` names (see [`parse_names`]).
    pub fn frames<const K: usize>(&self, names: &str) -> [Frame<'_>; K] {
        let v: Vec<Frame<'_>> = parse_names(names).iter().map(|s| self.frame(s)).collect();
        exactly(v, names)
    }

    /// A new point called `name` (SymPy's `Point(name)`).
    pub fn point(&self, name: &str) -> Point<'_> {
        let mut t = self.tables_mut();
        let id = PointId(u32::try_from(t.points.len()).expect("fewer than 2^32 points"));
        t.points.push(PointData {
            name: name.to_owned(),
            ..PointData::default()
        });
        Point::from_id(self, id)
    }

    /// Several points at once, as `sympy.symbols('O, P', cls=Point)`.
    ///
    /// # Panics
    /// If `names` does not hold exactly `K` names.
    pub fn points<const K: usize>(&self, names: &str) -> [Point<'_>; K] {
        let v: Vec<Point<'_>> = parse_names(names).iter().map(|s| self.point(s)).collect();
        exactly(v, names)
    }

    /// Constant symbols, as `sympy.symbols('m, g')` (ranges like `l1:4` allowed).
    ///
    /// # Panics
    /// If `names` does not hold exactly `K` names.
    pub fn symbols<const K: usize>(&self, names: &str) -> [Expr; K] {
        exactly(self.symbols_vec(names), names)
    }

    /// Constant symbols, any number.
    pub fn symbols_vec(&self, names: &str) -> Vec<Expr> {
        parse_names(names)
            .iter()
            .map(|s| self.arena.symbol(s))
            .collect()
    }

    /// Functions of time, as `dynamicsymbols('q1, q2')`.
    ///
    /// # Panics
    /// If `names` does not hold exactly `K` names.
    pub fn dynamicsymbols<const K: usize>(&self, names: &str) -> [Expr; K] {
        exactly(self.dynamicsymbols_vec(names), names)
    }

    /// Functions of time, any number (`dynamicsymbols('q:5')`).
    pub fn dynamicsymbols_vec(&self, names: &str) -> Vec<Expr> {
        parse_names(names)
            .iter()
            .map(|s| self.arena.dynamic(s))
            .collect()
    }

    /// Constant symbols as operator handles (`-k * q1 - c * u1` needs no arena argument), as
    /// `sympy.symbols('k, c')`. An [`Ex`] goes wherever an API takes `impl Into<Expr>`.
    ///
    /// # Panics
    /// If `names` does not hold exactly `K` names.
    pub fn symbols_ex<const K: usize>(&self, names: &str) -> [Ex<'_>; K] {
        self.symbols::<K>(names).map(|e| self.arena.ex(e))
    }

    /// Functions of time as operator handles, as `dynamicsymbols('q1, u1')`.
    ///
    /// # Panics
    /// If `names` does not hold exactly `K` names.
    pub fn dynamicsymbols_ex<const K: usize>(&self, names: &str) -> [Ex<'_>; K] {
        self.dynamicsymbols::<K>(names).map(|e| self.arena.ex(e))
    }

    /// The time symbol `t` (SymPy's `dynamicsymbols._t`).
    pub fn t(&self) -> Expr {
        self.arena.time()
    }

    /// `d e / dt`, e.g. `w.dt(q1)` for `q1.diff()`.
    pub fn dt(&self, e: Expr) -> Expr {
        self.arena.dt(e)
    }

    /// Operator syntax for a scalar: `w.ex(u1) - w.ex(q1).dt()`.
    pub fn ex(&self, e: Expr) -> Ex<'_> {
        self.arena.ex(e)
    }

    /// The zero vector (SymPy's `Vector(0)`, or the `0` in `O.set_vel(N, 0)`).
    pub fn zero(&self) -> Vector<'_> {
        Vector::zero(self)
    }

    pub(crate) fn frame_name(&self, id: FrameId) -> String {
        self.tables().frames[id.0 as usize].name.clone()
    }

    pub(crate) fn point_name(&self, id: PointId) -> String {
        self.tables().points[id.0 as usize].name.clone()
    }

    /// Display form of an expression, as a `String`.
    pub(crate) fn show(&self, e: Expr) -> String {
        self.arena.display(e).to_string()
    }
}

fn exactly<T, const K: usize>(v: Vec<T>, names: &str) -> [T; K] {
    let got = v.len();
    v.try_into()
        .unwrap_or_else(|_| panic!("`{names}` holds {got} names, {K} expected"))
}
