//! One test per class of bad model input: each must give an error (never a panic)
//! whose message names the file, line and column or the element, and says what to do.

mod common;
use common::*;
use compound::compile_str;

/// Compile the loader text with one substitution; return the rendered error.
fn err_with(from: &str, to: &str) -> (String, compound::error::Diagnostic) {
    let src = text("material_loader.yaml");
    assert!(
        src.contains(from),
        "test setup: '{from}' not in the loader file"
    );
    let bad = src.replacen(from, to, 1);
    let e = compile_str(&bad, "loader.yaml").expect_err("the edit must be rejected");
    let d = e
        .diagnostic()
        .cloned()
        .unwrap_or_else(|| panic!("expected a located diagnostic, got {e}"));
    (e.to_string(), d)
}

fn line_of(from: &str) -> u64 {
    let src = text("material_loader.yaml");
    let off = src.find(from).unwrap();
    src[..off].matches('\n').count() as u64 + 1
}

#[test]
fn yaml_syntax_error_is_located() {
    let (msg, d) = err_with("bodies:\n", "bodies:\n  - name: [unclosed\n");
    assert!(d.pos.line > 0, "{msg}");
    assert!(msg.contains("loader.yaml:"), "{msg}");
}

#[test]
fn typo_in_field_name() {
    let (msg, d) = err_with("    mass: 20\n", "    mas: 20\n");
    assert!(
        msg.contains("unknown field") && msg.contains("mas"),
        "{msg}"
    );
    assert_eq!(d.pos.line, line_of("    mass: 20\n"), "{msg}");
    assert!(msg.contains("help:"), "{msg}");
}

#[test]
fn wrong_type() {
    let (msg, d) = err_with("    mass: 20\n", "    mass: [20, 1]\n");
    assert!(
        msg.contains("invalid type") || msg.contains("expected"),
        "{msg}"
    );
    assert_eq!(d.pos.line, line_of("    mass: 20\n"), "{msg}");
}

#[test]
fn duplicate_key() {
    let (msg, d) = err_with("    mass: 20\n", "    mass: 20\n    mass: 21\n");
    assert!(msg.to_lowercase().contains("duplicate"), "{msg}");
    assert!(d.pos.line >= line_of("    mass: 20\n"), "{msg}");
}

#[test]
fn unknown_body_with_suggestion() {
    let (msg, d) = err_with("parent: lift, child: boom", "parent: lfit, child: boom");
    assert!(
        msg.contains("unknown body 'lfit'") && msg.contains("did you mean 'lift'"),
        "{msg}"
    );
    assert_eq!(d.pos.line, line_of("parent: lift, child: boom"));
    assert!(d.pos.column > 1);
    assert!(msg.contains("joint 'boom_pivot'"), "{msg}");
}

#[test]
fn unknown_point_with_suggestion() {
    let (msg, _) = err_with("to: {body: boom, point: A3}", "to: {body: boom, point: A4}");
    assert!(
        msg.contains("has no point 'A4'") && msg.contains("did you mean 'A3'"),
        "{msg}"
    );
}

#[test]
fn unknown_coordinate_in_inputs() {
    let (msg, d) = err_with(
        "inputs: [q1, q2, q3, q5, q6]",
        "inputs: [q1, q2, q3, q5, q66]",
    );
    assert!(
        msg.contains("unknown coordinate 'q66'") && msg.contains("did you mean"),
        "{msg}"
    );
    assert_eq!(d.pos.line, line_of("inputs: [q1"));
    assert_eq!(d.pos.column, 26, "{msg}");
}

#[test]
fn duplicate_body_name() {
    let (msg, _) = err_with("  - name: lift\n", "  - name: carriage\n");
    assert!(msg.contains("duplicate body name"), "{msg}");
}

#[test]
fn joint_graph_not_a_tree() {
    // The bucket as the child of a second joint: a loop through joints.
    let (msg, _) = err_with(
        "  - {name: bucket_pivot, type: revolute, parent: stick, child: bucket,",
        "  - {name: extra, type: revolute, parent: slider, child: bucket, axis: [0, 0, 1], coordinate: q8}\n  - {name: bucket_pivot, type: revolute, parent: stick, child: bucket,",
    );
    assert!(
        msg.contains("already the child of joint") && msg.contains("tree"),
        "{msg}"
    );
    assert!(
        msg.contains("constraints"),
        "help should point to loop constraints: {msg}"
    );
}

#[test]
fn body_not_connected_to_ground() {
    let (msg, _) = err_with(
        "  - {name: carriage_slide, type: prismatic, parent: ground,",
        "  - {name: carriage_slide, type: prismatic, parent: lift,",
    );
    assert!(msg.contains("not connected to ground"), "{msg}");
}

#[test]
fn body_without_joint() {
    let (msg, _) = err_with(
        "bodies:\n",
        "bodies:\n  - {name: orphan, mass: 1, inertia: {izz: 1}}\n",
    );
    assert!(
        msg.contains("body 'orphan'") && msg.contains("not connected to ground"),
        "{msg}"
    );
}

#[test]
fn inconsistent_dof_count() {
    let (msg, _) = err_with("inputs: [q1, q2, q3, q5, q6]", "inputs: [q1, q2, q3, q5]");
    assert!(
        msg.contains("inconsistent degrees of freedom")
            && msg.contains("k = 7")
            && msg.contains("n = 4"),
        "{msg}"
    );
    assert!(msg.contains("help: add 1 input"), "{msg}");
}

