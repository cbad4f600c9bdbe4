//! `/plan` (`nav_msgs/msg/Path`): the reference as a timed path, both ways.
//!
//! The simulated robot publishes its scenario's trajectory sampled every [`PLAN_STEP`] s of
//! time (each pose stamped with its time, orientation the reference heading), frame `odom`,
//! once, transient local. The controller node follows a timed path: at time `t` it takes
//! the segment `[t_i, t_{i+1}]` holding `t` and interpolates linearly,
//!
//! ```text
//! s = (t − t_i) / (t_{i+1} − t_i)      (x_d, y_d) = p_i + s · (p_{i+1} − p_i)
//! φ_d = φ_i + s · (φ_{i+1} − φ_i)      v_d = |p_{i+1} − p_i| / (t_{i+1} − t_i)
//! ω_d = (φ_{i+1} − φ_i) / (t_{i+1} − t_i)
//! ```
//!
//! with the headings `φ_i` taken from the quaternions and unwrapped along the path. Before
//! the first stamp the reference is the first pose at rest, after the last the last pose at
//! rest. (A real ROS 2 planner's path is timed when its stamps increase; an untimed path,
//! every stamp equal, is refused: the Lyapunov law tracks a reference in time.) In lockstep
//! with fractrack's simulated robot the node has the exact reference of
//! [`crate::side_channel`] instead; the path is then what a viewer draws.

use fractrack_control::Pose2;
use fractrack_control::trajectory::{Reference, Trajectory};
use fractrack_ros2msg::builtin_interfaces::Time;
use fractrack_ros2msg::geometry_msgs::{Point, Pose, PoseStamped, Quaternion};
use fractrack_ros2msg::nav_msgs::Path;
use fractrack_ros2msg::std_msgs::{
    Float64MultiArray, Header, MultiArrayDimension, MultiArrayLayout,
};
use fractrack_trackers::Path as TrackerPath;

/// The time between two poses of the published plan, s.
pub const PLAN_STEP: f64 = 0.05;

/// The frame of the odometry and the plan.
pub const ODOM_FRAME: &str = "odom";

/// The yaw of a quaternion (rad, in (−π, π]), any roll and pitch ignored.
pub fn yaw_of(q: &Quaternion) -> f64 {
    libm::atan2(
        2.0 * (q.w * q.z + q.x * q.y),
        1.0 - 2.0 * (q.y * q.y + q.z * q.z),
    )
}

/// `yaw` (in (−π, π]) moved by whole turns to be nearest to `previous` (an unwrapped heading).
pub fn unwrap_near(yaw: f64, previous: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let d = yaw - previous;
    previous + (d - tau * libm::round(d / tau))
}

/// The stamp of time `t` (s): `round(t · 10⁹)` ns.
pub fn stamp_ns(t: f64) -> i64 {
    libm::round(t * 1e9) as i64
}

/// A [`Time`] of `ns` nanoseconds (saturating beyond ±68 years).
pub fn time_of(ns: i64) -> Time {
    Time::from_nanoseconds(ns).unwrap_or(if ns < 0 {
        Time {
            sec: i32::MIN,
            nanosec: 0,
        }
    } else {
        Time {
            sec: i32::MAX,
            nanosec: 999_999_999,
        }
    })
}

/// The trajectory over `[0, duration]` as a timed path, a pose every [`PLAN_STEP`] s and the
/// last at `duration`, stamped with its time, in frame [`ODOM_FRAME`].
pub fn path_of(trajectory: &impl Trajectory, duration: f64) -> Path {
    let n = libm::ceil(duration / PLAN_STEP).max(1.0) as usize;
    let poses = (0..=n)
        .map(|i| {
            let t = (i as f64 * PLAN_STEP).min(duration);
            let r = trajectory.sample(t);
            PoseStamped {
                header: Header {
                    stamp: time_of(stamp_ns(t)),
                    frame_id: ODOM_FRAME.to_owned(),
                },
                pose: Pose {
                    position: Point {
                        x: r.x,
                        y: r.y,
                        z: 0.0,
                    },
                    orientation: Quaternion::from_yaw(r.phi),
                },
            }
        })
        .collect();
    Path {
        header: Header {
            stamp: time_of(0),
            frame_id: ODOM_FRAME.to_owned(),
        },
        poses,
    }
}

/// A timed path to follow.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedPath {
    /// the first pose's stamp, ns (times are kept relative to it: a ROS time since the epoch
    /// in f64 seconds resolves only 0.24 µs)
    t0_ns: i64,
    /// `(t_i − t_0` s, `x_i` m, `y_i` m, `φ_i` rad unwrapped`)`, `t_i` strictly increasing
    points: Vec<[f64; 4]>,
}

