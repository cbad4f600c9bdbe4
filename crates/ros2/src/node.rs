//! `fractrack node`: the outer law as a ROS 2 node.
//!
//! Subscribes `/odom` (`nav_msgs/msg/Odometry`), `/plan` (`nav_msgs/msg/Path`, transient
//! local), `/clock` (`rosgraph_msgs/msg/Clock`) and [`crate::side_channel::TOPIC`];
//! publishes `/cmd_vel` (`geometry_msgs/msg/TwistStamped`, frame `base_link`).
//!
//! # Time
//!
//! Until a `/clock` arrives the node runs on the wall clock: every control period it sends
//! the command for the latest `/odom` and the plan's reference at the current ROS time
//! (stamped with it). Once a `/clock` arrives (`use_sim_time`) it follows the simulated
//! clock: it answers each new `/odom` at once, with the command stamped as the `/odom` is
//! (so a lockstep simulator knows which period it is for); a repeated `/odom` (a simulator
//! sending again to a late joiner) gets the same command again, never a second step of the
//! limiter. When the simulator also publishes the exact values of
//! [`crate::side_channel`], the node waits for the ones stamped as the `/odom` and uses
//! their heading and reference: it then computes exactly what the in-process run computes.
//! A `/clock` that starts over (another participant's at or before the clock followed, or
//! the same one's more than `cmd_vel_timeout` back) is a new simulated run: the node forgets
//! the previous run and the plans its participant sent ([`Core::clock_from`]) and serves the
//! new one as a fresh node would.
//!
//! # A tracker
//!
//! With a `[tracker]` ([`crate::config`]) the node runs that tracker ([`TrackerLaw`]) on the
//! path of `/plan` (a `nav_msgs/msg/Path`, Nav2's: the poses' positions and headings, the goal
//! its last pose, the time-indexed trackers' `t = 0` at its header's stamp), every
//! `tracker.period`, the limits at that period. In lockstep with fractrack's simulated robot
//! it takes the path and the goal from [`crate::plan::EXACT_PATH_TOPIC`] and `t_k` from the
//! exact values, so that it computes the in-process tracker's commands bit for bit. A
//! tracker's fault (`TrackerFault`) gives a zero command (the tracker back at rest), reported
//! [`crate::fault::REPORT_LEAD`] before it on `/diagnostics` with its time and status
//! ([`crate::fault`]: the words of the in-process run's failure) and said on stderr (the
//! first at once, then the count every 10 s while it grows); the node keeps running. fractrack's simulated robot in lockstep
//! takes the report and ends the run failed, as the in-process run ends.
//!
//! Publishes `/diagnostics` (`diagnostic_msgs/msg/DiagnosticArray`) for those reports only.
//!
//! # Robustness
//!
//! - `/odom` older than `cmd_vel_timeout` (by the clock the node follows), or none yet, or no
//!   reference yet: a zero command every period (and the limiter back at rest).
//! - A peer that disappears: the node keeps running and says so ([`Liveness`]).
//! - A message that does not decode, or does not make sense (an untimed path, an array
//!   without the labels): counted and dropped ([`Dropped`]), never a crash.
//! - The stop flag (SIGINT, SIGTERM): the loop ends and [`run`] returns.

use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use fractrack_control::{Pose2, Twist};
use fractrack_ros2msg::diagnostic_msgs::DiagnosticArray;
use fractrack_ros2msg::geometry_msgs::{self, TwistStamped, Vector3};
use fractrack_ros2msg::nav_msgs::{Odometry, Path};
use fractrack_ros2msg::rosgraph_msgs::Clock;
use fractrack_ros2msg::std_msgs::{Float64MultiArray, Header};
use fractrack_ros2msg::{Message, decode_cdr, encode_cdr_into};
use rustdds::mio1::Events;

use crate::config::{LawSpec, NodeConfig};
use crate::error::Ros2Error;
use crate::health::{Dropped, Liveness, Notes};
use crate::outer::{Lyapunov, NoCommand, NodeLaw, TrackerLaw};
use crate::plan::{EXACT_PATH_TOPIC, TimedPath, TrackerPlan, time_of, unwrap_near, yaw_of};
use crate::side_channel::{self, Exact};
use crate::transport::{self, Network, Profile, RawMessage, Sender, Transport};
use fractrack_trackers::TrackerFault;

/// The body frame the commands are in.
pub const BASE_FRAME: &str = "base_link";

/// How many exact-value messages the node keeps waiting for their `/odom`.
const EXACT_KEPT: usize = 16;

/// One `/odom`, as the node uses it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OdomIn {
    /// its stamp, ns
    pub stamp_ns: i64,
    /// position of P0, m
    pub x: f64,
    /// position of P0, m
    pub y: f64,
    /// the heading of the quaternion, rad in (−π, π]
    pub yaw: f64,
    /// body forward speed, m/s
    pub v: f64,
    /// yaw rate, rad/s
    pub omega: f64,
}

impl OdomIn {
    /// The values of a message.
    pub fn of(m: &Odometry) -> Result<Self, String> {
        let p = &m.pose.pose;
        let o = Self {
            stamp_ns: m.header.stamp.nanoseconds(),
            x: p.position.x,
            y: p.position.y,
            yaw: yaw_of(&p.orientation),
            v: m.twist.twist.linear.x,
            omega: m.twist.twist.angular.z,
        };
        if [o.x, o.y, o.yaw, o.v, o.omega]
            .iter()
            .all(|v| v.is_finite())
        {
            Ok(o)
        } else {
            Err("a pose or twist value is not finite".to_owned())
        }
    }
}

