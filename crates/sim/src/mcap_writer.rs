//! A run as an MCAP file of ROS 2 messages (`run.mcap`, docs/interop.md §1): what Foxglove,
//! Rerun, PlotJuggler, `ros2 bag play` and the Python `mcap`/`rosbags` readers open.
//!
//! # The file
//!
//! MCAP with the `ros2` profile: schemas of encoding `ros2msg` (the full `.msg` definitions
//! with their dependencies, [`fractrack_ros2msg::Message::SCHEMA`]), messages of encoding
//! `cdr` ([`fractrack_ros2msg::encode_cdr`]), in zstd-compressed chunks of about 1 MiB
//! (uncompressed), each with its message indexes, then a summary (schemas, channels,
//! statistics, chunk, metadata and attachment indexes) so a reader seeks. The writer streams:
//! a chunk goes to the file when it is full, and what it keeps is the current chunk and one
//! index entry per chunk written — memory does not grow with the run but for that entry
//! (≈ 150 bytes per MiB of messages).
//!
//! Every sample the time series records (each `simulation.output_every`-th and the last) is
//! one message on each channel below, all at the log and publish time `round(t · 10⁹)` ns,
//! which is also their header stamp. Frames: `odom` (the world frame of the run, fixed) and
//! `base_link` (the robot's axle midpoint P0, x forward, y left).
//!
//! | topic | type | content |
//! |---|---|---|
//! | `/odom` | `nav_msgs/msg/Odometry` | the controller's measurement (truth or odometry): pose of P0 in `odom`, body twist `linear.x = v`, `angular.z = ω`; `linear.y = η̇` with the true measurement, 0 with odometry (wheel encoders do not see the lateral slip) |
//! | `/ground_truth/odom` | `nav_msgs/msg/Odometry` | the true pose of P0, `linear.x = v`, `linear.y = η̇`, `angular.z = ω` |
//! | `/tf` | `tf2_msgs/msg/TFMessage` | `odom` → `base_link`, the measured pose |
//! | `/cmd_vel` | `geometry_msgs/msg/TwistStamped` | `(v_ref, ω_ref)` after the command limits (closed loop only) |
//! | `/joint_states` | `sensor_msgs/msg/JointState` | `left_wheel_joint`, `right_wheel_joint`: spin angle (rad, 0 at t = 0, unwrapped: the plant's state), spin rate `θ̇`, the commanded torque `τ` |
//! | `/reference` | `geometry_msgs/msg/PoseStamped` | `(x_d, y_d)` and the yaw `φ_d` (with a reference) |
//! | `/plan` | `nav_msgs/msg/Path` | once, at t = 0: the reference path sampled every [`PLAN_SPACING`] of arc (with a reference) |
//! | `/fractrack/signals` | `std_msgs/msg/Float64MultiArray` | every time-series column no other channel carries exactly ([`signal_columns`]), one dimension per value labelled with the column's name |
//!
//! A metadata record `fractrack` holds `scenario` (the filled-in TOML), `version` and `seed`;
//! an attachment `metrics.json` the run's metrics file (when the run has one). No wall-clock
//! time is written anywhere and zstd runs on one thread: identical runs give identical bytes.
//!
//! # Exactness
//!
//! Each time-series value is in the file as the same `f64`: `x, y` (the tracked point when it
//! is P0), `v`, `omega`, `eta_dot` in `/ground_truth/odom`; `x_d, y_d` in `/reference`;
//! `v_ref, omega_ref` in `/cmd_vel`; `tau_*`, `theta_dot_*` in `/joint_states`; everything
//! else, `t` and the headings included (a stamp in whole nanoseconds and a quaternion do not
//! give back the same `f64`), in `/fractrack/signals`.

use std::collections::BTreeMap;
use std::io::Write;

