//! The one executor: every simulation, open- or closed-loop, goes through [`Simulation::run`].
//!
//! For `k = 0 … n` (`t_k = k · dt`, a product, never accumulated): the plant's outputs are
//! measured (the true pose and twist of P0, or their odometry estimate, [`Sensing`]; plus any
//! measurement noise), the controller computes the torques from the measured pose and twist and
//! the time, the sample goes to every observer, and (for `k < n`) the plant is integrated over
//! `[t_k, t_{k+1}]` with the torques held (zero-order hold): the commanded ones plus any torque
//! noise, clipped by the drive's limit at the true wheel speeds when the run has one
//! ([`Simulation::with_drive`], docs/realistic.md §1). A non-finite state stops the run
//! with an error naming the time and the state entry. A policy may end the run before `n`
//! ([`ControlPolicy::finished`]: the path protocol of a tracker, docs/trackers.md §3): its
//! sample is then the last one.
//!
//! # Example
//! ```
//! use fractrack_control::{Pose2, WheelTorques};
//! use fractrack_sim::observer::Recorder;
//! use fractrack_sim::plant::{RobotParams, SlipPlant};
//! use fractrack_sim::run::{IntegratorChoice, OpenLoop, Simulation};
//! let plant = SlipPlant::new(RobotParams::default()).unwrap();
//! let sim = Simulation::new(plant, Pose2::default(), 0.001, 1000, IntegratorChoice::default()).unwrap();
//! let mut rec = Recorder::default();
//! let mut ctl = OpenLoop::new(WheelTorques::new(0.1, 0.1));
//! sim.run(&mut ctl, &mut [&mut rec]).unwrap();
//! assert_eq!(rec.samples.len(), 1001);
//! assert!(rec.samples[1000].outputs.twist.v > 0.05); // it accelerates
//! ```

use fractrack_control::trajectory::{AnyTrajectory, Trajectory};
use fractrack_control::{DriveLimit, Pose2, TrackingPoint, Twist, TwoLoopController, WheelTorques};

use crate::disturbance::{Disturbances, NoiseSource};
use crate::error::{SimError, positive};
use crate::integrate::{Dopri5, Dopri5Options, Dopri5Stats, Rk4, check_finite};
use crate::observer::Observer;
use crate::plant::Plant;
pub use crate::sample::{Command, Measurement, Sample, Telemetry};
use crate::sensing::{Odometry, Sensing};

/// The default divergence bound on the position error, m.
pub const DEFAULT_DIVERGENCE_BOUND: f64 = 100.0;

