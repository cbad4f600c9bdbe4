//! A tracker on the full robot (docs/trackers.md §1): the executor's control policy that runs
//! the tracker every `m = round(T_c / dt)` control steps (its own period `T_c`), holds its
//! command between (zero-order hold), passes it through the command limits at `T_c`, and hands
//! it every `dt` to the inner loop that `[controller]` names, which turns it into the wheel
//! torques exactly as it does the paper's law's references.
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
use fractrack_trackers::lyapunov::trajectory_reference;
use fractrack_trackers::{
    AnyTracker, CommandHistory, LocalWindow, Path, Tracker, TrackerFault, TrackerInput,
};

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
}

impl TrackerPolicy {
    /// `tracker` on `path` (to `goal`) over `inner` (built at the executor's `dt`), its
    /// command limited by `limiter` (built at the tracker's period), run every `every ≥ 1`
    /// control steps; `speed` is the time-indexed reference's `v_d` (m/s).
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
        let reference = trajectory_reference(&self.path.reference_at(t, self.speed));
        let error = TrackingError::of(&measured.pose, &reference);
        if self.fault.is_none() && self.k.is_multiple_of(self.every) {
            let pose = measured.pose;
            let window = self.window.update(&self.path, pose.x, pose.y);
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

    fn reset(&mut self) {
        self.tracker.reset();
        self.inner.reset();
        self.limiter.reset();
        self.k = 0;
        self.held = Twist::default();
        self.history.clear();
        self.window.reset();
        self.fault = None;
    }

    fn fault(&self) -> Option<(f64, TrackerFault)> {
        self.fault
    }
}
