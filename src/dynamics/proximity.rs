//! Body geometry through parry (`parry3d-f64`): proximity queries between bodies,
//! proximity-based limit forces, and collision checks along a trajectory.
//!
//! Every [`Shape`] of a body is given in the body frame; body world poses come from
//! a [`Data`] (`rot[b]`, `origin[b]`, after any update) or from
//! [`crate::kinematics::maps::body_poses`]. Planar machines are 3D models here (their
//! shapes have a depth), so the queries are 3D.
//!
//! **Exactness.** parry's GJK is exact for polytopes but stops at a relative
//! tolerance of about 1.5e-7 for curved support maps. To keep distances exact where
//! possible, a capsule is queried as its core segment (a polytope) and its radius is
//! subtracted afterwards, two capsules are compared in closed form (segment–segment
//! closest points), and spheres use parry's closed-form ball queries. Box, sphere
//! and capsule pairs are therefore exact to rounding; cylinders go through GJK.
//!
//! **Force law** (per declared [`ProximityPair`], distance d between the closest
//! points, margin m, stiffness K, length scale δ):
//!
//! ```text
//! f(d) = K (exp((m − d)/δ) − 1)            for d < m, else 0   (continuous at d = m)
//! V(d) = K (δ (exp((m − d)/δ) − 1) − (m − d))  for d < m, else 0   (f = −dV/dd)
//! P    = J_a(p_a)ᵀ(−f n) + J_b(p_b)ᵀ(f n)
//! ```
//!
//! with n the unit normal from a to b at the witness points p_a, p_b and J(p) the
//! point Jacobian of the body (column i: J_v,i + J_ω,i × (p − c), c the centre of
//! mass). Since ∂d/∂q = nᵀ(J_b(p_b) − J_a(p_a)) where the closest features do not
//! switch, P = −∂V/∂q.

use crate::error::{Error, Result};
use crate::math::{Mat3, Pose, Vec3};
use crate::model::data::Data;
use crate::model::{BodyId, Model, ProximityPair, Shape};
use nalgebra::DVector;
use parry3d_f64::math::{Matrix, Pose as PPose, Rotation, Vector};
use parry3d_f64::query::{contact, Contact};
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Cylinder, Segment, Shape as PShape};

/// Distance beyond which two shapes are not compared further (m); every query in
/// this module returns the exact closest pair for distances below it.
const PREDICTION: f64 = 1.0e9;

/// A [`Shape`] as a parry shape.
#[derive(Debug, Clone, Copy)]
pub enum ParryShape {
    /// A box.
    Cuboid(Cuboid),
    /// A sphere.
    Ball(Ball),
    /// A capsule (its segment in the body frame).
    Capsule(Capsule),
    /// A cylinder (parry's axis is its local y axis).
    Cylinder(Cylinder),
}

impl ParryShape {
    /// The shape as a parry trait object, for parry's queries.
    pub fn as_shape(&self) -> &dyn PShape {
        match self {
            ParryShape::Cuboid(s) => s,
            ParryShape::Ball(s) => s,
            ParryShape::Capsule(s) => s,
            ParryShape::Cylinder(s) => s,
        }
    }
}

/// A pose of this crate (`x = rot · local + trans`) as a parry pose.
pub fn to_parry_pose(rot: &Mat3<f64>, trans: &Vec3<f64>) -> PPose {
    let m = Matrix::from_cols(
        Vector::new(rot[0][0], rot[1][0], rot[2][0]),
        Vector::new(rot[0][1], rot[1][1], rot[2][1]),
        Vector::new(rot[0][2], rot[1][2], rot[2][2]),
    );
    PPose::from_parts(
        Vector::new(trans[0], trans[1], trans[2]),
        Rotation::from_mat3(&m).normalize(),
    )
}

fn iso_pose(p: &Pose<f64>) -> PPose {
    to_parry_pose(&p.rot, &p.trans)
}

