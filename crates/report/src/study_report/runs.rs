//! The representative runs' figures (each controller's median run), and with
//! `timeseries = "all"` the paper's figures of replicate 0 (with one replicate, these are the
//! same runs: the paper's figures are drawn once).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use fractrack_results::study::Timeseries;
use fractrack_results::study_dir::read_series;

use super::{Group, Inline, Page, figure_html, file_safe};
use crate::ReportError;
use crate::figures::{FigureKind, FigureOptions, RenderedFigure, write_figures_of};
use crate::html::escape_html;
use crate::model::{Comparison, Metrics, RunData, Setup};

/// The section of group `g`, its figures under `gdir` (`figures/<slug>`), added to `files`.
pub(super) fn section(
    page: &Page<'_>,
    g: &Group,
    slug: &str,
    gdir: &Path,
    files: &mut Vec<PathBuf>,
) -> Result<String, ReportError> {
    let (results, reps, rank_metric, opts, dir) = (
        page.results,
        page.reps(),
        page.rank_metric(),
        page.opts,
        page.dir,
    );
    let study = &results.study;
    let mut out = String::new();
    // the representative runs, and one replicate's paper figures
    let fopts = FigureOptions {
        torque_reference: g.torque_limit(),
        ..opts.figures.clone()
    };
    let reps_runs: Vec<Option<u64>> = g
        .controllers
        .iter()
        .map(|c| results.representative.get(c.cell).copied().flatten())
        .collect();
    let kinds: &[FigureKind] = if reps == 1 {
        &FigureKind::ALL
    } else {
        &[FigureKind::Path, FigureKind::Error, FigureKind::Torque]
    };
    let heading = if reps == 1 {
        "The paper's figures (the one replicate)".to_owned()
    } else {
        format!(
            "Representative runs: each controller's median run by {}",
            rank_metric.label
        )
    };
    let note = if reps == 1 {
        String::new()
    } else {
        format!(
            "Each controller's representative run is the run of its cell whose {} is the \
             cell's median over its ok runs (the lower middle for an even count, the \
             earliest run on a tie): {}.",
            rank_metric.label,
            g.controllers
                .iter()
                .zip(&reps_runs)
                .map(|(c, k)| match k {
                    Some(k) => format!("{} run {k} (replicate {})", c.label, k % reps),
                    None => format!("{}: none (no ok run)", c.label),
                })
                .collect::<Vec<_>>()
                .join("; ")
        )
    };
    run_figures(
        &mut out,
        dir,
        g,
        &reps_runs,
        kinds,
        gdir,
        &format!("figures/{slug}"),
        &fopts,
        &heading,
        &note,
        files,
    )?;
    if reps > 1 && study.timeseries == Timeseries::All {
        let zero: Vec<Option<u64>> = g
            .controllers
            .iter()
            .map(|c| Some(c.cell as u64 * reps))
            .collect();
        run_figures(
            &mut out,
            dir,
            g,
            &zero,
            &FigureKind::ALL,
            &gdir.join("replicate-0"),
            &format!("figures/{slug}/replicate-0"),
            &fopts,
            "The paper's figures for replicate 0",
            "Every controller in the same replicate (the same robot, offsets and noise).",
            files,
        )?;
    }
    Ok(out)
}

/// Draws the figures of the runs `chosen` (one per controller) if their time series exist.
#[allow(clippy::too_many_arguments)]
fn run_figures(
    out: &mut String,
    dir: &Path,
    g: &Group,
    chosen: &[Option<u64>],
    kinds: &[FigureKind],
    fig_dir: &Path,
    rel: &str,
    fopts: &FigureOptions,
    heading: &str,
    note: &str,
    files: &mut Vec<PathBuf>,
) -> Result<(), ReportError> {
    let mut data = Vec::new();
    let mut missing = Vec::new();
    for (c, k) in g.controllers.iter().zip(chosen) {
        let Some(k) = k else { continue };
        match read_series(dir, *k)? {
            Some(mut series) => {
                if !c.fuzzy {
                    for gain in [
                        fractrack_results::signal::K_P,
                        fractrack_results::signal::K_I,
                        fractrack_results::signal::K_D,
                    ] {
                        series = series.without(gain);
                    }
                }
                data.push(RunData {
                    trajectory: file_safe(&g.trajectory),
                    controller: c.id.clone(),
                    series,
                    metrics: Metrics::UNAVAILABLE,
                    incomplete: None,
                });
            }
            None => missing.push(format!("{} (run {k})", c.label)),
        }
    }
    let _ = writeln!(out, "<h3>{}</h3>", escape_html(heading));
    if !note.is_empty() {
        let _ = writeln!(out, "<p class=\"note\">{}</p>", escape_html(note));
    }
    if data.is_empty() {
        let _ = writeln!(
            out,
            "<p class=\"note\">No time series of these runs in this directory (the study's \
             timeseries = \"none\", or the runs are not ok); re-run one with \
             <code>fractrack study STUDY.toml --run K</code>.</p>"
        );
        return Ok(());
    }
    if !missing.is_empty() {
        let _ = writeln!(
            out,
            "<p class=\"note\">Without a time series: {}.</p>",
            escape_html(&missing.join(", "))
        );
    }
    let c = Comparison {
        setup: Setup::new(g.title()),
        runs: data,
    };
    let (rendered, written): (Vec<RenderedFigure>, _) =
        write_figures_of(&c, fig_dir, fopts, kinds)?;
    for f in written {
        files.push(f.svg);
        files.extend(f.png);
    }
    for f in rendered {
        figure_html(
            out,
            &Inline {
                caption: f.title.clone(),
                file: format!("{rel}/{}.svg", f.stem),
                svg: f.svg,
            },
        );
    }
    Ok(())
}
