//! `<trajectory>-x` and `<trajectory>-y`: a coordinate over time with its reference, and
//! below it the axis error e_X = x_d − x (e_Y = y_d − y).

use super::FigureKind;
use super::coincidence::{coincidence_notes, coincident};
use super::decimate::time_points;
use super::spec::{FigureSpec, Line, Look, Panel};
use super::trajectory::{Trajectory, curves, with_head};
use crate::model::RunData;
use fractrack_results::signal as sig;

fn difference(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(p, q)| p - q).collect()
}

/// The x and the y figure of a trajectory.
pub(super) fn figures(t: &Trajectory<'_>) -> [FigureSpec; 2] {
    [
        figure(t, FigureKind::X, "x", t.paper.map(|f| f.1)),
        figure(t, FigureKind::Y, "y", t.paper.map(|f| f.2)),
    ]
}

fn figure(t: &Trajectory<'_>, kind: FigureKind, axis: &str, fig: Option<u32>) -> FigureSpec {
    let (runs, max) = (&t.runs, t.opts.max_points);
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
    let mut positions = Vec::new();
    let mut errors = Vec::new();
    for r in runs {
        let (pos, des) = pick(r);
        let look = t.look_of(&r.controller);
        let err = difference(&des, &pos);
        pos_lines.push(Line {
            look,
            points: time_points(r.series.values(&sig::T), &pos, max),
        });
        err_lines.push(Line {
            look,
            points: time_points(r.series.values(&sig::T), &err, max),
        });
        positions.push(pos);
        errors.push(err);
    }
    let (_, des) = pick(t.reference);
    pos_lines.push(Line {
        look: Look::reference(),
        points: time_points(t.reference.series.values(&sig::T), &des, max),
    });
    let upper = axis.to_uppercase();
    let mut notes = Vec::new();
    for (name, values) in [
        (axis.to_string(), &positions),
        (format!("e_{upper}"), &errors),
    ] {
        let tol = t.pixel(values.iter().map(Vec::as_slice));
        let curves = curves(runs.iter().copied().zip(values.iter().map(Vec::as_slice)));
        notes.extend(coincidence_notes(&name, coincident(&curves, tol)));
    }
    t.figure(
        kind,
        t.title(&format!("{axis}(t) and its error e_{upper}"), fig),
        vec![
            Panel::new(format!("{axis} [m]"), pos_lines),
            Panel::new(format!("e_{upper} = {axis}_d − {axis} [m]"), err_lines),
        ],
        t.legend.clone(),
        with_head(notes),
    )
}
