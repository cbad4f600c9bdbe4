//! `<trajectory>-error`: the tracking error e(t) = |(x_d, y_d) − (x, y)| (the quantity the
//! metrics integrate) on a log axis, one tick per decade.

use super::FigureKind;
use super::axes::decade_label;
use super::coincidence::{coincidence_notes, coincident};
use super::decimate::time_points;
use super::spec::{FigureSpec, Line, Panel};
use super::trajectory::{Trajectory, curves, span_of, with_head};
use fractrack_results::signal as sig;

/// The smallest error drawn on the log axis, relative to the largest (and at least 1 µm).
const LOG_FLOOR_RELATIVE: f64 = 1e-6;

/// The tracking-error figure of a trajectory.
pub(super) fn figure(t: &Trajectory<'_>) -> FigureSpec {
    let (runs, max) = (&t.runs, t.opts.max_points);
    let errors: Vec<Vec<f64>> = runs
        .iter()
        .map(|r| {
            let s = &r.series;
            s.values(&sig::X_D)
                .iter()
                .zip(s.values(&sig::Y_D))
                .zip(s.values(&sig::X).iter().zip(s.values(&sig::Y)))
                .map(|((xd, yd), (x, y))| (xd - x).hypot(yd - y))
                .collect()
        })
        .collect();
    let e_max = span_of(errors.iter().map(Vec::as_slice)).map_or(1.0, |s| s.1);
    // a whole decade, at least 1 µm
    let floor = 10f64
        .powf((e_max * LOG_FLOOR_RELATIVE).log10().floor())
        .max(1e-6);
    let logs: Vec<Vec<f64>> = errors
        .iter()
        .map(|e| {
            e.iter()
                .map(|v| {
                    if v.is_finite() {
                        v.max(floor).log10()
                    } else {
                        *v
                    }
                })
                .collect()
        })
        .collect();
    let (lo, hi) = span_of(logs.iter().map(Vec::as_slice)).unwrap_or((-3.0, 0.0));
    let (mut lo, mut hi) = (lo.floor(), hi.ceil());
    if hi - lo < 2.0 {
        lo = hi - 2.0;
    }
    if hi <= lo {
        hi = lo + 2.0;
    }
    let lines = runs
        .iter()
        .zip(&logs)
        .map(|(r, v)| Line {
            look: t.look_of(&r.controller),
            points: time_points(r.series.values(&sig::T), v, max),
        })
        .collect();
    let tol = (hi - lo) / t.px;
    let curves = curves(runs.iter().copied().zip(logs.iter().map(Vec::as_slice)));
    let mut panel = Panel::new("e [m], log scale", lines);
    panel.y_range = Some((lo, hi));
    panel.log_y = true;
    let mut notes = with_head(coincidence_notes("e", coincident(&curves, tol)));
    notes.insert(
        0,
        format!(
            "e = |(x_d, y_d) − (x, y)|; below {f} m drawn at {f} m",
            f = decade_label(floor.log10())
        ),
    );
    t.figure(
        FigureKind::Error,
        t.title("tracking error e(t), log scale", None),
        vec![panel],
        t.run_entries.clone(),
        notes,
    )
}
