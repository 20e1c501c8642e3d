//! Run a simulation of a model under force elements with any formulation and
//! integrator, recording q, q̇, energies and the constraint residual at a fixed rate.

pub mod overrides;
pub mod run_dir;
pub mod scenario;
pub mod sweep;

use crate::dynamics::forces::Forces;
use crate::error::{Error, Result};
use crate::formulation::{
    BaumgarteSystem, EnergyMeter, Formulation, FormulationKind, InputSpaceSystem,
    OperationalSpaceSystem,
};
use crate::integrate::{
    integrate_with, AnyIntegrator, DormandPrince54, Dp54Options, IntegrateError, PaperScheme, Rk4,
    Stats,
};
use crate::model::Model;
use serde::{Deserialize, Serialize};

/// Integrator choice.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "snake_case", deny_unknown_fields)]
pub enum IntegratorSpec {
    /// The paper's explicit second-order scheme (§5.1), fixed step.
    Paper {
        /// Step (s).
        dt: f64,
    },
    /// Classical Runge–Kutta, fixed step.
    Rk4 {
        /// Step (s).
        dt: f64,
    },
    /// Dormand–Prince 5(4), adaptive, dense output.
    Dopri54 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
        /// Largest step (s), optional.
        #[serde(default)]
        h_max: Option<f64>,
    },
}

impl IntegratorSpec {
    /// The same integrator refined for a convergence check: half the step, or a
    /// tolerance ten times tighter.
    pub fn refined(&self) -> IntegratorSpec {
        match *self {
            IntegratorSpec::Paper { dt } => IntegratorSpec::Paper { dt: dt / 2.0 },
            IntegratorSpec::Rk4 { dt } => IntegratorSpec::Rk4 { dt: dt / 2.0 },
            IntegratorSpec::Dopri54 { rtol, atol, h_max } => IntegratorSpec::Dopri54 {
                rtol: rtol / 10.0,
                atol: atol / 10.0,
                h_max,
            },
        }
    }

    fn build(&self, dim: usize) -> Result<AnyIntegrator> {
        let bad = |e: crate::integrate::InvalidParameter| {
            Error::numerical(
                "integrator",
                e.to_string(),
                vec![],
                Some("check the integrator settings".into()),
            )
        };
        Ok(match *self {
            IntegratorSpec::Paper { dt } => PaperScheme::new(dim, dt).map_err(bad)?.into(),
            IntegratorSpec::Rk4 { dt } => Rk4::new(dim, dt).map_err(bad)?.into(),
            IntegratorSpec::Dopri54 { rtol, atol, h_max } => {
                let mut o = Dp54Options::with_tolerances(rtol, atol);
                if let Some(h) = h_max {
                    o.h_max = h;
                }
                o.max_steps = 50_000_000;
                DormandPrince54::new(dim, o).map_err(bad)?.into()
            }
        })
    }
}

/// What to run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulationOptions {
    /// Formulation.
    pub formulation: FormulationKind,
    /// Integrator.
    pub integrator: IntegratorSpec,
    /// End time (s).
    pub duration: f64,
    /// Recording interval (s).
    pub record_dt: f64,
    /// Baumgarte α.
    pub alpha: f64,
    /// Baumgarte β.
    pub beta: f64,
    /// DAE: project back onto Φ = 0 after each step.
    pub project: bool,
}

/// A recorded run.
#[derive(Debug, Clone, Default)]
pub struct Trajectory {
    /// Recording times.
    pub t: Vec<f64>,
    /// q at each time.
    pub q: Vec<Vec<f64>>,
    /// q̇ at each time.
    pub qdot: Vec<Vec<f64>>,
    /// Kinetic energy.
    pub kinetic: Vec<f64>,
    /// Potential energy (gravity and limit springs).
    pub potential: Vec<f64>,
    /// |Φ(q)|.
    pub residual: Vec<f64>,
    /// Integrator statistics.
    pub stats: Stats,
    /// Chart transitions (operational space).
    pub chart_transitions: usize,
    /// Wall time (s).
    pub wall_time: f64,
}

