//! `<compound:hydraulic>`: the hydraulic data of one actuated coordinate, a
//! cylinder (`bore`, `rod`) or a rotary motor (`displacement`); one element per
//! entry of the YAML `hydraulics:` list, with the same keys as attributes.

use super::Reader;
use crate::description::spec::*;
use crate::error::Result;
use roxmltree::Node;

/// The attributes of `<compound:hydraulic>`: the keys of a YAML `hydraulics:` entry.
const HYDRAULIC_ATTRS: &[&str] = &[
    "coordinate",
    "bore",
    "rod",
    "displacement",
    "pressure_limit",
    "flow_limit",
];

impl<'a, 'i> Reader<'a, 'i> {
    /// `<compound:hydraulic coordinate bore rod displacement pressure_limit
    /// flow_limit/>`. Which combination is valid, the ranges and the coordinate's
    /// existence and kind are checked by the shared compiler
    /// (`crate::hydraulics::compile`), at the positions of these attributes.
    pub(super) fn hydraulic(&self, e: &Node<'a, 'i>, el: &str) -> Result<HydraulicSpec> {
        let named;
        let el = match e.attribute("coordinate") {
            Some(c) => {
                named = format!("compound:hydraulic '{}'", c.trim());
                &named
            }
            None => el,
        };
        self.check_attrs(e, HYDRAULIC_ATTRS, &[], el)?;
        self.no_std_children(e, el, &[])?;
        let num = |name: &str| self.attr(e, name).map(|a| self.ext_num(&a));
        Ok(HydraulicSpec {
            coordinate: self.name_of(&self.req(e, "coordinate", el)?),
            bore: num("bore"),
            rod: num("rod"),
            displacement: num("displacement"),
            pressure_limit: num("pressure_limit"),
            flow_limit: num("flow_limit"),
        })
    }
}
