//! `compound codegen MODEL --out FILE.rs [--name TYPE]`: the model's terms (M, S,
//! Q^A, Φ and s with their Jacobians and second directional derivatives) as
//! straight-line Rust, one type implementing `compound::codegen::CompiledTerms`
//! (docs/dynamics.md §1.3). The file is written atomically; nothing is written when
//! the model is not supported.

use crate::util::Failure;
use compound::simulation::run_dir::write::write_file_atomic;
use std::io::Write;
use std::path::PathBuf;

/// Generate Rust code for a model's terms.
#[derive(clap::Args)]
pub struct Args {
    /// Model file (YAML or URDF).
    model: PathBuf,
    /// The Rust file to write.
    #[arg(long)]
    out: PathBuf,
    /// The name of the generated type (default: the model's name in UpperCamelCase).
    #[arg(long)]
    name: Option<String>,
}

/// `material_loader` → `MaterialLoader` (characters that cannot be in a type name
/// split words; a leading digit gets a `Model` prefix).
fn type_name(model: &str) -> String {
    let mut out = String::new();
    for word in model.split(|c: char| !c.is_ascii_alphanumeric()) {
        let mut c = word.chars();
        if let Some(f) = c.next() {
            out.push(f.to_ascii_uppercase());
            out.extend(c);
        }
    }
    if !out.starts_with(|c: char| c.is_ascii_alphabetic()) {
        out.insert_str(0, "Model");
    }
    out
}

pub fn run(a: Args, stdout: &mut impl Write) -> Result<(), Failure> {
    let m = compound::load_model(&a.model)?;
    let name = a.name.unwrap_or_else(|| type_name(&m.name));
    let generated = compound::codegen::generate(&m, &name)?;
    let source = &generated.source;
    write_file_atomic(&a.out, &mut |w| {
        w.write_all(source.as_bytes())
            .map_err(|e| compound::Error::Io {
                path: a.out.clone(),
                source: e,
            })
    })?;
    writeln!(
        stdout,
        "wrote {} ({} lines): type {name}, fingerprint {:#018x}",
        a.out.display(),
        source.lines().count(),
        generated.fingerprint
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn type_names_are_upper_camel_case() {
        assert_eq!(super::type_name("material_loader"), "MaterialLoader");
        assert_eq!(super::type_name("four-bar"), "FourBar");
        assert_eq!(super::type_name("7dof arm"), "Model7dofArm");
    }
}
