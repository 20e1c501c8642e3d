//! Reference trajectories for task-space / joint-space tracking.
//!
//! A [`Reference`] maps a time `t` to a desired position, velocity and
//! acceleration vector of fixed dimension [`Reference::dim`]. Three
//! implementations are provided:
//!
//! * [`CubicSpline`] – a C² cubic spline through time-stamped waypoints,
//!   *clamped* with zero velocity at both ends (the tridiagonal system for the
//!   knot second derivatives is solved once, at construction, with the Thomas
//!   algorithm);
//! * [`MinimumJerk`] – piecewise minimum-jerk (quintic) segments that come to
//!   rest (zero velocity and acceleration) at every waypoint;
//! * [`Sinusoid`] – per component `offset + Σ amplitude·sin(2π t / period + phase)`.
//!
//! Waypoint-based references are only defined on `[start_time, end_time]`;
//! outside that range they *hold*: before the start they return the first
//! waypoint with zero velocity and acceleration, after the end the last
//! waypoint with zero velocity and acceleration.
//!
//! [`Reference::eval`] never allocates and never panics; use
//! [`Reference::try_eval`] to get an error for mis-sized output slices or a
//! non-finite time.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use thiserror::Error;

/// Errors raised when building or evaluating a reference trajectory.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TrajectoryError {
    /// Fewer than two waypoints were given.
    #[error("a waypoint trajectory needs at least 2 waypoints, got {got}; add a start and an end waypoint")]
    TooFewPoints {
        /// Number of waypoints supplied.
        got: usize,
    },
    /// The number of time stamps differs from the number of waypoint vectors.
    #[error("got {times} time stamps but {values} waypoint vectors; give exactly one time stamp per waypoint")]
    CountMismatch {
        /// Number of time stamps.
        times: usize,
        /// Number of waypoint vectors.
        values: usize,
    },
    /// The waypoints (or sinusoid components) have zero components.
    #[error("the reference has dimension 0; each waypoint (or the sinusoid) needs at least one component")]
    ZeroDimension,
    /// Waypoint vectors do not all have the same length.
    #[error("waypoint {index} has {got} components but waypoint 0 has {expected}; all waypoints must have the same length")]
    RaggedValues {
        /// Index of the offending waypoint.
        index: usize,
        /// Length of waypoint 0.
        expected: usize,
        /// Length of the offending waypoint.
        got: usize,
    },
    /// A time stamp is NaN or infinite.
    #[error("time stamp {index} is not finite ({value}); use finite times in seconds")]
    NonFiniteTime {
        /// Index of the offending time stamp.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// A waypoint value is NaN or infinite.
    #[error("waypoint {waypoint}, component {component} is not finite ({value}); use finite waypoint values")]
    NonFiniteValue {
        /// Index of the waypoint.
        waypoint: usize,
        /// Component inside the waypoint.
        component: usize,
        /// The offending value.
        value: f64,
    },
    /// Time stamps are not strictly increasing.
    #[error("time stamps must be strictly increasing, but t[{index}] = {next} does not exceed t[{}] = {prev}; sort the waypoints and remove duplicate times", .index - 1)]
    NonIncreasingTimes {
        /// Index of the first time stamp that is not larger than its predecessor.
        index: usize,
        /// The preceding time stamp.
        prev: f64,
        /// The offending time stamp.
        next: f64,
    },
    /// The spline system could not be solved to finite values (extreme data scaling).
    #[error("the spline coefficients are not finite (interval lengths or values are too extreme); rescale the times or values")]
    NumericalFailure,
    /// A sinusoid period is not a finite positive number.
    #[error(
        "sinusoid component {component}, term {term}: period must be finite and > 0, got {period}"
    )]
    InvalidPeriod {
        /// Component index.
        component: usize,
        /// Term index inside the component.
        term: usize,
        /// The offending period.
        period: f64,
    },
    /// A sinusoid offset, amplitude or phase is NaN or infinite.
    #[error("sinusoid component {component}: {what} is not finite ({value}); use finite numbers")]
    NonFiniteParameter {
        /// Component index.
        component: usize,
        /// Which parameter (`"offset"`, `"amplitude"` or `"phase"`).
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// An output slice passed to [`Reference::try_eval`] has the wrong length.
    #[error("output slice `{what}` has length {got} but the reference has dimension {expected}; pass slices of length dim()")]
    SliceLength {
        /// Which slice (`"pos"`, `"vel"` or `"acc"`).
        what: &'static str,
        /// Required length (the dimension).
        expected: usize,
        /// Length supplied.
        got: usize,
    },
    /// [`Reference::try_eval`] was called with a NaN time.
    #[error("evaluation time is NaN; pass a number (times outside the range are clamped)")]
    NanTime,
}

/// Desired position, velocity and acceleration at one instant (owned form).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReferenceSample {
    /// Desired position.
    pub pos: Vec<f64>,
    /// Desired velocity.
    pub vel: Vec<f64>,
    /// Desired acceleration.
    pub acc: Vec<f64>,
}

/// A reference trajectory: desired position, velocity and acceleration as a
/// function of time.
pub trait Reference {
    /// Number of components of the reference.
    fn dim(&self) -> usize;

