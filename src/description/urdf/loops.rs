//! Loop closures: `<compound:distance>` (two points at a fixed distance) and
//! `<compound:coincident>` (two points that coincide, optionally in a plane).

use super::Reader;
use crate::description::spec::*;
use crate::error::Result;
use roxmltree::Node;

impl<'a, 'i> Reader<'a, 'i> {
    /// A `<compound:distance>` or `<compound:coincident>` with its points
    /// `<compound:a>` and `<compound:b>`.
    pub(super) fn loop_constraint(&self, e: &Node<'a, 'i>, el: &str) -> Result<ConstraintSpec> {
        let distance = e.tag_name().name() == "distance";
        let allowed: &[&str] = if distance {
            &["name", "length"]
        } else {
            &["name", "planar", "normal"]
        };
        self.check_attrs(e, allowed, &[], el)?;
        self.no_std_children(e, el, &["a", "b"])?;
        let name = self.attr(e, "name").map(|a| self.name_of(&a));
        let kind_range = self.tag_range(e);
        let (kind, length, planar, normal) = if distance {
            let l = self.req(e, "length", el)?;
            (ConstraintType::Distance, Some(self.ext_num(&l)), None, None)
        } else {
            let planar = self.planar(e, el)?;
            let normal = self.normal(e, el)?;
            (ConstraintType::Coincident, None, planar, normal)
        };
        Ok(ConstraintSpec {
            name,
            kind: self.spanned(kind, &kind_range),
            a: Some(self.point_ref(e, "a", el)?),
            b: Some(self.point_ref(e, "b", el)?),
            length,
            planar,
            normal,
            coordinate: None,
            leader: None,
            ratio: None,
            offset: None,
        })
    }

    /// `planar="true|false"` of a coincidence.
    fn planar(&self, e: &Node<'a, 'i>, el: &str) -> Result<Option<bool>> {
        let Some(a) = self.attr(e, "planar") else {
            return Ok(None);
        };
        match a.value().trim() {
            "true" | "1" => Ok(Some(true)),
            "false" | "0" => Ok(Some(false)),
            v => Err(self.err(
                &a.range_value(),
                el,
                format!("`planar` must be true or false, got '{v}'"),
                None,
            )),
        }
    }

    /// `normal="x|y|z"` of a planar coincidence.
    fn normal(&self, e: &Node<'a, 'i>, el: &str) -> Result<Option<Spanned<Axis>>> {
        let Some(a) = self.attr(e, "normal") else {
            return Ok(None);
        };
        let ax = match a.value().trim() {
            "x" => Axis::X,
            "y" => Axis::Y,
            "z" => Axis::Z,
            v => {
                return Err(self.err(
                    &a.range_value(),
                    el,
                    format!("`normal` must be x, y or z, got '{v}'"),
                    None,
                ))
            }
        };
        Ok(Some(self.spanned(ax, &a.range_value())))
    }
}
