//! Dynamics benchmarks on the material loader and the four-bar (issue 4 §7).
//!
//! - one right-hand-side evaluation (M, S, Q^A, forces, acceleration solve) of the
//!   loader in each formulation (Baumgarte DAE, input space, operational space) at
//!   q0 with a consistent nonzero velocity, and of the four-bar in the Baumgarte form;
//! - the 3-s loader free fall (§5.1) at dt = 1 ms, whole run, RK4 and the paper's
//!   scheme, Baumgarte formulation;
//! - a closed-form loader dynamics written only here (M, S, Q^A, Φ, Φ_q, Φ''[q̇, q̇]
//!   derived by hand for this planar machine, and the same Baumgarte KKT solve with a
//!   small hand-coded dense elimination): the baseline of what the physics costs.
//!   Before any timing it is checked against `Dynamics::update`, `Data` and
//!   `BaumgarteSystem::rhs` at random states (panics on disagreement beyond 1e-10).
//!
//! Before the criterion groups, the bench prints ns per evaluation, the ratios
//! generic / hand-written measured interleaved in the same run, and the targets: generic
//! operational-space evaluation ≤ 3x the hand-written one, four-bar Baumgarte
//! evaluation ≤ 2 µs.

use compound::dynamics::forces::{ForceElement, Forces};
use compound::dynamics::Dynamics;
use compound::formulation::{
    qdot_from_input_velocity, BaumgarteSystem, FormulationKind, InputSpaceSystem,
    OperationalSpaceSystem,
};
use compound::integrate::OdeSystem;
use compound::simulation::{simulate, IntegratorSpec, SimulationOptions, Trajectory};
use compound::{load_model, Data, Model};
use criterion::{criterion_group, Criterion, SamplingMode};
use std::hint::black_box;
use std::time::{Duration, Instant};

// ---------------------------------------------------------------------------
// Models, forces, states

fn model(file: &str) -> Model {
    load_model(format!("{}/models/{file}", env!("CARGO_MANIFEST_DIR"))).expect("model")
}

/// Free-fall forces (§5.1): structural limits K = 100, δ = 0.01, and −10 M q̇.
fn free_fall_forces(model: &Model) -> Forces {
    Forces {
        elements: vec![
            Forces::limits_from_model(model, LIMIT_K, LIMIT_DELTA),
            ForceElement::KineticDamping { c: DAMPING },
        ],
    }
}

/// The loader's representative state: q0 and q̇0 = f'(y0) ẏ0.
fn loader_state(model: &Model) -> (Vec<f64>, Vec<f64>) {
    let q0 = model.q_guess.clone();
    let qd0 = qdot_from_input_velocity(model, &q0, &[0.3, 0.5, -0.4, 0.2, 0.1]).expect("q̇0");
    (q0, qd0)
}

/// The four-bar at its q0 with the crank turning at 1 rad/s.
fn four_bar_state(model: &Model) -> (Vec<f64>, Vec<f64>) {
    let q0 = model.q_guess.clone();
    let qd0 = qdot_from_input_velocity(model, &q0, &[1.0]).expect("q̇0");
    (q0, qd0)
}

fn free_fall_options(integrator: IntegratorSpec) -> SimulationOptions {
    SimulationOptions {
        formulation: FormulationKind::Baumgarte,
        integrator,
        duration: 3.0,
        record_dt: 0.01,
        alpha: ALPHA,
        beta: BETA,
        project: false,
    }
}

fn free_fall(model: &Model, forces: &Forces, integrator: IntegratorSpec) -> Trajectory {
    let q0 = model.q_guess.clone();
    let qd0 = vec![0.0; model.nq()];
    simulate(
        model,
        forces,
        &q0,
        &qd0,
        &free_fall_options(integrator),
        &mut |_| {},
    )
    .expect("free fall")
}

