//! One run's outcome, and its rows of `runs.csv` and `failures.csv` (docs/studies.md §2).
//!
//! Numbers are written with Rust's shortest round-trip formatting (`0.1`, `12566`, `NaN`,
//! `inf`), as in `metrics.csv`, so that reading a row back gives the same `f64` bit for bit;
//! a "never" metric is an empty field. Grid and random values are written as their TOML
//! value, strings without quotes.

use crate::plan::{Plan, RunSpec};
use fractrack_results::study::Status;

/// How many runs ended how.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    /// `ok`
    pub ok: u64,
    /// `diverged`
    pub diverged: u64,
    /// `failed`
    pub failed: u64,
}

impl Counts {
    /// Counts one run that ended `s`.
    pub fn add(&mut self, s: Status) {
        match s {
            Status::Ok => self.ok += 1,
            Status::Diverged => self.diverged += 1,
            Status::Failed => self.failed += 1,
        }
    }
}

/// What a run gave: its status, its metrics (in the order of
/// [`fractrack_results::study_metric::STUDY_METRICS`]: the 13 run metrics, then a tracker
/// run's nine path metrics; `None` = "never" or not computed) and, unless `ok`, why. The
/// study's writer pads or cuts them to the study's columns ([`Plan::metric_columns`]).
#[derive(Debug, Clone, PartialEq)]
pub struct RunRecord {
    /// the run's number
    pub run: u64,
    /// ok, diverged or failed
    pub status: Status,
    /// the metrics, one per metric column (all `None` for a failed run)
    pub metrics: Vec<Option<f64>>,
    /// the divergence or error message (empty for `ok`)
    pub message: String,
    /// the controller's gain scheduler never fired a rule during the run (its row of
    /// `warnings.csv`, [`crate::warnings`]; `runs.csv` does not hold it)
    pub scheduler_idle: bool,
    /// the kinds of the run's gain warnings ([`fractrack_sim::gain_check`]: most control steps
    /// at the torque limit, a final error large against the path), each a row of
    /// `warnings.csv`
    pub gain_warnings: Vec<&'static str>,
}

/// A number as the tables write it.
pub fn float_text(v: f64) -> String {
    format!("{v}")
}

/// An optional number: empty when absent.
pub fn opt_text(v: Option<f64>) -> String {
    v.map(float_text).unwrap_or_default()
}

/// A grid or random value as the tables write it.
pub fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Float(x) => float_text(*x),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Boolean(b) => b.to_string(),
        // a combined entry of the controller axis: its label (crate::combined)
        toml::Value::Table(t) => crate::combined::label(t),
        other => other.to_string(),
    }
}

/// The `runs.csv` row of a run (see [`crate::columns::runs_header`]).
pub fn runs_row(plan: &Plan, spec: &RunSpec, record: &RunRecord) -> Vec<String> {
    let mut row = vec![
        spec.run.to_string(),
        spec.replicate.to_string(),
        spec.seed.to_string(),
    ];
    row.extend(plan.cells()[spec.cell].values.iter().map(value_text));
    row.extend(spec.draws.iter().map(value_text));
    row.push(record.status.as_str().to_owned());
    row.extend(record.metrics.iter().map(|m| opt_text(*m)));
    row
}

/// The `failures.csv` row of a run that is not `ok`.
pub fn failures_row(record: &RunRecord) -> Option<Vec<String>> {
    (record.status != Status::Ok).then(|| {
        vec![
            record.run.to_string(),
            record.status.as_str().to_owned(),
            record.message.clone(),
        ]
    })
}

/// Reads a `runs.csv` row back, checking it against the plan (its replicate, seed, grid and
/// random values must be the plan's: a row of another study is refused); the message (which
/// `runs.csv` does not hold) is left empty. The metric columns are the plan's
/// ([`Plan::metric_columns`]).
pub fn parse_runs_row(plan: &Plan, row: &[String]) -> Result<RunRecord, String> {
    let metrics = plan.metric_columns().len();
    let run: u64 = row
        .first()
        .and_then(|r| r.parse().ok())
        .ok_or_else(|| format!("run = {:?}: not a run number", row.first()))?;
    let spec = plan
        .run(run)
        .ok_or_else(|| format!("run {run}: the study has {} runs", plan.len()))?;
    let status_at = 3 + plan.study().grid.len() + plan.study().random.len();
    if row.len() != status_at + 1 + metrics {
        return Err(format!(
            "run {run}: {} columns, expected {}",
            row.len(),
            status_at + 1 + metrics
        ));
    }
    let status = Status::parse(&row[status_at])
        .ok_or_else(|| format!("run {run}: status = {:?}", row[status_at]))?;
    let expected = runs_row(
        plan,
        &spec,
        &RunRecord {
            run,
            status,
            metrics: vec![None; metrics],
            message: String::new(),
            scheduler_idle: false,
            gain_warnings: Vec::new(),
        },
    );
    if row[..status_at] != expected[..status_at] {
        return Err(format!(
            "run {run}: the row says {}, the study {}",
            row[..status_at].join(","),
            expected[..status_at].join(",")
        ));
    }
    let metrics = row[status_at + 1..]
        .iter()
        .map(|m| {
            if m.is_empty() {
                Ok(None)
            } else {
                m.parse::<f64>()
                    .map(Some)
                    .map_err(|_| format!("run {run}: metric value {m:?} is not a number"))
            }
        })
        .collect::<Result<_, _>>()?;
    Ok(RunRecord {
        run,
        status,
        metrics,
        message: String::new(),
        scheduler_idle: false,
        gain_warnings: Vec::new(),
    })
}
