//! `[trajectory]`: the reference, tagged by `kind`.

use std::path::PathBuf;

use fractrack_control::trajectory::{
    AnyTrajectory, Circle, LShape, Lemniscate, Line, Sinusoid, Waypoints,
};
use serde::{Deserialize, Serialize};

use crate::error::SimError;

/// `[trajectory]`, tagged by `kind` (docs/scenarios.md §1; parameters as it names them); read and
/// written through [`kind`](super::kind) (`kind = "circle"` beside the variant's keys).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum TrajectorySpec {
    /// `x_d = y_d = 0.3 t`
    Line {},
    /// 1 m/s along +x for 3 s, then along +y
    LShape {},
    /// `x_d = t`, `y_d = 0.2 + 0.25 sin(0.3 π t)`
    Sinusoid {},
    /// radius `v0/omega0` about the origin, starting at `(0, −R)` heading +x
    Circle {
        /// speed v₀, m/s (default 0.5)
        #[serde(default = "d_v0")]
        v0: f64,
        /// angular rate ω₀, rad/s (default 0.5; R = v₀/ω₀)
        #[serde(default = "d_omega0")]
        omega0: f64,
    },
    /// figure eight `A sin(2πt/P)`, `A sin(4πt/P)`. The keys are upper case, `A` and `P`, as
    /// docs/scenarios.md names them (`a` or `p` is an unknown key).
    Lemniscate {
        /// amplitude A, m (default 1)
        #[serde(rename = "A", default = "d_amp")]
        a: f64,
        /// period P, s (default 50; also the default duration)
        #[serde(rename = "P", default = "d_period")]
        p: f64,
    },
    /// a C² spline through timed waypoints from a CSV file `t,x,y`
    Waypoints {
        /// CSV file of `t,x,y` rows (s, m, m), relative to the scenario file's directory
        /// (made absolute when the scenario file is read)
        file: String,
    },
}

fn d_v0() -> f64 {
    Circle::DEFAULT_V0
}
fn d_omega0() -> f64 {
    Circle::DEFAULT_OMEGA0
}
fn d_amp() -> f64 {
    Lemniscate::DEFAULT_A
}
fn d_period() -> f64 {
    Lemniscate::DEFAULT_P
}

impl TrajectorySpec {
    /// The spec of the trajectory called `name` with its defaults (not `waypoints`, which needs
    /// a file).
    pub fn named(name: &str) -> Option<Self> {
        Some(match name {
            "line" => TrajectorySpec::Line {},
            "l-shape" => TrajectorySpec::LShape {},
            "sinusoid" => TrajectorySpec::Sinusoid {},
            "circle" => TrajectorySpec::Circle {
                v0: d_v0(),
                omega0: d_omega0(),
            },
            "lemniscate" => TrajectorySpec::Lemniscate {
                a: d_amp(),
                p: d_period(),
            },
            _ => return None,
        })
    }

    /// Builds the trajectory (reads the waypoint file). Errors name the key.
    pub fn build(&self) -> Result<AnyTrajectory, SimError> {
        let ctl = |section: String| move |source| SimError::Control { section, source };
        Ok(match self {
            TrajectorySpec::Line {} => AnyTrajectory::Line(Line::new()),
            TrajectorySpec::LShape {} => AnyTrajectory::LShape(LShape::new()),
            TrajectorySpec::Sinusoid {} => AnyTrajectory::Sinusoid(Sinusoid::new()),
            TrajectorySpec::Circle { v0, omega0 } => AnyTrajectory::Circle(
                Circle::new(*v0, *omega0).map_err(ctl("trajectory".to_owned()))?,
            ),
            TrajectorySpec::Lemniscate { a, p } => AnyTrajectory::Lemniscate(
                Lemniscate::new(*a, *p).map_err(ctl("trajectory".to_owned()))?,
            ),
            TrajectorySpec::Waypoints { file } => {
                let text = super::read_text(std::path::Path::new(file)).map_err(|source| {
                    SimError::ReadFile {
                        key: "trajectory.file",
                        path: PathBuf::from(file),
                        source,
                    }
                })?;
                AnyTrajectory::Waypoints(
                    Waypoints::from_csv(&text).map_err(ctl(format!("trajectory.file: {file}")))?,
                )
            }
        })
    }
}
