//! Scenario overrides: `key=value` pairs replacing numbers of a parsed scenario
//! before it is compiled (`compound simulate S --set controller.kp=150 --set
//! model.m_bucket=7`).
//!
//! Keys are dotted paths into the scenario file (docs/sweeps.md lists them):
//!
//! | key | replaces |
//! | --- | --- |
//! | `duration` | `duration:` |
//! | `record.dt` | `record: {dt}` |
//! | `integrator.dt`, `integrator.rtol`, `integrator.atol`, `integrator.h_max` | the integrator's numbers |
//! | `baumgarte.alpha`, `baumgarte.beta` | `baumgarte:` |
//! | `controller.kp`, `controller.kd` | `controller: {gains}` |
//! | `controller.kinetic_damping` | `controller: {kinetic_damping}` |
//! | `controller.limit_avoidance.margin` / `.stiffness` / `.delta` | `controller: {limit_avoidance}` |
//! | `controller.self_motion.kp`, `controller.self_motion.kd` | `controller: {self_motion: {gains}}` |
//! | `forces.SEL.FIELD` | field `stiffness`, `delta`, `c` or `value` of a force element; `SEL` is its type (`kinetic_damping`) when only one element has it, else its index from 0 |
//! | `initial.q.COORD` | `initial: {q: {COORD}}` |
//! | `model.NAME` | the model's parameter `NAME` (see [`crate::compile::overrides`]) |
//!
//! Unknown keys are errors with a "did you mean" over these keys.

use crate::compile::overrides::{override_error, Override};
use crate::description::spec::{Num, Spanned};
use crate::error::{did_you_mean, Error, Result, Source};
use crate::simulation::scenario::{
    BaumgarteSpec, ControllerSpec, ForceSpec, GainsSpec, KineticDampingSpec, LimitAvoidanceSpec,
    RecordSpec, Scenario, ScenarioSpec,
};
use crate::simulation::IntegratorSpec;
use serde_saphyr::Location;
use std::path::Path;

/// The fixed scenario keys (besides `forces.*`, `initial.q.*` and `model.*`).
pub const SCENARIO_KEYS: &[&str] = &[
    "duration",
    "record.dt",
    "integrator.dt",
    "integrator.rtol",
    "integrator.atol",
    "integrator.h_max",
    "baumgarte.alpha",
    "baumgarte.beta",
    "controller.kp",
    "controller.kd",
    "controller.kinetic_damping",
    "controller.limit_avoidance.margin",
    "controller.limit_avoidance.stiffness",
    "controller.limit_avoidance.delta",
    "controller.self_motion.kp",
    "controller.self_motion.kd",
];

/// A number of an override, without a position in the file.
fn unplaced(o: &Override) -> Num {
    Spanned::new(o.num_spec(), Location::UNKNOWN, Location::UNKNOWN)
}

/// Replace `slot` by the override's value, keeping the file position of a value that
/// was there (so that an error in the new value points at the line it replaces).
fn set(slot: &mut Option<Num>, o: &Override) {
    match slot {
        Some(n) => n.value = o.num_spec(),
        None => *slot = Some(unplaced(o)),
    }
}

fn gains(g: &mut Option<GainsSpec>) -> &mut GainsSpec {
    g.get_or_insert(GainsSpec { kp: None, kd: None })
}

/// Apply the scenario keys of `overrides` to `spec` and return the model overrides
/// (`model.NAME`, prefix removed), in order.
pub fn apply_scenario_overrides(
    spec: &mut ScenarioSpec,
    src: &Source,
    overrides: &[Override],
) -> Result<Vec<Override>> {
    let mut model = Vec::new();
    for o in overrides {
        if let Some(name) = o.key.strip_prefix("model.") {
            model.push(Override {
                key: name.to_string(),
                value: o.value.clone(),
            });
        } else {
            apply_one(spec, src, o)?;
        }
    }
    Ok(model)
}

