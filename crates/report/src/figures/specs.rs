//! The figures of one trajectory, described as [`FigureSpec`]s.

use super::axes::decade_label;
use super::coincidence::{Span, coincidence_notes, coincident};
use super::decimate::{path_points, time_points};
use super::spec::{
    FigureSpec, LEGEND_WIDTH, LegendEntry, Line, Look, Mark, Panel, Y_LABEL_AREA, plot_height,
};
use super::{FigureKind, FigureOptions, paper_figures};
use crate::model::{Comparison, RunData, controller_label};
use crate::palette::series_style;
use fractrack_sim::signal as sig;

/// The torque range of the zoomed panel is ± this factor × the drive's torque.
pub const TORQUE_ZOOM_FACTOR: f64 = 2.0;
/// The drive torque, N·m, whose ±[`TORQUE_ZOOM_FACTOR`]× sets the zoomed torque panel when no
/// [`FigureOptions::torque_reference`] is given (a Pioneer 3-DX-like drive, about 3 N·m).
pub const DEFAULT_DRIVE_TORQUE: f64 = 3.0;
/// The smallest error drawn on the log axis, relative to the largest (and at least 1 µm).
const LOG_FLOOR_RELATIVE: f64 = 1e-6;

/// The reference of a trajectory: from its run with the most samples (the first such run).
fn reference_run<'a>(runs: &[&'a RunData]) -> Option<&'a RunData> {
    let mut best: Option<&RunData> = None;
    for r in runs {
        if best.is_none_or(|b| r.series.values(&sig::T).len() > b.series.values(&sig::T).len()) {
            best = Some(r);
        }
    }
    best
}

/// The smallest and largest finite value of several series.
fn span_of<'a>(values: impl Iterator<Item = &'a [f64]>) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in values {
        for x in v.iter().filter(|x| x.is_finite()) {
            lo = lo.min(*x);
            hi = hi.max(*x);
        }
    }
    (lo <= hi).then_some((lo, hi))
}

fn difference(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(p, q)| p - q).collect()
}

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

/// K_P (0), K_I (1) or K_D (2) of a run with scheduled gains.
fn gain(r: &RunData, which: usize) -> Option<&[f64]> {
    r.series.get(&[sig::K_P, sig::K_I, sig::K_D][which.min(2)])
}

