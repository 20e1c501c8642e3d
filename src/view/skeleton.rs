//! Drawing a body that declares no geometry: segments in the body frame from
//! the body's joint origin to each of its points and to the origins of the
//! joints it carries, so every model shows (the "skeleton" of the body).

use crate::math::Vec3;
use crate::model::{BodyId, Model};

/// Skeleton segments of body `b` in its own frame: from the body origin (its
/// joint origin) to each point on the body and to each child joint's origin;
/// segments shorter than 1e-9 of the longest are dropped. Empty for the ground
/// (body 0) and for bodies with geometry.
pub fn body_skeleton(model: &Model, b: BodyId) -> Vec<(Vec3<f64>, Vec3<f64>)> {
    let body = &model.bodies[b.0];
    if b.0 == 0 || !body.shapes.is_empty() {
        return vec![];
    }
    let ends: Vec<Vec3<f64>> = model
        .points
        .iter()
        .filter(|p| p.body == b)
        .map(|p| p.local)
        .chain(
            model
                .joints
                .iter()
                .filter(|j| j.parent == b)
                .map(|j| j.origin.trans),
        )
        .collect();
    let norm = |v: &Vec3<f64>| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let longest = ends.iter().map(norm).fold(0.0, f64::max);
    ends.into_iter()
        .filter(|e| norm(e) > 1e-9 * longest && longest > 0.0)
        .map(|e| ([0.0; 3], e))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn four_bar_without_geometry_links_reach_their_points_and_joints() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/models/four_bar.yaml");
        let mut m = crate::load_model(path).unwrap();
        assert!(
            body_skeleton(&m, BodyId(1)).is_empty(),
            "a body with geometry"
        );
        for b in &mut m.bodies {
            b.shapes.clear();
        }
        for (b, body) in m.bodies.iter().enumerate().skip(1) {
            let segs = body_skeleton(&m, BodyId(b));
            let n_ends = m.points.iter().filter(|p| p.body.0 == b).count()
                + m.joints.iter().filter(|j| j.parent.0 == b).count();
            assert!(
                !segs.is_empty() && segs.len() <= n_ends,
                "body {}",
                body.name
            );
            for (a, e) in &segs {
                assert_eq!(*a, [0.0; 3]);
                let on_point = m.points.iter().any(|p| p.body.0 == b && p.local == *e);
                let on_joint = m
                    .joints
                    .iter()
                    .any(|j| j.parent.0 == b && j.origin.trans == *e);
                assert!(on_point || on_joint);
            }
        }
        assert!(body_skeleton(&m, BodyId(0)).is_empty());
    }
}