/// The parry shape of a model shape and its pose in the body frame. A cylinder's
/// pose includes the quarter turn about x that maps parry's y axis to the model's
/// local z axis.
pub fn parry_shape(shape: &Shape) -> (ParryShape, PPose) {
    match shape {
        Shape::Cuboid { half_extents, pose } => (
            ParryShape::Cuboid(Cuboid::new(Vector::new(
                half_extents[0],
                half_extents[1],
                half_extents[2],
            ))),
            iso_pose(pose),
        ),
        Shape::Ball { radius, pose } => (ParryShape::Ball(Ball::new(*radius)), iso_pose(pose)),
        Shape::Capsule { a, b, radius } => (
            ParryShape::Capsule(Capsule::new(
                Vector::new(a[0], a[1], a[2]),
                Vector::new(b[0], b[1], b[2]),
                *radius,
            )),
            PPose::IDENTITY,
        ),
        Shape::Cylinder {
            radius,
            length,
            pose,
        } => (
            ParryShape::Cylinder(Cylinder::new(0.5 * length, *radius)),
            iso_pose(pose)
                * PPose::from_rotation(Rotation::from_rotation_x(std::f64::consts::FRAC_PI_2)),
        ),
    }
}

/// The query form of a shape: a core shape and a rounding radius added to it.
enum Core {
    Plain(ParryShape),
    /// A capsule as its segment plus radius.
    Rounded(Segment, Capsule),
}

fn core_of(shape: &Shape) -> (Core, f64, PPose) {
    let (ps, pose) = parry_shape(shape);
    match ps {
        ParryShape::Capsule(c) => (Core::Rounded(c.segment, c), c.radius, pose),
        other => (Core::Plain(other), 0.0, pose),
    }
}

/// The closest points of two bodies' geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Proximity {
    /// Distance between the closest points; negative: penetration depth.
    pub distance: f64,
    /// Witness point on body a (world).
    pub point_a: Vec3<f64>,
    /// Witness point on body b (world).
    pub point_b: Vec3<f64>,
    /// Unit normal from a to b (world): moving b along it increases the distance.
    pub normal: Vec3<f64>,
    /// Index of the shape of body a (into `model.bodies[a].shapes`).
    pub shape_a: usize,
    /// Index of the shape of body b.
    pub shape_b: usize,
}

fn v3(v: Vector) -> Vec3<f64> {
    [v.x, v.y, v.z]
}

fn finite_pose(rot: &Mat3<f64>, trans: &Vec3<f64>) -> bool {
    rot.iter()
        .flatten()
        .chain(trans.iter())
        .all(|x| x.is_finite())
}