    /// Writes the desired position, velocity and acceleration at time `t`.
    ///
    /// Does not allocate and never panics. Each slice should have length
    /// [`dim`](Reference::dim); if one is shorter only its leading entries are
    /// written, entries past `dim` are left untouched (use
    /// [`try_eval`](Reference::try_eval) to have the lengths checked).
    /// Waypoint references clamp `t` to their time range (holding the end value
    /// with zero velocity/acceleration); a NaN `t` is treated like a time before
    /// the start.
    fn eval(&self, t: f64, pos: &mut [f64], vel: &mut [f64], acc: &mut [f64]);

    /// Like [`eval`](Reference::eval) but checks that every slice has length
    /// `dim()` and that `t` is not NaN.
    fn try_eval(
        &self,
        t: f64,
        pos: &mut [f64],
        vel: &mut [f64],
        acc: &mut [f64],
    ) -> Result<(), TrajectoryError> {
        let dim = self.dim();
        for (what, len) in [("pos", pos.len()), ("vel", vel.len()), ("acc", acc.len())] {
            if len != dim {
                return Err(TrajectoryError::SliceLength {
                    what,
                    expected: dim,
                    got: len,
                });
            }
        }
        if t.is_nan() {
            return Err(TrajectoryError::NanTime);
        }
        self.eval(t, pos, vel, acc);
        Ok(())
    }

    /// Allocating convenience wrapper around [`eval`](Reference::eval).
    fn sample(&self, t: f64) -> ReferenceSample {
        let n = self.dim();
        let mut s = ReferenceSample {
            pos: vec![0.0; n],
            vel: vec![0.0; n],
            acc: vec![0.0; n],
        };
        self.eval(t, &mut s.pos, &mut s.vel, &mut s.acc);
        s
    }
}

/// Writes `value` into `slot[k]` if that slot exists.
#[inline]
fn put(slot: &mut [f64], k: usize, value: f64) {
    if let Some(s) = slot.get_mut(k) {
        *s = value;
    }
}

/// Time-stamped waypoints: the serialisable description shared by
/// [`CubicSpline`] and [`MinimumJerk`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Waypoints {
    /// Strictly increasing time stamps (seconds), at least two.
    pub times: Vec<f64>,
    /// One vector per time stamp, all of the same length (the dimension).
    pub values: Vec<Vec<f64>>,
}

impl Waypoints {
    /// Checks the waypoints and returns their dimension.
    ///
    /// Errors: fewer than 2 points, count mismatch, zero dimension, ragged
    /// vectors, non-finite times or values, non-increasing times.
    pub fn validate(&self) -> Result<usize, TrajectoryError> {
        validate_waypoints(&self.times, &self.values)
    }
}

fn validate_waypoints(times: &[f64], values: &[Vec<f64>]) -> Result<usize, TrajectoryError> {
    if times.len() != values.len() {
        return Err(TrajectoryError::CountMismatch {
            times: times.len(),
            values: values.len(),
        });
    }
    if times.len() < 2 {
        return Err(TrajectoryError::TooFewPoints { got: times.len() });
    }
    let dim = values[0].len();
    if dim == 0 {
        return Err(TrajectoryError::ZeroDimension);
    }
    for (i, &t) in times.iter().enumerate() {
        if !t.is_finite() {
            return Err(TrajectoryError::NonFiniteTime { index: i, value: t });
        }
        if i > 0 && t <= times[i - 1] {
            return Err(TrajectoryError::NonIncreasingTimes {
                index: i,
                prev: times[i - 1],
                next: t,
            });
        }
        // Interval lengths must themselves be finite (e.g. -1e308 .. 1e308 overflows).
        if i > 0 && !(t - times[i - 1]).is_finite() {
            return Err(TrajectoryError::NumericalFailure);
        }
    }
    for (i, v) in values.iter().enumerate() {
        if v.len() != dim {
            return Err(TrajectoryError::RaggedValues {
                index: i,
                expected: dim,
                got: v.len(),
            });
        }
        for (k, &x) in v.iter().enumerate() {
            if !x.is_finite() {
                return Err(TrajectoryError::NonFiniteValue {
                    waypoint: i,
                    component: k,
                    value: x,
                });
            }
        }
    }
    Ok(dim)
}

/// Where a time falls relative to a knot sequence.
enum Location {
    Before,
    After,
    Segment(usize),
}

/// Locates `t` in the strictly increasing `times` (length ≥ 2) without allocating.
fn locate(times: &[f64], t: f64) -> Location {
    let n_seg = times.len() - 1;
    if t.is_nan() || t < times[0] {
        Location::Before
    } else if t > times[n_seg] {
        Location::After
    } else {
        // Number of knots ≤ t is ≥ 1 here; the last knot belongs to the last segment.
        let count = times.partition_point(|&x| x <= t);
        Location::Segment((count - 1).min(n_seg - 1))
    }
}

/// Writes a held value (zero velocity and acceleration).
fn write_hold(point: &[f64], pos: &mut [f64], vel: &mut [f64], acc: &mut [f64]) {
    for (k, &p) in point.iter().enumerate() {
        put(pos, k, p);
        put(vel, k, 0.0);
        put(acc, k, 0.0);
    }
}

