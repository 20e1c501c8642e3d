//! Times the derivative passes of `Data` (kinematic Jacobians and the second-order
//! pass) on the column path and on the tree-jet path, interleaved in one run.
//! `cargo run --release --example derivative_passes -- MODEL...` prints interleaved
//! wall times (minimum over 15 rounds). `... -- MODEL MODE N` makes N calls of one
//! pass for instruction counts under `valgrind --tool=callgrind` (subtract the run
//! with N = 0): MODE is `jac`, `jacb` (with body Jacobians), `2nd`, `both` (`jac` then
//! `2nd` at the same q, as the Baumgarte right-hand side calls them) or `rhs` (one
//! Baumgarte right-hand side, default path), followed by `-col` (joint columns) or
//! `-tree` (tree jets), e.g. `both-col`.
use compound::model::data::DerivativePath;
use compound::Data;
use std::hint::black_box;
use std::time::Instant;

fn time(mut f: impl FnMut()) -> f64 {
    let mut n = 1usize;
    loop {
        let t = Instant::now();
        for _ in 0..n {
            f();
        }
        let e = t.elapsed().as_secs_f64();
        if e > 2e-3 {
            return e / n as f64 * 1e6;
        }
        n *= 2;
    }
}

/// `MODEL MODE N`: N calls of one pass, for instruction counts under callgrind.
fn counted(args: &[String]) {
    let model = compound::load_model(&args[0]).unwrap();
    let q = model.q_guess.clone();
    let qd: Vec<f64> = (0..model.nq())
        .map(|i| 0.3 * ((i as f64) * 0.7).sin())
        .collect();
    let n: usize = args[2].parse().unwrap();
    let mut d = Data::new(&model);
    let (pass, path) = args[1].split_once('-').unwrap();
    d.set_derivative_path(if path == "col" {
        DerivativePath::Columns
    } else {
        DerivativePath::TreeJets
    });
    let forces = compound::dynamics::forces::Forces { elements: vec![] };
    let mut bs = compound::formulation::BaumgarteSystem::new(&model, &forces);
    let x = bs.initial_state(&q, &qd);
    let mut dx = vec![0.0; x.len()];
    use compound::integrate::OdeSystem;
    for _ in 0..n {
        match pass {
            "jac" => d.update_kinematic_jacobians(&model, black_box(&q)),
            "jacb" => d.update_jacobians(&model, black_box(&q)),
            "2nd" => d.update_second_order(&model, black_box(&q), black_box(&qd)),
            "both" => {
                d.update_kinematic_jacobians(&model, black_box(&q));
                d.update_second_order(&model, black_box(&q), black_box(&qd))
            }
            "rhs" => bs.rhs(0.0, black_box(&x), &mut dx).unwrap(),
            _ => panic!("mode"),
        }
    }
    black_box(&d);
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() == 3 && args[1].contains('-') {
        return counted(&args);
    }
    for path in std::env::args().skip(1) {
        let model = compound::load_model(&path).unwrap();
        let q = model.q_guess.clone();
        let qd: Vec<f64> = (0..model.nq())
            .map(|i| 0.3 * ((i as f64) * 0.7).sin())
            .collect();
        let mut best = [f64::INFINITY; 6];
        let mut d = Data::new(&model);
        for _ in 0..15 {
            for (p, mode) in [DerivativePath::Columns, DerivativePath::TreeJets]
                .iter()
                .enumerate()
            {
                d.set_derivative_path(*mode);
                let a = time(|| d.update_kinematic_jacobians(&model, black_box(&q)));
                let b = time(|| d.update_second_order(&model, black_box(&q), black_box(&qd)));
                let c = time(|| d.update_jacobians(&model, black_box(&q)));
                best[3 * p] = best[3 * p].min(a);
                best[3 * p + 1] = best[3 * p + 1].min(b);
                best[3 * p + 2] = best[3 * p + 2].min(c);
            }
        }
        println!(
            "{path}: k={} jac {:.3} vs {:.3} µs ({:.2}x), 2nd {:.3} vs {:.3} µs ({:.2}x), jac+bodies {:.3} vs {:.3} µs ({:.2}x)  [columns vs tree jets]",
            model.nq(), best[0], best[3], best[0] / best[3], best[1], best[4], best[1] / best[4], best[2], best[5], best[2] / best[5]
        );
    }
}
