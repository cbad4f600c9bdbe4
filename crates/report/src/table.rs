//! The metrics table for a person (plain text, best per trajectory marked) and the
//! machine-readable `metrics.csv`.
//!
//! Ranking: lower is better for every column. A value counts only if it is finite and its run
//! is complete; "never" (`None`), non-finite values and incomplete runs rank last and are never
//! marked best. All runs sharing the lowest value are marked.

use std::path::Path;

use fractrack_results::metric::{self, METRICS, Metric};

use crate::ReportError;
use crate::model::{Comparison, RunData, controller_label};

/// The table's columns: IAE, RMSE, max error in the last half, convergence time to 5 cm,
/// rise time, peak torque (labels, units and what "none" prints come from the metric table).
pub const TABLE_COLUMNS: [Metric; 6] = [
    metric::IAE,
    metric::RMSE,
    metric::MAX_ERROR_LAST_HALF,
    metric::CONVERGENCE_TIME_5CM,
    metric::RISE_TIME,
    metric::PEAK_TORQUE,
];

/// The value a run is ranked by: finite and from a complete run, else `None` (ranks last).
pub fn rank_value(run: &RunData, key: &str) -> Option<f64> {
    if run.incomplete.is_some() {
        return None;
    }
    run.metrics.get(key).filter(|v| v.is_finite())
}

/// The controllers with the lowest value of `key` on `trajectory` (all of them on a tie);
/// empty when no run has a rankable value.
///
/// # Example
/// ```
/// # use fractrack_report::*;
/// let run = |c: &str, iae: f64| RunData {
///     trajectory: "line".into(), controller: c.into(), series: Series::default(),
///     metrics: Metrics { iae, ..Metrics::UNAVAILABLE }, incomplete: None };
/// let cmp = Comparison { setup: Setup::new("t"), runs: vec![run("pid", 2.0), run("fopid", 1.0)] };
/// assert_eq!(best_controllers(&cmp, "line", "iae"), vec!["fopid"]);
/// ```
pub fn best_controllers<'a>(c: &'a Comparison, trajectory: &'a str, key: &str) -> Vec<&'a str> {
    let runs: Vec<&RunData> = c.runs_of(trajectory).collect();
    let min = runs
        .iter()
        .filter_map(|r| rank_value(r, key))
        .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.min(v))));
    match min {
        None => Vec::new(),
        Some(min) => runs
            .iter()
            .filter(|r| rank_value(r, key) == Some(min))
            .map(|r| r.controller.as_str())
            .collect(),
    }
}

/// The controllers whose `key` on `trajectory` the tables mark best (`*`, bold): those of
/// [`best_controllers`], unless they are every run of the trajectory — one run, or all equal —
/// when there is nothing to compare and nothing is marked.
///
/// # Example
/// ```
/// # use fractrack_report::*;
/// let run = |c: &str, iae: f64| RunData {
///     trajectory: "line".into(), controller: c.into(), series: Series::default(),
///     metrics: Metrics { iae, ..Metrics::UNAVAILABLE }, incomplete: None };
/// let one = Comparison { setup: Setup::new("t"), runs: vec![run("pid", 2.0)] };
/// assert!(marked_best(&one, "line", "iae").is_empty());
/// let tie = Comparison { setup: Setup::new("t"), runs: vec![run("pid", 1.0), run("fopid", 1.0)] };
/// assert!(marked_best(&tie, "line", "iae").is_empty());
/// let two = Comparison { setup: Setup::new("t"), runs: vec![run("pid", 2.0), run("fopid", 1.0)] };
/// assert_eq!(marked_best(&two, "line", "iae"), vec!["fopid"]);
/// ```
pub fn marked_best<'a>(c: &'a Comparison, trajectory: &'a str, key: &str) -> Vec<&'a str> {
    let best = best_controllers(c, trajectory, key);
    if best.len() >= c.runs_of(trajectory).count() {
        Vec::new()
    } else {
        best
    }
}

