//! The paper's Lyapunov law as a tracker (`kind = "lyapunov"`, docs/trackers.md §4, the law of
//! docs/control.md §1).
//!
//! At a control instant `t` the reference is the point at arc length `v_d t` along the path
//! ([`Path::reference_at`](crate::Path::reference_at)): pose `(x_r, y_r, φ_r)`, speed `v_r`
//! and yaw rate `ω_r = κ_r v_r`. It becomes the trajectory sample the law takes,
//!
//! ```text
//! ẋ_d = v_r cos φ_r,   ẏ_d = v_r sin φ_r,   ẍ_d = −v_r ω_r sin φ_r,   ÿ_d = v_r ω_r cos φ_r
//! ```
//!
//! (a unicycle moving at `(v_r, ω_r)` along the path), and the command is the law's velocity
//! reference (control.md eq. 12): `v = v_r cos e_φ + k_x e_x`, `ω = ω_r + k_y v_r e_y + k_φ sin
//! e_φ`, with the errors of eq. 7 in the robot frame. Past the end of the path `v_r = ω_r = 0`:
//! the law pulls the robot onto the last pose with `k_x e_x` and `k_φ sin e_φ` alone.

use fractrack_control::trajectory::Reference;
use fractrack_control::{KinematicController, KinematicGains, Twist};

use crate::error::{TrackerError, TrackerFault};
use crate::path::TimedReference;
use crate::tracker::{Tracker, TrackerContext, TrackerInput, finite_command};

/// The law's gains (the scenario keys `kx`, `ky`, `kphi` of `[tracker]`; defaults the paper's,
/// Sec. IV).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct LyapunovParams {
    /// `k_x`, gain of the along-track error, 1/s (> 0; default 1.5, the paper's)
    pub kx: f64,
    /// `k_y`, gain of the cross-track error, rad/m² (> 0; default 20, the paper's)
    pub ky: f64,
    /// `k_φ`, gain of the heading error, 1/s (> 0; default 50, the paper's)
    pub kphi: f64,
}

impl Default for LyapunovParams {
    fn default() -> Self {
        let g = KinematicGains::PAPER;
        Self {
            kx: g.kx,
            ky: g.ky,
            kphi: g.kphi,
        }
    }
}

impl LyapunovParams {
    /// Checks every gain (> 0 and finite); the error names the key and the value.
    pub fn validate(&self) -> Result<(), TrackerError> {
        for (key, value) in [("kx", self.kx), ("ky", self.ky), ("kphi", self.kphi)] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(TrackerError::Parameter {
                    key,
                    value,
                    expected: "must be > 0 and finite",
                });
            }
        }
        Ok(())
    }
}

/// The trajectory sample of the reference point moving along the path (module docs).
pub fn trajectory_reference(r: &TimedReference) -> Reference {
    let (s, c) = libm::sincos(r.pose.phi);
    let (v, omega) = (r.v, r.omega());
    Reference {
        x: r.pose.x,
        y: r.pose.y,
        dx: v * c,
        dy: v * s,
        ddx: -v * omega * s,
        ddy: v * omega * c,
        phi: r.pose.phi,
        v,
        omega,
    }
}

/// The paper's law on the time-indexed path reference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lyapunov {
    law: KinematicController,
    speed: f64,
    /// the segment of the last reference: where the next one's search starts
    segment: usize,
}

impl Lyapunov {
    /// The law with `params`, following the path at `ctx.speed` (m/s, > 0).
    pub fn new(params: LyapunovParams, ctx: &TrackerContext) -> Result<Self, TrackerError> {
        params.validate()?;
        if !(ctx.speed > 0.0 && ctx.speed.is_finite()) {
            return Err(TrackerError::Parameter {
                key: "speed",
                value: ctx.speed,
                expected: "must be > 0 and finite",
            });
        }
        let law = KinematicController::new(KinematicGains {
            kx: params.kx,
            ky: params.ky,
            kphi: params.kphi,
        })
        .map_err(|_| TrackerError::Parameter {
            key: "kx",
            value: params.kx,
            expected: "must be > 0 and finite",
        })?;
        Ok(Self {
            law,
            speed: ctx.speed,
            segment: 0,
        })
    }
}

impl Tracker for Lyapunov {
    fn command(&mut self, input: &TrackerInput<'_>) -> Result<Twist, TrackerFault> {
        // the reference of Path::reference_at, its search started from the last one's segment
        let r = input
            .path
            .reference_at_from(input.t, self.speed, self.segment);
        self.segment = r.segment;
        let out = self.law.step(&input.pose, &trajectory_reference(&r));
        finite_command(out.reference)
    }

