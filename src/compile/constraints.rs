//! Constraints Φ(q) = 0, one block of rows each: the actuator lengths, the loop
//! closures (distance, coincidence), mimic couplings and the Euler-parameter
//! normalisations of spherical joints.

use super::{pos, Compiler};
use crate::description::spec::*;
use crate::error::{Pos, Result};
use crate::model::*;

impl Compiler<'_> {
    /// The constraint blocks in row order: actuators, the declared constraints,
    /// Euler normalisations.
    pub(super) fn constraints(&mut self) -> Result<()> {
        let spec = self.spec;
        for i in 0..self.actuators.len() {
            let name = format!("actuator '{}'", self.actuators[i].name);
            self.push_constraint(name, Constraint::ActuatorLength { actuator: i });
        }
        let mut constraint_names: Vec<(String, Option<Pos>)> = Vec::new();
        for (ci, c) in spec.constraints.iter().enumerate() {
            let name = c
                .name
                .as_ref()
                .map(|n| n.value.clone())
                .unwrap_or_else(|| format!("#{}", ci + 1));
            let el = format!("constraint '{name}'");
            let p = pos(&c.kind);
            // Names, given or default, must be unique (they identify the rows in messages).
            let name_pos = c.name.as_ref().map(pos).unwrap_or(p);
            if let Some((_, first)) = constraint_names.iter().find(|(n, _)| *n == name) {
                let first = match first {
                    Some(fp) => format!("first used at line {}", fp.line),
                    None => format!("the default name of the unnamed constraint {name}"),
                };
                return Err(self.ctx.err(
                name_pos,
                &el,
                format!("duplicate constraint name '{name}' ({first})"),
                Some("give every constraint a distinct `name:` (or leave it out to get the default `#N`)".into()),
            ));
            }
            constraint_names.push((name.clone(), c.name.as_ref().map(pos)));
            self.check_constraint_fields(c, &el, p)?;
            let cons = self.constraint_equation(c, &el, p)?;
            self.push_constraint(el, cons);
        }
        for ji in 0..self.joints.len() {
            if self.joints[ji].kind == JointKind::Spherical {
                let name = format!(
                    "Euler-parameter normalisation of joint '{}'",
                    self.joints[ji].name
                );
                self.push_constraint(name, Constraint::EulerNormalization { joint: JointId(ji) });
            }
        }
        Ok(())
    }

    /// Appends a block at the next free row.
    fn push_constraint(&mut self, name: String, c: Constraint) {
        let r = c.rows();
        self.constraints.push(ConstraintBlock {
            name,
            constraint: c,
            row: self.n_constraints,
        });
        self.n_constraints += r;
    }

    /// Every field that does not belong to the constraint's type is an error,
    /// never ignored.
    fn check_constraint_fields(&self, c: &ConstraintSpec, el: &str, p: Pos) -> Result<()> {
        let (type_name, allowed): (&str, &[&str]) = match c.kind.value {
            ConstraintType::Distance => ("distance", &["a", "b", "length"]),
            ConstraintType::Coincident => ("coincident", &["a", "b", "planar", "normal"]),
            ConstraintType::Mimic => ("mimic", &["coordinate", "leader", "ratio", "offset"]),
        };
        let known = |q: Pos| if q.is_known() { q } else { p };
        let present: [(&str, Option<Pos>); 9] = [
            ("a", c.a.as_ref().map(|r| known(pos(&r.body)))),
            ("b", c.b.as_ref().map(|r| known(pos(&r.body)))),
            ("length", c.length.as_ref().map(|n| known(pos(n)))),
            ("planar", c.planar.map(|_| p)),
            ("normal", c.normal.as_ref().map(|n| known(pos(n)))),
            ("coordinate", c.coordinate.as_ref().map(|n| known(pos(n)))),
            ("leader", c.leader.as_ref().map(|n| known(pos(n)))),
            ("ratio", c.ratio.as_ref().map(|n| known(pos(n)))),
            ("offset", c.offset.as_ref().map(|n| known(pos(n)))),
        ];
        for (field, at) in present {
            if let Some(at) = at {
                if !allowed.contains(&field) {
                    let list: Vec<String> = allowed.iter().map(|f| format!("`{f}`")).collect();
                    return Err(self.ctx.err(
                        at,
                        el,
                        format!("field `{field}` does not apply to a {type_name} constraint"),
                        Some(format!(
                            "remove `{field}`; a {type_name} constraint takes {} (and an optional `name`)",
                            list.join(", ")
                        )),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The equation of a declared constraint.
    fn constraint_equation(&self, c: &ConstraintSpec, el: &str, p: Pos) -> Result<Constraint> {
        let cons = match c.kind.value {
            ConstraintType::Distance => {
                let (a, b) = self.constraint_points(c, el, p)?;
                let Some(l) = &c.length else {
                    return Err(self
                        .ctx
                        .err(p, el, "a distance constraint needs `length`", None));
                };
                let length = self.ctx.num(l, el)?;
                if length <= 0.0 {
                    return Err(self.ctx.err(
                        pos(l),
                        el,
                        format!("length must be positive, got {length}"),
                        Some("for points that coincide use `type: coincident`".into()),
                    ));
                }
                Constraint::Distance { a, b, length }
            }
            ConstraintType::Coincident => {
                let (a, b) = self.constraint_points(c, el, p)?;
                let components = if c.planar == Some(true) {
                    let n = c.normal.as_ref().map(|n| n.value.index()).unwrap_or(2);
                    (0..3).filter(|&i| i != n).collect()
                } else {
                    if let Some(n) = &c.normal {
                        return Err(self.ctx.err(
                            pos(n),
                            el,
                            "`normal` needs `planar: true`",
                            Some("add `planar: true` for a 2-equation (planar) coincidence, or remove `normal` for the 3D one".into()),
                        ));
                    }
                    vec![0, 1, 2]
                };
                Constraint::Coincident { a, b, components }
            }
            ConstraintType::Mimic => {
                let (Some(f), Some(l)) = (&c.coordinate, &c.leader) else {
                    return Err(self.ctx.err(
                        p,
                        el,
                        "a mimic constraint needs `coordinate` (the follower) and `leader`",
                        None,
                    ));
                };
                let follower = self.find_coord(f, el)?;
                let leader = self.find_coord(l, el)?;
                if follower == leader {
                    return Err(self
                        .ctx
                        .err(pos(l), el, "a coordinate cannot mimic itself", None));
                }
                let ratio = c
                    .ratio
                    .as_ref()
                    .map(|r| self.ctx.num(r, el))
                    .transpose()?
                    .unwrap_or(1.0);
                let offset = c
                    .offset
                    .as_ref()
                    .map(|r| self.ctx.num(r, el))
                    .transpose()?
                    .unwrap_or(0.0);
                Constraint::Mimic {
                    follower,
                    leader,
                    ratio,
                    offset,
                }
            }
        };
        Ok(cons)
    }

    /// The two points `a` and `b` of a distance or coincidence, on two bodies.
    fn constraint_points(
        &self,
        c: &ConstraintSpec,
        el: &str,
        p: Pos,
    ) -> Result<(PointId, PointId)> {
        match (&c.a, &c.b) {
            (Some(a), Some(b)) => {
                let pa = self.find_point(a, el)?;
                let pb = self.find_point(b, el)?;
                if self.points[pa.0].body == self.points[pb.0].body {
                    return Err(self.ctx.err(pos(&b.body), el, "both points are on the same body, so the constraint is either always or never satisfied", Some("connect points on two different bodies".into())));
                }
                Ok((pa, pb))
            }
            _ => Err(self.ctx.err(
                p,
                el,
                "needs two points `a: {body: .., point: ..}` and `b: {body: .., point: ..}`",
                None,
            )),
        }
    }
}
