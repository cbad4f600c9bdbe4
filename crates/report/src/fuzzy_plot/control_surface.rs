//! Control-surface figures: an output over two inputs as a heat map in bands between contour
//! levels, with the contour lines, a colour bar and the operating points marked.

use std::fmt::Write as _;

use fractrack_fuzzy::Engine;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::contour::{
    LabelBox, LabelRequest, contour_levels, contour_lines, label_candidates, place_labels,
};
use super::figure::FuzzyFigureKind;
use super::layout::{Chart, Drawn, fmt_num, plot_err, system_name, with_unit};
use super::operating_points::{OperatingPoints, check_inputs, draw_marks, marks_on, pair_order};
use super::options::FuzzyPlotOptions;
use super::spec::{FigSpec, Spec, SurfacePlot};
use super::surface::{Surface, surfaces_over};
use crate::ReportError;
use crate::figures::text_style;
use crate::palette;

/// Width of the colour bar beside the plot, px.
const COLORBAR_WIDTH: u32 = 110;

/// For every pair of inputs `a < b`, every output's surface (over the overlay's axis order
/// where it names the pair, its points marked).
pub(super) fn surface_specs(
    engine: &Engine,
    overlay: Option<&OperatingPoints>,
    opts: &FuzzyPlotOptions,
) -> Result<Vec<FigSpec>, ReportError> {
    let sys = system_name(engine);
    let n = engine.inputs.len();
    if let Some(o) = overlay {
        check_inputs(engine, o)?;
    }
    let mut out = Vec::new();
    for a in 0..n {
        for b in a + 1..n {
            // the overlay's axis order, if it names this pair
            let (x, y, points) = pair_order(engine, overlay, a, b);
            for s in surfaces_over(engine, x, y, opts.grid)? {
                out.push(surface_spec(engine, sys, s, points, opts));
            }
        }
    }
    Ok(out)
}

/// The figure of one surface of system `sys` (its name, [`system_name`]).
fn surface_spec(
    engine: &Engine,
    sys: &str,
    s: Surface,
    points: Option<&OperatingPoints>,
    opts: &FuzzyPlotOptions,
) -> FigSpec {
    let (x, y) = (s.x_input, s.y_input);
    let xv = &engine.inputs[x];
    let yv = &engine.inputs[y];
    let ov = &engine.outputs[s.output];
    let z_range = z_range(&s, (ov.min, ov.max));
    let levels = contour_levels(z_range.0, z_range.1, opts.levels);
    let held_text = held_text(engine, &s);
    let title = format!(
        "{}: {} over {} and {}{held_text}",
        engine.name, ov.name, xv.name, yv.name
    );
    let x_unit = opts.unit_of(&xv.name, &xv.description);
    let y_unit = opts.unit_of(&yv.name, &yv.description);
    let z_unit = opts.unit_of(&ov.name, &ov.description);
    let mut caption = caption(engine, &s, &held_text, z_range, &levels, opts.grid);
    let (bins, max_bin) = match points {
        Some(o) => {
            let marks = marks_on(engine, o, &s);
            caption.push_str(&marks.caption);
            (marks.bins, marks.max_bin)
        }
        None => (Vec::new(), 0),
    };
    FigSpec {
        kind: FuzzyFigureKind::Surface {
            x,
            y,
            output: s.output,
        },
        name: format!("{sys}-surface-{}-{}-{}", ov.name, xv.name, yv.name),
        stem: String::new(),
        title,
        caption,
        spec: Spec::Surface(SurfacePlot {
            surface: Box::new(s),
            x_desc: with_unit(&xv.name, &x_unit),
            y_desc: with_unit(&yv.name, &y_unit),
            z_desc: with_unit(&ov.name, &z_unit),
            levels,
            z_range,
            bins,
            max_bin,
        }),
    }
}

/// The range of the surface's finite values (widened by ±0.5 if flat), else `fallback` (the
/// output's range).
fn z_range(s: &Surface, fallback: (f64, f64)) -> (f64, f64) {
    let finite = s.z.iter().copied().filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
        (l.min(v), h.max(v))
    });
    if lo.is_finite() && hi > lo {
        (lo, hi)
    } else if lo.is_finite() {
        (lo - 0.5, hi + 0.5)
    } else {
        fallback
    }
}

/// `, a = 1, b = 2 held at mid-range` for the other inputs (empty if none).
fn held_text(engine: &Engine, s: &Surface) -> String {
    if s.held.is_empty() {
        String::new()
    } else {
        format!(
            ", {} held at mid-range",
            s.held
                .iter()
                .map(|(i, v)| format!("{} = {}", engine.inputs[*i].name, fmt_num(*v)))
                .collect::<Vec<_>>()
                .join(", ")
        )
    }
}

