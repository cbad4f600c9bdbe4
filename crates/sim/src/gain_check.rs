//! Whether a closed-loop run's gains suit its robot (docs/realistic.md §1.3; the thresholds
//! are [`fractrack_results::gain_warning`]'s): a run that
//! spends most of its control steps at the torque limit, or that ends far off its path, is
//! warned about. The paper's gains are tuned for the paper's robot without limits; under a
//! drive limit (`[limits] profile = "pioneer-3dx"`) they can saturate the drive and lose the
//! path, and the tables `fractrack tune` wrote for that robot ([`TUNED_TABLES`]) are the
//! gains to use instead.
//!
//! - **Saturated**: the controller's torque limit (the drive's torque–speed limit, or
//!   `controller.torque_limit`) clipped a wheel at more than [`SATURATED_FRACTION`] of the
//!   control steps `k < n` ([`fractrack_control::InnerOutput::saturated`]).
//! - **Off the path**: the final position error `e(T)` is more than [`OFF_PATH_FRACTION`] of
//!   the path's extent, the diagonal of the bounding box of the reference positions over the
//!   run, and more than the initial error `e(0)` (a run still closing an initial offset is
//!   not judged, nor a path without extent). A path tracker's run (pure pursuit, RPP, MPPI
//!   over the inner loop: [`GainCheck::path_tracker`]) is not judged so either: it follows
//!   the path at its own speed, and its error to the time-indexed point measures how far it
//!   is ahead or behind, not how far off the path, nor anything of the inner loop's gains.

use std::fmt;

use crate::error::SimError;
use crate::observer::Observer;
use crate::sample::Sample;

pub use fractrack_results::gain_warning::{
    DRIVE_SATURATED, OFF_PATH, OFF_PATH_FRACTION, SATURATED_FRACTION, TUNED_KINDS, TUNED_TABLES,
};

/// Counts, over a run, the control steps of a two-loop controller and those at which its
/// torque limit clipped a wheel, and the bounding box of the reference positions.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GainCheck {
    /// control steps `k < n` of a two-loop controller
    pub steps: usize,
    /// of those, the steps at which the torque limit clipped a wheel
    pub saturated: usize,
    /// `[x_min, x_max, y_min, y_max]` of the reference positions, m (`None` before the first
    /// sample with a reference)
    pub extent: Option<[f64; 4]>,
    /// the position error `e(0)` of the first sample with a reference, m
    pub initial_error: Option<f64>,
    /// the run's tracker follows its path, not the time-indexed reference
    /// ([`fractrack_trackers::Tracker::follows_time_reference`]): its final error is not
    /// judged
    pub path_tracker: bool,
}

impl Observer for GainCheck {
    fn observe(&mut self, s: &Sample) -> Result<(), SimError> {
        let Some(t) = &s.telemetry else {
            return Ok(());
        };
        if self.initial_error.is_none() {
            self.initial_error = s.e;
        }
        let (x, y) = (t.reference.x, t.reference.y);
        if x.is_finite() && y.is_finite() {
            let b = self.extent.get_or_insert([x, x, y, y]);
            *b = [b[0].min(x), b[1].max(x), b[2].min(y), b[3].max(y)];
        }
        if let (Some(c), false) = (&t.control, s.last) {
            self.steps += 1;
            self.saturated += usize::from(c.inner.saturated);
        }
        Ok(())
    }
}

impl GainCheck {
    /// The fraction of the control steps at which the torque limit clipped a wheel (`None`
    /// without a two-loop controller).
    pub fn saturated_fraction(&self) -> Option<f64> {
        (self.steps > 0).then(|| self.saturated as f64 / self.steps as f64)
    }

    /// The path's extent: the diagonal of the reference positions' bounding box, m.
    pub fn path_extent(&self) -> Option<f64> {
        self.extent.map(|[x0, x1, y0, y1]| (x1 - x0).hypot(y1 - y0))
    }

    /// The warnings of a closed-loop run that ended with the position error `final_error`
    /// (m), saturated first; none for a run without a two-loop controller.
    pub fn warnings(&self, final_error: Option<f64>) -> Vec<GainWarning> {
        let Some(fraction) = self.saturated_fraction() else {
            return Vec::new();
        };
        let mut out = Vec::new();
        if fraction > SATURATED_FRACTION {
            out.push(GainWarning::Saturated { fraction });
        }
        if let (Some(final_error), Some(extent), false) =
            (final_error, self.path_extent(), self.path_tracker)
        {
            // a NaN error (a run that blew up) is off the path too
            let initial = self.initial_error.unwrap_or(0.0);
            let off = !(final_error <= OFF_PATH_FRACTION * extent || final_error <= initial);
            if extent > 0.0 && off {
                out.push(GainWarning::OffPath {
                    final_error,
                    extent,
                });
            }
        }
        out
    }
}

