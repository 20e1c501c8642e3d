//! The self-motion manifold SMM(z) (Eq. 4.18): the inputs y = r(g(z, v)) that hold
//! the output at z, sampled over a grid of v on one chart, or walked continuously
//! across chart transitions.

use crate::error::{Error, Result};
use crate::kinematics::chart::{Chart, ChartEvaluator, ChartTracker, TransitionReason};
use crate::model::Model;
use nalgebra::DVector;

/// One point of a self-motion sample.
#[derive(Debug, Clone)]
pub struct SelfMotionPoint {
    /// v on the chart it was computed on.
    pub v: Vec<f64>,
    /// v expressed on the first chart of the run: V₀ᵀ q (a global linear function of q).
    pub v0: Vec<f64>,
    /// y = r(q).
    pub y: Vec<f64>,
    /// q = g(z, v).
    pub q: Vec<f64>,
    /// Index of the chart (0 = the first).
    pub chart: usize,
    /// |Λ(q, z)| = |[Φ(q); s(q) − z]|.
    pub residual: f64,
}

/// Move an evaluator on `chart` from its current (z, v) to (z, v) targets by
/// continuation in `steps` equal steps (Newton warm-started along the way).
pub fn continue_to(
    model: &Model,
    chart: &Chart,
    eval: &mut ChartEvaluator,
    z: &[f64],
    v: &[f64],
    steps: usize,
) -> Result<()> {
    let z0 = eval.z.clone();
    let v0 = eval.v.clone();
    let steps = steps.max(1);
    let mut zi = vec![0.0; z.len()];
    let mut vi = vec![0.0; v.len()];
    for s in 1..=steps {
        let t = s as f64 / steps as f64;
        for i in 0..z.len() {
            zi[i] = z0[i] + t * (z[i] - z0[i]);
        }
        for i in 0..v.len() {
            vi[i] = v0[i] + t * (v[i] - v0[i]);
        }
        eval.solve(model, chart, &zi, &vi)?;
    }
    Ok(())
}

fn point(model: &Model, eval: &ChartEvaluator, chart0: &Chart, chart: usize) -> SelfMotionPoint {
    let q: Vec<f64> = eval.q.iter().copied().collect();
    let y: Vec<f64> = model.inputs.iter().map(|c| q[c.0]).collect();
    let mut res2: f64 = eval.data.phi.iter().map(|x| x * x).sum();
    for i in 0..model.nz() {
        res2 += (eval.data.s[i] - eval.z[i]).powi(2);
    }
    SelfMotionPoint {
        v: eval.v.iter().copied().collect(),
        v0: chart0.v_of_q(&q).iter().copied().collect(),
        y,
        q,
        chart,
        residual: res2.sqrt(),
    }
}

/// The most grid points [`sample_grid`] and [`for_each_grid_point`] visit
/// (`steps^(n − m)`; each is a Newton solve).
pub const MAX_GRID_POINTS: usize = 1_000_000;

/// The number of points of a grid of `steps` points along each of `nv`
/// self-motion coordinates, `steps^nv`, refused (with the size and the limit) when
/// it overflows or exceeds [`MAX_GRID_POINTS`].
pub fn grid_size(steps: usize, nv: usize) -> Result<usize> {
    let total = u32::try_from(nv)
        .ok()
        .and_then(|e| steps.max(1).checked_pow(e))
        .filter(|&t| t <= MAX_GRID_POINTS);
    total.ok_or_else(|| {
        Error::numerical(
            "self-motion",
            format!(
                "a grid of {steps} points along each of {nv} self-motion coordinates has {steps}^{nv} points, more than the limit of {MAX_GRID_POINTS}"
            ),
            vec![],
            Some(format!(
                "use fewer steps (at most {} per coordinate for {nv} coordinates)",
                (MAX_GRID_POINTS as f64).powf(1.0 / nv.max(1) as f64).floor()
            )),
        )
    })
}

/// Sample SMM(z) over a grid of v on the chart at `q0` (no transitions). `ranges`
/// gives (lo, hi) per self-motion coordinate; `steps` points per coordinate. The
/// grid is traversed in serpentine order so that every solve is warm-started from
/// a neighbour. Points where the chart does not reach are skipped and counted.
/// Holds every point in memory: see [`for_each_grid_point`] to stream them.
pub fn sample_grid(
    model: &Model,
    q0: &[f64],
    z: &[f64],
    ranges: &[(f64, f64)],
    steps: usize,
) -> Result<(Vec<SelfMotionPoint>, usize)> {
    let mut out = Vec::with_capacity(grid_size(steps, model.nv())?);
    let skipped = for_each_grid_point(model, q0, z, ranges, steps, &mut |p| {
        out.push(p.clone());
        Ok(())
    })?;
    Ok((out, skipped))
}

