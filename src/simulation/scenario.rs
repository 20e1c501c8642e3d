//! Scenario files: what to simulate (model, initial state, formulation, integrator,
//! duration, force elements, recording), with the same error standards as the model
//! format (file, line and column; unknown fields and duplicate keys rejected).
//!
//! See `docs/dynamics.md` for the reference. The runner writes `trajectory.csv`,
//! `summary.json` and, for controlled runs, `metrics.json` (see [`write_outputs`]).

use crate::compile::{parse_yaml, pos, Ctx};
use crate::control::reference::Reference;
use crate::description::expr::Expr;
use crate::description::spec::{Name, Num, NumList, NumSpec, Spanned};
use crate::dynamics::forces::{ForceElement, Forces, TimeFunction};
use crate::error::{did_you_mean, Error, Pos, Result, Source};
use crate::formulation::{qdot_from_input_velocity, FormulationKind};
use crate::model::Model;
use crate::simulation::{simulate, IntegratorSpec, SimulationOptions, Trajectory};
use serde::Deserialize;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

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

/// A compiled controller description (builds fresh controller instances).
#[derive(Debug, Clone)]
pub struct ControllerConfig {
    /// Type.
    pub kind: ControllerType,
    /// Task gains.
    pub gains: crate::control::Gains,
    /// Null-space terms.
    pub null_space: crate::control::NullSpaceTerms,
    /// Interpolation.
    pub reference_kind: ReferenceType,
    /// Waypoint times.
    pub times: Vec<f64>,
    /// Waypoint values.
    pub values: Vec<Vec<f64>>,
    /// Sinusoid components (type sinusoid).
    pub sinusoid: Vec<crate::control::reference::SinusoidComponent>,
    /// Self-motion: gains and components (offsets resolved).
    pub self_motion: Option<(
        crate::control::Gains,
        Vec<crate::control::reference::SinusoidComponent>,
    )>,
    /// Enforce the hydraulic pressure and flow limits on the command.
    pub saturation: bool,
}

impl ControllerConfig {
    fn task_reference(&self) -> Result<Box<dyn crate::control::reference::Reference>> {
        let bad = |e: crate::control::reference::TrajectoryError| {
            Error::numerical("reference", e.to_string(), vec![], None)
        };
        Ok(match self.reference_kind {
            ReferenceType::CubicSpline => Box::new(
                crate::control::reference::CubicSpline::new(&self.times, &self.values)
                    .map_err(bad)?,
            ),
            ReferenceType::MinimumJerk => Box::new(
                crate::control::reference::MinimumJerk::new(&self.times, &self.values)
                    .map_err(bad)?,
            ),
            ReferenceType::Sinusoid => Box::new(
                crate::control::reference::Sinusoid::new(self.sinusoid.clone()).map_err(bad)?,
            ),
        })
    }

    /// A fresh controller for a run from `q0`.
    pub fn build(&self, model: &Model, q0: &[f64]) -> Result<Box<dyn crate::control::Controller>> {
        let c = self.build_unsaturated(model, q0)?;
        Ok(
            match self.saturation && crate::control::Saturated::applies_to(model) {
                true => Box::new(crate::control::Saturated::new(model, c)),
                false => c,
            },
        )
    }

    fn build_unsaturated(
        &self,
        model: &Model,
        q0: &[f64],
    ) -> Result<Box<dyn crate::control::Controller>> {
        let reference = self.task_reference()?;
        Ok(match self.kind {
            ControllerType::TraditionalOsc => Box::new(crate::control::TraditionalOsc::new(
                model,
                reference,
                self.gains,
                self.null_space.clone(),
            )?),
            ControllerType::ExtendedOsc => {
                let sm = match &self.self_motion {
                    Some((g, comps)) => Some(crate::control::SelfMotionReference {
                        reference: Box::new(
                            crate::control::reference::Sinusoid::new(comps.clone()).map_err(
                                |e| {
                                    Error::numerical(
                                        "self-motion reference",
                                        e.to_string(),
                                        vec![],
                                        None,
                                    )
                                },
                            )?,
                        ),
                        gains: *g,
                    }),
                    None => None,
                };
                Box::new(crate::control::ExtendedOsc::new(
                    model,
                    q0,
                    reference,
                    self.gains,
                    self.null_space.clone(),
                    sm,
                )?)
            }
        })
    }