// ---------------------------------------------------------------------------
// Hand-written closed-form loader dynamics (reference data of
// docs/material_loader.md; q = (q1, …, q7) at indices 0…6).
//
// Planar machine, e = e(q4) = (cos q4, sin q4), e⊥ = (−sin q4, cos q4), A2 = (q1, q2).
// Centres of mass and angles:
//   carriage (q1, 0.3), 0;  lift A2, 0;  boom A2 + 1·e, q4;
//   stick A2 + (q5 + 1) e, q4;  slider C = A2 + (q5 + q6) e, q4;
//   bucket B2 + R(φ) b with B2 = A2 + (q5 + 2) e, φ = q4 + q7, b = (0.3, −0.2).
// With d = R(φ) b, d⊥ = (−d_y, d_x): e·d = b_x cos q7 − b_y sin q7,
// e⊥·d = b_x sin q7 + b_y cos q7, e·d⊥ = −e⊥·d, e⊥·d⊥ = e·d.
// Velocity-product accelerations J̇_v q̇ (q̈ = 0):
//   boom −q̇4² e;  stick 2 q̇5 q̇4 e⊥ − (q5 + 1) q̇4² e;
//   slider 2 (q̇5 + q̇6) q̇4 e⊥ − (q5 + q6) q̇4² e;
//   bucket 2 q̇5 q̇4 e⊥ − (q5 + 2) q̇4² e − φ̇² d.
// Angular velocities are linear in q̇ with constant Jacobians (J̇_ω = 0) and the
// gyroscopic term ω × Iω vanishes in the plane, so S is purely translational.
// Constraints: Φ1 = ½(|A3 − A1|² − q3²) = ½(1 + q2² + 2 q2 sin q4 − q3²);
// Φ2 = ½(|D2 − C|² − L_CD²) with D2 − C = u e + h n(φ), u = 2 − q6, h = 0.5,
// n(φ) = (−sin φ, cos φ), e·n = −sin q7: Φ2 = ½(u² + h² − 2 u h sin q7 − L_CD²).

const K: usize = 7;
const NC: usize = 2;
const NK: usize = K + NC;

const M_CARRIAGE: f64 = 20.0;
const M_LIFT: f64 = 4.0;
const M_BOOM: f64 = 8.0;
const M_STICK: f64 = 5.0;
const M_SLIDER: f64 = 1.0;
const M_BUCKET: f64 = 6.0;
const I_BOOM: f64 = 8.0 * 4.0 / 12.0;
const I_STICK: f64 = 5.0 * 4.0 / 12.0;
const I_SLIDER: f64 = 0.01;
const I_BUCKET: f64 = 0.4;
/// Bucket centre of mass in the bucket frame.
const BX: f64 = 0.3;
const BY: f64 = -0.2;
/// s_A2A3, L3 (B1 to B2), s_D1D2.
const S_A2A3: f64 = 1.0;
const L3: f64 = 2.0;
const H_D2: f64 = 0.5;
const G: f64 = 9.81;
/// L_CD² = 0.8275² + 0.5².
const L_CD2: f64 = 0.8275 * 0.8275 + 0.5 * 0.5;

const LIMIT_K: f64 = 100.0;
const LIMIT_DELTA: f64 = 0.01;
const DAMPING: f64 = 10.0;
const ALPHA: f64 = 100.0;
const BETA: f64 = 20.0;
/// (coordinate index, lo, hi) of the structural limits.
const LIMITS: [(usize, f64, f64); 5] = [
    (0, -1.0, 1.0),
    (1, 1.0, 3.0),
    (2, 1.5, 2.9),
    (4, 0.2, 1.5),
    (5, 0.8, 1.45),
];

/// Closed-form terms at (q, q̇).
#[derive(Debug, Clone, Default)]
struct LoaderTerms {
    m: [[f64; K]; K],
    s: [f64; K],
    qa: [f64; K],
    phi: [f64; NC],
    phi_q: [[f64; K]; NC],
    phi_dd: [f64; NC],
}

