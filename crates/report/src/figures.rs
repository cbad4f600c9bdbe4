//! The paper's figures (Figs. 6–20) per trajectory, as SVG and PNG, drawn with plotters and an
//! embedded DejaVu Sans font (no system font or library is used).
//!
//! Per trajectory up to five figures:
//!
//! - `<trajectory>-path`: the path in the plane, the reference dashed and every controller,
//!   with equal scaling of both axes (a circle looks round);
//! - `<trajectory>-x`: x(t) with the reference x_d(t), and below it e_X = x_d − x;
//! - `<trajectory>-y`: y(t) with y_d(t), and e_Y = y_d − y;
//! - `<trajectory>-torque`: the wheel torques τ_r(t) and τ_l(t), with ± an actuator's torque
//!   dashed if [`FigureOptions::torque_reference`] is set (not one of the paper's figures);
//! - `<trajectory>-gains`: K_P, K_I, K_D over time for the controllers that report scheduled
//!   gains (the fuzzy ones); omitted when no run of the trajectory has gains.
//!
//! Each controller has a fixed colour in every figure ([`controller_color`]). Long series are
//! decimated deterministically to at most [`FigureOptions::max_points`] points per line:
//! paths by a uniform index stride, time series by keeping the minimum and maximum of each of
//! equal index buckets (so peaks such as the L-shape's corner survive). Non-finite samples are
//! left out. The same input gives the same bytes.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::ReportError;
use crate::model::{Comparison, RunData, controller_label};
use fractrack_sim::signal as sig;
use fractrack_sim::writer;

/// The embedded font (DejaVu Sans 2.37, see `assets/fonts/LICENSE-DejaVu.txt`).
static FONT_BYTES: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
/// The family name the font is registered under; every text of a figure uses it.
const FONT: &str = "sans-serif";

/// Registers the embedded font with plotters once per process.
pub(crate) fn ensure_font() -> Result<(), ReportError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(ReportError::Font {
            name: "DejaVuSans.ttf",
        })
    }
}

/// Size and resolution of the figures.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureOptions {
    /// figure width, px (SVG user units and PNG pixels)
    pub width: u32,
    /// height of one panel, px (a figure with k panels is about k times as high)
    pub panel_height: u32,
    /// at most this many points per drawn line (≥ 16)
    pub max_points: usize,
    /// also write PNG files (SVG is always produced)
    pub png: bool,
    /// draw ±this torque, N·m, as dashed lines in the torque figure (an actuator's
    /// capability); [`crate::write_report_with`] fills it from the actuator reference
    pub torque_reference: Option<f64>,
}

impl Default for FigureOptions {
    fn default() -> Self {
        Self {
            width: 900,
            panel_height: 320,
            max_points: 2000,
            png: true,
            torque_reference: None,
        }
    }
}

impl FigureOptions {
    pub(crate) fn validate(&self) -> Result<(), ReportError> {
        if !(400..=8000).contains(&self.width) {
            return Err(ReportError::InvalidOption {
                option: "width",
                value: self.width.to_string(),
                reason: "must be 400 to 8000 px",
            });
        }
        if let Some(t) = self.torque_reference {
            if !(t.is_finite() && t > 0.0) {
                return Err(ReportError::InvalidOption {
                    option: "torque_reference",
                    value: t.to_string(),
                    reason: "must be a positive torque in N·m",
                });
            }
        }
        if !(120..=8000).contains(&self.panel_height) {
            return Err(ReportError::InvalidOption {
                option: "panel_height",
                value: self.panel_height.to_string(),
                reason: "must be 120 to 8000 px",
            });
        }
        if self.max_points < 16 {
            return Err(ReportError::InvalidOption {
                option: "max_points",
                value: self.max_points.to_string(),
                reason: "must be at least 16",
            });
        }
        Ok(())
    }
}

