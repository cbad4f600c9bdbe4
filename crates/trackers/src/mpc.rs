//! `mpc`: linear time-varying model predictive control on the unicycle (docs/trackers/mpc.md;
//! PythonRobotics' formulation with `(v, ω)` inputs and deviations from the reference).
//!
//! At a control instant `t` with the measured state `z = (x, y, φ)` and the command applied
//! last `u_prev` (after the limits; 0 at the first period): the references `r_k = (x_r, y_r,
//! φ_r)` and `u_r,k = (v_r, κ_r v_r)` at `t + k T_c`, `k = 0 … N` ([`crate::Path::reference_at`]),
//! the Euler-discretised unicycle linearised about them,
//!
//! ```text
//! δ_{k+1} = A_k δ_k + B_k δu_k,   δ = z − r (heading wrapped),   δu = u − u_r
//! A_k = [[1, 0, −T_c v_r sin φ_r], [0, 1, T_c v_r cos φ_r], [0, 0, 1]]
//! B_k = [[T_c cos φ_r, 0], [T_c sin φ_r, 0], [0, T_c]]
//! ```
//!
//! and the QP
//!
//! ```text
//! min Σ_{k=1}^{N} δ_kᵀ Q δ_k + Σ_{k=0}^{N−1} (δu_kᵀ R δu_k + Δu_kᵀ R_d Δu_k),  Δu_k = u_k − u_{k−1},  u_{−1} = u_prev
//! s.t. |v_k| ≤ v_max, |ω_k| ≤ ω_max, |Δv_k| ≤ a_max T_c, |Δω_k| ≤ α_max T_c
//! ```
//!
//! (bounds from the scenario's `[limits]`, else 1.0 m/s, 2.5 rad/s, 2.5 m/s², 3.2 rad/s²),
//! solved to 1e-8 by Clarabel ([`solver`]); `u_0 = u_r,0 + δu_0` is the command. The QP's
//! sparse structure ([`qp`]) and Clarabel's factorisation pattern are built once; a period
//! writes the new values in place.
//!
//! With `delay_aware`, `z` is first predicted over the commands in flight by the plant's
//! response model ([`crate::ResponseParams::predict`] over the larger of the two delays `D`),
//! and the reference is taken at `t + D + k T_c`: the command computed now acts from `t + D`.

pub mod qp;
pub mod solver;

use alloc::vec::Vec;

use fractrack_control::{Twist, wrap_angle};

use crate::error::{TrackerError, TrackerFault};
use crate::lqr::check_context;
use crate::response::ResponseParams;
use crate::tracker::{Tracker, TrackerContext, TrackerInput, finite_command};
use qp::{Qp, QpWeights, RefSample};
use solver::QpSolver;

/// The bounds used when the scenario gives no `[limits]`: `v_max` (m/s), `ω_max` (rad/s),
/// `a_max` (m/s²), `α_max` (rad/s²).
pub const DEFAULT_BOUNDS: [f64; 4] = [1.0, 2.5, 2.5, 3.2];

/// The longest horizon accepted (the QP has `5N` variables and `11N` rows).
pub const MAX_HORIZON: usize = 500;

/// The parameters of `mpc` (scenario keys of `[tracker]`; defaults from the spec, after
/// PythonRobotics' `model_predictive_speed_and_steer_control`; Nav2 has no MPC).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct MpcParams {
    /// the horizon `N`, control periods (1 … 500; default 15)
    pub horizon: usize,
    /// diagonal of `Q` on the state deviation `(δx, δy, δφ)`, 1/m², 1/m², 1/rad² (each ≥ 0;
    /// default `[1, 1, 0.5]`)
    pub q: [f64; 3],
    /// diagonal of `R` on the input deviation `(δv, δω)`, s²/m², s²/rad² (each > 0; default
    /// `[0.01, 0.01]`)
    pub r: [f64; 2],
    /// diagonal of `R_d` on the input change `(Δv, Δω)`, s²/m², s²/rad² (each ≥ 0; default
    /// `[0.01, 1]`)
    pub r_d: [f64; 2],
    /// predict the state over the commands in flight first (needs the plant's response
    /// model; default false)
    pub delay_aware: bool,
}

impl Default for MpcParams {
    fn default() -> Self {
        Self {
            horizon: 15,
            q: [1.0, 1.0, 0.5],
            r: [0.01, 0.01],
            r_d: [0.01, 1.0],
            delay_aware: false,
        }
    }
}

fn each(
    key: &'static str,
    values: &[f64],
    ok: impl Fn(f64) -> bool,
    expected: &'static str,
) -> Result<(), TrackerError> {
    match values.iter().find(|&&v| !(v.is_finite() && ok(v))) {
        Some(&value) => Err(TrackerError::Parameter {
            key,
            value,
            expected,
        }),
        None => Ok(()),
    }
}

impl MpcParams {
    /// Checks every parameter; the error names its key and the offending value.
    pub fn validate(&self) -> Result<(), TrackerError> {
        if !(1..=MAX_HORIZON).contains(&self.horizon) {
            return Err(TrackerError::Parameter {
                key: "horizon",
                value: self.horizon as f64,
                expected: "must be an integer in 1 ..= 500",
            });
        }
        each(
            "q",
            &self.q,
            |v| v >= 0.0,
            "each element must be ≥ 0 and finite",
        )?;
        each(
            "r",
            &self.r,
            |v| v > 0.0,
            "each element must be > 0 and finite",
        )?;
        each(
            "r_d",
            &self.r_d,
            |v| v >= 0.0,
            "each element must be ≥ 0 and finite",
        )?;
        Ok(())
    }
}

