//! `fractrack sim-node`: a scenario's plant and inner loop as the robot, a ROS 2 node.
//!
//! The scenario runs through the one executor ([`fractrack_sim::study::Run`], with
//! [`Run::controlled_by`](fractrack_sim::study::Run::controlled_by)) with [`RemotePolicy`] as
//! its controller: at each control period `t_k` the policy publishes `/clock`, `/odom` (the
//! measured pose and body twist of P0, frame `odom` → `base_link`) and the exact values of
//! [`crate::side_channel`], takes the kinematic command `(v_ref, ω_ref)` from `/cmd_vel`, and
//! runs the scenario's inner loop on it; [`Broadcaster`] publishes `/tf` and `/joint_states`
//! of each sample (while a reader of them is discovered). `/plan` (the scenario's trajectory,
//! [`crate::plan::path_of`]) is published once, transient local.
//!
//! - Lockstep: the plant advances one period only once the command stamped `t_k` has
//!   arrived; the run is then the in-process run's number for number (the node computes
//!   the law and the limits on the exact values, the policy the same inner loop on the same
//!   references). While it waits it sends the period's messages again: every
//!   [`RESEND_FIRST`] until the run's first command has arrived (the controller's readers are
//!   being matched), later after [`RESEND_FIRST`] and at doubling intervals up to every
//!   [`RESEND_EVERY`] (a controller that is restarted, or a message lost)
//!   and says every [`crate::health::REPORT_EVERY`] that it waits.
//! - Real time: the period `t_k` starts at `t_k` of the wall clock after the start; the
//!   policy uses the latest command, or zero when there is none or it is older than
//!   `cmd_vel_timeout` of simulated time.
//!
//! # A tracker scenario
//!
//! With a `[tracker]` on the full robot the node runs the tracker and the robot node the
//! inner loop of `[controller]`, as `diff_drive_controller` and the hardware would: the
//! policy publishes the period's messages and takes a command only every tracker period
//! (every `round(T_c / dt)` control steps, the in-process run's), holds it in between
//! (zero-order hold) and hands it to the inner loop every `dt`. `/plan` is the tracker's path
//! ([`crate::plan::polyline_of`]) and [`crate::plan::EXACT_PATH_TOPIC`] the same path exactly,
//! with its goal; the telemetry is the in-process run's (the path's time-indexed reference,
//! the error to it, the held command as `v_ref, ω_ref`), so that a lockstep run is `fractrack
//! run`'s bit for bit. A tracker's fault ends the in-process run failed; across the nodes the
//! controller node answers it with a zero command and reports it on `/diagnostics`
//! ([`crate::fault`]), and in lockstep the policy takes the report stamped as the period's
//! command and ends the run as the in-process one ends: the command held from before, zero
//! torque at that step, then the run failed with the fault at that time
//! ([`ControlPolicy::fault`]). In real time the zero command is used, as a robot would.
//!
//! Under the path protocol (docs/trackers.md §3) the policy runs the protocol itself, the one
//! definition of it ([`ProtocolRun`], the in-process policy's), on the true pose: it asks for
//! a command only at the instants of the tracking phase; at the goal's instant the command
//! becomes `(0, 0)`, and at it and the settling instants it publishes the period's messages
//! without asking; the run ends ([`ControlPolicy::finished`]) where the in-process one does,
//! with its path metrics ([`ControlPolicy::path_metrics`]).
//!
//! # The lagged unicycle
//!
//! A lagged-unicycle scenario (`[robot] model = "lagged-unicycle"`) runs as its in-process
//! run does ([`PathRun`]), with [`LaggedRobot`] giving the commands
//! ([`PathRun::run_remote`]): each period it publishes the state (the pose, the measured
//! velocities the in-process tracker sees, the exact values, `/tf`) and takes the node's
//! command, which goes into the plant's commands in flight. The protocol, rows and metrics
//! are the run's own, so a lockstep run is `fractrack run`'s bit for bit.
//!
//! [`PathRun`]: fractrack_sim::tracking::PathRun
//! [`PathRun::run_remote`]: fractrack_sim::tracking::path_run::PathRun::run_remote
//!
//! The run's telemetry — the tracking error `(e_x, e_y, e_φ)` — is the geometry of the
//! measured pose and the reference (docs/control.md §1, eq. 7), which the policy computes as
//! the in-process controller does; `(v_ref, ω_ref)` are the node's.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use fractrack_control::trajectory::Reference;
use fractrack_control::trajectory::{AnyTrajectory, Trajectory};
use fractrack_control::{
    ControlOutput, InnerLoop, Pose2, TrackingError, TrackingPoint, Twist, WheelTorques,
};
use fractrack_ros2msg::diagnostic_msgs::DiagnosticArray;
use fractrack_ros2msg::geometry_msgs::{
    Point, Pose, PoseWithCovariance, Quaternion, Transform, TransformStamped, TwistStamped,
    TwistWithCovariance, Vector3,
};
use fractrack_ros2msg::nav_msgs::{Odometry, Path};
use fractrack_ros2msg::rosgraph_msgs::Clock;
use fractrack_ros2msg::sensor_msgs::JointState;
use fractrack_ros2msg::std_msgs::{Float64MultiArray, Header};
use fractrack_ros2msg::tf2_msgs::TfMessage;
use fractrack_ros2msg::{Message, decode_cdr, encode_cdr_into};
use fractrack_sim::SimError;
use fractrack_sim::observer::Observer;
use fractrack_sim::plant::LaggedState;
use fractrack_sim::run::{Command, ControlPolicy, Measurement, Sample, Telemetry};
use fractrack_sim::scenario::{BuiltScenario, TrackerScenario};
use fractrack_sim::tracking::protocol::Action;
use fractrack_sim::tracking::{Driver, PathMetrics, ProtocolRun, RemoteDriver};
use fractrack_trackers::Path as TrackerPath;
use fractrack_trackers::TrackerFault;
use fractrack_trackers::lyapunov::trajectory_reference;
use rustdds::mio1::{Events, Poll};

