//! `<trajectory>-gains`: K_P, K_I, K_D over time, with their units, for the controllers that
//! report scheduled gains (the fuzzy ones).

use super::FigureKind;
use super::coincidence::{coincidence_notes, coincident};
use super::decimate::time_points;
use super::spec::{FigureSpec, LegendEntry, Line, Panel};
use super::trajectory::{Trajectory, curves, with_head};
use crate::model::RunData;
use fractrack_results::signal as sig;

/// K_P (0), K_I (1) or K_D (2) of a run with scheduled gains.
fn gain(r: &RunData, which: usize) -> Option<&[f64]> {
    r.series.get(&[sig::K_P, sig::K_I, sig::K_D][which.min(2)])
}

/// The gains figure of a trajectory; `None` when no run has scheduled gains.
pub(super) fn figure(t: &Trajectory<'_>) -> Option<FigureSpec> {
    let max = t.opts.max_points;
    let fuzzy: Vec<&RunData> = t
        .runs
        .iter()
        .copied()
        .filter(|r| r.series.has(&sig::K_P))
        .collect();
    if fuzzy.is_empty() {
        return None;
    }
    let mut panels = Vec::new();
    let mut notes = Vec::new();
    for (name, unit, get) in [
        ("K_P", "N·m/(m/s)", 0usize),
        ("K_I", "N·m·s^−λ/(m/s)", 1usize),
        ("K_D", "N·m·s^μ/(m/s)", 2usize),
    ] {
        let lines = fuzzy
            .iter()
            .filter_map(|r| {
                Some(Line {
                    look: t.look_of(&r.controller),
                    points: time_points(r.series.values(&sig::T), gain(r, get)?, max),
                })
            })
            .collect();
        let tol = t.pixel(fuzzy.iter().filter_map(|r| gain(r, get)));
        let curves = curves(fuzzy.iter().filter_map(|r| Some((*r, gain(r, get)?))));
        notes.extend(coincidence_notes(name, coincident(&curves, tol)));
        panels.push(Panel::new(format!("{name} [{unit}]"), lines));
    }
    let legend = fuzzy
        .iter()
        .map(|r| LegendEntry {
            label: Trajectory::label_of(r),
            look: t.look_of(&r.controller),
        })
        .collect();
    let mut legend_notes = vec![
        "units per m/s of e_v; the ω channel uses the same numbers per rad/s of e_ω".to_string(),
    ];
    legend_notes.extend(with_head(notes));
    Some(t.figure(
        FigureKind::Gains,
        t.title("gains scheduled by the fuzzy system", None),
        panels,
        legend,
        legend_notes,
    ))
}
