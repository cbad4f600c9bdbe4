//! The worst 5 % of runs (20 or more replicates): per controller its 95 % percentile of
//! `rank_by` and the runs beyond it, with their random draws.

use std::fmt::Write as _;

use fractrack_results::metric::Metric;
use fractrack_results::study::StudyResults;
use fractrack_results::study_dir::ListedRows;

use super::{Group, Page, WORST_LISTED, WORST_MIN_REPLICATES, summary_of};
use crate::html::escape_html;
use crate::study_text::quantity;

/// The runs beyond each controller's 95 % percentile, per group and controller.
pub(super) type Worst = Vec<Vec<Vec<(u64, f64)>>>;

/// Per group and controller the runs beyond the 95 % percentile of `rank_by` (worst first),
/// and the runs whose rows the report lists (ascending).
pub(super) fn worst_runs(page: &Page<'_>) -> (Worst, Vec<u64>) {
    let (results, reps, rank_metric) = (page.results, page.reps(), page.rank_metric());
    let runs = &results.runs;
    // the runs listed as the worst 5 %, per (group, controller)
    let mut worst: Worst = Vec::new();
    let mut wanted: Vec<u64> = Vec::new();
    for g in &page.groups {
        let mut per = Vec::new();
        for c in &g.controllers {
            let mut beyond = Vec::new();
            if reps >= WORST_MIN_REPLICATES
                && let Some(p95) =
                    summary_of(results, c.cell, rank_metric).and_then(|r| r.summary.p95)
            {
                beyond = (0..reps)
                    .map(|r| c.cell as u64 * reps + r)
                    .filter_map(|k| runs.present(k, rank_metric).map(|v| (k, v)))
                    .filter(|(_, v)| *v > p95)
                    .collect();
                beyond.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
                wanted.extend(beyond.iter().take(WORST_LISTED).map(|(k, _)| *k));
            }
            per.push(beyond);
        }
        worst.push(per);
    }
    wanted.sort_unstable();
    wanted.dedup();

    (worst, wanted)
}

/// The section of group `g`: the percentile per controller, the replicates hard for all, the
/// runs beyond with their draws.
pub(super) fn section(
    page: &Page<'_>,
    g: &Group,
    worst: &[Vec<(u64, f64)>],
    listed: &ListedRows,
) -> String {
    let mut out = String::new();
    worst_section(&mut out, page.results, g, worst, listed, page.rank_metric());
    out
}

/// The worst 5 % of runs: per controller the 95 % percentile and the runs beyond it.
fn worst_section(
    out: &mut String,
    results: &StudyResults,
    g: &Group,
    worst: &[Vec<(u64, f64)>],
    listed: &ListedRows,
    m: &Metric,
) {
    let study = &results.study;
    let _ = writeln!(
        out,
        "<h3>The worst 5 % of runs by {}</h3>\n<ul>",
        escape_html(m.label)
    );
    for (c, beyond) in g.controllers.iter().zip(worst) {
        let s = summary_of(results, c.cell, m);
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