use crate::error::Ros2Error;
use crate::health::{Dropped, Notes, REPORT_EVERY};
use crate::node::BASE_FRAME;
use crate::plan::{
    EXACT_PATH_TOPIC, ODOM_FRAME, TrackerPlan, path_of, polyline_of, stamp_ns, time_of,
};
use crate::side_channel::{self, Exact};
use crate::transport::{self, Network, Profile, RawMessage, Transport, Writer};

/// How often, at most, a lockstep robot that waits for its command sends the period's
/// messages again.
pub const RESEND_EVERY: Duration = Duration::from_millis(100);

/// The first wait before a lockstep robot sends a period's messages again; each later wait
/// is twice the one before, up to [`RESEND_EVERY`]. Until the run's first command has
/// arrived the wait stays at this: the first `/odom` of a run usually goes out before the
/// controller's readers are matched and is lost, and the run starts within 10 ms of their
/// matching instead of at the next doubled wait. After that a period whose answer is only
/// late (a loaded machine: a period rarely takes more than a few ms) is seldom sent twice.
pub const RESEND_FIRST: Duration = Duration::from_millis(10);

/// How often, at most, the robot looks again whether anyone subscribes `/tf` and
/// `/joint_states` ([`Broadcaster`]): a reader that appears gets them within this much
/// wall time of its discovery.
pub const LISTENERS_REFRESH: Duration = Duration::from_millis(50);

/// How many fault reports of the controller node a lockstep robot keeps for their command.
const REPORTS_KEPT: usize = 16;

/// The wheels' joint names.
pub const JOINTS: [&str; 2] = ["left_wheel_joint", "right_wheel_joint"];

/// What commands the robot node's inner loop.
#[derive(Debug, Clone)]
enum Outer {
    /// the Lyapunov law on the tracked point and the trajectory, every control step
    Law {
        point: TrackingPoint,
        trajectory: AnyTrajectory,
    },
    /// a tracker on its path, every `every` control steps
    Tracker {
        path: TrackerPath,
        goal: Pose2,
        speed: f64,
        every: usize,
    },
}

/// What the robot node takes from a built scenario: its inner loop and what commands it (the
/// tracked point and the trajectory, or a tracker's path and period), with the path
/// protocol's state when the scenario runs it.
#[derive(Debug, Clone)]
pub struct SimRobot {
    /// the full robot's inner loop; none on the lagged unicycle (it takes `(v, ω)` itself)
    inner: Option<InnerLoop>,
    outer: Outer,
    duration: f64,
    /// the full robot's path protocol (the lagged unicycle's is its run's own)
    protocol: Option<ProtocolRun>,
}

