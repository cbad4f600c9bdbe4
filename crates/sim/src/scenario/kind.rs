//! Kind-tagged tables (`kind = "circle"` and that kind's keys).

use serde::Deserialize;

/// Reads a `kind`-tagged table: the kind and the other keys.
pub(super) fn split_kind<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> Result<(String, toml::Table), D::Error> {
    use serde::de::Error;
    let mut table = toml::Table::deserialize(d)?;
    match table.remove("kind") {
        Some(toml::Value::String(kind)) => Ok((kind, table)),
        Some(other) => Err(D::Error::custom(format!(
            "invalid type for `kind`: {}, expected a string",
            other.type_str()
        ))),
        None => Err(D::Error::missing_field("kind")),
    }
}

/// Deserializes the keys of one kind; the error names the key and the section.
pub(super) fn variant<T: serde::de::DeserializeOwned, E: serde::de::Error>(
    rest: toml::Table,
    section: &str,
) -> Result<T, E> {
    toml::Value::Table(rest)
        .try_into()
        .map_err(|e: toml::de::Error| {
            let msg = e.to_string();
            E::custom(format!(
                "[{section}]: {}",
                msg.trim_end().replace('\n', " ")
            ))
        })
}