use fractrack_control::TrackingPoint;
use fractrack_control::trajectory::{AnyTrajectory, Trajectory};
use fractrack_results::signal::{self, Signal};
use fractrack_ros2msg::builtin_interfaces::Time;
use fractrack_ros2msg::geometry_msgs::{
    Point, Pose, PoseStamped, PoseWithCovariance, Quaternion, Transform, TransformStamped, Twist,
    TwistStamped, TwistWithCovariance, Vector3,
};
use fractrack_ros2msg::nav_msgs::{Odometry, Path};
use fractrack_ros2msg::sensor_msgs::JointState;
use fractrack_ros2msg::std_msgs::{
    Float64MultiArray, Header, MultiArrayDimension, MultiArrayLayout,
};
use fractrack_ros2msg::tf2_msgs::TfMessage;
use fractrack_ros2msg::{CdrTemplate, Message, encode_cdr_into};

use crate::error::SimError;
use crate::mcap_file::McapFile;
use crate::observer::Observer;
use crate::sample::Sample;
use crate::scenario::BuiltScenario;
use crate::scenario::MeasurementKind;
use crate::signal::value;

// The topics, the column ↔ (channel, field) table and the stamps are the results layer's,
// shared with the reader of run.mcap (fractrack_results::mcap_read).
pub use fractrack_results::mcap_layout::{signal_columns, stamp_nanoseconds, topic};

/// The world frame of a run.
pub const FRAME_ODOM: &str = "odom";
/// The robot's body frame, at the axle midpoint P0.
pub const FRAME_BASE: &str = "base_link";
/// The wheel joints of `/joint_states`, in this order.
pub const JOINT_NAMES: [&str; 2] = ["left_wheel_joint", "right_wheel_joint"];
/// The arc length between two poses of `/plan`, m.
pub const PLAN_SPACING: f64 = 0.05;
/// The name of the metadata record.
pub const METADATA_NAME: &str = "fractrack";
/// The name of the attachment holding the run's `metrics.json`.
pub const METRICS_ATTACHMENT: &str = "metrics.json";
/// The media type of [`METRICS_ATTACHMENT`].
pub const METRICS_MEDIA_TYPE: &str = "application/json";
/// The MCAP profile.
pub const PROFILE: &str = "ros2";
/// The zstd level of the chunks: −3, one of zstd's "fast" levels (still zstd, which every
/// reader decodes: the level is the writer's choice only). On the records of a 50 s run
/// (125 MB of CDR and message records) it costs about half the CPU time of level 1 for a file
/// 4.6 % larger (benches/README.md, "MCAP against Parquet"): the messages' zeros, frame names
/// and labels are long repeats that the fast levels find as well.
pub const ZSTD_LEVEL: i32 = -3;

/// A run's file on `out` ([`McapFile`]): the `ros2` profile, this library, zstd chunks of
/// [`CHUNK_SIZE`](crate::mcap_file::CHUNK_SIZE) at [`ZSTD_LEVEL`], compressed on the writing
/// thread (the same bytes whatever the machine; runs go in parallel anyway).
pub(crate) fn create<W: Write>(out: W) -> Result<McapFile<W>, mcap::McapError> {
    McapFile::new(
        out,
        PROFILE,
        &format!("fractrack {}", env!("CARGO_PKG_VERSION")),
        ZSTD_LEVEL,
    )
}

/// The metadata record [`METADATA_NAME`]: the filled-in scenario's TOML text, the version and
/// the seed.
pub(crate) fn run_metadata(scenario_toml: &str, seed: u64) -> mcap::records::Metadata {
    mcap::records::Metadata {
        name: METADATA_NAME.to_owned(),
        metadata: BTreeMap::from([
            ("scenario".to_owned(), scenario_toml.to_owned()),
            ("version".to_owned(), env!("CARGO_PKG_VERSION").to_owned()),
            ("seed".to_owned(), seed.to_string()),
        ]),
    }
}

/// A channel's metadata: the QoS rosbag2 records for it (`offered_qos_profiles`), volatile or
/// transient local (`latched`: the plan, sent once).
pub(crate) fn qos_metadata(latched: bool) -> BTreeMap<String, String> {
    BTreeMap::from([("offered_qos_profiles".to_owned(), qos(latched))])
}