/// [`sample_grid`] handing each point to `on_point` as it is computed (constant
/// memory); an error from `on_point` stops the walk. Returns the number of grid
/// points the chart does not reach.
pub fn for_each_grid_point(
    model: &Model,
    q0: &[f64],
    z: &[f64],
    ranges: &[(f64, f64)],
    steps: usize,
    on_point: &mut dyn FnMut(&SelfMotionPoint) -> Result<()>,
) -> Result<usize> {
    let nv = model.nv();
    if ranges.len() != nv {
        return Err(Error::numerical(
            "self-motion",
            format!(
                "{} ranges given for {nv} self-motion coordinates",
                ranges.len()
            ),
            vec![],
            Some("give one lo:hi range per self-motion coordinate".into()),
        ));
    }
    let total = grid_size(steps, nv)?;
    let chart = Chart::new(model, q0)?;
    let mut eval = ChartEvaluator::new(model, &chart);
    let steps = steps.max(1);
    let at = |r: (f64, f64), i: usize| {
        if steps == 1 {
            r.0
        } else {
            r.0 + (r.1 - r.0) * i as f64 / (steps - 1) as f64
        }
    };
    // Move to z at the first grid point.
    let first: Vec<f64> = ranges.iter().map(|r| at(*r, 0)).collect();
    continue_to(model, &chart, &mut eval, z, &first, 50)?;
    let mut skipped = 0;
    let mut idx = vec![0usize; nv];
    for flat in 0..total {
        // serpentine multi-index (steps^(d+1) ≤ total: no overflow)
        let mut rem = flat;
        for d in 0..nv {
            let i = rem % steps;
            rem /= steps;
            idx[d] = i;
        }
        let mut stride = 1usize;
        for d in 0..nv.saturating_sub(1) {
            stride *= steps;
            if (flat / stride) % 2 == 1 {
                idx[d] = steps - 1 - idx[d];
            }
        }
        let v: Vec<f64> = (0..nv).map(|d| at(ranges[d], idx[d])).collect();
        let saved = eval.clone();
        match continue_to(model, &chart, &mut eval, z, &v, 4) {
            Ok(()) => on_point(&point(model, &eval, &chart, 0))?,
            Err(_) => {
                skipped += 1;
                eval = saved;
            }
        }
    }
    Ok(skipped)
}

/// Walk SMM(z) continuously from the assembled configuration `q0`: each step moves
/// v by `dv` (a direction in the current chart's self-motion coordinates), and at
/// every chart transition the direction is carried over as the same q-space
/// direction re-expressed on the new chart, Δv_new = V_newᵀ V_old Δv (rescaled to the
/// same length). `z` must be reachable from s(q0) (the walk first moves there).
pub fn sweep(
    model: &Model,
    q0: &[f64],
    z: &[f64],
    dv: &[f64],
    steps: usize,
) -> Result<(Vec<SelfMotionPoint>, ChartTracker)> {
    let mut tr = ChartTracker::new(model, q0)?;
    let chart0 = tr.chart.clone();
    let v_start = tr.eval.v.clone();
    continue_to(model, &tr.chart, &mut tr.eval, z, v_start.as_slice(), 20)?;
    let mut dir = DVector::from_column_slice(dv);
    let len = dir.norm();
    let mut out = Vec::with_capacity(steps + 1);
    out.push(point(model, &tr.eval, &chart0, 0));
    for _ in 0..steps {
        let v_next = &tr.eval.v + &dir;
        if tr
            .eval
            .solve(model, &tr.chart, z, v_next.as_slice())
            .is_err()
        {
            // Switch charts at the last good configuration and retry on the new chart.
            let q_dir = &tr.chart.v_mat * &dir;
            let last = out
                .last()
                .map(|p| p.q.clone())
                .unwrap_or_else(|| q0.to_vec());
            tr.transition_at(model, &last, TransitionReason::Failure)?;
            dir = rescale(tr.chart.v_mat.transpose() * q_dir, len);
            let v_next = &tr.eval.v + &dir;
            tr.eval.solve(model, &tr.chart, z, v_next.as_slice())?;
        }
        out.push(point(model, &tr.eval, &chart0, tr.transitions));
        let old_v = tr.chart.v_mat.clone();
        if tr.maybe_transition(model)?.is_some() {
            // Carry the walking direction over as the same direction in q.
            let q_dir = &old_v * &dir;
            dir = rescale(tr.chart.v_mat.transpose() * q_dir, len);
        }
    }
    Ok((out, tr))
}

fn rescale(v: DVector<f64>, len: f64) -> DVector<f64> {
    let n = v.norm();
    if n > 0.0 {
        v * (len / n)
    } else {
        v
    }
}