/// M(q), S(q, q̇), Q^A(q), Φ, Φ_q, Φ''[q̇, q̇] of the loader in closed form.
#[inline(never)]
fn loader_terms(q: &[f64; K], qd: &[f64; K], t: &mut LoaderTerms) {
    let (s4, c4) = q[3].sin_cos();
    let (s7, c7) = q[6].sin_cos();
    let (sp, cp) = (q[3] + q[6]).sin_cos();
    let e = [c4, s4];
    let ep = [-s4, c4];
    let d = [BX * cp - BY * sp, BX * sp + BY * cp];
    let ed = BX * c7 - BY * s7; // e·d
    let epd = BX * s7 + BY * c7; // e⊥·d
    let dd = BX * BX + BY * BY; // |d|²
    let rho_b = S_A2A3; // boom COM at 1 along e
    let rho_s = q[4] + 1.0; // stick COM
    let rho_c = q[4] + q[5]; // slider C
    let rho_k = q[4] + L3; // bucket pivot B2
    let m_tel = M_STICK + M_SLIDER + M_BUCKET; // bodies moving with q5
                                               // first moment about A2 along e of the bodies turning with q4 (bucket at B2)
    let w = M_BOOM * rho_b + M_STICK * rho_s + M_SLIDER * rho_c + M_BUCKET * rho_k;

    // M = Σ m J_vᵀ J_v + I J_ωᵀ J_ω (upper triangle, then mirrored).
    let m = &mut t.m;
    *m = [[0.0; K]; K];
    m[0][0] = M_CARRIAGE + M_LIFT + M_BOOM + m_tel;
    m[1][1] = M_LIFT + M_BOOM + m_tel;
    m[0][3] = -s4 * w - M_BUCKET * d[1];
    m[1][3] = c4 * w + M_BUCKET * d[0];
    m[0][4] = m_tel * c4;
    m[1][4] = m_tel * s4;
    m[0][5] = M_SLIDER * c4;
    m[1][5] = M_SLIDER * s4;
    m[0][6] = -M_BUCKET * d[1];
    m[1][6] = M_BUCKET * d[0];
    m[3][3] = M_BOOM * rho_b * rho_b
        + M_STICK * rho_s * rho_s
        + M_SLIDER * rho_c * rho_c
        + M_BUCKET * (rho_k * rho_k + 2.0 * rho_k * ed + dd)
        + I_BOOM
        + I_STICK
        + I_SLIDER
        + I_BUCKET;
    m[3][4] = -M_BUCKET * epd;
    m[3][6] = M_BUCKET * (rho_k * ed + dd) + I_BUCKET;
    m[4][4] = m_tel;
    m[4][5] = M_SLIDER;
    m[4][6] = -M_BUCKET * epd;
    m[5][5] = M_SLIDER;
    m[6][6] = M_BUCKET * dd + I_BUCKET;
    for i in 0..K {
        for j in 0..i {
            m[i][j] = m[j][i];
        }
    }

    // S = −Σ m J_vᵀ (J̇_v q̇).
    let (qd4, qd5, qd6) = (qd[3], qd[4], qd[5]);
    let phid = qd[3] + qd[6];
    let w4 = qd4 * qd4;
    let p2 = phid * phid;
    // Σ m J̇_v q̇ = a_e e + a_p e⊥ − m_bucket φ̇² d
    let a_e = -w4 * w;
    let a_p = 2.0 * qd4 * (M_STICK * qd5 + M_SLIDER * (qd5 + qd6) + M_BUCKET * qd5);
    let sum = [
        a_e * e[0] + a_p * ep[0] - M_BUCKET * p2 * d[0],
        a_e * e[1] + a_p * ep[1] - M_BUCKET * p2 * d[1],
    ];
    let s = &mut t.s;
    s[0] = -sum[0];
    s[1] = -sum[1];
    s[2] = 0.0;
    // q4 column: boom ρ_b e⊥ (e⊥·a = 0), stick ρ_s e⊥, slider ρ_c e⊥, bucket ρ_k e⊥ + d⊥
    s[3] = -(M_STICK * rho_s * 2.0 * qd5 * qd4
        + M_SLIDER * rho_c * 2.0 * (qd5 + qd6) * qd4
        + M_BUCKET * (2.0 * qd5 * qd4 * (rho_k + ed) + rho_k * epd * (w4 - p2)));
    // q5 column: e for stick, slider, bucket
    s[4] = M_STICK * rho_s * w4 + M_SLIDER * rho_c * w4 + M_BUCKET * (rho_k * w4 + p2 * ed);
    // q6 column: e for the slider
    s[5] = M_SLIDER * rho_c * w4;
    // q7 column: d⊥ for the bucket
    s[6] = -M_BUCKET * (2.0 * qd5 * qd4 * ed + rho_k * w4 * epd);

    // Q^A = Σ m J_vᵀ g, g = (0, −G): only the y components of the COM columns.
    t.qa = [
        0.0,
        -G * (M_LIFT + M_BOOM + m_tel),
        0.0,
        -G * (c4 * w + M_BUCKET * d[0]),
        -G * m_tel * s4,
        -G * M_SLIDER * s4,
        -G * M_BUCKET * d[0],
    ];

    // Constraints.
    let (q2, q3) = (q[1], q[2]);
    let (qd2, qd3, qd7) = (qd[1], qd[2], qd[6]);
    t.phi[0] = 0.5 * (S_A2A3 * S_A2A3 + q2 * q2 + 2.0 * S_A2A3 * q2 * s4 - q3 * q3);
    t.phi_q[0] = [0.0, q2 + S_A2A3 * s4, -q3, S_A2A3 * q2 * c4, 0.0, 0.0, 0.0];
    t.phi_dd[0] = qd2 * qd2 + 2.0 * S_A2A3 * c4 * qd2 * qd4 - S_A2A3 * q2 * s4 * w4 - qd3 * qd3;
    let u = L3 - q[5];
    t.phi[1] = 0.5 * (u * u + H_D2 * H_D2 - 2.0 * u * H_D2 * s7 - L_CD2);
    t.phi_q[1] = [0.0, 0.0, 0.0, 0.0, 0.0, -(u - H_D2 * s7), -u * H_D2 * c7];
    t.phi_dd[1] = qd6 * qd6 + 2.0 * H_D2 * c7 * qd6 * qd7 + u * H_D2 * s7 * qd7 * qd7;
}