/// The node's decisions, apart from any I/O: what to send, and when.
pub struct Core {
    law: NodeLaw,
    period_ns: i64,
    timeout_ns: i64,
    period: Duration,
    timeout: Duration,
    odom: Option<(OdomIn, Instant)>,
    odom_repeated: bool,
    phi: Option<f64>,
    exact: VecDeque<Exact>,
    exact_seen: bool,
    plan: Option<(Sender, TimedPath)>,
    /// the latest tracker plans that arrived, exact (the side channel's) and from `/plan`,
    /// with their senders: what a new run keeps of them ([`Core::restart`])
    tracker_plans: [Option<(Sender, TrackerPlan)>; 2],
    clock_ns: Option<i64>,
    /// the participant whose `/clock` the node follows
    clock_from: Option<Sender>,
    first_clock_ns: Option<i64>,
    last: Option<Decision>,
    /// the fault of the command being decided, if its tracker step failed
    pending_fault: Option<(f64, TrackerFault)>,
    next_zero_ns: i64,
    next_tick: Option<Instant>,
    /// commands sent, and zero commands among them
    pub sent: (u64, u64),
    /// the tracker's faults (each answered with zero), and the last one with its time `t`
    pub faults: (u64, Option<(f64, TrackerFault)>),
}

/// What [`Core::next`] decided: a command stamped `stamp_ns`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decision {
    /// the stamp, ns
    pub stamp_ns: i64,
    /// the command
    pub twist: Twist,
    /// the tracker's fault this zero command answers, with its time `t` (s): reported on
    /// [`crate::fault::TOPIC`] [`crate::fault::REPORT_LEAD`] before the command
    pub fault: Option<(f64, TrackerFault)>,
}

impl Core {
    /// The node's logic for `config`.
    pub fn new(config: &NodeConfig) -> Result<Self, Ros2Error> {
        let law = match &config.law {
            LawSpec::Lyapunov {
                gains,
                tracking_point,
            } => NodeLaw::new(
                Box::new(Lyapunov::new(*gains, *tracking_point)?),
                config.limits,
                config.control_period,
            )?,
            LawSpec::Tracker { tracker } => NodeLaw::tracker(
                TrackerLaw::new(tracker.clone()),
                config.limits,
                config.control_period,
            )?,
        };
        Ok(Self {
            law,
            period_ns: crate::plan::stamp_ns(config.control_period).max(1),
            timeout_ns: crate::plan::stamp_ns(config.cmd_vel_timeout),
            period: Duration::from_secs_f64(config.control_period),
            timeout: Duration::from_secs_f64(config.cmd_vel_timeout),
            odom: None,
            odom_repeated: false,
            phi: None,
            exact: VecDeque::with_capacity(EXACT_KEPT),
            exact_seen: false,
            plan: None,
            tracker_plans: [None, None],
            clock_ns: None,
            clock_from: None,
            first_clock_ns: None,
            last: None,
            pending_fault: None,
            next_zero_ns: i64::MIN,
            next_tick: None,
            sent: (0, 0),
            faults: (0, None),
        })
    }

