//! Frames: the `<origin>` element, rigid transforms of merged links, and the
//! roll-pitch-yaw and quaternion conversions of URDF.

use super::Reader;
use crate::description::spec::*;
use crate::error::Result;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use roxmltree::Node;
use std::ops::Range;

/// An `<origin>`: the transform and the spec pose (with locations).
pub(super) struct Origin {
    pub(super) tf: Isometry3<f64>,
    pub(super) spec: Option<PoseSpec>,
}

/// Roll, pitch, yaw of a transform's rotation, R = Rz(yaw) Ry(pitch) Rx(roll).
fn rpy_of(tf: &Isometry3<f64>) -> [f64; 3] {
    let (roll, pitch, yaw) = tf.rotation.euler_angles();
    [roll, pitch, yaw]
}

/// The rotation of a quaternion (x, y, z, w), normalised; `None` if it is zero.
fn unit_quaternion(q: [f64; 4]) -> Option<UnitQuaternion<f64>> {
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    if n.is_nan() || n <= 1e-12 {
        return None;
    }
    Some(UnitQuaternion::from_quaternion(Quaternion::new(
        q[3], q[0], q[1], q[2],
    )))
}

impl<'a, 'i> Reader<'a, 'i> {
    pub(super) fn origin(&self, n: Option<Node<'a, 'i>>, el: &str) -> Result<Origin> {
        let Some(o) = n else {
            return Ok(Origin {
                tf: Isometry3::identity(),
                spec: None,
            });
        };
        self.check_attrs(&o, &["xyz", "rpy", "quat_xyzw"], &[], el)?;
        let mut spec = PoseSpec::default();
        let mut tf = Isometry3::identity();
        if let Some(a) = self.attr(&o, "xyz") {
            let (v, l) = self.std_list(&a, 3, el)?;
            tf.translation = Translation3::new(v[0], v[1], v[2]);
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
            let Some(rot) = unit_quaternion(q) else {
                return Err(self.err(&a.range_value(), el, "the quaternion is zero", None));
            };
            tf.rotation = rot;
            let e = rpy_of(&tf);
            let nums = e
                .iter()
                .map(|v| self.spanned(NumSpec::Value(*v), &a.range_value()))
                .collect();
            spec.rpy = Some(self.spanned(nums, &a.range_value()));
        } else if let Some(a) = rpy_a {
            let (v, l) = self.std_list(&a, 3, el)?;
            tf.rotation = UnitQuaternion::from_euler_angles(v[0], v[1], v[2]);
            spec.rpy = Some(l);
        }
        Ok(Origin {
            tf,
            spec: Some(spec),
        })
    }

    /// The spec pose of a transform computed here (a merged link's frame): plain
    /// numbers located at `range`.
    pub(super) fn fixed_pose(&self, tf: &Isometry3<f64>, range: &Range<usize>) -> PoseSpec {
        let e = rpy_of(tf);
        let xyz = tf
            .translation
            .vector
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
