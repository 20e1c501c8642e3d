//! Validation of the compiled model's dimensions: the counts of coordinates,
//! constraints and inputs must fit the formulation.

use super::outputs::output_pos;
use super::{key_pos, pos, Ctx};
use crate::description::spec::*;
use crate::error::Result;
use crate::model::*;

pub(super) fn check_dimensions(model: &Model, ctx: &Ctx, spec: &ModelSpec) -> Result<()> {
    let (k, n, m, nc) = (model.nq(), model.ny(), model.nz(), model.nc());
    // The first input; with none, the `inputs:` key, else the first coordinate's
    // joint or actuator, else the first constraint.
    let first_input = spec
        .inputs
        .first()
        .map(pos)
        .filter(|q| q.is_known())
        .or_else(|| key_pos(ctx.src, "inputs"))
        .or_else(|| {
            spec.joints
                .iter()
                .find(|j| j.kind.value != JointType::Fixed)
                .map(|j| pos(&j.name))
        })
        .or_else(|| spec.actuators.first().map(|a| pos(&a.name)))
        .or_else(|| spec.constraints.first().map(|c| pos(&c.kind)))
        .or_else(|| spec.joints.first().map(|j| pos(&j.name)))
        .unwrap_or_default();
    if nc + n != k {
        let list: Vec<String> = model
            .constraints
            .iter()
            .map(|c| format!("{} ({} eq.)", c.name, c.constraint.rows()))
            .collect();
        let help = if nc + n > k {
            format!("remove {} input(s) or constraint equation(s); with k = {k} coordinates the inputs and constraints together must number k", nc + n - k)
        } else if n == 0 {
            format!("list the {} actuated coordinate(s) under `inputs: [..]` (or add constraint equations); every coordinate must be either driven or determined by a constraint", k - nc)
        } else {
            format!("add {} input(s) (actuated coordinates) or constraint equation(s); every coordinate must be either driven or determined by a constraint", k - nc - n)
        };
        return Err(ctx.err(
            first_input,
            "inputs",
            format!(
                "inconsistent degrees of freedom: k = {k} coordinates and n = {n} inputs need k − n = {} constraint equations, but the model has {nc}{}",
                k as i64 - n as i64,
                if list.is_empty() { String::new() } else { format!(": {}", list.join(", ")) }
            ),
            Some(help),
        ));
    }
    if m > n {
        let p = spec
            .outputs
            .first()
            .map(output_pos)
            .filter(|q| q.is_known())
            .or_else(|| key_pos(ctx.src, "outputs"))
            .unwrap_or_default();
        return Err(ctx.err(
            p,
            "outputs",
            format!(
                "m = {m} outputs exceed n = {n} inputs: the task cannot be achieved by the inputs"
            ),
            Some(format!(
                "remove {} output(s) or add input(s); the m outputs must be achievable by the n inputs (m ≤ n)",
                m - n
            )),
        ));
    }
    Ok(())
}
