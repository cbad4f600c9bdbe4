//! Figures, metrics tables and the self-contained HTML report of a controller comparison.
//!
//! The input is a [`Comparison`]: a [`Setup`] (key/value text) and one [`RunData`] per
//! (trajectory, controller), each with its sampled [`Series`] and its [`Metrics`]
//! (docs/scenarios.md §4, SI units, `None` = "never"): the simulation's own metrics type and its
//! table [`METRICS`] (key, label, unit, what "none" prints), so a metric is named in one place.
//!
//! The outputs:
//!
//! - [`format_table`]: a plain-text table for a terminal, rows trajectory × controller,
//!   columns IAE, RMSE, max error in the last half, convergence time to 5 cm, rise time and
//!   peak torque, the lowest value per trajectory marked `*`;
//! - [`write_metrics_csv`]: `metrics.csv`, every metric of every run (`None` = empty field);
//! - [`write_figures`]: per trajectory the path in the plane, x(t) with e_X, y(t) with e_Y and
//!   the scheduled gains of the fuzzy controllers (plus the wheel torques), as SVG and PNG,
//!   with an embedded font;
//! - [`write_report`]: all of the above plus `report.html`, one page with the figures inline,
//!   the setup, the table, and statements computed from the numbers: the best controller per
//!   trajectory and metric, whether the paper's claims (Fuzzy-FOPIDF best on all five
//!   trajectories; rise time under 5 s) hold, and the peak torques against what a Pioneer
//!   3-DX's drive sustains ([`ActuatorReference::pioneer_3dx`]).
//!
//! ## Ranking
//!
//! Lower is better for every metric. A metric counts only if it is finite and its run is
//! complete; "never" (`None`), non-finite values and incomplete runs rank last and are not
//! marked best. Ties are all marked.
//!
//! ## Files written by [`write_report`]
//!
//! ```text
//! <out>/report.html
//! <out>/metrics.csv
//! <out>/figures/<trajectory>-{path,x,y,error,torque,gains}.{svg,png}
//! <out>/figures/<system>-mf-<variable>.{svg,png}             (with Pictures::scheduler)
//! <out>/figures/<system>-surface-<output>-<x>-<y>.{svg,png}
//! <out>/animations/<trajectory>.html                         (runs with headings)
//! ```
//!
//! The page also shows the fuzzy scheduler's pictures ([`fuzzy_figures`], the runs' scheduler
//! inputs marked on its surfaces) and one animation per trajectory ([`animation`]), as set by
//! [`ReportOptions::pictures`].
//!
//! Every file is written atomically through the one writer, [`fractrack_sim::writer`]
//! (an exclusive, unpredictably named temporary in the same directory, then a rename).
//!
//! # Example
//! ```
//! use fractrack_report::*;
//! use fractrack_sim::signal::{T, TAU_L, TAU_R, X, X_D, Y, Y_D};
//! let t: Vec<f64> = (0..=100).map(|k| k as f64 * 0.1).collect();
//! let run = |ctrl: &str, lag: f64, iae: f64| RunData {
//!     trajectory: "line".into(),
//!     controller: ctrl.into(),
//!     series: Series::default()
//!         .with(T, t.clone())
//!         .with(X_D, t.iter().map(|t| 0.3 * t).collect())
//!         .with(Y_D, t.iter().map(|t| 0.3 * t).collect())
//!         .with(X, t.iter().map(|t| 0.3 * (t - lag).max(0.0)).collect())
//!         .with(Y, t.iter().map(|t| 0.3 * (t - lag).max(0.0)).collect())
//!         .with(TAU_R, vec![0.5; t.len()])
//!         .with(TAU_L, vec![0.5; t.len()]),
//!     metrics: Metrics { iae, rise_time: Some(2.0), peak_torque: 0.5,
//!                        ..Metrics::UNAVAILABLE },
//!     incomplete: None,
//! };
//! let cmp = Comparison {
//!     setup: Setup::new("demo").with("dt", "0.1 s"),
//!     runs: vec![run("pid", 0.5, 0.4), run("fuzzy-fopidf", 0.2, 0.2)],
//! };
//! println!("{}", format_table(&cmp));
//! let dir = tempfile::tempdir().unwrap();
//! let opts = ReportOptions { figures: FigureOptions { png: false, ..Default::default() },
//!                            ..Default::default() };
//! let files = write_report_with(&cmp, dir.path(), &opts).unwrap();
//! assert!(std::fs::read_to_string(&files.html).unwrap().contains("Fuzzy-FOPIDF"));
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod analysis;
mod animation;
mod claims;
mod distribution_plot;
mod error;
mod figures;
mod fuzzy_plot;
mod html;
mod model;
pub mod palette;
mod pictures;
mod study_data;
pub mod study_report;
mod study_text;
pub mod synthetic;
mod table;

use std::path::{Path, PathBuf};

