//! Scenario files (TOML, scenarios.md): the robot, the trajectory, the controller, the timing
//! and the disturbances; parsed with serde (`deny_unknown_fields` everywhere: an unknown key or
//! a wrong type is an error naming the key), validated once by [`Scenario::build`], written
//! back with every default filled in by [`BuiltScenario::filled_toml`] so that a run can be
//! repeated exactly.
//!
//! ```toml
//! [robot]                      # the robot as the controller believes it (and the plant)
//! contact = "linear-rolling"   # linear-rolling | linear | saturating | paper-coulomb | none
//! # model = "slip"             # slip | no-slip
//! # any RobotParams field: wheel_radius, half_track, axle_offset, mass, ...
//! # [robot.initial]            # initial pose of P0, default x = y = phi = 0
//!
//! [trajectory]                 # required for the closed-loop kinds, optional for open loop
//! kind = "circle"              # line | l-shape | sinusoid | circle | lemniscate | waypoints
//! # circle: v0 = 0.5 (m/s), omega0 = 0.5 (rad/s); lemniscate: A = 1 (m), P = 50 (s), upper
//! # case as scenarios.md names them; waypoints: file = "path.csv" (rows t,x,y; relative to
//! # this file)
//!
//! [controller]
//! kind = "fuzzy-fopidf"        # pid | fopid | fuzzy-pid | fuzzy-fopidf | open-loop
//! # two-loop kinds (control.md; defaults = the paper's): kx = 1.5, ky = 20, kphi = 50,
//! # tracking_point = "p0" | "com", lambda, mu, lambda_f (the preset's orders), n = 100,
//! # method = "soe" | "oustaloup" (oustaloup_order = 5, oustaloup_low = 1e-3,
//! # oustaloup_high = 1e3) | "gl" | "gl-short" (gl_memory, samples), torque_limit (N·m;
//! # absent: none), anti_windup = true;
//! # pid, fopid only: kp = 10, ki = 1.5, kd = 0.35 (both channels);
//! # fuzzy-pid, fuzzy-fopidf only: fis = "builtin:fuzzy-fopidf" (the shipped scheduler,
//! # embedded) or a path to an .fll/.fis/.fcl file (relative to this file). Giving kp to a
//! # fuzzy kind, or fis to a fixed-gain kind, is an error naming the key.
//! # open-loop: torques = [0.1, 0.08] (constant tau_r, tau_l, N·m)
//!
//! [simulation]
//! duration = 12.566            # s; default: the trajectory's default T (n = round(T/dt))
//! dt = 0.001                   # s, control period (default 1 ms)
//! # divergence_bound = 100.0   # m: a larger position error stops the run as diverged
//! # output_every = 1           # time-series row every k-th control step (and the last)
//! # [simulation.integrator]    # kind = "rk4" (substeps = 1) | "dopri5" (rtol, atol, h_min, h_max, max_steps)
//!
//! # [disturbances]             # optional, all off by default: see DisturbancesSection
//! ```
//!
//! Paths (`trajectory.file`, `controller.fis`) are relative to the scenario file's directory
//! and become absolute in the filled-in scenario, so that it re-runs from anywhere. The
//! fractional operators' memory horizon is the run's length `n · dt`.
//!
//! # Example
//! ```
//! use fractrack_sim::scenario::Scenario;
//! let s = Scenario::from_toml_str(
//!     "[controller]\nkind = \"open-loop\"\ntorques = [0.1, 0.08]\n[simulation]\nduration = 0.5\n",
//!     "example",
//! ).unwrap();
//! let built = s.build().unwrap();
//! assert_eq!(built.steps(), 500);
//! let err = Scenario::from_toml_str(
//!     "[robot]\nmass = -1\n[controller]\nkind = \"open-loop\"\ntorques = [0, 0]\n[simulation]\nduration = 1\n",
//!     "bad",
//! ).unwrap().build().unwrap_err();
//! assert_eq!(err.to_string(), "robot.mass = -1: must be positive and finite");
//! ```

use std::path::Path;

use fractrack_control::inner::DEFAULT_N;
use fractrack_control::trajectory::{
    AnyTrajectory, Circle, LShape, Lemniscate, Line, Sinusoid, Trajectory, Waypoints,
};
use fractrack_control::{
    FuzzyScheduler, Gains, InnerLoop, KinematicController, KinematicGains, Method, Pose2, Preset,
    TrackingPoint, TwoLoopController, WheelTorques,
};
use fractrack_formats::Format;
use fractrack_fractional::OustaloupBand;
use serde::{Deserialize, Serialize};

use crate::disturbance::{Disturbances, ExternalForce, ForceProfile, Noise};
use crate::error::{SimError, finite, positive};
use crate::integrate::Dopri5Options;
use crate::observer::Observer;
use crate::plant::{ContactLaw, NoSlipPlant, RobotParams, SlipPlant, Wrench};
use crate::run::{
    ClosedLoop, ControlPolicy, DEFAULT_DIVERGENCE_BOUND, IntegratorChoice, OpenLoop, RunSummary,
    Simulation,
};

/// Largest number of control steps a scenario may ask for.
pub const MAX_STEPS: usize = 1_000_000_000;

/// A whole scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// `[robot]`: the robot as the controller believes it to be, and (without a
    /// `[disturbances.mismatch]`) the plant (all keys optional)
    #[serde(default)]
    pub robot: RobotSection,
    /// `[trajectory]`: the reference (required for the closed-loop kinds)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trajectory: Option<TrajectorySpec>,
    /// `[controller]`: what computes the torques (required)
    pub controller: ControllerSpec,
    /// `[simulation]`: timing and integrator
    #[serde(default)]
    pub simulation: SimulationSection,
    /// `[disturbances]`: optional external wrench, noise and parameter mismatch (all off by
    /// default)
    #[serde(default, skip_serializing_if = "DisturbancesSection::is_off")]
    pub disturbances: DisturbancesSection,
}

/// Which plant model a scenario simulates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlantModel {
    /// the slip model of model.md (default)
    #[default]
    Slip,
    /// its no-slip limit (model.md §8), the fast model for tuning
    NoSlip,
}

/// The initial pose of the reference point P0 (the robot starts at rest).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct InitialPose {
    /// world X of P0, m
    pub x: f64,
    /// world Y of P0, m
    pub y: f64,
    /// heading, rad
    pub phi: f64,
}

/// `[robot]`: the plant model, every [`RobotParams`] field (same names, same defaults) and the
/// initial pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[allow(missing_docs)]
pub struct RobotSection {
    /// `slip` (default) or `no-slip`
    pub model: PlantModel,
    /// contact law (model.md §7), default `linear-rolling`
    pub contact: ContactLaw,
    /// see [`RobotParams::lateral_disturbance`]
    pub lateral_disturbance: bool,
    /// see [`RobotParams::wheel_radius`], m
    pub wheel_radius: f64,
    /// see [`RobotParams::half_track`], m
    pub half_track: f64,
    /// see [`RobotParams::axle_offset`], m
    pub axle_offset: f64,
    /// see [`RobotParams::mass`], kg
    pub mass: f64,
    /// see [`RobotParams::wheel_mass`], kg
    pub wheel_mass: f64,
    /// see [`RobotParams::yaw_inertia`], kg·m²
    pub yaw_inertia: f64,
    /// see [`RobotParams::wheel_spin_inertia`], kg·m²
    pub wheel_spin_inertia: f64,
    /// see [`RobotParams::wheel_yaw_inertia`], kg·m²
    pub wheel_yaw_inertia: f64,
    /// see [`RobotParams::f_long_r`], N
    pub f_long_r: f64,
    /// see [`RobotParams::f_long_l`], N
    pub f_long_l: f64,
    /// see [`RobotParams::f_lat_r`], N
    pub f_lat_r: f64,
    /// see [`RobotParams::f_lat_l`], N
    pub f_lat_l: f64,
    /// see [`RobotParams::c_long`], N·s/m
    pub c_long: f64,
    /// see [`RobotParams::c_lat`], N·s/m
    pub c_lat: f64,
    /// see [`RobotParams::mu`]
    pub mu: f64,
    /// see [`RobotParams::g`], m/s²
    pub g: f64,
    /// see [`RobotParams::epsilon`], m/s
    pub epsilon: f64,
    /// initial pose of P0 (`[robot.initial]`), default the origin heading +x
    pub initial: InitialPose,
}

