//! Performance metrics for simulated runs (paper §5.3).
//!
//! * [`sample_entropy`] / [`sample_entropy_default`] – Richman–Moorman sample
//!   entropy (SampEn), a regularity measure of a time series;
//!   [`cumulative_sample_entropy`] evaluates it on growing prefixes and
//!   [`resample_uniform`] builds the equally spaced series `X^N` it is applied to.
//! * [`non_regenerative_power`] – `Σ max(pᵢ q̇ᵢ, 0)`, the power actuators must
//!   supply when they cannot recover energy (the paper's *Ramp*).
//! * Accumulators fed one sample at a time during a simulation:
//!   [`TrackingError`], [`LimitTime`], [`PeakTracker`], [`RunningMean`].
//!
//! Nothing here panics on bad input or returns NaN silently: invalid input
//! gives a [`MetricsError`].

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Errors raised by the metric functions and accumulators.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MetricsError {
    /// Sample entropy is undefined because no template pairs matched.
    #[error("sample entropy is undefined: A = {a} matching pairs of length m+1 and B = {b} of length m (both must be > 0); use a longer series or a larger tolerance r")]
    Undefined {
        /// Number of matching template pairs of length m+1.
        a: u64,
        /// Number of matching template pairs of length m.
        b: u64,
    },
    /// The series is too short for the embedding dimension.
    #[error("series has N = {n} samples but sample entropy with m = {m} needs N > m + 1 (at least {min} samples); use a longer series or a smaller m", min = .m + 2)]
    SeriesTooShort {
        /// Number of samples.
        n: usize,
        /// Embedding dimension.
        m: usize,
    },
    /// The embedding dimension is zero.
    #[error("embedding dimension m must be at least 1 (m = 2 is the usual choice)")]
    ZeroEmbedding,
    /// The tolerance `r` (or the factor used to compute it) is not a finite positive number.
    #[error("tolerance {what} must be finite and > 0, got {value}")]
    InvalidTolerance {
        /// Which parameter (`"r"` or `"r_factor"`).
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The series has zero standard deviation, so `r = factor·σ` would be 0.
    #[error("the series of {n} samples is constant (standard deviation 0), so r = factor·σ is 0 and sample entropy is undefined; pass an explicit r > 0 to sample_entropy")]
    ConstantSeries {
        /// Number of samples.
        n: usize,
    },
    /// An input value is NaN or infinite.
    #[error("{what}[{index}] is not finite ({value}); remove or repair non-finite samples")]
    NonFinite {
        /// Which input.
        what: &'static str,
        /// Index of the offending value.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// Two inputs that must have the same length do not.
    #[error("{what}: expected length {expected}, got {got}")]
    LengthMismatch {
        /// Which input / relation.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// A parameter is out of its valid range.
    #[error("invalid parameter {what}: {reason}")]
    InvalidParameter {
        /// Parameter name.
        what: &'static str,
        /// What is wrong and what is expected.
        reason: String,
    },
    /// A sample's time is earlier than the previous sample's.
    #[error("sample time {t} is earlier than the previous sample time {prev}; push samples in non-decreasing time order")]
    TimeWentBackwards {
        /// Previous sample time.
        prev: f64,
        /// Offending sample time.
        t: f64,
    },
    /// A lower limit exceeds the upper limit (or one is NaN).
    #[error("limits of coordinate {index} are invalid: lo = {lo}, hi = {hi}; need lo <= hi (infinite limits are allowed, NaN is not)")]
    InvalidLimits {
        /// Coordinate index.
        index: usize,
        /// Lower limit.
        lo: f64,
        /// Upper limit.
        hi: f64,
    },
    /// A computed result is not finite (overflow).
    #[error("{what} is not finite ({value}); the inputs are too large")]
    NonFiniteResult {
        /// Which quantity.
        what: &'static str,
        /// The value.
        value: f64,
    },
}

fn check_finite(what: &'static str, x: &[f64]) -> Result<(), MetricsError> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(MetricsError::NonFinite {
            what,
            index,
            value: x[index],
        }),
        None => Ok(()),
    }
}

/// Population standard deviation `σ = sqrt(Σ(xᵢ − x̄)² / N)` (two-pass).
///
/// Returns 0 for an empty slice. The caller must ensure the data is finite.
pub fn population_std(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    (x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n).sqrt()
}

/// Match counts `(A, B)` of Richman–Moorman sample entropy.
///
/// Over the `N − m` starting points `i = 0..N−m−1` (the same set for both
/// lengths), `B` counts the pairs `i < j` whose length-`m` templates
/// `x[i..i+m]`, `x[j..j+m]` are within Chebyshev distance `< r`, and `A` the
/// pairs whose length-`m+1` templates are. Self-matches are excluded.
///
/// Note the strict `< r` (PhysioNet's `sampen.c` uses `≤ r`; the two differ
/// only when a distance equals `r` exactly).
///
/// Errors: `m == 0`, `N ≤ m + 1`, `r` not finite and > 0, non-finite data.
pub fn sample_entropy_counts(x: &[f64], m: usize, r: f64) -> Result<(u64, u64), MetricsError> {
    if m == 0 {
        return Err(MetricsError::ZeroEmbedding);
    }
    let n = x.len();
    if n <= m + 1 {
        return Err(MetricsError::SeriesTooShort { n, m });
    }
    if !(r.is_finite() && r > 0.0) {
        return Err(MetricsError::InvalidTolerance {
            what: "r",
            value: r,
        });
    }
    check_finite("x", x)?;
    let count = n - m; // number of templates
    let (mut a, mut b) = (0u64, 0u64);
    for i in 0..count {
        for j in i + 1..count {
            if (0..m).all(|k| (x[i + k] - x[j + k]).abs() < r) {
                b += 1;
                // j ≤ N − m − 1, so x[j + m] exists.
                if (x[i + m] - x[j + m]).abs() < r {
                    a += 1;
                }
            }
        }
    }
    Ok((a, b))
}

