//! Regulated Pure Pursuit (`kind = "rpp"`, docs/trackers/rpp.md): Nav2's
//! `nav2_regulated_pure_pursuit_controller` without its costmap features (no obstacles here).
//!
//! Every control period, from the measured pose `(x, y, φ)` and twist `(v_m, ω_m)`:
//!
//! 1. **Prediction** (`latency_compensation.enabled`, [`latency`]): the pose and twist when a
//!    command sent now takes effect replace the measured ones below (the *tracking* pose and
//!    twist), and the local path starts at its pose closest to the predicted position.
//! 2. **Lookahead**: `L = lookahead_dist`, or `clamp(|v| · lookahead_time, min_lookahead_dist,
//!    max_lookahead_dist)` with `use_velocity_scaled_lookahead_dist` (`v` the tracking speed);
//!    the lookahead point `(x_L, y_L)` and `κ = 2 y_L / (x_L² + y_L²)` (crate::lookahead).
//! 3. **Rotate to the goal heading** (`use_rotate_to_heading`) once the measured position has
//!    come within `xy_goal_tolerance` of the goal while the local path reaches the path's last
//!    pose (as Nav2's carrot can be the goal only then; a path passing near its own goal
//!    earlier does not stop the robot there), and from then on (Nav2's stateful
//!    `SimpleGoalChecker`): `v = 0` and `ω` turns by `wrap(φ_goal − φ_tracking)`
//!    ([`regulation::rotate_to_heading`]).
//! 4. **Rotate to the path** (`use_rotate_to_heading`) when the lookahead point's bearing
//!    `|atan2(y_L, x_L)| > rotate_to_heading_min_angle`: `v = 0` and `ω` turns by that bearing.
//! 5. Else **regulated pursuit**: `v = max_linear_vel`, curvature regulation
//!    (`use_regulated_linear_velocity_scaling`), `v ← max(v, regulated_linear_scaling_min_speed)`,
//!    the approach scaling on the remaining local path, `v ← clamp(v, 0, max_linear_vel)`, and
//!    `ω = v κ` ([`regulation`]).
//! 6. **Shaping** (`latency_compensation.invert_actuation` or `use_lead_compensation`): the
//!    desired `(v, ω)` becomes the command that achieves it on the modelled robot ([`latency`]).
//!
//! The tracker keeps between periods: whether the goal's position was reached, the last desired
//! `(v, ω)` (the base of a rotation's ramp under compensation) and the deadband modulator's
//! carried error. [`RppParams::nav2_benchmark`] gives the six configurations of Nav2's latency
//! benchmark by name.

pub mod latency;
pub mod regulation;

use fractrack_control::{Pose2, Twist, wrap_angle};

use crate::error::{TrackerError, TrackerFault};
use crate::history::CommandHistory;
use crate::lookahead;
use crate::pure_pursuit::{non_negative, positive, validate_lookahead};
use crate::response::ResponseParams;
use crate::tracker::{Tracker, TrackerContext, TrackerInput, Window, finite_command};

pub use latency::{DeadbandModulator, LatencyCompensation};

/// The names of Nav2's latency-benchmark configurations ([`RppParams::nav2_benchmark`]), in
/// its order.
pub const NAV2_BENCHMARK: [&str; 6] = [
    "baseline",
    "predict",
    "predict+invert",
    "baseline_L0.3",
    "comp_L0.3",
    "comp_L0.45_d-30%",
];