impl Default for RobotSection {
    fn default() -> Self {
        Self::from_params(
            PlantModel::Slip,
            &RobotParams::default(),
            InitialPose::default(),
        )
    }
}

impl RobotSection {
    /// The section for given parameters.
    pub fn from_params(model: PlantModel, p: &RobotParams, initial: InitialPose) -> Self {
        Self {
            model,
            contact: p.contact,
            lateral_disturbance: p.lateral_disturbance,
            wheel_radius: p.wheel_radius,
            half_track: p.half_track,
            axle_offset: p.axle_offset,
            mass: p.mass,
            wheel_mass: p.wheel_mass,
            yaw_inertia: p.yaw_inertia,
            wheel_spin_inertia: p.wheel_spin_inertia,
            wheel_yaw_inertia: p.wheel_yaw_inertia,
            f_long_r: p.f_long_r,
            f_long_l: p.f_long_l,
            f_lat_r: p.f_lat_r,
            f_lat_l: p.f_lat_l,
            c_long: p.c_long,
            c_lat: p.c_lat,
            mu: p.mu,
            g: p.g,
            epsilon: p.epsilon,
            initial,
        }
    }

    /// The robot parameters of this section (not yet validated).
    pub fn params(&self) -> RobotParams {
        RobotParams {
            wheel_radius: self.wheel_radius,
            half_track: self.half_track,
            axle_offset: self.axle_offset,
            mass: self.mass,
            wheel_mass: self.wheel_mass,
            yaw_inertia: self.yaw_inertia,
            wheel_spin_inertia: self.wheel_spin_inertia,
            wheel_yaw_inertia: self.wheel_yaw_inertia,
            f_long_r: self.f_long_r,
            f_long_l: self.f_long_l,
            f_lat_r: self.f_lat_r,
            f_lat_l: self.f_lat_l,
            c_long: self.c_long,
            c_lat: self.c_lat,
            mu: self.mu,
            g: self.g,
            epsilon: self.epsilon,
            contact: self.contact,
            lateral_disturbance: self.lateral_disturbance,
        }
    }
}

/// `[controller]`, tagged by `kind`. Each kind's keys are a struct of their own
/// (`deny_unknown_fields`), so that a wrong type names its key. The four closed-loop kinds are
/// the presets of control.md §2.1 and share [`TwoLoopSpec`], filled with the preset's defaults
/// when parsed.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum ControllerSpec {
    /// constant torques, no feedback
    OpenLoop(OpenLoopSpec),
    /// two-loop controller, PID inner loop (Table III gains)
    Pid(TwoLoopSpec),
    /// two-loop controller, FOPID inner loop (Table III gains)
    Fopid(TwoLoopSpec),
    /// two-loop controller, PID inner loop with fuzzy-scheduled gains
    FuzzyPid(TwoLoopSpec),
    /// two-loop controller, FOPIDF inner loop with fuzzy-scheduled gains (the paper's)
    FuzzyFopidf(TwoLoopSpec),
}

impl ControllerSpec {
    /// The kind as scenario files spell it (`open-loop`, `pid`, `fopid`, `fuzzy-pid`,
    /// `fuzzy-fopidf`).
    pub fn name(&self) -> &'static str {
        match self {
            ControllerSpec::OpenLoop(_) => "open-loop",
            ControllerSpec::Pid(_) => Preset::Pid.name(),
            ControllerSpec::Fopid(_) => Preset::Fopid.name(),
            ControllerSpec::FuzzyPid(_) => Preset::FuzzyPid.name(),
            ControllerSpec::FuzzyFopidf(_) => Preset::FuzzyFopidf.name(),
        }
    }

    /// The preset and its keys, for the closed-loop kinds.
    pub fn two_loop(&self) -> Option<(Preset, &TwoLoopSpec)> {
        match self {
            ControllerSpec::OpenLoop(_) => None,
            ControllerSpec::Pid(s) => Some((Preset::Pid, s)),
            ControllerSpec::Fopid(s) => Some((Preset::Fopid, s)),
            ControllerSpec::FuzzyPid(s) => Some((Preset::FuzzyPid, s)),
            ControllerSpec::FuzzyFopidf(s) => Some((Preset::FuzzyFopidf, s)),
        }
    }

    /// The closed-loop kind for `preset` with its defaults.
    pub fn preset(preset: Preset) -> Self {
        let spec = TwoLoopSpec::defaults(preset);
        match preset {
            Preset::Pid => ControllerSpec::Pid(spec),
            Preset::Fopid => ControllerSpec::Fopid(spec),
            Preset::FuzzyPid => ControllerSpec::FuzzyPid(spec),
            Preset::FuzzyFopidf => ControllerSpec::FuzzyFopidf(spec),
        }
    }
}

/// `[controller] kind = "open-loop"`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OpenLoopSpec {
    /// `[tau_r, tau_l]`, N·m
    pub torques: [f64; 2],
}

/// The name of the shipped scheduler (`fis/fuzzy-fopidf.fll`, the paper's Table I), embedded
/// in the library: `fis = "builtin:fuzzy-fopidf"`.
pub const BUILTIN_FIS: &str = "builtin:fuzzy-fopidf";

/// The text of the shipped scheduler `fis/fuzzy-fopidf.fll`.
pub const BUILTIN_FIS_TEXT: &str = include_str!("../../../fis/fuzzy-fopidf.fll");

/// Which point the kinematic loop tracks (control.md §1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrackingPointName {
    /// the axle midpoint P0 (default)
    #[default]
    P0,
    /// the platform's centre of mass G, `robot.axle_offset` behind P0
    Com,
}

/// How the fractional operators are realised (control.md §2.1; `fractrack_fractional::Method`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MethodName {
    /// sum of exponentials (default)
    #[default]
    Soe,
    /// Oustaloup's recursive approximation (`oustaloup_order`, `oustaloup_low`,
    /// `oustaloup_high`)
    Oustaloup,
    /// Grünwald–Letnikov with the run's whole memory
    Gl,
    /// Grünwald–Letnikov with a short memory of `gl_memory` samples
    GlShort,
}

