//! The parameter vector of each tracker kind and its bounds (docs/realistic.md §2.2): what
//! `[tune] trackers = [...]` searches, defined once here.
//!
//! | kind           | tuned (unit; scale; bounds)                                                   | held fixed |
//! |----------------|-------------------------------------------------------------------------------|------------|
//! | `pure-pursuit` | `lookahead_dist` (m; linear; `[0.2, 2.0]`)                                     | `max_linear_vel` 0.5 m/s |
//! | `rpp`          | `lookahead_dist` (m; `[0.2, 2.0]`), `regulated_linear_scaling_min_radius` (m; `[0.1, 3.0]`), `regulated_linear_scaling_min_speed` (m/s; `[0.05, 0.5]`), `approach_velocity_scaling_dist` (m; `[0.05, 2.0]`), all linear | `max_linear_vel` 0.5 m/s, the switches at Nav2's defaults |
//! | `lqr`          | `q_phi` (1/rad²; log; `[0.01, 100]`), `r` (s²/rad²; log; `[0.001, 10]`), `k_s` (1/s; linear; `[0, 5]`) | `q_y` = 1 |
//! | `mpc`          | `q[2]` (δφ, 1/rad²; log; `[0.01, 100]`), `r[0]` (δv, s²/m²; log; `[1e-4, 1]`), `r[1]` (δω, s²/rad²; log; `[1e-4, 1]`), `r_d[0]` (Δv, s²/m²; log; `[1e-4, 10]`), `r_d[1]` (Δω, s²/rad²; log; `[1e-3, 100]`) | `q[0]` = `q[1]` = 1, `horizon` 15 |
//! | `mppi`         | `temperature` (log; `[0.01, 3]`), the cost weights of `PathFollowCritic`, `PathAlignCritic`, `PathAngleCritic` and `GoalCritic` (log; `[0.1, 100]`) | `batch_size` 200 |
//!
//! # Why these ranges
//!
//! - **Lookahead** `[0.2, 2.0]` m: below 0.2 m (four path poses at 0.05 m) pure pursuit's
//!   curvature `2 y_L / L²` amplifies the measured pose's noise into ω; above 2 m it cuts
//!   every corner of the paths (the L-shape's and the circle's radius is 2–4 m).
//! - **RPP's regulation**: the minimum radius `[0.1, 3.0]` m spans "never slow down" to "slow
//!   down on every curve of the paths"; the minimum speed `[0.05, 0.5]` m/s runs from Nav2's
//!   approach speed to the top speed; the approach distance `[0.05, 2.0]` m from "no approach
//!   scaling" to a third of the shortest path.
//! - **Weights on a log scale**: LQR's gain and MPC's minimiser depend only on the ratios of
//!   their weights (scaling every weight scales the cost, not its minimiser), so one weight of
//!   each is the unit — LQR's `q_y` = 1 (1/m²), MPC's position weights `q[0]` = `q[1]` = 1
//!   (1/m², equal because the world frame has no preferred direction) — and the others range
//!   over four decades either side of their defaults, sampled uniformly in `ln w`: a weight's
//!   effect is multiplicative, so a step of CMA-ES means the same at 0.01 and at 10.
//! - **LQR's `k_s`** `[0, 5]` 1/s: the along-track gain; 0 ignores the lead of the reference,
//!   5 closes the along-track loop at 5 rad/s, a quarter of the 20 Hz control rate's
//!   Nyquist frequency.
//! - **MPPI**: the temperature `[0.01, 3]` (Nav2's 0.3 a decade either way and more towards
//!   greedy), the path critics' and the goal critic's weights `[0.1, 100]` (Nav2's 5–14 about a
//!   decade either way); the other critics keep Nav2's weights. `batch_size` is held at 200
//!   (Nav2's 1000) so that a tuning of 400 evaluations and the comparison's 250 replicates fit
//!   their time: MPPI's cost per period is proportional to the batch.
//!
//! The speeds stay at the comparison's 0.5 m/s for every tracker (`max_linear_vel`, MPPI's
//! `vx_max`, `[tracker] speed`): the objective scores the cross-track error only, which a
//! slower robot lowers, so the speed is not a tuned parameter. Every search starts from the
//! kind's defaults (Nav2's values, or the project's where Nav2 has none), read from the
//! tracker's own defaults, so there is one definition of each default.

