//! The runs of a study (docs/studies.md §1): every cell's scenario built and checked before
//! any run starts, then each run's concrete scenario on demand.
//!
//! - **Cells.** The grid's keys vary in file order with the last key fastest; cell `c` has,
//!   for key `j`, the value `⌊c / Π_{i>j} len_i⌋ mod len_j`. A cell's scenario is the base
//!   scenario (its filled-in TOML; without a base, nothing) with, in this order: the
//!   `trajectory` axis (the whole `[trajectory]` table becomes `{ kind = … }`, or `{ kind =
//!   "waypoints", file = … }` for a `*.csv` value, with that kind's
//!   defaults, and `simulation.duration` and `robot.initial` go back to the trajectory's
//!   defaults), the `controller` axis (the whole `[controller]` table becomes `{ kind = … }`
//!   or the `[controller]` table of the named file), then every other grid key.
//! - **Checks.** Each cell's scenario is parsed after each key is applied (so that a key that
//!   is not a scenario key, or a value of the wrong type, is blamed on that key) and built once
//!   complete (a value that cannot be built, like a negative mass, names the cell); each
//!   `[random]` key is parsed into every cell with each value it can take in kind (`low` of a
//!   uniform or loguniform, `mean` of a normal, every value of a choice). All of it before the
//!   first run: a plan that exists has only runs whose failures come from their draws.
//! - **Runs.** Run `k` is replicate `r = k mod R` of cell `⌊k / R⌋` (`R` replicates, the
//!   replicate fastest). Its seed is `s_r = mix(seed + r)` ([`replicate_seed`]); its draws come
//!   from [`SplitMix64`] started at `s_r`, one key after the other in file order, and are set
//!   after the grid keys; its `disturbances.seed` is `s_r` unless the base file or a grid or
//!   random key sets it. Nothing of a run depends on its cell except the cell's scenario, so
//!   every cell meets the same draws in replicate `r` (common random numbers).
//! - **Integer keys.** A `uniform`, `normal` or `loguniform` key whose float the scenario
//!   refuses but whose rounding it takes (`sensing.counts_per_rev`, `simulation.output_every`,
//!   …) is an integer key: its draws are rounded to the nearest integer, halves away from zero
//!   ([`to_integer`]), and the rounded value is the run's (and `runs.csv`'s).

use fractrack_results::metric::Metric;
use fractrack_results::study_metric;
use fractrack_sim::SimError;
use fractrack_sim::scenario::{Scenario, toml_text};

use crate::distribution::{Distribution, to_integer};
use crate::error::{FileError, StudyError};
use crate::overrides::{remove_dotted, set_dotted};
use crate::scenario_api;
use crate::seed::{SplitMix64, replicate_seed};
use crate::study_file::{
    CONTROLLER_AXIS, StudyFile, TRAJECTORY_AXIS, distribution_toml, is_controller_file,
    is_waypoint_file,
};

/// The scenario key a run's seed goes to.
pub const SEED_KEY: &str = "disturbances.seed";

/// One grid cell: its grid values (in the grid's key order) and its scenario table.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// the cell's index in run order
    pub index: usize,
    /// the value of each grid key, in file order
    pub values: Vec<toml::Value>,
    /// the cell's scenario (base + axes + grid keys), before any draw
    pub scenario: toml::Table,
}

/// One run, ready to be parsed and run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    /// the run's number `0 … N−1`
    pub run: u64,
    /// its cell
    pub cell: usize,
    /// its replicate
    pub replicate: u64,
    /// its seed `s_r`
    pub seed: u64,
    /// the value drawn for each `[random]` key, in file order
    pub draws: Vec<toml::Value>,
    /// the run's scenario table (its cell's, checked when the plan was made, with the draws
    /// and the seed set as fields), or why the draws could not be applied
    pub scenario: Result<toml::Table, String>,
}

impl RunSpec {
    /// The run's typed scenario, read from its table (an error makes the run `failed`).
    pub fn parse(&self) -> Result<Scenario, SimError> {
        let origin = format!("run {}", self.run);
        match &self.scenario {
            Ok(table) => Scenario::from_table(table.clone(), &origin),
            Err(message) => Err(SimError::ParseScenario {
                origin,
                message: message.clone(),
            }),
        }
    }
}