    /// Initial velocity consistent with the reference: q̇(0) = [s_q; Φ_q]⁺[ż_d(0); 0]
    /// (§5.2), or H(q0)[ż_d(0); v̇_d(0)] when self-motion is tracked (§5.4).
    pub fn initial_velocity(&self, model: &Model, q0: &[f64]) -> Result<Vec<f64>> {
        let r = self.task_reference()?;
        let m = model.nz();
        let (mut p, mut v, mut a) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
        r.eval(0.0, &mut p, &mut v, &mut a);
        if let Some((_, comps)) = &self.self_motion {
            let sm = crate::control::reference::Sinusoid::new(comps.clone()).map_err(|e| {
                Error::numerical("self-motion reference", e.to_string(), vec![], None)
            })?;
            let nv = model.nv();
            let (mut vp, mut vv, mut va) = (vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]);
            sm.eval(0.0, &mut vp, &mut vv, &mut va);
            let chart = crate::kinematics::chart::Chart::new(model, q0)?;
            let mut ev = crate::kinematics::chart::ChartEvaluator::new(model, &chart);
            let z: Vec<f64> = chart.z_bar.iter().copied().collect();
            let vb: Vec<f64> = chart.v_bar.iter().copied().collect();
            ev.solve(model, &chart, &z, &vb)?;
            ev.compute_h(model, &chart);
            let wd = nalgebra::DVector::from_iterator(m + nv, v.iter().chain(&vv).copied());
            return Ok((&ev.h * wd).iter().copied().collect());
        }
        let mut d = crate::model::data::Data::new(model);
        d.update_jacobians(model, q0);
        let (k, nc) = (model.nq(), model.nc());
        let mut j = nalgebra::DMatrix::zeros(m + nc, k);
        j.rows_mut(0, m).copy_from(&d.s_q);
        j.rows_mut(m, nc).copy_from(&d.phi_q);
        let rhs = nalgebra::DVector::from_iterator(
            m + nc,
            v.iter().copied().chain(std::iter::repeat_n(0.0, nc)),
        );
        let pinv = j.pseudo_inverse(1e-12).map_err(|e| {
            Error::numerical(
                "initial velocity",
                e.to_string(),
                model.named_configuration(q0),
                None,
            )
        })?;
        Ok((pinv * rhs).iter().copied().collect())
    }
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

/// A compiled scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Name.
    pub name: String,
    /// Path of the model file.
    pub model_path: PathBuf,
    /// The model.
    pub model: Model,
    /// Forces.
    pub forces: Forces,
    /// Options.
    pub options: SimulationOptions,
    /// Assembled initial configuration.
    pub q0: Vec<f64>,
    /// Initial velocity.
    pub qdot0: Vec<f64>,
    /// Whether to run the convergence check.
    pub convergence_check: bool,
    /// Controller, if any.
    pub controller: Option<ControllerConfig>,
    /// The overrides it was loaded with ([`crate::simulation::overrides`]).
    pub overrides: Vec<crate::compile::overrides::Override>,
}

fn located(src: &Source, p: Pos, el: &str, e: Error) -> Error {
    match e {
        Error::Numerical(n) => {
            src.diag(p, el, format!("{}: {}", n.what, n.message), n.help.clone())
        }
        e => e,
    }
}

