//! The plain input types of a report: what a controller comparison produced.
//!
//! These types do not depend on the simulation crate: the caller copies its results into them.
//! All quantities are SI.

use std::collections::BTreeSet;

use serde::{Deserialize, Serialize};

use crate::ReportError;

/// The metric keys of one run, in the order of `metrics.json` / `metrics.csv` (scenarios.md §4).
pub const METRIC_KEYS: [&str; 13] = [
    "iae",
    "ise",
    "itae",
    "rmse",
    "max_error",
    "max_error_last_half",
    "final_error",
    "convergence_time_5cm",
    "convergence_time_1cm",
    "rise_time",
    "heading_iae",
    "control_effort",
    "peak_torque",
];

/// The name of the paper's proposed controller, whose claims the report checks.
pub const PROPOSED_CONTROLLER: &str = "fuzzy-fopidf";

/// A whole comparison: how it was set up, and every run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    /// how the runs were configured (robot, time step, gains, ...)
    pub setup: Setup,
    /// one entry per (trajectory, controller); the order of first appearance of each
    /// trajectory and controller is the order of the table rows and the figure legends
    pub runs: Vec<RunData>,
}

/// The setup of a comparison as ordered key/value text, shown verbatim (escaped) in the report.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Setup {
    /// report title, e.g. `Fuzzy-FOPIDF vs PID, FOPID, Fuzzy-PID`
    pub title: String,
    /// `(key, value)` pairs in display order, e.g. `("dt", "0.001 s")`
    pub entries: Vec<(String, String)>,
}

impl Setup {
    /// A setup with a title and no entries.
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            entries: Vec::new(),
        }
    }

    /// Appends one `key: value` entry.
    #[must_use]
    pub fn with(mut self, key: impl Into<String>, value: impl Into<String>) -> Self {
        self.entries.push((key.into(), value.into()));
        self
    }
}

/// One run: a trajectory tracked by one controller.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunData {
    /// trajectory name as in scenarios.md, e.g. `circle` (becomes part of file names)
    pub trajectory: String,
    /// controller name, e.g. `fuzzy-fopidf` (`pid`, `fopid`, `fuzzy-pid`, `fuzzy-fopidf` get
    /// the paper's labels and fixed colours; other names are shown as given)
    pub controller: String,
    /// the sampled signals, one entry per stored sample
    pub series: Series,
    /// the run's metrics (scenarios.md §4)
    pub metrics: Metrics,
    /// `Some(reason)` when the run stopped early (diverged); its metrics then cover only the
    /// computed part and the run is never counted as best
    #[serde(default)]
    pub incomplete: Option<String>,
}

/// The time series of one run. Every column has the length of `t`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// sample times, s
    pub t: Vec<f64>,
    /// reference x position, m (world frame)
    pub x_d: Vec<f64>,
    /// reference y position, m (world frame)
    pub y_d: Vec<f64>,
    /// tracked point's x position, m (world frame)
    pub x: Vec<f64>,
    /// tracked point's y position, m (world frame)
    pub y: Vec<f64>,
    /// right-wheel torque, N·m
    pub tau_r: Vec<f64>,
    /// left-wheel torque, N·m
    pub tau_l: Vec<f64>,
    /// the gains scheduled by the fuzzy system (fuzzy controllers only)
    #[serde(default)]
    pub gains: Option<ScheduledGains>,
    /// heading φ of the robot, rad (empty: not recorded; the run is then not animated)
    #[serde(default)]
    pub phi: Vec<f64>,
}

/// Gains scheduled over time by a fuzzy controller (one entry per sample of [`Series::t`]).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ScheduledGains {
    /// proportional gain K_P, N·m per (m/s) in the v channel, N·m per (rad/s) in ω
    pub k_p: Vec<f64>,
    /// integral gain K_I
    pub k_i: Vec<f64>,
    /// derivative gain K_D
    pub k_d: Vec<f64>,
    /// the scheduler's input e_v = v_ref − v, m/s (empty: not recorded)
    #[serde(default)]
    pub e_v: Vec<f64>,
    /// the scheduler's input e_ω = ω_ref − ω, rad/s (empty: not recorded)
    #[serde(default)]
    pub e_omega: Vec<f64>,
}

