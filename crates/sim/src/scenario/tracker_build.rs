//! Building the runs of a `[tracker]` (docs/trackers.md §1, §6): its path, and the whole run
//! on the lagged unicycle ([`TrackerScenario`]). On the full robot the tracker joins
//! [`Scenario::build`] as the control policy ([`crate::tracking::TrackerPolicy`]).

use fractrack_control::trajectory::Trajectory;
use fractrack_control::{CommandLimiter, Pose2};
use fractrack_trackers::path_sampling::{SAMPLING_SPACING, sample_trajectory, waypoint_polyline};
use fractrack_trackers::{Path, ResponseParams, TrackerContext};

use super::*;
use crate::error::{finite, positive};
use crate::tracking::path_run::SETTLE_TIME;
use crate::tracking::{CommandTable, Driver, PathRun, PathRunOutput, Protocol, max_periods};

/// The path a tracker follows, its goal and the robot's start.
#[derive(Debug, Clone)]
pub(super) struct TrackedPath {
    /// the path's name (`s_curve`, `circle`, …)
    pub name: &'static str,
    pub path: Path,
    pub goal: Pose2,
    pub start: Pose2,
}

fn tracker_error(section: &str) -> impl FnOnce(fractrack_trackers::TrackerError) -> SimError {
    let section = section.to_owned();
    move |source| SimError::Tracker { section, source }
}

/// The start of a benchmark path's run: the path's own start pose `s` composed with the
/// offset `o` of `[robot.initial]` (a rigid transform in the start pose's frame): position
/// `(s.x + cos s.φ · o.x − sin s.φ · o.y, s.y + sin s.φ · o.x + cos s.φ · o.y)`, heading
/// `wrap(s.φ + o.φ)`. No offset gives the path's start (swath heading π/2); a study's
/// `[random] robot.initial.*` draws so perturb the start of the path, wherever it is.
pub fn start_with_offset(s: Pose2, o: Pose2) -> Pose2 {
    if o == Pose2::default() {
        return s;
    }
    let (sin, cos) = s.phi.sin_cos();
    Pose2::new(
        s.x + cos * o.x - sin * o.y,
        s.y + sin * o.x + cos * o.y,
        fractrack_control::wrap_angle(s.phi + o.phi),
    )
}

impl Scenario {
    /// The tracker's path: a benchmark path (`s_curve`, `swath`: its own start pose composed
    /// with `[robot.initial]` as an offset, [`start_with_offset`]), a waypoint file's polyline, or
    /// today's trajectory over `simulation.duration` (default its own) sampled every 0.05 m of
    /// arc length, the robot starting at `[robot.initial]`. The goal is the path's last pose (swath's: turned by π/2).
    pub(super) fn tracker_path(&self) -> Result<TrackedPath, SimError> {
        let spec = self.trajectory.as_ref().ok_or(SimError::MissingKey {
            name: "trajectory".to_owned(),
            reason: "a [tracker] needs a [trajectory]: the path it follows",
        })?;
        let init = self.robot.initial;
        finite("robot.initial.x", init.x)?;
        finite("robot.initial.y", init.y)?;
        finite("robot.initial.phi", init.phi)?;
        if let Some(b) = spec.benchmark_path() {
            let b = b?;
            let start = start_with_offset(b.start, init);
            return Ok(TrackedPath {
                name: b.name,
                path: b.path,
                goal: b.goal,
                start,
            });
        }
        let trajectory = spec.build_with(&self.limits.commands())?;
        // a waypoint file's path is the waypoints' polyline; any other trajectory is sampled
        let path = match waypoint_polyline(&trajectory) {
            Some(p) => p.map_err(tracker_error("trajectory"))?,
            None => {
                let duration = self
                    .simulation
                    .duration
                    .unwrap_or_else(|| trajectory.default_duration());
                positive("simulation.duration", duration)?;
                sample_trajectory(&trajectory, duration, SAMPLING_SPACING)
                    .map_err(tracker_error("trajectory"))?
            }
        };
        Ok(TrackedPath {
            name: trajectory.name(),
            goal: path.last(),
            start: init,
            path,
        })
    }

    /// The tracker's context and its period and speed checked (the error names
    /// `tracker.period` or `tracker.speed`): on the lagged unicycle (`response` given) or on
    /// the full robot (`None`: its default period, [`TrackerSection::period_on_full_robot`]).
    pub fn tracker_context(
        &self,
        tracker: &TrackerSection,
        response: Option<ResponseParams>,
    ) -> Result<TrackerContext, SimError> {
        // the lagged unicycle's (with a response) at the default 0.05 s; the full robot's
        // paper law by default every dt
        let period = match response {
            Some(_) => tracker.period(),
            None => tracker.period_on_full_robot(self.simulation.dt),
        };
        positive("tracker.period", period)?;
        positive("tracker.speed", tracker.speed)?;
        self.limits.validate()?;
        Ok(TrackerContext {
            period,
            speed: tracker.speed,
            limits: self.limits.commands(),
            response,
            seed: self.disturbances.seed,
        })
    }

