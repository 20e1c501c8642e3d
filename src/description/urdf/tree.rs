//! The kinematic tree: the root link (the fixed `ground`), and what every other
//! link becomes — a body of its own, or merged into its parent's body when it has
//! no mass and hangs on a fixed joint.

use super::{Reader, Target};
use crate::error::Result;
use nalgebra::Isometry3;
use roxmltree::Node;

impl<'a, 'i> Reader<'a, 'i> {
    /// Finds the root link and the target of every link, walking the joints in
    /// parent-before-child order (which also detects links cut off by a cycle).
    /// Fills the tables `root_link` and `targets`.
    pub(super) fn tree(&mut self, root: &Node<'a, 'i>) -> Result<()> {
        let root_link = self.root_link(root)?;
        let links = &self.links;
        let mut targets: Vec<Option<Target>> = vec![None; links.len()];
        targets[root_link] = Some(Target {
            body: "ground".into(),
            tf: Isometry3::identity(),
            merged: false,
        });
        let link_index = |name: &str| links.iter().position(|l| l.name == name).unwrap_or(0);
        let mut order: Vec<usize> = Vec::new();
        loop {
            let before = order.len();
            for (ji, j) in self.joints.iter().enumerate() {
                if order.contains(&ji) {
                    continue;
                }
                let p = link_index(&j.parent);
                let c = link_index(&j.child);
                let Some(pt) = targets[p].clone() else {
                    continue;
                };
                order.push(ji);
                targets[c] = Some(if links[c].massive {
                    Target {
                        body: j.child.clone(),
                        tf: Isometry3::identity(),
                        merged: false,
                    }
                } else if j.kind == "fixed" {
                    Target {
                        body: pt.body.clone(),
                        tf: pt.tf * j.origin.tf,
                        merged: true,
                    }
                } else {
                    return Err(self.err(
                        &links[c].name_range,
                        format!("link '{}'", j.child),
                        format!(
                            "the link moves (joint '{}' is {}) but has no mass",
                            j.name, j.kind
                        ),
                        Some("give it an <inertial> with <mass value=\"...\"> > 0 and an <inertia>; only links on fixed joints may be massless (they are merged into their parent)".into()),
                    ));
                });
            }
            if order.len() == self.joints.len() {
                break;
            }
            if order.len() == before {
                let j = self
                    .joints
                    .iter()
                    .enumerate()
                    .find(|(i, _)| !order.contains(i))
                    .map(|(_, j)| j)
                    .expect("an unordered joint");
                return Err(self.err(
                    &j.parent_range,
                    format!("joint '{}'", j.name),
                    format!(
                        "link '{}' is not connected to the root link: its chain of parents forms a loop",
                        j.parent
                    ),
                    Some("the joints must form a tree; close loops with <compound:coincident> or <compound:distance>".into()),
                ));
            }
        }
        self.targets = targets
            .into_iter()
            .map(|t| {
                t.unwrap_or(Target {
                    body: "ground".into(),
                    tf: Isometry3::identity(),
                    merged: false,
                })
            })
            .collect();
        self.root_link = root_link;
        Ok(())
    }

    /// The one link that is no joint's child; only it may be called `ground`.
    fn root_link(&self, root: &Node<'a, 'i>) -> Result<usize> {
        let links = &self.links;
        let roots: Vec<usize> = (0..links.len())
            .filter(|&i| !self.joints.iter().any(|j| j.child == links[i].name))
            .collect();
        if roots.len() != 1 {
            let (range, msg, help) = if roots.is_empty() {
                (
                    self.tag_range(root),
                    "every link is the child of a joint, so there is no root link (the joints form a loop)".to_string(),
                    "one link, the fixed base, must be no joint's child; close loops with <compound:coincident> or <compound:distance>".to_string(),
                )
            } else {
                let names: Vec<&str> = roots.iter().map(|&i| links[i].name.as_str()).collect();
                (
                    links[roots[1]].name_range.clone(),
                    format!(
                        "the links {} are not connected by joints: a URDF has exactly one root link",
                        names.join(", ")
                    ),
                    "connect each link to the tree with a <joint> (type fixed if it does not move)".to_string(),
                )
            };
            return Err(self.err(&range, "robot", msg, Some(help)));
        }
        let root_idx = roots[0];
        for (i, l) in links.iter().enumerate() {
            if i != root_idx && l.name == "ground" {
                return Err(self.err(
                    &l.name_range,
                    format!("link '{}'", l.name),
                    "the name 'ground' is reserved for the fixed world frame (the root link)",
                    Some("rename the link; only the root link may be called 'ground'".into()),
                ));
            }
        }
        Ok(root_idx)
    }
}
