//! An animation of one trajectory: every controller's robot moving along its path, as a
//! self-contained HTML fragment (inline SVG, one small inline script, no network, no file), and
//! as a standalone HTML page to drop into slides.
//!
//! # What is drawn
//!
//! In the plane (equal scales, metres, y up): the reference path (black, dashed) and the
//! reference point `(x_d, y_d)` at the current time (a black ring), and per controller the
//! path travelled so far and the robot: its footprint, a `2b × 2b` square centred on the axle
//! midpoint P0 (the tracked point, `b` the half track), the two wheels as `2r × r/2` bars at
//! `±b` on the axle (`r` the wheel radius), and a heading wedge at the front. Each controller
//! has its colour from [`crate::palette`]. Below: play/pause, a time slider, a speed choice
//! (0.5× to 10× real time) and the time.
//!
//! # Frames and size
//!
//! Frames are taken at equal times over the longest series: `fps` frames per simulated second,
//! at most [`AnimationOptions::max_frames`] (a long run gets a lower frame rate). Each run's
//! pose is interpolated linearly at the frame times from its finite samples (a run that
//! stopped early holds its last pose). Positions are stored in whole millimetres and headings
//! in milliradians, so one frame costs at most `8 · (3·runs + 2)` bytes for positions within
//! ±1000 m; [`size_bound`] states the whole fragment's bound, which the tests check. With the
//! defaults (25 frames/s, at most 1 000 frames) a 5-trajectory × 4-controller report grows by
//! at most `5 · size_bound(4, 1000)` ≈ 0.6 MB.
//!
//! # Script
//!
//! The script only sets attributes of elements already in the markup (no element is created,
//! nothing is fetched). A page opened with `?autoplay` in its address plays every animation
//! from the start; each animation's root element carries the shown frame index in
//! `data-frame` (for a headless browser check).

use std::fmt::Write as _;

use crate::ReportError;
use crate::html::escape_html;
use crate::model::controller_label;
use crate::palette::{self, hex};

/// The robot's dimensions that set its drawn footprint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotShape {
    /// half the distance between the wheels `b`, m
    pub half_track: f64,
    /// wheel radius `r`, m
    pub wheel_radius: f64,
}

impl Default for RobotShape {
    /// The model's defaults (docs/model.md §9): `b = 0.24` m, `r = 0.095` m.
    fn default() -> Self {
        Self {
            half_track: 0.24,
            wheel_radius: 0.095,
        }
    }
}

/// One controller's trajectory: its name and samples `(t, x, y, φ)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnimatedRun<'a> {
    /// controller name, e.g. `fuzzy-fopidf` (label and colour as in the figures)
    pub controller: &'a str,
    /// sample times, s
    pub t: &'a [f64],
    /// axle midpoint P0, x, m
    pub x: &'a [f64],
    /// axle midpoint P0, y, m
    pub y: &'a [f64],
    /// heading φ, rad
    pub phi: &'a [f64],
}

/// Everything one trajectory's animation shows.
#[derive(Debug, Clone, PartialEq)]
pub struct AnimationInput<'a> {
    /// trajectory name (used in the element id and title)
    pub trajectory: &'a str,
    /// reference sample times, s
    pub t_ref: &'a [f64],
    /// reference x_d, m
    pub x_ref: &'a [f64],
    /// reference y_d, m
    pub y_ref: &'a [f64],
    /// one entry per controller, in legend order
    pub runs: Vec<AnimatedRun<'a>>,
    /// robot dimensions
    pub robot: RobotShape,
}

/// Frame rate, frame count and size of the animation.
#[derive(Debug, Clone, PartialEq)]
pub struct AnimationOptions {
    /// frames per simulated second (> 0, ≤ 100)
    pub fps: f64,
    /// at most this many frames (2 to 100 000)
    pub max_frames: usize,
    /// drawing width, px (the height follows the path's aspect ratio, at most this)
    pub width: u32,
}

