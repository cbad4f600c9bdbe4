//! The self-contained `report.html`: the setup, the table, what it shows (computed), the
//! paper's claims checked, the peak torques against an actuator, and the figures inline as
//! SVG, and any further sections (the scheduler's pictures, the animations with their small
//! inline scripts). The page loads nothing: no external scripts, no style sheets, no images
//! by URL.

use std::fmt::Write as _;

use crate::analysis::{Findings, TorqueFinding, Verdict};
use crate::figures::RenderedFigure;
use fractrack_results::metric::{METRICS, Metric};

use crate::model::{Comparison, controller_label};
use crate::table::{TABLE_COLUMNS, format_cell, format_value, marked_best};

/// Escapes text for HTML element content and attribute values.
///
/// # Example
/// ```
/// assert_eq!(fractrack_report::escape_html("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
/// ```
pub fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for ch in text.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            // XML 1.0 allows no other control character (a page and its SVGs stay well-formed)
            c if c.is_control() && !matches!(c, '\t' | '\n' | '\r') => {
                out.extend(c.escape_unicode())
            }
            c => out.push(c),
        }
    }
    out
}

/// Text for HTML with Markdown's inline code: each pair of backticks becomes `<code>…</code>`,
/// everything HTML-escaped; a backtick without a partner stays as it is.
///
/// # Example
/// ```
/// assert_eq!(
///     fractrack_report::inline_code("profile `a<b` and ` alone"),
///     "profile <code>a&lt;b</code> and ` alone"
/// );
/// ```
pub fn inline_code(text: &str) -> String {
    let parts: Vec<&str> = text.split('`').collect();
    // parts at odd indexes are inside a pair; an odd count of backticks leaves the last
    // one unpaired
    let paired = if parts.len() % 2 == 1 {
        parts.len()
    } else {
        parts.len() - 1
    };
    let mut out = String::with_capacity(text.len() + 16);
    for (i, part) in parts.iter().enumerate() {
        if i >= paired {
            out.push('`');
            out.push_str(&escape_html(part));
        } else if i % 2 == 1 {
            out.push_str("<code>");
            out.push_str(&escape_html(part));
            out.push_str("</code>");
        } else {
            out.push_str(&escape_html(part));
        }
    }
    out
}

/// An SVG document made fit for inlining in HTML: no XML declaration, no namespace URL
/// (HTML5 parses inline `<svg>` without it).
pub(crate) fn inline_svg(svg: &str) -> String {
    let body = match svg.find("<svg") {
        Some(i) => &svg[i..],
        None => svg,
    };
    body.replacen(" xmlns=\"http://www.w3.org/2000/svg\"", "", 1)
}

pub(crate) const STYLE: &str = "body{font-family:sans-serif;max-width:1100px;margin:1em auto;padding:0 1em;\
color:#222;line-height:1.4}h1{font-size:1.6em}h2{margin-top:1.6em;border-bottom:1px solid #ccc}\
table{border-collapse:collapse;margin:0.6em 0}th,td{border:1px solid #ccc;padding:3px 8px;\
text-align:left;vertical-align:top}td.num{text-align:right;font-variant-numeric:tabular-nums}\
td.best{font-weight:bold;background:#e8f4e8}.holds{color:#1a7f1a;font-weight:bold}\
.fails{color:#b22222;font-weight:bold}.undecided{color:#886600;font-weight:bold}\
figure{margin:1em 0}figure svg{max-width:100%;height:auto}figcaption{font-size:0.9em;color:#555}\
.note{color:#555;font-size:0.9em}tr.incomplete td{color:#999}div.wide{overflow-x:auto;max-width:100%}";

/// One row of a claims table (claim, verdict, evidence with its details as a list), the same in
/// `paper`'s report and the study report.
pub(crate) fn claim_row(
    out: &mut String,
    claim: &str,
    verdict: Verdict,
    finding: &str,
    details: &[String],
) {
    let _ = write!(
        out,
        "<tr><td>{}</td><td><span class=\"{}\">{}</span></td><td>{}",
        escape_html(claim),
        verdict_class(verdict),
        escape_html(verdict.as_str()),
        escape_html(finding)
    );
    if !details.is_empty() {
        out.push_str("<ul>");
        for d in details {
            let _ = write!(out, "<li>{}</li>", escape_html(d));
        }
        out.push_str("</ul>");
    }
    out.push_str("</td></tr>\n");
}

pub(crate) fn verdict_class(v: Verdict) -> &'static str {
    match v {
        Verdict::Holds => "holds",
        Verdict::Fails => "fails",
        Verdict::Undecided => "undecided",
    }
}

