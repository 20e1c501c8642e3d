//! The controller section of a scenario, compiled: gains, null-space terms
//! (kinetic damping in the consistent or the paper's form, limit avoidance), the
//! task reference z_d(t) and the self-motion reference v_d(t) (paper §5.2, §5.4).

use super::located;
use crate::compile::{pos, Ctx};
use crate::control;
use crate::control::reference::{self, Reference};
use crate::description::scenario::{
    ControllerSpec, ControllerType, GainsSpec, KineticDampingSpec, LimitAvoidanceSpec,
    NullSpaceFormSpec, ReferenceSpec, ReferenceType, SelfMotionSpec, TermSpec,
};
use crate::error::{Error, Pos, Result};
use crate::model::Model;

/// A compiled controller description (builds fresh controller instances).
#[derive(Debug, Clone)]
pub struct ControllerConfig {
    /// Type.
    pub kind: ControllerType,
    /// Task gains.
    pub gains: control::Gains,
    /// Null-space terms.
    pub null_space: control::NullSpaceTerms,
    /// Interpolation.
    pub reference_kind: ReferenceType,
    /// Waypoint times.
    pub times: Vec<f64>,
    /// Waypoint values.
    pub values: Vec<Vec<f64>>,
    /// Sinusoid components (type sinusoid).
    pub sinusoid: Vec<reference::SinusoidComponent>,
    /// Self-motion: gains and components (offsets resolved).
    pub self_motion: Option<(control::Gains, Vec<reference::SinusoidComponent>)>,
    /// Enforce the hydraulic pressure and flow limits on the command.
    pub saturation: bool,
}

impl ControllerConfig {
    fn task_reference(&self) -> Result<Box<dyn reference::Reference>> {
        let bad = |e: reference::TrajectoryError| {
            Error::numerical("reference", e.to_string(), vec![], None)
        };
        Ok(match self.reference_kind {
            ReferenceType::CubicSpline => {
                Box::new(reference::CubicSpline::new(&self.times, &self.values).map_err(bad)?)
            }
            ReferenceType::MinimumJerk => {
                Box::new(reference::MinimumJerk::new(&self.times, &self.values).map_err(bad)?)
            }
            ReferenceType::Sinusoid => {
                Box::new(reference::Sinusoid::new(self.sinusoid.clone()).map_err(bad)?)
            }
        })
    }

    /// A fresh controller for a run from `q0`.
    pub fn build(&self, model: &Model, q0: &[f64]) -> Result<Box<dyn control::Controller>> {
        let c = self.build_unsaturated(model, q0)?;
        Ok(
            match self.saturation && control::Saturated::applies_to(model) {
                true => Box::new(control::Saturated::new(model, c)),
                false => c,
            },
        )
    }

