//! A tracker on the full robot (docs/trackers.md §1, §3): the executor's control policy that
//! runs the tracker every `m = round(T_c / dt)` control steps (its own period `T_c`), holds its
//! command between (zero-order hold), passes it through the command limits at `T_c`, and hands
//! it every `dt` to the inner loop that `[controller]` names, which turns it into the wheel
//! torques exactly as it does the paper's law's references.
//!
//! Under the path protocol ([`PathProtocol`], the default with a tracker) the policy also runs
//! the benchmark's protocol at the tracker's instants `t = j · T_c`, on the robot's true pose
//! (the tracker itself sees the measured one; [`super::protocol`]): if the goal is reached
//! ([`super::GoalCheck`]) the tracking phase ends there, unsampled; the command is then `(0,
//! 0)` (not rate-limited, as on the lagged unicycle), which the inner loop holds, and the robot settles for 2 s, sampled
//! at each of its periods; at most [`PathProtocol::limit`] periods of tracking. Each sample
//! (the true pose, its signed cross-track error, the command after the limits) goes to the
//! one accumulator of the §3 metrics ([`super::PathMetricsAccumulator`]); the run ends
//! ([`ControlPolicy::finished`]) after the last settling sample, or at the period limit.
//!
//! The telemetry's reference is the path's time-indexed reference point ([`Path::reference_at`]
//! at the tracker's speed `v_d`), so today's metrics measure the distance to it; the
//! controller's report carries the robot-frame error to it and the held command as `v_ref,
//! ω_ref`. A tracker step that returns a [`TrackerFault`] is kept ([`ControlPolicy::fault`]):
//! the executor ends the run there, failed, with the fault and the time; the command of that
//! step is zero torque.

use fractrack_control::{
    CommandLimiter, ControlOutput, InnerLoop, Pose2, TrackingError, TrackingPoint, Twist,
    WheelTorques,
};
use fractrack_results::path_metric::PathMetrics;
use fractrack_trackers::lyapunov::trajectory_reference;
use fractrack_trackers::{
    AnyTracker, CommandHistory, LocalWindow, Path, Tracker, TrackerFault, TrackerInput, Window,
};

use super::protocol::{Action, ProtocolRun};
pub use super::protocol::{BENCHMARK_PERIOD, PathProtocol};
use crate::run::{Command, ControlPolicy, Measurement, Telemetry};

/// A tracker over an inner loop (module docs).
#[derive(Debug, Clone)]
pub struct TrackerPolicy {
    tracker: AnyTracker,
    path: Path,
    goal: Pose2,
    speed: f64,
    inner: InnerLoop,
    limiter: CommandLimiter,
    every: usize,
    k: usize,
    held: Twist,
    history: CommandHistory,
    window: LocalWindow,
    fault: Option<(f64, TrackerFault)>,
    protocol: Option<ProtocolRun>,
    /// the segment of the last telemetry reference: where the next one's search starts
    reference_segment: usize,
}

