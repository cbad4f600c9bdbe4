//! The tracker slot: what a tracker sees every control period and what it returns
//! (docs/trackers.md §1).

use fractrack_control::{CommandLimits, Pose2, Twist};

use crate::error::TrackerFault;
use crate::history::CommandHistory;
use crate::path::Path;
use crate::response::ResponseParams;

/// The local path: the poses `start ..= end` of the path, from the pose closest to the robot
/// (searched within 1.0 m of path length ahead of the last closest pose, never the last pose)
/// to where the local path is cut (4.0 m of length from `start`, or the last pose).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Window {
    /// index of the closest pose (the local path's first)
    pub start: usize,
    /// index of the local path's last pose (`> start`)
    pub end: usize,
}

/// What a tracker sees at a control instant.
#[derive(Debug, Clone, Copy)]
pub struct TrackerInput<'a> {
    /// the control instant `t_k`, s (from 0)
    pub t: f64,
    /// the measured pose (truth or odometry), m, m, rad
    pub pose: Pose2,
    /// the measured body twist, m/s and rad/s
    pub twist: Twist,
    /// the whole path
    pub path: &'a Path,
    /// the local path
    pub window: Window,
    /// the goal pose (the path's last pose, or the benchmark's goal heading), m, m, rad
    pub goal: Pose2,
    /// the command applied last (after the limits), m/s and rad/s; 0 at the first period
    pub last_command: Twist,
    /// the commands sent so far, each stamped with its send time (the ones in flight for
    /// latency compensation)
    pub in_flight: &'a CommandHistory,
}

/// What a tracker is built with besides its own parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackerContext {
    /// the control period `T_c`, s (> 0; `tracker.period`, default 0.05)
    pub period: f64,
    /// the reference speed `v_d` of the time-indexed trackers (Lyapunov, LQR, MPC) along the
    /// path, m/s (> 0; `tracker.speed`, default 0.5)
    pub speed: f64,
    /// the command limits the executor applies after the tracker (`[limits]`), if any
    pub limits: CommandLimits,
    /// the plant's response when the plant is the lagged unicycle (what a delay-aware tracker
    /// may assume by default), `None` on the full robot
    pub response: Option<ResponseParams>,
    /// the scenario's seed (`[disturbances] seed`); sampling trackers draw from its stream 2
    pub seed: u64,
}

/// An outer law that maps what the robot knows to a command `(v, ω)` once per control period.
///
/// Built once (its parameters checked then); `command` never allocates and never panics.
pub trait Tracker {
    /// The command `(v, ω)` (m/s, rad/s) for the period starting at `input.t`, before the
    /// command limits, or the reason none can be given (the run is then marked failed). A
    /// returned command is finite.
    fn command(&mut self, input: &TrackerInput<'_>) -> Result<Twist, TrackerFault>;

    /// Back to the state after construction (a new run).
    fn reset(&mut self);

    /// How many past commands this tracker needs to see in [`TrackerInput::in_flight`] (its
    /// latency compensation replays the ones still in flight): the executor's history holds
    /// at least this many. By default 2.
    fn history_capacity(&self) -> usize {
        2
    }

    /// Whether the tracker reads [`TrackerInput::window`]. One that does not (a time-indexed
    /// law that reads only the reference at `t`) lets the executor skip the window's search
    /// at each of its steps — the paper's law runs every `dt` on the full robot — and is
    /// handed an empty window instead; its commands are the same. By default `true`.
    fn uses_window(&self) -> bool {
        true
    }

    /// Whether the tracker follows the time-indexed reference ([`crate::Path::reference_at`]:
    /// Lyapunov, LQR, MPC), so that the error to it is what the tracker drives to zero. A
    /// path tracker (pure pursuit, RPP, MPPI) follows the path at its own speed: the error to
    /// the time-indexed point grows as it falls behind or runs ahead, with the robot on the
    /// path. By default `false`.
    fn follows_time_reference(&self) -> bool {
        false
    }

    /// The tracker's `kind` as scenario files spell it (`pure-pursuit`, `rpp`, `lqr`, `mpc`,
    /// `mppi`, `lyapunov`).
    fn kind(&self) -> &'static str;
}

/// `Ok(command)` when both components are finite, else [`TrackerFault::NonFinite`]: the one
/// check every tracker's command passes before it is sent on.
pub fn finite_command(command: Twist) -> Result<Twist, TrackerFault> {
    if !command.v.is_finite() {
        Err(TrackerFault::NonFinite {
            what: "linear velocity command",
        })
    } else if !command.omega.is_finite() {
        Err(TrackerFault::NonFinite {
            what: "angular velocity command",
        })
    } else {
        Ok(command)
    }
}