/// A metrics table, in a container that scrolls sideways when the table is wider than the
/// page (the all-metrics table is).
fn metrics_table(out: &mut String, c: &Comparison, columns: &[Metric]) {
    out.push_str("<div class=\"wide\"><table>\n<tr><th>trajectory</th><th>controller</th>");
    for col in columns {
        let _ = write!(
            out,
            "<th>{} [{}]</th>",
            escape_html(col.label),
            escape_html(col.unit)
        );
    }
    out.push_str("</tr>\n");
    for traj in c.trajectories() {
        let best: Vec<Vec<&str>> = columns
            .iter()
            .map(|col| marked_best(c, traj, col.key))
            .collect();
        for run in c.runs_of(traj) {
            let class = if run.incomplete.is_some() {
                " class=\"incomplete\""
            } else {
                ""
            };
            let _ = write!(
                out,
                "<tr{class}><td>{}</td><td>{}{}</td>",
                escape_html(traj),
                escape_html(controller_label(&run.controller)),
                if run.incomplete.is_some() {
                    " (incomplete)"
                } else {
                    ""
                }
            );
            for (col, best) in columns.iter().zip(&best) {
                let is_best = best.contains(&run.controller.as_str());
                let cell = escape_html(&format_cell(run.metrics.get(col.key), col));
                if is_best {
                    let _ = write!(out, "<td class=\"num best\">{cell}*</td>");
                } else {
                    let _ = write!(out, "<td class=\"num\">{cell}</td>");
                }
            }
            out.push_str("</tr>\n");
        }
    }
    out.push_str("</table></div>\n");
}

/// The whole page.
pub fn render_html(c: &Comparison, findings: &Findings, figures: &[RenderedFigure]) -> String {
    render_html_with(c, findings, figures, "")
}

/// The whole page with further sections (HTML, e.g. the scheduler's pictures and the
/// animations) after the figures.
pub fn render_html_with(
    c: &Comparison,
    findings: &Findings,
    figures: &[RenderedFigure],
    sections: &str,
) -> String {
    let mut out = String::new();
    out.push_str(&head(c));
    out.push_str(&summary_section(findings));
    out.push_str(&claims_section(findings));
    out.push_str(&incomplete_section(findings));
    out.push_str(&setup_section(c));
    out.push_str(&metrics_section(c));
    if let Some(tf) = &findings.torque {
        out.push_str(&torque_section(tf));
    }
    out.push_str(&figures_section(c, figures));
    out.push_str(sections);
    out.push_str(DEFINITIONS);
    out.push_str("</body>\n</html>\n");
    out
}

/// The page's head, its title (the setup's, else "Controller comparison") and what the runs
/// are.
fn head(c: &Comparison) -> String {
    let mut out = String::new();
    let title = if c.setup.title.is_empty() {
        "Controller comparison".to_string()
    } else {
        c.setup.title.clone()
    };
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{}</h1>\n",
        escape_html(&title),
        escape_html(&title)
    );
    let _ = writeln!(
        out,
        "<p class=\"note\">{} runs: {} trajectories × {} controllers. Every statement on this page \
         is computed from these runs' metrics; lower is better for every metric.</p>",
        c.runs.len(),
        c.trajectories().len(),
        c.controllers().len()
    );
    out
}

/// What the simulation shows, as a list.
fn summary_section(findings: &Findings) -> String {
    let mut out = String::new();
    out.push_str("<h2>What the simulation shows</h2>\n<ul>\n");
    for s in &findings.summary {
        let _ = writeln!(out, "<li>{}</li>", escape_html(s));
    }
    out.push_str("</ul>\n");
    out
}

/// The paper's claims checked, as a table.
fn claims_section(findings: &Findings) -> String {
    let mut out = String::new();
    out.push_str(
        "<h2>The paper's claims in these results</h2>\n<table>\n<tr><th>claim (paper)</th>\
         <th>in this simulation</th><th>evidence</th></tr>\n",
    );
    for k in &findings.claims {
        claim_row(&mut out, &k.claim, k.verdict, &k.finding, &k.details);
    }
    out.push_str("</table>\n");
    out
}

/// The incomplete runs and why (empty if every run completed).
fn incomplete_section(findings: &Findings) -> String {
    let mut out = String::new();
    if !findings.incomplete.is_empty() {
        out.push_str("<h2>Incomplete runs</h2>\n<ul>\n");
        for (t, ctrl, why) in &findings.incomplete {
            let _ = writeln!(
                out,
                "<li>{} / {}: {}</li>",
                escape_html(t),
                escape_html(controller_label(ctrl)),
                escape_html(why)
            );
        }
        out.push_str("</ul>\n");
    }
    out
}

/// The setup's key/value entries, as a table.
fn setup_section(c: &Comparison) -> String {
    let mut out = String::new();
    out.push_str("<h2>Setup</h2>\n");
    if c.setup.entries.is_empty() {
        out.push_str("<p>No setup was recorded.</p>\n");
    } else {
        out.push_str("<table>\n");
        for (k, v) in &c.setup.entries {
            let _ = writeln!(
                out,
                "<tr><th>{}</th><td>{}</td></tr>",
                inline_code(k),
                inline_code(v)
            );
        }
        out.push_str("</table>\n");
    }
    out
}