/// Solve a x = b in place (Gaussian elimination, partial pivoting); false if singular.
#[inline]
fn dense_solve<const N: usize>(a: &mut [[f64; N]; N], b: &mut [f64; N]) -> bool {
    for c in 0..N {
        let mut p = c;
        let mut best = a[c][c].abs();
        for r in c + 1..N {
            if a[r][c].abs() > best {
                best = a[r][c].abs();
                p = r;
            }
        }
        if best == 0.0 {
            return false;
        }
        if p != c {
            a.swap(p, c);
            b.swap(p, c);
        }
        let inv = 1.0 / a[c][c];
        for r in c + 1..N {
            let f = a[r][c] * inv;
            if f != 0.0 {
                for j in c + 1..N {
                    a[r][j] -= f * a[c][j];
                }
                b[r] -= f * b[c];
            }
        }
    }
    for c in (0..N).rev() {
        let mut v = b[c];
        for j in c + 1..N {
            v -= a[c][j] * b[j];
        }
        b[c] = v / a[c][c];
    }
    true
}

/// The hand-written Baumgarte right-hand side: closed-form terms, the free-fall
/// forces (limits, −c M q̇) and [M Φ_qᵀ; Φ_q 0][q̈; λ] = [S + Q^A + P; −(Φ'' + αΦ + βΦ_q q̇)].
#[inline(never)]
fn hand_baumgarte_qdd(
    q: &[f64; K],
    qd: &[f64; K],
    t: &mut LoaderTerms,
    qdd: &mut [f64; K],
) -> bool {
    loader_terms(q, qd, t);
    let mut a = [[0.0; NK]; NK];
    let mut b = [0.0; NK];
    for i in 0..K {
        let mut mqd = 0.0;
        for j in 0..K {
            a[i][j] = t.m[i][j];
            mqd += t.m[i][j] * qd[j];
        }
        b[i] = t.s[i] + t.qa[i] - DAMPING * mqd;
    }
    for &(i, lo, hi) in &LIMITS {
        b[i] += LIMIT_K * (((lo - q[i]) / LIMIT_DELTA).exp() - ((q[i] - hi) / LIMIT_DELTA).exp());
    }
    for r in 0..NC {
        let mut phid = 0.0;
        for j in 0..K {
            a[K + r][j] = t.phi_q[r][j];
            a[j][K + r] = t.phi_q[r][j];
            phid += t.phi_q[r][j] * qd[j];
        }
        b[K + r] = -(t.phi_dd[r] + ALPHA * t.phi[r] + BETA * phid);
    }
    if !dense_solve(&mut a, &mut b) {
        return false;
    }
    qdd.copy_from_slice(&b[..K]);
    true
}

// ---------------------------------------------------------------------------
// Verification of the closed form against the library

/// A small deterministic generator (SplitMix64) for the random states.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [−1, 1).
    fn sym(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

const TOL: f64 = 1e-10;

/// Largest |a − b| scaled by max(1, max |b|); panics with a clear message beyond TOL.
fn check(what: &str, state: usize, a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(1.0_f64, |s, x| s.max(x.abs()));
    let (mut worst, mut at) = (0.0_f64, 0);
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        let e = (x - y).abs() / scale;
        if e > worst || e.is_nan() {
            worst = e;
            at = i;
        }
    }
    if worst.is_nan() || worst > TOL {
        panic!(
            "closed-form loader dynamics disagrees with the library at state #{state}: \
             {what}[{at}] hand-written = {:.15e}, library = {:.15e} \
             (relative error {worst:.3e} > {TOL:e})\n  hand-written: {a:?}\n  library:      {b:?}",
            a[at], b[at]
        );
    }
    worst
}

