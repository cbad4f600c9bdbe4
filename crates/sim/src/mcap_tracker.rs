//! A tracker run on the lagged unicycle as an MCAP file of ROS 2 messages (`run.mcap`,
//! docs/interop.md §1.6): what `fractrack bench nav2 --format mcap` writes for each run.
//!
//! The file is [`crate::mcap_writer`]'s kind — the `ros2` profile, `ros2msg` schemas, CDR
//! messages in zstd chunks of about 1 MiB with their indexes and a summary, the rosbag2 QoS of
//! each channel, the metadata record `fractrack` (`scenario`, `version`, `seed`) and the
//! attachment `metrics.json`, no wall-clock time anywhere — written from the run's finished
//! time series (`t,x,y,yaw,v,w,cmd_v,cmd_w,cte`, one row per control period), one message per
//! channel per row at `round(t · 10⁹)` ns:
//!
//! | topic | type | content |
//! |---|---|---|
//! | `/odom` | `nav_msgs/msg/Odometry` | the robot's pose `(x, y)` and the yaw quaternion of `yaw` in `odom`; the measured twist `linear.x = v`, `angular.z = w` (the columns' values: noise included, of the end of the previous period) |
//! | `/tf` | `tf2_msgs/msg/TFMessage` | `odom` → `base_link`: `/odom`'s pose |
//! | `/cmd_vel` | `geometry_msgs/msg/TwistStamped` | the tracker's command after the limits: `linear.x = cmd_v`, `angular.z = cmd_w`, frame `base_link` |
//! | `/plan` | `nav_msgs/msg/Path` | once, at t = 0: the tracker's polyline, every pose of it (stamps 0: a path, not a timed reference) |
//! | `/fractrack/signals` | `std_msgs/msg/Float64MultiArray` | `t`, `yaw`, `cte` (what no other channel carries exactly), labelled |
//!
//! Where each column is comes from the results layer's table
//! ([`fractrack_results::mcap_layout::TRACKER_CARRIED`]), which its reader
//! ([`fractrack_results::mcap_read`]) follows back: every value is the time series' `f64`.

use std::collections::BTreeMap;
use std::io::Write;

use fractrack_results::mcap_layout::{RunKind, stamp_nanoseconds, topic};
use fractrack_results::signal::{self, Series, Signal};
use fractrack_ros2msg::builtin_interfaces::Time;
use fractrack_ros2msg::geometry_msgs::{
    Point, Pose, PoseStamped, Quaternion, Transform, TransformStamped, Twist, TwistStamped, Vector3,
};
use fractrack_ros2msg::nav_msgs::{Odometry, Path};
use fractrack_ros2msg::std_msgs::{Float64MultiArray, Header, MultiArrayDimension};
use fractrack_ros2msg::tf2_msgs::TfMessage;
use fractrack_ros2msg::{Message, encode_cdr_into};

use crate::error::SimError;
use crate::mcap_file::McapFile;
use crate::mcap_writer::{
    FRAME_BASE, FRAME_ODOM, METRICS_ATTACHMENT, METRICS_MEDIA_TYPE, add_ros2_channel, create,
    qos_metadata, run_metadata,
};
use crate::scenario::TrackerScenario;

fn header(frame: &str, ns: u64) -> Header {
    Header {
        stamp: i64::try_from(ns)
            .ok()
            .and_then(Time::from_nanoseconds)
            .unwrap_or_default(),
        frame_id: frame.to_owned(),
    }
}

fn pose(x: f64, y: f64, yaw: f64) -> Pose {
    Pose {
        position: Point { x, y, z: 0.0 },
        orientation: Quaternion::from_yaw(yaw),
    }
}

fn twist(v: f64, omega: f64) -> Twist {
    Twist {
        linear: Vector3 {
            x: v,
            y: 0.0,
            z: 0.0,
        },
        angular: Vector3 {
            x: 0.0,
            y: 0.0,
            z: omega,
        },
    }
}

/// The largest run a ROS 2 stamp holds (`int32` seconds), s.
const MAX_STAMP_SECONDS: f64 = i32::MAX as f64;

