//! The study file (docs/studies.md §1): `[study]`, `[grid]` and `[random]`.
//!
//! ```toml
//! [study]
//! name = "mass-robustness"       # default: the file's stem
//! seed = 7                       # master seed, an integer ≥ 0; default 0
//! replicates = 100               # ≥ 1; default 1
//! rank_by = "iae"                # a metric key (a path metric in a tracker study); default "iae"
//! timeseries = "none"            # none | representative | all; default representative
//! base = "base.toml"             # a scenario file, relative to the study file; optional
//! dir = "data"                  # what relative paths start from; default: the file's directory
//!
//! [grid]                         # every combination is a cell; the last key varies fastest
//! trajectory = ["line", "lemniscate"]
//! controller = ["pid", "fuzzy-fopidf", "mine.toml"]   # a kind, or a file with [controller]
//! # trajectory = ["line", "path.csv"]                # a kind, or a waypoint file (t,x,y)
//! "controller.torque_limit" = [3.0, 10.0]
//!
//! [random]                       # drawn once per replicate, the same in every cell
//! "disturbances.mismatch.mass" = { dist = "uniform", low = 0.9, high = 1.1 }
//! "robot.initial.y" = { dist = "normal", mean = 0.0, sd = 0.02 }
//! "robot.slip_stiffness" = { dist = "loguniform", low = 250.0, high = 1000.0 }
//! "trajectory.v0" = { dist = "choice", values = [0.3, 0.5] }
//! ```
//!
//! The keys of `[grid]` and `[random]` keep the order of the file (it fixes the run order and
//! the columns); a dotted key may be quoted (`"robot.mass"`) or not (`robot.mass`), but not
//! both: one key written twice is an error naming both spellings. The grid's size is counted
//! from its lists' lengths before anything is built ([`MAX_CELLS`], [`MAX_RUNS`]). Every
//! mistake is an error naming the key and the value; that a grid or random key is a scenario
//! key with a value of the right type is checked against the scenario itself when the
//! study's runs are planned ([`crate::plan::Plan`]).

use std::path::{Path, PathBuf};

use fractrack_sim::scenario::toml_text;

use crate::distribution::Distribution;
use crate::error::{FileError, StudyError};
use fractrack_results::metric::{self, Metric};
use fractrack_results::name::check_component;
pub use fractrack_results::study::{
    CONTROLLER_AXIS, TRAJECTORY_AXIS, Timeseries, is_controller_file,
};
use fractrack_results::study_metric;

/// The most grid cells a study may have (the product of the `[grid]` lists' lengths, the
/// `trajectory` and `controller` axes included): every cell's scenario is built and kept
/// before the first run (about 10 KB of memory each, measured on a one-key grid over a small
/// base: 100 000 cells are about 1 GB), so the count is checked first, from the lengths
/// alone. It bounds each grid list's length too.
pub const MAX_CELLS: u64 = 100_000;

/// The most runs a study may have (cells × `[study] replicates`); it bounds `replicates`
/// too. Runs are made one at a time, so this bounds the run numbers and the tables, not the
/// memory.
pub const MAX_RUNS: u64 = 1_000_000_000;

/// One `[grid]` key with its values, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct GridKey {
    /// the dotted scenario key, or an axis (`trajectory`, `controller`)
    pub key: String,
    /// its values (non-empty, distinct), as the study file wrote them (a file path relative
    /// to [`StudyFile::dir`] as written; [`StudyFile::resolve`] gives the path the runs use)
    pub values: Vec<toml::Value>,
}

/// One `[random]` key with its distribution, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct RandomKey {
    /// the dotted scenario key
    pub key: String,
    /// how it is drawn
    pub dist: Distribution,
}

/// A parsed and checked study file, every default filled in.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyFile {
    /// the file (absolute)
    pub path: PathBuf,
    /// the directory (absolute) that relative paths are resolved against: `[study] dir`
    /// (itself relative to the file), else the file's directory. A path under it is kept, and
    /// shown in the tables, relative to it — as the study file wrote it; `study.toml` writes
    /// `dir` and every path absolute.
    pub dir: PathBuf,
    /// `[study] name`
    pub name: String,
    /// `[study] seed`
    pub seed: u64,
    /// `[study] replicates`
    pub replicates: u64,
    /// `[study] rank_by`
    pub rank_by: Metric,
    /// `[study] timeseries`
    pub timeseries: Timeseries,
    /// `[study] base`, absolute
    pub base: Option<PathBuf>,
    /// `[grid]` in file order
    pub grid: Vec<GridKey>,
    /// `[random]` in file order
    pub random: Vec<RandomKey>,
}

/// A key in file order: where it starts, its dotted name, its spelling in the file (`a.b`,
/// `"a.b"`, …: one dotted name may be written several ways), its value.
type Leaf = (usize, String, String, toml::Value);

impl StudyFile {
    /// Reads and checks a study file; `metric_keys` are the keys `rank_by` may name.
    pub fn from_file(path: &Path) -> Result<Self, StudyError> {
        // bounded: a file without line ends (`/dev/zero`) is refused naming the line
        let text = fractrack_results::limits::read_text(path).map_err(|source| {
            StudyError::from(FileError::Read {
                path: path.to_owned(),
                source,
            })
        })?;
        Self::parse(&text, path)
    }

