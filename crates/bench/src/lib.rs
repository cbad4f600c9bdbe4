//! `fractrack bench nav2`: Nav2's closed-loop benchmark of its Regulated Pure Pursuit
//! (`nav2_regulated_pure_pursuit_controller/test/test_latency_benchmark.cpp`), run with every
//! tracker fractrack has (docs/trackers.md §5).
//!
//! # What runs
//!
//! Both benchmark paths (`swath`, `s_curve`, docs/trackers.md §3) × the four plants of the
//! lagged unicycle (`ideal`, `d0.25_tau0.20`, `d0.40_tau0.40`, `legged`, §2) × every
//! controller ([`plan`]): each kind of `fractrack_trackers::TrackerParams::KINDS` at its
//! defaults, and RPP in Nav2's six configurations under Nav2's names. Each run is the scenario
//! a user would write (`[robot] model = "lagged-unicycle"`, the preset, the path as the
//! trajectory, the tracker, `protocol = "path"`, seed 42), built and run by the simulator as
//! `fractrack run` runs it ([`execute`]); its filled-in `scenario.toml` is written beside its
//! rows, so any run can be reproduced alone.
//!
//! The protocol is Nav2's: a control period of 0.05 s with 5 plant substeps, the local path
//! from the closest pose cut at 4 m, the goal within 0.25 m and 0.25 rad, at most
//! `floor(4 · length / 0.5 / 0.05) + 400` periods, then 2 s of settling under a zero command;
//! the metrics (`rms_cte = sqrt(Σ cte² / N)` over the samples, settling included; the goal's
//! and the start's overshoot; the final errors) are those Nav2's benchmark prints, in the same
//! columns.
//!
//! # Determinism and parallelism
//!
//! A run is a pure function of its scenario: the plant's noise comes from ChaCha8 seeded by
//! the scenario, each tracker is deterministic for a seed. The runs go to rayon's pool and are
//! collected in the plan's order, so `summary.csv` and every run's files are byte-identical
//! whatever the thread count. The per-step compute time ([`timing`]) is a wall-clock
//! measurement and goes to `timing.csv` and the report only.
//!
//! # Beside Nav2's figures
//!
//! [`published`] holds the figures Nav2's README publishes for its RPP and puts fractrack's
//! RPP, on the same path, plant and configuration, beside them with the difference; the
//! report ([`report`]) says what the differences mean.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod error;
pub mod execute;
pub mod output;
pub mod plan;
pub mod published;
pub mod report;
pub mod timing;

use std::path::{Path, PathBuf};
use std::time::Instant;

use fractrack_results::signal::TimeseriesFormat;

pub use error::BenchError;
pub use execute::RunResult;
pub use plan::{BenchRun, Controller, Selection};
pub use timing::StepTime;

/// How to run the benchmark.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchOptions {
    /// which runs (all by default)
    pub selection: Selection,
    /// the runs' time-series format
    pub format: TimeseriesFormat,
    /// PNG twins of the SVG figures
    pub png: bool,
    /// time each tracker's step ([`timing`])
    pub timing: bool,
}

impl Default for BenchOptions {
    fn default() -> Self {
        Self {
            selection: Selection::default(),
            format: TimeseriesFormat::Csv,
            png: true,
            timing: true,
        }
    }
}

/// What the benchmark gave.
#[derive(Debug, Clone)]
pub struct BenchOutcome {
    /// every run, in the plan's order
    pub results: Vec<RunResult>,
    /// each tracker's per-step compute time (empty without timing)
    pub timings: Vec<StepTime>,
    /// the summary's text (`summary.csv`, the §3 columns)
    pub summary: String,
    /// the files at the top of the output directory: summary, timing, report
    pub files: Vec<PathBuf>,
    /// the wall time of the whole, s
    pub elapsed: f64,
}

/// The run each controller's step is timed on: `s_curve` through `legged` where it ran,
/// else the controller's first run.
fn timing_runs(results: &[RunResult]) -> Vec<&RunResult> {
    let mut names: Vec<&str> = Vec::new();
    for r in results {
        if !names.contains(&r.run.controller.name.as_str()) {
            names.push(&r.run.controller.name);
        }
    }
    names
        .iter()
        .filter_map(|n| {
            let mine = || results.iter().filter(|r| r.run.controller.name == *n);
            mine()
                .find(|r| r.run.path == "s_curve" && r.run.plant.name() == "legged")
                .or_else(|| mine().next())
        })
        .collect()
}

/// Runs the benchmark into `out` (created if missing; module docs).
pub fn nav2(opts: &BenchOptions, out: &Path) -> Result<BenchOutcome, BenchError> {
    let start = Instant::now();
    let runs = opts.selection.runs()?;
    std::fs::create_dir_all(out).map_err(|source| BenchError::Io {
        path: out.to_owned(),
        source,
    })?;
    let results = execute::execute(&runs)?;
    output::write_runs(&results, out, opts.format)?;
    let figures = output::write_figures(&results, out, opts.png)?;
    let summary = output::summary_text(&results);
    let mut files = vec![output::write_text(out, output::SUMMARY_FILE, &summary)?];
    // timed one run at a time on this thread, after the parallel work
    let timings: Vec<StepTime> = if opts.timing {
        timing_runs(&results)
            .into_iter()
            .filter_map(timing::step_time)
            .collect()
    } else {
        Vec::new()
    };
    if opts.timing {
        files.push(output::write_text(
            out,
            output::TIMING_FILE,
            &timing::timing_csv(&timings),
        )?);
    }
    let elapsed = start.elapsed().as_secs_f64();
    let text = report::report_text(&results, &timings, &figures, Some(elapsed));
    files.push(output::write_text(out, output::REPORT_FILE, &text)?);
    Ok(BenchOutcome {
        results,
        timings,
        summary,
        files,
        elapsed,
    })
}
