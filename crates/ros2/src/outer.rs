//! The node's outer law: the kinematic command `(v, ω)` for the measured pose of P0 and the
//! reference, then the command limits (docs/realistic.md §1).
//!
//! [`OuterLaw`] is what the controller node runs, a trait object so that any outer law plugs
//! in; the paper's Lyapunov law ([`Lyapunov`], docs/control.md §1) is the one this build has:
//!
//! ```text
//! e_x =  cos φ · (x_d − x) + sin φ · (y_d − y)        v   = v_d · cos e_φ + k_x · e_x
//! e_y = −sin φ · (x_d − x) + cos φ · (y_d − y)        ω   = ω_d + k_y · v_d · e_y + k_φ · sin e_φ
//! e_φ = wrap(φ_d − φ)
//! ```
//!
//! [`NodeLaw`] is the outer law followed by the [`CommandLimiter`]: the same operations, in
//! the same order, as [`fractrack_control::TwoLoopController`] does before its inner loop
//! (tracked point from P0 with one `sincos` of the heading, eq. 7 and 12, limits), so that a
//! node fed the exact pose and reference computes the in-process run's `(v_ref, ω_ref)` bit
//! for bit.
//!
//! A tracker of docs/trackers.md §4 does not fit [`OuterLaw`]: it follows a path (the
//! polyline of `/plan`) rather than a timed reference, and it sees its local window, the goal,
//! the command applied last and the commands in flight, and it may fault. [`TrackerLaw`] runs
//! any [`AnyTracker`] with that state, the same operations in the same order as the
//! in-process tracker over an inner loop (`fractrack_sim::tracking::TrackerPolicy`): the
//! window updated from the measured position, the tracker's command, the limits at the
//! tracker's period, then that limited command is the last one and joins the commands in
//! flight, stamped with its time. [`NodeLaw`] holds either kind of law with the limits.
//! Every step is allocation-free once the path is in (a new path allocates its polyline).

use fractrack_control::kinematic::TrackingError;
use fractrack_trackers::{
    AnyTracker, CommandHistory, LocalWindow, Tracker, TrackerFault, TrackerInput,
};

use crate::plan::TrackerPlan;
use fractrack_control::trajectory::Reference;
use fractrack_control::{
    CommandLimiter, CommandLimits, ControlError, KinematicController, KinematicGains, Pose2,
    TrackingPoint, Twist,
};

/// An outer (kinematic) law: one call per control period. Allocation-free and panic-free.
pub trait OuterLaw: Send {
    /// The velocity command `(v, ω)` (m/s, rad/s) before the limits, for the measured pose
    /// of P0 (heading unwrapped) with `sin_cos_phi = libm::sincos(pose.phi)`, the measured
    /// body twist and the reference at this period.
    fn command(
        &mut self,
        pose: &Pose2,
        sin_cos_phi: (f64, f64),
        twist: &Twist,
        reference: &Reference,
    ) -> Twist;
    /// The law's name, as the node reports it.
    fn name(&self) -> &'static str;
    /// Back to the state after construction.
    fn reset(&mut self);
}

/// The paper's Lyapunov (Kanayama) law on the tracked point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lyapunov {
    law: KinematicController,
    point: TrackingPoint,
}

impl Lyapunov {
    /// The law with `gains` (each > 0; the error names it) tracking `point`.
    pub fn new(gains: KinematicGains, point: TrackingPoint) -> Result<Self, ControlError> {
        Ok(Self {
            law: KinematicController::new(gains)?,
            point,
        })
    }

    /// The tracking error of the tracked point (what a recorder reports).
    pub fn error(
        &self,
        pose: &Pose2,
        sin_cos_phi: (f64, f64),
        reference: &Reference,
    ) -> TrackingError {
        TrackingError::of_with(
            &self.point.from_p0_with(pose, sin_cos_phi),
            sin_cos_phi,
            reference,
        )
    }
}

