//! Pictures of a fuzzy inference system, as MATLAB's `plotmf` / `gensurf` and scikit-fuzzy's
//! `.view()` draw them: the terms of every variable, and the control surface of every output
//! over every pair of inputs, with the operating points of runs marked on it.
//!
//! # Membership functions
//!
//! One figure per variable (inputs first): every term's `μ(x)` over the variable's range
//! (universe), sampled at [`FuzzyPlotOptions::mf_samples`] points plus every term's own
//! breakpoints (so corners are exact), each term named at its peak. Takagi–Sugeno output
//! terms are not membership functions: a `Constant` is drawn as a stem at its value, `Linear`
//! and `Function` terms are listed in the caption.
//!
//! # Control surfaces
//!
//! For inputs `a < b` and every output `o`, the system is built once ([`Engine::build`]) and
//! evaluated on a `grid × grid` lattice of `(x_a, x_b)` spanning both ranges, every other input
//! held at the middle of its range (stated in the title), with the system's own operators
//! and defuzzifier (`reset` before each point, so `lock_previous` plays no part). The surface
//! is drawn as a heat map in bands between contour levels (a "nice" step, about
//! [`FuzzyPlotOptions::levels`] levels over the values reached), with the contour lines
//! (marching squares, linear interpolation) and a colour bar. Grid points where no rule fired
//! take the output's default (grey if NaN) and are counted in the caption.
//!
//! # Operating points
//!
//! [`OperatingPoints`] are `(x_a, x_b)` pairs visited during runs (e.g. the scheduler's
//! `(e_v, e_ω)` at every stored sample). They are binned on the surface's grid and drawn as
//! white discs whose area grows with the count; points beyond a range are drawn on its edge.
//! [`saturation`] counts the samples at or beyond the ends of the ranges — where the outer
//! shoulder terms are flat and the surface no longer changes — and the caption states those
//! fractions.

mod contour;
mod control_surface;
mod figure;
mod layout;
mod membership;
mod operating_points;
mod options;
mod render;
mod spec;
mod surface;

use std::path::Path;

use fractrack_fuzzy::Engine;
use rayon::prelude::*;

pub use contour::contour_lines;
pub(crate) use contour::nice_step;
pub use figure::{FuzzyFigure, FuzzyFigureFiles, FuzzyFigureKind};
pub(crate) use layout::fmt_num;
pub use operating_points::{OperatingPoints, Saturation, saturation};
pub use options::FuzzyPlotOptions;
pub use surface::{Surface, surfaces_over};

use crate::ReportError;
use control_surface::surface_specs;
use membership::variable_specs;
use operating_points::OperatingPoints as Overlay;
use render::{figure_of, render_png, render_svg};
use spec::FigSpec;

/// Draws every picture of `engine` as SVG: one figure per variable (inputs, then outputs),
/// then for every pair of inputs every output's surface; `overlay`'s points are marked on the
/// surfaces over its two inputs.
///
/// # Example
/// ```
/// use fractrack_fuzzy::*;
/// let tri = |n: &str, a, b, c| Term::new(n, TermKind::Triangle { a, b, c });
/// let mut e = Engine::new("demo");
/// for name in ["a", "b"] {
///     e.inputs.push(InputVariable::new(name, 0.0, 1.0)
///         .with_term(tri("lo", -1.0, 0.0, 1.0)).with_term(tri("hi", 0.0, 1.0, 2.0)));
/// }
/// e.outputs.push(OutputVariable::new("z", 0.0, 1.0)
///     .with_term(tri("lo", -1.0, 0.0, 1.0)).with_term(tri("hi", 0.0, 1.0, 2.0)));
/// e.rule_blocks.push(RuleBlock::mamdani(""));
/// e.add_rule(0, "if a is lo and b is lo then z is lo").unwrap();
/// e.add_rule(0, "if a is hi or b is hi then z is hi").unwrap();
/// let opts = fractrack_report::FuzzyPlotOptions { grid: 21, png: false, ..Default::default() };
/// let figs = fractrack_report::fuzzy_figures(&e, None, &opts).unwrap();
/// assert_eq!(figs.len(), 3 + 1); // a, b, z, and z over (a, b)
/// assert!(figs[3].svg.contains("<rect"));
/// ```
pub fn fuzzy_figures(
    engine: &Engine,
    overlay: Option<&OperatingPoints>,
    opts: &FuzzyPlotOptions,
) -> Result<Vec<FuzzyFigure>, ReportError> {
    let mut out = Vec::new();
    for f in specs(engine, overlay, opts)? {
        let svg = render_svg(&f, opts)?;
        out.push(figure_of(f, svg));
    }
    Ok(out)
}