/// Load and compile a scenario file.
pub fn load_scenario(path: impl AsRef<Path>) -> Result<Scenario> {
    let path = path.as_ref();
    let (spec, src) = read_scenario_spec(path)?;
    compile_scenario(&spec, &src, path.parent().unwrap_or(Path::new(".")))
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

/// Compile a parsed scenario; `base` is the directory model paths are relative to.
pub fn compile_scenario(spec: &ScenarioSpec, src: &Source, base: &Path) -> Result<Scenario> {
    compile_scenario_with(spec, src, base, &[])
}

/// [`compile_scenario`] with overrides of the model's parameters
/// ([`crate::compile::overrides`]).
pub fn compile_scenario_with(
    spec: &ScenarioSpec,
    src: &Source,
    base: &Path,
    model_overrides: &[crate::compile::overrides::Override],
) -> Result<Scenario> {
    let ctx = Ctx {
        src,
        params: HashMap::new(),
        has_parameters: false,
    };
    let model_path = base.join(&spec.model.value);
    if !model_path.exists() {
        return Err(ctx.err(
            pos(&spec.model),
            "model",
            format!(
                "model file '{}' not found (looked for {})",
                spec.model.value,
                model_path.display()
            ),
            Some("the path is relative to the scenario file".into()),
        ));
    }
    let model = crate::compile::overrides::load_model_with(&model_path, model_overrides)?;
    if model.nq() == 0 {
        return Err(ctx.err(
            pos(&spec.model),
            "model",
            format!("the model '{}' has no generalized coordinates (k = 0): nothing can move, so there is nothing to simulate", spec.model.value),
            Some("add bodies connected by revolute, prismatic or free joints (fixed joints add no coordinate)".into()),
        ));
    }
    let duration = ctx.num(&spec.duration, "duration")?;
    if duration <= 0.0 {
        return Err(ctx.err(pos(&spec.duration), "duration", "must be positive", None));
    }
    let record_dt = match spec.record.as_ref().and_then(|r| r.dt.as_ref()) {
        Some(n) => {
            let v = ctx.num(n, "record")?;
            if v <= 0.0 {
                return Err(ctx.err(pos(n), "record", "dt must be positive", None));
            }
            v
        }
        None => 0.01,
    };
    let rp = spec
        .record
        .as_ref()
        .and_then(|r| r.dt.as_ref())
        .map(pos)
        .unwrap_or_else(|| pos(&spec.duration));
    if record_dt > duration {
        return Err(ctx.err(
            rp,
            "record",
            format!(
                "the recording interval {record_dt} s is longer than the duration {duration} s"
            ),
            Some(
                "choose record.dt at most the duration (a few hundred samples per run is typical)"
                    .into(),
            ),
        ));
    }
    let samples = duration / record_dt + 1.0;
    if samples > MAX_SAMPLES {
        return Err(ctx.err(
            rp,
            "record",
            format!("{duration} s recorded every {record_dt} s is {samples:.3e} samples, more than the limit of {MAX_SAMPLES:.0e}"),
            Some(format!("record less often: record.dt ≥ {:.3e} s for this duration", duration / (MAX_SAMPLES - 1.0))),
        ));
    }
    let integrator = spec.integrator.value;
    let ip = pos(&spec.integrator);
    match integrator {
        IntegratorSpec::Paper { dt } | IntegratorSpec::Rk4 { dt } => {
            if !(dt > 0.0 && dt.is_finite()) {
                return Err(ctx.err(
                    ip,
                    "integrator",
                    format!("dt must be positive, got {dt}"),
                    None,
                ));
            }
            let m = (record_dt / dt).round();
            if m < 1.0 || (record_dt - m * dt).abs() > 1e-9 * record_dt {
                return Err(ctx.err(
                    ip,
                    "integrator",
                    format!("the recording interval {record_dt} is not a multiple of dt = {dt}"),
                    Some("choose dt so that record.dt / dt is an integer".into()),
                ));
            }
        }
        IntegratorSpec::Dopri54 { rtol, atol, .. } => {
            if !(rtol > 0.0 && atol > 0.0) {
                return Err(ctx.err(ip, "integrator", "rtol and atol must be positive", None));
            }
            if !(1e-14..1.0).contains(&rtol) {
                return Err(ctx.err(
                    ip,
                    "integrator",
                    format!("rtol = {rtol:e} is outside [1e-14, 1): below 1e-14 the step control asks for more than double precision gives"),
                    Some("use rtol between 1e-12 and 1e-3".into()),
                ));
            }
        }
    }
    let (alpha, beta, project) = match &spec.baumgarte {
        Some(b) => (
            b.alpha
                .as_ref()
                .map(|n| ctx.num(n, "baumgarte"))
                .transpose()?
                .unwrap_or(100.0),
            b.beta
                .as_ref()
                .map(|n| ctx.num(n, "baumgarte"))
                .transpose()?
                .unwrap_or(20.0),
            b.project.unwrap_or(false),
        ),
        None => (100.0, 20.0, false),
    };
    // Initial configuration: model's, with overrides; assembled holding the inputs.
    let names = model.coordinate_names();
    let find_coord = |n: &Name, el: &str| -> Result<usize> {
        names.iter().position(|c| *c == n.value).ok_or_else(|| {
            let help = did_you_mean(&n.value, names.iter().map(|s| s.as_str()))
                .map(|d| format!("did you mean '{d}'?"))
                .unwrap_or_else(|| format!("coordinates: {}", names.join(", ")));
            ctx.err(
                pos(n),
                el,
                format!("unknown coordinate '{}'", n.value),
                Some(help),
            )
        })
    };
    let mut model_for_q = model.clone();
    let mut pinned = Vec::new();
    if let Some(init) = &spec.initial {
        for (k, v) in &init.q {
            let i = find_coord(k, "initial")?;
            let val = ctx.num(v, "initial")?;
            model_for_q.initial[i] = Some(val);
            model_for_q.q_guess[i] = val;
            pinned.push(crate::model::CoordId(i));
        }
    }
    let ipos = spec
        .initial
        .as_ref()
        .and_then(|i| i.q.keys().next().map(pos))
        .unwrap_or_else(|| pos(&spec.model));
    let (q0, _) = crate::kinematics::assembly::assemble_pinned(&model_for_q, &pinned)
        .map_err(|e| located(src, ipos, "initial", e))?;
    let qdot0 = match spec.initial.as_ref().and_then(|i| i.ydot.as_ref()) {
        Some(l) => {
            let yd = ctx.list(l, model.ny(), "initial", "ydot")?;
            qdot_from_input_velocity(&model, &q0, &yd)
                .map_err(|e| located(src, pos(l), "initial", e))?
        }
        None => vec![0.0; model.nq()],
    };
    // Forces
    let mut forces = Forces::default();
    for f in &spec.forces {
        let p = pos(&f.kind);
        let el = format!(
            "force '{}'",
            match f.kind.value {
                ForceType::JointLimits => "joint_limits",
                ForceType::KineticDamping => "kinetic_damping",
                ForceType::Viscous => "viscous",
                ForceType::Input => "input",
                ForceType::Task => "task",
                ForceType::Coordinate => "coordinate",
                ForceType::Proximity => "proximity",
            }
        );
        let allowed: &[&str] = match f.kind.value {
            ForceType::JointLimits => &["stiffness", "delta"],
            ForceType::KineticDamping => &["c"],
            ForceType::Viscous => &["c", "coordinate"],
            ForceType::Input => &["input", "value"],
            ForceType::Task => &["output", "value"],
            ForceType::Coordinate => &["coordinate", "value"],
            ForceType::Proximity => &[],
        };
        let present = [
            ("stiffness", f.stiffness.is_some()),
            ("delta", f.delta.is_some()),
            ("c", f.c.is_some()),
            ("coordinate", f.coordinate.is_some()),
            ("input", f.input.is_some()),
            ("output", f.output.is_some()),
            ("value", f.value.is_some()),
        ];
        for (name, is) in present {
            if is && !allowed.contains(&name) {
                return Err(ctx.err(
                    p,
                    &el,
                    format!("field `{name}` does not apply to this force type"),
                    Some(format!("fields of this type: {}", allowed.join(", "))),
                ));
            }
        }
        let need = |o: &Option<Num>, what: &str| -> Result<f64> {
            match o {
                Some(n) => ctx.num(n, &el),
                None => Err(ctx.err(p, &el, format!("needs `{what}`"), None)),
            }
        };
        let time_fn = |o: &Option<Num>| -> Result<TimeFunction> {
            let Some(n) = o else {
                return Err(ctx.err(
                    p,
                    &el,
                    "needs `value` (a number or an expression in t)",
                    None,
                ));
            };
            match &n.value {
                NumSpec::Value(v) => Ok(TimeFunction::Constant(*v)),
                NumSpec::Expr(s) => {
                    let e = Expr::parse(s).map_err(|e| {
                        ctx.err(
                            pos(n),
                            &el,
                            format!("bad expression \"{s}\": {}", e.message),
                            None,
                        )
                    })?;
                    let tf = TimeFunction::Expr(e);
                    tf.eval(0.0).map_err(|m| {
                        ctx.err(
                            pos(n),
                            &el,
                            format!("\"{s}\" cannot be evaluated at t = 0: {m}"),
                            Some("the only variable is `t`".into()),
                        )
                    })?;
                    Ok(tf)
                }
            }
        };
        let elem = match f.kind.value {
            ForceType::JointLimits => {
                let k = f
                    .stiffness
                    .as_ref()
                    .map(|n| ctx.num(n, &el))
                    .transpose()?
                    .unwrap_or(100.0);
                let d = f
                    .delta
                    .as_ref()
                    .map(|n| ctx.num(n, &el))
                    .transpose()?
                    .unwrap_or(0.01);
                if k <= 0.0 || d <= 0.0 {
                    return Err(ctx.err(p, &el, "stiffness and delta must be positive", None));
                }
                if model.coordinates.iter().all(|c| c.limits.is_none()) {
                    return Err(ctx.err(
                        p,
                        &el,
                        "the model declares no coordinate limits",
                        Some("add `limits: [lo, hi]` to joints or actuators in the model".into()),
                    ));
                }
                Forces::limits_from_model(&model, k, d)
            }
            ForceType::Proximity => {
                if model.proximity.is_empty() {
                    return Err(ctx.err(
                        p,
                        &el,
                        "the model declares no proximity pairs",
                        Some(
                            "add `proximity: [{a: BODY, b: BODY, margin: 0.05}]` to the model"
                                .into(),
                        ),
                    ));
                }
                ForceElement::Proximity
            }
            ForceType::KineticDamping => ForceElement::KineticDamping {
                c: need(&f.c, "c")?,
            },
            ForceType::Viscous => {
                let Some(cn) = &f.coordinate else {
                    return Err(ctx.err(p, &el, "needs `coordinate`", None));
                };
                ForceElement::Viscous {
                    coord: find_coord(cn, &el)?,
                    c: need(&f.c, "c")?,
                }
            }
            ForceType::Coordinate => {
                let Some(cn) = &f.coordinate else {
                    return Err(ctx.err(p, &el, "needs `coordinate`", None));
                };
                ForceElement::Coordinate {
                    coord: find_coord(cn, &el)?,
                    value: time_fn(&f.value)?,
                }
            }
            ForceType::Input => {
                let Some(n) = &f.input else {
                    return Err(ctx.err(p, &el, "needs `input` (an input coordinate name)", None));
                };
                let c = find_coord(n, &el)?;
                let Some(input) = model.inputs.iter().position(|x| x.0 == c) else {
                    return Err(ctx.err(
                        pos(n),
                        &el,
                        format!("'{}' is not an input of the model", n.value),
                        Some("use `type: coordinate` for a force on a passive coordinate".into()),
                    ));
                };
                ForceElement::Input {
                    input,
                    value: time_fn(&f.value)?,
                }
            }
            ForceType::Task => {
                let Some(n) = &f.output else {
                    return Err(ctx.err(p, &el, "needs `output` (an output name)", None));
                };
                let outs: Vec<&str> = model.outputs.iter().map(|o| o.name.as_str()).collect();
                let Some(output) = outs.iter().position(|o| *o == n.value) else {
                    let help = did_you_mean(&n.value, outs.iter().copied())
                        .map(|d| format!("did you mean '{d}'?"))
                        .unwrap_or_else(|| format!("outputs: {}", outs.join(", ")));
                    return Err(ctx.err(
                        pos(n),
                        &el,
                        format!("unknown output '{}'", n.value),
                        Some(help),
                    ));
                };
                ForceElement::Task {
                    output,
                    value: time_fn(&f.value)?,
                }
            }
        };
        forces.elements.push(elem);
    }
    let formulation = spec
        .formulation
        .as_ref()
        .map(|f| f.value)
        .unwrap_or(FormulationKind::Baumgarte);
    let controller = match &spec.controller {
        Some(c) => Some(compile_controller(&ctx, c, &model, &q0)?),
        None => None,
    }
    .map(|mut c| {
        c.saturation = spec.hydraulics.as_ref().is_none_or(|h| h.saturation);
        c
    });
    if controller.is_some() && formulation != FormulationKind::Baumgarte {
        let p = spec.formulation.as_ref().map(pos).unwrap_or_default();
        return Err(ctx.err(
            p,
            "formulation",
            "controllers act on the Baumgarte DAE plant",
            Some("use `formulation: baumgarte` (the default) with a controller".into()),
        ));
    }
    let qdot0 = match (
        &controller,
        spec.initial.as_ref().and_then(|i| i.ydot.as_ref()),
    ) {
        (Some(c), None) => c.initial_velocity(&model, &q0)?,
        _ => qdot0,
    };
    let name = spec.name.clone().unwrap_or_else(|| {
        Path::new(&src.name)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    });
    if let Some(problem) = crate::simulation::run_dir::run_name_problem(&name) {
        let p = src
            .text
            .lines()
            .position(|l| l.starts_with("name:"))
            .map(|i| Pos {
                line: i as u64 + 1,
                column: 1,
                len: 4,
            })
            .unwrap_or_default();
        return Err(ctx.err(
            p,
            "name",
            format!("the scenario name '{}' cannot name a run directory: {problem}", crate::error::excerpt(&name, 80)),
            Some("use a plain file name such as loader_free_fall (the run is written to out/<name>); give --out DIR for another place".into()),
        ));
    }
    Ok(Scenario {
        name,
        model_path,
        model,
        forces,
        options: SimulationOptions {
            formulation,
            integrator,
            duration,
            record_dt,
            alpha,
            beta,
            project,
        },
        q0,
        qdot0,
        convergence_check: spec.convergence_check.unwrap_or(true),
        controller,
        overrides: Vec::new(),
    })
}

fn compile_terms(
    ctx: &Ctx,
    terms: &[Vec<TermSpec>],
    offsets: &[f64],
    el: &str,
) -> Result<Vec<crate::control::reference::SinusoidComponent>> {
    let mut comps = Vec::new();
    for (i, terms) in terms.iter().enumerate() {
        let mut ts = Vec::new();
        for t in terms {
            let period = ctx.num(&t.period, el)?;
            if period <= 0.0 {
                return Err(ctx.err(pos(&t.period), el, "period must be positive", None));
            }
            ts.push(crate::control::reference::SinusoidTerm {
                amplitude: ctx.num(&t.amplitude, el)?,
                period,
                phase: t
                    .phase
                    .as_ref()
                    .map(|n| ctx.num(n, el))
                    .transpose()?
                    .unwrap_or(0.0),
            });
        }
        comps.push(crate::control::reference::SinusoidComponent {
            offset: offsets[i],
            terms: ts,
        });
    }
    Ok(comps)
}

fn compile_gains(ctx: &Ctx, g: &Option<GainsSpec>, el: &str) -> Result<crate::control::Gains> {
    let mut out = crate::control::Gains::default();
    if let Some(g) = g {
        if let Some(n) = &g.kp {
            out.kp = ctx.num(n, el)?;
        }
        if let Some(n) = &g.kd {
            out.kd = ctx.num(n, el)?;
        }
    }
    Ok(out)
}

fn compile_controller(
    ctx: &Ctx,
    c: &ControllerSpec,
    model: &Model,
    q0: &[f64],
) -> Result<ControllerConfig> {
    let el = "controller";
    let gains = compile_gains(ctx, &c.gains, el)?;
    let (kd, form) = match &c.kinetic_damping {
        None => (10.0, crate::control::NullSpaceForm::Consistent),
        Some(KineticDampingSpec::Rate(n)) => (ctx.num(n, el)?, Default::default()),
        Some(KineticDampingSpec::Full(f)) => (
            f.c.as_ref()
                .map(|n| ctx.num(n, el))
                .transpose()?
                .unwrap_or(10.0),
            match f.form {
                Some(NullSpaceFormSpec::Paper) => crate::control::NullSpaceForm::Paper,
                _ => crate::control::NullSpaceForm::Consistent,
            },
        ),
    };
    let null_space = match &c.limit_avoidance {
        Some(l) => {
            let margin = l
                .margin
                .as_ref()
                .map(|n| ctx.num(n, el))
                .transpose()?
                .unwrap_or(0.05);
            let k = l
                .stiffness
                .as_ref()
                .map(|n| ctx.num(n, el))
                .transpose()?
                .unwrap_or(100.0);
            let d = l
                .delta
                .as_ref()
                .map(|n| ctx.num(n, el))
                .transpose()?
                .unwrap_or(0.01);
            if margin < 0.0 || k <= 0.0 || d <= 0.0 {
                return Err(ctx.err(
                    pos(&c.kind),
                    el,
                    "limit_avoidance: margin must be ≥ 0, stiffness and delta > 0",
                    None,
                ));
            }
            crate::control::NullSpaceTerms::avoidance_from_model(model, margin, k, d, kd)
                .with_form(form)
        }
        None => crate::control::NullSpaceTerms {
            limits: vec![],
            kinetic_damping: kd,
            form,
        },
    };
    let m = model.nz();
    let reference_kind = c
        .reference
        .kind
        .as_ref()
        .map(|k| k.value)
        .unwrap_or(ReferenceType::CubicSpline);
    let rp = c
        .reference
        .kind
        .as_ref()
        .map(pos)
        .unwrap_or_else(|| pos(&c.kind));
    let (mut times, mut values, mut sinusoid) = (Vec::new(), Vec::new(), Vec::new());
    match reference_kind {
        ReferenceType::CubicSpline | ReferenceType::MinimumJerk => {
            let (Some(tl), Some(vl)) = (&c.reference.times, &c.reference.values) else {
                return Err(ctx.err(
                    rp,
                    el,
                    "a waypoint reference needs `times` and `values`",
                    None,
                ));
            };
            if c.reference.terms.is_some() || c.reference.offset.is_some() {
                return Err(ctx.err(rp, el, "`terms`/`offset` belong to `type: sinusoid`", None));
            }
            times = tl
                .value
                .iter()
                .map(|n| ctx.num(n, el))
                .collect::<Result<_>>()?;
            if vl.value.len() != times.len() {
                return Err(ctx.err(
                    pos(vl),
                    el,
                    format!(
                        "{} waypoint values for {} times",
                        vl.value.len(),
                        times.len()
                    ),
                    Some("give one list of outputs per time".into()),
                ));
            }
            values = vl
                .value
                .iter()
                .map(|l| ctx.list(l, m, el, "reference value"))
                .collect::<Result<_>>()?;
        }
        ReferenceType::Sinusoid => {
            let Some(terms) = &c.reference.terms else {
                return Err(ctx.err(
                    rp,
                    el,
                    "a sinusoid reference needs `terms` (one list per output)",
                    None,
                ));
            };
            if c.reference.times.is_some() || c.reference.values.is_some() {
                return Err(ctx.err(
                    rp,
                    el,
                    "`times`/`values` belong to waypoint references",
                    None,
                ));
            }
            if terms.value.len() != m {
                return Err(ctx.err(
                    pos(terms),
                    el,
                    format!(
                        "`terms` needs one list per output (m = {m}), got {}",
                        terms.value.len()
                    ),
                    None,
                ));
            }
            let offsets: Vec<f64> = match &c.reference.offset {
                Some(l) => ctx.list(l, m, el, "offset")?,
                None => {
                    let mut d = crate::model::data::Data::new(model);
                    d.update_values(model, q0);
                    d.s.iter().copied().collect()
                }
            };
            sinusoid = compile_terms(ctx, &terms.value, &offsets, el)?;
        }
    }
    let self_motion = match &c.self_motion {
        None => None,
        Some(sm) => {
            if c.kind.value != ControllerType::ExtendedOsc {
                return Err(ctx.err(
                    pos(&sm.terms),
                    el,
                    "self-motion tracking needs `type: extended_osc`",
                    Some(
                        "traditional operational space control has no self-motion coordinates"
                            .into(),
                    ),
                ));
            }
            let nv = model.nv();
            if sm.terms.value.len() != nv {
                return Err(ctx.err(
                    pos(&sm.terms),
                    el,
                    format!(
                        "`terms` needs one list per self-motion coordinate (n − m = {nv}), got {}",
                        sm.terms.value.len()
                    ),
                    None,
                ));
            }
            let offsets: Vec<f64> = match &sm.offset {
                Some(l) => ctx.list(l, nv, el, "offset")?,
                None => crate::kinematics::chart::Chart::new(model, q0)?
                    .v_bar
                    .iter()
                    .copied()
                    .collect(),
            };
            let comps = compile_terms(ctx, &sm.terms.value, &offsets, el)?;
            Some((compile_gains(ctx, &sm.gains, el)?, comps))
        }
    };
    let cfg = ControllerConfig {
        kind: c.kind.value,
        gains,
        null_space,
        reference_kind,
        times,
        values,
        sinusoid,
        self_motion,
        saturation: true,
    };
    // Build once to validate the reference (increasing times etc.).
    cfg.task_reference()
        .map_err(|e| located(ctx.src, rp, el, e))?;
    Ok(cfg)
}

/// A finished run with its convergence estimate.
#[derive(Debug, Clone)]
pub struct Run {
    /// The trajectory.
    pub trajectory: Trajectory,
    /// The control record of a controlled run.
    pub control: Option<crate::simulation::ControlRecord>,
    /// max |q − q_refined| over the recording, if checked.
    pub convergence: Option<(IntegratorSpec, f64)>,
}

impl Scenario {
    /// Run it (and the refined run when `convergence_check`).
    pub fn run(&self, progress: &mut dyn FnMut(f64)) -> Result<Run> {
        let once = |o: &SimulationOptions,
                    progress: &mut dyn FnMut(f64)|
         -> Result<(Trajectory, Option<crate::simulation::ControlRecord>)> {
            match &self.controller {
                None => Ok((
                    simulate(
                        &self.model,
                        &self.forces,
                        &self.q0,
                        &self.qdot0,
                        o,
                        progress,
                    )?,
                    None,
                )),
                Some(c) => {
                    let ctrl = c.build(&self.model, &self.q0)?;
                    let (t, r) = crate::simulation::simulate_controlled(
                        &self.model,
                        &self.forces,
                        ctrl,
                        c.self_motion.is_some(),
                        &self.q0,
                        &self.qdot0,
                        o,
                        progress,
                    )?;
                    Ok((t, Some(r)))
                }
            }
        };
        let (trajectory, control) = once(&self.options, progress)?;
        let convergence = if self.convergence_check {
            let mut o = self.options;
            o.integrator = o.integrator.refined();
            let (fine, _) = once(&o, &mut |_| {})?;
            Some((o.integrator, trajectory.max_q_difference(&fine)))
        } else {
            None
        };
        Ok(Run {
            trajectory,
            control,
            convergence,
        })
    }
}

pub use crate::simulation::run_dir::write::write_outputs;

/// A constraint residual above this (m or rad) is flagged in the summary.
pub const RESIDUAL_WARN: f64 = 1e-3;
/// A constraint residual above this (m or rad) makes the run meaningless.
pub const RESIDUAL_MEANINGLESS: f64 = 1e-1;
/// A relative energy drift (conservative runs) above this is flagged.
pub const DRIFT_WARN: f64 = 1e-2;
/// A relative energy drift (conservative runs) above this makes the run meaningless.
pub const DRIFT_MEANINGLESS: f64 = 0.5;
/// The most samples a recording may have (duration / record.dt + 1): every sample
/// is kept in memory for the metrics and the convergence check.
pub const MAX_SAMPLES: f64 = 1_000_000.0;

/// A quality flag of a finished run (in `summary.json` and on stderr).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunFlag {
    /// The quantity (`max_constraint_residual`, `energy_drift`, `convergence`).
    pub what: String,
    /// Its value (`null` in JSON when it could not be computed).
    pub value: Option<f64>,
    /// The limit it exceeds.
    pub limit: f64,
    /// Whether the result cannot be trusted at all (the CLI exits non-zero).
    pub meaningless: bool,
    /// What it means and what to do.
    pub message: String,
}

