//! Membership-function figures: every term of a variable over its range, each named at its
//! peak; Takagi–Sugeno constants as stems, `Linear` and `Function` terms listed in the caption.

use std::fmt::Write as _;

use fractrack_fuzzy::{Engine, Term, TermKind, Vars};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::figure::FuzzyFigureKind;
use super::layout::{
    Chart, Drawn, finite_range, fmt_num, linspace, plot_err, system_name, with_unit,
};
use super::options::FuzzyPlotOptions;
use super::spec::{Curve, FigSpec, Spec, VariablePlot};
use crate::ReportError;
use crate::figures::text_style;
use crate::palette;

/// A term's curve over `[lo, hi]`: `samples` points plus its breakpoints inside, so corners
/// are exact (a `Constant` as a stem).
fn term_curve(term: &Term, lo: f64, hi: f64, samples: usize) -> Curve {
    if let TermKind::Constant { value } = term.kind {
        return Curve {
            name: term.name.clone(),
            points: Vec::new(),
            stem: Some(value),
        };
    }
    let mut xs = linspace(lo, hi, samples);
    term.kind.breakpoints(&mut |x| {
        if x > lo && x < hi {
            xs.push(x);
        }
    });
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    let points = xs
        .into_iter()
        .map(|x| (x, term.membership(x, Vars::EMPTY)))
        .filter(|(_, m)| m.is_finite())
        .collect();
    Curve {
        name: term.name.clone(),
        points,
        stem: None,
    }
}

/// One figure per variable, inputs first.
pub(super) fn variable_specs(
    engine: &Engine,
    opts: &FuzzyPlotOptions,
) -> Result<Vec<FigSpec>, ReportError> {
    let sys = system_name(engine);
    let mut out = Vec::new();
    let vars = engine
        .inputs
        .iter()
        .enumerate()
        .map(|(i, v)| {
            (
                FuzzyFigureKind::Input { index: i },
                "input",
                &v.name,
                &v.description,
                v.min,
                v.max,
                &v.terms,
            )
        })
        .chain(engine.outputs.iter().enumerate().map(|(i, v)| {
            (
                FuzzyFigureKind::Output { index: i },
                "output",
                &v.name,
                &v.description,
                v.min,
                v.max,
                &v.terms,
            )
        }));
    for (kind, role, name, description, lo, hi, terms) in vars {
        finite_range(engine, role, name, lo, hi)?;
        let unit = opts.unit_of(name, description);
        let mut curves = Vec::new();
        let mut not_drawn = Vec::new();
        for t in terms {
            match t.kind {
                TermKind::Linear { .. } | TermKind::Function { .. } => {
                    not_drawn.push(t.name.clone())
                }
                _ => curves.push(term_curve(t, lo, hi, opts.mf_samples)),
            }
        }
        let unit_text = unit.as_ref().map_or(String::new(), |u| format!(" {u}"));
        let title = format!(
            "{}: {role} {name}, {} terms over [{}, {}]{unit_text}",
            engine.name,
            terms.len(),
            fmt_num(lo),
            fmt_num(hi)
        );
        let mut caption = format!(
            "The terms of the {role} variable {name} over its range [{}, {}]{unit_text}: {}.",
            fmt_num(lo),
            fmt_num(hi),
            terms
                .iter()
                .map(|t| format!("{} ({})", t.name, t.kind_name()))
                .collect::<Vec<_>>()
                .join(", ")
        );
        if !not_drawn.is_empty() {
            let _ = write!(
                caption,
                " Not drawn (functions of the inputs, not membership functions): {}.",
                not_drawn.join(", ")
            );
        }
        out.push(FigSpec {
            kind,
            name: format!("{sys}-mf-{name}"),
            stem: String::new(),
            title,
            caption,
            spec: Spec::Variable(VariablePlot {
                x_desc: with_unit(name, &unit),
                range: (lo, hi),
                curves,
            }),
        });
    }
    Ok(out)
}