    /// Checks the text of a study file; `path` names it in errors, gives the default name
    /// (its stem) and the directory relative paths start from.
    pub fn parse(text: &str, path: &Path) -> Result<Self, StudyError> {
        let path = std::path::absolute(path).unwrap_or_else(|_| path.to_owned());
        let origin = fractrack_results::escape::shown(&path);
        let dir = path.parent().unwrap_or(Path::new("/")).to_owned();
        let doc = toml_edit::ImDocument::parse(text).map_err(|e| {
            StudyError::from(FileError::Toml {
                origin: origin.clone(),
                message: e.to_string().trim_end().to_owned(),
            })
        })?;
        let key_err = |key: String, value: &dyn std::fmt::Display, message: String| {
            StudyError::from(FileError::Key {
                origin: origin.clone(),
                key,
                value: value.to_string(),
                message,
            })
        };
        let key_err = |key: String, value: &toml::Value, message: String| {
            key_err(key, &toml_text(value), message)
        };
        for (k, item) in doc.iter() {
            if !matches!(k, "study" | "grid" | "random") {
                let v = item_value(item).unwrap_or(toml::Value::String(String::new()));
                return Err(key_err(
                    k.to_owned(),
                    &v,
                    "unknown section (expected [study], [grid], [random])".to_owned(),
                ));
            }
        }
        let section = |name: &str| -> Result<Option<&toml_edit::Table>, StudyError> {
            match doc.get(name) {
                None => Ok(None),
                Some(toml_edit::Item::Table(t)) => Ok(Some(t)),
                Some(other) => {
                    let v = item_value(other).unwrap_or(toml::Value::String(String::new()));
                    Err(key_err(name.to_owned(), &v, "must be a table".to_owned()))
                }
            }
        };

        // [study]
        let mut study = StudyFile {
            name: path
                .file_stem()
                .map_or_else(|| "study".to_owned(), |s| s.to_string_lossy().into_owned()),
            path: path.clone(),
            dir: dir.clone(),
            seed: 0,
            replicates: 1,
            rank_by: metric::IAE,
            timeseries: Timeseries::Representative,
            base: None,
            grid: Vec::new(),
            random: Vec::new(),
        };
        if let Some(t) = section("study")? {
            study_keys(&mut study, t, &key_err)?;
        }
        if let Err(problem) = check_component(&study.name) {
            // the default, the file's stem, is held to the same rule as a name given
            return Err(key_err(
                "[study] name".to_owned(),
                &toml::Value::String(study.name.clone()),
                format!("(the file's stem, the default) {problem}"),
            ));
        }
        if let Some(t) = section("grid")? {
            grid_keys(&mut study, t, &key_err)?;
        }
        study.check_size()?;
        if let Some(t) = section("random")? {
            random_keys(&mut study, t, &key_err)?;
        }
        Ok(study)
    }

    /// Checks the study's size from the grid lists' lengths and `replicates`, with checked
    /// arithmetic and before any cell is built: at most [`MAX_CELLS`] cells and [`MAX_RUNS`]
    /// runs; the error names every grid key with its length, and the count.
    pub fn check_size(&self) -> Result<(), StudyError> {
        let origin = fractrack_results::escape::shown(&self.path);
        let count =
            |n: Option<u64>| n.map_or_else(|| format!("more than {}", u64::MAX), |n| n.to_string());
        let cells = self.grid.iter().try_fold(1u64, |n, g| {
            n.checked_mul(u64::try_from(g.values.len()).ok()?)
        });
        if cells.is_none_or(|n| n > MAX_CELLS) {
            let axes = self
                .grid
                .iter()
                .map(|g| format!("{} ({} values)", g.key, g.values.len()))
                .collect::<Vec<_>>()
                .join(" × ");
            return Err(StudyError::TooManyCells {
                origin,
                axes,
                count: count(cells),
                limit: MAX_CELLS,
            });
        }
        let cells = cells.unwrap_or(u64::MAX);
        let runs = cells.checked_mul(self.replicates);
        if runs.is_none_or(|n| n > MAX_RUNS) {
            return Err(StudyError::TooManyRuns {
                origin,
                cells,
                replicates: self.replicates,
                count: count(runs),
                limit: MAX_RUNS,
            });
        }
        Ok(())
    }

    /// The number of grid cells (the product of the grid lists' lengths; 1 without a grid;
    /// saturating, though a checked study has at most [`MAX_CELLS`]).
    pub fn cells(&self) -> u64 {
        self.grid
            .iter()
            .try_fold(1u64, |n, g| n.checked_mul(g.values.len() as u64))
            .unwrap_or(u64::MAX)
    }

    /// The number of runs, `cells × replicates`.
    pub fn runs(&self) -> u64 {
        self.cells().saturating_mul(self.replicates)
    }

    /// Index of a grid key, if the grid has it.
    pub fn grid_index(&self, key: &str) -> Option<usize> {
        self.grid.iter().position(|g| g.key == key)
    }

    /// The study with every default filled in, `dir` and every path absolute, as TOML (the
    /// `study.toml` a study writes; it parses back to an equal [`StudyFile`]).
    pub fn filled_toml(&self) -> String {
        self.toml(true)
    }

    /// The study with every default filled in and every path as the study file wrote it
    /// (relative to [`StudyFile::dir`]), without `dir`: what makes two studies the same study
    /// wherever they were written ([`StudyFile::same_study`]).
    pub fn portable_toml(&self) -> String {
        self.toml(false)
    }

    /// Whether `text` (a `study.toml`, read from `path`) is this study, written in this
    /// directory or another: the same [`StudyFile::portable_toml`]. `--resume` and `study
    /// merge` accept only the same study.
    pub fn same_study(&self, text: &str, path: &Path) -> bool {
        StudyFile::parse(text, path)
            .is_ok_and(|other| other.portable_toml() == self.portable_toml())
    }

