//! Hostile and degenerate input (issue 10): every case ends in a clear error (or a
//! result), never a hang, a stack overflow, an abort or unbounded memory. The
//! tests run on libtest's 2 MiB thread stacks, smaller than a CLI's main thread.

mod common;
use common::*;
use compound::compile_str;
use compound::description::expr::{Expr, MAX_EXPR_DEPTH, MAX_EXPR_NODES};

fn compile_err(text: &str) -> String {
    match compile_str(text, "m.yaml") {
        Ok(m) => panic!("expected an error, got a model with k = {}", m.nq()),
        Err(e) => e.to_string(),
    }
}

// ---- class 1: models without coordinates

#[test]
fn models_without_coordinates_are_refused() {
    let fixed_only = "name: f\nbodies:\n  - {name: b, mass: 1, inertia: {ixx: 1, iyy: 1, izz: 1}}\njoints:\n  - {name: j, type: fixed, parent: ground, child: b}\n";
    for text in ["", "name: x\n", "name: x\nbodies: []\n", fixed_only] {
        let msg = compile_err(text);
        assert!(msg.contains("k = 0"), "{text:?}: {msg}");
        assert!(msg.contains("m.yaml"), "{text:?}: {msg}");
    }
}

#[test]
fn urdf_without_moving_joints_is_refused() {
    let urdf = r#"<robot name="r"><link name="a"/><link name="b"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint></robot>"#;
    let e = compound::description::urdf::compile_urdf_str(urdf, "r.urdf", None)
        .expect_err("no coordinates");
    assert!(e.to_string().contains("k = 0"), "{e}");
}

// ---- class 2: no unbounded recursion

#[test]
fn deep_and_long_expressions_give_located_errors() {
    let nested = format!("{}1{}", "(".repeat(8000), ")".repeat(8000));
    let signs = format!("{}1", "-".repeat(15000));
    let plus = format!("{}1", "+".repeat(15000));
    let powers = vec!["2"; 5000].join("^");
    let sum = vec!["1"; 60000].join(" + ");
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
    let sum = vec!["1"; terms].join("+");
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
