//! The magnified view beside the drawing: the plane around the robots' centroid at the
//! current time, zoomed so that their spread fills about two thirds of it (at least
//! [`MIN_HALF_MM`] mm either side), with a scale bar of the true length. The robots are shown
//! as their tracked points P0 (their footprints are far larger than the window), with their
//! trails, the reference path and the reference point. The script sets the window, the dots
//! and the bar at every frame (the bar in the window's units: `INSET_PX` px are its width).

use std::fmt::Write as _;

use super::scene::trails;
use crate::palette::{self, hex};

/// The inset's size, px (square).
pub(super) const INSET_PX: u32 = 240;
/// The smallest half-width of the magnified window, mm (the frames are stored in whole mm).
pub(super) const MIN_HALF_MM: u32 = 5;

/// The inset's markup: one SVG in world millimetres (y flipped as in the drawing) whose view
/// box the script moves, the scale bar in it, and its caption.
pub(super) fn zoom_inset(controllers: &[String]) -> String {
    let p = INSET_PX;
    let m = MIN_HALF_MM;
    let mut h = String::new();
    let _ = write!(
        h,
        "<div style=\"flex:0 0 {p}px;max-width:{p}px\">\
         <svg class=\"zoom\" viewBox=\"-{m} -{m} {d} {d}\" width=\"{p}\" height=\"{p}\" \
         preserveAspectRatio=\"xMidYMid meet\" role=\"img\" \
         style=\"display:block;background:#fff;border:1px solid #ccc\">\n\
         <title>magnified around the robots, true distances</title>\n\
         <g transform=\"scale(1,-1)\">\n\
         <polyline class=\"zref\" fill=\"none\" stroke=\"#000\" stroke-width=\"1.5\" \
         stroke-dasharray=\"6 4\" vector-effect=\"non-scaling-stroke\" points=\"\"/>\n",
        d = 2 * m
    );
    h.push_str(&trails(controllers, "ztrail"));
    h.push_str(
        "<circle class=\"zrefpt\" cx=\"0\" cy=\"0\" r=\"1\" fill=\"none\" stroke=\"#000\" \
         stroke-width=\"2\" vector-effect=\"non-scaling-stroke\"/>\n",
    );
    for (i, name) in controllers.iter().enumerate() {
        let c = hex(palette::series_style(name, i).color);
        let _ = writeln!(
            h,
            "<circle class=\"zdot\" cx=\"0\" cy=\"0\" r=\"1\" fill=\"{c}\" stroke=\"#fff\" \
             stroke-width=\"1\" vector-effect=\"non-scaling-stroke\"/>"
        );
    }
    h.push_str(
        "</g>\n<rect class=\"zbarbg\" x=\"0\" y=\"0\" width=\"0\" height=\"0\" fill=\"#fff\" \
         fill-opacity=\"0.8\"/><line class=\"zbar\" x1=\"0\" y1=\"0\" x2=\"0\" y2=\"0\" \
         stroke=\"#000\" stroke-width=\"3\" vector-effect=\"non-scaling-stroke\"/>\
         <text class=\"zbartext\" x=\"0\" y=\"0\" font-size=\"1\" \
         font-family=\"sans-serif\"></text>\n</svg>\n\
         <div style=\"font-size:12px;color:#555;margin-top:2px\">Magnified around the robots' \
         centroid, true distances (the bar is to scale): each robot as its tracked point, \
         with its trail; the ring is the reference point.</div></div>\n",
    );
    h
}
