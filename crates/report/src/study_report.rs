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
//!   the data supports the difference ([`ALPHA`]: interval excluding 0 and p < 0.05);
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

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use fractrack_results::metric::{METRICS, Metric};
use fractrack_results::stats::percentile;
use fractrack_study::aggregate::{RankingRow, StudyStats, SummaryRow};
use fractrack_study::columns::Status;
use fractrack_study::distribution::Distribution;
use fractrack_study::plan::Plan;
use fractrack_study::study_file::Timeseries;

use crate::ReportError;
use crate::analysis::join_and;
pub use crate::claims::{ALPHA, PAPER_CLAIMS, PAPER_CONTROLLERS, PaperClaim, Rule};
use crate::claims::{ClaimInCase, GroupCase, Paired, Verdict, check, has_paper_controllers, tally};
use crate::distribution_plot::{
    DistributionFigure, DistributionKind, DistributionSample, write_distribution,
};
use crate::figures::{FigureKind, FigureOptions, RenderedFigure, write_figures_of};
use crate::html::{STYLE, claim_row, escape_html, inline_svg, verdict_class};
use crate::model::{Comparison, Metrics, RunData, Setup};
use crate::palette::series_style;
use crate::study_data::{
    Group, ListedRows, RunTable, groups, listed_rows, read_series, short_value,
};
use crate::study_text::{estimate, p_text, percent, quantity};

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

/// One group's figures, to inline.
struct Inline {
    caption: String,
    file: String,
    svg: String,
}

fn metric(key: &str) -> Option<&'static Metric> {
    Metric::named(key)
}

fn metric_index(key: &str) -> usize {
    METRICS.iter().position(|m| m.key == key).unwrap_or(0)
}

fn summary_of<'a>(stats: &'a StudyStats<'_>, cell: usize, key: &str) -> Option<&'a SummaryRow> {
    let m = metric_index(key);
    stats
        .summary()
        .iter()
        .find(|r| r.cell == cell && r.metric == m)
}

