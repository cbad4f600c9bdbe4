//! The metrics of one run (docs/scenarios.md §4), accumulated online, one sample at a time.
//!
//! A run of `n` control steps has the samples `k = 0 … n` at the times `t_k = k·dt` (a
//! product, never an accumulated sum). For each sample the executor pushes the position error
//! `e_k` of the tracked point, the heading error `e_φ,k` and the wheel torques computed at
//! `t_k` (held over `[t_k, t_{k+1})`). Nothing is stored per sample: every metric is kept as a
//! few running scalars, including the two that look like they need the whole series:
//!
//! - **convergence time** ("the first `t_k` with `e_j ≤ ε` for every `j ≥ k`") is one sample
//!   after the *last* violation `e_j > ε`, so it suffices to remember the index of the latest
//!   violation; it is "never" (`None`) if the last sample violates.
//! - **rise time** `t10 − t90` depends on the first index of the global maximum, known only at
//!   the end. But a new strict maximum simply restarts the search for `t90` and `t10` from its
//!   own index with its own thresholds (`0.9·max`, `0.1·max`), and everything before it is
//!   irrelevant; so a three-state search (seeking `t90`, seeking `t10`, found) restarted at each
//!   new maximum ends in exactly the state a second pass would compute.
//!
//! Integrals are the trapezoidal rule over the samples: `IAE = Σ_{k<n} dt (e_k + e_{k+1})/2`,
//! and likewise `ISE` (`e²`), `ITAE` (`t·e`) and the heading IAE (`|e_φ|`, wrapped to
//! (−π, π]). `RMSE = sqrt(ISE / t_n)`. The control effort `Σ_{k<n} (τ_r,k² + τ_l,k²) dt` and
//! the peak torque `max_{k<n} max(|τ_r,k|, |τ_l,k|)` use the torques of the steps only (the
//! torques pushed with the last sample act on no interval), so each sample's torques are
//! committed when the next sample arrives.
//!
//! # Example
//! ```
//! use fractrack_sim::metrics::MetricsAccumulator;
//! use fractrack_control::WheelTorques;
//! let mut m = MetricsAccumulator::new(0.5, 2).unwrap(); // 2 steps of 0.5 s: 3 samples
//! for e in [0.2, 0.1, 0.0] {
//!     m.push(e, 0.0, WheelTorques::new(1.0, -1.0));
//! }
//! let r = m.finish().unwrap();
//! assert!((r.iae - (0.5 * (0.2 + 0.1) / 2.0 + 0.5 * (0.1 + 0.0) / 2.0)).abs() < 1e-15);
//! assert_eq!(r.control_effort, 2.0 * 0.5 * 2.0); // two steps, τ_r² + τ_l² = 2
//! assert_eq!(r.convergence_time_5cm, Some(1.0));
//! ```

use crate::error::{SimError, positive};
use fractrack_control::{WheelTorques, wrap_angle};
pub use fractrack_results::metric::Metrics;

/// Tolerance of the 5 cm convergence time, m.
pub const CONVERGENCE_5CM: f64 = 0.05;
/// Tolerance of the 1 cm convergence time, m.
pub const CONVERGENCE_1CM: f64 = 0.01;

/// Where the rise-time search stands, relative to the current first maximum.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Rise {
    /// looking for the first sample at or after the maximum with `e ≤ 0.9·max`
    SeekT90,
    /// `t90` found at this index; looking for the first later sample with `e ≤ 0.1·max`
    SeekT10 { k90: usize },
    /// both found
    Found { k90: usize, k10: usize },
}

/// Online accumulator of [`Metrics`]: `new`, then [`push`](Self::push) the samples `k = 0 … n`
/// in order, then [`finish`](Self::finish). Allocation-free; `O(1)` work and memory per sample.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricsAccumulator {
    dt: f64,
    n: usize,
    /// number of samples pushed so far
    count: usize,
    prev_e: f64,
    prev_te: f64,
    prev_abs_phi: f64,
    iae: f64,
    ise: f64,
    itae: f64,
    heading_iae: f64,
    max_error: f64,
    max_last_half: Option<f64>,
    /// index of the latest sample with `e > 5 cm` / `e > 1 cm`
    last_violation_5cm: Option<usize>,
    last_violation_1cm: Option<usize>,
    rise: Rise,
    /// torques of the latest sample, committed to the effort when the next sample arrives
    pending: WheelTorques,
    control_effort: f64,
    peak_torque: f64,
}