/// Richman–Moorman sample entropy `SampEn(m, r) = −ln(A / B)` (see
/// [`sample_entropy_counts`] for the definition of `A` and `B`).
///
/// Errors: those of [`sample_entropy_counts`], and
/// [`MetricsError::Undefined`] when `A = 0` or `B = 0` (instead of returning
/// `inf`/NaN).
pub fn sample_entropy(x: &[f64], m: usize, r: f64) -> Result<f64, MetricsError> {
    let (a, b) = sample_entropy_counts(x, m, r)?;
    if a == 0 || b == 0 {
        return Err(MetricsError::Undefined { a, b });
    }
    Ok((b as f64).ln() - (a as f64).ln())
}

/// Sample entropy with the conventional parameters `m = 2`, `r = 0.2·σ`.
///
/// `σ` is the *population* standard deviation (divisor `N`, see
/// [`population_std`]), as NumPy's default `std`; the sample standard
/// deviation (divisor `N − 1`) would give an `r` larger by `sqrt(N/(N−1))`,
/// a negligible difference for the long series SampEn is meant for.
///
/// Errors: non-finite data, fewer than 4 samples, a constant series
/// ([`MetricsError::ConstantSeries`]), and those of [`sample_entropy`].
pub fn sample_entropy_default(x: &[f64]) -> Result<f64, MetricsError> {
    sample_entropy_scaled(x, 2, 0.2)
}

/// SampEn with `r = r_factor · σ_population(x)`.
fn sample_entropy_scaled(x: &[f64], m: usize, r_factor: f64) -> Result<f64, MetricsError> {
    if m == 0 {
        return Err(MetricsError::ZeroEmbedding);
    }
    if x.len() <= m + 1 {
        return Err(MetricsError::SeriesTooShort { n: x.len(), m });
    }
    check_finite("x", x)?;
    let sigma = population_std(x);
    if sigma == 0.0 {
        return Err(MetricsError::ConstantSeries { n: x.len() });
    }
    sample_entropy(x, m, r_factor * sigma)
}

/// One entry of [`cumulative_sample_entropy`]: prefix length and its SampEn.
pub type PrefixEntropy = (usize, Result<f64, MetricsError>);

/// Sample entropy of growing prefixes of `x`.
///
/// Evaluates SampEn on `x[..L]` for `L = min_len, min_len + step, …` up to
/// `N = x.len()`; if `N` is not on that grid it is appended as the last length,
/// so the whole series is always included. For each prefix
/// `r = r_factor · σ` with `σ` the population standard deviation of that
/// prefix. Returns `(L, SampEn result)` pairs; a prefix whose SampEn is
/// undefined (or constant) carries its error rather than aborting the sweep.
///
/// The paper uses `N = 1000` resampled points, prefixes from 100, `m = 2`,
/// `r_factor = 0.2`.
///
/// Errors (for the whole call): `step == 0`, `m == 0`, `min_len ≤ m + 1`,
/// `min_len > N`, `r_factor` not finite and > 0, non-finite data.
pub fn cumulative_sample_entropy(
    x: &[f64],
    m: usize,
    r_factor: f64,
    min_len: usize,
    step: usize,
) -> Result<Vec<PrefixEntropy>, MetricsError> {
    if step == 0 {
        return Err(MetricsError::InvalidParameter {
            what: "step",
            reason: "must be at least 1".into(),
        });
    }
    if m == 0 {
        return Err(MetricsError::ZeroEmbedding);
    }
    if min_len <= m + 1 {
        return Err(MetricsError::InvalidParameter {
            what: "min_len",
            reason: format!(
                "must exceed m + 1 = {} (got {min_len}); SampEn needs more than m + 1 samples",
                m + 1
            ),
        });
    }
    if min_len > x.len() {
        return Err(MetricsError::InvalidParameter {
            what: "min_len",
            reason: format!(
                "{min_len} exceeds the series length {}; use a smaller min_len",
                x.len()
            ),
        });
    }
    if !(r_factor.is_finite() && r_factor > 0.0) {
        return Err(MetricsError::InvalidTolerance {
            what: "r_factor",
            value: r_factor,
        });
    }
    check_finite("x", x)?;
    let n = x.len();
    let mut out: Vec<PrefixEntropy> = (min_len..=n)
        .step_by(step)
        .map(|len| (len, sample_entropy_scaled(&x[..len], m, r_factor)))
        .collect();
    if out.last().map(|(len, _)| *len) != Some(n) {
        out.push((n, sample_entropy_scaled(x, m, r_factor)));
    }
    Ok(out)
}

