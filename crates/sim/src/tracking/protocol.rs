//! The path protocol on the full robot (docs/trackers.md §3), one definition for the
//! in-process tracker over an inner loop ([`super::TrackerPolicy`]) and for a tracker
//! elsewhere whose commands a simulated robot takes (the ROS 2 robot node's policy): what
//! happens at each of the tracker's instants `t = j · T_c`, on the robot's true pose.
//!
//! At an instant of the tracking phase ([`ProtocolRun::instant`]): if the goal is reached
//! ([`GoalCheck`]) the tracking phase ends there, unsampled, and the command becomes `(0, 0)`
//! ([`Action::Stop`]); past [`PathProtocol::limit`] periods the run is over, failed;
//! otherwise the tracker gives its command ([`Action::Track`]) and the sample — the true
//! pose, its signed cross-track error, the command after the limits — goes to the metrics
//! ([`ProtocolRun::tracked`]). After the goal the robot settles for [`SETTLE_TIME`], sampled
//! at each of its periods; the run is over ([`ProtocolRun::finished`]) after the last
//! settling sample, or at the period limit.

use fractrack_control::{Pose2, Twist};
use fractrack_results::path_metric::PathMetrics;
use fractrack_trackers::{CrossTrack, Path};

use super::goal::GoalCheck;
use super::path_metrics::PathMetricsAccumulator;
use super::path_run::{SETTLE_TIME, max_periods};

/// The period of the benchmark's limit, s: its `floor(4 · length / 0.5 / 0.05) + 400` counts
/// periods of Nav2's 20 Hz.
pub const BENCHMARK_PERIOD: f64 = 0.05;

/// The path protocol's timing, in periods of the tracker.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PathProtocol {
    /// the limit on the tracking phase, periods
    pub limit: usize,
    /// the settling periods after the goal
    pub settle: usize,
}

impl PathProtocol {
    /// The protocol of a path `length` m long for a tracker of period `period` (s): the
    /// benchmark's limit [`max_periods`] as a time (at its 0.05 s), in the tracker's periods
    /// (rounded up; the same count at 0.05 s), and [`SETTLE_TIME`] in them (at least 1).
    pub fn new(length: f64, period: f64) -> Self {
        let time = max_periods(length) as f64 * BENCHMARK_PERIOD;
        let limit = libm::ceil(time / period - 1e-9);
        let settle = libm::round(SETTLE_TIME / period).max(1.0);
        let count = |x: f64| {
            if x.is_finite() && x >= 1.0 {
                x.min(1e9) as usize
            } else {
                1
            }
        };
        Self {
            limit: count(limit),
            settle: count(settle),
        }
    }

    /// The control periods of the longest run: tracking, then settling.
    pub fn periods(&self) -> usize {
        self.limit.saturating_add(self.settle)
    }
}

/// Where a run of the path protocol is.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    Tracking,
    /// the goal reached at `since` (s); `periods` settled so far
    Settling {
        since: f64,
        periods: usize,
    },
    /// over: the time of the tracking phase (s) and whether the goal was reached
    Done {
        time: f64,
        success: bool,
    },
}

/// What the policy does at one of the tracker's instants.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// ask the tracker for its command, then hand the command after the limits to
    /// [`ProtocolRun::tracked`]
    Track,
    /// the goal is reached: the command is `(0, 0)` from now on (not rate-limited)
    Stop,
    /// nothing to command (a settling sample is taken, or the run is over): the command held
    /// stays
    Hold,
}

/// The path protocol's state in one run (module docs).
#[derive(Debug, Clone)]
pub struct ProtocolRun {
    timing: PathProtocol,
    period: f64,
    goal: GoalCheck,
    cross: CrossTrack,
    metrics: PathMetricsAccumulator,
    initial: PathMetricsAccumulator,
    phase: Phase,
    /// the true pose at the last control step seen
    truth: Pose2,
    /// the time of the last control step seen, s
    t: f64,
}

impl ProtocolRun {
    /// The protocol of a run on `path` to `goal` with `timing`, the tracker's period `period`
    /// (s), the robot starting with the heading `start_heading` (rad, for the start
    /// overshoot).
    pub fn new(
        path: &Path,
        goal: Pose2,
        timing: PathProtocol,
        period: f64,
        start_heading: f64,
    ) -> Self {
        let metrics = PathMetricsAccumulator::new(path.first().phi, start_heading, goal);
        Self {
            timing,
            period,
            goal: GoalCheck::new(goal, path.length()),
            cross: CrossTrack::new(),
            metrics,
            initial: metrics,
            phase: Phase::Tracking,
            truth: Pose2::default(),
            t: 0.0,
        }
    }

    /// The timing.
    pub fn timing(&self) -> PathProtocol {
        self.timing
    }