impl TimedPath {
    /// The path of a `nav_msgs/msg/Path`; the error says what is wrong (fewer than two poses,
    /// stamps not increasing, a value not finite).
    pub fn from_message(path: &Path) -> Result<Self, String> {
        if path.poses.len() < 2 {
            return Err(format!(
                "a path of {} pose(s): a timed path needs two or more",
                path.poses.len()
            ));
        }
        let mut points: Vec<[f64; 4]> = Vec::with_capacity(path.poses.len());
        let t0_ns = path
            .poses
            .first()
            .map_or(0, |p| p.header.stamp.nanoseconds());
        for (i, p) in path.poses.iter().enumerate() {
            let t = p.header.stamp.nanoseconds().saturating_sub(t0_ns) as f64 * 1e-9;
            let (x, y) = (p.pose.position.x, p.pose.position.y);
            let yaw = yaw_of(&p.pose.orientation);
            if !(x.is_finite() && y.is_finite() && yaw.is_finite()) {
                return Err(format!(
                    "poses[{i}]: a position or orientation is not finite"
                ));
            }
            let phi = match points.last() {
                None => yaw,
                Some(last) => {
                    if t <= last[0] {
                        return Err(format!(
                            "poses[{i}].header.stamp = {t} s is not after the previous pose's \
                             ({} s): the Lyapunov law needs a timed path, stamps increasing",
                            last[0]
                        ));
                    }
                    unwrap_near(yaw, last[3])
                }
            };
            points.push([t, x, y, phi]);
        }
        Ok(Self { t0_ns, points })
    }

    /// The time span `[t_first, t_last]`, s (of the stamps' clock).
    pub fn span(&self) -> (f64, f64) {
        let t0 = self.t0_ns as f64 * 1e-9;
        let last = self.points.last().map_or(0.0, |p| p[0]);
        (t0, t0 + last)
    }

    /// The reference at the time `ns` (ns, the stamps' clock). Allocation-free.
    pub fn sample_ns(&self, ns: i64) -> Reference {
        self.sample_relative(ns.saturating_sub(self.t0_ns) as f64 * 1e-9)
    }

    /// The reference at time `t` (s, the stamps' clock).
    pub fn sample(&self, t: f64) -> Reference {
        self.sample_relative(t - self.t0_ns as f64 * 1e-9)
    }

    /// The reference `t` seconds after the first pose. Allocation-free (a binary search).
    fn sample_relative(&self, t: f64) -> Reference {
        let at_rest = |p: &[f64; 4]| Reference {
            x: p[1],
            y: p[2],
            phi: p[3],
            ..Default::default()
        };
        let (Some(first), Some(last)) = (self.points.first(), self.points.last()) else {
            return Reference::default();
        };
        if t.is_nan() || t <= first[0] {
            return at_rest(first);
        }
        if t >= last[0] {
            return at_rest(last);
        }
        // the first point after t (exists: t < last time); i ≥ 1 since t > first time
        let i = self.points.partition_point(|p| p[0] <= t);
        let (Some(a), Some(b)) = (self.points.get(i.wrapping_sub(1)), self.points.get(i)) else {
            return at_rest(last);
        };
        let h = b[0] - a[0];
        let s = (t - a[0]) / h;
        let (dx, dy, dphi) = (b[1] - a[1], b[2] - a[2], b[3] - a[3]);
        Reference {
            x: a[1] + s * dx,
            y: a[2] + s * dy,
            dx: dx / h,
            dy: dy / h,
            ddx: 0.0,
            ddy: 0.0,
            phi: a[3] + s * dphi,
            v: libm::hypot(dx, dy) / h,
            omega: dphi / h,
        }
    }
}

/// The side channel of a tracker's path: the poses exactly (the headings unwrapped as given,
/// which a quaternion does not carry bit for bit) and the goal, which the simulated robot
/// publishes once, transient local, beside `/plan`.
///
/// A `std_msgs/msg/Float64MultiArray` of `n + 1` rows of 3 (`dim[0]` label `goal_then_poses`,
/// size `n + 1`, stride `3 (n + 1)`; `dim[1]` label `x_y_phi`, size 3, stride 3): row 0 the
/// goal, rows `1 ..= n` the path's poses, each `(x m, y m, φ rad)`.
pub const EXACT_PATH_TOPIC: &str = "/fractrack/plan";

const EXACT_ROWS: &str = "goal_then_poses";
const EXACT_COLUMNS: &str = "x_y_phi";

