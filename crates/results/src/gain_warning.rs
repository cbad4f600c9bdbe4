//! The thresholds of the warnings that a closed-loop run's gains do not suit its robot
//! (docs/realistic.md §1.3), defined here once for `fractrack run` (which judges a run,
//! `fractrack_sim::gain_check`), a study's `warnings.csv` and its report.

/// A run whose torque limit clipped a wheel at more than this fraction of its control steps
/// is warned about ("most of its time at the drive limit"): `warnings.csv` kind
/// [`DRIVE_SATURATED`].
pub const SATURATED_FRACTION: f64 = 0.5;

/// A run whose final position error `e(T)` is more than this fraction of its path's extent
/// (the diagonal of the bounding box of the reference positions over the run), and more
/// than its initial error `e(0)`, is warned about: `warnings.csv` kind [`OFF_PATH`].
pub const OFF_PATH_FRACTION: f64 = 0.25;

/// The `warnings.csv` kind of a run most of whose control steps were at the torque limit.
pub const DRIVE_SATURATED: &str = "drive_saturated";

/// The `warnings.csv` kind of a run that ended far off its path.
pub const OFF_PATH: &str = "off_path";

/// Where the repository keeps the controller tables tuned for the Pioneer 3-DX profile
/// (`fractrack tune studies/fair-tune.toml`), one per kind of [`TUNED_KINDS`], for a
/// scenario's `[controller] file = …` or a study's controller axis.
pub const TUNED_TABLES: &str = "studies/fair/";

/// The kinds that [`TUNED_TABLES`] holds a table for (`pid.toml`, …).
pub const TUNED_KINDS: [&str; 4] = ["pid", "fopid", "fuzzy-pid", "fuzzy-fopidf"];

/// The thresholds in words, for the report and the CLI.
pub fn thresholds_text() -> String {
    format!(
        "the torque limit clipped a wheel at more than {:.0} % of the control steps \
         ({DRIVE_SATURATED}), or the run ended further off the path than it started and by \
         more than {:.0} % of the path's extent ({OFF_PATH})",
        100.0 * SATURATED_FRACTION,
        100.0 * OFF_PATH_FRACTION
    )
}
