//! MPPI's parameters: Nav2's names and defaults (`nav2_mppi_controller`: its README's tables and
//! `optimizer.cpp`'s `getParams`, each critic's `initialize`), every one checked once when the
//! tracker is built (docs/trackers/mppi.md §3).

use crate::error::TrackerError;

/// The optimiser's parameters (Nav2's controller table; `[tracker]` keys of `kind = "mppi"`).
///
/// The critics are nested tables named as Nav2 names its critic plugins (`[tracker.GoalCritic]`
/// …); Nav2's `critics` list is replaced by each critic's `enabled` (all seven on by default).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct MppiParams {
    /// number of sampled control sequences `K` (≥ 1; Nav2 README: 1000)
    pub batch_size: usize,
    /// number of points `T` in each sampled trajectory (≥ 2; Nav2 README: 56)
    pub time_steps: usize,
    /// time between two trajectory points `Δt`, s (> 0, not below the control period; Nav2
    /// README: 0.05). Equal to the control period, the control sequence is shifted by one
    /// point after each command (Nav2's `shift_control_sequence`).
    pub model_dt: f64,
    /// optimisation passes per control period (≥ 1; Nav2 README: 1)
    pub iteration_count: usize,
    /// softmax temperature `λ` of the trajectory weights (> 0; Nav2 README: 0.3)
    pub temperature: f64,
    /// weight `γ` of the control-cost term (≥ 0; Nav2 README: 0.015)
    pub gamma: f64,
    /// standard deviation of the forward-speed samples, m/s (> 0; Nav2 README: 0.2)
    pub vx_std: f64,
    /// standard deviation of the yaw-rate samples, rad/s (≥ 0; Nav2 README: 0.4)
    pub wz_std: f64,
    /// largest forward speed, m/s (> 0; Nav2 README: 0.5)
    pub vx_max: f64,
    /// smallest (most negative) forward speed, m/s (≤ 0, < `vx_max`; Nav2 README: −0.35)
    pub vx_min: f64,
    /// largest `|yaw rate|`, rad/s (> 0; Nav2 README: 1.9)
    pub wz_max: f64,
    /// largest forward acceleration, m/s² (> 0; Nav2 `optimizer.cpp`: 3.0)
    pub ax_max: f64,
    /// largest forward deceleration, as a negative acceleration, m/s² (< 0; Nav2
    /// `optimizer.cpp`: −3.0)
    pub ax_min: f64,
    /// largest `|yaw acceleration|`, rad/s² (> 0; Nav2 `optimizer.cpp`: 3.5)
    pub az_max: f64,
    /// draw new noise every control period instead of reusing the set drawn when the tracker
    /// was built or reset (Nav2 README: false)
    pub regenerate_noises: bool,
    /// take the last command as the current velocity instead of the measured one (Nav2
    /// README: false)
    pub open_loop: bool,
    /// Nav2's ConstraintCritic
    #[cfg_attr(feature = "serde", serde(rename = "ConstraintCritic"))]
    pub constraint_critic: WeightedCritic,
    /// Nav2's GoalCritic
    #[cfg_attr(feature = "serde", serde(rename = "GoalCritic"))]
    pub goal_critic: ThresholdCritic,
    /// Nav2's GoalAngleCritic
    #[cfg_attr(feature = "serde", serde(rename = "GoalAngleCritic"))]
    pub goal_angle_critic: ThresholdCritic,
    /// Nav2's PathAlignCritic
    #[cfg_attr(feature = "serde", serde(rename = "PathAlignCritic"))]
    pub path_align_critic: PathAlignCriticParams,
    /// Nav2's PathFollowCritic
    #[cfg_attr(feature = "serde", serde(rename = "PathFollowCritic"))]
    pub path_follow_critic: OffsetCritic,
    /// Nav2's PathAngleCritic
    #[cfg_attr(feature = "serde", serde(rename = "PathAngleCritic"))]
    pub path_angle_critic: PathAngleCriticParams,
    /// Nav2's PreferForwardCritic
    #[cfg_attr(feature = "serde", serde(rename = "PreferForwardCritic"))]
    pub prefer_forward_critic: ThresholdCritic,
}

/// A critic with a weight and a power only (ConstraintCritic).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct WeightedCritic {
    /// whether the critic scores at all
    pub enabled: bool,
    /// weight `w` (≥ 0, finite): the critic adds `(w · c)^p`
    pub cost_weight: f64,
    /// power `p` (1 … 8)
    pub cost_power: u32,
}

