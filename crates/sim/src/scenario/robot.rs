//! `[robot]`: the plant model, the robot's parameters and the initial pose.

use serde::{Deserialize, Serialize};

use crate::plant::{ContactLaw, RobotParams};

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