    /// The outer law's name.
    pub fn law_name(&self) -> &'static str {
        self.law.name()
    }

    /// Whether the node follows a `/clock`.
    pub fn sim_time(&self) -> bool {
        self.clock_ns.is_some()
    }

    /// An `/odom` arrived at `now`.
    pub fn odom(&mut self, o: OdomIn, now: Instant) {
        if let Some((prev, _)) = &self.odom
            && prev.stamp_ns == o.stamp_ns
        {
            self.odom_repeated = true;
        }
        self.odom = Some((o, now));
    }

    /// Exact values arrived.
    pub fn exact(&mut self, e: Exact) {
        self.exact_seen = true;
        if self.exact.len() == EXACT_KEPT {
            self.exact.pop_front();
        }
        self.exact.push_back(e);
    }

    /// Whether the law is a tracker (it takes a [`TrackerPlan`], not a [`TimedPath`]).
    pub fn is_tracker(&self) -> bool {
        self.law.is_tracker()
    }

    /// A tracker's plan arrived; whether it is followed from now on.
    pub fn tracker_plan(&mut self, from: Sender, p: TrackerPlan) -> bool {
        self.tracker_plans[usize::from(p.exact)] = Some((from, p.clone()));
        self.law.set_plan(p)
    }

    /// A timed plan arrived (the Lyapunov law's) from `from`; whether it differs from the one
    /// followed.
    pub fn plan(&mut self, from: Sender, p: TimedPath) -> bool {
        let new = self.plan.as_ref().map(|(_, q)| q) != Some(&p);
        self.plan = Some((from, p));
        new
    }

    /// A `/clock` from `from` arrived; whether it starts a new simulated run, which the node
    /// then serves as a node started afresh would. A new run is a clock
    /// from another participant at or before the one followed (a simulator started again:
    /// its clock starts over), or one from the same participant more than `cmd_vel_timeout`
    /// back (a recording played again from its start), as ROS 2 nodes take a jump back in
    /// time. A clock a little back from the same participant (a datagram overtaken by a
    /// later one) is not: the node keeps the latest.
    pub fn clock_from(&mut self, from: Sender, ns: i64) -> bool {
        let Some(c) = self.clock_ns else {
            // from the wall clock to the simulated one: the commands sent so far were stamped
            // with wall time, none answers a simulated /odom
            self.last = None;
            self.next_zero_ns = i64::MIN;
            self.law.stopped();
            self.clock_ns = Some(ns);
            self.clock_from = Some(from);
            return false;
        };
        let followed = self.clock_from.unwrap_or(from);
        let new_run = if followed == from {
            c.saturating_sub(ns) > self.timeout_ns
        } else {
            ns <= c
        };
        if new_run {
            self.restart(followed);
            self.clock_ns = Some(ns);
        } else {
            self.clock_ns = Some(c.max(ns));
        }
        self.clock_from = Some(from);
        new_run
    }

    /// [`Core::clock_from`] from one participant.
    #[cfg(test)]
    fn clock(&mut self, ns: i64) -> bool {
        self.clock_from(Sender::default(), ns)
    }

    /// Forgets the previous simulated run, whose clock came from `previous`: its `/odom`,
    /// heading, exact values and last command, and the plans `previous` sent; the law back at
    /// rest. Plans from any other participant are kept (the new run's latched plans can
    /// arrive before its first `/clock`), and the tracker follows the best of them (an exact
    /// path over a `/plan`), or none until one arrives.
    fn restart(&mut self, previous: Sender) {
        self.odom = None;
        self.odom_repeated = false;
        self.phi = None;
        self.exact.clear();
        self.exact_seen = false;
        self.first_clock_ns = None;
        self.last = None;
        self.pending_fault = None;
        self.next_zero_ns = i64::MIN;
        self.law.stopped();
        if self.plan.as_ref().is_some_and(|(f, _)| *f == previous) {
            self.plan = None;
        }
        for slot in &mut self.tracker_plans {
            if slot.as_ref().is_some_and(|(f, _)| *f == previous) {
                *slot = None;
            }
        }
        self.law.clear_plan();
        for (_, p) in self.tracker_plans.iter().flatten() {
            self.law.set_plan(p.clone());
        }
    }

    /// The heading of `o`, unwrapped against the last one (the quaternion's yaw).
    fn heading(&mut self, o: &OdomIn) -> f64 {
        let phi = match self.phi {
            None => o.yaw,
            Some(p) => unwrap_near(o.yaw, p),
        };
        self.phi = Some(phi);
        phi
    }

    /// The command for `o` with the heading `phi` at `at_ns` (the clock the node follows),
    /// with the period's exact values if any: the reference law's on the exact reference or
    /// the plan's at `at_ns`; a tracker's at the exact `t_k` or `at_ns` since its plan's
    /// stamp. Zero without a reference or a path, or on a tracker's fault (counted).
    fn command(&mut self, o: &OdomIn, phi: f64, at_ns: i64, exact: Option<&Exact>) -> Twist {
        let pose = Pose2::new(o.x, o.y, phi);
        let twist = Twist::new(o.v, o.omega);
        if self.law.is_tracker() {
            let t0_ns = self
                .law
                .tracker_law()
                .and_then(|l| l.plan())
                .map_or(0, |p| p.t0_ns);
            let t = exact.map_or_else(|| at_ns.saturating_sub(t0_ns) as f64 * 1e-9, |e| e.t);
            return match self.law.step_tracker(t, &pose, &twist) {
                Ok(u) => u,
                Err(NoCommand::NoInput) => self.zero(),
                Err(NoCommand::Fault(f)) => {
                    self.faults.0 += 1;
                    self.faults.1 = Some((t, f));
                    self.pending_fault = Some((t, f));
                    self.zero()
                }
            };
        }
        let reference = match exact {
            Some(e) => Some(e.reference),
            None => self.plan.as_ref().map(|(_, p)| p.sample_ns(at_ns)),
        };
        match reference {
            None => self.zero(),
            Some(r) => self.law.step(&pose, libm::sincos(phi), &twist, &r),
        }
    }

    fn zero(&mut self) -> Twist {
        self.law.stopped();
        Twist::default()
    }

    fn decided(&mut self, stamp_ns: i64, twist: Twist) -> Option<Decision> {
        let d = Decision {
            stamp_ns,
            twist,
            fault: self.pending_fault.take(),
        };
        self.last = Some(d);
        self.sent.0 += 1;
        if twist == Twist::default() {
            self.sent.1 += 1;
        }
        Some(d)
    }

    /// The next command to send, if one is due at `now` (wall clock) and `wall_ns` (ROS time,
    /// ns since the epoch); `None` when nothing is due.
    pub fn next(&mut self, now: Instant, wall_ns: i64) -> Option<Decision> {
        match self.clock_ns {
            Some(clock) => self.next_sim(clock),
            None => self.next_wall(now, wall_ns),
        }
    }

    fn next_sim(&mut self, clock: i64) -> Option<Decision> {
        let odom = self.odom.map(|(o, _)| o);
        if let Some(o) = odom {
            let fresh = clock.saturating_sub(o.stamp_ns) <= self.timeout_ns;
            match self.last {
                // the same answer again, a fault's report with it
                Some(d) if d.stamp_ns == o.stamp_ns && self.odom_repeated => {
                    self.odom_repeated = false;
                    return Some(d);
                }
                Some(d) if d.stamp_ns >= o.stamp_ns => {}
                _ if fresh => {
                    let exact = self
                        .exact
                        .iter()
                        .find(|e| crate::plan::stamp_ns(e.t) == o.stamp_ns)
                        .copied();
                    if self.exact_seen && exact.is_none() {
                        return None; // its exact values are on their way
                    }
                    if self.exact_seen
                        && self.law.is_tracker()
                        && !self
                            .law
                            .tracker_law()
                            .and_then(|l| l.plan())
                            .is_some_and(|p| p.exact)
                    {
                        return None; // the exact path is on its way
                    }
                    self.odom_repeated = false;
                    let twist = match exact {
                        Some(e) => {
                            self.phi = Some(e.phi);
                            self.command(&o, e.phi, o.stamp_ns, Some(&e))
                        }
                        None => {
                            let phi = self.heading(&o);
                            self.command(&o, phi, o.stamp_ns, None)
                        }
                    };
                    self.next_zero_ns = clock.saturating_add(self.period_ns);
                    return self.decided(o.stamp_ns, twist);
                }
                _ => {}
            }
            if fresh {
                return None;
            }
        }
        // no /odom, or a stale one: zero commands every period of the clock, once the clock
        // is `cmd_vel_timeout` past the odometry's stamp or, without one, past the first
        // clock (a lockstep simulator's clock waits for the first answer: no zero for it)
        let since = odom.map_or(*self.first_clock_ns.get_or_insert(clock), |o| o.stamp_ns);
        if clock.saturating_sub(since) > self.timeout_ns && clock >= self.next_zero_ns {
            self.next_zero_ns = clock.saturating_add(self.period_ns);
            let z = self.zero();
            self.sent.0 += 1;
            self.sent.1 += 1;
            return Some(Decision {
                stamp_ns: clock,
                twist: z,
                fault: None,
            });
        }
        None
    }

    fn next_wall(&mut self, now: Instant, wall_ns: i64) -> Option<Decision> {
        let tick = *self.next_tick.get_or_insert(now);
        if now < tick {
            return None;
        }
        // the next tick a period on; after a stall, a period from now (no burst)
        let next = tick + self.period;
        self.next_tick = Some(if next <= now { now + self.period } else { next });
        let twist = match self.odom {
            Some((o, at)) if now.duration_since(at) <= self.timeout => {
                let phi = self.heading(&o);
                self.command(&o, phi, wall_ns, None)
            }
            _ => self.zero(),
        };
        self.decided(wall_ns, twist)
    }

    /// How long the loop may wait for input at `now` before [`Core::next`] is due again.
    pub fn wait(&self, now: Instant) -> Duration {
        match (self.clock_ns, self.next_tick) {
            (None, Some(t)) => t.saturating_duration_since(now).min(transport::IDLE_POLL),
            (None, None) => Duration::ZERO,
            (Some(_), _) => transport::IDLE_POLL,
        }
    }

    /// The wall-clock timeout of `/odom`.
    pub fn timeout(&self) -> Duration {
        self.timeout
    }
}

