//! The results layer of fractrack: what every front-end writes and reads, and nothing of the
//! simulation itself. It sits under `fractrack-sim`, `fractrack-study` and `fractrack-report`,
//! so that none of them needs the simulator to write a file or to read a result.
//!
//! # One results contract
//!
//! - [`metric`]: [`metric::METRICS`], the one table of the 13 metrics (key, label, unit, what
//!   "none" prints, accessor on [`metric::Metrics`]) that `metrics.json`, `metrics.csv`,
//!   `runs.csv`, the summaries and the reports use; a metric is named by its typed
//!   [`metric::Metric`], never by a string past the parsing of a file.
//! - [`signal`]: [`signal::ALL_SIGNALS`], the one table of the time-series columns (name,
//!   unit, meaning, a typed [`signal::SignalId`]) and [`signal::Series`], sampled columns in
//!   memory; the simulator reads each signal's value off its samples by the id.
//! - [`metrics_json`]: the `metrics.json` format, written and read.
//! - [`stats`]: the statistics of docs/studies.md §3 (mean, sd, percentiles, Student-t
//!   intervals, ranks, the Wilcoxon signed-rank test as scipy computes it, Holm's adjustment),
//!   pure functions of the values they are given.
//!
//! - [`study_metric`]: the metric columns of a study's tables: the 13 run metrics, then the
//!   nine path metrics for a study of tracker runs, and the keys `rank_by` may name.
//! - [`study`]: a study's results as plain data ([`study::StudyResults`]: settings, cells,
//!   summary and ranking rows, representative runs, every run's status), what the study crate
//!   hands the report; [`study_dir`] reads a study directory's time series (CSV, Parquet or
//!   MCAP: [`mcap_read`]) and listed rows.
//! - [`mcap_layout`]: where each time-series column is in a run's `run.mcap` — the one
//!   column ↔ (channel, field) table the simulator's MCAP writer and [`mcap_read`] share.
//!
//! # Files
//!
//! - [`writer`]: the one way a file is written — atomically, through an exclusively created,
//!   unpredictably named temporary renamed into place; [`manifest`]: which files of an output
//!   directory are fractrack's own, so a command replaces or removes only those; [`lock`]:
//!   one process at a time writes a study directory;
//!   [`temporaries`]: the temporaries being written, for a signal handler. The manifest reads
//!   the registry of temporaries, the writer both: no module reads one that reads it back.
//! - [`parquet`]: the one Parquet table writer (time series and runs tables);
//! - [`name`]: the one rule for a name used as a path component, the one derivation of a
//!   file name from a name, and the one rule for what a report calls a file (the shortest
//!   unique suffix of its path); [`escape`]: the one escaping rule per format (TOML comments,
//!   CSV fields) for a user's text written into a file;
//! - [`csv_table`]: the one reader of the numeric CSV tables commands take as input
//!   (`fis eval --inputs`, `frac apply --input`), bounded by [`limits`].
//!
//! # Example
//! ```
//! use fractrack_results::metric::{METRICS, Metrics};
//! use fractrack_results::writer::write_file;
//! let dir = tempfile::tempdir().unwrap();
//! let m = Metrics { iae: 0.25, ..Metrics::UNAVAILABLE };
//! let header: Vec<&str> = METRICS.iter().map(|m| m.key).collect();
//! let row: Vec<String> = METRICS
//!     .iter()
//!     .map(|k| k.of(&m).map_or(k.none_text().to_owned(), |v| v.to_string()))
//!     .collect();
//! let text = format!("{}\n{}\n", header.join(","), row.join(","));
//! write_file(&dir.path().join("metrics.csv"), text.as_bytes()).unwrap();
//! let written = std::fs::read_to_string(dir.path().join("metrics.csv")).unwrap();
//! assert!(written.starts_with("iae,ise,") && written.contains("\n0.25,NaN,"));
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod csv_table;
pub mod error;
pub mod escape;
pub mod gain_warning;
pub mod limits;
pub mod lock;
pub mod manifest;
pub mod mcap_layout;
pub mod mcap_read;
pub mod metric;
pub mod metrics_json;
pub mod name;
pub mod parquet;
pub mod path_metric;
mod plain_file;
pub mod signal;
pub mod stats;
pub mod study;
pub mod study_dir;
pub mod study_metric;
pub mod temporaries;
pub mod write_error;
pub mod writer;

pub use error::{InputCsvError, ResultsError};
