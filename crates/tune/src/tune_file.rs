//! The tuning file (docs/realistic.md §2): `[tune]`, `[controller]` and `[bounds]`.
//!
//! ```toml
//! [tune]
//! name = "fair"                     # default: the file's stem
//! controllers = ["pid", "fopid", "fuzzy-pid", "fuzzy-fopidf"]   # default: these four
//! budget = 400                      # objective evaluations per controller; default 400
//! population = 8                    # CMA-ES λ, the same for every controller; default 8
//! sigma0 = 0.3                      # initial step, a share of each parameter's range; default 0.3
//! seed = 0                          # CMA-ES seed, the same for every controller; default 0
//! w_effort = 0.0                    # weight of the effort term of J; default 0
//! base = "base.toml"                # a scenario every training/held-out scenario starts from
//! training = ["line", "sinusoid", "circle"]                 # the default
//! held_out = ["l-shape", "lemniscate", "waypoints.csv"]     # default: l-shape, lemniscate
//!
//! [controller]                      # keys every tuned table gets (limits, method, …)
//! torque_limit = 3.0
//!
//! [bounds]                          # [low, high] of a tuned key; kx, ky, kphi add that gain
//! kp = [0.0, 60.0]
//! ```
//!
//! Tracker candidates (docs/realistic.md §2.2) are named beside or instead of the controllers:
//!
//! ```toml
//! [tune]
//! trackers = ["pure-pursuit", "rpp", "lqr", "mpc", "mppi"]   # each with its space (tracker_space)
//! inner = "fair/pid.toml"           # the [controller] every tracker runs over, held fixed
//!
//! [tracker]                         # keys every tuned tracker table gets; default:
//! period = 0.05                     # s, the control period (Nav2's 20 Hz)
//! speed = 0.5                       # m/s, v_d of the time-indexed trackers
//! ```
//!
//! With `trackers` and no `controllers`, only the trackers are tuned. `inner` is required with
//! `trackers` on the full robot, and refused on the lagged unicycle (a base with `[robot]
//! model = "lagged-unicycle"`, which has no inner loop).
//!
//! A scenario is a trajectory kind, a waypoint file `*.csv` or a scenario file `*.toml`
//! ([`crate::objective::NamedScenario::resolve`]); paths are relative to the tuning file.
//! Unknown sections and keys, and values of the wrong type or range, are errors naming the
//! key and the value.

use std::path::{Path, PathBuf};

use fractrack_control::Preset;

use crate::error::TuneError;
use crate::optimise::OptimiserOptions;
use crate::space::{BOUNDABLE, Space};
use crate::tracker_space::TrackerSpace;
use fractrack_study::FileError;

/// The default training scenarios.
pub const DEFAULT_TRAINING: [&str; 3] = ["line", "sinusoid", "circle"];
/// The default held-out scenarios (a tuning file adds its waypoint path).
pub const DEFAULT_HELD_OUT: [&str; 2] = ["l-shape", "lemniscate"];
/// The paper's four presets, in its order: what a file without `controllers` tunes
/// (`anfis-fopidf`, the paper's future work, is tuned when named).
pub const ALL_PRESETS: [Preset; 4] = [
    Preset::Pid,
    Preset::Fopid,
    Preset::FuzzyPid,
    Preset::FuzzyFopidf,
];

/// A parsed and checked tuning file, every default filled in.
#[derive(Debug, Clone, PartialEq)]
pub struct TuneFile {
    /// the file (absolute)
    pub path: PathBuf,
    /// `[tune] name`
    pub name: String,
    /// the controllers, each with its vector and bounds
    pub spaces: Vec<Space>,
    /// budget, population, σ₀ and seed
    pub optimiser: OptimiserOptions,
    /// `[tune] w_effort`
    pub w_effort: f64,
    /// `[tune] base`, absolute
    pub base: Option<PathBuf>,
    /// `[tune] training`
    pub training: Vec<String>,
    /// `[tune] held_out`
    pub held_out: Vec<String>,
    /// `[controller]`: the keys every tuned table gets
    pub common: toml::Table,
    /// `[tune] trackers`: the tracker kinds, each with its vector and bounds
    pub trackers: Vec<TrackerSpace>,
    /// `[tune] inner`, absolute: the file of the inner loop every tracker runs over
    pub inner_path: Option<PathBuf>,
    /// the inner loop's `[controller]` table (every default filled in)
    pub inner: Option<toml::Table>,
    /// `[tracker]`: the keys every tuned tracker table gets (`period`, `speed`: defaults 0.05
    /// s and 0.5 m/s filled in)
    pub tracker_common: toml::Table,
}