    /// The controller without the hydraulic limits.
    fn build_unsaturated(&self, model: &Model, q0: &[f64]) -> Result<Box<dyn control::Controller>> {
        let reference = self.task_reference()?;
        Ok(match self.kind {
            ControllerType::TraditionalOsc => Box::new(control::TraditionalOsc::new(
                model,
                reference,
                self.gains,
                self.null_space.clone(),
            )?),
            ControllerType::ExtendedOsc => {
                let sm = match &self.self_motion {
                    Some((g, comps)) => Some(control::SelfMotionReference {
                        reference: Box::new(reference::Sinusoid::new(comps.clone()).map_err(
                            |e| {
                                Error::numerical(
                                    "self-motion reference",
                                    e.to_string(),
                                    vec![],
                                    None,
                                )
                            },
                        )?),
                        gains: *g,
                    }),
                    None => None,
                };
                Box::new(control::ExtendedOsc::new(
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
            let sm = reference::Sinusoid::new(comps.clone()).map_err(|e| {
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
            ev.compute_h(model, &chart)?;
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

/// The task reference as compiled: its interpolation and its data.
struct CompiledReference {
    kind: ReferenceType,
    times: Vec<f64>,
    values: Vec<Vec<f64>>,
    sinusoid: Vec<reference::SinusoidComponent>,
}

/// Compile the `controller:` section for a plant starting at `q0`.
pub(super) fn compile_controller(
    ctx: &Ctx,
    c: &ControllerSpec,
    model: &Model,
    q0: &[f64],
) -> Result<ControllerConfig> {
    let el = "controller";
    let gains = compile_gains(ctx, &c.gains, el)?;
    let (kd, form) = kinetic_damping(ctx, c, el)?;
    let null_space = match &c.limit_avoidance {
        Some(l) => limit_avoidance(ctx, l, pos(&c.kind), model, kd, form)?,
        None => control::NullSpaceTerms {
            limits: vec![],
            kinetic_damping: kd,
            form,
        },
    };
    let rp = c
        .reference
        .kind
        .as_ref()
        .map(pos)
        .unwrap_or_else(|| pos(&c.kind));
    let r = compile_reference(ctx, &c.reference, rp, model, q0)?;
    let self_motion = match &c.self_motion {
        None => None,
        Some(sm) => Some(compile_self_motion(ctx, sm, c.kind.value, model, q0)?),
    };
    let cfg = ControllerConfig {
        kind: c.kind.value,
        gains,
        null_space,
        reference_kind: r.kind,
        times: r.times,
        values: r.values,
        sinusoid: r.sinusoid,
        self_motion,
        saturation: true,
    };
    // Build once to validate the reference (increasing times etc.).
    cfg.task_reference()
        .map_err(|e| located(ctx.src, rp, el, e))?;
    Ok(cfg)
}

/// The rate c of the kinetic damping and its form (default: 10, consistent).
fn kinetic_damping(
    ctx: &Ctx,
    c: &ControllerSpec,
    el: &str,
) -> Result<(f64, control::NullSpaceForm)> {
    Ok(match &c.kinetic_damping {
        None => (10.0, control::NullSpaceForm::Consistent),
        Some(KineticDampingSpec::Rate(n)) => (ctx.num(n, el)?, Default::default()),
        Some(KineticDampingSpec::Full(f)) => (
            f.c.as_ref()
                .map(|n| ctx.num(n, el))
                .transpose()?
                .unwrap_or(10.0),
            match f.form {
                Some(NullSpaceFormSpec::Paper) => control::NullSpaceForm::Paper,
                _ => control::NullSpaceForm::Consistent,
            },
        ),
    })
}

/// Joint-limit avoidance springs inside the structural limits.
fn limit_avoidance(
    ctx: &Ctx,
    l: &LimitAvoidanceSpec,
    p: Pos,
    model: &Model,
    kd: f64,
    form: control::NullSpaceForm,
) -> Result<control::NullSpaceTerms> {
    let el = "controller";
    let or = |n: &Option<crate::description::spec::Num>, d: f64| -> Result<f64> {
        Ok(n.as_ref().map(|n| ctx.num(n, el)).transpose()?.unwrap_or(d))
    };
    let (margin, k, d) = (
        or(&l.margin, 0.05)?,
        or(&l.stiffness, 100.0)?,
        or(&l.delta, 0.01)?,
    );
    if margin < 0.0 || k <= 0.0 || d <= 0.0 {
        return Err(ctx.err(
            p,
            el,
            "limit_avoidance: margin must be ≥ 0, stiffness and delta > 0",
            None,
        ));
    }
    Ok(control::NullSpaceTerms::avoidance_from_model(model, margin, k, d, kd).with_form(form))
}

/// The task reference: waypoints (spline, minimum jerk) or sinusoids.
fn compile_reference(
    ctx: &Ctx,
    r: &ReferenceSpec,
    rp: Pos,
    model: &Model,
    q0: &[f64],
) -> Result<CompiledReference> {
    let kind = r
        .kind
        .as_ref()
        .map(|k| k.value)
        .unwrap_or(ReferenceType::CubicSpline);
    let mut out = CompiledReference {
        kind,
        times: Vec::new(),
        values: Vec::new(),
        sinusoid: Vec::new(),
    };
    match kind {
        ReferenceType::CubicSpline | ReferenceType::MinimumJerk => {
            (out.times, out.values) = waypoints(ctx, r, rp, model.nz())?;
        }
        ReferenceType::Sinusoid => out.sinusoid = sinusoid(ctx, r, rp, model, q0)?,
    }
    Ok(out)
}

/// Waypoint times and values of a spline or minimum-jerk reference.
fn waypoints(ctx: &Ctx, r: &ReferenceSpec, rp: Pos, m: usize) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
    let el = "controller";
    let (Some(tl), Some(vl)) = (&r.times, &r.values) else {
        return Err(ctx.err(
            rp,
            el,
            "a waypoint reference needs `times` and `values`",
            None,
        ));
    };
    if r.terms.is_some() || r.offset.is_some() {
        return Err(ctx.err(rp, el, "`terms`/`offset` belong to `type: sinusoid`", None));
    }
    let times: Vec<f64> = tl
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
    let values = vl
        .value
        .iter()
        .map(|l| ctx.list(l, m, el, "reference value"))
        .collect::<Result<_>>()?;
    Ok((times, values))
}

/// Sinusoid components of a task reference (offsets default to z(q0)).
fn sinusoid(
    ctx: &Ctx,
    r: &ReferenceSpec,
    rp: Pos,
    model: &Model,
    q0: &[f64],
) -> Result<Vec<reference::SinusoidComponent>> {
    let el = "controller";
    let m = model.nz();
    let Some(terms) = &r.terms else {
        return Err(ctx.err(
            rp,
            el,
            "a sinusoid reference needs `terms` (one list per output)",
            None,
        ));
    };
    if r.times.is_some() || r.values.is_some() {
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
    let offsets: Vec<f64> = match &r.offset {
        Some(l) => ctx.list(l, m, el, "offset")?,
        None => {
            let mut d = crate::model::data::Data::new(model);
            d.update_values(model, q0);
            d.s.iter().copied().collect()
        }
    };
    compile_terms(ctx, &terms.value, &offsets, el)
}

/// The self-motion reference of extended control (offsets default to v̄ at q0).
fn compile_self_motion(
    ctx: &Ctx,
    sm: &SelfMotionSpec,
    kind: ControllerType,
    model: &Model,
    q0: &[f64],
) -> Result<(control::Gains, Vec<reference::SinusoidComponent>)> {
    let el = "controller";
    if kind != ControllerType::ExtendedOsc {
        return Err(ctx.err(
            pos(&sm.terms),
            el,
            "self-motion tracking needs `type: extended_osc`",
            Some("traditional operational space control has no self-motion coordinates".into()),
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
    Ok((compile_gains(ctx, &sm.gains, el)?, comps))
}
/// Sinusoid terms per component, with their offsets.
fn compile_terms(
    ctx: &Ctx,
    terms: &[Vec<TermSpec>],
    offsets: &[f64],
    el: &str,
) -> Result<Vec<reference::SinusoidComponent>> {
    let mut comps = Vec::new();
    for (i, terms) in terms.iter().enumerate() {
        let mut ts = Vec::new();
        for t in terms {
            let period = ctx.num(&t.period, el)?;
            if period <= 0.0 {
                return Err(ctx.err(pos(&t.period), el, "period must be positive", None));
            }
            ts.push(reference::SinusoidTerm {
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
        comps.push(reference::SinusoidComponent {
            offset: offsets[i],
            terms: ts,
        });
    }
    Ok(comps)
}

/// PD gains (default kp 100, kd 20).
fn compile_gains(ctx: &Ctx, g: &Option<GainsSpec>, el: &str) -> Result<control::Gains> {
    let mut out = control::Gains::default();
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
