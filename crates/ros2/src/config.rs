//! `fractrack node CONFIG`: the controller node's configuration file (TOML).
//!
//! ```toml
//! control_period = 0.001          # s, the period of /cmd_vel (default 1 ms)
//! diff_drive = "diff_drive.yaml"  # optional: a diff_drive_controller parameter file
//!                                 # (relative to this file's directory), its limits over [limits]
//!
//! [controller]                    # a scenario's [controller]: the kinematic gains kx, ky, kphi
//! kind = "fuzzy-fopidf"           # and tracking_point are the node's (the inner-loop keys
//! kx = 1.5                        # are the simulated robot's, which runs the inner loop)
//!
//! [limits]                        # a scenario's [limits]: v_max, omega_max, a_max, alpha_max
//! profile = "pioneer-3dx"         # (or a profile) limit the commands; the drive keys are the
//!                                 # robot's
//! [sensing]                       # a scenario's [sensing]: "truth" (the pose of /odom)
//! ```
//!
//! With a `[tracker]` (docs/trackers.md §4) the node runs that tracker instead of the Lyapunov
//! law: the table is read as a scenario's (the same parser and checks: `tracker.period`,
//! `tracker.speed`, the kind's keys; an unknown kind or a bad parameter is an error naming the
//! key and the value), the command limits apply at the tracker's period, which is the node's
//! control period (a `control_period` given as well must equal `tracker.period`), and
//! `[controller]` is optional (its inner loop is the robot's). A top-level `seed` (default 0,
//! as a scenario's `[disturbances] seed`) seeds a sampling tracker (MPPI).
//!
//! ```toml
//! seed = 0                        # optional: the sampling trackers' seed
//! [tracker]                       # a scenario's [tracker]
//! kind = "rpp"
//! period = 0.05                   # s: the node publishes /cmd_vel every 0.05 s
//! ```
//!
//! For a tracker that models the plant's response (MPC with `delay_aware`, RPP's latency
//! compensation) driving the lagged unicycle, `[robot.response]` is the scenario's (the same
//! keys and checks): the tracker is then built as the scenario's is; without it, with the
//! ideal plant.
//!
//! ```toml
//! [robot.response]                # a lagged-unicycle scenario's [robot.response]
//! preset = "legged"
//! ```
//!
//! Every table and key is optional except `[controller]`'s `kind` without a `[tracker]`; an
//! unknown key is an error naming it.

use std::path::{Path, PathBuf};

use fractrack_control::{CommandLimits, KinematicGains, TrackingPoint};
use fractrack_sim::SimError;
use fractrack_sim::plant::RobotParams;
use fractrack_sim::scenario::{
    ControllerSpec, DisturbancesSection, LimitsSection, MeasurementKind, ResponseSection, Scenario,
    SensingSection, TrackerKind, TrackerSection,
};
use fractrack_trackers::{AnyTracker, Tracker};
use serde::Deserialize;

use crate::diff_drive::{DEFAULT_CMD_VEL_TIMEOUT, DiffDriveParams};
use crate::error::Ros2Error;

/// The default control period, s (a scenario's default `simulation.dt`).
pub const DEFAULT_CONTROL_PERIOD: f64 = 0.001;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    control_period: Option<f64>,
    diff_drive: Option<String>,
    seed: Option<u64>,
    robot: Option<RobotTable>,
    tracker: Option<TrackerSection>,
    controller: Option<ControllerSpec>,
    #[serde(default)]
    limits: LimitsSection,
    #[serde(default)]
    sensing: SensingSection,
}

/// `[robot]` of a node's configuration: only the lagged unicycle's `[robot.response]`, which
/// a tracker that models the plant's response is built with (as the scenario's is).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotTable {
    response: Option<ResponseSection>,
}