/// A checked study: its file, its cells and the rule that makes each run.
#[derive(Debug, Clone)]
pub struct Plan {
    study: StudyFile,
    cells: Vec<Cell>,
    set_seed: bool,
    /// per `[random]` key: whether the scenario key is an integer (its draws are rounded,
    /// [`to_integer`])
    integer: Vec<bool>,
    /// whether the study's runs are tracker runs: some cell's scenario has a `[tracker]`
    /// table, so the tables carry the path metrics ([`Plan::metric_columns`])
    path_metrics: bool,
}

/// Whether a cell's scenario runs a tracker (it has a `[tracker]` table: on the full robot
/// under the path protocol by default, or on the lagged unicycle), so that its runs have the
/// path metrics.
fn runs_a_tracker(scenario: &toml::Table) -> bool {
    scenario.contains_key("tracker")
}

/// `key = value, …` of a cell.
fn describe(study: &StudyFile, values: &[toml::Value]) -> String {
    if study.grid.is_empty() {
        return "no grid".to_owned();
    }
    study
        .grid
        .iter()
        .zip(values)
        .map(|(g, v)| format!("{} = {}", g.key, toml_text(v)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A value that a distribution can take, per kind, for checking the key's type.
fn representatives(d: &Distribution) -> Vec<toml::Value> {
    match d {
        Distribution::Uniform { low, .. } | Distribution::LogUniform { low, .. } => {
            vec![toml::Value::Float(*low)]
        }
        Distribution::Normal { mean, .. } => vec![toml::Value::Float(*mean)],
        Distribution::Choice { values } => values.clone(),
    }
}

impl Plan {
    /// Checks every cell of `study` (see the module docs) and returns the plan, or the first
    /// mistake, naming its key and value.
    pub fn new(study: StudyFile) -> Result<Self, StudyError> {
        // counted from the lists' lengths before any cell is built (the file's check, again
        // for a study made in code)
        study.check_size()?;
        let origin = fractrack_results::escape::shown(&study.path);
        let (base, base_seed) = base_table(&study, &origin)?;
        let sets_seed_key = study.grid.iter().any(|g| g.key == SEED_KEY)
            || study.random.iter().any(|r| r.key == SEED_KEY);
        let set_seed = !base_seed && !sets_seed_key;

        let controllers = controller_tables(&study, &origin)?;
        let n_cells = usize::try_from(study.cells()).unwrap_or(usize::MAX);
        let mut cells = Vec::with_capacity(n_cells.min(1 << 16));
        let mut integer: Vec<Option<bool>> = vec![None; study.random.len()];
        for c in 0..n_cells {
            let values = cell_values(&study, c);
            let table = cell_table(&study, c, &values, &base, &controllers, &origin)?;
            check_random(
                &study,
                c,
                &describe(&study, &values),
                &table,
                &mut integer,
                &origin,
            )?;
            cells.push(Cell {
                index: c,
                values,
                scenario: table,
            });
        }
        let path_metrics = cells.iter().any(|c| runs_a_tracker(&c.scenario));
        if study_metric::is_path(&study.rank_by) && !path_metrics {
            return Err(FileError::Key {
                origin,
                key: "[study] rank_by".to_owned(),
                value: format!("{:?}", study.rank_by.key),
                message: "a path metric ranks only a study of tracker runs (no cell has a \
                          [tracker] table)"
                    .to_owned(),
            }
            .into());
        }
        Ok(Self {
            study,
            cells,
            set_seed,
            integer: integer.into_iter().map(|b| b == Some(true)).collect(),
            path_metrics,
        })
    }

    /// The study file.
    pub fn study(&self) -> &StudyFile {
        &self.study
    }

    /// The metric columns of the study's tables, in order: the 13 run metrics and, in a
    /// study of tracker runs, the nine path metrics after them
    /// ([`fractrack_results::study_metric`]).
    pub fn metric_columns(&self) -> &'static [Metric] {
        study_metric::study_metrics(self.path_metrics)
    }

    /// Whether the study's runs are tracker runs, whose tables carry the path metrics.
    pub fn has_path_metrics(&self) -> bool {
        self.path_metrics
    }

    /// `key = value, …` of a cell's grid values ("no grid" without a grid), as error
    /// messages and warnings name a cell.
    pub fn describe_cell(&self, cell: usize) -> String {
        self.cells
            .get(cell)
            .map_or_else(String::new, |c| describe(&self.study, &c.values))
    }

    /// The cells in run order.
    pub fn cells(&self) -> &[Cell] {
        &self.cells
    }

    /// The number of runs `N`.
    pub fn len(&self) -> u64 {
        self.cells.len() as u64 * self.study.replicates
    }

    /// Whether the study has no run (never: a study has at least one cell and replicate).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Run `k` (`None` past the last run).
    pub fn run(&self, k: u64) -> Option<RunSpec> {
        let reps = self.study.replicates;
        let cell = usize::try_from(k / reps).ok()?;
        let c = self.cells.get(cell)?;
        let replicate = k % reps;
        let seed = replicate_seed(self.study.seed, replicate);
        let mut rng = SplitMix64::new(seed);
        let draws: Vec<toml::Value> = self
            .study
            .random
            .iter()
            .zip(&self.integer)
            .map(|(r, &integer)| {
                let v = r.dist.draw(&mut rng);
                if integer { to_integer(v) } else { v }
            })
            .collect();
        let mut table = c.scenario.clone();
        let mut applied = Ok(());
        for (r, v) in self.study.random.iter().zip(&draws) {
            applied = applied
                .and_then(|()| set_dotted(&mut table, &r.key, self.study.resolve(&r.key, v)));
        }
        if self.set_seed {
            applied = applied
                .and_then(|()| set_dotted(&mut table, SEED_KEY, scenario_api::seed_value(seed)));
        }
        Some(RunSpec {
            run: k,
            cell,
            replicate,
            seed,
            draws,
            scenario: applied.map(|()| table),
        })
    }

    /// The group of a cell: its index among the combinations of the grid keys other than
    /// `controller` (groups in run order), and the controller's index in its axis (0 without
    /// a controller axis).
    pub fn group_of(&self, cell: usize) -> (usize, usize) {
        let ctrl = self.study.grid_index(CONTROLLER_AXIS);
        let mut rest = cell;
        let (mut group, mut scale, mut controller) = (0, 1, 0);
        for (j, g) in self.study.grid.iter().enumerate().rev() {
            let len = g.values.len();
            let digit = rest % len;
            rest /= len;
            if Some(j) == ctrl {
                controller = digit;
            } else {
                group += digit * scale;
                scale *= len;
            }
        }
        (group, controller)
    }

    /// The number of groups (cells without their controller).
    pub fn groups(&self) -> usize {
        let per = self
            .study
            .grid_index(CONTROLLER_AXIS)
            .map_or(1, |j| self.study.grid[j].values.len());
        self.cells.len() / per
    }
}

/// The grid values of cell `c` (last key fastest).
fn cell_values(study: &StudyFile, c: usize) -> Vec<toml::Value> {
    let mut rest = c;
    let mut values = vec![toml::Value::Boolean(false); study.grid.len()];
    for (j, g) in study.grid.iter().enumerate().rev() {
        let len = g.values.len();
        values[j] = g.values[rest % len].clone();
        rest /= len;
    }
    values
}
/// The base scenario's table and whether it fixes `disturbances.seed` (an empty table
/// without a base, which needs both axes).
fn base_table(study: &StudyFile, origin: &str) -> Result<(toml::Table, bool), StudyError> {
    Ok(match &study.base {
        Some(path) => {
            scenario_api::load_base_with(path, study.grid_index(CONTROLLER_AXIS).is_some())
                .map_err(|source| StudyError::Base {
                    origin: origin.to_owned(),
                    value: toml::Value::String(path.display().to_string()).to_string(),
                    source: Box::new(source),
                })?
        }
        None => {
            for axis in [TRAJECTORY_AXIS, CONTROLLER_AXIS] {
                if study.grid_index(axis).is_none() {
                    return Err(StudyError::from(FileError::Missing {
                        origin: origin.to_owned(),
                        key: format!("[grid] {axis}"),
                        message: format!("a study without a base scenario needs the `{axis}` axis"),
                    }));
                }
            }
            (toml::Table::new(), false)
        }
    })
}

/// The controller axis's tables, read once: a kind as `{ kind }`, a file as its
/// `[controller]` table.
fn controller_tables(study: &StudyFile, origin: &str) -> Result<Vec<AxisEntry>, StudyError> {
    Ok(match study.grid_index(CONTROLLER_AXIS) {
        None => Vec::new(),
        Some(j) => study.grid[j]
            .values
            .iter()
            .map(|v| {
                let blame = |source: SimError| StudyError::Scenario {
                    origin: origin.to_owned(),
                    what: format!("[grid] controller = {}", toml_text(v)),
                    source: Box::new(source),
                };
                let resolved = study.resolve(CONTROLLER_AXIS, v);
                if let Some(t) = resolved.as_table() {
                    let tracker = t
                        .get(crate::combined::TRACKER_KEY)
                        .and_then(toml::Value::as_str)
                        .map(crate::combined::tracker_table)
                        .transpose()
                        .map_err(blame)?;
                    let controller = t
                        .get(crate::combined::CONTROLLER_KEY)
                        .and_then(toml::Value::as_str)
                        .map(|c| controller_table(c, origin, v))
                        .transpose()?;
                    return Ok(AxisEntry {
                        controller,
                        tracker,
                    });
                }
                let s = v.as_str().unwrap_or_default();
                Ok(AxisEntry {
                    controller: Some(controller_table(resolved.as_str().unwrap_or(s), origin, v)?),
                    tracker: None,
                })
            })
            .collect::<Result<_, StudyError>>()?,
    })
}

/// What one entry of the controller axis puts into a cell: its `[controller]` table (none: the
/// cell has none, a lagged unicycle) and, for a combined entry, its `[tracker]` table.
#[derive(Debug, Clone)]
struct AxisEntry {
    controller: Option<toml::Value>,
    tracker: Option<toml::Value>,
}

/// A controller value's table: a kind as `{ kind }`, a file (its path absolute) as its
/// `[controller]` table.
fn controller_table(s: &str, origin: &str, v: &toml::Value) -> Result<toml::Value, StudyError> {
    if is_controller_file(s) {
        scenario_api::controller_file(std::path::Path::new(s)).map_err(|source| {
            StudyError::Scenario {
                origin: origin.to_owned(),
                what: format!("[grid] controller = {}", toml_text(v)),
                source: Box::new(source),
            }
        })
    } else {
        let mut t = toml::Table::new();
        t.insert("kind".to_owned(), toml::Value::String(s.to_owned()));
        Ok(toml::Value::Table(t))
    }
}

/// Cell `c`'s scenario table: the base, the axes, then the other grid keys, each checked by
/// the scenario's parser as it is applied, and the whole built once.
fn cell_table(
    study: &StudyFile,
    c: usize,
    values: &[toml::Value],
    base: &toml::Table,
    controllers: &[AxisEntry],
    origin: &str,
) -> Result<toml::Table, StudyError> {
    let here = describe(study, values);
    let blame = |key: &str, value: &toml::Value, source: SimError| StudyError::Scenario {
        origin: origin.to_owned(),
        what: format!("[grid] {key} = {} (cell {c}: {here})", toml_text(value)),
        source: Box::new(source),
    };
    let cell_origin = format!("of cell {c}");
    let mut table = base.clone();
    // the axes first
    for (g, v) in study.grid.iter().zip(values) {
        if g.key == TRAJECTORY_AXIS {
            let mut t = toml::Table::new();
            match v.as_str() {
                Some(file) if is_waypoint_file(file) => {
                    t.insert("kind".to_owned(), "waypoints".into());
                    t.insert("file".to_owned(), study.resolve(TRAJECTORY_AXIS, v));
                }
                _ => {
                    t.insert("kind".to_owned(), v.clone());
                }
            }
            table.insert(TRAJECTORY_AXIS.to_owned(), toml::Value::Table(t));
            remove_dotted(&mut table, "simulation.duration");
            remove_dotted(&mut table, "robot.initial");
        } else if g.key == CONTROLLER_AXIS {
            let j = g.values.iter().position(|x| x == v).unwrap_or(0);
            if let Some(entry) = controllers.get(j) {
                match &entry.controller {
                    Some(c) => table.insert(CONTROLLER_AXIS.to_owned(), c.clone()),
                    None => table.remove(CONTROLLER_AXIS),
                };
                if let Some(t) = &entry.tracker {
                    table.insert(crate::combined::TRACKER_KEY.to_owned(), t.clone());
                }
            }
        }
    }
    let axes: Vec<String> = study
        .grid
        .iter()
        .zip(values)
        .filter(|(g, _)| g.key == TRAJECTORY_AXIS || g.key == CONTROLLER_AXIS)
        .map(|(g, v)| format!("{} = {}", g.key, toml_text(v)))
        .collect();
    scenario_api::parse(&scenario_api::to_text(&table), &cell_origin).map_err(|source| {
        StudyError::Scenario {
            origin: origin.to_owned(),
            what: if axes.is_empty() {
                format!("[study] base (cell {c}: {here})")
            } else {
                format!("[grid] {} (cell {c}: {here})", axes.join(", "))
            },
            source: Box::new(source),
        }
    })?;
    // then the other grid keys, each parsed as it is applied
    for (g, v) in study.grid.iter().zip(values) {
        if g.key == TRAJECTORY_AXIS || g.key == CONTROLLER_AXIS {
            continue;
        }
        set_dotted(&mut table, &g.key, study.resolve(&g.key, v)).map_err(|message| {
            StudyError::from(FileError::Key {
                origin: origin.to_owned(),
                key: format!("[grid] {}", g.key),
                value: toml_text(v),
                message,
            })
        })?;
        scenario_api::parse(&scenario_api::to_text(&table), &cell_origin)
            .map_err(|e| blame(&g.key, v, e))?;
    }
    let text = scenario_api::to_text(&table);
    scenario_api::check_builds(&text, &cell_origin).map_err(|source| StudyError::Scenario {
        origin: origin.to_owned(),
        what: format!("[grid] cell {c} ({here})"),
        source: Box::new(source),
    })?;
    Ok(table)
}

/// Checks every `[random]` key of cell `c` (whose table is `table`) with representative
/// draws, in kind, on top of the grid; a float draw that the key refuses but whose rounding it
/// takes makes the key an integer key (`integer[i]`, decided in cell 0).
fn check_random(
    study: &StudyFile,
    c: usize,
    here: &str,
    table: &toml::Table,
    integer: &mut [Option<bool>],
    origin: &str,
) -> Result<(), StudyError> {
    let cell_origin = format!("of cell {c}");
    let mut with_random = table.clone();
    for (i, r) in study.random.iter().enumerate() {
        for v in representatives(&r.dist) {
            let v = if integer[i] == Some(true) {
                to_integer(v)
            } else {
                v
            };
            let bad = |message: String| {
                StudyError::from(FileError::Key {
                    origin: origin.to_owned(),
                    key: format!("[random] {}", r.key),
                    value: distribution_toml(&r.dist),
                    message: format!(
                        "a draw of {} in cell {c} ({here}): {message}",
                        toml_text(&v)
                    ),
                })
            };
            let with = |v: &toml::Value| -> Result<toml::Table, StudyError> {
                let mut t = with_random.clone();
                set_dotted(&mut t, &r.key, study.resolve(&r.key, v)).map_err(&bad)?;
                Ok(t)
            };
            let t = with(&v)?;
            if matches!(r.dist, Distribution::Choice { .. }) {
                // a choice's values are values of the key, checked as a grid value is: the
                // cell's scenario with it must build (a range refused at the start, not a
                // failed run later)
                scenario_api::check_builds(&scenario_api::to_text(&t), &cell_origin)
                    .map_err(|e| bad(e.to_string()))?;
            }
            let parsed = scenario_api::parse(&scenario_api::to_text(&t), &cell_origin);
            with_random = match parsed {
                Ok(_) => {
                    integer[i].get_or_insert(false);
                    t
                }
                Err(e) => {
                    let rounded = to_integer(v.clone());
                    let continuous = !matches!(r.dist, Distribution::Choice { .. });
                    let as_integer = (continuous && integer[i].is_none() && rounded != v)
                        .then(|| with(&rounded))
                        .transpose()?
                        .filter(|t| {
                            scenario_api::parse(&scenario_api::to_text(t), &cell_origin).is_ok()
                        });
                    match as_integer {
                        Some(t) => {
                            integer[i] = Some(true);
                            t
                        }
                        None => return Err(bad(e.to_string())),
                    }
                }
            };
        }
    }
    Ok(())
}