    /// Every control step: its time `t` (s) and the robot's true pose (m, m, rad).
    pub fn see(&mut self, t: f64, truth: &Pose2) {
        self.truth = *truth;
        self.t = t;
    }

    /// The tracker's instant `t` (s), its `period_index` `j` (`t = j · T_c`), on `path`: what
    /// the policy does (module docs). A settling sample is taken here.
    pub fn instant(&mut self, path: &Path, t: f64, period_index: usize) -> Action {
        let truth = self.truth;
        match self.phase {
            Phase::Done { .. } => Action::Hold,
            Phase::Settling { since, periods } => {
                let periods = periods + 1;
                let cte = self.cross.update(path, truth.x, truth.y).cte;
                self.metrics.sample(truth, cte, Twist::default());
                self.phase = if periods >= self.timing.settle {
                    Phase::Done {
                        time: since,
                        success: true,
                    }
                } else {
                    Phase::Settling { since, periods }
                };
                Action::Hold
            }
            Phase::Tracking => {
                if self.goal.reached(&truth) {
                    self.phase = Phase::Settling {
                        since: t,
                        periods: 0,
                    };
                    Action::Stop
                } else if period_index >= self.timing.limit {
                    self.phase = Phase::Done {
                        time: self.timing.limit as f64 * self.period,
                        success: false,
                    };
                    Action::Hold
                } else {
                    Action::Track
                }
            }
        }
    }

    /// After [`Action::Track`]: the tracker's command after the limits, `command`; the
    /// sample goes to the metrics.
    pub fn tracked(&mut self, path: &Path, command: Twist) {
        let truth = self.truth;
        let closest = self.cross.update(path, truth.x, truth.y);
        self.goal.note(path, &closest);
        self.metrics.sample(truth, closest.cte, command);
    }

    /// Whether the run is over (settled, or the period limit reached).
    pub fn finished(&self) -> bool {
        matches!(self.phase, Phase::Done { .. })
    }

    /// The metrics of the run so far; `fault_time` (s) is when a tracker's fault ended it.
    pub fn metrics(&self, fault_time: Option<f64>) -> PathMetrics {
        let (time, success) = match (self.phase, fault_time) {
            (Phase::Done { time, success }, _) => (time, success),
            (Phase::Settling { since, .. }, _) => (since, true),
            (Phase::Tracking, Some(t)) => (t, false),
            (Phase::Tracking, None) => (self.t, false),
        };
        self.metrics.finish(self.truth, time, success)
    }

    /// Back to the start of a run.
    pub fn reset(&mut self) {
        self.goal.reset();
        self.cross.reset();
        self.metrics = self.initial;
        self.phase = Phase::Tracking;
        self.truth = Pose2::default();
        self.t = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn straight() -> Path {
        let poses = (0..=20)
            .map(|i| Pose2::new(f64::from(i) * 0.05, 0.0, 0.0))
            .collect();
        Path::new(poses).unwrap()
    }

    #[test]
    fn goal_stop_settle_done() {
        let path = straight();
        let goal = path.last();
        let timing = PathProtocol {
            limit: 100,
            settle: 2,
        };
        let mut p = ProtocolRun::new(&path, goal, timing, 0.05, 0.0);
        p.see(0.0, &Pose2::new(0.0, 0.0, 0.0));
        assert_eq!(p.instant(&path, 0.0, 0), Action::Track);
        p.tracked(&path, Twist::new(0.5, 0.0));
        // at the goal: stop, unsampled; then two settling samples, then over
        p.see(0.05, &goal);
        assert_eq!(p.instant(&path, 0.05, 1), Action::Stop);
        assert!(!p.finished());
        p.see(0.1, &goal);
        assert_eq!(p.instant(&path, 0.1, 2), Action::Hold);
        assert!(!p.finished());
        p.see(0.15, &goal);
        assert_eq!(p.instant(&path, 0.15, 3), Action::Hold);
        assert!(p.finished());
        let m = p.metrics(None);
        assert!(m.success && m.time == 0.05, "{m:?}");
        assert_eq!(m.final_xy_error, 0.0);
        p.reset();
        assert!(!p.finished());
    }

    #[test]
    fn the_period_limit_fails_the_run() {
        let path = straight();
        let timing = PathProtocol {
            limit: 1,
            settle: 2,
        };
        let mut p = ProtocolRun::new(&path, path.last(), timing, 0.05, 0.0);
        p.see(0.0, &path.first());
        assert_eq!(p.instant(&path, 0.0, 0), Action::Track);
        p.tracked(&path, Twist::default());
        p.see(0.05, &path.first());
        assert_eq!(p.instant(&path, 0.05, 1), Action::Hold);
        assert!(p.finished());
        let m = p.metrics(None);
        assert!(!m.success && (m.time - 0.05).abs() < 1e-15, "{m:?}");
    }
}