/// The keys of the closed-loop kinds, every one filled in (the preset's defaults where the file
/// does not give them). Fixed-gain presets (`pid`, `fopid`) have `kp, ki, kd` and no `fis`; the
/// fuzzy presets have `fis` and no gains (giving `kp` to a fuzzy preset is an error: its
/// scheduler gives the gains).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TwoLoopSpec {
    /// kinematic gain k_x, 1/s (> 0; default 1.5)
    pub kx: f64,
    /// kinematic gain k_y, 1/m² (> 0; default 20)
    pub ky: f64,
    /// kinematic gain k_φ, 1/s (> 0; default 50)
    pub kphi: f64,
    /// which point is tracked: `p0` (default) or `com`
    pub tracking_point: TrackingPointName,
    /// fixed proportional gain K_P of both channels (fixed presets; default 10)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kp: Option<f64>,
    /// fixed integral gain K_I (fixed presets; default 1.5)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ki: Option<f64>,
    /// fixed derivative gain K_D (fixed presets; default 0.35)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kd: Option<f64>,
    /// the gain scheduler (fuzzy presets): [`BUILTIN_FIS`] (default) or a path to an FLL, FIS
    /// or FCL file (by extension; relative to the scenario file's directory, made absolute
    /// when the file is read)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fis: Option<String>,
    /// integral order λ in (0, 1]
    pub lambda: f64,
    /// derivative order μ in (0, 1]
    pub mu: f64,
    /// filter order λf in (0, 1]
    pub lambda_f: f64,
    /// filter coefficient N, s^−λf (> 0; default 100)
    pub n: f64,
    /// operator realisation (default `soe`)
    pub method: MethodName,
    /// Oustaloup order (method `oustaloup` only; default 5)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub oustaloup_order: Option<usize>,
    /// Oustaloup band's lower edge, rad/s (method `oustaloup` only; default 1e-3)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub oustaloup_low: Option<f64>,
    /// Oustaloup band's upper edge, rad/s (method `oustaloup` only; default 1e3)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub oustaloup_high: Option<f64>,
    /// Grünwald–Letnikov memory, samples (method `gl-short` only; required there)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gl_memory: Option<usize>,
    /// per-wheel torque limit τ_max, N·m (> 0); absent: no limit (the paper's setting)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub torque_limit: Option<f64>,
    /// conditional-integration anti-windup while the limit is active (default true)
    pub anti_windup: bool,
}

/// What a file may give for a closed-loop kind (everything optional).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct TwoLoopRaw {
    kx: Option<f64>,
    ky: Option<f64>,
    kphi: Option<f64>,
    tracking_point: Option<TrackingPointName>,
    kp: Option<f64>,
    ki: Option<f64>,
    kd: Option<f64>,
    fis: Option<String>,
    lambda: Option<f64>,
    mu: Option<f64>,
    lambda_f: Option<f64>,
    n: Option<f64>,
    method: Option<MethodName>,
    oustaloup_order: Option<usize>,
    oustaloup_low: Option<f64>,
    oustaloup_high: Option<f64>,
    gl_memory: Option<usize>,
    torque_limit: Option<f64>,
    anti_windup: Option<bool>,
}

impl TwoLoopSpec {
    /// The defaults of `preset`: the paper's kinematic gains (1.5, 20, 50), P0 tracked,
    /// Table III gains or the built-in scheduler, the preset's orders, N = 100, `soe`, no torque
    /// limit, anti-windup on.
    pub fn defaults(preset: Preset) -> Self {
        Self::fill(preset, TwoLoopRaw::default()).expect("the defaults are consistent")
    }

    fn fill(preset: Preset, raw: TwoLoopRaw) -> Result<Self, String> {
        let k = KinematicGains::PAPER;
        let g = Gains::TABLE_III;
        let (lambda, mu, lambda_f) = preset.orders();
        let fuzzy = preset.is_fuzzy();
        let name = preset.name();
        if fuzzy {
            for (key, v) in [("kp", raw.kp), ("ki", raw.ki), ("kd", raw.kd)] {
                if let Some(v) = v {
                    return Err(format!(
                        "`{key} = {v}` is not a parameter of kind = \"{name}\": its fuzzy \
                         scheduler gives the gains (remove it, or use a fixed-gain kind)"
                    ));
                }
            }
        } else if let Some(f) = &raw.fis {
            return Err(format!(
                "`fis = \"{f}\"` is not a parameter of kind = \"{name}\": it has fixed gains \
                 (use kind = \"fuzzy-pid\" or \"fuzzy-fopidf\")"
            ));
        }
        let method = raw.method.unwrap_or_default();
        if method != MethodName::Oustaloup {
            for (key, given) in [
                ("oustaloup_order", raw.oustaloup_order.is_some()),
                ("oustaloup_low", raw.oustaloup_low.is_some()),
                ("oustaloup_high", raw.oustaloup_high.is_some()),
            ] {
                if given {
                    return Err(format!("`{key}` needs method = \"oustaloup\""));
                }
            }
        }
        if method != MethodName::GlShort && raw.gl_memory.is_some() {
            return Err("`gl_memory` needs method = \"gl-short\"".to_owned());
        }
        if method == MethodName::GlShort && raw.gl_memory.is_none() {
            return Err("method = \"gl-short\" needs `gl_memory` (samples)".to_owned());
        }
        let band = OustaloupBand::default();
        let oust = method == MethodName::Oustaloup;
        Ok(Self {
            kx: raw.kx.unwrap_or(k.kx),
            ky: raw.ky.unwrap_or(k.ky),
            kphi: raw.kphi.unwrap_or(k.kphi),
            tracking_point: raw.tracking_point.unwrap_or_default(),
            kp: (!fuzzy).then(|| raw.kp.unwrap_or(g.kp)),
            ki: (!fuzzy).then(|| raw.ki.unwrap_or(g.ki)),
            kd: (!fuzzy).then(|| raw.kd.unwrap_or(g.kd)),
            fis: fuzzy.then(|| raw.fis.unwrap_or_else(|| BUILTIN_FIS.to_owned())),
            lambda: raw.lambda.unwrap_or(lambda),
            mu: raw.mu.unwrap_or(mu),
            lambda_f: raw.lambda_f.unwrap_or(lambda_f),
            n: raw.n.unwrap_or(DEFAULT_N),
            method,
            oustaloup_order: oust.then(|| raw.oustaloup_order.unwrap_or(band.order)),
            oustaloup_low: oust.then(|| raw.oustaloup_low.unwrap_or(band.low)),
            oustaloup_high: oust.then(|| raw.oustaloup_high.unwrap_or(band.high)),
            gl_memory: raw.gl_memory,
            torque_limit: raw.torque_limit,
            anti_windup: raw.anti_windup.unwrap_or(true),
        })
    }

    /// The operator method.
    pub fn method(&self) -> Method {
        match self.method {
            MethodName::Soe => Method::Soe,
            MethodName::Oustaloup => {
                let d = OustaloupBand::default();
                Method::Oustaloup(OustaloupBand {
                    order: self.oustaloup_order.unwrap_or(d.order),
                    low: self.oustaloup_low.unwrap_or(d.low),
                    high: self.oustaloup_high.unwrap_or(d.high),
                })
            }
            MethodName::Gl => Method::Gl,
            MethodName::GlShort => Method::GlShort {
                memory: self.gl_memory.unwrap_or(1),
            },
        }
    }
}

impl<'de> Deserialize<'de> for ControllerSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let (kind, rest) = split_kind(d)?;
        if kind == "open-loop" {
            return Ok(ControllerSpec::OpenLoop(variant(rest, "controller")?));
        }
        let Some(preset) = Preset::from_name(&kind) else {
            return Err(D::Error::unknown_variant(
                &kind,
                &["open-loop", "pid", "fopid", "fuzzy-pid", "fuzzy-fopidf"],
            ));
        };
        let raw: TwoLoopRaw = variant(rest, "controller")?;
        let spec = TwoLoopSpec::fill(preset, raw)
            .map_err(|m| D::Error::custom(format!("[controller]: {m}")))?;
        Ok(ControllerSpec::preset(preset).with_spec(spec))
    }
}

