//! Tables tagged by `kind` (`kind = "circle"` and that kind's keys), and tables that hold the
//! keys of several types side by side (`[robot]`: the model, every [`RobotParams`] key and the
//! initial pose).
//!
//! An enum whose variants are the kinds derives serde's default (externally tagged) form,
//! `{ circle = { v0 = 0.5 } }`; the field holding it says `#[serde(with = "kind")]` (or
//! `kind::option`), and this module turns the file's `{ kind = "circle", v0 = 0.5 }` into that
//! form and back. The keys are read through `toml::Value`, so a wrong type names its key (`…
//! in `torques``) and an unknown key or kind is named with the ones allowed.
//!
//! [`Keys`] reads a table part by part: each part is a type with defaults (serialised to learn
//! its keys), overridden by the keys the table gives; a key no part takes is an error naming it.
//!
//! [`RobotParams`]: crate::plant::RobotParams

use serde::de::{DeserializeOwned, Error as _};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use toml::{Table, Value};

/// The written form: `kind` first, then the kind's keys.
#[derive(Serialize)]
pub(crate) struct Tagged<'a, T: Serialize> {
    /// the kind, as files spell it
    pub kind: &'a str,
    /// its keys
    #[serde(flatten)]
    pub keys: &'a T,
}

/// Reads a `kind`-tagged table: the kind and the other keys.
pub(crate) fn split<'de, D: Deserializer<'de>>(d: D) -> Result<(String, Table), D::Error> {
    let mut table = Table::deserialize(d)?;
    match table.remove("kind") {
        Some(Value::String(kind)) => Ok((kind, table)),
        Some(other) => Err(D::Error::custom(format!(
            "invalid type for `kind`: {}, expected a string",
            other.type_str()
        ))),
        None => Err(D::Error::missing_field("kind")),
    }
}

/// One line: the parser's message without its trailing newline, inner newlines as spaces.
pub(crate) fn message(e: impl std::fmt::Display) -> String {
    e.to_string().trim_end().replace('\n', " ")
}

/// Deserializes the externally tagged enum `T` from a `kind`-tagged table.
pub(crate) fn deserialize<'de, D: Deserializer<'de>, T: DeserializeOwned>(
    d: D,
) -> Result<T, D::Error> {
    let (kind, keys) = split(d)?;
    let mut outer = Table::new();
    outer.insert(kind, Value::Table(keys));
    Value::Table(outer)
        .try_into()
        .map_err(|e| D::Error::custom(message(e)))
}

/// Serializes the externally tagged enum `T` as a `kind`-tagged table.
pub(crate) fn serialize<S: Serializer, T: Serialize>(value: &T, s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::Error;
    let (kind, keys) = match Value::try_from(value).map_err(S::Error::custom)? {
        Value::String(kind) => (kind, Table::new()),
        Value::Table(t) if t.len() == 1 => match t.into_iter().next() {
            Some((kind, Value::Table(keys))) => (kind, keys),
            _ => return Err(S::Error::custom("a kind's keys must be a table")),
        },
        _ => return Err(S::Error::custom("not a kind-tagged enum")),
    };
    Tagged {
        kind: &kind,
        keys: &keys,
    }
    .serialize(s)
}

/// [`deserialize`] and [`serialize`] for an optional table.
pub(crate) mod option {
    use super::*;

    /// An absent table is `None` (with `#[serde(default)]`).
    pub(crate) fn deserialize<'de, D: Deserializer<'de>, T: DeserializeOwned>(
        d: D,
    ) -> Result<Option<T>, D::Error> {
        super::deserialize(d).map(Some)
    }

    /// `None` is skipped (with `skip_serializing_if = "Option::is_none"`).
    pub(crate) fn serialize<S: Serializer, T: Serialize>(
        value: &Option<T>,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        match value {
            Some(v) => super::serialize(v, s),
            None => s.serialize_none(),
        }
    }
}