/// Draws every picture as [`fuzzy_figures`] does and writes `<dir>/<stem>.svg` and (if
/// [`FuzzyPlotOptions::png`]) `<dir>/<stem>.png`, each atomically; creates `dir`.
pub fn write_fuzzy_figures(
    engine: &Engine,
    overlay: Option<&OperatingPoints>,
    dir: &Path,
    opts: &FuzzyPlotOptions,
) -> Result<(Vec<FuzzyFigure>, Vec<FuzzyFigureFiles>), ReportError> {
    let all = specs(engine, overlay, opts)?;
    std::fs::create_dir_all(dir).map_err(|e| ReportError::io(dir, e))?;
    // drawn in parallel, returned (and the first error reported) in order
    let drawn: Vec<Result<(FuzzyFigure, FuzzyFigureFiles), ReportError>> = all
        .into_par_iter()
        .map(|f| {
            let svg = render_svg(&f, opts)?;
            let svg_path = dir.join(format!("{}.svg", f.stem));
            fractrack_results::writer::write_file(&svg_path, svg.as_bytes())?;
            let png = if opts.png {
                let p = dir.join(format!("{}.png", f.stem));
                render_png(&f, opts, &p)?;
                Some(p)
            } else {
                None
            };
            let files = FuzzyFigureFiles {
                name: f.name.clone(),
                stem: f.stem.clone(),
                svg: svg_path,
                png,
            };
            Ok((figure_of(f, svg), files))
        })
        .collect();
    let mut figures = Vec::with_capacity(drawn.len());
    let mut files = Vec::with_capacity(drawn.len());
    for d in drawn {
        let (figure, file) = d?;
        figures.push(figure);
        files.push(file);
    }
    Ok((figures, files))
}

/// Every figure of `engine`, in order: the variables (inputs, then outputs), then the
/// surfaces; each with its file stem, derived from its name and unique among them.
fn specs(
    engine: &Engine,
    overlay: Option<&Overlay>,
    opts: &FuzzyPlotOptions,
) -> Result<Vec<FigSpec>, ReportError> {
    opts.validate()?;
    crate::figures::ensure_font()?;
    let mut out = variable_specs(engine, opts)?;
    out.extend(surface_specs(engine, overlay, opts)?);
    let names: Vec<&str> = out.iter().map(|f| f.name.as_str()).collect();
    let stems = fractrack_results::name::file_stems(&names, "fis");
    for (f, stem) in out.iter_mut().zip(stems) {
        f.stem = stem;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use fractrack_fuzzy::{InputVariable, OutputVariable, RuleBlock, Term, TermKind};

    fn system(name: &str, inputs: &[&str]) -> Engine {
        let tri = |n: &str, a, b, c| Term::new(n, TermKind::Triangle { a, b, c });
        let mut e = Engine::new(name);
        for v in inputs {
            e.inputs.push(
                InputVariable::new(*v, 0.0, 1.0)
                    .with_term(tri("lo", -1.0, 0.0, 1.0))
                    .with_term(tri("hi", 0.0, 1.0, 2.0)),
            );
        }
        e.outputs.push(
            OutputVariable::new("z", 0.0, 1.0)
                .with_term(tri("lo", -1.0, 0.0, 1.0))
                .with_term(tri("hi", 0.0, 1.0, 2.0)),
        );
        e.rule_blocks.push(RuleBlock::mamdani(""));
        e
    }

    #[test]
    fn figure_files_are_safe_bounded_and_unique() {
        let opts = FuzzyPlotOptions {
            grid: 5,
            png: false,
            ..Default::default()
        };
        let long = "s".repeat(300);
        for (sys, vars) in [
            ("sys", ["a.b", "a_b", "a?b"]),
            (long.as_str(), ["a", "b", "c"]),
            ("../up", ["a/b", "a\\b", "a_b"]),
        ] {
            let e = system(sys, &vars);
            let dir = tempfile::tempdir().unwrap();
            let (figs, files) = write_fuzzy_figures(&e, None, dir.path(), &opts).unwrap();
            let stems: std::collections::HashSet<&str> =
                files.iter().map(|f| f.stem.as_str()).collect();
            assert_eq!(stems.len(), figs.len(), "{stems:?}");
            for f in &files {
                assert!(f.stem.len() <= fractrack_results::name::MAX_NAME_BYTES);
                assert_eq!(f.svg.parent(), Some(dir.path()));
                assert!(f.svg.is_file(), "{}", f.svg.display());
            }
            // every figure has a file of its own
            assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), figs.len());
        }
        // ordinary names are the file names, as they were
        let e = system("scheduler", &["e_v", "e_w"]);
        let figs = fuzzy_figures(&e, None, &opts).unwrap();
        let stems: Vec<&str> = figs.iter().map(|f| f.stem.as_str()).collect();
        assert_eq!(
            stems,
            [
                "scheduler-mf-e_v",
                "scheduler-mf-e_w",
                "scheduler-mf-z",
                "scheduler-surface-z-e_v-e_w"
            ]
        );
    }
}