/// Formats a value with 4 significant digits (scientific notation outside 1e-3 ≤ |v| < 1e5).
///
/// # Example
/// ```
/// use fractrack_report::format_value;
/// assert_eq!(format_value(0.123456), "0.1235");
/// assert_eq!(format_value(12.0), "12.00");
/// assert_eq!(format_value(0.0), "0");
/// assert_eq!(format_value(1.5e-5), "1.500e-5");
/// ```
pub fn format_value(v: f64) -> String {
    if v.is_nan() {
        return "NaN".to_string();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf" } else { "-inf" }.to_string();
    }
    if v == 0.0 {
        return "0".to_string();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.3e}");
    }
    let magnitude = a.log10().floor() as i32;
    let decimals = (3 - magnitude).max(0) as usize;
    format!("{v:.decimals$}")
}

/// A metric value as shown in a table cell: the number, or the column's `never` / `n/a`.
pub fn format_cell(value: Option<f64>, column: &Metric) -> String {
    match value {
        Some(v) => format_value(v),
        None => column.none_text().to_string(),
    }
}

/// The person-readable table: one row per (trajectory, controller), the columns of
/// [`TABLE_COLUMNS`] with units in the headers, `*` after the best value per trajectory and
/// column ([`marked_best`]: none when there is nothing to compare), a `!` after the controller of an incomplete run, and a legend below.
///
/// # Example
/// ```
/// # use fractrack_report::*;
/// let run = |c: &str, iae: f64| RunData {
///     trajectory: "circle".into(), controller: c.into(), series: Series::default(),
///     metrics: Metrics { iae, ..Metrics::UNAVAILABLE }, incomplete: None };
/// let cmp = Comparison { setup: Setup::new("t"),
///                        runs: vec![run("pid", 0.9), run("fuzzy-fopidf", 0.4)] };
/// let table = format_table(&cmp);
/// assert!(table.contains("IAE [m·s]"));
/// assert!(table.contains("0.4000*"));
/// ```
pub fn format_table(c: &Comparison) -> String {
    let mut header: Vec<String> = vec!["trajectory".to_string(), "controller".to_string()];
    header.extend(
        TABLE_COLUMNS
            .iter()
            .map(|col| format!("{} [{}]", col.label, col.unit)),
    );
    let mut groups: Vec<Vec<Vec<String>>> = Vec::new();
    for traj in c.trajectories() {
        let best: Vec<Vec<&str>> = TABLE_COLUMNS
            .iter()
            .map(|col| marked_best(c, traj, col.key))
            .collect();
        let mut rows = Vec::new();
        for run in c.runs_of(traj) {
            let mut row = vec![
                traj.to_string(),
                format!(
                    "{}{}",
                    controller_label(&run.controller),
                    if run.incomplete.is_some() { " !" } else { "" }
                ),
            ];
            for (col, best) in TABLE_COLUMNS.iter().zip(&best) {
                let mark = if best.contains(&run.controller.as_str()) {
                    "*"
                } else {
                    " "
                };
                row.push(format!(
                    "{}{}",
                    format_cell(run.metrics.get(col.key), col),
                    mark
                ));
            }
            rows.push(row);
        }
        groups.push(rows);
    }
    let width = |s: &str| s.chars().count();
    let mut widths: Vec<usize> = header.iter().map(|h| width(h)).collect();
    for row in groups.iter().flatten() {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(width(cell));
        }
    }
    let render = |cells: &[String]| -> String {
        let mut line = String::new();
        for (i, (cell, w)) in cells.iter().zip(&widths).enumerate() {
            let pad = w - width(cell);
            if i < 2 {
                line.push_str(cell);
                line.push_str(&" ".repeat(pad));
            } else {
                line.push_str(&" ".repeat(pad));
                line.push_str(cell);
            }
            if i + 1 < cells.len() {
                line.push_str("  ");
            }
        }
        line.trim_end().to_string()
    };
    let total: usize = widths.iter().sum::<usize>() + 2 * (widths.len() - 1);
    let rule = "-".repeat(total);
    let mut out = String::new();
    out.push_str(&render(&header));
    out.push('\n');
    for rows in &groups {
        out.push_str(&rule);
        out.push('\n');
        for row in rows {
            out.push_str(&render(row));
            out.push('\n');
        }
    }
    out.push_str(&rule);
    out.push('\n');
    out.push_str(
        "* lowest (best) per trajectory, where there is a difference; never = the error does not settle / decay within the run \
         (ranks last)",
    );
    if c.runs.iter().any(|r| r.incomplete.is_some()) {
        out.push_str("; ! = incomplete run (diverged), not ranked");
    }
    out.push('\n');
    out
}