/// The keys of one table, taken part by part (see the module docs).
pub(crate) struct Keys {
    table: Table,
    taken: Vec<String>,
}

impl Keys {
    /// Reads the table.
    pub(crate) fn read<'de, D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(Self::new(Table::deserialize(d)?))
    }

    /// The keys of `table`.
    pub(crate) fn new(table: Table) -> Self {
        Self {
            table,
            taken: Vec::new(),
        }
    }

    /// `T` with the keys the table gives and `defaults` for the others.
    pub(crate) fn part<T: Serialize + DeserializeOwned>(
        &mut self,
        defaults: &T,
    ) -> Result<T, toml::de::Error> {
        let mut part = Table::try_from(defaults).map_err(toml::de::Error::custom)?;
        for (key, value) in part.iter_mut() {
            if let Some(given) = self.table.remove(key) {
                *value = given;
            }
            self.taken.push(key.clone());
        }
        part.try_into()
    }

    /// Whether the table gives any of `T`'s keys (those of `defaults`).
    pub(crate) fn gives<T: Serialize>(&self, defaults: &T) -> Option<String> {
        let part = Table::try_from(defaults).ok()?;
        part.keys().find(|k| self.table.contains_key(*k)).cloned()
    }

    /// The value of `key`, if the table gives it.
    pub(crate) fn get<T: DeserializeOwned>(
        &mut self,
        key: &str,
    ) -> Result<Option<T>, toml::de::Error> {
        self.taken.push(key.to_owned());
        match self.table.remove(key) {
            None => Ok(None),
            Some(v) => v
                .try_into()
                .map(Some)
                .map_err(|e| toml::de::Error::custom(format!("{} in `{key}`", message(e)))),
        }
    }

    /// The value of `key`, or `default`.
    pub(crate) fn get_or<T: DeserializeOwned>(
        &mut self,
        key: &str,
        default: T,
    ) -> Result<T, toml::de::Error> {
        Ok(self.get(key)?.unwrap_or(default))
    }

    /// The given value of `key` as text (for messages), if any.
    pub(crate) fn peek(&self, key: &str) -> Option<&Value> {
        self.table.get(key)
    }

    /// Every key has been taken; a key left over is an error naming it and those allowed.
    pub(crate) fn finish(self) -> Result<(), toml::de::Error> {
        match self.table.keys().next() {
            None => Ok(()),
            Some(key) => Err(toml::de::Error::custom(format!(
                "unknown field `{key}`, expected one of {}",
                self.taken
                    .iter()
                    .map(|k| format!("`{k}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    #[serde(rename_all = "kebab-case", deny_unknown_fields)]
    enum Shape {
        Dot {},
        Disc { radius: f64 },
    }

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct Holder {
        #[serde(with = "super")]
        shape: Shape,
    }

    #[test]
    fn kinds_round_trip_with_kind_first() {
        let h: Holder = toml::from_str("[shape]\nkind = \"disc\"\nradius = 2.0\n").unwrap();
        assert_eq!(h.shape, Shape::Disc { radius: 2.0 });
        let text = toml::to_string(&h).unwrap();
        assert_eq!(text, "[shape]\nkind = \"disc\"\nradius = 2.0\n");
        let dot: Holder = toml::from_str("[shape]\nkind = \"dot\"\n").unwrap();
        assert_eq!(dot.shape, Shape::Dot {});
    }

    #[test]
    fn errors_name_the_key_or_kind() {
        for (text, needle) in [
            ("[shape]\nkind = \"disc\"\nradius = \"big\"\n", "`radius`"),
            ("[shape]\nkind = \"disc\"\nradius = 1\nrim = 2\n", "rim"),
            ("[shape]\nkind = \"dot\"\nradius = 1\n", "radius"),
            ("[shape]\nkind = \"square\"\n", "square"),
            ("[shape]\nradius = 1\n", "kind"),
        ] {
            let e = toml::from_str::<Holder>(text).unwrap_err().to_string();
            assert!(e.contains(needle), "{needle}: {e}");
        }
    }

    #[test]
    fn keys_take_parts_with_defaults_and_name_leftovers() {
        let table: Table = toml::from_str("kx = 3.0\nmu = 0.5\n").unwrap();
        let mut keys = Keys::new(table);
        let k = keys
            .part(&fractrack_control::KinematicGains::PAPER)
            .unwrap();
        assert_eq!((k.kx, k.ky), (3.0, 20.0));
        let e = keys.finish().unwrap_err().to_string();
        assert!(
            e.contains("unknown field `mu`") && e.contains("`kphi`"),
            "{e}"
        );
        let table: Table = toml::from_str("kx = \"fast\"\n").unwrap();
        let e = Keys::new(table)
            .part(&fractrack_control::KinematicGains::PAPER)
            .unwrap_err()
            .to_string();
        assert!(e.contains("`kx`"), "{e}");
    }
}

/// A TOML value as error messages echo it: TOML's own text, except that a float outside
/// `1e-4 ≤ |x| < 1e15` (or not finite) is written as [`fractrack_fractional::number`] writes
/// it (`1e308`, not a 1 and 308 zeros; `nan`, `inf`), which is valid TOML too.
pub fn toml_text(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(x) => {
            let short = fractrack_fractional::number(*x).to_string();
            if short.contains(['e', 'n']) {
                short
            } else {
                v.to_string()
            }
        }
        toml::Value::String(s) if s.chars().any(char::is_control) => {
            fractrack_results::escape::toml_one_line(s)
        }
        toml::Value::Array(items) => {
            let items: Vec<String> = items.iter().map(toml_text).collect();
            format!("[{}]", items.join(", "))
        }
        toml::Value::Table(t) => {
            let entries: Vec<String> = t
                .iter()
                .map(|(k, v)| {
                    let bare = !k.is_empty()
                        && k.chars()
                            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
                    let key = if bare {
                        k.clone()
                    } else {
                        toml_text(&toml::Value::String(k.clone()))
                    };
                    format!("{key} = {}", toml_text(v))
                })
                .collect();
            format!("{{ {} }}", entries.join(", "))
        }
        other => other.to_string(),
    }
}

#[cfg(test)]
mod toml_text_tests {
    use super::toml_text;

    #[test]
    fn strings_with_control_characters_stay_on_one_line_and_read_back() {
        for s in ["a\nb", "\u{1b}[31m\"q\"\\", "nul\0", "tab\t\r", "\u{85}c1"] {
            let text = toml_text(&toml::Value::String(s.to_owned()));
            assert!(!text.chars().any(char::is_control), "{text:?}");
            let back: toml::Table = toml::from_str(&format!("k = {text}")).unwrap();
            assert_eq!(back["k"].as_str(), Some(s));
        }
        assert_eq!(toml_text(&toml::Value::String("plain".into())), "\"plain\"");
    }

    #[test]
    fn floats_are_short_at_every_magnitude() {
        let f = toml::Value::Float;
        assert_eq!(toml_text(&f(1e308)), "1e308");
        assert_eq!(toml_text(&f(5e-324)), "5e-324");
        assert_eq!(toml_text(&f(f64::NAN)), "nan");
        assert_eq!(toml_text(&f(f64::NEG_INFINITY)), "-inf");
        assert_eq!(toml_text(&f(0.1)), "0.1");
        assert_eq!(toml_text(&f(2.0)), "2.0");
        assert_eq!(
            toml_text(&toml::Value::Array(vec![f(1e308), f(3.0), "a".into()])),
            "[1e308, 3.0, \"a\"]"
        );
        let t: toml::Table = toml::from_str("x = { low = 1e-300, \"a.b\" = 2 }").unwrap();
        assert_eq!(toml_text(&t["x"]), "{ low = 1e-300, \"a.b\" = 2 }");
    }
}