/// Apply one scenario key.
fn apply_one(spec: &mut ScenarioSpec, src: &Source, o: &Override) -> Result<()> {
    let err = |msg: &str, help: &str| override_error(&src.name, &o.to_string(), msg, help);
    let number = || {
        o.as_number().ok_or_else(|| {
            err(
                "the integrator's settings take a plain number",
                "write a number such as 1e-4",
            )
        })
    };
    let controller = |c: &mut Option<ControllerSpec>| -> Result<()> {
        if c.is_none() {
            return Err(err(
                "the scenario has no controller",
                "controller keys apply to scenarios with a `controller:` section",
            ));
        }
        Ok(())
    };
    match o.key.as_str() {
        "duration" => spec.duration.value = o.num_spec(),
        "record.dt" => set(
            &mut spec.record.get_or_insert(RecordSpec { dt: None }).dt,
            o,
        ),
        "baumgarte.alpha" | "baumgarte.beta" => {
            let b = spec.baumgarte.get_or_insert(BaumgarteSpec {
                alpha: None,
                beta: None,
                project: None,
            });
            set(
                if o.key.ends_with("alpha") {
                    &mut b.alpha
                } else {
                    &mut b.beta
                },
                o,
            );
        }
        k if k.starts_with("integrator.") => {
            let x = number()?;
            let field = &k["integrator.".len()..];
            let slot = match (&mut spec.integrator.value, field) {
                (IntegratorSpec::Paper { dt } | IntegratorSpec::Rk4 { dt }, "dt") => dt,
                (IntegratorSpec::Dopri54 { rtol, .. }, "rtol") => rtol,
                (IntegratorSpec::Dopri54 { atol, .. }, "atol") => atol,
                (IntegratorSpec::Dopri54 { h_max, .. }, "h_max") => h_max.insert(x),
                (i, _) => {
                    return Err(err(
                        &format!("the scenario's integrator ({}) has no setting '{field}'", integrator_name(i)),
                        "fixed-step integrators (paper, rk4) take `integrator.dt`; dopri54 takes rtol, atol, h_max",
                    ))
                }
            };
            *slot = x;
        }
        k if k.starts_with("controller.") => {
            controller(&mut spec.controller)?;
            let c = spec.controller.as_mut().expect("checked above");
            apply_controller(c, &k["controller.".len()..], o)
                .ok_or_else(|| unknown(spec, src, o))?;
        }
        k if k.starts_with("forces.") => apply_force(&mut spec.forces, src, o)?,
        k if k.starts_with("initial.q.") => {
            let coord = &k["initial.q.".len()..];
            let init = spec
                .initial
                .get_or_insert(crate::simulation::scenario::InitialSpec {
                    q: Default::default(),
                    ydot: None,
                });
            match init.q.iter_mut().find(|(n, _)| n.value == coord) {
                Some((_, v)) => v.value = o.num_spec(),
                None => {
                    let name =
                        Spanned::new(coord.to_string(), Location::UNKNOWN, Location::UNKNOWN);
                    init.q.insert(name, unplaced(o));
                }
            }
        }
        _ => return Err(unknown(spec, src, o)),
    }
    Ok(())
}

fn integrator_name(i: &IntegratorSpec) -> &'static str {
    match i {
        IntegratorSpec::Paper { .. } => "paper",
        IntegratorSpec::Rk4 { .. } => "rk4",
        IntegratorSpec::Dopri54 { .. } => "dopri54",
    }
}

/// `controller.kinetic_damping` (the rate c, keeping the form if one is given).
fn kinetic_damping_rate(c: &mut ControllerSpec, o: &Override) {
    match &mut c.kinetic_damping {
        Some(KineticDampingSpec::Full(f)) => set(&mut f.c, o),
        slot => *slot = Some(KineticDampingSpec::Rate(unplaced(o))),
    }
}