fn dist_text(d: &Distribution) -> String {
    match d {
        Distribution::Uniform { low, high } => format!("uniform on [{low}, {high})"),
        Distribution::Normal { mean, sd } => format!("normal, mean {mean}, sd {sd}"),
        Distribution::LogUniform { low, high } => format!("log-uniform on [{low}, {high})"),
        Distribution::Choice { values } => format!(
            "one of {}",
            values
                .iter()
                .map(fractrack_study::record::value_text)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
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

/// Writes `DIR/report.html` and its figures for the complete study in `dir` with the
/// statistics `stats` (from [`fractrack_study::output::finalize`] or `merge`).
pub fn write_study_report(
    stats: &StudyStats<'_>,
    plan: &Plan,
    dir: &Path,
    opts: &StudyReportOptions,
) -> Result<StudyReportFiles, ReportError> {
    opts.figures.validate()?;
    let study = plan.study();
    let reps = study.replicates;
    let rank_key = study.rank_by.as_str();
    let rank_metric = metric(rank_key).unwrap_or(&METRICS[0]);
    let runs = RunTable::read(plan, dir)?;
    let names = stats.controller_names();
    let groups = groups(plan, &names);
    let ranking = stats.ranking();
    let figures_dir = dir.join("figures");
    let mut files: Vec<PathBuf> = Vec::new();

    // the runs listed as the worst 5 %, per (group, controller)
    let mut worst: Vec<Vec<Vec<(u64, f64)>>> = Vec::new();
    let mut wanted: Vec<u64> = Vec::new();
    for g in &groups {
        let mut per = Vec::new();
        for c in &g.controllers {
            let mut beyond = Vec::new();
            if reps >= WORST_MIN_REPLICATES {
                if let Some(p95) = summary_of(stats, c.cell, rank_key).and_then(|r| r.summary.p95) {
                    beyond = (0..reps)
                        .map(|r| c.cell as u64 * reps + r)
                        .filter_map(|k| runs.present(k, rank_key).map(|v| (k, v)))
                        .filter(|(_, v)| *v > p95)
                        .collect();
                    beyond.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
                    wanted.extend(beyond.iter().take(WORST_LISTED).map(|(k, _)| *k));
                }
            }
            per.push(beyond);
        }
        worst.push(per);
    }
    wanted.sort_unstable();
    wanted.dedup();
    let listed = listed_rows(dir, &wanted, FAILURES_LISTED)?;

    let mut out = String::new();
    let ctrl_labels: Vec<String> = groups
        .first()
        .map(|g| g.controllers.iter().map(|c| c.label.clone()).collect())
        .unwrap_or_default();
    let title = format!(
        "Study {}: {} on {} group{}",
        study.name,
        join_and(&ctrl_labels.iter().map(String::as_str).collect::<Vec<_>>()),
        groups.len(),
        if groups.len() == 1 { "" } else { "s" }
    );
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{t}</title>\n<style>{STYLE}td.num{{white-space:nowrap}}</style>\n</head>\n<body>\n<h1>{t}</h1>\n",
        t = escape_html(&title)
    );
    let count = |st: Status| (0..plan.len()).filter(|k| runs.status(*k) == st).count();
    let (ok, diverged, failed) = (
        count(Status::Ok),
        count(Status::Diverged),
        count(Status::Failed),
    );
    let _ = writeln!(
        out,
        "<p class=\"note\">{} runs: {} cells × {} replicate{}; {ok} ok, {diverged} diverged, \
         {failed} failed. Controllers are ranked by {} [{}] (lower is better); every \
         statement on this page is computed from runs.csv, summary.csv and ranking.csv \
         (docs/studies.md §3).</p>",
        plan.len(),
        plan.cells().len(),
        reps,
        if reps == 1 { "" } else { "s" },
        escape_html(rank_metric.label),
        escape_html(rank_metric.unit)
    );
    // the runs whose gain scheduler never fired (warnings.csv, docs/studies.md §2)
    let warnings_path = dir.join(fractrack_study::warnings::WARNINGS_CSV);
    let (warned, _) =
        fractrack_study::warnings::read(&warnings_path).map_err(|e| ReportError::Csv {
            path: warnings_path.clone(),
            message: e.to_string(),
        })?;
    let idle: Vec<String> = warned
        .iter()
        .filter(|(_, w)| w == fractrack_study::warnings::SCHEDULER_IDLE)
        .map(|(k, _)| k.to_string())
        .collect();
    if !idle.is_empty() {
        let more = if idle.len() > FAILURES_LISTED {
            ", …"
        } else {
            ""
        };
        let _ = writeln!(
            out,
            "<p class=\"note\"><b>{} run{} had a gain scheduler that never fired a rule</b> \
             (run {}{more}; all in warnings.csv): every gain stayed at its output's default, \
             so these were fixed-gain runs, and their metrics are those of that fixed-gain \
             controller.</p>",
            idle.len(),
            if idle.len() == 1 { "" } else { "s" },
            idle[..idle.len().min(FAILURES_LISTED)].join(", ")
        );
    }
    if reps == 1 {
        out.push_str(
            "<p class=\"note\"><b>One replicate per cell:</b> there are no intervals and no \
             tests (they need at least two replicates). The statements below compare single \
             runs; they cannot say whether a difference is more than chance.</p>\n",
        );
    } else {
        let _ = writeln!(
            out,
            "<p class=\"note\">How to read: <i>p_best</i> is the share of replicates in which \
             a controller was best (a shared best split evenly). Differences are paired: the \
             same replicate has the same robot, offsets and noise for every controller. A \
             difference is one <i>this data supports</i> when its 95 % t-interval excludes 0 \
             and its two-sided Wilcoxon signed-rank p-value, Holm-adjusted within the group, \
             is below {ALPHA}; otherwise the controllers are <i>not distinguishable</i> with \
             this data.</p>"
        );
        if reps < 6 {
            let _ = writeln!(
                out,
                "<p class=\"note\"><b>{reps} replicates:</b> the smallest two-sided Wilcoxon \
                 p-value of {reps} paired differences (without ties) is 2/2<sup>{reps}</sup> = {}, not below \
                 {ALPHA}: no difference can be called supported with this few replicates (6 or \
                 more are needed).</p>",
                2.0 / f64::from(1u32 << reps.min(31))
            );
        }
    }

    // setup
    out.push_str("<h2>The study</h2>\n<table>\n");
    let row = |out: &mut String, k: &str, v: &str| {
        let _ = writeln!(
            out,
            "<tr><th>{}</th><td>{}</td></tr>",
            escape_html(k),
            escape_html(v)
        );
    };
    row(&mut out, "name", &study.name);
    row(&mut out, "seed", &study.seed.to_string());
    row(&mut out, "replicates", &reps.to_string());
    row(&mut out, "rank_by", &study.rank_by);
    row(&mut out, "timeseries", study.timeseries.as_str());
    if let Some(base) = &study.base {
        row(
            &mut out,
            "base",
            &base
                .file_name()
                .map_or(String::new(), |f| f.to_string_lossy().into_owned()),
        );
    }
    for g in &study.grid {
        row(
            &mut out,
            &format!("[grid] {}", g.key),
            &g.values
                .iter()
                .map(|v| short_value(&fractrack_study::record::value_text(v)))
                .collect::<Vec<_>>()
                .join(", "),
        );
    }
    for r in &study.random {
        row(
            &mut out,
            &format!("[random] {}", r.key),
            &dist_text(&r.dist),
        );
    }
    out.push_str("</table>\n");
    if listed.failure_count > 0 {
        let _ = writeln!(
            out,
            "<h2>Runs that are not ok</h2>\n<p>{} run(s) diverged or failed (failures.csv); \
             they rank after every finite value and count in n_failed. The first {}:</p>\n\
             <table>\n<tr><th>run</th><th>status</th><th>message</th></tr>",
            listed.failure_count,
            listed.failures.len()
        );
        for (r, s, m) in &listed.failures {
            let _ = writeln!(
                out,
                "<tr><td class=\"num\">{}</td><td>{}</td><td>{}</td></tr>",
                escape_html(r),
                escape_html(s),
                escape_html(m)
            );
        }
        out.push_str("</table>\n");
    }

    // the paper's claims, overview
    let case = |g| GroupCase {
        group: g,
        runs: &runs,
        replicates: reps,
    };
    let claims: Vec<Vec<Option<ClaimInCase>>> = PAPER_CLAIMS
        .iter()
        .map(|claim| {
            groups
                .iter()
                .map(|g| has_paper_controllers(&case(g)).then(|| check(claim, &case(g))))
                .collect()
        })
        .collect();
    if claims.iter().flatten().any(Option::is_some) {
        out.push_str(
            "<h2>The paper's claims under these conditions</h2>\n<table>\n<tr><th>claim \
             (paper)</th><th>in this study</th></tr>\n",
        );
        for (claim, per) in PAPER_CLAIMS.iter().zip(&claims) {
            let checked: Vec<(String, Verdict)> = groups
                .iter()
                .zip(per)
                .filter_map(|(g, c)| c.as_ref().map(|c| (g.title(), c.verdict)))
                .collect();
            let verdict =
                |v: Verdict| format!("<span class=\"{}\">{}</span>", verdict_class(v), v.as_str());
            let _ = writeln!(
                out,
                "<tr><td>{}<br><span class=\"note\">{}</span></td><td>{}</td></tr>",
                escape_html(claim.claim),
                escape_html(claim.source),
                tally(&checked, verdict, escape_html)
            );
        }
        let _ = writeln!(
            out,
            "</table>\n<p class=\"note\">A comparison supports a claim when the paired \
             difference favours the claimed controller {}. A claim holds in a group when every \
             comparison supports it, does not hold when one contradicts it, and is not shown \
             otherwise. Details per group below.</p>",
            if reps == 1 {
                "(one replicate: the sign of the one difference decides, without a test)".to_owned()
            } else {
                format!(
                    "with a 95 % interval excluding 0 and a Wilcoxon p-value, Holm-adjusted over \
                     the claim's comparisons in the group, below {ALPHA}"
                )
            }
        );
    }

    for (gi, g) in groups.iter().enumerate() {
        let slug = g.slug();
        let gdir = figures_dir.join(&slug);
        let _ = writeln!(out, "<h2>{}</h2>", escape_html(&g.title()));
        let rows: Vec<&RankingRow> = ranking.iter().filter(|r| r.group == g.index).collect();
        group_ranking(&mut out, stats, &runs, reps, g, &rows, rank_metric);

        // distributions
        if reps >= 2 {
            let samples: Vec<DistributionSample> = g
                .controllers
                .iter()
                .enumerate()
                .map(|(i, c)| {
                    let mut sorted: Vec<f64> = (0..reps)
                        .filter_map(|r| runs.present(c.cell as u64 * reps + r, rank_key))
                        .collect();
                    sorted.sort_by(f64::total_cmp);
                    DistributionSample {
                        label: c.label.clone(),
                        style: series_style(&c.id, i),
                        sorted,
                        runs: reps as usize,
                    }
                })
                .collect();
            out.push_str(&format!(
                "<h3>Distribution of {} over the replicates</h3>\n",
                escape_html(rank_metric.label)
            ));
            for kind in [DistributionKind::Box, DistributionKind::Ecdf] {
                let fig = DistributionFigure {
                    stem: format!("{}-{}", rank_key, kind.suffix()),
                    title: format!(
                        "{}: {} per controller, {} replicates{}",
                        g.title(),
                        rank_metric.label,
                        reps,
                        match kind {
                            DistributionKind::Box => "",
                            DistributionKind::Ecdf => ", ECDF",
                        }
                    ),
                    axis: format!("{} [{}]", rank_metric.label, rank_metric.unit),
                    kind,
                    samples: samples.clone(),
                };
                let svg = write_distribution(&fig, &gdir, opts.figures.png)?;
                files.push(gdir.join(format!("{}.svg", fig.stem)));
                if opts.figures.png {
                    files.push(gdir.join(format!("{}.png", fig.stem)));
                }
                let caption = match kind {
                    DistributionKind::Box => "Box: quartiles; thick line: median; whiskers: 5 % \
                         and 95 % percentiles; dots: runs beyond them; cross: mean."
                        .to_owned(),
                    DistributionKind::Ecdf => "ECDF: the share of the controller's runs with a \
                         value ≤ x (runs that are not ok have no value: the curve stays below \
                         1 by their share)."
                        .to_owned(),
                };
                figure_html(
                    &mut out,
                    &Inline {
                        caption,
                        file: format!("figures/{slug}/{}.svg", fig.stem),
                        svg,
                    },
                );
            }
        }

        if g.torque_limit().is_some() {
            torque_section(&mut out, stats, &runs, reps, g);
        }
        if reps >= WORST_MIN_REPLICATES {
            worst_section(&mut out, stats, plan, g, &worst[gi], &listed, rank_metric);
        }
        if has_paper_controllers(&case(g)) {
            out.push_str("<h3>The paper's claims here</h3>\n<table>\n<tr><th>claim</th><th>verdict</th><th>evidence</th></tr>\n");
            for (claim, per) in PAPER_CLAIMS.iter().zip(&claims) {
                let Some(Some(c)) = per.get(gi) else { continue };
                claim_row(&mut out, claim.claim, c.verdict, &c.finding, &c.details);
            }
            out.push_str("</table>\n");
        }

        // the representative runs, and one replicate's paper figures
        let fopts = FigureOptions {
            torque_reference: g.torque_limit(),
            ..opts.figures.clone()
        };
        let reps_runs: Vec<Option<u64>> = g
            .controllers
            .iter()
            .map(|c| stats.representative().get(c.cell).copied().flatten())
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
            &gdir,
            &format!("figures/{slug}"),
            &fopts,
            &heading,
            &note,
            &mut files,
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
                &mut files,
            )?;
        }
    }
    out.push_str("</body>\n</html>\n");
    let html = dir.join(crate::REPORT_FILE);
    fractrack_results::writer::write_file(&html, out.as_bytes())?;
    Ok(StudyReportFiles {
        html,
        figures: files,
    })
}

