//! The report's pictures besides the paper's figures: the fuzzy scheduler's membership
//! functions and control surfaces with the runs' operating points marked ([`crate::fuzzy_figures`]),
//! and one animation per trajectory ([`crate::animation`]).
//!
//! Files written under the report's directory:
//!
//! ```text
//! <out>/figures/<system>-mf-<variable>.{svg,png}
//! <out>/figures/<system>-surface-<output>-<x>-<y>.{svg,png}
//! <out>/animations/<trajectory>.html      (standalone, for slides)
//! ```

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use fractrack_fuzzy::Engine;
use fractrack_results::signal as sig;

use crate::ReportError;
use crate::animation::{
    AnimatedRun, AnimationInput, AnimationOptions, RobotShape, animation, standalone_html,
};
use crate::fuzzy_plot::{
    FuzzyFigureFiles, FuzzyFigureKind, FuzzyPlotOptions, OperatingPoints, write_fuzzy_figures,
};
use crate::html::{escape_html, inline_svg};
use crate::model::{Comparison, RunData, controller_label};

/// What [`crate::write_report_with`] draws besides the paper's figures.
#[derive(Debug, Clone, PartialEq)]
pub struct Pictures {
    /// the fuzzy gain scheduler to draw (membership functions, surfaces with the runs'
    /// `(e_v, e_ω)` marked); `None`: no scheduler section
    pub scheduler: Option<Engine>,
    /// size and grid of the scheduler's pictures (PNGs follow [`crate::FigureOptions::png`])
    pub fuzzy: FuzzyPlotOptions,
    /// animate every trajectory whose runs all recorded their heading
    pub animations: bool,
    /// frame rate and size of the animations
    pub animation: AnimationOptions,
    /// the robot drawn in the animations
    pub robot: RobotShape,
}

impl Default for Pictures {
    fn default() -> Self {
        Self {
            scheduler: None,
            fuzzy: FuzzyPlotOptions {
                units: scheduler_units(),
                ..Default::default()
            },
            animations: true,
            animation: AnimationOptions::default(),
            robot: RobotShape::default(),
        }
    }
}

/// The units of the scheduler's variables (docs/control.md §2.2; the gains per unit of the
/// v-channel's error, m/s; the ω channel uses the same numbers per rad/s).
pub fn scheduler_units() -> Vec<(String, String)> {
    [
        ("e_v", "m/s"),
        ("e_omega", "rad/s"),
        ("k_p", "N·m/(m/s)"),
        ("k_i", "N·m·s^−λ/(m/s)"),
        ("k_d", "N·m·s^μ/(m/s)"),
    ]
    .into_iter()
    .map(|(a, b)| (a.to_string(), b.to_string()))
    .collect()
}

/// The scheduler inputs `(e_v, e_ω) = (v_ref − v, ω_ref − ω)` of every run with scheduled
/// gains that recorded the velocities and their references (the true velocities: the
/// scheduler's own inputs when there is no measurement noise), as operating points for the
/// surfaces over `e_v` and `e_omega`; `None` if no run did.
pub fn operating_points(c: &Comparison) -> Option<OperatingPoints> {
    let mut points = Vec::new();
    let mut controllers: Vec<&str> = Vec::new();
    let mut trajectories: Vec<&str> = Vec::new();
    for r in &c.runs {
        let s = &r.series;
        let (Some(_), Some(v), Some(v_ref), Some(w), Some(w_ref)) = (
            s.get(&sig::K_P),
            s.get(&sig::V),
            s.get(&sig::V_REF),
            s.get(&sig::OMEGA),
            s.get(&sig::OMEGA_REF),
        ) else {
            continue;
        };
        points.extend(
            v_ref
                .iter()
                .zip(v)
                .zip(w_ref.iter().zip(w))
                .map(|((vr, v), (wr, w))| (vr - v, wr - w)),
        );
        let label = controller_label(&r.controller);
        if !controllers.contains(&label) {
            controllers.push(label);
        }
        if !trajectories.contains(&r.trajectory.as_str()) {
            trajectories.push(&r.trajectory);
        }
    }
    (!points.is_empty()).then(|| OperatingPoints {
        label: format!(
            "{} on {} trajectories, every stored sample",
            controllers.join(" and "),
            trajectories.len()
        ),
        x_input: "e_v".to_string(),
        y_input: "e_omega".to_string(),
        points,
    })
}

/// One trajectory's animation, written: its piece of the report's animations section and
/// its standalone page.
#[derive(Debug, Clone)]
pub(crate) struct DrawnAnimation {
    /// the section's HTML for this trajectory (heading, animation, note)
    pub html: String,
    /// `<out>/animations/<trajectory>.html`
    pub page: PathBuf,
}

/// The animation input of one trajectory of a comparison (its reference from the run with
/// the most samples), if it has runs and every one recorded its heading.
pub fn animation_input<'a>(
    c: &'a Comparison,
    trajectory: &'a str,
    robot: RobotShape,
) -> Option<AnimationInput<'a>> {
    let runs: Vec<&RunData> = c.runs_of(trajectory).collect();
    if runs.is_empty()
        || runs
            .iter()
            .any(|r| r.series.get(&sig::PHI).is_none_or(<[f64]>::is_empty))
    {
        return None;
    }
    let reference = runs.iter().max_by_key(|r| r.series.values(&sig::T).len())?;
    Some(AnimationInput {
        trajectory,
        t_ref: reference.series.values(&sig::T),
        x_ref: reference.series.values(&sig::X_D),
        y_ref: reference.series.values(&sig::Y_D),
        runs: runs
            .iter()
            .map(|r| AnimatedRun {
                controller: &r.controller,
                t: r.series.values(&sig::T),
                x: r.series.values(&sig::X),
                y: r.series.values(&sig::Y),
                phi: r.series.values(&sig::PHI),
            })
            .collect(),
        robot,
    })
}