/// The quality flags of a run: a constraint residual or (conservative runs) an
/// energy drift far outside the expected range, and a convergence check that
/// could not compare the runs (too few samples) or found them far apart.
pub fn run_flags(scn: &Scenario, run: &Run) -> Vec<RunFlag> {
    let tr = &run.trajectory;
    let mut flags = Vec::new();
    let res = tr.residual.iter().copied().fold(0.0, f64::max);
    if res.is_nan() || res > RESIDUAL_WARN {
        let bad = res.is_nan() || res > RESIDUAL_MEANINGLESS;
        flags.push(RunFlag {
            what: "max_constraint_residual".into(),
            value: res.is_finite().then_some(res),
            limit: if bad { RESIDUAL_MEANINGLESS } else { RESIDUAL_WARN },
            meaningless: bad,
            message: format!("the constraints are violated by up to {res:.3e}: the mechanism came apart; use a smaller step or tolerance, or Baumgarte projection"),
        });
    }
    if scn.forces.is_conservative() && scn.controller.is_none() {
        let d = tr.energy_drift();
        if d.is_nan() || d > DRIFT_WARN {
            let bad = d.is_nan() || d > DRIFT_MEANINGLESS;
            flags.push(RunFlag {
                what: "energy_drift".into(),
                value: d.is_finite().then_some(d),
                limit: if bad { DRIFT_MEANINGLESS } else { DRIFT_WARN },
                meaningless: bad,
                message: format!("the total energy of a conservative run changed by {:.1} %: use a smaller step or tolerance", 100.0 * d),
            });
        }
    }
    if let Some((_, d)) = run.convergence {
        if tr.t.len() < 3 || !d.is_finite() {
            flags.push(RunFlag {
                what: "convergence".into(),
                value: None,
                limit: 0.0,
                meaningless: true,
                message: "the convergence check could not compare the run with the refined run (fewer than 3 samples, or different sample times): record more samples".into(),
            });
        }
    }
    flags
}

