//! `metrics.json`: the metrics of one or more runs, `{"runs": [{"trajectory", "controller",
//! "metrics": {13 keys}, "incomplete"?, "scheduler_idle"?}]}` — what `fractrack run` writes
//! for its run and `fractrack paper` for each run and for all 20 (docs/timeseries.md).

use serde::{Deserialize, Serialize};

use crate::metric::Metrics;

/// One entry of `metrics.json`: keys in this order, `incomplete` only when the run diverged,
/// `scheduler_idle` only when it is `true`. Reading ([`read_metrics_json`]) refuses unknown keys.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunEntry {
    /// trajectory name
    pub trajectory: String,
    /// controller kind
    pub controller: String,
    /// the 13 metrics (docs/scenarios.md §4; `null` for "never"); `null` if the run has no sample
    pub metrics: Option<Metrics>,
    /// why the run stopped early
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub incomplete: Option<String>,
    /// present (and `true`) only when the controller's gain scheduler never fired during the
    /// run, so that its gains stayed constant
    #[serde(default, skip_serializing_if = "is_false")]
    pub scheduler_idle: bool,
}

fn is_false(b: &bool) -> bool {
    !*b
}

#[derive(Serialize)]
struct MetricsFile<'a> {
    runs: &'a [RunEntry],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MetricsFileOwned {
    runs: Vec<RunEntry>,
}

/// Reads a `metrics.json` ([`metrics_json`]'s format) back: its runs. An unknown key, at the
/// top, in a run or among the metrics, is an error naming it (as are a missing or repeated
/// metric key).
///
/// # Example
/// ```
/// use fractrack_results::metrics_json::read_metrics_json;
/// let text = r#"{"runs": [{"trajectory": "line", "controller": "pid", "metrics": null}]}"#;
/// assert_eq!(read_metrics_json(text).unwrap()[0].controller, "pid");
/// let bad = r#"{"runs": [{"trajectory": "line", "controller": "pid", "metrics": null, "x": 1}]}"#;
/// assert!(read_metrics_json(bad).unwrap_err().to_string().contains("`x`"));
/// ```
pub fn read_metrics_json(text: &str) -> Result<Vec<RunEntry>, serde_json::Error> {
    serde_json::from_str::<MetricsFileOwned>(text).map(|f| f.runs)
}

/// `metrics.json` for `runs`: `{"runs": [...]}`, pretty-printed with two-space indents, numbers
/// in shortest round-trip form (non-finite values as `null`), a final newline. Deterministic.
pub fn metrics_json(runs: &[RunEntry]) -> String {
    let mut s = serde_json::to_string_pretty(&MetricsFile { runs }).unwrap_or_else(|_| {
        // serialising plain structs of numbers and strings cannot fail
        String::from("{\"runs\": []}")
    });
    s.push('\n');
    s
}