impl OuterLaw for Lyapunov {
    #[inline]
    fn command(
        &mut self,
        pose: &Pose2,
        sin_cos_phi: (f64, f64),
        _twist: &Twist,
        reference: &Reference,
    ) -> Twist {
        let tracked = self.point.from_p0_with(pose, sin_cos_phi);
        self.law
            .step_with(&tracked, sin_cos_phi, reference)
            .reference
    }

    fn name(&self) -> &'static str {
        "lyapunov"
    }

    fn reset(&mut self) {}
}

/// A tracker of docs/trackers.md §4 on the path of its [`TrackerPlan`], with what it keeps
/// between periods: the local window, the command applied last and the commands in flight.
#[derive(Debug, Clone)]
pub struct TrackerLaw {
    tracker: AnyTracker,
    plan: Option<TrackerPlan>,
    window: LocalWindow,
    history: CommandHistory,
    held: Twist,
}

impl TrackerLaw {
    /// `tracker` (built, never stepped), no path yet; the commands in flight kept as the
    /// in-process run keeps them (its `history_capacity`, at least 16).
    pub fn new(tracker: AnyTracker) -> Self {
        let history = CommandHistory::with_capacity(tracker.history_capacity().max(16));
        Self {
            tracker,
            plan: None,
            window: LocalWindow::new(),
            history,
            held: Twist::default(),
        }
    }

    /// A plan arrived; whether it is followed from now on (one from the exact side channel
    /// is kept over one from `/plan`; the same plan again changes nothing). A new path starts
    /// the local window at its first pose.
    pub fn set_plan(&mut self, plan: TrackerPlan) -> bool {
        let keep = match &self.plan {
            Some(p) => (p.exact && !plan.exact) || *p == plan,
            None => false,
        };
        if !keep {
            self.plan = Some(plan);
            self.window.reset();
        }
        !keep
    }

    /// Follows no plan (until [`TrackerLaw::set_plan`]).
    pub fn clear_plan(&mut self) {
        self.plan = None;
        self.window.reset();
    }

    /// The plan followed, if any.
    pub fn plan(&self) -> Option<&TrackerPlan> {
        self.plan.as_ref()
    }

    /// The tracker's command (before the limits) at `t` (s since the plan's `t = 0`) for the
    /// measured pose (heading unwrapped) and twist; `None` without a path.
    fn command(
        &mut self,
        t: f64,
        pose: &Pose2,
        twist: &Twist,
    ) -> Option<Result<Twist, TrackerFault>> {
        let plan = self.plan.as_ref()?;
        let window = self.window.update(&plan.path, pose.x, pose.y);
        let input = TrackerInput {
            t,
            pose: *pose,
            twist: *twist,
            path: &plan.path,
            window,
            goal: plan.goal,
            last_command: self.held,
            in_flight: &self.history,
        };
        Some(self.tracker.command(&input))
    }

    /// The command after the limits at `t` is the one applied.
    fn applied(&mut self, t: f64, command: Twist) {
        self.held = command;
        self.history.push(t, command);
    }

    /// Back to rest: the tracker as built, no command applied yet (the path kept).
    fn reset(&mut self) {
        self.tracker.reset();
        self.window.reset();
        self.history.clear();
        self.held = Twist::default();
    }

    /// The tracker's kind.
    pub fn name(&self) -> &'static str {
        self.tracker.kind()
    }
}

/// Why a law gave no command this period (the node then sends zero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NoCommand {
    /// no reference or no path yet
    NoInput,
    /// the tracker faulted (its [`TrackerFault`])
    Fault(TrackerFault),
}

/// The node's law: a reference law ([`OuterLaw`]) or a tracker ([`TrackerLaw`]).
enum Law {
    Reference(Box<dyn OuterLaw>),
    Tracker(Box<TrackerLaw>),
}

/// An outer law followed by the command limits.
pub struct NodeLaw {
    law: Law,
    limiter: Option<CommandLimiter>,
}