/// The metrics of §5.3 for a controlled run: kinetic energy and power means,
/// tracking error (RMS and max, positions and angles separately), time beyond a
/// structural limit, peak forces, sample entropy of each q_i over the whole run
/// (SampEn(2, 0.2σ) on 1000 equally spaced samples, as in the paper) and its
/// cumulative curve on prefixes 100, 200, …, 1000.
pub fn compute_metrics(scn: &Scenario, run: &Run) -> Result<serde_json::Value> {
    use crate::analysis::metrics::*;
    let merr = |e: MetricsError| Error::numerical("metrics", e.to_string(), vec![], None);
    let tr = &run.trajectory;
    let Some(c) = &run.control else {
        return Ok(serde_json::Value::Null);
    };
    let model = &scn.model;
    let names = model.coordinate_names();
    let mut te = RunningMean::new();
    let mut pm = RunningMean::new();
    let mask: Vec<bool> = model.outputs.iter().map(|o| o.is_angle).collect();
    let mut track = TrackingError::new(mask).map_err(merr)?;
    let lo: Vec<f64> = model
        .coordinates
        .iter()
        .map(|c| c.limits.map_or(f64::NEG_INFINITY, |l| l.0))
        .collect();
    let hi: Vec<f64> = model
        .coordinates
        .iter()
        .map(|c| c.limits.map_or(f64::INFINITY, |l| l.1))
        .collect();
    let mut lim = LimitTime::new(lo, hi).map_err(merr)?;
    let mut peak = PeakTracker::new(model.nq()).map_err(merr)?;
    let mut err = vec![0.0; model.nz()];
    for i in 0..tr.t.len() {
        let t = tr.t[i];
        te.push(t, tr.kinetic[i]).map_err(merr)?;
        pm.push(t, c.power[i]).map_err(merr)?;
        for j in 0..model.nz() {
            err[j] = c.z[i][j] - c.z_d[i][j];
        }
        track.push(t, &err).map_err(merr)?;
        lim.push(t, &tr.q[i]).map_err(merr)?;
        peak.push(&c.p[i]).map_err(merr)?;
    }
    let ts = track.summary();
    let mut sampen = serde_json::Map::new();
    let mut cumulative = serde_json::Map::new();
    let mut at_limit = serde_json::Map::new();
    let mut peaks = serde_json::Map::new();
    for (i, n) in names.iter().enumerate() {
        let x: Vec<f64> = tr.q.iter().map(|q| q[i]).collect();
        let xs = resample_uniform(&tr.t, &x, 1000).map_err(merr)?;
        sampen.insert(n.clone(), sample_entropy_default(&xs).ok().into());
        let cum = cumulative_sample_entropy(&xs, 2, 0.2, 100, 100)
            .map(|v| {
                v.into_iter()
                    .map(|(len, r)| serde_json::json!([len, r.ok()]))
                    .collect::<Vec<_>>()
            })
            .unwrap_or_default();
        cumulative.insert(n.clone(), cum.into());
        if model.coordinates[i].limits.is_some() {
            at_limit.insert(n.clone(), lim.time_beyond()[i].into());
        }
        peaks.insert(n.clone(), peak.peaks()[i].into());
    }
    Ok(serde_json::json!({
        "controller": c.controller,
        "scenario": scn.name,
        "duration": tr.t.last(),
        "kinetic_energy_mean": te.mean(),
        "power_mean": pm.mean(),
        "energy_input": pm.integral(),
        "tracking_error_rms": {"position": ts.as_ref().map(|s| s.position_rms_time_weighted), "angle": ts.as_ref().map(|s| s.angle_rms_time_weighted)},
        "tracking_error_max": {"position": ts.as_ref().map(|s| s.position_max), "angle": ts.as_ref().map(|s| s.angle_max)},
        "time_at_limit": at_limit,
        "time_at_any_limit": lim.any_time_beyond(),
        "sample_entropy": sampen,
        "cumulative_sample_entropy": cumulative,
        "peak_force": peaks,
        "controller_chart_transitions": c.chart_transitions,
        "hydraulics": crate::hydraulics::record::hydraulic_metrics(model, &tr.t, &c.p, &tr.qdot, &c.clamp),
    }))
}