impl SimRobot {
    /// The robot of `built`, which must be a closed-loop scenario or a `[tracker]` over an
    /// inner loop.
    pub fn of(built: &BuiltScenario) -> Result<Self, Ros2Error> {
        if let Some(tp) = built.tracker_policy() {
            return Ok(Self {
                inner: Some(tp.inner().clone()),
                outer: Outer::Tracker {
                    path: tp.path().clone(),
                    goal: tp.goal(),
                    speed: tp.speed(),
                    every: tp.every().max(1),
                },
                duration: built.steps() as f64 * built.dt(),
                protocol: tp.protocol().cloned(),
            });
        }
        let Some(cl) = built.closed_loop() else {
            return Err(Ros2Error::Scenario(format!(
                "controller.kind = \"{}\": the simulated robot node runs a closed loop's inner \
                 loop and takes its outer law's commands from /cmd_vel; give a two-loop kind \
                 (or a [tracker] over one)",
                built.controller_name()
            )));
        };
        let cl = cl?;
        Ok(Self {
            inner: Some(cl.controller().inner().clone()),
            outer: Outer::Law {
                point: cl.controller().tracking_point(),
                trajectory: cl.trajectory().clone(),
            },
            duration: built.steps() as f64 * built.dt(),
            protocol: None,
        })
    }

    /// The robot of a lagged-unicycle scenario (`[robot] model = "lagged-unicycle"`), which
    /// must be driven by a tracker: the node's command is the plant's `(v, ω)` every
    /// `tracker.period` (the run's protocol, rows and metrics are its
    /// [`fractrack_sim::tracking::PathRun`]'s).
    pub fn of_lagged(built: &TrackerScenario) -> Result<Self, Ros2Error> {
        let run = &built.run;
        let speed = match (&run.driver, &built.scenario().tracker) {
            (Driver::Tracker(_), Some(t)) => t.speed,
            _ => {
                return Err(Ros2Error::Scenario(format!(
                    "tracker.kind = \"{}\": the simulated robot node takes its commands from \
                     /cmd_vel; give a tracker kind ({}), which the controller node runs",
                    run.driver.kind(),
                    fractrack_trackers::TrackerParams::KINDS.join(", ")
                )));
            }
        };
        Ok(Self {
            inner: None,
            outer: Outer::Tracker {
                path: run.path.clone(),
                goal: run.goal,
                speed,
                every: 1,
            },
            duration: 0.0,
            protocol: None,
        })
    }
}

/// How the robot node runs.
pub struct SimOptions<'a> {
    /// the DDS domain (`ROS_DOMAIN_ID`)
    pub domain: u16,
    /// the interfaces
    pub network: Network,
    /// lockstep (`true`) or real time
    pub lockstep: bool,
    /// a command older than this (s of simulated time) is not used (real time only)
    pub cmd_vel_timeout: f64,
    /// set by SIGINT or SIGTERM
    pub stop: &'a AtomicBool,
    /// where the notes go
    pub notes: Notes<'a>,
}

/// The robot node's writers.
pub struct SimIo {
    /// when the participant was asked for (the start of [`SimIo::new`])
    created: Instant,
    transport: Transport,
    clock: Writer,
    odom: Writer,
    exact: Writer,
    tf: Writer,
    joints: Writer,
    plan: Writer,
    exact_plan: Writer,
}

impl SimIo {
    /// The participant and its writers, with the reader of `/cmd_vel` (for the policy).
    pub fn new(domain: u16, network: Network) -> Result<(Self, transport::Reader), Ros2Error> {
        let created = Instant::now();
        let t = Transport::new(domain, network)?;
        let cmd = t.reader("/cmd_vel", TwistStamped::TYPE_NAME, Profile::Default)?;
        let io = Self {
            created,
            clock: t.writer("/clock", Clock::TYPE_NAME, Profile::Clock)?,
            odom: t.writer("/odom", Odometry::TYPE_NAME, Profile::Default)?,
            exact: t.writer(
                side_channel::TOPIC,
                Float64MultiArray::TYPE_NAME,
                Profile::Default,
            )?,
            tf: t.writer("/tf", TfMessage::TYPE_NAME, Profile::Default)?,
            joints: t.writer("/joint_states", JointState::TYPE_NAME, Profile::Default)?,
            plan: t.writer("/plan", Path::TYPE_NAME, Profile::Latched)?,
            exact_plan: t.writer(
                EXACT_PATH_TOPIC,
                Float64MultiArray::TYPE_NAME,
                Profile::Latched,
            )?,
            transport: t,
        };
        Ok((io, cmd))
    }
}

fn send<T: Message>(w: &Writer, topic: &str, m: &T, buf: &mut Vec<u8>, notes: Notes) {
    let r = encode_cdr_into(m, buf)
        .map_err(Ros2Error::from)
        .and_then(|()| transport::write(w, topic, RawMessage(buf.clone())));
    if let Err(e) = r {
        notes(&e.to_string());
    }
}

fn header(ns: i64, frame: &str) -> Header {
    Header {
        stamp: time_of(ns),
        frame_id: frame.to_owned(),
    }
}

