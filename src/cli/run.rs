//! `fractrack run SCENARIO.toml --out DIR`: one scenario through the executor
//! (`fractrack_sim::study::Run` into the directory), writing
//!
//! - `DIR/timeseries.csv` (or `DIR/timeseries.parquet` with `simulation.timeseries_format =
//!   "parquet"` or `--format parquet`): one row per control step (or every
//!   `simulation.output_every`-th, `--output-every K`, and always the last); closed-loop runs
//!   have the columns `t,x_d,y_d,phi_d,v_d,omega_d,x,y,x_com,y_com,phi,v,omega,e_x,e_y,e_phi,
//!   v_ref,omega_ref,tau_r,tau_l,k_p,k_i,k_d,e` then the slip states, open-loop runs
//!   `t,x,y,x_com,y_com,phi,v,omega,tau_r,tau_l` then the slip states (docs/timeseries.md);
//! - `DIR/metrics.json`: `{"runs": [{"trajectory", "controller", "metrics": {13 keys}}]}`, for
//!   runs with a reference only (an open-loop run without a `[trajectory]` has no metrics and
//!   writes no `metrics.json`);
//! - `DIR/scenario.toml`: the scenario with every default filled in (the command line's
//!   `--format` and `--output-every` included), so that running it again gives byte-identical
//!   output;
//! - `DIR/figures/<trajectory>-{path,x,y,error,torque,gains}.{svg,png}`: the figures
//!   `fractrack paper` draws, for this one run (a run with a reference; the gains only when
//!   they are scheduled), unless `--no-figures`;
//! - on stdout, once every file is written, the metrics table `fractrack paper` prints, for
//!   this one run, and the files written.
//!
//! Everything is validated before anything is written, and every file is written through the
//! one atomic writer (`fractrack_results::writer`: an exclusive, unpredictably named temporary in
//! `DIR`, renamed into place), so a bad scenario leaves no output. A run
//! that diverges (non-finite state, or a position error beyond `simulation.divergence_bound`)
//! still writes what it computed, marks it `"incomplete"` in `metrics.json`, and exits with an
//! error naming the time and what blew up.

use std::fs;
use std::path::PathBuf;

use anyhow::Context;
use fractrack_report as report;
use fractrack_sim::SimError;
use fractrack_sim::observer::{Observer, ObserverMode};
use fractrack_sim::run::Sample;
use fractrack_sim::scenario::{BuiltScenario, Scenario};
use fractrack_sim::study::{METRICS_FILE, Run, SCENARIO_FILE};

use super::common::{TimeseriesArgs, gain_warning, idle_scheduler_warning};
use fractrack_paper::{FIGURE_EVERY, PAPER_SIGNALS, run_data};

/// Options of `fractrack run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The scenario file (TOML).
    pub scenario: PathBuf,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace (or remove) files in DIR that fractrack did not write (by default such a file
    /// is an error and nothing is written).
    #[arg(long)]
    pub force: bool,
    #[command(flatten)]
    pub timeseries: TimeseriesArgs,
    /// Do not draw the figures (DIR/figures/).
    #[arg(long)]
    pub no_figures: bool,
}

/// A progress bar on stderr (drawn only when stderr is a terminal), moved every 1000 samples.
struct Progress {
    bar: indicatif::ProgressBar,
}

impl Observer for Progress {
    fn observe(&mut self, sample: &Sample) -> Result<(), SimError> {
        self.bar.set_position(sample.k as u64 + 1);
        Ok(())
    }
    fn finish(&mut self) -> Result<(), SimError> {
        self.bar.finish_and_clear();
        Ok(())
    }
}

pub fn execute(args: RunArgs) -> anyhow::Result<()> {
    let mut scenario = Scenario::from_file(&args.scenario)?;
    args.timeseries.apply(&mut scenario, None);
    let built = scenario
        .build()
        .with_context(|| format!("invalid scenario {}", args.scenario.display()))?;
    let figures = !args.no_figures && built.has_reference();

    let created = !args.out.exists();
    fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create output directory {}", args.out.display()))?;
    fractrack_results::manifest::guard(&args.out, args.force);
    let mut progress = Progress {
        bar: indicatif::ProgressBar::new(built.steps() as u64 + 1),
    };
    let mut run = Run::of(&built)
        .observe(&mut progress, ObserverMode::Every(1000))
        .into_dir(&args.out);
    if figures {
        run = run.record(&PAPER_SIGNALS, ObserverMode::Every(FIGURE_EVERY));
    }
    let out = match run.execute() {
        Ok(out) => out,
        Err(e) => {
            if created {
                // leave nothing behind (remove_dir only removes an empty directory)
                let _ = fs::remove_dir(&args.out);
            }
            return Err(e).with_context(|| {
                format!(
                    "run of {} failed writing into {}",
                    args.scenario.display(),
                    args.out.display()
                )
            });
        }
    };
    let format = built.scenario().simulation.timeseries_format;
    let mut files = vec![args.out.join(format.file_name()).display().to_string()];
    if out.trajectory.is_some() {
        files.push(args.out.join(METRICS_FILE).display().to_string());
    }
    files.push(args.out.join(SCENARIO_FILE).display().to_string());
    let kind = out.controller.clone();
    let (samples, incomplete, has_metrics, scheduler_idle, gain_warnings) = (
        out.samples,
        out.termination.incomplete().map(str::to_owned),
        out.metrics.is_some(),
        out.scheduler_idle,
        out.gain_warnings(),
    );
    let comparison = report::Comparison {
        setup: report::Setup::new(format!("fractrack run {}", args.scenario.display())),
        runs: vec![run_data(&built, out)],
    };
    if figures {
        let dir = args.out.join("figures");
        write_figures(&comparison, &built, &dir)
            .with_context(|| format!("cannot draw the figures into {}", dir.display()))?;
        files.push(format!("{}{}", dir.display(), std::path::MAIN_SEPARATOR));
    }
    // every file is written: now the table
    let table = if has_metrics {
        format!("{}\n", report::format_table(&comparison))
    } else {
        String::new()
    };
    super::output::stdout(&format!(
        "{table}wrote {} ({samples} samples)\n",
        files.join(", "),
    ))?;
    if scheduler_idle {
        super::output::note(&idle_scheduler_warning(
            &args.scenario.display().to_string(),
        ));
    }
    if !gain_warnings.is_empty() {
        super::output::note(&gain_warning(
            &args.scenario.display().to_string(),
            &kind,
            &gain_warnings,
        ));
    }
    if let Some(why) = incomplete {
        let written = if has_metrics {
            "the outputs up to there are written, metrics.json marks the run incomplete"
        } else {
            "the time series up to there is written"
        };
        anyhow::bail!(
            "run of {} diverged: {why} ({written})",
            args.scenario.display()
        );
    }
    Ok(())
}

/// The figures of `fractrack paper` for the one run: the torque figures' reference is the
/// scenario's torque limit, else the actuator's (as the paper's report draws them).
fn write_figures(
    comparison: &report::Comparison,
    built: &BuiltScenario,
    dir: &std::path::Path,
) -> anyhow::Result<()> {
    let torque_limit = built
        .scenario()
        .controller
        .two_loop()
        .and_then(|(_, spec)| spec.torque_limit);
    let options = report::FigureOptions {
        torque_reference: torque_limit.or(Some(
            report::ActuatorReference::pioneer_3dx().continuous_torque,
        )),
        ..Default::default()
    };
    report::write_figures(comparison, dir, &options)?;
    Ok(())
}
