//! Proximity pairs: two bodies with geometry, a margin, a stiffness and a
//! smoothing width (dynamics/proximity.rs evaluates them).

use super::{pos, Compiler};
use crate::error::Result;
use crate::model::*;

impl Compiler<'_> {
    /// The proximity pairs; both bodies need geometry, the parameters are positive.
    pub(super) fn proximity(&mut self) -> Result<()> {
        let spec = self.spec;
        for pspec in &spec.proximity {
            let el = format!("proximity pair '{}'–'{}'", pspec.a.value, pspec.b.value);
            let a = self.find_body(&pspec.a, &el)?;
            let b = self.find_body(&pspec.b, &el)?;
            if a == b {
                return Err(self.ctx.err(
                    pos(&pspec.b),
                    &el,
                    "a body cannot be paired with itself",
                    None,
                ));
            }
            for (id, n) in [(a, &pspec.a), (b, &pspec.b)] {
                if self.bodies[id.0].shapes.is_empty() {
                    return Err(self.ctx.err(
                        pos(n),
                        &el,
                        format!("body '{}' has no geometry", n.value),
                        Some("add `geometry:` to the body".into()),
                    ));
                }
            }
            let margin = self.ctx.num(&pspec.margin, &el)?;
            let stiffness = pspec
                .stiffness
                .as_ref()
                .map(|s| self.ctx.num(s, &el))
                .transpose()?
                .unwrap_or(100.0);
            let delta = pspec
                .delta
                .as_ref()
                .map(|s| self.ctx.num(s, &el))
                .transpose()?
                .unwrap_or(0.01);
            if margin <= 0.0 || stiffness <= 0.0 || delta <= 0.0 {
                return Err(self.ctx.err(
                    pos(&pspec.a),
                    &el,
                    "margin, stiffness and delta must be positive",
                    None,
                ));
            }
            self.proximity.push(ProximityPair {
                a,
                b,
                margin,
                stiffness,
                delta,
            });
        }
        Ok(())
    }
}