impl MetricsAccumulator {
    /// An accumulator for a run of `n` control steps (`n + 1` samples) of `dt` seconds.
    /// `dt` must be > 0 and finite and `n ≥ 1` (errors name `dt` or `n`).
    pub fn new(dt: f64, n: usize) -> Result<Self, SimError> {
        positive("dt", dt)?;
        if n == 0 {
            return Err(SimError::InvalidParameter {
                name: "n".to_owned(),
                value: 0.0,
                requirement: "a run needs at least one control step",
            });
        }
        Ok(Self {
            dt,
            n,
            count: 0,
            prev_e: 0.0,
            prev_te: 0.0,
            prev_abs_phi: 0.0,
            iae: 0.0,
            ise: 0.0,
            itae: 0.0,
            heading_iae: 0.0,
            max_error: f64::NEG_INFINITY,
            max_last_half: None,
            last_violation_5cm: None,
            last_violation_1cm: None,
            rise: Rise::SeekT90,
            pending: WheelTorques::default(),
            control_effort: 0.0,
            peak_torque: 0.0,
        })
    }

    /// Adds sample `k` (the number of samples pushed before): position error `e` (m), heading
    /// error `e_phi` (rad; wrapped to (−π, π] here, so an unwrapped difference is fine too) and
    /// the torques computed at `t_k` (N·m).
    pub fn push(&mut self, e: f64, e_phi: f64, torques: WheelTorques) {
        let k = self.count;
        let t = k as f64 * self.dt;
        let te = t * e;
        let abs_phi = libm::fabs(wrap_angle(e_phi));
        if k > 0 {
            let h = 0.5 * self.dt;
            self.iae += h * (self.prev_e + e);
            self.ise += h * (self.prev_e * self.prev_e + e * e);
            self.itae += h * (self.prev_te + te);
            self.heading_iae += h * (self.prev_abs_phi + abs_phi);
            let p = self.pending;
            self.control_effort += (p.right * p.right + p.left * p.left) * self.dt;
            self.peak_torque = self
                .peak_torque
                .max(libm::fabs(p.right))
                .max(libm::fabs(p.left));
        }
        self.pending = torques;
        self.prev_e = e;
        self.prev_te = te;
        self.prev_abs_phi = abs_phi;

        if 2 * k >= self.n {
            self.max_last_half = Some(match self.max_last_half {
                Some(m) if e.is_nan() || e <= m => m,
                _ => e,
            });
        }
        // a NaN counts as a violation
        if e.is_nan() || e > CONVERGENCE_5CM {
            self.last_violation_5cm = Some(k);
        }
        if e.is_nan() || e > CONVERGENCE_1CM {
            self.last_violation_1cm = Some(k);
        }

        if k == 0 || e > self.max_error {
            // a new first maximum restarts the rise-time search from here
            self.max_error = e;
            self.rise = Rise::SeekT90;
        }
        match self.rise {
            Rise::SeekT90 if e <= 0.9 * self.max_error => self.rise = Rise::SeekT10 { k90: k },
            Rise::SeekT10 { k90 } if k > k90 && e <= 0.1 * self.max_error => {
                self.rise = Rise::Found { k90, k10: k }
            }
            _ => {}
        }
        self.count += 1;
    }

    /// Number of samples pushed so far.
    pub fn samples(&self) -> usize {
        self.count
    }

    /// Whether exactly the `n + 1` samples of the planned run were pushed.
    pub fn is_complete(&self) -> bool {
        self.count == self.n + 1
    }

    /// The metrics over the samples pushed so far (`None` before the first sample). For a run
    /// that stopped early (fewer than `n + 1` samples) they cover the samples it has, with
    /// `t_n` the time of its last sample and the "last half" still the samples `k ≥ n/2` of
    /// the planned `n`.
    pub fn finish(&self) -> Option<Metrics> {
        let last = self.count.checked_sub(1)?;
        let dt = self.dt;
        let t_n = last as f64 * dt;
        let time = |k: usize| k as f64 * dt;
        let convergence = |violation: Option<usize>| match violation {
            None => Some(0.0),
            Some(j) if j == last => None,
            Some(j) => Some(time(j + 1)),
        };
        let rise_time = match self.rise {
            Rise::Found { k90, k10 } => Some(time(k10) - time(k90)),
            _ => None,
        };
        Some(Metrics {
            iae: self.iae,
            ise: self.ise,
            itae: self.itae,
            rmse: if last == 0 {
                libm::fabs(self.prev_e)
            } else {
                libm::sqrt(self.ise / t_n)
            },
            max_error: self.max_error,
            max_error_last_half: self.max_last_half,
            final_error: self.prev_e,
            convergence_time_5cm: convergence(self.last_violation_5cm),
            convergence_time_1cm: convergence(self.last_violation_1cm),
            rise_time,
            heading_iae: self.heading_iae,
            control_effort: self.control_effort,
            peak_torque: self.peak_torque,
        })
    }
}