/// Where a lockstep run's wall time went ([`RemotePolicy::timing`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LockstepTiming {
    /// from the participant's creation to the first command (discovery, matching, the first
    /// round trip)
    pub start_up: Duration,
    /// the periods commanded
    pub periods: u64,
    /// from the first command to the last (`periods − 1` round trips with the plant's steps)
    pub rest: Duration,
}

/// The executor's controller in the robot node: publishes the period's measurement, takes the
/// node's command, runs the inner loop.
pub struct RemotePolicy<'a> {
    robot: SimRobot,
    io: &'a SimIo,
    cmd: transport::Reader,
    /// the controller node's reports of its tracker's faults ([`crate::fault`])
    diagnostics: transport::Reader,
    /// the faults reported (stamp ns, fault), the latest [`REPORTS_KEPT`]
    reports: Vec<(i64, TrackerFault)>,
    /// the fault that ended the run (lockstep), with the period's time `t`, s
    fault: Option<(f64, TrackerFault)>,
    poll: Poll,
    events: Events,
    options: &'a SimOptions<'a>,
    start: Option<Instant>,
    latest: Option<(i64, Twist)>,
    received: Vec<(i64, Twist)>,
    dropped: Dropped,
    inbox: Vec<RawMessage>,
    buf: Vec<u8>,
    odom: Odometry,
    /// periods whose command came from the node (the rest were zero: none yet, or stale)
    pub commanded: u64,
    /// periods that asked the node for a command (under the path protocol, not the goal's
    /// period nor the settling ones)
    pub asked: u64,
    /// control steps taken (a tracker's period is every `every` of them)
    k: usize,
    /// when the first and the latest command of a lockstep run arrived
    answered: Option<(Instant, Instant)>,
    /// a tracker's command, held over its period
    held: Twist,
}

impl<'a> RemotePolicy<'a> {
    /// The policy of `robot` on `io` with its reader of `/cmd_vel` (the plan is sent now).
    pub fn new(
        robot: SimRobot,
        io: &'a SimIo,
        mut cmd: transport::Reader,
        options: &'a SimOptions<'a>,
    ) -> Result<Self, Ros2Error> {
        let mut diagnostics = io.transport.reader(
            crate::fault::TOPIC,
            DiagnosticArray::TYPE_NAME,
            Profile::Default,
        )?;
        let poll = transport::poll_readers([&mut cmd, &mut diagnostics])?;
        let mut buf = Vec::new();
        match &robot.outer {
            Outer::Law { trajectory, .. } => send(
                &io.plan,
                "/plan",
                &path_of(trajectory, robot.duration),
                &mut buf,
                options.notes,
            ),
            Outer::Tracker {
                path, goal, speed, ..
            } => {
                send(
                    &io.plan,
                    "/plan",
                    &polyline_of(path, *speed),
                    &mut buf,
                    options.notes,
                );
                send(
                    &io.exact_plan,
                    EXACT_PATH_TOPIC,
                    &TrackerPlan::exact_message(path, *goal),
                    &mut buf,
                    options.notes,
                );
            }
        }
        Ok(Self {
            robot,
            io,
            cmd,
            diagnostics,
            reports: Vec::with_capacity(REPORTS_KEPT),
            fault: None,
            poll,
            events: Events::with_capacity(4),
            options,
            start: None,
            latest: None,
            received: Vec::new(),
            dropped: Dropped::new(&["/cmd_vel", crate::fault::TOPIC]),
            inbox: Vec::new(),
            buf,
            odom: Odometry {
                header: header(0, ODOM_FRAME),
                child_frame_id: BASE_FRAME.to_owned(),
                pose: PoseWithCovariance::default(),
                twist: TwistWithCovariance::default(),
            },
            commanded: 0,
            asked: 0,
            k: 0,
            answered: None,
            held: Twist::default(),
        })
    }

    fn publish(&mut self, ns: i64, measured: &Measurement, exact: &Exact) {
        let notes = self.options.notes;
        send(
            &self.io.clock,
            "/clock",
            &Clock { clock: time_of(ns) },
            &mut self.buf,
            notes,
        );
        let p = measured.pose;
        self.odom.header.stamp = time_of(ns);
        self.odom.pose.pose = Pose {
            position: Point {
                x: p.x,
                y: p.y,
                z: 0.0,
            },
            orientation: Quaternion::from_yaw(p.phi),
        };
        self.odom.twist.twist.linear = Vector3 {
            x: measured.twist.v,
            y: 0.0,
            z: 0.0,
        };
        self.odom.twist.twist.angular = Vector3 {
            x: 0.0,
            y: 0.0,
            z: measured.twist.omega,
        };
        send(
            &self.io.exact,
            side_channel::TOPIC,
            &exact.to_message(),
            &mut self.buf,
            notes,
        );
        send(&self.io.odom, "/odom", &self.odom, &mut self.buf, notes);
    }

