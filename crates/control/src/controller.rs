//! The two-loop tracking controller (paper Fig. 2): the kinematic outer loop turns the pose
//! error into velocity references, the dynamic inner loop turns the velocity errors into wheel
//! torques.
//!
//! ```text
//!   reference ──▶ KinematicController ──(v_ref, ω_ref)──▶ InnerLoop ──(τ_r, τ_l)──▶ plant
//!   (x_d, y_d, φ_d, v_d, ω_d)    ▲                           ▲
//!                                └── pose of the tracked point └── measured (v, ω)
//! ```

use crate::command_limits::{CommandLimiter, CommandLimits};
use crate::error::ControlError;
use crate::geometry::{Pose2, Twist};
use crate::inner::{InnerLoop, InnerOutput};
use crate::kinematic::{KinematicController, TrackingError};
use crate::trajectory::Reference;

/// What a controller reports at one step: the torques and, for recorders and figures, how
/// it got them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlOutput {
    /// the tracked point's error in the robot frame (`e_x`, `e_y` in m, `e_φ` in rad)
    pub error: TrackingError,
    /// the velocity references `(v_ref, ω_ref)` of the outer loop that the inner loop
    /// tracks (after the command limits, if any), m/s and rad/s
    pub reference: Twist,
    /// the inner loop's step: the wheel torques (N·m) to hold over `[t_k, t_{k+1})`, the
    /// velocity errors (m/s, rad/s), the channel commands (N·m), the gains, and the flags of
    /// the torque limit, the anti-windup and the scheduler (see [`InnerOutput`])
    pub inner: InnerOutput,
}

/// A tracking controller: one call per control period.
///
/// `step` is allocation-free, panic-free and takes bounded time; `reset` returns the controller
/// to the state it had when built.
pub trait Controller {
    /// The torques at time `t` (s) for the measured `pose` of P0 (the axle midpoint; heading
    /// unwrapped) and body `twist` (`v` in m/s, `ω` in rad/s), tracking `reference`.
    fn step(&mut self, t: f64, pose: &Pose2, twist: &Twist, reference: &Reference)
    -> ControlOutput;
    /// [`Controller::step`] with `sin_cos_phi`, if given, `libm::sincos(pose.phi)` computed
    /// by the caller already (the simulator, from the true heading, when the measured one is
    /// that value): the same output bit for bit. By default it is ignored.
    fn step_with_heading(
        &mut self,
        t: f64,
        pose: &Pose2,
        sin_cos_phi: Option<(f64, f64)>,
        twist: &Twist,
        reference: &Reference,
    ) -> ControlOutput {
        let _ = sin_cos_phi;
        self.step(t, pose, twist, reference)
    }
    /// Back to the state after construction.
    fn reset(&mut self);
}

/// Which point of the robot the kinematic loop tracks (docs/control.md §1).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "kebab-case", deny_unknown_fields)
)]
pub enum TrackingPoint {
    /// the axle midpoint P0, the point the unicycle law is exact for (default)
    #[default]
    AxleMidpoint,
    /// the platform's centre of mass G, `a` metres behind P0 along the heading
    /// (`G = P0 − a·(cos φ, sin φ)`, docs/model.md §2; `a` is the controller's belief of it)
    CenterOfMass {
        /// axle midpoint ahead of the CoM along the body x axis (signed), m
        a: f64,
    },
}

impl TrackingPoint {
    /// The default CoM offset of the robot (docs/model.md §9), m.
    pub const DEFAULT_A: f64 = 0.05;

    /// The pose of the tracked point for the pose of P0.
    pub fn from_p0(&self, p0: &Pose2) -> Pose2 {
        match *self {
            Self::AxleMidpoint => *p0,
            Self::CenterOfMass { .. } => self.from_p0_with(p0, libm::sincos(p0.phi)),
        }
    }

    /// [`TrackingPoint::from_p0`] with `sin_cos_phi = libm::sincos(p0.phi)` given by the
    /// caller: the same pose bit for bit when it is that value. The tracked point has P0's
    /// heading, so the same sine and cosine serve its tracking error.
    #[inline]
    pub fn from_p0_with(&self, p0: &Pose2, (s, c): (f64, f64)) -> Pose2 {
        match *self {
            Self::AxleMidpoint => *p0,
            Self::CenterOfMass { a } => Pose2::new(p0.x - a * c, p0.y - a * s, p0.phi),
        }
    }
}

