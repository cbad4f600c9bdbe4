//! What every figure of one trajectory shares: the runs, the reference, each controller's look,
//! the legend ([`Trajectory`]), and the helpers of the coincidence notes ([`curves`],
//! [`with_head`], [`span_of`]).

use super::FigureOptions;
use super::spec::{FigureSpec, LegendEntry, Look, plot_height};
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
    pub(super) fn of(c: &'a Comparison, name: &'a str, opts: &'a FigureOptions) -> Option<Self> {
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