/// The outer law a node runs.
#[derive(Debug, Clone)]
pub enum LawSpec {
    /// the paper's Lyapunov law of `[controller]` on a timed reference
    Lyapunov {
        /// the kinematic gains
        gains: KinematicGains,
        /// the tracked point
        tracking_point: TrackingPoint,
    },
    /// a tracker of `[tracker]` on a path, built (and so validated) once
    Tracker {
        /// the tracker, never stepped (the node steps a copy)
        tracker: AnyTracker,
    },
}

impl LawSpec {
    /// The law's name (`lyapunov`, or the tracker's kind).
    pub fn name(&self) -> &'static str {
        match self {
            Self::Lyapunov { .. } => "lyapunov",
            Self::Tracker { tracker } => tracker.kind(),
        }
    }
}

/// The controller node's configuration, validated.
#[derive(Debug, Clone)]
pub struct NodeConfig {
    /// the outer law
    pub law: LawSpec,
    /// the command limits: `[limits]`, each bound overridden by the diff_drive file's
    pub limits: CommandLimits,
    /// the control period, s (a tracker's: `tracker.period`)
    pub control_period: f64,
    /// an `/odom` older than this (s) gives zero commands (`cmd_vel_timeout`)
    pub cmd_vel_timeout: f64,
    /// the diff_drive file read, if any, with what it gave
    pub diff_drive: Option<(PathBuf, DiffDriveParams)>,
}

