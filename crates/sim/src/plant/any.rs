//! Either plant model behind one type, so that a scenario builds one `Simulation<AnyPlant>`
//! whichever `robot.model` it names.

use fractrack_control::{Pose2, Twist, WheelTorques};

use super::Wrench;
use super::{NoSlipPlant, NoSlipState, Plant, RobotParams, SlipPlant, SlipState, SlipVelocities};
use crate::integrate::OdeState;

/// The slip model or its no-slip limit, chosen at run time (a scenario's `robot.model`).
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)] // one per run
pub enum AnyPlant {
    /// the slip model of docs/model.md
    Slip(SlipPlant),
    /// its no-slip limit (docs/model.md §8)
    NoSlip(NoSlipPlant),
}

/// The state of an [`AnyPlant`]: the state of its model. The integrators make every stage
/// buffer from the state they advance, so the variants never mix; a state of the other model
/// than the plant's gives non-finite derivatives and outputs, which the executor reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AnyState {
    /// a [`SlipState`]
    Slip(SlipState),
    /// a [`NoSlipState`]
    NoSlip(NoSlipState),
}

impl OdeState for AnyState {
    /// A zero slip state (the integrators use [`zeros_like`](crate::integrate::zeros_like)).
    fn zeros() -> Self {
        AnyState::Slip(SlipState::zeros())
    }
    #[inline(always)]
    fn as_slice(&self) -> &[f64] {
        match self {
            AnyState::Slip(s) => s.as_slice(),
            AnyState::NoSlip(s) => s.as_slice(),
        }
    }
    #[inline(always)]
    fn as_mut_slice(&mut self) -> &mut [f64] {
        match self {
            AnyState::Slip(s) => s.as_mut_slice(),
            AnyState::NoSlip(s) => s.as_mut_slice(),
        }
    }
    fn entry_name(&self, index: usize) -> &'static str {
        match self {
            AnyState::Slip(_) => SlipState::name(index),
            AnyState::NoSlip(_) => NoSlipState::name(index),
        }
    }
}

const NAN_POSE: Pose2 = Pose2 {
    x: f64::NAN,
    y: f64::NAN,
    phi: f64::NAN,
};

impl AnyPlant {
    /// The plant's parameters.
    pub fn params(&self) -> &RobotParams {
        match self {
            AnyPlant::Slip(p) => p.params(),
            AnyPlant::NoSlip(p) => p.params(),
        }
    }
}

impl From<SlipPlant> for AnyPlant {
    fn from(p: SlipPlant) -> Self {
        AnyPlant::Slip(p)
    }
}

impl From<NoSlipPlant> for AnyPlant {
    fn from(p: NoSlipPlant) -> Self {
        AnyPlant::NoSlip(p)
    }
}

impl Plant for AnyPlant {
    type State = AnyState;

    #[inline]
    fn rhs(&self, t: f64, state: &AnyState, torques: WheelTorques, dstate: &mut AnyState) {
        match (self, state, dstate) {
            (AnyPlant::Slip(p), AnyState::Slip(x), AnyState::Slip(d)) => p.rhs(t, x, torques, d),
            (AnyPlant::NoSlip(p), AnyState::NoSlip(x), AnyState::NoSlip(d)) => {
                p.rhs(t, x, torques, d)
            }
            (_, _, d) => d.as_mut_slice().fill(f64::NAN),
        }
    }

    fn initial_state(&self, p0: Pose2) -> AnyState {
        match self {
            AnyPlant::Slip(p) => AnyState::Slip(p.initial_state(p0)),
            AnyPlant::NoSlip(p) => AnyState::NoSlip(p.initial_state(p0)),
        }
    }

    fn reference_pose(&self, state: &AnyState) -> Pose2 {
        match (self, state) {
            (AnyPlant::Slip(p), AnyState::Slip(x)) => p.reference_pose(x),
            (AnyPlant::NoSlip(p), AnyState::NoSlip(x)) => p.reference_pose(x),
            _ => NAN_POSE,
        }
    }

    fn com_pose(&self, state: &AnyState) -> Pose2 {
        match (self, state) {
            (AnyPlant::Slip(p), AnyState::Slip(x)) => p.com_pose(x),
            (AnyPlant::NoSlip(p), AnyState::NoSlip(x)) => p.com_pose(x),
            _ => NAN_POSE,
        }
    }

    fn body_twist(&self, state: &AnyState) -> Twist {
        match (self, state) {
            (AnyPlant::Slip(p), AnyState::Slip(x)) => p.body_twist(x),
            (AnyPlant::NoSlip(p), AnyState::NoSlip(x)) => p.body_twist(x),
            _ => Twist::new(f64::NAN, f64::NAN),
        }
    }

    fn slip(&self, state: &AnyState) -> SlipVelocities {
        match (self, state) {
            (AnyPlant::Slip(p), AnyState::Slip(x)) => p.slip(x),
            (AnyPlant::NoSlip(p), AnyState::NoSlip(x)) => p.slip(x),
            _ => SlipVelocities {
                eta_dot: f64::NAN,
                sigma_r: f64::NAN,
                sigma_l: f64::NAN,
            },
        }
    }

    fn wheel_speeds(&self, state: &AnyState) -> [f64; 2] {
        match (self, state) {
            (AnyPlant::Slip(p), AnyState::Slip(x)) => p.wheel_speeds(x),
            (AnyPlant::NoSlip(p), AnyState::NoSlip(x)) => p.wheel_speeds(x),
            _ => [f64::NAN; 2],
        }
    }

    fn wheel_angles(&self, state: &AnyState) -> [f64; 2] {
        match (self, state) {
            (AnyPlant::Slip(p), AnyState::Slip(x)) => p.wheel_angles(x),
            (AnyPlant::NoSlip(p), AnyState::NoSlip(x)) => p.wheel_angles(x),
            _ => [f64::NAN; 2],
        }
    }

