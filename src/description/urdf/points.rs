//! Named points: their declaration inside a link (`<compound:point>`), and the
//! references to them (`link` and `point` attributes) resolved to the body they
//! belong to.

use super::{LinkInfo, Reader, Target};
use crate::compile::Ctx;
use crate::description::spec::*;
use crate::error::{did_you_mean, Result};
use crate::math::Pose;
use roxmltree::{Attribute, Node};
use std::collections::HashMap;
use std::ops::Range;

impl<'a, 'i> Reader<'a, 'i> {
    /// A `<compound:point>` of link `l` (which becomes `t`): its name, the range of
    /// the name, and its position in the body frame (moved into the parent's frame
    /// if the link is merged). `point_owner` holds the points declared before.
    pub(super) fn point(
        &self,
        p: &Node<'a, 'i>,
        l: &LinkInfo<'a, 'i>,
        t: &Target,
        el: &str,
        ctx: &Ctx,
        point_owner: &HashMap<(String, String), (String, Range<usize>)>,
    ) -> Result<(Name, Range<usize>, NumList)> {
        let pel = format!("point of {el}");
        self.check_attrs(p, &["name", "xyz"], &[], &pel)?;
        let n = self.req(p, "name", &pel)?;
        let name = self.name_of(&n);
        let pel = format!("point '{}' of {el}", name.value);
        if name.value == "origin" {
            return Err(self.err(
                &n.range_value(),
                &pel,
                "the point name 'origin' is reserved (it is the link frame origin)",
                Some("choose another name".into()),
            ));
        }
        let xyz = match self.attr(p, "xyz") {
            Some(a) => self.ext_list(&a),
            None => {
                return Err(self.err(
                    &self.tag_range(p),
                    &pel,
                    "<compound:point> needs `xyz` (its position in the link frame)",
                    Some("add xyz=\"x y z\"".into()),
                ))
            }
        };
        let key = (t.body.clone(), name.value.clone());
        if let Some((owner, r)) = point_owner.get(&key) {
            let msg = if *owner == l.name {
                format!(
                    "duplicate point name (first declared at line {})",
                    self.pos(r).line
                )
            } else {
                format!(
                    "the link is merged into '{}' (it has no mass and hangs on a fixed joint), which already has a point '{}' (line {})",
                    t.body,
                    name.value,
                    self.pos(r).line
                )
            };
            return Err(self.err(
                &n.range_value(),
                &pel,
                msg,
                Some("point names must be unique per body".into()),
            ));
        }
        let xyz = if t.merged {
            let v = ctx.vec3(&xyz, &pel, "xyz")?;
            let w = Pose::from(&t.tf).point(&v);
            let nums = w
                .iter()
                .map(|x| Spanned::new(NumSpec::Value(*x), xyz.referenced, xyz.defined))
                .collect();
            Spanned::new(nums, xyz.referenced, xyz.defined)
        } else {
            xyz
        };
        Ok((name, n.range_value(), xyz))
    }

    /// Finds a link by name (with a located error naming the links).
    pub(super) fn find_link(&self, name: &str, range: &Range<usize>, el: &str) -> Result<usize> {
        self.links
            .iter()
            .position(|l| l.name == name)
            .ok_or_else(|| {
                let link_names = self.links.iter().map(|l| l.name.as_str());
                let help = did_you_mean(name, link_names.clone())
                    .map(|d| format!("did you mean '{d}'?"))
                    .unwrap_or_else(|| {
                        format!("links: {}", link_names.collect::<Vec<_>>().join(", "))
                    });
                self.err(range, el, format!("unknown link '{name}'"), Some(help))
            })
    }

    /// Resolves `link`/`point` attributes (no `point`: the link origin) to a point
    /// of a body.
    pub(super) fn resolve(
        &self,
        link_attr: &Attribute,
        point_attr: Option<&Attribute>,
        el: &str,
    ) -> Result<PointRef> {
        let lname = link_attr.value().trim();
        let li = self.find_link(lname, &link_attr.range_value(), el)?;
        let t = &self.targets[li];
        let pname = point_attr
            .map(|a| a.value().trim().to_string())
            .unwrap_or_else(|| "origin".into());
        let prange = point_attr
            .map(|a| a.range_value())
            .unwrap_or(link_attr.range_value());
        if pname != "origin" {
            match self.point_owner.get(&(t.body.clone(), pname.clone())) {
                Some((owner, _)) if owner == lname => {}
                _ => {
                    let mut names: Vec<&str> = self
                        .point_owner
                        .iter()
                        .filter(|(_, (o, _))| o == lname)
                        .map(|((_, p), _)| p.as_str())
                        .collect();
                    names.sort();
                    names.insert(0, "origin");
                    let help = did_you_mean(&pname, names.iter().copied())
                        .map(|d| format!("did you mean '{d}'?"))
                        .unwrap_or_else(|| format!("points of '{lname}': {} (declare others with <compound:point> inside the <link>)", names.join(", ")));
                    return Err(self.err(
                        &prange,
                        el,
                        format!("link '{lname}' has no point '{pname}'"),
                        Some(help),
                    ));
                }
            }
        } else if t.merged {
            return Err(self.err(
                &link_attr.range_value(),
                el,
                format!("link '{lname}' has no mass and is merged into '{}', so its origin is not a point of a body", t.body),
                Some(format!("declare <compound:point name=\"...\" xyz=\"0 0 0\"/> inside link '{lname}' and refer to it")),
            ));
        }
        Ok(PointRef {
            body: self.spanned(t.body.clone(), &link_attr.range_value()),
            point: self.spanned(pname, &prange),
        })
    }

    /// The single child `<compound:TAG link="..." point="..."/>` of `n`, resolved.
    pub(super) fn point_ref(&self, n: &Node<'a, 'i>, tag: &str, el: &str) -> Result<PointRef> {
        let v: Vec<Node> = n
            .children()
            .filter(|c| Self::is_ext(c) && c.tag_name().name() == tag)
            .collect();
        let Some(c) = v.first() else {
            return Err(self.err(
                &self.tag_range(n),
                el,
                format!("missing <compound:{tag} link=\"...\" point=\"...\"/>"),
                Some("add it; `point` may be omitted for the link origin".into()),
            ));
        };
        if v.len() > 1 {
            return Err(self.err(
                &self.tag_range(&v[1]),
                el,
                format!("<compound:{tag}> is given twice"),
                None,
            ));
        }
        self.check_attrs(c, &["link", "point"], &[], el)?;
        let l = self.req(c, "link", el)?;
        self.resolve(&l, self.attr(c, "point").as_ref(), el)
    }
}
