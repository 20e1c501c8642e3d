//! Hydraulic actuators: double-acting cylinders (bore, rod, pressure and flow
//! limits) on actuator-length coordinates and rotary motors (displacement) on
//! revolute coordinates, with the static relations of fluid power:
//! chamber pressure p = P / A (cap side A = πD²/4 for an extending force, rod side
//! A = π(D² − d²)/4 for a retracting one), flow Q = A |ℓ̇| into the chamber that
//! grows, hydraulic power p Q; for a motor p = 2π|T| / V_g and Q = V_g|ω| / 2π
//! (V_g the displacement per revolution).

pub(crate) mod compile;
pub mod record;

use crate::model::CoordId;

/// What kind of hydraulic actuator drives a coordinate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HydraulicKind {
    /// Double-acting cylinder on an actuator-length coordinate.
    Cylinder {
        /// Bore (piston) diameter D (m).
        bore: f64,
        /// Rod diameter d < D (m).
        rod: f64,
    },
    /// Rotary motor (with its gear) on a revolute coordinate.
    Motor {
        /// Displacement V_g per revolution of the coordinate (m³/rev).
        displacement: f64,
    },
}

/// A hydraulic actuator on one coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct Hydraulic {
    /// The coordinate it drives.
    pub coord: CoordId,
    /// Cylinder or motor data.
    pub kind: HydraulicKind,
    /// Relief-valve pressure limit (Pa), if any.
    pub pressure_limit: Option<f64>,
    /// Pump / valve flow limit (m³/s), if any.
    pub flow_limit: Option<f64>,
}

/// The scenario's `hydraulics:` settings (docs/format.md, "Hydraulic saturation").
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HydraulicsRunSpec {
    /// Enforce the declared pressure and flow limits on the controller's command
    /// (default true; `false` for the unlimited law, e.g. the paper comparison).
    #[serde(default = "yes")]
    pub saturation: bool,
}

fn yes() -> bool {
    true
}

/// Which chamber carries the load.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Chamber {
    /// Cap (piston) side: an extending (pushing) force.
    Cap,
    /// Rod (annulus) side: a retracting (pulling) force.
    Rod,
    /// A motor's high-pressure port.
    Motor,
}

impl Hydraulic {
    /// Effective area (m²) of the chamber that carries a force of sign `force`
    /// (cylinders), or V_g / 2π (m³/rad) for a motor.
    pub fn area(&self, force: f64) -> (f64, Chamber) {
        match self.kind {
            HydraulicKind::Cylinder { bore, rod } => {
                if force >= 0.0 {
                    (std::f64::consts::PI * bore * bore / 4.0, Chamber::Cap)
                } else {
                    (
                        std::f64::consts::PI * (bore * bore - rod * rod) / 4.0,
                        Chamber::Rod,
                    )
                }
            }
            HydraulicKind::Motor { displacement } => {
                (displacement / (2.0 * std::f64::consts::PI), Chamber::Motor)
            }
        }
    }

    /// Load pressure p = |P| / A (Pa) of the chamber that holds the generalized
    /// force P (N for a cylinder, N m for a motor).
    pub fn pressure(&self, force: f64) -> (f64, Chamber) {
        let (a, ch) = self.area(force);
        (force.abs() / a, ch)
    }

    /// Flow Q = A |rate| (m³/s) into the chamber that grows at coordinate rate
    /// `rate` (m/s, rad/s).
    pub fn flow(&self, rate: f64) -> f64 {
        // Extending fills the cap side, retracting the rod side.
        self.area(rate).0 * rate.abs()
    }

    /// The largest force (N or N m) the pressure limit allows in the direction of
    /// `force`, if there is a pressure limit.
    pub fn force_limit(&self, force: f64) -> Option<f64> {
        self.pressure_limit.map(|p| p * self.area(force).0)
    }

    /// The largest rate (m/s or rad/s) the flow limit allows in the direction of
    /// `rate`, if there is a flow limit.
    pub fn rate_limit(&self, rate: f64) -> Option<f64> {
        self.flow_limit.map(|q| q / self.area(rate).0)
    }
}

/// Hydraulic power p Q (W) delivered to an actuator holding force `force` at rate
/// `rate`; negative when the load drives the actuator (p Q is then returned to
/// the valve as throttled flow).
pub fn hydraulic_power(force: f64, rate: f64) -> f64 {
    force * rate
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A 100/60 mm cylinder, 30 MPa, 2 L/s (shared with the saturation tests).
    pub(crate) fn cyl() -> Hydraulic {
        Hydraulic {
            coord: CoordId(0),
            kind: HydraulicKind::Cylinder {
                bore: 0.1,
                rod: 0.06,
            },
            pressure_limit: Some(30e6),
            flow_limit: Some(2e-3),
        }
    }

    #[test]
    fn cylinder_pressures_flows_and_limits_by_hand() {
        let c = cyl();
        let cap = std::f64::consts::PI * 0.01 / 4.0; // 7.853981e-3 m²
        let ann = std::f64::consts::PI * (0.01 - 0.0036) / 4.0; // 5.026548e-3 m²
        let (p, ch) = c.pressure(1e5);
        assert_eq!(ch, Chamber::Cap);
        assert!((p - 1e5 / cap).abs() < 1e-6 * p, "{p}");
        let (p, ch) = c.pressure(-1e5);
        assert_eq!(ch, Chamber::Rod);
        assert!((p - 1e5 / ann).abs() < 1e-6 * p, "{p}");
        assert!((c.flow(0.2) - 0.2 * cap).abs() < 1e-15);
        assert!((c.flow(-0.2) - 0.2 * ann).abs() < 1e-15);
        assert!((c.force_limit(1.0).unwrap() - 30e6 * cap).abs() < 1e-6);
        assert!((c.force_limit(-1.0).unwrap() - 30e6 * ann).abs() < 1e-6);
        assert!((c.rate_limit(-1.0).unwrap() - 2e-3 / ann).abs() < 1e-12);
    }

    #[test]
    fn motor_pressure_from_torque_and_displacement() {
        // 1 L/rev: 1000 N m needs 2π · 1000 / 1e-3 Pa = 6.283 MPa.
        let m = Hydraulic {
            coord: CoordId(0),
            kind: HydraulicKind::Motor { displacement: 1e-3 },
            pressure_limit: None,
            flow_limit: None,
        };
        let (p, ch) = m.pressure(-1000.0);
        assert_eq!(ch, Chamber::Motor);
        assert!((p - 6.283185307e6).abs() < 1.0, "{p}");
        // 1 rad/s: 1e-3 / 2π m³/s.
        assert!((m.flow(1.0) - 1e-3 / (2.0 * std::f64::consts::PI)).abs() < 1e-15);
        assert_eq!(m.force_limit(1.0), None);
    }
}
