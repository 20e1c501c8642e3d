//! Joints: the first pass reads their structure (kind, parent, child, origin) for
//! the tree; the second pass writes the joint specs once the tree says which body
//! each link became, with the axis, the limits and `<mimic>`.

use super::{JointInfo, JointSpecs, Reader, NAMESPACE, STD_JOINT};
use crate::description::spec::*;
use crate::error::{did_you_mean, Result};
use roxmltree::{Attribute, Node};
use std::collections::HashMap;
use std::ops::Range;

impl<'a, 'i> Reader<'a, 'i> {
    /// The `<joint>` elements (first pass): unique names, supported kinds, known
    /// links, one parent per link.
    pub(super) fn joints(&self, root: &Node<'a, 'i>) -> Result<Vec<JointInfo<'a, 'i>>> {
        let mut joints: Vec<JointInfo> = Vec::new();
        for j in self.std_children(root, "joint") {
            let a = self.req(&j, "name", "joint")?;
            let name = a.value().trim().to_string();
            let el = format!("joint '{name}'");
            if let Some(first) = joints.iter().find(|x| x.name == name) {
                return Err(self.err(
                    &a.range_value(),
                    &el,
                    format!(
                        "duplicate joint name (first declared at line {})",
                        self.pos(&first.name_range).line
                    ),
                    Some("joint names must be unique".into()),
                ));
            }
            self.check_attrs(&j, &["name", "type"], &["coordinate"], &el)?;
            for c in j.children().filter(|c| c.is_element()) {
                self.check_child(&c, STD_JOINT, &[], &el)?;
            }
            let t = self.req(&j, "type", &el)?;
            let kind = t.value().trim().to_string();
            self.check_joint_kind(&kind, &t, &el)?;
            let (parent, parent_range) = self.joint_link(&j, "parent", &el)?;
            let (child, child_range) = self.joint_link(&j, "child", &el)?;
            if parent == child {
                return Err(self.err(
                    &child_range,
                    &el,
                    "a joint cannot connect a link to itself",
                    None,
                ));
            }
            if let Some(o) = joints.iter().find(|x| x.child == child) {
                return Err(self.err(
                    &child_range,
                    &el,
                    format!("link '{child}' is already the child of joint '{}'; the joints must form a tree (one parent per link)", o.name),
                    Some("close kinematic loops with <compound:coincident> or <compound:distance> instead of a second joint".into()),
                ));
            }
            let origin = self.origin(self.one_std(&j, "origin", &el)?, &el)?;
            joints.push(JointInfo {
                node: j,
                name,
                name_range: a.range_value(),
                kind,
                kind_range: t.range_value(),
                parent,
                parent_range,
                child,
                child_range,
                origin,
            });
        }
        Ok(joints)
    }

    /// Revolute, continuous, prismatic and fixed joints are read; others not.
    fn check_joint_kind(&self, kind: &str, t: &Attribute, el: &str) -> Result<()> {
        match kind {
            "revolute" | "continuous" | "prismatic" | "fixed" => Ok(()),
            "floating" | "planar" | "spherical" => Err(self.err(
                &t.range_value(),
                el,
                format!("joint type '{kind}' is not supported"),
                Some("compound reads revolute, continuous, prismatic and fixed joints; build other joints from these (a chain of revolute joints through massive links), or close loops with <compound:coincident>".into()),
            )),
            _ => {
                let help = did_you_mean(kind, ["revolute", "continuous", "prismatic", "fixed"])
                    .map(|d| format!("did you mean '{d}'?"))
                    .unwrap_or_else(|| "use revolute, continuous, prismatic or fixed".into());
                Err(self.err(
                    &t.range_value(),
                    el,
                    format!("unknown joint type '{kind}'"),
                    Some(help),
                ))
            }
        }
    }

