//! Disturbances of a run (docs/scenarios.md §3, beyond the paper), each off by default:
//!
//! - an external **wrench** on the platform ([`ExternalForce`]): a world-frame force through
//!   the centre of mass G and a yaw moment, constant, switched on at a time, or sinusoidal; it
//!   enters the plant through [`Plant::add_wrench`](crate::plant::Plant::add_wrench), evaluated
//!   at every integrator stage time;
//! - additive **torque noise** and **measurement noise** ([`Noise`]): zero-mean Gaussian, drawn
//!   once per control step from ChaCha8 generators seeded by the scenario's `seed` (stream 0
//!   for the measurement, stream 1 for the torques, so switching one on does not change the
//!   other's draws). The measurement noise perturbs what the controller sees of
//!   `(x, y, φ, v, ω)`; the torque noise is added to the commanded torques before they reach the
//!   plant (the recorded torques and the metrics' control effort are the commanded ones);
//! - a **parameter mismatch** between the plant and the controller's beliefs is a scenario
//!   option (`[disturbances.mismatch]`, see [`crate::scenario`]): it scales the plant's
//!   parameters only.
//!
//! # Example
//! ```
//! use fractrack_sim::disturbance::{ExternalForce, ForceProfile};
//! use fractrack_sim::plant::Wrench;
//! let f = ExternalForce { wrench: Wrench::new(2.0, 0.0, 0.0), profile: ForceProfile::Step { start: 1.0 } };
//! assert_eq!(f.at(0.5), Wrench::default());
//! assert_eq!(f.at(1.0).fx, 2.0);
//! ```

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;
use rand_distr::{Distribution, Normal};

use crate::error::{SimError, finite, non_negative};
use crate::plant::Wrench;

/// How an external wrench varies in time.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum ForceProfile {
    /// the wrench at all times
    #[default]
    Constant,
    /// zero before `start`, the wrench from `start` on
    Step {
        /// switch-on time, s (put it on the control grid for an exact switch)
        start: f64,
    },
    /// `wrench · sin(2π f t + phase)`
    Sinusoid {
        /// frequency f, Hz
        frequency: f64,
        /// phase at t = 0, rad
        phase: f64,
    },
}

/// An external wrench on the platform with its time profile.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ExternalForce {
    /// amplitude: world-frame force through G (N) and yaw moment (N·m)
    pub wrench: Wrench,
    /// time profile
    pub profile: ForceProfile,
}

impl ExternalForce {
    /// The wrench at time `t`, s.
    pub fn at(&self, t: f64) -> Wrench {
        let scale = match self.profile {
            ForceProfile::Constant => 1.0,
            ForceProfile::Step { start } => {
                if t >= start {
                    1.0
                } else {
                    0.0
                }
            }
            ForceProfile::Sinusoid { frequency, phase } => {
                libm::sin(2.0 * core::f64::consts::PI * frequency * t + phase)
            }
        };
        let w = self.wrench;
        Wrench::new(scale * w.fx, scale * w.fy, scale * w.mz)
    }

    /// Checks that every number is finite (errors name the key under `prefix`).
    pub fn validate(&self, prefix: &str) -> Result<(), SimError> {
        let w = self.wrench;
        finite(&format!("{prefix}.fx"), w.fx)?;
        finite(&format!("{prefix}.fy"), w.fy)?;
        finite(&format!("{prefix}.mz"), w.mz)?;
        match self.profile {
            ForceProfile::Constant => {}
            ForceProfile::Step { start } => finite(&format!("{prefix}.start"), start)?,
            ForceProfile::Sinusoid { frequency, phase } => {
                non_negative(&format!("{prefix}.frequency"), frequency)?;
                finite(&format!("{prefix}.phase"), phase)?;
            }
        }
        Ok(())
    }
}

/// Standard deviations of the Gaussian noises and the seed of their generators.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Noise {
    /// seed of both generators
    pub seed: u64,
    /// standard deviation of the noise added to each wheel torque, N·m (0: none)
    pub torque_std: f64,
    /// standard deviations of the measurement noise on `(x, y, φ, v, ω)`
    /// (m, m, rad, m/s, rad/s; 0: none)
    pub measurement_std: [f64; 5],
}

impl Noise {
    /// Whether any noise is on.
    pub fn is_active(&self) -> bool {
        self.torque_std > 0.0 || self.measurement_std.iter().any(|s| *s > 0.0)
    }

    /// Checks that every standard deviation is finite and non-negative.
    pub fn validate(&self) -> Result<(), SimError> {
        non_negative("disturbances.torque_noise.std", self.torque_std)?;
        for (name, s) in ["x", "y", "phi", "v", "omega"]
            .iter()
            .zip(self.measurement_std)
        {
            non_negative(&format!("disturbances.measurement_noise.{name}"), s)?;
        }
        Ok(())
    }
}

/// The seeded generators of one run (fresh for every run, so a run is a pure function of its
/// scenario).
#[derive(Debug, Clone)]
pub(crate) struct NoiseSource {
    measurement: Option<([Normal<f64>; 5], ChaCha8Rng)>,
    torque: Option<(Normal<f64>, ChaCha8Rng)>,
}

fn rng(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    r.set_stream(stream);
    r
}

fn normal(std: f64) -> Normal<f64> {
    // validated: std finite and >= 0, which Normal accepts
    Normal::new(0.0, std).unwrap_or_else(|_| Normal::new(0.0, 0.0).expect("N(0, 0) is valid"))
}

impl NoiseSource {
    pub(crate) fn new(noise: &Noise) -> Self {
        let m = noise.measurement_std;
        Self {
            measurement: m
                .iter()
                .any(|s| *s > 0.0)
                .then(|| (m.map(normal), rng(noise.seed, 0))),
            torque: (noise.torque_std > 0.0)
                .then(|| (normal(noise.torque_std), rng(noise.seed, 1))),
        }
    }

    /// Five measurement-noise draws (zeros when off).
    pub(crate) fn measurement(&mut self) -> [f64; 5] {
        match &mut self.measurement {
            Some((d, r)) => [
                d[0].sample(r),
                d[1].sample(r),
                d[2].sample(r),
                d[3].sample(r),
                d[4].sample(r),
            ],
            None => [0.0; 5],
        }
    }

    /// Two torque-noise draws `(right, left)` (zeros when off).
    pub(crate) fn torque(&mut self) -> [f64; 2] {
        match &mut self.torque {
            Some((d, r)) => [d.sample(r), d.sample(r)],
            None => [0.0; 2],
        }
    }
}

/// The disturbances the executor applies.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Disturbances {
    /// external wrench on the platform
    pub force: Option<ExternalForce>,
    /// torque and measurement noise
    pub noise: Noise,
}