/// A tracker's path as the node follows it: the polyline, the goal, and the time its plan
/// was made (the time-indexed trackers' `t = 0`).
#[derive(Debug, Clone, PartialEq)]
pub struct TrackerPlan {
    /// the path
    pub path: TrackerPath,
    /// the goal pose, m, m, rad
    pub goal: Pose2,
    /// the plan's stamp, ns (the time-indexed reference starts at the first pose then)
    pub t0_ns: i64,
    /// whether it came from the exact side channel ([`EXACT_PATH_TOPIC`])
    pub exact: bool,
}

impl TrackerPlan {
    /// The plan of a `nav_msgs/msg/Path` (Nav2's: the poses' stamps are not used): the poses'
    /// positions and the quaternions' yaws, the goal its last pose, `t = 0` at its header's
    /// stamp. The error says what is wrong (fewer than two poses, a repeated or non-finite
    /// one).
    pub fn from_message(m: &Path) -> Result<Self, String> {
        let poses: Vec<Pose2> = m
            .poses
            .iter()
            .map(|p| {
                Pose2::new(
                    p.pose.position.x,
                    p.pose.position.y,
                    yaw_of(&p.pose.orientation),
                )
            })
            .collect();
        let path = TrackerPath::new(poses).map_err(|e| e.to_string())?;
        Ok(Self {
            goal: path.last(),
            path,
            t0_ns: m.header.stamp.nanoseconds(),
            exact: false,
        })
    }

    /// The plan of the exact side channel (`t = 0` at 0 of the simulated clock).
    pub fn from_exact(m: &Float64MultiArray) -> Result<Self, String> {
        let dims: Vec<(&str, u32)> = m
            .layout
            .dim
            .iter()
            .map(|d| (d.label.as_str(), d.size))
            .collect();
        let rows = match dims.as_slice() {
            [(EXACT_ROWS, rows), (EXACT_COLUMNS, 3)] => *rows as usize,
            _ => {
                return Err(format!(
                    "the dimensions {dims:?} are not [({EXACT_ROWS:?}, n + 1), ({EXACT_COLUMNS:?}, 3)]"
                ));
            }
        };
        if m.data.len() != 3 * rows || rows < 3 {
            return Err(format!(
                "{} values for {rows} rows of 3 (a goal and two or more poses)",
                m.data.len()
            ));
        }
        let mut rows = m.data.chunks_exact(3).map(|r| match r {
            [x, y, phi] => Pose2::new(*x, *y, *phi),
            _ => Pose2::default(), // chunks_exact(3) gives rows of 3
        });
        let goal = rows.next().unwrap_or_default();
        if !(goal.x.is_finite() && goal.y.is_finite() && goal.phi.is_finite()) {
            return Err(format!(
                "the goal ({}, {}, {}) is not finite",
                goal.x, goal.y, goal.phi
            ));
        }
        let path = TrackerPath::new(rows.collect()).map_err(|e| e.to_string())?;
        Ok(Self {
            path,
            goal,
            t0_ns: 0,
            exact: true,
        })
    }

    /// The exact side channel's message of `path` and `goal`.
    pub fn exact_message(path: &TrackerPath, goal: Pose2) -> Float64MultiArray {
        let rows = path.len() + 1;
        let mut data = Vec::with_capacity(3 * rows);
        data.extend([goal.x, goal.y, goal.phi]);
        for p in path.poses() {
            data.extend([p.x, p.y, p.phi]);
        }
        let size = u32::try_from(rows).unwrap_or(u32::MAX);
        Float64MultiArray {
            layout: MultiArrayLayout {
                dim: vec![
                    MultiArrayDimension {
                        label: EXACT_ROWS.to_owned(),
                        size,
                        stride: size.saturating_mul(3),
                    },
                    MultiArrayDimension {
                        label: EXACT_COLUMNS.to_owned(),
                        size: 3,
                        stride: 3,
                    },
                ],
                data_offset: 0,
            },
            data,
        }
    }
}

