//! The metrics of a run as data (docs/scenarios.md §4): [`Metrics`], the values of one run,
//! and [`METRICS`], the one table of the 13 metrics — key in `metrics.json` and column header
//! in `metrics.csv` and `runs.csv`, label in a table, SI unit, what "no value" prints, and the
//! accessor on [`Metrics`]. A metric is named by its [`Metric`] (a typed id: two metrics are
//! equal when their keys are), never by a string past the parsing of a file.
//!
//! In `metrics.json` ([`crate::metrics_json`]) a run's [`Metrics`] is serialised with the
//! keys of [`METRICS`] in its order, `null` for "never" and for a value that is not finite.
//!
//! # Example
//! ```
//! use fractrack_results::metric::{self, Metric, Metrics};
//! let m = Metrics { iae: 0.5, ..Metrics::UNAVAILABLE };
//! assert_eq!(metric::IAE.of(&m), Some(0.5));
//! assert_eq!(Metric::named("rise_time"), Some(&metric::RISE_TIME));
//! assert!(serde_json::to_string(&m).unwrap().starts_with("{\"iae\":0.5,"));
//! ```

use core::fmt;

use serde::de::{self, MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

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
    /// use fractrack_results::metric::Metrics;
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
    /// use fractrack_results::metric::Metrics;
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
    /// A study column for a path metric ([`crate::study_metric`]): the path metric's key,
    /// label and unit; it has no value in [`Metrics`] (`of` gives `None`, `set` does
    /// nothing): its values come from a run's [`crate::path_metric::PathMetrics`].
    pub(crate) const fn path_column(p: &crate::path_metric::PathMetric) -> Metric {
        Metric {
            key: p.key,
            label: p.label,
            unit: p.unit,
            none: NoValue::NotAvailable,
            get: |_| None,
            set: |_, _| {},
        }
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
