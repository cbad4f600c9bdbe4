//! The errors of the benchmark.

use std::path::PathBuf;

/// What can go wrong setting up or writing the benchmark.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// a selected path, plant or controller that the benchmark does not have
    #[error("unknown {what} `{value}`, expected one of {known}")]
    UnknownName {
        /// `path`, `plant` or `controller`
        what: &'static str,
        /// the name given
        value: String,
        /// the names there are
        known: String,
    },
    /// a run's scenario that does not build (a tracker's defaults out of range, …)
    #[error("run {path}/{plant}/{controller}: {source}")]
    Run {
        /// the path
        path: String,
        /// the plant
        plant: String,
        /// the controller
        controller: String,
        /// what the simulator said (boxed: it is large)
        #[source]
        source: Box<fractrack_sim::SimError>,
    },
    /// a file or directory that cannot be written
    #[error("cannot write {}: {source}", path.display())]
    Io {
        /// the file
        path: PathBuf,
        /// why
        #[source]
        source: std::io::Error,
    },
    /// a file the atomic writer cannot write
    #[error(transparent)]
    Write(#[from] fractrack_results::writer::WriteError),
    /// a figure that cannot be drawn
    #[error(transparent)]
    Report(#[from] fractrack_report::ReportError),
}