/// C² cubic spline through time-stamped waypoints, clamped with zero velocity
/// at both ends.
///
/// Each component is interpolated independently. The second derivatives at
/// the knots solve the standard tridiagonal system with clamped end
/// conditions `S'(t₀) = S'(tₙ) = 0`; it is strictly diagonally dominant, so the
/// Thomas algorithm (no pivoting) is stable. Outside `[t₀, tₙ]` the spline holds
/// the end waypoint with zero velocity and acceleration (note that the
/// acceleration *at* the end knots is generally non-zero).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Waypoints", into = "Waypoints")]
pub struct CubicSpline {
    dim: usize,
    times: Vec<f64>,
    /// Waypoint values, row-major: `values[i * dim + k]`.
    values: Vec<f64>,
    /// Knot second derivatives, row-major like `values`.
    second: Vec<f64>,
}

impl CubicSpline {
    /// Builds the clamped spline through `values[i]` at `times[i]`.
    ///
    /// Errors: fewer than 2 points, `times.len() != values.len()`, empty or
    /// ragged waypoint vectors, non-finite input, times not strictly increasing.
    pub fn new(times: &[f64], values: &[Vec<f64>]) -> Result<Self, TrajectoryError> {
        let dim = validate_waypoints(times, values)?;
        let n = times.len(); // number of knots ≥ 2
        let h: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();

        // Tridiagonal matrix (shared by all components):
        // row 0:   2h₀ M₀ + h₀ M₁                         = 6 (s₀ − 0)
        // row i:   h_{i−1} M_{i−1} + 2(h_{i−1}+h_i) M_i + h_i M_{i+1} = 6 (s_i − s_{i−1})
        // row n−1: h_{n−2} M_{n−2} + 2h_{n−2} M_{n−1}     = 6 (0 − s_{n−2})
        // with s_i = (y_{i+1} − y_i)/h_i.
        let sub = |i: usize| h[i - 1]; // i ≥ 1
        let sup = |i: usize| h[i]; // i ≤ n−2
        let diag = |i: usize| {
            if i == 0 {
                2.0 * h[0]
            } else if i == n - 1 {
                2.0 * h[n - 2]
            } else {
                2.0 * (h[i - 1] + h[i])
            }
        };
        // Thomas forward sweep on the matrix: modified super-diagonal c' and
        // the pivots, reused for every component.
        let mut cprime = vec![0.0; n];
        let mut pivot = vec![0.0; n];
        pivot[0] = diag(0);
        cprime[0] = sup(0) / pivot[0];
        for i in 1..n {
            pivot[i] = diag(i) - sub(i) * cprime[i - 1];
            cprime[i] = if i < n - 1 { sup(i) / pivot[i] } else { 0.0 };
        }

        let mut flat = Vec::with_capacity(n * dim);
        for v in values {
            flat.extend_from_slice(v);
        }
        let mut second = vec![0.0; n * dim];
        let mut d = vec![0.0; n];
        for k in 0..dim {
            let y = |i: usize| flat[i * dim + k];
            let slope = |i: usize| (y(i + 1) - y(i)) / h[i];
            for (i, di) in d.iter_mut().enumerate() {
                let left = if i == 0 { 0.0 } else { slope(i - 1) };
                let right = if i == n - 1 { 0.0 } else { slope(i) };
                *di = 6.0 * (right - left);
            }
            // Forward substitution.
            d[0] /= pivot[0];
            for i in 1..n {
                d[i] = (d[i] - sub(i) * d[i - 1]) / pivot[i];
            }
            // Back substitution.
            for i in (0..n - 1).rev() {
                d[i] -= cprime[i] * d[i + 1];
            }
            for (i, &m) in d.iter().enumerate() {
                second[i * dim + k] = m;
            }
        }
        if second.iter().any(|m| !m.is_finite()) {
            return Err(TrajectoryError::NumericalFailure);
        }
        Ok(Self {
            dim,
            times: times.to_vec(),
            values: flat,
            second,
        })
    }

    /// Builds the spline from a [`Waypoints`] description.
    pub fn from_waypoints(w: &Waypoints) -> Result<Self, TrajectoryError> {
        Self::new(&w.times, &w.values)
    }

    /// Knot times.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// First knot time.
    pub fn start_time(&self) -> f64 {
        self.times[0]
    }

    /// Last knot time.
    pub fn end_time(&self) -> f64 {
        self.times[self.times.len() - 1]
    }

    /// Waypoint `i` (`None` if out of range).
    pub fn waypoint(&self, i: usize) -> Option<&[f64]> {
        self.values.get(i * self.dim..(i + 1) * self.dim)
    }

    /// Knot second derivatives of waypoint `i` (`None` if out of range).
    pub fn knot_accelerations(&self, i: usize) -> Option<&[f64]> {
        self.second.get(i * self.dim..(i + 1) * self.dim)
    }

    /// Evaluates the cubic of segment `seg` at `t` (no clamping).
    fn eval_segment(&self, seg: usize, t: f64, pos: &mut [f64], vel: &mut [f64], acc: &mut [f64]) {
        let d = self.dim;
        let h = self.times[seg + 1] - self.times[seg];
        let a = self.times[seg + 1] - t;
        let b = t - self.times[seg];
        for k in 0..d {
            let y0 = self.values[seg * d + k];
            let y1 = self.values[(seg + 1) * d + k];
            let m0 = self.second[seg * d + k];
            let m1 = self.second[(seg + 1) * d + k];
            let c0 = y0 / h - m0 * h / 6.0;
            let c1 = y1 / h - m1 * h / 6.0;
            let p = (m0 * a * a * a + m1 * b * b * b) / (6.0 * h) + c0 * a + c1 * b;
            let v = (-m0 * a * a + m1 * b * b) / (2.0 * h) - c0 + c1;
            let ac = (m0 * a + m1 * b) / h;
            put(pos, k, p);
            put(vel, k, v);
            put(acc, k, ac);
        }
    }
}

