//! Bodies and their points: the ground (with its points and geometry) and every
//! declared body with its mass, centre of mass, inertia, points and shapes.

use super::inertia::compile_inertia;
use super::shapes::compile_shapes;
use super::{pos, Compiler};
use crate::description::spec::*;
use crate::error::{did_you_mean, Result};
use crate::model::*;

impl Compiler<'_> {
    /// The ground's points and geometry (its body and `origin` point exist from
    /// the start).
    pub(super) fn ground(&mut self) -> Result<()> {
        let spec = self.spec;
        if let Some(g) = &spec.ground {
            let mut pts: Vec<_> = g.points.iter().collect();
            pts.sort_by_key(|(k, _)| (k.referenced.line(), k.referenced.column()));
            for (k, v) in pts {
                if k.value == "origin" {
                    return Err(self.ctx.err(
                        pos(k),
                        "ground",
                        "the point name 'origin' is reserved (every body has it)",
                        Some("choose another name".into()),
                    ));
                }
                self.points.push(Point {
                    name: k.value.clone(),
                    body: BodyId::GROUND,
                    local: self
                        .ctx
                        .vec3(v, &format!("ground point '{}'", k.value), "point")?,
                });
            }
            self.bodies[0].shapes = compile_shapes(&self.ctx, &g.geometry, "ground")?;
        }

        Ok(())
    }

    /// The declared bodies, each with its `origin` point and its named points.
    pub(super) fn bodies(&mut self) -> Result<()> {
        let spec = self.spec;
        for b in &spec.bodies {
            let el = format!("body '{}'", b.name.value);
            if b.name.value == "ground" {
                return Err(self.ctx.err(
                    pos(&b.name),
                    &el,
                    "'ground' is the fixed frame and cannot be declared as a body",
                    Some("rename the body, or put ground points under `ground: points:`".into()),
                ));
            }
            if let Some(i) = self.bodies.iter().position(|x| x.name == b.name.value) {
                let first = self.body_pos[i];
                return Err(self.ctx.err(
                    pos(&b.name),
                    &el,
                    format!(
                        "duplicate body name (first declared at line {})",
                        first.line
                    ),
                    Some("body names must be unique".into()),
                ));
            }
            let mass = self.ctx.num(&b.mass, &el)?;
            if mass <= 0.0 {
                return Err(self.ctx.err(pos(&b.mass), &el, format!("mass must be positive, got {mass}"), Some("give the body's mass in kg; a massless link can be merged into its neighbour with a fixed joint".into())));
            }
            let com = match &b.com {
                Some(c) => self.ctx.vec3(c, &el, "com")?,
                None => [0.0; 3],
            };
            let inertia = compile_inertia(&self.ctx, &b.inertia, &el, pos(&b.name))?;
            let id = BodyId(self.bodies.len());
            let mut pts: Vec<_> = b.points.iter().collect();
            pts.sort_by_key(|(k, _)| (k.referenced.line(), k.referenced.column()));
            self.points.push(Point {
                name: "origin".into(),
                body: id,
                local: [0.0; 3],
            });
            for (k, v) in pts {
                if k.value == "origin" {
                    return Err(self.ctx.err(
                        pos(k),
                        &el,
                        "the point name 'origin' is reserved (it is the body frame origin)",
                        Some("choose another name".into()),
                    ));
                }
                self.points.push(Point {
                    name: k.value.clone(),
                    body: id,
                    local: self
                        .ctx
                        .vec3(v, &format!("point '{}' of {el}", k.value), "point")?,
                });
            }
            let shapes = compile_shapes(&self.ctx, &b.geometry, &el)?;
            self.bodies.push(Body {
                name: b.name.value.clone(),
                mass,
                com,
                inertia,
                parent_joint: None,
                shapes,
            });
            self.body_pos.push(pos(&b.name));
        }
        Ok(())
    }

    /// A body by name (with a located error naming the bodies).
    pub(super) fn find_body(&self, n: &Name, el: &str) -> Result<BodyId> {
        self.bodies
            .iter()
            .position(|b| b.name == n.value)
            .map(BodyId)
            .ok_or_else(|| {
                let body_names: Vec<&str> = self.bodies.iter().map(|b| b.name.as_str()).collect();
                let help = did_you_mean(&n.value, body_names.iter().copied())
                    .map(|d| format!("did you mean '{d}'?"))
                    .unwrap_or_else(|| format!("declared bodies: {}", body_names.join(", ")));
                self.ctx.err(
                    pos(n),
                    el,
                    format!("unknown body '{}'", n.value),
                    Some(help),
                )
            })
    }

    /// A point of a body by name (with a located error naming the body's points).
    pub(super) fn find_point(&self, r: &PointRef, el: &str) -> Result<PointId> {
        let b = self.find_body(&r.body, el)?;
        self.points
            .iter()
            .position(|p| p.body == b && p.name == r.point.value)
            .map(PointId)
            .ok_or_else(|| {
                let names: Vec<&str> = self
                    .points
                    .iter()
                    .filter(|p| p.body == b)
                    .map(|p| p.name.as_str())
                    .collect();
                let help = did_you_mean(&r.point.value, names.iter().copied())
                    .map(|d| format!("did you mean '{d}'?"))
                    .unwrap_or_else(|| {
                        format!("points of '{}': {}", r.body.value, names.join(", "))
                    });
                self.ctx.err(
                    pos(&r.point),
                    el,
                    format!("body '{}' has no point '{}'", r.body.value, r.point.value),
                    Some(help),
                )
            })
    }
}