    fn reset(&mut self) {
        self.segment = 0;
    }

    /// The law reads the time-indexed reference only.
    fn uses_window(&self) -> bool {
        false
    }

    fn follows_time_reference(&self) -> bool {
        true
    }

    fn kind(&self) -> &'static str {
        "lyapunov"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::history::CommandHistory;
    use crate::path::Path;
    use crate::tracker::Window;
    use alloc::vec;
    use fractrack_control::Pose2;

    fn ctx() -> TrackerContext {
        TrackerContext {
            period: 0.05,
            speed: 0.5,
            limits: Default::default(),
            response: None,
            seed: 0,
        }
    }

    #[test]
    fn on_the_reference_it_commands_the_feed_forward() {
        // a quarter circle of radius 1 sampled finely: on the reference point, heading along
        // it, the command is (v_r, κ_r v_r) exactly (all errors zero)
        let n = 200;
        let poses = (0..=n)
            .map(|i| {
                let a = core::f64::consts::FRAC_PI_2 * i as f64 / n as f64;
                Pose2::new(libm::sin(a), 1.0 - libm::cos(a), a)
            })
            .collect();
        let path = Path::new(poses).unwrap();
        let mut t = Lyapunov::new(LyapunovParams::default(), &ctx()).unwrap();
        let time = 1.3;
        let r = path.reference_at(time, 0.5);
        let hist = CommandHistory::with_capacity(2);
        let input = TrackerInput {
            t: time,
            pose: r.pose,
            twist: Twist::default(),
            path: &path,
            window: Window { start: 0, end: n },
            goal: path.last(),
            last_command: Twist::default(),
            in_flight: &hist,
        };
        let u = t.command(&input).unwrap();
        assert!((u.v - 0.5).abs() < 1e-15, "{u:?}");
        assert!((u.omega - r.kappa * 0.5).abs() < 1e-12, "{u:?}");
        // it does not read the window (the executor skips its search): any window, off the
        // reference too, gives the same command bit for bit
        assert!(!t.uses_window());
        for pose in [r.pose, Pose2::new(0.3, 0.2, 0.4)] {
            let base = t.command(&TrackerInput { pose, ..input }).unwrap();
            for (start, end) in [(0, 1), (57, 90), (n - 1, n)] {
                let w = TrackerInput {
                    pose,
                    window: Window { start, end },
                    ..input
                };
                let u = t.command(&w).unwrap();
                assert_eq!(
                    (u.v.to_bits(), u.omega.to_bits()),
                    (base.v.to_bits(), base.omega.to_bits())
                );
            }
        }
        // the chord's heading change over its length: close to the circle's curvature 1
        assert!((r.kappa - 1.0).abs() < 1e-4, "{}", r.kappa);
        assert_eq!(t.kind(), "lyapunov");
    }

    #[test]
    fn a_lateral_offset_turns_towards_the_path() {
        let path = Path::new(vec![Pose2::new(0.0, 0.0, 0.0), Pose2::new(10.0, 0.0, 0.0)]).unwrap();
        let mut t = Lyapunov::new(LyapunovParams::default(), &ctx()).unwrap();
        let hist = CommandHistory::with_capacity(2);
        let input = TrackerInput {
            t: 0.0,
            pose: Pose2::new(0.0, 0.1, 0.0),
            twist: Twist::default(),
            path: &path,
            window: Window { start: 0, end: 1 },
            goal: path.last(),
            last_command: Twist::default(),
            in_flight: &hist,
        };
        let u = t.command(&input).unwrap();
        // ω = k_y v_r e_y with e_y = −0.1: 20 · 0.5 · (−0.1)
        assert!((u.omega + 1.0).abs() < 1e-12, "{u:?}");
        assert!((u.v - 0.5).abs() < 1e-15);
    }

    #[test]
    fn bad_gains_and_speed_are_named() {
        let bad = LyapunovParams {
            ky: -2.0,
            ..Default::default()
        };
        assert_eq!(
            Lyapunov::new(bad, &ctx()),
            Err(TrackerError::Parameter {
                key: "ky",
                value: -2.0,
                expected: "must be > 0 and finite"
            })
        );
        let c = TrackerContext {
            speed: 0.0,
            ..ctx()
        };
        assert!(matches!(
            Lyapunov::new(LyapunovParams::default(), &c),
            Err(TrackerError::Parameter { key: "speed", .. })
        ));
    }
}