impl TuneFile {
    /// Reads and checks a tuning file.
    pub fn from_file(path: &Path) -> Result<Self, TuneError> {
        let text = std::fs::read_to_string(path).map_err(|source| {
            TuneError::from(FileError::Read {
                path: path.to_owned(),
                source,
            })
        })?;
        Self::parse(&text, path)
    }

    /// Checks the text of a tuning file; `path` names it and gives the directory relative
    /// paths start from.
    pub fn parse(text: &str, path: &Path) -> Result<Self, TuneError> {
        let path = std::path::absolute(path).unwrap_or_else(|_| path.to_owned());
        let origin = fractrack_results::escape::shown(&path);
        let dir = path.parent().unwrap_or(Path::new("/")).to_owned();
        let doc: toml::Table = toml::from_str(text).map_err(|e| {
            TuneError::from(FileError::Toml {
                origin: origin.clone(),
                message: e.to_string().trim_end().replace('\n', " "),
            })
        })?;
        let key_err = |key: String, value: &toml::Value, message: String| {
            TuneError::from(FileError::Key {
                origin: origin.clone(),
                key,
                value: fractrack_sim::scenario::toml_text(value),
                message,
            })
        };
        let (tune, common, bounds, tracker_common) = sections(&doc, &key_err)?;
        let mut file = TuneFile {
            name: path
                .file_stem()
                .map_or_else(|| "tune".to_owned(), |s| s.to_string_lossy().into_owned()),
            path: path.clone(),
            spaces: Vec::new(),
            optimiser: OptimiserOptions::default(),
            w_effort: 0.0,
            base: None,
            training: DEFAULT_TRAINING.map(str::to_owned).to_vec(),
            held_out: DEFAULT_HELD_OUT.map(str::to_owned).to_vec(),
            common,
            trackers: Vec::new(),
            inner_path: None,
            inner: None,
            tracker_common,
        };
        let (presets, trackers) = tune_keys(&mut file, &tune, &dir, &key_err)?;
        file.optimiser.validate().map_err(|e| match e {
            TuneError::File(FileError::Key {
                key,
                value,
                message,
                ..
            }) => TuneError::from(FileError::Key {
                origin: origin.clone(),
                key,
                value,
                message,
            }),
            other => other,
        })?;
        file.spaces = presets
            .into_iter()
            .map(|p| Space::with_bounds(p, &bounds, &origin))
            .collect::<Result<_, _>>()?;
        bounds_used(&file.spaces, &bounds, &key_err)?;
        file.trackers = trackers
            .iter()
            .map(|k| TrackerSpace::of(k, &origin))
            .collect::<Result<_, _>>()?;
        inner_keys(&mut file, &tune, &key_err)?;
        benchmark_paths_for_trackers(&file, &tune, &key_err)?;
        Ok(file)
    }

    /// The directory relative paths start from.
    pub fn dir(&self) -> &Path {
        self.path.parent().unwrap_or(Path::new("/"))
    }
}

/// The error of a key and its value, in a tuning file's words.
type KeyErr<'a> = dyn Fn(String, &toml::Value, String) -> TuneError + 'a;

/// A bound: the `[bounds]` key and its `[low, high]`.
type Bound = (String, [f64; 2]);

/// The sections of a tuning file: `[tune]`, `[controller]`, the `[bounds]` pairs and
/// `[tracker]`.
type Sections = (toml::Table, toml::Table, Vec<Bound>, toml::Table);