    /// A grid or random value of `key` as the runs use it: a file path absolute (against
    /// [`StudyFile::dir`]), any other value as it is.
    pub fn resolve(&self, key: &str, value: &toml::Value) -> toml::Value {
        if let (CONTROLLER_AXIS, Some(t)) = (key, value.as_table()) {
            return crate::combined::map_paths(t, |p| absolute(&self.dir, p).display().to_string());
        }
        match value.as_str() {
            Some(s) if is_path_value(key, s) => {
                toml::Value::String(absolute(&self.dir, s).display().to_string())
            }
            _ => value.clone(),
        }
    }

    fn toml(&self, absolute_paths: bool) -> String {
        let q = |s: &str| toml::Value::String(s.to_owned()).to_string();
        let value = |key: &str, v: &toml::Value| {
            if absolute_paths {
                self.resolve(key, v)
            } else {
                v.clone()
            }
        };
        let mut out = String::from("[study]\n");
        out += &format!("name = {}\n", q(&self.name));
        out += &format!("seed = {}\n", self.seed);
        out += &format!("replicates = {}\n", self.replicates);
        out += &format!("rank_by = {}\n", q(self.rank_by.key));
        out += &format!("timeseries = {}\n", q(self.timeseries.as_str()));
        if let Some(b) = &self.base {
            let b = b.display().to_string();
            let b = if absolute_paths {
                b
            } else {
                written_path(&self.dir, &b)
            };
            out += &format!("base = {}\n", q(&b));
        }
        if absolute_paths {
            out += &format!("dir = {}\n", q(&self.dir.display().to_string()));
        }
        if !self.grid.is_empty() {
            out += "\n[grid]\n";
            for g in &self.grid {
                let values = g.values.iter().map(|v| value(&g.key, v)).collect();
                out += &format!(
                    "{} = {}\n",
                    key_text(&g.key),
                    toml_text(&toml::Value::Array(values))
                );
            }
        }
        if !self.random.is_empty() {
            out += "\n[random]\n";
            for r in &self.random {
                let dist = match &r.dist {
                    Distribution::Choice { values } => Distribution::Choice {
                        values: values.iter().map(|v| value(&r.key, v)).collect(),
                    },
                    other => other.clone(),
                };
                out += &format!("{} = {}\n", key_text(&r.key), distribution_toml(&dist));
            }
        }
        out
    }
}

/// A grid or random key as `study.toml` writes it: one quoted key, `"robot.mass"` (so that its
/// dots stay inside the key), on one line whatever the key holds
/// ([`fractrack_results::escape::toml_one_line`]).
fn key_text(key: &str) -> String {
    fractrack_results::escape::toml_one_line(key)
}

/// Whether `value` of the grid or random key `key` is a file path: a `controller` axis value
/// ending in `.toml`, a `trajectory` axis value ending in `.csv`, or a value of a scenario
/// key that holds a path ([`fractrack_sim::scenario::is_path`]: `trajectory.file`,
/// `controller.fis`).
pub fn is_path_value(key: &str, value: &str) -> bool {
    match key {
        CONTROLLER_AXIS => is_controller_file(value),
        TRAJECTORY_AXIS => is_waypoint_file(value),
        _ => fractrack_sim::scenario::is_path(key, value),
    }
}

/// A path value as the study keeps and shows it: relative to `dir` when it lies under `dir`
/// (`study.toml`'s absolute paths read back as the study file wrote them), else as it is.
fn written_path(dir: &Path, p: &str) -> String {
    match Path::new(p).strip_prefix(dir) {
        Ok(rest) if Path::new(p).is_absolute() && !rest.as_os_str().is_empty() => {
            rest.display().to_string()
        }
        _ => p.to_owned(),
    }
}

/// A grid or random value of `key` as the study keeps it ([`written_path`] for a path).
fn written(dir: &Path, key: &str, value: &toml::Value) -> toml::Value {
    if let (CONTROLLER_AXIS, Some(t)) = (key, value.as_table()) {
        return crate::combined::map_paths(t, |p| written_path(dir, p));
    }
    match value.as_str() {
        Some(s) if is_path_value(key, s) => toml::Value::String(written_path(dir, s)),
        _ => value.clone(),
    }
}

/// Whether a `trajectory` value names a waypoint file (`*.csv`, `t,x,y` rows: the trajectory
/// `{ kind = "waypoints", file = … }`) rather than a kind.
pub fn is_waypoint_file(value: &str) -> bool {
    value.ends_with(".csv")
}

fn absolute(dir: &Path, p: &str) -> PathBuf {
    let joined = dir.join(p);
    std::path::absolute(&joined).unwrap_or(joined)
}

