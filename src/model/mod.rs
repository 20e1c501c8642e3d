//! The compiled, immutable, index-based model.
//!
//! Produced by [`crate::compile()`]; nothing in it is looked up by string when
//! evaluating. Mutable state and scratch space live in [`crate::Data`].

pub mod columns;
pub mod data;
pub mod sparsity;

use crate::math::{Mat3, Pose, Vec3};

/// Index of a body; `BodyId(0)` is the ground.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct BodyId(pub usize);

impl BodyId {
    /// The fixed ground frame.
    pub const GROUND: BodyId = BodyId(0);
}

/// Index of a joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct JointId(pub usize);

/// Index of a generalized coordinate in q.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct CoordId(pub usize);

/// Index of a named point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PointId(pub usize);

/// Geometry attached to a body (used by proximity queries).
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Box with half extents, at `pose` in the body frame.
    Cuboid {
        /// Half edge lengths.
        half_extents: Vec3<f64>,
        /// Pose in the body frame.
        pose: Pose<f64>,
    },
    /// Sphere of radius at `pose`.
    Ball {
        /// Radius.
        radius: f64,
        /// Pose in the body frame.
        pose: Pose<f64>,
    },
    /// Capsule around the segment a–b (body frame).
    Capsule {
        /// Segment start.
        a: Vec3<f64>,
        /// Segment end.
        b: Vec3<f64>,
        /// Radius.
        radius: f64,
    },
    /// Cylinder of radius and length along the local z axis of `pose`.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Full length.
        length: f64,
        /// Pose in the body frame.
        pose: Pose<f64>,
    },
}

/// A rigid body.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Name.
    pub name: String,
    /// Mass (0 for ground).
    pub mass: f64,
    /// Centre of mass in the body frame.
    pub com: Vec3<f64>,
    /// Inertia about the centre of mass, body axes.
    pub inertia: Mat3<f64>,
    /// The joint whose child this body is (None for ground).
    pub parent_joint: Option<JointId>,
    /// Geometry.
    pub shapes: Vec<Shape>,
}

/// Kinds of joints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointKind {
    /// Rotation about a unit axis (joint frame).
    Revolute {
        /// Unit axis.
        axis: Vec3<f64>,
    },
    /// Translation along a unit axis (joint frame).
    Prismatic {
        /// Unit axis.
        axis: Vec3<f64>,
    },
    /// Rigid.
    Fixed,
    /// Ball joint, four Euler parameters (e0, e1, e2, e3).
    Spherical,
}

impl JointKind {
    /// Number of coordinates of the joint.
    pub fn ncoords(&self) -> usize {
        match self {
            JointKind::Revolute { .. } | JointKind::Prismatic { .. } => 1,
            JointKind::Fixed => 0,
            JointKind::Spherical => 4,
        }
    }
}

/// A joint of the kinematic tree.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Name.
    pub name: String,
    /// Kind.
    pub kind: JointKind,
    /// Parent body.
    pub parent: BodyId,
    /// Child body.
    pub child: BodyId,
    /// Joint frame in the parent frame.
    pub origin: Pose<f64>,
    /// First coordinate of the joint (its coordinates are consecutive in the joint's
    /// own list, not necessarily in q: see `coords`).
    pub coords: Vec<CoordId>,
    /// Facts about `kind` and `origin` the per-call kinematic passes branch on,
    /// derived once at compile time ([`JointShape::of`]; the model is immutable).
    pub shape: JointShape,
}

/// What the kinematic passes need to know of a joint's frame and axis, derived
/// once from its kind and origin instead of being tested on every evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointShape {
    /// The origin's rotation is exactly the identity (a pure translation, as most
    /// URDF and YAML joint origins are): the joint frame is the parent's.
    pub origin_identity: bool,
    /// For a revolute joint about ±x, ±y or ±z: the axis index and the sign.
    pub coordinate_axis: Option<(usize, f64)>,
    /// Per coordinate axis n (x, y, z): the joint keeps its child in the parent's
    /// plane normal to e_n. Its origin turns about e_n only (exactly: row and column
    /// n of the rotation are e_n), and it is fixed, revolute about ±e_n or prismatic
    /// along an axis with no e_n component. A model all of whose joints keep one
    /// plane moves in it ([`Model::plane`]).
    pub in_plane: [bool; 3],
}

