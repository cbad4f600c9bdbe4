//! Simulation of a differential-drive robot with lateral and longitudinal wheel slip: the plant
//! (docs/model.md), fixed-step and adaptive integrators, scenario files, metrics and the one
//! executor that runs every simulation.
//!
//! # The model in brief
//!
//! Nine generalized coordinates `q = [x, y, φ, η_r, η_l, ρ_r, ρ_l, θ_r, θ_l]` (centre of mass
//! G, heading, lateral and longitudinal wheel-centre displacements, wheel spins), four Pfaffian
//! constraints `A(q) q̇ = 0` (the wheel centres are rigidly attached to the platform), and so
//! five quasi-velocities `ν = [η̇, ρ̇_r, ρ̇_l, θ̇_r, θ̇_l]` with `q̇ = S(φ) ν`. The Lagrange
//! equations projected on the null space, `SᵀMS ν̇ = Sᵀ(Bτ + F − C − MṠν)`, have a *constant*
//! reduced inertia `H = SᵀMS`, which [`plant::SlipPlant`] inverts once; the ground acts only
//! through slip-dependent contact forces `F` ([`plant::ContactLaw`]). As the slip damping
//! `C → ∞` the model tends to the classical no-slip model ([`plant::NoSlipPlant`]) with error
//! O(1/C).
//!
//! # Running
//!
//! [`run::Simulation`] owns the step loop, the one executor of every run, open- or
//! closed-loop: for `k = 0 … n` it measures the plant (plus any seeded measurement noise),
//! asks a [`run::ControlPolicy`] for a [`run::Command`] (torques and, for a tracking run, the
//! [`run::Telemetry`]: reference, robot-frame errors, velocity references, gains), hands a
//! [`run::Sample`] with the metrics' position error `e` to every [`observer::Observer`], checks
//! the divergence bound, and integrates one control period with [`integrate::Rk4`] or
//! [`integrate::Dopri5`] (plus any external wrench and torque noise, [`disturbance`]).
//!
//! The closed loop is [`run::ClosedLoop`], an adapter that owns a trajectory and any
//! [`fractrack_control::Controller`] (by default the two-loop controller) and calls
//! `step(t, pose, twist, &trajectory.sample(t))`; open loop is [`run::OpenLoop`]. A scenario's
//! closed loop samples its trajectory from a [`trajectory_table::TrajectoryTable`], the
//! samples on the run's time grid computed once; a study's runner owns a
//! [`trajectory_table::TrajectoryTables`] that its runs of the same trajectory and grid share
//! ([`study::Run::tables`]).
//! Observers are plugged in from outside, each with an [`observer::ObserverMode`] (the one
//! decimation): [`observer::CsvWriter`] (the time series), [`observer::MetricsObserver`]
//! (docs/scenarios.md §4 via [`metrics::MetricsAccumulator`]), [`observer::SeriesRecorder`], a
//! progress bar in the CLI.
//!
//! # One results contract
//!
//! [`metrics::METRICS`] is the one table of the 13 metrics (key, label, unit, what "none"
//! prints, accessor) that `metrics.json`, `metrics.csv` and the report's tables use;
//! [`signal::CLOSED_LOOP_SIGNALS`] is the one table of the time-series columns (name, unit,
//! accessor) that writes `timeseries.csv` and records a [`signal::Series`] in memory; and
//! [`writer`] is the one way a file is written (atomically, through an exclusive temporary).
//!
//! [`scenario::Scenario`] reads all of it from a TOML file (`[robot]`, `[trajectory]`,
//! `[controller]`, `[simulation]`, `[disturbances]`), and [`study::Run`] runs a built scenario,
//! into its output files (`timeseries.csv`, `timeseries.parquet` or `run.mcap` — ROS 2
//! messages, [`mcap_writer`] — `metrics.json`,
//! `scenario.toml`) if asked — what
//! `fractrack run` and `fractrack paper` call.
//!
//! # Example
//! ```
//! use fractrack_sim::observer::ObserverMode;
//! use fractrack_sim::scenario::Scenario;
//! use fractrack_results::signal::REPORT_SIGNALS;
//! use fractrack_sim::study::Run;
//! let text = "[trajectory]\nkind = \"lemniscate\"\n[controller]\nkind = \"fuzzy-fopidf\"\n\
//!             [simulation]\nduration = 0.2\n";
//! let built = Scenario::from_toml_str(text, "example").unwrap().build().unwrap();
//! let out = Run::of(&built).record(&REPORT_SIGNALS, ObserverMode::Always).execute().unwrap();
//! assert_eq!(out.series.len(), 201);
//! assert!(out.metrics.unwrap().iae > 0.0);
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod disturbance;
pub mod error;
pub mod gain_check;
pub mod integrate;
pub mod linear;
pub mod mcap_file;
pub mod mcap_tracker;
pub mod mcap_writer;
pub mod metrics;
pub mod observer;
pub mod parquet_writer;
pub mod plant;
pub mod run;
pub mod sample;
pub mod scenario;
pub mod sensing;
pub mod signal;
pub mod study;
pub mod termination;
pub mod tracking;
pub mod trajectory_table;

pub use error::SimError;
/// How error messages write a number (re-exported: one definition, in fractrack-fractional).
pub use fractrack_fractional::{Number, number};