    /// Takes the commands waiting into `received` (stamp ns, command), in arrival order.
    fn take(&mut self) {
        let notes = self.options.notes;
        self.received.clear();
        // the commands first, then the reports: the controller node sends a report before
        // its command (and pauses between the two, crate::fault), the participant's event
        // loop takes their datagrams from the one socket in order, so a report is in its
        // reader before its command is in the command reader: taken after the command, it is
        // here with it (taken before, it could arrive between the two takes and miss its
        // command)
        if let Err(e) = transport::take_all(&mut self.cmd, "/cmd_vel", &mut self.inbox) {
            notes(&e.to_string());
        }
        for m in self.inbox.drain(..) {
            match decode_cdr::<TwistStamped>(&m.0) {
                Ok(c) => {
                    let (v, w) = (c.twist.linear.x, c.twist.angular.z);
                    if v.is_finite() && w.is_finite() {
                        let s = c.header.stamp.nanoseconds();
                        self.received.push((s, Twist::new(v, w)));
                    } else {
                        self.dropped.count(
                            "/cmd_vel",
                            "a command that is not finite".to_owned(),
                            notes,
                        );
                    }
                }
                Err(e) => self.dropped.count("/cmd_vel", e.to_string(), notes),
            }
        }
        if let Err(e) =
            transport::take_all(&mut self.diagnostics, crate::fault::TOPIC, &mut self.inbox)
        {
            notes(&e.to_string());
        }
        for m in self.inbox.drain(..) {
            match decode_cdr::<DiagnosticArray>(&m.0)
                .map_err(|e| e.to_string())
                .and_then(|a| crate::fault::parse(&a))
            {
                Ok(Some(r)) => {
                    if self.reports.len() == REPORTS_KEPT {
                        self.reports.remove(0);
                    }
                    self.reports.push(r);
                }
                Ok(None) => {} // someone else's diagnostics
                Err(e) => self.dropped.count(crate::fault::TOPIC, e, notes),
            }
        }
        self.dropped.report(Instant::now(), notes);
    }

    fn wait(&mut self, d: Duration) {
        let _ = self.poll.poll(&mut self.events, Some(d));
    }

    /// Where the wall time of a lockstep run went: from the participant's creation to the
    /// first command, and from the first command to the last (`None` before the first).
    pub fn timing(&self) -> Option<LockstepTiming> {
        self.answered.map(|(first, last)| LockstepTiming {
            start_up: first.duration_since(self.io.created),
            periods: self.commanded,
            rest: last.duration_since(first),
        })
    }

    /// Lockstep: the command stamped `ns`, waiting for it (sending the period's messages again
    /// meanwhile: every [`RESEND_FIRST`] until the run's first command has arrived, as the
    /// controller's readers are matched; after that at doubling intervals), with the fault the
    /// controller reported for it if any; zero once the stop flag is set.
    fn command_for(
        &mut self,
        ns: i64,
        measured: &Measurement,
        exact: &Exact,
    ) -> (Twist, Option<TrackerFault>) {
        let t0 = Instant::now();
        let mut resend_after = RESEND_FIRST;
        let mut resent = t0;
        let mut said = t0;
        loop {
            self.take();
            if let Some(&(_, twist)) = self.received.iter().rev().find(|(s, _)| *s == ns) {
                self.commanded += 1;
                let now = Instant::now();
                self.answered = Some(self.answered.map_or((now, now), |(f, _)| (f, now)));
                let fault = self.reports.iter().rev().find(|(s, _)| *s == ns);
                return (twist, fault.map(|(_, f)| *f));
            }
            if self.options.stop.load(Ordering::SeqCst) {
                return (Twist::default(), None);
            }
            let now = Instant::now();
            if now.duration_since(resent) >= resend_after {
                resent = now;
                if self.answered.is_some() {
                    resend_after = (resend_after * 2).min(RESEND_EVERY);
                }
                self.publish(ns, measured, exact);
            }
            if now.duration_since(said) >= REPORT_EVERY {
                said = now;
                (self.options.notes)(&format!(
                    "sim-node: waiting {:.0} s for the /cmd_vel stamped t = {} s (is a \
                     controller node running?)",
                    now.duration_since(t0).as_secs_f64(),
                    exact.t
                ));
            }
            let next_resend = (resent + resend_after).saturating_duration_since(now);
            self.wait(next_resend.min(transport::IDLE_POLL));
        }
    }