/// The ranking table and one sentence per controller against the best.
fn group_ranking(
    out: &mut String,
    stats: &StudyStats<'_>,
    runs: &RunTable,
    reps: u64,
    g: &Group,
    rows: &[&RankingRow],
    m: &Metric,
) {
    let _ = writeln!(
        out,
        "<table>\n<tr><th>controller</th><th>mean rank</th><th>p_best</th><th>{l} mean \
         [{u}], 95 % CI</th><th>{l} median</th><th>n (not ok)</th><th>difference to the best \
         [{u}], 95 % CI</th><th>Wilcoxon p</th><th>Holm</th></tr>",
        l = escape_html(m.label),
        u = escape_html(m.unit)
    );
    let best = rows
        .iter()
        .find(|r| r.rank.is_best)
        .and_then(|r| g.controllers.get(r.controller));
    for r in rows {
        let Some(c) = g.controllers.get(r.controller) else {
            continue;
        };
        let s = summary_of(stats, c.cell, m.key);
        let mean = s.and_then(|s| s.summary.mean).map_or("–".to_owned(), |v| {
            estimate(
                v,
                s.and_then(|s| s.summary.ci95_low),
                s.and_then(|s| s.summary.ci95_high),
                "",
            )
            .replace(", 95 % CI ", " ")
        });
        let median = s
            .and_then(|s| s.summary.median)
            .map_or("–".to_owned(), |v| quantity(v, ""));
        let rk = &r.rank;
        let diff = if rk.is_best {
            "best".to_owned()
        } else {
            rk.mean_diff_vs_best.map_or("–".to_owned(), |d| {
                estimate(d, rk.diff_ci95_low, rk.diff_ci95_high, "").replace(", 95 % CI ", " ")
            })
        };
        let _ = writeln!(
            out,
            "<tr><td{} title=\"{}\">{}</td><td class=\"num\">{:.2}</td><td class=\"num\">{}</td><td \
             class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{} ({})</td><td \
             class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>",
            if rk.is_best { " class=\"best\"" } else { "" },
            escape_html(&c.axis),
            escape_html(&c.label),
            rk.mean_rank,
            percent(rk.p_best),
            escape_html(&mean),
            escape_html(&median),
            s.map_or(0, |s| s.summary.n),
            s.map_or(0, |s| s.n_failed),
            escape_html(&diff),
            p_cell(rk.wilcoxon_p),
            p_cell(rk.wilcoxon_p_holm)
        );
    }
    out.push_str("</table>\n");
    let Some(best) = best else {
        return;
    };
    let valued = g
        .controllers
        .iter()
        .any(|c| summary_of(stats, c.cell, m.key).is_some_and(|s| s.summary.n > 0));
    if !valued {
        let _ = writeln!(
            out,
            "<p>No run of this group is ok with a value of {}: nothing to rank.</p>",
            escape_html(m.label)
        );
        return;
    }
    out.push_str("<ul>\n");
    let best_rank = rows
        .iter()
        .find(|r| r.rank.is_best)
        .map_or(0.0, |r| r.rank.mean_rank);
    let tied: Vec<&str> = rows
        .iter()
        .filter(|r| !r.rank.is_best && r.rank.mean_rank == best_rank)
        .filter_map(|r| g.controllers.get(r.controller).map(|c| c.label.as_str()))
        .collect();
    let _ = writeln!(
        out,
        "<li>{} has the lowest mean rank by {}{}.</li>",
        escape_html(&best.label),
        escape_html(m.label),
        if tied.is_empty() {
            String::new()
        } else {
            escape_html(&format!(
                ", tied with {} (the tie goes to the lower mean value, then the name)",
                join_and(&tied)
            ))
        }
    );
    for r in rows.iter().filter(|r| !r.rank.is_best) {
        let Some(c) = g.controllers.get(r.controller) else {
            continue;
        };
        let _ = writeln!(
            out,
            "<li>{}</li>",
            escape_html(&versus(best, c, r, runs, reps, g, m))
        );
    }
    out.push_str("</ul>\n");
}