/// Adds the `ros2msg` schema `type_name` (its full definition `schema`) and a `cdr` channel on
/// `topic` with `meta`, returning the channel's id.
pub(crate) fn add_ros2_channel<W: Write>(
    mcap: &mut McapFile<W>,
    topic: &str,
    type_name: &str,
    schema: &str,
    meta: &BTreeMap<String, String>,
) -> Result<u16, mcap::McapError> {
    let schema = mcap.add_schema(type_name, "ros2msg", schema.as_bytes())?;
    mcap.add_channel(schema, topic, "cdr", meta)
}

/// The largest run duration a ROS 2 stamp holds (`int32` seconds), s.
const MAX_STAMP_SECONDS: f64 = i32::MAX as f64;

fn stamp(ns: u64) -> Time {
    // the duration was checked against MAX_STAMP_SECONDS when the writer was made
    i64::try_from(ns)
        .ok()
        .and_then(Time::from_nanoseconds)
        .unwrap_or_default()
}

fn header(frame: &str) -> Header {
    Header {
        stamp: Time::default(),
        frame_id: frame.to_owned(),
    }
}

fn pose(x: f64, y: f64, yaw: f64) -> Pose {
    Pose {
        position: Point { x, y, z: 0.0 },
        orientation: Quaternion::from_yaw(yaw),
    }
}

// The QoS rosbag2 records for a channel, shared with the tracker runs' files.
use fractrack_results::mcap_layout::offered_qos as qos;

/// The channel ids of a run's file.
#[derive(Debug, Clone, Copy)]
struct Channels {
    odom: u16,
    truth: u16,
    tf: u16,
    cmd: Option<u16>,
    joints: u16,
    reference: Option<u16>,
    signals: u16,
}

/// The CDR of each channel's message as a template built once by the serde encoder, with the
/// stamp and the `float64` fields that change patched in at each sample
/// ([`fractrack_ros2msg::template`]): the same bytes as encoding the message, without serde
/// or an allocation per message.
#[derive(Debug)]
struct Templates {
    /// `/odom`: [`odometry`]'s 13 values
    odom: CdrTemplate,
    /// `/ground_truth/odom`, likewise
    truth: CdrTemplate,
    /// `/tf`: [`transform`]'s 7 values
    tf: CdrTemplate,
    /// `/cmd_vel`: [`twist_stamped`]'s 6 values
    cmd: CdrTemplate,
    /// `/joint_states`: [`joint_state`]'s 6 values
    joints: CdrTemplate,
    /// `/reference`: [`pose_stamped`]'s 7 values
    reference: CdrTemplate,
    /// `/fractrack/signals`: one value per column, made at the first sample (which fixes the
    /// columns)
    signals: Option<CdrTemplate>,
}

/// The value at `i` of a template's values (0 beyond them: a template's `make` is only ever
/// called with all of its values).
fn at(values: &[f64], i: usize) -> f64 {
    values.get(i).copied().unwrap_or_default()
}

/// A pose from 7 values from `i`: position `x, y, z`, orientation `x, y, z, w`.
fn pose_at(values: &[f64], i: usize) -> Pose {
    Pose {
        position: Point {
            x: at(values, i),
            y: at(values, i + 1),
            z: at(values, i + 2),
        },
        orientation: Quaternion {
            x: at(values, i + 3),
            y: at(values, i + 4),
            z: at(values, i + 5),
            w: at(values, i + 6),
        },
    }
}

/// A twist from 6 values from `i`: linear `x, y, z`, angular `x, y, z`.
fn twist_at(values: &[f64], i: usize) -> Twist {
    let v3 = |j: usize| Vector3 {
        x: at(values, j),
        y: at(values, j + 1),
        z: at(values, j + 2),
    };
    Twist {
        linear: v3(i),
        angular: v3(i + 3),
    }
}