impl TryFrom<Waypoints> for CubicSpline {
    type Error = TrajectoryError;
    fn try_from(w: Waypoints) -> Result<Self, Self::Error> {
        Self::from_waypoints(&w)
    }
}

impl From<CubicSpline> for Waypoints {
    fn from(s: CubicSpline) -> Self {
        Waypoints {
            values: s.values.chunks(s.dim).map(<[f64]>::to_vec).collect(),
            times: s.times,
        }
    }
}

impl Reference for CubicSpline {
    fn dim(&self) -> usize {
        self.dim
    }

    fn eval(&self, t: f64, pos: &mut [f64], vel: &mut [f64], acc: &mut [f64]) {
        let d = self.dim;
        match locate(&self.times, t) {
            Location::Before => write_hold(&self.values[..d], pos, vel, acc),
            Location::After => write_hold(&self.values[self.values.len() - d..], pos, vel, acc),
            Location::Segment(i) => self.eval_segment(i, t, pos, vel, acc),
        }
    }
}

/// Piecewise minimum-jerk trajectory through time-stamped waypoints.
///
/// On segment `[tᵢ, tᵢ₊₁]` with `τ = (t − tᵢ)/(tᵢ₊₁ − tᵢ)` each component is
/// `yᵢ + (yᵢ₊₁ − yᵢ)(10τ³ − 15τ⁴ + 6τ⁵)`, the minimum-jerk (quintic) profile
/// with zero velocity and acceleration at both ends. The trajectory therefore
/// stops at every waypoint; it is C² everywhere. Outside the time range it
/// holds the end waypoint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Waypoints", into = "Waypoints")]
pub struct MinimumJerk {
    dim: usize,
    times: Vec<f64>,
    /// Waypoint values, row-major: `values[i * dim + k]`.
    values: Vec<f64>,
}

impl MinimumJerk {
    /// Builds the piecewise minimum-jerk trajectory through `values[i]` at `times[i]`.
    ///
    /// Errors: same as [`CubicSpline::new`].
    pub fn new(times: &[f64], values: &[Vec<f64>]) -> Result<Self, TrajectoryError> {
        let dim = validate_waypoints(times, values)?;
        let mut flat = Vec::with_capacity(times.len() * dim);
        for v in values {
            flat.extend_from_slice(v);
        }
        Ok(Self {
            dim,
            times: times.to_vec(),
            values: flat,
        })
    }

    /// Builds the trajectory from a [`Waypoints`] description.
    pub fn from_waypoints(w: &Waypoints) -> Result<Self, TrajectoryError> {
        Self::new(&w.times, &w.values)
    }

    /// Waypoint times.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// First waypoint time.
    pub fn start_time(&self) -> f64 {
        self.times[0]
    }

    /// Last waypoint time.
    pub fn end_time(&self) -> f64 {
        self.times[self.times.len() - 1]
    }

    /// Waypoint `i` (`None` if out of range).
    pub fn waypoint(&self, i: usize) -> Option<&[f64]> {
        self.values.get(i * self.dim..(i + 1) * self.dim)
    }
}

impl TryFrom<Waypoints> for MinimumJerk {
    type Error = TrajectoryError;
    fn try_from(w: Waypoints) -> Result<Self, Self::Error> {
        Self::from_waypoints(&w)
    }
}

impl From<MinimumJerk> for Waypoints {
    fn from(s: MinimumJerk) -> Self {
        Waypoints {
            values: s.values.chunks(s.dim).map(<[f64]>::to_vec).collect(),
            times: s.times,
        }
    }
}

impl Reference for MinimumJerk {
    fn dim(&self) -> usize {
        self.dim
    }

    fn eval(&self, t: f64, pos: &mut [f64], vel: &mut [f64], acc: &mut [f64]) {
        let d = self.dim;
        match locate(&self.times, t) {
            Location::Before => write_hold(&self.values[..d], pos, vel, acc),
            Location::After => write_hold(&self.values[self.values.len() - d..], pos, vel, acc),
            Location::Segment(i) => {
                let h = self.times[i + 1] - self.times[i];
                let tau = (t - self.times[i]) / h;
                let t2 = tau * tau;
                let t3 = t2 * tau;
                let s = t3 * (10.0 + tau * (-15.0 + 6.0 * tau));
                let ds = 30.0 * t2 * (1.0 + tau * (-2.0 + tau)) / h;
                let dds = 60.0 * tau * (1.0 + tau * (-3.0 + 2.0 * tau)) / (h * h);
                for k in 0..d {
                    let y0 = self.values[i * d + k];
                    let dy = self.values[(i + 1) * d + k] - y0;
                    put(pos, k, y0 + dy * s);
                    put(vel, k, dy * ds);
                    put(acc, k, dy * dds);
                }
            }
        }
    }
}