/// The metrics of one run (scenarios.md §4). `None` means "never" for the convergence and
/// rise times; for the other keys it means "not available".
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// ∫ e dt, m·s
    pub iae: Option<f64>,
    /// ∫ e² dt, m²·s
    pub ise: Option<f64>,
    /// ∫ t·e dt, m·s²
    pub itae: Option<f64>,
    /// sqrt(ISE / t_n), m
    pub rmse: Option<f64>,
    /// max e over all samples, m
    pub max_error: Option<f64>,
    /// max e over the samples with k ≥ n/2, m
    pub max_error_last_half: Option<f64>,
    /// e(T), m
    pub final_error: Option<f64>,
    /// first time after which e ≤ 5 cm for good, s
    pub convergence_time_5cm: Option<f64>,
    /// first time after which e ≤ 1 cm for good, s
    pub convergence_time_1cm: Option<f64>,
    /// t10 − t90 of the error decay, s
    pub rise_time: Option<f64>,
    /// ∫ |e_φ| dt, rad·s
    pub heading_iae: Option<f64>,
    /// Σ (τ_r² + τ_l²)·dt, N²·m²·s
    pub control_effort: Option<f64>,
    /// max |τ| over both wheels, N·m
    pub peak_torque: Option<f64>,
}

impl Metrics {
    /// Sets a metric by its key (one of [`METRIC_KEYS`]).
    ///
    /// # Example
    /// ```
    /// let mut m = fractrack_report::Metrics::default();
    /// m.set("rise_time", Some(2.5)).unwrap();
    /// assert_eq!(m.rise_time, Some(2.5));
    /// assert!(m.set("iea", Some(1.0)).is_err());
    /// ```
    pub fn set(&mut self, key: &str, value: Option<f64>) -> Result<(), ReportError> {
        let slot = match key {
            "iae" => &mut self.iae,
            "ise" => &mut self.ise,
            "itae" => &mut self.itae,
            "rmse" => &mut self.rmse,
            "max_error" => &mut self.max_error,
            "max_error_last_half" => &mut self.max_error_last_half,
            "final_error" => &mut self.final_error,
            "convergence_time_5cm" => &mut self.convergence_time_5cm,
            "convergence_time_1cm" => &mut self.convergence_time_1cm,
            "rise_time" => &mut self.rise_time,
            "heading_iae" => &mut self.heading_iae,
            "control_effort" => &mut self.control_effort,
            "peak_torque" => &mut self.peak_torque,
            _ => {
                return Err(ReportError::UnknownMetric {
                    key: key.to_string(),
                });
            }
        };
        *slot = value;
        Ok(())
    }

    /// Metrics from `(key, value)` pairs, e.g. a `BTreeMap<String, Option<f64>>`; keys not
    /// given stay `None`, an unknown key is an error.
    pub fn from_pairs<K: AsRef<str>>(
        pairs: impl IntoIterator<Item = (K, Option<f64>)>,
    ) -> Result<Self, ReportError> {
        let mut m = Self::default();
        for (k, v) in pairs {
            m.set(k.as_ref(), v)?;
        }
        Ok(m)
    }

    /// The value of a metric by its key (one of [`METRIC_KEYS`]); `None` for an unknown key
    /// or a missing value.
    ///
    /// # Example
    /// ```
    /// let m = fractrack_report::Metrics { iae: Some(0.5), ..Default::default() };
    /// assert_eq!(m.get("iae"), Some(0.5));
    /// assert_eq!(m.get("rise_time"), None);
    /// ```
    pub fn get(&self, key: &str) -> Option<f64> {
        match key {
            "iae" => self.iae,
            "ise" => self.ise,
            "itae" => self.itae,
            "rmse" => self.rmse,
            "max_error" => self.max_error,
            "max_error_last_half" => self.max_error_last_half,
            "final_error" => self.final_error,
            "convergence_time_5cm" => self.convergence_time_5cm,
            "convergence_time_1cm" => self.convergence_time_1cm,
            "rise_time" => self.rise_time,
            "heading_iae" => self.heading_iae,
            "control_effort" => self.control_effort,
            "peak_torque" => self.peak_torque,
            _ => None,
        }
    }
}