/// The parameters of RPP, with Nav2's names and defaults (`parameter_handler.cpp`, README);
/// the latency compensation's under `latency_compensation` (`[tracker.latency_compensation]`,
/// Nav2's dotted `latency_compensation.*`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct RppParams {
    /// the forward speed before regulation, m/s (> 0; Nav2 `max_linear_vel`, default 0.5)
    pub max_linear_vel: f64,
    /// the bound on a shaped yaw-rate command (`max(|ω|, max_angular_vel) / g`), rad/s (> 0;
    /// Nav2 `max_angular_vel`, default 2.5)
    pub max_angular_vel: f64,
    /// the lookahead distance, m (> 0; Nav2 `lookahead_dist`, default 0.6)
    pub lookahead_dist: f64,
    /// the smallest velocity-scaled lookahead, m (> 0; Nav2 `min_lookahead_dist`, default 0.3)
    pub min_lookahead_dist: f64,
    /// the largest velocity-scaled lookahead, m (≥ `min_lookahead_dist`; Nav2
    /// `max_lookahead_dist`, default 0.9)
    pub max_lookahead_dist: f64,
    /// the time the speed is projected over for a scaled lookahead, s (> 0; Nav2
    /// `lookahead_time`, default 1.5)
    pub lookahead_time: f64,
    /// whether the lookahead scales with the speed (Nav2
    /// `use_velocity_scaled_lookahead_dist`, default false)
    pub use_velocity_scaled_lookahead_dist: bool,
    /// whether the speed is regulated by the curvature (Nav2
    /// `use_regulated_linear_velocity_scaling`, default true)
    pub use_regulated_linear_velocity_scaling: bool,
    /// the turning radius below which the speed scales by `r / r_min`, m (> 0; Nav2
    /// `regulated_linear_scaling_min_radius`, default 0.9)
    pub regulated_linear_scaling_min_radius: f64,
    /// the least regulated speed, m/s (≥ 0; Nav2 `regulated_linear_scaling_min_speed`,
    /// default 0.25)
    pub regulated_linear_scaling_min_speed: f64,
    /// the least speed of the approach scaling, m/s (≥ 0; Nav2
    /// `min_approach_linear_velocity`, default 0.05)
    pub min_approach_linear_velocity: f64,
    /// the remaining local-path length below which the approach scaling acts, m (> 0; Nav2
    /// `approach_velocity_scaling_dist`, default 0.6)
    pub approach_velocity_scaling_dist: f64,
    /// whether to rotate in place to the path's heading and the goal's (Nav2
    /// `use_rotate_to_heading`, default true)
    pub use_rotate_to_heading: bool,
    /// the bearing of the lookahead point above which the robot rotates in place, rad (in
    /// [0, π]; Nav2 `rotate_to_heading_min_angle`, default 0.785)
    pub rotate_to_heading_min_angle: f64,
    /// the yaw rate of a rotation in place, rad/s (> 0; Nav2 `rotate_to_heading_angular_vel`,
    /// default 1.8)
    pub rotate_to_heading_angular_vel: f64,
    /// the angular acceleration of a rotation in place, rad/s² (> 0; Nav2 `max_angular_accel`,
    /// default 3.2)
    pub max_angular_accel: f64,
    /// the distance to the goal below which the rotation to its heading starts, m (≥ 0; Nav2's
    /// `SimpleGoalChecker` `xy_goal_tolerance`, default 0.25)
    pub xy_goal_tolerance: f64,
    /// the latency compensation (Nav2 `latency_compensation.*`)
    pub latency_compensation: LatencyCompensation,
}

impl Default for RppParams {
    fn default() -> Self {
        Self {
            max_linear_vel: 0.5,
            max_angular_vel: 2.5,
            lookahead_dist: 0.6,
            min_lookahead_dist: 0.3,
            max_lookahead_dist: 0.9,
            lookahead_time: 1.5,
            use_velocity_scaled_lookahead_dist: false,
            use_regulated_linear_velocity_scaling: true,
            regulated_linear_scaling_min_radius: 0.9,
            regulated_linear_scaling_min_speed: 0.25,
            min_approach_linear_velocity: 0.05,
            approach_velocity_scaling_dist: 0.6,
            use_rotate_to_heading: true,
            rotate_to_heading_min_angle: 0.785,
            rotate_to_heading_angular_vel: 1.8,
            max_angular_accel: 3.2,
            xy_goal_tolerance: 0.25,
            latency_compensation: LatencyCompensation::default(),
        }
    }
}