/// The two-loop controller: [`KinematicController`] outside, [`InnerLoop`] inside.
///
/// # Example
/// ```
/// use fractrack_control::{
///     Controller, InnerLoop, KinematicController, Pose2, Preset, TrackingPoint, Twist,
///     TwoLoopController, trajectory::{Circle, Trajectory},
/// };
/// let inner = InnerLoop::builder(Preset::Pid).dt(0.001).build().unwrap();
/// let mut c = TwoLoopController::new(KinematicController::default(), inner, TrackingPoint::default())
///     .unwrap();
/// let reference = Circle::default().sample(0.0);
/// let out = c.step(0.0, &Pose2::default(), &Twist::default(), &reference);
/// assert!(out.inner.torques.right.is_finite() && out.inner.torques.left.is_finite());
/// assert_eq!(out.error.e_y, -1.0); // the circle starts 1 m to the right of the robot
/// ```
#[derive(Debug, Clone)]
pub struct TwoLoopController {
    outer: KinematicController,
    inner: InnerLoop,
    point: TrackingPoint,
    limiter: Option<CommandLimiter>,
}

impl TwoLoopController {
    /// Composes the loops; a `CenterOfMass` offset `a` must be finite (error names `a`).
    pub fn new(
        outer: KinematicController,
        inner: InnerLoop,
        point: TrackingPoint,
    ) -> Result<Self, ControlError> {
        if let TrackingPoint::CenterOfMass { a } = point {
            if !a.is_finite() {
                return Err(ControlError::NonFiniteParameter {
                    name: "a",
                    value: a,
                });
            }
        }
        Ok(Self {
            outer,
            inner,
            point,
            limiter: None,
        })
    }

    /// The same controller with kinematic command limits between the loops
    /// ([`CommandLimiter`] at the inner loop's control period; none when every bound is
    /// `None`). Errors name the bad bound.
    pub fn with_command_limits(mut self, limits: CommandLimits) -> Result<Self, ControlError> {
        self.limiter = if limits.is_none() {
            None
        } else {
            Some(CommandLimiter::new(limits, self.inner.dt())?)
        };
        Ok(self)
    }

    /// The kinematic command limits, if any.
    pub fn command_limits(&self) -> Option<CommandLimits> {
        self.limiter.map(|l| l.limits())
    }

    /// The outer loop.
    pub fn outer(&self) -> &KinematicController {
        &self.outer
    }

    /// The inner loop.
    pub fn inner(&self) -> &InnerLoop {
        &self.inner
    }

    /// The tracked point.
    pub fn tracking_point(&self) -> TrackingPoint {
        self.point
    }
}

impl Controller for TwoLoopController {
    fn step(
        &mut self,
        t: f64,
        pose: &Pose2,
        twist: &Twist,
        reference: &Reference,
    ) -> ControlOutput {
        self.step_with_heading(t, pose, None, twist, reference)
    }

    /// One sine and cosine of the measured heading per step (the given one, or libm's): the
    /// tracked point's pose and its tracking error both take it (the tracked point has P0's
    /// heading).
    #[inline]
    fn step_with_heading(
        &mut self,
        _t: f64,
        pose: &Pose2,
        sin_cos_phi: Option<(f64, f64)>,
        twist: &Twist,
        reference: &Reference,
    ) -> ControlOutput {
        let sin_cos_phi = sin_cos_phi.unwrap_or_else(|| libm::sincos(pose.phi));
        let tracked = self.point.from_p0_with(pose, sin_cos_phi);
        let outer = self.outer.step_with(&tracked, sin_cos_phi, reference);
        let commanded = match &mut self.limiter {
            Some(l) => l.limit(&outer.reference),
            None => outer.reference,
        };
        ControlOutput {
            error: outer.error,
            reference: commanded,
            inner: self.inner.step(&commanded, twist),
        }
    }

    fn reset(&mut self) {
        self.inner.reset();
        if let Some(l) = &mut self.limiter {
            l.reset();
        }
    }
}
