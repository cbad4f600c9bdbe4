//! Operating points: the input pairs visited during runs, how often they sit at the ends of
//! the ranges, and their marks on a surface (white discs, area growing with the count).

use std::fmt::Write as _;

use fractrack_fuzzy::Engine;
use plotters::prelude::*;

use super::layout::{Chart, Drawn, plot_err};
use super::surface::Surface;
use crate::ReportError;
use crate::palette::REFERENCE_COLOR;

/// Input pairs visited during runs, to mark on the surfaces over those two inputs.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct OperatingPoints {
    /// what the points are, e.g. `Fuzzy-PID and Fuzzy-FOPIDF, 5 trajectories`
    pub label: String,
    /// the input on the horizontal axis (a name of the engine's inputs)
    pub x_input: String,
    /// the input on the vertical axis
    pub y_input: String,
    /// `(x, y)` samples; non-finite pairs are skipped
    pub points: Vec<(f64, f64)>,
}

/// How often operating points sit at or beyond the ends of the input ranges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Saturation {
    /// finite samples counted
    pub samples: usize,
    /// fraction of samples with `x ≤ x_min` or `x ≥ x_max`
    pub x: f64,
    /// fraction with `y ≤ y_min` or `y ≥ y_max`
    pub y: f64,
    /// fraction with either
    pub either: f64,
}

/// Counts the finite samples at or beyond the ends of `x_range` and `y_range` (NaN fractions
/// for no samples).
///
/// # Example
/// ```
/// let s = fractrack_report::saturation(&[(0.0, 0.0), (1.5, 0.0), (0.2, -2.0), (f64::NAN, 0.0)],
///                                       (-1.0, 1.0), (-2.0, 2.0));
/// assert_eq!(s.samples, 3);
/// assert!((s.x - 1.0 / 3.0).abs() < 1e-12 && (s.either - 2.0 / 3.0).abs() < 1e-12);
/// ```
pub fn saturation(points: &[(f64, f64)], x_range: (f64, f64), y_range: (f64, f64)) -> Saturation {
    let (mut n, mut nx, mut ny, mut ne) = (0usize, 0usize, 0usize, 0usize);
    for &(x, y) in points {
        if !(x.is_finite() && y.is_finite()) {
            continue;
        }
        n += 1;
        let sx = x <= x_range.0 || x >= x_range.1;
        let sy = y <= y_range.0 || y >= y_range.1;
        nx += usize::from(sx);
        ny += usize::from(sy);
        ne += usize::from(sx || sy);
    }
    let f = |k: usize| {
        if n == 0 {
            f64::NAN
        } else {
            k as f64 / n as f64
        }
    };
    Saturation {
        samples: n,
        x: f(nx),
        y: f(ny),
        either: f(ne),
    }
}

/// An error unless both inputs the points name are inputs of `engine`.
pub(super) fn check_inputs(engine: &Engine, o: &OperatingPoints) -> Result<(), ReportError> {
    for name in [&o.x_input, &o.y_input] {
        if engine.input_index(name).is_none() {
            return Err(ReportError::InvalidData {
                what: format!("operating points of fuzzy system {}: input", engine.name),
                value: name.clone(),
                reason: "is not an input variable of the system",
            });
        }
    }
    Ok(())
}

/// The axes of the surfaces over inputs `a < b`: the overlay's axis order if it names this
/// pair (and then its points), else `(a, b)` without points.
pub(super) fn pair_order<'a>(
    engine: &Engine,
    overlay: Option<&'a OperatingPoints>,
    a: usize,
    b: usize,
) -> (usize, usize, Option<&'a OperatingPoints>) {
    match overlay {
        Some(o) => {
            let (ox, oy) = (
                engine.input_index(&o.x_input),
                engine.input_index(&o.y_input),
            );
            if (ox, oy) == (Some(a), Some(b)) {
                (a, b, Some(o))
            } else if (ox, oy) == (Some(b), Some(a)) {
                (b, a, Some(o))
            } else {
                (a, b, None)
            }
        }
        None => (a, b, None),
    }
}