impl NodeConfig {
    /// Reads and validates the file at `path`.
    pub fn from_file(path: &Path) -> Result<Self, Ros2Error> {
        let text = std::fs::read_to_string(path).map_err(|source| Ros2Error::Read {
            path: path.to_owned(),
            source,
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Self::from_toml(&text, &path.display().to_string(), dir)
    }

    /// Parses `text` (`origin` names it in errors; `dir` is where a relative `diff_drive`
    /// path starts).
    pub fn from_toml(text: &str, origin: &str, dir: &Path) -> Result<Self, Ros2Error> {
        let cfg = |message: String| Ros2Error::Config {
            origin: origin.to_owned(),
            message,
        };
        let file: File =
            toml::from_str(text).map_err(|e| cfg(e.to_string().trim_end().to_owned()))?;
        file.limits.validate().map_err(|e| cfg(e.to_string()))?;
        if file.sensing.measurement == MeasurementKind::Odometry {
            return Err(cfg(
                "sensing.measurement = \"odometry\": the node measures the pose /odom carries; \
                 dead reckoning is the simulated robot's [sensing] (its /odom is then the \
                 odometry)"
                    .to_owned(),
            ));
        }
        let control_period = match &file.tracker {
            None => file.control_period.unwrap_or(DEFAULT_CONTROL_PERIOD),
            Some(t) => {
                // the tracker's period: the one given, else its default (the paper's law every
                // control period of the node, the others every 0.05 s); a control_period given
                // as well must equal it
                let p = t
                    .period
                    .unwrap_or(t.period_on_full_robot(DEFAULT_CONTROL_PERIOD));
                match file.control_period {
                    Some(c) if c != p => {
                        return Err(cfg(format!(
                            "control_period = {c} with tracker.period = {p}: a tracker's node \
                             publishes every tracker.period (leave control_period out)"
                        )));
                    }
                    _ => p,
                }
            }
        };
        if !(control_period > 0.0 && control_period.is_finite()) {
            return Err(Ros2Error::Parameter {
                name: format!(
                    "{origin}: {}",
                    if file.tracker.is_some() {
                        "tracker.period"
                    } else {
                        "control_period"
                    }
                ),
                value: control_period,
                requirement: "must be positive and finite (s)",
            });
        }
        let mut limits = file.limits.commands();
        let mut cmd_vel_timeout = DEFAULT_CMD_VEL_TIMEOUT;
        let diff_drive = match &file.diff_drive {
            None => None,
            Some(p) => {
                let path = dir.join(p);
                let d = DiffDriveParams::from_file(&path)?;
                limits.v_max = d.v_max.or(limits.v_max);
                limits.a_max = d.a_max.or(limits.a_max);
                limits.omega_max = d.omega_max.or(limits.omega_max);
                limits.alpha_max = d.alpha_max.or(limits.alpha_max);
                cmd_vel_timeout = d.cmd_vel_timeout;
                Some((path, d))
            }
        };
        let law = match &file.tracker {
            Some(section) => {
                // the tracker built at the node's period, resolved above
                let section = TrackerSection {
                    period: Some(control_period),
                    ..section.clone()
                };
                tracker_law(&file, &section, limits, origin)?
            }
            None => {
                let Some(controller) = &file.controller else {
                    return Err(cfg(
                        "missing table [controller] (the Lyapunov law's gains), \
                         or give a [tracker]"
                            .to_owned(),
                    ));
                };
                let Some((_, spec)) = controller.two_loop() else {
                    return Err(cfg(format!(
                        "controller.kind = \"{}\": the node runs a closed loop's outer law; give a \
                         two-loop kind (pid, fopid, fuzzy-pid, fuzzy-fopidf, anfis-fopidf)",
                        controller.name()
                    )));
                };
                LawSpec::Lyapunov {
                    gains: spec.kinematic,
                    tracking_point: spec.tracking_point(&RobotParams::default()),
                }
            }
        };
        Ok(Self {
            law,
            limits,

            control_period,
            cmd_vel_timeout,
            diff_drive,
        })
    }
}

/// The tracker of `section`, checked and built as a scenario's (`Scenario::tracker_context`,
/// `TrackerParams::build`: the errors name the key and the value), with the node's `limits`
/// (the diff_drive file's over `[limits]`) and the file's `seed`.
fn tracker_law(
    file: &File,
    section: &TrackerSection,
    limits: CommandLimits,
    origin: &str,
) -> Result<LawSpec, Ros2Error> {
    let sim = |e: SimError| Ros2Error::Config {
        origin: origin.to_owned(),
        message: e.to_string(),
    };
    let scenario = Scenario {
        robot: Default::default(),
        trajectory: None,
        controller: file.controller.clone(),
        tracker: None,
        simulation: Default::default(),
        disturbances: DisturbancesSection {
            seed: file.seed.unwrap_or(0),
            ..Default::default()
        },
        limits: file.limits,
        sensing: file.sensing,
    };
    // the plant's response, if given: what a tracker that models it (MPC with delay_aware,
    // RPP's latency compensation) predicts with, as on the lagged unicycle in process
    let response = match file.robot.as_ref().and_then(|r| r.response.as_ref()) {
        Some(r) => Some(r.build().map_err(sim)?),
        None => None,
    };
    let mut ctx = scenario.tracker_context(section, response).map_err(sim)?;
    ctx.limits = limits;
    // the limiter the node builds at the tracker's period, checked here
    fractrack_control::CommandLimiter::new(limits, section.period()).map_err(|source| {
        sim(SimError::Control {
            section: "limits".to_owned(),
            source,
        })
    })?;
    let tracker = match &section.kind {
        TrackerKind::Tracker(p) => p.build(&ctx).map_err(|source| {
            sim(SimError::Tracker {
                section: "tracker".to_owned(),
                source,
            })
        })?,
        TrackerKind::OpenLoop { commands } => {
            return Err(Ros2Error::Config {
                origin: origin.to_owned(),
                message: format!(
                    "tracker.kind = \"open-loop\" (commands = {commands:?}): a command file is \
                     not a law of the measured pose; give a tracker kind ({})",
                    fractrack_trackers::TrackerParams::KINDS.join(", ")
                ),
            });
        }
    };
    Ok(LawSpec::Tracker { tracker })
}

#[cfg(test)]
mod tests {

    use super::*;

    #[test]
    fn a_scenario_s_tables_with_a_diff_drive_file() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join("dd.yaml"),
            "dd:\n  ros__parameters:\n    linear.x.max_velocity: 0.8\n    cmd_vel_timeout: 0.2\n",
        )
        .unwrap();
        let text = "diff_drive = \"dd.yaml\"\ncontrol_period = 0.01\n[controller]\nkind = \"pid\"\nkx = 2.0\n[limits]\nv_max = 1.0\nomega_max = 3.0\n";
        let c = NodeConfig::from_toml(text, "node.toml", dir.path()).unwrap();
        let LawSpec::Lyapunov { gains, .. } = c.law else {
            panic!("the Lyapunov law");
        };
        assert_eq!(gains.kx, 2.0);
        assert_eq!(c.limits.v_max, Some(0.8)); // the file's over [limits]
        assert_eq!(c.limits.omega_max, Some(3.0));
        assert_eq!(c.cmd_vel_timeout, 0.2);
        assert_eq!(c.control_period, 0.01);
    }