impl JointShape {
    /// The shape of a joint of kind `kind` with joint frame `origin`.
    pub fn of(kind: &JointKind, origin: &Pose<f64>) -> JointShape {
        let coordinate_axis = match kind {
            JointKind::Revolute { axis } => (0..3).find_map(|k| {
                let unit = axis[k].abs() == 1.0;
                (unit && axis[(k + 1) % 3] == 0.0 && axis[(k + 2) % 3] == 0.0)
                    .then_some((k, axis[k]))
            }),
            _ => None,
        };
        let r = &origin.rot;
        let in_plane = std::array::from_fn(|n| {
            let unit = |k: usize| if k == n { 1.0 } else { 0.0 };
            let about_normal = (0..3).all(|k| r[n][k] == unit(k) && r[k][n] == unit(k));
            let motion = match kind {
                JointKind::Revolute { .. } => coordinate_axis.map(|(k, _)| k) == Some(n),
                JointKind::Prismatic { axis } => axis[n] == 0.0,
                JointKind::Fixed => true,
                JointKind::Spherical => false,
            };
            about_normal && motion
        });
        JointShape {
            origin_identity: origin.rot == Pose::<f64>::IDENTITY.rot,
            coordinate_axis,
            in_plane,
        }
    }
}

/// What a coordinate is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CoordinateKind {
    /// The `dof`-th coordinate of a joint.
    Joint {
        /// The joint.
        joint: JointId,
        /// Index within the joint.
        dof: usize,
    },
    /// The length of a linear actuator.
    ActuatorLength {
        /// Index into [`Model::actuators`].
        actuator: usize,
    },
}

/// A generalized coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct Coordinate {
    /// Name.
    pub name: String,
    /// What it is.
    pub kind: CoordinateKind,
    /// Structural limits `(lower, upper)`, if declared.
    pub limits: Option<(f64, f64)>,
    /// Whether the coordinate is an input (actuated).
    pub is_input: bool,
}

/// A named point fixed in a body.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Name (unique within its body).
    pub name: String,
    /// Body.
    pub body: BodyId,
    /// Position in the body frame.
    pub local: Vec3<f64>,
}

/// A linear actuator (hydraulic cylinder).
#[derive(Debug, Clone, PartialEq)]
pub struct Actuator {
    /// Name.
    pub name: String,
    /// Length coordinate.
    pub coord: CoordId,
    /// One end.
    pub from: PointId,
    /// Other end.
    pub to: PointId,
}

/// A block of rows of Φ(q).
#[derive(Debug, Clone, PartialEq)]
pub enum Constraint {
    /// ½(|p_from − p_to|² − ℓ²) with ℓ a coordinate (linear actuator). 1 row.
    ActuatorLength {
        /// Index into [`Model::actuators`].
        actuator: usize,
    },
    /// ½(|a − b|² − L²). 1 row.
    Distance {
        /// First point.
        a: PointId,
        /// Second point.
        b: PointId,
        /// Length.
        length: f64,
    },
    /// Components of a − b (world frame). 3 rows, or 2 when planar.
    Coincident {
        /// First point.
        a: PointId,
        /// Second point.
        b: PointId,
        /// World components kept (`[0, 1]` for a planar x–y machine).
        components: Vec<usize>,
    },
    /// ½(e0² + e1² + e2² + e3² − 1) for a spherical joint. 1 row.
    EulerNormalization {
        /// The joint.
        joint: JointId,
    },
    /// q_f − ratio·q_l − offset. 1 row.
    Mimic {
        /// Follower.
        follower: CoordId,
        /// Leader.
        leader: CoordId,
        /// Ratio.
        ratio: f64,
        /// Offset.
        offset: f64,
    },
}

impl Constraint {
    /// Number of equations.
    pub fn rows(&self) -> usize {
        match self {
            Constraint::Coincident { components, .. } => components.len(),
            _ => 1,
        }
    }
}

