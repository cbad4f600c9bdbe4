//! The ranking of a group by `rank_by`, and one sentence per controller against the best.

use std::fmt::Write as _;

use fractrack_results::metric::Metric;
use fractrack_results::stats::verdict::{Verdict, judge};
use fractrack_results::study::{RankingRow, RunTable, StudyResults};

use super::{Group, GroupController, Page, summary_of};
use crate::analysis::join_and;
use crate::claims::{GroupCase, Paired};
use crate::html::escape_html;
use crate::study_text::{estimate, p_text, p_words, percent, quantity};

/// The section of group `g`.
pub(super) fn section(page: &Page<'_>, g: &Group) -> String {
    let rows: Vec<&RankingRow> = page
        .results
        .ranking
        .iter()
        .filter(|r| r.group == g.index)
        .collect();
    let mut out = String::new();
    group_ranking(
        &mut out,
        page.results,
        &page.results.runs,
        page.reps(),
        g,
        &rows,
        page.rank_metric(),
    );
    out
}

/// The ranking table and one sentence per controller against the best.
fn group_ranking(
    out: &mut String,
    results: &StudyResults,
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
        let s = summary_of(results, c.cell, m);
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
        .any(|c| summary_of(results, c.cell, m).is_some_and(|s| s.summary.n > 0));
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
    // the group's controllers against the best: one family of the one rule
    let case = GroupCase {
        group: g,
        runs,
        replicates: reps,
    };
    let others: Vec<(&GroupController, Paired)> = rows
        .iter()
        .filter(|r| !r.rank.is_best)
        .filter_map(|r| g.controllers.get(r.controller))
        .map(|c| (c, Paired::of(&case, best.cell, c.cell, m.key)))
        .collect();
    let verdicts = judge(
        &others
            .iter()
            .map(|(_, p)| p.evidence.clone())
            .collect::<Vec<_>>(),
    );
    for ((c, paired), v) in others.iter().zip(&verdicts) {
        let _ = writeln!(
            out,
            "<li>{}</li>",
            escape_html(&versus(best, c, paired, v, reps, g, m))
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

/// "B is better than C on G in 83 % of replicates; mean IAE difference …", in the words of
/// the comparison's verdict `v` (of the one rule, judged with the group's other comparisons).
pub(crate) fn versus(
    best: &GroupController,
    c: &GroupController,
    paired: &Paired,
    v: &Verdict,
    reps: u64,
    g: &Group,
    m: &Metric,
) -> String {
    let e = &paired.evidence;
    let on = g.title();
    let (b, o) = (&best.label, &c.label);
    let Some(diff) = e.interval.mean else {
        return format!(
            "{b} and {o} were never both ok with a value of {} on {on}: no comparison.",
            m.label
        );
    };
    // the differences are `o − b`: positive where the best is lower
    let word = |d: f64| {
        if d > 0.0 {
            "lower"
        } else if d < 0.0 {
            "higher"
        } else {
            "the same"
        }
    };
    if reps == 1 {
        return format!(
            "{b} has a {} {} than {o} on {on}: difference ({b} − {o}) {}. One replicate: \
             no interval and no test, so this data cannot say whether the difference is more \
             than chance.",
            word(diff),
            m.label,
            quantity(-diff, m.unit)
        );
    }
    let n = e.d.len();
    match v {
        Verdict::NoPairs => {
            return format!(
                "{b} and {o} were never both ok with a value of {} on {on}: no comparison.",
                m.label
            );
        }
        Verdict::Identical => {
            return format!(
                "{b} and {o} have the same {} on {on} in every one of {n} replicates: no \
                 difference.",
                m.label
            );
        }
        Verdict::Deterministic { difference } => {
            return format!(
                "{b} has a {} {} than {o} on {on}, by the same {} in each of {n} replicates \
                 ({b} − {o}): {}.",
                word(*difference),
                m.label,
                quantity(-difference, m.unit),
                v.reason()
            );
        }
        _ => {}
    }
    let share = paired.better_share().unwrap_or(0.0);
    let low = e.interval.high.map(|h| -h);
    let high = e.interval.low.map(|l| -l);
    let verdict = match v {
        Verdict::Supported { .. } => v.reason(),
        Verdict::TooFew { .. } => {
            format!(
                "{b} is not distinguishable from {o} with this data ({})",
                v.reason()
            )
        }
        _ => format!("{b} is not distinguishable from {o} with this data"),
    };
    format!(
        "{b} is better than {o} on {on} in {} of {n} replicates; mean {} difference ({b} − {o}) \
         {}, {}: {verdict}.",
        percent(share),
        m.label,
        estimate(-diff, low, high, m.unit),
        p_words(e, v)
    )
}