/// Which of a trajectory's figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum FigureKind {
    /// path in the plane
    Path,
    /// x(t) and e_X
    X,
    /// y(t) and e_Y
    Y,
    /// wheel torques τ_r(t), τ_l(t)
    Torque,
    /// scheduled gains of the fuzzy controllers
    Gains,
}

impl FigureKind {
    /// The file-name suffix: `path`, `x`, `y`, `gains`.
    pub fn suffix(self) -> &'static str {
        match self {
            Self::Path => "path",
            Self::X => "x",
            Self::Y => "y",
            Self::Torque => "torque",
            Self::Gains => "gains",
        }
    }
}

/// One figure drawn as SVG (the PNG, if any, is written to disk by [`write_figures`]).
#[derive(Debug, Clone, PartialEq)]
pub struct RenderedFigure {
    /// trajectory name
    pub trajectory: String,
    /// which figure
    pub kind: FigureKind,
    /// file stem, `<trajectory>-<kind>`
    pub stem: String,
    /// the figure's title
    pub title: String,
    /// the SVG document
    pub svg: String,
}

/// The files of one figure.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FigureFiles {
    /// trajectory name
    pub trajectory: String,
    /// which figure
    pub kind: FigureKind,
    /// the SVG file
    pub svg: PathBuf,
    /// the PNG file, if PNGs were asked for
    pub png: Option<PathBuf>,
}

/// The colour of the reference trajectory (drawn dashed).
pub const REFERENCE_COLOR: RGBColor = RGBColor(0, 0, 0);
/// The colour of the actuator torque lines (drawn dashed).
pub const LIMIT_COLOR: RGBColor = RGBColor(110, 110, 110);

/// The fixed colour of a controller: PID blue, FOPID orange, Fuzzy-PID green, Fuzzy-FOPIDF
/// red; other controllers get further colours by their position `index` among the
/// comparison's controllers.
pub fn controller_color(name: &str, index: usize) -> RGBColor {
    const EXTRA: [RGBColor; 6] = [
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
        RGBColor(188, 189, 34),
        RGBColor(23, 190, 207),
    ];
    match name {
        "pid" => RGBColor(31, 119, 180),
        "fopid" => RGBColor(255, 127, 14),
        "fuzzy-pid" => RGBColor(44, 160, 44),
        "fuzzy-fopidf" => RGBColor(214, 39, 40),
        _ => EXTRA[index % EXTRA.len()],
    }
}

/// The paper's figure numbers (path, x, y) for the five trajectories of scenarios.md.
pub fn paper_figures(trajectory: &str) -> Option<(u32, u32, u32)> {
    match trajectory {
        "line" => Some((6, 7, 8)),
        "l-shape" => Some((9, 10, 11)),
        "sinusoid" => Some((12, 13, 14)),
        "circle" => Some((15, 16, 17)),
        "lemniscate" => Some((18, 19, 20)),
        _ => None,
    }
}

// ---------------------------------------------------------------------------------------------
// Decimation

/// Indices `0, s, 2s, …, n−1` with a stride chosen so that at most `max` indices remain.
pub fn stride_indices(n: usize, max: usize) -> Vec<usize> {
    if n <= max || max < 2 {
        return (0..n).collect();
    }
    let stride = (n - 1).div_ceil(max - 1);
    let mut out: Vec<usize> = (0..n).step_by(stride).collect();
    if out.last() != Some(&(n - 1)) {
        out.push(n - 1);
    }
    out
}