impl ControllerSpec {
    fn with_spec(self, spec: TwoLoopSpec) -> Self {
        match self {
            ControllerSpec::OpenLoop(o) => ControllerSpec::OpenLoop(o),
            ControllerSpec::Pid(_) => ControllerSpec::Pid(spec),
            ControllerSpec::Fopid(_) => ControllerSpec::Fopid(spec),
            ControllerSpec::FuzzyPid(_) => ControllerSpec::FuzzyPid(spec),
            ControllerSpec::FuzzyFopidf(_) => ControllerSpec::FuzzyFopidf(spec),
        }
    }
}

/// `[trajectory]`, tagged by `kind` (scenarios.md §1; parameters as it names them).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum TrajectorySpec {
    /// `x_d = y_d = 0.3 t`
    Line(NoParams),
    /// 1 m/s along +x for 3 s, then along +y
    LShape(NoParams),
    /// `x_d = t`, `y_d = 0.2 + 0.25 sin(0.3 π t)`
    Sinusoid(NoParams),
    /// radius `v0/omega0` about the origin, starting at `(0, −R)` heading +x
    Circle(CircleSpec),
    /// figure eight `A sin(2πt/P)`, `A sin(4πt/P)`
    Lemniscate(LemniscateSpec),
    /// a C² spline through timed waypoints from a CSV file `t,x,y`
    Waypoints(WaypointsSpec),
}

/// A trajectory kind without parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoParams {}

fn d_v0() -> f64 {
    Circle::DEFAULT_V0
}
fn d_omega0() -> f64 {
    Circle::DEFAULT_OMEGA0
}
fn d_amp() -> f64 {
    Lemniscate::DEFAULT_A
}
fn d_period() -> f64 {
    Lemniscate::DEFAULT_P
}

/// `kind = "circle"`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CircleSpec {
    /// speed v₀, m/s (default 0.5)
    #[serde(default = "d_v0")]
    pub v0: f64,
    /// angular rate ω₀, rad/s (default 0.5; R = v₀/ω₀)
    #[serde(default = "d_omega0")]
    pub omega0: f64,
}

/// `kind = "lemniscate"`. The keys are upper case, `A` and `P`, as scenarios.md names them
/// (`a` or `p` is an unknown key).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LemniscateSpec {
    /// amplitude A, m (default 1)
    #[serde(rename = "A", default = "d_amp")]
    pub a: f64,
    /// period P, s (default 50; also the default duration)
    #[serde(rename = "P", default = "d_period")]
    pub p: f64,
}

/// `kind = "waypoints"`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaypointsSpec {
    /// CSV file of `t,x,y` rows (s, m, m), relative to the scenario file's directory (made
    /// absolute when the scenario file is read)
    pub file: String,
}

impl<'de> Deserialize<'de> for TrajectorySpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let (kind, rest) = split_kind(d)?;
        let sec = "trajectory";
        match kind.as_str() {
            "line" => Ok(TrajectorySpec::Line(variant(rest, sec)?)),
            "l-shape" => Ok(TrajectorySpec::LShape(variant(rest, sec)?)),
            "sinusoid" => Ok(TrajectorySpec::Sinusoid(variant(rest, sec)?)),
            "circle" => Ok(TrajectorySpec::Circle(variant(rest, sec)?)),
            "lemniscate" => Ok(TrajectorySpec::Lemniscate(variant(rest, sec)?)),
            "waypoints" => Ok(TrajectorySpec::Waypoints(variant(rest, sec)?)),
            other => Err(serde::de::Error::unknown_variant(
                other,
                &[
                    "line",
                    "l-shape",
                    "sinusoid",
                    "circle",
                    "lemniscate",
                    "waypoints",
                ],
            )),
        }
    }
}

impl TrajectorySpec {
    /// The spec of the trajectory called `name` with its defaults (not `waypoints`, which needs
    /// a file).
    pub fn named(name: &str) -> Option<Self> {
        Some(match name {
            "line" => TrajectorySpec::Line(NoParams {}),
            "l-shape" => TrajectorySpec::LShape(NoParams {}),
            "sinusoid" => TrajectorySpec::Sinusoid(NoParams {}),
            "circle" => TrajectorySpec::Circle(CircleSpec {
                v0: d_v0(),
                omega0: d_omega0(),
            }),
            "lemniscate" => TrajectorySpec::Lemniscate(LemniscateSpec {
                a: d_amp(),
                p: d_period(),
            }),
            _ => return None,
        })
    }

    /// Builds the trajectory (reads the waypoint file). Errors name the key.
    pub fn build(&self) -> Result<AnyTrajectory, SimError> {
        let ctl = |key: &str| {
            let key = key.to_owned();
            move |e: fractrack_control::ControlError| SimError::Build {
                section: key,
                message: e.to_string(),
            }
        };
        Ok(match self {
            TrajectorySpec::Line(_) => AnyTrajectory::Line(Line::new()),
            TrajectorySpec::LShape(_) => AnyTrajectory::LShape(LShape::new()),
            TrajectorySpec::Sinusoid(_) => AnyTrajectory::Sinusoid(Sinusoid::new()),
            TrajectorySpec::Circle(c) => {
                AnyTrajectory::Circle(Circle::new(c.v0, c.omega0).map_err(ctl("trajectory"))?)
            }
            TrajectorySpec::Lemniscate(l) => {
                AnyTrajectory::Lemniscate(Lemniscate::new(l.a, l.p).map_err(ctl("trajectory"))?)
            }
            TrajectorySpec::Waypoints(w) => {
                let text = std::fs::read_to_string(&w.file).map_err(|e| SimError::Build {
                    section: "trajectory.file".to_owned(),
                    message: format!("cannot read {}: {e}", w.file),
                })?;
                AnyTrajectory::Waypoints(Waypoints::from_csv(&text).map_err(|e| {
                    SimError::Build {
                        section: "trajectory.file".to_owned(),
                        message: format!("{}: {e}", w.file),
                    }
                })?)
            }
        })
    }
}

/// Reads a `kind`-tagged table: the kind and the other keys.
fn split_kind<'de, D: serde::Deserializer<'de>>(d: D) -> Result<(String, toml::Table), D::Error> {
    use serde::de::Error;
    let mut table = toml::Table::deserialize(d)?;
    match table.remove("kind") {
        Some(toml::Value::String(kind)) => Ok((kind, table)),
        Some(other) => Err(D::Error::custom(format!(
            "invalid type for `kind`: {}, expected a string",
            other.type_str()
        ))),
        None => Err(D::Error::missing_field("kind")),
    }
}

/// Deserializes the keys of one kind; the error names the key and the section.
fn variant<T: serde::de::DeserializeOwned, E: serde::de::Error>(
    rest: toml::Table,
    section: &str,
) -> Result<T, E> {
    toml::Value::Table(rest)
        .try_into()
        .map_err(|e: toml::de::Error| {
            let msg = e.to_string();
            E::custom(format!(
                "[{section}]: {}",
                msg.trim_end().replace('\n', " ")
            ))
        })
}

/// `[simulation]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimulationSection {
    /// run length `T`, s (required unless a trajectory gives a default)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// control period `dt_c` (zero-order hold), s; default 0.001
    pub dt: f64,
    /// a run whose position error exceeds this stops as diverged, m (default 100)
    pub divergence_bound: f64,
    /// write every `output_every`-th sample to the time series (and always the last); 1 =
    /// every control step (default)
    pub output_every: usize,
    /// how the plant is integrated over one control period
    pub integrator: IntegratorSpec,
}

impl Default for SimulationSection {
    fn default() -> Self {
        Self {
            duration: None,
            dt: 0.001,
            divergence_bound: DEFAULT_DIVERGENCE_BOUND,
            output_every: 1,
            integrator: IntegratorSpec::default(),
        }
    }
}

