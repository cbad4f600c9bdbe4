//! Where each time-series column is in a run's `run.mcap` (docs/interop.md §1.3): the one
//! table the MCAP writer (`fractrack_sim::mcap_writer`) and the reader
//! ([`crate::mcap_read`]) share.
//!
//! A run's file carries every time-series column as the same `f64` it has in
//! `timeseries.csv`. Thirteen columns are fields of the standard ROS 2 messages
//! ([`CARRIED`]); every other column — the time `t` and the headings among them, which a
//! stamp in whole nanoseconds and a yaw quaternion cannot give back to the last bit — is an
//! entry of `/fractrack/signals`, a `std_msgs/msg/Float64MultiArray` whose dimensions are
//! labelled with the columns' names ([`signal_columns`]).
//!
//! | column | topic | field |
//! |---|---|---|
//! | `x`, `y` (when the tracked point is P0) | `/ground_truth/odom` | `pose.pose.position.x`, `.y` |
//! | `v`, `eta_dot`, `omega` | `/ground_truth/odom` | `twist.twist.linear.x`, `linear.y`, `angular.z` |
//! | `x_d`, `y_d` | `/reference` | `pose.position.x`, `.y` |
//! | `v_ref`, `omega_ref` | `/cmd_vel` | `twist.linear.x`, `twist.angular.z` |
//! | `tau_l`, `tau_r` | `/joint_states` | `effort[0]`, `effort[1]` |
//! | `theta_dot_l`, `theta_dot_r` | `/joint_states` | `velocity[0]`, `velocity[1]` |
//! | everything else | `/fractrack/signals` | the entry labelled with the column's name |
//!
//! A tracker run on the lagged unicycle (`fractrack bench nav2 --format mcap`, its time
//! series `t,x,y,yaw,v,w,cmd_v,cmd_w,cte`) has no plant beyond its pose and measured twist:
//! its file holds `/odom`, `/tf`, `/cmd_vel`, `/plan` (the tracker's polyline) and
//! `/fractrack/signals` ([`TRACKER_CARRIED`]):
//!
//! | column | topic | field |
//! |---|---|---|
//! | `x`, `y` | `/odom` | `pose.pose.position.x`, `.y` |
//! | `v`, `w` (measured) | `/odom` | `twist.twist.linear.x`, `angular.z` |
//! | `cmd_v`, `cmd_w` | `/cmd_vel` | `twist.linear.x`, `twist.angular.z` |
//! | `t`, `yaw`, `cte` | `/fractrack/signals` | by label |

use fractrack_ros2msg::geometry_msgs::{PoseStamped, TwistStamped};
use fractrack_ros2msg::nav_msgs::Odometry;
use fractrack_ros2msg::sensor_msgs::JointState;

use crate::signal::{self, Signal};

/// The topics of a run's MCAP file.
pub mod topic {
    /// the controller's measurement
    pub const ODOM: &str = "/odom";
    /// the true pose and twist
    pub const GROUND_TRUTH: &str = "/ground_truth/odom";
    /// `odom` → `base_link`
    pub const TF: &str = "/tf";
    /// the outer loop's command
    pub const CMD_VEL: &str = "/cmd_vel";
    /// the wheels
    pub const JOINT_STATES: &str = "/joint_states";
    /// the reference pose
    pub const REFERENCE: &str = "/reference";
    /// the reference path, once
    pub const PLAN: &str = "/plan";
    /// the other time-series columns
    pub const SIGNALS: &str = "/fractrack/signals";
}

/// A field of a standard message that carries a time-series column exactly.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// `/odom` `pose.pose.position.x` (a tracker run's position), m
    OdomX,
    /// `/odom` `pose.pose.position.y`, m
    OdomY,
    /// `/odom` `twist.twist.linear.x` (a tracker run's measured speed), m/s
    OdomV,
    /// `/odom` `twist.twist.angular.z` (a tracker run's measured yaw rate), rad/s
    OdomOmega,
    /// `/ground_truth/odom` `pose.pose.position.x`, m
    TruthX,
    /// `/ground_truth/odom` `pose.pose.position.y`, m
    TruthY,
    /// `/ground_truth/odom` `twist.twist.linear.x`, m/s
    TruthV,
    /// `/ground_truth/odom` `twist.twist.linear.y` (the lateral slip speed), m/s
    TruthLateral,
    /// `/ground_truth/odom` `twist.twist.angular.z`, rad/s
    TruthOmega,
    /// `/reference` `pose.position.x`, m
    ReferenceX,
    /// `/reference` `pose.position.y`, m
    ReferenceY,
    /// `/cmd_vel` `twist.linear.x`, m/s
    CommandV,
    /// `/cmd_vel` `twist.angular.z`, rad/s
    CommandOmega,
    /// `/joint_states` `effort[0]` (the left wheel), N·m
    EffortLeft,
    /// `/joint_states` `effort[1]` (the right wheel), N·m
    EffortRight,
    /// `/joint_states` `velocity[0]` (the left wheel), rad/s
    VelocityLeft,
    /// `/joint_states` `velocity[1]` (the right wheel), rad/s
    VelocityRight,
}