pub use analysis::{
    BestEntry, ClaimCheck, Findings, PAPER_RISE_TIME_LIMIT, TorqueFinding, TorqueRow, Verdict,
    analyse, best_table, check_claims, mean_ranking, torque_finding,
};
pub use animation::{
    AnimatedRun, Animation, AnimationInput, AnimationOptions, RobotShape, animation,
    size_bound as animation_size_bound, standalone_html as standalone_animation_html,
};
pub use error::ReportError;
pub use figures::{
    DEFAULT_DRIVE_TORQUE, FigureFiles, FigureKind, FigureOptions, LIMIT_COLOR, REFERENCE_COLOR,
    RenderedFigure, TORQUE_ZOOM_FACTOR, controller_color, ensure_font, minmax_indices,
    paper_figures, render_svg_figures, render_svg_figures_of, stride_indices, write_figures,
    write_figures_of,
};
pub use fractrack_sim::metrics::{METRICS, Metric, NoValue};
pub use fuzzy_plot::{
    FuzzyFigure, FuzzyFigureFiles, FuzzyFigureKind, FuzzyPlotOptions, OperatingPoints, Saturation,
    Surface, contour_lines, fuzzy_figures, saturation, surfaces_over, write_fuzzy_figures,
};
pub use html::{escape_html, render_html, render_html_with};
pub use model::{
    ActuatorReference, Comparison, Metrics, PROPOSED_CONTROLLER, RunData, Series, Setup,
    controller_label,
};
pub use pictures::{Pictures, animation_input, operating_points, scheduler_units};
pub use study_report::{StudyReportFiles, StudyReportOptions, write_study_report};
pub use table::{
    TABLE_COLUMNS, best_controllers, format_cell, format_table, format_value, metrics_csv,
    rank_value, write_metrics_csv,
};

/// Options of [`write_report_with`].
#[derive(Debug, Clone, PartialEq)]
pub struct ReportOptions {
    /// figure size, decimation and whether PNGs are written
    pub figures: FigureOptions,
    /// the actuator the peak torques are compared with (`None`: no comparison);
    /// default [`ActuatorReference::pioneer_3dx`]
    pub actuator: Option<ActuatorReference>,
    /// the scheduler's pictures and the animations (`None`: neither); default: animations
    /// only (set [`Pictures::scheduler`] to draw a fuzzy scheduler)
    pub pictures: Option<Pictures>,
}

impl Default for ReportOptions {
    fn default() -> Self {
        Self {
            figures: FigureOptions::default(),
            actuator: Some(ActuatorReference::pioneer_3dx()),
            pictures: Some(Pictures::default()),
        }
    }
}

/// The files [`write_report`] wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReportFiles {
    /// `<out>/report.html`
    pub html: PathBuf,
    /// `<out>/metrics.csv`
    pub metrics_csv: PathBuf,
    /// every figure's SVG (and PNG) under `<out>/figures/`
    pub figures: Vec<FigureFiles>,
    /// the scheduler's figures under `<out>/figures/`
    pub fuzzy_figures: Vec<FuzzyFigureFiles>,
    /// the standalone animation pages `<out>/animations/<trajectory>.html`
    pub animations: Vec<PathBuf>,
}

/// Writes the whole report with [`ReportOptions::default`]: `report.html`, `metrics.csv` and
/// the figures under `out_dir` (created if missing).
pub fn write_report(c: &Comparison, out_dir: &Path) -> Result<ReportFiles, ReportError> {
    write_report_with(c, out_dir, &ReportOptions::default())
}

/// The metrics table's file name in a report directory.
pub const METRICS_CSV_FILE: &str = "metrics.csv";
/// The report page's file name in a report directory.
pub const REPORT_FILE: &str = "report.html";

/// Writes the whole report with the given options.
pub fn write_report_with(
    c: &Comparison,
    out_dir: &Path,
    opts: &ReportOptions,
) -> Result<ReportFiles, ReportError> {
    c.validate()?;
    opts.figures.validate()?;
    std::fs::create_dir_all(out_dir).map_err(|e| ReportError::io(out_dir, e))?;
    let mut figure_opts = opts.figures.clone();
    if figure_opts.torque_reference.is_none() {
        figure_opts.torque_reference = opts.actuator.as_ref().map(|a| a.continuous_torque);
    }
    let (rendered, figures) = write_figures(c, &out_dir.join("figures"), &figure_opts)?;
    let metrics_csv = out_dir.join(METRICS_CSV_FILE);
    write_metrics_csv(c, &metrics_csv)?;
    let findings = analyse(c, opts.actuator.as_ref());
    let pictures = match &opts.pictures {
        Some(p) => pictures::write_pictures(c, p, out_dir, opts.figures.png)?,
        None => pictures::PictureOutput::default(),
    };
    let page = render_html_with(c, &findings, &rendered, &pictures.html);
    let html = out_dir.join(REPORT_FILE);
    fractrack_sim::writer::write_file(&html, page.as_bytes())?;
    Ok(ReportFiles {
        html,
        metrics_csv,
        figures,
        fuzzy_figures: pictures.fuzzy,
        animations: pictures.animations,
    })
}