/// Linearly interpolates the series `(t, x)` onto `n` equally spaced times
/// `t₀ + k·(t_f − t₀)/n`, `k = 1, …, n` (the paper's `X^N`; with `t₀ = 0` these
/// are `t_f/n, 2t_f/n, …, t_f`). The last sample is exactly `x` at `t_f`.
///
/// `t` must be non-decreasing with `t_f > t₀`; where times repeat, the later
/// sample wins.
///
/// Errors: `n == 0`, length mismatch, fewer than 2 samples, non-finite input,
/// decreasing times, zero duration.
pub fn resample_uniform(t: &[f64], x: &[f64], n: usize) -> Result<Vec<f64>, MetricsError> {
    if n == 0 {
        return Err(MetricsError::InvalidParameter {
            what: "n",
            reason: "number of resampled points must be at least 1".into(),
        });
    }
    if t.len() != x.len() {
        return Err(MetricsError::LengthMismatch {
            what: "x must have one value per time stamp in t",
            expected: t.len(),
            got: x.len(),
        });
    }
    if t.len() < 2 {
        return Err(MetricsError::InvalidParameter {
            what: "t",
            reason: format!("need at least 2 samples to interpolate, got {}", t.len()),
        });
    }
    check_finite("t", t)?;
    check_finite("x", x)?;
    if let Some(w) = t.windows(2).find(|w| w[1] < w[0]) {
        return Err(MetricsError::TimeWentBackwards {
            prev: w[0],
            t: w[1],
        });
    }
    let (t0, tf) = (t[0], t[t.len() - 1]);
    if tf <= t0 {
        return Err(MetricsError::InvalidParameter {
            what: "t",
            reason: format!("time span is zero (t starts and ends at {t0}); need t_f > t_0"),
        });
    }
    let last = x[x.len() - 1];
    let out = (1..=n)
        .map(|k| {
            if k == n {
                return last;
            }
            let s = t0 + (tf - t0) * (k as f64) / (n as f64);
            // First index with t > s; 1 ≤ idx since t[0] = t0 < s.
            let idx = t.partition_point(|&ti| ti <= s);
            if idx >= t.len() {
                return last;
            }
            let (ta, tb) = (t[idx - 1], t[idx]); // ta ≤ s < tb
            let w = (s - ta) / (tb - ta);
            x[idx - 1] + w * (x[idx] - x[idx - 1])
        })
        .collect();
    Ok(out)
}

/// Non-regenerative actuator power `Σ max(pᵢ q̇ᵢ, 0)` (the paper's *Ramp*):
/// negative (braking) power is not recovered.
///
/// Errors: length mismatch, non-finite input or result.
pub fn non_regenerative_power(p: &[f64], qdot: &[f64]) -> Result<f64, MetricsError> {
    if p.len() != qdot.len() {
        return Err(MetricsError::LengthMismatch {
            what: "qdot must have one entry per actuator force in p",
            expected: p.len(),
            got: qdot.len(),
        });
    }
    check_finite("p", p)?;
    check_finite("qdot", qdot)?;
    let power: f64 = p.iter().zip(qdot).map(|(a, b)| (a * b).max(0.0)).sum();
    finite_result("non-regenerative power", power)
}

fn finite_result(what: &'static str, value: f64) -> Result<f64, MetricsError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(MetricsError::NonFiniteResult { what, value })
    }
}

/// Checks a new sample time against the previous one.
fn check_time(prev: Option<f64>, t: f64) -> Result<f64, MetricsError> {
    if !t.is_finite() {
        return Err(MetricsError::NonFinite {
            what: "t",
            index: 0,
            value: t,
        });
    }
    match prev {
        Some(p) if t < p => Err(MetricsError::TimeWentBackwards { prev: p, t }),
        Some(p) => Ok(t - p),
        None => Ok(0.0),
    }
}

/// Summary of a [`TrackingError`] accumulator.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrackingSummary {
    /// Number of samples.
    pub samples: usize,
    /// Time between first and last sample.
    pub duration: f64,
    /// Per-sample RMS of the position error norm: `sqrt(mean_k ‖e_pos,k‖²)`.
    pub position_rms: f64,
    /// Time-weighted RMS: `sqrt((1/T)∫‖e_pos‖² dt)`, trapezoid rule.
    pub position_rms_time_weighted: f64,
    /// Maximum position error norm.
    pub position_max: f64,
    /// Per-sample RMS of the angle error magnitude.
    pub angle_rms: f64,
    /// Time-weighted RMS of the angle error magnitude (trapezoid rule).
    pub angle_rms_time_weighted: f64,
    /// Maximum angle error magnitude.
    pub angle_max: f64,
}

/// Accumulates tracking-error statistics, separating position and angle
/// components of the error vector.
///
/// Each sample's *position error* is the Euclidean norm of the components
/// flagged as positions; its *angle error* is the Euclidean norm of the
/// components flagged as angles (for a single angle component, its absolute
/// value). Both a plain per-sample RMS and a time-weighted (trapezoid) RMS are
/// reported; with zero duration (a single sample, or all samples at one time)
/// the time-weighted RMS equals the per-sample RMS. If the mask has no position
/// (or no angle) components that error is identically 0.
// Serialize only: deserializing could bypass the constructor's validation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrackingError {
    angle_mask: Vec<bool>,
    samples: usize,
    first_t: f64,
    last_t: Option<f64>,
    last_sq: (f64, f64),
    sum_sq: (f64, f64),
    integral_sq: (f64, f64),
    max: (f64, f64),
}