/// Why a run's gains look unsuited to its robot (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GainWarning {
    /// the torque limit clipped a wheel at `fraction` of the control steps
    Saturated {
        /// saturated control steps / control steps
        fraction: f64,
    },
    /// the run ended `final_error` (m) off a path of extent `extent` (m)
    OffPath {
        /// the final position error `e(T)`, m
        final_error: f64,
        /// the diagonal of the reference's bounding box, m
        extent: f64,
    },
}

impl GainWarning {
    /// Its kind as `warnings.csv` writes it: [`DRIVE_SATURATED`] or [`OFF_PATH`].
    pub fn kind(&self) -> &'static str {
        match self {
            GainWarning::Saturated { .. } => DRIVE_SATURATED,
            GainWarning::OffPath { .. } => OFF_PATH,
        }
    }
}

impl fmt::Display for GainWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            GainWarning::Saturated { fraction } => write!(
                f,
                "the torque limit clipped the wheel torques at {:.0} % of the control steps \
                 (more than {:.0} %)",
                100.0 * fraction,
                100.0 * SATURATED_FRACTION
            ),
            GainWarning::OffPath {
                final_error,
                extent,
            } => write!(
                f,
                "the run ended {final_error:.3} m off the path, more than it started and \
                 more than {:.0} % of the path's extent ({extent:.3} m)",
                100.0 * OFF_PATH_FRACTION,
            ),
        }
    }
}

/// The advice that follows a run's gain warnings: the tuned table of the run's controller
/// kind `kind` (any of them for another kind).
pub fn advice(kind: &str) -> String {
    let file = if TUNED_KINDS.contains(&kind) {
        format!("{kind}.toml")
    } else {
        "fuzzy-fopidf.toml".to_owned()
    };
    format!(
        "the controller's gains may not suit this robot and its limits (the paper's gains \
         are tuned without limits); unless they are tuned already, {TUNED_TABLES} holds gains \
         tuned for the Pioneer 3-DX profile ({}), used with `[controller] file = \
         \"…/{TUNED_TABLES}{file}\"`",
        TUNED_KINDS.map(|k| format!("{k}.toml")).join(", ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thresholds_decide() {
        let check = |steps, saturated, extent| GainCheck {
            steps,
            saturated,
            extent,
            initial_error: Some(0.1),
            path_tracker: false,
        };
        let square = Some([0.0, 3.0, 0.0, 4.0]); // extent 5 m
        assert_eq!(check(10, 5, square).warnings(Some(1.25)), []);
        assert_eq!(
            check(10, 6, square).warnings(Some(1.26)),
            [
                GainWarning::Saturated { fraction: 0.6 },
                GainWarning::OffPath {
                    final_error: 1.26,
                    extent: 5.0
                }
            ]
        );
        assert_eq!(check(10, 0, square).warnings(Some(f64::NAN)).len(), 1);
        // a run still closing a larger initial offset
        let closing = GainCheck {
            initial_error: Some(2.0),
            ..check(10, 0, square)
        };
        assert_eq!(closing.warnings(Some(1.9)), []);
        assert_eq!(closing.warnings(Some(2.1)).len(), 1);
        // no two-loop controller, no path extent
        assert_eq!(check(0, 0, square).warnings(Some(9.0)), []);
        // a path tracker's final error to the time-indexed point is not judged; its
        // saturation is
        let path_tracker = GainCheck {
            path_tracker: true,
            ..check(10, 6, square)
        };
        assert_eq!(
            path_tracker.warnings(Some(9.0)),
            [GainWarning::Saturated { fraction: 0.6 }]
        );
        assert_eq!(
            check(4, 0, Some([1.0, 1.0, 2.0, 2.0])).warnings(Some(9.0)),
            []
        );
        let w = GainWarning::Saturated { fraction: 0.834 }.to_string();
        assert!(w.contains("83 %") && w.contains("50 %"), "{w}");
        assert!(advice("fopid").contains("studies/fair/fopid.toml\""));
        assert!(advice("open-loop").contains("studies/fair/fuzzy-fopidf.toml\""));
    }

    #[test]
    fn the_tuned_tables_exist() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        for kind in TUNED_KINDS {
            let table = root.join(TUNED_TABLES).join(format!("{kind}.toml"));
            let c = crate::scenario::controller_file(&table).unwrap();
            assert_eq!(c["kind"].as_str(), Some(kind), "{}", table.display());
        }
    }
}
