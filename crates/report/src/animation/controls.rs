//! Below the drawing: the legend, and the controls (play/pause, time slider, speed, time).

use std::fmt::Write as _;

use crate::html::escape_html;
use crate::model::controller_label;
use crate::palette::{self, hex};

/// The legend: every controller's line as in the figures, and the reference.
pub(super) fn legend(controllers: &[String]) -> String {
    let mut h = String::new();
    h.push_str("<div style=\"margin:4px 0\">");
    for (i, name) in controllers.iter().enumerate() {
        let style = palette::series_style(name, i);
        let border = if style.line == palette::LineStyle::Solid {
            "solid"
        } else {
            "dashed"
        };
        let _ = write!(
            h,
            "<span style=\"margin-right:14px;white-space:nowrap\"><span style=\"display:inline-block;\
             width:22px;border-top:{w}px {border} {c};vertical-align:middle;margin-right:4px\">\
             </span>{label}</span>",
            w = style.width + 1,
            c = hex(style.color),
            label = escape_html(controller_label(name))
        );
    }
    h.push_str(
        "<span style=\"white-space:nowrap\"><span style=\"display:inline-block;width:22px;\
         border-top:2px dashed #000;vertical-align:middle;margin-right:4px\"></span>reference \
         (ring: the reference point)</span></div>\n",
    );
    h
}

/// Play/pause, the time slider over `frames` frames, the speed choice (0.1× to 10× real
/// time) and the time.
pub(super) fn controls(frames: usize) -> String {
    format!(
        "<div style=\"display:flex;gap:8px;align-items:center\">\
         <button type=\"button\" class=\"play\">play</button>\
         <input type=\"range\" class=\"slider\" min=\"0\" max=\"{last}\" value=\"0\" \
         style=\"flex:1\" aria-label=\"time\">\
         <select class=\"speed\" aria-label=\"speed\"><option value=\"0.1\">0.1×</option>\
         <option value=\"0.25\">0.25×</option><option value=\"0.5\">0.5×</option>\
         <option value=\"1\" selected>1×</option><option value=\"2\">2×</option>\
         <option value=\"5\">5×</option><option value=\"10\">10×</option></select>\
         <span class=\"time\" style=\"font-variant-numeric:tabular-nums;min-width:7em\">\
         t = 0.00 s</span></div>\n",
        last = frames - 1
    )
}
