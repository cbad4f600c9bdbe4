//! `lqr`: discrete LQR on the path-error dynamics (docs/trackers/lqr.md).
//!
//! With the time-indexed reference `(x_r, y_r, φ_r)` at `t` ([`Path::reference_at`]), its
//! curvature `κ_r` and speed `v_r`:
//!
//! ```text
//! e_y = −sin φ_r (x − x_r) + cos φ_r (y − y_r)      lateral error, left positive, m
//! e_φ = wrap(φ − φ_r)                               heading error, rad
//! e_s =  cos φ_r (x_r − x) + sin φ_r (y_r − y)      along-track lead of the reference, m
//! ```
//!
//! The state `e = (e_y, e_φ)` with the input `u = ω − κ_r v_r` obeys, linearised,
//! `ė_y = v_r e_φ`, `ė_φ = u`; held over a control period `T_c` (zero-order hold) this is
//! exactly
//!
//! ```text
//! e⁺ = A e + B u,   A = [[1, v_r T_c], [0, 1]],   B = [½ v_r T_c², T_c]ᵀ
//! ```
//!
//! `K` minimises `Σ eᵀ Q e + r u²`, `Q = diag(q_y, q_phi)`, from the discrete algebraic Riccati
//! equation ([`crate::dare`], to 1e-12 relative). The command:
//!
//! ```text
//! ω = κ_r v_r − K e,      v = v_r + k_s e_s
//! ```
//!
//! `K` depends on `v_r` only (`T_c`, `Q`, `r` are fixed when the tracker is built): it is solved
//! when the tracker is built for `v_r = v_d` and again, inside the step (the doubling is on the
//! stack, a few hundred nanoseconds), whenever a positive `v_r` differs from the one it was
//! solved for. Past the end of the path (`v_r = κ_r = 0`) the gain of the last positive `v_r`
//! is kept, so the robot still converges laterally onto the last pose's line and along it
//! (`v = k_s e_s`).

use fractrack_control::{Twist, wrap_angle};

use crate::dare::{self, DareError};
use crate::error::{TrackerError, TrackerFault};
use crate::tracker::{Tracker, TrackerContext, TrackerInput, finite_command};

#[cfg(doc)]
use crate::path::Path;

/// The parameters of `lqr` (scenario keys of `[tracker]`; the spec's defaults: Nav2 has no
/// LQR controller).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct LqrParams {
    /// weight of the squared lateral error `e_y²` in the cost, 1/m² (> 0; default 1.0)
    pub q_y: f64,
    /// weight of the squared heading error `e_φ²`, 1/rad² (≥ 0; default 1.0)
    pub q_phi: f64,
    /// weight of the squared input `(ω − κ_r v_r)²`, s²/rad² (> 0; default 0.1)
    pub r: f64,
    /// gain of the along-track error on the speed, `v = v_r + k_s e_s`, 1/s (≥ 0; default 1.0)
    pub k_s: f64,
}

impl Default for LqrParams {
    fn default() -> Self {
        Self {
            q_y: 1.0,
            q_phi: 1.0,
            r: 0.1,
            k_s: 1.0,
        }
    }
}

fn require(
    key: &'static str,
    value: f64,
    ok: bool,
    expected: &'static str,
) -> Result<(), TrackerError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(TrackerError::Parameter {
            key,
            value,
            expected,
        })
    }
}

impl LqrParams {
    /// Checks every parameter; the error names its key and value.
    pub fn validate(&self) -> Result<(), TrackerError> {
        // q_y = 0 would leave e_y undetectable: no stabilising Riccati solution
        require("q_y", self.q_y, self.q_y > 0.0, "must be > 0 and finite")?;
        require(
            "q_phi",
            self.q_phi,
            self.q_phi >= 0.0,
            "must be ≥ 0 and finite",
        )?;
        require("r", self.r, self.r > 0.0, "must be > 0 and finite")?;
        require("k_s", self.k_s, self.k_s >= 0.0, "must be ≥ 0 and finite")?;
        Ok(())
    }

    /// The discretised path-error model at speed `v_r` (m/s) and period `t_c` (s): `(A, B)`.
    pub fn model(v_r: f64, t_c: f64) -> (dare::Mat2, [f64; 2]) {
        ([[1.0, v_r * t_c], [0.0, 1.0]], [0.5 * v_r * t_c * t_c, t_c])
    }

    /// The LQR gain `K = (k_y, k_φ)` (1/(m s), 1/s) at speed `v_r` and period `t_c`.
    ///
    /// # Errors
    /// The Riccati equation's failure (`v_r ≤ 0` leaves `e_y` uncontrollable).
    pub fn gain(&self, v_r: f64, t_c: f64) -> Result<[f64; 2], DareError> {
        let (a, b) = Self::model(v_r, t_c);
        let q = [[self.q_y, 0.0], [0.0, self.q_phi]];
        dare::solve(&a, b, &q, self.r).map(|s| s.k)
    }
}

/// Checks the context's period and speed (the keys `period`, `speed`).
pub(crate) fn check_context(ctx: &TrackerContext) -> Result<(), TrackerError> {
    require(
        "period",
        ctx.period,
        ctx.period > 0.0,
        "must be > 0 and finite",
    )?;
    require(
        "speed",
        ctx.speed,
        ctx.speed > 0.0,
        "must be > 0 and finite",
    )
}

/// The tracking errors `(e_y, e_φ, e_s)` (m, rad, m) of `pose` from the reference pose.
pub fn path_errors(pose: fractrack_control::Pose2, r: fractrack_control::Pose2) -> (f64, f64, f64) {
    let (s, c) = libm::sincos(r.phi);
    let (dx, dy) = (pose.x - r.x, pose.y - r.y);
    (
        -s * dx + c * dy,
        wrap_angle(pose.phi - r.phi),
        -(c * dx + s * dy),
    )
}

