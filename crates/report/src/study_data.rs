//! What the study report reads from a study directory: a few metrics of every run
//! (`runs.csv`, streamed once), the groups and their controllers (from the plan), the
//! representative runs' time series (`runs/K/timeseries.csv`), and the rows of `runs.csv`
//! and `failures.csv` the report lists (a second streamed pass, keeping only those rows).
//!
//! Memory: one status byte and `rank_by` and [`KEPT`] as `f64` per run (at most 81 bytes),
//! and the time series of one group's representative runs at a time; never every run's time
//! series.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use fractrack_results::metric::METRICS;
use fractrack_results::signal::{self as sig, Series, Signal, TimeseriesFormat};
use fractrack_study::columns::Status;
use fractrack_study::output::{FAILURES_CSV, RUNS_CSV};
use fractrack_study::plan::Plan;
use fractrack_study::record::{parse_runs_row, value_text};
use fractrack_study::scenario_api;
use fractrack_study::study_file::{CONTROLLER_AXIS, TRAJECTORY_AXIS, is_controller_file};

use crate::ReportError;
use crate::model::controller_label;

/// The metrics the report keeps per run, besides the study's `rank_by`: the paper's accuracy
/// measures (its claims, [`crate::claims::PAPER_CLAIMS`]), the rise time, and the torques
/// (peak, and the effort for the RMS).
pub(crate) const KEPT: [&str; 9] = [
    "iae",
    "ise",
    "itae",
    "rmse",
    "max_error_last_half",
    "convergence_time_5cm",
    "rise_time",
    "peak_torque",
    "control_effort",
];

fn csv_error(path: &Path, message: impl std::fmt::Display) -> ReportError {
    ReportError::Csv {
        path: path.to_owned(),
        message: message.to_string(),
    }
}

/// The status and the kept metrics of every run, in run order.
pub(crate) struct RunTable {
    /// index into [`METRICS`] of each kept metric
    kept: Vec<usize>,
    status: Vec<Status>,
    /// run-major: `kept.len()` values per run, NaN for "never" (8 bytes each)
    values: Vec<f64>,
}

impl RunTable {
    /// Streams `dir/runs.csv` of `plan`'s study, keeping `rank_by` and [`KEPT`].
    pub(crate) fn read(plan: &Plan, dir: &Path) -> Result<Self, ReportError> {
        let mut kept: Vec<usize> = Vec::new();
        for key in std::iter::once(plan.study().rank_by.as_str()).chain(KEPT) {
            if let Some(i) = METRICS.iter().position(|m| m.key == key) {
                if !kept.contains(&i) {
                    kept.push(i);
                }
            }
        }
        let path = dir.join(RUNS_CSV);
        let file = File::open(&path).map_err(|e| ReportError::io(&path, e))?;
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .from_reader(BufReader::new(file));
        let n = usize::try_from(plan.len()).unwrap_or(usize::MAX);
        let mut table = Self {
            kept,
            status: Vec::with_capacity(n),
            values: Vec::new(),
        };
        let mut record = csv::StringRecord::new();
        let mut row: Vec<String> = Vec::new();
        while reader
            .read_record(&mut record)
            .map_err(|e| csv_error(&path, e))?
        {
            row.clear();
            row.extend(record.iter().map(str::to_owned));
            let r = parse_runs_row(plan, &row, METRICS.len()).map_err(|m| csv_error(&path, m))?;
            if r.run != table.status.len() as u64 {
                return Err(csv_error(
                    &path,
                    format!("run {} where run {} belongs", r.run, table.status.len()),
                ));
            }
            table.status.push(r.status);
            for &k in &table.kept {
                table
                    .values
                    .push(r.metrics.get(k).copied().flatten().unwrap_or(f64::NAN));
            }
        }
        if table.status.len() as u64 != plan.len() {
            return Err(csv_error(
                &path,
                format!(
                    "holds {} runs, the study has {}",
                    table.status.len(),
                    plan.len()
                ),
            ));
        }
        Ok(table)
    }