/// One term `amplitude · sin(2π t / period + phase)` of a [`SinusoidComponent`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SinusoidTerm {
    /// Amplitude (units of the component).
    pub amplitude: f64,
    /// Period in seconds (finite, > 0).
    pub period: f64,
    /// Phase in radians.
    #[serde(default)]
    pub phase: f64,
}

/// One component of a [`Sinusoid`]: `offset + Σ terms`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SinusoidComponent {
    /// Constant offset.
    #[serde(default)]
    pub offset: f64,
    /// Sine terms (may be empty, giving a constant component).
    #[serde(default)]
    pub terms: Vec<SinusoidTerm>,
}

impl SinusoidComponent {
    /// A component with one sine term.
    pub fn single(offset: f64, amplitude: f64, period: f64, phase: f64) -> Self {
        Self {
            offset,
            terms: vec![SinusoidTerm {
                amplitude,
                period,
                phase,
            }],
        }
    }

    /// A constant component (no sine terms).
    pub fn constant(offset: f64) -> Self {
        Self {
            offset,
            terms: Vec::new(),
        }
    }
}

/// Sum-of-sines reference: component `k` is
/// `offset_k + Σ_j A_kj · sin(2π t / T_kj + φ_kj)`.
///
/// Defined for all `t` (no clamping); velocity and acceleration are the
/// analytic derivatives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Vec<SinusoidComponent>", into = "Vec<SinusoidComponent>")]
pub struct Sinusoid {
    components: Vec<SinusoidComponent>,
}

impl Sinusoid {
    /// Builds the reference from its components (one per dimension).
    ///
    /// Errors: no components; a period that is not finite and > 0; a non-finite
    /// offset, amplitude or phase.
    pub fn new(components: Vec<SinusoidComponent>) -> Result<Self, TrajectoryError> {
        if components.is_empty() {
            return Err(TrajectoryError::ZeroDimension);
        }
        for (c, comp) in components.iter().enumerate() {
            if !comp.offset.is_finite() {
                return Err(TrajectoryError::NonFiniteParameter {
                    component: c,
                    what: "offset",
                    value: comp.offset,
                });
            }
            for (j, term) in comp.terms.iter().enumerate() {
                if !(term.period.is_finite() && term.period > 0.0) {
                    return Err(TrajectoryError::InvalidPeriod {
                        component: c,
                        term: j,
                        period: term.period,
                    });
                }
                for (what, value) in [("amplitude", term.amplitude), ("phase", term.phase)] {
                    if !value.is_finite() {
                        return Err(TrajectoryError::NonFiniteParameter {
                            component: c,
                            what,
                            value,
                        });
                    }
                }
            }
        }
        Ok(Self { components })
    }

    /// The components.
    pub fn components(&self) -> &[SinusoidComponent] {
        &self.components
    }
}

impl TryFrom<Vec<SinusoidComponent>> for Sinusoid {
    type Error = TrajectoryError;
    fn try_from(c: Vec<SinusoidComponent>) -> Result<Self, Self::Error> {
        Self::new(c)
    }
}

impl From<Sinusoid> for Vec<SinusoidComponent> {
    fn from(s: Sinusoid) -> Self {
        s.components
    }
}

impl Reference for Sinusoid {
    fn dim(&self) -> usize {
        self.components.len()
    }

