//! `<compound:output>`: an output coordinate x — a component of a point, a
//! coordinate, or the rotation of a body about an axis.

use super::Reader;
use crate::description::spec::*;
use crate::error::Result;
use roxmltree::{Attribute, Node};

impl<'a, 'i> Reader<'a, 'i> {
    /// One output; exactly one of `point` (with `link` and `component`),
    /// `coordinate`, or `rotation` (with `link`).
    pub(super) fn output(&self, e: &Node<'a, 'i>, el: &str) -> Result<OutputSpec> {
        self.check_attrs(
            e,
            &[
                "name",
                "link",
                "point",
                "component",
                "coordinate",
                "rotation",
            ],
            &[],
            el,
        )?;
        self.no_std_children(e, el, &[])?;
        let name = self.attr(e, "name").map(|a| self.name_of(&a));
        let link = self.attr(e, "link");
        let point = self.attr(e, "point");
        let comp = self.attr(e, "component");
        let coord = self.attr(e, "coordinate");
        let rot = self.attr(e, "rotation");
        let forms = usize::from(point.is_some())
            + usize::from(coord.is_some())
            + usize::from(rot.is_some());
        if forms != 1 {
            return Err(self.err(
                &self.tag_range(e),
                el,
                "an output needs exactly one of `point` (with `link` and `component`), `coordinate` or `rotation` (with `link`)",
                Some("e.g. <compound:output name=\"x_tip\" link=\"stick\" point=\"B2\" component=\"x\"/>".into()),
            ));
        }
        let mut out = OutputSpec {
            name,
            point: None,
            component: None,
            coordinate: None,
            rotation: None,
        };
        if let Some(c) = &coord {
            if link.is_some() || comp.is_some() {
                return Err(self.err(
                    &self.tag_range(e),
                    el,
                    "a coordinate output takes no `link` or `component`",
                    None,
                ));
            }
            out.coordinate = Some(self.name_of(c));
            return Ok(out);
        }
        let Some(link) = link else {
            return Err(self.err(&self.tag_range(e), el, "this output needs `link`", None));
        };
        if let Some(p) = &point {
            return self.point_output(e, el, out, &link, p, comp);
        }
        if comp.is_some() {
            return Err(self.err(
                &self.tag_range(e),
                el,
                "`component` goes with `point`",
                None,
            ));
        }
        let rot = rot.expect("one form is given");
        let li = self.find_link(link.value().trim(), &link.range_value(), el)?;
        let t = &self.targets[li];
        if t.merged {
            return Err(self.err(
                &link.range_value(),
                el,
                format!("link '{}' has no mass and is merged into '{}'; a rotation output needs a moving body", link.value().trim(), t.body),
                Some(format!("use link=\"{}\"", t.body)),
            ));
        }
        if out.name.is_none() {
            out.name =
                Some(self.spanned(format!("{}.angle", link.value().trim()), &self.tag_range(e)));
        }
        out.rotation = Some(RotationSpec {
            body: self.spanned(t.body.clone(), &link.range_value()),
            axis: Some(self.ext_list(&rot)),
        });
        Ok(out)
    }

    /// The point form: `link`, `point` and `component` (x, y or z).
    fn point_output(
        &self,
        e: &Node<'a, 'i>,
        el: &str,
        mut out: OutputSpec,
        link: &Attribute,
        p: &Attribute,
        comp: Option<Attribute>,
    ) -> Result<OutputSpec> {
        let r = self.resolve(link, Some(p), el)?;
        let Some(c) = comp else {
            return Err(self.err(
                &self.tag_range(e),
                el,
                "a point output needs component=\"x\", \"y\" or \"z\"",
                None,
            ));
        };
        let ax = match c.value().trim() {
            "x" => Axis::X,
            "y" => Axis::Y,
            "z" => Axis::Z,
            v => {
                return Err(self.err(
                    &c.range_value(),
                    el,
                    format!("`component` must be x, y or z, got '{v}'"),
                    None,
                ))
            }
        };
        if out.name.is_none() {
            out.name = Some(self.spanned(
                format!(
                    "{}.{}.{}",
                    link.value().trim(),
                    p.value().trim(),
                    c.value().trim()
                ),
                &self.tag_range(e),
            ));
        }
        out.point = Some(r);
        out.component = Some(self.spanned(ax, &c.range_value()));
        Ok(out)
    }
}