/// The executor's control policy: called once per control period with the time `t_k` (s) and
/// the measurement, returns the torques held over `[t_k, t_{k+1})` with its telemetry. (Not to
/// be confused with [`fractrack_control::Controller`], the tracking law that [`ClosedLoop`]
/// turns into a policy.)
///
/// Closed loop is [`ClosedLoop`], an adapter around any [`fractrack_control::Controller`] and a
/// [`Trajectory`]; open loop is [`OpenLoop`]; a closure `FnMut(f64, &Measurement) ->
/// WheelTorques` is an open-loop controller without telemetry.
pub trait ControlPolicy {
    /// The command for this control period.
    fn update(&mut self, t: f64, measured: &Measurement) -> Command;
    /// [`ControlPolicy::update`] with `sin_cos_phi`, if given, `libm::sincos(measured.pose.phi)`
    /// computed already (the executor has it when the measured heading is the true one, or
    /// the odometry's that it computed): the same command bit for bit. What the executor
    /// calls; by default it is ignored.
    fn update_with_heading(
        &mut self,
        t: f64,
        measured: &Measurement,
        sin_cos_phi: Option<(f64, f64)>,
    ) -> Command {
        let _ = sin_cos_phi;
        self.update(t, measured)
    }
    /// [`ControlPolicy::update_with_heading`] with, besides, the true pose of P0 at `t_k`
    /// (`truth`, m, m, rad): what the path protocol's goal check and metrics use
    /// ([`crate::tracking::TrackerPolicy`]; docs/realistic.md §1: the metrics always use the
    /// true pose). What the executor calls; by default `truth` is ignored.
    fn update_sensed(
        &mut self,
        t: f64,
        measured: &Measurement,
        sin_cos_phi: Option<(f64, f64)>,
        truth: &Pose2,
    ) -> Command {
        let _ = truth;
        self.update_with_heading(t, measured, sin_cos_phi)
    }
    /// Whether the run ends at the sample just computed: the executor marks it the last one
    /// (observers see `last`), applies no step after it and finishes (the path protocol: the
    /// goal reached and settled, or its period limit). By default never: the run lasts its
    /// `n` steps.
    fn finished(&self) -> bool {
        false
    }
    /// The path metrics (docs/trackers.md §3) of the run so far, for a policy that runs the
    /// path protocol; by default none.
    fn path_metrics(&self) -> Option<fractrack_results::path_metric::PathMetrics> {
        None
    }
    /// Back to the state after construction.
    fn reset(&mut self) {}
    /// The fault of a tracker step, with its time (s), if the policy's tracker could not give
    /// a command ([`crate::tracking::TrackerPolicy`]): the executor ends the run there as
    /// failed ([`SimError::TrackerFailed`]). By default never.
    fn fault(&self) -> Option<(f64, fractrack_trackers::TrackerFault)> {
        None
    }
}

/// Constant torques, no feedback (`[controller] kind = "open-loop"`), optionally with a
/// reference trajectory so that the run's position error and metrics exist.
#[derive(Debug, Clone, PartialEq)]
pub struct OpenLoop {
    torques: WheelTorques,
    reference: Option<AnyTrajectory>,
}

impl OpenLoop {
    /// Constant `(tau_r, tau_l)`, N·m.
    pub fn new(torques: WheelTorques) -> Self {
        Self {
            torques,
            reference: None,
        }
    }

    /// The same, measured against `trajectory` (its error is reported for P0).
    pub fn with_reference(mut self, trajectory: AnyTrajectory) -> Self {
        self.reference = Some(trajectory);
        self
    }

    /// The trajectory it is measured against, if any.
    pub fn reference(&self) -> Option<&AnyTrajectory> {
        self.reference.as_ref()
    }
}

impl ControlPolicy for OpenLoop {
    fn update(&mut self, t: f64, _measured: &Measurement) -> Command {
        Command {
            torques: self.torques,
            telemetry: self.reference.as_ref().map(|tr| Telemetry {
                reference: tr.sample(t),
                tracking: TrackingPoint::AxleMidpoint,
                control: None,
            }),
        }
    }
}

impl<F: FnMut(f64, &Measurement) -> WheelTorques> ControlPolicy for F {
    fn update(&mut self, t: f64, measured: &Measurement) -> Command {
        self(t, measured).into()
    }
}

/// The closed loop: a tracking controller ([`fractrack_control::Controller`], by default the
/// [`TwoLoopController`]) and the trajectory it tracks. Each update samples the trajectory at
/// `t_k` and calls `step(t_k, pose, twist, reference)` with the measured pose and twist of P0.
///
/// # Example
/// ```
/// use fractrack_control::trajectory::{AnyTrajectory, Circle};
/// use fractrack_control::{InnerLoop, KinematicController, Pose2, Preset, TrackingPoint, TwoLoopController};
/// use fractrack_sim::observer::MetricsObserver;
/// use fractrack_sim::plant::{RobotParams, SlipPlant};
/// use fractrack_sim::run::{ClosedLoop, Simulation};
/// let inner = InnerLoop::builder(Preset::Pid).build().unwrap();
/// let two = TwoLoopController::new(KinematicController::default(), inner, TrackingPoint::default()).unwrap();
/// let mut ctl = ClosedLoop::two_loop(two, AnyTrajectory::Circle(Circle::default()));
/// let plant = SlipPlant::new(RobotParams::default()).unwrap();
/// let sim = Simulation::new(plant, Pose2::default(), 0.001, 2000, Default::default()).unwrap();
/// let mut metrics = MetricsObserver::new(0.001, 2000).unwrap();
/// sim.run(&mut ctl, &mut [&mut metrics]).unwrap();
/// let m = metrics.metrics().unwrap();
/// assert!(m.max_error >= 1.0 && m.final_error < m.max_error); // starts 1 m off, closes in
/// ```
#[derive(Debug, Clone)]
pub struct ClosedLoop<C = TwoLoopController, T = AnyTrajectory> {
    controller: C,
    trajectory: T,
    tracking: TrackingPoint,
}