    /// Real time: waits until `t` of the wall clock after the start; the latest command if it
    /// is fresh, else zero.
    fn command_at(&mut self, t: f64, ns: i64) -> Twist {
        self.pace(t, ns);
        let timeout = stamp_ns(self.options.cmd_vel_timeout);
        match self.latest {
            Some((s, twist)) if ns.saturating_sub(s) <= timeout && s <= ns => {
                self.commanded += 1;
                twist
            }
            _ => Twist::default(),
        }
    }

    /// Real time: waits until `t` of the wall clock after the start (or the stop flag),
    /// keeping the newest command stamped at or before `ns`.
    fn pace(&mut self, t: f64, ns: i64) {
        let start = *self.start.get_or_insert_with(Instant::now);
        let due = start + Duration::from_secs_f64(t.max(0.0));
        loop {
            self.take();
            // the newest command for this period or an earlier one (a wall-clock node's
            // commands, stamped in wall time, are never for a simulated period)
            for &(s, twist) in &self.received {
                if s <= ns && self.latest.is_none_or(|(l, _)| s >= l) {
                    self.latest = Some((s, twist));
                }
            }
            let now = Instant::now();
            if now >= due || self.options.stop.load(Ordering::SeqCst) {
                break;
            }
            self.wait((due - now).min(transport::IDLE_POLL));
        }
    }
}

impl RemotePolicy<'_> {
    /// The period `t`'s messages, and the node's command for it (waited for in lockstep);
    /// with `ask = false` (a period that takes no command: at the goal, settling) only the
    /// messages. In lockstep the command comes with the fault the node reported for it, if any.
    fn exchange(
        &mut self,
        t: f64,
        measured: &Measurement,
        reference: Reference,
        ask: bool,
    ) -> Option<(Twist, Option<TrackerFault>)> {
        let ns = stamp_ns(t);
        let exact = Exact {
            t,
            phi: measured.pose.phi,
            reference,
        };
        self.publish(ns, measured, &exact);
        if !ask {
            // in real time the period still takes its wall-clock time
            if !self.options.lockstep {
                self.pace(t, ns);
            }
            return None;
        }
        self.asked += 1;
        Some(if self.options.lockstep {
            self.command_for(ns, measured, &exact)
        } else {
            (self.command_at(t, ns), None)
        })
    }

    /// The time-indexed reference of a tracker's path at `t` (the telemetry's, and the exact
    /// values'), or the trajectory's.
    fn reference_at(&self, t: f64) -> Reference {
        match &self.robot.outer {
            Outer::Law { trajectory, .. } => trajectory.sample(t),
            Outer::Tracker { path, speed, .. } => {
                trajectory_reference(&path.reference_at(t, *speed))
            }
        }
    }
}

