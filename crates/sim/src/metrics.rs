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

use core::fmt;

use crate::error::{SimError, positive};
use fractrack_control::{WheelTorques, wrap_angle};
use serde::de::{self, MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Tolerance of the 5 cm convergence time, m.
pub const CONVERGENCE_5CM: f64 = 0.05;
/// Tolerance of the 1 cm convergence time, m.
pub const CONVERGENCE_1CM: f64 = 0.01;

/// The metrics of one run (docs/scenarios.md §4), SI units. Serialises with the keys of [`METRICS`]
/// in its order; `None` ("never") and a non-finite value serialise as `null`, and `null`
/// reads back as `None`, or as NaN for a metric that is always defined. Reading refuses an
/// unknown key (naming it), a repeated key and a missing one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics {
    /// integral of the absolute position error `∫ e dt` (trapezoidal), m·s
    pub iae: f64,
    /// integral of the squared position error `∫ e² dt`, m²·s
    pub ise: f64,
    /// time-weighted integral `∫ t·e dt`, m·s²
    pub itae: f64,
    /// root-mean-square position error `sqrt(ISE / t_n)` (`e_0` for a single sample), m
    pub rmse: f64,
    /// maximum position error over all samples, m
    pub max_error: f64,
    /// maximum position error over the samples `k ≥ n/2`, m; `None` only for a run that
    /// stopped before reaching its second half
    pub max_error_last_half: Option<f64>,
    /// position error at the last sample, `e(T)`, m
    pub final_error: f64,
    /// first `t_k` with `e_j ≤ 5 cm` for every `j ≥ k`; `None` if the last sample exceeds 5 cm, s
    pub convergence_time_5cm: Option<f64>,
    /// first `t_k` with `e_j ≤ 1 cm` for every `j ≥ k`; `None` if the last sample exceeds 1 cm, s
    pub convergence_time_1cm: Option<f64>,
    /// `t10 − t90` (docs/scenarios.md §4); `None` if `t90` or `t10` does not exist, s
    pub rise_time: Option<f64>,
    /// integral of the absolute heading error `∫ |e_φ| dt`, rad·s
    pub heading_iae: f64,
    /// `Σ_{k<n} (τ_r,k² + τ_l,k²) dt`, N²·m²·s
    pub control_effort: f64,
    /// `max_{k<n} max(|τ_r,k|, |τ_l,k|)` (0 for a run without steps), N·m
    pub peak_torque: f64,
}

impl Metrics {
    /// No value yet: NaN for the metrics a run always has, `None` for the others; a starting
    /// point to fill in (`Metrics { iae: 0.4, ..Metrics::UNAVAILABLE }`).
    pub const UNAVAILABLE: Metrics = Metrics {
        iae: f64::NAN,
        ise: f64::NAN,
        itae: f64::NAN,
        rmse: f64::NAN,
        max_error: f64::NAN,
        max_error_last_half: None,
        final_error: f64::NAN,
        convergence_time_5cm: None,
        convergence_time_1cm: None,
        rise_time: None,
        heading_iae: f64::NAN,
        control_effort: f64::NAN,
        peak_torque: f64::NAN,
    };

    /// The value of the metric `key` (one of [`METRICS`]' keys): `None` for "never" or an
    /// unknown key.
    ///
    /// # Example
    /// ```
    /// use fractrack_sim::metrics::Metrics;
    /// let m = Metrics { iae: 0.5, ..Metrics::UNAVAILABLE };
    /// assert_eq!(m.get("iae"), Some(0.5));
    /// assert_eq!(m.get("rise_time"), None);
    /// ```
    pub fn get(&self, key: &str) -> Option<f64> {
        Metric::named(key).and_then(|m| m.of(self))
    }

    /// Sets the metric `key`; `None` is "never" (NaN for a metric that is always defined).
    /// An unknown key is an error naming it.
    ///
    /// # Example
    /// ```
    /// use fractrack_sim::metrics::Metrics;
    /// let mut m = Metrics::UNAVAILABLE;
    /// m.set("rise_time", Some(2.5)).unwrap();
    /// assert_eq!(m.rise_time, Some(2.5));
    /// assert!(m.set("iea", Some(1.0)).unwrap_err().to_string().contains("\"iea\""));
    /// ```
    pub fn set(&mut self, key: &str, value: Option<f64>) -> Result<(), UnknownMetric> {
        let metric = Metric::named(key).ok_or_else(|| UnknownMetric {
            key: key.to_owned(),
        })?;
        (metric.set)(self, value);
        Ok(())
    }
}

/// How a metric's "no value" (`None`) reads in a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoValue {
    /// `never`: the event (convergence, decay) did not happen within the run
    Never,
    /// `n/a`: the value is not available
    NotAvailable,
}

impl NoValue {
    /// `never` or `n/a`.
    pub const fn text(self) -> &'static str {
        match self {
            NoValue::Never => "never",
            NoValue::NotAvailable => "n/a",
        }
    }
}

/// One of the 13 metrics (docs/scenarios.md §4): its key in `metrics.json` and the header of its
/// `metrics.csv` column, its label in a table, its SI unit, what "no value" means, and the
/// accessor on [`Metrics`]. [`METRICS`] is the one list of them.
#[derive(Clone, Copy)]
pub struct Metric {
    /// key in `metrics.json`, column header in `metrics.csv`, e.g. `convergence_time_5cm`
    pub key: &'static str,
    /// label in a table for a person, e.g. `t conv. 5 cm`
    pub label: &'static str,
    /// SI unit of the value, e.g. `m·s`
    pub unit: &'static str,
    /// what `None` means for this metric
    pub none: NoValue,
    get: fn(&Metrics) -> Option<f64>,
    set: fn(&mut Metrics, Option<f64>),
}