    /// Validates a lagged-unicycle scenario (`[robot] model = "lagged-unicycle"` with a
    /// `[tracker]`) once and builds its run. Errors name the key and value; a `[controller]`
    /// is refused (the lagged unicycle takes the tracker's command directly), as are the
    /// sections that act on torques or wheels (`[disturbances]` other than `seed`,
    /// `[sensing]`).
    pub fn build_tracker_run(&self) -> Result<TrackerScenario, SimError> {
        if self.robot.model != PlantModel::LaggedUnicycle {
            return Err(SimError::Build {
                section: "robot.model".to_owned(),
                message: "a tracker run of its own is the lagged unicycle's (model = \
                          \"lagged-unicycle\"); on the full robot the tracker runs through \
                          Scenario::build"
                    .to_owned(),
            });
        }
        if let Some(c) = &self.controller {
            return Err(SimError::Build {
                section: format!("controller (kind = {:?})", c.name()),
                message: "the lagged unicycle has no inner loop (it takes the tracker's (v, ω) \
                          directly): remove [controller]"
                    .to_owned(),
            });
        }
        let Some(tracker) = &self.tracker else {
            return Err(SimError::MissingKey {
                name: "tracker".to_owned(),
                reason: "the lagged unicycle is driven by a [tracker] (or kind = \"open-loop\" \
                         commands)",
            });
        };
        let d = &self.disturbances;
        if d.force.is_some()
            || d.torque_noise.is_some()
            || d.measurement_noise.is_some()
            || d.mismatch.is_some()
        {
            return Err(SimError::Build {
                section: "disturbances".to_owned(),
                message: "the lagged unicycle takes only `seed` (its noise is \
                          robot.response.linear_noise and angular_noise)"
                    .to_owned(),
            });
        }
        if !self.sensing.is_off() {
            return Err(SimError::Build {
                section: "sensing".to_owned(),
                message: "the lagged unicycle has no wheels to count: its pose is measured"
                    .to_owned(),
            });
        }
        let response = self.robot.response.clone().unwrap_or_default().build()?;
        let ctx = self.tracker_context(tracker, Some(response))?;
        // the limiter is built at every run; checked here
        CommandLimiter::new(ctx.limits, ctx.period).map_err(|source| SimError::Control {
            section: "limits".to_owned(),
            source,
        })?;
        let tracked = self.tracker_path()?;
        let driver = match &tracker.kind {
            TrackerKind::Tracker(p) => {
                Driver::Tracker(Box::new(p.build(&ctx).map_err(tracker_error("tracker"))?))
            }
            TrackerKind::OpenLoop { commands } => {
                Driver::OpenLoop(CommandTable::read(std::path::Path::new(commands))?)
            }
        };
        let default_protocol = match tracker.kind {
            TrackerKind::OpenLoop { .. } => ProtocolName::Duration,
            TrackerKind::Tracker(_) => ProtocolName::Path,
        };
        let protocol_name = self.simulation.protocol.unwrap_or(default_protocol);
        let mut filled = self.clone();
        filled.simulation.protocol = Some(protocol_name);
        if let Some(t) = &mut filled.tracker {
            t.period = Some(ctx.period);
        }
        let protocol = match protocol_name {
            ProtocolName::Path => Protocol::Path {
                max_periods: max_periods(tracked.path.length()),
            },
            ProtocolName::Duration => {
                let duration = self.simulation.duration.ok_or(SimError::MissingKey {
                    name: "simulation.duration".to_owned(),
                    reason: "protocol = \"duration\" runs for simulation.duration seconds",
                })?;
                positive("simulation.duration", duration)?;
                let n = libm::round(duration / ctx.period);
                if !(n >= 1.0 && n <= MAX_STEPS as f64) {
                    return Err(SimError::InvalidParameter {
                        name: "simulation.duration".to_owned(),
                        value: duration,
                        requirement: "must give between 1 and 1e9 periods of tracker.period",
                    });
                }
                Protocol::Duration {
                    periods: n as usize,
                }
            }
        };
        // the work budget of the plant (as the full robot's RK4 substeps): periods × substeps,
        // the settling periods included; refused before any work
        let periods = match protocol {
            Protocol::Path { max_periods } => {
                max_periods as f64 + libm::round(SETTLE_TIME / ctx.period).max(1.0)
            }
            Protocol::Duration { periods } => periods as f64,
        };
        let work = periods * f64::from(response.substeps);
        if work > WORK_BUDGET_SUBSTEPS && !self.simulation.allow_expensive {
            // name what makes it large: the substeps, or the periods themselves
            let section = if periods * f64::from(response.substeps.min(5)) <= WORK_BUDGET_SUBSTEPS {
                format!("robot.response.substeps = {}", response.substeps)
            } else {
                let period = fractrack_fractional::number(ctx.period);
                match protocol {
                    Protocol::Path { .. } => format!(
                        "tracker.period = {period} on a path {} m long",
                        fractrack_fractional::number(tracked.path.length())
                    ),
                    Protocol::Duration { .. } => format!(
                        "simulation.duration = {} at tracker.period = {period}",
                        fractrack_fractional::number(self.simulation.duration.unwrap_or(0.0))
                    ),
                }
            };
            return Err(SimError::Build {
                section,
                message: format!(
                    "{periods:.3e} control periods × {} substeps = {work:.3e} plant substeps exceed \
                     the work budget of {WORK_BUDGET_SUBSTEPS:e} (set \
                     simulation.allow_expensive = true to run it anyway)",
                    response.substeps
                ),
            });
        }
        Ok(TrackerScenario {
            run: PathRun {
                path: tracked.path,
                goal: tracked.goal,
                start: tracked.start,
                driver,
                response,
                limits: ctx.limits,
                period: ctx.period,
                seed: ctx.seed,
                protocol,
            },
            path_name: tracked.name,
            plant_name: self.robot.response.as_ref().map_or_else(
                || fractrack_trackers::ResponsePreset::Ideal.name().to_owned(),
                |r| r.preset_name().to_owned(),
            ),
            scenario: filled,
        })
    }
}