impl ControlPolicy for RemotePolicy<'_> {
    fn update(&mut self, t: f64, measured: &Measurement) -> Command {
        self.update_sensed(t, measured, None, &measured.pose)
    }

    fn update_with_heading(
        &mut self,
        t: f64,
        measured: &Measurement,
        sin_cos_phi: Option<(f64, f64)>,
    ) -> Command {
        self.update_sensed(t, measured, sin_cos_phi, &measured.pose)
    }

    /// A tracker under the path protocol asks the node for a command only at the instants
    /// of its tracking phase ([`ProtocolRun::instant`], on the true pose, as the in-process
    /// policy does); at the goal's instant and the settling ones the robot publishes the
    /// period's messages all the same and holds `(0, 0)`.
    fn update_sensed(
        &mut self,
        t: f64,
        measured: &Measurement,
        sin_cos_phi: Option<(f64, f64)>,
        truth: &Pose2,
    ) -> Command {
        if let Some(p) = self.robot.protocol.as_mut() {
            p.see(t, truth);
        }
        let (reference, due, tracking) = match &self.robot.outer {
            Outer::Law { trajectory, point } => (trajectory.sample(t), true, *point),
            Outer::Tracker {
                path, speed, every, ..
            } => (
                trajectory_reference(&path.reference_at(t, *speed)),
                self.k.is_multiple_of(*every),
                TrackingPoint::AxleMidpoint,
            ),
        };
        let j = self.k / self.every();
        self.k += 1;
        if due {
            let instant = match (self.robot.protocol.as_mut(), &self.robot.outer) {
                (Some(p), Outer::Tracker { path, .. }) => p.instant(path, t, j),
                _ => Action::Track,
            };
            let ask = instant == Action::Track;
            match self.exchange(t, measured, reference, ask) {
                // as the in-process tracker's fault: the command held from before, zero
                // torque, and the run ends failed after this sample
                Some((_, Some(f))) => self.fault = Some((t, f)),
                Some((u, None)) => {
                    self.held = u;
                    if let (Some(p), Outer::Tracker { path, .. }) =
                        (self.robot.protocol.as_mut(), &self.robot.outer)
                    {
                        p.tracked(path, u);
                    }
                }
                None if instant == Action::Stop => self.held = Twist::default(),
                None => {}
            }
        }
        let commanded = self.held;
        let error = match &self.robot.outer {
            Outer::Law { point, .. } => {
                let sc = sin_cos_phi.unwrap_or_else(|| libm::sincos(measured.pose.phi));
                let tracked = point.from_p0_with(&measured.pose, sc);
                TrackingError::of_with(&tracked, sc, &reference)
            }
            // the in-process tracker's: the error of P0 to the time-indexed reference
            Outer::Tracker { .. } => TrackingError::of(&measured.pose, &reference),
        };
        // the full robot's inner loop (a lagged robot is not run by the executor: zero
        // torques there, never reached)
        let Some(inner_loop) = self.robot.inner.as_mut() else {
            return WheelTorques::default().into();
        };
        let inner = inner_loop.step(&commanded, &measured.twist);
        Command {
            torques: if self.fault.is_some() {
                WheelTorques::default()
            } else {
                inner.torques
            },
            telemetry: Some(Telemetry {
                reference,
                tracking,
                control: Some(ControlOutput {
                    error,
                    reference: commanded,
                    inner,
                }),
            }),
        }
    }

    fn finished(&self) -> bool {
        self.robot
            .protocol
            .as_ref()
            .is_some_and(ProtocolRun::finished)
    }

    /// The path protocol's metrics, with the time of the fault the node reported in lockstep
    /// (the run ends failed there, as in process).
    fn path_metrics(&self) -> Option<PathMetrics> {
        Some(
            self.robot
                .protocol
                .as_ref()?
                .metrics(self.fault.map(|(t, _)| t)),
        )
    }

    fn reset(&mut self) {
        if let Some(l) = self.robot.inner.as_mut() {
            l.reset();
        }
        if let Some(p) = self.robot.protocol.as_mut() {
            p.reset();
        }
        self.latest = None;
        self.k = 0;
        self.held = Twist::default();
        self.reports.clear();
        self.fault = None;
    }

    fn fault(&self) -> Option<(f64, TrackerFault)> {
        self.fault
    }
}

impl RemotePolicy<'_> {
    /// The tracker's period in control steps (1 for the paper's law every step).
    fn every(&self) -> usize {
        match &self.robot.outer {
            Outer::Law { .. } => 1,
            Outer::Tracker { every, .. } => *every,
        }
    }
}

/// The lagged unicycle as the robot node: a [`RemoteDriver`] of its
/// [`fractrack_sim::tracking::PathRun`] (`PathRun::run_remote`). Each period it publishes
/// `/clock`, `/odom` (the true pose and the measured twist `(v_m, ω_m)`, which the in-process
/// tracker sees), the exact values and `/tf`, and takes the node's command, the plant's `(v,
/// ω)` for the period; at the goal and while it settles it publishes the same and takes none.
/// It has no wheels: no `/joint_states`.
pub struct LaggedRobot<'a> {
    policy: RemotePolicy<'a>,
    broadcaster: Broadcaster<'a>,
}

impl<'a> LaggedRobot<'a> {
    /// The robot of `policy` (built from [`SimRobot::of_lagged`]), its `/tf` through
    /// `broadcaster`.
    pub fn new(policy: RemotePolicy<'a>, broadcaster: Broadcaster<'a>) -> Self {
        Self {
            policy,
            broadcaster,
        }
    }

    /// The policy (its counts of periods asked and commanded).
    pub fn policy(&self) -> &RemotePolicy<'a> {
        &self.policy
    }

    fn period(&mut self, t: f64, state: &LaggedState, ask: bool) -> Option<Twist> {
        let measured = Measurement {
            pose: state.pose,
            twist: state.measured,
        };
        let reference = self.policy.reference_at(t);
        self.broadcaster.pose(t, &state.pose);
        // a fault the node reports comes with its zero command, which the plant takes (the
        // lagged run has no failed end from outside: docs/interop.md §3.1)
        self.policy
            .exchange(t, &measured, reference, ask)
            .map(|(u, _)| u)
    }
}

impl RemoteDriver for LaggedRobot<'_> {
    fn command(&mut self, t: f64, state: &LaggedState) -> Option<Twist> {
        let u = self.period(t, state, true);
        if self.policy.options.stop.load(Ordering::SeqCst) {
            return None;
        }
        u
    }

    fn observe(&mut self, t: f64, state: &LaggedState) {
        let _ = self.period(t, state, false);
    }
}

