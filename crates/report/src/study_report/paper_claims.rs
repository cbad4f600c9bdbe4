//! Whether the paper's claims hold: an overview over the groups, and per group.

use std::fmt::Write as _;

use fractrack_results::stats::verdict::MIN_NONZERO;

use super::{ALPHA, Group, PAPER_CLAIMS, Page};
use crate::claims::{ClaimInCase, GroupCase, Verdict, check, has_paper_controllers, tally};
use crate::html::{claim_row, escape_html, verdict_class};

/// Each claim's check per group (`None` where the group lacks the paper's controllers).
pub(super) type Claims = Vec<Vec<Option<ClaimInCase>>>;

fn case<'a>(page: &'a Page<'_>, g: &'a Group) -> GroupCase<'a> {
    GroupCase {
        group: g,
        runs: &page.results.runs,
        replicates: page.reps(),
    }
}

/// Every claim checked in every group with the paper's controllers.
pub(super) fn check_groups(page: &Page<'_>) -> Claims {
    let groups = &page.groups;
    let case = |g| case(page, g);
    PAPER_CLAIMS
        .iter()
        .map(|claim| {
            groups
                .iter()
                .map(|g| has_paper_controllers(&case(g)).then(|| check(claim, &case(g))))
                .collect()
        })
        .collect()
}

/// The claims over all groups.
pub(super) fn overview(page: &Page<'_>, claims: &Claims) -> String {
    let (groups, reps) = (&page.groups, page.reps());
    let mut out = String::new();
    if claims.iter().flatten().any(Option::is_some) {
        out.push_str(
            "<h2>The paper's claims under these conditions</h2>\n<table>\n<tr><th>claim \
             (paper)</th><th>in this study</th></tr>\n",
        );
        for (claim, per) in PAPER_CLAIMS.iter().zip(claims) {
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
                    "and the data supports it: at least {MIN_NONZERO} non-zero differences, a \
                     95 % interval excluding 0 and a signed-rank p-value (exact where ties or \
                     zeros make the normal approximation unreliable), Holm-adjusted over the \
                     claim's comparisons in the group, below {ALPHA}; where the replicates are \
                     identical the deterministic difference decides by its sign, without a test"
                )
            }
        );
    }

    out
}

/// The claims in group `g` (the `gi`-th).
pub(super) fn here(page: &Page<'_>, g: &Group, gi: usize, claims: &Claims) -> String {
    let mut out = String::new();
    if has_paper_controllers(&case(page, g)) {
        out.push_str("<h3>The paper's claims here</h3>\n<table>\n<tr><th>claim</th><th>verdict</th><th>evidence</th></tr>\n");
        for (claim, per) in PAPER_CLAIMS.iter().zip(claims) {
            let Some(Some(c)) = per.get(gi) else { continue };
            claim_row(&mut out, claim.claim, c.verdict, &c.finding, &c.details);
        }
        out.push_str("</table>\n");
    }

    out
}