/// The values of [`pose_at`] for a planar pose `(x, y, φ)`.
fn pose_values(x: f64, y: f64, yaw: f64) -> [f64; 7] {
    let q = Quaternion::from_yaw(yaw);
    [x, y, 0.0, q.x, q.y, q.z, q.w]
}

/// `/odom` and `/ground_truth/odom`: frame `odom`, child `base_link`, the pose (values 0–6)
/// and the twist (7–12), zero covariances.
fn odometry(stamp: Time, values: &[f64]) -> Odometry {
    Odometry {
        header: Header {
            stamp,
            frame_id: FRAME_ODOM.to_owned(),
        },
        child_frame_id: FRAME_BASE.to_owned(),
        pose: PoseWithCovariance {
            pose: pose_at(values, 0),
            ..PoseWithCovariance::default()
        },
        twist: TwistWithCovariance {
            twist: twist_at(values, 7),
            ..TwistWithCovariance::default()
        },
    }
}

/// `/tf`: one transform `odom` → `base_link`, translation and rotation as [`pose_at`]'s.
fn transform(stamp: Time, values: &[f64]) -> TfMessage {
    let p = pose_at(values, 0);
    TfMessage {
        transforms: vec![TransformStamped {
            header: Header {
                stamp,
                frame_id: FRAME_ODOM.to_owned(),
            },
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
    }
}

/// `/cmd_vel`: frame `base_link`, the twist of [`twist_at`].
fn twist_stamped(stamp: Time, values: &[f64]) -> TwistStamped {
    TwistStamped {
        header: Header {
            stamp,
            frame_id: FRAME_BASE.to_owned(),
        },
        twist: twist_at(values, 0),
    }
}

/// `/joint_states`: [`JOINT_NAMES`], positions (values 0, 1), velocities (2, 3), efforts
/// (4, 5), left then right.
fn joint_state(stamp: Time, values: &[f64]) -> JointState {
    let pair = |i: usize| vec![at(values, i), at(values, i + 1)];
    JointState {
        header: Header {
            stamp,
            frame_id: String::new(),
        },
        name: JOINT_NAMES.iter().map(|s| (*s).to_owned()).collect(),
        position: pair(0),
        velocity: pair(2),
        effort: pair(4),
    }
}

/// `/reference`: frame `odom`, the pose of [`pose_at`].
fn pose_stamped(stamp: Time, values: &[f64]) -> PoseStamped {
    PoseStamped {
        header: Header {
            stamp,
            frame_id: FRAME_ODOM.to_owned(),
        },
        pose: pose_at(values, 0),
    }
}

/// `/fractrack/signals`: one dimension per column (`label` its name, size 1, stride 1), the
/// values in the columns' order.
fn signals_array(columns: &[Signal], values: &[f64]) -> Float64MultiArray {
    Float64MultiArray {
        layout: MultiArrayLayout {
            dim: columns
                .iter()
                .map(|c| MultiArrayDimension {
                    label: c.name.to_owned(),
                    size: 1,
                    stride: 1,
                })
                .collect(),
            data_offset: 0,
        },
        data: values.to_vec(),
    }
}

/// Writes a run as MCAP ([module docs](self)): one message per channel per sample it is
/// handed (decimate with [`ObserverMode::Every`](crate::observer::ObserverMode::Every)).
/// [`McapWriter::into_inner`] attaches `metrics.json` and writes the summary.
pub struct McapWriter<W: Write> {
    mcap: McapFile<W>,
    channels: Channels,
    /// the run's time-series columns (closed or open loop)
    series: &'static [Signal],
    /// the columns of `/fractrack/signals`, fixed at the first sample (whose tracked point
    /// says whether `x, y` are P0's)
    columns: Option<Vec<Signal>>,
    templates: Box<Templates>,
    /// the values of `/fractrack/signals` at the sample being written
    signal_values: Vec<f64>,
    /// samples written (each channel's next sequence number)
    samples: u32,
    /// the log time of the last sample written, ns
    last_ns: u64,
    /// whether the controller measures the truth (then `/odom` has the true lateral slip
    /// speed; odometry has none)
    measures_truth: bool,
}

impl<W: Write> std::fmt::Debug for McapWriter<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapWriter")
            .field("channels", &self.channels)
            .field("samples", &self.samples)
            .finish_non_exhaustive()
    }
}

