//! Joints: their kind, axis, coordinates, limits and initial values, and the tree
//! they form, rooted at ground, in parent-before-child order.

use super::{limits_pair, pos, Compiler, CoordDecl};
use crate::description::spec::*;
use crate::error::{Pos, Result};
use crate::model::*;
use std::collections::HashSet;

impl Compiler<'_> {
    /// The joints: a tree rooted at ground, ordered parents before children.
    pub(super) fn joints(&mut self) -> Result<()> {
        let spec = self.spec;
        let mut raw_joints: Vec<(Joint, Pos)> = Vec::new();
        for j in &spec.joints {
            self.joint(j, &mut raw_joints)?;
        }
        for (i, b) in self.bodies.iter().enumerate().skip(1) {
            if !raw_joints.iter().any(|(j, _)| j.child == BodyId(i)) {
                return Err(self.ctx.err(
                self.body_pos[i],
                format!("body '{}'", b.name),
                "no joint has this body as its child, so it is not connected to ground",
                Some("add a joint with `child:` this body (a `fixed` joint if it does not move relative to its parent)".into()),
            ));
            }
        }
        self.order_joints(raw_joints)
    }

    /// One joint, with the declarations of its coordinates, appended to
    /// `raw_joints` (in file order).
    fn joint(&mut self, j: &JointSpec, raw_joints: &mut Vec<(Joint, Pos)>) -> Result<()> {
        let el = format!("joint '{}'", j.name.value);
        if let Some((_, p)) = raw_joints.iter().find(|(x, _)| x.name == j.name.value) {
            return Err(self.ctx.err(
                pos(&j.name),
                &el,
                format!("duplicate joint name (first declared at line {})", p.line),
                Some("joint names must be unique".into()),
            ));
        }
        let parent = self.find_body(&j.parent, &el)?;
        let child = self.find_body(&j.child, &el)?;
        if child == BodyId::GROUND {
            return Err(self.ctx.err(
                pos(&j.child),
                &el,
                "ground cannot be the child of a joint",
                Some("swap parent and child: the tree is rooted at ground".into()),
            ));
        }
        if parent == child {
            return Err(self.ctx.err(
                pos(&j.child),
                &el,
                "a joint cannot connect a body to itself",
                None,
            ));
        }
        if let Some((other, _)) = raw_joints.iter().find(|(x, _)| x.child == child) {
            return Err(self.ctx.err(
                pos(&j.child),
                &el,
                format!("body '{}' is already the child of joint '{}'; the joints must form a tree (one parent per body)", j.child.value, other.name),
                Some("close kinematic loops with a `constraints:` entry (coincident or distance) instead of a second joint".into()),
            ));
        }
        let origin = self.ctx.pose(&j.origin, &el)?;
        let kind = self.joint_kind(j, &el)?;
        let jid = JointId(raw_joints.len());
        let names = self.joint_coordinate_names(j, &kind, &el)?;
        let limits = match &j.limits {
            Some(l) => {
                if kind.ncoords() != 1 {
                    return Err(self.ctx.err(
                        pos(l),
                        &el,
                        "limits are only supported on revolute and prismatic joints",
                        None,
                    ));
                }
                Some(limits_pair(&self.ctx, l, &el)?)
            }
            None => None,
        };
        let initial = self.joint_initial(j, &names, &el)?;
        for (dof, (n, init)) in names.iter().zip(initial).enumerate() {
            self.coord_decls.push(CoordDecl {
                name: n.value.clone(),
                pos: pos(*n),
                kind: CoordinateKind::Joint { joint: jid, dof },
                limits,
                initial: init,
            });
        }
        raw_joints.push((
            Joint {
                name: j.name.value.clone(),
                kind,
                parent,
                child,
                origin,
                coords: Vec::new(),
                shape: JointShape::of(&kind, &origin),
            },
            pos(&j.name),
        ));
        Ok(())
    }

    /// The kind of a joint with its unit axis.
    fn joint_kind(&self, j: &JointSpec, el: &str) -> Result<JointKind> {
        let kind = match j.kind.value {
            JointType::Revolute | JointType::Prismatic => {
                let Some(a) = &j.axis else {
                    return Err(self.ctx.err(
                        pos(&j.kind),
                        el,
                        "a revolute or prismatic joint needs an `axis`",
                        Some("add e.g. `axis: [0, 0, 1]`".into()),
                    ));
                };
                let a = self.ctx.vec3(a, el, "axis")?;
                let nrm = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
                if nrm < 1e-12 {
                    return Err(self.ctx.err(
                        pos(j.axis.as_ref().expect("checked")),
                        el,
                        "the axis is zero",
                        Some("give a nonzero direction".into()),
                    ));
                }
                let axis = [a[0] / nrm, a[1] / nrm, a[2] / nrm];
                if j.kind.value == JointType::Revolute {
                    JointKind::Revolute { axis }
                } else {
                    JointKind::Prismatic { axis }
                }
            }
            JointType::Fixed => JointKind::Fixed,
            JointType::Spherical => JointKind::Spherical,
        };
        if !matches!(
            kind,
            JointKind::Revolute { .. } | JointKind::Prismatic { .. }
        ) {
            if let Some(a) = &j.axis {
                return Err(self.ctx.err(
                    pos(a),
                    el,
                    "this joint type takes no `axis`",
                    Some("remove it".into()),
                ));
            }
        }
        Ok(kind)
    }

    /// The names of a joint's coordinates: none, one, or four Euler parameters.
    fn joint_coordinate_names<'j>(
        &self,
        j: &'j JointSpec,
        kind: &JointKind,
        el: &str,
    ) -> Result<Vec<&'j Name>> {
        let names: Vec<&Name> = match (kind.ncoords(), &j.coordinate, &j.coordinates) {
            (0, None, None) => vec![],
            (0, Some(c), _) => return Err(self.ctx.err(pos(c), el, "a fixed joint has no coordinate", Some("remove `coordinate`".into()))),
            (0, _, Some(c)) => return Err(self.ctx.err(pos(c), el, "a fixed joint has no coordinates", Some("remove `coordinates`".into()))),
            (1, Some(c), None) => vec![c],
            (1, None, Some(c)) if c.value.len() == 1 => vec![&c.value[0]],
            (1, _, _) => return Err(self.ctx.err(pos(&j.name), el, "a revolute or prismatic joint needs exactly one `coordinate: NAME`", None)),
            (4, None, Some(c)) if c.value.len() == 4 => c.value.iter().collect(),
            (_, _, _) => return Err(self.ctx.err(pos(&j.name), el, "a spherical joint needs `coordinates: [e0, e1, e2, e3]` (four Euler parameter names)", None)),
        };
        Ok(names)
    }

    /// The initial values of a joint's coordinates (none given: `None` each).
    fn joint_initial(&self, j: &JointSpec, names: &[&Name], el: &str) -> Result<Vec<Option<f64>>> {
        let initial: Vec<Option<f64>> = match &j.initial {
            None => vec![None; names.len()],
            Some(NumList1::One(n)) if names.len() == 1 => vec![Some(self.ctx.num(n, el)?)],
            Some(NumList1::Many(l)) if l.value.len() == names.len() => self
                .ctx
                .list(l, names.len(), el, "initial")?
                .into_iter()
                .map(Some)
                .collect(),
            Some(NumList1::One(n)) => {
                return Err(self.ctx.err(
                    pos(n),
                    el,
                    format!("`initial` needs {} values for this joint", names.len()),
                    None,
                ))
            }
            Some(NumList1::Many(l)) => {
                return Err(self.ctx.err(
                    pos(l),
                    el,
                    format!(
                        "`initial` needs {} value(s) for this joint, got {}",
                        names.len(),
                        l.value.len()
                    ),
                    None,
                ))
            }
        };
        Ok(initial)
    }

    /// Orders the joints parents before children (bodies in a cycle not containing
    /// ground are unreachable), renumbers the joint coordinates, and sets the
    /// parent joint of every body.
    fn order_joints(&mut self, raw_joints: Vec<(Joint, Pos)>) -> Result<()> {
        // Topological order from ground; bodies in a cycle not containing ground are unreachable.
        let mut order: Vec<usize> = Vec::new();
        let mut reached: HashSet<BodyId> = HashSet::from([BodyId::GROUND]);
        loop {
            let before = order.len();
            for (i, (j, _)) in raw_joints.iter().enumerate() {
                if !order.contains(&i) && reached.contains(&j.parent) {
                    order.push(i);
                    reached.insert(j.child);
                }
            }
            if order.len() == raw_joints.len() {
                break;
            }
            if order.len() == before {
                let (j, p) = raw_joints
                    .iter()
                    .enumerate()
                    .find(|(i, _)| !order.contains(i))
                    .map(|(_, x)| x)
                    .expect("some joint is unordered");
                return Err(self.ctx.err(
                *p,
                format!("joint '{}'", j.name),
                format!("body '{}' is not connected to ground: its chain of parents forms a loop", self.bodies[j.parent.0].name),
                Some("the joints must form a tree rooted at ground; close loops with `constraints:` instead".into()),
            ));
            }
        }
        let mut old_to_new = vec![0; raw_joints.len()];
        for (new, &old) in order.iter().enumerate() {
            old_to_new[old] = new;
        }
        self.joints = order.iter().map(|&i| raw_joints[i].0.clone()).collect();
        for d in self.coord_decls.iter_mut() {
            if let CoordinateKind::Joint { joint, dof } = d.kind {
                d.kind = CoordinateKind::Joint {
                    joint: JointId(old_to_new[joint.0]),
                    dof,
                };
            }
        }
        for (i, j) in self.joints.iter().enumerate() {
            self.bodies[j.child.0].parent_joint = Some(JointId(i));
        }
        Ok(())
    }
}