#[allow(clippy::too_many_lines)]
pub(super) fn figure_specs<'a>(
    c: &'a Comparison,
    trajectory: &'a str,
    opts: &FigureOptions,
) -> Vec<FigureSpec> {
    let controllers = c.controllers();
    let runs: Vec<&RunData> = c.runs_of(trajectory).collect();
    let Some(reference) = reference_run(&runs) else {
        return Vec::new();
    };
    let max = opts.max_points;
    let n_ctrl = controllers.len().max(1);
    let look_of = |name: &str| {
        let index = controllers.iter().position(|c| *c == name).unwrap_or(0);
        Look::of(series_style(name, index), index as f64 / n_ctrl as f64)
    };
    let fig_no = paper_figures(trajectory);
    let title = |what: &str, n: Option<u32>| match n {
        Some(n) => format!("{trajectory}: {what} (cf. paper Fig. {n})"),
        None => format!("{trajectory}: {what}"),
    };
    let ref_entry = LegendEntry {
        label: "reference".to_string(),
        look: Look::reference(),
    };
    let label_of = |r: &RunData| controller_label(&r.controller).to_string();
    let run_entries: Vec<LegendEntry> = runs
        .iter()
        .map(|r| LegendEntry {
            label: match &r.incomplete {
                Some(_) => format!("{} (incomplete)", label_of(r)),
                None => label_of(r),
            },
            look: look_of(&r.controller),
        })
        .collect();
    let mut legend = run_entries.clone();
    legend.push(ref_entry.clone());
    let px = plot_height(opts);
    let coincide_head = "coincide within 1 px:".to_string();
    let with_head = |notes: Vec<String>| {
        if notes.is_empty() {
            notes
        } else {
            std::iter::once(coincide_head.clone())
                .chain(notes)
                .collect()
        }
    };

    let rs = &reference.series;
    let mut specs = Vec::new();

    // Path in the plane.
    let mut lines: Vec<Line> = runs
        .iter()
        .map(|r| Line {
            look: look_of(&r.controller),
            points: path_points(r.series.values(&sig::X), r.series.values(&sig::Y), max),
        })
        .collect();
    lines.push(Line {
        look: Look::reference(),
        points: path_points(rs.values(&sig::X_D), rs.values(&sig::Y_D), max),
    });
    let path_notes = {
        let sx = span_of(runs.iter().map(|r| r.series.values(&sig::X)));
        let sy = span_of(runs.iter().map(|r| r.series.values(&sig::Y)));
        let side = f64::from(opts.width - LEGEND_WIDTH - Y_LABEL_AREA);
        let tol = match (sx, sy) {
            (Some(a), Some(b)) => (a.1 - a.0).max(b.1 - b.0) / side,
            _ => 0.0,
        };
        let xs: Vec<(&str, &[f64], &[f64])> = runs
            .iter()
            .map(|r| {
                (
                    controller_label(&r.controller),
                    r.series.values(&sig::T),
                    r.series.values(&sig::X),
                )
            })
            .collect();
        let ys: Vec<(&str, &[f64], &[f64])> = runs
            .iter()
            .map(|r| {
                (
                    controller_label(&r.controller),
                    r.series.values(&sig::T),
                    r.series.values(&sig::Y),
                )
            })
            .collect();
        // a path coincides when both coordinates do
        let gx = coincident(&xs, tol);
        let gy = coincident(&ys, tol);
        let both: Vec<(Vec<String>, Span)> = gx
            .into_iter()
            .flat_map(|(g, sx)| {
                gy.iter()
                    .filter(|(_, sy)| std::mem::discriminant(&sx) == std::mem::discriminant(sy))
                    .map(|(h, sy)| {
                        let common: Vec<String> =
                            g.iter().filter(|l| h.contains(l)).cloned().collect();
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
        coincidence_notes("", both)
    };
    specs.push(FigureSpec {
        trajectory: trajectory.to_string(),
        kind: FigureKind::Path,
        title: title("path in the plane", fig_no.map(|f| f.0)),
        x_desc: "x [m]".to_string(),
        panels: vec![Panel::new("y [m]", lines)],
        legend: legend.clone(),
        legend_notes: with_head(path_notes),
        equal_aspect: true,
    });

    // x(t) and y(t) with their errors.
    for (kind, axis, fig) in [
        (FigureKind::X, "x", fig_no.map(|f| f.1)),
        (FigureKind::Y, "y", fig_no.map(|f| f.2)),
    ] {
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
        for r in &runs {
            let (pos, des) = pick(r);
            let look = look_of(&r.controller);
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
        let (_, des) = pick(reference);
        pos_lines.push(Line {
            look: Look::reference(),
            points: time_points(rs.values(&sig::T), &des, max),
        });
        let upper = axis.to_uppercase();
        let mut notes = Vec::new();
        for (name, values) in [
            (axis.to_string(), &positions),
            (format!("e_{upper}"), &errors),
        ] {
            let tol =
                span_of(values.iter().map(Vec::as_slice)).map_or(0.0, |(lo, hi)| (hi - lo) / px);
            let curves: Vec<(&str, &[f64], &[f64])> = runs
                .iter()
                .zip(values.iter())
                .map(|(r, v)| {
                    (
                        controller_label(&r.controller),
                        r.series.values(&sig::T),
                        v.as_slice(),
                    )
                })
                .collect();
            notes.extend(coincidence_notes(&name, coincident(&curves, tol)));
        }
        specs.push(FigureSpec {
            trajectory: trajectory.to_string(),
            kind,
            title: title(&format!("{axis}(t) and its error e_{upper}"), fig),
            x_desc: "t [s]".to_string(),
            panels: vec![
                Panel::new(format!("{axis} [m]"), pos_lines),
                Panel::new(format!("e_{upper} = {axis}_d − {axis} [m]"), err_lines),
            ],
            legend: legend.clone(),
            legend_notes: with_head(notes),
            equal_aspect: false,
        });
    }

    // Tracking error on a log axis.
    {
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
                look: look_of(&r.controller),
                points: time_points(r.series.values(&sig::T), v, max),
            })
            .collect();
        let tol = (hi - lo) / px;
        let curves: Vec<(&str, &[f64], &[f64])> = runs
            .iter()
            .zip(logs.iter())
            .map(|(r, v)| {
                (
                    controller_label(&r.controller),
                    r.series.values(&sig::T),
                    v.as_slice(),
                )
            })
            .collect();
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
        specs.push(FigureSpec {
            trajectory: trajectory.to_string(),
            kind: FigureKind::Error,
            title: title("tracking error e(t), log scale", None),
            x_desc: "t [s]".to_string(),
            panels: vec![panel],
            legend: run_entries.clone(),
            legend_notes: notes,
            equal_aspect: false,
        });
    }

    // Wheel torques: per wheel the whole range with its spikes annotated, and (if the spikes
    // leave it) a panel at ± TORQUE_ZOOM_FACTOR × the drive torque where the limit and the
    // steady torques are visible.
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
        let pick = |r: &'a RunData| -> &'a [f64] { wheel_torque(r, right) };
        let mut lines: Vec<Line> = runs
            .iter()
            .map(|r| Line {
                look: look_of(&r.controller),
                points: time_points(r.series.values(&sig::T), pick(r), max),
            })
            .collect();
        limit_lines(&mut lines);
        let mut full = Panel::new(format!("{wheel} [N·m]"), lines.clone());
        let mut any_spike = false;
        for r in &runs {
            let peaks = spikes(r.series.values(&sig::T), pick(r), zoom, 2);
            if peaks.is_empty() {
                continue;
            }
            any_spike = true;
            let look = look_of(&r.controller);
            full.notes.push(format!(
                "{}: {}",
                label_of(r),
                peaks
                    .iter()
                    .map(|(t, v)| format!("{} N·m at {:.2} s", crate::fuzzy_plot::fmt_num(*v), t))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
            full.marks
                .extend(peaks.iter().map(|p| Mark { at: *p, look }));
        }
        if any_spike {
            full.notes.insert(
                0,
                format!(
                    "spikes beyond ±{} N·m (largest two):",
                    crate::fuzzy_plot::fmt_num(zoom)
                ),
            );
        }
        let tol = span_of(runs.iter().map(|r| pick(r))).map_or(0.0, |(lo, hi)| (hi - lo) / px);
        let curves: Vec<(&str, &[f64], &[f64])> = runs
            .iter()
            .map(|r| {
                (
                    controller_label(&r.controller),
                    r.series.values(&sig::T),
                    pick(r),
                )
            })
            .collect();
        torque_notes.extend(coincidence_notes(wheel, coincident(&curves, tol)));
        torque_panels.push(full);
        if any_spike {
            let mut zoomed = Panel::new(
                format!("{wheel} [N·m], ±{}", crate::fuzzy_plot::fmt_num(zoom)),
                lines,
            );
            zoomed.y_range = Some((-zoom, zoom));
            torque_panels.push(zoomed);
        }
    }
    let mut torque_legend = run_entries.clone();
    if let Some(limit) = opts.torque_reference {
        torque_legend.push(LegendEntry {
            label: format!("±{} N·m drive", crate::table::format_value(limit)),
            look: Look::limit(),
        });
    }
    specs.push(FigureSpec {
        trajectory: trajectory.to_string(),
        kind: FigureKind::Torque,
        title: title("wheel torques", None),
        x_desc: "t [s]".to_string(),
        panels: torque_panels,
        legend: torque_legend,
        legend_notes: with_head(torque_notes),
        equal_aspect: false,
    });

    // Scheduled gains.
    let fuzzy: Vec<&RunData> = runs
        .iter()
        .copied()
        .filter(|r| r.series.has(&sig::K_P))
        .collect();
    if !fuzzy.is_empty() {
        let mut panels = Vec::new();
        let mut notes = Vec::new();
        for (name, unit, get) in [
            ("K_P", "N·m/(m/s)", 0usize),
            ("K_I", "N·m·s^−λ/(m/s)", 1usize),
            ("K_D", "N·m·s^μ/(m/s)", 2usize),
        ] {
            let pick = |r: &'a RunData| -> Option<&'a [f64]> { gain(r, get) };
            let lines = fuzzy
                .iter()
                .filter_map(|r| {
                    Some(Line {
                        look: look_of(&r.controller),
                        points: time_points(r.series.values(&sig::T), pick(r)?, max),
                    })
                })
                .collect();
            let tol = span_of(fuzzy.iter().filter_map(|r| pick(r)))
                .map_or(0.0, |(lo, hi)| (hi - lo) / px);
            let curves: Vec<(&str, &[f64], &[f64])> = fuzzy
                .iter()
                .filter_map(|r| {
                    Some((
                        controller_label(&r.controller),
                        r.series.values(&sig::T),
                        pick(r)?,
                    ))
                })
                .collect();
            notes.extend(coincidence_notes(name, coincident(&curves, tol)));
            panels.push(Panel::new(format!("{name} [{unit}]"), lines));
        }
        let legend = fuzzy
            .iter()
            .map(|r| LegendEntry {
                label: label_of(r),
                look: look_of(&r.controller),
            })
            .collect();
        let mut legend_notes = vec![
            "units per m/s of e_v; the ω channel uses the same numbers per rad/s of e_ω"
                .to_string(),
        ];
        legend_notes.extend(with_head(notes));
        specs.push(FigureSpec {
            trajectory: trajectory.to_string(),
            kind: FigureKind::Gains,
            title: title("gains scheduled by the fuzzy system", None),
            x_desc: "t [s]".to_string(),
            panels,
            legend,
            legend_notes,
            equal_aspect: false,
        });
    }
    specs
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Series;
    #[test]
    fn spikes_are_the_largest_excursions_in_time_order() {
        let t: Vec<f64> = (0..10).map(f64::from).collect();
        let v = [400.0, 1.0, 0.0, -7.0, -2133.0, -9.0, 0.0, 50.0, 0.0, 0.0];
        assert_eq!(spikes(&t, &v, 6.0, 2), vec![(0.0, 400.0), (4.0, -2133.0)]);
        assert_eq!(spikes(&t, &v, 6.0, 5).len(), 3);
        assert!(spikes(&t, &v, 5000.0, 2).is_empty());
    }

    #[test]
    fn torque_spikes_get_a_zoomed_panel_and_notes() {
        let t: Vec<f64> = (0..=200).map(|k| f64::from(k) * 0.05).collect();
        let mut tau: Vec<f64> = t.iter().map(|t| 0.5 * t.sin()).collect();
        tau[0] = 350.0;
        tau[60] = -2133.0;
        let series = Series::default()
            .with(sig::X_D, t.clone())
            .with(sig::Y_D, t.clone())
            .with(sig::X, t.clone())
            .with(sig::Y, t.clone())
            .with(sig::TAU_R, tau.clone())
            .with(sig::TAU_L, vec![0.2; t.len()])
            .with(sig::T, t.clone());
        let run = |c: &str| RunData {
            trajectory: "l-shape".into(),
            controller: c.into(),
            series: series.clone(),
            metrics: crate::Metrics::UNAVAILABLE,
            incomplete: None,
        };
        let c = Comparison {
            setup: crate::Setup::new("t"),
            runs: vec![run("pid"), run("fopid")],
        };
        let opts = FigureOptions {
            torque_reference: Some(3.0),
            ..Default::default()
        };
        let specs = figure_specs(&c, "l-shape", &opts);
        let kinds: Vec<FigureKind> = specs.iter().map(|s| s.kind).collect();
        assert_eq!(
            kinds,
            [
                FigureKind::Path,
                FigureKind::X,
                FigureKind::Y,
                FigureKind::Error,
                FigureKind::Torque
            ]
        );
        let torque = &specs[4];
        // τ_r whole, τ_r at ±6 N·m, τ_l whole (no spike: no zoom)
        assert_eq!(torque.panels.len(), 3);
        assert_eq!(torque.panels[1].y_range, Some((-6.0, 6.0)));
        assert_eq!(
            torque.panels[0].notes,
            [
                "spikes beyond ±6 N·m (largest two):",
                "PID: 350 N·m at 0.00 s, -2133 N·m at 3.00 s",
                "FOPID: 350 N·m at 0.00 s, -2133 N·m at 3.00 s",
            ]
        );
        assert_eq!(torque.panels[0].marks.len(), 4);
        // identical runs: the legend says so
        assert!(
            torque.legend_notes.iter().any(|n| n == "τ_r: PID = FOPID"),
            "{:?}",
            torque.legend_notes
        );
        assert!(specs[0].legend_notes.iter().any(|n| n == "PID = FOPID"));
    }
}
