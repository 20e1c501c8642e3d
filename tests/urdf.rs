//! URDF import: the loader in URDF equals the YAML loader; the 7-axis arm's mass
//! matrix and Jacobians against an independent evaluation; located errors.

mod common;
use common::*;
use compound::description::urdf::compile_urdf_str;
use compound::dynamics::Dynamics;
use compound::model::Constraint;
use compound::{Data, Model};
use nalgebra::{DMatrix, Matrix3, Rotation3, Unit, Vector3};

fn load_urdf(name: &str) -> Model {
    compound::description::urdf::load_urdf(model_path(name))
        .unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn max_abs(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    assert_eq!(a.shape(), b.shape());
    (a - b).abs().max()
}

#[test]
fn loader_urdf_is_the_yaml_loader() {
    let y = load("material_loader.yaml");
    let u = load_urdf("material_loader.urdf");
    assert_eq!(
        (u.nq(), u.ny(), u.nz(), u.nc(), u.nv()),
        (y.nq(), y.ny(), y.nz(), y.nc(), y.nv())
    );
    assert_eq!((u.nq(), u.ny(), u.nz()), (7, 5, 3));
    assert_eq!(u.coordinate_names(), y.coordinate_names());
    assert_eq!(u.inputs, y.inputs);
    let names = |m: &Model| m.outputs.iter().map(|o| o.name.clone()).collect::<Vec<_>>();
    assert_eq!(names(&u), names(&y));
    assert_eq!(u.gravity, y.gravity);
    assert_eq!(u.q_guess, y.q_guess);
    assert_eq!(u.initial, y.initial);
    assert_eq!(u.proximity, y.proximity);
    assert_eq!(u.name, "material_loader");
    for (cu, cy) in u.coordinates.iter().zip(&y.coordinates) {
        assert_eq!(cu.limits, cy.limits, "{}", cu.name);
        assert_eq!(cu.is_input, cy.is_input, "{}", cu.name);
    }
    let blocks = |m: &Model| {
        m.constraints
            .iter()
            .map(|c| (c.name.clone(), c.row, c.constraint.rows()))
            .collect::<Vec<_>>()
    };
    assert_eq!(blocks(&u), blocks(&y));
    // Bodies: same names, masses, centres of mass, inertias, and the same geometry
    // (to rounding: the capsules are placed by a quarter turn in the URDF).
    assert_same_bodies(&u, &y, 1e-15, "loader");
    // Phi, r, s, their Jacobians and M at 20 random configurations.
    let (mut du, mut dy) = (Data::new(&u), Data::new(&y));
    let (mut mu, mut my) = (Dynamics::new(&u), Dynamics::new(&y));
    let mut rng = Lcg(20260706);
    let lo = [-1.0, 1.0, 1.5, -1.2, 0.2, 0.8, -1.0];
    let hi = [1.0, 3.0, 2.9, 1.2, 1.5, 1.45, 1.0];
    for _ in 0..20 {
        let q: Vec<f64> = (0..7).map(|i| rng.range(lo[i], hi[i])).collect();
        let qd = rng.vec(7, 1.0);
        mu.update(&u, &mut du, &q, &qd);
        my.update(&y, &mut dy, &q, &qd);
        assert!((&du.phi - &dy.phi).amax() <= 1e-12);
        assert!((&du.r - &dy.r).amax() <= 1e-12);
        assert!((&du.s - &dy.s).amax() <= 1e-12);
        assert!(max_abs(&du.phi_q, &dy.phi_q) <= 1e-12);
        assert!(max_abs(&du.r_q, &dy.r_q) <= 1e-12);
        assert!(max_abs(&du.s_q, &dy.s_q) <= 1e-12);
        assert!(max_abs(&mu.m, &my.m) <= 1e-12, "M differs at {q:?}");
        assert!((&mu.velocity_product - &my.velocity_product).amax() <= 1e-12);
        assert!((&mu.qa - &my.qa).amax() <= 1e-12);
    }
}

#[test]
fn load_model_reads_urdf() {
    // Through compile::load_model, as `compound check` does.
    let m = compound::load_model(model_path("material_loader.urdf")).unwrap();
    assert_eq!((m.nq(), m.ny(), m.nz()), (7, 5, 3));
    let report = compound::analysis::check::check_report(&m, &m.q_guess, false);
    assert!(report.constraint_residual < 1e-12);
}

// ---------------------------------------------------------------------------
// arm7 against an independent evaluation

/// One joint of the independent model, read straight from the XML.
struct TJoint {
    kind: String,
    parent: String,
    child: String,
    xyz: Vector3<f64>,
    rot: Rotation3<f64>,
    axis: Vector3<f64>,
}

struct TLink {
    name: String,
    mass: f64,
    com: Vector3<f64>,
    inertia: Matrix3<f64>, // link frame
}

fn floats(s: Option<&str>, default: [f64; 3]) -> Vector3<f64> {
    match s {
        None => Vector3::from(default),
        Some(s) => {
            let v: Vec<f64> = s.split_whitespace().map(|t| t.parse().unwrap()).collect();
            Vector3::new(v[0], v[1], v[2])
        }
    }
}

fn origin_of(n: roxmltree::Node) -> (Vector3<f64>, Rotation3<f64>) {
    match n.children().find(|c| c.has_tag_name("origin")) {
        None => (Vector3::zeros(), Rotation3::identity()),
        Some(o) => {
            let r = floats(o.attribute("rpy"), [0.0; 3]);
            // nalgebra: roll about x, then pitch about y, then yaw about z (fixed axes).
            (
                floats(o.attribute("xyz"), [0.0; 3]),
                Rotation3::from_euler_angles(r.x, r.y, r.z),
            )
        }
    }
}

fn read_arm(text: &str) -> (Vec<TLink>, Vec<TJoint>, Vector3<f64>) {
    let doc = roxmltree::Document::parse(text).unwrap();
    let root = doc.root_element();
    let mut links = Vec::new();
    let mut tcp = Vector3::zeros();
    for l in root.children().filter(|c| c.has_tag_name("link")) {
        let name = l.attribute("name").unwrap().to_string();
        for p in l.children().filter(|c| c.tag_name().name() == "point") {
            tcp = floats(p.attribute("xyz"), [0.0; 3]);
        }
        let Some(i) = l.children().find(|c| c.has_tag_name("inertial")) else {
            continue;
        };
        let (com, r) = origin_of(i);
        let mass: f64 = i
            .children()
            .find(|c| c.has_tag_name("mass"))
            .unwrap()
            .attribute("value")
            .unwrap()
            .parse()
            .unwrap();
        let it = i.children().find(|c| c.has_tag_name("inertia")).unwrap();
        let g = |k: &str| -> f64 { it.attribute(k).unwrap().parse().unwrap() };
        let i_c = Matrix3::new(
            g("ixx"),
            g("ixy"),
            g("ixz"),
            g("ixy"),
            g("iyy"),
            g("iyz"),
            g("ixz"),
            g("iyz"),
            g("izz"),
        );
        let rm = r.matrix();
        links.push(TLink {
            name,
            mass,
            com,
            inertia: rm * i_c * rm.transpose(),
        });
    }
    let mut joints = Vec::new();
    for j in root.children().filter(|c| c.has_tag_name("joint")) {
        let (xyz, rot) = origin_of(j);
        let child_of = |tag: &str| {
            j.children()
                .find(|c| c.has_tag_name(tag))
                .unwrap()
                .attribute("link")
                .unwrap()
                .to_string()
        };
        let axis = j
            .children()
            .find(|c| c.has_tag_name("axis"))
            .map(|a| floats(a.attribute("xyz"), [1.0, 0.0, 0.0]))
            .unwrap_or(Vector3::x());
        joints.push(TJoint {
            kind: j.attribute("type").unwrap().to_string(),
            parent: child_of("parent"),
            child: child_of("child"),
            xyz,
            rot,
            axis: axis.normalize(),
        });
    }
    (links, joints, tcp)
}

/// Forward kinematics of the serial chain: world pose of each link, and per
/// revolute joint its world axis z_i and origin o_i (in chain order).
#[allow(clippy::type_complexity)]
fn chain_fk(
    joints: &[TJoint],
    q: &[f64],
) -> (
    Vec<(String, Rotation3<f64>, Vector3<f64>)>,
    Vec<(Vector3<f64>, Vector3<f64>)>,
) {
    let mut frames = vec![("world".to_string(), Rotation3::identity(), Vector3::zeros())];
    let mut axes = Vec::new();
    let mut qi = 0;
    // The file lists the joints from the base outwards.
    for j in joints {
        let (_, rp, pp) = frames.iter().find(|f| f.0 == j.parent).unwrap().clone();
        let rj = rp * j.rot;
        let oj = pp + rp * j.xyz;
        let motion = if j.kind == "fixed" {
            Rotation3::identity()
        } else {
            let z = rj * j.axis;
            axes.push((z, oj));
            let r = Rotation3::from_axis_angle(&Unit::new_normalize(j.axis), q[qi]);
            qi += 1;
            r
        };
        frames.push((j.child.clone(), rj * motion, oj));
    }
    (frames, axes)
}

#[test]
fn arm7_mass_matrix_and_jacobians_from_an_independent_evaluation() {
    let model = load_urdf("arm7.urdf");
    assert_eq!(
        (model.nq(), model.ny(), model.nz(), model.nc()),
        (7, 7, 3, 0)
    );
    assert_eq!(
        model.coordinate_names(),
        (1..=7).map(|i| format!("joint{i}")).collect::<Vec<_>>()
    );
    // The massless flange is merged into link7 (its sphere and its point tcp).
    assert!(model.body("flange").is_none());
    let l7 = model.body("link7").unwrap();
    assert_eq!(model.bodies[l7.0].shapes.len(), 2);
    assert!(model.point(l7, "tcp").is_some());
    // Off-diagonal inertia terms are present.
    let l3 = model.body("link3").unwrap();
    assert!(model.bodies[l3.0].inertia[0][1].abs() > 1e-4);

    let (links, joints, tcp_local) = read_arm(&text("arm7.urdf"));
    let mut data = Data::new(&model);
    let mut dyns = Dynamics::new(&model);
    let mut rng = Lcg(77);
    for trial in 0..20 {
        let q: Vec<f64> = (0..7).map(|_| rng.range(-2.0, 2.0)).collect();
        dyns.update(&model, &mut data, &q, &[0.0; 7]);
        let (frames, axes) = chain_fk(&joints, &q);
        assert_eq!(axes.len(), 7);
        let frame = |name: &str| frames.iter().find(|f| f.0 == name).unwrap().clone();
        // M = Σ m Jvᵀ Jv + Jωᵀ I_w Jω with geometric Jacobians.
        let mut m = DMatrix::<f64>::zeros(7, 7);
        for l in &links {
            if l.name == "link0" {
                continue; // fixed to the world
            }
            let (_, r, p) = frame(&l.name);
            let c = p + r * l.com;
            let iw = r.matrix() * l.inertia * r.matrix().transpose();
            // joints i that move link l: those before it in the chain.
            let depth: usize = l.name.trim_start_matches("link").parse().unwrap();
            let mut jv = DMatrix::<f64>::zeros(3, 7);
            let mut jw = DMatrix::<f64>::zeros(3, 7);
            for (i, (z, o)) in axes.iter().enumerate().take(depth) {
                let v = z.cross(&(c - o));
                for a in 0..3 {
                    jv[(a, i)] = v[a];
                    jw[(a, i)] = z[a];
                }
            }
            let iwd = DMatrix::from_fn(3, 3, |i, j| iw[(i, j)]);
            m += l.mass * jv.transpose() * &jv + jw.transpose() * iwd * &jw;
        }
        let err = max_abs(&dyns.m, &m);
        assert!(err <= 1e-10, "trial {trial}: |M - M_ref| = {err:e}");
        // End-effector (tcp) Jacobian: z_i × (p − o_i); the tcp is on the flange.
        let (_, rf, pf) = frame("flange");
        let p = pf + rf * tcp_local;
        for (row, a) in (0..3).enumerate() {
            assert!((data.s[row] - p[a]).abs() < 1e-12, "tcp position");
        }
        for (i, (z, o)) in axes.iter().enumerate() {
            let v = z.cross(&(p - o));
            for a in 0..3 {
                let e = (data.s_q[(a, i)] - v[a]).abs();
                assert!(e <= 1e-10, "trial {trial}: s_q[{a},{i}] off by {e:e}");
                // angular velocity Jacobian of the last link: z_i
                let w = data.jw_body(l7.0)[(a, i)];
                assert!((w - z[a]).abs() <= 1e-10, "jw[{a},{i}]");
            }
        }
    }
}

#[test]
fn plain_urdf_defaults_and_mimic() {
    // No extension elements: every joint is an input, except the mimic follower,
    // which becomes a mimic constraint.
    let urdf = r#"<robot name="gripper">
  <link name="base"/>
  <link name="a"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01"/></inertial></link>
  <link name="b"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01"/></inertial></link>
  <link name="c"><inertial><mass value="0.5"/><inertia ixx="0.01" iyy="0.01" izz="0.01"/></inertial></link>
  <joint name="slide" type="prismatic"><parent link="base"/><child link="a"/><axis xyz="1 0 0"/><limit lower="-0.1" upper="0.1" effort="1" velocity="1"/></joint>
  <joint name="finger1" type="continuous"><parent link="a"/><child link="b"/><origin xyz="0 0.1 0" quat_xyzw="0 0 0.7071067811865476 0.7071067811865476"/></joint>
  <joint name="finger2" type="revolute"><parent link="a"/><child link="c"/><origin xyz="0 -0.1 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="finger1" multiplier="-1" offset="0.1"/></joint>
</robot>"#;
    let m = compile_urdf_str(urdf, "gripper.urdf", None).unwrap();
    assert_eq!(m.coordinate_names(), vec!["slide", "finger1", "finger2"]);
    assert_eq!((m.nq(), m.ny(), m.nc()), (3, 2, 1));
    assert_eq!(m.coordinates[0].limits, Some((-0.1, 0.1)));
    assert_eq!(m.coordinates[1].limits, None); // continuous
    let Constraint::Mimic { ratio, offset, .. } = m.constraints[0].constraint else {
        panic!("expected a mimic constraint");
    };
    assert_eq!((ratio, offset), (-1.0, 0.1));
    let mut d = Data::new(&m);
    d.update_values(&m, &[0.0, 0.3, -0.2]);
    assert!((d.phi[0] - (-0.2 + 0.3 - 0.1)).abs() < 1e-15);
    // quat_xyzw: a quarter turn about z; the default axis is x.
    let b = m.body("b").unwrap();
    let j = &m.joints[m.bodies[b.0].parent_joint.unwrap().0];
    assert!((j.origin.rot[1][0] - 1.0).abs() < 1e-12 && j.origin.rot[0][0].abs() < 1e-12);
    assert_eq!(
        j.kind,
        compound::model::JointKind::Revolute {
            axis: [1.0, 0.0, 0.0]
        }
    );
}

// ---------------------------------------------------------------------------
// Errors: file, line, column, and what to do.

fn urdf_err(from: &str, to: &str) -> (String, compound::error::Diagnostic, String) {
    urdf_rejected("material_loader.urdf", "loader.urdf", from, to)
}

#[test]
fn xml_syntax_error_is_located() {
    let (msg, d, bad) = urdf_err("<link name=\"lift\">", "<link name=\"lift>");
    assert!(msg.contains("invalid XML"), "{msg}");
    assert!(msg.contains("loader.urdf:"), "{msg}");
    // The attribute value runs on until the parser meets the next '<' (the start of the
    // following tag), where it reports the missing quote.
    let after = bad.find("<link name=\"lift>").unwrap() + "<link name=\"lift>".len();
    let next_tag = &bad[after + bad[after..].find('<').unwrap()..];
    let expected = line_col(&bad, next_tag);
    assert_eq!((d.pos.line, d.pos.column), expected, "{msg}");
    assert_eq!(expected.0, line_col(&bad, "<link name=\"lift>").0 + 1);
    assert!(msg.contains("help:"), "{msg}");
}

#[test]
fn unknown_link_in_joint() {
    let (msg, d, bad) = urdf_err("<parent link=\"lift\"/>", "<parent link=\"lfit\"/>");
    assert!(msg.contains("unknown link 'lfit'"), "{msg}");
    assert!(msg.contains("did you mean 'lift'"), "{msg}");
    assert!(msg.contains("joint 'boom_pivot'"), "{msg}");
    assert_eq!((d.pos.line, d.pos.column), line_col(&bad, "lfit"));
}

#[test]
fn unknown_link_in_extension_element() {
    let (msg, d, bad) = urdf_err(
        "<compound:a link=\"slider\" point=\"C\"/>",
        "<compound:a link=\"sldier\" point=\"C\"/>",
    );
    assert!(
        msg.contains("unknown link 'sldier'") && msg.contains("did you mean 'slider'"),
        "{msg}"
    );
    assert!(msg.contains("compound:distance 'bar_CD'"), "{msg}");
    assert_eq!((d.pos.line, d.pos.column), line_col(&bad, "sldier"));
    assert!(msg.contains("^^^^^^"), "{msg}");
}

#[test]
fn unknown_point_in_actuator() {
    let (msg, d, bad) = urdf_err("link=\"boom\" point=\"A3\"", "link=\"boom\" point=\"A4\"");
    assert!(
        msg.contains("link 'boom' has no point 'A4'") && msg.contains("did you mean 'A3'"),
        "{msg}"
    );
    assert_eq!((d.pos.line, d.pos.column), line_col(&bad, "A4\""));
}

#[test]
fn misspelt_extension_element_and_attribute() {
    let (msg, d, bad) = urdf_err("<compound:proximity ", "<compound:proximty ");
    assert!(
        msg.contains("unknown element <compound:proximty>")
            && msg.contains("did you mean <compound:proximity>"),
        "{msg}"
    );
    assert_eq!(d.pos.line, line_col(&bad, "compound:proximty").0);
    let (msg, d, bad) = urdf_err("margin=\"0.05\"", "margn=\"0.05\"");
    assert!(
        msg.contains("unknown attribute `margn`") && msg.contains("did you mean `margin`"),
        "{msg}"
    );
    assert_eq!((d.pos.line, d.pos.column), line_col(&bad, "margn"));
    // A point outside a link.
    let (msg, _, _) = urdf_err(
        "<compound:gravity xyz=\"0 -9.81 0\"/>",
        "<compound:gravity xyz=\"0 -9.81 0\"/><compound:point name=\"P\" xyz=\"0 0 0\"/>",
    );
    assert!(msg.contains("belongs inside a <link>"), "{msg}");
}

#[test]
fn bad_numbers_are_located_at_the_token() {
    let (msg, d, bad) = urdf_err("<origin xyz=\"2 0 0\"/>", "<origin xyz=\"2 0 O\"/>");
    assert!(msg.contains("'O' is not a finite number"), "{msg}");
    let (l, c) = line_col(&bad, "<origin xyz=\"2 0 O\"/>");
    assert_eq!(
        (d.pos.line, d.pos.column),
        (l, c + "<origin xyz=\"2 0 ".len() as u64)
    );
    let (msg, _, _) = urdf_err("<origin xyz=\"2 0 0\"/>", "<origin xyz=\"2 0\"/>");
    assert!(msg.contains("needs 3 numbers"), "{msg}");
    // An expression in an extension element: the error points into the string.
    let (msg, d, bad) = urdf_err("sqrt(0.8275^2 + 0.5^2)", "sqrt(0.8275^2 + 0.5^2");
    assert!(msg.contains("bad expression"), "{msg}");
    assert_eq!(d.pos.line, line_col(&bad, "sqrt(0.8275").0);
    // An unknown parameter.
    let (msg, _, _) = urdf_err("length=\"L_CD\"", "length=\"L_DC\"");
    assert!(
        msg.contains("unknown parameter") || msg.contains("L_DC"),
        "{msg}"
    );
}

#[test]
fn physical_errors() {
    let (msg, d, bad) = urdf_err(
        "<inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0.4\"/>",
        "<inertia ixx=\"0.1\" ixy=\"0.5\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.4\"/>",
    );
    assert!(msg.contains("not positive definite"), "{msg}");
    assert_eq!(d.pos.line, line_col(&bad, "ixy=\"0.5\"").0);
    let (msg, d, bad) = urdf_err("<mass value=\"6\"/>", "<mass value=\"-6\"/>");
    assert!(msg.contains("mass must be positive"), "{msg}");
    assert_eq!((d.pos.line, d.pos.column), line_col(&bad, "-6"));
    // A moving link without mass.
    let (msg, _, _) = urdf_err(
        "<mass value=\"1\"/>\n      <inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0.01\"/>\n    </inertial>",
        "<mass value=\"0\"/>\n      <inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0.01\"/>\n    </inertial>",
    );
    assert!(
        msg.contains("link 'slider'") && msg.contains("has no mass"),
        "{msg}"
    );
    let (msg, _, _) = urdf_err(
        "name=\"boom_pivot\" type=\"continuous\"",
        "name=\"boom_pivot\" type=\"floating\"",
    );
    assert!(msg.contains("'floating' is not supported"), "{msg}");
    let (msg, _, _) = urdf_err(
        "name=\"boom_pivot\" type=\"continuous\"",
        "name=\"boom_pivot\" type=\"revolut\"",
    );
    assert!(msg.contains("did you mean 'revolute'"), "{msg}");
}

#[test]
fn shared_compiler_errors_point_into_the_urdf() {
    // Unknown coordinate in the inputs: the compiler's message, at the token.
    let (msg, d, bad) = urdf_err(
        "coordinates=\"q1 q2 q3 q5 q6\"",
        "coordinates=\"q1 q2 q3 q5 q66\"",
    );
    assert!(
        msg.contains("unknown coordinate 'q66'") && msg.contains("did you mean"),
        "{msg}"
    );
    assert_eq!((d.pos.line, d.pos.column), line_col(&bad, "q66"));
    // Inconsistent dimensions.
    let (msg, _, _) = urdf_err(
        "coordinates=\"q1 q2 q3 q5 q6\"",
        "coordinates=\"q1 q2 q3 q5\"",
    );
    assert!(msg.contains("inconsistent degrees of freedom"), "{msg}");
    // Two joints with the same child: not a tree.
    let (msg, _, _) = urdf_err(
        "<joint name=\"bucket_pivot\"",
        "<joint name=\"extra\" type=\"fixed\"><parent link=\"slider\"/><child link=\"bucket\"/></joint>\n  <joint name=\"bucket_pivot\"",
    );
    assert!(msg.contains("already the child of joint"), "{msg}");
}

#[test]
fn wrong_namespace_is_explained() {
    let (msg, _, _) = urdf_err(
        "xmlns:compound=\"https://compound.dev/urdf\"",
        "xmlns:compound=\"https://compound.dev/urdf/\"",
    );
    assert!(msg.contains("https://compound.dev/urdf"), "{msg}");
    assert!(msg.contains("help:"), "{msg}");
}
