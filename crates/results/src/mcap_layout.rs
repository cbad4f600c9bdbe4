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
    /// `/ground_truth/odom`
    Odometry(Odometry),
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
            Self::TruthX => "pose.pose.position.x",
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
            (Self::TruthX, Carrier::Odometry(o)) => Some(o.pose.pose.position.x),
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

/// The field carrying `column` in a run whose tracked point is P0 (`tracks_p0`) or not;
/// `None` when the column is in `/fractrack/signals`.
pub fn carrier_of(column: &Signal, tracks_p0: bool) -> Option<Field> {
    CARRIED
        .iter()
        .find(|c| c.signal == *column && (tracks_p0 || !c.only_p0))
        .map(|c| c.field)
}

/// The columns of `/fractrack/signals` for a run whose time series has `series` columns:
/// those no standard message carries exactly ([`carrier_of`]), in the series' order.
pub fn signal_columns(series: &[Signal], tracks_p0: bool) -> Vec<Signal> {
    series
        .iter()
        .filter(|s| carrier_of(s, tracks_p0).is_none())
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

/// The time-series columns of a run: closed loop (the file has `/cmd_vel`) or open loop.
pub fn run_columns(closed_loop: bool) -> &'static [Signal] {
    if closed_loop {
        &signal::CLOSED_LOOP_SIGNALS
    } else {
        &signal::OPEN_LOOP_SIGNALS
    }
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
    }

    #[test]
    fn every_carried_column_is_a_closed_loop_column_once() {
        for (i, c) in CARRIED.iter().enumerate() {
            assert!(signal::CLOSED_LOOP_SIGNALS.contains(&c.signal), "{:?}", c);
            assert!(
                CARRIED[..i].iter().all(|d| d.signal != c.signal),
                "{:?}",
                c
            );
            assert!(c.field.path().contains('.') || c.field.path().contains('['));
        }
    }

    #[test]
    fn a_field_reads_only_its_own_message() {
        let mut o = Odometry::default();
        o.pose.pose.position.x = 1.5;
        o.twist.twist.angular.z = -0.25;
        let o = Carrier::Odometry(o);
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
