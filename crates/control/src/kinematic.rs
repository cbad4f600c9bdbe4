//! The kinematic (outer) controller: Kanayama's tracking law (docs/control.md §1, paper eqs. 7, 8, 12).
//!
//! # The law
//!
//! With the tracked point's pose `(x, y, φ)` and the reference `(x_d, y_d, φ_d, v_d, ω_d)`, the
//! error in the robot frame is (eq. 7)
//!
//! ```text
//! e_x =  cos φ (x_d − x) + sin φ (y_d − y)
//! e_y = −sin φ (x_d − x) + cos φ (y_d − y)
//! e_φ = wrap(φ_d − φ) ∈ (−π, π]
//! ```
//!
//! and the velocity references are (eq. 12)
//!
//! ```text
//! v_ref = v_d cos e_φ + k_x e_x
//! ω_ref = ω_d + k_y v_d e_y + k_φ sin e_φ
//! ```
//!
//! # Why it converges
//!
//! For a unicycle that follows `(v_ref, ω_ref)` exactly, the errors obey
//! `ė_x = ω e_y − v + v_d cos e_φ`, `ė_y = −ω e_x + v_d sin e_φ`, `ė_φ = ω_d − ω`. The
//! Lyapunov function (eq. 8)
//!
//! ```text
//! V = ½ (e_x² + e_y²) + (1 − cos e_φ) / k_y
//! ```
//!
//! then has `V̇ = −k_x e_x² − (k_φ / k_y) sin² e_φ ≤ 0`: the `ω` terms cancel, and the
//! cross term `v_d e_y sin e_φ` is cancelled by the `k_y v_d e_y` term of `ω_ref`. This needs
//! `k_x, k_y, k_φ > 0`, which [`KinematicController::new`] enforces.

use crate::angle::{sin_cos, wrap_angle};
use crate::error::ControlError;
use crate::geometry::{Pose2, Twist};
use crate::trajectory::Reference;

/// The three gains of the kinematic law (with the `serde` feature: the keys `kx`, `ky`,
/// `kphi`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct KinematicGains {
    /// `k_x`, gain of the along-track error, 1/s
    pub kx: f64,
    /// `k_y`, gain of the cross-track error, rad/m²
    pub ky: f64,
    /// `k_φ`, gain of the heading error, 1/s
    pub kphi: f64,
}

impl KinematicGains {
    /// The paper's gains (Sec. IV): `k_x = 1.5`, `k_y = 20`, `k_φ = 50`.
    pub const PAPER: Self = Self {
        kx: 1.5,
        ky: 20.0,
        kphi: 50.0,
    };
}

impl Default for KinematicGains {
    fn default() -> Self {
        Self::PAPER
    }
}

/// The tracking error of a pose against a reference.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackingError {
    /// along-track error `e_x` (robot frame, forward), m
    pub e_x: f64,
    /// cross-track error `e_y` (robot frame, left), m
    pub e_y: f64,
    /// heading error `e_φ = wrap(φ_d − φ)`, rad, in (−π, π]
    pub e_phi: f64,
}

impl TrackingError {
    /// The error of `pose` against `reference` (eq. 7).
    ///
    /// # Example
    /// ```
    /// use fractrack_control::{kinematic::TrackingError, trajectory::Reference, Pose2};
    /// let reference = Reference { x: 1.0, y: 0.0, ..Default::default() };
    /// let e = TrackingError::of(&Pose2::new(0.0, 0.0, core::f64::consts::FRAC_PI_2), &reference);
    /// assert!((e.e_x).abs() < 1e-15 && (e.e_y + 1.0).abs() < 1e-15); // reference is to the right
    /// ```
    pub fn of(pose: &Pose2, reference: &Reference) -> Self {
        Self::of_with(pose, libm::sincos(pose.phi), reference)
    }