impl<W: Write> McapWriter<W> {
    /// A writer of a run of `built` into `out`: the header, schemas, channels, the metadata
    /// record and `/plan` are written now. `scenario_toml` is the filled-in scenario (the
    /// metadata's `scenario`).
    ///
    /// # Errors
    /// A run longer than 2³¹ s (beyond a ROS 2 stamp), or the output's I/O error.
    pub fn new(out: W, built: &BuiltScenario, scenario_toml: &str) -> Result<Self, SimError> {
        let duration = built.steps() as f64 * built.dt();
        if duration >= MAX_STAMP_SECONDS {
            return Err(SimError::InvalidParameter {
                name: "simulation.duration".to_owned(),
                value: duration,
                requirement: "must be below 2147483647 s for timeseries_format = \"mcap\" \
                              (a ROS 2 time stamp holds int32 seconds)",
            });
        }
        let mut mcap = create(out)?;
        // first, outside any chunk (a metadata record closes the chunk being written)
        mcap.write_metadata(&run_metadata(
            scenario_toml,
            built.scenario().disturbances.seed,
        ))?;
        let closed = built.is_closed_loop();
        let trajectory = built.trajectory();
        let (volatile, latched) = (qos_metadata(false), qos_metadata(true));
        let mut channel = |topic: &str, name: &str, schema: &str, meta: &BTreeMap<_, _>| {
            add_ros2_channel(&mut mcap, topic, name, schema, meta)
        };
        let odom = channel(
            topic::ODOM,
            Odometry::TYPE_NAME,
            Odometry::SCHEMA,
            &volatile,
        )?;
        let truth = channel(
            topic::GROUND_TRUTH,
            Odometry::TYPE_NAME,
            Odometry::SCHEMA,
            &volatile,
        )?;
        let tf = channel(
            topic::TF,
            TfMessage::TYPE_NAME,
            TfMessage::SCHEMA,
            &volatile,
        )?;
        let cmd = if closed {
            Some(channel(
                topic::CMD_VEL,
                TwistStamped::TYPE_NAME,
                TwistStamped::SCHEMA,
                &volatile,
            )?)
        } else {
            None
        };
        let joints = channel(
            topic::JOINT_STATES,
            JointState::TYPE_NAME,
            JointState::SCHEMA,
            &volatile,
        )?;
        let (reference, plan) = if trajectory.is_some() {
            (
                Some(channel(
                    topic::REFERENCE,
                    PoseStamped::TYPE_NAME,
                    PoseStamped::SCHEMA,
                    &volatile,
                )?),
                Some(channel(
                    topic::PLAN,
                    Path::TYPE_NAME,
                    Path::SCHEMA,
                    &latched,
                )?),
            )
        } else {
            (None, None)
        };
        let signals = channel(
            topic::SIGNALS,
            Float64MultiArray::TYPE_NAME,
            Float64MultiArray::SCHEMA,
            &volatile,
        )?;
        if let (Some(plan), Some(trajectory)) = (plan, trajectory) {
            let path = plan_path(trajectory, built.dt(), built.steps());
            let mut buf = Vec::new();
            encode_cdr_into(&path, &mut buf)?;
            put(&mut mcap, 0, plan, 0, &buf)?;
        }
        let templates = Box::new(Templates {
            odom: CdrTemplate::new(13, odometry)?,
            truth: CdrTemplate::new(13, odometry)?,
            tf: CdrTemplate::new(7, transform)?,
            cmd: CdrTemplate::new(6, twist_stamped)?,
            joints: CdrTemplate::new(6, joint_state)?,
            reference: CdrTemplate::new(7, pose_stamped)?,
            signals: None,
        });
        Ok(Self {
            mcap,
            channels: Channels {
                odom,
                truth,
                tf,
                cmd,
                joints,
                reference,
                signals,
            },
            series: if closed {
                &signal::CLOSED_LOOP_SIGNALS
            } else {
                &signal::OPEN_LOOP_SIGNALS
            },
            columns: None,
            templates,
            signal_values: Vec::new(),
            samples: 0,
            last_ns: 0,
            measures_truth: built.scenario().sensing.measurement == MeasurementKind::Truth,
        })
    }