impl Default for AnimationOptions {
    fn default() -> Self {
        Self {
            fps: 25.0,
            max_frames: 1000,
            width: 720,
        }
    }
}

/// A rendered animation.
#[derive(Debug, Clone, PartialEq)]
pub struct Animation {
    /// trajectory name
    pub trajectory: String,
    /// the HTML fragment (one `<div>` with the SVG, the controls and the script)
    pub html: String,
    /// number of frames
    pub frames: usize,
    /// time between frames, s
    pub frame_dt: f64,
}

/// Fixed part of a fragment (markup, script, legend), bytes.
const FIXED_BYTES: usize = 9_000;
/// Points of the static reference path.
const REFERENCE_POINTS: usize = 600;

/// The most bytes an animation of `runs` controllers and `frames` frames takes (positions
/// within ±1000 m): the markup and script, the reference path, and per frame 8 bytes for
/// each of the 2 reference coordinates and the 3 numbers of every run.
pub fn size_bound(runs: usize, frames: usize) -> usize {
    FIXED_BYTES + runs * 600 + REFERENCE_POINTS * 16 + frames * 8 * (3 * runs + 2)
}

fn invalid(what: String, value: String, reason: &'static str) -> ReportError {
    ReportError::InvalidData {
        what,
        value,
        reason,
    }
}

/// The finite samples of a series as `(t, [values])`, in time order.
fn finite_samples<const N: usize>(
    what: &str,
    t: &[f64],
    cols: [&[f64]; N],
) -> Result<Vec<(f64, [f64; N])>, ReportError> {
    for (k, c) in cols.iter().enumerate() {
        if c.len() != t.len() {
            return Err(invalid(
                format!("{what}: column {k} length"),
                c.len().to_string(),
                "must equal the length of t",
            ));
        }
    }
    let mut out: Vec<(f64, [f64; N])> = Vec::with_capacity(t.len());
    for i in 0..t.len() {
        let v: [f64; N] = std::array::from_fn(|k| cols[k][i]);
        if t[i].is_finite() && v.iter().all(|x| x.is_finite()) {
            if out.last().is_some_and(|(tl, _)| t[i] < *tl) {
                return Err(invalid(
                    format!("{what}: t[{i}]"),
                    t[i].to_string(),
                    "times must not decrease",
                ));
            }
            out.push((t[i], v));
        }
    }
    if out.is_empty() {
        return Err(invalid(
            format!("{what}: samples"),
            t.len().to_string(),
            "needs at least one finite sample",
        ));
    }
    Ok(out)
}

/// Linear interpolation of `samples` at the increasing times `times` (held at the ends).
fn resample<const N: usize>(samples: &[(f64, [f64; N])], times: &[f64]) -> Vec<[f64; N]> {
    let mut out = Vec::with_capacity(times.len());
    let mut i = 0;
    for &t in times {
        while i + 1 < samples.len() && samples[i + 1].0 <= t {
            i += 1;
        }
        let (t0, a) = samples[i];
        if t <= t0 || i + 1 == samples.len() {
            out.push(a);
            continue;
        }
        let (t1, b) = samples[i + 1];
        let f = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
        out.push(std::array::from_fn(|k| a[k] + f * (b[k] - a[k])));
    }
    out
}

fn mm(v: f64) -> i64 {
    (v * 1000.0).round() as i64
}

/// The id-safe form of a name.
fn id_safe(name: &str) -> String {
    name.chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
        .collect()
}