/// A critic with a distance threshold (GoalCritic, GoalAngleCritic, PreferForwardCritic).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct ThresholdCritic {
    /// whether the critic scores at all
    pub enabled: bool,
    /// weight `w` (≥ 0, finite)
    pub cost_weight: f64,
    /// power `p` (1 … 8)
    pub cost_power: u32,
    /// the distance that switches the critic on or off, m (≥ 0; which distance: the
    /// critic's docs)
    pub threshold_to_consider: f64,
}

/// PathFollowCritic's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct OffsetCritic {
    /// whether the critic scores at all
    pub enabled: bool,
    /// weight `w` (≥ 0, finite)
    pub cost_weight: f64,
    /// power `p` (1 … 8)
    pub cost_power: u32,
    /// robot-to-goal distance below which the critic is off, m (≥ 0)
    pub threshold_to_consider: f64,
    /// path poses past the furthest one the batch reaches that the critic aims at (Nav2: 6)
    pub offset_from_furthest: usize,
}

/// PathAlignCritic's parameters (the costmap-only ones, `max_path_occupancy_ratio` and
/// `occupancy_check_min_distance`, are left out: there are no obstacles here).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct PathAlignCriticParams {
    /// whether the critic scores at all
    pub enabled: bool,
    /// weight `w` (≥ 0, finite; Nav2 README: 10.0)
    pub cost_weight: f64,
    /// power `p` (1 … 8; Nav2 README: 1)
    pub cost_power: u32,
    /// local path length below which the critic is off, m (≥ 0; Nav2 README: 0.5)
    pub threshold_to_consider: f64,
    /// the furthest path pose the batch reaches must be at least this index for the critic
    /// to score (Nav2 README: 20)
    pub offset_from_furthest: usize,
    /// every how many trajectory points the critic samples (≥ 1; Nav2 README: 4)
    pub trajectory_point_step: usize,
    /// also penalise the heading difference to the path poses (Nav2 README: false)
    pub use_path_orientations: bool,
}

/// PathAngleCritic's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct PathAngleCriticParams {
    /// whether the critic scores at all
    pub enabled: bool,
    /// weight `w` (≥ 0, finite; Nav2 README: 2.2)
    pub cost_weight: f64,
    /// power `p` (1 … 8; Nav2 README: 1)
    pub cost_power: u32,
    /// robot-to-goal distance below which the critic is off, m (≥ 0; Nav2 README: 0.5)
    pub threshold_to_consider: f64,
    /// path poses past the furthest one the batch reaches that the critic aims at (Nav2
    /// README: 4)
    pub offset_from_furthest: usize,
    /// the critic scores only when the robot's heading is at least this far from the
    /// direction to its aim point, rad (in [0, π]; Nav2 README: 0.785398)
    pub max_angle_to_furthest: f64,
    /// 0: forward preference; 1: no directional preference (reversing counts as aligned;
    /// only with `vx_min < 0`, else Nav2 falls back to 0). Nav2's mode 2 (the path's own
    /// orientations) is not offered.
    pub mode: u32,
}

impl Default for MppiParams {
    fn default() -> Self {
        Self {
            batch_size: 1000,
            time_steps: 56,
            model_dt: 0.05,
            iteration_count: 1,
            temperature: 0.3,
            gamma: 0.015,
            vx_std: 0.2,
            wz_std: 0.4,
            vx_max: 0.5,
            vx_min: -0.35,
            wz_max: 1.9,
            ax_max: 3.0,
            ax_min: -3.0,
            az_max: 3.5,
            regenerate_noises: false,
            open_loop: false,
            constraint_critic: WeightedCritic {
                enabled: true,
                cost_weight: 4.0,
                cost_power: 1,
            },
            goal_critic: ThresholdCritic {
                enabled: true,
                cost_weight: 5.0,
                cost_power: 1,
                threshold_to_consider: 1.4,
            },
            goal_angle_critic: ThresholdCritic {
                enabled: true,
                cost_weight: 3.0,
                cost_power: 1,
                threshold_to_consider: 0.5,
            },
            path_align_critic: PathAlignCriticParams::default(),
            path_follow_critic: OffsetCritic::default(),
            path_angle_critic: PathAngleCriticParams::default(),
            prefer_forward_critic: ThresholdCritic {
                enabled: true,
                cost_weight: 5.0,
                cost_power: 1,
                threshold_to_consider: 0.5,
            },
        }
    }
}

impl Default for WeightedCritic {
    /// ConstraintCritic's defaults (Nav2 README: weight 4.0, power 1).
    fn default() -> Self {
        MppiParams::default().constraint_critic
    }
}