    /// The `<parent link="..."/>` or `<child link="..."/>` of a joint.
    fn joint_link(&self, j: &Node<'a, 'i>, tag: &str, el: &str) -> Result<(String, Range<usize>)> {
        let Some(n) = self.one_std(j, tag, el)? else {
            return Err(self.err(
                &self.tag_range(j),
                el,
                format!("the joint has no <{tag} link=\"...\"/>"),
                Some(format!("add <{tag} link=\"LINK\"/>")),
            ));
        };
        self.check_attrs(&n, &["link"], &[], el)?;
        let a = self.req(&n, "link", el)?;
        let v = a.value().trim().to_string();
        self.find_link(&v, &a.range_value(), el)?;
        Ok((v, a.range_value()))
    }

    /// The joint specs (second pass), the `<mimic>` constraints with their leaders
    /// translated from joint to coordinate names, and the default inputs.
    pub(super) fn joint_specs(&self) -> Result<JointSpecs> {
        let mut out = JointSpecs {
            joints: Vec::new(),
            mimics: Vec::new(),
            default_inputs: Vec::new(),
        };
        let mut joint_coord: HashMap<String, Name> = HashMap::new();
        for j in &self.joints {
            self.joint_spec(j, &mut out, &mut joint_coord)?;
        }
        // Mimic leaders are joint names in URDF: translate to coordinate names.
        for (_, m) in out.mimics.iter_mut() {
            if let Some(l) = &mut m.leader {
                match joint_coord.get(&l.value) {
                    Some(c) => l.value = c.value.clone(),
                    None => {
                        let names: Vec<&str> = joint_coord.keys().map(|s| s.as_str()).collect();
                        let help = did_you_mean(&l.value, names.iter().copied())
                            .map(|d| format!("did you mean '{d}'?"))
                            .unwrap_or_else(|| {
                                "name a revolute, continuous or prismatic joint".into()
                            });
                        return Err(self.src.diag(
                            crate::error::Pos::from_location(&l.referenced),
                            m.name.as_ref().map(|n| n.value.clone()).unwrap_or_default(),
                            format!("unknown joint '{}' (or it has no coordinate)", l.value),
                            Some(help),
                        ));
                    }
                }
            }
        }
        Ok(out)
    }

    /// The spec of one joint (none if its child is merged into its parent), its
    /// `<mimic>` or default input, and its coordinate in `joint_coord`.
    fn joint_spec(
        &self,
        j: &JointInfo<'a, 'i>,
        out: &mut JointSpecs,
        joint_coord: &mut HashMap<String, Name>,
    ) -> Result<()> {
        let el = format!("joint '{}'", j.name);
        let link_index = |name: &str| self.links.iter().position(|l| l.name == name).unwrap_or(0);
        if self.targets[link_index(&j.child)].merged {
            return Ok(()); // a massless link on a fixed joint: merged into its parent
        }
        let pt = &self.targets[link_index(&j.parent)];
        let origin = if pt.merged {
            Some(self.fixed_pose(&(pt.tf * j.origin.tf), &j.name_range))
        } else {
            j.origin.spec.clone()
        };
        let kind = match j.kind.as_str() {
            "revolute" | "continuous" => JointType::Revolute,
            "prismatic" => JointType::Prismatic,
            _ => JointType::Fixed,
        };
        let moving = kind != JointType::Fixed;
        let coord_attr = j.node.attribute_node((NAMESPACE, "coordinate"));
        let coordinate = if moving {
            let n = match &coord_attr {
                Some(a) => self.name_of(a),
                None => self.spanned(j.name.clone(), &j.name_range),
            };
            joint_coord.insert(j.name.clone(), n.clone());
            Some(n)
        } else {
            if coord_attr.is_some() {
                return Err(self.err(
                    &j.name_range,
                    &el,
                    "a fixed joint has no coordinate",
                    Some("remove compound:coordinate".into()),
                ));
            }
            None
        };
        let axis = if moving {
            Some(self.joint_axis(j, &el)?)
        } else {
            None
        };
        let limits = self.joint_limits(j, &el)?;
        if let Some(m) = self.one_std(&j.node, "mimic", &el)? {
            if !moving {
                return Err(self.err(
                    &self.tag_range(&m),
                    &el,
                    "a fixed joint cannot mimic another joint",
                    Some("remove <mimic>".into()),
                ));
            }
            let mimic = self.mimic(j, &m, coordinate.clone(), &el)?;
            out.mimics.push((m.range().start, mimic));
        } else if let Some(c) = &coordinate {
            out.default_inputs.push((j.node.range().start, c.clone()));
        }
        out.joints.push(JointSpec {
            name: self.spanned(j.name.clone(), &j.name_range),
            kind: self.spanned(kind, &j.kind_range),
            parent: self.spanned(pt.body.clone(), &j.parent_range),
            child: self.spanned(j.child.clone(), &j.child_range),
            origin,
            axis,
            coordinate,
            coordinates: None,
            limits,
            initial: None,
        });
        Ok(())
    }

