//! The user-facing model description: serde types that mirror the YAML file format
//! exactly (see `docs/format.md`). Unknown fields and duplicate keys are rejected.
//!
//! A [`ModelSpec`] is what the file says; [`crate::compile()`] turns it into a validated,
//! indexed [`crate::Model`]. Every name and number keeps its position in the file
//! ([`Spanned`]) so that semantic errors can point at the line and column.

use serde::de::{self, Deserializer, Visitor};
use serde::Deserialize;
use std::collections::HashMap;
use std::fmt;

pub use serde_saphyr::Spanned;

/// A number, or an arithmetic expression over `parameters` (see [`crate::description::expr`]).
#[derive(Debug, Clone, PartialEq)]
pub enum NumSpec {
    /// A literal.
    Value(f64),
    /// An expression to evaluate, e.g. `"sqrt(0.8275^2 + 0.5^2)"`.
    Expr(String),
}

impl<'de> Deserialize<'de> for NumSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = NumSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number or an expression string such as \"sqrt(2)/2\"")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<NumSpec, E> {
                Ok(NumSpec::Value(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<NumSpec, E> {
                Ok(NumSpec::Value(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<NumSpec, E> {
                Ok(NumSpec::Value(v as f64))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<NumSpec, E> {
                Ok(NumSpec::Expr(v.to_string()))
            }
        }
        d.deserialize_any(V)
    }
}

/// A number with its position in the file.
pub type Num = Spanned<NumSpec>;
/// A list of numbers (a vector such as `[0, 0.3, 0]`) with its position.
pub type NumList = Spanned<Vec<Num>>;
/// A name with its position in the file.
pub type Name = Spanned<String>;

/// The whole model file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    /// Model name (informational).
    #[serde(default)]
    pub name: Option<String>,
    /// Named numbers usable in any numeric field.
    #[serde(default)]
    pub parameters: HashMap<Name, Num>,
    /// Gravity vector in world coordinates; default `[0, 0, -9.81]`.
    #[serde(default)]
    pub gravity: Option<NumList>,
    /// Points and geometry attached to the fixed ground frame.
    #[serde(default)]
    pub ground: Option<GroundSpec>,
    /// Rigid bodies.
    #[serde(default)]
    pub bodies: Vec<BodySpec>,
    /// Joints: a tree rooted at `ground`.
    #[serde(default)]
    pub joints: Vec<JointSpec>,
    /// Linear actuators (cylinders) whose length is a generalized coordinate.
    #[serde(default)]
    pub actuators: Vec<ActuatorSpec>,
    /// Loop-closure constraints.
    #[serde(default)]
    pub constraints: Vec<ConstraintSpec>,
    /// Explicit order of q (every coordinate exactly once). Default: order of appearance.
    #[serde(default)]
    pub coordinates: Option<Spanned<Vec<Name>>>,
    /// Input coordinates y = r(q) (the actuated ones).
    #[serde(default)]
    pub inputs: Vec<Name>,
    /// Outputs z = s(q).
    #[serde(default)]
    pub outputs: Vec<OutputSpec>,
    /// Initial configuration, coordinate name to value (may be partial).
    #[serde(default)]
    pub initial: HashMap<Name, Num>,
    /// Pairs of bodies with proximity limits (geometry-based).
    #[serde(default)]
    pub proximity: Vec<ProximitySpec>,
    /// Hydraulic cylinders and motors on coordinates (docs/format.md, `hydraulics`).
    #[serde(default)]
    pub hydraulics: Vec<HydraulicSpec>,
}

/// A hydraulic cylinder (`bore`, `rod`) or motor (`displacement`) on a coordinate.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HydraulicSpec {
    /// The driven coordinate (an actuator length for a cylinder, a revolute
    /// coordinate for a motor).
    pub coordinate: Name,
    /// Bore diameter (m), cylinders.
    #[serde(default)]
    pub bore: Option<Num>,
    /// Rod diameter (m), cylinders.
    #[serde(default)]
    pub rod: Option<Num>,
    /// Displacement per revolution of the coordinate (m³/rev), motors.
    #[serde(default)]
    pub displacement: Option<Num>,
    /// Pressure limit (Pa).
    #[serde(default)]
    pub pressure_limit: Option<Num>,
    /// Flow limit (m³/s).
    #[serde(default)]
    pub flow_limit: Option<Num>,
}

/// Points and geometry fixed to the ground.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroundSpec {
    /// Named points in world coordinates.
    #[serde(default)]
    pub points: HashMap<Name, NumList>,
    /// Geometry of the ground (for proximity queries).
    #[serde(default)]
    pub geometry: Vec<GeometrySpec>,
}

/// A rigid body.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Unique name.
    pub name: Name,
    /// Mass in kg (> 0).
    pub mass: Num,
    /// Centre of mass in the body frame; default origin.
    #[serde(default)]
    pub com: Option<NumList>,
    /// Inertia about the centre of mass, in body-frame axes.
    #[serde(default)]
    pub inertia: Option<InertiaSpec>,
    /// Named points in the body frame.
    #[serde(default)]
    pub points: HashMap<Name, NumList>,
    /// Collision / visual geometry in the body frame.
    #[serde(default)]
    pub geometry: Vec<GeometrySpec>,
}

