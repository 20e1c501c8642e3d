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
    // the flow sequence opened where a name (a string) is expected
    assert_eq!(
        (d.pos.line, d.pos.column),
        (line_of("bodies:\n") + 1, 11),
        "{msg}"
    );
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
        msg.contains("invalid type: sequence, expected a number"),
        "{msg}"
    );
    assert_eq!(
        (d.pos.line, d.pos.column),
        (line_of("    mass: 20\n"), 5),
        "{msg}"
    );
}

#[test]
fn duplicate_key() {
    let (msg, d) = err_with("    mass: 20\n", "    mass: 20\n    mass: 21\n");
    assert!(msg.to_lowercase().contains("duplicate"), "{msg}");
    // the second occurrence, on the inserted line below the first
    assert_eq!(
        (d.pos.line, d.pos.column),
        (line_of("    mass: 20\n") + 1, 5),
        "{msg}"
    );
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

/// The column (1-based) of the last occurrence of `needle` in line `line` of `text`.
fn col_in(text: &str, line: u64, needle: &str) -> u64 {
    let l = text.lines().nth(line as usize - 1).unwrap();
    l.rfind(needle)
        .unwrap_or_else(|| panic!("'{needle}' not in '{l}'")) as u64
        + 1
}

/// Compile the loader with `from` replaced by `to`; the error, and the edited text.
fn err_text(from: &str, to: &str) -> (String, compound::error::Diagnostic, String) {
    let bad = text("material_loader.yaml").replacen(from, to, 1);
    let (msg, d) = err_with(from, to);
    (msg, d, bad)
}

const BAR_CD: &str = "  - {name: bar_CD, type: distance, a: {body: slider, point: C}, b: {body: bucket, point: D2}, length: L_CD}";

#[test]
fn unknown_parameter_suggests_any_declared_parameter() {
    // `Ax` is resolved first (sorted order), before `L_CD`: the suggestion must
    // still find it, and the help must not repeat the message.
    let (msg, d, bad) = err_text("  L3: 2.0 ", "  Ax: \"2 * L_DC\"\n  L3: 2.0 ");
    assert!(
        msg.contains("parameter 'Ax'") && msg.contains("unknown parameter 'L_DC'"),
        "{msg}"
    );
    assert_eq!(d.help.as_deref(), Some("did you mean 'L_CD'?"), "{msg}");
    assert!(!d.message.contains("define it"), "{msg}");
    let line = line_of("  L3: 2.0 ");
    assert_eq!(d.pos.line, line, "{msg}");
    assert_eq!(d.pos.column, col_in(&bad, line, "L_DC"), "{msg}");

    // No close name: the help lists the declared parameters instead of repeating.
    let (msg, d) = err_with("length: L_CD}", "length: \"zzz_q\"}");
    let help = d.help.clone().unwrap_or_default();
    assert!(msg.contains("unknown parameter 'zzz_q'"), "{msg}");
    assert!(
        help.contains("under `parameters:`") && help.contains("L_CD") && help.contains("s_A2A3"),
        "{msg}"
    );
    assert!(!d.message.contains("parameters:"), "{msg}");
    assert_eq!(d.pos.line, line_of(BAR_CD), "{msg}");
}

#[test]
fn parameter_cycle_names_only_the_cycle() {
    let (msg, d) = err_with(
        "  L3: 2.0 ",
        "  Ax: \"a + 1\"\n  a: \"d / 2\"\n  d: \"3 * a\"\n  L3: 2.0 ",
    );
    assert!(
        msg.contains("in a cycle: a -> d -> a") && !msg.contains("Ax ->"),
        "{msg}"
    );
    assert_eq!(d.pos.line, line_of("  L3: 2.0 ") + 1, "{msg}");
    assert!(
        msg.contains("help: define one of them by a number"),
        "{msg}"
    );
}

#[test]
fn parameter_name_must_be_an_identifier() {
    for (name, fix) in [("w-1", "w_1"), ("2w", "_2w"), ("d.x", "d_x")] {
        let (msg, d) = err_with("  L3: 2.0 ", &format!("  {name}: 0.5\n  L3: 2.0 "));
        assert!(
            msg.contains(&format!("parameter '{name}'")) && msg.contains("must be an identifier"),
            "{msg}"
        );
        assert!(msg.contains(&format!("'{fix}'")), "{msg}");
        assert_eq!(d.pos.line, line_of("  L3: 2.0 "), "{msg}");
        assert_eq!(d.pos.column, 3, "{msg}");
    }
}

#[test]
fn constraint_fields_that_do_not_apply_are_rejected() {
    let line = line_of(BAR_CD);
    let distance =
        |extra: &str| BAR_CD.replace("length: L_CD}", &format!("length: L_CD, {extra}}}"));
    let coincident = "  - {name: bar_CD, type: coincident, a: {body: slider, point: C}, b: {body: bucket, point: D2}, planar: true";
    let mimic = "  - {name: bar_CD, type: mimic, coordinate: q7, leader: q4";
    // (edit, field, type, the text the caret must start at: the field's value, or
    // `type` for `planar`, which carries no position)
    let cases: Vec<(String, &str, &str, &str)> = vec![
        (distance("normal: z"), "normal", "distance", "z}"),
        (distance("planar: true"), "planar", "distance", "distance"),
        (distance("ratio: 2"), "ratio", "distance", "2}"),
        (distance("leader: q4"), "leader", "distance", "q4}"),
        (
            format!("{coincident}, length: 1}}"),
            "length",
            "coincident",
            "1}",
        ),
        (
            format!("{coincident}, offset: 1}}"),
            "offset",
            "coincident",
            "1}",
        ),
        (
            format!("{mimic}, planar: true}}"),
            "planar",
            "mimic",
            "mimic",
        ),
        (format!("{mimic}, normal: x}}"), "normal", "mimic", "x}"),
        (
            format!("{mimic}, a: {{body: slider, point: C}}}}"),
            "a",
            "mimic",
            "slider",
        ),
        (format!("{mimic}, length: 2}}"), "length", "mimic", "2}"),
    ];
    for (edit, field, kind, at) in cases {
        let (msg, d, bad) = err_text(BAR_CD, &edit);
        assert!(
            msg.contains(&format!(
                "constraint 'bar_CD': field `{field}` does not apply to a {kind} constraint"
            )),
            "{edit}: {msg}"
        );
        assert!(msg.contains(&format!("help: remove `{field}`")), "{msg}");
        assert_eq!(d.pos.line, line, "{msg}");
        assert_eq!(d.pos.column, col_in(&bad, line, at), "{edit}: {msg}");
    }
    // `normal` without `planar: true` says how to fix it.
    let (msg, _) = err_with(
        BAR_CD,
        "  - {name: bar_CD, type: coincident, a: {body: slider, point: C}, b: {body: bucket, point: D2}, normal: x}",
    );
    assert!(
        msg.contains("`normal` needs `planar: true`") && msg.contains("help: add `planar: true`"),
        "{msg}"
    );
}

#[test]
fn geometry_fields_that_do_not_belong_to_the_shape_are_rejected() {
    let shape = "      - {shape: box, size: [0.25, 0.25, depth]}";
    let line = line_of(shape);
    // (shape, field, kind, the text the caret must start at: the field's value)
    let cases = [
        ("{shape: sphere, radius: 0.1, size: [0.25, 0.25, depth]}", "size", "sphere", "[0.25"),
        ("{shape: sphere, radius: 0.1, length: 0.3}", "length", "sphere", "0.3"),
        ("{shape: sphere, radius: 0.1, from: [0, 0, 0]}", "from", "sphere", "["),
        ("{shape: sphere, radius: 0.1, to: [0, 0, 0]}", "to", "sphere", "["),
        ("{shape: box, size: [0.25, 0.25, depth], radius: 0.1}", "radius", "box", "0.1"),
        ("{shape: cylinder, radius: 0.1, length: 0.2, size: [1, 1, 1]}", "size", "cylinder", "[1"),
        ("{shape: capsule, from: [0, 0, 0], to: [1, 0, 0], radius: 0.1, length: 1}", "length", "capsule", "1}"),
        ("{shape: capsule, from: [0, 0, 0], to: [1, 0, 0], radius: 0.1, origin: {xyz: [0, 0, 1]}}", "origin", "capsule", "[0, 0, 1]"),
    ];
    for (g, field, kind, at) in cases {
        let (msg, d, bad) = err_text(shape, &format!("      - {g}"));
        assert!(
            msg.contains(&format!(
                "body 'lift': field `{field}` does not apply to a {kind}"
            )),
            "{g}: {msg}"
        );
        assert!(msg.contains("help: "), "{msg}");
        assert_eq!(d.pos.line, line, "{msg}");
        assert_eq!(d.pos.column, col_in(&bad, line, at), "{g}: {msg}");
    }
}

#[test]
fn inertia_triangle_inequality() {
    let line = line_of("inertia: {izz: 2.0}");
    for form in [
        "{principal: [1, 1, 3]}",
        "{ixx: 3, iyy: 1, izz: 1}",
        "{matrix: [[1, 0, 0], [0, 3, 0], [0, 0, 1]]}",
    ] {
        let (msg, d) = err_with("inertia: {izz: 2.0}", &format!("inertia: {form}"));
        assert!(
            msg.contains("body 'carriage'")
                && msg.contains("triangle inequality")
                && msg.contains("1.000000e0, 1.000000e0, 3.000000e0"),
            "{form}: {msg}"
        );
        assert!(msg.contains("help: no rigid body"), "{msg}");
        assert_eq!(d.pos.line, line, "{msg}");
    }
    // Equality (a flat plate) and the planar `izz` shorthand are accepted.
    for ok in ["inertia: {principal: [1, 2, 3]}", "inertia: {izz: 2.0}"] {
        let src = text("material_loader.yaml").replacen("inertia: {izz: 2.0}", ok, 1);
        compile_str(&src, "x.yaml").unwrap_or_else(|e| panic!("{ok}: {e}"));
    }
}

#[test]
fn duplicate_constraint_name() {
    let (msg, d) = err_with(
        BAR_CD,
        &format!("{BAR_CD}\n  - {{name: bar_CD, type: mimic, coordinate: q7, leader: q4}}"),
    );
    assert!(
        msg.contains(&format!(
            "duplicate constraint name 'bar_CD' (first used at line {})",
            line_of(BAR_CD)
        )),
        "{msg}"
    );
    assert_eq!(d.pos.line, line_of(BAR_CD) + 1, "{msg}");
    assert_eq!(d.pos.column, 12, "{msg}");
    assert!(
        msg.contains("help: give every constraint a distinct `name:`"),
        "{msg}"
    );
}

#[test]
fn actuator_lengths_must_be_positive() {
    let act = "limits: [1.5, 2.9]}";
    let line = line_of(act);
    for lo in ["0", "-1.5"] {
        let (msg, d, bad) = err_text(act, &format!("limits: [{lo}, 2.9]}}"));
        assert!(
            msg.contains("actuator 'lift_cylinder': the lower length limit must be positive"),
            "{msg}"
        );
        assert_eq!(d.pos.line, line, "{msg}");
        assert_eq!(
            d.pos.column,
            col_in(&bad, line, &format!("[{lo},")) + 1,
            "{msg}"
        );
    }
    let (msg, d, bad) = err_text(act, "limits: [1.5, 2.9], initial: -2}");
    assert!(
        msg.contains("actuator 'lift_cylinder': the initial length must be positive, got -2"),
        "{msg}"
    );
    assert_eq!(d.pos.line, line, "{msg}");
    assert_eq!(d.pos.column, col_in(&bad, line, "-2"), "{msg}");
    let (msg, d) = err_with("q3: \"sqrt(5)\"", "q3: \"-sqrt(5)\"");
    assert!(
        msg.contains(
            "coordinate 'q3' is the length of actuator 'lift_cylinder' and must be positive"
        ),
        "{msg}"
    );
    assert_eq!(d.pos.line, line_of("q3: \"sqrt(5)\""), "{msg}");
}

#[test]
fn dimension_errors_are_located_without_inputs_or_named_outputs() {
    // `inputs: []`: the key itself.
    let (msg, d) = err_with("inputs: [q1, q2, q3, q5, q6]", "inputs: []");
    assert!(
        msg.contains("inconsistent degrees of freedom") && msg.contains("n = 0"),
        "{msg}"
    );
    assert_eq!(
        (d.pos.line, d.pos.column),
        (line_of("inputs: [q1"), 1),
        "{msg}"
    );
    assert!(
        msg.contains("help: list the 5 actuated coordinate(s) under `inputs: [..]`"),
        "{msg}"
    );
    assert!(msg.contains("loader.yaml:"), "{msg}");
    // No `inputs:` at all: the first joint with a coordinate.
    let (msg, d) = err_with("inputs: [q1, q2, q3, q5, q6]\n", "");
    assert!(msg.contains("inconsistent degrees of freedom"), "{msg}");
    assert_eq!(d.pos.line, line_of("  - {name: carriage_slide"), "{msg}");
    // m > n with an unnamed rotation first: the rotation's body.
    let outs = "  - {name: x_B2, point: {body: stick, point: B2}, component: x}";
    let (msg, d, bad) = err_text(
        outs,
        &format!("  - {{rotation: {{body: boom}}}}\n  - {{name: a, coordinate: q1}}\n  - {{name: b, coordinate: q2}}\n  - {{name: c, coordinate: q3}}\n{outs}"),
    );
    assert!(msg.contains("outputs exceed n = 5 inputs"), "{msg}");
    assert!(
        msg.contains("help: remove 2 output(s) or add input(s)"),
        "{msg}"
    );
    let line = line_of(outs);
    assert_eq!(d.pos.line, line, "{msg}");
    assert_eq!(d.pos.column, col_in(&bad, line, "boom"), "{msg}");
}

/// Write `text` to a fresh temporary model file.
fn temp_model(tag: &str, text: &str) -> std::path::PathBuf {
    let p = std::env::temp_dir().join(format!("compound_{tag}_{}.yaml", std::process::id()));
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn cli_closed_stdout_is_not_a_panic() {
    use std::process::{Command, Stdio};
    for args in [
        vec!["check", "--json"],
        vec!["check"],
        vec!["fk", "--y", "0,2,2.2,0.5,1.2"],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_compound"))
            .args(&args)
            .arg(model_path("material_loader.yaml"))
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take()); // the reader goes away, like `| head -0`
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(out.status.success(), "{args:?}: {:?} {err}", out.status);
    }
}

#[test]
fn cli_check_says_assembled_only_when_q_changed() {
    use std::process::Command;
    let run = |tag: &str, text: &str| -> String {
        let p = temp_model(tag, text);
        let out = Command::new(env!("CARGO_BIN_EXE_compound"))
            .arg("check")
            .arg(&p)
            .output()
            .unwrap();
        let _ = std::fs::remove_file(&p);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    let src = text("material_loader.yaml");
    // Complete and exact: no assembly.
    assert!(!run("complete", &src).contains("passive ones assembled"));
    // q7 left out, but its guess 0 already satisfies Φ: assembly runs, nothing moves.
    let partial = src.replacen(", q7: 0}", "}", 1);
    assert!(!run("partial", &partial).contains("passive ones assembled"));
    // A wrong passive guess: assembly moves it.
    let moved = src.replacen("q7: 0}", "q7: 0.1}", 1);
    assert!(run("moved", &moved).contains("passive ones assembled"));
}