/// `controller.*` keys; `None` for an unknown one.
fn apply_controller(c: &mut ControllerSpec, key: &str, o: &Override) -> Option<()> {
    fn la(c: &mut ControllerSpec) -> &mut LimitAvoidanceSpec {
        c.limit_avoidance.get_or_insert(LimitAvoidanceSpec {
            margin: None,
            stiffness: None,
            delta: None,
        })
    }
    match key {
        "kp" => set(&mut gains(&mut c.gains).kp, o),
        "kd" => set(&mut gains(&mut c.gains).kd, o),
        "kinetic_damping" | "kinetic_damping.c" => kinetic_damping_rate(c, o),
        "limit_avoidance.margin" => set(&mut la(c).margin, o),
        "limit_avoidance.stiffness" => set(&mut la(c).stiffness, o),
        "limit_avoidance.delta" => set(&mut la(c).delta, o),
        "self_motion.kp" | "self_motion.kd" => {
            let s = c.self_motion.as_mut()?;
            let g = gains(&mut s.gains);
            set(
                if key.ends_with("kp") {
                    &mut g.kp
                } else {
                    &mut g.kd
                },
                o,
            );
        }
        _ => return None,
    }
    Some(())
}

/// The type name of a force element as written in the file.
fn force_type(f: &ForceSpec) -> String {
    use crate::simulation::scenario::ForceType as T;
    match f.kind.value {
        T::JointLimits => "joint_limits",
        T::KineticDamping => "kinetic_damping",
        T::Viscous => "viscous",
        T::Input => "input",
        T::Task => "task",
        T::Coordinate => "coordinate",
        T::Proximity => "proximity",
    }
    .to_string()
}

/// `forces.SEL.FIELD`: SEL is a type name (unique in the file) or an index.
fn apply_force(forces: &mut [ForceSpec], src: &Source, o: &Override) -> Result<()> {
    let err = |msg: String, help: String| override_error(&src.name, &o.to_string(), &msg, &help);
    let rest = &o.key["forces.".len()..];
    let Some((sel, field)) = rest.rsplit_once('.') else {
        return Err(err(
            "expected forces.SEL.FIELD".into(),
            "e.g. forces.kinetic_damping.c or forces.0.stiffness".into(),
        ));
    };
    let types: Vec<String> = forces.iter().map(force_type).collect();
    let i = match sel.parse::<usize>() {
        Ok(i) if i < forces.len() => i,
        Ok(i) => {
            return Err(err(
                format!(
                    "there is no force element {i} (the scenario has {})",
                    forces.len()
                ),
                "indices count from 0 in the order of `forces:`".into(),
            ))
        }
        Err(_) => {
            let hits: Vec<usize> = (0..types.len()).filter(|&j| types[j] == sel).collect();
            match hits.as_slice() {
                [j] => *j,
                [] => {
                    let help = match did_you_mean(sel, types.iter().map(|s| s.as_str())) {
                        Some(d) => format!(
                            "did you mean '{d}'? The scenario's force elements: {}",
                            types.join(", ")
                        ),
                        None => format!("the scenario's force elements: {}", types.join(", ")),
                    };
                    return Err(err(
                        format!("the scenario has no force element '{sel}'"),
                        help,
                    ));
                }
                many => {
                    return Err(err(
                        format!("{} force elements have type '{sel}'", many.len()),
                        format!("select one by index: forces.{}.{field}", many[0]),
                    ))
                }
            }
        }
    };
    let f = &mut forces[i];
    match field {
        "stiffness" => set(&mut f.stiffness, o),
        "delta" => set(&mut f.delta, o),
        "c" => set(&mut f.c, o),
        "value" => set(&mut f.value, o),
        _ => {
            let fields = ["stiffness", "delta", "c", "value"];
            let help = match did_you_mean(field, fields) {
                Some(d) => format!("did you mean '{d}'?"),
                None => format!(
                    "the numeric fields of a force element: {}",
                    fields.join(", ")
                ),
            };
            return Err(err(format!("a force element has no field '{field}'"), help));
        }
    }
    Ok(())
}

