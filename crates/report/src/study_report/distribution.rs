//! The distribution of `rank_by` per controller over the replicates: box plot and ECDF (two
//! or more replicates).

use std::path::{Path, PathBuf};

use super::{Group, Inline, Page, figure_html};
use crate::ReportError;
use crate::distribution_plot::{
    DistributionFigure, DistributionKind, DistributionSample, write_distribution,
};
use crate::html::escape_html;
use crate::palette::series_style;

/// The section of group `g`, its figures under `gdir` (`figures/<slug>`), added to `files`.
pub(super) fn section(
    page: &Page<'_>,
    g: &Group,
    slug: &str,
    gdir: &Path,
    files: &mut Vec<PathBuf>,
) -> Result<String, ReportError> {
    let (reps, rank_metric, opts) = (page.reps(), page.rank_metric(), page.opts);
    let (runs, rank_key) = (&page.results.runs, rank_metric.key);
    let mut out = String::new();
    // distributions
    if reps >= 2 {
        let samples: Vec<DistributionSample> = g
            .controllers
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let mut sorted: Vec<f64> = (0..reps)
                    .filter_map(|r| runs.present(c.cell as u64 * reps + r, rank_metric))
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
            let svg = write_distribution(&fig, gdir, opts.figures.png)?;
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

    Ok(out)
}
