//! fractrack's controller and simulated robot as ROS 2 nodes (docs/interop.md §2–§5).
//!
//! `fractrack node CONFIG` runs the outer law ([`outer`]) as a node ([`node`]): `/odom` and
//! `/plan` in, `/cmd_vel` out, every control period, with the command limits of a
//! `diff_drive_controller` parameter file ([`diff_drive`], [`config`]). `fractrack sim-node
//! SCENARIO` runs a scenario's plant and inner loop as the robot ([`sim_node`]), or its lagged
//! unicycle (Nav2's benchmark plant, which takes the command directly), under the scenario's
//! protocol (a duration, or a tracker's path protocol): `/cmd_vel` in; `/odom`, `/tf`,
//! `/joint_states`, `/clock`, `/plan` out.
//!
//! # The split of the closed loop
//!
//! In process, one control period is
//!
//! ```text
//! measured pose, twist ──▶ kinematic law (eq. 7, 12) ──▶ command limits ──▶ inner loop ──▶ τ
//! ```
//!
//! Across the two nodes the node does the first two, the simulated robot the inner loop:
//!
//! ```text
//! sim-node ──/odom, /fractrack/signals (t_k)──▶ node: law + limits ──/cmd_vel (t_k)──▶ sim-node:
//! inner loop on (v_ref, ω_ref) ──▶ τ held over [t_k, t_{k+1}) ──▶ plant ──▶ t_{k+1}
//! ```
//!
//! In lockstep the plant advances one period only when the command stamped `t_k` has
//! arrived, and the node computes with the exact heading and reference of
//! [`side_channel`]: every number is the in-process run's, so the run's files are the
//! same bytes.
//!
//! # Transport
//!
//! DDS/RTPS in pure Rust (RustDDS), with ROS 2's topic and type names ([`transport`]) and
//! the messages of `fractrack-ros2msg` in CDR; no ROS installation is needed to build,
//! test or run the nodes, and a ROS 2 system of the current releases (any `rmw` on DDS:
//! Cyclone DDS, Fast DDS) talks to them.

pub mod config;
pub mod diff_drive;
pub mod error;
pub mod fault;
pub mod health;
pub mod node;
pub mod outer;
pub mod plan;
pub mod side_channel;
pub mod sim_node;
pub mod transport;

pub use error::Ros2Error;
