//! Helpers the figures share: grids, ranges, numbers and names as the figures print them, and
//! the chart type and error of the drawing code.

use fractrack_fuzzy::Engine;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::ReportError;

/// What drawing a figure gives: nothing, or plotters' error as text.
pub(super) type Drawn = Result<(), String>;

/// A chart with `f64` axes, as every fuzzy figure draws on.
pub(super) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Plotters' drawing error as text.
pub(super) fn plot_err<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> String {
    e.to_string()
}

/// The grid `lo, …, hi` with `n` points.
pub(super) fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            if i + 1 == n {
                hi
            } else {
                lo + (hi - lo) * i as f64 / (n - 1) as f64
            }
        })
        .collect()
}

/// An error naming the variable unless `[lo, hi]` is finite with `lo < hi`.
pub(super) fn finite_range(
    engine: &Engine,
    what: &str,
    name: &str,
    lo: f64,
    hi: f64,
) -> Result<(), ReportError> {
    if lo.is_finite() && hi.is_finite() && lo < hi {
        Ok(())
    } else {
        Err(ReportError::InvalidData {
            what: format!("fuzzy system {}: {what} {name} range", engine.name),
            value: format!("[{lo}, {hi}]"),
            reason: "a plotted variable needs a finite range with min < max",
        })
    }
}

/// The system's name as its figures' names begin (`fis` if it has none); the figures' file
/// stems are derived from their names by [`fractrack_results::name::file_stems`].
pub(super) fn system_name(engine: &Engine) -> &str {
    if engine.name.is_empty() {
        "fis"
    } else {
        &engine.name
    }
}

/// `name [unit]`, or `name` without a unit.
pub(super) fn with_unit(name: &str, unit: &Option<String>) -> String {
    match unit {
        Some(u) => format!("{name} [{u}]"),
        None => name.to_string(),
    }
}

/// At most 4 significant digits, no trailing zeros, no `-0`: `-1`, `0.175`, `18.33`.
pub(crate) fn fmt_num(v: f64) -> String {
    if !v.is_finite() {
        return v.to_string();
    }
    if v == 0.0 {
        return "0".to_string();
    }
    let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 12) as usize;
    let mut t = format!("{v:.digits$}");
    if t.contains('.') {
        t = t.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    if t == "-0" { "0".to_string() } else { t }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short() {
        assert_eq!(fmt_num(-1.0), "-1");
        assert_eq!(fmt_num(0.175), "0.175");
        assert_eq!(fmt_num(55.0 / 3.0), "18.33");
        assert_eq!(fmt_num(-1e-9), "-0.000000001");
        assert_eq!(fmt_num(2000.0), "2000");
    }
}