/// The file's sections: `[tune]`, `[controller]` (checked to hold no tuned key), the
/// `[bounds]` pairs and `[tracker]` (checked: `period` and `speed` positive numbers, filled in
/// with their defaults; no `kind` or tuned key).
fn sections(doc: &toml::Table, key_err: &KeyErr<'_>) -> Result<Sections, TuneError> {
    let mut tune = toml::Table::new();
    let mut common = toml::Table::new();
    let mut bounds = Vec::new();
    let mut tracker = toml::Table::new();
    for (k, v) in doc {
        match (k.as_str(), v) {
            ("tune", toml::Value::Table(t)) => tune = t.clone(),
            ("controller", toml::Value::Table(t)) => common = t.clone(),
            ("tracker", toml::Value::Table(t)) => tracker = t.clone(),
            ("bounds", toml::Value::Table(t)) => {
                for (key, b) in t {
                    let pair = b.as_array().and_then(|a| match a.as_slice() {
                        [lo, hi] => Some([number(lo)?, number(hi)?]),
                        _ => None,
                    });
                    let Some(pair) = pair else {
                        return Err(key_err(
                            format!("[bounds] {key}"),
                            b,
                            "must be [low, high], two numbers".to_owned(),
                        ));
                    };
                    bounds.push((key.clone(), pair));
                }
            }
            ("tune" | "controller" | "bounds" | "tracker", other) => {
                return Err(key_err(k.clone(), other, "must be a table".to_owned()));
            }
            (_, other) => {
                return Err(key_err(
                    k.clone(),
                    other,
                    "unknown section (expected [tune], [controller], [bounds], [tracker])"
                        .to_owned(),
                ));
            }
        }
    }
    for key in common.keys() {
        if key == "kind" || BOUNDABLE.contains(&key.as_str()) || key == "fis" {
            return Err(key_err(
                format!("[controller] {key}"),
                &common[key],
                "is set per controller by the tuning (the table holds the keys every \
                 tuned controller shares: limits, anti_windup, method, …)"
                    .to_owned(),
            ));
        }
    }
    let tracker = tracker_section(tracker, key_err)?;
    Ok((tune, common, bounds, tracker))
}

/// `[tracker]` of a tuning file: the keys every tuned tracker table shares. `period` and
/// `speed` are positive numbers (defaults 0.05 s and 0.5 m/s, written into every table);
/// `kind` and the keys a tracker's space tunes are set per tracker, so they are refused. Any
/// other key is the tracker's own (`use_velocity_scaled_lookahead_dist`, …) and is checked by
/// the scenario when the first table is built.
fn tracker_section(mut t: toml::Table, key_err: &KeyErr<'_>) -> Result<toml::Table, TuneError> {
    let defaults = crate::tracker_space::shared_defaults();
    for key in ["period", "speed"] {
        match t.get(key) {
            None => {
                if let Some(d) = defaults.get(key) {
                    t.insert(key.to_owned(), d.clone());
                }
            }
            Some(v) => match number(v) {
                Some(x) if x.is_finite() && x > 0.0 => {
                    t.insert(key.to_owned(), toml::Value::Float(x));
                }
                _ => {
                    return Err(key_err(
                        format!("[tracker] {key}"),
                        v,
                        "must be a positive number".to_owned(),
                    ));
                }
            },
        }
    }
    let tuned: Vec<String> = crate::tracker_space::TUNABLE_KINDS
        .iter()
        .filter_map(|k| TrackerSpace::of(k, "").ok())
        .flat_map(|s| s.parameters.into_iter().map(|q| q.slot.path[0].to_owned()))
        .collect();
    for (key, v) in &t {
        if key == "kind" || tuned.contains(key) {
            return Err(key_err(
                format!("[tracker] {key}"),
                v,
                "is set per tracker by the tuning (the table holds the keys every tuned \
                 tracker shares: period, speed, …)"
                    .to_owned(),
            ));
        }
    }
    Ok(t)
}