/// A p-value in a table cell: `0.002`, `< 0.001`, `–`.
fn p_cell(p: Option<f64>) -> String {
    match p {
        None => "–".to_owned(),
        p => p_text(p)
            .trim_start_matches("p ")
            .trim_start_matches("= ")
            .to_owned(),
    }
}

/// "B is better than C on G in 83 % of replicates; mean IAE difference …".
pub(crate) fn versus(
    best: &crate::study_data::GroupController,
    c: &crate::study_data::GroupController,
    r: &RankingRow,
    runs: &RunTable,
    reps: u64,
    g: &Group,
    m: &Metric,
) -> String {
    let case = GroupCase {
        group: g,
        runs,
        replicates: reps,
    };
    let paired = Paired::of(&case, best.cell, c.cell, m.key);
    let rk = &r.rank;
    let on = g.title();
    let (b, o) = (&best.label, &c.label);
    if paired.d.is_empty() {
        return format!(
            "{b} and {o} were never both ok with a value of {} on {on}: no comparison.",
            m.label
        );
    }
    let Some(diff) = rk.mean_diff_vs_best else {
        return format!("{b} and {o}: no paired difference.");
    };
    if reps == 1 {
        let word = if diff > 0.0 {
            "lower"
        } else if diff < 0.0 {
            "higher"
        } else {
            "the same"
        };
        return format!(
            "{b} has a {word} {} than {o} on {on}: difference ({b} − {o}) {}. One replicate: \
             no interval and no test, so this data cannot say whether the difference is more \
             than chance.",
            m.label,
            quantity(-diff, m.unit)
        );
    }
    let share = paired.better_share().unwrap_or(0.0);
    let low = rk.diff_ci95_high.map(|h| -h);
    let high = rk.diff_ci95_low.map(|l| -l);
    let supported = rk.wilcoxon_p_holm.is_some_and(|p| p < ALPHA)
        && (high.is_some_and(|h| h < 0.0) || low.is_some_and(|l| l > 0.0));
    let verdict = if rk.wilcoxon_p_holm.is_none() && diff == 0.0 {
        format!("{b} and {o} have the same {} in every replicate", m.label)
    } else if supported {
        "a difference this data supports".to_owned()
    } else {
        format!("{b} is not distinguishable from {o} with this data")
    };
    format!(
        "{b} is better than {o} on {on} in {} of {} replicates; mean {} difference ({b} − {o}) \
         {}, {} (Wilcoxon, Holm-adjusted): {verdict}.",
        percent(share),
        paired.d.len(),
        m.label,
        estimate(-diff, low, high, m.unit),
        p_text(rk.wilcoxon_p_holm)
    )
}

