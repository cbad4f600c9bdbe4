//! Studies: many runs of one base scenario, varied along named axes, with the statistics that
//! say which controller is better and how sure that is (docs/studies.md).
//!
//! # From a file to the answer
//!
//! 1. [`study_file::StudyFile`] reads `[study]`, `[grid]` and `[random]` (keys in file order;
//!    every mistake an error naming the key and value).
//! 2. [`plan::Plan`] builds every grid cell's scenario at the TOML level (base → axes → grid
//!    keys, [`overrides`]) and checks it with the scenario's own parser before any run
//!    ([`scenario_api`] is the only contact with the scenario). Run `k` is replicate
//!    `k mod R` of cell `⌊k/R⌋`; its seed is `s_r = mix(seed + r)` ([`seed`]) and its
//!    `[random]` draws come from SplitMix64 started at `s_r` ([`distribution`]), whatever the
//!    cell: common random numbers, so that comparisons are paired.
//! 3. [`execute::execute`] runs a directory's runs in parallel (rayon) and
//!    [`output::Writer`] appends them to `runs.csv` and `failures.csv` in run order
//!    ([`record`], [`columns`]); [`shard::Shard`] selects `run mod N = K`; [`output::merge`]
//!    joins shards; `--resume` keeps what is recorded.
//! 4. [`output::finalize`] reads `runs.csv` back and streams it through
//!    [`aggregate::StudyStats`] into `summary.csv` and `ranking.csv` ([`stats`]: mean, sample
//!    sd, numpy-linear percentiles, Student-t intervals, tie-averaged ranks with failures last,
//!    shared `p_best`, paired differences against the best, the Wilcoxon signed-rank test as
//!    scipy computes it, Holm's adjustment). The statistics are a function of `runs.csv`
//!    alone, so a whole study, a resumed one and a merge of shards write the same bytes.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod aggregate;
pub mod columns;
pub mod combined;
pub mod distribution;
pub mod error;
pub mod execute;
pub mod output;
pub mod output_parquet;
pub mod overrides;
pub mod plan;
pub mod record;
pub mod results;
pub mod runner;
pub mod scenario_api;
pub mod seed;
pub mod shard;
pub mod study_file;
pub mod study_run;
pub mod threads;
pub mod timeseries_options;
pub mod warnings;

pub use error::{DirectoryError, FileError, StudyError};