    /// The `<axis xyz="..."/>` of a moving joint; URDF's default is x.
    fn joint_axis(&self, j: &JointInfo<'a, 'i>, el: &str) -> Result<NumList> {
        match self.one_std(&j.node, "axis", el)? {
            Some(a) => {
                self.check_attrs(&a, &["xyz"], &[], el)?;
                let x = self.req(&a, "xyz", el)?;
                Ok(self.std_list(&x, 3, el)?.1)
            }
            None => {
                let r = j.kind_range.clone();
                let nums = [1.0, 0.0, 0.0]
                    .iter()
                    .map(|v| self.spanned(NumSpec::Value(*v), &r))
                    .collect();
                Ok(self.spanned(nums, &r))
            }
        }
    }

    /// The position limits of a `<limit>` (revolute and prismatic joints; a
    /// missing bound is 0 as in URDF). Every attribute must be a number.
    fn joint_limits(&self, j: &JointInfo<'a, 'i>, el: &str) -> Result<Option<NumList>> {
        let Some(l) = self.one_std(&j.node, "limit", el)? else {
            return Ok(None);
        };
        self.check_attrs(
            &l,
            &[
                "lower",
                "upper",
                "effort",
                "velocity",
                "acceleration",
                "deceleration",
                "jerk",
            ],
            &[],
            el,
        )?;
        for a in l.attributes() {
            self.std_scalar(&a, el)?;
        }
        let lo = self.attr(&l, "lower");
        let hi = self.attr(&l, "upper");
        if !(matches!(j.kind.as_str(), "revolute" | "prismatic") && (lo.is_some() || hi.is_some()))
        {
            return Ok(None);
        }
        let num = |a: &Option<Attribute>| -> Result<Num> {
            match a {
                Some(a) => Ok(self.std_scalar(a, el)?.1),
                None => Ok(self.spanned(NumSpec::Value(0.0), &self.tag_range(&l))),
            }
        };
        Ok(Some(
            self.spanned(vec![num(&lo)?, num(&hi)?], &self.tag_range(&l)),
        ))
    }

    /// A `<mimic joint="..." multiplier="..." offset="..."/>`: a mimic constraint
    /// on `coordinate` (its leader still a joint name).
    fn mimic(
        &self,
        j: &JointInfo<'a, 'i>,
        m: &Node<'a, 'i>,
        coordinate: Option<Name>,
        el: &str,
    ) -> Result<ConstraintSpec> {
        self.check_attrs(m, &["joint", "multiplier", "offset"], &[], el)?;
        let lead = self.req(m, "joint", el)?;
        let ratio = self
            .attr(m, "multiplier")
            .map(|a| self.std_scalar(&a, el).map(|x| x.1))
            .transpose()?;
        let offset = self
            .attr(m, "offset")
            .map(|a| self.std_scalar(&a, el).map(|x| x.1))
            .transpose()?;
        Ok(ConstraintSpec {
            name: Some(self.spanned(format!("mimic {}", j.name), &self.tag_range(m))),
            kind: self.spanned(ConstraintType::Mimic, &self.tag_range(m)),
            a: None,
            b: None,
            length: None,
            planar: None,
            normal: None,
            coordinate,
            leader: Some(self.name_of(&lead)),
            ratio,
            offset,
        })
    }
}