    /// A table of `iae` values (`None`: a failed run), for tests.
    #[cfg(test)]
    pub(crate) fn of_iae(values: &[Option<f64>]) -> Self {
        Self {
            kept: vec![0],
            status: values
                .iter()
                .map(|v| {
                    if v.is_some() {
                        Status::Ok
                    } else {
                        Status::Failed
                    }
                })
                .collect(),
            values: values.iter().map(|v| v.unwrap_or(f64::NAN)).collect(),
        }
    }

    /// The run's status.
    pub(crate) fn status(&self, run: u64) -> Status {
        self.status
            .get(run as usize)
            .copied()
            .unwrap_or(Status::Failed)
    }

    /// The run's value of the metric `key` if the run is `ok` and the value finite (what the
    /// statistics count as present, docs/studies.md §3).
    pub(crate) fn present(&self, run: u64, key: &str) -> Option<f64> {
        if self.status(run) != Status::Ok {
            return None;
        }
        let j = self
            .kept
            .iter()
            .position(|&i| METRICS.get(i).is_some_and(|m| m.key == key))?;
        self.values
            .get(run as usize * self.kept.len() + j)
            .copied()
            .filter(|v| v.is_finite())
    }
}

/// One controller of a group.
#[derive(Debug, Clone)]
pub(crate) struct GroupController {
    /// its cell
    pub cell: usize,
    /// the controller axis's value as the tables write it (a kind or a file path)
    pub axis: String,
    /// what the report calls it
    pub label: String,
    /// the name its figures use (file-safe; the paper's kind when that is unique in the
    /// group, so that the paper's controllers keep their colours)
    pub id: String,
    /// the controller kind (`pid`, `fopid`, `fuzzy-pid`, `fuzzy-fopidf`), if two-loop
    pub kind: Option<String>,
    /// whether its gains are scheduled (nothing scheduled to draw otherwise)
    pub fuzzy: bool,
    /// the per-wheel torque limit of its scenario: the lower of `controller.torque_limit` and
    /// the drive's standstill torque `limits.torque_max`, N·m
    pub torque_limit: Option<f64>,
    /// the run's duration, s (steps × dt)
    pub duration: Option<f64>,
}

/// A group: the cells that differ only in their controller (docs/studies.md §2).
#[derive(Debug, Clone)]
pub(crate) struct Group {
    /// the group's index (ranking.csv's order)
    pub index: usize,
    /// its grid values except the controller's and those the whole grid shares (keys with
    /// one value), as `key = value`
    pub keys: Vec<(String, String)>,
    /// the trajectory kind its runs follow
    pub trajectory: String,
    /// its controllers, in the grid's order
    pub controllers: Vec<GroupController>,
}

impl Group {
    /// What the report calls the group: the trajectory alone when that is the only key that
    /// varies (or none does), else `key = value, …`.
    pub(crate) fn title(&self) -> String {
        match self.keys.as_slice() {
            [] => self.trajectory.clone(),
            [(k, v)] if k == TRAJECTORY_AXIS => v.clone(),
            keys => keys
                .iter()
                .map(|(k, v)| format!("{k} = {v}"))
                .collect::<Vec<_>>()
                .join(", "),
        }
    }

    /// A file-safe name, unique in the study: `g<index>` and the group's values.
    pub(crate) fn slug(&self) -> String {
        let mut s = format!("g{}", self.index);
        for (_, v) in &self.keys {
            s.push('-');
            s.extend(v.chars().map(safe_char));
        }
        s.chars().take(64).collect()
    }

    /// The smallest torque limit of the group's controllers, if any sets one.
    pub(crate) fn torque_limit(&self) -> Option<f64> {
        self.controllers
            .iter()
            .filter_map(|c| c.torque_limit)
            .reduce(f64::min)
    }
}

