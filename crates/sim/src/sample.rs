//! What the executor hands around at each sample: the controller's [`Measurement`], a
//! policy's [`Command`] with its [`Telemetry`], and the [`Sample`] every observer sees.

use fractrack_control::trajectory::Reference;
use fractrack_control::{ControlOutput, Pose2, TrackingPoint, Twist, WheelTorques};

use crate::plant::PlantOutputs;

/// What the controller measures at a sample: by default the true pose and body twist of the
/// reference point P0 (docs/control.md §2), or their odometry estimate
/// ([`Sensing::Odometry`](crate::sensing::Sensing::Odometry)); with measurement noise, that plus the noise.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measurement {
    /// pose of P0 (heading unwrapped)
    pub pose: Pose2,
    /// body twist of P0: `v = (rho_dot_r + rho_dot_l)/2`, `omega = phi_dot`
    pub twist: Twist,
}

/// What a tracking controller reports besides its torques.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Telemetry {
    /// the reference at `t_k` (`x_d, y_d, φ_d, v_d, ω_d` and derivatives)
    pub reference: Reference,
    /// the point whose position error the metrics measure (P0 or the centre of mass G)
    pub tracking: TrackingPoint,
    /// the two-loop controller's report (errors in the robot frame, `v_ref, ω_ref`, gains);
    /// `None` for an open-loop run that only carries a reference
    pub control: Option<ControlOutput>,
}

/// What a control policy returns for one control period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// wheel torques held over `[t_k, t_{k+1})`, N·m
    pub torques: WheelTorques,
    /// reference and controller report, if the run tracks a reference
    pub telemetry: Option<Telemetry>,
}

impl From<WheelTorques> for Command {
    fn from(torques: WheelTorques) -> Self {
        Self {
            torques,
            telemetry: None,
        }
    }
}

/// One sample of a run, as the observers see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// sample index `k = 0 … n`
    pub k: usize,
    /// time `t_k = k · dt`, s
    pub t: f64,
    /// whether this is the last sample (`k = n`)
    pub last: bool,
    /// the plant's true outputs at `t_k`
    pub outputs: PlantOutputs,
    /// what the controller measured (the outputs plus any measurement noise)
    pub measured: Measurement,
    /// the torques the controller commanded at `t_k` (held over `[t_k, t_{k+1})`), N·m; any
    /// torque noise is added after this, on the way to the plant
    pub torques: WheelTorques,
    /// the torques that act on the plant over `[t_k, t_{k+1})`, N·m: the commanded ones plus
    /// any torque noise, clipped by the drive's limit ([`Simulation::with_drive`](crate::run::Simulation::with_drive)) at the true
    /// wheel speeds of `t_k`; the commanded torques on the last sample, which acts on no
    /// interval
    pub applied: WheelTorques,
    /// reference and controller report (`None` for a run without a reference)
    pub telemetry: Option<Telemetry>,
    /// the metrics' position error `e = |(x_d, y_d) − (x, y)|` of the tracked point's *true*
    /// position (P0, or G for centre-of-mass tracking), m; `None` without a reference
    pub e: Option<f64>,
}

impl Sample {
    /// The true pose of the tracked point (P0 without a reference).
    pub fn tracked(&self) -> Pose2 {
        match self.telemetry.as_ref().map(|t| t.tracking) {
            Some(TrackingPoint::CenterOfMass { .. }) => self.outputs.com,
            _ => self.outputs.pose,
        }
    }

    /// The true heading error `φ_d − φ` (unwrapped difference; `None` without a reference),
    /// rad.
    pub fn heading_error(&self) -> Option<f64> {
        self.telemetry
            .as_ref()
            .map(|t| t.reference.phi - self.outputs.pose.phi)
    }
}