/// The nanoseconds of ROS time now (the wall clock since the Unix epoch).
pub fn wall_ns() -> i64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| i64::try_from(d.as_nanos()).unwrap_or(i64::MAX))
}

/// How the node runs.
pub struct NodeOptions<'a> {
    /// the DDS domain (`ROS_DOMAIN_ID`)
    pub domain: u16,
    /// the interfaces
    pub network: Network,
    /// set by SIGINT or SIGTERM: the node stops
    pub stop: &'a AtomicBool,
    /// where the node's notes go
    pub notes: Notes<'a>,
}

/// The most answers to `/odom` whose latency a node keeps (the first ones).
const MAX_LATENCIES: usize = 1 << 20;

/// The time from an `/odom` taken to its `/cmd_vel` written, µs, over a node's life.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Latency {
    /// the median, µs
    pub median: f64,
    /// the 10th percentile, µs
    pub p10: f64,
    /// the 90th percentile, µs
    pub p90: f64,
    /// how many answers
    pub count: usize,
}

/// What a node did.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeSummary {
    /// `/odom` taken → `/cmd_vel` written, for the `/odom`s answered at once (simulated
    /// time), if any
    pub latency_us: Option<Latency>,
    /// commands sent
    pub commands: u64,
    /// zero commands among them
    pub zero_commands: u64,
    /// malformed messages dropped, per topic
    pub dropped: Vec<(&'static str, u64)>,
    /// the tracker's faults, each answered with a zero command
    pub faults: u64,
}

/// The topics the node reads.
const ODOM: &str = "/odom";
const PLAN: &str = "/plan";
const CLOCK: &str = "/clock";
const CMD_VEL: &str = "/cmd_vel";