impl RppParams {
    /// Checks every parameter; the error names the key and the value.
    pub fn validate(&self) -> Result<(), TrackerError> {
        positive("max_linear_vel", self.max_linear_vel)?;
        positive("max_angular_vel", self.max_angular_vel)?;
        validate_lookahead(
            self.lookahead_dist,
            self.lookahead_time,
            self.min_lookahead_dist,
            self.max_lookahead_dist,
        )?;
        positive(
            "regulated_linear_scaling_min_radius",
            self.regulated_linear_scaling_min_radius,
        )?;
        non_negative(
            "regulated_linear_scaling_min_speed",
            self.regulated_linear_scaling_min_speed,
        )?;
        non_negative(
            "min_approach_linear_velocity",
            self.min_approach_linear_velocity,
        )?;
        positive(
            "approach_velocity_scaling_dist",
            self.approach_velocity_scaling_dist,
        )?;
        let a = self.rotate_to_heading_min_angle;
        if !(a.is_finite() && (0.0..=core::f64::consts::PI).contains(&a)) {
            return Err(TrackerError::Parameter {
                key: "rotate_to_heading_min_angle",
                value: a,
                expected: "must be in [0, π]",
            });
        }
        positive(
            "rotate_to_heading_angular_vel",
            self.rotate_to_heading_angular_vel,
        )?;
        positive("max_angular_accel", self.max_angular_accel)?;
        non_negative("xy_goal_tolerance", self.xy_goal_tolerance)?;
        self.latency_compensation.validate()
    }

    /// The configuration of Nav2's latency benchmark named `name` ([`NAV2_BENCHMARK`]; its
    /// `test/test_latency_benchmark.cpp`), on top of the defaults, the model being the plant's:
    ///
    /// | name | lookahead, m | prediction | inverted actuation | modelled delay |
    /// |---|---|---|---|---|
    /// | `baseline` | 0.6 | no | no | |
    /// | `predict` | 0.6 | yes | no | the plant's |
    /// | `predict+invert` | 0.6 | yes | yes | the plant's |
    /// | `baseline_L0.3` | 0.3 | no | no | |
    /// | `comp_L0.3` | 0.3 | yes | yes | the plant's |
    /// | `comp_L0.45_d-30%` | 0.45 | yes | yes | 0.7 × the plant's |
    ///
    /// # Example
    /// ```
    /// use fractrack_trackers::rpp::RppParams;
    /// let p = RppParams::nav2_benchmark("comp_L0.45_d-30%").unwrap();
    /// assert_eq!(p.lookahead_dist, 0.45);
    /// assert!(p.latency_compensation.invert_actuation);
    /// assert_eq!(RppParams::nav2_benchmark("comp+lead"), None);
    /// ```
    pub fn nav2_benchmark(name: &str) -> Option<Self> {
        let (lookahead, enabled, invert, delay_error) = match name {
            "baseline" => (0.6, false, false, 1.0),
            "predict" => (0.6, true, false, 1.0),
            "predict+invert" => (0.6, true, true, 1.0),
            "baseline_L0.3" => (0.3, false, false, 1.0),
            "comp_L0.3" => (0.3, true, true, 1.0),
            "comp_L0.45_d-30%" => (0.45, true, true, 0.7),
            _ => return None,
        };
        Some(Self {
            lookahead_dist: lookahead,
            latency_compensation: LatencyCompensation {
                enabled,
                invert_actuation: invert,
                delay_error,
                ..LatencyCompensation::default()
            },
            ..Self::default()
        })
    }

    /// The lookahead distance at the (tracking) forward speed `v` (m/s), m.
    pub fn lookahead(&self, v: f64) -> f64 {
        if self.use_velocity_scaled_lookahead_dist {
            lookahead::scaled_distance(
                v,
                self.lookahead_time,
                self.min_lookahead_dist,
                self.max_lookahead_dist,
            )
        } else {
            self.lookahead_dist
        }
    }
}

