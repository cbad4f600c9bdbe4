//! The view: the scene's extent in the plane, the SVG's view box and size, and the grid with
//! its labels.

use std::fmt::Write as _;

use super::{RobotShape, invalid};
use crate::ReportError;
use crate::html::escape_html;

/// A length in metres as whole millimetres.
pub(super) fn mm(v: f64) -> i64 {
    (v * 1000.0).round() as i64
}

/// What of the plane is shown, and how large.
pub(super) struct View {
    /// the padded extent, m
    x_lo: f64,
    x_hi: f64,
    y_lo: f64,
    y_hi: f64,
    /// its width and height, m
    w_m: f64,
    h_m: f64,
    /// the drawing's height, px
    height_px: f64,
    /// the view box in mm, y flipped by the scene group
    vx: i64,
    vy: i64,
    vw: i64,
    vh: i64,
}

impl View {
    /// The scene's extent: every path plus the robot's size, padded; the height follows the
    /// aspect ratio (0.3 to 1 × `width` px). An error beyond ±1000 m.
    pub(super) fn of(
        traj: &str,
        reference: &[(f64, [f64; 2])],
        run_frames: &[Vec<[f64; 3]>],
        robot: RobotShape,
        width: u32,
    ) -> Result<Self, ReportError> {
        let RobotShape {
            half_track: b,
            wheel_radius: r,
        } = robot;
        // the scene's extent: every path plus the robot's size
        let (mut x_lo, mut x_hi, mut y_lo, mut y_hi) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        let mut grow = |x: f64, y: f64| {
            x_lo = x_lo.min(x);
            x_hi = x_hi.max(x);
            y_lo = y_lo.min(y);
            y_hi = y_hi.max(y);
        };
        for (_, [x, y]) in reference {
            grow(*x, *y);
        }
        for f in run_frames {
            for [x, y, _] in f {
                grow(*x, *y);
            }
        }
        let pad = 1.6 * b.max(r) + 0.05 * (x_hi - x_lo).max(y_hi - y_lo);
        let (x_lo, x_hi, y_lo, y_hi) = (x_lo - pad, x_hi + pad, y_lo - pad, y_hi + pad);
        for v in [x_lo, x_hi, y_lo, y_hi] {
            if v.abs() > 1000.0 {
                return Err(invalid(
                    format!("animation {traj}: extent"),
                    v.to_string(),
                    "positions must stay within ±1000 m to be animated",
                ));
            }
        }
        let w_m = x_hi - x_lo;
        let h_m = y_hi - y_lo;
        let width_px = f64::from(width);
        let height_px = (width_px * h_m / w_m)
            .clamp(0.3 * width_px, width_px)
            .round();
        Ok(Self {
            x_lo,
            x_hi,
            y_lo,
            y_hi,
            w_m,
            h_m,
            height_px,
            vx: mm(x_lo),
            vy: -mm(y_hi),
            vw: mm(w_m),
            vh: mm(h_m),
        })
    }

    /// The `<svg>` start tag and its title.
    pub(super) fn svg_open(&self, traj: &str, runs: usize, width: u32) -> String {
        let (vx, vy, vw, vh) = (self.vx, self.vy, self.vw, self.vh);
        format!(
            "<svg viewBox=\"{vx} {vy} {vw} {vh}\" width=\"{w}\" height=\"{hp}\" \
             preserveAspectRatio=\"xMidYMid meet\" role=\"img\" \
             style=\"width:100%;height:auto;background:#fff;border:1px solid #ccc\">\n\
             <title>{t}: the robots of {n} controllers on the reference path</title>\n",
            w = width,
            hp = self.height_px,
            t = escape_html(traj),
            n = runs
        )
    }

    /// The grid, 1-2-5 step, with labels at the left and bottom edges.
    pub(super) fn grid(&self) -> String {
        let (vx, vy, vw, vh) = (self.vx, self.vy, self.vw, self.vh);
        let (w_m, h_m) = (self.w_m, self.h_m);
        let step = crate::fuzzy_plot::nice_step(w_m.max(h_m), 8);
        let font = (0.022 * w_m.max(h_m) * 1000.0).round();
        let mut h = String::new();
        h.push_str(
            "<g stroke=\"#e6e6e6\" stroke-width=\"1\" vector-effect=\"non-scaling-stroke\">",
        );
        let mut labels = String::new();
        let mut k = (self.x_lo / step).ceil() as i64;
        while (k as f64) * step <= self.x_hi {
            let x = mm(k as f64 * step);
            let _ = write!(
                h,
                "<line x1=\"{x}\" y1=\"{vy}\" x2=\"{x}\" y2=\"{}\" vector-effect=\"non-scaling-stroke\"/>",
                vy + vh
            );
            let _ = write!(
                labels,
                "<text x=\"{x}\" y=\"{}\">{}</text>",
                vy + vh - (font * 0.4) as i64,
                crate::fuzzy_plot::fmt_num(k as f64 * step)
            );
            k += 1;
        }
        let mut k = (self.y_lo / step).ceil() as i64;
        while (k as f64) * step <= self.y_hi {
            let y = -mm(k as f64 * step);
            let _ = write!(
                h,
                "<line x1=\"{vx}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" vector-effect=\"non-scaling-stroke\"/>",
                vx + vw
            );
            let _ = write!(
                labels,
                "<text x=\"{}\" y=\"{y}\">{}</text>",
                vx + (font * 0.3) as i64,
                crate::fuzzy_plot::fmt_num(k as f64 * step)
            );
            k += 1;
        }
        h.push_str("</g>\n");
        let _ = writeln!(
            h,
            "<g fill=\"#888\" font-size=\"{font}\" font-family=\"sans-serif\">{labels}\
             <text x=\"{}\" y=\"{}\" text-anchor=\"end\">x, y [m]</text></g>",
            vx + vw - (font * 0.3) as i64,
            vy + (font * 1.2) as i64
        );
        h
    }
}
