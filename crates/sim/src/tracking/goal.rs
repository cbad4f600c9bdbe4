//! The goal check of the path protocol (docs/trackers.md §3), one definition for the lagged
//! unicycle's [`super::PathRun`] and the full robot's [`super::TrackerPolicy`].
//!
//! The goal is reached when the position is within [`GOAL_XY_TOLERANCE`] of the goal pose
//! (once within it, latched: it stays "reached" for xy, Nav2's `SimpleGoalChecker`) and the
//! heading within [`GOAL_YAW_TOLERANCE`] of the goal's — and, so that a closed path (a circle,
//! a lemniscate: its last pose at or near its first) is not "reached" at `t = 0`, only once the
//! robot's progress along the path has come within [`GOAL_PROGRESS_WINDOW`] of path length of
//! the end. The progress is the arc length `s_q` of the closest point `q` of the polyline at
//! the last sample (the benchmark's forward search, [`fractrack_trackers::CrossTrack`]), 0
//! before the first one; the position latch too waits for the progress. On an open path the
//! goal is at the end, so within 0.25 m of it the closest point is already within 1 m of the
//! end and the gate changes nothing (`fractrack bench nav2`'s summary is the same bytes).

use fractrack_control::{Pose2, wrap_angle};
use fractrack_trackers::{CrossTrackSample, Path};

/// The goal's position tolerance, m (Nav2's `SimpleGoalChecker` default).
pub const GOAL_XY_TOLERANCE: f64 = 0.25;
/// The goal's heading tolerance, rad (Nav2's `SimpleGoalChecker` default).
pub const GOAL_YAW_TOLERANCE: f64 = 0.25;
/// How close to the path's end (m of path length) the robot's progress must have come before
/// the goal can be reached.
pub const GOAL_PROGRESS_WINDOW: f64 = 1.0;

/// The goal check of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalCheck {
    goal: Pose2,
    length: f64,
    progress: f64,
    latched: bool,
}

impl GoalCheck {
    /// For the goal pose `goal` of a path `length` m long.
    pub fn new(goal: Pose2, length: f64) -> Self {
        Self {
            goal,
            length,
            progress: 0.0,
            latched: false,
        }
    }

    /// Back to the start of a run.
    pub fn reset(&mut self) {
        self.progress = 0.0;
        self.latched = false;
    }

    /// Notes the closest point of the path found at a sample (its arc length is the progress).
    pub fn note(&mut self, path: &Path, closest: &CrossTrackSample) {
        let s = path.arc_lengths();
        let Some(p) = path.poses().get(closest.segment) else {
            return;
        };
        let s_q = s.get(closest.segment).copied().unwrap_or(0.0)
            + libm::hypot(closest.x - p.x, closest.y - p.y);
        if s_q.is_finite() {
            self.progress = self.progress.max(s_q);
        }
    }

    /// The progress so far: the arc length of the last closest point, m.
    pub fn progress(&self) -> f64 {
        self.progress
    }

    /// Whether the robot at `pose` has reached the goal (module docs); latches the position.
    pub fn reached(&mut self, pose: &Pose2) -> bool {
        if self.length - self.progress > GOAL_PROGRESS_WINDOW {
            return false;
        }
        let d = libm::hypot(pose.x - self.goal.x, pose.y - self.goal.y);
        self.latched |= d <= GOAL_XY_TOLERANCE;
        self.latched && wrap_angle(self.goal.phi - pose.phi).abs() <= GOAL_YAW_TOLERANCE
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fractrack_trackers::CrossTrack;

    fn circle() -> Path {
        // a closed polygon: its last pose is its first
        let n = 64;
        let poses = (0..=n)
            .map(|i| {
                let a = core::f64::consts::TAU * f64::from(i) / f64::from(n);
                Pose2::new(a.sin(), 1.0 - a.cos(), a)
            })
            .collect();
        Path::new(poses).unwrap()
    }

    #[test]
    fn a_closed_path_is_not_reached_at_the_start() {
        let path = circle();
        let mut g = GoalCheck::new(Pose2::new(0.0, 0.0, core::f64::consts::TAU), path.length());
        // at the start: on the goal, but no progress
        assert!(!g.reached(&Pose2::new(0.0, 0.0, 0.0)));
        // most of the way round: the progress gate opens
        let mut c = CrossTrack::new();
        let mut reached_at = None;
        for i in 0..=200 {
            let a = core::f64::consts::TAU * f64::from(i) / 200.0;
            let pose = Pose2::new(a.sin(), 1.0 - a.cos(), a);
            if g.reached(&pose) {
                reached_at = Some(a);
                break;
            }
            let s = c.update(&path, pose.x, pose.y);
            g.note(&path, &s);
        }
        // reached 0.25 rad of heading before the end (2π − 0.25), and the xy tolerance then
        let a = reached_at.unwrap();
        assert!(
            a > core::f64::consts::TAU - 0.26 && a < core::f64::consts::TAU,
            "{a}"
        );
        assert!(g.progress() > path.length() - GOAL_PROGRESS_WINDOW);
    }

    #[test]
    fn a_short_open_path_needs_no_progress() {
        let path = Path::new(vec![Pose2::new(0.0, 0.0, 0.0), Pose2::new(0.5, 0.0, 0.0)]).unwrap();
        let mut g = GoalCheck::new(path.last(), path.length());
        assert!(!g.reached(&Pose2::new(0.0, 0.0, 0.0)));
        assert!(g.reached(&Pose2::new(0.3, 0.0, 0.0)));
        // latched: farther away again, still reached for xy
        assert!(g.reached(&Pose2::new(0.0, 0.0, 0.1)));
        assert!(!g.reached(&Pose2::new(0.0, 0.0, 0.5)));
    }
}