/// The actuator capability the peak torques are compared with in the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ActuatorReference {
    /// what it describes, e.g. `Pioneer 3-DX drive (per wheel)`
    pub name: String,
    /// torque per wheel that the drive can sustain, N·m
    pub continuous_torque: f64,
    /// short-time (stall) torque per wheel, N·m, if known
    pub stall_torque: Option<f64>,
    /// where the figure comes from and how it was derived (shown in the report)
    pub source: String,
}

impl ActuatorReference {
    /// Mass of a Pioneer 3-DX, kg (Adept MobileRobots' specifications as reproduced in the
    /// Webots user guide, `cyberbotics/webots-doc`,
    /// `guide/using-the-pioneer-3-at-and-pioneer-3-dx-robots.md`).
    pub const P3DX_MASS: f64 = 9.0;
    /// Operating payload of a Pioneer 3-DX, kg (same source).
    pub const P3DX_PAYLOAD: f64 = 17.0;
    /// Steepest grade a Pioneer 3-DX traverses, rise/run (25 %, same source).
    pub const P3DX_MAX_GRADE: f64 = 0.25;
    /// Drive-wheel radius of a Pioneer 3-DX, m (195 mm wheels; the Webots model,
    /// `cyberbotics/webots`, `docs/guide/pioneer-3dx.md`, stands the robot 0.0975 m high on
    /// its wheel axles).
    pub const P3DX_WHEEL_RADIUS: f64 = 0.0975;
    /// Standard gravity, m/s².
    pub const G: f64 = 9.80665;

    /// The torque per wheel a Pioneer 3-DX's drive must sustain to do what its specification
    /// says it does: hold its steepest rated grade (25 %) with its operating payload
    /// (9 kg + 17 kg), the weight shared by its two drive wheels:
    ///
    /// τ = (m + m_payload)·g·sin(atan 0.25)·r / 2 ≈ 3.0 N·m.
    ///
    /// This is a lower bound on what the motors give continuously, derived from a
    /// performance figure because no torque rating of the gearmotors was found; no stall
    /// figure is claimed.
    ///
    /// # Example
    /// ```
    /// let a = fractrack_report::ActuatorReference::pioneer_3dx();
    /// assert!((a.continuous_torque - 3.01).abs() < 0.01);
    /// ```
    pub fn pioneer_3dx() -> Self {
        let mass = Self::P3DX_MASS + Self::P3DX_PAYLOAD;
        let sin_grade = Self::P3DX_MAX_GRADE.atan().sin();
        let per_kg = Self::G * sin_grade * Self::P3DX_WHEEL_RADIUS / 2.0;
        let torque = mass * per_kg;
        Self {
            name: "Pioneer 3-DX drive, per wheel".to_string(),
            continuous_torque: torque,
            stall_torque: None,
            source: format!(
                "Derived from the robot's specification, not a motor rating. Adept \
                 MobileRobots' Pioneer 3-DX specifications (as reproduced in the Webots user \
                 guide, cyberbotics/webots-doc, guide/using-the-pioneer-3-at-and-pioneer-3-dx-\
                 robots.md) give a weight of {m} kg, an operating payload of {p} kg and a \
                 maximum traversable grade of {g} %; its wheels are 195 mm in diameter \
                 (r = {r} m). Holding the loaded robot ({tm} kg) on that grade takes \
                 m·g·sin(atan {gr})·r/2 = {torque:.2} N·m at each of the two drive wheels, \
                 which the drive must therefore sustain. Assumptions: the caster carries no \
                 driving load and the grade is held at constant speed; a newer Webots page \
                 (cyberbotics/webots, docs/guide/pioneer-3dx.md) quotes a payload of up to \
                 23 kg, which would give {alt:.2} N·m. No torque rating of the Pioneer's \
                 gearmotors was found, so no stall torque is assumed; the short-time (stall) \
                 torque is expected to be higher than this figure. The paper's simulation \
                 has no actuator limit.",
                m = Self::P3DX_MASS,
                p = Self::P3DX_PAYLOAD,
                g = Self::P3DX_MAX_GRADE * 100.0,
                r = Self::P3DX_WHEEL_RADIUS,
                tm = mass,
                gr = Self::P3DX_MAX_GRADE,
                alt = (Self::P3DX_MASS + 23.0) * per_kg,
            ),
        }
    }
}

