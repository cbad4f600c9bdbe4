//! What the controller measures (docs/realistic.md §1): the plant's true pose and twist of P0
//! (the default, optionally with measurement noise), or wheel odometry.
//!
//! # Odometry
//!
//! Each wheel's encoder reports its spin angle `θ_i` (relative to the platform) quantised to
//! `N = counts_per_rev` counts per revolution, `c_i = ⌊θ_i N / 2π⌋`, held in a 64-bit counter
//! that wraps as a real encoder's does (`c_i mod 2⁶⁴`, two's complement: [`Encoders::count`]).
//! Every control period the wrapping count differences give the wheel rotations
//! `Δθ_i = 2π Δc_i / N` over the period just ended (exact while a wheel turns less than
//! `2⁶³` counts in one period, which `N ≤` [`MAX_COUNTS_PER_REV`] `= 2⁵³` makes `2¹⁰`
//! revolutions);
//! with the robot's **nominal** wheel radius `r` and half-track `b` (the `[robot]` section, what
//! the controller believes)
//!
//! ```text
//! Δs = r (Δθ_r + Δθ_l) / 2        Δφ = r (Δθ_r − Δθ_l) / (2 b)
//! v = Δs / dt                     ω = Δφ / dt
//! ```
//!
//! and the pose of P0 is dead-reckoned from the known start pose: along the arc of constant
//! curvature through `(Δs, Δφ)`,
//!
//! ```text
//! x += Δs/Δφ · (sin(φ + Δφ) − sin φ)     y −= Δs/Δφ · (cos(φ + Δφ) − cos φ)     φ += Δφ
//! ```
//!
//! (the midpoint rule `x += Δs cos(φ + Δφ/2)`, `y += Δs sin(φ + Δφ/2)` when `|Δφ| < 1e-6`,
//! where the arc's quotient loses its digits), as ROS's `diff_drive_controller` integrates its
//! odometry. Wheel slip (the wheel turns but its centre does not follow), a plant whose radius
//! or track differ from the nominal ones, and the quantisation all make the estimate drift, as
//! on a robot; the metrics always use the true pose.

use core::f64::consts::TAU;

use fractrack_control::{Pose2, Twist};

use crate::error::SimError;
use crate::sample::Measurement;

/// The largest `sensing.counts_per_rev`: `2⁵³`, the largest count that an `f64` (the
/// scale `θ N / 2π`) holds exactly. The count itself wraps ([`Encoders::count`]), so no
/// resolution and no run length saturates it.
pub const MAX_COUNTS_PER_REV: u64 = 1 << 53;

/// Checks `sensing.counts_per_rev`: from 1 to [`MAX_COUNTS_PER_REV`]; errors name the key.
pub fn check_counts_per_rev(n: u64) -> Result<(), SimError> {
    if n == 0 {
        return Err(SimError::InvalidParameter {
            name: "sensing.counts_per_rev".to_owned(),
            value: 0.0,
            requirement: "must be at least 1",
        });
    }
    if n > MAX_COUNTS_PER_REV {
        return Err(SimError::TooLarge {
            name: "sensing.counts_per_rev".to_owned(),
            value: n,
            limit: MAX_COUNTS_PER_REV,
            why: "2⁵³, the largest count a float holds exactly",
        });
    }
    Ok(())
}

/// How the controller measures the pose and twist of P0.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Sensing {
    /// the plant's true pose and twist (plus any measurement noise): the default
    #[default]
    Truth,
    /// dead reckoning from wheel encoders (plus any measurement noise)
    Odometry(Encoders),
}

/// Wheel encoders and the geometry the odometry assumes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Encoders {
    counts_per_rev: u64,
    wheel_radius: f64,
    half_track: f64,
}

impl Encoders {
    /// `counts_per_rev` counts per wheel revolution (1 to [`MAX_COUNTS_PER_REV`]) read with
    /// the nominal `wheel_radius` and `half_track` (m, > 0). Errors name the key.
    pub fn new(counts_per_rev: u64, wheel_radius: f64, half_track: f64) -> Result<Self, SimError> {
        check_counts_per_rev(counts_per_rev)?;
        crate::error::positive("robot.wheel_radius", wheel_radius)?;
        crate::error::positive("robot.half_track", half_track)?;
        Ok(Self {
            counts_per_rev,
            wheel_radius,
            half_track,
        })
    }

    /// Counts per wheel revolution.
    pub fn counts_per_rev(&self) -> u64 {
        self.counts_per_rev
    }

