//! `fractrack node CONFIG`: the outer law (the paper's Lyapunov law, or any tracker) as a ROS 2 node (docs/interop.md §2): subscribes
//! `/odom` and `/plan`, publishes `/cmd_vel` every control period, until SIGINT or SIGTERM,
//! then exits 0 (a second signal stops at once, exit status 130).
//!
//! The participant is on the loopback only unless `--network all`; the domain is
//! `ROS_DOMAIN_ID` (default 0).

use std::path::PathBuf;

use fractrack_ros2::config::NodeConfig;
use fractrack_ros2::node::{self, NodeOptions};
use fractrack_ros2::transport::{Network, domain_from_env};

/// Which interfaces a node uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum NetworkArg {
    /// 127.0.0.1 only: nothing leaves this machine
    Loopback,
    /// every interface, as a node on a robot's network
    All,
}

impl From<NetworkArg> for Network {
    fn from(n: NetworkArg) -> Self {
        match n {
            NetworkArg::Loopback => Network::Loopback,
            NetworkArg::All => Network::All,
        }
    }
}

/// Options of `fractrack node`.
#[derive(Debug, clap::Args)]
pub struct NodeArgs {
    /// The node's configuration (TOML: a scenario's [tracker] (any tracker kind; without one
    /// the Lyapunov law of [controller]), [controller], [limits], [sensing]; `control_period`;
    /// `diff_drive = "FILE.yaml"`, a diff_drive_controller parameter file; `seed`).
    pub config: PathBuf,
    /// The interfaces DDS uses: loopback (127.0.0.1 only) or all.
    #[arg(long, value_enum, default_value = "loopback")]
    pub network: NetworkArg,
}

pub fn execute(args: NodeArgs) -> anyhow::Result<()> {
    let config = NodeConfig::from_file(&args.config)?;
    let domain = domain_from_env()?;
    let stop = super::interrupt::graceful();
    let notes = |s: &str| super::output::note(s);
    let summary = node::run(
        &config,
        &NodeOptions {
            domain,
            network: args.network.into(),
            stop,
            notes: &notes,
        },
    )?;
    let dropped: u64 = summary.dropped.iter().map(|(_, n)| n).sum();
    if let Some(l) = summary.latency_us {
        super::output::note(&format!(
            "node: /odom taken → /cmd_vel written: median {:.1} µs (10–90 %: {:.1}–{:.1} µs) over {} answers",
            l.median, l.p10, l.p90, l.count
        ));
    }
    super::output::note(&format!(
        "node: stopped after {} commands ({} of them zero); {dropped} malformed messages dropped; \
         {} tracker faults",
        summary.commands, summary.zero_commands, summary.faults
    ));
    Ok(())
}
