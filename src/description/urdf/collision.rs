//! Collision geometry: a `<collision>` element's shape, placed in the frame of the
//! body its link belongs to. Meshes are skipped (and named, for the messages of
//! proximity elements on mesh-only bodies).

use super::{Reader, Target};
use crate::description::spec::*;
use crate::error::{did_you_mean, Result};
use crate::math::{Pose, Vec3};
use nalgebra::Isometry3;
use roxmltree::Node;
use std::ops::Range;

impl<'a, 'i> Reader<'a, 'i> {
    /// One `<collision>`: its shape in the frame of the target body, or `None` for
    /// a mesh (whose file is added to `meshes`).
    pub(super) fn collision(
        &self,
        c: &Node<'a, 'i>,
        t: &Target,
        el: &str,
        meshes: &mut Vec<String>,
    ) -> Result<Option<GeometrySpec>> {
        for ch in c.children().filter(|c| c.is_element()) {
            self.check_child(&ch, &["origin", "geometry"], &[], el)?;
        }
        let origin = self.origin(self.one_std(c, "origin", el)?, el)?;
        let Some(g) = self.one_std(c, "geometry", el)? else {
            return Err(self.err(
                &self.tag_range(c),
                el,
                "<collision> has no <geometry>",
                None,
            ));
        };
        let shapes: Vec<Node> = g.children().filter(|c| c.is_element()).collect();
        if shapes.len() != 1 {
            return Err(self.err(
                &self.tag_range(&g),
                el,
                format!("<geometry> needs exactly one shape, got {}", shapes.len()),
                Some("use one of <box>, <cylinder>, <sphere>, <capsule> (or <mesh>, which compound skips)".into()),
            ));
        }
        let s = shapes[0];
        let range = self.tag_range(&s);
        let tf = t.tf * origin.tf;
        // The shape's pose in the body frame: as written unless the link is merged.
        let pose = if t.merged {
            Some(self.fixed_pose(&tf, &range))
        } else {
            origin.spec.clone()
        };
        let mut spec = GeometrySpec {
            shape: self.spanned(ShapeType::Box, &range),
            size: None,
            radius: None,
            length: None,
            from: None,
            to: None,
            origin: None,
        };
        let num =
            |name: &str| -> Result<(f64, Num)> { self.std_scalar(&self.req(&s, name, el)?, el) };
        match s.tag_name().name() {
            "box" => {
                self.check_attrs(&s, &["size"], &[], el)?;
                spec.size = Some(self.std_list(&self.req(&s, "size", el)?, 3, el)?.1);
                spec.origin = pose;
            }
            "sphere" => {
                self.check_attrs(&s, &["radius"], &[], el)?;
                spec.shape = self.spanned(ShapeType::Sphere, &range);
                spec.radius = Some(num("radius")?.1);
                spec.origin = pose;
            }
            "cylinder" => {
                self.check_attrs(&s, &["radius", "length"], &[], el)?;
                spec.shape = self.spanned(ShapeType::Cylinder, &range);
                spec.radius = Some(num("radius")?.1);
                spec.length = Some(num("length")?.1);
                spec.origin = pose;
            }
            "capsule" => self.capsule(&s, &tf, &range, el, &mut spec)?,
            "mesh" => {
                let f = s.attribute("filename").unwrap_or("?");
                let shown = match self.base_dir {
                    Some(d) if !f.contains("://") => d.join(f).display().to_string(),
                    _ => f.to_string(),
                };
                meshes.push(shown);
                return Ok(None);
            }
            other => {
                let help = did_you_mean(other, ["box", "cylinder", "sphere", "capsule", "mesh"])
                    .map(|d| format!("did you mean <{d}>?"))
                    .unwrap_or_else(|| "use <box>, <cylinder>, <sphere> or <capsule>".into());
                return Err(self.err(&range, el, format!("unknown shape <{other}>"), Some(help)));
            }
        }
        Ok(Some(spec))
    }

    /// A `<capsule radius="..." length="...">` along the z axis of its frame `tf`
    /// (in the body frame): written as the segment between its two end points.
    fn capsule(
        &self,
        s: &Node<'a, 'i>,
        tf: &Isometry3<f64>,
        range: &Range<usize>,
        el: &str,
        spec: &mut GeometrySpec,
    ) -> Result<()> {
        self.check_attrs(s, &["radius", "length"], &[], el)?;
        spec.shape = self.spanned(ShapeType::Capsule, range);
        spec.radius = Some(self.std_scalar(&self.req(s, "radius", el)?, el)?.1);
        let length = self.req(s, "length", el)?;
        let len = self.std_scalar(&length, el)?.0;
        if len < 0.0 {
            return Err(self.err(
                &length.range_value(),
                el,
                format!("the capsule length must not be negative, got {len}"),
                None,
            ));
        }
        let list = |p: &Vec3<f64>| -> NumList {
            let nums = p
                .iter()
                .map(|v| self.spanned(NumSpec::Value(*v), range))
                .collect();
            self.spanned(nums, range)
        };
        spec.from = Some(list(&Pose::from(tf).point(&[0.0, 0.0, -0.5 * len])));
        spec.to = Some(list(&Pose::from(tf).point(&[0.0, 0.0, 0.5 * len])));
        Ok(())
    }
}
