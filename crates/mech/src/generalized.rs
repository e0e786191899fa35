//! The generalized active and inertia forces of Kane's method, unreduced: `Fr`, and `Fr*` as
//! `−(MM u̇ + nonMM)`, from the bodies' and loads' kinematics (SymPy's `KanesMethod._form_fr` and
//! `_form_frstar`, before the reduction by `A_rs`).
//!
//! The partial velocities stay in the frames they were built in (a link's partial velocity is
//! usually one part in that link's frame, so `∂v_j·∂v_j` is exactly `l²`), accelerations and loads
//! in theirs. A rigid body's angular quantities (`ω`, `α`, `∂ω/∂u`, the inertia torque) are taken
//! in its own frame, where the inertia dyadic is constant. Each other dot product is taken in the
//! frame, among those of its vectors' parts, that needs the fewest rotations (ties: the one
//! farthest from the inertial frame), unless that is more than [`MAX_DOT_ROTATIONS`]: then in the
//! inertial frame, where each frame's rotation is built once (a chain). Dot products are memoised per pair of distinct vectors, and equal products recurring
//! across bodies (a chain's `∂v/∂u_j` is the same vector for every body beyond link `j`) have their
//! coefficients summed first: `MM_jk = Σ_d (Σ m)·d`. The work and the DAG then grow as
//! (bodies × speeds) rather than (bodies × speeds²).

use sinew_sym::{Arena, Expr, FxHashMap};

use crate::body::Body;
use crate::dyadic::Dyadic;
use crate::error::{MechError, Result};
use crate::frame::Frame;
use crate::loads::Load;
use crate::rotation::dot3;
use crate::vector::{Parts, Vector};
use crate::world::{FrameId, World};

/// `Fr` (`o`), `MM` (`o × o`, row-major) and `nonMM` (`o`), unreduced.
pub(crate) struct Unreduced {
    pub(crate) fr: Vec<Expr>,
    pub(crate) mm: Vec<Expr>,
    pub(crate) nonmm: Vec<Expr>,
}

/// One body's kinematics, as Kane's method needs it.
struct BodyTerms<'w> {
    mass: Expr,
    /// Central inertia (rigid bodies only).
    inertia: Option<Dyadic<'w>>,
    inertia_dt: Option<Dyadic<'w>>,
    vel: Vector<'w>,
    acc: Vector<'w>,
    /// The body's own frame, where its angular quantities are expressed (rigid bodies only).
    frame: Option<Frame<'w>>,
    omega: Option<Vector<'w>>,
    alpha: Option<Vector<'w>>,
}