impl TrackerPolicy {
    /// `tracker` on `path` (to `goal`) over `inner` (built at the executor's `dt`), its
    /// command limited by `limiter` (built at the tracker's period), run every `every ≥ 1`
    /// control steps; `speed` is the time-indexed reference's `v_d` (m/s). It runs for as
    /// long as the executor does; [`TrackerPolicy::with_path_protocol`] adds the protocol.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        tracker: AnyTracker,
        path: Path,
        goal: Pose2,
        speed: f64,
        inner: InnerLoop,
        limiter: CommandLimiter,
        every: usize,
        history: usize,
    ) -> Self {
        Self {
            tracker,
            path,
            goal,
            speed,
            inner,
            limiter,
            every: every.max(1),
            k: 0,
            held: Twist::default(),
            history: CommandHistory::with_capacity(history),
            window: LocalWindow::new(),
            fault: None,
            protocol: None,
            reference_segment: 0,
        }
    }

    /// The same policy under the path protocol (module docs) with `timing`, the tracker's
    /// period `period` (s) and the robot starting with the heading `start_heading` (rad, for
    /// the start overshoot).
    pub fn with_path_protocol(
        mut self,
        timing: PathProtocol,
        period: f64,
        start_heading: f64,
    ) -> Self {
        self.protocol = Some(ProtocolRun::new(
            &self.path,
            self.goal,
            timing,
            period,
            start_heading,
        ));
        self
    }

    /// The path protocol's timing, if it runs one.
    pub fn path_protocol(&self) -> Option<PathProtocol> {
        self.protocol.as_ref().map(ProtocolRun::timing)
    }

    /// The path protocol's state as built (never stepped), if it runs one: what a tracker
    /// elsewhere runs the same protocol with.
    pub fn protocol(&self) -> Option<&ProtocolRun> {
        self.protocol.as_ref()
    }

    /// One step of the tracker at `t` (s) from what the robot measures: the command after the
    /// limits, held; a fault is kept.
    fn track(&mut self, t: f64, measured: &Measurement) {
        let pose = measured.pose;
        // a tracker that does not read the window (the paper's law, every dt) is spared its
        // search ([`Tracker::uses_window`]): its commands are the same
        let window = if self.tracker.uses_window() {
            self.window.update(&self.path, pose.x, pose.y)
        } else {
            // the path's first segment: a valid window (a path has at least two poses)
            Window { start: 0, end: 1 }
        };
        let input = TrackerInput {
            t,
            pose,
            twist: measured.twist,
            path: &self.path,
            window,
            goal: self.goal,
            last_command: self.held,
            in_flight: &self.history,
        };
        match self.tracker.command(&input) {
            Ok(u) => {
                self.held = self.limiter.limit(&u);
                self.history.push(t, self.held);
            }
            Err(f) => self.fault = Some((t, f)),
        }
    }

    /// A tracker instant `t = j · T_c` (`j` = `period_index`) under the path protocol.
    fn protocol_step(&mut self, t: f64, period_index: usize, measured: &Measurement) {
        let Some(p) = self.protocol.as_mut() else {
            return;
        };
        match p.instant(&self.path, t, period_index) {
            Action::Track => {
                self.track(t, measured);
                if self.fault.is_none()
                    && let Some(p) = self.protocol.as_mut()
                {
                    p.tracked(&self.path, self.held);
                }
            }
            Action::Stop => self.held = Twist::default(),
            Action::Hold => {}
        }
    }

    /// The path followed (what a tracker elsewhere, e.g. a ROS 2 node, is handed).
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The goal pose, m, m, rad.
    pub fn goal(&self) -> Pose2 {
        self.goal
    }

    /// The time-indexed reference's speed `v_d`, m/s.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Whether the tracker follows the time-indexed reference
    /// ([`fractrack_trackers::Tracker::follows_time_reference`]).
    pub fn follows_time_reference(&self) -> bool {
        self.tracker.follows_time_reference()
    }

    /// The inner loop, as built (never stepped).
    pub fn inner(&self) -> &InnerLoop {
        &self.inner
    }

    /// The tracker's period in control steps, `round(T_c / dt) ≥ 1`.
    pub fn every(&self) -> usize {
        self.every
    }
}

impl ControlPolicy for TrackerPolicy {
    fn update(&mut self, t: f64, measured: &Measurement) -> Command {
        self.update_sensed(t, measured, None, &measured.pose)
    }

    fn update_sensed(
        &mut self,
        t: f64,
        measured: &Measurement,
        _sin_cos_phi: Option<(f64, f64)>,
        truth: &Pose2,
    ) -> Command {
        // the time grows every dt: the search starts from the last reference's segment (the
        // same reference as `Path::reference_at`, without its binary search)
        let timed = self
            .path
            .reference_at_from(t, self.speed, self.reference_segment);
        self.reference_segment = timed.segment;
        let reference = trajectory_reference(&timed);
        let error = TrackingError::of(&measured.pose, &reference);
        if let Some(p) = self.protocol.as_mut() {
            p.see(t, truth);
        }
        if self.fault.is_none() && self.k.is_multiple_of(self.every) {
            let j = self.k / self.every;
            if self.protocol.is_some() {
                self.protocol_step(t, j, measured);
            } else {
                self.track(t, measured);
            }
        }
        self.k += 1;
        let inner = self.inner.step(&self.held, &measured.twist);
        let torques = if self.fault.is_some() {
            WheelTorques::default()
        } else {
            inner.torques
        };
        Command {
            torques,
            telemetry: Some(Telemetry {
                reference,
                tracking: TrackingPoint::AxleMidpoint,
                control: Some(ControlOutput {
                    error,
                    reference: self.held,
                    inner,
                }),
            }),
        }
    }

    fn finished(&self) -> bool {
        self.protocol.as_ref().is_some_and(ProtocolRun::finished)
    }

    fn path_metrics(&self) -> Option<PathMetrics> {
        let p = self.protocol.as_ref()?;
        Some(p.metrics(self.fault.map(|(t, _)| t)))
    }

    fn reset(&mut self) {
        self.tracker.reset();
        self.inner.reset();
        self.limiter.reset();
        self.k = 0;
        self.held = Twist::default();
        self.history.clear();
        self.window.reset();
        self.fault = None;
        self.reference_segment = 0;
        if let Some(p) = self.protocol.as_mut() {
            p.reset();
        }
    }

    fn fault(&self) -> Option<(f64, TrackerFault)> {
        self.fault
    }
}