impl Default for ThresholdCritic {
    /// GoalCritic's defaults (Nav2 README: weight 5.0, power 1, threshold 1.4 m).
    fn default() -> Self {
        Self {
            enabled: true,
            cost_weight: 5.0,
            cost_power: 1,
            threshold_to_consider: 1.4,
        }
    }
}

impl Default for OffsetCritic {
    /// PathFollowCritic's defaults (Nav2 README: weight 5.0, power 1, offset 6, threshold
    /// 1.4 m).
    fn default() -> Self {
        Self {
            enabled: true,
            cost_weight: 5.0,
            cost_power: 1,
            threshold_to_consider: 1.4,
            offset_from_furthest: 6,
        }
    }
}

impl Default for PathAlignCriticParams {
    fn default() -> Self {
        Self {
            enabled: true,
            cost_weight: 10.0,
            cost_power: 1,
            threshold_to_consider: 0.5,
            offset_from_furthest: 20,
            trajectory_point_step: 4,
            use_path_orientations: false,
        }
    }
}

impl Default for PathAngleCriticParams {
    fn default() -> Self {
        Self {
            enabled: true,
            cost_weight: 2.2,
            cost_power: 1,
            threshold_to_consider: 0.5,
            offset_from_furthest: 4,
            // Nav2's literal 0.785398 (π/4 to six decimals), kept as Nav2 writes it
            #[allow(clippy::approx_constant)]
            max_angle_to_furthest: 0.785398,
            mode: 0,
        }
    }
}

fn bad(key: &'static str, value: f64, expected: &'static str) -> TrackerError {
    TrackerError::Parameter {
        key,
        value,
        expected,
    }
}

/// The range a real parameter must lie in, with the words of its error.
#[derive(Debug, Clone, Copy)]
enum Range {
    /// `> 0` and finite
    Positive,
    /// `≥ 0` and finite
    NonNegative,
    /// `≤ 0` and finite
    NonPositive,
    /// `< 0` and finite
    Negative,
    /// in `[0, π]`
    ZeroToPi,
}

impl Range {
    /// `Ok` when `value` is in the range, else the error naming `key` and `value`.
    fn check(self, key: &'static str, value: f64) -> Result<(), TrackerError> {
        let (ok, expected) = match self {
            Range::Positive => (value > 0.0 && value.is_finite(), "must be > 0 and finite"),
            Range::NonNegative => (value >= 0.0 && value.is_finite(), "must be ≥ 0 and finite"),
            Range::NonPositive => (value <= 0.0 && value.is_finite(), "must be ≤ 0 and finite"),
            Range::Negative => (value < 0.0 && value.is_finite(), "must be < 0 and finite"),
            Range::ZeroToPi => (
                (0.0..=core::f64::consts::PI).contains(&value),
                "must be in [0, π]",
            ),
        };
        if ok {
            Ok(())
        } else {
            Err(bad(key, value, expected))
        }
    }
}

