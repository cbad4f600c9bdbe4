//! Distribution figures of one metric over a study's replicates, one box and one curve per
//! controller: a box plot and an empirical distribution function (ECDF), as SVG and PNG with
//! the embedded font and the controllers' fixed styles ([`crate::palette`]).
//!
//! - **Box plot**: the box spans the quartiles (numpy-linear percentiles 25 % and 75 %), the
//!   thick line is the median, the whiskers reach the 5 % and 95 % percentiles (those of
//!   `summary.csv`), each run beyond them is a dot and the mean is a cross. Below each box:
//!   how many values it has and how many runs are not `ok` (they have no value).
//! - **ECDF**: the share of the controller's runs with a value ≤ x, a step per run. The share
//!   counts every run of the cell, so a controller with failed or diverged runs levels off
//!   below 1 by their share. A curve is drawn through at most 2000 of its steps (evenly
//!   spaced in rank, the first and last kept).
//!
//! The same values give the same bytes.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::ReportError;
use crate::figures::{
    Drawn, LegendEntry, Look, draw_legend, draw_line, draw_line_markers, ensure_font,
    stride_indices, text_style, write_png,
};
use crate::palette::SeriesStyle;
use fractrack_results::stats::percentile;

/// One controller's values.
#[derive(Debug, Clone)]
pub(crate) struct DistributionSample {
    /// the controller's label
    pub label: String,
    /// its style
    pub style: SeriesStyle,
    /// its finite values of `ok` runs, ascending
    pub sorted: Vec<f64>,
    /// all of its runs (with those that have no value)
    pub runs: usize,
}

/// Which figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum DistributionKind {
    /// box plot
    Box,
    /// empirical distribution function
    Ecdf,
}

impl DistributionKind {
    /// The file-name suffix.
    pub(crate) fn suffix(self) -> &'static str {
        match self {
            Self::Box => "box",
            Self::Ecdf => "ecdf",
        }
    }
}

/// A distribution figure to draw.
#[derive(Debug, Clone)]
pub(crate) struct DistributionFigure {
    /// file stem
    pub stem: String,
    /// title
    pub title: String,
    /// the metric's axis description, e.g. `IAE [m·s]`
    pub axis: String,
    /// box or ECDF
    pub kind: DistributionKind,
    /// one per controller
    pub samples: Vec<DistributionSample>,
}

const WIDTH: u32 = 900;
const HEIGHT: u32 = 420;
const MAX_STEPS: usize = 2000;

fn value_range(samples: &[DistributionSample]) -> (f64, f64) {
    let lo = samples
        .iter()
        .filter_map(|s| s.sorted.first())
        .copied()
        .fold(f64::INFINITY, f64::min);
    let hi = samples
        .iter()
        .filter_map(|s| s.sorted.last())
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.05 * span
    } else {
        0.5_f64.max(0.1 * lo.abs())
    };
    (lo - pad, hi + pad)
}

