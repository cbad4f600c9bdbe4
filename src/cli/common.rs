//! What several subcommands share: the time-series options, a run's data for the report and
//! the signals it records, the progress bar of a study's runs, the warning of a scheduler
//! that never fired.

use fractrack_report as report;
use fractrack_results::signal::{self, REPORT_SIGNALS, TimeseriesFormat};
use fractrack_sim::scenario::{BuiltScenario, Scenario};
use fractrack_sim::study::RunOutput;
use fractrack_study::record::RunRecord;
use fractrack_study::runner::TimeseriesOptions;
use fractrack_study::study_run::{StudyObserver, StudyTermination};

/// The time-series options of `run`, `study` and `paper`: they override the scenario's
/// `[simulation]` keys of the same meaning, and land in the filled-in `scenario.toml`.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct TimeseriesArgs {
    /// Time-series file format: csv (timeseries.csv) or parquet (timeseries.parquet) [default:
    /// the scenario's simulation.timeseries_format, csv; for `fractrack paper`: parquet].
    #[arg(long, value_name = "FORMAT")]
    pub format: Option<TimeseriesFormat>,
    /// Write every K-th control step to the time series (and always the last) [default: the
    /// scenario's simulation.output_every, 1].
    #[arg(long, value_name = "K", value_parser = output_every)]
    pub output_every: Option<usize>,
}

fn output_every(text: &str) -> Result<usize, String> {
    match text.parse::<usize>() {
        Ok(k) if k >= 1 => Ok(k),
        _ => Err(format!(
            "`{text}` is not a whole number of control steps ≥ 1"
        )),
    }
}

impl TimeseriesArgs {
    /// The options for the runs of a study or of `fractrack paper` (`--format`, else
    /// `default` if given; `--output-every`).
    pub fn options(&self, default: Option<TimeseriesFormat>) -> TimeseriesOptions {
        TimeseriesOptions {
            format: self.format.or(default),
            output_every: self.output_every,
        }
    }

    /// Sets the scenario's `simulation.timeseries_format` (to `--format`, else to `default`
    /// if given) and `simulation.output_every` (to `--output-every`, if given).
    pub fn apply(&self, scenario: &mut Scenario, default: Option<TimeseriesFormat>) {
        self.options(default).apply(scenario);
    }
}

/// Every how many control steps a sample goes into the report's figures (1 ms × 10 = 10 ms).
pub const FIGURE_EVERY: usize = 10;

/// A run's data for the report: its series (without the gains of a controller whose gains
/// are fixed: nothing scheduled to draw) and metrics.
pub fn run_data(built: &BuiltScenario, out: RunOutput) -> report::RunData {
    let mut series = out.series;
    let scheduled = built
        .scenario()
        .controller
        .two_loop()
        .is_some_and(|(_, spec)| spec.fis.is_some());
    if !scheduled {
        for gain in [signal::K_P, signal::K_I, signal::K_D] {
            series = series.without(gain);
        }
    }
    report::RunData {
        trajectory: out.trajectory.unwrap_or_else(|| "run".to_owned()),
        controller: out.controller,
        series,
        metrics: out.metrics.unwrap_or(report::Metrics::UNAVAILABLE),
        incomplete: out.termination.incomplete().map(str::to_owned),
    }
}

/// What the report draws: its figures' signals, and for the animations and the scheduler's
/// operating points the heading and the velocities with their references.
pub const PAPER_SIGNALS: [signal::Signal; 16] = [
    REPORT_SIGNALS[0],
    REPORT_SIGNALS[1],
    REPORT_SIGNALS[2],
    REPORT_SIGNALS[3],
    REPORT_SIGNALS[4],
    REPORT_SIGNALS[5],
    REPORT_SIGNALS[6],
    REPORT_SIGNALS[7],
    REPORT_SIGNALS[8],
    REPORT_SIGNALS[9],
    REPORT_SIGNALS[10],
    signal::PHI,
    signal::V,
    signal::V_REF,
    signal::OMEGA,
    signal::OMEGA_REF,
];

/// A progress bar of the runs, on stderr.
#[derive(Default)]
pub struct Progress(Option<indicatif::ProgressBar>);

impl StudyObserver for Progress {
    fn start(&mut self, pending: u64) {
        let bar = indicatif::ProgressBar::new(pending);
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} runs  {elapsed}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        self.0 = Some(bar);
    }
    fn written(&mut self, _: &RunRecord) {
        if let Some(bar) = &self.0 {
            bar.inc(1);
        }
    }
    fn end(&mut self, _: StudyTermination) {
        if let Some(bar) = self.0.take() {
            bar.finish_and_clear();
        }
    }
}

/// The warning for a run whose gain scheduler never fired a rule (`what` names the run).
pub fn idle_scheduler_warning(what: &str) -> String {
    format!(
        "warning: the gain scheduler of {what} never fired a rule: every gain stayed at its \
         output's default (or the fallback gains), so this was a fixed-gain run; metrics.json \
         flags it with \"scheduler_idle\": true"
    )
}
