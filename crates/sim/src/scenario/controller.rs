//! `[controller]`: open loop or one of the two-loop presets, and the fuzzy schedulers.

use std::path::Path;

use fractrack_control::inner::DEFAULT_N;
use fractrack_control::{
    FuzzyScheduler, Gains, InnerLoop, KinematicController, KinematicGains, Method, Preset,
    TrackingPoint, TwoLoopController,
};
use fractrack_formats::Format;
use fractrack_fractional::OustaloupBand;
use serde::{Deserialize, Serialize};

use super::kind::{split_kind, variant};
use crate::error::SimError;
use crate::plant::RobotParams;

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
pub const BUILTIN_FIS_TEXT: &str = include_str!("../../../../fis/fuzzy-fopidf.fll");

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

pub(super) fn scheduler_from_engine(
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

pub(super) fn build_two_loop_with(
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
