//! The force elements of a scenario (`forces:`): joint-limit springs, kinetic and
//! viscous damping, input, task and coordinate forces (numbers or expressions in
//! t) and the model's proximity limits; each checked for the fields of its type.

use super::initial::find_coordinate;
use crate::compile::{pos, Ctx};
use crate::description::expr::Expr;
use crate::description::scenario::{ForceSpec, ForceType};
use crate::description::spec::{Num, NumSpec};
use crate::dynamics::forces::{ForceElement, Forces, TimeFunction};
use crate::error::{did_you_mean, Pos, Result};
use crate::model::Model;

/// Compile every force element of the scenario.
pub(super) fn compile_forces(ctx: &Ctx, specs: &[ForceSpec], model: &Model) -> Result<Forces> {
    let mut forces = Forces::default();
    for f in specs {
        forces.elements.push(compile_force(ctx, f, model)?);
    }
    Ok(forces)
}

/// The YAML name of a force type.
fn type_name(t: ForceType) -> &'static str {
    match t {
        ForceType::JointLimits => "joint_limits",
        ForceType::KineticDamping => "kinetic_damping",
        ForceType::Viscous => "viscous",
        ForceType::Input => "input",
        ForceType::Task => "task",
        ForceType::Coordinate => "coordinate",
        ForceType::Proximity => "proximity",
    }
}

/// The fields a force type takes.
fn allowed_fields(t: ForceType) -> &'static [&'static str] {
    match t {
        ForceType::JointLimits => &["stiffness", "delta"],
        ForceType::KineticDamping => &["c"],
        ForceType::Viscous => &["c", "coordinate"],
        ForceType::Input => &["input", "value"],
        ForceType::Task => &["output", "value"],
        ForceType::Coordinate => &["coordinate", "value"],
        ForceType::Proximity => &[],
    }
}

/// One force element: its own fields, per type.
struct ForceCompiler<'a> {
    ctx: &'a Ctx<'a>,
    f: &'a ForceSpec,
    model: &'a Model,
    /// Position of `type:`.
    p: Pos,
    /// `force 'TYPE'`, the element named in errors.
    el: String,
}

fn compile_force(ctx: &Ctx, f: &ForceSpec, model: &Model) -> Result<ForceElement> {
    let fc = ForceCompiler {
        ctx,
        f,
        model,
        p: pos(&f.kind),
        el: format!("force '{}'", type_name(f.kind.value)),
    };
    fc.check_fields()?;
    match f.kind.value {
        ForceType::JointLimits => fc.joint_limits(),
        ForceType::Proximity => fc.proximity(),
        ForceType::KineticDamping => Ok(ForceElement::KineticDamping {
            c: fc.need(&f.c, "c")?,
        }),
        ForceType::Viscous => Ok(ForceElement::Viscous {
            coord: fc.coordinate()?,
            c: fc.need(&f.c, "c")?,
        }),
        ForceType::Coordinate => Ok(ForceElement::Coordinate {
            coord: fc.coordinate()?,
            value: fc.time_function()?,
        }),
        ForceType::Input => fc.input(),
        ForceType::Task => fc.task(),
    }
}

