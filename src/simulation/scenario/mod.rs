//! Scenarios: a scenario file ([`crate::description::scenario`]) compiled into
//! what to simulate — the model, its initial state, the run settings, the force
//! elements and a controller — and run, with the refined run of the convergence
//! check. The runner writes `trajectory.csv`, `summary.json` and, for controlled
//! runs, `metrics.json` (see [`write_outputs`]; docs/format.md is the reference).
//!
//! One file per section of the file: [`options`] (duration, recording,
//! integrator, Baumgarte), `initial` (assembly of q0, q̇0), `forces`, `controller`,
//! then the run's quality flags and the §5.3 metrics.

mod controller;
mod forces;
mod initial;
mod metrics;
pub mod options;
mod quality;

pub use crate::description::scenario::*;
pub use crate::simulation::run_dir::write::write_outputs;
pub use controller::ControllerConfig;
pub use metrics::compute_metrics;
pub use quality::{
    run_flags, RunFlag, DRIFT_MEANINGLESS, DRIFT_WARN, MAX_SAMPLES, RESIDUAL_MEANINGLESS,
    RESIDUAL_WARN,
};

use crate::compile::{pos, Ctx};
use crate::dynamics::forces::Forces;
use crate::error::{Error, Pos, Result, Source};
use crate::formulation::FormulationKind;
use crate::model::Model;
use crate::simulation::{simulate, IntegratorSpec, SimulationOptions, Trajectory};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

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

/// A numerical error of set-up code, located at `p` in the scenario file.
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
    let (model_path, model) = scenario_model(&ctx, spec, base, model_overrides)?;
    let options = options::compile_options(&ctx, spec)?;
    let (q0, qdot0) = initial::initial_state(&ctx, spec, &model)?;
    let forces = forces::compile_forces(&ctx, &spec.forces, &model)?;
    let controller = match &spec.controller {
        Some(c) => Some(controller::compile_controller(&ctx, c, &model, &q0)?),
        None => None,
    }
    .map(|mut c| {
        c.saturation = spec.hydraulics.as_ref().is_none_or(|h| h.saturation);
        c
    });
    if controller.is_some() && options.formulation != FormulationKind::Baumgarte {
        let p = spec.formulation.as_ref().map(pos).unwrap_or_default();
        return Err(ctx.err(
            p,
            "formulation",
            "controllers act on the Baumgarte DAE plant",
            Some("use `formulation: baumgarte` (the default) with a controller".into()),
        ));
    }
    // A controlled run starts on its reference unless ẏ(0) is given.
    let qdot0 = match (
        &controller,
        spec.initial.as_ref().and_then(|i| i.ydot.as_ref()),
    ) {
        (Some(c), None) => c.initial_velocity(&model, &q0)?,
        _ => qdot0,
    };
    Ok(Scenario {
        name: run_name(&ctx, spec)?,
        model_path,
        model,
        forces,
        options,
        q0,
        qdot0,
        convergence_check: spec.convergence_check.unwrap_or(true),
        controller,
        overrides: Vec::new(),
    })
}

/// The model the scenario names (relative to the scenario file), with the
/// parameter overrides; a model without coordinates is refused.
fn scenario_model(
    ctx: &Ctx,
    spec: &ScenarioSpec,
    base: &Path,
    model_overrides: &[crate::compile::overrides::Override],
) -> Result<(PathBuf, Model)> {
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
    Ok((model_path, model))
}

/// The run's name (`name:`, or the file's stem): a plain file name, since the run
/// is written to `out/<name>`.
fn run_name(ctx: &Ctx, spec: &ScenarioSpec) -> Result<String> {
    let src = ctx.src;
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
    Ok(name)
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