    /// [`TrackingError::of`] with `sin_cos_phi = libm::sincos(pose.phi)` given by the caller
    /// (who has it already): the same numbers bit for bit when it is that value.
    #[inline]
    pub fn of_with(pose: &Pose2, sin_cos_phi: (f64, f64), reference: &Reference) -> Self {
        let (s, c) = sin_cos_phi;
        let dx = reference.x - pose.x;
        let dy = reference.y - pose.y;
        Self {
            e_x: c * dx + s * dy,
            e_y: -s * dx + c * dy,
            e_phi: wrap_angle(reference.phi - pose.phi),
        }
    }

    /// The position error `e = sqrt(e_x² + e_y²)`, the distance between the tracked point and
    /// the reference (the metrics' `e`, docs/scenarios.md §4), m.
    pub fn distance(&self) -> f64 {
        libm::hypot(self.e_x, self.e_y)
    }

    /// The Lyapunov function `V = ½(e_x² + e_y²) + (1 − cos e_φ)/k_y` (eq. 8), m².
    pub fn lyapunov(&self, ky: f64) -> f64 {
        0.5 * (self.e_x * self.e_x + self.e_y * self.e_y) + (1.0 - libm::cos(self.e_phi)) / ky
    }
}

/// What the kinematic controller computes in one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct KinematicOutput {
    /// the tracking error in the robot frame
    pub error: TrackingError,
    /// the velocity references `(v_ref, ω_ref)` for the inner loop, m/s and rad/s
    pub reference: Twist,
}

/// Kanayama's kinematic tracking controller (stateless).
///
/// # Example
/// ```
/// use fractrack_control::{KinematicController, Pose2, trajectory::{Line, Trajectory}};
/// let k = KinematicController::default(); // k_x = 1.5, k_y = 20, k_φ = 50
/// let out = k.step(&Pose2::new(0.0, 0.0, 0.0), &Line::new().sample(0.0));
/// // on the line's start the only error is the heading, π/4
/// assert!((out.error.e_phi - core::f64::consts::FRAC_PI_4).abs() < 1e-15);
/// let v_d = 0.3 * 2f64.sqrt();
/// assert!((out.reference.v - v_d * out.error.e_phi.cos()).abs() < 1e-15);
/// assert!((out.reference.omega - 50.0 * out.error.e_phi.sin()).abs() < 1e-13);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct KinematicController {
    gains: KinematicGains,
}