impl<C: fractrack_control::Controller, T: Trajectory> ClosedLoop<C, T> {
    /// `controller` tracking `trajectory` with the point `tracking` (which the metrics measure).
    pub fn new(controller: C, trajectory: T, tracking: TrackingPoint) -> Self {
        Self {
            controller,
            trajectory,
            tracking,
        }
    }

    /// The controller.
    pub fn controller(&self) -> &C {
        &self.controller
    }

    /// The trajectory.
    pub fn trajectory(&self) -> &T {
        &self.trajectory
    }
}

impl<T: Trajectory> ClosedLoop<TwoLoopController, T> {
    /// The two-loop controller on `trajectory`, measuring the point it tracks.
    pub fn two_loop(controller: TwoLoopController, trajectory: T) -> Self {
        let tracking = controller.tracking_point();
        Self::new(controller, trajectory, tracking)
    }
}

impl<C: fractrack_control::Controller, T: Trajectory> ControlPolicy for ClosedLoop<C, T> {
    fn update(&mut self, t: f64, measured: &Measurement) -> Command {
        self.update_with_heading(t, measured, None)
    }

    /// [`fractrack_control::Controller::step_with_heading`]: the controller takes the
    /// executor's sine and cosine of the heading, when given, instead of evaluating them again.
    /// Never inlined (into [`ControlPolicy::update`]): so the controller's step has one call
    /// site, here, and is inlined into it whole (callgrind: about 1 % fewer instructions per
    /// run than with two copies and an out-of-line step).
    #[inline(never)]
    fn update_with_heading(
        &mut self,
        t: f64,
        measured: &Measurement,
        sin_cos_phi: Option<(f64, f64)>,
    ) -> Command {
        let reference = self.trajectory.sample(t);
        let out = self.controller.step_with_heading(
            t,
            &measured.pose,
            sin_cos_phi,
            &measured.twist,
            &reference,
        );
        Command {
            torques: out.inner.torques,
            telemetry: Some(Telemetry {
                reference,
                tracking: self.tracking,
                control: Some(out),
            }),
        }
    }

    fn reset(&mut self) {
        self.controller.reset();
    }
}

/// How the plant is integrated over one control period (a scenario's
/// `[simulation.integrator]`, read through `scenario::kind`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum IntegratorChoice {
    /// classical RK4 with `substeps` equal steps per control period (default 1)
    Rk4 {
        /// steps per control period, >= 1
        #[serde(default = "one")]
        substeps: usize,
    },
    /// adaptive Dormand–Prince 5(4), restarted on each control period (the torques jump there)
    Dopri5(Dopri5Options),
}

fn one() -> usize {
    1
}

impl Default for IntegratorChoice {
    fn default() -> Self {
        IntegratorChoice::Rk4 { substeps: 1 }
    }
}

/// What a finished run reports.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunSummary {
    /// number of control steps `n` (the run has `n + 1` samples)
    pub steps: usize,
    /// `t_n = n · dt`, s
    pub final_time: f64,
    /// counters of the adaptive integrator, if it was used
    pub dopri5: Option<Dopri5Stats>,
}

