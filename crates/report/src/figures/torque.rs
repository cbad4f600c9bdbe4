//! `<trajectory>-torque`: the wheel torques τ_r(t) and τ_l(t), with ± an actuator's torque
//! dashed if [`FigureOptions::torque_reference`](super::FigureOptions::torque_reference) is set. Per wheel the whole range, its spikes
//! beyond ±[`TORQUE_ZOOM_FACTOR`]× the drive torque marked and listed, and, when there are
//! such spikes, a second panel at ± that range where the limit and the steady torques are
//! visible.

use super::FigureKind;
use super::coincidence::{coincidence_notes, coincident};
use super::decimate::time_points;
use super::spec::{FigureSpec, LegendEntry, Line, Look, Mark, Panel};
use super::trajectory::{Trajectory, curves, with_head};
use crate::fuzzy_plot::fmt_num;
use crate::model::RunData;
use fractrack_results::signal as sig;

/// The torque range of the zoomed panel is ± this factor × the drive's torque.
pub const TORQUE_ZOOM_FACTOR: f64 = 2.0;
/// The drive torque, N·m, whose ±[`TORQUE_ZOOM_FACTOR`]× sets the zoomed torque panel when no
/// [`FigureOptions::torque_reference`](super::FigureOptions::torque_reference) is given (a Pioneer 3-DX-like drive, about 3 N·m).
pub const DEFAULT_DRIVE_TORQUE: f64 = 3.0;

/// The excursions of `v` beyond `±threshold`, each as its peak `(t, value)`, the `keep`
/// largest in magnitude, in time order.
fn spikes(t: &[f64], v: &[f64], threshold: f64, keep: usize) -> Vec<(f64, f64)> {
    let mut peaks: Vec<(f64, f64)> = Vec::new();
    let mut current: Option<(f64, f64)> = None;
    for (ti, vi) in t.iter().zip(v) {
        if vi.is_finite() && vi.abs() > threshold {
            if current.is_none_or(|(_, p)| vi.abs() > p.abs()) {
                current = Some((*ti, *vi));
            }
        } else if let Some(p) = current.take() {
            peaks.push(p);
        }
    }
    peaks.extend(current);
    peaks.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
    peaks.truncate(keep);
    peaks.sort_by(|a, b| a.0.total_cmp(&b.0));
    peaks
}

fn wheel_torque(r: &RunData, right: bool) -> &[f64] {
    if right {
        r.series.values(&sig::TAU_R)
    } else {
        r.series.values(&sig::TAU_L)
    }
}

/// The torque figure of a trajectory.
pub(super) fn figure(t: &Trajectory<'_>) -> FigureSpec {
    let (runs, max, opts) = (&t.runs, t.opts.max_points, t.opts);
    let t_span = runs
        .iter()
        .flat_map(|r| {
            r.series
                .values(&sig::T)
                .first()
                .into_iter()
                .chain(r.series.values(&sig::T).last())
        })
        .filter(|t| t.is_finite())
        .fold(None, |acc: Option<(f64, f64)>, t| {
            Some(acc.map_or((*t, *t), |(lo, hi)| (lo.min(*t), hi.max(*t))))
        })
        .unwrap_or((0.0, 1.0));
    let drive = opts.torque_reference.unwrap_or(DEFAULT_DRIVE_TORQUE);
    let zoom = TORQUE_ZOOM_FACTOR * drive;
    let limit_lines = |lines: &mut Vec<Line>| {
        if let Some(limit) = opts.torque_reference {
            for sign in [1.0, -1.0] {
                lines.push(Line {
                    look: Look::limit(),
                    points: vec![(t_span.0, sign * limit), (t_span.1, sign * limit)],
                });
            }
        }
    };
    let mut torque_panels = Vec::new();
    let mut torque_notes = Vec::new();
    for (wheel, right) in [("τ_r", true), ("τ_l", false)] {
        let mut lines: Vec<Line> = runs
            .iter()
            .map(|r| Line {
                look: t.look_of(&r.controller),
                points: time_points(r.series.values(&sig::T), wheel_torque(r, right), max),
            })
            .collect();
        limit_lines(&mut lines);
        let mut full = Panel::new(format!("{wheel} [N·m]"), lines.clone());
        let mut any_spike = false;
        for r in runs {
            let peaks = spikes(r.series.values(&sig::T), wheel_torque(r, right), zoom, 2);
            if peaks.is_empty() {
                continue;
            }
            any_spike = true;
            let look = t.look_of(&r.controller);
            full.notes.push(format!(
                "{}: {}",
                Trajectory::label_of(r),
                peaks
                    .iter()
                    .map(|(t, v)| format!("{} N·m at {:.2} s", fmt_num(*v), t))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
            full.marks
                .extend(peaks.iter().map(|p| Mark { at: *p, look }));
        }
        if any_spike {
            full.notes.insert(
                0,
                format!("spikes beyond ±{} N·m (largest two):", fmt_num(zoom)),
            );
        }
        let tol = t.pixel(runs.iter().map(|r| wheel_torque(r, right)));
        let curves = curves(runs.iter().map(|r| (*r, wheel_torque(r, right))));
        torque_notes.extend(coincidence_notes(wheel, coincident(&curves, tol)));
        torque_panels.push(full);
        if any_spike {
            let mut zoomed = Panel::new(format!("{wheel} [N·m], ±{}", fmt_num(zoom)), lines);
            zoomed.y_range = Some((-zoom, zoom));
            torque_panels.push(zoomed);
        }
    }
    let mut torque_legend = t.run_entries.clone();
    if let Some(limit) = opts.torque_reference {
        torque_legend.push(LegendEntry {
            label: format!("±{} N·m drive", crate::table::format_value(limit)),
            look: Look::limit(),
        });
    }
    t.figure(
        FigureKind::Torque,
        t.title("wheel torques", None),
        torque_panels,
        torque_legend,
        with_head(torque_notes),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spikes_are_the_largest_excursions_in_time_order() {
        let t: Vec<f64> = (0..10).map(f64::from).collect();
        let v = [400.0, 1.0, 0.0, -7.0, -2133.0, -9.0, 0.0, 50.0, 0.0, 0.0];
        assert_eq!(spikes(&t, &v, 6.0, 2), vec![(0.0, 400.0), (4.0, -2133.0)]);
        assert_eq!(spikes(&t, &v, 6.0, 5).len(), 3);
        assert!(spikes(&t, &v, 5000.0, 2).is_empty());
    }
}