/// Verify M, S, Q^A, Φ, Φ_q, Φ'' and the Baumgarte q̈ at `n` random states (and at the
/// benchmark state); returns the largest scaled error of each quantity.
fn verify_closed_form(model: &Model, forces: &Forces, n: usize) -> [f64; 7] {
    let names: Vec<&str> = model.coordinates.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        ["q1", "q2", "q3", "q4", "q5", "q6", "q7"],
        "loader coordinate order"
    );
    assert_eq!((model.nq(), model.nc()), (K, NC), "loader dimensions");
    let (q0, qd0) = loader_state(model);
    let mut rng = Rng(0x5EED_10AD_E4D1_u64);
    let mut data = Data::new(model);
    let mut dynamics = Dynamics::new(model);
    let mut sys = BaumgarteSystem::new(model, forces);
    let mut terms = LoaderTerms::default();
    let mut worst = [0.0_f64; 7];
    let mut x = vec![0.0; 2 * K];
    let mut dxdt = vec![0.0; 2 * K];
    for state in 0..=n {
        let (mut q, mut qd) = ([0.0; K], [0.0; K]);
        if state == 0 {
            q.copy_from_slice(&q0);
            qd.copy_from_slice(&qd0);
        } else {
            // Inside the limits (the springs stay moderate) and off the constraint
            // manifold (Φ ≠ 0 exercises the αΦ term); the last state pushes q1 and q5
            // 1 cm past a limit (springs of ~270 N act).
            q = [
                0.8 * rng.sym(),
                2.0 + 0.8 * rng.sym(),
                2.2 + 0.5 * rng.sym(),
                0.8 * rng.sym(),
                0.85 + 0.5 * rng.sym(),
                1.12 + 0.25 * rng.sym(),
                1.0 * rng.sym(),
            ];
            for v in qd.iter_mut() {
                *v = 1.5 * rng.sym();
            }
            if state == n {
                q[0] = 1.01;
                q[4] = 0.19;
            }
        }
        dynamics.update(model, &mut data, &q, &qd);
        loader_terms(&q, &qd, &mut terms);
        let m_hand: Vec<f64> = terms.m.iter().flatten().copied().collect();
        let m_lib: Vec<f64> = (0..K)
            .flat_map(|i| (0..K).map(move |j| (i, j)))
            .map(|(i, j)| dynamics.m[(i, j)])
            .collect();
        let phiq_hand: Vec<f64> = terms.phi_q.iter().flatten().copied().collect();
        let phiq_lib: Vec<f64> = (0..NC)
            .flat_map(|i| (0..K).map(move |j| (i, j)))
            .map(|(i, j)| data.phi_q[(i, j)])
            .collect();
        worst[0] = worst[0].max(check("M", state, &m_hand, &m_lib));
        worst[1] = worst[1].max(check(
            "S",
            state,
            &terms.s,
            dynamics.velocity_product.as_slice(),
        ));
        worst[2] = worst[2].max(check("Q^A", state, &terms.qa, dynamics.qa.as_slice()));
        worst[3] = worst[3].max(check("Φ", state, &terms.phi, data.phi.as_slice()));
        worst[4] = worst[4].max(check("Φ_q", state, &phiq_hand, &phiq_lib));
        worst[5] = worst[5].max(check("Φ''", state, &terms.phi_dd, data.phi_dd.as_slice()));
        let mut qdd = [0.0; K];
        assert!(
            hand_baumgarte_qdd(&q, &qd, &mut terms, &mut qdd),
            "hand-written KKT matrix singular at state #{state}"
        );
        x[..K].copy_from_slice(&q);
        x[K..].copy_from_slice(&qd);
        sys.rhs(0.0, &x, &mut dxdt)
            .unwrap_or_else(|e| panic!("BaumgarteSystem::rhs failed at state #{state}: {e}"));
        worst[6] = worst[6].max(check("q̈ (Baumgarte)", state, &qdd, &dxdt[K..]));
    }
    worst
}

// ---------------------------------------------------------------------------
// Timing report

/// Best of 5 batches of n/5 calls after a warm-up, in ns per call (the minimum is the
/// least disturbed by other processes sharing the cores).
fn time_per_call(mut f: impl FnMut(), n: usize) -> f64 {
    for _ in 0..n / 10 {
        f();
    }
    let batch = (n / 5).max(1);
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let t = Instant::now();
        for _ in 0..batch {
            f();
        }
        best = best.min(t.elapsed().as_secs_f64() * 1e9 / batch as f64);
    }
    best
}

/// Per-call times (ns) of several functions measured interleaved: after a warm-up,
/// 25 rounds each timing one batch of every function in turn, the minimum over the
/// rounds per function. The machine's speed drifts by up to 2× within minutes, so
/// functions compared by a ratio are timed in the same rounds, not one after the
/// other.
fn time_interleaved(fs: &mut [&mut dyn FnMut()], n: usize) -> Vec<f64> {
    for f in fs.iter_mut() {
        for _ in 0..n / 10 {
            f();
        }
    }
    let batch = (n / 25).max(1);
    let mut best = vec![f64::INFINITY; fs.len()];
    for _ in 0..25 {
        for (f, b) in fs.iter_mut().zip(best.iter_mut()) {
            let t = Instant::now();
            for _ in 0..batch {
                f();
            }
            *b = b.min(t.elapsed().as_secs_f64() * 1e9 / batch as f64);
        }
    }
    best
}

