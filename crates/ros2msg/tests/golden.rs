//! Golden bytes and schemas: every message's CDR encoding and `ros2msg` schema equal those of
//! `rosbags` (`tools/ros2msg_golden.py`, fixture `tests/fixtures/golden.json`), and the
//! fixture's bytes decode to the fixture's value.

use fractrack_ros2msg::builtin_interfaces::Time;
use fractrack_ros2msg::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus, KeyValue};
use fractrack_ros2msg::geometry_msgs::*;
use fractrack_ros2msg::nav_msgs::{Odometry, Path};
use fractrack_ros2msg::rosgraph_msgs::Clock;
use fractrack_ros2msg::sensor_msgs::JointState;
use fractrack_ros2msg::std_msgs::*;
use fractrack_ros2msg::tf2_msgs::TfMessage;
use fractrack_ros2msg::{Message, decode_cdr, encode_cdr};
use serde_json::Value;
use std::fmt::Debug;

fn fixture() -> Value {
    serde_json::from_str(include_str!("fixtures/golden.json")).unwrap()
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

fn unhex(text: &str) -> Vec<u8> {
    (0..text.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(&text[i..i + 2], 16).unwrap())
        .collect()
}

/// Checks one type against its fixture entry; returns its type name.
fn check<T: Message + PartialEq + Debug>(all: &Value) -> &'static str {
    let entry = &all[T::TYPE_NAME];
    assert!(entry.is_object(), "{} has no fixture", T::TYPE_NAME);
    let value: T = serde_json::from_value(entry["value"].clone()).unwrap();
    let bytes = encode_cdr(&value).unwrap();
    assert_eq!(
        hex(&bytes),
        entry["cdr_hex"].as_str().unwrap(),
        "{}",
        T::TYPE_NAME
    );
    let reference = unhex(entry["cdr_hex"].as_str().unwrap());
    assert_eq!(
        decode_cdr::<T>(&reference).unwrap(),
        value,
        "{}",
        T::TYPE_NAME
    );
    assert_eq!(
        T::SCHEMA,
        entry["schema"].as_str().unwrap(),
        "{}",
        T::TYPE_NAME
    );
    let (package, name) = T::TYPE_NAME.split_once("/msg/").unwrap();
    assert_eq!(T::DDS_TYPE_NAME, format!("{package}::msg::dds_::{name}_"));
    T::TYPE_NAME
}

#[test]
fn every_message_matches_rosbags() {
    let all = fixture();
    let checked = [
        check::<Time>(&all),
        check::<Header>(&all),
        check::<MultiArrayDimension>(&all),
        check::<MultiArrayLayout>(&all),
        check::<Float64MultiArray>(&all),
        check::<Point>(&all),
        check::<Vector3>(&all),
        check::<Quaternion>(&all),
        check::<Pose>(&all),
        check::<PoseWithCovariance>(&all),
        check::<Twist>(&all),
        check::<TwistWithCovariance>(&all),
        check::<TwistStamped>(&all),
        check::<PoseStamped>(&all),
        check::<Transform>(&all),
        check::<TransformStamped>(&all),
        check::<Odometry>(&all),
        check::<Path>(&all),
        check::<TfMessage>(&all),
        check::<JointState>(&all),
        check::<Clock>(&all),
        check::<KeyValue>(&all),
        check::<DiagnosticStatus>(&all),
        check::<DiagnosticArray>(&all),
    ];
    // every fixture entry is checked
    let mut names: Vec<&str> = all
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    names.sort_unstable();
    let mut checked = checked.to_vec();
    checked.sort_unstable();
    assert_eq!(names, checked);
}

#[test]
fn odometry_has_the_documented_size() {
    let odom = Odometry {
        header: Header {
            stamp: Time::default(),
            frame_id: "odom".into(),
        },
        child_frame_id: "base_link".into(),
        ..Odometry::default()
    };
    assert_eq!(encode_cdr(&odom).unwrap().len(), 4 + 720);
}
