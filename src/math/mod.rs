//! Small fixed-size 3D algebra generic over the scalar, so kinematics is written
//! once and evaluated in f64, first-order dual vectors and second-order duals.

pub mod jet;
pub mod linalg;
pub mod planar;
pub mod spatial;

use num_dual::DualNum;
use std::fmt::Debug;
use std::ops::{Add, AddAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// The scalar bound of all kinematic code: f64 or a dual number over f64.
///
/// Implemented for every num-dual number type (`f64`, `Dual64`, `Dual2_64`,
/// `HyperDual64`, `DualSVec64<N>`, ...) and for the flat [`crate::math::jet::Jet`] used by
/// the chunked Jacobian pass.
pub trait Real:
    Copy
    + Debug
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
{
    /// A constant.
    fn cst(x: f64) -> Self;
    /// The real part.
    fn value(&self) -> f64;
    /// (sin x, cos x).
    fn sin_cos(self) -> (Self, Self);
    /// √x.
    fn sqrt(self) -> Self;
    /// atan2(self, x).
    fn atan2(self, x: Self) -> Self;
    /// 0.
    #[inline]
    fn zero() -> Self {
        Self::cst(0.0)
    }
    /// 1.
    #[inline]
    fn one() -> Self {
        Self::cst(1.0)
    }
}

impl<T: DualNum<Primitive = f64> + Copy + Send + Sync> Real for T {
    #[inline]
    fn cst(x: f64) -> Self {
        T::from(x)
    }
    #[inline]
    fn value(&self) -> f64 {
        self.re()
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        DualNum::sin_cos(&self)
    }
    #[inline]
    fn sqrt(self) -> Self {
        DualNum::sqrt(&self)
    }
    #[inline]
    fn atan2(self, x: Self) -> Self {
        DualNum::atan2(&self, x)
    }
}

/// A 3-vector.
pub type Vec3<D> = [D; 3];
/// A 3x3 matrix, row-major: `m[row][col]`.
pub type Mat3<D> = [[D; 3]; 3];

/// A rigid pose with scalar type D: `x_world = rot * x_local + trans`. With f64
/// entries it is also the pose of joint frames and shapes in the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose<D> {
    /// Rotation matrix.
    pub rot: Mat3<D>,
    /// Translation.
    pub trans: Vec3<D>,
}

impl Pose<f64> {
    /// The identity pose.
    pub const IDENTITY: Pose<f64> = Pose {
        rot: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        trans: [0.0; 3],
    };
}