/// Busy fraction of all cores over `ms` milliseconds while this process sleeps (so it
/// is the other processes' share), from /proc/stat; None where unavailable.
fn others_busy(ms: u64) -> Option<f64> {
    fn sample() -> Option<(u64, u64)> {
        let stat = std::fs::read_to_string("/proc/stat").ok()?;
        let cpu: Vec<u64> = stat
            .lines()
            .next()?
            .split_whitespace()
            .skip(1)
            .filter_map(|x| x.parse().ok())
            .collect();
        let idle = cpu.get(3)? + cpu.get(4).unwrap_or(&0);
        Some((idle, cpu.iter().sum()))
    }
    let (i0, t0) = sample()?;
    std::thread::sleep(Duration::from_millis(ms));
    let (i1, t1) = sample()?;
    let dt = t1.saturating_sub(t0).max(1);
    Some(1.0 - i1.saturating_sub(i0) as f64 / dt as f64)
}

/// A line on the machine's load, to judge the noise of the numbers.
fn machine_load() -> String {
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let load = std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next().map(str::to_owned))
        .unwrap_or_else(|| "?".into());
    let busy = others_busy(1000).map_or("?".into(), |b| format!("{:.0}%", 100.0 * b));
    format!(
        "{cores} cores; other processes kept {busy} of them busy over the last 1 s \
         (1-min load average {load}); if that is well above 0%, the numbers are noisy"
    )
}

/// Per-call times of the loader's right-hand sides, generic and hand-written (ns).
struct LoaderTimes {
    hand: f64,
    baumgarte: f64,
    input: f64,
    operational: f64,
}

/// The three generic formulations and the hand-written closed form at the same state.
fn time_loader_formulations(loader: &Model, forces: &Forces, n: usize) -> LoaderTimes {
    let (q0, qd0) = loader_state(loader);
    let mut bs = BaumgarteSystem::new(loader, forces);
    let xb = bs.initial_state(&q0, &qd0);
    let mut db = vec![0.0; xb.len()];
    let mut is = InputSpaceSystem::new(loader, forces, &q0);
    let xi = is.initial_state(&q0, &qd0);
    let mut di = vec![0.0; xi.len()];
    let mut os = OperationalSpaceSystem::new(loader, forces, &q0).expect("chart");
    let xo = os.initial_state(&q0, &qd0);
    let mut dox = vec![0.0; xo.len()];
    let (mut qa, mut qda) = ([0.0; K], [0.0; K]);
    qa.copy_from_slice(&q0);
    qda.copy_from_slice(&qd0);
    let mut terms = LoaderTerms::default();
    let mut qdd = [0.0; K];
    let t = time_interleaved(
        &mut [
            &mut || bs.rhs(0.0, black_box(&xb), &mut db).expect("rhs"),
            &mut || is.rhs(0.0, black_box(&xi), &mut di).expect("rhs"),
            &mut || os.rhs(0.0, black_box(&xo), &mut dox).expect("rhs"),
            &mut || {
                black_box(hand_baumgarte_qdd(
                    black_box(&qa),
                    black_box(&qda),
                    &mut terms,
                    &mut qdd,
                ));
            },
        ],
        n,
    );
    LoaderTimes {
        baumgarte: t[0],
        input: t[1],
        operational: t[2],
        hand: t[3],
    }
}

