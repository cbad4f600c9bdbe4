//! The statistics of docs/studies.md §3, one concept per module. Every function is a pure
//! function of the values it is given, in the order given, so the statistics of a study are a
//! function of its runs table alone: the same `runs.csv` gives the same `summary.csv` and
//! `ranking.csv`, whether the runs came from one process, shards or a resumed study.
//!
//! Reference values from numpy and scipy (`tools/study_reference.py`) are in
//! `crates/study/tests/fixtures/`; `tests/stats_reference.rs` compares with them.

pub mod holm;
pub mod percentile;
pub mod rank;
pub mod ranking;
pub mod special;
pub mod student_t;
pub mod summary;
pub mod verdict;
pub mod wilcoxon;
