//! `<trajectory>-path`: the path in the plane, the reference dashed and every controller,
//! with equal scaling of both axes.

use super::FigureKind;
use super::coincidence::{Span, coincidence_notes, coincident};
use super::decimate::path_points;
use super::spec::{FigureSpec, LEGEND_WIDTH, Line, Look, Panel, Y_LABEL_AREA};
use super::trajectory::{Trajectory, curves, span_of, with_head};
use fractrack_results::signal as sig;

/// The path figure of a trajectory.
pub(super) fn figure(t: &Trajectory<'_>) -> FigureSpec {
    let (runs, max) = (&t.runs, t.opts.max_points);
    let rs = &t.reference.series;
    let mut lines: Vec<Line> = runs
        .iter()
        .map(|r| Line {
            look: t.look_of(&r.controller),
            points: path_points(r.series.values(&sig::X), r.series.values(&sig::Y), max),
        })
        .collect();
    lines.push(Line {
        look: Look::reference(),
        points: path_points(rs.values(&sig::X_D), rs.values(&sig::Y_D), max),
    });
    let sx = span_of(runs.iter().map(|r| r.series.values(&sig::X)));
    let sy = span_of(runs.iter().map(|r| r.series.values(&sig::Y)));
    let side = f64::from(t.opts.width - LEGEND_WIDTH - Y_LABEL_AREA);
    let tol = match (sx, sy) {
        (Some(a), Some(b)) => (a.1 - a.0).max(b.1 - b.0) / side,
        _ => 0.0,
    };
    let xs = curves(runs.iter().map(|r| (*r, r.series.values(&sig::X))));
    let ys = curves(runs.iter().map(|r| (*r, r.series.values(&sig::Y))));
    // a path coincides when both coordinates do
    let gx = coincident(&xs, tol);
    let gy = coincident(&ys, tol);
    let both: Vec<(Vec<String>, Span)> = gx
        .into_iter()
        .flat_map(|(g, sx)| {
            gy.iter()
                .filter(|(_, sy)| std::mem::discriminant(&sx) == std::mem::discriminant(sy))
                .map(|(h, sy)| {
                    let common: Vec<String> = g.iter().filter(|l| h.contains(l)).cloned().collect();
                    let span = match (sx, *sy) {
                        (Span::From(a), Span::From(b)) => Span::From(a.max(b)),
                        (Span::Until(a), Span::Until(b)) => Span::Until(a.min(b)),
                        _ => Span::Whole,
                    };
                    (common, span)
                })
                .filter(|i| i.0.len() > 1)
                .collect::<Vec<_>>()
        })
        .collect();
    t.figure(
        FigureKind::Path,
        t.title("path in the plane", t.paper.map(|f| f.0)),
        vec![Panel::new("y [m]", lines)],
        t.legend.clone(),
        with_head(coincidence_notes("", both)),
    )
}
