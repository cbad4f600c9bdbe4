//! Plant models of the differential-drive robot.
//!
//! * [`SlipPlant`]: the Lagrangian model with lateral and longitudinal wheel slip of docs/model.md
//!   (9 generalized coordinates, 4 Pfaffian constraints, a 5-entry quasi-velocity ν and a
//!   14-entry state [`SlipState`]), in the closed form `H ν̇ = Q(ν, τ) − n(ν)`, `q̇ = S(φ) ν`
//!   with the constant reduced inertia `H = SᵀMS` (docs/model.md §6).
//! * [`NoSlipPlant`]: its limit for infinitely stiff contact (docs/model.md §8), the standard
//!   Dhaouadi & Abu Hatab model with `d = −a`, state [`NoSlipState`].
//! * [`matrix_form`]: the explicit matrices `M, C, B, F, A, S, Ṡ` of docs/model.md §4/§6, a slow
//!   reference implementation the tests check the closed form against.
//!
//! Both plants implement [`Plant`], the small interface the integrators and the executor use.
//!
//! # Example
//! ```
//! use fractrack_control::{Pose2, WheelTorques};
//! use fractrack_sim::plant::{Plant, RobotParams, SlipPlant};
//! let plant = SlipPlant::new(RobotParams::default()).unwrap();
//! let x0 = plant.initial_state(Pose2::default());
//! assert_eq!(plant.com_pose(&x0).x, -0.05); // the centre of mass is 5 cm behind the axle
//! let mut dx = x0;
//! plant.rhs(0.0, &x0, WheelTorques::new(0.1, 0.1), &mut dx);
//! assert!(dx.theta_dot_r() > 0.0); // the torque spins the wheel up
//! ```

mod any;
mod contact;
mod lagged;
pub mod matrix_form;
mod noslip;
mod params;
mod slip;

pub use any::{AnyPlant, AnyState};
pub use contact::{ContactForces, ContactSlopes};
pub use lagged::{LaggedState, LaggedUnicycle};
pub use noslip::{NoSlipPlant, NoSlipState};
pub use params::{ContactLaw, RobotParams};
pub use slip::{SlipPlant, SlipState};

use fractrack_control::{Pose2, Twist, WheelTorques};

use crate::integrate::OdeState;

/// Slip velocities of the wheels (docs/model.md §3), m/s.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SlipVelocities {
    /// lateral slip velocity of the axle `eta_dot` (both wheels), m/s
    pub eta_dot: f64,
    /// right-wheel longitudinal slip velocity `sigma_r = rho_dot_r - r theta_dot_r`, m/s
    pub sigma_r: f64,
    /// left-wheel longitudinal slip velocity `sigma_l = rho_dot_l - r theta_dot_l`, m/s
    pub sigma_l: f64,
}

/// An external force on the platform, applied at its centre of mass G, and a yaw moment
/// (docs/scenarios.md §3 disturbances). It reads and writes itself as `fx`, `fy`, `mz` (each
/// default 0).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Wrench {
    /// world-frame force along X, N
    pub fx: f64,
    /// world-frame force along Y, N
    pub fy: f64,
    /// moment about the vertical axis, N·m
    pub mz: f64,
}

impl Wrench {
    /// A wrench from its components (N, N, N·m).
    pub const fn new(fx: f64, fy: f64, mz: f64) -> Self {
        Self { fx, fy, mz }
    }

    /// The force's components in the body frame at heading `phi`: `(forward, lateral)`, N.
    pub fn body_force(&self, phi: f64) -> (f64, f64) {
        self.body_force_with(libm::sincos(phi))
    }

    /// [`Wrench::body_force`] with `(sin φ, cos φ)` given (the same numbers bit for bit when
    /// it is `libm::sincos(phi)`).
    #[inline]
    pub fn body_force_with(&self, (s, c): (f64, f64)) -> (f64, f64) {
        (c * self.fx + s * self.fy, -s * self.fx + c * self.fy)
    }
}

/// Everything a plant reports about one state: what the controller may measure and what the
/// outputs record.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlantOutputs {
    /// pose of the reference point P0 (axle midpoint) and heading (unwrapped)
    pub pose: Pose2,
    /// pose of the platform's centre of mass G
    pub com: Pose2,
    /// body twist of P0: forward speed `v = (rho_dot_r + rho_dot_l)/2` and yaw rate `omega`
    pub twist: Twist,
    /// wheel slip velocities (zero for the no-slip plant)
    pub slip: SlipVelocities,
    /// wheel spin rates `(theta_dot_r, theta_dot_l)`, rad/s
    pub wheel_speeds: [f64; 2],
    /// wheel spin angles `(theta_r, theta_l)` relative to the platform, rad (0 at the start,
    /// unwrapped): the `/joint_states` positions of an MCAP run
    pub wheel_angles: [f64; 2],
}

/// A robot plant: an ODE `ẋ = f(t, x, τ)` in a fixed-size state, with the outputs the
/// controller and the recorders need.
pub trait Plant {
    /// The state vector.
    type State: OdeState + core::fmt::Debug;

    /// Writes the state derivative at time `t` (s) under the wheel torques into `dstate`.
    /// Allocation-free; never fails (non-finite inputs give non-finite outputs, which the
    /// integrators report).
    fn rhs(&self, t: f64, state: &Self::State, torques: WheelTorques, dstate: &mut Self::State);