/// Peak and RMS torque against the limit.
fn torque_section(out: &mut String, stats: &StudyStats<'_>, runs: &RunTable, reps: u64, g: &Group) {
    out.push_str(
        "<h3>Torque used against the limit</h3>\n<table>\n<tr><th>controller</th><th>limit \
         [N·m]</th><th>peak |τ| median</th><th>peak |τ| 95 %</th><th>peak |τ| largest</th>\
         <th>runs reaching the limit</th><th>RMS τ per wheel, median</th></tr>\n",
    );
    let mut sentences = Vec::new();
    for c in &g.controllers {
        let Some(limit) = c.torque_limit else {
            let _ = writeln!(
                out,
                "<tr><td>{}</td><td>none</td><td colspan=\"5\">no torque limit</td></tr>",
                escape_html(&c.label)
            );
            continue;
        };
        let s = summary_of(stats, c.cell, "peak_torque");
        let peaks: Vec<f64> = (0..reps)
            .filter_map(|r| runs.present(c.cell as u64 * reps + r, "peak_torque"))
            .collect();
        let largest = peaks.iter().copied().reduce(f64::max);
        let at = peaks.iter().filter(|p| **p >= AT_LIMIT * limit).count();
        let mut rms: Vec<f64> = match c.duration {
            Some(t) if t > 0.0 => (0..reps)
                .filter_map(|r| runs.present(c.cell as u64 * reps + r, "control_effort"))
                .map(|e| (e / (2.0 * t)).sqrt())
                .collect(),
            _ => Vec::new(),
        };
        rms.sort_by(f64::total_cmp);
        let rms_median = percentile::linear(&rms, 0.5);
        let q = |v: Option<f64>| v.map_or("–".to_owned(), |v| quantity(v, ""));
        let share = if peaks.is_empty() {
            0.0
        } else {
            at as f64 / peaks.len() as f64
        };
        let _ = writeln!(
            out,
            "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td \
             class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{} of {} ({})</td>\
             <td class=\"num\">{}</td></tr>",
            escape_html(&c.label),
            quantity(limit, ""),
            q(s.and_then(|s| s.summary.median)),
            q(s.and_then(|s| s.summary.p95)),
            q(largest),
            at,
            peaks.len(),
            percent(share),
            q(rms_median)
        );
        sentences.push(format!(
            "{}: the commanded torque reaches the {} limit in {} of its ok runs (median peak \
             {}); its RMS torque per wheel is {} of the limit (median {}).",
            c.label,
            quantity(limit, "N·m"),
            percent(share),
            s.and_then(|s| s.summary.median)
                .map_or("–".to_owned(), |v| quantity(v, "N·m")),
            rms_median.map_or("–".to_owned(), |v| percent(v / limit)),
            rms_median.map_or("–".to_owned(), |v| quantity(v, "N·m")),
        ));
    }
    out.push_str("</table>\n<ul>\n");
    for s in sentences {
        let _ = writeln!(out, "<li>{}</li>", escape_html(&s));
    }
    out.push_str(
        "</ul>\n<p class=\"note\">peak |τ| = max over the run of the larger commanded wheel \
         torque (peak_torque: after the controller's own limit, before the drive's clip and \
         any torque noise); RMS τ per wheel = √(control_effort / (2T)) with T the run's \
         duration. A run reaches the limit when its peak is at least 99.9 % of it. The limit \
         is the lower of controller.torque_limit and the drive's standstill torque \
         limits.torque_max (with a torque–speed line the drive gives less as the wheel \
         turns, so a clipped peak lies just under it).</p>\n",
    );
}