/// A validated lagged-unicycle scenario, ready to run (each run starts afresh).
#[derive(Debug, Clone)]
pub struct TrackerScenario {
    /// the run
    pub run: PathRun,
    path_name: &'static str,
    plant_name: String,
    scenario: Scenario,
}

impl TrackerScenario {
    /// The path's name (`s_curve`, `swath`, `circle`, …).
    pub fn path_name(&self) -> &'static str {
        self.path_name
    }

    /// The plant's name as the benchmark's summary gives it: the response preset's.
    pub fn plant_name(&self) -> &str {
        &self.plant_name
    }

    /// The tracker's kind (`lyapunov`, …, `open-loop`).
    pub fn tracker_name(&self) -> &'static str {
        self.run.driver.kind()
    }

    /// The scenario with the protocol filled in.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The filled-in scenario as TOML.
    pub fn filled_toml(&self) -> Result<String, SimError> {
        self.scenario.to_toml_string()
    }

    /// Runs it.
    pub fn execute(&self) -> Result<PathRunOutput, SimError> {
        self.run.run()
    }

    /// The benchmark summary's row of a run's metrics ([`SUMMARY_COLUMNS`]): path, plant,
    /// controller, then the metrics.
    ///
    /// [`SUMMARY_COLUMNS`]: fractrack_results::path_metric::SUMMARY_COLUMNS
    pub fn summary_row(
        &self,
        metrics: &fractrack_results::path_metric::PathMetrics,
    ) -> Vec<String> {
        fractrack_results::path_metric::summary_row(
            self.path_name,
            &self.plant_name,
            self.tracker_name(),
            metrics,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::FRAC_PI_2;

    fn start_of(text: &str) -> Pose2 {
        Scenario::from_toml_str(text, "test")
            .unwrap()
            .tracker_path()
            .unwrap()
            .start
    }

    #[test]
    fn a_benchmark_path_starts_at_its_own_start_composed_with_the_offset() {
        let swath = "[trajectory]\nkind = \"swath\"\n[tracker]\nkind = \"pure-pursuit\"\n\
                     [controller]\nkind = \"pid\"\n";
        // no offset: the path's start, heading π/2
        assert_eq!(start_of(swath), Pose2::new(0.0, 0.0, FRAC_PI_2));
        // an offset of 2 cm ahead and 1 cm left of the start, turned by 0.1 rad: in the
        // start's frame (heading π/2), ahead is +y and left is −x
        let s = start_of(&format!(
            "{swath}[robot.initial]\nx = 0.02\ny = 0.01\nphi = 0.1\n"
        ));
        assert!(
            (s.x - -0.01).abs() < 1e-15 && (s.y - 0.02).abs() < 1e-15,
            "{s:?}"
        );
        assert!((s.phi - (FRAC_PI_2 + 0.1)).abs() < 1e-15);
        // s_curve starts at the origin heading 0: the offset is the start
        let s_curve = swath.replace("swath", "s_curve");
        let s = start_of(&format!(
            "{s_curve}[robot.initial]\nx = 0.02\ny = -0.03\nphi = -0.05\n"
        ));
        assert_eq!(s, Pose2::new(0.02, -0.03, -0.05));
        // the heading wraps to (−π, π]
        let s = start_of(&format!("{swath}[robot.initial]\nphi = 3.0\n"));
        assert!((s.phi - (FRAC_PI_2 + 3.0 - 2.0 * core::f64::consts::PI)).abs() < 1e-12);
    }
}