/// Forms the unreduced generalized forces in the inertial `n_frame` for the `speeds`. `s1` maps
/// `q̇` to the kinematic solution (applied to velocities and loads); `s2` also maps `q̈` and sets
/// `u̇ = 0` (applied to the acceleration terms, whose `u̇` part the partial velocities carry).
pub(crate) fn generalized_forces<'w>(
    n_frame: Frame<'w>,
    speeds: &[Expr],
    s1: &FxHashMap<Expr, Expr>,
    s2: &FxHashMap<Expr, Expr>,
    bodies: &[Body<'w>],
    loads: &[Load<'w>],
) -> Result<Unreduced> {
    let a = n_frame.w.arena();
    let o = speeds.len();
    // Kinematics of every body and load, raw.
    let mut terms: Vec<BodyTerms<'w>> = Vec::with_capacity(bodies.len());
    for body in bodies {
        let wrap = |e: MechError| MechError::Body {
            body: body.name().to_owned(),
            source: Box::new(e),
        };
        let t = match body {
            Body::Rigid(rb) => {
                let i = rb.central_inertia().map_err(wrap)?;
                BodyTerms {
                    mass: rb.mass,
                    inertia_dt: Some(i.dt(rb.frame).map_err(wrap)?),
                    inertia: Some(i),
                    vel: rb.masscenter.vel(n_frame).map_err(wrap)?,
                    acc: rb.masscenter.acc(n_frame).map_err(wrap)?,
                    frame: Some(rb.frame),
                    omega: Some(
                        in_frame(rb.frame.ang_vel_in(n_frame).map_err(wrap)?, rb.frame)
                            .map_err(wrap)?,
                    ),
                    alpha: Some(rb.frame.ang_acc_in(n_frame).map_err(wrap)?),
                }
            }
            Body::Particle(pa) => BodyTerms {
                mass: pa.mass,
                inertia: None,
                inertia_dt: None,
                vel: pa.point.vel(n_frame).map_err(wrap)?,
                acc: pa.point.acc(n_frame).map_err(wrap)?,
                frame: None,
                omega: None,
                alpha: None,
            },
        };
        terms.push(t);
    }
    let mut load_vel = Vec::with_capacity(loads.len());
    let mut load_vec = Vec::with_capacity(loads.len());
    for l in loads {
        match l {
            Load::Force { point, vector } => {
                load_vel.push(point.vel(n_frame)?);
                load_vec.push(vector.clone());
            }
            Load::Torque { frame, vector } => {
                load_vel.push(frame.ang_vel_in(n_frame)?);
                load_vec.push(vector.clone());
            }
        }
    }

    // Velocities (S1) in one batch.
    let mut vel_vecs: Vec<Vector<'w>> = Vec::new();
    for t in &terms {
        vel_vecs.push(t.vel.clone());
        if let Some(w) = &t.omega {
            vel_vecs.push(w.clone());
        }
    }
    let n_body_vel = vel_vecs.len();
    vel_vecs.extend(load_vel);
    let vel_vecs = subs_vectors(&vel_vecs, s1);
    let load_vec = subs_vectors(&load_vec, s1);

    // Partial velocities: one derivative walk per speed over every velocity.
    let flat: Vec<Expr> = vel_vecs.iter().flat_map(|v| v.component_exprs()).collect();
    let mut partials: Vec<Vec<Vector<'w>>> = vec![Vec::with_capacity(o); vel_vecs.len()];
    for &uj in speeds {
        let d = a.diff_many(&flat, uj)?;
        let mut off = 0;
        for (k, v) in vel_vecs.iter().enumerate() {
            let len = 3 * v.parts.len();
            partials[k].push(v.with_components(&d[off..off + len]));
            off += len;
        }
    }

    let mut dots = DotMemo::new(n_frame);
    // Fr.
    let mut fr_terms: Vec<Vec<Expr>> = vec![Vec::new(); o];
    for (k, f) in load_vec.iter().enumerate() {
        let f_id = dots.id(f);
        let pv = &partials[n_body_vel + k];
        let pv_id = dots.ids(pv);
        for j in 0..o {
            if !pv[j].is_zero() && !f.is_zero() {
                fr_terms[j].push(dots.dot((&pv[j], pv_id[j]), (f, f_id))?);
            }
        }
    }
    let fr: Vec<Expr> = fr_terms.into_iter().map(|t| a.sum(t)).collect();

    // Fr*: MM (upper triangle, mirrored: the inertia dyadic is symmetric) and nonMM.
    // MM entries as (coefficient, dot product) pairs; equal dot products recur across bodies
    // (a chain's ∂v/∂u_j is the same vector for every body beyond link j), so they are
    // memoised and their coefficients summed: Σ_d (Σ m)·d.
    let mut mm_terms: Vec<Vec<(Expr, Expr)>> = vec![Vec::new(); o * o];
    let mut nonmm_terms: Vec<Vec<Expr>> = vec![Vec::new(); o];
    let mut k = 0;
    for t in &terms {
        let v = &vel_vecs[k];
        let pv = &partials[k];
        let pv_id = dots.ids(pv);
        k += 1;
        let acc = t.acc.subs(s2);
        let mdot = a.subs(a.dt(t.mass), s2);
        let force = v.scale(mdot) + acc.scale(t.mass);
        let force_id = dots.id(&force);
        for j in 0..o {
            if pv[j].is_zero() {
                continue;
            }
            for kk in j..o {
                if !pv[kk].is_zero() {
                    mm_terms[j * o + kk]
                        .push((t.mass, dots.dot((&pv[j], pv_id[j]), (&pv[kk], pv_id[kk]))?));
                }
            }
            if !force.is_zero() {
                nonmm_terms[j].push(dots.dot((&force, force_id), (&pv[j], pv_id[j]))?);
            }
        }
        if let (Some(frame), Some(_), Some(alpha), Some(inertia), Some(inertia_dt)) =
            (t.frame, &t.omega, &t.alpha, &t.inertia, &t.inertia_dt)
        {
            let w = &vel_vecs[k];
            let pw = &partials[k];
            let pw_id = dots.ids(pw);
            k += 1;
            // ω, α, ∂ω/∂u and the torque all in the body's frame, where the inertia dyadic is
            // constant and `I·x` is a 3×3 product.
            let alpha = in_frame(alpha.subs(s2), frame)?;
            let idt = inertia_dt.dot(w)?.subs(s2);
            let iw = inertia.dot(w)?;
            let torque = in_frame(idt + inertia.dot(&alpha)? + w.cross(&iw)?, frame)?;
            let ipw: Vec<Vector<'w>> = pw
                .iter()
                .map(|x| {
                    if x.is_zero() {
                        Ok(x.clone())
                    } else {
                        inertia.dot(x)
                    }
                })
                .collect::<Result<_>>()?;
            let ipw_id = dots.ids(&ipw);
            let torque_id = dots.id(&torque);
            for j in 0..o {
                if pw[j].is_zero() {
                    continue;
                }
                for kk in j..o {
                    if !pw[kk].is_zero() {
                        let d = dots.dot((&ipw[j], ipw_id[j]), (&pw[kk], pw_id[kk]))?;
                        mm_terms[j * o + kk].push((a.int(1), d));
                    }
                }
                if !torque.is_zero() {
                    nonmm_terms[j].push(dots.dot((&torque, torque_id), (&pw[j], pw_id[j]))?);
                }
            }
        }
    }
    let mut mm = vec![a.int(0); o * o];
    for j in 0..o {
        for kk in j..o {
            let s = grouped_sum(a, std::mem::take(&mut mm_terms[j * o + kk]));
            mm[j * o + kk] = s;
            mm[kk * o + j] = s;
        }
    }
    let nonmm: Vec<Expr> = nonmm_terms.into_iter().map(|t| a.sum(t)).collect();
    // SymPy substitutes q̈ and q̇ in MM and nonMM once more (a no-op unless masses or inertias
    // depend on q̇), then sets u̇ = 0 in nonMM.
    let mm = a.subs_many(&mm, s2);
    let nonmm = a.subs_many(&nonmm, s2);
    Ok(Unreduced { fr, mm, nonmm })
}

/// The vector expressed in `frame` when the frames are connected (so dot products are three
/// products), else unchanged.
fn in_frame<'w>(v: Vector<'w>, frame: Frame<'w>) -> Result<Vector<'w>> {
    match v.express(frame) {
        Ok(e) => Ok(e),
        Err(MechError::NoOrientationPath { .. }) => Ok(v),
        Err(e) => Err(e),
    }
}

/// The most rotations (summed over the parts of both vectors) a dot product is taken with in a
/// frame among its parts' frames; beyond, it is taken in the inertial frame. Measured: 2 gives the
/// tutorial's `(M, F)` kernel 505 operations (556 with every such product in the inertial frame)
/// and keeps the 25-link chain at 4,911 IR operations (4,818 all inertial; 11,421 without a cut).
const MAX_DOT_ROTATIONS: usize = 2;

/// Memoised dot products of vectors: each distinct vector (by its parts) gets an id once, and
/// products are memoised by id pair. Two vectors in one and the same frame are multiplied there
/// (so a link's `∂v·∂v` is exactly `l²`); others in the frame, among those of their parts, that is
/// nearest to all their parts in the orientation tree (fewest rotations to apply; on ties the one
/// farthest from the inertial frame), their components there computed once per vector and frame. A body's angular quantities, all in its own frame,
/// then meet there, and a point's velocity and acceleration in the frames of the links that carry
/// it, rather than both being rotated into the inertial frame.
struct DotMemo<'w> {
    w: &'w World,
    root: FrameId,
    ids: FxHashMap<Parts, u32>,
    comps: FxHashMap<(u32, FrameId), [Expr; 3]>,
    dist: FxHashMap<(FrameId, FrameId), Option<usize>>,
    memo: FxHashMap<(u32, u32), Expr>,
}