/// A plant, its initial state and the timing of a run: everything except the controller and
/// the observers, which [`Simulation::run`] takes from outside.
#[derive(Debug, Clone)]
pub struct Simulation<P: Plant> {
    plant: P,
    initial: P::State,
    dt: f64,
    steps: usize,
    integrator: IntegratorChoice,
    disturbances: Disturbances,
    divergence_bound: f64,
    sensing: Sensing,
    drive: Option<DriveLimit>,
}

impl<P: Plant> Simulation<P> {
    /// A run of `steps` control periods of `dt` seconds, starting at rest with P0 at
    /// `initial_pose`. Validates `dt` and the integrator options once.
    pub fn new(
        plant: P,
        initial_pose: Pose2,
        dt: f64,
        steps: usize,
        integrator: IntegratorChoice,
    ) -> Result<Self, SimError> {
        let initial = plant.initial_state(initial_pose);
        Self::from_state(plant, initial, dt, steps, integrator)
    }

    /// Like [`Simulation::new`] but from an arbitrary initial state.
    pub fn from_state(
        plant: P,
        initial: P::State,
        dt: f64,
        steps: usize,
        integrator: IntegratorChoice,
    ) -> Result<Self, SimError> {
        positive("dt", dt)?;
        match integrator {
            IntegratorChoice::Rk4 { substeps: 0 } => {
                return Err(SimError::InvalidParameter {
                    name: "substeps".to_owned(),
                    value: 0.0,
                    requirement: "must be at least 1",
                });
            }
            IntegratorChoice::Dopri5(o) => o.validate()?,
            IntegratorChoice::Rk4 { .. } => {}
        }
        check_finite(&initial, 0.0)?;
        Ok(Self {
            plant,
            initial,
            dt,
            steps,
            integrator,
            disturbances: Disturbances::default(),
            divergence_bound: DEFAULT_DIVERGENCE_BOUND,
            sensing: Sensing::Truth,
            drive: None,
        })
    }

    /// The same run with the controller measuring through `sensing` (default
    /// [`Sensing::Truth`]).
    pub fn with_sensing(mut self, sensing: Sensing) -> Self {
        self.sensing = sensing;
        self
    }

    /// The same run with the drive's limit on the plant's side: whatever the controller
    /// commands (and any torque noise), each wheel gets at most the torque the drive gives at
    /// its true speed at `t_k` (docs/realistic.md §1; `drive` built with the plant's true
    /// half-track). `None` (default): the torques act as commanded.
    pub fn with_drive(mut self, drive: Option<DriveLimit>) -> Self {
        self.drive = drive;
        self
    }

    /// How the controller measures.
    pub fn sensing(&self) -> Sensing {
        self.sensing
    }

    /// The drive's limit on the plant's side.
    pub fn drive(&self) -> Option<DriveLimit> {
        self.drive
    }

    /// The same run with disturbances (external wrench, noise); validates them.
    pub fn with_disturbances(mut self, disturbances: Disturbances) -> Result<Self, SimError> {
        if let Some(f) = &disturbances.force {
            f.validate("disturbances.force")?;
        }
        disturbances.noise.validate()?;
        self.disturbances = disturbances;
        Ok(self)
    }

    /// The same run with another divergence bound on the position error, m (> 0; default
    /// [`DEFAULT_DIVERGENCE_BOUND`]; `f64::INFINITY` for none).
    pub fn with_divergence_bound(mut self, bound: f64) -> Result<Self, SimError> {
        if bound.is_nan() || bound <= 0.0 {
            return Err(SimError::InvalidParameter {
                name: "divergence_bound".to_owned(),
                value: bound,
                requirement: "must be positive",
            });
        }
        self.divergence_bound = bound;
        Ok(self)
    }

    /// The disturbances.
    pub fn disturbances(&self) -> &Disturbances {
        &self.disturbances
    }

    /// The divergence bound on the position error, m.
    pub fn divergence_bound(&self) -> f64 {
        self.divergence_bound
    }

