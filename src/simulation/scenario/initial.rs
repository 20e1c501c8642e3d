//! The initial state of a scenario: the model's initial configuration with the
//! scenario's coordinate values, assembled holding the inputs (paper §4.1) and
//! every coordinate the scenario sets (passive ones included: they are pinned,
//! never moved silently; an impossible set is refused), and
//! the initial velocity q̇(0) = f'(y0) ẏ(0) from the input velocities.

use super::located;
use crate::compile::{pos, Ctx};
use crate::description::scenario::ScenarioSpec;
use crate::description::spec::Name;
use crate::error::{did_you_mean, Result};
use crate::formulation::qdot_from_input_velocity;
use crate::model::Model;

/// The index of the coordinate `n` names, or a located error with a suggestion.
pub(super) fn find_coordinate(ctx: &Ctx, model: &Model, n: &Name, el: &str) -> Result<usize> {
    let names = model.coordinate_names();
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
}

/// The assembled initial configuration q0 and the initial velocity (zero unless
/// `initial.ydot` is given).
pub(super) fn initial_state(
    ctx: &Ctx,
    spec: &ScenarioSpec,
    model: &Model,
) -> Result<(Vec<f64>, Vec<f64>)> {
    let mut model_for_q = model.clone();
    let mut pinned = Vec::new();
    if let Some(init) = &spec.initial {
        for (k, v) in &init.q {
            let i = find_coordinate(ctx, model, k, "initial")?;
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
        .map_err(|e| located(ctx.src, ipos, "initial", e))?;
    let qdot0 = match spec.initial.as_ref().and_then(|i| i.ydot.as_ref()) {
        Some(l) => {
            let yd = ctx.list(l, model.ny(), "initial", "ydot")?;
            qdot_from_input_velocity(model, &q0, &yd)
                .map_err(|e| located(ctx.src, pos(l), "initial", e))?
        }
        None => vec![0.0; model.nq()],
    };
    Ok((q0, qdot0))
}
