//! Units of coordinates, forces and outputs, from the model (empty when the
//! model is unknown).

use crate::model::{CoordinateKind, JointKind, Model};

/// Whether coordinate `name` is an angle (a revolute or spherical joint
/// coordinate); None when the model or the coordinate is unknown.
pub fn is_angle_coord(model: Option<&Model>, name: &str) -> Option<bool> {
    let m = model?;
    let c = &m.coordinates[m.coord(name)?.0];
    Some(match c.kind {
        CoordinateKind::Joint { joint, .. } => matches!(
            m.joints[joint.0].kind,
            JointKind::Revolute { .. } | JointKind::Spherical
        ),
        CoordinateKind::ActuatorLength { .. } => false,
    })
}

/// The unit of coordinate `name`: "rad", "m" or "".
pub fn coord_unit(model: Option<&Model>, name: &str) -> &'static str {
    match is_angle_coord(model, name) {
        Some(true) => "rad",
        Some(false) => "m",
        None => "",
    }
}

/// The unit of the generalized force along coordinate `name`: "N·m", "N" or "".
pub fn force_unit(model: Option<&Model>, name: &str) -> &'static str {
    match is_angle_coord(model, name) {
        Some(true) => "N·m",
        Some(false) => "N",
        None => "",
    }
}

/// Whether output `name` is an angle; None when unknown.
pub fn output_is_angle(model: Option<&Model>, name: &str) -> Option<bool> {
    model?
        .outputs
        .iter()
        .find(|o| o.name == name)
        .map(|o| o.is_angle)
}

/// The unit of output `name`: "rad", "m" or "".
pub fn output_unit(model: Option<&Model>, name: &str) -> &'static str {
    match output_is_angle(model, name) {
        Some(true) => "rad",
        Some(false) => "m",
        None => "",
    }
}

/// `what [unit]`, or `what` when the unit is empty.
pub fn unit_label(what: &str, unit: &str) -> String {
    if unit.is_empty() {
        what.to_string()
    } else {
        format!("{what} [{unit}]")
    }
}