/// A character as a file name may hold it (A-Z a-z 0-9 . _ -, else `_`).
fn safe_char(c: char) -> char {
    if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') {
        c
    } else {
        '_'
    }
}

/// A name fit for a file name: [`safe_char`]s, at most 64, not starting with `.`.
pub(crate) fn file_safe(name: &str) -> String {
    let s: String = name.chars().map(safe_char).take(64).collect();
    let s = s.trim_start_matches('.');
    if s.is_empty() {
        "controller".to_owned()
    } else {
        s.to_owned()
    }
}

/// A grid value as the report shows it: a path (the filled-in study makes them absolute) by
/// its folder and file name.
pub(crate) fn short_value(text: &str) -> String {
    let p = Path::new(text);
    if !p.is_absolute() {
        return text.to_owned();
    }
    let name = |q: &Path| q.file_name().map(|f| f.to_string_lossy().into_owned());
    match (p.parent().and_then(name), name(p)) {
        (Some(d), Some(f)) => format!("{d}/{f}"),
        (None, Some(f)) => f,
        _ => text.to_owned(),
    }
}

/// The groups of a plan, each with its controllers' kinds, limits and durations (from the
/// cells' scenarios, built once per cell).
pub(crate) fn groups(plan: &Plan, controller_names: &[String]) -> Vec<Group> {
    let study = plan.study();
    let ctrl_axis = study.grid_index(CONTROLLER_AXIS);
    let mut groups: BTreeMap<usize, Group> = BTreeMap::new();
    for (c, cell) in plan.cells().iter().enumerate() {
        let (g, ci) = plan.group_of(c);
        let built = scenario_api::parse(&scenario_api::to_text(&cell.scenario), "report")
            .ok()
            .and_then(|s| s.build().ok());
        // the torque limit: the controller's clip and the drive's τ_max, the lower of them
        let two_loop = built.as_ref().and_then(|b| {
            let sc = b.scenario();
            sc.controller.two_loop().map(|(p, s)| {
                let limit = [s.torque_limit, sc.limits.torque_max]
                    .into_iter()
                    .flatten()
                    .reduce(f64::min);
                (p, limit)
            })
        });
        let trajectory = cell
            .scenario
            .get("trajectory")
            .and_then(|t| t.get("kind"))
            .map(value_text)
            .unwrap_or_else(|| "run".to_owned());
        let axis = controller_names.get(ci).cloned().unwrap_or_default();
        let name = if ctrl_axis.is_some() && is_controller_file(&axis) {
            Path::new(&axis)
                .file_stem()
                .map_or(axis.clone(), |s| s.to_string_lossy().into_owned())
        } else {
            axis.clone()
        };
        let group = groups.entry(g).or_insert_with(|| Group {
            index: g,
            keys: study
                .grid
                .iter()
                .zip(&cell.values)
                .filter(|(k, _)| k.key != CONTROLLER_AXIS && k.values.len() > 1)
                .map(|(k, v)| (k.key.clone(), short_value(&value_text(v))))
                .collect(),
            trajectory,
            controllers: Vec::new(),
        });
        group.controllers.push(GroupController {
            cell: c,
            axis,
            label: controller_label(&name).to_owned(),
            id: file_safe(&name),
            kind: two_loop.map(|(p, _)| p.name().to_owned()),
            fuzzy: two_loop.is_some_and(|(p, _)| p.is_fuzzy()),
            torque_limit: two_loop.and_then(|(_, l)| l),
            duration: built.as_ref().map(|b| b.steps() as f64 * b.dt()),
        });
    }
    let mut out: Vec<Group> = groups.into_values().collect();
    for g in &mut out {
        // two controller files with the same stem: name them by their folder too
        let labels: Vec<String> = g.controllers.iter().map(|c| c.label.clone()).collect();
        for c in &mut g.controllers {
            if labels.iter().filter(|l| **l == c.label).count() > 1 {
                let p = Path::new(&c.axis);
                let parent = p
                    .parent()
                    .and_then(Path::file_name)
                    .map(|f| f.to_string_lossy().into_owned());
                let stem = p
                    .file_stem()
                    .map_or(c.axis.clone(), |f| f.to_string_lossy().into_owned());
                c.label = match parent {
                    Some(d) => format!("{d}/{stem}"),
                    None => stem,
                };
                c.id = file_safe(&c.label);
            }
        }
        // the paper's kind as the figures' name where it is unique (fixed colours)
        let kinds: Vec<Option<String>> = g.controllers.iter().map(|c| c.kind.clone()).collect();
        let mut ids: Vec<String> = Vec::new();
        for c in &mut g.controllers {
            if let Some(k) = &c.kind {
                if kinds.iter().filter(|x| x.as_ref() == Some(k)).count() == 1 {
                    c.id = k.clone();
                }
            }
            while ids.contains(&c.id) {
                c.id = format!("{}_", c.id.chars().take(62).collect::<String>());
            }
            ids.push(c.id.clone());
        }
    }
    out
}