/// The CSV text of `metrics.csv`: header `trajectory,controller,<the keys of METRICS…>`, one row per
/// run in input order. A value is written with Rust's shortest round-trip formatting
/// (`0.1`, `12566`, `1e-7` as `0.0000001`); `None` ("never" / not available) is an **empty
/// field**; non-finite values are `NaN`, `inf`, `-inf`. Names are quoted when needed (RFC 4180).
pub fn metrics_csv(c: &Comparison) -> Result<String, ReportError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let to_err = |e: csv::Error| ReportError::Csv {
        path: "metrics.csv".into(),
        message: e.to_string(),
    };
    let mut header = vec!["trajectory", "controller"];
    header.extend(METRICS.map(|m| m.key));
    w.write_record(&header).map_err(to_err)?;
    for run in &c.runs {
        let mut rec = vec![run.trajectory.clone(), run.controller.clone()];
        for metric in &METRICS {
            rec.push(match metric.of(&run.metrics) {
                None => String::new(),
                Some(v) if v.is_nan() => "NaN".to_string(),
                Some(v) if v.is_infinite() => if v > 0.0 { "inf" } else { "-inf" }.to_string(),
                Some(v) => format!("{v}"),
            });
        }
        w.write_record(&rec).map_err(to_err)?;
    }
    let bytes = w.into_inner().map_err(|e| ReportError::Csv {
        path: "metrics.csv".into(),
        message: e.to_string(),
    })?;
    String::from_utf8(bytes).map_err(|e| ReportError::Csv {
        path: "metrics.csv".into(),
        message: e.to_string(),
    })
}

