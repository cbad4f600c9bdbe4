//! The crate's one error type.

use std::path::PathBuf;

/// Everything that can go wrong while turning a [`crate::Comparison`] into files.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// Creating, writing or renaming a file or directory failed.
    #[error("I/O error on {path}: {source}")]
    Io {
        /// the file or directory concerned
        path: PathBuf,
        /// the operating-system error
        #[source]
        source: std::io::Error,
    },
    /// plotters failed to draw or encode a figure.
    #[error("plotting figure {figure} failed: {message}")]
    Plot {
        /// the figure's file stem, e.g. `circle-path`
        figure: String,
        /// plotters' error text
        message: String,
    },
    /// The embedded font could not be parsed (a build problem, not user input).
    #[error("the embedded font {name} could not be registered with plotters")]
    Font {
        /// font file name
        name: &'static str,
    },
    /// Writing the CSV table failed.
    #[error("writing CSV {path}: {message}")]
    Csv {
        /// the CSV file
        path: PathBuf,
        /// the csv crate's error text
        message: String,
    },
    /// A study directory's file could not be read back (the error names it).
    #[error(transparent)]
    Results(#[from] fractrack_results::ResultsError),
    /// The comparison has no runs.
    #[error("the comparison has no runs")]
    NoRuns,
    /// A trajectory or controller name cannot be used (it becomes part of a file name).
    #[error(
        "invalid {field} name {value:?}: use 1 to 100 characters from A-Z a-z 0-9 . _ - (not starting with '.')"
    )]
    InvalidName {
        /// `trajectory` or `controller`
        field: &'static str,
        /// the offending name
        value: String,
    },
    /// Two runs have the same trajectory and controller.
    #[error("duplicate run {trajectory}/{controller}")]
    DuplicateRun {
        /// trajectory name
        trajectory: String,
        /// controller name
        controller: String,
    },
    /// A time series' columns do not all have the length of `t`.
    #[error(
        "run {trajectory}/{controller}: series column `{field}` has {len} samples but `t` has {expected}"
    )]
    SeriesLength {
        /// trajectory name
        trajectory: String,
        /// controller name
        controller: String,
        /// the column name, e.g. `x_d`
        field: &'static str,
        /// its length
        len: usize,
        /// the length of `t`
        expected: usize,
    },
    /// A report option is out of range.
    #[error("invalid report option {option} = {value}: {reason}")]
    InvalidOption {
        /// option name
        option: &'static str,
        /// the value given
        value: String,
        /// what is allowed
        reason: &'static str,
    },
    /// A fuzzy system could not be built or evaluated for its plots.
    #[error("fuzzy system {system}: {source}")]
    Fuzzy {
        /// the system's name
        system: String,
        /// the engine's error
        #[source]
        source: fractrack_fuzzy::FuzzyError,
    },
    /// Data given to a plot or an animation is unusable (lengths, non-finite values, ranges).
    #[error("{what} = {value}: {reason}")]
    InvalidData {
        /// what the value is, e.g. `animation circle/pid: phi`
        what: String,
        /// the offending value or length
        value: String,
        /// what is required
        reason: &'static str,
    },
}

impl From<fractrack_results::writer::WriteError> for ReportError {
    fn from(e: fractrack_results::writer::WriteError) -> Self {
        Self::Io {
            path: e.path,
            source: e.source,
        }
    }
}

impl ReportError {
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }
}