    #[test]
    fn errors_name_the_key() {
        let d = Path::new(".");
        let e = NodeConfig::from_toml("[controller]\nkind = \"pid\"\nky = -1.0\n", "n.toml", d);
        // a non-positive gain is the scenario parser's or the law's error
        if let Ok(NodeConfig {
            law:
                LawSpec::Lyapunov {
                    gains,
                    tracking_point,
                },
            ..
        }) = e
        {
            assert!(crate::outer::Lyapunov::new(gains, tracking_point).is_err());
        }
        let e = NodeConfig::from_toml("bogus = 1\n[controller]\nkind = \"pid\"\n", "n.toml", d)
            .unwrap_err()
            .to_string();
        assert!(e.contains("bogus"), "{e}");
        let e = NodeConfig::from_toml(
            "control_period = 0.0\n[controller]\nkind = \"pid\"\n",
            "n.toml",
            d,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("control_period = 0"), "{e}");
        let e = NodeConfig::from_toml(
            "diff_drive = \"missing.yaml\"\n[controller]\nkind = \"pid\"\n",
            "n.toml",
            d,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("missing.yaml"), "{e}");
        let e = NodeConfig::from_toml(
            "[controller]\nkind = \"pid\"\n[limits]\nv_max = -2.0\n",
            "n.toml",
            d,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("limits.v_max"), "{e}");
    }
}

#[cfg(test)]
mod trackers {
    use super::*;

    /// A `[tracker]` is read as a scenario's: its kind and keys, its period as the node's,
    /// the diff_drive file's limits over `[limits]`; `[controller]` may be left out.
    #[test]
    fn a_tracker_that_models_the_plant_takes_robot_response() {
        let d = Path::new(".");
        let text = "[tracker]\nkind = \"rpp\"\nperiod = 0.05\n\
                    [tracker.latency_compensation]\nenabled = true\n";
        let model = |c: &NodeConfig| match &c.law {
            LawSpec::Tracker {
                tracker: AnyTracker::Rpp(r),
            } => *r.model(),
            _ => panic!("an RPP node"),
        };
        // without [robot.response]: the ideal plant; with it, the scenario's (noise aside)
        let ideal = NodeConfig::from_toml(text, "n.toml", d).unwrap();
        assert_eq!(model(&ideal).linear.delay, 0.0);
        let legged = NodeConfig::from_toml(
            &format!("{text}[robot.response]\npreset = \"legged\"\n"),
            "n.toml",
            d,
        )
        .unwrap();
        let m = model(&legged);
        let want = fractrack_trackers::ResponsePreset::Legged.params();
        assert_eq!(
            (m.linear.delay, m.angular.time_constant, m.angular.gain),
            (
                want.linear.delay,
                want.angular.time_constant,
                want.angular.gain
            )
        );
        assert!(m.linear.delay > 0.0);
        // a bad key or value names it
        let e = NodeConfig::from_toml(
            &format!("{text}[robot.response]\npreset = \"legged\"\nlinear_delay = -1.0\n"),
            "n.toml",
            d,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("linear_delay") && e.contains("-1"), "{e}");
        let e = NodeConfig::from_toml(&format!("{text}[robot]\nmodel = \"slip\"\n"), "n.toml", d)
            .unwrap_err()
            .to_string();
        assert!(e.contains("model"), "{e}");
    }

