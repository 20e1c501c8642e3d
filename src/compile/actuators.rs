//! Linear actuators: two points on two bodies whose distance is a coordinate,
//! with its length limits and initial length.

use super::{limits_pair, pos, Compiler, CoordDecl};
use crate::error::{Pos, Result};
use crate::model::*;

impl Compiler<'_> {
    /// The actuators and the declarations of their length coordinates.
    pub(super) fn actuators(&mut self) -> Result<()> {
        let spec = self.spec;
        let mut act_pos: Vec<Pos> = Vec::new();
        for a in &spec.actuators {
            let el = format!("actuator '{}'", a.name.value);
            if let Some(i) = self.actuators.iter().position(|x| x.name == a.name.value) {
                return Err(self.ctx.err(
                    pos(&a.name),
                    &el,
                    format!(
                        "duplicate actuator name (first declared at line {})",
                        act_pos[i].line
                    ),
                    None,
                ));
            }
            let from = self.find_point(&a.from, &el)?;
            let to = self.find_point(&a.to, &el)?;
            if self.points[from.0].body == self.points[to.0].body {
                return Err(self.ctx.err(
                    pos(&a.to.body),
                    &el,
                    "both ends are on the same body, so the length cannot change",
                    Some("attach the ends to two different bodies".into()),
                ));
            }
            let limits = match &a.limits {
                Some(l) => {
                    let (lo, hi) = limits_pair(&self.ctx, l, &el)?;
                    if lo <= 0.0 {
                        let at = l
                            .value
                            .first()
                            .map(pos)
                            .filter(|q| q.is_known())
                            .unwrap_or(pos(l));
                        return Err(self.ctx.err(
                        at,
                        &el,
                        format!("the lower length limit must be positive, got {lo}"),
                        Some("an actuator length is the distance between its end points; give `limits: [shortest, longest]` in m with 0 < shortest < longest".into()),
                    ));
                    }
                    Some((lo, hi))
                }
                None => None,
            };
            let initial = match &a.initial {
                Some(n) => {
                    let v = self.ctx.num(n, &el)?;
                    if v <= 0.0 {
                        return Err(self.ctx.err(
                        pos(n),
                        &el,
                        format!("the initial length must be positive, got {v}"),
                        Some("an actuator length is the distance between its end points: give it in m (> 0), or leave `initial` out to take it from the geometry of the initial guess".into()),
                    ));
                    }
                    Some(v)
                }
                None => None,
            };
            self.coord_decls.push(CoordDecl {
                name: a.coordinate.value.clone(),
                pos: pos(&a.coordinate),
                kind: CoordinateKind::ActuatorLength {
                    actuator: self.actuators.len(),
                },
                limits,
                initial,
            });
            self.actuators.push(Actuator {
                name: a.name.value.clone(),
                coord: CoordId(0),
                from,
                to,
            });
            act_pos.push(pos(&a.name));
        }
        Ok(())
    }
}
