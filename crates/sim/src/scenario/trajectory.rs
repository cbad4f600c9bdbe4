//! `[trajectory]`: the reference, tagged by `kind`.

use fractrack_control::trajectory::{
    AnyTrajectory, Circle, LShape, Lemniscate, Line, Sinusoid, Waypoints,
};
use serde::{Deserialize, Serialize};

use super::kind::{split_kind, variant};
use crate::error::SimError;

/// `[trajectory]`, tagged by `kind` (scenarios.md §1; parameters as it names them).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum TrajectorySpec {
    /// `x_d = y_d = 0.3 t`
    Line(NoParams),
    /// 1 m/s along +x for 3 s, then along +y
    LShape(NoParams),
    /// `x_d = t`, `y_d = 0.2 + 0.25 sin(0.3 π t)`
    Sinusoid(NoParams),
    /// radius `v0/omega0` about the origin, starting at `(0, −R)` heading +x
    Circle(CircleSpec),
    /// figure eight `A sin(2πt/P)`, `A sin(4πt/P)`
    Lemniscate(LemniscateSpec),
    /// a C² spline through timed waypoints from a CSV file `t,x,y`
    Waypoints(WaypointsSpec),
}

/// A trajectory kind without parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoParams {}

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

/// `kind = "circle"`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CircleSpec {
    /// speed v₀, m/s (default 0.5)
    #[serde(default = "d_v0")]
    pub v0: f64,
    /// angular rate ω₀, rad/s (default 0.5; R = v₀/ω₀)
    #[serde(default = "d_omega0")]
    pub omega0: f64,
}

/// `kind = "lemniscate"`. The keys are upper case, `A` and `P`, as scenarios.md names them
/// (`a` or `p` is an unknown key).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LemniscateSpec {
    /// amplitude A, m (default 1)
    #[serde(rename = "A", default = "d_amp")]
    pub a: f64,
    /// period P, s (default 50; also the default duration)
    #[serde(rename = "P", default = "d_period")]
    pub p: f64,
}

/// `kind = "waypoints"`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaypointsSpec {
    /// CSV file of `t,x,y` rows (s, m, m), relative to the scenario file's directory (made
    /// absolute when the scenario file is read)
    pub file: String,
}

impl<'de> Deserialize<'de> for TrajectorySpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let (kind, rest) = split_kind(d)?;
        let sec = "trajectory";
        match kind.as_str() {
            "line" => Ok(TrajectorySpec::Line(variant(rest, sec)?)),
            "l-shape" => Ok(TrajectorySpec::LShape(variant(rest, sec)?)),
            "sinusoid" => Ok(TrajectorySpec::Sinusoid(variant(rest, sec)?)),
            "circle" => Ok(TrajectorySpec::Circle(variant(rest, sec)?)),
            "lemniscate" => Ok(TrajectorySpec::Lemniscate(variant(rest, sec)?)),
            "waypoints" => Ok(TrajectorySpec::Waypoints(variant(rest, sec)?)),
            other => Err(serde::de::Error::unknown_variant(
                other,
                &[
                    "line",
                    "l-shape",
                    "sinusoid",
                    "circle",
                    "lemniscate",
                    "waypoints",
                ],
            )),
        }
    }
}

impl TrajectorySpec {
    /// The spec of the trajectory called `name` with its defaults (not `waypoints`, which needs
    /// a file).
    pub fn named(name: &str) -> Option<Self> {
        Some(match name {
            "line" => TrajectorySpec::Line(NoParams {}),
            "l-shape" => TrajectorySpec::LShape(NoParams {}),
            "sinusoid" => TrajectorySpec::Sinusoid(NoParams {}),
            "circle" => TrajectorySpec::Circle(CircleSpec {
                v0: d_v0(),
                omega0: d_omega0(),
            }),
            "lemniscate" => TrajectorySpec::Lemniscate(LemniscateSpec {
                a: d_amp(),
                p: d_period(),
            }),
            _ => return None,
        })
    }

    /// Builds the trajectory (reads the waypoint file). Errors name the key.
    pub fn build(&self) -> Result<AnyTrajectory, SimError> {
        let ctl = |key: &str| {
            let key = key.to_owned();
            move |e: fractrack_control::ControlError| SimError::Build {
                section: key,
                message: e.to_string(),
            }
        };
        Ok(match self {
            TrajectorySpec::Line(_) => AnyTrajectory::Line(Line::new()),
            TrajectorySpec::LShape(_) => AnyTrajectory::LShape(LShape::new()),
            TrajectorySpec::Sinusoid(_) => AnyTrajectory::Sinusoid(Sinusoid::new()),
            TrajectorySpec::Circle(c) => {
                AnyTrajectory::Circle(Circle::new(c.v0, c.omega0).map_err(ctl("trajectory"))?)
            }
            TrajectorySpec::Lemniscate(l) => {
                AnyTrajectory::Lemniscate(Lemniscate::new(l.a, l.p).map_err(ctl("trajectory"))?)
            }
            TrajectorySpec::Waypoints(w) => {
                let text = std::fs::read_to_string(&w.file).map_err(|e| SimError::Build {
                    section: "trajectory.file".to_owned(),
                    message: format!("cannot read {}: {e}", w.file),
                })?;
                AnyTrajectory::Waypoints(Waypoints::from_csv(&text).map_err(|e| {
                    SimError::Build {
                        section: "trajectory.file".to_owned(),
                        message: format!("{}: {e}", w.file),
                    }
                })?)
            }
        })
    }
}