/// Indices keeping the first and last sample and, in each of `(max − 2) / 2` equal index
/// buckets, the samples with the smallest and the largest finite value, in index order;
/// at most `max` indices.
pub fn minmax_indices(values: &[f64], max: usize) -> Vec<usize> {
    let n = values.len();
    if n <= max || max < 4 {
        return (0..n).collect();
    }
    let buckets = (max - 2) / 2;
    let mut out = Vec::with_capacity(max);
    out.push(0);
    let inner = n - 2;
    for b in 0..buckets {
        let start = 1 + b * inner / buckets;
        let end = 1 + (b + 1) * inner / buckets;
        let mut lo: Option<usize> = None;
        let mut hi: Option<usize> = None;
        for (i, v) in values.iter().enumerate().take(end).skip(start) {
            if !v.is_finite() {
                continue;
            }
            if lo.is_none_or(|j| *v < values[j]) {
                lo = Some(i);
            }
            if hi.is_none_or(|j| *v > values[j]) {
                hi = Some(i);
            }
        }
        match (lo, hi) {
            (Some(a), Some(b)) if a == b => out.push(a),
            (Some(a), Some(b)) => {
                out.push(a.min(b));
                out.push(a.max(b));
            }
            _ => {}
        }
    }
    out.push(n - 1);
    out
}

fn finite_points(pairs: impl Iterator<Item = (f64, f64)>) -> Vec<(f64, f64)> {
    pairs
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .collect()
}

/// A decimated path (x[i], y[i]).
fn path_points(x: &[f64], y: &[f64], max: usize) -> Vec<(f64, f64)> {
    let n = x.len().min(y.len());
    finite_points(stride_indices(n, max).into_iter().map(|i| (x[i], y[i])))
}

/// A decimated time series (t[i], v[i]).
fn time_points(t: &[f64], v: &[f64], max: usize) -> Vec<(f64, f64)> {
    let n = t.len().min(v.len());
    finite_points(
        minmax_indices(&v[..n], max)
            .into_iter()
            .map(|i| (t[i], v[i])),
    )
}

fn difference(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(p, q)| p - q).collect()
}

// ---------------------------------------------------------------------------------------------
// Figure description, independent of the backend

#[derive(Debug, Clone)]
struct Line {
    color: RGBColor,
    dashed: bool,
    points: Vec<(f64, f64)>,
}

#[derive(Debug, Clone)]
struct Panel {
    y_desc: String,
    lines: Vec<Line>,
}

#[derive(Debug, Clone)]
struct LegendEntry {
    label: String,
    color: RGBColor,
    dashed: bool,
}

#[derive(Debug, Clone)]
struct FigureSpec {
    trajectory: String,
    kind: FigureKind,
    title: String,
    x_desc: String,
    panels: Vec<Panel>,
    legend: Vec<LegendEntry>,
    equal_aspect: bool,
}

impl FigureSpec {
    fn stem(&self) -> String {
        format!("{}-{}", self.trajectory, self.kind.suffix())
    }
}

const LEGEND_WIDTH: u32 = 180;
const TITLE_HEIGHT: u32 = 34;
const MARGIN: u32 = 10;
const X_LABEL_AREA: u32 = 42;
const Y_LABEL_AREA: u32 = 70;

fn figure_size(spec: &FigureSpec, opts: &FigureOptions) -> (u32, u32) {
    let panels = spec.panels.len().max(1) as u32;
    let panel_h = if spec.equal_aspect {
        // the path figure is one square-ish panel
        (opts.width - LEGEND_WIDTH).max(opts.panel_height)
    } else {
        opts.panel_height
    };
    (opts.width, TITLE_HEIGHT + panels * panel_h)
}

/// The reference of a trajectory: from its run with the most samples (the first such run).
fn reference_run<'a>(runs: &[&'a RunData]) -> Option<&'a RunData> {
    let mut best: Option<&RunData> = None;
    for r in runs {
        if best.is_none_or(|b| r.series.values(&sig::T).len() > b.series.values(&sig::T).len()) {
            best = Some(r);
        }
    }
    best
}

