//! Hostile and degenerate input (issue 10): every case ends in a clear error (or a
//! result), never a hang, a stack overflow, an abort or unbounded memory. The
//! tests run on libtest's 2 MiB thread stacks, smaller than a CLI's main thread.

mod common;
use common::*;
use compound::compile_str;
use compound::description::expr::{Expr, MAX_EXPR_DEPTH, MAX_EXPR_NODES};

/// `n` copies of `s` separated by `sep`.
fn joined(s: &str, n: usize, sep: &str) -> String {
    std::iter::repeat_n(s, n).collect::<Vec<_>>().join(sep)
}

fn compile_err(text: &str) -> String {
    match compile_str(text, "m.yaml") {
        Ok(m) => panic!("expected an error, got a model with k = {}", m.nq()),
        Err(e) => e.to_string(),
    }
}

// ---- class 1: models without coordinates

#[test]
fn models_without_coordinates_evaluate_and_cannot_be_simulated() {
    let fixed_only = "name: f\nbodies:\n  - {name: b, mass: 1, inertia: {ixx: 1, iyy: 1, izz: 1}}\njoints:\n  - {name: j, type: fixed, parent: ground, child: b}\n";
    let d = tmp("k0");
    for (i, text) in ["", "name: x\n", "name: x\nbodies: []\n", fixed_only]
        .iter()
        .enumerate()
    {
        let m = compile_str(text, "m.yaml").unwrap_or_else(|e| panic!("{text:?}: {e}"));
        assert_eq!(m.nq(), 0);
        // The Jacobian pass terminates (it looped forever at k = 0).
        let mut data = compound::Data::new(&m);
        data.update_jacobians(&m, &[]);
        assert!(data.phi.is_empty());
        let model = d.join(format!("m{i}.yaml"));
        std::fs::write(&model, text).unwrap();
        let scn = d.join("s.yaml");
        std::fs::write(
            &scn,
            format!(
                "model: {}\nduration: 1\nintegrator: {{method: rk4, dt: 1.0e-3}}\n",
                model.display()
            ),
        )
        .unwrap();
        let msg = match load_scenario(&scn) {
            Ok(_) => panic!("{text:?}: a model without coordinates was simulated"),
            Err(e) => e.to_string(),
        };
        assert!(msg.contains("k = 0") && msg.contains("s.yaml:1:"), "{msg}");
    }
}

#[test]
fn urdf_without_moving_joints_has_no_coordinates() {
    let urdf = r#"<robot name="r"><link name="a"/><link name="b"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint></robot>"#;
    let m = compound::description::urdf::compile_urdf_str(urdf, "r.urdf", None).unwrap();
    assert_eq!(m.nq(), 0);
    let mut data = compound::Data::new(&m);
    data.update_jacobians(&m, &[]);
}

// ---- class 2: no unbounded recursion

#[test]
fn deep_and_long_expressions_give_located_errors() {
    let nested = format!("{}1{}", "(".repeat(8000), ")".repeat(8000));
    let signs = format!("{}1", "-".repeat(15000));
    let plus = format!("{}1", "+".repeat(15000));
    let powers = joined("2", 5000, "^");
    let sum = joined("1", 60000, " + ");
    for (what, s) in [
        ("parentheses", &nested),
        ("signs", &signs),
        ("plus signs", &plus),
        ("powers", &powers),
        ("sum", &sum),
    ] {
        let e = Expr::parse(s).expect_err(what);
        assert!(
            e.message.contains("nested more than") || e.message.contains("more than"),
            "{what}: {}",
            e.message
        );
    }
    // At the limits they still parse and evaluate correctly.
    let ok = format!(
        "{}1{}",
        "(".repeat(MAX_EXPR_DEPTH - 1),
        ")".repeat(MAX_EXPR_DEPTH - 1)
    );
    assert_eq!(Expr::parse(&ok).unwrap().eval(&|_| None).unwrap(), 1.0);
    let terms = MAX_EXPR_NODES.div_ceil(2);
    let sum = joined("1", terms, "+");
    assert_eq!(
        Expr::parse(&sum).unwrap().eval(&|_| None).unwrap(),
        terms as f64
    );
}

#[test]
fn deep_expression_in_a_model_is_located() {
    let src = text("planar_3r.yaml");
    let deep = format!("\"{}0.5{}\"", "(".repeat(8000), ")".repeat(8000));
    let bad = src.replacen("L1: 0.5", &format!("L1: {deep}"), 1);
    let msg = compile_err(&bad);
    assert!(msg.contains("nested more than"), "{msg}");
    assert!(msg.contains("m.yaml:"), "{msg}");
}