    /// The count of a wheel at spin angle `theta` (rad): `⌊θ N / 2π⌋` in a wrapping 64-bit
    /// counter (`mod 2⁶⁴`, two's complement), as a real encoder's counter wraps, so that the
    /// wrapping difference of two counts is the counts turned between them; a NaN angle
    /// counts 0, an infinite one saturates.
    #[inline]
    pub fn count(&self, theta: f64) -> i64 {
        /// 2⁶³ and 2⁶⁴
        const TWO_63: f64 = 9_223_372_036_854_775_808.0;
        const TWO_64: f64 = 2.0 * TWO_63;
        let c = libm::floor(theta * self.counts_per_rev as f64 / TAU);
        if (-TWO_63..TWO_63).contains(&c) || !c.is_finite() {
            c as i64
        } else {
            // |c| ≥ 2⁶³: an integer multiple of 2¹¹, so `%` (exact) and the sum below
            // (a multiple of 2¹¹ under 2⁶⁴) are exact
            let r = c % TWO_64;
            let r = if r < 0.0 { r + TWO_64 } else { r };
            (r as u64) as i64
        }
    }
}

/// The odometry of one run: the previous counts and the dead-reckoned pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Odometry {
    encoders: Encoders,
    dt: f64,
    last: Option<[i64; 2]>,
    pose: Pose2,
    twist: Twist,
    /// `libm::sincos(pose.phi)` when the last update computed it (the end of an arc)
    sin_cos: Option<(f64, f64)>,
}

impl Odometry {
    /// Starts at the known `initial` pose of P0, at rest, for control period `dt` (s).
    pub fn new(encoders: Encoders, initial: Pose2, dt: f64) -> Self {
        Self {
            encoders,
            dt,
            last: None,
            pose: initial,
            twist: Twist::default(),
            sin_cos: None,
        }
    }

    /// `libm::sincos` of the dead-reckoned heading, when the last [`Odometry::update`]
    /// computed it (it ended an arc at that heading), bit for bit; `None` otherwise.
    pub fn heading_sin_cos(&self) -> Option<(f64, f64)> {
        self.sin_cos
    }

    /// Reads the encoders at the wheel angles `[θ_r, θ_l]` (rad) of this control step and
    /// returns the dead-reckoned pose and twist of P0. The first call only latches the counts
    /// (the pose is the start pose, the twist zero). Allocation-free, panic-free.
    pub fn update(&mut self, angles: [f64; 2]) -> Measurement {
        let counts = [
            self.encoders.count(angles[0]),
            self.encoders.count(angles[1]),
        ];
        if let Some(last) = self.last {
            let per_count = TAU / self.encoders.counts_per_rev as f64;
            let r = self.encoders.wheel_radius;
            let dr = counts[0].wrapping_sub(last[0]) as f64 * per_count;
            let dl = counts[1].wrapping_sub(last[1]) as f64 * per_count;
            let ds = r * (dr + dl) / 2.0;
            let dphi = r * (dr - dl) / (2.0 * self.encoders.half_track);
            let phi = self.pose.phi;
            let (dx, dy) = if libm::fabs(dphi) < 1e-6 {
                self.sin_cos = None;
                let (s, c) = libm::sincos(phi + dphi / 2.0);
                (ds * c, ds * s)
            } else {
                let k = ds / dphi;
                // the previous arc's end is this one's start: the same angle, the same bits
                let (s0, c0) = self.sin_cos.unwrap_or_else(|| libm::sincos(phi));
                let (s1, c1) = libm::sincos(phi + dphi);
                self.sin_cos = Some((s1, c1));
                (k * (s1 - s0), -k * (c1 - c0))
            };
            self.pose = Pose2::new(self.pose.x + dx, self.pose.y + dy, phi + dphi);
            self.twist = Twist::new(ds / self.dt, dphi / self.dt);
        }
        self.last = Some(counts);
        Measurement {
            pose: self.pose,
            twist: self.twist,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_are_floored() {
        let e = Encoders::new(4, 0.1, 0.2).unwrap();
        assert_eq!(e.count(0.0), 0);
        assert_eq!(e.count(TAU / 4.0 - 1e-9), 0);
        assert_eq!(e.count(TAU / 4.0 + 1e-9), 1);
        assert_eq!(e.count(-1e-9), -1);
        assert_eq!(e.count(f64::NAN), 0);
        assert!(Encoders::new(0, 0.1, 0.2).is_err());
        assert!(Encoders::new(10, -0.1, 0.2).is_err());
    }

    #[test]
    fn counts_per_rev_is_bounded_and_the_count_wraps_instead_of_saturating() {
        let e = Encoders::new(MAX_COUNTS_PER_REV + 1, 0.1, 0.2)
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "sensing.counts_per_rev = 9007199254740993: must be at most 9007199254740992 (2⁵³, \
             the largest count a float holds exactly)"
        );
        let e = Encoders::new((1 << 63) - 1, 0.1, 0.2)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("sensing.counts_per_rev = 9223372036854775807"),
            "{e}"
        );
        // the largest resolution: after 2¹⁰ turns the count passes 2⁶³ and after 2¹¹ turns 2⁶⁴;
        // it wraps, and the odometry still measures every step
        let enc = Encoders::new(MAX_COUNTS_PER_REV, 0.1, 0.2).unwrap();
        assert_eq!(enc.count(TAU * 1024.0), i64::MIN);
        assert_eq!(enc.count(TAU * 2048.0), 0);
        assert_eq!(enc.count(TAU * 2048.0 + TAU / 4.0), 1 << 51);
        assert_eq!(enc.count(-TAU * 1025.0), i64::MAX - (1 << 53) + 1);
        let mut odo = Odometry::new(enc, Pose2::new(0.0, 0.0, 0.0), 1e-3);
        let step = 0.01;
        let start = TAU * 1023.99;
        odo.update([start, start]);
        let mut x = 0.0;
        for k in 1..=((TAU * 1.03 / step) as usize) {
            let theta = start + k as f64 * step;
            let m = odo.update([theta, theta]);
            let moved = m.pose.x - x;
            x = m.pose.x;
            assert!(
                (moved - 0.1 * step).abs() < 1e-9,
                "step {k} at θ = {theta}: {moved}"
            );
        }
        // the old saturating count stood still past 2⁶³
        assert!(
            (x - 0.1 * step * (TAU * 1.03 / step).floor()).abs() < 1e-6,
            "{x}"
        );
    }