fn figure_specs(c: &Comparison, trajectory: &str, opts: &FigureOptions) -> Vec<FigureSpec> {
    let controllers = c.controllers();
    let runs: Vec<&RunData> = c.runs_of(trajectory).collect();
    let Some(reference) = reference_run(&runs) else {
        return Vec::new();
    };
    let max = opts.max_points;
    let color_of = |name: &str| {
        let index = controllers.iter().position(|c| *c == name).unwrap_or(0);
        controller_color(name, index)
    };
    let fig_no = paper_figures(trajectory);
    let title = |what: &str, n: Option<u32>| match n {
        Some(n) => format!("{trajectory}: {what} (cf. paper Fig. {n})"),
        None => format!("{trajectory}: {what}"),
    };
    let ref_entry = LegendEntry {
        label: "reference".to_string(),
        color: REFERENCE_COLOR,
        dashed: true,
    };
    let run_entries: Vec<LegendEntry> = runs
        .iter()
        .map(|r| LegendEntry {
            label: match &r.incomplete {
                Some(_) => format!("{} (incomplete)", controller_label(&r.controller)),
                None => controller_label(&r.controller).to_string(),
            },
            color: color_of(&r.controller),
            dashed: false,
        })
        .collect();
    let mut legend = run_entries.clone();
    legend.push(ref_entry.clone());

    let rs = &reference.series;
    let mut specs = Vec::new();

    // Path in the plane.
    let mut lines: Vec<Line> = runs
        .iter()
        .map(|r| Line {
            color: color_of(&r.controller),
            dashed: false,
            points: path_points(r.series.values(&sig::X), r.series.values(&sig::Y), max),
        })
        .collect();
    lines.push(Line {
        color: REFERENCE_COLOR,
        dashed: true,
        points: path_points(rs.values(&sig::X_D), rs.values(&sig::Y_D), max),
    });
    specs.push(FigureSpec {
        trajectory: trajectory.to_string(),
        kind: FigureKind::Path,
        title: title("path in the plane", fig_no.map(|f| f.0)),
        x_desc: "x [m]".to_string(),
        panels: vec![Panel {
            y_desc: "y [m]".to_string(),
            lines,
        }],
        legend: legend.clone(),
        equal_aspect: true,
    });

    // x(t) and y(t) with their errors.
    for (kind, axis, fig) in [
        (FigureKind::X, "x", fig_no.map(|f| f.1)),
        (FigureKind::Y, "y", fig_no.map(|f| f.2)),
    ] {
        let pick = |r: &RunData| -> (Vec<f64>, Vec<f64>) {
            let s = &r.series;
            if axis == "x" {
                (s.values(&sig::X).to_vec(), s.values(&sig::X_D).to_vec())
            } else {
                (s.values(&sig::Y).to_vec(), s.values(&sig::Y_D).to_vec())
            }
        };
        let mut pos_lines: Vec<Line> = Vec::new();
        let mut err_lines: Vec<Line> = Vec::new();
        for r in &runs {
            let (pos, des) = pick(r);
            let color = color_of(&r.controller);
            pos_lines.push(Line {
                color,
                dashed: false,
                points: time_points(r.series.values(&sig::T), &pos, max),
            });
            err_lines.push(Line {
                color,
                dashed: false,
                points: time_points(r.series.values(&sig::T), &difference(&des, &pos), max),
            });
        }
        let (_, des) = pick(reference);
        pos_lines.push(Line {
            color: REFERENCE_COLOR,
            dashed: true,
            points: time_points(rs.values(&sig::T), &des, max),
        });
        let upper = axis.to_uppercase();
        specs.push(FigureSpec {
            trajectory: trajectory.to_string(),
            kind,
            title: title(&format!("{axis}(t) and its error e_{upper}"), fig),
            x_desc: "t [s]".to_string(),
            panels: vec![
                Panel {
                    y_desc: format!("{axis} [m]"),
                    lines: pos_lines,
                },
                Panel {
                    y_desc: format!("e_{upper} = {axis}_d − {axis} [m]"),
                    lines: err_lines,
                },
            ],
            legend: legend.clone(),
            equal_aspect: false,
        });
    }

    // Wheel torques.
    let t_span = runs
        .iter()
        .flat_map(|r| {
            let t = r.series.values(&sig::T);
            t.first().into_iter().chain(t.last())
        })
        .filter(|t| t.is_finite())
        .fold(None, |acc: Option<(f64, f64)>, t| {
            Some(acc.map_or((*t, *t), |(lo, hi)| (lo.min(*t), hi.max(*t))))
        })
        .unwrap_or((0.0, 1.0));
    let mut torque_panels = Vec::new();
    for (name, right) in [("τ_r [N·m]", true), ("τ_l [N·m]", false)] {
        let mut lines: Vec<Line> = runs
            .iter()
            .map(|r| Line {
                color: color_of(&r.controller),
                dashed: false,
                points: time_points(
                    r.series.values(&sig::T),
                    r.series
                        .values(if right { &sig::TAU_R } else { &sig::TAU_L }),
                    max,
                ),
            })
            .collect();
        if let Some(limit) = opts.torque_reference {
            for sign in [1.0, -1.0] {
                lines.push(Line {
                    color: LIMIT_COLOR,
                    dashed: true,
                    points: vec![(t_span.0, sign * limit), (t_span.1, sign * limit)],
                });
            }
        }
        torque_panels.push(Panel {
            y_desc: name.to_string(),
            lines,
        });
    }
    let mut torque_legend = run_entries.clone();
    if let Some(limit) = opts.torque_reference {
        torque_legend.push(LegendEntry {
            label: format!("±{} N·m drive", crate::table::format_value(limit)),
            color: LIMIT_COLOR,
            dashed: true,
        });
    }
    specs.push(FigureSpec {
        trajectory: trajectory.to_string(),
        kind: FigureKind::Torque,
        title: title("wheel torques", None),
        x_desc: "t [s]".to_string(),
        panels: torque_panels,
        legend: torque_legend,
        equal_aspect: false,
    });

    // Scheduled gains.
    let fuzzy: Vec<&RunData> = runs
        .iter()
        .copied()
        .filter(|r| r.series.has(&sig::K_P))
        .collect();
    if !fuzzy.is_empty() {
        let mut panels = Vec::new();
        for (name, gain) in [("K_P", sig::K_P), ("K_I", sig::K_I), ("K_D", sig::K_D)] {
            let lines = fuzzy
                .iter()
                .filter_map(|r| {
                    let v = r.series.get(&gain)?;
                    Some(Line {
                        color: color_of(&r.controller),
                        dashed: false,
                        points: time_points(r.series.values(&sig::T), v, max),
                    })
                })
                .collect();
            panels.push(Panel {
                y_desc: name.to_string(),
                lines,
            });
        }
        let legend = fuzzy
            .iter()
            .map(|r| LegendEntry {
                label: controller_label(&r.controller).to_string(),
                color: color_of(&r.controller),
                dashed: false,
            })
            .collect();
        specs.push(FigureSpec {
            trajectory: trajectory.to_string(),
            kind: FigureKind::Gains,
            title: title("gains scheduled by the fuzzy system", None),
            x_desc: "t [s]".to_string(),
            panels,
            legend,
            equal_aspect: false,
        });
    }
    specs
}