/// A tracker's path as a `nav_msgs/msg/Path` in frame [`ODOM_FRAME`], stamped 0: each pose's
/// orientation its heading, each pose stamped with the time the time-indexed reference
/// reaches it at `speed` (m/s, `s_i / v_d`), so that the path is a timed one as well.
pub fn polyline_of(path: &TrackerPath, speed: f64) -> Path {
    let poses = path
        .poses()
        .iter()
        .zip(path.arc_lengths())
        .map(|(p, s)| PoseStamped {
            header: Header {
                stamp: time_of(stamp_ns(s / speed)),
                frame_id: ODOM_FRAME.to_owned(),
            },
            pose: Pose {
                position: Point {
                    x: p.x,
                    y: p.y,
                    z: 0.0,
                },
                orientation: Quaternion::from_yaw(p.phi),
            },
        })
        .collect();
    Path {
        header: Header {
            stamp: time_of(0),
            frame_id: ODOM_FRAME.to_owned(),
        },
        poses,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fractrack_control::trajectory::Circle;

    #[test]
    fn quaternions_and_unwrapping() {
        for phi in [-3.0, -0.5, 0.0, 1.0, 3.1] {
            assert!((yaw_of(&Quaternion::from_yaw(phi)) - phi).abs() < 1e-15);
        }
        let phi = 4.0 * std::f64::consts::PI + 0.3;
        let yaw = yaw_of(&Quaternion::from_yaw(phi));
        assert!((unwrap_near(yaw, phi - 0.01) - phi).abs() < 1e-12);
        assert_eq!(stamp_ns(0.001), 1_000_000);
        assert_eq!(
            time_of(1_500_000_000),
            Time {
                sec: 1,
                nanosec: 500_000_000
            }
        );
    }

    /// The circle's plan, followed: the position within the chord's sagitta of the circle
    /// (`R(1 − cos(ω h/2))`), the speed and yaw rate within the chord's ratio.
    #[test]
    fn the_circle_followed_from_its_plan() {
        let c = Circle::default();
        let path = path_of(&c, 20.0);
        assert_eq!(path.poses.len(), 401);
        let p = TimedPath::from_message(&path).unwrap();
        assert_eq!(p.span(), (0.0, 20.0));
        let r0 = c.sample(1.0);
        let (radius, w) = (r0.v / r0.omega, r0.omega);
        let sagitta = radius * (1.0 - (w * PLAN_STEP / 2.0).cos());
        for k in 1..1990 {
            let t = k as f64 * 0.01 + 0.001;
            let (a, b) = (c.sample(t), p.sample(t));
            assert!(
                libm::hypot(a.x - b.x, a.y - b.y) <= sagitta * 1.0001 + 1e-12,
                "t = {t}"
            );
            assert!((a.phi - b.phi).abs() < 1e-9 + w * PLAN_STEP, "t = {t}");
            assert!((a.omega - b.omega).abs() < 1e-9, "t = {t}");
            assert!((b.v / a.v - 1.0).abs() < 1e-3, "t = {t}");
        }
        let end = p.sample(30.0);
        assert_eq!((end.v, end.omega), (0.0, 0.0));
    }

    #[test]
    fn untimed_and_short_paths_are_refused() {
        let mut path = path_of(&Circle::default(), 1.0);
        for p in &mut path.poses {
            p.header.stamp = time_of(0);
        }
        assert!(
            TimedPath::from_message(&path)
                .unwrap_err()
                .contains("stamps increasing")
        );
        path.poses.truncate(1);
        assert!(
            TimedPath::from_message(&path)
                .unwrap_err()
                .contains("two or more")
        );
    }

    /// A tracker's path through the exact side channel comes back bit for bit; through
    /// `/plan` the positions are exact and the headings within 1e-15 rad.
    #[test]
    fn tracker_paths_both_ways() {
        let poses: Vec<Pose2> = (0..40)
            .map(|i| {
                let a = i as f64 * 0.2;
                Pose2::new(a.cos(), a.sin(), a + std::f64::consts::FRAC_PI_2)
            })
            .collect();
        let path = TrackerPath::new(poses).unwrap();
        let goal = Pose2::new(1.0, 2.0, 3.0);
        let exact = TrackerPlan::from_exact(&TrackerPlan::exact_message(&path, goal)).unwrap();
        assert_eq!((&exact.path, exact.goal, exact.exact), (&path, goal, true));
        let m = polyline_of(&path, 0.5);
        let p = TrackerPlan::from_message(&m).unwrap();
        assert_eq!(p.goal.x, path.last().x);
        for (a, b) in p.path.poses().iter().zip(path.poses()) {
            assert_eq!((a.x, a.y), (b.x, b.y));
            assert!((crate::plan::unwrap_near(a.phi, b.phi) - b.phi).abs() < 1e-15);
        }
        // its stamps are the time-indexed reference's, so it is a timed path too
        assert!(TimedPath::from_message(&m).is_ok());
        let mut bad = TrackerPlan::exact_message(&path, goal);
        bad.data.pop();
        assert!(
            TrackerPlan::from_exact(&bad)
                .unwrap_err()
                .contains("values")
        );
        let mut short = m.clone();
        short.poses.truncate(1);
        assert!(TrackerPlan::from_message(&short).is_err());
    }
}