    /// Number of samples written so far.
    pub fn samples(&self) -> usize {
        self.samples as usize
    }

    /// Attaches `metrics_json` (the run's `metrics.json`, if it has one), writes the last
    /// chunk, the summary and the footer, and hands back the underlying writer.
    pub fn into_inner(mut self, metrics_json: Option<&str>) -> Result<W, SimError> {
        if let Some(text) = metrics_json {
            self.mcap.attach(
                METRICS_ATTACHMENT,
                METRICS_MEDIA_TYPE,
                self.last_ns,
                self.last_ns,
                text.as_bytes(),
            )?;
        }
        Ok(self.mcap.finish()?)
    }

    /// Fixes the columns of `/fractrack/signals` and its template at the first sample.
    fn fix_columns(&mut self, s: &Sample) -> Result<(), SimError> {
        if self.columns.is_some() {
            return Ok(());
        }
        let tracks_p0 = !matches!(
            s.telemetry.as_ref().map(|t| t.tracking),
            Some(TrackingPoint::CenterOfMass { .. })
        );
        let columns = signal_columns(self.series, tracks_p0);
        self.templates.signals = Some(CdrTemplate::new(columns.len(), |_, values| {
            signals_array(&columns, values)
        })?);
        self.signal_values = Vec::with_capacity(columns.len());
        self.columns = Some(columns);
        Ok(())
    }
}

/// The reference path of `/plan`: the trajectory at the run's sample times `k·dt`, a pose
/// kept at the first sample, at each sample where the path's length (summed chords between
/// consecutive samples) has reached the next multiple of [`PLAN_SPACING`], and at the last
/// sample; each stamped with its sample's time, in `odom`, its yaw the reference heading.
fn plan_path(trajectory: &AnyTrajectory, dt: f64, steps: usize) -> Path {
    let mut poses = Vec::new();
    let mut keep = |t: f64, x: f64, y: f64, phi: f64| {
        poses.push(PoseStamped {
            header: Header {
                stamp: stamp(stamp_nanoseconds(t)),
                frame_id: FRAME_ODOM.to_owned(),
            },
            pose: pose(x, y, phi),
        });
    };
    let mut arc = 0.0;
    let mut next = PLAN_SPACING;
    let mut previous: Option<(f64, f64)> = None;
    for k in 0..=steps {
        let t = k as f64 * dt;
        let r = trajectory.sample(t);
        let kept = match previous {
            None => true,
            Some((px, py)) => {
                arc += (r.x - px).hypot(r.y - py);
                if arc >= next {
                    // the next multiple of the spacing beyond the length reached
                    next = (libm::floor(arc / PLAN_SPACING) + 1.0) * PLAN_SPACING;
                    true
                } else {
                    k == steps
                }
            }
        };
        if kept {
            keep(t, r.x, r.y, r.phi);
        }
        previous = Some((r.x, r.y));
    }
    Path {
        header: header(FRAME_ODOM),
        poses,
    }
}

/// Writes the message of CDR `bytes` on `channel` at `ns`.
fn put<W: Write>(
    mcap: &mut McapFile<W>,
    sequence: u32,
    channel: u16,
    ns: u64,
    bytes: &[u8],
) -> Result<(), SimError> {
    mcap.write_message(channel, sequence, ns, ns, bytes)?;
    Ok(())
}