// ---------------------------------------------------------------------------------------------
// Drawing, generic over the backend

fn bounds<'a>(
    lines: impl Iterator<Item = &'a Line>,
    pick: impl Fn(&(f64, f64)) -> f64,
) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for l in lines {
        for p in &l.points {
            let v = pick(p);
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo <= 1e-12 * (1.0 + lo.abs().max(hi.abs())) {
        let pad = 0.5_f64.max(lo.abs() * 0.1);
        return (lo - pad, hi + pad);
    }
    (lo, hi)
}

fn padded((lo, hi): (f64, f64), frac: f64) -> (f64, f64) {
    let pad = (hi - lo) * frac;
    (lo - pad, hi + pad)
}

/// Widens the smaller span so that one metre is the same number of pixels on both axes.
pub(crate) fn equal_aspect(
    x: (f64, f64),
    y: (f64, f64),
    width_px: u32,
    height_px: u32,
) -> ((f64, f64), (f64, f64)) {
    let w = f64::from(width_px.max(1));
    let h = f64::from(height_px.max(1));
    let scale = ((x.1 - x.0) / w).max((y.1 - y.0) / h);
    let cx = 0.5 * (x.0 + x.1);
    let cy = 0.5 * (y.0 + y.1);
    (
        (cx - 0.5 * scale * w, cx + 0.5 * scale * w),
        (cy - 0.5 * scale * h, cy + 0.5 * scale * h),
    )
}

/// Tick labels with as many decimals as a tenth of the axis span needs, and no `-0`.
fn tick_formatter((lo, hi): (f64, f64)) -> impl Fn(&f64) -> String {
    let step = ((hi - lo) / 10.0).abs();
    let decimals = if step > 0.0 && step.is_finite() {
        (-step.log10().floor()).clamp(0.0, 12.0) as usize
    } else {
        2
    };
    move |v: &f64| {
        let text = format!("{v:.decimals$}");
        if text.starts_with('-') && text[1..].chars().all(|c| c == '0' || c == '.') {
            text[1..].to_string()
        } else {
            text
        }
    }
}

type Drawn = Result<(), String>;

fn text_style(size: u32) -> TextStyle<'static> {
    (FONT, size).into_font().color(&BLACK)
}

