//! The crate's one error type.

use std::path::PathBuf;

use fractrack_sim::SimError;

/// Everything that stops the paper's comparison before or while its files are written. A run
/// that diverges is not an error: its outputs are written and marked incomplete.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PaperError {
    /// The built-in study could not be planned, or its runs written (the study's error).
    #[error(transparent)]
    Study(#[from] fractrack_study::StudyError),
    /// A paper scenario is invalid (the scenario's error names the key; boxed: it is large).
    #[error(transparent)]
    Sim(Box<SimError>),
    /// A file could not be written, or is in the way (naming it).
    #[error(transparent)]
    Write(#[from] fractrack_results::writer::WriteError),
    /// Paper run `run` could not be built.
    #[error("paper run {run}")]
    Build {
        /// the run's number
        run: u64,
        /// the scenario's error
        #[source]
        source: Box<SimError>,
    },
    /// Paper run `run` has no trajectory.
    #[error("paper run {run} without a trajectory")]
    NoTrajectory {
        /// the run's number
        run: u64,
    },
    /// The study has no runs.
    #[error("no paper runs")]
    NoRuns,
    /// A directory could not be created.
    #[error("cannot create {}", fractrack_results::escape::shown(path))]
    CreateDir {
        /// the directory
        path: PathBuf,
        /// the operating system's error
        #[source]
        source: std::io::Error,
    },
    /// The report could not be written.
    #[error(
        "cannot write the report under {}",
        fractrack_results::escape::shown(dir)
    )]
    Report {
        /// the output directory
        dir: PathBuf,
        /// the report's error (boxed: it is large, and rare)
        #[source]
        source: Box<fractrack_report::ReportError>,
    },
    /// A run failed (an I/O error of its outputs).
    #[error("run {trajectory} / {controller} failed")]
    Run {
        /// its trajectory
        trajectory: String,
        /// its controller
        controller: String,
        /// what failed
        #[source]
        source: Box<SimError>,
    },
    /// A run was not run (a run before it stopped the study).
    #[error("run {trajectory} / {controller} did not run")]
    NotRun {
        /// its trajectory
        trajectory: String,
        /// its controller
        controller: String,
    },
}

impl From<SimError> for PaperError {
    fn from(e: SimError) -> Self {
        Self::Sim(Box::new(e))
    }
}
