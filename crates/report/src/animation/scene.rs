//! The scene in world millimetres, y up: the reference path, and per controller its trail and
//! its robot, and the reference point.

use std::fmt::Write as _;

use super::view::mm;
use super::{REFERENCE_POINTS, RobotShape};
use crate::palette::{self, hex};

/// The scene group: the reference path, the trails, the robots and the reference point; the
/// script moves them.
pub(super) fn scene(
    reference: &[(f64, [f64; 2])],
    controllers: &[String],
    robot: RobotShape,
) -> String {
    let (bm, rm) = (mm(robot.half_track), mm(robot.wheel_radius));
    let mut h = String::new();
    h.push_str("<g transform=\"scale(1,-1)\">\n");
    h.push_str(&reference_path(reference));
    h.push_str(&trails(controllers, "trail"));
    h.push_str(&robots(controllers, bm, rm));
    h.push_str(&reference_point(bm));
    h.push_str("</g>\n");
    h
}

/// The reference path (black, dashed), at most [`REFERENCE_POINTS`] points.
fn reference_path(reference: &[(f64, [f64; 2])]) -> String {
    let mut h = String::new();
    let ref_idx = crate::figures::stride_indices(reference.len(), REFERENCE_POINTS);
    h.push_str(
        "<polyline fill=\"none\" stroke=\"#000\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\" \
         vector-effect=\"non-scaling-stroke\" points=\"",
    );
    for (n, i) in ref_idx.iter().enumerate() {
        let (_, [x, y]) = reference[*i];
        let _ = write!(h, "{}{},{}", if n == 0 { "" } else { " " }, mm(x), mm(y));
    }
    h.push_str("\"/>\n");
    h
}

/// Every controller's trail (elements of class `class`), empty until the script fills it, in
/// its colour and line style; the drawing's and the magnified view's.
pub(super) fn trails(controllers: &[String], class: &str) -> String {
    let mut h = String::new();
    for (i, name) in controllers.iter().enumerate() {
        let style = palette::series_style(name, i);
        let c = hex(style.color);
        let dash = style
            .line
            .dasharray()
            .map_or(String::new(), |d| format!(" stroke-dasharray=\"{d}\""));
        let _ = writeln!(
            h,
            "<polyline class=\"{class}\" fill=\"none\" stroke=\"{c}\" stroke-width=\"{w}\"{dash} \
             vector-effect=\"non-scaling-stroke\" points=\"\"/>",
            w = style.width
        );
    }
    h
}

/// Every controller's robot at the origin, heading along x: the footprint (`2b × 2b`, `bm`
/// = b in mm), the two wheels (`2r × r/2`, `rm` = r in mm) and the heading wedge.
fn robots(controllers: &[String], bm: i64, rm: i64) -> String {
    let mut h = String::new();
    for (i, name) in controllers.iter().enumerate() {
        let c = hex(palette::series_style(name, i).color);
        let _ = writeln!(
            h,
            "<g class=\"robot\" transform=\"translate(0,0)\">\
             <rect x=\"{nb}\" y=\"{nb}\" width=\"{b2}\" height=\"{b2}\" rx=\"{rx}\" fill=\"{c}\" \
             fill-opacity=\"0.25\" stroke=\"{c}\" stroke-width=\"1.5\" vector-effect=\"non-scaling-stroke\"/>\
             <rect x=\"{nr}\" y=\"{wy}\" width=\"{r2}\" height=\"{ww}\" fill=\"#333\"/>\
             <rect x=\"{nr}\" y=\"{wy2}\" width=\"{r2}\" height=\"{ww}\" fill=\"#333\"/>\
             <path d=\"M{tip},0 L{back},{side} L{back},{nside} Z\" fill=\"{c}\"/></g>",
            nb = -bm,
            b2 = 2 * bm,
            rx = bm / 6,
            nr = -rm,
            r2 = 2 * rm,
            ww = (rm / 2).max(1),
            wy = bm - rm / 4,
            wy2 = -bm - rm / 4,
            tip = bm,
            back = bm / 3,
            side = bm / 2,
            nside = -bm / 2,
        );
    }
    h
}

/// The reference point at the current time: a black ring (`bm` = b in mm).
fn reference_point(bm: i64) -> String {
    format!(
        "<circle class=\"refpt\" cx=\"0\" cy=\"0\" r=\"{}\" fill=\"none\" stroke=\"#000\" \
         stroke-width=\"2\" vector-effect=\"non-scaling-stroke\"/>\n",
        (bm / 3).max(1)
    )
}