/// The error for an unknown key, suggesting the closest valid one.
fn unknown(spec: &ScenarioSpec, src: &Source, o: &Override) -> Error {
    let mut keys: Vec<String> = SCENARIO_KEYS.iter().map(|s| s.to_string()).collect();
    for (i, f) in spec.forces.iter().enumerate() {
        for field in ["stiffness", "delta", "c", "value"] {
            keys.push(format!("forces.{}.{field}", force_type(f)));
            keys.push(format!("forces.{i}.{field}"));
        }
    }
    let help = match did_you_mean(&o.key, keys.iter().map(|s| s.as_str())) {
        Some(d) => format!("did you mean '{d}'?"),
        None if !o.key.contains('.') => format!(
            "scenario keys are dotted paths ({}, ...); a model parameter is written model.{}",
            SCENARIO_KEYS[..4].join(", "),
            o.key
        ),
        None => format!(
            "the scenario keys: {}, forces.SEL.FIELD, initial.q.COORD, model.PARAMETER (docs/sweeps.md)",
            SCENARIO_KEYS.join(", ")
        ),
    };
    override_error(
        &src.name,
        &o.to_string(),
        &format!("'{}' is not a scenario key", o.key),
        &help,
    )
}

/// Load a scenario file with overrides: scenario keys change the parsed scenario,
/// `model.*` keys the model's parameters. The overrides are kept in
/// [`Scenario::overrides`] (and so in summary.json).
pub fn load_scenario_with(path: impl AsRef<Path>, overrides: &[Override]) -> Result<Scenario> {
    let path = path.as_ref();
    let (mut spec, src) = crate::simulation::scenario::read_scenario_spec(path)?;
    let model_overrides = apply_scenario_overrides(&mut spec, &src, overrides)?;
    let base = path.parent().unwrap_or(Path::new("."));
    let mut scn =
        crate::simulation::scenario::compile_scenario_with(&spec, &src, base, &model_overrides)?;
    scn.overrides = overrides.to_vec();
    Ok(scn)
}

