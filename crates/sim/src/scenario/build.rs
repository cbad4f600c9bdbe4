//! Validating a scenario once and building what runs it.

use fractrack_control::trajectory::{AnyTrajectory, Trajectory};
use fractrack_control::{Method, Preset, TwoLoopController, WheelTorques, builtin};
use fractrack_fractional::number;

use super::controller::{Limits, Schedulers, build_two_loop_with, scheduler_from_engine};
use super::*;
use crate::error::{SimError, finite, positive};
use crate::observer::Observer;
use crate::plant::{AnyPlant, NoSlipPlant, RobotParams, SlipPlant};
use crate::run::{ClosedLoop, ControlPolicy, OpenLoop, RunSummary, Simulation};
use crate::tracking::max_periods;
use crate::trajectory_table::{TrajectoryTable, TrajectoryTables};

/// What a built scenario makes a fresh controller from, for every run. The closed loop keeps
/// the controller built (and so validated) once, by [`Scenario::build`], and never steps it:
/// every run steps a copy of it, so that every run starts from zero history whatever an
/// earlier run did, and the controller (its fractional operators' coefficients, the fuzzy
/// scheduler's compilation) is built once per built scenario, not again for each run.
#[derive(Debug, Clone)]
enum Prototype {
    OpenLoop(OpenLoop),
    ClosedLoop(Box<ClosedLoopRecipe>),
    /// a `[tracker]` over the inner loop of `[controller]` (built once, copied for each run)
    Tracker(Box<crate::tracking::TrackerPolicy>),
}

#[derive(Debug, Clone)]
struct ClosedLoopRecipe {
    /// the controller as built: never stepped
    controller: TwoLoopController,
    dt: f64,
    /// the run's control steps `n`; its duration is `n·dt`
    steps: usize,
    trajectory: AnyTrajectory,
}

impl ClosedLoopRecipe {
    /// Builds the controller once (the errors are the scenario's).
    fn new(
        preset: Preset,
        spec: &TwoLoopSpec,
        robot: &RobotParams,
        dt: f64,
        steps: usize,
        trajectory: AnyTrajectory,
        limits: &Limits,
    ) -> Result<Self, SimError> {
        let controller = two_loop_controller(preset, spec, robot, dt, steps, limits)?;
        Ok(Self {
            controller,
            dt,
            steps,
            trajectory,
        })
    }

    /// A fresh closed loop: a copy of the controller on the trajectory.
    fn build(&self) -> ClosedLoop<TwoLoopController, AnyTrajectory> {
        ClosedLoop::two_loop(self.controller.clone(), self.trajectory.clone())
    }

    /// The closed loop on the trajectory's samples on the run's grid: from `tables`, shared
    /// with every other run it is handed to of the same trajectory, `dt` and `n`
    /// ([`TrajectoryTables::get`]), else tabulated for this run alone; the same numbers as
    /// [`ClosedLoopRecipe::build`].
    fn build_tabulated(
        &self,
        tables: Option<&TrajectoryTables>,
    ) -> ClosedLoop<TwoLoopController, TrajectoryTable> {
        let table = match tables {
            Some(t) => t.get(&self.trajectory, self.dt, self.steps),
            None => TrajectoryTable::new(&self.trajectory, self.dt, self.steps),
        };
        ClosedLoop::two_loop(self.controller.clone(), table)
    }
}

/// The two-loop controller of `preset` with `spec` (its scheduler or ANFIS models loaded),
/// built once for a run of `steps` steps of `dt`: what a closed loop steps, and whose inner loop
/// a tracker on the full robot drives.
pub(super) fn two_loop_controller(
    preset: Preset,
    spec: &TwoLoopSpec,
    robot: &RobotParams,
    dt: f64,
    steps: usize,
    limits: &Limits,
) -> Result<TwoLoopController, SimError> {
    let fis = spec.fis.as_deref().unwrap_or(builtin::NAME);
    let scheduler = if preset.is_fuzzy() {
        Some(scheduler_from_engine(load_fis(fis)?, fis)?)
    } else {
        None
    };
    let anfis = if preset.is_anfis() {
        Some(spec.anfis_scheduler()?)
    } else {
        None
    };
    let controller = build_two_loop_with(
        preset,
        spec,
        robot,
        dt,
        steps as f64 * dt,
        Schedulers { scheduler, anfis },
        limits,
    )?;
    Ok(controller)
}

