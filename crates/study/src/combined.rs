//! The combined axis (docs/studies.md §1): a `[grid] controller` entry that is a tracker over
//! an inner loop, `{ tracker = "fair/trackers/pure-pursuit.toml", controller = "fair/pid.toml" }`,
//! so that the fair comparison's *tracker × inner loop* entries copy no table.
//!
//! - `tracker`: a tracker kind (`"pure-pursuit"`, its defaults) or a TOML file holding a
//!   `[tracker]` table (kind and parameters); it replaces the base's `[tracker]`.
//! - `controller` (optional): what a plain entry of the axis is — a controller kind or a file
//!   with a `[controller]` table — the inner loop on the full robot; it replaces the base's
//!   `[controller]`. Without it the cell has no `[controller]`: a lagged-unicycle base (no
//!   inner loop) — on the full robot the scenario then says that it needs one.
//!
//! The entry is labelled `<tracker>+<controller>` in every table and the report, each part
//! the kind or the file's stem (`pure-pursuit+pid`); without a controller, `<tracker>`.
//! Any other key of the entry is an error naming it.

use std::path::Path;

use fractrack_sim::SimError;

/// The entry's tracker key.
pub const TRACKER_KEY: &str = "tracker";
/// The entry's inner-loop key.
pub const CONTROLLER_KEY: &str = "controller";

/// Whether an entry's value (a kind or a file) names a TOML file.
pub fn is_toml_file(value: &str) -> bool {
    value.ends_with(".toml")
}

/// Checks a combined entry: a table with a string `tracker` and optionally a string
/// `controller`, nothing else; the message names the offending key.
pub fn check_entry(t: &toml::Table) -> Result<(), String> {
    for (k, v) in t {
        if k != TRACKER_KEY && k != CONTROLLER_KEY {
            return Err(format!(
                "unknown key `{k}` in a combined entry (expected `{TRACKER_KEY}` and optionally \
                 `{CONTROLLER_KEY}`)"
            ));
        }
        if v.as_str().is_none() {
            return Err(format!(
                "`{k}` = {v}: a string (a kind or a path to a TOML file)"
            ));
        }
    }
    if !t.contains_key(TRACKER_KEY) {
        return Err(format!(
            "a combined entry needs `{TRACKER_KEY}` (a tracker kind or a file with a [tracker] \
             table)"
        ));
    }
    Ok(())
}

/// The part of a label a kind or file gives: the kind, or the file's stem.
fn stem(value: &str) -> String {
    if is_toml_file(value) {
        Path::new(value)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| value.to_owned())
    } else {
        value.to_owned()
    }
}

/// The entry's label: `<tracker>+<controller>` (module docs).
pub fn label(t: &toml::Table) -> String {
    let part = |k: &str| t.get(k).and_then(toml::Value::as_str).map(stem);
    match (part(TRACKER_KEY), part(CONTROLLER_KEY)) {
        (Some(tr), Some(c)) => format!("{tr}+{c}"),
        (Some(tr), None) => tr,
        (None, Some(c)) => c,
        (None, None) => String::new(),
    }
}

/// The entry with each file path mapped by `f` (kinds as they are).
pub fn map_paths(t: &toml::Table, f: impl Fn(&str) -> String) -> toml::Value {
    toml::Value::Table(
        t.iter()
            .map(|(k, v)| {
                let v = match v.as_str() {
                    Some(s) if is_toml_file(s) => toml::Value::String(f(s)),
                    _ => v.clone(),
                };
                (k.clone(), v)
            })
            .collect(),
    )
}

/// The `[tracker]` table of a tracker file (its path absolute), every default filled in by the
/// scenario's parser; a kind gives `{ kind }`.
pub fn tracker_table(value: &str) -> Result<toml::Value, SimError> {
    if !is_toml_file(value) {
        let mut t = toml::Table::new();
        t.insert("kind".to_owned(), toml::Value::String(value.to_owned()));
        return Ok(toml::Value::Table(t));
    }
    let path = Path::new(value);
    let origin = fractrack_results::escape::shown(path);
    let text =
        fractrack_results::limits::read_text(path).map_err(|source| SimError::ReadScenario {
            path: path.to_owned(),
            source,
        })?;
    let table: toml::Table = toml::from_str(&text).map_err(|e| SimError::ParseScenario {
        origin: origin.clone(),
        message: e.to_string().trim_end().to_owned(),
    })?;
    let Some(tracker) = table.get(TRACKER_KEY).filter(|t| t.is_table()) else {
        return Err(SimError::MissingKey {
            name: TRACKER_KEY.to_owned(),
            reason: "a tracker file holds a [tracker] table",
        });
    };
    // parsed alone (no [controller] needed: as the lagged unicycle's), its defaults filled in
    let mut only = toml::Table::new();
    only.insert(TRACKER_KEY.to_owned(), tracker.clone());
    let mut robot = toml::Table::new();
    robot.insert("model".to_owned(), "lagged-unicycle".into());
    only.insert("robot".to_owned(), toml::Value::Table(robot));
    let scenario = crate::scenario_api::parse(&crate::scenario_api::to_text(&only), &origin)?;
    let filled: toml::Table =
        toml::from_str(&scenario.to_toml_string()?).map_err(|e| SimError::ParseScenario {
            origin: origin.clone(),
            message: e.to_string(),
        })?;
    filled
        .get(TRACKER_KEY)
        .cloned()
        .ok_or(SimError::MissingKey {
            name: TRACKER_KEY.to_owned(),
            reason: "a tracker file holds a [tracker] table",
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> toml::Table {
        toml::from_str(text).unwrap()
    }

    #[test]
    fn labels_and_checks() {
        let t = table(
            "tracker = \"fair/trackers/pure-pursuit.toml\"\ncontroller = \"fair/pid.toml\"\n",
        );
        assert_eq!(check_entry(&t), Ok(()));
        assert_eq!(label(&t), "pure-pursuit+pid");
        assert_eq!(
            label(&table("tracker = \"lqr\"\ncontroller = \"fopid\"\n")),
            "lqr+fopid"
        );
        assert_eq!(label(&table("tracker = \"rpp\"\n")), "rpp");
        let e = check_entry(&table("tracker = \"rpp\"\ninner = \"pid\"\n")).unwrap_err();
        assert!(e.contains("unknown key `inner`"), "{e}");
        let e = check_entry(&table("controller = \"pid\"\n")).unwrap_err();
        assert!(e.contains("needs `tracker`"), "{e}");
        let e = check_entry(&table("tracker = 3\n")).unwrap_err();
        assert!(e.contains("`tracker` = 3"), "{e}");
    }

    #[test]
    fn a_missing_tracker_file_is_named() {
        let e = tracker_table("/nonexistent/x.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("/nonexistent/x.toml"), "{e}");
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("t.toml");
        std::fs::write(&f, "[controller]\nkind = \"pid\"\n").unwrap();
        let e = tracker_table(f.to_str().unwrap()).unwrap_err().to_string();
        assert!(e.contains("[tracker]"), "{e}");
        std::fs::write(&f, "[tracker]\nkind = \"lqr\"\nq_y = 2.0\n").unwrap();
        let t = tracker_table(f.to_str().unwrap()).unwrap();
        assert_eq!(t.get("q_y").and_then(toml::Value::as_float), Some(2.0));
        assert_eq!(t.get("r").and_then(toml::Value::as_float), Some(0.1));
    }
}