/// The signals the report's figures draw.
const FIGURE_SIGNALS: [Signal; 11] = sig::REPORT_SIGNALS;

/// Reads the figures' signals of `dir/runs/K/timeseries.csv`, or of its
/// `timeseries.parquet`; `Ok(None)` if the run has neither.
pub(crate) fn read_series(dir: &Path, run: u64) -> Result<Option<Series>, ReportError> {
    let run_dir = dir.join("runs").join(run.to_string());
    let path = run_dir.join(TimeseriesFormat::Csv.file_name());
    let file = match File::open(&path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return read_parquet(&run_dir.join(TimeseriesFormat::Parquet.file_name()));
        }
        Err(e) => return Err(ReportError::io(&path, e)),
    };
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(BufReader::new(file));
    let header = reader.headers().map_err(|e| csv_error(&path, e))?.clone();
    let columns: Vec<(usize, Signal)> = header
        .iter()
        .enumerate()
        .filter_map(|(i, name)| {
            FIGURE_SIGNALS
                .iter()
                .find(|s| s.name == name)
                .map(|s| (i, *s))
        })
        .collect();
    if !columns.iter().any(|(_, s)| *s == sig::T) {
        return Err(csv_error(&path, "no column `t`"));
    }
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
    let mut record = csv::StringRecord::new();
    while reader
        .read_record(&mut record)
        .map_err(|e| csv_error(&path, e))?
    {
        for ((i, s), out) in columns.iter().zip(values.iter_mut()) {
            let text = record.get(*i).unwrap_or("");
            let v: f64 = text.parse().map_err(|_| {
                csv_error(
                    &path,
                    format!("column {} holds {text:?}, not a number", s.name),
                )
            })?;
            out.push(v);
        }
    }
    let mut series = Series::default();
    for ((_, s), v) in columns.into_iter().zip(values) {
        series = series.with(s, v);
    }
    Ok(Some(series))
}