impl TrackingError {
    /// New accumulator; `angle_mask[k]` is `true` if error component `k` is an
    /// angle (radians) and `false` if it is a position.
    ///
    /// Errors: empty mask.
    pub fn new(angle_mask: Vec<bool>) -> Result<Self, MetricsError> {
        if angle_mask.is_empty() {
            return Err(MetricsError::InvalidParameter {
                what: "angle_mask",
                reason: "must have one entry per error component (got none)".into(),
            });
        }
        Ok(Self {
            angle_mask,
            samples: 0,
            first_t: 0.0,
            last_t: None,
            last_sq: (0.0, 0.0),
            sum_sq: (0.0, 0.0),
            integral_sq: (0.0, 0.0),
            max: (0.0, 0.0),
        })
    }

    /// Error dimension (mask length).
    pub fn dim(&self) -> usize {
        self.angle_mask.len()
    }

    /// Adds the error vector `error` (desired − actual, or the reverse) at time `t`.
    ///
    /// Errors (the sample is then ignored): wrong length, non-finite values,
    /// `t` earlier than the previous sample.
    pub fn push(&mut self, t: f64, error: &[f64]) -> Result<(), MetricsError> {
        if error.len() != self.angle_mask.len() {
            return Err(MetricsError::LengthMismatch {
                what: "tracking error vector must match the angle mask",
                expected: self.angle_mask.len(),
                got: error.len(),
            });
        }
        check_finite("error", error)?;
        let dt = check_time(self.last_t, t)?;
        let (mut pos_sq, mut ang_sq) = (0.0, 0.0);
        for (&e, &is_angle) in error.iter().zip(&self.angle_mask) {
            if is_angle {
                ang_sq += e * e;
            } else {
                pos_sq += e * e;
            }
        }
        if self.last_t.is_none() {
            self.first_t = t;
        } else {
            self.integral_sq.0 += 0.5 * dt * (self.last_sq.0 + pos_sq);
            self.integral_sq.1 += 0.5 * dt * (self.last_sq.1 + ang_sq);
        }
        self.samples += 1;
        self.last_t = Some(t);
        self.last_sq = (pos_sq, ang_sq);
        self.sum_sq.0 += pos_sq;
        self.sum_sq.1 += ang_sq;
        self.max.0 = self.max.0.max(pos_sq.sqrt());
        self.max.1 = self.max.1.max(ang_sq.sqrt());
        Ok(())
    }

    /// Number of samples pushed.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Statistics so far; `None` before the first sample.
    pub fn summary(&self) -> Option<TrackingSummary> {
        let last_t = self.last_t?;
        let n = self.samples as f64;
        let duration = last_t - self.first_t;
        let rms = |s: f64| (s / n).sqrt();
        let tw = |integral: f64, sum: f64| {
            if duration > 0.0 {
                (integral / duration).sqrt()
            } else {
                rms(sum)
            }
        };
        Some(TrackingSummary {
            samples: self.samples,
            duration,
            position_rms: rms(self.sum_sq.0),
            position_rms_time_weighted: tw(self.integral_sq.0, self.sum_sq.0),
            position_max: self.max.0,
            angle_rms: rms(self.sum_sq.1),
            angle_rms_time_weighted: tw(self.integral_sq.1, self.sum_sq.1),
            angle_max: self.max.1,
        })
    }
}

/// Accumulates, per coordinate, the time spent beyond joint limits.
///
/// A coordinate is *beyond* its limits when `q < lo` or `q > hi` (being exactly
/// at a limit does not count). Samples are treated as a zero-order hold: the
/// interval `[t_{k−1}, t_k]` is attributed to the state at `t_{k−1}`, so the
/// state of the last sample has no time attached.
// Serialize only: deserializing could bypass the constructor's validation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitTime {
    lo: Vec<f64>,
    hi: Vec<f64>,
    time_beyond: Vec<f64>,
    max_excess: Vec<f64>,
    prev_beyond: Vec<bool>,
    any_time: f64,
    first_t: Option<f64>,
    last_t: Option<f64>,
}

impl LimitTime {
    /// New accumulator with lower limits `lo` and upper limits `hi` (infinite
    /// values mean unbounded).
    ///
    /// Errors: empty or different lengths, NaN limits, `lo > hi`.
    pub fn new(lo: Vec<f64>, hi: Vec<f64>) -> Result<Self, MetricsError> {
        if lo.len() != hi.len() {
            return Err(MetricsError::LengthMismatch {
                what: "hi must have one entry per lower limit in lo",
                expected: lo.len(),
                got: hi.len(),
            });
        }
        if lo.is_empty() {
            return Err(MetricsError::InvalidParameter {
                what: "lo/hi",
                reason: "need limits for at least one coordinate".into(),
            });
        }
        for (index, (&l, &h)) in lo.iter().zip(&hi).enumerate() {
            // Also rejects NaN limits.
            if l.is_nan() || h.is_nan() || l > h {
                return Err(MetricsError::InvalidLimits {
                    index,
                    lo: l,
                    hi: h,
                });
            }
        }
        let n = lo.len();
        Ok(Self {
            lo,
            hi,
            time_beyond: vec![0.0; n],
            max_excess: vec![0.0; n],
            prev_beyond: vec![false; n],
            any_time: 0.0,
            first_t: None,
            last_t: None,
        })
    }

