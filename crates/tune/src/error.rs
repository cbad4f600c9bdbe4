//! The crate's one error type.

use fractrack_sim::SimError;

/// Everything that stops a tuning: an unreadable or invalid tuning file, a training or
/// held-out scenario that does not build, an optimiser option out of range, a file that cannot
/// be written. A run that diverges is not an error: it scores `J = 1 m`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TuneError {
    /// The tuning file (or a file it names) could not be read, is not valid TOML, or has a
    /// key with a value it cannot have (the file and key named; `tune options` as the file
    /// for options given in code).
    #[error(transparent)]
    File(#[from] fractrack_study::FileError),
    /// A scenario the objective runs cannot be read or built.
    #[error("{what}: {source}")]
    Scenario {
        /// which scenario, e.g. `training scenario "line" with controller pid`
        what: String,
        /// the scenario's own error
        #[source]
        source: Box<SimError>,
    },
    /// A study-side helper failed (reading a controller file).
    #[error(transparent)]
    Study(#[from] fractrack_study::StudyError),
    /// A file could not be written (the one atomic writer's error, naming the file).
    #[error(transparent)]
    Write(#[from] fractrack_results::writer::WriteError),
    /// The convergence figure could not be drawn.
    #[error("figure {figure}: {message}")]
    Figure {
        /// the figure's file name
        figure: String,
        /// what went wrong
        message: String,
    },
}