/// The `mpc` tracker.
#[derive(Debug)]
pub struct Mpc {
    params: MpcParams,
    /// what it was built with (a copy is built anew from it: Clarabel's solver is not `Clone`)
    ctx: TrackerContext,
    period: f64,
    speed: f64,
    response: Option<ResponseParams>,
    refs: Vec<RefSample>,
    qp: Qp,
    solver: QpSolver,
}

impl Clone for Mpc {
    /// A tracker as [`Mpc::new`] built it (its state after construction, as after
    /// [`Tracker::reset`]): built anew from the same parameters and context, since Clarabel's
    /// solver cannot be copied.
    fn clone(&self) -> Self {
        // `Mpc::new` is a deterministic function of its arguments and succeeded on exactly
        // these when `self` was built, so it cannot fail here
        #[allow(clippy::expect_used)]
        Mpc::new(self.params, &self.ctx).expect("the same parameters built an Mpc before")
    }
}

impl Mpc {
    /// An `mpc` tracker with `params` in `ctx` (period, reference speed, `[limits]`, and the
    /// plant's response for `delay_aware`).
    ///
    /// # Errors
    /// A parameter out of range (its key and value); `delay_aware` without a response model;
    /// a bound of `ctx.limits` not > 0.
    pub fn new(params: MpcParams, ctx: &TrackerContext) -> Result<Self, TrackerError> {
        params.validate()?;
        check_context(ctx)?;
        let l = ctx.limits;
        let [dv, dw, da, dal] = DEFAULT_BOUNDS;
        let bounds = [
            ("v_max", l.v_max.unwrap_or(dv)),
            ("omega_max", l.omega_max.unwrap_or(dw)),
            ("a_max", l.a_max.unwrap_or(da)),
            ("alpha_max", l.alpha_max.unwrap_or(dal)),
        ];
        for (key, value) in bounds {
            if !(value > 0.0 && value.is_finite()) {
                return Err(TrackerError::Parameter {
                    key,
                    value,
                    expected: "must be > 0 and finite",
                });
            }
        }
        let response = match (params.delay_aware, ctx.response) {
            (true, None) => {
                return Err(TrackerError::Parameter {
                    key: "delay_aware",
                    value: 1.0,
                    expected: "needs the plant's response model (robot model lagged-unicycle)",
                });
            }
            (true, Some(r)) => {
                r.validate()?;
                r.check_prediction(r.max_delay(), ctx.period, "delay_aware")?;
                Some(r)
            }
            (false, _) => None,
        };
        let qp = Qp::new(QpWeights {
            horizon: params.horizon,
            period: ctx.period,
            q: params.q,
            r: params.r,
            r_d: params.r_d,
            v_max: bounds[0].1,
            omega_max: bounds[1].1,
            a_max: bounds[2].1,
            alpha_max: bounds[3].1,
        });
        let solver = QpSolver::new(&qp)?;
        Ok(Self {
            params,
            ctx: *ctx,
            period: ctx.period,
            speed: ctx.speed,
            response,
            refs: alloc::vec![RefSample::default(); params.horizon + 1],
            qp,
            solver,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &MpcParams {
        &self.params
    }

    /// The QP as last written (for inspection: its references, `q`, `A`, `b`).
    pub fn qp(&self) -> &Qp {
        &self.qp
    }

    /// The reference samples `r_0 … r_N` of the last step.
    pub fn references(&self) -> &[RefSample] {
        &self.refs
    }

    /// Clarabel's iterations at the last step.
    pub fn iterations(&self) -> u32 {
        self.solver.iterations()
    }
}

impl Mpc {
    /// The part of a step before the solve: the references `r_0 … r_N`, `δ_0` (after the
    /// delay-aware prediction) and `u_prev` written into the QP in place. Returns `u_r,0`.
    /// Allocation-free.
    pub fn prepare(&mut self, input: &TrackerInput<'_>) -> RefSample {
        let (mut z, mut t0) = (input.pose, input.t);
        if let Some(resp) = &self.response {
            let d = resp.max_delay();
            (z, _) = resp.predict(
                input.pose,
                input.twist,
                input.in_flight,
                input.t,
                d,
                self.period,
            );
            t0 += d;
        }
        for (k, slot) in self.refs.iter_mut().enumerate() {
            let r = input
                .path
                .reference_at(t0 + k as f64 * self.period, self.speed);
            *slot = RefSample {
                x: r.pose.x,
                y: r.pose.y,
                phi: r.pose.phi,
                v: r.v,
                omega: r.omega(),
            };
        }
        let r0 = self.refs.first().copied().unwrap_or_default();
        let delta0 = [z.x - r0.x, z.y - r0.y, wrap_angle(z.phi - r0.phi)];
        let u_prev = [input.last_command.v, input.last_command.omega];
        self.qp.update(&self.refs, delta0, u_prev);
        r0
    }
}

impl Tracker for Mpc {
    fn follows_time_reference(&self) -> bool {
        true
    }

    fn command(&mut self, input: &TrackerInput<'_>) -> Result<Twist, TrackerFault> {
        let r0 = self.prepare(input);
        let first = self.qp.first_input();
        let x = self.solver.solve(&self.qp)?;
        let (dv, dw) = match (x.get(first), x.get(first + 1)) {
            (Some(&dv), Some(&dw)) => (dv, dw),
            _ => {
                return Err(TrackerFault::Solver {
                    solver: solver::SOLVER,
                    status: "ShortSolution",
                });
            }
        };
        finite_command(Twist::new(r0.v + dv, r0.omega + dw))
    }

    fn reset(&mut self) {}

    fn kind(&self) -> &'static str {
        "mpc"
    }
}