/// A message holding [`Field`]s, decoded.
#[derive(Debug, Clone, PartialEq)]
pub enum Carrier {
    /// `/ground_truth/odom` or `/odom` (boxed: an odometry holds two covariance matrices)
    Odometry(Box<Odometry>),
    /// `/reference`
    Pose(PoseStamped),
    /// `/cmd_vel`
    Twist(TwistStamped),
    /// `/joint_states`
    Joints(JointState),
}

impl Field {
    /// The topic of the message holding it.
    pub const fn topic(self) -> &'static str {
        match self {
            Self::OdomX | Self::OdomY | Self::OdomV | Self::OdomOmega => topic::ODOM,
            Self::TruthX | Self::TruthY | Self::TruthV | Self::TruthLateral | Self::TruthOmega => {
                topic::GROUND_TRUTH
            }
            Self::ReferenceX | Self::ReferenceY => topic::REFERENCE,
            Self::CommandV | Self::CommandOmega => topic::CMD_VEL,
            Self::EffortLeft | Self::EffortRight | Self::VelocityLeft | Self::VelocityRight => {
                topic::JOINT_STATES
            }
        }
    }

    /// The field's path in its message, as ROS 2 tools name it.
    pub const fn path(self) -> &'static str {
        match self {
            Self::OdomX | Self::TruthX => "pose.pose.position.x",
            Self::OdomY => "pose.pose.position.y",
            Self::OdomV => "twist.twist.linear.x",
            Self::OdomOmega => "twist.twist.angular.z",
            Self::TruthY => "pose.pose.position.y",
            Self::TruthV => "twist.twist.linear.x",
            Self::TruthLateral => "twist.twist.linear.y",
            Self::TruthOmega => "twist.twist.angular.z",
            Self::ReferenceX => "pose.position.x",
            Self::ReferenceY => "pose.position.y",
            Self::CommandV => "twist.linear.x",
            Self::CommandOmega => "twist.angular.z",
            Self::EffortLeft => "effort[0]",
            Self::EffortRight => "effort[1]",
            Self::VelocityLeft => "velocity[0]",
            Self::VelocityRight => "velocity[1]",
        }
    }

    /// Its value in `message`: `None` when `message` is not of the field's topic's type, or
    /// is a joint state with fewer than two entries in the array.
    pub fn of(self, message: &Carrier) -> Option<f64> {
        match (self, message) {
            (Self::OdomX | Self::TruthX, Carrier::Odometry(o)) => Some(o.pose.pose.position.x),
            (Self::OdomY, Carrier::Odometry(o)) => Some(o.pose.pose.position.y),
            (Self::OdomV, Carrier::Odometry(o)) => Some(o.twist.twist.linear.x),
            (Self::OdomOmega, Carrier::Odometry(o)) => Some(o.twist.twist.angular.z),
            (Self::TruthY, Carrier::Odometry(o)) => Some(o.pose.pose.position.y),
            (Self::TruthV, Carrier::Odometry(o)) => Some(o.twist.twist.linear.x),
            (Self::TruthLateral, Carrier::Odometry(o)) => Some(o.twist.twist.linear.y),
            (Self::TruthOmega, Carrier::Odometry(o)) => Some(o.twist.twist.angular.z),
            (Self::ReferenceX, Carrier::Pose(p)) => Some(p.pose.position.x),
            (Self::ReferenceY, Carrier::Pose(p)) => Some(p.pose.position.y),
            (Self::CommandV, Carrier::Twist(c)) => Some(c.twist.linear.x),
            (Self::CommandOmega, Carrier::Twist(c)) => Some(c.twist.angular.z),
            (Self::EffortLeft, Carrier::Joints(j)) => j.effort.first().copied(),
            (Self::EffortRight, Carrier::Joints(j)) => j.effort.get(1).copied(),
            (Self::VelocityLeft, Carrier::Joints(j)) => j.velocity.first().copied(),
            (Self::VelocityRight, Carrier::Joints(j)) => j.velocity.get(1).copied(),
            _ => None,
        }
    }
}

