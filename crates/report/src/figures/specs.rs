//! The figures of one trajectory, described as [`FigureSpec`]s: what they share (the runs,
//! the reference, each controller's look, the legend) and the order they are drawn in. Each
//! kind of figure is described in its own file.

use super::spec::{FigureSpec, LegendEntry, Look, plot_height};
use super::{FigureOptions, gains, path, position, torque, tracking_error};
use crate::model::{Comparison, RunData, controller_label};
use crate::palette::series_style;
use fractrack_results::signal as sig;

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
pub(super) fn span_of<'a>(values: impl Iterator<Item = &'a [f64]>) -> Option<(f64, f64)> {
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

/// What every figure of one trajectory shares.
pub(super) struct Trajectory<'a> {
    /// the trajectory's name
    pub(super) name: &'a str,
    /// its runs, in input order
    pub(super) runs: Vec<&'a RunData>,
    /// the run whose reference is drawn ([`reference_run`])
    pub(super) reference: &'a RunData,
    /// the figure options
    pub(super) opts: &'a FigureOptions,
    /// the paper's figure numbers (path, x, y)
    pub(super) paper: Option<(u32, u32, u32)>,
    /// one entry per run
    pub(super) run_entries: Vec<LegendEntry>,
    /// one entry per run and the reference
    pub(super) legend: Vec<LegendEntry>,
    /// the plotting height of a panel, px
    pub(super) px: f64,
    controllers: Vec<&'a str>,
}

impl<'a> Trajectory<'a> {
    /// `None` when the comparison has no run of `name`.
    fn of(c: &'a Comparison, name: &'a str, opts: &'a FigureOptions) -> Option<Self> {
        let controllers = c.controllers();
        let runs: Vec<&RunData> = c.runs_of(name).collect();
        let reference = reference_run(&runs)?;
        let mut t = Self {
            name,
            runs,
            reference,
            opts,
            paper: super::paper_figures(name),
            run_entries: Vec::new(),
            legend: Vec::new(),
            px: plot_height(opts),
            controllers,
        };
        t.run_entries = t
            .runs
            .iter()
            .map(|r| LegendEntry {
                label: match &r.incomplete {
                    Some(_) => format!("{} (incomplete)", Self::label_of(r)),
                    None => Self::label_of(r),
                },
                look: t.look_of(&r.controller),
            })
            .collect();
        t.legend = t.run_entries.clone();
        t.legend.push(LegendEntry {
            label: "reference".to_string(),
            look: Look::reference(),
        });
        Some(t)
    }

    /// The look of a controller: its fixed style, markers staggered by its index.
    pub(super) fn look_of(&self, name: &str) -> Look {
        let n_ctrl = self.controllers.len().max(1);
        let index = self
            .controllers
            .iter()
            .position(|c| *c == name)
            .unwrap_or(0);
        Look::of(series_style(name, index), index as f64 / n_ctrl as f64)
    }

    /// A run's controller as the legend names it.
    pub(super) fn label_of(r: &RunData) -> String {
        controller_label(&r.controller).to_string()
    }

    /// `<trajectory>: <what> (cf. paper Fig. n)`.
    pub(super) fn title(&self, what: &str, n: Option<u32>) -> String {
        match n {
            Some(n) => format!("{}: {what} (cf. paper Fig. {n})", self.name),
            None => format!("{}: {what}", self.name),
        }
    }

    /// One pixel of a panel showing `values`, in their unit (0 without finite values).
    pub(super) fn pixel<'v>(&self, values: impl Iterator<Item = &'v [f64]>) -> f64 {
        span_of(values).map_or(0.0, |(lo, hi)| (hi - lo) / self.px)
    }

    /// A figure of this trajectory.
    pub(super) fn figure(
        &self,
        kind: super::FigureKind,
        title: String,
        panels: Vec<super::spec::Panel>,
        legend: Vec<LegendEntry>,
        legend_notes: Vec<String>,
    ) -> FigureSpec {
        FigureSpec {
            trajectory: self.name.to_string(),
            kind,
            title,
            x_desc: if kind == super::FigureKind::Path {
                "x [m]"
            } else {
                "t [s]"
            }
            .to_string(),
            panels,
            legend,
            legend_notes,
            equal_aspect: kind == super::FigureKind::Path,
        }
    }
}

/// The curves `(label, t, values)` of runs for the coincidence checks.
pub(super) fn curves<'r>(
    runs: impl Iterator<Item = (&'r RunData, &'r [f64])>,
) -> Vec<(&'r str, &'r [f64], &'r [f64])> {
    runs.map(|(r, v)| (controller_label(&r.controller), r.series.values(&sig::T), v))
        .collect()
}

/// "coincide within 1 px:" followed by `notes`, or nothing when there are none.
pub(super) fn with_head(notes: Vec<String>) -> Vec<String> {
    if notes.is_empty() {
        notes
    } else {
        std::iter::once("coincide within 1 px:".to_string())
            .chain(notes)
            .collect()
    }
}

/// The figures of `trajectory` in drawing order: path, x, y, error, torque, and the gains
/// when a run has scheduled gains.
pub(super) fn figure_specs<'a>(
    c: &'a Comparison,
    trajectory: &'a str,
    opts: &'a FigureOptions,
) -> Vec<FigureSpec> {
    let Some(t) = Trajectory::of(c, trajectory, opts) else {
        return Vec::new();
    };
    let mut specs = vec![path::figure(&t)];
    specs.extend(position::figures(&t));
    specs.push(tracking_error::figure(&t));
    specs.push(torque::figure(&t));
    specs.extend(gains::figure(&t));
    specs
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::FigureKind;
    use crate::model::Series;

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
        // every kind but the gains: no run has scheduled gains
        assert_eq!(kinds, FigureKind::ALL[..5]);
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
