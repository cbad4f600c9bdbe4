//! A figure before it is drawn: which picture, its stem, title and caption, and its plot —
//! the terms of a variable ([`VariablePlot`]) or a surface ([`SurfacePlot`]). The builders
//! (`membership`, `control_surface`) make them; `render` draws them.

use super::figure::FuzzyFigureKind;
use super::surface::Surface;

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
    /// the figure's name, from the system's and its variables' names
    pub(super) name: String,
    /// its file stem, derived from the name ([`super::specs`])
    pub(super) stem: String,
    pub(super) title: String,
    pub(super) caption: String,
    pub(super) spec: Spec,
}

/// One term drawn: its curve `(x, μ(x))`, or a stem.
#[derive(Debug, Clone)]
pub(super) struct Curve {
    pub(super) name: String,
    pub(super) points: Vec<(f64, f64)>,
    /// a Takagi–Sugeno constant drawn as a stem at this value
    pub(super) stem: Option<f64>,
}

/// The plot of a variable's terms.
#[derive(Debug, Clone)]
pub(super) struct VariablePlot {
    pub(super) x_desc: String,
    pub(super) range: (f64, f64),
    pub(super) curves: Vec<Curve>,
}

/// The plot of one surface.
#[derive(Debug, Clone)]
pub(super) struct SurfacePlot {
    pub(super) surface: Box<Surface>,
    pub(super) x_desc: String,
    pub(super) y_desc: String,
    pub(super) z_desc: String,
    pub(super) levels: Vec<f64>,
    pub(super) z_range: (f64, f64),
    /// binned operating points: (x, y, count), and the largest count
    pub(super) bins: Vec<(f64, f64, usize)>,
    pub(super) max_bin: usize,
}