/// Publishes `/tf` (`odom` → `base_link`, the measured pose) and `/joint_states` (the wheels'
/// spin angles, speeds and commanded torques) of every sample it is handed, while someone
/// subscribes them.
///
/// Both topics are volatile: a reader gets the samples written after it is matched, none
/// before. So a sample written while discovery knows no reader of the topic reaches no one,
/// and the broadcaster does not write it: it looks whether a remote reader exists at most
/// every [`LISTENERS_REFRESH`] of wall time (discovery records a reader before the writer is
/// matched with it). In a lockstep run with only the controller node, which reads neither, the
/// robot then writes three messages a period instead of two more for every plant step (at a
/// tracker's 20 Hz over a 1 ms plant: 100 more), each a wake-up of the DDS event loop.
pub struct Broadcaster<'a> {
    io: &'a SimIo,
    notes: Notes<'a>,
    buf: Vec<u8>,
    joints: JointState,
    tf: TfMessage,
    /// whether `/tf` and `/joint_states` have a reader, as of the instant
    listeners: Option<(Instant, bool, bool)>,
}

impl<'a> Broadcaster<'a> {
    /// The broadcaster of `io`'s `/tf` and `/joint_states`.
    pub fn new(io: &'a SimIo, notes: Notes<'a>) -> Self {
        Self {
            io,
            notes,
            buf: Vec::new(),
            joints: JointState {
                header: header(0, ""),
                name: JOINTS.iter().map(|s| (*s).to_owned()).collect(),
                position: vec![0.0; 2],
                velocity: vec![0.0; 2],
                effort: vec![0.0; 2],
            },
            tf: TfMessage {
                transforms: vec![TransformStamped {
                    header: header(0, ODOM_FRAME),
                    child_frame_id: BASE_FRAME.to_owned(),
                    transform: Transform::default(),
                }],
            },
            listeners: None,
        }
    }

    /// Whether `/tf` and `/joint_states` have a reader now (looked up again after
    /// [`LISTENERS_REFRESH`]).
    fn listened(&mut self) -> (bool, bool) {
        let now = Instant::now();
        match self.listeners {
            Some((at, tf, joints)) if now.duration_since(at) < LISTENERS_REFRESH => (tf, joints),
            _ => {
                let t = &self.io.transport;
                let (tf, joints) = (
                    t.has_remote_reader("/tf"),
                    t.has_remote_reader("/joint_states"),
                );
                self.listeners = Some((now, tf, joints));
                (tf, joints)
            }
        }
    }
}

impl Observer for Broadcaster<'_> {
    /// The spin angle is the plant's own (unwrapped, 0 at `t = 0`), as the MCAP writer's
    /// `/joint_states` has it; the message's arrays are overwritten in place.
    fn observe(&mut self, sample: &Sample) -> Result<(), SimError> {
        let (_, joints) = self.listened();
        if joints {
            self.joint_states(sample, stamp_ns(sample.t));
        }
        self.pose(sample.t, &sample.measured.pose);
        Ok(())
    }
}

impl Broadcaster<'_> {
    /// Publishes `/tf` of the pose `p` (m, m, rad) at `t` (s), while someone subscribes it.
    pub fn pose(&mut self, t: f64, p: &Pose2) {
        let (tf, _) = self.listened();
        if !tf {
            return;
        }
        let ns = stamp_ns(t);
        for tr in &mut self.tf.transforms {
            tr.header.stamp = time_of(ns);
            tr.transform = Transform {
                translation: Vector3 {
                    x: p.x,
                    y: p.y,
                    z: 0.0,
                },
                rotation: Quaternion::from_yaw(p.phi),
            };
        }
        send(&self.io.tf, "/tf", &self.tf, &mut self.buf, self.notes);
    }

    fn joint_states(&mut self, sample: &Sample, ns: i64) {
        // left, right (JOINTS); the plant's arrays are (right, left)
        let [ar, al] = sample.outputs.wheel_angles;
        let [wr, wl] = sample.outputs.wheel_speeds;
        self.joints.header.stamp = time_of(ns);
        self.joints.position.clear();
        self.joints.position.extend([al, ar]);
        self.joints.velocity.clear();
        self.joints.velocity.extend([wl, wr]);
        self.joints.effort.clear();
        self.joints
            .effort
            .extend([sample.torques.left, sample.torques.right]);
        send(
            &self.io.joints,
            "/joint_states",
            &self.joints,
            &mut self.buf,
            self.notes,
        );
    }
}