/// Every `(key, value, range)` of `table` in order; the first out of its range is the error.
fn check_all(table: &[(&'static str, f64, Range)]) -> Result<(), TrackerError> {
    table
        .iter()
        .try_for_each(|&(key, value, range)| range.check(key, value))
}

/// The largest `cost_power` accepted (a larger power overflows the cost of any trajectory
/// that strays a few metres).
pub const MAX_COST_POWER: u32 = 8;

/// The most rollout points `batch_size × time_steps` accepted: each is about 9 `f64`s of
/// buffers (noises, controls, states), so 1e7 points are about 0.7 GB; Nav2's default is
/// 1000 × 56 = 56 000. A larger batch is refused before anything is allocated.
pub const MAX_ROLLOUT_POINTS: usize = 10_000_000;

/// The most rollout points simulated per control period, `iteration_count × batch_size ×
/// time_steps` (about a second of CPU at 1e8); Nav2's default is 56 000.
pub const MAX_POINTS_PER_PERIOD: usize = 100_000_000;

fn weight_and_power(
    weight_key: &'static str,
    weight: f64,
    power_key: &'static str,
    power: u32,
) -> Result<(), TrackerError> {
    Range::NonNegative.check(weight_key, weight)?;
    if (1..=MAX_COST_POWER).contains(&power) {
        Ok(())
    } else {
        Err(bad(
            power_key,
            f64::from(power),
            "must be an integer in 1 … 8",
        ))
    }
}

impl MppiParams {
    /// Checks every parameter; the error names the key as a scenario spells it
    /// (`GoalCritic.cost_weight`) and the value. `period` is the control period `T_c` (s):
    /// Nav2 refuses a `model_dt` below it.
    pub fn validate(&self, period: f64) -> Result<(), TrackerError> {
        if self.batch_size == 0 {
            return Err(bad("batch_size", 0.0, "must be ≥ 1"));
        }
        if self.time_steps < 2 {
            return Err(bad("time_steps", self.time_steps as f64, "must be ≥ 2"));
        }
        if self.iteration_count == 0 {
            return Err(bad("iteration_count", 0.0, "must be ≥ 1"));
        }
        let points = self.batch_size.saturating_mul(self.time_steps);
        if points > MAX_ROLLOUT_POINTS {
            return Err(bad(
                "batch_size",
                self.batch_size as f64,
                "batch_size × time_steps must be at most 1e7 rollout points (memory)",
            ));
        }
        if points.saturating_mul(self.iteration_count) > MAX_POINTS_PER_PERIOD {
            return Err(bad(
                "iteration_count",
                self.iteration_count as f64,
                "iteration_count × batch_size × time_steps must be at most 1e8 rollout points \
                 per control period",
            ));
        }
        Range::Positive.check("model_dt", self.model_dt)?;
        if self.model_dt + 1e-6 < period {
            return Err(bad(
                "model_dt",
                self.model_dt,
                "must not be below the control period tracker.period (Nav2: set it equal)",
            ));
        }
        check_all(&[
            ("temperature", self.temperature, Range::Positive),
            ("gamma", self.gamma, Range::NonNegative),
            ("vx_std", self.vx_std, Range::Positive),
            ("wz_std", self.wz_std, Range::NonNegative),
            ("vx_max", self.vx_max, Range::Positive),
            ("vx_min", self.vx_min, Range::NonPositive),
            ("wz_max", self.wz_max, Range::Positive),
            ("ax_max", self.ax_max, Range::Positive),
            ("ax_min", self.ax_min, Range::Negative),
            ("az_max", self.az_max, Range::Positive),
        ])?;
        let c = &self.constraint_critic;
        weight_and_power(
            "ConstraintCritic.cost_weight",
            c.cost_weight,
            "ConstraintCritic.cost_power",
            c.cost_power,
        )?;
        // (weight key, power key, threshold key, weight, power, threshold), in order
        let (goal, angle, forward) = (
            &self.goal_critic,
            &self.goal_angle_critic,
            &self.prefer_forward_critic,
        );
        let (follow, align) = (&self.path_follow_critic, &self.path_align_critic);
        let critics: [(&'static str, &'static str, &'static str, f64, u32, f64); 5] = [
            (
                "GoalCritic.cost_weight",
                "GoalCritic.cost_power",
                "GoalCritic.threshold_to_consider",
                goal.cost_weight,
                goal.cost_power,
                goal.threshold_to_consider,
            ),
            (
                "GoalAngleCritic.cost_weight",
                "GoalAngleCritic.cost_power",
                "GoalAngleCritic.threshold_to_consider",
                angle.cost_weight,
                angle.cost_power,
                angle.threshold_to_consider,
            ),
            (
                "PreferForwardCritic.cost_weight",
                "PreferForwardCritic.cost_power",
                "PreferForwardCritic.threshold_to_consider",
                forward.cost_weight,
                forward.cost_power,
                forward.threshold_to_consider,
            ),
            (
                "PathFollowCritic.cost_weight",
                "PathFollowCritic.cost_power",
                "PathFollowCritic.threshold_to_consider",
                follow.cost_weight,
                follow.cost_power,
                follow.threshold_to_consider,
            ),
            (
                "PathAlignCritic.cost_weight",
                "PathAlignCritic.cost_power",
                "PathAlignCritic.threshold_to_consider",
                align.cost_weight,
                align.cost_power,
                align.threshold_to_consider,
            ),
        ];
        for (w, p, t, weight, power, threshold) in critics {
            weight_and_power(w, weight, p, power)?;
            Range::NonNegative.check(t, threshold)?;
        }
        if align.trajectory_point_step == 0 {
            return Err(bad(
                "PathAlignCritic.trajectory_point_step",
                0.0,
                "must be ≥ 1",
            ));
        }
        let g = &self.path_angle_critic;
        weight_and_power(
            "PathAngleCritic.cost_weight",
            g.cost_weight,
            "PathAngleCritic.cost_power",
            g.cost_power,
        )?;
        check_all(&[
            (
                "PathAngleCritic.threshold_to_consider",
                g.threshold_to_consider,
                Range::NonNegative,
            ),
            (
                "PathAngleCritic.max_angle_to_furthest",
                g.max_angle_to_furthest,
                Range::ZeroToPi,
            ),
        ])?;
        if g.mode > 1 {
            return Err(bad(
                "PathAngleCritic.mode",
                f64::from(g.mode),
                "must be 0 (forward preference) or 1 (no directional preference)",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        MppiParams::default().validate(0.05).unwrap();
    }

    fn key_of(p: &MppiParams) -> &'static str {
        match p.validate(0.05) {
            Err(TrackerError::Parameter { key, .. }) => key,
            other => panic!("expected a parameter error, got {other:?}"),
        }
    }

    #[test]
    fn a_batch_too_large_to_allocate_is_refused_before_allocation() {
        let d = MppiParams::default();
        let huge = MppiParams {
            batch_size: 1_000_000_000,
            ..d.clone()
        };
        let e = huge.validate(0.05).unwrap_err().to_string();
        assert!(e.contains("batch_size") && e.contains("1000000000"), "{e}");
        let steps = MppiParams {
            time_steps: 1_000_000_000,
            ..d.clone()
        };
        assert!(
            steps
                .validate(0.05)
                .unwrap_err()
                .to_string()
                .contains("batch_size")
        );
        let both = MppiParams {
            time_steps: usize::MAX,
            batch_size: usize::MAX,
            ..d.clone()
        };
        assert!(both.validate(0.05).is_err());
        let iterations = MppiParams {
            iteration_count: 1_000_000_000,
            ..d.clone()
        };
        let e = iterations.validate(0.05).unwrap_err().to_string();
        assert!(
            e.contains("iteration_count") && e.contains("1000000000"),
            "{e}"
        );
        let at_limit = MppiParams {
            batch_size: 10_000,
            time_steps: 1_000,
            ..d
        };
        assert!(at_limit.validate(0.05).is_ok());
    }

    #[test]
    fn bad_parameters_are_named() {
        let d = MppiParams::default();
        let cases: [(MppiParams, &str); 14] = [
            (
                MppiParams {
                    batch_size: 0,
                    ..d.clone()
                },
                "batch_size",
            ),
            (
                MppiParams {
                    time_steps: 1,
                    ..d.clone()
                },
                "time_steps",
            ),
            (
                MppiParams {
                    iteration_count: 0,
                    ..d.clone()
                },
                "iteration_count",
            ),
            (
                MppiParams {
                    model_dt: 0.01,
                    ..d.clone()
                },
                "model_dt",
            ),
            (
                MppiParams {
                    model_dt: f64::NAN,
                    ..d.clone()
                },
                "model_dt",
            ),
            (
                MppiParams {
                    temperature: 0.0,
                    ..d.clone()
                },
                "temperature",
            ),
            (
                MppiParams {
                    vx_std: -0.1,
                    ..d.clone()
                },
                "vx_std",
            ),
            (
                MppiParams {
                    vx_min: 0.1,
                    ..d.clone()
                },
                "vx_min",
            ),
            (
                MppiParams {
                    ax_min: 1.0,
                    ..d.clone()
                },
                "ax_min",
            ),
            (
                MppiParams {
                    goal_angle_critic: ThresholdCritic {
                        cost_power: 0,
                        ..d.goal_angle_critic
                    },
                    ..d.clone()
                },
                "GoalAngleCritic.cost_power",
            ),
            (
                MppiParams {
                    prefer_forward_critic: ThresholdCritic {
                        threshold_to_consider: -1.0,
                        ..d.prefer_forward_critic
                    },
                    ..d.clone()
                },
                "PreferForwardCritic.threshold_to_consider",
            ),
            (
                MppiParams {
                    path_align_critic: PathAlignCriticParams {
                        trajectory_point_step: 0,
                        ..d.path_align_critic
                    },
                    ..d.clone()
                },
                "PathAlignCritic.trajectory_point_step",
            ),
            (
                MppiParams {
                    path_angle_critic: PathAngleCriticParams {
                        mode: 2,
                        ..d.path_angle_critic
                    },
                    ..d.clone()
                },
                "PathAngleCritic.mode",
            ),
            (
                MppiParams {
                    path_follow_critic: OffsetCritic {
                        cost_weight: f64::INFINITY,
                        ..d.path_follow_critic
                    },
                    ..d.clone()
                },
                "PathFollowCritic.cost_weight",
            ),
        ];
        for (p, key) in cases {
            assert_eq!(key_of(&p), key);
        }
        let err = MppiParams {
            temperature: -2.0,
            ..d
        }
        .validate(0.05)
        .unwrap_err();
        assert!(err.to_string().contains("temperature") && err.to_string().contains("-2"));
    }
}