impl NodeLaw {
    /// `outer` with `limits` at the control period `dt` (s); none when every bound is `None`.
    pub fn new(
        outer: Box<dyn OuterLaw>,
        limits: CommandLimits,
        dt: f64,
    ) -> Result<Self, ControlError> {
        Ok(Self {
            law: Law::Reference(outer),
            limiter: Self::limiter(limits, dt)?,
        })
    }

    /// `tracker` with `limits` at its period `period` (s).
    pub fn tracker(
        tracker: TrackerLaw,
        limits: CommandLimits,
        period: f64,
    ) -> Result<Self, ControlError> {
        Ok(Self {
            law: Law::Tracker(Box::new(tracker)),
            limiter: Self::limiter(limits, period)?,
        })
    }

    fn limiter(limits: CommandLimits, dt: f64) -> Result<Option<CommandLimiter>, ControlError> {
        Ok(if limits.is_none() {
            None
        } else {
            Some(CommandLimiter::new(limits, dt)?)
        })
    }

    /// Whether the law is a tracker (it follows a path, not a timed reference).
    pub fn is_tracker(&self) -> bool {
        matches!(self.law, Law::Tracker(_))
    }

    /// The tracker, if the law is one.
    pub fn tracker_law(&self) -> Option<&TrackerLaw> {
        match &self.law {
            Law::Tracker(t) => Some(t),
            Law::Reference(_) => None,
        }
    }

    /// A tracker's plan arrived ([`TrackerLaw::set_plan`]); `false` for a reference law.
    pub fn set_plan(&mut self, plan: TrackerPlan) -> bool {
        match &mut self.law {
            Law::Tracker(t) => t.set_plan(plan),
            Law::Reference(_) => false,
        }
    }

    /// A tracker follows no plan (until [`NodeLaw::set_plan`]).
    pub fn clear_plan(&mut self) {
        if let Law::Tracker(t) = &mut self.law {
            t.clear_plan();
        }
    }

    fn limit(&mut self, raw: &Twist) -> Twist {
        match &mut self.limiter {
            Some(l) => l.limit(raw),
            None => *raw,
        }
    }

    /// The limited command of a reference law for this period (a tracker gives zero here:
    /// it is stepped by [`NodeLaw::step_tracker`]).
    #[inline]
    pub fn step(
        &mut self,
        pose: &Pose2,
        sin_cos_phi: (f64, f64),
        twist: &Twist,
        reference: &Reference,
    ) -> Twist {
        let raw = match &mut self.law {
            Law::Reference(outer) => outer.command(pose, sin_cos_phi, twist, reference),
            Law::Tracker(_) => return Twist::default(),
        };
        self.limit(&raw)
    }

    /// The limited command of a tracker at `t` (s since its plan's `t = 0`) for the measured
    /// pose and twist; a reference law gives [`NoCommand::NoInput`] here.
    #[inline]
    pub fn step_tracker(
        &mut self,
        t: f64,
        pose: &Pose2,
        twist: &Twist,
    ) -> Result<Twist, NoCommand> {
        let raw = match &mut self.law {
            Law::Tracker(law) => match law.command(t, pose, twist) {
                None => return Err(NoCommand::NoInput),
                Some(Err(f)) => return Err(NoCommand::Fault(f)),
                Some(Ok(u)) => u,
            },
            Law::Reference(_) => return Err(NoCommand::NoInput),
        };
        let u = self.limit(&raw);
        if let Law::Tracker(law) = &mut self.law {
            law.applied(t, u);
        }
        Ok(u)
    }

    /// The robot is stopped (a zero command was sent): the limiter's previous command is zero
    /// again, so the next command ramps up from rest, and the law is back at rest.
    pub fn stopped(&mut self) {
        if let Some(l) = &mut self.limiter {
            l.reset();
        }
        match &mut self.law {
            Law::Reference(outer) => outer.reset(),
            Law::Tracker(t) => t.reset(),
        }
    }

