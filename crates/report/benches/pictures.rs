//! Cost of the report's pictures: each kind of trajectory figure (SVG, a paper-sized synthetic
//! comparison, 5 trajectories × 4 controllers sampled every 10 ms as `fractrack paper` stores
//! them), the fuzzy scheduler's pictures (membership functions and the three surfaces on an
//! 81 × 81 grid, with operating points), and the five trajectory animations.
//!
//! ```text
//! CARGO_TARGET_DIR=... cargo bench -p fractrack-report --bench pictures
//! ```
//! Each trajectory-figure bench also builds the (decimated) descriptions of the other kinds,
//! which is shared work; `all_kinds` is the whole set once.

use std::path::PathBuf;
use std::sync::LazyLock;

use fractrack_fuzzy::Engine;
use fractrack_report::{
    AnimationOptions, Comparison, FigureKind, FigureOptions, FuzzyPlotOptions, OperatingPoints,
    RobotShape, animation, animation_input, fuzzy_figures, render_svg_figures,
    render_svg_figures_of, surfaces_over, synthetic,
};

static REPORT: LazyLock<Comparison> = LazyLock::new(|| synthetic::comparison_sampled(0.01));
static SCHEDULER: LazyLock<Engine> = LazyLock::new(|| {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fis/fuzzy-fopidf.fll");
    fractrack_formats::read_path(&path).expect("the shipped scheduler")
});
/// 20 000 operating points spread over and beyond the ranges.
static POINTS: LazyLock<OperatingPoints> = LazyLock::new(|| OperatingPoints {
    label: "bench".into(),
    x_input: "e_v".into(),
    y_input: "e_omega".into(),
    points: (0..20_000)
        .map(|k| {
            let t = f64::from(k) * 0.01;
            (1.3 * (0.7 * t).sin(), 2.5 * (1.1 * t).cos())
        })
        .collect(),
});
fn main() {
    divan::main();
}

fn opts() -> FigureOptions {
    FigureOptions {
        torque_reference: Some(3.0),
        ..Default::default()
    }
}

#[divan::bench(sample_count = 10, args = FigureKind::ALL)]
fn trajectory_figure_svg(kind: FigureKind) -> usize {
    render_svg_figures_of(&REPORT, &opts(), &[kind]).map_or(0, |f| f.len())
}

#[divan::bench(sample_count = 10)]
fn all_kinds() -> usize {
    render_svg_figures(&REPORT, &opts()).map_or(0, |f| f.len())
}

#[divan::bench(sample_count = 10)]
fn scheduler_surfaces_evaluation_81x81() -> usize {
    surfaces_over(&SCHEDULER, 0, 1, 81).map_or(0, |s| s.len())
}

#[divan::bench(sample_count = 10)]
fn scheduler_pictures_svg_with_points() -> usize {
    let opts = FuzzyPlotOptions {
        png: false,
        ..Default::default()
    };
    fuzzy_figures(&SCHEDULER, Some(&POINTS), &opts).map_or(0, |f| f.len())
}

#[divan::bench(sample_count = 10)]
fn animations_five_trajectories() -> usize {
    let c = &*REPORT;
    c.trajectories()
        .into_iter()
        .filter_map(|traj| animation_input(c, traj, RobotShape::default()))
        .map(|input| animation(&input, &AnimationOptions::default()).map_or(0, |a| a.html.len()))
        .sum()
}
