//! A [`CdrTemplate`] filled with any values and stamp gives the serde encoder's bytes exactly,
//! for every message shape fractrack sends once per sample (odometry, a transform, a twist, a
//! pose, joint states, a labelled array), whatever its fixed strings and lengths, values
//! drawn from all 2⁶⁴ bit patterns (NaN payloads and −0 included).

use fractrack_ros2msg::builtin_interfaces::Time;
use fractrack_ros2msg::geometry_msgs::*;
use fractrack_ros2msg::nav_msgs::Odometry;
use fractrack_ros2msg::sensor_msgs::JointState;
use fractrack_ros2msg::std_msgs::*;
use fractrack_ros2msg::tf2_msgs::TfMessage;
use fractrack_ros2msg::{CdrTemplate, Message, encode_cdr};
use proptest::prelude::*;

fn f() -> impl Strategy<Value = f64> {
    any::<u64>().prop_map(f64::from_bits)
}
fn text() -> impl Strategy<Value = String> {
    "[a-z_/0-9é]{0,12}"
}
fn time() -> impl Strategy<Value = Time> {
    (any::<i32>(), any::<u32>()).prop_map(|(sec, nanosec)| Time { sec, nanosec })
}
/// Several sets of values of `n` doubles each, with their stamps.
fn fills(n: usize) -> impl Strategy<Value = Vec<(Time, Vec<f64>)>> {
    prop::collection::vec((time(), prop::collection::vec(f(), n)), 1..4)
}

fn v(values: &[f64], i: usize) -> f64 {
    values.get(i).copied().unwrap_or_default()
}
fn pose(values: &[f64], at: usize) -> Pose {
    Pose {
        position: Point {
            x: v(values, at),
            y: v(values, at + 1),
            z: v(values, at + 2),
        },
        orientation: Quaternion {
            x: v(values, at + 3),
            y: v(values, at + 4),
            z: v(values, at + 5),
            w: v(values, at + 6),
        },
    }
}
fn v3(values: &[f64], at: usize) -> Vector3 {
    Vector3 {
        x: v(values, at),
        y: v(values, at + 1),
        z: v(values, at + 2),
    }
}

/// The template of `make` with `n` slots filled with each of `fills` equals the encoder's
/// bytes of `make` with the same values, in turn (a fill overwrites all of the previous one).
fn same_as_encoder<T: Message>(
    n: usize,
    make: impl Fn(Time, &[f64]) -> T,
    fills: &[(Time, Vec<f64>)],
) -> Result<(), TestCaseError> {
    let mut template = CdrTemplate::new(n, &make).unwrap();
    prop_assert_eq!(template.slots(), n);
    for (stamp, values) in fills {
        let expected = encode_cdr(&make(*stamp, values)).unwrap();
        prop_assert_eq!(template.fill(*stamp, values).unwrap(), expected.as_slice());
    }
    Ok(())
}

proptest! {
    #[test]
    fn odometry(frame in text(), child in text(), pc in prop::collection::vec(f(), 36),
                fills in fills(13)) {
        let mut cov = [0.0; 36];
        cov.copy_from_slice(&pc);
        let make = |stamp, values: &[f64]| Odometry {
            header: Header { stamp, frame_id: frame.clone() },
            child_frame_id: child.clone(),
            pose: PoseWithCovariance { pose: pose(values, 0), covariance: cov },
            twist: TwistWithCovariance {
                twist: Twist { linear: v3(values, 7), angular: v3(values, 10) },
                covariance: [0.0; 36],
            },
        };
        same_as_encoder(13, make, &fills)?;
    }

    #[test]
    fn tf(frame in text(), child in text(), fills in fills(7)) {
        let make = |stamp, values: &[f64]| {
            let p = pose(values, 0);
            TfMessage {
                transforms: vec![TransformStamped {
                    header: Header { stamp, frame_id: frame.clone() },
                    child_frame_id: child.clone(),
                    transform: Transform {
                        translation: Vector3 { x: p.position.x, y: p.position.y, z: p.position.z },
                        rotation: p.orientation,
                    },
                }],
            }
        };
        same_as_encoder(7, make, &fills)?;
    }

    #[test]
    fn twist_and_pose_stamped(frame in text(), twists in fills(6), poses in fills(7)) {
        let twist = |stamp, values: &[f64]| TwistStamped {
            header: Header { stamp, frame_id: frame.clone() },
            twist: Twist { linear: v3(values, 0), angular: v3(values, 3) },
        };
        same_as_encoder(6, twist, &twists)?;
        let pose_stamped = |stamp, values: &[f64]| PoseStamped {
            header: Header { stamp, frame_id: frame.clone() },
            pose: pose(values, 0),
        };
        same_as_encoder(7, pose_stamped, &poses)?;
    }

    #[test]
    fn joint_state(frame in text(), names in prop::collection::vec(text(), 0..4),
                   seed in prop::collection::vec(fills(12), 1)) {
        let n = names.len();
        let make = |stamp, values: &[f64]| JointState {
            header: Header { stamp, frame_id: frame.clone() },
            name: names.clone(),
            position: (0..n).map(|i| v(values, i)).collect(),
            velocity: (0..n).map(|i| v(values, n + i)).collect(),
            effort: (0..n).map(|i| v(values, 2 * n + i)).collect(),
        };
        let fills: Vec<_> = seed[0].iter().map(|(t, values)| (*t, values[..3 * n].to_vec())).collect();
        same_as_encoder(3 * n, make, &fills)?;
    }

    #[test]
    fn labelled_array(labels in prop::collection::vec(text(), 0..20), offset in any::<u32>(),
                      seed in prop::collection::vec(fills(20), 1)) {
        let n = labels.len();
        let make = |_stamp, values: &[f64]| Float64MultiArray {
            layout: MultiArrayLayout {
                dim: labels
                    .iter()
                    .map(|label| MultiArrayDimension { label: label.clone(), size: 1, stride: 1 })
                    .collect(),
                data_offset: offset,
            },
            data: values.to_vec(),
        };
        let fills: Vec<_> = seed[0].iter().map(|(t, values)| (*t, values[..n].to_vec())).collect();
        let template = CdrTemplate::new(n, make).unwrap();
        // no header: the stamp is not in the bytes
        prop_assert!(!template.has_stamp());
        same_as_encoder(n, make, &fills)?;
    }
}