/// Draws the scheduler's pictures (if [`Pictures::scheduler`]), writes their files under
/// `out_dir/figures/`, and returns the report's scheduler section and the files.
pub(crate) fn write_scheduler(
    c: &Comparison,
    p: &Pictures,
    out_dir: &Path,
    png: bool,
) -> Result<(String, Vec<FuzzyFigureFiles>), ReportError> {
    let mut html = String::new();
    let Some(engine) = &p.scheduler else {
        return Ok((html, Vec::new()));
    };
    let overlay = operating_points(c).filter(|o| {
        engine.input_index(&o.x_input).is_some() && engine.input_index(&o.y_input).is_some()
    });
    let opts = FuzzyPlotOptions {
        png,
        ..p.fuzzy.clone()
    };
    let (figures, files) =
        write_fuzzy_figures(engine, overlay.as_ref(), &out_dir.join("figures"), &opts)?;
    let _ = writeln!(
        html,
        "<h2>The fuzzy gain scheduler</h2>\n<p class=\"note\">The scheduler `{}` of the \
         fuzzy controllers (docs/control.md §2.2): its terms, then its gains over the two \
         inputs, computed by the system itself{}.</p>",
        escape_html(&engine.name),
        match &overlay {
            Some(o) => format!(
                ", with the {} operating points of the runs marked",
                o.points.len()
            ),
            None => String::new(),
        }
    );
    let mut in_surfaces = false;
    for f in &figures {
        if matches!(f.kind, FuzzyFigureKind::Surface { .. }) && !in_surfaces {
            in_surfaces = true;
            html.push_str("<h3>Control surfaces</h3>\n");
        } else if !in_surfaces && matches!(f.kind, FuzzyFigureKind::Input { index: 0 }) {
            html.push_str("<h3>Membership functions</h3>\n");
        }
        let _ = writeln!(
            html,
            "<figure>\n{}\n<figcaption>{} ({}.svg)</figcaption>\n</figure>",
            inline_svg(&f.svg),
            escape_html(&f.caption),
            escape_html(&f.stem)
        );
    }
    Ok((html, files))
}

/// Draws the animation of `traj` (if its runs all recorded their heading), writes its page
/// `out_dir/animations/<traj>.html`, and returns it with its piece of the report's section.
pub(crate) fn write_animation(
    c: &Comparison,
    traj: &str,
    p: &Pictures,
    out_dir: &Path,
) -> Result<Option<DrawnAnimation>, ReportError> {
    let Some(input) = animation_input(c, traj, p.robot) else {
        return Ok(None);
    };
    let anim = animation(&input, &p.animation)?;
    let dir = out_dir.join("animations");
    std::fs::create_dir_all(&dir).map_err(|e| ReportError::io(&dir, e))?;
    let page = dir.join(format!("{traj}.html"));
    let title = format!("{traj}: the robots of the comparison");
    fractrack_results::writer::write_file(&page, standalone_html(&anim, &title).as_bytes())?;
    let html = format!(
        "<h3>{t}</h3>\n{}<p class=\"note\">{} frames, one every {:.3} s of simulated \
         time; also as a page of its own: animations/{t}.html</p>\n",
        anim.html,
        anim.frames,
        anim.frame_dt,
        t = escape_html(traj)
    );
    Ok(Some(DrawnAnimation { html, page }))
}

/// The report's animations section of the trajectories' animations, in order (empty without
/// any).
pub(crate) fn animations_section(animations: &[&DrawnAnimation]) -> String {
    if animations.is_empty() {
        return String::new();
    }
    let mut html = String::from(
        "<h2>Animations</h2>\n<p class=\"note\">Each controller's robot (footprint \
         2b × 2b around the axle midpoint, wheels, heading wedge) on the reference \
         path, the ring the reference point; play, pause, drag the slider. Nothing is \
         loaded from elsewhere.</p>\n",
    );
    for a in animations {
        html.push_str(&a.html);
    }
    html
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn operating_points_come_from_the_fuzzy_runs() {
        let c = crate::synthetic::comparison(50);
        let o = operating_points(&c).unwrap();
        // 2 fuzzy controllers × 5 trajectories × 50 samples
        assert_eq!(o.points.len(), 500);
        assert!(
            o.label.starts_with("Fuzzy-PID and Fuzzy-FOPIDF on 5"),
            "{}",
            o.label
        );
        let mut none = c.clone();
        for r in &mut none.runs {
            r.series = r.series.clone().without(sig::K_P);
        }
        assert!(operating_points(&none).is_none());
    }

    #[test]
    fn a_trajectory_without_headings_is_not_animated() {
        let mut c = crate::synthetic::comparison(50);
        c.runs[0].series = c.runs[0].series.clone().without(sig::PHI);
        assert!(animation_input(&c, "line", RobotShape::default()).is_none());
        assert!(animation_input(&c, "nowhere", RobotShape::default()).is_none());
        assert_eq!(
            animation_input(&c, "circle", RobotShape::default())
                .unwrap()
                .runs
                .len(),
            4
        );
    }
}