/// Checks that a name can be used in a file name.
pub(crate) fn check_name(field: &'static str, value: &str) -> Result<(), ReportError> {
    let ok = !value.is_empty()
        && value.len() <= 64
        && !value.starts_with('.')
        && value
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-'));
    if ok {
        Ok(())
    } else {
        Err(ReportError::InvalidName {
            field,
            value: value.to_string(),
        })
    }
}

impl RunData {
    /// Checks names and that every series column has the length of `t`.
    pub fn validate(&self) -> Result<(), ReportError> {
        check_name("trajectory", &self.trajectory)?;
        check_name("controller", &self.controller)?;
        let s = &self.series;
        let expected = s.t.len();
        let mut columns: Vec<(&'static str, usize)> = vec![
            ("x_d", s.x_d.len()),
            ("y_d", s.y_d.len()),
            ("x", s.x.len()),
            ("y", s.y.len()),
            ("tau_r", s.tau_r.len()),
            ("tau_l", s.tau_l.len()),
        ];
        if let Some(g) = &s.gains {
            columns.extend([
                ("k_p", g.k_p.len()),
                ("k_i", g.k_i.len()),
                ("k_d", g.k_d.len()),
            ]);
            // optional columns: empty or complete
            for (field, v) in [("e_v", &g.e_v), ("e_omega", &g.e_omega)] {
                if !v.is_empty() {
                    columns.push((field, v.len()));
                }
            }
        }
        if !s.phi.is_empty() {
            columns.push(("phi", s.phi.len()));
        }
        for (field, len) in columns {
            if len != expected {
                return Err(ReportError::SeriesLength {
                    trajectory: self.trajectory.clone(),
                    controller: self.controller.clone(),
                    field,
                    len,
                    expected,
                });
            }
        }
        Ok(())
    }
}

impl Comparison {
    /// Checks every run (see [`RunData::validate`]), that there is at least one run and that
    /// no (trajectory, controller) pair appears twice.
    pub fn validate(&self) -> Result<(), ReportError> {
        if self.runs.is_empty() {
            return Err(ReportError::NoRuns);
        }
        let mut seen = BTreeSet::new();
        for run in &self.runs {
            run.validate()?;
            if !seen.insert((run.trajectory.as_str(), run.controller.as_str())) {
                return Err(ReportError::DuplicateRun {
                    trajectory: run.trajectory.clone(),
                    controller: run.controller.clone(),
                });
            }
        }
        Ok(())
    }

    /// Trajectory names in order of first appearance.
    pub fn trajectories(&self) -> Vec<&str> {
        first_appearance(self.runs.iter().map(|r| r.trajectory.as_str()))
    }

    /// Controller names in order of first appearance.
    pub fn controllers(&self) -> Vec<&str> {
        first_appearance(self.runs.iter().map(|r| r.controller.as_str()))
    }

    /// The runs of one trajectory, in input order.
    pub fn runs_of<'a>(&'a self, trajectory: &'a str) -> impl Iterator<Item = &'a RunData> + 'a {
        self.runs.iter().filter(move |r| r.trajectory == trajectory)
    }

    /// The run of a (trajectory, controller) pair.
    pub fn run(&self, trajectory: &str, controller: &str) -> Option<&RunData> {
        self.runs
            .iter()
            .find(|r| r.trajectory == trajectory && r.controller == controller)
    }
}

