//! The study's only contact with the scenario: TOML text in, a parsed or built scenario (or
//! the scenario's own error) out. The study never looks inside a scenario; it edits TOML
//! tables ([`crate::overrides`]) and lets the scenario parser decide what is valid.

use std::path::Path;

use fractrack_sim::SimError;
use fractrack_sim::scenario::Scenario;

use crate::overrides::get_dotted;

/// A scenario table as TOML text.
pub fn to_text(table: &toml::Table) -> String {
    // a table of plain values always serializes
    toml::to_string(table).unwrap_or_default()
}

fn to_table(text: &str, origin: &str) -> Result<toml::Table, SimError> {
    toml::from_str(text).map_err(|e| SimError::ParseScenario {
        origin: origin.to_owned(),
        message: e.to_string().trim_end().to_owned(),
    })
}

/// Parses scenario text that the study made (the scenario's own checks of keys and types).
/// The parser's excerpt of the offending line is dropped from a parse error: the text is the
/// study's, not the user's, and the rest of the message names the key.
pub fn parse(text: &str, origin: &str) -> Result<Scenario, SimError> {
    Scenario::from_toml_str(text, origin).map_err(|e| match e {
        SimError::ParseScenario { origin, message } => SimError::ParseScenario {
            origin,
            message: without_excerpt(&message),
        },
        other => other,
    })
}

/// The lines of a TOML parser message after its source excerpt (`  |`, `1 | …`, `  | ^^^`).
fn without_excerpt(message: &str) -> String {
    let lines: Vec<&str> = message.lines().collect();
    let excerpt = |l: &str| {
        let t = l
            .trim_start()
            .trim_start_matches(|c: char| c.is_ascii_digit());
        t.trim_start().starts_with('|')
    };
    match lines.iter().rposition(|l| excerpt(l)) {
        Some(i) if i + 1 < lines.len() => lines[i + 1..].join("; "),
        _ => message.to_owned(),
    }
}

/// Parses and builds scenario text (every check the scenario makes before a run): a
/// lagged-unicycle scenario as its tracker run ([`Scenario::build_tracker_run`], what
/// `fractrack run` builds for it), any other through [`Scenario::build`].
pub fn check_builds(text: &str, origin: &str) -> Result<(), SimError> {
    let s = parse(text, origin)?;
    if is_lagged(&s) {
        s.build_tracker_run().map(drop)
    } else {
        s.build().map(drop)
    }
}

/// Whether a scenario's robot is the lagged unicycle, whose runs are tracker runs without the
/// torque executor (docs/trackers.md §2).
pub fn is_lagged(s: &Scenario) -> bool {
    s.robot.model == fractrack_sim::scenario::PlantModel::LaggedUnicycle
}

/// A base scenario file: its filled-in scenario (every path absolute) as a table, and whether
/// the file itself fixes `disturbances.seed`.
pub fn load_base(path: &Path) -> Result<(toml::Table, bool), SimError> {
    load_base_with(path, false)
}

/// The controller a base scenario without `[controller]` is parsed with when a controller
/// axis supplies every cell's (it is dropped from the base's table afterwards). Appended to
/// the file's text, it leaves the line of every other error where it was.
const AXIS_CONTROLLER: &str = "\n[controller]\nkind = \"open-loop\"\ntorques = [0.0, 0.0]\n";

/// [`load_base`] for a study whose `[grid] controller` axis supplies the controller when
/// `controller_axis`: a base without `[controller]` is then fine (its table has no
/// `controller`); without the axis, such a base is an error saying that `[controller]` is
/// missing and that a controller axis would supply it.
pub fn load_base_with(path: &Path, controller_axis: bool) -> Result<(toml::Table, bool), SimError> {
    let origin = fractrack_results::escape::shown(path);
    let raw =
        fractrack_results::limits::read_text(path).map_err(|source| SimError::ReadScenario {
            path: path.to_owned(),
            source,
        })?;
    // a text that is not TOML is the scenario parser's to report
    let raw_table = match to_table(&raw, &origin) {
        Ok(t) => t,
        Err(_) => {
            return Err(Scenario::from_toml_str_at(&raw, path)
                .err()
                .unwrap_or_else(|| SimError::ParseScenario {
                    origin: origin.clone(),
                    message: "not a TOML table".to_owned(),
                }));
        }
    };
    let has_controller = raw_table.contains_key("controller");
    let scenario = match (has_controller, controller_axis) {
        (true, _) => Scenario::from_toml_str_at(&raw, path)?,
        (false, true) => Scenario::from_toml_str_at(&format!("{raw}{AXIS_CONTROLLER}"), path)?,
        (false, false) => {
            return Err(SimError::MissingKey {
                name: "controller".to_owned(),
                reason: "the base scenario has no [controller] table: give it one, or give \
                         the study a [grid] controller axis, which supplies each cell's",
            });
        }
    };
    let fixes_seed = get_dotted(&raw_table, "disturbances.seed").is_some();
    let mut table = to_table(&scenario.to_toml_string()?, &origin)?;
    if !has_controller {
        table.remove("controller");
    }
    Ok((table, fixes_seed))
}

/// The `[controller]` table of a controller file as a study uses it: read by the scenario's
/// one reader of controller files ([`fractrack_sim::scenario::controller_file`], its `fis`
/// made absolute against the file's directory), with every default filled in.
pub fn controller_file(path: &Path) -> Result<toml::Value, SimError> {
    let origin = fractrack_results::escape::shown(path);
    let mut only = toml::Table::new();
    only.insert(
        "controller".to_owned(),
        toml::Value::Table(fractrack_sim::scenario::controller_file(path)?),
    );
    let scenario = parse(&to_text(&only), &origin)?;
    let filled = to_table(&scenario.to_toml_string()?, &origin)?;
    filled
        .get("controller")
        .cloned()
        .ok_or(SimError::MissingKey {
            name: "controller".to_owned(),
            reason: "a controller file holds a [controller] table",
        })
}

/// The value a run's `disturbances.seed` gets for the replicate seed `s_r`.
///
/// TOML integers are signed 64-bit, so `s_r` is written as the signed integer with the same
/// 64 bits (`s_r − 2⁶⁴` for `s_r ≥ 2⁶³`).
pub fn seed_value(seed: u64) -> toml::Value {
    toml::Value::Integer(seed as i64)
}