impl Trajectory {
    /// Append one recorded sample.
    pub fn record(&mut self, t: f64, q: &[f64], qdot: &[f64], e: &crate::formulation::Energies) {
        self.t.push(t);
        self.q.push(q.to_vec());
        self.qdot.push(qdot.to_vec());
        self.kinetic.push(e.kinetic);
        self.potential.push(e.potential);
        self.residual.push(e.constraint_residual);
    }

    /// max_t |q_A(t) − q_B(t)| over common recording times (∞ if they differ in length).
    pub fn max_q_difference(&self, other: &Trajectory) -> f64 {
        if self.t.len() != other.t.len() {
            return f64::INFINITY;
        }
        self.q
            .iter()
            .zip(&other.q)
            .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
            .fold(0.0, f64::max)
    }

    /// Largest relative change of the total energy T + V from its initial value,
    /// relative to max(|E0|, max T).
    pub fn energy_drift(&self) -> f64 {
        if self.t.is_empty() {
            return 0.0;
        }
        let e0 = self.kinetic[0] + self.potential[0];
        let scale = self
            .kinetic
            .iter()
            .copied()
            .fold(e0.abs(), f64::max)
            .max(1e-300);
        self.kinetic
            .iter()
            .zip(&self.potential)
            .map(|(t, v)| (t + v - e0).abs())
            .fold(0.0, f64::max)
            / scale
    }
}