fn first_appearance<'a>(names: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut out: Vec<&str> = Vec::new();
    for n in names {
        if !out.contains(&n) {
            out.push(n);
        }
    }
    out
}

/// The display label of a controller name: the paper's spelling for the four known ones.
///
/// # Example
/// ```
/// assert_eq!(fractrack_report::controller_label("fuzzy-fopidf"), "Fuzzy-FOPIDF");
/// assert_eq!(fractrack_report::controller_label("my-ctrl"), "my-ctrl");
/// ```
pub fn controller_label(name: &str) -> &str {
    match name {
        "pid" => "PID",
        "fopid" => "FOPID",
        "fuzzy-pid" => "Fuzzy-PID",
        "fuzzy-fopidf" => "Fuzzy-FOPIDF",
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metric_keys_all_resolve() {
        let m = Metrics {
            iae: Some(1.0),
            ise: Some(2.0),
            itae: Some(3.0),
            rmse: Some(4.0),
            max_error: Some(5.0),
            max_error_last_half: Some(6.0),
            final_error: Some(7.0),
            convergence_time_5cm: Some(8.0),
            convergence_time_1cm: Some(9.0),
            rise_time: Some(10.0),
            heading_iae: Some(11.0),
            control_effort: Some(12.0),
            peak_torque: Some(13.0),
        };
        for (i, k) in METRIC_KEYS.iter().enumerate() {
            assert_eq!(m.get(k), Some((i + 1) as f64), "{k}");
        }
        assert_eq!(m.get("nope"), None);
    }

    #[test]
    fn from_pairs_round_trips_every_key() {
        let pairs: Vec<(&str, Option<f64>)> = METRIC_KEYS
            .iter()
            .enumerate()
            .map(|(i, k)| (*k, if i % 3 == 0 { None } else { Some(i as f64) }))
            .collect();
        let m = Metrics::from_pairs(pairs.clone()).unwrap();
        for (k, v) in pairs {
            assert_eq!(m.get(k), v, "{k}");
        }
        let err = Metrics::from_pairs([("settling", Some(1.0))]).unwrap_err();
        assert!(matches!(err, ReportError::UnknownMetric { ref key } if key == "settling"));
    }

    #[test]
    fn names_are_checked() {
        assert!(check_name("trajectory", "l-shape").is_ok());
        assert!(check_name("trajectory", "fuzzy_pid.2").is_ok());
        for bad in ["", ".hidden", "a/b", "a b", "é", &"x".repeat(65)] {
            assert!(
                matches!(
                    check_name("trajectory", bad),
                    Err(ReportError::InvalidName { .. })
                ),
                "{bad:?}"
            );
        }
    }

    #[test]
    fn series_length_mismatch_is_named() {
        let run = RunData {
            trajectory: "line".into(),
            controller: "pid".into(),
            series: Series {
                t: vec![0.0, 1.0],
                x_d: vec![0.0, 1.0],
                y_d: vec![0.0, 1.0],
                x: vec![0.0],
                y: vec![0.0, 1.0],
                tau_r: vec![0.0, 1.0],
                tau_l: vec![0.0, 1.0],
                gains: None,
                ..Default::default()
            },
            metrics: Metrics::default(),
            incomplete: None,
        };
        let err = run.validate().unwrap_err();
        assert!(
            matches!(
                err,
                ReportError::SeriesLength {
                    field: "x",
                    len: 1,
                    expected: 2,
                    ..
                }
            ),
            "{err}"
        );
    }

    #[test]
    fn pioneer_reference_is_the_grade_torque() {
        let a = ActuatorReference::pioneer_3dx();
        // 26 kg · 9.80665 · sin(atan 0.25) · 0.0975 / 2
        let expected = 26.0 * 9.80665 * (0.25f64 / (1.0f64 + 0.0625).sqrt()) * 0.0975 / 2.0;
        assert!((a.continuous_torque - expected).abs() < 1e-12);
        assert!(a.stall_torque.is_none());
    }
}
