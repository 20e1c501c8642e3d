//! Frames: the `<origin>` element, rigid transforms of merged links, and the
//! roll-pitch-yaw and quaternion conversions of URDF.

use super::Reader;
use crate::description::spec::*;
use crate::error::Result;
use crate::math::{mat_mul, rpy, Mat3, Vec3};
use roxmltree::Node;
use std::ops::Range;

/// An `<origin>`: the transform and the spec pose (with locations).
pub(super) struct Origin {
    pub(super) tf: Tf,
    pub(super) spec: Option<PoseSpec>,
}

/// A rigid transform with f64 entries.
#[derive(Clone, Copy, Debug)]
pub(super) struct Tf {
    pub(super) rot: Mat3<f64>,
    pub(super) trans: Vec3<f64>,
}

impl Tf {
    pub(super) const IDENTITY: Tf = Tf {
        rot: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        trans: [0.0; 3],
    };
    pub(super) fn point(&self, p: &Vec3<f64>) -> Vec3<f64> {
        let r = &self.rot;
        let mut out = self.trans;
        for i in 0..3 {
            out[i] += r[i][0] * p[0] + r[i][1] * p[1] + r[i][2] * p[2];
        }
        out
    }
    pub(super) fn then(&self, b: &Tf) -> Tf {
        Tf {
            rot: mat_mul(&self.rot, &b.rot),
            trans: self.point(&b.trans),
        }
    }
}

/// Roll, pitch, yaw of R = Rz(yaw) Ry(pitch) Rx(roll).
fn rpy_of(r: &Mat3<f64>) -> Vec3<f64> {
    let sp = (-r[2][0]).clamp(-1.0, 1.0);
    if sp.abs() > 1.0 - 1e-12 {
        [0.0, sp.asin(), (-r[0][1]).atan2(r[1][1])]
    } else {
        [r[2][1].atan2(r[2][2]), sp.asin(), r[1][0].atan2(r[0][0])]
    }
}

/// Rotation matrix of a quaternion (x, y, z, w), normalised.
fn quat_matrix(q: [f64; 4]) -> Option<Mat3<f64>> {
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    if n.is_nan() || n <= 1e-12 {
        return None;
    }
    let (x, y, z, w) = (q[0] / n, q[1] / n, q[2] / n, q[3] / n);
    Some([
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - z * w),
            2.0 * (x * z + y * w),
        ],
        [
            2.0 * (x * y + z * w),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - x * w),
        ],
        [
            2.0 * (x * z - y * w),
            2.0 * (y * z + x * w),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ])
}

impl<'a, 'i> Reader<'a, 'i> {
    pub(super) fn origin(&self, n: Option<Node<'a, 'i>>, el: &str) -> Result<Origin> {
        let Some(o) = n else {
            return Ok(Origin {
                tf: Tf::IDENTITY,
                spec: None,
            });
        };
        self.check_attrs(&o, &["xyz", "rpy", "quat_xyzw"], &[], el)?;
        let mut spec = PoseSpec::default();
        let mut tf = Tf::IDENTITY;
        if let Some(a) = self.attr(&o, "xyz") {
            let (v, l) = self.std_list(&a, 3, el)?;
            tf.trans = [v[0], v[1], v[2]];
            spec.xyz = Some(l);
        }
        let rpy_a = self.attr(&o, "rpy");
        if let Some(a) = self.attr(&o, "quat_xyzw") {
            if rpy_a.is_some() {
                return Err(self.err(
                    &a.range_qname(),
                    el,
                    "both `rpy` and `quat_xyzw` are given",
                    Some("give the orientation one way".into()),
                ));
            }
            let toks = self.tokens(&a);
            let mut q = [0.0; 4];
            if toks.len() != 4 {
                return Err(self.err(
                    &a.range_value(),
                    el,
                    format!("`quat_xyzw` needs 4 numbers (x y z w), got {}", toks.len()),
                    None,
                ));
            }
            for (i, (t, r)) in toks.iter().enumerate() {
                q[i] = self.std_number(t, r, el, "quat_xyzw")?;
            }
            let Some(rot) = quat_matrix(q) else {
                return Err(self.err(&a.range_value(), el, "the quaternion is zero", None));
            };
            let e = rpy_of(&rot);
            tf.rot = rot;
            let nums = e
                .iter()
                .map(|v| self.spanned(NumSpec::Value(*v), &a.range_value()))
                .collect();
            spec.rpy = Some(self.spanned(nums, &a.range_value()));
        } else if let Some(a) = rpy_a {
            let (v, l) = self.std_list(&a, 3, el)?;
            tf.rot = rpy(v[0], v[1], v[2]);
            spec.rpy = Some(l);
        }
        Ok(Origin {
            tf,
            spec: Some(spec),
        })
    }

    /// The spec pose of a transform computed here (a merged link's frame): plain
    /// numbers located at `range`.
    pub(super) fn fixed_pose(&self, tf: &Tf, range: &Range<usize>) -> PoseSpec {
        let e = rpy_of(&tf.rot);
        let xyz = tf
            .trans
            .iter()
            .map(|v| self.spanned(NumSpec::Value(*v), range))
            .collect();
        let rpyv = e
            .iter()
            .map(|v| self.spanned(NumSpec::Value(*v), range))
            .collect();
        PoseSpec {
            xyz: Some(self.spanned(xyz, range)),
            rpy: Some(self.spanned(rpyv, range)),
        }
    }
}