/// A constraint block with its name and first row in Φ.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstraintBlock {
    /// Name for messages.
    pub name: String,
    /// The equations.
    pub constraint: Constraint,
    /// First row in Φ.
    pub row: usize,
}

/// An output z_i = s_i(q).
#[derive(Debug, Clone, PartialEq)]
pub enum OutputKind {
    /// A component of a point's world position.
    PointComponent {
        /// The point.
        point: PointId,
        /// 0, 1, 2 for x, y, z.
        axis: usize,
    },
    /// A coordinate.
    Coordinate(CoordId),
    /// A body's rotation angle about a fixed world axis `a`:
    /// atan2((a × u)·(R u), u·(R u)) with u ⊥ a a fixed reference vector.
    Rotation {
        /// The body.
        body: BodyId,
        /// Unit axis a.
        axis: Vec3<f64>,
        /// Reference u ⊥ a.
        reference: Vec3<f64>,
    },
}

/// A named output.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    /// Name.
    pub name: String,
    /// Definition.
    pub kind: OutputKind,
    /// Whether the output is an angle (for metrics that separate positions and angles).
    pub is_angle: bool,
}

/// A proximity limit between two bodies.
#[derive(Debug, Clone, PartialEq)]
pub struct ProximityPair {
    /// First body.
    pub a: BodyId,
    /// Second body.
    pub b: BodyId,
    /// Margin (m).
    pub margin: f64,
    /// Force scale (N).
    pub stiffness: f64,
    /// Length scale (m).
    pub delta: f64,
}

/// The compiled model. Dimensions follow the paper: k coordinates, n inputs,
/// m outputs, k − n constraint equations, n − m self-motion coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// Model name.
    pub name: String,
    /// Gravity in world coordinates.
    pub gravity: Vec3<f64>,
    /// Bodies; index 0 is the ground.
    pub bodies: Vec<Body>,
    /// Joints in topological order (every parent before its children).
    pub joints: Vec<Joint>,
    /// Coordinates in q order.
    pub coordinates: Vec<Coordinate>,
    /// Named points.
    pub points: Vec<Point>,
    /// Linear actuators.
    pub actuators: Vec<Actuator>,
    /// Constraint blocks in Φ row order: actuator lengths, then loop constraints in
    /// file order, then Euler-parameter normalisations.
    pub constraints: Vec<ConstraintBlock>,
    /// Input coordinates (`y = r(q) = q[inputs]`).
    pub inputs: Vec<CoordId>,
    /// Outputs.
    pub outputs: Vec<Output>,
    /// Initial configuration as given (None where the file leaves it to assembly).
    pub initial: Vec<Option<f64>>,
    /// A complete starting guess: `initial` where given, else a neutral value
    /// (0, or the identity for Euler parameters).
    pub q_guess: Vec<f64>,
    /// Proximity pairs.
    pub proximity: Vec<ProximityPair>,
    /// Hydraulic cylinders and motors (`hydraulics:`).
    pub hydraulics: Vec<crate::hydraulics::Hydraulic>,
    /// Number of rows of Φ.
    pub n_constraints: usize,
    /// The coordinate plane every body moves in, as the index of its normal axis
    /// (2: the x–y plane, 1: z–x, 0: y–z): every joint keeps its child in its
    /// parent's plane normal to that axis ([`JointShape::in_plane`]; the ground's
    /// frame is the world's). The tree passes (CRBA, RNEA, body velocities) and the
    /// derivative passes then use the planar forms of the spatial algebra
    /// ([`crate::math::planar`]), the same numbers to the last bit. Derived at compile
    /// time by [`Model::plane_of`]; `None` forces the general 3-D forms.
    pub plane: Option<usize>,
}

impl Model {
    /// The plane all of `joints` keep ([`Model::plane`]): z's (the x–y plane) if
    /// they keep it, else y's, else x's, else none. A model without joints keeps
    /// every plane.
    pub fn plane_of(joints: &[Joint]) -> Option<usize> {
        [2, 1, 0]
            .into_iter()
            .find(|&n| joints.iter().all(|j| j.shape.in_plane[n]))
    }

