//! `fractrack sim-node SCENARIO --out DIR [--lockstep]`: the scenario's plant (the full robot
//! with its inner loop, or the lagged unicycle) as a ROS 2 node (docs/interop.md §2):
//! subscribes `/cmd_vel`, publishes `/odom`, `/tf`, `/joint_states` (the full robot's wheels),
//! `/clock`, `/plan` (transient local) and `/fractrack/signals`; when the run ends as
//! `fractrack run` would end it (the scenario's duration, or under the path protocol the goal
//! reached and settled, or the period limit) it writes DIR as `fractrack run SCENARIO --out
//! DIR` does (with `--lockstep`, the same bytes) and exits 0. SIGINT or SIGTERM end it with
//! nothing written (exit status 130).

use fractrack_ros2::diff_drive::DEFAULT_CMD_VEL_TIMEOUT;
use fractrack_ros2::sim_node::{
    Broadcaster, LaggedRobot, RemotePolicy, SimIo, SimOptions, SimRobot,
};
use fractrack_ros2::transport::domain_from_env;
use fractrack_sim::SimError;
use fractrack_sim::scenario::{BuiltScenario, TrackerScenario};
use std::path::Path;

use super::node::NetworkArg;
use super::run::{Hooks, RunArgs, run_built_with};

/// Options of `fractrack sim-node`.
#[derive(Debug, clap::Args)]
pub struct SimNodeArgs {
    #[command(flatten)]
    pub run: RunArgs,
    /// Advance the plant one control period only when the command stamped for it has
    /// arrived (use_sim_time): the run is then `fractrack run`'s, bit for bit.
    #[arg(long)]
    pub lockstep: bool,
    /// The interfaces DDS uses: loopback (127.0.0.1 only) or all.
    #[arg(long, value_enum, default_value = "loopback")]
    pub network: NetworkArg,
}

pub fn execute(args: SimNodeArgs) -> anyhow::Result<()> {
    let domain = domain_from_env()?;
    let stop = super::interrupt::graceful();
    let notes = |s: &str| super::output::note(s);
    let options = SimOptions {
        domain,
        network: args.network.into(),
        lockstep: args.lockstep,
        cmd_vel_timeout: DEFAULT_CMD_VEL_TIMEOUT,
        stop,
        notes: &notes,
    };
    let full = |built: &BuiltScenario, out: &Path, setup: &str, figures: bool| {
        let robot = SimRobot::of(built)?;
        let (io, cmd) = SimIo::new(options.domain, options.network)?;
        let mut policy = RemotePolicy::new(robot, &io, cmd, &options)?;
        let mut broadcaster = Broadcaster::new(&io, options.notes);
        let written = run_built_with(
            built,
            out,
            setup,
            figures,
            Hooks {
                policy: Some(&mut policy),
                observers: vec![&mut broadcaster],
                cancel: Some(options.stop),
            },
        )?;
        notes(&commanded(&policy));
        if let Some(t) = timing(&policy) {
            notes(&t);
        }
        Ok(written)
    };
    let lagged = |built: &TrackerScenario| {
        let robot = SimRobot::of_lagged(built)?;
        let (io, cmd) = SimIo::new(options.domain, options.network)?;
        let policy = RemotePolicy::new(robot, &io, cmd, &options)?;
        let mut robot = LaggedRobot::new(policy, Broadcaster::new(&io, options.notes));
        let out = built.run.run_remote(&mut robot).map_err(|e| match e {
            SimError::Interrupted { time } => anyhow::Error::new(super::interrupt::Interrupted(
                format!("interrupted at t = {time} s: nothing is written"),
            )),
            e => e.into(),
        })?;
        notes(&commanded(robot.policy()));
        if let Some(t) = timing(robot.policy()) {
            notes(&t);
        }
        Ok(out)
    };
    super::run::execute_with(args.run, full, lagged)
}

/// What the robot says at the end: how many of the periods that asked `/cmd_vel` for a
/// command got one.
fn commanded(policy: &RemotePolicy) -> String {
    format!(
        "sim-node: {} of {} periods commanded by /cmd_vel",
        policy.commanded, policy.asked
    )
}

/// Where a lockstep run's wall time went: the first command after the participant was
/// created, then the other periods (none outside lockstep).
fn timing(policy: &RemotePolicy) -> Option<String> {
    policy.timing().map(|t| {
        format!(
            "sim-node: the first command {:.3} s after the participant was created \
             (discovery, matching, the first round trip); the other {} periods in {:.3} s \
             ({:.1} µs each)",
            t.start_up.as_secs_f64(),
            t.periods.saturating_sub(1),
            t.rest.as_secs_f64(),
            t.rest.as_secs_f64() * 1e6 / t.periods.saturating_sub(1).max(1) as f64
        )
    })
}
