//! The self-motion basis V at a configuration in words: for each self-motion
//! coordinate v_c, the coordinates that the column V e_c moves and their rates per
//! unit of v_c (V spans ker Λ_q, paper Eq. 4.11; q̇ = V v̇ along SMM(z)).

use crate::kinematics::chart::Chart;
use crate::model::{CoordinateKind, JointKind, Model};
use serde::Serialize;

/// One coordinate moved by a self-motion direction.
#[derive(Debug, Clone, Serialize)]
pub struct CoordinateRate {
    /// Coordinate name.
    pub coordinate: String,
    /// ∂q_i/∂v_c (unit per unit of v).
    pub rate: f64,
    /// `rad`, `m`, or empty (Euler parameters).
    pub unit: String,
}

/// The coordinates each self-motion coordinate moves (largest first; rates below
/// 1e-3 of the largest left out), or None if no chart exists at `q`. The columns
/// are those of the chart at `q` that `ik --v`, `selfmotion` and self-motion
/// references use (v = Vᵀq), signs included.
pub fn self_motion_directions(model: &Model, q: &[f64]) -> Option<Vec<Vec<CoordinateRate>>> {
    if model.nv() == 0 {
        return Some(Vec::new());
    }
    let chart = Chart::new(model, q).ok()?;
    let dirs = (0..model.nv())
        .map(|c| {
            let col = chart.v_mat.column(c);
            let max = col.iter().map(|x| x.abs()).fold(0.0, f64::max);
            let mut moves: Vec<CoordinateRate> = col
                .iter()
                .enumerate()
                .filter(|(_, x)| x.abs() > 1e-3 * max)
                .map(|(i, x)| CoordinateRate {
                    coordinate: model.coordinates[i].name.clone(),
                    rate: *x,
                    unit: unit_of(model, i).into(),
                })
                .collect();
            moves.sort_by(|a, b| b.rate.abs().total_cmp(&a.rate.abs()));
            moves
        })
        .collect();
    Some(dirs)
}

fn unit_of(model: &Model, i: usize) -> &'static str {
    match model.coordinates[i].kind {
        CoordinateKind::ActuatorLength { .. } => "m",
        CoordinateKind::Joint { joint, .. } => match model.joints[joint.0].kind {
            JointKind::Revolute { .. } => "rad",
            JointKind::Prismatic { .. } => "m",
            _ => "",
        },
    }
}

/// "v1 moves boom_angle +0.41 rad, bucket_cyl −0.12 m, … per unit of v1".
pub fn describe(c: usize, moves: &[CoordinateRate]) -> String {
    let parts: Vec<String> = moves
        .iter()
        .map(|m| {
            let u = if m.unit.is_empty() {
                String::new()
            } else {
                format!(" {}", m.unit)
            };
            format!("{} {:+.4}{u}", m.coordinate, m.rate)
        })
        .collect();
    format!(
        "v{} moves {} per unit of v{}",
        c + 1,
        parts.join(", "),
        c + 1
    )
}
