//! The crate's one error type.

use std::path::PathBuf;

use fractrack_sim::SimError;

/// Everything that stops a study before (or instead of) running it: an unreadable or invalid
/// study file, a grid cell whose scenario cannot be built, a bad `--shard`, shards that do not
/// fit together. A run that fails is not an error of the study: it is recorded as `failed`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StudyError {
    /// An input file (a study file, a tuning file, a table it names) could not be read, is
    /// not valid TOML, or has a key with a value it cannot have.
    #[error(transparent)]
    File(#[from] FileError),
    /// A file could not be written (the one atomic writer's error, naming the file).
    #[error(transparent)]
    Write(#[from] fractrack_results::writer::WriteError),
    /// A table of the study directory could not be read back (the error names the file).
    #[error(transparent)]
    Results(#[from] fractrack_results::ResultsError),
    /// A grid or random key or value does not give a valid scenario (a key that is not a
    /// scenario key, a value of the wrong type, a grid value that cannot be built).
    #[error("{origin}: {what}: {source}")]
    Scenario {
        /// the study file
        origin: String,
        /// the key and value to blame, with the cell, e.g. `[grid] robot.mass = -1.0 (cell 2:
        /// trajectory = "line", robot.mass = -1.0)`
        what: String,
        /// the scenario's own error
        #[source]
        source: Box<SimError>,
    },
    /// The base scenario could not be read or is invalid.
    #[error("{origin}: [study] base = {value}: {source}")]
    Base {
        /// the study file
        origin: String,
        /// the `base` value
        value: String,
        /// the scenario's error
        #[source]
        source: Box<SimError>,
    },
    /// A grid with more cells than a study may have ([`crate::study_file::MAX_CELLS`]),
    /// counted from the axes' lengths before any cell is built.
    #[error("{origin}: [grid] has {count} cells ({axes}), more than the {limit} a study may have")]
    TooManyCells {
        /// the study file
        origin: String,
        /// each grid key with its number of values, `key (n values) × …`
        axes: String,
        /// the number of cells (`more than 2⁶⁴` when it does not fit in 64 bits)
        count: String,
        /// the limit
        limit: u64,
    },
    /// More runs (cells × replicates) than a study may have ([`crate::study_file::MAX_RUNS`]).
    #[error(
        "{origin}: {cells} cells × [study] replicates = {replicates} is {count} runs, more \
         than the {limit} a study may have"
    )]
    TooManyRuns {
        /// the study file
        origin: String,
        /// the number of grid cells
        cells: u64,
        /// `[study] replicates`
        replicates: u64,
        /// the number of runs (`more than 2⁶⁴` when it does not fit in 64 bits)
        count: String,
        /// the limit
        limit: u64,
    },
    /// `--shard K/N` is malformed.
    #[error("--shard {value}: {message}")]
    Shard {
        /// the argument as given
        value: String,
        /// what is wrong
        message: &'static str,
    },
    /// Shard or study directories that do not fit together (see [`DirectoryError`]).
    #[error(transparent)]
    Directory(#[from] DirectoryError),
    /// `--threads N` cannot be used.
    #[error("--threads {value}: {message}")]
    Threads {
        /// the number given
        value: usize,
        /// what is wrong
        message: String,
    },
    /// A run's outputs (its directory, time series, `metrics.json`, `scenario.toml`) could not
    /// be written — a full disk, a directory in the way: the study stops and the run is not
    /// recorded, so `--resume` runs it again once the cause is gone. (A run is `failed` only
    /// for what the run itself did.)
    #[error(
        "run {run}: {source}; the run is not recorded (`--resume` runs it again once this is fixed)"
    )]
    RunOutput {
        /// the run number
        run: u64,
        /// the simulator's output error (it names the file and the operating system's error)
        #[source]
        source: Box<SimError>,
    },
    /// The study directory (or a shard being merged) is in use by another process.
    #[error(transparent)]
    Locked(#[from] fractrack_results::lock::LockError),
    /// The thread writing a study's runs panicked (a bug: nothing a study file can cause).
    #[error("the thread writing the runs panicked")]
    WriterPanicked,
    /// A representative run (`[study] timeseries = "representative"`) did not end `ok` when
    /// re-run for its time series.
    #[error("representative run {run}: {message}")]
    Representative {
        /// the run number
        run: u64,
        /// why it failed or diverged
        message: String,
    },
}