/// `[disturbances]` (scenarios.md §3): every part optional and off by default. See
/// [`crate::disturbance`] for what each does.
///
/// ```toml
/// [disturbances]
/// seed = 7                       # seed of the noise generators (default 0)
/// [disturbances.force]           # wrench on the platform at G, world frame
/// kind = "step"                  # constant | step (start, s) | sinusoid (frequency Hz, phase rad)
/// fx = 2.0                       # N
/// fy = 0.0                       # N
/// mz = 0.0                       # N·m
/// start = 3.0                    # s
/// [disturbances.torque_noise]
/// std = 0.05                     # N·m per wheel per control step
/// [disturbances.measurement_noise]
/// x = 0.01                       # m (also y, phi rad, v m/s, omega rad/s; default 0)
/// [disturbances.mismatch]        # the plant's parameters = robot's × these factors
/// mass = 1.2                     # also wheel_mass, yaw_inertia, wheel_spin_inertia,
///                                # wheel_yaw_inertia, friction (f_long_*, f_lat_*), c_long,
///                                # c_lat, axle_offset; default 1
/// ```
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DisturbancesSection {
    /// seed of the noise generators (ChaCha8, stream 0 measurement, stream 1 torque)
    pub seed: u32,
    /// external wrench on the platform
    #[serde(skip_serializing_if = "Option::is_none")]
    pub force: Option<ForceSpec>,
    /// additive Gaussian torque noise
    #[serde(skip_serializing_if = "Option::is_none")]
    pub torque_noise: Option<TorqueNoiseSpec>,
    /// additive Gaussian measurement noise
    #[serde(skip_serializing_if = "Option::is_none")]
    pub measurement_noise: Option<MeasurementNoiseSpec>,
    /// the plant's parameters relative to the robot's (the controller's beliefs)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mismatch: Option<MismatchSpec>,
}

impl DisturbancesSection {
    /// Whether nothing is disturbed and the seed is the default (the section can be omitted).
    pub fn is_off(&self) -> bool {
        self.seed == 0
            && self.force.is_none()
            && self.torque_noise.is_none()
            && self.measurement_noise.is_none()
            && self.mismatch.is_none()
    }

    /// The executor's disturbances.
    pub fn disturbances(&self) -> Disturbances {
        let m = self.measurement_noise.unwrap_or_default();
        Disturbances {
            force: self.force.map(|f| f.force()),
            noise: Noise {
                seed: u64::from(self.seed),
                torque_std: self.torque_noise.map_or(0.0, |t| t.std),
                measurement_std: [m.x, m.y, m.phi, m.v, m.omega],
            },
        }
    }
}

/// `[disturbances.force]`, tagged by `kind`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum ForceSpec {
    /// the wrench at all times
    Constant(WrenchSpec),
    /// zero before `start`, the wrench from then on
    Step(StepForceSpec),
    /// `wrench · sin(2π frequency t + phase)`
    Sinusoid(SinusoidForceSpec),
}

/// Components of a wrench: world-frame force through G and yaw moment.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WrenchSpec {
    /// N
    pub fx: f64,
    /// N
    pub fy: f64,
    /// N·m
    pub mz: f64,
}

/// `kind = "step"`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepForceSpec {
    /// N
    #[serde(default)]
    pub fx: f64,
    /// N
    #[serde(default)]
    pub fy: f64,
    /// N·m
    #[serde(default)]
    pub mz: f64,
    /// switch-on time, s (required)
    pub start: f64,
}

/// `kind = "sinusoid"`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SinusoidForceSpec {
    /// amplitude, N
    #[serde(default)]
    pub fx: f64,
    /// amplitude, N
    #[serde(default)]
    pub fy: f64,
    /// amplitude, N·m
    #[serde(default)]
    pub mz: f64,
    /// frequency, Hz (required)
    pub frequency: f64,
    /// phase at t = 0, rad (default 0)
    #[serde(default)]
    pub phase: f64,
}

impl<'de> Deserialize<'de> for ForceSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let (kind, rest) = split_kind(d)?;
        let sec = "disturbances.force";
        match kind.as_str() {
            "constant" => Ok(ForceSpec::Constant(variant(rest, sec)?)),
            "step" => Ok(ForceSpec::Step(variant(rest, sec)?)),
            "sinusoid" => Ok(ForceSpec::Sinusoid(variant(rest, sec)?)),
            other => Err(serde::de::Error::unknown_variant(
                other,
                &["constant", "step", "sinusoid"],
            )),
        }
    }
}

impl ForceSpec {
    /// The executor's force.
    pub fn force(&self) -> ExternalForce {
        match *self {
            ForceSpec::Constant(WrenchSpec { fx, fy, mz }) => ExternalForce {
                wrench: Wrench::new(fx, fy, mz),
                profile: ForceProfile::Constant,
            },
            ForceSpec::Step(StepForceSpec { fx, fy, mz, start }) => ExternalForce {
                wrench: Wrench::new(fx, fy, mz),
                profile: ForceProfile::Step { start },
            },
            ForceSpec::Sinusoid(SinusoidForceSpec {
                fx,
                fy,
                mz,
                frequency,
                phase,
            }) => ExternalForce {
                wrench: Wrench::new(fx, fy, mz),
                profile: ForceProfile::Sinusoid { frequency, phase },
            },
        }
    }
}

/// `[disturbances.torque_noise]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TorqueNoiseSpec {
    /// standard deviation per wheel, N·m (required)
    pub std: f64,
}

/// `[disturbances.measurement_noise]`: standard deviations, default 0.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MeasurementNoiseSpec {
    /// on x of P0, m
    pub x: f64,
    /// on y of P0, m
    pub y: f64,
    /// on the heading, rad
    pub phi: f64,
    /// on the forward speed, m/s
    pub v: f64,
    /// on the yaw rate, rad/s
    pub omega: f64,
}

/// `[disturbances.mismatch]`: factors on the robot's parameters that give the plant's (the
/// controller keeps believing the `[robot]` values; it uses only `axle_offset`, for
/// centre-of-mass tracking). Default 1 each; each must be positive and finite.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MismatchSpec {
    /// on `mass`
    pub mass: f64,
    /// on `wheel_mass`
    pub wheel_mass: f64,
    /// on `yaw_inertia`
    pub yaw_inertia: f64,
    /// on `wheel_spin_inertia`
    pub wheel_spin_inertia: f64,
    /// on `wheel_yaw_inertia`
    pub wheel_yaw_inertia: f64,
    /// on the friction levels `f_long_r, f_long_l, f_lat_r, f_lat_l`
    pub friction: f64,
    /// on `c_long`
    pub c_long: f64,
    /// on `c_lat`
    pub c_lat: f64,
    /// on `axle_offset`
    pub axle_offset: f64,
}

impl Default for MismatchSpec {
    fn default() -> Self {
        Self {
            mass: 1.0,
            wheel_mass: 1.0,
            yaw_inertia: 1.0,
            wheel_spin_inertia: 1.0,
            wheel_yaw_inertia: 1.0,
            friction: 1.0,
            c_long: 1.0,
            c_lat: 1.0,
            axle_offset: 1.0,
        }
    }
}