/// The stages of the generic Baumgarte right-hand side, as `BaumgarteSystem` runs
/// them (kinematic Jacobians, second-order pass, CRBA + RNEA, forces, structured
/// solve), against the hand-written terms and the hand-coded dense solve.
fn report_loader_stages(loader: &Model, forces: &Forces, n: usize) {
    let (q0, qd0) = loader_state(loader);
    let (mut qa, mut qda) = ([0.0; K], [0.0; K]);
    qa.copy_from_slice(&q0);
    qda.copy_from_slice(&qd0);
    let mut terms = LoaderTerms::default();
    let t_hand_terms = time_per_call(
        || {
            loader_terms(black_box(&qa), black_box(&qda), &mut terms);
            black_box(&terms);
        },
        n,
    );
    let mut data = Data::new(loader);
    let mut dynamics = Dynamics::new(loader);
    let t_jac = time_per_call(
        || data.update_kinematic_jacobians(loader, black_box(&q0)),
        n,
    );
    let t_2nd = time_per_call(
        || data.update_second_order(loader, black_box(&q0), black_box(&qd0)),
        n,
    );
    let t_asm = time_per_call(
        || dynamics.assemble_at(loader, black_box(&q0), black_box(&qd0)),
        n,
    );
    let mut p = nalgebra::DVector::zeros(K);
    let t_forces = time_per_call(
        || {
            forces
                .generalized(loader, 0.0, black_box(&q0), &qd0, &data, &dynamics, &mut p)
                .expect("forces")
        },
        n,
    );
    let f = nalgebra::DVector::from_fn(K, |i, _| 1.0 + i as f64);
    let g = nalgebra::DVector::from_fn(NC, |i, _| 1.0 - i as f64);
    let (mut x, mut lambda) = (vec![0.0; K], nalgebra::DVector::zeros(NC));
    let mut solver = compound::dynamics::constrained::ConstrainedSolve::for_model(loader);
    let t_solve = time_per_call(
        || {
            solver
                .solve(&dynamics.m, &data.phi_q, &f, &g, &mut x, &mut lambda)
                .expect("solve")
        },
        n,
    );
    let mut kkt_a = [[0.0; NK]; NK];
    for (i, row) in kkt_a.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = match (i < K, j < K) {
                (true, true) => dynamics.m[(i, j)],
                (false, true) => data.phi_q[(i - K, j)],
                (true, false) => data.phi_q[(j - K, i)],
                (false, false) => 0.0,
            };
        }
    }
    let kkt_b: [f64; NK] = std::array::from_fn(|i| 1.0 + i as f64);
    let t_hand_solve = time_per_call(
        || {
            let mut a = black_box(kkt_a);
            let mut b = kkt_b;
            black_box(dense_solve(&mut a, &mut b));
            black_box(b);
        },
        n,
    );
    eprintln!(
        "   generic Baumgarte rhs = kinematic Jacobian pass (Φ_q, r_q, s_q) {t_jac:.1} ns + second-order pass {t_2nd:.1} ns + M, S, Q^A (CRBA, RNEA) {t_asm:.1} ns + forces {t_forces:.1} ns + structured solve {t_solve:.1} ns + fill"
    );
    eprintln!(
        "   hand-written: M, S, Q^A, Φ, Φ_q, Φ'' {t_hand_terms:.1} ns; dense solve of the same 9×9 system {t_hand_solve:.1} ns"
    );
}

/// The four-bar's Baumgarte right-hand side under gravity (ns).
fn time_four_bar(n: usize) -> f64 {
    let fb = model("four_bar.yaml");
    let fb_forces = Forces::default();
    let (fq0, fqd0) = four_bar_state(&fb);
    let mut fs = BaumgarteSystem::new(&fb, &fb_forces);
    let xf = fs.initial_state(&fq0, &fqd0);
    let mut df = vec![0.0; xf.len()];
    time_per_call(|| fs.rhs(0.0, black_box(&xf), &mut df).expect("rhs"), n)
}

/// Whole free-fall runs of the loader, RK4 and the paper's scheme (best of 3).
fn report_free_fall(loader: &Model, forces: &Forces) {
    let run = |spec: IntegratorSpec| {
        let mut best = f64::INFINITY;
        let mut traj = Trajectory::default();
        for _ in 0..3 {
            let t = Instant::now();
            traj = free_fall(loader, forces, spec);
            best = best.min(t.elapsed().as_secs_f64());
        }
        (best, traj)
    };
    let (t_rk4, tr_rk4) = run(IntegratorSpec::Rk4 { dt: 1e-3 });
    let (t_paper, tr_paper) = run(IntegratorSpec::Paper { dt: 1e-3 });
    eprintln!("== loader free fall (§5.1), 3 s at dt = 1 ms, Baumgarte DAE, whole run (best of 3)");
    for (name, t, tr) in [
        ("RK4", t_rk4, &tr_rk4),
        ("paper scheme", t_paper, &tr_paper),
    ] {
        let s = &tr.stats;
        eprintln!(
            "{name:<13} {:8.2} ms   {} steps, {} rhs evaluations, {:.0} ns/step, {:.0} ns/rhs; final |Φ| = {:.1e}",
            t * 1e3,
            s.steps,
            s.rhs_evals,
            t * 1e9 / s.steps.max(1) as f64,
            t * 1e9 / s.rhs_evals.max(1) as f64,
            tr.residual.last().copied().unwrap_or(f64::NAN)
        );
    }
}

