//! The robot's planar quantities as types, in SI units.
//!
//! World frame `(X, Y)`; body frame `x_b` forward, `y_b` left, `z` up; heading `phi` from `X`
//! to `x_b`, counter-clockwise positive (docs/model.md §2).

/// A planar pose: position of a point of the robot in the world frame and the heading.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Pose2 {
    /// world-frame X coordinate, m
    pub x: f64,
    /// world-frame Y coordinate, m
    pub y: f64,
    /// heading, angle from X to the body's forward axis, counter-clockwise positive, rad
    pub phi: f64,
}

impl Pose2 {
    /// A pose from its coordinates.
    ///
    /// # Example
    /// ```
    /// use fractrack_control::Pose2;
    /// let p = Pose2::new(1.0, 2.0, 0.5);
    /// assert_eq!(p.y, 2.0);
    /// ```
    pub const fn new(x: f64, y: f64, phi: f64) -> Self {
        Self { x, y, phi }
    }
}

/// A unicycle twist: body-frame forward speed and yaw rate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Twist {
    /// forward speed along the body's x axis, m/s
    pub v: f64,
    /// yaw rate, counter-clockwise positive, rad/s
    pub omega: f64,
}

impl Twist {
    /// A twist from forward speed (m/s) and yaw rate (rad/s).
    pub const fn new(v: f64, omega: f64) -> Self {
        Self { v, omega }
    }
}

/// The two drive torques, acting between the platform and each wheel about the axle; positive
/// drives the wheel forward.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct WheelTorques {
    /// right wheel torque `tau_r`, N·m
    pub right: f64,
    /// left wheel torque `tau_l`, N·m
    pub left: f64,
}

impl WheelTorques {
    /// Torques from `(tau_r, tau_l)`, N·m.
    pub const fn new(right: f64, left: f64) -> Self {
        Self { right, left }
    }
}