/// A term's kind as fuzzylite names it.
trait KindName {
    fn kind_name(&self) -> &'static str;
}

impl KindName for Term {
    fn kind_name(&self) -> &'static str {
        self.kind.fuzzylite_name()
    }
}

/// The colour of term `k`.
fn term_color(k: usize) -> RGBColor {
    const C: [RGBColor; 7] = [
        palette::BLUE,
        palette::ORANGE,
        palette::GREEN,
        palette::VERMILLION,
        palette::PURPLE,
        palette::SKY_BLUE,
        RGBColor(0, 0, 0),
    ];
    C[k % C.len()]
}

/// Draws a variable's terms on `body`: a curve (or stem) per term, each named at its peak.
pub(super) fn draw_variable<DB: DrawingBackend>(
    body: &DrawingArea<DB, Shift>,
    v: &VariablePlot,
) -> Drawn {
    let range = v.range;
    let mut chart = ChartBuilder::on(body)
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(56)
        .build_cartesian_2d(range.0..range.1, -0.02..1.12)
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .label_style(text_style(13))
        .axis_desc_style(text_style(14))
        .max_light_lines(1)
        .light_line_style(RGBColor(242, 242, 242))
        .bold_line_style(RGBColor(215, 215, 215))
        .x_desc(v.x_desc.as_str())
        .y_desc("membership μ")
        .draw()
        .map_err(plot_err)?;
    for (k, c) in v.curves.iter().enumerate() {
        let color = term_color(k);
        if let Some(at) = draw_term(&mut chart, k, c, range, color)? {
            draw_term_name(&mut chart, &c.name, at, range, color)?;
        }
    }
    Ok(())
}

/// Draws term `k` (odd terms dashed) and gives where its name goes: the top of its stem, or
/// the middle of the plateau of its largest membership.
fn draw_term<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    k: usize,
    c: &Curve,
    range: (f64, f64),
    color: RGBColor,
) -> Result<Option<(f64, f64)>, String> {
    let style = color.stroke_width(2);
    if let Some(v) = c.stem {
        let v = v.clamp(range.0, range.1);
        chart
            .draw_series(LineSeries::new([(v, 0.0), (v, 1.0)], style))
            .map_err(plot_err)?;
        return Ok(Some((v, 1.0)));
    }
    if c.points.len() >= 2 {
        if k % 2 == 1 {
            chart
                .draw_series(DashedLineSeries::new(
                    c.points.iter().copied(),
                    10,
                    4,
                    style,
                ))
                .map_err(plot_err)?;
        } else {
            chart
                .draw_series(LineSeries::new(c.points.iter().copied(), style))
                .map_err(plot_err)?;
        }
    }
    // the middle of the plateau of the largest membership
    let max = c
        .points
        .iter()
        .map(|p| p.1)
        .fold(f64::NEG_INFINITY, f64::max);
    let top: Vec<f64> = c
        .points
        .iter()
        .filter(|p| p.1 >= max - 1e-9)
        .map(|p| p.0)
        .collect();
    Ok((!top.is_empty()).then(|| (0.5 * (top[0] + top[top.len() - 1]), max)))
}

/// Writes a term's name above `(x, y)`, kept inside the plot at the range's ends.
fn draw_term_name<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    name: &str,
    (x, y): (f64, f64),
    range: (f64, f64),
    color: RGBColor,
) -> Drawn {
    let w = 9 * name.chars().count() as i32;
    // keep the label inside the plot at the range's ends
    let (px0, px1) = (
        chart.backend_coord(&(range.0, 0.0)).0,
        chart.backend_coord(&(range.1, 0.0)).0,
    );
    let px = chart.backend_coord(&(x, 0.0)).0;
    let dx = (-w / 2).clamp(px0 - px + 2, px1 - px - w - 2);
    chart
        .draw_series(std::iter::once(
            EmptyElement::at((x, y.min(1.0)))
                + Text::new(name.to_string(), (dx, -20), text_style(14).color(&color)),
        ))
        .map_err(plot_err)?;
    Ok(())
}
