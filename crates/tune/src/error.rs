//! The crate's one error type.

use std::path::PathBuf;

use fractrack_sim::SimError;

/// Everything that stops a tuning: an unreadable or invalid tuning file, a training or
/// held-out scenario that does not build, an optimiser option out of range, a file that cannot
/// be written. A run that diverges is not an error: it scores `J = 1 m`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TuneError {
    /// A file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// the file
        path: PathBuf,
        /// the I/O error
        source: std::io::Error,
    },
    /// The tuning file is not valid TOML (the parser's message names line and column).
    #[error("{origin}: invalid TOML: {message}")]
    Toml {
        /// the file
        origin: String,
        /// the parser's message
        message: String,
    },
    /// A key has a value it cannot have, or is not a key of the tuning file.
    #[error("{origin}: {key} = {value}: {message}")]
    Key {
        /// the file (or `tune options` for options given in code)
        origin: String,
        /// the key with its section, e.g. `[tune] budget`
        key: String,
        /// the offending value as TOML
        value: String,
        /// what is wrong
        message: String,
    },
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