fn draw_figure<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, spec: &FigureSpec) -> Drawn {
    let s = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(s)?;
    let body = root.titled(&spec.title, text_style(18)).map_err(s)?;
    let (w, _) = body.dim_in_pixel();
    let (plots, legend) = body.split_horizontally(w.saturating_sub(LEGEND_WIDTH));
    draw_legend(&legend, &spec.legend)?;
    let n = spec.panels.len().max(1);
    let areas = plots.split_evenly((n, 1));
    let x_range = if spec.equal_aspect {
        None
    } else {
        Some(bounds(
            spec.panels.iter().flat_map(|p| p.lines.iter()),
            |p| p.0,
        ))
    };
    for (i, (panel, area)) in spec.panels.iter().zip(areas.iter()).enumerate() {
        let last = i + 1 == n;
        let (xr, yr) = if spec.equal_aspect {
            let x = padded(bounds(panel.lines.iter(), |p| p.0), 0.05);
            let y = padded(bounds(panel.lines.iter(), |p| p.1), 0.05);
            // measure the plotting area exactly: building a chart draws nothing
            let probe = ChartBuilder::on(area)
                .margin(MARGIN)
                .x_label_area_size(X_LABEL_AREA)
                .y_label_area_size(Y_LABEL_AREA)
                .build_cartesian_2d(0.0..1.0, 0.0..1.0)
                .map_err(s)?;
            let (pw, ph) = probe.plotting_area().dim_in_pixel();
            equal_aspect(x, y, pw, ph)
        } else {
            let x = x_range.unwrap_or((0.0, 1.0));
            (x, padded(bounds(panel.lines.iter(), |p| p.1), 0.05))
        };
        let mut chart = ChartBuilder::on(area)
            .margin(MARGIN)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
            .map_err(s)?;
        let x_fmt = tick_formatter(xr);
        let y_fmt = tick_formatter(yr);
        let mut mesh = chart.configure_mesh();
        mesh.label_style(text_style(13))
            .axis_desc_style(text_style(14))
            .max_light_lines(1)
            .light_line_style(RGBColor(242, 242, 242))
            .bold_line_style(RGBColor(215, 215, 215))
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .y_desc(panel.y_desc.as_str());
        if last || spec.equal_aspect {
            mesh.x_desc(spec.x_desc.as_str());
        }
        mesh.draw().map_err(s)?;
        for line in &panel.lines {
            if line.points.len() < 2 {
                continue;
            }
            let style = line.color.stroke_width(2);
            if line.dashed {
                chart
                    .draw_series(DashedLineSeries::new(
                        line.points.iter().copied(),
                        8,
                        5,
                        style,
                    ))
                    .map_err(s)?;
            } else {
                chart
                    .draw_series(LineSeries::new(line.points.iter().copied(), style))
                    .map_err(s)?;
            }
        }
    }
    root.present().map_err(s)?;
    Ok(())
}

fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
) -> Drawn {
    let s = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    for (i, e) in entries.iter().enumerate() {
        let y = 24 + 24 * i as i32;
        let style = e.color.stroke_width(3);
        if e.dashed {
            area.draw(&PathElement::new(vec![(8, y), (18, y)], style))
                .map_err(s)?;
            area.draw(&PathElement::new(vec![(24, y), (34, y)], style))
                .map_err(s)?;
        } else {
            area.draw(&PathElement::new(vec![(8, y), (34, y)], style))
                .map_err(s)?;
        }
        area.draw(&Text::new(e.label.clone(), (42, y - 8), text_style(14)))
            .map_err(s)?;
    }
    Ok(())
}

fn render_svg(spec: &FigureSpec, opts: &FigureOptions) -> Result<String, ReportError> {
    let size = figure_size(spec, opts);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw_figure(&root, spec).map_err(|message| ReportError::Plot {
            figure: spec.stem(),
            message,
        })?;
    }
    Ok(svg)
}

fn render_png(spec: &FigureSpec, opts: &FigureOptions, path: &Path) -> Result<(), ReportError> {
    let (w, h) = figure_size(spec, opts);
    let plot_err = |message: String| ReportError::Plot {
        figure: spec.stem(),
        message,
    };
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        draw_figure(&root, spec).map_err(plot_err)?;
        root.present().map_err(|e| plot_err(e.to_string()))?;
    }
    let mut png = Vec::new();
    image::ImageEncoder::write_image(
        image::codecs::png::PngEncoder::new(&mut png),
        &rgb,
        w,
        h,
        image::ColorType::Rgb8,
    )
    .map_err(|e| plot_err(e.to_string()))?;
    writer::write_file(path, &png)?;
    Ok(())
}

/// Draws every figure of every trajectory as SVG, in trajectory order (path, x, y, torque,
/// gains).
///
/// # Example
/// ```
/// # use fractrack_report::*;
/// use fractrack_sim::signal::{T, TAU_L, TAU_R, X, X_D, Y, Y_D};
/// let t: Vec<f64> = (0..50).map(|k| k as f64 * 0.1).collect();
/// let series = Series::default()
///     .with(X_D, t.iter().map(|t| 0.3 * t).collect())
///     .with(Y_D, t.iter().map(|t| 0.3 * t).collect())
///     .with(X, t.iter().map(|t| 0.29 * t).collect())
///     .with(Y, t.iter().map(|t| 0.31 * t).collect())
///     .with(TAU_R, vec![0.1; 50])
///     .with(TAU_L, vec![0.1; 50])
///     .with(T, t);
/// let c = Comparison {
///     setup: Setup::new("demo"),
///     runs: vec![RunData { trajectory: "line".into(), controller: "pid".into(), series,
///                          metrics: Metrics::UNAVAILABLE, incomplete: None }],
/// };
/// let figs = render_svg_figures(&c, &FigureOptions::default()).unwrap();
/// assert_eq!(figs.len(), 4); // no gains figure without scheduled gains
/// assert!(figs[0].svg.contains("<text"));
/// ```
pub fn render_svg_figures(
    c: &Comparison,
    opts: &FigureOptions,
) -> Result<Vec<RenderedFigure>, ReportError> {
    c.validate()?;
    opts.validate()?;
    ensure_font()?;
    let mut out = Vec::new();
    for traj in c.trajectories() {
        for spec in figure_specs(c, traj, opts) {
            out.push(RenderedFigure {
                trajectory: spec.trajectory.clone(),
                kind: spec.kind,
                stem: spec.stem(),
                title: spec.title.clone(),
                svg: render_svg(&spec, opts)?,
            });
        }
    }
    Ok(out)
}

