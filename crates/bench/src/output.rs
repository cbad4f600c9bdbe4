//! The benchmark's files in its output directory:
//!
//! ```text
//! DIR/summary.csv                        the §3 columns, one row per run
//! DIR/timing.csv                         each tracker's per-step compute time (timing)
//! DIR/report.md                          the report (report)
//! DIR/figures/<path>-<plant>-{path,cte}.{svg,png}
//! DIR/runs/<path>/<plant>/<controller>/  timeseries.csv (or .parquet, or run.mcap), metrics.json,
//!                                        scenario.toml (`fractrack run` it to reproduce the run)
//! ```
//!
//! Every file goes through the one atomic writer. All but `timing.csv` and the report's timing
//! table are byte-identical from run to run and whatever the thread count.

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use fractrack_report::{TrackerFigure, TrackerTrace, write_tracker_figures};
use fractrack_results::parquet::{SCHEMA_NAME, TableWriter, signal_columns};
use fractrack_results::path_metric::{summary_csv, summary_row};
use fractrack_results::signal::{self, Series, TRACKER_SIGNALS, TimeseriesFormat};
use fractrack_results::writer::write_file;
use fractrack_sim::mcap_tracker::write_tracker_mcap;
use fractrack_sim::study::{METRICS_FILE, SCENARIO_FILE};
use fractrack_sim::tracking::output::{metrics_text, series_csv};

use crate::error::BenchError;
use crate::execute::RunResult;
use crate::plan::PATHS;

/// The summary file.
pub const SUMMARY_FILE: &str = "summary.csv";
/// The timing file.
pub const TIMING_FILE: &str = "timing.csv";
/// The report.
pub const REPORT_FILE: &str = "report.md";

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> BenchError + '_ {
    move |source| BenchError::Io {
        path: path.to_owned(),
        source,
    }
}

/// The summary's rows (§3 columns), one per run with metrics, in the runs' order.
pub fn summary_rows(results: &[RunResult]) -> Vec<Vec<String>> {
    results
        .iter()
        .filter_map(|r| {
            r.metrics()
                .map(|m| summary_row(r.run.path, r.run.plant.name(), &r.run.controller.name, m))
        })
        .collect()
}

/// `summary.csv`'s text.
pub fn summary_text(results: &[RunResult]) -> String {
    summary_csv(&summary_rows(results))
}

fn parquet_bytes(series: &Series) -> std::io::Result<Vec<u8>> {
    let mut w = TableWriter::new(Vec::new(), SCHEMA_NAME, signal_columns(&TRACKER_SIGNALS))?;
    let cols: Vec<&[f64]> = TRACKER_SIGNALS.iter().map(|s| series.values(s)).collect();
    for r in 0..series.len() {
        w.push_doubles(
            cols.iter()
                .map(|c| c.get(r).copied().unwrap_or(f64::NAN))
                .collect::<Vec<_>>()
                .into_iter(),
        )?;
    }
    w.finish()?;
    w.into_inner()
}

/// Writes one run's three files into `dir` (created).
pub fn write_run(r: &RunResult, dir: &Path, format: TimeseriesFormat) -> Result<(), BenchError> {
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let ts = dir.join(format.file_name());
    let failed = |source| BenchError::Run {
        path: r.run.path.to_owned(),
        plant: r.run.plant.name().to_owned(),
        controller: r.run.controller.name.clone(),
        source: Box::new(source),
    };
    let toml = r.built.filled_toml().map_err(failed)?;
    let metrics = metrics_text(&r.built, &r.output);
    let bytes = match format {
        TimeseriesFormat::Csv => series_csv(&r.output.series).into_bytes(),
        TimeseriesFormat::Parquet => parquet_bytes(&r.output.series).map_err(io(&ts))?,
        TimeseriesFormat::Mcap => write_tracker_mcap(
            std::io::Cursor::new(Vec::new()),
            &r.built,
            &r.output.series,
            &toml,
            &metrics,
        )
        .map_err(failed)?
        .into_inner(),
    };
    write_file(&ts, &bytes)?;
    let m = dir.join(METRICS_FILE);
    write_file(&m, metrics.as_bytes())?;
    let s = dir.join(SCENARIO_FILE);
    write_file(&s, toml.as_bytes())?;
    Ok(())
}

/// Writes every run's files under `out/runs/`, in parallel.
pub fn write_runs(
    results: &[RunResult],
    out: &Path,
    format: TimeseriesFormat,
) -> Result<(), BenchError> {
    results
        .par_iter()
        .try_for_each(|r| write_run(r, &out.join("runs").join(r.run.dir_name()), format))
}

/// The figures of every (path, plant) of `results`, under `out/figures/`; the stems written
/// (`<path>-<plant>`), in order.
pub fn write_figures(
    results: &[RunResult],
    out: &Path,
    png: bool,
) -> Result<Vec<String>, BenchError> {
    let dir = out.join("figures");
    std::fs::create_dir_all(&dir).map_err(io(&dir))?;
    let mut groups: Vec<(&str, &str)> = Vec::new();
    for r in results {
        let key = (r.run.path, r.run.plant.name());
        if !groups.contains(&key) {
            groups.push(key);
        }
    }
    groups
        .par_iter()
        .map(|(path, plant)| {
            let runs: Vec<&RunResult> = results
                .iter()
                .filter(|r| r.run.path == *path && r.run.plant.name() == *plant)
                .collect();
            let poses = runs
                .first()
                .map(|r| {
                    r.built
                        .run
                        .path
                        .poses()
                        .iter()
                        .map(|p| (p.x, p.y))
                        .collect()
                })
                .unwrap_or_default();
            let fig = TrackerFigure {
                title: format!("{path}, {plant}"),
                path: poses,
                traces: runs
                    .iter()
                    .map(|r| {
                        let s = &r.output.series;
                        TrackerTrace {
                            label: r.run.controller.name.clone(),
                            t: s.values(&signal::T).to_vec(),
                            x: s.values(&signal::X).to_vec(),
                            y: s.values(&signal::Y).to_vec(),
                            cte: s.values(&signal::CTE).to_vec(),
                        }
                    })
                    .collect(),
            };
            let stem = format!("{path}-{plant}");
            write_tracker_figures(&fig, &dir, &stem, png)?;
            Ok(stem)
        })
        .collect()
}

/// The paths in the order of the benchmark (for the report).
pub fn path_order(p: &str) -> usize {
    PATHS.iter().position(|q| *q == p).unwrap_or(PATHS.len())
}

/// Writes `text` into `out/name`; the path written.
pub fn write_text(out: &Path, name: &str, text: &str) -> Result<PathBuf, BenchError> {
    let p = out.join(name);
    write_file(&p, text.as_bytes())?;
    Ok(p)
}

/// The summary as a plain-text table for a terminal: the §3 columns, left-aligned, each as wide
/// as its widest cell.
pub fn summary_table(results: &[RunResult]) -> String {
    let rows = summary_rows(results);
    let header: Vec<String> = fractrack_results::path_metric::SUMMARY_COLUMNS
        .iter()
        .map(|s| (*s).to_owned())
        .collect();
    let all: Vec<&Vec<String>> = std::iter::once(&header).chain(rows.iter()).collect();
    let widths: Vec<usize> = (0..header.len())
        .map(|i| {
            all.iter()
                .map(|r| r.get(i).map_or(0, |c| c.chars().count()))
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut s = String::new();
    for r in all {
        let line: Vec<String> = r
            .iter()
            .zip(&widths)
            .map(|(c, w)| format!("{c:<w$}"))
            .collect();
        s.push_str(line.join("  ").trim_end());
        s.push('\n');
    }
    s
}