/// Closest points of the segments p0–p1 and q0–q1 (Ericson, *Real-Time Collision
/// Detection*, 5.1.9): the two points.
fn segment_closest(p0: Vector, p1: Vector, q0: Vector, q1: Vector) -> (Vector, Vector) {
    let (d1, d2, r) = (p1 - p0, q1 - q0, p0 - q0);
    let (a, e, f) = (d1.dot(d1), d2.dot(d2), d2.dot(r));
    let tiny = 1e-300;
    let (s, t) = if a <= tiny && e <= tiny {
        (0.0, 0.0)
    } else if a <= tiny {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(r);
        if e <= tiny {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(d2);
            let denom = a * e - b * b;
            let mut s = if denom > 1e-14 * a * e {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    (p0 + d1 * s, q0 + d2 * t)
}

/// Two capsules in closed form. Where the axes cross (the cores touch) the
/// penetration depth is r_a + r_b along d_a × d_b (the configuration-space obstacle
/// of two segments is flat).
fn capsule_pair(wa: &PPose, a: &Segment, ra: f64, wb: &PPose, b: &Segment, rb: f64) -> Contact {
    let (a0, a1) = (wa * a.a, wa * a.b);
    let (b0, b1) = (wb * b.a, wb * b.b);
    let (pa, pb) = segment_closest(a0, a1, b0, b1);
    let diff = pb - pa;
    let len = diff.length();
    let scale = (a1 - a0).length().max((b1 - b0).length()).max(1.0);
    let n = if len > 1e-12 * scale {
        diff / len
    } else {
        let c = (a1 - a0).cross(b1 - b0);
        if c.length() > 1e-12 * scale * scale {
            c.normalize()
        } else {
            // parallel (or degenerate) axes: any direction normal to them
            (a1 - a0)
                .try_normalize()
                .unwrap_or(Vector::X)
                .any_orthonormal_vector()
        }
    };
    let dist = if len > 1e-12 * scale { len } else { 0.0 };
    Contact::new(pa + n * ra, pb - n * rb, n, -n, dist - ra - rb)
}

/// Closest points of two shapes at world poses `wa`, `wb` (shape poses included).
fn shape_pair(wa: &PPose, a: &Core, ra: f64, wb: &PPose, b: &Core, rb: f64) -> Option<Contact> {
    let sa: &dyn PShape = match a {
        Core::Plain(s) => s.as_shape(),
        Core::Rounded(seg, _) => seg,
    };
    let sb: &dyn PShape = match b {
        Core::Plain(s) => s.as_shape(),
        Core::Rounded(seg, _) => seg,
    };
    if let (Core::Rounded(x, _), Core::Rounded(y, _)) = (a, b) {
        return Some(capsule_pair(wa, x, ra, wb, y, rb));
    }
    let core = contact(wa, sa, wb, sb, PREDICTION).ok().flatten();
    match core {
        Some(c) => {
            let mut c = c;
            c.point1 += c.normal1 * ra;
            c.point2 -= c.normal1 * rb;
            c.dist -= ra + rb;
            Some(c)
        }
        _ => {
            let fa: &dyn PShape = match a {
                Core::Plain(s) => s.as_shape(),
                Core::Rounded(_, c) => c,
            };
            let fb: &dyn PShape = match b {
                Core::Plain(s) => s.as_shape(),
                Core::Rounded(_, c) => c,
            };
            contact(wa, fa, wb, fb, PREDICTION).ok().flatten()
        }
    }
}

/// Proximity of bodies `a` and `b` with body world poses given by `pose_of(body)`
/// (rotation, origin). `None` if a body has no geometry, an index is out of range,
/// a pose is not finite, or parry cannot compare the shapes.
fn proximity_with(
    model: &Model,
    pose_of: &dyn Fn(usize) -> (Mat3<f64>, Vec3<f64>),
    a: BodyId,
    b: BodyId,
) -> Option<Proximity> {
    let (ba, bb) = (model.bodies.get(a.0)?, model.bodies.get(b.0)?);
    if ba.shapes.is_empty() || bb.shapes.is_empty() {
        return None;
    }
    let (ra, ta) = pose_of(a.0);
    let (rb, tb) = pose_of(b.0);
    if !finite_pose(&ra, &ta) || !finite_pose(&rb, &tb) {
        return None;
    }
    let (pa, pb) = (to_parry_pose(&ra, &ta), to_parry_pose(&rb, &tb));
    let mut best: Option<Proximity> = None;
    for (i, sa) in ba.shapes.iter().enumerate() {
        let (ca, rada, la) = core_of(sa);
        let wa = pa * la;
        for (j, sb) in bb.shapes.iter().enumerate() {
            let (cb, radb, lb) = core_of(sb);
            let wb = pb * lb;
            let Some(c) = shape_pair(&wa, &ca, rada, &wb, &cb, radb) else {
                continue;
            };
            if !c.dist.is_finite() {
                continue;
            }
            if best.is_none_or(|p| c.dist < p.distance) {
                best = Some(Proximity {
                    distance: c.dist,
                    point_a: v3(c.point1),
                    point_b: v3(c.point2),
                    normal: v3(c.normal1),
                    shape_a: i,
                    shape_b: j,
                });
            }
        }
    }
    best
}

/// Proximity of bodies `a` and `b` at the body poses held in `data` (after
/// [`Data::update_values`] or [`Data::update_jacobians`]).
pub fn proximity(model: &Model, data: &Data, a: BodyId, b: BodyId) -> Option<Proximity> {
    let pose_of = |i: usize| {
        (
            data.rot.get(i).copied().unwrap_or([[f64::NAN; 3]; 3]),
            data.origin.get(i).copied().unwrap_or([f64::NAN; 3]),
        )
    };
    proximity_with(model, &pose_of, a, b)
}

/// Proximity of bodies `a` and `b` at body poses from
/// [`crate::kinematics::maps::body_poses`] (`poses[body]`).
pub fn proximity_poses(
    model: &Model,
    poses: &[Pose<f64>],
    a: BodyId,
    b: BodyId,
) -> Option<Proximity> {
    let pose_of = |i: usize| match poses.get(i) {
        Some(p) => (p.rot, p.trans),
        None => ([[f64::NAN; 3]; 3], [f64::NAN; 3]),
    };
    proximity_with(model, &pose_of, a, b)
}

/// Proximity of bodies `a` and `b` at configuration `q` (allocates the body poses;
/// `None` also when `q` has the wrong length).
pub fn proximity_at(model: &Model, q: &[f64], a: BodyId, b: BodyId) -> Option<Proximity> {
    if q.len() != model.nq() {
        return None;
    }
    let poses = crate::kinematics::maps::body_poses_f64(model, q);
    proximity_poses(model, &poses, a, b)
}

/// Force magnitude f(d) = K (exp((margin − d)/δ) − 1) for d < margin, else 0.
pub fn pair_force(pair: &ProximityPair, d: f64) -> f64 {
    if d < pair.margin {
        pair.stiffness * (((pair.margin - d) / pair.delta).exp() - 1.0)
    } else {
        0.0
    }
}

/// Potential V(d) = K (δ (exp((margin − d)/δ) − 1) − (margin − d)) for d < margin,
/// else 0, so that f = −dV/dd.
pub fn pair_potential(pair: &ProximityPair, d: f64) -> f64 {
    if d < pair.margin {
        let x = pair.margin - d;
        pair.stiffness * (pair.delta * ((x / pair.delta).exp() - 1.0) - x)
    } else {
        0.0
    }
}

/// Total potential Σ V(d) of the declared proximity pairs at the poses in `data`
/// (a pair whose distance cannot be computed contributes 0).
pub fn proximity_potential(model: &Model, data: &Data) -> f64 {
    model
        .proximity
        .iter()
        .filter_map(|p| proximity(model, data, p.a, p.b).map(|x| pair_potential(p, x.distance)))
        .sum()
}

/// `out[i] += dir · J(p)_i` for the point Jacobian of body `b` at world point `p`.
fn add_point_jacobian_t(
    data: &Data,
    b: usize,
    p: &Vec3<f64>,
    dir: &Vec3<f64>,
    scale: f64,
    out: &mut DVector<f64>,
) {
    let k = out.len().min(data.jv.ncols());
    if 3 * b + 2 >= data.jv.nrows() || b >= data.com.len() {
        return;
    }
    let c = data.com[b];
    let r = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
    // dir · (jv + jw × r) = dir · jv + jw · (r × dir)
    let rxd = [
        r[1] * dir[2] - r[2] * dir[1],
        r[2] * dir[0] - r[0] * dir[2],
        r[0] * dir[1] - r[1] * dir[0],
    ];
    for i in 0..k {
        let mut s = 0.0;
        for a in 0..3 {
            s += dir[a] * data.jv[(3 * b + a, i)] + rxd[a] * data.jw[(3 * b + a, i)];
        }
        out[i] += scale * s;
    }
}

/// The generalized force of one pair at a known proximity, added to `out`.
fn add_pair_force(data: &Data, pair: &ProximityPair, p: &Proximity, out: &mut DVector<f64>) -> f64 {
    let f = pair_force(pair, p.distance);
    if f != 0.0 {
        add_point_jacobian_t(data, pair.a.0, &p.point_a, &p.normal, -f, out);
        add_point_jacobian_t(data, pair.b.0, &p.point_b, &p.normal, f, out);
    }
    pair_potential(pair, p.distance)
}

/// Add the generalized forces of the model's proximity limits to `out` (length k)
/// and return their total potential. `data` must hold the Jacobians at q
/// ([`Data::update_jacobians`]).
///
/// Allocation: none in this function; parry's penetration query (EPA, used only
/// when two shapes overlap) allocates internally. The force grows exponentially
/// with penetration and overflows to infinity for a penetration of about 700 δ
/// beyond the margin; callers should check the result is finite.
pub fn add_proximity_generalized_forces(model: &Model, data: &Data, out: &mut DVector<f64>) -> f64 {
    let mut v = 0.0;
    for pair in &model.proximity {
        if let Some(p) = proximity(model, data, pair.a, pair.b) {
            v += add_pair_force(data, pair, &p, out);
        }
    }
    v
}

/// The generalized forces P of the model's proximity limits (overwrites `out`,
/// length k; see [`add_proximity_generalized_forces`]); returns their potential.
pub fn proximity_generalized_forces(model: &Model, data: &Data, out: &mut DVector<f64>) -> f64 {
    out.fill(0.0);
    add_proximity_generalized_forces(model, data, out)
}

/// The generalized force direction of the distance of one pair: `out = ∂d/∂q`
/// = nᵀ(J_b(p_b) − J_a(p_a)), with `data` holding the Jacobians at q. Returns the
/// proximity, or `None` (and `out` zero) if it cannot be computed.
pub fn distance_gradient(
    model: &Model,
    data: &Data,
    a: BodyId,
    b: BodyId,
    out: &mut DVector<f64>,
) -> Option<Proximity> {
    out.fill(0.0);
    let p = proximity(model, data, a, b)?;
    add_point_jacobian_t(data, a.0, &p.point_a, &p.normal, -1.0, out);
    add_point_jacobian_t(data, b.0, &p.point_b, &p.normal, 1.0, out);
    Some(p)
}

/// The first contact found by [`check_collisions`].
#[derive(Debug, Clone, PartialEq)]
pub struct Collision {
    /// Time of the first sample with contact.
    pub t: f64,
    /// Index of that sample.
    pub index: usize,
    /// Time of the sample before it (no contact then), if any: the contact began in
    /// (t_before, t].
    pub t_before: Option<f64>,
    /// Index of the pair in `model.proximity`.
    pub pair: usize,
    /// First body of the pair.
    pub body_a: BodyId,
    /// Second body of the pair.
    pub body_b: BodyId,
    /// Penetration depth at `t` (≥ 0; 0 for touching).
    pub penetration: f64,
    /// Midpoint of the witness points (world).
    pub point: Vec3<f64>,
    /// Contact normal from a to b (world).
    pub normal: Vec3<f64>,
}

/// The first sample of a recorded trajectory (`t[i]`, `q[i]`) at which any declared
/// proximity pair is in contact (distance ≤ 0); if several are, the deepest. `None`
/// if no pair touches. Errors if `t` and `q` differ in length or a configuration
/// has the wrong length.
pub fn check_collisions(model: &Model, t: &[f64], q: &[Vec<f64>]) -> Result<Option<Collision>> {
    if t.len() != q.len() {
        return Err(Error::numerical(
            "collision check",
            format!(
                "the trajectory has {} times but {} configurations",
                t.len(),
                q.len()
            ),
            Vec::new(),
            Some("give one configuration per time".into()),
        ));
    }
    let mut poses = vec![Pose::<f64>::identity(); model.bodies.len()];
    for (i, (ti, qi)) in t.iter().zip(q).enumerate() {
        if qi.len() != model.nq() {
            return Err(Error::numerical(
                "collision check",
                format!("configuration #{i} (t = {ti}) has {} entries, the model has k = {} coordinates", qi.len(), model.nq()),
                Vec::new(),
                Some(format!("coordinates in q order: {}", model.coordinate_names().join(", "))),
            ));
        }
        crate::kinematics::maps::body_poses(model, qi, &mut poses);
        let mut hit: Option<Collision> = None;
        for (pi, pair) in model.proximity.iter().enumerate() {
            let Some(p) = proximity_poses(model, &poses, pair.a, pair.b) else {
                continue;
            };
            if p.distance <= 0.0 && hit.as_ref().is_none_or(|h| -p.distance > h.penetration) {
                hit = Some(Collision {
                    t: *ti,
                    index: i,
                    t_before: if i > 0 { Some(t[i - 1]) } else { None },
                    pair: pi,
                    body_a: pair.a,
                    body_b: pair.b,
                    penetration: -p.distance,
                    point: [
                        0.5 * (p.point_a[0] + p.point_b[0]),
                        0.5 * (p.point_a[1] + p.point_b[1]),
                        0.5 * (p.point_a[2] + p.point_b[2]),
                    ],
                    normal: p.normal,
                });
            }
        }
        if hit.is_some() {
            return Ok(hit);
        }
    }
    Ok(None)
}
