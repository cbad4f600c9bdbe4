//! Setting a dotted scenario key (`disturbances.mismatch.mass`) in a scenario held as a TOML
//! table: the study applies its axes, grid values and draws at the TOML level and hands the
//! result to the scenario parser, which alone decides what is a valid scenario.

/// Sets `key` (dot-separated path) to `value` in `table`, creating the tables on the way.
/// Errors (as a message) when a part of the path is already a value that is not a table.
pub fn set_dotted(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), String> {
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(format!("`{key}` is not a dotted key (an empty part)"));
    }
    let (last, path) = parts.split_last().ok_or_else(|| "empty key".to_owned())?;
    let mut here = table;
    for (i, part) in path.iter().enumerate() {
        let entry = here
            .entry(part.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        here = match entry {
            toml::Value::Table(t) => t,
            other => {
                return Err(format!(
                    "`{}` is {} in the scenario, not a table",
                    parts[..=i].join("."),
                    other.type_str()
                ));
            }
        };
    }
    here.insert(last.to_string(), value);
    Ok(())
}

/// Removes `key` (dot-separated path) from `table` if it is there.
pub fn remove_dotted(table: &mut toml::Table, key: &str) {
    let mut parts: Vec<&str> = key.split('.').collect();
    let Some(last) = parts.pop() else { return };
    let mut here = table;
    for part in parts {
        match here.get_mut(part) {
            Some(toml::Value::Table(t)) => here = t,
            _ => return,
        }
    }
    here.remove(last);
}

/// The value at `key` (dot-separated path), if any.
pub fn get_dotted<'a>(table: &'a toml::Table, key: &str) -> Option<&'a toml::Value> {
    let mut parts = key.split('.');
    let mut value = table.get(parts.next()?)?;
    for part in parts {
        value = value.as_table()?.get(part)?;
    }
    Some(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn creates_and_replaces() {
        let mut t: toml::Table = toml::from_str("[robot]\nmass = 5.0\n").unwrap();
        set_dotted(&mut t, "robot.mass", toml::Value::Float(6.0)).unwrap();
        set_dotted(
            &mut t,
            "disturbances.mismatch.mass",
            toml::Value::Float(1.1),
        )
        .unwrap();
        assert_eq!(get_dotted(&t, "robot.mass"), Some(&toml::Value::Float(6.0)));
        assert_eq!(
            get_dotted(&t, "disturbances.mismatch.mass"),
            Some(&toml::Value::Float(1.1))
        );
        remove_dotted(&mut t, "robot.mass");
        assert_eq!(get_dotted(&t, "robot.mass"), None);
        remove_dotted(&mut t, "nothing.here");
    }

    #[test]
    fn refuses_to_descend_into_a_value() {
        let mut t: toml::Table = toml::from_str("[robot]\nmass = 5.0\n").unwrap();
        let e = set_dotted(&mut t, "robot.mass.x", toml::Value::Float(1.0)).unwrap_err();
        assert_eq!(e, "`robot.mass` is float in the scenario, not a table");
        assert!(set_dotted(&mut t, "robot..x", toml::Value::Float(1.0)).is_err());
    }
}