/// What RPP decided in a period (for tests and diagnostics).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Mode {
    /// regulated pursuit of the lookahead point
    #[default]
    Pursuit,
    /// rotating in place to the path's heading
    RotateToPath,
    /// rotating in place to the goal's heading
    RotateToGoal,
}

/// The Regulated Pure Pursuit tracker (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Rpp {
    params: RppParams,
    /// the latency compensation's model of the robot's response
    model: ResponseParams,
    period: f64,
    reached_xy: bool,
    last_desired: Twist,
    modulator: DeadbandModulator,
    mode: Mode,
}

impl Rpp {
    /// The tracker with `params` (checked here), the period and the plant's response (the
    /// model's defaults) from `ctx`.
    pub fn new(params: RppParams, ctx: &TrackerContext) -> Result<Self, TrackerError> {
        params.validate()?;
        positive("period", ctx.period)?;
        let model = params.latency_compensation.model(ctx.response);
        model.validate()?;
        if params.latency_compensation.enabled {
            model.check_prediction(
                model.angular.delay,
                ctx.period,
                "latency_compensation.angular_delay",
            )?;
        }
        Ok(Self {
            params,
            model,
            period: ctx.period,
            reached_xy: false,
            last_desired: Twist::default(),
            modulator: DeadbandModulator::default(),
            mode: Mode::Pursuit,
        })
    }

    /// Its parameters.
    pub fn params(&self) -> &RppParams {
        &self.params
    }

    /// The latency compensation's model of the response (used when enabled).
    pub fn model(&self) -> &ResponseParams {
        &self.model
    }

    /// What the last period decided.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The history capacity the prediction needs ([`CommandHistory::capacity_for`] of the
    /// model's larger delay): the executor's history of commands in flight should hold at least
    /// this many.
    pub fn history_capacity(&self) -> usize {
        CommandHistory::capacity_for(self.model.max_delay(), self.period)
    }

    fn compensating(&self) -> bool {
        self.params.latency_compensation.enabled
    }

    /// The window clamped into the path (`start < end ≤ n − 1`).
    fn clamp_window(window: Window, n: usize) -> Window {
        let end = window.end.min(n.saturating_sub(1));
        let start = window.start.min(end.saturating_sub(1));
        Window { start, end }
    }

    fn rotate(&self, angle: f64, base_rate: f64, omega_p: f64) -> f64 {
        let tau = if self.compensating() {
            self.model.angular.time_constant
        } else {
            0.0
        };
        regulation::rotate_to_heading(
            angle,
            self.params.rotate_to_heading_angular_vel,
            self.params.max_angular_accel,
            self.period,
            base_rate,
            tau,
            omega_p,
        )
    }

    /// The desired `(v, ω)` shaped into the command (module docs, step 6).
    fn shape(&mut self, desired: Twist, predicted: Twist) -> Twist {
        let lc = self.params.latency_compensation;
        if !(lc.enabled && (lc.use_lead_compensation || lc.invert_actuation)) {
            return desired;
        }
        let (lin, ang) = (self.model.linear, self.model.angular);
        let mut v = latency::shape_command(
            desired.v,
            predicted.v,
            &lin,
            self.period.max(lin.time_constant),
            lc.use_lead_compensation,
            lc.invert_actuation,
            false,
        );
        let mut w = latency::shape_command(
            desired.omega,
            predicted.omega,
            &ang,
            self.period.max(ang.time_constant),
            lc.use_lead_compensation,
            lc.invert_actuation,
            true,
        );
        if lc.invert_actuation {
            v = self.modulator.modulate(v, lin.deadband);
            w = latency::round_to_deadband(w, ang.deadband);
        }
        let (gl, ga) = if lc.invert_actuation {
            (lin.gain, ang.gain)
        } else {
            (1.0, 1.0)
        };
        let v_limit = desired.v.abs().max(self.params.max_linear_vel) / gl;
        let w_limit = desired.omega.abs().max(self.params.max_angular_vel) / ga;
        Twist::new(
            lookahead::bound(v, -v_limit, v_limit),
            lookahead::bound(w, -w_limit, w_limit),
        )
    }
}