    #[test]
    fn a_tracker_as_a_scenario_gives_it() {
        let d = Path::new(".");
        let c = NodeConfig::from_toml(
            "seed = 3\n[tracker]\nkind = \"rpp\"\nperiod = 0.1\nlookahead_dist = 0.8\n\
             [limits]\nv_max = 0.4\n",
            "n.toml",
            d,
        )
        .unwrap();
        assert_eq!(c.law.name(), "rpp");
        assert_eq!(c.control_period, 0.1);
        assert_eq!(c.limits.v_max, Some(0.4));
        let c = NodeConfig::from_toml(
            "control_period = 0.05\n[tracker]\nkind = \"pure-pursuit\"\n[controller]\nkind = \"pid\"\n",
            "n.toml",
            d,
        )
        .unwrap();
        assert_eq!((c.law.name(), c.control_period), ("pure-pursuit", 0.05));
    }

    /// An unknown kind, a bad parameter, a bad period, a control_period that is not the
    /// tracker's, open-loop commands: each error names the key and the value.
    #[test]
    fn tracker_errors_name_the_key_and_value() {
        let d = Path::new(".");
        for (text, needles) in [
            (
                "[tracker]\nkind = \"pp\"\n",
                &["unknown tracker kind `pp`", "pure-pursuit"][..],
            ),
            (
                "[tracker]\nkind = \"pure-pursuit\"\nlookahead_dist = -1.0\n",
                &["lookahead_dist", "-1"][..],
            ),
            (
                "[tracker]\nkind = \"pure-pursuit\"\nlookahed = 1.0\n",
                &["lookahed"][..],
            ),
            (
                "[tracker]\nkind = \"lqr\"\nperiod = 0.0\n",
                &["tracker.period", "0"][..],
            ),
            (
                "control_period = 0.001\n[tracker]\nkind = \"lqr\"\n",
                &["control_period = 0.001", "tracker.period = 0.05"][..],
            ),
            (
                "[tracker]\nkind = \"open-loop\"\ncommands = \"c.csv\"\n",
                &["open-loop", "c.csv"][..],
            ),
            ("[limits]\nv_max = 1.0\n", &["[controller]"][..]),
        ] {
            let e = NodeConfig::from_toml(text, "n.toml", d)
                .unwrap_err()
                .to_string();
            for n in needles {
                assert!(e.contains(n), "{n}: {e}");
            }
            assert!(e.starts_with("n.toml"), "{e}");
        }
    }
}

#[cfg(test)]
mod shipped {
    use super::*;

    /// The shipped Pioneer 3-DX file gives the command limits of the actuator profile, bit
    /// for bit, so a node with it limits as a scenario with `profile = "pioneer-3dx"` does.
    #[test]
    fn the_pioneer_file_is_the_profile_s_limits() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../studies/ros2/node.toml");
        let c = NodeConfig::from_file(&path).unwrap();
        let profile = fractrack_sim::scenario::ActuatorProfile::Pioneer3dx
            .limits()
            .commands();
        assert_eq!(c.limits, profile);
        assert_eq!(c.cmd_vel_timeout, 0.5);
        let (_, d) = c.diff_drive.unwrap();
        assert_eq!(
            (d.wheel_radius, d.wheel_separation),
            (Some(0.095), Some(0.48))
        );
    }

    /// The shipped tracker CONFIG: RPP at 20 Hz with the Pioneer's limits.
    #[test]
    fn the_shipped_rpp_node() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../studies/ros2/rpp-node.toml");
        let c = NodeConfig::from_file(&path).unwrap();
        assert_eq!((c.law.name(), c.control_period), ("rpp", 0.05));
        let profile = fractrack_sim::scenario::ActuatorProfile::Pioneer3dx
            .limits()
            .commands();
        assert_eq!(c.limits, profile);
    }
}
