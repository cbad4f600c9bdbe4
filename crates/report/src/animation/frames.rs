//! The frames: each series' finite samples, resampled at equal times over the longest series.

use super::{AnimationOptions, invalid};
use crate::ReportError;

/// Every series at the frame times.
pub(super) struct Frames {
    /// number of frames
    pub(super) count: usize,
    /// time of the first frame, s
    pub(super) t0: f64,
    /// time between frames, s
    pub(super) dt: f64,
    /// the reference `(x_d, y_d)` per frame
    pub(super) reference: Vec<[f64; 2]>,
    /// per run, its `(x, y, φ)` per frame
    pub(super) runs: Vec<Vec<[f64; 3]>>,
}

impl Frames {
    /// The frames over the whole span of `reference` and `runs` (finite samples): `fps`
    /// frames per second, both ends, 2 to `max_frames` frames.
    pub(super) fn over(
        reference: &[(f64, [f64; 2])],
        runs: &[Vec<(f64, [f64; 3])>],
        opts: &AnimationOptions,
    ) -> Self {
        // frame times over the whole span
        let t0 = runs
            .iter()
            .map(|s| s[0].0)
            .chain(std::iter::once(reference[0].0))
            .fold(f64::INFINITY, f64::min);
        let t1 = runs
            .iter()
            .map(|s| s[s.len() - 1].0)
            .chain(std::iter::once(reference[reference.len() - 1].0))
            .fold(f64::NEG_INFINITY, f64::max);
        let span = (t1 - t0).max(0.0);
        let frames = ((span * opts.fps).floor() as usize + 1).clamp(2, opts.max_frames);
        let frame_dt = span / (frames - 1) as f64;
        let times: Vec<f64> = (0..frames).map(|k| t0 + k as f64 * frame_dt).collect();
        Self {
            count: frames,
            t0,
            dt: frame_dt,
            reference: resample(reference, &times),
            runs: runs.iter().map(|s| resample(s, &times)).collect(),
        }
    }
}

/// The finite samples of a series as `(t, [values])`, in time order.
pub(super) fn finite_samples<const N: usize>(
    what: &str,
    t: &[f64],
    cols: [&[f64]; N],
) -> Result<Vec<(f64, [f64; N])>, ReportError> {
    for (k, c) in cols.iter().enumerate() {
        if c.len() != t.len() {
            return Err(invalid(
                format!("{what}: column {k} length"),
                c.len().to_string(),
                "must equal the length of t",
            ));
        }
    }
    let mut out: Vec<(f64, [f64; N])> = Vec::with_capacity(t.len());
    for i in 0..t.len() {
        let v: [f64; N] = std::array::from_fn(|k| cols[k][i]);
        if t[i].is_finite() && v.iter().all(|x| x.is_finite()) {
            if out.last().is_some_and(|(tl, _)| t[i] < *tl) {
                return Err(invalid(
                    format!("{what}: t[{i}]"),
                    t[i].to_string(),
                    "times must not decrease",
                ));
            }
            out.push((t[i], v));
        }
    }
    if out.is_empty() {
        return Err(invalid(
            format!("{what}: samples"),
            t.len().to_string(),
            "needs at least one finite sample",
        ));
    }
    Ok(out)
}

/// Linear interpolation of `samples` at the increasing times `times` (held at the ends).
fn resample<const N: usize>(samples: &[(f64, [f64; N])], times: &[f64]) -> Vec<[f64; N]> {
    let mut out = Vec::with_capacity(times.len());
    let mut i = 0;
    for &t in times {
        while i + 1 < samples.len() && samples[i + 1].0 <= t {
            i += 1;
        }
        let (t0, a) = samples[i];
        if t <= t0 || i + 1 == samples.len() {
            out.push(a);
            continue;
        }
        let (t1, b) = samples[i + 1];
        let f = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
        out.push(std::array::from_fn(|k| a[k] + f * (b[k] - a[k])));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resample_interpolates_and_holds() {
        let s = [(0.0, [0.0]), (1.0, [10.0]), (2.0, [10.0])];
        let r = resample(&s, &[-1.0, 0.0, 0.25, 1.0, 1.5, 3.0]);
        assert_eq!(r, vec![[0.0], [0.0], [2.5], [10.0], [10.0], [10.0]]);
    }

    #[test]
    fn non_finite_samples_are_skipped_and_all_nan_is_an_error() {
        let t = [0.0, 1.0, 2.0];
        let x = [0.0, f64::NAN, 2.0];
        let s = finite_samples("x", &t, [&x]).unwrap();
        assert_eq!(s.len(), 2);
        let e = finite_samples("run a", &t, [&[f64::NAN; 3][..]]).unwrap_err();
        assert!(e.to_string().contains("run a"), "{e}");
        let e = finite_samples("run b", &t, [&[0.0; 2][..]]).unwrap_err();
        assert!(e.to_string().contains("length"), "{e}");
    }
}