/// What the surface shows in numbers: ranges, held inputs, defuzzifier, grid, values, contour
/// step, and the grid points where no rule fired.
fn caption(
    engine: &Engine,
    s: &Surface,
    held_text: &str,
    z_range: (f64, f64),
    levels: &[f64],
    grid: usize,
) -> String {
    let xv = &engine.inputs[s.x_input];
    let yv = &engine.inputs[s.y_input];
    let ov = &engine.outputs[s.output];
    let mut caption = format!(
        "The control surface of {} over {} ∈ [{}, {}] and {} ∈ [{}, {}]{held_text}: \
         the system evaluated with its own operators and its {} defuzzifier on a \
         {g}×{g} grid; {} from {} to {} on the grid, contours every {}.",
        ov.name,
        xv.name,
        fmt_num(xv.min),
        fmt_num(xv.max),
        yv.name,
        fmt_num(yv.min),
        fmt_num(yv.max),
        ov.defuzzifier.fuzzylite_name(),
        ov.name,
        fmt_num(z_range.0),
        fmt_num(z_range.1),
        levels
            .windows(2)
            .next()
            .map_or("n/a".to_string(), |w| fmt_num(w[1] - w[0])),
        g = grid,
    );
    if s.fell_back > 0 {
        let _ = write!(
            caption,
            " At {} of {} grid points no rule fired and the output took its default ({}).",
            s.fell_back,
            s.z.len(),
            fmt_num(ov.default_value)
        );
    }
    caption
}

/// The colour bands between contour levels.
struct Bands<'a> {
    levels: &'a [f64],
    /// the bands' edges: the range's ends with the levels between
    edges: Vec<f64>,
    z_range: (f64, f64),
}

impl<'a> Bands<'a> {
    fn new(levels: &'a [f64], z_range: (f64, f64)) -> Self {
        let edges: Vec<f64> = std::iter::once(z_range.0)
            .chain(levels.iter().copied())
            .chain(std::iter::once(z_range.1))
            .collect();
        Self {
            levels,
            edges,
            z_range,
        }
    }

    /// The band of a value (`None` for NaN).
    fn of(&self, v: f64) -> Option<usize> {
        v.is_finite()
            .then(|| self.levels.iter().filter(|l| v >= **l).count())
    }

    /// A band's colour, from the middle of the band (grey for `None`).
    fn color(&self, b: Option<usize>) -> RGBColor {
        let z_range = self.z_range;
        match b {
            Some(b) => {
                let mid = 0.5 * (self.edges[b] + self.edges[b + 1]);
                palette::sequential((mid - z_range.0) / (z_range.1 - z_range.0))
            }
            None => palette::sequential(f64::NAN),
        }
    }
}

/// Draws a surface on `body`: the bands, the axes, the contour lines with their levels, the
/// operating points, and the colour bar at the right.
pub(super) fn draw_surface<DB: DrawingBackend>(
    body: &DrawingArea<DB, Shift>,
    p: &SurfacePlot,
) -> Drawn {
    let surface = &p.surface;
    let (w, _) = body.dim_in_pixel();
    let (plot, bar) = body.split_horizontally(w.saturating_sub(COLORBAR_WIDTH));
    let xs = &surface.xs;
    let ys = &surface.ys;
    let nx = xs.len();
    let (x0, x1) = (xs[0], xs[nx - 1]);
    let (y0, y1) = (ys[0], ys[ys.len() - 1]);
    let mut chart = ChartBuilder::on(&plot)
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(plot_err)?;
    let bands = Bands::new(&p.levels, p.z_range);
    chart
        .draw_series(band_rects(surface, &bands))
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .label_style(text_style(13))
        .axis_desc_style(text_style(14))
        .x_desc(p.x_desc.as_str())
        .y_desc(p.y_desc.as_str())
        .draw()
        .map_err(plot_err)?;
    draw_contours(&mut chart, surface, &p.levels)?;
    if p.max_bin > 0 {
        draw_marks(&mut chart, nx, &p.bins, p.max_bin)?;
    }
    draw_colour_bar(&bar, &bands, &p.z_desc)
}

/// The cell of grid point `i` along `v`: halfway to its neighbours, the grid's ends at the
/// ends.
fn half(v: &[f64], i: usize) -> (f64, f64) {
    let lo = if i == 0 {
        v[0]
    } else {
        0.5 * (v[i - 1] + v[i])
    };
    let hi = if i + 1 == v.len() {
        v[i]
    } else {
        0.5 * (v[i] + v[i + 1])
    };
    (lo, hi)
}