use fractrack_sim::scenario::{TrackerKind, TrackerSection};

use crate::error::TuneError;
use fractrack_study::FileError;

/// Where a tuned value goes in the `[tracker]` table: a key, a key of a nested table
/// (`PathFollowCritic.cost_weight`), or an element of an array (`q[2]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slot {
    /// the keys from the `[tracker]` table down to the value
    pub path: &'static [&'static str],
    /// the element of the array at `path`, if the value is one
    pub index: Option<usize>,
}

impl Slot {
    /// The slot as a tuning's outputs name it: `lookahead_dist`, `PathFollowCritic.cost_weight`,
    /// `q[2]`.
    pub fn name(&self) -> String {
        let keys = self.path.join(".");
        match self.index {
            Some(i) => format!("{keys}[{i}]"),
            None => keys,
        }
    }

    /// The slot's value in `table` (a number, or an array's element), if present.
    pub fn get(&self, table: &toml::Table) -> Option<f64> {
        let (last, parents) = self.path.split_last()?;
        let mut t = table;
        for k in parents {
            t = t.get(*k)?.as_table()?;
        }
        let v = t.get(*last)?;
        let v = match self.index {
            Some(i) => v.as_array()?.get(i)?,
            None => v,
        };
        match v {
            toml::Value::Float(f) => Some(*f),
            toml::Value::Integer(i) => Some(*i as f64),
            _ => None,
        }
    }

    /// Sets the slot's value in `table`, creating the nested tables on the way; an array
    /// element is set in the array already there (the kind's default array, which
    /// [`TrackerSpace::table`] copies in first). Returns whether the value was placed.
    pub fn set(&self, table: &mut toml::Table, value: f64) -> bool {
        let Some((last, parents)) = self.path.split_last() else {
            return false;
        };
        let mut t = table;
        for k in parents {
            let entry = t
                .entry((*k).to_owned())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            let Some(next) = entry.as_table_mut() else {
                return false;
            };
            t = next;
        }
        match self.index {
            None => {
                t.insert((*last).to_owned(), toml::Value::Float(value));
                true
            }
            Some(i) => match t.get_mut(*last).and_then(|a| a.as_array_mut()) {
                Some(a) if i < a.len() => {
                    a[i] = toml::Value::Float(value);
                    true
                }
                _ => false,
            },
        }
    }
}

/// One tuned tracker parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackerParameter {
    /// where it goes in `[tracker]`
    pub slot: Slot,
    /// lower bound, in the parameter's unit (the module docs' table)
    pub low: f64,
    /// upper bound (`> low`)
    pub high: f64,
    /// searched uniformly in `ln x` (weights) rather than in `x`
    pub log: bool,
    /// where the search starts: the kind's default, clamped into the bounds
    pub start: f64,
}

impl TrackerParameter {
    /// The value at unit coordinate `u` (clamped to `[0, 1]`).
    pub fn value(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        if self.log {
            (self.low.ln() + (self.high.ln() - self.low.ln()) * u).exp()
        } else {
            self.low + (self.high - self.low) * u
        }
    }

    /// The unit coordinate of `x` (the inverse of [`Self::value`], clamped to `[0, 1]`).
    pub fn unit(&self, x: f64) -> f64 {
        let u = if self.log {
            (x.ln() - self.low.ln()) / (self.high.ln() - self.low.ln())
        } else {
            (x - self.low) / (self.high - self.low)
        };
        u.clamp(0.0, 1.0)
    }
}