/// A validated scenario, ready to run (any number of times, from any thread: it is `Send +
/// Sync`, and every run starts from a fresh copy of the controller, built once).
#[derive(Debug, Clone)]
pub struct BuiltScenario {
    /// the plant (the model `robot.model` names), initial state and timing
    pub simulation: Simulation<AnyPlant>,
    /// the controller's specification
    pub controller: ControllerSpec,
    scenario: Scenario,
    prototype: Prototype,
    trajectory: Option<&'static str>,
}

impl BuiltScenario {
    /// Number of control steps `n = round(duration / dt)`.
    pub fn steps(&self) -> usize {
        self.simulation.steps()
    }

    /// The control period, s.
    pub fn dt(&self) -> f64 {
        self.simulation.dt()
    }

    /// The scenario with every default filled in (the duration too): its TOML
    /// ([`BuiltScenario::filled_toml`]) re-runs to identical output.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The filled-in scenario as TOML.
    pub fn filled_toml(&self) -> Result<String, SimError> {
        self.scenario.to_toml_string()
    }

    /// The trajectory's name (`circle`, …), if the scenario has one.
    pub fn trajectory_name(&self) -> Option<&'static str> {
        self.trajectory
    }

    /// The controller's kind (`fuzzy-fopidf`, `open-loop`, …).
    pub fn controller_name(&self) -> &'static str {
        self.controller.name()
    }

    /// Whether the run is closed-loop (a two-loop controller on a trajectory).
    pub fn is_closed_loop(&self) -> bool {
        matches!(self.prototype, Prototype::ClosedLoop(_))
    }

    /// The reference trajectory (closed loop, or open loop with a `[trajectory]`), if any.
    pub fn trajectory(&self) -> Option<&AnyTrajectory> {
        match &self.prototype {
            Prototype::OpenLoop(o) => o.reference(),
            Prototype::ClosedLoop(c) => Some(&c.trajectory),
            // a tracker follows a path (its polyline), not a time-indexed trajectory
            Prototype::Tracker(_) => None,
        }
    }

    /// Whether the run tracks a reference (closed loop, or open loop with a trajectory), so
    /// that it has metrics.
    pub fn has_reference(&self) -> bool {
        self.trajectory.is_some()
    }

    /// A fresh controller for one run: a copy of the one [`Scenario::build`] built, never
    /// stepped (it cannot fail; the `Result` is kept for the callers written when it was
    /// built anew here).
    pub fn controller(&self) -> Result<Box<dyn ControlPolicy + Send>, SimError> {
        self.controller_with(None)
    }

    /// [`Self::controller`], its trajectory's samples from `tables` where given (shared by
    /// the runs of a study).
    pub fn controller_with(
        &self,
        tables: Option<&TrajectoryTables>,
    ) -> Result<Box<dyn ControlPolicy + Send>, SimError> {
        Ok(match &self.prototype {
            Prototype::OpenLoop(o) => Box::new(o.clone()),
            Prototype::ClosedLoop(c) => Box::new(c.build_tabulated(tables)),
            Prototype::Tracker(t) => Box::new((**t).clone()),
        })
    }

    /// The tracker over the inner loop, as built (never stepped), when the scenario has a
    /// `[tracker]` (for callers that run its parts elsewhere, e.g. the ROS 2 robot node).
    pub fn tracker_policy(&self) -> Option<&crate::tracking::TrackerPolicy> {
        match &self.prototype {
            Prototype::Tracker(t) => Some(t),
            Prototype::OpenLoop(_) | Prototype::ClosedLoop(_) => None,
        }
    }

    /// A fresh closed-loop controller (`None` for open loop), for callers that step it
    /// themselves (benchmarks, custom executors).
    pub fn closed_loop(
        &self,
    ) -> Option<Result<ClosedLoop<TwoLoopController, AnyTrajectory>, SimError>> {
        match &self.prototype {
            Prototype::OpenLoop(_) | Prototype::Tracker(_) => None,
            Prototype::ClosedLoop(c) => Some(Ok(c.build())),
        }
    }

    /// Runs the scenario through the executor with the given observers (see
    /// [`Simulation::run`] for what happens on divergence).
    pub fn run(&self, observers: &mut [&mut dyn Observer]) -> Result<RunSummary, SimError> {
        self.run_with(observers, None)
    }

    /// [`Self::run`], the trajectory's samples from `tables` where given.
    pub fn run_with(
        &self,
        observers: &mut [&mut dyn Observer],
        tables: Option<&TrajectoryTables>,
    ) -> Result<RunSummary, SimError> {
        let mut ctl = self.controller_with(tables)?;
        self.simulation.run(ctl.as_mut(), observers)
    }
}

