//! A figure before it is drawn: which picture, its stem, title and caption, and its plot.

use fractrack_fuzzy::Engine;

use super::control_surface::{SurfacePlot, surface_specs};
use super::figure::FuzzyFigureKind;
use super::membership::{VariablePlot, variable_specs};
use super::operating_points::OperatingPoints;
use super::options::FuzzyPlotOptions;
use crate::ReportError;
use crate::figures::ensure_font;

/// What a figure plots.
#[derive(Debug, Clone)]
pub(super) enum Spec {
    /// the terms of a variable
    Variable(VariablePlot),
    /// an output over two inputs
    Surface(SurfacePlot),
}

/// One figure, described.
#[derive(Debug, Clone)]
pub(super) struct FigSpec {
    pub(super) kind: FuzzyFigureKind,
    pub(super) stem: String,
    pub(super) title: String,
    pub(super) caption: String,
    pub(super) spec: Spec,
}

/// Every figure of `engine`, in order: the variables (inputs, then outputs), then the surfaces.
pub(super) fn specs(
    engine: &Engine,
    overlay: Option<&OperatingPoints>,
    opts: &FuzzyPlotOptions,
) -> Result<Vec<FigSpec>, ReportError> {
    opts.validate()?;
    ensure_font()?;
    let mut out = variable_specs(engine, opts)?;
    out.extend(surface_specs(engine, overlay, opts)?);
    Ok(out)
}