    /// Number of coordinates.
    pub fn dim(&self) -> usize {
        self.lo.len()
    }

    /// Adds the coordinates `q` at time `t`.
    ///
    /// Errors (the sample is then ignored): wrong length, non-finite values,
    /// `t` earlier than the previous sample.
    pub fn push(&mut self, t: f64, q: &[f64]) -> Result<(), MetricsError> {
        if q.len() != self.lo.len() {
            return Err(MetricsError::LengthMismatch {
                what: "q must have one entry per limited coordinate",
                expected: self.lo.len(),
                got: q.len(),
            });
        }
        check_finite("q", q)?;
        let dt = check_time(self.last_t, t)?;
        if self.prev_beyond.iter().any(|&b| b) {
            self.any_time += dt;
        }
        for (k, &qk) in q.iter().enumerate() {
            if self.prev_beyond[k] {
                self.time_beyond[k] += dt;
            }
            let excess = (self.lo[k] - qk).max(qk - self.hi[k]);
            self.prev_beyond[k] = excess > 0.0;
            if excess > self.max_excess[k] {
                self.max_excess[k] = excess;
            }
        }
        self.first_t.get_or_insert(t);
        self.last_t = Some(t);
        Ok(())
    }

    /// Time spent beyond the limits, per coordinate.
    pub fn time_beyond(&self) -> &[f64] {
        &self.time_beyond
    }

    /// Time during which at least one coordinate was beyond its limits.
    pub fn any_time_beyond(&self) -> f64 {
        self.any_time
    }

    /// Largest distance beyond a limit seen, per coordinate (0 if never beyond).
    pub fn max_excess(&self) -> &[f64] {
        &self.max_excess
    }

    /// Time between the first and last sample.
    pub fn duration(&self) -> f64 {
        match (self.first_t, self.last_t) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }
}

/// Per-component running maximum of `|value|`.
// Serialize only: deserializing could bypass the constructor's validation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PeakTracker {
    peaks: Vec<f64>,
    samples: usize,
}

impl PeakTracker {
    /// New tracker for `dim` components (peaks start at 0).
    ///
    /// Errors: `dim == 0`.
    pub fn new(dim: usize) -> Result<Self, MetricsError> {
        if dim == 0 {
            return Err(MetricsError::InvalidParameter {
                what: "dim",
                reason: "a peak tracker needs at least one component".into(),
            });
        }
        Ok(Self {
            peaks: vec![0.0; dim],
            samples: 0,
        })
    }

    /// Adds one sample.
    ///
    /// Errors (the sample is then ignored): wrong length, non-finite values.
    pub fn push(&mut self, values: &[f64]) -> Result<(), MetricsError> {
        if values.len() != self.peaks.len() {
            return Err(MetricsError::LengthMismatch {
                what: "peak tracker sample",
                expected: self.peaks.len(),
                got: values.len(),
            });
        }
        check_finite("values", values)?;
        for (p, v) in self.peaks.iter_mut().zip(values) {
            *p = p.max(v.abs());
        }
        self.samples += 1;
        Ok(())
    }

    /// Running max `|value|` per component.
    pub fn peaks(&self) -> &[f64] {
        &self.peaks
    }

    /// Largest peak over all components.
    pub fn overall(&self) -> f64 {
        self.peaks.iter().copied().fold(0.0, f64::max)
    }

    /// Number of samples pushed.
    pub fn samples(&self) -> usize {
        self.samples
    }
}

/// Time-weighted mean of a scalar signal (e.g. kinetic energy `T(t)` or power
/// `P̄(t)`), integrating with the trapezoid rule.
// Serialize only: deserializing could bypass the accumulator's invariants.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct RunningMean {
    integral: f64,
    samples: usize,
    first_t: f64,
    last: Option<(f64, f64)>,
}

impl RunningMean {
    /// New, empty accumulator.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds the value `v` at time `t`.
    ///
    /// Errors (the sample is then ignored): non-finite `t` or `v`, `t` earlier
    /// than the previous sample.
    pub fn push(&mut self, t: f64, v: f64) -> Result<(), MetricsError> {
        if !v.is_finite() {
            return Err(MetricsError::NonFinite {
                what: "value",
                index: 0,
                value: v,
            });
        }
        let dt = check_time(self.last.map(|(lt, _)| lt), t)?;
        match self.last {
            Some((_, lv)) => self.integral += 0.5 * dt * (lv + v),
            None => self.first_t = t,
        }
        self.last = Some((t, v));
        self.samples += 1;
        Ok(())
    }

    /// Trapezoid integral `∫ v dt` from the first to the last sample.
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// Time between the first and last sample.
    pub fn duration(&self) -> f64 {
        self.last.map_or(0.0, |(t, _)| t - self.first_t)
    }

    /// Time-weighted mean `∫ v dt / duration`; with zero duration (one sample,
    /// or all at one time) the last value. `None` before the first sample.
    pub fn mean(&self) -> Option<f64> {
        let (_, lv) = self.last?;
        let d = self.duration();
        Some(if d > 0.0 { self.integral / d } else { lv })
    }