/// The same-run report: the closed form verified, the loader's right-hand sides
/// against it (issue target: each ≤ 2× the hand-written one) with the stages of
/// the Baumgarte one, the four-bar, and whole free-fall runs.
fn report() {
    eprintln!("== machine: {}", machine_load());
    let loader = model("material_loader.yaml");
    let forces = free_fall_forces(&loader);
    let worst = verify_closed_form(&loader, &forces, 20);
    eprintln!(
        "== closed-form loader dynamics verified against the library at q0 and 20 random states"
    );
    eprintln!(
        "   largest relative error: M {:.1e}, S {:.1e}, Q^A {:.1e}, Φ {:.1e}, Φ_q {:.1e}, Φ'' {:.1e}, q̈ {:.1e} (tolerance {TOL:e})",
        worst[0], worst[1], worst[2], worst[3], worst[4], worst[5], worst[6]
    );
    let n = 100_000;
    let t = time_loader_formulations(&loader, &forces, n);
    eprintln!("== loader dynamics, one right-hand-side evaluation (M, S, Q^A, forces, accelerations), measured in this run");
    eprintln!("   state: q0, q̇0 = f'(y0)(0.3, 0.5, −0.4, 0.2, 0.1); forces: limits K = 100, δ = 0.01, −10 M q̇; interleaved, best of 25 rounds");
    eprintln!(
        "hand-written closed form, Baumgarte KKT      {:8.1} ns",
        t.hand
    );
    for (name, v) in [
        ("generic Baumgarte DAE           ", t.baumgarte),
        ("generic input space (4.23)      ", t.input),
        ("generic operational space (4.35)", t.operational),
    ] {
        eprintln!(
            "{name}             {v:8.1} ns   ratio to hand-written: {:.2}x (target ≤ 2x: {})",
            v / t.hand,
            verdict(v / t.hand <= 2.0)
        );
    }
    report_loader_stages(&loader, &forces, n);
    let t_fb = time_four_bar(n);
    eprintln!(
        "four-bar, generic Baumgarte DAE (gravity)    {t_fb:8.1} ns   (compare with the peers: benches/peer/compare.sh)"
    );
    report_free_fall(&loader, &forces);
    eprintln!("== machine after the report: {}", machine_load());
}

fn verdict(ok: bool) -> &'static str {
    if ok {
        "met"
    } else {
        "NOT met"
    }
}

// ---------------------------------------------------------------------------
// Criterion groups

fn rhs_benches(c: &mut Criterion) {
    let loader = model("material_loader.yaml");
    let forces = free_fall_forces(&loader);
    let (q0, qd0) = loader_state(&loader);
    let mut g = c.benchmark_group("loader_rhs");
    g.sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    let mut bs = BaumgarteSystem::new(&loader, &forces);
    let xb = bs.initial_state(&q0, &qd0);
    let mut db = vec![0.0; xb.len()];
    g.bench_function("baumgarte", |b| {
        b.iter(|| bs.rhs(0.0, black_box(&xb), &mut db).expect("rhs"))
    });
    let mut is = InputSpaceSystem::new(&loader, &forces, &q0);
    let xi = is.initial_state(&q0, &qd0);
    let mut di = vec![0.0; xi.len()];
    g.bench_function("input_space", |b| {
        b.iter(|| is.rhs(0.0, black_box(&xi), &mut di).expect("rhs"))
    });
    let mut os = OperationalSpaceSystem::new(&loader, &forces, &q0).expect("chart");
    let xo = os.initial_state(&q0, &qd0);
    let mut dox = vec![0.0; xo.len()];
    g.bench_function("operational_space", |b| {
        b.iter(|| os.rhs(0.0, black_box(&xo), &mut dox).expect("rhs"))
    });
    let (mut qa, mut qda) = ([0.0; K], [0.0; K]);
    qa.copy_from_slice(&q0);
    qda.copy_from_slice(&qd0);
    let mut terms = LoaderTerms::default();
    let mut qdd = [0.0; K];
    g.bench_function("hand_written_baumgarte", |b| {
        b.iter(|| hand_baumgarte_qdd(black_box(&qa), black_box(&qda), &mut terms, &mut qdd))
    });
    g.finish();

    let fb = model("four_bar.yaml");
    let fb_forces = Forces::default();
    let (fq0, fqd0) = four_bar_state(&fb);
    let mut g = c.benchmark_group("four_bar_rhs");
    g.sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    let mut fs = BaumgarteSystem::new(&fb, &fb_forces);
    let xf = fs.initial_state(&fq0, &fqd0);
    let mut df = vec![0.0; xf.len()];
    g.bench_function("baumgarte", |b| {
        b.iter(|| fs.rhs(0.0, black_box(&xf), &mut df).expect("rhs"))
    });
    g.finish();
}

fn free_fall_benches(c: &mut Criterion) {
    let loader = model("material_loader.yaml");
    let forces = free_fall_forces(&loader);
    let mut g = c.benchmark_group("loader_free_fall_3s_dt1ms");
    g.sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    g.bench_function("baumgarte_rk4", |b| {
        b.iter(|| free_fall(&loader, &forces, IntegratorSpec::Rk4 { dt: 1e-3 }))
    });
    g.bench_function("baumgarte_paper", |b| {
        b.iter(|| free_fall(&loader, &forces, IntegratorSpec::Paper { dt: 1e-3 }))
    });
    g.finish();
}

criterion_group!(group, rhs_benches, free_fall_benches);

fn main() {
    report();
    group();
    Criterion::default().configure_from_args().final_summary();
}
