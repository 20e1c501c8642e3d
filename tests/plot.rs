//! Plots and run comparison: synthetic run directories of the material loader
//! (a real forward-kinematics path, so the snapshots show a consistent machine),
//! every plot written as PNG and SVG, and located errors for bad directories.

use compound::plot::{compare_runs, plot_run};
use std::path::{Path, PathBuf};

#[path = "support/run_fixture.rs"]
mod run_fixture;
use run_fixture::{fresh_dir, model_path, write_run};

/// PNG signature and the IHDR width and height.
fn png_size(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap();
    assert!(b.len() > 1000, "{}: only {} bytes", path.display(), b.len());
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    assert_eq!(&b[12..16], b"IHDR", "{}", path.display());
    let w = u32::from_be_bytes([b[16], b[17], b[18], b[19]]);
    let h = u32::from_be_bytes([b[20], b[21], b[22], b[23]]);
    (w, h)
}

fn check_pair(dir: &Path, stem: &str) {
    let png = dir.join(format!("{stem}.png"));
    let svg = dir.join(format!("{stem}.svg"));
    let (w, h) = png_size(&png);
    assert!(
        (400..=5000).contains(&w) && (300..=5000).contains(&h),
        "{}: {w}x{h}",
        png.display()
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg"), "{}", svg.display());
    assert!(text.len() > 1000, "{}", svg.display());
}

fn stems(files: &[PathBuf]) -> Vec<String> {
    let mut v: Vec<String> = files
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn controlled_run_gives_every_plot() {
    let dir = fresh_dir("controlled");
    write_run(&dir, "loader_tracking_eos", true, 1.0);
    let files = plot_run(&dir).unwrap();
    assert_eq!(files.len(), 14, "{files:?}");
    assert_eq!(
        stems(&files),
        [
            "forces",
            "kinetic_energy",
            "power",
            "q",
            "sample_entropy",
            "snapshots",
            "tracking"
        ]
    );
    for f in &files {
        assert!(f.starts_with(dir.join("plots")), "{}", f.display());
        assert!(f.exists(), "{}", f.display());
    }
    for s in stems(&files) {
        check_pair(&dir.join("plots"), &s);
    }
    // The snapshot composite is drawn with equal aspect: a loader is about as tall as wide.
    let (w, h) = png_size(&dir.join("plots/snapshots.png"));
    assert!(
        h as f64 > 0.4 * w as f64 && (h as f64) < 1.2 * w as f64,
        "{w}x{h}"
    );
    let svg = std::fs::read_to_string(dir.join("plots/snapshots.svg")).unwrap();
    assert!(svg.contains("10 frames"), "title names the frame count");
    // Each figure holds its series names and axis labels.
    let plots = dir.join("plots");
    svg_has(
        &plots,
        "tracking",
        &[
            "x_B2 (z)",
            "x_B2 desired (z_d)",
            "y_B2 (z)",
            "q7 desired (z_d)",
            "x_B2 [m]",
            "q7 [rad]",
            "v1 desired",
            "t [s]",
        ],
    );
    svg_has(
        &plots,
        "q",
        &[
            "q1 [m]",
            "q3 [m]",
            "q4 [rad]",
            "q7 [rad]",
            "structural limits",
            "t [s]",
        ],
    );
    svg_has(
        &plots,
        "forces",
        &[
            "P_q1 [N]",
            "P_q4 [N·m]",
            "P_q4 (passive)",
            "P_q7 (passive)",
            "P_q3",
        ],
    );
    svg_has(&plots, "kinetic_energy", &["T [J]", "kinetic energy T(t)"]);
    svg_has(&plots, "power", &["power [W]", "non-regenerative power"]);
    svg_has(
        &plots,
        "sample_entropy",
        &["SampEn", "samples N", "q1", "q7"],
    );
    // Snapshots: paths, the legend of bodies, axis labels, first and last time.
    svg_has(
        &plots,
        "snapshots",
        &[
            "path of B2",
            "desired path of B2",
            "carriage",
            "lift",
            "boom",
            "stick",
            "slider",
            "bucket",
            "x [m]",
            "y [m]",
            "0.00 s",
            "3.00 s",
        ],
    );
}

/// The SVG of figure `stem` contains every one of `texts`.
fn svg_has(dir: &Path, stem: &str, texts: &[&str]) {
    let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap();
    for t in texts {
        let escaped = t
            .replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;");
        assert!(
            svg.contains(t) || svg.contains(&escaped),
            "{stem}.svg lacks '{t}'"
        );
    }
}

#[test]
fn uncontrolled_run_gives_q_energy_and_snapshots() {
    let dir = fresh_dir("free");
    write_run(&dir, "loader_free_fall", false, 1.0);
    let files = plot_run(&dir).unwrap();
    assert_eq!(stems(&files), ["kinetic_energy", "q", "snapshots"]);
    for s in stems(&files) {
        check_pair(&dir.join("plots"), &s);
    }
}

#[test]
fn comparison_table_and_overlays() {
    let a = fresh_dir("cmp_a");
    let b = fresh_dir("cmp_b");
    let out = fresh_dir("cmp_out");
    write_run(&a, "loader_tracking_osc", true, 1.0);
    write_run(&b, "loader_tracking_eos", true, 2.0);
    let table = compare_runs(&a, &b, &out).unwrap();
    println!("{table}");
    assert!(table.contains("loader_tracking_osc") && table.contains("loader_tracking_eos"));
    assert!(table.contains("ratio B/A"));
    let row = |name: &str| -> Vec<String> {
        table
            .lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .unwrap_or_else(|| panic!("no row {name} in\n{table}"))
            .split_whitespace()
            .map(String::from)
            .collect()
    };
    assert_eq!(
        row("kinetic_energy_mean"),
        ["kinetic_energy_mean", "2", "4", "2.000"]
    );
    assert_eq!(row("power_mean")[3], "2.000");
    assert_eq!(
        row("controller"),
        ["controller", "traditional_osc", "extended_osc"]
    );
    assert_eq!(
        row("tracking_error_max.angle"),
        ["tracking_error_max.angle", "-", "-", "-"]
    );
    assert_eq!(
        row("sample_entropy.q4"),
        ["sample_entropy.q4", "-", "-", "-"]
    );
    assert!(table.contains("time_at_limit.q2"));
    assert!(table.contains("peak_force.q7"));
    // Metric rows follow the coordinate order.
    let p1 = table.find("sample_entropy.q1").unwrap();
    let p7 = table.find("sample_entropy.q7").unwrap();
    assert!(p1 < p7);
    for s in [
        "kinetic_energy",
        "power",
        "tracking_error",
        "sample_entropy",
        "sample_entropy_cumulative",
    ] {
        check_pair(&out, s);
    }
    // The overlays name both runs and their axes.
    let both = ["loader_tracking_osc", "loader_tracking_eos"];
    svg_has(
        &out,
        "kinetic_energy",
        &[&both[..], &["T [J]", "t [s]"]].concat(),
    );
    svg_has(&out, "power", &[&both[..], &["power [W]"]].concat());
    svg_has(
        &out,
        "tracking_error",
        &[&both[..], &["error [m]", "position error"]].concat(),
    );
    svg_has(
        &out,
        "sample_entropy",
        &[&both[..], &["SampEn", "q1", "q7", "n/a"]].concat(),
    );
    svg_has(
        &out,
        "sample_entropy_cumulative",
        &[&both[..], &["samples N", "q1"]].concat(),
    );
    assert_eq!(
        std::fs::read_to_string(out.join("comparison.txt")).unwrap(),
        table
    );
    // Comparing uncontrolled runs works on what they have.
    let c = fresh_dir("cmp_c");
    let d = fresh_dir("cmp_d");
    write_run(&c, "loader_free_fall", false, 1.0);
    write_run(&d, "loader_free_fall", false, 1.5);
    let out2 = fresh_dir("cmp_out2");
    let table = compare_runs(&c, &d, &out2).unwrap();
    assert!(table.contains("loader_free_fall (A)") && table.contains("loader_free_fall (B)"));
    check_pair(&out2, "kinetic_energy");
    assert!(!out2.join("power.png").exists());
}

fn err_of(dir: &Path) -> String {
    match plot_run(dir) {
        Ok(f) => panic!("expected an error for {}, got {f:?}", dir.display()),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_directories_give_errors_naming_the_file() {
    // Not a directory at all.
    let missing = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("plot_test_no_such_dir");
    let e = err_of(&missing);
    assert!(e.contains("plot_test_no_such_dir"), "{e}");
    assert!(compare_runs(&missing, &missing, &missing).is_err());

    // No trajectory.csv.
    let dir = fresh_dir("bad");
    let e = err_of(&dir);
    assert!(e.contains("trajectory.csv"), "{e}");

    // A field that is not a number.
    write_run(&dir, "bad", true, 1.0);
    let good = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let mut lines: Vec<String> = good.lines().map(String::from).collect();
    let mut fields: Vec<&str> = lines[2].split(',').collect();
    fields[3] = "oops";
    lines[2] = fields.join(",");
    std::fs::write(dir.join("trajectory.csv"), lines.join("\n")).unwrap();
    let e = err_of(&dir);
    assert!(
        e.contains("trajectory.csv")
            && e.contains("line 3")
            && e.contains("'oops'")
            && e.contains("q3"),
        "{e}"
    );

    // A short row.
    let mut lines: Vec<String> = good.lines().map(String::from).collect();
    lines[5] = lines[5].split(',').take(4).collect::<Vec<_>>().join(",");
    std::fs::write(dir.join("trajectory.csv"), lines.join("\n")).unwrap();
    let e = err_of(&dir);
    assert!(e.contains("trajectory.csv") && e.contains("line 6"), "{e}");

    // Header only.
    std::fs::write(dir.join("trajectory.csv"), good.lines().next().unwrap()).unwrap();
    let e = err_of(&dir);
    assert!(
        e.contains("trajectory.csv") && e.contains("no data rows"),
        "{e}"
    );

    // No time column.
    std::fs::write(dir.join("trajectory.csv"), good.replacen("t,", "time,", 1)).unwrap();
    let e = err_of(&dir);
    assert!(e.contains("trajectory.csv") && e.contains("'t'"), "{e}");

    // A coordinate of the model missing from the trajectory.
    std::fs::write(dir.join("trajectory.csv"), good.replacen(",q7,", ",q8,", 1)).unwrap();
    let e = err_of(&dir);
    assert!(e.contains("trajectory.csv") && e.contains("q7"), "{e}");
    std::fs::write(dir.join("trajectory.csv"), &good).unwrap();

    // Malformed summary.json.
    let summary = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    std::fs::write(dir.join("summary.json"), "{\"scenario\": ").unwrap();
    let e = err_of(&dir);
    assert!(e.contains("summary.json") && e.contains("JSON"), "{e}");

    // summary.json without a model, and with a model that does not exist.
    std::fs::write(dir.join("summary.json"), "{\"scenario\": \"x\"}").unwrap();
    let e = err_of(&dir);
    assert!(e.contains("summary.json") && e.contains("model"), "{e}");
    std::fs::write(
        dir.join("summary.json"),
        "{\"scenario\": \"x\", \"model\": \"/nonexistent/loader.yaml\"}",
    )
    .unwrap();
    let e = err_of(&dir);
    assert!(e.contains("/nonexistent/loader.yaml"), "{e}");
    // A relative model path is also looked up from the run directory.
    std::fs::copy(model_path(), dir.join("loader_copy.yaml")).unwrap();
    std::fs::write(
        dir.join("summary.json"),
        "{\"scenario\": \"x\", \"model\": \"loader_copy.yaml\"}",
    )
    .unwrap();
    assert!(plot_run(&dir).is_ok());
    std::fs::write(
        dir.join("summary.json"),
        "{\"scenario\": \"x\", \"model\": \"no_such_model_here.yaml\"}",
    )
    .unwrap();
    let e = err_of(&dir);
    assert!(
        e.contains("summary.json") && e.contains("no_such_model_here.yaml"),
        "{e}"
    );
    std::fs::write(dir.join("summary.json"), &summary).unwrap();

    // Malformed metrics.json content.
    std::fs::write(
        dir.join("metrics.json"),
        "{\"cumulative_sample_entropy\": {\"q1\": [[100, \"high\"]]}}",
    )
    .unwrap();
    let e = err_of(&dir);
    assert!(e.contains("metrics.json") && e.contains("q1"), "{e}");
    let out = fresh_dir("bad_out");
    let e = compare_runs(&dir, &dir, &out).unwrap_err().to_string();
    assert!(e.contains("metrics.json"), "{e}");

    // With everything repaired the directory plots again.
    write_run(&dir, "bad", true, 1.0);
    assert!(plot_run(&dir).is_ok());
}
