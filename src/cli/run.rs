//! `fractrack run SCENARIO.toml --out DIR`: one scenario through the executor
//! (`fractrack_sim::study::Run` into the directory), writing
//!
//! - `DIR/timeseries.csv` (or `DIR/timeseries.parquet` with `simulation.timeseries_format =
//!   "parquet"` or `--format parquet`, `DIR/run.mcap` of ROS 2 messages with `"mcap"`,
//!   docs/interop.md §1): one row per control step (or every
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
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use anyhow::Context;
use fractrack_report as report;
use fractrack_results::signal::TimeseriesFormat;
use fractrack_sim::SimError;
use fractrack_sim::observer::{Observer, ObserverMode};
use fractrack_sim::run::{ControlPolicy, Sample};
use fractrack_sim::scenario::{BuiltScenario, Scenario, TrackerScenario};
use fractrack_sim::study::{METRICS_FILE, Run, SCENARIO_FILE};
use fractrack_sim::tracking::PathRunOutput;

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
    execute_with(args, run_built, |built| Ok(built.execute()?))
}

/// `fractrack run` with the run itself done by `body` (`run_built`, or the ROS 2 simulated
/// robot's run with its hooks), a lagged-unicycle scenario's by `tracker_body`
/// (`TrackerScenario::execute`, or the simulated robot's remote run): the scenario read and
/// built, the directory guarded and locked, the outputs written and reported as `fractrack
/// run` does.
pub fn execute_with(
    args: RunArgs,
    body: impl FnOnce(&BuiltScenario, &Path, &str, bool) -> anyhow::Result<Written>,
    tracker_body: impl FnOnce(&TrackerScenario) -> anyhow::Result<PathRunOutput>,
) -> anyhow::Result<()> {
    let mut scenario = Scenario::from_file(&args.scenario)?;
    args.timeseries.apply(&mut scenario, None);
    if scenario.robot.model == fractrack_sim::scenario::PlantModel::LaggedUnicycle {
        return run_tracker(&args, &scenario, tracker_body);
    }
    let built = scenario
        .build()
        .with_context(|| format!("invalid scenario {}", args.scenario.display()))?;
    let created = !args.out.exists();
    fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create output directory {}", args.out.display()))?;
    fractrack_results::manifest::guard(&args.out, args.force);
    // one writer of the directory at a time (a study running there is refused the same way)
    let lock = fractrack_results::lock::DirLock::acquire(&args.out)?;
    let what = args.scenario.display().to_string();
    let written = match body(
        &built,
        &args.out,
        &format!("fractrack run {what}"),
        !args.no_figures,
    ) {
        Ok(w) => w,
        Err(e) => {
            drop(lock);
            if created {
                // leave nothing behind
                super::common::remove_fresh_dir(&args.out);
            }
            return Err(e.context(format!(
                "run of {what} failed writing into {}",
                args.out.display()
            )));
        }
    };
    super::output::stdout(&format!(
        "{}wrote {} ({} samples)\n",
        written.table,
        written.files.join(", "),
        written.samples
    ))?;
    written.warn(&what)?;
    Ok(())
}

/// `fractrack run` of a lagged-unicycle scenario (docs/trackers.md §6): its tracker run,
/// validated before anything is written, into `timeseries.csv` (or `run.mcap` with
/// `--format mcap`, docs/interop.md §1.6), `metrics.json` (the §3
/// metrics as top-level keys) and `scenario.toml`; the summary row on stdout. A run that a
/// tracker fault ended writes what it computed and exits with the fault and its time. The
/// run itself is `body`'s.
fn run_tracker(
    args: &RunArgs,
    scenario: &Scenario,
    body: impl FnOnce(&TrackerScenario) -> anyhow::Result<PathRunOutput>,
) -> anyhow::Result<()> {
    let built = scenario
        .build_tracker_run()
        .with_context(|| format!("invalid scenario {}", args.scenario.display()))?;
    let created = !args.out.exists();
    fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create output directory {}", args.out.display()))?;
    fractrack_results::manifest::guard(&args.out, args.force);
    let lock = fractrack_results::lock::DirLock::acquire(&args.out)?;
    let what = args.scenario.display().to_string();
    let mcap = scenario.simulation.timeseries_format == TimeseriesFormat::Mcap;
    let result = body(&built).and_then(|out| {
        if mcap {
            fractrack_sim::mcap_tracker::write_run_mcap(&built, &out, &args.out)
        } else {
            fractrack_sim::tracking::output::write_run(&built, &out, &args.out).and_then(|f| {
                // an earlier run.mcap of fractrack's goes, as a run in another format does
                let earlier = args.out.join(TimeseriesFormat::Mcap.file_name());
                fractrack_results::manifest::remove_if_ours(&earlier)?;
                Ok(f)
            })
        }
        .map(|f| (out, f))
        .map_err(anyhow::Error::new)
    });
    drop(lock);
    let (out, files) = match result {
        Ok(r) => r,
        Err(e) => {
            if created {
                super::common::remove_fresh_dir(&args.out);
            }
            return Err(e.context(format!(
                "run of {what} failed writing into {}",
                args.out.display()
            )));
        }
    };
    let mut text = String::new();
    if let Some(m) = &out.metrics {
        let row = built.summary_row(m);
        text.push_str(&fractrack_results::path_metric::summary_csv(&[row]));
    }
    text.push_str(&format!(
        "wrote {} ({} rows)\n",
        files
            .iter()
            .map(|f| f.display().to_string())
            .collect::<Vec<_>>()
            .join(", "),
        out.series.len()
    ));
    super::output::stdout(&text)?;
    if let Some((time, fault)) = out.fault {
        anyhow::bail!(
            "run of {what} failed: {} (the outputs up to there are written, metrics.json marks \
             the run incomplete)",
            fractrack_sim::SimError::TrackerFailed { time, fault }
        );
    }
    Ok(())
}