/// Writes the tracker run `series` of `built` as MCAP into `out` ([module docs](self)), with
/// `scenario_toml` (the filled-in scenario) in the metadata and `metrics_json` attached; hands
/// back the writer.
///
/// # Errors
/// A series without one of the tracker columns, a run longer than 2³¹ s, or the output's I/O
/// error.
pub fn write_tracker_mcap<W: Write>(
    out: W,
    built: &TrackerScenario,
    series: &Series,
    scenario_toml: &str,
    metrics_json: &str,
) -> Result<W, SimError> {
    let kind = RunKind::Tracker;
    let column = |s: &Signal| -> Result<&[f64], SimError> {
        series.get(s).ok_or_else(|| SimError::InvalidParameter {
            name: format!("timeseries.{}", s.name),
            value: f64::NAN,
            requirement: "a tracker run's time series holds every column of \
                          t,x,y,yaw,v,w,cmd_v,cmd_w,cte",
        })
    };
    let t = column(&signal::T)?;
    if let Some(last) = t.last().filter(|t| **t >= MAX_STAMP_SECONDS) {
        return Err(SimError::InvalidParameter {
            name: "timeseries.t".to_owned(),
            value: *last,
            requirement: "must be below 2147483647 s for an MCAP file (a ROS 2 time stamp \
                          holds int32 seconds)",
        });
    }
    let (x, y, yaw) = (
        column(&signal::X)?,
        column(&signal::Y)?,
        column(&signal::YAW)?,
    );
    let (v, w) = (column(&signal::V_MEASURED)?, column(&signal::W_MEASURED)?);
    let (cmd_v, cmd_w) = (column(&signal::CMD_V)?, column(&signal::CMD_W)?);
    let labelled = kind.signal_columns(true);
    let labelled_values: Vec<&[f64]> = labelled.iter().map(column).collect::<Result<_, _>>()?;

    let mut mcap = create(out)?;
    mcap.write_metadata(&run_metadata(scenario_toml, built.run.seed))?;
    let (volatile, latched) = (qos_metadata(false), qos_metadata(true));
    let mut channel = |name: &str, type_name: &str, schema: &str, meta: &BTreeMap<_, _>| {
        add_ros2_channel(&mut mcap, name, type_name, schema, meta)
    };
    let odom_ch = channel(
        topic::ODOM,
        Odometry::TYPE_NAME,
        Odometry::SCHEMA,
        &volatile,
    )?;
    let tf_ch = channel(
        topic::TF,
        TfMessage::TYPE_NAME,
        TfMessage::SCHEMA,
        &volatile,
    )?;
    let cmd_ch = channel(
        topic::CMD_VEL,
        TwistStamped::TYPE_NAME,
        TwistStamped::SCHEMA,
        &volatile,
    )?;
    let plan_ch = channel(topic::PLAN, Path::TYPE_NAME, Path::SCHEMA, &latched)?;
    let signals_ch = channel(
        topic::SIGNALS,
        Float64MultiArray::TYPE_NAME,
        Float64MultiArray::SCHEMA,
        &volatile,
    )?;

    let mut buf = Vec::with_capacity(1024);
    let mut put = |mcap: &mut McapFile<W>,
                   channel: u16,
                   sequence: u32,
                   ns: u64,
                   message: &dyn Fn(&mut Vec<u8>) -> Result<(), SimError>|
     -> Result<(), SimError> {
        message(&mut buf)?;
        mcap.write_message(channel, sequence, ns, ns, &buf)?;
        Ok(())
    };
    let plan = Path {
        header: header(FRAME_ODOM, 0),
        poses: built
            .run
            .path
            .poses()
            .iter()
            .map(|p| PoseStamped {
                header: header(FRAME_ODOM, 0),
                pose: pose(p.x, p.y, p.phi),
            })
            .collect(),
    };
    put(&mut mcap, plan_ch, 0, 0, &|b| {
        encode_cdr_into(&plan, b).map_err(SimError::from)
    })?;

    let mut signals = Float64MultiArray::default();
    signals.layout.dim = labelled
        .iter()
        .map(|c| MultiArrayDimension {
            label: c.name.to_owned(),
            size: 1,
            stride: 1,
        })
        .collect();
    let mut last_ns = 0;
    for (k, &tk) in t.iter().enumerate() {
        let ns = stamp_nanoseconds(tk);
        let sequence = u32::try_from(k).unwrap_or(u32::MAX);
        let at = |c: &[f64]| c.get(k).copied().unwrap_or(f64::NAN);
        let p = pose(at(x), at(y), at(yaw));
        let odom = Odometry {
            header: header(FRAME_ODOM, ns),
            child_frame_id: FRAME_BASE.to_owned(),
            pose: fractrack_ros2msg::geometry_msgs::PoseWithCovariance {
                pose: p,
                ..Default::default()
            },
            twist: fractrack_ros2msg::geometry_msgs::TwistWithCovariance {
                twist: twist(at(v), at(w)),
                ..Default::default()
            },
        };
        let tf = TfMessage {
            transforms: vec![TransformStamped {
                header: header(FRAME_ODOM, ns),
                child_frame_id: FRAME_BASE.to_owned(),
                transform: Transform {
                    translation: Vector3 {
                        x: p.position.x,
                        y: p.position.y,
                        z: p.position.z,
                    },
                    rotation: p.orientation,
                },
            }],
        };
        let cmd = TwistStamped {
            header: header(FRAME_BASE, ns),
            twist: twist(at(cmd_v), at(cmd_w)),
        };
        signals.data.clear();
        signals.data.extend(labelled_values.iter().map(|c| at(c)));
        put(&mut mcap, odom_ch, sequence, ns, &|b| {
            encode_cdr_into(&odom, b).map_err(SimError::from)
        })?;
        put(&mut mcap, tf_ch, sequence, ns, &|b| {
            encode_cdr_into(&tf, b).map_err(SimError::from)
        })?;
        put(&mut mcap, cmd_ch, sequence, ns, &|b| {
            encode_cdr_into(&cmd, b).map_err(SimError::from)
        })?;
        put(&mut mcap, signals_ch, sequence, ns, &|b| {
            encode_cdr_into(&signals, b).map_err(SimError::from)
        })?;
        last_ns = ns;
    }
    mcap.attach(
        METRICS_ATTACHMENT,
        METRICS_MEDIA_TYPE,
        last_ns,
        last_ns,
        metrics_json.as_bytes(),
    )?;
    Ok(mcap.finish()?)
}