/// The worst 5 % of runs: per controller the 95 % percentile and the runs beyond it.
fn worst_section(
    out: &mut String,
    stats: &StudyStats<'_>,
    plan: &Plan,
    g: &Group,
    worst: &[Vec<(u64, f64)>],
    listed: &ListedRows,
    m: &Metric,
) {
    let study = plan.study();
    let _ = writeln!(
        out,
        "<h3>The worst 5 % of runs by {}</h3>\n<ul>",
        escape_html(m.label)
    );
    for (c, beyond) in g.controllers.iter().zip(worst) {
        let s = summary_of(stats, c.cell, m.key);
        let Some(p95) = s.and_then(|s| s.summary.p95) else {
            continue;
        };
        let failed = s.map_or(0, |s| s.n_failed);
        let _ = writeln!(
            out,
            "<li>{}: 95 % of its ok runs have {} ≤ {}; {} run(s) lie beyond{}{}.</li>",
            escape_html(&c.label),
            escape_html(m.label),
            escape_html(&quantity(p95, m.unit)),
            beyond.len(),
            beyond.first().map_or(String::new(), |(k, v)| format!(
                ", up to {} (run {k})",
                escape_html(&quantity(*v, m.unit))
            )),
            if failed > 0 {
                format!("; {failed} run(s) not ok, worse than any value")
            } else {
                String::new()
            }
        );
    }
    // replicates among every controller's worst: the conditions, not a controller
    let mut shared: Vec<u64> = Vec::new();
    if let Some((first, rest)) = worst.split_first() {
        shared = first.iter().map(|(k, _)| k % study.replicates).collect();
        for w in rest {
            shared.retain(|r| w.iter().any(|(k, _)| k % study.replicates == *r));
        }
        shared.sort_unstable();
    }
    if g.controllers.len() > 1 && !shared.is_empty() {
        let _ = writeln!(
            out,
            "<li>Replicate{} {} {} beyond the 95 % percentile for every controller: the              conditions drawn there (below) are hard for all of them.</li>",
            if shared.len() == 1 { "" } else { "s" },
            shared
                .iter()
                .map(u64::to_string)
                .collect::<Vec<_>>()
                .join(", "),
            if shared.len() == 1 { "is" } else { "are" }
        );
    }
    out.push_str("</ul>\n");
    // the runs beyond, with their draws
    let first_random = 3 + study.grid.len();
    let _ = write!(
        out,
        "<div style=\"overflow-x:auto\"><table>\n<tr><th>controller</th><th>run</th>\
         <th>replicate</th><th>{} [{}]</th>",
        escape_html(m.label),
        escape_html(m.unit)
    );
    for r in &study.random {
        let _ = write!(out, "<th>{}</th>", escape_html(&r.key));
    }
    out.push_str("</tr>\n");
    for (c, beyond) in g.controllers.iter().zip(worst) {
        for (k, v) in beyond.iter().take(WORST_LISTED) {
            let _ = write!(
                out,
                "<tr><td>{}</td><td class=\"num\">{k}</td><td class=\"num\">{}</td><td \
                 class=\"num\">{}</td>",
                escape_html(&c.label),
                k % study.replicates,
                escape_html(&quantity(*v, ""))
            );
            let row = listed.runs.get(k);
            for j in 0..study.random.len() {
                let text = row
                    .and_then(|r| r.get(first_random + j))
                    .map_or("", String::as_str);
                // a drawn number to four significant digits (runs.csv has every digit)
                let shown = text
                    .parse::<f64>()
                    .map_or_else(|_| text.to_owned(), |v| quantity(v, ""));
                let _ = write!(out, "<td class=\"num\">{}</td>", escape_html(&shown));
            }
            out.push_str("</tr>\n");
        }
        if beyond.len() > WORST_LISTED {
            let _ = writeln!(
                out,
                "<tr><td>{}</td><td colspan=\"{}\" class=\"note\">and {} more (runs.csv)</td></tr>",
                escape_html(&c.label),
                3 + study.random.len(),
                beyond.len() - WORST_LISTED
            );
        }
    }
    out.push_str("</table></div>\n");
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
                    trajectory: crate::study_data::file_safe(&g.trajectory),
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
