//! Deterministic decimation of long series to a bounded number of points per line.

/// Indices `0, s, 2s, …, n−1` with a stride chosen so that at most `max` indices remain.
pub fn stride_indices(n: usize, max: usize) -> Vec<usize> {
    if n <= max || max < 2 {
        return (0..n).collect();
    }
    let stride = (n - 1).div_ceil(max - 1);
    let mut out: Vec<usize> = (0..n).step_by(stride).collect();
    if out.last() != Some(&(n - 1)) {
        out.push(n - 1);
    }
    out
}

/// Indices keeping the first and last sample and, in each of `(max − 2) / 2` equal index
/// buckets, the samples with the smallest and the largest finite value, in index order;
/// at most `max` indices.
pub fn minmax_indices(values: &[f64], max: usize) -> Vec<usize> {
    let n = values.len();
    if n <= max || max < 4 {
        return (0..n).collect();
    }
    let buckets = (max - 2) / 2;
    let mut out = Vec::with_capacity(max);
    out.push(0);
    let inner = n - 2;
    for b in 0..buckets {
        let start = 1 + b * inner / buckets;
        let end = 1 + (b + 1) * inner / buckets;
        let mut lo: Option<usize> = None;
        let mut hi: Option<usize> = None;
        for (i, v) in values.iter().enumerate().take(end).skip(start) {
            if !v.is_finite() {
                continue;
            }
            if lo.is_none_or(|j| *v < values[j]) {
                lo = Some(i);
            }
            if hi.is_none_or(|j| *v > values[j]) {
                hi = Some(i);
            }
        }
        match (lo, hi) {
            (Some(a), Some(b)) if a == b => out.push(a),
            (Some(a), Some(b)) => {
                out.push(a.min(b));
                out.push(a.max(b));
            }
            _ => {}
        }
    }
    out.push(n - 1);
    out
}

fn finite_points(pairs: impl Iterator<Item = (f64, f64)>) -> Vec<(f64, f64)> {
    pairs
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .collect()
}

/// A decimated path (x[i], y[i]).
pub(super) fn path_points(x: &[f64], y: &[f64], max: usize) -> Vec<(f64, f64)> {
    let n = x.len().min(y.len());
    finite_points(stride_indices(n, max).into_iter().map(|i| (x[i], y[i])))
}

/// A decimated time series (t[i], v[i]).
pub(super) fn time_points(t: &[f64], v: &[f64], max: usize) -> Vec<(f64, f64)> {
    let n = t.len().min(v.len());
    finite_points(
        minmax_indices(&v[..n], max)
            .into_iter()
            .map(|i| (t[i], v[i])),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stride_keeps_ends_and_bound() {
        for n in [0usize, 1, 2, 10, 2000, 2001, 12567, 20001] {
            let idx = stride_indices(n, 2000);
            assert!(idx.len() <= 2000, "n={n} len={}", idx.len());
            if n > 0 {
                assert_eq!(idx[0], 0);
                assert_eq!(*idx.last().unwrap(), n - 1);
            }
            assert!(idx.windows(2).all(|w| w[0] < w[1]));
        }
    }

    #[test]
    fn minmax_keeps_peaks_and_bound() {
        let n = 20001;
        let mut v: Vec<f64> = (0..n).map(|k| (k as f64 * 1e-3).sin()).collect();
        v[12345] = 50.0; // a one-sample spike
        v[777] = f64::NAN;
        let idx = minmax_indices(&v, 2000);
        assert!(idx.len() <= 2000, "{}", idx.len());
        assert!(idx.contains(&12345));
        assert!(!idx.contains(&777));
        assert_eq!(idx[0], 0);
        assert_eq!(*idx.last().unwrap(), n - 1);
        assert!(idx.windows(2).all(|w| w[0] < w[1]));
        // deterministic
        assert_eq!(idx, minmax_indices(&v, 2000));
    }
}