/// The leaves of a table in file order, dotted names flattened; `stop` marks a table that is
/// itself a leaf (a `[random]` distribution).
fn collect_leaves(
    t: &toml_edit::Table,
    prefix: (&str, &str),
    stop: &dyn Fn(&toml::Table) -> bool,
    out: &mut Vec<Leaf>,
) {
    let start = out.len();
    for (k, item) in t.iter() {
        let written = t
            .key(k)
            .map_or_else(|| k.to_owned(), |key| key.display_repr().trim().to_owned());
        let (name, spelling) = if prefix.0.is_empty() {
            (k.to_owned(), written)
        } else {
            (
                format!("{}.{k}", prefix.0),
                format!("{}.{written}", prefix.1),
            )
        };
        let pos = item_span(t, k, item);
        let Some(v) = item_value(item) else { continue };
        let here = (name.as_str(), spelling.as_str());
        match &v {
            toml::Value::Table(inner) if !stop(inner) => match item {
                toml_edit::Item::Table(sub) => collect_leaves(sub, here, stop, out),
                toml_edit::Item::Value(toml_edit::Value::InlineTable(sub)) => {
                    let sub = sub.clone().into_table();
                    collect_leaves(&sub, here, stop, out)
                }
                _ => out.push((pos, name, spelling, v)),
            },
            _ => out.push((pos, name, spelling, v)),
        }
    }
    out[start..].sort_by_key(|l| l.0);
}

/// Where an entry starts in the file (its key, else its value); `usize::MAX` if unknown.
fn item_span(t: &toml_edit::Table, k: &str, item: &toml_edit::Item) -> usize {
    t.get_key_value(k)
        .and_then(|(key, _)| key.span())
        .or_else(|| item.span())
        .map_or(usize::MAX, |s| s.start)
}

/// The value of an item as a plain [`toml::Value`].
fn item_value(item: &toml_edit::Item) -> Option<toml::Value> {
    match item {
        toml_edit::Item::None => None,
        toml_edit::Item::Value(v) => Some(plain(v)),
        toml_edit::Item::Table(t) => Some(toml::Value::Table(
            t.iter()
                .filter_map(|(k, i)| Some((k.to_owned(), item_value(i)?)))
                .collect(),
        )),
        toml_edit::Item::ArrayOfTables(a) => Some(toml::Value::Array(
            a.iter()
                .filter_map(|t| item_value(&toml_edit::Item::Table(t.clone())))
                .collect(),
        )),
    }
}

fn plain(v: &toml_edit::Value) -> toml::Value {
    use toml_edit::Value as V;
    match v {
        V::String(s) => toml::Value::String(s.value().clone()),
        V::Integer(i) => toml::Value::Integer(*i.value()),
        V::Float(f) => toml::Value::Float(*f.value()),
        V::Boolean(b) => toml::Value::Boolean(*b.value()),
        V::Datetime(d) => toml::Value::Datetime(*d.value()),
        V::Array(a) => toml::Value::Array(a.iter().map(plain).collect()),
        V::InlineTable(t) => {
            toml::Value::Table(t.iter().map(|(k, v)| (k.to_owned(), plain(v))).collect())
        }
    }
}

/// A distribution as the inline TOML table of the study file.
pub(crate) fn distribution_toml(d: &Distribution) -> String {
    let f = |x: f64| toml_text(&toml::Value::Float(x));
    match d {
        Distribution::Uniform { low, high } => {
            format!(
                "{{ dist = \"uniform\", low = {}, high = {} }}",
                f(*low),
                f(*high)
            )
        }
        Distribution::LogUniform { low, high } => {
            format!(
                "{{ dist = \"loguniform\", low = {}, high = {} }}",
                f(*low),
                f(*high)
            )
        }
        Distribution::Normal { mean, sd } => {
            format!(
                "{{ dist = \"normal\", mean = {}, sd = {} }}",
                f(*mean),
                f(*sd)
            )
        }
        Distribution::Choice { values } => format!(
            "{{ dist = \"choice\", values = {} }}",
            toml_text(&toml::Value::Array(values.clone()))
        ),
    }
}

/// The error of a key and its value, in a study file's words.
type KeyErr<'a> = dyn Fn(String, &toml::Value, String) -> StudyError + 'a;

/// `[study]`: name, seed, replicates, rank_by, timeseries, base, dir.
fn study_keys(
    study: &mut StudyFile,
    t: &toml_edit::Table,
    key_err: &KeyErr<'_>,
) -> Result<(), StudyError> {
    let mut base = None;
    let dir = study.dir.clone();
    for (k, item) in t.iter() {
        let key = format!("[study] {k}");
        let Some(v) = item_value(item) else { continue };
        let bad = |m: &str| key_err(key.clone(), &v, m.to_owned());
        match k {
            "name" => match v.as_str().map(|s| (s, check_component(s))) {
                Some((s, Ok(()))) => study.name = s.to_owned(),
                Some((_, Err(problem))) => return Err(bad(&problem.to_string())),
                None => return Err(bad("must be a non-empty string")),
            },
            "seed" => match v.as_integer() {
                Some(s) if s >= 0 => study.seed = s as u64,
                _ => return Err(bad("must be an integer ≥ 0")),
            },
            "replicates" => match v.as_integer().and_then(|r| u64::try_from(r).ok()) {
                Some(r) if (1..=MAX_RUNS).contains(&r) => study.replicates = r,
                _ => {
                    return Err(bad(&format!(
                        "must be an integer from 1 to {MAX_RUNS} (the most runs a study may have)"
                    )));
                }
            },
            "rank_by" => match v.as_str().and_then(study_metric::rank_metric) {
                Some(m) => study.rank_by = *m,
                None => {
                    return Err(bad(&format!(
                        "must be a metric key (one of {}; the path metrics only in a study \
                         of tracker runs; success is a rate, not a rank key)",
                        study_metric::rank_keys()
                    )));
                }
            },
            "timeseries" => {
                study.timeseries = match v.as_str() {
                    Some("none") => Timeseries::None,
                    Some("representative") => Timeseries::Representative,
                    Some("all") => Timeseries::All,
                    _ => {
                        return Err(bad("must be \"none\", \"representative\" or \"all\""));
                    }
                }
            }
            "base" => match v.as_str() {
                Some(s) if !s.is_empty() => base = Some(s.to_owned()),
                _ => return Err(bad("must be a path to a scenario file")),
            },
            "dir" => match v.as_str() {
                Some(s) if !s.is_empty() => study.dir = absolute(&dir, s),
                _ => return Err(bad("must be a path to a directory")),
            },
            _ => {
                return Err(bad(
                    "unknown key (expected name, seed, replicates, rank_by, timeseries, \
                         base, dir)",
                ));
            }
        }
    }
    let dir = study.dir.clone();
    study.base = base.map(|b| absolute(&dir, &b));
    Ok(())
}

