//! Parameter overrides: `name=value` pairs replacing a model's `parameters:` before
//! it is compiled (`compound check MODEL --set m_boom=900`).
//!
//! An override works at the spec level: it replaces the value of a declared
//! parameter in the parsed [`ModelSpec`], so everything that depends on the
//! parameter (expressions in other parameters, masses, points) follows. A value is a
//! number or an expression over the other parameters (`--set m_boom=2*m_bucket`).
//! Unknown names are errors with a "did you mean".

use crate::description::spec::{ModelSpec, NumSpec};
use crate::error::{did_you_mean, Diagnostic, Error, Pos, Result, Source};
use crate::model::Model;
use std::path::Path;

/// One `key=value` override, as given on the command line or from Python.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// The key: a model parameter name (`m_boom`), or for scenarios a dotted
    /// scenario key (`controller.kp`, `model.m_bucket`).
    pub key: String,
    /// The value as written: a number or an expression.
    pub value: String,
}

impl Override {
    /// An override from a key and a number.
    pub fn number(key: impl Into<String>, value: f64) -> Override {
        Override {
            key: key.into(),
            value: format!("{value:?}"),
        }
    }

    /// Parse `key=value` (spaces around either side are ignored).
    pub fn parse(s: &str) -> Result<Override> {
        let bad = |msg: &str| {
            override_error(
                "--set",
                s,
                msg,
                "write KEY=VALUE, e.g. `--set m_boom=900` or `--set controller.kp=150`",
            )
        };
        let Some((k, v)) = s.split_once('=') else {
            return Err(bad("expected KEY=VALUE"));
        };
        let (k, v) = (k.trim(), v.trim());
        if k.is_empty() {
            return Err(bad("the key is empty"));
        }
        if v.is_empty() {
            return Err(bad("the value is empty"));
        }
        Ok(Override {
            key: k.to_string(),
            value: v.to_string(),
        })
    }

    /// The value as a number, if it is a plain number (not an expression).
    pub fn as_number(&self) -> Option<f64> {
        self.value.parse::<f64>().ok().filter(|x| x.is_finite())
    }

    /// The value as a spec number: a literal or an expression string.
    pub(crate) fn num_spec(&self) -> NumSpec {
        match self.as_number() {
            Some(x) => NumSpec::Value(x),
            None => NumSpec::Expr(self.value.clone()),
        }
    }
}

impl std::fmt::Display for Override {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}={}", self.key, self.value)
    }
}

/// Parse a list of `key=value` strings.
pub fn parse_overrides<S: AsRef<str>>(items: &[S]) -> Result<Vec<Override>> {
    items.iter().map(|s| Override::parse(s.as_ref())).collect()
}

/// An error about an override: no position in a file, the override named as the element.
pub(crate) fn override_error(file: &str, what: &str, message: &str, help: &str) -> Error {
    Error::Model(Box::new(Diagnostic {
        file: file.to_string(),
        pos: Pos::default(),
        element: format!("override '{what}'"),
        message: message.to_string(),
        help: Some(help.to_string()),
        source_line: None,
    }))
}

/// Replace the declared parameters of `spec` named by `overrides` (names without a
/// prefix; a leading `model.` is accepted and ignored). Unknown names are errors
/// naming the declared parameters, with a "did you mean".
pub fn apply_model_overrides(
    spec: &mut ModelSpec,
    src: &Source,
    overrides: &[Override],
) -> Result<()> {
    for o in overrides {
        let name = o.key.strip_prefix("model.").unwrap_or(&o.key);
        let Some(num) = spec
            .parameters
            .iter_mut()
            .find_map(|(k, v)| (k.value == name).then_some(v))
        else {
            let mut declared: Vec<&str> =
                spec.parameters.keys().map(|k| k.value.as_str()).collect();
            declared.sort_unstable();
            let help = match (did_you_mean(name, declared.iter().copied()), declared.is_empty()) {
                (_, true) => "the model declares no `parameters:`; only declared parameters can be overridden".to_string(),
                (Some(d), _) => format!("did you mean '{d}'? The declared parameters are: {}", declared.join(", ")),
                (None, _) => format!("the declared parameters are: {}", declared.join(", ")),
            };
            return Err(override_error(
                &src.name,
                &o.to_string(),
                &format!("'{name}' is not a parameter of the model"),
                &help,
            ));
        };
        // Keep the declaration's position: errors in the new value point at it.
        num.value = o.num_spec();
    }
    Ok(())
}