impl MismatchSpec {
    /// Validates the factors and applies them to `p`.
    pub fn apply(&self, p: &RobotParams) -> Result<RobotParams, SimError> {
        let m = *self;
        for (name, v) in [
            ("mass", m.mass),
            ("wheel_mass", m.wheel_mass),
            ("yaw_inertia", m.yaw_inertia),
            ("wheel_spin_inertia", m.wheel_spin_inertia),
            ("wheel_yaw_inertia", m.wheel_yaw_inertia),
            ("friction", m.friction),
            ("c_long", m.c_long),
            ("c_lat", m.c_lat),
            ("axle_offset", m.axle_offset),
        ] {
            positive(&format!("disturbances.mismatch.{name}"), v)?;
        }
        Ok(RobotParams {
            mass: p.mass * m.mass,
            wheel_mass: p.wheel_mass * m.wheel_mass,
            yaw_inertia: p.yaw_inertia * m.yaw_inertia,
            wheel_spin_inertia: p.wheel_spin_inertia * m.wheel_spin_inertia,
            wheel_yaw_inertia: p.wheel_yaw_inertia * m.wheel_yaw_inertia,
            f_long_r: p.f_long_r * m.friction,
            f_long_l: p.f_long_l * m.friction,
            f_lat_r: p.f_lat_r * m.friction,
            f_lat_l: p.f_lat_l * m.friction,
            c_long: p.c_long * m.c_long,
            c_lat: p.c_lat * m.c_lat,
            axle_offset: p.axle_offset * m.axle_offset,
            ..*p
        })
    }
}

fn one() -> usize {
    1
}
fn d_rtol() -> f64 {
    Dopri5Options::default().rtol
}
fn d_atol() -> f64 {
    Dopri5Options::default().atol
}
fn d_hmin() -> f64 {
    Dopri5Options::default().h_min
}
fn d_hmax() -> f64 {
    Dopri5Options::default().h_max
}
fn d_maxsteps() -> usize {
    Dopri5Options::default().max_steps
}

/// `[simulation.integrator]`, tagged by `kind`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum IntegratorSpec {
    /// fixed-step RK4
    Rk4(Rk4Spec),
    /// adaptive Dormand–Prince 5(4)
    Dopri5(Dopri5Spec),
}

/// `kind = "rk4"`: fixed-step RK4 with `substeps` steps per control period.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rk4Spec {
    /// steps per control period (default 1)
    #[serde(default = "one")]
    pub substeps: usize,
}

/// `kind = "dopri5"`: adaptive Dormand–Prince 5(4), see [`Dopri5Options`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dopri5Spec {
    /// relative tolerance (default 1e-9)
    #[serde(default = "d_rtol")]
    pub rtol: f64,
    /// absolute tolerance (default 1e-12)
    #[serde(default = "d_atol")]
    pub atol: f64,
    /// smallest step, s (default 1e-12)
    #[serde(default = "d_hmin")]
    pub h_min: f64,
    /// largest step, s (default 0.1)
    #[serde(default = "d_hmax")]
    pub h_max: f64,
    /// step budget per control period (default 1e6)
    #[serde(default = "d_maxsteps")]
    pub max_steps: usize,
}

impl<'de> Deserialize<'de> for IntegratorSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let (kind, rest) = split_kind(d)?;
        let section = "simulation.integrator";
        match kind.as_str() {
            "rk4" => Ok(IntegratorSpec::Rk4(variant(rest, section)?)),
            "dopri5" => Ok(IntegratorSpec::Dopri5(variant(rest, section)?)),
            other => Err(serde::de::Error::unknown_variant(other, &["rk4", "dopri5"])),
        }
    }
}

impl Default for IntegratorSpec {
    fn default() -> Self {
        IntegratorSpec::Rk4(Rk4Spec { substeps: 1 })
    }
}

impl IntegratorSpec {
    /// The executor's integrator choice.
    pub fn choice(&self) -> IntegratorChoice {
        match *self {
            IntegratorSpec::Rk4(Rk4Spec { substeps }) => IntegratorChoice::Rk4 { substeps },
            IntegratorSpec::Dopri5(Dopri5Spec {
                rtol,
                atol,
                h_min,
                h_max,
                max_steps,
            }) => IntegratorChoice::Dopri5(Dopri5Options {
                rtol,
                atol,
                h_min,
                h_max,
                max_steps,
            }),
        }
    }
}

/// The plant of a built scenario.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)] // built once per run
pub enum SimulationKind {
    /// slip model
    Slip(Simulation<SlipPlant>),
    /// no-slip model
    NoSlip(Simulation<NoSlipPlant>),
}

/// What a built scenario makes a fresh controller from, for every run. The closed loop keeps
/// the validated ingredients and the parsed fuzzy system rather than a built controller, and
/// builds the controller anew each time, so that every run starts from zero history whatever
/// an earlier run left in the controller's state.
#[derive(Debug, Clone)]
enum Prototype {
    OpenLoop(OpenLoop),
    ClosedLoop(Box<ClosedLoopRecipe>),
}

#[derive(Debug, Clone)]
struct ClosedLoopRecipe {
    preset: Preset,
    spec: TwoLoopSpec,
    robot: RobotParams,
    dt: f64,
    duration: f64,
    engine: Option<fractrack_fuzzy::Engine>,
    trajectory: AnyTrajectory,
}

impl ClosedLoopRecipe {
    fn build(&self) -> Result<ClosedLoop<TwoLoopController, AnyTrajectory>, SimError> {
        let scheduler = match &self.engine {
            Some(engine) => Some(scheduler_from_engine(
                engine.clone(),
                self.spec.fis.as_deref().unwrap_or(BUILTIN_FIS),
            )?),
            None => None,
        };
        let c = build_two_loop_with(
            self.preset,
            &self.spec,
            &self.robot,
            self.dt,
            self.duration,
            scheduler,
        )?;
        Ok(ClosedLoop::two_loop(c, self.trajectory.clone()))
    }
}

/// A validated scenario, ready to run (any number of times, from any thread: it is `Send +
/// Sync`, and every run starts from a fresh copy of the controller).
#[derive(Debug, Clone)]
pub struct BuiltScenario {
    /// the plant, initial state and timing
    pub simulation: SimulationKind,
    /// the controller's specification
    pub controller: ControllerSpec,
    scenario: Scenario,
    prototype: Prototype,
    trajectory: Option<&'static str>,
}

impl BuiltScenario {
    /// Number of control steps `n = round(duration / dt)`.
    pub fn steps(&self) -> usize {
        match &self.simulation {
            SimulationKind::Slip(s) => s.steps(),
            SimulationKind::NoSlip(s) => s.steps(),
        }
    }