impl ForceCompiler<'_> {
    /// Refuse fields that do not apply to the type.
    fn check_fields(&self) -> Result<()> {
        let f = self.f;
        let allowed = allowed_fields(f.kind.value);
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
                return Err(self.ctx.err(
                    self.p,
                    &self.el,
                    format!("field `{name}` does not apply to this force type"),
                    Some(format!("fields of this type: {}", allowed.join(", "))),
                ));
            }
        }
        Ok(())
    }

    /// A required number.
    fn need(&self, o: &Option<Num>, what: &str) -> Result<f64> {
        match o {
            Some(n) => self.ctx.num(n, &self.el),
            None => Err(self
                .ctx
                .err(self.p, &self.el, format!("needs `{what}`"), None)),
        }
    }

    /// An optional number with a default.
    fn or(&self, o: &Option<Num>, default: f64) -> Result<f64> {
        Ok(o.as_ref()
            .map(|n| self.ctx.num(n, &self.el))
            .transpose()?
            .unwrap_or(default))
    }

    /// `coordinate:`, a coordinate of the model.
    fn coordinate(&self) -> Result<usize> {
        let Some(cn) = &self.f.coordinate else {
            return Err(self.ctx.err(self.p, &self.el, "needs `coordinate`", None));
        };
        find_coordinate(self.ctx, self.model, cn, &self.el)
    }

    /// `value:`, a number or an expression in t (checked at t = 0).
    fn time_function(&self) -> Result<TimeFunction> {
        let (ctx, el) = (self.ctx, self.el.as_str());
        let Some(n) = &self.f.value else {
            return Err(ctx.err(
                self.p,
                el,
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
                        el,
                        format!("bad expression \"{s}\": {}", e.message),
                        None,
                    )
                })?;
                let tf = TimeFunction::Expr(e);
                tf.eval(0.0).map_err(|m| {
                    ctx.err(
                        pos(n),
                        el,
                        format!("\"{s}\" cannot be evaluated at t = 0: {m}"),
                        Some("the only variable is `t`".into()),
                    )
                })?;
                Ok(tf)
            }
        }
    }

    /// Exponential springs at the model's coordinate limits.
    fn joint_limits(&self) -> Result<ForceElement> {
        let k = self.or(&self.f.stiffness, 100.0)?;
        let d = self.or(&self.f.delta, 0.01)?;
        if k <= 0.0 || d <= 0.0 {
            return Err(self.ctx.err(
                self.p,
                &self.el,
                "stiffness and delta must be positive",
                None,
            ));
        }
        if self.model.coordinates.iter().all(|c| c.limits.is_none()) {
            return Err(self.ctx.err(
                self.p,
                &self.el,
                "the model declares no coordinate limits",
                Some("add `limits: [lo, hi]` to joints or actuators in the model".into()),
            ));
        }
        Ok(Forces::limits_from_model(self.model, k, d))
    }

    /// The model's proximity pairs.
    fn proximity(&self) -> Result<ForceElement> {
        if self.model.proximity.is_empty() {
            return Err(self.ctx.err(
                self.p,
                &self.el,
                "the model declares no proximity pairs",
                Some("add `proximity: [{a: BODY, b: BODY, margin: 0.05}]` to the model".into()),
            ));
        }
        Ok(ForceElement::Proximity)
    }

    /// An actuator force P^y at an input.
    fn input(&self) -> Result<ForceElement> {
        let (ctx, el) = (self.ctx, self.el.as_str());
        let Some(n) = &self.f.input else {
            return Err(ctx.err(self.p, el, "needs `input` (an input coordinate name)", None));
        };
        let c = find_coordinate(ctx, self.model, n, el)?;
        let Some(input) = self.model.inputs.iter().position(|x| x.0 == c) else {
            return Err(ctx.err(
                pos(n),
                el,
                format!("'{}' is not an input of the model", n.value),
                Some("use `type: coordinate` for a force on a passive coordinate".into()),
            ));
        };
        Ok(ForceElement::Input {
            input,
            value: self.time_function()?,
        })
    }

    /// A task force P^z at an output.
    fn task(&self) -> Result<ForceElement> {
        let (ctx, el) = (self.ctx, self.el.as_str());
        let Some(n) = &self.f.output else {
            return Err(ctx.err(self.p, el, "needs `output` (an output name)", None));
        };
        let outs: Vec<&str> = self.model.outputs.iter().map(|o| o.name.as_str()).collect();
        let Some(output) = outs.iter().position(|o| *o == n.value) else {
            let help = did_you_mean(&n.value, outs.iter().copied())
                .map(|d| format!("did you mean '{d}'?"))
                .unwrap_or_else(|| format!("outputs: {}", outs.join(", ")));
            return Err(ctx.err(
                pos(n),
                el,
                format!("unknown output '{}'", n.value),
                Some(help),
            ));
        };
        Ok(ForceElement::Task {
            output,
            value: self.time_function()?,
        })
    }
}
