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
//! has its colour from [`crate::palette`]. Beside it, a magnified view that follows the
//! robots (`zoom`): the plane around their centroid, zoomed until their spread fills about two
//! thirds of it, so the millimetres between the controllers show, with a scale bar of the true
//! length. Below: play/pause, a time slider, a speed choice (0.1× to 10× real time) and the
//! time.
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
//! nothing is fetched). Every animation plays once on load, unless the reader's system asks
//! for reduced motion (`prefers-reduced-motion: reduce`), when it waits for play; a page
//! opened with `?autoplay` in its address plays in any case. Playback follows the clock (at
//! 4× the frame of 4 × the time elapsed). Each animation's root element carries the shown
//! frame index in `data-frame` (for a headless browser check).

mod controls;
mod frames;
mod scene;
mod script;
mod view;
mod zoom;

use std::fmt::Write as _;

use crate::ReportError;
use crate::html::escape_html;
use controls::{controls, legend};
use frames::{Frames, finite_samples};
use scene::scene;
use script::script;
use view::View;
use zoom::{INSET_PX, zoom_inset};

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
    check_options(opts)?;
    check_robot(input.robot)?;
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
    let frames = Frames::over(&reference, &runs, opts);
    let view = View::of(traj, &reference, &frames.runs, input.robot, opts.width)?;
    let id = format!("ftanim-{}", id_safe(traj));
    let controllers: Vec<String> = input
        .runs
        .iter()
        .map(|r| r.controller.to_string())
        .collect();

    let mut h = String::with_capacity(size_bound(runs.len(), frames.count));
    let _ = writeln!(
        h,
        "<div class=\"ftanim\" id=\"{id}\" data-frame=\"0\" data-frames=\"{frames}\" \
         style=\"max-width:{w}px;font:14px sans-serif\">\n\
         <div style=\"display:flex;flex-wrap:wrap;gap:8px;align-items:flex-start\">\
         <div style=\"flex:1 1 320px;max-width:{d}px\">",
        frames = frames.count,
        w = opts.width + INSET_PX + 10,
        d = opts.width
    );
    h.push_str(&view.svg_open(traj, runs.len(), opts.width));
    h.push_str(&view.grid());
    h.push_str(&scene(&reference, &controllers, input.robot));
    h.push_str("</svg></div>\n");
    h.push_str(&zoom_inset(&controllers));
    h.push_str("</div>\n");
    h.push_str(&legend(&controllers));
    h.push_str(&controls(frames.count));
    h.push_str(&script(&id, &frames));
    h.push_str("</div>\n");
    Ok(Animation {
        trajectory: traj.to_string(),
        html: h,
        frames: frames.count,
        frame_dt: frames.dt,
    })
}

/// An error unless the frame rate, the frame count and the width are in their ranges.
fn check_options(opts: &AnimationOptions) -> Result<(), ReportError> {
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
    Ok(())
}

/// An error unless the robot's half track and wheel radius are positive lengths below 100 m.
fn check_robot(robot: RobotShape) -> Result<(), ReportError> {
    let RobotShape {
        half_track: b,
        wheel_radius: r,
    } = robot;
    for (name, v) in [("half_track", b), ("wheel_radius", r)] {
        if !(v.is_finite() && v > 0.0 && v < 100.0) {
            return Err(invalid(
                format!("animation robot {name}"),
                v.to_string(),
                "must be a positive length below 100 m",
            ));
        }
    }
    Ok(())
}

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