    /// The state at rest with the reference point P0 at `p0` (all velocities, slips and wheel
    /// angles zero).
    fn initial_state(&self, p0: Pose2) -> Self::State;

    /// Pose of the reference point P0 (axle midpoint).
    fn reference_pose(&self, state: &Self::State) -> Pose2;

    /// Pose of the platform's centre of mass G.
    fn com_pose(&self, state: &Self::State) -> Pose2;

    /// Body twist `(v, omega)` of P0.
    fn body_twist(&self, state: &Self::State) -> Twist;

    /// Wheel slip velocities.
    fn slip(&self, state: &Self::State) -> SlipVelocities;

    /// Wheel spin rates `(theta_dot_r, theta_dot_l)`, rad/s.
    fn wheel_speeds(&self, state: &Self::State) -> [f64; 2];

    /// Wheel spin angles `(theta_r, theta_l)` relative to the platform, rad (0 at the start),
    /// what the wheel encoders measure.
    fn wheel_angles(&self, state: &Self::State) -> [f64; 2];

    /// Adds to `dstate` (a derivative from [`Plant::rhs`]) the effect of an external `wrench`
    /// on the platform: a world-frame force through the platform's centre of mass G and a yaw
    /// moment. In quasi-velocity coordinates it enters as the generalized force `Sᵀ f` with
    /// `f = [F_x, F_y, M_z, 0, …]` (only the first three rows of `S` act), multiplied by the
    /// inverse reduced inertia. Allocation-free.
    fn add_wrench(&self, state: &Self::State, wrench: &Wrench, dstate: &mut Self::State);

    /// [`Plant::rhs`] followed by [`Plant::add_wrench`] (the default), the same numbers bit
    /// for bit; a plant may evaluate the state's heading trigonometry once for both.
    fn rhs_with_wrench(
        &self,
        t: f64,
        state: &Self::State,
        torques: WheelTorques,
        wrench: &Wrench,
        dstate: &mut Self::State,
    ) {
        self.rhs(t, state, torques, dstate);
        self.add_wrench(state, wrench, dstate);
    }

    /// All outputs at once.
    fn outputs(&self, state: &Self::State) -> PlantOutputs {
        PlantOutputs {
            pose: self.reference_pose(state),
            com: self.com_pose(state),
            twist: self.body_twist(state),
            slip: self.slip(state),
            wheel_speeds: self.wheel_speeds(state),
            wheel_angles: self.wheel_angles(state),
        }
    }

    /// `(sin φ, cos φ)` of the state's heading: what [`Plant::outputs_with`] and
    /// [`Plant::rk4_step`] take, so that the executor evaluates them once per sample. It must
    /// be `libm::sincos(self.com_pose(state).phi)` bit for bit (the default): the executor
    /// also hands it to the controller in place of the controller's own `libm::sincos` of the
    /// measured heading when that heading is the same value.
    fn heading_sin_cos(&self, state: &Self::State) -> (f64, f64) {
        libm::sincos(self.com_pose(state).phi)
    }

    /// [`Plant::outputs`], given `heading = ` [`Plant::heading_sin_cos`] of the same state (a
    /// plant may use it instead of evaluating the trigonometry again; by default it is
    /// ignored).
    fn outputs_with(&self, state: &Self::State, heading: (f64, f64)) -> PlantOutputs {
        let _ = heading;
        self.outputs(state)
    }

    /// One classical RK4 step of [`Plant::rhs`] from `t` over `h` seconds under constant
    /// `torques`, given `heading = ` [`Plant::heading_sin_cos`] of `state`: the same stages and
    /// combination as [`Rk4::step`](crate::integrate::Rk4::step) (which is the default), a
    /// plant may evaluate them faster (the slip model gets the stages' headings from `heading`
    /// by angle addition, [`fractrack_control::angle::sin_cos_offset`]). Allocation-free.
    fn rk4_step(
        &self,
        t: f64,
        h: f64,
        state: &mut Self::State,
        heading: (f64, f64),
        torques: WheelTorques,
    ) {
        let _ = heading;
        crate::integrate::Rk4::step(
            &mut |tt, s: &Self::State, d: &mut Self::State| self.rhs(tt, s, torques, d),
            t,
            h,
            state,
        );
    }

    /// `m ≥ 1` classical RK4 steps of `h / m` seconds each from `t` under constant `torques`
    /// (the executor's `substeps`), given `heading = ` [`Plant::heading_sin_cos`] of `state`:
    /// bit for bit [`Rk4::step`](crate::integrate::Rk4::step) of [`Plant::rhs`] at
    /// `t + j h / m`, `j = 0 … m − 1` (the default). A plant may evaluate the same stages
    /// faster without changing a bit (the slip model takes the first stage's heading from
    /// `heading` and computes on its arrays, not through the generic stage buffers).
    /// Allocation-free.
    fn rk4_substeps(
        &self,
        t: f64,
        h: f64,
        m: usize,
        state: &mut Self::State,
        heading: (f64, f64),
        torques: WheelTorques,
    ) {
        let _ = heading;
        let hs = h / m as f64;
        for j in 0..m {
            crate::integrate::Rk4::step(
                &mut |tt, s: &Self::State, d: &mut Self::State| self.rhs(tt, s, torques, d),
                t + j as f64 * hs,
                hs,
                state,
            );
        }
    }
}
