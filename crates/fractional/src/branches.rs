//! What a step of the FOPIDF law hands back ([`Branches`], the three branch outputs before the
//! gains) and the gains that combine them ([`Gains`]): shared by the fractional law
//! ([`crate::Fopidf`]) and its integer-order discretisation ([`crate::IntegerPidf`]).

use crate::error::{FracError, check_finite};

/// The three gains of the law (with the `serde` feature: the keys `kp`, `ki`, `kd`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Gains {
    /// proportional gain K_P, output unit per error unit
    pub kp: f64,
    /// integral gain K_I, output unit per (error unit · s^λ)
    pub ki: f64,
    /// derivative gain K_D, output unit per (error unit / s^μ)
    pub kd: f64,
}

impl Gains {
    /// Table III: K_P = 10, K_I = 1.5, K_D = 0.35.
    pub const TABLE_III: Self = Self {
        kp: 10.0,
        ki: 1.5,
        kd: 0.35,
    };

    /// Gains, checked to be finite.
    pub fn new(kp: f64, ki: f64, kd: f64) -> Result<Self, FracError> {
        Ok(Self {
            kp: check_finite("kp", kp)?,
            ki: check_finite("ki", ki)?,
            kd: check_finite("kd", kd)?,
        })
    }
}

/// The branch outputs of one step, before the gains.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Branches {
    /// proportional branch: the error e(t_k)
    pub proportional: f64,
    /// integral branch: `I^λ[e](t_k)`
    pub integral: f64,
    /// derivative branch: `(s^μ N/(s^λf + N))[e](t_k)`
    pub derivative: f64,
}

impl Branches {
    /// `K_P·proportional + K_I·integral + K_D·derivative`.
    #[inline]
    pub fn combine(&self, gains: &Gains) -> f64 {
        gains.kp * self.proportional + gains.ki * self.integral + gains.kd * self.derivative
    }
}