impl<W: Write> Observer for McapWriter<W> {
    fn observe(&mut self, s: &Sample) -> Result<(), SimError> {
        self.fix_columns(s)?;
        let ns = stamp_nanoseconds(s.t);
        let time = stamp(ns);
        let Self {
            mcap,
            channels: ch,
            columns,
            templates: tpl,
            signal_values,
            samples,
            measures_truth,
            ..
        } = self;
        let seq = *samples;
        // one message per channel, in a fixed order
        let measured = s.measured;
        let pose = pose_values(measured.pose.x, measured.pose.y, measured.pose.phi);
        let lateral = if *measures_truth {
            s.outputs.slip.eta_dot
        } else {
            0.0
        };
        let [px, py, pz, qx, qy, qz, qw] = pose;
        let odom = [
            px,
            py,
            pz,
            qx,
            qy,
            qz,
            qw,
            measured.twist.v,
            lateral,
            0.0,
            0.0,
            0.0,
            measured.twist.omega,
        ];
        put(mcap, seq, ch.odom, ns, tpl.odom.fill(time, &odom)?)?;

        let truth = &s.outputs;
        let [tx, ty, tz, tqx, tqy, tqz, tqw] =
            pose_values(truth.pose.x, truth.pose.y, truth.pose.phi);
        let truth_values = [
            tx,
            ty,
            tz,
            tqx,
            tqy,
            tqz,
            tqw,
            truth.twist.v,
            truth.slip.eta_dot,
            0.0,
            0.0,
            0.0,
            truth.twist.omega,
        ];
        put(
            mcap,
            seq,
            ch.truth,
            ns,
            tpl.truth.fill(time, &truth_values)?,
        )?;

        put(mcap, seq, ch.tf, ns, tpl.tf.fill(time, &pose)?)?;

        if let Some(cmd) = ch.cmd {
            let twist = [
                value(&signal::V_REF, s),
                0.0,
                0.0,
                0.0,
                0.0,
                value(&signal::OMEGA_REF, s),
            ];
            put(mcap, seq, cmd, ns, tpl.cmd.fill(time, &twist)?)?;
        }

        // left, right (JOINT_NAMES); the plant's arrays are (right, left)
        let [angle_r, angle_l] = truth.wheel_angles;
        let [rate_r, rate_l] = truth.wheel_speeds;
        let joints = [
            angle_l,
            angle_r,
            rate_l,
            rate_r,
            s.torques.left,
            s.torques.right,
        ];
        put(mcap, seq, ch.joints, ns, tpl.joints.fill(time, &joints)?)?;

        if let Some(reference) = ch.reference {
            let pose = pose_values(
                value(&signal::X_D, s),
                value(&signal::Y_D, s),
                value(&signal::PHI_D, s),
            );
            put(mcap, seq, reference, ns, tpl.reference.fill(time, &pose)?)?;
        }

        signal_values.clear();
        signal_values.extend(columns.iter().flatten().map(|c| value(c, s)));
        if let Some(signals) = tpl.signals.as_mut() {
            put(
                mcap,
                seq,
                ch.signals,
                ns,
                signals.fill(time, signal_values)?,
            )?;
        }
        *samples = samples.saturating_add(1);
        self.last_ns = ns;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;
    use std::cell::Cell;
    use std::io::Cursor;
    use std::rc::Rc;

    /// An in-memory file that tells how many bytes it holds.
    struct Tracked {
        file: Cursor<Vec<u8>>,
        len: Rc<Cell<usize>>,
    }

    impl Write for Tracked {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            let n = self.file.write(buf)?;
            self.len.set(self.file.get_ref().len());
            Ok(n)
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    /// The writer streams: while the run goes, the file already holds all but the chunk
    /// being filled (at most 1 MiB of messages before compression); the summary and the
    /// last chunk are what `into_inner` adds.
    #[test]
    fn chunks_reach_the_file_as_the_run_goes() {
        let text = "[trajectory]\nkind = \"circle\"\n[controller]\nkind = \"pid\"\n\
                    [simulation]\nduration = 6.0\n";
        let built = Scenario::from_toml_str(text, "test")
            .unwrap()
            .build()
            .unwrap();
        let len = Rc::new(Cell::new(0));
        let out = Tracked {
            file: Cursor::new(Vec::new()),
            len: Rc::clone(&len),
        };
        let mut w = McapWriter::new(out, &built, "").unwrap();
        let mut grew_at = Vec::new();
        {
            struct Watch<'a, W: Write>(&'a mut McapWriter<W>, &'a Cell<usize>, &'a mut Vec<usize>);
            impl<W: Write> Observer for Watch<'_, W> {
                fn observe(&mut self, s: &Sample) -> Result<(), SimError> {
                    let before = self.1.get();
                    self.0.observe(s)?;
                    if self.1.get() > before {
                        self.2.push(s.k);
                    }
                    Ok(())
                }
            }
            let mut watch = Watch(&mut w, &len, &mut grew_at);
            built.run(&mut [&mut watch]).unwrap();
        }
        let during = len.get();
        let file = w.into_inner(None).unwrap();
        let total = file.file.get_ref().len();
        // 6001 samples of ~2.3 kB of messages: ~14 MB before compression, 13 chunks or so
        assert!(grew_at.len() >= 5, "the file grew only at {grew_at:?}");
        assert!(
            total - during < 1 << 20,
            "{} of {total} bytes were held back until the end",
            total - during
        );
        assert_eq!(w_samples(&file.file), 6001);
    }