    /// The plant.
    pub fn plant(&self) -> &P {
        &self.plant
    }

    /// The control period, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The number of control steps `n`.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Runs the simulation: `n + 1` samples to every observer, then `finish` on each.
    /// Returns the final state with the summary. Allocation-free per step apart from what the
    /// observers do.
    ///
    /// A run that diverges — a non-finite state ([`SimError::NonFiniteState`]) or a position
    /// error beyond the divergence bound or not finite ([`SimError::Diverged`]) — stops there:
    /// the observers have seen every sample up to the offending one (for the error bound: that
    /// sample included), `finish` is called on each so that they can write what they have,
    /// and the error names the time and what blew up. An observer's own error stops the run at
    /// once, without `finish`.
    pub fn run_with_state(
        &self,
        controller: &mut dyn ControlPolicy,
        observers: &mut [&mut dyn Observer],
    ) -> Result<(RunSummary, P::State), SimError> {
        let result = self.step_loop(controller, observers);
        if let Err(e) = &result {
            if e.is_divergence() {
                for obs in observers.iter_mut() {
                    obs.finish()?;
                }
            }
            return result;
        }
        for obs in observers.iter_mut() {
            obs.finish()?;
        }
        result
    }

    fn step_loop(
        &self,
        controller: &mut dyn ControlPolicy,
        observers: &mut [&mut dyn Observer],
    ) -> Result<(RunSummary, P::State), SimError> {
        let plant = &self.plant;
        let mut y = self.initial;
        enum Stepper {
            Rk4(usize),
            Dopri5(Dopri5),
        }
        let mut stepper = match self.integrator {
            IntegratorChoice::Dopri5(o) => Stepper::Dopri5(Dopri5::new(o)?),
            IntegratorChoice::Rk4 { substeps } => Stepper::Rk4(substeps),
        };
        let mut noise = NoiseSource::new(&self.disturbances.noise);
        let force = self.disturbances.force;
        let mut odometry = match self.sensing {
            Sensing::Truth => None,
            Sensing::Odometry(enc) => Some(Odometry::new(
                enc,
                plant.reference_pose(&self.initial),
                self.dt,
            )),
        };
        let n = self.steps;
        // (sin φ, cos φ) of the current state: one evaluation per sample for the outputs and
        // the integration step
        let mut heading = plant.heading_sin_cos(&y);
        for k in 0..=n {
            let t = k as f64 * self.dt;
            let outputs = plant.outputs_with(&y, heading);
            let sensed = match &mut odometry {
                None => Measurement {
                    pose: outputs.pose,
                    twist: outputs.twist,
                },
                Some(o) => o.update(plant.wheel_angles(&y)),
            };
            let m = noise.measurement();
            let measured = Measurement {
                pose: Pose2::new(
                    sensed.pose.x + m[0],
                    sensed.pose.y + m[1],
                    sensed.pose.phi + m[2],
                ),
                twist: Twist::new(sensed.twist.v + m[3], sensed.twist.omega + m[4]),
            };
            // one sincos per heading and step: the controller takes the one at hand when the
            // measured heading is its angle bit for bit (no heading noise, or a zero draw): the
            // true heading's (`heading_sin_cos` is `libm::sincos` of the CoM pose's heading),
            // or the odometry's when its update computed it
            let same = |phi: f64| phi.to_bits() == measured.pose.phi.to_bits();
            let known = match &odometry {
                None => same(outputs.com.phi).then_some(heading),
                Some(o) => o.heading_sin_cos().filter(|_| same(sensed.pose.phi)),
            };
            let Command { torques, telemetry } =
                controller.update_sensed(t, &measured, known, &outputs.pose);
            let last = k == n || controller.finished();
            let applied = if !last {
                let nz = noise.torque();
                let (r, l) = (torques.right + nz[0], torques.left + nz[1]);
                match &self.drive {
                    None => WheelTorques::new(r, l),
                    Some(d) => {
                        let [sr, sl] = d.wheel_speeds(&outputs.twist);
                        WheelTorques::new(d.clip(r, sr), d.clip(l, sl))
                    }
                }
            } else {
                torques
            };
            let mut sample = Sample {
                k,
                t,
                last,
                outputs,
                measured,
                torques,
                applied,
                telemetry,
                e: None,
            };
            if let Some(tel) = &telemetry {
                let p = sample.tracked();
                sample.e = Some(libm::hypot(tel.reference.x - p.x, tel.reference.y - p.y));
            }
            for obs in observers.iter_mut() {
                obs.observe(&sample)?;
            }
            if let Some((time, fault)) = controller.fault() {
                return Err(SimError::TrackerFailed { time, fault });
            }
            if let Some(e) = sample.e
                && (e.is_nan() || e > self.divergence_bound)
            {
                return Err(SimError::Diverged {
                    time: t,
                    error: e,
                    bound: self.divergence_bound,
                });
            }
            if last {
                return Ok((
                    RunSummary {
                        steps: k,
                        final_time: t,
                        dopri5: match stepper {
                            Stepper::Dopri5(d) => Some(d.stats()),
                            Stepper::Rk4(_) => None,
                        },
                    },
                    y,
                ));
            }
            let t1 = (k + 1) as f64 * self.dt;
            if let (Stepper::Rk4(1), None) = (&stepper, &force) {
                plant.rk4_step(t, t1 - t, &mut y, heading, applied);
                check_finite(&y, t1)?;
                heading = plant.heading_sin_cos(&y);
                continue;
            }
            // substeps without an external force: the plant's own substeps, the same bits as
            // the generic stages below (Plant::rk4_substeps)
            if let (Stepper::Rk4(m), None) = (&stepper, &force) {
                plant.rk4_substeps(t, t1 - t, *m, &mut y, heading, applied);
                check_finite(&y, t1)?;
                heading = plant.heading_sin_cos(&y);
                continue;
            }
            let mut f = |tt: f64, s: &P::State, d: &mut P::State| match &force {
                None => plant.rhs(tt, s, applied, d),
                Some(fe) => plant.rhs_with_wrench(tt, s, applied, &fe.at(tt), d),
            };
            match &mut stepper {
                Stepper::Dopri5(dp) => dp.integrate(&mut f, t, t1, &mut y)?,
                Stepper::Rk4(1) => Rk4::step(&mut f, t, t1 - t, &mut y),
                Stepper::Rk4(m) => {
                    let h = (t1 - t) / *m as f64;
                    for j in 0..*m {
                        Rk4::step(&mut f, t + j as f64 * h, h, &mut y);
                    }
                }
            }
            check_finite(&y, t1)?;
            heading = plant.heading_sin_cos(&y);
        }
        Ok((
            RunSummary {
                steps: n,
                final_time: n as f64 * self.dt,
                dopri5: match stepper {
                    Stepper::Dopri5(d) => Some(d.stats()),
                    Stepper::Rk4(_) => None,
                },
            },
            y,
        ))
    }