/// The overrides as a JSON object `{key: value}` (numbers as numbers).
pub fn overrides_json(overrides: &[Override]) -> serde_json::Value {
    let map: serde_json::Map<String, serde_json::Value> = overrides
        .iter()
        .map(|o| {
            let v = match o.as_number() {
                Some(x) => serde_json::json!(x),
                None => serde_json::json!(o.value),
            };
            (o.key.clone(), v)
        })
        .collect();
    serde_json::Value::Object(map)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulation::scenario::load_scenario;

    fn path(name: &str) -> String {
        format!("{}/scenarios/{name}.yaml", env!("CARGO_MANIFEST_DIR"))
    }

    fn set(kv: &str) -> Vec<Override> {
        vec![Override::parse(kv).unwrap()]
    }

    #[test]
    fn no_overrides_is_the_plain_scenario() {
        let a = load_scenario(path("loader_tracking_eos")).unwrap();
        let b = load_scenario_with(path("loader_tracking_eos"), &[]).unwrap();
        assert_eq!(a.q0, b.q0);
        assert_eq!(a.options.duration, b.options.duration);
        assert!(b.overrides.is_empty());
    }

    #[test]
    fn scenario_keys_reach_the_compiled_scenario() {
        let s = load_scenario_with(path("loader_tracking_eos"), &set("duration=0.25")).unwrap();
        assert_eq!(s.options.duration, 0.25);
        let s = load_scenario_with(path("loader_tracking_eos"), &set("controller.kp=150")).unwrap();
        assert_eq!(s.controller.as_ref().unwrap().gains.kp, 150.0);
        let s = load_scenario_with(path("loader_tracking_eos"), &set("controller.kd=7")).unwrap();
        assert_eq!(s.controller.as_ref().unwrap().gains.kd, 7.0);
        let s = load_scenario_with(path("loader_free_fall"), &set("integrator.dt=2e-4")).unwrap();
        assert_eq!(s.options.integrator, IntegratorSpec::Rk4 { dt: 2e-4 });
        let s = load_scenario_with(path("loader_free_fall"), &set("record.dt=0.02")).unwrap();
        assert_eq!(s.options.record_dt, 0.02);
        assert_eq!(s.overrides, set("record.dt=0.02"));
    }

    #[test]
    fn model_keys_equal_the_overridden_model() {
        let s = load_scenario_with(path("loader_free_fall"), &set("model.L3=2.25")).unwrap();
        let m = crate::compile::overrides::load_model_with(
            format!("{}/models/material_loader.yaml", env!("CARGO_MANIFEST_DIR")),
            &set("L3=2.25"),
        )
        .unwrap();
        let plain = load_scenario(path("loader_free_fall")).unwrap();
        let (q0, _) = crate::kinematics::assembly::assemble_initial(&m).unwrap();
        assert_eq!(s.q0, q0);
        assert_ne!(s.q0, plain.q0);
    }

    #[test]
    fn unknown_keys_say_what_was_meant() {
        let e = |kv: &str, scn: &str| {
            load_scenario_with(path(scn), &set(kv))
                .unwrap_err()
                .to_string()
        };
        let m = e("controller.kpp=1", "loader_tracking_eos");
        assert!(m.contains("did you mean 'controller.kp'"), "{m}");
        let m = e("duratoin=1", "loader_tracking_eos");
        assert!(m.contains("did you mean 'duration'"), "{m}");
        let m = e("m_bucket=7", "loader_tracking_eos");
        assert!(m.contains("model.m_bucket"), "{m}");
        let m = e("model.L33=1", "loader_tracking_eos");
        assert!(m.contains("did you mean 'L3'"), "{m}");
        let m = e("controller.kp=1", "loader_free_fall");
        assert!(m.contains("no controller"), "{m}");
        let m = e("forces.kinetic_dampign.c=3", "loader_free_fall");
        assert!(m.contains("did you mean 'kinetic_damping'"), "{m}");
        let m = e("integrator.rtol=1e-6", "loader_free_fall");
        assert!(m.contains("no setting 'rtol'"), "{m}");
        let m = e("duration=-1", "loader_free_fall");
        assert!(m.contains("must be positive"), "{m}");
        let m = e("duration=abc", "loader_free_fall");
        assert!(m.contains("abc"), "{m}");
    }

    #[test]
    fn force_and_initial_keys() {
        let s = load_scenario_with(path("loader_free_fall"), &set("forces.kinetic_damping.c=3"))
            .unwrap();
        let by_index = load_scenario_with(path("loader_free_fall"), &set("forces.1.c=3")).unwrap();
        assert_eq!(format!("{:?}", s.forces), format!("{:?}", by_index.forces));
        let plain = load_scenario(path("loader_free_fall")).unwrap();
        assert_ne!(format!("{:?}", s.forces), format!("{:?}", plain.forces));
        let q = load_scenario_with(path("loader_free_fall"), &set("initial.q.q2=1.3")).unwrap();
        let i = q
            .model
            .coordinate_names()
            .iter()
            .position(|n| n == "q2")
            .unwrap();
        assert!((q.q0[i] - 1.3).abs() < 1e-9, "{}", q.q0[i]);
    }

    #[test]
    fn overrides_json_keeps_numbers_as_numbers() {
        let j = overrides_json(&[
            Override::number("controller.kp", 150.0),
            Override::parse("model.L3=2*L3").unwrap(),
        ]);
        assert_eq!(j["controller.kp"], serde_json::json!(150.0));
        assert_eq!(j["model.L3"], serde_json::json!("2*L3"));
    }
}
