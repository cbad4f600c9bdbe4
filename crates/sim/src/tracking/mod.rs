//! Tracker runs (docs/trackers.md): a tracker ([`fractrack_trackers::AnyTracker`]) or open-loop
//! `(v, ω)` commands ([`commands::CommandTable`]) driving the lagged unicycle
//! ([`crate::plant::LaggedUnicycle`]) once per control period, through the command limits, on
//! a path, under the benchmark's protocol ([`path_run::Protocol::Path`]: stop at the goal,
//! settle, the §3 metrics) or for a fixed duration.
//!
//! On the full robot a tracker sits in the executor's control policy instead
//! ([`policy::TrackerPolicy`]): its command, held over its period, goes to the inner loop
//! every `dt`.

pub mod commands;
pub mod goal;
pub mod output;
pub mod path_metrics;
pub mod path_run;
pub mod policy;
pub mod protocol;

pub use commands::CommandTable;
/// The §3 metrics of a run (the results layer's), as a policy reports them.
pub use fractrack_results::path_metric::PathMetrics;
pub use goal::GoalCheck;
pub use path_metrics::PathMetricsAccumulator;
pub use path_run::{Driver, PathRun, PathRunOutput, Protocol, RemoteDriver, max_periods};
pub use policy::TrackerPolicy;
pub use protocol::{PathProtocol, ProtocolRun};
