//! Inputs the fuzzers (fuzz/, `fuzz/run.sh TARGET SECONDS`) found, kept as
//! regression tests: tests/data/fuzz/TARGET/NAME is fed to the same code as the fuzz
//! target TARGET and must end in an error that names the file, never a panic. Each
//! file's expected message fragment is in EXPECTED below.

use std::path::{Path, PathBuf};

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz")
}

/// (target, file, a fragment of the expected message).
const EXPECTED: &[(&str, &str, &str)] = &[];

/// What the fuzz target `target` does with `text`: the first error, as a message.
fn run_target(target: &str, text: &str) -> Result<(), String> {
    match target {
        "model_yaml" => {
            let m = compound::compile_str(text, "fuzz.yaml").map_err(|e| e.to_string())?;
            compound::analysis::check::initial_configuration(&m)
                .map(|_| ())
                .map_err(|e| e.to_string())
        }
        "scenario_yaml" => {
            use compound::simulation::scenario::{compile_scenario, ScenarioSpec};
            let (spec, src) = compound::compile::parse_yaml::<ScenarioSpec>(text, "fuzz.yaml")
                .map_err(|e| e.to_string())?;
            let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
            compile_scenario(&spec, &src, &base)
                .map(|_| ())
                .map_err(|e| e.to_string())
        }
        "urdf" => compound::description::urdf::compile_urdf_str(text, "fuzz.urdf", None)
            .map(|_| ())
            .map_err(|e| e.to_string()),
        "expr" => {
            let e = compound::description::expr::Expr::parse(text).map_err(|e| e.message)?;
            let v = e
                .eval(&|n| match n {
                    "a" => Some(2.0),
                    "b" => Some(-0.5),
                    _ => None,
                })
                .map_err(|e| e.message)?;
            assert!(v.is_finite(), "{v}");
            Ok(())
        }
        t => panic!("unknown fuzz target {t}"),
    }
}

#[test]
fn every_kept_fuzz_input_is_an_error_not_a_panic() {
    let mut seen = 0;
    for (target, file, fragment) in EXPECTED {
        let p = data_dir().join(target).join(file);
        let bytes = std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        let text = String::from_utf8_lossy(&bytes);
        let r = std::panic::catch_unwind(|| run_target(target, &text));
        let msg = match r {
            Ok(Err(m)) => m,
            Ok(Ok(())) => panic!("{}: accepted", p.display()),
            Err(_) => panic!("{}: panicked", p.display()),
        };
        assert!(msg.contains(fragment), "{}: {msg}", p.display());
        seen += 1;
    }
    // Every file under tests/data/fuzz has its expectation.
    let mut files = 0;
    if let Ok(dirs) = std::fs::read_dir(data_dir()) {
        for d in dirs.flatten() {
            files += std::fs::read_dir(d.path()).map(|r| r.count()).unwrap_or(0);
        }
    }
    assert_eq!(
        files, seen,
        "files under tests/data/fuzz without an EXPECTED entry"
    );
}

#[test]
fn the_fuzz_seeds_are_valid_inputs() {
    // fuzz/seeds/ holds the shipped models and scenarios without comments and small
    // scenarios on small models: each must still compile, or the fuzzers start from
    // error paths only.
    let seeds = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/seeds");
    let mut n = 0;
    for target in ["model_yaml", "scenario_yaml"] {
        for f in std::fs::read_dir(seeds.join(target)).unwrap().flatten() {
            let text = std::fs::read_to_string(f.path()).unwrap();
            if let Err(m) = run_target(target, &text) {
                panic!("{}: {m}", f.path().display());
            }
            n += 1;
        }
    }
    assert!(n >= 20, "only {n} seeds");
}