#[test]
fn more_outputs_than_inputs() {
    let src = text("material_loader.yaml").replace(
        "  - {name: q7, coordinate: q7}\n",
        "  - {name: q7, coordinate: q7}\n  - {name: a, coordinate: q1}\n  - {name: b, coordinate: q2}\n  - {name: c, coordinate: q3}\n",
    );
    let e = compile_str(&src, "x.yaml").unwrap_err().to_string();
    assert!(e.contains("exceed n = 5 inputs"), "{e}");
}

#[test]
fn non_positive_mass() {
    let (msg, d) = err_with("    mass: 20\n", "    mass: -2\n");
    assert!(
        msg.contains("mass must be positive") && msg.contains("body 'carriage'"),
        "{msg}"
    );
    assert_eq!(d.pos.line, line_of("    mass: 20\n"));
}

#[test]
fn inertia_not_positive_definite() {
    let (msg, _) = err_with(
        "inertia: {izz: 2.0}",
        "inertia: {matrix: [[1, 2, 0], [2, 1, 0], [0, 0, 1]]}",
    );
    assert!(
        msg.contains("not positive definite") && msg.contains("body 'carriage'"),
        "{msg}"
    );
    let (msg, _) = err_with(
        "inertia: {izz: 2.0}",
        "inertia: {matrix: [[1, 2, 0], [0, 1, 0], [0, 0, 1]]}",
    );
    assert!(msg.contains("not symmetric"), "{msg}");
}

#[test]
fn bad_expression_with_position() {
    let (msg, d) = err_with(
        "L_CD: \"sqrt(0.8275^2 + 0.5^2)\"",
        "L_CD: \"sqrt(0.8275^2 + * 0.5^2)\"",
    );
    assert!(msg.contains("bad expression"), "{msg}");
    let line = line_of("L_CD:");
    assert_eq!(d.pos.line, line);
    // column of the offending '*': the quote is at column 9, the text starts at 10.
    let src_line = text("material_loader.yaml")
        .lines()
        .nth(line as usize - 1)
        .unwrap()
        .to_string();
    let star_col = src_line
        .replacen("0.5^2)", "* 0.5^2)", 1)
        .find('*')
        .unwrap() as u64
        + 1;
    assert_eq!(d.pos.column, star_col, "{msg}");
}

#[test]
fn unknown_parameter_with_suggestion() {
    let (msg, _) = err_with("length: L_CD}", "length: \"L_DC\"}");
    assert!(
        msg.contains("unknown parameter 'L_DC'") && msg.contains("did you mean 'L_CD'"),
        "{msg}"
    );
}

#[test]
fn parameter_cycle() {
    let (msg, _) = err_with(
        "  L3: 2.0 ",
        "  L3: \"s_D1D2 * 4 + L3b\"\n  L3b: \"L3 - 1\" ",
    );
    assert!(msg.contains("cycle"), "{msg}");
}

#[test]
fn nonfinite_expression() {
    let (msg, _) = err_with(
        "L_CD: \"sqrt(0.8275^2 + 0.5^2)\"",
        "L_CD: \"sqrt(0.8275^2 - 1)\"",
    );
    assert!(msg.contains("not a finite number"), "{msg}");
}

#[test]
fn bad_limits_and_axis() {
    let (msg, _) = err_with("limits: [-1.0, 1.0]", "limits: [1.0, -1.0]");
    assert!(msg.contains("not increasing"), "{msg}");
    let (msg, _) = err_with(
        "child: carriage, axis: [1, 0, 0]",
        "child: carriage, axis: [0, 0, 0]",
    );
    assert!(msg.contains("axis is zero"), "{msg}");
    let (msg, _) = err_with(
        "child: carriage, axis: [1, 0, 0]",
        "child: carriage, axis: [1, 0]",
    );
    assert!(msg.contains("needs 3 numbers"), "{msg}");
}

#[test]
fn unknown_enum_value() {
    let (msg, _) = err_with(
        "type: revolute, parent: lift",
        "type: revolut, parent: lift",
    );
    assert!(msg.contains("revolut"), "{msg}");
}

#[test]
fn missing_file_is_reported() {
    let e = compound::load_model("/nonexistent/model.yaml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("/nonexistent/model.yaml"), "{e}");
}

#[test]
fn random_corruptions_never_panic() {
    // Delete, duplicate or garble random spans of the loader file: compile must
    // return Ok or Err, never panic, and any model it accepts evaluates finitely.
    let src = text("material_loader.yaml");
    let bytes = src.as_bytes();
    let mut rng = Lcg(42);
    for _ in 0..300 {
        let a = (rng.next_f64() * bytes.len() as f64) as usize;
        let len = 1 + (rng.next_f64() * 12.0) as usize;
        let b = (a + len).min(bytes.len());
        let mut v = bytes.to_vec();
        match (rng.next_f64() * 3.0) as u32 {
            0 => {
                v.drain(a..b);
            }
            1 => {
                let chunk = v[a..b].to_vec();
                v.splice(a..a, chunk);
            }
            _ => {
                for x in &mut v[a..b] {
                    *x = b"x9:-[]{} \n"[(rng.next_f64() * 10.0) as usize];
                }
            }
        }
        let t = String::from_utf8_lossy(&v).into_owned();
        let r = std::panic::catch_unwind(|| compile_str(&t, "fuzz.yaml"));
        let r = r.unwrap_or_else(|_| panic!("panicked on:\n{t}"));
        if let Ok(m) = r {
            let mut d = compound::Data::new(&m);
            d.update_jacobians(&m, &m.q_guess);
            assert!(d.phi.iter().chain(d.s.iter()).all(|x| x.is_finite()));
        }
    }
}
