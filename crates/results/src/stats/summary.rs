//! The summary of one cell and metric (docs/studies.md §3): `n`, `mean`, sample `sd`,
//! `median`, `p05`, `p95` and the 95 % t-interval of the mean.
//!
//! - `mean = Σx/n`, summed in the order the values arrive (run order);
//! - `sd = √(Σ(x − mean)²/(n − 1))`, two passes over the values (as numpy's `std(ddof=1)`),
//!   absent for `n < 2`;
//! - `median`, `p05`, `p95`: [`percentile::linear`] at `q = 0.5, 0.05, 0.95`;
//! - `ci95 = mean ∓ t₀.₉₇₅,ₙ₋₁ · sd/√n` ([`student_t::quantile`]), absent for `n < 2`.
//!
//! Percentiles need every value of the cell, so a [`SummaryAccumulator`] holds the cell's
//! finite values (one `f64` per `ok` run of the cell and metric) until the cell is complete;
//! memory is bounded by the replicates of one cell, not by the number of runs of the study.

use super::{percentile, student_t};

/// The summary of a sample (docs/studies.md §3). `None` where a statistic is empty.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// number of values
    pub n: usize,
    /// `Σx/n` (`None` for `n = 0`)
    pub mean: Option<f64>,
    /// sample standard deviation, divisor `n − 1` (`None` for `n < 2`)
    pub sd: Option<f64>,
    /// 50 % percentile, linear interpolation
    pub median: Option<f64>,
    /// 5 % percentile
    pub p05: Option<f64>,
    /// 95 % percentile
    pub p95: Option<f64>,
    /// lower end of the 95 % t-interval of the mean (`None` for `n < 2`)
    pub ci95_low: Option<f64>,
    /// upper end of the 95 % t-interval of the mean
    pub ci95_high: Option<f64>,
}

/// `mean`, `sd` and the 95 % t-interval of `values` — what both a summary and a paired
/// difference report (docs/studies.md §3). `None` entries are empty.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeanInterval {
    /// `Σx/n`
    pub mean: Option<f64>,
    /// sample standard deviation
    pub sd: Option<f64>,
    /// `mean − t·sd/√n`
    pub low: Option<f64>,
    /// `mean + t·sd/√n`
    pub high: Option<f64>,
}

impl MeanInterval {
    /// Computes the mean, sample sd and t-interval of `values` (any order; summed in order).
    pub fn of(values: &[f64]) -> Self {
        let n = values.len();
        if n == 0 {
            return Self {
                mean: None,
                sd: None,
                low: None,
                high: None,
            };
        }
        let nf = n as f64;
        let mean = values.iter().sum::<f64>() / nf;
        if n < 2 {
            return Self {
                mean: Some(mean),
                sd: None,
                low: None,
                high: None,
            };
        }
        let ss: f64 = values.iter().map(|x| (x - mean) * (x - mean)).sum();
        let sd = (ss / (nf - 1.0)).sqrt();
        let half = student_t::quantile(0.975, nf - 1.0).map(|t| t * (sd / nf.sqrt()));
        Self {
            mean: Some(mean),
            sd: Some(sd),
            low: half.map(|h| mean - h),
            high: half.map(|h| mean + h),
        }
    }
}

impl Summary {
    /// The summary of `values` (finite values, in run order).
    pub fn of(values: &[f64]) -> Self {
        let mi = MeanInterval::of(values);
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        Self {
            n: values.len(),
            mean: mi.mean,
            sd: mi.sd,
            median: percentile::linear(&sorted, 0.5),
            p05: percentile::linear(&sorted, 0.05),
            p95: percentile::linear(&sorted, 0.95),
            ci95_low: mi.low,
            ci95_high: mi.high,
        }
    }
}

/// Collects the values of one cell and metric as runs arrive: finite values of `ok` runs are
/// kept, everything else counts towards `n_failed` (a run that is not `ok`) or is left out (an
/// `ok` run whose value is "never" or not finite).
#[derive(Debug, Clone, Default)]
pub struct SummaryAccumulator {
    values: Vec<f64>,
    n_failed: usize,
}

impl SummaryAccumulator {
    /// An empty accumulator.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds one run: `ok` is whether its status is `ok`, `value` its metric (`None` = "never").
    pub fn push(&mut self, ok: bool, value: Option<f64>) {
        if !ok {
            self.n_failed += 1;
        } else if let Some(v) = value.filter(|v| v.is_finite()) {
            self.values.push(v);
        }
    }

    /// Runs of the cell whose status is not `ok`.
    pub fn n_failed(&self) -> usize {
        self.n_failed
    }

    /// The summary of the values collected so far.
    pub fn summary(&self) -> Summary {
        Summary::of(&self.values)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_samples() {
        let s = Summary::of(&[]);
        assert_eq!(s.n, 0);
        assert_eq!(
            (s.mean, s.sd, s.median, s.ci95_low),
            (None, None, None, None)
        );
        let s = Summary::of(&[2.5]);
        assert_eq!(
            (s.mean, s.sd, s.median, s.p95),
            (Some(2.5), None, Some(2.5), Some(2.5))
        );
        assert_eq!((s.ci95_low, s.ci95_high), (None, None));
        // n = 2: mean 2, sd √2, t(0.975, 1) = 12.7062…, half width 12.7062
        let s = Summary::of(&[1.0, 3.0]);
        assert_eq!(s.mean, Some(2.0));
        assert!((s.sd.unwrap() - 2f64.sqrt()).abs() < 1e-15);
        let half = s.ci95_high.unwrap() - 2.0;
        assert!((half - 12.706_204_736_174_7).abs() < 1e-12, "{half}");
    }

    #[test]
    fn accumulator_counts_failures_and_skips_never() {
        let mut a = SummaryAccumulator::new();
        a.push(true, Some(1.0));
        a.push(false, Some(5.0)); // diverged: its value does not count
        a.push(true, None); // "never"
        a.push(true, Some(f64::INFINITY));
        a.push(true, Some(3.0));
        assert_eq!(a.n_failed(), 1);
        let s = a.summary();
        assert_eq!((s.n, s.mean), (2, Some(2.0)));
    }
}
