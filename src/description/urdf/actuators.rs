//! `<compound:actuator>`: a linear actuator between two points whose length is a
//! coordinate, with its limits and initial length.

use super::Reader;
use crate::description::spec::*;
use crate::error::Result;
use roxmltree::Node;

impl<'a, 'i> Reader<'a, 'i> {
    /// `<compound:actuator name type coordinate lower upper initial>` with its
    /// `<compound:from>` and `<compound:to>` points.
    pub(super) fn actuator(&self, e: &Node<'a, 'i>, el: &str) -> Result<ActuatorSpec> {
        self.check_attrs(
            e,
            &["name", "type", "coordinate", "lower", "upper", "initial"],
            &[],
            el,
        )?;
        self.no_std_children(e, el, &["from", "to"])?;
        let name = self.name_of(&self.req(e, "name", el)?);
        let kind = match self.attr(e, "type") {
            None => None,
            Some(a) if a.value().trim() == "linear" => {
                Some(self.spanned(ActuatorType::Linear, &a.range_value()))
            }
            Some(a) => {
                return Err(self.err(
                    &a.range_value(),
                    el,
                    format!("unknown actuator type '{}'", a.value()),
                    Some("the only type is `linear`".into()),
                ))
            }
        };
        let coordinate = self.name_of(&self.req(e, "coordinate", el)?);
        let limits = self.ext_limits(e, el)?;
        let initial = self.attr(e, "initial").map(|a| self.ext_num(&a));
        Ok(ActuatorSpec {
            name,
            kind,
            coordinate,
            from: self.point_ref(e, "from", el)?,
            to: self.point_ref(e, "to", el)?,
            limits,
            initial,
        })
    }

    /// `lower` and `upper` of an extension element: both or neither.
    pub(super) fn ext_limits(&self, e: &Node<'a, 'i>, el: &str) -> Result<Option<NumList>> {
        let lo = self.attr(e, "lower");
        let hi = self.attr(e, "upper");
        match (&lo, &hi) {
            (None, None) => Ok(None),
            (Some(l), Some(h)) => {
                let r = l.range_value().start.min(h.range_value().start)
                    ..l.range_value().end.max(h.range_value().end);
                Ok(Some(
                    self.spanned(vec![self.ext_num(l), self.ext_num(h)], &r),
                ))
            }
            _ => Err(self.err(
                &self.tag_range(e),
                el,
                "give both `lower` and `upper`, or neither",
                None,
            )),
        }
    }
}