/// The operating points on one surface: binned on its grid, and what the caption says of them.
pub(super) struct Marks {
    /// binned points: (x, y, count)
    pub(super) bins: Vec<(f64, f64, usize)>,
    /// the largest count
    pub(super) max_bin: usize,
    /// the caption's sentences on the points (with a leading space)
    pub(super) caption: String,
}

/// Bins `o`'s points on the grid of `s` (a surface over `o`'s two inputs, in either order)
/// and states their saturation.
pub(super) fn marks_on(engine: &Engine, o: &OperatingPoints, s: &Surface) -> Marks {
    let xv = &engine.inputs[s.x_input];
    let yv = &engine.inputs[s.y_input];
    // the points in this surface's (x, y) order
    let pts: Vec<(f64, f64)> = if engine.input_index(&o.x_input) == Some(s.x_input) {
        o.points.clone()
    } else {
        o.points.iter().map(|(p, q)| (*q, *p)).collect()
    };
    let sat = saturation(&pts, (xv.min, xv.max), (yv.min, yv.max));
    let mut caption = String::new();
    let _ = write!(
        caption,
        " White discs: the operating points of {} ({} samples, disc area ∝ \
         samples per grid cell, points beyond a range drawn on its edge). At \
         or beyond the ends of the input ranges, where the outer terms \
         saturate: {} {} of the samples, {} {}, either {}.",
        o.label,
        sat.samples,
        xv.name,
        pct(sat.x),
        yv.name,
        pct(sat.y),
        pct(sat.either)
    );
    let (bins, max_bin) = bin_points(s, &pts);
    Marks {
        bins,
        max_bin,
        caption,
    }
}

/// The points counted per grid point of `s` (nearest, clamped to the grid): `(x, y, count)`
/// of the grid points with any, and the largest count.
fn bin_points(s: &Surface, points: &[(f64, f64)]) -> (Vec<(f64, f64, usize)>, usize) {
    let nx = s.xs.len();
    let ny = s.ys.len();
    let (x0, x1) = (s.xs[0], s.xs[nx - 1]);
    let (y0, y1) = (s.ys[0], s.ys[ny - 1]);
    let mut counts = vec![0usize; nx * ny];
    for &(x, y) in points {
        if !(x.is_finite() && y.is_finite()) {
            continue;
        }
        let fi = ((x - x0) / (x1 - x0) * (nx - 1) as f64).round();
        let fj = ((y - y0) / (y1 - y0) * (ny - 1) as f64).round();
        let i = fi.clamp(0.0, (nx - 1) as f64) as usize;
        let j = fj.clamp(0.0, (ny - 1) as f64) as usize;
        counts[j * nx + i] += 1;
    }
    let max = counts.iter().copied().max().unwrap_or(0);
    let bins = counts
        .iter()
        .enumerate()
        .filter(|(_, c)| **c > 0)
        .map(|(k, c)| (s.xs[k % nx], s.ys[k / nx], *c))
        .collect();
    (bins, max)
}

/// A fraction as a percentage, `n/a` for NaN.
fn pct(f: f64) -> String {
    if f.is_nan() {
        "n/a".to_string()
    } else {
        format!("{:.1} %", 100.0 * f)
    }
}

/// Draws the binned points as white discs with a thin rim, the largest `r_max` px (half a grid
/// cell, 2 to 6 px), the area proportional to the count.
pub(super) fn draw_marks<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    nx: usize,
    bins: &[(f64, f64, usize)],
    max_bin: usize,
) -> Drawn {
    let (pw, _) = chart.plotting_area().dim_in_pixel();
    let cell = (f64::from(pw) / nx as f64).max(2.0);
    let r_max = (0.5 * cell).clamp(2.0, 6.0);
    let radius = |c: usize| (r_max * (c as f64 / max_bin as f64).sqrt()).max(1.5);
    chart
        .draw_series(bins.iter().map(|(x, y, c)| {
            Circle::new((*x, *y), radius(*c).round() as i32, WHITE.mix(0.9).filled())
        }))
        .map_err(plot_err)?;
    chart
        .draw_series(bins.iter().map(|(x, y, c)| {
            Circle::new(
                (*x, *y),
                radius(*c).round() as i32,
                REFERENCE_COLOR.stroke_width(1),
            )
        }))
        .map_err(plot_err)?;
    Ok(())
}