    /// The control period, s.
    pub fn dt(&self) -> f64 {
        match &self.simulation {
            SimulationKind::Slip(s) => s.dt(),
            SimulationKind::NoSlip(s) => s.dt(),
        }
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

    /// Whether the run tracks a reference (closed loop, or open loop with a trajectory), so
    /// that it has metrics.
    pub fn has_reference(&self) -> bool {
        self.trajectory.is_some()
    }

    /// A fresh controller for one run (built anew from the validated scenario; it cannot fail
    /// for a scenario that built, the `Result` only guards that).
    pub fn controller(&self) -> Result<Box<dyn ControlPolicy + Send>, SimError> {
        Ok(match &self.prototype {
            Prototype::OpenLoop(o) => Box::new(o.clone()),
            Prototype::ClosedLoop(c) => Box::new(c.build()?),
        })
    }

    /// A fresh closed-loop controller (`None` for open loop), for callers that step it
    /// themselves (benchmarks, custom executors).
    pub fn closed_loop(
        &self,
    ) -> Option<Result<ClosedLoop<TwoLoopController, AnyTrajectory>, SimError>> {
        match &self.prototype {
            Prototype::OpenLoop(_) => None,
            Prototype::ClosedLoop(c) => Some(c.build()),
        }
    }

    /// Runs the scenario through the executor with the given observers (see
    /// [`Simulation::run`] for what happens on divergence).
    pub fn run(&self, observers: &mut [&mut dyn Observer]) -> Result<RunSummary, SimError> {
        let mut ctl = self.controller()?;
        match &self.simulation {
            SimulationKind::Slip(s) => s.run(ctl.as_mut(), observers),
            SimulationKind::NoSlip(s) => s.run(ctl.as_mut(), observers),
        }
    }
}

fn control_err(e: fractrack_control::ControlError) -> SimError {
    SimError::Build {
        section: "controller".to_owned(),
        message: e.to_string(),
    }
}

fn fis_err(message: String) -> SimError {
    SimError::Build {
        section: "controller.fis".to_owned(),
        message,
    }
}

/// Reads the fuzzy system named by `fis`: [`BUILTIN_FIS`] (the embedded
/// `fis/fuzzy-fopidf.fll`) or a path to an FLL, FIS or FCL file (format by extension).
pub fn load_fis(fis: &str) -> Result<fractrack_fuzzy::Engine, SimError> {
    if fis == BUILTIN_FIS {
        fractrack_formats::parse_named(BUILTIN_FIS_TEXT, Format::Fll, BUILTIN_FIS)
    } else {
        fractrack_formats::read_path(Path::new(fis))
    }
    .map_err(|e| fis_err(e.to_string()))
}

fn scheduler_from_engine(
    engine: fractrack_fuzzy::Engine,
    fis: &str,
) -> Result<FuzzyScheduler, SimError> {
    let system = engine.build().map_err(|e| fis_err(format!("{fis}: {e}")))?;
    FuzzyScheduler::new(system).map_err(|e| fis_err(format!("{fis}: {e}")))
}

/// The gain scheduler named by `fis` (see [`load_fis`]), freshly built.
pub fn load_scheduler(fis: &str) -> Result<FuzzyScheduler, SimError> {
    scheduler_from_engine(load_fis(fis)?, fis)
}

/// Builds the two-loop controller of `spec` for a run of `duration` seconds at `dt` (the
/// fractional operators' memory horizon is the run's length); a fuzzy preset loads its
/// scheduler from `spec.fis`.
pub fn build_two_loop(
    preset: Preset,
    spec: &TwoLoopSpec,
    robot: &RobotParams,
    dt: f64,
    duration: f64,
) -> Result<TwoLoopController, SimError> {
    let scheduler = if preset.is_fuzzy() {
        Some(load_scheduler(spec.fis.as_deref().unwrap_or(BUILTIN_FIS))?)
    } else {
        None
    };
    build_two_loop_with(preset, spec, robot, dt, duration, scheduler)
}

fn build_two_loop_with(
    preset: Preset,
    spec: &TwoLoopSpec,
    robot: &RobotParams,
    dt: f64,
    duration: f64,
    scheduler: Option<FuzzyScheduler>,
) -> Result<TwoLoopController, SimError> {
    let outer = KinematicController::new(KinematicGains {
        kx: spec.kx,
        ky: spec.ky,
        kphi: spec.kphi,
    })
    .map_err(control_err)?;
    let mut b = InnerLoop::builder(preset)
        .dt(dt)
        .horizon(duration.max(dt))
        .lambda(spec.lambda)
        .mu(spec.mu)
        .lambda_f(spec.lambda_f)
        .filter_n(spec.n)
        .method(spec.method())
        .torque_limit(spec.torque_limit)
        .anti_windup(spec.anti_windup);
    if let (Some(kp), Some(ki), Some(kd)) = (spec.kp, spec.ki, spec.kd) {
        b = b.gains(Gains { kp, ki, kd });
    }
    if let Some(s) = scheduler {
        b = b.scheduler(s);
    }
    let inner = b.build().map_err(control_err)?;
    let point = match spec.tracking_point {
        TrackingPointName::P0 => TrackingPoint::AxleMidpoint,
        TrackingPointName::Com => TrackingPoint::CenterOfMass {
            a: robot.axle_offset,
        },
    };
    TwoLoopController::new(outer, inner, point).map_err(control_err)
}

impl Scenario {
    /// Parses TOML text; `origin` (a file name) goes into the error message. Relative paths
    /// (`trajectory.file`, `controller.fis`) are taken relative to the current directory.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, SimError> {
        toml::from_str(text).map_err(|e| SimError::ParseScenario {
            origin: origin.to_owned(),
            message: e.to_string().trim_end().to_owned(),
        })
    }

    /// Reads and parses a scenario file; relative paths in it are resolved against the file's
    /// directory and made absolute.
    pub fn from_file(path: &Path) -> Result<Self, SimError> {
        let text = std::fs::read_to_string(path).map_err(|source| SimError::ReadScenario {
            path: path.to_owned(),
            source,
        })?;
        let mut s = Self::from_toml_str(&text, &path.display().to_string())?;
        let dir = path.parent().unwrap_or(Path::new(""));
        let dir = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
        s.resolve_paths(&dir);
        Ok(s)
    }

    /// Makes the relative file paths of the scenario (`trajectory.file`, `controller.fis`)
    /// relative to `dir` (absolute if `dir` is).
    pub fn resolve_paths(&mut self, dir: &Path) {
        let fix = |p: &mut String| {
            if !Path::new(p.as_str()).is_absolute() {
                *p = dir.join(p.as_str()).display().to_string();
            }
        };
        if let Some(TrajectorySpec::Waypoints(w)) = &mut self.trajectory {
            fix(&mut w.file);
        }
        let spec = match &mut self.controller {
            ControllerSpec::FuzzyPid(s) | ControllerSpec::FuzzyFopidf(s) => Some(s),
            _ => None,
        };
        if let Some(TwoLoopSpec { fis: Some(f), .. }) = spec {
            if f != BUILTIN_FIS {
                fix(f);
            }
        }
    }

    /// The scenario as TOML with every default written out.
    pub fn to_toml_string(&self) -> Result<String, SimError> {
        toml::to_string(self).map_err(|e| SimError::SerializeScenario(e.to_string()))
    }