impl Scenario {
    /// Validates everything once and builds the plant, initial state, timing, trajectory and
    /// controller. Errors name the key and value (`robot.mass = -1: must be positive and
    /// finite`).
    pub fn build(&self) -> Result<BuiltScenario, SimError> {
        let params = self.robot.params;
        params.validate().map_err(|e| e.with_prefix("robot"))?;
        let plant_params = match &self.disturbances.mismatch {
            Some(m) => {
                let p = m.apply(&params)?;
                p.validate()
                    .map_err(|e| e.with_prefix("disturbances.mismatch (plant)"))?;
                p
            }
            None => params,
        };
        if self.robot.model == PlantModel::LaggedUnicycle {
            return Err(SimError::Build {
                section: "robot.model = \"lagged-unicycle\"".to_owned(),
                message: "the lagged unicycle runs its [tracker] directly, without the torque \
                          executor (Scenario::build_tracker_run)"
                    .to_owned(),
            });
        }
        if self.robot.response.is_some() {
            return Err(SimError::Build {
                section: "robot.response".to_owned(),
                message: "only with robot.model = \"lagged-unicycle\"".to_owned(),
            });
        }
        let Some(controller) = &self.controller else {
            return Err(SimError::MissingKey {
                name: "controller".to_owned(),
                reason: "the scenario has no [controller] table (required)",
            });
        };
        if let (None, Some(p)) = (&self.tracker, self.simulation.protocol) {
            return Err(SimError::Build {
                section: format!("simulation.protocol = {p:?}"),
                message: "only with a [tracker]".to_owned(),
            });
        }
        if let (Some(_), Some(ProtocolName::Path)) = (&self.tracker, self.simulation.protocol) {
            return Err(SimError::Build {
                section: "simulation.protocol = \"path\"".to_owned(),
                message: "the goal-and-settle protocol runs on the lagged unicycle; on the full \
                          robot a tracker runs for simulation.duration (protocol = \"duration\")"
                    .to_owned(),
            });
        }
        let init = self.robot.initial;
        finite("robot.initial.x", init.x)?;
        finite("robot.initial.y", init.y)?;
        finite("robot.initial.phi", init.phi)?;
        let tracked = self
            .tracker
            .as_ref()
            .map(|_| self.tracker_path())
            .transpose()?;
        let trajectory = match (&tracked, &self.trajectory) {
            (Some(_), Some(t)) if t.path_name().is_some() => None,
            (_, t) => t
                .as_ref()
                .map(|t| t.build_with(&self.limits.commands()))
                .transpose()?,
        };
        if let ControllerSpec::OpenLoop(OpenLoopSpec { torques }) = controller {
            if self.tracker.is_some() {
                return Err(SimError::Build {
                    section: "controller.kind = \"open-loop\"".to_owned(),
                    message: "a [tracker] on the full robot commands the inner loop of a \
                              closed-loop [controller] (pid, fopid, …)"
                        .to_owned(),
                });
            }
            finite("controller.torques[0]", torques[0])?;
            finite("controller.torques[1]", torques[1])?;
        } else if trajectory.is_none() && tracked.is_none() {
            return Err(SimError::MissingKey {
                name: "trajectory".to_owned(),
                reason: "a closed-loop controller needs a [trajectory] to track",
            });
        }
        let sim = &self.simulation;
        positive("simulation.dt", sim.dt)?;
        let tracked_duration = match (&tracked, &self.tracker) {
            (Some(p), Some(t)) => Some(max_periods(p.path.length()) as f64 * t.period),
            _ => None,
        };
        let duration = match (sim.duration, &trajectory) {
            (Some(d), _) => d,
            (None, Some(t)) => t.default_duration(),
            (None, None) if tracked_duration.is_some() => tracked_duration.unwrap_or(0.0),
            (None, None) => {
                return Err(SimError::MissingKey {
                    name: "simulation.duration".to_owned(),
                    reason: "an open-loop run without a trajectory needs its length in seconds",
                });
            }
        };
        positive("simulation.duration", duration)?;
        if duration < sim.dt {
            return Err(SimError::InvalidParameter {
                name: "simulation.duration".to_owned(),
                value: duration,
                requirement: "must be at least simulation.dt",
            });
        }
        let n = (duration / sim.dt).round();
        if n.is_nan() || n > MAX_STEPS as f64 {
            return Err(SimError::InvalidParameter {
                name: "simulation.duration".to_owned(),
                value: duration,
                requirement: "gives more than 1e9 steps of simulation.dt",
            });
        }
        if sim.divergence_bound.is_nan() || sim.divergence_bound <= 0.0 {
            return Err(SimError::InvalidParameter {
                name: "simulation.divergence_bound".to_owned(),
                value: sim.divergence_bound,
                requirement: "must be positive",
            });
        }
        if sim.output_every == 0 {
            return Err(SimError::InvalidParameter {
                name: "simulation.output_every".to_owned(),
                value: 0.0,
                requirement: "must be at least 1",
            });
        }
        let steps = n as usize;
        if !sim.allow_expensive {
            check_work_budget(steps, &self.simulation.integrator, controller)?;
        }
        self.limits.validate()?;
        if let (Some(t), Some(_), ControllerSpec::TwoLoop { spec, .. }) = (
            self.limits.torque_max,
            spec_torque_limit(controller),
            controller,
        ) {
            return Err(SimError::Build {
                section: format!(
                    "controller.torque_limit = {}, limits.torque_max = {}",
                    number(spec.torque_limit.unwrap_or(f64::NAN)),
                    number(t)
                ),
                message: "two drive limits: give one (limits.torque_max, with its profile, also \
                          limits the controller)"
                    .to_owned(),
            });
        }
        // the controller's belief of the drive (nominal half-track) and the plant's drive
        // (its true half-track)
        let limits = Limits {
            drive: self.limits.drive(params.half_track)?,
            commands: self.limits.commands(),
        };
        let plant_drive = self.limits.drive(plant_params.half_track)?;
        let sensing = self.sensing.build(&params)?;
        let pose = tracked.as_ref().map_or(init, |t| t.start);
        let choice = self.simulation.integrator;
        let disturbances = self.disturbances.disturbances();
        let wrap = |e: SimError| e.with_prefix("simulation.integrator");
        let plant = match self.robot.model {
            PlantModel::Slip => AnyPlant::Slip(SlipPlant::new(plant_params)?),
            PlantModel::NoSlip => AnyPlant::NoSlip(NoSlipPlant::new(plant_params)?),
            // refused above: the lagged unicycle does not run through this executor
            PlantModel::LaggedUnicycle => AnyPlant::NoSlip(NoSlipPlant::new(plant_params)?),
        };
        let simulation = Simulation::new(plant, pose, sim.dt, steps, choice)
            .map_err(wrap)?
            .with_disturbances(disturbances)?
            .with_divergence_bound(sim.divergence_bound)?
            .with_sensing(sensing)
            .with_drive(plant_drive);
        let trajectory_name = match &tracked {
            Some(t) => Some(t.name),
            None => trajectory.as_ref().map(|t| t.name()),
        };
        let prototype = match (controller, trajectory, &self.tracker, tracked) {
            (ControllerSpec::TwoLoop { preset, spec }, _, Some(t), Some(tp)) => {
                let ctx = self.tracker_context(t, None)?;
                let tracker = match &t.kind {
                    TrackerKind::Tracker(p) => {
                        p.build(&ctx).map_err(|source| SimError::Tracker {
                            section: "tracker".to_owned(),
                            source,
                        })?
                    }
                    TrackerKind::OpenLoop { .. } => {
                        return Err(SimError::Build {
                            section: "tracker.kind = \"open-loop\"".to_owned(),
                            message: "(v, ω) command files drive the lagged unicycle; the full \
                                      robot's open loop is [controller] kind = \"open-loop\" \
                                      (torques)"
                                .to_owned(),
                        });
                    }
                };
                let ratio = t.period / sim.dt;
                let every = libm::round(ratio);
                if !(every >= 1.0 && (ratio - every).abs() <= 1e-9 * ratio) {
                    return Err(SimError::InvalidParameter {
                        name: "tracker.period".to_owned(),
                        value: t.period,
                        requirement: "must be a whole multiple of simulation.dt",
                    });
                }
                let limiter = fractrack_control::CommandLimiter::new(ctx.limits, t.period)
                    .map_err(|source| SimError::Control {
                        section: "limits".to_owned(),
                        source,
                    })?;
                let two = two_loop_controller(*preset, spec, &params, sim.dt, steps, &limits)?;
                let history = fractrack_trackers::Tracker::history_capacity(&tracker).max(16);
                Prototype::Tracker(Box::new(crate::tracking::TrackerPolicy::new(
                    tracker,
                    tp.path,
                    tp.goal,
                    t.speed,
                    two.inner().clone(),
                    limiter,
                    every as usize,
                    history,
                )))
            }
            (c, tr, _, _) => match (c, tr) {
                (ControllerSpec::OpenLoop(OpenLoopSpec { torques }), tr) => {
                    let o = OpenLoop::new(WheelTorques::new(torques[0], torques[1]));
                    Prototype::OpenLoop(match tr {
                        Some(tr) => o.with_reference(tr),
                        None => o,
                    })
                }
                (ControllerSpec::TwoLoop { preset, spec }, Some(tr)) => {
                    // built (and validated) once: every run steps a copy
                    let recipe =
                        ClosedLoopRecipe::new(*preset, spec, &params, sim.dt, steps, tr, &limits)?;
                    Prototype::ClosedLoop(Box::new(recipe))
                }
                (ControllerSpec::TwoLoop { .. }, None) => {
                    return Err(SimError::MissingKey {
                        name: "trajectory".to_owned(),
                        reason: "a closed-loop controller needs a [trajectory] to track",
                    });
                }
            },
        };
        let mut filled = self.clone();
        filled.simulation.duration = Some(duration);
        Ok(BuiltScenario {
            simulation,
            controller: controller.clone(),
            scenario: filled,
            prototype,
            trajectory: trajectory_name,
        })
    }
}