/// Runs the controller node until `options.stop` is set.
pub fn run(config: &NodeConfig, options: &NodeOptions) -> Result<NodeSummary, Ros2Error> {
    let notes = options.notes;
    let mut core = Core::new(config)?;
    let t = Transport::new(options.domain, options.network)?;
    let mut odom_r = t.reader(ODOM, Odometry::TYPE_NAME, Profile::Default)?;
    let mut plan_r = t.reader(PLAN, Path::TYPE_NAME, Profile::Latched)?;
    let mut clock_r = t.reader(CLOCK, Clock::TYPE_NAME, Profile::Clock)?;
    let mut exact_r = t.reader(
        side_channel::TOPIC,
        Float64MultiArray::TYPE_NAME,
        Profile::Default,
    )?;
    let mut exact_plan_r = t.reader(
        EXACT_PATH_TOPIC,
        Float64MultiArray::TYPE_NAME,
        Profile::Latched,
    )?;
    let cmd_w = t.writer(CMD_VEL, TwistStamped::TYPE_NAME, Profile::Default)?;
    let diag_w = t.writer(
        crate::fault::TOPIC,
        DiagnosticArray::TYPE_NAME,
        Profile::Default,
    )?;
    let writers = Writers {
        cmd: &cmd_w,
        diagnostics: &diag_w,
    };
    let mut poll = transport::poll_readers([
        &mut odom_r,
        &mut plan_r,
        &mut clock_r,
        &mut exact_r,
        &mut exact_plan_r,
    ])?;
    notes(&format!(
        "node: the {} law, control period {} s, cmd_vel_timeout {} s, limits {:?}; domain {}, {}",
        core.law_name(),
        config.control_period,
        config.cmd_vel_timeout,
        config.limits,
        options.domain,
        match options.network {
            Network::Loopback => "loopback only",
            Network::All => "all interfaces",
        }
    ));
    let mut dropped = Dropped::new(&[ODOM, PLAN, CLOCK, side_channel::TOPIC, EXACT_PATH_TOPIC]);
    let mut faults_said = 0;
    let mut next_fault_note = Instant::now();
    let mut odom_alive = Liveness::new(ODOM, core.timeout().max(Duration::from_secs(1)));
    let mut events = Events::with_capacity(16);
    let mut inbox = Vec::new();
    let mut sent_by = Vec::new();
    let mut out = Vec::with_capacity(128);
    let mut msg = TwistStamped {
        header: Header {
            stamp: time_of(0),
            frame_id: BASE_FRAME.to_owned(),
        },
        twist: geometry_msgs::Twist::default(),
    };
    let mut said_sim_time = false;
    let mut latencies: Vec<f64> = Vec::with_capacity(MAX_LATENCIES);
    while !options.stop.load(Ordering::SeqCst) {
        let wait = core.wait(Instant::now());
        if let Err(e) = poll.poll(&mut events, Some(wait))
            && e.kind() != std::io::ErrorKind::Interrupted
        {
            return Err(Ros2Error::Dds {
                what: "waiting for messages".to_owned(),
                message: e.to_string(),
            });
        }
        let now = Instant::now();
        transport::take_all_from(&mut clock_r, CLOCK, &mut sent_by)?;
        for (from, m) in sent_by.drain(..) {
            match decode_cdr::<Clock>(&m.0) {
                Ok(c) => {
                    let ns = c.clock.nanoseconds();
                    if core.clock_from(from, ns) {
                        // the new run's first fault is said at once
                        next_fault_note = now;
                        notes(&format!(
                            "node: /clock started over at t = {} s: a new simulated run; \
                             the previous run's odometry, commands and plans are forgotten",
                            ns as f64 * 1e-9
                        ));
                    }
                }
                Err(e) => dropped.count(CLOCK, e.to_string(), notes),
            }
        }
        if core.sim_time() && !said_sim_time {
            said_sim_time = true;
            notes("node: /clock arrived: following the simulated time (use_sim_time)");
        }
        transport::take_all_from(&mut plan_r, PLAN, &mut sent_by)?;
        for (from, m) in sent_by.drain(..) {
            let path = decode_cdr::<Path>(&m.0).map_err(|e| e.to_string());
            if core.is_tracker() {
                match path.and_then(|p| TrackerPlan::from_message(&p)) {
                    Ok(p) => tracker_plan(&mut core, from, p, notes),
                    Err(e) => dropped.count(PLAN, e, notes),
                }
                continue;
            }
            match path.and_then(|p| TimedPath::from_message(&p)) {
                Ok(p) => {
                    let (a, b) = p.span();
                    if core.plan(from, p) {
                        notes(&format!("node: a plan from t = {a} s to {b} s"));
                    }
                }
                Err(e) => dropped.count(PLAN, e, notes),
            }
        }
        transport::take_all_from(&mut exact_plan_r, EXACT_PATH_TOPIC, &mut sent_by)?;
        for (from, m) in sent_by.drain(..) {
            if !core.is_tracker() {
                continue; // the Lyapunov law follows a timed reference
            }
            match decode_cdr::<Float64MultiArray>(&m.0)
                .map_err(|e| e.to_string())
                .and_then(|a| TrackerPlan::from_exact(&a))
            {
                Ok(p) => tracker_plan(&mut core, from, p, notes),
                Err(e) => dropped.count(EXACT_PATH_TOPIC, e, notes),
            }
        }
        transport::take_all(&mut exact_r, side_channel::TOPIC, &mut inbox)?;
        for m in inbox.drain(..) {
            match decode_cdr::<Float64MultiArray>(&m.0)
                .map_err(|e| e.to_string())
                .and_then(|a| Exact::from_message(&a))
            {
                Ok(e) => core.exact(e),
                Err(e) => dropped.count(side_channel::TOPIC, e, notes),
            }
        }
        transport::take_all(&mut odom_r, ODOM, &mut inbox)?;
        for m in inbox.drain(..) {
            match decode_cdr::<Odometry>(&m.0)
                .map_err(|e| e.to_string())
                .and_then(|o| OdomIn::of(&o))
            {
                Ok(o) => {
                    odom_alive.heard(now, notes);
                    core.odom(o, now);
                    // answer every /odom in turn (a burst of them each gets its command)
                    let (before, faults) = (core.sent.0, core.faults.0);
                    send_due(&mut core, now, &writers, &mut msg, &mut out, notes);
                    // (a fault's answer waits for its report: not the law's latency)
                    if core.sent.0 > before
                        && core.faults.0 == faults
                        && latencies.len() < MAX_LATENCIES
                    {
                        latencies.push(now.elapsed().as_secs_f64() * 1e6);
                    }
                }
                Err(e) => dropped.count(ODOM, e, notes),
            }
        }
        send_due(&mut core, now, &writers, &mut msg, &mut out, notes);
        if core.faults.0 > faults_said && (faults_said == 0 || now >= next_fault_note) {
            if let Some((t, f)) = core.faults.1 {
                notes(&format!(
                    "node: {} tracker: {}; sent a zero command and the report on {} ({} \
                     faults so far, each answered so; the count is said every {} s while it \
                     grows)",
                    core.law_name(),
                    crate::fault::describe(t, f),
                    crate::fault::TOPIC,
                    core.faults.0,
                    crate::health::REPORT_EVERY.as_secs()
                ));
            }
            faults_said = core.faults.0;
            next_fault_note = now + crate::health::REPORT_EVERY;
        }
        odom_alive.check(now, "publishing zero commands", notes);
        dropped.report(now, notes);
    }
    latencies.sort_by(f64::total_cmp);
    let at = |q: f64| {
        latencies
            .get((q * (latencies.len() as f64 - 1.0)).round() as usize)
            .copied()
    };
    Ok(NodeSummary {
        commands: core.sent.0,
        zero_commands: core.sent.1,
        dropped: dropped.per_topic().to_vec(),
        faults: core.faults.0,
        latency_us: at(0.5).map(|median| Latency {
            median,
            p10: at(0.1).unwrap_or(median),
            p90: at(0.9).unwrap_or(median),
            count: latencies.len(),
        }),
    })
}

