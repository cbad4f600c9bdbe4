//! The torque used against the torque limit, when the group's scenarios set one: peak
//! (median, 95 % percentile, largest, share of runs at the limit) and RMS per wheel,
//! `√(control_effort / (2T))`.

use std::fmt::Write as _;

use fractrack_results::metric;
use fractrack_results::stats::percentile;
use fractrack_results::study::{RunTable, StudyResults};

use super::{AT_LIMIT, Group, Page, summary_of};
use crate::html::escape_html;
use crate::study_text::{percent, quantity};

/// The section of group `g`.
pub(super) fn section(page: &Page<'_>, g: &Group) -> String {
    let mut out = String::new();
    torque_section(&mut out, page.results, &page.results.runs, page.reps(), g);
    out
}

/// Peak and RMS torque against the limit.
fn torque_section(out: &mut String, results: &StudyResults, runs: &RunTable, reps: u64, g: &Group) {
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
        let s = summary_of(results, c.cell, &metric::PEAK_TORQUE);
        let peaks: Vec<f64> = (0..reps)
            .filter_map(|r| runs.present(c.cell as u64 * reps + r, &metric::PEAK_TORQUE))
            .collect();
        let largest = peaks.iter().copied().reduce(f64::max);
        let at = peaks.iter().filter(|p| **p >= AT_LIMIT * limit).count();
        let mut rms: Vec<f64> = match c.duration {
            Some(t) if t > 0.0 => (0..reps)
                .filter_map(|r| runs.present(c.cell as u64 * reps + r, &metric::CONTROL_EFFORT))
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
