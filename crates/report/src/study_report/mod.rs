//! The report of a study (docs/studies.md §2): one self-contained `report.html` with its
//! figures under `figures/` (SVG inline, and SVG + PNG files), computed from the study's
//! statistics ([`StudyStats`]: the rows of `summary.csv` and `ranking.csv`, and each cell's
//! representative run), its `runs.csv` (streamed: a status and a few metrics per run) and the
//! representative runs' time series.
//!
//! Per group (the cells that differ only in their controller) the page shows:
//!
//! - the ranking by `rank_by` with `p_best`, and for every controller but the best one
//!   sentence a reviewer can act on: how often the best was better, the mean paired
//!   difference with its 95 % t-interval and the Holm-adjusted Wilcoxon p-value, and whether
//!   the data supports the difference (the one rule of `fractrack_results::stats::verdict`:
//!   identical replicates are deterministic, fewer than 6 non-zero differences too few,
//!   otherwise interval excluding 0 and p < [`ALPHA`], exact where ties make the
//!   approximation unreliable);
//! - the distribution of `rank_by` per controller: box plot and ECDF (two or more replicates);
//! - the torque used against the torque limit, when the group's scenarios set one: peak
//!   (median, 95 % percentile, largest, share of runs at the limit) and RMS per wheel,
//!   `√(control_effort / (2T))`;
//! - the worst 5 % of runs (20 or more replicates): per controller its 95 % percentile of
//!   `rank_by` and the runs beyond it with their random draws;
//! - whether the paper's claims ([`PAPER_CLAIMS`]) hold, when the group has the paper's four
//!   controllers;
//! - the representative runs' path, error and torques (each controller's median run), and
//!   with `timeseries = "all"` the paper's figures of replicate 0 (with one replicate, these
//!   are the same runs: the paper's figures are drawn once).
//!
//! Everything is a function of the study's files, in a fixed order: the same study gives
//! the same bytes, whether it ran whole, resumed or in shards merged.

mod distribution;
pub(crate) mod groups;
mod overview;
mod paper_claims;
mod ranking;
mod runs;
mod torque;
mod worst;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use fractrack_results::metric::Metric;
use fractrack_results::study::{StudyResults, SummaryRow};
use fractrack_results::study_dir::listed_rows;

use crate::ReportError;
pub use crate::claims::{ALPHA, PAPER_CLAIMS, PAPER_CONTROLLERS, PaperClaim, Rule};
use crate::figures::FigureOptions;
use crate::html::{escape_html, inline_svg};
pub use groups::STUDY_REPORT_METRICS;
pub(crate) use groups::{Group, GroupController, file_safe};

/// Replicates from which the report shows the worst 5 % of runs.
pub const WORST_MIN_REPLICATES: u64 = 20;
/// At most this many runs beyond the 95 % percentile are listed per controller.
pub const WORST_LISTED: usize = 10;
/// A run reaches the torque limit when its peak torque is at least this share of it (the
/// drive's torque–speed line lowers the limit as soon as the wheel turns, so a clipped peak
/// lies just under the standstill torque).
pub const AT_LIMIT: f64 = 0.999;
/// At most this many failure messages are listed.
pub const FAILURES_LISTED: usize = 10;

/// Options of [`write_study_report`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StudyReportOptions {
    /// size and decimation of the run figures, and whether PNGs are written (the torque
    /// reference is the group's torque limit)
    pub figures: FigureOptions,
}

/// What [`write_study_report`] wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StudyReportFiles {
    /// `DIR/report.html`
    pub html: PathBuf,
    /// every figure file (SVG and PNG) under `DIR/figures/`
    pub figures: Vec<PathBuf>,
}

/// What every section reads: the study's results, its directory, the options and its groups.
struct Page<'a> {
    results: &'a StudyResults,
    dir: &'a Path,
    opts: &'a StudyReportOptions,
    groups: Vec<Group>,
}

impl Page<'_> {
    fn reps(&self) -> u64 {
        self.results.study.replicates
    }

    fn rank_metric(&self) -> &Metric {
        &self.results.study.rank_by
    }
}

/// One group's figures, to inline.
struct Inline {
    caption: String,
    file: String,
    svg: String,
}

fn summary_of<'a>(results: &'a StudyResults, cell: usize, m: &Metric) -> Option<&'a SummaryRow> {
    results.summary_of(cell, m)
}

/// The finite values of metric `m` in the `ok` runs of `cell`, in replicate order.
fn cell_values(results: &StudyResults, cell: usize, m: &Metric) -> Vec<f64> {
    let reps = results.study.replicates;
    (0..reps)
        .filter_map(|r| results.runs.present(cell as u64 * reps + r, m))
        .collect()
}

fn figure_html(out: &mut String, f: &Inline) {
    let _ = writeln!(
        out,
        "<figure>\n{}\n<figcaption>{} ({})</figcaption>\n</figure>",
        inline_svg(&f.svg),
        escape_html(&f.caption),
        escape_html(&f.file)
    );
}

/// Writes `DIR/report.html` and its figures for the complete study in `dir` whose results
/// are `results` (the study crate's `results::collect`, after `output::finalize` or a merge).
pub fn write_study_report(
    results: &StudyResults,
    dir: &Path,
    opts: &StudyReportOptions,
) -> Result<StudyReportFiles, ReportError> {
    opts.figures.validate()?;
    let page = Page {
        results,
        dir,
        opts,
        groups: groups::groups(results),
    };
    let figures_dir = dir.join("figures");
    let mut files: Vec<PathBuf> = Vec::new();
    let (worst, wanted) = worst::worst_runs(&page);
    let listed = listed_rows(dir, &wanted, FAILURES_LISTED)?;
    let claims = paper_claims::check_groups(&page);

    let mut out = overview::head(&page);
    out += &overview::notes(&page);
    out += &overview::setup(&page);
    out += &overview::failures(&listed);
    out += &paper_claims::overview(&page, &claims);
    for (gi, g) in page.groups.iter().enumerate() {
        let slug = g.slug();
        let gdir = figures_dir.join(&slug);
        let _ = writeln!(out, "<h2>{}</h2>", escape_html(&g.title()));
        out += &ranking::section(&page, g);
        out += &distribution::section(&page, g, &slug, &gdir, &mut files)?;
        if g.torque_limit().is_some() {
            out += &torque::section(&page, g);
        }
        if page.reps() >= WORST_MIN_REPLICATES {
            out += &worst::section(&page, g, &worst[gi], &listed);
        }
        out += &paper_claims::here(&page, g, gi, &claims);
        out += &runs::section(&page, g, &slug, &gdir, &mut files)?;
    }
    out.push_str("</body>\n</html>\n");
    let html = dir.join(crate::REPORT_FILE);
    fractrack_results::writer::write_file(&html, out.as_bytes())?;
    Ok(StudyReportFiles {
        html,
        figures: files,
    })
}