/// Writes [`metrics_csv`] to `path` atomically.
pub fn write_metrics_csv(c: &Comparison, path: &Path) -> Result<(), ReportError> {
    let text = metrics_csv(c).map_err(|e| match e {
        ReportError::Csv { message, .. } => ReportError::Csv {
            path: path.to_path_buf(),
            message,
        },
        other => other,
    })?;
    fractrack_results::writer::write_file(path, text.as_bytes())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Metrics, Series, Setup};

    fn run(traj: &str, ctrl: &str, iae: f64, conv: Option<f64>) -> RunData {
        RunData {
            trajectory: traj.into(),
            controller: ctrl.into(),
            series: Series::default(),
            metrics: Metrics {
                iae,
                rmse: iae / 10.0,
                convergence_time_5cm: conv,
                max_error_last_half: None,
                ..Metrics::UNAVAILABLE
            },
            incomplete: None,
        }
    }

    fn cmp(runs: Vec<RunData>) -> Comparison {
        Comparison {
            setup: Setup::new("test"),
            runs,
        }
    }

    #[test]
    fn format_value_cases() {
        assert_eq!(format_value(1.0), "1.000");
        assert_eq!(format_value(-0.5), "-0.5000");
        assert_eq!(format_value(123.456), "123.5");
        assert_eq!(format_value(12345.0), "12345");
        assert_eq!(format_value(123456.0), "1.235e5");
        assert_eq!(format_value(f64::NAN), "NaN");
        assert_eq!(format_value(f64::NEG_INFINITY), "-inf");
    }

    #[test]
    fn best_is_marked_per_trajectory_and_never_is_worst() {
        let c = cmp(vec![
            run("line", "pid", 2.0, Some(3.0)),
            run("line", "fuzzy-fopidf", 1.0, None),
            run("circle", "pid", 0.5, Some(4.0)),
            run("circle", "fuzzy-fopidf", 0.7, Some(5.0)),
        ]);
        assert_eq!(best_controllers(&c, "line", "iae"), vec!["fuzzy-fopidf"]);
        assert_eq!(
            best_controllers(&c, "line", "convergence_time_5cm"),
            vec!["pid"]
        );
        assert_eq!(best_controllers(&c, "circle", "iae"), vec!["pid"]);
        assert!(best_controllers(&c, "line", "rise_time").is_empty());
        let t = format_table(&c);
        let lines: Vec<&str> = t.lines().collect();
        assert!(lines[0].starts_with("trajectory  controller"));
        assert!(lines[0].contains("t conv. 5 cm [s]"));
        assert!(lines[0].contains("peak |τ| [N·m]"));
        let line_ffo = lines
            .iter()
            .find(|l| l.starts_with("line") && l.contains("Fuzzy-FOPIDF"))
            .unwrap();
        assert!(line_ffo.contains("1.000*"), "{line_ffo}");
        assert!(line_ffo.contains("never "), "{line_ffo}");
        let line_pid = lines
            .iter()
            .find(|l| l.starts_with("line") && l.contains("PID "))
            .unwrap();
        assert!(line_pid.contains("2.000 "), "{line_pid}");
        assert!(line_pid.contains("3.000*"), "{line_pid}");
        let circle_pid = lines
            .iter()
            .find(|l| l.starts_with("circle") && l.contains("PID "))
            .unwrap();
        assert!(circle_pid.contains("0.5000*"), "{circle_pid}");
        // all data rows have the same display width up to trailing spaces (aligned columns)
        let w = |s: &str| s.chars().count();
        let widths: Vec<usize> = lines
            .iter()
            .filter(|l| l.starts_with("line") || l.starts_with("circle"))
            .map(|l| w(l))
            .collect();
        assert!(widths.iter().all(|x| *x == widths[0]), "{widths:?}\n{t}");
    }

    #[test]
    fn ties_mark_all_and_incomplete_runs_are_not_ranked() {
        let mut diverged = run("line", "fopid", 0.1, Some(0.1));
        diverged.incomplete = Some("non-finite state at t = 1 s".into());
        let c = cmp(vec![
            run("line", "pid", 1.0, None),
            run("line", "fuzzy-pid", 1.0, None),
            diverged,
        ]);
        assert_eq!(
            best_controllers(&c, "line", "iae"),
            vec!["pid", "fuzzy-pid"]
        );
        let t = format_table(&c);
        assert!(t.contains("FOPID !"), "{t}");
        assert!(t.contains("incomplete run"), "{t}");
    }

    #[test]
    fn csv_has_all_keys_and_empty_none() {
        let c = cmp(vec![
            run("line", "pid", 0.25, None),
            run("l-shape", "fopid", 1e-7, Some(2.5)),
        ]);
        let text = metrics_csv(&c).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3);
        assert_eq!(
            lines[0],
            "trajectory,controller,iae,ise,itae,rmse,max_error,max_error_last_half,final_error,\
             convergence_time_5cm,convergence_time_1cm,rise_time,heading_iae,control_effort,peak_torque"
        );
        // None ("never", not available) is an empty field, NaN is `NaN`
        assert_eq!(
            lines[1],
            "line,pid,0.25,NaN,NaN,0.025,NaN,,NaN,,,,NaN,NaN,NaN"
        );
        assert!(lines[2].starts_with("l-shape,fopid,0.0000001,NaN,NaN,"));
        assert!(lines[2].contains(",2.5,"));
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("metrics.csv");
        write_metrics_csv(&c, &p).unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), text);
    }
}