/// A fixed value a tuned table always gets (`batch_size = 200`, `q = [1, 1, …]`'s unit
/// weights are the kind's defaults and need none).
#[derive(Debug, Clone, PartialEq)]
pub struct Fixed {
    /// the `[tracker]` key
    pub key: &'static str,
    /// its value
    pub value: toml::Value,
}

/// A tracker kind's vector: its tuned parameters and the keys held fixed.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackerSpace {
    /// the `[tracker] kind`
    pub kind: &'static str,
    /// the tuned parameters, in vector order
    pub parameters: Vec<TrackerParameter>,
    /// keys every tuned table of this kind gets besides the tuned ones
    pub fixed: Vec<Fixed>,
    /// the kind's `[tracker]` table with every default filled in (where the starts and the
    /// arrays that slots index come from)
    pub defaults: toml::Table,
}

/// `(slot, low, high, log)`: one row of the module docs' table.
type Row = (Slot, f64, f64, bool);

const fn key(k: &'static [&'static str]) -> Slot {
    Slot {
        path: k,
        index: None,
    }
}

const fn element(k: &'static [&'static str], i: usize) -> Slot {
    Slot {
        path: k,
        index: Some(i),
    }
}

/// The tracker kinds that have a space, in the comparison's order.
pub const TUNABLE_KINDS: [&str; 5] = ["pure-pursuit", "rpp", "lqr", "mpc", "mppi"];

/// MPPI's batch in a tuning (Nav2's default is 1000; the module docs say why).
pub const MPPI_BATCH_SIZE: i64 = 200;

fn rows(kind: &str) -> Option<(Vec<Row>, Vec<Fixed>)> {
    const LOOKAHEAD: Row = (key(&["lookahead_dist"]), 0.2, 2.0, false);
    Some(match kind {
        "pure-pursuit" => (vec![LOOKAHEAD], Vec::new()),
        "rpp" => (
            vec![
                LOOKAHEAD,
                (
                    key(&["regulated_linear_scaling_min_radius"]),
                    0.1,
                    3.0,
                    false,
                ),
                (
                    key(&["regulated_linear_scaling_min_speed"]),
                    0.05,
                    0.5,
                    false,
                ),
                (key(&["approach_velocity_scaling_dist"]), 0.05, 2.0, false),
            ],
            Vec::new(),
        ),
        "lqr" => (
            vec![
                (key(&["q_phi"]), 0.01, 100.0, true),
                (key(&["r"]), 0.001, 10.0, true),
                (key(&["k_s"]), 0.0, 5.0, false),
            ],
            Vec::new(),
        ),
        "mpc" => (
            vec![
                (element(&["q"], 2), 0.01, 100.0, true),
                (element(&["r"], 0), 1e-4, 1.0, true),
                (element(&["r"], 1), 1e-4, 1.0, true),
                (element(&["r_d"], 0), 1e-4, 10.0, true),
                (element(&["r_d"], 1), 1e-3, 100.0, true),
            ],
            Vec::new(),
        ),
        "mppi" => (
            vec![
                (key(&["temperature"]), 0.01, 3.0, true),
                (key(&["PathFollowCritic", "cost_weight"]), 0.1, 100.0, true),
                (key(&["PathAlignCritic", "cost_weight"]), 0.1, 100.0, true),
                (key(&["PathAngleCritic", "cost_weight"]), 0.1, 100.0, true),
                (key(&["GoalCritic", "cost_weight"]), 0.1, 100.0, true),
            ],
            vec![Fixed {
                key: "batch_size",
                value: toml::Value::Integer(MPPI_BATCH_SIZE),
            }],
        ),
        _ => return None,
    })
}

/// The kind's `[tracker]` table with every default, as the scenario reads and writes it.
fn defaults_of(kind: &str) -> Option<toml::Table> {
    let mut t = toml::Table::new();
    t.insert("kind".to_owned(), toml::Value::String(kind.to_owned()));
    let section: TrackerSection = toml::Value::Table(t).try_into().ok()?;
    if !matches!(section.kind, TrackerKind::Tracker(_)) {
        return None;
    }
    match toml::Value::try_from(&section).ok()? {
        toml::Value::Table(t) => Some(t),
        _ => None,
    }
}