    /// The arc's end sincos kept for the next arc's start (and handed to the controller) is
    /// `libm::sincos` of the heading bit for bit, through straight and turning stretches.
    #[test]
    fn the_kept_heading_sincos_is_the_headings() {
        let e = Encoders::new(20_000, 0.1, 0.25).unwrap();
        let mut odo = Odometry::new(e, Pose2::new(0.0, 0.0, 0.7), 1e-3);
        let mut kept = 0;
        for k in 0..=4000 {
            let t = k as f64 * 1e-3;
            // straight for a while (dφ = 0: no sincos kept), then turning both ways
            let (wr, wl) = if t < 1.0 {
                (5.0, 5.0)
            } else {
                (6.0 + 3.0 * libm::sin(3.0 * t), 4.0)
            };
            let m = odo.update([wr * t, wl * t]);
            if let Some(sc) = odo.heading_sin_cos() {
                kept += 1;
                let want = libm::sincos(m.pose.phi);
                assert_eq!(
                    (sc.0.to_bits(), sc.1.to_bits()),
                    (want.0.to_bits(), want.1.to_bits())
                );
            }
        }
        assert!(kept > 1000, "{kept}");
    }

    #[test]
    fn a_circle_is_dead_reckoned_exactly_by_the_arc() {
        // both wheels turn at constant rates: P0 moves on a circle, which the arc rule follows
        // up to the counts' rounding
        let (r, b, dt) = (0.1, 0.25, 0.01);
        let e = Encoders::new(1 << 40, r, b).unwrap();
        let mut odo = Odometry::new(e, Pose2::new(1.0, -2.0, 0.3), dt);
        let (wr, wl) = (6.0, 4.0); // rad/s
        let (v, w) = (r * (wr + wl) / 2.0, r * (wr - wl) / (2.0 * b));
        let mut m = odo.update([0.0, 0.0]);
        assert_eq!(m.twist, Twist::default());
        for k in 1..=500 {
            let t = k as f64 * dt;
            m = odo.update([wr * t, wl * t]);
        }
        let t = 5.0;
        let radius = v / w;
        let (x, y, phi) = (
            1.0 + radius * (libm::sin(0.3 + w * t) - libm::sin(0.3)),
            -2.0 - radius * (libm::cos(0.3 + w * t) - libm::cos(0.3)),
            0.3 + w * t,
        );
        assert!((m.pose.x - x).abs() < 1e-9, "{} {x}", m.pose.x);
        assert!((m.pose.y - y).abs() < 1e-9);
        assert!((m.pose.phi - phi).abs() < 1e-9);
        assert!((m.twist.v - v).abs() < 1e-8 && (m.twist.omega - w).abs() < 1e-8);
    }
}