    /// k: number of generalized coordinates.
    pub fn nq(&self) -> usize {
        self.coordinates.len()
    }
    /// n: number of inputs.
    pub fn ny(&self) -> usize {
        self.inputs.len()
    }
    /// m: number of outputs.
    pub fn nz(&self) -> usize {
        self.outputs.len()
    }
    /// k − n: number of constraint equations.
    pub fn nc(&self) -> usize {
        self.n_constraints
    }
    /// n − m: self-motion dimension.
    pub fn nv(&self) -> usize {
        self.ny().saturating_sub(self.nz())
    }
    /// Coordinate index by name.
    pub fn coord(&self, name: &str) -> Option<CoordId> {
        self.coordinates
            .iter()
            .position(|c| c.name == name)
            .map(CoordId)
    }
    /// Body index by name.
    pub fn body(&self, name: &str) -> Option<BodyId> {
        self.bodies.iter().position(|b| b.name == name).map(BodyId)
    }
    /// Point index by body and name.
    pub fn point(&self, body: BodyId, name: &str) -> Option<PointId> {
        self.points
            .iter()
            .position(|p| p.body == body && p.name == name)
            .map(PointId)
    }
    /// Coordinate names in q order.
    pub fn coordinate_names(&self) -> Vec<String> {
        self.coordinates.iter().map(|c| c.name.clone()).collect()
    }
    /// The inputs as coordinates I (in the order of y) and the other coordinates D
    /// (increasing), and whether they partition q: the inputs distinct and
    /// n = k − nc of them, so that D has nc (forward kinematics factors Ω_q through
    /// Φ_q[:, D], and the reduced formulations solve f'ᵀ M f' through it).
    pub fn input_partition(&self) -> (Vec<usize>, Vec<usize>, bool) {
        let k = self.nq();
        let inputs: Vec<usize> = self.inputs.iter().map(|c| c.0).collect();
        let distinct = inputs
            .iter()
            .enumerate()
            .all(|(i, c)| *c < k && !inputs[..i].contains(c));
        let dependent: Vec<usize> = (0..k).filter(|c| !inputs.contains(c)).collect();
        let partition = distinct && dependent.len() == self.nc() && inputs.len() + self.nc() == k;
        (inputs, dependent, partition)
    }
    /// Pairs (name, value) for error messages.
    pub fn named_configuration(&self, q: &[f64]) -> Vec<(String, f64)> {
        self.coordinates
            .iter()
            .zip(q)
            .map(|(c, &v)| (c.name.clone(), v))
            .collect()
    }
    /// Indices of passive (non-input) coordinates.
    pub fn passive(&self) -> Vec<CoordId> {
        (0..self.nq())
            .filter(|&i| !self.coordinates[i].is_input)
            .map(CoordId)
            .collect()
    }
    /// Total mass of the moving bodies.
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The compile-time shape of a joint: coordinate axes with their sign, other
    /// axes and kinds without, and an origin rotation that is the identity only
    /// when it is exactly the identity.
    #[test]
    fn joint_shape_of_axes_and_origins() {
        let shifted = Pose {
            rot: Pose::<f64>::IDENTITY.rot,
            trans: [0.3, -1.0, 2.0],
        };
        let revolute = |axis| JointKind::Revolute { axis };
        for (axis, want) in [
            ([0.0, 0.0, 1.0], Some((2, 1.0))),
            ([0.0, 0.0, -1.0], Some((2, -1.0))),
            ([-1.0, 0.0, 0.0], Some((0, -1.0))),
            ([0.0, 1.0, 0.0], Some((1, 1.0))),
            ([0.0, 0.6, 0.8], None),
            ([1e-17, 0.0, 1.0], None),
        ] {
            let s = JointShape::of(&revolute(axis), &shifted);
            assert_eq!(s.coordinate_axis, want, "{axis:?}");
            assert!(s.origin_identity);
        }
        let prismatic = JointKind::Prismatic {
            axis: [0.0, 0.0, 1.0],
        };
        assert_eq!(JointShape::of(&prismatic, &shifted).coordinate_axis, None);
        let (s, c) = 1e-9f64.sin_cos();
        let turned = Pose {
            rot: [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
            trans: [0.0; 3],
        };
        assert!(!JointShape::of(&JointKind::Fixed, &turned).origin_identity);
    }
}
