//! One tracker run on the lagged unicycle (docs/trackers.md §2, §3, §6).
//!
//! For `k = 0, 1, …` (`t_k = k · T_c`, a product): the state at `t_k` is looked at — under
//! [`Protocol::Path`], if the goal is reached ([`super::goal`]: position within 0.25 m, once
//! within it latched, and heading within 0.25 rad of the goal pose, once the progress along
//! the path has come within 1 m of its end) the tracking phase ends here, unsampled —
//! then the local window and the signed cross-track error are updated, the driver gives the
//! command (a tracker from what the robot measures, or the command file's row), the command
//! limits clip it (at the period `T_c`), the row `t, x, y, yaw, v, w, cmd_v, cmd_w, cte` is
//! recorded (`v, w` measured at the end of the previous period, 0 at row 0), the metrics take
//! the sample, and the command, stamped `t_k`, goes into the commands in flight for the plant's
//! substeps over `[t_k, t_{k+1}]`.
//!
//! Under [`Protocol::Path`] the tracking phase lasts at most [`max_periods`] periods
//! (`floor(4 · length / 0.5 / 0.05) + 400`); once the goal is reached the command is 0 and the
//! plant settles for 2 s, sampled after each of its 40 periods (rows and metrics both). Under
//! [`Protocol::Duration`] the run takes `n` periods and records `n + 1` rows (the last without
//! a step), with no path metrics. A tracker step that returns a [`TrackerFault`] ends the run
//! there, failed, with the fault and its time (rows and metrics up to it kept).

use fractrack_control::{CommandLimiter, CommandLimits, Pose2, Twist, wrap_angle};
use fractrack_results::path_metric::PathMetrics;
use fractrack_results::signal::{self, Series, TRACKER_SIGNALS};
use fractrack_trackers::{
    AnyTracker, CommandHistory, CrossTrack, LocalWindow, Path, ResponseParams, Tracker,
    TrackerContext, TrackerFault, TrackerInput,
};

use super::commands::CommandTable;
use super::path_metrics::PathMetricsAccumulator;
use crate::error::SimError;
use crate::plant::{LaggedState, LaggedUnicycle};

use super::goal::GoalCheck;
pub use super::goal::{GOAL_XY_TOLERANCE, GOAL_YAW_TOLERANCE};

/// How long the plant settles after the goal, s.
pub const SETTLE_TIME: f64 = 2.0;

/// The benchmark's limit on the tracking phase: `floor(4 · length / 0.5 / 0.05) + 400`
/// control periods (`length` of the path polyline, m).
pub fn max_periods(length: f64) -> usize {
    let q = libm::floor(4.0 * length / 0.5 / 0.05);
    if q.is_finite() && q >= 0.0 {
        (q.min(1e9) as usize).saturating_add(400)
    } else {
        400
    }
}

/// What gives the command each period.
#[derive(Debug, Clone)]
pub enum Driver {
    /// a tracker, from what the robot measures
    Tracker(Box<AnyTracker>),
    /// open-loop commands from a file
    OpenLoop(CommandTable),
}

impl Driver {
    /// The name the run is reported under (`lyapunov`, …, `open-loop`).
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Tracker(t) => t.kind(),
            Self::OpenLoop(_) => "open-loop",
        }
    }
}

/// A controller elsewhere that gives a run its commands (the ROS 2 robot node's: it sends the
/// state as `/odom` and takes `/cmd_vel`), instead of the run's own [`Driver`]
/// ([`PathRun::run_remote`]). The protocol, the rows and the metrics stay the run's.
pub trait RemoteDriver {
    /// The command applied over `[t, t + T_c]` for the state at `t` (s): the controller's,
    /// after its own command limits (the run applies none). `None` ends the run as
    /// interrupted ([`SimError::Interrupted`]: a stop flag).
    fn command(&mut self, t: f64, state: &LaggedState) -> Option<Twist>;
    /// A state that takes no command (at the goal, and after each settling period), at `t`
    /// (s): a robot node publishes it all the same. By default nothing.
    fn observe(&mut self, t: f64, state: &LaggedState) {
        let _ = (t, state);
    }
}

/// A period's command as given: the driver's (to be limited), a remote's (limited there), or a
/// tracker's fault.
enum Given {
    Raw(Twist),
    Limited(Twist),
    Fault(TrackerFault),
}

/// How long a run lasts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Protocol {
    /// the benchmark's: to the goal (at most `max_periods`), then settle
    Path {
        /// the limit on the tracking phase, periods ([`max_periods`] of the path's length)
        max_periods: usize,
    },
    /// a fixed number of control periods
    Duration {
        /// the periods `n`
        periods: usize,
    },
}

