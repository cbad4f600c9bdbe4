//! `fractrack sim-node SCENARIO --out DIR [--lockstep]`: the scenario's plant and inner loop
//! as a ROS 2 node (docs/interop.md §2): subscribes `/cmd_vel`, publishes `/odom`, `/tf`,
//! `/joint_states`, `/clock`, `/plan` (transient local) and `/fractrack/signals`; when the
//! scenario's duration is reached it writes DIR as `fractrack run SCENARIO --out DIR` does
//! (with `--lockstep`, the same bytes) and exits 0. SIGINT or SIGTERM end it with nothing
//! written (exit status 130).

use fractrack_ros2::diff_drive::DEFAULT_CMD_VEL_TIMEOUT;
use fractrack_ros2::sim_node::{Broadcaster, RemotePolicy, SimIo, SimOptions, SimRobot};
use fractrack_ros2::transport::domain_from_env;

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
    super::run::execute_with(args.run, |built, out, setup, figures| {
        let robot = SimRobot::of(built)?;
        let periods = robot.periods();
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
        notes(&format!(
            "sim-node: {} of {} periods commanded by /cmd_vel",
            policy.commanded, periods
        ));
        if let Some(t) = policy.timing() {
            notes(&format!(
                "sim-node: the first command {:.3} s after the participant was created \
                 (discovery, matching, the first round trip); the other {} periods in {:.3} s \
                 ({:.1} µs each)",
                t.start_up.as_secs_f64(),
                t.periods.saturating_sub(1),
                t.rest.as_secs_f64(),
                t.rest.as_secs_f64() * 1e6 / t.periods.saturating_sub(1).max(1) as f64
            ));
        }
        Ok(written)
    })
}
