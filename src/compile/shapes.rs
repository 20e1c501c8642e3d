//! Collision shapes of a body: boxes, spheres, cylinders and capsules with their
//! poses.

use super::{pos, Ctx};
use crate::description::spec::*;
use crate::error::{Pos, Result};
use crate::model::*;

pub(super) fn compile_shapes(ctx: &Ctx, geo: &[GeometrySpec], el: &str) -> Result<Vec<Shape>> {
    let mut out = Vec::new();
    for g in geo {
        let p = pos(&g.shape);
        let positive = |n: &Option<Num>, what: &str| -> Result<f64> {
            let Some(n) = n else {
                return Err(ctx.err(p, el, format!("this shape needs `{what}`"), None));
            };
            let v = ctx.num(n, el)?;
            if v <= 0.0 {
                return Err(ctx.err(
                    pos(n),
                    el,
                    format!("`{what}` must be positive, got {v}"),
                    None,
                ));
            }
            Ok(v)
        };
        // Fields that do not belong to the shape are errors, never ignored.
        let (shape_name, allowed): (&str, &[&str]) = match g.shape.value {
            ShapeType::Box => ("box", &["size", "origin"]),
            ShapeType::Sphere => ("sphere", &["radius", "origin"]),
            ShapeType::Cylinder => ("cylinder", &["radius", "length", "origin"]),
            ShapeType::Capsule => ("capsule", &["from", "to", "radius"]),
        };
        let known = |q: Pos| if q.is_known() { q } else { p };
        let origin_pos = g.origin.as_ref().map(|o| {
            o.xyz
                .as_ref()
                .or(o.rpy.as_ref())
                .map(|l| known(pos(l)))
                .unwrap_or(p)
        });
        let present: [(&str, Option<Pos>); 6] = [
            ("size", g.size.as_ref().map(|l| known(pos(l)))),
            ("radius", g.radius.as_ref().map(|n| known(pos(n)))),
            ("length", g.length.as_ref().map(|n| known(pos(n)))),
            ("from", g.from.as_ref().map(|l| known(pos(l)))),
            ("to", g.to.as_ref().map(|l| known(pos(l)))),
            ("origin", origin_pos),
        ];
        for (field, at) in present {
            if let Some(at) = at {
                if !allowed.contains(&field) {
                    let list: Vec<String> = allowed.iter().map(|f| format!("`{f}`")).collect();
                    let help = if g.shape.value == ShapeType::Capsule && field == "origin" {
                        "a capsule is placed by `from`/`to`; remove `origin` and give the segment end points in the body frame".to_string()
                    } else {
                        format!("remove `{field}`; a {shape_name} takes {}", list.join(", "))
                    };
                    return Err(ctx.err(
                        at,
                        el,
                        format!("field `{field}` does not apply to a {shape_name}"),
                        Some(help),
                    ));
                }
            }
        }
        let shape = match g.shape.value {
            ShapeType::Box => {
                let Some(s) = &g.size else {
                    return Err(ctx.err(p, el, "a box needs `size: [lx, ly, lz]`", None));
                };
                let s = ctx.vec3(s, el, "size")?;
                if s.iter().any(|v| *v <= 0.0) {
                    return Err(ctx.err(p, el, "box sizes must be positive", None));
                }
                Shape::Cuboid {
                    half_extents: [s[0] / 2.0, s[1] / 2.0, s[2] / 2.0],
                    pose: ctx.pose(&g.origin, el)?,
                }
            }
            ShapeType::Sphere => Shape::Ball {
                radius: positive(&g.radius, "radius")?,
                pose: ctx.pose(&g.origin, el)?,
            },
            ShapeType::Cylinder => Shape::Cylinder {
                radius: positive(&g.radius, "radius")?,
                length: positive(&g.length, "length")?,
                pose: ctx.pose(&g.origin, el)?,
            },
            ShapeType::Capsule => {
                let (Some(a), Some(b)) = (&g.from, &g.to) else {
                    return Err(ctx.err(
                        p,
                        el,
                        "a capsule needs `from: [..]`, `to: [..]` and `radius`",
                        None,
                    ));
                };
                Shape::Capsule {
                    a: ctx.vec3(a, el, "from")?,
                    b: ctx.vec3(b, el, "to")?,
                    radius: positive(&g.radius, "radius")?,
                }
            }
        };
        out.push(shape);
    }
    Ok(out)
}