impl Tracker for Rpp {
    fn command(&mut self, input: &TrackerInput<'_>) -> Result<Twist, TrackerFault> {
        let path = input.path;
        let poses = path.poses();
        let s = path.arc_lengths();
        let mut window = Self::clamp_window(input.window, poses.len());

        // 1. the tracking pose and twist
        let (track_pose, track_twist): (Pose2, Twist) = if self.compensating() {
            let (p, tw) = latency::predict(
                &self.model,
                input.pose,
                input.twist,
                input.in_flight,
                input.t,
                self.period,
            );
            window.start = latency::prune(path, window, input.pose, p);
            (p, tw)
        } else {
            (input.pose, input.twist)
        };
        let local = poses.get(window.start..=window.end).unwrap_or(poses);

        // 2. the lookahead point and its curvature
        let l = self.params.lookahead(track_twist.v);
        let carrot = lookahead::lookahead_point(track_pose, local, l).unwrap_or_default();
        let kappa = carrot.curvature();

        // the base of a rotation's ramp: the last desired rate under compensation (the
        // measured one lags behind it), else the measured
        let base_rate = if self.compensating() {
            self.last_desired.omega
        } else {
            track_twist.omega
        };

        // 3. the goal's position reached (stateful, on the measured pose), once the local
        // path reaches the path's last pose: a path that passes near its own goal earlier
        // (a closed or nearly closed one: the warehouse path of studies/fair passes 8 mm from it
        // just after its first corner) does not stop the robot there
        let goal = input.goal;
        let goal_in_view = input.window.end + 1 >= input.path.len();
        if self.params.use_rotate_to_heading && !self.reached_xy && goal_in_view {
            let d = libm::hypot(input.pose.x - goal.x, input.pose.y - goal.y);
            self.reached_xy = d <= self.params.xy_goal_tolerance;
        }

        let desired = if self.params.use_rotate_to_heading && self.reached_xy {
            self.mode = Mode::RotateToGoal;
            let angle = wrap_angle(goal.phi - track_pose.phi);
            Twist::new(0.0, self.rotate(angle, base_rate, track_twist.omega))
        } else if self.params.use_rotate_to_heading
            && carrot.bearing().abs() > self.params.rotate_to_heading_min_angle
        {
            // 4. rotate to the path
            self.mode = Mode::RotateToPath;
            Twist::new(
                0.0,
                self.rotate(carrot.bearing(), base_rate, track_twist.omega),
            )
        } else {
            // 5. regulated pursuit
            self.mode = Mode::Pursuit;
            let p = &self.params;
            let mut v = p.max_linear_vel;
            if p.use_regulated_linear_velocity_scaling {
                v = regulation::curvature_constraint(
                    v,
                    kappa,
                    p.regulated_linear_scaling_min_radius,
                );
            }
            v = v.max(p.regulated_linear_scaling_min_speed);
            let remaining = s.get(window.end).copied().unwrap_or(0.0)
                - s.get(window.start).copied().unwrap_or(0.0);
            let last = local.last().copied().unwrap_or(goal);
            let to_end = libm::hypot(last.x - track_pose.x, last.y - track_pose.y);
            v = regulation::approach_velocity_constraint(
                v,
                remaining,
                to_end,
                p.min_approach_linear_velocity,
                p.approach_velocity_scaling_dist,
            );
            v = lookahead::bound(v.abs(), 0.0, p.max_linear_vel);
            Twist::new(v, v * kappa)
        };

        // 6. shaping
        let command = self.shape(desired, track_twist);
        self.last_desired = desired;
        finite_command(command)
    }

    fn reset(&mut self) {
        self.reached_xy = false;
        self.last_desired = Twist::default();
        self.modulator.reset();
        self.mode = Mode::Pursuit;
    }

    fn history_capacity(&self) -> usize {
        Rpp::history_capacity(self)
    }

    fn kind(&self) -> &'static str {
        "rpp"
    }
}
