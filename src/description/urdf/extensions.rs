//! The extension elements directly inside `<robot>`: one method per element,
//! dispatched in file order. Parameters are read first (they are needed to place
//! the points of merged links); the others after the links and joints.
//!
//! A new top-level element: its name in `super::EXT_ROBOT`, a field in
//! `Extensions`, a match arm in `Reader::extensions` calling its method.

use super::{Extensions, Reader};
use crate::description::spec::*;
use crate::error::Result;
use roxmltree::Node;
use std::collections::HashMap;

impl<'a, 'i> Reader<'a, 'i> {
    /// The `<compound:parameter name="..." value="..."/>` elements.
    pub(super) fn parameters(&self, root: &Node<'a, 'i>) -> Result<HashMap<Name, Num>> {
        let mut parameters: HashMap<Name, Num> = HashMap::new();
        for p in root
            .children()
            .filter(|c| Self::is_ext(c) && c.tag_name().name() == "parameter")
        {
            let el = "compound:parameter";
            self.check_attrs(&p, &["name", "value"], &[], el)?;
            let n = self.req(&p, "name", el)?;
            let v = self.req(&p, "value", el)?;
            let name = self.name_of(&n);
            if let Some((k, _)) = parameters.iter().find(|(k, _)| k.value == name.value) {
                return Err(self.err(
                    &n.range_value(),
                    format!("parameter '{}'", name.value),
                    format!(
                        "duplicate parameter (first declared at line {})",
                        k.referenced.line()
                    ),
                    None,
                ));
            }
            parameters.insert(name, self.ext_num(&v));
        }
        Ok(parameters)
    }

    /// The other top-level extension elements, in file order; `mimics` are the
    /// constraints the joints already gave.
    pub(super) fn extensions(
        &self,
        root: &Node<'a, 'i>,
        mimics: Vec<(usize, ConstraintSpec)>,
    ) -> Result<Extensions> {
        let mut ext = Extensions {
            constraints: mimics,
            ..Extensions::default()
        };
        for e in root.children().filter(|c| Self::is_ext(c)) {
            let el = self.describe(&e);
            match e.tag_name().name() {
                "parameter" => {}
                "gravity" => self.gravity(&e, &el, &mut ext)?,
                "actuator" => ext.actuators.push(self.actuator(&e, &el)?),
                "distance" | "coincident" => {
                    let c = self.loop_constraint(&e, &el)?;
                    ext.constraints.push((e.range().start, c));
                }
                "coordinates" => self.coordinates(&e, &el, &mut ext)?,
                "inputs" => self.inputs(&e, &el, &mut ext)?,
                "output" => ext.outputs.push(self.output(&e, &el)?),
                "initial" => self.initial(&e, &el, &mut ext)?,
                "proximity" => ext.proximity.push(self.proximity(&e, &el)?),
                "hydraulic" => ext.hydraulics.push(self.hydraulic(&e, &el)?),
                _ => {} // rejected by check_child in check_root
            }
        }
        Ok(ext)
    }

    /// `<compound:gravity xyz="..."/>`, at most once.
    fn gravity(&self, e: &Node<'a, 'i>, el: &str, ext: &mut Extensions) -> Result<()> {
        self.check_attrs(e, &["xyz"], &[], el)?;
        self.no_std_children(e, el, &[])?;
        if ext.gravity.is_some() {
            return Err(self.err(&self.tag_range(e), el, "gravity is given twice", None));
        }
        ext.gravity = Some(self.ext_list(&self.req(e, "xyz", el)?));
        Ok(())
    }

    /// `<compound:coordinates order="..."/>`: the order of the coordinates q.
    fn coordinates(&self, e: &Node<'a, 'i>, el: &str, ext: &mut Extensions) -> Result<()> {
        self.check_attrs(e, &["order"], &[], el)?;
        self.no_std_children(e, el, &[])?;
        if ext.coordinates.is_some() {
            return Err(self.err(
                &self.tag_range(e),
                el,
                "<compound:coordinates> is given twice",
                None,
            ));
        }
        let a = self.req(e, "order", el)?;
        let names = self
            .tokens(&a)
            .into_iter()
            .map(|(t, r)| self.spanned(t.to_string(), &r))
            .collect();
        ext.coordinates = Some(self.spanned(names, &a.range_value()));
        Ok(())
    }

    /// `<compound:inputs coordinates="..."/>`: the input coordinates y.
    fn inputs(&self, e: &Node<'a, 'i>, el: &str, ext: &mut Extensions) -> Result<()> {
        self.check_attrs(e, &["coordinates"], &[], el)?;
        self.no_std_children(e, el, &[])?;
        if ext.inputs.is_some() {
            return Err(self.err(
                &self.tag_range(e),
                el,
                "<compound:inputs> is given twice",
                Some("list all inputs in one element".into()),
            ));
        }
        let a = self.req(e, "coordinates", el)?;
        ext.inputs = Some(
            self.tokens(&a)
                .into_iter()
                .map(|(t, r)| self.spanned(t.to_string(), &r))
                .collect(),
        );
        Ok(())
    }

    /// `<compound:initial coordinate="..." value="..."/>`, once per coordinate.
    fn initial(&self, e: &Node<'a, 'i>, el: &str, ext: &mut Extensions) -> Result<()> {
        self.check_attrs(e, &["coordinate", "value"], &[], el)?;
        self.no_std_children(e, el, &[])?;
        let c = self.name_of(&self.req(e, "coordinate", el)?);
        let v = self.ext_num(&self.req(e, "value", el)?);
        if let Some((k, _)) = ext.initial.iter().find(|(k, _)| k.value == c.value) {
            return Err(self.src.diag(
                crate::error::Pos::from_location(&c.referenced),
                el,
                format!(
                    "coordinate '{}' already has an initial value (line {})",
                    c.value,
                    k.referenced.line()
                ),
                Some("give it once".into()),
            ));
        }
        ext.initial.insert(c, v);
        Ok(())
    }

    /// `<compound:proximity a="..." b="..." margin="..."/>` between two links'
    /// bodies, which need primitive collision geometry.
    fn proximity(&self, e: &Node<'a, 'i>, el: &str) -> Result<ProximitySpec> {
        self.check_attrs(e, &["a", "b", "margin", "stiffness", "delta"], &[], el)?;
        self.no_std_children(e, el, &[])?;
        let side = |attr: &str| -> Result<Name> {
            let a = self.req(e, attr, el)?;
            let li = self.find_link(a.value().trim(), &a.range_value(), el)?;
            let body = self.targets[li].body.clone();
            if let Some(m) = self.mesh_only.get(&body) {
                return Err(self.err(
                    &a.range_value(),
                    el,
                    format!("link '{}' has only mesh collision geometry ({m}), which compound does not read", a.value().trim()),
                    Some("add a <collision> with a <box>, <cylinder>, <sphere> or <capsule> approximating it".into()),
                ));
            }
            Ok(self.spanned(body, &a.range_value()))
        };
        let a = side("a")?;
        let b = side("b")?;
        Ok(ProximitySpec {
            a,
            b,
            margin: self.ext_num(&self.req(e, "margin", el)?),
            stiffness: self.attr(e, "stiffness").map(|a| self.ext_num(&a)),
            delta: self.attr(e, "delta").map(|a| self.ext_num(&a)),
        })
    }
}
