//! Drawing figures to SVG and PNG, and writing them.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use super::chart::Drawn;
use super::draw::draw_figure;
use super::font::ensure_font;
use super::raster::PngBackend;
use super::spec::{FigureSpec, figure_size};
use super::specs::figure_specs;
use super::{FigureKind, FigureOptions};
use crate::ReportError;
use crate::model::Comparison;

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

/// Draws into an RGB buffer of `(w, h)` (the bitmap backend, its text laid out by
/// `super::raster`), encodes it as PNG in memory and writes it through the
/// one atomic writer.
pub(crate) fn write_png(
    path: &Path,
    (w, h): (u32, u32),
    figure: &str,
    draw: impl FnOnce(&DrawingArea<PngBackend<'_>, Shift>) -> Drawn,
) -> Result<(), ReportError> {
    let plot_err = |message: String| ReportError::Plot {
        figure: figure.to_string(),
        message,
    };
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    {
        let root = PngBackend(BitMapBackend::with_buffer(&mut rgb, (w, h))).into_drawing_area();
        draw(&root).map_err(plot_err)?;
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
    fractrack_results::writer::write_file(path, &png)?;
    Ok(())
}

fn render_png(spec: &FigureSpec, opts: &FigureOptions, path: &Path) -> Result<(), ReportError> {
    write_png(path, figure_size(spec, opts), &spec.stem(), |root| {
        draw_figure(root, spec)
    })
}

/// Draws every figure of every trajectory as SVG, in trajectory order (path, x, y, torque,
/// gains).
///
/// # Example
/// ```
/// # use fractrack_report::*;
/// use fractrack_results::signal::{T, TAU_L, TAU_R, X, X_D, Y, Y_D};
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
/// assert_eq!(figs.len(), 5); // path, x, y, error, torque: no gains without scheduled gains
/// assert!(figs[0].svg.contains("<text"));
/// ```
pub fn render_svg_figures(
    c: &Comparison,
    opts: &FigureOptions,
) -> Result<Vec<RenderedFigure>, ReportError> {
    render_svg_figures_of(c, opts, &FigureKind::ALL)
}

/// Like [`render_svg_figures`], only the figures of the given kinds.
pub fn render_svg_figures_of(
    c: &Comparison,
    opts: &FigureOptions,
    kinds: &[FigureKind],
) -> Result<Vec<RenderedFigure>, ReportError> {
    c.validate()?;
    opts.validate()?;
    ensure_font()?;
    let mut out = Vec::new();
    for traj in c.trajectories() {
        for spec in figure_specs(c, traj, opts) {
            if !kinds.contains(&spec.kind) {
                continue;
            }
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
    write_figures_of(c, dir, opts, &FigureKind::ALL)
}

/// Like [`write_figures`], only the figures of the given kinds.
pub fn write_figures_of(
    c: &Comparison,
    dir: &Path,
    opts: &FigureOptions,
    kinds: &[FigureKind],
) -> Result<(Vec<RenderedFigure>, Vec<FigureFiles>), ReportError> {
    c.validate()?;
    opts.validate()?;
    ensure_font()?;
    std::fs::create_dir_all(dir).map_err(|e| ReportError::io(dir, e))?;
    let mut rendered = Vec::new();
    let mut files = Vec::new();
    for traj in c.trajectories() {
        for spec in figure_specs(c, traj, opts) {
            if !kinds.contains(&spec.kind) {
                continue;
            }
            let stem = spec.stem();
            let svg = render_svg(&spec, opts)?;
            let svg_path = dir.join(format!("{stem}.svg"));
            fractrack_results::writer::write_file(&svg_path, svg.as_bytes())?;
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
