//! `[tracker]`: the outer law that maps what the robot measures to a command `(v, ω)` every
//! `period` (docs/trackers.md §1, §6). Absent: today's behaviour (the paper's law inside
//! `[controller]`).
//!
//! ```toml
//! [tracker]
//! kind = "lyapunov"     # a kind of fractrack_trackers::TrackerParams, or "open-loop"
//! period = 0.05         # s, the tracker's control period (default 0.05, Nav2's 20 Hz;
//!                       # lyapunov on the full robot: simulation.dt, every step)
//! speed = 0.5           # m/s, v_d of the time-indexed trackers (default 0.5)
//! kx = 1.5              # the kind's own keys (lyapunov: kx, ky, kphi)
//! # open-loop: commands = "cmd.csv" (columns t,v,w; relative to the scenario file)
//! ```

use serde::{Deserialize, Serialize};
use toml::{Table, Value};

use fractrack_trackers::TrackerParams;

use super::kind::{Tagged, message, split};

/// The tracker's control period by default, s (Nav2's 20 Hz).
pub const DEFAULT_PERIOD: f64 = 0.05;
/// The time-indexed trackers' reference speed by default, m/s (Nav2's `max_linear_vel`).
pub const DEFAULT_SPEED: f64 = 0.5;

const OPEN_LOOP: &str = "open-loop";

/// What gives the commands.
#[derive(Debug, Clone, PartialEq)]
// parsed once per scenario and never moved in a step loop: the size does not matter
#[allow(clippy::large_enum_variant)]
pub enum TrackerKind {
    /// a tracker with its parameters
    Tracker(TrackerParams),
    /// `(v, ω)` commands from a CSV file (`commands`, columns `t,v,w`, made absolute when the
    /// scenario file is read)
    OpenLoop {
        /// the command file
        commands: String,
    },
}

/// `[tracker]`.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackerSection {
    /// the kind and its keys
    pub kind: TrackerKind,
    /// the tracker's control period `T_c`, s (> 0); `None`: the default, [`DEFAULT_PERIOD`],
    /// but `simulation.dt` for the paper's law (`lyapunov`) on the full robot (every step
    /// `dt`, docs/trackers.md §1) — [`TrackerSection::period`]
    pub period: Option<f64>,
    /// the time-indexed trackers' reference speed `v_d`, m/s (> 0; default 0.5)
    pub speed: f64,
}

impl TrackerSection {
    /// The control period `T_c`, s: the one given, else [`DEFAULT_PERIOD`] (what the lagged
    /// unicycle uses).
    pub fn period(&self) -> f64 {
        self.period.unwrap_or(DEFAULT_PERIOD)
    }

    /// The control period on the full robot, whose executor steps every `dt` (s): the one
    /// given, else `dt` for the paper's law (`lyapunov`: every step) and [`DEFAULT_PERIOD`]
    /// for the others.
    pub fn period_on_full_robot(&self, dt: f64) -> f64 {
        match (&self.kind, self.period) {
            (_, Some(p)) => p,
            (TrackerKind::Tracker(fractrack_trackers::TrackerParams::Lyapunov(_)), None) => dt,
            (_, None) => DEFAULT_PERIOD,
        }
    }

    /// The kind's name as scenario files spell it.
    pub fn name(&self) -> &'static str {
        match &self.kind {
            TrackerKind::Tracker(p) => p.kind(),
            TrackerKind::OpenLoop { .. } => OPEN_LOOP,
        }
    }
}

#[derive(Serialize)]
struct Common<'a, K: Serialize> {
    /// absent: the plant's default (kept so, so that a filled-in file keeps its meaning)
    #[serde(skip_serializing_if = "Option::is_none")]
    period: Option<f64>,
    speed: f64,
    #[serde(flatten)]
    keys: &'a K,
}

