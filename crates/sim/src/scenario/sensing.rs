//! `[sensing]`: what the controller measures (docs/realistic.md §1).
//!
//! ```toml
//! [sensing]
//! measurement = "odometry"   # "truth" (default) | "odometry"
//! counts_per_rev = 19150     # encoder counts per wheel revolution (needed by "odometry"),
//!                            # 1 … 2⁵³ (crate::sensing::MAX_COUNTS_PER_REV)
//! ```

use serde::{Deserialize, Serialize};

use crate::error::SimError;
use crate::plant::RobotParams;
use crate::sensing::{Encoders, Sensing};

/// `measurement`: the plant's true pose and twist, or wheel odometry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MeasurementKind {
    /// the true pose and twist of P0 (plus any `[disturbances.measurement_noise]`)
    #[default]
    Truth,
    /// dead reckoning from the wheel encoders with the nominal `[robot]` radius and track
    /// (plus any measurement noise)
    Odometry,
}

/// `[sensing]`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SensingSection {
    /// `truth` (default) or `odometry`
    pub measurement: MeasurementKind,
    /// encoder counts per wheel revolution (1 to [`crate::sensing::MAX_COUNTS_PER_REV`]),
    /// required by `odometry` and unused by `truth` (so that a study can switch
    /// `measurement` alone), checked with either
    #[serde(skip_serializing_if = "Option::is_none")]
    pub counts_per_rev: Option<u64>,
}

impl SensingSection {
    /// Whether it is the default (truth, no encoder): then left out of the filled scenario.
    pub fn is_off(&self) -> bool {
        *self == Self::default()
    }

    /// The sensing of a run, with the odometry's nominal geometry from `robot`. Errors name the
    /// key.
    pub fn build(&self, robot: &RobotParams) -> Result<Sensing, SimError> {
        if let Some(n) = self.counts_per_rev {
            crate::sensing::check_counts_per_rev(n)?;
        }
        match (self.measurement, self.counts_per_rev) {
            (MeasurementKind::Truth, _) => Ok(Sensing::Truth),
            (MeasurementKind::Odometry, None) => Err(SimError::MissingKey {
                name: "sensing.counts_per_rev".to_owned(),
                reason: "measurement = \"odometry\" reads wheel encoders of that resolution",
            }),
            (MeasurementKind::Odometry, Some(n)) => Ok(Sensing::Odometry(Encoders::new(
                n,
                robot.wheel_radius,
                robot.half_track,
            )?)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn odometry_needs_its_encoder() {
        let s: SensingSection = toml::from_str("measurement = \"odometry\"\n").unwrap();
        let e = s.build(&RobotParams::default()).unwrap_err().to_string();
        assert!(e.contains("sensing.counts_per_rev"), "{e}");
        let s: SensingSection =
            toml::from_str("measurement = \"odometry\"\ncounts_per_rev = 0\n").unwrap();
        let e = s.build(&RobotParams::default()).unwrap_err().to_string();
        assert!(e.starts_with("sensing.counts_per_rev = 0"), "{e}");
        let e = toml::from_str::<SensingSection>("measurement = \"gps\"\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("gps") && e.contains("odometry"), "{e}");
        let e = toml::from_str::<SensingSection>("count_per_rev = 5\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("count_per_rev"), "{e}");
        // near 2⁶³: refused with either measurement, naming the bound
        for m in ["truth", "odometry"] {
            let s: SensingSection = toml::from_str(&format!(
                "measurement = \"{m}\"\ncounts_per_rev = 9223372036854775807\n"
            ))
            .unwrap();
            let e = s.build(&RobotParams::default()).unwrap_err().to_string();
            assert!(
                e.starts_with(
                    "sensing.counts_per_rev = 9223372036854775807: must be at most \
                     9007199254740992"
                ),
                "{e}"
            );
        }
        let s: SensingSection = toml::from_str("counts_per_rev = 500\n").unwrap();
        assert_eq!(s.build(&RobotParams::default()).unwrap(), Sensing::Truth);
    }
}