/// The figures' signals of a `timeseries.parquet` (one `DOUBLE` column per signal,
/// docs/timeseries.md); `Ok(None)` if there is no such file.
fn read_parquet(path: &Path) -> Result<Option<Series>, ReportError> {
    use parquet::column::reader::ColumnReader;
    use parquet::file::reader::{FileReader, SerializedFileReader};
    let file = match File::open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(ReportError::io(path, e)),
    };
    let bad = |m: String| csv_error(path, m);
    let reader = SerializedFileReader::new(file).map_err(|e| bad(e.to_string()))?;
    let schema = reader.metadata().file_metadata().schema_descr_ptr();
    let columns: Vec<(usize, Signal)> = schema
        .columns()
        .iter()
        .enumerate()
        .filter_map(|(i, c)| {
            FIGURE_SIGNALS
                .iter()
                .find(|s| s.name == c.name())
                .map(|s| (i, *s))
        })
        .collect();
    if !columns.iter().any(|(_, s)| *s == sig::T) {
        return Err(bad("no column `t`".to_owned()));
    }
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
    for g in 0..reader.num_row_groups() {
        let group = reader.get_row_group(g).map_err(|e| bad(e.to_string()))?;
        let rows = usize::try_from(group.metadata().num_rows()).unwrap_or(0);
        for ((j, s), out) in columns.iter().zip(values.iter_mut()) {
            let column = group
                .get_column_reader(*j)
                .map_err(|e| bad(e.to_string()))?;
            let ColumnReader::DoubleColumnReader(mut r) = column else {
                return Err(bad(format!("column {} is not DOUBLE", s.name)));
            };
            let mut chunk = Vec::with_capacity(rows);
            let (records, _, _) = r
                .read_records(rows, None, None, &mut chunk)
                .map_err(|e| bad(e.to_string()))?;
            if records != rows {
                return Err(bad(format!(
                    "column {} has {records} of its row group's {rows} rows",
                    s.name
                )));
            }
            out.extend(chunk);
        }
    }
    let mut series = Series::default();
    for ((_, s), v) in columns.into_iter().zip(values) {
        series = series.with(s, v);
    }
    Ok(Some(series))
}

/// The rows of `runs.csv` of the runs `wanted` (ascending), as text, and the messages of
/// the first `messages` rows of `failures.csv` with the number of its rows.
pub(crate) struct ListedRows {
    /// run → its `runs.csv` fields
    pub runs: BTreeMap<u64, Vec<String>>,
    /// `(run, status, message)` of the first failures
    pub failures: Vec<(String, String, String)>,
    /// how many rows `failures.csv` has
    pub failure_count: usize,
}

/// Streams `runs.csv` and `failures.csv` once more for the rows the report lists.
pub(crate) fn listed_rows(
    dir: &Path,
    wanted: &[u64],
    messages: usize,
) -> Result<ListedRows, ReportError> {
    let read =
        |name: &str| -> Result<(csv::Reader<BufReader<File>>, std::path::PathBuf), ReportError> {
            let path = dir.join(name);
            let file = File::open(&path).map_err(|e| ReportError::io(&path, e))?;
            Ok((
                csv::ReaderBuilder::new()
                    .has_headers(true)
                    .from_reader(BufReader::new(file)),
                path,
            ))
        };
    let mut out = ListedRows {
        runs: BTreeMap::new(),
        failures: Vec::new(),
        failure_count: 0,
    };
    let (mut runs, path) = read(RUNS_CSV)?;
    let mut record = csv::StringRecord::new();
    let mut next = wanted.iter().peekable();
    let mut k = 0u64;
    while next.peek().is_some()
        && runs
            .read_record(&mut record)
            .map_err(|e| csv_error(&path, e))?
    {
        if next.peek() == Some(&&k) {
            out.runs
                .insert(k, record.iter().map(str::to_owned).collect());
            next.next();
        }
        k += 1;
    }
    let (mut failures, path) = read(FAILURES_CSV)?;
    while failures
        .read_record(&mut record)
        .map_err(|e| csv_error(&path, e))?
    {
        if out.failures.len() < messages {
            let f = |i: usize| record.get(i).unwrap_or("").to_owned();
            out.failures.push((f(0), f(1), f(2)));
        }
        out.failure_count += 1;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_are_shown_by_their_file_name() {
        assert_eq!(short_value("/a/b/warehouse.csv"), "b/warehouse.csv");
        assert_eq!(short_value("/warehouse.csv"), "warehouse.csv");
        assert_eq!(short_value("lemniscate"), "lemniscate");
    }

    #[test]
    fn file_safe_names() {
        assert_eq!(file_safe("pid"), "pid");
        assert_eq!(file_safe("tuned pid"), "tuned_pid");
        assert_eq!(file_safe(".x"), "x");
        assert_eq!(file_safe(""), "controller");
        assert_eq!(file_safe("."), "controller");
    }
}
