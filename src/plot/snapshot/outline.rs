//! x–y outlines of body shapes for the snapshot composite.

use crate::math::Pose;
use crate::model::Shape;

/// The x–y projection of body point `p` (body coordinates) at `pose`.
pub(crate) fn world(pose: &Pose<f64>, p: &[f64; 3]) -> (f64, f64) {
    let w = pose.point(p);
    (w[0], w[1])
}

/// The x–y projection of `p` given in a shape frame `local` on a body at `body`.
fn compose(body: &Pose<f64>, local: &Pose<f64>, p: &[f64; 3]) -> (f64, f64) {
    world(body, &local.point(p))
}

/// `n` points on the circle of centre `c` and radius `r`.
fn circle_points(c: (f64, f64), r: f64, n: usize) -> impl Iterator<Item = (f64, f64)> {
    (0..n).map(move |k| {
        let a = std::f64::consts::TAU * k as f64 / n as f64;
        (c.0 + r * a.cos(), c.1 + r * a.sin())
    })
}

/// Convex hull (Andrew's monotone chain), counter-clockwise.
pub(crate) fn convex_hull(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    pts.retain(|p| p.0.is_finite() && p.1.is_finite());
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut lower: Vec<(f64, f64)> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0.0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<(f64, f64)> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0.0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// The x–y projection of a shape on a body at `pose`, as a convex polygon.
pub(crate) fn shape_outline(pose: &Pose<f64>, shape: &Shape) -> Vec<(f64, f64)> {
    let pts: Vec<(f64, f64)> = match shape {
        Shape::Cuboid {
            half_extents: h,
            pose: sp,
        } => {
            let mut v = Vec::with_capacity(8);
            for sx in [-1.0, 1.0] {
                for sy in [-1.0, 1.0] {
                    for sz in [-1.0, 1.0] {
                        v.push(compose(pose, sp, &[sx * h[0], sy * h[1], sz * h[2]]));
                    }
                }
            }
            v
        }
        Shape::Ball { radius, pose: sp } => {
            circle_points(compose(pose, sp, &[0.0; 3]), *radius, 40).collect()
        }
        Shape::Capsule { a, b, radius } => {
            let (pa, pb) = (world(pose, a), world(pose, b));
            circle_points(pa, *radius, 32)
                .chain(circle_points(pb, *radius, 32))
                .collect()
        }
        Shape::Cylinder {
            radius,
            length,
            pose: sp,
        } => {
            let mut v = Vec::with_capacity(64);
            for z in [-0.5 * length, 0.5 * length] {
                for k in 0..32 {
                    let a = std::f64::consts::TAU * k as f64 / 32.0;
                    v.push(compose(pose, sp, &[radius * a.cos(), radius * a.sin(), z]));
                }
            }
            v
        }
    };
    convex_hull(pts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_of_square_with_interior_point() {
        let h = convex_hull(vec![
            (0.0, 0.0),
            (1.0, 0.0),
            (0.5, 0.5),
            (1.0, 1.0),
            (0.0, 1.0),
        ]);
        assert_eq!(h.len(), 4);
    }
}
