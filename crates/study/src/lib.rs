//! Studies: many runs of one base scenario, varied along named axes, with the statistics that
//! say which controller is better and how sure that is (docs/studies.md).
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod distribution;
pub mod error;
pub mod overrides;
pub mod seed;
pub mod stats;
pub mod study_file;

pub use error::StudyError;
pub mod aggregate;
pub mod columns;
pub mod execute;
pub mod output;
pub mod plan;
pub mod record;
pub mod scenario_api;
pub mod shard;
