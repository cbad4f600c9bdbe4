//! The ROS 2 messages fractrack writes into its MCAP runs and its ROS 2 nodes exchange, as
//! plain Rust structs, with what a ROS 2 tool needs to read them: the type's name, its DDS
//! name, its full `ros2msg` schema and its CDR encoding.
//!
//! # A message
//!
//! Each struct has the fields of its `.msg` file, public, in the file's order (CDR is
//! positional: the order *is* the format), with `serde`'s `Serialize` and `Deserialize`, and
//! implements [`Message`]:
//!
//! - [`Message::TYPE_NAME`]: the ROS 2 name, `nav_msgs/msg/Odometry` (an MCAP schema's and
//!   a rosbag2 topic's type);
//! - [`Message::DDS_TYPE_NAME`]: the name the DDS layer uses, `nav_msgs::msg::dds_::Odometry_`;
//! - [`Message::SCHEMA`]: the `ros2msg` text — the message's definition followed by every
//!   type it uses, each after a line of 80 `=` and `MSG: pkg/Type` ([`definitions`]).
//!
//! # CDR
//!
//! [`encode_cdr`] and [`decode_cdr`] write and read the bytes ROS 2 puts on the wire and
//! rosbag2 in a bag: the encapsulation header `00 01 00 00` (CDR, little endian) and the
//! body in XCDR1, every primitive aligned to its size from the body's first byte ([`cdr`]).
//! An `Odometry` is 4 + 720 bytes whatever its values (its two frame names `odom` and
//! `base_link` included).
//!
//! A writer that sends one message shape again and again fills a [`CdrTemplate`] instead:
//! the message's bytes built once by the encoder, with the stamp and the changing `float64`
//! fields written in place at their offsets — the same bytes, without serde or an
//! allocation per message ([`template`]).
//!
//! # The messages
//!
//! | package | types |
//! |---|---|
//! | `builtin_interfaces` | [`Time`](builtin_interfaces::Time) |
//! | `std_msgs` | [`Header`](std_msgs::Header), [`Float64MultiArray`](std_msgs::Float64MultiArray), [`MultiArrayLayout`](std_msgs::MultiArrayLayout), [`MultiArrayDimension`](std_msgs::MultiArrayDimension) |
//! | `geometry_msgs` | [`Point`](geometry_msgs::Point), [`Quaternion`](geometry_msgs::Quaternion), [`Pose`](geometry_msgs::Pose), [`PoseWithCovariance`](geometry_msgs::PoseWithCovariance), [`Vector3`](geometry_msgs::Vector3), [`Twist`](geometry_msgs::Twist), [`TwistWithCovariance`](geometry_msgs::TwistWithCovariance), [`TwistStamped`](geometry_msgs::TwistStamped), [`PoseStamped`](geometry_msgs::PoseStamped), [`Transform`](geometry_msgs::Transform), [`TransformStamped`](geometry_msgs::TransformStamped) |
//! | `nav_msgs` | [`Odometry`](nav_msgs::Odometry), [`Path`](nav_msgs::Path) |
//! | `tf2_msgs` | [`TfMessage`](tf2_msgs::TfMessage) (`tf2_msgs/msg/TFMessage`) |
//! | `sensor_msgs` | [`JointState`](sensor_msgs::JointState) |
//! | `rosgraph_msgs` | [`Clock`](rosgraph_msgs::Clock) |
//! | `diagnostic_msgs` | [`DiagnosticArray`](diagnostic_msgs::DiagnosticArray), [`DiagnosticStatus`](diagnostic_msgs::DiagnosticStatus), [`KeyValue`](diagnostic_msgs::KeyValue) |
//!
//! # Example
//! ```
//! use fractrack_ros2msg::{Message, decode_cdr, encode_cdr};
//! use fractrack_ros2msg::builtin_interfaces::Time;
//! use fractrack_ros2msg::rosgraph_msgs::Clock;
//! let clock = Clock { clock: Time { sec: 1, nanosec: 500_000_000 } };
//! let bytes = encode_cdr(&clock).unwrap();
//! assert_eq!(bytes, [0, 1, 0, 0, 1, 0, 0, 0, 0x00, 0x65, 0xcd, 0x1d]);
//! assert_eq!(decode_cdr::<Clock>(&bytes).unwrap(), clock);
//! assert_eq!(Clock::TYPE_NAME, "rosgraph_msgs/msg/Clock");
//! assert!(Clock::SCHEMA.starts_with("builtin_interfaces/Time clock\n====="));
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

#[macro_use]
pub mod definitions;

/// Implements [`Message`] for a struct: its package, its name and its schema text.
macro_rules! message {
    ($ty:ty, $package:literal, $name:literal, $schema:expr) => {
        impl $crate::Message for $ty {
            const TYPE_NAME: &'static str = concat!($package, "/msg/", $name);
            const DDS_TYPE_NAME: &'static str = concat!($package, "::msg::dds_::", $name, "_");
            const SCHEMA: &'static str = $schema;
        }
    };
}
pub(crate) use message;

pub mod builtin_interfaces;
pub mod cdr;
pub mod diagnostic_msgs;
pub mod error;
mod fixed_array;
pub mod geometry_msgs;
pub mod nav_msgs;
pub mod rosgraph_msgs;
pub mod sensor_msgs;
pub mod std_msgs;
pub mod template;
pub mod tf2_msgs;

pub use cdr::{decode_cdr, encode_cdr, encode_cdr_into};
pub use error::Ros2MsgError;
pub use fixed_array::COVARIANCE_LEN;
pub use template::CdrTemplate;

/// A ROS 2 message type: its names, its schema, and (through serde) its CDR encoding.
pub trait Message: serde::Serialize + serde::de::DeserializeOwned {
    /// The ROS 2 type name, `pkg/msg/Type` (`nav_msgs/msg/Odometry`).
    const TYPE_NAME: &'static str;
    /// The DDS type name, `pkg::msg::dds_::Type_` (`nav_msgs::msg::dds_::Odometry_`).
    const DDS_TYPE_NAME: &'static str;
    /// The full `ros2msg` schema: the definition and those of its dependencies.
    const SCHEMA: &'static str;
}