    /// Validates everything once and builds the plant, initial state, timing, trajectory and
    /// controller. Errors name the key and value (`robot.mass = -1: must be positive and
    /// finite`).
    pub fn build(&self) -> Result<BuiltScenario, SimError> {
        let params = self.robot.params();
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
        let init = self.robot.initial;
        finite("robot.initial.x", init.x)?;
        finite("robot.initial.y", init.y)?;
        finite("robot.initial.phi", init.phi)?;
        let trajectory = self.trajectory.as_ref().map(|t| t.build()).transpose()?;
        if let ControllerSpec::OpenLoop(OpenLoopSpec { torques }) = self.controller {
            finite("controller.torques[0]", torques[0])?;
            finite("controller.torques[1]", torques[1])?;
        } else if trajectory.is_none() {
            return Err(SimError::MissingKey {
                name: "trajectory".to_owned(),
                reason: "a closed-loop controller needs a [trajectory] to track",
            });
        }
        let sim = &self.simulation;
        positive("simulation.dt", sim.dt)?;
        let duration = match (sim.duration, &trajectory) {
            (Some(d), _) => d,
            (None, Some(t)) => t.default_duration(),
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
        let pose = Pose2::new(init.x, init.y, init.phi);
        let choice = self.simulation.integrator.choice();
        let disturbances = self.disturbances.disturbances();
        let wrap = |e: SimError| e.with_prefix("simulation.integrator");
        let simulation = match self.robot.model {
            PlantModel::Slip => SimulationKind::Slip(
                Simulation::new(SlipPlant::new(plant_params)?, pose, sim.dt, steps, choice)
                    .map_err(wrap)?
                    .with_disturbances(disturbances)?
                    .with_divergence_bound(sim.divergence_bound)?,
            ),
            PlantModel::NoSlip => SimulationKind::NoSlip(
                Simulation::new(NoSlipPlant::new(plant_params)?, pose, sim.dt, steps, choice)
                    .map_err(wrap)?
                    .with_disturbances(disturbances)?
                    .with_divergence_bound(sim.divergence_bound)?,
            ),
        };
        let trajectory_name = trajectory.as_ref().map(|t| t.name());
        let prototype = match (&self.controller, trajectory) {
            (ControllerSpec::OpenLoop(OpenLoopSpec { torques }), tr) => {
                let o = OpenLoop::new(WheelTorques::new(torques[0], torques[1]));
                Prototype::OpenLoop(match tr {
                    Some(tr) => o.with_reference(tr),
                    None => o,
                })
            }
            (spec, Some(tr)) => {
                let (preset, two) = spec.two_loop().ok_or(SimError::MissingKey {
                    name: "controller.kind".to_owned(),
                    reason: "unreachable: not open-loop",
                })?;
                let engine = if preset.is_fuzzy() {
                    Some(load_fis(two.fis.as_deref().unwrap_or(BUILTIN_FIS))?)
                } else {
                    None
                };
                let recipe = ClosedLoopRecipe {
                    preset,
                    spec: two.clone(),
                    robot: params,
                    dt: sim.dt,
                    duration: steps as f64 * sim.dt,
                    engine,
                    trajectory: tr,
                };
                // validate once: every later build of the same recipe succeeds alike
                recipe.build()?;
                Prototype::ClosedLoop(Box::new(recipe))
            }
            (_, None) => {
                return Err(SimError::MissingKey {
                    name: "trajectory".to_owned(),
                    reason: "a closed-loop controller needs a [trajectory] to track",
                });
            }
        };
        let mut filled = self.clone();
        filled.simulation.duration = Some(duration);
        Ok(BuiltScenario {
            simulation,
            controller: self.controller.clone(),
            scenario: filled,
            prototype,
            trajectory: trajectory_name,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = "[controller]\nkind = \"open-loop\"\ntorques = [0.1, 0.08]\n\
                           [simulation]\nduration = 1.0\n";

    fn parse(text: &str) -> Result<Scenario, SimError> {
        Scenario::from_toml_str(text, "test.toml")
    }

    #[test]
    fn filled_scenario_round_trips() {
        let s = parse(MINIMAL).unwrap();
        let text = s.to_toml_string().unwrap();
        assert!(text.contains("contact = \"linear-rolling\""), "{text}");
        assert!(text.contains("kind = \"rk4\""), "{text}");
        let again = parse(&text).unwrap();
        assert_eq!(s, again);
        assert_eq!(again.to_toml_string().unwrap(), text);
    }

    #[test]
    fn dopri5_options_round_trip() {
        let text = format!("{MINIMAL}[simulation.integrator]\nkind = \"dopri5\"\nrtol = 1e-7\n");
        let s = parse(&text).unwrap();
        assert_eq!(
            s.simulation.integrator,
            IntegratorSpec::Dopri5(Dopri5Spec {
                rtol: 1e-7,
                atol: 1e-12,
                h_min: 1e-12,
                h_max: 0.1,
                max_steps: 1_000_000
            })
        );
        assert_eq!(parse(&s.to_toml_string().unwrap()).unwrap(), s);
        s.build().unwrap();
    }

    #[test]
    fn unknown_keys_are_named() {
        for (text, key) in [
            (format!("[robot]\nmas = 1\n{MINIMAL}"), "mas"),
            (format!("{MINIMAL}step = 2\n"), "step"),
            (MINIMAL.replace("torques", "torque"), "torque"),
            (format!("[extra]\n{MINIMAL}"), "extra"),
            (
                format!("{MINIMAL}[simulation.integrator]\nkind = \"rk4\"\nrtol = 1\n"),
                "rtol",
            ),
        ] {
            let e = parse(&text).unwrap_err().to_string();
            assert!(e.contains(key) && e.contains("test.toml"), "{key}: {e}");
        }
    }

    #[test]
    fn wrong_types_are_named() {
        for (text, key) in [
            (format!("[robot]\nmass = \"heavy\"\n{MINIMAL}"), "mass"),
            (
                MINIMAL.replace("duration = 1.0", "duration = \"1\""),
                "duration",
            ),
            (format!("[robot]\ncontact = \"ice\"\n{MINIMAL}"), "contact"),
            (MINIMAL.replace("open-loop", "pdi"), "pdi"),
            (MINIMAL.replace("[0.1, 0.08]", "\"a\""), "torques"),
            (MINIMAL.replace("[0.1, 0.08]", "[0.1]"), "torques"),
            (MINIMAL.replace("kind = \"open-loop\"\n", ""), "kind"),
            (
                format!("{MINIMAL}[simulation.integrator]\nkind = \"dopri5\"\nrtol = \"x\"\n"),
                "rtol",
            ),
            (
                format!("{MINIMAL}[simulation.integrator]\nkind = \"rk4\"\nsubsteps = 1.5\n"),
                "substeps",
            ),
        ] {
            let e = parse(&text).unwrap_err().to_string();
            assert!(e.contains(key), "{key}: {e}");
        }
    }

    #[test]
    fn invalid_values_are_named() {
        let cases = [
            (
                "[robot]\nmass = -1\n",
                MINIMAL.to_owned(),
                "robot.mass = -1",
            ),
            (
                "[robot]\nwheel_radius = 0\n",
                MINIMAL.to_owned(),
                "robot.wheel_radius = 0",
            ),
            (
                "[robot]\nyaw_inertia = -0.5\n",
                MINIMAL.to_owned(),
                "robot.yaw_inertia = -0.5",
            ),
            (
                "",
                MINIMAL.replace("duration = 1.0", "duration = 1.0\ndt = -0.001"),
                "simulation.dt = -0.001",
            ),
            (
                "",
                MINIMAL.replace("duration = 1.0", "duration = 0.0005"),
                "simulation.duration = 0.0005",
            ),
            (
                "",
                format!("{MINIMAL}[simulation.integrator]\nkind = \"rk4\"\nsubsteps = 0\n"),
                "simulation.integrator.substeps = 0",
            ),
            (
                "",
                format!("{MINIMAL}[simulation.integrator]\nkind = \"dopri5\"\natol = 0\n"),
                "simulation.integrator.atol = 0",
            ),
            (
                "",
                MINIMAL.replace("0.08", "nan"),
                "controller.torques[1] = NaN",
            ),
        ];
        for (pre, body, msg) in cases {
            let s = parse(&format!("{pre}{body}")).unwrap();
            let e = s.build().unwrap_err().to_string();
            assert!(e.starts_with(msg), "{msg}: {e}");
        }
        let s = parse("[controller]\nkind = \"open-loop\"\ntorques = [0, 0]\n").unwrap();
        let e = s.build().unwrap_err().to_string();
        assert!(e.contains("simulation.duration"), "{e}");
    }

    #[test]
    fn steps_are_rounded() {
        let s = parse(&MINIMAL.replace("duration = 1.0", "duration = 0.0104")).unwrap();
        assert_eq!(s.build().unwrap().steps(), 10);
    }

    #[test]
    fn no_slip_model_runs() {
        let s = parse(&format!("[robot]\nmodel = \"no-slip\"\n{MINIMAL}")).unwrap();
        let b = s.build().unwrap();
        let sum = b.run(&mut []).unwrap();
        assert_eq!(sum.steps, 1000);
    }
}