/// A tracker run, built and checked: every run of it starts afresh.
#[derive(Debug, Clone)]
pub struct PathRun {
    /// the path followed
    pub path: Path,
    /// the goal pose, m, m, rad
    pub goal: Pose2,
    /// the robot's initial pose, m, m, rad
    pub start: Pose2,
    /// what gives the commands
    pub driver: Driver,
    /// the plant's response
    pub response: ResponseParams,
    /// the command limits, applied at the control period
    pub limits: CommandLimits,
    /// the control period `T_c`, s
    pub period: f64,
    /// the seed of the plant's noise
    pub seed: u64,
    /// how long it lasts
    pub protocol: Protocol,
}

/// What a run gives.
#[derive(Debug, Clone)]
pub struct PathRunOutput {
    /// one row per control period, [`TRACKER_SIGNALS`]
    pub series: Series,
    /// the §3 metrics (under [`Protocol::Path`])
    pub metrics: Option<PathMetrics>,
    /// the fault that ended the run, with its time (s)
    pub fault: Option<(f64, TrackerFault)>,
    /// the final state
    pub state: LaggedState,
}

impl PathRun {
    /// The tracker context of this run (what its tracker is built with).
    pub fn context(
        period: f64,
        speed: f64,
        limits: CommandLimits,
        response: ResponseParams,
        seed: u64,
    ) -> TrackerContext {
        TrackerContext {
            period,
            speed,
            limits,
            response: Some(response),
            seed,
        }
    }

    /// The benchmark's run of `driver` on `bench` (its start and goal, the period limit of
    /// its length) on the plant `response`, at the period `period` (s), under `limits`, the
    /// plant's noise from `seed`: what `fractrack bench nav2` runs for each row of its summary.
    pub fn benchmark(
        bench: &fractrack_trackers::BenchmarkPath,
        driver: Driver,
        response: ResponseParams,
        limits: CommandLimits,
        period: f64,
        seed: u64,
    ) -> Self {
        Self {
            protocol: Protocol::Path {
                max_periods: max_periods(bench.path.length()),
            },
            path: bench.path.clone(),
            goal: bench.goal,
            start: bench.start,
            driver,
            response,
            limits,
            period,
            seed,
        }
    }

    /// Runs it (module docs). The errors are those of a run that cannot be set up (a limit or
    /// period out of range: checked when the scenario is built, so not expected here).
    pub fn run(&self) -> Result<PathRunOutput, SimError> {
        self.run_with(None)
    }

    /// Runs it with the commands of `remote` instead of its own driver's (and without its
    /// command limits: the remote's are applied there): the same protocol, rows and
    /// metrics, so that a remote that computes the driver's commands gives the same run bit
    /// for bit. A remote's `None` ends it with [`SimError::Interrupted`].
    pub fn run_remote(&self, remote: &mut dyn RemoteDriver) -> Result<PathRunOutput, SimError> {
        self.run_with(Some(remote))
    }