#[test]
fn long_parameter_chains_resolve_without_recursion() {
    // p0 = 0.5, p_i = p_{i-1} + 0: 20000 dependent parameters, declared in reverse.
    let n = 20000;
    let mut params = String::new();
    for i in (1..n).rev() {
        params.push_str(&format!("  p{i}: \"p{} + 0\"\n", i - 1));
    }
    params.push_str("  p0: 0.5\n");
    let src = text("planar_3r.yaml");
    let good = src.replacen(
        "parameters:\n  L1: 0.5\n",
        &format!("parameters:\n{params}  L1: p{}\n", n - 1),
        1,
    );
    let m = compile_str(&good, "m.yaml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(m.nq(), 3);
    // A long cycle is still found and named.
    let cyc = good.replacen("  p0: 0.5\n", &format!("  p0: \"p{}\"\n", n - 1), 1);
    let msg = compile_err(&cyc);
    assert!(msg.contains("cycle"), "{}", &msg[..msg.len().min(300)]);
}

// ---- class 7: non-regular and oversized inputs

#[test]
fn non_regular_inputs_are_refused_before_reading() {
    let e = compound::load_model("/dev/zero").expect_err("device");
    assert!(e.to_string().contains("not a regular file"), "{e}");
    let e = compound::load_model(env!("CARGO_MANIFEST_DIR")).expect_err("directory");
    assert!(e.to_string().contains("directory"), "{e}");
    let e = compound::simulation::scenario::load_scenario("/dev/null").expect_err("device");
    assert!(e.to_string().contains("not a regular file"), "{e}");
}

#[cfg(unix)]
#[test]
fn a_fifo_does_not_block() {
    let dir = std::env::temp_dir().join(format!("compound_fifo_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let fifo = dir.join("m.yaml");
    let _ = std::fs::remove_file(&fifo);
    let ok = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success());
    if ok {
        let e = compound::load_model(&fifo).expect_err("fifo");
        assert!(e.to_string().contains("not a regular file"), "{e}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn oversized_inputs_are_refused() {
    use compound::description::input::MAX_INPUT_BYTES;
    let dir = std::env::temp_dir().join(format!("compound_big_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let big = dir.join("big.yaml");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(MAX_INPUT_BYTES + 1).unwrap(); // sparse: no disk used
    let e = compound::load_model(&big).expect_err("too large");
    assert!(e.to_string().contains("larger than the limit"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn non_utf8_input_is_refused() {
    let dir = std::env::temp_dir().join(format!("compound_utf_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("m.yaml");
    std::fs::write(&p, b"name: \xff\xfe\n").unwrap();
    let e = compound::load_model(&p).expect_err("not utf-8");
    assert!(e.to_string().contains("not UTF-8"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

// ---- scenarios (classes 4, 5, 6, 10) and the run directory

use compound::simulation::scenario::{load_scenario, run_flags, write_outputs, Scenario};
use std::path::{Path, PathBuf};

fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("compound_hard_{tag}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A planar 3R scenario with `extra` lines; written to `dir/s.yaml`.
fn scenario_file(dir: &Path, extra: &str) -> PathBuf {
    let model = model_path("planar_3r.yaml");
    let text = format!(
        "model: {}\nduration: 0.05\nformulation: input_space\nintegrator: {{method: rk4, dt: 1.0e-3}}\nrecord: {{dt: 0.01}}\n{extra}",
        model.display()
    );
    let p = dir.join("s.yaml");
    std::fs::write(&p, text).unwrap();
    p
}

fn scenario_err(dir: &Path, text: &str) -> String {
    let p = dir.join("bad.yaml");
    std::fs::write(&p, text).unwrap();
    match load_scenario(&p) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn run_names_must_be_plain_file_names() {
    let d = tmp("names");
    let good = std::fs::read_to_string(scenario_file(&d, "")).unwrap();
    for name in ["../x", "/tmp/abs", "\"\"", "a/b", ".hidden"] {
        let msg = scenario_err(&d, &format!("name: {name}\n{good}"));
        assert!(msg.contains("cannot name a run directory"), "{name}: {msg}");
        assert!(msg.contains("bad.yaml:1:"), "{name}: {msg}");
    }
    let scn = load_scenario(scenario_file(&d, "name: fine_name\n")).unwrap();
    assert_eq!(scn.name, "fine_name");
}

#[test]
fn recordings_and_steps_out_of_range_are_refused() {
    let d = tmp("ranges");
    let model = model_path("planar_3r.yaml");
    let head = format!("model: {}\nformulation: input_space\n", model.display());
    // a fixed step larger than the duration, with a matching recording interval
    let msg = scenario_err(
        &d,
        &format!(
            "{head}duration: 0.5\nintegrator: {{method: rk4, dt: 1.0}}\nrecord: {{dt: 1.0}}\n"
        ),
    );
    assert!(msg.contains("longer than the duration"), "{msg}");
    // 3 s every 1e-9 s: 3e9 samples
    let msg = scenario_err(
        &d,
        &format!(
            "{head}duration: 3\nintegrator: {{method: rk4, dt: 1.0e-9}}\nrecord: {{dt: 1.0e-9}}\n"
        ),
    );
    assert!(msg.contains("more than the limit"), "{msg}");
    let msg = scenario_err(
        &d,
        &format!(
            "{head}duration: 1\nintegrator: {{method: dopri54, rtol: 1.0e-300, atol: 1.0e-9}}\n"
        ),
    );
    assert!(msg.contains("rtol") && msg.contains("1e-14"), "{msg}");
    // a quoted dt in a plain-number field: no claim that expressions work there
    let msg = scenario_err(
        &d,
        &format!("{head}duration: 1\nintegrator: {{method: rk4, dt: \"1e-4\"}}\n"),
    );
    assert!(msg.contains("remove the quotes"), "{msg}");
}

#[test]
fn scenario_messages_do_not_advise_parameters() {
    let d = tmp("params");
    let model = model_path("planar_3r.yaml");
    let msg = scenario_err(
        &d,
        &format!(
            "model: {}\nduration: \"2*T\"\nintegrator: {{method: rk4, dt: 1.0e-3}}\n",
            model.display()
        ),
    );
    assert!(msg.contains("unknown parameter 'T'"), "{msg}");
    assert!(msg.contains("no parameters"), "{msg}");
    assert!(!msg.contains("`parameters:"), "{msg}");
}

#[test]
fn the_wrong_kind_of_file_is_named() {
    let msg = match load_scenario(model_path("planar_3r.yaml")) {
        Ok(_) => panic!("a model is not a scenario"),
        Err(e) => e.to_string(),
    };
    assert!(msg.contains("looks like a model file"), "{msg}");
    let scn = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenarios/loader_free_fall.yaml");
    let msg = compound::load_model(&scn)
        .expect_err("a scenario is not a model")
        .to_string();
    assert!(msg.contains("looks like a scenario file"), "{msg}");
}

fn short_run(dir: &Path) -> (Scenario, compound::simulation::scenario::Run) {
    let mut scn = load_scenario(scenario_file(dir, "")).unwrap();
    scn.convergence_check = false;
    let run = scn.run(&mut |_| {}).unwrap();
    (scn, run)
}

#[test]
fn reruns_replace_the_run_directory_whole() {
    let d = tmp("rerun");
    let (scn, run) = short_run(&d);
    let out = d.join("out").join("r");
    write_outputs(&scn, &run, &out).unwrap();
    // stale files of an earlier run, and a summary.json that is a symlink
    std::fs::write(out.join("metrics.json"), "stale").unwrap();
    let victim = d.join("victim.txt");
    std::fs::write(&victim, "keep me").unwrap();
    std::fs::remove_file(out.join("summary.json")).unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(&victim, out.join("summary.json")).unwrap();
    write_outputs(&scn, &run, &out).unwrap();
    assert!(!out.join("metrics.json").exists(), "stale file left behind");
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep me");
    assert!(!std::fs::symlink_metadata(out.join("summary.json"))
        .unwrap()
        .file_type()
        .is_symlink());
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 6, "0.05 s at 10 ms: 6 rows");
    // no staging directories left beside it
    let left: Vec<_> = std::fs::read_dir(d.join("out"))
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, vec![std::ffi::OsString::from("r")], "{left:?}");
    // a directory that is not a run directory is never replaced
    let other = d.join("precious");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::write(other.join("notes.txt"), "x").unwrap();
    let e = write_outputs(&scn, &run, &other).expect_err("not a run directory");
    assert!(e.to_string().contains("not a run directory"), "{e}");
    assert!(other.join("notes.txt").exists());
    // a symlinked target is refused
    #[cfg(unix)]
    {
        let link = d.join("link");
        std::os::unix::fs::symlink(&out, &link).unwrap();
        let e = write_outputs(&scn, &run, &link).expect_err("symlink");
        assert!(e.to_string().contains("symbolic link"), "{e}");
    }
}

#[test]
fn concurrent_runs_into_one_directory_do_not_mix() {
    let d = tmp("concurrent");
    let (scn, run) = short_run(&d);
    let out = d.join("same");
    std::thread::scope(|s| {
        for _ in 0..4 {
            s.spawn(|| write_outputs(&scn, &run, &out));
        }
    });
    let names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    let mut names = names;
    names.sort();
    assert_eq!(names, ["summary.json", "trajectory.csv"]);
    let left = std::fs::read_dir(&d).unwrap().count();
    assert_eq!(left, 2, "s.yaml and same/ only");
}

#[test]
fn garbage_runs_are_flagged() {
    let d = tmp("flags");
    let (scn, mut run) = short_run(&d);
    assert!(run_flags(&scn, &run).is_empty(), "a good run has no flags");
    run.trajectory.residual[3] = 2.0e4;
    let flags = run_flags(&scn, &run);
    assert!(
        flags
            .iter()
            .any(|f| f.what == "max_constraint_residual" && f.meaningless),
        "{flags:?}"
    );
    run.trajectory.residual[3] = 2.0e-3;
    let flags = run_flags(&scn, &run);
    assert!(
        flags
            .iter()
            .any(|f| f.what == "max_constraint_residual" && !f.meaningless),
        "{flags:?}"
    );
    // a convergence check that could not compare fails
    run.trajectory.residual[3] = 0.0;
    run.convergence = Some((scn.options.integrator, f64::INFINITY));
    let flags = run_flags(&scn, &run);
    assert!(
        flags
            .iter()
            .any(|f| f.what == "convergence" && f.meaningless),
        "{flags:?}"
    );
    let out = d.join("flagged");
    write_outputs(&scn, &run, &out).unwrap();
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["meaningless"], true);
    assert_eq!(s["convergence"]["compared"], false);
}

// ---- class 9, 10: misreads and messages

#[test]
fn unknown_yaml_tags_are_refused() {
    let src = text("planar_3r.yaml");
    let bad = src.replacen("L1: 0.5", "L1: !weird 0.5", 1);
    let msg = compile_err(&bad);
    assert!(msg.contains("unknown YAML tag '!weird'"), "{msg}");
    let line = src.lines().position(|l| l.contains("L1: 0.5")).unwrap() + 1;
    assert!(msg.contains(&format!("m.yaml:{line}:7")), "{msg}");
    // the standard tags stay accepted
    let ok = src.replacen("L1: 0.5", "L1: !!float 0.5", 1);
    assert_eq!(compile_str(&ok, "m.yaml").unwrap().nq(), 3);
}

#[test]
fn xacro_is_refused() {
    let urdf = r#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
<xacro:property name="l" value="1"/>
<link name="a"/></robot>"#;
    let e = compound::description::urdf::compile_urdf_str(urdf, "r.urdf", None).expect_err("xacro");
    assert!(e.to_string().contains("expand it with xacro"), "{e}");
    let urdf = "<robot name=\"r\"><link name=\"a\"><visual><origin xyz=\"${l} 0 0\"/></visual></link></robot>";
    let e = compound::description::urdf::compile_urdf_str(urdf, "r.urdf", None).expect_err("${}");
    assert!(e.to_string().contains("r.urdf:1:"), "{e}");
}

#[test]
fn long_lines_are_cut_in_messages() {
    let src = text("planar_3r.yaml");
    let long = format!("L1: \"{} + q\"", joined("1", 400, " + "));
    let bad = src.replacen("L1: 0.5", &long, 1);
    let msg = compile_err(&bad);
    assert!(msg.len() < 2000, "{} bytes:\n{msg}", msg.len());
    assert!(msg.contains('…'), "{msg}");
    let caret = msg.lines().find(|l| l.contains('^')).unwrap();
    let shown = msg.lines().find(|l| l.contains("| …")).unwrap();
    let at = caret.chars().position(|c| c == '^').unwrap();
    assert_eq!(shown.chars().nth(at), Some('q'), "{shown}\n{caret}");
}

#[test]
fn non_ascii_characters_are_printed_whole() {
    // A byte printed `as char` showed π (bytes CF 80) as 'Ï'; the whole character is
    // named, with the ASCII spelling to use, and the caret stays under it.
    let src = text("planar_3r.yaml");
    let bad = src.replacen("L1: 0.5", "L1: \"π/6\"", 1);
    assert_ne!(bad, src);
    let msg = compile_err(&bad);
    assert!(msg.contains("unexpected character 'π'"), "{msg}");
    assert!(msg.contains("write `pi`"), "{msg}");
    assert!(!msg.contains('Ï'), "{msg}");
    let e = Expr::parse("2π").unwrap_err();
    assert_eq!(e.offset, 1);
    assert!(
        e.message
            .contains("unexpected 'π' after a complete expression"),
        "{}",
        e.message
    );
    let e = Expr::parse("a − b").unwrap_err();
    assert!(
        e.message.contains("'−'") && e.message.contains("write `-`"),
        "{}",
        e.message
    );
}

#[test]
fn gravity_that_does_no_work_is_detected() {
    use compound::analysis::check::{gravity_does_no_work, initial_configuration};
    let no_work = |text: &str| {
        let m = compile_str(text, "m.yaml").unwrap();
        let (q0, _) = initial_configuration(&m).unwrap();
        gravity_does_no_work(&m, &q0)
    };
    let src = text("planar_3r.yaml");
    let g = "gravity: [0, -9.81, 0]";
    assert!(src.contains(g));
    // In its plane, across it (along the joint axes), and absent.
    assert!(!no_work(&src));
    assert!(no_work(&src.replacen(g, "gravity: [0, 0, -9.81]", 1)));
    assert!(no_work(&src.replacen(g, "gravity: [0, 0, 0]", 1)));
    // Slightly tilted out of the horizontal plane: gravity does work again.
    assert!(!no_work(&src.replacen(
        g,
        "gravity: [0, -1.0e-3, -9.81]",
        1
    )));
    // A pendulum hanging at rest (Q^A(q0) = 0, every first-order motion
    // horizontal) is not mistaken for one without weight, at 40 kg and at 40 t.
    for mass in ["40", "4.0e4"] {
        let pendulum = format!(
            "name: p\ngravity: [0, -9.81, 0]\nbodies:\n  - {{name: b, mass: {mass}, com: [1, 0, 0], inertia: {{izz: 1}}}}\njoints:\n  - {{name: j, type: revolute, parent: ground, child: b, axis: [0, 0, 1], coordinate: q, initial: \"-pi/2\"}}\ncoordinates: [q]\ninputs: [q]\n"
        );
        assert!(!no_work(&pendulum), "{pendulum}");
        assert!(no_work(&pendulum.replacen(
            "[0, -9.81, 0]",
            "[0, 0, 9.81]",
            1
        )));
    }
    // The shipped machines all do work against gravity.
    for name in [
        "material_loader.yaml",
        "excavator.yaml",
        "forestry_crane.yaml",
        "four_bar.yaml",
        "slider_crank.yaml",
        "spatial_loop.yaml",
    ] {
        assert!(!no_work(&text(name)), "{name}");
    }
}

#[test]
fn inertia_as_a_number_suggests_the_mapping() {
    let src = text("planar_3r.yaml");
    let bad = src.replacen(
        "inertia: {izz: \"m1*(L1^2 + 3*r_tube^2)/12\"}",
        "inertia: 40",
        1,
    );
    assert_ne!(bad, src);
    let msg = compile_err(&bad);
    assert!(msg.contains("{izz: 40}"), "{msg}");
}

// ---- scale

#[test]
fn a_thousand_body_chain_compiles_and_is_checked() {
    let n = 1000;
    let mut y = String::from("name: chain\ngravity: [0, -9.81, 0]\nbodies:\n");
    for i in 0..n {
        y.push_str(&format!(
            "  - {{name: b{i}, mass: 1, com: [0.05, 0, 0], inertia: {{ixx: 1e-3, iyy: 1e-3, izz: 1e-3}}, points: {{tip: [0.1, 0, 0]}}}}\n"
        ));
    }
    y.push_str("joints:\n");
    for i in 0..n {
        let parent = if i == 0 {
            "ground".to_string()
        } else {
            format!("b{}", i - 1)
        };
        let origin = if i == 0 {
            ""
        } else {
            ", origin: {xyz: [0.1, 0, 0]}"
        };
        y.push_str(&format!(
            "  - {{name: j{i}, type: revolute, parent: {parent}, child: b{i}{origin}, axis: [0, 0, 1], coordinate: q{i}, initial: 0.001}}\n"
        ));
    }
    y.push_str("inputs: [");
    y.push_str(
        &(0..n)
            .map(|i| format!("q{i}"))
            .collect::<Vec<_>>()
            .join(", "),
    );
    y.push_str(&format!(
        "]\noutputs:\n  - {{name: tip_x, point: {{body: b{}, point: tip}}, component: x}}\n",
        n - 1
    ));
    let m = compile_str(&y, "chain.yaml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((m.nq(), m.ny(), m.nz()), (n, n, 1));
    let (q0, _) = compound::analysis::check::initial_configuration(&m).unwrap();
    let r = compound::analysis::check::check_report(&m, &q0, false);
    let v = serde_json::to_value(&r).unwrap();
    assert_eq!(v["k"], n);
    // The tip of a nearly straight chain of 1000 links of 0.1 m: x = Σ 0.1 cos(0.001 i).
    let x: f64 = (1..=n).map(|i| 0.1 * (0.001 * i as f64).cos()).sum();
    let z0 = v["z0"].as_array().unwrap()[0].as_f64().unwrap();
    assert!((z0 - x).abs() < 1e-9, "{z0} vs {x}");
}

// ---- sweeps (hostile command lines)

#[test]
fn oversized_sweeps_are_refused_before_allocating() {
    use compound::simulation::sweep::{variant_count, Axis, MAX_VARIANTS};
    let g = |s: &str| Axis::grid(s).unwrap();
    assert_eq!(variant_count(&[g("a=0:1:3"), g("b=1,2")], 1).unwrap(), 6);
    // 100000^4 = 10^20 wraps a usize product; it is refused with the sizes.
    let huge: Vec<Axis> = (0..4).map(|i| g(&format!("k{i}=0:1:100000"))).collect();
    let msg = variant_count(&huge, 1).unwrap_err().to_string();
    assert!(msg.contains("100000 x 100000 x 100000 x 100000"), "{msg}");
    assert!(msg.contains(&MAX_VARIANTS.to_string()), "{msg}");
    let u = Axis::uniform("c=0:1").unwrap();
    let msg = variant_count(std::slice::from_ref(&u), usize::MAX)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("more than"), "{msg}");
    let msg = variant_count(&[u], 0).unwrap_err().to_string();
    assert!(msg.contains("--random"), "{msg}");
    // Numbers that are not finite name the flag they came from.
    for (s, flag) in [("a=nan:1", "--uniform"), ("a=0:inf", "--uniform")] {
        let msg = Axis::uniform(s).unwrap_err().to_string();
        assert!(
            msg.contains(flag) && msg.contains("not a finite number"),
            "{msg}"
        );
    }
    for s in ["a=0:nan:3", "a=1,inf", "a=0:1:0", "a=0:1:-1", "a=0:1:1e9"] {
        let msg = Axis::grid(s).unwrap_err().to_string();
        assert!(msg.contains("--grid"), "{s}: {msg}");
    }
}

#[test]
fn sweep_command_line_refuses_hostile_counts() {
    let scn = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/loader_free_fall.yaml"
    );
    let out = std::env::temp_dir().join(format!("compound_hostile_sweep_{}", std::process::id()));
    for args in [
        vec![
            "--grid",
            "model.a=0:1:100000",
            "--grid",
            "model.b=0:1:100000",
        ],
        vec!["--uniform", "model.a=0:1", "--random", "0"],
        vec![
            "--uniform",
            "model.a=0:1",
            "--random",
            "18446744073709551615",
        ],
        vec!["--jobs", "100000"],
        vec!["--set", "duration=nan"],
    ] {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_compound"))
            .arg("sweep")
            .arg(scn)
            .args(&args)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.starts_with("error"), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?}: wrote {}", out.display());
    }
}

#[test]
fn check_warns_when_gravity_does_no_work() {
    let d = tmp("gravity_cli");
    let src = text("planar_3r.yaml");
    let run = |name: &str, text: &str| {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_compound"))
            .arg("check")
            .arg(&p)
            .output()
            .unwrap();
        assert!(o.status.success());
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    assert!(!run("a.yaml", &src).contains("warning: gravity"));
    let across = src.replacen("gravity: [0, -9.81, 0]", "gravity: [0, 0, -9.81]", 1);
    let err = run("b.yaml", &across);
    assert!(err.contains("does no work on any motion"), "{err}");
    let none = src.replacen("gravity: [0, -9.81, 0]", "gravity: [0, 0, 0]", 1);
    let err = run("c.yaml", &none);
    assert!(err.contains("gravity is [0, 0, 0]"), "{err}");
}