    /// The outer law's name.
    pub fn name(&self) -> &'static str {
        match &self.law {
            Law::Reference(outer) => outer.name(),
            Law::Tracker(t) => t.name(),
        }
    }

    /// The limits, if any.
    pub fn limits(&self) -> Option<CommandLimits> {
        self.limiter.map(|l| l.limits())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fractrack_control::trajectory::{Circle, Trajectory};
    use fractrack_control::{Controller, InnerLoop, Preset, TwoLoopController};

    /// The node's law computes the two-loop controller's `(v_ref, ω_ref)` bit for bit, limits
    /// included, over a sequence of poses.
    #[test]
    fn same_references_as_the_two_loop_controller() {
        let limits = CommandLimits {
            v_max: Some(0.5),
            omega_max: Some(2.0),
            a_max: Some(1.0),
            alpha_max: Some(5.0),
        };
        let dt = 0.001;
        let point = TrackingPoint::CenterOfMass { a: 0.05 };
        let inner = InnerLoop::builder(Preset::Pid).dt(dt).build().unwrap();
        let mut two = TwoLoopController::new(KinematicController::default(), inner, point)
            .unwrap()
            .with_command_limits(limits)
            .unwrap();
        let mut node = NodeLaw::new(
            Box::new(Lyapunov::new(KinematicGains::PAPER, point).unwrap()),
            limits,
            dt,
        )
        .unwrap();
        let circle = Circle::default();
        for k in 0..2000 {
            let t = k as f64 * dt;
            let pose = Pose2::new(0.1 * (t * 3.0).sin(), -0.2 + t * 0.01, 0.3 * t);
            let twist = Twist::new(0.1, 0.02);
            let r = circle.sample(t);
            let a = two.step(t, &pose, &twist, &r).reference;
            let b = node.step(&pose, libm::sincos(pose.phi), &twist, &r);
            assert_eq!(a.v.to_bits(), b.v.to_bits(), "k = {k}");
            assert_eq!(a.omega.to_bits(), b.omega.to_bits(), "k = {k}");
        }
    }

    #[test]
    fn stopping_ramps_up_from_rest() {
        let limits = CommandLimits {
            a_max: Some(1.0),
            ..Default::default()
        };
        let mut node = NodeLaw::new(
            Box::new(Lyapunov::new(KinematicGains::PAPER, TrackingPoint::AxleMidpoint).unwrap()),
            limits,
            0.01,
        )
        .unwrap();
        let r = Reference {
            x: 10.0,
            v: 1.0,
            ..Default::default()
        };
        let p = Pose2::default();
        for _ in 0..50 {
            node.step(&p, (0.0, 1.0), &Twist::default(), &r);
        }
        node.stopped();
        let v = node.step(&p, (0.0, 1.0), &Twist::default(), &r).v;
        assert!((v - 0.01).abs() < 1e-15, "{v}");
        assert_eq!(node.name(), "lyapunov");
    }

    /// The node's tracker law, fed a sequence of measurements, commands what the in-process
    /// tracker over an inner loop (`TrackerPolicy`, its held command after the limits) does,
    /// bit for bit, for every kind; the commands in flight and the last command included.
    #[test]
    fn same_commands_as_the_in_process_tracker() {
        use fractrack_control::trajectory::Circle;
        use fractrack_sim::run::{ControlPolicy, Measurement};
        use fractrack_sim::tracking::TrackerPolicy;
        use fractrack_trackers::path_sampling::sample_trajectory;
        use fractrack_trackers::{
            LqrParams, MppiParams, PurePursuitParams, RppParams, TrackerContext, TrackerParams,
        };

        let period = 0.05;
        let limits = CommandLimits {
            v_max: Some(0.6),
            omega_max: Some(1.5),
            a_max: Some(1.0),
            alpha_max: Some(3.0),
        };
        let ctx = TrackerContext {
            period,
            speed: 0.5,
            limits,
            response: None,
            seed: 7,
        };
        let path = sample_trajectory(&Circle::default(), 20.0, 0.05).unwrap();
        let goal = path.last();
        let mppi = MppiParams {
            batch_size: 64,
            time_steps: 20,
            ..Default::default()
        };
        for params in [
            TrackerParams::PurePursuit(PurePursuitParams::default()),
            TrackerParams::Rpp(RppParams::default()),
            TrackerParams::Lqr(LqrParams::default()),
            TrackerParams::Mppi(mppi),
            TrackerParams::default(),
        ] {
            let tracker = params.build(&ctx).unwrap();
            let inner = fractrack_control::InnerLoop::builder(fractrack_control::Preset::Pid)
                .dt(period)
                .build()
                .unwrap();
            let history = tracker.history_capacity().max(16);
            let mut policy = TrackerPolicy::new(
                tracker.clone(),
                path.clone(),
                goal,
                ctx.speed,
                inner,
                CommandLimiter::new(limits, period).unwrap(),
                1,
                history,
            );
            let mut node = NodeLaw::tracker(TrackerLaw::new(tracker), limits, period).unwrap();
            assert!(node.set_plan(TrackerPlan {
                path: path.clone(),
                goal,
                t0_ns: 0,
                exact: true,
            }));
            for k in 0..120 {
                let t = k as f64 * period;
                let pose = Pose2::new(
                    0.02 * (t * 3.0).sin() + 0.1 * t,
                    -0.05 + 0.4 * t,
                    0.3 * t + 0.1,
                );
                let twist = Twist::new(0.3 + 0.1 * (2.0 * t).cos(), 0.2);
                let expect = policy
                    .update(t, &Measurement { pose, twist })
                    .telemetry
                    .and_then(|tl| tl.control)
                    .map(|c| c.reference)
                    .unwrap();
                let got = node.step_tracker(t, &pose, &twist).unwrap();
                assert_eq!(
                    (expect.v.to_bits(), expect.omega.to_bits()),
                    (got.v.to_bits(), got.omega.to_bits()),
                    "{} at k = {k}: {expect:?} vs {got:?}",
                    node.name()
                );
            }
        }
    }

    /// Without a path a tracker gives no command; the same plan again is not a new one, and a
    /// `/plan` does not replace the exact one.
    #[test]
    fn tracker_without_path_faults_and_plans() {
        use fractrack_trackers::{PurePursuitParams, TrackerContext, TrackerParams};
        let ctx = TrackerContext {
            period: 0.05,
            speed: 0.5,
            limits: CommandLimits::default(),
            response: None,
            seed: 0,
        };
        let tracker = TrackerParams::PurePursuit(PurePursuitParams::default())
            .build(&ctx)
            .unwrap();
        let mut node =
            NodeLaw::tracker(TrackerLaw::new(tracker), CommandLimits::default(), 0.05).unwrap();
        assert!(node.is_tracker());
        let p = Pose2::default();
        assert_eq!(
            node.step_tracker(0.0, &p, &Twist::default()),
            Err(NoCommand::NoInput)
        );
        let path = fractrack_trackers::Path::new(vec![
            Pose2::new(0.0, 0.0, 0.0),
            Pose2::new(1.0, 0.0, 0.0),
            Pose2::new(2.0, 0.0, 0.0),
        ])
        .unwrap();
        let plan = |exact| TrackerPlan {
            path: path.clone(),
            goal: path.last(),
            t0_ns: 0,
            exact,
        };
        assert!(node.set_plan(plan(true)));
        assert!(!node.set_plan(plan(true)));
        assert!(!node.set_plan(plan(false)));
        let u = node.step_tracker(0.0, &p, &Twist::default()).unwrap();
        assert_eq!(u.v, 0.5);
        assert_eq!(node.name(), "pure-pursuit");
    }
}