/// A column a standard message carries exactly.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Carried {
    /// the time-series column
    pub signal: Signal,
    /// where it is
    pub field: Field,
    /// whether only when the tracked point is P0 (`x`, `y`: `/ground_truth/odom` holds P0;
    /// with `tracking_point = "com"` the columns are the centre of mass's, in
    /// `/fractrack/signals`)
    pub only_p0: bool,
}

const fn carried(signal: Signal, field: Field) -> Carried {
    Carried {
        signal,
        field,
        only_p0: false,
    }
}

/// The columns the standard messages carry exactly (the table of the [module docs](self)).
pub const CARRIED: [Carried; 13] = [
    Carried {
        signal: signal::X,
        field: Field::TruthX,
        only_p0: true,
    },
    Carried {
        signal: signal::Y,
        field: Field::TruthY,
        only_p0: true,
    },
    carried(signal::V, Field::TruthV),
    carried(signal::ETA_DOT, Field::TruthLateral),
    carried(signal::OMEGA, Field::TruthOmega),
    carried(signal::X_D, Field::ReferenceX),
    carried(signal::Y_D, Field::ReferenceY),
    carried(signal::V_REF, Field::CommandV),
    carried(signal::OMEGA_REF, Field::CommandOmega),
    carried(signal::TAU_L, Field::EffortLeft),
    carried(signal::TAU_R, Field::EffortRight),
    carried(signal::THETA_DOT_L, Field::VelocityLeft),
    carried(signal::THETA_DOT_R, Field::VelocityRight),
];

/// The columns of a tracker run the standard messages carry exactly (the second table of
/// the [module docs](self)).
pub const TRACKER_CARRIED: [Carried; 6] = [
    carried(signal::X, Field::OdomX),
    carried(signal::Y, Field::OdomY),
    carried(signal::V_MEASURED, Field::OdomV),
    carried(signal::W_MEASURED, Field::OdomOmega),
    carried(signal::CMD_V, Field::CommandV),
    carried(signal::CMD_W, Field::CommandOmega),
];

/// What kind of run a file holds, which fixes its columns and where they are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunKind {
    /// the full robot under a controller (the file has `/ground_truth/odom` and `/cmd_vel`)
    ClosedLoop,
    /// the full robot under fixed torques (`/ground_truth/odom`, no `/cmd_vel`)
    OpenLoop,
    /// a tracker on the lagged unicycle (`/cmd_vel`, no `/ground_truth/odom`)
    Tracker,
}

impl RunKind {
    /// The kind of a file with (`truth`) or without `/ground_truth/odom` and with (`command`)
    /// or without `/cmd_vel`; `None` for a file with neither.
    pub fn of_channels(truth: bool, command: bool) -> Option<Self> {
        match (truth, command) {
            (true, true) => Some(Self::ClosedLoop),
            (true, false) => Some(Self::OpenLoop),
            (false, true) => Some(Self::Tracker),
            (false, false) => None,
        }
    }

    /// The run's time-series columns, in order.
    pub fn columns(self) -> &'static [Signal] {
        match self {
            Self::ClosedLoop => &signal::CLOSED_LOOP_SIGNALS,
            Self::OpenLoop => &signal::OPEN_LOOP_SIGNALS,
            Self::Tracker => &signal::TRACKER_SIGNALS,
        }
    }

    /// The columns its standard messages carry exactly.
    pub fn carried(self) -> &'static [Carried] {
        match self {
            Self::ClosedLoop | Self::OpenLoop => &CARRIED,
            Self::Tracker => &TRACKER_CARRIED,
        }
    }

    /// The field carrying `column` in a run of this kind whose tracked point is P0
    /// (`tracks_p0`) or not; `None` when the column is in `/fractrack/signals`.
    pub fn carrier_of(self, column: &Signal, tracks_p0: bool) -> Option<Field> {
        self.carried()
            .iter()
            .find(|c| c.signal == *column && (tracks_p0 || !c.only_p0))
            .map(|c| c.field)
    }

    /// The columns of `/fractrack/signals` of a run of this kind: those no standard message
    /// carries exactly ([`Self::carrier_of`]), in the run's column order.
    pub fn signal_columns(self, tracks_p0: bool) -> Vec<Signal> {
        self.columns()
            .iter()
            .filter(|s| self.carrier_of(s, tracks_p0).is_none())
            .copied()
            .collect()
    }
}

/// The columns of `/fractrack/signals` for a run of the full robot whose time series has
/// `series` columns: those no standard message carries exactly, in the series' order.
pub fn signal_columns(series: &[Signal], tracks_p0: bool) -> Vec<Signal> {
    series
        .iter()
        .filter(|s| RunKind::ClosedLoop.carrier_of(s, tracks_p0).is_none())
        .copied()
        .collect()
}