/// `[grid]`: each key a non-empty list of distinct values; the axes' values strings.
fn grid_keys(
    study: &mut StudyFile,
    t: &toml_edit::Table,
    key_err: &KeyErr<'_>,
) -> Result<(), StudyError> {
    let dir = study.dir.clone();
    let mut leaves = Vec::new();
    collect_leaves(t, ("", ""), &|_| false, &mut leaves);
    let mut spellings: Vec<String> = Vec::new();
    for (_, key, spelling, v) in leaves {
        let k = format!("[grid] {key}");
        let bad = |m: &str| key_err(k.clone(), &v, m.to_owned());
        if let Some(i) = study.grid.iter().position(|g| g.key == key) {
            return Err(bad(&same_key(&spellings[i], &spelling, &key)));
        }
        let toml::Value::Array(values) = &v else {
            return Err(bad("must be a list of values"));
        };
        if values.is_empty() {
            return Err(bad("is an empty list: give at least one value"));
        }
        let values = values.clone();
        // distinct, in linear time (a list may be long): by the value's TOML text, with
        // -0.0 the same value as 0.0 (as `==` has it)
        let mut seen = std::collections::HashSet::with_capacity(values.len());
        for x in &values {
            let text = match x {
                toml::Value::Float(f) if *f == 0.0 => toml_text(&toml::Value::Float(0.0)),
                other => toml_text(other),
            };
            if !seen.insert(text) {
                return Err(bad(&format!("lists {} twice", toml_text(x))));
            }
        }
        if key == TRAJECTORY_AXIS || key == CONTROLLER_AXIS {
            for x in &values {
                // a combined entry: a tracker over an inner loop (crate::combined)
                if let (CONTROLLER_AXIS, Some(t)) = (key.as_str(), x.as_table()) {
                    crate::combined::check_entry(t)
                        .map_err(|m| bad(&format!("{}: {m}", toml_text(x))))?;
                    continue;
                }
                if x.as_str().is_none() {
                    return Err(bad(&format!(
                        "{}: a {key} value is a string (a kind{})",
                        toml_text(x),
                        if key == CONTROLLER_AXIS {
                            " or a path to a TOML file, or a combined entry { tracker, controller }"
                        } else {
                            " or a path to a waypoint CSV file"
                        }
                    )));
                }
            }
        }
        let values = values.iter().map(|x| written(&dir, &key, x)).collect();
        study.grid.push(GridKey { key, values });
        spellings.push(spelling);
    }
    Ok(())
}

/// The message of a key given twice: TOML's dotted `a.b`, quoted `"a.b"`, `[grid.a] b` and
/// `a = { b = … }` all name the scenario key `a.b`, so they are one key of the study.
fn same_key(first: &str, second: &str, key: &str) -> String {
    format!(
        "{second} and {first} are the same key (the scenario key {key}, however the dots are \
         written): give it once"
    )
}

