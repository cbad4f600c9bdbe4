//! Drawing a described figure, generic over the backend: as an SVG string, or as a PNG file.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::control_surface::draw_surface;
use super::figure::FuzzyFigure;
use super::layout::{Drawn, plot_err};
use super::membership::draw_variable;
use super::options::FuzzyPlotOptions;
use super::spec::{FigSpec, Spec};
use crate::ReportError;
use crate::figures::text_style;

/// Draws a figure: white, its title, and its plot.
fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, f: &FigSpec) -> Drawn {
    root.fill(&WHITE).map_err(plot_err)?;
    let body = root.titled(&f.title, text_style(15)).map_err(plot_err)?;
    match &f.spec {
        Spec::Variable(v) => draw_variable(&body, v)?,
        Spec::Surface(p) => draw_surface(&body, p)?,
    }
    root.present().map_err(plot_err)?;
    Ok(())
}

/// The figure as an SVG document.
pub(super) fn render_svg(f: &FigSpec, opts: &FuzzyPlotOptions) -> Result<String, ReportError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (opts.width, opts.height)).into_drawing_area();
        draw(&root, f).map_err(|message| ReportError::Plot {
            figure: f.stem.clone(),
            message,
        })?;
    }
    Ok(svg)
}

/// The figure as a PNG file at `path` (written atomically).
pub(super) fn render_png(
    f: &FigSpec,
    opts: &FuzzyPlotOptions,
    path: &Path,
) -> Result<(), ReportError> {
    crate::figures::write_png(path, (opts.width, opts.height), &f.stem, |root| {
        draw(root, f)
    })
}

/// The public figure of a described one and its SVG.
pub(super) fn figure_of(f: FigSpec, svg: String) -> FuzzyFigure {
    FuzzyFigure {
        kind: f.kind,
        name: f.name,
        stem: f.stem,
        title: f.title,
        caption: f.caption,
        svg,
    }
}
