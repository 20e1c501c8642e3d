//! The initial configuration: values given under `initial:` (or on joints and
//! actuators), and the initial guess q for assembly.

use super::{pos, Compiler};
use crate::error::Result;
use crate::model::*;

impl Compiler<'_> {
    /// The initial values under `initial:`, each coordinate in one place only, and
    /// the guess: given values, else 0 (1 for the first Euler parameter), moved to
    /// the middle of the limits if outside.
    pub(super) fn initial(&mut self) -> Result<()> {
        let spec = self.spec;
        let mut initial_map: Vec<_> = spec.initial.iter().collect();
        initial_map.sort_by_key(|(k, _)| (k.referenced.line(), k.referenced.column()));
        for (k, v) in initial_map {
            let c = self.find_coord(k, "initial")?;
            if self.initial[c.0].is_some() {
                return Err(self.ctx.err(
                    pos(k),
                    "initial",
                    format!(
                        "coordinate '{}' already has an initial value in its joint or actuator",
                        k.value
                    ),
                    Some("give it in one place only".into()),
                ));
            }
            let value = self.ctx.num(v, "initial")?;
            if let CoordinateKind::ActuatorLength { actuator } = self.coordinates[c.0].kind {
                if value <= 0.0 {
                    return Err(self.ctx.err(
                    pos(v),
                    "initial",
                    format!(
                        "coordinate '{}' is the length of actuator '{}' and must be positive, got {value}",
                        k.value, self.actuators[actuator].name
                    ),
                    Some("give the distance between the actuator's end points in m (> 0), or leave it out to take it from the geometry of the initial guess".into()),
                ));
                }
            }
            self.initial[c.0] = Some(value);
        }
        self.q_guess = self.initial.iter().map(|v| v.unwrap_or(0.0)).collect();
        for j in &self.joints {
            if j.kind == JointKind::Spherical
                && j.coords.iter().all(|c| self.initial[c.0].is_none())
            {
                self.q_guess[j.coords[0].0] = 1.0;
            }
        }
        for (qi, c) in self.coordinates.iter().enumerate() {
            if self.initial[qi].is_none() {
                if let Some((lo, hi)) = c.limits {
                    if !(lo..=hi).contains(&self.q_guess[qi]) {
                        self.q_guess[qi] = 0.5 * (lo + hi);
                    }
                }
            }
        }
        Ok(())
    }
}

/// Actuator lengths not given: taken from the geometry of the guess.
pub(super) fn actuator_lengths_from_guess(model: &mut Model) {
    let poses = crate::kinematics::maps::body_poses_f64(model, &model.q_guess);
    for a in &model.actuators {
        if model.initial[a.coord.0].is_none() {
            let pa = poses[model.points[a.from.0].body.0].point(&model.points[a.from.0].local);
            let pb = poses[model.points[a.to.0].body.0].point(&model.points[a.to.0].local);
            let d = crate::math::sub(&pa, &pb);
            model.q_guess[a.coord.0] = crate::math::dot(&d, &d).sqrt();
        }
    }
}