fn run_system<F: Formulation>(
    sys: &mut F,
    x0: &[f64],
    model: &Model,
    forces: &Forces,
    opts: &SimulationOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<Trajectory> {
    let k = model.nq();
    let mut integ = opts.integrator.build(x0.len())?;
    let mut traj = Trajectory::default();
    let mut meter = EnergyMeter::new(model);
    let mut q = vec![0.0; k];
    let mut qd = vec![0.0; k];
    let start = std::time::Instant::now();
    let res = integrate_with(
        sys,
        &mut integ,
        0.0,
        x0,
        opts.duration,
        opts.record_dt,
        |sys: &mut F, t, x| {
            sys.configuration(x, &mut q, &mut qd)?;
            let e = meter.measure(model, forces, &q, &qd);
            traj.record(t, &q, &qd, &e);
            progress(t);
            Ok(())
        },
    );
    traj.wall_time = start.elapsed().as_secs_f64();
    match res {
        Ok(stats) => {
            traj.stats = stats;
            traj.chart_transitions = sys.chart_transitions();
            Ok(traj)
        }
        Err(e) => Err(integration_error(model, e, traj.q.last())),
    }
}

/// An integration failure as a crate error: system errors keep their message with
/// the time appended; integrator errors name the last recorded configuration.
fn integration_error(model: &Model, e: IntegrateError<Error>, last_q: Option<&Vec<f64>>) -> Error {
    match e {
        IntegrateError::System { t, source } => match source {
            Error::Numerical(mut n) => {
                n.message = format!("{} (at t = {t:.6} s)", n.message);
                Error::Numerical(n)
            }
            e => e,
        },
        e => Error::numerical(
            "integration",
            e.to_string(),
            model.named_configuration(last_q.map(|v| v.as_slice()).unwrap_or(&[])),
            Some(
                "reduce the step or tighten the tolerances; check the forces for stiffness".into(),
            ),
        ),
    }
}

/// Simulate from the assembled configuration `q0` with velocity `qdot0`
/// (consistent: Φ_q q̇0 = 0). `progress` receives each recording time.
pub fn simulate(
    model: &Model,
    forces: &Forces,
    q0: &[f64],
    qdot0: &[f64],
    opts: &SimulationOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<Trajectory> {
    match opts.formulation {
        FormulationKind::Baumgarte => {
            let mut sys = BaumgarteSystem::new(model, forces);
            sys.alpha = opts.alpha;
            sys.beta = opts.beta;
            sys.project = opts.project;
            let x0 = sys.initial_state(q0, qdot0);
            run_system(&mut sys, &x0, model, forces, opts, progress)
        }
        FormulationKind::InputSpace => {
            let mut sys = InputSpaceSystem::new(model, forces, q0);
            let x0 = sys.initial_state(q0, qdot0);
            run_system(&mut sys, &x0, model, forces, opts, progress)
        }
        FormulationKind::OperationalSpace => {
            let mut sys = OperationalSpaceSystem::new(model, forces, q0)?;
            let x0 = sys.initial_state(q0, qdot0);
            run_system(&mut sys, &x0, model, forces, opts, progress)
        }
    }
}

/// What a controlled run records besides the plant state.
#[derive(Debug, Clone, Default)]
pub struct ControlRecord {
    /// Controller name.
    pub controller: String,
    /// z(t).
    pub z: Vec<Vec<f64>>,
    /// z_d(t).
    pub z_d: Vec<Vec<f64>>,
    /// The controller's generalized force P^q(t).
    pub p: Vec<Vec<f64>>,
    /// Non-regenerative power P̄ = Σ max(P_i q̇_i, 0) (§5.3).
    pub power: Vec<f64>,
    /// v₀ = V₀ᵀq on the controller's first chart (extended control).
    pub v0: Vec<Vec<f64>>,
    /// v_d(t) (when self-motion is tracked).
    pub v_d: Vec<Vec<f64>>,
    /// Whether self-motion was tracked.
    pub tracks_self_motion: bool,
    /// Controller chart transitions.
    pub chart_transitions: usize,
    /// Per sample, the saturation clamp ratio per coordinate (1: not clamped;
    /// empty samples when no actuator saturates, see [`crate::control::saturation`]).
    pub clamp: Vec<Vec<f64>>,
}

/// Simulate the Baumgarte plant (structural forces `forces`) under `controller`
/// from (q0, q̇0). Returns the trajectory and the control record.
pub fn simulate_controlled(
    model: &Model,
    forces: &Forces,
    controller: Box<dyn crate::control::Controller + '_>,
    tracks_self_motion: bool,
    q0: &[f64],
    qdot0: &[f64],
    opts: &SimulationOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<(Trajectory, ControlRecord)> {
    if opts.formulation != FormulationKind::Baumgarte {
        return Err(Error::numerical(
            "simulation",
            "controllers act on the Baumgarte DAE plant",
            vec![],
            Some("use `formulation: baumgarte` with a controller".into()),
        ));
    }
    let k = model.nq();
    let mut sys = BaumgarteSystem::new(model, forces);
    sys.alpha = opts.alpha;
    sys.beta = opts.beta;
    sys.project = opts.project;
    sys.controller = Some(controller);
    let x0 = sys.initial_state(q0, qdot0);
    let mut integ = opts.integrator.build(x0.len())?;
    let mut traj = Trajectory::default();
    let mut rec = ControlRecord {
        tracks_self_motion,
        ..Default::default()
    };
    let mut meter = EnergyMeter::new(model);
    let mut qdd = vec![0.0; k];
    let start = std::time::Instant::now();
    let res = integrate_with(
        &mut sys,
        &mut integ,
        0.0,
        &x0,
        opts.duration,
        opts.record_dt,
        |sys: &mut BaumgarteSystem, t, x| {
            let (q, qd) = x.split_at(k);
            // Refresh the controller at the recorded state.
            sys.acceleration(t, q, qd, &mut qdd)?;
            let e = meter.measure(model, forces, q, qd);
            traj.record(t, q, qd, &e);
            let c = sys.controller.as_ref().expect("controller set");
            let st = c.state();
            rec.controller = c.name().to_string();
            rec.z.push(st.z.clone());
            rec.z_d.push(st.z_d.clone());
            rec.p.push(sys.control.iter().copied().collect());
            rec.power.push(
                sys.control
                    .iter()
                    .zip(qd)
                    .map(|(p, v)| (p * v).max(0.0))
                    .sum(),
            );
            rec.v0.push(st.v0.clone());
            rec.v_d.push(st.v_d.clone());
            rec.clamp.push(c.clamp_ratios().to_vec());
            rec.chart_transitions = st.chart_transitions;
            progress(t);
            Ok(())
        },
    );
    traj.wall_time = start.elapsed().as_secs_f64();
    match res {
        Ok(stats) => {
            traj.stats = stats;
            traj.chart_transitions = rec.chart_transitions;
            Ok((traj, rec))
        }
        Err(e) => Err(integration_error(model, e, traj.q.last())),
    }
}