/// Set-up code (the compiler, the URDF reader) composes f64 frames with nalgebra's
/// [`Isometry3`](nalgebra::Isometry3); the kinematic passes use [`Pose`], generic over
/// the scalar. These are the only conversions between the two.
impl From<&nalgebra::Isometry3<f64>> for Pose<f64> {
    fn from(tf: &nalgebra::Isometry3<f64>) -> Self {
        let m = tf.rotation.to_rotation_matrix();
        let m = m.matrix();
        let t = &tf.translation.vector;
        Pose {
            rot: [
                [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
                [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
                [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
            ],
            trans: [t.x, t.y, t.z],
        }
    }
}

impl Pose<f64> {
    /// The pose of a translation `xyz` and URDF fixed-axis roll-pitch-yaw angles,
    /// R = Rz(yaw) Ry(pitch) Rx(roll) (nalgebra's `UnitQuaternion::from_euler_angles`).
    /// A turn about one axis alone (the other two angles zero, as most joint origins
    /// have it) is the elementary rotation, with its exact zeros and one: so a frame
    /// turned about z keeps a planar model planar ([`crate::model::Model::plane`]).
    pub fn from_xyz_rpy(xyz: &Vec3<f64>, rpy: &Vec3<f64>) -> Self {
        let single = (0..3).find(|&k| (0..3).all(|m| m == k || rpy[m] == 0.0));
        if let Some(k) = single {
            return Pose {
                rot: elementary_rotation(k, rpy[k]),
                trans: *xyz,
            };
        }
        let tf = nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::new(xyz[0], xyz[1], xyz[2]),
            nalgebra::UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
        );
        Pose::from(&tf)
    }
}

impl<D: Real> Pose<D> {
    /// Identity.
    pub fn identity() -> Self {
        let z = D::zero();
        let o = D::one();
        Pose {
            rot: [[o, z, z], [z, o, z], [z, z, o]],
            trans: [z; 3],
        }
    }

    /// Lift an f64 pose.
    pub fn from_f64(rot: &Mat3<f64>, trans: &Vec3<f64>) -> Self {
        Pose {
            rot: rot.map(|r| r.map(D::cst)),
            trans: trans.map(D::cst),
        }
    }

    /// World position of a body-fixed point given in f64 local coordinates.
    #[inline]
    pub fn point(&self, local: &Vec3<f64>) -> Vec3<D> {
        let mut out = self.trans;
        for (i, o) in out.iter_mut().enumerate() {
            *o += self.rot[i][0] * local[0] + self.rot[i][1] * local[1] + self.rot[i][2] * local[2];
        }
        out
    }
}

/// a·b
#[inline]
pub fn dot<D: Real>(a: &Vec3<D>, b: &Vec3<D>) -> D {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// a − b
#[inline]
pub fn sub<D: Real>(a: &Vec3<D>, b: &Vec3<D>) -> Vec3<D> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// A (dual) · B (f64)
#[inline]
pub fn mat_mul_f<D: Real>(a: &Mat3<D>, b: &Mat3<f64>) -> Mat3<D> {
    let mut out = [[D::zero(); 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    out
}

/// A · B
#[inline]
pub fn mat_mul<D: Real>(a: &Mat3<D>, b: &Mat3<D>) -> Mat3<D> {
    let mut out = [[D::zero(); 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    out
}

/// A (dual) · v (f64)
#[inline]
pub fn mat_vec_f<D: Real>(a: &Mat3<D>, v: &Vec3<f64>) -> Vec3<D> {
    [
        a[0][0] * v[0] + a[0][1] * v[1] + a[0][2] * v[2],
        a[1][0] * v[0] + a[1][1] * v[1] + a[1][2] * v[2],
        a[2][0] * v[0] + a[2][1] * v[1] + a[2][2] * v[2],
    ]
}

/// A · v
#[inline]
pub fn mat_vec<D: Real>(a: &Mat3<D>, v: &Vec3<D>) -> Vec3<D> {
    [
        a[0][0] * v[0] + a[0][1] * v[1] + a[0][2] * v[2],
        a[1][0] * v[0] + a[1][1] * v[1] + a[1][2] * v[2],
        a[2][0] * v[0] + a[2][1] * v[1] + a[2][2] * v[2],
    ]
}

/// The rotation by `angle` about coordinate axis `k` (0, 1, 2: x, y, z), with exact
/// zeros off its plane and an exact one on the axis.
pub fn elementary_rotation(k: usize, angle: f64) -> Mat3<f64> {
    let (s, c) = angle.sin_cos();
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    let mut r = [[0.0; 3]; 3];
    r[k][k] = 1.0;
    r[i][i] = c;
    r[i][j] = -s;
    r[j][i] = s;
    r[j][j] = c;
    r
}

/// Rotation by angle θ about the unit axis a (Rodrigues):
/// `R = I + sin θ [a]× + (1 − cos θ) [a]×²`.
#[inline]
pub fn axis_angle<D: Real>(a: &Vec3<f64>, theta: D) -> Mat3<D> {
    let (s, c) = theta.sin_cos();
    let one = D::one();
    let t = one - c;
    let [x, y, z] = *a;
    [
        [c + t * (x * x), t * (x * y) - s * z, t * (x * z) + s * y],
        [t * (x * y) + s * z, c + t * (y * y), t * (y * z) - s * x],
        [t * (x * z) - s * y, t * (y * z) + s * x, c + t * (z * z)],
    ]
}

/// Rotation matrix of Euler parameters e = (e0, e1, e2, e3) (unit quaternion
/// w, x, y, z): `R = (2e0² − 1) I + 2(ẽ ẽᵀ + e0 [ẽ]×)`, exact on eᵀe = 1.
#[inline]
pub fn euler_parameters<D: Real>(e: &[D; 4]) -> Mat3<D> {
    let [e0, e1, e2, e3] = *e;
    let two = D::cst(2.0);
    let d = two * e0 * e0 - D::one();
    [
        [
            d + two * e1 * e1,
            two * (e1 * e2 - e0 * e3),
            two * (e1 * e3 + e0 * e2),
        ],
        [
            two * (e1 * e2 + e0 * e3),
            d + two * e2 * e2,
            two * (e2 * e3 - e0 * e1),
        ],
        [
            two * (e1 * e3 - e0 * e2),
            two * (e2 * e3 + e0 * e1),
            d + two * e3 * e3,
        ],
    ]
}

/// Transpose.
pub fn transpose<D: Copy>(a: &Mat3<D>) -> Mat3<D> {
    [
        [a[0][0], a[1][0], a[2][0]],
        [a[0][1], a[1][1], a[2][1]],
        [a[0][2], a[1][2], a[2][2]],
    ]
}

/// Cross product a × b.
pub fn cross<D: Real>(a: &Vec3<D>, b: &Vec3<D>) -> Vec3<D> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Eigenvalues of a symmetric 3x3 matrix (ascending), by the trigonometric method.
pub fn sym_eigenvalues(a: &Mat3<f64>) -> [f64; 3] {
    let p1 = a[0][1].powi(2) + a[0][2].powi(2) + a[1][2].powi(2);
    let q = (a[0][0] + a[1][1] + a[2][2]) / 3.0;
    if p1 <= 1e-300 {
        let mut e = [a[0][0], a[1][1], a[2][2]];
        e.sort_by(f64::total_cmp);
        return e;
    }
    let p2 = (a[0][0] - q).powi(2) + (a[1][1] - q).powi(2) + (a[2][2] - q).powi(2) + 2.0 * p1;
    let p = (p2 / 6.0).sqrt();
    let mut b = *a;
    for (i, row) in b.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (*v - if i == j { q } else { 0.0 }) / p;
        }
    }
    let det = b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1])
        - b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0])
        + b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]);
    let r = (det / 2.0).clamp(-1.0, 1.0);
    let phi = r.acos() / 3.0;
    let e1 = q + 2.0 * p * phi.cos();
    let e3 = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
    let e2 = 3.0 * q - e1 - e3;
    let mut e = [e1, e2, e3];
    e.sort_by(f64::total_cmp);
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A roll, pitch or yaw alone gives the elementary rotation: the quaternion
    /// path's matrix to 1e-15, with exact zeros off the plane and an exact one on the
    /// axis; mixed angles keep the quaternion path.
    #[test]
    fn single_axis_rpy_is_the_exact_elementary_rotation() {
        for k in 0..3 {
            for angle in [0.0, 0.3, -std::f64::consts::FRAC_PI_2, 2.9] {
                let mut rpy = [0.0; 3];
                rpy[k] = angle;
                let p = Pose::from_xyz_rpy(&[0.1, 0.2, 0.3], &rpy);
                let q = nalgebra::UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]);
                let m = q.to_rotation_matrix();
                for a in 0..3 {
                    for b in 0..3 {
                        let d = (p.rot[a][b] - m[(a, b)]).abs();
                        assert!(
                            d < 1e-15,
                            "axis {k}, angle {angle}: [{a}][{b}] off by {d:e}"
                        );
                    }
                    let unit = if a == k { 1.0 } else { 0.0 };
                    assert_eq!((p.rot[k][a], p.rot[a][k]), (unit, unit), "axis {k}");
                }
                assert_eq!(p.trans, [0.1, 0.2, 0.3]);
            }
        }
        let mixed = Pose::from_xyz_rpy(&[0.0; 3], &[0.2, 0.0, 0.4]);
        let q = nalgebra::UnitQuaternion::from_euler_angles(0.2, 0.0, 0.4);
        assert_eq!(mixed.rot[0][0], q.to_rotation_matrix()[(0, 0)]);
    }

    #[test]
    fn rotations_are_orthonormal() {
        let a = [0.48, 0.6, 0.64];
        let r = axis_angle(&a, 0.7);
        let rtr = mat_mul(&transpose(&r), &r);
        for (i, row) in rtr.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                assert!((v - if i == j { 1.0f64 } else { 0.0 }).abs() < 1e-15);
            }
        }
        // Euler parameters of the same rotation agree with Rodrigues.
        let h = 0.35f64;
        let e = [h.cos(), a[0] * h.sin(), a[1] * h.sin(), a[2] * h.sin()];
        let re = euler_parameters(&e);
        for i in 0..3 {
            for j in 0..3 {
                assert!((re[i][j] - r[i][j]).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn eigenvalues() {
        let a = [[2.0, 1.0, 0.0], [1.0, 2.0, 0.0], [0.0, 0.0, 5.0]];
        let e = sym_eigenvalues(&a);
        assert!(
            (e[0] - 1.0).abs() < 1e-12 && (e[1] - 3.0).abs() < 1e-12 && (e[2] - 5.0).abs() < 1e-12
        );
    }
}
