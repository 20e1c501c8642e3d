//! Scenario files as written: the YAML types of a scenario (what to simulate: the
//! model, initial state, formulation, integrator, duration, force elements,
//! recording, a controller), parsed with the same error standards as the model
//! format (file, line and column; unknown fields and duplicate keys rejected).
//! [`crate::simulation::scenario`] compiles them into a runnable scenario; the
//! reference is docs/format.md.

use crate::compile::parse_yaml;
use crate::description::spec::{Name, Num, NumList, Spanned};
use crate::error::{Result, Source};
use crate::formulation::FormulationKind;
use crate::simulation::IntegratorSpec;
use serde::Deserialize;
use std::collections::HashMap;
use std::path::Path;

/// The scenario file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioSpec {
    /// Optional name.
    #[serde(default)]
    pub name: Option<String>,
    /// Model file, relative to the scenario file.
    pub model: Spanned<String>,
    /// Simulated time (s).
    pub duration: Num,
    /// Formulation (default `baumgarte`).
    #[serde(default)]
    pub formulation: Option<Spanned<FormulationKind>>,
    /// Integrator.
    pub integrator: Spanned<IntegratorSpec>,
    /// Recording.
    #[serde(default)]
    pub record: Option<RecordSpec>,
    /// Baumgarte settings.
    #[serde(default)]
    pub baumgarte: Option<BaumgarteSpec>,
    /// Initial state.
    #[serde(default)]
    pub initial: Option<InitialSpec>,
    /// Force elements.
    #[serde(default)]
    pub forces: Vec<ForceSpec>,
    /// Run a refined simulation (half step / tolerance ÷ 10) and report the
    /// largest difference in q (default true).
    #[serde(default)]
    pub convergence_check: Option<bool>,
    /// A task-space controller acting on the plant.
    #[serde(default)]
    pub controller: Option<ControllerSpec>,
    /// Hydraulic run settings (`{saturation: false}` turns the limits off).
    #[serde(default)]
    pub hydraulics: Option<crate::hydraulics::HydraulicsRunSpec>,
}

/// Controller types.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControllerType {
    /// Traditional constrained operational space control (§5.2.1).
    TraditionalOsc,
    /// Extended operational space control (§5.2.2, §5.4).
    ExtendedOsc,
}

/// PD gains.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GainsSpec {
    /// kp (default 100).
    #[serde(default)]
    pub kp: Option<Num>,
    /// kd (default 20).
    #[serde(default)]
    pub kd: Option<Num>,
}

/// Controller-side joint-limit avoidance springs.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitAvoidanceSpec {
    /// Distance inside the structural limits (default 0.05).
    #[serde(default)]
    pub margin: Option<Num>,
    /// K (default 100).
    #[serde(default)]
    pub stiffness: Option<Num>,
    /// δ (default 0.01).
    #[serde(default)]
    pub delta: Option<Num>,
}

/// Reference interpolation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReferenceType {
    /// C² cubic spline, zero end velocities.
    CubicSpline,
    /// Minimum-jerk segments (rest at every waypoint).
    MinimumJerk,
    /// Sinusoids: `offset` + Σ amplitude sin(2πt/period + phase) per output.
    Sinusoid,
}

/// Task reference z_d(t) through time-stamped waypoints.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSpec {
    /// Interpolation (default cubic_spline).
    #[serde(rename = "type", default)]
    pub kind: Option<Spanned<ReferenceType>>,
    /// Waypoint times (increasing) (spline, minimum jerk).
    #[serde(default)]
    pub times: Option<NumList>,
    /// Waypoint values, one list of m outputs per time (spline, minimum jerk).
    #[serde(default)]
    pub values: Option<Spanned<Vec<NumList>>>,
    /// Offsets, one per output (sinusoid; default z(q0)).
    #[serde(default)]
    pub offset: Option<NumList>,
    /// Terms per output (sinusoid).
    #[serde(default)]
    pub terms: Option<Spanned<Vec<Vec<TermSpec>>>>,
}

/// One sinusoid term.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TermSpec {
    /// Amplitude.
    pub amplitude: Num,
    /// Period (s).
    pub period: Num,
    /// Phase (rad), default 0.
    #[serde(default)]
    pub phase: Option<Num>,
}

/// Self-motion reference v_d(t) = offset + Σ a sin(2πt/T + φ) per coordinate, on the
/// chart at the initial configuration (extended control only).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SelfMotionSpec {
    /// Gains (default 100/20).
    #[serde(default)]
    pub gains: Option<GainsSpec>,
    /// Offsets; default v(0) on the chart at q0.
    #[serde(default)]
    pub offset: Option<NumList>,
    /// Terms per self-motion coordinate.
    pub terms: Spanned<Vec<Vec<TermSpec>>>,
}