/// The keys every tracker's `[tracker]` has, with the scenario's defaults for a tracker
/// other than the paper's law: `period` (0.05 s) and `speed` (0.5 m/s).
pub fn shared_defaults() -> toml::Table {
    let mut t = toml::Table::new();
    t.insert(
        "kind".to_owned(),
        toml::Value::String("pure-pursuit".to_owned()),
    );
    let mut out = toml::Table::new();
    if let Ok(section) = toml::Value::Table(t).try_into::<TrackerSection>() {
        out.insert("period".to_owned(), toml::Value::Float(section.period()));
        out.insert("speed".to_owned(), toml::Value::Float(section.speed));
    }
    out
}

impl TrackerSpace {
    /// The space of tracker `kind`; an error naming `[tune] trackers` and the kind if it has
    /// none (`lyapunov`: its gains stay the paper's; an unknown kind).
    pub fn of(kind: &str, origin: &str) -> Result<Self, TuneError> {
        let bad = |message: String| {
            TuneError::from(FileError::Key {
                origin: origin.to_owned(),
                key: "[tune] trackers".to_owned(),
                value: format!("\"{kind}\""),
                message,
            })
        };
        let Some(&name) = TUNABLE_KINDS.iter().find(|k| **k == kind) else {
            let why = if kind == "lyapunov" {
                "the paper's law keeps the paper's kinematic gains: its rows of the comparison \
                 are the four tuned inner loops (tune those with `controllers`)"
            } else {
                "not a tracker kind with a parameter space"
            };
            return Err(bad(format!(
                "{why} (expected one of {})",
                TUNABLE_KINDS.join(", ")
            )));
        };
        let (rows, fixed) = rows(name).ok_or_else(|| bad("no parameter space".to_owned()))?;
        let defaults = defaults_of(name)
            .ok_or_else(|| bad("the tracker's defaults do not read back".to_owned()))?;
        let mut parameters = Vec::with_capacity(rows.len());
        for (slot, low, high, log) in rows {
            let default = slot.get(&defaults).ok_or_else(|| {
                bad(format!(
                    "its default table has no number at {} (a parameter renamed?)",
                    slot.name()
                ))
            })?;
            parameters.push(TrackerParameter {
                slot,
                low,
                high,
                log,
                start: default.clamp(low, high),
            });
        }
        Ok(Self {
            kind: name,
            parameters,
            fixed,
            defaults,
        })
    }

    /// The number of parameters.
    pub fn dim(&self) -> usize {
        self.parameters.len()
    }

    /// The starting point in unit-cube coordinates.
    pub fn start_unit(&self) -> Vec<f64> {
        self.parameters.iter().map(|q| q.unit(q.start)).collect()
    }

    /// The parameter values of a unit-cube point.
    pub fn point(&self, unit: &[f64]) -> Vec<f64> {
        self.parameters
            .iter()
            .zip(unit)
            .map(|(q, &u)| q.value(u))
            .collect()
    }

    /// The `[tracker]` table of the values `x` over `common` (period, speed, …): `kind`, then
    /// `common`, then the fixed keys, then the tuned values (an indexed slot's whole array,
    /// the kind's default with the tuned elements in place).
    pub fn table(&self, x: &[f64], common: &toml::Table) -> toml::Table {
        let mut t = toml::Table::new();
        t.insert("kind".to_owned(), toml::Value::String(self.kind.to_owned()));
        for (k, v) in common {
            t.insert(k.clone(), v.clone());
        }
        for f in &self.fixed {
            t.insert(f.key.to_owned(), f.value.clone());
        }
        for (q, &v) in self.parameters.iter().zip(x) {
            if q.slot.index.is_some() {
                let first = q.slot.path.first().copied().unwrap_or_default();
                if let (false, Some(d)) = (t.contains_key(first), self.defaults.get(first)) {
                    t.insert(first.to_owned(), d.clone());
                }
            }
            // every slot is placed: the arrays are the kind's defaults (checked by `of`)
            q.slot.set(&mut t, v);
        }
        t
    }