    /// The number of `/odom` messages in an MCAP file.
    fn w_samples(file: &Cursor<Vec<u8>>) -> usize {
        mcap::MessageStream::new(file.get_ref())
            .unwrap()
            .filter(|m| m.as_ref().unwrap().channel.topic == topic::ODOM)
            .count()
    }

    #[test]
    fn columns_leave_out_what_other_channels_carry() {
        let names = |v: Vec<Signal>| v.iter().map(|s| s.name).collect::<Vec<_>>().join(",");
        assert_eq!(
            names(signal_columns(&signal::CLOSED_LOOP_SIGNALS, true)),
            "t,phi_d,v_d,omega_d,x_com,y_com,phi,e_x,e_y,e_phi,k_p,k_i,k_d,e,sigma_r,sigma_l"
        );
        assert_eq!(
            names(signal_columns(&signal::CLOSED_LOOP_SIGNALS, false)),
            "t,phi_d,v_d,omega_d,x,y,x_com,y_com,phi,e_x,e_y,e_phi,k_p,k_i,k_d,e,sigma_r,sigma_l"
        );
        assert_eq!(
            names(signal_columns(&signal::OPEN_LOOP_SIGNALS, true)),
            "t,x_com,y_com,phi,sigma_r,sigma_l"
        );
    }

    #[test]
    fn stamps_are_rounded_nanoseconds() {
        assert_eq!(stamp_nanoseconds(0.0), 0);
        assert_eq!(stamp_nanoseconds(12566.0 * 0.001), 12_566_000_000);
        assert_eq!(stamp_nanoseconds(0.1 + 0.2), 300_000_000);
        assert_eq!(stamp_nanoseconds(f64::NAN), 0);
        let t = stamp(stamp_nanoseconds(3.000_000_000_6));
        assert_eq!((t.sec, t.nanosec), (3, 1));
    }

    #[test]
    fn a_run_beyond_a_ros_stamp_is_refused_by_key() {
        let text = "[controller]\nkind = \"open-loop\"\ntorques = [0.0, 0.0]\n\
                    [simulation]\nduration = 3e9\ndt = 1e3\n";
        let built = Scenario::from_toml_str(text, "test")
            .unwrap()
            .build()
            .unwrap();
        let e = McapWriter::new(Cursor::new(Vec::new()), &built, "").unwrap_err();
        assert!(e.to_string().contains("simulation.duration"), "{e}");
    }
}