    fn run_with(
        &self,
        mut remote: Option<&mut dyn RemoteDriver>,
    ) -> Result<PathRunOutput, SimError> {
        let period = self.period;
        let mut limiter =
            CommandLimiter::new(self.limits, period).map_err(|e| SimError::Control {
                section: "limits".to_owned(),
                source: e,
            })?;
        let mut driver = self.driver.clone();
        if let Driver::Tracker(t) = &mut driver {
            t.reset();
        }
        let mut plant = LaggedUnicycle::new(self.response, self.seed);
        let tracker_needs = match &driver {
            Driver::Tracker(t) => t.history_capacity(),
            _ => 0,
        };
        let mut history = CommandHistory::with_capacity(
            CommandHistory::capacity_for(self.response.max_delay(), period).max(tracker_needs) + 8,
        );
        let mut state = LaggedState {
            pose: self.start,
            ..LaggedState::default()
        };
        let mut window = LocalWindow::new();
        let mut cross = CrossTrack::new();
        let path_heading = self.path.first().phi;
        let mut acc = PathMetricsAccumulator::new(path_heading, self.start.phi, self.goal);
        let (limit, is_path) = match self.protocol {
            Protocol::Path { max_periods } => (max_periods, true),
            Protocol::Duration { periods } => (periods, false),
        };
        let mut series = Series::new(&TRACKER_SIGNALS);
        let mut goal = GoalCheck::new(self.goal, self.path.length());
        let mut reached: Option<f64> = None;
        let mut fault = None;
        let mut last_command = Twist::default();
        let row = |series: &mut Series, t: f64, s: &LaggedState, u: Twist, cte: f64| {
            series.push_row(|sig| match sig.id {
                signal::SignalId::T => t,
                signal::SignalId::X => s.pose.x,
                signal::SignalId::Y => s.pose.y,
                signal::SignalId::Yaw => wrap_angle(s.pose.phi),
                signal::SignalId::VMeasured => s.measured.v,
                signal::SignalId::WMeasured => s.measured.omega,
                signal::SignalId::CmdV => u.v,
                signal::SignalId::CmdW => u.omega,
                signal::SignalId::Cte => cte,
                _ => f64::NAN,
            });
        };
        let mut k = 0usize;
        loop {
            let t = k as f64 * period;
            let pose = state.pose;
            if is_path {
                if goal.reached(&pose) {
                    reached = Some(t);
                    if let Some(r) = remote.as_deref_mut() {
                        r.observe(t, &state);
                    }
                    break;
                }
                if k >= limit {
                    break;
                }
            }
            let closest = cross.update(&self.path, pose.x, pose.y);
            goal.note(&self.path, &closest);
            let cte = closest.cte;
            let raw = match (&mut driver, remote.as_deref_mut()) {
                (_, Some(r)) => match r.command(t, &state) {
                    Some(u) => Given::Limited(u),
                    None => return Err(SimError::Interrupted { time: t }),
                },
                (Driver::OpenLoop(c), None) => Given::Raw(c.at(t)),
                (Driver::Tracker(tr), None) => match tr.command(&TrackerInput {
                    t,
                    pose,
                    twist: state.measured,
                    path: &self.path,
                    window: window.update(&self.path, pose.x, pose.y),
                    goal: self.goal,
                    last_command,
                    in_flight: &history,
                }) {
                    Ok(u) => Given::Raw(u),
                    Err(f) => Given::Fault(f),
                },
            };
            let u = match raw {
                Given::Raw(u) => limiter.limit(&u),
                Given::Limited(u) => u,
                Given::Fault(f) => {
                    fault = Some((t, f));
                    break;
                }
            };
            row(&mut series, t, &state, u, cte);
            acc.sample(pose, cte, u);
            if !is_path && k >= limit {
                break;
            }
            history.push(t, u);
            plant.step(&mut state, &history, t, period);
            last_command = u;
            k += 1;
        }
        if let Some(t0) = reached {
            // settle with zero command, sampled after each period
            let n = libm::round(SETTLE_TIME / period).max(1.0) as usize;
            for j in 0..n {
                let t = t0 + j as f64 * period;
                history.push(t, Twist::default());
                plant.step(&mut state, &history, t, period);
                let t1 = t0 + (j + 1) as f64 * period;
                let cte = cross.update(&self.path, state.pose.x, state.pose.y).cte;
                if let Some(r) = remote.as_deref_mut() {
                    r.observe(t1, &state);
                }
                row(&mut series, t1, &state, Twist::default(), cte);
                acc.sample(state.pose, cte, Twist::default());
            }
        }
        let metrics = is_path.then(|| {
            let time = match (reached, fault) {
                (Some(t), _) => t,
                (None, Some((t, _))) => t,
                (None, None) => limit as f64 * period,
            };
            acc.finish(state.pose, time, reached.is_some())
        });
        Ok(PathRunOutput {
            series,
            metrics,
            fault,
            state,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fractrack_trackers::{LyapunovParams, ResponsePreset, TrackerParams};

    fn straight(length: f64) -> Path {
        // poses every 0.05 m and the end
        let n = (length / 0.05).floor() as usize;
        let mut poses: Vec<Pose2> = (0..=n)
            .map(|i| Pose2::new(i as f64 * 0.05, 0.0, 0.0))
            .collect();
        if length - n as f64 * 0.05 > 1e-9 {
            poses.push(Pose2::new(length, 0.0, 0.0));
        }
        Path::new(poses).unwrap()
    }

    fn lyapunov_run(path: Path, response: ResponseParams) -> PathRun {
        let ctx = PathRun::context(0.05, 0.5, CommandLimits::default(), response, 0);
        let tracker = TrackerParams::Lyapunov(LyapunovParams::default())
            .build(&ctx)
            .unwrap();
        let goal = path.last();
        PathRun {
            protocol: Protocol::Path {
                max_periods: max_periods(path.length()),
            },
            start: path.first(),
            goal,
            path,
            driver: Driver::Tracker(Box::new(tracker)),
            response,
            limits: CommandLimits::default(),
            period: 0.05,
            seed: 0,
        }
    }

    #[test]
    fn the_benchmark_run_on_swath() {
        let bench = fractrack_trackers::nav2_paths::swath().unwrap();
        let response = ResponsePreset::Ideal.params();
        let ctx = PathRun::context(0.05, 0.5, CommandLimits::default(), response, 0);
        let tracker = TrackerParams::default().build(&ctx).unwrap();
        let run = PathRun::benchmark(
            &bench,
            Driver::Tracker(Box::new(tracker)),
            response,
            CommandLimits::default(),
            0.05,
            0,
        );
        assert_eq!(run.start.phi, core::f64::consts::FRAC_PI_2);
        let m = run.run().unwrap().metrics.unwrap();
        // the paper's law follows the path to its last pose and stays there: it knows nothing
        // of swath's goal, the last pose turned by π/2, so it ends within the position
        // tolerance but π/2 off the goal's heading and never succeeds (the limit: 5546
        // periods, 277.3 s). And k_φ = 50 at T_c = 0.05 s is a heading loop gain of
        // k_φ T_c = 2.5 > 2 per period: at the end, where v_r = 0 leaves ω = k_φ sin e_φ
        // alone, the heading error flips sign every period (thousands of reversals)
        assert!(!m.success, "{m:?}");
        assert!((m.time - 5546.0 * 0.05).abs() < 1e-9, "{m:?}");
        assert!(m.final_xy_error < GOAL_XY_TOLERANCE, "{m:?}");
        assert!(
            (m.final_yaw_error - core::f64::consts::FRAC_PI_2).abs() < 0.05,
            "{m:?}"
        );
        assert!(m.goal_rotation_reversals > 1000, "{m:?}");
        assert!(m.rms_cte < 0.05 && m.start_overshoot > 0.0, "{m:?}");
    }

    #[test]
    fn the_period_limit() {
        // s_curve's and swath's lengths give Nav2's limits; 4 · 2 / 0.5 / 0.05 = 320
        assert_eq!(max_periods(2.0), 720);
        assert_eq!(max_periods(0.0), 400);
        assert_eq!(max_periods(f64::NAN), 400);
    }

    #[test]
    fn a_straight_path_on_the_ideal_plant() {
        // on the path from the start, the reference moving at 0.5 m/s: the law commands the
        // feed-forward (0.5, 0) and the ideal plant follows it (to rounding), so cte = 0; the
        // goal (3.01 m on) is within 0.25 m once the robot has covered 2.76 m, after
        // ceil(2.76 / 0.025) = 111 periods: reached at t = 5.55 s, then 40 settling rows
        let run = lyapunov_run(straight(3.01), ResponsePreset::Ideal.params());
        let out = run.run().unwrap();
        let m = out.metrics.unwrap();
        assert!(m.success && out.fault.is_none(), "{m:?}");
        assert!((m.time - 5.55).abs() < 1e-9, "{m:?}");
        assert_eq!(out.series.len(), 111 + 40);
        assert!(m.max_cte < 1e-12, "{m:?}");
        assert_eq!(m.goal_rotation_reversals, 0);
        // the row convention: row 0 at t = 0 with zero measured velocity and the first command
        let t = out.series.values(&signal::T);
        assert_eq!((t[0], t[1]), (0.0, 0.05));
        assert_eq!(out.series.values(&signal::V_MEASURED)[0], 0.0);
        assert_eq!(out.series.values(&signal::CMD_V)[0], 0.5);
        assert_eq!(out.series.values(&signal::V_MEASURED)[1], 0.5);
        // the settling rows carry zero commands, times t_goal + j·T_c
        let last = out.series.len() - 1;
        assert_eq!(out.series.values(&signal::CMD_V)[last], 0.0);
        assert!((t[last] - 7.55).abs() < 1e-9);
        // the ideal plant stops within the first substep of the zero command, at the mean of
        // 0.5 and 0 m/s over 0.01 s: 3.01 − 111 · 0.025 − 0.0025 = 0.2325 m short (to the
        // start's lag: the first substep also moves at the mean of 0 and 0.5 m/s, 2.5 mm the
        // law's k_x e_x then closes, to 4.4e-7 m by the goal)
        assert!((m.final_xy_error - 0.2325).abs() < 1e-6, "{m:?}");
        assert!(m.final_yaw_error.abs() < 1e-12);
    }

    #[test]
    fn delay_and_noise_are_deterministic_for_a_seed() {
        let run = lyapunov_run(straight(3.0), ResponsePreset::Legged.params());
        let a = run.run().unwrap();
        let b = run.run().unwrap();
        assert_eq!(a.series, b.series);
        assert_eq!(a.metrics, b.metrics);
        let m = a.metrics.unwrap();
        assert!(m.max_cte > 0.0 && m.max_cte < 0.5, "{m:?}");
    }

    #[test]
    fn a_fault_ends_the_run_failed_with_its_time() {
        // a start the law cannot take (not finite): its command is not finite, the step a
        // fault at t = 0, nothing sent on
        let mut run = lyapunov_run(straight(3.0), ResponsePreset::Ideal.params());
        run.start = Pose2::new(f64::NAN, 0.0, 0.0);
        let out = run.run().unwrap();
        let (t, f) = out.fault.unwrap();
        assert_eq!(t, 0.0);
        assert!(matches!(f, TrackerFault::NonFinite { .. }), "{f:?}");
        assert_eq!(out.series.len(), 0);
        let m = out.metrics.unwrap();
        assert!(!m.success && m.time == 0.0);
    }

    /// A remote that runs the run's own tracker and limits on what it is handed (the state,
    /// its own window, commands in flight and last command), as a controller node does.
    struct Mirror {
        tracker: AnyTracker,
        path: Path,
        goal: Pose2,
        limiter: CommandLimiter,
        window: LocalWindow,
        history: CommandHistory,
        last: Twist,
        asked: usize,
        observed: usize,
        stop_after: Option<usize>,
    }

    impl RemoteDriver for Mirror {
        fn command(&mut self, t: f64, state: &LaggedState) -> Option<Twist> {
            if self.stop_after == Some(self.asked) {
                return None;
            }
            self.asked += 1;
            let window = self.window.update(&self.path, state.pose.x, state.pose.y);
            let raw = self
                .tracker
                .command(&TrackerInput {
                    t,
                    pose: state.pose,
                    twist: state.measured,
                    path: &self.path,
                    window,
                    goal: self.goal,
                    last_command: self.last,
                    in_flight: &self.history,
                })
                .unwrap_or_default();
            let u = self.limiter.limit(&raw);
            self.history.push(t, u);
            self.last = u;
            Some(u)
        }

        fn observe(&mut self, _t: f64, _state: &LaggedState) {
            self.observed += 1;
        }
    }

    fn mirror(run: &PathRun, stop_after: Option<usize>) -> Mirror {
        let Driver::Tracker(t) = &run.driver else {
            panic!("a tracker run")
        };
        Mirror {
            tracker: (**t).clone(),
            path: run.path.clone(),
            goal: run.goal,
            limiter: CommandLimiter::new(run.limits, run.period).unwrap(),
            window: LocalWindow::new(),
            history: CommandHistory::with_capacity(64),
            last: Twist::default(),
            asked: 0,
            observed: 0,
            stop_after,
        }
    }

    #[test]
    fn a_remote_that_computes_the_driver_s_commands_gives_the_same_run() {
        // delay, lag, deadbands, noise: the remote's commands go through the same plant
        let run = lyapunov_run(straight(3.0), ResponsePreset::Legged.params());
        let own = run.run().unwrap();
        let mut remote = mirror(&run, None);
        let theirs = run.run_remote(&mut remote).unwrap();
        assert_eq!(own.series, theirs.series);
        assert_eq!(own.metrics, theirs.metrics);
        assert_eq!(own.state, theirs.state);
        let m = theirs.metrics.unwrap();
        assert!(m.success, "{m:?}");
        // asked at every tracking row; observed at the goal and after each of the 40
        // settling periods
        assert_eq!(remote.asked + 40, theirs.series.len());
        assert_eq!(remote.observed, 41);
    }

    #[test]
    fn a_remote_that_stops_interrupts_the_run() {
        let run = lyapunov_run(straight(3.0), ResponsePreset::Ideal.params());
        let mut remote = mirror(&run, Some(3));
        let e = run.run_remote(&mut remote).unwrap_err();
        assert!(
            matches!(e, SimError::Interrupted { time } if (time - 0.15).abs() < 1e-12),
            "{e:?}"
        );
    }

    #[test]
    fn open_loop_commands_for_a_duration() {
        let c = CommandTable::from_text("t,v,w\n0,0.5,0\n1,0,0\n", "cmd.csv").unwrap();
        let mut run = lyapunov_run(straight(3.0), ResponsePreset::Ideal.params());
        run.driver = Driver::OpenLoop(c);
        run.protocol = Protocol::Duration { periods: 40 };
        let out = run.run().unwrap();
        assert_eq!(out.series.len(), 41);
        assert!(out.metrics.is_none());
        // 20 periods at 0.5 m/s, then at rest: 0.5 m
        assert!((out.state.pose.x - 0.5).abs() < 1e-12, "{:?}", out.state);
        assert_eq!(run.driver.kind(), "open-loop");
    }
}
