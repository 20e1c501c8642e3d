//! The HTML viewer's data embedding: every coordinate and trajectory column is
//! in the page, numbers round-trip (to f32), the body poses reproduce forward
//! kinematics, the desired path is the reference columns, a 10 s loader run
//! stays under 2 MB, and bad directories give located errors. The page itself
//! is exercised in a real browser by .ci/browser.sh.

use compound::simulation::run_dir::read::RunDir;
use compound::view::data::run_data;
use compound::view::embed::decode_f32;
use serde_json::Value;

#[path = "support/run_fixture.rs"]
mod run_fixture;
use run_fixture::{fresh_dir, write_run, write_run_sized};

/// The JSON embedded in a page.
fn embedded(html: &str) -> Value {
    let open = r#"<script type="application/json" id="view-data">"#;
    let i = html.find(open).expect("data element") + open.len();
    let j = i + html[i..].find("</script>").expect("closed data element");
    serde_json::from_str(&html[i..j]).expect("valid JSON")
}

fn f32s(v: &Value) -> Vec<f32> {
    decode_f32(v.as_str().expect("a base64 string")).expect("base64 of f32")
}

#[test]
fn every_coordinate_and_column_is_embedded_and_round_trips() {
    let dir = fresh_dir("view_embed");
    write_run(&dir, "embed", true, 1.0);
    let html = compound::view::view_html(&[dir.as_path()]).unwrap();
    let page = embedded(&html);
    let run = &page["runs"][0];
    let rd = RunDir::load(&dir).unwrap();
    let model = rd.model().unwrap();
    let tr = &rd.trajectory;
    let n = tr.len();
    assert_eq!(run["frames"], n);
    let t = f32s(&run["t"]);
    assert_eq!(
        t,
        tr.column("t")
            .unwrap()
            .iter()
            .map(|v| *v as f32)
            .collect::<Vec<_>>()
    );
    // Every column but t, in file order, with its exact f32 values.
    let cols = run["columns"].as_array().unwrap();
    let names: Vec<&str> = cols.iter().map(|c| c["name"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        tr.names[1..].iter().map(String::as_str).collect::<Vec<_>>()
    );
    for c in cols {
        let name = c["name"].as_str().unwrap();
        let want: Vec<f32> = tr.column(name).unwrap().iter().map(|v| *v as f32).collect();
        assert_eq!(f32s(&c["values"]), want, "column {name}");
    }
    // Units: coordinates, rates, forces, outputs, energy.
    let unit = |n: &str| cols.iter().find(|c| c["name"] == n).unwrap()["unit"].clone();
    for c in &model.coordinates {
        // Independent of the viewer: from the joint kind.
        let angle = match c.kind {
            compound::model::CoordinateKind::Joint { joint, .. } => matches!(
                model.joints[joint.0].kind,
                compound::model::JointKind::Revolute { .. }
            ),
            compound::model::CoordinateKind::ActuatorLength { .. } => false,
        };
        let u = if angle { "rad" } else { "m" };
        assert_eq!(unit(&c.name), u, "{}", c.name);
        assert_eq!(unit(&format!("{}_dot", c.name)), format!("{u}/s"));
    }
    assert!(model.coordinates.iter().any(|c| unit(&c.name) == "rad"));
    assert!(model.coordinates.iter().any(|c| unit(&c.name) == "m"));
    assert_eq!(unit("kinetic_energy"), "J");
    assert_eq!(unit("power"), "W");
    for c in &model.coordinates {
        let u = if unit(&c.name) == "rad" { "N·m" } else { "N" };
        assert_eq!(unit(&format!("P_{}", c.name)), u, "P_{}", c.name);
    }
    // Every coordinate of the model, with its limits.
    let coords = run["scene"]["coords"].as_array().unwrap();
    assert_eq!(coords.len(), model.nq());
    for (c, m) in coords.iter().zip(&model.coordinates) {
        assert_eq!(c["name"], m.name.as_str());
        match m.limits {
            Some((lo, hi)) => assert_eq!(c["limits"], serde_json::json!([lo, hi])),
            None => assert!(c["limits"].is_null()),
        }
    }
    // Bodies, points, actuators.
    assert_eq!(
        run["scene"]["bodies"].as_array().unwrap().len(),
        model.bodies.len()
    );
    assert_eq!(
        run["scene"]["points"].as_array().unwrap().len(),
        model.points.len()
    );
    assert_eq!(
        run["scene"]["actuators"].as_array().unwrap().len(),
        model.actuators.len()
    );
    assert_eq!(run["scene"]["planar"], true, "the loader moves in x-y");
    // Metrics rows: scalars and flattened objects, arrays left out.
    let metrics: Vec<(String, String)> = serde_json::from_value(run["metrics"].clone()).unwrap();
    let get = |k: &str| {
        metrics
            .iter()
            .find(|(n, _)| n == k)
            .map(|(_, v)| v.as_str())
    };
    assert_eq!(get("power_mean"), Some("40"));
    assert_eq!(get("tracking_error_rms.position"), Some("0.001"));
    assert_eq!(get("tracking_error_max.angle"), Some("-"));
    assert_eq!(get("sample_entropy.q4"), Some("-"));
    assert!(get("cumulative_sample_entropy.q1").is_none());
    // Charts name only columns that exist.
    for ch in run["charts"].as_array().unwrap() {
        for s in ch["series"].as_array().unwrap() {
            assert!(names.contains(&s["col"].as_str().unwrap()), "{s}");
        }
    }
}

#[test]
fn poses_reproduce_forward_kinematics_and_paths_the_references() {
    let dir = fresh_dir("view_poses");
    write_run(&dir, "poses", true, 1.0);
    let rd = RunDir::load(&dir).unwrap();
    let model = rd.model().unwrap();
    let data = run_data(&rd, &model).unwrap();
    let qs = rd.trajectory.coordinate_rows(&model).unwrap();
    let poses = decode_f32(&data.scene.poses).unwrap();
    let nb = model.bodies.len();
    assert_eq!(poses.len(), qs.len() * nb * 7);
    for (k, q) in qs.iter().enumerate() {
        let want = compound::kinematics::maps::body_poses_f64(&model, q);
        for (b, w) in want.iter().enumerate() {
            let o = 7 * (k * nb + b);
            let [qw, x, y, z] = [0, 1, 2, 3].map(|i| f64::from(poses[o + i]));
            let r = [
                [
                    1.0 - 2.0 * (y * y + z * z),
                    2.0 * (x * y - qw * z),
                    2.0 * (x * z + qw * y),
                ],
                [
                    2.0 * (x * y + qw * z),
                    1.0 - 2.0 * (x * x + z * z),
                    2.0 * (y * z - qw * x),
                ],
                [
                    2.0 * (x * z - qw * y),
                    2.0 * (y * z + qw * x),
                    1.0 - 2.0 * (x * x + y * y),
                ],
            ];
            for i in 0..3 {
                for j in 0..3 {
                    assert!((r[i][j] - w.rot[i][j]).abs() < 1e-6, "frame {k} body {b}");
                }
                let p = f64::from(poses[o + 4 + i]);
                assert!((p - w.trans[i]).abs() <= 1e-6 * (1.0 + w.trans[i].abs()));
            }
        }
    }
    // The output point's path: actual from kinematics, desired = (x_d, y_d).
    assert_eq!(data.scene.paths.len(), 1);
    let p = &data.scene.paths[0];
    let desired = decode_f32(p.desired.as_ref().unwrap()).unwrap();
    let outs: Vec<&str> = model.outputs.iter().map(|o| o.name.as_str()).collect();
    let xd = rd.trajectory.column(&format!("z_{}_d", outs[0])).unwrap();
    let yd = rd.trajectory.column(&format!("z_{}_d", outs[1])).unwrap();
    for k in 0..qs.len() {
        assert_eq!(desired[3 * k], xd[k] as f32);
        assert_eq!(desired[3 * k + 1], yd[k] as f32);
    }
    let actual = decode_f32(&p.actual).unwrap();
    let pid = compound::model::PointId(model.points.iter().position(|q| q.name == p.name).unwrap());
    for (k, q) in qs.iter().enumerate() {
        let poses = compound::kinematics::maps::body_poses_f64(&model, q);
        let w = compound::kinematics::maps::point_position(&model, &poses, pid);
        for i in 0..3 {
            assert!((f64::from(actual[3 * k + i]) - w[i]).abs() < 1e-5);
        }
    }
}

#[test]
fn a_ten_second_loader_run_fits_in_two_megabytes_and_two_runs_embed_both() {
    let a = fresh_dir("view_size_a");
    let b = fresh_dir("view_size_b");
    // 10 s at the default recording interval of 0.01 s.
    write_run_sized(&a, "ten_seconds", true, 1.0, 1001, 10.0);
    write_run(&b, "other", true, 1.5);
    let one = compound::view::write_view(&[a.as_path()], None).unwrap();
    assert_eq!(one, a.join("view.html"));
    let size = std::fs::metadata(&one).unwrap().len();
    assert!(size < 2_000_000, "{size} bytes");
    let html = std::fs::read_to_string(&one).unwrap();
    assert!(
        !html.contains("http://") && !html.contains("https://"),
        "no URL in the page"
    );
    assert!(html.contains("default-src 'none'"));
    let two = compound::view::write_view(&[a.as_path(), b.as_path()], None).unwrap();
    let page = embedded(&std::fs::read_to_string(&two).unwrap());
    let labels: Vec<&str> = page["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["label"].as_str().unwrap())
        .collect();
    assert_eq!(labels, ["ten_seconds", "other"]);
}

#[test]
fn bad_directories_give_errors_naming_the_file() {
    let dir = fresh_dir("view_bad");
    let e = compound::view::view_html(&[dir.join("missing").as_path()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing") && e.contains("not found"), "{e}");
    write_run(&dir, "bad", false, 1.0);
    std::fs::write(dir.join("trajectory.csv"), "t,q1\n0,1\n0.1,x\n").unwrap();
    let e = compound::view::view_html(&[dir.as_path()])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("trajectory.csv") && e.contains("line 3") && e.contains("'x'"),
        "{e}"
    );
    std::fs::write(dir.join("trajectory.csv"), "t,q1,q1_dot\n0,1,0\n").unwrap();
    let e = compound::view::view_html(&[dir.as_path()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("no column for coordinate"), "{e}");
    let e = compound::view::view_html(&[]).unwrap_err().to_string();
    assert!(e.contains("one or two run directories"), "{e}");
}
