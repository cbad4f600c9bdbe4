//! The metric columns of a study's tables (docs/studies.md §2): the 13 metrics of every run
//! ([`crate::metric::METRICS`]) and, for a study whose runs are tracker runs under the path
//! protocol, the nine path metrics after them ([`crate::path_metric::PATH_METRICS`], which
//! defines them; here they are only named as columns).
//!
//! [`STUDY_METRICS`] is the one list of the 22 in column order; a study without trackers
//! uses its first 13 ([`study_metrics`]), so its files are what they were before the path
//! metrics existed. A metric's index in [`STUDY_METRICS`] is its index in a run's record, in
//! `summary.csv`'s rows and in [`crate::study::RunTable`].
//!
//! `rank_by` may name any of them except `success` (a yes/no, not a quantity to rank by;
//! [`rank_keys`]). A run whose `success` is 0 ranks after every successful run, as a run
//! whose value is not finite does (docs/studies.md §3).
//!
//! # Example
//! ```
//! use fractrack_results::study_metric::{self, study_metrics};
//! assert_eq!(study_metrics(false).len(), 13);
//! assert_eq!(study_metrics(true)[13].key, "rms_cte");
//! assert!(study_metric::is_path(study_metric::named("rms_cte").unwrap()));
//! assert!(study_metric::rank_metric("success").is_none());
//! ```

use crate::metric::{IAE, METRICS, Metric};
use crate::path_metric::{self as pm, PATH_METRICS, PathMetrics};

/// The path metrics as study columns, in the order of [`PATH_METRICS`].
pub const PATH_COLUMNS: [Metric; 9] = [
    Metric::path_column(&pm::RMS_CTE),
    Metric::path_column(&pm::MAX_CTE),
    Metric::path_column(&pm::TIME),
    Metric::path_column(&pm::SUCCESS),
    Metric::path_column(&pm::FINAL_XY_ERROR),
    Metric::path_column(&pm::FINAL_YAW_ERROR),
    Metric::path_column(&pm::START_OVERSHOOT),
    Metric::path_column(&pm::GOAL_OVERSHOOT),
    Metric::path_column(&pm::GOAL_ROTATION_REVERSALS),
];

/// Every metric column a study may have: [`METRICS`], then [`PATH_COLUMNS`].
pub const STUDY_METRICS: [Metric; 22] = {
    let mut all = [IAE; 22];
    let mut i = 0;
    while i < METRICS.len() {
        all[i] = METRICS[i];
        i += 1;
    }
    let mut k = 0;
    while k < PATH_COLUMNS.len() {
        all[METRICS.len() + k] = PATH_COLUMNS[k];
        k += 1;
    }
    all
};

/// The `success` column (1 for a run that reached its goal, 0 for one that did not).
pub const SUCCESS: Metric = PATH_COLUMNS[3];

/// The metric columns of a study: the 13 run metrics, and the nine path metrics after them
/// when `path` (the study's runs are tracker runs).
pub fn study_metrics(path: bool) -> &'static [Metric] {
    if path {
        &STUDY_METRICS
    } else {
        &STUDY_METRICS[..METRICS.len()]
    }
}

/// Whether `m` is one of the path metrics.
pub fn is_path(m: &Metric) -> bool {
    PATH_COLUMNS.contains(m)
}

/// The column with key `key`, any of [`STUDY_METRICS`].
pub fn named(key: &str) -> Option<&'static Metric> {
    STUDY_METRICS.iter().find(|m| m.key == key)
}

/// The index of `m` in [`STUDY_METRICS`] (a run record's, a summary row's index).
pub fn index(m: &Metric) -> Option<usize> {
    STUDY_METRICS.iter().position(|x| x == m)
}

/// The metric `rank_by` names, if it may rank (every column but `success`).
pub fn rank_metric(key: &str) -> Option<&'static Metric> {
    named(key).filter(|m| **m != SUCCESS)
}

/// The keys `rank_by` may name, `, `-separated (for messages): the 13 run metrics, then the
/// path metrics of a tracker study except `success`.
pub fn rank_keys() -> String {
    STUDY_METRICS
        .iter()
        .filter(|m| **m != SUCCESS)
        .map(|m| m.key)
        .collect::<Vec<_>>()
        .join(", ")
}

/// A run's values of the nine path metrics in column order (`success` as 1 or 0, the
/// reversals as their count; a non-finite value as `None`, as the tables write "no value"),
/// all `None` for a run without them.
pub fn path_values(p: Option<&PathMetrics>) -> impl Iterator<Item = Option<f64>> + '_ {
    PATH_METRICS
        .iter()
        .map(move |m| p.map(|p| m.of(p)).filter(|v| v.is_finite()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_columns_are_the_run_metrics_then_the_path_metrics() {
        assert_eq!(STUDY_METRICS[..METRICS.len()], METRICS);
        let keys: Vec<&str> = STUDY_METRICS[METRICS.len()..]
            .iter()
            .map(|m| m.key)
            .collect();
        assert_eq!(keys, PATH_METRICS.map(|m| m.key));
        for (c, p) in PATH_COLUMNS.iter().zip(&PATH_METRICS) {
            assert_eq!((c.label, c.unit), (p.label, p.unit));
            assert!(is_path(c));
        }
        assert!(!is_path(&IAE));
        assert_eq!(study_metrics(false), &METRICS[..]);
        assert_eq!(index(&PATH_COLUMNS[0]), Some(13));
    }

    #[test]
    fn success_does_not_rank() {
        assert!(rank_metric("success").is_none());
        assert_eq!(rank_metric("rms_cte"), Some(&PATH_COLUMNS[0]));
        assert_eq!(rank_metric("iae"), Some(&IAE));
        let keys = rank_keys();
        assert!(keys.starts_with("iae, ise,") && keys.ends_with("goal_rotation_reversals"));
        assert!(!keys.contains("success"));
    }

    #[test]
    fn path_values_are_in_column_order() {
        let p = PathMetrics {
            rms_cte: 0.5,
            max_cte: f64::NAN,
            success: true,
            goal_rotation_reversals: 3,
            ..PathMetrics::default()
        };
        let v: Vec<_> = path_values(Some(&p)).collect();
        assert_eq!(v[0], Some(0.5));
        assert_eq!(v[1], None);
        assert_eq!(v[3], Some(1.0));
        assert_eq!(v[8], Some(3.0));
        assert!(path_values(None).all(|x| x.is_none()));
    }
}
