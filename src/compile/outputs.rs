//! Inputs y (a subset of the coordinates) and outputs x (point components,
//! coordinates, body rotations).

use super::{key_pos, pos, Compiler};
use crate::description::spec::*;
use crate::error::{Pos, Result};
use crate::math::Vec3;
use crate::model::*;

impl Compiler<'_> {
    /// The input coordinates, each listed once.
    pub(super) fn inputs(&mut self) -> Result<()> {
        let spec = self.spec;
        for n in &spec.inputs {
            let c = self.find_coord(n, "inputs")?;
            if self.inputs.contains(&c) {
                return Err(self.ctx.err(
                    pos(n),
                    "inputs",
                    format!("coordinate '{}' is listed twice", n.value),
                    None,
                ));
            }
            self.inputs.push(c);
            self.coordinates[c.0].is_input = true;
        }
        Ok(())
    }

    /// The outputs with their names (given or default), each name once.
    pub(super) fn outputs(&mut self) -> Result<()> {
        let spec = self.spec;
        for (oi, o) in spec.outputs.iter().enumerate() {
            let el = format!("output #{}", oi + 1);
            let given = [
                o.point.is_some(),
                o.coordinate.is_some(),
                o.rotation.is_some(),
            ]
            .iter()
            .filter(|x| **x)
            .count();
            let p = Some(output_pos(o))
                .filter(|q| q.is_known())
                .or_else(|| key_pos(self.ctx.src, "outputs"))
                .unwrap_or_default();
            if given != 1 {
                return Err(self.ctx.err(p, &el, "an output needs exactly one of `point` (with `component`), `coordinate` or `rotation`", Some("e.g. `{point: {body: bucket, point: B2}, component: x}`".into())));
            }
            if o.component.is_some() && o.point.is_none() {
                return Err(self.ctx.err(p, &el, "`component` goes with `point`", None));
            }
            let (kind, default_name, is_angle) = self.output_kind(o, &el)?;
            let name = o
                .name
                .as_ref()
                .map(|n| n.value.clone())
                .unwrap_or(default_name);
            if self.outputs.iter().any(|x| x.name == name) {
                return Err(self.ctx.err(
                    p,
                    &el,
                    format!("duplicate output name '{name}'"),
                    Some("give the outputs distinct `name:`s".into()),
                ));
            }
            self.outputs.push(Output {
                name,
                kind,
                is_angle,
            });
        }
        Ok(())
    }

    /// What an output measures, its default name, and whether it is an angle.
    fn output_kind(&self, o: &OutputSpec, el: &str) -> Result<(OutputKind, String, bool)> {
        Ok(if let Some(r) = &o.point {
            let point = self.find_point(r, el)?;
            let Some(comp) = &o.component else {
                return Err(self.ctx.err(
                    pos(&r.point),
                    el,
                    "a point output needs `component: x`, `y` or `z`",
                    None,
                ));
            };
            let axis = comp.value.index();
            (
                OutputKind::PointComponent { point, axis },
                format!(
                    "{}.{}.{}",
                    r.body.value,
                    r.point.value,
                    ["x", "y", "z"][axis]
                ),
                false,
            )
        } else if let Some(c) = &o.coordinate {
            let id = self.find_coord(c, el)?;
            let ang = matches!(self.coordinates[id.0].kind, CoordinateKind::Joint { joint, .. } if matches!(self.joints[joint.0].kind, JointKind::Revolute { .. }));
            (OutputKind::Coordinate(id), c.value.clone(), ang)
        } else {
            let r = o.rotation.as_ref().expect("one is given");
            let body = self.find_body(&r.body, el)?;
            if body == BodyId::GROUND {
                return Err(self
                    .ctx
                    .err(pos(&r.body), el, "the ground does not rotate", None));
            }
            let a = match &r.axis {
                Some(a) => self.ctx.vec3(a, el, "axis")?,
                None => [0.0, 0.0, 1.0],
            };
            let nrm = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
            if nrm < 1e-12 {
                return Err(self
                    .ctx
                    .err(pos(&r.body), el, "the rotation axis is zero", None));
            }
            let axis = [a[0] / nrm, a[1] / nrm, a[2] / nrm];
            let reference = perpendicular(&axis);
            (
                OutputKind::Rotation {
                    body,
                    axis,
                    reference,
                },
                format!("{}.angle", r.body.value),
                true,
            )
        })
    }
}

/// Position of an output: its name, else its point, coordinate or rotation body.
pub(super) fn output_pos(o: &OutputSpec) -> Pos {
    o.name.as_ref().map(pos).unwrap_or_else(|| {
        o.point
            .as_ref()
            .map(|r| pos(&r.body))
            .or(o.coordinate.as_ref().map(pos))
            .or(o.rotation.as_ref().map(|r| pos(&r.body)))
            .unwrap_or_default()
    })
}

fn perpendicular(a: &Vec3<f64>) -> Vec3<f64> {
    // The world axis least aligned with a, projected orthogonal to a.
    let i = (0..3)
        .min_by(|&i, &j| a[i].abs().total_cmp(&a[j].abs()))
        .unwrap_or(0);
    let mut e = [0.0; 3];
    e[i] = 1.0;
    let d = e[0] * a[0] + e[1] * a[1] + e[2] * a[2];
    let u = [e[0] - d * a[0], e[1] - d * a[1], e[2] - d * a[2]];
    let n = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
    [u[0] / n, u[1] / n, u[2] / n]
}