/// Renders one trajectory's animation.
///
/// # Example
/// ```
/// use fractrack_report::{AnimatedRun, AnimationInput, AnimationOptions, RobotShape, animation};
/// let t: Vec<f64> = (0..=100).map(|k| k as f64 * 0.1).collect();
/// let x: Vec<f64> = t.iter().map(|t| 0.3 * t).collect();
/// let zero = vec![0.0; t.len()];
/// let input = AnimationInput {
///     trajectory: "line", t_ref: &t, x_ref: &x, y_ref: &zero,
///     runs: vec![AnimatedRun { controller: "pid", t: &t, x: &x, y: &zero, phi: &zero }],
///     robot: RobotShape::default(),
/// };
/// let a = animation(&input, &AnimationOptions::default()).unwrap();
/// assert_eq!(a.frames, 251); // 10 s at 25 frames/s, both ends
/// assert!(a.html.len() <= fractrack_report::animation_size_bound(1, a.frames));
/// ```
pub fn animation(
    input: &AnimationInput<'_>,
    opts: &AnimationOptions,
) -> Result<Animation, ReportError> {
    if !(opts.fps.is_finite() && opts.fps > 0.0 && opts.fps <= 100.0) {
        return Err(ReportError::InvalidOption {
            option: "fps",
            value: opts.fps.to_string(),
            reason: "must be in (0, 100] frames per second",
        });
    }
    if !(2..=100_000).contains(&opts.max_frames) {
        return Err(ReportError::InvalidOption {
            option: "max_frames",
            value: opts.max_frames.to_string(),
            reason: "must be 2 to 100000",
        });
    }
    if !(200..=4000).contains(&opts.width) {
        return Err(ReportError::InvalidOption {
            option: "width",
            value: opts.width.to_string(),
            reason: "must be 200 to 4000 px",
        });
    }
    let RobotShape {
        half_track: b,
        wheel_radius: r,
    } = input.robot;
    for (name, v) in [("half_track", b), ("wheel_radius", r)] {
        if !(v.is_finite() && v > 0.0 && v < 100.0) {
            return Err(invalid(
                format!("animation robot {name}"),
                v.to_string(),
                "must be a positive length below 100 m",
            ));
        }
    }
    let traj = input.trajectory;
    let reference = finite_samples(
        &format!("animation {traj}: reference"),
        input.t_ref,
        [input.x_ref, input.y_ref],
    )?;
    let mut runs = Vec::with_capacity(input.runs.len());
    for run in &input.runs {
        runs.push(finite_samples(
            &format!("animation {traj}/{}", run.controller),
            run.t,
            [run.x, run.y, run.phi],
        )?);
    }
    // frame times over the whole span
    let t0 = runs
        .iter()
        .map(|s| s[0].0)
        .chain(std::iter::once(reference[0].0))
        .fold(f64::INFINITY, f64::min);
    let t1 = runs
        .iter()
        .map(|s| s[s.len() - 1].0)
        .chain(std::iter::once(reference[reference.len() - 1].0))
        .fold(f64::NEG_INFINITY, f64::max);
    let span = (t1 - t0).max(0.0);
    let frames = ((span * opts.fps).floor() as usize + 1).clamp(2, opts.max_frames);
    let frame_dt = span / (frames - 1) as f64;
    let times: Vec<f64> = (0..frames).map(|k| t0 + k as f64 * frame_dt).collect();
    let ref_frames = resample(&reference, &times);
    let run_frames: Vec<Vec<[f64; 3]>> = runs.iter().map(|s| resample(s, &times)).collect();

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
    for (_, [x, y]) in &reference {
        grow(*x, *y);
    }
    for f in &run_frames {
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
    let width_px = f64::from(opts.width);
    let height_px = (width_px * h_m / w_m)
        .clamp(0.3 * width_px, width_px)
        .round();
    // the view box in mm, y flipped by the scene group
    let (vx, vy, vw, vh) = (mm(x_lo), -mm(y_hi), mm(w_m), mm(h_m));
    let id = format!("ftanim-{}", id_safe(traj));
    let controllers: Vec<String> = input
        .runs
        .iter()
        .map(|r| r.controller.to_string())
        .collect();

    let mut h = String::with_capacity(size_bound(runs.len(), frames));
    let _ = writeln!(
        h,
        "<div class=\"ftanim\" id=\"{id}\" data-frame=\"0\" data-frames=\"{frames}\" \
         style=\"max-width:{w}px;font:14px sans-serif\">",
        w = opts.width
    );
    let _ = write!(
        h,
        "<svg viewBox=\"{vx} {vy} {vw} {vh}\" width=\"{w}\" height=\"{hp}\" \
         preserveAspectRatio=\"xMidYMid meet\" role=\"img\" \
         style=\"width:100%;height:auto;background:#fff;border:1px solid #ccc\">\n\
         <title>{t}: the robots of {n} controllers on the reference path</title>\n",
        w = opts.width,
        hp = height_px,
        t = escape_html(traj),
        n = runs.len()
    );
    // grid, 1-2-5 step, labels at the left and bottom edges
    let step = crate::fuzzy_plot::nice_step(w_m.max(h_m), 8);
    let font = (0.022 * w_m.max(h_m) * 1000.0).round();
    h.push_str("<g stroke=\"#e6e6e6\" stroke-width=\"1\" vector-effect=\"non-scaling-stroke\">");
    let mut labels = String::new();
    let mut k = (x_lo / step).ceil() as i64;
    while (k as f64) * step <= x_hi {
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
    let mut k = (y_lo / step).ceil() as i64;
    while (k as f64) * step <= y_hi {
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
    // the scene in world mm, y up
    h.push_str("<g transform=\"scale(1,-1)\">\n");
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
    let (bm, rm) = (mm(b), mm(r));
    for (i, name) in controllers.iter().enumerate() {
        let style = palette::series_style(name, i);
        let c = hex(style.color);
        let dash = style
            .line
            .dasharray()
            .map_or(String::new(), |d| format!(" stroke-dasharray=\"{d}\""));
        let _ = writeln!(
            h,
            "<polyline class=\"trail\" fill=\"none\" stroke=\"{c}\" stroke-width=\"{w}\"{dash} \
             vector-effect=\"non-scaling-stroke\" points=\"\"/>",
            w = style.width
        );
    }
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
    let _ = writeln!(
        h,
        "<circle class=\"refpt\" cx=\"0\" cy=\"0\" r=\"{}\" fill=\"none\" stroke=\"#000\" \
         stroke-width=\"2\" vector-effect=\"non-scaling-stroke\"/>",
        (bm / 3).max(1)
    );
    h.push_str("</g>\n</svg>\n");
    // legend and controls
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
    let _ = writeln!(
        h,
        "<div style=\"display:flex;gap:8px;align-items:center\">\
         <button type=\"button\" class=\"play\">play</button>\
         <input type=\"range\" class=\"slider\" min=\"0\" max=\"{last}\" value=\"0\" \
         style=\"flex:1\" aria-label=\"time\">\
         <select class=\"speed\" aria-label=\"speed\"><option value=\"0.5\">0.5×</option>\
         <option value=\"1\" selected>1×</option><option value=\"2\">2×</option>\
         <option value=\"5\">5×</option><option value=\"10\">10×</option></select>\
         <span class=\"time\" style=\"font-variant-numeric:tabular-nums;min-width:7em\">\
         t = 0.00 s</span></div>",
        last = frames - 1
    );
    // data: reference then runs, interleaved per frame
    let _ = write!(
        h,
        "<script>(function(){{var D={{n:{frames},dt:{dt},t0:{t0},r:[",
        dt = frame_dt,
        t0 = t0
    );
    for (k, [x, y]) in ref_frames.iter().enumerate() {
        let _ = write!(h, "{}{},{}", if k == 0 { "" } else { "," }, mm(*x), mm(*y));
    }
    h.push_str("],p:[");
    for (i, f) in run_frames.iter().enumerate() {
        h.push_str(if i == 0 { "[" } else { ",[" });
        for (k, [x, y, phi]) in f.iter().enumerate() {
            // heading wrapped into (−π, π], milliradians
            let w = phi.sin().atan2(phi.cos());
            let _ = write!(
                h,
                "{}{},{},{}",
                if k == 0 { "" } else { "," },
                mm(*x),
                mm(*y),
                (w * 1000.0).round() as i64
            );
        }
        h.push(']');
    }
    let _ = write!(h, "]}};\nvar root=document.getElementById(\"{id}\");");
    h.push_str(SCRIPT);
    h.push_str("})();</script>\n</div>\n");
    Ok(Animation {
        trajectory: traj.to_string(),
        html: h,
        frames,
        frame_dt,
    })
}

/// The animation's behaviour; `D` (data) and `root` are defined before it.
const SCRIPT: &str = "\
var trails=root.querySelectorAll('.trail'),robots=root.querySelectorAll('.robot'),\
refpt=root.querySelector('.refpt'),play=root.querySelector('.play'),\
slider=root.querySelector('.slider'),speed=root.querySelector('.speed'),\
time=root.querySelector('.time'),k=0,timer=null,pts=[];\
for(var i=0;i<D.p.length;i++){var a=D.p[i],s=[];\
for(var j=0;j<D.n;j++){s.push(a[3*j]+','+a[3*j+1]);}pts.push(s);}\
function show(f){k=Math.max(0,Math.min(D.n-1,f));\
for(var i=0;i<D.p.length;i++){var a=D.p[i];\
robots[i].setAttribute('transform','translate('+a[3*k]+','+a[3*k+1]+') rotate('+\
(a[3*k+2]*0.18/Math.PI).toFixed(2)+')');\
trails[i].setAttribute('points',pts[i].slice(0,k+1).join(' '));}\
refpt.setAttribute('cx',D.r[2*k]);refpt.setAttribute('cy',D.r[2*k+1]);\
slider.value=k;time.textContent='t = '+(D.t0+k*D.dt).toFixed(2)+' s';\
root.setAttribute('data-frame',k);}\
function stop(){if(timer!==null){clearInterval(timer);timer=null;}play.textContent='play';}\
function start(){stop();if(k>=D.n-1){show(0);}play.textContent='pause';\
var ms=Math.max(10,1000*D.dt/parseFloat(speed.value));\
timer=setInterval(function(){if(k>=D.n-1){stop();return;}show(k+1);},ms);}\
play.addEventListener('click',function(){if(timer===null){start();}else{stop();}});\
slider.addEventListener('input',function(){stop();show(parseInt(slider.value,10));});\
speed.addEventListener('change',function(){if(timer!==null){start();}});\
show(0);if(/[?&]autoplay\\b/.test(location.search)){start();}";

/// A standalone page with one animation (for slides): the fragment with a title.
pub fn standalone_html(anim: &Animation, title: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{t}</title>\n</head>\n<body style=\"font-family:sans-serif;margin:1em\">\n\
         <h1 style=\"font-size:1.3em\">{t}</h1>\n{}</body>\n</html>\n",
        anim.html,
        t = escape_html(title)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resample_interpolates_and_holds() {
        let s = [(0.0, [0.0]), (1.0, [10.0]), (2.0, [10.0])];
        let r = resample(&s, &[-1.0, 0.0, 0.25, 1.0, 1.5, 3.0]);
        assert_eq!(r, vec![[0.0], [0.0], [2.5], [10.0], [10.0], [10.0]]);
    }

    #[test]
    fn non_finite_samples_are_skipped_and_all_nan_is_an_error() {
        let t = [0.0, 1.0, 2.0];
        let x = [0.0, f64::NAN, 2.0];
        let s = finite_samples("x", &t, [&x]).unwrap();
        assert_eq!(s.len(), 2);
        let e = finite_samples("run a", &t, [&[f64::NAN; 3][..]]).unwrap_err();
        assert!(e.to_string().contains("run a"), "{e}");
        let e = finite_samples("run b", &t, [&[0.0; 2][..]]).unwrap_err();
        assert!(e.to_string().contains("length"), "{e}");
    }
}