    fn eval(&self, t: f64, pos: &mut [f64], vel: &mut [f64], acc: &mut [f64]) {
        for (k, comp) in self.components.iter().enumerate() {
            let (mut p, mut v, mut a) = (comp.offset, 0.0, 0.0);
            for term in &comp.terms {
                let w = 2.0 * PI / term.period;
                let (s, c) = (w * t + term.phase).sin_cos();
                p += term.amplitude * s;
                v += term.amplitude * w * c;
                a -= term.amplitude * w * w * s;
            }
            put(pos, k, p);
            put(vel, k, v);
            put(acc, k, a);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    fn eval_vec(r: &dyn Reference, t: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let s = r.sample(t);
        (s.pos, s.vel, s.acc)
    }

    /// Central finite differences of pos (for vel) and vel (for acc) at `t`.
    fn check_fd(r: &dyn Reference, t: f64, tol: f64) {
        let h = 1e-5;
        let (_, v, a) = eval_vec(r, t);
        let (pp, vp, _) = eval_vec(r, t + h);
        let (pm, vm, _) = eval_vec(r, t - h);
        for k in 0..r.dim() {
            let fd_v = (pp[k] - pm[k]) / (2.0 * h);
            let fd_a = (vp[k] - vm[k]) / (2.0 * h);
            assert!(
                (fd_v - v[k]).abs() < tol,
                "vel t={t} k={k}: {fd_v} vs {}",
                v[k]
            );
            assert!(
                (fd_a - a[k]).abs() < tol,
                "acc t={t} k={k}: {fd_a} vs {}",
                a[k]
            );
        }
    }

    fn sample_waypoints() -> (Vec<f64>, Vec<Vec<f64>>) {
        (
            vec![0.0, 0.7, 1.5, 3.0, 3.4],
            vec![
                vec![0.0, 1.0],
                vec![1.0, -2.0],
                vec![-0.5, 0.5],
                vec![2.0, 2.0],
                vec![1.0, 0.0],
            ],
        )
    }

    /// Times and values (one vector `[x_B2, y_B2, q7]` per waypoint) of the loader reference.
    fn loader_waypoints() -> (Vec<f64>, Vec<Vec<f64>>) {
        let times = vec![0.0, 2.0, 4.0, 6.0, 8.0];
        let x = [2.5, 3.1, 2.9, 2.2, 2.5];
        let y = [2.0, 1.6, 0.9, 1.3, 2.0];
        let q7 = [0.0, 0.3, 0.5, -0.2, 0.0];
        let values = (0..5).map(|i| vec![x[i], y[i], q7[i]]).collect();
        (times, values)
    }

    #[test]
    fn spline_interpolates_waypoints_exactly() {
        let (t, v) = sample_waypoints();
        let s = CubicSpline::new(&t, &v).unwrap();
        assert_eq!(s.dim(), 2);
        for (ti, vi) in t.iter().zip(&v) {
            let (p, _, _) = eval_vec(&s, *ti);
            for k in 0..2 {
                assert_abs_diff_eq!(p[k], vi[k], epsilon = 1e-12);
            }
        }
    }

    #[test]
    fn spline_has_zero_end_velocities() {
        let (t, v) = sample_waypoints();
        let s = CubicSpline::new(&t, &v).unwrap();
        for &te in &[t[0], t[t.len() - 1]] {
            let (_, vel, _) = eval_vec(&s, te);
            for x in vel {
                assert_abs_diff_eq!(x, 0.0, epsilon = 1e-12);
            }
        }
    }

    #[test]
    fn spline_is_c2_at_interior_knots() {
        let (t, v) = sample_waypoints();
        let s = CubicSpline::new(&t, &v).unwrap();
        let d = s.dim();
        for (i, &ti) in t.iter().enumerate().take(t.len() - 1).skip(1) {
            let (mut pl, mut vl, mut al) = (vec![0.0; d], vec![0.0; d], vec![0.0; d]);
            let (mut pr, mut vr, mut ar) = (vec![0.0; d], vec![0.0; d], vec![0.0; d]);
            s.eval_segment(i - 1, ti, &mut pl, &mut vl, &mut al);
            s.eval_segment(i, ti, &mut pr, &mut vr, &mut ar);
            for k in 0..d {
                assert_abs_diff_eq!(pl[k], pr[k], epsilon = 1e-9);
                assert_abs_diff_eq!(vl[k], vr[k], epsilon = 1e-9);
                assert_abs_diff_eq!(al[k], ar[k], epsilon = 1e-9);
                assert_abs_diff_eq!(al[k], s.knot_accelerations(i).unwrap()[k], epsilon = 1e-9);
            }
        }
    }

    #[test]
    fn spline_derivatives_match_finite_differences() {
        let (t, v) = sample_waypoints();
        let s = CubicSpline::new(&t, &v).unwrap();
        for &tt in &[0.1, 0.33, 0.9, 1.2, 2.0, 2.9, 3.2, 3.35] {
            check_fd(&s, tt, 1e-6);
        }
    }

    #[test]
    fn spline_reproduces_clamped_cubic() {
        // p(t) = c + 3T t² − 2t³ has p'(0) = p'(T) = 0, so the clamped spline
        // through any samples of it is p itself.
        let big_t = 2.0;
        let c = 0.5;
        let p = |t: f64| c + 3.0 * big_t * t * t - 2.0 * t * t * t;
        let dp = |t: f64| 6.0 * big_t * t - 6.0 * t * t;
        let ddp = |t: f64| 6.0 * big_t - 12.0 * t;
        let times = [0.0, 0.3, 1.1, 1.4, 2.0];
        let values: Vec<Vec<f64>> = times.iter().map(|&t| vec![p(t)]).collect();
        let s = CubicSpline::new(&times, &values).unwrap();
        for i in 0..=40 {
            let t = big_t * i as f64 / 40.0;
            let (x, v, a) = eval_vec(&s, t);
            assert_abs_diff_eq!(x[0], p(t), epsilon = 1e-10);
            assert_abs_diff_eq!(v[0], dp(t), epsilon = 1e-10);
            assert_abs_diff_eq!(a[0], ddp(t), epsilon = 1e-9);
        }
    }

    #[test]
    fn spline_two_points_and_nonzero_start_time() {
        // Two points: clamped cubic 3τ² − 2τ³ blend (the smoothstep).
        let s = CubicSpline::new(&[1.0, 3.0], &[vec![1.0], vec![5.0]]).unwrap();
        let (p, v, _) = eval_vec(&s, 2.0);
        assert_abs_diff_eq!(p[0], 3.0, epsilon = 1e-12);
        assert_abs_diff_eq!(v[0], 4.0 * 1.5 / 2.0, epsilon = 1e-12);
    }

    #[test]
    fn waypoint_references_clamp_outside_range() {
        let (t, v) = sample_waypoints();
        let s = CubicSpline::new(&t, &v).unwrap();
        let m = MinimumJerk::new(&t, &v).unwrap();
        for r in [&s as &dyn Reference, &m as &dyn Reference] {
            let (p, vel, acc) = eval_vec(r, -1.0);
            assert_eq!(p, v[0]);
            assert_eq!(vel, vec![0.0; 2]);
            assert_eq!(acc, vec![0.0; 2]);
            let (p, vel, acc) = eval_vec(r, 100.0);
            assert_eq!(p, v[4]);
            assert_eq!(vel, vec![0.0; 2]);
            assert_eq!(acc, vec![0.0; 2]);
            let (p, _, _) = eval_vec(r, f64::NAN);
            assert_eq!(p, v[0]);
            let (p, _, _) = eval_vec(r, f64::INFINITY);
            assert_eq!(p, v[4]);
        }
    }

    #[test]
    fn constructor_errors() {
        let e = CubicSpline::new(&[0.0], &[vec![1.0]]).unwrap_err();
        assert_eq!(e, TrajectoryError::TooFewPoints { got: 1 });
        let e = CubicSpline::new(&[0.0, 1.0, 1.0], &[vec![1.0], vec![2.0], vec![3.0]]).unwrap_err();
        assert!(matches!(
            e,
            TrajectoryError::NonIncreasingTimes { index: 2, .. }
        ));
        assert!(e.to_string().contains("strictly increasing"));
        let e = CubicSpline::new(&[0.0, 2.0, 1.0], &[vec![1.0], vec![2.0], vec![3.0]]).unwrap_err();
        assert!(matches!(
            e,
            TrajectoryError::NonIncreasingTimes { index: 2, .. }
        ));
        let e = CubicSpline::new(&[0.0, 1.0], &[vec![1.0, 2.0], vec![2.0]]).unwrap_err();
        assert_eq!(
            e,
            TrajectoryError::RaggedValues {
                index: 1,
                expected: 2,
                got: 1
            }
        );
        let e = MinimumJerk::new(&[0.0, f64::NAN], &[vec![1.0], vec![2.0]]).unwrap_err();
        assert!(matches!(e, TrajectoryError::NonFiniteTime { index: 1, .. }));
        let e = MinimumJerk::new(&[0.0, 1.0], &[vec![1.0], vec![f64::INFINITY]]).unwrap_err();
        assert!(matches!(
            e,
            TrajectoryError::NonFiniteValue {
                waypoint: 1,
                component: 0,
                ..
            }
        ));
        let e = MinimumJerk::new(&[0.0, 1.0], &[vec![1.0]]).unwrap_err();
        assert_eq!(
            e,
            TrajectoryError::CountMismatch {
                times: 2,
                values: 1
            }
        );
        let e = CubicSpline::new(&[0.0, 1.0], &[vec![], vec![]]).unwrap_err();
        assert_eq!(e, TrajectoryError::ZeroDimension);
        let e = CubicSpline::new(&[-1e308, 1e308], &[vec![0.0], vec![1.0]]).unwrap_err();
        assert_eq!(e, TrajectoryError::NumericalFailure);
    }

    #[test]
    fn try_eval_checks_lengths_and_nan() {
        let s = Sinusoid::new(vec![SinusoidComponent::single(0.0, 1.0, 1.0, 0.0)]).unwrap();
        let (mut p, mut v, mut a) = ([0.0; 1], [0.0; 1], [0.0; 2]);
        let e = s.try_eval(0.0, &mut p, &mut v, &mut a).unwrap_err();
        assert!(matches!(
            e,
            TrajectoryError::SliceLength { what: "acc", .. }
        ));
        let mut a = [0.0; 1];
        assert_eq!(
            s.try_eval(f64::NAN, &mut p, &mut v, &mut a),
            Err(TrajectoryError::NanTime)
        );
        s.try_eval(0.25, &mut p, &mut v, &mut a).unwrap();
        assert_abs_diff_eq!(p[0], 1.0, epsilon = 1e-12);
        // Plain eval with short slices writes what fits and does not panic.
        let (mut p0, mut v0, mut a0) = ([0.0; 0], [0.0; 0], [0.0; 0]);
        s.eval(0.25, &mut p0, &mut v0, &mut a0);
    }

    #[test]
    fn min_jerk_single_segment_closed_form() {
        let (t0, t1, y0, y1) = (1.0, 3.0, 1.0, 4.0);
        let m = MinimumJerk::new(&[t0, t1], &[vec![y0], vec![y1]]).unwrap();
        let h = t1 - t0;
        for i in 0..=20 {
            let t = t0 + h * i as f64 / 20.0;
            let tau: f64 = (t - t0) / h;
            let s = 10.0 * tau.powi(3) - 15.0 * tau.powi(4) + 6.0 * tau.powi(5);
            let ds = (30.0 * tau.powi(2) - 60.0 * tau.powi(3) + 30.0 * tau.powi(4)) / h;
            let dds = (60.0 * tau - 180.0 * tau.powi(2) + 120.0 * tau.powi(3)) / (h * h);
            let (p, v, a) = eval_vec(&m, t);
            assert_abs_diff_eq!(p[0], y0 + (y1 - y0) * s, epsilon = 1e-12);
            assert_abs_diff_eq!(v[0], (y1 - y0) * ds, epsilon = 1e-12);
            assert_abs_diff_eq!(a[0], (y1 - y0) * dds, epsilon = 1e-12);
        }
        // Midpoint: half-way with peak velocity 15/8 · Δy / h.
        let (p, v, _) = eval_vec(&m, 2.0);
        assert_abs_diff_eq!(p[0], 2.5, epsilon = 1e-12);
        assert_abs_diff_eq!(v[0], 15.0 / 8.0 * 3.0 / 2.0, epsilon = 1e-12);
    }

    #[test]
    fn min_jerk_rests_at_waypoints_and_matches_fd() {
        let (t, v) = sample_waypoints();
        let m = MinimumJerk::new(&t, &v).unwrap();
        for (ti, vi) in t.iter().zip(&v) {
            let (p, vel, acc) = eval_vec(&m, *ti);
            for k in 0..2 {
                assert_abs_diff_eq!(p[k], vi[k], epsilon = 1e-12);
                assert_abs_diff_eq!(vel[k], 0.0, epsilon = 1e-12);
                assert_abs_diff_eq!(acc[k], 0.0, epsilon = 1e-12);
            }
        }
        for &tt in &[0.1, 0.33, 0.9, 1.2, 2.0, 2.9, 3.2, 3.35] {
            check_fd(&m, tt, 1e-6);
        }
    }

    #[test]
    fn sinusoid_derivatives_analytic_vs_fd() {
        let s = Sinusoid::new(vec![
            SinusoidComponent::single(1.0, 0.5, 2.0, 0.3),
            SinusoidComponent {
                offset: -0.2,
                terms: vec![
                    SinusoidTerm {
                        amplitude: 0.3,
                        period: 1.5,
                        phase: 0.0,
                    },
                    SinusoidTerm {
                        amplitude: 0.1,
                        period: 0.4,
                        phase: -1.0,
                    },
                ],
            },
            SinusoidComponent::constant(2.0),
        ])
        .unwrap();
        assert_eq!(s.dim(), 3);
        for &t in &[-1.0, 0.0, 0.37, 1.0, 5.5] {
            check_fd(&s, t, 1e-6);
        }
        let (p, v, a) = eval_vec(&s, 0.0);
        assert_abs_diff_eq!(p[0], 1.0 + 0.5 * 0.3f64.sin(), epsilon = 1e-14);
        assert_abs_diff_eq!(v[0], 0.5 * PI * 0.3f64.cos(), epsilon = 1e-14);
        assert_abs_diff_eq!(a[0], -0.5 * PI * PI * 0.3f64.sin(), epsilon = 1e-13);
        assert_eq!((p[2], v[2], a[2]), (2.0, 0.0, 0.0));
    }

    #[test]
    fn sinusoid_validation() {
        let e = Sinusoid::new(vec![SinusoidComponent::single(0.0, 1.0, 0.0, 0.0)]).unwrap_err();
        assert_eq!(
            e,
            TrajectoryError::InvalidPeriod {
                component: 0,
                term: 0,
                period: 0.0
            }
        );
        assert!(Sinusoid::new(vec![SinusoidComponent::single(0.0, 1.0, -1.0, 0.0)]).is_err());
        assert!(Sinusoid::new(vec![SinusoidComponent::single(0.0, 1.0, f64::NAN, 0.0)]).is_err());
        assert!(Sinusoid::new(vec![SinusoidComponent::single(0.0, f64::NAN, 1.0, 0.0)]).is_err());
        assert!(Sinusoid::new(vec![SinusoidComponent::constant(f64::INFINITY)]).is_err());
        assert_eq!(
            Sinusoid::new(vec![]).unwrap_err(),
            TrajectoryError::ZeroDimension
        );
    }

    #[test]
    fn loader_reference_passes_through_waypoints() {
        let (times, values) = loader_waypoints();
        let s = CubicSpline::new(&times, &values).unwrap();
        let m = MinimumJerk::new(&times, &values).unwrap();
        assert_eq!(s.dim(), 3);
        assert_eq!((s.start_time(), s.end_time()), (0.0, 8.0));
        for r in [&s as &dyn Reference, &m as &dyn Reference] {
            for (t, v) in times.iter().zip(&values) {
                let (p, _, _) = eval_vec(r, *t);
                for k in 0..3 {
                    assert_abs_diff_eq!(p[k], v[k], epsilon = 1e-12);
                }
            }
        }
        // Closed path: ends at rest at the start point.
        let (_, v_end, _) = eval_vec(&s, 8.0);
        for x in v_end {
            assert_abs_diff_eq!(x, 0.0, epsilon = 1e-12);
        }
    }

    #[test]
    fn waypoints_accessors_and_conversion_round_trip() {
        let (times, values) = loader_waypoints();
        let s = CubicSpline::new(&times, &values).unwrap();
        assert_eq!(s.times(), &times[..]);
        assert_eq!(s.waypoint(1), Some(&values[1][..]));
        assert_eq!(s.waypoint(5), None);
        let w: Waypoints = s.clone().into();
        assert_eq!(w.times, times);
        assert_eq!(w.values, values);
        assert_eq!(w.validate(), Ok(3));
        assert_eq!(CubicSpline::try_from(w.clone()).unwrap(), s);
        let m = MinimumJerk::from_waypoints(&w).unwrap();
        assert_eq!(Waypoints::from(m), w);
        let bad = Waypoints {
            times: vec![0.0, 0.0],
            values: vec![vec![1.0], vec![1.0]],
        };
        assert!(CubicSpline::try_from(bad).is_err());
    }
}