/// A task-space controller.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// Type.
    #[serde(rename = "type")]
    pub kind: Spanned<ControllerType>,
    /// Task gains.
    #[serde(default)]
    pub gains: Option<GainsSpec>,
    /// c of the −c M q̇ null-space / self-motion term (default 10), or
    /// `{c: 10, form: paper}` for the paper's law as printed.
    #[serde(default)]
    pub kinetic_damping: Option<KineticDampingSpec>,
    /// Joint-limit avoidance (omit for none).
    #[serde(default)]
    pub limit_avoidance: Option<LimitAvoidanceSpec>,
    /// Task reference.
    pub reference: ReferenceSpec,
    /// Self-motion reference (extended control).
    #[serde(default)]
    pub self_motion: Option<SelfMotionSpec>,
}

/// The kinetic damping of a controller: a rate c, or `{c, form}`.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum KineticDampingSpec {
    /// `{c: 10, form: paper}`.
    Full(KineticDampingFull),
    /// c alone (default form).
    Rate(Num),
}

/// `{c: 10, form: paper}`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KineticDampingFull {
    /// c (default 10).
    #[serde(default)]
    pub c: Option<Num>,
    /// `consistent` (default) or `paper`.
    #[serde(default)]
    pub form: Option<NullSpaceFormSpec>,
}

/// Form of the null-space terms (docs/format.md, "Controller null-space terms").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NullSpaceFormSpec {
    /// Dimensionally consistent (default).
    Consistent,
    /// As printed in the paper (§5.2).
    Paper,
}

/// Recording settings.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordSpec {
    /// Interval (s), default 0.01.
    #[serde(default)]
    pub dt: Option<Num>,
}

/// Baumgarte settings.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaumgarteSpec {
    /// α (default 100).
    #[serde(default)]
    pub alpha: Option<Num>,
    /// β (default 20).
    #[serde(default)]
    pub beta: Option<Num>,
    /// Project onto the constraints after each step (default false).
    #[serde(default)]
    pub project: Option<bool>,
}

/// Initial state: configuration overrides (assembled) and velocities.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    /// Coordinate values overriding the model's initial configuration.
    #[serde(default)]
    pub q: HashMap<Name, Num>,
    /// Input velocities ẏ(0), in the order of the model's inputs; q̇(0) = f'(y0) ẏ(0).
    #[serde(default)]
    pub ydot: Option<NumList>,
}

/// Force element types.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ForceType {
    /// Exponential springs at the model's coordinate limits.
    JointLimits,
    /// −c M q̇.
    KineticDamping,
    /// −c q̇_i.
    Viscous,
    /// Actuator force P^y at an input.
    Input,
    /// Task force P^z at an output.
    Task,
    /// Generalized force on a coordinate.
    Coordinate,
    /// The model's proximity limits (`proximity:` pairs).
    Proximity,
}

/// A force element.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForceSpec {
    /// Type.
    #[serde(rename = "type")]
    pub kind: Spanned<ForceType>,
    /// Joint limits: K (N), default 100.
    #[serde(default)]
    pub stiffness: Option<Num>,
    /// Joint limits: δ (m or rad), default 0.01.
    #[serde(default)]
    pub delta: Option<Num>,
    /// Damping coefficient.
    #[serde(default)]
    pub c: Option<Num>,
    /// Coordinate name (viscous, coordinate).
    #[serde(default)]
    pub coordinate: Option<Name>,
    /// Input coordinate name (input).
    #[serde(default)]
    pub input: Option<Name>,
    /// Output name (task).
    #[serde(default)]
    pub output: Option<Name>,
    /// Value: a number or an expression in `t` (input, task, coordinate).
    #[serde(default)]
    pub value: Option<Num>,
}

/// Read and parse a scenario file (a regular file of bounded size), saying so
/// when it is a model file instead.
pub fn read_scenario_spec(path: &Path) -> Result<(ScenarioSpec, Source)> {
    let text = crate::description::input::read_input(path, "scenario")?;
    let (spec, src): (ScenarioSpec, Source) = parse_yaml(&text, &path.display().to_string())
        .map_err(|e| {
            crate::compile::wrong_kind(
                e,
                &text,
                &["bodies:", "joints:"],
                "this looks like a model file (it has `bodies:` and `joints:`), but a scenario file was expected",
                "write a scenario that names the model (`model: FILE`, `duration:`, `integrator:`; see docs/format.md), or use `compound check FILE` for a model",
            )
        })?;
    Ok((spec, src))
}