/// Read a model file, apply `overrides` to its parameters and compile it.
/// Without overrides this is [`crate::load_model`].
pub fn load_model_with(path: impl AsRef<Path>, overrides: &[Override]) -> Result<Model> {
    let path = path.as_ref();
    if overrides.is_empty() {
        return crate::load_model(path);
    }
    let name = path.display().to_string();
    if path.extension().and_then(|e| e.to_str()) == Some("urdf") {
        return Err(override_error(
            &name,
            &overrides[0].to_string(),
            "parameter overrides are supported for YAML models only",
            "convert the model to the YAML format (docs/format.md) or edit its <compound:parameter> elements",
        ));
    }
    let text = crate::description::input::read_input(path, "model")?;
    let (mut spec, src) = crate::compile::parse_model(&text, &name)
        .map_err(|e| crate::compile::model_expected(e, &text))?;
    apply_model_overrides(&mut spec, &src, overrides)?;
    crate::compile::compile(&spec, &src)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MODEL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/models/material_loader.yaml");

    #[test]
    fn parse_accepts_key_value_and_rejects_the_rest() {
        let o = Override::parse(" m_boom = 900 ").unwrap();
        assert_eq!((o.key.as_str(), o.as_number()), ("m_boom", Some(900.0)));
        assert_eq!(Override::parse("a=2*b").unwrap().as_number(), None);
        for bad in ["m_boom", "=3", "m_boom="] {
            let e = Override::parse(bad).unwrap_err().to_string();
            assert!(e.contains("override") && e.contains("KEY=VALUE"), "{e}");
        }
    }

    #[test]
    fn unknown_parameter_suggests_the_declared_one() {
        let e = load_model_with(MODEL, &[Override::number("s_A2A4", 900.0)])
            .unwrap_err()
            .to_string();
        assert!(e.contains("'s_A2A4' is not a parameter"), "{e}");
        assert!(e.contains("did you mean 's_A2A3'"), "{e}");
        assert!(e.contains("material_loader.yaml"), "{e}");
    }

    /// The JSON check report of a model at its initial configuration.
    fn report(m: &Model) -> String {
        let (q0, _) = crate::analysis::check::initial_configuration(m).unwrap();
        serde_json::to_string(&crate::analysis::check::check_report(m, &q0, false)).unwrap()
    }

    #[test]
    fn override_equals_editing_the_file() {
        let text = std::fs::read_to_string(MODEL).unwrap();
        assert!(text.contains("\n  L3: 2.0 "));
        let edited = text.replace("\n  L3: 2.0 ", "\n  L3: 2.25 ");
        let by_text = crate::compile_str(&edited, "edited").unwrap();
        let by_override = load_model_with(MODEL, &[Override::number("L3", 2.25)]).unwrap();
        let base = load_model_with(MODEL, &[]).unwrap();
        assert_eq!(report(&by_override), report(&by_text));
        assert_ne!(report(&by_override), report(&base));
        assert_eq!(report(&base), report(&crate::load_model(MODEL).unwrap()));
    }

    #[test]
    fn expression_overrides_see_the_other_parameters_and_bad_ones_are_located() {
        let e = load_model_with(MODEL, &[Override::parse("L3=2*nope").unwrap()])
            .unwrap_err()
            .to_string();
        assert!(e.contains("nope"), "{e}");
        assert!(e.contains("material_loader.yaml:"), "{e}");
    }
}