    fn add_wrench(&self, state: &AnyState, wrench: &Wrench, dstate: &mut AnyState) {
        match (self, state, dstate) {
            (AnyPlant::Slip(p), AnyState::Slip(x), AnyState::Slip(d)) => p.add_wrench(x, wrench, d),
            (AnyPlant::NoSlip(p), AnyState::NoSlip(x), AnyState::NoSlip(d)) => {
                p.add_wrench(x, wrench, d)
            }
            (_, _, d) => d.as_mut_slice().fill(f64::NAN),
        }
    }

    fn rhs_with_wrench(
        &self,
        t: f64,
        state: &AnyState,
        torques: WheelTorques,
        wrench: &Wrench,
        dstate: &mut AnyState,
    ) {
        match (self, state, dstate) {
            (AnyPlant::Slip(p), AnyState::Slip(x), AnyState::Slip(d)) => {
                p.rhs_with_wrench(t, x, torques, wrench, d)
            }
            (AnyPlant::NoSlip(p), AnyState::NoSlip(x), AnyState::NoSlip(d)) => {
                p.rhs_with_wrench(t, x, torques, wrench, d)
            }
            (_, _, d) => d.as_mut_slice().fill(f64::NAN),
        }
    }

    fn heading_sin_cos(&self, state: &AnyState) -> (f64, f64) {
        match (self, state) {
            (AnyPlant::Slip(p), AnyState::Slip(x)) => p.heading_sin_cos(x),
            (AnyPlant::NoSlip(p), AnyState::NoSlip(x)) => p.heading_sin_cos(x),
            _ => (f64::NAN, f64::NAN),
        }
    }

    fn outputs_with(&self, state: &AnyState, heading: (f64, f64)) -> super::PlantOutputs {
        match (self, state) {
            (AnyPlant::Slip(p), AnyState::Slip(x)) => p.outputs_with(x, heading),
            (AnyPlant::NoSlip(p), AnyState::NoSlip(x)) => p.outputs_with(x, heading),
            _ => self.outputs(state),
        }
    }

    /// The model's own step (the variant is matched once per step, not per stage).
    #[inline]
    fn rk4_step(
        &self,
        t: f64,
        h: f64,
        state: &mut AnyState,
        heading: (f64, f64),
        torques: WheelTorques,
    ) {
        match (self, state) {
            (AnyPlant::Slip(p), AnyState::Slip(x)) => p.rk4_step(t, h, x, heading, torques),
            (AnyPlant::NoSlip(p), AnyState::NoSlip(x)) => p.rk4_step(t, h, x, heading, torques),
            (_, x) => x.as_mut_slice().fill(f64::NAN),
        }
    }

    /// The model's own substeps (the variant matched once per control step).
    #[inline]
    fn rk4_substeps(
        &self,
        t: f64,
        h: f64,
        m: usize,
        state: &mut AnyState,
        heading: (f64, f64),
        torques: WheelTorques,
    ) {
        match (self, state) {
            (AnyPlant::Slip(p), AnyState::Slip(x)) => p.rk4_substeps(t, h, m, x, heading, torques),
            (AnyPlant::NoSlip(p), AnyState::NoSlip(x)) => {
                p.rk4_substeps(t, h, m, x, heading, torques)
            }
            (_, x) => x.as_mut_slice().fill(f64::NAN),
        }
    }

    fn outputs(&self, state: &AnyState) -> super::PlantOutputs {
        match (self, state) {
            (AnyPlant::Slip(p), AnyState::Slip(x)) => p.outputs(x),
            (AnyPlant::NoSlip(p), AnyState::NoSlip(x)) => p.outputs(x),
            _ => super::PlantOutputs {
                pose: NAN_POSE,
                com: NAN_POSE,
                twist: self.body_twist(state),
                slip: self.slip(state),
                wheel_speeds: [f64::NAN; 2],
                wheel_angles: [f64::NAN; 2],
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::Rk4;

    /// Stepping through the enum gives exactly the model's own numbers.
    #[test]
    fn any_plant_steps_as_its_model() {
        let params = RobotParams::default();
        let tau = WheelTorques::new(0.3, 0.1);
        let p0 = Pose2::new(0.1, -0.2, 0.3);
        let slip = SlipPlant::new(params).unwrap();
        let noslip = NoSlipPlant::new(params).unwrap();
        let any_slip = AnyPlant::from(slip.clone());
        let any_noslip = AnyPlant::from(noslip.clone());
        let (mut a, mut b) = (slip.initial_state(p0), any_slip.initial_state(p0));
        let (mut c, mut d) = (noslip.initial_state(p0), any_noslip.initial_state(p0));
        for k in 0..100 {
            let t = k as f64 * 1e-3;
            Rk4::step(&mut |t, s, ds| slip.rhs(t, s, tau, ds), t, 1e-3, &mut a);
            Rk4::step(&mut |t, s, ds| any_slip.rhs(t, s, tau, ds), t, 1e-3, &mut b);
            Rk4::step(&mut |t, s, ds| noslip.rhs(t, s, tau, ds), t, 1e-3, &mut c);
            Rk4::step(
                &mut |t, s, ds| any_noslip.rhs(t, s, tau, ds),
                t,
                1e-3,
                &mut d,
            );
        }
        assert_eq!(b, AnyState::Slip(a));
        assert_eq!(d, AnyState::NoSlip(c));
        assert_eq!(any_noslip.outputs(&d), noslip.outputs(&c));
        assert_eq!(d.entry_name(0), NoSlipState::name(0));
        // a state of the other model is not silently integrated
        assert!(!any_slip.reference_pose(&d).x.is_finite());
    }
}
