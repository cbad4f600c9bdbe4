//! `fractrack bench nav2 [--out DIR] [--format csv|parquet|mcap]` (docs/trackers.md §5): Nav2's
//! closed-loop tracker benchmark — both paths, the four plants, every tracker at its defaults
//! and RPP in Nav2's six configurations — its summary table on stdout, and in `DIR` the
//! summary, each run's files, the figures, the per-step compute times and a report that puts
//! Nav2's published RPP figures beside fractrack's (`fractrack_bench`).

use std::path::PathBuf;

use anyhow::Context;
use fractrack_results::signal::TimeseriesFormat;

/// `fractrack bench`.
#[derive(Debug, clap::Subcommand)]
pub enum BenchCommand {
    /// Nav2's RPP latency benchmark (swath and s_curve through four lagged-unicycle plants)
    /// run with every tracker; prints the summary table (Nav2's columns).
    Nav2(Nav2Args),
}

/// Options of `fractrack bench nav2`.
#[derive(Debug, clap::Args)]
pub struct Nav2Args {
    /// Output directory.
    #[arg(long, default_value = "bench-nav2")]
    pub out: PathBuf,
    /// The runs' time-series format: csv (timeseries.csv), parquet (timeseries.parquet) or
    /// mcap (run.mcap: ROS 2 messages for Foxglove, PlotJuggler, ros2 bag play).
    #[arg(long, default_value = "csv")]
    pub format: TimeseriesFormat,
    /// Only this path (swath, s_curve); repeat for more. Default: both.
    #[arg(long = "path", value_name = "PATH")]
    pub paths: Vec<String>,
    /// Only this plant (ideal, d0.25_tau0.20, d0.40_tau0.40, legged); repeat for more.
    #[arg(long = "plant", value_name = "PLANT")]
    pub plants: Vec<String>,
    /// Only this controller (a tracker kind, or one of RPP's Nav2 configurations); repeat
    /// for more.
    #[arg(long = "controller", value_name = "NAME")]
    pub controllers: Vec<String>,
    /// SVG figures only (no PNG twins).
    #[arg(long)]
    pub no_png: bool,
    /// Do not time the trackers' steps (timing.csv is then not written).
    #[arg(long)]
    pub no_timing: bool,
    /// Worker threads (default: RAYON_NUM_THREADS, else one per core; the results do not
    /// depend on the count).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Replace (or remove) files in the output directory that fractrack did not write.
    #[arg(long)]
    pub force: bool,
}

pub fn execute(cmd: BenchCommand) -> anyhow::Result<()> {
    let BenchCommand::Nav2(args) = cmd;
    let opts = fractrack_bench::BenchOptions {
        selection: fractrack_bench::Selection {
            paths: args.paths,
            plants: args.plants,
            controllers: args.controllers,
        },
        format: args.format,
        png: !args.no_png,
        timing: !args.no_timing,
    };
    // every name and the format checked before anything is written
    opts.selection.runs()?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create output directory {}", args.out.display()))?;
    fractrack_results::manifest::guard(&args.out, args.force);
    let _lock = fractrack_results::lock::DirLock::acquire(&args.out)?;
    let pool = super::study::pool(args.threads)?;
    let outcome = pool.install(|| fractrack_bench::nav2(&opts, &args.out))?;
    let mut text = fractrack_bench::output::summary_table(&outcome.results);
    let failed = outcome
        .results
        .iter()
        .filter(|r| r.output.fault.is_some())
        .count();
    text.push_str(&format!(
        "{} runs ({} ended by a tracker fault) in {:.1} s → {}\n",
        outcome.results.len(),
        failed,
        outcome.elapsed,
        args.out.display()
    ));
    super::output::stdout(&text)?;
    Ok(())
}