/// Nav2's benchmark paths (`swath`, `s_curve`) follow a path, not a time-indexed reference:
/// a file that tunes controllers may not name them (its controllers would have nothing to
/// track), an error naming the key and the path.
fn benchmark_paths_for_trackers(
    file: &TuneFile,
    tune: &toml::Table,
    key_err: &KeyErr<'_>,
) -> Result<(), TuneError> {
    if file.spaces.is_empty() {
        return Ok(());
    }
    for (key, names) in [("training", &file.training), ("held_out", &file.held_out)] {
        if let Some(p) = names
            .iter()
            .find(|n| crate::objective::BENCHMARK_PATHS.contains(&n.as_str()))
        {
            let value = tune
                .get(key)
                .cloned()
                .unwrap_or_else(|| toml::Value::String(p.clone()));
            return Err(key_err(
                format!("[tune] {key}"),
                &value,
                format!(
                    "\"{p}\" is a benchmark path for trackers: the controllers tuned here \
                     follow a time-indexed trajectory (tune trackers in a file of their own)"
                ),
            ));
        }
    }
    Ok(())
}

/// `[tune] inner` against `[tune] trackers`: required with trackers on the full robot (the
/// file's `[controller]` read, defaults filled in), refused without trackers and on the
/// lagged unicycle.
fn inner_keys(
    file: &mut TuneFile,
    tune: &toml::Table,
    key_err: &KeyErr<'_>,
) -> Result<(), TuneError> {
    let lagged = match &file.base {
        Some(base) => fractrack_study::scenario_api::load_base_with(base, true)
            .ok()
            .and_then(|(t, _)| {
                t.get("robot")
                    .and_then(|r| r.get("model"))
                    .and_then(|m| m.as_str())
                    .map(|m| m == "lagged-unicycle")
            })
            .unwrap_or(false),
        None => false,
    };
    let value = tune.get("inner");
    match (value, file.trackers.is_empty(), lagged) {
        (Some(v), true, _) => Err(key_err(
            "[tune] inner".to_owned(),
            v,
            "is the inner loop of the tracker candidates: name them with [tune] trackers"
                .to_owned(),
        )),
        (Some(v), false, true) => Err(key_err(
            "[tune] inner".to_owned(),
            v,
            "the base scenario's robot is the lagged unicycle, which has no inner loop: \
             remove inner"
                .to_owned(),
        )),
        (None, false, false) => {
            let names: Vec<toml::Value> = file
                .trackers
                .iter()
                .map(|s| toml::Value::String(s.kind.to_owned()))
                .collect();
            Err(key_err(
                "[tune] trackers".to_owned(),
                &toml::Value::Array(names),
                "needs [tune] inner = \"FILE.toml\": the [controller] table (an inner loop, \
                 e.g. a tuned table of `controllers`) every tracker runs over on the full robot"
                    .to_owned(),
            ))
        }
        (Some(v), false, false) => {
            let Some(rel) = v.as_str().filter(|s| !s.is_empty()) else {
                return Err(key_err(
                    "[tune] inner".to_owned(),
                    v,
                    "must be a path to a file with a [controller] table".to_owned(),
                ));
            };
            let p = file.dir().join(rel);
            let path = std::path::absolute(&p).unwrap_or(p);
            let table =
                fractrack_study::scenario_api::controller_file(&path).map_err(|source| {
                    TuneError::Scenario {
                        what: format!("[tune] inner = \"{rel}\""),
                        source: Box::new(source),
                    }
                })?;
            file.inner = table.as_table().cloned();
            file.inner_path = Some(path);
            Ok(())
        }
        (None, _, _) => Ok(()),
    }
}

