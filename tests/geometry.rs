//! Geometry through parry: hand-computed distances, proximity forces against finite
//! differences of their potential, and the loader's bucket/carriage limit and
//! collision check.

mod common;
use common::*;
use compound::dynamics::proximity::*;
use compound::kinematics::forward_kinematics::ForwardKinematics;
use compound::model::BodyId;
use compound::{compile_str, Data, Model};
use nalgebra::DVector;

/// Two bodies fixed to the ground at the given poses (k = 0), each with the given
/// geometry list (YAML flow text), and a proximity pair between them.
fn two_bodies(geo_a: &str, pose_a: &str, geo_b: &str, pose_b: &str) -> Model {
    let text = format!(
        "gravity: [0, 0, 0]
bodies:
  - {{name: a, mass: 1, inertia: {{principal: [1, 1, 1]}}, geometry: [{geo_a}]}}
  - {{name: b, mass: 1, inertia: {{principal: [1, 1, 1]}}, geometry: [{geo_b}]}}
joints:
  - {{name: ja, type: fixed, parent: ground, child: a, origin: {pose_a}}}
  - {{name: jb, type: fixed, parent: ground, child: b, origin: {pose_b}}}
proximity:
  - {{a: a, b: b, margin: 0.1}}
"
    );
    compile_str(&text, "two_bodies.yaml").unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn prox(m: &Model) -> Proximity {
    let p = proximity_at(m, &[], BodyId(1), BodyId(2)).expect("both bodies have geometry");
    // The same through Data.
    let mut d = Data::new(m);
    d.update_values(m, &[]);
    let p2 = proximity(m, &d, BodyId(1), BodyId(2)).unwrap();
    assert!((p.distance - p2.distance).abs() < 1e-14);
    p
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn close(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
    norm(sub(a, b)) <= tol
}

/// Consistency of a result: unit normal, witness points `distance` apart along it.
fn consistent(p: &Proximity) {
    assert!((norm(p.normal) - 1.0).abs() < 1e-12, "{p:?}");
    let d = sub(p.point_b, p.point_a);
    let along = d[0] * p.normal[0] + d[1] * p.normal[1] + d[2] * p.normal[2];
    assert!((along - p.distance).abs() < 1e-9, "{p:?}");
}

#[test]
fn sphere_sphere() {
    let m = two_bodies(
        "{shape: sphere, radius: 0.3}",
        "{xyz: [0, 0, 0]}",
        "{shape: sphere, radius: 0.2, origin: {xyz: [0.1, 0, 0]}}",
        "{xyz: [1, 0.5, -0.2], rpy: [0, 0, 0]}",
    );
    let p = prox(&m);
    let cb = [1.1, 0.5, -0.2];
    let l = norm(cb);
    assert!((p.distance - (l - 0.5)).abs() < 1e-14, "{p:?}");
    let n = [cb[0] / l, cb[1] / l, cb[2] / l];
    assert!(close(p.normal, n, 1e-14));
    assert!(close(
        p.point_a,
        [0.3 * n[0], 0.3 * n[1], 0.3 * n[2]],
        1e-14
    ));
    assert!(close(
        p.point_b,
        [cb[0] - 0.2 * n[0], cb[1] - 0.2 * n[1], cb[2] - 0.2 * n[2]],
        1e-14
    ));
    consistent(&p);
    // Penetration: negative distance.
    let m = two_bodies(
        "{shape: sphere, radius: 0.3}",
        "{xyz: [0, 0, 0]}",
        "{shape: sphere, radius: 0.2}",
        "{xyz: [0, 0.4, 0]}",
    );
    let p = prox(&m);
    assert!((p.distance + 0.1).abs() < 1e-14, "{p:?}");
    assert!(close(p.normal, [0.0, 1.0, 0.0], 1e-14));
}

#[test]
fn box_sphere() {
    // Box of half extents (0.2, 0.3, 0.4) turned by 0.5 rad about z, at (0.3, 0, 0).
    let (c, s) = (0.5f64.cos(), 0.5f64.sin());
    let world = |l: [f64; 3]| [0.3 + c * l[0] - s * l[1], s * l[0] + c * l[1], l[2]];
    let r = 0.1;
    // (sphere centre in the box frame, hand distance, closest point in the box frame)
    let cases = [
        ([0.7, 0.1, -0.1], 0.5 - r, [0.2, 0.1, -0.1]), // face
        ([0.5, 0.7, 0.1], 0.5 - r, [0.2, 0.3, 0.1]),   // edge: sqrt(0.3² + 0.4²)
        ([0.3, 0.5, 0.6], 0.3 - r, [0.2, 0.3, 0.4]),   // corner: sqrt(0.01 + 0.04 + 0.04)
        ([0.15, 0.0, 0.0], -(0.05 + r), [0.2, 0.0, 0.0]), // inside, nearest face x
    ];
    for (local, d, foot) in cases {
        let w = world(local);
        let m = two_bodies(
            "{shape: box, size: [0.4, 0.6, 0.8], origin: {rpy: [0, 0, 0.5]}}",
            "{xyz: [0.3, 0, 0]}",
            "{shape: sphere, radius: 0.1}",
            &format!("{{xyz: [{}, {}, {}]}}", w[0], w[1], w[2]),
        );
        let p = prox(&m);
        assert!(
            (p.distance - d).abs() < 1e-13,
            "{local:?}: {p:?}, expected {d}"
        );
        assert!(close(p.point_a, world(foot), 1e-12), "{local:?}: {p:?}");
        consistent(&p);
    }
}

/// Distance between segments by golden-section search over the first segment's
/// parameter (the distance from a point to a segment is convex along a line).
fn seg_seg(a0: [f64; 3], a1: [f64; 3], b0: [f64; 3], b1: [f64; 3]) -> f64 {
    let lerp = |p: [f64; 3], q: [f64; 3], t: f64| {
        [
            p[0] + t * (q[0] - p[0]),
            p[1] + t * (q[1] - p[1]),
            p[2] + t * (q[2] - p[2]),
        ]
    };
    let point_seg = |x: [f64; 3]| {
        let d = sub(b1, b0);
        let dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        let v = sub(x, b0);
        let t = ((v[0] * d[0] + v[1] * d[1] + v[2] * d[2]) / dd).clamp(0.0, 1.0);
        norm(sub(x, lerp(b0, b1, t)))
    };
    let f = |t: f64| point_seg(lerp(a0, a1, t));
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..200 {
        let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if f(x1) < f(x2) {
            hi = x2;
        } else {
            lo = x1;
        }
    }
    f(0.5 * (lo + hi))
}

#[test]
fn capsule_capsule() {
    let caps = |a: [f64; 3], b: [f64; 3], r: f64| {
        format!(
            "{{shape: capsule, from: [{}, {}, {}], to: [{}, {}, {}], radius: {r}}}",
            a[0], a[1], a[2], b[0], b[1], b[2]
        )
    };
    let a = ([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
    // Perpendicular, 0.5 apart: witness points on the common normal.
    let m = two_bodies(
        &caps(a.0, a.1, 0.1),
        "{xyz: [0, 0, 0]}",
        &caps([0.0, -1.0, 0.5], [0.0, 1.0, 0.5], 0.1),
        "{xyz: [0, 0, 0]}",
    );
    let p = prox(&m);
    assert!((p.distance - 0.3).abs() < 1e-14, "{p:?}");
    assert!(close(p.point_a, [0.0, 0.0, 0.1], 1e-14));
    assert!(close(p.point_b, [0.0, 0.0, 0.4], 1e-14));
    assert!(close(p.normal, [0.0, 0.0, 1.0], 1e-14));
    // End to end, and a general skew pair (body b turned and moved).
    for (b0, b1) in [
        ([2.0, 0.3, 0.0], [3.0, 0.3, 0.0]),
        ([0.3, -1.0, 0.5], [0.5, 1.0, 0.9]),
        ([1.2, 0.4, -0.3], [0.9, 0.2, 0.6]),
    ] {
        let m = two_bodies(
            &caps(a.0, a.1, 0.1),
            "{xyz: [0, 0, 0]}",
            &caps(b0, b1, 0.05),
            "{xyz: [0, 0, 0]}",
        );
        let p = prox(&m);
        let d = seg_seg(a.0, a.1, b0, b1) - 0.15;
        assert!(
            (p.distance - d).abs() < 1e-12,
            "{b0:?}-{b1:?}: {p:?} vs {d}"
        );
        consistent(&p);
    }
    // Penetrating, axes 0.05 apart: depth 0.2 − 0.05.
    let m = two_bodies(
        &caps(a.0, a.1, 0.1),
        "{xyz: [0, 0, 0]}",
        &caps([0.0, -1.0, 0.0], [0.0, 1.0, 0.0], 0.1),
        "{xyz: [0, 0, 0.05]}",
    );
    let p = prox(&m);
    assert!((p.distance + 0.15).abs() < 1e-14, "{p:?}");
    // Crossing axes (the cores intersect): depth = sum of radii.
    let m = two_bodies(
        &caps(a.0, a.1, 0.1),
        "{xyz: [0, 0, 0]}",
        &caps([0.0, -1.0, 0.0], [0.0, 1.0, 0.0], 0.1),
        "{xyz: [0, 0, 0]}",
    );
    let p = prox(&m);
    assert!((p.distance + 0.2).abs() < 1e-6, "{p:?}");
}

#[test]
fn cylinder_and_several_shapes() {
    // A cylinder of radius 0.2 and length 1 along body x (its local z turned by
    // pitch pi/2), and a body with two spheres: the nearer one is reported.
    let m = two_bodies(
        "{shape: cylinder, radius: 0.2, length: 1, origin: {rpy: [0, \"pi/2\", 0]}}",
        "{xyz: [0, 0, 0]}",
        "{shape: sphere, radius: 0.1, origin: {xyz: [0.3, 0.5, 0]}}, {shape: sphere, radius: 0.1, origin: {xyz: [0.75, 0, 0]}}",
        "{xyz: [0, 0, 0]}",
    );
    let p = prox(&m);
    // side: 0.5 − 0.2 − 0.1 = 0.2; end cap: 0.75 − 0.5 − 0.1 = 0.15
    assert!((p.distance - 0.15).abs() < 1e-6, "{p:?}");
    assert_eq!(p.shape_b, 1);
    assert!(close(p.normal, [1.0, 0.0, 0.0], 1e-6));
}

#[test]
fn force_law() {
    let pair = compound::model::ProximityPair {
        a: BodyId(1),
        b: BodyId(2),
        margin: 0.05,
        stiffness: 100.0,
        delta: 0.01,
    };
    assert_eq!(pair_force(&pair, 0.05), 0.0);
    assert_eq!(pair_force(&pair, 0.2), 0.0);
    assert!((pair_force(&pair, 0.05 - 1e-9)).abs() < 1e-4); // continuous at the margin
    assert!((pair_force(&pair, 0.04) - 100.0 * (1f64.exp() - 1.0)).abs() < 1e-12);
    assert_eq!(pair_potential(&pair, 0.06), 0.0);
    // f = −dV/dd
    for d in [-0.01, 0.0, 0.02, 0.049] {
        let h = 1e-7;
        let dv = (pair_potential(&pair, d + h) - pair_potential(&pair, d - h)) / (2.0 * h);
        assert!((pair_force(&pair, d) + dv).abs() < 1e-5 * pair_force(&pair, d).max(1.0));
    }
}

/// Compare P with −∂V/∂q by central differences at q.
fn check_fd(model: &Model, q: &[f64]) -> DVector<f64> {
    let k = model.nq();
    let mut data = Data::new(model);
    data.update_jacobians(model, q);
    let mut p = DVector::zeros(k);
    let v0 = proximity_generalized_forces(model, &data, &mut p);
    assert!(v0 > 0.0, "the configuration must be inside a margin");
    let pot = |q: &[f64], data: &mut Data| {
        data.update_values(model, q);
        proximity_potential(model, data)
    };
    let mut d2 = Data::new(model);
    assert!((pot(q, &mut d2) - v0).abs() < 1e-12 * v0.max(1.0));
    let scale = p.amax();
    assert!(scale > 0.0);
    let h = 1e-6;
    for i in 0..k {
        let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
        qp[i] += h;
        qm[i] -= h;
        let fd = -(pot(&qp, &mut d2) - pot(&qm, &mut d2)) / (2.0 * h);
        assert!(
            (fd - p[i]).abs() <= 1e-6 * scale,
            "coordinate {i}: P = {}, −dV/dq = {fd}",
            p[i]
        );
    }
    p
}

#[test]
fn generalized_force_is_minus_the_gradient_of_the_potential_spatial() {
    // A spatial 3-joint arm with capsules, near a box on the ground and a sphere on
    // a second arm: several pairs, all within their margins.
    let text = r#"
gravity: [0, 0, -9.81]
ground:
  geometry: [{shape: box, size: [1, 1, 0.2], origin: {xyz: [0.6, 0.2, -0.25], rpy: [0.1, 0.2, 0.3]}}]
bodies:
  - {name: l1, mass: 2, inertia: {principal: [0.1, 0.1, 0.05]}, geometry: [{shape: capsule, from: [0, 0, 0], to: [0, 0, 0.4], radius: 0.05}]}
  - {name: l2, mass: 1.5, com: [0.2, 0, 0], inertia: {principal: [0.02, 0.08, 0.08]}, geometry: [{shape: capsule, from: [0, 0, 0], to: [0.5, 0, 0], radius: 0.04}]}
  - {name: l3, mass: 1, com: [0.15, 0, 0], inertia: {principal: [0.01, 0.03, 0.03]}, geometry: [{shape: capsule, from: [0, 0, 0], to: [0.35, 0.05, -0.1], radius: 0.04}, {shape: sphere, radius: 0.06, origin: {xyz: [0.35, 0.05, -0.1]}}]}
  - {name: post, mass: 1, inertia: {principal: [0.01, 0.01, 0.01]}, geometry: [{shape: box, size: [0.1, 0.1, 0.6], origin: {xyz: [0, 0, 0.3]}}]}
joints:
  - {name: j1, type: revolute, parent: ground, child: l1, axis: [0, 0, 1], coordinate: q1}
  - {name: j2, type: revolute, parent: l1, child: l2, origin: {xyz: [0, 0, 0.4]}, axis: [0, 1, 0], coordinate: q2}
  - {name: j3, type: revolute, parent: l2, child: l3, origin: {xyz: [0.5, 0, 0], rpy: [0.3, 0, 0]}, axis: [0, 0.6, 0.8], coordinate: q3}
  - {name: jp, type: prismatic, parent: ground, child: post, origin: {xyz: [0.55, 0.45, 0]}, axis: [1, 0, 0], coordinate: q4}
inputs: [q1, q2, q3, q4]
proximity:
  - {a: l3, b: ground, margin: 0.3, stiffness: 20, delta: 0.1}
  - {a: l2, b: post, margin: 0.4, stiffness: 10, delta: 0.1}
  - {a: post, b: l3, margin: 0.4, stiffness: 10, delta: 0.1}
"#;
    let m = compile_str(text, "arm3.yaml").unwrap();
    let mut rng = Lcg(5);
    let mut checked = 0;
    let mut d = Data::new(&m);
    for _ in 0..2000 {
        let q = vec![
            rng.range(-0.5, 1.0),
            rng.range(0.0, 1.2),
            rng.range(-1.0, 1.0),
            rng.range(-0.3, 0.3),
        ];
        // Every pair inside its margin and none touching.
        d.update_values(&m, &q);
        let inside = m.proximity.iter().all(|pr| {
            proximity(&m, &d, pr.a, pr.b)
                .is_some_and(|p| p.distance > 0.01 && p.distance < pr.margin)
        });
        if inside {
            check_fd(&m, &q);
            checked += 1;
            if checked == 8 {
                break;
            }
        }
    }
    assert_eq!(
        checked, 8,
        "found too few configurations with every pair inside its margin"
    );
}

/// The loader on the path that lowers the boom onto the carriage:
/// y(s) = y0 + s (y1 − y0), solved for q by forward kinematics.
fn loader_path(m: &Model, ss: &[f64]) -> Vec<Vec<f64>> {
    let y0 = [0.0, 2.0, 5f64.sqrt(), 0.5, 1.1725];
    let y1 = [0.0, 3.0, 2.05, 0.5, 1.1725];
    let mut fk = ForwardKinematics::new(m, &m.q_guess);
    let mut out = Vec::new();
    // Continuation in fine steps so the warm start stays on the branch.
    let mut s_prev = 0.0f64;
    for &s in ss {
        let n = ((s - s_prev).abs() / 0.01).ceil().max(1.0) as usize;
        for j in 1..=n {
            let si = s_prev + (s - s_prev) * j as f64 / n as f64;
            let y: Vec<f64> = (0..5).map(|k| y0[k] + si * (y1[k] - y0[k])).collect();
            fk.solve(m, &y).expect("the path is regular");
        }
        s_prev = s;
        out.push(fk.q.as_slice().to_vec());
    }
    out
}

#[test]
fn loader_bucket_and_carriage() {
    let m = load("material_loader.yaml");
    let (bucket, carriage) = (m.body("bucket").unwrap(), m.body("carriage").unwrap());
    assert_eq!(m.proximity.len(), 1);
    assert_eq!((m.proximity[0].a, m.proximity[0].b), (bucket, carriage));
    let mut data = Data::new(&m);
    let mut p = DVector::zeros(m.nq());
    // Far away at q0: no force.
    data.update_jacobians(&m, &m.q_guess);
    let far = proximity(&m, &data, bucket, carriage).unwrap();
    assert!(far.distance > 2.0, "{far:?}");
    let v = proximity_generalized_forces(&m, &data, &mut p);
    assert_eq!(v, 0.0);
    assert!(p.iter().all(|x| *x == 0.0));
    // Within the margin: a force that pushes the bucket away from the carriage.
    let q = loader_path(&m, &[0.975]).remove(0);
    data.update_jacobians(&m, &q);
    let mut grad = DVector::zeros(m.nq());
    let near = distance_gradient(&m, &data, bucket, carriage, &mut grad).unwrap();
    assert!(near.distance > 0.0 && near.distance < 0.05, "{near:?}");
    // The normal from the bucket to the carriage points to −x (the carriage is on
    // the left of the bucket here).
    assert!(near.normal[0] < -0.99, "{near:?}");
    proximity_generalized_forces(&m, &data, &mut p);
    let f = pair_force(&m.proximity[0], near.distance);
    assert!(f > 100.0);
    // ∇_q d · P = f |∇_q d|² > 0: the force increases the distance.
    let rate = grad.dot(&p);
    assert!(rate > 0.0);
    assert!((rate - f * grad.norm_squared()).abs() < 1e-9 * rate);
    // and it is −∂V/∂q
    check_fd(&m, &q);
    // The URDF loader gives the same force.
    let u = compound::description::urdf::load_urdf(model_path("material_loader.urdf")).unwrap();
    let mut du = Data::new(&u);
    du.update_jacobians(&u, &q);
    let mut pu = DVector::zeros(u.nq());
    proximity_generalized_forces(&u, &du, &mut pu);
    assert!((&pu - &p).amax() < 1e-9 * p.amax(), "{pu} vs {p}");
}

#[test]
fn loader_collision_check_reports_the_first_contact() {
    let m = load("material_loader.yaml");
    let (bucket, carriage) = (m.body("bucket").unwrap(), m.body("carriage").unwrap());
    // 2 s sweep sampled every 0.05 s: s = t / 2.
    let t: Vec<f64> = (0..=40).map(|i| i as f64 * 0.05).collect();
    let ss: Vec<f64> = t.iter().map(|t| t / 2.0).collect();
    let q = loader_path(&m, &ss);
    let c = check_collisions(&m, &t, &q)
        .unwrap()
        .expect("the sweep hits the carriage");
    assert_eq!((c.body_a, c.body_b, c.pair), (bucket, carriage, 0));
    assert!(c.penetration >= 0.0);
    let t_before = c.t_before.unwrap();
    assert!((c.t - t_before - 0.05).abs() < 1e-12);
    // The true first contact time by bisection on d(t) along the same path.
    let d_at = |tt: f64| {
        let q = loader_path(&m, &[tt / 2.0]).remove(0);
        proximity_at(&m, &q, bucket, carriage).unwrap().distance
    };
    assert!(d_at(t_before) > 0.0 && d_at(c.t) <= 0.0);
    let (mut lo, mut hi) = (0.0, c.t);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if d_at(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    assert!(
        hi > t_before && hi <= c.t,
        "contact at {hi}, reported in ({t_before}, {}]",
        c.t
    );
    assert!((c.t - hi) <= 0.05);
    assert!((c.penetration + d_at(c.t)).abs() < 1e-10);
    // Stopping the sweep before the contact: none.
    assert_eq!(
        check_collisions(&m, &t[..c.index], &q[..c.index]).unwrap(),
        None
    );
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let m = load("material_loader.yaml");
    assert!(check_collisions(&m, &[0.0, 1.0], std::slice::from_ref(&m.q_guess)).is_err());
    assert!(check_collisions(&m, &[0.0], &[vec![0.0; 3]]).is_err());
    assert_eq!(check_collisions(&m, &[], &[]).unwrap(), None);
    // Out-of-range bodies, wrong q, non-finite q, bodies without geometry: None.
    assert!(proximity_at(&m, &m.q_guess, BodyId(1), BodyId(99)).is_none());
    assert!(proximity_at(&m, &[0.0; 3], BodyId(1), BodyId(2)).is_none());
    let mut q = m.q_guess.clone();
    q[0] = f64::NAN;
    assert!(proximity_at(&m, &q, BodyId(1), BodyId(2)).is_none());
    assert!(proximity_at(&m, &m.q_guess, BodyId::GROUND, BodyId(2)).is_none());
}