/// The `lqr` tracker.
#[derive(Debug, Clone)]
pub struct Lqr {
    params: LqrParams,
    period: f64,
    speed: f64,
    /// the `v_r` the gain was solved for and the gain, from construction
    initial: (f64, [f64; 2]),
    /// the current ones
    v_gain: f64,
    k: [f64; 2],
}

impl Lqr {
    /// An `lqr` tracker with `params` in `ctx` (the period `T_c` and the reference speed `v_d`).
    ///
    /// # Errors
    /// A parameter out of range (its key and value), or no stabilising gain at `v_d`.
    pub fn new(params: LqrParams, ctx: &TrackerContext) -> Result<Self, TrackerError> {
        params.validate()?;
        check_context(ctx)?;
        let k = params
            .gain(ctx.speed, ctx.period)
            .map_err(|_| TrackerError::Parameter {
                key: "speed",
                value: ctx.speed,
                expected: "must give a stabilising Riccati solution with period, q_y, q_phi, r",
            })?;
        Ok(Self {
            params,
            period: ctx.period,
            speed: ctx.speed,
            initial: (ctx.speed, k),
            v_gain: ctx.speed,
            k,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &LqrParams {
        &self.params
    }

    /// The gain `K` in use and the `v_r` it was solved for.
    pub fn gain(&self) -> ([f64; 2], f64) {
        (self.k, self.v_gain)
    }
}

impl Tracker for Lqr {
    fn follows_time_reference(&self) -> bool {
        true
    }

    fn command(&mut self, input: &TrackerInput<'_>) -> Result<Twist, TrackerFault> {
        let r = input.path.reference_at(input.t, self.speed);
        if r.v > 0.0 && r.v != self.v_gain {
            self.k = self
                .params
                .gain(r.v, self.period)
                .map_err(|e| TrackerFault::Solver {
                    solver: "DARE doubling",
                    status: e.status(),
                })?;
            self.v_gain = r.v;
        }
        let (e_y, e_phi, e_s) = path_errors(input.pose, r.pose);
        let omega = r.omega() - (self.k[0] * e_y + self.k[1] * e_phi);
        let v = r.v + self.params.k_s * e_s;
        finite_command(Twist::new(v, omega))
    }

    fn reset(&mut self) {
        (self.v_gain, self.k) = self.initial;
    }

    fn kind(&self) -> &'static str {
        "lqr"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::history::CommandHistory;
    use crate::path::Path;
    use crate::tracker::Window;
    use alloc::vec;
    use fractrack_control::{CommandLimits, Pose2};

    fn ctx() -> TrackerContext {
        TrackerContext {
            period: 0.05,
            speed: 0.5,
            limits: CommandLimits::default(),
            response: None,
            seed: 0,
        }
    }

    #[test]
    fn bad_parameters_are_named() {
        for (p, key) in [
            (
                LqrParams {
                    q_y: 0.0,
                    ..Default::default()
                },
                "q_y",
            ),
            (
                LqrParams {
                    q_phi: f64::NAN,
                    ..Default::default()
                },
                "q_phi",
            ),
            (
                LqrParams {
                    r: -1.0,
                    ..Default::default()
                },
                "r",
            ),
            (
                LqrParams {
                    k_s: -0.1,
                    ..Default::default()
                },
                "k_s",
            ),
        ] {
            match Lqr::new(p, &ctx()) {
                Err(TrackerError::Parameter { key: k, .. }) => assert_eq!(k, key),
                other => panic!("{key}: {other:?}"),
            }
        }
        let c = TrackerContext {
            speed: 0.0,
            ..ctx()
        };
        assert!(matches!(
            Lqr::new(LqrParams::default(), &c),
            Err(TrackerError::Parameter { key: "speed", .. })
        ));
    }

    #[test]
    fn on_the_reference_the_command_is_the_feed_forward() {
        let path = Path::new(vec![Pose2::new(0.0, 0.0, 0.0), Pose2::new(10.0, 0.0, 0.0)]).unwrap();
        let hist = CommandHistory::with_capacity(2);
        let mut lqr = Lqr::new(LqrParams::default(), &ctx()).unwrap();
        let input = TrackerInput {
            t: 2.0,
            pose: Pose2::new(1.0, 0.0, 0.0),
            twist: Twist::default(),
            path: &path,
            window: Window { start: 0, end: 1 },
            goal: path.last(),
            last_command: Twist::default(),
            in_flight: &hist,
        };
        assert_eq!(lqr.command(&input).unwrap(), Twist::new(0.5, 0.0));
        // 0.1 m left of the path, 0.2 m behind the reference: turn right, speed up
        let off = TrackerInput {
            pose: Pose2::new(0.8, 0.1, 0.0),
            ..input
        };
        let (k, _) = lqr.gain();
        let c = lqr.command(&off).unwrap();
        assert!((c.omega + k[0] * 0.1).abs() < 1e-15);
        assert!((c.v - 0.7).abs() < 1e-15);
        // past the end: the gain of v_d is kept, v_r = 0
        let end = TrackerInput {
            t: 100.0,
            pose: Pose2::new(10.0, 0.1, 0.0),
            ..input
        };
        let c = lqr.command(&end).unwrap();
        assert_eq!(lqr.gain(), (k, 0.5));
        assert!((c.omega + k[0] * 0.1).abs() < 1e-15 && c.v.abs() < 1e-15);
    }
}
