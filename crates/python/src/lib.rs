//! The `fractrack` Python package's extension module (`fractrack._fractrack`), built with
//! PyO3 and maturin (see this crate's `README.md` and `pyproject.toml`).
//!
//! Two layers:
//!
//! - [`core`]: the Rust side of every call, free of Python — a scenario through
//!   `fractrack_sim::study::Run`, a study or shard through the study engine
//!   (the one runner, `fractrack_study::study_run::StudyRun`, tables only), a fuzzy system from
//!   `fractrack_formats` evaluated on many points in parallel, the fractional operators and the
//!   FOPIDF law of `fractrack_fractional` on a sampled signal, the inner loop of
//!   `fractrack_control` step by step. Unit-tested by `cargo test -p fractrack-python`.
//! - `py` (feature `python`, which maturin turns on with pyo3's `extension-module`): the
//!   conversions between numpy arrays / dicts and those calls, the GIL released while Rust
//!   computes, Ctrl-C turned into a cancellation flag, and [`Error`] raised as the
//!   `FractrackError(ValueError)` hierarchy with the same messages.
//!
//! Without the `python` feature the crate builds and tests without a Python interpreter or
//! libpython, so `cargo test --workspace` and `cargo clippy --workspace` need neither.
#![cfg_attr(not(feature = "python"), forbid(unsafe_code))]
#![warn(missing_docs)]

pub mod core;
pub mod error;
#[cfg(feature = "python")]
mod py;

pub use error::Error;