impl<'w> DotMemo<'w> {
    fn new(frame: Frame<'w>) -> DotMemo<'w> {
        DotMemo {
            w: frame.w,
            root: frame.id,
            ids: FxHashMap::default(),
            comps: FxHashMap::default(),
            dist: FxHashMap::default(),
            memo: FxHashMap::default(),
        }
    }

    fn id(&mut self, v: &Vector<'w>) -> u32 {
        match self.ids.get(&v.parts) {
            Some(&id) => id,
            None => {
                let id = self.ids.len() as u32;
                self.ids.insert(v.parts.clone(), id);
                id
            }
        }
    }

    fn ids(&mut self, vs: &[Vector<'w>]) -> Vec<u32> {
        vs.iter().map(|v| self.id(v)).collect()
    }

    /// The number of rotations between two frames, `None` if they are not connected.
    fn distance(&mut self, from: FrameId, to: FrameId) -> Option<usize> {
        if from == to {
            return Some(0);
        }
        let key = if from < to { (from, to) } else { (to, from) };
        if let Some(&d) = self.dist.get(&key) {
            return d;
        }
        let d = Frame::from_id(self.w, from)
            .dcm_path(to)
            .map(|p| p.len() - 1);
        self.dist.insert(key, d);
        d
    }

    /// The components of `v` in `frame`, computed once.
    fn components(&mut self, v: &Vector<'w>, id: u32, frame: FrameId) -> Result<[Expr; 3]> {
        if let Some(&c) = self.comps.get(&(id, frame)) {
            return Ok(c);
        }
        let c = v.components_in(Frame::from_id(self.w, frame))?;
        self.comps.insert((id, frame), c);
        Ok(c)
    }

    fn dot(&mut self, x: (&Vector<'w>, u32), y: (&Vector<'w>, u32)) -> Result<Expr> {
        if let Some(&d) = self
            .memo
            .get(&(x.1, y.1))
            .or_else(|| self.memo.get(&(y.1, x.1)))
        {
            return Ok(d);
        }
        let (xp, yp) = (&x.0.parts, &y.0.parts);
        let same_frame = xp.len() == 1 && yp.len() == 1 && xp[0].0 == yp[0].0;
        let d = if same_frame {
            x.0.dot(y.0)?
        } else {
            // The frame of some part farthest from the inertial frame along the orientation tree
            // (first found on ties), among those connected to every part.
            // The frame of some part nearest to every part (fewest rotations in all), on ties the
            // one farthest from the inertial frame along the orientation tree (an outboard link's
            // frame, where its body's angular quantities already are).
            let mut best: Option<((usize, std::cmp::Reverse<usize>), FrameId)> = None;
            for &(f, _) in xp.iter().chain(yp.iter()) {
                let mut cost = Some(0);
                for &(g, _) in xp.iter().chain(yp.iter()) {
                    cost = cost.zip(self.distance(g, f)).map(|(c, d)| c + d);
                }
                let Some(cost) = cost else { continue };
                let depth = self.distance(f, self.root).unwrap_or(0);
                let key = (cost, std::cmp::Reverse(depth));
                if best.is_none_or(|(k, _)| key < k) {
                    best = Some((key, f));
                }
            }
            // Far-flung parts (a chain point's velocity has a part in every link above it) go to
            // the inertial frame, where each frame's rotation is built once for all vectors:
            // rotating them into a link frame needs a rotation per pair of links (the 25-link
            // chain's DAG grew from 2,655 to 9,851 nodes without this cut).
            let best = match best {
                Some(((c, _), _)) if c > MAX_DOT_ROTATIONS => {
                    Some(((0, std::cmp::Reverse(0)), self.root))
                }
                b => b,
            };
            match best {
                Some((_, f)) => {
                    let cx = self.components(x.0, x.1, f)?;
                    let cy = self.components(y.0, y.1, f)?;
                    dot3(self.w.arena(), &cx, &cy)
                }
                None => x.0.dot(y.0)?,
            }
        };
        self.memo.insert((x.1, y.1), d);
        Ok(d)
    }
}

/// `Σ cᵢ dᵢ` with the coefficients of equal `dᵢ` summed first (first-appearance order).
fn grouped_sum(a: &Arena, terms: Vec<(Expr, Expr)>) -> Expr {
    let mut index: FxHashMap<Expr, usize> = FxHashMap::default();
    let mut groups: Vec<(Expr, Vec<Expr>)> = Vec::new();
    for (c, d) in terms {
        match index.get(&d) {
            Some(&k) => groups[k].1.push(c),
            None => {
                index.insert(d, groups.len());
                groups.push((d, vec![c]));
            }
        }
    }
    a.sum(groups.into_iter().map(|(d, cs)| a.mul(a.sum(cs), d)))
}

/// Substitutes in many vectors with one walk.
fn subs_vectors<'w>(vs: &[Vector<'w>], map: &FxHashMap<Expr, Expr>) -> Vec<Vector<'w>> {
    let Some(first) = vs.first() else {
        return Vec::new();
    };
    let a = first.w.arena();
    let flat: Vec<Expr> = vs.iter().flat_map(|v| v.component_exprs()).collect();
    let new = a.subs_many(&flat, map);
    let mut off = 0;
    vs.iter()
        .map(|v| {
            let len = 3 * v.parts.len();
            let r = v.with_components(&new[off..off + len]);
            off += len;
            r
        })
        .collect()
}