    /// The tuned keys' names, in vector order.
    pub fn names(&self) -> Vec<String> {
        self.parameters.iter().map(|q| q.slot.name()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_has_a_space_whose_start_is_its_default() {
        for kind in TUNABLE_KINDS {
            let s = TrackerSpace::of(kind, "t.toml").unwrap();
            assert!(s.dim() >= 1, "{kind}");
            for q in &s.parameters {
                assert!(
                    q.low < q.high && q.low <= q.start && q.start <= q.high,
                    "{q:?}"
                );
                if q.log {
                    assert!(q.low > 0.0, "{q:?}");
                }
                // the defaults are inside the ranges (nothing was clamped)
                assert_eq!(Some(q.start), q.slot.get(&s.defaults), "{kind} {q:?}");
            }
            let x = s.point(&s.start_unit());
            for (q, v) in s.parameters.iter().zip(&x) {
                assert!(
                    (q.start - v).abs() <= 1e-12 * q.start.abs().max(1.0),
                    "{q:?} {v}"
                );
            }
            // the table at the start reads back as a [tracker] with those values
            let t = s.table(&x, &toml::Table::new());
            let section: TrackerSection = toml::Value::Table(t.clone()).try_into().unwrap();
            assert_eq!(section.name(), kind);
            for (q, v) in s.parameters.iter().zip(&x) {
                assert_eq!(q.slot.get(&t), Some(*v), "{kind}");
            }
        }
    }

    #[test]
    fn the_shared_defaults_are_the_scenarios() {
        let d = shared_defaults();
        assert_eq!(d["period"].as_float(), Some(0.05));
        assert_eq!(d["speed"].as_float(), Some(0.5));
    }

    #[test]
    fn log_scale_maps_the_ends_and_the_middle() {
        let q = TrackerParameter {
            slot: key(&["r"]),
            low: 0.01,
            high: 100.0,
            log: true,
            start: 1.0,
        };
        assert!((q.value(0.0) - 0.01).abs() < 1e-15);
        assert!((q.value(1.0) - 100.0).abs() < 1e-12);
        assert!((q.value(0.5) - 1.0).abs() < 1e-12);
        assert!((q.unit(1.0) - 0.5).abs() < 1e-12);
        assert_eq!(q.value(7.0), q.value(1.0));
    }

    #[test]
    fn mpc_keeps_its_unit_weights_and_mppi_its_batch() {
        let s = TrackerSpace::of("mpc", "t.toml").unwrap();
        let x: Vec<f64> = s.parameters.iter().map(|q| q.high).collect();
        let t = s.table(&x, &toml::Table::new());
        let q = t["q"].as_array().unwrap();
        assert_eq!(q[0].as_float(), Some(1.0));
        assert_eq!(q[1].as_float(), Some(1.0));
        assert_eq!(q[2].as_float(), Some(100.0));
        let s = TrackerSpace::of("mppi", "t.toml").unwrap();
        let t = s.table(&s.point(&s.start_unit()), &toml::Table::new());
        assert_eq!(t["batch_size"].as_integer(), Some(MPPI_BATCH_SIZE));
        assert!(t["PathFollowCritic"]["cost_weight"].is_float());
    }

    #[test]
    fn kinds_without_a_space_are_named() {
        for (kind, want) in [
            ("lyapunov", "keeps the paper's kinematic gains"),
            ("pp", "not a tracker kind"),
        ] {
            let e = TrackerSpace::of(kind, "t.toml").unwrap_err().to_string();
            assert!(
                e.contains(&format!("[tune] trackers = \"{kind}\"")) && e.contains(want),
                "{e}"
            );
        }
    }
}