/// The log time of a sample at `t` seconds, which is also its messages' header stamp:
/// `round(t · 10⁹)` ns (0 for a time that is not finite or negative, which a sample's
/// `t = k·dt` never is).
pub fn stamp_nanoseconds(t: f64) -> u64 {
    // `as` saturates, and maps NaN to 0
    (t * 1e9).round() as u64
}

/// The QoS rosbag2 records for a channel (`offered_qos_profiles`, in rosbag2's YAML with the
/// numeric policies every version reads): reliable, keep last `depth`, volatile or transient
/// local (the plan, sent once), durations unspecified.
pub fn offered_qos(transient_local: bool) -> String {
    let (depth, durability) = if transient_local { (1, 1) } else { (10, 2) };
    format!(
        "- history: 1\n  depth: {depth}\n  reliability: 1\n  durability: {durability}\n  \
         deadline:\n    sec: 0\n    nsec: 0\n  lifespan:\n    sec: 0\n    nsec: 0\n  \
         liveliness: 1\n  liveliness_lease_duration:\n    sec: 0\n    nsec: 0\n  \
         avoid_ros_namespace_conventions: false"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(v: &[Signal]) -> String {
        v.iter().map(|s| s.name).collect::<Vec<_>>().join(",")
    }

    #[test]
    fn signals_hold_what_no_standard_message_carries() {
        assert_eq!(
            names(&signal_columns(&signal::CLOSED_LOOP_SIGNALS, true)),
            "t,phi_d,v_d,omega_d,x_com,y_com,phi,e_x,e_y,e_phi,k_p,k_i,k_d,e,sigma_r,sigma_l"
        );
        assert_eq!(
            names(&signal_columns(&signal::CLOSED_LOOP_SIGNALS, false)),
            "t,phi_d,v_d,omega_d,x,y,x_com,y_com,phi,e_x,e_y,e_phi,k_p,k_i,k_d,e,sigma_r,sigma_l"
        );
        assert_eq!(
            names(&signal_columns(&signal::OPEN_LOOP_SIGNALS, true)),
            "t,x_com,y_com,phi,sigma_r,sigma_l"
        );
        assert_eq!(
            names(&RunKind::ClosedLoop.signal_columns(true)),
            names(&signal_columns(&signal::CLOSED_LOOP_SIGNALS, true))
        );
        assert_eq!(names(&RunKind::Tracker.signal_columns(true)), "t,yaw,cte");
    }

    #[test]
    fn the_kind_of_a_run_is_told_by_its_channels() {
        assert_eq!(RunKind::of_channels(true, true), Some(RunKind::ClosedLoop));
        assert_eq!(RunKind::of_channels(true, false), Some(RunKind::OpenLoop));
        assert_eq!(RunKind::of_channels(false, true), Some(RunKind::Tracker));
        assert_eq!(RunKind::of_channels(false, false), None);
        for c in TRACKER_CARRIED {
            assert!(signal::TRACKER_SIGNALS.contains(&c.signal), "{c:?}");
        }
    }

    #[test]
    fn the_qos_is_rosbag2s_yaml() {
        assert!(offered_qos(false).contains("depth: 10\n  reliability: 1\n  durability: 2"));
        assert!(offered_qos(true).contains("depth: 1\n  reliability: 1\n  durability: 1"));
    }

    #[test]
    fn every_carried_column_is_a_closed_loop_column_once() {
        for (i, c) in CARRIED.iter().enumerate() {
            assert!(signal::CLOSED_LOOP_SIGNALS.contains(&c.signal), "{:?}", c);
            assert!(CARRIED[..i].iter().all(|d| d.signal != c.signal), "{:?}", c);
            assert!(c.field.path().contains('.') || c.field.path().contains('['));
        }
    }

    #[test]
    fn a_field_reads_only_its_own_message() {
        let mut o = Odometry::default();
        o.pose.pose.position.x = 1.5;
        o.twist.twist.angular.z = -0.25;
        let o = Carrier::Odometry(Box::new(o));
        assert_eq!(Field::TruthX.of(&o), Some(1.5));
        assert_eq!(Field::TruthOmega.of(&o), Some(-0.25));
        assert_eq!(Field::CommandV.of(&o), None);
        let j = Carrier::Joints(JointState {
            effort: vec![0.5],
            ..JointState::default()
        });
        assert_eq!(Field::EffortLeft.of(&j), Some(0.5));
        assert_eq!(Field::EffortRight.of(&j), None);
        assert_eq!(Field::EffortLeft.topic(), topic::JOINT_STATES);
    }
}