fn spec_torque_limit(controller: &ControllerSpec) -> Option<f64> {
    controller.two_loop().and_then(|(_, s)| s.torque_limit)
}

/// Refuses, before any work, a run whose integration or Grünwald–Letnikov memory would exceed
/// [`WORK_BUDGET_SUBSTEPS`] or [`WORK_BUDGET_GL`], naming the key and the estimated cost.
fn check_work_budget(
    steps: usize,
    integrator: &crate::run::IntegratorChoice,
    controller: &ControllerSpec,
) -> Result<(), SimError> {
    const LIFT: &str = "set simulation.allow_expensive = true to run it anyway";
    if let crate::run::IntegratorChoice::Rk4 { substeps } = *integrator {
        let work = steps as f64 * substeps as f64;
        if substeps > 1 && work > WORK_BUDGET_SUBSTEPS {
            return Err(SimError::Build {
                section: format!("simulation.integrator.substeps = {substeps}"),
                message: format!(
                    "{steps} control steps × {substeps} substeps = {work:.3e} RK4 steps exceed \
                     the work budget of {WORK_BUDGET_SUBSTEPS:e} ({LIFT})"
                ),
            });
        }
    }
    if let ControllerSpec::TwoLoop { spec, .. } = controller {
        let samples = steps.saturating_add(1);
        let (key, memory) = match spec.method {
            Method::Gl => ("controller.method = \"gl\"".to_owned(), samples),
            Method::GlShort { memory } => (
                format!("controller.gl_memory = {memory}"),
                memory.min(samples),
            ),
            _ => return Ok(()),
        };
        let work = steps as f64 * memory as f64;
        if work > WORK_BUDGET_GL {
            return Err(SimError::Build {
                section: key,
                message: format!(
                    "{steps} control steps × a memory of {memory} samples = {work:.3e} \
                     Grünwald–Letnikov terms per operator exceed the work budget of \
                     {WORK_BUDGET_GL:e} ({LIFT}, or use method = \"gl-short\" with a shorter \
                     gl_memory, or \"soe\")"
                ),
            });
        }
    }
    Ok(())
}