/// What can be wrong with an input file of keys and values (a study file, a tuning file, the
/// tables they name): shared by the study's and the tuning's errors, each naming the file and
/// the key.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FileError {
    /// The file could not be read.
    #[error("cannot read {}: {source}", fractrack_results::escape::shown(path))]
    Read {
        /// the file
        path: PathBuf,
        /// the I/O error
        source: std::io::Error,
    },
    /// The file is not valid TOML (the parser's message names line and column).
    #[error("{origin}: invalid TOML: {message}")]
    Toml {
        /// the file
        origin: String,
        /// the parser's message
        message: String,
    },
    /// A key has a value it cannot have, or is not a key of the file.
    #[error("{origin}: {key} = {value}: {message}")]
    Key {
        /// the file
        origin: String,
        /// the key with its section, e.g. `[grid] controller.torque_limit`
        key: String,
        /// the offending value as TOML
        value: String,
        /// what is wrong
        message: String,
    },
    /// A key the file needs is absent.
    #[error("{origin}: missing {key}: {message}")]
    Missing {
        /// the file
        origin: String,
        /// the missing key or axis
        key: String,
        /// why it is needed
        message: String,
    },
}

/// Study or shard directories that do not fit together, naming the directories, shards and
/// runs: a directory resumed with another study or shard, shards of another study, overlapping
/// or missing shards, a table that is not the study's.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DirectoryError {
    /// `--resume` on a directory of another study.
    #[error(
        "--resume: {} holds another study (its study.toml differs)",
        fractrack_results::escape::shown(dir)
    )]
    ResumeOtherStudy {
        /// the directory
        dir: PathBuf,
    },
    /// `--resume` on a directory written for another shard.
    #[error(
        "--resume: {} was written for shard {recorded}, not {given}",
        fractrack_results::escape::shown(dir)
    )]
    ResumeOtherShard {
        /// the directory
        dir: PathBuf,
        /// the shard its `shard.txt` names, or `(whole study)`
        recorded: String,
        /// the shard asked for, or `(whole study)`
        given: String,
    },
    /// A run handed to the writer out of order (a bug of the caller).
    #[error("run {run} written out of order (expected {expected:?})")]
    OutOfOrder {
        /// the run handed
        run: u64,
        /// the run the writer expected, if any is pending
        expected: Option<u64>,
    },
    /// A run number that is not in the study.
    #[error("run {run} is not in the study")]
    NotInStudy {
        /// the run number
        run: u64,
    },
    /// A table of a study directory that is not the study's or is malformed.
    #[error("{}: {message}", fractrack_results::escape::shown(path))]
    Table {
        /// the file
        path: PathBuf,
        /// what is wrong
        message: String,
    },
    /// A shard of another study than the first shard's.
    #[error(
        "{shard} belongs to another study (its study.toml differs from {})",
        fractrack_results::escape::shown(first)
    )]
    OtherStudy {
        /// the shard directory, as named
        shard: String,
        /// the first shard directory
        first: PathBuf,
    },
    /// Shards written with different time-series formats.
    #[error(
        "{} holds {parquet} and {} does not: the shards were run with different time-series \
         formats (--format)",
        fractrack_results::escape::shown(with),
        fractrack_results::escape::shown(without)
    )]
    MixedFormats {
        /// the runs table's Parquet file name
        parquet: &'static str,
        /// a shard with it
        with: PathBuf,
        /// a shard without it
        without: PathBuf,
    },
    /// `--out` is one of the shards.
    #[error("--out {} is one of the shards", fractrack_results::escape::shown(out))]
    OutIsShard {
        /// the output directory
        out: PathBuf,
    },
    /// A shard's table lacks one of its runs.
    #[error("{shard}: {file} lacks run {run} of its shard {range}")]
    ShardLacksRun {
        /// the shard directory, as named
        shard: String,
        /// `runs.csv` or `failures.csv`
        file: &'static str,
        /// the run
        run: u64,
        /// the shard, `K/N`
        range: String,
    },
    /// A shard's `runs.csv` holds more runs than its shard has.
    #[error("{shard}: {file} holds runs beyond its shard {range}")]
    ShardBeyond {
        /// the shard directory, as named
        shard: String,
        /// `runs.csv`
        file: &'static str,
        /// the shard, `K/N`
        range: String,
    },
    /// Two shards hold the same run.
    #[error("shards overlap: run {run} is in both {a} (shard {a_shard}) and {b} (shard {b_shard})")]
    Overlap {
        /// the run
        run: u64,
        /// one shard directory and its shard
        a: String,
        /// `K/N` of `a`
        a_shard: String,
        /// the other shard directory
        b: String,
        /// `K/N` of `b`
        b_shard: String,
    },
    /// No shard holds some runs.
    #[error("shards missing: {missing} (run {run} is in none of the shards given: {have})")]
    MissingShard {
        /// the shards missing, `K/N`, comma-separated
        missing: String,
        /// the first run that no shard holds
        run: u64,
        /// the shards given, `DIR (K/N)`, comma-separated
        have: String,
    },
    /// One shard given twice.
    #[error("shard {shard} is given twice: {first} and {second}")]
    GivenTwice {
        /// the shard, `K/N`
        shard: String,
        /// where it was given first
        first: String,
        /// and again
        second: String,
    },
}