impl KinematicController {
    /// A controller with the given gains; each must be > 0 and finite (error names `kx`, `ky`
    /// or `kphi` and the value).
    pub fn new(gains: KinematicGains) -> Result<Self, ControlError> {
        for (name, value) in [("kx", gains.kx), ("ky", gains.ky), ("kphi", gains.kphi)] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(ControlError::NonPositiveGain { name, value });
            }
        }
        Ok(Self { gains })
    }

    /// The gains.
    pub fn gains(&self) -> KinematicGains {
        self.gains
    }

    /// Errors and velocity references for the tracked point's `pose` and the `reference`
    /// (eqs. 7, 12). Pure, allocation-free, panic-free.
    pub fn step(&self, pose: &Pose2, reference: &Reference) -> KinematicOutput {
        self.step_with(pose, libm::sincos(pose.phi), reference)
    }

    /// [`KinematicController::step`] with `sin_cos_phi = libm::sincos(pose.phi)` given by the
    /// caller ([`TrackingError::of_with`]): the same numbers bit for bit when it is that value.
    #[inline]
    pub fn step_with(
        &self,
        pose: &Pose2,
        sin_cos_phi: (f64, f64),
        reference: &Reference,
    ) -> KinematicOutput {
        let error = TrackingError::of_with(pose, sin_cos_phi, reference);
        let g = &self.gains;
        // the heading error is small while tracking: its series (within 1 ulp of libm)
        let (s, c) = sin_cos(error.e_phi);
        let v = reference.v * c + g.kx * error.e_x;
        let omega = reference.omega + g.ky * reference.v * error.e_y + g.kphi * s;
        KinematicOutput {
            error,
            reference: Twist::new(v, omega),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The law is invariant under a rigid motion of the world frame (rotation by `a`,
        /// translation by `(tx, ty)`) applied to both the robot and the reference.
        #[test]
        fn invariant_under_rigid_motions(
            x in -5.0f64..5.0, y in -5.0f64..5.0, phi in -7.0f64..7.0,
            xd in -5.0f64..5.0, yd in -5.0f64..5.0, phid in -7.0f64..7.0,
            v in 0.0f64..2.0, w in -3.0f64..3.0,
            a in -4.0f64..4.0, tx in -3.0f64..3.0, ty in -3.0f64..3.0,
        ) {
            let k = KinematicController::default();
            let reference = Reference { x: xd, y: yd, phi: phid, v, omega: w, ..Default::default() };
            let out = k.step(&Pose2::new(x, y, phi), &reference);
            let (s, c) = (a.sin(), a.cos());
            let mv = |x: f64, y: f64| (c * x - s * y + tx, s * x + c * y + ty);
            let (x2, y2) = mv(x, y);
            let (xd2, yd2) = mv(xd, yd);
            let reference2 = Reference { x: xd2, y: yd2, phi: phid + a, ..reference };
            let out2 = k.step(&Pose2::new(x2, y2, phi + a), &reference2);
            prop_assert!((out.error.e_x - out2.error.e_x).abs() < 1e-9);
            prop_assert!((out.error.e_y - out2.error.e_y).abs() < 1e-9);
            prop_assert!((out.error.e_phi.sin() - out2.error.e_phi.sin()).abs() < 1e-9);
            prop_assert!((out.reference.v - out2.reference.v).abs() < 1e-8);
            prop_assert!((out.reference.omega - out2.reference.omega).abs() < 1e-7);
            let d = ((xd - x).powi(2) + (yd - y).powi(2)).sqrt();
            prop_assert!((out.error.distance() - d).abs() < 1e-12);
            prop_assert!(out.error.lyapunov(20.0) >= 0.0);
        }
    }

    #[test]
    fn rejects_non_positive_gains_by_name() {
        for (gains, name, value) in [
            (
                KinematicGains {
                    kx: 0.0,
                    ..KinematicGains::PAPER
                },
                "kx",
                0.0,
            ),
            (
                KinematicGains {
                    ky: -1.0,
                    ..KinematicGains::PAPER
                },
                "ky",
                -1.0,
            ),
            (
                KinematicGains {
                    kphi: f64::INFINITY,
                    ..KinematicGains::PAPER
                },
                "kphi",
                f64::INFINITY,
            ),
        ] {
            assert_eq!(
                KinematicController::new(gains),
                Err(ControlError::NonPositiveGain { name, value })
            );
        }
        assert!(matches!(
            KinematicController::new(KinematicGains {
                kx: f64::NAN,
                ..KinematicGains::PAPER
            }),
            Err(ControlError::NonPositiveGain { name: "kx", .. })
        ));
    }

    #[test]
    fn zero_error_gives_feed_forward() {
        let reference =
            Reference::from_derivatives(1.0, 2.0, 0.3, 0.4, 0.1, -0.2, 0.4f64.atan2(0.3));
        let k = KinematicController::default();
        let out = k.step(&reference.pose(), &reference);
        assert_eq!(
            out.error,
            TrackingError {
                e_x: 0.0,
                e_y: 0.0,
                e_phi: 0.0
            }
        );
        assert_eq!(out.reference, reference.twist());
    }

    #[test]
    fn heading_error_is_wrapped() {
        let reference = Reference {
            phi: 7.0,
            ..Default::default()
        };
        let e = TrackingError::of(&Pose2::new(0.0, 0.0, -0.2), &reference);
        assert!((e.e_phi - (7.2 - 2.0 * core::f64::consts::PI)).abs() < 1e-15);
    }
}