/// Writes a tracker run's three files into `dir` (which exists) as `fractrack run` of a
/// lagged-unicycle scenario with `timeseries_format = "mcap"` does: `run.mcap` ([module
/// docs](self)), `metrics.json` and `scenario.toml` (the same two files as with CSV), each
/// through the one atomic writer; an earlier `timeseries.csv` of fractrack's is removed. The
/// files written.
///
/// # Errors
/// The scenario's TOML, the file's encoding or the output's I/O error.
pub fn write_run_mcap(
    built: &TrackerScenario,
    out: &crate::tracking::path_run::PathRunOutput,
    dir: &std::path::Path,
) -> Result<Vec<std::path::PathBuf>, SimError> {
    use crate::study::{METRICS_FILE, SCENARIO_FILE, TIMESERIES_FILE};
    use fractrack_results::signal::TimeseriesFormat;
    use fractrack_results::writer::AtomicFile;
    let toml = built.filled_toml()?;
    let metrics = crate::tracking::output::metrics_text(built, out);
    let mut written = Vec::new();
    let path = dir.join(TimeseriesFormat::Mcap.file_name());
    let file = AtomicFile::create(&path)?;
    write_tracker_mcap(file, built, &out.series, &toml, &metrics)?.commit()?;
    written.push(path);
    for (name, text) in [(METRICS_FILE, metrics), (SCENARIO_FILE, toml)] {
        let path = dir.join(name);
        let mut f = AtomicFile::create(&path)?;
        f.write_all(text.as_bytes())?;
        f.commit()?;
        written.push(path);
    }
    fractrack_results::manifest::remove_if_ours(&dir.join(TIMESERIES_FILE))?;
    Ok(written)
}