/// The heat map: one rectangle per run of cells of one band along a row.
fn band_rects(surface: &Surface, bands: &Bands<'_>) -> Vec<Rectangle<(f64, f64)>> {
    let xs = &surface.xs;
    let ys = &surface.ys;
    let nx = xs.len();
    let mut rects = Vec::new();
    for j in 0..ys.len() {
        let (ylo, yhi) = half(ys, j);
        let mut i = 0;
        while i < nx {
            let b = bands.of(surface.z[j * nx + i]);
            let mut k = i + 1;
            while k < nx && bands.of(surface.z[j * nx + k]) == b {
                k += 1;
            }
            let (xlo, _) = half(xs, i);
            let (_, xhi) = half(xs, k - 1);
            rects.push(Rectangle::new(
                [(xlo, ylo), (xhi, yhi)],
                bands.color(b).filled(),
            ));
            i = k;
        }
    }
    rects
}

/// The contour lines at every level, then a long line's level on it: at its middle, else
/// further along it where the label overlaps no other label ([`place_labels`]); a label with
/// no free spot is left out.
fn draw_contours<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    surface: &Surface,
    levels: &[f64],
) -> Drawn {
    // (the line's candidate points in data coordinates, the level)
    let mut wanted: Vec<(Vec<(f64, f64)>, f64)> = Vec::new();
    for level in levels {
        for line in contour_lines(&surface.xs, &surface.ys, &surface.z, *level) {
            if line.len() < 2 {
                continue;
            }
            chart
                .draw_series(LineSeries::new(
                    line.iter().copied(),
                    RGBColor(20, 20, 20).stroke_width(1),
                ))
                .map_err(plot_err)?;
            if line.len() >= 12 {
                let at = label_candidates(line.len())
                    .into_iter()
                    .map(|i| line[i])
                    .collect();
                wanted.push((at, *level));
            }
        }
    }
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let area = LabelBox {
        x0: xr.start,
        y0: yr.start,
        x1: xr.end,
        y1: yr.end,
    };
    let boxes: Vec<LabelRequest> = wanted
        .iter()
        .map(|(at, level)| {
            let px = at.iter().map(|p| chart.backend_coord(p)).collect();
            let (w, h) = level_label_box(&fmt_num(*level));
            (px, (w + 2 * LABEL_CLEARANCE, h + 2 * LABEL_CLEARANCE))
        })
        .collect();
    for ((at, level), chosen) in wanted.iter().zip(place_labels(&boxes, area)) {
        if let Some(i) = chosen {
            draw_level_label(chart, at[i], *level)?;
        }
    }
    Ok(())
}

/// The free pixels kept around each level's label, so no two labels touch.
const LABEL_CLEARANCE: i32 = 3;

/// The size in pixels of the white patch under a level's label `text` (a digit of the 11 px
/// label is under 6 px wide).
fn level_label_box(text: &str) -> (i32, i32) {
    (6 * text.chars().count() as i32 + 4, 15)
}

/// A contour's level centred at `p`, on a white patch of [`level_label_box`].
fn draw_level_label<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    p: (f64, f64),
    level: f64,
) -> Drawn {
    let text = fmt_num(level);
    let (w, h) = level_label_box(&text);
    let centred = text_style(11).pos(Pos::new(HPos::Center, VPos::Center));
    chart
        .draw_series(std::iter::once(
            EmptyElement::at(p)
                + Rectangle::new(
                    [(-w / 2, -h / 2 - 1), (w - w / 2, h - h / 2 - 1)],
                    WHITE.mix(0.75).filled(),
                )
                + Text::new(text, (0, 0), centred),
        ))
        .map_err(plot_err)?;
    Ok(())
}

/// The colour bar: every band over the range, the output's name on its axis.
fn draw_colour_bar<DB: DrawingBackend>(
    bar: &DrawingArea<DB, Shift>,
    bands: &Bands<'_>,
    z_desc: &str,
) -> Drawn {
    let z_range = bands.z_range;
    let edges = &bands.edges;
    let mut cb = ChartBuilder::on(bar)
        .margin_top(12)
        .margin_bottom(56)
        .margin_right(8)
        .y_label_area_size(58)
        .build_cartesian_2d(0.0..1.0, z_range.0..z_range.1)
        .map_err(plot_err)?;
    cb.draw_series((0..edges.len() - 1).map(|b| {
        Rectangle::new(
            [(0.0, edges[b]), (1.0, edges[b + 1])],
            bands.color(Some(b)).filled(),
        )
    }))
    .map_err(plot_err)?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .label_style(text_style(12))
        .axis_desc_style(text_style(13))
        .y_desc(z_desc)
        .draw()
        .map_err(plot_err)?;
    Ok(())
}