fn tick(v: &f64) -> String {
    crate::fuzzy_plot::fmt_num(*v)
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, fig: &DistributionFigure) -> Drawn {
    let s = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(s)?;
    let body = root.titled(&fig.title, text_style(18)).map_err(s)?;
    let k = fig.samples.len().max(1);
    let (vlo, vhi) = value_range(&fig.samples);
    match fig.kind {
        DistributionKind::Box => {
            let mut chart = ChartBuilder::on(&body)
                .margin(12)
                .x_label_area_size(58)
                .y_label_area_size(80)
                .build_cartesian_2d(-0.5..(k as f64 - 0.5), vlo..vhi)
                .map_err(s)?;
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(0)
                .max_light_lines(1)
                .label_style(text_style(13))
                .axis_desc_style(text_style(14))
                .light_line_style(RGBColor(242, 242, 242))
                .bold_line_style(RGBColor(215, 215, 215))
                .y_label_formatter(&tick)
                .y_desc(fig.axis.as_str())
                .draw()
                .map_err(s)?;
            for (i, smp) in fig.samples.iter().enumerate() {
                let x = i as f64;
                let c = smp.style.color;
                let q = |p: f64| percentile::linear(&smp.sorted, p);
                let (Some(q1), Some(q3), Some(med), Some(p05), Some(p95)) =
                    (q(0.25), q(0.75), q(0.5), q(0.05), q(0.95))
                else {
                    continue;
                };
                let line = |a: (f64, f64), b: (f64, f64), w: u32| {
                    PathElement::new(vec![a, b], c.stroke_width(w))
                };
                chart
                    .draw_series([Rectangle::new(
                        [(x - 0.3, q1), (x + 0.3, q3)],
                        c.mix(0.15).filled(),
                    )])
                    .map_err(s)?;
                chart
                    .draw_series([Rectangle::new(
                        [(x - 0.3, q1), (x + 0.3, q3)],
                        c.stroke_width(2),
                    )])
                    .map_err(s)?;
                chart
                    .draw_series([
                        line((x - 0.3, med), (x + 0.3, med), 4),
                        line((x, q3), (x, p95), 2),
                        line((x, q1), (x, p05), 2),
                        line((x - 0.15, p95), (x + 0.15, p95), 2),
                        line((x - 0.15, p05), (x + 0.15, p05), 2),
                    ])
                    .map_err(s)?;
                chart
                    .draw_series(
                        smp.sorted
                            .iter()
                            .filter(|v| **v > p95 || **v < p05)
                            .map(|v| Circle::new((x, *v), 3, c.filled())),
                    )
                    .map_err(s)?;
                let mean = smp.sorted.iter().sum::<f64>() / smp.sorted.len() as f64;
                chart
                    .draw_series([Cross::new((x, mean), 5, BLACK.stroke_width(2))])
                    .map_err(s)?;
            }
            // the labels under the boxes
            for (i, smp) in fig.samples.iter().enumerate() {
                let (px, py) = chart.backend_coord(&(i as f64, vlo));
                let failed = smp.runs - smp.sorted.len();
                let lines = [
                    smp.label.clone(),
                    if failed > 0 {
                        format!("n = {}, {failed} without value", smp.sorted.len())
                    } else {
                        format!("n = {}", smp.sorted.len())
                    },
                ];
                for (j, t) in lines.iter().enumerate() {
                    let w = 7 * t.chars().count() as i32;
                    root.draw(&Text::new(
                        t.clone(),
                        (px - w / 2, py + 8 + 18 * j as i32),
                        text_style(if j == 0 { 14 } else { 12 }),
                    ))
                    .map_err(s)?;
                }
            }
        }
        DistributionKind::Ecdf => {
            let (plots, legend) = body.split_horizontally(WIDTH - 200);
            let mut chart = ChartBuilder::on(&plots)
                .margin(12)
                .x_label_area_size(42)
                .y_label_area_size(60)
                .build_cartesian_2d(vlo..vhi, 0.0..1.02)
                .map_err(s)?;
            chart
                .configure_mesh()
                .max_light_lines(1)
                .label_style(text_style(13))
                .axis_desc_style(text_style(14))
                .light_line_style(RGBColor(242, 242, 242))
                .bold_line_style(RGBColor(215, 215, 215))
                .x_label_formatter(&tick)
                .y_label_formatter(&|v: &f64| format!("{v:.1}"))
                .x_desc(fig.axis.as_str())
                .y_desc("share of runs ≤ x")
                .draw()
                .map_err(s)?;
            for (i, smp) in fig.samples.iter().enumerate() {
                let look = Look::of(smp.style, i as f64 / k as f64);
                let n = smp.runs.max(1) as f64;
                let mut pts = vec![(vlo, 0.0)];
                for j in stride_indices(smp.sorted.len(), MAX_STEPS) {
                    let v = smp.sorted[j];
                    pts.push((v, j as f64 / n));
                    pts.push((v, (j + 1) as f64 / n));
                }
                if let Some(last) = pts.last().copied() {
                    pts.push((vhi, last.1));
                }
                draw_line(&mut chart, &pts, look)?;
                draw_line_markers(&mut chart, &pts, look, None)?;
            }
            let entries: Vec<LegendEntry> = fig
                .samples
                .iter()
                .enumerate()
                .map(|(i, smp)| LegendEntry {
                    label: smp.label.clone(),
                    look: Look::of(smp.style, i as f64 / k as f64),
                })
                .collect();
            draw_legend(&legend, &entries, &[])?;
        }
    }
    root.present().map_err(s)?;
    Ok(())
}

/// Draws the figure as SVG and writes `dir/<stem>.svg` (and `.png` when `png`); returns
/// the SVG.
pub(crate) fn write_distribution(
    fig: &DistributionFigure,
    dir: &Path,
    png: bool,
) -> Result<String, ReportError> {
    ensure_font()?;
    std::fs::create_dir_all(dir).map_err(|e| ReportError::io(dir, e))?;
    let plot = |message: String| ReportError::Plot {
        figure: fig.stem.clone(),
        message,
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
        draw(&root, fig).map_err(plot)?;
    }
    fractrack_results::writer::write_file(&dir.join(format!("{}.svg", fig.stem)), svg.as_bytes())?;
    if png {
        write_png(
            &dir.join(format!("{}.png", fig.stem)),
            (WIDTH, HEIGHT),
            &fig.stem,
            |root| draw(root, fig),
        )?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::palette::series_style;

    #[test]
    fn both_kinds_draw_and_repeat_byte_for_byte() {
        let sample = |name: &str, i: usize, shift: f64| DistributionSample {
            label: name.to_owned(),
            style: series_style(name, i),
            sorted: (0..40).map(|k| shift + f64::from(k) * 0.01).collect(),
            runs: 42,
        };
        let dir = tempfile::tempdir().unwrap();
        for kind in [DistributionKind::Box, DistributionKind::Ecdf] {
            let fig = DistributionFigure {
                stem: format!("t-{}", kind.suffix()),
                title: "t".into(),
                axis: "IAE [m·s]".into(),
                kind,
                samples: vec![sample("pid", 0, 1.0), sample("fuzzy-fopidf", 3, 0.5)],
            };
            let a = write_distribution(&fig, dir.path(), true).unwrap();
            let b = write_distribution(&fig, dir.path(), false).unwrap();
            assert_eq!(a, b);
            assert!(a.contains("<text"), "no text");
            assert!(dir.path().join(format!("{}.png", fig.stem)).exists());
        }
    }
}