/// Draws every figure and writes `<dir>/<stem>.svg` and (if [`FigureOptions::png`])
/// `<dir>/<stem>.png`, each atomically; creates `dir`. Returns the SVGs (for inlining) and
/// the files.
pub fn write_figures(
    c: &Comparison,
    dir: &Path,
    opts: &FigureOptions,
) -> Result<(Vec<RenderedFigure>, Vec<FigureFiles>), ReportError> {
    c.validate()?;
    opts.validate()?;
    ensure_font()?;
    fs::create_dir_all(dir).map_err(|e| ReportError::io(dir, e))?;
    let mut rendered = Vec::new();
    let mut files = Vec::new();
    for traj in c.trajectories() {
        for spec in figure_specs(c, traj, opts) {
            let stem = spec.stem();
            let svg = render_svg(&spec, opts)?;
            let svg_path = dir.join(format!("{stem}.svg"));
            writer::write_file(&svg_path, svg.as_bytes())?;
            let png_path = if opts.png {
                let p = dir.join(format!("{stem}.png"));
                render_png(&spec, opts, &p)?;
                Some(p)
            } else {
                None
            };
            files.push(FigureFiles {
                trajectory: spec.trajectory.clone(),
                kind: spec.kind,
                svg: svg_path,
                png: png_path,
            });
            rendered.push(RenderedFigure {
                trajectory: spec.trajectory.clone(),
                kind: spec.kind,
                stem,
                title: spec.title.clone(),
                svg,
            });
        }
    }
    Ok((rendered, files))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stride_keeps_ends_and_bound() {
        for n in [0usize, 1, 2, 10, 2000, 2001, 12567, 20001] {
            let idx = stride_indices(n, 2000);
            assert!(idx.len() <= 2000, "n={n} len={}", idx.len());
            if n > 0 {
                assert_eq!(idx[0], 0);
                assert_eq!(*idx.last().unwrap(), n - 1);
            }
            assert!(idx.windows(2).all(|w| w[0] < w[1]));
        }
    }

    #[test]
    fn minmax_keeps_peaks_and_bound() {
        let n = 20001;
        let mut v: Vec<f64> = (0..n).map(|k| (k as f64 * 1e-3).sin()).collect();
        v[12345] = 50.0; // a one-sample spike
        v[777] = f64::NAN;
        let idx = minmax_indices(&v, 2000);
        assert!(idx.len() <= 2000, "{}", idx.len());
        assert!(idx.contains(&12345));
        assert!(!idx.contains(&777));
        assert_eq!(idx[0], 0);
        assert_eq!(*idx.last().unwrap(), n - 1);
        assert!(idx.windows(2).all(|w| w[0] < w[1]));
        // deterministic
        assert_eq!(idx, minmax_indices(&v, 2000));
    }

    #[test]
    fn tick_labels_have_no_negative_zero() {
        let f = tick_formatter((-1.1, 1.1));
        assert_eq!(f(&-0.0), "0.0");
        assert_eq!(f(&-0.04), "0.0");
        assert_eq!(f(&-0.4), "-0.4");
        let g = tick_formatter((0.0, 0.016));
        assert_eq!(g(&0.004), "0.004");
        let h = tick_formatter((0.0, 50.0));
        assert_eq!(h(&25.0), "25");
    }

    #[test]
    fn equal_aspect_gives_equal_scale() {
        let ((x0, x1), (y0, y1)) = equal_aspect((-1.0, 1.0), (-3.0, 0.0), 600, 400);
        let sx = (x1 - x0) / 600.0;
        let sy = (y1 - y0) / 400.0;
        assert!((sx - sy).abs() < 1e-12);
        assert!(x0 <= -1.0 && x1 >= 1.0 && y0 <= -3.0 && y1 >= 0.0);
    }

    #[test]
    fn controller_colours_are_fixed() {
        assert_eq!(
            controller_color("fuzzy-fopidf", 3),
            controller_color("fuzzy-fopidf", 0)
        );
        assert_ne!(controller_color("pid", 0), controller_color("fopid", 1));
        assert_ne!(controller_color("a", 4), controller_color("b", 5));
    }
}