/// Every `[bounds]` key bounds a parameter of some tuned controller: a bound of a parameter
/// only other controllers have (`kp_max` when only `pid` is tuned) would be ignored, so it is
/// an error naming the key, the controllers tuned and those that have it.
fn bounds_used(spaces: &[Space], bounds: &[Bound], key_err: &KeyErr<'_>) -> Result<(), TuneError> {
    for (key, [low, high]) in bounds {
        if spaces
            .iter()
            .any(|s| s.parameters.iter().any(|q| q.key == key.as_str()))
        {
            continue;
        }
        let names = |presets: &mut dyn Iterator<Item = Preset>| {
            presets.map(Preset::name).collect::<Vec<_>>().join(", ")
        };
        let tuned = names(&mut spaces.iter().map(|s| s.preset));
        let having = names(&mut Preset::WITH_ANFIS.into_iter().filter(|&p| {
            Space::of(p)
                .parameters
                .iter()
                .any(|q| q.key == key.as_str())
        }));
        return Err(key_err(
            format!("[bounds] {key}"),
            &toml::Value::Array(vec![toml::Value::Float(*low), toml::Value::Float(*high)]),
            format!(
                "no tuned controller has {key} (tuned: {tuned}; {key} is a parameter of \
                 {having}): the bound would be ignored"
            ),
        ));
    }
    Ok(())
}

/// `[tune]`'s keys into `file`; the controllers to tune (every preset by default, none when
/// only `trackers` are named) and the tracker kinds (checked against their spaces later).
fn tune_keys(
    file: &mut TuneFile,
    tune: &toml::Table,
    dir: &Path,
    key_err: &KeyErr<'_>,
) -> Result<(Vec<Preset>, Vec<String>), TuneError> {
    let mut presets = ALL_PRESETS.to_vec();
    let mut trackers: Vec<String> = Vec::new();
    if tune.contains_key("trackers") && !tune.contains_key("controllers") {
        presets.clear();
    }
    for (k, v) in tune {
        let key = format!("[tune] {k}");
        let bad = |m: &str| key_err(key.clone(), v, m.to_owned());
        let count = |v: &toml::Value| {
            v.as_integer()
                .filter(|&i| i >= 1)
                .and_then(|i| usize::try_from(i).ok())
        };
        match k.as_str() {
            "name" => match v.as_str() {
                Some(s) if !s.trim().is_empty() => file.name = s.to_owned(),
                _ => return Err(bad("must be a non-empty string")),
            },
            "controllers" => {
                let names = strings(v).ok_or_else(|| bad("must be a list of kinds"))?;
                if names.is_empty() {
                    return Err(bad("must name at least one controller"));
                }
                presets.clear();
                for n in &names {
                    let p = Preset::from_name(n).ok_or_else(|| {
                        bad(&format!(
                            "\"{n}\" is not a controller (expected pid, fopid, fuzzy-pid, \
                             fuzzy-fopidf, anfis-fopidf)"
                        ))
                    })?;
                    if presets.contains(&p) {
                        return Err(bad(&format!("\"{n}\" is named twice")));
                    }
                    presets.push(p);
                }
            }
            "trackers" => {
                let names = strings(v).ok_or_else(|| bad("must be a list of tracker kinds"))?;
                if names.is_empty() {
                    return Err(bad("must name at least one tracker"));
                }
                for n in names {
                    if trackers.contains(&n) {
                        return Err(bad(&format!("\"{n}\" is named twice")));
                    }
                    trackers.push(n);
                }
            }
            // checked with the trackers (inner_keys)
            "inner" => {}
            "budget" => {
                file.optimiser.budget = count(v).ok_or_else(|| bad("must be an integer ≥ 1"))?
            }
            "population" => {
                file.optimiser.population = count(v).ok_or_else(|| bad("must be an integer ≥ 1"))?
            }
            "sigma0" => file.optimiser.sigma0 = number(v).ok_or_else(|| bad("must be a number"))?,
            "seed" => match v.as_integer() {
                Some(s) if s >= 0 => file.optimiser.seed = s as u64,
                _ => return Err(bad("must be an integer ≥ 0")),
            },
            "w_effort" => match number(v) {
                Some(w) if w >= 0.0 && w.is_finite() => file.w_effort = w,
                _ => return Err(bad("must be a finite number ≥ 0")),
            },
            "base" => match v.as_str() {
                Some(s) if !s.is_empty() => {
                    let p = dir.join(s);
                    file.base = Some(std::path::absolute(&p).unwrap_or(p));
                }
                _ => return Err(bad("must be a path to a scenario file")),
            },
            "training" | "held_out" => {
                let names =
                    strings(v).ok_or_else(|| bad("must be a list of scenarios (strings)"))?;
                if k == "training" && names.is_empty() {
                    return Err(bad("must name at least one scenario"));
                }
                if k == "training" {
                    file.training = names;
                } else {
                    file.held_out = names;
                }
            }
            _ => {
                return Err(bad(
                    "unknown key (expected name, controllers, trackers, inner, budget, \
                     population, sigma0, seed, w_effort, base, training, held_out)",
                ));
            }
        }
    }
    Ok((presets, trackers))
}