    /// [`Simulation::run_with_state`] without the final state.
    pub fn run(
        &self,
        controller: &mut dyn ControlPolicy,
        observers: &mut [&mut dyn Observer],
    ) -> Result<RunSummary, SimError> {
        self.run_with_state(controller, observers).map(|(s, _)| s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observer::Recorder;
    use crate::plant::{RobotParams, SlipPlant};

    #[test]
    fn time_grid_is_a_product() {
        let plant = SlipPlant::new(RobotParams::default()).unwrap();
        let sim =
            Simulation::new(plant, Pose2::default(), 0.001, 3000, Default::default()).unwrap();
        let mut rec = Recorder::default();
        sim.run(&mut OpenLoop::new(WheelTorques::default()), &mut [&mut rec])
            .unwrap();
        assert_eq!(rec.samples.len(), 3001);
        assert_eq!(rec.samples[3000].t, 3.0);
        assert!(rec.samples[3000].last);
        assert_eq!(rec.samples[2999].t, 2999.0 * 0.001);
    }

    #[test]
    fn divergence_names_time_and_quantity() {
        // a huge torque with a step far beyond RK4's stability limit (C = 500: 1.35 ms)
        let plant = SlipPlant::new(RobotParams::default()).unwrap();
        let sim =
            Simulation::new(plant, Pose2::default(), 0.01, 100_000, Default::default()).unwrap();
        let err = sim
            .run(&mut OpenLoop::new(WheelTorques::new(1.0, 1.0)), &mut [])
            .unwrap_err();
        match err {
            SimError::NonFiniteState { time, quantity } => {
                assert!(time > 0.0 && time < 1000.0);
                assert!(!quantity.is_empty() && quantity != "state");
            }
            e => panic!("{e}"),
        }
    }

    /// A policy whose tracker faults at `t ≥ 0.005` s.
    struct Faulting;

    impl ControlPolicy for Faulting {
        fn update(&mut self, _t: f64, _m: &Measurement) -> Command {
            WheelTorques::new(0.1, 0.1).into()
        }
        fn fault(&self) -> Option<(f64, fractrack_trackers::TrackerFault)> {
            // the time of the step it faulted at (the executor asks after each step)
            None
        }
    }

    #[test]
    fn a_tracker_fault_ends_the_run_with_its_time() {
        struct FaultAt {
            k: usize,
            fault: Option<(f64, fractrack_trackers::TrackerFault)>,
        }
        impl ControlPolicy for FaultAt {
            fn update(&mut self, t: f64, _m: &Measurement) -> Command {
                self.k += 1;
                if self.k == 6 {
                    self.fault = Some((
                        t,
                        fractrack_trackers::TrackerFault::Solver {
                            solver: "Clarabel",
                            status: "PrimalInfeasible",
                        },
                    ));
                }
                WheelTorques::default().into()
            }
            fn fault(&self) -> Option<(f64, fractrack_trackers::TrackerFault)> {
                self.fault
            }
        }
        let plant = SlipPlant::new(RobotParams::default()).unwrap();
        let sim = Simulation::new(plant, Pose2::default(), 0.001, 100, Default::default()).unwrap();
        let mut rec = Recorder::default();
        let e = sim
            .run(&mut FaultAt { k: 0, fault: None }, &mut [&mut rec])
            .unwrap_err();
        assert!(e.is_divergence());
        assert_eq!(e.time(), Some(0.005));
        assert_eq!(
            e.to_string(),
            "the tracker failed at t = 0.005 s: the Clarabel solver stopped with status \
             PrimalInfeasible"
        );
        // the observers saw every sample up to the faulting one
        assert_eq!(rec.samples.len(), 6);
        // a policy without a tracker never faults
        sim.run(&mut Faulting, &mut []).unwrap();
    }

    #[test]
    fn dopri5_and_substepped_rk4_agree() {
        let plant = SlipPlant::new(RobotParams::default()).unwrap();
        let tau = WheelTorques::new(0.2, 0.1);
        let run = |ic: IntegratorChoice| {
            let sim = Simulation::new(plant.clone(), Pose2::default(), 0.001, 1000, ic).unwrap();
            sim.run_with_state(&mut OpenLoop::new(tau), &mut [])
                .unwrap()
                .1
        };
        let a = run(IntegratorChoice::Rk4 { substeps: 4 });
        let b = run(IntegratorChoice::Dopri5(Dopri5Options {
            rtol: 1e-11,
            atol: 1e-13,
            ..Dopri5Options::default()
        }));
        for i in 0..14 {
            assert!((a.0[i] - b.0[i]).abs() < 1e-9 * (1.0 + a.0[i].abs()), "{i}");
        }
    }
}