impl Metric {
    /// The metric's value in `m` (`None`: "never").
    pub fn of(&self, m: &Metrics) -> Option<f64> {
        (self.get)(m)
    }

    /// The metric with key `key`, if it is one of [`METRICS`].
    pub fn named(key: &str) -> Option<&'static Metric> {
        METRICS.iter().find(|m| m.key == key)
    }

    /// `never` or `n/a`.
    pub fn none_text(&self) -> &'static str {
        self.none.text()
    }
}

impl PartialEq for Metric {
    fn eq(&self, other: &Self) -> bool {
        self.key == other.key
    }
}

impl Eq for Metric {}

impl fmt::Debug for Metric {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Metric")
            .field("key", &self.key)
            .field("label", &self.label)
            .field("unit", &self.unit)
            .field("none", &self.none)
            .finish()
    }
}

macro_rules! metric {
    ($name:ident, $field:ident, $label:expr, $unit:expr, always) => {
        #[doc = concat!("`", stringify!($field), "` (", $unit, "); see [`Metrics::", stringify!($field), "`]")]
        pub const $name: Metric = Metric {
            key: stringify!($field),
            label: $label,
            unit: $unit,
            none: NoValue::NotAvailable,
            get: |m| Some(m.$field),
            set: |m, v| m.$field = v.unwrap_or(f64::NAN),
        };
    };
    ($name:ident, $field:ident, $label:expr, $unit:expr, $none:expr) => {
        #[doc = concat!("`", stringify!($field), "` (", $unit, "); see [`Metrics::", stringify!($field), "`]")]
        pub const $name: Metric = Metric {
            key: stringify!($field),
            label: $label,
            unit: $unit,
            none: $none,
            get: |m| m.$field,
            set: |m, v| m.$field = v,
        };
    };
}

metric!(IAE, iae, "IAE", "m·s", always);
metric!(ISE, ise, "ISE", "m²·s", always);
metric!(ITAE, itae, "ITAE", "m·s²", always);
metric!(RMSE, rmse, "RMSE", "m", always);
metric!(MAX_ERROR, max_error, "max e", "m", always);
metric!(
    MAX_ERROR_LAST_HALF,
    max_error_last_half,
    "max e, last half",
    "m",
    NoValue::NotAvailable
);
metric!(FINAL_ERROR, final_error, "final e", "m", always);
metric!(
    CONVERGENCE_TIME_5CM,
    convergence_time_5cm,
    "t conv. 5 cm",
    "s",
    NoValue::Never
);
metric!(
    CONVERGENCE_TIME_1CM,
    convergence_time_1cm,
    "t conv. 1 cm",
    "s",
    NoValue::Never
);
metric!(RISE_TIME, rise_time, "rise time", "s", NoValue::Never);
metric!(HEADING_IAE, heading_iae, "heading IAE", "rad·s", always);
metric!(
    CONTROL_EFFORT,
    control_effort,
    "effort ∫τ²",
    "N²·m²·s",
    always
);
metric!(PEAK_TORQUE, peak_torque, "peak |τ|", "N·m", always);

/// The 13 metrics in the order of `metrics.json` and `metrics.csv` (docs/scenarios.md §4).
pub const METRICS: [Metric; 13] = [
    IAE,
    ISE,
    ITAE,
    RMSE,
    MAX_ERROR,
    MAX_ERROR_LAST_HALF,
    FINAL_ERROR,
    CONVERGENCE_TIME_5CM,
    CONVERGENCE_TIME_1CM,
    RISE_TIME,
    HEADING_IAE,
    CONTROL_EFFORT,
    PEAK_TORQUE,
];

/// The keys of [`METRICS`], `, `-separated (for messages).
pub fn metric_keys() -> String {
    METRICS.map(|m| m.key).join(", ")
}

/// A metric key that is not one of [`METRICS`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown metric key {key:?} (expected one of {})", metric_keys())]
pub struct UnknownMetric {
    /// the key given
    pub key: String,
}

impl Serialize for Metrics {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(METRICS.len()))?;
        for metric in &METRICS {
            map.serialize_entry(metric.key, &metric.of(self))?;
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for Metrics {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct MetricsVisitor;
        impl<'de> Visitor<'de> for MetricsVisitor {
            type Value = Metrics;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "a map of the 13 metrics ({})", metric_keys())
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Metrics, A::Error> {
                let mut m = Metrics::UNAVAILABLE;
                let mut seen = [false; METRICS.len()];
                while let Some(key) = map.next_key::<String>()? {
                    let i = METRICS
                        .iter()
                        .position(|m| m.key == key)
                        .ok_or_else(|| de::Error::custom(UnknownMetric { key: key.clone() }))?;
                    if seen[i] {
                        return Err(de::Error::custom(format!(
                            "metric key {key:?} appears twice"
                        )));
                    }
                    seen[i] = true;
                    (METRICS[i].set)(&mut m, map.next_value::<Option<f64>>()?);
                }
                if let Some(i) = seen.iter().position(|s| !s) {
                    return Err(de::Error::custom(format!(
                        "missing metric key {:?}",
                        METRICS[i].key
                    )));
                }
                Ok(m)
            }
        }
        deserializer.deserialize_map(MetricsVisitor)
    }
}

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