fn number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

fn strings(v: &toml::Value) -> Option<Vec<String>> {
    v.as_array()?
        .iter()
        .map(|x| x.as_str().map(str::to_owned))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<TuneFile, TuneError> {
        TuneFile::parse(text, Path::new("/tmp/t.toml"))
    }

    #[test]
    fn defaults() {
        let f = parse("").unwrap();
        assert_eq!(f.name, "t");
        assert_eq!(f.spaces.len(), 4);
        assert_eq!(f.optimiser.budget, 400);
        assert_eq!(f.training, ["line", "sinusoid", "circle"]);
        assert_eq!(f.held_out, ["l-shape", "lemniscate"]);
        assert_eq!(f.w_effort, 0.0);
    }

    #[test]
    fn the_largest_sizes_are_accepted_and_bounds_of_a_tuned_parameter_kept() {
        use crate::optimise::{MAX_BUDGET, MAX_POPULATION};
        let f = parse(&format!(
            "[tune]\npopulation = {MAX_POPULATION}\nbudget = {MAX_BUDGET}\n"
        ))
        .unwrap();
        assert_eq!(
            (f.optimiser.population, f.optimiser.budget),
            (MAX_POPULATION, MAX_BUDGET)
        );
        // kp_max bounds the fuzzy controller, not pid; kx every controller
        let f = parse(
            "[tune]\ncontrollers = [\"pid\", \"fuzzy-pid\"]\n[bounds]\nkp_max = [1.0, 50.0]\n\
             kx = [0.5, 2.0]\n",
        )
        .unwrap();
        assert_eq!(f.spaces[1].parameters[0].high, 50.0);
        assert!(f.spaces[0].parameters.iter().any(|q| q.key == "kx"));
    }

    #[test]
    fn mistakes_name_key_and_value() {
        for (text, want) in [
            ("[tune]\nbudget = 0\n", "[tune] budget = 0"),
            (
                "[tune]\nbudget = 4\n",
                "[tune] budget = 4: must be at least the population",
            ),
            ("[tune]\nbudgets = 4\n", "[tune] budgets = 4: unknown key"),
            (
                "[tune]\ncontrollers = [\"pd\"]\n",
                "\"pd\" is not a controller",
            ),
            ("[tune]\nw_effort = -1.0\n", "[tune] w_effort = -1.0"),
            ("[tunes]\nx = 1\n", "unknown section"),
            ("[controller]\nkp = 3.0\n", "[controller] kp = 3.0"),
            ("[bounds]\nkp = [1.0]\n", "[bounds] kp = [1.0]"),
            ("[bounds]\nzz = [1.0, 2.0]\n", "[bounds] zz"),
            ("[tune]\nseed = -2\n", "[tune] seed = -2"),
            (
                "[tune]\npopulation = 1000000000000\nbudget = 1000000000000\n",
                "[tune] population = 1000000000000: must be at most 1000",
            ),
            (
                "[tune]\npopulation = 100000000\n",
                "[tune] population = 100000000: must be at most 1000",
            ),
            (
                "[tune]\nbudget = 1000001\n",
                "[tune] budget = 1000001: must be at most 1000000",
            ),
            (
                "[tune]\ncontrollers = [\"pid\", \"fopid\"]\n[bounds]\nkp_max = [1.0, 50.0]\n",
                "[bounds] kp_max = [1.0, 50.0]: no tuned controller has kp_max (tuned: pid, \
                 fopid; kp_max is a parameter of fuzzy-pid, fuzzy-fopidf): the bound would be \
                 ignored",
            ),
            (
                "[tune]\ncontrollers = [\"pid\", \"fuzzy-pid\"]\n[bounds]\nmu = [0.1, 0.9]\n",
                "[bounds] mu = [0.1, 0.9]: no tuned controller has mu (tuned: pid, fuzzy-pid; mu \
                 is a parameter of fopid, fuzzy-fopidf, anfis-fopidf)",
            ),
        ] {
            let e = parse(text).unwrap_err().to_string();
            assert!(e.contains(want), "{text:?}: {e}");
        }
    }

    #[test]
    fn trackers_over_an_inner_loop() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join("pid.toml"),
            "[controller]\nkind = \"pid\"\nkp = 2.0\n",
        )
        .unwrap();
        let path = dir.path().join("t.toml");
        let f = TuneFile::parse(
            "[tune]\ntrackers = [\"lqr\", \"pure-pursuit\"]\ninner = \"pid.toml\"\n\
             held_out = [\"swath\"]\n[tracker]\nspeed = 0.4\n",
            &path,
        )
        .unwrap();
        // only the trackers: no controller is tuned unless named
        assert!(f.spaces.is_empty());
        let kinds: Vec<&str> = f.trackers.iter().map(|s| s.kind).collect();
        assert_eq!(kinds, ["lqr", "pure-pursuit"]);
        let inner = f.inner.as_ref().unwrap();
        assert_eq!(inner["kind"].as_str(), Some("pid"));
        assert_eq!(inner["kp"].as_float(), Some(2.0));
        assert_eq!(f.tracker_common["speed"].as_float(), Some(0.4));
        assert_eq!(f.tracker_common["period"].as_float(), Some(0.05));
        let errors = [
            (
                "[tune]\ntrackers = [\"lqr\"]\n",
                "[tune] trackers = [\"lqr\"]: needs [tune] inner",
            ),
            (
                "[tune]\ntrackers = [\"lyapunov\"]\ninner = \"pid.toml\"\n",
                "[tune] trackers = \"lyapunov\": the paper's law keeps",
            ),
            (
                "[tune]\ntrackers = [\"mpcc\"]\ninner = \"pid.toml\"\n",
                "[tune] trackers = \"mpcc\": not a tracker kind with a parameter space",
            ),
            (
                "[tune]\ncontrollers = [\"pid\"]\ninner = \"pid.toml\"\n",
                "[tune] inner = \"pid.toml\": is the inner loop of the tracker candidates",
            ),
            (
                "[tune]\ntrackers = [\"lqr\"]\ninner = \"nope.toml\"\n",
                "[tune] inner = \"nope.toml\"",
            ),
            (
                "[tune]\ntrackers = [\"lqr\", \"lqr\"]\ninner = \"pid.toml\"\n",
                "\"lqr\" is named twice",
            ),
            (
                "[tune]\ntrackers = []\n",
                "[tune] trackers = []: must name at least one tracker",
            ),
            (
                "[tune]\ntrackers = [\"lqr\"]\ninner = \"pid.toml\"\n[tracker]\nq_phi = 2.0\n",
                "[tracker] q_phi = 2.0: is set per tracker",
            ),
            (
                "[tune]\ntrackers = [\"lqr\"]\ninner = \"pid.toml\"\n[tracker]\nperiod = -1\n",
                "[tracker] period = -1: must be a positive number",
            ),
            (
                "[tune]\ncontrollers = [\"pid\"]\nheld_out = [\"s_curve\"]\n",
                "[tune] held_out = [\"s_curve\"]: \"s_curve\" is a benchmark path for trackers",
            ),
        ];
        for (text, want) in errors {
            let e = TuneFile::parse(text, &path).unwrap_err().to_string();
            assert!(e.contains(want), "{text:?}: {e}");
        }
    }
}