impl Serialize for TrackerSection {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::Error;
        let mut keys = match &self.kind {
            TrackerKind::OpenLoop { commands } => {
                let mut t = Table::new();
                t.insert("commands".to_owned(), Value::String(commands.clone()));
                t
            }
            TrackerKind::Tracker(p) => match Value::try_from(p).map_err(S::Error::custom)? {
                Value::Table(t) => match t.into_iter().next() {
                    Some((_, Value::Table(keys))) => keys,
                    _ => Table::new(),
                },
                _ => Table::new(),
            },
        };
        keys.remove("period");
        keys.remove("speed");
        Tagged {
            kind: self.name(),
            keys: &Common {
                period: self.period,
                speed: self.speed,
                keys: &keys,
            },
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for TrackerSection {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let err = |e: String| D::Error::custom(format!("[tracker]: {e}"));
        let (kind, mut keys) = split(d)?;
        let has_period = keys.contains_key("period");
        let mut number = |key: &str, default: f64| -> Result<f64, D::Error> {
            match keys.remove(key) {
                None => Ok(default),
                Some(Value::Float(x)) => Ok(x),
                Some(Value::Integer(i)) => Ok(i as f64),
                Some(other) => Err(err(format!(
                    "invalid type for `{key}`: {}, expected a number",
                    other.type_str()
                ))),
            }
        };
        // absent: the default of the plant it runs on (TrackerSection::period_on_full_robot)
        let period = match has_period {
            true => Some(number("period", DEFAULT_PERIOD)?),
            false => None,
        };
        let speed = number("speed", DEFAULT_SPEED)?;
        let kind = if kind == OPEN_LOOP {
            let commands = match keys.remove("commands") {
                Some(Value::String(c)) => c,
                Some(other) => {
                    return Err(err(format!(
                        "invalid type for `commands`: {}, expected a string (a CSV file t,v,w)",
                        other.type_str()
                    )));
                }
                None => return Err(err("missing field `commands` (a CSV file t,v,w)".into())),
            };
            if let Some(k) = keys.keys().next() {
                return Err(err(format!(
                    "unknown field `{k}`, expected one of `period`, `speed`, `commands`"
                )));
            }
            TrackerKind::OpenLoop { commands }
        } else {
            if !TrackerParams::KINDS.contains(&kind.as_str()) {
                return Err(err(format!(
                    "unknown tracker kind `{kind}`, expected one of {}, `{OPEN_LOOP}`",
                    TrackerParams::KINDS
                        .iter()
                        .map(|k| format!("`{k}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                )));
            }
            let mut outer = Table::new();
            outer.insert(kind, Value::Table(keys));
            let params: TrackerParams = Value::Table(outer)
                .try_into()
                .map_err(|e| err(message(e)))?;
            TrackerKind::Tracker(params)
        };
        Ok(Self {
            kind,
            period,
            speed,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fractrack_trackers::LyapunovParams;

    #[derive(Debug, Serialize, Deserialize, PartialEq)]
    struct Holder {
        tracker: TrackerSection,
    }

    fn parse(text: &str) -> Result<TrackerSection, String> {
        toml::from_str::<Holder>(text)
            .map(|h| h.tracker)
            .map_err(|e| e.to_string())
    }

    #[test]
    fn keys_defaults_and_round_trip() {
        let t = parse("[tracker]\nkind = \"lyapunov\"\nky = 10\n").unwrap();
        assert_eq!((t.period(), t.speed), (0.05, 0.5));
        assert_eq!(
            t.kind,
            TrackerKind::Tracker(TrackerParams::Lyapunov(LyapunovParams {
                ky: 10.0,
                ..Default::default()
            }))
        );
        let text = toml::to_string(&Holder { tracker: t.clone() }).unwrap();
        // no period given: none written (the plant's default, dt for lyapunov on the full
        // robot, stays the default when the filled-in file is read back)
        assert!(
            text.starts_with("[tracker]\nkind = \"lyapunov\"\nspeed = 0.5\n"),
            "{text}"
        );
        assert_eq!(parse(&text).unwrap(), t);
        let o =
            parse("[tracker]\nkind = \"open-loop\"\ncommands = \"c.csv\"\nperiod = 0.1\n").unwrap();
        assert_eq!(o.name(), "open-loop");
        let text = toml::to_string(&Holder { tracker: o.clone() }).unwrap();
        assert_eq!(parse(&text).unwrap(), o);
    }

    #[test]
    fn bad_keys_are_named() {
        for (text, needle) in [
            ("[tracker]\nkind = \"lyapunov\"\nkq = 1\n", "kq"),
            ("[tracker]\nkind = \"lyapunov\"\nperiod = \"x\"\n", "period"),
            ("[tracker]\nkind = \"pp\"\n", "unknown tracker kind `pp`"),
            ("[tracker]\nkind = \"open-loop\"\n", "commands"),
            (
                "[tracker]\nkind = \"open-loop\"\ncommands = \"c\"\nkx = 1\n",
                "kx",
            ),
            ("[tracker]\nperiod = 1\n", "kind"),
        ] {
            let e = parse(text).unwrap_err();
            assert!(e.contains(needle), "{needle}: {e}");
        }
    }
}