/// `[random]`: each key a distribution, none an axis or a `[grid]` key.
fn random_keys(
    study: &mut StudyFile,
    t: &toml_edit::Table,
    key_err: &KeyErr<'_>,
) -> Result<(), StudyError> {
    let dir = study.dir.clone();
    let mut leaves = Vec::new();
    let is_dist = |t: &toml::Table| t.contains_key("dist");
    collect_leaves(t, ("", ""), &is_dist, &mut leaves);
    let mut spellings: Vec<String> = Vec::new();
    for (_, key, spelling, v) in leaves {
        let k = format!("[random] {key}");
        if let Some(i) = study.random.iter().position(|r| r.key == key) {
            return Err(key_err(k, &v, same_key(&spellings[i], &spelling, &key)));
        }
        if key == TRAJECTORY_AXIS || key == CONTROLLER_AXIS {
            return Err(key_err(
                k,
                &v,
                format!("`{key}` is an axis of [grid], not a random key"),
            ));
        }
        if study.grid.iter().any(|g| g.key == key) {
            return Err(key_err(k, &v, "is also a [grid] key".to_owned()));
        }
        let parsed = Distribution::from_toml(&v).and_then(|d| d.check_finite().map(|()| d));
        let dist = match parsed.map_err(|m| key_err(k.clone(), &v, m))? {
            Distribution::Choice { values } => Distribution::Choice {
                values: values.iter().map(|x| written(&dir, &key, x)).collect(),
            },
            other => other,
        };
        study.random.push(RandomKey { key, dist });
        spellings.push(spelling);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<StudyFile, StudyError> {
        StudyFile::parse(text, Path::new("/tmp/studies/s.toml"))
    }

    fn err(text: &str) -> String {
        parse(text).unwrap_err().to_string()
    }

    #[test]
    fn defaults_and_order() {
        let s = parse(
            "[grid]\ntrajectory = [\"line\"]\n\"controller.torque_limit\" = [3.0, 10.0]\n\
             controller = [\"pid\", \"c/mine.toml\"]\n\
             [random]\nrobot.mass = { dist = \"uniform\", low = 0.9, high = 1.1 }\n\
             \"robot.initial.y\" = { dist = \"normal\", mean = 0, sd = 0.02 }\n",
        )
        .unwrap();
        assert_eq!((s.name.as_str(), s.seed, s.replicates), ("s", 0, 1));
        assert_eq!(s.rank_by, metric::IAE);
        assert_eq!(s.timeseries, Timeseries::Representative);
        let keys: Vec<&str> = s.grid.iter().map(|g| g.key.as_str()).collect();
        assert_eq!(
            keys,
            ["trajectory", "controller.torque_limit", "controller"]
        );
        // kept as written; resolved against the study file's directory for the runs
        assert_eq!(
            s.grid[2].values[1],
            toml::Value::String("c/mine.toml".to_owned())
        );
        assert_eq!(
            s.resolve("controller", &s.grid[2].values[1]),
            toml::Value::String("/tmp/studies/c/mine.toml".to_owned())
        );
        assert!(s.filled_toml().contains("\"/tmp/studies/c/mine.toml\""));
        assert!(s.filled_toml().contains("dir = \"/tmp/studies\""));
        let keys: Vec<&str> = s.random.iter().map(|g| g.key.as_str()).collect();
        assert_eq!(keys, ["robot.mass", "robot.initial.y"]);
        assert_eq!(s.cells(), 4);
        // the filled-in study parses back to the same study
        let again = parse(&s.filled_toml()).unwrap();
        assert_eq!(again, s);
    }

    #[test]
    fn file_values_are_kept_as_written_and_resolved_for_the_runs() {
        let s = parse(
            "[study]\ndir = \"data\"\n[grid]\ntrajectory = [\"wp/a.csv\", \"line\"]\n\
             controller = [\"fuzzy-pid\"]\n\
             [random]\n\"controller.fis\" = { dist = \"choice\", values = [\"a.fll\", \
             \"builtin:fuzzy-fopidf\", \"/elsewhere/b.fll\"] }\n",
        )
        .unwrap();
        assert_eq!(s.dir, Path::new("/tmp/studies/data"));
        assert_eq!(s.grid[0].values[0], toml::Value::String("wp/a.csv".into()));
        let Distribution::Choice { values } = &s.random[0].dist else {
            panic!("{:?}", s.random[0].dist)
        };
        let resolved: Vec<toml::Value> = values
            .iter()
            .map(|v| s.resolve("controller.fis", v))
            .collect();
        assert_eq!(
            resolved,
            [
                "/tmp/studies/data/a.fll",
                "builtin:fuzzy-fopidf",
                "/elsewhere/b.fll"
            ]
            .map(|p| toml::Value::String(p.into()))
        );
        assert_eq!(
            s.resolve("trajectory", &s.grid[0].values[0]),
            toml::Value::String("/tmp/studies/data/wp/a.csv".into())
        );
        // study.toml: absolute, and back as written, wherever it is read from
        let filled = s.filled_toml();
        assert!(filled.contains("\"/tmp/studies/data/a.fll\""), "{filled}");
        let elsewhere = StudyFile::parse(&filled, Path::new("/mnt/out/study.toml")).unwrap();
        assert_eq!(elsewhere.grid, s.grid);
        assert_eq!(elsewhere.random, s.random);
        assert!(s.same_study(&filled, Path::new("/mnt/out/study.toml")));
        // the same study written under another directory is the same study; another is not
        let moved = filled.replace("/tmp/studies", "/home/someone/work");
        assert!(s.same_study(&moved, Path::new("/x/study.toml")));
        let other = filled.replace("a.fll", "c.fll");
        assert!(!s.same_study(&other, Path::new("/x/study.toml")));
    }

    #[test]
    fn every_mistake_names_key_and_value() {
        let cases = [
            (
                "[study]\nseed = -1\n",
                "[study] seed = -1: must be an integer ≥ 0",
            ),
            (
                "[study]\nreplicates = 0\n",
                "[study] replicates = 0: must be an integer from 1 to 1000000000",
            ),
            (
                "[study]\nrank_by = \"iea\"\n",
                "[study] rank_by = \"iea\": must be a metric key (one of iae, ise, itae,",
            ),
            (
                "[study]\nrank_by = \"foo\"\n",
                "peak_torque, rms_cte, max_cte, time, final_xy_error, final_yaw_error, \
                 start_overshoot, goal_overshoot, goal_rotation_reversals; the path metrics",
            ),
            (
                "[study]\nrank_by = \"success\"\n",
                "success is a rate, not a rank key",
            ),
            (
                "[study]\ntimeseries = \"some\"\n",
                "[study] timeseries = \"some\"",
            ),
            (
                "[study]\nnmae = \"x\"\n",
                "[study] nmae = \"x\": unknown key",
            ),
            ("[grids]\nx = [1]\n", "grids = { x = [1] }: unknown section"),
            (
                "[grid]\n\"robot.mass\" = []\n",
                "[grid] robot.mass = []: is an empty list",
            ),
            (
                "[grid]\n\"robot.mass\" = 5.0\n",
                "[grid] robot.mass = 5.0: must be a list",
            ),
            (
                "[grid]\n\"robot.mass\" = [1.0, 1.0]\n",
                "[grid] robot.mass = [1.0, 1.0]: lists 1.0 twice",
            ),
            (
                "[grid]\n\"robot.mass\" = [0.0, 2.0, -0.0]\n",
                "[grid] robot.mass = [0.0, 2.0, -0.0]: lists -0.0 twice",
            ),
            (
                "[grid]\ncontroller = [3]\n",
                "[grid] controller = [3]: 3: a controller value is a string",
            ),
            (
                "[random]\n\"robot.mass\" = { dist = \"uniform\", low = 2.0, high = 1.0 }\n",
                "}: low = 2 ≥ high = 1: need low < high",
            ),
            (
                "[random]\n\"robot.mass\" = { dist = \"normal\", mean = 1.0, sd = -1.0 }\n",
                "sd = -1: must be ≥ 0",
            ),
            (
                "[random]\n\"robot.mass\" = { dist = \"gamma\" }\n",
                "[random] robot.mass = { dist = \"gamma\" }: unknown dist \"gamma\"",
            ),
            (
                "[random]\n\"robot.mass\" = { dist = \"loguniform\", low = 0.0, high = 1.0 }\n",
                "a loguniform needs 0 < low",
            ),
            (
                "[random]\n\"robot.mass\" = { dist = \"choice\", values = [] }\n",
                "values = []: must be a non-empty list",
            ),
            (
                "[random]\n\"robot.mass\" = { dist = \"uniform\", low = 0.0, hgh = 1.0 }\n",
                "unknown key `hgh`",
            ),
            (
                "[random]\n\"robot.mass\" = { dist = \"uniform\", low = 0.0 }\n",
                "missing `high`",
            ),
            (
                "[random]\n\"robot.mass\" = 3.0\n",
                "[random] robot.mass = 3.0: must be a table",
            ),
            (
                "[random]\ncontroller = { dist = \"choice\", values = [\"pid\"] }\n",
                "is an axis of [grid]",
            ),
            (
                "[grid]\n\"robot.mass\" = [1.0]\n[random]\n\"robot.mass\" = { dist = \"uniform\", low = 0.0, high = 1.0 }\n",
                "is also a [grid] key",
            ),
            ("[study\n", "invalid TOML"),
        ];
        for (text, want) in cases {
            let e = err(text);
            assert!(e.contains(want), "{text:?}\n  gave {e}\n  want …{want}…");
            assert!(e.starts_with("/tmp/studies/s.toml: "), "{e}");
        }
    }

    /// A grid of `axes` keys of `len` values each.
    fn big_grid(axes: usize, len: usize) -> String {
        let mut text = String::from("[grid]\n");
        for a in 0..axes {
            let values: Vec<String> = (0..len).map(|i| i.to_string()).collect();
            text += &format!("\"k{a}.x\" = [{}]\n", values.join(", "));
        }
        text
    }

    #[test]
    fn grids_are_counted_from_their_lengths_before_any_cell_is_built() {
        // 10¹⁸ cells: refused at once, naming every axis with its length and the count
        let e = err(&big_grid(6, 1000));
        assert!(
            e.contains(
                "[grid] has 1000000000000000000 cells (k0.x (1000 values) × k1.x (1000 values) \
                 × k2.x (1000 values) × k3.x (1000 values) × k4.x (1000 values) × k5.x (1000 \
                 values)), more than the 100000 a study may have"
            ),
            "{e}"
        );
        // 10²¹ cells do not fit in 64 bits: still the grid that is blamed, not `replicates`
        let e = err(&big_grid(7, 1000));
        assert!(
            e.contains("[grid] has more than 18446744073709551615 cells (k0.x (1000 values)"),
            "{e}"
        );
        assert!(!e.contains("replicates"), "{e}");
        // the limit itself is a study; one more cell is not
        assert_eq!(
            parse(&big_grid(1, MAX_CELLS as usize)).unwrap().cells(),
            MAX_CELLS
        );
        let e = err(&big_grid(1, MAX_CELLS as usize + 1));
        assert!(
            e.contains("[grid] has 100001 cells (k0.x (100001 values))"),
            "{e}"
        );
        // cells × replicates beyond the run limit names both and the count
        let text = format!("[study]\nreplicates = {MAX_RUNS}\n{}", big_grid(1, 2));
        let e = err(&text);
        assert!(
            e.contains(
                "2 cells × [study] replicates = 1000000000 is 2000000000 runs, more than the \
                 1000000000 a study may have"
            ),
            "{e}"
        );
        let e = err(&format!("[study]\nreplicates = {}\n", MAX_RUNS + 1));
        assert!(
            e.contains("[study] replicates = 1000000001: must be an integer from 1 to 1000000000"),
            "{e}"
        );
        assert_eq!(
            parse("[study]\nreplicates = 1000000000\n").unwrap().runs(),
            MAX_RUNS
        );
    }

    #[test]
    fn a_key_written_twice_with_other_dots_is_refused_naming_both_spellings() {
        for (text, want) in [
            (
                "[grid]\n\"robot.mass\" = [1.0]\nrobot.mass = [2.0]\n",
                "[grid] robot.mass = [2.0]: robot.mass and \"robot.mass\" are the same key (the \
                 scenario key robot.mass",
            ),
            (
                "[grid]\nrobot.mass = [1.0]\n\"robot.mass\" = [2.0]\n",
                "\"robot.mass\" and robot.mass are the same key",
            ),
            (
                "[grid]\n\"robot.mass\" = [1.0]\nrobot = { mass = [2.0] }\n",
                "robot.mass and \"robot.mass\" are the same key",
            ),
            (
                "[grid]\n\"robot.mass\" = [1.0]\n[grid.robot]\nmass = [2.0]\n",
                "robot.mass and \"robot.mass\" are the same key",
            ),
            (
                "[random]\n\"robot.mass\" = { dist = \"uniform\", low = 1.0, high = 2.0 }\n\
                 robot.mass = { dist = \"uniform\", low = 3.0, high = 4.0 }\n",
                "[random] robot.mass = { dist = \"uniform\", low = 3.0, high = 4.0 }: robot.mass \
                 and \"robot.mass\" are the same key",
            ),
            (
                "[grid]\nrobot.mass = [1.0]\n[random]\n\"robot.mass\" = { dist = \"uniform\", \
                 low = 3.0, high = 4.0 }\n",
                "is also a [grid] key",
            ),
        ] {
            let e = err(text);
            assert!(e.contains(want), "{text:?}\n  gave {e}\n  want …{want}…");
        }
        // one spelling per key: the written study.toml reads back as the same study
        let s = parse(
            "[grid]\nrobot.mass = [1.0, 2.0]\n\"controller.torque_limit\" = [3.0]\n\
             [random]\nrobot.initial.y = { dist = \"normal\", mean = 0.0, sd = 0.1 }\n",
        )
        .unwrap();
        let again = parse(&s.filled_toml()).unwrap();
        assert_eq!(again, s);
        assert!(s.same_study(&s.filled_toml(), Path::new("/tmp/studies/study.toml")));
    }

    #[test]
    fn a_distribution_whose_draws_cannot_be_finite_is_refused() {
        for (dist, want) in [
            (
                "{ dist = \"uniform\", low = -1.7e308, high = 1.7e308 }",
                "high − low overflows: the draws low + (high − low)·u would be",
            ),
            (
                "{ dist = \"normal\", mean = 0.0, sd = 1e308 }",
                "mean ± 8.6·sd overflows",
            ),
        ] {
            let e = err(&format!("[random]\n\"robot.mass\" = {dist}\n"));
            assert!(e.contains("[random] robot.mass = {"), "{e}");
            assert!(e.contains(want), "{dist}: {e}");
        }
        // a loguniform's draws stay within [low, high], however wide
        let wide = "{ dist = \"loguniform\", low = 5e-324, high = 1.7976931348623157e308 }";
        assert!(parse(&format!("[random]\n\"robot.mass\" = {wide}\n")).is_ok());
    }

    #[test]
    fn study_toml_reads_back_whatever_a_key_holds() {
        // found by fuzz/study_read: a quoted key with a line end was written as a multi-line
        // string, which TOML does not take as a key
        let crash = "# A gries = \"all\"\n\n[grid]\ntrajectory = [\"lemniscate\"]\n\
                     \"cont,r@ol\\\\\\rep\\b\\n ler.tlimit\" = [2.0, 5.0]\n";
        let s = parse(crash).unwrap();
        let filled = s.filled_toml();
        let again = parse(&filled).unwrap_or_else(|e| panic!("{e}\n{filled}"));
        assert_eq!(again, s);
        for key in [
            "a\u{7f}b",
            "tab\there",
            "quote\"d",
            "back\\slash",
            "é.ü",
            "\u{1b}[0m",
        ] {
            let text = format!("[grid]\n{} = [1]\n", key_text(key));
            let s = parse(&text).unwrap_or_else(|e| panic!("{key:?}: {e}"));
            assert_eq!(s.grid[0].key, key);
            assert_eq!(parse(&s.filled_toml()).unwrap(), s, "{key:?}");
        }
        assert_eq!(key_text("robot.mass"), "\"robot.mass\"");
    }

    #[test]
    fn choice_keeps_any_values() {
        let s = parse("[random]\n\"simulation.integrator.kind\" = { dist = \"choice\", values = [\"rk4\", \"dopri5\"] }\n").unwrap();
        assert_eq!(
            s.random[0].dist,
            Distribution::Choice {
                values: vec![
                    toml::Value::String("rk4".into()),
                    toml::Value::String("dopri5".into())
                ]
            }
        );
    }

    #[test]
    fn a_name_that_would_leave_its_directory_is_refused() {
        let at = Path::new("/tmp/s.toml");
        for (name, why) in [
            ("x/../../elsewhere", "path separator"),
            ("..", "relative directory"),
            ("/etc", "path separator"),
            ("a\\\\b", "path separator"),
            ("a\\u001b[31m", "control character"),
            ("a\\nb", "control character"),
        ] {
            let text = format!("[study]\nname = \"{name}\"\n");
            let e = StudyFile::parse(&text, at).unwrap_err().to_string();
            assert!(e.contains("[study] name = ") && e.contains(why), "{e}");
            assert!(
                !e.chars().any(|c| c.is_control()),
                "raw control character in {e:?}"
            );
        }
        let long = "x".repeat(101);
        let e = StudyFile::parse(&format!("[study]\nname = \"{long}\"\n"), at)
            .unwrap_err()
            .to_string();
        assert!(e.contains("101 bytes"), "{e}");
        assert_eq!(
            StudyFile::parse("[study]\nname = \"ok.name-1\"\n", at)
                .unwrap()
                .name,
            "ok.name-1"
        );
        // the default, the file's stem, is held to the same rule
        let e = StudyFile::parse("", &Path::new("/tmp").join(format!("{long}.toml")))
            .unwrap_err()
            .to_string();
        assert!(e.contains("[study] name") && e.contains("stem"), "{e}");
    }
}