/// What [`run_built`] wrote and found.
pub struct Written {
    /// the files (and the figures' directory), as shown
    pub files: Vec<String>,
    /// the metrics table `fractrack paper` prints, for this run (empty without a reference)
    pub table: String,
    /// how many samples the run took
    pub samples: usize,
    /// why the run stopped before its end, if it diverged
    pub incomplete: Option<String>,
    has_metrics: bool,
    scheduler_idle: bool,
    gain_warnings: Vec<fractrack_sim::gain_check::GainWarning>,
    kind: String,
}

impl Written {
    /// The warnings of the run on stderr (an idle scheduler, gains that do not suit the
    /// robot), and an error for a diverged run; `what` names the run.
    pub fn warn(&self, what: &str) -> anyhow::Result<()> {
        if self.scheduler_idle {
            super::output::note(&idle_scheduler_warning(what));
        }
        if !self.gain_warnings.is_empty() {
            super::output::note(&gain_warning(what, &self.kind, &self.gain_warnings));
        }
        if let Some(why) = &self.incomplete {
            let written = if self.has_metrics {
                "the outputs up to there are written, metrics.json marks the run incomplete"
            } else {
                "the time series up to there is written"
            };
            anyhow::bail!("run of {what} diverged: {why} ({written})");
        }
        Ok(())
    }
}

/// Runs `built` into `out` (which exists and is guarded) with the full outputs of `fractrack
/// run`: time series, `metrics.json`, `scenario.toml` and, with `figures` and a reference,
/// `figures/`; `setup` is the command line the figures' report data names. `fractrack run`
/// and `fractrack study --run K` both run through it.
pub fn run_built(
    built: &BuiltScenario,
    out_dir: &Path,
    setup: &str,
    figures: bool,
) -> anyhow::Result<Written> {
    run_built_with(built, out_dir, setup, figures, Hooks::default())
}

/// What a front-end adds to a run of [`run_built_with`]: a controller elsewhere instead of
/// the scenario's own (the ROS 2 simulated robot's), observers of every sample, a stop flag.
#[derive(Default)]
pub struct Hooks<'h> {
    /// computes the torques instead of the scenario's controller
    pub policy: Option<&'h mut dyn ControlPolicy>,
    /// see every sample
    pub observers: Vec<&'h mut dyn Observer>,
    /// ends the run (no file written) once set
    pub cancel: Option<&'h AtomicBool>,
}

/// [`run_built`] with `hooks`; a run the stop flag ended is an [`Interrupted`] error.
pub fn run_built_with(
    built: &BuiltScenario,
    out_dir: &Path,
    setup: &str,
    figures: bool,
    hooks: Hooks<'_>,
) -> anyhow::Result<Written> {
    let figures = figures && built.has_reference();
    let mut progress = Progress {
        bar: indicatif::ProgressBar::new(built.steps() as u64 + 1),
    };
    let mut run = Run::of(built)
        .observe(&mut progress, ObserverMode::Every(1000))
        .into_dir(out_dir);
    let Hooks {
        policy,
        observers,
        cancel,
    } = hooks;
    if let Some(p) = policy {
        run = run.controlled_by(p);
    }
    for o in observers {
        run = run.observe(o, ObserverMode::Always);
    }
    if let Some(c) = cancel {
        run = run.cancel_on(c);
    }
    if figures {
        run = run.record(&PAPER_SIGNALS, ObserverMode::Every(FIGURE_EVERY));
    }
    let out = run.execute()?;
    if let fractrack_sim::termination::Termination::Interrupted { time } = out.termination {
        return Err(super::interrupt::Interrupted(format!(
            "interrupted at t = {time} s: nothing is written"
        ))
        .into());
    }
    let format = built.scenario().simulation.timeseries_format;
    let mut files = vec![out_dir.join(format.file_name()).display().to_string()];
    if out.trajectory.is_some() {
        files.push(out_dir.join(METRICS_FILE).display().to_string());
    }
    files.push(out_dir.join(SCENARIO_FILE).display().to_string());
    let kind = out.controller.clone();
    let (samples, incomplete, has_metrics, scheduler_idle, gain_warnings) = (
        out.samples,
        out.termination.incomplete().map(str::to_owned),
        out.metrics.is_some(),
        out.scheduler_idle,
        out.gain_warnings(),
    );
    let comparison = report::Comparison {
        setup: report::Setup::new(setup.to_owned()),
        runs: vec![run_data(built, out)],
    };
    if figures {
        let dir = out_dir.join("figures");
        write_figures(&comparison, built, &dir)
            .with_context(|| format!("cannot draw the figures into {}", dir.display()))?;
        files.push(format!("{}{}", dir.display(), std::path::MAIN_SEPARATOR));
    }
    // every file is written: now the table
    let table = if has_metrics {
        format!("{}\n", report::format_table(&comparison))
    } else {
        String::new()
    };
    Ok(Written {
        files,
        table,
        samples,
        incomplete,
        has_metrics,
        scheduler_idle,
        gain_warnings,
        kind,
    })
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
        .as_ref()
        .and_then(|c| c.two_loop())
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