/// The table's metrics, and every metric folded away.
fn metrics_section(c: &Comparison) -> String {
    let mut out = String::new();
    out.push_str(
        "<h2>Metrics</h2>\n<p>* and bold: lowest (best) per trajectory, where there is a difference; \"never\" ranks last; \
         incomplete runs are not ranked.</p>\n",
    );
    metrics_table(&mut out, c, &TABLE_COLUMNS);
    out.push_str("<details><summary>All metrics</summary>\n");
    metrics_table(&mut out, c, &METRICS);
    out.push_str("</details>\n");
    out
}

/// The peak torques against the actuator: the statements, the reference and the table.
fn torque_section(tf: &TorqueFinding) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<h2>Peak torques and the actuator: {}</h2>",
        escape_html(&tf.actuator.name)
    );
    out.push_str("<ul>\n");
    for s in &tf.statements {
        let _ = writeln!(out, "<li>{}</li>", escape_html(s));
    }
    out.push_str("</ul>\n");
    let _ = writeln!(
        out,
        "<p><strong>Reference:</strong> {} N·m per wheel sustained{}. {}</p>",
        escape_html(&format_value(tf.actuator.continuous_torque)),
        tf.actuator.stall_torque.map_or(String::new(), |s| format!(
            ", {} N·m stall",
            escape_html(&format_value(s))
        )),
        inline_code(&tf.actuator.source)
    );
    out.push_str(&torque_table(tf));
    out
}

/// The peak torque of every run and its ratio to the actuator's (and its stall torque).
fn torque_table(tf: &TorqueFinding) -> String {
    let mut out = String::new();
    out.push_str(
        "<table>\n<tr><th>trajectory</th><th>controller</th><th>peak |τ| [N·m]</th>\
         <th>peak / reference</th>",
    );
    let has_stall = tf.actuator.stall_torque.is_some();
    if has_stall {
        out.push_str("<th>peak / stall</th>");
    }
    out.push_str("</tr>\n");
    for r in &tf.rows {
        let _ = write!(
            out,
            "<tr><td>{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>",
            escape_html(&r.trajectory),
            escape_html(controller_label(&r.controller)),
            r.peak_torque.map_or("n/a".to_string(), format_value),
            r.ratio_continuous.map_or("n/a".to_string(), format_value)
        );
        if has_stall {
            let _ = write!(
                out,
                "<td class=\"num\">{}</td>",
                r.ratio_stall.map_or("n/a".to_string(), format_value)
            );
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</table>\n");
    out
}

/// Every trajectory's figures inline, in the order they were drawn.
fn figures_section(c: &Comparison, figures: &[RenderedFigure]) -> String {
    let mut out = String::new();
    out.push_str("<h2>Figures</h2>\n");
    for traj in c.trajectories() {
        let _ = writeln!(out, "<h3>{}</h3>", escape_html(traj));
        // in the order they were drawn: path, x, y, torque, gains
        for f in figures.iter().filter(|f| f.trajectory == traj) {
            let _ = writeln!(
                out,
                "<figure>\n{}\n<figcaption>{} ({}.svg)</figcaption>\n</figure>",
                inline_svg(&f.svg),
                escape_html(&f.title),
                escape_html(&f.stem)
            );
        }
    }
    out
}

/// What the metrics mean.
const DEFINITIONS: &str = "<h2>Definitions</h2>\n<ul>\n\
     <li>e(t): distance between the reference point and the tracked point (the axle \
     midpoint); e_X = x_d − x, e_Y = y_d − y in the world frame.</li>\n\
     <li>IAE = ∫ e dt, RMSE = sqrt(∫ e² dt / T), trapezoidal rule over the samples.</li>\n\
     <li>max e, last half: the largest error over the samples k ≥ n/2.</li>\n\
     <li>t conv. 5 cm: the first time after which the error stays at or below 5 cm; \
     never if it is above 5 cm at the end.</li>\n\
     <li>rise time (the paper's Tr): t10 − t90 of the decay of the error from its peak; \
     never if it does not fall to 10 % of its peak.</li>\n\
     <li>peak |τ|: the largest wheel torque of either wheel over the run.</li>\n</ul>\n";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inline_svg_drops_declaration_and_namespace() {
        let s = "<?xml version=\"1.0\"?>\n<svg width=\"10\" height=\"10\" xmlns=\"http://www.w3.org/2000/svg\"><text>a</text></svg>";
        let i = inline_svg(s);
        assert!(i.starts_with("<svg width"));
        assert!(!i.contains("http"));
        assert!(i.contains("<text>a</text>"));
    }

    #[test]
    fn escaping_covers_quotes() {
        assert_eq!(escape_html("'x'"), "&#39;x&#39;");
        assert_eq!(escape_html("τ ≤ 5"), "τ ≤ 5");
    }
}