/// Inertia tensor about the centre of mass. Give exactly one form: `matrix` (full
/// symmetric 3x3), `principal` (three moments about the body axes), the six
/// components (`ixx`, `iyy`, `izz`, `ixy`, `ixz`, `iyz`), or `izz` alone for planar
/// models (then ixx = iyy = 0).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InertiaSpec {
    /// Full symmetric 3x3 matrix, row by row.
    #[serde(default)]
    pub matrix: Option<Spanned<Vec<NumList>>>,
    /// Principal moments about body x, y, z.
    #[serde(default)]
    pub principal: Option<NumList>,
    /// Ixx.
    #[serde(default)]
    pub ixx: Option<Num>,
    /// Iyy.
    #[serde(default)]
    pub iyy: Option<Num>,
    /// Izz.
    #[serde(default)]
    pub izz: Option<Num>,
    /// Ixy.
    #[serde(default)]
    pub ixy: Option<Num>,
    /// Ixz.
    #[serde(default)]
    pub ixz: Option<Num>,
    /// Iyz.
    #[serde(default)]
    pub iyz: Option<Num>,
}

/// A pose: translation then fixed-axis roll-pitch-yaw rotation, R = Rz(yaw) Ry(pitch) Rx(roll).
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct PoseSpec {
    /// Translation.
    #[serde(default)]
    pub xyz: Option<NumList>,
    /// Roll, pitch, yaw in radians.
    #[serde(default)]
    pub rpy: Option<NumList>,
}

/// Joint types.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointType {
    /// Rotation about `axis` by the coordinate (rad).
    Revolute,
    /// Translation along `axis` by the coordinate (m).
    Prismatic,
    /// Rigid connection, no coordinate.
    Fixed,
    /// Ball joint parameterised by four Euler parameters (e0, e1, e2, e3) with the
    /// normalisation constraint ½(eᵀe − 1) = 0.
    Spherical,
}

/// A joint of the kinematic tree.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    /// Unique name.
    pub name: Name,
    /// Joint type.
    #[serde(rename = "type")]
    pub kind: Spanned<JointType>,
    /// Parent body (or `ground`).
    pub parent: Name,
    /// Child body.
    pub child: Name,
    /// Pose of the joint frame in the parent body frame; the child frame coincides
    /// with the joint frame at coordinate zero.
    #[serde(default)]
    pub origin: Option<PoseSpec>,
    /// Axis in the joint frame (revolute, prismatic); normalised on compile.
    #[serde(default)]
    pub axis: Option<NumList>,
    /// Coordinate name (revolute, prismatic).
    #[serde(default)]
    pub coordinate: Option<Name>,
    /// Coordinate names (spherical: four Euler parameters).
    #[serde(default)]
    pub coordinates: Option<Spanned<Vec<Name>>>,
    /// `[lower, upper]` limits of the coordinate.
    #[serde(default)]
    pub limits: Option<NumList>,
    /// Initial value (a number; for spherical joints a list of four).
    #[serde(default)]
    pub initial: Option<NumList1>,
}

/// A single number or a list of numbers.
#[derive(Debug, Clone)]
pub enum NumList1 {
    /// One number.
    One(Num),
    /// A list.
    Many(NumList),
}

impl<'de> Deserialize<'de> for NumList1 {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        // Try the list first through an untagged helper that keeps spans of items.
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum H {
            Many(Vec<Num>),
            One(Num),
        }
        let s: Spanned<H> = Spanned::deserialize(d)?;
        Ok(match s.value {
            H::One(n) => {
                let mut n = n;
                if n.referenced.line() == 0 {
                    n.referenced = s.referenced;
                    n.defined = s.defined;
                }
                NumList1::One(n)
            }
            H::Many(v) => NumList1::Many(Spanned::new(v, s.referenced, s.defined)),
        })
    }
}

/// A point on a body: `{body: boom, point: A3}`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointRef {
    /// Body name (or `ground`).
    pub body: Name,
    /// Point name on that body (`origin` is always defined).
    pub point: Name,
}

/// Actuator types.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActuatorType {
    /// A straight-line actuator (hydraulic cylinder) between two points.
    Linear,
}