/// Hands a tracker's plan from `from` to `core`, saying when it is followed.
fn tracker_plan(core: &mut Core, from: Sender, p: TrackerPlan, notes: Notes) {
    let (n, length, exact) = (p.path.len(), p.path.length(), p.exact);
    if core.tracker_plan(from, p) {
        notes(&format!(
            "node: a path of {n} poses, {length} m long{}",
            if exact {
                " (exact, from the simulated robot)"
            } else {
                ""
            }
        ));
    }
}

/// What the node writes: the commands, and the reports of its tracker's faults.
struct Writers<'a> {
    cmd: &'a transport::Writer,
    diagnostics: &'a transport::Writer,
}

fn send_due(
    core: &mut Core,
    now: Instant,
    w: &Writers,
    msg: &mut TwistStamped,
    out: &mut Vec<u8>,
    notes: Notes,
) {
    while let Some(d) = core.next(now, wall_ns()) {
        if let Some((t, fault)) = d.fault {
            // before the command, the report (crate::fault::REPORT_LEAD)
            let report = crate::fault::report(d.stamp_ns, core.law_name(), t, fault, core.faults.0);
            match encode_cdr_into(&report, out) {
                Ok(()) => {
                    match transport::write(
                        w.diagnostics,
                        crate::fault::TOPIC,
                        RawMessage(out.clone()),
                    ) {
                        // the report's datagram out first, for a lockstep robot; a
                        // robot on the wall clock takes the zero command as it is
                        Ok(()) if core.sim_time() => std::thread::sleep(crate::fault::REPORT_LEAD),
                        Ok(()) => {}
                        Err(e) => notes(&e.to_string()),
                    }
                }
                Err(e) => notes(&e.to_string()),
            }
        }
        msg.header.stamp = time_of(d.stamp_ns);
        msg.twist.linear = Vector3 {
            x: d.twist.v,
            y: 0.0,
            z: 0.0,
        };
        msg.twist.angular = Vector3 {
            x: 0.0,
            y: 0.0,
            z: d.twist.omega,
        };
        match encode_cdr_into(msg, out) {
            Ok(()) => {
                if let Err(e) = transport::write(w.cmd, CMD_VEL, RawMessage(out.clone())) {
                    notes(&e.to_string());
                }
            }
            Err(e) => notes(&e.to_string()),
        }
        if !core.sim_time() {
            break; // one command per wall-clock tick
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fractrack_control::trajectory::Reference;
    use fractrack_control::{CommandLimits, KinematicGains, TrackingPoint};

    fn config() -> NodeConfig {
        NodeConfig {
            law: LawSpec::Lyapunov {
                gains: KinematicGains::PAPER,
                tracking_point: TrackingPoint::AxleMidpoint,
            },
            limits: CommandLimits::default(),
            control_period: 0.01,
            cmd_vel_timeout: 0.5,
            diff_drive: None,
        }
    }

    fn odom(stamp_ns: i64) -> OdomIn {
        OdomIn {
            stamp_ns,
            x: 0.0,
            y: 0.0,
            yaw: 0.0,
            v: 0.0,
            omega: 0.0,
        }
    }

    fn exact(t: f64) -> Exact {
        Exact {
            t,
            phi: 0.0,
            reference: Reference {
                x: 1.0,
                v: 0.5,
                ..Default::default()
            },
        }
    }

    #[test]
    fn lockstep_answers_each_odom_once_with_its_stamp() {
        let mut c = Core::new(&config()).unwrap();
        let now = Instant::now();
        c.clock(0);
        c.exact(exact(0.0));
        c.odom(odom(0), now);
        let d = c.next(now, 0).unwrap();
        assert_eq!(d.stamp_ns, 0);
        // v = v_d + k_x e_x = 0.5 + 1.5
        assert_eq!(d.twist.v, 2.0);
        assert_eq!(c.next(now, 0), None);
        // the same odom again: the same command, not a second step
        c.odom(odom(0), now);
        assert_eq!(c.next(now, 0), Some(d));
        // the next odom waits for its exact values
        c.clock(10_000_000);
        c.odom(odom(10_000_000), now);
        assert_eq!(c.next(now, 0), None);
        c.exact(exact(0.01));
        assert_eq!(c.next(now, 0).unwrap().stamp_ns, 10_000_000);
    }

    /// A simulator started again against the same node (another participant, its clock
    /// starting over): its periods get the commands a fresh node gives (the first run's are
    /// not taken for answers, nor its exact values for the new run's), with the limiter back
    /// at rest.
    #[test]
    fn a_clock_started_over_is_a_new_run_served_afresh() {
        let limited = NodeConfig {
            limits: CommandLimits {
                a_max: Some(20.0),
                ..CommandLimits::default()
            },
            ..config()
        };
        let mut c = Core::new(&limited).unwrap();
        let (first_robot, second_robot) = (Sender([1; 12]), Sender([2; 12]));
        let now = Instant::now();
        assert!(!c.clock_from(first_robot, 0));
        c.exact(exact(0.0));
        c.odom(odom(0), now);
        let first = c.next(now, 0).unwrap();
        // the limiter: a_max = 20 m/s² over the 10 ms period gives 0.2 m/s, not 2.0
        assert_eq!(first.twist.v, 0.2);
        assert!(!c.clock_from(first_robot, 10_000_000));
        c.exact(Exact {
            phi: 0.3,
            ..exact(0.01)
        });
        c.odom(odom(10_000_000), now);
        let second = c.next(now, 0).unwrap();
        assert!(second.twist.v > first.twist.v);
        // the same clock of t = 0 again: a new run because it comes from another robot
        assert!(c.clock_from(second_robot, 0));
        assert_eq!(c.next(now, 0), None); // nothing to answer yet
        c.exact(exact(0.0));
        c.odom(odom(0), now);
        assert_eq!(c.next(now, 0), Some(first)); // the limiter at rest again
        assert!(!c.clock_from(second_robot, 10_000_000));
        c.odom(odom(10_000_000), now);
        assert_eq!(c.next(now, 0), None); // waits for this run's exact values
        c.exact(Exact {
            phi: 0.3,
            ..exact(0.01)
        });
        assert_eq!(c.next(now, 0), Some(second));
        assert_eq!(c.sent, (4, 0));
    }

    /// The same participant's clock a little back (a datagram overtaken) is not a new run;
    /// more than `cmd_vel_timeout` back (a recording played again) is.
    #[test]
    fn a_clock_back_from_the_same_participant() {
        let mut c = Core::new(&config()).unwrap();
        assert!(!c.clock(2_000_000_000));
        assert!(!c.clock(1_990_000_000));
        assert_eq!(c.clock_ns, Some(2_000_000_000));
        assert!(!c.clock(1_500_000_000)); // 0.5 s back: the timeout, not more
        assert!(c.clock(1_000_000));
        assert_eq!(c.clock_ns, Some(1_000_000));
        // another participant ahead of the one followed: followed, not a new run
        assert!(!c.clock_from(Sender([9; 12]), 5_000_000));
        assert_eq!(c.clock_ns, Some(5_000_000));
    }

    /// A tracker's plans at a new run: the previous robot's are forgotten; the new robot's
    /// that arrived before its first `/clock` are kept, its exact path over its `/plan`.
    #[test]
    fn a_new_run_keeps_the_new_robot_s_plans_only() {
        let config = NodeConfig::from_toml(
            "[tracker]\nkind = \"pure-pursuit\"\nperiod = 0.05\n",
            "n.toml",
            std::path::Path::new("."),
        )
        .unwrap();
        let mut c = Core::new(&config).unwrap();
        let plan = |x: f64, exact: bool| {
            let path = fractrack_trackers::Path::new(vec![
                Pose2::new(0.0, 0.0, 0.0),
                Pose2::new(x, 0.0, 0.0),
            ])
            .unwrap();
            TrackerPlan {
                goal: path.last(),
                path,
                t0_ns: 0,
                exact,
            }
        };
        let (old, new) = (Sender([1; 12]), Sender([2; 12]));
        let followed = |c: &Core| {
            c.law
                .tracker_law()
                .and_then(|l| l.plan())
                .map(|p| (p.path.length(), p.exact))
        };
        c.clock_from(old, 0);
        assert!(c.tracker_plan(old, plan(1.0, false)));
        assert!(c.tracker_plan(old, plan(1.0, true)));
        c.clock_from(old, 3_000_000_000);
        // the new robot's plans before its clock: its /plan is not followed over the old
        // exact path, its exact path is
        assert!(!c.tracker_plan(new, plan(2.0, false)));
        assert_eq!(followed(&c), Some((1.0, true)));
        assert!(c.tracker_plan(new, plan(2.0, true)));
        assert!(c.clock_from(new, 0));
        assert_eq!(followed(&c), Some((2.0, true)));
        // a third robot with a /plan only, arrived before its clock
        let third = Sender([3; 12]);
        assert!(!c.tracker_plan(third, plan(3.0, false)));
        assert!(c.clock_from(third, 0));
        assert_eq!(followed(&c), Some((3.0, false)));
        // and a fourth whose plan has not arrived: none
        assert!(c.clock_from(Sender([4; 12]), 0));
        assert_eq!(followed(&c), None);
    }

    #[test]
    fn stale_odom_gives_zero_commands_every_period() {
        let mut c = Core::new(&config()).unwrap();
        let now = Instant::now();
        c.clock(0);
        c.odom(odom(0), now);
        c.plan(
            Sender::default(),
            TimedPath::from_message(&crate::plan::path_of(
                &fractrack_control::trajectory::Circle::default(),
                5.0,
            ))
            .unwrap(),
        );
        assert!(c.next(now, 0).unwrap().twist != Twist::default());
        c.clock(400_000_000); // within the timeout: nothing due
        assert_eq!(c.next(now, 0), None);
        c.clock(600_000_000); // 0.6 s later, no new odom
        let z = c.next(now, 0).unwrap();
        assert_eq!((z.stamp_ns, z.twist), (600_000_000, Twist::default()));
        assert_eq!(c.next(now, 0), None);
        c.clock(610_000_000);
        assert_eq!(c.next(now, 0).unwrap().twist, Twist::default());
        assert_eq!(c.sent, (3, 2));
    }

    #[test]
    fn the_wall_clock_s_commands_do_not_answer_simulated_odometry() {
        let mut c = Core::new(&config()).unwrap();
        let now = Instant::now();
        assert!(c.next(now, 1_798_000_000_000_000_000).is_some()); // a zero, wall-stamped
        c.clock(0);
        c.exact(exact(0.0));
        c.odom(odom(0), now);
        assert_eq!(c.next(now, 0).unwrap().twist.v, 2.0);
    }

    #[test]
    fn a_clock_without_odom_waits_the_timeout_before_zeros() {
        let mut c = Core::new(&config()).unwrap();
        let now = Instant::now();
        c.clock(0);
        assert_eq!(c.next(now, 0), None); // a lockstep simulator's first clock: wait
        c.clock(100_000_000);
        assert_eq!(c.next(now, 0), None);
        c.clock(600_000_000);
        assert_eq!(c.next(now, 0).unwrap().twist, Twist::default());
        // the odom of t = 0 still gets its own answer
        c.exact(exact(0.0));
        c.odom(odom(0), now);
        assert_eq!(c.next(now, 0), None); // stale by the clock: no law for it
    }

    /// A tracker whose step faults (MPPI's goal critic overflowing): the period's command is
    /// zero and carries the fault with the period's time, which a repeated `/odom` gets again;
    /// the fault is counted, and the report reads back as the same fault.
    #[test]
    fn a_tracker_fault_is_a_zero_command_carrying_the_fault() {
        let config = NodeConfig::from_toml(
            "[tracker]\nkind = \"mppi\"\nperiod = 0.05\nbatch_size = 16\ntime_steps = 8\n\
             [tracker.GoalCritic]\ncost_weight = 1e200\ncost_power = 2\n\
             threshold_to_consider = 1e6\n",
            "n.toml",
            std::path::Path::new("."),
        )
        .unwrap();
        let mut c = Core::new(&config).unwrap();
        let path = fractrack_trackers::Path::new(vec![
            Pose2::new(0.0, 0.0, 0.0),
            Pose2::new(1.0, 0.0, 0.0),
            Pose2::new(2.0, 0.0, 0.0),
        ])
        .unwrap();
        c.tracker_plan(
            Sender::default(),
            TrackerPlan {
                goal: path.last(),
                path,
                t0_ns: 0,
                exact: false,
            },
        );
        let now = Instant::now();
        c.clock(0);
        c.clock(50_000_000);
        c.odom(odom(50_000_000), now);
        let d = c.next(now, 0).unwrap();
        assert_eq!((d.stamp_ns, d.twist), (50_000_000, Twist::default()));
        let (t, fault) = d.fault.unwrap();
        assert_eq!(t, 0.05);
        assert_eq!(
            fault,
            TrackerFault::NonFinite {
                what: "trajectory cost"
            }
        );
        assert_eq!(c.faults.0, 1);
        c.odom(odom(50_000_000), now); // sent again: the same answer, the fault with it
        assert_eq!(c.next(now, 0), Some(d));
        assert_eq!(c.faults.0, 1);
        let report = crate::fault::report(d.stamp_ns, c.law_name(), t, fault, c.faults.0);
        assert_eq!(crate::fault::parse(&report), Ok(Some((50_000_000, fault))));
        assert_eq!(
            report.status[0].message,
            "the tracker failed at t = 0.05 s: the tracker computed a non-finite trajectory cost"
        );
    }

    #[test]
    fn wall_clock_without_odom_sends_zeros_every_period() {
        let mut c = Core::new(&config()).unwrap();
        let t0 = Instant::now();
        assert_eq!(c.next(t0, 5).unwrap().twist, Twist::default());
        assert_eq!(c.next(t0 + Duration::from_millis(5), 6), None);
        assert!(c.next(t0 + Duration::from_millis(10), 7).is_some());
        // fresh odom, but no plan: still zero
        c.odom(odom(0), t0 + Duration::from_millis(15));
        assert_eq!(
            c.next(t0 + Duration::from_millis(20), 8).unwrap().twist,
            Twist::default()
        );
    }
}
