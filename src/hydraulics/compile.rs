//! Compile the `hydraulics:` section of a model (docs/format.md): each entry names
//! a coordinate and gives a cylinder (`bore`, `rod`) or a motor (`displacement`).

use super::{Hydraulic, HydraulicKind};
use crate::compile::{pos, Ctx};
use crate::description::spec::{HydraulicSpec, ModelSpec};
use crate::error::Result;
use crate::model::{CoordinateKind, JointKind, Model};

/// The hydraulic actuators of `spec`, checked against `model`.
pub(crate) fn compile_hydraulics(
    ctx: &Ctx,
    spec: &ModelSpec,
    model: &Model,
) -> Result<Vec<Hydraulic>> {
    let mut out: Vec<Hydraulic> = Vec::new();
    for h in &spec.hydraulics {
        let el = format!("hydraulics '{}'", h.coordinate.value);
        let Some(coord) = model.coord(&h.coordinate.value) else {
            return Err(ctx.err(
                pos(&h.coordinate),
                &el,
                format!("no coordinate '{}'", h.coordinate.value),
                Some(
                    crate::error::did_you_mean(
                        &h.coordinate.value,
                        model.coordinates.iter().map(|c| c.name.as_str()),
                    )
                    .map(|d| format!("did you mean '{d}'?"))
                    .unwrap_or_else(|| {
                        format!("name one of: {}", model.coordinate_names().join(", "))
                    }),
                ),
            ));
        };
        if out.iter().any(|o| o.coord == coord) {
            return Err(ctx.err(
                pos(&h.coordinate),
                &el,
                "a second hydraulic actuator on the same coordinate",
                None,
            ));
        }
        let kind = hydraulic_kind(ctx, h, model, coord, &el)?;
        let positive =
            |n: &Option<crate::description::spec::Num>, what: &str| -> Result<Option<f64>> {
                match n {
                    None => Ok(None),
                    Some(n) => {
                        let v = ctx.num(n, &el)?;
                        if v > 0.0 {
                            Ok(Some(v))
                        } else {
                            Err(ctx.err(pos(n), &el, format!("{what} must be > 0, got {v}"), None))
                        }
                    }
                }
            };
        let pressure_limit = positive(&h.pressure_limit, "pressure_limit (Pa)")?;
        let flow_limit = positive(&h.flow_limit, "flow_limit (m³/s)")?;
        out.push(Hydraulic {
            coord,
            kind,
            pressure_limit,
            flow_limit,
        });
    }
    Ok(out)
}

fn hydraulic_kind(
    ctx: &Ctx,
    h: &HydraulicSpec,
    model: &Model,
    coord: crate::model::CoordId,
    el: &str,
) -> Result<HydraulicKind> {
    let at = pos(&h.coordinate);
    let c = &model.coordinates[coord.0];
    match (&h.bore, &h.rod, &h.displacement) {
        (Some(b), Some(r), None) => {
            let linear = match c.kind {
                CoordinateKind::ActuatorLength { .. } => true,
                CoordinateKind::Joint { joint, .. } => {
                    matches!(model.joints[joint.0].kind, JointKind::Prismatic { .. })
                }
            };
            if !linear {
                return Err(ctx.err(
                    at,
                    el,
                    "a cylinder (bore, rod) drives an actuator length or a prismatic coordinate",
                    Some("name the coordinate of an entry of `actuators:`".into()),
                ));
            }
            let (bore, rod) = (ctx.num(b, el)?, ctx.num(r, el)?);
            if !(bore > 0.0 && rod > 0.0 && rod < bore) {
                return Err(ctx.err(
                    pos(r),
                    el,
                    format!("need 0 < rod < bore, got bore {bore} m, rod {rod} m"),
                    Some("diameters in metres, e.g. bore: 0.14, rod: 0.1".into()),
                ));
            }
            Ok(HydraulicKind::Cylinder { bore, rod })
        }
        (None, None, Some(dv)) => {
            let revolute = match c.kind {
                CoordinateKind::Joint { joint, .. } => {
                    matches!(model.joints[joint.0].kind, JointKind::Revolute { .. })
                }
                _ => false,
            };
            if !revolute {
                return Err(ctx.err(
                    at,
                    el,
                    "a motor (displacement) drives a revolute joint coordinate",
                    None,
                ));
            }
            let displacement = ctx.num(dv, el)?;
            if displacement <= 0.0 {
                return Err(ctx.err(pos(dv), el, "displacement must be > 0 (m³/rev)", None));
            }
            Ok(HydraulicKind::Motor { displacement })
        }
        _ => Err(ctx.err(
            at,
            el,
            "give either `bore` and `rod` (a cylinder) or `displacement` (a motor)",
            None,
        )),
    }
}
