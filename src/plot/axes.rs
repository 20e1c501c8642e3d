//! Axis ranges, tick labels and curve decimation shared by every figure.

/// Most points drawn per curve; longer series are reduced by min/max bucketing,
/// which keeps spikes.
pub(crate) const MAX_POINTS: usize = 2000;

/// The smallest and largest finite value, if any.
pub(crate) fn finite_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    (lo <= hi).then_some((lo, hi))
}

/// `(lo, hi)` widened by `frac` of its span (or by 5 % of |lo|, or 1, when empty).
pub(crate) fn padded((lo, hi): (f64, f64), frac: f64) -> (f64, f64) {
    if hi - lo > 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        let p = (hi - lo) * frac;
        (lo - p, hi + p)
    } else {
        let p = if lo.abs() > 0.0 { 0.05 * lo.abs() } else { 1.0 };
        (lo - p, hi + p)
    }
}

/// Split at non-finite points and reduce long runs to at most [`MAX_POINTS`]
/// by keeping the min and max of each bucket.
pub(crate) fn segments(x: &[f64], y: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let n = x.len().min(y.len());
    let bucket = n.div_ceil(MAX_POINTS / 2).max(1);
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let mut i = 0;
    while i < n {
        let end = (i + bucket).min(n);
        let mut lo: Option<usize> = None;
        let mut hi: Option<usize> = None;
        let mut broken = false;
        for k in i..end {
            if !(x[k].is_finite() && y[k].is_finite()) {
                broken = true;
                continue;
            }
            if lo.is_none_or(|l| y[k] < y[l]) {
                lo = Some(k);
            }
            if hi.is_none_or(|h| y[k] > y[h]) {
                hi = Some(k);
            }
        }
        if let (Some(l), Some(h)) = (lo, hi) {
            let (a, b) = if l <= h { (l, h) } else { (h, l) };
            cur.push((x[a], y[a]));
            if b != a {
                cur.push((x[b], y[b]));
            }
        }
        if broken && !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
        i = end;
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// A tick label for value `v` on an axis spanning `span`: enough decimals for
/// the tick spacing, trailing zeros trimmed, no "-0"; scientific notation for
/// very large or very small magnitudes.
pub(crate) fn tick(v: f64, span: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    let m = v.abs().max(span.abs());
    if !(1e-3..1e5).contains(&m) {
        if v.abs() < 1e-9 * m {
            return "0".into();
        }
        return format!("{v:.2e}");
    }
    let step = span.abs() / 10.0;
    let dec = if step > 0.0 {
        (2.0 - step.log10().floor()).clamp(0.0, 9.0) as usize
    } else {
        2
    };
    let mut s = format!("{v:.dec$}");
    if s.contains('.') {
        s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    if s == "-0" {
        s = "0".into();
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_split_at_nan_and_decimate() {
        let x: Vec<f64> = (0..10).map(f64::from).collect();
        let mut y = x.clone();
        y[4] = f64::NAN;
        let s = segments(&x, &y);
        assert_eq!(s.len(), 2);
        let x: Vec<f64> = (0..100_000).map(f64::from).collect();
        let s = segments(&x, &x);
        assert!(s[0].len() <= MAX_POINTS + 2);
    }

    #[test]
    fn ticks() {
        assert_eq!(tick(-1e-17, 2.0), "0");
        assert_eq!(tick(0.25, 2.5), "0.25");
        assert_eq!(tick(100.0, 900.0), "100");
        assert_eq!(tick(0.018, 0.019), "0.018");
        assert_eq!(tick(250000.0, 1e6), "2.50e5");
    }
}