/// A linear actuator whose length is a generalized coordinate:
/// ½(|p_from − p_to|² − ℓ²) = 0.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorSpec {
    /// Unique name.
    pub name: Name,
    /// Actuator type (`linear`).
    #[serde(rename = "type", default)]
    pub kind: Option<Spanned<ActuatorType>>,
    /// The coordinate that is the actuator length.
    pub coordinate: Name,
    /// One end.
    pub from: PointRef,
    /// The other end.
    pub to: PointRef,
    /// `[lower, upper]` length limits.
    #[serde(default)]
    pub limits: Option<NumList>,
    /// Initial length.
    #[serde(default)]
    pub initial: Option<Num>,
}

/// Constraint types.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConstraintType {
    /// Fixed-length massless bar between two points: ½(|a − b|² − L²) = 0.
    Distance,
    /// Two points coincide (a revolute cut): a − b = 0, 3 equations, or 2 with
    /// `planar: true` (the components in the plane normal to `normal`, default z).
    Coincident,
    /// `coordinate = ratio · leader + offset` (URDF mimic joints).
    Mimic,
}

/// A loop-closure constraint.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstraintSpec {
    /// Optional name (used in messages).
    #[serde(default)]
    pub name: Option<Name>,
    /// Constraint type.
    #[serde(rename = "type")]
    pub kind: Spanned<ConstraintType>,
    /// First point (distance, coincident).
    #[serde(default)]
    pub a: Option<PointRef>,
    /// Second point (distance, coincident).
    #[serde(default)]
    pub b: Option<PointRef>,
    /// Bar length (distance).
    #[serde(default)]
    pub length: Option<Num>,
    /// Planar coincidence: keep only the two in-plane components.
    #[serde(default)]
    pub planar: Option<bool>,
    /// Plane normal for a planar coincidence (`x`, `y` or `z`; default `z`).
    #[serde(default)]
    pub normal: Option<Spanned<Axis>>,
    /// Follower coordinate (mimic).
    #[serde(default)]
    pub coordinate: Option<Name>,
    /// Leader coordinate (mimic).
    #[serde(default)]
    pub leader: Option<Name>,
    /// Ratio (mimic), default 1.
    #[serde(default)]
    pub ratio: Option<Num>,
    /// Offset (mimic), default 0.
    #[serde(default)]
    pub offset: Option<Num>,
}

/// A world axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    /// x
    X,
    /// y
    Y,
    /// z
    Z,
}

impl Axis {
    /// 0, 1 or 2.
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }
}

/// An output z_i = s_i(q). Give exactly one of `point` (with `component`),
/// `coordinate`, or `rotation`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Optional name (default derived from the definition, e.g. `bucket.B2.x`).
    #[serde(default)]
    pub name: Option<Name>,
    /// A point whose world position component is the output.
    #[serde(default)]
    pub point: Option<PointRef>,
    /// Which component of the point's world position.
    #[serde(default)]
    pub component: Option<Spanned<Axis>>,
    /// A coordinate that is the output.
    #[serde(default)]
    pub coordinate: Option<Name>,
    /// A body's rotation angle about a fixed world axis.
    #[serde(default)]
    pub rotation: Option<RotationSpec>,
}

/// A body's rotation angle about a fixed world axis (radians, in (−π, π]).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotationSpec {
    /// Body name.
    pub body: Name,
    /// World axis; default `[0, 0, 1]`.
    #[serde(default)]
    pub axis: Option<NumList>,
}

/// Geometry shape kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShapeType {
    /// A box with full edge lengths `size`.
    Box,
    /// A sphere of `radius`.
    Sphere,
    /// A capsule of `radius` around the segment `from`–`to`.
    Capsule,
    /// A cylinder of `radius` and `length` along the local z axis of `origin`.
    Cylinder,
}

/// A geometric shape attached to a body.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometrySpec {
    /// Shape kind.
    pub shape: Spanned<ShapeType>,
    /// Box edge lengths.
    #[serde(default)]
    pub size: Option<NumList>,
    /// Radius (sphere, capsule, cylinder).
    #[serde(default)]
    pub radius: Option<Num>,
    /// Cylinder length.
    #[serde(default)]
    pub length: Option<Num>,
    /// Capsule segment start (body frame).
    #[serde(default)]
    pub from: Option<NumList>,
    /// Capsule segment end (body frame).
    #[serde(default)]
    pub to: Option<NumList>,
    /// Pose of the shape in the body frame (box, sphere, cylinder).
    #[serde(default)]
    pub origin: Option<PoseSpec>,
}

/// A proximity limit between two bodies' geometry.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProximitySpec {
    /// First body.
    pub a: Name,
    /// Second body.
    pub b: Name,
    /// Distance below which the repulsive force acts (m).
    pub margin: Num,
    /// Force scale K (N) of K·exp((margin − d)/delta) − K; default 100.
    #[serde(default)]
    pub stiffness: Option<Num>,
    /// Length scale delta (m); default 0.01.
    #[serde(default)]
    pub delta: Option<Num>,
}