    /// Number of samples pushed.
    pub fn samples(&self) -> usize {
        self.samples
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    use crate::testing::Lcg;

    /// Independent brute-force SampEn: explicit template vectors, all ordered
    /// pairs i ≠ j (so counts are doubled, which cancels in the ratio).
    fn brute_force_sampen(x: &[f64], m: usize, r: f64) -> Option<f64> {
        let n_t = x.len() - m;
        let templates =
            |len: usize| -> Vec<Vec<f64>> { (0..n_t).map(|i| x[i..i + len].to_vec()).collect() };
        let count = |tpl: &Vec<Vec<f64>>| -> usize {
            let mut c = 0;
            for i in 0..tpl.len() {
                for j in 0..tpl.len() {
                    if i != j {
                        let d = tpl[i]
                            .iter()
                            .zip(&tpl[j])
                            .map(|(a, b)| (a - b).abs())
                            .fold(0.0, f64::max);
                        if d < r {
                            c += 1;
                        }
                    }
                }
            }
            c
        };
        let b = count(&templates(m));
        let a = count(&templates(m + 1));
        (a > 0 && b > 0).then(|| -((a as f64) / (b as f64)).ln())
    }

    fn sample_std(x: &[f64]) -> f64 {
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    }

    #[test]
    fn sampen_reference_example_is_ln2() {
        // Length-2 templates (i = 0..6): (0,1) (1,5) (5,4) (4,1) (1,0) (0,1) (1,5)
        // → B = 2 pairs {0,5}, {1,6}; length 3: (0,1,5) matches at {0,5} only → A = 1.
        // Population σ = 1.931 (r = 0.386), sample σ = 2.048 (r = 0.410): with
        // integer data every r in (0, 1] gives the same counts, so BOTH
        // conventions yield ln 2.
        let x = [0.0, 1.0, 5.0, 4.0, 1.0, 0.0, 1.0, 5.0, 3.0];
        assert_eq!(
            sample_entropy_counts(&x, 2, 0.2 * population_std(&x)),
            Ok((1, 2))
        );
        let pop = sample_entropy(&x, 2, 0.2 * population_std(&x)).unwrap();
        let smp = sample_entropy(&x, 2, 0.2 * sample_std(&x)).unwrap();
        assert_abs_diff_eq!(pop, std::f64::consts::LN_2, epsilon = 1e-15);
        assert_abs_diff_eq!(smp, std::f64::consts::LN_2, epsilon = 1e-15);
        assert_abs_diff_eq!(sample_entropy_default(&x).unwrap(), std::f64::consts::LN_2);
        assert_abs_diff_eq!(
            population_std(&x),
            (78.0 / 9.0 - (20.0f64 / 9.0).powi(2)).sqrt()
        );
    }

    #[test]
    fn sampen_matches_brute_force_on_random_data() {
        let mut rng = Lcg(12345);
        for trial in 0..20 {
            let n = 30 + 7 * trial;
            let x: Vec<f64> = (0..n).map(|_| rng.next_f64() * 3.0 - 1.0).collect();
            for m in 1..=3 {
                for rf in [0.15, 0.2, 0.35] {
                    let r = rf * population_std(&x);
                    let fast = sample_entropy(&x, m, r).ok();
                    let slow = brute_force_sampen(&x, m, r);
                    match (fast, slow) {
                        (Some(a), Some(b)) => assert_abs_diff_eq!(a, b, epsilon = 1e-12),
                        (None, None) => {}
                        other => panic!("n={n} m={m} rf={rf}: {other:?}"),
                    }
                }
            }
        }
    }

    #[test]
    fn sine_is_more_regular_than_noise() {
        let n = 600;
        let sine: Vec<f64> = (0..n)
            .map(|i| (2.0 * std::f64::consts::PI * i as f64 / 25.0).sin())
            .collect();
        let mut rng = Lcg(987654321);
        let noise: Vec<f64> = (0..n).map(|_| rng.next_f64() - 0.5).collect();
        let s = sample_entropy_default(&sine).unwrap();
        let w = sample_entropy_default(&noise).unwrap();
        assert!(s < 0.5, "sine SampEn {s}");
        assert!(w > 1.5, "noise SampEn {w}");
        assert!(s < w);
    }

    #[test]
    fn sampen_errors() {
        let x = [0.0, 1.0, 5.0, 4.0, 1.0, 0.0, 1.0, 5.0, 3.0];
        assert_eq!(
            sample_entropy(&x[..3], 2, 0.5),
            Err(MetricsError::SeriesTooShort { n: 3, m: 2 })
        );
        assert!(sample_entropy(&x, 2, 0.0).is_err());
        assert!(sample_entropy(&x, 2, -1.0).is_err());
        assert!(sample_entropy(&x, 2, f64::NAN).is_err());
        assert_eq!(sample_entropy(&x, 0, 0.5), Err(MetricsError::ZeroEmbedding));
        let mut bad = x.to_vec();
        bad[4] = f64::NAN;
        assert!(matches!(
            sample_entropy(&bad, 2, 0.5),
            Err(MetricsError::NonFinite { index: 4, .. })
        ));
        assert!(matches!(
            sample_entropy_default(&bad),
            Err(MetricsError::NonFinite { index: 4, .. })
        ));
        // Strictly increasing series: no length-2 matches at small r.
        let ramp: Vec<f64> = (0..10).map(f64::from).collect();
        let e = sample_entropy(&ramp, 2, 0.5).unwrap_err();
        assert_eq!(e, MetricsError::Undefined { a: 0, b: 0 });
        assert!(e.to_string().contains("undefined"));
        // B > 0 but A = 0: length-2 templates match only at {0, 3}, length 3 never.
        let y = [0.0, 0.0, 5.0, 0.0, 0.0, 9.0];
        assert_eq!(sample_entropy_counts(&y, 2, 0.5), Ok((0, 1)));
        assert_eq!(
            sample_entropy(&y, 2, 0.5),
            Err(MetricsError::Undefined { a: 0, b: 1 })
        );
        let c = [2.0; 10];
        let e = sample_entropy_default(&c).unwrap_err();
        assert_eq!(e, MetricsError::ConstantSeries { n: 10 });
        assert!(e.to_string().contains("constant"));
    }

    #[test]
    fn cumulative_sampen_prefixes() {
        let mut rng = Lcg(42);
        let x: Vec<f64> = (0..250).map(|_| rng.next_f64()).collect();
        let out = cumulative_sample_entropy(&x, 2, 0.2, 100, 70).unwrap();
        let lens: Vec<usize> = out.iter().map(|(l, _)| *l).collect();
        assert_eq!(lens, vec![100, 170, 240, 250]);
        for (len, res) in &out {
            let prefix = &x[..*len];
            let direct = sample_entropy(prefix, 2, 0.2 * population_std(prefix));
            assert_eq!(res, &direct);
        }
        let out = cumulative_sample_entropy(&x, 2, 0.2, 100, 50).unwrap();
        assert_eq!(out.len(), 4); // 100, 150, 200, 250
        assert!(cumulative_sample_entropy(&x, 2, 0.2, 100, 0).is_err());
        assert!(cumulative_sample_entropy(&x, 2, 0.2, 300, 1).is_err());
        assert!(cumulative_sample_entropy(&x, 2, 0.2, 3, 1).is_err());
        assert!(cumulative_sample_entropy(&x, 2, -0.2, 100, 1).is_err());
        // A constant prefix carries its error without aborting the sweep.
        let mut z = vec![1.0; 20];
        z.extend((0..40).map(|_| rng.next_f64()));
        let out = cumulative_sample_entropy(&z, 2, 0.2, 10, 10).unwrap();
        assert_eq!(out[0], (10, Err(MetricsError::ConstantSeries { n: 10 })));
        assert!(out.last().unwrap().1.is_ok());
    }

    #[test]
    fn resample_uniform_hand_values() {
        let x = [0.0, 10.0, 0.0];
        let r = resample_uniform(&[0.0, 1.0, 2.0], &x, 4).unwrap();
        assert_eq!(r, vec![5.0, 10.0, 5.0, 0.0]);
        // Start time offset: samples at t0 + k (tf − t0)/n.
        let r = resample_uniform(&[1.0, 2.0, 3.0], &x, 4).unwrap();
        assert_eq!(r, vec![5.0, 10.0, 5.0, 0.0]);
        // Non-uniform input times, repeated time stamp (later sample wins).
        let r = resample_uniform(&[0.0, 0.5, 0.5, 2.0], &[0.0, 1.0, 3.0, 6.0], 2).unwrap();
        assert_abs_diff_eq!(r[0], 3.0 + 3.0 * (0.5 / 1.5), epsilon = 1e-12);
        assert_eq!(r[1], 6.0);
        assert!(resample_uniform(&[0.0, 1.0], &[0.0], 3).is_err());
        assert!(resample_uniform(&[0.0, 1.0], &[0.0, 1.0], 0).is_err());
        assert!(resample_uniform(&[0.0, 0.0], &[0.0, 1.0], 3).is_err());
        assert!(resample_uniform(&[0.0, 2.0, 1.0], &[0.0, 1.0, 2.0], 3).is_err());
        assert!(resample_uniform(&[0.0, 1.0], &[0.0, f64::NAN], 3).is_err());
    }

    #[test]
    fn power_hand_values() {
        assert_eq!(
            non_regenerative_power(&[1.0, -2.0, 3.0], &[2.0, 1.0, -1.0]),
            Ok(2.0)
        );
        assert_eq!(
            non_regenerative_power(&[-1.0, -2.0], &[-1.0, -3.0]),
            Ok(7.0)
        );
        assert!(non_regenerative_power(&[1.0], &[1.0, 2.0]).is_err());
        assert!(non_regenerative_power(&[f64::NAN], &[1.0]).is_err());
        assert!(non_regenerative_power(&[1e300], &[1e300]).is_err());
    }

    #[test]
    fn tracking_error_hand_values() {
        let mut te = TrackingError::new(vec![false, false, true]).unwrap();
        assert!(te.summary().is_none());
        te.push(0.0, &[3.0, 4.0, 0.1]).unwrap();
        te.push(1.0, &[0.0, 0.0, -0.3]).unwrap();
        te.push(3.0, &[6.0, 8.0, 0.2]).unwrap();
        let s = te.summary().unwrap();
        assert_eq!(s.samples, 3);
        assert_abs_diff_eq!(s.duration, 3.0);
        assert_abs_diff_eq!(s.position_rms, (125.0f64 / 3.0).sqrt(), epsilon = 1e-12);
        // ∫‖e‖² = (25+0)/2·1 + (0+100)/2·2 = 112.5 over 3 s.
        assert_abs_diff_eq!(
            s.position_rms_time_weighted,
            37.5f64.sqrt(),
            epsilon = 1e-12
        );
        assert_abs_diff_eq!(s.position_max, 10.0);
        assert_abs_diff_eq!(s.angle_rms, (0.14f64 / 3.0).sqrt(), epsilon = 1e-12);
        // (0.01+0.09)/2·1 + (0.09+0.04)/2·2 = 0.18 over 3 s.
        assert_abs_diff_eq!(s.angle_rms_time_weighted, 0.06f64.sqrt(), epsilon = 1e-12);
        assert_abs_diff_eq!(s.angle_max, 0.3);
        // Bad samples are rejected and do not change the statistics.
        assert!(te.push(4.0, &[1.0, 2.0]).is_err());
        assert!(te.push(2.0, &[1.0, 2.0, 3.0]).is_err());
        assert!(te.push(4.0, &[f64::NAN, 2.0, 3.0]).is_err());
        assert_eq!(te.summary().unwrap(), s);
        assert!(TrackingError::new(vec![]).is_err());
        // Single sample: time-weighted RMS falls back to the sample value.
        let mut one = TrackingError::new(vec![false, true]).unwrap();
        one.push(5.0, &[2.0, -0.5]).unwrap();
        let s = one.summary().unwrap();
        assert_eq!(
            (s.position_rms_time_weighted, s.angle_rms_time_weighted),
            (2.0, 0.5)
        );
    }

    #[test]
    fn limit_time_hand_values() {
        let mut lt = LimitTime::new(vec![-1.0, 0.0], vec![1.0, 2.0]).unwrap();
        lt.push(0.0, &[0.0, 3.0]).unwrap(); // coord 1 beyond (excess 1)
        lt.push(0.5, &[1.5, 1.0]).unwrap(); // coord 0 beyond (excess 0.5)
        lt.push(2.0, &[2.0, -1.5]).unwrap(); // both beyond (excess 1, 1.5)
        lt.push(3.0, &[1.0, 0.0]).unwrap(); // at the limit: not beyond
        lt.push(4.0, &[0.0, 0.0]).unwrap();
        // Zero-order hold: [0,0.5]→c1, [0.5,2]→c0, [2,3]→both, [3,4]→none.
        assert_eq!(lt.time_beyond(), &[2.5, 1.5]);
        assert_abs_diff_eq!(lt.any_time_beyond(), 3.0);
        assert_eq!(lt.max_excess(), &[1.0, 1.5]);
        assert_abs_diff_eq!(lt.duration(), 4.0);
        assert!(lt.push(3.5, &[0.0, 0.0]).is_err());
        assert!(lt.push(5.0, &[0.0]).is_err());
        assert!(LimitTime::new(vec![1.0], vec![0.0]).is_err());
        assert!(LimitTime::new(vec![f64::NAN], vec![0.0]).is_err());
        assert!(LimitTime::new(vec![0.0], vec![1.0, 2.0]).is_err());
        assert!(LimitTime::new(vec![], vec![]).is_err());
        let unbounded = LimitTime::new(vec![f64::NEG_INFINITY], vec![f64::INFINITY]);
        assert!(unbounded.is_ok());
    }

    #[test]
    fn peak_tracker_hand_values() {
        let mut p = PeakTracker::new(2).unwrap();
        p.push(&[1.0, -2.0]).unwrap();
        p.push(&[-3.0, 1.0]).unwrap();
        p.push(&[0.5, 0.5]).unwrap();
        assert_eq!(p.peaks(), &[3.0, 2.0]);
        assert_eq!(p.overall(), 3.0);
        assert_eq!(p.samples(), 3);
        assert!(p.push(&[1.0]).is_err());
        assert!(p.push(&[f64::INFINITY, 0.0]).is_err());
        assert_eq!(p.peaks(), &[3.0, 2.0]);
        assert!(PeakTracker::new(0).is_err());
    }

    #[test]
    fn running_mean_hand_values() {
        let mut rm = RunningMean::new();
        assert_eq!(rm.mean(), None);
        rm.push(0.0, 1.0).unwrap();
        assert_eq!(rm.mean(), Some(1.0));
        rm.push(1.0, 3.0).unwrap();
        rm.push(3.0, 3.0).unwrap();
        // (1+3)/2·1 + 3·2 = 8 over 3 s.
        assert_abs_diff_eq!(rm.integral(), 8.0);
        assert_abs_diff_eq!(rm.mean().unwrap(), 8.0 / 3.0, epsilon = 1e-15);
        assert_eq!(rm.samples(), 3);
        assert!(rm.push(2.0, 1.0).is_err());
        assert!(rm.push(4.0, f64::NAN).is_err());
        assert!(rm.push(f64::INFINITY, 1.0).is_err());
        assert_abs_diff_eq!(rm.mean().unwrap(), 8.0 / 3.0, epsilon = 1e-15);
    }
}
